# tests/cli/sheets.sh - what a lab sheet tells the student to type works on
# the default rig. The forced sheet's first step names the speed, gain and
# range to start at: followed as written, with the wait of its second step,
# the reading must be whole and in the upper part of the scale, as the sheet
# promises - not past full scale, where the pointer bends.
. "$(dirname "$0")/lib.sh"

"$BENCHTOP" run forced -e 'help sheet' >"$T/forced.sheet" 2>&1
# the first number after each command in the sheet's procedure
first() {
	sed -n '/^PROCEDURE/,/^ANALYSIS/p' "$T/forced.sheet" |
		grep -oE "$1 [0-9.]+" | head -n 1 | sed 's/.* //'
}
speed=$(first 'set speed')
gain=$(first 'set gain')
range=$(first 'set range')
wait_s=$(first 'wait')
all_set() { for v; do [ -n "$v" ] || return 1; done; }
ok "the forced sheet's procedure names a speed, gain, range and wait" \
	all_set "$speed" "$gain" "$range" "$wait_s"

# Step 1 as the sheet orders it: the speed, start, then gain and range.
"$BENCHTOP" run forced -e 'set oil none' -e "set speed $speed" -e start \
	-e "set gain $gain" -e "set range $range" -e "wait $wait_s" -e record \
	>"$T/forced.out" 2>&1
meter=$(sed -n 's/.*meter \([0-9.e+-]*\) V on the .* range.*/\1/p' "$T/forced.out")
ok "the sheet's first settings give a meter reading (speed $speed, gain $gain, range $range)" \
	[ -n "$meter" ]
ok "in the upper part of the scale, not past it (reads ${meter:-nothing} V of $range V)" \
	awk -v m="${meter:-0}" -v r="$range" 'BEGIN { exit !(m >= r / 3 && m <= r) }'
grep -q 'meter=damaged\|voltmeter is damaged' "$T/forced.out" &&
	sed 's/^/    /' "$T/forced.out"
finish
