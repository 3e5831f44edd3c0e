#!/bin/sh
# tests/run-tests.sh BUILD PROG - every test: the C unit programs in
# BUILD/tests, then the command-line scripts in tests/cli, the screen
# scripts in tests/tui and the whole labs on the screen in tests/expect. Each prints PASS:/FAIL: lines; this counts them,
# keeps the output of anything that failed in BUILD/test-logs, and ends with
# "N passed, N failed".
#
# JOBS tests run at once (3 unless set; JOBS=1 runs them one by one). Most
# of a screen test's time is spent waiting for the bench's clock, not on a
# processor, so three fit on two cores. Each test has its own directory,
# HOME, data directory and tmux server (tests/cli/lib.sh, tests/tui/lib.sh),
# so they cannot meet. The lines are printed in the same order as ever,
# each as soon as its test and those before it have ended.
build=${1:-build}
prog=${2:-./benchtop}
case $prog in /*) ;; *) prog=$(pwd)/$prog ;; esac
logs=$build/test-logs
jobs=${JOBS:-3}
case $jobs in '' | *[!0-9]* | 0) jobs=3 ;; esac

# run-tests.sh --one LOGS NAME FILE: run one test, a script or a program
# (a worker, started by the runner below), with its output in
# LOGS/NAME.log, and then write its exit status and seconds to LOGS/NAME.rc,
# which tells the runner it is over.
if [ "$1" = --one ]; then
	logs=$2 name=$3 file=$4
	t0=$(date +%s)
	case $file in
	*.sh) sh "$file" ;;
	*.exp) sh tests/expect/run.sh "$file" ;;
	*) "$file" ;;
	esac >"$logs/$name.log" 2>&1 </dev/null
	rc=$?
	echo "$rc $(($(date +%s) - t0))" >"$logs/$name.rc.tmp"
	mv "$logs/$name.rc.tmp" "$logs/$name.rc"
	exit 0
fi

rm -rf "$logs"
mkdir -p "$logs"
passed=0
failed=0
export BENCHTOP="$prog"
# the same with the test hooks compiled in (Makefile: TEST_PROG)
export BENCHTOP_TEST="$(pwd)/$build/benchtop-test"
case $build in /*) BENCHTOP_TEST=$build/benchtop-test ;; esac

# The list, one test a line: its name and its file.
list=$logs/list
for t in "$build"/tests/test_*; do
	[ -x "$t" ] || continue
	printf '%s %s\n' "$(basename "$t")" "$t"
done >"$list"
for t in tests/cli/*.sh tests/tui/*.sh tests/expect/*.exp; do
	[ -f "$t" ] || continue
	case $t in */lib.sh) continue ;; esac # helpers, not tests
	# cli/forced and tui/forced keep separate logs
	printf '%s %s\n' "$(basename "$(dirname "$t")")-$(basename "${t%.*}")" "$t"
done >>"$list"

# THREADED_ONLY=1: only the tests that run a second thread, for the thread
# sanitizer's run. benchtop starts threads only on the screen (the engine
# thread, the autosave writer: tui/), so those are the screen's scripts,
# the whole labs and the two units that start the threads themselves; a
# run of one thread gives the thread sanitizer nothing to find.
if [ "${THREADED_ONLY:-0}" = 1 ]; then
	awk '$1 == "test_thread" || $1 == "test_autosave_writer" ||
	     $2 ~ /^tests\/(tui|expect)\// { print }' "$list" >"$list.threaded"
	mv "$list.threaded" "$list"
fi

# The workers: JOBS at a time. The long ones start first, so that the run
# does not end on one of them alone: the whole labs and the screens, which
# mostly wait on the bench's clock, each beside one of the programs that
# compute longest (the modal bench's identifications, the replays: a
# minute or more each under the thread sanitizer, and CPU all the way),
# then the rest.
heavy='test_modal_lowlevel test_modal_identify test_replay test_servo_model test_corners'
for h in $heavy; do awk -v h="$h" '$1 == h { print }' "$list"; done >"$list.heavy"
awk '$2 ~ /^tests\/expect\// { print }' "$list" >"$list.waits"
awk '$2 ~ /^tests\/tui\// { print }' "$list" >>"$list.waits"
awk 'NR == FNR { h[++nh] = $0; next } { w[++nw] = $0 }
	END { for (i = 1; i <= nh || i <= nw; i++) { if (i <= nh) print h[i]; if (i <= nw) print w[i] } }' \
	"$list.heavy" "$list.waits" >"$list.order"
for h in $heavy; do printf '%s\n' "$h"; done >"$list.heavy-names"
awk 'NR == FNR { skip[$1] = 1; next } $2 !~ /^tests\/(expect|tui)\// && !($1 in skip) { print }' \
	"$list.heavy-names" "$list" >>"$list.order"
xargs -n 2 -P "$jobs" sh "$0" --one "$logs" <"$list.order" &
workers=$!

# report NAME: the test's line, from its log and its status.
report() {
	name=$1
	log=$logs/$name.log
	# A status or log that cannot be read (the directory emptied under the
	# run, by a second run in the same BUILD) is a failure, never a pass.
	rc=1 secs=0
	read -r rc secs <"$logs/$name.rc" 2>/dev/null
	case $rc in '' | *[!0-9]*) rc=1 ;; esac
	case $secs in '' | *[!0-9]*) secs=0 ;; esac
	p=$(grep -c '^PASS' "$log" 2>/dev/null) || true
	f=$(grep -c '^FAIL' "$log" 2>/dev/null) || true
	p=${p:-0} f=${f:-0}
	[ -f "$log" ] || { mkdir -p "$logs"; echo "FAIL: $name left no log" >"$log"; f=$((f + 1)); }
	if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
		echo "FAIL: $name exited $rc without saying why" >>"$log"
		f=1
	fi
	if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then
		echo "FAIL: $name checked nothing" >>"$log"
		f=1
	fi
	# a script (not a C program) ends with finish's END line
	case $name in
	cli-* | tui-* | expect-*)
		if ! grep -q '^END: ' "$log"; then
			echo "FAIL: $name stopped before its end (no END line from finish)" >>"$log"
			f=$((f + 1))
		fi
		;;
	esac
	passed=$((passed + p))
	failed=$((failed + f))
	if [ "$f" -gt 0 ]; then
		printf '%-28s %4d passed %4d FAILED %4ds  (log: %s)\n' "$name" "$p" "$f" "$secs" "$log"
		grep '^FAIL' "$log" | head -n 20 | sed 's/^/    /'
	else
		printf '%-28s %4d passed %4ds\n' "$name" "$p" "$secs"
		rm -f "$log"
	fi
	rm -f "$logs/$name.rc"
}

# Each test's line in order, once it is over. Should the workers be gone
# without a test's status (killed), that test is a failure, not a hang.
while read -r name _; do
	while [ ! -f "$logs/$name.rc" ]; do
		if ! kill -0 "$workers" 2>/dev/null && [ ! -f "$logs/$name.rc" ]; then
			echo "FAIL: $name did not finish (its runner ended)" >>"$logs/$name.log"
			echo "1 0" >"$logs/$name.rc"
			break
		fi
		sleep 0.1
	done
	report "$name"
done <"$list"
wait "$workers"
rm -f "$list" "$list.order" "$list.heavy" "$list.waits" "$list.heavy-names"
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
