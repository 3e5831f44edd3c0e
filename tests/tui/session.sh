# tests/tui/session.sh - opening or recovering a session on the screen:
# a handed-in file whose log would save over a file is refused and writes
# nothing; a day-long session shows its replay's progress, and Ctrl-C or
# SIGTERM stops it at once with the terminal given back and nothing lost.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# bench_trap ARGS: bench ARGS in a shell that outlives a Ctrl-C (which goes
# to the whole foreground group) to report the status and terminal modes.
bench_trap() {
	rm -f "$T/status" "$T/sh.pid" "$T/stty.txt"
	start "sh -c 'trap : INT; echo \$\$ >$T/sh.pid; stty -a >$T/stty-before.txt; env $BT_ENV $BENCHTOP $*; echo \$? >$T/status.new; mv $T/status.new $T/status; stty -a >$T/stty.txt; echo EXITED; sleep 30'"
}

printf 'benchtop-session 1.0\nlab free\nseed 1\ntime 2.000\nlog 0.000 set M 0.5\nlog 1.000 save %s\n' \
	"$T/pwned" >"$T/evil.bts"
bench_trap open "$T/evil.bts"
check "open refuses a log with a save in it" wait_for "EXITED"
check "with status 1" grep -qx 1 "$T/status"
check "and writes nothing" [ ! -e "$T/pwned" ]
mkdir -p "$XDG_DATA_HOME/benchtop"
cp "$T/evil.bts" "$AUTOSAVE"
bench_trap --recover free
# The reason is longer than the message rows: it opens the messages pane.
check "--recover does not take it up, saying why" wait_for "unreadable autosave"
tmx send-keys q
check "a new session starts" wait_for "controls (:set NAME VALUE)"
check "and nothing is written by its log" [ ! -e "$T/pwned" ]
tmx send-keys q
check "q quits" wait_for "EXITED"
check "the refused autosave is kept aside, not lost" \
	sh -c "grep -l 'save $T/pwned' '$XDG_DATA_HOME'/benchtop/autosave-free-*.bts >/dev/null"

# A day on the forced bench with the motor at 1500 rev/min: the longest
# replay there is, tens of seconds.
printf 'benchtop-session 1.0\nlab forced\nseed 1\ntime 86400.000\nlog 0.000 set oil vitrea\nlog 0.000 start\nlog 0.000 set speed 1500\n' \
	>"$T/day.bts"
for how in C-c TERM; do
	bench_trap open "$T/day.bts"
	check "a day's replay shows its progress ($how)" on_screen "replaying the session: t = [0-9]+ of 86400 s"
	check "and goes on" on_screen "replaying the session: t = [1-9][0-9]{2,} of 86400 s"
	if [ $how = C-c ]; then
		tmx send-keys C-c
		want=130
	else
		kill -TERM "$(bench_pid)"
		want=143
	fi
	check "$how stops it at once" wait_for "EXITED" 3
	check "with status $want" grep -qx $want "$T/status"
	check "saying where it stopped" on_screen "the replay was stopped by a signal"
	check "the terminal modes are as they were" sh -c "diff -q $T/stty-before.txt $T/stty.txt >/dev/null"
done
# Recovering the same, stopped: the autosave stays where it is, untouched.
rm -f "$XDG_DATA_HOME"/benchtop/autosave-forced*
cp "$T/day.bts" "$XDG_DATA_HOME/benchtop/autosave-forced.bts"
bench_trap --recover forced
check "a day's autosave replays with progress" on_screen "replaying the session: t = [0-9]+ of 86400 s"
tmx send-keys C-c
check "Ctrl-C stops it" wait_for "EXITED" 3
check "with status 130" grep -qx 130 "$T/status"
check "the autosave is as it was" cmp -s "$T/day.bts" "$XDG_DATA_HOME/benchtop/autosave-forced.bts"
check "and nothing was set aside" sh -c "! ls '$XDG_DATA_HOME'/benchtop/autosave-forced-* 2>/dev/null"
finish
