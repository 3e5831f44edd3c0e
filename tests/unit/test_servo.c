/*
 * tests/unit/test_servo.c - the servo bench (labs/servo.c) through the
 * command language: a sweep records a reading a point with the fields the
 * analysis reads, its gyro/tacho against issue 10's closed form on a rig
 * other than the defaults, the sweep's readings the same however time is
 * chopped, record's recorder window and reversal figures, and each bad
 * input refused with nothing changed.
 *
 * The bench is not ready (no sheet or analysis yet): the test drives a
 * copy of its table marked ready, which is what registering it will do.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/servo.h"
#include "bench_check.h"

static lab_ops ready_servo;

static const char *const point_fields[] = { "freq_hz",       "gyro_tacho_db",  "gyro_tacho_deg",
					    "tacho_pump_db", "tacho_pump_deg", "gyro_pump_db",
					    "gyro_pump_deg" };

/* Issue 10's "Must hold": kgyro/(ktacho i) (cg s + Cr)/(J2 s^2 + (cg + F2) s + Cr). */
static double complex gyro_tacho(double f, double i, double j2, double cr, double cg, double f2,
				 double kt, double kg)
{
	double complex s = I * 2 * M_PI * f;

	return kg / (kt * i) * (cg * s + cr) / (j2 * s * s + (cg + f2) * s + cr);
}

/* No dead zone either: with the default PI's 10 rad/s cut-off, the closed
 * loop's sine moves the pump angle far less than the 3 mrad dead zone at the
 * higher frequencies, so the motor would not move at all and there would be
 * no ratio to read (labs/servo.md, "Defaults", kp and ki). */
static const char rig[] =
    "set backlash 0; set Ms 0; set Mc 0; set deadzone 0; "
    "set i 200; set J2 4000; set Cr 2e7; set cg 6e4; set F2 2000; set ktacho 0.08; "
    "set kgyro 5";

/* instruments: "set ideal 1", or ideal 0 with noise 0, where the pens lag
 * (and nothing random is on): the analyser reads the signals themselves,
 * and its ratios hold to the closed form all the same. With ideal 0 the
 * gear's 1 % mesh-stiffness ripple is on too (the play is 0 here, so its
 * eccentricity is not): it smears the resonance a little, worst 0.065 dB
 * open and 0.035 closed, inside the 0.1 dB the ideal gear's closed form is
 * held to. */
static void test_sweep_closed_form(const char *loop, const char *instruments, const char *extra)
{
	eng_bench *b = new_bench(&ready_servo, 3);
	char *err = NULL, script[600];
	double worst_db = 0, worst_deg = 0;
	int whole = 1;
	size_t n;

	snprintf(script, sizeof script, "%s; %s; %s; set loop %s; sweep 0.5 50 9\n", instruments,
		 rig, extra, loop);
	check(run(b, script, &err) == 0, "%s loop: the sweep runs as a script (%s)", loop,
	      err ? err : "ok");
	free(err);
	n = b->sess->nreadings;
	check(n == 9, "%s loop: a 9-point sweep records 9 readings by itself (%zu)", loop, n);
	check(!ready_servo.busy(b->model), "%s loop: the script waited for the sweep to end", loop);
	for (size_t k = 0; k < n; k++) {
		const lab_reading *r = b->sess->readings[k];
		double f = reading_get(r, "freq_hz", NAN), want_f = 0.5 * pow(100, k / 8.0);
		double complex h = gyro_tacho(f, 200, 4000, 2e7, 6e4, 2000, 0.08, 5);
		double db = reading_get(r, "gyro_tacho_db", NAN);
		double deg = reading_get(r, "gyro_tacho_deg", NAN);
		double ddeg = deg - carg(h) * 180 / M_PI;

		for (size_t q = 0; q < sizeof point_fields / sizeof point_fields[0]; q++)
			whole = whole && isfinite(reading_get(r, point_fields[q], NAN));
		whole = whole && reading_word(r, "gear") && reading_word(r, "loop") &&
			reading_word(r, "drive") && strcmp(reading_word(r, "loop"), loop) == 0 &&
			reading_get(r, "J2", NAN) == 4000 && reading_get(r, "Cr", NAN) == 2e7 &&
			reading_get(r, "backlash", NAN) == 0;
		whole = whole && fabs(f / want_f - 1) < 0.01;
		ddeg -= 360 * round(ddeg / 360);
		worst_db = fmax(worst_db, fabs(db - 20 * log10(cabs(h))));
		worst_deg = fmax(worst_deg, fabs(ddeg));
	}
	check(whole,
	      "%s loop: every point has freq_hz (log-spaced 0.5..50), the six gains and "
	      "phases, the parameters and the words gear, loop, drive",
	      loop);
	check(n == 9 && worst_db < 0.1 && worst_deg < 1,
	      "%s loop, %s%s%s: gyro/tacho within 0.1 dB and 1 deg of the closed form (worst "
	      "%.4f dB, %.4f deg)",
	      loop, instruments, *extra ? "; " : "", extra, worst_db, worst_deg);
	bench_free(b);
}

/* The analyser's sign: in the open loop at a low frequency the load
 * follows the pump angle with little lag, so gyro/pump's phase is near 0
 * and its gain near kgyro Kq (V per mrad: 9 * 2 / 1000 -> -35 dB). */
static void test_open_loop_plant(void)
{
	eng_bench *b = new_bench(&ready_servo, 4);
	char *err = NULL;
	const lab_reading *r;

	check(run(b,
		  "set ideal 1; set backlash 0; set Ms 0; set Mc 0; set loop open; "
		  "set drive electric; sweep 0.05 0.1 2\n",
		  &err) == 0,
	      "open-loop sweep (%s)", err ? err : "ok");
	free(err);
	r = last(b);
	check(r && fabs(reading_get(r, "gyro_pump_db", NAN) - 20 * log10(9 * 2e-3)) < 0.5 &&
		  fabs(reading_get(r, "gyro_pump_deg", NAN)) < 10,
	      "open loop at 0.1 Hz: gyro/pump %.2f dB %.2f deg (about %.2f dB, 0 deg)",
	      r ? reading_get(r, "gyro_pump_db", NAN) : NAN,
	      r ? reading_get(r, "gyro_pump_deg", NAN) : NAN, 20 * log10(9 * 2e-3));
	bench_free(b);
}

/* The same sweep advanced in one call and in ragged pieces takes the same
 * readings, bit for bit. */
static void test_chopping(void)
{
	static const long pieces[] = { 1, 7, 13, 250, 3, 999, 2, 41 };
	double p[SERVO_NPARAMS];
	lab_model *a, *b;
	lab_reading *ra[8] = { 0 }, *rb[8] = { 0 };
	size_t na = 0, nb = 0;
	char *cause = NULL, *argv[3] = { "2", "20", "4" };
	strbuf out;
	int same = 1;
	long total = 20000, done = 0;

	for (size_t i = 0; i < SERVO_NPARAMS; i++)
		p[i] = servo_params[i].def;
	a = lab_servo.create(p, 5);
	b = lab_servo.create(p, 5);
	sb_init(&out);
	lab_servo.act(a, SERVO_ACT_SWEEP, 3, argv, &out, &cause);
	lab_servo.act(b, SERVO_ACT_SWEEP, 3, argv, &out, &cause);
	lab_servo.advance(a, total, &cause);
	for (lab_reading *r; (r = lab_servo.taken(a)) && na < 8;)
		ra[na++] = r;
	for (size_t k = 0; done < total; k = (k + 1) % 8) {
		long n = pieces[k] < total - done ? pieces[k] : total - done;

		lab_servo.advance(b, n, &cause);
		done += n;
		for (lab_reading *r; (r = lab_servo.taken(b)) && nb < 8;)
			rb[nb++] = r;
	}
	same = na == 4 && nb == 4;
	for (size_t k = 0; k < na && k < nb; k++)
		for (size_t q = 0; q < sizeof point_fields / sizeof point_fields[0]; q++) {
			double x = reading_get(ra[k], point_fields[q], NAN);
			double y = reading_get(rb[k], point_fields[q], NAN);

			same = same && memcmp(&x, &y, sizeof x) == 0 && ra[k]->tick == rb[k]->tick;
		}
	check(same,
	      "defaults (backlash, stick-slip): a 4-point sweep reads the same in one "
	      "advance and in ragged pieces (%zu and %zu points)",
	      na, nb);
	for (size_t k = 0; k < na; k++)
		reading_free(ra[k]);
	for (size_t k = 0; k < nb; k++)
		reading_free(rb[k]);
	sb_free(&out);
	free(cause);
	lab_servo.destroy(a);
	lab_servo.destroy(b);
}

/* record after a slow sine command: the recorder trace of the last
 * SERVO_REC_S and the reversal figures, with play and friction and
 * without; the test counts the stall from the trace itself. */
static const lab_reading *reversal_run(eng_bench *b, const char *setup)
{
	char *err = NULL, script[300];

	snprintf(script, sizeof script, "set noise 0; %s; track sine 2 0.05; wait 45; record\n",
		 setup);
	check(run(b, script, &err) == 0, "reversal run '%s' (%s)", setup, err ? err : "ok");
	free(err);
	return last(b);
}

static void test_record(void)
{
	eng_bench *b1 = new_bench(&ready_servo, 6), *b2 = new_bench(&ready_servo, 6);
	const lab_reading *with = reversal_run(b1, "set backlash 1");
	/* without: no play, no dry friction and no dead zone, the three things
	 * that stall a 10 rad/s loop at a reversal (labs/servo.md, "Procedure") */
	const lab_reading *without =
	    reversal_run(b2, "set backlash 0; set Ms 0; set Mc 0; set deadzone 0");
	const lab_trace *t = with ? reading_trace(with, "recorder") : NULL;
	static const char *const cols[] = { "t_s", "command", "pump", "tacho", "gyro" };
	int cols_ok = t && t->ncols == 5;
	double span = 0, stall_gyro = 0;

	for (size_t c = 0; cols_ok && c < 5; c++)
		cols_ok = strcmp(t->cols[c], cols[c]) == 0;
	if (t && t->nrows > 1)
		span = trace_at(t, t->nrows - 1, 0) - trace_at(t, 0, 0);
	check(cols_ok && fabs(span - (SERVO_REC_S - SERVO_REC_EVERY * LAB_DT)) < 1e-9 &&
		  fabs(trace_at(t, t->nrows - 1, 0) - 45) < 1e-9,
	      "record keeps the trace 'recorder' (t_s command pump tacho gyro) over the last "
	      "%g s, ending now (%.3f s)",
	      SERVO_REC_S, span);
	/* An independent count of the stall, from the trace's gyro column
	 * (noise 0: gyro = kgyro w2, kgyro 9 V s/rad). */
	for (size_t k = 0; t && k < t->nrows; k++) {
		double cmd = trace_at(t, k, 1), w2 = 1e3 * trace_at(t, k, 4) / 9;

		if (fabs(cmd) > 0.25 * 2 && fabs(w2) < 0.05 * 2)
			stall_gyro += SERVO_REC_EVERY * LAB_DT;
	}
	check(with && reading_get(with, "reversals", 0) == 2 &&
		  reading_get(without, "reversals", 0) == 2,
	      "20 s of a 0.05 Hz sine holds 2 reversals (%g, %g)",
	      reading_get(with, "reversals", NAN), reading_get(without, "reversals", NAN));
	check(with && fabs(reading_get(with, "stall_s", NAN) - stall_gyro) < 0.025 &&
		  reading_get(with, "stall_s", 0) > 2 * 0.2 &&
		  reading_get(without, "stall_s", 1) < 2 * 0.02,
	      "stall_s %.3f s (the trace says %.3f) with play and friction, %.3f s without",
	      reading_get(with, "stall_s", NAN), stall_gyro, reading_get(without, "stall_s", NAN));
	check(reading_get(with, "overshoot", 0) > 5 * reading_get(without, "overshoot", 1) &&
		  reading_get(with, "torque_sign_changes", 0) >= 2,
	      "overshoot %.3f mrad/s against %.4f; %g torque sign changes in the window",
	      reading_get(with, "overshoot", NAN), reading_get(without, "overshoot", NAN),
	      reading_get(with, "torque_sign_changes", NAN));
	check(!reading_field(with, "freq_hz") && reading_word(with, "gear") &&
		  reading_get(with, "kp", NAN) == servo_params[SERVO_KP].def,
	      "a plain record has the parameters and words but no analyser point");
	bench_free(b1);
	bench_free(b2);
}

/* Each bad input refused, saying why, with nothing in the log, no reading
 * and no sweep started. */
static void test_refusals(void)
{
	eng_bench *b = new_bench(&ready_servo, 8);
	static const char *const bad[][2] = {
		{ "sweep 10 1 5", "below TO_HZ" },
		{ "sweep 5 5 5", "below TO_HZ" },
		{ "sweep 1 10 201", "2 to 200" },
		{ "sweep 1 10 1", "2 to 200" },
		{ "sweep 1 10 2.5", "whole number" },
		{ "sweep 0.001 10 5", "0.01 to 100 Hz" },
		{ "sweep 1 200 5", "0.01 to 100 Hz" },
		{ "sweep 0.01 0.02 200", "simulated time" },
		{ "sweep one 10 5", "number" },
		{ "sweep 1 10", "FROM_HZ TO_HZ POINTS" },
		{ "inject 200", "0.01 to 100 Hz" },
		{ "inject 0.001 5", "0.01 to 100 Hz" },
		{ "inject 1 -3", "amplitude" },
		{ "track sine 2", "RATE (mrad/s) and HZ" },
		{ "track wobble 2", "const, triangle, sine or off" },
		{ "track const 1e6", "rate" },
		{ "disturb 100 0", "0.001 to 60 s" },
	};
	lab_model *m;
	double p[SERVO_NPARAMS];
	char *err = NULL;
	char *argv[3] = { "0.5", "5", "3" }, *inj[2] = { "2", "5" }, *off[1] = { "off" };
	char *cause = NULL;
	strbuf out;
	int rc;

	for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++)
		refuse(b, bad[k][0], bad[k][1]);
	check(b->sess->nreadings == 0 && !ready_servo.busy(b->model),
	      "after the refusals: no reading, no sweep");
	check(run(b, "track const 5; wait 1\n", &err) == 0, "a constant rate (%s)",
	      err ? err : "ok");
	refuse(b, "set gear split", "drive at rest");
	check(b->params[SERVO_CR] == servo_gears[SERVO_GEAR_NORMAL].cr,
	      "the refused gear change leaves the normal gear's Cr");
	bench_free(b);

	/* inject while a sweep runs: the bench's own table, as a front end
	 * that does not wait sees it */
	for (size_t i = 0; i < SERVO_NPARAMS; i++)
		p[i] = servo_params[i].def;
	m = lab_servo.create(p, 9);
	sb_init(&out);
	lab_servo.act(m, SERVO_ACT_SWEEP, 3, argv, &out, &cause);
	lab_servo.advance(m, 500, &cause);
	rc = lab_servo.act(m, SERVO_ACT_INJECT, 2, inj, &out, &cause);
	check(rc == -1 && cause && strstr(cause, "running a sweep") && lab_servo.busy(m),
	      "inject while a sweep runs is refused (%s) and the sweep goes on",
	      cause ? cause : "accepted");
	free(cause);
	cause = NULL;
	rc = lab_servo.act(m, SERVO_ACT_INJECT, 1, off, &out, &cause);
	check(rc == -1 && lab_servo.busy(m), "inject off during a sweep is refused too");
	free(cause);
	cause = NULL;
	rc = lab_servo.act(m, SERVO_ACT_SWEEP, 1, off, &out, &cause);
	check(rc == 0 && !lab_servo.busy(m), "sweep off stops it");
	sb_free(&out);
	free(cause);
	lab_servo.destroy(m);
}

/* inject by hand, then record: an analyser point on top of the recorder. */
static void test_inject_record(void)
{
	eng_bench *b = new_bench(&ready_servo, 10);
	char *err = NULL;
	const lab_reading *r;

	check(run(b, "inject 0.3 5; wait 8; record\n", &err) == 0, "inject and record (%s)",
	      err ? err : "ok");
	free(err);
	r = last(b);
	check(r && fabs(reading_get(r, "freq_hz", NAN) - 0.3) < 1e-3 &&
		  isfinite(reading_get(r, "gyro_pump_db", NAN)) && reading_trace(r, "recorder"),
	      "a record while inject runs keeps the analyser's point (%.6g Hz) and the recorder",
	      r ? reading_get(r, "freq_hz", NAN) : NAN);
	bench_free(b);
}

/* The phasor of a trace column over the rows after from_s, against
 * sin(2 pi f t): A e^{j phi} for a column A sin(2 pi f t + phi), when the
 * rows are whole periods. */
static double complex trace_phasor(const lab_trace *t, size_t col, double f, double from_s)
{
	double complex sum = 0;
	size_t n = 0;

	for (size_t k = 0; k < t->nrows; k++) {
		double ts = trace_at(t, k, 0);

		if (ts <= from_s + 1e-9)
			continue;
		sum += trace_at(t, k, col) * cexp(-I * 2 * M_PI * f * ts);
		n++;
	}
	return n ? I * 2 * sum / (double)n : NAN;
}

/* The analyser's ratio from its reading, as a complex number. */
static double complex point_ratio(const lab_reading *r, const char *name)
{
	char db[32], deg[32];

	snprintf(db, sizeof db, "%s_db", name);
	snprintf(deg, sizeof deg, "%s_deg", name);
	return pow(10, reading_get(r, db, NAN) / 20) *
	       cexp(I * reading_get(r, deg, NAN) * M_PI / 180);
}

/* The recorder's pens: a 10 Hz sine of 1 through the analyser, the loop
 * open (into the pump angle, no dead zone to swallow it) and closed (into
 * the rate command); the last
 * 1 s of record's trace, ten whole periods, against a first-order lag of
 * 20 Hz: gain 1 / sqrt(1 + (f/20)^2), phase -atan(f/20). The tacho and
 * gyro pens against their signals, which the analyser reads unlagged:
 * trace / (the analyser's ratio x the pump's sine). With ideal 1 the pens
 * follow at once. */
static void test_pens(void)
{
	static const struct {
		const char *setup;
		size_t col;
		const char *name;
	} runs[] = {
		{ "set ideal 0; set noise 0; set loop open", 2, "pump (loop open)" },
		{ "set ideal 0; set noise 0; set loop closed", 1, "command (loop closed)" },
		{ "set ideal 1; set loop open", 2, "pump, ideal 1" },
	};
	double f = 10, want_gain = 1 / sqrt(1 + (f / 20) * (f / 20)),
	       want_deg = -atan(f / 20) * 180 / M_PI;

	for (size_t k = 0; k < sizeof runs / sizeof runs[0]; k++) {
		eng_bench *b = new_bench(&ready_servo, 11);
		char *err = NULL, script[300];
		const lab_reading *r;
		const lab_trace *t;
		int ideal = strstr(runs[k].setup, "ideal 1") != NULL;
		double wg = ideal ? 1 : want_gain, wd = ideal ? 0 : want_deg;
		double complex h;

		snprintf(script, sizeof script,
			 "%s; set backlash 0; set Ms 0; set Mc 0; set deadzone 0; "
			 "inject 10 1; "
			 "wait 5; record\n",
			 runs[k].setup);
		check(run(b, script, &err) == 0, "pens, %s (%s)", runs[k].name, err ? err : "ok");
		free(err);
		r = last(b);
		t = r ? reading_trace(r, "recorder") : NULL;
		if (!t) {
			check(0, "pens, %s: a recorder trace", runs[k].name);
			bench_free(b);
			continue;
		}
		h = trace_phasor(t, runs[k].col, f, 4.0);
		check(fabs(cabs(h) / wg - 1) < 1e-3 && fabs(carg(h) * 180 / M_PI - wd) < 0.05,
		      "%s pen at 10 Hz: gain %.5f, phase %.3f deg (a 20 Hz first-order lag: %.5f, "
		      "%.3f)",
		      runs[k].name, cabs(h), carg(h) * 180 / M_PI, wg, wd);
		if (strstr(runs[k].name, "loop open")) {
			/* the pump's sine is 1 mrad exactly: each of tacho and
			 * gyro is the analyser's ratio to it */
			double complex ht =
			    trace_phasor(t, 3, f, 4.0) / point_ratio(r, "tacho_pump");
			double complex hg =
			    trace_phasor(t, 4, f, 4.0) / point_ratio(r, "gyro_pump");

			check(fabs(cabs(ht) / wg - 1) < 2e-3 &&
				  fabs(carg(ht) * 180 / M_PI - wd) < 0.1 &&
				  fabs(cabs(hg) / wg - 1) < 2e-3 &&
				  fabs(carg(hg) * 180 / M_PI - wd) < 0.1,
			      "tacho and gyro pens against the signals the analyser reads: %.5f "
			      "%.3f deg, %.5f %.3f deg (%.5f, %.3f)",
			      cabs(ht), carg(ht) * 180 / M_PI, cabs(hg), carg(hg) * 180 / M_PI, wg,
			      wd);
		}
		bench_free(b);
	}
}

/* A sweep on the defaults with no bias (the issue's own experiment): the
 * 10 mrad/s sine crosses the play and the pump's dead zone. It once
 * stopped the model at ~130 s with "events fire over and over without time
 * moving" (a Zeno cycle between the modes' edges); it must run to its end,
 * with every point's gains and phases finite. */
static void test_default_sweep(void)
{
	eng_bench *b = new_bench(&ready_servo, 3);
	char *err = NULL;
	int whole = 1;
	size_t n;
	int rc = run(b, "sweep 0.1 50 30\n", &err);

	check(rc == 0, "defaults: sweep 0.1 50 30 runs (%s)", err ? err : "ok");
	free(err);
	n = b->sess->nreadings;
	/* gyro/pump is read at every point; at the top, where the 10 Hz-and-up
	 * command leaves the pump inside its dead zone, the motor stands and
	 * the tacho has no swing: then gyro/tacho and tacho/pump are both
	 * absent (the analyser's floor), never a number made of rounding (it
	 * read +465 dB). Above about 1.3 Hz the load sticks too, and the gyro
	 * reads its own noise: the points are the nonlinear drive's, which is
	 * why the lab sheet sweeps with a bias. */
	for (size_t k = 0; k < n; k++) {
		const lab_reading *r = b->sess->readings[k];
		int tacho = isfinite(reading_get(r, "gyro_tacho_db", NAN));

		whole = whole && isfinite(reading_get(r, "gyro_pump_db", NAN)) &&
			isfinite(reading_get(r, "gyro_pump_deg", NAN)) &&
			tacho == isfinite(reading_get(r, "tacho_pump_db", NAN)) &&
			(!tacho || fabs(reading_get(r, "gyro_tacho_db", NAN)) < 200);
	}
	check(n == 30 && whole,
	      "defaults: all 30 points taken, gyro/pump finite, the tacho's ratios within "
	      "200 dB or both absent (%zu)",
	      n);
	bench_free(b);
}

/* An unstable loop through the bench: the clock stops with the model's
 * reason, and the reading taken before stays. The analyser's sine keeps
 * the pump out of its dead zone (inside it the loop has no gain, and the
 * swing stays as small as the dead zone). */
static void test_unstable(void)
{
	eng_bench *b = new_bench(&ready_servo, 3);
	char *err = NULL;
	int rc;

	rc = run(b, "track const 1; wait 2; record\n", &err);
	check(rc == 0 && b->sess->nreadings == 1, "a reading first (%s)", err ? err : "ok");
	free(err);
	err = NULL;
	rc = run(b, "set i 500; set Jm 0.03; set kp 5000; inject 1 10; wait 30\n", &err);
	check(rc != 0 && err && strstr(err, "the loop is unstable") &&
		  strstr(err, "lower kp or ki"),
	      "i=500 Jm=0.03 kp=5000: the clock stops and says why (%s)", err ? err : "no stop");
	check(b->sess->nreadings == 1, "the reading taken before stays (%zu)", b->sess->nreadings);
	free(err);
	bench_free(b);
}

/* The limit cycle (issue 10): with the play, no dry friction and ki 1000,
 * the load swings on after the command has gone to 0, 20 s and 40 s
 * later alike (the swing of the two recorder windows, 5..25 s and 25..45 s
 * after the command stopped, within 20 % of each other, well over the
 * gyro's resolution); the same gain with no play settles to nothing. The
 * gyro column is the load's rate times kgyro (9 V s/rad), through the 20 Hz
 * pen, which a 2.5 Hz swing passes whole. */
static double swing_mrad_s(const lab_reading *r)
{
	const lab_trace *t = r ? reading_trace(r, "recorder") : NULL;
	double lo = INFINITY, hi = -INFINITY;

	if (!t)
		return NAN;
	for (size_t k = 0; k < t->nrows; k++) {
		double g = trace_at(t, k, 4) / 9 * 1e3;

		lo = fmin(lo, g);
		hi = fmax(hi, g);
	}
	return (hi - lo) / 2;
}

static void test_limit_cycle(void)
{
	static const char *const play[] = { "1", "0" };
	double first[2], second[2];

	for (int k = 0; k < 2; k++) {
		eng_bench *b = new_bench(&ready_servo, 5);
		char *err = NULL, script[300];

		snprintf(script, sizeof script,
			 "set noise 0; set Ms 0; set Mc 0; set ki 1000; set backlash %s; "
			 "track const 2; wait 5; track off; wait 25; record; wait 20; record\n",
			 play[k]);
		check(run(b, script, &err) == 0, "limit cycle, backlash %s: runs (%s)", play[k],
		      err ? err : "ok");
		free(err);
		first[k] = b->sess->nreadings == 2 ? swing_mrad_s(b->sess->readings[0]) : NAN;
		second[k] = b->sess->nreadings == 2 ? swing_mrad_s(b->sess->readings[1]) : NAN;
		bench_free(b);
	}
	check(first[0] > 1 && second[0] > 1 && fabs(second[0] / first[0] - 1) < 0.2,
	      "backlash 1: the swing persists, %.3f mrad/s 5..25 s and %.3f 25..45 s after the "
	      "command stopped",
	      first[0], second[0]);
	check(second[1] < 0.01 * second[0],
	      "backlash 0, the same gain: it settles (%.2g mrad/s 25..45 s after)", second[1]);
}

int main(void)
{
	ready_servo = lab_servo;
	ready_servo.ready = 1;
	test_sweep_closed_form("closed", "set ideal 1", "");
	test_sweep_closed_form("open", "set ideal 1", "");
	test_sweep_closed_form("closed", "set ideal 0; set noise 0", "");
	test_sweep_closed_form("open", "set ideal 0; set noise 0", "");
	/* The issue's own conditions leave the pump's dead zone in: gyro/tacho
	 * is the gear's alone, so a motor moved through the dead zone (open
	 * loop, a 10 mrad sine on the pump against its 3 mrad) still reads it,
	 * the harmonics the dead zone makes falling out of the window. */
	test_sweep_closed_form("open", "set ideal 1", "set deadzone 3; inject 1 10; inject off");
	test_pens();
	test_limit_cycle();
	test_open_loop_plant();
	test_chopping();
	test_record();
	test_refusals();
	test_inject_record();
	test_default_sweep();
	test_unstable();
	return check_done();
}
