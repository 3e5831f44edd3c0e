# tests/tui/slowsave.sh - the screen does not wait for an autosave: while
# one of a big session (a hundred traced readings, some 19 MB) is being
# written, for as long as it takes, keys are answered, commands run and the
# clock goes on; and what the autosave promises still holds: once written,
# and at the end, the file holds the whole session.
#
# The test build's hook (BENCHTOP_TEST_SAVE_GATE, saves/autosave_writer.c)
# holds the first write half-way until the test lets it go, so "while it is
# being written" is a condition to wait for, not a time to guess; and
# BENCHTOP_TEST_AUTOSAVE_S shortens the autosave period.
. "$(dirname "$0")/lib.sh"
have_tmux && have_test_build || {
	finish
	exit
}

awk 'BEGIN { for (i = 0; i < 100; i++) print "release 15; wait 6; record" }' >"$T/big.txt"
"$BENCHTOP" run free -f "$T/big.txt" -o "$T/big.bts" >/dev/null
check "a big session to open (100 readings)" [ "$(grep -c '^reading ' "$T/big.bts")" = 100 ]
mkfifo "$T/gate"
# Should a check fail with the write still held, let it go at the end, or
# benchtop would wait on the gate for ever once hung up on.
release_gate() { [ -e "$T/gate.held" ] && (echo go >"$T/gate" &); }
trap 'release_gate; cleanup' EXIT

# t_now: the simulated time the title shows
t_now() { screen | sed -n 's/.* t \([0-9.]*\) s .*/\1/p' | head -n 1; }
# hup_taken PID: 0 once no SIGHUP is pending on PID (bit 0 of the masks)
hup_taken() {
	awk '/^(SigPnd|ShdPnd):/ { if (substr($2, length($2)) ~ /[13579bdf]/) p = 1 }
	     END { exit p }' "/proc/$1/status"
}
clock_moved() { [ "$(t_now)" != "$1" ]; }
written_whole() {
	[ "$(grep -c '^reading ' "$AUTOSAVE" 2>/dev/null)" = "$1" ] &&
		tail -n 1 "$AUTOSAVE" | grep -q '^end-of-session crc32 '
}

rm -f "$T/status"
start "sh -c 'env $BT_ENV BENCHTOP_TEST_AUTOSAVE_S=0.5 BENCHTOP_TEST_SAVE_GATE=$T/gate $TEST_BT open $T/big.bts; echo \$? >$T/status.new; mv $T/status.new $T/status; sleep 30'"
check "the session opens on the screen" wait_for "controls (:set NAME VALUE)" 20
tmx send-keys r
check "a reading is taken" wait_for "reading 101"
check "an autosave starts and is held half-way" within 10 [ -e "$T/gate.held" ]
tmx send-keys ':set M 0.4' Enter
check "while it is held, the screen answers keys and runs commands" wait_for "M = 0.4 kg"
t1=$(t_now)
check "and the clock goes on" within 5 clock_moved "$t1"
tmx send-keys ':set K 1800' Enter
check "still answering" wait_for "K = 1800 N/m"
check "the autosave is still held" [ -e "$T/gate.held" ]
echo go >"$T/gate"
check "let go, the autosave ends" within 5 [ ! -e "$T/gate.held" ]
check "and the session is written whole: 101 readings and the end line" within 10 written_whole 101
tmx send-keys q
check "q quits (0)" exited 0
check "the last autosave has what came while the first was held" \
	sh -c "grep -q '^log .* set M 0.4\$' '$AUTOSAVE' && grep -q '^log .* set K 1800\$' '$AUTOSAVE'"
check "and is whole" written_whole 101
check "and opens" sh -c "'$BENCHTOP' analyze '$AUTOSAVE' >/dev/null"

# A hang-up while an autosave is held: benchtop does not leave before the
# session is on disk whole, with what came after the held copy.
rm -f "$AUTOSAVE" "$T/status"
start "sh -c 'echo \$\$ >$T/sh.pid; env $BT_ENV BENCHTOP_TEST_AUTOSAVE_S=0.5 BENCHTOP_TEST_SAVE_GATE=$T/gate $TEST_BT --new free; echo \$? >$T/status.new; mv $T/status.new $T/status; sleep 30'"
check "a new bench" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':hang 2' Enter
check "a command" wait_for "hanger 2.00 kg"
check "its autosave is held half-way" within 10 [ -e "$T/gate.held" ]
tmx send-keys ':set M 0.6' Enter
check "another command meanwhile" wait_for "M = 0.6 kg"
bp=$(bench_pid)
kill -HUP "$bp"
# Leaving is something that must not happen, so there is no condition to
# wait for: wait for the hang-up to reach benchtop (no longer pending on
# it), then give it half a second to leave, which it would take well
# within that were it not waiting for the autosave.
check "the hang-up reaches benchtop" within 10 hup_taken "$bp"
check "hung up on, it has not left with the autosave held" \
	sh -c "sleep 0.5; [ ! -s '$T/status' ] && kill -0 $bp"
echo go >"$T/gate"
check "let go, it ends (129)" exited 129
check "with the session on disk whole, the command after the held copy too" \
	sh -c "grep -q '^log .* hang 2\$' '$AUTOSAVE' && grep -q '^log .* set M 0.6\$' '$AUTOSAVE' &&
	       tail -n 1 '$AUTOSAVE' | grep -q '^end-of-session crc32 '"
finish
