/*
 * labs/servo_fit.c - the servo bench's frequency-response mathematics
 * (labs/servo_fit.h): pure functions of the points they are given.
 *
 * The fit's cost is the relative complex misfit G(j w)/H - 1, not G - H:
 * a sweep spans 40 dB and more, and G - H would let the few loud
 * low-frequency points decide everything while the resonance and the
 * roll-off above it, which is what eq (5) is fitted for, count for nothing.
 * For a small misfit G/H - 1 is ln(G/H), that is the gain misfit in nepers
 * plus j times the phase misfit in radians, so every point of the Bode plot
 * weighs alike. The parameters are fitted as logarithms, which keeps them
 * positive and of one scale.
 */
#include "servo_fit.h"

#include <complex.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/util.h"

#define SF_DEG (180 / M_PI)

static double sf_w(double freq_hz)
{
	return 2 * M_PI * freq_hz;
}

static double complex sf_h(const sf_point *p)
{
	double a = pow(10, p->gain_db / 20), ph = p->phase_deg / SF_DEG;

	return a * cos(ph) + I * a * sin(ph);
}

/* Into (-180, 180]. */
static double sf_wrap180(double deg)
{
	deg = fmod(deg, 360);
	if (deg > 180)
		deg -= 360;
	if (deg <= -180)
		deg += 360;
	return deg;
}

sf_point sf_point_of(double freq_hz, double re, double im)
{
	sf_point p = { freq_hz, 20 * log10(hypot(re, im)), atan2(im, re) * SF_DEG };

	return p;
}

void sf_unwrap(double *phase_deg, size_t n)
{
	double shift;

	for (size_t i = 1; i < n; i++)
		phase_deg[i] = phase_deg[i - 1] + sf_wrap180(phase_deg[i] - phase_deg[i - 1]);
	if (n == 0)
		return;
	shift = sf_wrap180(phase_deg[0]) - phase_deg[0];
	for (size_t i = 0; i < n; i++)
		phase_deg[i] += shift;
}

/* The points as every function wants them, or -1 with *why. */
static int sf_check(const sf_point *pt, size_t n, size_t min, const char **why)
{
	static char need[64];

	if (!pt || n < min) {
		snprintf(need, sizeof need, "needs at least %zu points", min);
		*why = need;
		return -1;
	}
	for (size_t i = 0; i < n; i++) {
		if (!isfinite(pt[i].freq_hz) || !isfinite(pt[i].gain_db) ||
		    !isfinite(pt[i].phase_deg)) {
			*why = "a point has a frequency, gain or phase that is not a number";
			return -1;
		}
		if (pt[i].freq_hz <= 0) {
			*why = "a point has a frequency that is not positive";
			return -1;
		}
		if (i > 0 && pt[i].freq_hz <= pt[i - 1].freq_hz) {
			*why = "the points are not in increasing frequency, one a frequency";
			return -1;
		}
	}
	return 0;
}

/* The unwrapped phases of the points (free). */
static double *sf_phases(const sf_point *pt, size_t n)
{
	double *ph = xmalloc(n * sizeof *ph);

	for (size_t i = 0; i < n; i++)
		ph[i] = pt[i].phase_deg;
	sf_unwrap(ph, n);
	return ph;
}

/* ------------------------------------------------------------- eq (5) */

static double complex sf_eq5_g(const sf_eq5 *g, double w)
{
	double complex s = I * w;

	return g->K / ((1 + s / g->omega_1) *
		       (1 + 2 * g->zeta * s / g->omega_n + s * s / (g->omega_n * g->omega_n)));
}

sf_point sf_eq5_at(const sf_eq5 *g, double freq_hz)
{
	double w = sf_w(freq_hz), u = w / g->omega_n;
	sf_point p = { freq_hz, 20 * log10(cabs(sf_eq5_g(g, w))), 0 };

	/* atan2 of the second-order factor's lag runs 0..180 continuously */
	p.phase_deg = -(atan(w / g->omega_1) + atan2(2 * g->zeta * u, 1 - u * u)) * SF_DEG;
	return p;
}

double sf_eq5_cost(const sf_eq5 *g, const sf_point *pt, size_t n)
{
	double sum = 0;

	for (size_t i = 0; i < n; i++) {
		double complex e = sf_eq5_g(g, sf_w(pt[i].freq_hz)) / sf_h(&pt[i]) - 1;

		sum += creal(e) * creal(e) + cimag(e) * cimag(e);
	}
	return sum;
}

typedef struct sf_data {
	size_t n;
	const double *w;
	const double complex *h;
} sf_data;

static sf_eq5 sf_eq5_of(const gsl_vector *x)
{
	sf_eq5 g = { exp(gsl_vector_get(x, 0)), exp(gsl_vector_get(x, 1)),
		     exp(gsl_vector_get(x, 2)), exp(gsl_vector_get(x, 3)) };

	return g;
}

/* Residuals 2i, 2i+1: the real and imaginary parts of G(j w_i)/H_i - 1. */
static int sf_fit_f(const gsl_vector *x, void *data, gsl_vector *f)
{
	const sf_data *d = data;
	sf_eq5 g = sf_eq5_of(x);

	for (size_t i = 0; i < d->n; i++) {
		double complex e = sf_eq5_g(&g, d->w[i]) / d->h[i] - 1;

		gsl_vector_set(f, 2 * i, creal(e));
		gsl_vector_set(f, 2 * i + 1, cimag(e));
	}
	return GSL_SUCCESS;
}

/* d(G/H)/d(ln p) for p = K, omega_1, zeta, omega_n, with A = 1 + s/omega_1
 * and B = 1 + 2 zeta s/omega_n + s^2/omega_n^2: G, G (s/omega_1)/A,
 * -G (2 zeta s/omega_n)/B and G (2 zeta s/omega_n + 2 s^2/omega_n^2)/B. */
static int sf_fit_df(const gsl_vector *x, void *data, gsl_matrix *J)
{
	const sf_data *d = data;
	sf_eq5 g = sf_eq5_of(x);

	for (size_t i = 0; i < d->n; i++) {
		double complex s = I * d->w[i];
		double complex a = 1 + s / g.omega_1;
		double complex z = 2 * g.zeta * s / g.omega_n, q = s * s / (g.omega_n * g.omega_n);
		double complex b = 1 + z + q;
		double complex gh = g.K / (a * b) / d->h[i];
		double complex col[4] = { gh, gh * (s / g.omega_1) / a, -gh * z / b,
					  gh * (z + 2 * q) / b };

		for (size_t k = 0; k < 4; k++) {
			gsl_matrix_set(J, 2 * i, k, creal(col[k]));
			gsl_matrix_set(J, 2 * i + 1, k, cimag(col[k]));
		}
	}
	return GSL_SUCCESS;
}

/* ln w where the run y (against ln w) first falls to or below level:
 * interpolated between the two points either side; NAN if it never does
 * or already starts there. */
static double sf_first_below(const double *lnw, const double *y, size_t n, double level)
{
	for (size_t i = 1; i < n; i++)
		if (y[i - 1] > level && y[i] <= level)
			return lnw[i - 1] +
			       (lnw[i] - lnw[i - 1]) * (y[i - 1] - level) / (y[i - 1] - y[i]);
	return NAN;
}

/* The starting values the brief of the seed gives: omega_1 from the -45
 * degree point (the -3 dB point if the phase never reaches it), K from the
 * lowest point with that pole taken out, omega_n and zeta from the peak of
 * the gain with the pole and K taken out (M_r = 1/(2 zeta sqrt(1 - zeta^2))
 * at omega_r = omega_n sqrt(1 - 2 zeta^2)); with no peak, omega_n where the
 * remaining phase passes -90 degrees and zeta 0.7. */
static sf_eq5 sf_start(const sf_point *pt, size_t n)
{
	double *ph = sf_phases(pt, n), *lnw = xmalloc(n * sizeof *lnw), *y = xmalloc(n * sizeof *y);
	double l1, best = 0;
	size_t ib = 0;
	sf_eq5 g;

	for (size_t i = 0; i < n; i++)
		lnw[i] = log(sf_w(pt[i].freq_hz));
	l1 = sf_first_below(lnw, ph, n, -45);
	if (isnan(l1) && ph[0] < -45 && ph[0] > -90) /* the sweep starts above omega_1 */
		l1 = lnw[0] - log(tan(-ph[0] / SF_DEG));
	if (isnan(l1)) {
		for (size_t i = 0; i < n; i++)
			y[i] = pt[i].gain_db;
		l1 = sf_first_below(lnw, y, n, pt[0].gain_db - 3.0103);
	}
	g.omega_1 = isnan(l1) ? exp(lnw[n - 1]) : exp(l1);
	g.K = pow(10, pt[0].gain_db / 20) * hypot(1, exp(lnw[0]) / g.omega_1);
	for (size_t i = 0; i < n; i++) {
		double m = pow(10, pt[i].gain_db / 20) * hypot(1, exp(lnw[i]) / g.omega_1) / g.K;

		if (m > best) {
			best = m;
			ib = i;
		}
	}
	if (best > 1.01) {
		double z2 = (1 - sqrt(1 - 1 / (best * best))) / 2;

		g.zeta = fmax(sqrt(z2), 0.01);
		g.omega_n = exp(lnw[ib]) / sqrt(1 - 2 * z2);
	} else {
		double ln;

		for (size_t i = 0; i < n; i++)
			y[i] = ph[i] + atan(exp(lnw[i]) / g.omega_1) * SF_DEG;
		ln = sf_first_below(lnw, y, n, -90);
		g.zeta = 0.7;
		g.omega_n = isnan(ln) ? exp(lnw[n - 1]) : exp(ln);
	}
	free(ph);
	free(lnw);
	free(y);
	return g;
}

/* One trust-region run from g0: 0 with *out and its cost, or -1. */
static int sf_solve(sf_data *d, const sf_eq5 *g0, sf_eq5 *out, double *cost)
{
	gsl_multifit_nlinear_fdf fdf = {
		.f = sf_fit_f, .df = sf_fit_df, .n = 2 * d->n, .p = 4, .params = d
	};
	gsl_multifit_nlinear_parameters prm = gsl_multifit_nlinear_default_parameters();
	gsl_multifit_nlinear_workspace *ws;
	double x0[4] = { log(g0->K), log(g0->omega_1), log(g0->zeta), log(g0->omega_n) };
	gsl_vector_view v = gsl_vector_view_array(x0, 4);
	int info, status, rc = -1;

	ws = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, fdf.n, fdf.p);
	status = gsl_multifit_nlinear_init(&v.vector, &fdf, ws);
	if (status == GSL_SUCCESS)
		status = gsl_multifit_nlinear_driver(SF_FIT_ITER, 1e-14, 1e-14, 0, NULL, NULL,
						     &info, ws);
	/* Where the points hold no first-order pole (a stiff drive), the
	 * best fit lies at omega_1 = infinity and ln omega_1 walks off towards
	 * it until the iterations run out or stop gaining: the position then
	 * reached is as good as the limit, and is kept (the text says that
	 * omega_1 is past the sweep). */
	if (status == GSL_SUCCESS || status == GSL_EMAXITER || status == GSL_ENOPROG) {
		const gsl_vector *f = gsl_multifit_nlinear_residual(ws);
		double c;

		gsl_blas_ddot(f, f, &c);
		*out = sf_eq5_of(gsl_multifit_nlinear_position(ws));
		*cost = c;
		rc = isfinite(c) && isfinite(out->K) && isfinite(out->omega_n) && out->omega_1 > 0
			 ? 0
			 : -1;
	}
	gsl_multifit_nlinear_free(ws);
	return rc;
}

int sf_fit_eq5(const sf_point *pt, size_t n, sf_fit *fit, const char **why)
{
	gsl_error_handler_t *old;
	double *w;
	double complex *h;
	sf_data d;
	sf_eq5 g0, best = { 0 };
	double best_cost = INFINITY;
	/* zeta from the peak height is the guess most easily misled (by a
	 * point missing the peak, by the pole's slope): start also either
	 * side of it and keep the lowest cost */
	static const double zeta_scale[] = { 1, 0.3, 3 };

	if (sf_check(pt, n, SF_MIN_POINTS, why) < 0)
		return -1;
	old = gsl_set_error_handler_off();
	w = xmalloc(n * sizeof *w);
	h = xmalloc(n * sizeof *h);
	for (size_t i = 0; i < n; i++) {
		w[i] = sf_w(pt[i].freq_hz);
		h[i] = sf_h(&pt[i]);
	}
	d = (sf_data){ n, w, h };
	g0 = sf_start(pt, n);
	for (size_t k = 0; k < sizeof zeta_scale / sizeof *zeta_scale; k++) {
		sf_eq5 s = g0, g;
		double c;

		s.zeta = fmin(g0.zeta * zeta_scale[k], 2);
		if (sf_solve(&d, &s, &g, &c) == 0 && c < best_cost) {
			best_cost = c;
			best = g;
		}
	}
	free(w);
	free(h);
	gsl_set_error_handler(old);
	if (!isfinite(best_cost)) {
		*why = "eq (5) could not be fitted to these points";
		return -1;
	}
	memset(fit, 0, sizeof *fit);
	fit->g = best;
	fit->start = g0;
	fit->cost = best_cost;
	for (size_t i = 0; i < n; i++) {
		sf_point p = sf_eq5_at(&best, pt[i].freq_hz);
		double dg = p.gain_db - pt[i].gain_db,
		       dp = sf_wrap180(p.phase_deg - pt[i].phase_deg);

		fit->rms_db += dg * dg;
		fit->rms_deg += dp * dp;
	}
	fit->rms_db = sqrt(fit->rms_db / n);
	fit->rms_deg = sqrt(fit->rms_deg / n);
	return 0;
}

/* ------------------------------------------------------ spline and polynomial */

/* A natural cubic spline of y against ln f (alloc'd). */
static gsl_spline *sf_spline(const sf_point *pt, const double *y, size_t n)
{
	double *x = xmalloc(n * sizeof *x);
	gsl_spline *s = gsl_spline_alloc(gsl_interp_cspline, n);

	for (size_t i = 0; i < n; i++)
		x[i] = log(pt[i].freq_hz);
	gsl_spline_init(s, x, y, n);
	free(x);
	return s;
}

static double sf_u(const sf_curves *c, double lnf)
{
	double a = log(c->fmin), b = log(c->fmax);

	return (2 * lnf - a - b) / (b - a);
}

/* The highest local maximum of the gain spline strictly inside its range:
 * found on a grid in ln f, then closed in on by golden section. */
static void sf_peak(sf_curves *c)
{
	double a = log(c->fmin), b = log(c->fmax), step = (b - a) / SF_GRID;
	double prev = gsl_spline_eval(c->gain, a, c->acc), here, next;

	c->peak_hz = c->peak_db = NAN;
	here = gsl_spline_eval(c->gain, a + step, c->acc);
	for (int k = 1; k < SF_GRID; k++) {
		double x = a + k * step, lo = x - step, hi = x + step;
		const double r = (sqrt(5) - 1) / 2;

		next = gsl_spline_eval(c->gain, fmin(x + step, b), c->acc);
		if (here > prev && here >= next && !(here <= c->peak_db)) {
			double x1 = hi - r * (hi - lo), x2 = lo + r * (hi - lo);
			double y1 = gsl_spline_eval(c->gain, x1, c->acc);
			double y2 = gsl_spline_eval(c->gain, x2, c->acc);

			for (int it = 0; it < 60; it++) {
				if (y1 > y2) {
					hi = x2;
					x2 = x1;
					y2 = y1;
					x1 = hi - r * (hi - lo);
					y1 = gsl_spline_eval(c->gain, x1, c->acc);
				} else {
					lo = x1;
					x1 = x2;
					y1 = y2;
					x2 = lo + r * (hi - lo);
					y2 = gsl_spline_eval(c->gain, x2, c->acc);
				}
			}
			c->peak_hz = exp((lo + hi) / 2);
			c->peak_db = gsl_spline_eval(c->gain, (lo + hi) / 2, c->acc);
		}
		prev = here;
		here = next;
	}
}

/* The phase polynomial by least squares in u (gsl_multifit_linear). */
static int sf_phase_poly(sf_curves *c, const sf_point *pt, const double *ph, size_t n)
{
	size_t p = (size_t)c->order + 1;
	gsl_matrix *X = gsl_matrix_alloc(n, p), *cov = gsl_matrix_alloc(p, p);
	gsl_vector *y = gsl_vector_alloc(n), *b = gsl_vector_alloc(p);
	gsl_multifit_linear_workspace *ws = gsl_multifit_linear_alloc(n, p);
	double chisq;
	int status;

	for (size_t i = 0; i < n; i++) {
		double u = sf_u(c, log(pt[i].freq_hz)), up = 1;

		for (size_t k = 0; k < p; k++, up *= u)
			gsl_matrix_set(X, i, k, up);
		gsl_vector_set(y, i, ph[i]);
	}
	status = gsl_multifit_linear(X, y, b, cov, &chisq, ws);
	for (size_t k = 0; k < p; k++)
		c->coef[k] = gsl_vector_get(b, k);
	gsl_multifit_linear_free(ws);
	gsl_vector_free(b);
	gsl_vector_free(y);
	gsl_matrix_free(cov);
	gsl_matrix_free(X);
	return status == GSL_SUCCESS ? 0 : -1;
}

int sf_curves_build(const sf_point *pt, size_t n, sf_curves *c, const char **why)
{
	gsl_error_handler_t *old;
	double *ph, *y;
	int rc = 0;

	if (sf_check(pt, n, 3, why) < 0)
		return -1;
	old = gsl_set_error_handler_off();
	memset(c, 0, sizeof *c);
	c->n = n;
	c->fmin = pt[0].freq_hz;
	c->fmax = pt[n - 1].freq_hz;
	c->order = n > SF_PHASE_ORDER ? SF_PHASE_ORDER : (int)n - 1;
	y = xmalloc(n * sizeof *y);
	for (size_t i = 0; i < n; i++)
		y[i] = pt[i].gain_db;
	c->gain = sf_spline(pt, y, n);
	c->acc = gsl_interp_accel_alloc();
	ph = sf_phases(pt, n);
	if (sf_phase_poly(c, pt, ph, n) < 0) {
		*why = "the phase polynomial could not be fitted to these points";
		sf_curves_free(c);
		rc = -1;
	} else {
		sf_peak(c);
	}
	free(ph);
	free(y);
	gsl_set_error_handler(old);
	return rc;
}

void sf_curves_free(sf_curves *c)
{
	gsl_spline_free(c->gain);
	gsl_interp_accel_free(c->acc);
	memset(c, 0, sizeof *c);
}

double sf_curves_gain_db(const sf_curves *c, double freq_hz)
{
	if (!c->gain || !(freq_hz >= c->fmin && freq_hz <= c->fmax))
		return NAN;
	return gsl_spline_eval(c->gain, log(freq_hz), c->acc);
}

double sf_curves_phase_deg(const sf_curves *c, double freq_hz)
{
	double u, sum = 0;

	if (!c->gain || !(freq_hz >= c->fmin && freq_hz <= c->fmax))
		return NAN;
	u = sf_u(c, log(freq_hz));
	for (int k = c->order; k >= 0; k--) /* Horner */
		sum = sum * u + c->coef[k];
	return sum;
}

/* ------------------------------------------------------------- margins */

/* The roots of spline(x) = level in [a, b], each closed in on by bisection
 * from a sign change on a grid finer than the points; visit(x) for each. */
typedef struct sf_cross {
	const gsl_spline *s;
	gsl_interp_accel *acc;
	double level;
} sf_cross;

static double sf_cross_f(const sf_cross *k, double x)
{
	return gsl_spline_eval(k->s, x, k->acc) - k->level;
}

static void sf_crossings(const sf_cross *k, double a, double b, void (*visit)(double, void *),
			 void *arg)
{
	double step = (b - a) / SF_GRID, fa = sf_cross_f(k, a);

	for (int i = 1; i <= SF_GRID; i++) {
		double lo = a + (i - 1) * step, hi = i == SF_GRID ? b : a + i * step;
		double fh = sf_cross_f(k, hi), flo = fa;

		if (flo == 0)
			visit(lo, arg);
		else if (flo * fh < 0) {
			for (int it = 0; it < 100 && hi - lo > 1e-15 * fmax(1, fabs(lo)); it++) {
				double m = (lo + hi) / 2, fm = sf_cross_f(k, m);

				if ((fm < 0) == (flo < 0)) {
					lo = m;
					flo = fm;
				} else {
					hi = m;
				}
			}
			visit((lo + hi) / 2, arg);
		}
		fa = fh;
	}
	if (fa == 0)
		visit(b, arg);
}

typedef struct sf_visit {
	const gsl_spline *other; /* the gain at a phase crossover and so on */
	gsl_interp_accel *acc;
	int phase; /* 1: a gain crossover, its margin from the phase */
	double best, at;
} sf_visit;

static void sf_margin_at(double x, void *arg)
{
	sf_visit *v = arg;
	double y = gsl_spline_eval(v->other, x, v->acc);
	double m = v->phase ? sf_wrap180(180 + y) : -y;

	if (!(m >= v->best)) {
		v->best = m;
		v->at = exp(x);
	}
}

int sf_margins_of(const sf_point *pt, size_t n, sf_margins *m, const char **why)
{
	gsl_error_handler_t *old;
	double *ph, *gain, lo, hi, pmin, pmax;
	gsl_spline *sg, *sp;
	gsl_interp_accel *acc;
	sf_visit v;

	if (sf_check(pt, n, 3, why) < 0)
		return -1;
	old = gsl_set_error_handler_off();
	ph = sf_phases(pt, n);
	gain = xmalloc(n * sizeof *gain);
	for (size_t i = 0; i < n; i++)
		gain[i] = pt[i].gain_db;
	sg = sf_spline(pt, gain, n);
	sp = sf_spline(pt, ph, n);
	/* one accelerator for both splines: they share their abscissae */
	acc = gsl_interp_accel_alloc();
	lo = log(pt[0].freq_hz);
	hi = log(pt[n - 1].freq_hz);

	/* phase crossovers: every -180 - k 360 the (splined) phase can reach;
	 * its range on the grid is within the points' by the spline's swing,
	 * so take one turn more each way and let the search find none */
	pmin = pmax = ph[0];
	for (size_t i = 1; i < n; i++) {
		pmin = fmin(pmin, ph[i]);
		pmax = fmax(pmax, ph[i]);
	}
	v = (sf_visit){ sg, acc, 0, INFINITY, NAN };
	for (double t = 180 + 360 * floor((pmin - 180 - 360) / 360); t <= pmax + 360; t += 360) {
		sf_cross k = { sp, acc, t };

		sf_crossings(&k, lo, hi, sf_margin_at, &v);
	}
	m->gain_margin_db = isfinite(v.best) ? v.best : NAN;
	m->phase_crossover_hz = v.at;

	v = (sf_visit){ sp, acc, 1, INFINITY, NAN };
	{
		sf_cross k = { sg, acc, 0 };

		sf_crossings(&k, lo, hi, sf_margin_at, &v);
	}
	m->phase_margin_deg = isfinite(v.best) ? v.best : NAN;
	m->gain_crossover_hz = v.at;

	gsl_interp_accel_free(acc);
	gsl_spline_free(sp);
	gsl_spline_free(sg);
	free(gain);
	free(ph);
	gsl_set_error_handler(old);
	return 0;
}

/* ------------------------------------------------------------ design check */

double sf_design_ratio(double omega_n, double cutoff_hz)
{
	if (!(omega_n > 0) || !(cutoff_hz > 0) || !isfinite(omega_n) || !isfinite(cutoff_hz))
		return NAN;
	return omega_n / sf_w(cutoff_hz);
}

int sf_design_ok(double omega_n, double cutoff_hz)
{
	return sf_design_ratio(omega_n, cutoff_hz) >= SF_DESIGN_RATIO;
}
