/* engine/ode.c - see ode.h for the design. */
#include "ode.h"

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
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
	const eng_system *sys;
	gsl_odeiv2_system gsys;
	gsl_odeiv2_step *expl, *impl, *step; /* step: the one in use */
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
	double *cubic, inv_h; /* the interpolant of the step ahead, by powers of s */
	double inv_h_max;
	double *mid, *fmid;   /* a stiff step's midpoint: the cubic there, a rate */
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

eng_ode *eng_ode_new(const eng_system *sys, double h_max, double dt)
{
	eng_ode *o = xcalloc(1, sizeof *o);
	size_t n = sys->dim;

	o->sys = sys;
	o->gsys = (gsl_odeiv2_system){ sys->rhs, sys->jac, n, sys->params };
	o->expl = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rkck, n);
	o->eps_rel = ENG_ODE_EPS_REL;
	if (sys->jac) {
		o->impl = gsl_odeiv2_step_alloc(gsl_odeiv2_step_bsimp, n);
		o->eval = gsl_vector_complex_alloc(n);
		o->eigen = gsl_eigen_nonsymm_alloc(n);
		o->dfdy = xcalloc(n * n + n, sizeof(double));
		o->dfdt = o->dfdy + n * n;
	}
	if (!o->expl || (sys->jac && (!o->impl || !o->eval || !o->eigen))) {
		eng_ode_free(o);
		return NULL;
	}
	o->step = o->expl;
	o->h_max = o->h_max_next = o->h = h_max;
	o->dt = dt;
	o->y0 = xcalloc(12 * n, sizeof(double));
	o->f0 = o->y0 + n;
	o->y1 = o->y0 + 2 * n;
	o->f1 = o->y0 + 3 * n;
	o->work = o->y0 + 4 * n;
	o->err = o->y0 + 5 * n;
	o->cubic = o->y0 + 6 * n;
	o->mid = o->y0 + 10 * n;
	o->fmid = o->y0 + 11 * n;
	return o;
}

void eng_ode_free(eng_ode *o)
{
	if (!o)
		return;
	if (o->expl)
		gsl_odeiv2_step_free(o->expl);
	if (o->impl)
		gsl_odeiv2_step_free(o->impl);
	if (o->eval)
		gsl_vector_complex_free(o->eval);
	if (o->eigen)
		gsl_eigen_nonsymm_free(o->eigen);
	free(o->dfdy);
	free(o->y0);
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

	o->step = o->expl;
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
		o->step = o->impl;
}

/* One step of length h from (t0, y0, f0) into y, f, with its error in
 * o->err. */
static int try_step(eng_ode *o, double h, double *y, double *f)
{
	int st;

	memcpy(y, o->y0, o->sys->dim * sizeof *y);
	st = gsl_odeiv2_step_apply(o->step, o->t0, h, y, o->err, o->f0, f, &o->gsys);
	o->nsteps++;
	return st;
}

static int ode_restart(eng_ode *o, double t, const double *y)
{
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
	 * the state jumps, not on every step. */
	gsl_odeiv2_step_reset(o->step);
	o->order = gsl_odeiv2_step_order(o->step);
	return 0;
}

void eng_ode_set(eng_ode *o, long tick, const double *y)
{
	free(o->why);
	o->why = NULL;
	o->done = tick;
	o->zero_events = 0;
	ode_restart(o, (double)tick * o->dt, y);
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
	return o->step == o->impl && o->impl;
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
		if (st == GSL_SUCCESS && r <= 1.1 && o->step == o->impl) {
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

static void emit(eng_ode *o, long upto_tick, double t_end, eng_sample_fn *sample, void *ctx)
{
	while (o->done < upto_tick) {
		long k = o->done + 1;
		double t = (double)k * o->dt;

		if (t > t_end)
			break;
		hermite(o, t, o->work);
		o->done = k;
		if (sample)
			sample(ctx, k, o->work);
	}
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
			 * grid point. */
			o->t0 = o->t1;
			memcpy(o->y0, o->y1, o->sys->dim * sizeof(double));
			memcpy(o->f0, o->f1, o->sys->dim * sizeof(double));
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

	if (o->why) {
		memcpy(y, o->y0, o->sys->dim * sizeof *y);
		return -1;
	}
	if (fabs(t - o->t0) < 1e-12) {
		memcpy(y, o->y0, o->sys->dim * sizeof *y);
		return 0;
	}
	/* Shorter than the step ahead, which passed the control. */
	if (try_step(o, t - o->t0, y, o->f1) != GSL_SUCCESS || blown_up(o, y)) {
		diverged(o, o->t0, o->y0, "the state is no longer finite");
		memcpy(y, o->y0, o->sys->dim * sizeof *y);
		return -1;
	}
	return ode_restart(o, t, y);
}
