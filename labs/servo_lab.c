/*
 * labs/servo_lab.c - the servo bench: the model of labs/servo_model.c as an
 * apparatus. A rate command (track), the analyser's sine (inject) and its
 * stepped sweep (labs/servo_analyser.c), a torque pulse on the load
 * (disturb); a four-channel recorder with pens, the torque sign-change
 * counter, and what record keeps. The screen's view is labs/servo_view.c;
 * the state all three share is labs/servo_bench.h.
 *
 * Every boundary (a sweep point's end, a pulse's end) lies on an absolute
 * tick, and advance stops there whatever it was asked for: how the engine
 * chops time does not change what is read.
 */
#include "servo_bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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
	servo_analyser_tick(m, s);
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
	if (argc >= 2 && servo_number("track's RATE", argv[1], &rate, cause))
		return -1;
	if (argc >= 3 && servo_number("track's HZ", argv[2], &hz, cause))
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

static int act_disturb(lab_model *m, char **argv, strbuf *out, char **cause)
{
	double nm, s;

	if (servo_number("disturb's NM", argv[0], &nm, cause) ||
	    servo_number("disturb's SECONDS", argv[1], &s, cause))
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
		return servo_act_inject(m, argc, argv, out, cause);
	case SERVO_ACT_SWEEP:
		return servo_act_sweep(m, argc, argv, out, cause);
	case SERVO_ACT_DISTURB:
		return act_disturb(m, argv, out, cause);
	case SERVO_NACTIONS:
		break;
	}
	*cause = xasprintf("the servo bench has no action %zu", i);
	return -1;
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
		if (m->sweeping && m->sig.tick == m->sw_end && servo_sweep_step(m, cause))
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
	servo_put_params(m, r);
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
		const rec_row *q = servo_rec_at(m, k);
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
		signs = m->sig.torque_sign_changes - servo_rec_at(m, 0)->signs;
	reading_num(r, "torque_sign_changes", (double)signs);
	reading_num(r, "reversals", reversals);
	reading_num(r, "stall_s", stall);
	reading_num(r, "overshoot", over);
	reading_num(r, "rec_s", (double)m->rec_n * SERVO_REC_EVERY * LAB_DT);
	reading_add_trace(r, t);
	if (m->inj_hz > 0 && m->last.valid)
		servo_put_point(m, r);
	sb_printf(out,
		  "recorder %.1f s: %d reversals, %lu torque sign changes, stall %.2f s, "
		  "overshoot %.3f mrad/s",
		  (double)m->rec_n * SERVO_REC_EVERY * LAB_DT, reversals, signs, stall, over);
	if (m->inj_hz > 0 && m->last.valid) {
		char gp[40];

		sb_printf(out, "; analyser %.4g Hz: gyro/pump %s", m->last.hz,
			  servo_gain_phase(gp, sizeof gp, m->last.gp_re, m->last.gp_im));
	}
	return 0;
}

static void servo_rig(lab_model *m, const double *factor)
{
	servo_model_rig(m->sm, factor);
	servo_model_signals(m->sm, &m->sig);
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
	.vary = servo_vary,
	.nvary = LAB_COUNT(servo_vary, LAB_MAX_VARY),
	.rig = servo_rig,
	.answers = servo_answers,
	.nanswers = LAB_COUNT(servo_answers, LAB_MAX_ANSWERS),
};
