#!/usr/bin/env bash
# test_names.sh - names that cannot attack or deceive (issue 22, item 6),
# and a file's lines kept on the lab report's page (issue 23).
#
# The reproducers: a file named "ESC[2J ESC]0;pwned BEL bad.msl" cleared the
# screen and set the window title in `tow check DIR` and in the "does not
# play" lines of tournament and league; muscle names with C1 controls
# (U+009B, an 8-bit CSI) were printed raw by check, in disqualification
# reasons and in bracket.txt; U+202E showed "lsm.live" for "evil.msl" and
# "exe.png" for "gnp.exe"; "аlice.msl" (Cyrillic а) looks exactly like
# "alice.msl". No control byte may reach stdout, stderr or bracket.txt, and
# the look-alikes are noted.
. "$(dirname "$0")/lib.sh"
plan 19
cd "$ROOT" || exit 1

H=constraints/house.msl
D=$TMP/e
mkdir -p "$D"
ESC=$(printf '\033')
ESCNAME=$(printf '\033[2J\033]0;pwned\007 bad')
RLO=$(printf '\342\200\256')           # U+202E RIGHT-TO-LEFT OVERRIDE
CSI8=$(printf '\302\233')              # U+009B, the 8-bit CSI, in UTF-8
cp "$H" "$D/$ESCNAME.msl"                                              # legal, hostile file name
sed 's/^max_force  *350.0/max_force 3500/' "$H" > "$D/${ESCNAME}2.msl"   # illegal: does not play
cp "$H" "$D/${RLO}lsm.live.msl"                                        # shows as "evil.msl"
sed "s/^beginmuscle house/beginmuscle ${RLO}gnp.exe/" "$H" > "$D/rlo_muscle.msl"
sed "s/^beginmuscle house/beginmuscle c1${CSI8}2J/" "$H" > "$D/c1_muscle.msl"
# Two muscles, the second named with a C1 control.
{ cat "$H"; sed -n '/^beginmuscle house/,/^endmuscle/p' "$H" | sed "s/^beginmuscle house/beginmuscle x${CSI8}2J/"; } \
  > "$D/two_c1.msl"
cp "$H" "$D/alice.msl"
cp "$H" "$D/$(printf '\320\260')lice.msl"                             # Cyrillic а

# no_controls NAME FILE...: no C0 (but newline and tab), DEL, C1 (raw or
# UTF-8) or bidi control in any of the files.
no_controls() {
  local n=$1; shift
  if LC_ALL=C grep -qaP '[\x00-\x08\x0b-\x1f\x7f]|\xc2[\x80-\x9f]|(^|[\x00-\x7f])[\x80-\x9f]|\xe2\x80[\x8e\x8f\xaa-\xae]|\xe2\x81[\xa6-\xa9]' "$@"; then
    not_ok "$n"
  else
    ok "$n"
  fi
}

# ---- tow check DIR ----
"$TOW" check "$D" > "$TMP/check.out" 2> "$TMP/check.err"
no_controls "check DIR: no control byte of a name reaches the terminal" "$TMP/check.out" "$TMP/check.err"
check_grep "check DIR: the hostile file name shown quoted, controls visible" \
  "^'$D/\?\[2J\?\]0;pwned\? bad\.msl': house: legal" "$TMP/check.out"
check_grep "check DIR: U+202E in a file name replaced" "'$D/\?lsm\.live\.msl'" "$TMP/check.out"
# A muscle name with a C1 or bidi control is refused by the reader (as one
# with ESC always was), with the file and line.
check_grep "check DIR: a C1 control in a muscle name is refused" \
  "^$D/c1_muscle\.msl:[0-9]+: muscle name contains a control character" "$TMP/check.out"
check_grep "check DIR: so is U+202E in a muscle name" \
  "^$D/rlo_muscle\.msl:[0-9]+: muscle name contains a control character" "$TMP/check.out"
check_grep "check DIR: and in the second muscle of a file" \
  "^$D/two_c1\.msl:[0-9]+: muscle name contains a control character" "$TMP/check.out"

# ---- tournament and league ----
"$TOW" tournament "$D" --out "$TMP/t" > "$TMP/t.out" 2> "$TMP/t.err"
rc=$?
[ "$rc" -eq 0 ] && ok "tournament over the hostile folder runs" || not_ok "tournament runs (exit $rc)"
no_controls "tournament: nothing of a name reaches stdout, stderr or bracket.txt" \
  "$TMP/t.out" "$TMP/t.err" "$TMP/t/bracket.txt"
check_grep "tournament: the 'does not play' line names the file quoted and cleaned" \
  "^tow tournament: '\?\[2J\?\]0;pwned\? bad2\.msl' does not play$" "$TMP/t.err"
check_grep "tournament: bracket.txt says why the C1 name does not play" \
  "c1_muscle\.msl:[0-9]+: unreadable: muscle name contains a control character" "$TMP/t/bracket.txt"
check_grep "tournament: the look-alike files are a note in the log" \
  "^tow tournament: note: files 'alice\.msl' \(alice\), '$(printf '\320\260')lice\.msl' \(__lice\) look alike" "$TMP/t.err"
check_grep "tournament: and in bracket.txt's notes" "^  - files 'alice\.msl' \(alice\), '$(printf '\320\260')lice\.msl' \(__lice\) look alike" "$TMP/t/bracket.txt"
check_grep "tournament: printed with the bracket" "^Notes \(" "$TMP/t.out"
if grep -q "look alike" "$TMP/t/bracket.txt" && ! grep -q "'house'.*look alike" "$TMP/t/bracket.txt"; then
  ok "tournament: equal names alone are no look-alikes"
else
  not_ok "tournament: equal names alone are no look-alikes"
fi
"$TOW" league "$D" --out "$TMP/l" > "$TMP/l.out" 2> "$TMP/l.err"
no_controls "league: nothing of a name reaches stdout or stderr" "$TMP/l.out" "$TMP/l.err" "$TMP/l/bracket.txt"
check_grep "league: the 'does not play' line quoted and cleaned" \
  "^tow league: '\?\[2J\?\]0;pwned\? bad2\.msl' does not play$" "$TMP/l.err"

# ---- tow submit of a hostile name ----
mkdir -p "$TMP/s"
"$TOW" submit "$D/${ESCNAME}2.msl" --to "$TMP/s" --as x > "$TMP/s.out" 2> "$TMP/s.err"
no_controls "submit: the refused file's name reaches the terminal cleaned" "$TMP/s.out" "$TMP/s.err"
check_grep "submit: nothing stored, the file quoted" "bad2\.msl': nothing stored$" "$TMP/s.out"

# ---- the lab report's appendix keeps the file's lines (issue 23) ----
"$TOW" report "$H" --out "$TMP/r" --no-pdf > /dev/null 2>&1
python3 - "$TMP/r/lab_report.html" "$H" <<'EOF' && ok "lab report: the appendix shows the muscle file line by line" \
  || not_ok "lab report: the appendix shows the muscle file line by line"
import html, re, sys
page = open(sys.argv[1], encoding="utf-8").read()
m = re.search(r'<pre class="msl">(.*?)</pre>', page, re.S)
assert m, "no appendix"
shown = html.unescape(m.group(1))
assert shown == open(sys.argv[2], encoding="utf-8").read(), "the appendix is not the file"
EOF
