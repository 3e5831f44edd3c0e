# tests/tui/servo.sh - the geared servo bench on the screen at 80x24: its
# schematic (pump, motor, the mesh with its play, the load's rim), the
# recorder's four channels each labelled, the torque sign-change counter;
# a triangle command moving the traces, the load turning and the counter
# counting; the analyser's sine moving the pinion's tooth across the play,
# and no gap with backlash 0; a sweep's progress point by point while a
# typed command waits for it; a resize; q giving the terminal back; and
# the ASCII form, with the split gear's closed mesh.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# The mesh as drawn: the load gear's two teeth and what is between them.
mesh() { screen | grep -o "$MESH_RE" | head -n 1; }
MESH_RE='▐[^▌]*▌'
# moved_from TEXT: 0 when the mesh is drawn otherwise than TEXT
moved_from() { m=$(mesh) && [ -n "$m" ] && [ "$m" != "$1" ]; }
# stays CLOSED SECONDS: the mesh is drawn as CLOSED at every look until the
# bench's clock has run SECONDS on (a wait on the simulated clock, and a
# failure at the first look that shows anything else)
stays() {
	t0=$(sim_t)
	end=$(awk -v t="${t0:-0}" -v d="$2" 'BEGIN { print t + d }')
	n=400
	while [ "$n" -gt 0 ]; do
		[ "$(mesh)" = "$1" ] || return 1
		t=$(sim_t)
		[ -n "$t" ] && awk -v t="$t" -v e="$end" 'BEGIN { exit !(t >= e) }' && return 0
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}
# The command's scope, the recorder's first (19 columns at the left under
# the schematic): its band rows above the zero line (rows 14-16 of the
# screen) and below it (18-19); a trace at 0 is drawn on the line (17).
command_rows() { screen | sed -n "$1" | LC_ALL=C.UTF-8 sed 's/^\(.\{19\}\).*/\1/'; }
command_swings() {
	command_rows '14,16p' | grep -q '[│╷╵]' && command_rows '18,19p' | grep -q '[│╷╵]'
}
command_flat() { ! command_rows '14,16p' | grep -q '[│╷╵]' && ! command_rows '18,19p' | grep -q '[│╷╵]'; }
rim() { screen | grep '^load '; }
load_angle() { screen | sed -n 's/^ *\([+-][0-9.]*\) mrad.*/\1/p' | head -n 1; }
# load_turned FROM RIM: the load has turned 2 mrad or more from FROM, and
# its rim's marks have moved from RIM
load_turned() {
	a=$(load_angle) && [ -n "$a" ] && awk -v a="$a" -v b="$1" 'BEGIN { d = a - b; exit !(d >= 2 || d <= -2) }' &&
		[ "$(rim)" != "$2" ]
}

bench_stty --new servo

check "the title names the servo bench" wait_for "servo: Geared servomechanism"
check "the schematic draws the pump, the oil lines and the motor" on_screen '^│ . ├≈≈┤ M ├'
mesh_with_play() { screen | grep -q 'play 1' && screen | grep -q "$MESH_RE"; }
check "the mesh with its play of 1 mrad" within 5 mesh_with_play
check "between teeth with room to cross (a gap in the mesh)" on_screen '▐ *█ +▌|▐ +█ *▌'
check "and the load's rim" on_screen '^load [┴┼]+'
# A label is ruled on either side, or has the pen's marker (▼) just before
# it as the pen passes.
for ch in 'command ±' 'pump ±' 'tacho ±' 'gyro ±'; do
	check "the recorder's channel \"${ch% ±}\" is labelled with its scale" on_screen "[─▼]{2} $ch"
done
counter_at_0() { screen | grep -q '^torque reversals' && screen | grep -q '^\[    0\]'; }
check "the torque sign-change counter is drawn, at 0" within 5 counter_at_0
check "the analyser is off" wait_for "analyser off"

# The triangle reverses every 10 s: at 10x its reversals come within a few
# seconds of the wall clock.
tmx send-keys ':speed 10' Enter
check "the clock runs at 10x" on_screen 'running +10x'
check "with no command its trace lies on the zero line" command_flat
angle=$(load_angle)
rim0=$(rim)
tmx send-keys ':track triangle 2 0.05' Enter
check "track triangle 2 0.05 moves the command's trace off it, both ways" within 15 command_swings
check "the command's scale follows it" on_screen "[─▼]{2} command ±2 "
check "and turns the load: its angle and its rim's marks" within 10 load_turned "$angle" "$rim0"
check "the counter counts the torque's sign changes at the reversals" on_screen '^\[ +[1-9][0-9]*\]' 20
check "the status line says what the command is" on_screen 'tracking: a triangle of 2 mrad/s at 0.05 Hz; loop closed'

# Slowed to a fifth, the 1 Hz sine is seen: the tooth crosses the play.
# 1 Hz lies inside the rate loop's 1.6 Hz pass band, and 20 mrad/s holds
# the pump well out of its 3 mrad dead zone (at 5 mrad/s it could sit
# inside it, the motor standing, on a slow machine's timing), so the motor
# swings some 3 mrad either way, past the 1 mrad of play.
tmx send-keys ':track off; speed 0.2; inject 1 20' Enter
check "inject 1 20 starts the analyser" on_screen '^analyser 1 Hz'
check "which says it is settling or averaging" on_screen '^(settling [0-9.]+ s|averaging [0-9]+%)'
first=$(mesh)
check "the pinion's tooth moves in the play between two screens" within 15 moved_from "$first"
check "the analyser reads a window: gain and phase at 1 Hz" on_screen '^1Hz [+-][0-9.]+dB [+-][0-9]+deg' 60
tmx send-keys ':speed 10' Enter
check "at 10x the tooth is too fast to see: its travel is a blur" on_screen '▐ *░+ *▌' 10
tmx send-keys ':speed 1; set backlash 0' Enter
check "with backlash 0 the mesh has no play" wait_for "no play"
check "and no gap: the tooth fills the space while the sine runs" stays '▐█▌' 1

# A sweep: point k of n, settling then averaging, each read in turn; a
# command typed meanwhile waits for it.
tmx send-keys ':inject off; set backlash 1; sweep 2 10 3' Enter
check "the sweep shows its first point" on_screen '^sweep 1/3 2 Hz'
tmx send-keys ':set kp 500' Enter
check "a command typed during it waits" wait_for "queued until the action under way ends: set kp 500"
check "the sweep goes on to its second point" on_screen '^sweep 2/3 4.47 Hz' 20
check "showing the first point's gain and phase" on_screen '^2Hz [+-][0-9.]+dB [+-][0-9]+deg'
check "and its third" on_screen '^sweep 3/3 10 Hz' 20
check "until it is done" wait_for "sweep done: 3 points recorded" 20
check "then the command runs" on_screen 'kp +500 mrad/V' 5
# (the schematic's readout follows a few times a second, like a meter)
analyser_done() { screen | grep -q '^analyser off' && screen | grep -Eq '^10Hz [+-]'; }
check "and the analyser is off again, with the last point read" within 5 analyser_done

tmx resize-window -x 110 -y 30
check "at 110x30 the analyser stands beside the counter" on_screen '^torque reversals +analyser off'
check "and the schematic is drawn whole" on_screen '^│ . ├≈≈┤ M ├'
tmx resize-window -x 80 -y 24
check "back at 80x24 it goes under it again" on_screen '^analyser off'
check "and the recorder's four channels are labelled again" on_screen '[─▼]{2} command ±.*[─▼]{2} pump ±.*[─▼]{2} tacho ±.*[─▼]{2} gyro ±'

quit_gives_terminal_back

# Outside a UTF-8 locale the bench is pure ASCII; the split gear has no
# play, and its mesh stays closed under the analyser's sine.
BT_ENV="$BT_ENV LANG=C LC_ALL=C"
MESH_RE='|[ #:]*|='
bench --new servo
check "LC_ALL=C: the servo bench is drawn" wait_for "torque reversals"
tmx send-keys ':set gear split' Enter
check "the split gear: no play" wait_for "no play"
tmx send-keys ':inject 5 5' Enter
check "the analyser runs" on_screen '^analyser 5 Hz'
check "the split gear's mesh stays closed" stays '|#|=' 1
check "the channels are labelled in ASCII" on_screen '[-v]{2} command \+-[0-9.]+ .*[-v]{2} gyro \+-'
check "in pure ASCII (no byte above 127)" sh -c "! tmux -L $SOCK capture-pane -p | LC_ALL=C grep -q '[^ -~]'"
tmx send-keys q
check "and quits" exited 0
finish
