# tests/cli/docs.sh - every example in README.md and in the man pages'
# EXAMPLES, and every session shown elsewhere in a man page (a command
# under COMMANDS), runs and prints what the document shows, so that the
# documents cannot drift from the program.
#
# The convention the documents follow (README.md, "Reading the examples",
# says it for their readers):
# - A display (code block) whose first line starts with "$ " is a terminal
#   session. Each "$ " line is a command for sh, going on over the next
#   lines while a quote is open; `benchtop` in it is the program under test
#   ($BENCHTOP). The lines after a command, up to the next "$ " line, are
#   what it prints, stdout and stderr together, exactly; a line "..." stands
#   for lines left out, and a command with no lines after it prints nothing.
#   Every command must exit 0.
# - A display after a sentence that ends with a file's name and a colon
#   (README: `NAME`: ; man: a line ".Pa NAME :") is that file: it is written
#   into the scratch directory, where the commands after it find it. One
#   with "..." lines is an excerpt: its lines must be in that file (given in
#   full by this or an earlier document), in order.
# - Any other display in README.md, or under a man page's EXAMPLES, fails;
#   elsewhere in a man page it is not an example (the model's equations).
# Each document runs in a scratch directory of its own, its examples in
# order; the directory starts with the files the documents before it gave
# (README.md tells the reader to save the man page's scripts).
. "$(dirname "$0")/lib.sh"
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
# the man pages first: the README tells the reader to save their scripts
DOCS="$(cd "$root" && ls man/*.[1-9]) README.md"
case $BENCHTOP in /*) ;; *) BENCHTOP=$(pwd)/$BENCHTOP ;; esac
mkdir -p "$T/bin" "$T/files"
ln -s "$BENCHTOP" "$T/bin/benchtop"

# The commands the documents give that a test cannot run, and why; their
# output is not checked. A case pattern, a tab, the reason. Each is matched
# against a command's first line without its comment.
cat >"$T/not-run" <<'EOF'
make run	builds, then opens the screen, which needs a terminal; and installs packages with apt-get when some are missing
make test	runs every test, this one too
make install*	installs on this machine (under PREFIX, /usr/local, or a DESTDIR); tests/cli/install.sh runs it under a scratch DESTDIR
make uninstall*	removes what make install put on this machine; tests/cli/install.sh runs it under a scratch DESTDIR
ssh *	needs a server to log in to
benchtop	opens the chooser on the screen, which needs a terminal; tests/tui/chooser.sh drives it in tmux
benchtop free	opens the screen, which needs a terminal; tests/tui drive it in tmux
benchtop forced	opens the screen, which needs a terminal; tests/tui drive it in tmux
benchtop gear	opens the screen, which needs a terminal; tests/tui drive it in tmux
benchtop servo	opens the screen, which needs a terminal; tests/tui drive it in tmux
benchtop modal	opens the screen, which needs a terminal; tests/tui drive it in tmux
benchtop forklift	opens the screen, which needs a terminal; tests/tui drive it in tmux
benchtop --recover *	opens the screen, which needs a terminal; tests/tui/session.sh and hangup.sh drive it in tmux
EOF
: >"$T/not-run.used"
# not_run COMMAND: prints why COMMAND is not run, or fails when it is run
not_run() {
	while IFS='	' read -r pat why; do
		# shellcheck disable=SC2254 # the pattern is meant to match
		case $1 in $pat)
			echo "$pat" >>"$T/not-run.used"
			echo "$why"
			return 0
			;;
		esac
	done <"$T/not-run"
	return 1
}

upto=""
# whole COMMAND: is it a whole command for sh, no quote left open?
whole() { sh -n -c "$1" 2>/dev/null; }

# run_cmd: runs $cmd (from $doc line $at) in $work and compares what it
# prints with $T/shown
run_cmd() {
	# the check of this check below stops where it has what it needs
	[ -n "$upto" ] && [ "$at" -gt "$upto" ] && return
	key=$(printf '%s\n' "$cmd" | head -n 1 | sed 's/[[:space:]]*#.*$//')
	short="\$ $key"
	[ "$(printf '%s' "$cmd" | wc -l)" -gt 0 ] && short="$short ..."
	if why=$(not_run "$key"); then
		echo "NOTE: $doc:$at: not run: $short: $why"
		return
	fi
	(cd "$work" && HOME=$home XDG_DATA_HOME=$home/data PATH=$T/bin:$PATH \
		LC_ALL=C TERM=dumb timeout 60 sh -c "$cmd") </dev/null >"$T/printed.raw" 2>&1
	rc=$?
	expand "$T/printed.raw" >"$T/printed"
	expand "$T/shown" >"$T/shown.x"
	if [ "$rc" -eq 0 ]; then
		pass "$doc:$at: $short exits 0"
	else
		fail "$doc:$at: $short exits $rc"
		head -n 20 "$T/printed" | sed 's/^/    /'
	fi
	if why=$(awk -v base="$shown_at" -f "$here/docs_match.awk" "$T/shown.x" "$T/printed"); then
		pass "$doc:$at: $short prints what the document shows"
		# the first figure of the README that a command was checked to
		# print, for the check of this check below
		[ "$doc" = README.md ] && [ ! -s "$T/target" ] &&
			awk -v base="$shown_at" '/[0-9]/ && !/^[[:space:]]*\.\.\.$/ {
				print base + NR - 1; exit }' "$T/shown.x" >"$T/target"
	else
		fail "$doc:$at: $short does not print what the document shows: $doc $why"
	fi
}

# session FILE LINE: the commands of a session display, from line LINE of
# $doc, each run and checked in turn
session() {
	cmd=""
	open=0
	k=0
	: >"$T/shown"
	while IFS= read -r l || [ -n "$l" ]; do
		if [ "$open" = 1 ]; then
			cmd="$cmd
$l"
			shown_at=$(($2 + k + 1))
			whole "$cmd" && open=0
		else
			case $l in
			'$ '*)
				[ -n "$cmd" ] && run_cmd
				cmd=${l#\$ }
				at=$(($2 + k))
				shown_at=$((at + 1))
				: >"$T/shown"
				whole "$cmd" || open=1
				;;
			*) printf '%s\n' "$l" >>"$T/shown" ;;
			esac
		fi
		k=$((k + 1))
	done <"$1"
	if [ "$open" = 1 ]; then
		fail "$doc:$at: the command never ends (a quote left open?)"
	elif [ -n "$cmd" ]; then
		run_cmd
	fi
}

# file_display FILE LINE NAME: a file the document gives, or an excerpt
file_display() {
	if grep -q '^[[:space:]]*\.\.\.[[:space:]]*$' "$1"; then
		if [ ! -f "$work/$3" ]; then
			fail "$doc:$2: an excerpt of $3, which no document gives in full before it"
		elif why=$(sed 's/^[[:space:]]*\.\.\.[[:space:]]*$/.../' "$1" |
			awk 'BEGIN { print "..." } { print } END { print "..." }' |
			awk -v base=$(($2 - 1)) -f "$here/docs_match.awk" - "$work/$3"); then
			pass "$doc:$2: the excerpt of $3 is in it, in order"
		else
			fail "$doc:$2: the excerpt of $3 is not in it, in order: $doc $why"
		fi
	else
		mkdir -p "$(dirname "$work/$3")" "$(dirname "$T/files/$3")"
		cp "$1" "$work/$3"
		cp "$1" "$T/files/$3"
		echo "NOTE: $doc:$2: wrote $3"
	fi
}

# check_doc PATH NAME DIR: runs every display of the document at PATH
# (called NAME in messages) in a scratch directory DIR
check_doc() {
	doc=$2
	work=$3/work
	home=$3/home
	mkdir -p "$work" "$home/data" "$3/displays"
	cp -R "$T/files/." "$work/"
	man=0
	case $doc in *.[1-9]) man=1 ;; esac
	awk -v out="$3/displays" -v doc="$doc" -v man="$man" \
		-f "$here/docs_displays.awk" "$1" >"$3/index"
	ok "$doc has examples ($(wc -l <"$3/index") displays)" test -s "$3/index"
	while IFS='	' read -r n kind where name; do
		line=${where##*:}
		[ -n "$upto" ] && [ "$line" -gt "$upto" ] && break
		case $kind in
		session) session "$3/displays/$n" "$line" ;;
		file) file_display "$3/displays/$n" "$line" "$name" ;;
		other) fail "$where: a display that is neither commands (\"\$ \" lines) nor a file (its name and a colon before it)" ;;
		*) fail "$where: $name" ;;
		esac
	done <"$3/index"
}

i=0
for d in $DOCS; do
	i=$((i + 1))
	check_doc "$root/$d" "$d" "$T/doc$i"
done

while IFS='	' read -r pat why; do
	ok "a command not run is one the documents give ($pat)" grep -qxF "$pat" "$T/not-run.used"
done <"$T/not-run"

# make test's count changes with every test: the README gives the form of
# its last line, not a number that drifts.
# shellcheck disable=SC2016 # the backquotes are markdown's
ok "README.md gives the form of make test's last line (N passed, 0 failed)" \
	grep -q '`N passed, 0 failed`' "$root/README.md"
ok "and no count of tests" sh -c "! grep -En '[0-9]+ passed' '$root/README.md'"

# The reader of displays knows the forms new examples may take: a man
# page's one-line .Dl, and fenced blocks in markdown.
printf '%s\n' '.Sh DESCRIPTION' '.Bd -literal' 'x = 1' '.Ed' '.Bd -literal' '$ benchtop list' \
	'.Ed' '.Sh EXAMPLES' \
	'.Dl $ benchtop list' '.Pa a.txt :' '.Bd -literal' '\&.a' '.Ed' \
	'.Bd -literal' 'b' '.Ed' '.Sh SEE ALSO' >"$T/forms.1"
mkdir -p "$T/forms"
awk -v out="$T/forms" -v doc=forms.1 -v man=1 -f "$here/docs_displays.awk" "$T/forms.1" |
	cut -f 2,4 | tr '\t\n' ' ;' >"$T/forms.txt"
ok "a man page's .Dl, .Pa NAME : and other displays are told apart, and a session outside EXAMPLES is taken, an equation not ($(cat "$T/forms.txt"))" \
	[ "$(cat "$T/forms.txt")" = "session ;session ;file a.txt;other ;" ]
ok "and the file's text is unescaped" [ "$(cat "$T/forms/3")" = .a ]
printf '%s\n' 'In `c.txt`:' '' '```' 'c' '```' '' '```console' '$ benchtop list' \
	'free ...' '```' 'Text.' '' '    d' >"$T/forms.md"
awk -v out="$T/forms" -v doc=forms.md -v man=0 -f "$here/docs_displays.awk" "$T/forms.md" |
	cut -f 2,4 | tr '\t\n' ' ;' >"$T/forms.txt"
ok "so are markdown's fenced and indented blocks ($(cat "$T/forms.txt"))" \
	[ "$(cat "$T/forms.txt")" = "file c.txt;session ;other ;" ]

# The check itself: the README with one figure of the program's output
# changed (the last digit of the first line with a digit that a command was
# found above to print) is told apart.
target=$(cat "$T/target" 2>/dev/null)
ok "the README shows what a command prints (line ${target:-none})" [ -n "$target" ]
if [ -n "$target" ]; then
	awk -v at="$target" 'NR == at { match($0, /[0-9][^0-9]*$/); d = substr($0, RSTART, 1)
		$0 = substr($0, 1, RSTART - 1) ((d + 1) % 10) substr($0, RSTART + 1) } { print }' \
		"$root/README.md" >"$T/README-changed.md"
	(upto=$target check_doc "$T/README-changed.md" README.md "$T/changed") >"$T/changed.log" 2>&1
	ok "a README with a figure changed at line $target is told apart" \
		grep -q "^FAIL: README.md:[0-9]*: .* does not print what the document shows: README.md line $target, " "$T/changed.log"
	ok "and only that" [ "$(grep -c '^FAIL' "$T/changed.log")" -eq 1 ]
fi
finish
