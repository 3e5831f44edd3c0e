#!/bin/sh
# tests/bench.sh BUILD PROG - the figures `make bench` prints: the free
# bench's model speed against real time, the memory a whole free lab holds,
# a whole experiment in `benchtop run`, the free analysis of a session of
# 20000 readings, the servo bench's speed against real time with backlash
# and friction on (tests/bench/bench_servo.c), its 40-point sweep and 60 s
# reversal test in `benchtop run` and its screen with the scopes running,
# the modal bench's speed against real time (tests/bench/bench_modal.c) and
# a whole modal identification in `benchtop run`, the forklift bench's
# simulation and fit (tests/bench/bench_forklift.c and in `benchtop run`),
# what a paused bench costs and how long the screen stalls
# while it autosaves a big session (tests/bench/screen_probe.py), and what
# the screen costs a remote user (start-up to the first frame, peak memory
# fresh and with a lab's session open, terminal bytes/s and CPU while the
# trace animates and while nothing moves), measured with
# ../shared/tools/ttymeter. Medians of several runs; a shared machine makes
# any one run noisy.
build=${1:-build}
prog=${2:-./benchtop}
case $prog in /*) ;; *) prog=$(pwd)/$prog ;; esac
meter=${TTYMETER:-$(pwd)/../shared/tools/ttymeter}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export HOME=$tmp XDG_DATA_HOME=$tmp

median() { sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }

echo "== engine: the free bench's model (targets: 20000 x real time with 1 kHz output)"
"$build/tests/bench_free" 600

echo "== memory: a whole free lab in a bench, spring test and 100 traces (target: under 10 MB)"
"$build/tests/bench_memory" 100

echo "== benchtop run: spring test, six masses, analysis (one process each)"
script=$tmp/exp.txt
{
	for m in 0.5 1 1.5 2 2.5 3 3.5 4 4.5 5; do echo "hang $m; record"; done
	echo "hang 0"
	for m in 0 0.2 0.4 0.6 0.8 1.0; do echo "set M $m; release 15; wait 6.5; record"; done
	echo "analyze"
} >"$script"
for i in 1 2 3 4 5 6 7; do
	s=$(date +%s%N)
	"$prog" run free -f "$script" -o "$tmp/exp.bts" >/dev/null
	e=$(date +%s%N)
	echo $(((e - s) / 1000000))
done | median | sed 's/^/  whole experiment (39 s simulated): median ms = /'

echo "== benchtop analyze: a free session of 20000 readings (10000 releases, each recorded twice)"
mscript=$tmp/many.txt
awk 'BEGIN { for (i = 0; i < 10000; i++) print "release 5; wait 0.01; record; record" }' >"$mscript"
"$prog" run free -f "$mscript" -o "$tmp/many.bts" >/dev/null
for i in 1 2 3; do
	s=$(date +%s%N)
	"$prog" analyze "$tmp/many.bts" >/dev/null
	e=$(date +%s%N)
	echo $(((e - s) / 1000000))
done | median | sed 's/^/  reading the file and the analysis: median ms = /'
rm -f "$tmp/many.bts"

echo "== benchtop run: the forced bench's full sweep, three dampings to steady state"
fscript=$tmp/forced.txt
{
	echo "strobe on; set gain 10; set range 10; start"
	for oil in none tellus vitrea; do
		echo "set oil $oil"
		for rpm in 100 200 300 400 500 600 650 680 700 710 720 750 800 900 1000 1100 1200 1300 1400 1500; do
			echo "set speed $rpm; wait 15; record"
		done
	done
	echo "analyze"
} >"$fscript"
sim=$(awk '/wait/ {n++} END {print n * 15}' "$fscript")
for i in 1 2 3 4 5 6 7; do
	s=$(date +%s%N)
	"$prog" run forced -f "$fscript" -o "$tmp/forced.bts" >/dev/null
	e=$(date +%s%N)
	echo $(((e - s) / 1000000))
done | median >"$tmp/forced.ms"
fms=$(cat "$tmp/forced.ms")
echo "  60 readings, $sim s simulated: median ms = $fms" \
	"($(awk -v s="$sim" -v m="$fms" 'BEGIN { printf "%.0f", s / (m / 1000) }') x real time," \
	"process start and analysis included)"

echo "== benchtop run: the gear bench's whole procedure (motor alone, 1-4 kg, 11 speeds)"
gscript=$tmp/gear.txt
{
	echo "start"
	for n in 800 900 1000 1100 1200 1300 1400 1500 1600 1700 1800; do echo "trim $n; record"; done
	for kg in 1 2 3 4; do
		if [ "$kg" = 1 ]; then c=couple; else c=unlock; fi
		echo "stop; set variac 0; wait 25; $c; lock $kg; start"
		for n in 800 900 1000 1100 1200 1300 1400 1500 1600 1700 1800; do echo "trim $n; record"; done
	done
	echo "analyze"
} >"$gscript"
for i in 1 2 3 4 5 6 7; do
	s=$(date +%s%N)
	"$prog" run gear -f "$gscript" -o "$tmp/gear.bts" >/dev/null 2>&1
	e=$(date +%s%N)
	echo $(((e - s) / 1000000))
done | median >"$tmp/gear.ms"
gsim=$(sed -n 's/^time \([0-9.]*\)$/\1/p' "$tmp/gear.bts")
gms=$(cat "$tmp/gear.ms")
echo "  55 readings, $gsim s simulated: median ms = $gms" \
	"($(awk -v s="$gsim" -v m="$gms" 'BEGIN { printf "%.0f", s / (m / 1000) }') x real time," \
	"process start and analysis included)"

# verdict VALUE LIMIT: whether a figure keeps its target (at most LIMIT)
verdict() { awk -v v="$1" -v l="$2" 'BEGIN { print (v + 0 <= l + 0) ? "ok" : "MISSED (target " l ")" }'; }
probe=$(dirname "$0")/bench/screen_probe.py

echo "== engine: the servo bench, backlash and friction on (the defaults), the whole bench"
echo "   (model, recorder and analyser at every 1 ms tick) against real time"
"$build/tests/bench_servo" 600

# ratio VALUE LIMIT: VALUE as a fraction of its target and the verdict
ratio() {
	awk -v v="$1" -v l="$2" 'BEGIN { printf "%.2f of the target", v / l }'
	echo ": $(verdict "$1" "$2")"
}
# servo_run SCRIPT: the median wall ms of 7 runs of `benchtop run servo`, or
# the reason it stopped (the figure of a run that failed means nothing)
servo_run() {
	: >"$tmp/servo.ms"
	for i in 1 2 3 4 5 6 7; do
		s=$(date +%s%N)
		if ! "$prog" run servo -f "$1" -o "$tmp/servo.bts" >/dev/null 2>"$tmp/servo.err"; then
			echo "stopped: $(tail -n 1 "$tmp/servo.err")"
			return
		fi
		e=$(date +%s%N)
		echo $(((e - s) / 1000000)) >>"$tmp/servo.ms"
	done
	median <"$tmp/servo.ms"
}
# servo_line WHAT MS: the figure, simulated time against wall, and the target
servo_line() {
	case $2 in
	stopped*) echo "  $1: NOT MEASURED, the model $2" ;;
	*)
		ssim=$(sed -n 's/^time \([0-9.]*\)$/\1/p' "$tmp/servo.bts")
		echo "  $1, $ssim s simulated: median ms = $2" \
			"($(awk -v s="$ssim" -v m="$2" 'BEGIN { printf "%.0f", s / (m / 1000) }') x real time," \
			"process start and analysis included; $(ratio "$2" 2000))"
		;;
	esac
}

echo "== benchtop run: the servo bench's 40-point sweep 0.1..50 Hz and 60 s reversal test"
echo "   (target: each under 2 s, 2000 ms)"
# By default the sweep runs on the plain defaults: a 10 mrad/s sine and no
# bias, so the teeth cross the play and the load sticks at every swing, the
# dearest case for the located events. SERVO_SWEEP=sheet measures the lab
# sheet's working point instead (labs/servo_sheet.c: a steady 60 mrad/s
# keeps the teeth on one flank, with a 10 mrad/s sine).
case ${SERVO_SWEEP:-plain} in
sheet)
	sweep_how="lab sheet's bias: track const 60, 10 mrad/s sine"
	echo "track const 60; wait 10" >"$tmp/sweep.txt"
	echo "sweep 0.1 50 40 10" >>"$tmp/sweep.txt"
	;;
*)
	sweep_how="plain defaults, no bias, 10 mrad/s sine"
	echo "sweep 0.1 50 40" >"$tmp/sweep.txt"
	;;
esac
echo "analyze" >>"$tmp/sweep.txt"
servo_line "sweep, 40 points ($sweep_how)" "$(servo_run "$tmp/sweep.txt")"
printf 'track triangle 2 0.05; wait 60; record\nanalyze\n' >"$tmp/reversal.txt"
servo_line "reversal test (track triangle 2 0.05; wait 60; record), defaults' backlash and friction" \
	"$(servo_run "$tmp/reversal.txt")"

echo "== engine: the modal bench, the whole bench (structure, instruments at every 1 ms"
echo "   tick, acquisition at fs) against real time"
"$build/tests/bench_modal" 256

echo "== benchtop run: a whole modal identification (target: under 3 s, 3000 ms)"
echo "   a 64 s low-level random test, three appropriated bursts with their decays,"
echo "   the fits and the analysis, on the grounded chain (three flexible modes: on"
echo "   the supported defaults a 64 s test does not find the 0.4 Hz support mode)"
cat >"$tmp/modal.txt" <<'MODAL'
set case grounded
random 0.2 64
record
burst 1 5
record
burst 2 5
record
burst 3 5
record
analyze
MODAL
: >"$tmp/modal.ms"
mstop=
for i in 1 2 3 4 5; do
	s=$(date +%s%N)
	if ! "$prog" run modal -f "$tmp/modal.txt" -o "$tmp/modal.bts" >/dev/null 2>"$tmp/modal.err"; then
		mstop=$(tail -n 1 "$tmp/modal.err")
		break
	fi
	e=$(date +%s%N)
	echo $(((e - s) / 1000000)) >>"$tmp/modal.ms"
done
if [ -n "$mstop" ]; then
	echo "  NOT MEASURED: the run stopped: $mstop"
else
	mms=$(median <"$tmp/modal.ms")
	msim=$(sed -n 's/^time \([0-9.]*\)$/\1/p' "$tmp/modal.bts")
	echo "  $msim s simulated: median ms = $mms" \
		"($(awk -v s="$msim" -v m="$mms" 'BEGIN { printf "%.0f", s / (m / 1000) }') x real time," \
		"process start and analysis included; $(ratio "$mms" 3000))"
fi

echo "== engine: the forklift bench's model: one knock, the real truck's record, a whole"
echo "   fit (tests/bench/bench_forklift.c)"
"$build/tests/bench_forklift" 3

echo "== benchtop run: the forklift bench (targets: one simulation of the elastic model,"
echo "   N = 30, 5 s at 500 Hz, under 0.2 s, 200 ms; a whole fit with 4 further starts"
echo "   under 20 s, 20000 ms); each the median process time less the same process"
echo "   without it, side by side"
# fkrun NAME COMMANDS RUNS: the median ms of RUNS runs of COMMANDS into $tmp/NAME.ms
fkrun() {
	: >"$tmp/$1.ms"
	for i in $(seq "$3"); do
		s=$(date +%s%N)
		"$prog" run forklift --seed 7 -e "$2" >/dev/null 2>&1 || { echo "  NOT MEASURED: $2 failed"; return 1; }
		e=$(date +%s%N)
		echo $(((e - s) / 1000000)) >>"$tmp/$1.ms"
	done
	median <"$tmp/$1.ms"
}
base=$(fkrun base 'set model fe; bump 0.8' 7)
sim=$(fkrun sim 'set model fe; bump 0.8; simulate' 7)
echo "  knock and record alone: median ms = $base; with one simulate: $sim;" \
	"the simulation: ms = $((sim - base)) ($(ratio "$((sim - base))" 200))"
fit=$(fkrun fit 'set model fe; bump 0.8; fit 4' 3)
echo "  with fit 4 from the middle of the ranges (real truck): median ms = $fit;" \
	"the fit: ms = $((fit - base)) ($(ratio "$((fit - base))" 20000))"

echo "== a paused bench over 10 s, all its threads (targets: 10 ms of CPU, 3 wake-ups/s;"
echo "   an engine that woke every 10 ms took some 100 ms and 118 wake-ups/s)"
for lab in free forced; do
	case $lab in free) act=':release 15\r' ;; forced) act=':start\r' ;; esac
	for i in 1 2 3; do
		python3 "$probe" idle 10 --first "$act" 3 -- "$prog" --new "$lab" 2>/dev/null
	done >"$tmp/idle-$lab.txt"
	cpu=$(sed 's/.*cpu_ms=\([0-9]*\).*/\1/' "$tmp/idle-$lab.txt" | median)
	wps=$(sed 's/.*wakeups_per_s=\([0-9.]*\).*/\1/' "$tmp/idle-$lab.txt" | median)
	echo "  $lab, paused after running: median CPU ms = $cpu $(verdict "$cpu" 10)," \
		"median wake-ups/s = $wps $(verdict "$wps" 3)"
done

echo "== the screen while it autosaves a big session (target: no key waits longer than"
echo "   a frame, 50 ms; formatting on the screen's path took 300 to 700 ms)"
bscript=$tmp/big.txt
awk 'BEGIN { for (i = 0; i < 100; i++) print "release 15; wait 6; record" }' >"$bscript"
"$prog" run free -f "$bscript" -o "$tmp/big.bts" >/dev/null
for i in 1 2 3; do
	d=$tmp/stall$i
	mkdir -p "$d"
	XDG_DATA_HOME=$d python3 "$probe" stall 12 -- "$prog" open "$tmp/big.bts" 2>/dev/null
done >"$tmp/stall.txt"
longest=$(sed 's/.*longest_ms=\([0-9]*\).*/\1/' "$tmp/stall.txt" | median)
saves=$(sed 's/.*autosaves_in_window=\([0-9]*\).*/\1/' "$tmp/stall.txt" | median)
echo "  $(($(wc -c <"$tmp/big.bts") / 1000000)) MB session, 101 readings, 12 s with $saves autosave (median):" \
	"median longest wait for a key's echo, ms = $longest $(verdict "$longest" 50)"
rm -f "$tmp/big.bts"

echo "== a class on one server: N full-screen free benches at once, each in a pseudo-terminal"
echo "   of its own at 80x24, the trace being written (:release 20, again every 5 s), 20 s"
echo "   (targets: 0.3 % of a core each, real time kept by every one; SESSIONS=N sets N;"
echo "   engine_cpu_pct is the engine thread's share of cpu_pct, writes_per_s what wakes sshd)"
for n in 30 "${SESSIONS:-300}"; do
	r=$(python3 "$(dirname "$0")/bench/sessions.py" --sessions "$n" --seconds 20 -- "$prog" --new free 2>/dev/null)
	med=$(echo "$r" | sed 's/.*cpu_pct_median=\([0-9.]*\).*/\1/')
	echo "  N=$n: $r"
	echo "    median CPU % per session $med $(verdict "$med" 0.3)"
done

if [ ! -x "$meter" ] && [ ! -f "$meter" ]; then
	echo "== screen: skipped ($meter not found; set TTYMETER)"
	exit 0
fi
echo "== screen at 80x24 over a pseudo-terminal (targets: first frame 50 ms, 10 MB,"
echo "   animating <= 2500 B/s and 1% CPU, idle <= 100 B/s)"
for i in 1 2 3 4 5; do
	python3 "$meter" --seconds 1 --after 0.5 -- "$prog" --new free 2>/dev/null
done >"$tmp/start.txt"
printf '  first frame, median s: '
sed 's/.*first_output_s=\([0-9.]*\).*/\1/' "$tmp/start.txt" | median
printf '  peak memory, median kB: '
sed 's/.*peak_rss_kb=\([0-9]*\).*/\1/' "$tmp/start.txt" | median
# The session file of a lab class: 100 releases, each trace kept.
awk 'BEGIN { for (i = 0; i < 100; i++) print "release 15; wait 6.5; record" }' >"$tmp/lab.txt"
"$prog" run free -f "$tmp/lab.txt" -o "$tmp/lab.bts" >/dev/null
for i in 1 2 3; do
	rm -rf "$tmp/benchtop"
	python3 "$meter" --seconds 1 --after 1 -- "$prog" open "$tmp/lab.bts" 2>/dev/null
done >"$tmp/open.txt"
printf '  peak memory with a session of 100 free traces opened, median kB: '
sed 's/.*peak_rss_kb=\([0-9]*\).*/\1/' "$tmp/open.txt" | median
echo "    (the file's text, $(($(wc -c <"$tmp/lab.bts") / 1024)) kB, is read whole and formatted whole by the autosave)"
for i in 1 2 3; do
	python3 "$meter" --seconds 5 --after 1.5 --keys ':release 15\r' -- "$prog" --new free 2>/dev/null
done >"$tmp/anim.txt"
printf '  trace animating (release 15), median bytes/s: '
sed 's/.*bytes_per_s=\([0-9]*\).*/\1/' "$tmp/anim.txt" | median
printf '  trace animating, median CPU %%: '
sed 's/.*cpu_pct=\([0-9.]*\).*/\1/' "$tmp/anim.txt" | median
for i in 1 2 3; do
	python3 "$meter" --seconds 5 --after 1.5 -- "$prog" --new free 2>/dev/null
done >"$tmp/idle.txt"
printf '  nothing moving, median bytes/s: '
sed 's/.*bytes_per_s=\([0-9]*\).*/\1/' "$tmp/idle.txt" | median
printf '  nothing moving, median CPU %%: '
sed 's/.*cpu_pct=\([0-9.]*\).*/\1/' "$tmp/idle.txt" | median
for i in 1 2 3; do
	python3 "$meter" --seconds 5 --after 3 -- "$prog" --new forced 2>/dev/null
done >"$tmp/still.txt"
printf '  forced bench, motor stopped (the CRO holds its trace), median bytes/s: '
sed 's/.*bytes_per_s=\([0-9]*\).*/\1/' "$tmp/still.txt" | median
echo "== screen: the servo bench at 80x24 over a pseudo-terminal, its four recorder scopes"
echo "   running (track triangle 2 0.05); the same targets"
for i in 1 2 3 4 5; do
	python3 "$meter" --seconds 1 --after 0.5 -- "$prog" --new servo 2>/dev/null
done >"$tmp/servo-start.txt"
sfirst=$(sed 's/.*first_output_s=\([0-9.]*\).*/\1/' "$tmp/servo-start.txt" | median)
echo "  first frame, median s: $sfirst $(verdict "$sfirst" 0.05)"
for i in 1 2 3; do
	python3 "$meter" --seconds 5 --after 1.5 --keys ':track triangle 2 0.05\r' \
		-- "$prog" --new servo 2>/dev/null
done >"$tmp/servo-anim.txt"
sbytes=$(sed 's/.*bytes_per_s=\([0-9]*\).*/\1/' "$tmp/servo-anim.txt" | median)
scpu=$(sed 's/.*cpu_pct=\([0-9.]*\).*/\1/' "$tmp/servo-anim.txt" | median)
srss=$(sed 's/.*peak_rss_kb=\([0-9]*\).*/\1/' "$tmp/servo-anim.txt" | median)
echo "  scopes running, median bytes/s: $sbytes $(verdict "$sbytes" 2500)"
echo "  scopes running, median CPU %: $scpu $(verdict "$scpu" 1)"
echo "  scopes running, median peak memory kB: $srss $(verdict "$srss" 10000)"

# ---- the instructor's live view with 300 students (issue 13) ----
# 300 status files kept up as the students' benchtops would (saves/live.h:
# a write on a change of state at most every 2 s, a heartbeat every 30 s;
# here each student changes state every 10 s on average, so about 40
# writes a second in all), and benchtop class watch on a pseudo-terminal
# over 20 s: its CPU and the bytes it sends; then class status, timed.
echo "== live view: 300 students, benchtop class watch at 80x24 over 20 s, class status"
cls=$tmp/class300
"$prog" class init "$cls" >/dev/null 2>&1
python3 - "$cls/live" 300 30 <<'PY' &
import os, random, sys, time
d, n, secs = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
now = int(time.time())
st = [dict(login="s%03d" % i, readings=0, answers=0, sub=0, seen=0.0) for i in range(n)]
def write(s):
    t = int(time.time())
    text = ("benchtop-live 1\nlogin %s\nbench free\npid 1\nhost elsewhere\nstarted %d\n"
            "active %d\nseen %d\nreadings %d\nanswers %d\nsubmitted %d\nstate running\n"
            % (s["login"], now, t, t, s["readings"], s["answers"], s["sub"]))
    tmp = "%s/.%s.tmp" % (d, s["login"])
    with open(tmp, "w") as f:
        f.write(text)
    os.rename(tmp, "%s/%s.%016x.live" % (d, s["login"], 0))
    s["seen"] = time.monotonic()
for s in st:
    write(s)
end = time.monotonic() + secs
while time.monotonic() < end:
    t0 = time.monotonic()
    for s in st:
        if random.random() < 0.1 / 10:  # a change every 10 s, checked 10 times a second
            s["readings"] += 1
            write(s)
        elif t0 - s["seen"] > 30:
            write(s)
    time.sleep(max(0, 0.1 - (time.monotonic() - t0)))
PY
writer=$!
n=0
while [ "$(ls "$cls/live" | wc -l)" -lt 300 ] && [ $n -lt 200 ]; do sleep 0.05; n=$((n + 1)); done
python3 "$meter" --seconds 20 --after 2 -- "$prog" class watch "$cls" 2>/dev/null >"$tmp/watch.txt"
wbytes=$(sed 's/.*bytes_per_s=\([0-9]*\).*/\1/' "$tmp/watch.txt")
wcpu=$(sed 's/.*cpu_pct=\([0-9.]*\).*/\1/' "$tmp/watch.txt")
echo "  class watch, CPU %: $wcpu $(verdict "$wcpu" 1)"
echo "  class watch, bytes/s: $wbytes $(verdict "$wbytes" 2500)"
for i in 1 2 3 4 5; do
	s0=$(date +%s%N)
	"$prog" class status "$cls" >/dev/null
	echo $((($(date +%s%N) - s0) / 1000000))
done >"$tmp/status-ms.txt"
sms=$(median <"$tmp/status-ms.txt")
echo "  class status of 300, median ms: $sms $(verdict "$sms" 100)"
kill "$writer" 2>/dev/null
wait "$writer" 2>/dev/null
