/*
 * engine/reading.h - what a bench keeps when the user records: named numbers,
 * a few named words (an oil, a coupling state) and optional traces.
 *
 * A reading is lab-neutral so that the session file, the `readings` table
 * and CSV export handle every bench the same way; each lab's analysis looks
 * fields up by name.
 */
#ifndef ENG_READING_H
#define ENG_READING_H

#include <stddef.h>

typedef struct lab_field {
	char *name;
	double value; /* numeric fields */
	char *text;   /* word fields: NULL for a number */
} lab_field;

/*
 * A table of samples: ncols named columns, nrows rows.
 *
 * A column whose values all lie on the grid of TRACE_GRID steps a unit (a
 * drum trace kept to 2^-13 mm, whole numbers, halves) is kept as the
 * differences between neighbouring rows in that many steps, two bytes
 * each where they fit, not as doubles: a 300 mm drum trace at 50 mm/s then
 * holds 25 kB, not the 95 kB of its doubles, and a lab of a hundred fits
 * in a few megabytes. The first value off the grid (or not finite, or -0)
 * turns the column into plain doubles. Either way every value reads back with the bits it
 * was pushed with, so what is written, exported and analysed is unchanged.
 */
#define TRACE_GRID 8192.0 /* steps a unit: 2^13, the grid sb_add_double spells exactly */

typedef struct trace_col trace_col; /* how one column is kept: reading.c */

typedef struct lab_trace {
	char *name;
	size_t ncols;
	char **cols;
	size_t nrows;
	trace_col *col; /* ncols of them */
	int trimmed;    /* its storage fits it exactly: see trace_trim */
} lab_trace;

typedef struct lab_reading {
	long tick; /* simulated time it was taken, in ticks of LAB_DT */
	char *label;
	size_t nfields;
	lab_field *fields;
	size_t ntraces;
	lab_trace **traces;
} lab_reading;

lab_reading *reading_new(long tick, const char *label);
void reading_free(lab_reading *r);
lab_reading *reading_copy(const lab_reading *r);
void reading_num(lab_reading *r, const char *name, double v);
void reading_text(lab_reading *r, const char *name, const char *text);
/* Looks a field up; NULL when absent. */
const lab_field *reading_field(const lab_reading *r, const char *name);
/* Numeric field or `dflt` when absent or a word. */
double reading_get(const lab_reading *r, const char *name, double dflt);
const char *reading_word(const lab_reading *r, const char *name);
/* Attaches t (the reading owns it afterwards). */
void reading_add_trace(lab_reading *r, lab_trace *t);
const lab_trace *reading_trace(const lab_reading *r, const char *name);

lab_trace *trace_new(const char *name, size_t ncols, const char *const *cols);
void trace_free(lab_trace *t);
lab_trace *trace_copy(const lab_trace *t);
void trace_push(lab_trace *t, const double *row);
/* A row of values given as whole steps of the grid, k / TRACE_GRID each
 * (|k| < 2^52): what a bench that rounds its points to the grid pushes,
 * without the test each double needs. */
void trace_push_grid(lab_trace *t, const long long *row);
/* Gives the storage a trace holds beyond its rows back to the allocator
 * (reading_add_trace does, for a trace that is complete); it may still be
 * pushed to. */
void trace_trim(lab_trace *t);
/* One value. Rows are found from a mark every 64 rows, so a walk over the
 * whole trace is better done with trace_column or trace_values. */
double trace_at(const lab_trace *t, size_t row, size_t col);
/* Column col, all nrows values, into out. */
void trace_column(const lab_trace *t, size_t col, double *out);
/* Every value, row-major (nrows x ncols), in a new array: free it. */
double *trace_values(const lab_trace *t);
/* Bytes the trace holds beyond its names: for the memory checks. */
size_t trace_bytes(const lab_trace *t);

#endif
