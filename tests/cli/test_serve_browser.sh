#!/usr/bin/env bash
# test_serve_browser.sh - a student uploads through the page in a real
# browser (headless Chromium, tests/browser/upload.mjs), and what the page
# says is what the server stored. TOW_BROWSER_SHOTS=DIR keeps the
# screenshots (home, legal, illegal, mine .png).
. "$(dirname "$0")/lib.sh"
plan 15

B=$ROOT/tests/browser
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
for need in node "$CHROMIUM" curl; do
  command -v "$need" > /dev/null || { not_ok "browser: $need is installed (bash scripts/install-deps)"; exit 0; }
done
[ -d "$B/node_modules/puppeteer-core" ] || { not_ok "browser: puppeteer-core is installed (bash scripts/install-deps runs npm ci in tests/browser)"; exit 0; }

mkdir -p "$TMP/subs"
"$TOW" roster alice > "$TMP/roster.txt"
TOKEN=$(awk '$1 == "alice" { print $2 }' "$TMP/roster.txt")
{ cat "$ROOT/entries/sprinter.msl"; echo "/* from the browser */"; } > "$TMP/mine.msl"

"$TOW" serve --submissions "$TMP/subs" --roster "$TMP/roster.txt" --port 0 > "$TMP/out" 2> "$TMP/log" &
PID=$!
trap 'kill -KILL $PID 2> /dev/null; rm -rf "$TMP"' EXIT
URL=
for i in $(seq 1 300); do           # hang guard: 30 s
  URL=$(sed -n 's/^listening on //p' "$TMP/out" 2> /dev/null)
  [ -n "$URL" ] && break
  sleep 0.1
done
[ -n "$URL" ] || { not_ok "browser: the server starts"; cat "$TMP/log"; exit 0; }

SHOTS=${TOW_BROWSER_SHOTS:-$TMP/shots}
mkdir -p "$SHOTS"
CHROMIUM=$CHROMIUM timeout 180 node "$B/upload.mjs" "${URL%/}" "$TOKEN" "$TMP/mine.msl" \
  "$ROOT/tests/rules/volume_fail.msl" "$SHOTS" 2>&1
check "browser: what the page called stored is the file, byte for byte" cmp "$TMP/subs/alice.msl" "$TMP/mine.msl"
n=$(ls "$TMP/subs" | wc -l)
if [ "$n" -eq 1 ]; then ok "browser: the illegal upload was not stored"; else not_ok "browser: the illegal upload was not stored ($n files)"; fi
if grep -qF "$TOKEN" "$TMP/log"; then not_ok "browser: no token in the log"; else ok "browser: no token in the log"; fi
kill -TERM $PID
wait $PID
rc=$?
if [ $rc -eq 0 ]; then ok "browser: the server stops cleanly"; else not_ok "browser: the server stops cleanly (exit $rc)"; fi
