#!/usr/bin/env bash
# test_experiment.sh - tow isometric, tow isokinetic, tow sweep and tow plot
# from the command line: the files they promise, their shapes, exit codes.
. "$(dirname "$0")/lib.sh"
plan 78
cd "$ROOT" || exit 1

# png_size FILE -> "WIDTHxHEIGHT" from the IHDR chunk (bytes 16..23, big-endian)
png_size() {
  od -An -tu1 -j16 -N8 "$1" | awk '{printf "%dx%d", $1*16777216+$2*65536+$3*256+$4,
                                              $5*16777216+$6*65536+$7*256+$8}'
}
# check_png NAME FILE WxH: a real PNG (signature) of that size
check_png() {
  local sig; sig=$(od -An -c -j1 -N3 "$2" 2>/dev/null | tr -d ' ')
  if [ -s "$2" ] && [ "$sig" = "PNG" ] && [ "$(png_size "$2")" = "$3" ]; then ok "$1"
  else not_ok "$1 ($2: signature '$sig', size $(png_size "$2" 2>/dev/null), wanted $3)"; fi
}
# csv_shape FILE -> "ROWSxCOLUMNS" if every line has the header's field count, else "ragged"
csv_shape() {
  awk -F, 'NR==1 {n=NF} NF!=n {bad=1} END {if (bad) print "ragged"; else printf "%dx%d", NR-1, n}' "$1"
}

# ---- isometric: the lab's default sweep ----
out=$TMP/iso
check "isometric runs" "$TOW" isometric --out "$out"
check_grep "isometric CSV header" '^ratio,l0_m,lsT_m,steady_force_N,final_force_N,peak_force_N,peak_time_s,active_peak_force_N,active_peak_time_s,passive_start_N,passive_peak_N,t50_s,t90_s,rise_reference_N,settled,settle_time_s,mot$' "$out/isometric.csv"
shape=$(csv_shape "$out/isometric.csv")
[ "$shape" = "5x17" ] && ok "isometric CSV is 5 rows x 17 columns" || not_ok "isometric CSV shape $shape, wanted 5x17"
ratios=$(awk -F, 'NR>1 {printf "%s ", $1}' "$out/isometric.csv")
[ "$ratios" = "0.5 1 2 4 8 " ] && ok "isometric default ratios" || not_ok "isometric ratios '$ratios'"
# every row: lsT/l0 = ratio, lsT + l0 = 0.3, 0 < t50 < t90, settled, steady within (0, F0 * 1.4]
bad=$(awk -F, 'NR>1 { if (($3/$2 - $1)^2 > 1e-12 || ($2+$3-0.3)^2 > 1e-18 || !($12 > 0 && $13 > $12) ||
                         $15 != 1 || !($4 > 0 && $4 <= 490)) print $1 }' "$out/isometric.csv")
[ -z "$bad" ] && ok "isometric rows are consistent" || not_ok "isometric inconsistent rows: $bad"
# Zajac: rise times grow with the ratio
grow=$(awk -F, 'NR>2 && !($12 > p12 && $13 > p13) {print $1} NR>1 {p12=$12; p13=$13}' "$out/isometric.csv")
[ -z "$grow" ] && ok "isometric t50 and t90 grow with the ratio" || not_ok "rise times do not grow at $grow"
for r in 0.5 1 2 4 8; do
  f="$out/isometric_ratio_$r.mot"
  if [ -s "$f" ] && grep -q '^nRows=1001$' "$f" && grep -q 'muscle_2_force' "$f"; then
    ok "isometric .mot for ratio $r"
  else not_ok "isometric .mot for ratio $r ($f)"; fi
done
check_grep "isometric CSV names the .mot" ',isometric_ratio_8\.mot$' "$out/isometric.csv"
check_png "isometric overlay PNG" "$out/isometric_force.png" 900x900
# issue 23 item 4: active solid, passive dashed (passive on by default), t50,
# t90 and the peak marked, one legend; no pale yellow (gnuplot's default
# line type 5, #f0e442), the palette's dark blue instead
check_grep "isometric overlay: passive force drawn and named" '<text>passive force</text>' "$out/isometric_force.svg"
check_grep "isometric overlay: t50 and t90 marked" '<text>t90</text>' "$out/isometric_force.svg"
! grep -q "rgb(240, 228,  66)" "$out/isometric_force.svg" && grep -q "rgb(  0, 114, 178)" "$out/isometric_force.svg" \
  && ok "isometric overlay: no pale yellow, the palette's blue" || not_ok "isometric overlay colours"
check_grep "isometric overlay SVG" '<svg' "$out/isometric_force.svg"
"$TOW" isometric --out "$TMP/iso_t" --ratios 1,3 --passive off --no-plot > "$TMP/iso_t.txt" 2>&1
check_grep "terminal table header" 'lsT/l0 +l0 \(m\) +lsT \(m\) +steady \(N\)' "$TMP/iso_t.txt"
check_grep "terminal table names passive off" 'passive force off' "$TMP/iso_t.txt"
[ ! -e "$TMP/iso_t/isometric_force.png" ] && ok "--no-plot writes no figure" || not_ok "--no-plot wrote a figure"
[ -s "$TMP/iso_t/isometric_ratio_3.mot" ] && ok "--ratios names the .mot" || not_ok "no isometric_ratio_3.mot"

# --muscle: the lab's two-muscle file gives its muscle_2
"$TOW" isometric --muscle examples/tug_of_war.msl --ratios 2 --out "$TMP/iso_m" --no-plot > "$TMP/iso_m.txt" 2>&1
check_grep "--muscle FILE uses muscle_2" 'muscle_2 \(F0 280 N, alpha0 10 deg' "$TMP/iso_m.txt"

# ---- isokinetic ----
out=$TMP/kin
check "isokinetic runs" "$TOW" isokinetic --out "$out"
shape=$(csv_shape "$out/isokinetic.csv")
[ "$shape" = "3x17" ] && ok "isokinetic CSV is 3 rows x 17 columns" || not_ok "isokinetic CSV shape $shape"
# no steady state: steady_force_N blank, rise reference = the active peak;
# active + passive: the active peak never above the whole peak, and with
# passive force on (the default) the stretched fiber carries force at t = 0
bad=$(awk -F, 'NR>1 && ($4 != "" || $14 != $8 || $8 > $6 + 1e-9 || !($10 > 0) || !($9 > 0.3)) {print $1}' "$out/isokinetic.csv")
[ -z "$bad" ] && ok "isokinetic: rise times refer to the active peak, timed after t = 0" || not_ok "isokinetic rows $bad"
for r in 0.5 1 2; do
  f="$out/isokinetic_ratio_$r.mot"
  # x = -0.05 + 0.1 t in every row (columns: time x x_dot ...)
  dev=$(awk 'p && NR>hdr+1 {d=$2-(-0.05+0.1*$1); if (d<0) d=-d; if (d>m) m=d}
             /^endheader/ {p=1; hdr=NR} END {printf "%.3g", m+0}' "$f")
  awk -v d="$dev" 'BEGIN {exit !(d <= 1e-12)}' && ok "isokinetic x follows -0.05 + 0.1 t (ratio $r)" \
    || not_ok "isokinetic x deviates by $dev (ratio $r)"
done
check_png "isokinetic overlay PNG" "$out/isokinetic_force.png" 900x900
check_grep "isokinetic overlay: the active peak marked" '<text>active peak</text>' "$out/isokinetic_force.svg"
# a ratio whose fiber starts beyond its force-length curve: lsT + l0 = 0.15 m
# at ratio 2 is l0 0.05 m, lsT 0.1 m; the path at x = -0.05 m is 0.35 m, so
# the fiber starts at (0.35 - 0.1) / 0.05 = 5 l0 and the panel says so
"$TOW" isokinetic --sum 0.15 --ratios 2 --passive off --out "$TMP/kin0" > /dev/null 2>&1
check_grep "zero-force panel says why (5.00 l0)" 'no force: fiber starts at 5.00 l0, beyond the force-length curve' "$TMP/kin0/isokinetic_force.svg"
! grep -q '<text>passive force</text>' "$TMP/kin0/isokinetic_force.svg" && ok "passive off: no passive curve in the legend" \
  || not_ok "passive off: the legend names a passive curve"

# ---- plot ----
"$TOW" simulate examples/tug_of_war.msl --out "$TMP/forward.mot" >/dev/null 2>&1
check "plot the demo" "$TOW" plot "$TMP/forward.mot"
check_png "plot default: Figure 3 and the excitations, 4 panels" "$TMP/forward.png" 900x1040
check_grep "plot SVG" '<svg' "$TMP/forward.svg"
# The keys below the panels: the panels reach the right of the 900 px figure
# (the tick t = 1 beyond 800 px, not at 2/3 of it beside a key) and the key
# entry of muscle_1_force sits left of the middle-right, below its panel.
tick_x=$(grep -B1 '<text> 1</text>' "$TMP/forward.svg" | grep -o 'translate([0-9.]*,[0-9.]*)" stroke="none" fill="black" font-family="sans" font-size="10.00"  text-anchor="middle"' \
  | sed 's/translate(\([0-9.]*\),.*/\1/' | sort -n | tail -1)
key_x=$(grep -B1 '<text>muscle_1_force</text>' "$TMP/forward.svg" | grep -o 'translate([0-9.]*' | head -1 | sed 's/translate(//')
awk -v t="$tick_x" -v k="$key_x" 'BEGIN {exit !(t > 800 && k != "" && k < 630)}' \
  && ok "plot: keys below the panels, the panels the figure's width (t = 1 at $tick_x px, key at $key_x px)" \
  || not_ok "plot: keys below the panels (t = 1 at '$tick_x' px, key at '$key_x' px of 900)"
check "plot --columns --size --out" "$TOW" plot "$TMP/forward.mot" --columns muscle_1_force,x --size 640x480 --out "$TMP/two"
check_png "plot --size" "$TMP/two.png" 640x480
# --out named like the figure: fig.png and fig.svg, not fig.png.png
check "plot --out FILE.png" "$TOW" plot "$TMP/forward.mot" --out "$TMP/fig.png"
check_png "plot --out FILE.png writes FILE.png" "$TMP/fig.png" 900x1040
[ -f "$TMP/fig.svg" ] && [ ! -e "$TMP/fig.png.png" ] && [ ! -e "$TMP/fig.png.svg" ] \
  && ok "plot --out FILE.png: FILE.svg beside it, no FILE.png.png" \
  || not_ok "plot --out FILE.png: FILE.svg beside it, no FILE.png.png"
# an OpenSim file with foreign columns: plotted against time
printf 'walk\nversion=1\nnRows=3\nnColumns=3\ninDegrees=yes\nendheader\ntime\tknee_angle_r\thip_flexion_r\n0\t1\t2\n0.5\t3\t4\n1\t5\t1\n' > "$TMP/foreign.mot"
check "plot a foreign .mot" "$TOW" plot "$TMP/foreign.mot" --out "$TMP/foreign"
check_png "foreign .mot: one panel" "$TMP/foreign.png" 900x450
check_exit "plot unknown column" 2 "$TOW" plot "$TMP/forward.mot" --columns nope
# issue 23 item 4: any column against any other (Plot Maker). len runs 100 to
# 300 while time runs 0 to 1 and u 0 to 1, so a tick label 250 is on the x axis
printf 'xy\nversion=1\nnRows=3\nnColumns=3\ninDegrees=no\nendheader\ntime\tlen\tu\n0\t100\t0\n0.5\t200\t0.5\n1\t300\t1\n' > "$TMP/xy.mot"
check "plot --x len --y u" "$TOW" plot "$TMP/xy.mot" --x len --y u --out "$TMP/xy"
check_grep "plot --x: the abscissa is len (tick 250)" '<text> 250</text>' "$TMP/xy.svg"
check_grep "plot --x: labelled by its column" '<text>len</text>' "$TMP/xy.svg"
check "plot --x with the motion's quantities" "$TOW" plot "$TMP/forward.mot" --x muscle_2_fiber_length --y muscle_2_force,muscle_1_force --out "$TMP/fl"
check_grep "plot --x: the x label says the quantity and unit" 'muscle_2_fiber_length: fiber length \(m\)' "$TMP/fl.svg"
"$TOW" plot "$TMP/forward.mot" "$TMP/xy.mot" --x muscle_2_fiber_length --y muscle_2_force --out "$TMP/no" > "$TMP/xbad.txt" 2>&1
rc=$?
[ $rc -eq 2 ] && grep -q "xy.mot has no column 'muscle_2_fiber_length' for --x; its columns are: time len u" "$TMP/xbad.txt" \
  && ok "plot --x missing in one file: exit 2, that file's columns listed" || not_ok "plot --x missing: rc $rc, $(cat "$TMP/xbad.txt")"
check_exit "plot --y and --columns disagree" 2 "$TOW" plot "$TMP/forward.mot" --y x --columns x_dot
check_exit "plot missing file" 2 "$TOW" plot "$TMP/absent.mot"
check_exit "plot bad --size" 2 "$TOW" plot "$TMP/forward.mot" --size 10x10
mkdir "$TMP/plottmp"
TOW_GNUPLOT=$TMP/no-such-gnuplot TMPDIR=$TMP/plottmp "$TOW" plot "$TMP/forward.mot" --out "$TMP/none" > "$TMP/nognu.txt" 2>&1
rc=$?
[ "$rc" -eq 1 ] && ok "plot without gnuplot exits 1" || not_ok "plot without gnuplot exit $rc"
check_grep "plot without gnuplot says what to install" 'gnuplot-nox' "$TMP/nognu.txt"
[ -z "$(ls -A "$TMP/plottmp")" ] && ok "plot without gnuplot leaves no temporary folder in TMPDIR" \
  || not_ok "plot without gnuplot leaves no temporary folder in TMPDIR ($(ls -A "$TMP/plottmp"))"

# ---- sweep ----
out=$TMP/sw
check "sweep runs" "$TOW" sweep entries/steady.msl --param optimal_fiber_length=0.05:0.2:16 --against constraints/house.msl --out "$out"
f="$out/sweep_optimal_fiber_length.csv"
shape=$(csv_shape "$f")
[ "$shape" = "16x12" ] && ok "sweep CSV is 16 rows x 12 columns" || not_ok "sweep CSV shape $shape"
# coupling: the volume F0 l0 / sigma0 stays at the entry's 100 cm^3; margin = -x(1)
bad=$(awk -F, 'NR>1 && (($7-100)^2 > 1e-12 || ($11+$10)^2 > 1e-24) {print $2}' "$f")
[ -z "$bad" ] && ok "sweep keeps the volume, margin = -x(1)" || not_ok "sweep rows $bad"
# the entry is the house muscle's twin: at its own l0 (0.1 m) the match is a tie
check_grep "sweep: own value ties" '^optimal_fiber_length,0\.1,m,350,0\.1,.*,tie$' "$f"
check_png "sweep PNG" "$out/sweep_optimal_fiber_length.png" 900x550
check_exit "sweep unknown parameter" 2 "$TOW" sweep entries/steady.msl --param damping=0:1:3 --against constraints/house.msl --out "$out"
check_exit "sweep bad range" 2 "$TOW" sweep entries/steady.msl --param max_force=100:200 --against constraints/house.msl --out "$out"
check_exit "sweep unusable value" 2 "$TOW" sweep entries/steady.msl --param tendon_slack_length=-0.1:0.2:4 --against constraints/house.msl --out "$out"
check_exit "sweep without --against" 2 "$TOW" sweep entries/steady.msl --param max_force=100:200:3
check_exit "sweep two-muscle entry" 2 "$TOW" sweep examples/tug_of_war.msl --param max_force=100:200:3 --against constraints/house.msl --out "$out"

# ---- bad options ----
check_exit "isometric zero ratio" 2 "$TOW" isometric --ratios 0,1 --out "$TMP/x"
check_exit "isometric repeated ratio" 2 "$TOW" isometric --ratios 1,1 --out "$TMP/x"
check_exit "isometric --passive maybe" 2 "$TOW" isometric --passive maybe --out "$TMP/x"
check_exit "isometric --speed" 2 "$TOW" isometric --speed 0.1 --out "$TMP/x"
check_exit "isometric --sum abc" 2 "$TOW" isometric --sum abc --out "$TMP/x"
check_exit "isometric unknown option" 2 "$TOW" isometric --frobnicate
check_exit "isokinetic off the supports" 2 "$TOW" isokinetic --speed 1 --out "$TMP/x"
check_exit "isometric missing muscle file" 2 "$TOW" isometric --muscle "$TMP/absent.msl" --out "$TMP/x"
check_exit "isometric --help" 0 "$TOW" isometric --help
check_exit "isokinetic --help" 0 "$TOW" isokinetic --help
check_exit "sweep --help" 0 "$TOW" sweep --help
check_exit "plot --help" 0 "$TOW" plot --help
