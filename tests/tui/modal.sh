# tests/tui/modal.sh - the modal bench on the screen at 80x24: the chain of
# three masses on its springs with the supports under masses 1 and 3, the
# cubic spring (∿, labelled knl) beside k23, the shakers S1-S3 and the
# accelerometers; shake 2 5.6 1 marks shaker 2 driving, moves the masses
# (the drawing differs between two captures) and draws the force and
# displacement traces; the other cases' drawings (the grounded chain's
# walls, the harmonic case's two masses with the cubic spring on k1); a
# resize; and q giving the terminal back.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# The drawing's chain: the rows of the masses and springs (4-7 of the
# screen), left of the controls.
chain() { screen | sed -n '4,7p' | LC_ALL=C.UTF-8 sed 's/^\(.\{39\}\).*/\1/'; }
moved_from() { c=$(chain) && [ -n "$c" ] && [ "$c" != "$1" ]; }
# The first scope (force), rows 14-19, 19 columns: a trace off the zero line.
force_swings() { screen | sed -n '14,16p' | LC_ALL=C.UTF-8 sed 's/^\(.\{19\}\).*/\1/' | grep -q '[│╷╵]'; }
# x2's scope, the third (columns 41-59).
x2_swings() {
	screen | sed -n '14,19p' | LC_ALL=C.UTF-8 sed 's/^.\{40\}\(.\{19\}\).*/\1/' | grep -q '[│╷╵]'
}

bench_stty --new modal

check "the title names the modal bench" wait_for "modal: Nonlinear modal identification"
check "the three masses on their springs" on_screen '│m1├(╱╲)+╱?┤m2├(╱╲)+╱?┤m3│'
check "the cubic spring beside k23, drawn otherwise and labelled" on_screen '│m2 *├∿+┤ *│|├∿+┤'
check "labelled knl" on_screen '╰──╯ +knl +╰──╯'
check "the shakers over the masses" on_screen '^ *S1 +S2 +S3'
check "the accelerometers on them" on_screen '╭┴▪╮.*╭┴▪╮.*╭┴▪╮'
check "the supports under masses 1 and 3, to the ground" on_screen '╱ ks +.*╱ ks'
check "the legend tells the springs apart" on_screen '^╱╲ k ∿ knl ▪ accel x 0.05 mm full'
check "the status: no test yet" wait_for "no test yet"
check "the scopes are labelled" on_screen '[─▼]{2} F1 ±0.01 N.*x1 ±0.01 mm.*x2 ±0.01 mm.*x3 ±0.01 mm'

still=$(chain)
tmx send-keys ':shake 2 5.6 1' Enter
check "shake 2 5.6 1 marks shaker 2 driving" on_screen '^ *S1 +S2[↔→←] +S3'
check "the status says it is driven by hand" wait_for "shaker 2 by hand: 1 N at 5.6 Hz"
check "the masses move" within 10 moved_from "$still"
first=$(chain)
check "and go on moving: the drawing differs between two captures" within 10 moved_from "$first"
check "the force trace appears" within 10 force_swings
check "on the driven shaker's scope" on_screen '[─▼]{2} F2 ±1 N '
check "and mass 2's displacement trace" within 10 x2_swings
check "the drawing's scale grows to hold the motion" on_screen '^╱╲ k ∿ knl ▪ accel x [1-9][0-9.]* mm full'
check "F2 reads the force" on_screen 'F2 [+-]0\.[0-9]{3} N'

tmx send-keys ':shake off; set case grounded' Enter
check "the grounded chain between two walls" on_screen '▒ +k12 +╭┴▪╮ k12.*k23 +▒'
tmx send-keys ':set case harmonic' Enter
check "the harmonic case: two masses, the cubic spring on k1" on_screen '▒∿+┤ *│'
check "and no third shaker" sh -c "! tmux -L $SOCK capture-pane -p | grep -q ' S3'"
tmx send-keys ':set case supported' Enter

# A long test stopped: what is typed while it runs waits behind it, but
# stop goes first, ends it, and lets the rest run
tmx send-keys ':set ideal 1; speed 10; random 0.05 2048' Enter
check "a long random test is under way" wait_for "random: 0.05 N rms on 3 shakers"
tmx send-keys ':get fs' Enter
check "a statement typed meanwhile waits behind it" \
	wait_for "queued until the action under way ends: get fs"
tmx send-keys ':stop' Enter
check "stop ends the test at once" wait_for "stopped: the random test"
check "and the statement held behind it then runs" on_screen 'fs = 250 Hz'
tmx send-keys ':speed 1' Enter

tmx resize-window -x 120 -y 36
check "at 120x36 the chain is drawn whole" on_screen '│m1├(╱╲)+╱?┤m2├(╱╲)+╱?┤m3│'
check "the status line reads whole" on_screen 'no test yet: random LEVEL SECONDS is the first'
tmx resize-window -x 80 -y 24
check "back at 80x24 (the readouts cut at the width)" on_screen 'a3 [+-][0-9.]*…$'
check "the masses drawn again" on_screen '│m1├.*┤m3│ +│ m3 '
check "with the scopes" on_screen '[─▼]{2} F[123] ±'

quit_gives_terminal_back
finish
