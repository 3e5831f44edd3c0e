# tests/cli/lib.sh - helpers for the command-line tests: pass/fail lines
# that tests/run-tests.sh counts, and a scratch directory that goes away.
# Sourced by the scripts in tests/cli and tests/tui.
: "${BENCHTOP:=$(pwd)/benchtop}"
T=$(mktemp -d "${TMPDIR:-/tmp}/benchtop-test.XXXXXX")
export HOME="$T/home" XDG_DATA_HOME="$T/data"
mkdir -p "$HOME" "$XDG_DATA_HOME"
trap 'rm -rf "$T"' EXIT
failures=0

pass() { echo "PASS: $*"; }
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# ok CONDITION-COMMAND... -- DESCRIPTION: passes when the command succeeds
ok() {
	desc=$1
	shift
	if "$@"; then pass "$desc"; else fail "$desc"; fi
}
# man_example NAME MAN: the example script the man page MAN shows as NAME
# (the display after its ".Pa NAME :" line).
man_example() {
	awk -v pa=".Pa $1 :" '$0 == pa { f = 1; next }
	     f && /^\.Bd/ { g = 1; next }
	     g && /^\.Ed/ { exit }
	     g { print }' "$2"
}
# finish: the script's last word. Its END line tells tests/run-tests.sh
# that the script ran to its end: one that stops early, whatever its exit
# status, is a failure there, not a short count of passes.
finish() {
	echo "END: $failures failed"
	[ "$failures" -eq 0 ]
}
