/*
 * labs/free_peaks.c - the peaks and troughs of a free-vibration trace, read
 * as a careful student reads them off the paper (labs/free.md, "Analysis"):
 *
 *  - the trace is split at crossings of the rest line, with a band as wide
 *    as the pen line so that the pen's scatter makes no false crossings;
 *  - each extreme is placed by a least-squares parabola through the points
 *    near it (at least the three around the extreme sample, so that a fast
 *    bar on a slow drum, with only a few points a cycle, is still placed
 *    between them), which averages the line width out;
 *  - the first half cycle (the hand release), a half cycle cut by the end
 *    of the paper and what was written while the drum was still speeding
 *    up (its x is not proportional to time) are skipped, and so are swings
 *    inside the line's own scatter;
 *  - each extreme is numbered by half cycles from the one before, by the
 *    gap between them in median gaps, so a peak lost in a burn gap costs
 *    nothing; the number keeps the parity the signs give (a peak and a
 *    trough are an odd number of half cycles apart), so that every peak
 *    and the trough after it share a cycle.
 *
 * One reader serves the analysis (free_analysis.c) and lab_free.peaks, so
 * the decrement the analysis reports is fitted to the peaks the student is
 * shown.
 */
#include "free_peaks.h"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report.h"

/* Fewer points of the trace than this a cycle and a parabola cannot place
 * a swing: the reader says why rather than give peaks. */
#define FEW_POINTS 3.0

typedef struct extremum {
	double x, y;
	size_t row; /* the sample nearest x */
	int sign;   /* +1 peak, -1 trough */
} extremum;

/* The row of x[] (n_all of them, ascending) nearest x0, from row best. */
static size_t nearest_row(const double *x, size_t n_all, size_t best, double x0)
{
	while (best > 0 && fabs(x[best - 1] - x0) < fabs(x[best] - x0))
		best--;
	while (best + 1 < n_all && fabs(x[best + 1] - x0) < fabs(x[best] - x0))
		best++;
	return best;
}

/* Peak (or trough) of the samples [lo, hi) of x, y (n samples in all) by a
 * parabola through the points within w of the extreme sample, and at least
 * through the extreme sample and its two neighbours, which may lie just
 * outside the half cycle: with a few points a cycle, the peak falls
 * between samples and only the curve through them places it. */
static int place_extremum(const double *x, const double *y, size_t n_all, size_t lo, size_t hi,
			  int sign, extremum *e)
{
	size_t best = lo, n = 0, from, to;
	double w, X[4096], Y[4096], c0, c1, c2;

	for (size_t i = lo; i < hi; i++)
		if (sign * y[i] > sign * y[best])
			best = i;
	e->x = x[best];
	e->y = y[best];
	e->row = best;
	e->sign = sign;
	if (best == 0 || best + 1 >= n_all)
		return 0; /* the end of the trace: no curve through it */
	w = 0.15 * (x[hi - 1] - x[lo]);
	w = fmax(w, fmax(x[best] - x[best - 1], x[best + 1] - x[best]));
	from = best;
	while (from > 0 && x[best] - x[from - 1] <= w)
		from--;
	to = best + 1;
	while (to < n_all && x[to] - x[best] <= w)
		to++;
	for (size_t i = from; i < to && n < 4096; i++) {
		X[n] = x[i] - x[best];
		Y[n] = y[i];
		n++;
	}
	if (n < 3)
		return 0;
	{
		/* normal equations of y = c0 + c1 X + c2 X^2 */
		double s0 = (double)n, s1 = 0, s2 = 0, s3 = 0, s4 = 0, t0 = 0, t1 = 0, t2 = 0, det;

		for (size_t i = 0; i < n; i++) {
			double p = X[i], p2 = p * p;

			s1 += p;
			s2 += p2;
			s3 += p2 * p;
			s4 += p2 * p2;
			t0 += Y[i];
			t1 += Y[i] * p;
			t2 += Y[i] * p2;
		}
		det = s0 * (s2 * s4 - s3 * s3) - s1 * (s1 * s4 - s3 * s2) + s2 * (s1 * s3 - s2 * s2);
		if (fabs(det) < 1e-300)
			return 0;
		c0 = (t0 * (s2 * s4 - s3 * s3) - s1 * (t1 * s4 - s3 * t2) + s2 * (t1 * s3 - s2 * t2)) /
		     det;
		c1 = (s0 * (t1 * s4 - t2 * s3) - t0 * (s1 * s4 - s3 * s2) + s2 * (s1 * t2 - t1 * s2)) /
		     det;
		c2 = (s0 * (s2 * t2 - s3 * t1) - s1 * (s1 * t2 - s3 * t0) + t0 * (s1 * s3 - s2 * s2)) /
		     det;
		if (sign * c2 >= 0 || fabs(c1 / (2 * c2)) > w)
			return 0; /* no vertex near the sample: keep the sample */
		e->x = x[best] - c1 / (2 * c2);
		e->y = c0 - c1 * c1 / (4 * c2);
		e->row = nearest_row(x, n_all, best, e->x);
		return 0;
	}
}

/* The columns of a paper trace: x_mm and y_mm by name, else the first two.
 * -1 when it has no two columns to read. */
static int trace_columns(const lab_trace *t, size_t *cx, size_t *cy)
{
	int fx = -1, fy = -1;

	for (size_t c = 0; c < t->ncols; c++) {
		if (fx < 0 && strcmp(t->cols[c], "x_mm") == 0)
			fx = (int)c;
		if (fy < 0 && strcmp(t->cols[c], "y_mm") == 0)
			fy = (int)c;
	}
	if (fx < 0 || fy < 0) {
		if (t->ncols < 2)
			return -1;
		fx = 0;
		fy = 1;
	}
	*cx = (size_t)fx;
	*cy = (size_t)fy;
	return 0;
}

/* Splits the trace at crossings of the rest line and places one extremum in
 * every whole half cycle that starts at x_from or later. Returns how many;
 * *spacing is the median distance between neighbouring points. */
static size_t find_extrema(const lab_trace *t, size_t cx, size_t cy, double band, double floor_mm,
			   double x_from, extremum **out, double *spacing)
{
	size_t n = t->nrows, ne = 0, cap = 0, start = 0;
	double *x = xmalloc(n * sizeof *x + 1), *y = xmalloc(n * sizeof *y + 1);
	extremum *e = NULL;
	int state = 0, first = 1;

	trace_column(t, cx, x);
	trace_column(t, cy, y);
	for (size_t i = 0; i < n; i++) {
		int now = y[i] > band ? 1 : y[i] < -band ? -1 : state;

		if (now != state) {
			if (state != 0 && !first && x[start] >= x_from) {
				extremum ex;

				if (place_extremum(x, y, n, start, i, state, &ex) == 0 &&
				    fabs(ex.y) > floor_mm) {
					if (ne == cap) {
						cap = cap ? 2 * cap : 64;
						e = xrealloc(e, cap * sizeof *e);
					}
					e[ne++] = ex;
				}
			}
			if (state != 0)
				first = 0; /* the release's half cycle is behind us */
			state = now;
			start = i;
		}
	}
	/* the last half cycle is cut by the end of the paper: not used */
	*spacing = NAN;
	if (n >= 2) {
		/* x is no longer needed: its gaps, sorted, give the median */
		for (size_t i = 0; i + 1 < n; i++)
			x[i] = x[i + 1] - x[i];
		gsl_sort(x, 1, n - 1);
		*spacing = gsl_stats_median_from_sorted_data(x, 1, n - 1);
	}
	free(x);
	free(y);
	*out = e;
	return ne;
}

/* Half cycles from an extreme of sign s0 to the next, of sign s1, gap
 * apart on paper of median gap s: the nearest whole number of them with
 * the parity the signs give (odd between a peak and a trough), at least 1. */
static long half_cycles(double gap, double s, int s0, int s1)
{
	double q = gap / s;
	long n = lround(q), odd = s0 != s1;

	if ((n & 1) != odd)
		n += q > (double)n ? 1 : -1;
	while (n < 1)
		n += 2;
	return n;
}

void free_read_trace(const lab_reading *r, const lab_trace *t, free_read *fr)
{
	int noisy = reading_get(r, "noise", 0) != 0 && reading_get(r, "ideal", 0) == 0;
	double v = reading_get(r, "drum", NAN), steady = reading_get(r, "drum_steady_mm", 0);
	double band = noisy ? 0.3 : 1e-4, floor_mm = noisy ? 0.5 : 0.01, spacing, s0, a0, slope;
	extremum *e = NULL;
	size_t ne, cx, cy;
	double *pos = NULL, *half = NULL;
	long *h = NULL, first_peak;

	memset(fr, 0, sizeof *fr);
	fr->half_mm = NAN;
	if (trace_columns(t, &cx, &cy)) {
		fr->why = "the trace has one column: it needs x_mm and y_mm";
		return;
	}
	if (!(v > 0)) {
		fr->why = "the drum was not turning";
		return;
	}
	if (!(steady >= 0))
		steady = 0;
	ne = find_extrema(t, cx, cy, band, floor_mm, steady, &e, &spacing);
	if (ne < 3) {
		fr->why = steady > 0 ? "too few swings on the paper once the drum was up to speed"
				     : "too few swings on the paper to measure";
		free(e);
		return;
	}
	pos = xmalloc(ne * sizeof *pos);
	half = xmalloc(ne * sizeof *half);
	h = xmalloc(ne * sizeof *h);
	for (size_t i = 0; i + 1 < ne; i++)
		pos[i] = e[i + 1].x - e[i].x;
	gsl_sort(pos, 1, ne - 1);
	s0 = gsl_stats_median_from_sorted_data(pos, 1, ne - 1);
	if (!(s0 > 0)) {
		fr->why = "the swings on the paper are not evenly spaced";
		goto done;
	}
	h[0] = 0;
	for (size_t i = 0; i < ne; i++) {
		if (i > 0)
			h[i] = h[i - 1] + half_cycles(e[i].x - e[i - 1].x, s0, e[i - 1].sign, e[i].sign);
		half[i] = (double)h[i];
		pos[i] = e[i].x;
	}
	if (rp_line_fit(half, pos, ne, &a0, &slope, NULL) || !(slope > 0)) {
		fr->why = "the swings on the paper are not evenly spaced";
		goto done;
	}
	if (2 * slope < FEW_POINTS * spacing) {
		/* a period of a few points: no curve places a peak between them */
		fr->why = "fewer than 3 points of the trace a cycle: run the drum faster";
		goto done;
	}
	fr->half_mm = slope;
	/* Cycle 1 is the first peak's; a peak and the trough after it share
	 * one, so a trough before the first peak (the first swing back after
	 * a pull down) is in cycle 0. */
	first_peak = e[0].sign > 0 ? h[0] : h[0] + 1;
	fr->peaks = xmalloc(ne * sizeof *fr->peaks);
	for (size_t i = 0; i < ne; i++) {
		long from = (e[i].sign > 0 ? h[i] : h[i] - 1) - first_peak; /* even */

		fr->peaks[i] = (lab_peak){ .row = e[i].row,
					   .x = e[i].x,
					   .y = e[i].y,
					   .sign = e[i].sign,
					   .cycle = (int)(from / 2 + 1) };
	}
	fr->n = ne;
done:
	free(pos);
	free(half);
	free(h);
	free(e);
}

size_t free_peaks(const lab_reading *r, size_t k, lab_peak *out, size_t max)
{
	free_read fr;
	size_t n;

	if (!r || k >= r->ntraces || strcmp(r->traces[k]->name, "paper") != 0)
		return 0;
	free_read_trace(r, r->traces[k], &fr);
	n = fr.n;
	if (out && max)
		memcpy(out, fr.peaks, (n < max ? n : max) * sizeof *out);
	free(fr.peaks);
	return n;
}
