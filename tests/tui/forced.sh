# tests/tui/forced.sh - the forced-vibration bench on the screen at 80x24:
# its schematic and controls, the motor's speed display, the dashpot's oil,
# a voltmeter bent by over-range near resonance and repaired, the ASCII
# form, and q giving the terminal back.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# The bench in a shell that keeps the terminal's modes before and after.
bench_stty --new forced

check "the title names the forced-vibration bench" wait_for "forced: Forced vibration"
check "the controls list speed" on_screen 'speed +100 rev/min'
check "and oil" on_screen 'oil +none'
check "and the voltmeter's range" on_screen 'range +10 V'
check "the schematic has the pickup and the dashpot" sh -c "tmux -L $SOCK capture-pane -p | grep -q '\[P\]' && tmux -L $SOCK capture-pane -p | grep -q '╰───╯'"
check "the voltmeter's face shows its range" wait_for "range 10 V"
check "and reads on a 0-10 scale" wait_for "┤ 10│"
check "the motor's speed display says OFF" wait_for "[  OFF]rev/min"

tmx send-keys ':start' Enter
check ":start starts the motor" wait_for "motor started"
check "the speed display runs up to the knob's 100 rev/min" wait_for "[  100]rev/min"

tmx send-keys ':set oil vitrea' Enter
check ":set oil vitrea shows the oil in the controls" on_screen 'oil +vitrea'
check "and the dashpot its letter" wait_for "╰─V─╯"

# Near resonance on the 3 mV range: the pointer goes past full scale and
# bends within a few seconds.
tmx send-keys ':set speed 700' Enter
check "speed 700 is taken" on_screen 'speed +700 rev/min'
tmx send-keys ':set range 0.003' Enter
check "the face shows the 3 mV range" wait_for "range 3 mV"
check "the meter is damaged within a few seconds" wait_for "DAMAGED: repair" 8
check "the status line says so" wait_for "VOLTMETER DAMAGED"
check "and the meter readout has nothing to read" on_screen 'meter +- V'

# A safe range first, or the repaired pointer bends again at once.
tmx send-keys ':set range 10' Enter
check "back on the 10 V range" wait_for "range 10 V"
tmx send-keys ':repair' Enter
check ":repair straightens the pointer" wait_for "pointer is straightened"
check "the damage notice goes" wait_gone "DAMAGED: repair"
# over-range bends the pointer after a second: give it two on the clock
check "two seconds pass on the bench's clock" sim_wait 2
check "and stays gone on a safe range" sh -c "! tmux -L $SOCK capture-pane -p | grep -q 'DAMAGED'"
check "the meter reads again" on_screen 'meter +[0-9.]+ V'

quit_gives_terminal_back

# Outside a UTF-8 locale the bench is pure ASCII.
BT_ENV="$BT_ENV LANG=C LC_ALL=C"
bench --new forced
check "LC_ALL=C: the forced bench is drawn" wait_for "[  OFF]rev/min"
tmx send-keys ':start' Enter
wait_for "[  100]rev/min" >/dev/null
check "in pure ASCII (no byte above 127)" sh -c "! tmux -L $SOCK capture-pane -p | LC_ALL=C grep -q '[^ -~]'"
check "the dashpot in ASCII too" wait_for "+---+"
tmx send-keys q
check "and quits" exited 0
finish
