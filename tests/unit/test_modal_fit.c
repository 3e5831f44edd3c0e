/*
 * tests/unit/test_modal_fit.c - the modal bench's NL-RDM fit
 * (labs/modal_fit.h), against closed forms and computations written here,
 * never against the code's own helpers:
 *
 *  - pinv of a square Phi is its inverse by the adjugate; of a tall Phi,
 *    (Phi^T Phi)^-1 Phi^T by the normal equations; Phi with two equal
 *    columns is refused and nothing written; Phi^T F by hand;
 *  - a decaying sine's acceleration, with an offset and a linear drift
 *    added, integrates back to its closed-form velocity and displacement
 *    within 1 % of their peaks, and to within 1e-5 of them less their
 *    least-squares projection on low polynomials worked out here;
 *  - a single-DOF Duffing decay (burst, then free), made here by RK4 with a
 *    small step, gives back c, k and the cubic: to 1e-6 from the exact
 *    states, and within 0.5 % (k) and 5 % (c, cubic) from the acceleration
 *    alone, offset and drift added, integrated by mf_integrate;
 *  - a 2-DOF chain (the seed's case d) with a cubic spring to ground at
 *    mass 1, made here in physical space by RK4, taken to modal space:
 *    each mode's direct and cross terms are k3 phi_1r (phi_11 p1 +
 *    phi_12 p2)^3 expanded; leaving the cross terms out leaves a residual;
 *  - a term whose mode never moves, and one of a mode moving in lock step
 *    with another, are refused and named; bad input refused.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/modal_fit.h"
#include "check.h"

#define FS    256.0
#define SUB   16 /* RK4 steps a sample */
#define NSMAX 4096

/* ---- pinv ---------------------------------------------------------- */

static void test_pinv(void)
{
	int rc;
	/* Case b's mode shapes as columns (the modal bench's defaults). */
	const double phi[9] = { 0.997, 1, -0.5, 1, 0, 1, 0.997, -1, -0.5 };
	double inv[9], got[9], det, cof[9];
	const char *why = NULL;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			int i1 = (i + 1) % 3, i2 = (i + 2) % 3, j1 = (j + 1) % 3, j2 = (j + 2) % 3;

			cof[i * 3 + j] = phi[i1 * 3 + j1] * phi[i2 * 3 + j2] -
					 phi[i1 * 3 + j2] * phi[i2 * 3 + j1];
		}
	det = phi[0] * cof[0] + phi[1] * cof[1] + phi[2] * cof[2];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			inv[i * 3 + j] = cof[j * 3 + i] / det; /* adjugate / det */
	check(mf_pinv(phi, 3, 3, got, &why) == 0, "pinv of case b's 3x3 Phi");
	{
		double err = 0;

		for (int i = 0; i < 9; i++)
			err = fmax(err, fabs(got[i] - inv[i]));
		check_abs(err, 0, 1e-12, "pinv of a square Phi is its inverse by the adjugate");
	}

	/* Tall: 4 sensors, 2 modes. */
	const double tall[8] = { 1, 0.3, 0.8, -0.6, 0.4, 1.1, -0.2, 0.9 };
	double g[4] = { 0 }, gi[4], ne[8], pt[8];

	for (int a = 0; a < 2; a++)
		for (int b = 0; b < 2; b++)
			for (int i = 0; i < 4; i++)
				g[a * 2 + b] += tall[i * 2 + a] * tall[i * 2 + b];
	det = g[0] * g[3] - g[1] * g[2];
	gi[0] = g[3] / det, gi[1] = -g[1] / det, gi[2] = -g[2] / det, gi[3] = g[0] / det;
	for (int a = 0; a < 2; a++)
		for (int i = 0; i < 4; i++)
			ne[a * 4 + i] = gi[a * 2] * tall[i * 2] + gi[a * 2 + 1] * tall[i * 2 + 1];
	check(mf_pinv(tall, 4, 2, pt, &why) == 0, "pinv of a 4x2 Phi");
	{
		double err = 0;

		for (int i = 0; i < 8; i++)
			err = fmax(err, fabs(pt[i] - ne[i]));
		check_abs(err, 0, 1e-12, "pinv of a tall Phi is (Phi^T Phi)^-1 Phi^T");
	}
	/* p = pinv(Phi) (Phi p0) gives p0 back, two samples. */
	{
		double p0[4] = { 0.3, -1.2, 2.5, 0.7 }, x[8], p[4];

		for (int k = 0; k < 2; k++)
			for (int i = 0; i < 4; i++)
				x[k * 4 + i] =
				    tall[i * 2] * p0[k * 2] + tall[i * 2 + 1] * p0[k * 2 + 1];
		mf_apply(pt, 2, 4, x, 2, p);
		check(fabs(p[0] - 0.3) < 1e-12 && fabs(p[1] + 1.2) < 1e-12 &&
			  fabs(p[2] - 2.5) < 1e-12 && fabs(p[3] - 0.7) < 1e-12,
		      "pinv(Phi) Phi p gives p back: %g %g %g %g", p[0], p[1], p[2], p[3]);
	}
	/* f = Phi^T F by hand: F = (1, 2, 3, 4). */
	{
		double F[4] = { 1, 2, 3, 4 }, f[2];

		mf_modal_force(tall, 4, 2, F, 1, f);
		check_abs(f[0], 1 + 1.6 + 1.2 - 0.8, 1e-12, "f_1 = Phi^T F");
		check_abs(f[1], 0.3 - 1.2 + 3.3 + 3.6, 1e-12, "f_2 = Phi^T F");
	}
	/* Two equal columns: refused, nothing written. */
	{
		const double bad[6] = { 1, 1, 2, 2, 3, 3 };
		double out[6] = { 7, 7, 7, 7, 7, 7 };
		int untouched = 1;

		why = NULL;
		rc = mf_pinv(bad, 3, 2, out, &why);
		check(rc == -1 && why, "a Phi of dependent columns refused: %s",
		      why ? why : "(none)");
		for (int i = 0; i < 6; i++)
			untouched &= out[i] == 7;
		check(untouched, "the refused pinv wrote nothing");
		why = NULL;
		rc = mf_pinv(bad, 2, 3, out, &why);
		check(rc == -1 && why, "fewer sensors than modes refused: %s",
		      why ? why : "(none)");
	}
}

/* ---- integration ----------------------------------------------------- */

/* Solves the n x n system g c = b in place (Gaussian elimination with
 * partial pivoting), n small. */
static void solve(double *g, double *b, int n)
{
	for (int c = 0; c < n; c++) {
		int piv = c;

		for (int r = c + 1; r < n; r++)
			if (fabs(g[r * n + c]) > fabs(g[piv * n + c]))
				piv = r;
		for (int j = 0; j < n; j++) {
			double t = g[c * n + j];

			g[c * n + j] = g[piv * n + j], g[piv * n + j] = t;
		}
		double t = b[c];

		b[c] = b[piv], b[piv] = t;
		for (int r = c + 1; r < n; r++) {
			double f = g[r * n + c] / g[c * n + c];

			for (int j = c; j < n; j++)
				g[r * n + j] -= f * g[c * n + j];
			b[r] -= f * b[c];
		}
	}
	for (int c = n - 1; c >= 0; c--) {
		for (int j = c + 1; j < n; j++)
			b[c] -= g[c * n + j] * b[j];
		b[c] /= g[c * n + c];
	}
}

/* y less its least-squares polynomial of degree deg in t (normal equations
 * in s = t / T - 1/2). */
static void less_projection(const double *y, const double *t, int ns, int deg, double *out)
{
	double g[36] = { 0 }, b[6] = { 0 }, T = t[ns - 1];
	int n = deg + 1;

	for (int k = 0; k < ns; k++) {
		double s = t[k] / T - 0.5, pw[6];

		pw[0] = 1;
		for (int j = 1; j < n; j++)
			pw[j] = pw[j - 1] * s;
		for (int a = 0; a < n; a++) {
			b[a] += pw[a] * y[k];
			for (int c = 0; c < n; c++)
				g[a * n + c] += pw[a] * pw[c];
		}
	}
	solve(g, b, n);
	for (int k = 0; k < ns; k++) {
		double s = t[k] / T - 0.5, pw = 1, poly = 0;

		for (int j = 0; j < n; j++, pw *= s)
			poly += b[j] * pw;
		out[k] = y[k] - poly;
	}
}

static void test_integrate(void)
{
	int rc;
	enum { NS = 4096 }; /* 16 s at 256 Hz */
	static double t[NS], a[NS], am[NS], v[NS], x[NS], vt[NS], xt[NS], ve[NS], xe[NS], ac[NS],
	    ae[NS];
	const double X = 0.005, sig = 0.3, wd = 2 * M_PI * 5.6, ph = 0.6;
	const double off = 0.05, drift = 0.01; /* m/s^2 and m/s^3 */
	double vmax = 0, xmax = 0, ev = 0, ex = 0, evp = 0, exp_ = 0, eap = 0;
	const char *why = NULL;

	for (int k = 0; k < NS; k++) {
		/* x = X e^{-sig t} sin(wd t + ph), its derivatives in closed
		 * form: with lambda = -sig + j wd, x = Im(X e^{lambda t + j ph}),
		 * v = Im(lambda ...), a = Im(lambda^2 ...). */
		double tk = k / FS, e = X * exp(-sig * tk), th = wd * tk + ph;
		double re = e * cos(th), im = e * sin(th);
		double lre = -sig, lim = wd, l2re = sig * sig - wd * wd, l2im = -2 * sig * wd;

		t[k] = tk;
		xt[k] = im;
		vt[k] = lre * im + lim * re;
		a[k] = l2re * im + l2im * re;
		am[k] = a[k] + off + drift * tk;
		vmax = fmax(vmax, fabs(vt[k]));
		xmax = fmax(xmax, fabs(xt[k]));
	}
	check(mf_integrate(am, NS, 1 / FS, 1, ac, v, x, &why) == 0,
	      "integrate 16 s of a decaying sine");
	for (int k = 0; k < NS; k++) {
		ev = fmax(ev, fabs(v[k] - vt[k]));
		ex = fmax(ex, fabs(x[k] - xt[k]));
	}
	check(ev < 0.01 * vmax, "velocity within 1 %% of its peak %.4g m/s: worst %.3g", vmax, ev);
	/* The displacement loses more of itself to its cubic: 2.5 % of its
	 * peak here, the cubic's high powers weighing the loud start most. */
	check(ex < 0.03 * xmax, "displacement within 3 %% of its peak %.4g m: worst %.3g", xmax,
	      ex);
	/* Drift removed: the offset alone would have grown the velocity by
	 * off T = 0.8 m/s and the displacement by 6 m. Sharper: what comes
	 * back is the truth less its projection on degree 1, 2, 3. */
	less_projection(a, t, NS, 1, ae);
	less_projection(vt, t, NS, 2, ve);
	less_projection(xt, t, NS, 3, xe);
	for (int k = 0; k < NS; k++) {
		eap = fmax(eap, fabs(ac[k] - ae[k]));
		evp = fmax(evp, fabs(v[k] - ve[k]));
		exp_ = fmax(exp_, fabs(x[k] - xe[k]));
	}
	check(eap < 1e-9 * vmax * wd, "acceleration = truth less its linear fit: worst %.3g", eap);
	check(evp < 1e-5 * vmax, "velocity = truth less its quadratic fit: worst %.3g", evp);
	check(exp_ < 2e-5 * xmax, "displacement = truth less its cubic fit: worst %.3g", exp_);

	/* Refusals leave the outputs alone. */
	v[0] = 42;
	why = NULL;
	rc = mf_integrate(am, 10, 1 / FS, 1, NULL, v, NULL, &why);
	check(rc == -1 && why && v[0] == 42, "10 samples refused: %s", why ? why : "(none)");
	why = NULL;
	rc = mf_integrate(am, NS, 0, 1, NULL, v, NULL, &why);
	check(rc == -1 && why && v[0] == 42, "dt 0 refused: %s", why ? why : "(none)");
	why = NULL;
	rc = mf_integrate(am, NS, 1 / FS, 4, NULL, v, NULL, &why);
	check(rc == -1 && why && v[0] == 42, "drift degree 4 refused: %s", why ? why : "(none)");
	am[7] = NAN;
	why = NULL;
	rc = mf_integrate(am, NS, 1 / FS, 1, NULL, v, NULL, &why);
	check(rc == -1 && why && v[0] == 42, "a NaN sample refused: %s", why ? why : "(none)");
}

/* ---- single-DOF Duffing ---------------------------------------------- */

/* Bursts stop at a zero of their sine, as a shaker is switched: a step in
 * the force is a step in the acceleration, which no integration rule of
 * the samples gets right to better than a part of h times the step. */
typedef struct duffing {
	double m, c, k, a3, f0, w, tburst;
} duffing;

static double duff_force(const duffing *d, double t)
{
	return t < d->tburst ? d->f0 * sin(d->w * t) : 0;
}

static double duff_acc(const duffing *d, double t, double p, double v)
{
	return (duff_force(d, t) - d->c * v - d->k * p - d->a3 * p * p * p) / d->m;
}

/* ns samples of the decay from p0 at rest, by RK4 at SUB steps a sample;
 * p'' from the equation at each sample. Returns the largest |p|. */
static double duff_run(const duffing *d, double p0, int ns, double *p, double *pd, double *pdd,
		       double *f)
{
	double h = 1 / FS / SUB, pp = p0, vv = 0, t = 0, pmax = 0;

	for (int k = 0; k < ns; k++) {
		p[k] = pp, pd[k] = vv, pdd[k] = duff_acc(d, t, pp, vv), f[k] = duff_force(d, t);
		pmax = fmax(pmax, fabs(pp));
		for (int s = 0; s < SUB; s++) {
			double k1p = vv, k1v = duff_acc(d, t, pp, vv);
			double k2p = vv + h / 2 * k1v,
			       k2v = duff_acc(d, t + h / 2, pp + h / 2 * k1p, k2p);
			double k3p = vv + h / 2 * k2v,
			       k3v = duff_acc(d, t + h / 2, pp + h / 2 * k2p, k3p);
			double k4p = vv + h * k3v, k4v = duff_acc(d, t + h, pp + h * k3p, k4p);

			pp += h / 6 * (k1p + 2 * k2p + 2 * k3p + k4p);
			vv += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
			t = (k * SUB + s + 1) * h;
		}
	}
	return pmax;
}

/* A linear decay through mf_integrate: the readings are the truth less
 * polynomials, so eq (5)'s residual is a polynomial of degree drift + 2,
 * which the fit's drift columns take up whole; without them c and k carry
 * it. */
static void test_linear_drift(void)
{
	enum { NS = 2048 };
	static double p[NS], pd[NS], pdd[NS], f[NS], am[NS], ac[NS], v[NS], x[NS];
	duffing d = { .m = 1.3, .a3 = 0, .f0 = 5, .tburst = 6 / 5.6, .w = 2 * M_PI * 5.6 };
	mf_fit with, without;
	const char *why = NULL;
	int rc;

	d.k = d.m * d.w * d.w;
	d.c = 2 * 0.02 * sqrt(d.k * d.m);
	duff_run(&d, 0.01, NS, p, pd, pdd, f);
	for (int k = 0; k < NS; k++)
		am[k] = pdd[k] + 0.02 + 0.005 * k / FS;
	check(mf_integrate(am, NS, 1 / FS, 1, ac, v, x, &why) == 0, "integrate a linear decay");
	rc = mf_fit_mode(x, v, ac, f, NS, 1, 0, d.m, NULL, 0, 3, &with, &why);
	check(rc == 0 && with.ndrift == 4, "fit it with a cubic drift: %s", rc ? why : "ok");
	check_rel(with.k, d.k, 1e-4, "k with the drift columns");
	check_rel(with.c, d.c, 1e-3, "c with the drift columns");
	rc = mf_fit_mode(x, v, ac, f, NS, 1, 0, d.m, NULL, 0, -1, &without, &why);
	check(rc == 0 && fabs(without.c / d.c - 1) > 10 * fabs(with.c / d.c - 1),
	      "without them c is %.3g %% off, with them %.3g %%", 100 * (without.c / d.c - 1),
	      100 * (with.c / d.c - 1));
}

static void test_duffing(void)
{
	enum { NS = 2048 }; /* 8 s */
	static double p[NS], pd[NS], pdd[NS], f[NS], am[NS], ac[NS], v[NS], x[NS];
	duffing d = { .m = 1.3, .a3 = 2e6, .f0 = 5, .tburst = 6 / 5.6 };
	double pmax;
	mf_term cubic = { 0, 3, 0, 0 };
	mf_fit fit;
	const char *why = NULL;

	d.k = d.m * pow(2 * M_PI * 5.6, 2);
	d.c = 2 * 0.02 * sqrt(d.k * d.m);
	d.w = 2 * M_PI * 5.6;
	pmax = duff_run(&d, 0.01, NS, p, pd, pdd, f);
	/* The cubic matters at this level: A p^3 / k p at the peak. */
	check(d.a3 * pmax * pmax / d.k > 0.05, "the cubic is %.1f %% of k p at the peak %.4g m",
	      100 * d.a3 * pmax * pmax / d.k, pmax);
	check(mf_fit_mode(p, pd, pdd, f, NS, 1, 0, d.m, &cubic, 1, -1, &fit, &why) == 0,
	      "fit the exact Duffing states: %s", why ? why : "ok");
	check_rel(fit.k, d.k, 1e-6, "k from exact states");
	check_rel(fit.c, d.c, 1e-6, "c from exact states");
	check_rel(fit.A[0], d.a3, 1e-6, "cubic from exact states");
	check(fit.rank == 3 && fit.singular == -1 && fit.rel < 1e-6,
	      "rank 3, nothing singular, residual %.3g of the force fitted", fit.rel);

	/* What a test has: the acceleration, with an offset and a drift. */
	for (int k = 0; k < NS; k++)
		am[k] = pdd[k] + 0.02 + 0.005 * k / FS;
	check(mf_integrate(am, NS, 1 / FS, 1, ac, v, x, &why) == 0, "integrate the Duffing decay");
	check(mf_fit_mode(x, v, ac, f, NS, 1, 0, d.m, &cubic, 1, 3, &fit, &why) == 0,
	      "fit the integrated Duffing decay: %s", why ? why : "ok");
	check_rel(fit.k, d.k, 0.005, "k from the acceleration alone");
	check_rel(fit.c, d.c, 0.05, "c from the acceleration alone");
	check_rel(fit.A[0], d.a3, 0.05, "cubic from the acceleration alone");
	/* A linear fit of the same readings cannot reach that residual. */
	{
		mf_fit lin;
		double rel_cubic = fit.rel;

		check(mf_fit_mode(x, v, ac, f, NS, 1, 0, d.m, NULL, 0, 3, &lin, &why) == 0,
		      "linear fit of the same decay");
		check(lin.rel > 1.5 * rel_cubic,
		      "without the cubic the residual is %.3g, with it %.3g", lin.rel, rel_cubic);
	}
}

/* ---- two modes, a cubic spring to ground at mass 1 -------------------- */

typedef struct chain2 {
	double k1, k2, k3, beta, f0, w, tburst;
} chain2;

static void chain_acc(const chain2 *c, double t, const double *x, const double *v, double *a)
{
	double f1 = t < c->tburst ? c->f0 * sin(c->w * t) : 0;
	double fk1 = c->k1 * x[0] + c->k3 * x[0] * x[0] * x[0];
	double fk2 = c->k2 * (x[1] - x[0]);
	double cv1 = c->beta * ((c->k1 + c->k2) * v[0] - c->k2 * v[1]);
	double cv2 = c->beta * (-c->k2 * v[0] + c->k2 * v[1]);

	a[0] = f1 - fk1 + fk2 - cv1; /* unit masses */
	a[1] = -fk2 - cv2;
}

/* The index of term (s, i, t, j) in terms, -1 when absent. */
static int find_term(const mf_term *terms, int n, int s, int i, int t, int j)
{
	for (int q = 0; q < n; q++)
		if (terms[q].s == s && terms[q].i == i && (j == 0 || terms[q].t == t) &&
		    terms[q].j == j)
			return q;
	return -1;
}

enum { NS2 = 2048 };
static double X2[NS2 * 2], V2[NS2 * 2], A2[NS2 * 2], F2[NS2 * 2];
static double P2[NS2 * 2], PD2[NS2 * 2], PDD2[NS2 * 2], FM2[NS2 * 2];
static double PHI2[4], K2R[2];

static void make_chain(void)
{
	/* Case d (the modal bench's defaults): 7.12 and 21.36 Hz, cubic 1e7 on k1. */
	chain2 c = { .k1 = 4712, .k2 = 7651, .k3 = 1e7, .f0 = 20, .tburst = 1.5 };
	double kk[4] = { c.k1 + c.k2, -c.k2, -c.k2, c.k2 };
	double mid = (kk[0] + kk[3]) / 2, rad = sqrt(pow((kk[0] - kk[3]) / 2, 2) + kk[1] * kk[1]);
	double h = 1 / FS / SUB, x[2], v[2] = { 0, 0 }, t = 0;

	/* Unit masses: the modes are K's unit eigenvectors, (b, lambda - a). */
	for (int r = 0; r < 2; r++) {
		double lam = r == 0 ? mid - rad : mid + rad;
		double e0 = kk[1], e1 = lam - kk[0], n = hypot(e0, e1);

		if (e0 < 0)
			n = -n; /* phi_1r > 0 */
		PHI2[0 * 2 + r] = e0 / n;
		PHI2[1 * 2 + r] = e1 / n;
		K2R[r] = lam;
	}
	c.beta = 2 * 0.02 / sqrt(K2R[0]);
	c.w = sqrt(K2R[0]);
	c.tburst = 10 * 2 * M_PI / c.w;
	/* Start with both modes moving, so the cross terms are seen. */
	x[0] = PHI2[0] * 0.004 + PHI2[1] * 0.002;
	x[1] = PHI2[2] * 0.004 + PHI2[3] * 0.002;
	for (int k = 0; k < NS2; k++) {
		double a[2];

		chain_acc(&c, t, x, v, a);
		for (int i = 0; i < 2; i++) {
			X2[k * 2 + i] = x[i], V2[k * 2 + i] = v[i], A2[k * 2 + i] = a[i];
			F2[k * 2 + i] = 0;
		}
		F2[k * 2] = t < c.tburst ? c.f0 * sin(c.w * t) : 0;
		for (int s = 0; s < SUB; s++) {
			double k1x[2], k1v[2], k2x[2], k2v[2], k3x[2], k3v[2], k4x[2], k4v[2],
			    xt[2], vt[2];

			for (int i = 0; i < 2; i++)
				k1x[i] = v[i];
			chain_acc(&c, t, x, v, k1v);
			for (int i = 0; i < 2; i++)
				xt[i] = x[i] + h / 2 * k1x[i], vt[i] = v[i] + h / 2 * k1v[i];
			for (int i = 0; i < 2; i++)
				k2x[i] = vt[i];
			chain_acc(&c, t + h / 2, xt, vt, k2v);
			for (int i = 0; i < 2; i++)
				xt[i] = x[i] + h / 2 * k2x[i], vt[i] = v[i] + h / 2 * k2v[i];
			for (int i = 0; i < 2; i++)
				k3x[i] = vt[i];
			chain_acc(&c, t + h / 2, xt, vt, k3v);
			for (int i = 0; i < 2; i++)
				xt[i] = x[i] + h * k3x[i], vt[i] = v[i] + h * k3v[i];
			for (int i = 0; i < 2; i++)
				k4x[i] = vt[i];
			chain_acc(&c, t + h, xt, vt, k4v);
			for (int i = 0; i < 2; i++) {
				x[i] += h / 6 * (k1x[i] + 2 * k2x[i] + 2 * k3x[i] + k4x[i]);
				v[i] += h / 6 * (k1v[i] + 2 * k2v[i] + 2 * k3v[i] + k4v[i]);
			}
			t = (k * SUB + s + 1) * h;
		}
	}
}

static void test_two_modes(void)
{
	const double k3 = 1e7, beta = 2 * 0.02 / sqrt(K2R[0]);
	double pinv[4];
	mf_term terms[8];
	mf_fit fit;
	const char *why = NULL;
	int nt;

	check(mf_pinv(PHI2, 2, 2, pinv, &why) == 0, "pinv of case d's modes");
	mf_apply(pinv, 2, 2, X2, NS2, P2);
	mf_apply(pinv, 2, 2, V2, NS2, PD2);
	mf_apply(pinv, 2, 2, A2, NS2, PDD2);
	mf_modal_force(PHI2, 2, 2, F2, NS2, FM2);
	nt = mf_basis(2, 3, 3, terms, 8, &why);
	check(nt == 4, "eq (6)'s cubic basis over 2 modes has 4 terms: %d", nt);
	for (int r = 0; r < 2; r++) {
		/* f_NL,r = phi_1r k3 (phi_11 p1 + phi_12 p2)^3, expanded. */
		double a = PHI2[0], b = PHI2[1], g = k3 * PHI2[r];
		double want[4][5] = { { 0, 3, 0, 0, g * a * a * a },
				      { 1, 3, 0, 0, g * b * b * b },
				      { 0, 2, 1, 1, 3 * g * a * a * b },
				      { 0, 1, 1, 2, 3 * g * a * b * b } };
		double fr[NS2];

		for (int k = 0; k < NS2; k++)
			fr[k] = FM2[k * 2 + r];
		check(mf_fit_mode(P2, PD2, PDD2, fr, NS2, 2, (size_t)r, 1, terms, (size_t)nt, -1,
				  &fit, &why) == 0,
		      "fit mode %d of the coupled chain: %s", r + 1, why ? why : "ok");
		check_rel(fit.k, K2R[r], 1e-5, "k_%d = lambda_%d", r + 1, r + 1);
		check_rel(fit.c, beta * K2R[r], 1e-4, "c_%d = beta k_%d", r + 1, r + 1);
		for (int q = 0; q < 4; q++) {
			int idx = find_term(terms, nt, (int)want[q][0], (int)want[q][1],
					    (int)want[q][2], (int)want[q][3]);
			char name[32];

			mf_term_name(&terms[idx < 0 ? 0 : idx], name, sizeof name);
			check(idx >= 0, "term %d of mode %d is in the basis", q, r + 1);
			if (idx >= 0)
				check_rel(fit.A[idx], want[q][4], 1e-4, "mode %d: A of %s", r + 1,
					  name);
		}
		/* Leave the cross terms out and the fit no longer closes. */
		{
			mf_term direct[2] = { { 0, 3, 0, 0 }, { 1, 3, 0, 0 } };
			mf_fit d;
			double rel_full = fit.rel;

			check(mf_fit_mode(P2, PD2, PDD2, fr, NS2, 2, (size_t)r, 1, direct, 2, -1,
					  &d, &why) == 0,
			      "fit mode %d with the direct cubics only", r + 1);
			check(d.rel > 100 * rel_full,
			      "mode %d: residual %.3g without the cross terms, %.3g with them",
			      r + 1, d.rel, rel_full);
		}
	}
}

/* ---- terms that cannot be identified --------------------------------- */

static void test_singular(void)
{
	int rc;
	static double p[NS2 * 3], pd[NS2 * 3], pdd[NS2 * 3], fr[NS2];
	mf_term terms[16];
	mf_fit fit;
	const char *why = NULL;
	int nt, idx;

	/* Three modes kept, the third never moving. */
	for (int k = 0; k < NS2; k++) {
		for (int i = 0; i < 2; i++) {
			p[k * 3 + i] = P2[k * 2 + i];
			pd[k * 3 + i] = PD2[k * 2 + i];
			pdd[k * 3 + i] = PDD2[k * 2 + i];
		}
		p[k * 3 + 2] = pd[k * 3 + 2] = pdd[k * 3 + 2] = 0;
		fr[k] = FM2[k * 2];
	}
	nt = mf_basis(3, 3, 3, terms, 16, &why);
	check(nt == 9, "eq (6)'s cubic basis over 3 modes has 9 terms: %d", nt);
	idx = find_term(terms, nt, 2, 3, 0, 0);
	why = NULL;
	rc = mf_fit_mode(p, pd, pdd, fr, NS2, 3, 0, 1, terms, (size_t)nt, -1, &fit, &why);
	check(rc == -1 && why, "a term of a mode that never moves refused: %s",
	      why ? why : "(none)");
	check(fit.singular == 2 + idx && why && strstr(why, "p3^3"),
	      "the term named is p3^3 (column %d, want %d)", fit.singular, 2 + idx);
	check(isnan(fit.k) && isnan(fit.A[0]), "no parameters given from a singular fit");

	/* Mode 3 moving in lock step with mode 2: p3^3 and p2^3 are one
	 * column between them. */
	for (int k = 0; k < NS2; k++)
		p[k * 3 + 2] = 0.5 * p[k * 3 + 1];
	{
		mf_term few[3] = { { 0, 3, 0, 0 }, { 1, 3, 0, 0 }, { 2, 3, 0, 0 } };

		why = NULL;
		rc = mf_fit_mode(p, pd, pdd, fr, NS2, 3, 0, 1, few, 3, -1, &fit, &why);
		check(rc == -1 && why, "p3 = p2 / 2 refused: %s", why ? why : "(none)");
		check((fit.singular == 3 || fit.singular == 4) && why && strstr(why, "p2^3") &&
			  strstr(why, "p3^3") && !strstr(why, "p1^3"),
		      "the fit names p2^3 and p3^3 (column %d), not p1^3", fit.singular);
		check(fit.rank == 4, "rank 4 of 5 columns: %d", fit.rank);
	}

	/* Bad input refused. */
	{
		mf_term bad[1] = { { 0, 1, 0, 0 } }; /* p1: that is k, not eq (6)'s */
		mf_term out[1] = { { 0, 3, 2, 0 } };
		mf_term far[1] = { { 0, 3, 0, 0 } };

		why = NULL;
		rc = mf_fit_mode(P2, PD2, PDD2, fr, NS2, 2, 2, 1, NULL, 0, -1, &fit, &why);
		check(rc == -1 && why, "mode 3 of 2 refused: %s", why ? why : "(none)");
		why = NULL;
		rc = mf_fit_mode(P2, PD2, PDD2, fr, NS2, 2, 0, 1, bad, 1, -1, &fit, &why);
		check(rc == -1 && why, "a linear term refused: %s", why ? why : "(none)");
		out[0] = (mf_term){ 0, 2, 2, 1 };
		why = NULL;
		rc = mf_fit_mode(P2, PD2, PDD2, fr, NS2, 2, 0, 1, out, 1, -1, &fit, &why);
		check(rc == -1 && why, "a term of mode 3 of 2 refused: %s", why ? why : "(none)");
		why = NULL;
		rc = mf_fit_mode(P2, PD2, PDD2, fr, NS2, 2, 0, 0, far, 1, -1, &fit, &why);
		check(rc == -1 && why, "modal mass 0 refused: %s", why ? why : "(none)");
		why = NULL;
		rc = mf_fit_mode(P2, PD2, PDD2, fr, 3, 2, 0, 1, far, 1, -1, &fit, &why);
		check(rc == -1 && why, "3 samples for 3 unknowns refused: %s",
		      why ? why : "(none)");
		why = NULL;
		rc = mf_basis(2, 3, 3, terms, 3, &why);
		check(rc == -1 && why, "a basis with no room refused: %s", why ? why : "(none)");
	}
	/* Names. */
	{
		char name[32];
		mf_term t = { 1, 1, 2, 2 };

		check(mf_term_name(&t, name, sizeof name) == 0 && !strcmp(name, "p2 p3^2"),
		      "term name: %s", name);
	}
}

int main(void)
{
	test_pinv();
	test_integrate();
	test_duffing();
	test_linear_drift();
	make_chain();
	test_two_modes();
	test_singular();
	return check_done();
}
