/*
 * tests/unit/test_class_servo.c - the servo bench on a class's rig
 * (labs/servo_class.c): with the factors at the spreads' corners and in
 * the middle,
 *
 *  - the model follows them: gyro/tacho of a sweep against the gear's
 *    closed form kgyro/(ktacho i) (cg s + Cr)/(J2 s^2 + (cg + F2) s + Cr)
 *    with Cr and cg times their factors, and the twist of the teeth at a
 *    steady rate, d = b + (F2 w2 + Mc)/Cr, with the play, Mc and Cr times
 *    theirs; while params still shows the labels;
 *  - the sheet's step 5 (the sweep on the normal gear, over the decade
 *    about its resonance) gives own() within the answers' tolerance of truth(), truth()
 *    being checked against the peak of the closed form found here on a
 *    dense grid; and a value just outside the tolerance is judged wrong.
 *
 * With every factor 1 the bench is the one test_servo*.c hold.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/session.h"
#include "../../labs/servo.h"
#include "../../labs/servo_bench.h"
#include "bench_check.h"
#include "class_check.h"

/* The corners and the middle of servo_vary's spreads: Cr, cg, play,
 * friction. */
static const double rigs[][SERVO_NVARY] = {
	{ 1, 1, 1, 1 },
	{ 0.8, 0.75, 0.75, 0.75 },
	{ 1.2, 1.25, 1.25, 1.25 },
	{ 0.8, 1.25, 1.25, 0.75 },
	{ 1.2, 0.75, 0.75, 1.25 },
};
#define NRIGS (sizeof rigs / sizeof rigs[0])

static double complex gyro_tacho(double f, double i, double j2, double cr, double cg, double f2,
				 double kt, double kg)
{
	double complex s = I * 2 * M_PI * f;

	return kg / (kt * i) * (cg * s + cr) / (j2 * s * s + (cg + f2) * s + cr);
}

/* test_servo.c's rig, without play or dry friction, its Cr and cg the
 * rig's factors off the labels: the analyser's gyro/tacho within the same
 * 0.1 dB and 1 deg of the closed form on the true values. */
static void test_follows_gear(const double *fa)
{
	eng_bench *b = rig_bench_of(&lab_servo, fa, 3);
	char *err = NULL;
	double cr = 2e7 * fa[SERVO_VARY_CR], cg = 6e4 * fa[SERVO_VARY_CG];
	double worst = 0, worst_deg = 0, worst_label = 0;
	size_t n;

	check(run(b,
		  "set ideal 1; set backlash 0; set Ms 0; set Mc 0; set deadzone 0; set i 200; "
		  "set J2 4000; set Cr 2e7; set cg 6e4; set F2 2000; set ktacho 0.08; "
		  "set kgyro 5; sweep 2 50 5\n",
		  &err) == 0,
	      "rig Cr x %.2f cg x %.2f: the sweep runs (%s)", fa[0], fa[1], err ? err : "ok");
	free(err);
	n = b->sess->nreadings;
	for (size_t k = 0; k < n; k++) {
		const lab_reading *r = b->sess->readings[k];
		double f = reading_get(r, "freq_hz", NAN);
		double complex h = gyro_tacho(f, 200, 4000, cr, cg, 2000, 0.08, 5);
		double complex h0 = gyro_tacho(f, 200, 4000, 2e7, 6e4, 2000, 0.08, 5);
		double db = reading_get(r, "gyro_tacho_db", NAN);
		double ddeg = reading_get(r, "gyro_tacho_deg", NAN) - carg(h) * 180 / M_PI;

		ddeg -= 360 * round(ddeg / 360);
		worst = fmax(worst, fabs(db - 20 * log10(cabs(h))));
		worst_deg = fmax(worst_deg, fabs(ddeg));
		worst_label = fmax(worst_label, fabs(db - 20 * log10(cabs(h0))));
	}
	check(n == 5 && worst < 0.1 && worst_deg < 1,
	      "rig Cr x %.2f cg x %.2f: gyro/tacho within 0.1 dB and 1 deg of the closed form "
	      "on the true gear (worst %.4f dB, %.3f deg)",
	      fa[0], fa[1], worst, worst_deg);
	if (fa[SERVO_VARY_CR] != 1)
		check(worst_label > 1, "rig Cr x %.2f: the labels' closed form misses by %.2f dB",
		      fa[0], worst_label);
	check(b->params[SERVO_CR] == 2e7 && lab_servo.get(b->model, SERVO_CR) == 2e7 &&
		      lab_servo.get(b->model, SERVO_CG) == 6e4,
	      "rig Cr x %.2f: params and get show the labels Cr 2e7, cg 6e4", fa[0]);
	bench_free(b);
}

/* At a steady 60 mrad/s, the load's acceleration 0 and the twist's rate
 * 0: the teeth carry F2 w2 + Mc, so d = theta1 - theta2 = b + (F2 w2 +
 * Mc)/Cr with the rig's play b, Coulomb friction and stiffness. */
static void test_follows_play(const double *fa)
{
	eng_bench *b = rig_bench_of(&lab_servo, fa, 5);
	char *err = NULL;
	double y[SERVO_NSTATE], d, want, b_half, mc, cr;

	check(run(b, "set ideal 1; set noise 0; track const 60; wait 15\n", &err) == 0,
	      "rig play x %.2f: the drive runs (%s)", fa[SERVO_VARY_PLAY], err ? err : "ok");
	free(err);
	servo_model_state(b->model->sm, y);
	b_half = 1.0e-3 / 2 * fa[SERVO_VARY_PLAY];
	mc = 1800 * fa[SERVO_VARY_FRICTION];
	cr = 5.2e7 * fa[SERVO_VARY_CR];
	d = y[0] - y[2];
	want = b_half + (500 * y[3] + mc) / cr;
	check(fabs(y[3] - 0.06) < 1e-4 && fabs(d - want) < 1e-3 * (want - b_half),
	      "rig play x %.2f Mc x %.2f Cr x %.2f: w2 %.6f rad/s, twist %.8g rad, want "
	      "%.8g (within 0.1 %% of the load's share %.3g)",
	      fa[SERVO_VARY_PLAY], fa[SERVO_VARY_FRICTION], fa[SERVO_VARY_CR], y[3], d, want,
	      want - b_half);
	check(lab_servo.get(b->model, SERVO_BACKLASH) == 1 && lab_servo.get(b->model, SERVO_MC) == 1800,
	      "rig play x %.2f: get shows the labels backlash 1, Mc 1800", fa[SERVO_VARY_PLAY]);
	bench_free(b);
}

/* The peak of the gear's |gyro/tacho| on a grid 1e-5 apart in log w,
 * refined by a parabola: independent of servo_class.c's closed form. */
static double grid_peak(double cr, double cg, double j2, double f2)
{
	double w0 = sqrt(cr / j2), best = 0, lw = 0, step = 1e-5;

	for (double l = log(w0 / 2); l < log(w0 * 2); l += step) {
		double complex s = I * exp(l);
		double g = cabs((cg * s + cr) / (j2 * s * s + (cg + f2) * s + cr));

		if (g > best) {
			best = g;
			lw = l;
		}
	}
	return exp(lw);
}

/* The sheet's step 5 with the sweep cut to the decade about the
 * resonance, the points as close as the sheet's (8 % apart): the sheet's
 * own sweeps, from 0.1 Hz, cost ten times the time and are what
 * labs/servo.md's figures were measured on. */
static const char sheet_sweeps[] = "track const 60; wait 10\n"
				   "sweep 5 50 30 10\n";

static void test_answers(const double *fa, unsigned long seed)
{
	eng_bench *b = rig_bench_of(&lab_servo, fa, seed);
	char *err = NULL;
	static const enum servo_gear gears[SERVO_NANSWERS] = { SERVO_GEAR_NORMAL };

	check(run(b, sheet_sweeps, &err) == 0, "rig Cr x %.2f cg x %.2f: the sheet's sweep (%s)",
	      fa[0], fa[1], err ? err : "ok");
	free(err);
	for (size_t k = 0; k < SERVO_NANSWERS; k++) {
		const lab_answer *a = &servo_answers[k];
		const servo_gear_data *g = &servo_gears[gears[k]];
		double truth = NAN, own = NAN, want;
		char *cause = NULL;
		int rt = a->truth(fa, b->sess, &truth, &cause), ro;

		free(cause);
		cause = NULL;
		ro = a->own(b->sess, &own, &cause);
		want = grid_peak(g->cr * fa[SERVO_VARY_CR], g->cg * fa[SERVO_VARY_CG], 2500, 500);
		check(rt == 0 && fabs(truth / want - 1) < 1e-4,
		      "rig Cr x %.2f cg x %.2f: %s's truth %.6g rad/s, the closed form's peak "
		      "%.6g",
		      fa[0], fa[1], a->name, truth, want);
		check(ro == 0 && within(a, own, truth),
		      "rig Cr x %.2f cg x %.2f: %s from the readings %.5g rad/s, %+.2f %% off the "
		      "truth %.5g (tolerance %.0f %%) (%s)",
		      fa[0], fa[1], a->name, own, 100 * (own / truth - 1), truth, 100 * a->tol,
		      cause ? cause : "ok");
		check(!within(a, truth * (1 + 1.01 * a->tol), truth) &&
			      !within(a, truth * (1 - 1.01 * a->tol), truth),
		      "rig Cr x %.2f: %s just outside the tolerance either way is wrong", fa[0],
		      a->name);
		free(cause);
	}
	bench_free(b);
}

/* No sweep, no answer: own() says what to take; a label's own resonance on
 * a rig 20 % stiffer misses the truth. */
static void test_no_readings(void)
{
	eng_bench *b = rig_bench_of(&lab_servo, rigs[2], 1);
	double v = NAN, t = NAN;
	char *cause = NULL;
	int ro = servo_answers[SERVO_ANS_WR].own(b->sess, &v, &cause);

	check(ro == -1 && cause && strstr(cause, "sweep"),
	      "no sweep: own says what readings it needs (%s)", cause ? cause : "nothing");
	free(cause);
	cause = NULL;
	servo_answers[SERVO_ANS_WR].truth(rigs[2], b->sess, &t, &cause);
	check(!within(&servo_answers[SERVO_ANS_WR], grid_peak(5.2e7, 1.27e5, 2500, 500), t),
	      "rig Cr x 1.2: the labels' resonance is judged wrong against the truth %.5g", t);
	free(cause);
	bench_free(b);
}

int main(void)
{
	for (size_t k = 0; k < NRIGS; k++) {
		test_follows_gear(rigs[k]);
		test_follows_play(rigs[k]);
		test_answers(rigs[k], 7 + k);
	}
	test_no_readings();
	return check_done();
}
