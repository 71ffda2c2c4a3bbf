#!/usr/bin/env bash
# test_page.sh - the tournament and league pages as a person sees them, in
# headless Chromium (tests/browser/page_test.cjs, puppeteer-core driving the
# Debian chromium): the clipping rule over every view, the bracket at 10,
# 16, 40, 128 and 512 entrants (every entrant once per round it reached,
# connectors, champion, legend, names, the search box), class mode (the
# bracket filling in) and tow tournament --present, and
# the league pages by rank at 10 and 100 entries. TOW_SCREENS=DIR keeps
# screenshots there. Skips with "ok # skip" without chromium or node.
. "$(dirname "$0")/lib.sh"
plan 179

# tow tournament --present (no browser needed): after the run the last line
# of stdout is the page's class-mode address, OUT/index.html#present, and
# that page exists; without the flag no such line; a league refuses it.
"$TOW" tournament "$ROOT/entries" --out "$TMP/tp" --no-motion --jobs 2 --present > "$TMP/tp.out" 2> /dev/null \
  && [ "$(tail -n 1 "$TMP/tp.out")" = "$TMP/tp/index.html#present" ] && [ -s "$TMP/tp/index.html" ] \
  && ok "--present prints OUT/index.html#present last" || not_ok "--present prints OUT/index.html#present last"
grep -q 'id="tow-data"' "$TMP/tp/index.html" && grep -q '#present' "$TMP/tp/index.html" \
  && ok "--present: the page it names has class mode" || not_ok "--present: the page it names has class mode"
"$TOW" tournament "$ROOT/entries" --out "$TMP/tq" --no-motion --jobs 2 > "$TMP/tq.out" 2> /dev/null \
  && ! grep -q '#present' "$TMP/tq.out" && grep -q '^Champion: ' "$TMP/tq.out" \
  && ok "without --present no address printed" || not_ok "without --present no address printed"
"$TOW" tournament --help | grep -q -- '--present .*index.html#present' \
  && ok "tow tournament --help documents --present" || not_ok "tow tournament --help documents --present"
"$TOW" league "$ROOT/entries" --out "$TMP/lp" --present > /dev/null 2> "$TMP/lp.err"; rc=$?
[ "$rc" -eq 2 ] && grep -q -- '--present is for a tournament' "$TMP/lp.err" && [ ! -e "$TMP/lp" ] \
  && ok "tow league --present refused (exit 2), nothing written" || not_ok "tow league --present refused (exit 2, got $rc)"
! "$TOW" league --help | grep -q -- '--present' \
  && ok "tow league --help does not offer --present" || not_ok "tow league --help does not offer --present"

CHROME=$(command -v chromium || command -v chromium-browser || true)
[ -n "$CHROME" ] || skip_rest_missing chromium "the pages in a browser (Debian: apt-get install chromium)"
command -v node > /dev/null || skip_rest_missing node "the pages in a browser (scripts/install-deps)"
[ -d "$ROOT/tests/browser/node_modules/puppeteer-core" ] \
  || skip_rest_missing puppeteer-core "the pages in a browser (scripts/install-deps runs npm ci)"
export CHROME
page() {   # page NAME PAGE [args...]
  local name=$1 file=$2; shift 2
  local screens=()
  [ -n "${TOW_SCREENS:-}" ] && screens=(--screens "$TOW_SCREENS" --name "$name")
  timeout 600 node "$ROOT/tests/browser/page_test.cjs" "$file" --label "$name" "${screens[@]}" "$@" \
    || not_ok "$name: the browser test finished"
}

# 10 entrants: the sample entries; 16, 40, 128 and 512: a generated class
# (512: a bracket of 9 rounds, 511 matches, no entry reports above 256).
# Every tournament page at 1280 px and at 1024x768 (a projector): no text
# outside its SVG, no horizontal page scroll, no name cut when its box could
# hold it, every entrant found by the search; class mode (#present) through
# every match of 16 and 128 entrants to the podium.
"$TOW" tournament "$ROOT/entries" --out "$TMP/t10" --jobs 2 > /dev/null 2>&1 \
  && ok "tournament of 10" || not_ok "tournament of 10"
page t10 "$TMP/t10/index.html" --results "$TMP/t10/results.json" --widths 1280,1024,800
for n in 16 40 128 512; do
  bash "$ROOT/tests/browser/make-field.sh" "$TMP/f$n" "$n"
  "$TOW" tournament "$TMP/f$n" --out "$TMP/t$n" --jobs 2 > /dev/null 2>&1 \
    && ok "tournament of $n" || not_ok "tournament of $n"
  # From 128 the viewer's matches are sampled (16 or 8 of them, the Final
  # included): each view redraws every chart, and make check stays quick.
  more=(--widths 1280,1024)
  [ "$n" -eq 128 ] && more+=(--match-limit 16)
  [ "$n" -eq 512 ] && more+=(--match-limit 8)
  case $n in 16 | 128) more+=(--present) ;; esac
  page "t$n" "$TMP/t$n/index.html" --results "$TMP/t$n/results.json" "${more[@]}"
done
# Leagues of 10 (a table of numbers) and 100 (a canvas, one block per match).
"$TOW" league "$ROOT/entries" --out "$TMP/lg" --jobs 2 > /dev/null 2>&1 && ok "league of 10" || not_ok "league of 10"
page league "$TMP/lg/index.html" --results "$TMP/lg/results.json"
bash "$ROOT/tests/browser/make-field.sh" "$TMP/f100" 100
"$TOW" league "$TMP/f100" --out "$TMP/lg100" --jobs 2 > /dev/null 2>&1 && ok "league of 100" || not_ok "league of 100"
page league100 "$TMP/lg100/index.html" --results "$TMP/lg100/results.json" --widths 1280,1024 --match-limit 8
# tow report's page and lab-report draft: the same clipping rule.
"$TOW" report "$ROOT/entries/sprinter.msl" --out "$TMP/rep" --no-pdf > /dev/null 2>&1 \
  && ok "tow report" || not_ok "tow report"
page report "$TMP/rep/report.html"
page lab-report "$TMP/rep/lab_report.html" --widths 1280
