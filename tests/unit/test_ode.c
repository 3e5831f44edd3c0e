/*
 * tests/unit/test_ode.c - the integrator against closed-form solutions:
 * harmonic and damped oscillators sampled at every tick, the independence of
 * results from how time is chopped into advance() calls, event location in
 * free fall, and a Coulomb-damped oscillator's linear decay and stop.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/ode.h"
#include "check.h"

#define DT 0.001

typedef struct osc {
	double w, zeta, mu; /* natural frequency, damping ratio, Coulomb accel */
	int mode;           /* for the Coulomb case */
	double max_err, t_last;
	double *keep; /* samples, by tick */
	long nkeep;
} osc;

static int osc_rhs(double t, const double y[], double f[], void *p)
{
	osc *o = p;

	(void)t;
	f[0] = y[1];
	f[1] = -o->w * o->w * y[0] - 2 * o->zeta * o->w * y[1] - o->mu * o->mode;
	if (o->mu > 0 && o->mode == 0)
		f[0] = f[1] = 0;
	return GSL_SUCCESS;
}

static double osc_guard(double t, const double y[], void *p)
{
	osc *o = p;

	(void)t;
	return o->mode == 0 ? 1 : o->mode * y[1];
}

static void osc_event(double t, double y[], void *p)
{
	osc *o = p;
	double acc = -o->w * o->w * y[0];

	(void)t;
	y[1] = 0;
	o->mode = fabs(acc) <= o->mu ? 0 : acc > 0 ? 1 : -1;
}

static void damped_sample(void *ctx, long tick, const double *y)
{
	osc *o = ctx;
	double t = tick * DT, wd = o->w * sqrt(1 - o->zeta * o->zeta);
	double lam = o->zeta * o->w;
	/* y(0) = 1, y'(0) = 0 */
	double want = exp(-lam * t) * (cos(wd * t) + lam / wd * sin(wd * t));
	double err = fabs(y[0] - want);

	if (err > o->max_err)
		o->max_err = err;
	if (o->keep && tick < o->nkeep)
		o->keep[tick] = y[0];
}

static void test_oscillator(double w, double zeta, double steps_per_period,
			    const gsl_odeiv2_step_type *T, const char *name, double tol)
{
	osc o = { .w = w, .zeta = zeta };
	eng_system sys = { 2, osc_rhs, NULL, NULL, NULL, &o };
	double y[2] = { 1, 0 };
	eng_ode *ode = eng_ode_new(&sys, T, 2 * M_PI / w / steps_per_period, DT);

	eng_ode_set(ode, 0, y);
	eng_ode_advance(ode, 20000, damped_sample, &o);
	check(o.max_err < tol, "%s w=%g zeta=%g, %g steps a period: every tick of 20 s within %g "
			       "of the closed form (max error %.2e)",
	      name, w, zeta, steps_per_period, tol, o.max_err);
	eng_ode_free(ode);
}

/* The same steps whatever the chunks: results bit for bit the same. */
static void test_chopping(void)
{
	enum { N = 7000 };
	osc a = { .w = 37, .zeta = 0.01 }, b = a;
	eng_system sa = { 2, osc_rhs, NULL, NULL, NULL, &a }, sb = { 2, osc_rhs, NULL, NULL, NULL, &b };
	double y[2] = { 1, 0 };
	eng_ode *oa = eng_ode_new(&sa, gsl_odeiv2_step_rkf45, 0.0043, DT);
	eng_ode *ob = eng_ode_new(&sb, gsl_odeiv2_step_rkf45, 0.0043, DT);
	long done = 0;
	int same = 1;

	a.keep = calloc(N + 1, sizeof(double));
	b.keep = calloc(N + 1, sizeof(double));
	a.nkeep = b.nkeep = N + 1;
	eng_ode_set(oa, 0, y);
	eng_ode_set(ob, 0, y);
	eng_ode_advance(oa, N, damped_sample, &a);
	srand(7);
	while (done < N) {
		long k = 1 + rand() % 37;

		if (done + k > N)
			k = N - done;
		eng_ode_advance(ob, k, damped_sample, &b);
		done += k;
	}
	for (long i = 1; i <= N; i++)
		if (a.keep[i] != b.keep[i])
			same = 0;
	check(same, "samples identical whether advanced in one call or in random chunks");
	check(eng_ode_tick(ob) == N, "tick count after chunks is %d (got %ld)", N, eng_ode_tick(ob));
	free(a.keep);
	free(b.keep);
	eng_ode_free(oa);
	eng_ode_free(ob);
}

/* Free fall from 1 m: the floor (y = 0) is met at sqrt(2/g). */
typedef struct fall {
	double t_hit;
	int hits;
} fall;

static int fall_rhs(double t, const double y[], double f[], void *p)
{
	(void)t;
	(void)p;
	f[0] = y[1];
	f[1] = -9.81;
	return GSL_SUCCESS;
}

static double fall_guard(double t, const double y[], void *p)
{
	(void)t;
	(void)p;
	return y[0];
}

static void fall_event(double t, double y[], void *p)
{
	fall *f = p;

	if (!f->hits++)
		f->t_hit = t;
	y[0] = 0;
	y[1] = -y[1]; /* a perfect bounce */
}

static void test_event(void)
{
	fall f = { 0 };
	eng_system sys = { 2, fall_rhs, NULL, fall_guard, fall_event, &f };
	double y[2] = { 1, 0 };
	eng_ode *o = eng_ode_new(&sys, gsl_odeiv2_step_rk8pd, 0.01, DT);

	eng_ode_set(o, 0, y);
	eng_ode_advance(o, 1500, NULL, NULL);
	check_abs(f.t_hit, sqrt(2 / 9.81), 1e-9, "free fall meets the floor at sqrt(2h/g)");
	check(f.hits == 2, "a perfect bounce meets it again by 1.5 s (%d hits)", f.hits);
	eng_ode_free(o);
}

/* x'' + w^2 x = -mu sgn(x'): each half cycle lasts pi/w and takes 2 mu/w^2
 * off the amplitude; the mass stops once |x| <= mu/w^2. */
typedef struct peaks {
	osc *o;
	double prev;
} peaks;

static void coulomb_sample(void *ctx, long tick, const double *y)
{
	peaks *p = ctx;

	(void)tick;
	(void)y;
	p->prev = y[0];
}

static void test_coulomb(void)
{
	osc o = { .w = 10, .zeta = 0, .mu = 1.7, .mode = -1 };
	eng_system sys = { 2, osc_rhs, NULL, osc_guard, osc_event, &o };
	double y[2] = { 1, 0 }, band = o.mu / (o.w * o.w);
	eng_ode *ode = eng_ode_new(&sys, gsl_odeiv2_step_rkf45, 2 * M_PI / o.w / 40, DT);
	peaks p = { .o = &o };
	/* Turning points: amplitude 1, then 1 - 2*band each half cycle. */
	double want_final;
	int k;

	eng_ode_set(ode, 0, y);
	eng_ode_advance(ode, 10000, coulomb_sample, &p);
	/* the number of half cycles before |x| falls within the band */
	for (k = 0; 1 - 2 * k * band > band; k++)
		;
	want_final = (k % 2 ? -1 : 1) * (1 - 2 * k * band);
	check(o.mode == 0, "the Coulomb oscillator comes to rest (mode %d)", o.mode);
	check_abs(p.prev, want_final, 2e-5,
		  "it stops where the closed form says (amplitude falls 2 mu/w^2 a half cycle)");
	check(fabs(p.prev) <= band + 1e-9, "rest position inside the dead band +-mu/w^2");
	eng_ode_free(ode);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_oscillator(37, 0, 40, gsl_odeiv2_step_rkf45, "rkf45", 1e-4);
	test_oscillator(37, 0.05, 40, gsl_odeiv2_step_rkf45, "rkf45", 1e-5);
	test_oscillator(37, 0.008, 32, gsl_odeiv2_step_rkf45, "rkf45", 1e-4);
	test_oscillator(120, 0.2, 40, gsl_odeiv2_step_rkf45, "rkf45", 1e-5);
	test_oscillator(3, 0.008, 40, gsl_odeiv2_step_rk8pd, "rk8pd", 1e-5);
	test_oscillator(37, 0, 40, gsl_odeiv2_step_rk8pd, "rk8pd", 1e-5);
	test_chopping();
	test_event();
	test_coulomb();
	return check_done();
}
