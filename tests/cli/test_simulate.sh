#!/usr/bin/env bash
# tow simulate from the command line: files in, summary and .mot out, errors.
. "$(dirname "$0")/lib.sh"
plan 28
cd "$ROOT"

# The lab's two-muscle file: a .mot with SPEC section 6's header and columns.
check "simulate two-muscle file" "$TOW" simulate examples/tug_of_war.msl --out "$TMP/forward.mot"
check_grep "mot header version" '^version=1$' "$TMP/forward.mot"
check_grep "mot header rows" '^nRows=1001$' "$TMP/forward.mot"
check_grep "mot header columns" '^nColumns=13$' "$TMP/forward.mot"
check_grep "mot inDegrees" '^inDegrees=no$' "$TMP/forward.mot"
check_grep "mot column names" $'^time\tx\tx_dot\tmuscle_1_excitation\tmuscle_1_activation\tmuscle_1_activation_dot\tmuscle_1_fiber_length\tmuscle_1_force\tmuscle_2_excitation' "$TMP/forward.mot"
# every data row has nColumns fields, times strictly increase from 0 to 1
if awk -F'\t' 'f && NF != 13 {bad=1} f && rows++ && $1 <= prev {bad=1} f {prev=$1; last=$1}
     /^time/ {f=1} END {exit !(bad == 0 && last == 1)}' "$TMP/forward.mot"; then
  ok "mot rows well formed"; else not_ok "mot rows well formed"; fi

# Two entry files; the same pair swapped gives the mirror result.
"$TOW" simulate entries/sprinter.msl entries/feather.msl --passive off --json --out - > "$TMP/ab.json"
"$TOW" simulate entries/feather.msl entries/sprinter.msl --passive off --json --out - > "$TMP/ba.json"
if python3 - "$TMP/ab.json" "$TMP/ba.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
assert a["x1"] == -b["x1"], (a["x1"], b["x1"])
assert a["left"]["name"] == "sprinter" and b["right"]["name"] == "sprinter"
assert abs(a["left"]["excitation_integral"] - 0.5) < 1e-12
assert abs(a["right"]["excitation_integral"] - 0.4) < 1e-12
assert a["solver"]["steps"] > 0 and a["solver"]["rhs_evals"] >= a["solver"]["steps"]
PY
then ok "json summary, mirror exact"; else not_ok "json summary, mirror exact"; fi

# Identical entries tie exactly.
"$TOW" simulate entries/steady.msl constraints/house.msl --passive off --out - > "$TMP/tie.txt"
check_grep "identical muscles tie" 'a tie' "$TMP/tie.txt"

# Isometric: the block stays put.
"$TOW" simulate entries/steady.msl --fixed 0.02 --out "$TMP/iso.mot" > /dev/null
if awk -F'\t' 'f && $2 != 0.02 {bad=1} /^time/ {f=1} END {exit bad}' "$TMP/iso.mot"; then
  ok "fixed block"; else not_ok "fixed block"; fi

# Errors: exit 2, file:line and what was expected.
printf 'beginmuscle m\nmax_force abc\nendmuscle\n' > "$TMP/bad.msl"
"$TOW" simulate "$TMP/bad.msl" 2> "$TMP/err.txt"; rc=$?
[ $rc -eq 2 ] && ok "bad number exits 2" || not_ok "bad number exits 2 (got $rc)"
check_grep "bad number names file:line" 'bad\.msl:2: error: .*max_force' "$TMP/err.txt"
check_exit "unknown option" 2 "$TOW" simulate examples/tug_of_war.msl --frobnicate
check_exit "bad duration" 2 "$TOW" simulate examples/tug_of_war.msl --duration -1
check_exit "three files" 2 "$TOW" simulate a.msl b.msl c.msl
check_exit "missing file" 2 "$TOW" simulate "$TMP/nope.msl"
check_exit "fixed and speed together" 2 "$TOW" simulate entries/steady.msl --fixed 0 --speed 0.1
check_exit "help" 0 "$TOW" simulate --help
check_exit "top-level help" 0 "$TOW" --help
check_exit "unknown command" 2 "$TOW" frobnicate

# Conditions in plain sight (issue 23, item 7): two entries run as the
# tournament does (passive force off), one file as the lab (passive on),
# and every output says which.
mkdir "$TMP/pair"; cp entries/sprinter.msl entries/feather.msl "$TMP/pair/"
"$TOW" tournament "$TMP/pair" --out "$TMP/pair_out" --no-motion > /dev/null 2>&1
"$TOW" simulate entries/sprinter.msl entries/feather.msl --json --out "$TMP/pair.mot" > "$TMP/pair.json" 2>/dev/null
if python3 - "$TMP/pair_out/results.json" "$TMP/pair.json" <<'PY'
import json, sys
t = json.load(open(sys.argv[1])); s = json.load(open(sys.argv[2]))
m = t["matches"][0]
assert (m["left"], m["right"]) == ("sprinter", "feather"), m
# simulate's JSON carries 12 significant digits: the same number to all of them
assert "%.12g" % m["x1"] == "%.12g" % s["x1"], (m["x1"], s["x1"])
assert s["passive"] is False and s["conditions"] == "tournament", s
PY
then ok "two-entry simulate: x(1) is the tournament match's, passive off"; else not_ok "two-entry simulate: x(1) is the tournament match's, passive off"; fi
check_grep "two-entry .mot header says tournament conditions" '^conditions=tournament$' "$TMP/pair.mot"
check_grep "two-entry .mot header says passive force off" '^passive_force=off$' "$TMP/pair.mot"
"$TOW" simulate entries/sprinter.msl entries/feather.msl > "$TMP/pair.txt" 2>/dev/null
check_grep "two-entry terminal says tournament conditions" '^conditions: tournament \(passive fiber force off' "$TMP/pair.txt"
"$TOW" simulate examples/tug_of_war.msl --json --out "$TMP/lab.mot" > "$TMP/lab.json" 2>/dev/null
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); assert s["passive"] is True and s["conditions"] == "lab", s' "$TMP/lab.json" 2>/dev/null \
  && ok "one-file simulate keeps the lab's conditions (passive on)" || not_ok "one-file simulate keeps the lab's conditions (passive on)"
check_grep "one-file .mot header says lab conditions" '^conditions=lab$' "$TMP/lab.mot"
"$TOW" simulate entries/sprinter.msl entries/feather.msl --passive on --json --out - > "$TMP/pair_on.json" 2>/dev/null
python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); t=json.load(open(sys.argv[2]))["matches"][0]; assert s["conditions"] == "lab" and s["passive"] is True and s["x1"] != t["x1"], s' \
  "$TMP/pair_on.json" "$TMP/pair_out/results.json" 2>/dev/null \
  && ok "--passive on for two entries: lab conditions, another x(1)" || not_ok "--passive on for two entries: lab conditions, another x(1)"

# tournament and league in one folder: each its own output folder by
# default (out/ and league/), so the second does not replace the first's page.
mkdir "$TMP/cwd"
(cd "$TMP/cwd" && "$TOW" tournament "$TMP/pair" --no-motion > /dev/null 2>&1 && "$TOW" league "$TMP/pair" --no-motion > /dev/null 2>&1)
python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["kind"] != json.load(open(sys.argv[2]))["kind"]' \
  "$TMP/cwd/out/results.json" "$TMP/cwd/league/results.json" 2>/dev/null \
  && ok "league writes league/, the tournament's out/ stays" || not_ok "league writes league/, the tournament's out/ stays"
