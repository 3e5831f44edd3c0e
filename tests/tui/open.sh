# tests/tui/open.sh - `benchtop open FILE` resumes a saved session on the
# screen, autosaves it from then on, and keeps an unrelated autosave; `save`
# on the command line writes a file through the engine.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

"$BENCHTOP" run free -e 'release 10; wait 1.5; record first' -o "$T/saved.bts" >/dev/null
# an autosave of some other session, which must not be lost
"$BENCHTOP" run free -e 'hang 2; record' -o "$T/other.bts" >/dev/null
mkdir -p "$XDG_DATA_HOME/benchtop"
cp "$T/other.bts" "$AUTOSAVE"

bench open "$T/saved.bts"
check "open resumes the file, keeping the other autosave aside" \
	wait_for "resumed saved.bts; old autosave kept as autosave-free-"
check "the other autosave is still on disk" \
	sh -c "grep -l 'hang 2' '$XDG_DATA_HOME'/benchtop/autosave-free-*.bts >/dev/null"
tmx send-keys ":save $T/copy.bts" Enter
check "save on the command line writes the file" wait_for "saved $T/copy.bts"
check "the saved copy has the first reading" grep -q '^reading 1 1.500 "first"' "$T/copy.bts"
tmx send-keys r
check "a second reading" wait_for "reading 2"
tmx send-keys q
check "q quits" exited 0
check "the autosave is the resumed session" grep -q '^reading 1 1.500 "first"' "$AUTOSAVE"
check "with the new reading" grep -q '^reading 2 ' "$AUTOSAVE"
finish
