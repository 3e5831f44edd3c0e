/* labs/report.c - see report.h. */
#include "report.h"

#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/text.h"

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

/* The one JSON string writer (engine/text.h): RFC 8259 escapes, and valid
 * UTF-8 whatever a label in the session file holds. */
static void jw_quote(strbuf *out, const char *s)
{
	sb_add_json_string(out, s, strlen(s));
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

void jw_bool(json_writer *w, int v)
{
	jw_sep(w);
	sb_add(w->out, v ? "true" : "false");
}

void jw_exact(json_writer *w, double v)
{
	jw_sep(w);
	if (isfinite(v))
		sb_add_double(w->out, v);
	else
		sb_add(w->out, "null");
}

void jw_kbool(json_writer *w, const char *key, int v)
{
	jw_key(w, key);
	jw_bool(w, v);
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
	if (isfinite(v) && fabs(v) < 0.5 * pow(10, -prec))
		v = 0; /* a reading of -0.4 deg is "0", not "-0" */
	if (isfinite(v))
		sb_printf(out, "%*.*f", width, prec, v);
	else
		sb_printf(out, "%*s", width, "-");
}

void rp_wrap(strbuf *out, const char *text, int width, int indent)
{
	int col = 0, words = 0; /* words already on this line */

	if (indent < 0 || indent >= width)
		indent = 0;
	text += strspn(text, " ");
	while (*text) {
		size_t len = strcspn(text, " ");
		int n = (int)len;

		if (words && col + 1 + n > width) {
			sb_printf(out, "\n%*s", indent, "");
			col = indent;
			words = 0;
		}
		if (words) {
			sb_addc(out, ' ');
			col++;
		}
		if (n > width - col)
			n = width - col;
		sb_addn(out, text, (size_t)n);
		col += n;
		words++;
		text += len;
		text += strspn(text, " ");
	}
	sb_addc(out, '\n');
}

void rp_wrapf(strbuf *out, int width, int indent, const char *fmt, ...)
{
	strbuf t;
	va_list ap;

	sb_init(&t);
	va_start(ap, fmt);
	sb_vprintf(&t, fmt, ap);
	va_end(ap);
	rp_wrap(out, t.s, width, indent);
	sb_free(&t);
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

/* ------------------------------------------------------------------ graphs */

#define RP_WIDTH 78
#define RP_HEIGHT 16
#define RP_OVERLAP '*'
#define RP_JOIN '.'

/* Heckbert's nice numbers: the step rounded to 1, 2 or 5 times a power of
 * ten, so tick labels are short and easy to read off. */
double rp_nice_step(double span, int n)
{
	double raw, mag, f;

	if (!(span > 0) || !isfinite(span) || n < 1)
		return 1;
	raw = span / n;
	mag = pow(10, floor(log10(raw)));
	f = raw / mag;
	return (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10) * mag;
}

/* One axis: the range drawn, the tick step and the first tick. */
typedef struct rp_axis {
	double lo, hi, step, first;
	int prec; /* decimals of the tick labels */
} rp_axis;

typedef struct rp_grid {
	int w, h;     /* plotting area, cells */
	char *cell;   /* h rows of w */
	int *owner;   /* series whose marker is in the cell, -1 for none */
	int overlaps; /* a cell holds markers of two series */
} rp_grid;

static void rp_extent(const rp_plot_spec *sp, int want_x, double *lo, double *hi)
{
	*lo = INFINITY;
	*hi = -INFINITY;
	for (size_t i = 0; i < sp->nseries; i++) {
		const rp_series *s = &sp->series[i];

		for (size_t k = 0; k < s->n; k++) {
			double v = want_x ? s->x[k] : s->y[k];

			if (isfinite(s->x[k]) && isfinite(s->y[k])) {
				*lo = fmin(*lo, v);
				*hi = fmax(*hi, v);
			}
		}
	}
	/* the rules should be seen, so they widen the range too */
	for (size_t i = 0; i < sp->nrules; i++)
		if (sp->rules[i].vertical == want_x && isfinite(sp->rules[i].at)) {
			*lo = fmin(*lo, sp->rules[i].at);
			*hi = fmax(*hi, sp->rules[i].at);
		}
}

/* The range and ticks of one axis; 0, or -1 when there is nothing to show. */
static int rp_axis_make(const rp_plot_spec *sp, int want_x, int nticks, rp_axis *a)
{
	double gmin = want_x ? sp->xmin : sp->ymin, gmax = want_x ? sp->xmax : sp->ymax;
	double gstep = want_x ? sp->xstep : sp->ystep;
	int given = isfinite(gmin) && isfinite(gmax) && gmin < gmax;

	if (given) {
		a->lo = gmin;
		a->hi = gmax;
	} else {
		rp_extent(sp, want_x, &a->lo, &a->hi);
		if (!(a->lo <= a->hi))
			return -1;
		if (a->hi - a->lo <= 1e-12 * fmax(1, fabs(a->hi))) {
			/* one value: a span around it, so it lands mid-axis */
			double d = a->lo != 0 ? 0.1 * fabs(a->lo) : 1;

			a->lo -= d;
			a->hi += d;
		}
	}
	a->step = gstep > 0 ? gstep : rp_nice_step(a->hi - a->lo, nticks);
	if (!given) {
		a->lo = floor(a->lo / a->step + 1e-9) * a->step;
		a->hi = ceil(a->hi / a->step - 1e-9) * a->step;
	}
	a->first = ceil(a->lo / a->step - 1e-9) * a->step;
	a->prec = a->step >= 1 ? 0 : (int)ceil(-log10(a->step) - 1e-9);
	if (a->prec > 9)
		a->prec = 9;
	return 0;
}

/* Cell of v on an axis of n cells, -1 when outside it. */
static int rp_cell_of(const rp_axis *a, double v, int n)
{
	double f = (v - a->lo) / (a->hi - a->lo) * (n - 1);

	if (!isfinite(f) || f < -0.5 || f > n - 0.5)
		return -1;
	return (int)lround(f);
}

static int rp_col(const rp_axis *ax, const rp_grid *g, double x)
{
	return rp_cell_of(ax, x, g->w);
}

static int rp_row(const rp_axis *ay, const rp_grid *g, double y)
{
	int r = rp_cell_of(ay, y, g->h);

	return r < 0 ? -1 : g->h - 1 - r; /* row 0 is the top */
}

/* Ticks are counted, not stepped to, so rounding cannot add or lose one;
 * a step far too fine for the axis is capped rather than drawn solid. */
static int rp_nticks(const rp_axis *a)
{
	double n = floor((a->hi - a->first) / a->step + 1e-9) + 1;

	return n < 0 ? 0 : n > 100 ? 100 : (int)n;
}

static double rp_tick(const rp_axis *a, int k)
{
	return a->first + k * a->step;
}

static void rp_tick_label(char *buf, size_t size, const rp_axis *a, double v)
{
	if (fabs(v) < 1e-9 * a->step)
		v = 0; /* no "-0.0" */
	snprintf(buf, size, "%.*f", a->prec, v);
}

static void rp_rules(rp_grid *g, const rp_plot_spec *sp, const rp_axis *ax, const rp_axis *ay)
{
	for (size_t i = 0; i < sp->nrules; i++) {
		const rp_rule *r = &sp->rules[i];

		if (r->vertical) {
			int c = rp_col(ax, g, r->at);

			for (int y = 0; c >= 0 && y < g->h; y++)
				g->cell[y * g->w + c] = r->mark;
		} else {
			int y = rp_row(ay, g, r->at);

			for (int c = 0; y >= 0 && c < g->w; c++)
				g->cell[y * g->w + c] = r->mark;
		}
	}
}

/* A straight line of ch between two points, in cell units so that a steep
 * flank is as solid as a flat one; cells outside the area are dropped. */
static void rp_segment(rp_grid *g, const rp_axis *ax, const rp_axis *ay, double x0, double y0,
		       double x1, double y1, char ch)
{
	double c0 = (x0 - ax->lo) / (ax->hi - ax->lo) * (g->w - 1);
	double c1 = (x1 - ax->lo) / (ax->hi - ax->lo) * (g->w - 1);
	double r0 = (y0 - ay->lo) / (ay->hi - ay->lo) * (g->h - 1);
	double r1 = (y1 - ay->lo) / (ay->hi - ay->lo) * (g->h - 1);
	double len = fmax(fabs(c1 - c0), fabs(r1 - r0));
	int steps = (int)fmin(ceil(len), 4.0 * (g->w + g->h));

	for (int k = 0; k <= steps; k++) {
		double t = steps ? (double)k / steps : 0;
		long c = lround(c0 + t * (c1 - c0)), r = lround(r0 + t * (r1 - r0));

		if (c >= 0 && c < g->w && r >= 0 && r < g->h)
			g->cell[(g->h - 1 - r) * g->w + c] = ch;
	}
}

static void rp_lines(rp_grid *g, const rp_plot_spec *sp, const rp_axis *ax, const rp_axis *ay)
{
	for (size_t i = 0; i < sp->nseries; i++) {
		const rp_series *s = &sp->series[i];
		char ch = s->style == RP_TRACE ? s->mark : RP_JOIN;

		if (s->style == RP_MARKS)
			continue;
		for (size_t k = 0; k < s->n; k++) {
			if (!isfinite(s->x[k]) || !isfinite(s->y[k]))
				continue;
			if (k + 1 < s->n && isfinite(s->x[k + 1]) && isfinite(s->y[k + 1]))
				rp_segment(g, ax, ay, s->x[k], s->y[k], s->x[k + 1], s->y[k + 1],
					   ch);
			else
				rp_segment(g, ax, ay, s->x[k], s->y[k], s->x[k], s->y[k], ch);
		}
	}
}

static void rp_markers(rp_grid *g, const rp_plot_spec *sp, const rp_axis *ax, const rp_axis *ay)
{
	for (size_t i = 0; i < sp->nseries; i++) {
		const rp_series *s = &sp->series[i];

		if (s->style == RP_TRACE)
			continue;
		for (size_t k = 0; k < s->n; k++) {
			int c = rp_col(ax, g, s->x[k]), r = rp_row(ay, g, s->y[k]), at;

			if (c < 0 || r < 0 || !isfinite(s->x[k]) || !isfinite(s->y[k]))
				continue;
			at = r * g->w + c;
			if (g->owner[at] >= 0 && g->owner[at] != (int)i) {
				g->cell[at] = RP_OVERLAP;
				g->overlaps = 1;
			} else if (g->owner[at] < 0) {
				g->cell[at] = s->mark;
				g->owner[at] = (int)i;
			}
		}
	}
}

/* Adds s, cut to what is left of a line of width columns. */
static void rp_addcut(strbuf *out, const char *s, int *used, int width)
{
	int n = (int)strlen(s);

	if (n > width - *used)
		n = width - *used;
	if (n > 0) {
		sb_addn(out, s, (size_t)n);
		*used += n;
	}
}

static void rp_line_of(strbuf *out, const char *s, int width)
{
	int used = 0;

	rp_addcut(out, s, &used, width);
	sb_addc(out, '\n');
}

/* The x axis line and the tick labels under it; lm columns of margin. */
static void rp_xaxis(strbuf *out, const rp_grid *g, const rp_axis *ax, int lm, int width)
{
	char *axis = xmalloc((size_t)(lm + g->w) + 2), *labels = xmalloc((size_t)width + 1);
	int last = -1;

	memset(axis, ' ', (size_t)lm);
	memset(axis + lm, '-', (size_t)g->w);
	axis[lm - 1] = '+';
	axis[lm + g->w] = '\0';
	memset(labels, ' ', (size_t)width);
	labels[width] = '\0';
	for (int k = 0; k < rp_nticks(ax); k++) {
		double v = rp_tick(ax, k);
		int c = rp_col(ax, g, v), at, n;
		char buf[32];

		if (c < 0)
			continue;
		axis[lm + c] = '+';
		rp_tick_label(buf, sizeof buf, ax, v);
		n = (int)strlen(buf);
		at = lm + c - n / 2;
		if (at + n > width)
			at = width - n;
		if (at < 0 || at <= last + 1)
			continue; /* would run into the label before */
		memcpy(labels + at, buf, (size_t)n);
		last = at + n - 1;
	}
	labels[last + 1] = '\0';
	rp_line_of(out, axis, width);
	rp_line_of(out, labels, width);
	free(axis);
	free(labels);
}

static void rp_rows(strbuf *out, const rp_grid *g, const rp_axis *ay, int lw, int width)
{
	char *line = xmalloc((size_t)(lw + 2 + g->w) + 1);
	int *tick = xcalloc((size_t)g->h, sizeof *tick);
	char (*lab)[32] = xcalloc((size_t)g->h, sizeof *lab);

	for (int k = 0; k < rp_nticks(ay); k++) {
		double v = rp_tick(ay, k);
		int r = rp_row(ay, g, v);

		if (r >= 0) {
			tick[r] = 1;
			rp_tick_label(lab[r], sizeof lab[r], ay, v);
		}
	}
	for (int r = 0; r < g->h; r++) {
		int n = snprintf(line, (size_t)lw + 2, "%*s ", lw, tick[r] ? lab[r] : "");

		line[n] = tick[r] ? '+' : '|';
		memcpy(line + n + 1, g->cell + r * g->w, (size_t)g->w);
		n += 1 + g->w;
		while (n > 0 && line[n - 1] == ' ')
			n--; /* no trailing blanks */
		line[n] = '\0';
		rp_line_of(out, line, width);
	}
	free(line);
	free(tick);
	free(lab);
}

/* The widest y tick label: it sets the left margin. */
static int rp_label_width(const rp_axis *ay)
{
	int w = 1;

	for (int k = 0; k < rp_nticks(ay); k++) {
		char buf[32];

		rp_tick_label(buf, sizeof buf, ay, rp_tick(ay, k));
		if ((int)strlen(buf) > w)
			w = (int)strlen(buf);
	}
	return w;
}

/* "o none  + tellus  x vitrea  * two at one place", wrapped at width. */
static void rp_legend(strbuf *out, const rp_plot_spec *sp, int overlaps, int width)
{
	strbuf line;
	size_t nitems = sp->nseries + sp->nrules + 1;

	sb_init(&line);
	for (size_t i = 0; i < nitems; i++) {
		char mark;
		const char *label;
		char *item;

		if (i < sp->nseries) {
			mark = sp->series[i].mark;
			label = sp->series[i].label;
		} else if (i < sp->nseries + sp->nrules) {
			mark = sp->rules[i - sp->nseries].mark;
			label = sp->rules[i - sp->nseries].label;
		} else {
			mark = RP_OVERLAP;
			label = overlaps ? "two or more at one place" : NULL;
		}
		if (!label)
			continue;
		item = xasprintf("%c %s", mark, label);
		if (line.len > 0 && (int)(line.len + 2 + strlen(item)) > width) {
			rp_line_of(out, line.s, width);
			sb_clear(&line);
		}
		if (line.len > 0)
			sb_add(&line, "  ");
		sb_add(&line, item);
		free(item);
	}
	if (line.len > 0)
		rp_line_of(out, line.s, width);
	sb_free(&line);
}

void rp_plot(strbuf *out, const rp_plot_spec *sp)
{
	int width = sp->width > 0 ? sp->width : RP_WIDTH;
	int height = sp->height > 1 ? sp->height : RP_HEIGHT;
	rp_axis ax, ay;
	rp_grid g;
	int lw;

	if (sp->title)
		rp_line_of(out, sp->title, width);
	if (rp_axis_make(sp, 0, height >= 12 ? height / 4 : 3, &ay) ||
	    rp_axis_make(sp, 1, 6, &ax)) {
		rp_line_of(out, "(no points to plot)", width);
		return;
	}
	lw = rp_label_width(&ay);
	g.w = width - lw - 2;
	if (g.w < 2)
		g.w = 2;
	g.h = height;
	g.cell = xmalloc((size_t)(g.w * g.h));
	g.owner = xmalloc((size_t)(g.w * g.h) * sizeof *g.owner);
	memset(g.cell, ' ', (size_t)(g.w * g.h));
	for (int i = 0; i < g.w * g.h; i++)
		g.owner[i] = -1;
	g.overlaps = 0;
	rp_rules(&g, sp, &ax, &ay);
	rp_lines(&g, sp, &ax, &ay);
	rp_markers(&g, sp, &ax, &ay);
	if (sp->ylabel)
		rp_line_of(out, sp->ylabel, width);
	rp_rows(out, &g, &ay, lw, width);
	rp_xaxis(out, &g, &ax, lw + 2, width);
	if (sp->xlabel) {
		int n = (int)strlen(sp->xlabel), at = lw + 2 + (g.w - n) / 2;
		char *line = xasprintf("%*s%s", at > 0 ? at : 0, "", sp->xlabel);

		rp_line_of(out, line, width);
		free(line);
	}
	rp_legend(out, sp, g.overlaps, width);
	free(g.cell);
	free(g.owner);
}
