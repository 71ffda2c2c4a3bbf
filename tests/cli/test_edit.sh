#!/usr/bin/env bash
# test_edit.sh - `tow export-osim` (well-formed XML, the .mot files' names,
# the entry's numbers) and `tow edit`'s API without a browser: /api/try
# judges as tow check does and plays through the match seam, /api/save
# writes back with a numbered backup keeping the student's lines, and the
# server answers only its own page. Expected numbers are worked out from
# the rules, not read from the program.
. "$(dirname "$0")/lib.sh"
plan 38

FEATHER=$ROOT/entries/feather.msl
HOUSE=$ROOT/constraints/house.msl

# ---- export-osim ----
cd "$TMP"
check_exit "export-osim: writes the model" 0 "$TOW" export-osim "$FEATHER" "$HOUSE" --out "$TMP/tow.osim"
if command -v xmllint > /dev/null; then
  check "export-osim: the model is well-formed XML" xmllint --noout "$TMP/tow.osim"
  x=$(xmllint --xpath "count(//JointSet//SliderJoint/coordinates/Coordinate[@name='x'])" "$TMP/tow.osim")
  [ "$x" = 1 ] && ok "export-osim: one slider joint with the coordinate x" || not_ok "export-osim: coordinate x ($x)"
  f=$(xmllint --xpath "string(//Schutte1993Muscle_Deprecated[@name='feather']/max_isometric_force)" "$TMP/tow.osim")
  [ "$f" = 400 ] && ok "export-osim: feather's max_force 400 N as max_isometric_force" || not_ok "export-osim: max_isometric_force ($f)"
  # pennation 25 degrees in radians: 25 pi / 180 = 0.436332...
  p=$(xmllint --xpath "string(//Schutte1993Muscle_Deprecated[@name='feather']/pennation_angle_at_optimal)" "$TMP/tow.osim")
  awk -v p="$p" 'BEGIN { exit !(p > 0.4363323 && p < 0.4363324) }' && ok "export-osim: pennation in radians" || not_ok "export-osim: pennation ($p)"
  m=$(xmllint --xpath "string(//Body[@name='block']/mass)" "$TMP/tow.osim")
  [ "$m" = 20 ] && ok "export-osim: the block is 20 kg" || not_ok "export-osim: block mass ($m)"
  # Supports 0.7 m apart: path points on the ground at -0.35 and +0.35 m.
  g=$(xmllint --xpath "string(//Schutte1993Muscle_Deprecated[@name='house']//PathPoint[socket_parent_frame='/ground']/location)" "$TMP/tow.osim")
  [ "$g" = "0.35 0 0" ] && ok "export-osim: the right muscle starts at the right support" || not_ok "export-osim: ground point ($g)"
  # The muscle names are the .mot files' column prefixes (NAME_activation).
  "$TOW" simulate "$FEATHER" "$HOUSE" --passive off --out "$TMP/m.mot" > /dev/null 2>&1
  "$TOW" simulate "$HOUSE" "$HOUSE" --passive off --out "$TMP/same.mot" > /dev/null 2>&1
  "$TOW" export-osim "$HOUSE" "$HOUSE" --out "$TMP/same.osim" > /dev/null 2>&1
  good=1
  for pair in "m.mot tow.osim" "same.mot same.osim"; do
    set -- $pair
    for name in $(awk '/^time/ { for (i = 1; i <= NF; i++) if ($i ~ /_activation$/) { sub(/_activation$/, "", $i); print $i } }' "$TMP/$1"); do
      n=$(xmllint --xpath "count(//Schutte1993Muscle_Deprecated[@name='$name'])" "$TMP/$2")
      [ "$n" = 1 ] || good=0
    done
    grep -q "	x	" "$TMP/$1" || good=0
  done
  [ $good = 1 ] && ok "export-osim: every muscle of the .mot files (house_left, house_right too) is in the model" || not_ok "export-osim: .mot names"
else
  skip_missing xmllint 7 "export-osim XML checks"
fi
"$TOW" export-osim "$FEATHER" "$HOUSE" --out "$TMP/tow.osim" > /dev/null
"$TOW" export-osim "$FEATHER" --out "$TMP/tow.osim" > /dev/null
check "export-osim: an earlier model is kept as a numbered backup" test -f "$TMP/tow.osim.~1~"
check_exit "export-osim: a file that cannot be read is exit 2" 2 "$TOW" export-osim "$TMP/nothing.msl"

# ---- tow edit ----
mkdir -p "$TMP/work" "$TMP/field"
cp "$FEATHER" "$TMP/work/mine.msl"
cp "$ROOT/entries/sprinter.msl" "$ROOT/entries/steady.msl" "$TMP/field/"
cp "$TMP/work/mine.msl" "$TMP/orig.msl"
"$TOW" edit "$TMP/work/mine.msl" --against "$TMP/field" --port 0 > "$TMP/out" 2> "$TMP/log" &
PID=$!
trap 'kill -KILL $PID 2> /dev/null; rm -rf "$TMP"' EXIT
URL=
for i in $(seq 1 300); do
  URL=$(sed -n 's/^editor at //p' "$TMP/out" 2> /dev/null)
  [ -n "$URL" ] && break
  sleep 0.1
done
if [ -z "$URL" ]; then not_ok "edit: the editor starts"; cat "$TMP/log"; exit 0; fi
ok "edit: the editor starts and prints its URL"
case "$URL" in http://127.0.0.1:*) ok "edit: on loopback" ;; *) not_ok "edit: on loopback ($URL)" ;; esac
URL=${URL%/}

j() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(eval(sys.argv[2]))" "$@"; }
curl -s -F "file=@$TMP/work/mine.msl" "$URL/api/try" > "$TMP/try.json"
"$TOW" check --json "$TMP/work/mine.msl" > "$TMP/check.json"
[ "$(j "$TMP/try.json" "d['valid']")" = True ] && ok "edit: /api/try calls feather legal" || not_ok "edit: legal"
same=$(python3 - "$TMP/try.json" "$TMP/check.json" <<'EOF'
import json, sys
a = json.load(open(sys.argv[1])); c = json.load(open(sys.argv[2]))
c = c[0] if isinstance(c, list) else c
keys = ['valid', 'sha256', 'bytes', 'derived', 'violations']
print(all(a[k] == c[k] for k in keys) and [r['status'] for r in a['rules']] == [r['status'] for r in c['rules']])
EOF
)
[ "$same" = True ] && ok "edit: its check object is tow check --json's" || not_ok "edit: check object differs from tow check"
[ "$(j "$TMP/try.json" "[m['opponent'] for m in d['matches']]")" = "['house', 'sprinter', 'steady']" ] \
  && ok "edit: it plays the house muscle first, then the field" || not_ok "edit: opponents $(j "$TMP/try.json" "[m['opponent'] for m in d['matches']]")"
[ "$(j "$TMP/try.json" "'trajectory' in d['matches'][0] and 'trajectory' not in d['matches'][1]")" = True ] \
  && ok "edit: the first match carries its trajectory" || not_ok "edit: trajectory"
# The house match is the free simulation in tournament conditions.
sim=$("$TOW" simulate "$TMP/work/mine.msl" "$HOUSE" --passive off --json | python3 -c "import json,sys; d=json.load(sys.stdin); print(d['x1'])")
x1=$(j "$TMP/try.json" "d['matches'][0]['x1_m']")
awk -v a="$sim" -v b="$x1" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 1e-9) }' \
  && ok "edit: x(1) against the house muscle is tow simulate's ($x1 m)" || not_ok "edit: x1 $x1 vs simulate $sim"
# F0 at the volume limit with l0 = 0.08 m: 100 cm^3 x 35 N/cm^2 / 8 cm = 437.5 N.
lm=$(j "$TMP/try.json" "[v['legal_max'] for v in d['design'] if v['key'] == 'max_force'][0]")
awk -v v="$lm" 'BEGIN { exit !(v > 437.4999 && v < 437.5001) }' && ok "edit: max_force's legal limit is 437.5 N" || not_ok "edit: legal_max $lm"

curl -s -F "file=@$TMP/work/mine.msl" -F 'set={"max_force": 500}' "$URL/api/try" > "$TMP/bad.json"
[ "$(j "$TMP/bad.json" "d['valid'], sorted(v['rule'] for v in d['violations']), d['matches']")" = "(False, ['power', 'volume'], [])" ] \
  && ok "edit: 500 N breaks volume and power, and plays nothing" || not_ok "edit: 500 N: $(j "$TMP/bad.json" "d['valid'], [v['rule'] for v in d['violations']]")"
# 500 N x 8 cm / 35 N/cm^2 = 114.2857 cm^3
vol=$(j "$TMP/bad.json" "d['derived']['volume_cm3']")
awk -v v="$vol" 'BEGIN { exit !(v > 114.2857 && v < 114.2858) }' && ok "edit: its volume is 114.29 cm^3" || not_ok "edit: volume $vol"
[ "$(j "$TMP/bad.json" "[v['line'] for v in d['violations']] == [26, 26]")" = True ] \
  && ok "edit: the violations name max_force's line" || not_ok "edit: violation lines"
code=$(curl -s -o /dev/null -w '%{http_code}' -F "file=@$TMP/work/mine.msl" -F 'set={"max_force": "a lot"}' "$URL/api/try")
[ "$code" = 400 ] && ok "edit: a value that is not a number is refused (400)" || not_ok "edit: bad value gave $code"
cmp -s "$TMP/work/mine.msl" "$TMP/orig.msl" && ok "edit: trying never writes the file" || not_ok "edit: the file changed"

# Save: one line changes, its comment kept, the old file kept as .~1~.
curl -s -F "file=@$TMP/work/mine.msl" -F 'set={"max_force": 410, "excitation": {"format": "step_function", "points": [[0, 0], [0.6, 1]]}}' "$URL/api/save" > "$TMP/save.json"
check "edit: save keeps the previous version as mine.msl.~1~" cmp "$TMP/work/mine.msl.~1~" "$TMP/orig.msl"
grep -q '^max_force 410              /\* N \*/$' "$TMP/work/mine.msl" && ok "edit: the changed line keeps its comment" || not_ok "edit: max_force line"
diff "$TMP/orig.msl" "$TMP/work/mine.msl" | grep '^[<>]' | grep -v 'max_force\|excitation\|(0, 0)\|(0.5, 0)\|(0.7, 1)\|(1, 1)\|(0.6, 1)\|^[<>] *$' > "$TMP/other.diff"
[ ! -s "$TMP/other.diff" ] && ok "edit: no other line changed" || { not_ok "edit: other lines changed"; cat "$TMP/other.diff"; }
"$TOW" check --json "$TMP/work/mine.msl" > "$TMP/saved.json"
# 410 N x 8 cm / 35 = 93.714 cm^3; the step 0 -> 1 at 0.6 s: integral 0.4 s
r=$(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); d=d[0] if isinstance(d,list) else d; print(d['valid'], round(d['derived']['volume_cm3'], 3), round(d['derived']['excitation_integral_s'], 9))" "$TMP/saved.json")
[ "$r" = "True 93.714 0.4" ] && ok "edit: tow check of the saved file: legal, 93.714 cm^3, integral 0.4 s" || not_ok "edit: saved file check: $r"
grep -q '^excitation_format step_function' "$TMP/work/mine.msl" && ok "edit: the excitation's format line says step_function" || not_ok "edit: format line"
curl -s -F "file=@$TMP/work/mine.msl" -F 'as=copy.msl' "$URL/api/save" > /dev/null
check "edit: save as writes a file beside it" cmp "$TMP/work/copy.msl" "$TMP/work/mine.msl"
code=$(curl -s -o /dev/null -w '%{http_code}' -F "file=@$TMP/work/mine.msl" -F 'as=../escape.msl' "$URL/api/save")
[ "$code" = 400 ] && [ ! -e "$TMP/escape.msl" ] && ok "edit: save as refuses a path out of the folder" || not_ok "edit: save as ../ gave $code"

# A value the file does not set is added before endmuscle.
sed '/^pennation_angle/d' "$FEATHER" > "$TMP/nopenn.msl"
curl -s -F "file=@$TMP/nopenn.msl" -F 'set={"pennation_angle": 10}' "$URL/api/try" > "$TMP/add.json"
j "$TMP/add.json" "d['text']" > "$TMP/add.msl"
awk '/^pennation_angle 10$/ { p = NR } /^endmuscle/ && NR > 20 { e = NR } END { exit !(p > 0 && e == p + 1) }' "$TMP/add.msl" \
  && ok "edit: a value the file leaves out goes in before endmuscle" || not_ok "edit: pennation not added"

# Only its own page: another Host or Origin is refused.
code=$(curl -s -o /dev/null -w '%{http_code}' -H 'Host: evil.example:80' "$URL/api/start")
[ "$code" = 403 ] && ok "edit: a foreign Host is refused (DNS rebinding)" || not_ok "edit: Host gave $code"
code=$(curl -s -o /dev/null -w '%{http_code}' -H 'Origin: http://evil.example' -F "file=@$TMP/work/mine.msl" "$URL/api/save")
[ "$code" = 403 ] && ok "edit: a foreign Origin cannot save" || not_ok "edit: Origin gave $code"
curl -s -D "$TMP/h" -o /dev/null "$URL/"
grep -qi "^Content-Security-Policy: default-src 'none'; script-src 'self'" "$TMP/h" && ok "edit: the page may run its own scripts only" || not_ok "edit: CSP"
curl -s -o "$TMP/osim.xml" -F "file=@$TMP/work/mine.msl" "$URL/api/osim"
if command -v xmllint > /dev/null; then check "edit: the editor's OpenSim model is well-formed" xmllint --noout "$TMP/osim.xml"; else skip_missing xmllint 1 "osim"; fi

kill -TERM $PID
wait $PID
rc=$?
[ $rc -eq 0 ] && ok "edit: stops cleanly on SIGTERM" || not_ok "edit: exit $rc"
check_exit "edit: a missing file cannot start (exit 1)" 1 "$TOW" edit "$TMP/none.msl" --port 0
check_exit "edit: no file is a wrong call (exit 2)" 2 "$TOW" edit
