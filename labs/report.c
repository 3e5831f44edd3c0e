/* labs/report.c - see report.h. */
#include "report.h"

#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdio.h>

void jw_init(json_writer *w, strbuf *out)
{
	w->out = out;
	w->depth = 0;
	w->first[0] = 1;
}

static void jw_sep(json_writer *w)
{
	if (!w->first[w->depth])
		sb_addc(w->out, ',');
	w->first[w->depth] = 0;
}

static void jw_open(json_writer *w, char c)
{
	jw_sep(w);
	sb_addc(w->out, c);
	if (w->depth < 31)
		w->depth++;
	w->first[w->depth] = 1;
}

static void jw_close(json_writer *w, char c)
{
	if (w->depth > 0)
		w->depth--;
	sb_addc(w->out, c);
}

void jw_obj(json_writer *w)
{
	jw_open(w, '{');
}

void jw_obj_end(json_writer *w)
{
	jw_close(w, '}');
}

void jw_arr(json_writer *w)
{
	jw_open(w, '[');
}

void jw_arr_end(json_writer *w)
{
	jw_close(w, ']');
}

static void jw_quote(strbuf *out, const char *s)
{
	sb_addc(out, '"');
	for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
		if (*p == '"' || *p == '\\') {
			sb_addc(out, '\\');
			sb_addc(out, (char)*p);
		} else if (*p < 0x20) {
			sb_printf(out, "\\u%04x", *p);
		} else {
			sb_addc(out, (char)*p);
		}
	}
	sb_addc(out, '"');
}

void jw_key(json_writer *w, const char *key)
{
	jw_sep(w);
	jw_quote(w->out, key);
	sb_addc(w->out, ':');
	/* the value that follows needs no comma of its own */
	w->first[w->depth] = 1;
}

void jw_num(json_writer *w, double v)
{
	jw_sep(w);
	if (isfinite(v))
		sb_printf(w->out, "%.10g", v);
	else
		sb_add(w->out, "null");
}

void jw_int(json_writer *w, long v)
{
	jw_sep(w);
	sb_printf(w->out, "%ld", v);
}

void jw_str(json_writer *w, const char *s)
{
	jw_sep(w);
	jw_quote(w->out, s ? s : "");
}

void jw_null(json_writer *w)
{
	jw_sep(w);
	sb_add(w->out, "null");
}

void jw_knum(json_writer *w, const char *key, double v)
{
	jw_key(w, key);
	jw_num(w, v);
}

void jw_kint(json_writer *w, const char *key, long v)
{
	jw_key(w, key);
	jw_int(w, v);
}

void jw_kstr(json_writer *w, const char *key, const char *s)
{
	jw_key(w, key);
	jw_str(w, s);
}

void rp_cell(strbuf *out, double v, int width, int prec)
{
	if (isfinite(v))
		sb_printf(out, "%*.*f", width, prec, v);
	else
		sb_printf(out, "%*s", width, "-");
}

int rp_line_fit(const double *x, const double *y, size_t n, double *a, double *b, double *r2)
{
	double c00, c01, c11, sumsq, mean = 0, tss = 0;

	if (n < 2)
		return -1;
	for (size_t i = 1; i < n; i++)
		if (x[i] != x[0])
			goto distinct;
	return -1;
distinct:
	if (gsl_fit_linear(x, 1, y, 1, n, a, b, &c00, &c01, &c11, &sumsq))
		return -1;
	if (r2) {
		for (size_t i = 0; i < n; i++)
			mean += y[i] / (double)n;
		for (size_t i = 0; i < n; i++)
			tss += (y[i] - mean) * (y[i] - mean);
		*r2 = tss > 0 ? 1 - sumsq / tss : 1;
	}
	return 0;
}
