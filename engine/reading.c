/* engine/reading.c - see reading.h. */
#include "reading.h"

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

lab_trace *trace_new(const char *name, size_t ncols, const char *const *cols)
{
	lab_trace *t = xcalloc(1, sizeof *t);

	t->name = xstrdup(name);
	t->ncols = ncols;
	t->cols = xcalloc(ncols, sizeof *t->cols);
	for (size_t i = 0; i < ncols; i++)
		t->cols[i] = xstrdup(cols[i]);
	return t;
}

void trace_free(lab_trace *t)
{
	if (!t)
		return;
	for (size_t i = 0; i < t->ncols; i++)
		free(t->cols[i]);
	free(t->cols);
	free(t->data);
	free(t->name);
	free(t);
}

lab_trace *trace_copy(const lab_trace *t)
{
	lab_trace *c = trace_new(t->name, t->ncols, (const char *const *)t->cols);

	c->nrows = c->cap = t->nrows;
	c->data = xmalloc(t->nrows * t->ncols * sizeof *c->data + 1);
	if (t->nrows)
		memcpy(c->data, t->data, t->nrows * t->ncols * sizeof *c->data);
	return c;
}

void trace_push(lab_trace *t, const double *row)
{
	if (t->nrows == t->cap) {
		t->cap = t->cap ? 2 * t->cap : 256;
		t->data = xrealloc(t->data, t->cap * t->ncols * sizeof *t->data);
	}
	/* A row is a couple of numbers, pushed every tick: a loop the compiler
	 * unrolls, not a call to memcpy. */
	for (size_t c = 0, at = t->nrows * t->ncols; c < t->ncols; c++)
		t->data[at + c] = row[c];
	t->nrows++;
}
