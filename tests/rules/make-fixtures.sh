#!/usr/bin/env bash
# make-fixtures.sh - writes the rule fixtures in this folder (run it after
# changing it; the .msl files are committed so tests need no generator).
#
# One entry per rule that breaks exactly that rule (RULE_fail*.msl) and one
# that sits on its boundary and passes (RULE_pass*.msl). Each file starts
# with a comment whose `expect:` line lists the rules it must break
# (`legal` when none); tests/test_rules.c reads it. Values are chosen from
# the house muscle (F0 350 N, l0 0.1 m, lsT 0.2 m, vmax 5, tau 15/50 ms,
# step on at 0.5 s: itself on the volume, power and integral boundaries)
# so that only the rule under test moves.
set -euo pipefail
cd "$(dirname "$0")"

# entry NAME EXPECT WHY: writes NAME.msl from the variables below (reset
# to the house muscle before each call by house()).
house() {
  F0=350.0 L0=0.1 LST=0.2 PENN=0.0 TS="timescale 0.2" MCV="" TACT=0.015 TDEACT=0.05
  FORMAT=step_function EXC=$'(0.0, 0.0)\n(0.5, 1.0)' EXTRA="" DEFAULT="" MORE=""
}
entry() {
  local name=$1 expect=$2 why=$3
  {
    printf '/* %s: %s\n   expect: %s */\n\n' "$name" "$why" "$expect"
    printf 'begindynamicparameters\ntimescale\nactivation_timeconstant\ndeactivation_timeconstant\ndamping\nenddynamicparameters\n\n'
    [ -n "$DEFAULT" ] && printf 'beginmuscle defaultmuscle\n%s\nendmuscle\n\n' "$DEFAULT"
    printf 'beginmuscle %s\n' "$name"
    [ -n "$F0" ] && printf 'max_force %s\n' "$F0"
    [ -n "$L0" ] && printf 'optimal_fiber_length %s\n' "$L0"
    [ -n "$LST" ] && printf 'tendon_slack_length %s\n' "$LST"
    [ -n "$PENN" ] && printf 'pennation_angle %s\n' "$PENN"
    [ -n "$TS" ] && printf '%s\n' "$TS"
    [ -n "$MCV" ] && printf '%s\n' "$MCV"
    [ -n "$TACT" ] && printf 'activation_timeconstant %s\n' "$TACT"
    [ -n "$TDEACT" ] && printf 'deactivation_timeconstant %s\n' "$TDEACT"
    [ -n "$EXTRA" ] && printf '%s\n' "$EXTRA"
    if [ -n "$EXC" ]; then
      printf 'excitation_format %s\nbeginexcitation time\n%s\nendexcitation\n' "$FORMAT" "$EXC"
    fi
    printf 'endmuscle\n'
    [ -n "$MORE" ] && printf '\n%s\n' "$MORE"
    true
  } > "$name.msl"
}

TENDON=$(printf '%s\n' begintendonforcelengthcurve '(-1.0,0)' '(-0.002,0)' '(-0.001,0)' '(0,0)' \
  '(0.00131,0.0108)' '(0.00281,0.0257)' '(0.00431,0.0435)' '(0.00581,0.0652)' '(0.00731,0.0915)' \
  '(0.00881,0.123)' '(0.0103,0.161)' '(0.0118,0.208)' '(0.0123,0.227)' '(9.2,345)' '(9.201,345)' \
  '(9.202,345)' '(12.0,345)' endtendonforcelengthcurve)
ACTIVE=$(printf '%s\n' beginactiveforcelengthcurve '(0,0)' '(0.401,0)' '(0.402,0)' '(0.4035,0)' \
  '(0.52725,0.226667)' '(0.62875,0.636667)' '(0.71875,0.856667)' '(0.86125,0.95)' \
  '(1.045,0.993333)' '(1.2175,0.77)' '(1.43875,0.246667)' '(1.61875,0)' '(1.62,0)' '(1.621,0)' \
  '(2.0,0)' endactiveforcelengthcurve)

house; entry house_copy legal "the house muscle: volume, power and integral exactly at their limits"

# volume: F0 x l0[cm] / 35 <= 100 cm^3
house; F0=360.0 TS="timescale 0.25"
entry volume_fail volume "360 N x 10 cm / 35 = 102.857 cm^3 > 100 (vmax 4 keeps power at 144 W)"
house; F0=700.0 L0=0.05
entry volume_pass legal "700 N x 5 cm / 35 = 100 cm^3 exactly, l0 at its minimum, power 175 W"
house; F0=350.00035
entry volume_fail_1e-6 "volume power" "F0 1e-6 relative above 350 N: volume and power 1e-6 past their limits"

# fiber_length: 0.05 <= l0 <= 0.2 m
house; F0=150.0 L0=0.21
entry fiber_length_fail fiber_length "l0 0.21 m > 0.2 m (F0 150 N: volume 90 cm^3, power 157.5 W)"
house; F0=150.0 L0=0.049
entry fiber_length_fail_low fiber_length "l0 0.049 m < 0.05 m"
house; F0=175.0 L0=0.2
entry fiber_length_pass legal "l0 0.2 m exactly; 175 N x 20 cm / 35 = 100 cm^3; power 175 W"

# tendon_slack_length >= 0.1 m
house; LST=0.099
entry tendon_slack_length_fail tendon_slack_length "lsT 0.099 m < 0.1 m"
house; LST=0.1
entry tendon_slack_length_pass legal "lsT 0.1 m exactly"

# pennation 0..30 deg
house; PENN=31.0
entry pennation_fail pennation "alpha0 31 deg > 30"
house; PENN=-1.0
entry pennation_fail_low pennation "alpha0 -1 deg < 0"
house; PENN=30.0
entry pennation_pass legal "alpha0 30 deg exactly"

# vmax 2..10
house; F0=150.0 TS="timescale 0.09"
entry vmax_fail vmax "1/0.09 = 11.1 > 10 (F0 150 N keeps power at 167 W)"
house; TS="timescale 0.51"
entry vmax_fail_low vmax "1/0.51 = 1.96 < 2"
house; F0=175.0 TS="" MCV="max_contraction_velocity 10.0"
entry vmax_pass legal "vmax 10 from max_contraction_velocity alone; power 175 x 10 x 0.1 = 175 W"
house; TS="timescale 0.5"
entry vmax_pass_low legal "1/0.5 = 2 exactly"

# power F0 vmax l0 <= 175 W
house; TS="" MCV="max_contraction_velocity 5.1"
entry power_fail power "350 x 5.1 x 0.1 = 178.5 W > 175 (volume stays 100)"
house; F0=250.0 L0=0.07 TS="timescale 0.1"
entry power_pass legal "250 N x 10 l0/s x 0.07 m = 175 W (rounds above 175 in binary), volume 50"

# excitation_integral <= 0.5
house; EXC=$'(0.0, 0.0)\n(0.49, 1.0)'
entry excitation_integral_fail excitation_integral "step on at 0.49 s: integral 0.51"
house; FORMAT=linear EXC=$'(0.0, 0.0)\n(0.2, 0.0)\n(0.3, 0.8)'
entry excitation_integral_fail_held excitation_integral \
  "linear, last point at 0.3 s: the held 0.8 counts to 1 s: 0.04 + 0.56 = 0.6"
house; FORMAT=linear EXC=$'(0.0, 0.0)\n(0.2, 0.0)\n(0.4, 0.5)'
entry excitation_integral_pass_held legal \
  "linear, last point at 0.4 s, held 0.5: 0.05 + 0.3 = 0.35"
house; FORMAT=spline_fit EXC=$'(0.0, 0.0)\n(0.333333333333333, 0.711111111111111)\n(0.666666666666667, 0.711111111111111)\n(1.0, 0.0)'
entry excitation_integral_fail_spline excitation_integral \
  "points on 3.2 t (1 - t): straight lines give 0.474, the spline (that parabola) 0.533"
house; FORMAT=linear EXC=$'(0.0, 0.0)\n(0.5, 0.0)\n(0.500000001, 1.0)\n(1.0, 1.0)'
entry excitation_integral_pass legal "linear ramp of 1 ns at 0.5 s: 0.5 - 5e-10, just inside"

# excitation_range: every point's value in [0, 1]
house; EXC=$'(0.0, 0.0)\n(0.9, 0.0)\n(0.95, 1.2)'
entry excitation_range_fail excitation_range "a point at 1.2 (clamped: integral 0.05)"
house; EXC=$'(0.0, -0.1)\n(0.5, 1.0)'
entry excitation_range_fail_low excitation_range "a point at -0.1"
house
entry excitation_range_pass legal "points exactly 0 and 1"

# excitation_points <= 1000 (step function, all off: integral 0)
pts() { local n=$1 i; for ((i = 0; i < n; i++)); do printf '(%s, 0.0)\n' "$(awk "BEGIN{printf \"%.4f\", $i/1000}")"; done; }
house; EXC=$(pts 1001)
entry excitation_points_fail excitation_points "1001 points > 1000"
house; EXC=$(pts 1000)
entry excitation_points_pass legal "1000 points exactly"

# excitation_function: a function of time with strictly increasing times
house; EXC=$'(0.0, 0.0)\n(0.5, 0.0)\n(0.5, 1.0)'
entry excitation_function_fail excitation_function "two points at t = 0.5 s"
house; FORMAT=gcv_spline
entry excitation_function_fail_gcv excitation_function "gcv_spline is refused by the simulator"
house; FORMAT=linear EXC=$'(0.0, 0.0)\n(0.5, 0.0)\n(0.5000001, 1.0)'
entry excitation_function_pass legal "times 0.1 us apart still increase"

# tau_act 10..20 ms
house; TACT=0.021 TDEACT=0.055
entry tau_act_fail tau_act "21 ms > 20 (gap 34 ms)"
house; TACT=0.009 TDEACT=0.045
entry tau_act_fail_low tau_act "9 ms < 10 (gap 36 ms)"
house; TACT=0.02 TDEACT=0.05
entry tau_act_pass legal "20 ms exactly, gap 30 ms exactly"

# tau_deact 40..60 ms: within the other rules it cannot break alone
# (tau_act <= 20 and the gap <= 40 already cap it at 60), so the gap breaks too
house; TACT=0.02 TDEACT=0.061
entry tau_deact_fail "tau_deact tau_gap" "61 ms > 60; with tau_act 20 ms the gap is 41 ms"
house; TACT=0.009 TDEACT=0.039
entry tau_deact_fail_low "tau_act tau_deact" "39 ms < 40 needs tau_act 9 ms for a 30 ms gap"
house; TACT=0.02 TDEACT=0.06
entry tau_deact_pass legal "60 ms and 20 ms: both and the 40 ms gap exactly at limits"

# tau_gap 30..40 ms
house; TACT=0.015 TDEACT=0.056
entry tau_gap_fail tau_gap "56 - 15 = 41 ms > 40"
house; TACT=0.015 TDEACT=0.044
entry tau_gap_fail_low tau_gap "44 - 15 = 29 ms < 30"
house; TACT=0.018 TDEACT=0.058
entry tau_gap_pass legal "0.058 - 0.018 = 0.04000000000000001 s in binary: 40 ms up to rounding"
house; TACT=0.01 TDEACT=0.05
entry tau_gap_pass_40ms legal "0.05 - 0.01: 40 ms, the issue's example"

# fixed_damping: absent or 0.1
house; EXTRA="damping 0.2"
entry fixed_damping_fail fixed_damping "damping 0.2"
house; EXTRA="damping 0.1"
entry fixed_damping_pass legal "damping 0.1 given explicitly"

# fixed_model: absent or 7
house; EXTRA=$'muscle_model 4\nactivation1 7.667\nactivation2 1.459854'
entry fixed_model_fail fixed_model "muscle_model 4"
house; EXTRA="muscle_model 7"
entry fixed_model_pass legal "muscle_model 7 given explicitly"

# fixed_curve: default tendon and active curves, no passive curve
house; EXTRA=$(printf '%s\n' beginpassiveforcelengthcurve '(0.5,0)' '(1.0,0)' '(1.5,0.5)' '(2.0,2.0)' endpassiveforcelengthcurve)
entry fixed_curve_fail fixed_curve "a passive force-length curve"
house; EXTRA=${TENDON/(0.00581,0.0652)/(0.00581,0.07)}
entry fixed_curve_fail_tendon fixed_curve "tendon curve with one point changed"
house; EXTRA="$TENDON"$'\n'"$ACTIVE"
entry fixed_curve_pass legal "SIMM's default tendon and active curves written out"

# vmax_consistency: max_contraction_velocity = 1 / timescale
house; MCV="max_contraction_velocity 6.0"
entry vmax_consistency_fail vmax_consistency "timescale 0.2 s (vmax 5) but max_contraction_velocity 6"
house; F0=300.0 TS="timescale 0.3" MCV="max_contraction_velocity 3.33333333333333"
entry vmax_consistency_pass legal "1/0.3 written to 15 digits"

# one_muscle: exactly one muscle besides defaultmuscle
house; MORE=$'beginmuscle second\nmax_force 100.0\nendmuscle'
entry one_muscle_fail one_muscle "two muscles"
house; F0="" L0="" LST="" PENN="" TS="" TACT="" TDEACT="" EXC=""
DEFAULT=$'max_force 350.0\noptimal_fiber_length 0.1\ntendon_slack_length 0.2\npennation_angle 0.0\ntimescale 0.2\nactivation_timeconstant 0.015\ndeactivation_timeconstant 0.05\nexcitation_format step_function\nbeginexcitation time\n(0.0, 0.0)\n(0.5, 1.0)\nendexcitation'
entry one_muscle_pass legal "one muscle that inherits everything from defaultmuscle"
{ printf '/* one_muscle_fail_none: only defaultmuscle\n   expect: one_muscle */\n\n'
  printf 'beginmuscle defaultmuscle\nmax_force 350.0\nendmuscle\n'; } > one_muscle_fail_none.msl

# missing_parameter: every design parameter present
house; LST=""
entry missing_parameter_fail missing_parameter "no tendon_slack_length"
house; TS=""
entry missing_parameter_fail_vmax missing_parameter "neither timescale nor max_contraction_velocity"
house; EXC=""
entry missing_parameter_pass legal "no excitation: integral 0 and a warning, not a violation"

# unreadable: the reader refuses the file
house; F0="abc"
entry unreadable_fail unreadable "max_force is not a number"
house; EXTRA="a_keyword_nobody_knows 3"
entry unreadable_pass legal "an unknown keyword is a warning, not an error"
# vmax_consistency at the model builder's own criterion (vmax x timescale = 1
# within 1e-9): the rules check asks the same function, so this is refused
# at check time, not only on the day
house; MCV="max_contraction_velocity 5.0000000050005"
entry vmax_consistency_fail_builder vmax_consistency "vmax x timescale = 1.0000000010001"

# self_contained: an entry is one file, no #include
house; EXTRA='#include "self_contained_body.inc"'
entry self_contained_fail self_contained "includes a file (which holds a comment only)"
printf '/* included by self_contained_fail.msl */\n' > self_contained_body.inc
house
entry self_contained_pass legal "one file"

# model: anything the model builder refuses is illegal at check time
house; PENN="-1e-12"
entry model_fail model "pennation -1e-12 deg passes the rules' boundary tolerance, the builder refuses a negative angle"
house; PENN="0"
entry model_pass legal "pennation exactly 0"

# an empty excitation block is no excitation (0 and a warning), as the
# builder reads it too
house; EXC="" EXTRA=$'excitation_format step_function\nbeginexcitation time\nendexcitation'
entry excitation_function_pass_empty legal "an empty excitation block: excitation 0, a warning"
echo "fixtures written: $(ls *.msl | wc -l)"
