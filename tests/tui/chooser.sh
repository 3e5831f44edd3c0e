# tests/tui/chooser.sh - the lab chooser: every bench listed, the ones not
# built marked coming, arrows or j/k and Enter, typing a name, q.
. "$(dirname "$0")/lib.sh"

bench
check "with no bench named, the chooser comes up" wait_for "choose a bench"
check "it lists the free bench" wait_for "free               Free vibration"
check "and the ones not built yet as coming" sh -c "tmux -L $SOCK capture-pane -p | grep 'servo' | grep -q '(coming)'"
check "every bench of benchtop list is there" \
	sh -c "$BENCHTOP list | cut -f1 | while read -r id; do tmux -L $SOCK capture-pane -p | grep -q \" \$id \" || exit 1; done"
tmx send-keys j j j Enter
check "Enter on a coming bench says so and stays" wait_for "the servo bench is coming"
tmx send-keys k k k
check "k moves back up" sh -c "tmux -L $SOCK capture-pane -p | grep -q '> free'"
tmx send-keys Down Up Enter
check "arrows and Enter open the free bench" wait_for "controls (:set NAME VALUE)"
tmx send-keys q
check "q leaves" gone

bench
wait_for "choose a bench" >/dev/null
tmx send-keys f o r
check "typing selects by name" sh -c "tmux -L $SOCK capture-pane -p | grep -q '> forced'"
tmx send-keys BSpace BSpace BSpace BSpace f r e e Enter
check "typing the id and Enter opens it" wait_for "controls (:set NAME VALUE)"
tmx send-keys q
gone

bench
wait_for "choose a bench" >/dev/null
tmx send-keys q
check "q in the chooser quits" gone
check "with status 0" exited 0
finish
