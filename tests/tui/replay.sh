# tests/tui/replay.sh - a session run on the live screen replays exactly in
# a batch run: the engine thread applies every command on a tick boundary
# and the log keeps the tick, so however the wall clock went, `benchtop
# script` of the autosave run through `benchtop run` takes the same
# readings.
. "$(dirname "$0")/lib.sh"

bench --new free
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':release 12' Enter
check "a release" wait_for "stylus writing"
sim_wait 0.7
tmx send-keys r
check "a reading on the swing" wait_for "reading 1"
tmx send-keys ':set M 0.3; hang 1.5; release -9; wait 0.35; record' Enter
check "a line of statements with a wait in it" wait_for "reading 2"
tmx send-keys + + r
check "a reading at a faster time scale" wait_for "reading 3"
tmx send-keys q
check "q quits" exited 0
check "the autosave holds three readings" [ "$(grep -c '^reading ' "$AUTOSAVE")" -eq 3 ]

"$BENCHTOP" script "$AUTOSAVE" >"$T/script.txt"
check "benchtop script turns the autosave into a script" grep -q '^at .*release 12$' "$T/script.txt"
"$BENCHTOP" script "$AUTOSAVE" | "$BENCHTOP" run free -f - -e readings >"$T/replay.txt" 2>&1
check "the script runs in a batch run" grep -q 'tip_mm=' "$T/replay.txt"
sed -n 's/.*tip_mm=\([^ ]*\).*/\1/p' "$T/replay.txt" >"$T/replayed.txt"
for v in $(sed -n 's/^num tip_mm //p' "$AUTOSAVE"); do printf '%.6g\n' "$v"; done >"$T/live.txt"
check "the same number of readings ($(wc -l <"$T/live.txt") live)" \
	[ "$(wc -l <"$T/live.txt")" -eq "$(wc -l <"$T/replayed.txt")" ]
check "with the same tip readings: $(tr '\n' ' ' <"$T/live.txt")" \
	diff "$T/live.txt" "$T/replayed.txt"
check "benchtop analyze reads the autosave" sh -c "'$BENCHTOP' analyze '$AUTOSAVE' >'$T/analysis.txt'"
finish
