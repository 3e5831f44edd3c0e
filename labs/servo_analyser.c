/*
 * labs/servo_analyser.c - the servo bench's gain-phase analyser and its
 * stepped sweep.
 *
 * The analyser works as a transfer-function analyser does: it injects a
 * sine at f, waits SERVO_SETTLE_S (and at least a period) for the
 * transient, then correlates pump angle, tacho and gyro with the sine over
 * a window of whole periods (a DFT at f). So that a window is whole periods
 * on the 1 ms tick grid, f is moved to the nearest P / (N LAB_DT) with N
 * ticks and P periods; the reading keeps the frequency used. A sweep steps
 * log-spaced through its points, each read over one window and recorded
 * as a reading by the bench itself (lab_ops.taken); it is busy until the
 * last, so a script waits for it.
 */
#include "servo_bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* The analyser's window at about hz: P whole periods in N whole ticks, at
 * least SERVO_WINDOW_S; *used is P / (N LAB_DT). */
static long window_for(double hz, double *used)
{
	double periods = ceil(hz * SERVO_WINDOW_S - 1e-9);
	long n;

	if (periods < 1)
		periods = 1;
	n = lround(periods / (hz * LAB_DT));
	if (n < 1)
		n = 1;
	*used = periods / ((double)n * LAB_DT);
	return n;
}

long servo_settle_for(double hz)
{
	double s = fmax(SERVO_SETTLE_S, 1 / hz);

	return lround(s * LAB_TICKS_PER_S);
}

/* The analyser's ratio a/b of two phasors accumulated over n ticks, as re,
 * im; NAN where either channel's swing, 2 |acc| / n, is under the
 * analyser's floor SERVO_AN_FLOOR (mrad or V): a motor held in the pump's
 * dead zone gives the tacho nothing but rounding, and a ratio of that is
 * no reading (it came out near +470 dB). */
static void ratio(const double *acc, int a, int b, long n, double *re, double *im)
{
	double ar = acc[2 * a], ai = acc[2 * a + 1], br = acc[2 * b], bi = acc[2 * b + 1];
	double d = br * br + bi * bi, floor_sum = SERVO_AN_FLOOR * (double)n / 2;

	if (hypot(ar, ai) < floor_sum || hypot(br, bi) < floor_sum) {
		*re = *im = NAN;
		return;
	}
	*re = (ar * br + ai * bi) / d;
	*im = (ai * br - ar * bi) / d;
}

/* "+1.23 dB +45.6 deg", or "none" for a ratio the analyser did not get. */
const char *servo_gain_phase(char *buf, size_t size, double re, double im)
{
	if (!isfinite(re) || !isfinite(im))
		snprintf(buf, size, "none (no signal)");
	else
		snprintf(buf, size, "%+.2f dB %+.1f deg", 20 * log10(hypot(re, im)),
			 atan2(im, re) * 180 / M_PI);
	return buf;
}

double servo_db_of(double re, double im)
{
	return 20 * log10(hypot(re, im));
}

double servo_deg_of(double re, double im)
{
	return atan2(im, re) * 180 / M_PI;
}

void servo_put_point(const lab_model *m, lab_reading *r)
{
	const an_result *a = &m->last;

	reading_num(r, "freq_hz", a->hz);
	reading_num(r, "gyro_tacho_db", servo_db_of(a->gt_re, a->gt_im));
	reading_num(r, "gyro_tacho_deg", servo_deg_of(a->gt_re, a->gt_im));
	reading_num(r, "tacho_pump_db", servo_db_of(a->tp_re, a->tp_im));
	reading_num(r, "tacho_pump_deg", servo_deg_of(a->tp_re, a->tp_im));
	reading_num(r, "gyro_pump_db", servo_db_of(a->gp_re, a->gp_im));
	reading_num(r, "gyro_pump_deg", servo_deg_of(a->gp_re, a->gp_im));
	reading_num(r, "inject_amp", m->inj_amp);
}

/* Turns the analyser's sine on at about hz (0: off); *used the frequency
 * it runs at. */
int servo_analyser_on(lab_model *m, double hz, double amp, double *used, char **cause)
{
	double f = 0;
	long n = 0;

	if (hz > 0)
		n = window_for(hz, &f);
	if (servo_model_inject(m->sm, f, amp, cause))
		return -1;
	m->inj_hz = f;
	if (hz > 0)
		m->inj_amp = amp;
	m->an_window = n;
	m->an_settle = m->sig.tick + (hz > 0 ? servo_settle_for(f) : 0);
	memset(m->acc, 0, sizeof m->acc);
	m->last.valid = 0;
	if (used)
		*used = f;
	return 0;
}

static double sweep_hz(const lab_model *m, int k)
{
	if (m->sw_n < 2)
		return m->sw_from;
	return m->sw_from * pow(m->sw_to / m->sw_from, (double)k / (m->sw_n - 1));
}

/* Starts point k of the sweep. */
static int sweep_point(lab_model *m, int k, char **cause)
{
	double f;

	m->sw_k = k;
	if (servo_analyser_on(m, sweep_hz(m, k), m->inj_amp, &f, cause))
		return -1;
	m->sw_end = m->an_settle + m->an_window;
	return 0;
}

/* An analyser amplitude out of range: -1 with why, for inject and sweep. */
static int amplitude_bad(const char *who, double amp, char **cause)
{
	if (amp > 0 && amp <= SERVO_INJECT_MAX)
		return 0;
	*cause = xasprintf("%s: the amplitude is more than 0 and up to %g (mrad or mrad/s), not %g",
			   who, SERVO_INJECT_MAX, amp);
	return -1;
}

int servo_act_inject(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double hz, amp = m->inj_amp, f;

	if (m->sweeping) {
		*cause = xstrdup("inject: the analyser is running a sweep (sweep off stops it)");
		return -1;
	}
	if (strcmp(argv[0], "off") == 0) {
		if (argc != 1) {
			*cause = xstrdup("inject off takes nothing more");
			return -1;
		}
		if (servo_analyser_on(m, 0, 0, NULL, cause))
			return -1;
		sb_add(out, "analyser off");
		return 0;
	}
	if (servo_number("inject's HZ", argv[0], &hz, cause) ||
	    (argc == 2 && servo_number("inject's AMPLITUDE", argv[1], &amp, cause)))
		return -1;
	if (!(hz >= SERVO_AN_MIN_HZ && hz <= SERVO_AN_MAX_HZ)) {
		*cause = xasprintf("inject: the analyser runs from %g to %g Hz, not %g",
				   SERVO_AN_MIN_HZ, SERVO_AN_MAX_HZ, hz);
		return -1;
	}
	if (amplitude_bad("inject", amp, cause))
		return -1;
	if (servo_analyser_on(m, hz, amp, &f, cause))
		return -1;
	sb_printf(out, "analyser: %.6g Hz, %g %s into the %s", f, amp,
		  m->p[SERVO_LOOP] == SERVO_LOOP_OPEN ? "mrad" : "mrad/s",
		  m->p[SERVO_LOOP] == SERVO_LOOP_OPEN ? "pump angle" : "rate command");
	if (f != hz)
		sb_printf(out, " (%g Hz asked: whole periods in whole milliseconds)", hz);
	return 0;
}

/* The simulated time a sweep's points take. */
static double sweep_seconds(double from, double to, int n)
{
	double s = 0, used;

	for (int k = 0; k < n; k++) {
		double hz = n < 2 ? from : from * pow(to / from, (double)k / (n - 1));
		long w = window_for(hz, &used);

		s += (double)(servo_settle_for(used) + w) * LAB_DT;
	}
	return s;
}

int servo_act_sweep(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double from, to, pts, secs, amp = m->inj_amp;

	if (strcmp(argv[0], "off") == 0 && argc == 1) {
		if (!m->sweeping) {
			sb_add(out, "no sweep is running");
			return 0;
		}
		if (servo_analyser_on(m, 0, 0, NULL, cause))
			return -1;
		m->sweeping = 0;
		sb_printf(out, "sweep stopped after %d of %d points", m->sw_k, m->sw_n);
		return 0;
	}
	if (argc != 3 && argc != 4) {
		*cause = xstrdup("sweep takes FROM_HZ TO_HZ POINTS [AMPLITUDE], or off");
		return -1;
	}
	if (m->sweeping) {
		*cause = xstrdup("sweep: one is already running (sweep off stops it)");
		return -1;
	}
	if (servo_number("sweep's FROM_HZ", argv[0], &from, cause) ||
	    servo_number("sweep's TO_HZ", argv[1], &to, cause) ||
	    servo_number("sweep's POINTS", argv[2], &pts, cause) ||
	    (argc == 4 && servo_number("sweep's AMPLITUDE", argv[3], &amp, cause)))
		return -1;
	if (argc == 4 && amplitude_bad("sweep", amp, cause))
		return -1;
	if (!(from >= SERVO_AN_MIN_HZ && from <= SERVO_AN_MAX_HZ && to >= SERVO_AN_MIN_HZ &&
	      to <= SERVO_AN_MAX_HZ)) {
		*cause = xasprintf("sweep: the analyser runs from %g to %g Hz, not %g to %g",
				   SERVO_AN_MIN_HZ, SERVO_AN_MAX_HZ, from, to);
		return -1;
	}
	if (from >= to) {
		*cause = xasprintf("sweep: FROM_HZ (%g) must be below TO_HZ (%g)", from, to);
		return -1;
	}
	if (pts != floor(pts) || pts < 2 || pts > SERVO_SWEEP_MAX_POINTS) {
		*cause = xasprintf("sweep: POINTS is a whole number from 2 to %d, not %g",
				   SERVO_SWEEP_MAX_POINTS, pts);
		return -1;
	}
	secs = sweep_seconds(from, to, (int)pts);
	if (secs > SERVO_SWEEP_MAX_S) {
		*cause = xasprintf("sweep: it would take %.0f s of simulated time, more than the "
				   "analyser's %.0f s: fewer points or a higher FROM_HZ",
				   secs, SERVO_SWEEP_MAX_S);
		return -1;
	}
	m->sw_from = from;
	m->sw_to = to;
	m->sw_n = (int)pts;
	m->inj_amp = amp;
	if (sweep_point(m, 0, cause))
		return -1;
	m->sweeping = 1;
	sb_printf(out, "sweep: %d points from %g to %g Hz, %g %s, about %.0f s", m->sw_n, from, to,
		  m->inj_amp, m->p[SERVO_LOOP] == SERVO_LOOP_OPEN ? "mrad" : "mrad/s", secs);
	return 0;
}

/* The sweep's point has been read: record it and go on to the next. */
int servo_sweep_step(lab_model *m, char **cause)
{
	lab_reading *r;
	char label[48], line[160], gt[40], gp[40];

	snprintf(label, sizeof label, "sweep %.4g Hz", m->last.hz);
	r = reading_new(m->sig.tick, label);
	servo_put_params(m, r);
	servo_put_point(m, r);
	if (m->ntaken < MAX_TAKEN)
		m->taken[m->ntaken++] = r;
	else
		reading_free(r); /* cannot happen: advance stops at each point */
	snprintf(line, sizeof line, "sweep point %d of %d at %.4g Hz: gyro/tacho %s, gyro/pump %s",
		 m->sw_k + 1, m->sw_n, m->last.hz,
		 servo_gain_phase(gt, sizeof gt, m->last.gt_re, m->last.gt_im),
		 servo_gain_phase(gp, sizeof gp, m->last.gp_re, m->last.gp_im));
	servo_tell(m, line);
	if (m->sw_k + 1 < m->sw_n)
		return sweep_point(m, m->sw_k + 1, cause);
	m->sweeping = 0;
	snprintf(line, sizeof line, "sweep done: %d points recorded", m->sw_n);
	servo_tell(m, line);
	return servo_analyser_on(m, 0, 0, NULL, cause);
}

void servo_analyser_tick(lab_model *m, const servo_signals *s)
{
	/* e^{-j w t}: a phasor's argument is the signal's phase against the
	 * injected sine's */
	double ph, c, sn, x[3];

	if (!(m->inj_hz > 0 && s->tick > m->an_settle))
		return;
	ph = 2 * M_PI * m->inj_hz * (double)s->tick * LAB_DT;
	c = cos(ph);
	sn = -sin(ph);
	x[0] = 1e3 * s->pump;
	x[1] = s->tacho;
	x[2] = s->gyro;
	for (int k = 0; k < 3; k++) {
		m->acc[2 * k] += x[k] * c;
		m->acc[2 * k + 1] += x[k] * sn;
	}
	if ((s->tick - m->an_settle) % m->an_window == 0) {
		an_result *a = &m->last;

		a->valid = 1;
		a->hz = m->inj_hz;
		ratio(m->acc, 2, 1, m->an_window, &a->gt_re, &a->gt_im);
		ratio(m->acc, 1, 0, m->an_window, &a->tp_re, &a->tp_im);
		ratio(m->acc, 2, 0, m->an_window, &a->gp_re, &a->gp_im);
		m->shown = *a;
		memset(m->acc, 0, sizeof m->acc);
	}
}
