/*
 * engine/lab.c - what every bench shares of the lab interface: its
 * parameters typed and spelled, its actions found by name, its scopes'
 * bins filled, its schematic's struct carried in the view.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "lab.h"

const char *const lab_off_on[] = { "0", "1", NULL };

void lab_scope_put(lab_scope *s, double x, double y)
{
	size_t bin = x > 0 ? (size_t)(x / s->xspan * (double)s->nbins) : 0;

	if (bin >= s->nbins)
		bin = s->nbins - 1;
	if (!s->used[bin]) {
		s->used[bin] = 1;
		s->lo[bin] = s->hi[bin] = (float)y;
	} else if (y < s->lo[bin]) {
		s->lo[bin] = (float)y;
	} else if (y > s->hi[bin]) {
		s->hi[bin] = (float)y;
	}
	s->head = bin;
}

void lab_scope_over(lab_scope *s, double x, double y)
{
	size_t bin = x > 0 ? (size_t)(x / s->xspan * (double)s->nbins) : 0;

	if (bin >= s->nbins)
		bin = s->nbins - 1;
	if (!s->over_used[bin]) {
		s->over_used[bin] = 1;
		s->over_lo[bin] = s->over_hi[bin] = (float)y;
	} else if (y < s->over_lo[bin]) {
		s->over_lo[bin] = (float)y;
	} else if (y > s->over_hi[bin]) {
		s->over_hi[bin] = (float)y;
	}
}

void lab_art_copy_in(lab_art *a, const void *p, size_t size)
{
	/* lab_art_put checks the size at build time; a call of its own is
	 * checked here */
	if (size > LAB_ART_MAX)
		eng_fatal("a schematic's struct of %zu bytes is larger than LAB_ART_MAX", size);
	memcpy(a->u.bytes, p, size);
	a->size = size;
}

int lab_art_copy_out(const lab_art *a, void *p, size_t size)
{
	if (a->size != size) {
		memset(p, 0, size);
		return -1;
	}
	memcpy(p, a->u.bytes, size);
	return 0;
}

int lab_param_index(const lab_ops *lab, const char *name)
{
	for (size_t i = 0; i < lab->nparams; i++)
		if (strcmp(lab->params[i].name, name) == 0)
			return (int)i;
	return -1;
}

int lab_action_index(const lab_ops *lab, const char *name)
{
	for (size_t i = 0; i < lab->nactions; i++)
		if (strcmp(lab->actions[i].name, name) == 0)
			return (int)i;
	return -1;
}

int lab_answer_index(const lab_ops *lab, const char *name)
{
	for (size_t i = 0; i < lab->nanswers; i++)
		if (strcmp(lab->answers[i].name, name) == 0)
			return (int)i;
	return -1;
}

void lab_param_format(const lab_param *p, double value, strbuf *out)
{
	if (p->kind == LAB_CHOICE && p->choices) {
		size_t n = 0;

		while (p->choices[n])
			n++;
		if (value >= 0 && (size_t)value < n) {
			sb_add(out, p->choices[(size_t)value]);
			return;
		}
	}
	if (p->kind == LAB_SWITCH) {
		sb_add(out, value != 0 ? "1" : "0");
		return;
	}
	/* The log and the session file spell values with this, so it must
	 * read back as the same double: 0.123456789012345 typed is replayed
	 * as that, not as ten digits of it. */
	sb_add_double(out, value);
}

int lab_param_parse(const lab_param *p, const char *text, double *value, char **cause)
{
	double v;

	if (p->kind == LAB_CHOICE) {
		strbuf names;

		for (size_t i = 0; p->choices && p->choices[i]; i++)
			if (strcmp(p->choices[i], text) == 0) {
				*value = (double)i;
				return 0;
			}
		sb_init(&names);
		for (size_t i = 0; p->choices && p->choices[i]; i++)
			sb_printf(&names, "%s%s", i ? ", " : "", p->choices[i]);
		*cause = xasprintf("%s is one of %s, not '%.40s'", p->name, names.s, text);
		sb_free(&names);
		return -1;
	}
	/* A dimensionless value has no unit to print, nor a space for it. */
	if (parse_double(text, &v)) {
		*cause = xasprintf("%s takes a number from %g to %g%s%s, not '%.40s'", p->name, p->min,
				   p->max, *p->unit ? " " : "", p->unit, text);
		return -1;
	}
	if (p->kind == LAB_SWITCH && v != 0 && v != 1) {
		*cause = xasprintf("%s is a switch: 0 or 1, not '%.40s'", p->name, text);
		return -1;
	}
	if (v < p->min || v > p->max) {
		*cause = xasprintf("%s must be from %g to %g%s%s; %.40s is out of range", p->name,
				   p->min, p->max, *p->unit ? " " : "", p->unit, text);
		return -1;
	}
	*value = v;
	return 0;
}

double lab_full_scale(double v, double least)
{
	double d;

	if (!(v > least))
		v = least;
	d = pow(10, floor(log10(v)));
	return v <= d ? d : v <= 2 * d ? 2 * d : v <= 5 * d ? 5 * d : 10 * d;
}
