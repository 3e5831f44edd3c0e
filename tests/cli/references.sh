# tests/cli/references.sh - each bench's physics reference, labs/<id>.md, is
# what the code cites, and it says what the program does:
#  - nothing cites the planning notes that live outside the repository;
#  - every labs/<id>.md cited exists, and so does every heading cited after
#    it, on the same line: labs/<id>.md, "Heading" (a heading is named, not
#    numbered, and a file is named with its folder);
#  - every built bench has its reference, with the standard headings, and
#    the code cites each reference;
#  - its "Defaults" table lists every parameter as `params` shows it (name,
#    unit, range, default, in order), so a default changed without the
#    reference fails here;
#  - its "Constants" table gives for each constant the value its #define
#    has in labs/<id>*.c or labs/<id>*.h, and every #define of the bench's
#    header and model file (labs/<id>.h, labs/<id>.c) has a row.
. "$(dirname "$0")/lib.sh"

# The tree's own text: sources, scripts, man pages, references, Makefile.
find . \( -name .git -o -name 'build*' \) -prune -o -type f \
	\( -name '*.[ch]' -o -name '*.sh' -o -name '*.md' -o -name '*.[15]' -o -name Makefile \) \
	-print | sort >"$T/files"
ok "the tree has sources and references to check" grep -q 'labs/.*\.md$' "$T/files"

# Where each list of offending lines goes: after the FAIL line, indented.
show() { sed 's/^/    /' "$1"; }

xargs grep -HnE 'shared/(labs|seeds)' <"$T/files" >"$T/notes"
ok "nothing cites the planning notes or seeds outside the repository" [ ! -s "$T/notes" ]
show "$T/notes"

# Citations: file:line:labs/<id>.md, "Heading" and "Heading"
xargs grep -HnoE 'labs/[A-Za-z0-9_]+\.md(,? "[^"]+"((,| and| or) "[^"]+")*)?' <"$T/files" \
	>"$T/cites"
: >"$T/bad-cites"
while IFS= read -r line; do
	where=${line%%:labs/*}
	cite=labs/${line#*:labs/}
	md=${cite%%.md*}.md
	case $md in labs/NAME.md | labs/ID.md) continue ;; esac # README's placeholders
	if [ ! -f "$md" ]; then
		echo "$where: $md does not exist" >>"$T/bad-cites"
		continue
	fi
	# the quoted headings after the file name, one a line
	printf '%s\n' "${cite#"$md"}" | grep -oE '"[^"]+"' | tr -d '"' |
		while IFS= read -r h; do
			awk -v h="$h" '/^#+ / { sub(/^#+ +/, ""); if ($0 == h) f = 1 }
			     END { exit !f }' "$md" ||
				echo "$where: $md has no heading \"$h\"" >>"$T/bad-cites"
		done
done <"$T/cites"
[ -s "$T/cites" ] || echo "no citation of a labs/*.md found" >"$T/bad-cites"
ok "every labs/*.md cited exists, with every heading cited ($(wc -l <"$T/cites") citations)" \
	[ ! -s "$T/bad-cites" ]
show "$T/bad-cites"

xargs grep -HnE '\.md,? *sections? *[0-9]|labs/[A-Za-z0-9_]+\.md,[[:space:]]*$|labs/[A-Za-z0-9_]+\.md,? "[^"]*$' \
	<"$T/files" >"$T/numbered"
ok "no citation names a section by number or leaves its heading for the next line" \
	[ ! -s "$T/numbered" ]
show "$T/numbered"

stems=$(for f in labs/*.md; do basename "$f" .md; done | paste -sd '|' -)
xargs grep -HnE "(^|[^/A-Za-z0-9_.-])($stems)\.md" <"$T/files" >"$T/bare"
ok "each reference is cited with its folder, labs/<id>.md" [ ! -s "$T/bare" ]
show "$T/bare"

for f in labs/*.md; do
	grep -v '\.md$' "$T/files" | xargs grep -lE "(^|[^/A-Za-z0-9_.-])$f" >"$T/users"
	ok "$f is cited by the code" [ -s "$T/users" ]
done

# The built benches, as the program lists them.
"$BENCHTOP" list | awk -F '\t' '$2 !~ /\(coming\)$/ { print $1 }' >"$T/built"
ok "the program lists its built benches" [ -s "$T/built" ]

# The rows of a table under a "## " section (its subsections included):
# the cells of each row that starts with a `name`, tab-separated, trimmed,
# backticks gone.
rows() {
	awk -v sec="## $1" '/^## / { in_sec = $0 == sec; next }
	     in_sec && /^\| *`/ {
		n = split($0, c, "|"); out = ""
		for (i = 2; i < n; i++) {
			gsub(/^[ \t]+|[ \t]+$/, "", c[i]); gsub(/`/, "", c[i])
			out = out (i > 2 ? "\t" : "") c[i]
		}
		print out
	     }' "$2"
}

# Arithmetic on #define values and on the references' value cells: numbers,
# + - * / and brackets, C casts to a number type (dropped), M_PI, the
# spine's LAB_TICKS_PER_S, and the names the defines in DEFS give.
# Prints "ok", or what it could not evaluate or which did not match.
EVAL='
function skip() { while (substr(S, P, 1) ~ /[ \t]/) P++ }
function ev(s, depth,   sS, sP, v) {
	if (depth > 20) { ERR = "a #define refers to itself"; return 0 }
	gsub(/\((size_t|int|long|unsigned|double)\)/, "", s)
	sS = S; sP = P; S = s; P = 1
	v = expr(depth); skip()
	if (P <= length(S)) ERR = "cannot evaluate \"" S "\""
	S = sS; P = sP
	return v
}
function expr(depth,   v, o) {
	v = term(depth)
	for (;;) {
		skip(); o = substr(S, P, 1)
		if (o != "+" && o != "-") return v
		P++
		if (o == "+") v += term(depth); else v -= term(depth)
	}
}
function term(depth,   v, o, d) {
	v = factor(depth)
	for (;;) {
		skip(); o = substr(S, P, 1)
		if (o != "*" && o != "/") return v
		P++; d = factor(depth)
		if (o == "*") v *= d
		else if (d == 0) { ERR = "division by zero in \"" S "\""; return 0 }
		else v /= d
	}
}
function factor(depth,   c, t, v, name) {
	skip(); c = substr(S, P, 1); t = substr(S, P)
	if (c == "-") { P++; return -factor(depth) }
	if (c == "+") { P++; return factor(depth) }
	if (c == "(") {
		P++; v = expr(depth); skip()
		if (substr(S, P, 1) != ")") ERR = "unbalanced brackets in \"" S "\""
		P++; return v
	}
	if (match(t, /^([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?[uUlLfF]*/)) {
		v = substr(t, 1, RLENGTH); P += RLENGTH
		sub(/[uUlLfF]+$/, "", v)
		return v + 0
	}
	if (match(t, /^[A-Za-z_][A-Za-z0-9_]*/)) {
		name = substr(t, 1, RLENGTH); P += RLENGTH
		if (name == "M_PI") return 3.14159265358979323846
		if (name == "M_SQRT2") return 1.41421356237309504880
		if (name == "LAB_TICKS_PER_S") return '"$(awk '$1 == "#define" && $2 == "LAB_TICKS_PER_S" { sub(/L$/, "", $3); print $3 }' engine/lab.h)"'
		if (!(name in def)) { ERR = "unknown name " name; return 0 }
		return ev(def[name], depth + 1)
	}
	ERR = "cannot evaluate \"" S "\""
	P = length(S) + 1
	return 0
}
'

while IFS= read -r id; do
	md=labs/$id.md
	ok "bench $id has its reference $md" [ -f "$md" ]
	[ -f "$md" ] || continue
	for h in Apparatus Model Defaults Constants "Beyond the textbook" Procedure Analysis \
		Decisions; do
		ok "$md has a section \"$h\"" grep -qx "## $h" "$md"
	done

	# Defaults: name, value, unit, range from params; a choice's "a|b"
	# is "a, b" in a table.
	"$BENCHTOP" run "$id" -e params >"$T/$id.params" 2>&1
	awk 'NR > 1 { r = $4; gsub(/\|/, ", ", r); print $1 "\t" $2 "\t" $3 "\t" r }' \
		"$T/$id.params" >"$T/$id.want"
	rows Defaults "$md" | awk -F '\t' '{ print $1 "\t" $4 "\t" $2 "\t" $3 }' >"$T/$id.have"
	awk -F '\t' '
	function isnum(s) { return s ~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/ }
	function same(a, b) { return isnum(a) && isnum(b) ? a + 0 == b + 0 : a == b }
	function same_range(a, b,   x, y) {
		if (index(a, "..") && index(b, "..")) {
			split(a, x, /\.\./); split(b, y, /\.\./)
			return same(x[1], y[1]) && same(x[2], y[2])
		}
		return a == b
	}
	FNR == NR { want[++nw] = $0; next }
	{ have[++nh] = $0 }
	END {
		n = nw > nh ? nw : nh
		for (i = 1; i <= n; i++) {
			split(want[i], a, "\t"); split(have[i], b, "\t")
			if (!(a[1] == b[1] && same(a[2], b[2]) && a[3] == b[3] && same_range(a[4], b[4]))) {
				printf "params (name default unit range): %s\n", want[i]
				printf "reference:                        %s\n", have[i]
				bad = 1
			}
		}
		exit bad || nw == 0
	}' "$T/$id.want" "$T/$id.have" >"$T/$id.defaults"
	ok "$md, \"Defaults\" lists every parameter of $id as params does" \
		[ $? -eq 0 ]
	show "$T/$id.defaults"

	# Constants: every #define with a value in the bench's files.
	for f in labs/"$id".[ch] labs/"$id"_*.[ch]; do
		[ -f "$f" ] || continue
		awk -v f="${f#labs/}" '/^#define[ \t]+[A-Za-z_][A-Za-z0-9_]*[ \t]/ {
			s = $0; sub(/\/\*.*$/, "", s); sub(/\/\/.*$/, "", s)
			sub(/^#define[ \t]+/, "", s)
			name = s; sub(/[ \t].*$/, "", name)
			sub(/^[A-Za-z_][A-Za-z0-9_]*[ \t]+/, "", s); gsub(/[ \t]+$/, "", s)
			if (s != "") print name "\t" s "\t" f
		}' "$f"
	done >"$T/$id.defs"
	rows Constants "$md" >"$T/$id.consts"
	awk -F '\t' "$EVAL"'
	FNR == NR { def[$1] = $2; n_def[$1]++; d_expr[$1, n_def[$1]] = $2; d_file[$1, n_def[$1]] = $3; next }
	{
		rows++
		ERR = ""; want = ev($2, 0)
		if (ERR != "") { print $1 ": the reference says " $2 ": " ERR; bad = 1; next }
		if (!($1 in n_def)) { print $1 ": no #define of it in labs/'"$id"'.[ch] or labs/'"$id"'_*.[ch]"; bad = 1; next }
		# a decimal the reference gives for a worked-out #define (60 / (2
		# M_PI)) stands for it to half its last digit
		tol = 1e-12 * (want < 0 ? -want : want)
		if ($2 ~ /^[-+]?[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$/) {
			m = $2; e = 0
			if (match(m, /[eE]/)) { e = substr(m, RSTART + 1) + 0; m = substr(m, 1, RSTART - 1) }
			dec = index(m, ".") ? length(m) - index(m, ".") : 0
			tol = 0.5 * 10 ^ (e - dec) + tol
		}
		for (k = 1; k <= n_def[$1]; k++) {
			ERR = ""; got = ev(d_expr[$1, k], 0)
			if (ERR != "") { print $1 " in " d_file[$1, k] ": " ERR; bad = 1; continue }
			d = got - want
			if (d < 0) d = -d
			# a number written in the code is copied, not rounded
			lit = d_expr[$1, k] ~ /^([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?[uUlLfF]*$/
			if (d > (lit ? 0 : tol)) {
				printf "%s: %s says %s (%.10g), the reference %s\n", $1, d_file[$1, k], d_expr[$1, k], got, $2
				bad = 1
			}
		}
	}
	END { exit bad || rows == 0 }' "$T/$id.defs" "$T/$id.consts" >"$T/$id.values"
	ok "$md, \"Constants\" gives each constant the value its #define has" [ $? -eq 0 ]
	show "$T/$id.values"

	awk -F '\t' -v h="$id.h" -v c="$id.c" 'FNR == NR { listed[$1] = 1; next }
		($3 == h || $3 == c) && !($1 in listed) { print $3 ": " $1 " = " $2; bad = 1 }
		END { exit bad }' "$T/$id.consts" "$T/$id.defs" >"$T/$id.missing"
	ok "$md, \"Constants\" has a row for every constant of labs/$id.h and labs/$id.c" \
		[ $? -eq 0 ]
	show "$T/$id.missing"
done <"$T/built"
finish
