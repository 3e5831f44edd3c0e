/*
 * tests/bench/bench_free.c - how many times faster than real time the free
 * bench's model runs, with every 1 kHz sample computed and fed to the
 * instruments (the drum trace is written while the paper lasts).
 * Prints the median of several runs of each case.
 *
 *   bench_free [SIM_S [CASE]]   CASE 1-3 runs that case once, for counting
 *                               instructions (valgrind --tool=callgrind)
 */
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "../../labs/free.h"
#include "bench_clock.h"

/* Simulated seconds per wall second for one release followed by sim_s of
 * free vibration, re-released every 6 s so the trace is always being
 * written. */
static double run(int ideal, double tf, int stiff, double sim_s)
{
	double p[FREE_NPARAMS], t0, t1;
	lab_model *m;
	strbuf out;
	char *cause = NULL, *arg[] = { "15" };

	for (size_t i = 0; i < FREE_NPARAMS; i++)
		p[i] = free_params[i].def;
	p[FREE_IDEAL] = ideal;
	p[FREE_TF] = tf;
	if (stiff) {
		/* the fuzzer's heavy damping on a light bar: the driver steps
		 * it implicitly */
		p[FREE_L] = 0.3;
		p[FREE_A] = 0.3;
		p[FREE_B] = 0.05;
		p[FREE_K] = 20000;
		p[FREE_MBAR] = 0.2;
		p[FREE_MSTYLUS] = 0;
		p[FREE_MSPRING] = 0;
		p[FREE_C] = 100;
	}
	m = lab_free.create(p, 42);
	sb_init(&out);
	t0 = now();
	for (double t = 0; t < sim_s; t += 6) {
		lab_free.act(m, 0, 1, arg, &out, &cause);
		if (lab_free.advance(m, 6000, &cause)) {
			fprintf(stderr, "bench: %s\n", cause);
			exit(1);
		}
	}
	t1 = now();
	sb_free(&out);
	lab_free.destroy(m);
	return sim_s / (t1 - t0);
}

int main(int argc, char **argv)
{
	enum { RUNS = 7 };
	double sim = argc > 1 ? atof(argv[1]) : 600;
	int only = argc > 2 ? atoi(argv[2]) : 0;
	struct {
		const char *name;
		int ideal;
		double tf;
		int stiff;
	} cases[] = {
		{ "defaults (friction, noise, drum ripple)", 0, 0.025, 0 },
		{ "ideal 1, Tf 0", 1, 0, 0 },
		{ "stiff corner (c 100 on a 0.2 kg bar, ideal 1)", 1, 0, 1 },
	};

	gsl_set_error_handler_off();
	if (only >= 1 && only <= (int)(sizeof cases / sizeof cases[0])) {
		double x = run(cases[only - 1].ideal, cases[only - 1].tf, cases[only - 1].stiff, sim);

		printf("free bench, %s: %.0f x real time (one run of %.0f s simulated)\n",
		       cases[only - 1].name, x, sim);
		return 0;
	}
	for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
		double r[RUNS];

		for (int i = 0; i < RUNS; i++)
			r[i] = run(cases[c].ideal, cases[c].tf, cases[c].stiff, sim);
		qsort(r, RUNS, sizeof r[0], cmp);
		printf("free bench, %s: %.0f x real time (median of %d runs of %.0f s simulated; "
		       "min %.0f, max %.0f)\n",
		       cases[c].name, r[RUNS / 2], RUNS, sim, r[0], r[RUNS - 1]);
	}
	return 0;
}
