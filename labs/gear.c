/*
 * labs/gear.c - the gear-train efficiency bench: a DC motor on a variac
 * drives, through coupling C1, a "four-square" loop of two gearboxes into
 * which a torque is locked at the split coupling C2. The physics, and where
 * every number comes from: labs/gear.md.
 *
 * The point of the rig: the locked torque T makes power T w circulate round
 * the loop - kilowatts - while the mains supplies only the losses, a couple
 * of hundred watts on the wattmeter. The student reads W1(N) with C1 open
 * (the motor's own loss), W2(N, T) with the loop closed, and takes the gear
 * loss as W2 - W1.
 *
 * Model: armature V_a = 0.9 V_variac = k_phi w + R_a I; J w' = k_phi I -
 * (L_mech(N) + L_g(N, T, oil)) / w. The motor's mechanical loss is what is
 * left of its no-load wattmeter reading L_M(N) = a0 + a1 N + a2 N^2 after
 * its no-load copper loss, so that W1 = L_M exactly; the gear loss is
 * churning (b0 + b1 N) sqrt(mu/mu_ref) plus two meshes of 1 - eta_mesh each.
 * The wattmeter reads V_a I, which with the loop loaded includes the extra
 * copper loss R_a (I^2 - I0^2) that W2 - W1 credits to the gears: kept for
 * the discussion (labs/gear.md, "Beyond the textbook"). Those losses are
 * watts at working speeds; below 400 rev/min the torque they make holds at
 * its value there (loss_torque), and the shaft comes to rest and stays, held
 * by friction, at an event of the integrator (gear_guard), as the free
 * bench's bar does.
 *
 * Beyond the textbook (ideal 0): the oil warms from cold with a 15 minute
 * time constant and the churning loss falls with its viscosity, so readings
 * drift; pressing the tachometer on the shaft slows it 5-10 rev/min; the
 * bolting of C2 loses 0-3 % of the torque; the wattmeter's pointer lags 1 s
 * and jitters; the mains wanders +-2 %; a 3 A fuse protects the armature.
 * `trim RPM` turns the variac as a student does by hand, a correction every
 * 0.2 s: see trim_step. It ends when the speed has settled on the target
 * and the wattmeter's pointer has stopped moving, so a reading taken at
 * once is the settled one, or gives up saying why; either way the bench
 * says so (gear_notices), on every front end.
 */
#include "gear.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/noise.h"
#include "../engine/ode.h"

#define RPM_PER_RADS (60 / (2 * M_PI))
#define STEP 0.01              /* s: the longest step; the shaft's time constant is
				* 0.2 s with the defaults, and the error control
				* steps shorter for a light, fast motor */
#define OIL_TAU 900.0          /* s: the gear case warms in a quarter hour */
#define W_COULOMB (400 / RPM_PER_RADS) /* rad/s: below it the loss torque is Coulomb's */
#define TACH_LOAD 0.165        /* N m: the hand tachometer pressed on the shaft */
#define TACH_CAL 0.005         /* calibration: within +-0.5 %, fixed for the rig */
#define WATT_TAU 1.0           /* s: wattmeter pointer */
#define WATT_JITTER 1.0        /* W, one sigma: commutator ripple */
#define WATT_STEP 1.0          /* W: a fifth of a 5 W division */
#define MAINS 0.02             /* mains wander */
#define BOLT_LOSS 0.03         /* torque lost bolting C2 up: 0 to 3 % */
#define FUSE_S 0.3             /* over 3 A this long blows the fuse */
#define TRIM_EVERY 200         /* ticks between a hand's corrections */
#define TRIM_MAX_V 4.0         /* V a correction: 20 V/s */
#define TRIM_HOLD 10           /* corrections settled in a row to finish: 2 s */
#define START_MAX_V 5.0        /* the zero-start interlock */
#define TRIM_OK 2.0            /* rev/min: the tachometer's digits on the target */
#define TRIM_FINE 0.5          /* rev/min: the speed, read through the flicker, to
				* begin holding (and half the knob's tenth of a volt) */
#define TRIM_SETTLED 0.5       /* rev/min: how far the speed has still to go */
#define TRIM_POINTER 0.5       /* W: how far the wattmeter's pointer has to go */
#define TRIM_TC 1.0            /* s: the hand closes the gap on the target so */
#define TRIM_AMPS 2.5          /* A: the hand keeps the armature under this */
#define TRIM_SPIKE 0.1         /* s: but for a turn's step, back under it by then */
#define TRIM_STALL 25          /* corrections (5 s) held by TRIM_AMPS short of it */
#define TRIM_RISE 0.1          /* rev/min a correction: the speed no longer rising */
#define TRIM_GIVE_UP_S 600.0   /* s, and 20 shaft time constants, before giving up */
#define NOTICE_MAX 480         /* bytes of notices kept for the front end */
#define NOTE_S 15              /* s the status line shows how a trim ended */

static const double masses[] = { 1, 2, 3, 4 };

/* The sizes the error test measures against: a tenth of a rev/min, a
 * hundredth of a degree, a milliradian. */
static const double state_scale[] = { 2 * M_PI / 600, 0.01, 1e-3 };
static const char *const state_names[] = { "shaft_rad/s", "oil_degC", "shaft_rad" };

struct lab_model {
	/* A class's rig (gear_vary): the gears' churning and mesh losses
	 * against the rig's book figures; 1 outside one. */
	double rig[GEAR_NVARY];
	double p[GEAR_NPARAMS];
	int ideal, noise;
	eng_system sys;
	eng_ode *ode;
	long tick;
	double y[3]; /* shaft speed w, oil temperature, shaft angle */
	int turning; /* 0: friction holds the shaft at rest (w = 0) */
	int running, coupled, fuse;
	double mass, angle, torque; /* locked in: kg, deg, N m as bolted */
	double mains_phase[2];
	double tach_cal; /* the tachometer's calibration error */
	gsl_rng *rng_tach, *rng_watt, *rng_bolt;
	double current, watts_now, watts_clean, needle;
	long over_ticks;
	/* the hand on the variac */
	int trimming;
	double target;
	int hold, corrections, stalled;
	double knob;   /* where the hand means the variac to be */
	double seen;   /* the speed it read at the last correction, rev/min */
	char trim_note[96]; /* how the last trim ended, on the status line ... */
	long note_tick;     /* ... for NOTE_S from when it did */
	/* what the bench has to say of its own accord, for gear_notices */
	char notices[NOTICE_MAX];
};

static const lab_action gear_actions[GEAR_NACTIONS] = {
	[GEAR_ACT_START] = { "start", "", 0, 0, "switch the motor on at the variac's setting" },
	[GEAR_ACT_STOP] = { "stop", "", 0, 0, "switch the motor off; the shaft runs down" },
	[GEAR_ACT_COUPLE] = { "couple", "", 0, 0,
			      "close coupling C1: motor to gear train (at rest only)" },
	[GEAR_ACT_UNCOUPLE] = { "uncouple", "", 0, 0,
				"open C1: the motor runs alone (at rest only)" },
	[GEAR_ACT_LOCK] = { "lock", "KG [ANGLE_DEG]", 1, 2,
			    "lock a torque into C2: KG (1-4) on the rod at the protractor's "
			    "angle (at rest)" },
	[GEAR_ACT_UNLOCK] = { "unlock", "", 0, 0, "unbolt C2: no torque in the loop (at rest)" },
	[GEAR_ACT_TRIM] = { "trim", "RPM", 1, 1,
			    "turn the variac until the tachometer reads RPM (takes a while)" },
	[GEAR_ACT_REPLACE] = { "replace", "", 0, 0, "replace the blown armature fuse" },
};

static const lab_readout gear_readouts[] = {
	[GEAR_RO_SPEED] = { "speed", "rev/min", "%.0f", "hand tachometer", LAB_FACE_DIGITS, 99999,
			    "tachometer" },
	[GEAR_RO_WATTS] = { "watts", "W", "%.0f", "wattmeter on the supply", LAB_FACE_POINTER,
			    GEAR_WATT_FS, "W =" },
	[GEAR_RO_VARIAC] = { "variac", "V", "%.1f", "variac output" },
	[GEAR_RO_OIL] = { "oil", "degC", "%.1f", "gear-case thermometer" },
	[GEAR_RO_POWER] = { "loop", "W", "%.0f", "power circulating in the loop, T w" },
};

double gear_motor_loss(double N)
{
	return GEAR_A0 + GEAR_A1 * N + GEAR_A2 * N * N;
}

static double churn_factor(double temp)
{
	/* sqrt(mu / mu_ref), mu falling exponentially with temperature */
	return exp(-GEAR_VISC * (temp - GEAR_T_REF) / 2);
}

double gear_loss_rig(double N, double T, double temp, const double *factor)
{
	double n = N < 50 ? 50 : N, mesh = GEAR_MESH * factor[GEAR_VARY_MESH] * pow(n / 1000, -0.2);

	return (GEAR_B0 + GEAR_B1 * N) * factor[GEAR_VARY_CHURN] * churn_factor(temp) +
	       2 * mesh * T * N / RPM_PER_RADS;
}

double gear_loss_model(double N, double T, double temp)
{
	static const double one[GEAR_NVARY] = { 1, 1 };

	return gear_loss_rig(N, T, temp, one);
}

/* The no-load armature current at N: V_a I0 = L_M with V_a = k w + R I0. */
static double no_load_current(const lab_model *m, double w)
{
	double k = m->p[GEAR_KPHI], R = m->p[GEAR_RA], L = gear_motor_loss(w * RPM_PER_RADS);

	return (-k * w + sqrt(k * k * w * w + 4 * R * L)) / (2 * R);
}

static double mains(const lab_model *m, double t)
{
	if (!m->noise)
		return 1;
	return 1 + MAINS * (0.6 * sin(2 * M_PI * t / 300 + m->mains_phase[0]) +
			    0.4 * sin(2 * M_PI * t / 120 + m->mains_phase[1]));
}

static double armature_volts(const lab_model *m, double t)
{
	return m->running && !m->fuse ? GEAR_VA_FRACTION * m->p[GEAR_VARIAC] * mains(m, t) : 0;
}

/* The supply is a rectified variac: current flows into the armature only,
 * so a shaft spinning faster than the supply drives simply coasts. */
static double armature_current(const lab_model *m, double t, double w)
{
	double I = (armature_volts(m, t) - m->p[GEAR_KPHI] * w) / m->p[GEAR_RA];

	return I > 0 ? I : 0;
}

/* Everything that brakes the shaft, W at speed w: the motor's mechanical
 * loss (its no-load wattmeter reading less its no-load copper loss, so that
 * W1 = L_M exactly) and, with C1 closed, the gears'. */
static double losses(const lab_model *m, double w, double temp)
{
	double N = fabs(w) * RPM_PER_RADS, I0 = no_load_current(m, fabs(w));
	double L = gear_motor_loss(N) - m->p[GEAR_RA] * I0 * I0;

	if (m->coupled)
		L += gear_loss_rig(N, m->torque, m->ideal ? GEAR_T_REF : temp, m->rig);
	return L;
}

/*
 * The torque that brakes the shaft at speed w >= 0, N m. At working speeds
 * it is the losses in watts over w, which the wattmeter and the analysis
 * see. Below W_COULOMB (400 rev/min) it holds at its value there: brush,
 * bearing and tooth friction and the churning of the oil are a finite
 * torque as the shaft slows, not a constant power, which over w would grow
 * without bound (and made a hump near 290 rev/min that a run-up had to
 * climb). So the loss torque never rises as the shaft slows, the motor
 * breaks the shaft away at rest with a finite current, and a run-down ends,
 * at the event where w comes to zero, in a time J w / torque.
 */
static double loss_torque(const lab_model *m, double w, double temp)
{
	double v = w > W_COULOMB ? w : W_COULOMB;

	return losses(m, v, temp) / v;
}

static int gear_rhs(double t, const double y[], double f[], void *params)
{
	const lab_model *m = params;
	double w = y[0], I = 0;

	if (m->running && !m->fuse)
		I = armature_current(m, t, w);
	f[0] = (m->p[GEAR_KPHI] * I - loss_torque(m, fabs(w), y[1])) / m->p[GEAR_J];
	if (!m->turning)
		f[0] = 0; /* held by friction: see gear_guard */
	if (m->ideal) {
		f[1] = 0;
	} else {
		/* The loop's losses heat the gear case; it settles some 25 degC
		 * above the room at a few hundred watts. */
		double gl = m->coupled ? gear_loss_rig(fabs(w) * RPM_PER_RADS, m->torque, y[1], m->rig)
					 : 0;
		double rise = 40 * gl / (gl + 40);

		f[1] = (m->p[GEAR_AMBIENT] + rise - y[1]) / OIL_TAU;
	}
	f[2] = m->turning ? w : 0;
	return GSL_SUCCESS;
}

/* Turning, the shaft's speed: it only runs forwards (the supply is
 * rectified), and where it comes down to zero is an event. At rest, how
 * much more torque friction holds than the motor gives: negative once the
 * armature breaks the shaft away. */
static double gear_guard(double t, const double y[], void *params)
{
	const lab_model *m = params;

	if (m->turning)
		return y[0];
	return loss_torque(m, 0, y[1]) - m->p[GEAR_KPHI] * armature_current(m, t, 0);
}

/* The shaft has stopped, or the motor has overcome friction at rest: it
 * stays at rest unless the motor's torque is more than friction holds. */
static void settle(lab_model *m, double t, double *y)
{
	y[0] = 0;
	m->turning = m->p[GEAR_KPHI] * armature_current(m, t, 0) > loss_torque(m, 0, y[1]);
}

static void tell(lab_model *m, const char *line);

/* A run-down that ends at rest is said on every front end: C1 and C2 wait
 * for it, and line mode shows no tachometer to watch. */
static void gear_event(double t, double y[], void *params)
{
	lab_model *m = params;
	int was = m->turning;

	settle(m, t, y);
	if (was && !m->turning && !m->running)
		tell(m, "the shaft has stopped: C1 and C2 can be worked");
}

static void gear_destroy(lab_model *m);

static lab_model *gear_create(const double *params, unsigned long seed)
{
	lab_model *m = xcalloc(1, sizeof *m);
	gsl_rng *rig = noise_new(seed, 0);

	memcpy(m->p, params, sizeof m->p);
	for (size_t j = 0; j < GEAR_NVARY; j++)
		m->rig[j] = 1;
	m->mains_phase[0] = 2 * M_PI * gsl_rng_uniform(rig);
	m->mains_phase[1] = 2 * M_PI * gsl_rng_uniform(rig);
	m->tach_cal = noise_uniform(rig, TACH_CAL);
	noise_free(rig);
	m->rng_tach = noise_new(seed, 1);
	m->rng_watt = noise_new(seed, 2);
	m->rng_bolt = noise_new(seed, 3);
	m->ideal = params[GEAR_IDEAL] != 0;
	m->noise = params[GEAR_NOISE] != 0 && !m->ideal;
	m->y[1] = m->ideal ? GEAR_T_REF : params[GEAR_OIL_START];
	m->sys = (eng_system){ 3, gear_rhs, NULL, gear_guard, gear_event, m, state_scale, state_names };
	m->ode = eng_ode_new(&m->sys, STEP, LAB_DT);
	if (!m->ode || eng_ode_set(m->ode, 0, m->y)) {
		gear_destroy(m);
		return NULL;
	}
	return m;
}

static void gear_destroy(lab_model *m)
{
	if (!m)
		return;
	eng_ode_free(m->ode);
	noise_free(m->rng_tach);
	noise_free(m->rng_watt);
	noise_free(m->rng_bolt);
	free(m);
}

/* The exact state now, as eng_ode_cut gives it: -1 only when the cut
 * itself diverged, which the driver then reports (it refuses the restart
 * that follows); a model that had diverged before hands back its last
 * good state, from which a change may mend it. */
static int cut(lab_model *m)
{
	return eng_ode_cut(m->ode, m->y) < 0 ? -1 : 0;
}

/* -1 if the driver cannot run from the state now, or the cut before it
 * diverged. */
static int restart(lab_model *m)
{
	return eng_ode_set(m->ode, m->tick, m->y);
}

/* A line for the front end to show when it next looks (gear_notices); the
 * status line keeps it too, until the next trim. */
static void tell(lab_model *m, const char *line)
{
	size_t have = strlen(m->notices);

	if (have + strlen(line) + 2 <= sizeof m->notices)
		snprintf(m->notices + have, sizeof m->notices - have, "%s\n", line);
	snprintf(m->trim_note, sizeof m->trim_note, "%s", line);
	m->note_tick = m->tick;
}

static int at_rest(const lab_model *m)
{
	return !m->running && !m->turning;
}

/* The switches as the parameters have them. */
static void derive(lab_model *m)
{
	m->ideal = m->p[GEAR_IDEAL] != 0;
	m->noise = m->p[GEAR_NOISE] != 0 && !m->ideal;
}

/* Called once, at rest before anything happens: the rig's factors, which
 * the losses read at every step. */
static void gear_rig(lab_model *m, const double *factor)
{
	memcpy(m->rig, factor, sizeof m->rig);
	restart(m);
}

static int gear_set(lab_model *m, size_t i, double v, char **cause)
{
	double old = m->p[i], y[3];

	if (cut(m)) {
		*cause = xstrdup(eng_ode_failure(m->ode));
		return -1;
	}
	memcpy(y, m->y, sizeof y);
	m->p[i] = v;
	derive(m);
	if (i == GEAR_OIL_START)
		m->y[1] = v;
	if (i == GEAR_IDEAL && m->ideal)
		m->y[1] = GEAR_T_REF;
	if (restart(m)) {
		/* A value no range allows (the bench checks them), or a
		 * diverged model that cannot run from its last good state
		 * at the new value: refused, and the rig is as it was. */
		*cause = xasprintf("the model cannot run so: %s", eng_ode_failure(m->ode));
		m->p[i] = old;
		derive(m);
		memcpy(m->y, y, sizeof y);
		restart(m);
		return -1;
	}
	if (i == GEAR_VARIAC && m->trimming) {
		m->trimming = 0;
		tell(m, "trim stopped: the variac was set by hand");
	}
	return 0;
}

static double gear_get(const lab_model *m, size_t i)
{
	return m->p[i];
}

/* What the hand tachometer shows before its last digit: pressing it slows
 * the shaft (by the motor's speed-torque slope) and its calibration is off
 * by up to 0.5 %. */
static double tach_steady(const lab_model *m)
{
	double N = fabs(m->y[0]) * RPM_PER_RADS;

	if (m->ideal)
		return N;
	if (m->running && !m->fuse)
		N -= TACH_LOAD * m->p[GEAR_RA] / (m->p[GEAR_KPHI] * m->p[GEAR_KPHI]) * RPM_PER_RADS;
	if (m->noise)
		N *= 1 + m->tach_cal;
	return N;
}

/* What it reads: whole rev/min, the last digit flickering. */
static double tach(lab_model *m, int draw)
{
	double N = tach_steady(m);

	if (m->ideal)
		return N;
	if (fabs(m->y[0]) * RPM_PER_RADS < 1)
		return 0;
	if (m->noise && draw)
		N += noise_uniform(m->rng_tach, 1.0);
	return round(N);
}

static int refuse_moving(const lab_model *m, const char *what, char **cause)
{
	if (at_rest(m))
		return 0;
	*cause = xasprintf(m->running ? "stop the motor before you %s"
				      : "wait for the shaft to stop before you %s",
			   what);
	return -1;
}

static int act_lock(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double kg, deg = 0;
	int ok = 0;

	if (parse_double(argv[0], &kg)) {
		*cause = xasprintf("lock takes a mass of 1, 2, 3 or 4 kg, not '%.40s'", argv[0]);
		return -1;
	}
	for (size_t k = 0; k < sizeof masses / sizeof masses[0]; k++)
		ok |= kg == masses[k];
	if (!ok) {
		*cause = xasprintf("the rig's masses are 1, 2, 3 and 4 kg, not %g", kg);
		return -1;
	}
	if (argc > 1 && (parse_double(argv[1], &deg) || deg < 0 || deg > 30)) {
		*cause = xasprintf("the protractor reads 0 to 30 degrees, not '%.40s'", argv[1]);
		return -1;
	}
	if (m->mass > 0) {
		*cause = xasprintf("%g kg is locked in already: unlock first", m->mass);
		return -1;
	}
	if (refuse_moving(m, "lock a torque in: C2 is bolted with the rig at rest", cause))
		return -1;
	cut(m);
	m->mass = kg;
	m->angle = deg;
	m->torque = kg * GEAR_G * m->p[GEAR_ARM] * cos(deg * M_PI / 180);
	if (!m->ideal)
		m->torque *= 1 - (m->noise ? BOLT_LOSS * gsl_rng_uniform(m->rng_bolt) : 0.015);
	restart(m);
	sb_printf(out, "%g kg on the rod at %g deg: %.2f N m locked into the loop", kg, deg,
		  kg * GEAR_G * m->p[GEAR_ARM] * cos(deg * M_PI / 180));
	return 0;
}

static int act_motor(lab_model *m, int on, strbuf *out, char **cause)
{
	if (on && m->fuse) {
		*cause = xstrdup("the armature fuse has blown: replace it first");
		return -1;
	}
	if (m->running == on) {
		sb_printf(out, "the motor is already %s", on ? "running" : "stopped");
		return 0;
	}
	if (on && m->p[GEAR_VARIAC] > START_MAX_V) {
		/* Across a standing armature the full variac would
		 * drive tens of amps through the 3 A fuse. */
		*cause = xasprintf("the zero-start interlock holds: turn the variac down "
				   "first (set variac 0; it is at %.0f V)",
				   m->p[GEAR_VARIAC]);
		return -1;
	}
	cut(m);
	m->running = on;
	restart(m);
	sb_printf(out, on ? "motor on, variac at %.0f V" : "motor off", m->p[GEAR_VARIAC]);
	if (!on && m->trimming) {
		m->trimming = 0;
		sb_add(out, "; the trim stops with it");
		snprintf(m->trim_note, sizeof m->trim_note, "trim stopped: the motor was switched off");
		m->note_tick = m->tick;
	}
	return 0;
}

static int act_couple(lab_model *m, int on, strbuf *out, char **cause)
{
	if (m->coupled == on) {
		sb_printf(out, "C1 is already %s", on ? "closed" : "open");
		return 0;
	}
	if (refuse_moving(m, on ? "close C1" : "open C1", cause))
		return -1;
	cut(m);
	m->coupled = on;
	restart(m);
	sb_add(out, on ? "C1 closed: the motor drives the gear loop" : "C1 open: the motor runs alone");
	return 0;
}

static int act_unlock(lab_model *m, strbuf *out, char **cause)
{
	if (m->mass == 0) {
		sb_add(out, "no torque is locked in");
		return 0;
	}
	if (refuse_moving(m, "unbolt C2", cause))
		return -1;
	cut(m);
	m->mass = m->angle = m->torque = 0;
	restart(m);
	sb_add(out, "C2 unbolted: no torque in the loop");
	return 0;
}

static int act_trim(lab_model *m, const char *arg, strbuf *out, char **cause)
{
	double rpm;

	if (parse_double(arg, &rpm) || rpm < 200 || rpm > 2200) {
		*cause = xasprintf("trim takes 200 to 2200 rev/min, not '%.40s'", arg);
		return -1;
	}
	if (!m->running || m->fuse) {
		*cause = xstrdup(m->fuse ? "the armature fuse has blown: replace it first"
					 : "start the motor before you trim its speed");
		return -1;
	}
	m->trimming = 1;
	m->target = rpm;
	m->hold = m->corrections = m->stalled = 0;
	m->knob = m->p[GEAR_VARIAC];
	m->trim_note[0] = '\0';
	sb_printf(out, "trimming the variac for %.0f rev/min", rpm);
	return 0;
}

static int act_replace(lab_model *m, strbuf *out)
{
	if (!m->fuse) {
		sb_add(out, "the fuse is good");
		return 0;
	}
	m->fuse = 0;
	sb_add(out, "new fuse in; bring the variac up gently (trim does)");
	return 0;
}

static int gear_act(lab_model *m, size_t i, int argc, char **argv, strbuf *out, char **cause)
{
	switch ((enum gear_action)i) {
	case GEAR_ACT_START:
	case GEAR_ACT_STOP:
		return act_motor(m, i == GEAR_ACT_START, out, cause);
	case GEAR_ACT_COUPLE:
	case GEAR_ACT_UNCOUPLE:
		return act_couple(m, i == GEAR_ACT_COUPLE, out, cause);
	case GEAR_ACT_LOCK:
		return act_lock(m, argc, argv, out, cause);
	case GEAR_ACT_UNLOCK:
		return act_unlock(m, out, cause);
	case GEAR_ACT_TRIM:
		return act_trim(m, argv[0], out, cause);
	case GEAR_ACT_REPLACE:
		return act_replace(m, out);
	case GEAR_NACTIONS:
		break;
	}
	*cause = xasprintf("the gear bench has no action %zu", i);
	return -1;
}

static void gear_sample(void *ctx, long tick, const double *y)
{
	lab_model *m = ctx;
	double t = (double)tick * LAB_DT, w = y[0], W;

	m->tick = tick;
	memcpy(m->y, y, sizeof m->y);
	m->current = m->running && !m->fuse ? armature_current(m, t, w) : 0;
	if (m->ideal) {
		/* the textbook wattmeter: losses only, copper at its no-load value */
		double I0 = no_load_current(m, fabs(w));

		W = m->p[GEAR_KPHI] * m->current * w + m->p[GEAR_RA] * I0 * I0;
	} else {
		W = armature_volts(m, t) * m->current;
	}
	if (!m->running || m->fuse)
		W = 0;
	m->watts_clean = W;
	if (m->noise && (tick & 7) == 0)
		m->watts_now = W + noise_gauss(m->rng_watt, WATT_JITTER);
	else if (!m->noise)
		m->watts_now = W;
	m->needle += (m->watts_now - m->needle) * (LAB_DT / WATT_TAU);
	if (fabs(m->current) > GEAR_FUSE_A && !m->ideal) {
		if (++m->over_ticks > (long)(FUSE_S * LAB_TICKS_PER_S)) {
			/* the fuse opens the armature circuit: the motor is off
			 * until it is replaced and started again */
			m->fuse = 1;
			m->running = 0;
			tell(m, m->trimming ? "the armature fuse has blown (over 3 A): the motor is off, "
					      "the trim stopped"
					    : "the armature fuse has blown (over 3 A): the motor is off");
			m->trimming = 0;
		}
	} else {
		m->over_ticks = 0;
	}
}

/* The trim is over: say how, and let scripts go on. */
static void trim_end(lab_model *m, const char *fmt, double a, double b)
{
	char line[96];

	m->trimming = 0;
	snprintf(line, sizeof line, fmt, a, b);
	tell(m, line);
}

/*
 * One correction of the hand on the variac, every h = 0.2 s.
 *
 * The hand knows the rig as a student comes to: the settled speed follows
 * the variac at G = 0.9 / k_phi rad/s a volt, and the shaft takes its time
 * constant tau = J R_a / k_phi^2 to follow (0.2 s on the default rig, over
 * a minute with a heavy shaft on a weak motor). It reads the tachometer
 * through the flicker of its last digit, and from how the speed moved since
 * the last correction it sees where the speed is heading with the knob where
 * it is: the settled speed n_inf = n_0 + (n_1 - n_0) / (1 - exp(-h / tau)) of
 * a first-order lag. It turns the knob so that the speed closes on the
 * target in about TRIM_TC whatever tau is - a light shaft gets a nudge, a
 * heavy one is driven past and eased back - never more than TRIM_MAX_V a
 * correction, and never so far that the armature current (the wattmeter's
 * watts over the supply volts) would pass TRIM_AMPS, short of the 3 A fuse.
 * Sizing the turns by tau is what keeps a heavy shaft from winding the
 * variac up while the speed lags, and overshooting.
 *
 * It is done when the digits read the target within TRIM_OK, the speed
 * within TRIM_FINE, where it is heading within TRIM_SETTLED of where it is,
 * and the wattmeter's pointer within TRIM_POINTER of where it is going, for
 * TRIM_HOLD corrections in a row without a turn: a reading taken then is the
 * settled one. It gives up, saying why, at 250 V short of the target, when
 * the current it allows will not take the shaft up to the target, or after
 * TRIM_GIVE_UP_S and 20 tau.
 */
static void trim_step(lab_model *m)
{
	const double h = TRIM_EVERY * LAB_DT, k = m->p[GEAR_KPHI], R = m->p[GEAR_RA];
	double tau = m->p[GEAR_J] * R / (k * k), a = exp(-h / tau), p = exp(-h / TRIM_TC);
	double G = GEAR_VA_FRACTION / k * RPM_PER_RADS, V = m->p[GEAR_VARIAC];
	double n = tach_steady(m), shown = tach(m, 1), e = m->target - n, heading, want, dv, top;
	double knob, v, rise, fine;
	int settled, touch = 0;

	m->corrections++;
	if (m->corrections == 1) {
		m->seen = n; /* a first look, to see which way the speed goes */
		return;
	}
	rise = n - m->seen;
	heading = m->seen + rise / (1 - a);
	/* With the supply below the back-emf no current flows: the shaft only
	 * coasts down until they meet, lower than its slowing suggests. */
	if (m->current <= 0 && m->turning)
		heading += fmin(0, (GEAR_VA_FRACTION * V / k - fabs(m->y[0])) * RPM_PER_RADS);
	m->seen = n;
	/* Holding begins close on the target, as close as the knob's tenths of
	 * a volt allow, with the speed still and the pointer settled; it goes
	 * on while the speed stays within TRIM_OK. With noise on, the mains
	 * wanders the speed as the hand waits: it keeps it there with touches
	 * of a tenth of a volt, as a student does, instead of starting again. */
	fine = TRIM_FINE + (m->noise ? 0.05 * G : 0);
	settled = fabs(heading - n) <= TRIM_SETTLED && fabs(m->needle - m->watts_clean) <= TRIM_POINTER;
	if (fabs(m->target - shown) <= TRIM_OK &&
	    (m->hold ? fabs(e) <= TRIM_OK && (m->noise || settled) : fabs(e) <= fine && settled)) {
		if (++m->hold >= TRIM_HOLD) {
			trim_end(m, "trim: %.0f rev/min held (variac %.1f V)", m->target, V);
			return;
		}
		if (!m->noise || fabs(e) <= fine)
			return;
		touch = 1;
	} else {
		m->hold = 0;
	}
	/* the settled speed that closes the gap in TRIM_TC, and the turn that
	 * heads there */
	want = n + (1 - p) / (1 - a) * e;
	dv = (want - heading) / G;
	knob = m->knob + (touch ? fmax(-0.1, fmin(0.1, dv)) : fmax(-TRIM_MAX_V, fmin(TRIM_MAX_V, dv)));
	/* A turn steps the current up, and the shaft's speeding up takes it
	 * back down with tau: allow the step that is back under TRIM_AMPS in
	 * TRIM_SPIKE, a third of the time the fuse takes to blow. A shaft that
	 * friction holds at rest takes nothing back. */
	top = V + (TRIM_AMPS - m->current) * (m->turning ? exp(fmin(TRIM_SPIKE / tau, 3)) : 1) * R /
			  GEAR_VA_FRACTION;
	/* held by the current it allows short of the target, and the speed
	 * no longer rising: the rig cannot be run there within it */
	if (knob >= top && rise < TRIM_RISE && n < m->target - TRIM_OK)
		m->stalled++;
	else
		m->stalled = 0;
	m->knob = fmin(250, fmax(0, fmin(knob, top)));
	/* a knob turned by hand stops on tenths of a volt */
	v = m->noise ? round(m->knob * 10) / 10 : m->knob;
	if (v != V) {
		cut(m);
		m->p[GEAR_VARIAC] = v;
		restart(m);
	}
	if (m->p[GEAR_VARIAC] >= 250 && heading < m->target - TRIM_OK)
		trim_end(m, "trim gave up: at the variac's %.0f V the shaft goes no faster than about "
			    "%.0f rev/min",
			 250, fmax(0, heading));
	else if (m->stalled >= TRIM_STALL)
		trim_end(m, "trim gave up at %.0f rev/min: more would take over %.1f A, near the "
			    "armature's 3 A fuse",
			 shown, TRIM_AMPS);
	else if (m->corrections * h >= TRIM_GIVE_UP_S + 20 * tau)
		trim_end(m, "trim gave up after %.0f s at %.0f rev/min: the speed will not settle",
			 m->corrections * h, shown);
}

static int gear_advance(lab_model *m, long ticks, char **cause)
{
	long end = m->tick + ticks;

	while (m->tick < end) {
		/* The hand moves on absolute ticks, so how the caller chops time
		 * does not change when it moves. */
		long next = end;

		if (m->trimming) {
			long k = (m->tick / TRIM_EVERY + 1) * TRIM_EVERY;

			if (k < next)
				next = k;
		}
		if (eng_ode_advance(m->ode, next - m->tick, gear_sample, m, cause))
			return -1;
		if (m->trimming && m->tick % TRIM_EVERY == 0)
			trim_step(m);
	}
	return 0;
}

static int gear_busy(const lab_model *m)
{
	return m->trimming;
}

static void gear_notices(lab_model *m, strbuf *out)
{
	sb_add(out, m->notices);
	m->notices[0] = '\0';
}

static int gear_record(lab_model *m, lab_reading *r, strbuf *out, char **cause)
{
	double N = tach(m, 1), W = m->needle;

	(void)cause;
	if (!m->ideal) {
		if (m->noise)
			W += noise_gauss(m->rng_watt, 0.5);
		W = WATT_STEP * round(W / WATT_STEP);
		if (W > 1.02 * GEAR_WATT_FS)
			W = 1.02 * GEAR_WATT_FS; /* pegged */
	}
	reading_num(r, "running", m->running && !m->fuse);
	reading_num(r, "speed_rpm", N);
	reading_num(r, "watts", W);
	reading_num(r, "coupled", m->coupled);
	reading_num(r, "mass", m->mass);
	reading_num(r, "angle_deg", m->angle);
	reading_num(r, "torque", m->mass * GEAR_G * m->p[GEAR_ARM] * cos(m->angle * M_PI / 180));
	reading_num(r, "arm", m->p[GEAR_ARM]);
	reading_num(r, "variac", m->p[GEAR_VARIAC]);
	reading_num(r, "oil_C", m->y[1]);
	reading_num(r, "noise", m->p[GEAR_NOISE]);
	reading_num(r, "ideal", m->p[GEAR_IDEAL]);
	if (!*r->label) {
		char buf[48];

		if (m->coupled)
			snprintf(buf, sizeof buf, "%g kg %.0f", m->mass, N);
		else
			snprintf(buf, sizeof buf, "motor %.0f", N);
		free(r->label);
		r->label = xstrdup(buf);
	}
	sb_printf(out, "%.0f rev/min, wattmeter %.0f W, %s", N, W,
		  m->coupled ? "C1 closed" : "C1 open (motor alone)");
	if (m->coupled)
		sb_printf(out, ", %g kg at %g deg", m->mass, m->angle);
	if (W >= GEAR_WATT_FS)
		sb_add(out, " - the wattmeter is pegged!");
	return 0;
}

static void gear_view(const lab_model *m, lab_view *v)
{
	double N = fabs(m->y[0]) * RPM_PER_RADS, loop = m->coupled ? m->torque * fabs(m->y[0]) : 0;

	v->readouts[GEAR_RO_SPEED] = round(N);
	v->readouts[GEAR_RO_WATTS] = fmin(m->needle, 1.02 * GEAR_WATT_FS);
	v->readouts[GEAR_RO_VARIAC] = m->p[GEAR_VARIAC];
	v->readouts[GEAR_RO_OIL] = m->y[1];
	v->readouts[GEAR_RO_POWER] = loop;
	lab_art_put(v, &(gear_art){
			.angle = fmod(m->y[2], 2 * M_PI),
			.rpm = N,
			.mass = m->mass,
			.rod = m->angle,
			.torque = m->torque,
			.power = loop,
			.variac = m->p[GEAR_VARIAC],
			.oil = m->y[1],
			.running = m->running,
			.coupled = m->coupled,
			.fuse = m->fuse,
			.trimming = m->trimming,
		       });
	if (m->fuse)
		snprintf(v->status, sizeof v->status,
			 "FUSE BLOWN (over 3 A): replace, then bring the variac up gently");
	else if (m->trimming)
		snprintf(v->status, sizeof v->status, "trimming the variac for %.0f rev/min", m->target);
	else if (m->trim_note[0] && m->tick - m->note_tick < NOTE_S * LAB_TICKS_PER_S)
		snprintf(v->status, sizeof v->status, "%s", m->trim_note);
	else if (m->running && m->coupled && m->mass > 0)
		snprintf(v->status, sizeof v->status,
			 "%.2f kW circulating in the loop; the mains supplies %.0f W", loop / 1000,
			 m->needle);
	else if (m->running)
		snprintf(v->status, sizeof v->status, "motor %s", m->coupled ? "driving the loop" : "alone");
	else
		snprintf(v->status, sizeof v->status, "motor off%s", m->coupled ? ", C1 closed" : ", C1 open");
}

/* The shaft's kinetic energy: the loop stores nothing else that moves. */
static double gear_energy(const lab_model *m)
{
	return 0.5 * m->p[GEAR_J] * m->y[0] * m->y[0];
}

const lab_ops lab_gear = {
	.id = "gear",
	.title = "Gear train efficiency on a power-circulating rig",
	.ready = 1,
	.params = gear_params,
	.nparams = LAB_COUNT(gear_params, LAB_MAX_PARAMS),
	.actions = gear_actions,
	.nactions = GEAR_NACTIONS,
	.readouts = gear_readouts,
	.nreadouts = LAB_COUNT(gear_readouts, LAB_MAX_READOUTS),
	.nscopes = 0, /* no scope: its instruments are meters */
	.sheet = gear_sheet,
	.create = gear_create,
	.destroy = gear_destroy,
	.set = gear_set,
	.act = gear_act,
	.advance = gear_advance,
	.get = gear_get,
	.busy = gear_busy,
	.notices = gear_notices,
	.record = gear_record,
	.view = gear_view,
	.energy = gear_energy,
	.analyze = gear_analyze,
	.vary = gear_vary,
	.nvary = LAB_COUNT(gear_vary, LAB_MAX_VARY),
	.rig = gear_rig,
	.answers = gear_answers,
	.nanswers = LAB_COUNT(gear_answers, LAB_MAX_ANSWERS),
};
