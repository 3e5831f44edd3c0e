/*
 * labs/servo_class.c - the servo bench in a class: what differs from one
 * student's drive to the next, and what a student reports.
 *
 * A gear's mesh stiffness is the teeth's contact and the shafts' twist,
 * known to a tenth or two; its damping, its play (cut and worn) and the
 * load's bearings' friction differ more. Each factor multiplies the value
 * the model uses for whichever gear is in, so a student's split gear is as
 * much softer than the label as the normal one. The spreads and the
 * tolerances: labs/servo.md, "Running a class".
 */
#include <math.h>

#include "../engine/session.h"
#include "servo.h"

/* wr within 2 %: the sheet's sweep, points 8 % apart, gives the spline's
 * peak within 1.2 % on every rig measured (labs/servo.md). */
#define SERVO_WR_TOL 0.02

const lab_vary servo_vary[SERVO_NVARY] = {
	[SERVO_VARY_CR] = { "Cr", 0.20, "the gear's mesh stiffness against its gear's Cr" },
	[SERVO_VARY_CG] = { "cg", 0.25, "the gear's damping against its gear's cg" },
	[SERVO_VARY_PLAY] = { "backlash", 0.25, "the play against its gear's backlash" },
	[SERVO_VARY_FRICTION] = { "friction", 0.25,
				  "the load's static and Coulomb friction against Ms and Mc" },
};

/* The peak of |(cg s + Cr)/(J2 s^2 + (cg + F2) s + Cr)|, rad/s: with
 * x = w^2, d|G|^2/dx = 0 is cg^2 J2^2 x^2 + 2 Cr^2 J2^2 x - C = 0,
 * C = cg^2 Cr^2 - Cr^2 (cg + F2)^2 + 2 Cr^3 J2, taken in the form that
 * keeps cg -> 0 exact. -1 when it has no peak (C <= 0: overdamped). */
static int gear_peak(double cr, double cg, double j2, double f2, double *wr)
{
	double a = cg * cg * j2 * j2, b = 2 * cr * cr * j2 * j2;
	double c = cg * cg * cr * cr - cr * cr * (cg + f2) * (cg + f2) + 2 * cr * cr * cr * j2;

	if (!(c > 0))
		return -1;
	*wr = sqrt(2 * c / (b + sqrt(b * b + 4 * a * c)));
	return 0;
}

/* The set-up a resonance answer is for: gear's Cr and cg, and the load the
 * session started with (the sheet changes the load only after the gears). */
static void setup(const eng_session *s, enum servo_gear gear, double *cfg)
{
	for (size_t k = 0; k < SERVO_NPARAMS; k++)
		cfg[k] = s->initial[k];
	if (gear != (enum servo_gear)s->initial[SERVO_GEAR]) {
		cfg[SERVO_GEAR] = gear;
		cfg[SERVO_CR] = servo_gears[gear].cr;
		cfg[SERVO_CG] = servo_gears[gear].cg;
	}
}

static int truth_of(enum servo_gear gear, const double *factor, const eng_session *s,
		    double *value, char **cause)
{
	double cfg[SERVO_NPARAMS];

	setup(s, gear, cfg);
	if (gear_peak(cfg[SERVO_CR] * factor[SERVO_VARY_CR], cfg[SERVO_CG] * factor[SERVO_VARY_CG],
		      cfg[SERVO_J2], cfg[SERVO_F2], value)) {
		*cause = xasprintf("the %s gear is overdamped on this load: gyro/tacho has no peak",
				   servo_params[SERVO_GEAR].choices[gear]);
		return -1;
	}
	return 0;
}

static int own_of(enum servo_gear gear, const eng_session *s, double *value, char **cause)
{
	double cfg[SERVO_NPARAMS];

	setup(s, gear, cfg);
	return servo_resonance(s, cfg, value, cause);
}

/* The session's own gear (the sheet's step 5: normal). The split gear's
 * resonance is not asked: at the soft corner of the spreads its loop's
 * gain margin is nearly gone, the closed loop rings near the resonance and
 * a sweep's points there scatter by dB (why: "Running a class" in
 * labs/servo.md). */
static int truth_wr(const double *factor, const eng_session *s, double *value, char **cause)
{
	return truth_of((enum servo_gear)s->initial[SERVO_GEAR], factor, s, value, cause);
}

static int own_wr(const eng_session *s, double *value, char **cause)
{
	return own_of((enum servo_gear)s->initial[SERVO_GEAR], s, value, cause);
}

const lab_answer servo_answers[SERVO_NANSWERS] = {
	[SERVO_ANS_WR] = { "wr", "rad/s",
			   "the gear's resonance, the peak of gyro/tacho, on the gear the "
			   "session started with (step 5: the normal gear)",
			   SERVO_WR_TOL, 0, truth_wr, own_wr },
};
