# tests/cli/sheets.sh - every lab sheet works as written. The commands of
# each sheet's procedure (the lines that begin with "  > ", as `help sheet`
# prints them to the student) are run as they stand in `benchtop run`:
# every one must be taken (exit 0, nothing on stderr), no meter may bend or
# go off its scale, no fuse blow and no trim give up; then `analyze` on the
# saved session must give the analysis, and its key figures must agree with
# the closed forms of each bench's reference (labs/free.md, "Model";
# labs/forced.md, "Model"; labs/gear.md, "Constants";
# labs/servo.md, "Model" and "Rate loop"; labs/modal.md, "Model";
# labs/forklift.md, "Defaults" and
# labs/forklift.md, "The rigid mast (seed eqs 2.1 to 2.3)"), worked out
# here from the rig's
# parameters as `params` lists them.
. "$(dirname "$0")/lib.sh"
ROOT=$(cd "$(dirname "$0")/../.." && pwd)

SEED=7

# procedure LAB: LAB's sheet to $T/LAB.sheet and its commands, one line of
# the student's typing a line, to $T/LAB.cmds.
procedure() {
	"$BENCHTOP" run "$1" -e 'help sheet' >"$T/$1.sheet" 2>&1
	sed -n '/^PROCEDURE/,/^ANALYSIS/p' "$T/$1.sheet" | sed -n 's/^  > //p' >"$T/$1.cmds"
}

# param LAB NAME: the default of parameter NAME, from `params`.
param() {
	awk -v n="$2" '$1 == n { print $2 }' "$T/$1.params"
}

# run_sheet LAB [PROBE]: the sheet's commands, then PROBE (a command that
# says something of the state the sheet left), saved to $T/LAB.bts.
run_sheet() {
	{ cat "$T/$1.cmds"; [ -z "$2" ] || echo "$2"; } >"$T/$1.run"
	"$BENCHTOP" run "$1" --seed "$SEED" -f "$T/$1.run" -o "$T/$1.bts" \
		>"$T/$1.out" 2>"$T/$1.err"
	echo $? >"$T/$1.rc"
	"$BENCHTOP" run "$1" -e params >"$T/$1.params" 2>&1
	"$BENCHTOP" analyze "$T/$1.bts" >"$T/$1.an" 2>"$T/$1.an.err"
	echo $? >"$T/$1.an.rc"
}

taken() { [ "$(cat "$T/$1.rc")" -eq 0 ] && [ ! -s "$T/$1.err" ]; }
analysed() { [ "$(cat "$T/$1.an.rc")" -eq 0 ] && [ ! -s "$T/$1.an.err" ]; }
none_of() { # LAB PATTERN: no line of the run's output matches
	! grep -qiE "$2" "$T/$1.out"
}
# check DESCRIPTION COMMAND...: ok, and fails when the command does
check() {
	desc=$1
	shift
	if "$@"; then pass "$desc"; else fail "$desc"; return 1; fi
}
show() { # on a failure, what the student would have seen
	for f; do [ -s "$f" ] && sed 's/^/    /' "$f" | tail -n 15; done
	return 0
}

for lab in free forced gear servo modal forklift; do
	procedure "$lab"
	check "$lab: the sheet's procedure gives the commands to type (lines '  > ')" \
		grep -q record "$T/$lab.cmds"
	check "$lab: the sheet's head says how its commands are marked" \
		grep -q "^Lines marked > in the procedure are what you type" "$T/$lab.sheet"
	check "$lab: the sheet is 80 columns wide at most" \
		awk 'length > 80 { exit 1 }' "$T/$lab.sheet"
	# the bench's reference, its "Procedure", lists the sheet's commands,
	# indented by 4
	sed -n '/^## Procedure/,/^## Analysis/p' "$ROOT/labs/$lab.md" | sed -n 's/^    //p' \
		>"$T/$lab.md.cmds"
	check "$lab: the reference's Procedure gives the sheet's commands" \
		cmp -s "$T/$lab.cmds" "$T/$lab.md.cmds" || diff "$T/$lab.cmds" "$T/$lab.md.cmds"
done

# --- free: the spring test, then six masses released ---------------------
run_sheet free
check "free: every command of the sheet is taken" taken free || show "$T/free.err"
check "free: the analysis comes out" analysed free || show "$T/free.an.err"
# the results table: case M I wn_calc fd delta nu wn_meas diff
awk '/^case / { s = 1 } s && /^$/ { exit } s && /^M=/' "$T/free.an" >"$T/free.rows"
check "free: six traces, of 0 to 1 kg, analysed" \
	[ "$(awk '{ printf "%s ", $3 }' "$T/free.rows")" = "0.00 0.20 0.40 0.60 0.80 1.00 " ]
K=$(param free K)
# the spring test's K: the scale is read to its divisions, the fit near K
check "free: the spring test's K is the rig's spring, $K N/m, within 2 %" \
	awk -v K="$K" '/^Spring test: K = / {
		k = $5; n++
		if (k < 0.98 * K || k > 1.02 * K) { print "K = " k; exit 1 }
	} END { exit n != 1 }' "$T/free.an" || show "$T/free.an"
# fd against sqrt(K a^2 / I) / 2 pi, I = mbar L^2/3 + M b^2 + mstylus L^2 +
# mspring a^2/3 (labs/free.md, "Model"); the damping moves it by 1e-4.
check "free: each fd is the closed form sqrt(K a^2 / I) / 2 pi within 1 %" \
	awk -v K="$K" -v a="$(param free a)" -v b="$(param free b)" \
	-v L="$(param free L)" -v mbar="$(param free mbar)" \
	-v ms="$(param free mstylus)" -v msp="$(param free mspring)" '
	/^M=[0-9.]+ kg / {
		M = $3; fd = $6; nu = $8; n++
		I = mbar * L * L / 3 + M * b * b + ms * L * L + msp * a * a / 3
		f = sqrt(K * a * a / I) / (2 * 3.14159265358979)
		if (fd < 0.99 * f || fd > 1.01 * f || nu <= 0 || nu > 0.05) {
			print "M " M ": fd " fd " for " f ", nu " nu; bad = 1
		}
	} END { exit bad || n != 6 }' "$T/free.rows" || show "$T/free.an"

# --- forced: three dampings swept through resonance ----------------------
# The probe after the sheet: repair says whether the pointer was ever bent.
run_sheet forced repair
check "forced: every command of the sheet is taken" taken forced || show "$T/forced.err"
check "forced: the pointer is never bent" \
	grep -q '^the voltmeter is not damaged' "$T/forced.out" || show "$T/forced.out"
check "forced: no reading has the pointer off the scale or bent" \
	none_of forced 'off the scale|voltmeter is damaged'
check "forced: every reading is a whole one, on the scale" eval '
	[ "$(grep -c "^reading " "$T/forced.bts")" -gt 40 ] &&
	[ "$(grep -c "^word meter ok" "$T/forced.bts")" -eq "$(grep -c "^reading " "$T/forced.bts")" ]'
check "forced: the analysis comes out" analysed forced || show "$T/forced.an.err"
# The summary: damper c wn by w1 w2 nu_hp nu_peak nu_fit. p = sqrt(K a^2 / I),
# I = mbar L^2/3 + Mex dex^2, and nu = (C_air + c dc^2) / (2 I p) with
# C_air = 4.75 N s/m at 0.5 m (labs/forced.md, "Model" and "Constants").
check "forced: wn is sqrt(K a^2 / I) within 1 % (motor at about 709 rev/min), w1 < wn < w2, nu as C / (2 I p) within 10 %, for none, tellus, vitrea" \
	awk -v K="$(param forced K)" -v a="$(param forced a)" \
	-v L="$(param forced L)" -v mbar="$(param forced mbar)" \
	-v Mex="$(param forced Mex)" -v dex="$(param forced dex)" \
	-v dc="$(param forced dc)" '
	BEGIN { I = mbar * L * L / 3 + Mex * dex * dex; p = sqrt(K * a * a / I) }
	/^Summary/ { s = 1; next }
	s && /^(none|tellus|vitrea) / {
		split("none tellus vitrea", order)
		want = order[n + 1]
		c = $2; wn = $3; w1 = $5; w2 = $6; nu = $9; n++
		z = (4.75 * 0.25 + c * dc * dc) / (2 * I * p)
		if ($1 != want || wn < 0.99 * p || wn > 1.01 * p || !(w1 < wn && wn < w2) ||
		    nu < 0.9 * z || nu > 1.1 * z || nu <= last) {
			print $1 ": wn " wn " for " p ", nu " nu " for " z; bad = 1
		}
		last = nu
	}
	s && /^$/ && n { exit }
	END { exit bad || n != 3 }' "$T/forced.an" || show "$T/forced.an"

# --- gear: the motor alone, a warm-up, four torques ----------------------
run_sheet gear
check "gear: every command of the sheet is taken" taken gear || show "$T/gear.err"
check "gear: no fuse blows and the wattmeter never pegs" \
	none_of gear 'fuse has blown|pegged'
check "gear: every trim holds its speed" eval '
	n=$(grep -c "^trimming the variac for " "$T/gear.out")
	[ "$n" -gt 20 ] && [ "$(grep -cE "^trim: [0-9]+ rev/min held" "$T/gear.out")" -eq "$n" ]'
check "gear: the shaft stops before every change at C1 or C2 (the bench says so)" \
	eval '[ "$(grep -c "^motor off" "$T/gear.out")" -ge 4 ] &&
	[ "$(grep -c "^the shaft has stopped" "$T/gear.out")" -eq "$(grep -c "^motor off" "$T/gear.out")" ]'
# The sheet tells the student to wait until the bench says the shaft has
# stopped: it says so when it has, not before (5 s after stop from 1800
# rev/min the shaft still turns, and C1 is refused), and then C1 is taken.
"$BENCHTOP" run gear --seed "$SEED" -e start -e 'trim 1800' -e stop -e 'wait 5' \
	-e couple >"$T/rundown.out" 2>&1
check "gear: 5 s into the run-down the bench does not say the shaft has stopped, and refuses C1" \
	eval '! grep -q "shaft has stopped" "$T/rundown.out" &&
	grep -q "wait for the shaft to stop before you close C1" "$T/rundown.out"' ||
	show "$T/rundown.out"
"$BENCHTOP" run gear --seed "$SEED" -e start -e 'trim 1800' -e stop -e 'wait 25' \
	-e couple >"$T/rundown.out" 2>&1
check "gear: by 25 s it says so once, and C1 closes" eval '
	[ "$(grep -c "^the shaft has stopped" "$T/rundown.out")" -eq 1 ] &&
	[ "$(sed -n "\$p" "$T/rundown.out")" = "C1 closed: the motor drives the gear loop" ]' ||
	show "$T/rundown.out"
check "gear: the analysis comes out" analysed gear || show "$T/gear.an.err"
# W1 is the motor's loss L_M = 25 + 0.03 N + 1.5e-5 N^2 W (GEAR_A0, A1,
# A2 of labs/gear.md, "Constants"), read to 1 W with 1 W of ripple and
# 0.5 W of scatter.
check "gear: the motor alone reads L_M(N) within 4 W at 6 speeds or more" \
	awk '/^Motor alone/ { s = 1; next }
	s && /^ +[0-9]/ {
		N = $1; W = $3; n++
		L = 25 + 0.03 * N + 1.5e-5 * N * N
		if (W < L - 4 || W > L + 4) { print N ": W1 " W " for " L; bad = 1 }
	}
	s && /^$/ && n { exit }
	END { exit bad || n < 6 }' "$T/gear.an" || show "$T/gear.an"
# Per torque the rows are N W2 W1 L_g P_O P_i eta oil; the same speeds for
# each torque, so eta at row i must rise from 1 to 4 kg.
check "gear: for 1, 2, 3 and 4 kg eta is between 0 and 1 and rises with torque at every speed, the oil warm (40 to 52 degC)" \
	awk '/^[1-4] kg on the rod/ { k = $1; rows[k] = 0; next }
	k && /^ +[0-9]/ {
		i = ++rows[k]; eta[k, i] = $7; oil = $8
		if ($7 <= 0 || $7 >= 100 || oil < 40 || oil > 52) {
			print k " kg row " i ": eta " $7 " oil " oil; bad = 1
		}
		next
	}
	k && /^$/ { k = 0 }
	END {
		if (bad || rows[1] < 6) exit 1
		for (m = 2; m <= 4; m++) {
			if (rows[m] != rows[1]) exit 1
			for (i = 1; i <= rows[1]; i++)
				if (eta[m, i] <= eta[m - 1, i]) {
					print m " kg row " i ": eta " eta[m, i] " after " eta[m - 1, i]; bad = 1
				}
		}
		exit bad
	}' "$T/gear.an" || show "$T/gear.an"
# --- servo: reversals, a limit cycle, four closed-loop sweeps -------------
run_sheet servo
check "servo: every command of the sheet is taken" taken servo || show "$T/servo.err"
check "servo: the analysis comes out" analysed servo || show "$T/servo.an.err"
"$BENCHTOP" analyze --json "$T/servo.bts" >"$T/servo.json" 2>&1
# jnum KEY: every value of KEY in the JSON, one a line, in order ("null"
# stays "null")
jnum() { grep -o "\"$1\":[^,}]*" "$T/servo.json" | sed 's/.*://'; }
jnum 'resonance":{"freq_hz' >"$T/servo.res"
# each a positive number, so that no check below passes on a NaN
check "servo: each response has a resonance, a positive frequency" \
	awk '!($1 ~ /^[0-9.e+-]+$/ && $1 + 0 > 0) { bad = 1 } END { exit bad || NR != 4 }' \
	"$T/servo.res" || show "$T/servo.res"
jnum gain_margin_db >"$T/servo.gm"
jnum stall_s >"$T/servo.stall"
# The two-mass gear (labs/servo.md, "Model"): gyro/tacho peaks near
# sqrt(Cr/J2), a little below it with the gear's damping; split Cr / 25
# puts it at sqrt(1/25); J2 x 1.5 at 1/sqrt(1.5).
check "servo: the normal gear's resonance is sqrt(Cr/J2)/(2 pi) within 5 %" \
	awk -v Cr="$(param servo Cr)" -v J2="$(param servo J2)" 'NR == 1 {
		f = sqrt(Cr / J2) / (2 * 3.14159265358979)
		if ($1 < 0.95 * f || $1 > 1.05 * f) { print $1 " Hz for " f; exit 1 }
		ok = 1
	} END { exit !ok }' "$T/servo.res" || show "$T/servo.res"
check "servo: the split gear's resonance is sqrt(1/25) of the normal's within 0.02" \
	awk 'NR == 1 { a = $1 } NR == 2 { r = $1 / a; if (r < 0.18 || r > 0.22) { print r; exit 1 }; ok = 1 }
	END { exit !ok }' "$T/servo.res" || show "$T/servo.res"
check "servo: J2 x 1.5 lowers the resonance by sqrt(1.5) within 2 %" \
	awk 'NR == 1 { a = $1 } NR == 4 { r = a / $1 / sqrt(1.5); if (r < 0.98 || r > 1.02) { print r; exit 1 }; ok = 1 }
	END { exit !ok }' "$T/servo.res" || show "$T/servo.res"
check "servo: the split gear's gain margin is smaller than the normal gear's (or gone)" \
	awk 'NR == 1 { a = $1 } NR == 2 { b = $1 }
	END { exit !(a != "null" && a > 10 && (b == "null" || b + 0 < a - 6)) }' "$T/servo.gm" ||
	show "$T/servo.gm"
# The design check: the normal gear's loop cuts off at kgyro Kq ki (Kq 2
# mrad/s per mrad of pump angle: labs/servo.md, "Rate loop"), and its
# resonance is 5 x that or more.
check "servo: the normal gear's cut-off is kgyro Kq ki within 5 % and the design check meets" \
	awk -v kg="$(param servo kgyro)" -v ki="$(param servo ki)" '
	/^Margins of the closed loop/ && !n { m = 1 }
	m && /at the cut-off/ {
		s = $0; sub(/.*at the cut-off /, "", s); w = 2 * 3.14159265358979 * s
		c = kg * 2e-3 * ki; n = 1; m = 0
		if (w < 0.95 * c || w > 1.05 * c) { print w " rad/s for " c; bad = 1 }
	}
	/^Design check:/ && !d { d = 1; t = $0; getline; t = t $0
		if (t !~ /meets/) { print t; bad = 1 } }
	END { exit bad || !n || !d }' "$T/servo.an" || show "$T/servo.an"
check "servo: a limit cycle is found (play and gain), one only (no play settles)" \
	[ "$(grep -o '"amplitude_mrad_s"' "$T/servo.json" | wc -l)" -eq 1 ] || show "$T/servo.an"
check "servo: the reversal stall is there with play and friction and gone without (nor a dead zone)" \
	awk 'NR == 1 { a = $1 } NR == 3 { b = $1 } END { exit !(NR == 3 && a > 0.5 && b < 0.02) }' \
	"$T/servo.stall" || show "$T/servo.stall"
# --- modal: the identification, the rigid mode, a missed mode, 3:1 -------
run_sheet modal
check "modal: every command of the sheet is taken" taken modal || show "$T/modal.err"
check "modal: the analysis comes out" analysed modal || show "$T/modal.an.err"
"$BENCHTOP" analyze --json "$T/modal.bts" >"$T/modal.json" 2>&1
# The last low-level test recorded is step 7's, the grounded chain of the
# defaults' k12 = k23 = k and 1 kg masses, with ideal 1: w^2 = (2 - sqrt2)
# k/m, 2 k/m and (2 + sqrt2) k/m (labs/modal.md, "Model").
if command -v python3 >/dev/null; then
	check "modal: the grounded chain's three modes are the closed form's within 0.5 %" \
		python3 -c "
import json, math
d = json.load(open('$T/modal.json'))
k, m = $(param modal k12), $(param modal m1)
want = [math.sqrt(c * k / m) / (2 * math.pi) for c in (2 - math.sqrt(2), 2, 2 + math.sqrt(2))]
got = [q['freq_hz'] for q in d['modes']]
assert len(got) == 3 and all(abs(g / w - 1) < 0.005 for g, w in zip(got, want)), (got, want)
" || show "$T/modal.an"
	# step 7's first fits, every mode kept, ideal 1: k_r / m_r is w_r^2
	check "modal: the grounded chain's fits with every mode kept give k_r/m_r = w_r^2 within 0.5 %" \
		python3 -c "
import json, math
d = json.load(open('$T/modal.json'))
k, m = $(param modal k12), $(param modal m1)
w2 = [c * k / m for c in (2 - math.sqrt(2), 2, 2 + math.sqrt(2))]
fits = [f for f in d['fits'] if f['modes_kept'] == 3 and f['k'] is not None]
# the grounded ones: the last three fitted with three modes kept, before
# the modal cubic's (whose readings come later): the first group of three
# whose frequencies match
g = [f for f in fits if abs(f['k'] / f['m'] / w2[f['mode'] - 1] - 1) < 0.005]
assert len({f['mode'] for f in g}) == 3, [(f['label'], f['mode'], f['k'] / f['m']) for f in fits]
" || show "$T/modal.an"
fi
check "modal: neglecting the support mode spoils the level across the band (A3)" \
	grep -q "the response level is spoilt across the band" "$T/modal.an" || show "$T/modal.an"
check "modal: K_rb restores the mass substitution's level (A4)" \
	grep -q "adding K_rb restores the level" "$T/modal.an" || show "$T/modal.an"
# the discussion's lines, each joined into one
awk '/^- / { if (l) print l; l = $0; next } /^  / && l { sub(/^ +/, " "); l = l $0; next }
	{ if (l) print l; l = "" } END { if (l) print l }' "$T/modal.an" >"$T/modal.disc"
check "modal: with the cubic spring, leaving mode 3 out moves the kept modes' fits (B1)" \
	grep -q "^- B1 (a mode left out, the cubic spring):.*: the kept modes' parameters move" \
	"$T/modal.disc" || show "$T/modal.disc"
check "modal: with the cubic in modal space, it does not (B1)" \
	grep -q "^- B1 (a mode left out, the cubic in modal space):.*do not move" "$T/modal.disc" ||
	show "$T/modal.disc"
check "modal: mode 1 alone errs most at exactly 3:1 (B2)" \
	grep -q "^- B2 .*largest at detune +0, exactly 3:1" "$T/modal.disc" || show "$T/modal.disc"

# --- forklift: a knock, the rigid and the elastic fit, a truck of known values
run_sheet forklift
check "forklift: every command of the sheet is taken" taken forklift || show "$T/forklift.err"
check "forklift: the analysis comes out" analysed forklift || show "$T/forklift.an.err"
"$BENCHTOP" analyze --json "$T/forklift.bts" >"$T/forklift.json" 2>&1
# the truck the sheet puts in, from the sheet's own line
truck=$(sed -n 's/^truck //p' "$T/forklift.cmds")
check "forklift: the sheet puts in a truck of six values" [ "$(echo $truck | wc -w)" -eq 6 ]
# step 6: ideal 1, from the middle of the ranges: k3 and c3 within 1 %, the
# tyres within 10 %, S down by 10^4 at least (the issue's)
check "forklift: with ideal 1 the fit finds the truck put in (k3, c3 1 %, tyres 10 %, S / 1e4)" \
	python3 -c "
import json
d = json.load(open('$T/forklift.json'))
f = d['fits'][-1]
want = dict(zip(['k1', 'k2', 'k3', 'c1', 'c2', 'c3'], [float(v) for v in '$truck'.split()]))
tol = {'k1': .1, 'k2': .1, 'k3': .01, 'c1': .1, 'c2': .1, 'c3': .01}
bad = [(k, f['params'][k], w) for k, w in want.items() if abs(f['params'][k] / w - 1) > tol[k]]
assert not bad and f['S_start'] >= 1e4 * f['S'] and f['start']['k3'] == $(param forklift k3), (bad, f['S_start'], f['S'])
" || show "$T/forklift.an"
# step 5: the elastic fit to the real truck, whose values are the
# reference's (labs/forklift.md, \"Defaults\"): k3 8.8e6 N/m, its cylinder
# 2 % softer at small motion (FKT_CYL_SOFT), c3 2.2e4 N*s/m
check "forklift: the elastic fit's k3 and c3 are the real truck's within 3 % and 6 %" \
	python3 -c "
import json
f = [f for f in json.load(open('$T/forklift.json'))['fits'] if f['model'] == 'fe'][-1]
p = f['params']
assert abs(p['k3'] / 8.8e6 - 1) < 0.03 and abs(p['c3'] / 2.2e4 - 1) < 0.06, p
" || show "$T/forklift.an"
check "forklift: and their standard errors cover the truck's (0.98 k3 and c3, 2 of them)" \
	python3 -c "
import json
f = [f for f in json.load(open('$T/forklift.json'))['fits'] if f['model'] == 'fe'][-1]
p, e = f['params'], f['std_error']
assert abs(p['k3'] - 0.98 * 8.8e6) < 2 * e['k3'] and abs(p['c3'] - 2.2e4) < 2 * e['c3'], (p, e)
" || show "$T/forklift.an"
# the rigid model's frequencies at the found truck: det(K - w^2 M) = 0 with
# M and K of labs/forklift.md, "The rigid mast (seed eqs 2.1 to 2.3)",
# written out here and solved by a sign scan and bisection
check "forklift: the rigid model's frequencies at the truck found are those of eqs 2.1 to 2.3" \
	python3 -c "
import json, math
d = json.load(open('$T/forklift.json'))
f = d['fits'][-1]
g = {l.split()[0]: float(l.split()[1]) for l in open('$T/forklift.params') if l.split() and l.split()[0] != 'name' and l.split()[1][0] in '0123456789'}
k1, k2, k3 = f['params']['k1'], f['params']['k2'], f['params']['k3']
a, b_ = math.radians(g['alpha']), math.radians(g['beta'])
mM = g['m1'] + g['m2']
h = 0.5 * (g['l3'] - g['l1']) * g['h4'] * math.sin(a) + g['h3'] * g['h4'] * math.cos(a)
b = h / (g['h4'] * math.cos(a))
sB = mM * g['BC'] * math.sin(b_)
l1, l2 = g['l1'], g['l2']
M = [[g['m'] + mM, l1 * mM, sB], [l1 * mM, g['IC'] + l1 * l1 * mM, l1 * sB], [sB, l1 * sB, g['IB']]]
K = [[k1 + k2, l1 * k1 - l2 * k2, 0], [l1 * k1 - l2 * k2, l1 * l1 * k1 + l2 * l2 * k2 + b * b * k3, k3 * h],
     [0, k3 * h, g['h4'] ** 2 * math.cos(a) ** 2 * k3]]
def det(fz):
    lam = (2 * math.pi * fz) ** 2
    A = [[K[i][j] - lam * M[i][j] for j in range(3)] for i in range(3)]
    return (A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) - A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0])
            + A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]))
roots, fz = [], 0.01
while fz < 100:
    if det(fz) * det(fz * 1.001) <= 0:
        lo, hi = fz, fz * 1.001
        for _ in range(60):
            mid = (lo + hi) / 2
            lo, hi = (mid, hi) if det(lo) * det(mid) > 0 else (lo, mid)
        roots.append((lo + hi) / 2)
    fz *= 1.001
got = [m for m in d['modes'] if m['fit'] == f['label'] and m['model'] == 'rigid'][0]['freq_hz']
assert len(roots) == 3 and all(abs(x / y - 1) < 1e-6 for x, y in zip(got, roots)), (got, roots)
" || show "$T/forklift.an"
check "forklift: the elastic mast lowers the lowest mode below the rigid one's at every fit" \
	python3 -c "
import json
d = json.load(open('$T/forklift.json'))
for f in d['fits']:
    r = [m['freq_hz'][0] for m in d['modes'] if m['fit'] == f['label'] and m['model'] == 'rigid'][0]
    e = [m['freq_hz'][0] for m in d['modes'] if m['fit'] == f['label'] and m['model'] == 'fe'][0]
    assert 0.8 * r < e < r, (f['label'], r, e)
" || show "$T/forklift.an"
check "forklift: the sensitivity has twelve rows, each S above S at the values" \
	python3 -c "
import json
s = json.load(open('$T/forklift.json'))['sensitivity']
assert len(s) == 12 and all(r['S'] > r['S_at_values'] for r in s) and {r['change'] for r in s} == {-0.2, 0.2}, s
" || show "$T/forklift.an"
check "forklift: the analysis fits the analysis pane's 78 columns" \
	awk 'length > 78 { print; bad = 1 } END { exit bad }' "$T/forklift.an"
check "forklift: the analysis says which values the record determines" \
	grep -q "^- Identifiability (fit 2): from best to worst determined, k3" "$T/forklift.an" ||
	show "$T/forklift.an"
finish
