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

/* A table of samples: ncols named columns, nrows rows, stored row-major. */
typedef struct lab_trace {
	char *name;
	size_t ncols;
	char **cols;
	size_t nrows, cap;
	double *data;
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
static inline double trace_at(const lab_trace *t, size_t row, size_t col)
{
	return t->data[row * t->ncols + col];
}

#endif
