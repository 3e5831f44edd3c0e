/*
 * tui/scope.h - draws any lab_scope (a drum of paper, a CRO, a chart
 * recorder) in a region of the screen.
 *
 * The lab keeps its scope as bins of minimum and maximum; each screen column
 * takes a few bins and is drawn as the vertical band from their lowest to
 * their highest point, like a pen on paper, to half a row. Only the columns
 * whose band changed are drawn again, so a trace being written costs the
 * terminal a few cells a frame however long it is.
 *
 * A sweep that restarts (a CRO's time base running off the end and starting
 * again at the left) writes over the last one: what the old sweep left ahead
 * of the spot stays until the new one gets there, as on the tube, rather
 * than the whole trace going blank at every restart. A trace started afresh
 * part-way (a new release on a drum) still clears what is ahead. A sweep
 * restarting faster than the eye could follow has no spot to mark, and its
 * trace is drawn again a few times a second rather than at every frame.
 *
 * A scope with a second trace (over_title set: a model over its record) has
 * it drawn over the first in a pen of its own, to the same half rows: a
 * cell only the record crosses keeps the record's band glyph, one only the
 * second trace crosses shows the second pen's glyph ('+', in the pen's
 * colour where there is colour), and one both cross a third ('#'), so that
 * neither hides the other. The label row names both pens and their glyphs.
 * A column is drawn again when either trace's band in it changed. Without
 * over_title the scope draws exactly as one with a single trace.
 */
#ifndef TUI_SCOPE_H
#define TUI_SCOPE_H

#include "../labs/lab.h"

typedef struct tui_scope {
	int y, x, h, w; /* the region: a label row, then the band rows */
	int valid;      /* 0: draw everything next time */
	int rescaled;   /* ... because the scale changed */
	int cols, x0;   /* trace columns in use and where they start */
	size_t nbins;
	double xspan, ymin, ymax;
	int head;       /* column of the pen marker drawn, -1 none */
	int last;       /* column the head was in at the last frame, -1 none */
	int sweep;      /* 1: the head wrapped round; the old sweep stays ahead */
	double pace;    /* columns the head moves a frame, smoothed */
	int fast;       /* 1: the sweep restarts too fast to follow */
	double frame_s; /* simulated seconds a frame covers; 0 paused */
	unsigned held;  /* frames since a fast sweep was last drawn */
	short lo[LAB_SCOPE_BINS], hi[LAB_SCOPE_BINS]; /* half-rows drawn; lo -1: none */
	int over; /* 1: the second trace is drawn (over_title was set) */
	short olo[LAB_SCOPE_BINS], ohi[LAB_SCOPE_BINS]; /* ... its half-rows drawn */
} tui_scope;

/* Puts the scope in a region; everything is drawn at the next scope_draw. */
void scope_place(tui_scope *c, int y, int x, int h, int w);
void scope_invalidate(tui_scope *c);
/* How much simulated time the next frames cover (0 while paused): a scope
 * whose x is time ("s") tells from it when its sweep is too fast to follow. */
void scope_clock(tui_scope *c, double frame_s);
void scope_draw(tui_scope *c, const lab_scope *s);

#endif
