#!/usr/bin/env bash
# test_mpi.sh - bin/tow-mpi (issue 16): the MPI backend's own test under
# mpirun with 1, 2, 3 and 5 ranks (oversubscribed on a small machine), then
# tow-mpi league, tournament, design and metagame against plain tow: results.json (every
# field but the date and the command line), bracket.txt, the motion files,
# stdout and the log lines identical for 2 and 3 ranks; a league with an
# entry that cannot be simulated (the failure rule, wherever it is played);
# more ranks than matches; a failure only rank 0 sees (the output folder)
# ends every rank with rank 0's status; a command without batches runs once.
# Every check is skipped ("ok # skip missing mpirun: ...", one line each,
# as many as the plan) where mpirun or bin/tow-mpi is missing.
. "$(dirname "$0")/lib.sh"
plan 96

TOW_MPI=${TOW_MPI:-}
TOW_MPI_TEST=${TOW_MPI_TEST:-}
command -v mpirun > /dev/null 2>&1 \
  || skip_rest_missing mpirun "tow-mpi tests (install Open MPI: openmpi-bin)"
[ -n "$TOW_MPI" ] && [ -x "$TOW_MPI" ] \
  || skip_rest_missing mpicc "tow-mpi tests: bin/tow-mpi was not built (libopenmpi-dev)"
# mpirun refuses root unless told; the test containers run as root.
if [ "$(id -u)" -eq 0 ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
fi
# Quiet Open MPI on small machines: no complaint about unused transports.
export OMPI_MCA_btl_base_warn_component_unused=0
# Under the sanitizers Open MPI's own allocations look like leaks.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1}:detect_leaks=0
mpi() { local n=$1; shift; mpirun -n "$n" --oversubscribe "$@"; }

# ---- The backend against the thread pool, byte for byte ----
if [ -n "$TOW_MPI_TEST" ] && [ -x "$TOW_MPI_TEST" ]; then
  for n in 1 2 3 5; do
    out=$(mpi "$n" "$TOW_MPI_TEST" 2> "$TMP/backend$n.err"); rc=$?
    echo "$out" | grep -E '^(not )?ok '
    [ "$rc" -eq 0 ] && ok "backend test exits 0 with $n ranks" \
      || { not_ok "backend test exits 0 with $n ranks (exit $rc)"; tail -5 "$TMP/backend$n.err"; }
  done
  mpi 2 "$TOW_MPI_TEST" diverge > "$TMP/div.out" 2> "$TMP/div.err"; rc=$?
  [ "$rc" -ne 0 ] && grep -q 'the ranks were given different batches' "$TMP/div.err" \
    && ! grep -q '^not ok' "$TMP/div.out" \
    && ok "ranks given different batches are stopped with a message" \
    || not_ok "ranks given different batches are stopped with a message (exit $rc)"
else
  skip_missing mpicc 57 "the backend's own test: it was not built (libopenmpi-dev)"
fi

# ---- A field: the sample entries, variants, and one that cannot be simulated ----
E=$ROOT/entries
D=$TMP/entries
mkdir -p "$D"
cp "$E"/*.msl "$D/"
for f in 300 320 340; do
  sed "s/^beginmuscle steady/beginmuscle steady$f/; s/^max_force 350 /max_force $f /" \
      "$E/steady.msl" > "$D/steady$f.msl"
done
# Damping is free under these rules; at 1e-300 the fiber velocity
# overflows, no attempt reaches t = 1 s and the failure rule decides.
sed 's/^damping .*/damping off/' "$ROOT/constraints/rules.txt" > "$TMP/rules.txt"
sed 's/^beginmuscle steady/beginmuscle broken/; /^endmuscle/i damping 1e-300' "$E/steady.msl" \
    > "$D/broken.msl"

# results.json without what names the run rather than its results.
strip() { python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("date", "command"):
    d.pop(k, None)
print(json.dumps(d, sort_keys=True, indent=1))' "$1"; }
# the log with the output folder's name taken out
log() { sed "s|$2|OUT|g" "$1"; }

compare() { # NAME SERIAL_DIR MPI_DIR SERIAL_STEM MPI_STEM
  local name=$1 s=$2 m=$3
  cmp -s <(strip "$s/results.json") <(strip "$m/results.json") \
    && ok "$name: results.json equals the serial one" \
    || { not_ok "$name: results.json equals the serial one"; diff <(strip "$s/results.json") <(strip "$m/results.json") | head -10; }
  cmp -s "$s/bracket.txt" "$m/bracket.txt" && ok "$name: bracket.txt equals the serial one" \
    || not_ok "$name: bracket.txt equals the serial one"
  if [ -d "$s/matches" ]; then
    diff -r -q "$s/matches" "$m/matches" > /dev/null && [ -n "$(ls "$s/matches")" ] \
      && ok "$name: every motion file equals the serial one" \
      || not_ok "$name: every motion file equals the serial one"
  fi
  cmp -s "$4.out" "$5.out" && ok "$name: stdout printed once, as the serial run prints it" \
    || not_ok "$name: stdout printed once, as the serial run prints it"
  cmp -s <(log "$4.err" "$s") <(log "$5.err" "$m") \
    && ok "$name: each log line once, as the serial run logs it" \
    || { not_ok "$name: each log line once, as the serial run logs it"; diff <(log "$4.err" "$s") <(log "$5.err" "$m") | head; }
}

for cmd in league tournament; do
  "$TOW" "$cmd" "$D" --rules "$TMP/rules.txt" --out "$TMP/$cmd.s" --jobs 1 \
      > "$TMP/$cmd.s.out" 2> "$TMP/$cmd.s.err"
  src=$?
  for n in 2 3; do
    mpi "$n" "$TOW_MPI" "$cmd" "$D" --rules "$TMP/rules.txt" --out "$TMP/$cmd.$n" \
        > "$TMP/$cmd.$n.out" 2> "$TMP/$cmd.$n.err"
    rc=$?
    [ "$rc" -eq "$src" ] && [ "$rc" -eq 0 ] && ok "$cmd on $n ranks exits as the serial run (0)" \
      || not_ok "$cmd on $n ranks exits as the serial run (exit $rc, serial $src)"
    compare "$cmd on $n ranks" "$TMP/$cmd.s" "$TMP/$cmd.$n" "$TMP/$cmd.s" "$TMP/$cmd.$n"
  done
done

python3 -c '
import json, sys
d = json.load(open(sys.argv[1]))
bad = [m for m in d["matches"] if "broken" in (m["left"], m["right"])]
assert len(bad) == len(d["entrants"]) - 1, len(bad)
assert all(not m["ok"] and m["failure"] for m in bad), bad[0]
' "$TMP/league.3/results.json" \
  && ok "the entry that cannot be simulated: every match of it decided by the failure rule" \
  || not_ok "the entry that cannot be simulated: every match of it decided by the failure rule"

# ---- A design search and a metagame: the same files for a fixed seed ----
# A small budget against the sample entries: every batch of the search
# (starts, halving, local runs, sensitivity) goes through the ranks.
mkdir -p "$TMP/field"
cp "$E"/steady.msl "$E"/sprinter.msl "$E"/feather.msl "$TMP/field/"
# The file names its own path in its comment: each run writes d.msl in its folder.
mkdir -p "$TMP/design.s" "$TMP/design.2" "$TMP/design.3"
"$TOW" design --against "$TMP/field" --evals 60 --local-starts 2 --seed 3 --quiet \
    --out "$TMP/design.s/d.msl" > "$TMP/design.s.out" 2> "$TMP/design.s.err"
src=$?
for n in 2 3; do
  mpi "$n" "$TOW_MPI" design --against "$TMP/field" --evals 60 --local-starts 2 --seed 3 \
      --quiet --out "$TMP/design.$n/d.msl" > "$TMP/design.$n.out" 2> "$TMP/design.$n.err"
  rc=$?
  [ "$rc" -eq 0 ] && [ "$src" -eq 0 ] && cmp -s "$TMP/design.s/d.msl" "$TMP/design.$n/d.msl" \
    && ok "design on $n ranks writes the serial run's .msl byte for byte" \
    || { not_ok "design on $n ranks writes the serial run's .msl byte for byte (exit $rc, serial $src)"; tail -3 "$TMP/design.$n.err"; }
done
"$TOW" metagame --against "$TMP/field" --rounds 2 --evals 40 --local-starts 2 --seed 3 \
    --no-plot --quiet --out "$TMP/meta.s" > /dev/null 2> "$TMP/meta.s.err"
src=$?
mpi 2 "$TOW_MPI" metagame --against "$TMP/field" --rounds 2 --evals 40 --local-starts 2 \
    --seed 3 --no-plot --quiet --out "$TMP/meta.2" > /dev/null 2> "$TMP/meta.2.err"
rc=$?
[ "$rc" -eq 0 ] && [ "$src" -eq 0 ] && diff -r -q "$TMP/meta.s/population" "$TMP/meta.2/population" > /dev/null \
  && cmp -s "$TMP/meta.s/rounds.csv" "$TMP/meta.2/rounds.csv" \
  && [ -z "$(find "$TMP/meta.2" "$TMP/design.2" "$TMP/design.3" -name '*~*')" ] \
  && ok "metagame on 2 ranks: the same population files and rounds table, written once (no backups)" \
  || { not_ok "metagame on 2 ranks: the same population files and rounds table (exit $rc, serial $src)"; tail -3 "$TMP/meta.2.err"; }

# ---- More ranks than matches: two entries, one match, five ranks ----
mkdir -p "$TMP/two"
cp "$E/steady.msl" "$E/sprinter.msl" "$TMP/two/"
"$TOW" league "$TMP/two" --out "$TMP/two.s" --seeding name > "$TMP/two.s.out" 2> "$TMP/two.s.err"
mpi 5 "$TOW_MPI" league "$TMP/two" --out "$TMP/two.5" --seeding name \
    > "$TMP/two.5.out" 2> "$TMP/two.5.err"
rc=$?
[ "$rc" -eq 0 ] && ok "five ranks, one match: exit 0" || not_ok "five ranks, one match: exit $rc"
compare "five ranks, one match" "$TMP/two.s" "$TMP/two.5" "$TMP/two.s" "$TMP/two.5"

# ---- A failure only rank 0 sees: the output folder is the entries folder ----
timeout 120 mpirun -n 3 --oversubscribe "$TOW_MPI" league "$TMP/two" --out "$TMP/two" \
    > /dev/null 2> "$TMP/same.err"
rc=$?
[ "$rc" -eq 1 ] && [ "$(grep -c 'is the entries folder' "$TMP/same.err")" -eq 1 ] \
  && ok "rank 0 cannot open the output folder: every rank stops, exit 1, said once" \
  || not_ok "rank 0 cannot open the output folder: every rank stops, exit 1, said once (exit $rc)"

# ---- tow report: every rank studies (its matches are batches), rank 0 writes ----
# The same relative --out from the same place, so the command line in the
# page is the same too; the date follows SOURCE_DATE_EPOCH.
( cd "$TMP" && SOURCE_DATE_EPOCH=946684800 "$TOW" report "$ROOT/entries/sprinter.msl" \
    --out rep --no-pdf > rep.s.out 2>&1; echo $? > rep.s.rc; mv rep rep.s )
for n in 2 3; do
  ( cd "$TMP" && SOURCE_DATE_EPOCH=946684800 mpirun -n "$n" --oversubscribe "$TOW_MPI" report \
      "$ROOT/entries/sprinter.msl" --out rep --no-pdf > "rep.$n.out" 2>&1; echo $? > "rep.$n.rc"
    mv rep "rep.$n" )
  [ "$(cat "$TMP/rep.$n.rc")" = "$(cat "$TMP/rep.s.rc")" ] && cmp -s "$TMP/rep.s.out" "$TMP/rep.$n.out" \
    && diff -r "$TMP/rep.s" "$TMP/rep.$n" > /dev/null \
    && ok "report on $n ranks: the serial run's files byte for byte, printed once, same exit" \
    || not_ok "report on $n ranks: the serial run's files byte for byte, printed once, same exit"
done

# ---- A command without batches: rank 0 runs it alone ----
"$TOW" check "$D" --rules "$TMP/rules.txt" > "$TMP/check.s.out" 2>&1; src=$?
mpi 3 "$TOW_MPI" check "$D" --rules "$TMP/rules.txt" > "$TMP/check.3.out" 2>&1; rc=$?
[ "$rc" -eq "$src" ] && cmp -s "$TMP/check.s.out" "$TMP/check.3.out" \
  && ok "tow-mpi check prints once what tow check prints, same exit status" \
  || not_ok "tow-mpi check prints once what tow check prints, same exit status"

# ---- bin/tow knows nothing of MPI ----
if command -v ldd > /dev/null 2>&1; then
  ! ldd "$TOW" | grep -qi 'libmpi' && ok "bin/tow does not link MPI" || not_ok "bin/tow does not link MPI"
else
  skip 1 "no ldd: bin/tow does not link MPI"
fi
