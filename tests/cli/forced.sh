# tests/cli/forced.sh - the forced-vibration bench from the command line:
# the man page's whole experiment (three oils, a sweep through resonance),
# its analysis checked against the rig's equations, replay, the voltmeter's
# overload and repair, and the values set refuses.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
MAN=$(cd "$(dirname "$0")/../.." && pwd)/man/benchtop.1
cd "$T"

# The script of EXAMPLES in man/benchtop.1, word for word.
cat >sweep.txt <<'X'
# Forced vibration: three dampings, motor 100 to 1500 rev/min,
# finer steps near resonance (about 700). A higher range is set
# before the speed that needs it, a lower one once the bar has
# settled, so the pointer never goes past full scale.
strobe on
# 1. No oil: a sharp resonance, hunted in 5 rev/min steps.
set oil none
set speed 100; set gain 100; set range 0.03; start; wait 12; record
set gain 10;               set speed 200; wait 12; record
set range 0.1;             set speed 300; wait 12; record
set range 0.3;             set speed 400; wait 12; record
set range 1;               set speed 500; wait 12; record
set gain 1; set range 0.3; set speed 600; wait 12; record
set range 1;               set speed 650; wait 12; record
set speed 670; wait 12; record
set speed 680; wait 12; record
set range 3;               set speed 690; wait 12; record
set speed 695; wait 12; record
set speed 700; wait 12; record
set speed 705; wait 12; record
set speed 710; wait 12; record
set speed 715; wait 12; record
set speed 720; wait 12; record
set speed 725; wait 12; record
set speed 730; wait 12; record
set speed 740; wait 12; record
set speed 750; wait 12; set range 1; record
set speed 800; wait 12; record
set speed 900; wait 12; set range 0.3; record
set speed 1000; wait 12; record
set speed 1100; wait 12; record
set speed 1200; wait 12; record
set speed 1300; wait 12; record
set speed 1400; wait 12; record
set speed 1500; wait 12; record
# 2. Tellus: change the oil with the motor stopped.
stop; set oil tellus; wait 10
set speed 100; set gain 100; set range 0.03; start; wait 12; record
set gain 10;               set speed 200; wait 12; record
set range 0.1;             set speed 300; wait 12; record
set range 0.3;             set speed 400; wait 12; record
set range 1;               set speed 500; wait 12; record
set gain 1; set range 0.3; set speed 600; wait 12; record
set range 1;               set speed 650; wait 12; record
set speed 660; wait 12; record
set speed 670; wait 12; record
set speed 680; wait 12; record
set speed 690; wait 12; record
set speed 700; wait 12; record
set speed 710; wait 12; record
set speed 720; wait 12; record
set speed 730; wait 12; record
set speed 740; wait 12; record
set speed 750; wait 12; record
set speed 760; wait 12; record
set speed 800; wait 12; record
set speed 900; wait 12; set range 0.3; record
set speed 1000; wait 12; record
set speed 1100; wait 12; record
set speed 1200; wait 12; record
set speed 1300; wait 12; record
set speed 1400; wait 12; record
set speed 1500; wait 12; record
# 3. Vitrea: heavy damping, a broad peak.
stop; set oil vitrea; wait 10
set speed 100; set gain 100; set range 0.03; start; wait 12; record
set gain 10;               set speed 200; wait 12; record
set range 0.1;             set speed 300; wait 12; record
set range 0.3;             set speed 400; wait 12; record
set range 1;               set speed 500; wait 12; record
set gain 1; set range 0.3; set speed 600; wait 12; record
set speed 650; wait 12; record
set speed 700; wait 12; record
set speed 750; wait 12; record
set speed 800; wait 12; record
set speed 900; wait 12; record
set speed 1000; wait 12; record
set speed 1100; wait 12; record
set speed 1200; wait 12; record
set speed 1300; wait 12; record
set speed 1400; wait 12; record
set speed 1500; wait 12; record
X
if [ -f "$MAN" ]; then
	man_example sweep.txt "$MAN" >man-sweep.txt
	ok "the script is the man page's example" cmp -s sweep.txt man-sweep.txt
	ok "the man page runs it as this test does" \
		grep -q '^\$ benchtop run forced -f sweep.txt -o forced.bts$' "$MAN"
fi

# The experiment, as the man page runs it. The half-power damping ratio is
# only as good as the meter it is read from: over seeds 1 to 20 Tellus's
# comes out within 6 % (a careful eye reads a fifth of a division).
$B run forced -f sweep.txt -o forced.bts >run.out 2>run.err; rc=$?
ok "the sweep runs (0) and says nothing on stderr" eval '[ $rc -eq 0 ] && [ ! -s run.err ]'
ok "the sweep takes 71 readings" [ "$(grep -c '^reading ' forced.bts)" -eq 71 ]
ok "the pointer is never bent" sh -c "! grep -q 'word meter damaged' forced.bts"
ok "the pointer never goes off the scale" sh -c "! grep -q 'off the scale' run.out"
ok "every reading has a meter reading" [ "$(grep -c '^num meter_V' forced.bts)" -eq 71 ]
ok "every reading has a phase" [ "$(grep -c '^num phase_deg' forced.bts)" -eq 71 ]

$B analyze forced.bts >an.txt; rc=$?
ok "analyze prints the tables and three graphs" eval '[ $rc -eq 0 ] &&
	grep -q "^Summary" an.txt && grep -q "^Graph 1:" an.txt &&
	grep -q "^Graph 2:" an.txt && grep -q "^Graph 3:" an.txt'
$B analyze forced.bts --json >an.json; rc=$?
ok "analyze --json exits 0" [ $rc -eq 0 ]
if command -v python3 >/dev/null; then
	ok "analyze --json: three curves with the contract's keys" python3 -c "
import json
d = json.load(open('an.json'))
assert d['lab'] == 'forced' and d['readings'] == 71, d['readings']
assert [c['oil'] for c in d['curves']] == ['none', 'tellus', 'vitrea']
for c in d['curves']:
    for k in ('oil', 'c', 'points', 'omega_n', 'omega_1', 'omega_2',
              'zeta_half_power', 'zeta_peak'):
        assert k in c and c[k] is not None, k
    assert len(c['points']) >= 17
    for p in c['points']:
        assert sorted(p) == ['amplitude_mm', 'omega', 'phase_deg', 'speed_rpm'], p
"
else
	json_keys() {
		[ "$(grep -o '"oil":"[a-z]*","c":[^,]*,' an.json | wc -l)" -eq 3 ] &&
			grep -q '^{"lab":"forced",' an.json &&
			grep -q '"points":\[{"speed_rpm":[^,]*,"omega":[^,]*,"amplitude_mm":[^,]*,"phase_deg":' an.json &&
			[ "$(grep -o '"omega_n":[-0-9.e+]*,"omega_n_method":"[a-z]*","omega_1":[-0-9.e+]*,"omega_2":[-0-9.e+]*,"zeta_half_power":[-0-9.e+]*,"zeta_peak":[-0-9.e+]*' an.json | wc -l)" -eq 3 ]
	}
	ok "analyze --json: three curves with the contract's keys" json_keys
fi

# The numbers against the rig (the defaults): wn = sqrt(K a^2 / I),
# I = mbar L^2/3 + Mex dex^2; nu = c dc^2 / (2 sqrt(K a^2 I)) with the c the
# readings recorded (an oil filling's level moves the oil's share by up to
# 5 %). The half-power nu of the unbalance response reads about 2 % high for
# these two; the meter's resolution (50 divisions, the 1 V range at 35-55 %
# of scale for Tellus) moves it a few per cent more either way.
# curves JSON OUT: oil, c, omega_n and the half-power nu of each curve
curves() {
	key() { grep -o "\"$1\":[^,]*" "$2" | sed 's/^[^:]*://'; }
	key oil "$1" >oil.txt
	key c "$1" >c.txt
	key omega_n "$1" >wn.txt
	key zeta_half_power "$1" >zhp.txt
	paste oil.txt c.txt wn.txt zhp.txt >"$2"
}
curves an.json curves.txt
CURVES=curves.txt
check() { # oil: wn within 1 %; and with a second word, nu h-p within 10 %
	awk -v oil="\"$1\"" -v nu="$2" '
		BEGIN { I = 2 * 0.8 ^ 2 / 3 + 4 * 0.4 ^ 2; ka2 = 3000 * 0.7 ^ 2; wn = sqrt(ka2 / I) }
		$1 == oil {
			found = 1
			e = ($3 - wn) / wn
			if (e < -0.01 || e > 0.01) { print oil ": wn " $3 ", theory " wn; exit 1 }
			if (nu == "") exit 0
			z = (4.75 * 0.5 ^ 2 + $2 * 0.5 ^ 2) / (2 * sqrt(ka2 * I))
			e = ($4 - z) / z
			if (e < -0.10 || e > 0.10) { print oil ": nu h-p " $4 ", theory " z; exit 1 }
		}
		END { if (!found) exit 1 }' "$CURVES"
}
ok "no oil: omega_n within 1 % of sqrt(K a^2 / I)" check none
ok "Tellus: omega_n within 1 % of sqrt(K a^2 / I)" check tellus
ok "Vitrea: omega_n within 1 % of sqrt(K a^2 / I)" check vitrea
ok "no oil: half-power damping ratio within 10 % of (C_air + c dc^2) / (2 sqrt(K a^2 I))" check none nu
ok "Tellus: half-power damping ratio within 10 % of (C_air + c dc^2) / (2 sqrt(K a^2 I))" check tellus nu
ok "the oils' c: none 0, Tellus and Vitrea within 5 % of 236 mu" awk '
	$1 == "\"none\"" && $2 != 0 { exit 1 }
	$1 == "\"tellus\"" && ($2 < 0.95 * 236 * 0.06 || $2 > 1.05 * 236 * 0.06) { exit 1 }
	$1 == "\"vitrea\"" && ($2 < 0.95 * 236 * 0.25 || $2 > 1.05 * 236 * 0.25) { exit 1 }
	END { if (NR != 3) exit 1 }' curves.txt

# The same tolerances on other seeds: one that held on seed 1 alone would
# be luck, not a tolerance.
all_within() {
	check none nu && check tellus nu && check vitrea
}
for seed in 2 3 4 5; do
	if $B run forced -f sweep.txt -o "s$seed.bts" --seed "$seed" >/dev/null 2>&1 &&
		$B analyze "s$seed.bts" --json >"s$seed.json"; then
		curves "s$seed.json" "curves-$seed.txt"
		CURVES=curves-$seed.txt
		ok "seed $seed: omega_n within 1 % for the three oils, the half-power nu within 10 % for none and Tellus" all_within
	else
		fail "seed $seed: the sweep and its analysis run"
	fi
done
CURVES=curves.txt

# The session replays into the same analysis
$B script forced.bts | $B run forced -f - -o again.bts >/dev/null 2>&1; rc=$?
ok "script | run -f - replays the session (0)" [ $rc -eq 0 ]
$B analyze again.bts >an2.txt
$B analyze again.bts --json >an2.json
ok "the replay gives the same analysis" cmp -s an.txt an2.txt
ok "the replay gives the same JSON" cmp -s an.json an2.json
grep '^reading\|^num\|^word' forced.bts >r1.txt
grep '^reading\|^num\|^word' again.bts >r2.txt
ok "the replay gives the same readings" cmp -s r1.txt r2.txt

# Overload: more than 110 % of full scale for 1 s bends the pointer; the
# readings after it have meter=damaged and no meter_V until repair.
$B run forced -o bent.bts -e '
set gain 100; set range 0.03; start; wait 12; record before
set range 0.003; wait 5; record bent
set range 0.03; repair; wait 12; record mended
readings' >bent.out 2>bent.err; rc=$?
ok "an overloaded meter is not an error (0)" [ $rc -eq 0 ]
# reading N of the `readings` listing in FILE matches the pattern
reading() { grep "^ *$2  t=" "$1" | grep -q -- "$3"; }
meter_v() { grep "^ *$2  t=" "$1" | sed -n 's/.* meter_V=\([^ ]*\).*/\1/p'; }
ok "before: meter=ok with a meter_V" reading bent.out 1 'meter=ok damages=0 .*meter_V='
ok "overloaded: meter=damaged, damages=1" reading bent.out 2 'meter=damaged damages=1 '
ok "overloaded: no meter_V" [ -z "$(meter_v bent.out 2)" ]
ok "record says the voltmeter is damaged" grep -q 'reading 2 "bent".*the voltmeter is damaged' bent.out
ok "repaired: meter=ok with a meter_V again, damages still 1" \
	reading bent.out 3 'meter=ok damages=1 .*meter_V='
ok "the repaired reading agrees with the one before" awk -v a="$(meter_v bent.out 1)" \
	-v b="$(meter_v bent.out 3)" 'BEGIN { exit !(a > 0 && b > 0.9 * a && b < 1.1 * a) }'
$B analyze bent.bts --json >bent.json
ok "the analysis counts the bent reading as having no meter reading" \
	grep -q '"no_meter_reading":1' bent.json

# Off the scale: the pointer stops at its pin, and a reading past full
# scale says meter=over and keeps the full scale, not a number beyond it.
$B run forced -o over.bts -e '
set gain 1; set range 3; set speed 700; start; wait 30; record steady
set range 1; wait 0.5; record over
readings' >over.out 2>&1
ok "on a range too low: meter=over" reading over.out 2 'meter=over '
ok "and meter_V is the range's 1 V, not beyond it" [ "$(meter_v over.out 2)" = 1 ]
ok "record says it is off the scale" grep -q 'reading 2 "over".*off the scale' over.out
$B analyze over.bts --json >over.json
ok "the analysis counts it as off the scale, not a point" grep -q '"over_range":1' over.json

# A custom damper: set c, until the next set oil
$B run forced -e '
set gain 1; set range 0.3; set speed 600; start; wait 5; set c 30; record
set oil tellus; record
readings' >custom.out 2>&1
ok "set c makes a custom damper" reading custom.out 1 ' oil=custom c=30 '
ok "set oil after it sets c from the oil again" reading custom.out 2 ' oil=tellus c=1[34]\.'

# Values the bench refuses
$B run forced -e 'set range 2' >/dev/null 2>range.err; rc=$?
ok "set range 2 fails (1) and lists the ranges" eval '[ $rc -eq 1 ] &&
	grep -q "^-e:1: .*0\.003 0\.01 0\.03 0\.1 0\.3 1 3 10 V" range.err'
$B run forced -e 'set gain 5' >/dev/null 2>gain.err; rc=$?
ok "set gain 5 fails (1) and names 1, 10 or 100" eval '[ $rc -eq 1 ] && grep -q "1, 10 or 100" gain.err'
$B run forced -e 'set dp 0.9' >/dev/null 2>dp.err; rc=$?
ok "a pickup beyond the bar's end is refused (1)" eval '[ $rc -eq 1 ] && grep -q "beyond L" dp.err'
finish
