# tests/tui/look.sh - what the screen is made of: colour only when wanted
# (NO_COLOR turns it off), UTF-8 line drawing only in a UTF-8 locale, pure
# ASCII otherwise.
. "$(dirname "$0")/lib.sh"

# colours FILE: 0 when capture-pane -e output sets a colour (tmux writes
# 39/49 for "default", which is not one).
colours() {
	grep -Eq "$(printf '\033')\[([0-9;]*;)?(3[0-8]|4[0-8]|9[0-7]|10[0-7])(;|m)" "$1"
}
# show_all: the screen with its attributes, after a release so that the
# trace, the blur and the pen marker are all on it.
show_all() {
	wait_for "controls" >/dev/null
	tmx send-keys ':hang 2; release 15' Enter
	wait_for "stylus writing" >/dev/null
	sim_wait 0.3
	tmx capture-pane -p -e >"$1"
}

bench --new free
show_all "$T/colour.txt"
check "on a colour terminal there is colour" colours "$T/colour.txt"
check "and bold for the keys, colour or not" grep -q "$(printf '\033')\[1m" "$T/colour.txt"
check "a UTF-8 locale gets line drawing" grep -q '│' "$T/colour.txt"

BT_ENV="$BT_ENV NO_COLOR=1"
bench --new free
show_all "$T/mono.txt"
check "NO_COLOR=1: no colour at all" sh -c "! grep -Eq \"\$(printf '\\033')\\[([0-9;]*;)?(3[0-8]|4[0-8]|9[0-7]|10[0-7])(;|m)\" '$T/mono.txt'"
check "but still bold for what matters" grep -q "$(printf '\033')\[1m" "$T/mono.txt"
check "and the same text" wait_for "controls (:set NAME VALUE)"

BT_ENV="$BT_ENV LANG=C LC_ALL=C"
bench --new free
show_all "$T/ascii.txt"
tmx capture-pane -p >"$T/ascii-plain.txt"
check "LC_ALL=C: the bench is drawn" grep -q "controls (:set NAME VALUE)" "$T/ascii-plain.txt"
check "in pure ASCII (no byte above 127)" sh -c "! LC_ALL=C grep -q '[^ -~]' '$T/ascii-plain.txt'"
check "with ASCII line drawing" grep -q '^--.*drum trace' "$T/ascii-plain.txt"
check "and the hanger drawn too" grep -q "spring test" "$T/ascii-plain.txt"
tmx send-keys '?'
wait_for "PROCEDURE" >/dev/null
check "the lab sheet in ASCII too" sh -c "! tmux -L $SOCK capture-pane -p | LC_ALL=C grep -q '[^ -~]'"
finish
