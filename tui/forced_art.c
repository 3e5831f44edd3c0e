/*
 * tui/forced_art.c - the forced-vibration bench drawn from its forced_art
 * (labs/forced.h). Above: the bar pinned at the left, the spring from the
 * frame at a, the exciter box at dex with its out-of-balance disc (a mark
 * going round), the dashpot at dc (a cylinder whose oil shows by a level
 * mark, a fill and a letter: T tellus, V vitrea, C a custom damper, none
 * when empty) and the velocity pickup. Below: the speed-control unit's
 * display, the stroboscope's phase, and the voltmeter's face with its
 * pointer, range and stop; the display and the voltmeter are the shared
 * faces of tui/canvas.h, drawn from the bench's readouts.
 *
 * At 80x24, near resonance with Tellus in the dashpot and the strobe on:
 *
 *   ▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒
 *                  ╭───╮       ╲
 *                  │  o│       ╱░░░░
 *     o══≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈≈
 *    /_\              │~│~│    ░[P]░
 *   ▒▒▒▒▒             │░┴░│     ▒▒▒
 *                     ╰─T─╯
 *   speed control    ╭─ range 1 V ───╮
 *   [  700]rev/min   │0├┴┴┴┴┼┴┴┴┴┤ 10│
 *   strobe  74 deg   │      │      ┃ │
 *                    ╰──────o────────╯
 *
 * Bent by over-range, the pointer lies over to the stop (╱~~~~~┃) and
 * "DAMAGED: repair" takes the bottom-left corner.
 *
 * Motion is drawn as the eye sees it, as on the free bench: a disc or a bar
 * moving faster than a quarter of the frame rate would strobe, so the disc
 * is drawn as a blur and the bar still with a blur band as wide as its
 * recent swing. Slowed down (or paused) both are drawn where they are. The
 * bar's motion is exaggerated: 1 mm at the pickup is more than a row, or
 * the 2 mm of a resonance would hardly move a character. Under the
 * stroboscope's flash the disc's mark stands still at the phase.
 *
 * The pointer and the digits change a few times a second, like the
 * instruments they are; the picture is composed into a grid of cells and
 * only cells that differ from the last frame are written.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/util.h"
#include "../labs/forced.h"
#include "canvas.h"

#define ART_H       CANVAS_H /* rows the drawing needs: the canvas's */
#define ART_MIN_W   30
#define REST        3 /* the bar's row at rest */
#define INSTR       7 /* the instruments' first row */
#define ROWS_PER_MM 1.2
#define MAX_ROWS    2    /* the blur reaches this far from rest ... */
#define MOVE_ROWS   1    /* ... and the bar drawn where it is, this far */
#define SHAKE_MM    0.05 /* smaller vibrations look still */
#define SIGN_MAX    64   /* frames of the bar's signs kept */
#define METER_HZ    5.0  /* the pointer and the digits */
#define LEFT_W      16   /* the speed display's and strobe's column */
#define FACE_MAX_W  31

/* Glyphs of this drawing's own, beyond screen.h's and the faces': the
 * oils' fills and the piston. */
enum local_glyph { LG_OIL_LIGHT, LG_OIL_HEAVY, LG_PISTON, LG_N };

static const char *const lg_utf8[LG_N] = {
	[LG_OIL_LIGHT] = "\u2591",
	[LG_OIL_HEAVY] = "\u2593",
	[LG_PISTON] = "\u2534",
};
static const char *const lg_ascii[LG_N] = {
	[LG_OIL_LIGHT] = ":",
	[LG_OIL_HEAVY] = "#",
	[LG_PISTON] = "=",
};

typedef struct forced_pic {
	canvas cv;
	swing_hold hold; /* the swing the blur is drawn from */
	/* The bar's recent signs, to tell fast motion the disc does not
	 * account for (ringing on after the motor stops). */
	signed char sign[SIGN_MAX];
	int nsign, nextsign;
	int blurred;
	double blur_scale;
	/* The instruments as last sampled. */
	long frame;
	int have_meter;
	double ro[LAB_MAX_READOUTS]; /* the view's readouts */
	double phase;
	int running, damaged, strobe;
} forced_pic;

/* 1 when the bar's displacement changed sign more often in the last half
 * second than a motion the eye can follow at this frame rate would. */
static int crosses_fast(forced_pic *a, double tip, double swing, int fps)
{
	int n = fps / 2, changes = 0, last = 0;
	signed char s = tip > 0.2 * swing ? 1 : tip < -0.2 * swing ? -1 : 0;

	if (n < 4)
		n = 4;
	if (n > SIGN_MAX)
		n = SIGN_MAX;
	a->sign[a->nextsign] = s;
	a->nextsign = (a->nextsign + 1) % n;
	if (a->nsign < n)
		a->nsign++;
	for (int k = 0; k < a->nsign; k++) {
		int v = a->sign[(a->nextsign + n - a->nsign + k) % n];

		if (v && last && v != last)
			changes++;
		if (v)
			last = v;
	}
	return a->nsign >= n && changes > n / 2;
}

/* 1 when nothing is drawn at (r, c) yet. A part's own blank (EL_FRAME ' ')
 * is not BLANK: the blur does not fill the inside of a box or a cylinder. */
static int empty(const forced_pic *a, int r, int c)
{
	return r >= 0 && r < ART_H && c >= 0 && c < a->cv.dw && a->cv.now[r][c] == BLANK;
}

/* Geometry along the bar, in drawing columns. */
typedef struct bar_geom {
	int xp, xt;     /* pivot, free end */
	int blur;       /* drawn still with a blur band */
	double rows_fp; /* rows up at the pickup now */
	double swing_mm;
	double pickup; /* the pickup's place along the bar, dp / L */
} bar_geom;

static int col_at(const bar_geom *g, double f)
{
	if (f < 0)
		f = 0;
	if (f > 1)
		f = 1;
	return g->xp + (int)lround(f * (g->xt - g->xp));
}

static double frac_at(const bar_geom *g, int c)
{
	return (double)(c - g->xp) / (double)(g->xt - g->xp);
}

/* The bar's row at column c. */
static int row_at(const bar_geom *g, int c)
{
	int d;

	if (g->blur)
		return REST;
	d = (int)lround(g->rows_fp * frac_at(g, c) / g->pickup);
	if (d > MOVE_ROWS)
		d = MOVE_ROWS;
	if (d < -MOVE_ROWS)
		d = -MOVE_ROWS;
	return REST - d;
}

/* The frame overhead, in front of the exciter when the bar lifts it. */
static void draw_frame(forced_pic *a, const bar_geom *g)
{
	for (int c = 0; c <= g->xt + 1; c++)
		canvas_put(&a->cv, 0, c, EL_FRAME, GLYPH(GL_HATCH));
}

static void draw_pivot(forced_pic *a, const bar_geom *g)
{
	canvas_put(&a->cv, REST + 1, g->xp - 1, EL_FRAME, '/');
	canvas_put(&a->cv, REST + 1, g->xp, EL_FRAME, '_');
	canvas_put(&a->cv, REST + 1, g->xp + 1, EL_FRAME, '\\');
	for (int c = g->xp - 2; c <= g->xp + 2; c++)
		canvas_put(&a->cv, REST + 2, c, EL_FRAME, GLYPH(GL_HATCH));
}

static void draw_spring(forced_pic *a, const bar_geom *g, double af)
{
	int xa = col_at(g, af), bottom = row_at(g, xa);

	for (int r = 1; r < bottom; r++)
		canvas_put(&a->cv, r, xa, EL_SPRING, GLYPH(r % 2 ? GL_COIL_A : GL_COIL_B));
}

/* The cylinder stands on the floor; the rod comes down from the bar to the
 * piston. Oil shows as a level mark over the piston, a fill beside it
 * (light for tellus, heavy for vitrea) and a letter on the base. */
static void draw_dashpot(forced_pic *a, const bar_geom *g, double cf, int oil)
{
	int xc = col_at(g, cf), top = row_at(g, xc) + 1;
	int piston = top + 1 > REST + 2 ? REST + 2 : top + 1 < REST + 1 ? REST + 1 : top + 1;
	int fill = oil == FORCED_OIL_TELLUS   ? LOCAL(LG_OIL_LIGHT)
		   : oil == FORCED_OIL_VITREA ? LOCAL(LG_OIL_HEAVY)
					      : 0;
	const char *letter = oil == FORCED_OIL_TELLUS   ? "T"
			     : oil == FORCED_OIL_VITREA ? "V"
			     : oil == FORCED_OIL_CUSTOM        ? "C"
							: NULL;

	for (int r = REST + 1; r <= REST + 2; r++) {
		canvas_put(&a->cv, r, xc - 2, EL_FRAME, GLYPH(GL_VLINE));
		canvas_put(&a->cv, r, xc + 2, EL_FRAME, GLYPH(GL_VLINE));
		for (int c = xc - 1; c <= xc + 1; c++)
			canvas_put(&a->cv, r, c, EL_FRAME, ' ');
	}
	if (fill) {
		canvas_put(&a->cv, REST + 1, xc - 1, EL_NORMAL, '~');
		canvas_put(&a->cv, REST + 1, xc + 1, EL_NORMAL, '~');
		canvas_put(&a->cv, REST + 2, xc - 1, EL_NORMAL, fill);
		canvas_put(&a->cv, REST + 2, xc + 1, EL_NORMAL, fill);
	}
	for (int r = top; r < piston; r++)
		canvas_put(&a->cv, r, xc, EL_NORMAL, GLYPH(GL_VLINE));
	canvas_put(&a->cv, piston, xc, EL_NORMAL, LOCAL(LG_PISTON));
	canvas_put(&a->cv, REST + 3, xc - 2, EL_FRAME, GLYPH(GL_BL));
	canvas_put(&a->cv, REST + 3, xc + 2, EL_FRAME, GLYPH(GL_BR));
	for (int c = xc - 1; c <= xc + 1; c++)
		canvas_put(&a->cv, REST + 3, c, EL_FRAME, GLYPH(GL_HLINE));
	if (letter)
		canvas_text(&a->cv, REST + 3, xc, EL_MASS, letter);
}

static void draw_pickup(forced_pic *a, const bar_geom *g)
{
	int xq = col_at(g, g->pickup);

	canvas_text(&a->cv, REST + 1, xq - 1, EL_FRAME, "[P]");
	for (int c = xq - 1; c <= xq + 1; c++)
		canvas_put(&a->cv, REST + 2, c, EL_FRAME, GLYPH(GL_HATCH));
}

/* The exciter rides on the bar: a box whose floor is the bar, and in it
 * the disc's mark at one of eight places round the axle. */
static void draw_exciter(forced_pic *a, const bar_geom *g, double ef, double th, int blur)
{
	int xe = col_at(g, ef), r = row_at(g, xe), box = r - 2;

	canvas_put(&a->cv, box, xe - 2, EL_MASS, GLYPH(GL_TL));
	canvas_put(&a->cv, box, xe + 2, EL_MASS, GLYPH(GL_TR));
	for (int c = xe - 1; c <= xe + 1; c++) {
		canvas_put(&a->cv, box, c, EL_MASS, GLYPH(GL_HLINE));
		if (blur)
			canvas_put(&a->cv, box + 1, c, EL_NORMAL, GLYPH(GL_BLUR));
		else
			canvas_put(&a->cv, box + 1, c, EL_FRAME, ' ');
	}
	canvas_put(&a->cv, box + 1, xe - 2, EL_MASS, GLYPH(GL_VLINE));
	canvas_put(&a->cv, box + 1, xe + 2, EL_MASS, GLYPH(GL_VLINE));
	if (!blur) {
		/* Up is the top of the disc; it turns clockwise as th grows. */
		int k = (int)lround(th / (M_PI / 4));
		static const int dc[8] = { 0, 1, 1, 1, 0, -1, -1, -1 };
		static const char mk[8] = { '\'', '\'', 'o', '.', '.', '.', 'o', '\'' };

		k = ((k % 8) + 8) % 8;
		canvas_put(&a->cv, box + 1, xe + dc[k], EL_NORMAL, mk[k]);
	}
}

/* The bar; when blurred, a band as wide as its swing in what is empty. */
static void draw_bar(forced_pic *a, const bar_geom *g)
{
	canvas_put(&a->cv, REST, g->xp, EL_FRAME, 'o');
	for (int c = g->xp + 1; c <= g->xt; c++) {
		double f = frac_at(g, c) / g->pickup, mm = g->swing_mm * f;
		int r = row_at(g, c), code = GLYPH(GL_BAR);

		if (g->blur) {
			int n = (int)floor(mm * ROWS_PER_MM + 0.5);

			if (n > MAX_ROWS)
				n = MAX_ROWS;
			for (int k = 1; k <= n; k++) {
				if (empty(a, r - k, c))
					canvas_put(&a->cv, r - k, c, EL_NORMAL, GLYPH(GL_BLUR));
				if (empty(a, r + k, c))
					canvas_put(&a->cv, r + k, c, EL_NORMAL, GLYPH(GL_BLUR));
			}
			if (mm >= SHAKE_MM)
				code = GLYPH(GL_SHAKE);
		}
		canvas_put(&a->cv, r, c, EL_NORMAL, code);
	}
}

/* The speed-control unit's display (OFF with the motor off), the
 * stroboscope, and the warning. */
static void draw_left(forced_pic *a)
{
	char buf[32];

	canvas_face(&a->cv, INSTR, 0, LEFT_W, 0, &lab_forced.readouts[FORCED_RO_SPEED],
		    a->running ? a->ro[FORCED_RO_SPEED] : NAN, 0);
	if (a->strobe) {
		/* no flashes while the disc stands still */
		if (a->running)
			snprintf(buf, sizeof buf, "strobe %3.0f deg", a->phase);
		else
			snprintf(buf, sizeof buf, "strobe   - deg");
		canvas_text(&a->cv, INSTR + 2, 0, EL_NORMAL, buf);
	}
	if (a->damaged)
		canvas_text(&a->cv, INSTR + 3, 0, EL_ERROR, "DAMAGED: repair");
}

/* The voltmeter, at the right, on the range it is switched to. */
static void draw_meter(forced_pic *a)
{
	const lab_readout *ro = &lab_forced.readouts[FORCED_RO_METER];
	int w = a->cv.dw - LEFT_W, mw;

	mw = canvas_face_width(ro, w < FACE_MAX_W ? w : FACE_MAX_W);
	canvas_face(&a->cv, INSTR, a->cv.dw - mw, mw, 0, ro, a->ro[FORCED_RO_METER],
		    a->ro[FORCED_RO_RANGE]);
}

/* Takes the instruments' readings a few times a second. */
static void sample_meter(forced_pic *a, const lab_view *v, const forced_art *art, int fps)
{
	long every = lround(fps / METER_HZ);

	if (every < 1)
		every = 1;
	if (a->have_meter && a->frame % every != 0)
		return;
	memcpy(a->ro, v->readouts, sizeof a->ro);
	a->phase = art->phase;
	a->running = art->running;
	a->damaged = art->damaged;
	a->strobe = art->strobe;
	a->have_meter = 1;
}

/* 1 when the bar is to be drawn as a blur: its motion (at the disc's
 * frequency, or at its own when it rings on after the motor stops) is too
 * fast for single positions. */
static int bar_blurred(forced_pic *a, const forced_art *art, const art_clock *clk, double swing)
{
	int fast;

	if (clk->paused) {
		a->blurred = 0;
		return 0;
	}
	fast = art_too_fast(clk, art->freq) ||
	       crosses_fast(a, art->tip, swing, clk->fps);
	if (!fast && a->blurred && !art->running && clk->scale >= a->blur_scale &&
	    swing >= SHAKE_MM)
		fast = 1;
	if (fast && !a->blurred)
		a->blur_scale = clk->scale;
	a->blurred = fast;
	return fast;
}

static void compose(forced_pic *a, const lab_view *v, const art_clock *clk)
{
	forced_art fa;
	const forced_art *art = &fa;
	int disc_blur, strobe_still;
	double th;
	bar_geom g;

	lab_art_get(v, &fa);
	canvas_clear(&a->cv);
	sample_meter(a, v, art, clk->fps);
	g.xp = 2;
	g.xt = a->cv.dw - 3;
	g.swing_mm = hold_swing(&a->hold, art->swing, clk->fps);
	g.blur = bar_blurred(a, art, clk, g.swing_mm);
	g.rows_fp = art->tip * ROWS_PER_MM;
	g.pickup = art->dp > 0.05 ? art->dp : 0.05;
	disc_blur = art_too_fast(clk, art->freq);
	/* Under the flash the mark is seen where it is at the flash, each
	 * time: still, at the phase. */
	strobe_still = disc_blur && art->strobe;
	th = strobe_still ? art->phase * M_PI / 180 : art->disc;

	draw_pivot(a, &g);
	draw_spring(a, &g, art->a);
	draw_dashpot(a, &g, art->dc, art->oil);
	draw_pickup(a, &g);
	draw_exciter(a, &g, art->dex, th, disc_blur && !strobe_still);
	draw_frame(a, &g);
	draw_bar(a, &g);
	draw_left(a);
	draw_meter(a);
}

static void *art_create(void)
{
	forced_pic *a = xcalloc(1, sizeof *a);

	a->cv.local_utf8 = lg_utf8;
	a->cv.local_ascii = lg_ascii;
	return a;
}

static void art_place(void *p, int y, int x, int h, int w)
{
	forced_pic *a = p;

	/* a column clear of the controls' rule */
	canvas_place(&a->cv, y, x, h, w - 1);
}

static void art_draw(void *p, const lab_view *v, const art_clock *clk)
{
	forced_pic *a = p;

	if (a->cv.dw < ART_MIN_W || a->cv.h < ART_H)
		return;
	compose(a, v, clk);
	a->frame++;
	canvas_flush(&a->cv);
}

static const tui_art_ops forced_art_ops = {
	.lab = &lab_forced,
	.create = art_create,
	.destroy = free, /* the state is one allocation */
	.place = art_place,
	.draw = art_draw,
};

ART_REGISTER(forced_art_ops)
