/*
 * tui/free_art.c - the free-vibration bench drawn from its free_art
 * (labs/free.h): the bar pinned at the left, the spring from the frame above
 * at a, the added mass at b, the stylus at the right end against the drum
 * (whose seam shows it turning) and, while a load hangs, the spring-test
 * hanger with its scale reading.
 *
 * Motion is drawn as the eye sees it. The bar swings at 4-6 Hz; shown at a
 * rate faster than a quarter of the frame rate, single positions would
 * strobe, so the bar is drawn still with a blur band as wide as its recent
 * swing, shrinking as the motion dies away. Slowed down (or paused) it is
 * drawn where it is. Either way the tip's motion is exaggerated, 25 mm to
 * about 2 rows, or a 15 mm release would hardly move a character.
 *
 * The picture is composed into a grid of cells and only cells that differ
 * from the last frame are written.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/util.h"
#include "../labs/free.h"
#include "canvas.h"

#define ROWS_PER_MM (2.0 / 25.0)
#define SHAKE_MM 0.5 /* smaller vibrations look still */
#define DRUM_W 6

typedef struct free_pic {
	canvas cv;
	swing_hold hold; /* the swing the blur is drawn from */
} free_pic;

/* Geometry along the bar, in drawing columns. */
typedef struct bar_geom {
	int rest; /* the bar's row at rest */
	int xp, xt, xd; /* pivot, tip, drum's left wall */
	int blur;
	double tip_rows, swing_mm;
} bar_geom;

static double frac_at(const bar_geom *g, int c)
{
	return (double)(c - g->xp) / (double)(g->xt - g->xp);
}

/* The bar's row at column c. */
static int row_at(const bar_geom *g, int c)
{
	return g->blur ? g->rest : g->rest + (int)lround(g->tip_rows * frac_at(g, c));
}

static void draw_frame(free_pic *a, const bar_geom *g)
{
	for (int c = 0; c < g->xd - 1; c++)
		canvas_put(&a->cv, 0, c, EL_FRAME, GLYPH(GL_HATCH));
	/* the pivot and its support */
	canvas_put(&a->cv, g->rest, g->xp, EL_FRAME, 'o');
	canvas_put(&a->cv, g->rest + 1, g->xp - 1, EL_FRAME, '/');
	canvas_put(&a->cv, g->rest + 1, g->xp, EL_FRAME, '_');
	canvas_put(&a->cv, g->rest + 1, g->xp + 1, EL_FRAME, '\\');
	for (int c = g->xp - 2; c <= g->xp + 2; c++)
		canvas_put(&a->cv, g->rest + 2, c, EL_FRAME, GLYPH(GL_HATCH));
}

static void draw_spring(free_pic *a, const bar_geom *g, double af)
{
	int xa = g->xp + (int)lround(af * (g->xt - g->xp)), bottom = row_at(g, xa);

	for (int r = 1; r < bottom; r++)
		canvas_put(&a->cv, r, xa, EL_SPRING, GLYPH(r % 2 ? GL_COIL_A : GL_COIL_B));
}

static void draw_bar(free_pic *a, const bar_geom *g, int burning)
{
	for (int c = g->xp + 1; c <= g->xt + 1; c++) {
		double f = frac_at(g, c > g->xt ? g->xt : c);
		int r = row_at(g, c), code = GLYPH(GL_BAR);

		if (g->blur) {
			int n = (int)floor(g->swing_mm * f * ROWS_PER_MM + 0.5);

			for (int k = 1; k <= n; k++) {
				canvas_put(&a->cv, r - k, c, EL_NORMAL, GLYPH(GL_BLUR));
				canvas_put(&a->cv, r + k, c, EL_NORMAL, GLYPH(GL_BLUR));
			}
			if (g->swing_mm * f >= SHAKE_MM)
				code = GLYPH(GL_SHAKE);
		}
		if (c > g->xt)
			canvas_put(&a->cv, r, c, burning ? EL_PEN : EL_NORMAL, burning ? '*' : '>');
		else
			canvas_put(&a->cv, r, c, EL_NORMAL, code);
	}
}

/* Bigger masses are drawn bigger. */
static void draw_mass(free_pic *a, const bar_geom *g, double bf, double m)
{
	int xb = g->xp + (int)lround(bf * (g->xt - g->xp)), r = row_at(g, xb);

	if (m <= 0)
		return;
	if (m < 0.35) {
		canvas_text(&a->cv, r, xb - 1, EL_MASS, "[M]");
	} else {
		canvas_text(&a->cv, r, xb - 2, EL_MASS, "[ M ]");
		if (m >= 0.75)
			canvas_text(&a->cv, r + 1, xb - 2, EL_MASS, "[___]");
	}
}

/* The drum, and a seam on its rim that crosses the front as it turns. */
static void draw_drum(free_pic *a, const bar_geom *g, double pos_mm)
{
	int top = g->rest - 3, bot = g->rest + 3, x = g->xd;
	double th = 2 * M_PI * pos_mm / FREE_PAPER_MM;

	canvas_put(&a->cv, top, x, EL_FRAME, GLYPH(GL_TL));
	canvas_put(&a->cv, top, x + DRUM_W - 1, EL_FRAME, GLYPH(GL_TR));
	canvas_put(&a->cv, bot, x, EL_FRAME, GLYPH(GL_BL));
	canvas_put(&a->cv, bot, x + DRUM_W - 1, EL_FRAME, GLYPH(GL_BR));
	for (int c = x + 1; c < x + DRUM_W - 1; c++) {
		canvas_put(&a->cv, top, c, EL_FRAME, GLYPH(GL_HLINE));
		canvas_put(&a->cv, bot, c, EL_FRAME, GLYPH(GL_HLINE));
	}
	for (int r = top + 1; r < bot; r++) {
		canvas_put(&a->cv, r, x, EL_FRAME, GLYPH(GL_VLINE));
		canvas_put(&a->cv, r, x + DRUM_W - 1, EL_FRAME, GLYPH(GL_VLINE));
	}
	if (cos(th) >= 0) {
		int c = x + 1 + (int)lround((1 - sin(th)) / 2 * (DRUM_W - 3));

		canvas_put(&a->cv, top, c, EL_NORMAL, 'o');
	}
	canvas_text(&a->cv, bot + 1, x + 1, EL_NORMAL, "drum");
}

static void draw_hanger(free_pic *a, double load, double ext)
{
	char buf[32];
	int coils = ext >= 5 ? 2 : 1, r = 7;

	if (load <= 0)
		return;
	for (int c = 5; c <= 9; c++)
		canvas_put(&a->cv, r, c, EL_FRAME, GLYPH(GL_HATCH));
	for (int k = 0; k < coils; k++)
		canvas_put(&a->cv, r + 1 + k, 7, EL_SPRING, GLYPH(k % 2 ? GL_COIL_B : GL_COIL_A));
	snprintf(buf, sizeof buf, "[%.1fkg]", load);
	canvas_text(&a->cv, r + 1 + coils, 7 - (int)strlen(buf) / 2, EL_MASS, buf);
	canvas_text(&a->cv, r + 1, 12, EL_NORMAL, "spring test");
	snprintf(buf, sizeof buf, "scale %.1f mm", ext);
	canvas_text(&a->cv, r + 2, 12, EL_NORMAL, buf);
}

static void compose(free_pic *a, const lab_view *v, const art_clock *clk)
{
	free_art art;
	bar_geom g;

	lab_art_get(v, &art);

	canvas_clear(&a->cv);
	g.rest = 4;
	g.xp = 2;
	g.xd = a->cv.dw - DRUM_W - 1;
	g.xt = g.xd - 2;
	g.blur = art_too_fast(clk, art.freq);
	g.tip_rows = art.tip * ROWS_PER_MM;
	g.swing_mm = hold_swing(&a->hold, art.swing, clk->fps);
	draw_frame(a, &g);
	draw_drum(a, &g, art.drum_pos);
	draw_spring(a, &g, art.a);
	draw_bar(a, &g, art.burning);
	draw_mass(a, &g, art.b, art.m);
	draw_hanger(a, art.load, art.ext);
}

static void *art_create(void)
{
	return xcalloc(1, sizeof(free_pic));
}

static void art_place(void *p, int y, int x, int h, int w)
{
	free_pic *a = p;

	canvas_place(&a->cv, y, x, h, w);
}

static void art_draw(void *p, const lab_view *v, const art_clock *clk)
{
	free_pic *a = p;

	if (a->cv.dw < 24 || a->cv.h < 8)
		return;
	compose(a, v, clk);
	canvas_flush(&a->cv);
}

static const tui_art_ops free_art_ops = {
	.lab = &lab_free,
	.create = art_create,
	.destroy = free, /* the state is one allocation */
	.place = art_place,
	.draw = art_draw,
};

ART_REGISTER(free_art_ops)
