/*
 * tests/unit/test_class_forced.c - the forced bench in a class: a rig's
 * factors reach the physics, the sheet's procedure still works on rigs at
 * the corners of the spreads, and what the readings give is within the
 * answers' tolerances of the truth.
 *
 *  - the physics: with the textbook rig (ideal 1), the amplitude at the
 *    true resonance and at half of it against the closed form of a
 *    rotating unbalance, written here from labs/forced.md with the
 *    factors; get() shows the labels (K, mue and the oil's c);
 *  - the sheet's whole sweep (its "> " lines, noise on) on rigs at two
 *    opposite corners and at the corner hardest on the meter: no reading
 *    off the scale or bent, each answer's own value within its tolerance of
 *    the truth, and a value off by more than the tolerance not;
 *  - all factors 1: the same readings as a bench outside a class.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/session.h"
#include "../../labs/forced.h"
#include "bench_check.h"
#include "class_check.h"

/* The default rig's numbers, from labs/forced.md ("Defaults", "Constants"),
 * not from the code's tables. */
#define K0 3000.0
#define A0 0.70
#define I0 (2.0 * 0.8 * 0.8 / 3 + 4.0 * 0.4 * 0.4)
#define MUE0 2.0e-4
#define DEX0 0.40
#define DP0 0.75
#define DC0 0.50
#define CAIR0 1.1875
#define KAPPA 236.0
#define MU_TELLUS 0.060

/* Amplitude at the pickup, mm, of the textbook rig at disc speed w with
 * the rig's factors and mu the oil's label viscosity (0: none), its factor
 * fmu. */
static double amplitude(const double *f, double mu, double fmu, double w)
{
	double ka2 = K0 * f[FORCED_VARY_K] * A0 * A0, p = sqrt(ka2 / I0);
	double C = CAIR0 * f[FORCED_VARY_AIR] + KAPPA * mu * fmu * DC0 * DC0;
	double nu = C / (2 * I0 * p), r = w / p;
	double a_inf = MUE0 * f[FORCED_VARY_MUE] * DEX0 * DP0 / I0;

	return 1000 * a_inf * r * r / sqrt((1 - r * r) * (1 - r * r) + 4 * nu * nu * r * r);
}

static void test_physics(const double *f, const char *what)
{
	eng_bench *b = rig_bench_of(&lab_forced, f, 5);
	double p = sqrt(K0 * f[FORCED_VARY_K] * A0 * A0 / I0);
	char *err = NULL, cmd[200];

	/* The motor's speed is twice the disc's: r = 1 and r = 1/2. */
	snprintf(cmd, sizeof cmd,
		 "set ideal 1; set mode disp; set gain 1; set range 1; set oil tellus; strobe on; "
		 "set speed %.9g; start; wait 30; record; set speed %.9g; wait 30; record",
		 2 * p * 60 / (2 * M_PI), p * 60 / (2 * M_PI));
	check(run(b, cmd, &err) == 0, "%s: the sweep runs (%s)", what, err ? err : "");
	check_rel(reading_get(b->sess->readings[0], "amplitude_mm", NAN),
		  amplitude(f, MU_TELLUS, f[FORCED_VARY_TELLUS], p), 0.001,
		  "%s: amplitude at the rig's own resonance", what);
	check_abs(reading_get(b->sess->readings[0], "phase_deg", NAN), 90, 0.1,
		  "%s: the phase is 90 degrees at the rig's own resonance", what);
	check_rel(reading_get(b->sess->readings[1], "amplitude_mm", NAN),
		  amplitude(f, MU_TELLUS, f[FORCED_VARY_TELLUS], p / 2), 0.001,
		  "%s: amplitude at half the resonance", what);
	check_rel(b->lab->get(b->model, FORCED_C), KAPPA * MU_TELLUS, 1e-9,
		  "%s: get shows Tellus's label c", what);
	check_rel(b->lab->get(b->model, FORCED_K), K0, 1e-12, "%s: get shows the label K", what);
	check_rel(b->lab->get(b->model, FORCED_MUE), MUE0, 1e-12, "%s: get shows the label mue",
		  what);
	check_rel(reading_get(b->sess->readings[0], "c", NAN), KAPPA * MU_TELLUS, 1e-9,
		  "%s: the reading keeps the label c", what);
	bench_free(b);
}

static void test_sheet(const double *f, unsigned long seed, const char *what)
{
	eng_bench *b = rig_bench_of(&lab_forced, f, seed);
	char *cmds = sheet_commands_of(forced_sheet, NULL), *err = NULL;
	size_t bad = 0;

	check(run(b, cmds, &err) == 0, "%s: the sheet runs (%s)", what, err ? err : "");
	for (size_t k = 0; k < b->sess->nreadings; k++) {
		const char *m = reading_word(b->sess->readings[k], "meter");

		bad += !m || strcmp(m, "ok") != 0;
	}
	check(b->sess->nreadings == 71 && bad == 0,
	      "%s: %zu readings, %zu of them off the scale or on a bent meter", what,
	      b->sess->nreadings, bad);
	for (size_t i = 0; i < FORCED_NANSWERS; i++) {
		const lab_answer *a = &forced_answers[i];
		double truth = NAN, own = NAN;
		char *cause = NULL;

		a->truth(f, b->sess, &truth, &cause);
		if (a->own(b->sess, &own, &cause))
			check(0, "%s: %s: %s", what, a->name, cause);
		check(within(a, own, truth), "%s: %s from the readings %.5g, truth %.5g (%+.2f %%, tol %g %%)",
		      what, a->name, own, truth, 100 * (own / truth - 1), 100 * a->tol);
		check(!within(a, truth * (1 + 1.2 * a->tol) + a->tol_abs, truth) &&
			      !within(a, truth * (1 - 1.2 * a->tol) - a->tol_abs, truth),
		      "%s: %s off by 1.2 tol misses the mark", what, a->name);
	}
	free(cmds);
	bench_free(b);
}

/* The truths as closed forms written here: the rig's K moves wn by its
 * square root, and a neighbour's answer (the opposite corner) misses. */
static void test_truths(const double *lo, const double *hi)
{
	eng_session *s = session_new(&lab_forced, 1);
	double wn_lo, wn_hi, z, zt;
	char *cause = NULL;

	forced_answers[FORCED_ANS_WN].truth(lo, s, &wn_lo, &cause);
	forced_answers[FORCED_ANS_WN].truth(hi, s, &wn_hi, &cause);
	check_rel(wn_lo, sqrt(K0 * lo[FORCED_VARY_K] * A0 * A0 / I0), 1e-12, "wn's truth, low corner");
	check(!within(&forced_answers[FORCED_ANS_WN], wn_lo, wn_hi),
	      "wn: the low corner's %.5g misses the high corner's %.5g", wn_lo, wn_hi);
	forced_answers[FORCED_ANS_ZETA_TELLUS].truth(hi, s, &z, &cause);
	zt = (CAIR0 * hi[FORCED_VARY_AIR] + KAPPA * MU_TELLUS * hi[FORCED_VARY_TELLUS] * DC0 * DC0) /
	     (2 * sqrt(K0 * hi[FORCED_VARY_K] * A0 * A0 * I0));
	check_rel(z, zt, 1e-12, "zeta_tellus's truth, high corner");
	for (size_t i = FORCED_ANS_ZETA_NONE; i < FORCED_NANSWERS; i++) {
		double a, c;

		forced_answers[i].truth(lo, s, &a, &cause);
		forced_answers[i].truth(hi, s, &c, &cause);
		check(!within(&forced_answers[i], a, c), "%s: the low corner's %.4g misses the high's %.4g",
		      forced_answers[i].name, a, c);
	}
	session_free(s);
}

/* Factors of 1: the very readings of a bench outside a class. */
static void test_ones(void)
{
	const double one[FORCED_NVARY] = { 1, 1, 1, 1, 1 };
	eng_bench *a = rig_bench_of(&lab_forced, one, 9), *b = new_bench(&lab_forced, 9);
	const char *script = "set oil vitrea; set speed 700; set range 1; start; wait 8; record; "
			     "set oil tellus; wait 8; record";
	char *err = NULL;
	int same = 1;

	check(run(a, script, &err) == 0 && run(b, script, &err) == 0, "both run (%s)",
	      err ? err : "");
	for (size_t k = 0; k < 2 && k < a->sess->nreadings; k++)
		same &= reading_get(a->sess->readings[k], "meter_V", NAN) ==
			reading_get(b->sess->readings[k], "meter_V", NAN);
	check(same && a->sess->nreadings == 2, "factors 1 read as outside a class");
	bench_free(a);
	bench_free(b);
}

int main(void)
{
	double lo[FORCED_NVARY], hi[FORCED_NVARY], meter[FORCED_NVARY];

	for (size_t j = 0; j < FORCED_NVARY; j++) {
		lo[j] = 1 - forced_vary[j].spread;
		hi[j] = 1 + forced_vary[j].spread;
	}
	/* Hardest on the meter: the resonance lowest, towards the readings
	 * just below it on the lower range, the shake strongest, the damping
	 * least. */
	memcpy(meter, lo, sizeof meter);
	meter[FORCED_VARY_MUE] = hi[FORCED_VARY_MUE];
	test_physics(lo, "low corner");
	test_physics(hi, "high corner");
	test_truths(lo, hi);
	test_sheet(lo, 11, "sheet, low corner");
	test_sheet(hi, 12, "sheet, high corner");
	test_sheet(meter, 13, "sheet, the meter's corner");
	test_ones();
	return check_done();
}
