# tests/tui/chooser.sh - the lab chooser: every bench listed, the ones not
# built marked coming, arrows or j/k and Enter, typing a name, q.
. "$(dirname "$0")/lib.sh"

# Which benches are not built yet comes from benchtop list, not from this
# file: a test that named one would break the day it is built.
$BENCHTOP list >"$T/list.txt"
coming=$(awk -F'\t' '/ \(coming\)$/ { print $1; exit }' "$T/list.txt")
# marked_as_listed: each bench's line in the chooser says (coming) when the
# list does, and only then.
marked_as_listed() {
	screen >"$T/chooser.txt"
	while IFS='	' read -r id title; do
		line=$(grep -E "^ *(> )? *$id " "$T/chooser.txt") || return 1
		case $title in
		*' (coming)') echo "$line" | grep -qF '(coming)' || return 1 ;;
		*) echo "$line" | grep -qF '(coming)' && return 1 ;;
		esac
	done <"$T/list.txt"
	return 0
}
# keys KEY N: KEY sent N times
keys() {
	i=0
	while [ "$i" -lt "$2" ]; do
		tmx send-keys "$1"
		i=$((i + 1))
	done
}

bench
check "with no bench named, the chooser comes up" wait_for "choose a bench"
check "it lists the free bench" wait_for "free               Free vibration"
check "and the ones not built yet as coming, as benchtop list has them" marked_as_listed
check "every bench of benchtop list is there" \
	sh -c "$BENCHTOP list | cut -f1 | while read -r id; do tmux -L $SOCK capture-pane -p | grep -q \" \$id \" || exit 1; done"
if [ -n "$coming" ]; then
	pos=$(awk -F'\t' -v id="$coming" '$1 == id { print NR - 1 }' "$T/list.txt")
	keys j "$pos"
	tmx send-keys Enter
	check "Enter on a coming bench ($coming) says so and stays" wait_for "the $coming bench is coming"
	keys k "$pos"
else
	echo "note: every bench is built: no coming bench to open"
fi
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
# In a class, the chooser offers the class's benches only.
"$BENCHTOP" class init "$T/cls" --name "two benches" --benches "free gear" >/dev/null 2>&1
bench --class "$T/cls"
check "in a class the chooser names the class" wait_for "choose a bench of the class two benches"
check "  and offers its benches: free and gear" sh -c "tmux -L $SOCK capture-pane -p | grep -q '> free' &&
	tmux -L $SOCK capture-pane -p | grep -q '  gear '"
check "  and no other" sh -c "! tmux -L $SOCK capture-pane -p | grep -Eq ' (forced|servo|modal|forklift) '"
tmx send-keys q
check "q quits it" gone
finish
