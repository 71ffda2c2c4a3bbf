#!/usr/bin/env bash
# test_tournament.sh - `tow tournament` and `tow league` end to end: a
# disqualified entry is listed and absent from the bracket, hostile names are
# harmless, --jobs does not change results.json, the page loads in headless
# Chromium and shows the bracket.
. "$(dirname "$0")/lib.sh"
plan 65

E=$ROOT/entries
D=$TMP/entries
mkdir -p "$D"
cp "$E/sprinter.msl" "$E/feather.msl" "$E/steady.msl" "$E/early_bird.msl" "$D/"
# Breaks the volume and power rules (F0 2000 N x l0 10 cm / 35 N/cm^2 > 100 cm^3).
sed 's/^max_force 350 /max_force 2000 /' "$E/steady.msl" > "$D/toostrong.msl"
# Not a muscle file at all.
printf 'garbage\n\001\002\377\n' > "$D/garbage.msl"
# Hostile names: in the file name and as the muscle name.
sed 's/^beginmuscle steady/beginmuscle <script>alert(1)<\/script>/' "$E/steady.msl" \
    > "$D/<script>alert(2)<b>.msl"
sed 's/^beginmuscle steady/beginmuscle ..\/..\/x/' "$E/steady.msl" > "$D/q\"x'.msl"

json() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); $2" "$1"; }
export D ROOT TOW

# ---- tournament, one thread ----
snapshot() { (cd "$TMP" && find . -path ./out1 -prune -o -print | sort); }
snapshot > "$TMP/before.lst"
"$TOW" tournament "$D" --out "$TMP/out1" --jobs 1 > "$TMP/stdout1" 2> "$TMP/stderr1"
rc=$?
[ "$rc" -eq 0 ] && ok "tournament runs (exit 0)" || not_ok "tournament runs (exit $rc)"
for f in results.json bracket.txt index.html; do
  [ -s "$TMP/out1/$f" ] && ok "writes $f" || not_ok "writes $f"
done
cmp -s "$TMP/stdout1" "$TMP/out1/bracket.txt" && ok "bracket.txt is what was printed" \
  || not_ok "bracket.txt is what was printed"
check_grep "progress on stderr" 'round 1 of' "$TMP/stderr1"

# 6 files: 4 good + 2 hostile-named good, 2 disqualified.
json "$TMP/out1/results.json" '
ids = {e["id"] for e in d["entrants"]}
dq = {x["id"]: x for x in d["disqualified"]}
assert len(d["entrants"]) == 6, len(d["entrants"])
assert set(dq) == {"toostrong", "garbage"}, dq.keys()
assert any("volume" in r for r in dq["toostrong"]["reasons"]), dq["toostrong"]
assert all(x["reasons"] for x in dq.values())
for m in d["matches"]:
    for k in ("round", "left", "right", "x1", "winner", "tiebreak", "margin", "motion_file"):
        assert k in m, k
    assert m["left"] in ids and m["right"] in ids and m["winner"] in (m["left"], m["right"])
    assert "toostrong" not in (m["left"], m["right"])
    assert (m["x1"] < 0) == (m["winner"] == m["left"]) or abs(m["x1"]) <= 1e-6
    assert abs(m["margin"] - abs(m["x1"])) == 0
    assert m["tiebreak"] in ("none", "x_integral", "excitation_integral", "seed")
# 6 entrants: bracket of 8, 2 byes to seeds 1 and 2, 5 matches.
assert d["size"] == 8 and len(d["matches"]) == 5, (d["size"], len(d["matches"]))
seed = {e["id"]: e["seed"] for e in d["entrants"]}
assert sorted(seed[b["entry"]] for b in d["byes"]) == [1, 2]
assert d["champion"] == d["matches"][-1]["winner"]
' && ok "results.json: entrants, disqualifications with reasons, match fields, byes" \
  || not_ok "results.json: entrants, disqualifications with reasons, match fields, byes"

# Identical muscles (steady and the two hostile-named copies of it) tie exactly
# at x(1) = 0 by symmetry, so any match between two of them uses the chain.
json "$TMP/out1/results.json" '
same = {"steady"} | {e["id"] for e in d["entrants"] if "alert" in e["id"] or e["id"].startswith("_")}
for m in d["matches"]:
    if m["left"] in same and m["right"] in same:
        assert abs(m["x1"]) <= 1e-6 and m["tiebreak"] != "none", m
' && ok "identical entries go to the tie-break chain" || not_ok "identical entries go to the tie-break chain"

grep -q 'toostrong' "$TMP/out1/bracket.txt" && ! sed -n '/^Disqualified/q;p' "$TMP/out1/bracket.txt" | grep -q toostrong \
  && ok "disqualified entry listed, absent from the text bracket" \
  || not_ok "disqualified entry listed, absent from the text bracket"

# ---- hostile names ----
! grep -q '<script>alert' "$TMP/out1/index.html" && ! grep -q 'alert(2)<b>' "$TMP/out1/index.html" \
  && grep -q 'alert(2)&lt;b&gt;' "$TMP/out1/index.html" \
  && ok "names are escaped in the page" || not_ok "names are escaped in the page"
[ "$(grep -o '<script' "$TMP/out1/index.html" | wc -l)" -eq 2 ] \
  && ok "only the page's own two script elements" || not_ok "only the page's own two script elements"
# Every file stays in the output folder: nothing new anywhere else under TMP
# (stdout1, stderr1 and the listing are the test's own).
snapshot | grep -v -e '^\./stdout1$' -e '^\./stderr1$' -e '^\./before\.lst$' -e '^\./after\.lst$' > "$TMP/after.lst"
grep -v -e '^\./before\.lst$' "$TMP/before.lst" > "$TMP/before2.lst"
cmp -s "$TMP/before2.lst" "$TMP/after.lst" && ok "nothing written outside --out" \
  || not_ok "nothing written outside --out ($(diff "$TMP/before2.lst" "$TMP/after.lst" | head -3))"
bad=$(cd "$TMP/out1" && find . -name '*..*' -o -name '*<*' -o -name '*.tmp.*' | head -1)
[ -z "$bad" ] && ok "output file names sanitized, no temporary leftovers" \
  || not_ok "output file names sanitized, no temporary leftovers ($bad)"
n_mot=$(ls "$TMP/out1/matches" | grep -c '\.mot$')
[ "$n_mot" -eq 5 ] && ok "one motion file per match" || not_ok "one motion file per match ($n_mot)"
head -6 "$TMP/out1/matches/$(ls "$TMP/out1/matches" | head -1)" | grep -q '^endheader$' \
  && ok "motion files are OpenSim storage" || not_ok "motion files are OpenSim storage"

# ---- determinism over --jobs ----
# The same command but --jobs (which the record leaves out), from the same
# folder: results.json and the page differ only in the date line.
mkdir -p "$TMP/j1" "$TMP/j2"
(cd "$TMP/j1" && "$TOW" tournament "$D" --out out --jobs 1 > /dev/null 2>&1)
(cd "$TMP/j2" && "$TOW" tournament "$D" --out out --jobs 2 > /dev/null 2>&1)
nodate() { grep -v -e '"date":' -e '^20[0-9][0-9]-[0-9][0-9]-[0-9][0-9]T' "$1"; }
cmp -s <(nodate "$TMP/j1/out/results.json") <(nodate "$TMP/j2/out/results.json") \
  && ok "results.json byte-identical for --jobs 1 and --jobs 2 but the date" \
  || not_ok "results.json byte-identical for --jobs 1 and --jobs 2 but the date"
cmp -s <(nodate "$TMP/j1/out/index.html") <(nodate "$TMP/j2/out/index.html") \
  && ok "index.html byte-identical for --jobs 1 and --jobs 2 but the date" \
  || not_ok "index.html byte-identical for --jobs 1 and --jobs 2 but the date"
(cd "$TMP/j1" && SOURCE_DATE_EPOCH=1700000000 "$TOW" tournament "$D" --out e1 --jobs 1 > /dev/null 2>&1)
grep -q '"date": "2023-11-14T22:13:20Z"' "$TMP/j1/e1/results.json" \
  && ok "SOURCE_DATE_EPOCH sets the date (UTC, ISO 8601)" || not_ok "SOURCE_DATE_EPOCH sets the date (UTC, ISO 8601)"

# ---- provenance (issue 14): checked against sha256sum of the files themselves ----
json "$TMP/j1/out/results.json" '
import hashlib, os, re, subprocess
D = os.environ["D"]; root = os.environ["ROOT"]; tow = os.environ["TOW"]
def sha(p): return hashlib.sha256(open(p, "rb").read()).hexdigest()
for e in d["entrants"]:
    assert e["sha256"] == sha(os.path.join(D, e["file"])), e["id"]
assert d["rules_sha256"] == sha(os.path.join(root, "constraints/rules.txt")), d["rules_sha256"]
assert d["house_sha256"] == sha(os.path.join(root, "constraints/house.msl"))
version = subprocess.run([tow, "--version"], capture_output=True, text=True).stdout.splitlines()[0]  # line 2: SUNDIALS
assert d["tool"] == version, (d["tool"], version)
# Published, so an absolute path is cut to its file name (issue 25 item 4).
assert d["command"] == "tow tournament " + os.path.basename(D) + " --out out", d["command"]
assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ", d["date"]), d["date"]
' && ok "results.json provenance: entry, rules and house SHA-256 as sha256sum says, tool, command, date" \
  || not_ok "results.json provenance: entry, rules and house SHA-256 as sha256sum says, tool, command, date"
# A path through a folder whose name needs quotes (an apostrophe, a space)
# is cut to its last name, itself quoted as one word, so the command can be
# typed back and names none of the folders.
Q="$TMP/ann's subs/week 1"
mkdir -p "$Q" && cp "$D"/*.msl "$Q"/
(cd "$TMP/j1" && "$TOW" tournament "$Q/" --rules="$ROOT/constraints/rules.txt" --out q --no-motion > /dev/null 2>&1)
eq "results.json command: a quoted absolute path and an --opt=PATH cut to their names" \
  "$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["command"])' "$TMP/j1/q/results.json")" \
  "tow tournament 'week 1' --rules=rules.txt --out q --no-motion"
want=$(sha256sum "$D/sprinter.msl" | cut -c1-64)
[ "$(sha256sum "$TMP/j1/out/entries/sprinter.msl" | cut -c1-64)" = "$want" ] \
  && grep -q "$want" "$TMP/j1/out/index.html" \
  && ok "OUT/entries/ID.msl is the file as checked, and the page shows its SHA-256" \
  || not_ok "OUT/entries/ID.msl is the file as checked, and the page shows its SHA-256"

# ---- one naming of rounds, one rounding ----
json "$TMP/out1/results.json" '
names = {m["label"] for m in d["matches"]}
assert "Final" in names and "Semifinal 1" in names, names
for m in d["matches"]:
    assert m["x1_mm"] == "%+.3f" % (1000 * m["x1"]) or (m["x1"] == 0 and m["x1_mm"] == "+0.000"), m
' && ok "results.json names every match and gives x(1) in mm rounded once" \
  || not_ok "results.json names every match and gives x(1) in mm rounded once"
final_mm=$(json "$TMP/out1/results.json" 'print([m["x1_mm"] for m in d["matches"] if m["label"] == "Final"][0])')
grep -q -- "Final: .* x(1) = $final_mm mm" "$TMP/stderr1" && grep -q "^Final$" "$TMP/out1/bracket.txt" \
  && grep -q -- "x(1) = *$final_mm mm" "$TMP/out1/bracket.txt" && grep -q -- "x(1) = $final_mm mm" "$TMP/out1/index.html" \
  && ok "the Final is named and rounded the same on the terminal, in bracket.txt and on the page" \
  || not_ok "the Final is named and rounded the same on the terminal, in bracket.txt and on the page"

# ---- league ----
(cd "$TMP/j1" && "$TOW" league "$D" --out lg --jobs 1 --seeding name > /dev/null 2>&1)
(cd "$TMP/j2" && "$TOW" league "$D" --out lg --jobs 2 --seeding name > /dev/null 2>&1)
ln -s "$TMP/j1/lg" "$TMP/lg1"
cmp -s <(nodate "$TMP/j1/lg/results.json") <(nodate "$TMP/j2/lg/results.json") \
  && ok "league results.json byte-identical for --jobs 1 and --jobs 2" \
  || not_ok "league results.json byte-identical for --jobs 1 and --jobs 2"
json "$TMP/lg1/results.json" '
n = len(d["entrants"])
assert len(d["matches"]) == n * (n - 1) // 2
pts = sum(s["points"] for s in d["standings"])
assert pts == n * (n - 1) // 2, pts          # one point per match, however split
P = d["margin_matrix"]["pull"]
assert all(P[i][j] == -P[j][i] for i in range(n) for j in range(n))
assert [s["rank"] for s in d["standings"]] == list(range(1, n + 1))
' && ok "league: every pair once, points sum, antisymmetric margins" \
  || not_ok "league: every pair once, points sum, antisymmetric margins"
check_grep "league page has the heat map" 'id="heatmap"' "$TMP/lg1/index.html"

# ---- refusals and options ----
before=$(ls -A "$D" | wc -l)
check_exit "refuses --out equal to the entries folder" 1 "$TOW" tournament "$D" --out "$D"
[ "$(ls -A "$D" | wc -l)" -eq "$before" ] && ok "entries folder untouched" || not_ok "entries folder untouched"
check_exit "--help" 0 "$TOW" tournament --help
check_exit "league --help" 0 "$TOW" league --help
check_exit "unknown option" 2 "$TOW" tournament "$D" --bogus
check_exit "bad seeding" 2 "$TOW" tournament "$D" --seeding best
check_exit "missing folder exits 2, as every unreadable input (issue 23)" 2 "$TOW" tournament "$TMP/nonexistent" --out "$TMP/o3"
"$TOW" tournament "$D" --out "$TMP/o4" --seeding random:7 --no-motion > /dev/null 2>&1 \
  && [ -z "$(ls "$TMP/o4/matches" 2>/dev/null)" ] && ok "--seeding random, --no-motion writes no .mot" \
  || not_ok "--seeding random, --no-motion writes no .mot"
mkdir -p "$TMP/empty"
check_exit "empty folder: exit 1" 1 "$TOW" tournament "$TMP/empty" --out "$TMP/o6"
json "$TMP/o6/results.json" 'assert d["champion"] is None and d["matches"] == []' \
  && ok "empty folder: a report with no champion" || not_ok "empty folder: a report with no champion"
printf 'feather\nsprinter\n' > "$TMP/seeds.txt"
"$TOW" tournament "$D" --out "$TMP/o5" --seeding "list:$TMP/seeds.txt" > /dev/null 2>&1
json "$TMP/o5/results.json" '
s = {e["id"]: e["seed"] for e in d["entrants"]}
assert s["feather"] == 1 and s["sprinter"] == 2, s
' && ok "--seeding list:FILE" || not_ok "--seeding list:FILE"

# ---- the page in a browser ----
CHROME=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$CHROME" ]; then
  echo "ok # skip no chromium"
else
  prof=$(mktemp -d)
  timeout 90 "$CHROME" --headless --no-sandbox --disable-gpu --disable-background-networking \
    --disable-component-update --disable-sync --no-first-run --user-data-dir="$prof" \
    --dump-dom "file://$TMP/out1/index.html" > "$TMP/dom.html" 2> /dev/null
  rm -rf "$prof"
  champ=$(json "$TMP/out1/results.json" 'print(d["champion"])')
  python3 - "$TMP/dom.html" "$champ" <<'EOF' && ok "page loads in Chromium and shows the bracket" || not_ok "page loads in Chromium and shows the bracket"
import sys, re
dom = open(sys.argv[1], encoding="utf-8", errors="replace").read()
champ = sys.argv[2]
assert 'data-ready="1"' in dom, "script did not finish"
bracket = dom[dom.index('id="bracket"'):dom.index('id="viewer"')]
assert len(re.findall(r'class="rhead"', bracket)) == 4, "3 rounds + champion column"
assert len(re.findall(r'class="match[ "]', bracket)) == 5, "5 played matches"
assert 'toostrong' not in bracket and 'garbage' not in bracket
assert re.search(r'data-round="champion">' + re.escape(champ) + '<', bracket)
assert dom.count('<path') >= 5, "curves drawn"
assert '<script>alert' not in dom
EOF
fi
# ---- one scanner: what in a folder plays (issue 12) ----
F=$TMP/scan
mkdir -p "$F" "$TMP/elsewhere"
cp "$E/sprinter.msl" "$E/feather.msl" "$F/"
cp "$E/steady.msl" "$F/.hidden.msl"            # hidden: listed, does not play
cp "$E/early_bird.msl" "$F/UPPER.MSL"          # any letter case of .msl plays
cp "$E/pennate30.msl" "$TMP/elsewhere/outside.msl"
ln -s "$TMP/elsewhere/outside.msl" "$F/link_out.msl"   # leaves the folder: listed
ln -s "sprinter.msl" "$F/link_in.msl"                  # stays inside: plays
mkdir "$F/folder.msl"                                  # a folder: listed
mkfifo "$F/pipe.msl"                                   # a FIFO: listed, never waited on
printf '#include "sprinter.msl"\n' > "$F/includer.msl" # #include: rule self_contained
timeout 60 "$TOW" tournament "$F" --out "$TMP/scan_out" --seeding name > /dev/null 2> "$TMP/scan.err"
rc=$?
[ "$rc" -eq 0 ] && ok "tournament over a folder with a FIFO finishes (exit 0)" \
  || not_ok "tournament over a folder with a FIFO finishes (exit $rc)"
json "$TMP/scan_out/results.json" '
ids = sorted(e["id"] for e in d["entrants"])
assert ids == ["UPPER", "feather", "link_in", "sprinter"], ids
dq = {x["file"]: " ".join(x["reasons"]) for x in d["disqualified"]}
assert "hidden" in dq[".hidden.msl"], dq
assert "outside the folder" in dq["link_out.msl"], dq
assert "folder" in dq["folder.msl"] and "FIFO" in dq["pipe.msl"], dq
assert "self_contained" in dq["includer.msl"], dq
' && ok "scanner: case, hidden, symlinks, folders, FIFOs, #include listed with reasons" \
  || not_ok "scanner: case, hidden, symlinks, folders, FIFOs, #include listed with reasons"
"$TOW" check "$F" > "$TMP/scan_check.txt" 2>&1
grep -q "\.hidden\.msl': not an entrant: hidden" "$TMP/scan_check.txt" \
  && grep -q "pipe\.msl': not an entrant: a FIFO" "$TMP/scan_check.txt" \
  && grep -q "UPPER.MSL': early_bird: legal" "$TMP/scan_check.txt" \
  && grep -q "includer.msl': .*ILLEGAL" "$TMP/scan_check.txt" \
  && ok "tow check DIR sees the tournament's entrants and skips" \
  || not_ok "tow check DIR sees the tournament's entrants and skips"

# ---- output confined to --out (issue 12) ----
O=$TMP/conf
mkdir -p "$O" "$TMP/victim"
echo "keep me" > "$TMP/victim/keep.mot"
ln -s "$TMP/victim" "$O/matches"
check_exit "a symlinked OUT/matches is refused" 1 "$TOW" tournament "$D" --out "$O"
[ "$(ls "$TMP/victim")" = "keep.mot" ] && ok "nothing written or removed through the symlink" \
  || not_ok "nothing written or removed through the symlink ($(ls "$TMP/victim" | head -3))"
rm "$O/matches"
echo "my notes" > "$O/index.html"
mkdir "$O/matches" && echo "mine" > "$O/matches/mine.mot"
"$TOW" tournament "$D" --out "$O" > /dev/null 2>&1
grep -q "my notes" "$O/index.html.~1~" && ok "a user's file in OUT is kept as a numbered backup" \
  || not_ok "a user's file in OUT is kept as a numbered backup"
[ -f "$O/matches/mine.mot" ] && ok "a file the run did not make is never removed" \
  || not_ok "a file the run did not make is never removed"
"$TOW" tournament "$D" --out "$O" --no-motion > /dev/null 2>&1
[ "$(ls "$O/matches")" = "mine.mot" ] && ok "a later run removes only the motion files it made" \
  || not_ok "a later run removes only the motion files it made ($(ls "$O/matches" | head -3))"
[ ! -e "$O/index.html.~2~" ] && ok "the run's own earlier files are replaced, not backed up" \
  || not_ok "the run's own earlier files are replaced, not backed up"
check_exit "--out=DIR form" 0 "$TOW" tournament "$D" --out="$TMP/eq" --no-motion

# ---- ties no one can buy (issue 22, SPEC 5) ----
# Three copies of the house muscle and zed, the same with its excitation step
# at 0.500000003 s: physically no stronger, its excitation integral 3e-9 s
# smaller. A difference within SPEC's bands (1e-6 m s, 1e-6 s) decides
# nothing: every match is a tie decided by seed, the seeds drawn by lot among
# four equal pulls, and zed is champion only in the draws that make it seed 1.
Z=$TMP/zed
mkdir -p "$Z"
for c in copy1 copy2 copy3; do
  sed "s/^beginmuscle house/beginmuscle $c/" "$ROOT/constraints/house.msl" > "$Z/$c.msl"
done
sed -e 's/^beginmuscle house/beginmuscle zed/' -e 's/^(0\.5, 1\.0)/(0.500000003, 1.0)/' \
  "$ROOT/constraints/house.msl" > "$Z/zed.msl"
grep -q '^(0.500000003, 1.0)' "$Z/zed.msl" && ok "zed's step is 3 ns late" || not_ok "zed's step is 3 ns late"
zed_ok=1; zed_best=0
for d in 1 2 3 4 5 6 7 8; do
  "$TOW" tournament "$Z" --out "$TMP/zo$d" --no-motion --draw-seed "$d" > "$TMP/zo$d.txt" 2>&1 || zed_ok=0
  json "$TMP/zo$d/results.json" '
seed = {e["id"]: e["seed"] for e in d["entrants"]}
assert d["draw"]["seed"] == "'"$d"'" and d["draw"]["seed_from"] == "--draw-seed"
assert [l["among"] for l in d["draw"]["lots"]] == [4], d["draw"]
assert all(e["seed_by_lot"] == {"group": 1, "among": 4} for e in d["entrants"])
for m in d["matches"]:
    assert m["tiebreak"] == "seed" and m["seed_drawn"] and m["certain"], m
    assert m["winner"] == min((m["left"], m["right"]), key=seed.get), m
assert seed[d["champion"]] == 1
print(seed["zed"])' > "$TMP/zseed" 2>&1 || zed_ok=0
  [ "$(cat "$TMP/zseed")" = 1 ] && zed_best=$((zed_best + 1))
done
[ "$zed_ok" = 1 ] && ok "a 3 ns trim wins no tie: every match decided by seed, drawn by lot" \
  || not_ok "a 3 ns trim wins no tie: every match decided by seed, drawn by lot ($(cat "$TMP/zseed"))"
[ "$zed_best" -lt 8 ] && ok "zed is seed 1 only by the draw ($zed_best of 8 draws)" \
  || not_ok "zed is seed 1 in every draw"
check_grep "bracket.txt says where a lot decided" 'seed 1 by lot among 4 equal pulls' "$TMP/zo1/bracket.txt"
check_grep "bracket.txt names a drawn seed tie-break" 'tie-break: seed \(drawn\)' "$TMP/zo1/bracket.txt"
check_grep "the page says where a lot decided" 'by lot among 4 equal pulls' "$TMP/zo1/index.html"

# The default draw seed comes from the inputs, not from names: a rerun draws
# the same; the same files under other names draw the same seed for the same
# contents.
"$TOW" tournament "$Z" --out "$TMP/zd1" --no-motion > /dev/null 2>&1
"$TOW" tournament "$Z" --out "$TMP/zd2" --no-motion > /dev/null 2>&1
R=$TMP/zed_renamed
mkdir -p "$R"
for f in "$Z"/*.msl; do cp "$f" "$R/zz_$(basename "$f" .msl | tr a-z A-Z).msl"; done
"$TOW" tournament "$R" --out "$TMP/zd3" --no-motion > /dev/null 2>&1
by_content() { json "$1" 'print(d["draw"]["seed"], sorted((e["sha256"], e["seed"]) for e in d["entrants"]))'; }
[ -n "$(by_content "$TMP/zd1/results.json")" ] \
  && [ "$(by_content "$TMP/zd1/results.json")" = "$(by_content "$TMP/zd2/results.json")" ] \
  && ok "a rerun draws the same lots" || not_ok "a rerun draws the same lots"
[ "$(by_content "$TMP/zd1/results.json")" = "$(by_content "$TMP/zd3/results.json")" ] \
  && ok "renaming the files changes no lot" || not_ok "renaming the files changes no lot"
json "$TMP/zd1/results.json" 'assert d["draw"]["seed_from"].startswith("SHA-256")' \
  && ok "results.json records the derived draw seed" || not_ok "results.json records the derived draw seed"
check_exit "--draw-seed wants a non-negative integer" 2 "$TOW" tournament "$Z" --draw-seed -1
check_exit "--draw-seed rejects garbage" 2 "$TOW" league "$Z" --draw-seed 12x

# A league of identical entries and one 3 ns trim: the copies' matches are
# certain ties in one run (the same physics), the trim's are ties certified
# by replays, and the trim is no better than any copy: it is placed by the lot.
L=$TMP/same
mkdir -p "$L"
for i in 01 02 03 04 05 06 07 08 09 10 11; do
  sed "s/^beginmuscle steady/beginmuscle c$i/" "$ROOT/entries/steady.msl" > "$L/c$i.msl"
done
sed -e 's/^beginmuscle steady/beginmuscle trim/' -e 's/^ *(0\.5, 1)/(0.500000003, 1)/' \
  "$ROOT/entries/steady.msl" > "$L/trim.msl"
grep -q '^(0.500000003, 1)' "$L/trim.msl" && ok "the trim is 3 ns late" || not_ok "the trim is 3 ns late"
"$TOW" league "$L" --out "$TMP/lo" --no-motion > /dev/null 2>&1
json "$TMP/lo/results.json" '
ms = d["matches"]
assert len(ms) == 66
for m in ms:
    trim = "trim" in (m["left"], m["right"])
    assert m["certain"] and m["tiebreak"] == "seed" and m["seed_drawn"], m
    assert (m["runs"] > 1) == trim, m
st = {s["id"]: s for s in d["standings"]}
assert all(s["points"] == 5.5 and s["ties"] == 11 for s in d["standings"])
# Level on points and total margin within the band: the places follow the
# seeds, which the lot drew, so the trim has exactly a copy'"'"'s chances.
seed = {e["id"]: e["seed"] for e in d["entrants"]}
ranked = sorted(d["standings"], key=lambda s: s["rank"])
assert [seed[s["id"]] for s in ranked] == list(range(1, 13)), ranked
assert [l["among"] for l in d["draw"]["lots"]] == [12]' \
  && ok "identical entries tie certainly in one run; the trim is no better than a copy" \
  || not_ok "identical entries tie certainly in one run; the trim is no better than a copy"

# ---- The decision chain pinned by conflicts (issue 29, item 1) ----
# Entries made from the house muscle with other step excitations; the
# winner SPEC 5 names follows from numbers known without the chain: the step
# lengths (excitation integrals), x(1) and the x integral as results.json
# reports them (their signs disagree in each case), muscles whose tendon is
# longer than the path (they never pull: x(t) = 0 exactly).
C=$TMP/chain
mkdir -p "$C"
# house_with NAME EXCITATION-POINTS [TENDON-SLACK]: the house muscle renamed,
# its excitation replaced (points as "(t, u)" lines).
house_with() {
  local name=$1 points=$2 slack=${3:-0.2}
  awk -v name="$name" -v pts="$points" -v slack="$slack" '
    /^beginmuscle house/ { print "beginmuscle " name; next }
    /^tendon_slack_length/ { print "tendon_slack_length " slack; next }
    /^beginexcitation/ { print; n = split(pts, p, ";"); for (i = 1; i <= n; i++) print p[i]; skip = 1; next }
    /^endexcitation/ { skip = 0 }
    !skip { print }' "$ROOT/constraints/house.msl"
}
final() { json "$1/results.json" "m = [m for m in d['matches'] if m['left'] != m['right']][-1]; $2"; }

# x(1) against the x integral and the seed: early (on 0..0.4 s) pulls the
# block onto its side, late (on 0.2..0.6 s) pulls it back over the line by
# t = 1 s; the block spent more of the match on early's side, early is the
# better seed (it pulls the house harder), equal excitation (0.4 s): late wins.
mkdir -p "$C/a"
house_with early '(0.0, 1.0);(0.4, 0.0)' > "$C/a/early.msl"
house_with late '(0.0, 0.0);(0.2, 1.0);(0.6, 0.0)' > "$C/a/late.msl"
"$TOW" tournament "$C/a" --out "$TMP/ca" --no-motion > /dev/null 2>&1
# and the other orientation: late made seed 1 (on the left) by a seed list
printf 'late\nearly\n' > "$C/a.list"
"$TOW" tournament "$C/a" --out "$TMP/ca2" --no-motion --seeding "list:$C/a.list" > /dev/null 2>&1
final "$TMP/ca2" '
assert m["left"] == "late" and m["x1"] < -1e-3 and m["x_integral"] > 1e-3, m
assert m["winner"] == "late" and m["tiebreak"] == "none", m' &&
final "$TMP/ca" '
early_left = m["left"] == "early"
k = 1 if early_left else -1          # k * x > 0: on late'"'"'s side
assert k * m["x1"] > 1e-3 and k * m["x_integral"] < -1e-3, m
assert abs(m["excitation_integral"][0] - 0.4) < 1e-12 and abs(m["excitation_integral"][1] - 0.4) < 1e-12
seed = {e["id"]: e["seed"] for e in d["entrants"]}
assert seed["early"] == 1, seed
assert m["winner"] == "late" and m["tiebreak"] == "none" and d["champion"] == "late", m' \
  && ok "chain: x(1) on late's side beats the x integral and the seed on early's" \
  || not_ok "chain: x(1) on late's side beats the x integral and the seed on early's"

# The x integral against the excitation integral and the seed: late's
# switch-on time bisected (tow simulate at rtol 1e-12) until x(1) = 0 within
# 1e-9 m; early (on 0..0.45 s) held the block on its side most of the match,
# late has the smaller excitation integral (0.4 s) and is made the better seed
# by --seeding list: early wins, by the x integral.
mkdir -p "$C/b"
house_with early '(0.0, 1.0);(0.45, 0.0)' > "$C/b/early.msl"
house_with late '(0.0, 0.0);(T_ON, 1.0);(T_OFF, 0.0)' > "$C/late.in"
x1=$(python3 - "$TOW" "$C/b" "$C/late.in" <<'PY'
import json, subprocess, sys
tow, folder, template = sys.argv[1:4]
text = open(template).read()
def x1_at(t):
    with open(folder + "/late.msl", "w") as f:
        f.write(text.replace("T_ON", repr(t)).replace("T_OFF", repr(t + 0.4)))
    out = subprocess.run([tow, "simulate", folder + "/early.msl", folder + "/late.msl",
                          "--passive", "off", "--rtol", "1e-12", "--json"],
                         capture_output=True, text=True).stdout
    return json.loads(out)["x1"]
lo, hi = 0.2, 0.21            # x(1) > 0 at 0.2 s, < 0 at 0.21 s
x = x1_at(lo)
for _ in range(60):
    mid = (lo + hi) / 2
    x = x1_at(mid)
    if abs(x) <= 1e-9:
        break
    if x > 0: lo = mid
    else: hi = mid
print(repr(x))
PY
)
printf 'late\nearly\n' > "$C/b.list"
"$TOW" tournament "$C/b" --out "$TMP/cb" --no-motion --seeding "list:$C/b.list" > /dev/null 2>&1
final "$TMP/cb" '
k = 1 if m["left"] == "early" else -1
ie = 0 if m["left"] == "early" else 1
assert abs(m["x1"]) <= 1e-7 and m["certain"], m
assert k * m["x_integral"] < -1e-3, m
assert abs(m["excitation_integral"][ie] - 0.45) < 1e-12 and abs(m["excitation_integral"][1 - ie] - 0.4) < 1e-12, m
assert {e["id"]: e["seed"] for e in d["entrants"]}["late"] == 1
assert m["winner"] == "early" and m["tiebreak"] == "x_integral", m' \
  && ok "chain: the x integral beats the excitation integral and the seed (x(1) = $x1 m)" \
  || not_ok "chain: the x integral beats the excitation integral and the seed (x(1) = $x1 m)"

# The excitation integral against the seed, and its band: muscles that never
# pull (32 cm tendons on a 30 cm path) tie at x = 0 with an x integral of 0;
# slow (on from 0.7 s: 0.3 s) against on (from 0.5 s: 0.5 s): slow wins
# whatever seed the lot gives it; trim (from 0.5000005 s: 5e-7 s less than
# on) is within the band: the better seed wins.
mkdir -p "$C/c" "$C/d"
house_with on '(0.0, 0.0);(0.5, 1.0)' 0.32 > "$C/c/on.msl"
house_with slow '(0.0, 0.0);(0.7, 1.0)' 0.32 > "$C/c/slow.msl"
cp "$C/c/on.msl" "$C/d/on.msl"
house_with trim '(0.0, 0.0);(0.5000005, 1.0)' 0.32 > "$C/d/trim.msl"
exc_ok=1; slow_seed1=0; trim_seed1=0
for draw in 1 2 3 4; do
  "$TOW" tournament "$C/c" --out "$TMP/cc$draw" --no-motion --draw-seed $draw > /dev/null 2>&1
  "$TOW" tournament "$C/d" --out "$TMP/cd$draw" --no-motion --draw-seed $draw > /dev/null 2>&1
  final "$TMP/cc$draw" '
assert m["x1"] == 0 and m["x_integral"] == 0 and m["winner"] == "slow" and m["tiebreak"] == "excitation_integral", m' || exc_ok=0
  final "$TMP/cd$draw" '
seed = {e["id"]: e["seed"] for e in d["entrants"]}
assert m["x1"] == 0 and m["tiebreak"] == "seed" and seed[m["winner"]] == 1, m' || exc_ok=0
  json "$TMP/cc$draw/results.json" 'assert [e for e in d["entrants"] if e["id"] == "slow"][0]["seed"] == 1' 2> /dev/null && slow_seed1=$((slow_seed1 + 1))
  json "$TMP/cd$draw/results.json" 'assert [e for e in d["entrants"] if e["id"] == "trim"][0]["seed"] == 1' 2> /dev/null && trim_seed1=$((trim_seed1 + 1))
done
[ "$exc_ok" = 1 ] && [ "$slow_seed1" -lt 4 ] && [ "$trim_seed1" -gt 0 ] && [ "$trim_seed1" -lt 4 ] \
  && ok "chain: the smaller excitation integral beats the seed; 5e-7 s decides nothing (seeds by lot)" \
  || not_ok "chain: the smaller excitation integral beats the seed; 5e-7 s decides nothing ($exc_ok, slow seed 1 in $slow_seed1 of 4, trim in $trim_seed1)"

# The pull against the lot, and the league's chain: early pulls the house
# hard (a distinct pull: seed 1 in every draw); on and slow, whose tendons
# are slack at x = 0, hardly move it (pulls equal within 1e-6 m: their seeds
# by lot). In the league on and slow draw (x(1) = 0: half a point each,
# head-to-head level) though slow wins their match by the excitation
# integral; both lose to early, on by far less (its total margin is the
# larger): on places second in every draw, by margin, whatever the seeds.
mkdir -p "$C/e"
cp "$C/c/on.msl" "$C/c/slow.msl" "$C/a/early.msl" "$C/e/"
lot_ok=1; slow_seed2=0
for draw in 1 2 3 4; do
  "$TOW" league "$C/e" --out "$TMP/ce$draw" --no-motion --draw-seed $draw > /dev/null 2>&1
  json "$TMP/ce$draw/results.json" '
seed = {e["id"]: e["seed"] for e in d["entrants"]}
assert seed["early"] == 1, seed
st = sorted(d["standings"], key=lambda s: s["rank"])
assert [s["id"] for s in st] == ["early", "on", "slow"], st
assert st[0]["points"] == 2 and st[1]["points"] == 0.5 and st[2]["points"] == 0.5, st
assert st[1]["head_to_head"] == st[2]["head_to_head"], st
assert st[1]["total_margin"] > st[2]["total_margin"] + 1e-3, st
m = [m for m in d["matches"] if {m["left"], m["right"]} == {"on", "slow"}][0]
assert m["x1"] == 0 and m["winner"] == "slow" and m["tiebreak"] == "excitation_integral", m' || lot_ok=0
  json "$TMP/ce$draw/results.json" 'assert [e for e in d["entrants"] if e["id"] == "slow"][0]["seed"] == 2' 2> /dev/null && slow_seed2=$((slow_seed2 + 1))
done
[ "$lot_ok" = 1 ] && [ "$slow_seed2" -gt 0 ] && [ "$slow_seed2" -lt 4 ] \
  && ok "chain: a distinct pull beats the lot; a league places a draw by total margin, not by the match's tie-break or the seed" \
  || not_ok "chain: a distinct pull beats the lot; a league places a draw by total margin ($lot_ok, slow seed 2 in $slow_seed2 of 6)"
