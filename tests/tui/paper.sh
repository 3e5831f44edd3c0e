# tests/tui/paper.sh - the paper view at 80x24 (tui/paper.h): opened on a
# recorded free trace it shows the whole paper, zooms to 1 mm a column and
# finer, has a millimetre rule and the base line, and reads x under the
# cursor; the cycles are marked where the free bench's peaks hook is built
# (checked only when `benchtop run ... -e peaks` lists peaks: the hook
# comes on another branch of issue 9). In ASCII it draws nothing else.
# On the forced bench's CRO, a mark and the cursor read dx and 1/dx, as a
# scope's two cursors; the gear bench, with no scope, says so.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

cd "$T" || exit 1
"$BENCHTOP" run free -e "release 10; wait 8; record" -o lab.bts >run.out 2>&1
ok "a free session with a 300 mm trace" grep -q "trace of 300 mm kept" run.out

# paper_on LOCALE: the session opened in LOCALE, the paper view open on
# its reading.
paper_on() {
	BT_ENV="HOME=$HOME XDG_DATA_HOME=$XDG_DATA_HOME TERM=screen LANG=$1 LC_ALL=$1" bench open "$T/lab.bts"
	check "the session opens ($1)" wait_for "controls (:set NAME VALUE)" 10
	tmx send-keys p
	check "p opens the paper view on the recorded trace" wait_for 'drum trace of reading 1 "M=0 kg"'
}

paper_on C.UTF-8
check "on the whole paper: 300 mm in 72 columns" wait_for "4.17 mm a column"
check "with the rule's labels every 50 mm" on_screen '^ x mm +0 +50 +100 +150 +200 +250'
check "and the base line labelled 0" on_screen '^ +0 -'
tmux -L "$SOCK" send-keys + +
check "two zooms: 1 mm a column" wait_for ": 1 mm a column"
check "a millimetre rule: a tick a column, a longer one at 5, a label at 10" \
	on_screen "\\|''''\\+''''\\|''''\\+''''\\|"
check "labelled every 10 mm" on_screen '^ x mm +[0-9]+0 +[0-9]+0 +[0-9]+0 +[0-9]+0'
tmx send-keys g
check "g: the cursor on the paper's first millimetre, read at its middle" \
	wait_for "cursor x 0.5 mm  y "
tmx send-keys l l l
check "three columns on: x 3.5 mm" wait_for "cursor x 3.5 mm  y "
tmx send-keys +
check "finer than 1 mm a column" wait_for ": 0.5 mm a column"
tmx send-keys y y
check "y zooms about the trace under the cursor" on_screen 'a column, 0\.[0-9]+ mm a half-row'
# after a pull-down the first extreme is the lone trough of the swing
# back (cycle 0, labs/free_peaks.h); the next is cycle 1's peak
tmx send-keys 0 g n
check "n: the cursor on the first extreme, cycle 0's trough" on_screen 'cycle 0 trough [-+][0-9]'
tmx send-keys n
check "n again: cycle 1's peak" on_screen 'cycle 1 peak [-+][0-9]'
tmx send-keys N
check "N: back to cycle 0's trough" on_screen 'cycle 0 trough [-+][0-9]'
tmx send-keys q
check "q closes it, back to the bench" wait_for "p paper"

# ASCII: the same view with nothing outside ASCII on the screen.
paper_on C
tmx send-keys + +
check "in ASCII, 1 mm a column" wait_for ": 1 mm a column"
check "the same rule" on_screen "\\|''''\\+''''\\|''''\\+''''\\|"
check "and nothing but ASCII on the screen" sh -c "! tmux -L $SOCK capture-pane -p | LC_ALL=C grep -q '[^ -~]'"
# plot_cycles: the numbers on the plot (rows 2-19 past the margin): the
# trace's glyphs have no digit, so they are the cycles' numbers. The first
# 80 mm of paper at 1 mm a column hold cycles 0 to 8 (a cycle 8.7 mm long).
plot_cycles() {
	screen | sed -n '2,19p' | cut -c9- | grep -oE '[0-9]+' | sort -n | uniq | tr '\n' ' '
}
cycles=$(plot_cycles)
check "the cycles are numbered on the paper, 1 to 7 among them (${cycles:-none})" \
	sh -c "for c in 1 2 3 4 5 6 7; do echo ' $cycles' | grep -q \" \$c \" || exit 1; done"
tmx send-keys Escape
check "Esc closes it" wait_for "p paper"
tmx send-keys q

# The CRO: a mark on the trace, the cursor ten columns on, dx is ten
# columns of the title's scale.
BT_ENV="HOME=$HOME XDG_DATA_HOME=$XDG_DATA_HOME TERM=screen LANG=C.UTF-8 LC_ALL=" bench --new forced
check "the forced bench is on the screen" wait_for "[  OFF]rev/min" 10
tmx send-keys ':set gain 10; set speed 700; start' Enter
check "started near resonance, the CRO rescales to the signal" wait_gone "CRO, -0.005..+0.005 V" 10
tmx send-keys p
check "p opens the CRO live, running" wait_for "CRO, live: "
tmx send-keys Space
check "Space pauses the clock, to hold the trace" wait_for "paused: Space runs the clock again"
# The sweep is written from the left: paused before it reached the 12th
# column, run a moment more (Space twice) until it has.
tmx send-keys g l l l l l l l l l l l
# the eleven moves taken (the cursor at the 12th column) before the loop
# asks whether the trace is under it
step=$(screen | sed -n '1s/.*live, paused: \([0-9.e-]*\) s a column.*/\1/p')
cursor_past() {
	x=$(screen | sed -n 's/.*cursor x \([0-9.]*\) s .*/\1/p')
	awk -v x="$x" -v s="$step" 'BEGIN { exit !(x != "" && s != "" && x > 11 * s) }'
}
check "the cursor at the 12th column" within 10 cursor_past
n=20
while [ "$n" -gt 0 ] && ! on_screen 'cursor x [0-9.]+ s  y ' 1; do
	# each toggle waits for the message it gives, which replaces the
	# other's: a loaded machine must not leave the clock running
	tmx send-keys Space
	wait_for "running" 10
	tmx send-keys Space
	wait_for "paused: Space runs the clock again" 10
	n=$((n - 1))
done
check "the title says the live trace is paused" wait_for "CRO, live, paused: "
check "the trace reaches the cursor, with the clock paused" \
	sh -c "tmux -L $SOCK capture-pane -p | grep -q 'CRO, live, paused: ' &&
		tmux -L $SOCK capture-pane -p | grep -Eq 'cursor x [0-9.]+ s  y '"
tmx send-keys h h h h h h h h h h m
check "m marks the cursor" wait_for "marked: the readout gives dx"
step=$(screen | sed -n '1s/.*live, paused: \([0-9.e-]*\) s a column.*/\1/p')
tmx send-keys l l l l l l l l l l
want=$(awk -v s="$step" 'BEGIN { printf "dx %+.3f s", 10 * s }')
check "ten columns on, the readout says $want from the mark" wait_for "$want"
check "with 1/dx in Hz" on_screen "$(echo "$want" | sed 's/+/[+]/')  dy [-+][0-9.]+ V  1/dx [0-9.]+ Hz"
tmx send-keys q q
check "q closes the view, and q quits" exited 0

BT_ENV="HOME=$HOME XDG_DATA_HOME=$XDG_DATA_HOME TERM=screen LANG=C.UTF-8 LC_ALL=" bench --new gear
check "the gear bench is on the screen" wait_for "p paper" 10
tmx send-keys p
check "p on a bench with no scope says so" wait_for "this bench has no scope to read"
tmx send-keys q
finish
