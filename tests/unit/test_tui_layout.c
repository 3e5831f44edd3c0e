/*
 * tests/unit/test_tui_layout.c - where the bench screen puts every
 * parameter and every scope a bench has (tui/layout.h).
 *
 * Controls: the built benches' parameters all have a row at 80x24, in the
 * pane's 10 rows; a bench as large as the ceilings allow (48 parameters)
 * is never drawn past its pane, which grows into the scopes' room but
 * leaves them their rows, and what does not fit is counted, not dropped
 * unsaid; on a large terminal all 48 have a row.
 *
 * Scopes: no built bench has two yet (free has its drum, forced its CRO,
 * gear none), so how several share the room is tested here, on the layout
 * itself: one scope takes the whole region, as on the benches today; two
 * sit side by side at 80x24, where the region is 7 rows, and stack at full
 * width on a taller terminal; the servo's four recorder channels fit
 * 80x24 and stack on a large screen; and over many regions every scope
 * gets a cell of its own inside the region, rows share the width out
 * evenly with one blank column between neighbours, and the cells of a row
 * span it. tests/tui/scopes.sh draws the benches' own scopes in tmux.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../labs/forced.h"
#include "../labs/free.h"
#include "../labs/gear.h"
#include "../labs/modal.h"
#include "../tui/layout.h"
#include "check.h"

static scope_cell cells[8];

/* The region under the schematic: rows 12 to 18 of 80x24. */
#define Y0 12

static int inside(const scope_cell *c, int y, int x, int h, int w)
{
	return c->y >= y && c->x >= x && c->h >= 1 && c->w >= 1 && c->y + c->h <= y + h &&
	       c->x + c->w <= x + w;
}

static int overlap(const scope_cell *a, const scope_cell *b)
{
	return a->x < b->x + b->w && b->x < a->x + a->w && a->y < b->y + b->h && b->y < a->y + a->h;
}

static void test_cases(void)
{
	int cols;

	cols = scope_grid(1, Y0, 0, 7, 80, cells);
	check(cols == 1 && cells[0].y == Y0 && cells[0].x == 0 && cells[0].h == 7 &&
		  cells[0].w == 80,
	      "one scope at 80x24 takes the whole region, 7 rows by 80 (%d x %d at %d,%d)",
	      cells[0].h, cells[0].w, cells[0].y, cells[0].x);

	cols = scope_grid(2, Y0, 0, 7, 80, cells);
	check(cols == 2 && cells[0].y == Y0 && cells[1].y == Y0 && cells[0].h == 7 &&
		  cells[1].h == 7,
	      "two at 80x24 sit side by side, each the region's 7 rows (%d across, %d and %d rows)",
	      cols, cells[0].h, cells[1].h);
	check(cells[0].x == 0 && cells[1].x == cells[0].w + 1 &&
		  cells[0].w + 1 + cells[1].w == 80 && abs(cells[0].w - cells[1].w) <= 1,
	      "sharing the 80 columns evenly, one blank between (%d and %d wide)", cells[0].w,
	      cells[1].w);

	cols = scope_grid(2, Y0, 0, 20, 80, cells);
	check(cols == 1 && cells[0].w == 80 && cells[1].w == 80 && cells[0].h == 10 &&
		  cells[1].y == Y0 + 10 && cells[1].h == 10,
	      "two in 20 rows (a 40-row terminal) stack at full width, 10 rows each (%d across)",
	      cols);

	cols = scope_grid(4, Y0, 0, 7, 80, cells);
	check(cols == 4, "four at 80x24 go side by side, 7 rows each (%d across)", cols);
	for (int i = 0; i < 4; i++)
		check(cells[i].h == 7 && cells[i].w >= SCOPE_MIN_W && cells[i].w <= 20,
		      "  channel %d: %d rows, %d columns", i + 1, cells[i].h, cells[i].w);

	cols = scope_grid(4, 15, 0, 20, 120, cells);
	check(cols == 1 && cells[3].y == 15 + 15 && cells[3].h == 5 && cells[3].w == 120,
	      "four in 20 rows of 120 columns stack at full width like a chart recorder's "
	      "channels, 5 rows each (%d across)",
	      cols);

	cols = scope_grid(3, Y0, 0, 7, 80, cells);
	check(cols == 3 && cells[2].x + cells[2].w == 80,
	      "three at 80x24: side by side, the last reaching the right edge (%d across)", cols);
	cols = scope_grid(3, 15, 0, 20, 120, cells);
	check(cols == 1 && cells[0].h == 6 && cells[1].h == 6 && cells[2].h == 8 &&
		  cells[2].y + cells[2].h == 35,
	      "three in 20 rows of 120 stack, the spare rows to the last (%d, %d, %d rows)",
	      cells[0].h, cells[1].h, cells[2].h);
	cols = scope_grid(3, 15, 0, 14, 200, cells);
	check(cols == 2 && cells[0].y == 15 && cells[1].y == 15 && cells[2].y == 22 &&
		  cells[2].x == 0 && cells[2].w == 200,
	      "three in 14 rows of 200: two side by side above, the third below at full width "
	      "(%d across, the third %d wide)",
	      cols, cells[2].w);

	check(scope_grid(0, Y0, 0, 7, 80, cells) == 0, "no scope: no cells");
}

/* Over many regions: cells inside, apart, rows sharing the width evenly
 * and spanning it, and every scope placed. */
static void test_invariants(void)
{
	int bad_inside = 0, bad_overlap = 0, bad_rows = 0, cases = 0;

	for (size_t n = 1; n <= 4; n++)
		for (int h = 7; h <= 60; h += 3)
			for (int w = 80; w <= 300; w += 17) {
				int cols = scope_grid(n, 5, 0, h, w, cells);

				cases++;
				for (size_t i = 0; i < n; i++) {
					bad_inside += !inside(&cells[i], 5, 0, h, w);
					for (size_t j = 0; j < i; j++)
						bad_overlap += overlap(&cells[i], &cells[j]);
				}
				/* each row: same y and h, evenly shared, spanning w */
				for (size_t first = 0; first < n; first += (size_t)cols) {
					size_t k =
					    n - first < (size_t)cols ? n - first : (size_t)cols;
					int span = 0, lo = w, hi = 0;

					for (size_t i = first; i < first + k; i++) {
						bad_rows += cells[i].y != cells[first].y ||
							    cells[i].h != cells[first].h;
						span += cells[i].w;
						lo = cells[i].w < lo ? cells[i].w : lo;
						hi = cells[i].w > hi ? cells[i].w : hi;
					}
					bad_rows += span + (int)(k - 1) * SCOPE_GAP != w ||
						    hi - lo > 1 || cells[first].x != 0;
				}
			}
	check(bad_inside == 0, "%d regions: every scope's cell lies inside the region (%d outside)",
	      cases, bad_inside);
	check(bad_overlap == 0, "no two cells overlap (%d did)", bad_overlap);
	check(bad_rows == 0,
	      "each row of scopes shares one height and the full width, evenly, one column apart "
	      "(%d rows did not)",
	      bad_rows);
}

/* The pane as the bench screen starts it on a terminal of lines rows:
 * half the rows between title and readouts, no more than the parameters
 * need, no less than the schematic's height. */
static int pane_for(const lab_ops *lab, int lines)
{
	int mid = lines - 6, h = mid / 2;

	if (h > (int)lab->nparams + 1)
		h = (int)lab->nparams + 1;
	return h < PANE_MIN_H ? PANE_MIN_H : h;
}

static void test_built_controls(void)
{
	static const struct {
		const lab_ops *lab;
		int ncols, rows;
	} benches[] = {
		{ &lab_free, 2, 7 },    /* 13 parameters */
		{ &lab_forced, 2, 10 }, /* 19 */
		{ &lab_gear, 1, 9 },    /* 9 */
	};

	for (size_t i = 0; i < sizeof benches / sizeof benches[0]; i++) {
		const lab_ops *lab = benches[i].lab;
		controls_fit f;

		controls_fit_in(&f, lab, pane_for(lab, 24), 18, 80, 0);
		check(
		    f.shown == (int)lab->nparams && f.pane_h == PANE_MIN_H &&
			f.ncols == benches[i].ncols && f.rows == benches[i].rows,
		    "%s at 80x24: all %zu parameters in %d columns of %d in the 11-row pane (%d of "
		    "%d rows)",
		    lab->id, lab->nparams, benches[i].ncols, benches[i].rows, f.rows, f.pane_h);
		check(f.width <= 80 - 80 / 3, "  leaving the schematic %d columns",
		      80 - f.width - 1);
	}
}

/* A schematic that says how wide it must be gets those columns: the
 * controls give up a column and take more rows instead. The modal bench's
 * 21 controls fit three columns of 54 at 80x24, which left its chain 23. */
static void test_art_width(void)
{
	controls_fit f;
	int w3;

	controls_fit_in(&f, &lab_modal, pane_for(&lab_modal, 24), 18, 80, 0);
	w3 = f.width;
	check(f.ncols == 3 && 80 - w3 - 3 < 38,
	      "modal at 80x24, no width asked: %d columns of controls, %d wide, leave %d", f.ncols,
	      w3, 80 - w3 - 3);
	controls_fit_in(&f, &lab_modal, pane_for(&lab_modal, 24), 18, 80, 38);
	check(f.ncols == 2 && 80 - f.width - 3 >= 38 && f.shown == (int)lab_modal.nparams &&
		  f.rows <= f.pane_h - 1,
	      "asked for 38: %d columns of %d rows, %d wide, leave %d, all %d shown", f.ncols,
	      f.rows, f.width, 80 - f.width - 3, f.shown);
	controls_fit_in(&f, &lab_modal, pane_for(&lab_modal, 24), 18, 80, 200);
	check(f.ncols == 1, "asked for more than the screen: one column (%d)", f.ncols);
}

/* 48 parameters with ten-letter names and seven-letter units. */
static char big_names[48][12];
static lab_param big_params[48];
static lab_ops big_lab = { .id = "big", .params = big_params, .nparams = 48, .nscopes = 2 };

static void test_big_controls(void)
{
	controls_fit f;
	int mid = 24 - 6;

	for (int i = 0; i < 48; i++) {
		snprintf(big_names[i], sizeof big_names[i], "parameter%d", i % 10);
		big_params[i] = (lab_param){ .name = big_names[i], .unit = "kg*m^2/", .help = "" };
	}
	controls_fit_in(&f, &big_lab, pane_for(&big_lab, 24), mid, 80, 0);
	check(f.rows <= f.pane_h - 1,
	      "48 parameters at 80x24: no column runs past the pane (%d rows in %d)", f.rows,
	      f.pane_h - 1);
	check(f.pane_h > PANE_MIN_H && f.pane_h <= mid - SCOPE_MIN_H,
	      "the pane grows (%d rows) but leaves the scopes %d rows", f.pane_h, mid - f.pane_h);
	check(f.shown < 48 && f.shown == f.ncols * f.rows - 1,
	      "%d have a row, and the last row counts the %d more", f.shown, 48 - f.shown);
	check(f.width <= 80 - 80 / 3, "the columns leave the schematic a third (%d wide)", f.width);

	controls_fit_in(&f, &big_lab, pane_for(&big_lab, 50), 50 - 6, 160, 0);
	check(f.shown == 48 && f.rows <= f.pane_h - 1,
	      "at 160x50 all 48 have a row (%d columns of %d)", f.ncols, f.rows);
}

int main(void)
{
	test_art_width();
	test_built_controls();
	test_big_controls();
	test_cases();
	test_invariants();
	return check_done();
}
