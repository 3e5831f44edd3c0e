/*
 * tests/unit/test_servo_analysis.c - labs/servo_analysis.c on sessions built
 * here, reading by reading, with the fields the bench records:
 *
 *  - analyser readings from closed forms worked out in this file:
 *    gyro/pump is eq (5), K / ((1 + s/w1)(1 + 2 zeta s/wn + s^2/wn^2)) with
 *    wn = sqrt(Cr/J2); gyro/tacho is the gear's
 *    (kgyro/(ktacho i)) (cg s + Cr)/(J2 s^2 + (cg + F2) s + Cr); tacho/pump
 *    is their quotient. Phases are given wrapped into (-180, 180], as an
 *    analyser's atan2 gives them, so the analysis must unwrap them;
 *  - plain readings with a recorder trace: a steady sine of known amplitude
 *    and frequency in the gyro rate (a limit cycle), a decaying one and
 *    noise-sized ripple (not), and the reversal counters.
 *
 * The resonance is checked against the closed form's peak found here on a
 * dense grid, the margins against the closed form of the PI times eq (5)
 * crossed here by bisection: never against servo_fit's own helpers.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "../labs/servo.h"
#include "bench_check.h"

static const lab_ops test_lab = {
	.id = "servo",
	.title = "servo (analysis test)",
	.ready = 1,
	.params = servo_params,
	.nparams = SERVO_NPARAMS,
};

typedef struct rig {
	double p[SERVO_NPARAMS];
	double K, w1, zeta; /* eq (5)'s other parameters; wn = sqrt(Cr/J2) */
} rig;

static rig rig_default(enum servo_gear gear, enum servo_loop loop)
{
	rig r = { .K = 0.018, .w1 = 40, .zeta = 0.2 }; /* V/mrad: kgyro Kq / 1000 */

	for (size_t k = 0; k < SERVO_NPARAMS; k++)
		r.p[k] = servo_params[k].def;
	r.p[SERVO_GEAR] = gear;
	r.p[SERVO_CR] = servo_gears[gear].cr;
	r.p[SERVO_CG] = servo_gears[gear].cg;
	r.p[SERVO_BACKLASH] = servo_gears[gear].backlash;
	r.p[SERVO_LOOP] = loop;
	return r;
}

static double wn_of(const rig *r)
{
	return sqrt(r->p[SERVO_CR] / r->p[SERVO_J2]);
}

static double complex gyro_pump(const rig *r, double f)
{
	double complex s = I * 2 * M_PI * f;
	double wn = wn_of(r);

	return r->K / ((1 + s / r->w1) * (1 + 2 * r->zeta * s / wn + s * s / (wn * wn)));
}

static double complex gyro_tacho(const rig *r, double f)
{
	double complex s = I * 2 * M_PI * f;
	const double *p = r->p;

	return p[SERVO_KGYRO] / (p[SERVO_KTACHO] * p[SERVO_I]) * (p[SERVO_CG] * s + p[SERVO_CR]) /
	       (p[SERVO_J2] * s * s + (p[SERVO_CG] + p[SERVO_F2]) * s + p[SERVO_CR]);
}

/* eq (5)'s continuous phase, degrees: 0 down to -270. */
static double gyro_pump_deg(const rig *r, double f)
{
	double w = 2 * M_PI * f, wn = wn_of(r);

	return -(atan(w / r->w1) + atan2(2 * r->zeta * w / wn, 1 - (w / wn) * (w / wn))) * 180 /
	       M_PI;
}

static void put_ratio(lab_reading *rd, const char *name, double complex g)
{
	char key[32];

	snprintf(key, sizeof key, "%s_db", name);
	reading_num(rd, key, 20 * log10(cabs(g)));
	snprintf(key, sizeof key, "%s_deg", name);
	reading_num(rd, key, carg(g) * 180 / M_PI);
}

static void put_params(lab_reading *rd, const rig *r)
{
	for (size_t k = 0; k < SERVO_NPARAMS; k++) {
		const lab_param *p = &servo_params[k];

		if (p->kind == LAB_CHOICE)
			reading_text(rd, p->name, p->choices[(size_t)r->p[k]]);
		else
			reading_num(rd, p->name, r->p[k]);
	}
}

static void add_point(eng_session *s, const rig *r, double f)
{
	lab_reading *rd = reading_new((long)s->nreadings * 1000, "");
	double complex gp = gyro_pump(r, f), gt = gyro_tacho(r, f);

	reading_num(rd, "freq_hz", f);
	put_ratio(rd, "gyro_tacho", gt);
	put_ratio(rd, "tacho_pump", gp / gt);
	put_ratio(rd, "gyro_pump", gp);
	put_params(rd, r);
	session_add_reading(s, rd);
}

#define NPTS 40
#define F_LO 0.5
#define F_HI 50.0

static double sweep_f(int i)
{
	return F_LO * pow(F_HI / F_LO, (double)i / (NPTS - 1));
}

/* A sweep; backwards when reverse (the analysis sorts). */
static void add_sweep(eng_session *s, const rig *r, int reverse)
{
	for (int i = 0; i < NPTS; i++)
		add_point(s, r, sweep_f(reverse ? NPTS - 1 - i : i));
}

typedef double wave_fn(double t, double amp, double hz);

static double steady(double t, double amp, double hz)
{
	return amp * sin(2 * M_PI * hz * t);
}

static double decaying(double t, double amp, double hz)
{
	return amp * exp(-0.1 * t) * sin(2 * M_PI * hz * t);
}

/* A plain reading whose recorder holds the command at 0 for 10 s and the
 * gyro rate (mrad/s) wave(t), in volts. */
static void add_recorder(eng_session *s, const char *label, wave_fn *wave, double amp, double hz)
{
	static const char *const cols[] = { "t_s", "command", "pump", "tacho", "gyro" };
	rig r = rig_default(SERVO_GEAR_NORMAL, SERVO_LOOP_CLOSED);
	lab_reading *rd = reading_new((long)s->nreadings * 1000, label);
	lab_trace *t = trace_new("recorder", 5, cols);

	for (int i = 0; i < 10000; i++) {
		double ts = i * 1e-3, w = wave(ts, amp, hz) * 1e-3;
		double row[5] = { ts, 0, 0.01 * w, 0.05 * 300 * w, r.p[SERVO_KGYRO] * w };

		trace_push(t, row);
	}
	reading_add_trace(rd, t);
	reading_num(rd, "torque_sign_changes", 0);
	reading_num(rd, "reversals", 0);
	reading_num(rd, "stall_s", 0);
	reading_num(rd, "overshoot", 0);
	put_params(rd, &r);
	session_add_reading(s, rd);
}

static void add_reversal(eng_session *s, const char *label, double backlash, double changes,
			 double stall, double over)
{
	rig r = rig_default(SERVO_GEAR_NORMAL, SERVO_LOOP_CLOSED);
	lab_reading *rd = reading_new((long)s->nreadings * 1000, label);

	r.p[SERVO_BACKLASH] = backlash;
	reading_num(rd, "torque_sign_changes", changes);
	reading_num(rd, "reversals", 4);
	reading_num(rd, "stall_s", stall);
	reading_num(rd, "overshoot", over);
	put_params(rd, &r);
	session_add_reading(s, rd);
}

static char *analyze(const eng_session *s, int json)
{
	return run_analysis(servo_analyze, "servo_analyze", s, json);
}

/* The text of response k's JSON object (from its "label" to the next). */
static char *response_json(const char *json, int k)
{
	const char *p = json, *e;

	for (int i = 0; i <= k && p; i++) {
		p = strstr(p, "{\"label\":");
		if (p && i < k)
			p++;
	}
	if (!p)
		return strdup("");
	e = strstr(p + 1, "{\"label\":");
	if (!e)
		e = p + strlen(p);
	return strndup(p, (size_t)(e - p));
}

/* The closed form's gyro/tacho peak, on a dense log grid refined twice. */
static void true_peak(const rig *r, double *hz, double *db)
{
	double lo = log(F_LO), hi = log(F_HI), best = -INFINITY, at = 0;

	for (int pass = 0; pass < 3; pass++) {
		for (int i = 0; i <= 20000; i++) {
			double f = exp(lo + (hi - lo) * i / 20000.0);
			double g = 20 * log10(cabs(gyro_tacho(r, f)));

			if (g > best) {
				best = g;
				at = f;
			}
		}
		lo = log(at) - (hi - lo) / 10000;
		hi = log(at) + (hi - lo) / 10000 * 2;
	}
	*hz = at;
	*db = best;
}

/* The loop's L(f) = (kp + ki/(jw)) gyro/pump, mrad/V times V/mrad: gain dB
 * and continuous phase in degrees. */
static void loop_at(const rig *r, double f, double *db, double *deg)
{
	double w = 2 * M_PI * f, kp = r->p[SERVO_KP], ki = r->p[SERVO_KI];
	double complex c = kp - I * ki / w;

	*db = 20 * log10(cabs(c * gyro_pump(r, f)));
	*deg = carg(c) * 180 / M_PI + gyro_pump_deg(r, f);
}

/* The smallest margins over every crossing in F_LO..F_HI, by bisection. */
static void true_margins(const rig *r, double *gm, double *pm)
{
	double prev_db, prev_deg, prev_f = F_LO;

	*gm = *pm = INFINITY;
	loop_at(r, F_LO, &prev_db, &prev_deg);
	for (int i = 1; i <= 20000; i++) {
		double f = F_LO * pow(F_HI / F_LO, i / 20000.0), db, deg;

		loop_at(r, f, &db, &deg);
		for (int kind = 0; kind < 2; kind++) {
			double a = kind ? prev_deg + 180 : prev_db, b = kind ? deg + 180 : db;
			double fl = prev_f, fh = f;

			if ((a > 0) == (b > 0))
				continue;
			for (int it = 0; it < 60; it++) {
				double fm = sqrt(fl * fh), mdb, mdeg, v;

				loop_at(r, fm, &mdb, &mdeg);
				v = kind ? mdeg + 180 : mdb;
				if ((v > 0) == (a > 0))
					fl = fm;
				else
					fh = fm;
			}
			loop_at(r, fl, &a, &b);
			if (kind)
				*gm = fmin(*gm, -a);
			else
				*pm = fmin(*pm, 180 + b);
		}
		prev_db = db;
		prev_deg = deg;
		prev_f = f;
	}
}

static eng_session *three_responses(void)
{
	eng_session *s = session_new(&test_lab, 1);
	rig normal = rig_default(SERVO_GEAR_NORMAL, SERVO_LOOP_OPEN);
	rig split = rig_default(SERVO_GEAR_SPLIT, SERVO_LOOP_OPEN);
	rig closed = rig_default(SERVO_GEAR_NORMAL, SERVO_LOOP_CLOSED);

	add_sweep(s, &normal, 1);
	add_sweep(s, &split, 0);
	add_reversal(s, "reversal, play", 1.0, 12, 0.31, 0.137);
	add_sweep(s, &closed, 0);
	return s;
}

static void test_grouping(void)
{
	eng_session *s = three_responses();
	char *json = analyze(s, 1), buf[64];
	static const char *const keys[] = {
		"\"lab\":\"servo\"",   "\"responses\":[",     "\"points\":[",
		"\"gyro_tacho_db\":",  "\"gyro_tacho_deg\":", "\"tacho_pump_db\":",
		"\"tacho_pump_deg\":", "\"gyro_pump_db\":",   "\"gyro_pump_deg\":",
		"\"fit\":{\"K\":",     "\"omega_1\":",        "\"zeta\":",
		"\"omega_n\":",        "\"fit_rms_db\":",     "\"resonance\":{\"freq_hz\":",
		"\"gain_db\":",        "\"gain_margin_db\":", "\"phase_margin_deg\":",
		"\"reversals\":[",     "\"limit_cycles\":[",  "\"J2\":",
		"\"loop\":",           "\"gear\":",
	};
	size_t missing = 0;
	int sorted = 1;
	char *r0 = response_json(json, 0);

	for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
		if (!strstr(json, keys[i])) {
			printf("  missing %s\n", keys[i]);
			missing++;
		}
	check(missing == 0, "JSON has every contract key");
	check(json[0] == '{' && json[strlen(json) - 1] == '}', "JSON is one object");
	check(count(json, "\"gyro_pump_db\":") == 3 * NPTS, "one point per analyser reading");
	check(count(json, "\"fit\":") == 3, "three responses: normal, split, normal closed");
	check(strcmp(jstr(json, "gear", 0, buf, sizeof buf), "normal") == 0 &&
		  strcmp(jstr(json, "gear", 1, buf, sizeof buf), "split") == 0 &&
		  strcmp(jstr(json, "gear", 2, buf, sizeof buf), "normal") == 0,
	      "the split gear's sweep is a response of its own, in the order recorded");
	check(strcmp(jstr(json, "loop", 0, buf, sizeof buf), "open") == 0 &&
		  strcmp(jstr(json, "loop", 2, buf, sizeof buf), "closed") == 0,
	      "the same gear with the loop closed is another response");
	for (int i = 1; i < NPTS; i++)
		if (!(jnum(r0, "freq_hz", i) > jnum(r0, "freq_hz", i - 1)))
			sorted = 0;
	check(sorted, "a sweep recorded downwards comes out in increasing frequency");
	{
		rig normal = rig_default(SERVO_GEAR_NORMAL, SERVO_LOOP_OPEN);

		check_abs(jnum(r0, "gyro_pump_deg", NPTS - 1), gyro_pump_deg(&normal, F_HI), 1e-6,
			  "gyro/pump at 50 Hz, given wrapped, reads unwrapped past -180 deg");
	}
	free(r0);
	free(json);
	session_free(s);
}

static void test_fit_resonance_margins(void)
{
	eng_session *s = three_responses();
	char *json = analyze(s, 1);
	rig rigs[3] = { rig_default(SERVO_GEAR_NORMAL, SERVO_LOOP_OPEN),
			rig_default(SERVO_GEAR_SPLIT, SERVO_LOOP_OPEN),
			rig_default(SERVO_GEAR_NORMAL, SERVO_LOOP_CLOSED) };
	double hz[3], db[3], gm, pm;

	for (int k = 0; k < 3; k++) {
		char *u = response_json(json, k);

		check_rel(jnum(u, "K", 0), rigs[k].K, 1e-4, "R%d: fitted K", k + 1);
		check_rel(jnum(u, "omega_1", 0), rigs[k].w1, 1e-4, "R%d: fitted omega_1", k + 1);
		check_rel(jnum(u, "zeta", 0), rigs[k].zeta, 1e-4, "R%d: fitted zeta", k + 1);
		check_rel(jnum(u, "omega_n", 0), wn_of(&rigs[k]), 1e-4, "R%d: fitted omega_n",
			  k + 1);
		check(jnum(u, "fit_rms_db", 0) < 1e-3, "R%d: rms dB of an exact fit near 0 (%g)",
		      k + 1, jnum(u, "fit_rms_db", 0));
		true_peak(&rigs[k], &hz[k], &db[k]);
		check_rel(jnum(u, "freq_hz", NPTS), hz[k], 0.01,
			  "R%d: resonance at the closed form's gyro/tacho peak", k + 1);
		check_abs(jnum(u, "gain_db", 0), db[k], 0.3, "R%d: resonance's gain, dB", k + 1);
		if (k < 2)
			check(isnan(jnum(u, "gain_margin_db", 0)) &&
				  isnan(jnum(u, "phase_margin_deg", 0)) &&
				  strstr(u, "\"gain_margin_db\":null"),
			      "R%d: loop open, margins null", k + 1);
		free(u);
	}
	check_rel(hz[1] / hz[0], 0.2, 0.05, "split gear: resonance about sqrt(1/25) of normal's");
	true_margins(&rigs[2], &gm, &pm);
	{
		char *u = response_json(json, 2);

		check(isfinite(gm) && isfinite(pm), "closed form has both crossovers in the sweep");
		check_abs(jnum(u, "gain_margin_db", 0), gm, 0.3, "closed loop: gain margin, dB");
		check_abs(jnum(u, "phase_margin_deg", 0), pm, 1.0,
			  "closed loop: phase margin, deg");
		free(u);
	}
	free(json);
	session_free(s);
}

static void test_limit_cycles(void)
{
	eng_session *s = session_new(&test_lab, 1);
	char *json, *text, buf[64];

	add_recorder(s, "steady", steady, 2.0, 1.3);
	add_recorder(s, "dying", decaying, 2.0, 1.3);
	add_recorder(s, "noise", steady, 0.1, 7.0);
	add_reversal(s, "no play", 0, 4, 0.01, 0.015);
	json = analyze(s, 1);
	check(count(json, "\"amplitude_mrad_s\":") == 1,
	      "one limit cycle: the steady swing, not the dying one nor the noise");
	check(strcmp(jstr(json, "label", 0, buf, sizeof buf), "no play") == 0,
	      "the reversal table holds the reading with reversals only");
	check(strstr(json, "\"label\":\"steady\",\"amplitude_mrad_s\":") != NULL,
	      "the limit cycle is the steady reading's");
	check_rel(jnum(json, "amplitude_mrad_s", 0), 2.0, 0.01, "limit cycle amplitude, mrad/s");
	check_rel(jnum(json, "freq_hz", 0), 1.3, 0.01, "limit cycle frequency, Hz");
	check_abs(jnum(json, "stall_s", 0), 0.01, 1e-12, "reversal row: stall_s as recorded");
	check_abs(jnum(json, "backlash", 0), 0, 1e-12, "reversal row: backlash as recorded");
	check(strstr(json, "\"responses\":[]") != NULL, "no analyser readings: no responses");
	free(json);
	text = analyze(s, 0);
	check(strstr(text, "dying: none (it dies away)") && strstr(text, "noise: none"),
	      "text says why the others are not limit cycles");
	check(longest_line(text) <= 78, "text within 78 columns (longest %zu)", longest_line(text));
	free(text);
	session_free(s);
}

static void test_text(void)
{
	eng_session *s = three_responses();
	char *text = analyze(s, 0);

	check(longest_line(text) <= 78, "text within 78 columns (longest %zu)", longest_line(text));
	check(strstr(text, "Graph 1") && strstr(text, "Graph 2") && strstr(text, "Graph 3") &&
		  strstr(text, "Graph 4"),
	      "Bode gain and phase graphs");
	check(strstr(text, "o = R1") && strstr(text, "+ = R2") && strstr(text, "x = R3"),
	      "responses told apart by marker (o + x)");
	check(count(text, "eq (5) fitted to gyro/pump") == 3 && count(text, "Design check") == 1 &&
		  count(text, "Margins: none, the loop was open") == 2,
	      "fit per response, margins and design check with the loop closed");
	check(strstr(text, "Reversals") && strstr(text, "Discussion"),
	      "reversal table, discussion");
	free(text);
	session_free(s);
	s = session_new(&test_lab, 1);
	text = analyze(s, 0);
	check(strstr(text, "No usable readings") && strstr(text, "sweep"),
	      "empty session: says what to do");
	free(text);
	text = analyze(s, 1);
	check(strcmp(text, "{\"lab\":\"servo\",\"responses\":[],\"reversals\":[],"
			   "\"limit_cycles\":[]}") == 0,
	      "empty session: empty arrays (%s)", text);
	free(text);
	session_free(s);
}

int main(void)
{
	test_grouping();
	test_fit_resonance_margins();
	test_limit_cycles();
	test_text();
	return check_done();
}
