#!/usr/bin/env bash
# The private optimized SUNDIALS (issue 27, docs/sundials.md): bin/tow says
# which SUNDIALS built it, links the private one statically when it is there,
# and gives the same bits as the same objects linked with Debian's library
# (TOW_SYSTEM_SUNDIALS: build/rel/sys/tow, one link, made by `make check`).
# Compared: a league of entries/ (45 matches, every x(1), bound and run
# count in results.json at 17 digits, so bit for bit), a free match with
# passive force on (pow and exp in the right-hand side) as a .mot file, and
# an isometric sweep. A second of work, nothing built here.
. "$(dirname "$0")/lib.sh"
plan 7
SYS=${TOW_SYSTEM_SUNDIALS:-$ROOT/build/rel/sys/tow}
export TOW_DATA_DIR=$ROOT/constraints

"$TOW" --version > "$TMP/version" 2>&1
check_grep "tow --version names the SUNDIALS that built it" '^SUNDIALS [0-9]' "$TMP/version"

if ! grep -q 'private' "$TMP/version"; then
  ok "bit identity with the system SUNDIALS # skip: bin/tow is built with the system library"
  exit 0
fi
if readelf -d "$TOW" | grep -q 'NEEDED.*libsundials'; then
  not_ok "the private SUNDIALS is linked statically (bin/tow needs a libsundials .so)"
else
  ok "the private SUNDIALS is linked statically"
fi
lib=$ROOT/build/sundials/lib/libsundials_arkode.a
if [ -f "$lib" ] && nm "$lib" 2> /dev/null | grep -q ' U __stack_chk_fail'; then
  ok "the private SUNDIALS has Debian's hardening (the stack protector)"
else
  not_ok "the private SUNDIALS has Debian's hardening (no __stack_chk_fail in $lib)"
fi

if [ -z "$SYS" ] || [ ! -x "$SYS" ]; then
  not_ok "bit identity with the system SUNDIALS (no TOW_SYSTEM_SUNDIALS program: run it from make check)"
  exit 0
fi
check_grep "the comparison program is linked with the system SUNDIALS" 'system' <("$SYS" --version)

# results.json without what names the run (date, command line, output folder)
strip() { grep -v '"date"\|"command"' "$1"; }
same() { # NAME FILE_A FILE_B
  if cmp -s "$2" "$3"; then ok "$1"; else not_ok "$1"; diff "$2" "$3" | head -5; fi
}
for p in priv sys; do
  prog=$TOW; [ $p = sys ] && prog=$SYS
  "$prog" league "$ROOT/entries" --out "$TMP/league_$p" --no-motion > /dev/null 2>&1
  strip "$TMP/league_$p/results.json" > "$TMP/league_$p.json"
  "$prog" simulate "$ROOT/examples/tug_of_war.msl" --out "$TMP/demo_$p.mot" > /dev/null 2>&1
  "$prog" isometric --ratios 0.5,4 --out "$TMP/iso_$p" > /dev/null 2>&1
done
if [ -s "$TMP/league_priv.json" ] && grep -q '"x1": ' "$TMP/league_priv.json"; then
  same "a league of entries/: every x(1) and verdict the same bits with either SUNDIALS" \
    "$TMP/league_priv.json" "$TMP/league_sys.json"
else
  not_ok "a league of entries/ ran (no results.json)"
fi
if [ -s "$TMP/demo_priv.mot" ]; then
  same "the lab's demo (passive force on): the same motion file with either SUNDIALS" \
    "$TMP/demo_priv.mot" "$TMP/demo_sys.mot"
else
  not_ok "the lab's demo ran (no .mot)"
fi
if [ -n "$(ls "$TMP/iso_priv" 2> /dev/null)" ] &&
   diff -r "$TMP/iso_priv" "$TMP/iso_sys" > /dev/null 2>&1; then
  ok "an isometric sweep: the same files with either SUNDIALS"
else
  not_ok "an isometric sweep: the same files with either SUNDIALS"
fi
