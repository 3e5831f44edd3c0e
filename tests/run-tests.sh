#!/bin/sh
# tests/run-tests.sh BUILD PROG - every test: the C unit programs in
# BUILD/tests, then the command-line scripts in tests/cli and the screen
# scripts in tests/tui. Each prints PASS:/FAIL: lines; this counts them,
# keeps the output of anything that failed in BUILD/test-logs, and ends with
# "N passed, N failed".
build=${1:-build}
prog=${2:-./benchtop}
case $prog in /*) ;; *) prog=$(pwd)/$prog ;; esac
logs=$build/test-logs
rm -rf "$logs"
mkdir -p "$logs"
passed=0
failed=0

run_one() {
	name=$1
	shift
	log=$logs/$name.log
	t0=$(date +%s)
	"$@" >"$log" 2>&1
	rc=$?
	secs=$(($(date +%s) - t0))
	p=$(grep -c '^PASS' "$log")
	f=$(grep -c '^FAIL' "$log")
	if [ "$rc" -ne 0 ] && [ "$f" -eq 0 ]; then
		echo "FAIL: $name exited $rc without saying why" >>"$log"
		f=1
	fi
	if [ "$p" -eq 0 ] && [ "$f" -eq 0 ]; then
		echo "FAIL: $name checked nothing" >>"$log"
		f=1
	fi
	passed=$((passed + p))
	failed=$((failed + f))
	if [ "$f" -gt 0 ]; then
		printf '%-28s %4d passed %4d FAILED %4ds  (log: %s)\n' "$name" "$p" "$f" "$secs" "$log"
		grep '^FAIL' "$log" | head -n 20 | sed 's/^/    /'
	else
		printf '%-28s %4d passed %4ds\n' "$name" "$p" "$secs"
		rm -f "$log"
	fi
}

for t in "$build"/tests/test_*; do
	[ -x "$t" ] || continue
	run_one "$(basename "$t")" "$t"
done
export BENCHTOP="$prog"
# the same with the test hooks compiled in (Makefile: TEST_PROG)
export BENCHTOP_TEST="$(pwd)/$build/benchtop-test"
case $build in /*) BENCHTOP_TEST=$build/benchtop-test ;; esac
for t in tests/cli/*.sh tests/tui/*.sh; do
	[ -f "$t" ] || continue
	case $t in */lib.sh) continue ;; esac # helpers, not tests
	# cli/forced and tui/forced keep separate logs
	run_one "$(basename "$(dirname "$t")")-$(basename "$t" .sh)" sh "$t"
done
echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
