# tests/expect/run.sh LAB.exp - one whole lab on the screen (expect(1)
# drives benchtop on an 80x24 pseudo-terminal; screen.tcl), in a scratch
# HOME and data directory; then what it must have left: the terminal's
# modes as they were, and an autosave holding every reading, whose
# analysis comes out. tests/run-tests.sh runs it for each tests/expect/*.exp.
. "$(dirname "$0")/../cli/lib.sh"
exp=$1
lab=$(basename "$exp" .exp)
# class.exp plays a student on the free bench in a class
[ "$lab" = class ] && lab=free class=1
if ! command -v expect >/dev/null; then
	fail "expect is not installed (make deps installs it)"
	finish
	exit
fi
# the readings the lab takes, and a line its analysis must have
case $lab${class:+ class} in
free) readings=9 result='through 6 points' ;;
free\ class) readings=6 result='through 6 points' ;;
forced) readings=14 result='^tellus +[0-9.]+ +[0-9.]+ +phase ' ;;
gear) readings=4 result='^Circulating power: with 1 kg' ;;
servo) readings=7 result='^Resonance \(peak of gyro/tacho' ;;
*) readings=1 result=. ;;
esac
# expect ends a lab that hangs: every wait in it is bounded, so this is
# only for a benchtop that stops answering altogether
LAB_DIR=$T timeout -k 10 600 expect -f "$exp"
rc=$?
ok "the $lab lab's script ends of itself with status 0 ($rc)" [ "$rc" -eq 0 ]
ok "the terminal's modes are as they were before benchtop" cmp -s "$T/stty-before.txt" "$T/stty-after.txt"
auto=$XDG_DATA_HOME/benchtop/autosave-$lab.bts
n=$(grep -c '^reading ' "$auto" 2>/dev/null)
ok "the autosave holds the $readings readings (${n:-none})" [ "${n:-0}" -eq "$readings" ]
"$BENCHTOP" analyze "$auto" >"$T/analysis.txt" 2>&1
ok "and its analysis comes out: $(grep -Em 1 -- "$result" "$T/analysis.txt" | cut -c 1-60)" \
	grep -Eq -- "$result" "$T/analysis.txt"
finish
