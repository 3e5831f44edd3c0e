/*
 * labs/forklift_model.c - the forklift bench's physics (labs/forklift_model.h).
 *
 * Rigid mast: eqs 2.1 to 2.3 of the reference, made symmetric
 * (labs/forklift.md, "Model"): (2.1) and (2.2) gain the mast's coupling
 * m_M BC sin(beta) psi'' and l1 m_M BC sin(beta) psi'', (2.3) gains k3 h
 * phi and c3 h phi', and (2.2) the cylinder's own stiffness and damping
 * against the body's pitch, k3 b^2 phi and c3 b^2 phi' with b = h / (h4
 * cos(alpha)), which the energies give (below) and the seed's k_KK lacks.
 * Without them K is indefinite at a corner of the bounds (tyres 0.5e6,
 * cylinder 20e6 N/m: a root of -3.76 Hz), a truck that falls over.
 *
 * Elastic mast, from the energies (linearised Lagrange), so that M, C and K
 * are symmetric by construction:
 *   T = m z'^2/2 + IC phi'^2/2                       body
 *     + m1 (z' + l1 phi')^2/2                        mast moving up with the pin
 *     + int rho A w'^2/2 dx                          mast, horizontally (FE)
 *     + m2 w_L'^2/2 + m2 (z' + l1 phi' + l6 th_L')^2/2 + I2 th_L'^2/2   load
 *   V = k1 (z + l1 phi)^2/2 + k2 (z - l2 phi)^2/2    tyres (k_K = l1 k1 - l2 k2)
 *     + int E Iy w_xx^2/2 dx                         mast bending (FE)
 *     + k3 s^2/2,  s = cos(alpha) w(h4) + h / (h4 cos(alpha)) phi   cylinder
 * and the dissipation the same with c1, c2, c3, plus the mast's Rayleigh
 * damping a M_b + b K_b. In the rigid limit w = x psi the cylinder's stretch
 * gives the rigid model's h4^2 cos^2(alpha) k3 psi^2 and k3 h phi psi, and
 * also k3 h^2 / (h4 cos(alpha))^2 phi^2: the cylinder's own stiffness
 * against the body's pitch, which keeps K a sum of squares (positive
 * definite at every corner of the parameters), and which the rigid model
 * takes too. The load's vertical inertia gives the
 * coupling m2 l6 (where the rigid model has m_M BC sin(beta)) and the mast's
 * inertia about B comes to rho A L^3/3 + m2 L^2 + I2 + m2 l6^2.
 *
 * The mesh puts a node at h4 (the cylinder's spring acts on it and the
 * gauge reads there): N1 equal elements below, N - N1 above.
 *
 * Rayleigh damping: M_b is the mast's consistent mass with the load's
 * horizontal mass on w_L and I2 + m2 l6^2 on theta_L, K_b its bending
 * stiffness; a and b give zeta_beam at the two lowest modes of the mast
 * alone (the body held) on its cylinder, k3 cos^2(alpha) at h4: its
 * rotation on the cylinder and its first bending mode.
 *
 * The knock: v' = D v with D = [[0, I], [-M^-1 K, -M^-1 C]] is linear and
 * autonomous, so v((k+1)/rate) = Phi v(k/rate) with Phi = expm(D / rate),
 * exact but for rounding at any rate. The stress alone (no frames, no
 * state asked) is had more cheaply from D's complex modes: sigma(t) =
 * Re sum_j w_j exp(lam_j t), w_j = (g . u_j) c_j with U c = v(0), as exact;
 * at N = 30 the modes cost less than half the exponential and each sample
 * O(n) against its O(n^2) (labs/forklift.md, "The fit").
 */
#include "forklift_model.h"
#include "forklift_modes.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_sort.h>
#include <gsl/gsl_sort_vector.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static void say(const char **why, const char *s)
{
	if (why)
		*why = s;
}

void fk_truck_defaults(fk_truck *t)
{
	const double deg = M_PI / 180;

	memset(t, 0, sizeof *t);
	t->k1 = 3.8e6;
	t->k2 = 4.2e6;
	t->k3 = 8.8e6;
	t->c1 = 3.2e3;
	t->c2 = 2.8e3;
	t->c3 = 2e4;
	t->m = 2300;
	t->m1 = 250;
	t->m2 = 600;
	t->IC = 1100;
	t->IB = 6400;
	t->l1 = 1.15;
	t->l2 = 0.2;
	t->l3 = 0.9;
	t->l6 = 0.5;
	t->h3 = 0.4;
	t->h4 = 0.5;
	t->L = 3;
	t->alpha = 18 * deg;
	t->beta = 7.5 * deg;
	t->BC = 2.5;
	t->E = 2e11;
	t->rho = 7850;
	t->A = 1.06e-2;
	t->Iy = 3.0e-5;
	t->zd = 0.075;
	t->I2 = 100;
	t->zeta_beam = 0.01;
	t->N = 30;
}

int fk_check(const fk_truck *t, const char **why)
{
	if (!t) {
		say(why, "no truck");
		return -1;
	}
	const double pos[] = { t->k1, t->k2, t->k3, t->m,   t->m1, t->m2, t->IC,
			       t->IB, t->L,  t->E,  t->rho, t->A,  t->Iy };
	const double nonneg[] = { t->c1, t->c2, t->c3, t->zeta_beam, t->I2 };
	const double all[] = { t->l1, t->l2,    t->l3,   t->l6, t->h3,
			       t->h4, t->alpha, t->beta, t->BC, t->zd };

	for (size_t i = 0; i < sizeof pos / sizeof *pos; i++)
		if (!(pos[i] > 0) || !isfinite(pos[i])) {
			say(why,
			    "masses, inertias, stiffnesses, E, rho, A, Iy and L must be positive");
			return -1;
		}
	for (size_t i = 0; i < sizeof nonneg / sizeof *nonneg; i++)
		if (!(nonneg[i] >= 0) || !isfinite(nonneg[i])) {
			say(why, "dampers, zeta_beam and I2 must not be negative");
			return -1;
		}
	for (size_t i = 0; i < sizeof all / sizeof *all; i++)
		if (!isfinite(all[i])) {
			say(why, "a length or angle is not a number");
			return -1;
		}
	if (!(t->h4 > 0 && t->h4 < t->L)) {
		say(why, "the cylinder's height h4 must lie between the pin and the tip");
		return -1;
	}
	if (fabs(cos(t->alpha)) < 1e-6) {
		say(why, "a cylinder at 90 degrees does not hold the mast");
		return -1;
	}
	if (t->N < FK_N_MIN || t->N > FK_N_MAX) {
		say(why, "the number of elements N must be 2 to 200");
		return -1;
	}
	return 0;
}

size_t fk_dof(const fk_truck *t, int elastic)
{
	if (fk_check(t, NULL))
		return 0;
	return elastic ? (size_t)(2 * t->N + 3) : 3;
}

int fk_node_h4(const fk_truck *t)
{
	int n1 = (int)lround(t->N * t->h4 / t->L);

	if (n1 < 1)
		n1 = 1;
	if (n1 > t->N - 1)
		n1 = t->N - 1;
	return n1;
}

/* x of node i */
static double node_x(const fk_truck *t, int i)
{
	int n1 = fk_node_h4(t);

	if (i <= n1)
		return t->h4 * i / n1;
	return t->h4 + (t->L - t->h4) * (i - n1) / (t->N - n1);
}

/* Hermite cubic element of length l on (w1, th1, w2, th2). */
static void element(double EI, double rhoA, double l, double ke[16], double me[16])
{
	const double k[16] = { 12,  6 * l,  -12, 6 * l,  6 * l, 4 * l * l, -6 * l, 2 * l * l,
			       -12, -6 * l, 12,  -6 * l, 6 * l, 2 * l * l, -6 * l, 4 * l * l };
	const double m[16] = { 156, 22 * l, 54,  -13 * l, 22 * l,  4 * l * l,  13 * l,  -3 * l * l,
			       54,  13 * l, 156, -22 * l, -13 * l, -3 * l * l, -22 * l, 4 * l * l };

	for (int i = 0; i < 16; i++) {
		ke[i] = EI / (l * l * l) * k[i];
		me[i] = rhoA * l / 420 * m[i];
	}
}

/* Global index of w_i (d = 0) or theta_i (d = 1) in the elastic model; -1
 * for w_0, which the pin removes. */
static int eidx(int i, int d)
{
	if (i == 0)
		return d ? 2 : -1;
	return 2 * i + 1 + d;
}

/* Adds w a a^T over the index list ix (entries -1 skipped). */
static void add_outer(double *X, size_t n, const int *ix, const double *a, int na, double w)
{
	for (int i = 0; i < na; i++)
		for (int j = 0; j < na; j++)
			if (ix[i] >= 0 && ix[j] >= 0)
				X[ix[i] * n + ix[j]] += w * a[i] * a[j];
}

/* The mast's FE matrices on the elastic model's indices (of an n x n). */
static void assemble_beam(const fk_truck *t, size_t n, double *Mb, double *Kb)
{
	double ke[16], me[16];

	for (int e = 0; e < t->N; e++) {
		const int ix[4] = { eidx(e, 0), eidx(e, 1), eidx(e + 1, 0), eidx(e + 1, 1) };

		element(t->E * t->Iy, t->rho * t->A, node_x(t, e + 1) - node_x(t, e), ke, me);
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++)
				if (ix[i] >= 0 && ix[j] >= 0) {
					if (Mb)
						Mb[ix[i] * n + ix[j]] += me[i * 4 + j];
					if (Kb)
						Kb[ix[i] * n + ix[j]] += ke[i * 4 + j];
				}
	}
}

static double h_arm(const fk_truck *t)
{
	return 0.5 * (t->l3 - t->l1) * t->h4 * sin(t->alpha) + t->h3 * t->h4 * cos(t->alpha);
}

static void rigid(const fk_truck *t, double *M, double *C, double *K)
{
	const double mM = t->m1 + t->m2, h = h_arm(t), l1 = t->l1, l2 = t->l2;
	const double cpl = mM * t->BC * sin(t->beta);
	const double hc2 = t->h4 * t->h4 * cos(t->alpha) * cos(t->alpha), b2 = h * h / hc2;
	const double m[9] = { t->m + mM, l1 * mM, cpl,      l1 * mM, t->IC + l1 * l1 * mM,
			      l1 * cpl,  cpl,     l1 * cpl, t->IB };
	const double c[9] = { t->c1 + t->c2,
			      l1 * t->c1 - l2 * t->c2,
			      0,
			      l1 * t->c1 - l2 * t->c2,
			      l1 * l1 * t->c1 + l2 * l2 * t->c2 + b2 * t->c3,
			      t->c3 * h,
			      0,
			      t->c3 * h,
			      hc2 * t->c3 };
	const double k[9] = { t->k1 + t->k2,
			      l1 * t->k1 - l2 * t->k2,
			      0,
			      l1 * t->k1 - l2 * t->k2,
			      l1 * l1 * t->k1 + l2 * l2 * t->k2 + b2 * t->k3,
			      t->k3 * h,
			      0,
			      t->k3 * h,
			      hc2 * t->k3 };

	if (M)
		memcpy(M, m, sizeof m);
	if (C)
		memcpy(C, c, sizeof c);
	if (K)
		memcpy(K, k, sizeof k);
}

/* Lowest two natural frequencies (rad/s) of the mast alone, the body held,
 * on its cylinder: for the Rayleigh coefficients. */
static int mast_alone(const fk_truck *t, const double *Mb, const double *Kb, size_t n, double *w1,
		      double *w2)
{
	const size_t nb = n - 2; /* theta_0 .. theta_N at indices 2 .. n-1 */
	const int wh = eidx(fk_node_h4(t), 0) - 2;
	gsl_matrix *A = gsl_matrix_alloc(nb, nb), *B = gsl_matrix_alloc(nb, nb);
	gsl_vector *ev = gsl_vector_alloc(nb);
	gsl_eigen_gensymm_workspace *ws = gsl_eigen_gensymm_alloc(nb);
	int rc;

	for (size_t i = 0; i < nb; i++)
		for (size_t j = 0; j < nb; j++) {
			gsl_matrix_set(A, i, j, Kb[(i + 2) * n + j + 2]);
			gsl_matrix_set(B, i, j, Mb[(i + 2) * n + j + 2]);
		}
	*gsl_matrix_ptr(A, wh, wh) += t->k3 * cos(t->alpha) * cos(t->alpha);
	rc = gsl_eigen_gensymm(A, B, ev, ws);
	if (!rc) {
		gsl_sort_vector(ev);
		*w1 = sqrt(gsl_vector_get(ev, 0));
		*w2 = sqrt(gsl_vector_get(ev, 1));
	}
	gsl_eigen_gensymm_free(ws);
	gsl_vector_free(ev);
	gsl_matrix_free(B);
	gsl_matrix_free(A);
	return rc;
}

/* The elastic model's three springs, each on two coordinates: the front
 * tyres' z + l1 phi, the rear's z - l2 phi, the cylinder's stretch
 * cos(alpha) w(h4) + h / (h4 cos(alpha)) phi. The one statement of them,
 * for the matrices (elastic) and for the derivatives (fk_spring_dirs). */
static void springs(const fk_truck *t, int ix[3][2], double a[3][2])
{
	const double ca = cos(t->alpha);

	ix[0][0] = ix[1][0] = 0;
	ix[0][1] = ix[1][1] = ix[2][1] = 1;
	ix[2][0] = eidx(fk_node_h4(t), 0);
	a[0][0] = a[1][0] = 1;
	a[0][1] = t->l1;
	a[1][1] = -t->l2;
	a[2][0] = ca;
	a[2][1] = h_arm(t) / (t->h4 * ca);
}

void fk_spring_dirs(const fk_truck *t, double *g)
{
	const size_t n = (size_t)(2 * t->N + 3);
	int ix[3][2];
	double a[3][2];

	springs(t, ix, a);
	memset(g, 0, 3 * n * sizeof *g);
	for (size_t r = 0; r < 3; r++)
		for (int c = 0; c < 2; c++)
			g[r * n + (size_t)ix[r][c]] = a[r][c];
}

static int elastic(const fk_truck *t, double *M, double *C, double *K)
{
	const size_t n = (size_t)(2 * t->N + 3);
	const int iz = 0, ip = 1, wL = eidx(t->N, 0), thL = eidx(t->N, 1);
	double *Mb = calloc(n * n, sizeof *Mb), *Kb = calloc(n * n, sizeof *Kb);
	double w1 = 0, w2 = 0;
	int rc = 0;

	if (!Mb || !Kb) {
		free(Mb);
		free(Kb);
		return -1;
	}
	assemble_beam(t, n, Mb, Kb);
	Mb[wL * n + wL] += t->m2;
	Mb[thL * n + thL] += t->I2 + t->m2 * t->l6 * t->l6;

	if (M) {
		const int pin[2] = { iz, ip }, tip[3] = { iz, ip, thL };
		const double a[2] = { 1, t->l1 }, b[3] = { 1, t->l1, t->l6 };

		memcpy(M, Mb, n * n * sizeof *M);
		/* Mb holds m2 l6^2 on theta_L, which the load's vertical
		 * motion below gives again. */
		M[thL * n + thL] -= t->m2 * t->l6 * t->l6;
		M[iz * n + iz] += t->m;
		M[ip * n + ip] += t->IC;
		add_outer(M, n, pin, a, 2, t->m1);
		add_outer(M, n, tip, b, 3, t->m2);
	}
	{
		int ix[3][2];
		double e[3][2];

		springs(t, ix, e);
		if (K) {
			memcpy(K, Kb, n * n * sizeof *K);
			add_outer(K, n, ix[0], e[0], 2, t->k1);
			add_outer(K, n, ix[1], e[1], 2, t->k2);
			add_outer(K, n, ix[2], e[2], 2, t->k3);
		}
		if (C) {
			double a = 0, b = 0;

			if (t->zeta_beam > 0) {
				if (mast_alone(t, Mb, Kb, n, &w1, &w2))
					rc = -1;
				a = 2 * t->zeta_beam * w1 * w2 / (w1 + w2);
				b = 2 * t->zeta_beam / (w1 + w2);
			}
			for (size_t i = 0; i < n * n; i++)
				C[i] = a * Mb[i] + b * Kb[i];
			add_outer(C, n, ix[0], e[0], 2, t->c1);
			add_outer(C, n, ix[1], e[1], 2, t->c2);
			add_outer(C, n, ix[2], e[2], 2, t->c3);
		}
	}
	free(Mb);
	free(Kb);
	return rc;
}

int fk_matrices(const fk_truck *t, int el, double *M, double *C, double *K, const char **why)
{
	if (fk_check(t, why))
		return -1;
	if (!el) {
		rigid(t, M, C, K);
		return 0;
	}
	if (elastic(t, M, C, K)) {
		say(why, "out of memory, or the mast's modes for its damping failed");
		return -1;
	}
	return 0;
}

/* Generalised eigenvalues of (K, M), n x n row by row, as signed Hz sorted. */
static int gen_modes(const double *M, const double *K, size_t n, double *hz)
{
	gsl_matrix_const_view mv = gsl_matrix_const_view_array(M, n, n);
	gsl_matrix_const_view kv = gsl_matrix_const_view_array(K, n, n);
	gsl_matrix *A = gsl_matrix_alloc(n, n), *B = gsl_matrix_alloc(n, n);
	gsl_matrix *V = gsl_matrix_alloc(n, n);
	gsl_vector *ev = gsl_vector_alloc(n);
	gsl_eigen_gensymmv_workspace *ws = gsl_eigen_gensymmv_alloc(n);
	int rc;

	gsl_matrix_memcpy(A, &kv.matrix);
	gsl_matrix_memcpy(B, &mv.matrix);
	rc = gsl_eigen_gensymmv(A, B, ev, V, ws);
	if (!rc) {
		for (size_t i = 0; i < n; i++) {
			double l = gsl_vector_get(ev, i);

			hz[i] = (l >= 0 ? sqrt(l) : -sqrt(-l)) / (2 * M_PI);
		}
		gsl_sort(hz, 1, n);
	}
	gsl_eigen_gensymmv_free(ws);
	gsl_vector_free(ev);
	gsl_matrix_free(V);
	gsl_matrix_free(B);
	gsl_matrix_free(A);
	return rc;
}

int fk_modes(const fk_truck *t, int el, double *hz, const char **why)
{
	size_t n = fk_dof(t, el);
	double *M, *K;
	int rc;

	if (!n)
		return fk_check(t, why);
	M = calloc(n * n, sizeof *M);
	K = calloc(n * n, sizeof *K);
	rc = (!M || !K) ? -1 : fk_matrices(t, el, M, NULL, K, why);
	if (!rc && gen_modes(M, K, n, hz)) {
		say(why, "the eigenvalue solver failed (is M positive definite?)");
		rc = -1;
	}
	free(M);
	free(K);
	return rc;
}

int fk_cantilever(double EI, double rhoA, double L, int N, double *hz, size_t nf, const char **why)
{
	size_t n = 2 * (size_t)N;
	double ke[16], me[16], *M, *K, *all;
	int rc = 0;

	if (!(EI > 0 && rhoA > 0 && L > 0) || N < 1 || N > FK_N_MAX || nf < 1 ||
	    nf > 2 * (size_t)N) {
		say(why, "EI, rhoA and L must be positive, N 1 to 200 and nf 1 to 2N");
		return -1;
	}
	M = calloc(n * n, sizeof *M);
	K = calloc(n * n, sizeof *K);
	all = calloc(n, sizeof *all);
	if (!M || !K || !all) {
		rc = -1;
		goto out;
	}
	element(EI, rhoA, L / N, ke, me);
	for (int e = 0; e < N; e++)
		for (int i = 0; i < 4; i++)
			for (int j = 0; j < 4; j++) {
				/* node e's (w, theta) at 2(e-1), 2(e-1)+1: node 0 clamped */
				int gi = 2 * (e - 1) + i, gj = 2 * (e - 1) + j;

				if (gi < 0 || gj < 0)
					continue;
				M[gi * n + gj] += me[i * 4 + j];
				K[gi * n + gj] += ke[i * 4 + j];
			}
	if (gen_modes(M, K, n, all)) {
		say(why, "the eigenvalue solver failed");
		rc = -1;
	} else
		memcpy(hz, all, nf * sizeof *hz);
out:
	free(M);
	free(K);
	free(all);
	return rc;
}

/* Moment at h4 per unit of EI w_xx: see fk_gauge. */
double fk_gauge(const fk_truck *t, int el, const double *q, const double *qdd)
{
	double Mh;

	if (fk_check(t, NULL))
		return NAN;
	if (el) {
		/* A node is where the FE curvature jumps; the true moment is
		 * continuous at the cylinder's point force, so the two sides'
		 * mean is taken. */
		const int j = fk_node_h4(t);
		const double lb = node_x(t, j) - node_x(t, j - 1),
			     la = node_x(t, j + 1) - node_x(t, j);
		double w[3], th[3];

		for (int k = 0; k < 3; k++) {
			int iw = eidx(j - 1 + k, 0);

			w[k] = iw < 0 ? 0 : q[iw];
			th[k] = q[eidx(j - 1 + k, 1)];
		}
		/* w'' at the end (xi = 1) of the element below and the start
		 * (xi = 0) of the one above, from the Hermite cubics. */
		double below = (6 * w[0] + 2 * lb * th[0] - 6 * w[1] + 4 * lb * th[1]) / (lb * lb);
		double above = (-6 * w[1] - 4 * la * th[1] + 6 * w[2] - 2 * la * th[2]) / (la * la);

		return t->E * t->zd * 0.5 * (below + above) / 1e6;
	}
	/* d'Alembert on what lies above h4: the mast's line mass m1 / L at x
	 * accelerating by x psi'' (lever x - h4; its vertical acceleration is
	 * along its axis and bends nothing), the load horizontally (L psi'',
	 * lever L - h4) and vertically (lever l6), its rotary inertia. The
	 * sign is that of E Iy w_xx: a tip force in +w gives +F (L - h4). */
	{
		const double L = t->L, h4 = t->h4, pdd = qdd[2];
		const double beam = t->m1 / L * (L * L * L / 3 - h4 * L * L / 2 + h4 * h4 * h4 / 6);
		const double vert = qdd[0] + t->l1 * qdd[1] + t->l6 * pdd;

		Mh =
		    -(beam * pdd + t->m2 * L * (L - h4) * pdd + t->m2 * t->l6 * vert + t->I2 * pdd);
	}
	return Mh * t->zd / t->Iy / 1e6;
}

/* D = [[0, I], [-M^-1 K, -M^-1 C]] into the 2n x 2n matrix D. */
static int first_order(const double *M, const double *C, const double *K, size_t n, gsl_matrix *D)
{
	gsl_matrix *Mi = gsl_matrix_alloc(n, n);
	gsl_matrix_const_view kv = gsl_matrix_const_view_array(K, n, n);
	gsl_matrix_const_view cv = gsl_matrix_const_view_array(C, n, n);
	gsl_matrix_view lo = gsl_matrix_submatrix(D, n, 0, n, n);
	gsl_matrix_view lr = gsl_matrix_submatrix(D, n, n, n, n);
	int rc;

	memcpy(Mi->data, M, n * n * sizeof *M);
	gsl_matrix_set_zero(D);
	for (size_t i = 0; i < n; i++)
		gsl_matrix_set(D, i, n + i, 1);
	rc = gsl_linalg_cholesky_decomp1(Mi);
	if (!rc)
		rc = gsl_linalg_cholesky_invert(Mi);
	if (!rc) {
		gsl_blas_dsymm(CblasLeft, CblasUpper, -1, Mi, &kv.matrix, 0, &lo.matrix);
		gsl_blas_dsymm(CblasLeft, CblasUpper, -1, Mi, &cv.matrix, 0, &lr.matrix);
	}
	gsl_matrix_free(Mi);
	return rc;
}

/* 1-norm (largest column sum) of an n x n block of X at (r, c). */
static double norm1(const gsl_matrix *X, size_t r, size_t c, size_t n)
{
	double best = 0;

	for (size_t j = 0; j < n; j++) {
		double sum = 0;

		for (size_t i = 0; i < n; i++)
			sum += fabs(gsl_matrix_get(X, r + i, c + j));
		best = fmax(best, sum);
	}
	return best;
}

/* Phi = expm(D dt), D the 2n x 2n first-order matrix; W is workspace.
 * GSL's exponential picks its scaling from the largest entry, not the
 * norm, which for a mast of many elements leaves too few Taylor terms
 * (energy drifted 1e-4 over a knock); so the state is first balanced
 * (velocities over w_s, w_s ~ the highest natural frequency, so that both
 * off-diagonal blocks are of w_s), the matrix scaled by 2^-s to a 1-norm
 * below FK_EXPM_NORM, and the exponential squared s times. */
#define FK_EXPM_NORM 0.25
static int expm_step(const gsl_matrix *D, size_t n, double dt, gsl_matrix *Phi, gsl_matrix *W)
{
	double ws = sqrt(fmax(norm1(D, n, 0, n), 1e-300)), nrm;
	int s = 0, rc;
	gsl_error_handler_t *old;

	for (size_t i = 0; i < 2 * n; i++)
		for (size_t j = 0; j < 2 * n; j++) {
			double d = gsl_matrix_get(D, i, j);

			if (i < n && j >= n)
				d *= ws;
			else if (i >= n && j < n)
				d /= ws;
			gsl_matrix_set(W, i, j, d * dt);
		}
	nrm = norm1(W, 0, 0, 2 * n);
	if (nrm > FK_EXPM_NORM)
		s = (int)ceil(log2(nrm / FK_EXPM_NORM));
	gsl_matrix_scale(W, ldexp(1, -s));
	/* GSL's handler would abort; the failure is reported instead. */
	old = gsl_set_error_handler_off();
	rc = gsl_linalg_exponential_ss(W, Phi, GSL_PREC_DOUBLE);
	gsl_set_error_handler(old);
	for (int k = 0; k < s && !rc; k++) {
		gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, Phi, Phi, 0, W);
		gsl_matrix_memcpy(Phi, W);
	}
	for (size_t i = 0; i < 2 * n; i++)
		for (size_t j = 0; j < 2 * n; j++) {
			if (i < n && j >= n)
				*gsl_matrix_ptr(Phi, i, j) /= ws;
			else if (i >= n && j < n)
				*gsl_matrix_ptr(Phi, i, j) *= ws;
		}
	return rc;
}

/* A basis whose weights grow past this many times the state they add up
 * to loses that many of its digits to cancellation: near-dependent modes,
 * a defective D. */
#define FK_MODES_GROWTH 1e8

void fk_eig_free(fk_eig *e)
{
	if (e->ev)
		gsl_vector_complex_free(e->ev);
	if (e->U)
		gsl_matrix_complex_free(e->U);
	if (e->LU)
		gsl_matrix_complex_free(e->LU);
	if (e->perm)
		gsl_permutation_free(e->perm);
	memset(e, 0, sizeof *e);
}

int fk_eig_of(const double *M, const double *C, const double *K, size_t n, fk_eig *e,
	      const char **why)
{
	const size_t nv = 2 * n;
	gsl_matrix *D = gsl_matrix_alloc(nv, nv);
	gsl_eigen_nonsymmv_workspace *ws = gsl_eigen_nonsymmv_alloc(nv);
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	int rc = -1, sgn;

	memset(e, 0, sizeof *e);
	e->n = n;
	e->ev = gsl_vector_complex_alloc(nv);
	e->U = gsl_matrix_complex_alloc(nv, nv);
	e->LU = gsl_matrix_complex_alloc(nv, nv);
	e->perm = gsl_permutation_alloc(nv);
	if (!D || !ws || !e->ev || !e->U || !e->LU || !e->perm) {
		say(why, "out of memory");
		goto out;
	}
	if (first_order(M, C, K, n, D)) {
		say(why, "the mass matrix is not positive definite");
		goto out;
	}
	/* The state {q, q' / wsc}, wsc ~ the highest natural frequency, as
	 * for the exponential: D's blocks of one size, its eigenvectors well
	 * conditioned. */
	e->wsc = sqrt(fmax(norm1(D, n, 0, n), 1e-300));
	for (size_t i = 0; i < n; i++) {
		gsl_matrix_set(D, i, n + i, e->wsc);
		for (size_t j = 0; j < n; j++)
			*gsl_matrix_ptr(D, n + i, j) /= e->wsc;
	}
	gsl_eigen_nonsymmv_params(1, ws);
	if (gsl_eigen_nonsymmv(D, e->ev, e->U, ws)) {
		say(why, "the eigensolver failed");
		goto out;
	}
	gsl_matrix_complex_memcpy(e->LU, e->U);
	if (gsl_linalg_complex_LU_decomp(e->LU, e->perm, &sgn)) {
		say(why, "the modes are dependent");
		goto out;
	}
	rc = 0;
out:
	gsl_set_error_handler(old);
	if (D)
		gsl_matrix_free(D);
	if (ws)
		gsl_eigen_nonsymmv_free(ws);
	if (rc)
		fk_eig_free(e);
	return rc;
}

int fk_eig_solve(const fk_eig *e, const double *v, double complex *c)
{
	const size_t n = e->n, nv = 2 * n;
	gsl_vector_complex *b = gsl_vector_complex_alloc(nv), *x = gsl_vector_complex_alloc(nv);
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	int rc = -1;

	if (b && x) {
		for (size_t i = 0; i < nv; i++)
			gsl_vector_complex_set(b, i,
					       gsl_complex_rect(i < n ? v[i] : v[i] / e->wsc, 0));
		rc = gsl_linalg_complex_LU_solve(e->LU, e->perm, b, x) ? -1 : 0;
		for (size_t i = 0; !rc && i < nv; i++) {
			gsl_complex z = gsl_vector_complex_get(x, i);

			c[i] = GSL_REAL(z) + I * GSL_IMAG(z);
		}
	}
	gsl_set_error_handler(old);
	if (b)
		gsl_vector_complex_free(b);
	if (x)
		gsl_vector_complex_free(x);
	return rc;
}

double complex fk_eig_row(const fk_eig *e, const double *F, size_t j)
{
	const size_t n = e->n, nv = 2 * n;
	double complex s = 0;

	for (size_t i = 0; i < nv; i++) {
		double fr = F[i] * (i < n ? 1 : e->wsc);

		if (fr != 0) {
			gsl_complex u = gsl_matrix_complex_get(e->U, i, j);

			s += fr * (GSL_REAL(u) + I * GSL_IMAG(u));
		}
	}
	return s;
}

double complex fk_eig_lam(const fk_eig *e, size_t j)
{
	gsl_complex l = gsl_vector_complex_get(e->ev, j);

	return GSL_REAL(l) + I * GSL_IMAG(l);
}

int fk_first_order_modes(const double *M, const double *C, const double *K, size_t n,
			 const double *v0, const double *F, size_t nr, size_t *nl,
			 double complex *lam, double complex *w, const char **why)
{
	const size_t nv = 2 * n;
	double complex *cf = calloc(nv, sizeof *cf);
	double vmax = 0, grow = 0;
	fk_eig e;
	int rc = -1;

	if (!cf) {
		say(why, "out of memory");
		return -1;
	}
	if (fk_eig_of(M, C, K, n, &e, why)) {
		free(cf);
		return -1;
	}
	/* the initial state's coefficients: U c = v0 (scaled) */
	for (size_t i = 0; i < nv; i++)
		vmax = fmax(vmax, fabs(i < n ? v0[i] : v0[i] / e.wsc));
	if (fk_eig_solve(&e, v0, cf)) {
		say(why, "the modes are dependent");
		goto out;
	}
	*nl = 0;
	for (size_t j = 0; j < nv; j++) {
		const double complex l = fk_eig_lam(&e, j);
		const double f = cimag(l) > 0 ? 2 : 1;
		double umax = 0;

		for (size_t i = 0; i < nv; i++)
			umax = fmax(umax, gsl_complex_abs(gsl_matrix_complex_get(e.U, i, j)));
		grow = fmax(grow, cabs(cf[j]) * umax);
		if (cimag(l) < 0)
			continue; /* its conjugate carries it */
		lam[*nl] = l;
		for (size_t r = 0; r < nr; r++)
			w[*nl * nr + r] = f * cf[j] * fk_eig_row(&e, F + r * nv, j);
		(*nl)++;
	}
	if (!(grow <= FK_MODES_GROWTH * vmax)) {
		say(why, "the modes are too near to dependent");
		goto out;
	}
	rc = 0;
out:
	fk_eig_free(&e);
	free(cf);
	return rc;
}

/* M, C, K, the knock v0 and the gauge's row F (2 nq) into the undamped
 * modes' coordinates q = Phi eta (Phi^T M Phi = I, Phi^T K Phi = Omega^2,
 * both from gsl_eigen_gensymmv): M, C, K become Phi^T M Phi (~I), Phi^T C
 * Phi, Phi^T K Phi (~Omega^2), v0's velocities Phi^T M q'(0), F's
 * displacement part F Phi. The damped
 * system's eigenvectors in them are nearly orthogonal (light damping), so
 * its weights lose fewer digits than in the nodal coordinates, whose
 * curvature-weighted gauge reads the mast's top modes: at N = 30 the stress
 * agreed with the undamped closed form to 4e-6 of its rms in the nodal
 * coordinates, to 7e-14 in these (the exponential: 9e-7). 0, or -1. */
int fk_undamped_basis(double *M, double *C, double *K, size_t n, double *v0, double *F, double *G,
		      size_t ng)
{
	gsl_matrix *A = gsl_matrix_alloc(n, n), *B = gsl_matrix_alloc(n, n);
	gsl_matrix *V = gsl_matrix_alloc(n, n), *T = gsl_matrix_alloc(n, n);
	gsl_vector *ev = gsl_vector_alloc(n), *x = gsl_vector_alloc(n), *y = gsl_vector_alloc(n);
	gsl_eigen_gensymmv_workspace *ws = gsl_eigen_gensymmv_alloc(n);
	gsl_matrix_view Mv = gsl_matrix_view_array(M, n, n);
	int rc = -1;

	if (!A || !B || !V || !T || !ev || !x || !y || !ws)
		goto out;
	memcpy(A->data, K, n * n * sizeof *K);
	memcpy(B->data, M, n * n * sizeof *M);
	if (gsl_eigen_gensymmv(A, B, ev, V, ws))
		goto out;
	/* unit modal mass, whatever GSL's normalisation */
	gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, &Mv.matrix, V, 0, T);
	for (size_t j = 0; j < n; j++) {
		gsl_vector_view vj = gsl_matrix_column(V, j), tj = gsl_matrix_column(T, j);
		double mm;

		gsl_blas_ddot(&vj.vector, &tj.vector, &mm);
		gsl_vector_scale(&vj.vector, 1 / sqrt(mm));
	}
	/* v0's velocities: Phi^T M q'(0); F: F Phi */
	memcpy(x->data, v0 + n, n * sizeof *v0);
	gsl_blas_dsymv(CblasUpper, 1, &Mv.matrix, x, 0, y);
	gsl_blas_dgemv(CblasTrans, 1, V, y, 0, x);
	memcpy(v0 + n, x->data, n * sizeof *v0);
	memcpy(y->data, F, n * sizeof *F);
	gsl_blas_dgemv(CblasTrans, 1, V, y, 0, x);
	memcpy(F, x->data, n * sizeof *F);
	for (size_t g = 0; g < ng; g++) { /* displacement rows, as F */
		memcpy(y->data, G + g * n, n * sizeof *G);
		gsl_blas_dgemv(CblasTrans, 1, V, y, 0, x);
		memcpy(G + g * n, x->data, n * sizeof *G);
	}
	memset(v0, 0, n * sizeof *v0); /* the knock moves nothing at t = 0 */
	/* M, C, K: Phi^T X Phi, whole. Phi^T M Phi = I and Phi^T K Phi =
	 * Omega^2 hold only to the solver's rounding, relative to K's top
	 * mode: eps w_max^2 off the diagonal, which, dropped, moved the low
	 * modes' shapes by 1e-8 and the stress by 1e-7 of its rms at random
	 * with tiny changes of k3; kept, the congruence is exact but for the
	 * products' rounding whatever Phi's errors. */
	{
		double *X[3] = { M, C, K };

		for (int m = 0; m < 3; m++) {
			gsl_matrix_view xv = gsl_matrix_view_array(X[m], n, n);

			gsl_blas_dgemm(CblasNoTrans, CblasNoTrans, 1, &xv.matrix, V, 0, T);
			gsl_blas_dgemm(CblasTrans, CblasNoTrans, 1, V, T, 0, &xv.matrix);
			for (size_t i = 0; i < n; i++) /* symmetric, as the solvers read it */
				for (size_t j = 0; j < i; j++)
					X[m][i * n + j] = X[m][j * n + i] =
					    0.5 * (X[m][i * n + j] + X[m][j * n + i]);
		}
	}
	rc = 0;
out:
	if (A)
		gsl_matrix_free(A);
	if (B)
		gsl_matrix_free(B);
	if (V)
		gsl_matrix_free(V);
	if (T)
		gsl_matrix_free(T);
	if (ev)
		gsl_vector_free(ev);
	if (x)
		gsl_vector_free(x);
	if (y)
		gsl_vector_free(y);
	if (ws)
		gsl_eigen_gensymmv_free(ws);
	return rc;
}

size_t fk_samples(double tip_speed, double T, double rate, size_t n, const char **why)
{
	size_t count;

	if (!(isfinite(tip_speed) && T >= 0 && isfinite(T) && rate > 0 && isfinite(rate)) ||
	    T * rate > 1e8 || n < 1) {
		say(why,
		    "the knock needs a finite tip speed, T >= 0, rate > 0 and room for a sample");
		return 0;
	}
	count = (size_t)floor(T * rate + 1e-9) + 1;
	return count > n ? n : count;
}

double fk_gauge_row(const fk_truck *t, size_t nq, double *F, double *scratch)
{
	/* the gauge is linear in q: its row from unit displacements */
	memset(scratch, 0, nq * sizeof *scratch);
	for (size_t i = 0; i < nq; i++) {
		scratch[i] = 1;
		F[i] = fk_gauge(t, 1, scratch, NULL);
		scratch[i] = 0;
	}
	return fk_gauge(t, 1, scratch, NULL); /* the displacements all zero */
}

void fk_knock(const fk_truck *t, int el, size_t nq, double tip_speed, double *v)
{
	const double pd = tip_speed / t->L;

	memset(v, 0, 2 * nq * sizeof *v);
	if (!el)
		v[nq + 2] = pd;
	else
		for (int i = 0; i <= t->N; i++) {
			if (i > 0)
				v[nq + eidx(i, 0)] = node_x(t, i) * pd;
			v[nq + eidx(i, 1)] = pd;
		}
}

/* Samples a mode's exp(lam k dt) is carried by multiplication before it
 * is taken afresh from cexp, so that rounding cannot gather over a long
 * record (at most this many roundings of a product). */
#define FK_MODES_ANCHOR 64

/* The elastic stress of the knock from the complex modes into sigma
 * (count samples at rate); 0, or -1 if the modes were refused (sigma
 * not written, but M, C, K changed). */
static int modal_stress(const fk_truck *t, double *M, double *C, double *K, size_t nq,
			double tip_speed, double rate, size_t count, double *sigma)
{
	const size_t nv = 2 * nq;
	double *v0 = calloc(nv, sizeof *v0), *F = calloc(nv, sizeof *F);
	double complex *lam = calloc(nv, sizeof *lam), *w = calloc(nv, sizeof *w);
	double *mr = calloc(nv, sizeof *mr), *mi = calloc(nv, sizeof *mi);
	double *zr = calloc(nv, sizeof *zr), *zi = calloc(nv, sizeof *zi);
	double *wr = calloc(nv, sizeof *wr), *wi = calloc(nv, sizeof *wi);
	size_t nl = 0;
	double s0;
	int rc = -1;

	if (!v0 || !F || !lam || !w || !mr || !mi || !zr || !zi || !wr || !wi)
		goto out;
	s0 = fk_gauge_row(t, nq, F, v0);
	fk_knock(t, 1, nq, tip_speed, v0);
	if (fk_undamped_basis(M, C, K, nq, v0, F, NULL, 0) ||
	    fk_first_order_modes(M, C, K, nq, v0, F, 1, &nl, lam, w, NULL))
		goto out;
	for (size_t j = 0; j < nl; j++) {
		double complex m = cexp(lam[j] / rate);

		mr[j] = creal(m);
		mi[j] = cimag(m);
		wr[j] = creal(w[j]);
		wi[j] = cimag(w[j]);
	}
	sigma[0] = s0;
	for (size_t k = 1; k < count; k++) {
		double s = 0;

		if (k % FK_MODES_ANCHOR == 1)
			for (size_t j = 0; j < nl; j++) {
				/* a mode long decayed would only make subnormals */
				double complex z = creal(lam[j]) * (double)(k - 1) / rate < -700
						       ? 0
						       : cexp(lam[j] * ((double)(k - 1) / rate));

				zr[j] = creal(z);
				zi[j] = cimag(z);
			}
		for (size_t j = 0; j < nl; j++) {
			double a = zr[j] * mr[j] - zi[j] * mi[j];
			double b = zr[j] * mi[j] + zi[j] * mr[j];

			zr[j] = a;
			zi[j] = b;
			s += wr[j] * a - wi[j] * b;
		}
		sigma[k] = s;
	}
	rc = 0;
out:
	free(v0);
	free(F);
	free(lam);
	free(w);
	free(mr);
	free(mi);
	free(zr);
	free(zi);
	free(wr);
	free(wi);
	return rc;
}

long fk_run(const fk_truck *t, int el, double tip_speed, double T, double rate, double *sigma,
	    fk_frame *frames, size_t n, fk_sample_fn each, void *ctx, const char **why)
{
	size_t nq = fk_dof(t, el), nv = 2 * nq, count;
	double *M = NULL, *C = NULL, *K = NULL;
	gsl_matrix *D = NULL, *Phi = NULL, *vD = NULL;
	gsl_vector *v = NULL, *vn = NULL, *acc = NULL;
	long rc = -1;
	int saved;

	if (!nq)
		return fk_check(t, why);
	count = sigma ? fk_samples(tip_speed, T, rate, n, why) : 0;
	if (!count) {
		if (!sigma)
			say(why, "the knock needs room for a sample");
		return -1;
	}
	M = calloc(nq * nq, sizeof *M);
	C = calloc(nq * nq, sizeof *C);
	K = calloc(nq * nq, sizeof *K);
	D = gsl_matrix_alloc(nv, nv);
	Phi = gsl_matrix_alloc(nv, nv);
	vD = gsl_matrix_alloc(nv, nv);
	v = gsl_vector_calloc(nv);
	vn = gsl_vector_alloc(nv);
	acc = gsl_vector_alloc(nv);
	if (!M || !C || !K || !D || !Phi || !vD || !v || !vn || !acc) {
		say(why, "out of memory");
		goto out;
	}
	if (fk_matrices(t, el, M, C, K, why))
		goto out;
	if (el && !frames && !each) {
		if (!modal_stress(t, M, C, K, nq, tip_speed, rate, count, sigma)) {
			rc = (long)count;
			goto out;
		}
		/* refused: M, C, K were changed to the modes' coordinates */
		if (fk_matrices(t, el, M, C, K, why))
			goto out;
	}
	if (first_order(M, C, K, nq, D)) {
		say(why, "the mass matrix is not positive definite");
		goto out;
	}
	saved = expm_step(D, nq, 1 / rate, Phi, vD);
	if (saved) {
		say(why, "the matrix exponential failed");
		goto out;
	}
	/* The knock: the mast turns about B at tip_speed / L. */
	fk_knock(t, el, nq, tip_speed, v->data);
	for (size_t k = 0; k < count; k++) {
		const double *q = v->data;

		if (!el) {
			/* The rigid gauge needs the accelerations: D v's lower half. */
			gsl_blas_dgemv(CblasNoTrans, 1, D, v, 0, acc);
			sigma[k] = fk_gauge(t, 0, q, acc->data + nq);
		} else
			sigma[k] = fk_gauge(t, 1, q, NULL);
		if (frames) {
			fk_frame *f = &frames[k];

			f->t = k / rate;
			f->z = q[0];
			f->phi = q[1];
			if (!el) {
				f->psi = q[2];
				f->tip = t->L * q[2];
			} else {
				f->psi = q[eidx(fk_node_h4(t), 0)] / t->h4;
				f->tip = q[eidx(t->N, 0)];
			}
		}
		if (each)
			each(ctx, k, v->data, nq);
		if (k + 1 < count) {
			gsl_blas_dgemv(CblasNoTrans, 1, Phi, v, 0, vn);
			gsl_vector_memcpy(v, vn);
		}
	}
	rc = (long)count;
out:
	free(M);
	free(C);
	free(K);
	if (D)
		gsl_matrix_free(D);
	if (Phi)
		gsl_matrix_free(Phi);
	if (vD)
		gsl_matrix_free(vD);
	if (v)
		gsl_vector_free(v);
	if (vn)
		gsl_vector_free(vn);
	if (acc)
		gsl_vector_free(acc);
	return rc;
}

long fk_simulate(const fk_truck *t, int el, double tip_speed, double T, double rate, double *sigma,
		 size_t n)
{
	return fk_run(t, el, tip_speed, T, rate, sigma, NULL, n, NULL, NULL, NULL);
}
