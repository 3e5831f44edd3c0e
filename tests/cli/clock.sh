# tests/cli/clock.sh - the clock commands (speed, pause, resume, wait, at)
# in scripts and in line mode: what is refused, in which words, and that a
# refusal changes nothing and stops the rest of the line. tests/tui/clock.sh
# types the same lines on the screen and wants the same words.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
cd "$T"

# refused INPUT MESSAGE: `run -e "INPUT; record"` stops at INPUT with
# MESSAGE, exits 1, and the session it saves holds no reading; line mode
# says the same.
refused() {
	msg=$2
	rm -f out.bts
	$B run free -e "$1; record" -o out.bts >run.out 2>run.err
	rc=$?
	ok "'$1' stops a script (1) with: $2" \
		eval '[ $rc -eq 1 ] && grep -qxF -- "-e:1: $msg" run.err'
	ok "  and the rest of its line does not run: no reading" \
		eval '[ -s out.bts ] && ! grep -q "^reading" out.bts'
	printf '%s; record\nreadings\n' "$1" | $B shell free >shell.out 2>shell.err
	ok "  line mode says it in the same words" grep -qxF -- "stdin:1: $2" shell.err
	ok "  and takes no reading" grep -q "no readings yet" shell.out
}

refused "speed 50" "speed takes a time scale from 0.1 to 10, not '50'"
refused "speed 0.05" "speed takes a time scale from 0.1 to 10, not '0.05'"
refused "speed fast" "speed takes a time scale from 0.1 to 10, not 'fast'"
refused "speed" "usage: speed X - time scale, 0.1 to 10 (live screen only)"
refused "pause now" "usage: pause - stop the clock (live screen only)"
refused "resume 1" "usage: resume - start the clock again (live screen only)"
refused "wait soon" "wait takes a number of seconds from 0 to 86400, not 'soon'"
refused "wait 0.5; wait 86400" \
	"a session holds at most 86400 s (a day) of simulated time: t=86400.5 s is past it, and this one is at t=0.500 s: save it and start a new one"
refused "wait 1; at 0.5" "it is already t=1.000 s, past 0.5: at takes a time from 1.000 to 86400 s"

# What the screen takes, a script takes too: a note, no error.
for good in "speed 0.1" "speed 10" "speed 2.5" "pause" "resume"; do
	$B run free -e "$good; record" -o out.bts >run.out 2>run.err
	rc=$?
	ok "'$good' is taken (0), with a note that only the screen has a clock to set" \
		eval '[ $rc -eq 0 ] && grep -q "only matters on the live screen" run.out'
	ok "  and the line runs on: a reading" grep -q "^reading 1 " out.bts
done
finish
