# tests/cli/shell.sh - the line-mode shell on a real pseudo-terminal (expect):
# prompt, Tab completion, a refused value, history kept across runs, and the
# autosave that protects an interactive session.
. "$(dirname "$0")/lib.sh"
if ! command -v expect >/dev/null; then
	fail "expect is not installed (make deps installs it)"
	finish
	exit
fi
cat >"$T/shell.exp" <<EOF
set timeout 10
spawn $BENCHTOP shell free
expect "free> " { puts "\nGOT-PROMPT" }
send "rel\t 10\r"
expect "released the bar end" { puts "\nGOT-COMPLETION" }
expect "free> "
send "set K 1\r"
expect "must be from 200 to 20000" { puts "\nGOT-REFUSAL" }
expect "free> "
send "wait 2; record first\r"
expect "reading 1" { puts "\nGOT-RECORD" }
expect "free> "
send "quit\r"
expect eof
EOF
expect "$T/shell.exp" >"$T/shell.log" 2>&1
ok "the shell prompts with the bench name" grep -q GOT-PROMPT "$T/shell.log"
ok "Tab completes a command" grep -q GOT-COMPLETION "$T/shell.log"
ok "an out-of-range value is refused with its range" grep -q GOT-REFUSAL "$T/shell.log"
ok "record works interactively" grep -q GOT-RECORD "$T/shell.log"
auto=$XDG_DATA_HOME/benchtop/autosave-free.bts
ok "the interactive session was autosaved" grep -q '^log 0.000 release 10' "$auto"
ok "the autosave holds the reading" grep -q '^reading 1 2.000 "first"' "$auto"
ok "history is kept for the next run" grep -q '^set K 1$' "$XDG_DATA_HOME/benchtop/history"
# A FIFO where the history file goes: readline would block opening it, at
# the start and at the end; it is left alone instead. (On a timeout the
# expect script kills what it spawned, so nothing hangs on.)
mv "$XDG_DATA_HOME/benchtop/history" "$T/history.kept"
mkfifo "$XDG_DATA_HOME/benchtop/history"
cat >"$T/fifo.exp" <<EOF
set timeout 10
spawn $BENCHTOP shell free
expect {
	"free> " { puts "\nGOT-PROMPT" }
	timeout { exec kill -9 [exp_pid]; exit 1 }
}
send "quit\r"
expect {
	eof { puts "\nGOT-EOF" }
	timeout { exec kill -9 [exp_pid]; exit 1 }
}
EOF
expect "$T/fifo.exp" >"$T/fifo.log" 2>&1
ok "a FIFO in place of the history file does not block the start" grep -q GOT-PROMPT "$T/fifo.log"
ok "nor the end" grep -q GOT-EOF "$T/fifo.log"
ok "and is left a FIFO" [ -p "$XDG_DATA_HOME/benchtop/history" ]
# TERM=dumb: a message, then line mode
printf 'get K\nquit\n' | TERM=dumb "$BENCHTOP" free >"$T/dumb.out" 2>"$T/dumb.err"
ok "TERM=dumb says why and falls back to line mode" grep -q "line mode" "$T/dumb.err"
ok "and the line mode runs the commands" grep -q "K = 2000 N/m" "$T/dumb.out"
finish
