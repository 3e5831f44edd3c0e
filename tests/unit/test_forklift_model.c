/*
 * tests/unit/test_forklift_model.c - the forklift bench's physics
 * (labs/forklift_model.h), against matrices, closed forms and solutions
 * written here:
 *
 *  - the rigid model's frequencies are the roots of det(K - lambda M) = 0
 *    with M and K written out here from eqs 2.1 to 2.3 (symmetrised, with
 *    the cylinder's pitch stiffness k3 b^2, b = h / (h4 cos(alpha))), found
 *    by a sign scan and bisection of the 3 x 3 determinant: on the defaults
 *    and on two corners of the bounds; at all 64 corners of the six
 *    values, both models' roots are positive (without k3 b^2, the corner of
 *    soft tyres and a stiff cylinder had a root of -3.76 Hz);
 *  - the mast's Hermite element, clamped-free, against the cantilever's
 *    beta_n L = 1.87510, 4.69409, 7.85476: from above, converging;
 *  - the elastic model at N = 10, 20, 40: from above, differences shrinking;
 *  - the rigid limit (E x 1e4): the three low modes are the roots of the
 *    rigid model rebuilt here with the energies' I_B and coupling m2 l6; the elastic mast lowers
 * the mast mode;
 *  - the knock: undamped, the energy is kept to near rounding over 5 s;
 *    damped, it never grows; a static tip force and tip moment give the
 *    gauge's stress F (L - h4) z_d / I_y and M z_d / I_y; the rigid gauge
 *    (from inertia) agrees with the elastic one in the stiff limit;
 *  - the stress from the complex modes (fk_simulate, elastic) against an
 *    undamped closed form from the singular values of Lm^-1 Lk (N = 2, 30,
 *    100) and against an exponential stepped here (the 64 corners of the
 *    six values' bounds, N = 2 and 6); a change of k3 by 1e-9 moves it as
 *    1e-6 does, scaled (no rounding noise to speak of);
 *  - refusals, with nothing written.
 */
#include <gsl/gsl_blas.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../../labs/forklift_model.h"
#include "check.h"

#define TWO_PI     (2 * M_PI)
#define TOL_DAMPED 3e-8
#define TOL_U100   3e-7

/* ---- the rigid model written out here ---- */

/* rigid M, K (3 x 3 row by row) from eqs 2.1-2.3; energies != 0 rebuilds
 * them as the elastic model's energies give them in the limit w = x psi. */
static void rigid_here(const fk_truck *t, int energies, double M[9], double K[9])
{
	double mM = t->m1 + t->m2, l1 = t->l1, l2 = t->l2, ca = cos(t->alpha);
	double h = 0.5 * (t->l3 - t->l1) * t->h4 * sin(t->alpha) + t->h3 * t->h4 * ca;
	double cpl = mM * t->BC * sin(t->beta), IB = t->IB;
	/* the tyres' pitch stiffness and the cylinder's, k3 b^2 */
	double kKK = l1 * l1 * t->k1 + l2 * l2 * t->k2 + t->k3 * h * h / (t->h4 * t->h4 * ca * ca);

	if (energies) {
		double L = t->L;

		cpl = t->m2 * t->l6;
		IB = t->rho * t->A * L * L * L / 3 + t->m2 * L * L + t->I2 + t->m2 * t->l6 * t->l6;
	}
	double m[9] = { t->m + mM, l1 * mM, cpl,      l1 * mM, t->IC + l1 * l1 * mM,
			l1 * cpl,  cpl,     l1 * cpl, IB };
	double k[9] = { t->k1 + t->k2,
			l1 * t->k1 - l2 * t->k2,
			0,
			l1 * t->k1 - l2 * t->k2,
			kKK,
			t->k3 * h,
			0,
			t->k3 * h,
			t->h4 * t->h4 * ca * ca * t->k3 };

	memcpy(M, m, sizeof m);
	memcpy(K, k, sizeof k);
}

static double det3(const double a[9])
{
	return a[0] * (a[4] * a[8] - a[5] * a[7]) - a[1] * (a[3] * a[8] - a[5] * a[6]) +
	       a[2] * (a[3] * a[7] - a[4] * a[6]);
}

static double charpoly(const double M[9], const double K[9], double lambda)
{
	double a[9];

	for (int i = 0; i < 9; i++)
		a[i] = K[i] - lambda * M[i];
	return det3(a);
}

/* The roots of det(K - lambda M) as signed Hz (f = sign(lambda)
 * sqrt|lambda| / 2 pi), by scanning f over -50..50 Hz in 1 mHz steps and
 * bisecting each sign change. The number found. */
static int roots_here(const double M[9], const double K[9], double *hz)
{
	int nr = 0;
	double f0 = -50, p0;

#define LAM(f) ((f) >= 0 ? 1 : -1) * (TWO_PI * (f)) * (TWO_PI * (f))
	p0 = charpoly(M, K, LAM(f0));
	for (int i = 1; i <= 100000 && nr < 3; i++) {
		double f1 = -50 + i * 1e-3, p1 = charpoly(M, K, LAM(f1));

		if ((p0 < 0) != (p1 < 0)) {
			double a = f0, b = f1, pa = p0;

			for (int it = 0; it < 100; it++) {
				double c = 0.5 * (a + b), pc = charpoly(M, K, LAM(c));

				if ((pc < 0) == (pa < 0)) {
					a = c;
					pa = pc;
				} else
					b = c;
			}
			hz[nr++] = 0.5 * (a + b);
		}
		f0 = f1;
		p0 = p1;
	}
#undef LAM
	return nr;
}

static void test_rigid_modes(void)
{
	struct {
		const char *name;
		double k1, k2, k3, c1, c2, c3;
	} set[] = {
		{ "defaults", 3.8e6, 4.2e6, 8.8e6, 3.2e3, 2.8e3, 2e4 },
		{ "corner stiff front, soft rear and cylinder", 10e6, 0.5e6, 1e6, 10e3, 0.5e3,
		  2e5 },
		{ "corner soft tyres, stiff cylinder", 0.5e6, 0.5e6, 20e6, 0.5e3, 10e3, 2e3 },
	};

	for (size_t s = 0; s < sizeof set / sizeof *set; s++) {
		fk_truck t;
		double M[9], K[9], want[3], got[3];
		const char *why = NULL;

		fk_truck_defaults(&t);
		t.k1 = set[s].k1, t.k2 = set[s].k2, t.k3 = set[s].k3;
		t.c1 = set[s].c1, t.c2 = set[s].c2, t.c3 = set[s].c3;
		rigid_here(&t, 0, M, K);
		check(roots_here(M, K, want) == 3, "rigid, %s: three roots of det(K - lambda M)",
		      set[s].name);
		check(fk_modes(&t, 0, got, &why) == 0, "rigid modes, %s (%s)", set[s].name,
		      why ? why : "");
		for (int i = 0; i < 3; i++)
			check_rel(got[i], want[i], 1e-6, "rigid, %s: mode %d, Hz", set[s].name,
				  i + 1);

		if (s == 0)
			printf("  rigid model on the defaults: %.4f %.4f %.4f Hz\n", got[0], got[1],
			       got[2]);
	}
}

/* ---- every corner of the six values: a truck that stands ---- */

static void test_corners(void)
{
	const double lo[6] = { 0.5e6, 0.5e6, 1e6, 0.5e3, 0.5e3, 2e3 };
	const double hi[6] = { 10e6, 10e6, 20e6, 10e3, 10e3, 2e5 };
	int bad_here = 0, bad_rigid = 0, bad_fe = 0;
	double least = INFINITY;

	for (int c = 0; c < 64; c++) {
		double v[6], M[9], K[9], hz[3 + 2 * 10 + 1];
		const char *why = NULL;
		fk_truck t;

		for (int i = 0; i < 6; i++)
			v[i] = (c >> i) & 1 ? hi[i] : lo[i];
		fk_truck_defaults(&t);
		t.k1 = v[0], t.k2 = v[1], t.k3 = v[2], t.c1 = v[3], t.c2 = v[4], t.c3 = v[5];
		t.N = 10;
		/* K written here is positive definite: its leading minors */
		rigid_here(&t, 0, M, K);
		bad_here += !(K[0] > 0 && K[0] * K[4] - K[1] * K[3] > 0 && det3(K) > 0);
		if (fk_modes(&t, 0, hz, &why) || !(hz[0] > 0))
			bad_rigid++;
		else
			least = fmin(least, hz[0]);
		if (fk_modes(&t, 1, hz, &why) || !(hz[0] > 0))
			bad_fe++;
	}
	check(bad_here == 0 && bad_rigid == 0 && bad_fe == 0,
	      "at all 64 corners of k1, k2, k3, c1, c2, c3 the truck stands: K positive definite "
	      "(%d not), every rigid (%d not) and elastic (%d not) frequency positive; the lowest "
	      "%.3f Hz",
	      bad_here, bad_rigid, bad_fe, least);
}

/* ---- the beam element against the cantilever ---- */

static void test_cantilever(void)
{
	const double bl[3] = { 1.87510407, 4.69409113, 7.85475744 };
	const double EI = 2e11 * 3e-5, rhoA = 7850 * 1.06e-2, L = 3;
	double prev[3] = { INFINITY, INFINITY, INFINITY },
	       prev_err[3] = { INFINITY, INFINITY, INFINITY };

	for (int N = 2; N <= 16; N *= 2) {
		double hz[3];
		const char *why = NULL;

		if (!check(fk_cantilever(EI, rhoA, L, N, hz, 3, &why) == 0, "cantilever N=%d (%s)",
			   N, why ? why : ""))
			continue;
		for (int i = 0; i < 3; i++) {
			double want = bl[i] * bl[i] / (L * L) * sqrt(EI / rhoA) / TWO_PI;
			double err = (hz[i] - want) / want;

			check(
			    err > -1e-9 && hz[i] < prev[i] && err < prev_err[i] / 4,
			    "cantilever N=%d mode %d: %.6f Hz against %.6f, error %.2e from above, "
			    "down at least 4x on halving the elements",
			    N, i + 1, hz[i], want, err);
			prev[i] = hz[i];
			prev_err[i] = err;
		}
		if (N == 16) {
			const double reach[3] = { 2e-7, 1e-5, 1e-4 };

			for (int i = 0; i < 3; i++)
				check(prev_err[i] < reach[i],
				      "cantilever N=16 mode %d within %.0e (%.2e)", i + 1, reach[i],
				      prev_err[i]);
		}
	}
}

/* ---- the elastic model ---- */

static void test_convergence(void)
{
	const int Ns[3] = { 10, 20, 40 };
	double hz[3][8];
	fk_truck t;

	fk_truck_defaults(&t);
	for (int k = 0; k < 3; k++) {
		double all[2 * 40 + 3];

		t.N = Ns[k];
		check(fk_modes(&t, 1, all, NULL) == 0, "elastic modes at N=%d", t.N);
		memcpy(hz[k], all, sizeof hz[k]);
		printf("  elastic N=%d: %.6f %.6f %.6f %.6f %.6f %.6f Hz\n", t.N, all[0], all[1],
		       all[2], all[3], all[4], all[5]);
	}
	/* The low three are body and mast-on-cylinder modes, converged to
	 * rounding already at N = 10; the mast's bending modes (4th on)
	 * show the FE's convergence. Each mesh is a Rayleigh-Ritz space with
	 * consistent mass, so each frequency is an upper bound. */
	for (int i = 0; i < 6; i++) {
		double d1 = hz[0][i] - hz[1][i], d2 = hz[1][i] - hz[2][i];
		/* the solver's rounding on the lowest modes: eps times the
		 * ratio of the highest eigenvalue to theirs, about 1e-7 */
		double tol = 1e-7 * hz[0][i];

		check(d1 > -tol && d2 > -tol,
		      "elastic mode %d comes down from above (%.3g, %.3g Hz)", i + 1, d1, d2);
		if (i >= 3)
			check(
			    d1 > 0 && d2 < d1 / 4,
			    "elastic mode %d: N 20 to 40 moves it less than a quarter of 10 to 20",
			    i + 1);
	}
}

/* The limit is approached as 1/E (the mast's compliance in series with the
 * cylinder's); N = 4 keeps the eigenproblem's conditioning (highest over
 * lowest eigenvalue, which grows with E and N^4) away from rounding. */
static void test_rigid_limit(void)
{
	const double sets[2][3] = { { 3.8e6, 4.2e6, 8.8e6 }, { 0.5e6, 0.5e6, 20e6 } };

	for (int s = 0; s < 2; s++) {
		fk_truck t;
		double M[9], K[9], want[3], hz[3 + 2 * 30], soft, ref[3], err_prev = INFINITY;

		fk_truck_defaults(&t);
		t.k1 = sets[s][0], t.k2 = sets[s][1], t.k3 = sets[s][2];
		check(fk_modes(&t, 1, hz, NULL) == 0 && fk_modes(&t, 0, ref, NULL) == 0,
		      "set %d: elastic and rigid modes", s);
		soft = hz[0];
		rigid_here(&t, 1, M, K);
		check(roots_here(M, K, want) == 3, "set %d: energies' rigid model has 3 roots", s);
		t.N = 4;
		for (double f = 1e3; f <= 1e5; f *= 10) {
			double err = 0;

			t.E = 2e11 * f;
			check(fk_modes(&t, 1, hz, NULL) == 0, "set %d: elastic modes, E x %.0e", s,
			      f);
			for (int i = 0; i < 3; i++)
				err = fmax(err, fabs(hz[i] - want[i]) / want[i]);
			check(err < 3e-4 / (f / 1e3) && err < err_prev / 5,
			      "set %d, E x %.0e: the 3 low modes within %.2e of the energies' "
			      "rigid model "
			      "(%.5f %.5f %.5f Hz), down as 1/E",
			      s, f, err, want[0], want[1], want[2]);
			check(hz[3] > 30 * hz[2], "set %d, E x %.0e: bending far above (%.0f Hz)",
			      s, f, hz[3]);
			err_prev = err;
		}
		/* The mast mode is the lowest; its flexibility lowers it. */
		check(soft < want[0],
		      "set %d: the elastic mast's mode %.4f Hz below its rigid "
		      "limit %.4f Hz",
		      s, soft, want[0]);
		if (s == 0) {
			check(soft < ref[0],
			      "defaults: the elastic mast's mode %.4f Hz below the "
			      "rigid model's %.4f Hz",
			      soft, ref[0]);
			printf("  rigid limit (energies): %.4f %.4f %.4f Hz\n", want[0], want[1],
			       want[2]);
		}
	}
}

/* ---- the knock ---- */

struct energy {
	const double *M, *K;
	double e0, prev, drift, rise; /* drift, rise: over e0 */
};

static double quad(const double *A, const double *x, size_t n)
{
	double s = 0;

	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < n; j++)
			s += x[i] * A[i * n + j] * x[j];
	return s;
}

/* v^T [[K, 0], [0, M]] v / 2 at each sample, against the first and the last. */
static void on_sample(void *ctx, size_t k, const double *v, size_t n)
{
	struct energy *e = ctx;
	double en = 0.5 * (quad(e->K, v, n) + quad(e->M, v + n, n));

	if (k == 0) {
		e->e0 = en;
		e->drift = e->rise = 0;
	} else {
		e->drift = fmax(e->drift, fabs(en - e->e0) / e->e0);
		e->rise = fmax(e->rise, (en - e->prev) / e->e0);
	}
	e->prev = en;
}

static void test_energy(void)
{
	for (int el = 0; el < 2; el++)
		for (int damped = 0; damped < 2; damped++) {
			fk_truck t;
			size_t n;
			double *M, *K, *sigma = malloc(2501 * sizeof *sigma);
			struct energy e = { 0 };
			long got;

			fk_truck_defaults(&t);
			t.N = 10;
			if (!damped)
				t.c1 = t.c2 = t.c3 = t.zeta_beam = 0;
			n = fk_dof(&t, el);
			M = calloc(n * n, sizeof *M);
			K = calloc(n * n, sizeof *K);
			check(fk_matrices(&t, el, M, NULL, K, NULL) == 0, "%s: matrices",
			      el ? "elastic" : "rigid");
			e.M = M;
			e.K = K;
			got = fk_run(&t, el, 0.8, 5, 500, sigma, NULL, 2501, on_sample, &e, NULL);
			check(got == 2501, "%s, %s: 5 s at 500 Hz is 2501 samples (%ld)",
			      el ? "elastic" : "rigid", damped ? "damped" : "undamped", got);
			/* The knock's energy is the mast's rotation's, I_B psi'0^2 / 2 in
			 * the rigid model. */
			if (!el)
				check_rel(e.e0, 0.5 * t.IB * (0.8 / 3) * (0.8 / 3), 1e-12,
					  "rigid: initial energy I_B psi'0^2 / 2, J");
			if (!damped)
				/* rounding, doubled by each squaring of the exponential
				 * and summed over 2500 steps: rigid 1e-11, elastic 1e-8 */
				check(e.drift < (el ? 3e-8 : 1e-10),
				      "%s, undamped: energy kept over 5 s (worst drift %.2e of "
				      "%.4g J)",
				      el ? "elastic" : "rigid", e.drift, e.e0);
			else
				check(e.rise < 1e-12 && e.prev < 0.5 * e.e0,
				      "%s, damped: energy never grows (largest step up %.2e), %.3g "
				      "of it "
				      "left at 5 s",
				      el ? "elastic" : "rigid", e.rise, e.prev / e.e0);
			free(M);
			free(K);
			free(sigma);
		}
}

/* A static tip force P (on w_L) or tip moment Q (on theta_L): K q = f solved
 * here; above h4 only the load acts, so the moment at h4 is P (L - h4) or
 * Q, whatever the body and the cylinder do, and the Hermite cubics carry
 * the FE's exact nodal solution under nodal loads. */
static void test_static_stress(void)
{
	const struct {
		int N;
		double h4;
	} mesh[] = { { 10, 0.5 }, { 30, 0.5 }, { 7, 0.8 }, { 2, 2.9 } };

	for (size_t s = 0; s < sizeof mesh / sizeof *mesh; s++)
		for (int load = 0; load < 2; load++) {
			fk_truck t;
			size_t n;
			double *K, *f, P = 2000, Q = 1500, want, got;

			fk_truck_defaults(&t);
			t.N = mesh[s].N;
			t.h4 = mesh[s].h4;
			n = fk_dof(&t, 1);
			K = calloc(n * n, sizeof *K);
			f = calloc(n, sizeof *f);
			fk_matrices(&t, 1, NULL, NULL, K, NULL);
			/* tip w_N at n - 2, theta_N at n - 1 (the header's order) */
			f[load ? n - 1 : n - 2] = load ? Q : P;
			{
				gsl_matrix_view kv = gsl_matrix_view_array(K, n, n);
				gsl_vector_view fv = gsl_vector_view_array(f, n);
				gsl_permutation *p = gsl_permutation_alloc(n);
				int sg;

				gsl_linalg_LU_decomp(&kv.matrix, p, &sg);
				gsl_linalg_LU_svx(&kv.matrix, p, &fv.vector);
				gsl_permutation_free(p);
			}
			got = fk_gauge(&t, 1, f, NULL);
			want = (load ? Q : P * (t.L - t.h4)) * t.zd / t.Iy / 1e6;
			check_rel(got, want, 1e-8,
				  "static tip %s, N=%d, h4=%.1f: gauge stress, MPa",
				  load ? "moment" : "force", t.N, t.h4);
			free(K);
			free(f);
		}
}

/* The rigid gauge reads the moment from the inertia above h4, the elastic
 * one from the curvature: the same stress in the stiff limit if the two
 * models are the same rigid body. Made so here: A = m1 / (rho L), I_B and
 * the coupling the energies', h = 0 (h3 chosen) so that the cylinder's
 * phi^2 term and k3 h vanish; no Rayleigh damping (it damps the rigid
 * rotation in the elastic model); no dampers, whose force at t = 0 would
 * be a step load on the mast, ringing its bending modes by as much as its
 * static stress however stiff it is. The stiff mast's bending is excited
 * as 1/E. */
static void test_gauges_agree(void)
{
	fk_truck t;
	double *se = malloc(1001 * sizeof *se), *sr = malloc(1001 * sizeof *sr), peak = 0;

	fk_truck_defaults(&t);
	t.N = 12;
	t.zeta_beam = 0;
	t.c1 = t.c2 = t.c3 = 0;
	t.A = t.m1 / (t.rho * t.L);
	t.BC = t.m2 * t.l6 / ((t.m1 + t.m2) * sin(t.beta));
	t.IB = t.m1 * t.L * t.L / 3 + t.m2 * t.L * t.L + t.I2 + t.m2 * t.l6 * t.l6;
	t.h3 = -0.5 * (t.l3 - t.l1) * tan(t.alpha);
	check(fk_run(&t, 0, 0.8, 2, 500, sr, NULL, 1001, NULL, NULL, NULL) == 1001,
	      "stiff-limit knock, rigid");
	for (int k = 0; k < 1001; k++)
		peak = fmax(peak, fabs(sr[k]));
	for (int j = 0; j < 3; j++) {
		/* what is reached: 4.2e-2, 4.5e-3, 6.4e-4 of the peak */
		const double f = pow(10, 2 + j), bound[3] = { 4.8e-2, 5.2e-3, 8e-4 };
		double worst = 0;

		t.E = 2e11 * f;
		check(fk_run(&t, 1, 0.8, 2, 500, se, NULL, 1001, NULL, NULL, NULL) == 1001,
		      "stiff-limit knock, elastic E x %.0e", f);
		for (int k = 0; k < 1001; k++)
			worst = fmax(worst, fabs(se[k] - sr[k]));
		check(peak > 10 && worst < bound[j] * peak,
		      "E x %.0e: elastic gauge within %.3f MPa of the rigid one (peak %.2f MPa), "
		      "down as 1/E",
		      f, worst, peak);
	}
	free(se);
	free(sr);
}

static void test_figures(void)
{
	fk_truck t;
	double *s = malloc(2501 * sizeof *s), pe = 0, pr = 0, secs;
	fk_frame *fr = malloc(2501 * sizeof *fr);
	struct timespec a, b;
	long n;

	fk_truck_defaults(&t);
	clock_gettime(CLOCK_MONOTONIC, &a);
	n = fk_run(&t, 1, 0.8, 5, 500, s, fr, 2501, NULL, NULL, NULL);
	clock_gettime(CLOCK_MONOTONIC, &b);
	secs = (double)(b.tv_sec - a.tv_sec) + 1e-9 * (double)(b.tv_nsec - a.tv_nsec);
	for (long k = 0; k < n; k++)
		pe = fmax(pe, fabs(s[k]));
	check(n == 2501 && fr[0].t == 0 && fabs(fr[2500].t - 5) < 1e-12 &&
		  fabs(fr[0].tip) < 1e-300 && fr[1].tip > 0,
	      "knock: frames from t = 0 to 5 s, the tip moving forward first");
	/* 0.2 s is the target on an idle machine; the sanitizers are 5-10x. */
	check(secs < 2, "elastic N=30, 5 s at 500 Hz in %.3f s", secs);
	n = fk_simulate(&t, 0, 0.8, 5, 500, s, 2501);
	for (long k = 0; k < n; k++)
		pr = fmax(pr, fabs(s[k]));
	check(pe > 10 && pe < 100 && pr > 10 && pr < 100,
	      "knock at 0.8 m/s: peak stress tens of MPa (elastic %.2f, rigid %.2f MPa)", pe, pr);
	free(s);
	free(fr);
}

static void test_refusals(void)
{
	struct {
		const char *what;
		void (*spoil)(fk_truck *);
	} bad[] = {
		{ "N = 1", NULL },  { "N = 201", NULL }, { "m = 0", NULL },  { "m2 < 0", NULL },
		{ "k3 = 0", NULL }, { "E = 0", NULL },   { "c3 < 0", NULL }, { "h4 = L", NULL },
	};

	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		fk_truck t;
		double hz[8] = { 42, 42, 42, 42, 42, 42, 42, 42 }, sig[4] = { 42, 42, 42, 42 };
		double M[9] = { 42 };
		const char *why = NULL, *why2 = NULL;

		fk_truck_defaults(&t);
		switch (i) {
		case 0:
			t.N = 1;
			break;
		case 1:
			t.N = 201;
			break;
		case 2:
			t.m = 0;
			break;
		case 3:
			t.m2 = -1;
			break;
		case 4:
			t.k3 = 0;
			break;
		case 5:
			t.E = 0;
			break;
		case 6:
			t.c3 = -1;
			break;
		default:
			t.h4 = t.L;
			break;
		}
		check(fk_check(&t, &why) == -1 && why && fk_dof(&t, 1) == 0 &&
			  fk_modes(&t, i > 1 ? 0 : 1, hz, &why2) == -1 && why2 &&
			  fk_matrices(&t, 0, M, NULL, NULL, NULL) == -1 &&
			  fk_simulate(&t, 1, 0.8, 0.002, 500, sig, 4) == -1 && hz[0] == 42 &&
			  M[0] == 42 && sig[0] == 42 && isnan(fk_gauge(&t, 0, hz, hz)),
		      "refused: %s (%s), nothing written", bad[i].what, why ? why : "");
	}
	{
		fk_truck t;
		double sig[2] = { 42, 42 };

		fk_truck_defaults(&t);
		check(fk_simulate(&t, 0, 0.8, 1, 0, sig, 2) == -1 &&
			  fk_simulate(&t, 0, NAN, 1, 500, sig, 2) == -1 && sig[0] == 42,
		      "refused: a knock at rate 0 or of no speed");
		check(fk_simulate(&t, 0, 0.8, 1, 500, sig, 2) == 2,
		      "a knock of 1 s into 2 samples writes 2");
	}
	{
		double hz[3] = { 42, 42, 42 };

		check(fk_cantilever(1, 1, 1, 0, hz, 1, NULL) == -1 &&
			  fk_cantilever(1, 1, 1, 2, hz, 5, NULL) == -1 &&
			  fk_cantilever(-1, 1, 1, 2, hz, 1, NULL) == -1 && hz[0] == 42,
		      "cantilever refused: N 0, nf > 2N, EI < 0");
	}
}

/* ---- the stress from the modes against solutions written here ---- */

/* The knock's nodal velocities, as the header states them. */
static void knock_here(const fk_truck *t, double tip, double *qd)
{
	const int n1 = fk_node_h4(t);

	for (int i = 0; i <= t->N; i++) {
		double x =
		    i <= n1 ? t->h4 * i / n1 : t->h4 + (t->L - t->h4) * (i - n1) / (t->N - n1);

		if (i > 0)
			qd[2 * i + 1] = x * tip / t->L;
		qd[i ? 2 * i + 2 : 2] = tip / t->L;
	}
}

/* Undamped, from the singular values: with M = Lm Lm^T and K = Lk Lk^T
 * (Cholesky), y = Lm^T q obeys y'' = -B B^T y, B = Lm^-1 Lk, so B = U S
 * V^T gives the frequencies S and the modes U: y(t) = sum_j u_j (u_j .
 * y'(0)) sin(s_j t) / s_j, sigma = (Lm^-1 g) . y. Unlike the modes of (K,
 * M), whose low shapes GSL's symmetric solver has to eps w_max^2 / (their
 * w^2 gaps), 1e-7 of the stress at N = 30, B's singular vectors carry only
 * eps w_max / (their w gaps). Into s[ns] at rate. */
static void undamped_here(const fk_truck *t, double tip, double rate, double *s, size_t ns)
{
	const size_t n = fk_dof(t, 1);
	double *M = calloc(n * n, sizeof *M), *K = calloc(n * n, sizeof *K),
	       *q = calloc(n, sizeof *q);
	double *amp = calloc(n, sizeof *amp);
	gsl_matrix *Lm = gsl_matrix_alloc(n, n), *B = gsl_matrix_alloc(n, n),
		   *V = gsl_matrix_alloc(n, n);
	gsl_vector *S = gsl_vector_alloc(n), *work = gsl_vector_alloc(n);
	gsl_vector *h = gsl_vector_alloc(n), *y0 = gsl_vector_calloc(n), *qd = gsl_vector_calloc(n);

	fk_matrices(t, 1, M, NULL, K, NULL);
	for (size_t i = 0; i < n; i++) {
		q[i] = 1;
		gsl_vector_set(h, i, fk_gauge(t, 1, q, NULL));
		q[i] = 0;
	}
	knock_here(t, tip, qd->data);
	memcpy(Lm->data, M, n * n * sizeof *M);
	memcpy(B->data, K, n * n * sizeof *K);
	gsl_linalg_cholesky_decomp1(Lm);
	gsl_linalg_cholesky_decomp1(B);
	for (size_t i = 0; i < n; i++) /* Lk alone: its upper triangle zero */
		for (size_t j = i + 1; j < n; j++)
			gsl_matrix_set(B, i, j, 0);
	gsl_blas_dtrsm(CblasLeft, CblasLower, CblasNoTrans, CblasNonUnit, 1, Lm, B);
	gsl_blas_dtrsv(CblasLower, CblasNoTrans, CblasNonUnit, Lm, h); /* Lm^-1 g */
	gsl_blas_dtrmv(CblasLower, CblasTrans, CblasNonUnit, Lm, qd);  /* y'(0) = Lm^T q'(0) */
	gsl_linalg_SV_decomp(B, V, S, work);                           /* B into U */
	for (size_t j = 0; j < n; j++) {
		double hu = 0, uy = 0;

		for (size_t i = 0; i < n; i++) {
			hu += gsl_vector_get(h, i) * gsl_matrix_get(B, i, j);
			uy += gsl_matrix_get(B, i, j) * gsl_vector_get(qd, i);
		}
		amp[j] = hu * uy / gsl_vector_get(S, j);
	}
	for (size_t k = 0; k < ns; k++) {
		long double sum = 0;

		for (size_t j = 0; j < n; j++)
			sum += amp[j] * sinl((long double)gsl_vector_get(S, j) * (long double)k /
					     (long double)rate);
		s[k] = (double)sum;
	}
	gsl_matrix_free(Lm);
	gsl_matrix_free(B);
	gsl_matrix_free(V);
	gsl_vector_free(S);
	gsl_vector_free(work);
	gsl_vector_free(h);
	gsl_vector_free(y0);
	gsl_vector_free(qd);
	free(M);
	free(K);
	free(q);
	free(amp);
}

/* Damped: v' = D v stepped by expm(D / rate), written here (GSL's
 * exponential of D / rate scaled to a 1-norm of 1/8 with its velocities
 * over w, the highest frequency's size, squared back); the stress into s. */
static void expm_here(const fk_truck *t, double tip, double rate, double *s, size_t ns)
{
	const size_t n = fk_dof(t, 1), nv = 2 * n;
	double *M = calloc(n * n, sizeof *M), *C = calloc(n * n, sizeof *C),
	       *K = calloc(n * n, sizeof *K);
	double *q = calloc(n, sizeof *q), *g = calloc(n, sizeof *g);
	gsl_matrix *D = gsl_matrix_calloc(nv, nv), *P = gsl_matrix_alloc(nv, nv),
		   *W = gsl_matrix_alloc(nv, nv);
	gsl_matrix *Mc = gsl_matrix_alloc(n, n);
	gsl_vector *v = gsl_vector_calloc(nv), *vn = gsl_vector_alloc(nv),
		   *col = gsl_vector_alloc(n);
	double wmax = 0, nrm = 0;
	int sq = 0;

	fk_matrices(t, 1, M, C, K, NULL);
	for (size_t i = 0; i < n; i++) {
		q[i] = 1;
		g[i] = fk_gauge(t, 1, q, NULL);
		q[i] = 0;
	}
	memcpy(Mc->data, M, n * n * sizeof *M);
	gsl_linalg_cholesky_decomp1(Mc);
	for (size_t j = 0; j < n; j++) /* column j of -M^-1 K and -M^-1 C */
		for (int which = 0; which < 2; which++) {
			const double *X = which ? C : K;

			for (size_t i = 0; i < n; i++)
				gsl_vector_set(col, i, -X[i * n + j]);
			gsl_linalg_cholesky_svx(Mc, col);
			for (size_t i = 0; i < n; i++)
				gsl_matrix_set(D, n + i, which * n + j, gsl_vector_get(col, i));
		}
	for (size_t i = 0; i < n; i++)
		wmax = fmax(wmax, fabs(gsl_matrix_get(D, n + i, i)));
	wmax = sqrt(wmax);
	for (size_t i = 0; i < nv; i++)
		for (size_t j = 0; j < nv; j++) {
			double d = i < n ? (i + n == j ? wmax : 0)
					 : gsl_matrix_get(D, i, j) / (j < n ? wmax : 1);

			gsl_matrix_set(W, i, j, d / rate);
		}
	for (size_t j = 0; j < nv; j++) {
		double c = 0;

		for (size_t i = 0; i < nv; i++)
			c += fabs(gsl_matrix_get(W, i, j));
		nrm = fmax(nrm, c);
	}
	while (ldexp(nrm, -sq) > 0.125)
		sq++;
	gsl_matrix_scale(W, ldexp(1, -sq));
	gsl_linalg_exponential_ss(W, P, GSL_PREC_DOUBLE);
	for (int k = 0; k < sq; k++) {
		gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, P, P, 0, W);
		gsl_matrix_memcpy(P, W);
	}
	/* state {q, q' / wmax} */
	knock_here(t, tip, v->data + n);
	gsl_vector_view vv = gsl_vector_subvector(v, n, n);
	gsl_vector_scale(&vv.vector, 1 / wmax);
	for (size_t k = 0; k < ns; k++) {
		double sum = 0;

		for (size_t i = 0; i < n; i++)
			sum += g[i] * gsl_vector_get(v, i);
		s[k] = sum;
		gsl_blas_dgemv(CblasNoTrans, 1, P, v, 0, vn);
		gsl_vector_memcpy(v, vn);
	}
	gsl_matrix_free(D);
	gsl_matrix_free(P);
	gsl_matrix_free(W);
	gsl_matrix_free(Mc);
	gsl_vector_free(v);
	gsl_vector_free(vn);
	gsl_vector_free(col);
	free(M);
	free(C);
	free(K);
	free(q);
	free(g);
}

/* The largest difference over the rms of b. */
static double rel_diff(const double *a, const double *b, size_t n)
{
	double d = 0, r = 0;

	for (size_t k = 0; k < n; k++) {
		d = fmax(d, fabs(a[k] - b[k]));
		r += b[k] * b[k];
	}
	return d / sqrt(r / (double)n);
}

static void test_modal_path(void)
{
	enum { NS = 501 }; /* 1 s at 500 Hz */
	static double a[NS], b[NS];
	/* the six values' bounds, as labs/forklift_params.c has them */
	const double lo[6] = { 0.5e6, 0.5e6, 1e6, 500, 500, 2e3 };
	const double hi[6] = { 10e6, 10e6, 20e6, 10e3, 10e3, 2e5 };
	/* N = 200 (806 x 806 modes, 4 s) reached 6.4e-8 and is left out for time */
	const int Nu[3] = { 2, 30, 100 }, Nd[2] = { 2, 6 };
	const double tol_u[3] = { 3e-12, 1e-8, TOL_U100 };
	fk_truck t;

	/* undamped: the closed form, N = 2, 30, 200 */
	for (int i = 0; i < 3; i++) {
		double worst;

		fk_truck_defaults(&t);
		t.N = Nu[i];
		t.c1 = t.c2 = t.c3 = t.zeta_beam = 0;
		undamped_here(&t, 0.8, 500, b, NS);
		check(fk_simulate(&t, 1, 0.8, 1, 500, a, NS) == NS, "modal knock N=%d ran", Nu[i]);
		worst = rel_diff(a, b, NS);
		/* reached: 6.8e-13 (N 2), 2.9e-9 (30), 1.2e-7 (100) */
		check(worst < tol_u[i],
		      "modal knock undamped N=%d: the closed form to %.0e of rms (%.1e)", Nu[i],
		      tol_u[i], worst);
	}
	/* rounding: k3 changed by 1e-9 moves the N = 30 stress as 1e-6 does,
	 * scaled (the exponential's moved it by 2e-5 of its rms at random) */
	{
		static double c[NS];
		double d9 = 0, d6 = 0, r = 0;

		fk_truck_defaults(&t);
		fk_simulate(&t, 1, 0.8, 1, 500, a, NS);
		t.k3 *= 1 + 1e-9;
		fk_simulate(&t, 1, 0.8, 1, 500, b, NS);
		fk_truck_defaults(&t);
		t.k3 *= 1 + 1e-6;
		fk_simulate(&t, 1, 0.8, 1, 500, c, NS);
		for (size_t k = 0; k < NS; k++) {
			d9 = fmax(d9, fabs(b[k] - a[k]));
			d6 = fmax(d6, fabs(c[k] - a[k]));
			r += a[k] * a[k];
		}
		r = sqrt(r / NS);
		/* reached: 0.825, rounding near 1e-9 of the rms */
		check(fabs(1e3 * d9 / d6 - 1) < 0.3,
		      "modal knock N=30: k3 + 1e-9 moves the stress by 1e-3 of what 1e-6 does, "
		      "within "
		      "30 %% (%.3f; %.1e of rms)",
		      1e3 * d9 / d6, d9 / r);
	}
	/* damped: the exponential written here, at the 64 corners, N = 2, 6 */
	for (int i = 0; i < 2; i++) {
		double worst = 0;

		for (int c = 0; c < 64; c++) {
			double p[6];

			for (int j = 0; j < 6; j++)
				p[j] = (c >> j) & 1 ? hi[j] : lo[j];
			fk_truck_defaults(&t);
			t.N = Nd[i];
			t.k1 = p[0];
			t.k2 = p[1];
			t.k3 = p[2];
			t.c1 = p[3];
			t.c2 = p[4];
			t.c3 = p[5];
			expm_here(&t, 0.8, 500, b, NS);
			if (fk_simulate(&t, 1, 0.8, 1, 500, a, NS) != NS) {
				worst = INFINITY;
				break;
			}
			worst = fmax(worst, rel_diff(a, b, NS));
		}
		/* reached: 4.7e-9 (N 2), 1.1e-8 (6): the stepped exponential's
		 * rounding, gathered over 500 steps */
		check(worst < TOL_DAMPED,
		      "modal knock damped N=%d, 64 corners: the exponential to %.0e of rms (%.1e)",
		      Nd[i], TOL_DAMPED, worst);
	}
}

int main(void)
{
	test_rigid_modes();
	test_corners();
	test_cantilever();
	test_convergence();
	test_rigid_limit();
	test_energy();
	test_static_stress();
	test_gauges_agree();
	test_figures();
	test_modal_path();
	test_refusals();
	printf("%d checks, %d failed\n", check_count, check_failures);
	return check_done();
}
