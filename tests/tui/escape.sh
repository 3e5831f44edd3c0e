# tests/tui/escape.sh - labels from a session file and control characters
# typed on the command line are shown escaped on the screen (the output
# pane, the analysis pane, the message line): CSI as UTF-8 followed by 2J
# shows as <U+009B>2J and does not clear the screen, a lone 0x9b as \x9b, a
# right-to-left override as <U+202E>, a typed BEL as ^G on the command line
# (and refused by number), and accents stay; on a terminal that is not
# UTF-8 the accent shows as <U+00E9>.
. "$(dirname "$0")/lib.sh"
have_tmux || {
	finish
	exit
}

printf 'hang 1; record; hang 2; record; hang 3; record; hang 0\n' >"$T/lab.txt"
printf 'release 15; wait 6.5; record "A\302\2332Jclear"\n' >>"$T/lab.txt"
printf 'set M 0.4; release 15; wait 6.5; record "B\233x\342\200\256z caf\303\251"\n' >>"$T/lab.txt"
"$BENCHTOP" run free -f "$T/lab.txt" -o "$T/lab.bts" >/dev/null

bench open "$T/lab.bts"
check "the session opens" wait_for "resumed lab.bts"
tmx send-keys ':readings' Enter
check "the readings pane shows CSI 2J as <U+009B>2J" wait_for "A<U+009B>2Jclear"
check "a lone 0x9b as \\x9b, U+202E as <U+202E>, the accent as it is" \
	wait_for "$(printf 'B\\x9bx<U+202E>z caf\303\251')"
check "no right-to-left override reached the terminal" \
	sh -c "! tmux -L $SOCK capture-pane -p | grep -q '$(printf '\342\200\256')'"
check "the screen was not cleared: the pane's footer is there" wait_for "lines 1-"
tmx send-keys q
check "the pane closes" wait_gone "lines 1-"
tmx send-keys a
check "the analysis pane shows the label escaped" wait_for 'A<U+009B>2Jclear'
check "with the analysis around it" wait_for "Spring test: K = "
tmx send-keys q
# A control character typed with Ctrl-V on the command line
tmx send-keys ':record "bell' C-v C-g '"'
check "the command line shows a typed BEL as ^G" wait_for ':record "bell^G"'
tmx send-keys Enter
check "the message line refuses it by number, raw nothing" \
	wait_for 'a control character (0x07) in a command: commands are printable text'
tmx send-keys q
check "q quits" exited 0

# A terminal that is not UTF-8: everything past ASCII is shown by number
BT_ENV="$BT_ENV LC_ALL=C"
bench open "$T/lab.bts"
check "the session opens in the C locale" wait_for "resumed lab.bts"
tmx send-keys ':readings' Enter
check "the accent shows as <U+00E9> on an ASCII terminal" wait_for 'caf<U+00E9>'
tmx send-keys q q
check "q quits" exited 0
finish
