/*
 * tui/scope.h - draws any lab_scope (a drum of paper, a CRO, a chart
 * recorder) in a region of the screen.
 *
 * The lab keeps its scope as bins of minimum and maximum; each screen column
 * takes a few bins and is drawn as the vertical band from their lowest to
 * their highest point, like a pen on paper, to half a row. Only the columns
 * whose band changed are drawn again, so a trace being written costs the
 * terminal a few cells a frame however long it is.
 */
#ifndef TUI_SCOPE_H
#define TUI_SCOPE_H

#include "../labs/lab.h"

typedef struct tui_scope {
	int y, x, h, w; /* the region: a label row, then the band rows */
	int valid;      /* 0: draw everything next time */
	int cols, x0;   /* trace columns in use and where they start */
	size_t nbins;
	double ymin, ymax;
	int head;       /* column of the pen marker drawn, -1 none */
	short lo[LAB_SCOPE_BINS], hi[LAB_SCOPE_BINS]; /* half-rows drawn; lo -1: none */
} tui_scope;

/* Puts the scope in a region; everything is drawn at the next scope_draw. */
void scope_place(tui_scope *c, int y, int x, int h, int w);
void scope_invalidate(tui_scope *c);
void scope_draw(tui_scope *c, const lab_scope *s);

#endif
