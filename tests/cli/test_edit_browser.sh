#!/usr/bin/env bash
# test_edit_browser.sh - the live editor in a real browser (headless
# Chromium, tests/browser/editor_test.cjs): drag max_force past the volume
# limit and back, move an excitation point, save, and tow check of the
# saved file agrees with the page. TOW_BROWSER_SHOTS=DIR keeps the
# screenshots (start, illegal, edited .png).
. "$(dirname "$0")/lib.sh"
plan 44

B=$ROOT/tests/browser
CHROMIUM=${CHROMIUM:-/usr/bin/chromium}
for need in node "$CHROMIUM"; do
  command -v "$need" > /dev/null || { skip_rest_missing "$need" "bash scripts/install-deps"; exit 0; }
done
[ -d "$B/node_modules/puppeteer-core" ] || { skip 44 "puppeteer-core is not installed (bash scripts/install-deps)"; exit 0; }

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

# The same editor in tow serve, for a student with a token: it starts from
# their current submission and "submit" stores through the store.
mkdir -p "$TMP/subs"
"$TOW" roster alice > "$TMP/roster.txt"
TOKEN=$(awk '$1 == "alice" { print $2 }' "$TMP/roster.txt")
"$TOW" serve --submissions "$TMP/subs" --roster "$TMP/roster.txt" --port 0 > "$TMP/sout" 2> "$TMP/slog" &
PID=$!
trap 'kill -KILL $PID 2> /dev/null; rm -rf "$TMP"' EXIT
SURL=
for i in $(seq 1 300); do
  SURL=$(sed -n 's/^listening on //p' "$TMP/sout" 2> /dev/null)
  [ -n "$SURL" ] && break
  sleep 0.1
done
[ -n "$SURL" ] || { not_ok "serve editor: the server starts"; cat "$TMP/slog"; exit 0; }
SURL=${SURL%/}
curl -s -H "Authorization: Bearer $TOKEN" -F "file=@$ROOT/entries/feather.msl" "$SURL/api/submit" > /dev/null
mkdir -p "$SHOTS/serve"
CHROMIUM=$CHROMIUM timeout 240 node "$B/editor_test.cjs" "$SURL/edit" "$TMP/subs/alice.msl" "$TOW" "$SHOTS/serve" "$TOKEN" 2>&1
n=$(ls "$TMP/subs" | grep -c '^alice\.msl')
[ "$n" -ge 2 ] && ok "serve editor: the earlier submission is kept by the store" || not_ok "serve editor: versions ($n)"
if grep -qF "$TOKEN" "$TMP/slog"; then not_ok "serve editor: no token in the log"; else ok "serve editor: no token in the log"; fi
code=$(curl -s -o /dev/null -w '%{http_code}' -F "file=@$ROOT/entries/feather.msl" "$SURL/api/try")
[ "$code" = 401 ] && ok "serve editor: /api/try without a token is 401" || not_ok "serve editor: no token gave $code"
kill -TERM $PID
wait $PID
[ $? -eq 0 ] && ok "serve editor: the server stops cleanly" || not_ok "serve editor: the server stops cleanly"
