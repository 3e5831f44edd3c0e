/*
 * labs/forced.c - the forced-vibration bench: the pinned bar and spring of
 * the free bench, shaken by an out-of-balance disc that a motor on the bar
 * turns at half its own speed, damped by an oil dashpot, and read through a
 * velocity pickup, an amplifier and a voltmeter. The physics, and where
 * every number comes from: labs/forced.md.
 *
 * Model: I th'' + C th' + K a^2 th = mue dex W^2 cos(phi), phi' = W,
 * I = mbar L^2/3 + Mex dex^2, C = C_air + c dc^2, W the disc's angular
 * speed. The air and the pivot damp the bar where they are, whatever the
 * dashpot's position: only the dashpot's own c acts at dc.
 * The motor does not change speed at once: W follows the knob with a lag,
 * so the bar goes through a real transient after every step - a reading
 * taken too soon is wrong, as the manual warns.
 *
 * Instruments run on the model's signal at every tick: the pickup
 * (44 mV per mm/s, or integrated with a 1 Hz roll-off in DISP mode), the
 * amplifier, and an average-responding voltmeter scaled in rms whose
 * pointer lags 0.5 s. The pointer stops at a pin just past full scale, so
 * nothing it shows or a reading keeps is beyond it; a reading past full
 * scale says meter=over. Driven more than 110 % of full scale for a second,
 * the pointer bends against the pin; it reads nothing until `repair`. A reading is the average of
 * where the pointer dwells over whole turns of the disc (what a student
 * reads off an unsteady pointer), and the stroboscope's phase comes from
 * the same window.
 *
 * Beyond the textbook (ideal 0): the motor's lag and +-0.5 % speed ripple,
 * its own residual unbalance at twice the disc frequency, the DISP
 * integrator's roll-off, a display that shows the speed to 5 rev/min; with
 * noise 1 also 50 Hz hum, pickup noise, pointer jitter, reading scatter and
 * an oil level that is never quite 30 mm.
 */
#include "forced.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/noise.h"
#include "../engine/ode.h"

#define MOTOR_TAU 0.8         /* s: the motor settles on a new speed */
#define RIPPLE 0.005          /* relative speed ripple */
#define RIPPLE_HZ 0.4
#define MOTOR_UNBALANCE 0.02  /* the motor's own, as a fraction of the disc's */
#define METER_TAU 0.5         /* s: pointer movement */
#define FORM_FACTOR 1.1107207345 /* pi / (2 sqrt 2): average to rms of a sine */
#define PIN 1.05              /* of full scale: the pointer's stop */
#define OVERLOAD 1.10         /* of full scale, driven against the pin ... */
#define OVERLOAD_S 1.0        /* ... for this long bends the pointer */
#define HUM_V 30e-6           /* at the amplifier input */
#define PICKUP_NOISE_V 20e-6  /* rms */
#define DISP_CORNER_HZ 1.0
#define READ_MIN_S 2.0        /* a reading watches the pointer this long at least */
#define RING 12000            /* ticks of pointer history kept: 12 s */
#define SCATTER 0.003         /* reading scatter, of full scale */
#define READ_STEP 0.004       /* a careful eye reads a fifth of a division (of 50) */
#define STROBE_SD 1.0         /* deg */
#define OIL_LEVEL 0.05        /* oil level: c_d within +-5 % */
#define CRO_MIN_V 0.005       /* V: the CRO's most sensitive range, 1 mV a division */
#define CRO_BAND 0.1          /* of the range: the trigger arms below -CRO_BAND of it */

static const double ranges[] = { 0.003, 0.01, 0.03, 0.1, 0.3, 1, 3, 10 };

/* What one tick leaves for the reading window. */
typedef struct tick_rec {
	float needle;   /* V, rms-scaled, where the pointer is (at most the pin) */
	float xc, xs;   /* displacement times cos and sin of the disc angle */
} tick_rec;

struct lab_model {
	double p[FORCED_NPARAMS];
	int ideal, noise;
	double I, C, ka2, p0; /* p0: undamped natural frequency, rad/s */
	double ue;            /* the disc's true unbalance times dex, kg m^2 */
	/* A class's rig (forced_vary): the spring, the disc's unbalance and
	 * the two oils' viscosities against their labels; 1 outside one.
	 * What get() and the readings show stays the label. */
	double rig[FORCED_NVARY];
	int custom;           /* c set by hand, not by the oil */
	double oil_level;     /* this filling's factor on c_d */
	double scale[4]; /* of the state, for the integrator's error test */
	eng_system sys;
	eng_ode *ode;
	long tick;
	double y[4]; /* theta, omega, disc angle, disc speed W */
	int running;
	double ripple_phase, hum_phase;
	gsl_rng *rng_sig, *rng_read, *rng_oil;
	/* instruments */
	double x_hp, x_last;   /* DISP integrator's high-pass state */
	double signal;         /* amplifier output, V */
	double needle;         /* V, rms-scaled: where the movement drives the
				* pointer, which the pin stops at PIN full scale */
	double jitter;         /* pointer wander, fraction */
	long over_ticks;
	int damaged, damages;
	int damages_told; /* of damages, those forced_notices has said */
	long damage_tick; /* when the pointer last bent */
	int strobe;
	double swing;
	tick_rec ring[RING];
	long nring;
	/* The sums of the ring's xc and xs over every tick up to each of the
	 * last RING + 1, by tick % (RING + 1): any window's sums in two
	 * subtractions, so that the view's phase costs the same however much
	 * history the window takes (forced_view; a reading adds its window up
	 * afresh, see averages). */
	double sum_xc[RING + 1], sum_xs[RING + 1];
	/* CRO */
	lab_scope cro;
	long sweep_start;
	double sweep_peak;
	int cro_armed;  /* the signal has been below the trigger's band */
	int cro_shrink; /* sweeps in a row that wanted a smaller scale */
};

static const char *const state_names[] = { "theta_rad", "omega_rad/s", "disc_rad",
					   "disc_rad/s" };

static const lab_action forced_actions[FORCED_NACTIONS] = {
	[FORCED_ACT_START] = { "start", "", 0, 0,
			       "start the exciter motor at the speed knob's setting" },
	[FORCED_ACT_STOP] = { "stop", "", 0, 0, "stop the motor" },
	[FORCED_ACT_STROBE] = { "strobe", "on|off", 1, 1,
				"the stroboscope: with it on, readings keep the phase" },
	[FORCED_ACT_REPAIR] = { "repair", "", 0, 0,
				"the instructor straightens a bent voltmeter pointer" },
};

static const lab_readout forced_readouts[] = {
	[FORCED_RO_SPEED] = { "speed", "rev/min", "%.0f", "motor speed display", LAB_FACE_DIGITS,
			      99999, "speed control" },
	[FORCED_RO_METER] = { "meter", "V", "%.4g", "voltmeter pointer", LAB_FACE_POINTER,
			      0 /* switched: the range */, NULL },
	[FORCED_RO_RANGE] = { "range", "V", "%g", "voltmeter full scale" },
	[FORCED_RO_PHASE] = { "phase", "deg", "%.0f", "stroboscope: displacement lag" },
};

static double disc_target(const lab_model *m)
{
	return m->running ? 2 * M_PI * (m->p[FORCED_SPEED] / 2) / 60 : 0;
}

static int forced_rhs(double t, const double y[], double f[], void *params)
{
	const lab_model *m = params;
	double W = y[3], we = W, torque;

	if (!m->ideal)
		we = W * (1 + RIPPLE * sin(2 * M_PI * RIPPLE_HZ * t + m->ripple_phase));
	torque = m->ue * we * we * cos(y[2]);
	if (!m->ideal)
		torque += MOTOR_UNBALANCE * m->ue * 4 * W * W * cos(2 * y[2] + 1.0);
	f[0] = y[1];
	f[1] = (torque - m->C * y[1] - m->ka2 * y[0]) / m->I;
	f[2] = we;
	f[3] = m->ideal ? 0 : (disc_target(m) - W) / MOTOR_TAU;
	return GSL_SUCCESS;
}

/* The Jacobian, so that the driver can tell a stiff rig (a thick oil on a
 * light bar) and step it implicitly. */
static int forced_jac(double t, const double y[], double *J, double dfdt[], void *params)
{
	const lab_model *m = params;
	double W = y[3], k = 1, dk = 0, ue = m->ue;
	double we, cs = cos(y[2]), sn = sin(y[2]);

	if (!m->ideal) {
		double ph = 2 * M_PI * RIPPLE_HZ * t + m->ripple_phase;

		k = 1 + RIPPLE * sin(ph);
		dk = RIPPLE * 2 * M_PI * RIPPLE_HZ * cos(ph);
	}
	we = W * k;
	memset(J, 0, 16 * sizeof *J);
	J[0 * 4 + 1] = 1;
	J[1 * 4 + 0] = -m->ka2 / m->I;
	J[1 * 4 + 1] = -m->C / m->I;
	J[1 * 4 + 2] = -ue * we * we * sn / m->I;
	J[1 * 4 + 3] = 2 * ue * we * k * cs / m->I;
	dfdt[0] = dfdt[3] = 0;
	dfdt[1] = 2 * ue * we * W * dk * cs / m->I;
	dfdt[2] = W * dk;
	if (!m->ideal) {
		double c2 = cos(2 * y[2] + 1.0), s2 = sin(2 * y[2] + 1.0);

		J[1 * 4 + 2] += -MOTOR_UNBALANCE * ue * 4 * W * W * 2 * s2 / m->I;
		J[1 * 4 + 3] += MOTOR_UNBALANCE * ue * 8 * W * c2 / m->I;
		J[3 * 4 + 3] = -1 / MOTOR_TAU;
	}
	J[2 * 4 + 3] = k;
	return GSL_SUCCESS;
}

static double viscosity(const lab_model *m)
{
	double mu20 = m->p[FORCED_OIL] == FORCED_OIL_TELLUS   ? FORCED_MU_TELLUS
		      : m->p[FORCED_OIL] == FORCED_OIL_VITREA ? FORCED_MU_VITREA
							      : 0;

	return mu20 * exp(-FORCED_VISC_PER_DEG * (m->p[FORCED_TEMP] - 20));
}

/* How far this rig's oil in the dashpot is from its label's viscosity:
 * a typed c is a damper of its own, which no oil's factor moves. */
static double oil_factor(const lab_model *m)
{
	if (m->custom)
		return 1;
	return m->p[FORCED_OIL] == FORCED_OIL_TELLUS   ? m->rig[FORCED_VARY_TELLUS]
	       : m->p[FORCED_OIL] == FORCED_OIL_VITREA ? m->rig[FORCED_VARY_VITREA]
						       : 1;
}

static void derive(lab_model *m)
{
	const double *p = m->p;

	m->ideal = p[FORCED_IDEAL] != 0;
	m->noise = p[FORCED_NOISE] != 0 && !m->ideal;
	/* p[FORCED_C] is what the oil's label gives, which get() shows; the
	 * bar feels the rig's own oil. */
	if (!m->custom)
		m->p[FORCED_C] = FORCED_DASHPOT_KAPPA * viscosity(m) * (m->noise ? m->oil_level : 1);
	m->I = p[FORCED_MBAR] * p[FORCED_L] * p[FORCED_L] / 3 +
	       p[FORCED_MEX] * p[FORCED_DEX] * p[FORCED_DEX];
	m->C = FORCED_C_AIR * m->rig[FORCED_VARY_AIR] + m->p[FORCED_C] * oil_factor(m) * p[FORCED_DC] * p[FORCED_DC];
	m->ka2 = p[FORCED_K] * m->rig[FORCED_VARY_K] * p[FORCED_A] * p[FORCED_A];
	m->ue = p[FORCED_MUE] * m->rig[FORCED_VARY_MUE] * p[FORCED_DEX];
	m->p0 = sqrt(m->ka2 / m->I);
}

/* The longest step: 32 a period of the fastest thing moving (the bar's own
 * mode, the disc, or the motor's unbalance at twice the disc), so that the
 * cubic interpolation the instruments read is good to 1e-5; the error
 * control takes shorter ones where it must. */
static double step_for(const lab_model *m)
{
	double w = fmax(m->p0, 2 * fmax(disc_target(m), m->y[3])), h = 2 * M_PI / w / 32;

	return h > 0.005 ? 0.005 : h;
}

/* The sizes the error test measures against: a micrometre at the pickup,
 * a milliradian of the disc, a rev/min of the motor. */
static void set_scale(lab_model *m)
{
	m->scale[0] = 1e-6 / m->p[FORCED_DP];
	m->scale[1] = m->scale[0] * fmax(m->p0, disc_target(m));
	m->scale[2] = 1e-3;
	m->scale[3] = 0.1;
}

/* The smallest of 1, 2, 5 times a power of ten that is at least x (and at
 * least 0.1 mV): the CRO's volts-per-division steps. */
static double step_125(double x)
{
	double e = 1e-4;

	for (;;) {
		if (e >= x)
			return e;
		if (2 * e >= x)
			return 2 * e;
		if (5 * e >= x)
			return 5 * e;
		e *= 10;
	}
}

static void cro_clear(lab_model *m, double ymax)
{
	lab_scope *s = &m->cro;

	s->title = "CRO";
	s->y_up = 1;
	s->xunit = "s";
	s->yunit = "V";
	s->xspan = m->p[FORCED_TIMEBASE];
	s->nbins = LAB_SCOPE_BINS;
	s->ymax = ymax;
	s->ymin = -ymax;
	memset(s->used, 0, sizeof s->used);
	s->head = 0;
	m->sweep_start = m->tick;
	m->sweep_peak = 0;
	m->cro_armed = 0;
}

static void forced_destroy(lab_model *m);

static lab_model *forced_create(const double *params, unsigned long seed)
{
	lab_model *m = xcalloc(1, sizeof *m);
	gsl_rng *rig = noise_new(seed, 0);

	memcpy(m->p, params, sizeof m->p);
	m->ripple_phase = 2 * M_PI * gsl_rng_uniform(rig);
	m->hum_phase = 2 * M_PI * gsl_rng_uniform(rig);
	noise_free(rig);
	m->rng_sig = noise_new(seed, 1);
	m->rng_read = noise_new(seed, 2);
	m->rng_oil = noise_new(seed, 3);
	m->oil_level = 1;
	for (size_t j = 0; j < FORCED_NVARY; j++)
		m->rig[j] = 1;
	/* The empty dashpot's c is 0; any other with no oil is a custom damper. */
	m->custom = params[FORCED_OIL] == FORCED_OIL_NONE && params[FORCED_C] != 0;
	derive(m);
	set_scale(m);
	m->sys = (eng_system){ 4, forced_rhs, forced_jac, NULL, NULL, m, m->scale, state_names };
	m->ode = eng_ode_new(&m->sys, step_for(m), LAB_DT);
	if (!m->ode || eng_ode_set(m->ode, 0, m->y)) {
		forced_destroy(m);
		return NULL;
	}
	cro_clear(m, CRO_MIN_V);
	return m;
}

static void forced_destroy(lab_model *m)
{
	if (!m)
		return;
	eng_ode_free(m->ode);
	noise_free(m->rng_sig);
	noise_free(m->rng_read);
	noise_free(m->rng_oil);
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
	/* With ideal 1 the motor is at its speed at once. */
	if (m->ideal)
		m->y[3] = disc_target(m);
	set_scale(m);
	eng_ode_set_step(m->ode, step_for(m));
	return eng_ode_set(m->ode, m->tick, m->y);
}

static int one_of(double v, const double *set, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (fabs(v - set[i]) <= 1e-9 * set[i])
			return 1;
	return 0;
}

static int check_place(const double *p, size_t i, const char *what, char **cause)
{
	if (p[i] > p[FORCED_L]) {
		*cause = xasprintf("the %s must sit on the bar: %s (%g m) is beyond L (%g m)", what,
				   forced_params[i].name, p[i], p[FORCED_L]);
		return -1;
	}
	return 0;
}

/* Called once, at rest before anything happens: the rig's factors. */
static void forced_rig(lab_model *m, const double *factor)
{
	memcpy(m->rig, factor, sizeof m->rig);
	derive(m);
	restart(m);
}

static int forced_set(lab_model *m, size_t i, double v, char **cause)
{
	double p[FORCED_NPARAMS], old[FORCED_NPARAMS], y[4], oil_level;
	static const double gains[] = { 1, 10, 100 };
	int custom;

	memcpy(p, m->p, sizeof p);
	p[i] = v;
	if (check_place(p, FORCED_A, "spring", cause) || check_place(p, FORCED_DEX, "exciter", cause) ||
	    check_place(p, FORCED_DC, "dashpot", cause) || check_place(p, FORCED_DP, "pickup", cause))
		return -1;
	if (i == FORCED_GAIN && !one_of(v, gains, 3)) {
		*cause = xasprintf("the amplifier's gain is 1, 10 or 100, not %g", v);
		return -1;
	}
	if (i == FORCED_RANGE && !one_of(v, ranges, sizeof ranges / sizeof ranges[0])) {
		*cause = xasprintf("the voltmeter's ranges are 0.003 0.01 0.03 0.1 0.3 1 3 10 V, "
				   "not %g", v);
		return -1;
	}
	if (cut(m)) {
		*cause = xstrdup(eng_ode_failure(m->ode));
		return -1;
	}
	memcpy(old, m->p, sizeof old);
	memcpy(y, m->y, sizeof y);
	custom = m->custom;
	oil_level = m->oil_level;
	m->p[i] = v;
	if (i == FORCED_C)
		m->custom = 1;
	if (i == FORCED_OIL) {
		/* A new filling: the level is never quite the 30 mm mark. */
		m->custom = 0;
		m->oil_level = 1 + noise_uniform(m->rng_oil, OIL_LEVEL);
	}
	derive(m);
	if (restart(m)) {
		/* A value no range allows (the bench checks them), or a
		 * diverged model that cannot run from its last good state
		 * at the new value: refused, and the rig is as it was. */
		*cause = xasprintf("the model cannot run so: %s", eng_ode_failure(m->ode));
		memcpy(m->p, old, sizeof old);
		memcpy(m->y, y, sizeof y);
		m->custom = custom;
		m->oil_level = oil_level;
		derive(m);
		restart(m);
		return -1;
	}
	if (i == FORCED_TIMEBASE)
		cro_clear(m, m->cro.ymax);
	return 0;
}

static double forced_get(const lab_model *m, size_t i)
{
	return m->p[i];
}

static double shown_speed(const lab_model *m)
{
	double rpm = 2 * m->y[3] * 60 / (2 * M_PI);

	return m->ideal ? rpm : 5 * round(rpm / 5);
}

static int act_motor(lab_model *m, int on, strbuf *out)
{
	if (m->running == on) {
		sb_add(out, on ? "the motor is already running" : "the motor is already stopped");
		return 0;
	}
	cut(m);
	m->running = on;
	restart(m);
	if (on)
		sb_printf(out, "motor started: the knob is at %g rev/min (the disc turns at half)",
			  m->p[FORCED_SPEED]);
	else
		sb_add(out, "motor stopped");
	return 0;
}

static int act_strobe(lab_model *m, const char *word, strbuf *out, char **cause)
{
	int on = strcmp(word, "on") == 0;

	if (!on && strcmp(word, "off")) {
		*cause = xasprintf("strobe takes on or off, not '%.40s'", word);
		return -1;
	}
	if (m->strobe == on) {
		sb_printf(out, "the stroboscope is already %s", word);
		return 0;
	}
	m->strobe = on;
	sb_printf(out, "stroboscope %s", word);
	return 0;
}

static int act_repair(lab_model *m, strbuf *out)
{
	if (!m->damaged) {
		sb_add(out, "the voltmeter is not damaged");
		return 0;
	}
	m->damaged = 0;
	m->needle = 0;
	m->over_ticks = 0;
	/* A reading looks back over the pointer's history: not past the
	 * repair, to the bent pointer. */
	m->nring = 0;
	sb_add(out, "the voltmeter's pointer is straightened; choose a safe range");
	return 0;
}

static int forced_act(lab_model *m, size_t i, int argc, char **argv, strbuf *out, char **cause)
{
	(void)argc;
	switch ((enum forced_action)i) {
	case FORCED_ACT_START:
	case FORCED_ACT_STOP:
		return act_motor(m, i == FORCED_ACT_START, out);
	case FORCED_ACT_STROBE:
		return act_strobe(m, argv[0], out, cause);
	case FORCED_ACT_REPAIR:
		return act_repair(m, out);
	case FORCED_NACTIONS:
		break;
	}
	*cause = xasprintf("the forced bench has no action %zu", i);
	return -1;
}

/*
 * The CRO. The trigger arms when the signal goes below -CRO_BAND of the
 * range and fires as it rises back through zero, so a steady signal draws
 * the same trace every sweep. A sweep over, the trace is held until the
 * trigger fires, or for a signal that never does (too slow, or one-sided),
 * until a sweep's time has passed (auto). A signal that stays within the
 * band - a bench at rest, whose hum and noise the range's floor, the CRO's
 * most sensitive setting, keeps to a fraction of a row - neither triggers
 * nor starts an auto sweep: its trace is held, and the screen stays still.
 * The auto-set follows a growing signal at once and a shrinking one only
 * after three sweeps, so the scale does not hunt.
 */
static void cro_sample(lab_model *m, double v)
{
	lab_scope *s = &m->cro;
	double t = (double)(m->tick - m->sweep_start) * LAB_DT, band = CRO_BAND * s->ymax;

	if (v < -band)
		m->cro_armed = 1;
	if (t >= s->xspan) {
		double want;

		if (!(m->cro_armed && v >= 0)) {
			/* held: what comes meanwhile still counts for the scale */
			if (fabs(v) > m->sweep_peak)
				m->sweep_peak = fabs(v);
			if (t < 2 * s->xspan || m->sweep_peak <= band)
				return;
		}
		want = step_125(fmax(1.2 * m->sweep_peak, CRO_MIN_V));
		if (want > s->ymax)
			m->cro_shrink = 0;
		else if (want < s->ymax && ++m->cro_shrink < 3)
			want = s->ymax;
		else
			m->cro_shrink = 0;
		cro_clear(m, want);
		t = 0;
	}
	if (fabs(v) > m->sweep_peak)
		m->sweep_peak = fabs(v);
	lab_scope_put(s, t, v);
}

/* Where the pointer is when the movement drives it to v volts: not past
 * the pin. */
static double pointer(const lab_model *m, double v)
{
	return fmin(v, PIN * m->p[FORCED_RANGE]);
}

static void forced_sample(void *ctx, long tick, const double *y)
{
	lab_model *m = ctx;
	double t = (double)tick * LAB_DT, x = m->p[FORCED_DP] * y[0], v = m->p[FORCED_DP] * y[1];
	double in, target, range = m->p[FORCED_RANGE];
	tick_rec *r;

	m->tick = tick;
	memcpy(m->y, y, sizeof m->y);
	m->swing *= 1 - LAB_DT / 0.15;
	if (fabs(1000 * x) > m->swing)
		m->swing = fabs(1000 * x);
	/* pickup and amplifier */
	if (m->p[FORCED_MODE] == FORCED_MODE_VEL) {
		in = FORCED_PICKUP_V_PER_MM_S * 1000 * v;
	} else if (m->ideal) {
		in = FORCED_DISP_V_PER_MM * 1000 * x;
	} else {
		/* first-order high-pass: the integrator cannot hold DC */
		double a = 1 / (1 + 2 * M_PI * DISP_CORNER_HZ * LAB_DT);

		m->x_hp = a * (m->x_hp + x - m->x_last);
		in = FORCED_DISP_V_PER_MM * 1000 * m->x_hp;
	}
	m->x_last = x;
	if (m->noise)
		in += HUM_V * sin(2 * M_PI * 50 * t + m->hum_phase) +
		      noise_gauss(m->rng_sig, PICKUP_NOISE_V);
	m->signal = m->p[FORCED_GAIN] * in;
	/* the pointer: average-responding, scaled in rms, with a lag */
	target = FORM_FACTOR * fabs(m->signal);
	if (!m->damaged) {
		m->needle += (target - m->needle) * (LAB_DT / METER_TAU);
		m->over_ticks = m->needle > OVERLOAD * range ? m->over_ticks + 1 : 0;
		if (m->over_ticks >= (long)(OVERLOAD_S * LAB_TICKS_PER_S)) {
			m->damaged = 1;
			m->damages++;
			m->damage_tick = tick;
		}
	}
	if (m->noise && (tick & 63) == 0)
		m->jitter = 0.9 * m->jitter + noise_gauss(m->rng_sig, 0.004);
	r = &m->ring[tick % RING];
	r->needle = (float)pointer(m, m->needle);
	r->xc = (float)(x * cos(y[2]));
	r->xs = (float)(x * sin(y[2]));
	m->sum_xc[tick % (RING + 1)] = m->sum_xc[(tick - 1) % (RING + 1)] + r->xc;
	m->sum_xs[tick % (RING + 1)] = m->sum_xs[(tick - 1) % (RING + 1)] + r->xs;
	m->nring++;
	cro_sample(m, m->signal);
}

static int forced_advance(lab_model *m, long ticks, char **cause)
{
	return eng_ode_advance(m->ode, ticks, forced_sample, m, cause);
}

/* The reading window: whole turns of the disc covering READ_MIN_S at least,
 * as much of it as the pointer's history holds. Returns its length in ticks. */
static long window(const lab_model *m)
{
	long n = (long)(READ_MIN_S * LAB_TICKS_PER_S), have = m->nring < RING ? m->nring : RING;
	double W = m->y[3];

	if (W > 0.05) {
		double period = 2 * M_PI / W * LAB_TICKS_PER_S;
		long turns = (long)ceil(READ_MIN_S * LAB_TICKS_PER_S / period);

		while (turns > 1 && (long)lround(turns * period) > have)
			turns--;
		n = lround(turns * period);
	}
	return n > have ? have : n;
}

static void averages(const lab_model *m, double *needle, double *phase)
{
	long n = window(m);
	double sn = 0, sc = 0, ss = 0;

	for (long k = 0; k < n; k++) {
		const tick_rec *r = &m->ring[(m->tick - k) % RING];

		sn += r->needle;
		sc += r->xc;
		ss += r->xs;
	}
	*needle = n ? sn / (double)n : 0;
	/* x = A cos(phi - lag): its products with cos and sin of phi average to
	 * A/2 cos(lag) and A/2 sin(lag). */
	*phase = 180 / M_PI * atan2(ss, sc);
}

/* The phase over the reading window as the view shows it: averages()'s,
 * from the running sums, equal to it to rounding. */
static double phase_now(const lab_model *m)
{
	long n = window(m);
	size_t now = (size_t)(m->tick % (RING + 1)), then = (size_t)((m->tick - n) % (RING + 1));

	return 180 / M_PI * atan2(m->sum_xs[now] - m->sum_xs[then], m->sum_xc[now] - m->sum_xc[then]);
}

/* What the reading stands for at the pickup, as the student works it out. */
static double amplitude_of(const lab_model *m, double meter_v, double speed_rpm)
{
	double peak = M_SQRT2 * meter_v / m->p[FORCED_GAIN];

	if (m->p[FORCED_MODE] == FORCED_MODE_DISP)
		return peak / FORCED_DISP_V_PER_MM;
	if (speed_rpm <= 0)
		return NAN;
	return peak / FORCED_PICKUP_V_PER_MM_S / (2 * M_PI * (speed_rpm / 2) / 60);
}

static const char *oil_word(const lab_model *m)
{
	static const char *const words[] = { "none", "tellus", "vitrea" };

	return m->custom ? "custom" : words[(int)m->p[FORCED_OIL]];
}

static int forced_record(lab_model *m, lab_reading *r, strbuf *out, char **cause)
{
	static const size_t rig[] = { FORCED_K, FORCED_A, FORCED_L, FORCED_MBAR, FORCED_MEX, FORCED_DEX,
				     FORCED_MUE, FORCED_DC, FORCED_DP, FORCED_NOISE, FORCED_IDEAL };
	double needle, phase, speed = shown_speed(m), range = m->p[FORCED_RANGE];
	int over = 0;

	(void)cause;
	averages(m, &needle, &phase);
	if (m->running && !m->damaged) {
		if (!m->ideal) {
			if (m->noise)
				needle += noise_gauss(m->rng_read, SCATTER * range);
			needle = range * READ_STEP * round(needle / (range * READ_STEP));
			if (needle < 0)
				needle = 0;
		}
		/* Past the last division the scale has no number to read: the
		 * reading says so, and keeps the full scale as what it is, a
		 * bound. */
		over = needle > range;
		if (over)
			needle = range;
	}
	reading_num(r, "running", m->running);
	reading_num(r, "speed_rpm", speed);
	reading_num(r, "range_V", range);
	reading_num(r, "gain", m->p[FORCED_GAIN]);
	reading_text(r, "mode", m->p[FORCED_MODE] == FORCED_MODE_VEL ? "vel" : "disp");
	reading_text(r, "oil", oil_word(m));
	reading_num(r, "c", m->p[FORCED_C]);
	reading_num(r, "C_air", FORCED_C_AIR);
	reading_num(r, "temp", m->p[FORCED_TEMP]);
	reading_text(r, "meter", m->damaged ? "damaged" : over ? "over" : "ok");
	reading_num(r, "damages", m->damages);
	for (size_t k = 0; k < sizeof rig / sizeof rig[0]; k++)
		reading_num(r, forced_params[rig[k]].name, m->p[rig[k]]);
	if (!*r->label) {
		char buf[48];

		snprintf(buf, sizeof buf, "%s %.0f", oil_word(m), speed);
		free(r->label);
		r->label = xstrdup(buf);
	}
	sb_printf(out, "speed %.0f rev/min", speed);
	if (!m->running) {
		sb_add(out, ", the motor is stopped: nothing to read");
	} else if (m->damaged) {
		sb_add(out, ", the voltmeter is damaged: no reading (repair)");
	} else if (over) {
		reading_num(r, "meter_V", needle);
		sb_printf(out, ", meter off the scale: the pointer is against its stop past %g V "
			       "(choose a higher range)",
			  range);
	} else {
		reading_num(r, "meter_V", needle);
		reading_num(r, "amplitude_mm", amplitude_of(m, needle, speed));
		sb_printf(out, ", meter %.4g V on the %g V range (%.4g mm at the pickup)", needle, range,
			  amplitude_of(m, needle, speed));
	}
	if (m->strobe && m->running) {
		if (m->noise)
			phase += noise_gauss(m->rng_read, STROBE_SD);
		if (!m->ideal)
			phase = round(phase);
		/* The strobe's scale reads a lag from 0 to 180 degrees; + 0.0
		 * turns a rounded -0 into 0. */
		phase = fmin(180, fmax(0, phase)) + 0.0;
		reading_num(r, "phase_deg", phase);
		sb_printf(out, ", phase %.0f deg", phase);
	}
	return 0;
}

static void forced_view(const lab_model *m, lab_view *v)
{
	double phase = phase_now(m);

	v->readouts[FORCED_RO_SPEED] = shown_speed(m);
	v->readouts[FORCED_RO_METER] = m->damaged ? NAN : pointer(m, m->needle * (1 + m->jitter));
	v->readouts[FORCED_RO_RANGE] = m->p[FORCED_RANGE];
	v->readouts[FORCED_RO_PHASE] = m->strobe && m->running ? phase : NAN;
	v->scopes[FORCED_SCOPE_CRO] = m->cro;
	lab_art_put(v, &(forced_art){
			.tip = 1000 * m->p[FORCED_DP] * m->y[0],
			.swing = m->swing,
			.freq = m->y[3] / (2 * M_PI),
			.disc = fmod(m->y[2], 2 * M_PI),
			.phase = phase,
			.dex = m->p[FORCED_DEX] / m->p[FORCED_L],
			.a = m->p[FORCED_A] / m->p[FORCED_L],
			.dc = m->p[FORCED_DC] / m->p[FORCED_L],
			.dp = m->p[FORCED_DP] / m->p[FORCED_L],
			.running = m->running,
			.damaged = m->damaged,
			.strobe = m->strobe,
			.oil = m->custom ? FORCED_OIL_CUSTOM : (int)m->p[FORCED_OIL],
		       });
	if (m->damaged)
		snprintf(v->status, sizeof v->status,
			 "VOLTMETER DAMAGED: the pointer is bent (repair, then a safer range)");
	else if (!m->running)
		snprintf(v->status, sizeof v->status, "motor stopped: start runs it at the knob's speed");
	else if (m->needle > m->p[FORCED_RANGE])
		snprintf(v->status, sizeof v->status, "pointer past full scale: choose a higher range!");
	else
		snprintf(v->status, sizeof v->status, "motor %.0f rev/min, disc %.2f Hz, %s in the dashpot",
			 shown_speed(m), m->y[3] / (2 * M_PI), oil_word(m));
}

/* A pointer bent while a script or the screen waited is said when it
 * happens, not only when a reading finds the meter dead. */
static void forced_notices(lab_model *m, strbuf *out)
{
	if (m->damages == m->damages_told)
		return;
	m->damages_told = m->damages;
	sb_printf(out,
		  "VOLTMETER DAMAGED at t=%.3f s: over %.0f %% of the %g V range for %g s bent "
		  "the pointer; it reads nothing until repair\n",
		  (double)m->damage_tick / LAB_TICKS_PER_S, OVERLOAD * 100, m->p[FORCED_RANGE], OVERLOAD_S);
}

/* The bar's kinetic and spring energy; the disc's is the motor's input. */
static double forced_energy(const lab_model *m)
{
	return 0.5 * m->I * m->y[1] * m->y[1] + 0.5 * m->ka2 * m->y[0] * m->y[0];
}

const lab_ops lab_forced = {
	.id = "forced",
	.title = "Forced vibration: out-of-balance exciter, oil dashpot, resonance",
	.ready = 1,
	.params = forced_params,
	.nparams = LAB_COUNT(forced_params, LAB_MAX_PARAMS),
	.actions = forced_actions,
	.nactions = FORCED_NACTIONS,
	.readouts = forced_readouts,
	.nreadouts = LAB_COUNT(forced_readouts, LAB_MAX_READOUTS),
	.nscopes = LAB_FIT(FORCED_NSCOPES, LAB_MAX_SCOPES),
	.sheet = forced_sheet,
	.create = forced_create,
	.destroy = forced_destroy,
	.set = forced_set,
	.act = forced_act,
	.advance = forced_advance,
	.get = forced_get,
	.busy = NULL,
	.notices = forced_notices,
	.record = forced_record,
	.view = forced_view,
	.energy = forced_energy,
	.analyze = forced_analyze,
	.vary = forced_vary,
	.nvary = LAB_COUNT(forced_vary, LAB_MAX_VARY),
	.rig = forced_rig,
	.answers = forced_answers,
	.nanswers = LAB_COUNT(forced_answers, LAB_MAX_ANSWERS),
};
