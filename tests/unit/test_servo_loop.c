/*
 * tests/unit/test_servo_loop.c - the bench's readings and the analysis
 * agree on the pump angle's unit: a real closed-loop sweep through the
 * command language (labs/servo.c records gyro/pump in V per mrad), analysed
 * by servo_analyze, gives the gain and phase margins of the loop worked out
 * here from the model's linear equations (labs/servo.md, "Model") and the
 * PI's kp [mrad/V], ki [mrad/(V s)].
 *
 * The rig: no play, no friction, no noise, the electric drive (its pole
 * gives the loop a phase crossover inside the sweep) and a lightly damped
 * gear, so both margins fall between 2 and 50 Hz.
 *
 * Then the defaults' loop (labs/servo.md, "Rate loop"): the hydraulic drive
 * and the default PI cut off near 10 rad/s, with a gain margin inside
 * 0.1..50 Hz, the gear's resonance 5 times the cut-off or more; and a real
 * sweep of the defaults (biased out of the dead zone, as the lab sheet
 * does) gives the margins of that closed form.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/servo.h"
#include "bench_check.h"

static lab_ops ready_servo;

/* The rig's numbers, as the script below sets them. */
#define I_GEAR 200.0
#define JM     0.01
#define J2     4000.0
#define CR     2e7
#define CG     1e4
#define F2     2000.0
#define KGYRO  5.0
#define KP     556.0
#define KI     2222.0
/* The electric drive (labs/servo.md, "Model"): rad/s at the load per rad
 * of pump angle, and its leakage-like compliance 1/(w1 J_ref). */
#define KQ (0.6 / 0.3)
#define CL (1 / (40.0 * 3400.0))

static const char rig[] = "set ideal 1; set backlash 0; set Ms 0; set Mc 0; set drive electric; "
			  "set i 200; set J2 4000; set Cr 2e7; set cg 1e4; set F2 2000; "
			  "set kgyro 5; set kp 556; set ki 2222";

/* The hydraulic drive's droop (labs/servo.md, "Constants", SERVO_LEAK_HYD):
 * half the flow of a pump deflected 1 % at 2500 N m. */
#define CL_HYD (0.5 * KQ * 0.01 * 0.3 / 2500)

/* A linear rig: what the loop's closed form needs. */
typedef struct linear_rig {
	double i, jm, j2, cr, cg, f2, kgyro, kp, ki, cl;
} linear_rig;

static const linear_rig electric = { I_GEAR, JM, J2, CR, CG, F2, KGYRO, KP, KI, CL };
static linear_rig loop_rig;

/* The loop L(jw) = C(jw) G(jw) of loop_rig: G the gyro's volts per mrad of
 * pump angle from the linear equations of motor and load,
 *   (Kq p - w1)/CL = J1 s w1 + Z (w1 - w2),  J2 s w2 = Z (w1 - w2) - F2 w2,
 * Z = Cr/s + cg, J1 = Jm i^2; C = kp + ki/s in mrad per volt. */
static double complex loop_of(double f)
{
	const linear_rig *r = &loop_rig;
	double complex s = I * 2 * M_PI * f, z = r->cr / s + r->cg;
	double complex a = (r->j2 * s + r->f2 + z) / z; /* w1 = a w2 */
	double j1 = r->jm * r->i * r->i;
	double complex w2_per_rad = KQ / r->cl / (a * (j1 * s + 1 / r->cl + z) - z);
	double complex g = r->kgyro * w2_per_rad * 1e-3;

	return (r->kp + r->ki / s) * g;
}

/* The margins of loop_of over lo..hi Hz, by a fine log scan and bisection
 * on the unwrapped phase: the smallest of each over every crossing. */
static void true_margins(double lo, double hi, double *gm, double *pm, double *fg, double *fp)
{
	const int n = 20000;
	double f0 = lo, db0 = 20 * log10(cabs(loop_of(lo))), ph0 = carg(loop_of(lo)) * 180 / M_PI;

	*gm = *pm = INFINITY;
	*fg = *fp = NAN;
	for (int k = 1; k <= n; k++) {
		double f = lo * pow(hi / lo, (double)k / n);
		double complex l = loop_of(f);
		double db = 20 * log10(cabs(l)), ph = carg(l) * 180 / M_PI;

		ph -= 360 * round((ph - ph0) / 360);
		if ((db0 > 0) != (db > 0)) {
			double t = db0 / (db0 - db), p = ph0 + t * (ph - ph0);
			double m = 180 + p - 360 * round((180 + p) / 360);

			if (fabs(m) < fabs(*pm)) {
				*pm = m;
				*fg = f0 + t * (f - f0);
			}
		}
		for (double c = -180 - 360 * 3; c <= 180; c += 360)
			if ((ph0 > c) != (ph > c)) {
				double t = (ph0 - c) / (ph0 - ph), g = -(db0 + t * (db - db0));

				if (g < *gm) {
					*gm = g;
					*fp = f0 + t * (f - f0);
				}
			}
		f0 = f;
		db0 = db;
		ph0 = ph;
	}
}

/* The number after "key": in json, NAN for null or none. */
static double json_num(const char *json, const char *key)
{
	char pat[64];
	const char *p;
	char *end;
	double v;

	snprintf(pat, sizeof pat, "\"%s\":", key);
	p = strstr(json, pat);
	if (!p)
		return NAN;
	p += strlen(pat);
	v = strtod(p, &end);
	return end == p ? NAN : v;
}

static void test_margins(void)
{
	eng_bench *b = new_bench(&ready_servo, 11);
	char *err = NULL, *cause = NULL, script[600];
	double gm, pm, fg, fp, got_gm, got_pm;
	strbuf out;

	loop_rig = electric;
	true_margins(2, 50, &gm, &pm, &fg, &fp);
	check(isfinite(gm) && isfinite(pm) && gm > 3 && pm > 10,
	      "the rig's loop has both margins inside 2..50 Hz (gain %.2f dB at %.2f Hz, phase "
	      "%.2f deg at %.2f Hz)",
	      gm, fp, pm, fg);

	snprintf(script, sizeof script, "%s; sweep 2 50 40\n", rig);
	check(run(b, script, &err) == 0, "the closed-loop sweep runs (%s)", err ? err : "ok");
	free(err);
	check(b->sess->nreadings == 40, "40 analyser points (%zu)", b->sess->nreadings);

	/* One point, by hand: the recorded gyro/pump against the closed form
	 * in V/mrad, the unit labs/servo.h's reading comment gives. */
	{
		const lab_reading *r = b->sess->readings[20];
		double f = reading_get(r, "freq_hz", NAN);
		double complex g = loop_of(f) / (KP + KI / (I * 2 * M_PI * f));

		check(fabs(reading_get(r, "gyro_pump_db", NAN) - 20 * log10(cabs(g))) < 0.1,
		      "gyro_pump_db at %.3f Hz is dB of V/mrad: %.3f against %.3f", f,
		      reading_get(r, "gyro_pump_db", NAN), 20 * log10(cabs(g)));
	}

	sb_init(&out);
	check(servo_analyze(b->sess, 1, &out, &cause) == 0, "servo_analyze on the sweep (%s)",
	      cause ? cause : "ok");
	free(cause);
	got_gm = json_num(out.s, "gain_margin_db");
	got_pm = json_num(out.s, "phase_margin_deg");
	check(fabs(got_gm - gm) < 0.5, "gain margin %.2f dB, the loop's closed form %.2f dB",
	      got_gm, gm);
	check(fabs(got_pm - pm) < 2, "phase margin %.2f deg, the loop's closed form %.2f deg",
	      got_pm, pm);
	sb_free(&out);
	bench_free(b);
}

/* The default PI on the default (hydraulic) rig. */
static void test_defaults(void)
{
	eng_bench *b = new_bench(&ready_servo, 7);
	char *err = NULL, *cause = NULL;
	double gm, pm, fg, fp, got_gm, got_pm, cut;
	strbuf out;

	loop_rig = (linear_rig){ servo_params[SERVO_I].def,     servo_params[SERVO_JM].def,
				 servo_params[SERVO_J2].def,    servo_params[SERVO_CR].def,
				 servo_params[SERVO_CG].def,    servo_params[SERVO_F2].def,
				 servo_params[SERVO_KGYRO].def, servo_params[SERVO_KP].def,
				 servo_params[SERVO_KI].def,    CL_HYD };
	true_margins(0.1, 50, &gm, &pm, &fg, &fp);
	cut = 2 * M_PI * fg;
	check(fabs(cut / 10 - 1) < 0.1,
	      "defaults: the rate loop cuts off at %.2f rad/s, about 10 (kp %g, ki %g)", cut,
	      loop_rig.kp, loop_rig.ki);
	check(isfinite(gm) && gm > 10 && pm > 45,
	      "defaults: a comfortable gain margin inside 0.1..50 Hz (%.2f dB at %.2f Hz), "
	      "phase margin %.1f deg",
	      gm, fp, pm);
	check(sqrt(loop_rig.cr / loop_rig.j2) >= 5 * cut,
	      "defaults: the gear's resonance sqrt(Cr/J2) = %.0f rad/s is 5 x the cut-off or "
	      "more (%.1f x)",
	      sqrt(loop_rig.cr / loop_rig.j2), sqrt(loop_rig.cr / loop_rig.j2) / cut);

	check(run(b,
		  "set ideal 1; track const 60; inject 1 10; inject off; wait 10; "
		  "sweep 0.1 50 40\n",
		  &err) == 0,
	      "the defaults' sweep runs (%s)", err ? err : "ok");
	free(err);
	sb_init(&out);
	check(servo_analyze(b->sess, 1, &out, &cause) == 0, "servo_analyze on it (%s)",
	      cause ? cause : "ok");
	free(cause);
	got_gm = json_num(out.s, "gain_margin_db");
	got_pm = json_num(out.s, "phase_margin_deg");
	check(fabs(got_gm - gm) < 0.5 && fabs(got_pm - pm) < 2,
	      "defaults: the sweep's margins %.2f dB and %.1f deg, the closed form's %.2f dB and "
	      "%.1f deg",
	      got_gm, got_pm, gm, pm);
	sb_free(&out);
	bench_free(b);
}

int main(void)
{
	ready_servo = lab_servo;
	ready_servo.ready = 1;
	test_margins();
	test_defaults();
	return check_done();
}
