/*
 * tui/free_art.c - the free-vibration bench drawn from lab_view.art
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
#include "art.h"
#include "screen.h"

#define ROWS_PER_MM (2.0 / 25.0)
#define SHAKE_MM 0.5 /* smaller vibrations look still */
#define ART_H 11     /* rows the drawing needs */
#define ART_MAX_W 120
#define DRUM_W 6
#define HOLD_S 0.4   /* the eye's persistence for the blur's width */
#define HOLD_MAX 64  /* frames of it kept */

/* A cell: an ASCII character or 128 + a glyph, and an element. */
typedef unsigned short cell;
#define CELL(el, code) ((cell)(((unsigned)(el) << 8) | (unsigned)(code)))
#define GLYPH(g) (128 + (g))
#define BLANK CELL(EL_NORMAL, ' ')

typedef struct free_pic {
	int y, x, h, w;
	int oy, ox, dw; /* the drawing's origin and width in the region */
	int valid;
	cell now[ART_H][ART_MAX_W], shown[ART_H][ART_MAX_W];
	/* The lab's swing sags between the peaks it is refreshed by; sampled
	 * at the frame rate that would make the blur pulse. The screen keeps
	 * the largest of the last HOLD_S of frames instead. */
	double held[HOLD_MAX];
	int nheld, next;
} free_pic;

static double hold_swing(free_pic *a, double swing, int fps)
{
	int n = (int)(fps * HOLD_S + 0.5);
	double m = swing;

	if (n < 1)
		n = 1;
	if (n > HOLD_MAX)
		n = HOLD_MAX;
	a->held[a->next] = swing;
	a->next = (a->next + 1) % n;
	if (a->nheld < n)
		a->nheld++;
	for (int i = 0; i < a->nheld && i < n; i++)
		if (a->held[i] > m)
			m = a->held[i];
	return m;
}

static void put(free_pic *a, int r, int c, enum screen_el el, int code)
{
	if (r >= 0 && r < ART_H && c >= 0 && c < a->dw)
		a->now[r][c] = CELL(el, code);
}

static void text(free_pic *a, int r, int c, enum screen_el el, const char *s)
{
	for (; *s; s++, c++)
		put(a, r, c, el, (unsigned char)*s & 0x7f);
}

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
		put(a, 0, c, EL_FRAME, GLYPH(GL_HATCH));
	/* the pivot and its support */
	put(a, g->rest, g->xp, EL_FRAME, 'o');
	put(a, g->rest + 1, g->xp - 1, EL_FRAME, '/');
	put(a, g->rest + 1, g->xp, EL_FRAME, '_');
	put(a, g->rest + 1, g->xp + 1, EL_FRAME, '\\');
	for (int c = g->xp - 2; c <= g->xp + 2; c++)
		put(a, g->rest + 2, c, EL_FRAME, GLYPH(GL_HATCH));
}

static void draw_spring(free_pic *a, const bar_geom *g, double af)
{
	int xa = g->xp + (int)lround(af * (g->xt - g->xp)), bottom = row_at(g, xa);

	for (int r = 1; r < bottom; r++)
		put(a, r, xa, EL_SPRING, GLYPH(r % 2 ? GL_COIL_A : GL_COIL_B));
}

static void draw_bar(free_pic *a, const bar_geom *g, int burning)
{
	for (int c = g->xp + 1; c <= g->xt + 1; c++) {
		double f = frac_at(g, c > g->xt ? g->xt : c);
		int r = row_at(g, c), code = GLYPH(GL_BAR);

		if (g->blur) {
			int n = (int)floor(g->swing_mm * f * ROWS_PER_MM + 0.5);

			for (int k = 1; k <= n; k++) {
				put(a, r - k, c, EL_NORMAL, GLYPH(GL_BLUR));
				put(a, r + k, c, EL_NORMAL, GLYPH(GL_BLUR));
			}
			if (g->swing_mm * f >= SHAKE_MM)
				code = GLYPH(GL_SHAKE);
		}
		if (c > g->xt)
			put(a, r, c, burning ? EL_PEN : EL_NORMAL, burning ? '*' : '>');
		else
			put(a, r, c, EL_NORMAL, code);
	}
}

/* Bigger masses are drawn bigger. */
static void draw_mass(free_pic *a, const bar_geom *g, double bf, double m)
{
	int xb = g->xp + (int)lround(bf * (g->xt - g->xp)), r = row_at(g, xb);

	if (m <= 0)
		return;
	if (m < 0.35) {
		text(a, r, xb - 1, EL_MASS, "[M]");
	} else {
		text(a, r, xb - 2, EL_MASS, "[ M ]");
		if (m >= 0.75)
			text(a, r + 1, xb - 2, EL_MASS, "[___]");
	}
}

/* The drum, and a seam on its rim that crosses the front as it turns. */
static void draw_drum(free_pic *a, const bar_geom *g, double pos_mm)
{
	int top = g->rest - 3, bot = g->rest + 3, x = g->xd;
	double th = 2 * M_PI * pos_mm / FREE_PAPER_MM;

	put(a, top, x, EL_FRAME, GLYPH(GL_TL));
	put(a, top, x + DRUM_W - 1, EL_FRAME, GLYPH(GL_TR));
	put(a, bot, x, EL_FRAME, GLYPH(GL_BL));
	put(a, bot, x + DRUM_W - 1, EL_FRAME, GLYPH(GL_BR));
	for (int c = x + 1; c < x + DRUM_W - 1; c++) {
		put(a, top, c, EL_FRAME, GLYPH(GL_HLINE));
		put(a, bot, c, EL_FRAME, GLYPH(GL_HLINE));
	}
	for (int r = top + 1; r < bot; r++) {
		put(a, r, x, EL_FRAME, GLYPH(GL_VLINE));
		put(a, r, x + DRUM_W - 1, EL_FRAME, GLYPH(GL_VLINE));
	}
	if (cos(th) >= 0) {
		int c = x + 1 + (int)lround((1 - sin(th)) / 2 * (DRUM_W - 3));

		put(a, top, c, EL_NORMAL, 'o');
	}
	text(a, bot + 1, x + 1, EL_NORMAL, "drum");
}

static void draw_hanger(free_pic *a, double load, double ext)
{
	char buf[32];
	int coils = ext >= 5 ? 2 : 1, r = 7;

	if (load <= 0)
		return;
	for (int c = 5; c <= 9; c++)
		put(a, r, c, EL_FRAME, GLYPH(GL_HATCH));
	for (int k = 0; k < coils; k++)
		put(a, r + 1 + k, 7, EL_SPRING, GLYPH(k % 2 ? GL_COIL_B : GL_COIL_A));
	snprintf(buf, sizeof buf, "[%.1fkg]", load);
	text(a, r + 1 + coils, 7 - (int)strlen(buf) / 2, EL_MASS, buf);
	text(a, r + 1, 12, EL_NORMAL, "spring test");
	snprintf(buf, sizeof buf, "scale %.1f mm", ext);
	text(a, r + 2, 12, EL_NORMAL, buf);
}

static void compose(free_pic *a, const lab_view *v, const art_clock *clk)
{
	const double *art = v->art;
	bar_geom g;

	for (int r = 0; r < ART_H; r++)
		for (int c = 0; c < a->dw; c++)
			a->now[r][c] = BLANK;
	g.rest = 4;
	g.xp = 2;
	g.xd = a->dw - DRUM_W - 1;
	g.xt = g.xd - 2;
	g.blur = !clk->paused && art[FREE_ART_FREQ] * clk->scale > clk->fps / 4.0;
	g.tip_rows = art[FREE_ART_TIP] * ROWS_PER_MM;
	g.swing_mm = hold_swing(a, art[FREE_ART_SWING], clk->fps);
	draw_frame(a, &g);
	draw_drum(a, &g, art[FREE_ART_DRUM_POS]);
	draw_spring(a, &g, art[FREE_ART_A]);
	draw_bar(a, &g, art[FREE_ART_BURNING] != 0);
	draw_mass(a, &g, art[FREE_ART_B], art[FREE_ART_M]);
	draw_hanger(a, art[FREE_ART_LOAD], art[FREE_ART_EXT]);
}

static void *art_create(void)
{
	return xcalloc(1, sizeof(free_pic));
}

static void art_destroy(void *p)
{
	free(p);
}

static void art_place(void *p, int y, int x, int h, int w)
{
	free_pic *a = p;

	a->y = y;
	a->x = x;
	a->h = h;
	a->w = w;
	a->dw = w > ART_MAX_W ? ART_MAX_W : w;
	a->ox = (w - a->dw) / 2;
	a->oy = h > ART_H ? (h - ART_H) / 2 : 0;
	a->valid = 0;
}

static void art_draw(void *p, const lab_view *v, const art_clock *clk)
{
	free_pic *a = p;
	int rows = a->h < ART_H ? a->h : ART_H;

	if (a->dw < 24 || a->h < 8)
		return;
	compose(a, v, clk);
	for (int r = 0; r < rows; r++)
		for (int c = 0; c < a->dw; c++) {
			cell k = a->now[r][c];
			unsigned code = k & 0xff;
			char ch[2] = { (char)code, '\0' };

			if (a->valid && k == a->shown[r][c])
				continue;
			attrset(screen_attr((enum screen_el)(k >> 8)));
			mvaddstr(a->y + a->oy + r, a->x + a->ox + c,
				 code >= 128 ? screen_glyph((enum screen_glyph)(code - 128)) : ch);
			a->shown[r][c] = k;
		}
	attrset(A_NORMAL);
	a->valid = 1;
}

const tui_art_ops free_art_ops = {
	.lab_id = "free",
	.create = art_create,
	.destroy = art_destroy,
	.place = art_place,
	.draw = art_draw,
};
