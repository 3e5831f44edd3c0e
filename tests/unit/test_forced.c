/*
 * tests/unit/test_forced.c - the forced-vibration bench through the command
 * language, against the closed-form steady state of a rotating-unbalance
 * excitation:
 *   theta_0 = (mue dex / I) r^2 / sqrt((1 - r^2)^2 + (2 nu r)^2),
 *   lag = atan2(2 nu r, 1 - r^2),  r = W / p,  p = sqrt(K a^2 / I),
 *   nu = (C_air + c dc^2) / (2 I p),  I = mbar L^2/3 + Mex dex^2,
 * C_air = 4.75 0.5^2 N m s/rad the air and pivot's, wherever the dashpot
 * is, and the behaviour of its instruments: transients, the voltmeter's
 * pin, overload and repair, the oils, refusals and determinism.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/forced.h"
#include "../../saves/session_file.h"
#include "bench_check.h"

/* Closed form at the pickup for the default rig with the dashpot's c at dc. */
static void closed_form_at(double c, double dc, double speed_rpm, double *amp_mm,
			   double *lag_deg)
{
	double I = 2.0 * 0.8 * 0.8 / 3 + 4.0 * 0.4 * 0.4, ka2 = 3000 * 0.7 * 0.7;
	double p = sqrt(ka2 / I), nu = (4.75 * 0.5 * 0.5 + c * dc * dc) / (2 * I * p);
	double W = 2 * M_PI * speed_rpm / 2 / 60, r = W / p;

	*amp_mm = 1000 * 0.75 * (2e-4 * 0.4 / I) * r * r / hypot(1 - r * r, 2 * nu * r);
	*lag_deg = 180 / M_PI * atan2(2 * nu * r, 1 - r * r);
}

static void closed_form(double c, double speed_rpm, double *amp_mm, double *lag_deg)
{
	closed_form_at(c, 0.5, speed_rpm, amp_mm, lag_deg);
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
	} oils[] = { { "none", 0 }, { "tellus", 236 * 0.06 }, { "vitrea", 236 * 0.25 } };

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

	closed_form(236 * 0.06, 900, &want_a, &want_p);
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
	/* with noise and the motor's lag the same holds, whatever the seed */
	for (unsigned long seed = 1; seed <= 5; seed++) {
		b = new_bench(&lab_forced, seed);
		run(b, "set gain 1; set range 10; set speed 600; start; wait 40; "
		       "set speed 700; wait 1.5; record; wait 40; record",
		    &err);
		early = reading_get(b->sess->readings[0], "amplitude_mm", NAN);
		settled = reading_get(b->sess->readings[1], "amplitude_mm", NAN);
		check(fabs(early / settled - 1) > 0.2, "and on the real rig, seed %lu: %.0f%% off", seed,
		      100 * fabs(early / settled - 1));
		bench_free(b);
	}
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
	double worst = 0;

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
	bench_free(b);
	/* Each filling's level moves c by up to 5 %, evenly: over ten seeds
	 * each within it, and (ten draws) one at least beyond 2.5 %. */
	for (unsigned long seed = 1; seed <= 10; seed++) {
		double c;

		b = new_bench(&lab_forced, seed);
		run(b, "set oil tellus; set temp 30", &err);
		c = b->params[FORCED_C];
		check_rel(c, 236 * 0.06 * exp(-0.045 * 10), 0.05 + 1e-9,
			  "seed %lu: warm Tellus is thinner: c follows mu20 exp(-0.045 (T - 20)) "
			  "(+-5%% oil level)",
			  seed);
		worst = fmax(worst, fabs(c / (236 * 0.06 * exp(-0.045 * 10)) - 1));
		bench_free(b);
	}
	check(worst > 0.025, "the oil level moves c by up to %.1f%% over ten fillings", 100 * worst);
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

/* The dashpot moved along the bar: its own c goes with dc^2, the air and
 * the pivot do not move with it. At resonance, where damping is all. */
static void test_dashpot_position(void)
{
	static const struct {
		const char *oil;
		double c, dc;
	} cases[] = { { "none", 0, 0.8 }, { "none", 0, 0.2 }, { "tellus", 236 * 0.06, 0.8 } };

	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		eng_bench *b = new_bench(&lab_forced, 1);
		char *err = NULL, *s;
		double want_a, want_p, gain, range;

		closed_form_at(cases[k].c, cases[k].dc, 709, &want_a, &want_p);
		pick_range(want_a, 709, &gain, &range);
		s = xasprintf("set ideal 1; set oil %s; set dc %g; set gain %g; set range %g; "
			      "set speed 709; start; wait 120; record",
			      cases[k].oil, cases[k].dc, gain, range);
		check(run(b, s, &err) == 0 && last(b), "oil %s, dashpot at %g m: runs (%s)",
		      cases[k].oil, cases[k].dc, err ? err : "ok");
		check_rel(last(b) ? reading_get(last(b), "amplitude_mm", NAN) : NAN, want_a, 0.005,
			  "oil %s, dashpot at %g m: the amplitude at resonance", cases[k].oil,
			  cases[k].dc);
		free(s);
		free(err);
		bench_free(b);
	}
}

/* The signal's rms at the pickup on the default rig, no oil, at a motor
 * speed: what the voltmeter reads with gain 1 in VEL mode. */
static double signal_rms(double speed_rpm)
{
	double amp, lag, W = 2 * M_PI * speed_rpm / 2 / 60;

	closed_form(0, speed_rpm, &amp, &lag);
	return 0.044 * amp * W / M_SQRT2;
}

/* The pointer stops at its pin just past full scale: nothing shown or
 * recorded lies beyond it, and a reading past full scale says so. */
static void test_over_range(void)
{
	eng_bench *b = new_bench(&lab_forced, 1);
	char *err = NULL, *s;
	double rpm = 600;
	const lab_reading *r;
	lab_view v;

	/* a speed where the signal is 2 % to 8 % past the 1 V range: the
	 * pointer sits on its pin but is not driven hard enough to bend */
	while (rpm < 709 && !(signal_rms(rpm) > 1.02 && signal_rms(rpm) < 1.08))
		rpm += 0.5;
	check(rpm < 709, "%.1f rev/min gives %.3f V rms with no oil", rpm, signal_rms(rpm));
	s = xasprintf("set ideal 1; set gain 1; set range 10; set speed %g; start; wait 120; "
		      "set range 1; wait 5; record",
		      rpm);
	run(b, s, &err);
	free(s);
	r = last(b);
	check(r && strcmp(reading_word(r, "meter"), "over") == 0,
	      "%.3f V on the 1 V range: the reading says meter=over (%s)", signal_rms(rpm),
	      r ? reading_word(r, "meter") : "none");
	check(r && reading_get(r, "meter_V", NAN) == 1 && !reading_field(r, "amplitude_mm"),
	      "and keeps the full scale, 1 V, with no amplitude (meter_V %g)",
	      r ? reading_get(r, "meter_V", NAN) : NAN);
	bench_free(b);
	/* twice the range, read within the second before it bends */
	b = new_bench(&lab_forced, 1);
	rpm = 600;
	while (rpm < 709 && !(signal_rms(rpm) > 2.1 && signal_rms(rpm) < 2.2))
		rpm += 0.5;
	s = xasprintf("set gain 1; set range 3; set speed %g; start; wait 120; set range 1; "
		      "wait 0.5; record",
		      rpm);
	run(b, s, &err);
	free(s);
	r = last(b);
	check(r && strcmp(reading_word(r, "meter"), "over") == 0 &&
		      reading_get(r, "meter_V", NAN) <= 1,
	      "%.3f V, half a second on the 1 V range: meter=over and %g V, not beyond the range",
	      signal_rms(rpm), r ? reading_get(r, "meter_V", NAN) : NAN);
	memset(&v, 0, sizeof v);
	b->lab->view(b->model, &v);
	check(v.readouts[FORCED_RO_METER] <= 1.05 * v.readouts[FORCED_RO_RANGE],
	      "the pointer, drawn from the meter's readout, shows no more than its pin, 1.05 of "
	      "full scale (%.4g V on the %g V range)",
	      v.readouts[FORCED_RO_METER], v.readouts[FORCED_RO_RANGE]);
	run(b, "wait 2; record", &err);
	check(strcmp(reading_word(last(b), "meter"), "damaged") == 0,
	      "held there past a second it bends, as before");
	free(err);
	bench_free(b);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_steady_state();
	test_disp_mode();
	test_transient();
	test_overload();
	test_dashpot_position();
	test_over_range();
	test_refusals_and_states();
	test_determinism();
	return check_done();
}
