# tests/tui/wait.sh - a wait never traps anyone: the status line shows
# what it holds back and for how long, Esc or a first Ctrl-C cancels it
# and says what was dropped (which then never runs, and what is typed next
# runs at once), a second Ctrl-C quits, and q quits in the middle of a wait
# with the terminal given back as it was.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

bench_trap --new free
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':wait 300; record; hang 1' Enter
check "the status line shows the wait's time and what it holds back" \
	on_screen "wait (29[0-9]|300)\.[0-9] s, then 2 queued: record; hang 1 \(Esc cancels\)"
check "  and the time counts down" on_screen "wait 29[0-8]\.[0-9] s, then 2 queued"
tmx send-keys Escape
check "Esc cancels it and says what was dropped" \
	wait_for "cancelled 2 queued statements, not run: record; hang 1 (and the wait)"
check "  the status line holds nothing now" wait_gone "(Esc cancels)"
tmx send-keys ':readings' Enter
check "  what is typed next runs at once, and the record never ran" wait_for "no readings yet"
check "  nor the hang" on_screen "load 0\.00 kg"

# A wait alone holds the next line typed: that is shown, and cancelled too.
tmx send-keys ':wait 300' Enter
check "a wait alone says it holds what is typed next" \
	wait_for "what you type now runs after it (Esc cancels)"
tmx send-keys C-c
check "a first Ctrl-C cancels the wait, as Esc does" \
	on_screen "cancelled: the wait \((29[0-9]|300)\.[0-9] s to go\); what you type now runs at once"
check "  and says a second one quits" on_screen "Ctrl-C ?$|again quits"
check "  and the bench carries on" sh -c "[ ! -s $T/status ]"
tmx send-keys ':hang 1' Enter
check "  the next line runs at once" on_screen "load 1\.00 kg"
tmx send-keys ':wait 300; record' Enter
check "queued again" wait_for "1 queued: record"
tmx send-keys C-c
check "Ctrl-C cancels the queue" wait_for "cancelled 1 queued statement, not run: record"
tmx send-keys C-c
check "Ctrl-C again quits" wait_for "EXITED"
check "  with status 130 (SIGINT)" grep -qx 130 "$T/status"
check "  the terminal modes as they were" sh -c "diff -q $T/stty-before.txt $T/stty.txt >/dev/null"
check "  and the session autosaved, without the cancelled record" \
	sh -c "grep -q '^log .* hang 1\$' $AUTOSAVE && ! grep -q '^log .* record' $AUTOSAVE"

bench_trap --new free
check "a bench for q" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':release 15; wait 300; record' Enter
check "a wait under way" wait_for "1 queued: record"
tmx send-keys q
check "q quits in the middle of a wait" wait_for "EXITED"
check "  with status 0" grep -qx 0 "$T/status"
check "  the terminal modes as they were" sh -c "diff -q $T/stty-before.txt $T/stty.txt >/dev/null"
check "  the alternate screen left" [ "$(tmx display-message -p '#{alternate_on}')" = 0 ]
finish
