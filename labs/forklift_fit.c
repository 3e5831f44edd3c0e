/*
 * labs/forklift_fit.c - the forklift bench's identification (see
 * labs/forklift_fit.h): variable projection of the gauge's scale q,
 * Levenberg-Marquardt on sin-mapped log-parameters, multi-start, and the
 * covariance at the best.
 *
 * Why sin and not tanh for the bounds: log p = mid + half sin(u) is
 * smooth, maps every u inside [log lo, log hi], and has a slope that comes
 * back after a bound (u past pi/2 turns p round): a step that overshoots
 * a bound lands inside with a live gradient. tanh flattens for large |u|,
 * so a start or a step far out leaves a parameter with no gradient and
 * LM cannot bring it back. Both have zero slope at the bound itself,
 * which is why a start on a bound is moved in by FKF_EDGE.
 */
#include "forklift_fit.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* A window's end: GSL's test on the step (|du_i| <= FKF_XTOL (|u_i| +
 * FKF_XTOL): the parameters move by less than 1e-8 of themselves) and on
 * the scaled gradient (GSL's ftol is not used), or an iteration that
 * lowers S by less than FKF_FTOL of itself: on a record with noise, or
 * with the elastic model's rounding (below), S stops falling long before
 * the step is 1e-8, and that gain is far below any standard error.
 * FKF_ITER_MAX caps the whole record's iterations of a start that crawls
 * along the tyres' flat valley. */
#define FKF_XTOL     1e-8
#define FKF_GTOL     1e-8
#define FKF_FTOL     1e-6
#define FKF_ITER_MAX 50
/* The Jacobian's forward-difference step in u (log p moves by up to 2.3
 * times this). Not sqrt(eps): the elastic model's stress at N = 30 moves
 * at random by up to 1.4e-5 of its rms for changes of k3 of 1e-9 to 1e-7
 * (the exponential's rounding; a smooth response would move by 6e-9 to
 * 6e-7), so the step must be large enough that this noise is a small part
 * of the difference (1e-5 against 6e-3: 0.2 %) and small enough that the
 * curvature's part is too (about 1e-3). */
#define FKF_DU 1e-3
/* The covariance's central-difference step in log p, for the same noise:
 * rounding 1e-5 / 6e-3 and truncation 1e-6 of the derivative. */
#define FKF_DLOG 1e-3
/* A start is kept within this fraction of the half-width of its log
 * bounds from the middle: sin's slope is zero on a bound, and a parameter
 * started there would never move (0.999: 0.1 % of the way in). */
#define FKF_EDGE 0.999
/* Each start fits the record's first FKF_WINDOW0 seconds, then twice as
 * long, and so on to the whole record, each window from the last one's
 * end (at most FKF_WINDOW_ITER iterations on each but the whole record).
 * A model whose mast rings at another frequency than the record's slips
 * by a cycle within a few seconds, and S over the whole record is then a
 * washboard of local minima in k3 (from the middle of the bounds, the
 * whole record's fit alone stopped at S 15 of 2100, k3 18 % off). 0.25 s
 * is two periods of the mast's 8 Hz: the phase slips by less than a
 * cycle from the middle of the bounds, and each doubling starts within
 * the next window's valley. It is not a cure: the first window's S has
 * local minima of its own, and which start falls into one changes with
 * the window (0.1 to 0.7 s tried; labs/forklift.md, "The fit"), which is
 * what the further starts are for. */
#define FKF_WINDOW0     0.25
#define FKF_WINDOW_ITER 20

/* A simulation kept: the stress over the whole record at p and, for the
 * elastic model, its five exact derivatives (fk_simulate_sens). A
 * simulation of the modes costs the same for 0.25 s as for the whole
 * record, and the fit asks for one point more than once (the trial
 * point's residuals, its Jacobian, its S over the whole record), so the
 * last FKF_SIMS are kept. */
typedef struct fkf_sim {
	int ok, exact; /* simulated; with the derivatives */
	double p[FKF_NP];
	double *sig;  /* pb.n */
	double *dsig; /* FK_NSENS rows of pb.n (elastic) */
} fkf_sim;
#define FKF_SIMS 2

struct fkf_fit {
	fkf_problem pb;
	double *rec, *sig, *tmp, *r0;
	fkf_sim sims[FKF_SIMS]; /* the last simulations, whole (see simulated()) */
	int sim_next;
	double lo[FKF_NP], hi[FKF_NP], mid[FKF_NP], half[FKF_NP], start[FKF_NP];
	int nstarts, start_no, iter, stage_iter, total_iter, set_up, done, stopped;
	size_t n0, nw; /* the first window's samples, the current window's */
	gsl_rng *rng;
	gsl_multifit_nlinear_workspace *w;
	gsl_multifit_nlinear_fdf fdf;
	gsl_vector *x;
	double S_now, S_start, best_S, best_p[FKF_NP], best_q;
	int best_start;
	/* The last point f() was evaluated at and its q (not the Jacobian's
	 * points), its q and residuals: an accepted step's q, and the
	 * Jacobian's base point, without simulating again (GSL asks for the
	 * Jacobian at a trial point before it makes it the workspace's). */
	double last_u[FKF_NP], last_q;
	int last_ok;
};

static void say(const char **why, const char *s)
{
	if (why)
		*why = s;
}

/* The model's stress at p over the record's first n samples into sig. */
static int model_sigma(const fkf_problem *pb, const double p[FKF_NP], size_t n, double *sig)
{
	fk_truck t = pb->truck;
	double T = (double)(n - 1) / pb->rate;
	long got;

	t.k1 = p[FKF_K1];
	t.k2 = p[FKF_K2];
	t.k3 = p[FKF_K3];
	t.c1 = p[FKF_C1];
	t.c2 = p[FKF_C2];
	t.c3 = p[FKF_C3];
	got = fk_simulate(&t, pb->elastic, pb->tip_speed, T, pb->rate, sig, n);
	return got == (long)n ? 0 : -1;
}

/* q* = sum s e / sum s^2 (0 for a silent model), and, if r is not NULL,
 * r_k = sqrt(dt) (q* s_k - e_k); S = sum r_k^2 computed either way. */
static double project(const double *rec, const double *sig, size_t n, double rate, double *r,
		      double *q)
{
	double se = 0, ss = 0, S = 0, qs, sdt = sqrt(1 / rate);

	for (size_t k = 0; k < n; k++) {
		se += sig[k] * rec[k];
		ss += sig[k] * sig[k];
	}
	qs = ss > 0 ? se / ss : 0;
	for (size_t k = 0; k < n; k++) {
		double rk = sdt * (qs * sig[k] - rec[k]);

		if (r)
			r[k] = rk;
		S += rk * rk;
	}
	if (q)
		*q = qs;
	return S;
}

/* The simulation at p, done now or kept: NULL if the model fails. */
static const fkf_sim *simulated(fkf_fit *f, const double p[FKF_NP])
{
	fk_truck t = f->pb.truck;
	double T = (double)(f->pb.n - 1) / f->pb.rate;
	fkf_sim *s;

	for (int i = 0; i < FKF_SIMS; i++)
		if (f->sims[i].ok && !memcmp(f->sims[i].p, p, sizeof f->sims[i].p))
			return &f->sims[i];
	s = &f->sims[f->sim_next];
	f->sim_next = (f->sim_next + 1) % FKF_SIMS;
	s->ok = s->exact = 0;
	t.k1 = p[FKF_K1];
	t.k2 = p[FKF_K2];
	t.k3 = p[FKF_K3];
	t.c1 = p[FKF_C1];
	t.c2 = p[FKF_C2];
	t.c3 = p[FKF_C3];
	if (s->dsig && fk_simulate_sens(&t, f->pb.tip_speed, T, f->pb.rate, s->sig, s->dsig,
					f->pb.n, NULL) == (long)f->pb.n)
		s->exact = 1;
	else if (fk_simulate(&t, f->pb.elastic, f->pb.tip_speed, T, f->pb.rate, s->sig, f->pb.n) !=
		 (long)f->pb.n)
		return NULL;
	memcpy(s->p, p, sizeof s->p);
	s->ok = 1;
	return s;
}

/*
 * The residuals' derivatives with respect to the six's logarithms, over
 * the first n samples at p, into column j of J (n rows) scaled by
 * scale[j] (d log p / d whatever the caller differentiates by), for the
 * five whose derivatives the elastic model gives exactly
 * (fk_simulate_sens); and r = sqrt(dt) (q sigma - e) and q into r0, *q.
 * With variable projection r's derivative holds q's: r' = sqrt(dt) (q
 * sigma' + q' sigma), q' = (sum sigma' e - 2 q sum sigma sigma') / sum
 * sigma^2. 0, or -1 (a rigid model, or the modes refused: the caller
 * differences instead). k3's column is not written.
 */
static int exact_columns(fkf_fit *f, const double p[FKF_NP], size_t n, const double scale[FKF_NP],
			 gsl_matrix *J, double *r0, double *q)
{
	const double sdt = sqrt(1 / f->pb.rate);
	const fkf_sim *s = simulated(f, p);
	double ss = 0;

	if (!s || !s->exact)
		return -1;
	project(f->rec, s->sig, n, f->pb.rate, r0, q);
	for (size_t k = 0; k < n; k++)
		ss += s->sig[k] * s->sig[k];
	for (int j = 0; j < FKF_NP; j++) {
		const double *ds = s->dsig + (size_t)j * f->pb.n;
		double se = 0, sd = 0, dq;

		if (j == FKF_K3)
			continue;
		for (size_t k = 0; k < n; k++) {
			se += ds[k] * f->rec[k];
			sd += s->sig[k] * ds[k];
		}
		dq = ss > 0 ? (se - 2 * *q * sd) / ss : 0;
		for (size_t k = 0; k < n; k++)
			gsl_matrix_set(J, k, (size_t)j,
				       sdt * (*q * ds[k] + dq * s->sig[k]) * p[j] * scale[j]);
	}
	return 0;
}

static int problem_ok(const fkf_problem *pb, const char **why)
{
	double e2 = 0;

	if (!pb || !pb->record) {
		say(why, "there is no record to fit");
		return -1;
	}
	if (pb->n < FKF_MIN_SAMPLES) {
		say(why, "the record is too short to fit (fewer than 20 samples)");
		return -1;
	}
	if (!(pb->rate > 0 && isfinite(pb->rate) && pb->tip_speed != 0 &&
	      isfinite(pb->tip_speed))) {
		say(why, "the record's rate must be positive and the knock's tip speed not zero");
		return -1;
	}
	for (size_t k = 0; k < pb->n; k++) {
		if (!isfinite(pb->record[k])) {
			say(why, "the record holds a sample that is not a number");
			return -1;
		}
		e2 += pb->record[k] * pb->record[k];
	}
	if (e2 == 0) {
		say(why, "the record is all zero: there is nothing to fit");
		return -1;
	}
	return fk_check(&pb->truck, why);
}

int fkf_objective(const fkf_problem *pb, const double p[FKF_NP], double *S, double *q,
		  const char **why)
{
	return fkf_response(pb, p, NULL, S, q, why);
}

int fkf_response(const fkf_problem *pb, const double p[FKF_NP], double *model, double *S, double *q,
		 const char **why)
{
	double *sig, qs, s;

	if (problem_ok(pb, why))
		return -1;
	for (int j = 0; j < FKF_NP; j++)
		if (!(p[j] > 0 && isfinite(p[j]))) {
			say(why, "the six values must be positive");
			return -1;
		}
	sig = malloc(pb->n * sizeof *sig);
	if (!sig) {
		say(why, "out of memory");
		return -1;
	}
	if (model_sigma(pb, p, pb->n, sig)) {
		free(sig);
		say(why, "the model's simulation failed");
		return -1;
	}
	s = project(pb->record, sig, pb->n, pb->rate, NULL, &qs);
	if (model)
		for (size_t k = 0; k < pb->n; k++)
			model[k] = qs * sig[k];
	free(sig);
	if (S)
		*S = s;
	if (q)
		*q = qs;
	return 0;
}

/* ---- the map between u and p ---- */

static void u_to_p(const fkf_fit *f, const double *u, double *p)
{
	for (int j = 0; j < FKF_NP; j++)
		p[j] = exp(f->mid[j] + f->half[j] * sin(u[j]));
}

/* u for a point s (in [-1, 1]: log p = mid + half s) of the bounds. */
static double s_to_u(double s)
{
	return asin(fmax(-FKF_EDGE, fmin(FKF_EDGE, s)));
}

/* ---- the least squares' callbacks ---- */

/* Residuals at u over the window into r (zero beyond it), q* over the
 * window into *q; GSL_EBADFUNC if the model fails. */
static int eval(fkf_fit *f, const double *u, double *r, double *q)
{
	double p[FKF_NP];

	const fkf_sim *s;

	u_to_p(f, u, p);
	s = simulated(f, p);
	if (!s)
		return GSL_EBADFUNC;
	project(f->rec, s->sig, f->nw, f->pb.rate, r, q);
	for (size_t k = f->nw; k < f->pb.n; k++)
		r[k] = 0;
	return GSL_SUCCESS;
}

/* S and q* over the whole record at u. */
static int eval_full(fkf_fit *f, const double *u, double *S, double *q)
{
	double p[FKF_NP];

	const fkf_sim *s;

	u_to_p(f, u, p);
	s = simulated(f, p);
	if (!s)
		return -1;
	*S = project(f->rec, s->sig, f->pb.n, f->pb.rate, NULL, q);
	return 0;
}

static int cb_f(const gsl_vector *x, void *ctx, gsl_vector *r)
{
	fkf_fit *f = ctx;
	double q;
	int rc = eval(f, x->data, r->data, &q);

	f->last_ok = rc == GSL_SUCCESS;
	if (f->last_ok) {
		memcpy(f->last_u, x->data, sizeof f->last_u);
		f->last_q = q;
		memcpy(f->r0, r->data, f->pb.n * sizeof *f->r0);
	}
	return rc;
}

/* The Jacobian in u at x: the exact columns where the model has them,
 * forward differences for the rest from the residuals at x, r0. */
static int cb_df(const gsl_vector *x, void *ctx, gsl_matrix *J)
{
	fkf_fit *f = ctx;
	double u[FKF_NP], q;
	size_t n = f->pb.n;
	int exact;

	if (!(f->last_ok && !memcmp(f->last_u, x->data, sizeof f->last_u))) {
		f->last_ok = 0;
		if (eval(f, x->data, f->r0, &f->last_q))
			return GSL_EBADFUNC;
		memcpy(f->last_u, x->data, sizeof f->last_u);
		f->last_ok = 1;
	}
	/* the elastic model's five exact columns (d log p / du = half cos u),
	 * k3's differenced; else all six differenced */
	{
		double p[FKF_NP], sc[FKF_NP];

		u_to_p(f, x->data, p);
		for (int j = 0; j < FKF_NP; j++)
			sc[j] = f->half[j] * cos(x->data[j]);
		exact = exact_columns(f, p, f->nw, sc, J, f->tmp, &q) == 0;
		if (exact)
			for (size_t k = f->nw; k < n; k++)
				for (int j = 0; j < FKF_NP; j++)
					gsl_matrix_set(J, k, (size_t)j, 0);
	}
	for (int j = 0; j < FKF_NP; j++) {
		if (exact && j != FKF_K3)
			continue;
		memcpy(u, x->data, sizeof u);
		u[j] += FKF_DU;
		if (eval(f, u, f->tmp, &q))
			return GSL_EBADFUNC;
		for (size_t k = 0; k < n; k++)
			gsl_matrix_set(J, k, (size_t)j, (f->tmp[k] - f->r0[k]) / FKF_DU);
	}
	return GSL_SUCCESS;
}

/* ---- the fit ---- */

fkf_fit *fkf_begin(const fkf_problem *pb, const double start[FKF_NP], const double lo[FKF_NP],
		   const double hi[FKF_NP], int starts, unsigned long seed, const char **why)
{
	gsl_multifit_nlinear_parameters par = gsl_multifit_nlinear_default_parameters();
	fkf_fit *f;

	if (problem_ok(pb, why))
		return NULL;
	if (!start || !lo || !hi) {
		say(why, "the fit needs start values and bounds");
		return NULL;
	}
	for (int j = 0; j < FKF_NP; j++) {
		if (!(lo[j] > 0 && isfinite(hi[j]) && lo[j] < hi[j])) {
			say(why, "each bound must be 0 < lo < hi");
			return NULL;
		}
		if (!(start[j] >= lo[j] && start[j] <= hi[j])) {
			say(why, "a start value is outside its bounds");
			return NULL;
		}
	}
	if (starts < 0 || starts > FKF_STARTS_MAX) {
		say(why, "further starts must be 0 to 100");
		return NULL;
	}
	f = calloc(1, sizeof *f);
	if (!f) {
		say(why, "out of memory");
		return NULL;
	}
	f->pb = *pb;
	f->rec = malloc(pb->n * sizeof *f->rec);
	f->sig = malloc(pb->n * sizeof *f->sig);
	f->tmp = malloc(pb->n * sizeof *f->tmp);
	f->r0 = malloc(pb->n * sizeof *f->r0);
	for (int i = 0; i < FKF_SIMS; i++) {
		f->sims[i].sig = malloc(pb->n * sizeof *f->sims[i].sig);
		if (pb->elastic)
			f->sims[i].dsig = malloc(FK_NSENS * pb->n * sizeof *f->sims[i].dsig);
		if (!f->sims[i].sig || (pb->elastic && !f->sims[i].dsig)) {
			fkf_free(f);
			say(why, "out of memory");
			return NULL;
		}
	}
	f->rng = gsl_rng_alloc(gsl_rng_mt19937);
	f->x = gsl_vector_alloc(FKF_NP);
	par.trs = gsl_multifit_nlinear_trs_lm;
	f->w = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &par, pb->n, FKF_NP);
	if (!f->rec || !f->sig || !f->tmp || !f->r0 || !f->rng || !f->x || !f->w) {
		fkf_free(f);
		say(why, "out of memory");
		return NULL;
	}
	memcpy(f->rec, pb->record, pb->n * sizeof *f->rec);
	f->pb.record = f->rec;
	gsl_rng_set(f->rng, seed);
	for (int j = 0; j < FKF_NP; j++) {
		f->lo[j] = lo[j];
		f->hi[j] = hi[j];
		f->mid[j] = 0.5 * (log(lo[j]) + log(hi[j]));
		f->half[j] = 0.5 * (log(hi[j]) - log(lo[j]));
		f->start[j] = start[j];
	}
	f->fdf.f = cb_f;
	f->fdf.df = cb_df;
	f->fdf.fvv = NULL;
	f->fdf.n = pb->n;
	f->fdf.p = FKF_NP;
	f->fdf.params = f;
	f->nstarts = starts;
	f->n0 = (size_t)ceil(FKF_WINDOW0 * pb->rate) + 1;
	f->nw = pb->n;
	f->start_no = -1;
	f->S_now = f->S_start = f->best_S = NAN;
	f->best_q = NAN;
	f->best_start = -1;
	return f;
}

/* u, with S and q over the whole record, as the best if it is better. */
static void offer(fkf_fit *f, const double *u, double S, double q)
{
	if (!(S < f->best_S) && !isnan(f->best_S))
		return;
	f->best_S = S;
	f->best_q = q;
	f->best_start = f->start_no;
	u_to_p(f, u, f->best_p);
}

/* The workspace's point: its S over the window into S_now, and offered
 * as the best with its S over the whole record (the workspace's own on
 * the last window; one more simulation on a shorter one). */
static void consider(fkf_fit *f)
{
	const gsl_vector *x = gsl_multifit_nlinear_position(f->w);
	const gsl_vector *r = gsl_multifit_nlinear_residual(f->w);
	double S, q;

	gsl_blas_ddot(r, r, &S);
	f->S_now = S;
	if (f->nw < f->pb.n) {
		if (!eval_full(f, x->data, &S, &q))
			offer(f, x->data, S, q);
		return;
	}
	if (!(S < f->best_S) && !isnan(f->best_S))
		return;
	if (f->last_ok && !memcmp(f->last_u, x->data, sizeof f->last_u))
		q = f->last_q;
	else if (eval_full(f, x->data, &S, &q))
		return;
	offer(f, x->data, S, q);
}

/* The workspace set at x on the current window: 0, or -1 if its first
 * point fails. */
static int init_at(fkf_fit *f, const gsl_vector *x)
{
	gsl_error_handler_t *old;
	int rc;

	f->stage_iter = 0;
	f->last_ok = 0;
	old = gsl_set_error_handler_off();
	rc = gsl_multifit_nlinear_init(x, &f->fdf, f->w);
	gsl_set_error_handler(old);
	return rc ? -1 : 0;
}

/* The next start's set-up on the first window; 0, or -1 if its first
 * point fails. The given start's S over the whole record is S_start. */
static int set_up(fkf_fit *f)
{
	f->start_no++;
	f->iter = 0;
	f->S_now = NAN;
	f->nw = f->pb.n < f->n0 ? f->pb.n : f->n0;
	for (int j = 0; j < FKF_NP; j++) {
		double s = f->start_no == 0 ? (log(f->start[j]) - f->mid[j]) / f->half[j]
					    : 2 * gsl_rng_uniform(f->rng) - 1;

		gsl_vector_set(f->x, (size_t)j, s_to_u(s));
	}
	if (f->start_no == 0) {
		double q;

		if (eval_full(f, f->x->data, &f->S_start, &q))
			return -1;
		offer(f, f->x->data, f->S_start, q);
	}
	if (init_at(f, f->x))
		return -1;
	consider(f);
	return 0;
}

/* The end of a window's iterations: the next, longer window from here,
 * or the start's end after the whole record. */
static void window_done(fkf_fit *f)
{
	if (f->nw < f->pb.n) {
		f->nw = 2 * f->nw < f->pb.n ? 2 * f->nw : f->pb.n;
		gsl_vector_memcpy(f->x, gsl_multifit_nlinear_position(f->w));
		if (init_at(f, f->x) == 0) {
			consider(f);
			return;
		}
	}
	f->set_up = 0;
	if (f->start_no >= f->nstarts)
		f->done = 1;
}

int fkf_step(fkf_fit *f)
{
	gsl_error_handler_t *old;
	int rc, info = 0, end = 0;

	if (!f || f->done)
		return 0;
	if (!f->set_up) {
		if (set_up(f) == 0)
			f->set_up = 1;
		else if (f->start_no >= f->nstarts)
			f->done = 1;
		return !f->done;
	}
	old = gsl_set_error_handler_off();
	rc = gsl_multifit_nlinear_iterate(f->w);
	f->iter++;
	f->stage_iter++;
	f->total_iter++;
	if (rc == GSL_SUCCESS) {
		double before = f->S_now;

		consider(f);
		end =
		    gsl_multifit_nlinear_test(FKF_XTOL, FKF_GTOL, 0, &info, f->w) == GSL_SUCCESS ||
		    !(f->S_now < before * (1 - FKF_FTOL));
	} else
		end = 1; /* GSL_ENOPROG: no step lowers S; or the model failed */
	gsl_set_error_handler(old);
	if (end || f->stage_iter >= (f->nw < f->pb.n ? FKF_WINDOW_ITER : FKF_ITER_MAX))
		window_done(f);
	return !f->done;
}

void fkf_stop(fkf_fit *f)
{
	if (f && !f->done) {
		f->done = 1;
		f->stopped = 1;
	}
}

int fkf_start_no(const fkf_fit *f)
{
	return f->start_no;
}

int fkf_iteration(const fkf_fit *f)
{
	return f->iter;
}

double fkf_window(const fkf_fit *f)
{
	return (double)(f->nw - 1) / f->pb.rate;
}

int fkf_done(const fkf_fit *f)
{
	return f->done;
}

double fkf_S(const fkf_fit *f)
{
	return f->S_now;
}

double fkf_S_start(const fkf_fit *f)
{
	return f->S_start;
}

double fkf_best_S(const fkf_fit *f)
{
	return f->best_S;
}

double fkf_best(const fkf_fit *f, double p[FKF_NP])
{
	if (p)
		memcpy(p, f->best_p, sizeof f->best_p);
	return f->best_q;
}

/* J of the residuals in log p at the best: exact where the model has it,
 * else by central differences (q at its best at each point: the projected
 * problem's Jacobian). */
static int log_jacobian(fkf_fit *f, gsl_matrix *J)
{
	const double one[FKF_NP] = { 1, 1, 1, 1, 1, 1 };
	double p[FKF_NP], q;
	size_t n = f->pb.n;
	/* the elastic model's five exact, k3 differenced; else all six */
	int exact = exact_columns(f, f->best_p, n, one, J, f->tmp, &q) == 0;

	for (int j = 0; j < FKF_NP; j++) {
		if (exact && j != FKF_K3)
			continue;
		memcpy(p, f->best_p, sizeof p);
		p[j] = f->best_p[j] * exp(FKF_DLOG);
		if (model_sigma(&f->pb, p, n, f->sig))
			return -1;
		project(f->rec, f->sig, n, f->pb.rate, f->tmp, &q);
		p[j] = f->best_p[j] * exp(-FKF_DLOG);
		if (model_sigma(&f->pb, p, n, f->sig))
			return -1;
		project(f->rec, f->sig, n, f->pb.rate, f->sig, &q);
		for (size_t k = 0; k < n; k++)
			gsl_matrix_set(J, k, (size_t)j, (f->tmp[k] - f->sig[k]) / (2 * FKF_DLOG));
	}
	return 0;
}

/*
 * The residuals' integrated autocorrelation time at the best, in samples:
 * 1 for white residuals, more when the misfit is a slow wave (a model
 * short of the real truck leaves one; the gauge's noise alone does not).
 * Least squares' covariance counts every sample as independent, and so
 * claims errors sqrt(tau) times too small when they are not: the standard
 * errors are scaled by it. Geyer's initial positive sequence: the sums of
 * neighbouring autocorrelations, rho(2m) + rho(2m + 1), added while they
 * stay positive, tau = 2 sum - 1, at least 1.
 */
static double residual_tau(fkf_fit *f)
{
	size_t n = f->pb.n;
	double mean = 0, c0 = 0, sum = 0;

	if (model_sigma(&f->pb, f->best_p, n, f->sig))
		return 1;
	for (size_t k = 0; k < n; k++) {
		f->tmp[k] = f->best_q * f->sig[k] - f->rec[k];
		mean += f->tmp[k] / (double)n;
	}
	for (size_t k = 0; k < n; k++) {
		f->tmp[k] -= mean;
		c0 += f->tmp[k] * f->tmp[k];
	}
	if (!(c0 > 0))
		return 1;
	for (size_t m = 0; 2 * m + 1 < n; m++) {
		double g = 0;

		for (size_t l = 2 * m; l <= 2 * m + 1; l++) {
			double c = 0;

			for (size_t k = 0; k + l < n; k++)
				c += f->tmp[k] * f->tmp[k + l];
			g += c / c0;
		}
		if (g <= 0)
			break;
		sum += g;
	}
	return fmax(1, 2 * sum - 1);
}

int fkf_end(fkf_fit *f, fkf_result *r, const char **why)
{
	gsl_matrix *J, *cov;
	size_t n;
	int ok = 0;

	if (!f || !r || isnan(f->best_S)) {
		say(why, "the fit has no result: no start was evaluated");
		return -1;
	}
	fkf_stop(f);
	n = f->pb.n;
	memset(r, 0, sizeof *r);
	memcpy(r->p, f->best_p, sizeof r->p);
	r->q = f->best_q;
	r->S_start = f->S_start;
	r->S = f->best_S;
	r->iterations = f->total_iter;
	r->starts = f->start_no + 1;
	r->best_start = f->best_start;
	r->stopped = f->stopped;
	for (int i = 0; i < FKF_NP; i++) {
		r->sd[i] = NAN;
		for (int j = 0; j < FKF_NP; j++)
			r->corr[i * FKF_NP + j] = NAN;
	}
	J = gsl_matrix_alloc(n, FKF_NP);
	cov = gsl_matrix_alloc(FKF_NP, FKF_NP);
	if (J && cov && !log_jacobian(f, J)) {
		gsl_error_handler_t *old = gsl_set_error_handler_off();

		ok = gsl_multifit_nlinear_covar(J, 0, cov) == GSL_SUCCESS;
		gsl_set_error_handler(old);
	}
	if (ok) {
		/* the residual variance per degree of freedom (six and q
		 * fitted), times the samples each independent one spans */
		double s2;

		r->tau = residual_tau(f);
		s2 = r->tau * f->best_S / (double)(n - FKF_NP - 1);

		for (int i = 0; i < FKF_NP; i++)
			ok = ok && gsl_matrix_get(cov, (size_t)i, (size_t)i) > 0 &&
			     isfinite(gsl_matrix_get(cov, (size_t)i, (size_t)i));
		for (int i = 0; ok && i < FKF_NP; i++) {
			double cii = gsl_matrix_get(cov, (size_t)i, (size_t)i);

			r->sd[i] = r->p[i] * sqrt(s2 * cii);
			for (int j = 0; j < FKF_NP; j++)
				r->corr[i * FKF_NP + j] =
				    gsl_matrix_get(cov, (size_t)i, (size_t)j) /
				    sqrt(cii * gsl_matrix_get(cov, (size_t)j, (size_t)j));
		}
		if (!ok)
			for (int i = 0; i < FKF_NP; i++)
				r->sd[i] = NAN;
	}
	r->have_errors = ok;
	if (J)
		gsl_matrix_free(J);
	if (cov)
		gsl_matrix_free(cov);
	return 0;
}

void fkf_free(fkf_fit *f)
{
	if (!f)
		return;
	if (f->w)
		gsl_multifit_nlinear_free(f->w);
	if (f->x)
		gsl_vector_free(f->x);
	if (f->rng)
		gsl_rng_free(f->rng);
	free(f->rec);
	free(f->sig);
	free(f->tmp);
	free(f->r0);
	for (int i = 0; i < FKF_SIMS; i++) {
		free(f->sims[i].sig);
		free(f->sims[i].dsig);
	}
	free(f);
}

int fkf_sensitivity(const fkf_problem *pb, const double p[FKF_NP], double *S0, double S[2 * FKF_NP],
		    const char **why)
{
	double s0, out[2 * FKF_NP], pp[FKF_NP];

	if (!p || !S0 || !S) {
		say(why, "the sensitivity needs values and room for its S's");
		return -1;
	}
	if (fkf_objective(pb, p, &s0, NULL, why))
		return -1;
	for (int j = 0; j < FKF_NP; j++)
		for (int side = 0; side < 2; side++) {
			memcpy(pp, p, sizeof pp);
			pp[j] *= side ? 1 + FKF_SENS_CHANGE : 1 - FKF_SENS_CHANGE;
			if (fkf_objective(pb, pp, &out[2 * j + side], NULL, why))
				return -1;
		}
	*S0 = s0;
	memcpy(S, out, sizeof out);
	return 0;
}
