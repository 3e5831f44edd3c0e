# tests/tui/resume.sh - quitting prints where the session was saved and
# the command that takes it up again, and that command, run as printed,
# takes it up: the same file, the same state. A second benchtop on the
# same bench, which autosaves to a slot of its own, is told to open that
# file by its name, and that works too.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# printed WHAT: the text after "benchtop: WHAT " on the screen, the lines
# a long path was wrapped onto joined again.
printed() {
	tmx capture-pane -p -J | sed -n "s/^benchtop: $1 //p" | head -n 1
}

bench --new free
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':hang 2' Enter
check "a command runs" wait_for "load 2.00 kg"
tmx send-keys q
check "q quits" gone
check "quitting says where the session is saved" wait_for "benchtop: the free session is saved in"
path=$(printed "the free session is saved in")
check "  in the autosave ($path)" [ "$path" = "$AUTOSAVE" ]
check "  which holds the session" grep -q '^log .* hang 2$' "$path"
check "and prints the command that takes it up again" wait_for "benchtop: to take it up again:"
cmd=$(printed "to take it up again:")
check "  benchtop --recover free ($cmd)" [ "$cmd" = "benchtop --recover free" ]

# Run as printed, with this test's benchtop for the word benchtop.
bench "${cmd#benchtop }"
check "that command takes the session up" wait_for "recovered the autosaved session"
check "  as it was: the hanger holds 2 kg" wait_for "load 2.00 kg"

# A second benchtop on the same bench, while this one holds the slot.
start2() {
	tmx new-window -d "sh -c 'env $BT_ENV $BENCHTOP --new free; echo \$? >$T/status2.new; mv $T/status2.new $T/status2; sleep 60'"
}
start2
n=100
while [ "$n" -gt 0 ] && ! tmx capture-pane -p -t :1 | grep -q "controls (:set NAME VALUE)"; do
	sleep 0.05
	n=$((n - 1))
done
tmx send-keys -t :1 ':hang 3' Enter
n=100
while [ "$n" -gt 0 ] && ! tmx capture-pane -p -t :1 | grep -q "load 3.00 kg"; do
	sleep 0.05
	n=$((n - 1))
done
tmx send-keys -t :1 q
wait_file "$T/status2"
second=$(tmx capture-pane -p -J -t :1 | sed -n 's/^benchtop: to take it up again: //p' | head -n 1)
check "a second benchtop is told to open its own autosave by name ($second)" \
	sh -c "echo '$second' | grep -q '^benchtop open .*autosave-free-2.bts\$'"
tmx send-keys q
gone
bench "${second#benchtop }"
check "  and that command opens it" wait_for "resumed autosave-free-2.bts"
check "  as it was: the hanger holds 3 kg" wait_for "load 3.00 kg"
finish
