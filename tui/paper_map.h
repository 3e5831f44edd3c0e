/*
 * tui/paper_map.h - the paper view's geometry, with no curses in it, so that
 * it is tested on its own (tests/unit/test_tui_paper.c): how a value maps to
 * a column or a half-row at each zoom, the steps a zoom goes by, where the
 * view may pan, the ticks and labels of a rule, and what a column of the
 * trace holds. tui/paper.c draws from it.
 *
 * An axis is a row of cells (columns along x, half-rows down y), cell i
 * covering [lo + i step, lo + (i + 1) step). A zoom steps through the
 * values 1, 2, 5 times a power of ten units a cell, as a scope's knob does,
 * so that a rule's ticks fall on cell edges; the whole trace ("fit") is the
 * one step off that series. Down the screen the view works in v, which
 * grows downwards: v is y on a drum (a pull-down is positive, and down) and
 * -y on a scope whose y is up (lab_scope.y_up).
 */
#ifndef TUI_PAPER_MAP_H
#define TUI_PAPER_MAP_H

#include <stddef.h>

#include "../engine/lab.h"

typedef struct paper_axis {
	double lo;   /* value at the start of cell 0 */
	double step; /* units a cell */
	int n;       /* cells */
} paper_axis;

/* The next value of the 1-2-5 series strictly above s (dir > 0) or below
 * it (dir < 0); with dir 0, the largest at or below s. s > 0. */
double paper_nice(double s, int dir);
/* The cell holding v: floor((v - lo) / step), which may be outside 0 .. n-1.
 * A value on a cell's edge (to a part in 10^9 of a step) is in the cell it
 * starts. */
int paper_cell(const paper_axis *a, double v);
/* The middle of cell i. */
double paper_centre(const paper_axis *a, int i);

/* A rule's ticks: a labelled one every major, a half-way one where it falls
 * on a minor one, and a minor one every minor (0: none), each at most one a
 * cell; labels with decimals places. */
typedef struct paper_rule {
	double major, mid, minor;
	int decimals;
} paper_rule;

/* The rule for an axis of step units a cell whose labels must stand at
 * least gap cells apart. */
void paper_rule_for(double step, int gap, paper_rule *r);
/* The tick row of axis a: out[i] is '|' where a major tick falls in cell
 * i, '+' a half-way one, '\'' a minor one, ' ' none; out holds a->n + 1. */
void paper_ticks(const paper_axis *a, const paper_rule *r, char *out);
/* The label of value v on rule r ("120", "0.25", "-5"); never "-0". */
void paper_label(const paper_rule *r, double v, char *buf, size_t size);

/* What the view reads: a recorded trace's samples in order along x, or,
 * when bins is set, a scope's bins of minimum and maximum. */
typedef struct paper_src {
	size_t n;
	const double *x, *y;
	const lab_scope *bins;
} paper_src;

/* The lowest and highest y the trace takes over [xa, xb): the samples in
 * it, and the line between neighbouring samples where it crosses xa and xb
 * (so a column narrower than the samples' spacing still shows the line);
 * for bins, the band of every bin it overlaps. 1, or 0 when the trace has
 * nothing there. */
int paper_band(const paper_src *s, double xa, double xb, double *lo, double *hi);
/* Of a band, the end further from the base line (y = 0): what is read at a
 * peak or a trough with a rule. */
double paper_far(double lo, double hi);

/* The view: both axes, the cursor and the mark. */
typedef struct paper_state {
	paper_axis x, y;      /* y in v, a half-row a cell */
	double x0, x1;        /* the trace's extent along x */
	double v0, v1;        /* the scope's full scale, in v */
	double xfit, yfit;    /* the steps that show all of it */
	double xfine, yfine;  /* the finest steps a zoom goes to */
	int cur;              /* the cursor's column */
	int marked;           /* a mark is set, at mark_x (its y: mark_y) */
	double mark_x, mark_y;
} paper_state;

/* A view of ncols by nhalf half-rows showing all of x0 .. x1 and v0 .. v1,
 * zooming down to xres along x (the finest spacing the data hold); the
 * cursor in the first column. */
void paper_state_init(paper_state *s, int ncols, int nhalf, double x0, double x1, double v0,
		      double v1, double xres);
/* A new size (a resized terminal): the zoom kept, the cursor kept on the
 * paper where it was. */
void paper_state_resize(paper_state *s, int ncols, int nhalf);
/* One step finer (dir > 0) or coarser (dir < 0) along x, the paper under
 * the cursor kept under it; coarser than the whole trace it does not go. */
void paper_zoom_x(paper_state *s, int dir);
/* The same down the screen, keeping v_about on its half-row. */
void paper_zoom_y(paper_state *s, int dir, double v_about);
/* Both axes back to the whole trace. */
void paper_fit(paper_state *s);
/* Moves the cursor dcols columns; past an edge the paper moves under it,
 * as far as the trace goes. */
void paper_move(paper_state *s, int dcols);
/* Moves the paper dhalf half-rows up the screen (negative: down), within
 * the full scale. */
void paper_pan_y(paper_state *s, int dhalf);
/* Puts the cursor on x, panning to it when it is off the view. */
void paper_goto(paper_state *s, double x);
/* The x at the middle of the cursor's column. */
double paper_cursor_x(const paper_state *s);

#endif
