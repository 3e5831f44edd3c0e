# tests/tui/resize.sh - a terminal smaller than 80x24 gets a notice and
# nothing else; grown again, the bench is drawn whole; bigger, it uses the
# room.
. "$(dirname "$0")/lib.sh"

bench --new free
check "the bench comes up at 80x24" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':release 15' Enter
wait_for "stylus writing" >/dev/null
tmx resize-window -x 60 -y 20
check "at 60x20 a notice says what it needs" wait_for "benchtop needs 80x24; this terminal is 60x20"
check "and nothing but the notice is on the screen" \
	sh -c "! tmux -L $SOCK capture-pane -p | grep '[^ ]' | grep -qv -e 'benchtop needs' -e 'paused at t'"
tmx resize-window -x 79 -y 30
check "one column short is still too small" wait_for "this terminal is 79x30"
tmx resize-window -x 80 -y 24
check "back at 80x24 the bench is drawn again" wait_for "controls (:set NAME VALUE)"
check "the notice is gone" wait_gone "benchtop needs"
check "with its trace" wait_for "drum trace"
check "and its hints" wait_for "q quit"
tmx resize-window -x 120 -y 40
check "at 120x40 it fills the width" wait_for "log decrement, damping ratio"
check "the trace uses the width (3 mm a column)" wait_for "3 mm/col"
check "and the hints have room for all the keys" wait_for "^L redraw"
tmx send-keys C-l
check "Ctrl-L redraws" wait_for "controls"
tmx send-keys q
check "it still quits" gone
finish
