#!/bin/sh
# tests/cli/class_status.sh - benchtop class status: the live area's status
# files, written by real benchtop runs in a class, as a table and as JSON;
# the roster's logins shown as not started; a benchtop gone without a word
# (killed) and a stale heartbeat from another host shown as gone; a file
# whose text would drive the terminal shown in its visible form; a file
# that is not a status skipped, not fatal.
. "$(dirname "$0")/lib.sh"
cd "$T" || exit 1
me=$(id -un)
C=$T/cls
"$BENCHTOP" class init "$C" --name "Vib 101" >/dev/null 2>&1
printf 'nobody1\n%s\n' "$me" >"$C/roster"
L=$C/live

# A batch run: its status, then "left" at its end.
"$BENCHTOP" --class "$C" run free -e "hang 1; record; hang 3; record; answer K 2000; submit" \
	>/dev/null 2>&1
f=$(ls "$L"/*.live 2>/dev/null)
ok "a run in a class leaves one status file in the live area" [ "$(echo "$f" | grep -c .)" -eq 1 ]
ok "it says what was done and not a value: readings 2, answers 1, submitted 1, left" \
	sh -c "grep -qx 'readings 2' $f && grep -qx 'answers 1' $f && grep -qx 'submitted 1' $f &&
	       grep -qx 'state left' $f && ! grep -q 2000 $f"
ok "its name is the login and a random part: $(basename "$f")" \
	sh -c "basename $f | grep -Eq '^$me\.[0-9a-f]{16}\.live\$'"
ok "the file is 0640 (the instructor reads it through the class's group)" \
	[ "$(stat -c %a "$f")" = 640 ]
mv "$f" run.live # what follows is the shell's alone

# A shell kept running (its input held open), then killed without a word.
mkfifo in.fifo
"$BENCHTOP" --class "$C" shell free <in.fifo >/dev/null 2>&1 &
sp=$!
exec 3>in.fifo
echo record >&3
n=0
while [ "$(grep -l 'state running' "$L"/*.live 2>/dev/null | wc -l)" -lt 1 ] && [ $n -lt 200 ]; do
	sleep 0.05; n=$((n + 1))
done
# (submitted: yes, for the drop box holds the run's submission)
"$BENCHTOP" class status "$C" >st1.txt 2>&1
ok "a running shell shows as running with its reading: $(grep "^$me " st1.txt)" \
	sh -c "grep -Eq '^$me +free +running +1 +0 +yes ' st1.txt"
kill -9 $sp
wait $sp 2>/dev/null
exec 3>&-

now=$(date +%s)
# Another host's benchtop, heartbeat 200 s old (past the 90 s), and one
# 10 s old; a file naming bob written by this account; a host with escapes.
w() { # NAME LOGIN HOST SEEN STATE
	printf 'benchtop-live 1\nlogin %s\nbench gear\npid 1\nhost %s\nstarted %s\nactive %s\nseen %s\nreadings 4\nanswers 2\nsubmitted 0\nstate %s\n' \
		"$2" "$3" "$4" "$4" "$4" "$5" >"$L/$1.live"
}
w stale.aaaa stale1 elsewhere $((now - 200)) running
w fresh.bbbb fresh1 elsewhere $((now - 10)) running
w evil.cccc evil1 "$(printf 'h\033]0;pwned\007\033[2Jx')" $((now - 5)) running
printf 'benchtop-live 1\nlogin x\033[31m\n' >"$L/bad.dddd.live"
head -c 100000 /dev/zero | tr '\0' a >"$L/huge.eeee.live"
ln -s /etc/passwd "$L/link.ffff.live"

"$BENCHTOP" class status "$C" >st.txt 2>err.txt
rc=$?
ok "class status exits 0 over malformed, huge and linked files ($(cat err.txt))" [ $rc -eq 0 ]
# $me submitted in the first run, whose status file is gone from the live
# area now: the drop box, which the instructor may list, still says so
ok "the header names the class and counts: $(head -n 1 st.txt)" \
	grep -Eq '^class Vib 101 at [0-9:]+: 5 students, 2 running, 1 submitted$' st.txt
ok "a roster login with no benchtop yet is not started" \
	grep -Eq '^nobody1 +- +not started ' st.txt
ok "the killed shell's benchtop is gone (its process is not there)" \
	grep -Eq "^$me +free +gone " st.txt
ok "a heartbeat 200 s old is gone" grep -Eq '^stale1\* +gear +gone +4 +2 +no ' st.txt
ok "a heartbeat 10 s old is running" grep -Eq '^fresh1\* +gear +running ' st.txt
ok "a file written by another account is marked and named" \
	grep -q '^\* written by another account.* fresh1 by ' st.txt
ok "no escape reaches the terminal" sh -c "! grep -q \"\$(printf '\033')\" st.txt && ! grep -q \"\$(printf '\007')\" st.txt"
ok "the escapes show in their visible form: $(grep '^evil1' st.txt)" grep -q '^evil1.*h^\[\]0;pwned^G^\[\[2Jx$' st.txt
ok "the three files that are not a status are counted as skipped" \
	grep -qx '3 files in the live area skipped: not a benchtop status' st.txt

"$BENCHTOP" class status "$C" --json >st.json 2>&1
ok "--json is one JSON object with every student" python3 -c "
import json,sys
d=json.load(open('st.json'))
s={x['login']:x for x in d['students']}
assert d['class']=='Vib 101' and d['skipped']==3, d
assert s['nobody1']=={'login':'nobody1','state':'not started'}, s['nobody1']
r=s['$me']; assert r['state']=='gone' and r['bench']=='free' and r['readings']==1 and r['submitted'] is True, r
assert s['stale1']['state']=='gone' and s['fresh1']['state']=='running', s
assert s['fresh1']['owner']=='$me' and 'owner' not in r, s
assert s['evil1']['host']=='h^[]0;pwned^G^[[2Jx', s['evil1']
"
ok "--json holds no raw escape either" sh -c "! grep -q \"\$(printf '\033')\" st.json"

"$BENCHTOP" class status "$T/nope" >out.txt 2>err.txt
ok "a directory that is not a class: exit 1 and a message ($(cat err.txt))" \
	sh -c "[ $? -eq 1 ] && grep -q '^benchtop: class status: ' err.txt"
"$BENCHTOP" class status "$C" --bogus >out.txt 2>err.txt
ok "an unknown option is a usage error (exit 2)" [ $? -eq 2 ]
finish
