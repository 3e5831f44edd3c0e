/*
 * labs/forklift_truck.c - the real truck behind the forklift bench's record
 * (labs/forklift_truck.h).
 *
 * ideal 0 is stepped, not exponentiated: its forces are nonlinear. The
 * elastic mast makes the full system stiff (its top modes are kHz), so it
 * is reduced first: the linear elastic truck with the hidden values on
 * FKT_N elements gives its undamped modes (gsl_eigen_gensymmv, normalised
 * to unit modal mass), and those below FKT_F_CUT are the basis, q = Phi
 * eta. In it the linear truck is
 *     eta'' + Phi^T C Phi eta' + Omega^2 eta = Phi^T Q(q, q'),
 * Phi^T C Phi full (the tyres' and cylinder's dampers are not
 * proportional), and Q the departures of the real forces from the linear
 * ones, which act at four coordinates only (z, phi, w(h4), w(L)): Galerkin
 * on the four rows of Phi. The knock's velocity goes in as eta'(0) = Phi^T
 * M q'(0); the gauge is linear in q (fk_gauge), so it is a row g^T Phi.
 *
 * The driver is engine/ode.h's with the sample period as its tick: its
 * samples are the record's, and with no Jacobian it steps with its
 * explicit Cash-Karp, which the basis's top mode allows (it is why the
 * basis stops at FKT_F_CUT).
 *
 * The forces, all about the real truck's static position (the gauge is
 * zeroed on the standing truck, so statics do not enter the record):
 *  - tyre i, compression s (front s = -(z + l1 phi), rear -(z - l2 phi)):
 *    k s (1 + H s / u0) + c s', u0 = P / k the static deflection; with
 *    lift-off the total P + that is held at 0 or above;
 *  - cylinder, stretch s = cos(alpha) w(h4) + b phi (forklift_model.c):
 *    k3 (1 - soft) s (1 + hard d s / FKT_CYL_SREF) + c3 s', d = the sign
 *    of its static force in the stretch's sense (the load's moment pushes
 *    it: d = -1), so that it stiffens as its load rises;
 *  - rollers: -F tanh(w(L)' / FKT_FRICTION_V) on w(L), Coulomb's force
 *    made smooth over a tip speed far below the knock's.
 */
#include "forklift_truck.h"

#include <complex.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/noise.h"
#include "../engine/ode.h"

#define FKT_G           9.81  /* m/s^2 */
#define FKT_F_CUT       400.0 /* Hz: the basis's top */
#define FKT_EPS         1e-9  /* the driver's relative tolerance */
#define FKT_TYRE_HARDEN 0.1   /* tyres: tangent +-20 % at one static deflection */
#define FKT_CYL_SOFT    0.02  /* cylinder: 2 % softer than k3 */
#define FKT_CYL_HARDEN  0.05  /* ... and its tangent +-10 % at FKT_CYL_SREF */
#define FKT_CYL_SREF    0.01  /* m */
#define FKT_FRICTION    6.0   /* N: the rollers' Coulomb force */
#define FKT_FRICTION_V  1e-3  /* m/s: the speed over which it turns */
#define FKT_NOISE_MPA   0.5   /* MPa rms */
#define FKT_DRIFT_MPA_S 0.1   /* MPa/s */
#define FKT_CAL         0.97  /* the gauge's calibration */

/* The seed's streams (engine/noise.h): one for each source. */
enum { STREAM_NOISE, STREAM_DRIFT };

/* The four coordinates the forces act at. */
enum { CH_Z, CH_PHI, CH_WH, CH_WL, CH_N };

static void say(const char **why, const char *s)
{
	if (why)
		*why = s;
}

void fkt_effects_none(fkt_effects *fx)
{
	memset(fx, 0, sizeof *fx);
	fx->cal = 1;
}

void fkt_effects_real(fkt_effects *fx, int noise)
{
	fkt_effects_none(fx);
	fx->tyre_harden = FKT_TYRE_HARDEN;
	fx->lift_off = 1;
	fx->cyl_soft = FKT_CYL_SOFT;
	fx->cyl_harden = FKT_CYL_HARDEN;
	fx->friction = FKT_FRICTION;
	if (noise) {
		fx->noise_rms = FKT_NOISE_MPA;
		fx->drift_rate = FKT_DRIFT_MPA_S;
		fx->cal = FKT_CAL;
	}
}

int fkt_static_loads(const fk_truck *t, double P[3], const char **why)
{
	double W, p1;

	if (fk_check(t, why))
		return -1;
	W = (t->m + t->m1 + t->m2) * FKT_G;
	/* moments about the rear tyre's contact, l2 behind C */
	p1 = (t->m * t->l2 + t->m1 * (t->l1 + t->l2) + t->m2 * (t->l1 + t->l6 + t->l2)) * FKT_G /
	     (t->l1 + t->l2);
	if (!(t->l1 + t->l2 > 0) || !(p1 > 0) || !(W - p1 > 0)) {
		say(why, "the truck would tip over: a tyre carries no static load");
		return -1;
	}
	P[0] = p1;
	P[1] = W - p1;
	P[2] = t->m2 * FKT_G * t->l6 / (t->h4 * cos(t->alpha));
	return 0;
}

/* The reduced truck. */
typedef struct red {
	size_t r;    /* modes */
	double *om2; /* r: Omega^2 */
	double *Cr;  /* r x r */
	double *R;   /* CH_N x r: rows z, phi, w(h4), w(L) of Phi */
	double *g;   /* r: the gauge's row, MPa */
	/* the modes left out, quasi-static: K^-1 - Phi Omega^-2 Phi^T from
	 * the four coordinates' forces to their positions and the gauge */
	double Fres[(CH_N + 1) * CH_N];
	double l1, l2, ca, b;
	double k[3], c[3]; /* tyres, cylinder */
	double P[3];       /* static loads */
	double dir;        /* the cylinder's static force's sign in s */
	/* the linear truck's exact response, from its complex modes: channel
	 * c's position (c) and rate (CH_N + c) and the gauge (2 CH_N) are
	 * Re sum_j w[j][.] exp(lam[j] t), over the nl modes with Im >= 0 (a
	 * pair's other half is the conjugate: weights doubled) */
	size_t nl;
	double complex *lam, (*w)[2 * CH_N + 1];
	fkt_effects fx;
	long lifted[2];
	double fmin[2];
} red;

/* Departures of the real forces from the linear ones, as generalised
 * forces on the four coordinates; x, v the coordinates and their rates.
 * The tyres' total forces go to tot (may be NULL). */
static void departures(const red *m, const double x[CH_N], const double v[CH_N], double Q[CH_N],
		       double tot[2])
{
	const double arm[2] = { m->l1, -m->l2 };

	memset(Q, 0, CH_N * sizeof *Q);
	for (int i = 0; i < 2; i++) {
		double s = -(x[CH_Z] + arm[i] * x[CH_PHI]), sd = -(v[CH_Z] + arm[i] * v[CH_PHI]);
		double u0 = m->P[i] / m->k[i];
		double lin = m->k[i] * s + m->c[i] * sd;
		double real = m->k[i] * s * (1 + m->fx.tyre_harden * s / u0) + m->c[i] * sd;

		if (m->fx.lift_off && m->P[i] + real < 0)
			real = -m->P[i];
		if (tot)
			tot[i] = m->P[i] + real;
		/* a compression force F pushes the body up at the tyre */
		Q[CH_Z] += real - lin;
		Q[CH_PHI] += (real - lin) * arm[i];
	}
	{
		double s = m->ca * x[CH_WH] + m->b * x[CH_PHI];
		double kc = m->k[2] * (1 - m->fx.cyl_soft);
		double dev =
		    kc * s * (1 + m->fx.cyl_harden * m->dir * s / FKT_CYL_SREF) - m->k[2] * s;

		Q[CH_WH] -= dev * m->ca;
		Q[CH_PHI] -= dev * m->b;
	}
	if (m->fx.friction > 0)
		Q[CH_WL] -= m->fx.friction * tanh(v[CH_WL] / FKT_FRICTION_V);
}

/* The departures at x, v, with the left-out modes' quasi-static answer to
 * them added to x once (their feedback is second order in the effects);
 * x is updated. */
static void forces(const red *m, double x[CH_N], const double v[CH_N], double Q[CH_N],
		   double tot[2])
{
	departures(m, x, v, Q, NULL);
	for (int c = 0; c < CH_N; c++)
		for (int d = 0; d < CH_N; d++)
			x[c] += m->Fres[c * CH_N + d] * Q[d];
	departures(m, x, v, Q, tot);
}

static void physical(const red *m, const double *e, double out[CH_N])
{
	for (int c = 0; c < CH_N; c++) {
		double s = 0;

		for (size_t j = 0; j < m->r; j++)
			s += m->R[c * m->r + j] * e[j];
		out[c] = s;
	}
}

/* The linear truck's exact response at t into out (the channels'
 * positions, their rates, the gauge). Modes decayed below e^-40 of their
 * start are left out: the beam's top modes are gone within microseconds. */
static void linear_at(const red *m, double t, double out[2 * CH_N + 1])
{
	memset(out, 0, (2 * CH_N + 1) * sizeof *out);
	for (size_t j = 0; j < m->nl; j++) {
		double complex e;

		if (creal(m->lam[j]) * t < -40)
			continue;
		e = cexp(m->lam[j] * t);
		for (int c = 0; c < 2 * CH_N + 1; c++)
			out[c] += creal(m->w[j][c] * e);
	}
}

static int rhs(double t, const double y[], double dy[], void *p)
{
	const red *m = p;
	const size_t r = m->r;
	double x[CH_N], v[CH_N], Q[CH_N], lin[2 * CH_N + 1];

	physical(m, y, x);
	physical(m, y + r, v);
	linear_at(m, t, lin);
	for (int c = 0; c < CH_N; c++) {
		x[c] += lin[c];
		v[c] += lin[CH_N + c];
	}
	forces(m, x, v, Q, NULL);
	for (size_t i = 0; i < r; i++) {
		double a = -m->om2[i] * y[i];

		for (size_t j = 0; j < r; j++)
			a -= m->Cr[i * r + j] * y[r + j];
		for (int c = 0; c < CH_N; c++)
			a += m->R[c * r + i] * Q[c];
		dy[i] = y[r + i];
		dy[r + i] = a;
	}
	return 0;
}

/* The record under way. */
typedef struct rec {
	red *m;
	double *sigma;
	size_t count;
	double rate, cal, drift;
	gsl_rng *noise;
} rec;

static void sample(void *ctx, long k, const double *y)
{
	rec *s = ctx;
	red *m = s->m;
	double x[CH_N], v[CH_N], Q[CH_N], tot[2], lin[2 * CH_N + 1], g;

	if (k < 0 || (size_t)k >= s->count)
		return;
	linear_at(m, (double)k / s->rate, lin);
	g = lin[2 * CH_N];
	for (size_t j = 0; j < m->r; j++)
		g += m->g[j] * y[j];
	physical(m, y, x);
	physical(m, y + m->r, v);
	for (int c = 0; c < CH_N; c++) {
		x[c] += lin[c];
		v[c] += lin[CH_N + c];
	}
	forces(m, x, v, Q, tot);
	for (int d = 0; d < CH_N; d++)
		g += m->Fres[CH_N * CH_N + d] * Q[d];
	for (int i = 0; i < 2; i++) {
		if (tot[i] <= 0)
			m->lifted[i]++;
		m->fmin[i] = fmin(m->fmin[i], tot[i]);
	}
	g = s->cal * g + s->drift * ((double)k / s->rate);
	if (s->noise)
		g += noise_gauss(s->noise, m->fx.noise_rms);
	s->sigma[k] = g;
}

/* The linear truck's complex modes (fk_first_order_modes) and the knock's
 * weights on the rows rows[0..CH_N) (positions and rates) and the gauge gq. */
static int linear_modes(const double *M, const double *C, const double *K, const double *gq,
			const double *v0, size_t n, const size_t rows[CH_N], red *m)
{
	const size_t nv = 2 * n, nr = 2 * CH_N + 1;
	double *F = calloc(nr * nv, sizeof *F), *v = calloc(nv, sizeof *v);
	int rc = -1;

	m->lam = calloc(nv, sizeof *m->lam);
	m->w = calloc(nv, sizeof *m->w);
	if (!F || !v || !m->lam || !m->w)
		goto out;
	for (int c = 0; c < CH_N; c++) {
		F[c * nv + rows[c]] = 1;
		F[(CH_N + c) * nv + n + rows[c]] = 1;
	}
	memcpy(F + 2 * CH_N * nv, gq, n * sizeof *gq);
	memcpy(v + n, v0, n * sizeof *v0);
	rc = fk_first_order_modes(M, C, K, n, v, F, nr, &m->nl, m->lam, &m->w[0][0], NULL);
out:
	free(F);
	free(v);
	return rc;
}

/* The basis: modes of (K, M) below FKT_F_CUT, unit modal mass, into m; the
 * knock's modal velocities into ed (r of them, allocated). */
static int reduce(const fk_truck *t, double tip_speed, red *m, double **ed)
{
	const size_t n = fk_dof(t, 1);
	const int nh = fk_node_h4(t);
	/* indices as forklift_model.c numbers them: w_i at 2 i + 1 */
	const size_t iwh = 2 * (size_t)nh + 1, iwl = 2 * (size_t)t->N + 1;
	double *M = calloc(n * n, sizeof *M), *C = calloc(n * n, sizeof *C);
	double *K = calloc(n * n, sizeof *K), *q = calloc(n, sizeof *q);
	double *gq = calloc(n, sizeof *gq), *v0 = calloc(n, sizeof *v0);
	gsl_matrix *A = gsl_matrix_alloc(n, n), *B = gsl_matrix_alloc(n, n);
	gsl_matrix *V = gsl_matrix_alloc(n, n);
	gsl_vector *ev = gsl_vector_alloc(n);
	gsl_eigen_gensymmv_workspace *ws = gsl_eigen_gensymmv_alloc(n);
	int rc = -1;

	*ed = NULL;
	if (!M || !C || !K || !q || !gq || !v0 || !A || !B || !V || !ev || !ws)
		goto out;
	if (fk_matrices(t, 1, M, C, K, NULL))
		goto out;
	for (size_t i = 0; i < n; i++) {
		q[i] = 1;
		gq[i] = fk_gauge(t, 1, q, NULL);
		q[i] = 0;
	}
	memcpy(A->data, K, n * n * sizeof *K);
	memcpy(B->data, M, n * n * sizeof *M);
	if (gsl_eigen_gensymmv(A, B, ev, V, ws))
		goto out;
	gsl_eigen_gensymmv_sort(ev, V, GSL_EIGEN_SORT_VAL_ASC);
	m->r = 0;
	while (m->r < n && gsl_vector_get(ev, m->r) < pow(2 * M_PI * FKT_F_CUT, 2))
		m->r++;
	if (m->r == 0)
		goto out;
	{
		const size_t r = m->r;
		double *Phi = calloc(n * r, sizeof *Phi);

		m->om2 = calloc(r, sizeof *m->om2);
		m->Cr = calloc(r * r, sizeof *m->Cr);
		m->R = calloc(CH_N * r, sizeof *m->R);
		m->g = calloc(r, sizeof *m->g);
		*ed = calloc(r, sizeof **ed);
		if (!Phi || !m->om2 || !m->Cr || !m->R || !m->g || !*ed) {
			free(Phi);
			goto out;
		}
		/* the knock's velocities, as fk_run sets them */
		for (int i = 0; i <= t->N; i++) {
			double xi = i <= nh ? t->h4 * i / nh
					    : t->h4 + (t->L - t->h4) * (i - nh) / (t->N - nh);

			if (i > 0)
				v0[2 * i + 1] = xi * tip_speed / t->L;
			v0[i ? 2 * i + 2 : 2] = tip_speed / t->L;
		}
		for (size_t j = 0; j < r; j++) {
			double mm = 0;

			/* unit modal mass, whatever GSL's normalisation */
			for (size_t a = 0; a < n; a++)
				for (size_t b = 0; b < n; b++)
					mm += gsl_matrix_get(V, a, j) * M[a * n + b] *
					      gsl_matrix_get(V, b, j);
			for (size_t a = 0; a < n; a++)
				Phi[a * r + j] = gsl_matrix_get(V, a, j) / sqrt(mm);
			m->om2[j] = gsl_vector_get(ev, j);
		}
		for (size_t i = 0; i < r; i++) {
			for (size_t j = 0; j < r; j++) {
				double s = 0;

				for (size_t a = 0; a < n; a++)
					for (size_t b = 0; b < n; b++)
						s += Phi[a * r + i] * C[a * n + b] * Phi[b * r + j];
				m->Cr[i * r + j] = s;
			}
			{
				double s = 0, gs = 0;

				for (size_t a = 0; a < n; a++) {
					double Mv = 0;

					for (size_t b = 0; b < n; b++)
						Mv += M[a * n + b] * v0[b];
					s += Phi[a * r + i] * Mv;
					gs += gq[a] * Phi[a * r + i];
				}
				(*ed)[i] = s;
				m->g[i] = gs;
			}
			m->R[CH_Z * r + i] = Phi[0 * r + i];
			m->R[CH_PHI * r + i] = Phi[1 * r + i];
			m->R[CH_WH * r + i] = Phi[iwh * r + i];
			m->R[CH_WL * r + i] = Phi[iwl * r + i];
		}
		{
			const size_t rows[CH_N] = { 0, 1, iwh, iwl };
			gsl_matrix *Ki = gsl_matrix_alloc(n, n);

			if (!Ki) {
				free(Phi);
				goto out;
			}
			memcpy(Ki->data, K, n * n * sizeof *K);
			if (gsl_linalg_cholesky_decomp1(Ki) || gsl_linalg_cholesky_invert(Ki)) {
				gsl_matrix_free(Ki);
				free(Phi);
				goto out;
			}
			for (int d = 0; d < CH_N; d++) {
				for (int c = 0; c <= CH_N; c++) {
					double f = 0;

					if (c < CH_N)
						f = gsl_matrix_get(Ki, rows[c], rows[d]);
					else
						for (size_t a = 0; a < n; a++)
							f += gq[a] * gsl_matrix_get(Ki, a, rows[d]);
					for (size_t j = 0; j < r; j++)
						f -= (c < CH_N ? Phi[rows[c] * r + j] : m->g[j]) *
						     Phi[rows[d] * r + j] / m->om2[j];
					m->Fres[c * CH_N + d] = f;
				}
			}
			gsl_matrix_free(Ki);
		}
		free(Phi);
	}
	{
		const size_t rows[CH_N] = { 0, 1, iwh, iwl };

		if (linear_modes(M, C, K, gq, v0, n, rows, m))
			goto out;
	}
	rc = 0;
out:
	free(M);
	free(C);
	free(K);
	free(q);
	free(gq);
	free(v0);
	if (A)
		gsl_matrix_free(A);
	if (B)
		gsl_matrix_free(B);
	if (V)
		gsl_matrix_free(V);
	if (ev)
		gsl_vector_free(ev);
	if (ws)
		gsl_eigen_gensymmv_free(ws);
	return rc;
}

static void red_free(red *m)
{
	free(m->om2);
	free(m->Cr);
	free(m->R);
	free(m->g);
	free(m->lam);
	free(m->w);
}

/* The checks every record makes; the truck with the hidden values into t. */
static int arguments(const fk_truck *bench, const fkt_hidden *h, double tip_speed, double T,
		     double rate, const double *sigma, size_t n, fk_truck *t, const char **why)
{
	if (!bench || !h) {
		say(why, "no truck");
		return -1;
	}
	{
		const double six[6] = { h->k1, h->k2, h->k3, h->c1, h->c2, h->c3 };

		for (int i = 0; i < 6; i++)
			if (!(six[i] > 0) || !isfinite(six[i])) {
				say(why, "the truck's six values must be positive");
				return -1;
			}
	}
	if (!(T > 0 && T <= FKT_T_MAX)) {
		say(why, "the record's length T must be above 0 and at most 60 s");
		return -1;
	}
	if (!(rate >= FKT_RATE_MIN && rate <= FKT_RATE_MAX)) {
		say(why, "the sampling rate must be 50 Hz to 10 kHz");
		return -1;
	}
	if (!(fabs(tip_speed) <= FKT_TIP_MAX)) {
		say(why, "the knock's tip speed must be at most 10 m/s");
		return -1;
	}
	if (!sigma || n < 1) {
		say(why, "no room for the record");
		return -1;
	}
	*t = *bench;
	t->k1 = h->k1;
	t->k2 = h->k2;
	t->k3 = h->k3;
	t->c1 = h->c1;
	t->c2 = h->c2;
	t->c3 = h->c3;
	return fk_check(t, why);
}

long fkt_record_with(const fk_truck *bench, const fkt_hidden *h, const fkt_effects *fx,
		     double tip_speed, double T, double rate, unsigned long seed, double *sigma,
		     size_t n, fkt_info *info, const char **why)
{
	fk_truck t;
	red m;
	double *ed = NULL, *y = NULL, *scale = NULL;
	eng_ode *o = NULL;
	rec s = { 0 };
	long rc = -1;
	size_t count;

	if (arguments(bench, h, tip_speed, T, rate, sigma, n, &t, why))
		return -1;
	if (!fx || !(fx->tyre_harden >= 0 && fx->tyre_harden < 0.5) ||
	    !(fx->cyl_soft >= 0 && fx->cyl_soft < 0.5) ||
	    !(fx->cyl_harden >= 0 && fx->cyl_harden < 0.5) || !(fx->friction >= 0) ||
	    !(fx->noise_rms >= 0) || !(fx->drift_rate >= 0) || !(fx->cal > 0) ||
	    !isfinite(fx->friction + fx->noise_rms + fx->drift_rate + fx->cal)) {
		say(why, "the effects' sizes must be finite, the nonlinear ones 0 to 0.5");
		return -1;
	}
	t.N = FKT_N;
	memset(&m, 0, sizeof m);
	if (fkt_static_loads(&t, m.P, why))
		return -1;
	count = (size_t)floor(T * rate + 1e-9) + 1;
	if (count > n)
		count = n;
	m.fx = *fx;
	m.l1 = t.l1;
	m.l2 = t.l2;
	m.ca = cos(t.alpha);
	/* the cylinder's pitch lever, as forklift_model.c has it */
	m.b = (0.5 * (t.l3 - t.l1) * t.h4 * sin(t.alpha) + t.h3 * t.h4 * cos(t.alpha)) /
	      (t.h4 * cos(t.alpha));
	m.k[0] = t.k1;
	m.k[1] = t.k2;
	m.k[2] = t.k3;
	m.c[0] = t.c1;
	m.c[1] = t.c2;
	m.c[2] = t.c3;
	/* The load's moment m2 g l6 tips the mast forward (w < 0 at h4, the
	 * coordinates being forklift_model.c's: theta > 0 raises the load);
	 * the cylinder holds it with a force of sign -1 in its stretch. */
	m.dir = -1;
	m.fmin[0] = m.fmin[1] = INFINITY;
	if (reduce(&t, tip_speed, &m, &ed)) {
		say(why, "the truck's modes could not be found");
		goto out;
	}
	{
		const size_t r = m.r;
		double vmax = 0;
		eng_system sys = { 0 };

		y = calloc(2 * r, sizeof *y);
		scale = calloc(2 * r, sizeof *scale);
		if (!y || !scale) {
			say(why, "out of memory");
			goto out;
		}
		for (size_t j = 0; j < r; j++) {
			vmax = fmax(vmax, fabs(ed[j]));
		}
		if (vmax == 0)
			vmax = 1e-3; /* no knock: the record is the gauge's alone */
		/* Each mode's size: its knock's amplitude, and a share of the
		 * largest, which the nonlinear forces pass between modes. */
		for (size_t j = 0; j < r; j++) {
			double w = sqrt(m.om2[j]);
			double v = fabs(ed[j]) + 1e-3 * vmax;

			scale[j] = v / w;
			scale[r + j] = v;
		}
		sys.dim = 2 * r;
		sys.rhs = rhs;
		sys.params = &m;
		sys.scale = scale;
		o = eng_ode_new(&sys, 1 / rate, 1 / rate);
		if (!o) {
			say(why, "the integrator could not start");
			goto out;
		}
		eng_ode_set_tolerance(o, FKT_EPS);
		s.m = &m;
		s.sigma = sigma;
		s.count = count;
		s.rate = rate;
		s.cal = fx->cal;
		if (fx->noise_rms > 0)
			s.noise = noise_new(seed, STREAM_NOISE);
		if (fx->drift_rate > 0) {
			gsl_rng *d = noise_new(seed, STREAM_DRIFT);

			s.drift = (noise_u01(d) < 0.5 ? -1 : 1) * fx->drift_rate;
			noise_free(d);
		}
		if (eng_ode_set(o, 0, y)) {
			say(why, "the integrator could not start");
			goto out;
		}
		/* Tick 0 is the state set; the driver gives the others. The
		 * record is written only when it is whole. */
		{
			double *tmp = calloc(count, sizeof *tmp);
			char *cause = NULL;

			if (!tmp) {
				say(why, "out of memory");
				goto out;
			}
			s.sigma = tmp;
			sample(&s, 0, y);
			if (count > 1 && eng_ode_advance(o, (long)count - 1, sample, &s, &cause)) {
				free(cause);
				free(tmp);
				say(why, "the real truck's integration diverged");
				goto out;
			}
			memcpy(sigma, tmp, count * sizeof *sigma);
			free(tmp);
		}
		if (info) {
			info->modes = (int)r;
			info->f_top_hz = sqrt(m.om2[r - 1]) / (2 * M_PI);
			info->steps = eng_ode_steps(o);
			info->rejected = eng_ode_rejected(o);
			info->lifted[0] = m.lifted[0];
			info->lifted[1] = m.lifted[1];
			info->min_tyre_force[0] = m.fmin[0];
			info->min_tyre_force[1] = m.fmin[1];
			info->drift_sign = s.drift > 0 ? 1 : s.drift < 0 ? -1 : 0;
		}
		rc = (long)count;
	}
out:
	if (s.noise)
		noise_free(s.noise);
	if (o)
		eng_ode_free(o);
	free(y);
	free(scale);
	free(ed);
	red_free(&m);
	return rc;
}

long fkt_record(const fk_truck *bench, const fkt_hidden *h, int elastic, double tip_speed, double T,
		double rate, unsigned long seed, int ideal, int noise, double *sigma, size_t n,
		const char **why)
{
	fk_truck t;

	if (ideal) {
		long got;

		if (arguments(bench, h, tip_speed, T, rate, sigma, n, &t, why))
			return -1;
		got = fk_run(&t, elastic, tip_speed, T, rate, sigma, NULL, n, NULL, NULL, why);
		return got;
	}
	{
		fkt_effects fx;

		fkt_effects_real(&fx, noise);
		return fkt_record_with(bench, h, &fx, tip_speed, T, rate, seed, sigma, n, NULL,
				       why);
	}
}
