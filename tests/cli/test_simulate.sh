#!/usr/bin/env bash
# tow simulate from the command line: files in, summary and .mot out, errors.
. "$(dirname "$0")/lib.sh"
plan 20
cd "$ROOT"

# The lab's two-muscle file: a .mot with SPEC section 6's header and columns.
check "simulate two-muscle file" "$TOW" simulate examples/tug_of_war.msl --out "$TMP/forward.mot"
check_grep "mot header version" '^version=1$' "$TMP/forward.mot"
check_grep "mot header rows" '^nRows=1001$' "$TMP/forward.mot"
check_grep "mot header columns" '^nColumns=13$' "$TMP/forward.mot"
check_grep "mot inDegrees" '^inDegrees=no$' "$TMP/forward.mot"
check_grep "mot column names" $'^time\tx\tx_dot\tmuscle_1_excitation\tmuscle_1_activation\tmuscle_1_activation_dot\tmuscle_1_fiber_length\tmuscle_1_force\tmuscle_2_excitation' "$TMP/forward.mot"
# every data row has nColumns fields, times strictly increase from 0 to 1
if awk -F'\t' 'f && NF != 13 {bad=1} f && NR > 8 && $1 <= prev {bad=1} f {prev=$1; last=$1}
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
