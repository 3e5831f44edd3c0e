/* engine/reading.c - see reading.h. */
#include "reading.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

lab_reading *reading_new(long tick, const char *label)
{
	lab_reading *r = xcalloc(1, sizeof *r);

	r->tick = tick;
	r->label = xstrdup(label ? label : "");
	return r;
}

void reading_free(lab_reading *r)
{
	if (!r)
		return;
	for (size_t i = 0; i < r->nfields; i++) {
		free(r->fields[i].name);
		free(r->fields[i].text);
	}
	free(r->fields);
	for (size_t i = 0; i < r->ntraces; i++)
		trace_free(r->traces[i]);
	free(r->traces);
	free(r->label);
	free(r);
}

lab_reading *reading_copy(const lab_reading *r)
{
	lab_reading *c = reading_new(r->tick, r->label);

	for (size_t i = 0; i < r->nfields; i++) {
		if (r->fields[i].text)
			reading_text(c, r->fields[i].name, r->fields[i].text);
		else
			reading_num(c, r->fields[i].name, r->fields[i].value);
	}
	for (size_t i = 0; i < r->ntraces; i++)
		reading_add_trace(c, trace_copy(r->traces[i]));
	return c;
}

static lab_field *reading_slot(lab_reading *r, const char *name)
{
	for (size_t i = 0; i < r->nfields; i++)
		if (strcmp(r->fields[i].name, name) == 0)
			return &r->fields[i];
	r->fields = xrealloc(r->fields, (r->nfields + 1) * sizeof *r->fields);
	r->fields[r->nfields] = (lab_field){ .name = xstrdup(name) };
	return &r->fields[r->nfields++];
}

void reading_num(lab_reading *r, const char *name, double v)
{
	lab_field *f = reading_slot(r, name);

	free(f->text);
	f->text = NULL;
	f->value = v;
}

void reading_text(lab_reading *r, const char *name, const char *text)
{
	lab_field *f = reading_slot(r, name);

	free(f->text);
	f->text = xstrdup(text);
	f->value = 0;
}

const lab_field *reading_field(const lab_reading *r, const char *name)
{
	for (size_t i = 0; i < r->nfields; i++)
		if (strcmp(r->fields[i].name, name) == 0)
			return &r->fields[i];
	return NULL;
}

double reading_get(const lab_reading *r, const char *name, double dflt)
{
	const lab_field *f = reading_field(r, name);

	return f && !f->text ? f->value : dflt;
}

const char *reading_word(const lab_reading *r, const char *name)
{
	const lab_field *f = reading_field(r, name);

	return f ? f->text : NULL;
}

void reading_add_trace(lab_reading *r, lab_trace *t)
{
	trace_trim(t); /* a kept trace grows no more */
	r->traces = xrealloc(r->traces, (r->ntraces + 1) * sizeof *r->traces);
	r->traces[r->ntraces++] = t;
}

const lab_trace *reading_trace(const lab_reading *r, const char *name)
{
	for (size_t i = 0; i < r->ntraces; i++)
		if (strcmp(r->traces[i]->name, name) == 0)
			return r->traces[i];
	return NULL;
}

/*
 * Traces. A column on the grid keeps, for each row, the step count k of its
 * value less that of the row before, as a 16-bit number: a drum trace's
 * steps between ticks are a few thousand. A step outside +-32767 is ESC
 * followed by 32 bits, or by ESC32 and 64 bits. Every MARK_EVERY rows
 * mark[] says where a row starts and the k before it, so that any row is
 * found without reading the trace from its top.
 */
#define MARK_EVERY 64 /* a power of two */
#define CODE_MAX 14   /* bytes of the longest step: 2 + 4 + 8 */
#define ESC INT16_MIN
#define ESC32 INT32_MIN

typedef struct trace_mark {
	size_t at;      /* where the row's step starts in code */
	long long base; /* k of the row before (0 for the first) */
} trace_mark;

struct trace_col {
	unsigned char *code; /* on the grid: the rows' steps */
	size_t len, cap;
	trace_mark *mark; /* rows 0, MARK_EVERY, 2 MARK_EVERY ... */
	size_t nmark_cap;
	long long last; /* k of the last row */
	double *raw;    /* off the grid: every value; code and mark are gone */
	size_t raw_cap;
};

/* One step from p on; moves p past it. */
static long long read_step(const unsigned char **p)
{
	int16_t s;
	int32_t w;
	long long d;

	memcpy(&s, *p, sizeof s);
	*p += sizeof s;
	if (s != ESC)
		return s;
	memcpy(&w, *p, sizeof w);
	*p += sizeof w;
	if (w != ESC32)
		return w;
	memcpy(&d, *p, sizeof d);
	*p += sizeof d;
	return d;
}

/* k for v on the grid: exact, since a power of two scales without loss;
 * 0 when v is off it, not finite, too large, or -0 (which would read back
 * as +0). */
static int on_grid(double v, long long *k)
{
	double x = v * TRACE_GRID;

	if (!(fabs(x) < 0x1p52))
		return 0;
	*k = (long long)x;
	return (double)*k == x && !(*k == 0 && signbit(v));
}

/* Before row `row`, a multiple of MARK_EVERY: its mark, and room for the
 * next MARK_EVERY steps, so that put_code need look at neither. */
static void open_block(trace_col *c, size_t row)
{
	size_t m = row / MARK_EVERY;

	if (c->len + MARK_EVERY * CODE_MAX > c->cap) {
		c->cap = c->cap ? 2 * c->cap : 4 * MARK_EVERY * CODE_MAX;
		c->code = xrealloc(c->code, c->cap);
	}
	if (m == c->nmark_cap) {
		c->nmark_cap = c->nmark_cap ? 2 * c->nmark_cap : 8;
		c->mark = xrealloc(c->mark, c->nmark_cap * sizeof *c->mark);
	}
	c->mark[m] = (trace_mark){ c->len, c->last };
}

static void put_long_step(trace_col *c, long long d)
{
	int16_t s = ESC;
	int32_t w = d > INT32_MIN && d <= INT32_MAX ? (int32_t)d : ESC32;
	unsigned char *p = c->code + c->len;

	c->len += sizeof s + sizeof w + (w == ESC32 ? sizeof d : 0);
	memcpy(p, &s, sizeof s);
	memcpy(p + sizeof s, &w, sizeof w);
	if (w == ESC32)
		memcpy(p + sizeof s + sizeof w, &d, sizeof d);
}

/* Called for every column of every row a bench keeps as it runs (the drum
 * trace: every tick), so written to be cheap: open_block has made the
 * room, and the fields are updated before the bytes are stored, since a
 * store through a char pointer makes the compiler load again anything it
 * may have overwritten. */
static inline void put_code(trace_col *c, long long k)
{
	long long d = k - c->last;
	size_t at = c->len;

	c->last = k;
	if (d >= -INT16_MAX && d <= INT16_MAX) {
		int16_t s = (int16_t)d;

		c->len = at + sizeof s;
		memcpy(c->code + at, &s, sizeof s);
	} else {
		put_long_step(c, d);
	}
}

static void decode(const trace_col *c, size_t nrows, double *out, size_t stride)
{
	const unsigned char *p = c->code;
	long long k = 0;

	if (c->raw) {
		for (size_t r = 0; r < nrows; r++)
			out[r * stride] = c->raw[r];
		return;
	}
	for (size_t r = 0; r < nrows; r++) {
		k += read_step(&p);
		out[r * stride] = (double)k / TRACE_GRID;
	}
}

/* A value off the grid has come: the column becomes doubles from here on. */
static void to_raw(trace_col *c, size_t nrows)
{
	double *raw;

	c->raw_cap = nrows < 128 ? 256 : 2 * nrows;
	raw = xmalloc(c->raw_cap * sizeof *raw);
	decode(c, nrows, raw, 1);
	free(c->code);
	free(c->mark);
	c->code = NULL;
	c->mark = NULL;
	c->len = c->cap = c->nmark_cap = 0;
	c->raw = raw;
}

static void put_raw(trace_col *c, size_t row, double v)
{
	if (row == c->raw_cap) {
		c->raw_cap *= 2;
		c->raw = xrealloc(c->raw, c->raw_cap * sizeof *c->raw);
	}
	c->raw[row] = v;
}

lab_trace *trace_new(const char *name, size_t ncols, const char *const *cols)
{
	lab_trace *t = xcalloc(1, sizeof *t);

	t->name = xstrdup(name);
	t->ncols = ncols;
	t->cols = xcalloc(ncols, sizeof *t->cols);
	t->col = xcalloc(ncols, sizeof *t->col);
	for (size_t i = 0; i < ncols; i++)
		t->cols[i] = xstrdup(cols[i]);
	return t;
}

void trace_free(lab_trace *t)
{
	if (!t)
		return;
	for (size_t i = 0; i < t->ncols; i++) {
		free(t->cols[i]);
		free(t->col[i].code);
		free(t->col[i].mark);
		free(t->col[i].raw);
	}
	free(t->cols);
	free(t->col);
	free(t->name);
	free(t);
}

static void *copy_of(const void *p, size_t n)
{
	return p ? memcpy(xmalloc(n), p, n) : NULL;
}

lab_trace *trace_copy(const lab_trace *t)
{
	lab_trace *c = trace_new(t->name, t->ncols, (const char *const *)t->cols);
	size_t nmark = (t->nrows + MARK_EVERY - 1) / MARK_EVERY;

	c->nrows = t->nrows;
	for (size_t i = 0; i < t->ncols; i++) {
		const trace_col *from = &t->col[i];
		trace_col *to = &c->col[i];

		to->last = from->last;
		if (from->raw) {
			to->raw_cap = t->nrows ? t->nrows : 1;
			to->raw = copy_of(from->raw, to->raw_cap * sizeof *to->raw);
		} else if (from->code) {
			to->len = to->cap = from->len;
			to->code = copy_of(from->code, from->len);
			to->nmark_cap = nmark;
			to->mark = copy_of(from->mark, nmark * sizeof *to->mark);
		}
	}
	c->trimmed = 1;
	return c;
}

void trace_trim(lab_trace *t)
{
	size_t nmark = (t->nrows + MARK_EVERY - 1) / MARK_EVERY;

	for (size_t i = 0; i < t->ncols; i++) {
		trace_col *c = &t->col[i];

		if (c->raw && t->nrows && c->raw_cap > t->nrows) {
			c->raw_cap = t->nrows;
			c->raw = xrealloc(c->raw, c->raw_cap * sizeof *c->raw);
		} else if (c->code && c->cap > c->len) {
			c->cap = c->len;
			c->code = xrealloc(c->code, c->cap);
			c->nmark_cap = nmark;
			c->mark = xrealloc(c->mark, nmark * sizeof *c->mark);
		}
	}
	t->trimmed = 1;
}

/* A trimmed trace pushed to again: room for the rest of its last block. */
static void untrim(lab_trace *t)
{
	size_t rest = (MARK_EVERY - t->nrows % MARK_EVERY) % MARK_EVERY;

	for (size_t i = 0; i < t->ncols; i++) {
		trace_col *c = &t->col[i];

		if (!c->raw && rest) {
			c->cap = c->len + rest * CODE_MAX;
			c->code = xrealloc(c->code, c->cap);
		}
	}
	t->trimmed = 0;
}

/* Marks row r where one is due, in every column still on the grid. */
static void mark_row(lab_trace *t, size_t r)
{
	if (t->trimmed)
		untrim(t);
	if ((r & (MARK_EVERY - 1)) == 0)
		for (size_t i = 0; i < t->ncols; i++)
			if (!t->col[i].raw)
				open_block(&t->col[i], r);
}

void trace_push(lab_trace *t, const double *row)
{
	size_t nc = t->ncols, r = t->nrows;

	mark_row(t, r);
	for (size_t i = 0; i < nc; i++) {
		trace_col *c = &t->col[i];
		long long k;

		if (!c->raw && on_grid(row[i], &k)) {
			put_code(c, k);
			continue;
		}
		if (!c->raw)
			to_raw(c, r);
		put_raw(c, r, row[i]);
	}
	t->nrows = r + 1;
}

void trace_push_grid(lab_trace *t, const long long *row)
{
	size_t nc = t->ncols, r = t->nrows;

	mark_row(t, r);
	for (size_t i = 0; i < nc; i++) {
		trace_col *c = &t->col[i];

		if (c->raw)
			put_raw(c, r, (double)row[i] / TRACE_GRID);
		else
			put_code(c, row[i]);
	}
	t->nrows = r + 1;
}

double trace_at(const lab_trace *t, size_t row, size_t col)
{
	const trace_col *c = &t->col[col];
	const trace_mark *m;
	const unsigned char *p;
	long long k;

	if (c->raw)
		return c->raw[row];
	m = &c->mark[row / MARK_EVERY];
	p = c->code + m->at;
	k = m->base;
	for (size_t r = row & ~(size_t)(MARK_EVERY - 1); r <= row; r++)
		k += read_step(&p);
	return (double)k / TRACE_GRID;
}

void trace_column(const lab_trace *t, size_t col, double *out)
{
	decode(&t->col[col], t->nrows, out, 1);
}

double *trace_values(const lab_trace *t)
{
	double *v = xmalloc(t->nrows * t->ncols * sizeof *v + 1);

	for (size_t i = 0; i < t->ncols; i++)
		decode(&t->col[i], t->nrows, v + i, t->ncols);
	return v;
}

size_t trace_bytes(const lab_trace *t)
{
	size_t n = t->ncols * sizeof *t->col;

	for (size_t i = 0; i < t->ncols; i++)
		n += t->col[i].cap + t->col[i].nmark_cap * sizeof(trace_mark) +
		     t->col[i].raw_cap * sizeof(double);
	return n;
}
