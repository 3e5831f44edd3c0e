/*
 * tui/forklift_art.c - the forklift bench drawn from its forklift_art
 * (labs/forklift.h): the truck side-on, load to the right. The body is a
 * bar on its rear and front tyres (l2 behind and l1 ahead of its centre C),
 * the mast rises from the pin B on the body's front end, above the front
 * tyre, to the height L, the tilting cylinder runs from the body up to the
 * mast at h4, rising at alpha, and the load (forks and a box) hangs at the
 * mast's tip, the box's centre l6 ahead of it. The strain gauge is the
 * mark on the mast's front face at h4.
 *
 * At 80x24 (a canvas of 33 columns), in ASCII, during a fit, the body a
 * row up and the elastic mast bent forward, 3 columns at the tip:
 *
 *   motion x 200         [######]
 *                       /--------
 *                      /
 *                     |
 *                     /
 *                    |
 *          ----------|* gauge
 *         ===========o
 *
 *         O          O
 *   fit: start 2 of 5, iteration 14
 *
 * The body's bar and the cylinder lie close: h4 is a row above the pin at
 * 2 rows a metre, so the cylinder, at alpha from the horizontal, runs back
 * along the body (as far as the body goes).
 *
 * Scale. The mast fills the rows between the box and the body whatever L
 * is, so the rows give the metres a row; the columns then fit the truck's
 * length (l2 + l1 + the box, 2 l6) into the width, but never more than
 * twice as stretched as a cell's shape (two columns to a row) would draw it
 * true, so a short truck is not drawn as a long one.
 *
 * Motion. z, phi and w[] are the truck's after a knock, metres and radians;
 * are drawn times scale (said on the canvas) at the drawing's own metres a
 * row and a column: the body's bar rises by z + x phi at each x along it
 * (x forward of C) and carries the pin, and with it the whole mast, up and
 * down; the mast's column at each row is its horizontal deflection w at
 * that height, through the points w[] (elastic) or on the straight line to
 * w[last] (rigid). w is the mast's own horizontal deflection as the bench
 * gives it, so the body's pitch adds no lean of its own. The horizontal
 * motion of the body is left out: it is the pitch times the body's small
 * height, a fraction of a column.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/util.h"
#include "../labs/forklift.h"
#include "canvas.h"

#define ART_H      CANVAS_H
#define ART_MIN_W  16
#define ROW_TEXT   0 /* the motion's scale */
#define ROW_TOP    2 /* the mast's tip at rest (the box over it) */
#define ROW_BODY   8 /* the body's bar at rest */
#define ROW_TYRE   9
#define ROW_GROUND 10  /* the ground, or the fit under way */
#define STRETCH    4.0 /* columns a row's metre at most: twice a cell's shape */
#define MAX_LIFT   2   /* rows the body's motion is drawn at most, either way */

/* What the drawing falls back on for a dimension the struct does not give
 * (zeroed before the bench fills it): the bench's defaults. */
static const forklift_art fallback = {
	.l1 = 1.15f, .l2 = 0.2f, .h4 = 0.5f, .L = 3, .l6 = 0.5f, .alpha = 0.314159f
};

/* The box's fill: a shade where there is one, not ASCII's hatch '/', which
 * reads as a leaning mast. */
enum local_glyph { LG_BOX, LG_N };
static const char *const lg_utf8[LG_N] = { [LG_BOX] = "\u2592" };
static const char *const lg_ascii[LG_N] = { [LG_BOX] = "#" };

typedef struct forklift_pic {
	canvas cv;
} forklift_pic;

/* The drawing's geometry, in cells. */
typedef struct geom {
	double rpm, cpm; /* rows and columns a metre */
	double scale;    /* the motion's exaggeration; 0 at rest */
	int xr, xb;      /* the rear tyre's column and the pin's (the front tyre's) */
	int box;         /* the box's columns */
} geom;

static float sane(float v, float fb)
{
	return isfinite(v) && v > 0 ? v : fb;
}

static int clampi(long v, int lo, int hi)
{
	return v < lo ? lo : v > hi ? hi : (int)v;
}

static void fit_geom(geom *g, const forklift_art *t, int w)
{
	double len = t->l2 + t->l1 + 2 * t->l6;
	int used;

	g->rpm = (ROW_BODY - ROW_TOP) / t->L;
	g->cpm = (w - 3) / len;
	if (g->cpm > STRETCH * g->rpm)
		g->cpm = STRETCH * g->rpm;
	g->box = (int)lround(2 * t->l6 * g->cpm);
	if (g->box < 3)
		g->box = 3;
	used = (int)lround((t->l2 + t->l1) * g->cpm) + 1 + g->box;
	g->xr = (w - used) / 2;
	if (g->xr < 1)
		g->xr = 1;
	g->xb = g->xr + (int)lround((t->l2 + t->l1) * g->cpm);
	g->scale = isfinite(t->scale) && t->scale > 0 ? t->scale : 0;
}

/* The body's bar's row at column c: at rest ROW_BODY, risen by
 * (z + x phi) scale, x the column's distance forward of C. */
static int body_row(const geom *g, const forklift_art *t, int c)
{
	double x = (c - g->xr) / g->cpm - t->l2;
	double up = (t->z + x * t->phi) * g->scale * g->rpm;

	if (!isfinite(up))
		up = 0;
	return ROW_BODY - clampi(lround(up), -MAX_LIFT, MAX_LIFT);
}

/* The mast's deflection (m, toward the load) at height h above the pin. */
static double mast_w(const forklift_art *t, double h)
{
	double k = h / t->L * (FORKLIFT_ART_PTS - 1);
	int i;

	if (!t->elastic)
		return t->w[FORKLIFT_ART_PTS - 1] * (h / t->L);
	if (k <= 0)
		return 0;
	if (k >= FORKLIFT_ART_PTS - 1)
		return t->w[FORKLIFT_ART_PTS - 1];
	i = (int)floor(k);
	return t->w[i] + (k - i) * (t->w[i + 1] - t->w[i]);
}

/* The mast's column at row r, the pin at row pr. */
static int mast_col(const geom *g, const forklift_art *t, int pr, int r)
{
	double dx = mast_w(t, (pr - r) / g->rpm) * g->scale * g->cpm;

	if (!isfinite(dx))
		dx = 0;
	return g->xb + clampi(lround(dx), -CANVAS_MAX_W, CANVAS_MAX_W);
}

static void draw_ground(forklift_pic *a)
{
	for (int c = 0; c < a->cv.dw; c++)
		canvas_put(&a->cv, ROW_GROUND, c, EL_FRAME, GLYPH(GL_HATCH));
}

/* The tyres stay on the ground; the body rides on them. */
static void draw_body(forklift_pic *a, const geom *g, const forklift_art *t)
{
	canvas_put(&a->cv, ROW_TYRE, g->xr, EL_SPRING, 'O');
	canvas_put(&a->cv, ROW_TYRE, g->xb, EL_SPRING, 'O');
	for (int c = g->xr; c < g->xb; c++)
		canvas_put(&a->cv, body_row(g, t, c), c, EL_MASS, GLYPH(GL_BAR));
	canvas_put(&a->cv, body_row(g, t, g->xb), g->xb, EL_FRAME, 'o');
}

/* The mast from the pin up to its tip, each row leaning the way it moved
 * from the row under it; the forks and the box at the tip. */
static void draw_mast(forklift_pic *a, const geom *g, const forklift_art *t, int pr)
{
	int top = pr - (ROW_BODY - ROW_TOP), below = g->xb, tip;

	for (int r = pr - 1; r >= top; r--) {
		int c = mast_col(g, t, pr, r);
		int code = c > below ? '/' : c < below ? '\\' : GLYPH(GL_VLINE);

		canvas_put(&a->cv, r, c, EL_NORMAL, code);
		below = c;
	}
	tip = below;
	for (int c = tip + 1; c <= tip + g->box; c++) {
		canvas_put(&a->cv, top, c, EL_FRAME, GLYPH(GL_HLINE));
		canvas_put(&a->cv, top - 1, c, EL_MASS, LOCAL(LG_BOX));
	}
	canvas_put(&a->cv, top - 1, tip + 1, EL_MASS, '[');
	canvas_put(&a->cv, top - 1, tip + g->box, EL_MASS, ']');
}

/* The cylinder from the mast at h4 back and down at alpha to the body
 * (ending no further back than the body does), and the gauge's mark. */
static void draw_cylinder(forklift_pic *a, const geom *g, const forklift_art *t, int pr)
{
	int rc = clampi(pr - lround(t->h4 * g->rpm), pr - (ROW_BODY - ROW_TOP) + 1, pr - 1);
	int cm = mast_col(g, t, pr, rc);
	double run = (pr - rc) / g->rpm / tan(t->alpha) * g->cpm;
	int cl = cm - 1 - clampi(lround(run), 1, CANVAS_MAX_W), rl, n;

	if (cl < g->xr + 1)
		cl = g->xr + 1;
	if (cl > cm - 1)
		cl = cm - 1;
	rl = body_row(g, t, cl) - 1;
	n = cm - 1 - cl;
	for (int c = cl; c <= cm - 1; c++) {
		int r = n ? (int)lround(rl + (double)(c - cl) / n * (rc - rl)) : rc;
		int next =
		    n && c < cm - 1 ? (int)lround(rl + (double)(c + 1 - cl) / n * (rc - rl)) : r;

		canvas_put(&a->cv, r, c, EL_SPRING, next < r ? '/' : GLYPH(GL_HLINE));
	}
	canvas_put(&a->cv, rc, cm + 1, EL_PEN, '*');
	if (cm + 3 + 5 <= a->cv.dw)
		canvas_text(&a->cv, rc, cm + 3, EL_NORMAL, "gauge");
}

/* The first of the forms that fits in w columns. */
static void text_fit(forklift_pic *a, int r, const char *const *forms, int n)
{
	for (int i = 0; i < n; i++)
		if ((int)strlen(forms[i]) <= a->cv.dw || i == n - 1) {
			canvas_text(&a->cv, r, 0, EL_NORMAL, forms[i]);
			return;
		}
}

static void draw_text(forklift_pic *a, const forklift_art *t, const geom *g)
{
	char f[3][80];
	const char *forms[3] = { f[0], f[1], f[2] };

	if (g->scale > 0) {
		snprintf(f[0], sizeof f[0], "motion x %g", g->scale);
		snprintf(f[1], sizeof f[1], "x %g", g->scale);
		text_fit(a, ROW_TEXT, forms, 2);
	}
	if (t->fitting) {
		snprintf(f[0], sizeof f[0], "fit: start %d of %d, iteration %d, S %.2e", t->start,
			 t->starts, t->iteration, t->S);
		snprintf(f[1], sizeof f[1], "fit: start %d of %d, iteration %d", t->start,
			 t->starts, t->iteration);
		snprintf(f[2], sizeof f[2], "fit %d/%d it %d", t->start, t->starts, t->iteration);
		for (int c = 0; c < a->cv.dw; c++)
			canvas_put(&a->cv, ROW_GROUND, c, EL_NORMAL, ' ');
		text_fit(a, ROW_GROUND, forms, 3);
	}
}

static void compose(forklift_pic *a, const lab_view *v)
{
	forklift_art t;
	geom g;
	int pr;

	lab_art_get(v, &t);
	t.l1 = sane(t.l1, fallback.l1);
	t.l2 = sane(t.l2, fallback.l2);
	t.h4 = sane(t.h4, fallback.h4);
	t.L = sane(t.L, fallback.L);
	t.l6 = sane(t.l6, fallback.l6);
	t.alpha = sane(t.alpha, fallback.alpha);
	if (t.alpha > 1.5f)
		t.alpha = 1.5f; /* short of upright, where the run back is 0 */
	canvas_clear(&a->cv);
	fit_geom(&g, &t, a->cv.dw);
	pr = body_row(&g, &t, g.xb);
	draw_ground(a);
	draw_body(a, &g, &t);
	draw_cylinder(a, &g, &t, pr);
	draw_mast(a, &g, &t, pr);
	draw_text(a, &t, &g);
}

static void *art_create(void)
{
	forklift_pic *a = xcalloc(1, sizeof *a);

	a->cv.local_utf8 = lg_utf8;
	a->cv.local_ascii = lg_ascii;
	return a;
}

static void art_place(void *p, int y, int x, int h, int w)
{
	forklift_pic *a = p;

	/* a column clear of the controls' rule */
	canvas_place(&a->cv, y, x, h, w - 1);
}

static void art_draw(void *p, const lab_view *v, const art_clock *clk)
{
	forklift_pic *a = p;

	(void)clk;
	if (a->cv.dw < ART_MIN_W || a->cv.h < ART_H)
		return;
	compose(a, v);
	canvas_flush(&a->cv);
}

static const tui_art_ops forklift_art_ops = {
	.lab = &lab_forklift,
	.min_w = ART_MIN_W,
	.create = art_create,
	.destroy = free, /* the state is one allocation */
	.place = art_place,
	.draw = art_draw,
};

ART_REGISTER(forklift_art_ops)
