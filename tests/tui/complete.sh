# tests/tui/complete.sh - Tab on an empty command line shows every command
# and action of the bench, none cut off with an ellipsis: on the message
# rows when they fit (as everything every bench offers does at 80x24), in
# a pane when they do not.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# all_shown LAB: every name `benchtop commands LAB` lists is a word on the
# screen (aliases aside: Tab offers each command once, by its name).
all_shown() {
	"$BENCHTOP" commands "$1" | awk -F '\t' '$3 !~ /^the same as / { print $1 }' >"$T/names"
	[ -s "$T/names" ] || return 1
	screen | tr -s ' ' '\n' >"$T/words"
	missing=$(grep -vxF -f "$T/words" "$T/names")
	[ -z "$missing" ] || { echo "    missing: $missing" | tr '\n' ' '; echo; return 1; }
}

for lab in free forced gear; do
	bench --new "$lab"
	check "the $lab bench comes up" wait_for "a analyse"
	tmx send-keys ':' Tab
	check "  Tab on an empty line lists the commands" wait_for "analyze  answer  at  "
	check "  every name from benchtop commands $lab is on the screen" all_shown "$lab"
	# (the title row, line 1, is cut to leave room for the clock)
	check "  and none is cut with an ellipsis" sh -c "! tmux -L $SOCK capture-pane -p | tail -n +2 | grep -q '…'"
	tmx send-keys Escape
done

# The most a bench offers, help's topics on gear (every parameter, command
# and action, and sheet), still fits the message rows at 80x24.
bench --new gear
check "the gear bench again" wait_for "a analyse"
tmx send-keys ':help ' Tab
check "help's topics are listed" wait_for "sheet  "
# (waited for: "sheet  " can be on the screen before the rest of the
# list is drawn, on a loaded machine)
check "  every parameter, command and action, and sheet" within 10 sh -c "
	for w in variac ambient ideal J set speed wait replace trim unlock sheet; do
		tmux -L $SOCK capture-pane -p | tail -n +19 | tr -s ' ' '\n' | grep -qx \$w || exit 1
	done"
check "  none cut with an ellipsis" sh -c "! tmux -L $SOCK capture-pane -p | tail -n +2 | grep -q '…'"
tmx send-keys 'sheet' Enter
check "and the line is still there to finish and run" wait_for "output  lines 1-"
finish
