# tests/cli/takeup.sh - line mode takes a session up as the screen does:
# `benchtop shell --recover LAB` the bench's autosave, `benchtop shell FILE`
# a saved session (replayed, then autosaved to the bench's slot, the file
# left as it was), and `--recover` where the screen falls back to line mode
# (TERM=dumb) recovers instead of setting the autosave aside.
. "$(dirname "$0")/lib.sh"
if ! command -v expect >/dev/null; then
	fail "expect is not installed (make deps installs it)"
	finish
	exit
fi
DIR=$XDG_DATA_HOME/benchtop
AUTO=$DIR/autosave-free.bts
# session NAME COMMAND...: COMMAND on a pseudo-terminal (expect), driven by
# the expect lines on standard input; its output goes to $T/NAME.log, with
# a line "GOT: TEXT" for each `expect "TEXT"` met (got NAME TEXT). Every
# wait is on what the program prints, with a long timeout for a loaded
# machine; a timeout kills what was spawned and says so in the log.
session() {
	name=$1
	shift
	{
		echo "set timeout 60"
		echo "spawn $*"
		sed 's/^expect "\(.*\)"$/expect -brace { "\1" { puts "\\n"; puts {GOT: \1} } timeout { puts "\\nTIMEOUT"; exec kill -9 [exp_pid]; exit 1 } }/'
		echo 'expect eof'
	} >"$T/$name.exp"
	expect "$T/$name.exp" >"$T/$name.log" 2>&1
}
got() { grep -qxF "GOT: $2" "$T/$1.log"; }
set_aside() { ls "$DIR"/autosave-free-2*.bts 2>/dev/null | wc -l; }

# An autosave as a student leaves one: an interactive shell, quit.
session make "$BENCHTOP" shell free <<'EOF2'
expect "free> "
send "release 10; wait 1; record first\r"
expect "reading 1"
expect "free> "
send "quit\r"
expect "to take it up again: benchtop shell --recover free"
EOF2
ok "an interactive shell leaves an autosave" grep -q '^log 0.000 release 10$' "$AUTO"
ok "  and, quitting, says where" grep -qF "benchtop: the free session is saved in $AUTO" "$T/make.log"
ok "  and the command that takes it up (run next)" got make "to take it up again: benchtop shell --recover free"

session recover "$BENCHTOP" shell --recover free <<'EOF2'
expect "recovered the autosaved free session: 1 reading"
expect "free> "
send "readings\r"
expect "first"
expect "free> "
send "hang 1; record second\r"
expect "reading 2"
expect "free> "
send "quit\r"
EOF2
ok "shell --recover says it recovered the autosave" got recover "recovered the autosaved free session: 1 reading"
ok "  and its reading is there" got recover "first"
ok "  and the session goes on" got recover "reading 2"
ok "  and is autosaved with both sessions' commands" \
	sh -c "grep -q '^log 0.000 release 10\$' '$AUTO' && grep -q '^log 1.000 hang 1\$' '$AUTO'"
ok "  and nothing was set aside" [ "$(set_aside)" -eq 0 ]

printf 'readings\n' | "$BENCHTOP" shell --recover free >"$T/pipe.out" 2>"$T/pipe.err"
ok "from a pipe, shell --recover reads the autosave" \
	sh -c "grep -q 'first' '$T/pipe.out' && grep -q 'second' '$T/pipe.out'"
ok "  and says so on standard error" grep -q "recovered the autosaved free session: 2 readings" "$T/pipe.err"

# Where the screen falls back to line mode, --recover still recovers.
session dumb env TERM=dumb "$BENCHTOP" --recover free <<'EOF2'
expect "recovered the autosaved free session: 2 readings"
expect "free> "
send "readings\r"
expect "second"
expect "free> "
send "quit\r"
EOF2
ok "TERM=dumb --recover recovers the autosave" got dumb "recovered the autosaved free session: 2 readings"
ok "  with its readings" got dumb "second"
ok "  and does not set it aside" [ "$(set_aside)" -eq 0 ]
printf 'readings\n' | TERM=dumb "$BENCHTOP" --recover free >"$T/dumb.out" 2>"$T/dumb.err"
ok "TERM=dumb --recover from a pipe too" grep -q 'second' "$T/dumb.out"

# A saved session file, taken up in line mode.
"$BENCHTOP" run free --seed 3 -e 'release 12; wait 2; record one' -o "$T/lab.bts" >/dev/null
cp "$T/lab.bts" "$T/lab.kept"
session file "$BENCHTOP" shell "$T/lab.bts" <<'EOF2'
expect "resumed"
expect "free> "
send "readings\r"
expect "one"
expect "free> "
send "hang 2; record two\r"
expect "reading 2"
expect "free> "
send "quit\r"
EOF2
ok "shell FILE resumes the file" got file "resumed"
ok "  with its readings" got file "one"
ok "  and goes on" got file "reading 2"
ok "  autosaving, as the screen's open does, both the file's commands and the new" \
	sh -c "grep -q '^log 0.000 release 12\$' '$AUTO' && grep -q '^log 2.000 hang 2\$' '$AUTO' &&
	       grep -q '^reading 2 2.000 \"two\"' '$AUTO'"
ok "  with the file's seed" grep -q '^seed 3$' "$AUTO"
ok "  having set the autosave before it aside, not lost" [ "$(set_aside)" -eq 1 ]
ok "  and the file is left as it was (save writes it)" cmp -s "$T/lab.bts" "$T/lab.kept"

printf 'readings\n' | "$BENCHTOP" shell "$T/lab.bts" >"$T/fpipe.out" 2>"$T/fpipe.err"
ok "shell FILE from a pipe" grep -q ' one ' "$T/fpipe.out"
printf 'readings\n' | TERM=dumb "$BENCHTOP" open "$T/lab.bts" >"$T/open.out" 2>"$T/open.err"
ok "open FILE where the screen cannot run goes on in line mode" grep -q ' one ' "$T/open.out"

"$BENCHTOP" shell --recover "$T/lab.bts" </dev/null >/dev/null 2>"$T/both.err"
rc=$?
ok "--recover with a FILE is refused, saying why" \
	eval '[ $rc -eq 2 ] && grep -q "^benchtop: --recover is for a bench" "$T/both.err"'
"$BENCHTOP" shell nosuch </dev/null >/dev/null 2>"$T/none.err"
rc=$?
ok "a word that is neither bench nor file is refused" \
	eval '[ $rc -eq 2 ] && grep -q "no bench called .nosuch." "$T/none.err"'
finish
