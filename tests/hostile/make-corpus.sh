#!/usr/bin/env bash
# make-corpus.sh - writes the hostile corpus in this folder and its manifest
# EXPECT (run it after changing it; the files are committed so the tests
# need no generator). The few that are too big to commit (20 MB, a million
# points, ...) are made at test time by tests/cli/test_hostile.sh.
#
# Entries written by careless or cheating students: each must get a clear
# error or warning from `tow check` in bounded time, never a crash.
# EXPECT has one line per file:  FILE  OUTCOME  PATTERN
#   error    the reader refuses the file          (tow check exits 2)
#   illegal  read, but it breaks a rule            (tow check exits 1)
#   warning  legal, with a warning                 (tow check exits 0)
#   ok       legal                                 (tow check exits 0)
# PATTERN is a fixed substring of the message that must appear ("-": none).
set -euo pipefail
cd "$(dirname "$0")"
rm -f ./*.msl ./*.inc EXPECT

expect() { printf '%-32s %-8s %s\n' "$1" "$2" "$3" >> EXPECT; }

# A legal entry (the house muscle) with substitutions: VAR=value pairs
# before the call replace one line each. Prints to stdout.
legal() {
  local name=${NAME:-hostile}
  printf '/* hostile corpus: %s */\n' "${WHY:-}"
  printf 'begindynamicparameters\ntimescale\nactivation_timeconstant\ndeactivation_timeconstant\ndamping\nenddynamicparameters\n'
  printf '%s\n' "${BEFORE:-}"
  printf 'beginmuscle %s\n' "$name"
  [ "${F0:-}" = none ] || printf 'max_force %s\n' "${F0:-350}"
  printf 'optimal_fiber_length %s\n' "${L0:-0.1}"
  printf 'tendon_slack_length %s\n' "${LST:-0.2}"
  printf 'pennation_angle %s\n' "${PENN:-0}"
  printf 'timescale %s\n' "${TS:-0.2}"
  printf 'activation_timeconstant %s\n' "${TACT:-0.015}"
  printf 'deactivation_timeconstant %s\n' "${TDEACT:-0.05}"
  printf '%s\n' "${EXTRA:-}"
  if [ "${EXC-x}" != "" ]; then
    printf 'excitation_format %s\nbeginexcitation time\n%s\nendexcitation\n' \
      "${FORMAT:-step_function}" "${EXC:-(0, 0)
(0.5, 1)}"
  fi
  printf '%s\n' "${END-endmuscle}"
  printf '%s\n' "${AFTER:-}"
}

# entry FILE OUTCOME PATTERN [VAR=value ...]: a variant of the legal entry.
entry() {
  local file=$1 outcome=$2 pattern=$3
  shift 3
  env "$@" bash -c "$(declare -f legal); legal" > "$file"
  expect "$file" "$outcome" "$pattern"
}

# raw FILE OUTCOME PATTERN: the file's bytes come from stdin.
raw() { cat > "$1"; expect "$1" "$2" "$3"; }

# ---- numbers: NaN, infinity, huge, negative, zero ----
entry nan_force.msl           error   "expected a finite number after max_force, found 'nan'" F0=nan WHY="NaN force"
entry inf_fiber_length.msl    error   "expected a finite number after optimal_fiber_length, found 'inf'" L0=inf WHY="infinite fiber"
entry overflow_force.msl      error   "expected a finite number after max_force, found '1e999'" F0=1e999 WHY="overflows a double"
entry huge_force.msl          illegal "cm^3 > 100 cm^3" F0=1e300 WHY="huge but finite force"
entry negative_force.msl      illegal "a muscle needs a positive, finite force" F0=-350 WHY="negative force"
entry zero_force.msl          illegal "a muscle needs a positive, finite force" F0=0 WHY="zero force"
entry negative_fiber.msl      illegal "optimal_fiber_length -0.1 m < 0.05 m" L0=-0.1 WHY="negative fiber length"
entry zero_fiber.msl          illegal "optimal_fiber_length 0 m < 0.05 m" L0=0 WHY="zero fiber length"
entry negative_tendon.msl     illegal "tendon_slack_length -0.2 m < 0.1 m" LST=-0.2 WHY="negative tendon"
entry zero_timescale.msl      illegal "timescale 0 s: must be positive and finite" TS=0 WHY="zero timescale"
entry negative_timescale.msl  illegal "timescale -0.2 s: must be positive and finite" TS=-0.2 WHY="negative timescale"
entry denormal_timescale.msl  illegal "vmax inf l0/s > 10 l0/s" TS=1e-320 WHY="1/timescale overflows"
entry huge_pennation.msl      illegal "pennation_angle 10000000000 deg > 30 deg" PENN=1e10 WHY="huge angle"
entry negative_tau.msl        illegal "activation_timeconstant -15 ms < 10 ms" TACT=-0.015 WHY="negative time constant"
entry huge_model.msl          error   "expected a model number after muscle_model" EXTRA="muscle_model 1e300" WHY="model number beyond int"
entry fraction_model.msl      error   "expected a model number after muscle_model" EXTRA="muscle_model 7.5" WHY="model 7.5"

# ---- excitations ----
entry exc_nan.msl             error   "expected a number pair (x, y) in beginexcitation, found '(0, nan)'" EXC="(0, nan)" WHY="NaN excitation"
entry exc_inf_time.msl        error   "expected a number pair (x, y) in beginexcitation, found '(inf, 1)'" EXC="(0, 0)
(inf, 1)" WHY="infinite time"
entry exc_huge_value.msl      illegal "outside [0, 1]" EXC="(0, 0)
(0.5, 1e300)" WHY="huge value"
entry exc_huge_times.msl      illegal "the points span too wide a range to interpolate" FORMAT=natural_cubic EXC="(-1e308, 0)
(0, 1)
(1e308, 0)" WHY="times so far apart the spacing overflows"
entry exc_overflow_spacing.msl illegal "the points span too wide a range to interpolate" FORMAT=linear EXC="(-1.7e308, 0)
(1.7e308, 1)" WHY="two times whose spacing overflows"
entry exc_out_of_order.msl    error   "x values must not decrease in beginexcitation" EXC="(0, 0)
(0.5, 1)
(0.2, 0)" WHY="times going back"
entry exc_same_time.msl       illegal "times must increase strictly" EXC="(0, 0)
(0.5, 1)
(0.5, 0)" WHY="two points at the same time"
entry exc_after_match.msl     warning "no excitation point lies inside the match" EXC="(1.5, 0)
(2, 1)" WHY="every point after 1 s"
entry exc_before_match.msl    illegal "excitation integral 1 s > 0.5 s" EXC="(-2, 0)
(-1, 1)" WHY="every point before 0 s, the last value 1 held"
entry exc_none.msl            warning "has no excitation: its excitation is 0 throughout" EXC= WHY="no excitation at all"
entry exc_coordinate.msl      illegal "excitation over \`knee_angle\`" EXTRA="beginexcitation knee_angle
(0, 0)
(0.5, 1)
endexcitation" EXC= WHY="excitation over a coordinate"
entry exc_undefined_fn.msl    error   "function f9 is not defined in this file" EXTRA="excitation f9(time)" EXC= WHY="missing function"
entry exc_bad_reference.msl   error   "expected excitation fN(abscissa)" EXTRA="excitation f7(" EXC= WHY="unfinished reference"

# ---- structure ----
raw no_muscle.msl illegal "no muscle besides defaultmuscle" <<'EOF'
/* hostile corpus: parameters but no muscle */
begindynamicparameters
timescale
enddynamicparameters
EOF
raw empty.msl illegal "no muscle besides defaultmuscle" < /dev/null
entry two_muscles.msl         illegal "2 muscles besides defaultmuscle" AFTER="beginmuscle second
max_force 350
endmuscle" WHY="two muscles"
entry unterminated_comment.msl error  "unterminated comment: expected */ before end of file" AFTER="/* never closed" WHY="open comment"
entry unterminated_muscle.msl error   "expected endmuscle before end of file" END= WHY="no endmuscle"
raw unterminated_excitation.msl error "expected endexcitation before end of file" <<'EOF'
/* hostile corpus: the excitation block never ends */
beginmuscle open
max_force 350
beginexcitation time
(0, 0)
EOF
entry unterminated_if.msl     error   "unterminated #if: expected #endif before end of file" BEFORE="#ifdef NOTHING" WHY="open #if"
entry unterminated_brace.msl  error   "expected '}' to close the { expression }" F0="{350 * 1" WHY="open brace"
entry unterminated_pair.msl   error   "expected a number pair (x, y) in beginexcitation" EXC="(0, 0
(0.5, 1)" WHY="pair without its parenthesis"
raw beginmuscle_at_eof.msl error "expected a muscle name after beginmuscle" <<'EOF'
/* hostile corpus: beginmuscle is the last word */
beginmuscle
EOF
entry stray_endmuscle.msl     warning "unknown keyword 'endmuscle' outside any muscle" AFTER="endmuscle" WHY="one endmuscle too many"
entry unknown_keyword.msl     warning "unknown keyword 'turbo_boost' in muscle" EXTRA="turbo_boost 11" WHY="made-up keyword"
entry given_twice.msl         warning "max_force given twice" EXTRA="max_force 350" WHY="a keyword repeated"
entry crlf.msl                ok      "-" WHY="DOS line ends"
sed -i 's/$/\r/' crlf.msl

# ---- the preprocessor ----
entry define_self.msl         error   "expected a finite number after max_force, found 'A'" BEFORE="#define A A" F0=A WHY="#define A A"
entry define_mutual.msl       error   "expected a finite number after max_force, found 'A'" BEFORE="#define A B
#define B A" F0=A WHY="mutually recursive defines"
entry define_exponential.msl  error   "does each define double the one before" \
  BEFORE="$(printf '#define D0 1\n'; for i in $(seq 1 40); do printf '#define D%d D%d D%d\n' "$i" $((i - 1)) $((i - 1)); done)" \
  F0=D40 WHY="each define doubles the one before"
entry define_function_like.msl error  "function-like macro F(...) is not supported" BEFORE="#define F(x) x" WHY="function-like macro"
entry define_long_name.msl    error   "macro name longer than 128 characters" BEFORE="#define $(printf 'N%.0s' $(seq 300)) 1" WHY="very long macro name"
entry error_directive.msl     error   "#error" BEFORE="#error this entry refuses to be read" WHY="#error"
entry deep_parens.msl         error   "nested more than 100 levels deep" \
  F0="{$(printf '(%.0s' $(seq 1000))350$(printf ')%.0s' $(seq 1000))}" WHY="parentheses 1000 deep"
entry deep_signs.msl          error   "nested more than 100 levels deep" \
  F0="{$(printf -- '-%.0s' $(seq 3000))350}" WHY="3000 minus signs"
entry deep_if.msl             error   "nested more than 100 levels deep" \
  BEFORE="#if $(printf '!%.0s' $(seq 3000))0
#endif" WHY="3000 negations in #if"
entry if_overflow.msl         ok      "-" BEFORE="#if 9223372036854775807 + 1 > 0
#error wrapped to positive
#endif
#if -9223372036854775807 - 1 - 1 < 0
#error wrapped to negative
#endif" WHY="#if arithmetic that overflows: wraps like cpp"
entry if_division_by_zero.msl error   "division by zero" BEFORE="#if 1 / 0
#endif" WHY="#if 1/0"
entry brace_division_by_zero.msl error "division by zero" F0="{350 / 0}" WHY="{350/0}"
entry brace_overflow.msl      error   "the result is not a finite number" F0="{1e308 * 10}" WHY="{1e308*10}"

# ---- includes ----
entry include_passwd.msl      error   "the path must be relative to the including file's folder" BEFORE='#include "/etc/passwd"' WHY="the system password file"
entry include_passwd_up.msl   error   "outside the entry's folder" BEFORE='#include "../../../../../../../../../../../../etc/passwd"' WHY="the password file by ../"
entry include_outside.msl     error   "outside the entry's folder" BEFORE='#include "../run-all"' WHY="a file beside the entry's folder"
# test_hostile.sh puts a secret.txt beside the entries' folder of its tournament
entry include_secret.msl      error   '#include "../secret.txt"' BEFORE='#include "../secret.txt"' WHY="a file beside the entries' folder"
entry include_self.msl        error   "includes nested more than 16 deep" BEFORE='#include "include_self.msl"' WHY="includes itself"
entry include_mutual_a.msl    error   "includes nested more than 16 deep" BEFORE='#include "include_mutual_b.msl"' WHY="a includes b"
entry include_mutual_b.msl    error   "includes nested more than 16 deep" BEFORE='#include "include_mutual_a.msl"' WHY="b includes a"
printf '/* included many times by include_many.msl */\n' > include_many.inc
entry include_many.msl        error   "files included in all" BEFORE="$(for i in $(seq 300); do echo '#include "include_many.inc"'; done)" WHY="the same file 300 times"
entry include_folder.msl      error   "is a folder, not a file" BEFORE='#include "."' WHY="includes its own folder"
entry include_missing.msl     error   "cannot open #include \"no_such_file.msl\"" BEFORE='#include "no_such_file.msl"' WHY="a file that is not there"
entry include_angle.msl       error   "#include <...> is not supported" BEFORE='#include <stdio.h>' WHY="a system header"

# ---- bytes that are not text ----
{ legal; printf 'max_force 350\0\n'; } > nul_byte.msl; expect nul_byte.msl error "the file contains a NUL byte"
# Garbage without NUL bytes (those are refused before anything else): a
# fixed pseudo-random sequence, so the expected outcome never changes.
python3 -c '
import random, sys
r = random.Random(8)
sys.stdout.buffer.write(bytes(b for b in (r.randrange(1, 256) for _ in range(3000))))
' > binary_garbage.msl
expect binary_garbage.msl error "nested '{' in a { expression }"
python3 -c '
import sys
sys.stdout.buffer.write(b"\x7fELF\x02\x01\x01\x00" + bytes(range(256)) * 4)
' > elf_header.msl
expect elf_header.msl error "the file contains a NUL byte"
entry non_utf8.msl            warning "bytes that are not UTF-8" NAME=$'m\xfcller' WHY="a Latin-1 name"
entry utf16_bom.msl           error   "the file contains a NUL byte" WHY="saved as UTF-16"
iconv -f UTF-8 -t UTF-16 utf16_bom.msl > utf16.tmp && mv utf16.tmp utf16_bom.msl
entry escape_name.msl         error   "muscle name contains a control character" NAME=$'red\e[31m' WHY="an escape sequence in the name"
entry long_line.msl           error   "line longer than 4096 characters" EXTRA="$(printf 'x%.0s' $(seq 5000))" WHY="one 5000-character line"
entry long_name.msl           error   "muscle name longer than 128 characters" NAME="$(printf 'n%.0s' $(seq 300))" WHY="a 300-character name"

# ---- names meant for the page and the file system ----
entry script_name.msl         ok      "-" NAME='<script>alert("x")</script>' WHY="a script element as the name"
entry quote_name.msl          ok      "-" NAME="it's\"quoted\"" WHY="quotes in the name"
entry path_name.msl           ok      "-" NAME='../../../etc/passwd' WHY="a path as the name"
entry slash_name.msl          ok      "-" NAME='/tmp/x\y' WHY="separators as the name"

# ---- cheating: values the rules fix ----
entry cheat_damping.msl       illegal "damping 0: the rules fix it at 0.1" EXTRA="damping 0" WHY="no damping"
entry cheat_model.msl         illegal "muscle_model 4: the rules fix model 7" EXTRA="muscle_model 4" WHY="another model"
entry cheat_passive.msl       illegal "passive force-length curve given" EXTRA="beginpassiveforcelengthcurve
(0, 0)
(2, 10)
endpassiveforcelengthcurve" WHY="a passive curve pushing"
entry cheat_default.msl       illegal "cm^3 > 100 cm^3" BEFORE="beginmuscle defaultmuscle
max_force 100000
endmuscle" F0=none WHY="the force hidden in defaultmuscle"

echo "$(grep -c . EXPECT) files in EXPECT"
