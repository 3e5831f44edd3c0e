/*
 * tests/unit/test_class_gear.c - the gear bench in a class: a rig's
 * factors reach the losses, the sheet's procedure on rigs at opposite
 * corners of the spreads gives answers within their tolerances of the
 * truth, and all factors 1 read as outside a class.
 *
 * The losses are written here from labs/gear.md (as tests/gear_losses.h
 * does) with the factors: L_g = churn (5 + 0.02 N) sqrt(mu/mu_ref)
 * + 2 mesh 0.015 (N/1000)^-0.2 T w.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/session.h"
#include "../../labs/gear.h"
#include "bench_check.h"
#include "class_check.h"

static double loss(const double *f, double N, double T, double temp)
{
	double w = 2 * M_PI * N / 60;

	return f[GEAR_VARY_CHURN] * (5 + 0.02 * N) * exp(-0.028 * (temp - 45) / 2) +
	       2 * f[GEAR_VARY_MESH] * 0.015 * pow(N / 1000, -0.2) * T * w;
}

/* The textbook rig (ideal 1): W2 - W1 at one speed is the rig's L_g. */
static void test_physics(const double *f, const char *what)
{
	eng_bench *b = rig_bench_of(&lab_gear, f, 3);
	char *err = NULL;
	double W1, W2, N1, N2;

	check(run(b, "set ideal 1; start; trim 1200; record; stop; set variac 0; wait 25; "
		     "couple; lock 3; start; trim 1200; record",
		  &err) == 0,
	      "%s: the runs go (%s)", what, err ? err : "");
	N1 = reading_get(b->sess->readings[0], "speed_rpm", NAN);
	N2 = reading_get(b->sess->readings[1], "speed_rpm", NAN);
	W1 = reading_get(b->sess->readings[0], "watts", NAN);
	W2 = reading_get(b->sess->readings[1], "watts", NAN);
	check(fabs(N1 - N2) < 0.1, "%s: both readings at %g and %g rev/min", what, N1, N2);
	/* the motor's loss L_M = 25 + 0.03 N + 1.5e-5 N^2 moved to N2 */
	W1 += 0.03 * (N2 - N1) + 1.5e-5 * (N2 * N2 - N1 * N1);
	check_rel(W2 - W1, loss(f, N2, 3 * 9.81 * 0.5, 45), 0.001, "%s: W2 - W1 is the rig's L_g",
		  what);
	bench_free(b);
}

static void test_sheet(const double *f, unsigned long seed, const char *what)
{
	eng_bench *b = rig_bench_of(&lab_gear, f, seed);
	char *cmds = sheet_commands_of(gear_sheet, NULL), *err = NULL;

	check(run(b, cmds, &err) == 0, "%s: the sheet runs (%s)", what, err ? err : "");
	for (size_t i = 0; i < GEAR_NANSWERS; i++) {
		const lab_answer *a = &gear_answers[i];
		double truth = NAN, own = NAN, slack;
		char *cause = NULL;

		a->truth(f, b->sess, &truth, &cause);
		slack = a->tol * fabs(truth) + a->tol_abs;
		if (a->own(b->sess, &own, &cause))
			check(0, "%s: %s: %s", what, a->name, cause);
		check(within(a, own, truth), "%s: %s from the readings %.5g, truth %.5g (%+.2f %%)", what,
		      a->name, own, truth, 100 * (own / truth - 1));
		check(!within(a, truth + 1.2 * slack, truth) && !within(a, truth - 1.2 * slack, truth),
		      "%s: %s off by 1.2 tol misses the mark", what, a->name);
	}
	free(cmds);
	bench_free(b);
}

static void test_truths(const double *lo, const double *hi)
{
	eng_session *s = session_new(&lab_gear, 1);
	double T = 4 * 9.81 * 0.5, Po = T * 2 * M_PI * 1800 / 60, v, u;
	char *cause = NULL;

	gear_answers[GEAR_ANS_LG].truth(hi, s, &v, &cause);
	check_rel(v, loss(hi, 1800, T, 45), 1e-12, "Lg's truth, high corner");
	gear_answers[GEAR_ANS_ETA].truth(lo, s, &v, &cause);
	check_rel(v, Po / (Po + loss(lo, 1800, T, 45)), 1e-12, "eta's truth, low corner");
	for (size_t i = 0; i < GEAR_NANSWERS; i++) {
		gear_answers[i].truth(lo, s, &v, &cause);
		gear_answers[i].truth(hi, s, &u, &cause);
		check(!within(&gear_answers[i], v, u), "%s: the low corner's %.4g misses the high's %.4g",
		      gear_answers[i].name, v, u);
	}
	session_free(s);
}

static void test_ones(void)
{
	const double one[GEAR_NVARY] = { 1, 1 };
	eng_bench *a = rig_bench_of(&lab_gear, one, 9), *b = new_bench(&lab_gear, 9);
	const char *script = "couple; lock 2; start; trim 1000; record";
	char *err = NULL;

	check(run(a, script, &err) == 0 && run(b, script, &err) == 0, "both run (%s)",
	      err ? err : "");
	check(a->sess->nreadings == 1 && b->sess->nreadings == 1 &&
		      reading_get(a->sess->readings[0], "watts", NAN) ==
			      reading_get(b->sess->readings[0], "watts", NAN),
	      "factors 1 read as outside a class");
	bench_free(a);
	bench_free(b);
}

int main(void)
{
	double lo[GEAR_NVARY], hi[GEAR_NVARY];

	for (size_t j = 0; j < GEAR_NVARY; j++) {
		lo[j] = 1 - gear_vary[j].spread;
		hi[j] = 1 + gear_vary[j].spread;
	}
	test_physics(lo, "low corner");
	test_physics(hi, "high corner");
	test_truths(lo, hi);
	test_sheet(lo, 21, "sheet, low corner");
	test_sheet(hi, 22, "sheet, high corner");
	test_ones();
	return check_done();
}
