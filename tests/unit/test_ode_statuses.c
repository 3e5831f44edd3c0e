/*
 * tests/unit/test_ode_statuses.c - the driver's statuses are checked where the
 * benches use them, not swallowed:
 *
 *  - eng_ode_new refuses a step or a tick that is not a positive time;
 *    eng_ode_set says when it cannot start (a state or rates not finite, a
 *    longest step that is no time), and the driver then reports it;
 *  - a bench whose driver cannot be made (GSL out of memory, forced here by
 *    standing in for gsl_odeiv2_step_alloc) or cannot start (a value no
 *    range allows) is not created, and the bench says so;
 *  - a set() whose restart fails is refused, naming why, and the bench runs
 *    on as it was;
 *  - a cut that diverges in itself (forced here by standing in for cos(),
 *    which the forced bench's equations call) is reported: by the set()
 *    that made it, or, after an action, by the next advance, instead of the
 *    model carrying on from an older state as if nothing had happened.
 */
#define _GNU_SOURCE /* RTLD_NEXT */
#include <dlfcn.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/ode.h"
#include "../labs/forced.h"
#include "../labs/free.h"
#include "../labs/gear.h"
#include "bench_check.h"

/* While set, GSL "cannot allocate" a stepper. */
static int no_steppers;

gsl_odeiv2_step *gsl_odeiv2_step_alloc(const gsl_odeiv2_step_type *T, size_t dim)
{
	static gsl_odeiv2_step *(*real)(const gsl_odeiv2_step_type *, size_t);

	if (no_steppers)
		return NULL;
	if (!real)
		*(void **)&real = dlsym(RTLD_NEXT, "gsl_odeiv2_step_alloc");
	return real(T, dim);
}

/* cos() gives NaN for the next cos_poison calls (-1: for every call). */
static long cos_poison;

double cos(double x)
{
	static double (*real)(double);

	if (cos_poison) {
		if (cos_poison > 0)
			cos_poison--;
		return NAN;
	}
	if (!real)
		*(void **)&real = dlsym(RTLD_NEXT, "cos");
	return real(x);
}

static int grow_rhs(double t, const double y[], double f[], void *p)
{
	(void)t;
	(void)p;
	f[0] = y[0];
	return GSL_SUCCESS;
}

static void test_driver(void)
{
	eng_system sys = { 1, grow_rhs, NULL, NULL, NULL, NULL, NULL, NULL };
	eng_ode *o;
	double y[1] = { NAN };
	const char *why;
	char *cause = NULL;
	int rc;

	check(!eng_ode_new(&sys, NAN, 0.001) && !eng_ode_new(&sys, 0, 0.001) &&
		  !eng_ode_new(&sys, 0.01, 0) && !eng_ode_new(&sys, INFINITY, 0.001),
	      "eng_ode_new refuses a longest step or a tick that is not a positive time");
	o = eng_ode_new(&sys, 0.01, 0.001);
	if (!check(o != NULL, "eng_ode_new takes 10 ms steps on 1 ms ticks"))
		return;
	rc = eng_ode_set(o, 0, y);
	why = eng_ode_failure(o);
	check(rc == -1 && why && strstr(why, "no longer finite"),
	      "eng_ode_set cannot start from a state that is not finite, and says so (%s)",
	      why ? why : "no message");
	rc = eng_ode_advance(o, 10, NULL, NULL, &cause);
	check(rc == -1 && cause && strstr(cause, "no longer finite"),
	      "... and the driver reports it when advanced (%s)", cause ? cause : "no message");
	free(cause);
	cause = NULL;
	y[0] = 1;
	eng_ode_set_step(o, 0);
	rc = eng_ode_set(o, 0, y);
	why = eng_ode_failure(o);
	check(rc == -1 && why && strstr(why, "longest step"), "nor with a longest step of 0 s (%s)",
	      why ? why : "no message");
	eng_ode_set_step(o, 0.01);
	rc = eng_ode_set(o, 0, y);
	check(rc == 0 && !eng_ode_failure(o) && eng_ode_advance(o, 10, NULL, NULL, &cause) == 0,
	      "set again from a sane state, it runs");
	free(cause);
	eng_ode_free(o);
}

static void defaults(const lab_ops *lab, double *p)
{
	for (size_t i = 0; i < lab->nparams; i++)
		p[i] = lab->params[i].def;
}

static void test_create(void)
{
	const lab_ops *jac_labs[] = { &lab_free, &lab_forced };
	double p[LAB_MAX_PARAMS];
	char *cause = NULL;
	eng_bench *b;

	no_steppers = 1;
	for (size_t i = 0; i < 2; i++) {
		lab_model *m;

		defaults(jac_labs[i], p);
		m = jac_labs[i]->create(p, 1);
		check(m == NULL,
		      "%s: with no memory for the driver's steppers the model is not "
		      "made",
		      jac_labs[i]->id);
		jac_labs[i]->destroy(m);
	}
	b = bench_new(&lab_free, 1, &cause);
	check(!b && cause && strstr(cause, "could not be set up"), "... and the bench says so (%s)",
	      cause ? cause : "made");
	bench_free(b);
	free(cause);
	no_steppers = 0;

	defaults(&lab_free, p);
	p[FREE_K] = INFINITY;
	check(lab_free.create(p, 1) == NULL,
	      "free: a spring no range allows (K inf) makes no model");
	defaults(&lab_forced, p);
	p[FORCED_K] = INFINITY;
	check(lab_forced.create(p, 1) == NULL, "forced: nor K inf");
	defaults(&lab_gear, p);
	p[GEAR_OIL_START] = INFINITY;
	check(lab_gear.create(p, 1) == NULL, "gear: nor oil at inf degC");
}

/* set() with a value that stops the model is refused, naming why; the
 * parameter keeps its value and the model runs on. */
static void refused_set(const lab_ops *lab, size_t i, double bad)
{
	double p[LAB_MAX_PARAMS];
	lab_model *m;
	char *cause = NULL;
	int rc;

	defaults(lab, p);
	m = lab->create(p, 1);
	if (!check(m != NULL, "%s: a model at the defaults", lab->id))
		return;
	rc = lab->advance(m, 1001, &cause);
	rc |= lab->set(m, i, bad, &cause) != -1;
	check(rc == 0 && cause && strstr(cause, "cannot run"), "%s: set %s %g is refused (%s)",
	      lab->id, lab->params[i].name, bad, cause ? cause : "accepted");
	free(cause);
	cause = NULL;
	check(lab->advance(m, 3000, &cause) == 0, "%s: ... and the model runs on (%s)", lab->id,
	      cause ? cause : "ok");
	if (lab->get)
		check(lab->get(m, i) == p[i], "%s: ... with %s as it was (%g)", lab->id,
		      lab->params[i].name, lab->get(m, i));
	free(cause);
	lab->destroy(m);
}

static void test_set(void)
{
	eng_bench *b = new_bench(&lab_free, 1);
	char *err = NULL;

	refused_set(&lab_free, FREE_K, INFINITY);
	refused_set(&lab_forced, FORCED_K, INFINITY);
	refused_set(&lab_gear, GEAR_OIL_START, INFINITY);
	/* free has no get(): its reading says what K is */
	b->lab->set(b->model, FREE_K, INFINITY, &err);
	free(err);
	err = NULL;
	check(run(b, "wait 1; record", &err) == 0 && reading_get(last(b), "K", 0) == 2000,
	      "free: K is still 2000 N/m in a reading (%s)", err ? err : "ok");
	free(err);
	bench_free(b);
}

/* The forced bench running, ideal 1 (its rates then call cos() once). */
static lab_model *running_forced(void)
{
	double p[LAB_MAX_PARAMS];
	lab_model *m;
	strbuf out;
	char *cause = NULL;

	defaults(&lab_forced, p);
	p[FORCED_IDEAL] = 1;
	p[FORCED_SPEED] = 600;
	m = lab_forced.create(p, 1);
	sb_init(&out);
	if (!m || lab_forced.act(m, 0, 0, NULL, &out, &cause) ||
	    lab_forced.advance(m, 2001, &cause)) {
		check(0, "forced: a running model (%s)", cause ? cause : "not made");
		exit(1);
	}
	sb_free(&out);
	return m;
}

static void test_cut(void)
{
	lab_model *m = running_forced();
	strbuf out;
	char *cause = NULL, *first = NULL;
	int rc;

	/* set(): the cut's own step meets rates that are not numbers */
	cos_poison = -1;
	rc = lab_forced.set(m, FORCED_GAIN, 10, &first);
	cos_poison = 0;
	check(rc == -1 && first && strstr(first, "diverged at t=2.0"),
	      "forced: a set whose cut diverges is refused, naming the divergence (%s)",
	      first ? first : "accepted");
	rc = lab_forced.advance(m, 10, &cause);
	check(rc == -1 && cause && first && strcmp(cause, first) == 0,
	      "... and the model stays stopped: advancing says the same");
	free(cause);
	cause = NULL;
	check(lab_forced.set(m, FORCED_GAIN, 10, &cause) == 0 &&
		  lab_forced.advance(m, 1000, &cause) == 0 && lab_forced.get(m, FORCED_GAIN) == 10,
	      "... and a change then mends it from the last good state (%s)", cause ? cause : "ok");
	free(cause);
	free(first);
	lab_forced.destroy(m);

	/* An action: the cut is one Cash-Karp step, six evaluations of the
	 * rates, one cos() each; the restart after it would call cos() again,
	 * unpoisoned, and clear the divergence without a word. */
	m = running_forced();
	cause = NULL;
	sb_init(&out);
	cos_poison = 6;
	rc = lab_forced.act(m, 1, 0, NULL, &out, &cause);
	check(cos_poison == 0, "forced: the stop's cut evaluated the rates six times (%ld left)",
	      cos_poison);
	cos_poison = 0;
	rc |= lab_forced.advance(m, 10, &cause) != -1;
	check(rc == 0 && cause && strstr(cause, "diverged at t=2.0"),
	      "forced: after an action whose cut diverged, the next advance reports it (%s)",
	      cause ? cause : "the model carried on");
	free(cause);
	sb_free(&out);
	lab_forced.destroy(m);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_driver();
	test_create();
	test_set();
	test_cut();
	return check_done();
}
