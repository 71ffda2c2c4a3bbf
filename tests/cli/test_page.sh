#!/usr/bin/env bash
# test_page.sh - the tournament and league pages as a person sees them, in
# headless Chromium (tests/browser/page_test.cjs, puppeteer-core driving the
# Debian chromium): the clipping rule at 1280 and 800 px over every view,
# and the bracket at 10, 40 and 128 entrants (every entrant once per round
# it reached, connectors, champion, legend). TOW_SCREENS=DIR keeps
# screenshots there. Skips with "ok # skip" without chromium or node.
. "$(dirname "$0")/lib.sh"
plan 53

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

# 10 entrants: the sample entries; 40 and 128: a generated class.
"$TOW" tournament "$ROOT/entries" --out "$TMP/t10" --jobs 2 > /dev/null 2>&1 \
  && ok "tournament of 10" || not_ok "tournament of 10"
page t10 "$TMP/t10/index.html" --results "$TMP/t10/results.json"
for n in 40 128; do
  bash "$ROOT/tests/browser/make-field.sh" "$TMP/f$n" "$n"
  "$TOW" tournament "$TMP/f$n" --out "$TMP/t$n" --jobs 2 > /dev/null 2>&1 \
    && ok "tournament of $n" || not_ok "tournament of $n"
  # At 128 the viewer's 127 matches are sampled (32 of them, the Final
  # included): each view redraws every chart, and make check stays quick.
  more=(--widths 1280,800)
  [ "$n" -eq 128 ] && more=(--widths 1280 --match-limit 32)
  page "t$n" "$TMP/t$n/index.html" --results "$TMP/t$n/results.json" "${more[@]}"
done
"$TOW" league "$ROOT/entries" --out "$TMP/lg" --jobs 2 > /dev/null 2>&1 && ok "league of 10" || not_ok "league of 10"
page league "$TMP/lg/index.html"
# tow report's page and lab-report draft: the same clipping rule.
"$TOW" report "$ROOT/entries/sprinter.msl" --out "$TMP/rep" --no-pdf > /dev/null 2>&1 \
  && ok "tow report" || not_ok "tow report"
page report "$TMP/rep/report.html"
page lab-report "$TMP/rep/lab_report.html" --widths 1280
