/*
 * tests/bench/bench_modal.c - how many times faster than real time the
 * modal bench runs: the whole bench (lab_modal: the structure, the
 * instruments at every 1 ms tick and the acquisition at fs) under the
 * low-level random test's three random forces, and the same structure
 * under one shaker's sine; and what the model's driver does per simulated
 * second (its steps), where the time goes. Medians of several runs.
 *
 *   bench_modal [SIM_S]
 */
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>

#include "../../labs/modal.h"
#include "bench_clock.h"

static void die(const char *what, char *cause)
{
	fprintf(stderr, "bench_modal: %s: %s\n", what, cause ? cause : "?");
	exit(1);
}

static void act(lab_model *m, enum modal_action a, int argc, char **argv)
{
	strbuf out;
	char *cause = NULL;

	sb_init(&out);
	if (lab_modal.act(m, a, argc, argv, &out, &cause))
		die("action", cause);
	sb_free(&out);
}

/* Simulated seconds per wall second of the whole bench over sim_s: under
 * a random test of sim_s (random 1), or a hand-driven sine at mode 2. */
static double run_bench(int random, double sim_s)
{
	double p[MODAL_NPARAMS], t0, t1;
	char secs[32], lvl[] = "0.1", *rnd[] = { lvl, secs };
	char *sine[] = { "2", "5.6", "0.5" };
	char *cause = NULL;
	lab_model *m;

	for (size_t i = 0; i < MODAL_NPARAMS; i++)
		p[i] = modal_params[i].def;
	m = lab_modal.create(p, 42);
	if (!m)
		die("create", NULL);
	snprintf(secs, sizeof secs, "%g", sim_s);
	if (random)
		act(m, MODAL_ACT_RANDOM, 2, rnd);
	else
		act(m, MODAL_ACT_SHAKE, 3, sine);
	t0 = now();
	/* a second at a time, as the engine's virtual clock hands them out;
	 * the random test's own processing at its end is in the figure */
	for (double t = 0; t < sim_s + 1; t += 1)
		if (lab_modal.advance(m, LAB_TICKS_PER_S, &cause))
			die(random ? "random" : "sine", cause);
	t1 = now();
	lab_modal.destroy(m);
	return (sim_s + 1) / (t1 - t0);
}

/* The structure model alone under the same sine: steps per simulated s. */
static double steps_per_s(double sim_s)
{
	double p[MODAL_NPARAMS];
	char *cause = NULL;
	modal_model *m;
	double r;

	for (size_t i = 0; i < MODAL_NPARAMS; i++)
		p[i] = modal_params[i].def;
	m = modal_model_new(p);
	if (!m || modal_model_sine(m, 1, 5.6, 0.5, 0, &cause) ||
	    modal_model_advance(m, (long)(sim_s * LAB_TICKS_PER_S), &cause))
		die("model", cause);
	r = (double)modal_model_steps(m) / sim_s;
	modal_model_free(m);
	return r;
}

int main(int argc, char **argv)
{
	enum { RUNS = 5 };
	double sim = argc > 1 ? atof(argv[1]) : 256;

	if (sim < 16) {
		fprintf(stderr, "bench_modal: SIM_S is at least 16 s\n");
		return 2;
	}
	gsl_set_error_handler_off();
	for (int random = 1; random >= 0; random--) {
		double r[RUNS];

		for (int i = 0; i < RUNS; i++)
			r[i] = run_bench(random, sim);
		qsort(r, RUNS, sizeof r[0], cmp);
		printf("modal bench, defaults, %s:\n  %.0f x real time (median of %d runs of "
		       "%.0f s simulated; min %.0f, max %.0f)\n",
		       random ? "a random test (random 0.1 SIM_S) with its H1 and modes at the end"
			      : "one shaker's sine at mode 2 (shake 2 5.6 0.5)",
		       r[RUNS / 2], RUNS, sim + 1, r[0], r[RUNS - 1]);
	}
	printf("  the structure's driver under that sine: %.0f steps per simulated second\n",
	       steps_per_s(sim));
	return 0;
}
