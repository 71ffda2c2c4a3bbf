# test_design.sh - `tow design` from the command line: the written entry
# passes `tow check`, a seed gives the same bytes, the report and JSON say
# what the file says, a start that breaks the rules is repaired, and wrong
# calls fail with a message. Small budgets against the house muscle only.
. "$(dirname "$0")/lib.sh"
plan 46
cd "$ROOT" || exit 1
H=constraints/house.msl

# ---- the entry is legal ----
check "design runs"  "$TOW" design --evals 40 --against "$H" --out "$TMP/d.msl" --quiet
check "designed entry passes tow check" "$TOW" check "$TMP/d.msl"
check_grep "comment gives the pull against each opponent" "^ +house +[-+][0-9.]+( [-+][0-9.]+)? +(won|lost)$" "$TMP/d.msl"
check_grep "comment names the seed and the budget" "Seed 1, budget 40 evaluations" "$TMP/d.msl"
check_grep "comment says how it was found" "How it was found: " "$TMP/d.msl"

# ---- determinism: same seed, same bytes (also with another thread count) ----
# (the file names itself, so the copies go to folders of their own)
mkdir "$TMP/a" "$TMP/b" "$TMP/c"
"$TOW" design --evals 40 --against "$H" --out "$TMP/a/d.msl" --quiet >/dev/null 2>&1
"$TOW" design --evals 40 --against "$H" --out "$TMP/b/d.msl" --quiet --jobs 1 >/dev/null 2>&1
check "same seed gives a byte-identical file" cmp -s "$TMP/a/d.msl" "$TMP/b/d.msl"
# a budget large enough for the random global stage (ISRES) to run
"$TOW" design --evals 600 --global 0.15 --against "$H" --out "$TMP/a/g.msl" --quiet --seed 5 >/dev/null 2>&1
"$TOW" design --evals 600 --global 0.15 --against "$H" --out "$TMP/b/g.msl" --quiet --seed 5 --jobs 1 >/dev/null 2>&1
check_grep "global stage ran" "Global stage: NLopt ISRES" "$TMP/a/g.msl"
check "same seed, byte-identical after ISRES" cmp -s "$TMP/a/g.msl" "$TMP/b/g.msl"

# ---- the report: the file's own score, JSON that parses ----
"$TOW" design --evals 40 --against "$H" --out "$TMP/j.msl" --quiet --json > "$TMP/j.json" 2>"$TMP/j.err"
check "json parses" python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$TMP/j.json"
check "json is legal and evals within budget" python3 -c "
import json,sys; d=json.load(open(sys.argv[1]))
assert d['legal'] and d['evals'] <= 40 and len(d['opponents']) == 1
assert len(d['sensitivity']) == len(d['unrounded_variables']) == 16" "$TMP/j.json"
# The JSON's variables are the written file's, value for value (the file is
# what plays), beside the search's own before rounding.
check "json variables are the written file's" python3 -c "
import json, re, sys
d = json.load(open(sys.argv[1])); msl = open(sys.argv[2]).read()
def val(k): return float(re.search(r'^' + k + r'[ \t]+(\S+)', msl, re.M).group(1))
v = d['variables']
assert len(v) == 7, v
for key, word in [('F0_N', 'max_force'), ('l0_m', 'optimal_fiber_length'),
                  ('lsT_m', 'tendon_slack_length'), ('alpha0_deg', 'pennation_angle'),
                  ('tau_act_s', 'activation_timeconstant'),
                  ('tau_deact_s', 'deactivation_timeconstant')]:
    assert v[key] == val(word), (key, v[key], val(word))
assert abs(v['vmax_per_s'] * val('timescale') - 1) < 1e-12, (v['vmax_per_s'], val('timescale'))
assert any(d['unrounded_variables'][k] != v[k] for k in v), 'nothing was rounded'
" "$TMP/j.json" "$TMP/j.msl"
# The pull the report claims is what tow simulate finds for the written file.
claimed=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['opponents'][0]['pull_m'])" "$TMP/j.json")
"$TOW" simulate "$TMP/j.msl" "$H" --passive off --out - --json > "$TMP/sim.json" 2>/dev/null
check "claimed pull matches tow simulate" python3 -c "
import json,sys; x1=json.load(open(sys.argv[1]))['x1']
assert abs(-x1 - float(sys.argv[2])) < 1e-6, (x1, sys.argv[2])" "$TMP/sim.json" "$claimed"

# ---- text report: sensitivity table and progress line ----
"$TOW" design --evals 40 --against "$H" --out "$TMP/t.msl" > "$TMP/t.txt" 2>"$TMP/t.err"
check_grep "sensitivity table printed" "^  F0_N +[0-9.e+-]+ " "$TMP/t.txt"
check_grep "progress on stderr" "design: +[0-9]+/40 evaluations" "$TMP/t.err"

# ---- an illegal start is repaired ----
sed -e 's/^max_force .*/max_force 700/' -e 's/^timescale .*/timescale 0.1/' \
    -e "s/^(0.5, 1.0)/(0.2, 1.0)/" "$H" > "$TMP/greedy.msl"
check_exit "the start really breaks the rules" 1 "$TOW" check "$TMP/greedy.msl"
check "design from an illegal start" "$TOW" design --evals 40 --against "$H" --start "$TMP/greedy.msl" --out "$TMP/g.msl" --quiet
check "its answer passes tow check" "$TOW" check "$TMP/g.msl"
check_grep "the given start is listed" "given start" "$TMP/g.msl"

# ---- wrong calls ----
check_exit "unknown objective exits 2"  2 "$TOW" design --objective best --against "$H" --out "$TMP/x.msl"
check_exit "zero evals exits 2"         2 "$TOW" design --evals 0 --against "$H" --out "$TMP/x.msl"
check_exit "bad name exits 2"           2 "$TOW" design --name "a b" --against "$H" --out "$TMP/x.msl"
check_exit "missing opponent exits 2"   2 "$TOW" design --evals 10 --against "$TMP/none.msl" --out "$TMP/x.msl"
check_exit "--help exits 0"             0 "$TOW" design --help
[ ! -e "$TMP/x.msl" ] && ok "no file written on a wrong call" || not_ok "no file written on a wrong call"

# ---- issue 13: families, validation, the plot, shape options ----
check "grid family runs" "$TOW" design --family grid --slots 8 --evals 30 --against "$H" --out "$TMP/grid.msl" --quiet
check "grid design passes tow check" "$TOW" check "$TMP/grid.msl"
check_grep "its comment names the family" "family grid" "$TMP/grid.msl"
check_exit "a shape option of another family exits 2" 2 "$TOW" design --family train --slots 8 --against "$H" --out "$TMP/x.msl"
check_exit "too many variants exits 2" 2 "$TOW" design --variants 99 --against "$H" --out "$TMP/x.msl"
"$TOW" design --evals 30 --against "$H" --validate tests/heldout --out "$TMP/v.msl" --quiet --json > "$TMP/v.json" 2>/dev/null
check "validation is reported against every held-out entry" python3 -c "
import json,sys; d=json.load(open(sys.argv[1])); v=d['validation']
assert v['count'] == 14 and len(v['opponents']) == 14 and 0 <= v['wins'] <= 14
assert min(o['pull_m'] for o in v['opponents']) == v['worst_pull_m']" "$TMP/v.json"
check_grep "the comment holds the validation" "Validation \(never trained on\): [0-9]+ of 14 won" "$TMP/v.msl"
# The validation pull is what tow simulate finds for the written file.
vp=$(python3 -c "import json,sys; o=json.load(open(sys.argv[1]))['validation']['opponents'][0]; print(o['pull_m'])" "$TMP/v.json")
"$TOW" simulate "$TMP/v.msl" tests/heldout/hx01_metronome.msl --passive off --out - --json > "$TMP/vs.json" 2>/dev/null
check "validation pull matches tow simulate" python3 -c "
import json,sys; x1=json.load(open(sys.argv[1]))['x1']
assert abs(-x1 - float(sys.argv[2])) < 1e-6, (x1, sys.argv[2])" "$TMP/vs.json" "$vp"
if command -v gnuplot > /dev/null; then
  check "sensitivity plot" "$TOW" design --evals 30 --against "$H" --out "$TMP/p.msl" --plot "$TMP/sens" --quiet
  [ -s "$TMP/sens.png" ] && [ -s "$TMP/sens.svg" ] && ok "plot files written" || not_ok "plot files written"
else
  skip_missing gnuplot 2 "sensitivity plot, plot files written"
fi

# ---- issue 23 item 5: a design a student can defend ----
"$TOW" design --evals 40 --against "$H" --out "$TMP/r.msl" --json --quiet > "$TMP/r.json" 2>/dev/null
# Every number outside the comment has at most 4 significant digits.
sig_ok() { python3 - "$1" "$2" <<'PY'
import re, sys
text = open(sys.argv[1]).read(); most = int(sys.argv[2])
body = re.sub(r'/\*.*?\*/', ' ', text, flags=re.S)
nums = re.findall(r'(?<![\w.])[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?', body)
assert nums, "no numbers"
def sig(n):
    m = re.sub(r'[eE].*', '', n).lstrip('+-').replace('.', '').lstrip('0')
    return len(m.rstrip('0')) if '.' not in n else len(m)
bad = [n for n in nums if sig(n) > most]
assert not bad, bad
PY
}
sig_ok "$TMP/r.msl" 4 && ok "every value written with at most 4 significant digits" || not_ok "every value written with at most 4 significant digits"
check "the rounded file passes tow check" "$TOW" check "$TMP/r.msl"
check "json: the written file's worst pull is its smallest pull, beside the unrounded one" python3 -c "
import json,sys; d=json.load(open(sys.argv[1])); o=d['opponents']; w=d['written']
assert d['worst_pull_m'] == min(x['pull_m'] for x in o)
assert d['unrounded_worst_pull_m'] == min(x['unrounded_pull_m'] for x in o)
assert w['digits'] >= 4 and 1 <= w['excitation_points'] <= w['search_excitation_points']
assert len(d['excitation']) == w['excitation_points']
# fewer points only within the tolerance: 1 % of the unrounded score, at least the 1e-6 m tie band
assert w['tolerance_m'] >= max(0.01 * abs(d['unrounded_worst_pull_m']), 1e-6) * (1 - 1e-12)
if w['within_tolerance']:
    assert d['worst_pull_m'] >= d['unrounded_worst_pull_m'] - w['tolerance_m']" "$TMP/r.json"
points=$(sed -n '/^beginexcitation/,/^endexcitation/p' "$TMP/r.msl" | grep -c '^(')
want=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['written']['excitation_points'])" "$TMP/r.json")
[ "$points" -eq "$want" ] && ok "the file holds the excitation points the report says ($points)" || not_ok "file has $points points, report says $want"
# The comment: sentences a student reads, no line past 80 columns, not a machine dump.
awk '/^\/\*/{c=1} c{print} /\*\//{exit}' "$TMP/r.msl" > "$TMP/r.comment"
lines=$(wc -l < "$TMP/r.comment"); long=$(awk 'length > 80' "$TMP/r.comment" | wc -l)
[ "$lines" -le 60 ] && [ "$long" -eq 0 ] && ok "comment: $lines lines, none past 80 columns" || not_ok "comment: $lines lines, $long past 80 columns"
check_grep "comment says why l0 and F0 (the volume cap)" "shorter\$|shorter fibers allow more force" "$TMP/r.comment"
check_grep "comment says the rounding and that the file was judged again" "rounded to 4 significant digits" "$TMP/r.comment"
# The terminal: every note whole and at 4 digits (no 17-digit inputs).
"$TOW" design --evals 40 --against "$H" --out "$TMP/r2.msl" --quiet > "$TMP/r2.txt" 2>&1
grep -E '^  [A-Za-z0-9_]+ [-+]5 %: ' "$TMP/r2.txt" > "$TMP/notes.txt"
if [ -s "$TMP/notes.txt" ] && ! grep -Eq '[0-9]\.?[0-9]{6,}' "$TMP/notes.txt" && ! grep -q '(' "$TMP/notes.txt"; then
  ok "sensitivity notes whole, at 4 digits"; else not_ok "sensitivity notes: $(head -3 "$TMP/notes.txt")"; fi
check_grep "terminal shows the margin as written beside the unrounded one" "^as written: every value to 4 significant digits, .* worst pull [-+][0-9.e-]+ mm, before rounding [-+][0-9.e-]+ mm" "$TMP/r2.txt"
"$TOW" design --evals 40 --against "$H" --out "$TMP/r6.msl" --digits 6 --quiet > /dev/null 2>&1
sig_ok "$TMP/r6.msl" 6 && ok "--digits 6: at most 6 significant digits" || not_ok "--digits 6: at most 6 significant digits"
check_exit "--digits 0 exits 2" 2 "$TOW" design --digits 0 --against "$H" --out "$TMP/x.msl"
if command -v gnuplot > /dev/null; then
  "$TOW" design --evals 30 --against "$H" --out "$TMP/p2.msl" --plot "$TMP/sens2" --quiet > /dev/null 2>&1
  check_grep "sens plot labels a move that cannot be played (bound or illegal)" '>(bound|illegal)<' "$TMP/sens2.svg"
else
  skip_missing gnuplot 1 "sens plot labels a move that cannot be played"
fi
