# tests/cli/peaks.sh - the peaks command on every front end (run, shell):
# the table of a reading's cycles as a student reads them off the paper,
# and the analysis's log decrement agrees with it. The slope is fitted here
# from the listed amplitudes, by least squares in python3, and held to the
# delta `analyze --json` gives within the most that reading every amplitude
# to the rule (0.1 mm, labs/free.md, "Reading the peaks") can move it.
. "$(dirname "$0")/lib.sh"

"$BENCHTOP" commands | cut -f 1 >"$T/names.txt"
ok "benchtop commands lists peaks" grep -qx peaks "$T/names.txt"

# agree SEED M RELEASE: a run that ends in peaks, and its analysis
agree() {
	out=$T/run-$1-$2-$3
	"$BENCHTOP" run free --seed "$1" -e "set M $2; release $3; wait 6; record; peaks" \
		-o "$out.bts" >"$out.txt" 2>"$out.err" || {
		fail "seed $1, M $2 kg, release $3 mm: the run with peaks failed: $(cat "$out.err")"
		return
	}
	"$BENCHTOP" analyze "$out.bts" --json >"$out.json"
	python3 - "$out.txt" "$out.json" <<'PY' >"$out.check" 2>&1
import json, math, re, sys
rows, ln_ok = [], True
for line in open(sys.argv[1]):
    m = re.match(r'^\s*(-?\d+)\s+(\S+)\s+(\S+)\s+(\S+)\s+(\S+)\s*$', line)
    if not m or m.group(4) == '-':
        continue
    c, pp, ln = int(m.group(1)), float(m.group(4)), float(m.group(5))
    ln_ok = ln_ok and abs(ln - math.log(pp)) <= 0.0005 + 1e-12
    rows.append((c, pp))
cases = json.load(open(sys.argv[2]))["cases"]
delta = cases[-1]["log_decrement"]
n = len(rows)
if n < 4 or delta is None:
    print("FAIL: only %d whole cycles listed, delta %s" % (n, delta)); sys.exit(1)
cs = [c for c, _ in rows]
cbar = sum(cs) / n
sxx = sum((c - cbar) ** 2 for c in cs)
slope = sum((c - cbar) * math.log(a) for c, a in rows) / sxx
# each amplitude read to 0.1 mm is within 0.05 mm of what the analysis
# fits: the most that moves each ln, weighted as the fit weighs it
bound = sum(abs(c - cbar) / sxx * math.log(a / (a - 0.05)) for c, a in rows)
print("cycles %d..%d (%d), fitted %.6f, analysis %.6f, allowed %.6f" %
      (cs[0], cs[-1], n, -slope, delta, bound))
ok = ln_ok and abs(-slope - delta) <= bound and cases[-1]["cycles"] == cs[-1] - cs[0]
sys.exit(0 if ok else 1)
PY
	ok "seed $1, M $2 kg, release $3 mm: the listed cycles give the analysis's delta ($(cat "$out.check"))" \
		[ $? -eq 0 ]
}
agree 7 0 15
agree 3 5 40
agree 5 0 3
agree 9 1 -20

out=$T/run-7-0-15.txt
ok "the table names the reading and the rule" grep -qx 'reading 1 "M=0 kg", trace paper, read to 0.1 mm:' "$out"
ok "and has its header" grep -qx 'cycle   peak x  trough x  peak-to-peak  ln p-p' "$out"
ok "and says how many whole cycles" grep -qE '^[0-9]+ whole cycles, 1 to [0-9]+: a peak and the trough after it$' "$out"
# every value is read to the rule: one decimal
to_rule() {
	awk '/^ *-?[0-9]+ / && NF == 5 { n++; for (i = 2; i <= 4; i++) { if ($i != "-" && $i !~ /^[0-9]+\.[0-9]$/) bad = 1; if ($i ~ /\.[1-46-9]$/) fine++ } }
	     END { exit bad || n < 20 || !fine }' "$1"
}
ok "every position and amplitude is read to 0.1 mm" to_rule "$out"

# The shell lists the same table for the same seed and commands.
printf 'seed 7\nrelease 15\nwait 6\nrecord\npeaks\nquit\n' |
	"$BENCHTOP" shell free >"$T/shell.txt" 2>"$T/shell.err"
"$BENCHTOP" run free -e 'seed 7; release 15; wait 6; record; peaks' >"$T/run.txt"
sed -n '/^reading 1 "M=0 kg", trace paper/,/whole cycles/p' "$T/run.txt" >"$T/run.table"
sed -n '/reading 1 "M=0 kg", trace paper/,/whole cycles/p' "$T/shell.txt" |
	sed 's/^.*\(reading 1 "M=0 kg", trace paper\)/\1/' >"$T/shell.table"
ok "benchtop shell lists the same table as benchtop run ($(wc -l <"$T/run.table") lines)" \
	sh -c "[ \$(wc -l <'$T/run.table') -gt 20 ] && cmp -s '$T/run.table' '$T/shell.table'"

# peaks N: reading N, as readings numbers them; without N, the latest
# reading with a trace
"$BENCHTOP" run free --seed 2 -e 'release 15; wait 6; record; set M 1; release -10; wait 6; record; peaks; peaks 1' >"$T/n.txt" 2>&1
ok "peaks lists the latest reading's trace" grep -qx 'reading 2 "M=1 kg", trace paper, read to 0.1 mm:' "$T/n.txt"
ok "and peaks 1 the first's" grep -qx 'reading 1 "M=0 kg", trace paper, read to 0.1 mm:' "$T/n.txt"
"$BENCHTOP" run free --seed 2 -e 'release 15; wait 6; record; hang 0.5; record; peaks' >"$T/last.txt" 2>&1
"$BENCHTOP" run free --seed 2 -e 'hang 0.5; record; hang 0; release 15; wait 6; record; peaks' >"$T/first.txt" 2>&1
ok "a spring-test reading keeps the trace still on the drum, and peaks reads it" \
	grep -qx 'reading 2 "M=0 kg", trace paper, read to 0.1 mm:' "$T/last.txt"
ok "one taken before any release is passed over for the latest with a trace" \
	grep -qx 'reading 2 "M=0 kg", trace paper, read to 0.1 mm:' "$T/first.txt"

# What it cannot do, it says, and the run stops there (status 1).
"$BENCHTOP" run free -e 'peaks' >"$T/none.txt" 2>&1
ok "no reading yet: peaks says to release and record" \
	grep -q 'no reading with a trace yet: release MM, let the drum turn (wait 6), then record' "$T/none.txt"
"$BENCHTOP" run gear -e 'peaks' >"$T/gear.txt" 2>&1
st=$?
ok "the gear bench says it records no trace to read peaks off (status $st)" \
	sh -c "[ $st -eq 1 ] && grep -q 'the gear bench records no trace to read peaks off' '$T/gear.txt'"
"$BENCHTOP" run free -e 'hang 1; record; peaks 1' >"$T/notrace.txt" 2>&1
ok "a reading with no trace is named, with what to do" \
	grep -q 'reading 1 "hang 1 kg" has no trace: release MM' "$T/notrace.txt"
"$BENCHTOP" run free -e 'release 5; wait 1; record; peaks 3' >"$T/bad.txt" 2>&1
ok "a reading that is not there is refused with the numbers there are" \
	grep -q "peaks takes a reading's number, 1 to 1 as readings lists them, not '3'" "$T/bad.txt"
finish
