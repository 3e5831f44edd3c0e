/* engine/ode.c - see ode.h for the design. */
#include "ode.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "util.h"

/* -Re(lambda) h beyond which an explicit Runge-Kutta step is unstable:
 * the Cash-Karp region meets the negative real axis near -3.5. */
#define EXPLICIT_LIMIT 3.0
/* A state past this many times its scale has blown up, finite or not. */
#define BLOWN_UP 1e100
/* Step failures in a row before giving up on a step. */
#define MAX_TRIES 200

struct eng_ode {
	int cut_failed; /* the last cut diverged in itself: the set after it is refused */
	const eng_system *sys;
	gsl_odeiv2_system gsys;
	gsl_odeiv2_step *impl; /* GSL's bsimp, for a model with a Jacobian */
	int stiff;             /* stepping with impl; else with cash_karp() */
	double eps_rel;
	double h_max, h_max_next, h; /* h: the step the control asks for next */
	double order;                /* of the stepper in use */
	double dt;
	long done; /* last tick whose sample was given out */
	/* grid point: the exact state at t0 */
	double t0, *y0, *f0;
	/* the step ahead, when valid: t0 -> t1 */
	int ahead, pending; /* pending: the step ahead ends on an event */
	double t1, *y1, *f1;
	double *work, *err;
	double *k; /* cash_karp()'s six rates and its trial state */
	double *cubic, inv_h; /* the interpolant of the step ahead, by powers of s */
	double inv_h_max;
	double *mid, *fmid;   /* a stiff step's midpoint: the cubic there, a rate */
	double *block;        /* y0 to fmid and k, in one allocation */
	/* stiffness test: the Jacobian and its eigenvalues */
	double *dfdy, *dfdt;
	gsl_vector_complex *eval;
	gsl_eigen_nonsymm_workspace *eigen;
	int zero_events;
	char *why; /* set once the driver has diverged */
	unsigned long nsteps, nrejected;
};

static double scale_of(const eng_ode *o, size_t i)
{
	return o->sys->scale ? o->sys->scale[i] : 1.0;
}

/* What state i may be off by in a step, at value y: eps (scale_i + |y|),
 * as GSL's scaled control measures it. */
static double allowed(const eng_ode *o, size_t i, double y)
{
	return o->eps_rel * (scale_of(o, i) + fabs(y));
}

/* The loops over the states are written once and compiled again for the
 * benches' two, three and four states, which the compiler then unrolls:
 * the loops' own counting was a sixth of the cost of the free bench's
 * steps and ticks. The arithmetic is the same in every copy. */
#define BY_DIM(n, call)                                                                        \
	switch (n) {                                                                           \
	case 2:                                                                                \
		call(2);                                                                       \
		break;                                                                         \
	case 3:                                                                                \
		call(3);                                                                       \
		break;                                                                         \
	case 4:                                                                                \
		call(4);                                                                       \
		break;                                                                         \
	default:                                                                               \
		call(n);                                                                       \
	}

eng_ode *eng_ode_new(const eng_system *sys, double h_max, double dt)
{
	eng_ode *o;
	size_t n = sys->dim;

	if (!(h_max > 0 && isfinite(h_max) && dt > 0 && isfinite(dt)) || n == 0 || !sys->rhs)
		return NULL;
	o = xcalloc(1, sizeof *o);

	o->sys = sys;
	o->gsys = (gsl_odeiv2_system){ sys->rhs, sys->jac, n, sys->params };
	o->eps_rel = ENG_ODE_EPS_REL;
	if (sys->jac) {
		o->impl = gsl_odeiv2_step_alloc(gsl_odeiv2_step_bsimp, n);
		o->eval = gsl_vector_complex_alloc(n);
		o->eigen = gsl_eigen_nonsymm_alloc(n);
		o->dfdy = xcalloc(n * n + n, sizeof(double));
		o->dfdt = o->dfdy + n * n;
	}
	if (sys->jac && (!o->impl || !o->eval || !o->eigen)) {
		eng_ode_free(o);
		return NULL;
	}
	o->h_max = o->h_max_next = o->h = h_max;
	o->dt = dt;
	o->y0 = o->block = xcalloc(19 * n, sizeof(double));
	o->f0 = o->y0 + n;
	o->y1 = o->y0 + 2 * n;
	o->f1 = o->y0 + 3 * n;
	o->work = o->y0 + 4 * n;
	o->err = o->y0 + 5 * n;
	o->cubic = o->y0 + 6 * n;
	o->mid = o->y0 + 10 * n;
	o->fmid = o->y0 + 11 * n;
	o->k = o->y0 + 12 * n;
	return o;
}

void eng_ode_free(eng_ode *o)
{
	if (!o)
		return;
	if (o->impl)
		gsl_odeiv2_step_free(o->impl);
	if (o->eval)
		gsl_vector_complex_free(o->eval);
	if (o->eigen)
		gsl_eigen_nonsymm_free(o->eigen);
	free(o->dfdy);
	free(o->block);
	free(o->why);
	free(o);
}

void eng_ode_set_tolerance(eng_ode *o, double eps_rel)
{
	o->eps_rel = eps_rel;
}

/* The message a divergence leaves: the time, what went wrong, the state. */
static int diverged(eng_ode *o, double t, const double *y, const char *what)
{
	strbuf b;

	if (o->why)
		return -1;
	sb_init(&b);
	sb_printf(&b, "the model diverged at t=%.3f s: %s (", t, what);
	for (size_t i = 0; i < o->sys->dim; i++) {
		if (i)
			sb_add(&b, ", ");
		if (o->sys->names)
			sb_printf(&b, "%s=%.6g", o->sys->names[i], y[i]);
		else
			sb_printf(&b, "y%zu=%.6g", i, y[i]);
	}
	sb_add(&b, ")");
	o->why = sb_take(&b);
	return -1;
}

/* 0 if every state is finite and not absurdly large. */
static int blown_up(const eng_ode *o, const double *y)
{
	for (size_t i = 0; i < o->sys->dim; i++)
		if (!isfinite(y[i]) || fabs(y[i]) > BLOWN_UP * scale_of(o, i))
			return 1;
	return 0;
}

/* Stiff if some mode decays faster than an explicit step of h_max can
 * follow. Decided at each restart, from the Jacobian there. */
static void choose_stepper(eng_ode *o)
{
	size_t n = o->sys->dim;
	double fastest = 0;

	o->stiff = 0;
	if (!o->sys->jac)
		return;
	if (o->sys->jac(o->t0, o->y0, o->dfdy, o->dfdt, o->sys->params) != GSL_SUCCESS)
		return;
	if (n == 1) {
		fastest = -o->dfdy[0];
	} else if (n == 2) {
		/* In closed form: the events of a two-state model restart it
		 * twice a cycle, too often for a general eigensolver. */
		double tr = o->dfdy[0] + o->dfdy[3];
		double det = o->dfdy[0] * o->dfdy[3] - o->dfdy[1] * o->dfdy[2];
		double disc = tr * tr / 4 - det;

		fastest = disc > 0 ? -(tr / 2 - sqrt(disc)) : -tr / 2;
	} else {
		gsl_matrix_view a = gsl_matrix_view_array(o->dfdy, n, n);

		if (gsl_eigen_nonsymm(&a.matrix, o->eval, o->eigen) != GSL_SUCCESS)
			return;
		for (size_t i = 0; i < n; i++) {
			double re = GSL_REAL(gsl_vector_complex_get(o->eval, i));

			if (-re > fastest)
				fastest = -re;
		}
	}
	if (fastest * o->h_max > EXPLICIT_LIMIT)
		o->stiff = 1;
}

/*
 * The explicit step: Cash and Karp's embedded Runge-Kutta 4(5) pair (ACM
 * TOMS 16, 1990), the fifth-order result kept and the difference of the two
 * as its error. Written out here rather than called through GSL's rkck so
 * that its loops are compiled for the benches' two to four states and
 * unrolled (BY_DIM), and the copies GSL makes of the state and the rates on
 * the way in are saved: a sixth of the cost of the free bench's steps. The
 * arithmetic is GSL's own, operation for operation and in its order (the
 * same coefficients, each sum left to right), so every result is the same
 * to the last bit, as test_ode checks against GSL's stepper.
 */
#define CASH_KARP_ORDER 5 /* as GSL's rkck gives it for the step control */

static const double ck_c[] = { 1.0 / 5.0, 0.3, 3.0 / 5.0, 1.0, 7.0 / 8.0 }; /* stage times */
static const double ck_a2 = 1.0 / 5.0;
static const double ck_a3[] = { 3.0 / 40.0, 9.0 / 40.0 };
static const double ck_a4[] = { 0.3, -0.9, 1.2 };
static const double ck_a5[] = { -11.0 / 54.0, 2.5, -70.0 / 27.0, 35.0 / 27.0 };
static const double ck_a6[] = { 1631.0 / 55296.0, 175.0 / 512.0, 575.0 / 13824.0,
				44275.0 / 110592.0, 253.0 / 4096.0 };
/* the fifth-order weights (b2 and b5 are 0) */
static const double ck_b1 = 37.0 / 378.0, ck_b3 = 250.0 / 621.0, ck_b4 = 125.0 / 594.0,
		    ck_b6 = 512.0 / 1771.0;
/* fifth less fourth order: the error estimate (e2 is 0) */
static const double ck_e1 = 37.0 / 378.0 - 2825.0 / 27648.0,
		    ck_e3 = 250.0 / 621.0 - 18575.0 / 48384.0,
		    ck_e4 = 125.0 / 594.0 - 13525.0 / 55296.0, ck_e5 = -277.0 / 14336.0,
		    ck_e6 = 512.0 / 1771.0 - 0.25;

static inline __attribute__((always_inline)) int
cash_karp_n(eng_ode *o, double h, double *y, double *f, const size_t n)
{
	const double t = o->t0, *y0 = o->y0, *k1 = o->f0;
	double *k2 = o->k, *k3 = k2 + n, *k4 = k3 + n, *k5 = k4 + n, *k6 = k5 + n, *yt = k6 + n;
	int (*rhs)(double, const double *, double *, void *) = o->sys->rhs;
	void *p = o->sys->params;

	for (size_t i = 0; i < n; i++)
		yt[i] = y0[i] + ck_a2 * h * k1[i];
	if (rhs(t + ck_c[0] * h, yt, k2, p) != GSL_SUCCESS)
		return GSL_EBADFUNC;
	for (size_t i = 0; i < n; i++)
		yt[i] = y0[i] + h * (ck_a3[0] * k1[i] + ck_a3[1] * k2[i]);
	if (rhs(t + ck_c[1] * h, yt, k3, p) != GSL_SUCCESS)
		return GSL_EBADFUNC;
	for (size_t i = 0; i < n; i++)
		yt[i] = y0[i] + h * (ck_a4[0] * k1[i] + ck_a4[1] * k2[i] + ck_a4[2] * k3[i]);
	if (rhs(t + ck_c[2] * h, yt, k4, p) != GSL_SUCCESS)
		return GSL_EBADFUNC;
	for (size_t i = 0; i < n; i++)
		yt[i] = y0[i] + h * (ck_a5[0] * k1[i] + ck_a5[1] * k2[i] + ck_a5[2] * k3[i] +
				     ck_a5[3] * k4[i]);
	if (rhs(t + ck_c[3] * h, yt, k5, p) != GSL_SUCCESS)
		return GSL_EBADFUNC;
	for (size_t i = 0; i < n; i++)
		yt[i] = y0[i] + h * (ck_a6[0] * k1[i] + ck_a6[1] * k2[i] + ck_a6[2] * k3[i] +
				     ck_a6[3] * k4[i] + ck_a6[4] * k5[i]);
	if (rhs(t + ck_c[4] * h, yt, k6, p) != GSL_SUCCESS)
		return GSL_EBADFUNC;
	for (size_t i = 0; i < n; i++)
		y[i] = y0[i] + h * (ck_b1 * k1[i] + ck_b3 * k3[i] + ck_b4 * k4[i] + ck_b6 * k6[i]);
	if (rhs(t + h, y, f, p) != GSL_SUCCESS)
		return GSL_EBADFUNC;
	for (size_t i = 0; i < n; i++)
		o->err[i] = h * (ck_e1 * k1[i] + ck_e3 * k3[i] + ck_e4 * k4[i] + ck_e5 * k5[i] +
				 ck_e6 * k6[i]);
	return GSL_SUCCESS;
}

static int cash_karp(eng_ode *o, double h, double *y, double *f)
{
	int st = GSL_SUCCESS;

#define CASH_KARP(d) st = cash_karp_n(o, h, y, f, d)
	BY_DIM(o->sys->dim, CASH_KARP)
#undef CASH_KARP
	return st;
}

/* One step of length h from (t0, y0, f0) into y, f, with its error in
 * o->err. */
static int try_step(eng_ode *o, double h, double *y, double *f)
{
	o->nsteps++;
	if (!o->stiff)
		return cash_karp(o, h, y, f);
	memcpy(y, o->y0, o->sys->dim * sizeof *y);
	return gsl_odeiv2_step_apply(o->impl, o->t0, h, y, o->err, o->f0, f, &o->gsys);
}

static int ode_restart(eng_ode *o, double t, const double *y)
{
	if (!(o->h_max_next > 0 && isfinite(o->h_max_next))) {
		char *what = xasprintf("its longest step, %g s, is not a positive time", o->h_max_next);

		diverged(o, t, y, what);
		free(what);
		return -1;
	}
	o->t0 = t;
	memcpy(o->y0, y, o->sys->dim * sizeof *y);
	o->ahead = 0;
	o->h_max = o->h_max_next;
	o->inv_h_max = 1 / o->h_max;
	if (!(o->h > 0) || o->h > o->h_max)
		o->h = o->h_max;
	if (blown_up(o, o->y0))
		return diverged(o, t, o->y0, "the state is no longer finite");
	if (o->sys->rhs(t, o->y0, o->f0, o->sys->params) != GSL_SUCCESS || blown_up(o, o->f0))
		return diverged(o, t, o->y0, "its equations gave no finite rate of change");
	choose_stepper(o);
	/* Single-step methods keep only scratch between steps; reset where
	 * the state jumps, not on every step. cash_karp() keeps none. */
	if (o->stiff) {
		gsl_odeiv2_step_reset(o->impl);
		o->order = gsl_odeiv2_step_order(o->impl);
	} else {
		o->order = CASH_KARP_ORDER;
	}
	return 0;
}

int eng_ode_set(eng_ode *o, long tick, const double *y)
{
	/* A cut that diverged in itself is news to the user: the change after
	 * it is not made, and advancing reports the divergence (a change after
	 * that, from the last good state, may mend it). */
	if (o->cut_failed) {
		o->cut_failed = 0;
		return -1;
	}
	free(o->why);
	o->why = NULL;
	o->done = tick;
	o->zero_events = 0;
	return ode_restart(o, (double)tick * o->dt, y);
}

const char *eng_ode_failure(const eng_ode *o)
{
	return o->why;
}

void eng_ode_set_step(eng_ode *o, double h_max)
{
	o->h_max_next = h_max;
}

long eng_ode_tick(const eng_ode *o)
{
	return o->done;
}

unsigned long eng_ode_steps(const eng_ode *o)
{
	return o->nsteps;
}

unsigned long eng_ode_rejected(const eng_ode *o)
{
	return o->nrejected;
}

int eng_ode_stiff(const eng_ode *o)
{
	return o->stiff;
}

/* The step's error against the tolerance, measured as GSL's scaled control
 * does: D_i = eps (scale_i + |y_i|), r = max |err_i| / D_i. Infinite when
 * the state stopped being finite or blew up past its bound. A step already
 * at h_max that passes needs no exact ratio (it cannot grow): then 0, with
 * no division, which at the free bench's 20,000 times real time is a tenth
 * of the time the driver takes. */
static double error_ratio(const eng_ode *o, const double *y, int at_max)
{
	double r = 0;
	int fails = 0;

	for (size_t i = 0; i < o->sys->dim; i++) {
		double sc = scale_of(o, i), a = fabs(y[i]);

		if (!(a <= BLOWN_UP * sc))
			return INFINITY; /* NaN too */
		if (fabs(o->err[i]) > 1.1 * allowed(o, i, a))
			fails = 1;
	}
	if (at_max && !fails)
		return 0;
	for (size_t i = 0; i < o->sys->dim; i++) {
		double e = fabs(o->err[i]) / allowed(o, i, y[i]);

		if (e > r)
			r = e;
	}
	return r;
}

/* The cubic Hermite interpolant of the step ahead, in s = (t - t0) / h:
 * y0 + s (h f0 + s ((3 (y1 - y0) - h (2 f0 + f1)) + s (2 (y0 - y1) + h (f0 +
 * f1)))). Its coefficients are worked out once a step, so that a sample at
 * every tick costs three multiply-adds a state. */
static void fit_cubic(eng_ode *o)
{
	double h = o->t1 - o->t0;

	/* most steps are h_max long: keep its division from every step */
	o->inv_h = h == o->h_max ? o->inv_h_max : h > 0 ? 1 / h : 0;
	for (size_t i = 0; i < o->sys->dim; i++) {
		double *c = o->cubic + 4 * i, dy = o->y1[i] - o->y0[i];

		c[0] = o->y0[i];
		c[1] = h * o->f0[i];
		c[2] = 3 * dy - h * (2 * o->f0[i] + o->f1[i]);
		c[3] = -2 * dy + h * (o->f0[i] + o->f1[i]);
	}
}

static void hermite(const eng_ode *o, double t, double *y)
{
	double s = (t - o->t0) * o->inv_h;

	for (size_t i = 0; i < o->sys->dim; i++) {
		const double *c = o->cubic + 4 * i;

		y[i] = c[0] + s * (c[1] + s * (c[2] + s * c[3]));
	}
}

/* An implicit step may stride across a transient many times faster than
 * itself and still land exactly, but the cubic between its ends cannot
 * follow an exponential that dies inside it, and the instruments read that
 * cubic every tick. So a stiff step is also held to a second test: a step
 * straight to its midpoint must agree with the cubic there. While a fast
 * mode is alive this keeps the steps short; once it has died they grow. */
static double interpolation_ratio(eng_ode *o, double h)
{
	size_t n = o->sys->dim;
	double *mid = o->work, r = 0;

	o->t1 = o->t0 + h;
	fit_cubic(o);
	hermite(o, o->t0 + h / 2, o->mid);
	if (try_step(o, h / 2, mid, o->fmid) != GSL_SUCCESS)
		return INFINITY;
	for (size_t i = 0; i < n; i++) {
		double e = fabs(mid[i] - o->mid[i]) / allowed(o, i, mid[i]);

		if (!isfinite(e))
			return INFINITY;
		if (e > r)
			r = e;
	}
	return r;
}

/* The next step from t0 whose error passes the test, into t1/y1/f1, and the
 * length of the step after it in o->h. The rule is GSL's
 * (gsl_odeiv2_control_hadjust): over 1.1 the step is taken again, shorter
 * by 0.9 r^(-1/q) but not below a fifth; under 0.5 the next one may be
 * longer by 0.9 r^(-1/(q+1)), at most 5 times. Written out here so that a
 * step already at h_max costs no pow(). */
static int step_ahead(eng_ode *o)
{
	for (int tries = 0;; tries++) {
		double h = o->h < o->h_max ? o->h : o->h_max, hh, r = 0, q = o->order;
		int st = try_step(o, h, o->y1, o->f1);

		if (st == GSL_SUCCESS && !isfinite(r = error_ratio(o, o->y1, h >= o->h_max)))
			st = GSL_EBADFUNC;
		if (st == GSL_SUCCESS && r <= 1.1 && o->stiff) {
			double ri = interpolation_ratio(o, h);

			if (!isfinite(ri)) {
				st = GSL_EBADFUNC;
			} else if (ri > r) {
				/* the cubic's error goes as h^4 */
				r = ri;
				q = 3;
			}
		}
		if (st == GSL_SUCCESS && r <= 1.1) {
			o->t1 = o->t0 + h;
			if (r < 0.5 && h < o->h_max) {
				double grow = r > 0 ? 0.9 * pow(r, -1 / (q + 1)) : 5;

				hh = h * (grow > 5 ? 5 : grow);
				o->h = hh < o->h_max ? hh : o->h_max;
			} else {
				o->h = h;
			}
			return 0;
		}
		if (st == GSL_SUCCESS) {
			double shrink = 0.9 * pow(r, -1 / q);

			hh = h * (shrink < 0.2 ? 0.2 : shrink);
		} else {
			/* No finite result: much too long a step, or a
			 * model that really blows up - a shorter step tells. */
			hh = h / 10;
		}
		o->nrejected++;
		o->h = hh;
		if (hh < ENG_ODE_H_MIN || tries >= MAX_TRIES) {
			char *what;

			if (st == GSL_SUCCESS)
				what = xasprintf("even a step of %.3g s could not keep its error "
						 "within the tolerance",
						 h);
			else
				what = xasprintf("its state stops being finite (or passes %g times "
						 "its scale) even over %.3g s",
						 BLOWN_UP, h);
			diverged(o, o->t0, o->y0, what);
			free(what);
			return -1;
		}
	}
}

static double guard_at(eng_ode *o, double t)
{
	hermite(o, t, o->work);
	return o->sys->guard(t, o->work, o->sys->params);
}

/* The guard went negative during the step ahead: find where (Illinois). */
static double locate(eng_ode *o)
{
	double a = o->t0, b = o->t1;
	double ga = o->sys->guard(a, o->y0, o->sys->params);
	double gb = o->sys->guard(b, o->y1, o->sys->params);
	int side = 0;

	if (ga <= 0)
		return a;
	for (int i = 0; i < 60 && b - a > 1e-13; i++) {
		double c = (a * gb - b * ga) / (gb - ga);
		double gc;

		if (!(c > a && c < b))
			c = 0.5 * (a + b);
		gc = guard_at(o, c);
		if (gc < 0) {
			b = c;
			gb = gc;
			if (side == -1)
				ga /= 2;
			side = -1;
		} else {
			a = c;
			ga = gc;
			if (side == 1)
				gb /= 2;
			side = 1;
		}
	}
	return b;
}

/* The step ahead, shortened to end on an event if its guard goes
 * negative inside it. */
static int plan_step(eng_ode *o)
{
	double te;

	if (step_ahead(o))
		return -1;
	fit_cubic(o);
	o->ahead = 1;
	o->pending = 0;
	if (!o->sys->guard || o->sys->guard(o->t1, o->y1, o->sys->params) >= 0) {
		o->zero_events = 0;
		return 0;
	}
	/* The event fires once the ticks before it are out. */
	te = locate(o);
	o->pending = 1;
	if (te - o->t0 > 1e-12) {
		o->t1 = te;
		/* Shorter than a step that passed the control: no test. */
		if (try_step(o, te - o->t0, o->y1, o->f1) != GSL_SUCCESS || blown_up(o, o->y1))
			return diverged(o, o->t0, o->y0, "the state is no longer finite");
		fit_cubic(o);
		o->zero_events = 0;
	} else {
		o->t1 = o->t0;
		memcpy(o->y1, o->y0, o->sys->dim * sizeof(double));
		memcpy(o->f1, o->f0, o->sys->dim * sizeof(double));
		if (++o->zero_events > 100)
			return diverged(o, o->t0, o->y0,
					"its events fire over and over without time moving");
	}
	return 0;
}

/* The ticks of the step ahead up to upto_tick, each from the cubic, as
 * hermite() has it. Run every tick, so the driver's fields are read once
 * into locals: the compiler cannot know that sample() leaves them alone. */
static inline __attribute__((always_inline)) void
emit_n(eng_ode *o, long upto_tick, double t_end, eng_sample_fn *sample, void *ctx, const size_t n)
{
	const double *restrict c = o->cubic;
	const double t0 = o->t0, inv_h = o->inv_h, dt = o->dt;
	double *restrict y = o->work;

	for (long k = o->done + 1; k <= upto_tick; k++) {
		double t = (double)k * dt, s;

		if (t > t_end)
			break;
		s = (t - t0) * inv_h;
		for (size_t i = 0; i < n; i++)
			y[i] = c[4 * i] + s * (c[4 * i + 1] + s * (c[4 * i + 2] + s * c[4 * i + 3]));
		o->done = k;
		if (sample)
			sample(ctx, k, y);
	}
}

static void emit(eng_ode *o, long upto_tick, double t_end, eng_sample_fn *sample, void *ctx)
{
#define EMIT(d) emit_n(o, upto_tick, t_end, sample, ctx, d)
	BY_DIM(o->sys->dim, EMIT)
#undef EMIT
}

static int advance(eng_ode *o, long ticks, eng_sample_fn *sample, void *ctx)
{
	long target = o->done + ticks;

	if (o->why)
		return -1;
	while (o->done < target) {
		if (!o->ahead && plan_step(o))
			return -1;
		if (o->t1 > o->t0)
			emit(o, target, o->t1, sample, ctx);
		if ((double)(o->done + 1) * o->dt <= o->t1)
			break; /* the caller's target falls inside this step */
		if (o->pending) {
			memcpy(o->work, o->y1, o->sys->dim * sizeof(double));
			if (o->sys->event)
				o->sys->event(o->t1, o->work, o->sys->params);
			if (ode_restart(o, o->t1, o->work))
				return -1;
		} else {
			/* Every tick of this step is out: its end is the next
			 * grid point (the buffers trade places: no copy). */
			double *y0 = o->y0, *f0 = o->f0;

			o->t0 = o->t1;
			o->y0 = o->y1;
			o->f0 = o->f1;
			o->y1 = y0;
			o->f1 = f0;
			o->ahead = 0;
		}
	}
	return 0;
}

int eng_ode_advance(eng_ode *o, long ticks, eng_sample_fn *sample, void *ctx, char **cause)
{
	if (advance(o, ticks, sample, ctx) == 0)
		return 0;
	*cause = xstrdup(o->why);
	return -1;
}

int eng_ode_cut(eng_ode *o, double *y)
{
	double t = (double)o->done * o->dt;

	o->cut_failed = 0;
	if (o->why) {
		memcpy(y, o->y0, o->sys->dim * sizeof *y);
		return 1;
	}
	if (fabs(t - o->t0) < 1e-12) {
		memcpy(y, o->y0, o->sys->dim * sizeof *y);
		return 0;
	}
	/* Shorter than the step ahead, which passed the control. */
	if (try_step(o, t - o->t0, y, o->f1) != GSL_SUCCESS || blown_up(o, y)) {
		diverged(o, o->t0, o->y0, "the state is no longer finite");
		memcpy(y, o->y0, o->sys->dim * sizeof *y);
		o->cut_failed = 1;
		return -1;
	}
	return ode_restart(o, t, y);
}
