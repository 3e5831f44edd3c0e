/* tui/layout.c - where the controls and the scopes go. See layout.h. */
#include "layout.h"

#include <string.h>

/* The columns for ncols of them, per to a column: where each starts and how
 * wide its names are. Returns the width they take. */
static int control_columns(controls_fit *f, const lab_ops *lab, int ncols, int per)
{
	int n = (int)lab->nparams, x = 0;

	for (int c = 0; c < ncols; c++) {
		int namew = 0, unitw = 0;

		for (int i = c * per; i < n && i < (c + 1) * per; i++) {
			int nw = (int)strlen(lab->params[i].name),
			    uw = (int)strlen(lab->params[i].unit);

			namew = nw > namew ? nw : namew;
			unitw = uw > unitw ? uw : unitw;
		}
		f->namew[c] = namew;
		f->colx[c] = x;
		x += namew + 1 + CTL_VALUE_W + 1 + unitw + CTL_GAP;
	}
	return ncols ? x - CTL_GAP : 0;
}

void controls_fit_in(controls_fit *f, const lab_ops *lab, int pane_h, int mid, int cols,
		     int art_w)
{
	int n = (int)lab->nparams, keep = lab->nscopes ? SCOPE_MIN_H : 0, room, per;

	memset(f, 0, sizeof *f);
	f->pane_h = pane_h;
	if (n == 0)
		return;
	/* as many columns as the height needs, fewer while they would crowd
	 * out the schematic: past two thirds of the screen, or into the
	 * columns it needs (the rule and a column clear of it take three) */
	f->ncols = (n + pane_h - 2) / (pane_h - 1);
	if (f->ncols > CTL_MAX_COLS)
		f->ncols = CTL_MAX_COLS;
	while (f->ncols > 1) {
		int w = control_columns(f, lab, f->ncols, (n + f->ncols - 1) / f->ncols);

		if (w <= cols - cols / 3 && cols - w - 3 >= art_w)
			break;
		f->ncols--;
	}
	/* too many for the pane in those columns: it grows into the scopes'
	 * room, as far as it may */
	per = (n + f->ncols - 1) / f->ncols;
	room = mid - keep > PANE_MIN_H ? mid - keep : PANE_MIN_H;
	if (per + 1 > f->pane_h)
		f->pane_h = per + 1 < room ? per + 1 : room;
	if (per > f->pane_h - 1)
		per = f->pane_h - 1;
	f->rows = per;
	f->width = control_columns(f, lab, f->ncols, per);
	f->shown = n <= f->ncols * per ? n : f->ncols * per - 1;
}

/* What a cell of ch rows and cw columns is worth to a trace. */
static long worth(int ch, int cw)
{
	int rows = ch - 1, cols = cw;

	if (rows > SCOPE_ENOUGH_ROWS)
		rows = SCOPE_ENOUGH_ROWS;
	if (cols > SCOPE_ENOUGH_COLS)
		cols = SCOPE_ENOUGH_COLS;
	return rows > 0 && cols > 0 ? (long)rows * cols : 0;
}

/* How many scopes side by side: the most worth among the layouts in which every
 * scope has its minimum, or, when none has, among all of them. */
static int best_columns(int n, int h, int w)
{
	int best = 1, fits = 0;
	long best_worth = -1;

	for (int cols = 1; cols <= n; cols++) {
		int rows = (n + cols - 1) / cols;
		int ch = rows > 0 ? h / rows : h, cw = (w - (cols - 1) * SCOPE_GAP) / cols;
		int ok = ch >= SCOPE_MIN_H && cw >= SCOPE_MIN_W;
		long v = worth(ch, cw);

		/* a layout that fits beats any that does not */
		if ((ok && !fits) || (ok == fits && v > best_worth)) {
			best = cols;
			best_worth = v;
			fits = ok;
		}
	}
	return best;
}

int scope_grid(size_t n, int y, int x, int h, int w, scope_cell *cells)
{
	int cols, rows;

	if (n == 0)
		return 0;
	cols = best_columns((int)n, h, w);
	rows = ((int)n + cols - 1) / cols;
	for (int r = 0; r < rows; r++) {
		int first = r * cols, k = (int)n - first < cols ? (int)n - first : cols;
		/* rows share the height out evenly, the spare ones to the last */
		int y0 = y + r * (h / rows), y1 = r + 1 < rows ? y0 + h / rows : y + h;

		for (int i = 0; i < k; i++) {
			scope_cell *c = &cells[first + i];
			int x0 = x + i * (w + SCOPE_GAP) / k;
			int x1 = x + (i + 1) * (w + SCOPE_GAP) / k - SCOPE_GAP;

			c->y = y0;
			c->h = y1 - y0;
			c->x = x0;
			c->w = x1 - x0;
		}
	}
	return cols;
}
