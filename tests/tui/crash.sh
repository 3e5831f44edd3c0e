# tests/tui/crash.sh - a crash on the engine thread (a bug in a model, in
# GSL, in an analysis) still gives the terminal back: the alternate screen
# left, the cursor shown, echo and canonical input on again, and benchtop
# dies of the fault it had. The fault is a real one, an invalid write or a
# division by zero, made by the test build's hook (BENCHTOP_TEST_FAULT,
# engine/thread.c), which the benchtop that is run or installed lacks.
. "$(dirname "$0")/lib.sh"
have_tmux && have_test_build || {
	finish
	exit
}

# crash_at FAULT: the test build on a new free bench, faulting as FAULT
# says, in a shell that keeps the terminal's modes before and after.
crash_at() {
	rm -f "$T/status" "$T/stty.txt" "$T/stty-before.txt"
	start "sh -c 'stty -a >$T/stty-before.txt; env $BT_ENV BENCHTOP_TEST_FAULT=$1 $TEST_BT --new free; echo \$? >$T/status.new; mv $T/status.new $T/status; stty -a >$T/stty.txt; echo EXITED; sleep 30'"
}

# pane FORMAT: a tmux format of the pane, e.g. #{alternate_on}
pane() { tmx display-message -p "$1"; }

for fault in segv fpe stack; do
	case $fault in segv | stack) sig=11 ;; fpe) sig=8 ;; esac
	crash_at "$fault@1.5"
	check "$fault: the bench comes up" wait_for "controls (:set NAME VALUE)"
	check "$fault: on the alternate screen, the cursor hidden" \
		[ "$(pane '#{alternate_on}/#{cursor_flag}')" = 1/0 ]
	check "$fault: the engine thread faults and benchtop dies of it" wait_for "EXITED" 10
	check "$fault: killed by the signal (status $((128 + sig)))" grep -qx $((128 + sig)) "$T/status"
	check "$fault: the alternate screen is left" [ "$(pane '#{alternate_on}')" = 0 ]
	check "$fault: the cursor is shown" [ "$(pane '#{cursor_flag}')" = 1 ]
	check "$fault: the terminal echoes again" sh -c "grep -Eq '(^| )echo( |$)' $T/stty.txt"
	check "$fault: and reads lines again (icanon)" sh -c "grep -Eq '(^| )icanon( |$)' $T/stty.txt"
	check "$fault: the modes are the ones it started with" \
		sh -c "diff -q $T/stty-before.txt $T/stty.txt >/dev/null"
done

# The benchtop that is run and installed has no such hook: the variable
# does nothing to it, and its name is not even in the program.
check "benchtop itself does not know BENCHTOP_TEST_FAULT" \
	sh -c "! grep -qa BENCHTOP_TEST_FAULT '$BENCHTOP'"
check "while the test build does" grep -qa BENCHTOP_TEST_FAULT "$TEST_BT"
rm -f "$T/status"
start "sh -c 'env $BT_ENV BENCHTOP_TEST_FAULT=segv@0 $BENCHTOP --new free; echo \$? >$T/status.new; mv $T/status.new $T/status; sleep 30'"
check "benchtop with BENCHTOP_TEST_FAULT set comes up" wait_for "controls (:set NAME VALUE)"
check "and runs on past the time it names" on_screen ' t ([1-9]|[0-9]{2,})\.[0-9] s ' 10
tmx send-keys q
check "q quits it as ever (0)" exited 0
finish
