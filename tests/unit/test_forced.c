/*
 * tests/unit/test_forced.c - the forced-vibration bench through the command
 * language, against the closed-form steady state of a rotating-unbalance
 * excitation:
 *   theta_0 = (mue dex / I) r^2 / sqrt((1 - r^2)^2 + (2 nu r)^2),
 *   lag = atan2(2 nu r, 1 - r^2),  r = W / p,  p = sqrt(K a^2 / I),
 *   nu = c dc^2 / (2 I p),  I = mbar L^2/3 + Mex dex^2,
 * and the behaviour of its instruments: transients, the voltmeter's
 * overload and repair, the oils, refusals and determinism.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/forced.h"
#include "../../saves/session_file.h"
#include "bench_check.h"

/* Closed form at the pickup for the default rig with damper c. */
static void closed_form(double c, double speed_rpm, double *amp_mm, double *lag_deg)
{
	double I = 2.0 * 0.8 * 0.8 / 3 + 4.0 * 0.4 * 0.4, ka2 = 3000 * 0.7 * 0.7;
	double p = sqrt(ka2 / I), nu = c * 0.5 * 0.5 / (2 * I * p);
	double W = 2 * M_PI * speed_rpm / 2 / 60, r = W / p;

	*amp_mm = 1000 * 0.75 * (2e-4 * 0.4 / I) * r * r / hypot(1 - r * r, 2 * nu * r);
	*lag_deg = 180 / M_PI * atan2(2 * nu * r, 1 - r * r);
}

/* A gain and range that keep the pointer under full scale through the
 * beats of the transient after a step, as a careful student chooses them. */
static void pick_range(double amp_mm, double speed_rpm, double *gain, double *range)
{
	static const double ranges[] = { 0.003, 0.01, 0.03, 0.1, 0.3, 1, 3, 10 };
	double W = 2 * M_PI * speed_rpm / 2 / 60, vrms = 0.044 * amp_mm * W / M_SQRT2;

	*gain = vrms < 0.001 ? 100 : vrms < 0.01 ? 10 : 1;
	*range = 10;
	for (int i = 0; i < 8; i++)
		if (ranges[i] > 3 * vrms * *gain) {
			*range = ranges[i];
			break;
		}
}

static void test_steady_state(void)
{
	static const struct {
		const char *oil;
		double c;
	} oils[] = { { "none", 4.75 }, { "tellus", 4.75 + 236 * 0.06 }, { "vitrea", 4.75 + 236 * 0.25 } };

	for (size_t o = 0; o < 3; o++) {
		eng_bench *b = new_bench(&lab_forced, 1);
		char *err = NULL, *s;
		double worst_a = 0, worst_p = 0;
		int n = 0, ok = 1;

		s = xasprintf("set ideal 1; set oil %s; strobe on; start", oils[o].oil);
		ok &= run(b, s, &err) == 0;
		free(s);
		ok &= check_rel(b->params[FORCED_C], oils[o].c, 1e-9, "oil %s sets c", oils[o].oil);
		for (double rpm = 100; rpm <= 1500; rpm += rpm >= 600 && rpm < 800 ? 10 : 100) {
			double want_a, want_p, gain, range;
			const lab_reading *r;

			closed_form(oils[o].c, rpm, &want_a, &want_p);
			pick_range(want_a, rpm, &gain, &range);
			/* settle: the transient dies as exp(-nu p t), nu p >= 0.55 /s */
			s = xasprintf("set speed %g; set gain %g; set range %g; wait 40; record", rpm, gain,
				      range);
			if (run(b, s, &err)) {
				check(0, "%s %g rev/min: %s", oils[o].oil, rpm, err);
				free(err);
				err = NULL;
			}
			free(s);
			r = last(b);
			worst_a = fmax(worst_a, fabs(reading_get(r, "amplitude_mm", NAN) / want_a - 1));
			worst_p = fmax(worst_p, fabs(reading_get(r, "phase_deg", NAN) - want_p));
			if (!(fabs(reading_get(r, "amplitude_mm", NAN) / want_a - 1) <= 0.005))
				check(0, "%s %g rev/min: amplitude %.6g mm, closed form %.6g (meter %s)",
				      oils[o].oil, rpm, reading_get(r, "amplitude_mm", NAN), want_a,
				      reading_word(r, "meter"));
			n++;
		}
		check(worst_a <= 0.005, "ideal, %s: amplitude_mm within 0.5%% of the closed form at all "
					"%d speeds (worst %.3f%%)",
		      oils[o].oil, n, 100 * worst_a);
		check(worst_p <= 1.0, "ideal, %s: phase within 1 deg at all %d speeds (worst %.3f deg)",
		      oils[o].oil, n, worst_p);
		bench_free(b);
	}
}

static void test_disp_mode(void)
{
	eng_bench *b = new_bench(&lab_forced, 1);
	char *err = NULL;
	double want_a, want_p;

	closed_form(4.75 + 236 * 0.06, 900, &want_a, &want_p);
	run(b, "set ideal 1; set oil tellus; set mode disp; set range 0.3; set speed 900; start; "
	       "wait 30; record",
	    &err);
	check_rel(reading_get(last(b), "amplitude_mm", NAN), want_a, 0.005,
		  "DISP mode: amplitude_mm from the integrated signal");
	bench_free(b);
}

/* A reading straight after a speed step is not the steady one. */
static void test_transient(void)
{
	eng_bench *b = new_bench(&lab_forced, 1);
	char *err = NULL;
	double early, settled;

	run(b, "set ideal 1; set gain 1; set range 10; set speed 600; start; wait 40; "
	       "set speed 700; wait 1.5; record; wait 40; record",
	    &err);
	early = reading_get(b->sess->readings[0], "amplitude_mm", NAN);
	settled = reading_get(b->sess->readings[1], "amplitude_mm", NAN);
	check(fabs(early / settled - 1) > 0.2,
	      "1.5 s after a step to 700 rev/min the reading is %.0f%% off the settled one",
	      100 * fabs(early / settled - 1));
	bench_free(b);
	/* with noise and the motor's lag the same holds */
	b = new_bench(&lab_forced, 2);
	run(b, "set gain 1; set range 10; set speed 600; start; wait 40; "
	       "set speed 700; wait 1.5; record; wait 40; record",
	    &err);
	early = reading_get(b->sess->readings[0], "amplitude_mm", NAN);
	settled = reading_get(b->sess->readings[1], "amplitude_mm", NAN);
	check(fabs(early / settled - 1) > 0.2, "and on the real rig: %.0f%% off",
	      100 * fabs(early / settled - 1));
	bench_free(b);
}

static void test_overload(void)
{
	eng_bench *b = new_bench(&lab_forced, 3);
	char *err = NULL;
	const lab_reading *r;

	run(b, "set speed 705; set gain 1; set range 0.1; start; wait 20; record", &err);
	r = last(b);
	check(r && strcmp(reading_word(r, "meter"), "damaged") == 0 && !reading_field(r, "meter_V"),
	      "a signal far past full scale bends the pointer: the reading says damaged, no value");
	check(reading_get(r, "damages", 0) == 1, "the damage is counted in the reading");
	run(b, "wait 5; record", &err);
	check(b->sess->nreadings == 2 && !reading_field(last(b), "meter_V"),
	      "a damaged meter reads nothing until repair, and the reading is still kept");
	run(b, "set range 10; repair; wait 5; record", &err);
	r = last(b);
	check(strcmp(reading_word(r, "meter"), "ok") == 0 && reading_get(r, "meter_V", 0) > 0,
	      "after repair (and a safe range) it reads again: %.4g V", reading_get(r, "meter_V", 0));
	check(b->sess->nreadings == 3, "no reading was lost (%zu of 3)", b->sess->nreadings);
	bench_free(b);
}

static void test_refusals_and_states(void)
{
	eng_bench *b = new_bench(&lab_forced, 1);
	strbuf out;
	char *err = NULL;

	refuse(b, "set range 2", "ranges are");
	refuse(b, "set gain 5", "1, 10 or 100");
	refuse(b, "set oil water", "none, tellus, vitrea");
	refuse(b, "set speed 5000", "0 to 1800");
	refuse(b, "set dex 1.2", "beyond L");
	refuse(b, "strobe maybe", "on or off");
	sb_init(&out);
	check(bench_exec(b, "stop", &out, &err) == 0 && strstr(out.s, "already stopped"),
	      "stop when stopped only says so");
	sb_clear(&out);
	check(bench_exec(b, "repair", &out, &err) == 0 && strstr(out.s, "not damaged"),
	      "repair of a good meter only says so");
	sb_free(&out);
	run(b, "set c 30", &err);
	check(b->params[FORCED_C] == 30, "set c overrides the oil's damper");
	run(b, "set temp 30", &err);
	check(b->params[FORCED_C] == 30, "a custom damper ignores the oil temperature");
	run(b, "set oil tellus; set temp 30", &err);
	check_rel(b->params[FORCED_C], 4.75 + 236 * 0.06 * exp(-0.045 * 10), 0.051,
		  "warm Tellus is thinner: c follows mu20 exp(-0.045 (T - 20)) (+-5%% oil level)");
	bench_free(b);
}

static void test_determinism(void)
{
	static const char script[] = "set gain 10; set range 3; start; strobe on\n"
				     "set speed 600; wait 15; record; set speed 700; wait 15; record\n"
				     "set oil tellus; set speed 650; wait 10; record\n";
	eng_bench *a = new_bench(&lab_forced, 9), *b = new_bench(&lab_forced, 9), *r;
	char *err = NULL;
	strbuf ta, tb, tr;

	run(a, script, &err);
	run(b, script, &err);
	sb_init(&ta);
	sb_init(&tb);
	sb_init(&tr);
	session_format(a->sess, &ta);
	session_format(b->sess, &tb);
	check(strcmp(ta.s, tb.s) == 0, "same script and seed: identical session");
	r = bench_from_session(a->sess, &err);
	if (r)
		session_format(r->sess, &tr);
	check(r && strcmp(ta.s, tr.s) == 0, "the session replays from its log to the same readings");
	sb_free(&ta);
	sb_free(&tb);
	sb_free(&tr);
	bench_free(a);
	bench_free(b);
	bench_free(r);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_steady_state();
	test_disp_mode();
	test_transient();
	test_overload();
	test_refusals_and_states();
	test_determinism();
	return check_done();
}
