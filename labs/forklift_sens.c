/*
 * labs/forklift_sens.c - the elastic knock's stress with its derivatives
 * with respect to the tyres' stiffnesses and the three dampers
 * (fk_simulate_sens, labs/forklift_model.h): the fit's Jacobian without a
 * simulation for each of its columns.
 *
 * How. The free response is y(t) = F . exp(D t) v0. Each of k1, k2, c1,
 * c2, c3 enters D as a rank-one term, D + e a b^T (a spring's energy is
 * k (g . q)^2 / 2: a = {0, -M^-1 g}, b = {g, 0}; a damper's b = {0, g}),
 * so that
 *   dy/de = int_0^t F exp(D (t - s)) a  b^T exp(D s) v0 ds,
 * which on D's modes U diag(lam) U^-1 is the double sum
 *   sum_j sum_l A_j B_l (exp(lam_l t) - exp(lam_j t)) / (lam_l - lam_j)
 * (t exp(lam_j t) for l = j) with A_j = (F . u_j) (U^-1 a)_j and B_l =
 * (b . u_l) (U^-1 v0)_l. Gathered by exponential it is
 *   dy/de = sum_m exp(lam_m t) (P_m + A_m B_m t),
 *   P_m = B_m sum_{j != m} A_j / (lam_m - lam_j) + A_m sum_{l != m} B_l / (lam_m - lam_l),
 * O(n^2) once, then O(n) a sample with the powers the stress itself
 * takes: the five derivatives cost about what the stress does. It is the
 * exact derivative of the exact response (the Daleckii-Krein form of the
 * exponential's derivative), refused when two of D's eigenvalues come so
 * near that the quotients lose their digits (FK_SENS_GAP).
 *
 * k3 is not among them: it also sets the mast's Rayleigh damping (the
 * mast alone on its cylinder gives its coefficients), which is no
 * rank-one term; the fit differences k3 alone.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_linalg.h>

#include "forklift_model.h"
#include "forklift_modes.h"

/* Two eigenvalues nearer than this of their size leave 1 / (lam_m -
 * lam_j) with fewer than about seven of its digits. */
#define FK_SENS_GAP 1e-9

/* The stress's powers are taken afresh from cexp every this many samples,
 * as labs/forklift_model.c does (FK_MODES_ANCHOR there). */
#define FK_SENS_ANCHOR 64

static void say(const char **why, const char *s)
{
	if (why)
		*why = s;
}

/* Which spring direction (fk_spring_dirs' row) and kind each of the five
 * takes, in FK_SENS order; k3 (index 2) has none. */
static const int dir_of[FK_NSENS] = { 0, 1, -1, 0, 1, 2 };
static const int is_damper[FK_NSENS] = { 0, 0, 0, 1, 1, 1 };

/* x = M^-1 g for the n x n M (its Cholesky factor in L). */
static int mass_solve(const gsl_matrix *L, const double *g, double *x, size_t n)
{
	gsl_vector_const_view gv = gsl_vector_const_view_array(g, n);
	gsl_vector_view xv = gsl_vector_view_array(x, n);

	return gsl_linalg_cholesky_solve(L, &gv.vector, &xv.vector);
}

long fk_simulate_sens(const fk_truck *t, double tip_speed, double T, double rate, double *sigma,
		      double *dsigma, size_t n, const char **why)
{
	const size_t nq = fk_dof(t, 1), nv = 2 * nq;
	double *M = NULL, *C = NULL, *K = NULL, *v0 = NULL, *F = NULL, *G = NULL, *vec = NULL;
	double complex *gam = NULL, *al = NULL, *lam = NULL, *A = NULL, *B = NULL, *P = NULL;
	double complex *Q = NULL, *z = NULL, *zm = NULL;
	gsl_matrix *L = NULL;
	fk_eig e = { 0 };
	size_t count;
	double s0;
	long rc = -1;

	if (!nq)
		return fk_check(t, why);
	count = sigma && dsigma ? fk_samples(tip_speed, T, rate, n, why) : 0;
	if (!count) {
		if (!sigma || !dsigma)
			say(why, "the knock needs room for a sample");
		return -1;
	}
	M = calloc(nq * nq, sizeof *M);
	C = calloc(nq * nq, sizeof *C);
	K = calloc(nq * nq, sizeof *K);
	v0 = calloc(nv, sizeof *v0);
	F = calloc(nv, sizeof *F);
	G = calloc(3 * nq, sizeof *G);
	vec = calloc(nv, sizeof *vec);
	gam = calloc(nv, sizeof *gam);
	al = calloc(nv, sizeof *al);
	lam = calloc(nv, sizeof *lam);
	A = calloc(nv, sizeof *A);
	B = calloc(nv, sizeof *B);
	P = calloc(FK_NSENS * nv, sizeof *P);
	Q = calloc(FK_NSENS * nv, sizeof *Q);
	z = calloc(nv, sizeof *z);
	zm = calloc(nv, sizeof *zm);
	L = gsl_matrix_alloc(nq, nq);
	if (!M || !C || !K || !v0 || !F || !G || !vec || !gam || !al || !lam || !A || !B || !P ||
	    !Q || !z || !zm || !L) {
		say(why, "out of memory");
		goto out;
	}
	if (fk_matrices(t, 1, M, C, K, why))
		goto out;
	/* the gauge's row (linear in q), the knock, the springs */
	s0 = fk_gauge_row(t, nq, F, vec);
	fk_knock(t, 1, nq, tip_speed, v0);
	fk_spring_dirs(t, G);
	if (fk_undamped_basis(M, C, K, nq, v0, F, G, 3) || fk_eig_of(M, C, K, nq, &e, why)) {
		say(why, "the modes were refused");
		goto out;
	}
	memcpy(L->data, M, nq * nq * sizeof *M);
	if (gsl_linalg_cholesky_decomp1(L) || fk_eig_solve(&e, v0, gam)) {
		say(why, "the modes are dependent");
		goto out;
	}
	for (size_t j = 0; j < nv; j++) {
		lam[j] = fk_eig_lam(&e, j);
		al[j] = fk_eig_row(&e, F, j);
	}
	/* lam_m - lam_j is had to eps max |lam| of it: a pair nearer than
	 * FK_SENS_GAP of their size would lose the quotient's digits */
	for (size_t j = 0; j < nv; j++)
		for (size_t l = 0; l < j; l++)
			if (cabs(lam[j] - lam[l]) <
			    FK_SENS_GAP * fmax(cabs(lam[j]), cabs(lam[l]))) {
				say(why, "two of the modes are too near for the derivatives");
				goto out;
			}
	/* each value's A, B and the sums P */
	for (int p = 0; p < FK_NSENS; p++) {
		const double *g = G + (size_t)(dir_of[p] < 0 ? 0 : dir_of[p]) * nq;

		if (dir_of[p] < 0)
			continue;
		/* a = {0, -M^-1 g} */
		memset(vec, 0, nv * sizeof *vec);
		if (mass_solve(L, g, vec + nq, nq)) {
			say(why, "the mass matrix is not positive definite");
			goto out;
		}
		for (size_t i = nq; i < nv; i++)
			vec[i] = -vec[i];
		if (fk_eig_solve(&e, vec, A)) {
			say(why, "the modes are dependent");
			goto out;
		}
		/* b = {g, 0} for a spring, {0, g} for a damper */
		memset(vec, 0, nv * sizeof *vec);
		memcpy(vec + (is_damper[p] ? nq : 0), g, nq * sizeof *g);
		for (size_t j = 0; j < nv; j++) {
			A[j] *= al[j];
			B[j] = fk_eig_row(&e, vec, j) * gam[j];
		}
		for (size_t m = 0; m < nv; m++) {
			double complex sa = 0, sb = 0;

			for (size_t j = 0; j < nv; j++)
				if (j != m) {
					double complex d = 1 / (lam[m] - lam[j]);

					sa += A[j] * d;
					sb += B[j] * d;
				}
			P[p * nv + m] = B[m] * sa + A[m] * sb;
			Q[p * nv + m] = A[m] * B[m];
		}
	}
	/* the samples: the stress and the five, on the modes with Im lam >= 0
	 * (a pair's other half is the conjugate: twice the real part) */
	sigma[0] = s0;
	for (int p = 0; p < FK_NSENS; p++)
		if (dir_of[p] >= 0)
			dsigma[p * n] = 0;
	for (size_t j = 0; j < nv; j++)
		zm[j] = cexp(lam[j] / rate);
	for (size_t k = 1; k < count; k++) {
		const double tk = (double)k / rate;
		double s = 0, ds[FK_NSENS] = { 0 };

		for (size_t j = 0; j < nv; j++) {
			double f;

			if (cimag(lam[j]) < 0)
				continue;
			if (k % FK_SENS_ANCHOR == 1)
				z[j] = creal(lam[j]) * (double)(k - 1) / rate < -700
					   ? 0
					   : cexp(lam[j] * ((double)(k - 1) / rate));
			z[j] *= zm[j];
			f = cimag(lam[j]) > 0 ? 2 : 1;
			s += f * creal(al[j] * gam[j] * z[j]);
			for (int p = 0; p < FK_NSENS; p++)
				if (dir_of[p] >= 0)
					ds[p] +=
					    f * creal(z[j] * (P[p * nv + j] + Q[p * nv + j] * tk));
		}
		sigma[k] = s0 + s;
		for (int p = 0; p < FK_NSENS; p++)
			if (dir_of[p] >= 0)
				dsigma[p * n + k] = ds[p];
	}
	rc = (long)count;
out:
	fk_eig_free(&e);
	free(M);
	free(C);
	free(K);
	free(v0);
	free(F);
	free(G);
	free(vec);
	free(gam);
	free(al);
	free(lam);
	free(A);
	free(B);
	free(P);
	free(Q);
	free(z);
	free(zm);
	if (L)
		gsl_matrix_free(L);
	return rc;
}
