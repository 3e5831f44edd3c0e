/*
 * tests/unit/test_report.c - labs/report.c: the ASCII graph helper and
 * its ticks, and the JSON writer it sits beside.
 *
 * Graphs are checked by reading the text back: with given ranges chosen so
 * that one cell is one unit, a point's cell is known exactly.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../labs/report.h"
#include "check.h"

/* The lines of a text, split in place (the caller frees text and lines). */
static size_t split_lines(char *text, char ***lines)
{
	size_t n = 0, cap = 16;
	char **l = malloc(cap * sizeof *l);

	for (char *p = text; *p;) {
		char *nl = strchr(p, '\n');

		if (n == cap)
			l = realloc(l, (cap *= 2) * sizeof *l);
		l[n++] = p;
		if (!nl)
			break;
		*nl = '\0';
		p = nl + 1;
	}
	*lines = l;
	return n;
}

/* Lines from..n-1 run together, one space between: a legend that wrapped. */
static char *joined(char **lines, size_t n, size_t from)
{
	strbuf b;

	sb_init(&b);
	for (size_t i = from; i < n; i++)
		sb_printf(&b, "%s%s", i > from ? " " : "", lines[i]);
	return sb_take(&b);
}

static char *plot_text(const rp_plot_spec *sp)
{
	strbuf b;

	sb_init(&b);
	rp_plot(&b, sp);
	return sb_take(&b);
}

static size_t longest(char **lines, size_t n)
{
	size_t w = 0;

	for (size_t i = 0; i < n; i++)
		if (strlen(lines[i]) > w)
			w = strlen(lines[i]);
	return w;
}

/* Character at column c of line l, ' ' past its end. */
static char at(char **lines, size_t n, size_t l, size_t c)
{
	if (l >= n || c >= strlen(lines[l]))
		return ' ';
	return lines[l][c];
}

static void test_nice_step(void)
{
	check(rp_nice_step(10, 5) == 2, "nice step of 10 in 5 parts is 2 (got %g)",
	      rp_nice_step(10, 5));
	check(fabs(rp_nice_step(1.9, 4) - 0.5) < 1e-12,
	      "nice step of 1.9 in 4 parts is 0.5 (got %g)", rp_nice_step(1.9, 4));
	check(fabs(rp_nice_step(0.37, 5) - 0.1) < 1e-12,
	      "nice step of 0.37 in 5 parts is 0.1 (got %g)", rp_nice_step(0.37, 5));
	check(rp_nice_step(180, 4) == 50, "nice step of 180 in 4 parts is 50 (got %g)",
	      rp_nice_step(180, 4));
	check(fabs(rp_nice_step(3e-4, 3) - 1e-4) < 1e-16, "nice step of 3e-4 in 3 parts is 1e-4");
	check(rp_nice_step(0, 5) == 1 && rp_nice_step(NAN, 5) == 1,
	      "a zero or NaN span gets step 1, not a NaN");
}

/*
 * x and y both 0..10, labels "0".."10" two wide, so the plotting area
 * starts at column 4; width 15 leaves 11 columns and height 11 rows: one
 * cell per unit. Row 0 of the area is y = 10.
 */
static void test_markers_land(void)
{
	double x[] = { 0, 3, 10, 7 }, y[] = { 0, 7, 10, 2 };
	double x2[] = { 5 }, y2[] = { 5 };
	rp_series s[] = { { x, y, 4, 'o', "first", RP_MARKS },
			  { x2, y2, 1, '+', "second", RP_MARKS } };
	rp_plot_spec sp = { .ylabel = "y", .width = 15, .height = 11,
			    .xmin = 0, .xmax = 10, .ymin = 0, .ymax = 10, .xstep = 5, .ystep = 5,
			    .series = s, .nseries = 2 };
	char *text = plot_text(&sp), **l;
	size_t n = split_lines(text, &l);
	char *legend;
	int ok = 1;

	/* line 0 is the y label; the area is lines 1..11 */
	for (size_t k = 0; k < 4; k++) {
		size_t row = 1 + (size_t)(10 - y[k]), col = 4 + (size_t)x[k];

		if (at(l, n, row, col) != 'o') {
			ok = 0;
			printf("  point (%g, %g): line %zu col %zu holds '%c'\n", x[k], y[k], row,
			       col, at(l, n, row, col));
		}
	}
	check(ok, "every 'o' lands in its cell: col = 4 + x, line = 11 - y");
	check(at(l, n, 6, 9) == '+', "the second series' '+' at (5, 5)");
	check(strncmp(l[1], "10 +", 4) == 0 && strncmp(l[6], " 5 +", 4) == 0 &&
		  strncmp(l[11], " 0 +", 4) == 0,
	      "y ticks 10, 5, 0 on the rows of 10, 5 and 0, with '+' on the axis");
	check(strncmp(l[2], "   |", 4) == 0, "rows between ticks show '|'");
	check(n > 13 && strstr(l[12], "+----+----+") && strstr(l[13], "0    5   10"),
	      "x axis with '+' at ticks 0, 5, 10 and the labels under them (\"%s\")",
	      n > 13 ? l[13] : "");
	check(longest(l, n) <= 15, "no line longer than the width 15 (longest %zu)", longest(l, n));
	legend = joined(l, n, 14);
	check(strcmp(legend, "o first + second") == 0,
	      "legend \"%s\" wrapped to the width, no overlap note when nothing overlaps", legend);
	free(legend);
	free(l);
	free(text);
}

static void test_overlap_rules_joins(void)
{
	double xa[] = { 2, 8 }, ya[] = { 2, 8 }, xb[] = { 2 }, yb[] = { 2 };
	rp_series s[] = { { xa, ya, 2, 'o', "a", RP_JOINED }, { xb, yb, 1, 'x', "b", RP_MARKS } };
	rp_rule r[] = { { 1, 5, ':', "x = 5" }, { 0, 9, '-', NULL } };
	rp_plot_spec sp = { .width = 15, .height = 11,
			    .xmin = 0, .xmax = 10, .ymin = 0, .ymax = 10, .xstep = 5, .ystep = 5,
			    .series = s, .nseries = 2, .rules = r, .nrules = 2 };
	char *text = plot_text(&sp), **l;
	size_t n = split_lines(text, &l);
	char *legend;
	int colon = 1;

	/* no y label: the area is lines 0..10 */
	check(at(l, n, 8, 6) == '*', "two series on one cell show '*' (got '%c')", at(l, n, 8, 6));
	check(at(l, n, 2, 12) == 'o', "the other point of the joined series is still 'o'");
	check(at(l, n, 5, 9) == '.' && at(l, n, 4, 10) == '.' && at(l, n, 7, 7) == '.',
	      "'.' joins (2, 2) to (8, 8) through (5, 5) (got '%c')", at(l, n, 5, 9));
	check(at(l, n, 1, 4) == '-' && at(l, n, 1, 14) == '-', "horizontal rule '-' along y = 9");
	for (size_t row = 0; row < 11; row++)
		if (row != 1 && row != 5 && at(l, n, row, 9) != ':')
			colon = 0;
	check(colon, "vertical rule ':' down x = 5, beneath the join and crossing rule");
	legend = joined(l, n, 13);
	check(strstr(legend, "* two or") != NULL && strstr(legend, ": x = 5") != NULL,
	      "the legend explains '*' and names the labelled rule (\"%s\")", legend);
	free(legend);
	free(l);
	free(text);
}

/* Auto ranges from the data: widened to whole nice steps, NaN ignored. */
static void test_auto_and_nan(void)
{
	double x[] = { 5.2, 20, NAN, 37.1, 60, 78.5 };
	double y[] = { 0.0011, 0.08, 5.0, 1.93, NAN, 0.056 };
	rp_series s[] = { { x, y, 6, 'o', "curve", RP_JOINED } };
	rp_plot_spec sp = { .title = "A graph", .xlabel = "rad/s", .ylabel = "mm",
			    .series = s, .nseries = 1 };
	char *text = plot_text(&sp), **l;
	size_t n = split_lines(text, &l), marks = 0, rows = 0, axis = 0;

	for (size_t i = 0; i < n; i++)
		for (const char *p = l[i]; *p; p++)
			marks += *p == 'o' && i + 1 < n; /* the legend has one too */
	check(marks == 4, "the NaN points are skipped: 4 markers of 6 points (got %zu)", marks);
	check(strcmp(l[0], "A graph") == 0 && strcmp(l[1], "mm") == 0, "title, then the y label");
	for (size_t i = 2; i < n; i++) {
		if (strstr(l[i], "+---")) {
			axis = i;
			break;
		}
		rows++;
	}
	check(rows == 16, "default height: 16 rows in the area (got %zu)", rows);
	check(longest(l, n) <= 78, "default width: no line beyond 78 (longest %zu)", longest(l, n));
	check(strncmp(l[2], "2.0 +", 5) == 0 && strncmp(l[axis - 1], "0.0 +", 5) == 0,
	      "y from 0.0 to 2.0, rounded out to the 0.5 step (\"%s\" .. \"%s\")", l[2],
	      l[axis - 1]);
	check(axis + 1 < n && strstr(l[axis + 1], "0") == l[axis + 1] + 5 &&
		  strstr(l[axis + 1], "80") != NULL,
	      "x ticks from 0 to 80 (\"%s\")", axis + 1 < n ? l[axis + 1] : "");
	check(strstr(text, "5.0") == NULL, "the point with a NaN x does not stretch the y axis");
	free(l);
	free(text);
}

static void test_widths(void)
{
	double x[50], y[50];
	rp_series s[] = { { x, y, 50, 'o', "a rather long label for the first series", RP_JOINED },
			  { y, x, 50, '+', "and another long one", RP_MARKS },
			  { x, x, 50, 'x', "third", RP_MARKS } };
	rp_rule r[] = { { 1, 0.5, ':', "the middle of the graph, a long rule label" } };
	int ok = 1;

	for (int i = 0; i < 50; i++) {
		x[i] = i / 49.0;
		y[i] = sin(6 * x[i]) * 1234.5;
	}
	for (int w = 30; w <= 100; w += 7)
		for (int h = 4; h <= 24; h += 10) {
			rp_plot_spec sp = { .title = "a title far longer than the narrowest graph we draw",
					    .xlabel = "x", .ylabel = "y", .width = w, .height = h,
					    .series = s, .nseries = 3, .rules = r, .nrules = 1 };
			char *text = plot_text(&sp), **l;
			size_t n = split_lines(text, &l), rows = 0;

			for (size_t i = 2; i < n && !strstr(l[i], "+--"); i++)
				rows++;
			if (longest(l, n) > (size_t)w || rows != (size_t)h) {
				ok = 0;
				printf("  width %d height %d: longest %zu, %zu rows\n", w, h,
				       longest(l, n), rows);
			}
			free(l);
			free(text);
		}
	check(ok, "widths 30..100, heights 4..24: every line fits, the area has the rows asked");
}

static void test_empty(void)
{
	double x[] = { NAN }, y[] = { 1 };
	rp_series s[] = { { x, y, 1, 'o', "nothing", RP_MARKS } };
	rp_plot_spec none = { .title = "t" }, nan = { .series = s, .nseries = 1 };
	char *a = plot_text(&none), *b = plot_text(&nan);

	check(strcmp(a, "t\n(no points to plot)\n") == 0, "no series: one line says so");
	check(strcmp(b, "(no points to plot)\n") == 0, "only NaN points: the same");
	free(a);
	free(b);
}

static void test_json(void)
{
	strbuf b;
	json_writer w;

	sb_init(&b);
	jw_init(&w, &b);
	jw_obj(&w);
	jw_knum(&w, "a", 1.5);
	jw_knum(&w, "b", NAN);
	jw_key(&w, "c");
	jw_arr(&w);
	jw_num(&w, 1);
	jw_str(&w, "q\"");
	jw_arr_end(&w);
	jw_obj_end(&w);
	check(strcmp(b.s, "{\"a\":1.5,\"b\":null,\"c\":[1,\"q\\\"\"]}") == 0,
	      "JSON writer: commas, NaN as null, quotes escaped (%s)", b.s);
	sb_free(&b);
}

static void test_wrap_and_cell(void)
{
	strbuf b;

	sb_init(&b);
	rp_wrap(&b, "Note, none: too few points for a curve", 16, 2);
	check(strcmp(b.s, "Note, none: too\n  few points for\n  a curve\n") == 0,
	      "wrap at spaces, later lines indented");
	sb_clear(&b);
	rp_wrap(&b, "  short  ", 16, 2);
	check(strcmp(b.s, "short\n") == 0, "a short text is one line, blanks trimmed");
	sb_clear(&b);
	rp_wrap(&b, "abcdefghijklmnopqrstuvwxyz end", 10, 0);
	check(strcmp(b.s, "abcdefghij\nend\n") == 0, "a word longer than the line is cut");
	sb_clear(&b);
	rp_wrapf(&b, 16, 2, "Note, %s: too %s points for a %s", "none", "few", "curve");
	check(strcmp(b.s, "Note, none: too\n  few points for\n  a curve\n") == 0,
	      "rp_wrapf wraps the text its format makes as rp_wrap does");
	sb_clear(&b);
	rp_cell(&b, -0.4, 4, 0);
	rp_cell(&b, -0.04, 5, 1);
	rp_cell(&b, -0.6, 4, 0);
	rp_cell(&b, NAN, 3, 2);
	check(strcmp(b.s, "   0  0.0  -1  -") == 0, "rp_cell: no \"-0\", NaN as \"-\" (\"%s\")", b.s);
	sb_free(&b);
}

int main(void)
{
	test_nice_step();
	test_markers_land();
	test_overlap_rules_joins();
	test_auto_and_nan();
	test_widths();
	test_empty();
	test_json();
	test_wrap_and_cell();
	return check_done();
}
