# tests/tui/clock.sh - the clock commands typed on the screen are held to
# a script's rules: each line tests/cli/clock.sh refuses in a script is
# refused here in the words `benchtop run` uses, leaves the clock as it was
# and drops the rest of its line; what a script takes, the screen does.
. "$(dirname "$0")/lib.sh"
have_tmux || { finish; exit; }

# script_says INPUT: the message `benchtop run` stops INPUT with.
script_says() {
	"$BENCHTOP" run free -e "$1" 2>&1 >/dev/null | sed 's/^-e:1: //'
}

bench --new free
check "the bench runs at 1x" on_screen "running +1x"

# refused INPUT [SCRIPT]: INPUT typed on the screen shows the message that
# SCRIPT (INPUT when not given) stops a script with - the first 60
# characters, all that is sure to fit the line - and the clock is unchanged.
refused() {
	want=$(script_says "${2:-$1}" | cut -c 1-60)
	tmx send-keys ":$1; record" Enter
	check "':$1' is refused as a script refuses it: $want" wait_for "$want"
	check "  and the clock is as it was (running, 1x)" on_screen "running +1x"
}

refused "speed 50"
refused "speed 0.05"
refused "speed fast"
refused "speed"
refused "pause now"
refused "resume 1"
refused "wait soon"
# The screen's clock is past 0 by now, as the script's is after wait 0.5.
refused "wait 86400" "wait 0.5; wait 86400"
tmx send-keys ":readings" Enter
check "and no record after a refusal ran: no readings yet" wait_for "no readings yet"

# What a script takes, the screen takes and acts on.
tmx send-keys ":speed 2.5" Enter
check ":speed 2.5 sets the time scale" on_screen "running +2.5x"
check "and says so" wait_for "time scale 2.5x"
tmx send-keys ":pause" Enter
check ":pause stops the clock" on_screen "PAUSED +2.5x"
tmx send-keys ":resume" Enter
check ":resume starts it again" on_screen "running +2.5x"
tmx send-keys ":speed 10" Enter
check ":speed 10, the top of the range, is taken" on_screen "running +10x"
finish
