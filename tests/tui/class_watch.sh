# tests/tui/class_watch.sh - benchtop class watch in tmux at 80x24: the
# table comes up, a student appears as the status file of a real benchtop
# run lands, sorting by another column and inverting reorder the rows, a
# smaller terminal gets the notice and a larger one the table again, and q
# gives the terminal back as it was.
. "$(dirname "$0")/lib.sh"
have_tmux || finish
C=$T/cls
"$BENCHTOP" class init "$C" --name watch-test >/dev/null 2>&1
now=$(date +%s)
w() { # LOGIN READINGS
	printf 'benchtop-live 1\nlogin %s\nbench gear\npid 1\nhost elsewhere\nstarted %s\nactive %s\nseen %s\nreadings %s\nanswers 0\nsubmitted 0\nstate running\n' \
		"$1" "$now" "$now" "$now" "$2" >"$C/live/$1.0000.live"
}
w anna 9
w bert 1
w carl 5
bench_stty class watch "$C"
check "the table comes up with its heading" wait_for "LOGIN^"
check "and its footer of keys" wait_for "q quit  < > sort by LOGIN"
order() { screen | awk '$1 ~ /^(anna|bert|carl)\*?$/ { sub(/\*$/, "", $1); printf "%s ", $1 }'; }
order_is() { [ "$(order)" = "$1" ]; }
check "sorted by login: anna bert carl ($(order))" within 5 order_is "anna bert carl "
env HOME="$HOME" XDG_DATA_HOME="$XDG_DATA_HOME" "$BENCHTOP" --class "$C" run free -e "record" >/dev/null 2>&1
me=$(id -un)
check "a benchtop run in the class appears within a refresh" on_screen "^$me +free +gone +1 " 5
tmx send-keys '>' '>' '>'
check "> three times sorts by READINGS" wait_for "READINGS^"
check "fewest readings first: bert carl anna ($(order))" within 5 order_is "bert carl anna "
tmx send-keys i
check "i inverts: anna carl bert ($(order))" within 5 order_is "anna carl bert "
tmx resize-window -x 60 -y 20
check "at 60x20 the notice says what it needs" wait_for "this terminal is 60x20"
tmx resize-window -x 100 -y 30
check "at 100x30 the table is back" wait_for "READINGSv"
check "with its footer on the last row" sh -c "tmux -L $SOCK capture-pane -p | sed -n 30p | grep -q 'q quit'"
tmx resize-window -x 80 -y 24
check "at 80x24 again the footer is on row 24" \
	within 5 sh -c "tmux -L $SOCK capture-pane -p | sed -n 24p | grep -q 'q quit'"
tmx send-keys q
check "q quits" wait_for "EXITED"
check "with status 0" grep -qx 0 "$T/status"
# (but for its size, which the test changed, and tmux may leave as the
# last but one)
check "the terminal modes are as they were" sh -c "sed 's/rows [0-9]*; columns [0-9]*;//' $T/stty-before.txt >$T/a &&
	sed 's/rows [0-9]*; columns [0-9]*;//' $T/stty.txt >$T/b && diff -q $T/a $T/b >/dev/null"
check "and the screen is the shell's again" wait_gone "q quit" 2
finish
