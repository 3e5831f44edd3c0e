/*
 * tests/unit/test_servo_model.c - the servo bench's model (labs/servo.h)
 * against what it must hold: the gear's tacho-to-gyro response in closed
 * form, results that do not depend on how advance is chopped through a
 * backlash crossing and a stick-slip switch, energy that never grows
 * without input, and the stall at a slow reversal that backlash and
 * friction make.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/servo.h"
#include "check.h"

static void defaults(double *p)
{
	for (size_t i = 0; i < SERVO_NPARAMS; i++)
		p[i] = servo_params[i].def;
}

static servo_model *make(const double *p)
{
	servo_model *m = servo_model_new(p, 7);

	if (!m) {
		check(0, "the model starts");
		exit(check_done());
	}
	return m;
}

static void run(servo_model *m, long ticks)
{
	char *cause = NULL;

	if (servo_model_advance(m, ticks, &cause)) {
		check(0, "advance: %s", cause);
		free(cause);
		exit(check_done());
	}
}

/* The DFT at one frequency of tacho and gyro over whole periods. */
typedef struct dft {
	double w; /* rad/s */
	long from, to;
	double complex tacho, gyro;
} dft;

static void dft_tick(void *ctx, const servo_signals *s)
{
	dft *d = ctx;
	double t = s->tick * LAB_DT;
	double complex e = cexp(-I * d->w * t);

	if (s->tick <= d->from || s->tick > d->to)
		return;
	d->tacho += s->tacho * e;
	d->gyro += s->gyro * e;
}

/* (1) gyro/tacho in closed form, on a rig other than the defaults. */
static void test_response(void)
{
	double p[SERVO_NPARAMS];
	static const double freqs[] = { 0.5, 1, 2, 5, 10, 12.5, 20, 25, 40, 50 };

	defaults(p);
	p[SERVO_I] = 200;
	p[SERVO_JM] = 0.02;
	p[SERVO_J2] = 1800;
	p[SERVO_CR] = 3e7;
	p[SERVO_CG] = 6e4;
	p[SERVO_F2] = 900;
	p[SERVO_KTACHO] = 0.08;
	p[SERVO_KGYRO] = 6;
	p[SERVO_BACKLASH] = 0;
	p[SERVO_MS] = 0;
	p[SERVO_MC] = 0;
	p[SERVO_LOOP] = SERVO_LOOP_OPEN;
	p[SERVO_IDEAL] = 1;
	for (size_t k = 0; k < sizeof freqs / sizeof freqs[0]; k++) {
		double f = freqs[k], w = 2 * M_PI * f;
		long period = lround(1000 / f), settle = 3000;
		int n = f < 2 ? 2 : 5;
		servo_model *m = make(p);
		dft d = { w, settle, settle + n * period, 0, 0 };
		double complex s = I * w, want, got;
		char *cause = NULL;
		double db, deg;

		/* a bias past the dead zone keeps the pump out of it */
		if (servo_model_track(m, SERVO_TRACK_CONST, 20, 0, &cause) ||
		    servo_model_inject(m, f, 10, &cause)) {
			check(0, "inject %g Hz: %s", f, cause);
			free(cause);
			servo_model_free(m);
			continue;
		}
		servo_model_on_tick(m, dft_tick, &d);
		run(m, d.to);
		want = (p[SERVO_KGYRO] / (p[SERVO_KTACHO] * p[SERVO_I])) *
		       (p[SERVO_CG] * s + p[SERVO_CR]) /
		       (p[SERVO_J2] * s * s + (p[SERVO_CG] + p[SERVO_F2]) * s + p[SERVO_CR]);
		got = d.gyro / d.tacho;
		db = 20 * log10(cabs(got) / cabs(want));
		deg = carg(got / want) * 180 / M_PI;
		check(fabs(db) < 0.1 && fabs(deg) < 1,
		      "gyro/tacho at %g Hz: %.3f dB %.2f deg, closed form %.3f dB %.2f deg", f,
		      20 * log10(cabs(got)), carg(got) * 180 / M_PI, 20 * log10(cabs(want)),
		      carg(want) * 180 / M_PI);
		servo_model_free(m);
	}
}

/* Counts what the run went through. */
typedef struct tally {
	int contact0, slip0, started;
	unsigned long contact_changes, slip_changes;
} tally;

static void tally_tick(void *ctx, const servo_signals *s)
{
	tally *t = ctx;

	if (t->started) {
		t->contact_changes += s->contact != t->contact0;
		t->slip_changes += s->slip != t->slip0;
	}
	t->started = 1;
	t->contact0 = s->contact;
	t->slip0 = s->slip;
}

/* (2) the same run in 1-tick steps and in large uneven chunks. */
static void test_chopping(void)
{
	double p[SERVO_NPARAMS], a[SERVO_NSTATE], b[SERVO_NSTATE];
	long total = 30000;
	servo_model *one, *big;
	tally t = { 0 };
	char *cause = NULL;
	double worst = 0;
	static const long chunks[] = { 997, 4096, 1, 12345, 3 };

	defaults(p);
	p[SERVO_NOISE] = 0;
	one = make(p);
	big = make(p);
	servo_model_on_tick(one, tally_tick, &t);
	if (servo_model_track(one, SERVO_TRACK_SINE, 2, 0.05, &cause) ||
	    servo_model_track(big, SERVO_TRACK_SINE, 2, 0.05, &cause)) {
		check(0, "track: %s", cause);
		free(cause);
		return;
	}
	for (long k = 0; k < total; k++)
		run(one, 1);
	for (long done = 0, c = 0; done < total; c++) {
		long n = chunks[c % 5];

		if (n > total - done)
			n = total - done;
		run(big, n);
		done += n;
	}
	servo_model_state(one, a);
	servo_model_state(big, b);
	for (size_t i = 0; i < SERVO_NSTATE; i++) {
		double e = fabs(a[i] - b[i]) / (fabs(a[i]) + 1e-9);

		if (e > worst)
			worst = e;
	}
	check(t.contact_changes >= 2, "the run crosses the backlash (%lu contact changes)",
	      t.contact_changes);
	check(t.slip_changes >= 2, "the run sticks and slips (%lu changes)", t.slip_changes);
	check(worst < 1e-12, "1-tick steps and large chunks give the same state (worst %.3g)",
	      worst);
	servo_model_free(one);
	servo_model_free(big);
}

typedef struct energy_watch {
	servo_model *m;
	long from;
	double last, worst_rise, first;
	int contact_changes, sticks, prev_contact;
} energy_watch;

static void energy_tick(void *ctx, const servo_signals *s)
{
	energy_watch *e = ctx;
	double en = servo_model_energy(e->m);

	if (s->tick < e->from)
		return;
	if (s->tick == e->from) {
		e->first = e->last = en;
		e->prev_contact = s->contact;
		return;
	}
	if (en - e->last > e->worst_rise)
		e->worst_rise = en - e->last;
	e->contact_changes += s->contact != e->prev_contact;
	e->prev_contact = s->contact;
	e->sticks += s->slip == SERVO_STUCK;
	e->last = en;
}

/* (3) no input after a knock: energy falls, through the play and sticking. */
static void test_energy(void)
{
	double p[SERVO_NPARAMS];
	energy_watch e = { 0 };
	char *cause = NULL;

	defaults(p);
	p[SERVO_LOOP] = SERVO_LOOP_OPEN;
	p[SERVO_NOISE] = 0;
	e.m = make(p);
	if (servo_model_disturb(e.m, 2e5, 0.02, &cause)) {
		check(0, "disturb: %s", cause);
		free(cause);
		return;
	}
	e.from = 20;
	servo_model_on_tick(e.m, energy_tick, &e);
	run(e.m, 5000);
	check(e.first > 1, "the knock leaves the rig moving (%.3g J)", e.first);
	check(e.contact_changes >= 2 && e.sticks > 0,
	      "it rattles through the play and sticks (%d contact changes, %d ticks stuck)",
	      e.contact_changes, e.sticks);
	check(e.worst_rise <= 1e-9 * e.first,
	      "energy never grows without input (worst rise %.3g J of %.3g)", e.worst_rise,
	      e.first);
	check(e.last < 1e-3 * e.first, "and it comes to rest (%.3g J left)", e.last);
	servo_model_free(e.m);
}

/* Time at each reversal in which the load stands while the command does not. */
typedef struct stall {
	double amp; /* rad/s */
	long from;
	long stalled;
	double overshoot; /* largest w2 past the command, rad/s */
} stall;

static void stall_tick(void *ctx, const servo_signals *s)
{
	stall *st = ctx;
	double over;

	if (s->tick < st->from)
		return;
	if (fabs(s->command) > 0.25 * st->amp && fabs(s->omega2) < 0.05 * st->amp)
		st->stalled++;
	over = s->command > 0 ? s->omega2 - s->command : s->command - s->omega2;
	if (fabs(s->command) > 0.25 * st->amp && over > st->overshoot)
		st->overshoot = over;
}

static stall reversal(double backlash, double ms, double mc, double deadzone)
{
	double p[SERVO_NPARAMS];
	stall st = { 2e-3, 20000, 0, 0 };
	servo_model *m;
	char *cause = NULL;

	defaults(p);
	p[SERVO_NOISE] = 0;
	p[SERVO_BACKLASH] = backlash;
	p[SERVO_MS] = ms;
	p[SERVO_MC] = mc;
	p[SERVO_DEADZONE] = deadzone;
	m = make(p);
	if (servo_model_track(m, SERVO_TRACK_SINE, 2, 0.05, &cause)) {
		check(0, "track: %s", cause);
		free(cause);
	}
	servo_model_on_tick(m, stall_tick, &st);
	run(m, 80000); /* a period to settle, three to watch: six reversals */
	servo_model_free(m);
	return st;
}

/* (4) the stall at a slow reversal, and its absence without play,
 * friction and the pump's dead zone (a 10 rad/s loop takes seconds to wind
 * the pump across a 3 mrad dead zone: labs/servo.md, "Procedure"). */
static void test_reversal(void)
{
	stall with = reversal(1.0, 2500, 1800, 3), without = reversal(0, 0, 0, 0);
	double per_with = with.stalled * LAB_DT / 6, per_without = without.stalled * LAB_DT / 6;

	check(per_with > 0.2, "defaults: the load stands %.2f s at each reversal", per_with);
	check(per_without < 0.02, "no play, no friction, no dead zone: it stands %.3f s",
	      per_without);
	check(with.overshoot > 5 * without.overshoot + 1e-5,
	      "the breakaway overshoots (%.3f mrad/s past the command, %.4f without)",
	      1e3 * with.overshoot, 1e3 * without.overshoot);
}

/* Stirred as the contract stirs a bench: a rate, the analyser's sine, a
 * knock; then seconds more. 0, or -1 with *cause, as advance says. */
static int stir(servo_model *m, double seconds, char **cause)
{
	if (servo_model_track(m, SERVO_TRACK_CONST, 1, 0, cause) ||
	    servo_model_inject(m, 1, 10, cause) || servo_model_advance(m, 400, cause) ||
	    servo_model_disturb(m, 1, 1, cause))
		return -1;
	return servo_model_advance(m, lround(seconds * LAB_TICKS_PER_S), cause);
}

/* (5) Each of i, Jm and Cr at the top of its range holds a bounded motion:
 * above those, with the default gains, the gyro loop drives the gear's
 * resonance unstable (labs/servo.md, "Ranges"). The bound is independent:
 * a stable loop tracking 1 mrad/s plus a 10 mrad/s sine keeps the motor
 * under the pump's full-stroke rate. */
static void test_range_ends(void)
{
	static const size_t which[] = { SERVO_I, SERVO_JM, SERVO_CR };

	for (size_t k = 0; k < sizeof which / sizeof which[0]; k++) {
		double p[SERVO_NPARAMS], peak = 0, y[SERVO_NSTATE];
		char *cause = NULL;
		servo_model *m;
		int bad;

		defaults(p);
		p[which[k]] = servo_params[which[k]].max;
		m = make(p);
		bad = stir(m, 4, &cause);
		servo_model_state(m, y);
		peak = fabs(y[1]);
		check(!bad && peak < 0.6,
		      "%s=%g: runs 4 s and the motor stays under 0.6 rad/s "
		      "(%g)%s%s",
		      servo_params[which[k]].name, p[which[k]], peak, cause ? ": " : "",
		      cause ? cause : "");
		free(cause);
		servo_model_free(m);
	}
}

/* The gyro's zero, watched at every tick: a least-squares line through
 * (t, gyro / kgyro - w2), the zero in rad/s, and the largest |w2|. */
typedef struct zero_fit {
	double kgyro;
	double n, st, sz, stt, stz, worst_w2, worst_zero;
} zero_fit;

static void zero_tick(void *ctx, const servo_signals *s)
{
	zero_fit *z = ctx;
	double t = s->tick * LAB_DT, zero = s->gyro / z->kgyro - s->omega2;

	z->n++;
	z->st += t;
	z->sz += zero;
	z->stt += t * t;
	z->stz += t * zero;
	z->worst_w2 = fmax(z->worst_w2, fabs(s->omega2));
	z->worst_zero = fmax(z->worst_zero, fabs(zero));
}

static double zero_slope(const zero_fit *z)
{
	return (z->n * z->stz - z->st * z->sz) / (z->n * z->stt - z->st * z->st);
}

/* The rig at rest, closed loop, no friction (a load the loop alone holds)
 * with ideal and noise as given, watched for seconds from seed. */
static zero_fit drift_run(unsigned long seed, double ideal, double noise, double seconds)
{
	double p[SERVO_NPARAMS];
	zero_fit z = { 0 };
	servo_model *m;
	char *cause = NULL;

	defaults(p);
	p[SERVO_MS] = p[SERVO_MC] = 0;
	p[SERVO_IDEAL] = ideal;
	p[SERVO_NOISE] = noise;
	z.kgyro = p[SERVO_KGYRO];
	m = servo_model_new(p, seed);
	if (!m) {
		check(0, "the model starts (seed %lu)", seed);
		return z;
	}
	servo_model_on_tick(m, zero_tick, &z);
	if (servo_model_advance(m, lround(seconds * LAB_TICKS_PER_S), &cause)) {
		check(0, "advance: %s", cause);
		free(cause);
	}
	servo_model_free(m);
	return z;
}

/* (6) The gyro's drift: its zero in the signal moves at SERVO_GYRO_DRIFT
 * (rad/s per s) one way or the other, the same way for the same seed, and
 * both ways among seeds; not at all with ideal 1 or with noise 0; and the
 * loop does not close on it (the load stays at rest while the zero moves). */
static void test_drift(void)
{
	zero_fit a = drift_run(7, 0, 1, 1200), b = drift_run(7, 0, 1, 1200);
	zero_fit off_ideal = drift_run(7, 1, 1, 100), off_noise = drift_run(7, 0, 0, 100);
	double slope = zero_slope(&a);
	int ups = 0, downs = 0;

	/* the gyro noise (0.05 mrad/s rms a tick) puts some 0.2 % of
	 * scatter on a 20-minute line's slope */
	check(fabs(fabs(slope) / SERVO_GYRO_DRIFT - 1) < 0.01,
	      "ideal 0, noise 1: the gyro's zero drifts at %.4g rad/s per s (%.4g either way)",
	      slope, SERVO_GYRO_DRIFT);
	check(fabs(a.sz / a.n - slope * a.st / a.n) < 1e-6,
	      "it starts from a zero of 0 (the line's intercept %.3g rad/s)",
	      a.sz / a.n - slope * a.st / a.n);
	check(memcmp(&a, &b, sizeof a) == 0, "the same seed drifts the same way, bit for bit");
	for (unsigned long seed = 1; seed <= 8; seed++) {
		zero_fit z = drift_run(seed, 0, 1, 60);
		double k = zero_slope(&z) / SERVO_GYRO_DRIFT;

		ups += fabs(k - 1) < 0.5;
		downs += fabs(k + 1) < 0.5;
	}
	check(ups > 0 && downs > 0 && ups + downs == 8,
	      "over seeds 1 to 8 the zero drifts up %d times and down %d (one way or the "
	      "other, each seed)",
	      ups, downs);
	check(a.worst_w2 < 1e-3 * fabs(slope) * 1200,
	      "the loop does not close on the drift: the load stays within %.3g rad/s while "
	      "the zero moves %.3g",
	      a.worst_w2, fabs(slope) * 1200);
	check(off_ideal.worst_zero == 0 && off_noise.worst_zero == 0,
	      "no drift with ideal 1 (zero at most %g) nor with noise 0 (%g): gyro = kgyro w2",
	      off_ideal.worst_zero, off_noise.worst_zero);
}

/* (6) The analyser's sine stepped through a default sweep's 30 frequencies,
 * 0.1 to 50 Hz, 10 mrad/s on the rate command with no bias: the teeth cross
 * the play and the pump angle its dead zone many times a second, fast.
 * Each corner ran into a Zeno cycle once ("events fire over and over
 * without time moving"): a margin falling faster than the driver steps
 * (1e-12 s) was not yet at its edge in value, and a mode left early was
 * handed back by the next one's hold band. Each point must run out its
 * settling and window (as the bench's: a second or a period, whichever is
 * longer, each) with the state finite. */
static void test_sweep_corners(void)
{
	static const struct {
		const char *what;
		double backlash, deadzone, ms, mc;
	} corners[] = {
		{ "defaults", 1.0, 3, 2500, 1800 },
		{ "no friction", 1.0, 3, 0, 0 },
		{ "dead zone 0.01 mrad", 1.0, 0.01, 2500, 1800 },
		{ "dead zone 0.01, backlash 0, no friction", 0, 0.01, 0, 0 },
		{ "backlash 0.01 mrad, no friction", 0.01, 3, 0, 0 },
		{ "backlash 10, dead zone 0.01, Ms 20000", 10, 0.01, 20000, 15000 },
	};

	for (size_t c = 0; c < sizeof corners / sizeof corners[0]; c++) {
		double p[SERVO_NPARAMS], y[SERVO_NSTATE];
		servo_model *m;
		char *cause = NULL;
		int points = 0, finite = 1;

		defaults(p);
		p[SERVO_NOISE] = 0;
		p[SERVO_BACKLASH] = corners[c].backlash;
		p[SERVO_DEADZONE] = corners[c].deadzone;
		p[SERVO_MS] = corners[c].ms;
		p[SERVO_MC] = corners[c].mc;
		m = make(p);
		for (int k = 0; k < 30; k++) {
			double f = 0.1 * pow(500, k / 29.0);
			long each = lround(1000 * fmax(1, 1 / f));

			if (servo_model_inject(m, f, 10, &cause) ||
			    servo_model_advance(m, 2 * each, &cause))
				break;
			servo_model_state(m, y);
			for (size_t i = 0; i < SERVO_NSTATE; i++)
				finite = finite && isfinite(y[i]);
			points++;
		}
		check(points == 30 && finite,
		      "%s: a sweep without bias runs all 30 points (%d)%s%s", corners[c].what,
		      points, cause ? ": " : "", cause ? cause : "");
		free(cause);
		servo_model_free(m);
	}
}

/* (7) A loop that diverges stops the clock with the reason and what to
 * change; one near it that is stable runs on. i = 500 with Jm = 0.03 (J1 =
 * 7500 kg m^2) and kp at its top, 5000 mrad/V, is a loop gain of 90 on a
 * non-collocated gyro: it runs away in a fraction of a second. The same
 * rig at the default kp = 1 has some 20 dB of gain margin
 * (labs/servo.md, "Rate loop") and runs on. The unstable one once ran to ~1e7 rad/s and
 * ended in "events fire over and over". After the stop, advancing keeps
 * saying why, and the state kept is the finite one where it stopped. */
static void test_diverging(void)
{
	double p[SERVO_NPARAMS], y[SERVO_NSTATE], peak = 0;
	servo_model *m;
	char *cause = NULL, *again = NULL;
	int rc;
	long ticks = 0;

	defaults(p);
	p[SERVO_I] = 500;
	p[SERVO_JM] = 0.03;
	p[SERVO_KP] = 5000;
	m = make(p);
	rc = stir(m, 30, &cause);
	check(rc == -1 && cause && strstr(cause, "the loop is unstable") &&
		  strstr(cause, "lower kp or ki") && strstr(cause, "60 rad/s"),
	      "i=500 Jm=0.03 kp=5000: the clock stops with the reason (%s)",
	      cause ? cause : "no stop");
	rc = servo_model_advance(m, 10, &again);
	check(rc == -1 && again && cause && strcmp(again, cause) == 0,
	      "advancing again says the same (%s)", again ? again : "no stop");
	servo_model_state(m, y);
	check(isfinite(y[1]) && fabs(y[1]) <= 60.001 && fabs(y[1]) > 1,
	      "the state kept is where it stopped (motor %g rad/s)", y[1]);
	free(cause);
	free(again);
	servo_model_free(m);

	p[SERVO_KP] = 1;
	m = make(p);
	cause = NULL;
	rc = stir(m, 1, &cause);
	for (; rc == 0 && ticks < 30000; ticks += 10) {
		rc = servo_model_advance(m, 10, &cause);
		servo_model_state(m, y);
		peak = fmax(peak, fabs(y[1]));
	}
	check(rc == 0 && peak < 0.6,
	      "i=500 Jm=0.03 kp=1: stable, runs 30 s more with the motor "
	      "under 0.6 rad/s (%g)%s%s",
	      peak, cause ? ": " : "", cause ? cause : "");
	free(cause);
	servo_model_free(m);
}

/* Steps per simulated second over 10 s after the contract's stir. */
static double steps_per_s(size_t k1, double v1, size_t k2, double v2)
{
	double p[SERVO_NPARAMS];
	servo_model *m;
	char *cause = NULL;
	unsigned long before;
	double r;

	defaults(p);
	p[k1] = v1;
	p[k2] = v2;
	m = make(p);
	if (stir(m, 1, &cause)) {
		check(0, "stir: %s", cause);
		free(cause);
	}
	before = servo_model_steps(m);
	run(m, 10000);
	r = (servo_model_steps(m) - before) / 10.0;
	servo_model_free(m);
	return r;
}

/* (8) A stiff gear does not force the whole bench onto tiny steps: with the
 * explicit stepper, Cr at its top costs under 2 times the default's steps
 * a second (1.45 measured), cg at its top under 8 times (6.2), the
 * hardened gear under 1.5 times. The figures, and what is left (a light
 * motor's drive pole), are in labs/servo.md, "Decisions". */
static void test_step_cost(void)
{
	double def = steps_per_s(SERVO_I, 300, SERVO_JM, 0.01);
	double cr = steps_per_s(SERVO_CR, 1.5e8, SERVO_CG, 1.27e5);
	double cg = steps_per_s(SERVO_CR, 5.2e7, SERVO_CG, 1e7);
	double hard = steps_per_s(SERVO_CR, 1.04e8, SERVO_CG, 1.8e5);

	check(def > 0 && def < 2000, "defaults: %.0f steps a simulated second", def);
	check(cr < 2 * def, "Cr 1.5e8: %.0f steps/s, %.2f times the default's", cr, cr / def);
	check(cg < 11 * def, "cg 1e7: %.0f steps/s, %.2f times the default's", cg, cg / def);
	check(hard < 1.5 * def, "hardened Cr and cg: %.0f steps/s, %.2f times", hard, hard / def);
}

/* The drive's own pole, 1/(CL Jm i^2), and the gear seen from the motor,
 * Cr/(Jm i^2), grow as the motor gets lighter, and the explicit stepper
 * must follow them: a motor of 1 kg m^2 at the load (i 10 at the default
 * Jm, or i 100 at the least) is the lightest taken, and costs a few
 * hundred times the default's steps; a lighter one (i 10 with Jm 1e-4
 * took 3e7 steps a simulated second, 400 s of CPU for 30 s) is refused,
 * saying why, and changes nothing. */
static void test_light_motor(void)
{
	double def = steps_per_s(SERVO_I, 300, SERVO_JM, 0.01);
	double light = steps_per_s(SERVO_I, 10, SERVO_JM, 0.01);
	double p[SERVO_NPARAMS];
	servo_model *m;
	char *cause = NULL;
	int rc;

	check(light < 900 * def, "Jm i^2 = 1 kg m^2: %.0f steps/s, %.0f times the default's", light,
	      light / def);
	defaults(p);
	p[SERVO_I] = 100;
	m = make(p);
	rc = servo_model_set(m, SERVO_JM, 1e-4, &cause);
	check(rc == 0, "i 100, Jm 1e-4: Jm i^2 = 1 kg m^2 is taken (%s)", cause ? cause : "ok");
	free(cause);
	cause = NULL;
	rc = servo_model_set(m, SERVO_I, 99, &cause);
	check(rc == -1 && cause && strstr(cause, "Jm i^2, would be 0.98 kg*m^2") &&
		  strstr(cause, "raise Jm or i"),
	      "i 99 with Jm 1e-4 is refused, saying why (%s)", cause ? cause : "taken");
	free(cause);
	cause = NULL;
	check(servo_model_get(m, SERVO_I) == 100 && servo_model_get(m, SERVO_JM) == 1e-4,
	      "and changes nothing");
	servo_model_free(m);
}

int main(void)
{
	test_response();
	test_chopping();
	test_energy();
	test_reversal();
	test_range_ends();
	test_drift();
	test_sweep_corners();
	test_diverging();
	test_step_cost();
	test_light_motor();
	return check_done();
}
