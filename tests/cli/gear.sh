# tests/cli/gear.sh - the gear-train bench from the command line: the man
# page's whole procedure (motor alone, then 1 to 4 kg locked into the loop,
# each at 800 to 1800 rev/min), its analysis against the lab sheet, replay,
# and what the technician refuses.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
MAN=$(cd "$(dirname "$0")/../.." && pwd)/man/benchtop.1
cd "$T"

# The script of EXAMPLES in man/benchtop.1, word for word.
cat >procedure.txt <<'X'
# Gear train efficiency: the motor alone, then the loop closed with
# 1, 2, 3 and 4 kg locked into C2, each at 800 to 1800 rev/min.
# trim turns the variac until the tachometer holds the speed (the
# script waits for it); record reads the tachometer and the wattmeter.
# 1. Motor alone, C1 open: the wattmeter reads W1, the motor's loss.
start
trim 800; record
trim 900; record
trim 1000; record
trim 1100; record
trim 1200; record
trim 1300; record
trim 1400; record
trim 1500; record
trim 1600; record
trim 1700; record
trim 1800; record
# 2. Stop, turn the variac to 0 (the zero-start interlock) and let
# the shaft stop; then close C1, lock 1 kg in and warm the oil up for
# 45 minutes at 1800 rev/min before reading W2 = L_M + L_g.
stop; set variac 0; wait 25
couple; lock 1; start; trim 1800; wait 2700
trim 800; record
trim 900; record
trim 1000; record
trim 1100; record
trim 1200; record
trim 1300; record
trim 1400; record
trim 1500; record
trim 1600; record
trim 1700; record
trim 1800; record
# 3. The same with 2, 3 and 4 kg: unbolt C2, lock the next mass.
stop; set variac 0; wait 25
unlock; lock 2; start
trim 800; record
trim 900; record
trim 1000; record
trim 1100; record
trim 1200; record
trim 1300; record
trim 1400; record
trim 1500; record
trim 1600; record
trim 1700; record
trim 1800; record
stop; set variac 0; wait 25
unlock; lock 3; start
trim 800; record
trim 900; record
trim 1000; record
trim 1100; record
trim 1200; record
trim 1300; record
trim 1400; record
trim 1500; record
trim 1600; record
trim 1700; record
trim 1800; record
stop; set variac 0; wait 25
unlock; lock 4; start
trim 800; record
trim 900; record
trim 1000; record
trim 1100; record
trim 1200; record
trim 1300; record
trim 1400; record
trim 1500; record
trim 1600; record
trim 1700; record
trim 1800; record
stop
X
if [ -f "$MAN" ]; then
	man_example procedure.txt "$MAN" >man-procedure.txt
	ok "the script is the man page's example" cmp -s procedure.txt man-procedure.txt
	ok "the man page runs it as this test does" \
		grep -q '^\$ benchtop run gear -f procedure.txt -o gear.bts$' "$MAN"
	ok "the man page analyses it as this test does" \
		grep -q '^\$ benchtop analyze gear.bts$' "$MAN"
fi

# The procedure, as the man page runs it.
$B run gear -f procedure.txt -o gear.bts >run.out 2>run.err; rc=$?
ok "the procedure runs (0) and says nothing on stderr" eval '[ $rc -eq 0 ] && [ ! -s run.err ]'
ok "the procedure takes 55 readings" [ "$(grep -c '^reading ' gear.bts)" -eq 55 ]
ok "every reading has a speed and a wattmeter reading" eval \
	'[ "$(grep -c "^num speed_rpm " gear.bts)" -eq 55 ] && [ "$(grep -c "^num watts " gear.bts)" -eq 55 ]'
# reading i (from 1) was trimmed to 800 + 100 ((i - 1) mod 11)
ok "trim puts every recorded speed within 5 rev/min of its target" awk '
	$1 == "num" && $2 == "speed_rpm" {
		t = 800 + 100 * (n % 11); n++
		d = $3 - t; if (d < 0) d = -d
		if (d > 5) { print "reading " n ": " $3 " rev/min for " t; bad = 1 }
	}
	END { exit bad || n != 55 }' gear.bts
ok "11 readings with the motor alone, then 11 at each of 1, 2, 3 and 4 kg" awk '
	$1 == "num" && $2 == "mass" { m[n++] = $3 }
	END {
		if (n != 55) exit 1
		for (i = 0; i < 55; i++) if (m[i] != int(i / 11)) exit 1
	}' gear.bts
ok "the wattmeter is never pegged" sh -c "! grep -q 'pegged' run.out"
# every trim says how it ended, after its own line and before the reading
# (and the warm-up's trim, with no reading after it)
ok "each of the 56 trims ends with 'trim: N rev/min held (variac V)'" awk '
	/^trimming the variac for / { want = $5; open = 1; next }
	/^trim: [0-9]+ rev\/min held \(variac [0-9.]+ V\)$/ {
		if (!open || $2 != want) exit 1
		open = 0; held++; next
	}
	/^reading / && open { exit 1 }
	END { exit open || held != 56 }' run.out

# The analysis: tables, two graphs and the JSON contract. An analysis
# that fails fails here, and every check after it with it: nothing is
# skipped.
$B analyze gear.bts >an.txt 2>an.err; rc=$?
ok "analyze exits 0 and says nothing on stderr" eval '[ $rc -eq 0 ] && [ ! -s an.err ]'
ok "analyze prints the tables and both graphs" eval '
	grep -q "^Motor alone" an.txt && grep -q "^4 kg on the rod" an.txt &&
	grep -q "^Graph 1: gear loss" an.txt && grep -q "^Graph 2: efficiency" an.txt'
$B analyze gear.bts --json >an.json; rc=$?
ok "analyze --json exits 0" [ $rc -eq 0 ]
if command -v python3 >/dev/null; then
	ok "analyze --json: the contract's keys, 11 motor points, 4 torques of 11" python3 -c "
import json
d = json.load(open('an.json'))
assert d['lab'] == 'gear' and d['readings'] == 55, d['readings']
assert len(d['motor']) == 11, len(d['motor'])
for m in d['motor']:
    assert m['speed_rpm'] is not None and m['watts'] is not None, m
assert [t['mass'] for t in d['torques']] == [1, 2, 3, 4]
for t in d['torques']:
    for k in ('mass', 'angle_deg', 'torque', 'points'):
        assert k in t and t[k] is not None, k
    assert len(t['points']) == 11, len(t['points'])
    for p in t['points']:
        for k in ('speed_rpm', 'watts_total', 'watts_motor', 'gear_loss',
                  'power_out', 'efficiency'):
            assert k in p and p[k] is not None, (k, p)
"
	ok "efficiency rises with torque at 800 and at 1800 rev/min" python3 -c "
import json
d = json.load(open('an.json'))
for end in (0, -1):
    e = [t['points'][end]['efficiency'] for t in d['torques']]
    assert all(0 < a < b < 1 for a, b in zip(e, e[1:])), e
"
else
	json_keys() {
		grep -q '^{"lab":"gear",' an.json &&
			[ "$(grep -o '"motor":\[[^]]*\]' an.json | grep -o '{"speed_rpm":[-0-9.e+]*,[^}]*"watts":[-0-9.e+]*' | wc -l)" -eq 11 ] &&
			[ "$(grep -o '{"mass":[0-9]*,"angle_deg":[^,]*,"torque":[^,]*,"points":' an.json | wc -l)" -eq 4 ] &&
			[ "$(grep -o '{"speed_rpm":[-0-9.e+]*,[^}]*"watts_total":[-0-9.e+]*,"watts_motor":[-0-9.e+]*,"gear_loss":[-0-9.e+]*,"power_out":[-0-9.e+]*,[^}]*"efficiency":[-0-9.e+]*' an.json | wc -l)" -eq 44 ]
	}
	ok "analyze --json: the contract's keys, 11 motor points, 4 torques of 11" json_keys
	# one JSON value a line: a "mass" starts a torque's run, and its
	# points come sorted by speed, 800 first and 1800 last
	rising() {
		tr ',' '\n' <an.json | awk '
			/"mass":/ { r++ }
			/^"efficiency":/ { sub(/^"efficiency":/, ""); e[r, ++k[r]] = $0 + 0 }
			END {
				if (r != 4) exit 1
				for (i = 2; i <= 4; i++)
					if (!(e[i, 1] > e[i - 1, 1]) || !(e[i, k[i]] > e[i - 1, k[i - 1]])) exit 1
			}'
	}
	ok "efficiency rises with torque at 800 and at 1800 rev/min" rising
fi

# The session replays exactly.
$B script gear.bts | $B run gear -f - -o again.bts >/dev/null 2>&1; rc=$?
ok "script | run -f - replays the session (0)" [ $rc -eq 0 ]
ok "the replay gives the same session file" cmp -s gear.bts again.bts
$B analyze again.bts >an2.txt 2>/dev/null
ok "the replay gives the same analysis" eval '[ -s an.txt ] && cmp -s an.txt an2.txt'

# The shell says so too, as the trim ends; and a trim that cannot reach
# its speed says why.
printf 'start\ntrim 900\nset kphi 2\ntrim 1800\n' | $B shell gear >shell.out 2>shell.err
ok "the shell prints 'trim: 900 rev/min held (variac V)'" \
	grep -q '^trim: 900 rev/min held (variac [0-9.]* V)$' shell.out
ok "and why a trim to 1800 with kphi 2 gave up" grep -q '^trim gave up: at the variac' shell.out

# What the technician refuses: exit 1 and a message saying why.
refused() { # description, commands, what stderr must say
	$B run gear -o refused.bts -e "$2" >/dev/null 2>refused.err
	rc=$? want=$3
	ok "$1 is refused (1): $3" eval '[ $rc -eq 1 ] && grep -q -- "$want" refused.err'
}
refused "lock 5" "lock 5" "1, 2, 3 and 4 kg"
refused "set variac 300" "set variac 300" "0 to 250"
refused "start with the variac at 100 V" "set variac 100; start" "interlock"
ok "the refused start leaves the motor stopped" sh -c "! grep -q '^log [0-9.]* start' refused.bts"
refused "couple while running" "start; trim 1000; couple" "stop the motor"
ok "the refused couple is not logged" sh -c "! grep -q '^log [0-9.]* couple' refused.bts"
refused "couple while the shaft runs down" "start; trim 1000; stop; couple" "wait for the shaft to stop"
finish
