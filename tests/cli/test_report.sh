#!/usr/bin/env bash
# test_report.sh - `tow report ENTRY.msl --out DIR`: the files it promises,
# its numbers against independent runs (tow simulate, sha256sum), the PDF
# parsed (pdfinfo, pdftotext), the output folder's protection of a user's
# file, exit codes. Also the overwrite protection of every other command
# that writes files (plot, isometric, isokinetic, sweep).
. "$(dirname "$0")/lib.sh"
plan 44
cd "$ROOT" || exit 1

E=entries/sprinter.msl
R=$TMP/rep
"$TOW" report "$E" --out "$R" > "$TMP/rep.out" 2> "$TMP/rep.err"
rc=$?
CHROME=$(command -v chromium || command -v chromium-browser || true)
if [ -n "$CHROME" ]; then
  [ "$rc" -eq 0 ] && ok "tow report runs (exit 0)" || not_ok "tow report runs (exit $rc: $(tail -2 "$TMP/rep.err"))"
else
  [ "$rc" -eq 1 ] && grep -q -- '--no-pdf' "$TMP/rep.err" && ok "without Chromium: exit 1, says --no-pdf" \
    || not_ok "without Chromium: exit 1, says --no-pdf"
fi
for f in report.html lab_report.html sprinter.msl; do
  [ -s "$R/$f" ] && ok "writes $f" || not_ok "writes $f"
done
cmp -s "$E" "$R/sprinter.msl" && ok "DIR/ENTRY.msl is the file as checked" || not_ok "DIR/ENTRY.msl is the file as checked"
n_mot=$(ls "$R/matches" | grep -c '\.mot$')
[ "$n_mot" -eq 10 ] && ok "10 matches: the house muscle and the 9 other sample entries" \
  || not_ok "10 matches (found $n_mot)"
sha=$(sha256sum "$E" | cut -c1-64)
grep -q "$sha" "$R/report.html" && grep -q "$sha" "$R/lab_report.html" \
  && ok "both pages give the entry's SHA-256 as sha256sum does" || not_ok "both pages give the entry's SHA-256"
# The match against the house muscle, as an independent tow simulate says
# (tournament conditions: passive force off, entry on the left).
x1=$("$TOW" simulate "$E" constraints/house.msl --passive off --json 2>/dev/null \
     | python3 -c 'import json,sys; d=json.load(sys.stdin); print("%+.3f" % (1000 * d["x1"]))' 2>/dev/null)
[ -n "$x1" ] && grep -q -- "against house (x(1) = $x1 mm)" "$R/report.html" \
  && grep -q -- "against house  *x(1) = $x1 mm" "$TMP/rep.out" \
  && ok "the match against the house muscle is tow simulate's (x(1) = $x1 mm)" \
  || not_ok "the match against the house muscle is tow simulate's ($x1)"
grep -q 'Legal' "$R/report.html" && ok "the page gives the verdict" || not_ok "the page gives the verdict"
# issue 23 item 4: sprinter's isokinetic run makes no force, and the page says
# why: its path starts at 0.35 m, less lsT 0.25 m is a fiber of 0.1 m = 2 l0
# (l0 0.05 m), beyond the force-length curve; no "peak 0.0 N" label
grep -q '"why":"no force: fiber starts at 2.00 l0, beyond the force-length curve' "$R/report.html" \
  && ok "sprinter's zero isokinetic panel says why (2.00 l0)" || not_ok "sprinter's zero isokinetic panel says why"

if [ -n "$CHROME" ]; then
  [ -s "$R/lab_report.pdf" ] && head -c 5 "$R/lab_report.pdf" | grep -q '%PDF-' \
    && ok "writes lab_report.pdf" || not_ok "writes lab_report.pdf"
  if command -v pdfinfo > /dev/null; then
    pages=$(pdfinfo "$R/lab_report.pdf" 2>/dev/null | awk '/^Pages:/ {print $2}')
  else  # count the page objects
    pages=$(grep -a -c '/Type */Page[^s]' "$R/lab_report.pdf")
  fi
  [ "${pages:-0}" -ge 3 ] && [ "${pages:-0}" -le 12 ] && ok "the PDF has 3 to 12 pages ($pages)" \
    || not_ok "the PDF has 3 to 12 pages ($pages)"
  grep -q "^lab_report.pdf: $pages pages; its text alone" "$TMP/rep.out" \
    && ok "tow report counts the PDF's pages as pdfinfo does ($pages)" || not_ok "page count: $(grep pages "$TMP/rep.out")"
  if command -v pdftotext > /dev/null; then
    pdftotext "$R/lab_report.pdf" "$TMP/lab.txt"
    missing=""
    for s in "1. Introduction" "2. Methods" "3. Results" "4. Discussion" "References" \
             "Appendix: the muscle file" "Figure 1" "Figure 2" "beginmuscle sprinter"; do
      grep -qF "$s" "$TMP/lab.txt" || missing="$missing [$s]"
    done
    [ -z "$missing" ] && ok "the PDF has the lab's sections, the figures and the muscle file" \
      || not_ok "the PDF lacks$missing"
  else
    echo "ok # skip no pdftotext (poppler-utils)"
  fi
else
  skip_missing chromium 4 "the PDF: written, 3 to 12 pages, the lab's sections"
fi

# ---- issue 23 item 2: a report the student finishes ----
cat > "$TMP/notes.md" <<'NOTES'
# 1. Introduction

My muscle must beat the **house muscle**: pull early, hold late. Zorblaxintro.

## Methods
- started from the house muscle
- varied l0 and lsT with `tow sweep`

## A heading of my own
Kept text Quuxmethods < 3 & ok.

# Results and analysis
The margin is +6.8 mm against the house muscle. Resultmarker42.

# Conclusion
It loses to alternator. Discussmarker7.
NOTES
"$TOW" report "$E" --out "$TMP/repn" --notes "$TMP/notes.md" --format html,md > "$TMP/repn.out" 2>&1
rc=$?
[ $rc -eq 0 ] && [ -s "$TMP/repn/lab_report.md" ] && [ ! -e "$TMP/repn/lab_report.pdf" ] \
  && ok "--notes --format html,md: the Markdown draft, no PDF" || not_ok "--notes --format html,md (exit $rc)"
# each section holds its notes, in order; the unknown heading is kept in Methods
awk '/^# 1. Introduction/ {s=1} /^# 2. Methods/ {s=2} /^# 3. Results/ {s=3} /^# 4. Discussion/ {s=4} /^# References/ {s=5}
     /Zorblaxintro/ {a=s} /Quuxmethods/ {b=s} /A heading of my own/ {h=s} /Resultmarker42/ {c=s} /Discussmarker7/ {d=s}
     END {exit !(a==1 && b==2 && h==2 && c==3 && d==4)}' "$TMP/repn/lab_report.md" \
  && ok "notes: each heading's text in its section (Results and analysis, Conclusion), an unknown heading kept" \
  || not_ok "notes: sections of lab_report.md"
grep -q "Quuxmethods &lt; 3 &amp; ok" "$TMP/repn/lab_report.html" && ! grep -q "Quuxmethods < 3" "$TMP/repn/lab_report.html" \
  && ok "notes in the HTML: a student's < and & are text" || not_ok "notes in the HTML are escaped"
grep -q "<b>house muscle</b>" "$TMP/repn/lab_report.html" && grep -q "<li>varied l0 and lsT with <code>tow sweep</code></li>" "$TMP/repn/lab_report.html" \
  && ok "notes in the HTML: bold, lists and code shown" || not_ok "notes in the HTML: bold, lists, code"
for f in fig1_match fig3_house fig3_entry isometric_force isokinetic_force sensitivity; do
  head -c 4 "$TMP/repn/figures/$f.png" 2>/dev/null | grep -q PNG || missing_fig="$missing_fig $f"
done
[ -z "$missing_fig" ] && ok "figures/: Figures 1 and 3 as pictures, Figure 2 (the lab's Figure 3), the VII-C overlays, the sensitivity" \
  || not_ok "figures/ lacks$missing_fig"
# Table 5 is lab VII-C.1 as the handout runs it: t90 from 57 ms (ratio 0.5) to 427 ms (ratio 8)
grep -q '<tr><td>0.5</td><td>0.2000</td><td>0.1000</td><td>355.0</td>.*<td>0.0572</td></tr>' "$TMP/repn/lab_report.html" \
  && grep -q '<tr><td>8</td><td>0.0333</td><td>0.2667</td>.*<td>0.4268</td></tr>' "$TMP/repn/lab_report.html" \
  && ok "the VII-C isometric table: t90 57 ms at ratio 0.5, 427 ms at ratio 8" || not_ok "the VII-C isometric table"
check_exit "report --format with an unknown kind" 2 "$TOW" report "$E" --format html,odt
check_exit "report --notes of a missing file" 2 "$TOW" report "$E" --notes "$TMP/absent.md" --out "$TMP/rep6" --no-pdf
if [ -n "$CHROME" ] && command -v pandoc > /dev/null && command -v pdftotext > /dev/null; then
  "$TOW" report "$E" --out "$TMP/repd" --notes "$TMP/notes.md" --format html,pdf,docx,md > "$TMP/repd.out" 2>&1
  rc=$?
  [ $rc -eq 0 ] && [ -s "$TMP/repd/lab_report.docx" ] && ok "--format html,pdf,docx,md writes the DOCX" \
    || not_ok "--format html,pdf,docx,md (exit $rc: $(tail -2 "$TMP/repd.out"))"
  # The DOCX read back by pandoc: every section, the notes, every figure
  (cd "$TMP/repd" && pandoc -f docx -t markdown --extract-media="$TMP/media" lab_report.docx -o "$TMP/back.md") 2>/dev/null
  missing=""
  for s in "# 1. Introduction" "# 2. Methods" "# 3. Results" "# 4. Discussion" "# References" \
           "# Appendix: the muscle file" "Zorblaxintro" "A heading of my own" "Resultmarker42" "Discussmarker7" \
           "![Figure 1: the match against the house muscle" "![Figure 2: the entry" \
           "![Figure 3: the entry's own muscle" "![Figure 4: the sensitivity" "![Figure 5: isometric" "![Figure 6: isokinetic" \
           "beginmuscle sprinter"; do
    grep -qF -- "$s" "$TMP/back.md" || missing="$missing [$s]"
  done
  n_img=$(find "$TMP/media" -name '*.png' 2>/dev/null | wc -l)
  [ -z "$missing" ] && [ "$n_img" -eq 6 ] && ok "the DOCX back in Markdown: every section, the notes, all 6 figures" \
    || not_ok "the DOCX back in Markdown lacks$missing (images: $n_img)"
  pdftotext -layout "$TMP/repd/lab_report.pdf" "$TMP/repd.txt"
  grep -q "Zorblaxintro" "$TMP/repd.txt" && grep -q "Resultmarker42" "$TMP/repd.txt" && grep -q "Discussmarker7" "$TMP/repd.txt" \
    && grep -q "Quuxmethods < 3 & ok" "$TMP/repd.txt" && ok "the PDF's text has the notes" || not_ok "the PDF's text has the notes"
  grep -q "its text alone (no figures, tables, references or appendix): [12] pages\? (the lab allows 2)" "$TMP/repd.out" \
    && ok "short notes: the text within the lab's two pages" || not_ok "text pages: $(grep pages "$TMP/repd.out")"
  # notes of 2,400 words (at most ~600 a page): over two pages, and it says so
  { echo "# Discussion"; for i in $(seq 1 240); do echo "This sentence has exactly ten words in it, said the student."; done; } > "$TMP/long.md"
  "$TOW" report "$E" --out "$TMP/repl" --notes "$TMP/long.md" > "$TMP/repl.out" 2>&1
  grep -q "warning: the text is [3-9] pages; the lab asks for at most 2 pages excluding figures" "$TMP/repl.out" \
    && ok "long notes: a warning that the text is over two pages" || not_ok "long notes: $(grep -i pages "$TMP/repl.out")"
else
  skip_missing "chromium, pandoc or pdftotext" 5 "the DOCX and PDF drafts with notes"
fi

# An exact copy of the house muscle: the match against the house muscle is a
# tie, and the report says which tie-break decided it (issue 22), as the
# match seam decides it; it does not "win" by the order of the ids.
cp constraints/house.msl "$TMP/copy.msl"
"$TOW" report "$TMP/copy.msl" --out "$TMP/repc" --no-pdf > "$TMP/repc.out" 2>&1
line=$(grep -- 'against house ' "$TMP/repc.out")
echo "$line" | grep -q -- 'x(1) = +0.000 mm: tie, \(won\|lost\) on tie-break \(x_integral\|excitation_integral\|seed\)$' \
  && grep -q '<td class="l">tie, \(won\|lost\) on tie-break ' "$TMP/repc/report.html" \
  && ok "a copy of the house muscle: its house match is a tie, with the tie-break named" \
  || not_ok "a copy of the house muscle: its house match is a tie, with the tie-break named ($line)"

# An illegal entry: still a report, which says why.
sed 's/^max_force .*/max_force 2000/' entries/steady.msl > "$TMP/strong.msl"
"$TOW" report "$TMP/strong.msl" --out "$TMP/rep2" --no-pdf > "$TMP/rep2.out" 2>&1
rc=$?
[ "$rc" -eq 0 ] && grep -q 'ILLEGAL' "$TMP/rep2/report.html" && grep -q 'volume' "$TMP/rep2/report.html" \
  && ok "an illegal entry gets a report that says why" || not_ok "an illegal entry gets a report that says why (exit $rc)"
[ ! -e "$TMP/rep2/lab_report.pdf" ] && ok "--no-pdf writes no PDF" || not_ok "--no-pdf writes no PDF"
TOW_CHROMIUM=$TMP/no-such-chromium "$TOW" report "$E" --out "$TMP/rep3" > /dev/null 2> "$TMP/rep3.err"
rc=$?
[ "$rc" -eq 1 ] && grep -q -- '--no-pdf' "$TMP/rep3.err" && [ -s "$TMP/rep3/report.html" ] \
  && ok "no Chromium: the pages are written, exit 1, says --no-pdf" \
  || not_ok "no Chromium: the pages are written, exit 1, says --no-pdf (exit $rc)"

check_exit "report --help" 0 "$TOW" report --help
check_exit "report without an entry" 2 "$TOW" report
check_exit "report of a missing file" 2 "$TOW" report "$TMP/absent.msl" --out "$TMP/rep4" --no-pdf
check_exit "report, unknown option" 2 "$TOW" report "$E" --bogus

# ---- never overwrite a user's file silently (issue 14, item 7) ----
mkdir -p "$TMP/rep5"
echo "my notes" > "$TMP/rep5/report.html"
"$TOW" report "$E" --out "$TMP/rep5" --no-pdf > /dev/null 2>&1
grep -q "my notes" "$TMP/rep5/report.html.~1~" && grep -q 'Entry report' "$TMP/rep5/report.html" \
  && ok "report: a user's file in DIR is kept as NAME.~1~" || not_ok "report: a user's file in DIR is kept as NAME.~1~"
"$TOW" report "$E" --out "$TMP/rep5" --no-pdf > /dev/null 2>&1
[ ! -e "$TMP/rep5/report.html.~2~" ] && ok "report: its own earlier files are replaced, not backed up" \
  || not_ok "report: its own earlier files are replaced, not backed up"

"$TOW" simulate examples/tug_of_war.msl --out "$TMP/f.mot" > /dev/null 2>&1
echo "my figure" > "$TMP/f.png"
"$TOW" plot "$TMP/f.mot" > /dev/null 2> "$TMP/plot.err"
grep -q "my figure" "$TMP/f.png.~1~" && head -c 4 "$TMP/f.png" | grep -q PNG \
  && grep -q 'kept as' "$TMP/plot.err" \
  && ok "plot: an existing PREFIX.png is kept as PREFIX.png.~1~ and it says so" \
  || not_ok "plot: an existing PREFIX.png is kept as PREFIX.png.~1~ and it says so"
echo "again" > "$TMP/f.png"
"$TOW" plot "$TMP/f.mot" --force > /dev/null 2>&1
[ ! -e "$TMP/f.png.~2~" ] && head -c 4 "$TMP/f.png" | grep -q PNG && ok "plot --force replaces without a backup" \
  || not_ok "plot --force replaces without a backup"
# two files overlaid: one figure with both files' curves
sed 's/^(0.0, 0.0) (0.3, 1.0)/(0.0, 0.0) (0.2, 1.0)/' examples/tug_of_war.msl > "$TMP/changed.msl"
"$TOW" simulate "$TMP/changed.msl" --out "$TMP/g.mot" > /dev/null 2>&1
"$TOW" plot "$TMP/f.mot" "$TMP/g.mot" --out "$TMP/both" > "$TMP/both.out" 2>&1
grep -q '2 files' "$TMP/both.out" && grep -q 'f.mot: muscle_2_excitation' "$TMP/both.svg" \
  && grep -q 'g.mot: muscle_2_excitation' "$TMP/both.svg" && grep -q 'g.mot: x' "$TMP/both.svg" \
  && ok "plot A.mot B.mot overlays both files in one figure" || not_ok "plot A.mot B.mot overlays both files"
# an isometric motion: no flat x panel, but activation and force
"$TOW" isometric --ratios 2 --out "$TMP/isoo" --no-plot > /dev/null 2>&1
"$TOW" plot "$TMP/isoo/isometric_ratio_2.mot" --out "$TMP/isop" > "$TMP/isop.out" 2>&1
grep -q '2 panels' "$TMP/isop.out" && ! grep -q 'block translation' "$TMP/isop.svg" \
  && ok "plot of an isometric run: no flat x panel" || not_ok "plot of an isometric run: no flat x panel"
for cmd in isometric isokinetic; do
  mkdir -p "$TMP/$cmd-o"
  echo "mine" > "$TMP/$cmd-o/$cmd.csv"
  "$TOW" "$cmd" --ratios 1 --out "$TMP/$cmd-o" --no-plot > /dev/null 2>&1
  grep -q mine "$TMP/$cmd-o/$cmd.csv.~1~" && grep -q '^ratio,' "$TMP/$cmd-o/$cmd.csv" \
    && ok "$cmd: a user's file in --out is kept as NAME.~1~" || not_ok "$cmd: a user's file in --out is kept as NAME.~1~"
done
mkdir -p "$TMP/sw"
echo "mine" > "$TMP/sw/sweep_tendon_slack_length.csv"
"$TOW" sweep entries/steady.msl --param tendon_slack_length=0.15:0.25:3 --against constraints/house.msl \
  --out "$TMP/sw" --no-plot > /dev/null 2>&1
"$TOW" sweep entries/steady.msl --param optimal_fiber_length=0.08:0.12:3 --against constraints/house.msl \
  --out "$TMP/sw" --no-plot > /dev/null 2>&1
grep -q mine "$TMP/sw/sweep_tendon_slack_length.csv.~1~" && [ -s "$TMP/sw/sweep_tendon_slack_length.csv" ] \
  && [ -s "$TMP/sw/sweep_optimal_fiber_length.csv" ] \
  && ok "sweep: a user's file is kept, and a second parameter's sweep keeps the first's" \
  || not_ok "sweep: a user's file is kept, and a second parameter's sweep keeps the first's"
