# tests/cli/servo.sh - the servo bench from the command line: what it
# refuses (and that a refusal changes nothing), a script waiting on a sweep,
# record's fields and the recorder's trace in a saved session, analyze
# --json on real sweeps against the rig's closed forms, and export.
#
# The figures are checked against closed forms worked out here from what
# `params` prints, never against numbers the program printed before: the
# default PI gains are a design choice that may be retuned, and none of
# the ratios checked (gyro/tacho, the resonance) depends on them.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
MAN=$(cd "$(dirname "$0")/../.." && pwd)/man/benchtop.1
cd "$T"

# The rig's parameters as `params` prints them after SETUP, one "name
# value" a line, in params.txt.
params_after() {
	"$B" run servo -e "$1; params" | awk 'f { print $1, $2 } $1 == "name" { f = 1 }' >params.txt
}

# --- Bad input: refused with a clear message, and nothing changed --------
# refused DESC SETUP CMD MESSAGE: tests/cli/lib.sh, refused_on.
refused() { refused_on servo kp "$@"; }

refused "sweep FROM = TO" "track const 20; wait 2" "sweep 5 5 3" \
	"sweep: FROM_HZ (5) must be below TO_HZ (5)"
refused "sweep FROM > TO" "track const 20; wait 2" "sweep 10 1 3" \
	"sweep: FROM_HZ (10) must be below TO_HZ (1)"
refused "sweep of 201 points" "track const 20; wait 2" "sweep 1 10 201" \
	"sweep: POINTS is a whole number from 2 to 200, not 201"
refused "sweep of 2.5 points" "track const 20" "sweep 1 10 2.5" \
	"sweep: POINTS is a whole number from 2 to 200, not 2.5"
refused "sweep below 0.01 Hz" "track const 20" "sweep 0.005 10 3" \
	"sweep: the analyser runs from 0.01 to 100 Hz, not 0.005 to 10"
refused "sweep above 100 Hz" "track const 20" "sweep 1 150 3" \
	"sweep: the analyser runs from 0.01 to 100 Hz, not 1 to 150"
refused "a sweep's amplitude of 0" "track const 20" "sweep 1 10 3 0" \
	"sweep: the amplitude is more than 0 and up to 1000 (mrad or mrad/s), not 0"
refused "a sweep's amplitude over 1000" "track const 20" "sweep 1 10 3 5000" \
	"sweep: the amplitude is more than 0 and up to 1000 (mrad or mrad/s), not 5000"
refused "inject above 100 Hz" "track const 20" "inject 101 1" \
	"inject: the analyser runs from 0.01 to 100 Hz, not 101"
refused "inject below 0.01 Hz" "track const 20" "inject 0.005" \
	"inject: the analyser runs from 0.01 to 100 Hz, not 0.005"
refused "a gear change while the drive turns" "track const 20; wait 1" "set gear split" \
	"gear: the gear is changed with the drive at rest; track off, inject off and let it stop first"

# The same gear change once the drive has stopped is taken: the refusal
# above is about the drive turning, and the gear sets Cr, cg, backlash.
params_after "set gear normal"
cp params.txt normal.txt
params_after "track const 20; wait 1; track off; wait 10; set gear split"
ok "at rest, set gear split is taken" grep -qx 'gear split' params.txt
ok "and sets Cr, cg and backlash to the split gear's" \
	sh -c "[ \"\$(grep -E '^(Cr|cg|backlash) ' params.txt)\" != \"\$(grep -E '^(Cr|cg|backlash) ' normal.txt)\" ]"

# inject while a sweep runs. A script waits for the sweep (below), so only
# a front end with a live clock can send it mid-sweep; what such a front
# end saved is replayed, and the replay refuses it, naming the log entry,
# rather than open a session the bench never ran.
cat >mid.bts <<'X'
benchtop-session 1.1
lab servo
seed 7
time 20.000
log 0.000 track const 20
log 0.000 inject 1 1
log 0.000 inject off
log 10.000 sweep 1 50 6
log 11.000 inject 5 1
end-of-session
X
echo readings | "$B" shell mid.bts >out.txt 2>err.txt
rc=$?
ok "inject while a sweep runs is refused: opening a session that did it fails ($rc)" [ "$rc" -eq 1 ]
ok "and says why, naming the log entry ($(cat err.txt))" \
	grep -qF "mid.bts: log entry 5 (inject 5 1): inject: the analyser is running a sweep (sweep off stops it)" err.txt
sed 's/^log 11.000 inject 5 1$/log 11.000 sweep off/' mid.bts >off.bts
echo readings | "$B" shell off.bts >out.txt 2>err.txt
ok "sweep off at the same moment is taken (the bench was busy, not broken)" \
	grep -q 'resumed off.bts: 0 readings' err.txt

# --- A script waits on a sweep -------------------------------------------
# At 1, 2 and 4 Hz a window of SERVO_WINDOW_S = 1 s is whole periods on the
# 1 ms grid, and each point settles SERVO_SETTLE_S = 3 s first
# (labs/servo.md, "Constants"): a sweep of them started at t = 2 s reads its
# points at 6, 10 and 14 s, and the bench is busy until then.
"$B" run servo --seed 3 -o busy.bts -e \
	'set noise 0; track const 20; inject 1 1; inject off; wait 2; sweep 1 4 3; record; inject 2 1' \
	>busy.txt 2>busy.err
ok "a script with a sweep runs (exit 0, nothing on stderr)" [ $? -eq 0 -a ! -s busy.err ]
grep '^reading ' busy.bts | cut -d ' ' -f 2- >busy-readings.txt
ok "the sweep records its 3 points by itself, at 6, 10 and 14 s ($(tr '\n' ';' <busy-readings.txt))" \
	[ "$(head -n 3 busy-readings.txt)" = '1 6.000 "sweep 1 Hz"
2 10.000 "sweep 2 Hz"
3 14.000 "sweep 4 Hz"' ]
ok "the record after it waited for the sweep to end (t = 14 s)" grep -qx 'log 14.000 record "const 20, play 1"' busy.bts
ok "and so did inject, which a running sweep refuses" grep -qx 'log 14.000 inject 2 1' busy.bts
ok "the sweep's points are not logged: a replay takes them again" \
	[ "$(grep -c '^log .*record' busy.bts)" -eq 1 ]
ok "the script was told each point and the end" \
	[ "$(grep -c '^sweep point [123] of 3 at [124] Hz: ' busy.txt)" -eq 3 ]
ok "and the sweep's end" grep -qx 'sweep done: 3 points recorded' busy.txt
"$B" script busy.bts >busy-script.txt
"$B" run servo -f busy-script.txt -o again.bts >/dev/null 2>&1
ok "the session replays to the same file byte for byte" cmp -s busy.bts again.bts
echo readings | "$B" shell busy.bts >out.txt 2>err.txt
ok "opened, it holds its 4 readings, not the sweep's twice" grep -q 'resumed busy.bts: 4 readings' err.txt

# A sweep's own amplitude is the one its points are read at, and stays
# the analyser's after it.
"$B" run servo -o amp.bts -e 'track const 20; wait 2; sweep 1 4 3 7; record' >amp.txt 2>amp.err
ok "sweep 1 4 3 7 says its 7 mrad/s" grep -qx 'sweep: 3 points from 1 to 4 Hz, 7 mrad/s, about 12 s' amp.txt
ok "and each point was read at it" \
	[ "$(awk '$1 == "reading" { r = $2 } $1 == "num" && $2 == "inject_amp" && $3 == 7 { n++ } END { print n + 0 }' amp.bts)" -eq 3 ]
# A long sweep tells every point and its end to a script: the bench keeps
# what it has to say until the statement is done, a whole sweep.
"$B" run servo -e 'set noise 0; track const 20; inject 1 1; inject off; wait 2; sweep 1 50 24' >long.txt
ok "a 24-point sweep tells all 24 points ($(grep -c '^sweep point' long.txt))" \
	[ "$(grep -c '^sweep point [0-9]* of 24 ' long.txt)" -eq 24 ]
ok "and its end" grep -qx 'sweep done: 24 points recorded' long.txt

# --- record: the fields and the recorder's trace in a saved session ------
# The rate command is 2 sin(2 pi 0.05 t) mrad/s (a sine starts at 0 rising,
# as benchtop(1) says); record at 45 s keeps the last SERVO_REC_S = 20 s at
# 5 ms.
"$B" run servo --seed 7 -o rev.bts -e \
	'track sine 2 0.05; wait 45; record; track off; wait 10; set backlash 0; set Ms 0; set Mc 0; set deadzone 0; track sine 2 0.05; wait 45; record' \
	>rev.txt
ok "record says what the recorder holds" \
	grep -q '^reading 1 "sine 2, play 1" at t=45.000 s: recorder 20.0 s: 2 reversals, [0-9]* torque sign changes, stall [0-9.]* s, overshoot [0-9.]* mrad/s$' rev.txt
# reading K's fields, one "kind name value" a line, and its trace rows
awk '$1 == "reading" { n = $2 } n == 1 && $1 ~ /^(num|word)$/ { print $1, $2, $3 }' rev.bts >fields1.txt
for f in "num torque_sign_changes" "num reversals" "num stall_s" "num overshoot" "num rec_s" \
	"word gear" "word loop" "word drive" "num kp" "num ki" "num backlash" "num J2"; do
	ok "a reading holds $f" grep -q "^$f " fields1.txt
done
field() { awk -v n="$1" -v k="$2" '$1 == "reading" { r = $2 } r == n && $2 == k { print $3 }' rev.bts; }
ok "rec_s is 20" [ "$(field 1 rec_s)" = 20 ]
ok "gear normal, loop closed, drive hydraulic" \
	[ "$(field 1 gear) $(field 1 loop) $(field 1 drive)" = "normal closed hydraulic" ]
ok "the trace is the recorder: 5 columns, 4000 rows (20 s at 5 ms)" \
	grep -qx 'trace recorder 5 4000 t_s command pump tacho gyro' rev.bts
awk '$1 == "trace" { on = $4; next } on > 0 { print; on-- }' rev.bts | head -n 4000 >trace1.txt
ok "its rows run from 25.005 to 45 s" \
	[ "$(head -n 1 trace1.txt | cut -d ' ' -f 1) $(tail -n 1 trace1.txt | cut -d ' ' -f 1)" = "25.005 45" ]
# The recorder's pens lag as a first order of SERVO_PEN_HZ = 20 Hz
# (labs/servo.md, "Beyond the textbook"): 2 sin(w t) is drawn as
# 2 sin(w t - atan(f/20)) / sqrt(1 + (f/20)^2), the start long gone.
ok "its command column is 2 sin(2 pi 0.05 t) mrad/s through the 20 Hz pen, at every row" awk '
	{ e = $2 - 2 / sqrt(1 + (0.05 / 20)^2) * sin(2 * 3.141592653589793 * 0.05 * $1 - atan2(0.05, 20))
	  if (e < 0) e = -e; if (e > m) m = e }
	END { exit !(NR == 4000 && m < 1e-6) }' trace1.txt
# reversals: the command's sign changes in (25, 45], counted here
rev=$(awk 'function s(x) { return x > 0 ? 1 : x < 0 ? -1 : 0 }
	{ t = $1; c = 2 * sin(2 * 3.141592653589793 * 0.05 * t); k = s(c)
	  if (k) { if (last && k != last) n++; last = k } } END { print n + 0 }' trace1.txt)
ok "reversals is the command's sign changes over the window ($rev)" [ "$(field 1 reversals)" = "$rev" ]
ok "the load's rate is on the gyro column: away from the reversals (|command| > 1.5 mrad/s) it follows the command within 30 %" awk -v kg=9 '
	$2 > 1.5 || $2 < -1.5 { n++; r = $5 / kg * 1000 / $2; if (r < 0.7 || r > 1.3) bad++ }
	END { exit !(n > 1000 && !bad) }' trace1.txt
ok "with the defaults' play, friction and dead zone the load stalls at reversals longer than without" \
	awk -v a="$(field 1 stall_s)" -v b="$(field 2 stall_s)" 'BEGIN { exit !(a > 0.1 && a > 4 * b) }'
ok "and overshoots more" \
	awk -v a="$(field 1 overshoot)" -v b="$(field 2 overshoot)" 'BEGIN { exit !(a > 2 * b) }'

# --- analyze --json on real sweeps ---------------------------------------
# A bias of 20 mrad/s keeps the teeth on one flank, the load slipping and
# the pump out of its dead zone (labs/servo.md, "Procedure"); ideal 1 takes
# the tacho's ripple out (at 20 mrad/s it lies near 19 Hz, by the
# resonance), and the gear's mesh ripple and eccentric play: the closed
# forms below are the ideal gear's (with ideal 0 the mesh ripple, at 0.5 Hz
# at this bias, bent the split gear's gyro/tacho 0.2 dB off). Four responses: closed loop (a broad sweep and a finer one
# about the resonance, one configuration: one response), open loop, the
# split gear, and J2 x 1.5; and one more, open with little gear damping,
# whose gyro/pump phase goes past -180 degrees.
cat >swept.txt <<'X'
set ideal 1
track const 20; inject 1 1; inject off; wait 10
sweep 0.5 100 16
sweep 16 30 6
set loop open; wait 5
sweep 0.5 100 12
set loop closed; track off; wait 10; set gear split
track const 20; wait 10; sweep 0.5 20 14
track off; wait 10; set gear normal; set J2 3750
track const 20; wait 10; sweep 13 25 6
track off; wait 10; set J2 2500; set backlash 0; set Ms 0; set Mc 0; set cg 10000
set loop open; track const 20; wait 5; sweep 5 100 8
X
"$B" run servo --seed 7 -f swept.txt -o swept.bts >swept.out 2>swept.err
ok "the swept session runs (exit 0, nothing on stderr)" [ $? -eq 0 -a ! -s swept.err ]
"$B" analyze --json swept.bts >swept.json
ok "analyze --json exits 0" [ $? -eq 0 ]
params_after "set ideal 1"
cp params.txt p-normal.txt
params_after "set gear split"
cp params.txt p-split.txt
if ! command -v python3 >/dev/null; then
	fail "python3 is not installed (make deps installs it)"
	finish
	exit
fi
# check.py JSON SESSION P-NORMAL P-SPLIT: each check a line "ok|bad what"
cat >check.py <<'X'
import cmath, json, math, sys

doc = json.load(open(sys.argv[1]))
def params(path):
    p = {}
    for line in open(path):
        k, v = line.split()
        try:
            p[k] = float(v)
        except ValueError:
            p[k] = v
    return p
normal, split = params(sys.argv[3]), params(sys.argv[4])
out = []
def check(cond, what):
    out.append(("ok " if cond else "bad ") + what)

# gyro/tacho = (kgyro/(ktacho i)) (cg s + Cr)/(J2 s^2 + (cg + F2) s + Cr),
# whatever the drive and the loop do (labs/servo.md, "Model")
def gyro_tacho(p, f):
    s = 2j * math.pi * f
    return (p["kgyro"] / (p["ktacho"] * p["i"]) * (p["cg"] * s + p["Cr"])
            / (p["J2"] * s * s + (p["cg"] + p["F2"]) * s + p["Cr"]))
def peak_hz(p):
    # the closed form's peak, on a fine log grid and then a golden section
    grid = [0.1 * 10 ** (k / 2000) for k in range(6001)]
    k = max(range(len(grid)), key=lambda j: abs(gyro_tacho(p, grid[j])))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    g = (math.sqrt(5) - 1) / 2
    for _ in range(100):
        c, d = b - g * (b - a), a + g * (b - a)
        if abs(gyro_tacho(p, c)) > abs(gyro_tacho(p, d)):
            b = d
        else:
            a = c
    return (a + b) / 2

check(set(doc) >= {"lab", "responses", "reversals", "limit_cycles"},
      "the top level has lab, responses, reversals, limit_cycles: %s" % sorted(doc))
check(doc["lab"] == "servo", "lab is servo")
rs = doc["responses"]
check(len(rs) == 5, "five responses (one per configuration): %d" % len(rs))
want = [("normal", 2500, "closed", 22), ("normal", 2500, "open", 12),
        ("split", 2500, "closed", 14), ("normal", 3750, "closed", 6),
        ("normal", 2500, "open", 8)]
keys = {"label", "gear", "J2", "loop", "points", "fit", "resonance",
        "gain_margin_db", "phase_margin_deg"}
pkeys = {"freq_hz", "gyro_tacho_db", "gyro_tacho_deg", "tacho_pump_db",
         "tacho_pump_deg", "gyro_pump_db", "gyro_pump_deg"}
for r, (gear, j2, loop, n) in zip(rs, want):
    name = r.get("label", "?")
    check(set(r) >= keys, "%s has the contract's keys: %s" % (name, sorted(r)))
    check((r["gear"], r["J2"], r["loop"]) == (gear, j2, loop),
          "%s: gear, J2, loop %s" % (name, (r["gear"], r["J2"], r["loop"])))
    check(len(r["points"]) == n, "%s: %d points (%d)" % (name, n, len(r["points"])))
    check(all(set(pt) == pkeys for pt in r["points"]), "%s: every point has the contract's keys" % name)
    fs = [pt["freq_hz"] for pt in r["points"]]
    check(fs == sorted(fs), "%s: points in increasing frequency" % name)
    check(set(r["fit"]) == {"K", "omega_1", "zeta", "omega_n"}, "%s: fit has K, omega_1, zeta, omega_n" % name)
    check(set(r["resonance"]) == {"freq_hz", "gain_db"}, "%s: resonance has freq_hz, gain_db" % name)

# each response's rig, as params gives it
rig = [dict(normal), dict(normal), dict(split), dict(normal, J2=3750.0),
       dict(normal, backlash=0.0, Ms=0.0, Mc=0.0, cg=10000.0)]
for r, p in zip(rs, rig):
    name = r["label"]
    worst_db = worst_deg = 0
    for pt in r["points"]:
        g = gyro_tacho(p, pt["freq_hz"])
        worst_db = max(worst_db, abs(pt["gyro_tacho_db"] - 20 * math.log10(abs(g))))
        worst_deg = max(worst_deg, abs(pt["gyro_tacho_deg"] - math.degrees(cmath.phase(g))))
    check(worst_db < 0.1 and worst_deg < 1,
          "%s: gyro/tacho within 0.1 dB and 1 deg of the closed form (%.3f dB, %.2f deg)"
          % (name, worst_db, worst_deg))
    top = r["points"][-1]
    g = gyro_tacho(p, top["freq_hz"])
    check(top["gyro_tacho_deg"] < -45 and math.degrees(cmath.phase(g)) < -45,
          "%s: a lag reads negative (%.1f deg at %.4g Hz)" % (name, top["gyro_tacho_deg"], top["freq_hz"]))
for k in (0, 1, 2, 3):
    r, p = rs[k], rig[k]
    f0 = peak_hz(p)
    got = r["resonance"]["freq_hz"]
    check(got is not None and abs(got / f0 - 1) < 0.03,
          "%s: resonance %s Hz within 3 %% of the closed form's peak %.3f Hz "
          "(sqrt(Cr/J2)/(2 pi) = %.3f Hz)" % (r["label"], got, f0,
                                              math.sqrt(p["Cr"] / p["J2"]) / (2 * math.pi)))
ratio = rs[3]["resonance"]["freq_hz"] / rs[0]["resonance"]["freq_hz"]
check(abs(ratio * math.sqrt(1.5) - 1) < 0.02,
      "J2 x 1.5: the resonance falls by sqrt(1.5) within 2 %% (ratio %.4f)" % ratio)
ratio = rs[2]["resonance"]["freq_hz"] / rs[0]["resonance"]["freq_hz"]
check(abs(ratio / math.sqrt(split["Cr"] / normal["Cr"]) - 1) < 0.05,
      "split gear: the resonance falls by sqrt(Cr_split/Cr) within 5 %% (ratio %.4f)" % ratio)

# margins: null wherever the loop was open
for r in rs:
    if r["loop"] == "open":
        check(r["gain_margin_db"] is None and r["phase_margin_deg"] is None,
              "%s: margins null with the loop open" % r["label"])
# closed: L = (kp + ki/s) gyro/pump (labs/servo.md, "Analysis"); its 0 dB
# crossing found here by straight lines between the points in log f
def phase_margins(r, p):
    pts = r["points"]
    pms = []
    for a, b in zip(pts, pts[1:]):
        def loop(pt):
            s = 2j * math.pi * pt["freq_hz"]
            g = 10 ** (pt["gyro_pump_db"] / 20) * cmath.exp(1j * math.radians(pt["gyro_pump_deg"]))
            return (p["kp"] + p["ki"] / s) * g
        la, lb = loop(a), loop(b)
        da, db = 20 * math.log10(abs(la)), 20 * math.log10(abs(lb))
        if (da > 0) != (db > 0):
            u = da / (da - db)
            pa, pb = math.degrees(cmath.phase(la)), math.degrees(cmath.phase(lb))
            pb = pa + ((pb - pa + 180) % 360 - 180)
            pm = 180 + pa + u * (pb - pa)
            pms.append((pm + 180) % 360 - 180)
    return pms
r = rs[0]
pms = phase_margins(r, rig[0])
check(len(pms) > 0, "%s: the sweep spans the loop's cut-off (its 0 dB crossing)" % r["label"])
if pms:
    pm = min(pms)
    check(r["phase_margin_deg"] is not None and abs(r["phase_margin_deg"] - pm) < 5,
          "%s: phase margin %s deg, within 5 deg of %.1f worked out here from the points"
          % (r["label"], r["phase_margin_deg"], pm))

# unwrapped: the last response's gyro/pump lags past -180 deg; the session
# holds each phase as read, in (-180, 180]
raw = [float(v) for v in sys.argv[5].split()]
ph = [pt["gyro_pump_deg"] for pt in rs[4]["points"]]
check(len(raw) == len(ph), "the raw phases are the last response's (%d, %d)" % (len(raw), len(ph)))
check(ph[-1] < -180, "gyro/pump lags past -180 deg, unwrapped: %s" % ["%.1f" % x for x in ph])
check(all(-180 < x <= 180 for x in raw) and raw[-1] > 0,
      "the session holds them as read, wrapped: %s" % ["%.1f" % x for x in raw])
check(all(abs(((a - b) / 360) - round((a - b) / 360)) < 1e-9 for a, b in zip(ph, raw)),
      "each unwrapped phase is the one read, by whole turns")
check(all(b - a < 1 for a, b in zip(ph, ph[1:])) and -180 < ph[0] <= 180,
      "the unwrapped phase falls along the sweep from a first point in (-180, 180]")
check(doc["reversals"] == [] and doc["limit_cycles"] == [],
      "no record, so no reversal rows and no limit cycles")
print("\n".join(out))
X
# the last sweep's raw gyro/pump phases, as the session holds them
raw=$(awk '$1 == "reading" { r = $4 } $2 == "gyro_pump_deg" { ph[++n] = $3 }
	END { for (k = n - 7; k <= n; k++) printf "%s ", ph[k] }' swept.bts)
python3 check.py swept.json swept.bts p-normal.txt p-split.txt "$raw" >checks.txt 2>&1
ok "the JSON parses and the checks ran ($(tail -n 1 checks.txt))" grep -q '^ok no record' checks.txt
while IFS= read -r l; do
	case $l in
	"ok "*) pass "analyze --json: ${l#ok }" ;;
	"bad "*) fail "analyze --json: ${l#bad }" ;;
	*) fail "analyze --json: $l" ;;
	esac
done <checks.txt

# The reversal rows and limit cycles come from records: the reversal
# session's two records, with the record's own figures.
"$B" analyze --json rev.bts >rev.json
ok "reversals: a row per record, with its backlash and its figures as recorded" python3 -c "
import json, sys
d = json.load(open('rev.json'))
rows = d['reversals']
assert [r['backlash'] for r in rows] == [1, 0], rows
assert set(rows[0]) >= {'label', 'backlash', 'reversals', 'torque_sign_changes', 'stall_s', 'overshoot'}
assert abs(rows[0]['stall_s'] - $(field 1 stall_s)) < 1e-9 and rows[1]['reversals'] == $(field 2 reversals), rows
assert d['responses'] == []
"

# --- benchtop(1)'s table of the bench's parameters is what params says ----
ok "benchtop(1) 'The servo bench' gives each parameter's unit, range and default as params prints them" \
	man_params_match servo "$MAN" 19

# --- eq (5) where it holds: a far zero and a stiff drive -----------------
# With cg 1e4 the gear's zero Cr/cg = 5200 rad/s lies above 20 sqrt(Cr/J2)
# = 2884, and at i 100 the motor's inertia at the load (Jm i^2 = 100 kg m^2,
# a 25th of J2) leaves the load on a drive that holds its speed: the
# fitted omega_n must come within 2 % of sqrt(Cr/J2) (issue 10). At the
# default i 300 (J1 = 900) the drive's droop moves it some 2.6 % away.
"$B" run servo --seed 7 -o far.bts -e \
	'set noise 0; set backlash 0; set Ms 0; set Mc 0; set cg 10000; set i 100; set loop open; track const 20; wait 5; sweep 2 60 30' \
	>far.out 2>far.err
ok "the far-zero sweep runs (exit 0, nothing on stderr)" [ $? -eq 0 -a ! -s far.err ]
"$B" analyze --json far.bts >far.json
params_after "set cg 10000; set i 100"
wn=$(awk '$1 == "Cr" { cr = $2 } $1 == "J2" { j2 = $2 } END { printf "%.6f", sqrt(cr / j2) }' params.txt)
fit_wn=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["responses"][0]["fit"]["omega_n"])' far.json 2>/dev/null)
ok "far zero, stiff drive: the fitted omega_n $fit_wn rad/s is within 2 % of sqrt(Cr/J2) = $wn" \
	awk -v a="$fit_wn" -v b="$wn" 'BEGIN { d = a / b - 1; exit !(b > 100 && a > 0 && d < 0.02 && d > -0.02) }'

# --- What analyze says to do on an empty session works ------------------
# Its three recipes, taken from its own words, each run on a fresh bench:
# the reversals give a reversal row, the response one response whose
# resonance lies near sqrt(Cr/J2), the limit cycle a limit cycle.
"$B" run servo -o empty.bts -e 'params' >/dev/null 2>&1
"$B" analyze empty.bts | tr '\n' ' ' | tr -s ' ' >hint.txt
python3 - hint.txt >hint-cmds.txt <<'X'
import re, sys
t = open(sys.argv[1]).read()
rev = re.search(r"For the reversals: (.*?)\. For a frequency", t)
resp = re.search(r"For a frequency response: (.*?) \(", t)
lc = re.search(r"For a limit cycle: no friction \((.*?)\), (.*?), then (.*?)\. help", t)
if rev and resp and lc:
    print(rev.group(1))
    print(resp.group(1))
    print("; ".join(lc.groups()))
X
ok "analyze on an empty session names its three recipes ($(wc -l <hint-cmds.txt) found)" \
	[ "$(wc -l <hint-cmds.txt)" -eq 3 ]
"$B" run servo --seed 7 -o hint-rev.bts -e "$(sed -n 1p hint-cmds.txt)" >/dev/null 2>&1
"$B" run servo --seed 7 -o hint-resp.bts -e "$(sed -n 2p hint-cmds.txt)" >/dev/null 2>&1
"$B" run servo --seed 7 -o hint-lc.bts -e "$(sed -n 3p hint-cmds.txt)" >/dev/null 2>&1
for k in rev resp lc; do "$B" analyze --json hint-$k.bts >hint-$k.json 2>/dev/null; done
ok "the reversal recipe gives a reversal row with a stall" python3 -c '
import json, sys
d = json.load(open("hint-rev.json"))
sys.exit(not (len(d["reversals"]) == 1 and d["reversals"][0]["stall_s"] > 0.1))'
ok "the response recipe gives a response with its resonance within 5 % of sqrt(Cr/J2)" python3 -c '
import json, math, sys
d = json.load(open("hint-resp.json"))
f = d["responses"][0]["resonance"]["freq_hz"] if d["responses"] else None
sys.exit(not (f and abs(2 * math.pi * f / math.sqrt(5.2e7 / 2500) - 1) < 0.05))'
ok "the limit-cycle recipe gives a limit cycle" python3 -c '
import json, sys
d = json.load(open("hint-lc.json"))
sys.exit(not (len(d["limit_cycles"]) == 1 and d["limit_cycles"][0]["amplitude_mrad_s"] > 0.5))'

# --- export --------------------------------------------------------------
"$B" export rev.bts -d csv >export.txt
ok "export writes readings.csv and each reading's recorder trace" \
	[ "$(cat export.txt)" = "wrote csv/readings.csv
wrote csv/reading-1-recorder.csv
wrote csv/reading-2-recorder.csv" ]
ok "the trace's CSV has the recorder's columns and its 4000 rows" \
	[ "$(head -n 1 csv/reading-1-recorder.csv)" = "t_s,command,pump,tacho,gyro" -a \
		"$(wc -l <csv/reading-1-recorder.csv)" -eq 4001 ]
ok "its rows are the session's (to the CSV's 10 digits)" awk -F '[ ,]' '
	NR == FNR { for (k = 1; k <= 5; k++) v[FNR, k] = $k; next }
	FNR > 1 { for (k = 1; k <= 5; k++) { e = $k - v[FNR - 1, k]; if (e < 0) e = -e
		a = v[FNR - 1, k] < 0 ? -v[FNR - 1, k] : v[FNR - 1, k]; if (e > 1e-9 * (a + 1e-3)) bad++ } n++ }
	END { exit !(n == 4000 && !bad) }' trace1.txt csv/reading-1-recorder.csv
"$B" export swept.bts -d swept-csv >export.txt
ok "a swept session exports its points: no traces, one row each" \
	[ "$(cat export.txt)" = "wrote swept-csv/readings.csv" -a \
		"$(wc -l <swept-csv/readings.csv)" -eq $(($(grep -c '^reading ' swept.bts) + 1)) ]
ok "with the analyser's columns" \
	sh -c "head -n 1 swept-csv/readings.csv | grep -q 'freq_hz,gyro_tacho_db,gyro_tacho_deg,tacho_pump_db,tacho_pump_deg,gyro_pump_db,gyro_pump_deg'"
finish
