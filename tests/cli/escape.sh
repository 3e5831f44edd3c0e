# tests/cli/escape.sh - labels, file names and typed commands never reach
# the terminal raw: a command with a control character is refused by the
# byte's number; what a command may hold (C1 and bidi controls, bad UTF-8)
# and what a hand-edited file may hold (escape sequences) is shown in a
# visible form by run, shell, analyze, export and the error messages,
# accents stay, and analyze --json is valid JSON in valid UTF-8 whatever the
# labels hold.
. "$(dirname "$0")/lib.sh"
B=$BENCHTOP
cd "$T"

ESC=$(printf '\033')
# clean FILE: valid UTF-8 with no control byte but newline and tab, no C1
# control written as UTF-8, no bidi override or isolate.
clean() {
	iconv -f UTF-8 -t UTF-8 <"$1" >/dev/null 2>&1 || return 1
	[ "$(LC_ALL=C tr -d '\n\t\040-\176\200-\377' <"$1" | wc -c)" -eq 0 ] || return 1
	! LC_ALL=C grep -q "$(printf '\302[\200-\237]')" "$1" || return 1
	! LC_ALL=C grep -q "$(printf '\342\200[\252-\256]')" "$1" || return 1
	! LC_ALL=C grep -q "$(printf '\342\201[\246-\251]')" "$1"
}
has() { LC_ALL=C grep -qF -- "$2" "$1"; }

# A control character in a command is refused (the log could not keep it);
# the refusal names the byte and echoes nothing raw.
printf 'hang 1; record "A\033[2Jclear"\n' >ctl.txt
$B run free -f ctl.txt -o ctl.bts >ctl.out 2>ctl.err; rc=$?
ok "a label with ESC in it is refused, with a clean message" \
	eval '[ $rc -ne 0 ] && clean ctl.err && has ctl.err "ctl.txt:1: a control character (0x1b)"'
ok "... and nothing was recorded" sh -c "! grep -q '^reading' ctl.bts"

# Two vibration readings: one plain, one labelled with a lone CSI byte, CSI
# as UTF-8, a right-to-left override, an accent and a byte that is not
# UTF-8, all of which a command may hold.
printf 'hang 1; record; hang 2; record; hang 3; record; hang 0\n' >lab.txt
printf 'release 15; wait 6.5; record "AXclear"\n' >>lab.txt
printf 'set M 0.4; release 15; wait 6.5; record "B\233x\302\233y\342\200\256z caf\303\251 \377"\n' >>lab.txt
$B run free -f lab.txt -o lab.bts >run.out 2>run.err; rc=$?
ok "the run with odd labels succeeds" [ $rc -eq 0 ]
ok "run: the output is clean text" clean run.out
ok "run: a lone 0x9b shows as \\x9b, U+009B as <U+009B>, U+202E as <U+202E>" \
	has run.out 'reading 5 "B\x9bx<U+009B>y<U+202E>z'
ok "run: the accent stays, the bad byte shows as \\xff" \
	has run.out "$(printf 'caf\303\251 \\xff"')"

# A session file is data from anywhere: one edited by hand to hold an
# erase-screen sequence in a reading's label (the unchecked end marker
# lets a hand edit load) must still reach the terminal escaped.
sed -e 's/^reading 4 6.500 "AXclear"$/reading 4 6.500 "A\\x1b[2Jclear"/' \
	-e 's/^end-of-session crc32 .*/end-of-session/' lab.bts >esc.bts
ok "the hand-edited file holds ESC as \\x1b, quoted" grep -q '^reading 4 6.500 "A\\x1b\[2Jclear"$' esc.bts

$B analyze esc.bts >an.out; rc=$?
ok "analyze with odd labels succeeds" [ $rc -eq 0 ]
ok "analyze: the table is clean text" clean an.out
ok "analyze: the label shows escaped in the table" has an.out 'A^[[2Jclear'

$B analyze esc.bts --json >an.json
ok "analyze --json is valid UTF-8" sh -c 'iconv -f UTF-8 -t UTF-8 <an.json >/dev/null 2>&1'
ok "analyze --json has no raw control byte" \
	[ "$(LC_ALL=C tr -d '\n\040-\176\200-\377' <an.json | wc -c)" -eq 0 ]
ok "analyze --json is valid JSON; ESC comes back as ESC, bad bytes as U+FFFD" python3 -c '
import json
d = json.load(open("an.json", encoding="utf-8"))
a, b = (c["label"] for c in d["cases"])
assert a == "A\x1b[2Jclear", a
assert b == "B\ufffdx\x9by\u202ez caf\u00e9 \ufffd", ascii(b)
'

$B shell free <lab.txt >shell.out 2>&1
ok "shell from a pipe: the output is clean text" clean shell.out
ok "shell: the label shows escaped" has shell.out 'reading 5 "B\x9bx<U+009B>y<U+202E>z'

# echoed input and file names in messages
$B run free -e "$(printf 'frob\033[2J')" 2>err1.txt
ok "a command with ESC is refused, and the message is clean" \
	eval 'clean err1.txt && has err1.txt "-e:1: a control character (0x1b)"'
$B run free -e "$(printf 'frob\302\233x\342\200\256y\377')" 2>err1b.txt
ok "an unknown command is echoed escaped" \
	eval 'clean err1b.txt && has err1b.txt "unknown command '\''frob<U+009B>x<U+202E>y\\xff'\''"'
printf 'frob\302\233[31mred\n' | $B shell free >/dev/null 2>err2.txt
ok "shell: echoed input is escaped" eval 'clean err2.txt && has err2.txt "frob<U+009B>[31mred"'
$B analyze "$(printf 'no\033[2Jsuch.bts')" 2>err3.txt
ok "a missing file's name is escaped in the message" \
	eval 'clean err3.txt && has err3.txt "no^[[2Jsuch.bts"'
$B "$(printf 'fr\033[2Jee')" 2>err4.txt
ok "an unknown bench's name is escaped" eval 'clean err4.txt && has err4.txt "fr^[[2Jee"'
$B export lab.bts -d "$(printf 'c\033[2Jsv')" >ex.out 2>&1
ok "export: the files it names are escaped" eval 'clean ex.out && has ex.out "c^[[2Jsv/readings.csv"'

# script is data for run: to a pipe the labels go out as recorded, so the
# replay names the readings alike; the file name in its comment is escaped
# (a newline there would start a command).
cp lab.bts "$(printf 'x\nquit\n.bts')"
$B script "$(printf 'x\nquit\n.bts')" >replay.txt
ok "script: a newline in the file name stays inside the comment" \
	sh -c "head -n 1 replay.txt | grep -q '^# the command log of x^Jquit^J.bts;'"
$B run free -f replay.txt -o again.bts >/dev/null 2>&1
ok "script: the replay keeps a label of odd bytes byte for byte" \
	sh -c "grep -a '^reading 5 ' lab.bts >r1; grep -a '^reading 5 ' again.bts >r2; cmp -s r1 r2 && [ -s r1 ]"
# ... but to a terminal the script is text for people, escaped like the rest
expect -c "log_user 1; spawn $B script lab.bts; expect eof" >tty.out 2>&1
RLO=$(printf '\342\200\256')
tty_escaped() { has tty.out 'record "B\x9bx<U+009B>y<U+202E>z' && ! has tty.out "$RLO"; }
ok "script on a terminal shows the labels escaped" tty_escaped
finish
