# tests/cli/forklift.sh - the forklift bench from the command line: what it
# refuses (and that a refusal changes nothing), a script waiting on the
# knock and the fit, what record keeps in a saved session and its replay,
# the elastic model's fit with ideal 1, analyze --json's object, export,
# and benchtop(1)'s table of the bench's parameters against params.
#
# The physics is checked against closed forms in the unit tests
# (tests/unit/test_forklift_*.c) and the lab sheet's figures in
# tests/cli/sheets.sh; here what matters is the bench as a script and a
# session file meet it.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
MAN=$(cd "$(dirname "$0")/../.." && pwd)/man/benchtop.1
cd "$T"

# --- Bad input: refused with a clear message, and nothing changed --------
# refused DESC SETUP CMD MESSAGE: tests/cli/lib.sh, refused_on.
refused() { refused_on forklift k3 "$@"; }

refused "a parameter below its bound" "set k3 5e6" "set k1 1e5" \
	"k1 must be from 500000 to 1e+07 N/m; 1e5 is out of range"
refused "a parameter above its bound" "set k3 5e6" "set c3 3e5" \
	"c3 must be from 2000 to 200000 N*s/m; 3e5 is out of range"
refused "elements above 200" "set k3 5e6" "set elements 201" \
	"elements must be from 2 to 200; 201 is out of range"
refused "elements below 2" "set k3 5e6" "set elements 1" \
	"elements must be from 2 to 200; 1 is out of range"
refused "elements not whole" "set k3 5e6" "set elements 10.5" \
	"elements takes a whole number of beam elements, 2 to 200, not 10.5"
refused "fit with no record" "set k3 5e6" "fit 4" \
	"fit needs a record: knock the mast first (bump 0.8)"
refused "simulate with no record" "set k3 5e6" "simulate" \
	"simulate needs a record: knock the mast first (bump 0.8)"
refused "a truck with a stiffness not positive" "set k3 5e6" "truck 5e6 3e6 -1 2500 4000 4e4" \
	"truck: k3 must be positive, not -1"
refused "a truck with a damper of nothing" "set k3 5e6" "truck 5e6 3e6 12e6 0 4000 4e4" \
	"truck: c1 must be positive, not 0"
refused "a knock of no speed" "set k3 5e6" "bump 0" \
	"bump takes the knock's tip speed, above 0 and up to 10 m/s, not '0'"
refused "fit with starts past 100" "bump 0.8" "fit 101" \
	"fit takes the further starts, a whole number from 0 to 100, or stop; not '101'"

# --- A script waits for the knock and the fit ----------------------------
# The next statement waits for the record to be whole (5 s) and the fit to
# end; the reading after the fit is stamped at its end, past 5 s.
$B run forklift --seed 3 -e 'set model fe; set elements 4; set ideal 1;
	truck 5e6 3e6 12e6 2500 4000 4e4; bump 0.8; record; fit 1; record; fit stop' \
	-o fe.bts >fe.out 2>fe.err
ok "a script's knock, fit and records are taken" [ $? -eq 0 -a ! -s fe.err ]
ok "the reading after the knock is at its end, 5 s" grep -q '^reading 1 "record 1" at t=5.000 s' fe.out
ok "the reading after the fit is at the fit's end, later" \
	awk '/^reading 2 "fit 1" at t=/ { t = $0; sub(/.* at t=/, "", t); ok = t + 0 > 5 } END { exit !ok }' fe.out
ok "a line is said as each start begins" sh -c \
	"grep -q '^fit (fe, 4 elements), record 1: start 1, the values now, and 1 random$' fe.out &&
	[ \$(grep -c '^fit: start 2 of 2, best S ' fe.out) -eq 1 ]"
ok "fit stop after the fit finds none under way, and says so" grep -qx 'no fit under way to stop' fe.out
# what truck says is one line with no number in it
ok "truck's values are not echoed" sh -c \
	"grep -qx 'another truck is on the bench, its values hidden: bump it for its record' fe.out &&
	! grep -n 'truck is on the bench' fe.out | grep -q '[0-9]:.*[0-9]'"
"$B" analyze --json fe.bts >fe.json 2>&1
# The elastic model with ideal 1 from the middle of the ranges: the truck
# of the command above, k3 and c3 within 1 %, the tyres within 10 %, S
# down by 10^4 at least.
ok "the elastic fit with ideal 1 finds the truck (k3, c3 1 %, tyres 10 %, S / 1e4)" python3 -c "
import json
f = json.load(open('fe.json'))['fits'][0]
want = {'k1': 5e6, 'k2': 3e6, 'k3': 12e6, 'c1': 2500, 'c2': 4000, 'c3': 4e4}
tol = {'k1': .1, 'k2': .1, 'k3': .01, 'c1': .1, 'c2': .1, 'c3': .01}
assert f['model'] == 'fe' and f['elements'] == 4, f
assert all(abs(f['params'][k] / w - 1) < tol[k] for k, w in want.items()), f['params']
assert f['S_start'] >= 1e4 * f['S'] and f['start']['k3'] == 4.47e6, f
assert f['truck'] == want, f['truck']
"
ok "analyze --json holds the issue's keys" python3 -c "
import json
d = json.load(open('fe.json'))
assert d['lab'] == 'forklift'
assert set(d['records'][0]) >= {'label', 'tip_speed', 'peak_mpa'}
f = d['fits'][0]
assert set(f) >= {'label', 'model', 'start', 'params', 'std_error', 'S_start', 'S', 'iterations', 'starts'}
assert set(f['params']) == {'k1', 'k2', 'k3', 'c1', 'c2', 'c3', 'q'}
assert [m['model'] for m in d['modes']] == ['rigid', 'fe'] and len(d['modes'][0]['freq_hz']) == 3
hz = d['modes'][1]['freq_hz']
assert hz == sorted(hz) and 0 < len(hz) <= 2 * 4 + 3 and hz[-1] < 250, hz
assert d['sensitivity'] == []
"

# --- The session file: the record, the model, the fit, and a replay ------
ok "the fit's reading keeps the record and the model's stress" \
	grep -q '^trace gauge 3 2501 t_s record_mpa model_mpa$' fe.bts
ok "and S against the fit's slices" grep -q '^trace fit 6 [0-9]* slice start iteration window_s S best_S$' fe.bts
"$B" script fe.bts >fe-script.txt
"$B" run forklift -f fe-script.txt -o again.bts >/dev/null 2>&1
ok "the session replays to the same file byte for byte (the fit again)" cmp -s fe.bts again.bts
echo readings | "$B" shell fe.bts >out.txt 2>err.txt
ok "opened, it holds its two readings" grep -q 'resumed fe.bts: 2 readings' err.txt
"$B" export fe.bts -d exp >/dev/null 2>&1
ok "export writes the record as CSV" sh -c "ls exp | grep -q gauge && head -1 exp/*gauge*.csv | grep -q t_s"

# --- benchtop(1) lists the bench's parameters as params does -------------
ok "benchtop(1)'s table of the forklift bench's parameters is params'" man_params_match forklift "$MAN" 31
finish
