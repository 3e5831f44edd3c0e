/*
 * labs/forklift_model.h - the forklift bench's physics apart from any bench
 * state: a truck body on two tyres with a mast pinned to it and held by a
 * tilting cylinder, as a rigid mast (3 DOF: z, phi, psi) or as an elastic
 * mast of N Euler-Bernoulli elements (2N + 3 DOF); their matrices, their
 * undamped natural frequencies, and the exact response to a knock on the
 * mast as the stress at the strain gauge (labs/forklift_model.c says how).
 *
 * Coordinates. Rigid: q = {z, phi, psi} (body bounce m, pitch rad, mast
 * rotation rad). Elastic: q = {z, phi, theta_0, w_1, theta_1, ..., w_N,
 * theta_N}: w_i the mast's absolute horizontal displacement at node i
 * (x_i from the pin B at x = 0 up to the tip at x = L) and theta_i = w_x
 * there; w_0 = 0 at the pin is removed, theta_0 is free. One node lies at
 * the cylinder's height h4 (fk_node_h4).
 *
 * Matrices are n x n, row by row (n = fk_dof). Every function that can
 * refuse returns -1 with a sentence in *why (a static string; why may be
 * NULL) and has then written nothing it was given.
 */
#ifndef LAB_FORKLIFT_MODEL_H
#define LAB_FORKLIFT_MODEL_H

#include <complex.h>
#include <stddef.h>

#define FK_N_MIN 2   /* elements: one below h4 and one above at least */
#define FK_N_MAX 200 /* 403 DOF: the exponential of 806 x 806 is the ceiling */

/* The truck. SI units, angles in rad. */
typedef struct fk_truck {
	double k1, k2, k3;  /* front, rear tyre; tilting cylinder, N/m */
	double c1, c2, c3;  /* their dampers, N s/m */
	double m, m1, m2;   /* body, mast, load (tip mass), kg */
	double IC, IB;      /* body about its CG C; rigid mast about B, kg m^2 */
	double l1, l2, l3;  /* front tyre ahead of C, rear behind; l3 (in h), m */
	double l6;          /* load's centre ahead of the mast, m */
	double h3, h4;      /* h3 (in h); cylinder's and gauge's height on the mast, m */
	double L;           /* mast length, m */
	double alpha, beta; /* cylinder's inclination; beta of the rigid coupling */
	double BC;          /* B to the mast-and-load CG (rigid coupling), m */
	double E, rho;      /* mast's Young's modulus Pa, density kg/m^3 */
	double A, Iy;       /* mast's section area m^2, second moment m^4 */
	double zd;          /* gauge's distance from the neutral axis, m */
	double I2;          /* load's rotary inertia about its centre, kg m^2 */
	double zeta_beam;   /* mast's Rayleigh damping ratio (elastic model) */
	int N;              /* elements (elastic model) */
} fk_truck;

/* One sample for a screen: the body's bounce and pitch, the mast's
 * rotation (rigid: psi; elastic: w(h4) / h4, the rotation the cylinder
 * sees) and the tip's absolute horizontal displacement (rigid: L psi;
 * elastic: w(L)). */
typedef struct fk_frame {
	double t, z, phi, psi, tip;
} fk_frame;

/* Called once per sample k (t = k / rate) with the whole first-order state
 * v = {q, q'} of 2n numbers. */
typedef void (*fk_sample_fn)(void *ctx, size_t k, const double *v, size_t n);

/* The reference's defaults (its section 5). */
void fk_truck_defaults(fk_truck *t);

/* 0 if t is a truck the models can take (masses, inertias, stiffnesses,
 * E, rho, A, Iy, L positive; dampers and zeta_beam not negative; 0 < h4 <
 * L; N in FK_N_MIN..FK_N_MAX), else -1 with *why. */
int fk_check(const fk_truck *t, const char **why);

/* The number of DOF: 3 (rigid) or 2N + 3 (elastic); 0 if t is refused. */
size_t fk_dof(const fk_truck *t, int elastic);

/* The node at x = h4 in the elastic model's mesh: N1 = round(N h4 / L)
 * (at least 1, at most N - 1) equal elements below h4, N - N1 above. */
int fk_node_h4(const fk_truck *t);

/* M, C, K (each n x n, any may be NULL). Rigid: eqs 2.1 to 2.3 made
 * symmetric, with the cylinder's pitch stiffness (see the .c). Elastic:
 * from the energies. 0, or -1 with *why. */
int fk_matrices(const fk_truck *t, int elastic, double *M, double *C, double *K, const char **why);

/* The undamped natural frequencies in Hz, lowest first, n of them into hz.
 * An eigenvalue of K - lambda M below zero (an unstable truck, which the
 * models' K, sums of springs' squares, cannot give) would be returned as
 * -sqrt(-lambda) / 2 pi, so that it sorts first and shows. 0, or -1 with
 * *why. */
int fk_modes(const fk_truck *t, int elastic, double *hz, const char **why);

/* The mast's element matrices alone, clamped at x = 0 and free at L
 * (w_0 = theta_0 = 0): N equal elements of bending stiffness EI and mass
 * per length rhoA; the nf lowest frequencies in Hz (nf <= 2N). For testing
 * the element against the cantilever's closed form. 0, or -1 with *why. */
int fk_cantilever(double EI, double rhoA, double L, int N, double *hz, size_t nf, const char **why);

/* The stress at the gauge (x = h4, z_d from the neutral axis) in MPa.
 * Elastic: E z_d w_xx(h4) from the displacements q (the mean of the
 * elements below and above the node; qdd unused, may be NULL). Rigid: the
 * bending moment at h4 that the inertia of what lies above h4 needs, from
 * the accelerations qdd (q unused). NAN if t is refused. */
double fk_gauge(const fk_truck *t, int elastic, const double *q, const double *qdd);

/* The response to a knock: all initial conditions zero but the mast's
 * rotation rate, tip_speed / L (elastic: w' = x tip_speed / L, theta' =
 * tip_speed / L at every node), advanced exactly by the exponential of the
 * first-order system over each sample period 1 / rate. Samples k = 0, 1,
 * ..., K at t = k / rate with K = floor(T rate), at most n of them: the
 * gauge's stress (MPa) into sigma, the frames into frames (if not NULL),
 * and each state to each (if not NULL). With neither frames nor each, the
 * elastic model's stress is summed from its complex modes instead
 * (fk_first_order_modes: as exact, and O(n) a sample once the modes are
 * had, against the exponential's O(n^2)); if they are refused, the
 * exponential steps it. The number of samples written, or -1 with *why. */
long fk_run(const fk_truck *t, int elastic, double tip_speed, double T, double rate, double *sigma,
	    fk_frame *frames, size_t n, fk_sample_fn each, void *ctx, const char **why);

/* The complex modes of v' = D v, D = [[0, I], [-M^-1 K, -M^-1 C]] (M, C, K
 * n x n row by row, M positive definite), and an initial state's weights
 * on nr outputs: output r of the free response from v(0) = v0 (2n) is
 * y_r(t) = F_r . v(t) = Re sum_j w[j nr + r] exp(lam[j] t), F nr rows of 2n
 * row by row. Only the modes with Im lam >= 0 are kept, *nl of them (a
 * pair's other half is the conjugate; its weight is doubled in). lam has
 * room for 2n and w for 2n nr. Exact but for rounding at any t; refused
 * (-1 with *why) when M is not positive definite, the eigensolver fails or
 * the modes are too near to dependent (a defective D) for the weights to
 * mean anything. */
int fk_first_order_modes(const double *M, const double *C, const double *K, size_t n,
			 const double *v0, const double *F, size_t nr, size_t *nl,
			 double complex *lam, double complex *w, const char **why);

/* The six spring and damper values' order in fk_simulate_sens's rows:
 * k1, k2, k3, c1, c2, c3 (the fit's FKF_K1 .. FKF_C3). */
#define FK_NSENS 6

/* The elastic model's stress (as fk_simulate gives it, from the complex
 * modes) into sigma, and its derivatives with respect to k1, k2, c1, c2
 * and c3 (MPa per N/m, per N s/m) into rows 0, 1, 3, 4, 5 of dsigma (row r
 * at dsigma + r n); row 2 (k3, which also sets the mast's Rayleigh
 * damping) is not written. Exact as the stress is (labs/forklift_sens.c
 * says how). The number of samples, or -1 with *why: a truck refused, or
 * modes refused or too near each other for the derivatives (then a caller
 * differences the stress instead). */
long fk_simulate_sens(const fk_truck *t, double tip_speed, double T, double rate, double *sigma,
		      double *dsigma, size_t n, const char **why);

/* fk_run for the stress alone. */
long fk_simulate(const fk_truck *t, int elastic, double tip_speed, double T, double rate,
		 double *sigma, size_t n);

#endif
