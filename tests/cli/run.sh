# tests/cli/run.sh - `benchtop run`, `list`, `--help`, exit statuses, and the
# file commands (analyze, export, script) on real files.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
cd "$T"

# list: one bench a line, id TAB title; the coming ones listed too
$B list >list.txt
ok "list prints six benches" [ "$(wc -l <list.txt)" -eq 6 ]
ok "list lines are id<TAB>title" grep -q "$(printf '^free\t')" list.txt
# Which benches are not built yet comes from the list, not from this file:
# a test that named one would break the day it is built. run refuses
# exactly those the list marks as coming, and runs the others.
coming=$(awk -F'\t' '/ \(coming\)$/ { print $1; exit }' list.txt)
marked_as_run_has_them() {
	while IFS='	' read -r id title; do
		$B run "$id" -o "run-$id.bts" -e quit >/dev/null 2>"run-$id.err"
		rc=$?
		case $title in
		*' (coming)') [ "$rc" -eq 1 ] && grep -q "coming" "run-$id.err" || return 1 ;;
		*) [ "$rc" -eq 0 ] || return 1 ;;
		esac
	done <list.txt
	return 0
}
ok "list marks as coming the benches run refuses as coming, and only those" marked_as_run_has_them

$B --help >help.txt; rc=$?
ok "--help exits 0 and shows run" eval '[ $rc -eq 0 ] && grep -q "benchtop run LAB" help.txt'
ok "--version prints the version" sh -c "$B --version | grep -q '^benchtop [0-9]'"
$B frobnicate 2>/dev/null; ok "an unknown bench is a usage error (2)" [ $? -eq 2 ]
$B run 2>/dev/null; ok "run without a bench is a usage error (2)" [ $? -eq 2 ]
$B run free --bogus 2>/dev/null; ok "run with an unknown option is a usage error (2)" [ $? -eq 2 ]
if [ -n "$coming" ]; then
	$B run "$coming" -e quit 2>err.txt; rc=$?
	ok "run on a coming bench ($coming) fails (1) and says it is coming" \
		eval '[ $rc -eq 1 ] && grep -q "the $coming bench is not built yet: it is coming" err.txt'
else
	echo "note: every bench is built: no coming bench to run"
fi

# A whole experiment, twice with one seed and once with another
cat >exp.txt <<'X'
# spring test
hang 1; record; hang 2; record; hang 3; record; hang 0
# vibration with no added mass, then 0.4 kg
release 15; wait 6.5; record "no mass"
set M 0.4; release 15; wait 6.5; record
analyze
X
$B run free -f exp.txt -o a.bts --seed 5 >a.out; rc=$?
ok "the experiment script runs (0)" [ $rc -eq 0 ]
$B run free -f exp.txt -o b.bts --seed 5 >b.out
$B run free -f exp.txt -o c.bts --seed 6 >c.out
ok "same script and seed: identical output" cmp -s a.out b.out
ok "same script and seed: identical session file" cmp -s a.bts b.bts
ok "another seed: another session file" sh -c "! cmp -s a.bts c.bts"
ok "the analysis table names both cases" eval 'grep -q "no mass" a.out && grep -q "M=0.4 kg" a.out'

# a bad command stops the run, names SOURCE:LINE, exits 1 and still saves
printf 'release 10\nwait 1\nset K banana\nrecord\n' >bad.txt
$B run free -f bad.txt -o bad.bts >bad.out 2>bad.err; rc=$?
ok "a bad command exits 1" [ $rc -eq 1 ]
ok "the message is SOURCE:LINE: message" grep -q "^bad.txt:3: K takes a number" bad.err
ok "the session so far is saved" grep -q "^log 0.000 release 10" bad.bts
ok "nothing after the bad line ran" sh -c "! grep -q '^reading' bad.bts"
$B run free -e 'wait 1' -e 'frob' 2>e.err; rc=$?
ok "-e sources are named -e" eval '[ $rc -eq 1 ] && grep -q "^-e:1: unknown command '\''frob'\''" e.err'

# stdin scripts and the line-mode shell read the same language
$B run free -f - --seed 5 <exp.txt >stdin.out
ok "run -f - reads standard input" cmp -s a.out stdin.out
$B shell free --seed 5 <exp.txt >shell.out 2>shell.err
ok "shell from a pipe prints no prompts and matches run" cmp -s a.out shell.out
printf 'set K 1\nget K\n' | $B shell free >sh2.out 2>sh2.err; rc=$?
ok "shell from a pipe goes on after an error, names stdin:LINE, exits 1" \
	eval '[ $rc -eq 1 ] && grep -q "^stdin:1:" sh2.err && grep -q "K = 2000" sh2.out'

# analyze, --json, export, script
$B analyze a.bts >an.txt; rc=$?
ok "analyze FILE prints the table" eval '[ $rc -eq 0 ] && grep -q "Spring test: K = " an.txt'
$B analyze a.bts --json >an.json
if command -v python3 >/dev/null; then
	ok "analyze --json is one valid JSON object" python3 -c "
import json,sys
d=json.load(open('an.json'))
assert d['lab']=='free' and len(d['cases'])==2 and d['spring']['points']==3
for c in d['cases']:
    for k in ('label','M','b','omega_n_theory','omega_d','log_decrement','zeta','omega_n','cycles','zeta_large_amplitude','zeta_small_amplitude'):
        assert k in c, k
"
else
	ok "analyze --json has the contract's keys" grep -q '"cases":\[{"label":' an.json
fi
$B export a.bts -d csv >exp.out; rc=$?
ok "export writes readings.csv with a header row" eval '[ $rc -eq 0 ] && head -n 1 csv/readings.csv | grep -q "^n,t_s,label"'
ok "readings.csv has one row a reading" [ "$(wc -l <csv/readings.csv)" -eq 6 ]
tr=$(ls csv/reading-*-paper.csv 2>/dev/null | wc -l)
ok "export writes each trace as CSV ($tr files)" [ "$tr" -eq 2 ]
ok "trace CSV has its column names" sh -c "head -n 1 \$(ls csv/reading-*-paper.csv | head -n 1) | grep -q x_mm,y_mm"

# a session's log replays into the same readings
$B script a.bts >replay.txt
$B run free -f replay.txt -o replayed.bts >/dev/null; rc=$?
ok "script output replays with run" [ $rc -eq 0 ]
$B analyze replayed.bts >an2.txt
ok "the replay gives the same analysis" cmp -s an.txt an2.txt
grep '^reading\|^num' a.bts >r1.txt
grep '^reading\|^num' replayed.bts >r2.txt
ok "the replay gives the same readings" cmp -s r1.txt r2.txt

# bad files: a message with FILE:LINE, exit 1
head -c 3000 a.bts >trunc.bts
$B analyze trunc.bts 2>tr.err; rc=$?
ok "a truncated session: exit 1 with FILE:LINE" eval '[ $rc -eq 1 ] && grep -q "trunc.bts:[0-9]*:" tr.err'
head -c 4096 /dev/urandom >junk.bts
$B analyze junk.bts 2>junk.err; rc=$?
ok "binary junk: exit 1 with a message" eval '[ $rc -eq 1 ] && [ -s junk.err ]'
sed "s/^benchtop-session 1\.[0-9]*/benchtop-session 9.0/" a.bts >v9.bts
$B analyze v9.bts 2>v9.err; rc=$?
ok "a newer major version is refused by name" eval '[ $rc -eq 1 ] && grep -q "v9.bts:[0-9]*:.*format 9" v9.err'
$B analyze nosuch.bts 2>ns.err; rc=$?
ok "a missing file: exit 1 naming it" eval '[ $rc -eq 1 ] && grep -q "nosuch.bts" ns.err'
$B analyze 2>/dev/null; ok "analyze without a file is a usage error" [ $? -eq 2 ]
finish
