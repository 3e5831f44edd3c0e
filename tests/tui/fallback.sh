# tests/tui/fallback.sh - where no screen can run (TERM=dumb, unset or
# unknown, or not a terminal) benchtop says why and runs the line-mode
# shell instead.
. "$(dirname "$0")/lib.sh"

printf 'get K\nquit\n' | TERM=dumb "$BENCHTOP" free >"$T/out" 2>"$T/err"
check "TERM=dumb (piped): the line-mode message" grep -q "TERM is dumb; starting line mode" "$T/err"
check "and the shell runs the commands" grep -q "K = 2000 N/m" "$T/out"

printf 'quit\n' | env -u TERM "$BENCHTOP" free >"$T/out" 2>"$T/err"
check "TERM unset: says so" grep -q "TERM is not set" "$T/err"

printf 'quit\n' | TERM=xterm-256color "$BENCHTOP" free >"$T/out" 2>"$T/err"
check "standard input not a terminal: says so" grep -q "not a terminal" "$T/err"

# On a real terminal, the terminal type decides.
start "sh -c 'env HOME=$HOME XDG_DATA_HOME=$XDG_DATA_HOME TERM=dumb $BENCHTOP free; echo EXITED; sleep 60'"
check "TERM=dumb on a terminal: the line-mode message" wait_for "TERM is dumb; starting line mode"
check "and the shell's prompt" wait_for "free>"
tmx send-keys 'get M' Enter
check "which takes commands" wait_for "M = 0 kg"
tmx send-keys 'quit' Enter
check "and quits" wait_for "EXITED"

start "sh -c 'env HOME=$HOME XDG_DATA_HOME=$XDG_DATA_HOME TERM=no-such-terminal $BENCHTOP free; echo EXITED; sleep 60'"
check "an unknown TERM: no screen either" wait_for "no terminal description for TERM=no-such-terminal"
tmx send-keys 'quit' Enter
check "the line mode instead" wait_for "EXITED"
finish
