#!/usr/bin/env bash
# test_edit_browser.sh - the live editor in a real browser (headless
# Chromium, tests/browser/editor_test.cjs): drag max_force past the volume
# limit and back, move an excitation point, save, and tow check of the
# saved file agrees with the page. TOW_BROWSER_SHOTS=DIR keeps the
# screenshots (start, illegal, edited .png).
. "$(dirname "$0")/lib.sh"
plan 19

B=$ROOT/tests/browser
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
for need in node "$CHROMIUM"; do
  command -v "$need" > /dev/null || { skip_rest_missing "$need" "bash scripts/install-deps"; exit 0; }
done
[ -d "$B/node_modules/puppeteer-core" ] || { skip 19 "puppeteer-core is not installed (bash scripts/install-deps)"; exit 0; }

mkdir -p "$TMP/work"
cp "$ROOT/entries/feather.msl" "$TMP/work/mine.msl"
cd "$TMP"
"$TOW" edit "$TMP/work/mine.msl" --port 0 > "$TMP/out" 2> "$TMP/log" &
PID=$!
trap 'kill -KILL $PID 2> /dev/null; rm -rf "$TMP"' EXIT
URL=
for i in $(seq 1 300); do
  URL=$(sed -n 's/^editor at //p' "$TMP/out" 2> /dev/null)
  [ -n "$URL" ] && break
  sleep 0.1
done
[ -n "$URL" ] || { not_ok "editor: it starts"; cat "$TMP/log"; exit 0; }
SHOTS=${TOW_BROWSER_SHOTS:-$TMP/shots}
mkdir -p "$SHOTS"
CHROMIUM=$CHROMIUM timeout 240 node "$B/editor_test.cjs" "$URL" "$TMP/work/mine.msl" "$TOW" "$SHOTS" 2>&1
kill -TERM $PID
wait $PID
[ $? -eq 0 ] && ok "editor: the server stops cleanly" || not_ok "editor: the server stops cleanly"
