/*
 * tests/unit/test_tui_art.c - each built bench finds its schematic from its
 * own lab_ops table, where the schematic registered itself: no second list
 * of benches, and nothing matched by name, so a table that only shares a
 * bench's id (a test's stand-in) gets none, and a second schematic for a
 * bench does not displace the first. A coming bench may have its schematic
 * drawn ahead of it (the forklift's); then it is a whole one.
 *
 * And the forklift's schematic drawn on a real curses screen (newterm on
 * /dev/null, ASCII: no locale is set), its cells read back from stdscr,
 * in the pane the bench has at 80x24 (rows 1 to 17, 34 columns: a canvas
 * of 33, the drawing's rows 3 lower). The cells wanted follow from the
 * drawing's rules (tui/forklift_art.c): the mast fills the 6 rows between
 * the box's and the body's, 2 to 8, so L = 3 m gives 2 rows a metre; the
 * columns are then at most 4 a row's metre (8 a metre), which the default
 * truck (l2 + l1 + 2 l6 = 2.35 m in 30 columns) is held to; the motion
 * times scale at those.
 */
#include <math.h>
#include <string.h>

#include "../labs/forklift.h"
#include "../labs/free.h"
#include "../labs/lab.h"
#include "../tui/art.h"
#include "../tui/screen.h"
#include "check.h"

#define PANE_Y  1
#define PANE_H  17
#define ART_W   34
#define OY      3 /* (17 - 11) / 2 */
#define CPM     8 /* columns a metre */
#define RPM     2 /* rows a metre */
#define ROW_PIN 8 /* the body's row at rest */

static const forklift_art rest = {
	.l1 = 1.15f, .l2 = 0.2f, .h4 = 0.5f, .L = 3, .l6 = 0.5f, .alpha = (float)(18 * M_PI / 180)
};

static char at(int r, int c)
{
	return (char)(mvinch(PANE_Y + OY + r, c) & A_CHARTEXT);
}

/* Row r of the drawing as text. */
static const char *row_w(int r, int w)
{
	static char buf[81];

	for (int c = 0; c < w && c < 80; c++)
		buf[c] = at(r, c);
	buf[w < 80 ? w : 80] = '\0';
	return buf;
}

static const char *row(int r)
{
	return row_w(r, ART_W);
}

/* The first column of row r holding ch, -1 none. */
static int col_of(int r, char ch)
{
	const char *p = strchr(row(r), ch);

	return p ? (int)(p - row(r)) : -1;
}

static void draw(const tui_art_ops *ops, const forklift_art *t, int y, int x, int h, int w)
{
	static lab_view v;
	void *a = ops->create();
	art_clock clk = { 1, 0, 20 };

	memset(&v, 0, sizeof v);
	if (t)
		lab_art_put(&v, t);
	erase();
	ops->place(a, y, x, h, w);
	ops->draw(a, &v, &clk);
	ops->destroy(a);
}

static void test_forklift(const tui_art_ops *ops)
{
	forklift_art t = rest;
	int xb, xr, ok, outside;

	draw(ops, &t, PANE_Y, 0, PANE_H, ART_W);
	xb = col_of(ROW_PIN, 'o');
	xr = col_of(9, 'O');
	check(xb > 0 && col_of(9, 'O') >= 0 && strrchr(row(9), 'O') - row(9) == xb,
	      "at rest: the pin B at column %d, over the front tyre", xb);
	check(xb - xr == (int)lround((rest.l1 + rest.l2) * CPM),
	      "the tyres (l1 + l2) 8 columns a metre apart (%d)", xb - xr);
	ok = 1;
	for (int r = 2; r < ROW_PIN; r++)
		ok &= at(r, xb) == '|' && strchr(row(r), '|') - row(r) == xb;
	check(ok, "the mast upright from the pin to the tip, rows 2 to 7, in the pin's column");
	check(at(1, xb + 1) == '[' && at(1, xb + 2 * CPM * 0.5) == ']' && at(2, xb + 1) == '-' &&
		  at(2, xb + 8) == '-',
	      "the load: the forks at the tip, the box on them 2 l6 long ('%s')", row(1));
	check(at(ROW_PIN - 1, xb + 1) == '*',
	      "the gauge's mark on the mast's face at h4 (a row up), '%s'", row(ROW_PIN - 1));
	check(strstr(row(0), "motion") == NULL, "at rest (scale 0): no motion line ('%s')", row(0));

	/* the body bounced a row up: the whole mast with it, the tyres stay */
	t.scale = 200;
	t.z = (float)(1.0 / RPM / 200);
	draw(ops, &t, PANE_Y, 0, PANE_H, ART_W);
	check(strncmp(row(0), "motion x 200", 12) == 0, "the scale said: '%s'", row(0));
	check(at(ROW_PIN - 1, xb) == 'o' && at(ROW_PIN - 1, xr) == '=' && at(9, xb) == 'O' &&
		  at(1, xb) == '|' && at(0, xb + 1) == '[',
	      "z scale a row: body, pin, mast and load a row up, tyres left on the ground");
	/* pitched, front up: the rear end stays, the front rises */
	t.z = 0;
	t.phi = (float)(1.5 / RPM / 200 / (rest.l1 + rest.l2));
	draw(ops, &t, PANE_Y, 0, PANE_H, ART_W);
	check(at(ROW_PIN, xr) == '=' && at(ROW_PIN - 1, xb) == 'o',
	      "phi lifting the front: the rear at rest, the pin a row up");

	/* the elastic mast bent, 4 columns at the tip: through w[] */
	t.phi = 0;
	t.elastic = 1;
	for (int k = 0; k < FORKLIFT_ART_PTS; k++)
		t.w[k] = (float)(4.0 / CPM / 200 * pow(k / 8.0, 2));
	draw(ops, &t, PANE_Y, 0, PANE_H, ART_W);
	/* row 5 is 1.5 m up, point 4: a quarter of the tip's, 1 column */
	check(col_of(2, '/') == xb + 4 && at(1, xb + 5) == '[',
	      "bent: the tip w[last] scale = 4 columns over, the load with it ('%s')", row(2));
	check(at(5, xb + 1) != ' ' && at(5, xb) == ' ',
	      "and half way up a quarter of that, bent, not straight ('%s')", row(5));
	t.w[FORKLIFT_ART_PTS - 1] *= 2;
	draw(ops, &t, PANE_Y, 0, PANE_H, ART_W);
	check(strpbrk(row(2), "/|\\") - row(2) == xb + 8,
	      "w[last] doubled: the tip 8 columns over ('%s')", row(2));
	/* rigid: a straight line to the tip, half of it half way up */
	t.elastic = 0;
	for (int k = 0; k < FORKLIFT_ART_PTS; k++)
		t.w[k] = (float)(4.0 / CPM / 200 * k / 8.0);
	draw(ops, &t, PANE_Y, 0, PANE_H, ART_W);
	check(col_of(2, '/') == xb + 4 && at(5, xb + 2) == '/',
	      "rigid: leaning straight, 2 columns half way up, 4 at the tip ('%s')", row(5));

	t = rest;
	t.fitting = 1;
	t.start = 2;
	t.starts = 5;
	t.iteration = 14;
	t.S = 3.21f;
	draw(ops, &t, PANE_Y, 0, PANE_H, ART_W);
	check(strncmp(row(10), "fit: start 2 of 5, iteration 14", 31) == 0,
	      "fitting: the fit's line under the truck ('%s')", row(10));
	draw(ops, &t, PANE_Y, 0, PANE_H, 80);
	check(strstr(row_w(10, 80), "fit: start 2 of 5, iteration 14, S 3.21e+00") != NULL,
	      "wider: with S ('%s')", row_w(10, 80));

	/* anywhere, any size, the struct missing or wild: inside its region */
	outside = 0;
	for (int w = 1; w <= 60; w += 3)
		for (int h = 1; h <= 14; h++) {
			forklift_art wild = rest;

			wild.scale = 1e6f;
			wild.z = 1;
			wild.phi = -1;
			wild.elastic = h % 2;
			for (int k = 0; k < FORKLIFT_ART_PTS; k++)
				wild.w[k] = (float)(k % 2 ? 1e3 : -1e3);
			for (int pass = 0; pass < 3; pass++) {
				draw(ops, pass == 0 ? &wild : pass == 1 ? &rest : NULL, 3, 5, h, w);
				for (int y = 0; y < LINES; y++)
					for (int x = 0; x < COLS; x++)
						if ((y < 3 || y >= 3 + h || x < 5 || x >= 5 + w) &&
						    (mvinch(y, x) & A_CHARTEXT) != ' ')
							outside++;
			}
		}
	check(outside == 0, "regions 1..60 by 1..14, wild motion or none: nothing outside (%d)",
	      outside);
}

static void *no_create(void)
{
	return NULL;
}

int main(void)
{
	static const lab_ops stand_in = { .id = "free",
					  .title = "free, as a test builds it",
					  .ready = 1 };
	static const tui_art_ops second = { .lab = &lab_free, .create = no_create };
	static art_entry second_entry = { &second, NULL };
	const tui_art_ops *first;

	for (size_t i = 0; i < lab_count; i++) {
		const lab_ops *lab = lab_all[i];
		const tui_art_ops *art = art_for(lab);

		if (lab->ready)
			check(art && art->lab == lab && art->create && art->draw,
			      "%s: the bench's own table finds its schematic", lab->id);
		else
			check(!art || (art->lab == lab && art->create && art->draw),
			      "%s: a coming bench has no schematic yet, or a whole one drawn "
			      "ahead of it",
			      lab->id);
	}
	check(
	    art_for(&stand_in) == NULL,
	    "a table that only shares the id \"free\" gets no schematic: it is found by the table");
	first = art_for(&lab_free);
	art_register(&second_entry);
	check(art_for(&lab_free) == first,
	      "a second schematic for the free bench leaves the first");
	{
		FILE *out = fopen("/dev/null", "w"), *in = fopen("/dev/null", "r");
		SCREEN *sp = out && in ? newterm("vt100", out, in) : NULL;
		const tui_art_ops *fk = art_for(lab_find("forklift"));

		if (check(sp && fk, "a curses screen on /dev/null, and the forklift's schematic")) {
			test_forklift(fk);
			endwin();
			delscreen(sp);
		}
	}
	return check_done();
}
