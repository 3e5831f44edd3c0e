/*
 * tests/unit/test_tui_scope.c - a scope's second trace (tui/scope.h) on a
 * real curses screen: newterm on /dev/null, so nothing reaches a terminal,
 * and the cells read back from stdscr. A CRO-like scope of 20 columns, one
 * bin a column, 6 band rows (12 half rows) over -1..+1 with y up, so that a
 * value v falls in half row floor((1 - v) * 6); the values are put at half
 * rows' middles. The cells wanted are worked out here from that: the
 * record's band glyphs ("'" upper half, "," lower, "|" both halves), the
 * second trace's "+", "#" where both are in one cell, the axis "." at row
 * 3, blank elsewhere (ASCII: the test sets no locale).
 */
#include <stdlib.h>
#include <string.h>

#include "../tui/scope.h"
#include "../tui/screen.h"
#include "check.h"

#define Y0   2
#define X0   3
#define H    7 /* the label row and 6 band rows */
#define W    20
#define ROWS (H - 1)
#define NONE (-1)

/* Half rows of each column: the record's band lo..hi, and the second
 * trace's (NONE: that trace has nothing there). */
static int rec_lo[W] = { 1, 2, 3, 4, 5, 3, 7, 8, 9, 10, 11, 10, 9, 8, 7, 6, 5, 4, NONE, NONE };
static int rec_hi[W] = { 1, 2, 3, 4, 5, 9, 7, 8, 9, 10, 11, 10, 9, 8, 7, 6, 5, 4, NONE, NONE };
static int ovr_k[W] = { NONE, NONE, 2, 6, 5, 6, 0, 9, 11, 11, 11, 0, 9, 1, 2, 3, 4, 4, 8, 0 };

static double at_half(int k)
{
	return 1 - (k + 0.5) / 6;
}

static void fill(lab_scope *s, int with_over)
{
	memset(s, 0, sizeof *s);
	s->title = "rec";
	s->xunit = "s";
	s->yunit = "MPa";
	s->xspan = 1;
	s->ymin = -1;
	s->ymax = 1;
	s->y_up = 1;
	s->nbins = W;
	s->head = W; /* the pen up */
	for (int i = 0; i < W; i++) {
		if (rec_lo[i] != NONE) {
			s->used[i] = 1;
			/* y up: the lower half row is the higher value */
			s->lo[i] = (float)at_half(rec_hi[i]);
			s->hi[i] = (float)at_half(rec_lo[i]);
		}
		if (with_over && ovr_k[i] != NONE) {
			s->over_used[i] = 1;
			s->over_lo[i] = s->over_hi[i] = (float)at_half(ovr_k[i]);
		}
	}
	if (with_over)
		s->over_title = "model";
}

/* The glyph wanted in band row r of column i, from the tables. */
static char wanted(int i, int r, int with_over)
{
	int top = rec_lo[i] != NONE && rec_lo[i] <= 2 * r && 2 * r <= rec_hi[i];
	int bot = rec_lo[i] != NONE && rec_lo[i] <= 2 * r + 1 && 2 * r + 1 <= rec_hi[i];
	int over = with_over && ovr_k[i] != NONE && ovr_k[i] / 2 == r;

	if (over)
		return top || bot ? '#' : '+';
	if (top && bot)
		return '|';
	if (top)
		return '\'';
	if (bot)
		return ',';
	return r == 3 ? '.' : ' ';
}

static char cell_at(int y, int x)
{
	return (char)(mvinch(y, x) & A_CHARTEXT);
}

/* The band cells that differ from what the tables want; the first printed. */
static int band_wrong(int y0, int with_over)
{
	int bad = 0;

	for (int i = 0; i < W; i++)
		for (int r = 0; r < ROWS; r++) {
			char got = cell_at(y0 + 1 + r, X0 + i), want = wanted(i, r, with_over);

			if (got != want && bad++ == 0)
				printf("    column %d row %d: got '%c', want '%c'\n", i, r, got,
				       want);
		}
	return bad;
}

/* 1 when column i's band cells are as the tables want. */
static int column_ok(int y0, int i, int with_over)
{
	for (int r = 0; r < ROWS; r++)
		if (cell_at(y0 + 1 + r, X0 + i) != wanted(i, r, with_over))
			return 0;
	return 1;
}

static void label_row(int y, char *buf, int n)
{
	int k = 0;

	for (int x = X0; x < X0 + W && k < n - 1; x++)
		buf[k++] = cell_at(y, x);
	buf[k] = '\0';
}

/* Overwrites the band region with Z, so that what a draw writes shows. */
static void blot(int y0)
{
	for (int r = 0; r < ROWS; r++)
		for (int i = 0; i < W; i++)
			mvaddch(y0 + 1 + r, X0 + i, 'Z');
}

/* Columns of the band region a draw wrote (not all Z), as a bit mask. */
static unsigned long written(int y0)
{
	unsigned long m = 0;

	for (int i = 0; i < W; i++)
		for (int r = 0; r < ROWS; r++)
			if (cell_at(y0 + 1 + r, X0 + i) != 'Z')
				m |= 1UL << i;
	return m;
}

static void test_overlay(void)
{
	static lab_scope s;
	static tui_scope c;
	char lab[W + 1];
	int bold_over = 1, plain_rec = 1;

	fill(&s, 1);
	scope_place(&c, Y0, X0, H, W);
	scope_draw(&c, &s);
	check(band_wrong(Y0, 1) == 0,
	      "record and model: each cell the record's band glyph, '+' the model's, '#' both");
	for (int i = 0; i < W; i++)
		for (int r = 0; r < ROWS; r++) {
			chtype ch = mvinch(Y0 + 1 + r, X0 + i);
			char g = (char)(ch & A_CHARTEXT);

			if ((g == '+' || g == '#') && !(ch & A_BOLD))
				bold_over = 0;
			if (strchr("|',", g) && (ch & A_BOLD))
				plain_rec = 0;
		}
	check(bold_over && plain_rec,
	      "the model's cells are in the pen's attribute (bold, no colour here), the record's "
	      "plain");
	label_row(Y0, lab, sizeof lab);
	check(strstr(lab, "rec |  model +") != NULL,
	      "the label names both pens with their glyphs (\"%s\")", lab);

	/* the economy: a column is drawn again only when a band in it moved */
	blot(Y0);
	ovr_k[7] = 3;
	s.over_lo[7] = s.over_hi[7] = (float)at_half(3);
	scope_draw(&c, &s);
	check(written(Y0) == 1UL << 7, "only the model's moved column is drawn again (mask %#lx)",
	      written(Y0));
	check(column_ok(Y0, 7, 1), "and it shows the model's new place, over the record");
	blot(Y0);
	rec_lo[12] = rec_hi[12] = 2;
	s.lo[12] = s.hi[12] = (float)at_half(2);
	scope_draw(&c, &s);
	check(written(Y0) == 1UL << 12, "only the record's moved column is drawn again (mask %#lx)",
	      written(Y0));
	blot(Y0);
	scope_draw(&c, &s);
	check(written(Y0) == 0, "nothing moved: nothing drawn (mask %#lx)", written(Y0));
	blot(Y0);
	s.over_used[19] = 0;
	scope_draw(&c, &s);
	ovr_k[19] = NONE;
	check(written(Y0) == 1UL << 19 && column_ok(Y0, 19, 1),
	      "the model taken off a column redraws that column alone, without it");
	blot(Y0);
	s.over_used[19] = 1;
	ovr_k[19] = 0;
	scope_draw(&c, &s);
	check(written(Y0) == 1UL << 19 && column_ok(Y0, 19, 1),
	      "and put back, that column alone again, with it");
}

/* A scope with over_title NULL draws as one with no second trace: the
 * model's bins, there or not, change no cell. */
static void test_without(void)
{
	static lab_scope with_bins, bare;
	static tui_scope a, b;
	char la[W + 1], lb[W + 1];
	int same = 1;
	const int ya = Y0 + H, yb = ya + H;

	fill(&with_bins, 1);
	with_bins.over_title = NULL;
	fill(&bare, 0);
	scope_place(&a, ya, X0, H, W);
	scope_place(&b, yb, X0, H, W);
	scope_draw(&a, &with_bins);
	scope_draw(&b, &bare);
	check(band_wrong(ya, 0) == 0, "over_title NULL: the record's glyphs alone, as wanted");
	for (int r = 0; r < H; r++)
		for (int i = 0; i < W; i++)
			if (mvinch(ya + r, X0 + i) != mvinch(yb + r, X0 + i))
				same = 0;
	label_row(ya, la, sizeof la);
	label_row(yb, lb, sizeof lb);
	check(same,
	      "and every cell, attributes and label too, as a scope without the model's bins");
	check(strstr(la, "model") == NULL && strstr(la, "rec") != NULL,
	      "its label names the record alone (\"%s\")", la);

	/* the second trace given a title later: all drawn again with it */
	with_bins.over_title = "model";
	scope_draw(&a, &with_bins);
	check(band_wrong(ya, 1) == 0, "a title set after: the model drawn over the record");
	with_bins.over_title = NULL;
	scope_draw(&a, &with_bins);
	check(band_wrong(ya, 0) == 0, "and taken away again: the record alone");
}

/* Narrow and tiny regions: the label shortens, nothing is drawn outside. */
static void test_narrow(void)
{
	static lab_scope s;
	static tui_scope c;
	int outside = 0;

	erase();
	fill(&s, 1);
	for (int w = 1; w <= 30; w++)
		for (int h = 1; h <= 4; h++) {
			erase();
			scope_place(&c, 5, 10, h, w);
			scope_draw(&c, &s);
			for (int y = 0; y < LINES; y++)
				for (int x = 0; x < COLS; x++)
					if ((y < 5 || y >= 5 + h || x < 10 || x >= 10 + w) &&
					    (mvinch(y, x) & A_CHARTEXT) != ' ')
						outside++;
		}
	check(outside == 0, "regions 1..30 by 1..4: nothing drawn outside them (%d cells)",
	      outside);
}

int main(void)
{
	FILE *out = fopen("/dev/null", "w"), *in = fopen("/dev/null", "r");
	SCREEN *sp = NULL;
	static const char *const terms[] = { "vt100", "xterm", "ansi" };

	for (size_t i = 0; !sp && out && in && i < sizeof terms / sizeof terms[0]; i++)
		sp = newterm(terms[i], out, in);
	if (!check(sp != NULL, "a curses screen on /dev/null"))
		return check_done();
	test_overlay();
	test_without();
	test_narrow();
	endwin();
	delscreen(sp);
	fclose(out);
	fclose(in);
	return check_done();
}
