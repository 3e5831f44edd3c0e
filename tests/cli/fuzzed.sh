# tests/cli/fuzzed.sh - the three statements a fuzzer found inside the
# accepted ranges that the fixed-step integrator could not hold (issue 7),
# run as a user would. Before the error-controlled driver: the free bar's
# 15 mm release grew to 2.9e10 mm with no error; the forced bench stopped
# with "model diverged" at c 2000 and bent the voltmeter at c 1240 with a
# phase of 0 or 1 degree; the gear wattmeter read 68 W for a true 50.3 W.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
cd "$T"

# free: heavy damping on a light bar; an overdamped release never passes
# its start, so the pen (0.15 mm of line width aside) stays within 15 mm
$B run free -e 'set ideal 1; set a 0.05; set b 0.05; set L 0.3; set K 20000; set a 0.3; set mbar 0.2; set mstylus 0; set mspring 0; set c 100; set Tf 0; wait 1; release 15; wait 6; record' \
	-o free.bts >free.out 2>&1
ok "free, c 100 on a 0.2 kg bar: the run succeeds" grep -q 'trace of 300 mm kept' free.out
$B export free.bts -d csv >/dev/null 2>&1
ok "free: the trace never leaves the 15 mm it was released from" \
	awk -F, 'NR > 1 { v = $NF < 0 ? -$NF : $NF; if (v > m) m = v } END { exit !(NR > 1000 && m <= 15.2) }' \
	csv/reading-1-paper.csv

# forced: a thick damper far out on the bar. The steady state in closed
# form: I = mbar L^2/3 + Mex dex^2, k = K a^2, C = C_air + c dc^2 (air and
# pivot 4.75 N s/m at 0.5 m), W the disc (half the motor), X at the pickup.
closed() { # c -> "amplitude_mm phase_deg"
	awk -v c="$1" 'BEGIN {
		I = 2 * 0.8 * 0.8 / 3 + 4 * 0.4 * 0.4; k = 3000 * 0.7 * 0.7
		C = 4.75 * 0.25 + c * 0.8 * 0.8; W = 2 * 3.14159265358979 * 150 / 60
		F = 2e-4 * 0.4 * W * W; re = k - I * W * W; im = C * W
		printf "%.6g %.4f", 1000 * 0.75 * F / sqrt(re * re + im * im), atan2(im, re) * 180 / 3.14159265358979 }'
}
for c in 2000 1240; do
	$B run forced -e "set ideal 1; set dc 0.8; set c $c; set speed 300; strobe on; start; wait 12; record" \
		-o forced.bts >forced.out 2>&1
	ok "forced, c $c at dc 0.8: the run succeeds, the meter whole" \
		sh -c "grep -q 'meter 0.000' forced.out && ! grep -q 'damaged\|diverged' forced.out"
	set -- $(closed $c)
	ok "forced, c $c: amplitude within 0.1 % and phase within 0.5 deg of the closed form ($1 mm, $2 deg)" \
		awk -v want="$1" -v ph="$2" '$1 == "num" { v[$2] = $3 }
		END { a = v["amplitude_mm"]; p = v["phase_deg"]; d = a / want - 1
		      exit !(a > 0 && d < 1e-3 && d > -1e-3 && p - ph < 0.5 && ph - p < 0.5) }' \
		forced.bts
done

# gear: a 1.25 ms motor (J 0.01, Ra 0.5, kphi 2). Alone and settled, the
# wattmeter reads the motor's loss a0 + a1 N + a2 N^2 = 25 + 0.03 N +
# 1.5e-5 N^2 W (labs/gear.md, "Constants") at the tachometer's N.
$B run gear -e 'set ideal 1; set J 0.01; set Ra 0.5; set kphi 2; start; trim 640; wait 5; record' \
	-o gear.bts >gear.out 2>&1
ok "gear, a 1.25 ms motor: the wattmeter reads the motor's loss at its speed" \
	awk '$1 == "num" { v[$2] = $3 }
	END { n = v["speed_rpm"]; w = v["watts"]; want = 25 + 0.03 * n + 1.5e-5 * n * n; d = w - want
	      exit !(n > 600 && d < 1 && d > -1) }' gear.bts
finish
