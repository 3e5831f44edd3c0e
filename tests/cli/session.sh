# tests/cli/session.sh - session files are data: a handed-in file whose log
# would write a file is refused by every command that reads it; what run
# writes opens again (subnormal readings, parameters with many digits, the
# seed range) and `script | run` gives the same file back; a file cut short
# is refused; a NUL byte in a script stops it at its line.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
top=$(pwd)
cd "$T"

# A session as a student might hand it in, with a line added to its log.
evil() { # FILE LOGLINE
	printf '# benchtop session: free\nbenchtop-session 1.0\nlab free\nseed 1\ntime 2.000\n' >"$1"
	printf 'log 0.000 set M 0.5\nlog 1.000 %s\nlog 1.000 record\n' "$2" >>"$1"
}
for line in "save $T/pwned" "set M 1; save $T/pwned" "record \"x\"; save $T/pwned" \
	"analyze; save $T/pwned"; do
	evil evil.bts "$line"
	rm -f pwned
	$B analyze evil.bts >out.txt 2>err.txt; rc=$?
	ok "analyze refuses a log holding '$line', naming FILE:LINE (7)" \
		eval '[ $rc -eq 1 ] && grep -q "^benchtop: evil.bts:7: log entry" err.txt'
	$B export evil.bts -d csv >/dev/null 2>&1
	$B script evil.bts >script.txt 2>err.txt; rc=$?
	ok "script refuses it too, printing nothing to run" eval '[ $rc -eq 1 ] && [ ! -s script.txt ]'
	$B script evil.bts 2>/dev/null | $B run free -f - >/dev/null 2>&1
	ok "and nothing wrote $T/pwned" [ ! -e pwned ]
done
# The same file with a save the bench's own log would never hold, as a
# format 1.1 file with a correct checksum: refused all the same.
if command -v python3 >/dev/null; then
	evil evil11.bts "save $T/pwned"
	python3 -c "
import zlib,sys
d=open('evil11.bts','rb').read().replace(b'session 1.0',b'session 1.1')
open('evil11.bts','wb').write(d+b'end-of-session crc32 %08x\n'%zlib.crc32(d))"
	$B analyze evil11.bts >/dev/null 2>err.txt
	ok "a 1.1 file with a true checksum and a save is refused at line 7" \
		grep -q "^benchtop: evil11.bts:7: log entry 'save" err.txt
fi

# The issue's subnormal: the tip of a heavily damped bar after 300 s.
$B run free -e 'set noise 0; set Tf 0; set c 3; release 10; wait 300; record' -o sub.bts >/dev/null
ok "a reading below DBL_MIN is written" grep -q '^num tip_mm .*e-3[0-9][0-9]$' sub.bts
$B analyze sub.bts >/dev/null 2>err.txt
ok "and the file opens again" [ ! -s err.txt ]

# Parameters typed with more than ten digits replay as typed.
cat >long.txt <<'X'
set M 0.123456789012345
set K 2000.00000000001
release 10; wait 6; record
X
$B run free --seed 3 -f long.txt -o p1.bts >/dev/null
$B script p1.bts | $B run free -f - -o p2.bts >/dev/null
ok "script | run of a session with 15-digit parameters gives the same file" cmp -s p1.bts p2.bts
ok "the log spells the value as typed" grep -q '^log 0.000 set M 0.123456789012345$' p1.bts

# Seeds: the ends of the range --seed, the seed command and the file share.
max=9223372036854775807
$B run free --seed $max -e 'hang 1; record' -o smax.bts >/dev/null 2>err.txt
ok "--seed $max is taken" grep -q "^seed $max$" smax.bts
$B script smax.bts | $B run free -f - -o smax2.bts >/dev/null
ok "and script | run gives the same file" cmp -s smax.bts smax2.bts
$B run free --seed 9223372036854775808 -e record 2>err.txt; rc=$?
ok "--seed 9223372036854775808 is a usage error naming the range" \
	eval '[ $rc -eq 2 ] && grep -q "0 to $max" err.txt'
$B run free --seed -1 -e record 2>/dev/null; ok "--seed -1 is a usage error" [ $? -eq 2 ]
sed "s/^seed $max$/seed 18446744073709551615/" smax.bts >sbig.bts
$B analyze sbig.bts >/dev/null 2>err.txt; rc=$?
ok "a file with a seed past the range is refused at its line" \
	eval '[ $rc -eq 1 ] && grep -q "sbig.bts:[0-9]*: the seed must be a whole number from 0 to $max" err.txt'

# A day of simulated time is the most a session holds, and the reader's.
$B run free -e 'wait 86400' -e 'wait 1' -o day.bts >/dev/null 2>err.txt; rc=$?
ok "a wait past a day in all is refused" eval '[ $rc -eq 1 ] && grep -q "at most 86400 s" err.txt'
$B analyze day.bts >/dev/null 2>&1
ok "the session at a day opens" [ $? -eq 0 ]
printf 'benchtop-session 1.0\nlab free\nseed 1\ntime 1000000000000\n' >huge.bts
$B analyze huge.bts >/dev/null 2>err.txt; rc=$?
ok "a file with a time of 1e12 s is refused at line 4" \
	eval '[ $rc -eq 1 ] && grep -q "huge.bts:4: the time must be from 0 to 86400 s" err.txt'

# A file cut short is refused, naming where it stops.
$B run free -e 'hang 1; record; hang 2; record; hang 0; release 5; wait 1; record' -o whole.bts >/dev/null
$B analyze whole.bts >whole.txt
n=$(wc -l <whole.bts)
loaded_other=0
for k in $(seq 1 40) $(seq 41 23 $((n - 1))); do
	head -n "$k" whole.bts >cut.bts
	if $B analyze cut.bts >cut.txt 2>/dev/null && ! cmp -s cut.txt whole.txt; then
		loaded_other=$((loaded_other + 1))
	fi
done
ok "no file cut at a line end (sampled of $n) is analysed as something else ($loaded_other were)" \
	[ "$loaded_other" -eq 0 ]
head -n $((n - 1)) whole.bts >cut.bts
$B analyze cut.bts 2>err.txt
ok "a file without its last line is refused as cut short at its line" \
	grep -q "^benchtop: cut.bts:$((n - 1)): the file stops here without its 'end-of-session' line" err.txt

# NUL bytes in scripts: an error at the line, not a silent end.
printf 'set M 0.5\n\000record\nrecord\n' >nul.txt
$B run free -f nul.txt -o nul.bts >/dev/null 2>err.txt; rc=$?
ok "run stops at a NUL byte with FILE:LINE" \
	eval '[ $rc -eq 1 ] && grep -q "^nul.txt:2: a NUL byte in the line" err.txt'
ok "having run the line before it" grep -q '^log 0.000 set M 0.5$' nul.bts
printf 'set M 0.5\nget M\000\nrecord\n' | $B shell free >sh.out 2>sh.err; rc=$?
ok "the shell names stdin:LINE for a NUL byte and goes on" \
	eval '[ $rc -eq 1 ] && grep -q "^stdin:2: a NUL byte in the line" sh.err && grep -q "^reading 1" sh.out'

# The example in benchtop-session(5) is a whole 1.1 file, checksum and all.
awk '/^\.Sh EXAMPLES/ { e = 1 } e && /^\.Bd/ { f = 1; next } f && /^\.Ed/ { exit } f { print }' \
	"$top/man/benchtop-session.5" >example.bts
$B analyze example.bts >/dev/null 2>err.txt
ok "the man page's example session opens ($(cat err.txt))" [ ! -s err.txt ]

# Control characters in a label would be flattened in the log: refused.
printf 'record "a\tb"\n' >tab.txt
$B run free -f tab.txt -o tab.bts >/dev/null 2>err.txt; rc=$?
ok "a tab inside a quoted label is refused" \
	eval '[ $rc -eq 1 ] && grep -q "tab.txt:1: a control character (0x09)" err.txt'
finish
