/* tui/paper_map.c - the paper view's geometry. See paper_map.h. */
#include "paper_map.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* A part in 10^9 of a step: what a value computed from steps may be off by
 * and still count as on the edge it was meant to be on. */
#define EDGE 1e-9

double paper_nice(double s, int dir)
{
	static const double mant[] = { 1, 2, 5 };
	int e = (int)floor(log10(s));
	double best = NAN;

	/* The series from a decade below s to a decade above holds every
	 * candidate. */
	for (int p = e - 1; p <= e + 1; p++)
		for (size_t k = 0; k < sizeof mant / sizeof *mant; k++) {
			double v = mant[k] * pow(10, p);

			if (dir > 0 && v > s * (1 + EDGE) && !(v >= best))
				best = v;
			if (dir < 0 && v < s * (1 - EDGE) && !(v <= best))
				best = v;
			if (dir == 0 && v <= s * (1 + EDGE) && !(v <= best))
				best = v;
		}
	return best;
}

int paper_cell(const paper_axis *a, double v)
{
	double c = floor((v - a->lo) / a->step + EDGE);

	return c < -1e6 ? -1000000 : c > 1e6 ? 1000000 : (int)c;
}

double paper_centre(const paper_axis *a, int i)
{
	return a->lo + ((double)i + 0.5) * a->step;
}

/* 1, 2 or 5: the leading digit of a value of the series. */
static int mantissa(double v)
{
	double m = v / pow(10, floor(log10(v) + EDGE));

	return m < 1.5 ? 1 : m < 3.5 ? 2 : 5;
}

void paper_rule_for(double step, int gap, paper_rule *r)
{
	double want = step * (gap > 0 ? gap : 1), cand[3];
	int m;

	r->major = paper_nice(want, 0);
	if (r->major < want * (1 - EDGE))
		r->major = paper_nice(r->major, 1);
	m = mantissa(r->major);
	/* The subdivisions a rule has: tenths and halves of a decimetre;
	 * of a 2, tenths and quarters; of a 5, tenths and fifths. */
	cand[0] = r->major / 10;
	cand[1] = r->major / (m == 2 ? 4 : 5);
	cand[2] = m == 1 ? r->major / 2 : 0;
	r->minor = 0;
	for (int i = 0; i < 3; i++)
		/* at most one a cell, and evenly spaced: on a step off the
		 * series (the whole trace) only every other cell or wider */
		if (cand[i] > 0 && cand[i] >= step * (1 - EDGE) &&
		    (fabs(cand[i] / step - floor(cand[i] / step + 0.5)) < 1e-6 ||
		     cand[i] >= 2 * step)) {
			r->minor = cand[i];
			break;
		}
	r->mid = m == 1 && r->minor > 0 && r->minor < r->major / 2 * (1 - EDGE) ? r->major / 2 : 0;
	r->decimals = (int)-floor(log10(r->major) + EDGE);
	if (r->decimals < 0)
		r->decimals = 0;
}

/* Puts ch in the cells of a where multiples of unit fall. */
static void mark_ticks(const paper_axis *a, double unit, char ch, char *out)
{
	double end = a->lo + a->n * a->step;

	if (unit <= 0)
		return;
	for (double k = ceil(a->lo / unit - EDGE); k * unit < end * (1 - EDGE) + EDGE * unit; k++) {
		int c = paper_cell(a, k * unit);

		if (c >= 0 && c < a->n)
			out[c] = ch;
	}
}

void paper_ticks(const paper_axis *a, const paper_rule *r, char *out)
{
	memset(out, ' ', (size_t)a->n);
	out[a->n] = '\0';
	mark_ticks(a, r->minor, '\'', out);
	mark_ticks(a, r->mid, '+', out);
	mark_ticks(a, r->major, '|', out);
}

void paper_label(const paper_rule *r, double v, char *buf, size_t size)
{
	/* What rounds to nothing is 0, not "-0". */
	if (fabs(v) < 0.5 * pow(10, -r->decimals))
		v = 0;
	snprintf(buf, size, "%.*f", r->decimals, v);
}

/* The first sample at or after x. */
static size_t first_at(const paper_src *s, double x)
{
	size_t a = 0, b = s->n;

	while (a < b) {
		size_t m = a + (b - a) / 2;

		if (s->x[m] < x)
			a = m + 1;
		else
			b = m;
	}
	return a;
}

/* Widens [*lo, *hi] by v. */
static void take(double v, int *any, double *lo, double *hi)
{
	if (!*any || v < *lo)
		*lo = v;
	if (!*any || v > *hi)
		*hi = v;
	*any = 1;
}

/* The line between samples i-1 and i at x, where the two are close enough
 * to be one stroke: a gap in the pen line stays a gap. */
static void take_between(const paper_src *s, size_t i, double x, double join, int *any, double *lo,
			 double *hi)
{
	double x0, x1;

	if (i == 0 || i >= s->n)
		return;
	x0 = s->x[i - 1];
	x1 = s->x[i];
	if (x1 <= x0 || x1 - x0 > join || x < x0 || x > x1)
		return;
	take(s->y[i - 1] + (s->y[i] - s->y[i - 1]) * (x - x0) / (x1 - x0), any, lo, hi);
}

static int bins_band(const lab_scope *sc, double xa, double xb, double *lo, double *hi)
{
	double w = sc->xspan / (double)sc->nbins, b0, b1;
	int any = 0;

	if (sc->nbins == 0 || !(w > 0))
		return 0;
	b0 = floor(xa / w + EDGE);
	b1 = ceil(xb / w - EDGE);
	if (b0 < 0)
		b0 = 0;
	if (b1 > (double)sc->nbins)
		b1 = (double)sc->nbins;
	for (size_t b = (size_t)b0; (double)b < b1; b++)
		if (sc->used[b]) {
			take(sc->lo[b], &any, lo, hi);
			take(sc->hi[b], &any, lo, hi);
		}
	return any;
}

int paper_band(const paper_src *s, double xa, double xb, double *lo, double *hi)
{
	double join;
	size_t i, k;
	int any = 0;

	if (s->bins)
		return bins_band(s->bins, xa, xb, lo, hi);
	if (s->n == 0)
		return 0;
	/* Samples further apart than four times their mean spacing are a
	 * gap the pen left (or a trace that stopped), not a stroke. */
	join = s->n > 1 ? 4 * (s->x[s->n - 1] - s->x[0]) / (double)(s->n - 1) : 0;
	i = first_at(s, xa);
	k = first_at(s, xb);
	for (size_t j = i; j < k; j++)
		take(s->y[j], &any, lo, hi);
	take_between(s, i, xa, join, &any, lo, hi);
	take_between(s, k, xb, join, &any, lo, hi);
	return any;
}

double paper_far(double lo, double hi)
{
	return fabs(hi) >= fabs(lo) ? hi : lo;
}

/* The cells of an axis placed so that value at stays in cell at_cell,
 * within [min, max]. A step of the series puts lo on a multiple of it, so
 * that a rule's ticks fall on cell edges; the whole trace's step starts at
 * min. */
static void place(paper_axis *a, double fit, double min, double max, double at, int at_cell)
{
	double span = a->n * a->step, lo_min, lo_max;

	if (a->step >= fit * (1 - EDGE)) {
		a->step = fit;
		a->lo = min;
		return;
	}
	lo_min = floor(min / a->step + EDGE) * a->step;
	lo_max = ceil((max - span) / a->step - EDGE) * a->step;
	if (lo_max < lo_min)
		lo_max = lo_min;
	a->lo = (floor(at / a->step + EDGE) - at_cell) * a->step;
	if (a->lo < lo_min)
		a->lo = lo_min;
	if (a->lo > lo_max)
		a->lo = lo_max;
}

/* The cursor's column back on the trace: never past either end of it. */
static void keep_cursor(paper_state *s)
{
	int first = paper_cell(&s->x, s->x0);
	/* the last cell that starts before the trace's end */
	int last = (int)ceil((s->x1 - s->x.lo) / s->x.step - EDGE) - 1;

	if (last > s->x.n - 1)
		last = s->x.n - 1;
	if (first < 0)
		first = 0;
	if (last < first)
		last = first;
	if (s->cur > last)
		s->cur = last;
	if (s->cur < first)
		s->cur = first;
}

static void fits(paper_state *s)
{
	s->xfit = (s->x1 - s->x0) / s->x.n;
	s->yfit = (s->v1 - s->v0) / s->y.n;
	if (s->xfine > s->xfit)
		s->xfine = s->xfit;
	if (s->yfine > s->yfit)
		s->yfine = s->yfit;
}

void paper_state_init(paper_state *s, int ncols, int nhalf, double x0, double x1, double v0,
		      double v1, double xres)
{
	memset(s, 0, sizeof *s);
	if (!(x1 > x0))
		x1 = x0 + 1;
	if (!(v1 > v0))
		v1 = v0 + 1;
	s->x0 = x0;
	s->x1 = x1;
	s->v0 = v0;
	s->v1 = v1;
	s->x.n = ncols > 1 ? ncols : 1;
	s->y.n = nhalf > 1 ? nhalf : 1;
	s->xfine = xres > 0 ? paper_nice(xres, 0) : (x1 - x0) / 1000;
	/* a thousandth of the full scale: finer than any pen line */
	s->yfine = paper_nice((v1 - v0) / 1000, 0);
	fits(s);
	paper_fit(s);
}

void paper_fit(paper_state *s)
{
	double xc = paper_cursor_x(s);

	if (!(s->x.step > 0))
		xc = s->x0;
	s->x.step = s->xfit;
	s->x.lo = s->x0;
	s->y.step = s->yfit;
	s->y.lo = s->v0;
	s->cur = paper_cell(&s->x, xc);
	keep_cursor(s);
}

void paper_state_resize(paper_state *s, int ncols, int nhalf)
{
	double xc = paper_cursor_x(s), vc = paper_centre(&s->y, s->y.n / 2);
	int xfitted = s->x.step >= s->xfit * (1 - EDGE), yfitted = s->y.step >= s->yfit * (1 - EDGE);

	s->x.n = ncols > 1 ? ncols : 1;
	s->y.n = nhalf > 1 ? nhalf : 1;
	fits(s);
	if (xfitted)
		s->x.step = s->xfit;
	if (yfitted)
		s->y.step = s->yfit;
	place(&s->x, s->xfit, s->x0, s->x1, xc, s->x.n / 2);
	place(&s->y, s->yfit, s->v0, s->v1, vc, s->y.n / 2);
	s->cur = paper_cell(&s->x, xc);
	keep_cursor(s);
}

/* The next step of a zoom: finer (dir > 0) down to fine, coarser up to the
 * whole trace's. */
static double zoom_step(double step, double fit, double fine, int dir)
{
	double next;

	if (dir > 0) {
		next = paper_nice(step, -1);
		return next < fine * (1 - EDGE) ? fine : next;
	}
	if (step >= fit * (1 - EDGE))
		return fit;
	next = paper_nice(step, 1);
	return next >= fit * (1 - EDGE) ? fit : next;
}

void paper_zoom_x(paper_state *s, int dir)
{
	double xc = paper_cursor_x(s);
	int at = s->cur;

	s->x.step = zoom_step(s->x.step, s->xfit, s->xfine, dir);
	place(&s->x, s->xfit, s->x0, s->x1, xc, at);
	s->cur = paper_cell(&s->x, xc);
	keep_cursor(s);
}

void paper_zoom_y(paper_state *s, int dir, double v_about)
{
	int at = paper_cell(&s->y, v_about);

	if (at < 0 || at >= s->y.n) {
		v_about = paper_centre(&s->y, s->y.n / 2);
		at = s->y.n / 2;
	}
	s->y.step = zoom_step(s->y.step, s->yfit, s->yfine, dir);
	place(&s->y, s->yfit, s->v0, s->v1, v_about, at);
}

void paper_move(paper_state *s, int dcols)
{
	long c = (long)s->cur + dcols;

	if (c < 0 || c >= s->x.n) {
		/* the paper moves so that where the cursor goes is at the
		 * edge it went past */
		double xt = paper_cursor_x(s) + (double)dcols * s->x.step;

		place(&s->x, s->xfit, s->x0, s->x1, xt, c < 0 ? 0 : s->x.n - 1);
		c = paper_cell(&s->x, xt);
		if (c < 0)
			c = 0;
		if (c >= s->x.n)
			c = s->x.n - 1;
	}
	s->cur = (int)c;
	keep_cursor(s);
}

void paper_pan_y(paper_state *s, int dhalf)
{
	int mid = s->y.n / 2;

	place(&s->y, s->yfit, s->v0, s->v1, paper_centre(&s->y, mid) + dhalf * s->y.step, mid);
}

void paper_goto(paper_state *s, double x)
{
	int c = paper_cell(&s->x, x);

	if (c < 0 || c >= s->x.n) {
		place(&s->x, s->xfit, s->x0, s->x1, x, s->x.n / 2);
		c = paper_cell(&s->x, x);
	}
	s->cur = c;
	keep_cursor(s);
}

double paper_cursor_x(const paper_state *s)
{
	return paper_centre(&s->x, s->cur);
}
