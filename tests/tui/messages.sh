# tests/tui/messages.sh - no message is cut at the screen's edge: one
# longer than the line wraps onto the rows above it, one longer than that
# opens the message history with it at the bottom, and m opens the
# history of what the line has said, each with its time. What happens
# during a wait is said on the line as it happens: the forced bench's
# voltmeter bending, the gear bench's fuse blowing.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

bench --new free
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
# A reading's answer of about 150 columns: its label ends in a word of its
# own, which a line cut at 80 columns would not show.
label="a label long enough that the reading's answer runs well past the eighty columns of the line TAILWORD"
tmx send-keys ":record $label" Enter
check "a long message is shown whole: its last word is on the screen" wait_for "TAILWORD"
check "  wrapped: its start is there too" wait_for "reading 1 \"a label long enough"
check "  and no ellipsis cuts it" sh -c "! tmux -L $SOCK capture-pane -p | grep -q 'eighty.*…'"

tmx send-keys ':get K' Enter
check "a short message takes the line back" wait_for "K = 2000 N/m"
check "  the long one is gone from it" wait_gone "TAILWORD"

# About 600 columns: more than the rows a message may take.
long="$label $label $label $label $label ENDWORD"
tmx send-keys ":record $long" Enter
check "a message too long to wrap opens the message history" wait_for "messages  lines"
check "  with all of it, to its last word" wait_for "ENDWORD"
tmx send-keys q
check "q closes it" wait_for "controls (:set NAME VALUE)"
check "  and the line says where the message went" wait_for "the last in the history (m)"

tmx send-keys ':get a' Enter
wait_for "a = 0.5 m" >/dev/null
tmx send-keys ':get b; get M' Enter
wait_for "b = 0.6 m; M = 0 kg" >/dev/null
tmx send-keys m
check "m opens the history of messages" wait_for "messages  lines"
check "  it has the first message" on_screen "t= +[0-9.]+ s  reading 1 \"a label long enough"
check "  and the later ones, one a line" sh -c "tmux -L $SOCK capture-pane -p | grep -q 'K = 2000 N/m' &&
	tmux -L $SOCK capture-pane -p | grep -q 'a = 0.5 m' &&
	tmux -L $SOCK capture-pane -p | grep -q 'b = 0.6 m' &&
	tmux -L $SOCK capture-pane -p | grep -q 'M = 0 kg'"
tmx send-keys Escape
check "Esc closes it" wait_for "controls (:set NAME VALUE)"
tmx send-keys '~'
check "~ (tmux's key) opens it too" wait_for "messages  lines"
tmx send-keys m
check "and m closes it" wait_for "controls (:set NAME VALUE)"

# During a wait: the voltmeter bends (the forced sheet's first step before
# issue 9) and the screen says so when it happens, with the time.
bench --new forced
check "the forced bench comes up" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':set speed 100; set gain 100; set range 0.01; start; wait 60; record' Enter
check "a bent voltmeter is said during the wait, as it happens" wait_for "VOLTMETER DAMAGED at t=" 15
check "  while the wait still holds the record" wait_for "1 queued: record"

bench --new gear
check "the gear bench comes up" wait_for "motor off, C1 open"
tmx send-keys ':start; set variac 200; wait 60; record' Enter
check "a fuse blowing is said during the wait" wait_for "the armature fuse has blown" 15
check "  while the wait still holds the record" wait_for "1 queued: record"

# A session whose pointer bent is opened again: the replay does not say
# the bend again, as news, on the screen that takes it up.
"$BENCHTOP" run forced -e 'set speed 100; set gain 100; set range 0.01; start; wait 5' \
	-o "$T/bent.bts" >/dev/null 2>&1
bench open "$T/bent.bts"
check "a session with a bent meter opens" wait_for "resumed bent.bts"
tmx send-keys ':get range' Enter
check "  and runs a command" wait_for "range = 0.01 V"
tmx send-keys m
check "  its history" wait_for "messages  lines"
check "  has no bend in it: that was said when it happened" \
	sh -c "! tmux -L $SOCK capture-pane -p | grep -q 'VOLTMETER DAMAGED at'"
finish
