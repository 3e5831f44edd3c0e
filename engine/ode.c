/* engine/ode.c - see ode.h for the design. */
#include "ode.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <string.h>

#include "util.h"

struct eng_ode {
	eng_system sys;
	gsl_odeiv2_system gsys;
	gsl_odeiv2_step *step;
	double h, h_next, dt;
	long done; /* last tick whose sample was given out */
	/* grid point: the exact state at t0 */
	double t0, *y0, *f0;
	/* the step ahead, when valid: t0 + h -> t1 */
	int ahead, pending; /* pending: the step ahead ends on an event */
	double t1, *y1, *f1;
	double *work, *err;
	unsigned long nsteps;
};

eng_ode *eng_ode_new(const eng_system *sys, const gsl_odeiv2_step_type *type, double h,
		     double dt)
{
	eng_ode *o = xcalloc(1, sizeof *o);
	size_t n = sys->dim;

	o->sys = *sys;
	o->gsys = (gsl_odeiv2_system){ sys->rhs, sys->jac, n, sys->params };
	o->step = gsl_odeiv2_step_alloc(type, n);
	if (!o->step) {
		free(o);
		return NULL;
	}
	o->h = o->h_next = h;
	o->dt = dt;
	o->y0 = xcalloc(6 * n, sizeof(double));
	o->f0 = o->y0 + n;
	o->y1 = o->y0 + 2 * n;
	o->f1 = o->y0 + 3 * n;
	o->work = o->y0 + 4 * n;
	o->err = o->y0 + 5 * n;
	return o;
}

void eng_ode_free(eng_ode *o)
{
	if (!o)
		return;
	gsl_odeiv2_step_free(o->step);
	free(o->y0);
	free(o);
}

static int finite_all(const double *y, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(y[i]))
			return 0;
	return 1;
}

/* One exact step from (t0, y0, f0) of length h into y, f. */
static int ode_step(eng_ode *o, double h, double *y, double *f)
{
	int st;

	memcpy(y, o->y0, o->sys.dim * sizeof *y);
	st = gsl_odeiv2_step_apply(o->step, o->t0, h, y, o->err, o->f0, f, &o->gsys);
	o->nsteps++;
	if (st == GSL_SUCCESS && !finite_all(y, o->sys.dim))
		st = GSL_EBADFUNC;
	return st;
}

static int ode_restart(eng_ode *o, double t, const double *y)
{
	int st;

	o->t0 = t;
	memcpy(o->y0, y, o->sys.dim * sizeof *y);
	o->ahead = 0;
	/* Single-step methods keep nothing between steps but some scratch;
	 * reset only where the state jumps, not on every step. */
	gsl_odeiv2_step_reset(o->step);
	o->h = o->h_next;
	st = o->sys.rhs(t, o->y0, o->f0, o->sys.params);
	if (st == GSL_SUCCESS && !finite_all(o->f0, o->sys.dim))
		st = GSL_EBADFUNC;
	return st;
}

void eng_ode_set(eng_ode *o, long tick, const double *y)
{
	o->done = tick;
	ode_restart(o, (double)tick * o->dt, y);
}

void eng_ode_set_step(eng_ode *o, double h)
{
	o->h_next = h;
}

long eng_ode_tick(const eng_ode *o)
{
	return o->done;
}

unsigned long eng_ode_steps(const eng_ode *o)
{
	return o->nsteps;
}

/* Cubic Hermite interpolant of the step ahead (or of t0 -> t1 generally). */
static void hermite(const eng_ode *o, double t, double *y)
{
	double h = o->t1 - o->t0, s = (t - o->t0) / h;
	double s2 = s * s, s3 = s2 * s;
	double a = 2 * s3 - 3 * s2 + 1, b = (s3 - 2 * s2 + s) * h;
	double c = -2 * s3 + 3 * s2, d = (s3 - s2) * h;

	for (size_t i = 0; i < o->sys.dim; i++)
		y[i] = a * o->y0[i] + b * o->f0[i] + c * o->y1[i] + d * o->f1[i];
}

static double guard_at(eng_ode *o, double t)
{
	hermite(o, t, o->work);
	return o->sys.guard(t, o->work, o->sys.params);
}

/* The guard went negative during the step ahead: find where (Illinois). */
static double locate(eng_ode *o)
{
	double a = o->t0, b = o->t1;
	double ga = o->sys.guard(a, o->y0, o->sys.params);
	double gb = o->sys.guard(b, o->y1, o->sys.params);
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

int eng_ode_advance(eng_ode *o, long ticks, eng_sample_fn *sample, void *ctx)
{
	long target = o->done + ticks;
	int st, zero_events = 0;

	while (o->done < target) {
		if (!o->ahead) {
			o->t1 = o->t0 + o->h;
			st = ode_step(o, o->h, o->y1, o->f1);
			if (st != GSL_SUCCESS)
				return st;
			o->ahead = 1;
			o->pending = 0;
			if (o->sys.guard && o->sys.guard(o->t1, o->y1, o->sys.params) < 0) {
				/* Shorten the step so that it ends exactly on the
				 * event; the event fires once its ticks are out. */
				double te = locate(o);

				o->pending = 1;
				if (te - o->t0 > 1e-12) {
					o->t1 = te;
					st = ode_step(o, te - o->t0, o->y1, o->f1);
					if (st != GSL_SUCCESS)
						return st;
					zero_events = 0;
				} else {
					o->t1 = o->t0;
					memcpy(o->y1, o->y0, o->sys.dim * sizeof(double));
					memcpy(o->f1, o->f0, o->sys.dim * sizeof(double));
					if (++zero_events > 100)
						return GSL_EMAXITER;
				}
			}
		}
		if (o->t1 > o->t0)
			emit(o, target, o->t1, sample, ctx);
		if ((double)(o->done + 1) * o->dt <= o->t1)
			break; /* the caller's target falls inside this step */
		if (o->pending) {
			memcpy(o->work, o->y1, o->sys.dim * sizeof(double));
			if (o->sys.event)
				o->sys.event(o->t1, o->work, o->sys.params);
			st = ode_restart(o, o->t1, o->work);
			if (st != GSL_SUCCESS)
				return st;
		} else {
			/* Every tick of this step is out: its end is the next
			 * grid point. */
			o->t0 = o->t1;
			memcpy(o->y0, o->y1, o->sys.dim * sizeof(double));
			memcpy(o->f0, o->f1, o->sys.dim * sizeof(double));
			o->ahead = 0;
			o->h = o->h_next;
		}
	}
	return GSL_SUCCESS;
}

int eng_ode_cut(eng_ode *o, double *y)
{
	double t = (double)o->done * o->dt;
	int st;

	if (fabs(t - o->t0) < 1e-12) {
		memcpy(y, o->y0, o->sys.dim * sizeof *y);
		return GSL_SUCCESS;
	}
	st = ode_step(o, t - o->t0, y, o->f1);
	if (st != GSL_SUCCESS)
		return st;
	return ode_restart(o, t, y);
}
