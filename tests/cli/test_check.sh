# test_check.sh - `tow check` and `tow submit` from the command line:
# exit codes, messages with file:line, rules as data, and submissions that
# are refused, stored atomically and never lose an earlier one.
. "$(dirname "$0")/lib.sh"
plan 73
R=$ROOT/tests/rules
cd "$ROOT" || exit 1

# ---- tow check: exit codes ----
check_exit "check house legal exits 0"          0 "$TOW" check constraints/house.msl
check_exit "check boundary entry exits 0"       0 "$TOW" check "$R/tau_gap_pass.msl"
check_exit "check illegal exits 1"              1 "$TOW" check "$R/volume_fail.msl"
check_exit "check unreadable exits 2"           2 "$TOW" check "$R/unreadable_fail.msl"
check_exit "check missing file exits 2"         2 "$TOW" check "$TMP/none.msl"
check_exit "check unreadable wins over illegal" 2 "$TOW" check "$R/volume_fail.msl" "$R/unreadable_fail.msl"
check_exit "check no argument exits 2"          2 "$TOW" check
check_exit "check bad option exits 2"           2 "$TOW" check --frobnicate constraints/house.msl
check_exit "check --help exits 0"               0 "$TOW" check --help
mkdir "$TMP/empty"
check_exit "check empty folder exits 2"         2 "$TOW" check "$TMP/empty"
if ls entries/*.msl >/dev/null 2>&1; then
  check_exit "sample entries all legal"         0 "$TOW" check entries
else
  skip 1 "no sample entries in entries/: sample entries all legal"
fi

# ---- the message names the line and the numbers ----
"$TOW" check "$R/volume_fail.msl" > "$TMP/vol.txt" 2>&1
line=$(grep -n '^max_force' "$R/volume_fail.msl" | cut -d: -f1)
check_grep "volume message with file:line" \
  "volume_fail\.msl:$line: volume 102\.9 cm\^3 > 100 cm\^3 \(max_force 360 N x optimal_fiber_length 10 cm / 35 N/cm\^2\)" \
  "$TMP/vol.txt"
check_grep "every rule listed with its verdict" "pass +power +power 144 W <= 175 W" "$TMP/vol.txt"
check_grep "derived values shown" "area A 10\.29 cm\^2, volume V 102\.9 cm\^3" "$TMP/vol.txt"

"$TOW" check "$R/excitation_integral_fail_spline.msl" > "$TMP/spl.txt" 2>&1
check_grep "spline integral over 0.5 fails" "excitation integral 0\.533[0-9]* s > 0\.5 s" "$TMP/spl.txt"

"$TOW" check entries/spline_pulse.msl constraints/house.msl "$R/volume_fail.msl" > "$TMP/many.txt" 2>&1
check_grep "summary table for several files" "^3 entries: 2 legal, 1 illegal, 0 unreadable" "$TMP/many.txt"
check_grep "summary lists the broken rule" "volume_fail\.msl +volume_fail +ILLEGAL +volume$" "$TMP/many.txt"

# ---- rules are data: another rules file changes the verdict ----
sed 's/^volume_max .*/volume_max 110 cm^3/' constraints/rules.txt > "$TMP/lax.txt"
check_exit "--rules with a larger volume passes"  0 "$TOW" check --rules "$TMP/lax.txt" "$R/volume_fail.msl"
sed 's/^power_max .*/power_max 170 W/' constraints/rules.txt > "$TMP/strict.txt"
check_exit "--rules with a lower power fails house" 1 "$TOW" check --rules "$TMP/strict.txt" constraints/house.msl
sed 's/^sigma0 .*/sigma0 35 N\/m^2/' constraints/rules.txt > "$TMP/bad.txt"
"$TOW" check --rules "$TMP/bad.txt" constraints/house.msl > /dev/null 2> "$TMP/bad.err"; rc=$?
[ "$rc" -eq 2 ] && ok "malformed rules exit 2" || not_ok "malformed rules exit 2 (exit $rc)"
bad_line=$(grep -n '^sigma0' "$TMP/bad.txt" | cut -d: -f1)
check_grep "malformed rules name file:line" "bad\.txt:$bad_line: .*unit" "$TMP/bad.err"

# ---- JSON is one document even for a folder ----
"$TOW" check --json "$R" > "$TMP/all.json" 2>/dev/null
if command -v jq >/dev/null; then
  n=$(jq length "$TMP/all.json"); want=$(ls "$R"/*.msl | wc -l)
  [ "$n" -eq "$want" ] && ok "json: one object per entry" || not_ok "json: $n objects, $want entries"
else
  skip_missing jq 1 "json: one object per entry"
fi

# ---- tow submit ----
S=$TMP/subs; mkdir "$S"
check_exit "submit illegal exits 1"       1 "$TOW" submit "$R/volume_fail.msl" --to "$S"
check_exit "submit unreadable exits 2"    2 "$TOW" submit "$R/unreadable_fail.msl" --to "$S"
[ -z "$(ls -A "$S")" ] && ok "refused entries write nothing" || not_ok "refused entries wrote $(ls -A "$S")"
check_exit "submit without --to exits 2"  2 "$TOW" submit constraints/house.msl
check_exit "submit to a missing folder"   2 "$TOW" submit constraints/house.msl --to "$TMP/nope"
check_exit "submit --as with a slash"     2 "$TOW" submit constraints/house.msl --to "$S" --as ../evil
check_exit "submit --as hidden name"      2 "$TOW" submit constraints/house.msl --to "$S" --as .x

"$TOW" submit constraints/house.msl --to "$S" --as alice > "$TMP/s1.txt" 2>&1; rc=$?
[ "$rc" -eq 0 ] && ok "submit legal exits 0" || not_ok "submit legal exits 0 (exit $rc)"
cmp -s constraints/house.msl "$S/alice.msl" && ok "stored bytes equal the entry" || not_ok "stored bytes equal the entry"
sum=$(sha256sum constraints/house.msl | cut -d' ' -f1)
check_grep "prints the SHA-256 of what was stored" "stored .*alice\.msl' .*sha256 $sum" "$TMP/s1.txt"

cp "$R/tau_gap_pass.msl" "$TMP/alice_v2.msl"
"$TOW" submit "$TMP/alice_v2.msl" --to "$S" --as alice > "$TMP/s2.txt" 2>&1; rc=$?
[ "$rc" -eq 0 ] && ok "resubmission exits 0" || not_ok "resubmission exits 0 (exit $rc)"
cmp -s "$TMP/alice_v2.msl" "$S/alice.msl" && ok "resubmission replaces" || not_ok "resubmission replaces"
cmp -s constraints/house.msl "$S/alice.msl.~1~" && ok "earlier submission kept as .~1~" || not_ok "earlier submission kept as .~1~"
check_grep "says where the earlier one went" "previous submission kept as .*alice\.msl\.~1~" "$TMP/s2.txt"
"$TOW" submit constraints/house.msl --to "$S" --as alice > /dev/null 2>&1
cmp -s "$TMP/alice_v2.msl" "$S/alice.msl.~2~" && ok "second backup is .~2~" || not_ok "second backup is .~2~"
check_exit "illegal resubmission refused"  1 "$TOW" submit "$R/power_fail.msl" --to "$S" --as alice
cmp -s constraints/house.msl "$S/alice.msl" && ok "refused resubmission leaves the stored one" || not_ok "refused resubmission leaves the stored one"
[ "$(ls -A "$S" | grep -vc '^\.alice\.msl\.lock$')" -eq 3 ] && ok "no temporary files left (only the store's lock)" || not_ok "files left: $(ls -A "$S")"

# default name: the file's own, cleaned
cp constraints/house.msl "$TMP/bob smith.msl"
check_exit "submit with a space in the file name" 0 "$TOW" submit "$TMP/bob smith.msl" --to "$S"
[ -f "$S/bob_smith.msl" ] && ok "name sanitized to bob_smith.msl" || not_ok "name sanitized ($(ls "$S"))"

# an entry that #includes another file cannot be stored alone
mkdir "$TMP/inc"
sed -n '/^beginmuscle/,$p' constraints/house.msl > "$TMP/inc/body.msl"
printf '#include "body.msl"\n' > "$TMP/inc/main.msl"
check_exit "entry with #include is illegal to check too (rule self_contained)" 1 "$TOW" check "$TMP/inc/main.msl"
"$TOW" check "$TMP/inc/main.msl" > "$TMP/inc.out" 2>&1
check_grep "check names the self_contained rule and the included file" 'includes 1 other file.*body.msl' "$TMP/inc.out"
check_exit "entry with #include refused by submit" 1 "$TOW" submit "$TMP/inc/main.msl" --to "$S"
[ ! -e "$S/main.msl" ] && ok "included entry not stored" || not_ok "included entry stored"

# FILE.msl:NAME stores exactly what it checked (issue 22): two.msl holds a legal
# `good` that inherits from defaultmuscle and an illegal `other`. The whole
# file used to be stored, then carl was disqualified (one_muscle).
mkdir "$TMP/two" "$TMP/store2"
{ printf 'begindynamicparameters\ntimescale\nactivation_timeconstant\ndeactivation_timeconstant\nenddynamicparameters\n'
  printf 'beginmuscle defaultmuscle\nmuscle_model 7\noptimal_fiber_length 0.1\ntendon_slack_length 0.2\n'
  printf 'pennation_angle 0\ntimescale 0.2\nactivation_timeconstant 0.015\ndeactivation_timeconstant 0.05\n'
  printf 'excitation_format step_function\nendmuscle\n'
  printf 'beginmuscle good\nmax_force 350\nbeginexcitation time\n(0, 0)\n(0.5, 1)\nendexcitation\nendmuscle\n'
  printf 'beginmuscle other\nmax_force 9000\nbeginexcitation time\n(0, 1)\nendexcitation\nendmuscle\n'
} > "$TMP/two/two.msl"
"$TOW" submit "$TMP/two/two.msl:good" --to "$TMP/store2" --as carl > "$TMP/two.out" 2>&1; rc=$?
[ "$rc" -eq 0 ] && ok "submit FILE.msl:NAME of a legal muscle: stored (exit 0)" || not_ok "submit FILE.msl:NAME (exit $rc)"
check_grep "submit says the muscle was stored as a file of its own" "two\.msl:good' stored as a file of its own" "$TMP/two.out"
check_exit "tow check of the stored file agrees: legal" 0 "$TOW" check "$TMP/store2/carl.msl"
sum=$(sha256sum "$TMP/store2/carl.msl" | cut -d' ' -f1)
check_grep "the SHA-256 submit printed is the stored file's" "sha256 $sum" "$TMP/two.out"
if grep -q '^beginmuscle other' "$TMP/store2/carl.msl" || grep -q '^beginmuscle defaultmuscle' "$TMP/store2/carl.msl"; then
  not_ok "the stored file holds good alone, inheritance written out"
else
  ok "the stored file holds good alone, inheritance written out"
fi
"$TOW" simulate "$TMP/two/two.msl:good" > "$TMP/sim_sel.txt" 2>&1
"$TOW" simulate "$TMP/store2/carl.msl" > "$TMP/sim_alone.txt" 2>&1
if [ "$(grep '^x(' "$TMP/sim_sel.txt")" = "$(grep '^x(' "$TMP/sim_alone.txt")" ] && grep -q '^x(' "$TMP/sim_sel.txt"; then
  ok "the stored file plays as the selected muscle does"
else
  not_ok "the stored file plays as the selected muscle does"
fi
"$TOW" tournament "$TMP/store2" --out "$TMP/two_t" > /dev/null 2>&1
python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert [e['id'] for e in d['entrants']] == ['carl'] and not d.get('disqualified'), d" \
  "$TMP/two_t/results.json" 2>/dev/null \
  && ok "a tournament over the store plays carl, as submit said" || not_ok "a tournament over the store plays carl, as submit said"
check_exit "submit FILE.msl:NAME of an illegal muscle: refused" 1 "$TOW" submit "$TMP/two/two.msl:other" --to "$TMP/store2" --as dan
[ ! -e "$TMP/store2/dan.msl" ] && ok "the illegal muscle is not stored" || not_ok "the illegal muscle is not stored"

"$TOW" submit --json "$R/house_copy.msl" --to "$S" > "$TMP/s.json" 2>/dev/null
if command -v jq >/dev/null; then
  got=$(jq -r '.sha256' "$TMP/s.json"); want=$(sha256sum "$R/house_copy.msl" | cut -d' ' -f1)
  [ "$got" = "$want" ] && ok "submit --json gives the checksum" || not_ok "submit --json sha256 $got"
else
  skip_missing jq 1 "submit --json gives the checksum"
fi

# ---- errors that teach (issue 23, item 6) ----
# A misspelled command or option: the nearest real one, still exit 2.
"$TOW" simualte examples/tug_of_war.msl > /dev/null 2> "$TMP/cmd.err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "'simualte' is not a command (did you mean 'simulate'?)" "$TMP/cmd.err" \
  && ok "tow simualte: exit 2, did you mean 'simulate'" || not_ok "tow simualte (exit $rc): $(cat "$TMP/cmd.err")"
"$TOW" simulate examples/tug_of_war.msl --otu "$TMP/x.mot" > /dev/null 2> "$TMP/opt.err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "unknown option '--otu' (did you mean '--out'?)" "$TMP/opt.err" && [ ! -e "$TMP/x.mot" ] \
  && ok "--otu: exit 2, did you mean '--out', nothing written" || not_ok "--otu (exit $rc): $(cat "$TMP/opt.err")"
"$TOW" check --frobnicate constraints/house.msl > /dev/null 2> "$TMP/far.err"
grep -q "did you mean" "$TMP/far.err" && not_ok "a word far from every option gets no guess" \
  || ok "a word far from every option gets no guess"

# A misspelled keyword: reported at its own line, with what it means, and
# the tournament's disqualified list says the same.
sed 's/^max_force /max_forse /' constraints/house.msl > "$TMP/forse.msl"
typo=$(grep -n '^max_forse' "$TMP/forse.msl" | cut -d: -f1)
"$TOW" check "$TMP/forse.msl" > "$TMP/forse.txt" 2>&1; rc=$?
[ "$rc" -eq 1 ] && ok "max_forse: illegal, exit 1" || not_ok "max_forse: exit $rc"
check_grep "max_forse: missing max_force reported at the misspelled line" \
  "forse\.msl:$typo: muscle house: missing max_force: this line says 'max_forse' \(did you mean max_force\?\)" "$TMP/forse.txt"
check_grep "max_forse: the warning suggests max_force" \
  "forse\.msl:$typo: warning: unknown keyword 'max_forse' in muscle 'house' \(did you mean max_force\?\)" "$TMP/forse.txt"
grep -Eq "forse\.msl:[0-9]+: muscle house: missing max_force \(give it" "$TMP/forse.txt" \
  && not_ok "no second 'missing max_force' at the beginmuscle line" || ok "no second 'missing max_force' at the beginmuscle line"
mkdir "$TMP/typo_field"; cp constraints/house.msl "$TMP/typo_field/good.msl"; cp "$TMP/forse.msl" "$TMP/typo_field/"
"$TOW" tournament "$TMP/typo_field" --out "$TMP/typo_out" --no-motion > "$TMP/typo_t.txt" 2>&1
check_grep "the tournament's disqualified list shows the misspelling at its line" \
  "forse\.msl:$typo: missing_parameter: muscle house: missing max_force: this line says 'max_forse'" "$TMP/typo_t.txt"

# Off by 1000: milliseconds written where the file wants seconds, cm for m.
sed 's/^activation_timeconstant .*/activation_timeconstant 15/' constraints/house.msl > "$TMP/ms.msl"
"$TOW" check "$TMP/ms.msl" > "$TMP/ms.txt" 2>&1
check_grep "activation_timeconstant 15: told the file is in seconds and to write 0.015" \
  "activation_timeconstant 1\.5e\+04 ms > 20 ms; \.msl times are in seconds, so 15 is 15 s: for 15 ms write 0\.015" "$TMP/ms.txt"
sed 's/^optimal_fiber_length .*/optimal_fiber_length 10/' constraints/house.msl > "$TMP/cm.msl"
"$TOW" check "$TMP/cm.msl" > "$TMP/cm.txt" 2>&1
check_grep "optimal_fiber_length 10: told lengths are in metres and to write 0.1" \
  "optimal_fiber_length 10 m > 0\.2 m; \.msl lengths are in metres, so 10 is 10 m: for 10 cm write 0\.1" "$TMP/cm.txt"
sed 's/^activation_timeconstant .*/activation_timeconstant 0.5/' constraints/house.msl > "$TMP/half.msl"
"$TOW" check "$TMP/half.msl" > "$TMP/half.txt" 2>&1
grep -q "in seconds" "$TMP/half.txt" && not_ok "0.5 s (not a factor 1000 off) gets no unit hint" \
  || ok "0.5 s (not a factor 1000 off) gets no unit hint"

# A C++ comment: SIMM's are /* */.
sed 's|^beginmuscle house|// my muscle\nbeginmuscle house|' constraints/house.msl > "$TMP/slash.msl"
sl=$(grep -n '^// my muscle' "$TMP/slash.msl" | cut -d: -f1)
"$TOW" check "$TMP/slash.msl" > "$TMP/slash.txt" 2>&1
check_grep "// is told to be /* ... */ at its line" "slash\.msl:$sl: warning: unknown keyword '//' outside any muscle \(SIMM comments are /\* \.\.\. \*/" "$TMP/slash.txt"

# A muscle file given to plot: what to run instead.
"$TOW" plot examples/tug_of_war.msl > /dev/null 2> "$TMP/plot.err"; rc=$?
[ "$rc" -eq 2 ] && grep -q "'examples/tug_of_war.msl' is a muscle file, not a motion file: run \`tow simulate examples/tug_of_war.msl" "$TMP/plot.err" \
  && ok "plot of a .msl: exit 2, run tow simulate first" || not_ok "plot of a .msl (exit $rc): $(cat "$TMP/plot.err")"

# Every unreadable input is exit 2 with a cannot-read message.
"$TOW" check "$TMP/nosuch.msl" > "$TMP/nosuch.txt" 2>&1; rc=$?
[ "$rc" -eq 2 ] && grep -q "'$TMP/nosuch.msl': cannot be read as a muscle file, so no rule was checked" "$TMP/nosuch.txt" \
  && ! grep -q "rule broken" "$TMP/nosuch.txt" \
  && ok "check of a missing file: exit 2, cannot be read, no 'rule broken'" || not_ok "check of a missing file (exit $rc): $(cat "$TMP/nosuch.txt")"
check_exit "tournament of a missing folder exits 2" 2 "$TOW" tournament "$TMP/nosuch" --out "$TMP/o1"
check_exit "league of a missing folder exits 2"     2 "$TOW" league "$TMP/nosuch" --out "$TMP/o2"
check_exit "check of a missing folder exits 2"      2 "$TOW" check "$TMP/nosuch/"
