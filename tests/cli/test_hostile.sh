#!/usr/bin/env bash
# test_hostile.sh - entries written to break the engine (issue 8).
#
# 1. `tow check` on every file of tests/hostile/ gets the outcome and the
#    message its EXPECT line says, within 10 s, and never crashes (exit
#    0, 1 or 2; 124 is the time limit, >= 128 a signal).
# 2. The same for files too big to commit, made here: 20 MB, a million
#    points, 10,001 macros, 1,001 muscles, a 20-deep include chain, ...
# 3. Every fuzzer crasher kept in tests/fuzz/regressions/ runs clean.
# 4. A tournament over good entries plus all of the above completes, lists
#    the bad ones as disqualified, writes only inside --out, and its page
#    carries no student <script>.
# 5. Valgrind (when installed, and the program is not an ASan build): no
#    leak in `tow simulate` and `tow tournament`.
. "$(dirname "$0")/lib.sh"
plan 108
H=$ROOT/tests/hostile
LIMIT=10
# Under SANITIZE=1 a sanitizer report must not pass for exit 1 ("illegal").
export ASAN_OPTIONS=abort_on_error=1${ASAN_OPTIONS:+:$ASAN_OPTIONS}
export UBSAN_OPTIONS=abort_on_error=1:print_stacktrace=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}

# run_check FILE: runs tow check; sets RC and OUT (the output file).
run_check() {
  OUT=$TMP/check.out
  timeout "$LIMIT" "$TOW" check "$1" > "$OUT" 2>&1
  RC=$?
}

# judge NAME OUTCOME PATTERN: asserts RC and OUT against the expectation.
judge() {
  local name=$1 outcome=$2 pattern=$3 want
  case $outcome in
    error) want=2 ;; illegal) want=1 ;; warning|ok) want=0 ;;
    *) not_ok "$name: unknown outcome '$outcome' in EXPECT"; return ;;
  esac
  if [ "$RC" -eq 124 ]; then not_ok "$name: no answer within ${LIMIT} s"; return; fi
  if [ "$RC" -ge 128 ] || grep -qE 'Sanitizer|runtime error:' "$OUT"; then
    not_ok "$name: crashed (exit $RC)"; grep -m3 -E 'Sanitizer|runtime error:' "$OUT"; return
  fi
  if [ "$RC" -ne "$want" ]; then
    not_ok "$name: exit $RC, wanted $want ($outcome)"; head -4 "$OUT"; return
  fi
  if [ "$pattern" != "-" ] && ! grep -qF -- "$pattern" "$OUT"; then
    not_ok "$name: no message containing '$pattern'"; head -4 "$OUT"; return
  fi
  # a warning outcome must be reported as a warning, not only mentioned
  if [ "$outcome" = warning ] && ! grep -q '[1-9][0-9]* warning' "$OUT"; then
    not_ok "$name: no warning counted"; head -2 "$OUT"; return
  fi
  ok "$name: $outcome"
}

# ---- 1. the committed corpus ----
n=$(grep -c . "$H/EXPECT")
[ "$n" -ge 40 ] && ok "corpus has $n files (at least 40)" || not_ok "corpus has only $n files"
listed=$(awk '{print $1}' "$H/EXPECT" | sort)
present=$(cd "$H" && ls *.msl | sort)
[ "$listed" = "$present" ] && ok "EXPECT lists every .msl of the corpus" \
  || not_ok "EXPECT and the corpus differ: $(diff <(echo "$listed") <(echo "$present") | head -3)"
while read -r file outcome pattern; do
  [ -n "$file" ] || continue
  run_check "$H/$file"
  judge "$file" "$outcome" "$pattern"
done < "$H/EXPECT"

# Errors name the file (and the line where there is one).
run_check "$H/deep_parens.msl"
line=$(grep -n '^max_force' "$H/deep_parens.msl" | cut -d: -f1)
check_grep "the message names file:line" "deep_parens\.msl:$line: .*nested more than 100" "$OUT"

# ---- 2. made at test time ----
G=$TMP/gen
mkdir -p "$G"
base() { sed -n '1,/^deactivation_timeconstant [0-9]/p' "$H/crlf.msl" | tr -d '\r'; }
{ base; echo endmuscle; head -c 20000000 /dev/zero | tr '\0' ' '; } > "$G/big_20mb.msl"
{ base; echo 'beginexcitation time'; yes '(0,0)' | head -n 1000000; echo endexcitation; echo endmuscle; } \
  > "$G/million_points.msl"
{ for i in $(seq 0 10000); do echo "#define M$i $i"; done; base; echo endmuscle; } > "$G/many_macros.msl"
{ base; echo endmuscle; for i in $(seq 1000); do echo "beginmuscle m$i"; echo endmuscle; done; } \
  > "$G/many_muscles.msl"
{ base; echo endmuscle; for i in $(seq 1001); do echo "beginstepfunction f$i"; echo '(0,0)'; echo endstepfunction; done; } \
  > "$G/many_functions.msl"
for i in $(seq 1 20); do echo "#include \"chain$((i + 1)).inc\"" > "$G/chain$i.inc"; done
echo '/* the end of the chain */' > "$G/chain21.inc"
{ echo '#include "chain1.inc"'; base; echo endmuscle; } > "$G/include_chain.msl"
{ echo 'beginmuscle defaultmuscle'; echo begintendonforcelengthcurve; yes '(0,0)' | head -n 300000
  echo endtendonforcelengthcurve; echo endmuscle; base; echo endmuscle
  for i in $(seq 10); do echo "beginmuscle copy$i"; echo endmuscle; done; } > "$G/default_copies.msl"
{ base; yes 'no_such_keyword 1' | head -n 200000; echo endmuscle; } > "$G/warning_flood.msl"
{ base; yes 'max_force abc' | head -n 200000; echo endmuscle; } > "$G/error_flood.msl"
{ base; echo endmuscle; printf 'x %.0s' $(seq 2000) | fold -w 4000; echo; } > "$G/long_lines.msl"
# 1900 lines of 2000 "(": once quadratic (each "(" scanned the rest of its line)
{ base; echo 'beginexcitation time'; yes "$(printf '( %.0s' $(seq 2000))" | head -n 1900
  echo endexcitation; echo endmuscle; } > "$G/paren_flood.msl"
mkfifo "$G/fifo.msl"

gen_expect() {
  cat <<'EOF'
big_20mb.msl          error   larger than the limit of 8388608 bytes
million_points.msl    illegal 1000000 excitation points > 1000
many_macros.msl       error   more than 10000 different macros
many_muscles.msl      error   more than 1000 muscles in one file
many_functions.msl    error   more than 1000 functions in one file
include_chain.msl     error   includes nested more than 16 deep
default_copies.msl    error   more than 2000000 curve points
warning_flood.msl     warning more than 99 warnings: the rest are not shown
error_flood.msl       error   more than 99 errors: the rest are not shown
long_lines.msl        ok      -
paren_flood.msl       error   expected a number pair (x, y) in beginexcitation, found '( ( (
fifo.msl              error   is a FIFO (named pipe), not a file
EOF
}
while read -r file outcome pattern; do
  run_check "$G/$file"
  judge "$file (generated)" "$outcome" "$pattern"
  [ "$file" = warning_flood.msl ] && { [ "$(wc -l < "$OUT")" -lt 150 ] \
    && ok "a flood of warnings is cut short" || not_ok "a flood of warnings is cut short ($(wc -l < "$OUT") lines)"; }
done < <(gen_expect)

# ---- 3. fuzzer crashers ----
for f in "$ROOT"/tests/fuzz/regressions/*; do
  [ -f "$f" ] || continue
  run_check "$f"
  if [ "$RC" -le 2 ] && ! grep -qE 'Sanitizer|runtime error:' "$OUT"; then
    ok "fuzz regression $(basename "$f"): exit $RC"
  else not_ok "fuzz regression $(basename "$f"): exit $RC"; tail -3 "$OUT"; fi
done

# ---- 4. a tournament over good and hostile entries ----
T=$TMP/t
mkdir -p "$T/entries"
cp "$ROOT"/entries/sprinter.msl "$ROOT"/entries/feather.msl "$ROOT"/entries/steady.msl "$T/entries/"
cp "$H"/*.msl "$H"/*.inc "$T/entries/"
rm "$G/fifo.msl"        # a FIFO would only test the listing, which check covers
cp "$G"/*.msl "$G"/*.inc "$T/entries/"
echo 'max_force 1e9 TOP-SECRET-8f3a' > "$T/secret.txt"     # include_secret.msl wants it
(cd "$T" && find . -path ./out -prune -o -print | sort) > "$TMP/before.lst"
start=$(date +%s)
timeout 600 "$TOW" tournament "$T/entries" --out "$T/out" --jobs 2 > "$TMP/t.out" 2> "$TMP/t.err"
rc=$?
secs=$(( $(date +%s) - start ))
[ "$rc" -eq 0 ] && ok "tournament over good + hostile entries completes (${secs} s)" \
  || { not_ok "tournament over good + hostile entries completes (exit $rc)"; tail -5 "$TMP/t.err"; }
(cd "$T" && find . -path ./out -prune -o -print | sort) > "$TMP/after.lst"
cmp -s "$TMP/before.lst" "$TMP/after.lst" && ok "tournament writes nothing outside --out" \
  || not_ok "tournament writes nothing outside --out ($(diff "$TMP/before.lst" "$TMP/after.lst" | head -3))"

# Who should play: the legal files of the corpus and the three good entries.
legal_ids=$( { awk '$2 == "ok" || $2 == "warning" {print $1}' "$H/EXPECT"
               gen_expect | awk '$2 == "ok" || $2 == "warning" {print $1}'
               echo sprinter.msl; echo feather.msl; echo steady.msl; } | sort)
python3 - "$T/out/results.json" "$legal_ids" <<'EOF' && ok "results.json: legal entries play, every other file is disqualified with a reason" \
  || not_ok "results.json: legal entries play, every other file is disqualified with a reason"
import json, sys
d = json.load(open(sys.argv[1], encoding="utf-8"))
legal = set(sys.argv[2].split())
files = {e.get("file", "").rsplit("/", 1)[-1] for e in d["entrants"]}
dq = d["disqualified"]
assert all(x["reasons"] for x in dq), "a disqualification without a reason"
assert len(d["entrants"]) == len(legal), (len(d["entrants"]), len(legal), sorted(files))
assert d["champion"] is not None
EOF
if grep -q '<script>alert' "$T/out/index.html"; then not_ok "the page escapes <script> in names"
else ok "the page escapes <script> in names"; fi
[ "$(grep -o '<script' "$T/out/index.html" | wc -l)" -eq 2 ] \
  && ok "only the page's own two script elements" || not_ok "only the page's own two script elements"
! grep -rq 'TOP-SECRET' "$T/out" && ok "nothing outside the entries' folder leaks into the output" \
  || not_ok "nothing outside the entries' folder leaks into the output"

# ---- 5. valgrind ----
if ! command -v valgrind > /dev/null; then
  skip_missing valgrind 2 "the leak check of tow simulate and tow tournament"
elif ldd "$TOW" 2>/dev/null | grep -q 'libasan'; then
  skip 2 "valgrind not under ASan: $TOW is an ASan build (ASan finds leaks itself)"
else
  VG=(timeout 120 valgrind -q --leak-check=full --errors-for-leak-kinds=definite,indirect --error-exitcode=99)
  "${VG[@]}" "$TOW" simulate "$ROOT/examples/tug_of_war.msl" --out "$TMP/vg.mot" > "$TMP/vg1.out" 2>&1
  rc=$?
  [ "$rc" -eq 0 ] && ok "valgrind: tow simulate, no leak or error" \
    || { not_ok "valgrind: tow simulate (exit $rc)"; tail -15 "$TMP/vg1.out"; }
  "${VG[@]}" "$TOW" tournament "$ROOT/entries" --out "$TMP/vgo" --jobs 1 > "$TMP/vg2.out" 2>&1
  rc=$?
  [ "$rc" -eq 0 ] && ok "valgrind: tow tournament, no leak or error" \
    || { not_ok "valgrind: tow tournament (exit $rc)"; tail -15 "$TMP/vg2.out"; }
fi
