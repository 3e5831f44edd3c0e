/*
 * labs/forklift_modes.h - what labs/forklift_model.c lends
 * labs/forklift_sens.c: the complex modes of the first-order system, the
 * undamped modes' coordinates, the knock, and the springs' directions.
 * Not for use outside the forklift bench's physics: the rest sees
 * labs/forklift_model.h.
 */
#ifndef LAB_FORKLIFT_MODES_H
#define LAB_FORKLIFT_MODES_H

#include <complex.h>
#include <stddef.h>

#include <gsl/gsl_matrix.h>
#include <gsl/gsl_permutation.h>
#include <gsl/gsl_vector.h>

/* The eigen-decomposition D_s = U diag(lam) U^-1 of the first-order matrix
 * of M, C, K (n x n) in the scaled state v_s = {q, q' / wsc} (wsc about the
 * highest natural frequency: D_s's blocks of one size), with U's LU. */
typedef struct fk_eig {
	size_t n;
	double wsc;
	gsl_vector_complex *ev;     /* the 2n eigenvalues, lam */
	gsl_matrix_complex *U, *LU; /* the eigenvectors (columns) and U's LU */
	gsl_permutation *perm;
} fk_eig;

/* 0, or -1 with *why (M not positive definite, the solver failed, U
 * singular), e then empty. */
int fk_eig_of(const double *M, const double *C, const double *K, size_t n, fk_eig *e,
	      const char **why);
void fk_eig_free(fk_eig *e);
/* U^-1 v_s for v = {q, q'} (2n, unscaled) into c (2n): a state's weights on
 * the modes. 0, or -1. */
int fk_eig_solve(const fk_eig *e, const double *v, double complex *c);
/* F . u_j for an output row F (2n) on the unscaled state. */
double complex fk_eig_row(const fk_eig *e, const double *F, size_t j);
double complex fk_eig_lam(const fk_eig *e, size_t j);

/* M, C, K (n x n, in place), the knock v0 and the gauge's row F (2n), and
 * ng displacement rows G (ng x n) into the undamped modes' coordinates
 * (labs/forklift_model.c says how). 0, or -1. */
int fk_undamped_basis(double *M, double *C, double *K, size_t n, double *v0, double *F, double *G,
		      size_t ng);

/* The truck (labs/forklift_model.h), which this header does not include:
 * it lies below the model's file, which includes it. */
struct fk_truck;

/* The samples a knock of T seconds at rate has, k = 0 .. floor(T rate),
 * at most n; 0 with *why for a tip speed, T or rate that cannot be. */
size_t fk_samples(double tip_speed, double T, double rate, size_t n, const char **why);

/* The elastic gauge's row F (nq, its stress per unit of each displacement)
 * and its stress with every displacement zero, returned; scratch holds
 * nq. */
double fk_gauge_row(const struct fk_truck *t, size_t nq, double *F, double *scratch);

/* The knock's initial state v = {0, q'(0)} (2 nq). */
void fk_knock(const struct fk_truck *t, int el, size_t nq, double tip_speed, double *v);

/* The elastic model's three springs' directions g (3 rows of 2N + 3): the
 * front tyres', the rear tyres' and the cylinder's stretch, each spring's
 * energy k (g . q)^2 / 2 and its damper's c (g . q')^2 / 2 (the same rows
 * labs/forklift_model.c's elastic() adds to K and C). */
void fk_spring_dirs(const struct fk_truck *t, double *g);

#endif
