# tests/tui/suspend.sh - Ctrl-Z in a shell with job control: benchtop gives
# the terminal back as it was and stops, the shell says so, and fg brings the
# bench back, drawn whole, answering, its session intact (curses' own
# SIGTSTP handler does the stop: tui/screen.c leaves SIGTSTP to it). Run
# from an interactive bash, as a student's login shell runs it, since
# without job control there is no stop.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}
command -v bash >/dev/null || {
	fail "bash is not installed"
	finish
	exit
}

# state PID: its process state letter (T: stopped)
state() { ps -o stat= -p "$1" 2>/dev/null | cut -c1; }
stopped() { [ "$(state "$1")" = T ]; }
running() { st=$(state "$1") && [ -n "$st" ] && [ "$st" != T ]; }

start "env -i PATH=$PATH $BT_ENV PS1='ready\$ ' bash --norc --noprofile -i"
check "the shell is there" wait_for 'ready$'
tmx send-keys "stty -a >$T/stty-before.txt; $BENCHTOP --new free" Enter
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
pid=$(pgrep -f -n "^$BENCHTOP --new free")
tmx send-keys ':set M 0.4' Enter
check "it answers a command" wait_for "M = 0.4 kg"
tmx send-keys C-z
check "Ctrl-Z stops it" within 5 stopped "$pid"
check "the shell says so" on_screen "Stopped"
check "and the bench is gone from the screen" wait_gone "controls (:set NAME VALUE)"
tmx send-keys "stty -a >$T/stty-stopped.txt" Enter
check "the terminal's modes are as they were before benchtop" \
	within 5 sh -c "[ -s '$T/stty-stopped.txt' ] && cmp -s '$T/stty-before.txt' '$T/stty-stopped.txt'"
tmx send-keys fg Enter
check "fg brings it back" within 5 running "$pid"
check "drawn whole again" wait_for "controls (:set NAME VALUE)"
check "with what was set before" wait_for "M = 0.4 kg"
# Ctrl-L first, as a student would on a garbled terminal: under the thread
# sanitizer its report on curses' own stop handler lands on the screen.
tmx send-keys C-l
tmx send-keys ':set M 0.5' Enter
check "and it answers again" wait_for "M = 0.5 kg"
tmx send-keys q
check "q quits" within 10 sh -c "! kill -0 $pid 2>/dev/null"
check "the session was autosaved with both settings" \
	sh -c "grep -q '^log .* set M 0.4$' '$AUTOSAVE' && grep -q '^log .* set M 0.5$' '$AUTOSAVE'"
finish
