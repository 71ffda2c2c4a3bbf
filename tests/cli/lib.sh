# lib.sh - helpers for command-line tests. Source it; each check prints
# "ok NAME" or "not ok NAME" (tests/run-all counts them).
# TOW is the program under test; ROOT the repository; TMP a fresh folder.
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
TOW=${TOW:-$ROOT/bin/tow}
# A sanitizer report must abort (exit >= 128), never pass for an "illegal entry" exit 1.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-abort_on_error=1:print_stacktrace=1}
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

ok()     { echo "ok $*"; }
not_ok() { echo "not ok $*"; }
# check NAME COMMAND...: passes when the command exits 0
check()  { local n=$1; shift; if "$@" >/dev/null 2>&1; then ok "$n"; else not_ok "$n"; fi; }
# check_exit NAME CODE COMMAND...: passes when the command exits with CODE
check_exit() { local n=$1 want=$2; shift 2; "$@" >/dev/null 2>&1; local got=$?
  if [ "$got" -eq "$want" ]; then ok "$n"; else not_ok "$n (exit $got, wanted $want)"; fi; }
# check_grep NAME PATTERN FILE: passes when FILE matches the extended regex
check_grep() { if grep -Eq -- "$2" "$3"; then ok "$1"; else not_ok "$1 (no /$2/ in $3)"; fi; }
