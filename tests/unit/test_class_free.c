/*
 * tests/unit/test_class_free.c - the free bench in a class: a rig's factors
 * reach the physics, the sheet's procedure gives each answer's own value
 * within its tolerance of the truth on rigs at the corners of the spreads,
 * and with every factor 1 the bench is as outside a class.
 *
 *  - the physics: the textbook rig (ideal 1), released 15 mm, against the
 *    closed form of a linear bar with viscous and dry friction written here
 *    from labs/free.md: each half cycle decays by exp(-pi lambda / wd)
 *    about a rest line shifted tf / ka2 against the motion; the peaks'
 *    period and their heights, at the corners;
 *  - the truths: wn and nu on the rig against the same closed forms (nu
 *    through the decrement's least-squares fit over the revolution's
 *    cycles), and a neighbour at the opposite corner misses;
 *  - the sheet (the spring test and the first case, noise on) on rigs at
 *    the corners: own within tol of truth, 1.2 tol off not;
 *  - all factors 1: the very trace of a bench outside a class.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/session.h"
#include "../../labs/free.h"
#include "bench_check.h"
#include "class_check.h"

/* The default rig, from labs/free.md ("Defaults"), not the code's tables. */
#define K0 2000.0
#define A0 0.50
#define L0 0.75
#define I0 (1.77 * L0 * L0 / 3 + 0.05 * L0 * L0 + 0.15 * A0 * A0 / 3)
#define C0 0.22
#define TF0 0.025
#define CQ 0.01 /* AIR_QUADRATIC, labs/free.md "Constants" */
#define DRUM0 50.0
#define PULL 15.0

/* The swings' extremes, rad, of the linear bar with inertia I, viscous c
 * plus cq's equivalent 8 cq wn X / (3 pi) (air 1), friction tf, released
 * from X0 at rest: X[0] = X0, X[k] after k half cycles, until n of them
 * or the bar sticks. */
static size_t extremes(const double *f, double I, int air, double X0, double *X, size_t n,
		       double *wd_out)
{
	double ka2 = K0 * f[FREE_VARY_K] * A0 * A0, wn = sqrt(ka2 / I), d = TF0 * f[FREE_VARY_TF] / ka2;
	size_t k;

	X[0] = X0;
	for (k = 1; k < n; k++) {
		double c = C0 * f[FREE_VARY_C] + (air ? 8 * CQ * wn * X[k - 1] / (3 * M_PI) : 0);
		double lam = c / (2 * I), wd = sqrt(wn * wn - lam * lam);

		if (k == 1)
			*wd_out = wd;
		X[k] = (X[k - 1] - d) * exp(-M_PI * lam / wd) - d;
		if (X[k] <= d)
			break;
	}
	return k;
}

/* The trace's peaks (stylus furthest down), mm, and where they lie along
 * the paper, mm, each by the parabola through its sample and the two
 * beside it. */
static size_t trace_peaks(const lab_trace *t, double *x, double *y, size_t max)
{
	double *v = trace_values(t);
	size_t n = 0;

	for (size_t i = 1; i + 1 < t->nrows && n < max; i++) {
		double y0 = v[2 * (i - 1) + 1], y1 = v[2 * i + 1], y2 = v[2 * (i + 1) + 1];
		double h = v[2 * i] - v[2 * (i - 1)];

		if (y1 > y0 && y1 >= y2 && y1 > 0) {
			double den = y0 - 2 * y1 + y2, s = den != 0 ? 0.5 * (y0 - y2) / den : 0;

			x[n] = v[2 * i] + s * h;
			y[n] = y1 - 0.25 * (y0 - y2) * s;
			n++;
		}
	}
	free(v);
	return n;
}

static void test_physics(const double *f, const char *what)
{
	eng_bench *b = rig_bench_of(&lab_free, f, 3);
	char *err = NULL;
	const lab_trace *t;
	double px[64], py[64], X[160], wd = NAN;
	size_t np, nx;

	check(run(b, "set ideal 1; release 15; wait 6; record", &err) == 0, "%s: runs (%s)", what,
	      err ? err : "");
	t = b->sess->nreadings ? reading_trace(b->sess->readings[0], "paper") : NULL;
	if (!check(t != NULL, "%s: a trace", what)) {
		bench_free(b);
		return;
	}
	np = trace_peaks(t, px, py, 64);
	nx = extremes(f, I0, 0, PULL / (1000 * L0), X, 160, &wd);
	check(np >= 26 && nx > 52, "%s: %zu peaks on the paper, %zu swings in the closed form", what,
	      np, nx);
	/* the trace starts at the release, so its first peak is the
	 * extreme 2, its j-th (from 0) the extreme 2 (j + 1) */
	if (np >= 26) {
		check_rel((px[25] - px[0]) / 25 / DRUM0, 2 * M_PI / wd, 2e-5,
			  "%s: the period over 25 cycles is the damped one, 2 pi / wd", what);
		/* to about the trace's grid, 2^-13 mm */
		check_abs(py[9], 1000 * L0 * X[20], 1.5e-4, "%s: the 10th peak's height, mm", what);
		check_abs(py[25], 1000 * L0 * X[52], 1.5e-4, "%s: the 26th peak's height, mm", what);
	}
	check_rel(b->lab->get ? b->lab->get(b->model, FREE_K) : b->sess->initial[FREE_K], K0, 1e-12,
		  "%s: K shows its label", what);
	bench_free(b);
}

/* nu as a noiseless fit over the revolution's cycles (1 on, each a peak
 * 2n and the trough after it, on the paper with the crossing after it,
 * 0.5 mm or more), with the bar's inertia I. */
static double nu_fit(const double *f, double I)
{
	double X[400], wd = NAN, T = 300 / DRUM0, sx = 0, sy = 0, sxx = 0, sxy = 0, delta;
	size_t nx = extremes(f, I, 1, asin(PULL / (1000 * L0)), X, 400, &wd);
	int n = 0;

	for (size_t c = 1; 2 * c + 1 < nx; c++) {
		/* the swings slow by under 1e-4 as the air's share falls:
		 * the first half period stands for all */
		if ((2 * c + 1.5) * M_PI / wd > T || 1000 * L0 * X[2 * c + 1] < 0.5)
			break;
		sx += c;
		sy += log(X[2 * c] + X[2 * c + 1]);
		sxx += (double)c * c;
		sxy += c * log(X[2 * c] + X[2 * c + 1]);
		n++;
	}
	delta = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
	return delta / sqrt(4 * M_PI * M_PI + delta * delta);
}

static void test_truths(const double *lo, const double *hi)
{
	eng_session *s = session_new(&lab_free, 1);
	const lab_answer *wn = &free_answers[FREE_ANS_WN], *nu = &free_answers[FREE_ANS_NU];
	double a, c, lo_nu, hi_nu;
	char *cause = NULL;

	/* Seed 1's bar is within +-1 % of uniform: the truth's I is between. */
	wn->truth(lo, s, &a, &cause);
	check(a >= sqrt(K0 * lo[0] * A0 * A0 / (I0 + 0.01 * 1.77 * L0 * L0 / 3)) &&
		      a <= sqrt(K0 * lo[0] * A0 * A0 / (I0 - 0.01 * 1.77 * L0 * L0 / 3)) &&
		      fabs(a / sqrt(K0 * lo[0] * A0 * A0 / I0) - 1) > 1e-6,
	      "wn's truth %.5g is the rig's own bar's, not the uniform bar's %.5g", a,
	      sqrt(K0 * lo[0] * A0 * A0 / I0));
	wn->truth(hi, s, &c, &cause);
	check(!within(wn, a, c), "wn: the low corner's %.5g misses the high corner's %.5g", a, c);
	/* The closed form with the bar's I the wn truth implies. */
	nu->truth(lo, s, &lo_nu, &cause);
	check_rel(lo_nu, nu_fit(lo, K0 * lo[0] * A0 * A0 / (a * a)), 1e-9, "nu's truth, low corner");
	nu->truth(hi, s, &hi_nu, &cause);
	check_rel(hi_nu, nu_fit(hi, K0 * hi[0] * A0 * A0 / (c * c)), 1e-9, "nu's truth, high corner");
	check(!within(nu, lo_nu, hi_nu), "nu: the low corner's %.4g misses the high corner's %.4g",
	      lo_nu, hi_nu);
	check(lo_nu > 1.3 * C0 * lo[1] / (2 * sqrt(K0 * lo[0] * A0 * A0 * I0)),
	      "nu's truth %.4g holds the friction's share, above the viscous c / c_c", lo_nu);
	session_free(s);
}

/* The sheet's commands up to its first vibration case: the spring test,
 * the bar's measures and the trace with no added mass. */
static void test_sheet(const double *f, unsigned long seed, const char *what)
{
	eng_bench *b = rig_bench_of(&lab_free, f, seed);
	char *cmds = sheet_commands_of(free_sheet, "set M 0;"), *err = NULL;

	check(strstr(cmds, "hang 5") && strstr(cmds, "set M 0; release 15"),
	      "%s: the sheet's spring test and first case", what);
	check(run(b, cmds, &err) == 0, "%s: the sheet runs (%s)", what, err ? err : "");
	for (size_t i = 0; i < FREE_NANSWERS; i++) {
		const lab_answer *a = &free_answers[i];
		double truth = NAN, own = NAN;
		char *cause = NULL;

		if (a->truth(f, b->sess, &truth, &cause) || a->own(b->sess, &own, &cause)) {
			check(0, "%s: %s: %s", what, a->name, cause);
			free(cause);
			continue;
		}
		check(within(a, own, truth), "%s: %s from the readings %.5g, truth %.5g (%+.2f %%, tol %g %%)",
		      what, a->name, own, truth, 100 * (own / truth - 1), 100 * a->tol);
		check(!within(a, truth * (1 + 1.2 * a->tol) + a->tol_abs, truth) &&
			      !within(a, truth * (1 - 1.2 * a->tol) - a->tol_abs, truth),
		      "%s: %s off by 1.2 tol misses the mark", what, a->name);
	}
	free(cmds);
	bench_free(b);
}

/* Factors of 1: the very trace of a bench outside a class. */
static void test_ones(void)
{
	const double one[FREE_NVARY] = { 1, 1, 1 };
	eng_bench *a = rig_bench_of(&lab_free, one, 9), *b = new_bench(&lab_free, 9);
	const char *script = "hang 2; record; hang 0; release 15; wait 6; record";
	char *err = NULL;
	int same = 0;

	check(run(a, script, &err) == 0 && run(b, script, &err) == 0, "both run (%s)",
	      err ? err : "");
	if (a->sess->nreadings == 2 && b->sess->nreadings == 2) {
		const lab_trace *ta = reading_trace(a->sess->readings[1], "paper");
		const lab_trace *tb = reading_trace(b->sess->readings[1], "paper");
		double *va = ta ? trace_values(ta) : NULL, *vb = tb ? trace_values(tb) : NULL;

		same = va && vb && ta->nrows == tb->nrows && ta->nrows > 1000 &&
		       memcmp(va, vb, 2 * ta->nrows * sizeof *va) == 0 &&
		       reading_get(a->sess->readings[0], "ext_mm", NAN) ==
			       reading_get(b->sess->readings[0], "ext_mm", NAN);
		free(va);
		free(vb);
	}
	check(same, "factors 1: the same scale reading and the same trace as outside a class");
	bench_free(a);
	bench_free(b);
}

int main(void)
{
	double lo[FREE_NVARY], hi[FREE_NVARY], mix[FREE_NVARY], xim[FREE_NVARY];

	for (size_t j = 0; j < FREE_NVARY; j++) {
		lo[j] = 1 - free_vary[j].spread;
		hi[j] = 1 + free_vary[j].spread;
	}
	/* The friction's share largest (a soft spring, little oil, much
	 * friction) and least. */
	memcpy(mix, lo, sizeof mix);
	mix[FREE_VARY_TF] = hi[FREE_VARY_TF];
	memcpy(xim, hi, sizeof xim);
	xim[FREE_VARY_TF] = lo[FREE_VARY_TF];
	test_physics(lo, "low corner");
	test_physics(hi, "high corner");
	test_physics(mix, "friction's corner");
	test_truths(lo, hi);
	test_sheet(lo, 11, "sheet, low corner");
	test_sheet(hi, 12, "sheet, high corner");
	test_sheet(mix, 13, "sheet, friction's corner");
	test_sheet(xim, 14, "sheet, viscous corner");
	test_ones();
	return check_done();
}
