/*
 * tui/modal_art.c - the modal bench drawn from its modal_art (labs/modal.h):
 * the masses in a row on their springs, each moved sideways by its
 * displacement; the cubic spring drawn as a wave (∿, ASCII ~) beside the
 * coils of the linear one it acts with (k23, or k1 in the harmonic case)
 * and labelled knl; the supports of the supported case as coils under
 * masses 1 and 3 down to the ground, the grounded chain's walls at both
 * ends, the harmonic case's wall at mass 1; over each mass its shaker (S1,
 * S2, S3), fixed, its stinger moving with the mass, an arrow the way it
 * pushes while it drives (↔ when it drives too fast to follow, or at
 * random), and its accelerometer (▪, ASCII a) on the mass's top. Above it
 * all, the test under way (a random test's averages done of the whole, a
 * burst forcing or decaying, time left) or what the last test gave; under
 * it, the averages display (the bench's readout's face) and a legend with
 * the drawing's scale of motion.
 *
 * At 80x24, supported, with shaker 2 driven by hand:
 *
 *   idle; shaking by hand
 *    S1           S2→          S3
 *     │            │            │
 *    ╭┴▪╮ k12     ╭┴▪╮  k23    ╭┴▪╮
 *    │m1├╱╲╱╲╱╲╱╲╱┤m2├╱╲╱╲╱╲╱╲┤m3│
 *    │  │         │  ├∿∿∿∿∿∿∿∿┤  │
 *    ╰──╯         ╰──╯  knl    ╰──╯
 *     ╲         averages        ╲
 *     ╱ ks      [     0]        ╱ ks
 *   ▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒▒
 *   ╱╲ k ∿ knl ▪ accel x 0.5 mm full
 *
 * The scale of motion. The masses move whole cells: each has a room of R
 * cells either way, R from the springs' length (a spring is never drawn
 * shorter than two cells when its two masses close on each other by their
 * whole rooms), and a mass at x is drawn x / x_fs * R cells off its place
 * (rounded, and held inside its room). x_fs is the view's full scale: 1, 2
 * or 5 times a power of ten at or above the largest |x| of any mass in the
 * last ten seconds, 0.05 mm at least, so whatever the response (a burst to
 * the shaker's stroke, a hand-driven shaker at 100 N at a resonance) the
 * largest motion fills the room and no more, and a structure at rest stands
 * still. The legend says x_fs ("x 5 mm full").
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/util.h"
#include "../labs/modal.h"
#include "canvas.h"

#define ART_MIN_W 30
/* the columns it asks the controls to leave it: springs of 8 cells, each mass
 * moving 3 either way */
#define ART_WANT_W 38
#define ART_MIN_H  CANVAS_H
#define ROW_SAID   0 /* the test under way */
#define ROW_SHAKER 1
#define ROW_STING  2
#define ROW_TOP    3 /* the masses' tops, the springs' labels */
#define ROW_SPRING 4 /* the linear springs */
#define ROW_CUBIC  5 /* the cubic spring */
#define ROW_BOT    6 /* the masses' bottoms, the cubic spring's label */
#define ROW_FACE   7 /* the averages display, two rows */
#define ROW_GROUND 9
#define ROW_LEGEND 10
#define MASS_W     4
#define SPRING_MAX 16 /* cells: a longer spring reads no better */
#define ROOM_MAX   6

enum local_glyph {
	LG_TEE_L, /* a mass's side a spring leaves to the right */
	LG_TEE_R, /* ... one comes into from the left */
	LG_JOINT, /* the stinger on the mass's top */
	LG_ACCEL,
	LG_CUBIC,
	LG_PUSH, /* the shaker pushes (+x, right) */
	LG_PULL,
	LG_BOTH, /* too fast to follow, or random */
	LG_N
};

static const char *const lg_utf8[LG_N] = {
	[LG_TEE_L] = "\u251c", [LG_TEE_R] = "\u2524", [LG_JOINT] = "\u2534", [LG_ACCEL] = "\u25aa",
	[LG_CUBIC] = "\u223f", [LG_PUSH] = "\u2192",  [LG_PULL] = "\u2190",  [LG_BOTH] = "\u2194",
};
static const char *const lg_ascii[LG_N] = {
	[LG_TEE_L] = "|", [LG_TEE_R] = "|", [LG_JOINT] = "+", [LG_ACCEL] = "a",
	[LG_CUBIC] = "~", [LG_PUSH] = ">",  [LG_PULL] = "<",  [LG_BOTH] = "=",
};

typedef struct modal_pic {
	canvas cv;
} modal_pic;

/* Where things go across the drawing for a case. */
typedef struct chain {
	int n, wall_l, wall_r; /* wall_l/r: the wall's column, -1 none */
	int len, room;         /* a spring's length at rest, a mass's room */
	int rest[MODAL_MAXDOF], at[MODAL_MAXDOF];
	int left, right; /* the chain's extent */
} chain;

static void lay_out(const modal_pic *a, const modal_art *art, chain *ch)
{
	int dw = a->cv.dw, n = art->n < 1 ? 1 : art->n > MODAL_MAXDOF ? MODAL_MAXDOF : art->n;
	int wl = art->kase == MODAL_GROUNDED || art->kase == MODAL_HARMONIC;
	int wr = art->kase == MODAL_GROUNDED;
	int ns = n - 1 + wl + wr, total, c;

	ch->n = n;
	/* the longest springs that leave an end with no wall the room its
	 * mass moves into (and the support's label, ks, beside mass 3's) */
	for (ch->len = SPRING_MAX; ch->len > 2; ch->len--) {
		int room = (ch->len - 2) / 2 > ROOM_MAX ? ROOM_MAX : (ch->len - 2) / 2;
		int margin = (wl ? 0 : room) + (wr ? 0 : room + 3);

		if (n * MASS_W + ns * ch->len + wl + wr + margin <= dw)
			break;
	}
	ch->room = (ch->len - 2) / 2;
	ch->room = ch->room < 0 ? 0 : ch->room > ROOM_MAX ? ROOM_MAX : ch->room;
	total = n * MASS_W + ns * ch->len + wl + wr;
	c = (dw - total) / 2;
	if (!wl && c < ch->room)
		c = ch->room;
	ch->left = c;
	ch->right = c + total - 1;
	ch->wall_l = wl ? c++ : -1;
	for (int i = 0; i < n; i++) {
		double s = art->x_fs > 0 ? art->x[i] / art->x_fs * ch->room : 0;
		long k = isfinite(s) ? lround(s) : 0;

		if (i > 0 || wl)
			c += ch->len;
		ch->rest[i] = c;
		k = k > ch->room ? ch->room : k < -ch->room ? -ch->room : k;
		ch->at[i] = c + (int)k;
		c += MASS_W;
	}
	ch->wall_r = wr ? c + ch->len : -1;
}

/* A spring on row r from column c0 to c1 inclusive: coils, or the cubic
 * spring's wave. */
static void spring(modal_pic *a, int r, int c0, int c1, int cubic)
{
	for (int c = c0; c <= c1; c++)
		canvas_put(&a->cv, r, c, EL_SPRING,
			   cubic ? LOCAL(LG_CUBIC) : GLYPH((c - c0) % 2 ? GL_COIL_A : GL_COIL_B));
}

static void mass(modal_pic *a, int i, int c, int tee_l, int tee_r, int cubic_l, int cubic_r)
{
	char name[16];

	snprintf(name, sizeof name, "m%d", i + 1);
	canvas_put(&a->cv, ROW_TOP, c, EL_MASS, GLYPH(GL_TL));
	canvas_put(&a->cv, ROW_TOP, c + 1, EL_MASS, LOCAL(LG_JOINT));
	canvas_put(&a->cv, ROW_TOP, c + 2, EL_VALUE, LOCAL(LG_ACCEL));
	canvas_put(&a->cv, ROW_TOP, c + 3, EL_MASS, GLYPH(GL_TR));
	canvas_put(&a->cv, ROW_BOT, c, EL_MASS, GLYPH(GL_BL));
	canvas_put(&a->cv, ROW_BOT, c + 1, EL_MASS, GLYPH(GL_HLINE));
	canvas_put(&a->cv, ROW_BOT, c + 2, EL_MASS, GLYPH(GL_HLINE));
	canvas_put(&a->cv, ROW_BOT, c + 3, EL_MASS, GLYPH(GL_BR));
	for (int r = ROW_SPRING; r <= ROW_CUBIC; r++) {
		int l = r == ROW_SPRING ? tee_l : cubic_l, rt = r == ROW_SPRING ? tee_r : cubic_r;

		canvas_put(&a->cv, r, c, EL_MASS, l ? LOCAL(LG_TEE_R) : GLYPH(GL_VLINE));
		canvas_put(&a->cv, r, c + 3, EL_MASS, rt ? LOCAL(LG_TEE_L) : GLYPH(GL_VLINE));
	}
	canvas_text(&a->cv, ROW_SPRING, c + 1, EL_MASS, name);
}

static void wall(modal_pic *a, int c)
{
	for (int r = ROW_TOP; r <= ROW_BOT; r++)
		canvas_put(&a->cv, r, c, EL_FRAME, GLYPH(GL_HATCH));
}

/* A label centred over (or under) the gap c0 .. c1, when it fits. */
static void label(modal_pic *a, int r, int c0, int c1, const char *s)
{
	int w = (int)strlen(s), room = c1 - c0 + 1;

	if (w <= room)
		canvas_text(&a->cv, r, c0 + (room - w) / 2, EL_NORMAL, s);
}

/* The masses, the springs between them, and the walls. The cubic spring
 * acts beside k23 (between masses 2 and 3), or beside k1 (wall to mass 1)
 * in the harmonic case. */
static void draw_chain(modal_pic *a, const modal_art *art, const chain *ch)
{
	static const char *const names[2][4] = { { "k12", "k23", "", "" }, { "k1", "k2", "", "" } };
	int harm = art->kase == MODAL_HARMONIC;
	int cub_a = harm ? -1 : 1; /* the cubic spring: from mass cub_a (-1 the wall) */

	if (ch->wall_l >= 0)
		wall(a, ch->wall_l);
	if (ch->wall_r >= 0)
		wall(a, ch->wall_r);
	for (int i = 0; i <= ch->n; i++) {
		/* the spring from what is left of mass i to it (i == n: to the
		 * right wall) */
		int from = i == 0 ? ch->wall_l : ch->at[i - 1] + MASS_W - 1;
		int to = i == ch->n ? ch->wall_r : ch->at[i];
		int cubic = i - 1 == cub_a;
		const char *name;

		if (from < 0 || to < 0 || (i == 0 && ch->wall_l < 0))
			continue;
		if (art->kase == MODAL_GROUNDED)
			name = i == 0 || i == 1 ? "k12" : "k23";
		else
			name = names[harm][(i - (ch->wall_l >= 0 ? 0 : 1)) & 3];
		spring(a, ROW_SPRING, from + 1, to - 1, 0);
		label(a, ROW_TOP, from + 1, to - 1, name);
		if (cubic) {
			spring(a, ROW_CUBIC, from + 1, to - 1, 1);
			label(a, ROW_BOT, from + 1, to - 1, "knl");
		}
	}
	for (int i = 0; i < ch->n; i++) {
		int tee_l = i > 0 || ch->wall_l >= 0, tee_r = i < ch->n - 1 || ch->wall_r >= 0;

		mass(a, i, ch->at[i], tee_l, tee_r, i - 1 == cub_a, i == cub_a);
	}
}

/* The supported case's two soft supports, under masses 1 and 3, from the
 * mass to the ground. */
static void draw_supports(modal_pic *a, const chain *ch)
{
	int idx[2] = { 0, ch->n - 1 };

	for (int c = ch->left; c <= ch->right; c++)
		canvas_put(&a->cv, ROW_GROUND, c, EL_FRAME, GLYPH(GL_HATCH));
	for (int k = 0; k < 2; k++) {
		int c = ch->at[idx[k]] + 1;

		canvas_put(&a->cv, ROW_FACE, c, EL_SPRING, GLYPH(GL_COIL_A));
		canvas_put(&a->cv, ROW_FACE + 1, c, EL_SPRING, GLYPH(GL_COIL_B));
		canvas_text(&a->cv, ROW_FACE + 1, c + 2, EL_NORMAL, "ks");
	}
}

/* Each shaker, fixed over its mass's place, with its stinger down to the
 * mass where it is now; driving, an arrow the way it pushes. */
static void draw_shakers(modal_pic *a, const modal_art *art, const chain *ch, const art_clock *clk)
{
	for (int i = 0; i < ch->n; i++) {
		char name[16];
		int c = ch->rest[i], g;

		snprintf(name, sizeof name, "S%d", i + 1);
		canvas_text(&a->cv, ROW_SHAKER, c, art->driven[i] ? EL_VALUE : EL_DIM, name);
		canvas_put(&a->cv, ROW_STING, ch->at[i] + 1, EL_FRAME, GLYPH(GL_VLINE));
		if (!art->driven[i])
			continue;
		if (art->hz[i] <= 0 || art_too_fast(clk, art->hz[i]))
			g = LG_BOTH;
		else
			g = art->f[i] >= 0 ? LG_PUSH : LG_PULL;
		canvas_put(&a->cv, ROW_SHAKER, c + 2, EL_VALUE, LOCAL(g));
	}
}

/* The first row: the test under way, or what the last one gave. */
static void draw_said(modal_pic *a, const modal_art *art)
{
	char buf[64];
	int any = 0;

	for (int i = 0; i < art->n && i < MODAL_MAXDOF; i++)
		any |= art->driven[i];
	switch (art->task) {
	case 1:
		snprintf(buf, sizeof buf, "random: average %d/%d, %.0f s left", art->avg_done,
			 art->avg_total, art->left_s);
		break;
	case 2:
		snprintf(buf, sizeof buf, "stepped sine: %.0f%%, %.0f s left", 100 * art->done,
			 art->left_s);
		break;
	case 3:
		snprintf(buf, sizeof buf, "burst %d: forcing, %.0f s left", art->mode, art->left_s);
		break;
	case 4:
		snprintf(buf, sizeof buf, "burst %d: decaying", art->mode);
		break;
	case 5:
		snprintf(buf, sizeof buf, "validate: %.0f s left", art->left_s);
		break;
	default:
		if (art->modes_found > 0)
			snprintf(buf, sizeof buf, "%d modes found, coherence %.3f",
				 art->modes_found, art->coh_min);
		else
			snprintf(buf, sizeof buf, any ? "shaking by hand" : "no test yet");
		break;
	}
	if ((int)strlen(buf) > a->cv.dw)
		buf[a->cv.dw] = 0;
	canvas_text(&a->cv, ROW_SAID, 0, EL_NORMAL, buf);
	if (art->clipped && (int)strlen(buf) + 8 <= a->cv.dw)
		canvas_text(&a->cv, ROW_SAID, (int)strlen(buf) + 1, EL_ERROR, "CLIPPED");
}

/* The legend: what each kind of spring and mark is, and the scale. */
static void draw_legend(modal_pic *a, const modal_art *art)
{
	char buf[32];
	int c = 0;

	canvas_put(&a->cv, ROW_LEGEND, c++, EL_SPRING, GLYPH(GL_COIL_B));
	canvas_put(&a->cv, ROW_LEGEND, c++, EL_SPRING, GLYPH(GL_COIL_A));
	canvas_text(&a->cv, ROW_LEGEND, c + 1, EL_NORMAL, "k");
	c += 3;
	canvas_put(&a->cv, ROW_LEGEND, c++, EL_SPRING, LOCAL(LG_CUBIC));
	canvas_text(&a->cv, ROW_LEGEND, c + 1, EL_NORMAL, "knl");
	c += 5;
	canvas_put(&a->cv, ROW_LEGEND, c++, EL_VALUE, LOCAL(LG_ACCEL));
	canvas_text(&a->cv, ROW_LEGEND, c + 1, EL_NORMAL, "accel");
	c += 7;
	/* the scale in words: the plus-minus sign is two cells in ASCII */
	snprintf(buf, sizeof buf, "x %.3g mm full", 1e3 * art->x_fs);
	if (c + (int)strlen(buf) <= a->cv.dw)
		canvas_text(&a->cv, ROW_LEGEND, c, EL_NORMAL, buf);
}

static void compose(modal_pic *a, const lab_view *v, const art_clock *clk)
{
	const lab_readout *ro = &lab_modal.readouts[MODAL_RO_AVG];
	modal_art art;
	chain ch;
	int fw, mid;

	lab_art_get(v, &art);
	canvas_clear(&a->cv);
	lay_out(a, &art, &ch);
	draw_said(a, &art);
	draw_shakers(a, &art, &ch, clk);
	draw_chain(a, &art, &ch);
	if (art.kase == MODAL_SUPPORTED)
		draw_supports(a, &ch);
	/* the averages display, under the middle of the chain */
	fw = canvas_face_width(ro, a->cv.dw);
	mid = (ch.left + ch.right + 1) / 2 - fw / 2;
	canvas_face(&a->cv, ROW_FACE, mid < 0 ? 0 : mid, fw, 0, ro, v->readouts[MODAL_RO_AVG], 0);
	draw_legend(a, &art);
}

static void *art_create(void)
{
	modal_pic *a = xcalloc(1, sizeof *a);

	a->cv.local_utf8 = lg_utf8;
	a->cv.local_ascii = lg_ascii;
	return a;
}

static void art_place(void *p, int y, int x, int h, int w)
{
	modal_pic *a = p;

	/* a column clear of the controls' rule */
	canvas_place(&a->cv, y, x, h, w - 1);
}

static void art_draw(void *p, const lab_view *v, const art_clock *clk)
{
	modal_pic *a = p;

	if (a->cv.dw < ART_MIN_W || a->cv.h < ART_MIN_H)
		return;
	compose(a, v, clk);
	canvas_flush(&a->cv);
}

static const tui_art_ops modal_art_ops = {
	.lab = &lab_modal,
	.min_w = ART_WANT_W,
	.create = art_create,
	.destroy = free, /* the state is one allocation */
	.place = art_place,
	.draw = art_draw,
};

ART_REGISTER(modal_art_ops)
