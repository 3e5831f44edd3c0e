# tests/tui/small.sh - a terminal smaller than 80x24 says so, pauses the
# clock (nothing happens on the bench while nobody can see it) and still
# takes q and Ctrl-C; back at 80x24 the clock runs on from where it
# stopped.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# title_t: the simulated time on the title row.
title_t() {
	screen | head -n 1 | sed -n 's/.* t \([0-9.]*\) s .*/\1/p'
}

bench --new free
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':release 15' Enter
check "its clock runs past 1 s" on_screen " t ([1-9]|[1-9][0-9]+)\.[0-9] s  running"
tmx resize-window -x 60 -y 20
check "at 60x20 it says what it needs" wait_for "benchtop needs 80x24; this terminal is 60x20."
check "  and that the clock is paused, and at what time" on_screen "paused at t [0-9]+\.[0-9] s"
x=$(screen | tr '\n' ' ' | sed -n 's/.*paused at t \([0-9.]*\) s.*/\1/p')
# Not a wait for something to happen but the span over which nothing may:
# a clock that ran would be 3 s on at the end of it.
sleep 3
# The pause lands where the engine had got to: up to three frames ahead of
# the one shown (engine/thread.c, AHEAD), and the step under way when it came
# may carry it a frame more: 0.2 s at 20 frames a second, and no more.
x2=$(screen | tr '\n' ' ' | sed -n 's/.*paused at t \([0-9.]*\) s.*/\1/p')
check "  the clock stays at t $x s while the terminal is small (t ${x2:-?} s after 3 s)" \
	awk -v a="$x" -v b="$x2" 'BEGIN { exit !(a != "" && b != "" && b >= a && b <= a + 0.2 + 1e-9) }'
x=$x2
tmx resize-window -x 80 -y 24
check "back at 80x24 the bench is drawn again" wait_for "controls (:set NAME VALUE)"
t=$(title_t)
check "  the clock went on from where it stopped (t $t s, paused at $x s)" \
	awk -v t="$t" -v x="$x" 'BEGIN { exit !(t != "" && t >= x && t < x + 2) }'
check "  and runs again" on_screen " t [0-9.]+ s  running"
check "  past where it stopped" sh -c "n=100; while [ \$n -gt 0 ]; do
	t=\$(tmux -L $SOCK capture-pane -p | head -n 1 | sed -n 's/.* t \([0-9.]*\) s .*/\1/p')
	awk -v t=\"\$t\" -v x=$x 'BEGIN { exit !(t >= x + 0.5) }' && exit 0
	sleep 0.05; n=\$((n - 1)); done; exit 1"

# A bench paused by the student stays paused when the terminal grows back.
tmx send-keys ' '
check "Space pauses it" wait_for "PAUSED"
tmx resize-window -x 60 -y 20
check "small again" wait_for "this terminal is 60x20."
tmx resize-window -x 80 -y 24
check "  grown back, the student's pause holds" wait_for "PAUSED"

tmx resize-window -x 60 -y 20
check "small once more" wait_for "this terminal is 60x20."
tmx send-keys q
check "q quits a terminal too small" exited 0
check "  and the session was autosaved" grep -q '^log .* release 15$' "$AUTOSAVE"

bench_trap --new free
check "a bench for Ctrl-C" wait_for "controls (:set NAME VALUE)"
tmx resize-window -x 60 -y 20
check "  small" wait_for "this terminal is 60x20."
tmx send-keys C-c
check "Ctrl-C quits a terminal too small" wait_for "EXITED"
check "  with status 130 (SIGINT)" grep -qx 130 "$T/status"
# (but for its size, which the test changed)
check "  and the terminal modes as they were" sh -c "sed 's/rows [0-9]*; columns [0-9]*;//' $T/stty-before.txt >$T/a &&
	sed 's/rows [0-9]*; columns [0-9]*;//' $T/stty.txt >$T/b && diff -q $T/a $T/b >/dev/null"
finish
