# test_metagame.sh - `tow metagame` from the command line (issue 13): the
# folder holds the table, the standings, the JSON and the final population,
# every population file passes `tow check`, each round's claim is what a
# replay of its file gives, a seed gives the same folder whatever --jobs, and
# wrong calls fail. Small budgets against two sample entries.
. "$(dirname "$0")/lib.sh"
plan 18
cd "$ROOT" || exit 1
P="entries/sprinter.msl entries/steady.msl"

check "metagame runs" "$TOW" metagame --against $P --rounds 3 --evals 40 --out "$TMP/m" --no-plot --quiet
for f in rounds.txt rounds.csv standings.txt metagame.json; do
  [ -s "$TMP/m/$f" ] && ok "writes $f" || not_ok "writes $f"
done
check "every population file passes tow check" "$TOW" check "$TMP/m/population"
check "the population is the initial members and one design per round" python3 -c "
import os,sys; fs=sorted(os.listdir(sys.argv[1])); assert len(fs) == 5, fs
assert fs[2].endswith('_r01.msl') and fs[4].endswith('_r03.msl'), fs" "$TMP/m/population"
check "one table row per round, each ok or FAILED" python3 -c "
import csv,sys; rows=list(csv.DictReader(open(sys.argv[1]))); assert len(rows) == 3
for i,r in enumerate(rows):
    assert int(r['round']) == i + 1 and int(r['before']) == 2 + i
    assert (r['ok'] == '1') == (float(r['worst_pull_m']) > 1e-6 and int(r['wins']) == 2 + i)" "$TMP/m/rounds.csv"
# Round 3's claim, replayed: its file against the round-1 design with tow simulate.
w=$(python3 -c "
import json,sys; d=json.load(open(sys.argv[1])); print(d['rounds'][0]['design'])" "$TMP/m/metagame.json")
r3=$(ls "$TMP/m/population/"*_r03.msl); r1=$(ls "$TMP/m/population/"*_r01.msl)
"$TOW" simulate "$r3" "$r1" --passive off --out - --json > "$TMP/s.json" 2>/dev/null
check "a round's pull against an earlier design is what tow simulate finds" python3 -c "
import json,sys; x1=json.load(open(sys.argv[1]))['x1']; d=json.load(open(sys.argv[2]))
r=d['rounds'][2]; assert r['worst_pull_m'] <= -x1 + 1e-12, (r['worst_pull_m'], -x1)" "$TMP/s.json" "$TMP/m/metagame.json"
"$TOW" metagame --against $P --rounds 2 --evals 30 --out "$TMP/a" --no-plot --quiet --jobs 1 > /dev/null 2>&1
"$TOW" metagame --against $P --rounds 2 --evals 30 --out "$TMP/b" --no-plot --quiet --jobs 3 > /dev/null 2>&1
check "same seed, same table whatever --jobs" cmp -s "$TMP/a/rounds.csv" "$TMP/b/rounds.csv"
check "same seed, same designs whatever --jobs" diff -r "$TMP/a/population" "$TMP/b/population"
if command -v gnuplot > /dev/null; then
  check "metagame with its plot" "$TOW" metagame --against $P --rounds 2 --evals 20 --out "$TMP/p" --quiet
  [ -s "$TMP/p/margins.png" ] && [ -s "$TMP/p/margins.svg" ] && ok "margins plot written" || not_ok "margins plot written"
else
  skip_missing gnuplot 2 "metagame with its plot, margins plot written"
fi
check_exit "--help exits 0" 0 "$TOW" metagame --help
check_exit "unknown mode exits 2" 2 "$TOW" metagame --mode best --against $P --out "$TMP/x"
check_exit "zero rounds exits 2" 2 "$TOW" metagame --rounds 0 --against $P --out "$TMP/x"
check_exit "--validate is refused" 2 "$TOW" metagame --validate tests/heldout --against $P --out "$TMP/x"
[ ! -e "$TMP/x" ] && ok "no folder on a wrong call" || not_ok "no folder on a wrong call"
