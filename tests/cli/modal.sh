# tests/cli/modal.sh - the modal bench from the command line: what it
# refuses (and that a refusal changes nothing), a script waiting on its
# tests, what record keeps in a saved session and its replay, the shaker's
# stroke, analyze --json's object, export, and benchtop(1)'s table of the
# bench's parameters against params.
#
# The physics is checked against closed forms in the unit tests
# (tests/unit/test_modal_*.c); here what matters is the bench as a script
# and a session file meet it.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
MAN=$(cd "$(dirname "$0")/../.." && pwd)/man/benchtop.1
cd "$T"

# --- Bad input: refused with a clear message, and nothing changed --------
# refused DESC SETUP CMD MESSAGE: tests/cli/lib.sh, refused_on.
refused() { refused_on modal knl "$@"; }

refused "burst before a low-level test" "set level 0.1" "burst 2 5" \
	"burst: no low-level test has found mode 2 yet: run random or stepped first"
refused "appropriate before a low-level test" "set level 0.1" "appropriate 2" \
	"appropriate: no low-level test has found mode 2: run random or stepped first"
refused "a mode the structure does not have" "set level 0.1" "burst 4 5" \
	"burst's MODE: the supported structure has modes 1 to 3, not 4"
refused "a mode the harmonic structure does not have" "set case harmonic" "appropriate 3" \
	"appropriate: the harmonic structure has modes 1 to 2, not 3"
refused "modes past the structure's" "set case harmonic" "set modes 3" \
	"modes: the harmonic structure has 2 modes, and modes is 3"
refused "validate before a fit" "random 0.2 64; set rigid mass" "validate 16" \
	"validate: mode 2 is kept but not fitted (no decay yet): burst it first"
refused "a random test too short" "set level 0.1" "random 0.2 8" \
	"random: SECONDS from 16 (4 records of 4 s, df 0.25 Hz) to 2048, not 8"
refused "a random test of no force" "set level 0.1" "random 0 64" \
	"random: LEVEL is a force above 0 N rms, not 0"
refused "a shaker the structure does not have" "set case harmonic" "shake 3 5 1" \
	"shake: the shakers are 1 to 2, not 3"
refused "a shaker past half of fs" "set fs 100" "shake 1 60 1" \
	"shake: 0 to 50 Hz (half of fs) and 0 to 100 N, not 60 Hz, 1 N"

# A level the shakers' stroke cannot give at ideal 1 (the support mode at
# 0.4 Hz, no roll-off of the force below 3 Hz) names the most they can.
"$B" run modal -e 'set ideal 1; random 0.2 64' >stroke.txt 2>stroke.err
ok "random at a level past the stroke is refused, naming the most it may be ($(cat stroke.err))" \
	grep -qE '^-e:1: random: 0.2 N rms would move a mass [0-9.]+ mm rms, its peaks past the shakers. 25 mm stroke: at most 0\.[0-9]+ N here$' stroke.err

# --- A script waits on the tests ----------------------------------------
# random takes its SECONDS of simulated time (and a settling before it),
# and the command after it waits until it ends.
"$B" run modal --seed 3 -o ll.bts -e 'random 0.2 32; record; appropriate 2' >ll.txt 2>ll.err
ok "a script with a random test runs (exit 0, nothing on stderr)" [ $? -eq 0 -a ! -s ll.err ]
t_rec=$(awk '$1 == "log" && $3 == "record" { print $2 }' ll.bts)
ok "record waited for the 32 s test to end (logged at $t_rec s)" \
	awk -v t="$t_rec" 'BEGIN { exit !(t >= 32) }'
ok "the random test said what it found" grep -q '^random test: [0-9] modes' ll.txt
ok "appropriate printed mode 2's force pattern" grep -q '^mode 2' ll.txt
ok "the reading is kind lowlevel, labelled lowlevel" \
	grep -qx 'reading 1 [0-9.]* "lowlevel"' ll.bts
ok "it keeps the FRF matrix as a trace" grep -q '^trace frf ' ll.bts
ok "and the MMIF" grep -q '^trace mmif ' ll.bts
"$B" script ll.bts >ll-script.txt
"$B" run modal -f ll-script.txt -o again.bts >/dev/null 2>&1
ok "the session replays to the same file byte for byte" cmp -s ll.bts again.bts
echo readings | "$B" shell ll.bts >out.txt 2>err.txt
ok "opened, it holds its one reading" grep -q 'resumed ll.bts: 1 reading' err.txt

# --- A burst that the stroke clips stays inside it -----------------------
# The support mode at 0.4 Hz, 1 % damped: 0.2 N at resonance would take a
# mass half a metre; the drive is cut, and the mass stays inside 25 mm.
"$B" run modal --seed 3 -o clip.bts -e \
	'set ideal 1; random 0.1 256; record; burst 1 20; record' >clip.txt 2>clip.err
ok "a clipped burst of the support mode runs" [ $? -eq 0 -a ! -s clip.err ]
ok "and says the drive is clipped" grep -q 'the drive is clipped to' clip.txt
ok "and turned down again as the mass nears the stroke" grep -q 'of the 25 mm stroke: the drive is turned down to' clip.txt
num() { awk -v k="$2" '$1 == "reading" { r = $2 } r == n && $1 == "num" && $2 == k { print $3 }' n="$3" "$1"; }
ok "its reading says clipped 1" [ "$(num clip.bts clipped 2)" = 1 ]
stroke=$(num clip.bts stroke_mm 2)
ok "and the largest excursion, $stroke mm, is inside the 25 mm stroke" \
	awk -v s="$stroke" 'BEGIN { exit !(s > 5 && s <= 25) }'

# --- analyze --json: the issue's object ----------------------------------
"$B" analyze --json clip.bts >clip.json 2>json.err
ok "analyze --json runs on a modal session" [ $? -eq 0 -a ! -s json.err ]
if command -v python3 >/dev/null; then
	ok "the object has lab modal, modes, mmif, fits and validation, typed as the issue says" python3 -c "
import json
d = json.load(open('clip.json'))
assert d['lab'] == 'modal'
assert isinstance(d['modes'], list) and len(d['modes']) >= 2, d['modes']
for m in d['modes']:
    assert set(m) >= {'mode', 'freq_hz', 'zeta', 'shape', 'm'}, m
    assert len(m['shape']) == 3
assert set(d['mmif']) >= {'freq_hz', 'value', 'dips_hz'}
assert len(d['mmif']['freq_hz']) == len(d['mmif']['value']) > 10
f = d['fits']
assert len(f) == 1 and f[0]['mode'] == 1, f
assert set(f[0]) >= {'label', 'mode', 'm', 'c', 'k', 'terms', 'residual', 'modes_kept', 'rigid'}
for t in f[0]['terms']:
    assert set(t) >= {'modes', 'powers', 'coef'} and len(t['modes']) == len(t['powers'])
assert d['validation'] == []
"
else
	fail "python3 is not installed (make deps installs it)"
fi

# --- export: the readings and each trace as CSV ---------------------------
"$B" export ll.bts -d csv >export.txt 2>&1
ok "export writes the readings and the FRF and MMIF traces" \
	sh -c "grep -qx 'wrote csv/readings.csv' export.txt && grep -qx 'wrote csv/reading-1-frf.csv' export.txt && grep -qx 'wrote csv/reading-1-mmif.csv' export.txt"
ok "the FRF's CSV has a column for each entry of the matrix and the coherences" \
	sh -c "head -n 1 csv/reading-1-frf.csv | grep -q '^freq_hz,H11_re,H11_im,.*H33_im,coh1,coh2,coh3$'"

# --- benchtop(1)'s table of the bench's parameters is what params says ----
if command -v python3 >/dev/null; then
	ok "benchtop(1) 'The modal bench' gives each parameter's unit, range and default as params prints them" \
		man_params_match modal "$MAN" 21
fi

finish
