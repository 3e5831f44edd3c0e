# tests/tui/idle.sh - a paused bench goes quiet (its threads stop waking,
# so that a class server full of idle benches spends nothing on them), and
# wakes at once for what a user does: a key, a command, a resize, a signal.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# switches PID: the context switches so far of benchtop's threads in PID:
# the screen's (the first) and those it names bt-... (engine/thread.h), not
# a sanitizer's own
switches() {
	for task in /proc/"$1"/task/*; do
		[ "${task##*/}" = "$1" ] || case $(cat "$task/comm" 2>/dev/null) in bt-*) ;; *) continue ;; esac
		cat "$task/status" 2>/dev/null
	done | awk '/^(non)?voluntary_ctxt_switches/ { n += $2 } END { print n + 0 }'
}

# quiet PID: 0 once PID's threads, all of them, woke at most twice in half
# a second (the screen looks at its keyboard once a second); within 10 s.
# A screen drawing 20 frames a second and an engine ticking 100 times a
# second never get there.
quiet() {
	n=20
	while [ "$n" -gt 0 ]; do
		a=$(switches "$1")
		sleep 0.5
		b=$(switches "$1")
		[ $((b - a)) -le 2 ] && return 0
		n=$((n - 1))
	done
	echo "    still $((b - a)) wake-ups in 0.5 s"
	return 1
}

# busy PID: more than 10 wake-ups in some half second, within 5 s: the
# screen's 10 frames and the engine's two or three wakes, each making four
# frames (engine/thread.c). On a loaded machine the first half second after
# Space can fall short: the engine's first ticks wait for a processor.
busy() {
	n=10
	while [ "$n" -gt 0 ]; do
		a=$(switches "$1")
		sleep 0.5
		[ $(($(switches "$1") - a)) -gt 10 ] && return 0
		n=$((n - 1))
	done
	return 1
}

bench --new free
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
pid=$(bench_pid)
tmx send-keys ' '
check "Space pauses it" wait_for "PAUSED"
check "paused, benchtop goes quiet" quiet "$pid"
tmx send-keys ':set M 0.4' Enter
check "and still answers a command at once" wait_for "M = 0.4 kg"
check "quiet again after it" quiet "$pid"
tmx resize-window -x 120 -y 40
check "a resize wakes it: the bench is drawn at 120x40, the room used" \
	wait_for "log decrement, damping ratio"
check "quiet again" quiet "$pid"
tmx send-keys ' '
check "Space runs the clock again" on_screen ' t [0-9.]+ s  running'
check "and running, it is not quiet (the clock and the screen tick)" busy "$pid"
tmx send-keys ' '
check "paused once more" wait_for "PAUSED"
check "and quiet" quiet "$pid"
kill -TERM "$pid"
check "a signal ends it from the quiet" exited 143
check "autosaved first" grep -q '^log .* set M 0.4$' "$AUTOSAVE"
finish
