# tests/tui/cro.sh - the forced bench's CRO at 80x24: with the motor
# stopped it sits on its most sensitive range, where the bench's hum and
# noise are a fraction of a row, holds its trace and does not sweep, so its
# part of the screen stops changing; started, it sweeps and rescales to the
# signal again.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# cro FILE: the CRO's rows (its label and its trace) into FILE.
cro() {
	screen | awk '/ CRO[,:]/ { on = 1 } /^ speed / { on = 0 } on' >"$1"
}

bench --new forced
check "the forced bench is on the screen" wait_for "[  OFF]rev/min"
check "the CRO sits on its 5 mV range" wait_for "CRO, -0.005..+0.005 V"
# the first sweep (1 s) is over by 2 s; three more have passed by 5 s
check "two seconds of simulated time pass" sim_past 2
cro "$T/cro1.txt"
check "five seconds pass" sim_past 5
cro "$T/cro2.txt"
check "the CRO's rows are on the screen" test "$(wc -l <"$T/cro1.txt")" -ge 5
check "and with the motor stopped they have not changed in three seconds" cmp -s "$T/cro1.txt" "$T/cro2.txt"

tmx send-keys ':set gain 10; set speed 700; start' Enter
check "started near resonance, the CRO rescales to the signal" wait_gone "CRO, -0.005..+0.005 V" 10
tmx send-keys q
finish
