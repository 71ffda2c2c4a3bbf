#!/usr/bin/env bash
# test_view.sh - tow view (issue 23 item 3): any motion file in the match
# viewer, as one offline page; in headless Chromium (tests/browser/
# view_test.cjs) the page loads, plays (the time advances, the charts'
# cursor follows), the block ends at the .mot's last x and the muscles are
# coloured by activation. Skips the browser part without chromium or node.
. "$(dirname "$0")/lib.sh"
plan 42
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
# l0 in the header (key=value lines before endheader, which OpenSim's reader
# skips): the demo's muscles as the .msl writes them (0.10 and 0.08 m), the
# isometric ratio-2 run's l0 = 0.3 m / (1 + 2) = 0.1 m; the page shows l/l0.
l0s=$(awk '/^beginmuscle muscle_[12]/ {m=$2} m && /^optimal_fiber_length/ {printf "%s=%g ", m, $2; m=""}' examples/tug_of_war.msl)
hdr=$(sed -n '/^endheader/q; s/_optimal_fiber_length=/=/p' "$TMP/forward.mot" | tr '\n' ' ')
[ "$hdr" = "$l0s" ] && [ "$l0s" = "muscle_1=0.1 muscle_2=0.08 " ] \
  && ok "simulate: each muscle's l0 as a header line before endheader ($hdr)" || not_ok "simulate: l0 header lines '$hdr', the .msl says '$l0s'"
grep -qx 'muscle_2_optimal_fiber_length=0.1' "$TMP/iso/isometric_ratio_2.mot" \
  && ok "isometric ratio 2: l0 = 0.3 m / 3 in the header" || not_ok "isometric ratio 2: l0 header line"
grep -q '"l0":0.08' "$TMP/page.html" && grep -q 'Fiber lengths are over l0' "$TMP/page.html" \
  && ok "view: the page gets each muscle's l0 and says fiber lengths are over l0" || not_ok "view: l0 in the page"
grep -v '_optimal_fiber_length=' "$TMP/forward.mot" > "$TMP/nol0.mot"
"$TOW" view "$TMP/nol0.mot" --out "$TMP/nol0.html" > /dev/null 2>&1
grep -q 'holds no l0, so fiber lengths are in mm' "$TMP/nol0.html" && ! grep -q '"l0":' "$TMP/nol0.html" \
  && ok "view: a .mot without l0 lines shows fiber length in mm and says why" || not_ok "view: a .mot without l0 lines"

CHROME=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROME" ] || ! command -v node > /dev/null || [ ! -d "$ROOT/tests/browser/node_modules/puppeteer-core" ]; then
  skip_missing "chromium, node or puppeteer-core" 27 "tow view's page in a browser (scripts/install-deps)"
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
