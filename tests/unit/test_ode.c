/*
 * tests/unit/test_ode.c - the integrator against closed-form solutions:
 * harmonic and damped oscillators sampled at every tick, the independence of
 * results from how time is chopped into advance() calls, event location in
 * free fall, and a Coulomb-damped oscillator's linear decay and stop.
 */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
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

/* Samples at every tick within tol of the closed form, over 20 s; the
 * longest step is a period over steps_per_period, the error control picks
 * the rest. */
static void test_oscillator(double w, double zeta, double steps_per_period, double eps, double tol)
{
	osc o = { .w = w, .zeta = zeta };
	eng_system sys = { 2, osc_rhs, NULL, NULL, NULL, &o, NULL, NULL };
	double y[2] = { 1, 0 };
	eng_ode *ode = eng_ode_new(&sys, 2 * M_PI / w / steps_per_period, DT);
	char *cause = NULL;
	int rc;

	if (eps > 0)
		eng_ode_set_tolerance(ode, eps);
	eng_ode_set(ode, 0, y);
	rc = eng_ode_advance(ode, 20000, damped_sample, &o, &cause);
	check(rc == 0 && o.max_err<tol,
				   "w=%g zeta=%g, steps up to a period/%g, tolerance %g: every "
				   "tick of 20 s within %g "
				   "of the closed form (max error %.2e)",
				   w, zeta, steps_per_period, eps> 0
		  ? eps
		  : ENG_ODE_EPS_REL,
	      tol, o.max_err);
	eng_ode_free(ode);
	free(cause);
}

/* The same steps whatever the chunks: results bit for bit the same. */
static void test_chopping(void)
{
	enum { N = 7000 };
	osc a = { .w = 37, .zeta = 0.01 }, b = a;
	eng_system sa = { 2, osc_rhs, NULL, NULL, NULL, &a, NULL, NULL };
	eng_system sb = { 2, osc_rhs, NULL, NULL, NULL, &b, NULL, NULL };
	double y[2] = { 1, 0 };
	eng_ode *oa = eng_ode_new(&sa, 0.0043, DT);
	eng_ode *ob = eng_ode_new(&sb, 0.0043, DT);
	char *cause = NULL;
	long done = 0;
	int same = 1;

	a.keep = calloc(N + 1, sizeof(double));
	b.keep = calloc(N + 1, sizeof(double));
	a.nkeep = b.nkeep = N + 1;
	eng_ode_set(oa, 0, y);
	eng_ode_set(ob, 0, y);
	eng_ode_advance(oa, N, damped_sample, &a, &cause);
	srand(7);
	while (done < N) {
		long k = 1 + rand() % 37;

		if (done + k > N)
			k = N - done;
		eng_ode_advance(ob, k, damped_sample, &b, &cause);
		done += k;
	}
	for (long i = 1; i <= N; i++)
		if (a.keep[i] != b.keep[i])
			same = 0;
	check(same, "samples identical whether advanced in one call or in random chunks");
	check(eng_ode_tick(ob) == N, "tick count after chunks is %d (got %ld)", N,
	      eng_ode_tick(ob));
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
	eng_system sys = { 2, fall_rhs, NULL, fall_guard, fall_event, &f, NULL, NULL };
	double y[2] = { 1, 0 };
	eng_ode *o = eng_ode_new(&sys, 0.01, DT);
	char *cause = NULL;

	eng_ode_set(o, 0, y);
	eng_ode_advance(o, 1500, NULL, NULL, &cause);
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
	eng_system sys = { 2, osc_rhs, NULL, osc_guard, osc_event, &o, NULL, NULL };
	double y[2] = { 1, 0 }, band = o.mu / (o.w * o.w);
	eng_ode *ode = eng_ode_new(&sys, 2 * M_PI / o.w / 40, DT);
	char *cause = NULL;
	peaks p = { .o = &o };
	/* Turning points: amplitude 1, then 1 - 2*band each half cycle. */
	double want_final;
	int k;

	eng_ode_set(ode, 0, y);
	eng_ode_advance(ode, 10000, coulomb_sample, &p, &cause);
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

/* x'' + 2 zeta w x' + w^2 x = 0, heavily overdamped: roots -w(zeta -+
 * sqrt(zeta^2 - 1)), here about -18 and -16700 1/s, as the free bench with
 * c = 100 on a light bar. An explicit step at the longest step allowed
 * would be unstable; the driver must see that and still follow the
 * closed form. */
typedef struct stiff {
	double a, b; /* the roots, negative */
	double max_err, max_energy_rise, e_prev;
	int stiff_seen;
	eng_ode *o;
} stiff;

static int stiff_rhs(double t, const double y[], double f[], void *p)
{
	const stiff *s = p;

	(void)t;
	f[0] = y[1];
	f[1] = -(s->a * s->b) * y[0] + (s->a + s->b) * y[1];
	return GSL_SUCCESS;
}

static int stiff_jac(double t, const double y[], double *J, double dfdt[], void *p)
{
	const stiff *s = p;

	(void)t;
	(void)y;
	J[0] = 0;
	J[1] = 1;
	J[2] = -(s->a * s->b);
	J[3] = s->a + s->b;
	dfdt[0] = dfdt[1] = 0;
	return GSL_SUCCESS;
}

static void stiff_sample(void *ctx, long tick, const double *y)
{
	stiff *s = ctx;
	double t = tick * DT;
	/* x(0) = 1, x'(0) = 0 */
	double want = (s->b * exp(s->a * t) - s->a * exp(s->b * t)) / (s->b - s->a);
	double e = 0.5 * y[1] * y[1] + 0.5 * s->a * s->b * y[0] * y[0];

	if (fabs(y[0] - want) > s->max_err)
		s->max_err = fabs(y[0] - want);
	/* rounding aside: 1e-12 of the energy released with */
	if (tick > 1 && e - s->e_prev - 1e-12 * 0.5 * s->a * s->b > s->max_energy_rise)
		s->max_energy_rise = e - s->e_prev;
	s->e_prev = e;
	s->stiff_seen |= eng_ode_stiff(s->o);
}

static void test_stiff(int with_jacobian)
{
	stiff s = { .a = -18, .b = -16667 };
	eng_system sys = { 2,    stiff_rhs, with_jacobian ? stiff_jac : NULL, NULL, NULL, &s,
			   NULL, NULL };
	double y[2] = { 1, 0 };
	char *cause = NULL;
	int rc;

	/* 32 steps a period of the undamped w = sqrt(ab) = 548 rad/s */
	s.o = eng_ode_new(&sys, 2 * M_PI / sqrt(s.a * s.b) / 32, DT);
	s.e_prev = 0.5 * s.a * s.b;
	eng_ode_set(s.o, 0, y);
	rc = eng_ode_advance(s.o, 6000, stiff_sample, &s, &cause);
	check(rc == 0, "overdamped, roots -18 and -16667 1/s, %s: 6 s without divergence (%s)",
	      with_jacobian ? "with a Jacobian" : "explicit only", cause ? cause : "ok");
	check(s.max_err < 1e-6, "... every tick within 1e-6 of the closed form (max error %.2e)",
	      s.max_err);
	check(s.max_energy_rise <= 0,
	      "... its energy never rises from one tick to the next, "
	      "beyond rounding (largest rise %.3g)",
	      s.max_energy_rise);
	if (with_jacobian)
		check(s.stiff_seen,
		      "... the driver saw the system is stiff and stepped implicitly");
	else
		check(eng_ode_rejected(s.o) > 0 || eng_ode_steps(s.o) > 6000,
		      "... with no Jacobian the error control shortened the steps (%lu steps, %lu "
		      "rejected)",
		      eng_ode_steps(s.o), eng_ode_rejected(s.o));
	eng_ode_free(s.o);
	free(cause);
}

/* The same in random chunks, with the implicit stepper: bit for bit. */
static void test_stiff_chopping(void)
{
	enum { N = 3000 };
	stiff a = { .a = -18, .b = -16667 }, b = a;
	eng_system sa = { 2, stiff_rhs, stiff_jac, NULL, NULL, &a, NULL, NULL };
	eng_system sb = { 2, stiff_rhs, stiff_jac, NULL, NULL, &b, NULL, NULL };
	double y[2] = { 1, 0 }, ya[2], yb[2];
	char *cause = NULL;
	long done = 0;

	a.o = eng_ode_new(&sa, 3e-4, DT);
	b.o = eng_ode_new(&sb, 3e-4, DT);
	eng_ode_set(a.o, 0, y);
	eng_ode_set(b.o, 0, y);
	eng_ode_advance(a.o, N, NULL, NULL, &cause);
	srand(11);
	while (done < N) {
		long k = 1 + rand() % 53;

		if (done + k > N)
			k = N - done;
		eng_ode_advance(b.o, k, NULL, NULL, &cause);
		done += k;
	}
	eng_ode_cut(a.o, ya);
	eng_ode_cut(b.o, yb);
	check(ya[0] == yb[0] && ya[1] == yb[1],
	      "stiff stepping: the state after 3 s is the same bit for bit in one call or in "
	      "random chunks (%.17g vs %.17g)",
	      ya[0], yb[0]);
	eng_ode_free(a.o);
	eng_ode_free(b.o);
	free(cause);
}

/* y' = y from 1 passes 1e100 at t = 100 ln 10 = 230.26 s: the driver must
 * stop there and say when and with what state. */
static int grow_rhs(double t, const double y[], double f[], void *p)
{
	(void)t;
	(void)p;
	f[0] = y[0];
	return GSL_SUCCESS;
}

static const char *const grow_names[] = { "x_m" };

static void test_divergence(void)
{
	eng_system sys = { 1, grow_rhs, NULL, NULL, NULL, NULL, NULL, grow_names };
	eng_ode *o = eng_ode_new(&sys, 0.05, DT);
	double y[1] = { 1 }, t;
	char *cause = NULL, *again = NULL;
	int rc;

	eng_ode_set(o, 0, y);
	rc = eng_ode_advance(o, 400000, NULL, NULL, &cause);
	check(rc == -1 && cause, "a model whose state grows without bound is stopped");
	t = cause && strstr(cause, "t=") ? atof(strstr(cause, "t=") + 2) : -1;
	check_abs(t, 100 * log(10), 0.06, "... at the time its state passes 1e100 (%s)",
		  cause ? cause : "no message");
	check(cause && strstr(cause, "diverged") && strstr(cause, "x_m=1e+100") &&
		  strstr(cause, "finite"),
	      "... and the message names the state that blew up");
	check(eng_ode_tick(o) < 230300, "... no sample is given out past it (tick %ld)",
	      eng_ode_tick(o));
	rc = eng_ode_advance(o, 10, NULL, NULL, &again);
	check(rc == -1 && again && strcmp(again, cause) == 0,
	      "advancing again fails with the same message until the model restarts");
	check(eng_ode_cut(o, y) == 1 && isfinite(y[0]), "a cut fails too and gives back the last "
							 "finite state");
	y[0] = 1;
	eng_ode_set(o, eng_ode_tick(o), y);
	free(again);
	again = NULL;
	check(eng_ode_advance(o, 1000, NULL, NULL, &again) == 0,
	      "a restart from a sane state clears it");
	free(cause);
	free(again);
	eng_ode_free(o);
}

/* A model whose equations give NaN from t = 1 s on. */
static int nan_rhs(double t, const double y[], double f[], void *p)
{
	(void)y;
	(void)p;
	f[0] = t < 1 ? 1 : NAN;
	return GSL_SUCCESS;
}

static void test_nan(void)
{
	eng_system sys = { 1, nan_rhs, NULL, NULL, NULL, NULL, NULL, NULL };
	eng_ode *o = eng_ode_new(&sys, 0.01, DT);
	double y[1] = { 0 };
	char *cause = NULL;
	int rc;

	eng_ode_set(o, 0, y);
	rc = eng_ode_advance(o, 2000, NULL, NULL, &cause);
	check(rc == -1 && cause && strstr(cause, "diverged at t=") &&
		  fabs(atof(strstr(cause, "t=") + 2) - 1) < 0.002 && strstr(cause, "finite"),
	      "equations that stop giving numbers stop the driver at t = 1 s, saying so (%s)",
	      cause ? cause : "no message");
	free(cause);
	eng_ode_free(o);
}

/* Undamped, no input: the energy must not grow over a long run. */
static void energy_sample(void *ctx, long tick, const double *y)
{
	double *e = ctx, now = 0.5 * (y[1] * y[1] + 37.0 * 37.0 * y[0] * y[0]);

	(void)tick;
	if (fabs(now / e[0] - 1) > e[1])
		e[1] = fabs(now / e[0] - 1);
	if (now / e[0] - 1 > e[2])
		e[2] = now / e[0] - 1;
}

static void test_energy(void)
{
	osc o = { .w = 37 };
	eng_system sys = { 2, osc_rhs, NULL, NULL, NULL, &o, NULL, NULL };
	eng_ode *ode = eng_ode_new(&sys, 2 * M_PI / 37 / 32, DT);
	double y[2] = { 1, 0 }, e[3] = { 0.5 * 37 * 37, 0, 0 };
	char *cause = NULL;

	eng_ode_set(ode, 0, y);
	eng_ode_advance(ode, 600000, energy_sample, e, &cause);
	/* Cash-Karp at the default tolerance gains about 5e-7 of the energy a
	 * period: 2e-5 over a drum of paper. */
	check(e[2] < 2.5e-3,
	      "an undamped oscillator's energy rises by under 2.5e-3 over 600 s, "
	      "3500 periods (largest rise %.2e)",
	      e[2]);
	check(e[1] < 2.5e-3, "... nor falls by more (largest drift %.2e)", e[1]);
	free(cause);
	eng_ode_free(ode);
}

/* A chain of n coupled, damped and driven states: y_i' = -y_{i+1} - 0.1 y_i
 * + y_{i-1} + sin(3 t) / (i + 1), round the ring. */
static int ring_rhs(double t, const double y[], double f[], void *p)
{
	size_t n = *(const size_t *)p;

	for (size_t i = 0; i < n; i++)
		f[i] = -y[(i + 1) % n] - 0.1 * y[i] + y[(i + n - 1) % n] + sin(3 * t) / (double)(i + 1);
	return GSL_SUCCESS;
}

/* The driver's explicit step is GSL's Cash-Karp (rkck), to the bit: with
 * steps of 5 ms, which pass the error test as they are, the state at every
 * grid point is what GSL's own stepper gives, step after step, for two to
 * five states (the driver's loops are compiled apart for 2, 3 and 4). */
static void test_cash_karp_is_gsl(void)
{
	for (size_t n = 2; n <= 5; n++) {
		eng_system sys = { n, ring_rhs, NULL, NULL, NULL, &n, NULL, NULL };
		gsl_odeiv2_system gsys = { ring_rhs, NULL, n, &n };
		gsl_odeiv2_step *ref = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rkck, n);
		eng_ode *o = eng_ode_new(&sys, 0.005, DT);
		double y[5], yr[5], err[5], f[5], fout[5], t = 0;
		char *cause = NULL;
		int same = 1, k;

		for (size_t i = 0; i < n; i++)
			y[i] = yr[i] = 1.0 / (double)(i + 2);
		eng_ode_set(o, 0, y);
		ring_rhs(0, yr, f, &n);
		for (k = 1; k <= 2000 && same; k++) {
			if (eng_ode_advance(o, 5, NULL, NULL, &cause) || eng_ode_cut(o, y))
				break;
			gsl_odeiv2_step_apply(ref, t, 0.005, yr, err, f, fout, &gsys);
			t += 0.005;
			memcpy(f, fout, n * sizeof *f);
			same = memcmp(y, yr, n * sizeof *y) == 0;
		}
		check(same && k == 2001 && eng_ode_steps(o) == 2000,
		      "%zu states: 2000 steps of the driver's Cash-Karp are GSL's rkck to the bit "
		      "(%s at step %d, %lu steps)",
		      n, same ? "same" : "differs", k - 1, eng_ode_steps(o));
		free(cause);
		eng_ode_free(o);
		gsl_odeiv2_step_free(ref);
	}
}

int main(void)
{
	gsl_set_error_handler_off();
	/* At the default tolerance: 20 s of a lightly damped bar is a drum
	 * and more; the error stays under 1e-4 of the swing. */
	test_oscillator(37, 0, 32, 0, 1e-4);
	test_oscillator(37, 0.008, 32, 0, 1e-4);
	test_oscillator(37, 0.05, 40, 0, 1e-5);
	test_oscillator(120, 0.2, 40, 0, 1e-5);
	test_oscillator(3, 0.008, 40, 0, 1e-5);
	test_oscillator(550, 0.01, 8, 0, 1e-4);
	/* A tighter tolerance buys a closer result: the control works. */
	test_oscillator(37, 0, 32, 1e-9, 1e-6);
	test_oscillator(550, 0.01, 8, 1e-9, 1e-6);
	test_chopping();
	test_event();
	test_coulomb();
	test_stiff(1);
	test_stiff(0);
	test_stiff_chopping();
	test_divergence();
	test_nan();
	test_energy();
	test_cash_karp_is_gsl();
	return check_done();
}
