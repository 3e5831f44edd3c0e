# tests/cli/commands.sh - the command table is the one list: benchtop(1)'s
# COMMANDS and each bench's section name what `benchtop commands` prints,
# usage and all, so the two cannot drift; and Tab in the shell offers every
# command of the table.
. "$(dirname "$0")/lib.sh"
MAN=$(dirname "$0")/../../man/benchtop.1

# man_items MAN SECTION: the ".It Ic" items of a section of MAN (from the
# line SECTION to the next .Ss or .Sh) as "name USAGE", spelt as the table
# spells usages: Ar words in capitals, Fl -x as --x, Op as [ ].
man_items() {
	awk -v sec="$2" '
	$0 == sec { on = 1; next }
	on && /^\.S[hs] / { exit }
	on && /^\.It Ic / {
		out = $3; op = 0; mode = ""; pre = ""
		for (i = 4; i <= NF; i++) {
			t = $i
			if (t == "Op") { op++; pre = pre "["; continue }
			if (t == "Ar" || t == "Cm") { mode = t; continue }
			if (t == "Fl") { mode = "Fl"; continue }
			if (mode == "Ar") t = toupper(t)
			else if (mode == "Fl") t = "-" t
			out = out " " pre t; pre = ""
		}
		while (op-- > 0) out = out "]"
		print out
	}' "$1"
}

# table_items [LAB]: the lines of `benchtop commands [LAB]` as "name USAGE",
# without the second spellings.
table_items() {
	"$BENCHTOP" commands "$@" |
		awk -F '\t' 'index($3, "the same as ") != 1 { print $2 == "" ? $1 : $1 " " $2 }'
}

# differ MAN: 0 when the COMMANDS of MAN are not the table's (diff shown).
differ() {
	man_items "$1" ".Sh COMMANDS" >"$T/man.txt"
	table_items >"$T/table.txt"
	! diff "$T/table.txt" "$T/man.txt" >"$T/diff.txt"
}

table_items >"$T/table.txt"
ok "benchtop commands prints the table ($(wc -l <"$T/table.txt") commands)" \
	[ "$(wc -l <"$T/table.txt")" -ge 10 ]
if differ "$MAN"; then
	fail "benchtop(1) COMMANDS lists the table's commands with their usage, in its order"
	sed 's/^/    /' "$T/diff.txt"
else
	pass "benchtop(1) COMMANDS lists the table's commands with their usage, in its order"
fi
# The check itself: a man page one command short, or with a usage of its
# own, is told apart.
grep -v '^\.It Ic pause$' "$MAN" >"$T/short.1"
ok "a man page without pause is told apart" differ "$T/short.1"
sed 's/^\.It Ic speed Ar x$/.It Ic speed Ar x y/' "$MAN" >"$T/usage.1"
ok "and one that gives speed another usage" differ "$T/usage.1"
"$BENCHTOP" commands | awk -F '\t' 'index($3, "the same as ") == 1 { print $1 }' >"$T/aliases.txt"
ok "the table has second spellings (analyse, exit)" grep -qx analyse "$T/aliases.txt"
while read -r a; do
	ok "benchtop(1) COMMANDS names $a, the second spelling" \
		sh -c "awk '/^\.Sh COMMANDS/ { on = 1 } on && /^\.Ss / { exit } on' '$MAN' | grep -q '^\.Ic $a'"
done <"$T/aliases.txt"

# Each built bench's section lists its actions, by name.
"$BENCHTOP" list | awk -F '\t' '$2 !~ /\(coming\)$/ { print $1 }' >"$T/labs.txt"
while read -r lab; do
	"$BENCHTOP" commands | cut -f 1 >"$T/names.txt"
	table_items "$lab" | cut -d ' ' -f 1 | grep -vxF -f "$T/names.txt" >"$T/acts.txt"
	man_items "$MAN" ".Ss The $lab bench" | cut -d ' ' -f 1 >"$T/man-acts.txt"
	ok "benchtop(1) 'The $lab bench' lists its actions: $(tr '\n' ' ' <"$T/acts.txt")" \
		diff -q "$T/acts.txt" "$T/man-acts.txt"
done <"$T/labs.txt"
ok "three benches were looked at" [ "$(wc -l <"$T/labs.txt")" -ge 3 ]
"$BENCHTOP" commands nosuch >/dev/null 2>&1
ok "benchtop commands with no such bench is a usage error (2)" [ $? -eq 2 ]

# help prints the same table.
"$BENCHTOP" run free -e help >"$T/help.txt"
cut -f 1 "$T/names.txt" | grep -vxF -f "$T/aliases.txt" >"$T/primary.txt"
missing=$(while read -r c; do grep -q "^  $c " "$T/help.txt" || echo "$c"; done <"$T/primary.txt")
ok "help lists every command of the table${missing:+ (not: $missing)}" [ -z "$missing" ]

# Tab twice at an empty prompt lists what completes: every command of the
# table (by its first name) and the bench's actions.
if ! command -v expect >/dev/null; then
	fail "expect is not installed (make deps installs it)"
	finish
	exit
fi
cat >"$T/tab.exp" <<EOF
set timeout 10
spawn $BENCHTOP shell forced
expect "forced> "
puts "\nLIST-BEGIN"
send "\t\t"
expect "forced> "
puts "\nLIST-END"
send "\025ana\t"
expect "analyze " { puts "\nGOT-ANALYZE" }
send -- "--\t"
expect -- "--json" { puts "\nGOT-JSON" }
send "\025record; set oil t\t"
expect "tellus" { puts "\nGOT-CHOICE" }
send "\025quit\r"
expect eof
EOF
expect "$T/tab.exp" >"$T/tab.log" 2>&1
awk '/^LIST-BEGIN/ { on = 1; next } /^LIST-END/ { on = 0 } on' "$T/tab.log" | tr -s ' \r\t' '\n\n\n' >"$T/listed.txt"
"$BENCHTOP" commands forced | cut -f 1 | grep -vxF -f "$T/aliases.txt" >"$T/want.txt"
missing=$(grep -vxF -f "$T/listed.txt" "$T/want.txt" | tr '\n' ' ')
ok "Tab offers every command of the table and the bench's actions${missing:+ (not: $missing)}" \
	test -s "$T/listed.txt" -a -z "$missing"
ok "and no second spelling" sh -c "! grep -qxF -f '$T/aliases.txt' '$T/listed.txt'"
ok "Tab completes ana to analyze" grep -qx GOT-ANALYZE "$T/tab.log"
ok "and its option, from the table's usage" grep -qx GOT-JSON "$T/tab.log"
ok "a choice completes in the second statement of a line (set oil t: tellus)" \
	grep -qx GOT-CHOICE "$T/tab.log"
finish
