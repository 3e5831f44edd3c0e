# tests/cli/docs_match.awk - does what a program printed match what a
# document shows? For tests/cli/docs.sh.
#
#   awk [-v base=LINE] -f docs_match.awk SHOWN PRINTED
#
# SHOWN is the document's text, PRINTED the program's (tabs expanded
# first). They match when they are the same line for line, except that a
# line "..." (indented or not) in SHOWN stands for any number of lines, none
# too: the lines shown between two "..." follow each other in PRINTED, in
# the order shown. Trailing blanks and blank lines at the end count for
# nothing, as a document cannot show them. Exits 0 on a match; otherwise 1,
# saying which shown line was not found where it should be (by its line in
# the document, when SHOWN starts at line base of it).
function norm(s) {
	gsub(/\r/, "", s)
	sub(/[ \t]+$/, "", s)
	return s
}
function elided(s) { return s ~ /^[ \t]*\.\.\.$/ }
# does the segment e[i..j-1] stand at a[p...]?
function at(i, j, p, k) {
	if (p < 1 || p + (j - i) - 1 > na) return 0
	for (k = 0; k < j - i; k++)
		if (e[i + k] != a[p + k]) return 0
	return 1
}
function miss(i, p, how) {
	printf "line %d, \"%s\", %s", base ? base + i - 1 : i, e[i], how
	if (p >= 1 && p <= na) printf "; printed line %d is \"%s\"", p, a[p]
	else if (p > na) printf "; the output ends at line %d", na
	printf "\n"
	exit 1
}
# by name, not FNR == NR, which an empty SHOWN would fool
FILENAME == ARGV[1] { e[++ne] = norm($0); next }
{ a[++na] = norm($0) }
END {
	while (ne > 0 && e[ne] == "") ne--
	while (na > 0 && a[na] == "") na--
	p = 1
	anchored = 1
	i = 1
	while (i <= ne) {
		if (elided(e[i])) { anchored = 0; i++; continue }
		j = i
		while (j <= ne && !elided(e[j])) j++
		if (anchored && j > ne) {
			# the last lines shown, right after what came before
			if (!at(i, j, p) || p + (j - i) - 1 != na) {
				for (k = 0; k < j - i && p + k <= na && e[i + k] == a[p + k]; k++) ;
				if (k == j - i) miss(j - 1, p + k, "is the last line shown, but the output goes on")
				miss(i + k, p + k, "is not printed there")
			}
			p = na + 1
		} else if (anchored) {
			if (!at(i, j, p)) {
				for (k = 0; k < j - i && p + k <= na && e[i + k] == a[p + k]; k++) ;
				miss(i + k, p + k, "is not printed there")
			}
			p += j - i
		} else if (j > ne) {
			# after "...", the last lines shown end the output
			q = na - (j - i) + 1
			if (q < p || !at(i, j, q)) miss(i, q, "is not among the last lines printed")
			p = na + 1
		} else {
			for (q = p; q <= na && !at(i, j, q); q++) ;
			if (q > na) {
				# say where it came nearest: the longest run of it printed
				best = 0
				for (q = p; q <= na; q++) {
					for (k = 0; k < j - i && q + k <= na && e[i + k] == a[q + k]; k++) ;
					if (k > best) { best = k; bq = q }
				}
				if (best == 0) miss(i, 0, "is not printed, in this order, after what came before")
				miss(i + best, bq + best, "is not printed after the shown line before it")
			}
			p = q + (j - i)
		}
		anchored = 1
		i = j
	}
	if (ne == 0 && na > 0) {
		printf "the document shows no output, but line 1 printed is \"%s\"\n", a[1]
		exit 1
	}
	if (anchored && p <= na) {
		printf "the output goes on after the last line shown: printed line %d is \"%s\"\n", p, a[p]
		exit 1
	}
	exit 0
}
