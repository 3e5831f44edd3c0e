/*
 * labs/modal_model.c - the modal bench's structure (labs/modal.md, "Model").
 *
 *   M x'' + C x' + K x + f_NL(x) = F(t)
 *
 * M diagonal (lumped masses); K from the chain's springs, the supports or
 * the ground springs of the case; C = beta K_struct plus the supports'
 * dashpots, beta set so that the structure's own damping gives zeta at the
 * first flexible mode (the harmonic case: alpha M + beta K, zeta at both
 * modes); f_NL the cubic spring knl d^3. F is the three
 * shakers' forces, each a sine and/or a sampled record, functions of the
 * session time only: the driver (engine/ode.h) steps on a grid that
 * restarts only where a command changes something, so results do not
 * depend on how advance is chopped.
 */
#include "modal.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/ode.h"

/* The displacement a step's error is held to eps_rel of (m): a micrometre,
 * a thousandth of the low-level test's smallest response. */
#define MODAL_X_SCALE 1e-6
/* Steps per period of the highest linear mode, at most (the cubic stiffens
 * it; the error control shortens the step past that). */
#define MODAL_STEPS_PER_PERIOD 16.0
/* A sine's period over this, at most, is the longest step. */
#define MODAL_STEPS_PER_DRIVE 32.0
/* Of the largest |component|: a component this close to it ties. */
#define MODAL_TIE 1e-9

#define NSTATE (2 * MODAL_MAXDOF)

typedef struct shaker {
	double hz, amp, phase;
	double *rec; /* nrec forces at rate, from tick t0 */
	size_t nrec;
	double rate;
	long t0;
} shaker;

struct modal_model {
	double p[MODAL_NPARAMS]; /* the labels: what params and get show */
	/* a class's rig (modal_vary): each factor multiplies the value of its
	 * label the structure is built from, through every set */
	double rig[MODAL_NVARY];
	modal_struct s;
	modal_modes md;
	shaker sh[MODAL_NSHAKERS];
	double scale[NSTATE];
	eng_system sys;
	eng_ode *ode;
	double y[NSTATE]; /* at the last tick */
	modal_signals sig;
	modal_tick_fn *hook;
	void *hook_ctx;
};

static const char *const state_names[] = { "x1_m", "x2_m", "x3_m", "v1_m/s", "v2_m/s", "v3_m/s" };

/* ---- The structure ---- */

/* A spring k between dofs a and b (b -1: ground) into K. */
static void spring(double K[MODAL_MAXDOF][MODAL_MAXDOF], int a, int b, double k)
{
	K[a][a] += k;
	if (b >= 0) {
		K[b][b] += k;
		K[a][b] -= k;
		K[b][a] -= k;
	}
}

/* Eigen-solution of (K, M) in order of frequency, columns scaled so that
 * the largest |component| is +1. */
static int eigen(int n, const double K[MODAL_MAXDOF][MODAL_MAXDOF],
		 const double M[MODAL_MAXDOF][MODAL_MAXDOF], double omega[MODAL_MAXDOF],
		 double phi[MODAL_MAXDOF][MODAL_MAXDOF], char **cause)
{
	gsl_matrix *a = gsl_matrix_alloc(n, n), *b = gsl_matrix_alloc(n, n);
	gsl_matrix *v = gsl_matrix_alloc(n, n);
	gsl_vector *e = gsl_vector_alloc(n);
	gsl_eigen_gensymmv_workspace *w = gsl_eigen_gensymmv_alloc(n);
	int rc = -1;

	if (!a || !b || !v || !e || !w) {
		*cause = xstrdup("the modes: out of memory");
		goto out;
	}
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++) {
			gsl_matrix_set(a, i, j, K[i][j]);
			gsl_matrix_set(b, i, j, M[i][j]);
		}
	if (gsl_eigen_gensymmv(a, b, e, v, w) != GSL_SUCCESS) {
		*cause = xstrdup("the modes: the eigen-solution of K and M failed");
		goto out;
	}
	gsl_eigen_gensymmv_sort(e, v, GSL_EIGEN_SORT_VAL_ASC);
	for (int r = 0; r < n; r++) {
		double lam = gsl_vector_get(e, r), big = 0, piv = 0;

		/* a free-free chain's rigid mode comes out a rounding either
		 * side of 0 */
		omega[r] = lam > 0 ? sqrt(lam) : 0;
		for (int i = 0; i < n; i++)
			big = fmax(big, fabs(gsl_matrix_get(v, i, r)));
		for (int i = 0; i < n; i++)
			if (fabs(gsl_matrix_get(v, i, r)) >= big * (1 - MODAL_TIE)) {
				piv = gsl_matrix_get(v, i, r);
				break;
			}
		for (int i = 0; i < MODAL_MAXDOF; i++)
			phi[i][r] = i < n ? gsl_matrix_get(v, i, r) / piv : 0;
	}
	rc = 0;
out:
	gsl_eigen_gensymmv_free(w);
	gsl_vector_free(e);
	gsl_matrix_free(v);
	gsl_matrix_free(b);
	gsl_matrix_free(a);
	return rc;
}

/* x^T A y over the first n */
static double quad(int n, const double A[MODAL_MAXDOF][MODAL_MAXDOF],
		   const double phi[MODAL_MAXDOF][MODAL_MAXDOF], int r, int s)
{
	double q = 0;

	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			q += phi[i][r] * A[i][j] * phi[j][s];
	return q;
}

int modal_struct_build(const double *p, modal_struct *s, char **cause)
{
	double ks[MODAL_MAXDOF][MODAL_MAXDOF] = { { 0 } }; /* the structure's own springs */
	double omega[MODAL_MAXDOF], phi[MODAL_MAXDOF][MODAL_MAXDOF];
	int kase = (int)p[MODAL_CASE], f;

	memset(s, 0, sizeof *s);
	s->kase = kase;
	s->knl = p[MODAL_KNL];
	for (int i = 0; i < MODAL_MAXDOF; i++)
		s->csh[i] = p[MODAL_IDEAL] == 0 ? MODAL_SHAKER_C : 0;
	if (kase == MODAL_HARMONIC) {
		s->n = 2;
		s->M[0][0] = p[MODAL_M1];
		s->M[1][1] = p[MODAL_M2];
		spring(ks, 0, -1, p[MODAL_K1]);
		spring(ks, 0, 1, p[MODAL_K2] * (1 + p[MODAL_DETUNE]));
		s->nl_a = 0;
		s->nl_b = -1;
	} else {
		s->n = 3;
		s->M[0][0] = p[MODAL_M1];
		s->M[1][1] = p[MODAL_M2];
		s->M[2][2] = p[MODAL_M3];
		spring(ks, 0, 1, p[MODAL_K12]);
		spring(ks, 1, 2, p[MODAL_K23]);
		/* grounded: the chain held at both ends by springs of its own
		 * stiffness, a fixed-fixed chain whose three modes are flexible
		 * (labs/modal.md, "Decisions") */
		if (kase == MODAL_GROUNDED) {
			spring(ks, 0, -1, p[MODAL_K12]);
			spring(ks, 2, -1, p[MODAL_K23]);
		}
		s->nl_a = 1;
		s->nl_b = 2;
	}
	memcpy(s->K, ks, sizeof ks);
	if (kase == MODAL_SUPPORTED) {
		spring(s->K, 0, -1, p[MODAL_KS]);
		spring(s->K, 2, -1, p[MODAL_KS]);
	}
	s->rigid = kase == MODAL_FREEFREE || kase == MODAL_SUPPORTED;
	if (eigen(s->n, s->K, s->M, omega, phi, cause))
		return -1;
	/* beta: the structure's own damping, beta phi^T K_struct phi, is 2
	 * zeta omega m at the first flexible mode (exactly zeta there, and
	 * C exactly proportional, where there are no supports) */
	f = s->rigid ? 1 : 0;
	s->beta =
	    2 * p[MODAL_ZETA] * omega[f] * quad(s->n, s->M, phi, f, f) / quad(s->n, ks, phi, f, f);
	for (int i = 0; i < s->n; i++)
		for (int j = 0; j < s->n; j++)
			s->C[i][j] = s->beta * ks[i][j];
	if (kase == MODAL_SUPPORTED) {
		s->C[0][0] += p[MODAL_CS];
		s->C[2][2] += p[MODAL_CS];
	}
	/* harmonic: Rayleigh damping alpha M + beta K, zeta at both modes
	 * (zeta_r = alpha / (2 omega_r) + beta omega_r / 2), as the seed's
	 * modal-space simulation gives each mode its own ratio; beta K alone
	 * gives mode 2 three times zeta, which flattens the 3:1 internal
	 * resonance the case is for (labs/modal.md, "Decisions") */
	if (kase == MODAL_HARMONIC) {
		double alpha = 2 * p[MODAL_ZETA] * omega[0] * omega[1] / (omega[0] + omega[1]);

		s->beta = 2 * p[MODAL_ZETA] / (omega[0] + omega[1]);
		for (int i = 0; i < s->n; i++)
			for (int j = 0; j < s->n; j++)
				s->C[i][j] = s->beta * ks[i][j] + (i == j ? alpha * s->M[i][i] : 0);
	}
	/* cubic modal: the spring's direct projection on each mode, A_r =
	 * knl delta_r^4 with delta_r its stretch in mode r; the cross terms
	 * that the physical spring also has are what this option leaves out */
	s->cubic = (int)p[MODAL_CUBIC];
	for (int r = 0; r < s->n; r++) {
		double dr = phi[s->nl_a][r] - (s->nl_b >= 0 ? phi[s->nl_b][r] : 0);

		for (int i = 0; i < s->n; i++)
			s->nphi[i][r] = phi[i][r];
		s->nm[r] = quad(s->n, s->M, phi, r, r);
		s->nA[r] = s->knl * dr * dr * dr * dr;
	}
	return 0;
}

int modal_modes_solve(const modal_struct *s, modal_modes *md, char **cause)
{
	memset(md, 0, sizeof *md);
	md->n = s->n;
	if (eigen(s->n, s->K, s->M, md->omega, md->phi, cause))
		return -1;
	for (int r = 0; r < s->n; r++) {
		md->freq_hz[r] = md->omega[r] / (2 * M_PI);
		md->m[r] = quad(s->n, s->M, md->phi, r, r);
		md->k[r] = md->omega[r] * md->omega[r] * md->m[r];
		md->c[r] = quad(s->n, s->C, md->phi, r, r);
		md->zeta[r] = md->omega[r] > 0 ? md->c[r] / (2 * md->m[r] * md->omega[r]) : 0;
	}
	for (int r = 0; r < s->n; r++)
		for (int q = r + 1; q < s->n; q++) {
			double d = sqrt(fabs(md->c[r] * md->c[q]));

			if (d > 0)
				md->cpl = fmax(md->cpl, fabs(quad(s->n, s->C, md->phi, r, q)) / d);
		}
	return 0;
}

/* ---- The integration ---- */

static double shaker_force(const shaker *h, double t)
{
	double f = 0;

	if (h->hz > 0 && h->amp != 0)
		f += h->amp * sin(2 * M_PI * h->hz * t + h->phase);
	if (h->nrec > 0) {
		double u = (t - (double)h->t0 * LAB_DT) * h->rate;

		if (u >= 0 && u <= (double)(h->nrec - 1)) {
			size_t k = (size_t)u;
			double fr = u - (double)k;

			f +=
			    k + 1 < h->nrec ? h->rec[k] * (1 - fr) + h->rec[k + 1] * fr : h->rec[k];
		}
	}
	return f;
}

/* The cubic spring's stretch and force knl d^3. */
static double stretch(const modal_struct *s, const double x[])
{
	return x[s->nl_a] - (s->nl_b >= 0 ? x[s->nl_b] : 0);
}

/* The modal coordinates of x: p_r = phi_r^T M x / m_r (M diagonal). */
static void modal_coords(const modal_struct *s, const double x[], double p[])
{
	for (int r = 0; r < s->n; r++) {
		double q = 0;

		for (int i = 0; i < s->n; i++)
			q += s->nphi[i][r] * s->M[i][i] * x[i];
		p[r] = q / s->nm[r];
	}
}

/* The cubic's force on each mass. The spring: knl d^3 on its two ends.
 * Written in modal coordinates: the physical force g whose modal force
 * Phi^T g is A_r p_r^3 on each mode alone, g = Phi^-T (A p^3) = M Phi
 * [m]^-1 (A p^3) (Phi^T M Phi = [m]). */
static void cubic_force(const modal_struct *s, const double x[], double g[MODAL_MAXDOF])
{
	memset(g, 0, MODAL_MAXDOF * sizeof *g);
	if (s->cubic == MODAL_CUBIC_MODAL) {
		double p[MODAL_MAXDOF];

		modal_coords(s, x, p);
		for (int r = 0; r < s->n; r++) {
			double q = s->nA[r] * p[r] * p[r] * p[r] / s->nm[r];

			for (int i = 0; i < s->n; i++)
				g[i] += s->M[i][i] * s->nphi[i][r] * q;
		}
	} else {
		double d = stretch(s, x), fn = s->knl * d * d * d;

		g[s->nl_a] += fn;
		if (s->nl_b >= 0)
			g[s->nl_b] -= fn;
	}
}

/* Accelerations from the state and the forces F. */
static void accel(const modal_struct *s, const double y[], const double F[], double a[])
{
	const double *x = y, *v = y + MODAL_MAXDOF;
	double g[MODAL_MAXDOF];

	cubic_force(s, x, g);
	for (int i = 0; i < MODAL_MAXDOF; i++) {
		double r = 0;

		if (i >= s->n) {
			a[i] = 0;
			continue;
		}
		r = F[i] - g[i] - s->csh[i] * v[i];
		for (int j = 0; j < s->n; j++)
			r -= s->K[i][j] * x[j] + s->C[i][j] * v[j];
		a[i] = r / s->M[i][i];
	}
}

static void forces(const modal_model *m, double t, double F[MODAL_MAXDOF])
{
	for (int i = 0; i < MODAL_MAXDOF; i++)
		F[i] = i < m->s.n ? shaker_force(&m->sh[i], t) : 0;
}

static int modal_rhs(double t, const double y[], double dydt[], void *params)
{
	const modal_model *m = params;
	double F[MODAL_MAXDOF];

	forces(m, t, F);
	memcpy(dydt, y + MODAL_MAXDOF, MODAL_MAXDOF * sizeof *dydt);
	accel(&m->s, y, F, dydt + MODAL_MAXDOF);
	return GSL_SUCCESS;
}

/* The longest step: a sixteenth of the highest mode's period, a 32nd of
 * each sine's, and a record's sample interval (its corners). */
static double step_for(const modal_model *m)
{
	double h = 1 / (MODAL_STEPS_PER_PERIOD * m->md.freq_hz[m->s.n - 1]);

	for (int i = 0; i < m->s.n; i++) {
		const shaker *sh = &m->sh[i];

		if (sh->hz > 0 && sh->amp != 0)
			h = fmin(h, 1 / (MODAL_STEPS_PER_DRIVE * sh->hz));
		if (sh->nrec > 0)
			h = fmin(h, 1 / sh->rate);
	}
	return h;
}

static void sample(void *ctx, long tick, const double *y)
{
	modal_model *m = ctx;
	modal_signals *g = &m->sig;
	double t = (double)tick * LAB_DT;

	memcpy(m->y, y, sizeof m->y);
	g->tick = tick;
	g->n = m->s.n;
	forces(m, t, g->f);
	memcpy(g->x, y, sizeof g->x);
	memcpy(g->v, y + MODAL_MAXDOF, sizeof g->v);
	accel(&m->s, y, g->f, g->a);
	/* what each force gauge reads: the drive less the armature's push */
	for (int i = 0; i < m->s.n; i++)
		g->f[i] -= m->s.csh[i] * g->v[i];
	if (m->hook)
		m->hook(m->hook_ctx, g);
}

static void set_scales(modal_model *m)
{
	double w = m->md.omega[m->s.n - 1];

	for (int i = 0; i < MODAL_MAXDOF; i++) {
		m->scale[i] = MODAL_X_SCALE;
		m->scale[MODAL_MAXDOF + i] = MODAL_X_SCALE * w;
	}
}

static int restart(modal_model *m, long tick, double y[])
{
	/* a mass the case does not have stays at rest */
	for (int i = m->s.n; i < MODAL_MAXDOF; i++)
		y[i] = y[MODAL_MAXDOF + i] = 0;
	set_scales(m);
	eng_ode_set_step(m->ode, step_for(m));
	if (eng_ode_set(m->ode, tick, y))
		return -1;
	memcpy(m->y, y, sizeof m->y);
	return 0;
}

/* The values the rig's structure has for labels p: each label times its
 * factor (1 outside a class). The harmonic pair's k1 and k2 are not
 * varied: the pair is tuned to 3:1, which is what it is for. */
void modal_rig_params(const double *p, const double *factor, double *out)
{
	memcpy(out, p, MODAL_NPARAMS * sizeof *out);
	out[MODAL_K12] *= factor[MODAL_VARY_K12];
	out[MODAL_K23] *= factor[MODAL_VARY_K23];
	out[MODAL_ZETA] *= factor[MODAL_VARY_ZETA];
	out[MODAL_KNL] *= factor[MODAL_VARY_KNL];
}

/* The structure and its modes for labels p on this rig. */
static int derive(modal_model *m, const double *p, char **cause)
{
	modal_struct s;
	modal_modes md;
	double q[MODAL_NPARAMS];

	modal_rig_params(p, m->rig, q);
	if (modal_struct_build(q, &s, cause) || modal_modes_solve(&s, &md, cause))
		return -1;
	m->s = s;
	m->md = md;
	return 0;
}

modal_model *modal_model_new(const double *params)
{
	modal_model *m = xcalloc(1, sizeof *m);
	char *cause = NULL;

	memcpy(m->p, params, sizeof m->p);
	for (int j = 0; j < MODAL_NVARY; j++)
		m->rig[j] = 1;
	if (derive(m, m->p, &cause)) {
		free(cause);
		free(m);
		return NULL;
	}
	set_scales(m);
	m->sys = (eng_system){ NSTATE, modal_rhs, NULL, NULL, NULL, m, m->scale, state_names };
	m->ode = eng_ode_new(&m->sys, step_for(m), LAB_DT);
	if (!m->ode || restart(m, 0, m->y)) {
		modal_model_free(m);
		return NULL;
	}
	sample(m, 0, m->y);
	return m;
}

void modal_model_free(modal_model *m)
{
	if (!m)
		return;
	for (int i = 0; i < MODAL_NSHAKERS; i++)
		free(m->sh[i].rec);
	eng_ode_free(m->ode);
	free(m);
}

/* The exact state now, the grid cut there so that something may change. */
static int cut(modal_model *m, double y[], char **cause)
{
	if (eng_ode_cut(m->ode, y) < 0) {
		*cause = xstrdup(eng_ode_failure(m->ode));
		return -1;
	}
	return 0;
}

/* Restarts after a change; says why not. */
static int go_on(modal_model *m, double y[], char **cause)
{
	if (restart(m, eng_ode_tick(m->ode), y)) {
		*cause = xasprintf("the model cannot run so: %s", eng_ode_failure(m->ode));
		return -1;
	}
	return 0;
}

static int structural(size_t i)
{
	return i != MODAL_MODES && i != MODAL_RIGID && i != MODAL_FS && i != MODAL_LEVEL &&
	       i != MODAL_SENSOR && i != MODAL_NOISE;
}

int modal_model_set(modal_model *m, size_t i, double v, char **cause)
{
	double y[NSTATE], p[MODAL_NPARAMS];
	const lab_param *d;
	modal_struct old_s = m->s;
	modal_modes old_md = m->md;

	if (i >= MODAL_NPARAMS) {
		*cause = xasprintf("the modal bench has no parameter %zu", i);
		return -1;
	}
	d = &modal_params[i];
	if (!isfinite(v) || v < d->min || v > d->max || (d->kind != LAB_REAL && v != floor(v))) {
		*cause = xasprintf("%s: %g to %g, not %g", d->name, d->min, d->max, v);
		return -1;
	}
	if (i == MODAL_MODES && v != floor(v)) {
		*cause = xasprintf("modes: a whole number of modes, not %g", v);
		return -1;
	}
	memcpy(p, m->p, sizeof p);
	p[i] = v;
	if (i == MODAL_MODES || i == MODAL_CASE) {
		int n = (int)p[MODAL_CASE] == MODAL_HARMONIC ? 2 : 3;

		/* a change of case keeps as many modes as the new structure
		 * has; asking for more than it has is refused */
		if (i == MODAL_CASE && p[MODAL_MODES] > n)
			p[MODAL_MODES] = n;
		if (p[MODAL_MODES] > n) {
			*cause = xasprintf("modes: the %s structure has %d modes, and modes is %g",
					   modal_params[MODAL_CASE].choices[(int)p[MODAL_CASE]], n,
					   p[MODAL_MODES]);
			return -1;
		}
	}
	if (!structural(i)) {
		m->p[i] = v;
		return 0;
	}
	if (cut(m, y, cause))
		return -1;
	if (derive(m, p, cause)) {
		restart(m, eng_ode_tick(m->ode), y);
		return -1;
	}
	if (go_on(m, y, cause)) {
		/* back to the structure it had, from the same state */
		m->s = old_s;
		m->md = old_md;
		restart(m, eng_ode_tick(m->ode), y);
		return -1;
	}
	memcpy(m->p, p, sizeof p);
	return 0;
}

int modal_model_rig(modal_model *m, const double *factor, char **cause)
{
	double y[NSTATE], old[MODAL_NVARY];
	modal_struct old_s = m->s;
	modal_modes old_md = m->md;

	memcpy(old, m->rig, sizeof old);
	memcpy(m->rig, factor, sizeof m->rig);
	if (cut(m, y, cause))
		goto undo;
	if (derive(m, m->p, cause) == 0 && go_on(m, y, cause) == 0)
		return 0;
	m->s = old_s;
	m->md = old_md;
	restart(m, eng_ode_tick(m->ode), y);
undo:
	memcpy(m->rig, old, sizeof old);
	return -1;
}

double modal_model_get(const modal_model *m, size_t i)
{
	return i < MODAL_NPARAMS ? m->p[i] : 0;
}

const modal_struct *modal_model_structure(const modal_model *m)
{
	return &m->s;
}

const modal_modes *modal_model_modes(const modal_model *m)
{
	return &m->md;
}

static int shaker_ok(const modal_model *m, int s, const char *what, char **cause)
{
	if (s < 0 || s >= m->s.n) {
		*cause = xasprintf("%s: the shakers are 1 to %d on this structure, not %d", what,
				   m->s.n, s + 1);
		return 0;
	}
	return 1;
}

int modal_model_sine(modal_model *m, int s, double hz, double amp, double phase, char **cause)
{
	double y[NSTATE];

	if (!shaker_ok(m, s, "sine", cause))
		return -1;
	if (!isfinite(hz) || hz < 0 || hz > 1000 || !isfinite(amp) || !isfinite(phase)) {
		*cause = xasprintf("sine: 0 to 1000 Hz and a finite amplitude, not %g Hz, %g N", hz,
				   amp);
		return -1;
	}
	if (cut(m, y, cause))
		return -1;
	m->sh[s].hz = hz;
	m->sh[s].amp = hz > 0 ? amp : 0;
	m->sh[s].phase = phase;
	return go_on(m, y, cause);
}

int modal_model_record(modal_model *m, int s, const double *f, size_t n, double rate, char **cause)
{
	double y[NSTATE], *copy = NULL;

	if (!shaker_ok(m, s, "record", cause))
		return -1;
	if (n > 0 && !(isfinite(rate) && rate >= 1 && rate <= 1e5)) {
		*cause = xasprintf("record: a rate of 1 to 100000 Hz, not %g", rate);
		return -1;
	}
	for (size_t k = 0; k < n; k++)
		if (!isfinite(f[k])) {
			*cause = xasprintf("record: force %zu is not a number", k + 1);
			return -1;
		}
	if (cut(m, y, cause))
		return -1;
	if (n > 0) {
		copy = xmalloc(n * sizeof *copy);
		memcpy(copy, f, n * sizeof *copy);
	}
	free(m->sh[s].rec);
	m->sh[s].rec = copy;
	m->sh[s].nrec = n;
	m->sh[s].rate = rate;
	m->sh[s].t0 = eng_ode_tick(m->ode);
	return go_on(m, y, cause);
}

int modal_model_shakers_off(modal_model *m, char **cause)
{
	double y[NSTATE];

	if (cut(m, y, cause))
		return -1;
	for (int i = 0; i < MODAL_NSHAKERS; i++) {
		free(m->sh[i].rec);
		memset(&m->sh[i], 0, sizeof m->sh[i]);
	}
	return go_on(m, y, cause);
}

int modal_model_set_state(modal_model *m, const double *x, const double *v, char **cause)
{
	double y[NSTATE], was[NSTATE];

	for (int i = 0; i < m->s.n; i++)
		if (!isfinite(x[i]) || !isfinite(v[i])) {
			*cause = xasprintf("state: mass %d's is not a number", i + 1);
			return -1;
		}
	if (cut(m, was, cause))
		return -1;
	memset(y, 0, sizeof y);
	for (int i = 0; i < m->s.n; i++) {
		y[i] = x[i];
		y[MODAL_MAXDOF + i] = v[i];
	}
	if (go_on(m, y, cause)) {
		restart(m, eng_ode_tick(m->ode), was);
		return -1;
	}
	sample(m, eng_ode_tick(m->ode), y);
	return 0;
}

int modal_model_advance(modal_model *m, long ticks, char **cause)
{
	return ticks > 0 ? eng_ode_advance(m->ode, ticks, sample, m, cause) : 0;
}

void modal_model_on_tick(modal_model *m, modal_tick_fn *fn, void *ctx)
{
	m->hook = fn;
	m->hook_ctx = ctx;
}

void modal_model_signals(const modal_model *m, modal_signals *s)
{
	*s = m->sig;
}

long modal_model_tick(const modal_model *m)
{
	return eng_ode_tick(m->ode);
}

double modal_model_energy(const modal_model *m)
{
	const modal_struct *s = &m->s;
	const double *x = m->y, *v = m->y + MODAL_MAXDOF;
	double e = 0, d = stretch(s, x);

	for (int i = 0; i < s->n; i++) {
		e += 0.5 * s->M[i][i] * v[i] * v[i];
		for (int j = 0; j < s->n; j++)
			e += 0.5 * x[i] * s->K[i][j] * x[j];
	}
	if (s->cubic == MODAL_CUBIC_MODAL) {
		double p[MODAL_MAXDOF];

		modal_coords(s, x, p);
		for (int r = 0; r < s->n; r++)
			e += 0.25 * s->nA[r] * p[r] * p[r] * p[r] * p[r];
		return e;
	}
	return e + 0.25 * s->knl * d * d * d * d;
}

unsigned long modal_model_steps(const modal_model *m)
{
	return eng_ode_steps(m->ode);
}
