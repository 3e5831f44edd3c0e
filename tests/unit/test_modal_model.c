/*
 * tests/unit/test_modal_model.c - the modal bench's structure model
 * (labs/modal.h) against what it must hold: natural frequencies against
 * closed forms (the free-free and fixed-fixed chains, the 2-DOF harmonic
 * case) and against the roots of the characteristic polynomial found
 * here; the shapes' normalisation and modal masses; the linear response to
 * a sine against H(w) = (K - w^2 M + j w C)^-1; the cubic spring's energy
 * and its backbone against harmonic balance; chop independence.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/modal.h"
#include "check.h"

/* The defaults, with ideal 1: the structure alone, without the shakers'
 * armatures (test_shakers_attached looks at those). */
static void defaults(double *p)
{
	for (size_t i = 0; i < MODAL_NPARAMS; i++)
		p[i] = modal_params[i].def;
	p[MODAL_IDEAL] = 1;
}

static modal_model *make(const double *p)
{
	modal_model *m = modal_model_new(p);

	if (!m) {
		check(0, "the model starts");
		exit(check_done());
	}
	return m;
}

static void run(modal_model *m, long ticks)
{
	char *cause = NULL;

	if (modal_model_advance(m, ticks, &cause)) {
		check(0, "advance: %s", cause);
		free(cause);
		exit(check_done());
	}
}

static void must(int rc, char *cause, const char *what)
{
	if (rc) {
		check(0, "%s: %s", what, cause ? cause : "?");
		free(cause);
		exit(check_done());
	}
}

/* The chain's K written out here: k12 and k23, supports ks at both ends
 * (supported), or end springs k12 and k23 to ground (grounded). */
static void chain_k(const double *p, double K[3][3])
{
	double a = p[MODAL_K12], b = p[MODAL_K23], e1 = 0, e3 = 0;

	if (p[MODAL_CASE] == MODAL_SUPPORTED)
		e1 = e3 = p[MODAL_KS];
	if (p[MODAL_CASE] == MODAL_GROUNDED) {
		e1 = a;
		e3 = b;
	}
	double k[3][3] = { { a + e1, -a, 0 }, { -a, a + b, -b }, { 0, -b, b + e3 } };
	memcpy(K, k, sizeof k);
}

static double det3(double A[3][3])
{
	return A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
	       A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
	       A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
}

static double charpoly(const double K[3][3], const double m[3], double lam)
{
	double A[3][3];

	memcpy(A, K, sizeof A);
	for (int i = 0; i < 3; i++)
		A[i][i] -= lam * m[i];
	return det3(A);
}

/* The roots of det(K - lam M) by a scan for sign changes and bisection. */
static int roots(const double K[3][3], const double m[3], double top, double out[3])
{
	int n = 0;
	double step = top / 200000, lo = 0, flo = charpoly(K, m, 0);

	for (int i = 1; i <= 200000 && n < 3; i++) {
		double hi = i * step, fhi = charpoly(K, m, hi);

		if ((flo < 0) != (fhi < 0)) {
			double a = lo, b = hi, fa = flo;

			for (int it = 0; it < 200; it++) {
				double c = 0.5 * (a + b), fc = charpoly(K, m, c);

				if ((fc < 0) == (fa < 0)) {
					a = c;
					fa = fc;
				} else {
					b = c;
				}
			}
			out[n++] = 0.5 * (a + b);
		}
		lo = hi;
		flo = fhi;
	}
	return n;
}

static void test_freefree(void)
{
	double p[MODAL_NPARAMS];
	modal_model *m;
	const modal_modes *md;
	double w2 = 1230.0 / 1.0;

	defaults(p);
	p[MODAL_CASE] = MODAL_FREEFREE;
	m = make(p);
	md = modal_model_modes(m);
	check(md->n == 3, "free-free: three modes");
	check_abs(md->freq_hz[0], 0, 1e-6, "free-free: the rigid mode at 0 Hz");
	check_rel(md->omega[1], sqrt(w2), 1e-9, "free-free: mode 2 at sqrt(k/m)");
	check_rel(md->omega[2], sqrt(3 * w2), 1e-9, "free-free: mode 3 at sqrt(3k/m)");
	check_rel(md->freq_hz[1], 5.58, 0.005, "free-free: 5.58 Hz (labs/modal.md)");
	check_rel(md->freq_hz[2], 9.67, 0.005, "free-free: 9.67 Hz");
	{
		double want[3][3] = { { 1, 1, -0.5 }, { 1, 0, 1 }, { 1, -1, -0.5 } };
		double err = 0;

		for (int i = 0; i < 3; i++)
			for (int r = 0; r < 3; r++)
				err = fmax(err, fabs(md->phi[i][r] - want[i][r]));
		check(err < 1e-9, "free-free shapes [1 1 1], [1 0 -1], [-0.5 1 -0.5] (off by %.2g)",
		      err);
	}
	/* no supports: C is exactly beta K, with beta 2 zeta / omega_2 */
	{
		const modal_struct *s = modal_model_structure(m);
		double K[3][3], beta = 2 * p[MODAL_ZETA] / sqrt(w2), err = 0;

		chain_k(p, K);
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				err = fmax(err, fabs(s->C[i][j] - beta * K[i][j]));
		check(err < 1e-12, "free-free: C = (2 zeta / omega_2) K (off by %.2g)", err);
		check_rel(md->zeta[1], p[MODAL_ZETA], 1e-9, "free-free: zeta at mode 2");
		check_rel(md->zeta[2], p[MODAL_ZETA] * sqrt(3), 1e-9,
			  "free-free: zeta at mode 3, stiffness-proportional");
		check(md->cpl < 1e-9, "free-free: the modal damping is diagonal (%.2g)", md->cpl);
	}
	modal_model_free(m);
}

static void test_grounded(void)
{
	double p[MODAL_NPARAMS], w2;
	modal_model *m;
	const modal_modes *md;

	defaults(p);
	p[MODAL_CASE] = MODAL_GROUNDED;
	p[MODAL_M1] = p[MODAL_M2] = p[MODAL_M3] = 1.7;
	p[MODAL_K12] = p[MODAL_K23] = 2500;
	w2 = 2500 / 1.7;
	m = make(p);
	md = modal_model_modes(m);
	check_rel(md->omega[0], sqrt((2 - sqrt(2)) * w2), 1e-9, "grounded: (2 - sqrt 2) k/m");
	check_rel(md->omega[1], sqrt(2 * w2), 1e-9, "grounded: 2 k/m");
	check_rel(md->omega[2], sqrt((2 + sqrt(2)) * w2), 1e-9, "grounded: (2 + sqrt 2) k/m");
	check_abs(md->phi[1][0], 1, 1e-12, "grounded: mode 1 largest at mass 2");
	check_abs(md->phi[0][0], sqrt(0.5), 1e-9, "grounded: mode 1 [1/sqrt2, 1, 1/sqrt2]");
	check_rel(md->zeta[0], p[MODAL_ZETA], 1e-9, "grounded: zeta at mode 1, the first flexible");
	modal_model_free(m);
}

/* The supported chain off its defaults against the roots found here; the
 * shapes' scaling and the modal masses computed here. */
static void test_supported(void)
{
	double p[MODAL_NPARAMS], K[3][3], mass[3], lam[3];
	modal_model *m;
	const modal_modes *md;
	int n;

	defaults(p);
	m = make(p);
	md = modal_model_modes(m);
	check_rel(md->freq_hz[0], 0.40, 0.01, "supported defaults: 0.40 Hz (labs/modal.md)");
	check_rel(md->freq_hz[1], 5.60, 0.005, "supported defaults: 5.60 Hz");
	check_rel(md->freq_hz[2], 9.67, 0.005, "supported defaults: 9.67 Hz");
	check_abs(md->phi[0][0], 0.997, 0.0005, "supported defaults: support mode [0.997 1 0.997]");
	modal_model_free(m);

	p[MODAL_M1] = 0.8;
	p[MODAL_M2] = 1.3;
	p[MODAL_M3] = 1.1;
	p[MODAL_K12] = 900;
	p[MODAL_K23] = 1500;
	p[MODAL_KS] = 40;
	m = make(p);
	md = modal_model_modes(m);
	chain_k(p, K);
	mass[0] = 0.8;
	mass[1] = 1.3;
	mass[2] = 1.1;
	n = roots(K, mass, 2 * (900 + 1500 + 40) / 0.8, lam);
	check(n == 3, "supported: three roots of det(K - lam M) found (%d)", n);
	for (int r = 0; r < n; r++)
		check_rel(md->omega[r] * md->omega[r], lam[r], 1e-7,
			  "supported: omega_%d^2 against det(K - lam M) = 0", r + 1);
	for (int r = 0; r < 3; r++) {
		double big = 0, mr = 0, res = 0;

		for (int i = 0; i < 3; i++) {
			big = fmax(big, fabs(md->phi[i][r]));
			mr += mass[i] * md->phi[i][r] * md->phi[i][r];
		}
		check_abs(big, 1, 1e-12, "supported: mode %d's largest |component| is 1", r + 1);
		check_rel(md->m[r], mr, 1e-12, "supported: m_%d = phi^T M phi", r + 1);
		check_rel(md->k[r], md->omega[r] * md->omega[r] * mr, 1e-12,
			  "supported: k_%d = omega^2 m", r + 1);
		/* (K - omega^2 M) phi = 0 */
		for (int i = 0; i < 3; i++) {
			double row = 0;

			for (int j = 0; j < 3; j++)
				row += K[i][j] * md->phi[j][r];
			res = fmax(
			    res, fabs(row - md->omega[r] * md->omega[r] * mass[i] * md->phi[i][r]));
		}
		check(res < 1e-9 * K[1][1], "supported: mode %d solves K phi = w^2 M phi (%.2g)",
		      r + 1, res);
		for (int q = r + 1; q < 3; q++) {
			double o = 0;

			for (int i = 0; i < 3; i++)
				o += mass[i] * md->phi[i][r] * md->phi[i][q];
			check_abs(o, 0, 1e-9, "supported: modes %d and %d M-orthogonal", r + 1,
				  q + 1);
		}
	}
	{
		int up = 1;

		for (int r = 1; r < 3; r++)
			up &= md->omega[r] > md->omega[r - 1];
		check(up, "supported: modes in order of frequency");
	}
	modal_model_free(m);
}

/* f2 / f1 of the 2-DOF: M = diag(m1, m2), K = [[k1 + k2, -k2], [-k2, k2]]. */
static void two_dof(double m1, double m2, double k1, double k2, double w[2])
{
	double a = m1 * m2, b = -((k1 + k2) * m2 + k2 * m1), c = k1 * k2;
	double d = sqrt(b * b - 4 * a * c);

	w[0] = sqrt((-b - d) / (2 * a));
	w[1] = sqrt((-b + d) / (2 * a));
}

static void test_harmonic(void)
{
	double p[MODAL_NPARAMS], w[2];
	modal_model *m;
	const modal_modes *md;
	char *cause = NULL;
	int rc;

	defaults(p);
	p[MODAL_CASE] = MODAL_HARMONIC;
	p[MODAL_MODES] = 2;
	m = make(p);
	md = modal_model_modes(m);
	check(md->n == 2, "harmonic: two modes");
	check_rel(md->freq_hz[0], 7.12, 0.001, "harmonic defaults: 7.12 Hz (labs/modal.md)");
	check_rel(md->freq_hz[1], 21.36, 0.001, "harmonic defaults: 21.36 Hz");
	check_rel(md->omega[1] / md->omega[0], 3, 1e-4, "harmonic defaults: exactly 3:1");
	must(modal_model_set(m, MODAL_DETUNE, 0.1, &cause), cause, "detune 0.1");
	two_dof(1, 1, 4712, 7651 * 1.1, w);
	check_rel(md->omega[0], w[0], 1e-9, "harmonic detune 0.1: omega_1 (2-DOF closed form)");
	check_rel(md->omega[1], w[1], 1e-9, "harmonic detune 0.1: omega_2");
	check(fabs(md->omega[1] / md->omega[0] - 3) > 0.05,
	      "harmonic detune 0.1: the ratio moves off 3 (%.4f)", md->omega[1] / md->omega[0]);
	rc = modal_model_set(m, MODAL_MODES, 3, &cause);
	check(rc == -1 && cause && modal_model_get(m, MODAL_MODES) == 2,
	      "harmonic: modes 3 refused, modes stays 2 (%s)", cause ? cause : "accepted");
	free(cause);
	cause = NULL;
	rc = modal_model_sine(m, 2, 5, 1, 0, &cause);
	check(rc == -1 && cause, "harmonic: shaker 3 refused (%s)", cause ? cause : "accepted");
	free(cause);
	modal_model_free(m);
}

/* 3x3 complex solve by elimination with partial pivoting. */
static void csolve(double complex A[3][3], double complex b[3], double complex x[3])
{
	for (int c = 0; c < 3; c++) {
		int piv = c;

		for (int r = c + 1; r < 3; r++)
			if (cabs(A[r][c]) > cabs(A[piv][c]))
				piv = r;
		for (int k = 0; k < 3; k++) {
			double complex t = A[c][k];
			A[c][k] = A[piv][k];
			A[piv][k] = t;
		}
		{
			double complex t = b[c];
			b[c] = b[piv];
			b[piv] = t;
		}
		for (int r = c + 1; r < 3; r++) {
			double complex f = A[r][c] / A[c][c];

			for (int k = c; k < 3; k++)
				A[r][k] -= f * A[c][k];
			b[r] -= f * b[c];
		}
	}
	for (int r = 2; r >= 0; r--) {
		double complex s = b[r];

		for (int k = r + 1; k < 3; k++)
			s -= A[r][k] * x[k];
		x[r] = s / A[r][r];
	}
}

typedef struct frf_run {
	double w;
	double complex X[3];
	double err, big, aerr, abig;
} frf_run;

static void frf_tick(void *ctx, const modal_signals *s)
{
	frf_run *f = ctx;
	double t = s->tick * LAB_DT;

	for (int i = 0; i < 3; i++) {
		double complex e = f->X[i] * cexp(I * f->w * t);
		double want = cimag(e), acc = cimag(-f->w * f->w * e);

		f->err = fmax(f->err, fabs(s->x[i] - want));
		f->big = fmax(f->big, fabs(want));
		f->aerr = fmax(f->aerr, fabs(s->a[i] - acc));
		f->abig = fmax(f->abig, fabs(acc));
	}
}

/* The linear chain driven at shakers 1 and 3 with sines, started on the
 * closed-form steady state: it stays on it, displacement and accelerance. */
static void test_frf(void)
{
	double p[MODAL_NPARAMS], K[3][3];
	double hz[] = { 0.3, 3.0, 5.7, 8.0, 12.5 };
	double F[3] = { 0.4, 0, -0.25 };

	defaults(p);
	p[MODAL_KNL] = 0;
	p[MODAL_M2] = 1.4;
	p[MODAL_K23] = 1700;
	p[MODAL_KS] = 30;
	p[MODAL_CS] = 0.5;
	chain_k(p, K);
	for (size_t h = 0; h < sizeof hz / sizeof hz[0]; h++) {
		modal_model *m = make(p);
		const modal_struct *s = modal_model_structure(m);
		frf_run f = { 0 };
		double complex A[3][3], b[3];
		double x0[3], v0[3], kerr = 0;
		char *cause = NULL;

		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				kerr = fmax(kerr,
					    fabs(s->K[i][j] - K[i][j]) +
						(i == j ? fabs(s->M[i][i] - p[MODAL_M1 + i]) : 0));
		if (h == 0)
			check(kerr == 0, "supported: K and M as written out here (off by %.2g)",
			      kerr);
		f.w = 2 * M_PI * hz[h];
		for (int i = 0; i < 3; i++) {
			for (int j = 0; j < 3; j++)
				A[i][j] = K[i][j] - f.w * f.w * s->M[i][j] + I * f.w * s->C[i][j];
			b[i] = F[i];
		}
		csolve(A, b, f.X);
		for (int i = 0; i < 3; i++) {
			x0[i] = cimag(f.X[i]);
			v0[i] = f.w * creal(f.X[i]);
		}
		must(modal_model_set_state(m, x0, v0, &cause), cause, "set state");
		must(modal_model_sine(m, 0, hz[h], F[0], 0, &cause), cause, "sine 1");
		must(modal_model_sine(m, 2, hz[h], F[2], 0, &cause), cause, "sine 3");
		modal_model_on_tick(m, frf_tick, &f);
		run(m, 4000);
		check(f.err < 1e-4 * f.big,
		      "linear response at %.1f Hz on (K - w^2 M + j w C)^-1 F: %.2g of %.2g m",
		      hz[h], f.err, f.big);
		check(f.aerr < 1e-3 * f.abig, "accelerance at %.1f Hz: %.2g of %.2g m/s^2", hz[h],
		      f.aerr, f.abig);
		modal_model_free(m);
	}
}

/* The force each gauge reads, against the drive less the armature's
 * push, MODAL_SHAKER_C v (labs/modal.h, modal_struct). */
typedef struct gauge_run {
	double w, F[3], err, big;
} gauge_run;

static void gauge_tick(void *ctx, const modal_signals *s)
{
	gauge_run *g = ctx;
	double t = s->tick * LAB_DT;

	for (int i = 0; i < 3; i++) {
		double want = g->F[i] * sin(g->w * t) - MODAL_SHAKER_C * s->v[i];

		g->err = fmax(g->err, fabs(s->f[i] - want));
		g->big = fmax(g->big, fabs(want));
	}
}

/* With ideal 0 the shakers stay attached: each armature damps its mass by
 * MODAL_SHAKER_C, so the steady response is (K - w^2 M + j w (C + c_sh
 * I))^-1 F and a gauge reads the drive less c_sh v, which dips at a
 * resonance; the structure's C and modes are its own. */
static void test_shakers_attached(void)
{
	double p[MODAL_NPARAMS], K[3][3], F[3] = { 0.4, 0, -0.25 };
	double hz[] = { 3.0, 5.6 };

	defaults(p);
	p[MODAL_IDEAL] = 0;
	p[MODAL_KNL] = 0;
	chain_k(p, K);
	for (size_t h = 0; h < sizeof hz / sizeof hz[0]; h++) {
		modal_model *m = make(p);
		const modal_struct *s = modal_model_structure(m);
		frf_run f = { 0 };
		gauge_run g = { 0 };
		double complex A[3][3], b[3];
		double x0[3], v0[3];
		char *cause = NULL;

		f.w = g.w = 2 * M_PI * hz[h];
		memcpy(g.F, F, sizeof g.F);
		for (int i = 0; i < 3; i++) {
			for (int j = 0; j < 3; j++)
				A[i][j] = K[i][j] - f.w * f.w * s->M[i][j] +
					  I * f.w * (s->C[i][j] + (i == j ? MODAL_SHAKER_C : 0));
			b[i] = F[i];
		}
		csolve(A, b, f.X);
		for (int i = 0; i < 3; i++) {
			x0[i] = cimag(f.X[i]);
			v0[i] = f.w * creal(f.X[i]);
		}
		must(modal_model_set_state(m, x0, v0, &cause), cause, "set state");
		must(modal_model_sine(m, 0, hz[h], F[0], 0, &cause), cause, "sine 1");
		must(modal_model_sine(m, 2, hz[h], F[2], 0, &cause), cause, "sine 3");
		modal_model_on_tick(m, frf_tick, &f);
		run(m, 2000);
		modal_model_on_tick(m, gauge_tick, &g);
		run(m, 2000);
		check(f.err < 1e-4 * f.big,
		      "shakers attached, %.1f Hz: the response is (K - w^2 M + j w (C + c_sh I))^-1 F "
		      "(%.2g of %.2g m)",
		      hz[h], f.err, f.big);
		check(g.err < 1e-9 * g.big + 1e-15,
		      "and each gauge reads the drive less c_sh v (%.2g of %.2g N)", g.err, g.big);
		modal_model_free(m);
	}
}

/* Energy from the signals and the matrices written out here, with the
 * cubic spring's quartic term or without it. */
static double energy(const double *p, const modal_signals *s, int quartic)
{
	double K[3][3], e = 0, d = s->x[1] - s->x[2];

	chain_k(p, K);
	for (int i = 0; i < 3; i++) {
		e += 0.5 * p[MODAL_M1 + i] * s->v[i] * s->v[i];
		for (int j = 0; j < 3; j++)
			e += 0.5 * s->x[i] * K[i][j] * s->x[j];
	}
	return e + (quartic ? 0.25 * p[MODAL_KNL] * d * d * d * d : 0);
}

typedef struct erun {
	const double *p;
	double e0, drift, e0_lin, drift_lin;
	int started;
} erun;

static void energy_tick(void *ctx, const modal_signals *s)
{
	erun *r = ctx;
	double e = energy(r->p, s, 1), el = energy(r->p, s, 0);

	if (!r->started) {
		r->e0 = e;
		r->e0_lin = el;
		r->started = 1;
	}
	r->drift = fmax(r->drift, fabs(e - r->e0));
	r->drift_lin = fmax(r->drift_lin, fabs(el - r->e0_lin));
}

/* Undamped, the cubic chain keeps its energy, the quartic term in it,
 * to the integrator's drift (the Cash-Karp steps lose some 1e-4 in 10 s
 * on the linear chain too); without that term the sum swings by ten
 * times the bound at least. */
static void test_energy(void)
{
	double p[MODAL_NPARAMS], x0[3] = { 4e-3, -3e-3, -6e-3 }, v0[3] = { 0, 0.05, 0 };
	modal_model *m;
	erun r = { 0 };
	char *cause = NULL;
	modal_signals s;
	double quart;

	defaults(p);
	p[MODAL_ZETA] = 0;
	p[MODAL_CS] = 0;
	p[MODAL_KNL] = 2e7;
	r.p = p;
	m = make(p);
	must(modal_model_set_state(m, x0, v0, &cause), cause, "set state");
	modal_model_signals(m, &s);
	quart = 0.25 * p[MODAL_KNL] * pow(s.x[1] - s.x[2], 4);
	modal_model_on_tick(m, energy_tick, &r);
	run(m, 10000);
	check(quart > 0.01 * r.e0, "the cubic spring holds %.1f%% of the energy",
	      100 * quart / r.e0);
	check(r.drift < 5e-4 * r.e0, "undamped cubic chain: energy kept over 10 s (%.2g of %.2g J)",
	      r.drift, r.e0);
	check(r.drift_lin > 10 * 5e-4 * r.e0,
	      "without the quartic term the sum swings by %.2g J: the bound tells them apart",
	      r.drift_lin);
	modal_model_free(m);
}

typedef struct zrun {
	double prev, prev_t, first, last;
	long n;
} zrun;

static void zero_tick(void *ctx, const modal_signals *s)
{
	zrun *z = ctx;
	double q = s->x[0] - s->x[2], t = s->tick * LAB_DT;

	if (s->tick > 0 && z->prev < 0 && q >= 0) {
		double tc = z->prev_t + (t - z->prev_t) * (-z->prev) / (q - z->prev);

		if (z->n == 0)
			z->first = tc;
		z->last = tc;
		z->n++;
	}
	z->prev = q;
	z->prev_t = t;
}

/* Mode 2's frequency from x1 - x3 (= 2 p_2 exactly on the symmetric
 * chain: modes 1 and 3 are symmetric) in a free, undamped decay from
 * x = a [1 0 -1]. */
static double backbone(double knl, double a)
{
	double p[MODAL_NPARAMS], x0[3] = { a, 0, -a }, v0[3] = { 0 };
	modal_model *m;
	zrun z = { 0 };
	char *cause = NULL;

	defaults(p);
	p[MODAL_CASE] = MODAL_FREEFREE;
	p[MODAL_ZETA] = 0;
	p[MODAL_KNL] = knl;
	m = make(p);
	must(modal_model_set_state(m, x0, v0, &cause), cause, "set state");
	z.prev = 2 * a;
	modal_model_on_tick(m, zero_tick, &z);
	run(m, 8000);
	modal_model_free(m);
	return 2 * M_PI * (double)(z.n - 1) / (z.last - z.first);
}

/* The backbone: harmonic balance on mode 2 alone, m_2 p'' + k_2 p + A p^3
 * = 0 with A = knl (phi_22 - phi_32)^4 = knl and m_2 = m1 + m3, gives
 * omega^2 = k_2 / m_2 + (3/4) A a^2 / m_2 at amplitude a. */
static void test_backbone(void)
{
	double a = 1.5e-3, knl = 5e6, w0 = sqrt(1230.0);
	double lin = backbone(0, a), nl = backbone(knl, a);
	double want = sqrt(w0 * w0 + 0.75 * knl * a * a / 2.0);

	check_rel(lin, w0, 1e-5, "backbone: knl 0 rings at sqrt(k/m)");
	check_rel(nl / lin - 1, want / w0 - 1, 0.05,
		  "backbone: the cubic's frequency rise at 1.5 mm against harmonic balance");
}

/* The same commands, advanced in one go and in ragged pieces: the same
 * numbers to the bit. */
static void chop_run(long *pieces, size_t npieces, double out[6])
{
	double p[MODAL_NPARAMS], rec[200];
	modal_model *m;
	char *cause = NULL;
	modal_signals s;

	defaults(p);
	p[MODAL_KNL] = 5e7;
	m = make(p);
	for (int k = 0; k < 200; k++)
		rec[k] = 0.3 * sin(0.37 * k * k);
	must(modal_model_sine(m, 1, 5.7, 0.5, 0.3, &cause), cause, "sine");
	must(modal_model_record(m, 0, rec, 200, 256, &cause), cause, "record");
	for (size_t i = 0; i < npieces; i++)
		run(m, pieces[i]);
	must(modal_model_sine(m, 1, 0, 0, 0, &cause), cause, "sine off");
	run(m, 1000);
	modal_model_signals(m, &s);
	for (int i = 0; i < 3; i++) {
		out[i] = s.x[i];
		out[3 + i] = s.v[i];
	}
	modal_model_free(m);
}

static void test_chop(void)
{
	long whole[] = { 3000 }, ragged[64];
	size_t n = 0;
	long left = 3000;
	double a[6], b[6];

	for (long k = 1; left > 0; k = k * 7 % 97 + 1) {
		long take = k < left ? k : left;

		ragged[n++] = take;
		left -= take;
		if (n == 64)
			break;
	}
	if (left > 0)
		ragged[n - 1] += left;
	chop_run(whole, 1, a);
	chop_run(ragged, n, b);
	check(memcmp(a, b, sizeof a) == 0 && a[0] != 0,
	      "chopping: %zu pieces give the state one advance gives, to the bit", n);
}

static void test_bad_input(void)
{
	double p[MODAL_NPARAMS];
	modal_model *m;
	char *cause = NULL;
	double f0;
	int rc;

	defaults(p);
	m = make(p);
	f0 = modal_model_modes(m)->freq_hz[1];
	rc = modal_model_set(m, MODAL_K12, -5, &cause);
	check(rc == -1 && cause && modal_model_get(m, MODAL_K12) == 1230 &&
		  modal_model_modes(m)->freq_hz[1] == f0,
	      "k12 -5 refused, nothing changed (%s)", cause ? cause : "accepted");
	free(cause);
	cause = NULL;
	rc = modal_model_set(m, MODAL_MODES, 2.5, &cause);
	check(rc == -1 && cause, "modes 2.5 refused (%s)", cause ? cause : "accepted");
	free(cause);
	cause = NULL;
	must(modal_model_set(m, MODAL_CASE, MODAL_HARMONIC, &cause), cause, "case harmonic");
	check(modal_model_get(m, MODAL_MODES) == 2 && modal_model_modes(m)->n == 2,
	      "case harmonic keeps the two modes it has");
	modal_model_free(m);
}

int main(void)
{
	test_shakers_attached();
	test_freefree();
	test_grounded();
	test_supported();
	test_harmonic();
	test_frf();
	test_energy();
	test_backbone();
	test_chop();
	test_bad_input();
	return check_done();
}
