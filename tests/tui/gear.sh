# tests/tui/gear.sh - the gear-train bench on the screen at 80x24: its
# schematic and controls, the tachometer following a trim, the technician's
# refusal to work on a turning rig, a torque locked in and the circulating
# power in kW against the wattmeter's watts, the ASCII form, and q giving
# the terminal back.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# The bench in a shell that keeps the terminal's modes before and after.
bench_stty --new gear

check "the title names the gear-train bench" wait_for "gear: Gear train efficiency"
check "the controls list the variac" on_screen 'variac +0 V'
check "and the rod's arm" on_screen 'arm +0.5 m'
check "and the oil" on_screen 'oil +20 degC'
check "the schematic has the motor and both gearboxes" sh -c "tmux -L $SOCK capture-pane -p | grep -q 'MOTOR' && tmux -L $SOCK capture-pane -p | grep -q 'G1' && tmux -L $SOCK capture-pane -p | grep -q 'G2'"
# C1 as drawn on the motor's shaft row, not as the status line words it:
# its two flanges with a gap between them when open, touching when closed.
check "C1 is drawn open: a gap between its flanges" on_screen '│MOTOR├.*╡ ╞'
check "the tachometer reads nothing" wait_for "[    0]rev/min"

tmx send-keys ':start' Enter
check ":start switches the motor on" wait_for "motor on"
tmx send-keys ':trim 1000' Enter
check ":trim 1000 turns the variac" wait_for "trimming..."
check "the tachometer comes up to about 1000 rev/min" on_screen '\[ +(9[89][0-9]|10[01][0-9])\]rev/min' 15

# a statement waits for a trim under way, so let the trim finish first;
# the screen says how it ended
check "the trim finishes and says so" wait_for "trim: 1000 rev/min held (variac" 40
check "and the trimming mark goes" wait_gone "trimming..." 5
tmx send-keys ':couple' Enter
check ":couple while it runs is refused" wait_for "stop the motor"

tmx send-keys ':stop' Enter
check ":stop switches it off" wait_for "motor off"
# The shaft takes some 10 s to run down: watch it at 5x.
tmx send-keys + +
check "the clock runs at 5x" on_screen 'running +5x'
check "the shaft runs down to rest" on_screen '\[ +[0-4]\]rev/min' 8
tmx send-keys - -
check "the clock is back at 1x" on_screen 'running +1x'
tmx send-keys ':set variac 0' Enter
check "the variac goes back to 0" on_screen 'variac +0\.0 V'
tmx send-keys ':couple' Enter
check ":couple at rest closes C1" wait_for "C1 closed"
check "and the gap goes: its flanges are drawn touching" on_screen '│MOTOR├.*╡╞' 2
tmx send-keys ':lock 2' Enter
check ":lock 2 locks a torque in" wait_for "N m locked into the loop"
check "the mass hangs from the rod" wait_for "[2kg]"
tmx send-keys ':start' Enter
check "the motor starts again" wait_for "motor on"
tmx send-keys ':trim 1200' Enter
check "kilowatts circulate in the loop" on_screen 'P = [0-9]+\.[0-9]{2} kW' 10
check "while the wattmeter reads watts" on_screen 'W = +[0-9]+ W'
check "on its 0-500 W face" wait_for "┤ 500│"
check "the power is over a kilowatt at 1200 rev/min" on_screen 'P = [1-9]\.[0-9]{2} kW' 15
check "and arrows go round the loop" sh -c "tmux -L $SOCK capture-pane -p | grep -q 'circulating' && tmux -L $SOCK capture-pane -p | grep -q '>═══>'"

quit_gives_terminal_back

# Outside a UTF-8 locale the bench is pure ASCII.
BT_ENV="$BT_ENV LANG=C LC_ALL=C"
bench --new gear
check "LC_ALL=C: the gear bench is drawn" wait_for "[    0]rev/min"
tmx send-keys ':couple' Enter
wait_for "C1 closed" >/dev/null
tmx send-keys ':lock 4 20' Enter
check "the mass hangs in ASCII" wait_for "[4kg]"
tmx send-keys ':start' Enter
wait_for "motor on" >/dev/null
tmx send-keys ':trim 600' Enter
on_screen 'P = [0-9.]+ kW' 10 >/dev/null
check "in pure ASCII (no byte above 127)" sh -c "! tmux -L $SOCK capture-pane -p | LC_ALL=C grep -q '[^ -~]'"
check "the couplings in ASCII too" wait_for "][="
tmx send-keys q
check "and quits" exited 0
finish
