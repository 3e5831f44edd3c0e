# tests/tui/bench.sh - the free bench on the screen at 80x24: what it
# shows, the command line, a refused value, a release drawing the trace, a
# reading, and the lab sheet pane.
. "$(dirname "$0")/lib.sh"

bench --new free
check "the title names the bench" wait_for "free: Free vibration"
check "the title shows the clock and the run state" wait_for "running"
check "the controls list the parameters" sh -c "tmux -L $SOCK capture-pane -p | grep -q 'K  *2000 N/m'"
check "the drum trace has its area" wait_for "drum trace"
check "the hint line shows the keys" wait_for "? sheet"
check "the readouts are shown with units" wait_for "drum 50.0 mm/s"

tmx send-keys ':set M 0.4' Enter
check ":set M 0.4 shows M = 0.4 in the controls" \
	sh -c "n=50; while [ \$n -gt 0 ]; do tmux -L $SOCK capture-pane -p | grep -q 'M  *0.4 kg' && exit 0; sleep 0.1; n=\$((n-1)); done; exit 1"
check "and the command's output on the message line" wait_for "M = 0.4 kg"

tmx send-keys ':set K 99999' Enter
check ":set K 99999 says the range" wait_for "K must be from 200 to 20000"
check "and K is unchanged" sh -c "tmux -L $SOCK capture-pane -p | grep -q 'K  *2000 N/m'"

# The trace: once released, the paper readout grows and the trace area
# changes; the tip readout moves.
tmx send-keys ':release 15' Enter
check "release says what it did" wait_for "released the bar end from +15.0 mm"
check "the stylus starts writing" wait_for "stylus writing"
# two looks 1.2 s apart on the bench's clock, however slow the machine
sim_wait 0.6
s1=$(screen)
sim_wait 1.2
s2=$(screen)
trace1=$(echo "$s1" | sed -n 13,18p)
trace2=$(echo "$s2" | sed -n 13,18p)
paper1=$(echo "$s1" | sed -n 's/.*paper  *\([0-9]*\) mm.*/\1/p')
paper2=$(echo "$s2" | sed -n 's/.*paper  *\([0-9]*\) mm.*/\1/p')
tip1=$(echo "$s1" | sed -n 's/.*tip  *\([-+][0-9.]*\) mm.*/\1/p')
tip2=$(echo "$s2" | sed -n 's/.*tip  *\([-+][0-9.]*\) mm.*/\1/p')
check "the trace area changes as the stylus writes" [ "$trace1" != "$trace2" ]
check "the trace has pen bands in it" sh -c "echo '$trace2' | grep -q '│'"
check "the paper readout grows ($paper1 then $paper2 mm)" [ "${paper1:-0}" -lt "${paper2:-0}" ]
check "the tip readout changes ($tip1 then $tip2 mm)" [ "$tip1" != "$tip2" ]

tmx send-keys r
check "r records: the message says reading 1" wait_for 'reading 1 "M=0.4 kg"'

tmx send-keys '?'
check "? shows the lab sheet" wait_for "PROCEDURE"
check "the sheet is a pane with its own keys" wait_for "q/Esc close"
tmx send-keys G
check "G: its end, what a class asks of it" wait_for "IN A CLASS"
tmx send-keys q
check "q closes the sheet" wait_gone "PROCEDURE"
check "and the bench is back" wait_for "controls (:set NAME VALUE)"
tmx send-keys F1
check "F1 shows the lab sheet too" wait_for "PROCEDURE"
tmx send-keys Escape
check "Esc closes it" wait_gone "PROCEDURE"

tmx send-keys a
check "a shows the analysis pane" wait_for "analysis  lines"
tmx send-keys q
check "q closes it" wait_for "controls (:set NAME VALUE)"

tmx send-keys ' '
check "Space pauses" wait_for "PAUSED"
tmx send-keys ' '
check "Space again runs on" wait_for "running"
tmx send-keys + +
check "+ speeds time up in steps (1 2 5)" wait_for "running  5x"
tmx send-keys - - - - - - - - -
check "- slows it down to 0.1x at most" wait_for "running  0.1x"
finish
