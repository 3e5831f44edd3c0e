/*
 * tui/canvas.h - what the benches' schematics (free_art.c, forced_art.c,
 * gear_art.c) share: a region of the screen, an off-screen grid of cells the
 * picture is composed into each frame, and a flush that writes only the
 * cells that differ from the frame last shown, so an animation costs the
 * terminal the few characters that moved. Also the two judgements about
 * motion every bench makes the same way: the swing the blur is drawn from,
 * and whether a motion is too fast to be drawn where it is. And the
 * instruments' faces, drawn from what a bench's readout says of its face
 * (lab_readout: face, legend, unit, format, full scale), so that every
 * bench's meters and displays look alike and a new bench gets them by
 * saying where they go.
 *
 * A schematic's own state embeds a canvas; each keeps only its drawing.
 */
#ifndef TUI_CANVAS_H
#define TUI_CANVAS_H

#include "art.h"
#include "screen.h"

#define CANVAS_H     11 /* rows every schematic's drawing takes */
#define CANVAS_MAX_W 120

/* A cell: an ASCII character, 128 + a screen glyph, 160 + one of the
 * faces' or 192 + a drawing's local one, and an element. */
typedef unsigned short cell;
#define CELL(el, code) ((cell)(((unsigned)(el) << 8) | (unsigned)(code)))
#define GLYPH(g)       (128 + (g))
#define FACE(g)        (160 + (g))
#define LOCAL(g)       (192 + (g))
#define BLANK          CELL(EL_NORMAL, ' ')

typedef struct canvas {
	int y, x, h;    /* the region on the screen */
	int oy, ox, dw; /* the drawing's origin and width in the region */
	int valid;      /* shown[] is what the screen holds */
	/* The drawing's local glyphs, LOCAL(g), in each codeset; NULL when
	 * it has none. */
	const char *const *local_utf8, *const *local_ascii;
	cell now[CANVAS_H][CANVAS_MAX_W], shown[CANVAS_H][CANVAS_MAX_W];
} canvas;

/* The region (y, x, h, w); the drawing is centred in it, at most
 * CANVAS_MAX_W wide, and all of it is written at the next flush. */
void canvas_place(canvas *cv, int y, int x, int h, int w);
/* Blanks the picture being composed. */
void canvas_clear(canvas *cv);
/* Sets a cell; outside the drawing it is dropped, so parts may run off. */
void canvas_put(canvas *cv, int r, int c, enum screen_el el, int code);
/* ASCII text from (r, c) rightwards. */
void canvas_text(canvas *cv, int r, int c, enum screen_el el, const char *s);
/* Writes the cells that changed since the last flush (all of them after a
 * place) to stdscr; the terminal gets them at the screen's next flush. */
void canvas_flush(canvas *cv);
/* What a cell's code (its low byte) is written as, in the screen's codeset;
 * ch holds a plain character's. */
const char *canvas_code_text(const canvas *cv, unsigned code, char ch[2]);

/* A bar's swing, as the lab reports it, sags between the peaks it is
 * refreshed by; sampled at a frame rate that makes a blur band pulse. The
 * largest of the last HOLD_S of frames is drawn instead. */
#define HOLD_S   0.4 /* the eye's persistence for the blur's width */
#define HOLD_MAX 64  /* frames of it kept */
typedef struct swing_hold {
	double held[HOLD_MAX];
	int n, next;
} swing_hold;

/* Adds this frame's swing; the largest of the last HOLD_S at fps. */
double hold_swing(swing_hold *h, double swing, int fps);

/* 1 when a motion of hz (simulated) shown on clk is faster than a quarter
 * of the frame rate, where single positions would strobe and it is drawn
 * as a blur instead; never while paused. */
int art_too_fast(const art_clock *clk, double hz);

/*
 * Instrument faces. A pointer meter (LAB_FACE_POINTER) is FACE_POINTER_H
 * rows in a rim: the legend on the rim, a scale of ten divisions from 0 to
 * the full-scale figure, the pointer's tip under it, the pivot on the bottom
 * of the rim and a stop just past full scale, against which any larger
 * value pins it. A value that is not finite means the meter cannot read (bent by
 * over-range): the pointer lies over to the stop. A meter with switched
 * ranges (full_scale 0 in its readout) shows its range on the rim and reads
 * on a 0-10 or 0-3 scale; one with a fixed scale shows its reading there.
 *
 *   ╭─ range 1 V ───╮        ╭──┴ W = 304 W ──╮
 *   │0├┴┴┴┴┼┴┴┴┴┤ 10│        │0├┴┴┴┴┼┴┴┴┴┤ 500│
 *   │      │     ┃ │        │       ╲     ┃  │
 *   ╰──────o────────╯        ╰──────o─────────╯
 *
 * A display (LAB_FACE_DIGITS) is FACE_DIGITS_H rows: its legend, then the
 * digits in brackets and the unit, "[  700]rev/min"; with nothing to show
 * (a value that is not finite) it reads OFF.
 */
#define FACE_POINTER_H 4
#define FACE_DIGITS_H  2
/* The columns the face of ro takes given at most w (a pointer meter's scale
 * is as long as whole divisions allow). */
int canvas_face_width(const lab_readout *ro, int w);
/* Draws the face of ro at row r, column c, in at most w columns, showing
 * value; full_scale is the scale's end where ro's is 0 (switched ranges).
 * lead: a column of the top rim, from c, where a meter's leads come in
 * from above, 0 for none; the legend then starts after it. */
void canvas_face(canvas *cv, int r, int c, int w, int lead, const lab_readout *ro, double value,
		 double full_scale);

#endif
