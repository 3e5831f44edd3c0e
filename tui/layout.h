/*
 * tui/layout.h - the bench screen's geometry that depends on the bench:
 * how its parameters fill the controls pane, and where its scopes go. No
 * curses here, so it is tested on its own (tests/unit/test_tui_layout.c).
 *
 * Controls. The pane beside the schematic lists every parameter, "name
 * value unit", in as many columns (at most CTL_MAX_COLS) as its height
 * needs; when those would not hold them all, the pane grows down into the
 * scopes' room, leaving them SCOPE_MIN_H rows. The columns leave the
 * schematic a third of the width. A bench with more parameters than that
 * still holds (the ceiling is 48) shows as many as fit and, in the next
 * row, how many more there are ("+12 more: params"): none is dropped
 * without a word, and none drawn past the pane.
 *
 * Scopes. Every scope the bench has goes in the region under the
 * schematic, across the full width: in rows of as many side by side as
 * suits the region, each row sharing its width out evenly, one blank
 * column between neighbours. A trace wants width (time runs across it) and
 * a few rows (its band is drawn to half a row). Of the ways to put n scopes
 * in rows, the grid takes the one that gives each the most of both,
 * counting rows up to SCOPE_ENOUGH_ROWS and columns up to
 * SCOPE_ENOUGH_COLS, beyond which more adds little, among those that give
 * every scope SCOPE_MIN_H by SCOPE_MIN_W; a tie goes to fewer side by side.
 * So at 80x24, where the region is 7 rows, two scopes sit side by side (6
 * rows of band each, not 2); on a terminal twice as tall they stack at full
 * width. Every scope always gets a cell, however small the region.
 */
#ifndef TUI_LAYOUT_H
#define TUI_LAYOUT_H

#include <stddef.h>

#include "../engine/lab.h"

#define PANE_MIN_H   11 /* the schematic's height, heading row included */
#define CTL_MAX_COLS 4
#define CTL_VALUE_W  6 /* a parameter's value column */
#define CTL_GAP      2 /* between columns of controls */

typedef struct controls_fit {
	int pane_h; /* the pane's rows, the heading's included */
	int ncols;  /* columns of controls */
	int rows;   /* parameters to a column */
	int shown;  /* parameters with a row; when that is fewer than all, the
		     * row after the last says how many more */
	int width;  /* the columns they take */
	int colx[CTL_MAX_COLS], namew[CTL_MAX_COLS]; /* each column's start and
						      * its names' width */
} controls_fit;

/* The controls of lab in a pane of pane_h rows (at most mid, the rows
 * between the title and the readouts) on a screen cols wide, leaving the
 * schematic beside them art_w columns where fewer columns of controls can
 * (0: the schematic asks for none). */
void controls_fit_in(controls_fit *f, const lab_ops *lab, int pane_h, int mid, int cols,
		     int art_w);

#define SCOPE_GAP         1  /* columns between scopes side by side */
#define SCOPE_MIN_H       3  /* a label row and two band rows */
#define SCOPE_MIN_W       16 /* room for a label and a trace */
#define SCOPE_ENOUGH_ROWS 8  /* band rows beyond which a scope gains little */
#define SCOPE_ENOUGH_COLS 160

typedef struct scope_cell {
	int y, x, h, w;
} scope_cell;

/* Lays n scopes out in the region (y, x, h, w), filling cells[0 .. n-1] in
 * reading order; returns how many side by side a full row holds (0 when n
 * is 0). */
int scope_grid(size_t n, int y, int x, int h, int w, scope_cell *cells);

#endif
