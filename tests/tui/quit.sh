# tests/tui/quit.sh - leaving the bench: q and the quit command give the
# shell its terminal back as it was (echo, canonical input) and leave an
# autosave behind, without asking anything.
. "$(dirname "$0")/lib.sh"

# run_and_report ARGS: benchtop, then the terminal modes and status it left.
run_and_report() {
	rm -f "$T/status" "$T/stty.txt"
	# trap: Ctrl-C goes to the whole foreground group; the shell must
	# outlive it to report (a caught signal is default again in benchtop).
	start "sh -c 'trap : INT; stty -a >$T/stty-before.txt; env $BT_ENV $BENCHTOP $*; echo \$? >$T/status.new; mv $T/status.new $T/status; stty -a >$T/stty.txt; echo EXITED; sleep 30'"
}

run_and_report --new free
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':release 10' Enter
check "a command runs" wait_for "released the bar end"
tmx send-keys q
check "q quits at once, the shell carries on" wait_for "EXITED"
check "with status 0" grep -qx 0 "$T/status"
check "the terminal echoes again" sh -c "grep -Eq '(^| )echo( |$)' $T/stty.txt"
check "and reads lines again (icanon)" sh -c "grep -Eq '(^| )icanon( |$)' $T/stty.txt"
check "the modes are the ones it started with" sh -c "diff -q $T/stty-before.txt $T/stty.txt >/dev/null"
check "the screen is the shell's, not the bench's" wait_gone "controls (:set NAME VALUE)" 2
check "the autosave is there after q" [ -s "$AUTOSAVE" ]
check "and holds the session's log" grep -q '^log .* release 10$' "$AUTOSAVE"

run_and_report --new free
check "the bench comes up again" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':quit' Enter
check "the quit command leaves like q" wait_for "EXITED"
check "with status 0 too" grep -qx 0 "$T/status"
check "and the terminal restored" sh -c "grep -Eq '(^| )icanon( |$)' $T/stty.txt"
check "an autosave after quit" [ -s "$AUTOSAVE" ]

run_and_report --new free
check "and once more" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':hang 1' Enter
wait_for "hanger 1.00 kg" >/dev/null
tmx send-keys C-c
check "Ctrl-C leaves too" wait_for "EXITED"
check "with status 130 (SIGINT)" grep -qx 130 "$T/status"
check "the terminal restored after it" sh -c "diff -q $T/stty-before.txt $T/stty.txt >/dev/null"
check "and the session autosaved first" grep -q '^log .* hang 1$' "$AUTOSAVE"

# Ctrl-\ (SIGQUIT) the same way, not with a core dump and the terminal
# left in curses mode
start "sh -c 'trap : QUIT; stty -a >$T/stty-before.txt; env $BT_ENV $BENCHTOP --new free; echo \$? >$T/status.new; mv $T/status.new $T/status; stty -a >$T/stty.txt; echo EXITED; sleep 30'"
check "a bench for Ctrl-\\" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':hang 2' Enter
wait_for "hanger 2.00 kg" >/dev/null
tmx send-keys 'C-\'
check "Ctrl-\\ leaves" wait_for "EXITED"
check "with status 131 (SIGQUIT)" grep -qx 131 "$T/status"
check "the terminal restored after it" sh -c "diff -q $T/stty-before.txt $T/stty.txt >/dev/null"
check "the alternate screen left" [ "$(tmx display-message -p '#{alternate_on}')" = 0 ]
check "and the session autosaved first" grep -q '^log .* hang 2$' "$AUTOSAVE"
finish
