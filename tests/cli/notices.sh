# tests/cli/notices.sh - what happens during a wait is said in line mode
# and in a run, when it happens and before what comes after the wait: the
# forced bench's voltmeter bending, the gear bench's fuse blowing and its
# trim ending, each once; and every line of a servo sweep, which the bench
# says point by point while the command that started it waits.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
cd "$T" || exit 1

bend='set speed 100; set gain 100; set range 0.01; start; wait 10; record'
fuse='start; set variac 200; wait 10; record'
trim='start; trim 900; wait 1; record'

# said FILE TEXT: TEXT is a line of FILE once, before the first reading
said() {
	awk -v want="$2" 'index($0, want) { n++; if (!seen_reading) before = 1 }
		/^reading / { seen_reading = 1 }
		END { exit !(n == 1 && before) }' "$1"
}

for how in run shell; do
	for case in bend fuse trim; do
		eval "cmds=\$$case"
		case $case in bend) lab=forced ;; *) lab=gear ;; esac
		if [ "$how" = run ]; then
			$B run "$lab" -e "$cmds" -o "$case.bts" >"$how-$case.out" 2>"$how-$case.err"
		else
			echo "$cmds" | $B shell "$lab" >"$how-$case.out" 2>"$how-$case.err"
		fi
		echo "rc $?" >>"$how-$case.err"
	done
	ok "$how: a bent voltmeter is said during the wait, once, before the reading" \
		said "$how-bend.out" "VOLTMETER DAMAGED at t="
	ok "$how:   at the time it bent (1 s over full scale, well before the wait ended)" \
		awk '/^VOLTMETER DAMAGED at t=/ { split($4, a, "="); t = a[2] + 0; ok = t > 1 && t < 9 }
			END { exit !ok }' "$how-bend.out"
	ok "$how: a blown fuse is said during the wait, once, before the reading" \
		said "$how-fuse.out" "the armature fuse has blown (over 3 A)"
	ok "$how: a trim ending is said, once, before the reading" \
		said "$how-trim.out" "trim: 900 rev/min held"
	ok "$how: each ran to the end with nothing on stderr" sh -c \
		"for c in bend fuse trim; do [ \"\$(cat $how-\$c.err)\" = 'rc 0' ] || exit 1; done"
done

# A sweep says a line a point: 40 of them, in order, then its end, and the
# last one before the record after it. (The steady rate and small sine are
# the lab sheet's.)
sweep='track const 20; inject 1 1; inject off; wait 10; sweep 0.1 50 40; record'
$B run servo -e "$sweep" -o sweep.bts >run-sweep.out 2>run-sweep.err
echo "rc $?" >>run-sweep.err
echo "$sweep" | $B shell servo >shell-sweep.out 2>shell-sweep.err
echo "rc $?" >>shell-sweep.err
for how in run shell; do
	ok "$how: a 40-point sweep says each point once, 1 to 40 in order, then that it is done" \
		awk '/^sweep point / { if ($3 != n + 1 || $5 != 40) bad = 1; n = $3 }
			/^sweep done: 40 points recorded/ { done = n == 40 && !seen_reading }
			/^reading / { seen_reading = 1 }
			END { exit !(n == 40 && done && !bad) }' "$how-sweep.out"
	ok "$how:   and ran to the end with nothing on stderr" \
		[ "$(cat "$how-sweep.err")" = "rc 0" ]
done

finish
