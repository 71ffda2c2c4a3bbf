#!/usr/bin/env bash
# test_serve.sh - `tow serve` and `tow roster` over real HTTP: curl against
# servers on loopback with --port 0, one case of issue 15 after another.
# Assertions are about what is stored and answered (bytes, SHA-256 from
# sha256sum, status codes, JSON fields read with jq), never about speed;
# the only time limits are guards against a hang.
. "$(dirname "$0")/lib.sh"
plan 237

for tool in curl jq sha256sum timeout; do
  command -v $tool > /dev/null || { not_ok "$tool is installed (bash scripts/install-deps)"; exit 0; }
done

E=$ROOT/entries
PIDS=()
cleanup() { for p in "${PIDS[@]}"; do kill -KILL "$p" 2> /dev/null; done; rm -rf "$TMP"; }
trap cleanup EXIT
mkdir -p "$TMP/pages"
PAGE=0

# start NAME ARGS...: start `tow serve ARGS` in the background; URL, PORT and
# PID are set once it printed its listening line. 1 if it did not start.
start() {
  local name=$1 i
  shift
  "$TOW" serve "$@" > "$TMP/$name.out" 2> "$TMP/$name.log" &
  PID=$!
  PIDS+=("$PID")
  URL=
  for i in $(seq 1 300); do        # hang guard: 30 s
    URL=$(sed -n 's/^listening on //p' "$TMP/$name.out" 2> /dev/null)
    [ -n "$URL" ] && break
    kill -0 "$PID" 2> /dev/null || return 1
    sleep 0.1
  done
  [ -n "$URL" ] || return 1
  PORT=$(echo "$URL" | sed -n 's|^https\{0,1\}://[^/]*:\([0-9]*\)/$|\1|p')
  URL=${URL%/}                     # then "$URL/api/submit"
}
# stop: SIGTERM the server, wait; the exit status is stop's.
stop() { kill -TERM "$PID"; wait "$PID"; }

# req NAME CURL-ARGS...: run curl, the body to $TMP/NAME (also kept for the
# token scan), headers to $TMP/NAME.h; prints the status code.
req() {
  local name=$1
  shift
  curl -s -o "$TMP/$name" -D "$TMP/$name.h" -w '%{http_code}' --max-time 60 "$@"
  cp "$TMP/$name" "$TMP/pages/$((PAGE++)).$name" 2> /dev/null
}
tok() { awk -v n="$1" '$1 == n { print $2 }' "$ROSTER"; }
sha() { sha256sum "$1" | cut -d' ' -f1; }
# eq NAME GOT WANT
# version NAME K: a legal entry (sprinter's muscle) distinct for NAME and K
version() { { cat "$E/sprinter.msl"; echo "/* version $2 of $1 */"; } > "$TMP/v/$1-$2.msl"; echo "$TMP/v/$1-$2.msl"; }
mkdir -p "$TMP/v"

# ---- tow roster ------------------------------------------------------------------
ROSTER=$TMP/roster.txt
check "roster: made for three students" "$TOW" roster alice bob carol --instructor-token-file "$TMP/inst.txt"
"$TOW" roster alice bob carol dave erin > "$ROSTER"
eq "roster: one line per student, NAME TOKEN" "$(grep -v '^#' "$ROSTER" | awk '{print $1}' | tr '\n' ' ')" "alice bob carol dave erin "
check_grep "roster: tokens are 24 base64url characters (144 bits)" '^alice [A-Za-z0-9_-]{24}$' "$ROSTER"
eq "roster: every token differs" "$(grep -v '^#' "$ROSTER" | awk '{print $2}' | sort -u | wc -l)" 5
eq "roster: the instructor token file is private (600)" "$(stat -c %a "$TMP/inst.txt")" 600
check_exit "roster: an existing instructor token file is never overwritten" 2 "$TOW" roster x --instructor-token-file "$TMP/inst.txt"
check_exit "roster: a name that is not a file name is refused" 2 "$TOW" roster alice ../evil
check_exit "roster: a name given twice is refused" 2 "$TOW" roster alice alice
chmod 600 "$ROSTER"
INST=$(head -1 "$TMP/inst.txt")
ALICE=$(tok alice) BOB=$(tok bob) CAROL=$(tok carol)

# ---- wrong calls ------------------------------------------------------------------
mkdir -p "$TMP/subs"
check "serve: --help" "$TOW" serve --help
"$TOW" serve --help > "$TMP/help.txt"
check_grep "serve: --help gives the exit status" 'Exit status: 0 stopped' "$TMP/help.txt"
check_exit "serve: --roster is required" 2 "$TOW" serve --submissions "$TMP/subs"
check_exit "serve: a bad deadline is a wrong call" 2 "$TOW" serve --submissions "$TMP/subs" --roster "$ROSTER" --deadline tomorrow
printf 'alice\n' > "$TMP/bad_roster.txt"
check_exit "serve: a bad roster stops it (exit 1)" 1 "$TOW" serve --submissions "$TMP/subs" --roster "$TMP/bad_roster.txt" --port 0
"$TOW" serve --submissions "$TMP/subs" --roster "$TMP/bad_roster.txt" --port 0 2> "$TMP/bad_roster.log"
check_grep "serve: the roster error names the line" 'bad_roster.txt:1: error: expected NAME TOKEN' "$TMP/bad_roster.log"
check_exit "serve: a missing submissions folder stops it" 1 "$TOW" serve --submissions "$TMP/nowhere" --roster "$ROSTER" --port 0

# ---- the main server ------------------------------------------------------------------
SUBS=$TMP/subs
PUB=$TMP/published
# The rules and house muscle by absolute path (the shipped ones): the
# published files must not show these paths (issue 25 item 4).
if ! start main --submissions "$SUBS" --roster "$ROSTER" --port 0 \
       --instructor-token-file "$TMP/inst.txt" --publish "$PUB" \
       --rules "$ROOT/constraints/rules.txt" --house "$ROOT/constraints/house.msl"; then
  not_ok "serve: starts and prints its address"; cat "$TMP/main.log"; exit 0
fi
MAIN=$PID
ok "serve: starts and prints its address"
check_grep "serve: listens on loopback by default, the port it picked" '^listening on http://127\.0\.0\.1:[0-9]+/$' "$TMP/main.out"
# Another address of this machine must not reach it.
other=$(hostname -I 2> /dev/null | tr ' ' '\n' | grep -E '^[0-9.]+$' | grep -v '^127\.' | head -1)
if [ -n "$other" ]; then
  code=$(curl -s -o /dev/null -w '%{http_code}' --max-time 10 "http://$other:$PORT/")
  eq "serve: not reachable on $other (only loopback)" "$code" 000
else
  skip 1 "this machine has no address but loopback: serve not reachable on another address"
fi

code=$(req home "$URL/")
eq "GET /: 200" "$code" 200
check_grep "GET /: an upload form, multipart, without JavaScript" 'form method="post" action="/submit" enctype="multipart/form-data"' "$TMP/home"
check_grep "GET /: with a token field" 'name="token"' "$TMP/home"
check_grep "GET /: and a file field" 'type="file" name="file"' "$TMP/home"
if grep -qi '<script' "$TMP/home"; then not_ok "GET /: no script"; else ok "GET /: no script"; fi
check_grep "GET /: security headers" '^Content-Security-Policy: default-src .none.' "$TMP/home.h"

# A legal upload: stored exactly, the same verdict as tow check --json.
V1=$(version alice 1)
code=$(req up1.json -H "Authorization: Bearer $ALICE" -F "file=@$V1" "$URL/api/submit")
eq "upload: legal file answered 200" "$code" 200
eq "upload: valid" "$(jq -r .valid "$TMP/up1.json")" true
eq "upload: stored" "$(jq -r .stored "$TMP/up1.json")" true
eq "upload: sha256 is sha256sum's" "$(jq -r .sha256 "$TMP/up1.json")" "$(sha "$V1")"
check "upload: stored as DIR/alice.msl, byte for byte" cmp "$SUBS/alice.msl" "$V1"
"$TOW" check --json "$V1" > "$TMP/check1.json"
same=$(jq -n --slurpfile a "$TMP/up1.json" --slurpfile b "$TMP/check1.json" \
  '($a[0] | {valid, violations: [.violations[] | {rule, line, message}], derived, rules: [.rules[] | {rule, status, line}]}) ==
   ($b[0][0] | {valid, violations: [.violations[] | {rule, line, message}], derived, rules: [.rules[] | {rule, status, line}]})')
eq "upload: the same check object as tow check --json" "$same" true
eq "upload: the file is named by the roster name" "$(jq -r .file "$TMP/up1.json")" alice.msl
pull=$(jq -r .qualifying_pull_m "$TMP/up1.json")
case "$pull" in ''|null) not_ok "upload: the qualifying pull is given";; *) ok "upload: the qualifying pull is given";; esac

# An illegal file: reported with its rule and line, not stored.
code=$(req bad.json -H "Authorization: Bearer $ALICE" -F "file=@$ROOT/tests/rules/volume_fail.msl" "$URL/api/submit")
eq "illegal: answered 200 with the verdict" "$code" 200
eq "illegal: not valid" "$(jq -r .valid "$TMP/bad.json")" false
eq "illegal: not stored" "$(jq -r .stored "$TMP/bad.json")" false
eq "illegal: the broken rule" "$(jq -r '.violations[0].rule' "$TMP/bad.json")" volume
eq "illegal: its line" "$(jq -r '.violations[0].line' "$TMP/bad.json")" 12
check "illegal: the current entry is unchanged" cmp "$SUBS/alice.msl" "$V1"
eq "illegal: no version was added" "$(ls "$SUBS" | wc -l)" 1

# A model of several muscles: the portal stores whole files only, so it is
# refused (one_muscle) with how to store one muscle, and nothing is stored.
code=$(req multi.json -H "Authorization: Bearer $ALICE" -F "file=@$ROOT/tests/msl/whole_model.msl" "$URL/api/submit")
eq "several muscles: not stored" "$(jq -r .stored "$TMP/multi.json")" false
eq "several muscles: rule one_muscle, saying how to store one" \
  "$(jq -r '.violations[0].rule' "$TMP/multi.json"):$(jq -r '.violations[0].message' "$TMP/multi.json" | grep -c 'upload a file that holds it alone')" "one_muscle:1"
eq "several muscles: no version was added" "$(ls "$SUBS" | wc -l)" 1

# A second version: the first kept as alice.msl.~1~; the same bytes again change nothing.
V2=$(version alice 2)
code=$(req up2.json -H "Authorization: Bearer $ALICE" -F "file=@$V2" "$URL/api/submit")
eq "version 2: 200" "$code" 200
check "version 2: current" cmp "$SUBS/alice.msl" "$V2"
check "version 2: version 1 kept as alice.msl.~1~" cmp "$SUBS/alice.msl.~1~" "$V1"
eq "version 2: the answer names the kept version" "$(jq -r .backup "$TMP/up2.json")" 'alice.msl.~1~'
code=$(req up2b.json -H "Authorization: Bearer $ALICE" -F "file=@$V2" "$URL/api/submit")
eq "same bytes again: unchanged" "$(jq -r .unchanged "$TMP/up2b.json")" true
eq "same bytes again: nothing added" "$(ls "$SUBS" | wc -l)" 2

# The token as a form field (the HTML form), and the HTML answer.
V3=$(version alice 3)
code=$(req up3.html -F "token=$ALICE" -F "file=@$V3" "$URL/submit")
eq "form upload: 200" "$code" 200
check "form upload: stored" cmp "$SUBS/alice.msl" "$V3"
check_grep "form upload: the page shows the verdict" 'id="verdict">legal<' "$TMP/up3.html"
check_grep "form upload: and the SHA-256" "$(sha "$V3")" "$TMP/up3.html"

# The upload's file name is never a path.
V4=$(version alice 4)
code=$(req evil.json -H "Authorization: Bearer $ALICE" -F "file=@$V4;filename=../../evil.msl" "$URL/api/submit")
eq "file name: 200" "$code" 200
check "file name: stored under the roster name" cmp "$SUBS/alice.msl" "$V4"
eq "file name: no evil.msl anywhere" "$(find "$TMP" -name 'evil.msl' | wc -l) $(ls "$TMP/../evil.msl" "$SUBS/../../evil.msl" 2> /dev/null | wc -l)" "0 0"

# 401: no token, a wrong token, a malformed header; nothing stored.
n_before=$(ls -A "$SUBS" | wc -l)
code=$(req n1 -F "file=@$V1" "$URL/api/submit")
eq "401: no token" "$code" 401
check_grep "401: says how to authenticate" '^WWW-Authenticate: Bearer' "$TMP/n1.h"
code=$(req n2 -H "Authorization: Bearer ${ALICE}x" -F "file=@$V1" "$URL/api/submit")
eq "401: a wrong token" "$code" 401
code=$(req n3 -H "Authorization: Basic $ALICE" -F "file=@$V1" "$URL/api/submit")
eq "401: not a Bearer token" "$code" 401
code=$(req n4 -F "token=nobody-has-this-token-000" -F "file=@$V1" "$URL/submit")
eq "401: a wrong token in the form" "$code" 401
eq "401: nothing stored" "$(ls -A "$SUBS" | wc -l)" "$n_before"
code=$(req n5 -H "Authorization: Bearer $INST" -F "file=@$V1" "$URL/api/submit")
eq "403: the instructor does not submit" "$code" 403

# 413: a body over the limit (256 KiB), declared or chunked; nothing stored.
{ cat "$V1"; head -c 300000 /dev/zero | tr '\0' ' '; } > "$TMP/big.msl"
code=$(req big.json -H "Authorization: Bearer $ALICE" -F "file=@$TMP/big.msl" "$URL/api/submit")
eq "413: a body over 256 KiB" "$code" 413
code=$(req big2.json -H "Authorization: Bearer $ALICE" -H "Transfer-Encoding: chunked" -F "file=@$TMP/big.msl" "$URL/api/submit")
eq "413: also when chunked (no length declared)" "$code" 413
eq "413: nothing stored" "$(ls -A "$SUBS" | wc -l)" "$n_before"
eq "413: the server still answers" "$(req after413 "$URL/")" 200

# HTML escaping of what an entry says (its muscle name, messages).
sed 's/^max_force 350/max_force 340/' "$ROOT/tests/hostile/script_name.msl" > "$TMP/v/script.msl"
code=$(req esc.html -F "token=$BOB" -F "file=@$TMP/v/script.msl" "$URL/submit")
eq "escaping: upload answered" "$code" 200
check_grep "escaping: the muscle name shown escaped" '&lt;script&gt;alert\(&quot;x&quot;\)&lt;/script&gt;' "$TMP/esc.html"
if grep -q '<script>alert' "$TMP/esc.html"; then not_ok "escaping: never raw"; else ok "escaping: never raw"; fi

# The student's page: every version with time, SHA-256, verdict; the pull.
code=$(req me.html -H "Authorization: Bearer $ALICE" "$URL/me")
eq "student page: 200" "$code" 200
all=1
for f in "$SUBS"/alice.msl*; do grep -q "$(sha "$f")" "$TMP/me.html" || all=0; done
eq "student page: lists the SHA-256 of every stored version" "$all" 1
check_grep "student page: a time for each" '[0-9]{4}-[0-9]{2}-[0-9]{2} [0-9:]{8} UTC' "$TMP/me.html"
check_grep "student page: verdicts" 'class="legal">legal<' "$TMP/me.html"
check_grep "student page: the qualifying pull" 'qualifying pull' "$TMP/me.html"
code=$(req me.json -H "Authorization: Bearer $ALICE" "$URL/api/me")
eq "student JSON: one entry per stored file" "$(jq '.versions | length' "$TMP/me.json")" "$(ls "$SUBS"/alice.msl* | wc -l)"
good=1
for k in $(seq 0 $(($(jq '.versions | length' "$TMP/me.json") - 1))); do
  f=$(jq -r ".versions[$k].file" "$TMP/me.json")
  [ "$(jq -r ".versions[$k].sha256" "$TMP/me.json")" = "$(sha "$SUBS/$f")" ] || good=0
done
eq "student JSON: each version's SHA-256 is its file's" "$good" 1
eq "student JSON: the current entry first" "$(jq -r '.versions[0].file' "$TMP/me.json")" alice.msl
code=$(req me2.html --data-urlencode "token=$ALICE" "$URL/me")
eq "student page: from the form (POST) too" "$code" 200
code=$(req bobme.html -H "Authorization: Bearer $BOB" "$URL/me")
if grep -q "$(sha "$V4")" "$TMP/bobme.html"; then not_ok "student page: only one's own versions"; else ok "student page: only one's own versions"; fi
eq "student page: no token, 401" "$(req me0 "$URL/me")" 401

# Duplicates: carol copies alice byte for byte, dave renames alice's muscle.
code=$(req dup1 -H "Authorization: Bearer $CAROL" -F "file=@$V4" "$URL/api/submit")
sed -e 's/beginmuscle sprinter/beginmuscle my_own_idea/' -e 's|/\* sprinter.msl|/* my work|' \
    -e 's|^max_force 700 .*|max_force 7e2|' "$V4" > "$TMP/v/dave.msl"
code=$(req dup2 -H "Authorization: Bearer $(tok dave)" -F "file=@$TMP/v/dave.msl" "$URL/api/submit")
eq "duplicates: the copies are legal and stored" "$(jq -r .stored "$TMP/dup2")" true
code=$(req class.json -H "Authorization: Bearer $INST" "$URL/api/class")
eq "instructor: 200" "$code" 200
eq "instructor: every student listed" "$(jq '.students | length' "$TMP/class.json")" 5
eq "instructor: who submitted" "$(jq -r '[.students[] | select(.submitted) | .name] | join(" ")' "$TMP/class.json")" "alice bob carol dave"
eq "instructor: alice and carol byte-identical" \
  "$(jq -r '[.duplicates[] | select(.kind == "byte-identical") | .students | join("+")] | join(" ")' "$TMP/class.json")" "alice+carol"
eq "instructor: dave physically identical to both" \
  "$(jq -r '[.duplicates[] | select(.kind == "physically identical") | .students | join("+")] | join(" ")' "$TMP/class.json")" "alice+dave carol+dave"
code=$(req class.html --data-urlencode "token=$INST" "$URL/instructor")
eq "instructor page: from the form" "$code" 200
check_grep "instructor page: flags duplicates" '<strong>alice</strong> and <strong>carol</strong>: byte-identical' "$TMP/class.html"
check_grep "instructor page: escapes entries' names" '&lt;script&gt;' "$TMP/class.html"
eq "instructor page: a student's token gets 403" "$(req c403 -H "Authorization: Bearer $ALICE" "$URL/instructor")" 403
eq "instructor page: no token gets 401" "$(req c401 "$URL/api/class")" 401

# The tournament: run through the server, the page tow tournament writes.
eq "tournament: a student may not run it" "$(req t403 -X POST -H "Authorization: Bearer $ALICE" "$URL/api/tournament")" 403
code=$(req t.json -X POST -H "Authorization: Bearer $INST" "$URL/api/tournament")
eq "tournament: run by the instructor, 200" "$code" 200
eq "tournament: ok" "$(jq -r .ok "$TMP/t.json")" true
eq "tournament: every legal entry plays" "$(jq -r .entrants "$TMP/t.json")" 4
"$TOW" tournament "$SUBS" --out "$TMP/cli_out" > /dev/null 2>&1
eq "tournament: GET /results/ is the page" "$(req index.html "$URL/results/")" 200
# Byte for byte but the provenance of the run (issue 14): the date, and the
# command (the CLI's command line; the server's button).
prov() { grep -v -e '"date":' -e '"command":' -e '^20[0-9][0-9]-[0-9][0-9]-[0-9][0-9]T' \
              -e '<th class="l">command</th>' "$1"; }
check "tournament: index.html is tow tournament's, byte for byte but date and command" \
  cmp <(prov "$TMP/index.html") <(prov "$TMP/cli_out/index.html")
req results.json "$URL/results/results.json" > /dev/null
check "tournament: results.json is tow tournament's, byte for byte but date and command" \
  cmp <(prov "$TMP/results.json") <(prov "$TMP/cli_out/results.json")
check_grep "tournament: the server's results.json says how it was started" \
  '"command": "tow serve: the instructor' "$TMP/results.json"
mot=$(cd "$TMP/cli_out/matches" && ls | head -1)
eq "tournament: the motion files are served" "$(req m.mot "$URL/results/matches/$mot")" 200
check "tournament: and are the same" cmp "$TMP/m.mot" "$TMP/cli_out/matches/$mot"
# Issue 25 item 8: the page's entry links are served, each the bytes its
# entrant was judged by; nothing else under entries/.
check_grep "results: the page links entries/alice.msl" 'href="entries/alice\.msl"' "$TMP/index.html"
eq "results: /results/entries/alice.msl is served" "$(req ent.msl "$URL/results/entries/alice.msl")" 200
check "results: and is alice's stored entry, byte for byte" cmp "$TMP/ent.msl" "$SUBS/alice.msl"
eq "results: no way out of entries/" "$(req ent404 --path-as-is "$URL/results/entries/../../roster.txt")" 404
# Issue 25 item 4: the published files name the rules and the house muscle
# by file name and SHA-256, never the folders of this machine ($TMP, $ROOT),
# from the server and from tow tournament alike.
eq "results: the rules by file name and sha256sum's SHA-256" \
  "$(jq -r '.rules + " " + .rules_sha256' "$TMP/results.json")" "rules.txt $(sha "$ROOT/constraints/rules.txt")"
eq "results: the house muscle by file name and SHA-256" \
  "$(jq -r '.house + " " + .house_sha256' "$TMP/results.json")" "house.msl $(sha "$ROOT/constraints/house.msl")"
"$TOW" tournament "$SUBS/" --rules "$ROOT/constraints/rules.txt" --house="$ROOT/constraints/house.msl" \
  --out "$TMP/cli_abs" > /dev/null 2>&1
leaks=$(cat "$TMP/index.html" "$TMP/results.json" "$TMP/cli_abs/index.html" "$TMP/cli_abs/results.json" \
  "$TMP/cli_abs/bracket.txt" | grep -cF -e "$TMP" -e "$ROOT")
eq "results: no absolute path in index.html, results.json or bracket.txt (server, tow tournament)" "$leaks" 0
eq "results: tow tournament's command with its paths cut to file names" \
  "$(jq -r .command "$TMP/cli_abs/results.json")" "tow tournament subs --rules rules.txt --house=house.msl --out cli_abs"
# The student page's pull is seeding's qualifying pull.
eq "tournament: the student page's pull is seeding's" \
  "$(jq -r '.entrants[] | select(.id == "alice") | .qualifying_pull' "$TMP/results.json")" \
  "$(jq -r '.qualifying_pull_m' "$TMP/me.json")"
code=$(req t.html --data-urlencode "token=$INST" "$URL/instructor/tournament")
eq "tournament: the page's button answers 303" "$code" 303
check_grep "tournament: and goes to /results/" '^Location: /results/' "$TMP/t.html.h"

# Names that look alike (issue 22): erin's muscle "sprіnter" has a Cyrillic і
# (U+0456) for alice's "sprinter"; the instructor's page says so.
sed 's/^beginmuscle sprinter/beginmuscle spr\xd1\x96nter/' "$V4" > "$TMP/v/erin.msl"
code=$(req look1 -H "Authorization: Bearer $(tok erin)" -F "file=@$TMP/v/erin.msl" "$URL/api/submit")
eq "look-alikes: erin's entry is legal and stored" "$(jq -r .stored "$TMP/look1")" true
req class2.json -H "Authorization: Bearer $INST" "$URL/api/class" > /dev/null
eq "look-alikes: one note, the two muscle names with their students" \
  "$(jq -r '.lookalikes | length' "$TMP/class2.json"):$(jq -r '.lookalikes[0]' "$TMP/class2.json" | grep -c "^muscles 'sprinter' (alice), 'spr$(printf '\xd1\x96')nter' (erin) look alike")" "1:1"
req class2.html --data-urlencode "token=$INST" "$URL/instructor" > /dev/null
check_grep "look-alikes: on the instructor's page" "<li><bdi>muscles &#39;sprinter&#39; \(alice\), &#39;spr$(printf '\xd1\x96')nter&#39; \(erin\) look alike" "$TMP/class2.html"

# Only the published files: no listing, no hidden file, no way out.
ln -s "$ROSTER" "$PUB/roster.html"
for p in "results/matches/" "results/.tow-manifest" "results/roster.html" "results/matches/../../roster.txt" \
         "results/%2e%2e/roster.txt" "results/..%2froster.txt" "subs/alice.msl" "results/matches/x/y.mot"; do
  eq "no listing or escape: /$p is 404" "$(req esc404 --path-as-is "$URL/$p")" 404
done

# The log cannot lie (issue 25 item 3): a token in a /results/ path, a
# forged record in a percent-encoded path, terminal escapes in the method.
eq "log: /results/TOKEN is 404" "$(req rtok "$URL/results/$ALICE")" 404
eq "log: /results/ with CR LF is 404" \
  "$(req rforge --path-as-is "$URL/results/x%0d%0a2031-01-01T00:00:00Z%20127.0.0.1%20POST%20/api/submit%20200%20FORGED%201.0%20ms")" 404
curl -s -o /dev/null --max-time 10 -X $'G\e[2J\rFAKE' "$URL/" > /dev/null
curl -s -o /dev/null --max-time 10 -X "$ALICE" "$URL/" > /dev/null
sleep 0.2
if grep -q FORGED "$TMP/main.log"; then not_ok "log: a path that named no published file is not logged"; else ok "log: a path that named no published file is not logged"; fi
check_grep "log: it is logged as (unknown path)" 'GET \(unknown path\) 404' "$TMP/main.log"
if grep -q $'\e' "$TMP/main.log" || grep -q $'\r' "$TMP/main.log"; then not_ok "log: no escape or CR from a method"; else ok "log: no escape or CR from a method"; fi
check_grep "log: an unknown method is logged as (other method)" '\(other method\) / 405' "$TMP/main.log"
eq "log: every line is one record (starts with the program's name)" "$(grep -vc '^tow serve: ' "$TMP/main.log")" 0

# No token in any page served, nor in the log.
leak=0
for t in $(grep -v '^#' "$ROSTER" | awk '{print $2}') "$INST"; do
  grep -rqF -- "$t" "$TMP/pages" "$TMP/main.log" "$TMP/main.out" && leak=1
done
eq "tokens: none in any page or log line" "$leak" 0
check_grep "log: one line per request, with who asked" 'POST /api/submit 200 alice' "$TMP/main.log"
check_grep "log: a 401 names nobody" 'POST /api/submit 401 -' "$TMP/main.log"

stop
eq "SIGTERM: exit 0" "$?" 0

# ---- the store itself: parallel tow submit of one name loses nothing --------------------
mkdir -p "$TMP/par"
for k in $(seq 1 12); do "$TOW" submit "$(version par $k)" --to "$TMP/par" --as same > /dev/null 2>&1 & done
wait
eq "store: 12 parallel submits of one name keep 12 versions" "$(ls "$TMP/par" | wc -l)" 12
eq "store: each a different upload" "$(for f in "$TMP/par"/*; do sha "$f"; done | sort -u | wc -l)" 12

# ---- 100 simultaneous uploads: 20 students, 5 versions each -----------------------------------
R20=$TMP/roster20.txt
names=$(for i in $(seq -w 1 20); do echo -n "s$i "; done)
"$TOW" roster $names > "$R20"
mkdir -p "$TMP/c100" "$TMP/r100"
if start c100 --submissions "$TMP/c100" --roster "$R20" --port 0; then
  for n in $names; do for k in 1 2 3 4 5; do version "$n" "$k" > /dev/null; done; done
  CURLS=()
  for n in $names; do
    t=$(awk -v n="$n" '$1 == n { print $2 }' "$R20")
    for k in 1 2 3 4 5; do
      curl -s -o "$TMP/r100/$n-$k.json" -w '%{http_code}\n' --max-time 120 \
        -H "Authorization: Bearer $t" -F "file=@$TMP/v/$n-$k.msl" "$URL/api/submit" > "$TMP/r100/$n-$k.code" &
      CURLS+=($!)
    done
  done
  wait "${CURLS[@]}"
  eq "100 at once: all answered 200" "$(cat "$TMP/r100"/*.code | grep -c '^200$')" 100
  eq "100 at once: all stored" "$(cat "$TMP/r100"/*.json | jq -r .stored | grep -c true)" 100
  good=1
  for n in $names; do
    want=$(for k in 1 2 3 4 5; do sha "$TMP/v/$n-$k.msl"; done | sort | tr '\n' ' ')
    got=$(for f in "$TMP/c100/$n".msl*; do sha "$f"; done | sort | tr '\n' ' ')
    [ "$want" = "$got" ] || { good=0; echo "# $n: stored $(ls "$TMP/c100/$n".msl* | wc -l) files"; }
    for k in 1 2 3 4 5; do
      [ "$(jq -r .sha256 "$TMP/r100/$n-$k.json")" = "$(sha "$TMP/v/$n-$k.msl")" ] || good=0
    done
  done
  eq "100 at once: each student's 5 versions stored whole (current or kept), nothing lost or mixed" "$good" 1
  eq "100 at once: no other file in the folder (but the store's hidden locks)" \
    "$(ls -A "$TMP/c100" | grep -vc '^\.s[0-9]*\.msl\.lock$')" 100
  stop
else
  not_ok "100 at once: server starts"
fi

# ---- SIGKILL during uploads: every stored file whole -------------------------------------------
mkdir -p "$TMP/kill" "$TMP/rk"
if start kill --submissions "$TMP/kill" --roster "$R20" --port 0; then
  KPID=$PID
  CURLS=()
  for n in $names; do
    t=$(awk -v n="$n" '$1 == n { print $2 }' "$R20")
    for k in 1 2 3; do
      curl -s -o "$TMP/rk/$n-$k.json" -w '%{http_code}\n' --max-time 60 \
        -H "Authorization: Bearer $t" -F "file=@$TMP/v/$n-$k.msl" "$URL/api/submit" > "$TMP/rk/$n-$k.code" &
      CURLS+=($!)
    done
  done
  # Kill once some uploads are answered (so the kill lands among them).
  for i in $(seq 1 300); do
    [ "$(cat "$TMP/rk"/*.code 2> /dev/null | grep -c '^200$')" -ge 3 ] && break
    sleep 0.05
  done
  kill -KILL "$KPID"
  wait "${CURLS[@]}" "$KPID" 2> /dev/null
  whole=1 kept=1
  for f in "$TMP/kill"/*; do
    [ -e "$f" ] || continue
    n=$(basename "$f" | sed 's/\.msl.*//')
    match=0
    for k in 1 2 3; do [ "$(sha "$f")" = "$(sha "$TMP/v/$n-$k.msl")" ] && match=1; done
    [ $match = 1 ] || { whole=0; echo "# not one of $n's uploads: $(basename "$f")"; }
  done
  for c in "$TMP/rk"/*.code; do
    grep -q '^200$' "$c" || continue
    j=${c%.code}.json; n=$(basename "$j" .json | sed 's/-[0-9]*$//')
    s=$(jq -r .sha256 "$j")
    (for f in "$TMP/kill/$n".msl*; do sha "$f"; done) | grep -q "$s" || kept=0
  done
  answered=$(cat "$TMP/rk"/*.code | grep -c '^200$')
  eq "SIGKILL: every stored file is one whole upload ($answered of 60 answered before the kill)" "$whole" 1
  eq "SIGKILL: every upload answered 200 is stored" "$kept" 1
  eq "SIGKILL: no partial file under an entry's name (only hidden temporaries)" \
    "$(ls "$TMP/kill" | grep -vc '^s[0-9]*\.msl\(\.~[0-9]*~\)\?$')" 0
  # Temporaries as an upload killed mid-write leaves them, and one of a
  # writer still running (this shell): only the dead writer's go at start.
  dead=$(bash -c 'echo $$')
  echo partial > "$TMP/kill/.s01.msl.tmp.$dead.7"
  echo partial > "$TMP/kill/.s02.msl.tmp.$dead.8"
  echo partial > "$TMP/kill/.s03.msl.tmp.$$.1"
  if start kill2 --submissions "$TMP/kill" --roster "$R20" --port 0; then
    eq "SIGKILL: a restart removes the temporaries of dead writers, keeps a live one's" \
      "$(ls -A "$TMP/kill" | grep '\.tmp\.' | tr '\n' ' ')" ".s03.msl.tmp.$$.1 "
    check_grep "SIGKILL: and says how many it removed" 'removed [0-9]+ temporar(y|ies) left in' "$TMP/kill2.log"
    rm -f "$TMP/kill/.s03.msl.tmp.$$.1"
    t=$(awk '$1 == "s01" { print $2 }' "$R20")
    before=$(ls "$TMP/kill"/s01.msl* 2> /dev/null | wc -l)
    code=$(curl -s -o "$TMP/rk2.json" -w '%{http_code}' --max-time 60 -H "Authorization: Bearer $t" \
      -F "file=@$(version s01 9)" "$URL/api/submit")
    eq "SIGKILL: a restarted server stores on top" "$code $(ls "$TMP/kill"/s01.msl* | wc -l)" "200 $((before + 1))"
    stop
  else
    not_ok "SIGKILL: server restarts on the same folder"
  fi
else
  not_ok "SIGKILL: server starts"
fi

# ---- deadline and rate -----------------------------------------------------------------------
mkdir -p "$TMP/late"
if start late --submissions "$TMP/late" --roster "$ROSTER" --port 0 --deadline 2000-01-01T00:00:00Z; then
  code=$(req late.json -H "Authorization: Bearer $ALICE" -F "file=@$V1" "$URL/api/submit")
  eq "deadline: 403 after it" "$code" 403
  check_grep "deadline: the message gives the deadline" '2000-01-01T00:00:00Z' "$TMP/late.json"
  code=$(req late.html -F "token=$ALICE" -F "file=@$V1" "$URL/submit")
  eq "deadline: 403 from the form too" "$code" 403
  eq "deadline: nothing stored" "$(ls -A "$TMP/late" | wc -l)" 0
  eq "deadline: the student page still opens" "$(req late.me -H "Authorization: Bearer $ALICE" "$URL/me")" 200
  eq "deadline: a wrong token is still 401" "$(req late401 -H "Authorization: Bearer x$ALICE" -F "file=@$V1" "$URL/api/submit")" 401
  stop
else
  not_ok "deadline: server starts"
fi
mkdir -p "$TMP/soon"
if start soon --submissions "$TMP/soon" --roster "$ROSTER" --port 0 --deadline 2999-01-01T00:00:00Z --rate 2; then
  eq "deadline ahead: open" "$(req s1 -H "Authorization: Bearer $ALICE" -F "file=@$V1" "$URL/api/submit")" 200
  eq "rate: the burst is allowed" "$(req s2 -H "Authorization: Bearer $ALICE" -F "file=@$V2" "$URL/api/submit")" 200
  eq "rate: then 429" "$(req s3 -H "Authorization: Bearer $ALICE" -F "file=@$V3" "$URL/api/submit")" 429
  check_grep "rate: with Retry-After" '^Retry-After: [0-9]+' "$TMP/s3.h"
  eq "rate: per token (bob is not held back)" "$(req s4 -H "Authorization: Bearer $BOB" -F "file=@$V3" "$URL/api/submit")" 200
  eq "rate: the refused upload is not stored" "$(ls "$TMP/soon"/alice.msl* | wc -l)" 2
  stop
else
  not_ok "rate: server starts"
fi

# ---- costs that do not grow with history (issue 25 items 2 and 8) ----------------------------------
# --max-versions 3: the oldest beyond 3 are moved to archive/, never
# deleted, and the student is told; /me has its own bucket at the upload
# rate; a page of versions; two files in one upload refused.
mkdir -p "$TMP/quota"
if start quota --submissions "$TMP/quota" --roster "$ROSTER" --port 0 --max-versions 3 --rate 5; then
  for k in 1 2 3 4 5; do Q[$k]=$(version quota $k); done
  codes=
  for k in 1 2 3 4; do codes="$codes $(req q$k.json -H "Authorization: Bearer $ALICE" -F "file=@${Q[$k]}" "$URL/api/submit")"; done
  eq "quota: four uploads stored" "$codes" " 200 200 200 200"
  eq "quota: the third moved nothing, the fourth its oldest version" \
    "$(jq -r .archived "$TMP/q3.json") $(jq -r .archived "$TMP/q4.json")" "0 1"
  eq "quota: 3 versions left in the folder" "$(ls "$TMP/quota" | grep -c '^alice\.msl')" 3
  check "quota: the oldest moved to archive/, byte for byte" cmp "$TMP/quota/archive/alice.msl.~1~" "${Q[1]}"
  eq "quota: /api/me lists the 3, with the quota" \
    "$(req qme.json -H "Authorization: Bearer $ALICE" "$URL/api/me"; jq -r '" \(.total) \(.versions | length) \(.max_versions)"' "$TMP/qme.json")" "200 3 3 3"
  eq "pages: limit 1 from offset 1 is the newest kept version" \
    "$(req qme2.json -H "Authorization: Bearer $ALICE" "$URL/api/me?offset=1&limit=1"; jq -r '" \(.total) \([.versions[].file] | join(","))"' "$TMP/qme2.json")" "200 3 alice.msl.~3~"
  eq "pages: and its SHA-256 is its file's" "$(jq -r '.versions[0].sha256' "$TMP/qme2.json")" "$(sha "$TMP/quota/alice.msl.~3~")"
  eq "pages: a later page still gives the current entry's pull, the first page's" \
    "$(jq -r '.qualifying_pull_m | type' "$TMP/qme.json") $(jq -r .qualifying_pull_m "$TMP/qme2.json")" \
    "number $(jq -r .qualifying_pull_m "$TMP/qme.json")"
  eq "pages: a limit of 0 is refused, 400" "$(req qme3.json -H "Authorization: Bearer $ALICE" "$URL/api/me?limit=0")" 400
  eq "rate of views: the 4th and 5th views are answered" \
    "$(req qme4 -H "Authorization: Bearer $ALICE" "$URL/me") $(req qme5 -H "Authorization: Bearer $ALICE" "$URL/api/me")" "200 200"
  eq "rate of views: the 6th in a minute is 429" "$(req qme6.json -H "Authorization: Bearer $ALICE" "$URL/api/me")" 429
  check_grep "rate of views: with Retry-After" '^Retry-After: [0-9]+' "$TMP/qme6.json.h"
  eq "rate of views: another student is not held back" "$(req qbob -H "Authorization: Bearer $BOB" "$URL/api/me")" 200
  code=$(req q5.html -F "token=$ALICE" -F "file=@${Q[5]}" "$URL/submit")
  eq "quota: an upload is still allowed (views have their own bucket)" "$code" 200
  check_grep "quota: the page tells the student where the oldest went" "your 1 oldest went to the instructor&#39;s archive" "$TMP/q5.html"
  eq "quota: nothing deleted: the 5 uploads are in the folder or archive/" \
    "$(for f in "$TMP/quota"/alice.msl* "$TMP/quota/archive"/alice.msl*; do sha "$f"; done | sort -u | wc -l)" 5
  check_grep "quota: the log says what moved" 'alice: 1 oldest version moved to .*archive \(over --max-versions 3\)' "$TMP/quota.log"
  code=$(req two.json -H "Authorization: Bearer $BOB" -F "file=@${Q[1]}" -F "file=@${Q[2]}" "$URL/api/submit")
  eq "two files in one upload: 400" "$code" 400
  check_grep "two files in one upload: says to send one" 'more than one file in one upload' "$TMP/two.json"
  eq "two files in one upload: nothing stored" "$(ls "$TMP/quota" | grep -c '^bob')" 0
  # 55 versions stored beforehand (the quota acts on upload): a page is the 50 newest.
  for k in $(seq 1 54); do cp "$(version erin $k)" "$TMP/quota/erin.msl.~$k~"; done
  cp "$(version erin 55)" "$TMP/quota/erin.msl"
  req erin.json -H "Authorization: Bearer $(tok erin)" "$URL/api/me" > /dev/null
  eq "pages: /api/me gives the 50 newest of 55, the current entry first" \
    "$(jq -r '"\(.total) \(.versions | length) \(.versions[0].file) \(.versions[49].file)"' "$TMP/erin.json")" "55 50 erin.msl erin.msl.~6~"
  req erin.html -H "Authorization: Bearer $(tok erin)" "$URL/me" > /dev/null
  check_grep "pages: /me says how many more are kept" 'The 50 newest are shown; the 5 older ones are kept too' "$TMP/erin.html"
  stop
else
  not_ok "quota: server starts"
fi
check_exit "quota: --max-versions 1 is a wrong call (keep at least 2)" 2 "$TOW" serve --submissions "$TMP/quota" --roster "$ROSTER" --max-versions 1

# A full disk: 507, the store unchanged. The server in a mount namespace of
# its own (unshare), its submissions folder a 64 KiB tmpfs filled first.
mkdir -p "$TMP/full"
if unshare -rm true 2> /dev/null; then
  unshare -rm bash -c "mount -t tmpfs -o size=64k tmpfs '$TMP/full' && \
    { dd if=/dev/zero of='$TMP/full/filler' bs=4k 2> /dev/null; true; } && \
    exec '$TOW' serve --submissions '$TMP/full' --roster '$ROSTER' --port 0" > "$TMP/full.out" 2> "$TMP/full.log" &
  PID=$!; PIDS+=("$PID"); URL=
  for i in $(seq 1 300); do
    URL=$(sed -n 's/^listening on //p' "$TMP/full.out"); [ -n "$URL" ] && break
    kill -0 "$PID" 2> /dev/null || break; sleep 0.1
  done
  URL=${URL%/}
  if [ -n "$URL" ]; then
    eq "full disk: 507" "$(req full.json -H "Authorization: Bearer $ALICE" -F "file=@$V1" "$URL/api/submit")" 507
    check_grep "full disk: the message says so, and what to do" 'disk is full.*tell the instructor' "$TMP/full.json"
    check_grep "full disk: the log says why" "storing alice's entry failed \(the disk is full\)" "$TMP/full.log"
    eq "full disk: nothing stored" "$(req full2.json -H "Authorization: Bearer $ALICE" "$URL/api/me"; jq -r '" \(.total)"' "$TMP/full2.json")" "200 0"
    stop
  else
    not_ok "full disk: server starts on a tmpfs"; skip 3 "no server on a tmpfs"
  fi
else
  skip 4 "cannot make a mount namespace here (unshare -rm): the full-disk 507"
fi

# ---- slow clients and the connection limit -------------------------------------------------------
mkdir -p "$TMP/slow"
if start slow --submissions "$TMP/slow" --roster "$ROSTER" --port 0 --timeout 1 --request-timeout 3 --connections 2; then
  # A client that starts a request and falls silent is disconnected.
  exec 3<> "/dev/tcp/127.0.0.1/$PORT"
  printf 'GET / HTTP/1.1\r\nHost: x\r\n' >&3
  timeout 30 cat <&3 > /dev/null
  eq "slow client: a silent one is disconnected" "$?" 0
  exec 3<&-
  # One that dribbles a byte every 0.3 s is never silent: cut off anyway.
  exec 4<> "/dev/tcp/127.0.0.1/$PORT"
  printf 'GET /' >&4
  ( for i in $(seq 1 200); do printf 'a' 2> /dev/null >&4 || exit 0; sleep 0.3; done ) &
  DRIB=$!
  timeout 30 cat <&4 > /dev/null
  eq "slow client: a dribbling one is cut off at the request timeout" "$?" 0
  kill "$DRIB" 2> /dev/null
  exec 4<&-
  # Two silent clients take both connections; a real request still gets through.
  exec 5<> "/dev/tcp/127.0.0.1/$PORT"; printf 'GET / HTTP/1.1\r\n' >&5
  exec 6<> "/dev/tcp/127.0.0.1/$PORT"; printf 'GET / HTTP/1.1\r\n' >&6
  code=$(curl -s -o /dev/null -w '%{http_code}' --retry 30 --retry-delay 1 --retry-all-errors --max-time 60 "$URL/")
  eq "slow clients: cannot hold the server (connection limit 2)" "$code" 200
  exec 5<&- 6<&-
  stop
else
  not_ok "slow clients: server starts"
fi

# ---- SIGTERM with an upload in flight: it is answered, then exit 0 --------------------------------
mkdir -p "$TMP/term"
if start term --submissions "$TMP/term" --roster "$ROSTER" --port 0; then
  B=tow-test-boundary-7c1
  { printf -- '--%s\r\nContent-Disposition: form-data; name="file"; filename="x.msl"\r\n' "$B"
    printf 'Content-Type: application/octet-stream\r\n\r\n'
    cat "$V2"
    printf '\r\n--%s--\r\n' "$B"; } > "$TMP/body"
  exec 7<> "/dev/tcp/127.0.0.1/$PORT"
  printf 'POST /api/submit HTTP/1.1\r\nHost: 127.0.0.1\r\nAuthorization: Bearer %s\r\nContent-Type: multipart/form-data; boundary=%s\r\nContent-Length: %d\r\nExpect: 100-continue\r\nConnection: close\r\n\r\n' \
    "$ALICE" "$B" "$(wc -c < "$TMP/body")" >&7
  line=
  read -r -t 30 line <&7
  eq "SIGTERM in flight: the server took the request (100 Continue)" "${line%$'\r'}" "HTTP/1.1 100 Continue"
  kill -TERM "$PID"
  sleep 0.3          # let it stop accepting first (correctness does not depend on it)
  cat "$TMP/body" >&7
  timeout 30 cat <&7 > "$TMP/term.resp"
  exec 7<&-
  check_grep "SIGTERM in flight: answered 200" '^HTTP/1.1 200' "$TMP/term.resp"
  check_grep "SIGTERM in flight: stored" '"stored": true' "$TMP/term.resp"
  check "SIGTERM in flight: the bytes are the upload" cmp "$TMP/term/alice.msl" "$V2"
  wait "$PID"
  eq "SIGTERM in flight: then exit 0" "$?" 0
  eq "SIGTERM: no longer accepting" "$(curl -s -o /dev/null -w '%{http_code}' --max-time 10 "$URL/")" 000
else
  not_ok "SIGTERM in flight: server starts"
fi

# ---- a fair share of connections for each address (issue 25 item 1) -----------------------------
# hold PORT N SECONDS: N silent connections from 127.0.0.2 (loopback, another
# address), each reopened as soon as the server closes it, for SECONDS.
hold() {
  perl -MIO::Socket::INET -MIO::Select -e '
    my ($port, $n, $secs) = @ARGV; my $end = time + $secs; my @s;
    while (time < $end) {
      for my $i (0 .. $n - 1) {
        if ($s[$i] && IO::Select->new($s[$i])->can_read(0)) {
          my $buf; my $r = sysread($s[$i], $buf, 4096);
          if (!$r) { close $s[$i]; $s[$i] = undef; }
        }
        $s[$i] ||= IO::Socket::INET->new(PeerAddr => "127.0.0.1", PeerPort => $port,
                                         LocalAddr => "127.0.0.2", Proto => "tcp");
      }
      select(undef, undef, undef, 0.02);
    }' "$@"
}
mkdir -p "$TMP/fair"
if start fair --submissions "$TMP/fair" --roster "$ROSTER" --port 0 --rate 1000 --connections 12 \
     --per-ip 2 --timeout 30 --header-timeout 30; then
  hold "$PORT" 40 8 &
  HOLD=$!
  sleep 1.5
  codes=
  for k in $(seq 1 10); do
    codes="$codes$(curl -s -o /dev/null -w '%{http_code}' --max-time 5 -H "Authorization: Bearer $BOB" \
      -F "file=@$(version fair $k)" "$URL/api/submit") "
  done
  eq "fair share: 40 silent connections from one address leave uploads from another working" \
    "$codes" "200 200 200 200 200 200 200 200 200 200 "
  wait "$HOLD"
  sleep 1.2
  if grep -q 'connection limit' "$TMP/fair.log"; then not_ok "fair share: no log line per refused connection"; else ok "fair share: no log line per refused connection"; fi
  check_grep "fair share: refusals counted once a second" 'limits: [0-9]+ connections? closed at once \(over 6 from one address' "$TMP/fair.log"
  n=$(grep -c 'limits: ' "$TMP/fair.log")
  if [ "$n" -le 12 ]; then ok "fair share: at most a line a second ($n in ~10 s)"; else not_ok "fair share: at most a line a second ($n in ~10 s)"; fi
  # Past the share, an answer rather than a reset: 503 with Retry-After.
  exec 5<> "/dev/tcp/127.0.0.1/$PORT"; exec 6<> "/dev/tcp/127.0.0.1/$PORT"
  sleep 0.3
  code=$(req over -H "Authorization: Bearer $BOB" "$URL/api/me")
  eq "fair share: the third connection of one address is answered 503" "$code" 503
  check_grep "fair share: with Retry-After" '^Retry-After: [0-9]+' "$TMP/over.h"
  check_grep "fair share: and says why" 'too many connections from your address' "$TMP/over"
  exec 5<&- 6<&-
  sleep 0.5
  eq "fair share: once they close, served again" "$(req over2 -H "Authorization: Bearer $BOB" "$URL/api/me")" 200
  stop
else
  not_ok "fair share: server starts"
fi

# ---- headers must arrive in time, even a byte at a time (slowloris) ----------------------------
mkdir -p "$TMP/hdr"
if start hdr --submissions "$TMP/hdr" --roster "$ROSTER" --port 0 --timeout 30 --request-timeout 60 --header-timeout 2; then
  exec 4<> "/dev/tcp/127.0.0.1/$PORT"
  printf 'GET / HTTP/1.1\r\nX-a: ' >&4
  ( for i in $(seq 1 100); do printf 'a' 2> /dev/null >&4 || exit 0; sleep 0.3; done ) &
  DRIB=$!
  t0=$SECONDS
  timeout 10 cat <&4 > /dev/null
  rc=$?
  kill "$DRIB" 2> /dev/null
  exec 4<&-
  eq "header timeout: a client dribbling its headers is cut off (not at the 60 s request timeout)" "$rc" 0
  if [ $((SECONDS - t0)) -le 6 ]; then ok "header timeout: within a few seconds of --header-timeout 2"; else not_ok "header timeout: within a few seconds of --header-timeout 2 ($((SECONDS - t0)) s)"; fi
  # A request whose headers are in is not cut by it: a slow body is the request timeout's.
  eq "header timeout: a normal request is served" "$(req hdr1 "$URL/")" 200
  sleep 1.2
  check_grep "header timeout: said on the log" 'request cut off \(headers not in after 2 s\)' "$TMP/hdr.log"
  stop
else
  not_ok "header timeout: server starts"
fi

# ---- credentials checked like the roster (issue 25 item 5) --------------------------------------
mkdir -p "$TMP/cred"
printf 'alice abc\n' > "$TMP/weak.txt"; chmod 600 "$TMP/weak.txt"
check_exit "credentials: a token under 128 bits stops the server" 1 timeout 20 "$TOW" serve --submissions "$TMP/cred" --roster "$TMP/weak.txt" --port 0
timeout 20 "$TOW" serve --submissions "$TMP/cred" --roster "$TMP/weak.txt" --port 0 2> "$TMP/weak.log"
check_grep "credentials: the error names the line and the way out" 'weak.txt:1: error: .*under 128 bits.*--allow-weak-tokens' "$TMP/weak.log"
if start weak --submissions "$TMP/cred" --roster "$TMP/weak.txt" --port 0 --allow-weak-tokens; then
  ok "credentials: --allow-weak-tokens starts it"
  check_grep "credentials: with a warning" 'warning: .*could be guessed' "$TMP/weak.log"
  stop
else
  not_ok "credentials: --allow-weak-tokens starts it"
fi
printf '# swapped\n%s alice\n' "$ALICE" > "$TMP/swapped.txt"; chmod 600 "$TMP/swapped.txt"
check_exit "credentials: a roster with swapped columns (TOKEN NAME) stops it" 1 timeout 20 "$TOW" serve --submissions "$TMP/cred" --roster "$TMP/swapped.txt" --port 0 --allow-weak-tokens
timeout 20 "$TOW" serve --submissions "$TMP/cred" --roster "$TMP/swapped.txt" --port 0 --allow-weak-tokens 2> "$TMP/swapped.log"
check_grep "credentials: naming the line" 'swapped.txt:2: error: the first column looks like a token' "$TMP/swapped.log"
if grep -qF -- "$ALICE" "$TMP/swapped.log"; then not_ok "credentials: and never printing the token"; else ok "credentials: and never printing the token"; fi
cp "$TMP/inst.txt" "$TMP/inst644.txt"; chmod 644 "$TMP/inst644.txt"
if start inst644 --submissions "$TMP/cred" --roster "$ROSTER" --port 0 --instructor-token-file "$TMP/inst644.txt"; then
  check_grep "credentials: an instructor token file others can read is warned about" "warning: .*inst644.txt can be read by other users.*chmod 600" "$TMP/inst644.log"
  # Failed logins from one address: 5 free, then a wait that doubles (429, Retry-After).
  # The waits are 1 s and 2 s from the failure that starts them: an answer
  # that came back before that failure was sent + the wait was certainly
  # inside it, so it must be 429; on a machine too loaded to get there in
  # time the check is skipped, not failed (the 429s are timing, not logic).
  now() { date +%s.%N; }
  before() { awk -v t0="$1" -v w="$2" -v t="$(now)" 'BEGIN { exit !(t < t0 + w) }'; }
  throttled() { # throttled NAME T0 WAIT CODE: CODE is 429 if answered within WAIT of T0
    if before "$2" "$3"; then eq "$1" "$4" 429; else skip 1 "$1: the machine took more than $3 s"; fi
  }
  codes=
  for k in 1 2 3 4 5; do
    codes="$codes$(req wrong$k -H "Authorization: Bearer wrong-token-number-$k-xxxxxxxx" "$URL/api/me") "
  done
  t6=$(now)
  codes="$codes$(req wrong6 -H "Authorization: Bearer wrong-token-number-6-xxxxxxxx" "$URL/api/me")"
  eq "throttle: 6 wrong tokens answered 401" "$codes" "401 401 401 401 401 401"
  c7=$(req wrong7 -H "Authorization: Bearer wrong-token-number-7-xxxxxxxx" "$URL/api/me")
  throttled "throttle: then 429" "$t6" 1 "$c7"
  if [ "$c7" != 429 ]; then
    # Too late: the 7th was a failure of its own, with a wait of its own;
    # what follows assumes the first wait.
    skip 8 "throttle: the machine took more than 1 s for the 7th request"
  else
    check_grep "throttle: with Retry-After" '^Retry-After: [0-9]+' "$TMP/wrong7.h"
    c=$(req wait1 -H "Authorization: Bearer $ALICE" "$URL/api/me")
    throttled "throttle: even a right token waits (no oracle while throttled)" "$t6" 1 "$c"
    c=$(req wait2 --data-urlencode "token=$ALICE" "$URL/me")
    throttled "throttle: a form token too" "$t6" 1 "$c"
    eq "throttle: per address (127.0.0.2 is served)" \
      "$(curl -s -o /dev/null -w '%{http_code}' --max-time 10 --interface 127.0.0.2 -H "Authorization: Bearer $ALICE" "$URL/api/me")" 200
    sleep 1.1
    eq "throttle: after the wait, a right token is served" "$(req wait3 -H "Authorization: Bearer $ALICE" "$URL/api/me")" 200
    t8=$(now)
    eq "throttle: the next wrong one is answered 401" "$(req w8 -H "Authorization: Bearer wrong-8-xxxxxxxxxxxxxxxxxxx" "$URL/api/me")" 401
    c=$(req w9 -H "Authorization: Bearer $ALICE" "$URL/api/me")
    throttled "throttle: and waits longer (2 s)" "$t8" 2 "$c"
    if [ "$c" = 429 ]; then
      check_grep "throttle: Retry-After says the longer wait" '^Retry-After: [23]' "$TMP/w9.h"
    else
      skip 1 "throttle: no 429 to read a Retry-After from"
    fi
  fi
  eq "throttle: the home page is not throttled" "$(req home429 "$URL/")" 200
  stop
else
  not_ok "credentials: server starts with a shared instructor token file"
fi

# ---- TLS (issue 25 item 7) --------------------------------------------------------------------
if command -v openssl > /dev/null; then
  openssl req -x509 -newkey rsa:2048 -nodes -days 2 -subj /CN=127.0.0.1 \
    -addext subjectAltName=IP:127.0.0.1 -keyout "$TMP/key.pem" -out "$TMP/cert.pem" 2> /dev/null
  chmod 600 "$TMP/key.pem"
  mkdir -p "$TMP/tls"
  check_exit "TLS: --tls-cert without --tls-key is a wrong call" 2 timeout 20 "$TOW" serve --submissions "$TMP/tls" --roster "$ROSTER" --tls-cert "$TMP/cert.pem"
  if start tls --submissions "$TMP/tls" --roster "$ROSTER" --port 0 --tls-cert "$TMP/cert.pem" --tls-key "$TMP/key.pem"; then
    check_grep "TLS: listens on https" '^listening on https://127\.0\.0\.1:[0-9]+/$' "$TMP/tls.out"
    eq "TLS: the form over HTTPS, the certificate checked" "$(req tlshome --cacert "$TMP/cert.pem" "$URL/")" 200
    code=$(req tlsup.json --cacert "$TMP/cert.pem" -H "Authorization: Bearer $ALICE" -F "file=@$V1" "$URL/api/submit")
    eq "TLS: an upload over HTTPS is stored" "$code $(jq -r .stored "$TMP/tlsup.json")" "200 true"
    check "TLS: byte for byte" cmp "$TMP/tls/alice.msl" "$V1"
    curl -s -o /dev/null --max-time 10 "$URL/"
    eq "TLS: a certificate curl cannot check is refused by curl (exit 60)" "$?" 60
    eq "TLS: plain HTTP to the port gets no page" \
      "$(curl -s -o /dev/null -w '%{http_code}' --max-time 10 "http://127.0.0.1:$PORT/")" 000
    if grep -q 'travels in clear' "$TMP/tls.log"; then not_ok "TLS: no clear-text warning"; else ok "TLS: no clear-text warning"; fi
    stop
  else
    not_ok "TLS: starts with a self-signed certificate"; cat "$TMP/tls.log"
  fi
  chmod 644 "$TMP/key.pem"
  if start tls2 --submissions "$TMP/tls" --roster "$ROSTER" --port 0 --tls-cert "$TMP/cert.pem" --tls-key "$TMP/key.pem"; then
    check_grep "TLS: a key others can read is warned about" 'warning: .*key.pem can be read by other users' "$TMP/tls2.log"
    stop
  fi
  printf 'not a certificate\n' > "$TMP/bad.pem"
  check_exit "TLS: a file that is not PEM stops it" 1 timeout 20 "$TOW" serve --submissions "$TMP/tls" --roster "$ROSTER" --port 0 --tls-cert "$TMP/bad.pem" --tls-key "$TMP/key.pem"
else
  not_ok "TLS: openssl is installed (bash scripts/install-deps)"
fi
# Off loopback without TLS: a warning saying what travels in clear (started
# and stopped at once; nothing is asked of it).
if start clear --submissions "$TMP/tls" --roster "$ROSTER" --port 0 --bind 0.0.0.0; then
  check_grep "bind: off loopback without TLS, a warning that tokens travel in clear" \
    'warning: --bind 0\.0\.0\.0 without TLS: every token, uploaded entry and page travels in clear' "$TMP/clear.log"
  stop
fi
if start loop --submissions "$TMP/tls" --roster "$ROSTER" --port 0; then
  if grep -q 'travels in clear' "$TMP/loop.log"; then not_ok "bind: no such warning on loopback"; else ok "bind: no such warning on loopback"; fi
  stop
fi
