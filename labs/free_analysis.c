/*
 * labs/free_analysis.c - what the lab manual asks of the free-vibration
 * traces, done as a careful student does it with a rule and dividers:
 *
 *  - spring stiffness: least-squares line of load (N) against extension (m)
 *    from the static readings; K is its slope;
 *  - for every recorded trace: the peaks and troughs, found between
 *    crossings of the rest line (with a band as wide as the pen line, so
 *    the pen's scatter does not make false crossings) and placed by a
 *    least-squares parabola through the points near each, which averages
 *    the line width out; the first half cycle (the hand release) and a
 *    half cycle cut by the end of the paper are skipped;
 *  - the damped wavelength on the paper is the slope of extremum position
 *    against half-cycle number, so a peak lost in a burn gap costs nothing;
 *    fd = v / s with the drum speed as set, as the student knows it;
 *  - the log decrement is minus the slope of ln(peak-to-peak amplitude)
 *    against cycle number (peak-to-peak needs no rest line, which dry
 *    friction shifts), over all cycles and separately over the
 *    large-amplitude and small-amplitude halves.
 */
#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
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

typedef struct free_case {
	const char *label;
	double M, b, I, K, wn_theory;
	double wd, delta, zeta, wn, zeta_large, zeta_small;
	double cycles;
	const char *why; /* when the trace could not be read */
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

/* Peak (or trough) of the samples [lo, hi) by a parabola through the
 * points within w of the extreme sample. */
static int place_extremum(const double *x, const double *y, size_t lo, size_t hi, int sign,
			  extremum *e)
{
	size_t best = lo, n = 0;
	double w, X[4096], Y[4096], c0, c1, c2;

	for (size_t i = lo; i < hi; i++)
		if (sign * y[i] > sign * y[best])
			best = i;
	w = 0.15 * (x[hi - 1] - x[lo]);
	for (size_t i = lo; i < hi && n < 4096; i++)
		if (fabs(x[i] - x[best]) <= w) {
			X[n] = x[i] - x[best];
			Y[n] = y[i];
			n++;
		}
	if (n < 3 || best == lo || best == hi - 1) {
		e->x = x[best];
		e->y = y[best];
		e->sign = sign;
		return n >= 1 ? 0 : -1;
	}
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
			goto sample;
		c0 = (t0 * (s2 * s4 - s3 * s3) - s1 * (t1 * s4 - s3 * t2) + s2 * (t1 * s3 - s2 * t2)) /
		     det;
		c1 = (s0 * (t1 * s4 - t2 * s3) - t0 * (s1 * s4 - s3 * s2) + s2 * (s1 * t2 - t1 * s2)) /
		     det;
		c2 = (s0 * (s2 * t2 - s3 * t1) - s1 * (s1 * t2 - s3 * t0) + t0 * (s1 * s3 - s2 * s2)) /
		     det;
		if (sign * c2 >= 0 || fabs(c1 / (2 * c2)) > w)
			goto sample;
		e->x = x[best] - c1 / (2 * c2);
		e->y = c0 - c1 * c1 / (4 * c2);
		e->sign = sign;
		return 0;
	}
sample:
	e->x = x[best];
	e->y = y[best];
	e->sign = sign;
	return 0;
}

/* Splits the trace at crossings of the rest line and places one extremum in
 * every whole half cycle. Returns how many. */
static size_t find_extrema(const lab_trace *t, double band, double floor_mm, extremum **out)
{
	size_t n = t->nrows, ne = 0, start = 0;
	double *x = xmalloc(n * sizeof *x + 1), *y = xmalloc(n * sizeof *y + 1);
	extremum *e = NULL;
	int state = 0, first = 1;

	for (size_t i = 0; i < n; i++) {
		x[i] = trace_at(t, i, 0);
		y[i] = trace_at(t, i, 1);
	}
	for (size_t i = 0; i < n; i++) {
		int now = y[i] > band ? 1 : y[i] < -band ? -1 : state;

		if (now != state) {
			if (state != 0 && !first) {
				extremum ex;

				if (place_extremum(x, y, start, i, state, &ex) == 0 &&
				    fabs(ex.y) > floor_mm) {
					e = xrealloc(e, (ne + 1) * sizeof *e);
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
	double v = reading_get(r, "drum", NAN);
	double band = noisy ? 0.3 : 1e-4, floor_mm = noisy ? 0.5 : 0.01;
	extremum *e;
	size_t ne = find_extrema(t, band, floor_mm, &e), na = 0;
	double *pos, *half, *amp, *cyc, s0, a0, slope;

	fc->cycles = 0;
	if (!(v > 0)) {
		fc->why = "the drum was not turning";
		free(e);
		return;
	}
	if (ne < 3) {
		fc->why = "too few swings on the paper to measure";
		free(e);
		return;
	}
	/* Half-cycle numbers from the spacing, robust to a peak lost in a
	 * burn gap: the median gap between neighbours is half a wavelength. */
	pos = xmalloc(ne * sizeof *pos);
	half = xmalloc(ne * sizeof *half);
	for (size_t i = 0; i + 1 < ne; i++)
		pos[i] = e[i + 1].x - e[i].x;
	gsl_sort(pos, 1, ne - 1);
	s0 = gsl_stats_median_from_sorted_data(pos, 1, ne - 1);
	for (size_t i = 0; i < ne; i++) {
		pos[i] = e[i].x;
		half[i] = round((e[i].x - e[0].x) / s0);
	}
	if (rp_line_fit(half, pos, ne, &a0, &slope, NULL) || !(slope > 0)) {
		fc->why = "the swings on the paper are not evenly spaced";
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

static size_t gather(const eng_session *s, const spring_fit *sp, free_case **out)
{
	free_case *cs = NULL;
	size_t n = 0;

	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		const lab_trace *t = reading_trace(r, "paper");
		free_case fc = { 0 };
		double p[FREE_NPARAMS];

		if (!t)
			continue;
		/* Recorded again after the same release: the later reading
		 * holds the longer trace and stands for the case. */
		{
			double rt = reading_get(r, "release_t", NAN);
			int later = 0;

			for (size_t j = i + 1; j < s->nreadings && isfinite(rt); j++)
				if (reading_get(s->readings[j], "release_t", NAN) == rt &&
				    reading_trace(s->readings[j], "paper"))
					later = 1;
			if (later)
				continue;
		}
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
		cs = xrealloc(cs, (n + 1) * sizeof *cs);
		cs[n++] = fc;
	}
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
