# tests/tui/lib.sh - helpers for the screen tests: benchtop in a detached
# tmux of its own (a private -L socket, no config), keys sent with
# send-keys, the screen read back with capture-pane, and polling for what
# should appear instead of fixed sleeps. The tmux server goes at exit, even
# when a test fails.
# Sourced by the scripts here; the runner does not run it on its own.
. "$(dirname "$0")/../cli/lib.sh"
SOCK=bt$$
# tmux's socket in the test's own directory: tests run side by side (make
# test runs several at once, other checkouts run theirs) never share a
# server, and none is left behind in /tmp.
export TMUX_TMPDIR="$T"
# Killing the server hangs up on benchtop, which autosaves as it goes: wait
# for it before the data directory is removed under it (10 s: a loaded
# machine and a sanitizer build are slow, and the wait costs nothing
# when it has gone).
cleanup() {
	[ -s "$T/sh.pid" ] && p=$(pgrep -P "$(cat "$T/sh.pid")" | head -n 1)
	stop_server
	n=200
	while [ -n "${p:-}" ] && alive "$p" && [ "$n" -gt 0 ]; do
		sleep 0.05
		n=$((n - 1))
	done
	rm -rf "$T"
}
trap cleanup EXIT
BT_ENV="HOME=$HOME XDG_DATA_HOME=$XDG_DATA_HOME TERM=screen LANG=C.UTF-8 LC_ALL="
AUTOSAVE=$XDG_DATA_HOME/benchtop/autosave-free.bts

tmx() { tmux -L "$SOCK" -f /dev/null "$@"; }

# have_tmux: 0 when tmux is installed; a FAIL line when it is not.
have_tmux() {
	command -v tmux >/dev/null && return 0
	fail "tmux is not installed (make deps installs it)"
	return 1
}

# have_test_build: sets TEST_BT to the test build (BUILD/benchtop-test,
# with the hooks the tests drive), or fails the test for want of it.
have_test_build() {
	TEST_BT=${BENCHTOP_TEST:-$(dirname "$BENCHTOP")/build/benchtop-test}
	[ -x "$TEST_BT" ] && return 0
	fail "no test build at $TEST_BT (make builds it with make test)"
	return 1
}

# alive PID: 0 while PID runs (a zombie waiting to be reaped has ended).
alive() {
	st=$(ps -o stat= -p "$1" 2>/dev/null) && case $st in Z*) return 1 ;; esac
}

# stop_server: ends this test's tmux server, if there is one, and returns
# once it has gone. kill-server returns before the server has ended, and a
# client that comes meanwhile reaches the dying server and is told "server
# exited unexpectedly" (one start in 16 on a busy machine): so wait on its
# pid, not for a while.
stop_server() {
	sp=$(tmx display-message -p '#{pid}' 2>/dev/null)
	tmx kill-server >/dev/null 2>&1
	[ -n "$sp" ] || return 0
	n=200
	while alive "$sp" && [ "$n" -gt 0 ]; do
		sleep 0.05
		n=$((n - 1))
	done
}

# tmux_new ARGS...: tmux new-session -d ARGS. Should tmux fail (a loaded
# machine), it is tried again, TMUX_TRIES times in all, and then the test
# fails saying what tmux said.
TMUX_TRIES=${TMUX_TRIES:-10}
tmux_new() {
	i=1
	until err=$(tmx new-session -d "$@" 2>&1); do
		if [ "$i" -ge "$TMUX_TRIES" ]; then
			fail "tmux would not start a session in $TMUX_TRIES tries: ${err:-no message}"
			return 1
		fi
		i=$((i + 1))
		sleep 0.2
	done
}

# start COMMAND: runs COMMAND in a new 80x24 session, the only one, on a
# server of its own.
start() {
	stop_server
	tmux_new -x 80 -y 24 "$1"
}

# bench [ARGS]: benchtop ARGS on the screen, in the test's own data
# directory. The shell around it writes its status to $T/status when it
# ends (tmux itself is not relied on for that), so bench_pid and exited
# work: through a file of its own and a rename, so that a test which sees
# $T/status never reads it empty, between the shell's creating it and its
# writing the number.
bench() {
	rm -f "$T/status" "$T/sh.pid"
	start "sh -c 'echo \$\$ >$T/sh.pid; env $BT_ENV $BENCHTOP $*; echo \$? >$T/status.new; mv $T/status.new $T/status; sleep 60'"
}

# bench_stty [ARGS]: bench ARGS, in a shell that also keeps the terminal's
# modes from before ($T/stty-before.txt) and after ($T/stty.txt) and says
# EXITED at the end, for quit_gives_terminal_back.
bench_stty() {
	rm -f "$T/status" "$T/sh.pid"
	start "sh -c 'echo \$\$ >$T/sh.pid; stty -a >$T/stty-before.txt; env $BT_ENV $BENCHTOP $*; echo \$? >$T/status.new; mv $T/status.new $T/status; stty -a >$T/stty.txt; echo EXITED; sleep 30'"
}

# bench_pid: the benchtop process bench started.
bench_pid() {
	n=100
	while [ "$n" -gt 0 ]; do
		if [ -s "$T/sh.pid" ]; then
			p=$(pgrep -P "$(cat "$T/sh.pid")" | head -n 1)
			[ -n "$p" ] && echo "$p" && return 0
		fi
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}

screen() { tmx capture-pane -p; }

# within SECONDS COMMAND...: 0 once COMMAND succeeds, looking every 50 ms
within() {
	n=$(($1 * 20))
	shift
	while [ "$n" -gt 0 ]; do
		"$@" && return 0
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}
# wait_for TEXT [SECONDS]: 0 when TEXT is on the screen within SECONDS (5).
wait_for() {
	n=$((${2:-5} * 20))
	while [ "$n" -gt 0 ]; do
		screen | grep -qF -- "$1" && return 0
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}

# on_screen PATTERN [SECONDS]: 0 when an extended regex matches a line of
# the screen within SECONDS (5).
on_screen() {
	n=$((${2:-5} * 20))
	while [ "$n" -gt 0 ]; do
		screen | grep -Eq -- "$1" && return 0
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}

# wait_gone TEXT [SECONDS]
wait_gone() {
	n=$((${2:-5} * 20))
	while [ "$n" -gt 0 ]; do
		screen | grep -qF -- "$1" || return 0
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}

# wait_file PATH [SECONDS]
wait_file() {
	n=$((${2:-5} * 20))
	while [ "$n" -gt 0 ]; do
		[ -s "$1" ] && return 0
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}

# sim_t: the simulated time the title shows, in seconds.
sim_t() { screen | sed -n '1s/.* t \([0-9.]*\) s .*/\1/p'; }

# sim_past SECONDS [WAIT]: 0 once the title's simulated time is SECONDS or
# later (within WAIT seconds of the wall clock, 10).
sim_past() {
	n=$((${2:-10} * 20))
	while [ "$n" -gt 0 ]; do
		t=$(sim_t)
		[ -n "$t" ] && awk -v t="$t" -v w="$1" 'BEGIN { exit !(t >= w) }' && return 0
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}

# sim_wait SECONDS: lets the bench's clock run SECONDS on from what the
# title shows now; a wait on the simulated clock, which a busy machine
# does not shorten, not on the wall clock.
sim_wait() {
	t=$(sim_t)
	sim_past "$(awk -v t="${t:-0}" -v d="$1" 'BEGIN { print t + d }')"
}

# gone: 0 when the benchtop started by bench has ended (within 20 s: it
# autosaves first, slowly on a loaded machine under a sanitizer).
gone() {
	wait_file "$T/status" 20
}

# exited STATUS: 0 when it ended with STATUS (within 20 s).
exited() {
	gone && [ "$(cat "$T/status")" = "$1" ]
}

# check DESCRIPTION COMMAND...: PASS or FAIL, and on failure the screen.
check() {
	desc=$1
	shift
	if "$@"; then
		pass "$desc"
	else
		fail "$desc"
		screen | sed 's/^/    | /'
	fi
}

# quit_gives_terminal_back: q to a bench started by bench_stty, and the
# checks that it ended with status 0 and left the terminal as it found it.
quit_gives_terminal_back() {
	tmx send-keys q
	check "q quits" wait_for "EXITED"
	check "with status 0" grep -qx 0 "$T/status"
	check "the terminal modes are as they were" sh -c "diff -q $T/stty-before.txt $T/stty.txt >/dev/null"
	check "and the screen is the shell's again" wait_gone "controls (:set NAME VALUE)" 2
}

# bench_trap [ARGS]: bench ARGS in a shell that outlives a Ctrl-C (sent to
# the whole foreground group) to report: its status, the terminal's modes
# before ($T/stty-before.txt) and after ($T/stty.txt), and EXITED.
bench_trap() {
	rm -f "$T/status" "$T/sh.pid"
	start "sh -c 'echo \$\$ >$T/sh.pid; trap : INT; stty -a >$T/stty-before.txt; env $BT_ENV $BENCHTOP $*; echo \$? >$T/status.new; mv $T/status.new $T/status; stty -a >$T/stty.txt; echo EXITED; sleep 30'"
}
