/*
 * labs/servo.c - the servo bench: the model of labs/servo_model.c as an
 * apparatus. A rate command (track), the analyser's sine (inject) and its
 * stepped sweep, a torque pulse on the load (disturb); a four-channel
 * recorder, the torque sign-change counter and the analyser's readout.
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
 *
 * Every boundary (a point's end) lies on an absolute tick, and advance
 * stops there whatever it was asked for: how the engine chops time does
 * not change what is read.
 */
#include "servo.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define REC_N  ((size_t)(SERVO_REC_S * LAB_TICKS_PER_S / SERVO_REC_EVERY))
#define FINE_N ((size_t)(SERVO_REC_S * LAB_TICKS_PER_S))
/* sweep readings waiting for the engine (one an advance in practice:
 * advance stops at each point's end) */
#define MAX_TAKEN 4

/* One sample of the recorder. */
typedef struct rec_row {
	long tick;
	double command, pump, tacho, gyro; /* mrad/s, mrad, V, V */
	unsigned long signs;               /* the counter then */
} rec_row;

/* Every tick of the window, for record's figures: the breakaway's
 * overshoot lasts a few milliseconds, and a 5 ms sample misses it. */
typedef struct fine_row {
	float command, w2; /* mrad/s; w2 the load's true rate */
} fine_row;

/* What the analyser read over one window. */
typedef struct an_result {
	int valid;
	double hz;
	double gt_re, gt_im, tp_re, tp_im, gp_re, gp_im; /* gyro/tacho, tacho/pump, gyro/pump */
} an_result;

struct lab_model {
	servo_model *sm;
	double p[SERVO_NPARAMS];
	servo_signals sig;
	/* recorder ring */
	rec_row *rec;
	size_t rec_head, rec_n;
	fine_row *fine;
	size_t fine_head, fine_n;
	/* the recorder's pens (command, pump, tacho, gyro): where each stands,
	 * the signal a tick ago, and whether they lag (ideal 0) */
	double pen[4], pen_was[4];
	int pen_live;
	/* the analyser: on while inj_hz > 0 */
	double inj_hz, inj_amp; /* Hz (the frequency used), mrad or mrad/s */
	long an_settle;         /* tick the first window starts */
	long an_window;         /* ticks a window */
	double acc[6];          /* re, im of pump, tacho, gyro over the window */
	an_result last;
	an_result shown; /* the last window read, kept past the next point's
			  * start for the screen to show */
	/* the sweep */
	int sweeping, sw_k, sw_n;
	double sw_from, sw_to;
	long sw_end; /* tick the point now being read ends */
	lab_reading *taken[MAX_TAKEN];
	size_t ntaken;
	/* the rate command, for the status line */
	enum servo_track track;
	double track_rate, track_hz;
	strbuf said; /* lines for the front end, until it takes them */
};

static const lab_action servo_actions[SERVO_NACTIONS] = {
	[SERVO_ACT_TRACK] = { "track", "const RATE | triangle RATE HZ | sine RATE HZ | off", 1, 3,
			      "the rate command, mrad/s at the load: constant, a triangle or a "
			      "sine of amplitude RATE at HZ, or none" },
	[SERVO_ACT_INJECT] = { "inject", "HZ [AMPLITUDE] | off", 1, 2,
			       "the analyser's sine: into the pump angle (mrad) with the loop "
			       "open, into the rate command (mrad/s) closed; it reads gain and "
			       "phase as it runs" },
	[SERVO_ACT_SWEEP] = { "sweep", "FROM_HZ TO_HZ POINTS [AMPLITUDE] | off", 1, 4,
			      "the analyser steps log-spaced from FROM_HZ to TO_HZ, reading and "
			      "recording each point by itself, at AMPLITUDE (mrad open, mrad/s "
			      "closed; without it the last one used)" },
	[SERVO_ACT_DISTURB] = { "disturb", "NM SECONDS", 2, 2,
				"a torque pulse of NM on the load for SECONDS (the hull "
				"pitching)" },
};

static const lab_readout servo_readouts[SERVO_NREADOUTS] = {
	[SERVO_RO_COMMAND] = { "command", "mrad/s", "%+.3f", "rate command at the load" },
	[SERVO_RO_LOAD] = { "load", "mrad/s", "%+.3f", "load rate, the gyro's voltage over kgyro" },
	[SERVO_RO_PUMP] = { "pump", "mrad", "%+.2f", "pump (swash block) angle" },
	[SERVO_RO_TACHO] = { "tacho", "V", "%+.4f", "tachometer on the motor shaft" },
	[SERVO_RO_GYRO] = { "gyro", "V", "%+.4f", "rate gyro on the load" },
	[SERVO_RO_SIGNS] = { "signs", "", "%.0f", "counter of the gear torque's sign changes",
			     LAB_FACE_DIGITS, 99999, "torque reversals" },
	[SERVO_RO_AN_HZ] = { "an_hz", "Hz", "%.4g", "analyser: frequency injected" },
	[SERVO_RO_AN_DB] = { "an_db", "dB", "%+.2f", "analyser: gyro/pump gain (V/mrad)" },
	[SERVO_RO_AN_DEG] = { "an_deg", "deg", "%+.1f", "analyser: gyro/pump phase" },
};

/* A line for the front end (servo_notices). Kept whole however many come
 * before it looks: a sweep says a line a point. */
static void tell(lab_model *m, const char *line)
{
	sb_printf(&m->said, "%s\n", line);
}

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

static long settle_for(double hz)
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
static const char *gain_phase(char *buf, size_t size, double re, double im)
{
	if (!isfinite(re) || !isfinite(im))
		snprintf(buf, size, "none (no signal)");
	else
		snprintf(buf, size, "%+.2f dB %+.1f deg", 20 * log10(hypot(re, im)),
			 atan2(im, re) * 180 / M_PI);
	return buf;
}

/* The pens through one tick: a first-order lag of SERVO_PEN_HZ, solved
 * exactly for a signal that runs straight from was to now over the tick
 * (a 10 Hz sine, 100 ticks a period, comes out as the continuous pen
 * draws it to 3 parts in 10^4: the straight lines between ticks). With
 * ideal 1 the pens follow at once; turned on, they start where the signal
 * is. */
static void pens(lab_model *m, const double now[4])
{
	double wc = 2 * M_PI * SERVO_PEN_HZ, a = exp(-wc * LAB_DT);
	double ramp = (1 - a) / (wc * LAB_DT) - a; /* the lag behind a ramp */
	int live = m->p[SERVO_IDEAL] == 0;

	for (int c = 0; c < 4; c++) {
		if (live && m->pen_live)
			m->pen[c] =
			    a * m->pen[c] + (1 - a) * now[c] - ramp * (now[c] - m->pen_was[c]);
		else
			m->pen[c] = now[c];
		m->pen_was[c] = now[c];
	}
	m->pen_live = live;
}

static void on_tick(void *ctx, const servo_signals *s)
{
	lab_model *m = ctx;

	m->sig = *s;
	pens(m, (const double[4]){ 1e3 * s->command, 1e3 * s->pump, s->tacho, s->gyro });
	m->fine[m->fine_head] = (fine_row){ (float)(1e3 * s->command), (float)(1e3 * s->omega2) };
	m->fine_head = (m->fine_head + 1) % FINE_N;
	if (m->fine_n < FINE_N)
		m->fine_n++;
	if (s->tick % SERVO_REC_EVERY == 0) {
		rec_row *r = &m->rec[m->rec_head];

		/* what the pens wrote; the analyser below reads the signals
		 * themselves, electrically */
		r->tick = s->tick;
		r->command = m->pen[0];
		r->pump = m->pen[1];
		r->tacho = m->pen[2];
		r->gyro = m->pen[3];
		r->signs = s->torque_sign_changes;
		m->rec_head = (m->rec_head + 1) % REC_N;
		if (m->rec_n < REC_N)
			m->rec_n++;
	}
	if (m->inj_hz > 0 && s->tick > m->an_settle) {
		/* e^{-j w t}: a phasor's argument is the signal's phase
		 * against the injected sine's */
		double ph = 2 * M_PI * m->inj_hz * (double)s->tick * LAB_DT, c = cos(ph),
		       sn = -sin(ph);
		double x[3] = { 1e3 * s->pump, s->tacho, s->gyro };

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
}

static double db_of(double re, double im)
{
	return 20 * log10(hypot(re, im));
}

static double deg_of(double re, double im)
{
	return atan2(im, re) * 180 / M_PI;
}

/* The parameters and the configuration's words, in every reading. */
static void put_params(const lab_model *m, lab_reading *r)
{
	for (size_t i = 0; i < SERVO_NPARAMS; i++) {
		const lab_param *p = &servo_params[i];

		if (p->kind == LAB_CHOICE)
			reading_text(r, p->name, p->choices[(int)m->p[i]]);
		else
			reading_num(r, p->name, m->p[i]);
	}
}

static void put_point(const lab_model *m, lab_reading *r)
{
	const an_result *a = &m->last;

	reading_num(r, "freq_hz", a->hz);
	reading_num(r, "gyro_tacho_db", db_of(a->gt_re, a->gt_im));
	reading_num(r, "gyro_tacho_deg", deg_of(a->gt_re, a->gt_im));
	reading_num(r, "tacho_pump_db", db_of(a->tp_re, a->tp_im));
	reading_num(r, "tacho_pump_deg", deg_of(a->tp_re, a->tp_im));
	reading_num(r, "gyro_pump_db", db_of(a->gp_re, a->gp_im));
	reading_num(r, "gyro_pump_deg", deg_of(a->gp_re, a->gp_im));
	reading_num(r, "inject_amp", m->inj_amp);
}

/* Turns the analyser's sine on at about hz (0: off); *used the frequency
 * it runs at. */
static int analyser_on(lab_model *m, double hz, double amp, double *used, char **cause)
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
	m->an_settle = m->sig.tick + (hz > 0 ? settle_for(f) : 0);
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
	if (analyser_on(m, sweep_hz(m, k), m->inj_amp, &f, cause))
		return -1;
	m->sw_end = m->an_settle + m->an_window;
	return 0;
}

static void servo_destroy(lab_model *m);

static lab_model *servo_create(const double *params, unsigned long seed)
{
	lab_model *m = xcalloc(1, sizeof *m);

	sb_init(&m->said);
	memcpy(m->p, params, sizeof m->p);
	m->rec = xcalloc(REC_N, sizeof *m->rec);
	m->fine = xcalloc(FINE_N, sizeof *m->fine);
	m->inj_amp = SERVO_INJECT_DEF;
	m->sm = servo_model_new(params, seed);
	if (!m->sm) {
		servo_destroy(m);
		return NULL;
	}
	servo_model_signals(m->sm, &m->sig);
	servo_model_on_tick(m->sm, on_tick, m);
	return m;
}

static void servo_destroy(lab_model *m)
{
	if (!m)
		return;
	servo_model_free(m->sm);
	for (size_t k = 0; k < m->ntaken; k++)
		reading_free(m->taken[k]);
	free(m->rec);
	free(m->fine);
	sb_free(&m->said);
	free(m);
}

static int servo_set(lab_model *m, size_t i, double v, char **cause)
{
	if (servo_model_set(m->sm, i, v, cause))
		return -1;
	for (size_t k = 0; k < SERVO_NPARAMS; k++)
		m->p[k] = servo_model_get(m->sm, k);
	return 0;
}

static double servo_get(const lab_model *m, size_t i)
{
	return servo_model_get(m->sm, i);
}

/* A number from a word, or -1 with *cause naming what it is for. */
static int number(const char *what, const char *word, double *v, char **cause)
{
	char *end;

	*v = strtod(word, &end);
	if (end == word || *end || !isfinite(*v)) {
		*cause = xasprintf("%s takes a number, not '%.40s'", what, word);
		return -1;
	}
	return 0;
}

static int act_track(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	static const char *const kinds[] = { "off", "const", "triangle", "sine" };
	enum servo_track kind = SERVO_TRACK_OFF;
	int want, k;
	double rate = 0, hz = 0;

	for (k = 0; k < 4; k++)
		if (strcmp(argv[0], kinds[k]) == 0)
			break;
	if (k == 4) {
		*cause =
		    xasprintf("track takes const, triangle, sine or off, not '%.40s'", argv[0]);
		return -1;
	}
	kind = (enum servo_track)k;
	want = kind == SERVO_TRACK_OFF ? 1 : kind == SERVO_TRACK_CONST ? 2 : 3;
	if (argc != want) {
		*cause = xasprintf("track %s takes %s", kinds[k],
				   want == 1   ? "nothing more"
				   : want == 2 ? "RATE (mrad/s)"
					       : "RATE (mrad/s) and HZ");
		return -1;
	}
	if (argc >= 2 && number("track's RATE", argv[1], &rate, cause))
		return -1;
	if (argc >= 3 && number("track's HZ", argv[2], &hz, cause))
		return -1;
	if (servo_model_track(m->sm, kind, rate, hz, cause))
		return -1;
	m->track = kind;
	m->track_rate = rate;
	m->track_hz = hz;
	if (kind == SERVO_TRACK_OFF)
		sb_add(out, "no rate command");
	else if (kind == SERVO_TRACK_CONST)
		sb_printf(out, "rate command %g mrad/s", rate);
	else
		sb_printf(out, "rate command: a %s of %g mrad/s at %g Hz", kinds[k], rate, hz);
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

static int act_inject(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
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
		if (analyser_on(m, 0, 0, NULL, cause))
			return -1;
		sb_add(out, "analyser off");
		return 0;
	}
	if (number("inject's HZ", argv[0], &hz, cause) ||
	    (argc == 2 && number("inject's AMPLITUDE", argv[1], &amp, cause)))
		return -1;
	if (!(hz >= SERVO_AN_MIN_HZ && hz <= SERVO_AN_MAX_HZ)) {
		*cause = xasprintf("inject: the analyser runs from %g to %g Hz, not %g",
				   SERVO_AN_MIN_HZ, SERVO_AN_MAX_HZ, hz);
		return -1;
	}
	if (amplitude_bad("inject", amp, cause))
		return -1;
	if (analyser_on(m, hz, amp, &f, cause))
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

		s += (double)(settle_for(used) + w) * LAB_DT;
	}
	return s;
}

static int act_sweep(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double from, to, pts, secs, amp = m->inj_amp;

	if (strcmp(argv[0], "off") == 0 && argc == 1) {
		if (!m->sweeping) {
			sb_add(out, "no sweep is running");
			return 0;
		}
		if (analyser_on(m, 0, 0, NULL, cause))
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
	if (number("sweep's FROM_HZ", argv[0], &from, cause) ||
	    number("sweep's TO_HZ", argv[1], &to, cause) ||
	    number("sweep's POINTS", argv[2], &pts, cause) ||
	    (argc == 4 && number("sweep's AMPLITUDE", argv[3], &amp, cause)))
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

static int act_disturb(lab_model *m, char **argv, strbuf *out, char **cause)
{
	double nm, s;

	if (number("disturb's NM", argv[0], &nm, cause) ||
	    number("disturb's SECONDS", argv[1], &s, cause))
		return -1;
	if (servo_model_disturb(m->sm, nm, s, cause))
		return -1;
	sb_printf(out, "a pulse of %g N*m on the load for %g s", nm, s);
	return 0;
}

static int servo_act(lab_model *m, size_t i, int argc, char **argv, strbuf *out, char **cause)
{
	switch ((enum servo_action)i) {
	case SERVO_ACT_TRACK:
		return act_track(m, argc, argv, out, cause);
	case SERVO_ACT_INJECT:
		return act_inject(m, argc, argv, out, cause);
	case SERVO_ACT_SWEEP:
		return act_sweep(m, argc, argv, out, cause);
	case SERVO_ACT_DISTURB:
		return act_disturb(m, argv, out, cause);
	case SERVO_NACTIONS:
		break;
	}
	*cause = xasprintf("the servo bench has no action %zu", i);
	return -1;
}

/* The sweep's point has been read: record it and go on to the next. */
static int sweep_step(lab_model *m, char **cause)
{
	lab_reading *r;
	char label[48], line[160], gt[40], gp[40];

	snprintf(label, sizeof label, "sweep %.4g Hz", m->last.hz);
	r = reading_new(m->sig.tick, label);
	put_params(m, r);
	put_point(m, r);
	if (m->ntaken < MAX_TAKEN)
		m->taken[m->ntaken++] = r;
	else
		reading_free(r); /* cannot happen: advance stops at each point */
	snprintf(line, sizeof line, "sweep point %d of %d at %.4g Hz: gyro/tacho %s, gyro/pump %s",
		 m->sw_k + 1, m->sw_n, m->last.hz,
		 gain_phase(gt, sizeof gt, m->last.gt_re, m->last.gt_im),
		 gain_phase(gp, sizeof gp, m->last.gp_re, m->last.gp_im));
	tell(m, line);
	if (m->sw_k + 1 < m->sw_n)
		return sweep_point(m, m->sw_k + 1, cause);
	m->sweeping = 0;
	snprintf(line, sizeof line, "sweep done: %d points recorded", m->sw_n);
	tell(m, line);
	return analyser_on(m, 0, 0, NULL, cause);
}

static int servo_advance(lab_model *m, long ticks, char **cause)
{
	long end = m->sig.tick + ticks;

	while (m->sig.tick < end) {
		long n = end - m->sig.tick;

		if (m->sweeping && m->sw_end - m->sig.tick < n)
			n = m->sw_end - m->sig.tick;
		if (n > 0 && servo_model_advance(m->sm, n, cause))
			return -1;
		if (m->sweeping && m->sig.tick == m->sw_end && sweep_step(m, cause))
			return -1;
	}
	return 0;
}

static int servo_busy(const lab_model *m)
{
	return m->sweeping;
}

static void servo_notices(lab_model *m, strbuf *out)
{
	if (m->said.len)
		sb_add(out, m->said.s);
	sb_clear(&m->said);
}

static lab_reading *servo_taken(lab_model *m)
{
	lab_reading *r;

	if (!m->ntaken)
		return NULL;
	r = m->taken[0];
	memmove(m->taken, m->taken + 1, (m->ntaken - 1) * sizeof m->taken[0]);
	m->ntaken--;
	return r;
}

/* The recorder's row k, oldest first. */
static const rec_row *rec_at(const lab_model *m, size_t k)
{
	return &m->rec[(m->rec_head + REC_N - m->rec_n + k) % REC_N];
}

static const fine_row *fine_at(const lab_model *m, size_t k)
{
	return &m->fine[(m->fine_head + FINE_N - m->fine_n + k) % FINE_N];
}

static int servo_record(lab_model *m, lab_reading *r, strbuf *out, char **cause)
{
	static const char *const cols[] = { "t_s", "command", "pump", "tacho", "gyro" };
	lab_trace *t = trace_new("recorder", 5, cols);
	double amp = 0, stall = 0, over = 0;
	unsigned long signs = 0;
	int reversals = 0, last = 0;

	(void)cause;
	put_params(m, r);
	if (!*r->label) {
		/* what was commanded and how much play: what tells two reversal
		 * records apart in the analysis's table */
		char buf[64];

		if (m->track == SERVO_TRACK_OFF)
			snprintf(buf, sizeof buf, "no command, play %g", m->p[SERVO_BACKLASH]);
		else
			snprintf(buf, sizeof buf, "%s %g, play %g",
				 m->track == SERVO_TRACK_CONST  ? "const"
				 : m->track == SERVO_TRACK_SINE ? "sine"
								: "triangle",
				 m->track_rate, m->p[SERVO_BACKLASH]);
		free(r->label);
		r->label = xstrdup(buf);
	}
	for (size_t k = 0; k < m->rec_n; k++) {
		const rec_row *q = rec_at(m, k);
		double row[5] = { (double)q->tick * LAB_DT, q->command, q->pump, q->tacho,
				  q->gyro };

		trace_push(t, row);
	}
	for (size_t k = 0; k < m->fine_n; k++)
		amp = fmax(amp, fabs(fine_at(m, k)->command));
	for (size_t k = 0; k < m->fine_n; k++) {
		const fine_row *q = fine_at(m, k);
		double cmd = q->command, w2 = q->w2;
		int sign = cmd > 0 ? 1 : cmd < 0 ? -1 : 0;

		if (sign) {
			if (last && sign != last)
				reversals++;
			last = sign;
		}
		if (amp > 0 && fabs(cmd) > 0.25 * amp) {
			if (fabs(w2) < 0.05 * amp)
				stall += LAB_DT;
			over = fmax(over, cmd > 0 ? w2 - cmd : cmd - w2);
		}
	}
	if (m->rec_n)
		signs = m->sig.torque_sign_changes - rec_at(m, 0)->signs;
	reading_num(r, "torque_sign_changes", (double)signs);
	reading_num(r, "reversals", reversals);
	reading_num(r, "stall_s", stall);
	reading_num(r, "overshoot", over);
	reading_num(r, "rec_s", (double)m->rec_n * SERVO_REC_EVERY * LAB_DT);
	reading_add_trace(r, t);
	if (m->inj_hz > 0 && m->last.valid)
		put_point(m, r);
	sb_printf(out,
		  "recorder %.1f s: %d reversals, %lu torque sign changes, stall %.2f s, "
		  "overshoot %.3f mrad/s",
		  (double)m->rec_n * SERVO_REC_EVERY * LAB_DT, reversals, signs, stall, over);
	if (m->inj_hz > 0 && m->last.valid) {
		char gp[40];

		sb_printf(out, "; analyser %.4g Hz: gyro/pump %s", m->last.hz,
			  gain_phase(gp, sizeof gp, m->last.gp_re, m->last.gp_im));
	}
	return 0;
}

/* A full scale of 1, 2 or 5 times a power of ten at or above v. */
static double full_scale(double v, double least)
{
	double d;

	if (!(v > least))
		v = least;
	d = pow(10, floor(log10(v)));
	return v <= d ? d : v <= 2 * d ? 2 * d : v <= 5 * d ? 5 * d : 10 * d;
}

static void scopes(const lab_model *m, lab_view *v)
{
	static const char *const titles[SERVO_NSCOPES] = { "command", "pump", "tacho", "gyro" };
	static const char *const units[SERVO_NSCOPES] = { "mrad/s", "mrad", "V", "V" };
	static const double least[SERVO_NSCOPES] = { 0.1, 0.1, 1e-3, 1e-3 };

	for (int c = 0; c < SERVO_NSCOPES; c++) {
		lab_scope *s = &v->scopes[c];
		double top = 0;

		for (size_t k = 0; k < m->rec_n; k++) {
			const rec_row *q = rec_at(m, k);
			double y[4] = { q->command, q->pump, q->tacho, q->gyro };

			top = fmax(top, fabs(y[c]));
		}
		top = full_scale(top, least[c]);
		s->title = titles[c];
		s->xunit = "s";
		s->yunit = units[c];
		s->xspan = SERVO_REC_S;
		s->ymin = -top;
		s->ymax = top;
		s->y_up = 1;
		s->nbins = LAB_SCOPE_BINS;
		s->head = s->nbins;
		for (size_t k = 0; k < m->rec_n; k++) {
			const rec_row *q = rec_at(m, k);
			double y[4] = { q->command, q->pump, q->tacho, q->gyro };

			lab_scope_put(s, fmod((double)q->tick * LAB_DT, SERVO_REC_S), y[c]);
		}
	}
}

/* The schematic's struct: the drive's state, and where the analyser is in
 * its settling or its window, which the status line words and the
 * schematic shows as it goes. */
static void art(const lab_model *m, lab_view *v)
{
	const servo_signals *s = &m->sig;
	double gdz = m->p[SERVO_DEADZONE] * 1e-3, left = 0, done = 0;
	int settling = m->inj_hz > 0 && s->tick <= m->an_settle;

	if (settling) {
		long all = settle_for(m->inj_hz);

		left = (double)(m->an_settle - s->tick) * LAB_DT;
		done = all > 0 ? 1 - (double)(m->an_settle - s->tick) / (double)all : 1;
	} else if (m->inj_hz > 0 && m->an_window > 0) {
		long into = (s->tick - m->an_settle) % m->an_window;

		left = (double)(m->an_window - into) * LAB_DT;
		done = (double)into / (double)m->an_window;
	}
	lab_art_put(
	    v, &(servo_art){
		   .play = m->p[SERVO_BACKLASH],
		   .mesh = 1e3 * (s->theta1 - s->theta2),
		   .contact = s->contact,
		   .stuck = s->slip == SERVO_STUCK,
		   .load_angle = s->theta2,
		   .motor_angle = m->p[SERVO_I] * s->theta1,
		   .motor_hz = m->p[SERVO_I] * s->omega1 / (2 * M_PI),
		   .drive_hz = m->inj_hz > 0 ? m->inj_hz
			       : m->track == SERVO_TRACK_TRIANGLE || m->track == SERVO_TRACK_SINE
				   ? m->track_hz
				   : 0,
		   .pump = 1e3 * s->pump,
		   .pump_dead = m->p[SERVO_DRIVE] == SERVO_DRIVE_HYDRAULIC && fabs(s->pump) < gdz,
		   .sweeping = m->sweeping,
		   .an_hz = m->inj_hz,
		   .sweep_k = m->sweeping ? m->sw_k + 1 : 0,
		   .sweep_n = m->sweeping ? m->sw_n : 0,
		   .settling = settling,
		   .an_left_s = left,
		   .an_done = done,
		   .last_valid = m->shown.valid,
		   .last_hz = m->shown.hz,
		   .last_db = db_of(m->shown.gp_re, m->shown.gp_im),
		   .last_deg = deg_of(m->shown.gp_re, m->shown.gp_im),
	       });
}

static void servo_view(const lab_model *m, lab_view *v)
{
	const servo_signals *s = &m->sig;
	char hz[32] = "";

	v->readouts[SERVO_RO_COMMAND] = 1e3 * s->command;
	v->readouts[SERVO_RO_LOAD] = 1e3 * s->gyro / m->p[SERVO_KGYRO];
	v->readouts[SERVO_RO_PUMP] = 1e3 * s->pump;
	v->readouts[SERVO_RO_TACHO] = s->tacho;
	v->readouts[SERVO_RO_GYRO] = s->gyro;
	v->readouts[SERVO_RO_SIGNS] = (double)s->torque_sign_changes;
	if (m->inj_hz > 0 && m->last.valid) {
		v->readouts[SERVO_RO_AN_HZ] = m->last.hz;
		v->readouts[SERVO_RO_AN_DB] = db_of(m->last.gp_re, m->last.gp_im);
		v->readouts[SERVO_RO_AN_DEG] = deg_of(m->last.gp_re, m->last.gp_im);
	}
	scopes(m, v);
	art(m, v);
	if (m->sweeping)
		snprintf(v->status, sizeof v->status, "sweep point %d of %d at %.4g Hz: %s",
			 m->sw_k + 1, m->sw_n, m->inj_hz,
			 s->tick <= m->an_settle ? "settling" : "measuring");
	else if (m->inj_hz > 0)
		snprintf(v->status, sizeof v->status, "analyser at %.4g Hz: %s", m->inj_hz,
			 m->last.valid ? "reading" : "settling");
	else if (m->track == SERVO_TRACK_OFF)
		snprintf(v->status, sizeof v->status, "no rate command; loop %s",
			 m->p[SERVO_LOOP] == SERVO_LOOP_OPEN ? "open" : "closed");
	else {
		if (m->track != SERVO_TRACK_CONST)
			snprintf(hz, sizeof hz, " at %g Hz", m->track_hz);
		snprintf(v->status, sizeof v->status, "tracking: %s %g mrad/s%s; loop %s",
			 m->track == SERVO_TRACK_CONST  ? "constant"
			 : m->track == SERVO_TRACK_SINE ? "a sine of"
							: "a triangle of",
			 m->track_rate, hz,
			 m->p[SERVO_LOOP] == SERVO_LOOP_OPEN ? "open" : "closed");
	}
}

static double servo_energy(const lab_model *m)
{
	return servo_model_energy(m->sm);
}

const lab_ops lab_servo = {
	.id = "servo",
	.title = "Geared servomechanism: backlash, gear elasticity, friction",
	.ready = 1,
	.sheet = servo_sheet,
	.params = servo_params,
	.nparams = LAB_COUNT(servo_params, LAB_MAX_PARAMS),
	.actions = servo_actions,
	.nactions = SERVO_NACTIONS,
	.readouts = servo_readouts,
	.nreadouts = LAB_COUNT(servo_readouts, LAB_MAX_READOUTS),
	.nscopes = LAB_FIT(SERVO_NSCOPES, LAB_MAX_SCOPES),
	.create = servo_create,
	.destroy = servo_destroy,
	.set = servo_set,
	.act = servo_act,
	.advance = servo_advance,
	.get = servo_get,
	.busy = servo_busy,
	.notices = servo_notices,
	.taken = servo_taken,
	.record = servo_record,
	.view = servo_view,
	.energy = servo_energy,
	.analyze = servo_analyze,
};
