/*
 * tui/servo_art.c - the geared servo bench drawn from its servo_art
 * (labs/servo.h): the pump with its swash block's tilt (and "dead" inside
 * the dead zone), the oil lines to the motor, the motor's shaft with a mark
 * turning on it, the gear mesh, and the load's rim turning past its index;
 * under them the torque sign-change counter (the shared digits face of
 * tui/canvas.h, drawn from the bench's readout) and the analyser's readout:
 * its frequency, a sweep's point k of n, whether it is settling or
 * averaging over its window and how far, and the gain and phase of the
 * last window it read.
 *
 * The mesh is the point of the rig. The load gear's two teeth either side
 * of the pinion's tooth are drawn as walls with the play between them, a
 * cell a quarter of a milliradian, and the pinion's tooth (motor side) sits
 * in it where theta1 - theta2 puts it: against the right flank driving
 * forward, the left driving back, and in between crossing the play, which
 * is where the torque changes sign. With no play (backlash 0, the split
 * gear) the tooth fills the space between the walls: there is no gap.
 *
 * At 80x24, tracking a triangle, with a sweep running:
 *
 *   pump +0.42 mrad
 *   ╭───╮  ╭───╮ play 1 mrad
 *   │ / ├≈≈┤ M ├'▐ █  ▌══
 *   ╰───╯  ╰───╯ crossing
 *   load ┴┴┼┴┴┴┴┼┴┴┴┴┼┴┴┴┴┼
 *        +3.21 mrad stuck
 *   torque reversals
 *   [   12]
 *   sweep 3/9 1.2 Hz
 *   averaging 45%
 *   0.5Hz -12.3dB -95deg
 *
 * Motion is drawn as the eye sees it, as on the other benches: the motor's
 * mark turning faster than a quarter of the frame rate is drawn as a blur,
 * and so is the tooth when what drives it back and forth (the analyser's
 * sine, the command's profile) is that fast, over the cells it swept in the
 * last HOLD_S. The load's rim moves a cell a milliradian, so its few
 * milliradians a second are seen turning. Slowed down (or paused) all of it
 * is drawn where it is. The counter and the analyser's text change a few
 * times a second, like the instruments they are.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/util.h"
#include "../labs/servo.h"
#include "canvas.h"

#define ART_H       CANVAS_H /* rows the drawing needs: the canvas's */
#define ART_MIN_W   22
#define WIDE_W      48 /* from here the analyser stands beside the counter */
#define ROW_PUMP    0  /* the pump's reading */
#define ROW_TOP     1  /* the boxes' tops */
#define ROW_SHAFT   2  /* the oil lines, the motor's shaft and the mesh */
#define ROW_BOT     3
#define ROW_RIM     4 /* the load's rim */
#define ROW_LOAD    5 /* its angle */
#define ROW_COUNTER 6
#define PUMP_X      0
#define MOTOR_X     7
#define BOX_W       5
#define MESH_X      (MOTOR_X + BOX_W + 1) /* the mesh's left wall */
#define MRAD_CELL   0.25                  /* of play a cell of the mesh */
#define MESH_MAX    9                     /* cells of play at most (then each is more) */
#define RIM_X       5
#define RIM_MRAD    1.0  /* of the load's turn a cell of its rim */
#define RIM_MAJOR   5    /* a long mark every this many */
#define TILT_MRAD   0.05 /* a smaller swash angle is drawn upright */
#define METER_HZ    5.0
#define TRACK_MAX   64 /* frames of the tooth's cells kept for its blur */

enum local_glyph {
	LG_TEE_L,  /* a box wall a shaft leaves to the right */
	LG_TEE_R,  /* ... one comes into from the left */
	LG_OIL,    /* the oil lines */
	LG_WALL_L, /* the load gear's tooth left of the space */
	LG_WALL_R, /* ... and right of it */
	LG_TOOTH,  /* the pinion's tooth */
	LG_RIM,    /* the rim's marks */
	LG_RIM_MAJOR,
	LG_N
};

static const char *const lg_utf8[LG_N] = {
	[LG_TEE_L] = "\u251c",  [LG_TEE_R] = "\u2524",     [LG_OIL] = "\u2248",
	[LG_WALL_L] = "\u2590", [LG_WALL_R] = "\u258c",    [LG_TOOTH] = "\u2588",
	[LG_RIM] = "\u2534",    [LG_RIM_MAJOR] = "\u253c",
};
static const char *const lg_ascii[LG_N] = {
	[LG_TEE_L] = "|",  [LG_TEE_R] = "|", [LG_OIL] = "~", [LG_WALL_L] = "|",
	[LG_WALL_R] = "|", [LG_TOOTH] = "#", [LG_RIM] = "-", [LG_RIM_MAJOR] = "+",
};

typedef struct servo_pic {
	canvas cv;
	/* The tooth's cell in the last frames, for its blur. */
	signed char cell[TRACK_MAX];
	int ncell, nextcell;
	/* The instruments as last sampled. */
	long frame;
	int have_meter;
	double signs;
	servo_art an; /* the analyser's part of it */
} servo_pic;

static void frame_box(servo_pic *a, int left)
{
	int right = left + BOX_W - 1;

	canvas_put(&a->cv, ROW_TOP, left, EL_FRAME, GLYPH(GL_TL));
	canvas_put(&a->cv, ROW_TOP, right, EL_FRAME, GLYPH(GL_TR));
	canvas_put(&a->cv, ROW_BOT, left, EL_FRAME, GLYPH(GL_BL));
	canvas_put(&a->cv, ROW_BOT, right, EL_FRAME, GLYPH(GL_BR));
	for (int c = left + 1; c < right; c++) {
		canvas_put(&a->cv, ROW_TOP, c, EL_FRAME, GLYPH(GL_HLINE));
		canvas_put(&a->cv, ROW_BOT, c, EL_FRAME, GLYPH(GL_HLINE));
	}
	canvas_put(&a->cv, ROW_SHAFT, left, EL_FRAME, GLYPH(GL_VLINE));
	canvas_put(&a->cv, ROW_SHAFT, right, EL_FRAME, GLYPH(GL_VLINE));
}

/* The pump: its swash block tilted the way it pumps, upright at nothing;
 * inside the dead zone it delivers nothing whatever its angle. */
static void draw_pump(servo_pic *a, const servo_art *art)
{
	char buf[40];
	int tilt = art->pump > TILT_MRAD ? '/' : art->pump < -TILT_MRAD ? '\\' : '|';

	frame_box(a, PUMP_X);
	canvas_put(&a->cv, ROW_SHAFT, PUMP_X + 2, EL_MASS, tilt);
	canvas_put(&a->cv, ROW_SHAFT, PUMP_X + BOX_W - 1, EL_FRAME, LOCAL(LG_TEE_L));
	for (int c = PUMP_X + BOX_W; c < MOTOR_X; c++)
		canvas_put(&a->cv, ROW_SHAFT, c, EL_FRAME, LOCAL(LG_OIL));
	snprintf(buf, sizeof buf, "pump %+.2f mrad", art->pump);
	canvas_text(&a->cv, ROW_PUMP, 0, EL_NORMAL, buf);
	if (art->pump_dead)
		canvas_text(&a->cv, ROW_PUMP, (int)strlen(buf) + 1, EL_DIM, "dead");
}

/* The motor and a mark on its shaft seen from the side: on top, in
 * front, underneath, or out of sight behind; blurred when it turns too
 * fast to follow. */
static void draw_motor(servo_pic *a, const servo_art *art, int blur)
{
	static const char mk[8] = { '\'', '\'', 'o', '.', '.', 0, 0, 0 };
	int k = (int)lround(fmod(art->motor_angle, 2 * M_PI) / (M_PI / 4));

	frame_box(a, MOTOR_X);
	canvas_put(&a->cv, ROW_SHAFT, MOTOR_X, EL_FRAME, LOCAL(LG_TEE_R));
	canvas_put(&a->cv, ROW_SHAFT, MOTOR_X + 2, EL_NORMAL, 'M');
	canvas_put(&a->cv, ROW_SHAFT, MOTOR_X + BOX_W - 1, EL_FRAME, LOCAL(LG_TEE_L));
	canvas_put(&a->cv, ROW_SHAFT, MOTOR_X + BOX_W, EL_FRAME, GLYPH(GL_BAR));
	k = ((k % 8) + 8) % 8;
	if (blur)
		canvas_put(&a->cv, ROW_SHAFT, MOTOR_X + BOX_W, EL_NORMAL, GLYPH(GL_BLUR));
	else if (mk[k])
		canvas_put(&a->cv, ROW_SHAFT, MOTOR_X + BOX_W, EL_NORMAL, mk[k]);
}

/* Cells of play between the walls: none with no play, at most what the
 * drawing's width leaves. */
static int mesh_cells(const servo_pic *a, double play)
{
	int room = a->cv.dw - MESH_X - 4, n;

	if (!(play > 0))
		return 0;
	n = (int)lround(play / MRAD_CELL);
	if (n < 1)
		n = 1;
	if (n > MESH_MAX)
		n = MESH_MAX;
	return n > room ? room : n;
}

/* The cell the tooth is in, 0 (against the left flank) to gap (the
 * right), from where the teeth are in the play. */
static int tooth_cell(const servo_art *art, int gap)
{
	double f;

	if (gap == 0)
		return 0;
	f = art->mesh / art->play + 0.5;
	if (art->contact == SERVO_PUSH)
		f = 1;
	else if (art->contact == SERVO_PULL)
		f = 0;
	f = f < 0 ? 0 : f > 1 ? 1 : f;
	return (int)lround(f * gap);
}

/* Keeps this frame's cell; the lowest and highest of the last HOLD_S. */
static void tooth_swept(servo_pic *a, int at, int fps, int *lo, int *hi)
{
	int n = (int)lround(HOLD_S * fps);

	if (n < 1)
		n = 1;
	if (n > TRACK_MAX)
		n = TRACK_MAX;
	if (a->ncell > n)
		a->ncell = n;
	a->nextcell %= n;
	a->cell[a->nextcell] = (signed char)at;
	a->nextcell = (a->nextcell + 1) % n;
	if (a->ncell < n)
		a->ncell++;
	*lo = *hi = at;
	for (int k = 0; k < a->ncell; k++) {
		int c = a->cell[(a->nextcell + n - 1 - k) % n];

		*lo = c < *lo ? c : *lo;
		*hi = c > *hi ? c : *hi;
	}
}

/* The mesh: the load gear's teeth as walls, the play between them and the
 * pinion's tooth in it; under it, which flank drives; the shaft on to the
 * load. */
static void draw_mesh(servo_pic *a, const servo_art *art, const art_clock *clk)
{
	int gap = mesh_cells(a, art->play), at = tooth_cell(art, gap), lo, hi;
	int x0 = MESH_X, x1 = MESH_X + gap + 2; /* the walls */
	int blur = art_too_fast(clk, art->drive_hz);
	const char *word;
	char buf[40];

	tooth_swept(a, at, clk->fps, &lo, &hi);
	canvas_put(&a->cv, ROW_SHAFT, x0, EL_MASS, LOCAL(LG_WALL_L));
	canvas_put(&a->cv, ROW_SHAFT, x1, EL_MASS, LOCAL(LG_WALL_R));
	for (int c = x0 + 1; c < x1; c++)
		canvas_put(&a->cv, ROW_SHAFT, c, EL_FRAME, ' ');
	if (blur && hi > lo)
		for (int c = lo; c <= hi; c++)
			canvas_put(&a->cv, ROW_SHAFT, x0 + 1 + c, EL_NORMAL, GLYPH(GL_BLUR));
	else
		canvas_put(&a->cv, ROW_SHAFT, x0 + 1 + at, EL_VALUE, LOCAL(LG_TOOTH));
	for (int c = x1 + 1; c < a->cv.dw; c++)
		canvas_put(&a->cv, ROW_SHAFT, c, EL_FRAME, GLYPH(GL_BAR));
	if (gap) {
		snprintf(buf, sizeof buf, "play %g mrad", art->play);
		if (MESH_X + (int)strlen(buf) > a->cv.dw)
			snprintf(buf, sizeof buf, "play %g", art->play);
	} else
		snprintf(buf, sizeof buf, "no play");
	canvas_text(&a->cv, ROW_TOP, MESH_X, EL_NORMAL, buf);
	word = art->contact == SERVO_PUSH   ? "driving +"
	       : art->contact == SERVO_PULL ? "driving -"
	       : art->contact == SERVO_GAP  ? "crossing"
					    : "meshed";
	canvas_text(&a->cv, ROW_BOT, MESH_X, EL_NORMAL, word);
}

/* The load's rim, its marks moving past as it turns, and its angle. */
static void draw_load(servo_pic *a, const servo_art *art)
{
	double mrad = 1e3 * art->load_angle;
	long off = lround(floor(mrad / RIM_MRAD));
	char buf[48];

	canvas_text(&a->cv, ROW_RIM, 0, EL_NORMAL, "load");
	for (int c = RIM_X; c < a->cv.dw; c++) {
		long k = ((c - off) % RIM_MAJOR + RIM_MAJOR) % RIM_MAJOR;

		canvas_put(&a->cv, ROW_RIM, c, EL_FRAME, LOCAL(k == 0 ? LG_RIM_MAJOR : LG_RIM));
	}
	snprintf(buf, sizeof buf, "%+.2f mrad", mrad);
	canvas_text(&a->cv, ROW_LOAD, RIM_X, EL_NORMAL, buf);
	if (art->stuck)
		canvas_text(&a->cv, ROW_LOAD, RIM_X + (int)strlen(buf) + 1, EL_DIM, "stuck");
}

/* The analyser's readout at (r, c): what it injects (a sweep's point k of
 * n), how far it is in settling or averaging, and the last window read. */
static void draw_analyser(servo_pic *a, int r, int c)
{
	const servo_art *an = &a->an;
	char buf[64];

	if (an->sweep_n > 0)
		snprintf(buf, sizeof buf, "sweep %d/%d %.3g Hz", an->sweep_k, an->sweep_n,
			 an->an_hz);
	else if (an->an_hz > 0)
		snprintf(buf, sizeof buf, "analyser %.3g Hz", an->an_hz);
	else
		snprintf(buf, sizeof buf, "analyser off");
	canvas_text(&a->cv, r, c, EL_NORMAL, buf);
	if (an->an_hz > 0) {
		if (an->settling)
			snprintf(buf, sizeof buf, "settling %.1f s", an->an_left_s);
		else
			snprintf(buf, sizeof buf, "averaging %.0f%%", 100 * an->an_done);
		canvas_text(&a->cv, r + 1, c, EL_NORMAL, buf);
	}
	if (an->last_valid && isfinite(an->last_db)) {
		snprintf(buf, sizeof buf, "%.3gHz %+.1fdB %+.0fdeg", an->last_hz, an->last_db,
			 an->last_deg);
		canvas_text(&a->cv, r + 2, c, EL_VALUE, buf);
	}
}

/* Takes the instruments' readings a few times a second. */
static void sample_meter(servo_pic *a, const lab_view *v, const servo_art *art, int fps)
{
	long every = lround(fps / METER_HZ);

	if (every < 1)
		every = 1;
	if (a->have_meter && a->frame % every != 0)
		return;
	a->signs = v->readouts[SERVO_RO_SIGNS];
	a->an = *art;
	a->have_meter = 1;
}

static void compose(servo_pic *a, const lab_view *v, const art_clock *clk)
{
	servo_art art;
	const lab_readout *ro = &lab_servo.readouts[SERVO_RO_SIGNS];
	int wide = a->cv.dw >= WIDE_W;

	lab_art_get(v, &art);
	canvas_clear(&a->cv);
	sample_meter(a, v, &art, clk->fps);
	draw_pump(a, &art);
	draw_motor(a, &art, art_too_fast(clk, fabs(art.motor_hz)));
	draw_mesh(a, &art, clk);
	draw_load(a, &art);
	canvas_face(&a->cv, ROW_COUNTER, 0, canvas_face_width(ro, a->cv.dw), 0, ro, a->signs, 0);
	if (wide)
		draw_analyser(a, ROW_COUNTER, 22);
	else
		draw_analyser(a, ROW_COUNTER + FACE_DIGITS_H, 0);
}

static void *art_create(void)
{
	servo_pic *a = xcalloc(1, sizeof *a);

	a->cv.local_utf8 = lg_utf8;
	a->cv.local_ascii = lg_ascii;
	return a;
}

static void art_place(void *p, int y, int x, int h, int w)
{
	servo_pic *a = p;

	/* a column clear of the controls' rule */
	canvas_place(&a->cv, y, x, h, w - 1);
}

static void art_draw(void *p, const lab_view *v, const art_clock *clk)
{
	servo_pic *a = p;

	if (a->cv.dw < ART_MIN_W || a->cv.h < ART_H)
		return;
	compose(a, v, clk);
	a->frame++;
	canvas_flush(&a->cv);
}

static const tui_art_ops servo_art_ops = {
	.lab = &lab_servo,
	.create = art_create,
	.destroy = free, /* the state is one allocation */
	.place = art_place,
	.draw = art_draw,
};

ART_REGISTER(servo_art_ops)
