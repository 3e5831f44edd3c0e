/*
 * tests/unit/test_view.c - publishing a view costs the same whatever the
 * history: for every bench, view() with a long history (the forced bench's
 * reading window at its longest, 11.4 s of pointer history, a drum trace of
 * 300 mm) takes no longer than with a short one (the fastest of many calls
 * each, so that a loaded machine does not count). And the forced bench's
 * phase, which its view now takes from running sums, is the phase a reading
 * gets by adding its window up afresh, at instants where the window is cut
 * short by the history, at its two seconds and longer, and after the speed
 * changes.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../../labs/forced.h"
#include "../../labs/free.h"
#include "../../labs/gear.h"
#include "bench_check.h"

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The fastest of 300 calls of view(), in seconds. */
static double view_time(const lab_ops *lab, const lab_model *m)
{
	static lab_view v;
	double best = INFINITY;

	for (int i = 0; i < 300; i++) {
		double t0 = now_s();

		lab->view(m, &v);
		if (now_s() - t0 < best)
			best = now_s() - t0;
	}
	return best;
}

/* A bench with script run to a short history and on to a long one: the
 * view costs no more at the end. */
static void test_cost(const lab_ops *lab, const char *setup, double short_s, double long_s)
{
	eng_bench *b = new_bench(lab, 1);
	char *err = NULL, *more = xasprintf("wait %g", long_s - short_s);
	char *first = xasprintf("%s; wait %g", setup, short_s);
	double t_short, t_long;

	if (run(b, first, &err) || (t_short = view_time(lab, b->model), run(b, more, &err))) {
		check(0, "%s: %s runs (%s)", lab->id, setup, err ? err : "?");
	} else {
		t_long = view_time(lab, b->model);
		check(t_long < 3 * t_short + 2e-6,
		      "%s: a view after %g s costs what one after %g s does (%.2f us, %.2f us)",
		      lab->id, long_s, short_s, 1e6 * t_long, 1e6 * t_short);
	}
	free(err);
	free(first);
	free(more);
	bench_free(b);
}

/* The forced bench's view shows the phase a reading takes, to rounding. */
static void test_phase(void)
{
	/* ideal 1: the reading's phase is the window's, neither rounded
	 * nor scattered */
	static const struct {
		const char *what;
		double wait;
	} at[] = {
		{ "set speed 700; strobe on; start", 0.5 }, /* window cut to 0.5 s */
		{ "", 1.2 },                                /* 1.7 s: still cut short */
		{ "", 1.0 },                                /* whole turns over 2 s */
		{ "", 20 },                                 /* the ring long full */
		{ "set speed 900", 0.7 },                   /* a new speed, mid-window */
		{ "set speed 150", 12 },                    /* three turns, 2.4 s */
		{ "set speed 600", 3.3 },
	};
	eng_bench *b = new_bench(&lab_forced, 1);
	char *err = NULL;

	/* the thicker oil puts the phase well inside 0 to 180 degrees */
	if (run(b, "set ideal 1; set noise 0; set oil vitrea", &err)) {
		check(0, "forced: ideal (%s)", err);
		return;
	}
	for (size_t i = 0; i < sizeof at / sizeof at[0]; i++) {
		char *script = xasprintf("%s%swait %g; record", at[i].what, *at[i].what ? "; " : "",
					 at[i].wait);
		lab_view v;
		double want;

		if (run(b, script, &err)) {
			check(0, "forced: %s runs (%s)", script, err);
			free(script);
			break;
		}
		lab_forced.view(b->model, &v);
		want = reading_get(last(b), "phase_deg", NAN);
		check(isfinite(want) && want > 0 && want < 180 &&
			  fabs(v.readouts[FORCED_RO_PHASE] - want) < 1e-6,
		      "forced at t=%.1f s: the view's phase is the reading's (%.9f, %.9f deg)",
		      (double)b->sess->tick / LAB_TICKS_PER_S, v.readouts[FORCED_RO_PHASE], want);
		free(script);
	}
	free(err);
	bench_free(b);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_phase();
	/* the reading window at its longest: one turn of the disc at 11
	 * rev/min on the knob, 11.4 s; a short one at 0.1 s of history */
	test_cost(&lab_forced, "set ideal 1; set speed 11; start", 0.1, 12.5);
	test_cost(&lab_free, "release 15", 0.1, 6.5);
	test_cost(&lab_gear, "start; set variac 100", 0.1, 20);
	return check_done();
}
