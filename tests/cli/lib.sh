# lib.sh - helpers for command-line tests. Source it, then declare the
# number of checks with `plan N` (the TAP line "1..N"); each check prints
# "ok NAME" or "not ok NAME", and tests/run-all fails a script that prints
# more or fewer than its plan. A check that cannot run prints a skip line
# instead (skip, skip_missing), so it is counted and listed, never lost.
# TOW is the program under test; ROOT the repository; TMP a fresh folder
# (under the runner's TMPDIR).
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
TOW=${TOW:-$ROOT/bin/tow}
# A sanitizer report must abort (exit >= 128), never pass for an "illegal entry" exit 1.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-abort_on_error=1:print_stacktrace=1}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

_TOW_PLAN=0; _TOW_DONE=0
# plan N: this script prints N checks (ok, not ok or skip lines).
plan()   { _TOW_PLAN=$1; echo "1..$1"; }
ok()     { _TOW_DONE=$((_TOW_DONE + 1)); echo "ok $*"; }
not_ok() { _TOW_DONE=$((_TOW_DONE + 1)); echo "not ok $*"; }
# skip N WHY: N checks not run, each "ok # skip WHY" (counted as skipped).
skip()   { local n=$1 i; shift; for ((i = 0; i < n; i++)); do ok "# skip $*"; done; }
# skip_missing TOOL N WHAT: N checks that need TOOL, which is not installed.
# Under CI=true tests/run-all fails these for a tool scripts/install-deps
# installs (chromium, node, mpirun, jq, gnuplot, pdftotext, valgrind...).
skip_missing() { local tool=$1 n=$2; shift 2; skip "$n" "missing $tool: $*"; }
# skip_rest_missing TOOL WHAT: the rest of the plan needs TOOL; skip it and exit.
skip_rest_missing() { local tool=$1; shift
  skip_missing "$tool" $((_TOW_PLAN - _TOW_DONE)) "$*"; exit 0; }
# check NAME COMMAND...: passes when the command exits 0
check()  { local n=$1; shift; if "$@" >/dev/null 2>&1; then ok "$n"; else not_ok "$n"; fi; }
# check_exit NAME CODE COMMAND...: passes when the command exits with CODE
check_exit() { local n=$1 want=$2; shift 2; "$@" >/dev/null 2>&1; local got=$?
  if [ "$got" -eq "$want" ]; then ok "$n"; else not_ok "$n (exit $got, wanted $want)"; fi; }
# check_grep NAME PATTERN FILE: passes when FILE matches the extended regex
# eq NAME GOT WANTED: ok when the two strings are equal.
eq() { if [ "$2" = "$3" ]; then ok "$1"; else not_ok "$1 (got '$2', wanted '$3')"; fi; }
check_grep() { if grep -Eq -- "$2" "$3"; then ok "$1"; else not_ok "$1 (no /$2/ in $3)"; fi; }
