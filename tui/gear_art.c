/*
 * tui/gear_art.c - the gear-train efficiency bench drawn from its gear_art
 * (labs/gear.h): the motor on its variac, coupling C1 (a gap when open), the
 * two gearboxes joined by the two shafts of the loop, the split coupling C2
 * with, while a torque is locked and the rig stands, the rod at its
 * protractor angle and the mass hanging from it; and the point of the rig,
 * the power going round the loop (arrows, "P = 3.70 kW") against what the
 * wattmeter on the supply reads ("W = 268 W"), with its face, the hand
 * tachometer's digits and the oil thermometer. The wattmeter and the
 * tachometer are the shared faces of tui/canvas.h, drawn from the bench's
 * readouts.
 *
 * At 80x24, 4 kg locked in, trimming for 1800 rev/min on a cold rig:
 *
 *   variac 209.8 V  trimming...
 *   ╭─────╮     ╭───╮                                ╭───╮
 *   │MOTOR├═░╡╞═┤   ├═░══>═══>═══>═══>═══>═══>═══>═══┤   │
 *   ╰──┬──╯  C1 │G1 │          P = 3.69 kW           │G2 │
 *      │        │ ^ │    C2    circulating           │ v │
 *      ^        │   ├═░══╡╞══<═══<═══<═══<═══<═══<═══┤   │
 *      │        ╰───╯    T = 19.4 N m locked         ╰───╯
 *   ╭──┴ W = 304 W ──╮                   tachometer
 *   │0├┴┴┴┴┼┴┴┴┴┤ 500│                   [ 1813]rev/min
 *   │       │     ┃  │                   oil  20.4 degC
 *   ╰──────o─────────╯
 *
 * At rest with a torque locked (3 kg at 10 deg), the rod comes off C2 at
 * its angle with the mass on a string from its end, as it hangs while the
 * student bolts up; C1 open shows as a gap between its halves ("╡ ╞"):
 *
 *      │        │   ├═'══╡╞══════════════════════════┤   │
 *      │        ╰───╯     o────      10 deg          ╰───╯
 *   ╭──┴ W =   0 W ──╮         ╲────     tachometer
 *   │0├┴┴┴┴┼┴┴┴┴┤ 500│             │     [    0]rev/min
 *   │ ╲           ┃  │             │     oil  20.0 degC
 *   ╰──────o─────────╯           [3kg]
 *
 * Motion is drawn as the eye sees it, as on the other benches: a mark on
 * each shaft turns with it (the loop's two shafts in opposite senses), and a
 * shaft turning faster than a quarter of the frame rate would strobe, so its
 * mark is drawn as a blur. Slowed down (or paused) the marks are drawn where
 * they are. The pointer and the digits change a few times a second, like the
 * instruments they are; the picture is composed into a grid of cells and
 * only cells that differ from the last frame are written.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/util.h"
#include "../labs/gear.h"
#include "canvas.h"

#define ART_H       CANVAS_H /* rows the drawing needs: the canvas's */
#define ART_MIN_W   48
#define ROW_A       2 /* the loop's top shaft, driven through C1 */
#define ROW_B       5 /* its bottom shaft, with C2 */
#define BOX_TOP     1
#define BOX_BOT     6
#define INSTR       7 /* the instruments' first row */
#define MOTOR_W     7
#define GB_W        5
#define ROD_L       9  /* the torque rod, columns */
#define RIGHT_W     17 /* the tachometer's and thermometer's column */
#define CABLE_X     3  /* the motor's supply, down to the wattmeter */
#define WATT_W      18 /* the wattmeter's face: ten 1-column divisions ... */
#define WATT_WIDE   28 /* ... or 2-column ones, in a drawing 70 wide */
#define METER_HZ    5.0
#define ARROW_EVERY 4
#define FLOW_MIN    5.0 /* W: less going round draws no arrows */

/* Glyphs of this drawing's own, beyond screen.h's and the faces'. */
enum local_glyph {
	LG_TEE_L,  /* a wall a shaft leaves to the right */
	LG_TEE_R,  /* a wall a shaft comes into from the left */
	LG_TEE_DN, /* the motor's cable leaving its case (for the wattmeter) */
	LG_FLANGE_L,
	LG_FLANGE_R,
	LG_N
};

static const char *const lg_utf8[LG_N] = {
	[LG_TEE_L] = "\u251c",    [LG_TEE_R] = "\u2524",    [LG_TEE_DN] = "\u252c",
	[LG_FLANGE_L] = "\u2561", [LG_FLANGE_R] = "\u255e",
};
static const char *const lg_ascii[LG_N] = {
	[LG_TEE_L] = "|",    [LG_TEE_R] = "|",    [LG_TEE_DN] = "+",
	[LG_FLANGE_L] = "]", [LG_FLANGE_R] = "[",
};

typedef struct gear_pic {
	canvas cv;
	double loop_th; /* the loop's angle, kept while C1 is open */
	/* The instruments as last sampled. */
	long frame;
	int have_meter;
	double ro[LAB_MAX_READOUTS]; /* the view's readouts */
	double rpm, power, variac, oil, torque;
	int running, coupled, fuse, trimming;
} gear_pic;

/* Geometry, in drawing columns. */
typedef struct gear_geom {
	int gx1, gx2; /* the gearboxes' left walls */
	int c2;       /* C2's left flange */
	int mw;       /* the wattmeter's width */
	int rx;       /* the right-hand instruments */
} gear_geom;

static void frame_box(gear_pic *a, int top, int left, int bot, int right, enum screen_el el)
{
	canvas_put(&a->cv, top, left, el, GLYPH(GL_TL));
	canvas_put(&a->cv, top, right, el, GLYPH(GL_TR));
	canvas_put(&a->cv, bot, left, el, GLYPH(GL_BL));
	canvas_put(&a->cv, bot, right, el, GLYPH(GL_BR));
	for (int c = left + 1; c < right; c++) {
		canvas_put(&a->cv, top, c, el, GLYPH(GL_HLINE));
		canvas_put(&a->cv, bot, c, el, GLYPH(GL_HLINE));
	}
	for (int r = top + 1; r < bot; r++) {
		canvas_put(&a->cv, r, left, el, GLYPH(GL_VLINE));
		canvas_put(&a->cv, r, right, el, GLYPH(GL_VLINE));
	}
}

/* A mark on a shaft seen from the side, at angle th (0: on top, turning
 * towards the viewer): on top, in front, underneath, or out of sight
 * behind. Blurred, the shaft shimmers where it passes. */
static void shaft_mark(gear_pic *a, int r, int c, double th, int blur)
{
	static const char mk[8] = { '\'', '\'', 'o', '.', '.', 0, 0, 0 };
	int k = (int)lround(th / (M_PI / 4));

	if (blur) {
		canvas_put(&a->cv, r, c, EL_NORMAL, GLYPH(GL_BLUR));
		return;
	}
	k = ((k % 8) + 8) % 8;
	if (mk[k])
		canvas_put(&a->cv, r, c, EL_NORMAL, mk[k]);
}

static void shaft(gear_pic *a, int r, int c0, int c1)
{
	for (int c = c0; c <= c1; c++)
		canvas_put(&a->cv, r, c, EL_FRAME, GLYPH(GL_BAR));
}

static void gearbox(gear_pic *a, int x, const char *name, char arrow)
{
	frame_box(a, BOX_TOP, x, BOX_BOT, x + GB_W - 1, EL_FRAME);
	canvas_text(&a->cv, ROW_A + 1, x + 1, EL_NORMAL, name);
	if (arrow)
		canvas_put(&a->cv, ROW_A + 2, x + 2, EL_VALUE, arrow);
}

/* The motor, its shaft, C1 and the supply's cable down to the wattmeter. */
static void draw_motor(gear_pic *a, double th, int blur)
{
	char buf[48];

	frame_box(a, BOX_TOP, 0, BOX_TOP + 2, MOTOR_W - 1, EL_FRAME);
	canvas_text(&a->cv, ROW_A, 1, EL_NORMAL, "MOTOR");
	canvas_put(&a->cv, ROW_A, MOTOR_W - 1, EL_FRAME, LOCAL(LG_TEE_L));
	canvas_put(&a->cv, BOX_TOP + 2, CABLE_X, EL_FRAME, LOCAL(LG_TEE_DN));
	for (int r = BOX_TOP + 3; r < INSTR; r++)
		canvas_put(&a->cv, r, CABLE_X, EL_FRAME, GLYPH(GL_VLINE));
	if (a->running && a->ro[GEAR_RO_WATTS] >= 1)
		canvas_put(&a->cv, BOX_TOP + 4, CABLE_X, EL_VALUE, '^');
	/* shaft, C1's halves (touching when closed) */
	shaft(a, ROW_A, MOTOR_W, MOTOR_W + 1);
	shaft_mark(a, ROW_A, MOTOR_W + 1, th, blur);
	canvas_put(&a->cv, ROW_A, MOTOR_W + 2, EL_MASS, LOCAL(LG_FLANGE_L));
	if (a->coupled) {
		canvas_put(&a->cv, ROW_A, MOTOR_W + 3, EL_MASS, LOCAL(LG_FLANGE_R));
		shaft(a, ROW_A, MOTOR_W + 4, MOTOR_W + 4);
	} else {
		canvas_put(&a->cv, ROW_A, MOTOR_W + 4, EL_MASS, LOCAL(LG_FLANGE_R));
	}
	canvas_text(&a->cv, ROW_A + 1, MOTOR_W + 2, EL_NORMAL, "C1");
	if (!a->coupled)
		canvas_text(&a->cv, ROW_A + 2, MOTOR_W, EL_NORMAL, "open");
	snprintf(buf, sizeof buf, "variac %5.1f V", a->variac);
	canvas_text(&a->cv, 0, 0, EL_NORMAL, buf);
	if (a->fuse)
		canvas_text(&a->cv, 0, 16, EL_ERROR, "FUSE BLOWN");
	else if (a->trimming)
		canvas_text(&a->cv, 0, 16, EL_NORMAL, "trimming...");
}

/* The loop: the two shafts between the gearboxes, their marks, C2, and the
 * power going round when a torque is in it. */
static void draw_loop(gear_pic *a, const gear_geom *g, double th, int blur)
{
	int flow = a->coupled && a->power >= FLOW_MIN, x0 = g->gx1 + GB_W, x1 = g->gx2 - 1;
	char buf[48];

	gearbox(a, g->gx1, "G1", flow ? '^' : 0);
	gearbox(a, g->gx2, "G2", flow ? 'v' : 0);
	shaft(a, ROW_A, x0, x1);
	shaft(a, ROW_B, x0, x1);
	canvas_put(&a->cv, ROW_A, g->gx1, EL_FRAME, LOCAL(LG_TEE_R));
	canvas_put(&a->cv, ROW_A, g->gx1 + GB_W - 1, EL_FRAME, LOCAL(LG_TEE_L));
	canvas_put(&a->cv, ROW_B, g->gx1 + GB_W - 1, EL_FRAME, LOCAL(LG_TEE_L));
	canvas_put(&a->cv, ROW_A, g->gx2, EL_FRAME, LOCAL(LG_TEE_R));
	canvas_put(&a->cv, ROW_B, g->gx2, EL_FRAME, LOCAL(LG_TEE_R));
	if (flow)
		for (int c = x0 + 4; c < x1; c += ARROW_EVERY) {
			canvas_put(&a->cv, ROW_A, c, EL_VALUE, '>');
			if (c < g->c2 - 1 || c > g->c2 + 2)
				canvas_put(&a->cv, ROW_B, c, EL_VALUE, '<');
		}
	/* the gears mesh: the bottom shaft turns the other way */
	shaft_mark(a, ROW_A, x0 + 1, th, blur);
	shaft_mark(a, ROW_B, x0 + 1, -th, blur);
	canvas_put(&a->cv, ROW_B, g->c2, EL_MASS, LOCAL(LG_FLANGE_L));
	canvas_put(&a->cv, ROW_B, g->c2 + 1, EL_MASS, LOCAL(LG_FLANGE_R));
	canvas_text(&a->cv, ROW_B - 1, g->c2, EL_NORMAL, "C2");
	if (a->coupled) {
		int mid = (x0 + x1) / 2;

		snprintf(buf, sizeof buf, "P = %.2f kW", a->power / 1000);
		canvas_text(&a->cv, ROW_A + 1, mid - (int)strlen(buf) / 2, EL_VALUE, buf);
		if (flow)
			canvas_text(&a->cv, ROW_A + 2, mid - 5, EL_NORMAL, "circulating");
	}
}

/* Locked in and at rest: the rod comes off C2 at its angle below the
 * horizontal (characters are twice as tall as wide) and the mass hangs on a
 * string from its end. Turning, C2 is simply bolted. */
static void draw_c2(gear_pic *a, const gear_geom *g, double mass, double rod, double torque)
{
	char buf[48];
	int r0 = ROW_B + 1, c0 = g->c2 + 1, drop, end, last = r0;

	if (mass <= 0)
		return;
	if (a->running || a->rpm >= 1) {
		snprintf(buf, sizeof buf, "T = %.1f N m locked", torque);
		canvas_text(&a->cv, r0, g->c2, EL_NORMAL, buf);
		return;
	}
	drop = (int)lround(ROD_L * tan(rod * M_PI / 180) / 2);
	if (drop > ART_H - 2 - r0)
		drop = ART_H - 2 - r0;
	canvas_put(&a->cv, r0, c0, EL_FRAME, 'o');
	for (int i = 1; i <= ROD_L; i++) {
		int r = r0 + (int)lround((double)i * drop / ROD_L);

		canvas_put(&a->cv, r, c0 + i, EL_MASS, r != last ? GLYPH(GL_COIL_A) : GLYPH(GL_HLINE));
		last = r;
	}
	end = c0 + ROD_L;
	for (int r = last + 1; r < ART_H - 1; r++)
		canvas_put(&a->cv, r, end, EL_NORMAL, GLYPH(GL_VLINE));
	snprintf(buf, sizeof buf, "[%gkg]", mass);
	canvas_text(&a->cv, ART_H - 1, end - (int)strlen(buf) / 2, EL_MASS, buf);
	snprintf(buf, sizeof buf, "%g deg", rod);
	canvas_text(&a->cv, r0, end + 2, EL_NORMAL, buf);
}

/* The wattmeter on the mains, under the motor, its leads coming in where
 * the motor's cable comes down; the hand tachometer and the gear case's
 * thermometer at the right. */
static void draw_instruments(gear_pic *a, const gear_geom *g)
{
	char buf[32];

	canvas_face(&a->cv, INSTR, 0, g->mw, CABLE_X, &lab_gear.readouts[GEAR_RO_WATTS],
		    a->ro[GEAR_RO_WATTS], 0);
	canvas_face(&a->cv, INSTR, g->rx, RIGHT_W, 0, &lab_gear.readouts[GEAR_RO_SPEED],
		    a->ro[GEAR_RO_SPEED], 0);
	snprintf(buf, sizeof buf, "oil %5.1f degC", a->oil);
	canvas_text(&a->cv, INSTR + 2, g->rx, EL_NORMAL, buf);
}

/* Takes the instruments' readings a few times a second. */
static void sample_meter(gear_pic *a, const lab_view *v, const gear_art *art, int fps)
{
	long every = lround(fps / METER_HZ);

	if (every < 1)
		every = 1;
	if (a->have_meter && a->frame % every != 0)
		return;
	memcpy(a->ro, v->readouts, sizeof a->ro);
	a->rpm = art->rpm;
	a->power = art->power;
	a->variac = art->variac;
	a->oil = art->oil;
	a->torque = art->torque;
	a->running = art->running;
	a->coupled = art->coupled;
	a->fuse = art->fuse;
	a->trimming = art->trimming;
	a->have_meter = 1;
}

static void compose(gear_pic *a, const lab_view *v, const art_clock *clk)
{
	gear_art ga;
	const gear_art *art = &ga;
	double th;
	int blur;
	gear_geom g;

	lab_art_get(v, &ga);
	th = art->angle;
	blur = art_too_fast(clk, art->rpm / 60);
	canvas_clear(&a->cv);
	sample_meter(a, v, art, clk->fps);
	/* Couplings are drawn from the sample, like the rest, so C1 does not
	 * close a frame before the arrows and the power appear. */
	if (a->coupled)
		a->loop_th = th;
	g.gx1 = MOTOR_W + 5;
	g.gx2 = a->cv.dw - GB_W;
	g.mw = canvas_face_width(&lab_gear.readouts[GEAR_RO_WATTS], a->cv.dw >= 70 ? WATT_WIDE : WATT_W);
	g.c2 = g.mw + 3;
	g.rx = a->cv.dw - RIGHT_W;
	draw_motor(a, th, blur);
	draw_loop(a, &g, a->loop_th, blur && a->coupled);
	draw_c2(a, &g, art->mass, art->rod, a->torque);
	draw_instruments(a, &g);
}

static void *art_create(void)
{
	gear_pic *a = xcalloc(1, sizeof *a);

	a->cv.local_utf8 = lg_utf8;
	a->cv.local_ascii = lg_ascii;
	return a;
}

static void art_place(void *p, int y, int x, int h, int w)
{
	gear_pic *a = p;

	/* a column clear of the controls' rule */
	canvas_place(&a->cv, y, x, h, w - 1);
}

static void art_draw(void *p, const lab_view *v, const art_clock *clk)
{
	gear_pic *a = p;

	if (a->cv.dw < ART_MIN_W || a->cv.h < ART_H)
		return;
	compose(a, v, clk);
	a->frame++;
	canvas_flush(&a->cv);
}

static const tui_art_ops gear_art_ops = {
	.lab = &lab_gear,
	.create = art_create,
	.destroy = free, /* the state is one allocation */
	.place = art_place,
	.draw = art_draw,
};

ART_REGISTER(gear_art_ops)
