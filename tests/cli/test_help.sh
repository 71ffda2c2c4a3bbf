#!/usr/bin/env bash
# test_help.sh - what --help says is what the commands take. Every option a
# command's --help lists on an option line (or in its usage line), and
# every `tow COMMAND --option` any help text names, must be an option that
# COMMAND's parser knows: a help that names a misspelt or removed option
# sends a student to an error (export-osim's once said `tow simulate --mot`
# for --out).
#
# How an option is tried without running anything: `tow CMD --opt 1
# --zz-not-an-option`; the parser reads --opt first, so the message names
# --zz-not-an-option (or a bad value) when --opt is known, and "unknown
# option '--opt'" when it is not.
. "$(dirname "$0")/lib.sh"
plan 2
cd "$TMP" || exit 1          # a probe that did run would write here, not in the tree

cmds=$("$TOW" --help | sed -n '/^commands:/,/^$/p' | awk 'NR > 1 && NF { print $1 }' | tr '\n' ' ')
knows() {   # knows CMD OPT: 0 when CMD's parser takes --OPT
  local cmd=$1 opt=$2
  # "1" is the value of an option that takes one, a stray word after a
  # flag (getopt reads on); either way --zz-not-an-option stops the parse
  # before anything runs.
  timeout 20 "$TOW" "$cmd" "$opt" 1 --zz-not-an-option < /dev/null > /dev/null 2> "$TMP/err"
  ! grep -q "unknown option '$opt'" "$TMP/err"
}

listed_bad=
referenced_bad=
listed=0 referenced=0
for cmd in $cmds; do
  "$TOW" "$cmd" --help > "$TMP/help.$cmd" 2>&1
  # The options it lists: a line starting with --opt, and the usage lines.
  for opt in $( (grep -E '^ +--[a-z]' "$TMP/help.$cmd"; sed -n '/^usage:/,/^$/p' "$TMP/help.$cmd" | sed '/^$/q') |
                grep -oE -- '(^|[ [(|])--[a-z][a-z0-9-]*' | grep -oE -- '--[a-z][a-z0-9-]*' | sort -u); do
    [ "$opt" = --help ] && continue
    listed=$((listed + 1))
    knows "$cmd" "$opt" || listed_bad="$listed_bad $cmd $opt;"
  done
done
[ -z "$listed_bad" ] && [ "$listed" -ge 100 ] && ok "every option a --help lists is one its command takes ($listed)" \
  || not_ok "options listed but refused:$listed_bad"

# `tow OTHER --opt` named anywhere in any help, lines joined (a reference
# may wrap) and backquotes dropped.
refs=$(cat "$TMP"/help.* | tr '\n`' '  ' | grep -oE 'tow [a-z-]+ (\[?[A-Z][A-Za-z.:]* )*--[a-z][a-z0-9-]*' | sort -u)
while read -r _ other rest; do
  [ -n "$other" ] || continue
  opt=$(grep -oE -- '--[a-z][a-z0-9-]*' <<< "$rest" | tail -1)
  case " $cmds " in *" $other "*) ;; *) continue ;; esac
  [ "$opt" = --help ] && continue
  referenced=$((referenced + 1))
  knows "$other" "$opt" || referenced_bad="$referenced_bad tow $other $opt;"
done <<< "$refs"
[ -z "$referenced_bad" ] && [ "$referenced" -ge 3 ] \
  && ok "every 'tow COMMAND --option' a help names is one COMMAND takes ($referenced)" \
  || not_ok "help names options their command refuses ($referenced named):$referenced_bad"
