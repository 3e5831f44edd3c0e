/*
 * tests/unit/test_servo_fit.c - the servo bench's frequency-response
 * mathematics (labs/servo_fit.h), against closed forms and fits written
 * here, never against the code's own helpers:
 *
 *  - points made from a known eq (5) give back its K, omega_1, zeta and
 *    omega_n, on the seed's set (0.6, 4 rad/s, 0.176, 144 rad/s) and others;
 *  - with noise on the points the fit is a least-squares optimum: a
 *    Gauss-Newton fit of the same residuals written here, started from the
 *    true parameters, finds no lower cost and the same parameters; the rms
 *    misfit in dB is the one worked out here from the fitted parameters;
 *  - a gear zero far above the resonance (1 + s/z, z = 25 omega_n) moves
 *    the fitted omega_n by less than 2 %;
 *  - the gain and phase margins of K/(s (1 + s/a)(1 + s/b)) are the closed
 *    forms: phase crossover at sqrt(a b), gain margin (a + b)/K, phase
 *    margin 90 - atan(wc/a) - atan(wc/b) at the gain crossover wc solved
 *    here; the smallest of several margins on a loop with a delay; and
 *    none where the loop has no crossover;
 *  - a pure delay's phase, wrapped, unwraps across many turns, and a lag
 *    read a turn up reads negative;
 *  - the spline's peak of a second-order factor is M_r = 1/(2 zeta
 *    sqrt(1 - zeta^2)) at w_r = omega_n sqrt(1 - 2 zeta^2); the phase
 *    polynomial reproduces a polynomial in ln f and otherwise leaves
 *    residuals orthogonal to every power of ln f up to the 6th;
 *  - the design check omega_n >= 5 x cut-off; bad points refused, saying
 *    why, and nothing written.
 */
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/servo_fit.h"
#include "check.h"

#define NMAX   400
#define TWO_PI (2 * M_PI)

typedef struct model {
	double K, w1, zeta, wn, zero; /* zero 0: none */
} model;

/* The test's own eq (5), with an optional gear zero (1 + s/zero). */
static double complex model_g(const model *m, double w)
{
	double complex s = I * w;
	double complex d =
	    (1 + s / m->w1) * (1 + 2 * m->zeta * s / m->wn + s * s / (m->wn * m->wn));
	double complex g = m->K / d;

	return m->zero > 0 ? g * (1 + s / m->zero) : g;
}

/* n points log-spaced from f0 to f1 Hz, of the complex ratio h(w), with
 * noise of db_rms dB and deg_rms degrees (0: none), phase as atan2 gives
 * it, wrapped. */
static uint64_t rng = 88172645463325252ull;

static double uniform(void)
{
	rng ^= rng << 13;
	rng ^= rng >> 7;
	rng ^= rng << 17;
	return ((rng >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(void)
{
	return sqrt(-2 * log(uniform())) * cos(TWO_PI * uniform());
}

static void points(const model *m, size_t n, double f0, double f1, double db_rms, double deg_rms,
		   sf_point *pt)
{
	for (size_t i = 0; i < n; i++) {
		double f = f0 * pow(f1 / f0, (double)i / (n - 1));
		double complex h = model_g(m, TWO_PI * f);

		pt[i].freq_hz = f;
		pt[i].gain_db = 20 * log10(cabs(h)) + db_rms * gauss();
		pt[i].phase_deg = carg(h) * 180 / M_PI + deg_rms * gauss();
	}
}

/* ------------------------------------------- an independent least squares */

/* The residuals of the brief: re and im of G(j w)/H - 1, H from the
 * points' dB and degrees; p = ln K, ln w1, ln zeta, ln wn. */
static void resid(const double *p, const sf_point *pt, size_t n, double *r)
{
	model m = { exp(p[0]), exp(p[1]), exp(p[2]), exp(p[3]), 0 };

	for (size_t i = 0; i < n; i++) {
		double a = pow(10, pt[i].gain_db / 20), ph = pt[i].phase_deg * M_PI / 180;
		double complex e = model_g(&m, TWO_PI * pt[i].freq_hz) / (a * cexp(I * ph)) - 1;

		r[2 * i] = creal(e);
		r[2 * i + 1] = cimag(e);
	}
}

static double cost_of(const double *p, const sf_point *pt, size_t n)
{
	double r[2 * NMAX], c = 0;

	resid(p, pt, n, r);
	for (size_t i = 0; i < 2 * n; i++)
		c += r[i] * r[i];
	return c;
}

/* Solves the 4x4 system A x = b by elimination with partial pivoting. */
static void solve4(double A[4][4], double *b, double *x)
{
	for (int c = 0; c < 4; c++) {
		int piv = c;

		for (int r = c + 1; r < 4; r++)
			if (fabs(A[r][c]) > fabs(A[piv][c]))
				piv = r;
		for (int k = 0; k < 4; k++) {
			double t = A[c][k];

			A[c][k] = A[piv][k];
			A[piv][k] = t;
		}
		double t = b[c];

		b[c] = b[piv];
		b[piv] = t;
		for (int r = c + 1; r < 4; r++) {
			double f = A[r][c] / A[c][c];

			for (int k = c; k < 4; k++)
				A[r][k] -= f * A[c][k];
			b[r] -= f * b[c];
		}
	}
	for (int c = 3; c >= 0; c--) {
		double s = b[c];

		for (int k = c + 1; k < 4; k++)
			s -= A[c][k] * x[k];
		x[c] = s / A[c][c];
	}
}

/* Gauss-Newton with a central-difference Jacobian and step halving, from
 * p (overwritten with the optimum); returns the cost there. */
static double gauss_newton(double *p, const sf_point *pt, size_t n)
{
	static double r[2 * NMAX], J[2 * NMAX][4], rp[2 * NMAX], rm[2 * NMAX];
	double c = cost_of(p, pt, n);

	for (int it = 0; it < 200; it++) {
		double A[4][4] = { { 0 } }, g[4] = { 0 }, dx[4], q[4], cq = INFINITY, lam = 1;

		resid(p, pt, n, r);
		for (int k = 0; k < 4; k++) {
			double h = 1e-6, save = p[k];

			p[k] = save + h;
			resid(p, pt, n, rp);
			p[k] = save - h;
			resid(p, pt, n, rm);
			p[k] = save;
			for (size_t i = 0; i < 2 * n; i++)
				J[i][k] = (rp[i] - rm[i]) / (2 * h);
		}
		for (size_t i = 0; i < 2 * n; i++)
			for (int a = 0; a < 4; a++) {
				g[a] -= J[i][a] * r[i];
				for (int b = 0; b < 4; b++)
					A[a][b] += J[i][a] * J[i][b];
			}
		solve4(A, g, dx);
		for (int half = 0; half < 40; half++, lam /= 2) {
			for (int k = 0; k < 4; k++)
				q[k] = p[k] + lam * dx[k];
			cq = cost_of(q, pt, n);
			if (cq <= c)
				break;
		}
		if (!(cq <= c))
			break;
		memcpy(p, q, sizeof q);
		if (c - cq <= 1e-16 * c) {
			c = cq;
			break;
		}
		c = cq;
	}
	return c;
}

/* ------------------------------------------------------------- the tests */

static const model sets[] = {
	{ 0.6, 4, 0.176, 144, 0 }, /* the seed's, as the servo reference gives it */
	{ 2.0, 10, 0.05, 60, 0 },
	{ 0.1, 1.5, 0.4, 300, 0 },
	{ 1.0, 30, 0.3, 100, 0 },
};

static void test_recovery(void)
{
	sf_point pt[NMAX];

	for (size_t k = 0; k < sizeof sets / sizeof *sets; k++) {
		const model *m = &sets[k];
		sf_fit fit;
		const char *why = NULL;

		points(m, 40, 0.1, 50, 0, 0, pt);
		if (!check(sf_fit_eq5(pt, 40, &fit, &why) == 0,
			   "set %zu: the exact points are fitted (%s)", k, why ? why : "ok"))
			continue;
		check_rel(fit.g.K, m->K, 1e-6, "set %zu: K", k);
		check_rel(fit.g.omega_1, m->w1, 1e-6, "set %zu: omega_1", k);
		check_rel(fit.g.zeta, m->zeta, 1e-6, "set %zu: zeta", k);
		check_rel(fit.g.omega_n, m->wn, 1e-6, "set %zu: omega_n", k);
		check(fit.rms_db < 1e-5 && fit.rms_deg < 1e-4,
		      "set %zu: exact points lie on the fit (rms %.2g dB, %.2g deg)", k, fit.rms_db,
		      fit.rms_deg);
	}
}

static void test_optimum(void)
{
	sf_point pt[NMAX];

	for (size_t k = 0; k < sizeof sets / sizeof *sets; k++) {
		const model *m = &sets[k];
		double p[4] = { log(m->K), log(m->w1), log(m->zeta), log(m->wn) }, mine, theirs;
		double code[4], rms = 0;
		sf_fit fit;
		const char *why = NULL;

		points(m, 40, 0.1, 50, 0.3, 2, pt);
		if (!check(sf_fit_eq5(pt, 40, &fit, &why) == 0, "set %zu, noisy: fitted (%s)", k,
			   why ? why : "ok"))
			continue;
		code[0] = log(fit.g.K);
		code[1] = log(fit.g.omega_1);
		code[2] = log(fit.g.zeta);
		code[3] = log(fit.g.omega_n);
		theirs = cost_of(code, pt, 40);
		check_rel(fit.cost, theirs, 1e-9,
			  "set %zu, noisy: the cost reported is the cost of "
			  "its parameters",
			  k);
		mine = gauss_newton(p, pt, 40);
		check(mine >= theirs * (1 - 1e-9),
		      "set %zu, noisy: Gauss-Newton from the true parameters finds no lower cost "
		      "(%.12g against the code's %.12g)",
		      k, mine, theirs);
		check_rel(fit.g.K, exp(p[0]), 1e-5, "set %zu, noisy: K as Gauss-Newton's", k);
		check_rel(fit.g.omega_1, exp(p[1]), 1e-5,
			  "set %zu, noisy: omega_1 as Gauss-Newton's", k);
		check_rel(fit.g.zeta, exp(p[2]), 1e-5, "set %zu, noisy: zeta as Gauss-Newton's", k);
		check_rel(fit.g.omega_n, exp(p[3]), 1e-5,
			  "set %zu, noisy: omega_n as Gauss-Newton's", k);
		for (size_t i = 0; i < 40; i++) {
			model f = { fit.g.K, fit.g.omega_1, fit.g.zeta, fit.g.omega_n, 0 };
			double d =
			    20 * log10(cabs(model_g(&f, TWO_PI * pt[i].freq_hz))) - pt[i].gain_db;

			rms += d * d;
		}
		check_rel(fit.rms_db, sqrt(rms / 40), 1e-9, "set %zu, noisy: rms misfit in dB", k);
		check(fit.rms_db > 0.1 && fit.rms_db < 0.6,
		      "set %zu, noisy: the rms misfit %.3g dB is of the 0.3 dB noise", k,
		      fit.rms_db);
	}
}

/* A drive with no first-order pole in the sweep (the bench's stiff
 * hydraulic drive): the best eq (5) lies at omega_1 = infinity, and the
 * fit must still come back, with omega_1 far past the sweep and the rest
 * recovered; with a gear zero near the resonance (the split gear's, Cr/cg
 * = 82 rad/s against 29) it must come back all the same, however poor. */
static void test_no_pole(void)
{
	sf_point pt[NMAX];
	const model set[] = { { 0.018, INFINITY, 0.5, 30, 0 },
			      { 0.018, INFINITY, 0.18, 29, 82 },
			      { 0.018, INFINITY, 0.176, 144, 409 } };

	for (size_t k = 0; k < sizeof set / sizeof *set; k++) {
		sf_fit fit;
		const char *why = NULL;

		points(&set[k], 30, 0.5, 100, 0, 0, pt);
		if (!check(sf_fit_eq5(pt, 30, &fit, &why) == 0, "no pole, set %zu: fitted (%s)", k,
			   why ? why : "ok"))
			continue;
		check(fit.g.omega_1 > 10 * TWO_PI * 100,
		      "no pole, set %zu: omega_1 %.3g rad/s is far past the sweep's 628 rad/s", k,
		      fit.g.omega_1);
		if (set[k].zero == 0) {
			check_rel(fit.g.zeta, set[k].zeta, 1e-4, "no pole, set %zu: zeta", k);
			check_rel(fit.g.omega_n, set[k].wn, 1e-4, "no pole, set %zu: omega_n", k);
		}
	}
}

/* The split gear's gyro/pump as the bench read it (README's example,
 * seed 7: closed loop, 0.5 to 100 Hz): a gear zero near the resonance and
 * the drive's own lag, which eq (5) cannot follow. GSL's driver ran out of
 * iterations on it with omega_1 walking off, and the fit was refused; the
 * fit must come back, and be an optimum Gauss-Newton cannot better. */
static const sf_point split_read[] = {
	{ 0.5, -34.7974, -0.81 },       { 0.60024, -34.7519, -0.99 },
	{ 0.720461, -34.6866, -1.22 },  { 0.865052, -34.5907, -1.52 },
	{ 1.03842, -34.4529, -1.92 },   { 1.24688, -34.2495, -2.48 },
	{ 1.49589, -33.9545, -3.29 },   { 1.79695, -33.5147, -4.55 },
	{ 2.15672, -32.8573, -6.59 },   { 2.58844, -31.8630, -10.25 },
	{ 3.108, -30.3586, -17.49 },    { 3.73134, -28.2699, -33.92 },
	{ 4.48029, -27.2096, -69.88 },  { 5.37634, -30.6607, -107.66 },
	{ 6.45161, -35.5677, -124.73 }, { 7.74443, -39.9055, -130.82 },
	{ 9.30233, -43.6159, -132.27 }, { 11.1628, -46.8364, -131.55 },
	{ 13.3971, -49.7098, -129.68 }, { 16.0833, -52.3025, -127.41 },
	{ 19.3237, -54.6848, -125.03 }, { 23.1884, -56.8741, -122.94 },
	{ 27.833, -58.9271, -121.30 },  { 33.3988, -60.8796, -120.26 },
	{ 40.1174, -62.7848, -119.94 }, { 48.1336, -64.6504, -120.39 },
	{ 57.8265, -66.5301, -121.63 }, { 69.3756, -68.4280, -123.59 },
	{ 83.3333, -70.3974, -126.33 }, { 100, -72.4448, -129.70 }
};

static void test_split_read(void)
{
	size_t n = sizeof split_read / sizeof *split_read;
	double code[4], mine, theirs;
	sf_fit fit;
	const char *why = NULL;

	if (!check(sf_fit_eq5(split_read, n, &fit, &why) == 0, "split gear as read: fitted (%s)",
		   why ? why : "ok"))
		return;
	code[0] = log(fit.g.K);
	code[1] = log(fit.g.omega_1);
	code[2] = log(fit.g.zeta);
	code[3] = log(fit.g.omega_n);
	theirs = cost_of(code, split_read, n);
	check_rel(fit.cost, theirs, 1e-9, "split gear as read: the cost is its parameters' cost");
	mine = gauss_newton(code, split_read, n);
	check(mine >= theirs * (1 - 1e-6),
	      "split gear as read: Gauss-Newton from the fit finds no lower cost (%.10g against "
	      "%.10g)",
	      mine, theirs);
	check(fit.g.omega_1 > 10 * TWO_PI * 100,
	      "split gear as read: omega_1 %.3g rad/s lies far past the sweep", fit.g.omega_1);
}

static void test_far_zero(void)
{
	sf_point pt[NMAX];
	const model base[] = { { 0.6, 4, 0.176, 144, 25 * 144 }, { 1, 20, 0.1, 90, 21 * 90 } };

	for (size_t k = 0; k < 2; k++) {
		sf_fit fit;
		const char *why = NULL;

		points(&base[k], 40, 0.1, 50, 0, 0, pt);
		if (check(sf_fit_eq5(pt, 40, &fit, &why) == 0, "zero far above: fitted (%s)",
			  why ? why : "ok"))
			check_rel(fit.g.omega_n, base[k].wn, 0.02,
				  "zero at %.0f rad/s, %.0f times omega_n: omega_n", base[k].zero,
				  base[k].zero / base[k].wn);
	}
}

/* |L| of K/(s (1 + s/a)(1 + s/b)) at w */
static double loop_mag(double K, double a, double b, double w)
{
	return K / (w * sqrt(1 + w * w / (a * a)) * sqrt(1 + w * w / (b * b)));
}

static void test_margins(void)
{
	const double loops[][3] = { { 5, 2, 20 }, { 30, 5, 50 }, { 100, 3, 300 } };
	sf_point pt[NMAX];
	const size_t n = 120;

	for (size_t k = 0; k < 3; k++) {
		double K = loops[k][0], a = loops[k][1], b = loops[k][2], lo = 1e-3, hi = 1e4;
		sf_margins m;
		const char *why = NULL;

		for (size_t i = 0; i < n; i++) {
			double f = 0.01 * pow(1e4, (double)i / (n - 1)), w = TWO_PI * f;
			double complex L = K / (I * w * (1 + I * w / a) * (1 + I * w / b));

			pt[i] = (sf_point){ f, 20 * log10(cabs(L)), carg(L) * 180 / M_PI };
		}
		/* the gain crossover by bisection on the closed-form magnitude */
		for (int it = 0; it < 200; it++) {
			double mid = sqrt(lo * hi);

			if (loop_mag(K, a, b, mid) > 1)
				lo = mid;
			else
				hi = mid;
		}
		if (!check(sf_margins_of(pt, n, &m, &why) == 0, "loop %zu: margins (%s)", k,
			   why ? why : "ok"))
			continue;
		check_abs(m.gain_margin_db, 20 * log10((a + b) / K), 0.01,
			  "loop %zu: gain margin dB", k);
		check_rel(TWO_PI * m.phase_crossover_hz, sqrt(a * b), 1e-3,
			  "loop %zu: phase crossover rad/s", k);
		check_rel(TWO_PI * m.gain_crossover_hz, lo, 1e-3, "loop %zu: gain crossover rad/s",
			  k);
		check_abs(m.phase_margin_deg, 90 - (atan(lo / a) + atan(lo / b)) * 180 / M_PI, 0.05,
			  "loop %zu: phase margin deg", k);
	}

	/* K/(1 + s/a) with K < 1: the phase never reaches -180 nor the gain 0 dB */
	for (size_t i = 0; i < n; i++) {
		double f = 0.01 * pow(1e4, (double)i / (n - 1));
		double complex L = 0.5 / (1 + I * TWO_PI * f / 3);

		pt[i] = (sf_point){ f, 20 * log10(cabs(L)), carg(L) * 180 / M_PI };
	}
	{
		sf_margins m = { 1, 1, 1, 1 };
		const char *why = NULL;

		sf_margins_of(pt, n, &m, &why);
		check(isnan(m.gain_margin_db) && isnan(m.phase_crossover_hz),
		      "a first-order loop has no gain margin (got %g)", m.gain_margin_db);
		check(isnan(m.phase_margin_deg) && isnan(m.gain_crossover_hz),
		      "a loop below 0 dB everywhere has no phase margin (got %g)",
		      m.phase_margin_deg);
	}
}

/* L = K e^(-sT) (1 + s/a)^2 / s (K 0.5, a 2 rad/s, T 0.5 s) crosses 0 dB
 * twice, the smaller phase margin at the higher crossover, and -180 - k 360
 * more than once, with a gain that rises past w = a: the margin given is the
 * smallest of all, worked out here by a scan and bisection of the closed
 * form. */
static double delay_gain_db(double w)
{
	return 20 * log10(0.5 * (1 + w * w / 4) / w);
}

static double delay_phase_deg(double w)
{
	return -90 + (2 * atan(w / 2) - 0.5 * w) * 180 / M_PI;
}

static double bisect(double (*f)(double), double level, double lo, double hi)
{
	int up = f(hi) > f(lo);

	for (int it = 0; it < 200; it++) {
		double mid = (lo + hi) / 2;

		if ((f(mid) < level) == up)
			lo = mid;
		else
			hi = mid;
	}
	return (lo + hi) / 2;
}

static void test_many_crossings(void)
{
	static sf_point pt[NMAX];
	const size_t n = NMAX;
	double gm = INFINITY, pm = INFINITY, w0 = TWO_PI * 0.01, w1 = TWO_PI * 5;
	int ngain = 0, nphase = 0;
	sf_margins m;
	const char *why = NULL;

	for (size_t i = 0; i < n; i++) {
		double f = 0.01 * pow(500, (double)i / (n - 1)), w = TWO_PI * f;
		double ph = delay_phase_deg(w) * M_PI / 180;

		pt[i] = (sf_point){ f, delay_gain_db(w), carg(cexp(I * ph)) * 180 / M_PI };
	}
	for (int k = 0; k < 20000; k++) {
		double a = w0 * pow(w1 / w0, k / 20000.0), b = w0 * pow(w1 / w0, (k + 1) / 20000.0);

		if ((delay_gain_db(a) > 0) != (delay_gain_db(b) > 0)) {
			double w = bisect(delay_gain_db, 0, a, b);

			pm = fmin(pm, remainder(180 + delay_phase_deg(w), 360));
			ngain++;
		}
		for (double t = -180; t > -1800; t -= 360)
			if ((delay_phase_deg(a) > t) != (delay_phase_deg(b) > t)) {
				gm = fmin(gm, -delay_gain_db(bisect(delay_phase_deg, t, a, b)));
				nphase++;
			}
	}
	check(ngain == 2 && nphase >= 2,
	      "the delayed loop crosses 0 dB %d times and -180 mod 360 %d times", ngain, nphase);
	if (check(sf_margins_of(pt, n, &m, &why) == 0, "delayed loop: margins")) {
		check_abs(m.gain_margin_db, gm, 0.02, "delayed loop: the smallest gain margin dB");
		check_abs(m.phase_margin_deg, pm, 0.05,
			  "delayed loop: the smallest phase margin deg");
	}
}

static void test_unwrap(void)
{
	const size_t n = 200;
	double ph[200], want[200], worst = 0;
	const double T = 0.1; /* s: a delay of 0.1 s to 50 Hz is 5 turns */

	for (size_t i = 0; i < n; i++) {
		double f = 50.0 * i / (n - 1);

		want[i] = -360 * f * T;
		ph[i] = carg(cexp(-I * TWO_PI * f * T)) * 180 / M_PI;
	}
	sf_unwrap(ph, n);
	for (size_t i = 0; i < n; i++)
		worst = fmax(worst, fabs(ph[i] - want[i]));
	check(worst < 1e-9 && ph[n - 1] < -1700,
	      "a delay's phase unwraps across 5 turns (worst %.3g deg, last %.1f)", worst,
	      ph[n - 1]);

	/* a lag of 10 degrees read as 350 and growing reads negative */
	{
		double p[4] = { 350, 300, 190, 100 };

		sf_unwrap(p, 4);
		check(p[0] == -10 && p[1] == -60 && p[2] == -170 && p[3] == -260,
		      "a lag read a turn up reads negative: %g %g %g %g", p[0], p[1], p[2], p[3]);
	}
}

static void test_peak(void)
{
	const double zetas[] = { 0.176, 0.1, 0.3 };
	sf_point pt[NMAX];

	for (size_t k = 0; k < 3; k++) {
		double z = zetas[k], wn = 144;
		model m = { 1, 1e12, z, wn, 0 }; /* the pole out of the way: the factor alone */
		sf_curves c;
		const char *why = NULL;

		points(&m, 60, 1, 100, 0, 0, pt);
		if (!check(sf_curves_build(pt, 60, &c, &why) == 0, "zeta %g: curves built (%s)", z,
			   why ? why : "ok"))
			continue;
		check_abs(c.peak_db, 20 * log10(1 / (2 * z * sqrt(1 - z * z))), 0.05,
			  "zeta %g: spline's peak gain dB", z);
		check_rel(TWO_PI * c.peak_hz, wn * sqrt(1 - 2 * z * z), 0.005,
			  "zeta %g: spline's peak rad/s", z);
		sf_curves_free(&c);
	}

	/* the full eq (5) with the seed's set: the local maximum above the
	 * pole's roll-off, which the servo reference puts at 134 rad/s */
	{
		sf_curves c;
		const char *why = NULL;
		double lo = 100, hi = 150;

		points(&sets[0], 80, 0.1, 50, 0, 0, pt);
		for (int it = 0; it < 200; it++) { /* d|G|/dw = 0 by bisection */
			double mid = (lo + hi) / 2, h = 1e-4 * mid;
			double d =
			    cabs(model_g(&sets[0], mid + h)) - cabs(model_g(&sets[0], mid - h));

			if (d > 0)
				lo = mid;
			else
				hi = mid;
		}
		if (check(sf_curves_build(pt, 80, &c, &why) == 0, "seed's eq (5): curves built")) {
			check_rel(TWO_PI * c.peak_hz, lo, 0.005, "seed's eq (5): local peak rad/s");
			check_abs(c.peak_db, 20 * log10(cabs(model_g(&sets[0], lo))), 0.05,
				  "seed's eq (5): local peak dB");
			sf_curves_free(&c);
		}
	}

	/* a gain that only falls has no resonance */
	{
		model m = { 1, 5, 1.5, 100, 0 };
		sf_curves c;
		const char *why = NULL;

		points(&m, 30, 0.1, 50, 0, 0, pt);
		if (check(sf_curves_build(pt, 30, &c, &why) == 0, "overdamped: curves built")) {
			check(isnan(c.peak_hz) && isnan(c.peak_db),
			      "an overdamped response has no resonance (got %g Hz)", c.peak_hz);
			sf_curves_free(&c);
		}
	}
}

static void test_phase_poly(void)
{
	sf_point pt[NMAX];
	const size_t n = 30;
	sf_curves c;
	const char *why = NULL;
	double worst = 0, dot[SF_PHASE_ORDER + 1] = { 0 }, scale = 0;

	/* a phase that is a 5th-degree polynomial in ln f comes back as it is */
	for (size_t i = 0; i < n; i++) {
		double f = 0.1 * pow(500, (double)i / (n - 1)), x = log(f);

		pt[i] = (sf_point){ f, 0,
				    -20 - 15 * x - 4 * x * x + 0.3 * pow(x, 3) - 0.02 * pow(x, 5) };
	}
	/* the points' phase goes past -180: wrap it as an instrument would */
	for (size_t i = 0; i < n; i++)
		pt[i].phase_deg = carg(cexp(I * pt[i].phase_deg * M_PI / 180)) * 180 / M_PI;
	if (check(sf_curves_build(pt, n, &c, &why) == 0, "phase polynomial built")) {
		for (size_t i = 0; i < n; i++) {
			double x = log(pt[i].freq_hz);
			double want = -20 - 15 * x - 4 * x * x + 0.3 * pow(x, 3) - 0.02 * pow(x, 5);

			worst = fmax(worst, fabs(sf_curves_phase_deg(&c, pt[i].freq_hz) - want));
		}
		check(worst < 1e-6, "a polynomial phase in ln f is reproduced (worst %.3g deg)",
		      worst);
		sf_curves_free(&c);
	}

	/* the seed's eq (5): residuals orthogonal to 1, ln f, ..., ln^6 f */
	points(&sets[0], 40, 0.1, 50, 0, 0, pt);
	if (check(sf_curves_build(pt, 40, &c, &why) == 0, "eq (5) phase polynomial built")) {
		double ph[NMAX];

		for (size_t i = 0; i < 40; i++)
			ph[i] = pt[i].phase_deg;
		/* the test's own unwrapping: eq (5)'s lag is less than 270 degrees */
		for (size_t i = 0; i < 40; i++)
			if (i > 0 && ph[i] > ph[i - 1] + 180)
				ph[i] -= 360;
		for (size_t i = 0; i < 40; i++) {
			double r = sf_curves_phase_deg(&c, pt[i].freq_hz) - ph[i],
			       x = log(pt[i].freq_hz);

			for (int k = 0; k <= SF_PHASE_ORDER; k++) {
				dot[k] += r * pow(x, k);
				scale += fabs(ph[i] * pow(x, k));
			}
		}
		for (int k = 0; k <= SF_PHASE_ORDER; k++)
			worst = fmax(worst, fabs(dot[k]));
		check(worst < 1e-9 * scale,
		      "the phase polynomial is a least-squares fit (normal equations to %.3g of "
		      "%.3g)",
		      worst, scale);
		sf_curves_free(&c);
	}
}

static const char *said(const char *why)
{
	return why ? why : "nothing";
}

static void test_design_and_refusals(void)
{
	sf_point pt[8];
	sf_fit fit, before;
	sf_margins m, mb;
	sf_curves c;
	const char *why;
	int rc;

	check_rel(sf_design_ratio(144, 10 / TWO_PI), 14.4, 1e-12,
		  "design ratio: 144 rad/s over 10 rad/s");
	check(sf_design_ok(144, 10 / TWO_PI) && !sf_design_ok(144, 5) &&
		  sf_design_ok(144, 144 / (5 * TWO_PI)),
	      "design check: 5 times the cut-off passes, less fails");
	check(!sf_design_ok(144, 0) && !sf_design_ok(NAN, 1) && isnan(sf_design_ratio(144, -1)),
	      "design check: no cut-off, no check");

	points(&sets[0], 8, 0.1, 50, 0, 0, pt);
	pt[3].freq_hz = pt[5].freq_hz; /* out of order */
	memset(&fit, 0x5a, sizeof fit);
	before = fit;
	why = NULL;
	rc = sf_fit_eq5(pt, 8, &fit, &why);
	check(rc == -1 && why && memcmp(&fit, &before, sizeof fit) == 0,
	      "points out of order: the fit refuses, saying \"%s\", and writes nothing", said(why));
	memset(&m, 0x5a, sizeof m);
	mb = m;
	why = NULL;
	rc = sf_margins_of(pt, 8, &m, &why);
	check(rc == -1 && why && memcmp(&m, &mb, sizeof m) == 0,
	      "points out of order: the margins refuse, saying \"%s\"", said(why));
	why = NULL;
	rc = sf_curves_build(pt, 8, &c, &why);
	check(rc == -1 && why, "points out of order: no curves (%s)", said(why));

	points(&sets[0], 8, 0.1, 50, 0, 0, pt);
	pt[2].gain_db = NAN;
	why = NULL;
	rc = sf_fit_eq5(pt, 8, &fit, &why);
	check(rc == -1 && why, "a gain not a number: refused (%s)", said(why));
	why = NULL;
	rc = sf_fit_eq5(pt, SF_MIN_POINTS - 1, &fit, &why);
	check(rc == -1 && why, "too few points for eq (5): refused (%s)", said(why));
}

int main(void)
{
	test_recovery();
	test_optimum();
	test_far_zero();
	test_no_pole();
	test_split_read();
	test_margins();
	test_many_crossings();
	test_unwrap();
	test_peak();
	test_phase_poly();
	test_design_and_refusals();
	return check_done();
}
