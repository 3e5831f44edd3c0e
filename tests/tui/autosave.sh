# tests/tui/autosave.sh - two benchtops on one bench and one data
# directory keep two autosaves: the second, a screen or a shell, is told
# that the bench is open elsewhere and autosaves to autosave-free-2.bts; a
# slot left by a killed benchtop is taken over; and a last autosave that
# fails gives a non-zero exit status and says so, on the screen and in the
# shell.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}
SLOT2=$XDG_DATA_HOME/benchtop/autosave-free-2.bts

# run_in NAME ARGS...: benchtop ARGS in tmux session NAME (80x24); its exit
# status goes to $T/NAME.status, the shell around it writes its pid to
# $T/NAME.sh (pid NAME finds benchtop under it).
run_in() {
	name=$1
	shift
	rm -f "$T/$name.status" "$T/$name.sh"
	tmx kill-session -t "$name" >/dev/null 2>&1
	tmux_new -s "$name" -x 80 -y 24 \
		"sh -c 'echo \$\$ >$T/$name.sh; env $BT_ENV $BENCHTOP $*; echo \$? >$T/$name.status.new; mv $T/$name.status.new $T/$name.status; sleep 60'"
	case " ${names:-} " in *" $name "*) ;; *) names="${names:-} $name" ;; esac
}
pid() {
	n=100
	while [ "$n" -gt 0 ]; do
		if [ -s "$T/$1.sh" ]; then
			p=$(pgrep -P "$(cat "$T/$1.sh")" | head -n 1)
			[ -n "$p" ] && echo "$p" && return 0
		fi
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}
# At the end the server goes, hanging up on every benchtop still there,
# which autosaves: wait for them before the directory goes.
cleanup() {
	pids=""
	for name in ${names:-}; do
		[ -s "$T/$name.sh" ] && pids="$pids $(pgrep -P "$(cat "$T/$name.sh")")"
	done
	stop_server
	for p in $pids; do
		n=200
		while alive "$p" && [ "$n" -gt 0 ]; do
			sleep 0.05
			n=$((n - 1))
		done
	done
	rm -rf "$T"
}
shows() { tmx capture-pane -p -t "$1"; }
# see NAME TEXT [SECONDS]: TEXT is on NAME's screen within SECONDS (5)
see() {
	n=$((${3:-5} * 20))
	while [ "$n" -gt 0 ]; do
		shows "$1" | grep -qF -- "$2" && return 0
		sleep 0.05
		n=$((n - 1))
	done
	shows "$1" | sed 's/^/    | /'
	return 1
}
# ended NAME STATUS: NAME's benchtop ended with STATUS within 5 s
ended() {
	wait_file "$T/$1.status" && [ "$(cat "$T/$1.status")" = "$2" ]
}

stop_server
run_in one --new free
ok "the first screen comes up" see one "controls (:set NAME VALUE)"
tmx send-keys -t one ':release 10' Enter
ok "and releases the bar" see one "released the bar end"
run_in two --new free
ok "a second screen on the bench is told, with the first one's pid" \
	see two "free is also open in benchtop pid $(pid one): autosaving to autosave-free-2.bts"
tmx send-keys -t two ':hang 2' Enter
ok "the second takes a command" see two "hanger 2.00 kg"
tmx send-keys -t two q
ok "the second quits (0)" ended two 0
tmx send-keys -t one q
ok "the first quits (0)" ended one 0
ok "the first autosave holds the first session" grep -q '^log .* release 10$' "$AUTOSAVE"
ok "and not the second's" sh -c "! grep -q 'hang 2' '$AUTOSAVE'"
ok "the second autosave holds the second session" grep -q '^log .* hang 2$' "$SLOT2"

# A shell on a terminal while a screen has the bench
run_in one --new free
ok "a screen again" see one "controls (:set NAME VALUE)"
run_in sh1 shell free
ok "the shell says where it autosaves" \
	see sh1 "free is also open in benchtop pid $(pid one): autosaving to autosave-free-2.bts"
ok "and keeps the last autosave of that slot aside" see sh1 "the last autosaved free session is kept as"
tmx send-keys -t sh1 'hang 3' Enter
ok "the shell takes a command" see sh1 "hanger 3.00 kg"
# the shell echoes the command before the autosave is on disk: wait for
# the file (a loaded CI machine saw the grep come first)
ok "and autosaves it at once to its own slot" within 5 sh -c "grep -q '^log .* hang 3\$' '$SLOT2'"
tmx send-keys -t sh1 'quit' Enter
ok "the shell quits (0)" ended sh1 0
ok "the second screen's autosave was set aside, not lost" \
	sh -c "grep -l '^log .* hang 2\$' '$XDG_DATA_HOME'/benchtop/autosave-free-2-*.bts >/dev/null"

# A benchtop killed outright (no autosave, no unlock) frees its slot: the
# next one takes slot 1, with no word of another benchtop.
tmx send-keys -t one ':set M 0.2' Enter
ok "the screen takes a command" see one "M = 0.2 kg"
kill -KILL "$(pid one)"
ok "it is killed" ended one 137
ok "its lock file stays behind" [ -f "$XDG_DATA_HOME/benchtop/autosave-free.lock" ]
run_in three --new free
ok "the next screen comes up" see three "controls (:set NAME VALUE)"
ok "with no word of another benchtop: the dead one's slot is free" \
	sh -c "! tmux -L $SOCK capture-pane -p -t three | grep -q 'also open'"
tmx send-keys -t three ':hang 4' Enter
ok "a command" see three "hanger 4.00 kg"
tmx send-keys -t three q
ok "q quits" ended three 0
ok "and the session is in the first slot's autosave" grep -q '^log .* hang 4$' "$AUTOSAVE"

# The last autosave fails: the data directory is replaced by a file while
# the screen runs (root ignores permissions, not that).
run_in four --new free
ok "a screen to break" see four "controls (:set NAME VALUE)"
tmx send-keys -t four ':hang 1' Enter
ok "a command" see four "hanger 1.00 kg"
mv "$XDG_DATA_HOME/benchtop" "$XDG_DATA_HOME/benchtop.moved"
: >"$XDG_DATA_HOME/benchtop"
tmx send-keys -t four q
ok "quitting when the last autosave fails exits 1" ended four 1
ok "and says so once the screen is gone" see four "benchtop: the session was not autosaved: cannot save"
rm -f "$XDG_DATA_HOME/benchtop"
mv "$XDG_DATA_HOME/benchtop.moved" "$XDG_DATA_HOME/benchtop"

# ... and in the shell
run_in sh2 shell free
ok "a shell to break" see sh2 "free>"
mv "$XDG_DATA_HOME/benchtop" "$XDG_DATA_HOME/benchtop.moved"
: >"$XDG_DATA_HOME/benchtop"
tmx send-keys -t sh2 'hang 1' Enter
ok "each autosave that fails is reported" see sh2 "autosave failed: cannot save"
tmx send-keys -t sh2 'quit' Enter
ok "the shell exits 1 when the last autosave fails" ended sh2 1
ok "and says the session was not kept" see sh2 "the last autosave failed"

# No data directory from the start: said at once, and the exit status is 1
BT_ENV="$BT_ENV XDG_DATA_HOME=$XDG_DATA_HOME/benchtop"
run_in sh3 shell free
ok "a shell with no data directory says so at the start" see sh3 "no autosave: cannot create directory"
tmx send-keys -t sh3 'quit' Enter
ok "and exits 1, the session not autosaved" ended sh3 1
ok "saying so" see sh3 "the session was not autosaved"
run_in five free
ok "a screen with no data directory says so" see five "no autosave: cannot create directory"
tmx send-keys -t five q
ok "and exits 1" ended five 1
ok "saying the session was not autosaved" see five "the session was not autosaved"
finish
