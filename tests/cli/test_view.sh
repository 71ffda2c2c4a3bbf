#!/usr/bin/env bash
# test_view.sh - tow view (issue 23 item 3): any motion file in the match
# viewer, as one offline page; in headless Chromium (tests/browser/
# view_test.cjs) the page loads, plays (the time advances, the charts'
# cursor follows), the block ends at the .mot's last x and the muscles are
# coloured by activation. Skips the browser part without chromium or node.
. "$(dirname "$0")/lib.sh"
plan 38
cd "$ROOT" || exit 1

"$TOW" simulate examples/tug_of_war.msl --out "$TMP/forward.mot" > /dev/null 2>&1
"$TOW" isometric --ratios 2 --no-plot --out "$TMP/iso" > /dev/null 2>&1
"$TOW" isokinetic --ratios 1 --no-plot --out "$TMP/kin" > /dev/null 2>&1
mots=("$TMP/forward.mot" "$TMP/iso/isometric_ratio_2.mot" "$TMP/kin/isokinetic_ratio_1.mot")
check "tow view of a match, an isometric and an isokinetic run" "$TOW" view "${mots[@]}" --out "$TMP/page.html"
[ -s "$TMP/page.html" ] && ok "writes the page" || not_ok "writes the page"
grep -q "default-src 'none'" "$TMP/page.html" && ok "the page loads nothing (CSP)" || not_ok "the page's CSP"
out=$("$TOW" view "$TMP/forward.mot" 2>&1)
[ -s "$TMP/forward.html" ] && [[ $out == *"wrote $TMP/forward.html"* ]] \
  && ok "default page: FILE.mot -> FILE.html" || not_ok "default page: $out"
# the page is written the project's way: a changed page keeps the old one
"$TOW" view "$TMP/forward.mot" "$TMP/iso/isometric_ratio_2.mot" --out "$TMP/forward.html" > /dev/null 2>&1
[ -s "$TMP/forward.html.~1~" ] && ok "an existing page is kept as PAGE.~1~" || not_ok "an existing page is kept as PAGE.~1~"
check_exit "view --force replaces it" 0 "$TOW" view "$TMP/forward.mot" --out "$TMP/forward.html" --force
[ ! -e "$TMP/forward.html.~2~" ] && ok "--force keeps no backup" || not_ok "--force kept a backup"
check_exit "view --help" 0 "$TOW" view --help
check_exit "view without a file" 2 "$TOW" view
check_exit "view of a missing file" 2 "$TOW" view "$TMP/absent.mot" --out "$TMP/x.html"
printf 'walk\nversion=1\nnRows=2\nnColumns=2\ninDegrees=yes\nendheader\ntime\tknee\n0\t1\n1\t2\n' > "$TMP/walk.mot"
"$TOW" view "$TMP/walk.mot" --out "$TMP/x.html" > "$TMP/walk.txt" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "not a tug-of-war motion: it has no 'x' column" "$TMP/walk.txt" && [ ! -e "$TMP/x.html" ] \
  && ok "a .mot without x: exit 2, says so, no page" || not_ok "a .mot without x: rc $rc $(cat "$TMP/walk.txt")"

CHROME=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROME" ] || ! command -v node > /dev/null || [ ! -d "$ROOT/tests/browser/node_modules/puppeteer-core" ]; then
  skip_missing "chromium, node or puppeteer-core" 25 "tow view's page in a browser (scripts/install-deps)"
  exit 0
fi
export CHROME
# The last x of each file in mm, from the file itself (column 2 is x).
last_mm() { awk 'p && NF {x=$2} /^endheader/ {p=1; getline} END {printf "%.3f", 1000 * x}' "$1"; }
x0=$(last_mm "${mots[0]}"); x1=$(last_mm "${mots[1]}"); x2=$(last_mm "${mots[2]}")
# the isokinetic block moves at 0.1 m/s from -0.05 m: at 1 s it is at +50 mm
[ "$x2" = "50.000" ] && ok "the isokinetic file ends at x = +50 mm" || not_ok "the isokinetic file ends at $x2 mm"
# Colours at t = 1 s (SIMM's blue at a = 0 to red at a = 1): the demo's
# muscle 1 is off from 0.5 s (a = e^-10 by then: blue), muscle 2 on from 0.3 s
# (red); the experiments' muscle (right) is fully excited from t = 0 (red)
# and has no left muscle.
timeout 300 node "$ROOT/tests/browser/view_test.cjs" "$TMP/page.html" \
  --expect "0:$x0:none:rgb(0,0,255):rgb(255,0,0)" --expect "1:$x1:left::rgb(255,0,0)" \
  --expect "2:$x2:left::rgb(255,0,0)" > "$TMP/browser.txt" 2>&1 || not_ok "the browser test finished"
cat "$TMP/browser.txt"
# The pages' clipping rule (no SVG text outside its SVG) over every file and
# zoom of the viewer, at 1280 and 800 px
timeout 300 node "$ROOT/tests/browser/page_test.cjs" "$TMP/page.html" --widths 1280,800 --label view \
  || not_ok "view: the clipping test finished"
