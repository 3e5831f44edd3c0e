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
# refused_on LAB PARAM DESC SETUP CMD MESSAGE: a bench's refusal changes
# nothing. In the shell, CMD after SETUP is refused with MESSAGE
# (stdin:LINE: MESSAGE on stderr), the parameters and the readings are the
# same after it as before (PARAM, one of LAB's, shows the listing was
# printed), and the saved log does not hold it; in a run, it stops the run
# with exit status 1 and -e:1: MESSAGE, and the session saved up to it is
# the one SETUP alone gives. Works in the current directory ($BENCHTOP).
refused_on() {
	lab=$1 par=$2
	shift 2
	printf '%s\n' "$2" params readings "$3" params readings 'save shell.bts' |
		tr ';' '\n' | sed 's/^ *//' >in.txt
	n=$(grep -n -x -F "$3" in.txt | cut -d : -f 1)
	"$BENCHTOP" shell "$lab" --seed 5 <in.txt >out.txt 2>err.txt
	rc=$?
	ok "$1: the shell exits 1 and says stdin:$n: $4 ($(cat err.txt))" \
		[ "$rc" -eq 1 -a "$(cat err.txt)" = "stdin:$n: $4" ]
	# the two params-and-readings listings, before and after
	grep -v '^saved shell.bts$' out.txt |
		awk 'BEGIN { k = 1 } /^name / { k++ } { print > ("listing" k ".txt") }'
	ok "$1: the parameters and readings after it are those before it" \
		cmp -s listing2.txt listing3.txt
	ok "$1: and the listing is there to compare (params printed)" grep -q "^$par " listing2.txt
	ok "$1: the saved log does not hold it" \
		sh -c "! grep -qxF 'log' shell.bts && ! grep -F ' $3' shell.bts | grep -q '^log '"
	"$BENCHTOP" run "$lab" --seed 5 -e "$2" -o setup.bts >/dev/null 2>&1
	"$BENCHTOP" run "$lab" --seed 5 -e "$2; $3" -o run.bts >/dev/null 2>err.txt
	rc=$?
	ok "$1: run exits 1 and says -e:1: $4" [ "$rc" -eq 1 -a "$(cat err.txt)" = "-e:1: $4" ]
	ok "$1: the session run saves is the one its setup alone gives" cmp -s setup.bts run.bts
}
# man_params_match LAB MAN N: benchtop(1)'s table of LAB's parameters (in
# MAN, its "The LAB bench" subsection) gives each one's unit, range and
# default as `params` prints them, and holds at least N of them. Works in
# the current directory; needs python3.
man_params_match() {
	"$BENCHTOP" run "$1" -e params >params-all.txt
	awk -v sec=".Ss The $1 bench" '$0 == sec { on = 1 } on && /^\.Sh / { exit }
		on && /^\.Bl -column/ { t = 1; next } t && /^\.El/ { exit }
		t && /^\.It Ar / { sub(/^\.It Ar /, ""); gsub(/\\&/, ""); gsub(/\\-/, "-"); print }' \
		"$2" >man-params.txt
	python3 -c "
import sys
def num(v):
    try:
        return float(v)
    except ValueError:
        return v
man = {}
for line in open('man-params.txt'):
    f = [x.strip() for x in line.split(' Ta ')]
    rng = f[2].replace(', ', '|').replace(' or ', '|')
    man[f[0]] = (f[1], [num(x) for x in rng.replace('..', '|').split('|')], num(f[3]))
got = {}
for line in open('params-all.txt').readlines()[1:]:
    f = line.split()
    got[f[0]] = (f[2], [num(x) for x in f[3].replace('..', '|').split('|')], num(f[1]))
bad = [k for k in set(man) | set(got) if man.get(k) != got.get(k)]
for k in bad:
    print(k, 'man:', man.get(k), 'params:', got.get(k), file=sys.stderr)
sys.exit(1 if bad or len(man) < $3 else 0)
"
}
# finish: the script's last word. Its END line tells tests/run-tests.sh
# that the script ran to its end: one that stops early, whatever its exit
# status, is a failure there, not a short count of passes.
finish() {
	echo "END: $failures failed"
	[ "$failures" -eq 0 ]
}
