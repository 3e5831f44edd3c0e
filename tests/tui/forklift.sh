# tests/tui/forklift.sh - the forklift bench on the screen at 80x24: the
# truck side-on (tyres, body, the pin, the mast with its gauge and the load
# at the tip); bump 0.8 plays the record back, the mast moving (the drawing
# differs between two captures, with its exaggeration stated) and the
# gauge's trace written on the scope; simulate puts the model's trace over
# the record's; a fit shows its progress on the status line while the
# screen goes on drawing and taking keys, and fit stop ends it at once with
# the best values set; a resize; and q giving the terminal back.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# The drawing: the rows of the truck (2-14), left of the controls.
truck() { screen | sed -n '2,14p' | LC_ALL=C.UTF-8 sed 's/^\(.\{33\}\).*/\1/'; }
moved_from() { c=$(truck) && [ -n "$c" ] && [ "$c" != "$1" ]; }
# The gauge's scope, rows 18-19, its first 36 columns: a trace written.
gauge_trace() { screen | sed -n '18,19p' | LC_ALL=C.UTF-8 sed 's/^\(.\{36\}\).*/\1/' | grep -q '[│╷╵]'; }
# ... and the model's pen over it
model_over() { screen | sed -n '18,19p' | LC_ALL=C.UTF-8 sed 's/^\(.\{36\}\).*/\1/' | grep -q '[+┼]'; }
status() { screen | sed -n '21p'; }
changed_from() { s=$(status) && [ "$s" != "$1" ]; }

bench_stty --new forklift

check "the title names the forklift bench" wait_for "forklift: Fork-lift mast"
check "the tyres on the ground" on_screen '^ +O +O +│'
check "the body with the pin B at its front" on_screen '═+o +│'
check "the mast with the gauge at h4" on_screen '│\* gauge'
check "the load on the forks at the tip" on_screen '\[▒+\]'
check "no motion scale at rest" sh -c "! tmux -L $SOCK capture-pane -p | grep -q 'motion x'"
check "the status: no record yet" wait_for "no record yet: bump 0.8 knocks the mast"
check "the scopes are labelled" on_screen '── gauge MPa, 1st s .*── log10 S, fit slices'

still=$(truck)
tmx send-keys ':bump 0.8' Enter
check "bump 0.8: the record is being taken" wait_for "recording the knock:"
check "the drawing states its exaggeration" on_screen '^motion x [0-9]+ '
check "the truck moves" within 10 moved_from "$still"
first=$(truck)
check "and goes on moving: the drawing differs between two captures" within 10 moved_from "$first"
check "the gauge's trace is written" within 10 gauge_trace
check "the gauge reads the stress" on_screen 'gauge +[+-][0-9]+\.[0-9]{2} MPa'
check "the record ends after 5 s, and says so" wait_for "record 1: 2501 samples over 5 s" 20

tmx send-keys ':simulate' Enter
check "simulate: the model's S on the status line" on_screen 'rigid model: S [0-9.]+, q [0-9.]+' 10
check "the scope names the model's pen" on_screen 'gauge MPa, 1st s │  model \+'
check "and the model's trace is over the record's" within 5 model_over
S0=$(status | sed -n 's/.*rigid model: S \([0-9.e+]*\),.*/\1/p')

# A long fit: its progress moves on the status line while the screen draws
# and takes keys, and fit stop ends it at once, the best values set
tmx send-keys ':fit 30' Enter
check "fit 30: its progress on the status line" on_screen '^ fit: start [0-9]+ of 31, iteration [0-9]+, S ' 10
p1=$(status)
check "and it moves" within 10 changed_from "$p1"
tmx send-keys ':'
check "a key is taken while it runs: the command line opens" on_screen '^ *:' 5
tmx send-keys 'fit stop' Enter
check "fit stop ends it at once, keeping the best" wait_for "fit stopped at start" 10
check "the fit's end is told, stopped" wait_for "stopped (rigid)" 10
tmx send-keys q
check "the best values are set: k3 is no longer the start's" \
	on_screen '│ k3 +[0-9.e+]+ N/m' 5
check "not 4.47e+06" sh -c "! tmux -L $SOCK capture-pane -p | grep -q '│ k3 *4.47e+06'"
lower_S() {
	s=$(status | sed -n 's/.*rigid model: S \([0-9.e+]*\),.*/\1/p')
	[ -n "$s" ] && awk -v a="$s" -v b="$S0" 'BEGIN { exit !(a < b) }'
}
check "and the bench is free again: the status shows the best's S, below the start's" \
	within 10 lower_S

tmx resize-window -x 120 -y 36
check "at 120x36 the truck is drawn whole" on_screen '│\* gauge'
check "with the tyres" on_screen '^ +O +O +'
tmx resize-window -x 80 -y 24
check "back at 80x24 the truck is drawn again" on_screen '│\* gauge'
check "with the scopes" on_screen '── gauge MPa, 1st s'

quit_gives_terminal_back
finish
