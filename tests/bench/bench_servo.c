/*
 * tests/bench/bench_servo.c - how many times faster than real time the
 * servo bench runs, with the defaults' backlash and friction on: the whole
 * bench (lab_servo: model, recorder and analyser at every 1 ms tick), and
 * what the model's driver does per simulated second (steps, teeth meeting,
 * the load sticking), which is where its time goes. Medians of several
 * runs of each case.
 *
 *   bench_servo [SIM_S [CASE]]   CASE 1-3 runs that case once, for counting
 *                                instructions (valgrind --tool=callgrind)
 */
#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "../../labs/servo.h"
#include "bench_clock.h"

typedef struct bench_case {
	const char *name;
	int smooth;        /* 1: backlash 0, Ms 0, Mc 0 (the yardstick) */
	const char *track; /* "triangle" or "const" */
	double rate, hz;   /* track's RATE mrad/s and HZ */
	double inject_hz;  /* the analyser's sine (0: off), 1 mrad/s */
} bench_case;

static void params_of(const bench_case *c, double *p)
{
	for (size_t i = 0; i < SERVO_NPARAMS; i++)
		p[i] = servo_params[i].def;
	if (c->smooth) {
		p[SERVO_BACKLASH] = 0;
		p[SERVO_MS] = 0;
		p[SERVO_MC] = 0;
	}
}

static void die(const char *what, char *cause)
{
	fprintf(stderr, "bench_servo: %s: %s\n", what, cause ? cause : "?");
	exit(1);
}

/* Runs one action of lab_servo with its words, or dies. */
static void act(lab_model *m, enum servo_action a, int argc, char **argv)
{
	strbuf out;
	char *cause = NULL;

	sb_init(&out);
	if (lab_servo.act(m, a, argc, argv, &out, &cause))
		die("action", cause);
	sb_free(&out);
}

/* Simulated seconds per wall second of the whole bench over sim_s, after
 * the command and the analyser are set as a script would set them. */
static double run_bench(const bench_case *c, double sim_s)
{
	double p[SERVO_NPARAMS], t0, t1;
	char rate[32], hz[32], ihz[32], amp[] = "1";
	char *track[] = { (char *)c->track, rate, hz }, *inj[] = { ihz, amp };
	char *cause = NULL;
	lab_model *m;

	params_of(c, p);
	m = lab_servo.create(p, 42);
	if (!m)
		die("create", NULL);
	snprintf(rate, sizeof rate, "%g", c->rate);
	snprintf(hz, sizeof hz, "%g", c->hz);
	snprintf(ihz, sizeof ihz, "%g", c->inject_hz);
	act(m, SERVO_ACT_TRACK, c->hz > 0 ? 3 : 2, track);
	if (c->inject_hz > 0)
		act(m, SERVO_ACT_INJECT, 2, inj);
	t0 = now();
	/* in seconds, as the engine's virtual clock hands them out */
	for (double t = 0; t < sim_s; t += 1)
		if (lab_servo.advance(m, LAB_TICKS_PER_S, &cause))
			die(c->name, cause);
	t1 = now();
	lab_servo.destroy(m);
	return sim_s / (t1 - t0);
}

/* The model alone over sim_s: its driver's steps, the teeth meeting and
 * the load sticking, each per simulated second. */
static void count_model(const bench_case *c, double sim_s, double per_s[3])
{
	double p[SERVO_NPARAMS];
	char *cause = NULL;
	servo_signals s;
	servo_model *m;
	enum servo_track k = c->hz > 0 ? SERVO_TRACK_TRIANGLE : SERVO_TRACK_CONST;

	params_of(c, p);
	m = servo_model_new(p, 42);
	if (!m || servo_model_track(m, k, c->rate, c->hz, &cause) ||
	    (c->inject_hz > 0 && servo_model_inject(m, c->inject_hz, 1, &cause)) ||
	    servo_model_advance(m, (long)(sim_s * LAB_TICKS_PER_S), &cause))
		die(c->name, cause);
	servo_model_signals(m, &s);
	per_s[0] = (double)servo_model_steps(m) / sim_s;
	per_s[1] = (double)s.contacts / sim_s;
	per_s[2] = (double)s.sticks / sim_s;
	servo_model_free(m);
}

int main(int argc, char **argv)
{
	enum { RUNS = 7 };
	double sim = argc > 1 ? atof(argv[1]) : 600;
	int only = argc > 2 ? atoi(argv[2]) : 0;
	const bench_case cases[] = {
		{ "defaults (backlash 1 mrad, Ms 2500, Mc 1800), track triangle 2 0.05: "
		  "a reversal every 10 s",
		  0, "triangle", 2, 0.05, 0 },
		{ "defaults, track const 20 with the analyser's 1 mrad/s sine at 5 Hz "
		  "(the sweep's working point)",
		  0, "const", 20, 0, 5 },
		{ "yardstick: backlash 0, Ms 0, Mc 0, track triangle 2 0.05", 1, "triangle", 2,
		  0.05, 0 },
	};
	const size_t ncases = sizeof cases / sizeof cases[0];

	if (sim < 1) {
		fprintf(stderr, "bench_servo: SIM_S is at least 1 s\n");
		return 2;
	}
	gsl_set_error_handler_off();
	if (only >= 1 && only <= (int)ncases) {
		printf("servo bench, %s: %.0f x real time (one run of %.0f s simulated)\n",
		       cases[only - 1].name, run_bench(&cases[only - 1], sim), sim);
		return 0;
	}
	for (size_t c = 0; c < ncases; c++) {
		double r[RUNS], per_s[3];

		for (int i = 0; i < RUNS; i++)
			r[i] = run_bench(&cases[c], sim);
		qsort(r, RUNS, sizeof r[0], cmp);
		count_model(&cases[c], sim, per_s);
		printf("servo bench, %s:\n  %.0f x real time (median of %d runs of %.0f s "
		       "simulated; min %.0f, max %.0f);\n  per simulated second the driver takes "
		       "%.0f steps, the teeth meet %.2f times, the load sticks %.2f times\n",
		       cases[c].name, r[RUNS / 2], RUNS, sim, r[0], r[RUNS - 1], per_s[0], per_s[1],
		       per_s[2]);
	}
	return 0;
}
