/*
 * labs/servo_model.c - the servo bench's model (labs/servo.md, "Model").
 *
 * Two masses referred to the load side: the motor, J1 = Jm i^2 at
 * theta1 = theta_m / i, and the load J2 at theta2, joined by the gear:
 *
 *   J1 w1' = M - Mg          J2 w2' = Mg - F2 w2 - Mf - Md
 *   Mg = Cr (d -+ b) + cg d'  with the teeth in contact (|d| > b), 0 inside
 *   the play, d = theta1 - theta2, 2b the backlash.
 *
 * With ideal 0 the gear is a real one: its mesh stiffness ripples at the
 * tooth pass, Cr (1 + r sin(N theta2)), and its play varies with the
 * wheel's eccentricity, b(theta2) = b0 (1 + e sin theta2); both enter
 * through the mesh's energy (gear_torques), so they never make energy.
 *
 * The drive is a speed source with droop: M = (Kq dz(gamma) - w1) / CL,
 * Kq the no-load rate per pump angle and CL the leakage (the electric
 * drive: no dead zone, its own droop). Closed, gamma is a PI on the gyro
 * error e = kgyro (r - w2); open, gamma = r / Kq plus the analyser's sine.
 *
 * Every non-smooth thing is a mode: the teeth (in the play, pushing,
 * pulling, or no play at all), the load's dry friction (stuck, slipping
 * either way, or none) and the pump's dead zone (inside, past either edge,
 * or none). The right-hand side is smooth within a mode; the driver locates
 * the instant a mode stops holding (the guard is the least of the three
 * modes' margins) and the event switches it. So a backlash crossing or a
 * stick is placed inside a tick, the result does not depend on how advance
 * is chopped, and with the Jacobian the driver can step a stiff gear
 * implicitly rather than the whole run in tiny steps.
 */
#include "servo.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/noise.h"
#include "../engine/ode.h"

#define SERVO_PUMP_MAX 0.3 /* rad: full pump deflection */
#define SERVO_RATE_MAX 0.6 /* rad/s at the load, at full deflection */
#define SERVO_KQ       (SERVO_RATE_MAX / SERVO_PUMP_MAX)
/* Leakage: at the default static friction's torque, half the flow of a
 * pump deflected 1 %. rad/s per N m at the load. */
#define SERVO_LEAK_HYD     (0.5 * SERVO_KQ * 0.01 * SERVO_PUMP_MAX / 2500.0)
#define SERVO_W1_ELEC      40.0   /* rad/s: the electric drive's pole */
#define SERVO_J_REF        3400.0 /* kg m^2: J1 + J2 on the defaults */
#define SERVO_GYRO_NOISE   5e-5   /* rad/s rms on the gyro */
#define SERVO_TACHO_RIPPLE 0.01   /* of the tacho voltage */
#define SERVO_TACHO_PULSES 20.0   /* ripple cycles per motor revolution */
#define SERVO_J1_MIN       1.0    /* kg m^2: the least Jm i^2 (the drive's stiffness) */
#define SERVO_H_MAX        0.01   /* s: the longest step with nothing faster */
#define SERVO_EDGE         1e-9   /* of a mode's margin: on its edge */
#define SERVO_EDGE_S       1e-9   /* s: a margin that crosses zero this soon is on its edge */
#define SERVO_HOLD         1e-7   /* of a mode's scale: how far past its edge it holds */
/* A rate past this, at the motor or the load, is a runaway: a hundred
 * times what the pump gives at full stroke. No stable motion of the rig
 * reaches it (the hardest knock, 1e6 N m on the lightest load, open or
 * closed, either drive, 10 mrad of play, does not), and an unstable loop
 * passes it in a few e-foldings, long before its numbers fail. */
#define SERVO_RUNAWAY (100 * SERVO_RATE_MAX)
#define NMARGINS      4 /* the teeth, the load's friction, the dead zone, the runaway */
/* The rig's gear imperfections, on with ideal 0
 * (labs/servo.md, "Beyond the textbook"): the mesh stiffness ripples at
 * the tooth-pass frequency, teeth x the load's angle, and the play varies
 * once a load revolution with the wheel's eccentricity. */
#define SERVO_MESH_TEETH  160.0 /* teeth on the load's wheel */
#define SERVO_MESH_RIPPLE 0.01  /* of the mesh stiffness, either way */
#define SERVO_ECCENTRIC   0.2   /* of the half-play, either way, once a revolution */

enum { TH1, W1, TH2, W2, Z };

struct servo_model {
	double p[SERVO_NPARAMS];
	int ideal, noise;
	/* derived */
	double j1, j2, cr, cg, b, ms, mc, f2, cl, gdz, kp, ki, kgyro;
	/* a class's rig (servo_vary): factors on Cr, cg, the play and the
	 * friction; 1 outside one */
	double rig[SERVO_NVARY];
	double ripple, ecc; /* SERVO_MESH_RIPPLE and SERVO_ECCENTRIC, or 0 with ideal 1 */
	int hydraulic, closed;
	/* modes */
	int contact, slip, pump;
	/* how far past its edge each mode holds (margins' units): set as
	 * it is entered (hold_on) */
	double hold[3];
	/* the runaway: the rate bound now (SERVO_RUNAWAY, or twice the rate a
	 * restart starts from), and why the model stopped, once it has */
	double bound;
	char *why;
	/* inputs */
	enum servo_track track;
	double track_rate, track_hz; /* rad/s, Hz */
	double inj_hz, inj_amp;      /* Hz; rad (open) or rad/s (closed) */
	double md;                   /* disturbance torque now, N m */
	long md_end;                 /* tick it ends; -1 none */
	double scale[SERVO_NSTATE];
	eng_system sys;
	eng_ode *ode;
	/* at the last tick */
	double y[SERVO_NSTATE];
	servo_signals sig;
	int last_sign;
	gsl_rng *rng;
	/* the gyro's zero: drifts at drift (rad/s per s, its sign the seed's)
	 * from drift_t0 on, while noise is on */
	double drift, drift_t0;
	servo_tick_fn *hook;
	void *hook_ctx;
};

static const char *const state_names[] = { "theta1_rad", "omega1_rad/s", "theta2_rad",
					   "omega2_rad/s", "pi_integral_V*s" };

/* The gyro signal's zero at t, rad/s: off with ideal 1 or noise 0 (its
 * way is random), else a steady drift from when it was last turned on. On
 * the signal the recorder and the analyser read, not in the loop, whose
 * zero the stabiliser's drift trim holds: why, in
 * labs/servo.md, "Beyond the textbook". */
static double gyro_zero(const servo_model *m, double t)
{
	return m->noise ? m->drift * (t - m->drift_t0) : 0;
}

/* The rate command at t, with the analyser's sine where the loop is closed. */
static double command(const servo_model *m, double t)
{
	double r = 0, ph;

	switch (m->track) {
	case SERVO_TRACK_OFF:
		break;
	case SERVO_TRACK_CONST:
		r = m->track_rate;
		break;
	case SERVO_TRACK_SINE:
		r = m->track_rate * sin(2 * M_PI * m->track_hz * t);
		break;
	case SERVO_TRACK_TRIANGLE:
		/* starts at 0 rising, like the sine */
		ph = m->track_hz * t + 0.25;
		ph -= floor(ph);
		r = m->track_rate * (ph < 0.5 ? 4 * ph - 1 : 3 - 4 * ph);
		break;
	}
	if (m->closed && m->inj_hz > 0)
		r += m->inj_amp * sin(2 * M_PI * m->inj_hz * t);
	return r;
}

/* The pump angle the controller (or the open-loop command) asks for. */
static double pump_angle(const servo_model *m, double t, const double y[])
{
	double r = command(m, t);

	if (m->closed)
		return m->kp * m->kgyro * (r - y[W2]) + m->ki * y[Z];
	r /= SERVO_KQ;
	if (m->inj_hz > 0)
		r += m->inj_amp * sin(2 * M_PI * m->inj_hz * t);
	return r;
}

/* The pump angle past the dead zone, in the pump's mode. */
static double pump_live(const servo_model *m, double g)
{
	switch (m->pump) {
	case 1:
		return g - m->gdz;
	case -1:
		return g + m->gdz;
	case 0:
		return 0;
	default:
		return g;
	}
}

/* The half-play at the load's angle th2, rad: b0 (1 + e sin th2), so that
 * the rig starts (th2 = 0) with the play it is set to. */
static double play(const servo_model *m, double th2)
{
	return m->b * (1 + m->ecc * sin(th2));
}

/* Which flank is in contact: +1 pushing, -1 pulling, 0 none or no play. */
static int flank(const servo_model *m)
{
	return m->contact == SERVO_PUSH ? 1 : m->contact == SERVO_PULL ? -1 : 0;
}

/* The mesh's elastic twist, past the play at the load's angle. */
static double twist(const servo_model *m, const double y[])
{
	return y[TH1] - y[TH2] - flank(m) * play(m, y[TH2]);
}

/* The gear's torques with the teeth in contact, from the mesh's energy
 * V = k(th2) tw^2 / 2 and its dissipation cg tw'^2 / 2, where tw = d - s
 * b(th2) is the twist (s the flank) and k = Cr (1 + r sin(N th2)) the
 * mesh stiffness rippling at the tooth pass. On the motor, what it
 * transmits, k tw + cg tw'; on the load, that times d tw / d th2 (the
 * eccentric play turns the contact a little) less the stiffness's own
 * gradient, k' tw^2 / 2. Derived from V so that the imperfections store
 * and give back energy but never make it: with no input it cannot grow
 * (test_servo_model's energy test holds V in the total). Both are 0 in
 * the play. */
static void gear_torques(const servo_model *m, const double y[], double *on_motor, double *on_load)
{
	int s = flank(m);
	double th2 = y[TH2], tw, n = SERVO_MESH_TEETH;
	double db = m->b * m->ecc * cos(th2); /* b'(th2) */
	double k = m->cr * (1 + m->ripple * sin(n * th2));
	double dk = m->cr * m->ripple * n * cos(n * th2);
	double geo = 1 + s * db, mg;

	if (m->contact == SERVO_GAP) {
		*on_motor = *on_load = 0;
		return;
	}
	tw = twist(m, y);
	mg = k * tw + m->cg * (y[W1] - geo * y[W2]);
	*on_motor = mg;
	*on_load = mg * geo - 0.5 * dk * tw * tw;
}

/* The gear's torque on the load. */
static double gear_torque(const servo_model *m, const double y[])
{
	double on_motor, on_load;

	gear_torques(m, y, &on_motor, &on_load);
	return on_load;
}

/* What breaks the load free: static friction, and never less than the
 * Coulomb level (else the load would stop and start again at once). */
static double breakaway(const servo_model *m)
{
	return m->ms > m->mc ? m->ms : m->mc;
}

static int servo_rhs(double t, const double y[], double f[], void *params)
{
	const servo_model *m = params;
	double mg, mg1;
	double drive = (SERVO_KQ * pump_live(m, pump_angle(m, t, y)) - y[W1]) / m->cl;

	gear_torques(m, y, &mg1, &mg);
	f[TH1] = y[W1];
	f[W1] = (drive - mg1) / m->j1;
	if (m->slip == SERVO_STUCK) {
		f[TH2] = f[W2] = 0;
	} else {
		double fr = m->slip == SERVO_SMOOTH ? 0 : m->slip * m->mc;

		f[TH2] = y[W2];
		f[W2] = (mg - m->f2 * y[W2] - fr - m->md) / m->j2;
	}
	f[Z] = m->closed ? m->kgyro * (command(m, t) - y[W2]) : 0;
	/* after a runaway the equations give nothing: that is how the event
	 * stops the driver (ode.c fails its restart, keeping the state there) */
	return m->why ? GSL_EBADFUNC : GSL_SUCCESS;
}

/* The ideal gear's Jacobian (no mesh ripple, no eccentric play: their
 * terms are a few per cent of Cr and would have to be added before it is
 * wired). */
static int servo_jac(double t, const double y[], double *J, double dfdt[], void *params)
{
	const servo_model *m = params;
	double f0[SERVO_NSTATE], f1[SERVO_NSTATE], h = 1e-7;
	int engaged = m->contact != SERVO_GAP, moving = m->slip != SERVO_STUCK;
	double live = m->pump == 0 ? 0 : 1; /* slope of the dead zone */
	double dg_dw2 = m->closed ? -m->kp * m->kgyro : 0, dg_dz = m->closed ? m->ki : 0;
	double km = SERVO_KQ * live / m->cl; /* drive torque per pump angle */

	memset(J, 0, SERVO_NSTATE * SERVO_NSTATE * sizeof *J);
#define JA(r, c) J[(r)*SERVO_NSTATE + (c)]
	JA(TH1, W1) = 1;
	JA(W1, W1) = -1 / m->cl / m->j1;
	JA(W1, W2) = km * dg_dw2 / m->j1;
	JA(W1, Z) = km * dg_dz / m->j1;
	if (engaged) {
		JA(W1, TH1) -= m->cr / m->j1;
		JA(W1, TH2) += m->cr / m->j1;
		JA(W1, W1) -= m->cg / m->j1;
		JA(W1, W2) += m->cg / m->j1;
	}
	if (moving) {
		JA(TH2, W2) = 1;
		JA(W2, W2) = -m->f2 / m->j2;
		if (engaged) {
			JA(W2, TH1) = m->cr / m->j2;
			JA(W2, TH2) = -m->cr / m->j2;
			JA(W2, W1) = m->cg / m->j2;
			JA(W2, W2) -= m->cg / m->j2;
		}
	}
	if (m->closed)
		JA(Z, W2) = -m->kgyro;
#undef JA
	/* The inputs' own rates, by a central difference: the profiles are
	 * smooth between their few corners, and this is only the implicit
	 * stepper's linearisation. */
	servo_rhs(t - h, y, f0, params);
	servo_rhs(t + h, y, f1, params);
	for (size_t k = 0; k < SERVO_NSTATE; k++)
		dfdt[k] = (f1[k] - f0[k]) / (2 * h);
	return GSL_SUCCESS;
}

/* The margins by which each mode holds, in units of its own scale (so the
 * least of them is the guard): >= 0 while it holds. Each mode holds a
 * little past its edge (m->hold: SERVO_HOLD of the scale at least; more
 * for a margin moving fast, hold_on), so that a mode just entered starts
 * that far inside its own and a motion that creeps up to an edge without
 * crossing it (the motor coming to rest against the teeth) does not switch
 * back and forth on rounding. */
static void margins(const servo_model *m, double t, const double y[], double g[NMARGINS])
{
	double d = y[TH1] - y[TH2], b = play(m, y[TH2]), gm;

	/* with the eccentric play b(theta2) smooth, each stays a smooth
	 * function of the state, and the driver locates its crossing */
	switch (m->contact) {
	case SERVO_PUSH:
		g[0] = (d - b) / m->scale[TH1] + m->hold[0];
		break;
	case SERVO_PULL:
		g[0] = (-b - d) / m->scale[TH1] + m->hold[0];
		break;
	case SERVO_GAP:
		g[0] = (b - fabs(d)) / m->scale[TH1] + m->hold[0];
		break;
	default:
		g[0] = 1;
	}
	switch (m->slip) {
	case SERVO_FORWARD:
	case SERVO_BACK:
		g[1] = m->slip * y[W2] / m->scale[W2] + m->hold[1];
		break;
	case SERVO_STUCK:
		g[1] = (breakaway(m) - fabs(gear_torque(m, y) - m->md)) / (breakaway(m) + 1) +
		       m->hold[1];
		break;
	default:
		g[1] = 1;
	}
	if (m->pump == 2) {
		g[2] = 1;
	} else {
		gm = pump_angle(m, t, y);
		g[2] = (m->pump == 0 ? m->gdz - fabs(gm) : m->pump * gm - m->gdz) / m->gdz +
		       m->hold[2];
	}
	g[3] = 1 - fmax(fabs(y[W1]), fabs(y[W2])) / m->bound;
}

static double servo_guard(double t, const double y[], void *params)
{
	double g[NMARGINS];

	margins(params, t, y, g);
	return fmin(fmin(g[0], g[1]), fmin(g[2], g[3]));
}

/* The modes that follow from the state alone, away from any edge. */
static void gear_from(servo_model *m, const double y[])
{
	double d = y[TH1] - y[TH2], b = play(m, y[TH2]);

	if (m->b <= 0)
		m->contact = SERVO_LINEAR;
	else
		m->contact = d >= b ? SERVO_PUSH : d <= -b ? SERVO_PULL : SERVO_GAP;
}

static void slip_from(servo_model *m, double y[])
{
	double tq;

	if (m->ms <= 0 && m->mc <= 0) {
		m->slip = SERVO_SMOOTH;
		return;
	}
	if (y[W2] != 0) {
		m->slip = y[W2] > 0 ? SERVO_FORWARD : SERVO_BACK;
		return;
	}
	tq = gear_torque(m, y) - m->md;
	m->slip = fabs(tq) <= breakaway(m) ? SERVO_STUCK : tq > 0 ? SERVO_FORWARD : SERVO_BACK;
}

static void pump_from(servo_model *m, double t, const double y[])
{
	double g;

	if (!m->hydraulic || m->gdz <= 0) {
		m->pump = 2;
		return;
	}
	g = pump_angle(m, t, y);
	m->pump = g >= m->gdz ? 1 : g <= -m->gdz ? -1 : 0;
}

/* The margins a time h on from (t, y), by an Euler step in the modes now. */
static void margins_ahead(const servo_model *m, double t, const double y[], double h,
			  double g[NMARGINS])
{
	double f[SERVO_NSTATE], yh[SERVO_NSTATE];

	servo_rhs(t, y, f, (void *)m);
	for (size_t i = 0; i < SERVO_NSTATE; i++)
		yh[i] = y[i] + h * f[i];
	margins(m, t + h, yh, g);
}

/* Whether margin k is failing: below zero, or at zero and falling (a mode
 * just entered sits on its edge and rises from it; one that has come to
 * its edge falls through it). "At zero" is within SERVO_EDGE of the
 * margin's scale: the driver redoes the step to the crossing it located on
 * the interpolant, and the state it lands on may sit a hair short of it.
 * A margin above that which crosses zero within SERVO_EDGE_S fails too:
 * the driver does not step a time that short (ode.c takes an event within
 * 1e-12 s of the grid as now), so a margin falling fast enough (a pump
 * angle sweeping a small dead zone, a load decelerating hard) is on its
 * edge in time while not yet in value, and a model that waited for the
 * value would be handed the same instant over and over. */
static int failing(const servo_model *m, double t, const double y[], int k)
{
	double g0[NMARGINS], g1[NMARGINS];

	margins(m, t, y, g0);
	if (g0[k] < -SERVO_EDGE)
		return 1;
	margins_ahead(m, t, y, g0[k] > SERVO_EDGE ? SERVO_EDGE_S : 1e-6, g1);
	return g1[k] < 0;
}

/* The hold band of mode k, just entered at (t, y): at least SERVO_HOLD,
 * and at least what the margin moves in 2 SERVO_EDGE_S, from wherever the
 * state sits now. A mode may be left up to SERVO_EDGE_S early (failing),
 * which puts the state that far short of the next mode's edge, outside it;
 * a fixed band smaller than that would fail the new mode at once and hand
 * the instant back (a Zeno cycle between the two). With the band sized to
 * the rate, the new mode starts inside its own margin and rising. */
static void hold_on(servo_model *m, double t, const double y[], int k)
{
	double g0[NMARGINS], g1[NMARGINS], rate, want;

	m->hold[k] = 0;
	margins(m, t, y, g0);
	margins_ahead(m, t, y, SERVO_EDGE_S, g1);
	rate = fabs(g1[k] - g0[k]) / SERVO_EDGE_S;
	want = fmax(SERVO_HOLD, 2 * rate * SERVO_EDGE_S);
	m->hold[k] = want - fmin(g0[k], 0);
}

/* The load sets off the way the torque on it pushes. */
static void break_free(servo_model *m, double t, const double y[])
{
	m->slip = gear_torque(m, y) - m->md > 0 ? SERVO_FORWARD : SERVO_BACK;
	hold_on(m, t, y, 1);
}

/* The rig has run away: the reason, naming what to change
 * (labs/servo.md, "Ranges"). Closed, that is the loop pumping the gear's resonance; open,
 * nothing but the inputs can drive it so. */
static void runaway(servo_model *m, double t, const double y[])
{
	int motor = fabs(y[W1]) >= fabs(y[W2]);
	const char *who = motor ? "the motor's" : "the load's";
	double w = motor ? y[W1] : y[W2];

	if (m->closed)
		m->why =
		    xasprintf("the loop is unstable: at t=%.3f s %s rate (at the load, "
			      "%.3g rad/s) passed %g rad/s, %g times what the pump gives at "
			      "full stroke; lower kp or ki, or the motor's inertia at the load, "
			      "Jm i^2 (lower i or Jm)",
			      t, who, w, m->bound, m->bound / SERVO_RATE_MAX);
	else
		m->why = xasprintf("the rig ran away: at t=%.3f s %s rate (at the load, "
				   "%.3g rad/s) passed %g rad/s, %g times what the pump gives at "
				   "full stroke; lower the injection or the disturbance",
				   t, who, w, m->bound, m->bound / SERVO_RATE_MAX);
}

static void servo_event(double t, double y[], void *params)
{
	servo_model *m = params;

	if (failing(m, t, y, 0)) {
		double d = y[TH1] - y[TH2];

		if (m->contact == SERVO_GAP) {
			m->contact = d > 0 ? SERVO_PUSH : SERVO_PULL;
			m->sig.contacts++;
		} else {
			m->contact = SERVO_GAP;
		}
		hold_on(m, t, y, 0);
		/* a load held by friction may be freed by the new contact */
		if (m->slip == SERVO_STUCK && failing(m, t, y, 1))
			break_free(m, t, y);
	}
	if (failing(m, t, y, 1)) {
		if (m->slip == SERVO_STUCK) {
			break_free(m, t, y);
		} else {
			/* come to rest: it sticks, or sets off the other way */
			y[W2] = 0;
			slip_from(m, y);
			if (m->slip == SERVO_STUCK)
				m->sig.sticks++;
			hold_on(m, t, y, 1);
		}
	}
	if (failing(m, t, y, 2)) {
		double g = pump_angle(m, t, y);

		m->pump = m->pump != 0 ? 0 : g > 0 ? 1 : -1;
		hold_on(m, t, y, 2);
	}
	if (failing(m, t, y, 3))
		runaway(m, t, y);
}

static void derive(servo_model *m)
{
	const double *p = m->p;

	m->ideal = p[SERVO_IDEAL] != 0;
	m->noise = p[SERVO_NOISE] != 0 && !m->ideal;
	m->j1 = p[SERVO_JM] * p[SERVO_I] * p[SERVO_I];
	m->j2 = p[SERVO_J2];
	m->cr = p[SERVO_CR] * m->rig[SERVO_VARY_CR];
	m->cg = p[SERVO_CG] * m->rig[SERVO_VARY_CG];
	m->b = p[SERVO_BACKLASH] * m->rig[SERVO_VARY_PLAY] * 1e-3 / 2;
	m->ripple = m->ideal ? 0 : SERVO_MESH_RIPPLE;
	m->ecc = m->ideal ? 0 : SERVO_ECCENTRIC;
	m->ms = p[SERVO_MS] * m->rig[SERVO_VARY_FRICTION];
	m->mc = p[SERVO_MC] * m->rig[SERVO_VARY_FRICTION];
	m->f2 = p[SERVO_F2];
	m->hydraulic = p[SERVO_DRIVE] == SERVO_DRIVE_HYDRAULIC;
	m->cl = m->hydraulic ? SERVO_LEAK_HYD : 1 / (SERVO_W1_ELEC * SERVO_J_REF);
	m->gdz = p[SERVO_DEADZONE] * 1e-3;
	m->kp = p[SERVO_KP] * 1e-3;
	m->ki = p[SERVO_KI] * 1e-3;
	m->kgyro = p[SERVO_KGYRO];
	m->closed = p[SERVO_LOOP] == SERVO_LOOP_CLOSED;
	/* the error test's sizes: a tenth of the play (or 0.1 mrad), the
	 * slowest command's rate, and the PI's volt-seconds to match */
	m->scale[TH1] = m->scale[TH2] = 1e-4;
	m->scale[W1] = m->scale[W2] = 1e-3;
	m->scale[Z] = 1e-3 * m->kgyro;
}

/* The longest step: 32 to a period of the inputs, and never so long that
 * the free gear's ringing (as a two-mass system) is stepped over by the
 * explicit stepper; a gear stiff enough to be over that is the implicit
 * stepper's business, which the Jacobian lets the driver choose. */
static double step_for(const servo_model *m)
{
	double h = SERVO_H_MAX;

	if (m->inj_hz > 0 && 1 / m->inj_hz / 32 < h)
		h = 1 / m->inj_hz / 32;
	if (m->track == SERVO_TRACK_SINE || m->track == SERVO_TRACK_TRIANGLE)
		if (1 / m->track_hz / 64 < h)
			h = 1 / m->track_hz / 64;
	return h;
}

static int restart(servo_model *m, long tick, double y[])
{
	double t = (double)tick * LAB_DT;

	/* a mode found from the state is inside its own, away from the edge */
	m->hold[0] = m->hold[1] = m->hold[2] = SERVO_HOLD;
	/* a change after a runaway goes on from where it stopped: it may mend
	 * it, and has room to show so before the bound trips again */
	free(m->why);
	m->why = NULL;
	m->bound = fmax(SERVO_RUNAWAY, 2 * fmax(fabs(y[W1]), fabs(y[W2])));
	gear_from(m, y);
	slip_from(m, y);
	if (m->slip == SERVO_STUCK)
		y[W2] = 0;
	pump_from(m, t, y);
	eng_ode_set_step(m->ode, step_for(m));
	return eng_ode_set(m->ode, tick, y);
}

static void sample(void *ctx, long tick, const double *y);

/* Which way the gyro's zero drifts for this seed, +1 or -1: a stream of its
 * own, so that the gyro noise's draws are as they were. */
static double drift_way(unsigned long seed)
{
	gsl_rng *r = noise_new(seed, 2);
	double way = noise_u01(r) < 0.5 ? -1 : 1;

	noise_free(r);
	return way;
}

servo_model *servo_model_new(const double *params, unsigned long seed)
{
	servo_model *m = xcalloc(1, sizeof *m);

	memcpy(m->p, params, sizeof m->p);
	for (size_t j = 0; j < SERVO_NVARY; j++)
		m->rig[j] = 1;
	derive(m);
	m->md_end = -1;
	m->rng = noise_new(seed, 1);
	m->drift = SERVO_GYRO_DRIFT * drift_way(seed);
	/* The Jacobian is written but not handed over yet: on the defaults'
	 * stiff drive the driver chose its implicit stepper, which failed
	 * on a state at rest on the play's edge (labs/servo.md, "Decisions"). */
	(void)servo_jac;
	m->sys = (eng_system){ SERVO_NSTATE, servo_rhs, NULL,     servo_guard,
			       servo_event,  m,         m->scale, state_names };
	m->ode = eng_ode_new(&m->sys, step_for(m), LAB_DT);
	if (!m->ode || restart(m, 0, m->y)) {
		servo_model_free(m);
		return NULL;
	}
	m->last_sign = 0;
	sample(m, 0, m->y);
	return m;
}

void servo_model_free(servo_model *m)
{
	if (!m)
		return;
	eng_ode_free(m->ode);
	noise_free(m->rng);
	free(m->why);
	free(m);
}

/* The exact state now, the grid cut there so that something may change. */
static int cut(servo_model *m, double y[], char **cause)
{
	if (eng_ode_cut(m->ode, y) < 0) {
		*cause = xstrdup(eng_ode_failure(m->ode));
		return -1;
	}
	return 0;
}

static int still(const servo_model *m)
{
	return fabs(m->y[W1]) < 1e-6 && fabs(m->y[W2]) < 1e-6 && m->track == SERVO_TRACK_OFF &&
	       m->inj_hz == 0;
}

int servo_model_set(servo_model *m, size_t i, double v, char **cause)
{
	double y[SERVO_NSTATE], old[SERVO_NPARAMS], old_t0 = m->drift_t0;
	long tick = eng_ode_tick(m->ode);
	int was_noisy;

	if (i >= SERVO_NPARAMS) {
		*cause = xasprintf("the servo bench has no parameter %zu", i);
		return -1;
	}
	if (i == SERVO_I || i == SERVO_JM) {
		double ratio = i == SERVO_I ? v : m->p[SERVO_I],
		       jm = i == SERVO_JM ? v : m->p[SERVO_JM];
		double j1 = jm * ratio * ratio;

		if (j1 < SERVO_J1_MIN) {
			*cause =
			    xasprintf("%s: the motor's inertia at the load, Jm i^2, would be %.3g "
				      "kg*m^2, and it is %g at least (a lighter motor makes the "
				      "drive too stiff to run in real time); raise Jm or i",
				      servo_params[i].name, j1, SERVO_J1_MIN);
			return -1;
		}
	}
	if (i == SERVO_GEAR && v != m->p[SERVO_GEAR] && !still(m)) {
		*cause = xstrdup("gear: the gear is changed with the drive at rest; track off, "
				 "inject off and let it stop first");
		return -1;
	}
	if (cut(m, y, cause))
		return -1;
	memcpy(old, m->p, sizeof old);
	was_noisy = m->noise;
	m->p[i] = v;
	if (i == SERVO_GEAR) {
		const servo_gear_data *g = &servo_gears[(int)v];

		m->p[SERVO_CR] = g->cr;
		m->p[SERVO_CG] = g->cg;
		m->p[SERVO_BACKLASH] = g->backlash;
	}
	derive(m);
	/* a gyro's drift turned on starts from a zero of 0 now */
	if (m->noise && !was_noisy)
		m->drift_t0 = (double)tick * LAB_DT;
	if (restart(m, tick, y)) {
		*cause = xasprintf("the model cannot run so: %s", eng_ode_failure(m->ode));
		memcpy(m->p, old, sizeof old);
		m->drift_t0 = old_t0;
		derive(m);
		restart(m, tick, y);
		return -1;
	}
	return 0;
}

/* At rest, before anything: the state stays, the gear and the friction
 * become the rig's. A restart cannot fail here where the same gear with
 * factor 1 started (the spreads keep every value inside its range). */
void servo_model_rig(servo_model *m, const double *factor)
{
	double y[SERVO_NSTATE];
	char *cause = NULL;

	memcpy(m->rig, factor, sizeof m->rig);
	derive(m);
	if (cut(m, y, &cause) == 0)
		restart(m, eng_ode_tick(m->ode), y);
	free(cause);
}

double servo_model_get(const servo_model *m, size_t i)
{
	return i < SERVO_NPARAMS ? m->p[i] : 0;
}

int servo_model_track(servo_model *m, enum servo_track kind, double rate, double hz, char **cause)
{
	double y[SERVO_NSTATE];

	if (!isfinite(rate) || fabs(rate) > 1000 * SERVO_RATE_MAX) {
		*cause = xasprintf("track: the rate is -%g to %g mrad/s at the load, not %g",
				   1000 * SERVO_RATE_MAX, 1000 * SERVO_RATE_MAX, rate);
		return -1;
	}
	if ((kind == SERVO_TRACK_SINE || kind == SERVO_TRACK_TRIANGLE) &&
	    !(hz >= 0.01 && hz <= 100)) {
		*cause = xasprintf("track: the profile's frequency is 0.01 to 100 Hz, not %g", hz);
		return -1;
	}
	if (cut(m, y, cause))
		return -1;
	m->track = kind;
	m->track_rate = kind == SERVO_TRACK_OFF ? 0 : rate * 1e-3;
	m->track_hz = hz;
	return restart(m, eng_ode_tick(m->ode), y);
}

int servo_model_inject(servo_model *m, double hz, double amplitude, char **cause)
{
	double y[SERVO_NSTATE];

	if (hz != 0 && !(hz >= 0.01 && hz <= 100)) {
		*cause = xasprintf("inject: the analyser runs from 0.01 to 100 Hz, not %g", hz);
		return -1;
	}
	if (!isfinite(amplitude) || amplitude < 0 || amplitude > 1000) {
		*cause = xasprintf("inject: the amplitude is 0 to 1000 (mrad or mrad/s), not %g",
				   amplitude);
		return -1;
	}
	if (cut(m, y, cause))
		return -1;
	m->inj_hz = hz;
	m->inj_amp = hz == 0 ? 0 : amplitude * 1e-3;
	return restart(m, eng_ode_tick(m->ode), y);
}

int servo_model_disturb(servo_model *m, double nm, double seconds, char **cause)
{
	double y[SERVO_NSTATE];
	long ticks = lround(seconds * LAB_TICKS_PER_S);

	if (!isfinite(nm) || fabs(nm) > 1e6 || !(seconds > 0 && seconds <= 60) || ticks < 1) {
		*cause = xasprintf("disturb: takes N*m (up to 1e6 either way) and 0.001 to 60 s, "
				   "not %g N*m for %g s",
				   nm, seconds);
		return -1;
	}
	if (cut(m, y, cause))
		return -1;
	m->md = nm;
	m->md_end = eng_ode_tick(m->ode) + ticks;
	return restart(m, eng_ode_tick(m->ode), y);
}

/* The instruments at a tick, from the state there. */
static void sample(void *ctx, long tick, const double *y)
{
	servo_model *m = ctx;
	servo_signals *s = &m->sig;
	double t = (double)tick * LAB_DT, mg;
	int sign;

	memcpy(m->y, y, sizeof m->y);
	s->tick = tick;
	s->command = command(m, t);
	s->pump = pump_angle(m, t, y);
	s->theta1 = y[TH1];
	s->omega1 = y[W1];
	s->theta2 = y[TH2];
	s->omega2 = y[W2];
	mg = gear_torque(m, y);
	s->gear_torque = mg;
	s->contact = m->contact;
	s->slip = m->slip;
	s->pump_mode = m->pump;
	s->tacho = m->p[SERVO_KTACHO] * m->p[SERVO_I] * y[W1];
	s->gyro = m->kgyro * (y[W2] + gyro_zero(m, t));
	if (m->noise) {
		s->tacho *=
		    1 + SERVO_TACHO_RIPPLE * sin(SERVO_TACHO_PULSES * m->p[SERVO_I] * y[TH1]);
		s->gyro += m->kgyro * noise_gauss(m->rng, SERVO_GYRO_NOISE);
	}
	/* The torque's sign, held through the play: a change is the teeth
	 * taking up the load on their other flanks. */
	sign = mg > 0 ? 1 : mg < 0 ? -1 : 0;
	if (sign != 0) {
		if (m->last_sign != 0 && sign != m->last_sign)
			s->torque_sign_changes++;
		m->last_sign = sign;
	}
	if (m->hook)
		m->hook(m->hook_ctx, s);
}

int servo_model_advance(servo_model *m, long ticks, char **cause)
{
	while (ticks > 0) {
		long now = eng_ode_tick(m->ode), n = ticks;
		double y[SERVO_NSTATE];

		/* the pulse ends on its tick, however time is chopped */
		if (m->md_end >= 0 && m->md_end - now < n)
			n = m->md_end - now;
		if (n > 0 && eng_ode_advance(m->ode, n, sample, m, cause)) {
			/* the driver stopped on the model's word: say the model's */
			if (m->why) {
				free(*cause);
				*cause = xstrdup(m->why);
			}
			return -1;
		}
		ticks -= n;
		if (m->md_end >= 0 && eng_ode_tick(m->ode) == m->md_end) {
			if (cut(m, y, cause))
				return -1;
			m->md = 0;
			m->md_end = -1;
			if (restart(m, eng_ode_tick(m->ode), y)) {
				*cause = xstrdup(eng_ode_failure(m->ode));
				return -1;
			}
		}
	}
	return 0;
}

void servo_model_on_tick(servo_model *m, servo_tick_fn *fn, void *ctx)
{
	m->hook = fn;
	m->hook_ctx = ctx;
}

void servo_model_signals(const servo_model *m, servo_signals *s)
{
	*s = m->sig;
}

double servo_model_energy(const servo_model *m)
{
	double tw = m->contact == SERVO_GAP ? 0 : twist(m, m->y);
	double k = m->cr * (1 + m->ripple * sin(SERVO_MESH_TEETH * m->y[TH2]));

	return 0.5 * m->j1 * m->y[W1] * m->y[W1] + 0.5 * m->j2 * m->y[W2] * m->y[W2] +
	       0.5 * k * tw * tw;
}

void servo_model_state(const servo_model *m, double y[SERVO_NSTATE])
{
	memcpy(y, m->y, sizeof m->y);
}

unsigned long servo_model_steps(const servo_model *m)
{
	return eng_ode_steps(m->ode);
}
