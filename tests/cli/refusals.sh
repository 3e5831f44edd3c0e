# tests/cli/refusals.sh - every refusal of a value names what was typed and
# what is taken. The parameters are walked from each bench's own `params`
# table: for each, a value past each end of its range (or a word that is
# none of its choices), and the message must hold the value typed, the
# parameter, and both ends (or every choice). The actions' arguments and
# the clock's are tried past each end of the ranges their benches' physics
# references and benchtop(1) give.
. "$(dirname "$0")/lib.sh"
cd "$T" || exit 1
B=$BENCHTOP

# refusal LAB COMMAND: the message of COMMAND's refusal in a run (the
# source and line taken off), or "ACCEPTED" when it was not refused.
refusal() {
	if "$B" run "$1" -e "$2" >/dev/null 2>err.txt; then
		echo ACCEPTED
	else
		sed -n 's/^-e:1: //p' err.txt
	fi
}
# names LAB COMMAND WORD...: COMMAND is refused with a message holding
# every WORD, and none of the stray " ;" of a unit left empty.
names() {
	lab=$1
	cmd=$2
	shift 2
	msg=$(refusal "$lab" "$cmd")
	miss=""
	for w in "$@"; do
		case $msg in *"$w"*) ;; *) miss="$miss '$w'" ;; esac
	done
	case $msg in *" ;"* | *" ,"* | ACCEPTED | "") miss="$miss (the message: '$msg')" ;; esac
	if [ -z "$miss" ]; then
		pass "$lab: '$cmd' is refused naming it: $msg"
	else
		fail "$lab: '$cmd': '$msg' does not name$miss"
	fi
}

for lab in free forced gear; do
	"$B" run "$lab" -e params >"params-$lab.txt" || fail "$lab: params"
	n=0
	# name value unit range help...: the header line is skipped
	while read -r name value unit range help; do
		n=$((n + 1))
		case $range in
		*..*)
			lo=${range%..*}
			hi=${range#*..}
			below=$(awk -v x="$lo" 'BEGIN { printf "%g", x - 1 }')
			above=$(awk -v x="$hi" 'BEGIN { printf "%g", x + 1 }')
			names "$lab" "set $name $below" "$name" "$below" "$lo" "$hi"
			names "$lab" "set $name $above" "$name" "$above" "$lo" "$hi"
			names "$lab" "set $name lots" "$name" "lots" "$lo" "$hi"
			;;
		0\|1)
			names "$lab" "set $name 2" "$name" "2" "0" "1"
			names "$lab" "set $name -1" "$name" "-1" "0" "1"
			;;
		*\|*)
			# every choice named, as "a, b, c"
			names "$lab" "set $name lots" "$name" "lots" $(echo "$range" | tr '|' ' ')
			;;
		*) fail "$lab: $name: a range params does not show: '$range'" ;;
		esac
	done <<EOF2
$(sed 1d "params-$lab.txt")
EOF2
	ok "$lab: params lists parameters to try" [ "$n" -gt 5 ]
done

# labs/free.md: the pull-down is anything but zero up to 6 % of L either way;
# the hanger takes up to 5 kg.
lim=$(awk 'BEGIN { printf "%.0f", 0.06 * 0.75 * 1000 }')
names free "release 100" "release" "100" "-$lim" "$lim"
names free "release -100" "release" "-100" "-$lim" "$lim"
names free "release 0" "release" "0" "-$lim" "$lim"
names free "release x" "release" "'x'" "-$lim" "$lim"
lim=$(awk 'BEGIN { printf "%.0f", 0.06 * 1.5 * 1000 }')
names free "set L 1.5; release 100" "release" "100" "-$lim" "$lim"
names free "hang 6" "hang" "6" "0" "5"
names free "hang -1" "hang" "-1" "0" "5"
names free "hang x" "hang" "'x'" "0" "5"
# labs/gear.md: masses of 1 to 4 kg, the protractor 0 to 30 degrees, trim 200
# to 2200 rev/min.
names gear "lock 5" "5" "1" "4" "kg"
names gear "lock 0" "0" "1" "4" "kg"
names gear "lock x" "lock" "'x'" "1" "4"
names gear "lock 2 31" "31" "0" "30" "degrees"
names gear "lock 2 -1" "-1" "0" "30" "degrees"
names gear "trim 100" "trim" "100" "200" "2200"
names gear "trim 3000" "trim" "3000" "200" "2200"
# labs/forced.md: the amplifier's gains and the voltmeter's ranges.
names forced "set gain 5" "gain" "5" "1, 10 or 100"
names forced "set range 5" "range" "5" "0.003" "10"
names forced "strobe maybe" "strobe" "maybe" "on" "off"
# benchtop(1): a day of simulated time, the time scale 0.1 to 10.
names free "wait -1" "wait" "-1" "0" "86400"
names free "wait 100000" "wait" "100000" "0" "86400"
names free "wait soon" "wait" "soon" "0" "86400"
names free "wait 5; at 2" "at" "2" "5.000" "86400"
names free "at 100000" "t=100000 s" "0.000" "86400"
names free "wait 2; wait 86400" "t=86402 s" "2.000" "86400"
names free "at soon" "at" "soon" "0.000" "86400"
names free "speed 100" "speed" "100" "0.1" "10"
names free "seed -1" "seed" "-1" "0" "9223372036854775807"
finish
