# tests/cli/docs_displays.awk - the displays (code blocks) of a document, for
# tests/cli/docs.sh: README.md's indented and fenced blocks, or the
# .Bd -literal and .Dl displays under a man page's EXAMPLES, and those
# elsewhere in it whose first line is a command (roff escapes undone).
#
#   awk -v out=DIR -v doc=NAME -v man=0|1 -f docs_displays.awk FILE
#
# writes each display's text to DIR/N (N = 1, 2, ...) and prints one line
# per display: N, its kind, FILE:LINE of its first line, and a name, by tabs.
# The kinds are the documents' convention (README.md, "The examples are
# tested"):
#   session  its first line starts with "$ ": commands and what they print
#   file     the sentence before it ends with a file's name and a colon
#            (README: `NAME`: ; man: a line ".Pa NAME :"): the file's text
#   other    neither, which docs.sh refuses
#   error    a roff escape or request this reader does not know (the name
#            says which)
function emit(kind, name) {
	if (nl == 0) return
	# a blank line before the next paragraph is not the display's
	while (nl > 0 && body[nl] ~ /^[ \t]*$/) nl--
	if (man && !ex && body[1] !~ /^\$ /) { nl = 0; bad = ""; return }
	n++
	f = out "/" n
	printf "" >f
	for (i = 1; i <= nl; i++) print body[i] >f
	close(f)
	if (bad != "") { kind = "error"; name = bad }
	else if (body[1] ~ /^\$ /) { kind = "session"; name = "" }
	else if (name != "") kind = "file"
	else kind = "other"
	printf "%d\t%s\t%s:%d\t%s\n", n, kind, doc, first, name
	nl = 0
	bad = ""
}
# roff's escapes in a literal display, as mandoc prints them
function unroff(s, r, c, k) {
	r = ""
	while ((k = index(s, "\\")) > 0) {
		r = r substr(s, 1, k - 1)
		c = substr(s, k + 1, 1)
		if (c == "&") { s = substr(s, k + 2); continue }
		if (c == "-") { r = r "-"; s = substr(s, k + 2); continue }
		if (c == "e") { r = r "\\"; s = substr(s, k + 2); continue }
		c = substr(s, k + 1, 3)
		if (c == "(aq") { r = r "'"; s = substr(s, k + 4); continue }
		if (c == "(dq") { r = r "\""; s = substr(s, k + 4); continue }
		if (c == "(ti") { r = r "~"; s = substr(s, k + 4); continue }
		if (c == "(ha") { r = r "^"; s = substr(s, k + 4); continue }
		bad = "unknown roff escape \\" substr(s, k + 1, 1)
		return r s
	}
	return r s
}
function add(s) {
	if (nl == 0) first = FNR
	body[++nl] = s
}

# man: every display of the EXAMPLES section, and elsewhere those that are
# sessions (a command under COMMANDS, with what it prints); the equations
# elsewhere are not examples
man && /^\.Sh / { ex = ($0 == ".Sh EXAMPLES"); next }
man && /^\.Bd -literal/ {
	lit = 1
	pname = ""
	if (prev ~ /^\.Pa [^ ]+ :$/) { split(prev, w, " "); pname = w[2] }
	next
}
man && lit && /^\.Ed/ { emit("", pname); lit = 0; prev = ""; next }
# a one-line display
man && /^\.Dl / { add(unroff(substr($0, 5))); emit("", ""); prev = ""; next }
man && lit {
	if ($0 ~ /^[.']/) bad = "a roff request in the display: " $0
	add(unroff($0))
	next
}
man { prev = $0; next }

# markdown: fenced blocks, and blocks indented by four spaces after a
# blank line (the README has no list item indented that deep)
!man && fence {
	if ($0 ~ /^ ? ? ?```/) { emit("", fname); fence = 0 }
	else add($0)
	next
}
!man && /^ ? ? ?```/ { fence = 1; nl = 0; fname = name_of(prev); next }
!man && ind && /^[ \t]*$/ { add(""); next }
!man && ind && /^(    |\t)/ { sub(/^(    |\t)/, ""); add($0); next }
!man && ind { emit("", iname); ind = 0 }
!man && !ind && blank && /^(    |\t)/ {
	ind = 1
	iname = name_of(prev)
	sub(/^(    |\t)/, "")
	add($0)
	next
}
!man {
	blank = ($0 ~ /^[ \t]*$/)
	if (!blank) prev = $0
}
# the file a display holds: the sentence before it ends with `NAME`:
function name_of(s) {
	if (match(s, /`[^`]+`:$/)) return substr(s, RSTART + 1, RLENGTH - 3)
	return ""
}
END {
	if (ind || fence) emit("", ind ? iname : fname)
	if (lit) { bad = "a display with no .Ed"; emit("", pname) }
}
