# tests/tui/scopes.sh - every scope a bench has is drawn, across the full
# width, at 80x24 and on larger terminals: the free bench's drum and the
# forced bench's CRO; the gear bench, which has none, draws no scope. (No
# built bench has two scopes yet: how several share the room is tested on
# the layout itself, tests/unit/test_tui_scope_grid.c.)
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

# rule_cols TEXT: the width in columns of the screen line holding TEXT: a
# scope's label row, ruled across its whole width.
rule_cols() {
	l=$(screen | grep -m 1 -F -- "$1") || return 1
	printf '%s' "$l" | LC_ALL=C.UTF-8 wc -m | tr -d ' '
}

# spans TEXT COLS: 0 when the row holding TEXT is ruled across COLS columns.
spans() {
	n=20
	while [ "$n" -gt 0 ]; do
		[ "$(rule_cols "$1")" = "$2" ] && return 0
		sleep 0.05
		n=$((n - 1))
	done
	return 1
}

bench --new forced
check "forced at 80x24: the CRO is drawn" wait_for "CRO"
check "its label row ruled across all 80 columns" spans "CRO" 80
tmx resize-window -x 160 -y 50
check "at 160x50 the CRO is drawn again" wait_for "CRO: 1 s across"
check "across all 160 columns" spans "CRO" 160
tmx send-keys q
check "and quits" exited 0

bench --new free
check "free at 80x24: the drum's trace is drawn" wait_for "drum trace"
check "across all 80 columns" spans "drum trace" 80
tmx resize-window -x 132 -y 43
check "at 132x43 across all 132" spans "drum trace" 132
tmx send-keys q
check "and quits" exited 0

bench --new gear
check "gear at 80x24: the bench is drawn" wait_for "tachometer"
check "with no scope: no row is ruled across the screen" \
	sh -c "! tmux -L $SOCK capture-pane -p | grep -q '^──────────'"
tmx send-keys q
check "and quits" exited 0
finish
