# tests/tui/hangup.sh - a dropped link (SIGHUP) or a kill (SIGTERM) loses
# nothing: benchtop autosaves, gives the terminal back and exits 129/143,
# and the next start offers the session back.
. "$(dirname "$0")/lib.sh"

bench --new free
check "the bench comes up" wait_for "controls (:set NAME VALUE)"
tmx send-keys ':release 15' Enter
check "a release" wait_for "released the bar end"
kill -HUP "$(bench_pid)"
check "SIGHUP ends benchtop" gone
check "with status 129" exited 129
check "the autosave is written" [ -s "$AUTOSAVE" ]
check "and its log has the release" grep -q '^log [0-9.]* release 15$' "$AUTOSAVE"

bench free
check "the next start offers to recover it" wait_for "An autosaved free session"
check "saying r recovers and n starts new" wait_for "r recover, n start new"
tmx send-keys r
check "r recovers it" wait_for "recovered the autosaved session"
check "and the trace carries on" wait_for "stylus writing"
tmx send-keys ':set M 0.2' Enter
check "the recovered bench takes commands" wait_for "M = 0.2 kg"
kill -TERM "$(bench_pid)"
check "SIGTERM ends benchtop" gone
check "with status 143" exited 143
check "the autosave has both sessions' commands" \
	sh -c "grep -q 'release 15\$' '$AUTOSAVE' && grep -q 'set M 0.2\$' '$AUTOSAVE'"

bench free
check "offered again" wait_for "An autosaved free session"
tmx send-keys n
check "n starts a new session" wait_for "new session; old autosave kept as autosave-free-"
check "the old one is set aside, not lost" \
	sh -c "ls '$XDG_DATA_HOME'/benchtop/autosave-free-*.bts >/dev/null 2>&1"
check "the new bench starts at rest" wait_for "bar at rest"
tmx send-keys ':release 5' Enter
wait_for "released the bar end" >/dev/null
tmx send-keys q
check "q leaves" gone
bench --recover free
check "--recover takes the autosave without asking" wait_for "recovered the autosaved session"
finish
