/*
 * labs/free_analysis.c - what the lab manual asks of the free-vibration
 * traces, done as a careful student does it with a rule and dividers:
 *
 *  - spring stiffness: least-squares line of load (N) against extension (m)
 *    from the static readings; K is its slope;
 *  - for every recorded trace: the peaks and troughs, found between
 *    crossings of the rest line (with a band as wide as the pen line, so
 *    the pen's scatter does not make false crossings) and placed by a
 *    least-squares parabola through the points near each (at least the
 *    three around the extreme sample, so that a fast bar on a slow drum,
 *    with only a few points a cycle, is still placed between them), which
 *    averages the line width out; the first half cycle (the hand release),
 *    a half cycle cut by the end of the paper and what was written while
 *    the drum was still speeding up (its x is not proportional to time)
 *    are skipped;
 *  - the damped wavelength on the paper is the slope of extremum position
 *    against half-cycle number, each extremum numbered from the one before
 *    by the gap between them, so a peak lost in a burn gap costs nothing;
 *    fd = v / s with the drum speed as set, as the student knows it; with
 *    fewer than FEW_POINTS points a cycle the swings cannot be placed and
 *    the case says so;
 *  - the log decrement is minus the slope of ln(peak-to-peak amplitude)
 *    against cycle number (peak-to-peak needs no rest line, which dry
 *    friction shifts), over all cycles and separately over the
 *    large-amplitude and small-amplitude halves.
 */
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "free.h"
#include "report.h"

#define G_ACC 9.81

int free_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

typedef struct spring_fit {
	int points;
	double K, r2;
} spring_fit;

/* Fewer points of the trace than this a cycle and a parabola cannot place
 * a swing: the case says why rather than give a frequency. */
#define FEW_POINTS 3.0

typedef struct free_case {
	const char *label;
	double M, b, I, K, wn_theory;
	double wd, delta, zeta, wn, zeta_large, zeta_small;
	double cycles;
	const char *why;  /* when the trace could not be read */
	char remark[120]; /* read, but with something left out: say what */
} free_case;

typedef struct extremum {
	double x, y;
	int sign; /* +1 peak, -1 trough */
} extremum;

static spring_fit fit_spring(const eng_session *s)
{
	spring_fit f = { 0, NAN, NAN };
	double *x = xcalloc(s->nreadings, sizeof *x), *y = xcalloc(s->nreadings, sizeof *y);
	double a, b;
	size_t n = 0;

	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		double load = reading_get(r, "load_kg", NAN), ext = reading_get(r, "ext_mm", NAN);

		/* A trace recorded with the hanger still loaded is a vibration
		 * case, not another point of the spring test. */
		if (isfinite(load) && isfinite(ext) && load > 0 && !reading_trace(r, "paper")) {
			x[n] = ext / 1000;
			y[n] = load * G_ACC;
			n++;
		}
	}
	f.points = (int)n;
	if (n >= 2 && rp_line_fit(x, y, n, &a, &b, &f.r2) == 0)
		f.K = b;
	free(x);
	free(y);
	return f;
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

static double zeta_of(double delta)
{
	return delta / sqrt(4 * M_PI * M_PI + delta * delta);
}

/* Log decrement from amplitudes a[i] at cycle numbers c[i]. */
static double decrement(const double *c, const double *a, size_t n)
{
	double *la, lc, slope;
	int rc;

	if (n < 2)
		return NAN;
	la = xmalloc(n * sizeof *la);
	for (size_t i = 0; i < n; i++)
		la[i] = log(a[i]);
	rc = rp_line_fit(c, la, n, &lc, &slope, NULL);
	free(la);
	return rc ? NAN : -slope;
}

static void read_trace(const lab_reading *r, const lab_trace *t, free_case *fc)
{
	int noisy = reading_get(r, "noise", 0) != 0 && reading_get(r, "ideal", 0) == 0;
	double v = reading_get(r, "drum", NAN), steady = reading_get(r, "drum_steady_mm", 0);
	double band = noisy ? 0.3 : 1e-4, floor_mm = noisy ? 0.5 : 0.01, spacing;
	extremum *e = NULL;
	size_t ne, na = 0, cx, cy;
	double *pos, *half, *amp, *cyc, s0, a0, slope;

	fc->cycles = 0;
	if (trace_columns(t, &cx, &cy)) {
		fc->why = "the trace has one column: it needs x_mm and y_mm";
		return;
	}
	if (!(v > 0)) {
		fc->why = "the drum was not turning";
		return;
	}
	if (!(steady >= 0))
		steady = 0;
	ne = find_extrema(t, cx, cy, band, floor_mm, steady, &e, &spacing);
	if (ne < 3) {
		fc->why = steady > 0 ? "too few swings on the paper once the drum was up to speed"
				     : "too few swings on the paper to measure";
		free(e);
		return;
	}
	if (steady > 0)
		snprintf(fc->remark, sizeof fc->remark,
			 "the drum was still speeding up for the first %.0f mm: not used", steady);
	/* Half-cycle numbers, each from the one before by the gap between
	 * them in units of the median gap: a peak lost in a burn gap counts
	 * two, and the median need only be right to a quarter of a half
	 * cycle, not to a fraction of the whole trace. */
	pos = xmalloc(ne * sizeof *pos);
	half = xmalloc(ne * sizeof *half);
	for (size_t i = 0; i + 1 < ne; i++)
		pos[i] = e[i + 1].x - e[i].x;
	gsl_sort(pos, 1, ne - 1);
	s0 = gsl_stats_median_from_sorted_data(pos, 1, ne - 1);
	half[0] = 0;
	for (size_t i = 0; i < ne; i++) {
		if (i > 0)
			half[i] = half[i - 1] + fmax(1, round((e[i].x - e[i - 1].x) / s0));
		pos[i] = e[i].x;
	}
	if (!(s0 > 0) || rp_line_fit(half, pos, ne, &a0, &slope, NULL) || !(slope > 0)) {
		fc->why = "the swings on the paper are not evenly spaced";
		goto done;
	}
	if (2 * slope < FEW_POINTS * spacing) {
		/* a period of a few points: no curve places a peak between them */
		fc->why = "fewer than 3 points of the trace a cycle: run the drum faster";
		goto done;
	}
	fc->wd = 2 * M_PI * v / (2 * slope);
	/* Peak-to-peak amplitude of each peak with the trough after it. */
	amp = xmalloc(ne * sizeof *amp);
	cyc = xmalloc(ne * sizeof *cyc);
	for (size_t i = 0; i + 1 < ne; i++)
		if (e[i].sign > 0 && e[i + 1].sign < 0 && half[i + 1] - half[i] == 1) {
			amp[na] = e[i].y - e[i + 1].y;
			cyc[na] = half[i] / 2;
			na++;
		}
	if (na < 2) {
		fc->why = "fewer than two whole cycles";
		free(amp);
		free(cyc);
		goto done;
	}
	fc->delta = decrement(cyc, amp, na);
	fc->zeta = zeta_of(fc->delta);
	fc->wn = fc->wd / sqrt(1 - fc->zeta * fc->zeta);
	fc->cycles = cyc[na - 1] - cyc[0];
	if (na >= 4) {
		size_t h = na / 2;

		fc->zeta_large = zeta_of(decrement(cyc, amp, h));
		fc->zeta_small = zeta_of(decrement(cyc + h, amp + h, na - h));
	}
	free(amp);
	free(cyc);
done:
	free(pos);
	free(half);
	free(e);
}

/* Which trace readings a later one of the same release stands for: a
 * student records again after the same release, and the later reading
 * holds the longer trace. One pass from the end with a set of the release
 * times seen, so the analysis stays linear in the number of readings. */
static unsigned char *superseded(const eng_session *s)
{
	unsigned char *later = xcalloc(s->nreadings + 1, 1);
	size_t cap = 16;
	double *set;
	unsigned char *used;

	while (cap < 2 * s->nreadings)
		cap *= 2;
	set = xmalloc(cap * sizeof *set);
	used = xcalloc(cap, 1);
	for (size_t i = s->nreadings; i-- > 0;) {
		const lab_reading *r = s->readings[i];
		double rt = reading_get(r, "release_t", NAN) + 0.0; /* -0 is 0 */
		uint64_t bits;
		size_t k;

		if (!isfinite(rt) || !reading_trace(r, "paper"))
			continue;
		memcpy(&bits, &rt, sizeof bits);
		bits ^= bits >> 29;
		bits *= 0xbf58476d1ce4e5b9u;
		bits ^= bits >> 32;
		for (k = (size_t)bits & (cap - 1); used[k] && set[k] != rt; k = (k + 1) & (cap - 1))
			;
		if (used[k])
			later[i] = 1;
		used[k] = 1;
		set[k] = rt;
	}
	free(set);
	free(used);
	return later;
}

static size_t gather(const eng_session *s, const spring_fit *sp, free_case **out)
{
	free_case *cs = NULL;
	size_t n = 0, cap = 0;
	unsigned char *later = superseded(s);

	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		const lab_trace *t = reading_trace(r, "paper");
		free_case fc = { 0 };
		double p[FREE_NPARAMS];

		if (!t || later[i])
			continue;
		fc.label = r->label;
		for (size_t k = 0; k < FREE_NPARAMS; k++)
			p[k] = reading_get(r, free_params[k].name, free_params[k].def);
		fc.M = p[FREE_M];
		fc.b = p[FREE_B];
		fc.I = p[FREE_MBAR] * p[FREE_L] * p[FREE_L] / 3 + p[FREE_M] * p[FREE_B] * p[FREE_B] +
		       p[FREE_MSTYLUS] * p[FREE_L] * p[FREE_L] +
		       p[FREE_MSPRING] * p[FREE_A] * p[FREE_A] / 3;
		/* The manual: K comes from the graph of the spring test. */
		fc.K = isfinite(sp->K) ? sp->K : p[FREE_K];
		fc.wn_theory = sqrt(fc.K * p[FREE_A] * p[FREE_A] / fc.I);
		fc.wd = fc.delta = fc.zeta = fc.wn = fc.zeta_large = fc.zeta_small = NAN;
		read_trace(r, t, &fc);
		if (n == cap) {
			cap = cap ? 2 * cap : 16;
			cs = xrealloc(cs, cap * sizeof *cs);
		}
		cs[n++] = fc;
	}
	free(later);
	*out = cs;
	return n;
}

static void write_json(const spring_fit *sp, const free_case *cs, size_t n, strbuf *out)
{
	json_writer w;

	jw_init(&w, out);
	jw_obj(&w);
	jw_kstr(&w, "lab", "free");
	if (sp->points > 0) {
		jw_key(&w, "spring");
		jw_obj(&w);
		jw_knum(&w, "K", sp->K);
		jw_kint(&w, "points", sp->points);
		jw_knum(&w, "r2", sp->r2);
		jw_obj_end(&w);
	}
	jw_key(&w, "cases");
	jw_arr(&w);
	for (size_t i = 0; i < n; i++) {
		const free_case *c = &cs[i];

		jw_obj(&w);
		jw_kstr(&w, "label", c->label);
		jw_knum(&w, "M", c->M);
		jw_knum(&w, "b", c->b);
		jw_knum(&w, "I", c->I);
		jw_knum(&w, "K", c->K);
		jw_knum(&w, "omega_n_theory", c->wn_theory);
		jw_knum(&w, "omega_d", c->wd);
		jw_knum(&w, "f_d", c->wd / (2 * M_PI));
		jw_knum(&w, "log_decrement", c->delta);
		jw_knum(&w, "zeta", c->zeta);
		jw_knum(&w, "omega_n", c->wn);
		jw_knum(&w, "difference_pct", 100 * (c->wn - c->wn_theory) / c->wn_theory);
		jw_knum(&w, "cycles", c->cycles);
		jw_knum(&w, "zeta_large_amplitude", c->zeta_large);
		jw_knum(&w, "zeta_small_amplitude", c->zeta_small);
		if (c->why)
			jw_kstr(&w, "note", c->why);
		if (c->remark[0])
			jw_kstr(&w, "remark", c->remark);
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_obj_end(&w);
}

static void write_text(const eng_session *s, const spring_fit *sp, const free_case *cs, size_t n,
		       strbuf *out)
{
	sb_add(out, "FREE VIBRATION: ANALYSIS OF THE READINGS\n\n");
	if (sp->points >= 2 && isfinite(sp->K))
		sb_printf(out, "Spring test: K = %.0f N/m, slope of load against extension through "
			       "%d points (r^2 = %.4f).\n\n",
			  sp->K, sp->points, sp->r2);
	else if (sp->points == 1)
		sb_add(out, "Spring test: one reading; a line needs two or more.\n\n");
	else
		sb_add(out, "Spring test: no readings (hang KG, then record); K as set is used.\n\n");
	if (n == 0) {
		sb_printf(out, "No traces yet: release MM, let the drum turn, then record. "
			       "(%zu readings in the session.)\n",
			  s->nreadings);
		return;
	}
	sb_add(out, "case          M     I       wn calc  fd     delta   nu      wn meas  diff\n");
	sb_add(out, "              kg    kg m^2  rad/s    Hz                     rad/s    %\n");
	for (size_t i = 0; i < n; i++) {
		const free_case *c = &cs[i];

		sb_printf(out, "%-12.12s", c->label);
		rp_cell(out, c->M, 5, 2);
		rp_cell(out, c->I, 8, 4);
		rp_cell(out, c->wn_theory, 8, 2);
		rp_cell(out, c->wd / (2 * M_PI), 7, 3);
		rp_cell(out, c->delta, 8, 4);
		rp_cell(out, c->zeta, 8, 4);
		rp_cell(out, c->wn, 8, 2);
		rp_cell(out, 100 * (c->wn - c->wn_theory) / c->wn_theory, 7, 1);
		sb_addc(out, '\n');
	}
	sb_add(out, "\nDamping ratio by amplitude (does nu depend on the size of the swing?)\n");
	sb_add(out, "case          cycles  nu large  nu small\n");
	for (size_t i = 0; i < n; i++) {
		const free_case *c = &cs[i];

		sb_printf(out, "%-12.12s", c->label);
		rp_cell(out, c->cycles, 8, 1);
		rp_cell(out, c->zeta_large, 10, 4);
		rp_cell(out, c->zeta_small, 10, 4);
		if (c->why)
			sb_printf(out, "   (%s)", c->why);
		else if (c->remark[0])
			sb_printf(out, "   (%s)", c->remark);
		sb_addc(out, '\n');
	}
	sb_add(out, "\nwn calc = sqrt(K a^2 / I); wn meas = wd / sqrt(1 - nu^2);\n"
		    "nu = delta / sqrt(4 pi^2 + delta^2); delta from peak-to-peak amplitudes.\n");
}

int free_analyze(const struct eng_session *s, int json, strbuf *out, char **cause)
{
	spring_fit sp = fit_spring(s);
	free_case *cs;
	size_t n = gather(s, &sp, &cs);

	(void)cause;
	if (json)
		write_json(&sp, cs, n, out);
	else
		write_text(s, &sp, cs, n, out);
	free(cs);
	return 0;
}
