/*
 * labs/modal_lab.c - the modal bench: the structure of labs/modal_model.c as a
 * modal test rig. Three shakers with force gauges and three accelerometers
 * (the instruments: labs/modal_bench.c); the low-level tests and force
 * appropriation (labs/modal_lowlevel.c); resonant-decay bursts and the
 * NL-RDM fit (labs/modal_decay.c); validation (labs/modal_validate.c); the
 * shakers by hand (here). What record keeps is the last test's result.
 *
 * A test takes simulated time and the bench is busy until it ends: each
 * of its boundaries (a test's end, a burst's stop, a decay's check) lies
 * on an absolute tick, and advance stops there whatever it was asked for,
 * so how the engine chops time does not change what is read.
 */
#include "modal_bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/noise.h"

static const lab_action modal_actions[MODAL_NACTIONS] = {
	[MODAL_ACT_RANDOM] = { "random", "LEVEL SECONDS", 2, 2,
			       "the low-level test: random force of LEVEL N rms on every shaker "
			       "for SECONDS; gives the FRF matrix, the MMIF and the modes" },
	[MODAL_ACT_STEPPED] = { "stepped", "FROM_HZ TO_HZ POINTS LEVEL", 4, 4,
				"the low-level test by stepped sine: POINTS frequencies from "
				"FROM_HZ to TO_HZ, each shaker in turn at LEVEL N rms" },
	[MODAL_ACT_APPROPRIATE] = { "appropriate", "MODE", 1, 1,
				    "the force pattern that excites MODE alone, from the MMIF of "
				    "the low-level test" },
	[MODAL_ACT_BURST] = { "burst", "MODE SECONDS", 2, 2,
			      "appropriated sine at MODE's frequency, level N rms, for "
			      "SECONDS; then the shakers stop and the decay is recorded" },
	[MODAL_ACT_SHAKE] = { "shake", "SHAKER HZ AMPLITUDE | off", 1, 3,
			      "drive one shaker by hand: a sine of AMPLITUDE N at HZ; off "
			      "stops them all" },
	[MODAL_ACT_VALIDATE] = { "validate", "SECONDS", 1, 1,
				 "a new random excitation at level for SECONDS: the identified "
				 "model against the structure" },
	/* at once, even while a test runs: it is there to end one */
	[MODAL_ACT_STOP] = { "stop", "", 0, 0,
			     "end the test under way now: a random test is analysed on the "
			     "records it has, a decay fitted as far as it went",
			     1 },
};

static const lab_readout modal_readouts[MODAL_NREADOUTS] = {
	[MODAL_RO_F1] = { "F1", "N", "%+.3f", "force gauge on mass 1" },
	[MODAL_RO_F2] = { "F2", "N", "%+.3f", "force gauge on mass 2" },
	[MODAL_RO_F3] = { "F3", "N", "%+.3f", "force gauge on mass 3" },
	[MODAL_RO_A1] = { "a1", "m/s^2", "%+.3f", "accelerometer on mass 1" },
	[MODAL_RO_A2] = { "a2", "m/s^2", "%+.3f", "accelerometer on mass 2" },
	[MODAL_RO_A3] = { "a3", "m/s^2", "%+.3f", "accelerometer on mass 3" },
	[MODAL_RO_AVG] = { "averages", "", "%.0f", "the low-level test's averages done",
			   LAB_FACE_DIGITS, 99, "averages" },
	[MODAL_RO_COH] = { "coherence", "", "%.3f",
			   "the last low-level test's least mean coherence over the modes" },
	[MODAL_RO_LEFT] = { "left", "s", "%.1f", "simulated time the test under way has left" },
};

static void on_tick(void *ctx, const modal_signals *s)
{
	lab_model *m = ctx;

	m->sig = *s;
	modal_sensors_tick(m, s);
	if (s->tick % MODAL_VIEW_EVERY == 0) {
		for (int c = 0; c < MODAL_MAXDOF; c++) {
			m->view_x[m->view_head * MODAL_MAXDOF + c] = c < s->n ? (float)s->x[c] : 0;
			m->view_f[m->view_head * MODAL_MAXDOF + c] = c < s->n ? (float)s->f[c] : 0;
		}
		m->view_head = (m->view_head + 1) % MODAL_VIEW_N;
		if (m->view_n < MODAL_VIEW_N)
			m->view_n++;
	}
}

static void modal_destroy(lab_model *m);

static lab_model *modal_create(const double *params, unsigned long seed)
{
	lab_model *m = xcalloc(1, sizeof *m);

	sb_init(&m->said);
	memcpy(m->p, params, sizeof m->p);
	m->seed = seed;
	m->view_x = xcalloc(MODAL_VIEW_N * MODAL_MAXDOF, sizeof *m->view_x);
	m->view_f = xcalloc(MODAL_VIEW_N * MODAL_MAXDOF, sizeof *m->view_f);
	/* a stream each, so that adding a source of randomness shifts no
	 * other's numbers */
	m->rng_force = noise_new(seed, 1);
	m->sens.rng_noise = noise_new(seed, 2);
	m->mm = modal_model_new(params);
	if (!m->mm) {
		modal_destroy(m);
		return NULL;
	}
	m->p[MODAL_FS] = LAB_TICKS_PER_S / (double)modal_every(m);
	modal_model_signals(m->mm, &m->sig);
	modal_model_on_tick(m->mm, on_tick, m);
	return m;
}

static void modal_destroy(lab_model *m)
{
	if (!m)
		return;
	modal_model_free(m->mm);
	modal_acq_free(&m->acq);
	modal_found_free(&m->found);
	modal_lowlevel_free(m);
	for (int r = 0; r < MODAL_MAXDOF; r++)
		modal_acq_free(&m->decay[r].rec);
	if (m->val.overlay)
		trace_free(m->val.overlay);
	noise_free(m->rng_force);
	noise_free(m->sens.rng_noise);
	aa_free(&m->sens.aa);
	free(m->view_x);
	free(m->view_f);
	sb_free(&m->said);
	free(m);
}

static const char *task_name(enum modal_task t)
{
	switch (t) {
	case MODAL_TASK_RANDOM:
		return "a random test";
	case MODAL_TASK_STEPPED:
		return "a stepped-sine test";
	case MODAL_TASK_BURST:
		return "a burst and its decay";
	case MODAL_TASK_VALIDATE:
		return "a validation";
	case MODAL_TASK_NONE:
		break;
	}
	return "nothing";
}

/* Parameters that change the linear structure: what the low-level test
 * found no longer describes it. */
static int changes_modes(size_t i)
{
	return i != MODAL_KNL && i != MODAL_MODES && i != MODAL_RIGID && i != MODAL_FS &&
	       i != MODAL_LEVEL && i != MODAL_SENSOR && i != MODAL_NOISE && i != MODAL_IDEAL &&
	       i != MODAL_CUBIC;
}

/* Forgets what the tests found: the structure they were made on is gone. */
static void forget(lab_model *m)
{
	modal_found_free(&m->found);
	for (int r = 0; r < MODAL_MAXDOF; r++) {
		modal_acq_free(&m->decay[r].rec);
		memset(&m->decay[r], 0, sizeof m->decay[r]);
		memset(&m->fitted[r], 0, sizeof m->fitted[r]);
		m->approp_ok[r] = 0;
	}
	if (m->val.overlay)
		trace_free(m->val.overlay);
	memset(&m->val, 0, sizeof m->val);
	m->last = MODAL_LAST_NONE;
}

static int modal_set(lab_model *m, size_t i, double v, char **cause)
{
	int had = m->found.valid;

	if (m->task != MODAL_TASK_NONE) {
		*cause = xasprintf("%s is under way (%.0f s left): wait for it to end",
				   task_name(m->task),
				   (double)(m->task_end - m->sig.tick) / LAB_TICKS_PER_S);
		return -1;
	}
	if (i == MODAL_FS) {
		/* a sample every whole number of ticks: the model's own signal at
		 * each, none interpolated */
		double k = fmax(1, round(LAB_TICKS_PER_S / v));

		if (LAB_TICKS_PER_S / k != v)
			modal_tell(m, "fs %g Hz is taken as %g Hz, a sample every %g ms", v,
				   LAB_TICKS_PER_S / k, k);
		v = LAB_TICKS_PER_S / k;
	}
	if (modal_model_set(m->mm, i, v, cause))
		return -1;
	for (size_t k = 0; k < MODAL_NPARAMS; k++)
		m->p[k] = modal_model_get(m->mm, k);
	if (changes_modes(i) && had) {
		forget(m);
		modal_tell(m, "the structure changed: run a new low-level test (random or "
			      "stepped)");
	}
	if (i == MODAL_MODES || i == MODAL_RIGID || i == MODAL_CASE)
		modal_refit(m);
	return 0;
}

static double modal_get(const lab_model *m, size_t i)
{
	return i == MODAL_FS ? m->p[MODAL_FS] : modal_model_get(m->mm, i);
}

static int act_shake(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double s, hz, amp;
	int n = modal_ndof(m);

	if (argc == 1 && strcmp(argv[0], "off") == 0) {
		if (modal_shakers_off(m, cause))
			return -1;
		sb_add(out, "shakers off");
		return 0;
	}
	if (argc != 3) {
		*cause = xstrdup("shake takes SHAKER HZ AMPLITUDE, or off");
		return -1;
	}
	if (modal_number("shake's SHAKER", argv[0], &s, cause) ||
	    modal_number("shake's HZ", argv[1], &hz, cause) ||
	    modal_number("shake's AMPLITUDE", argv[2], &amp, cause))
		return -1;
	if (s != floor(s) || s < 1 || s > n) {
		*cause = xasprintf("shake: the shakers are 1 to %d, not %s", n, argv[0]);
		return -1;
	}
	if (hz < 0 || hz > m->p[MODAL_FS] / 2 || amp < 0 || amp > 100) {
		*cause = xasprintf("shake: 0 to %g Hz (half of fs) and 0 to 100 N, not %s Hz, %s N",
				   m->p[MODAL_FS] / 2, argv[1], argv[2]);
		return -1;
	}
	{
		double gain, lead;

		modal_shaker_gain(m, hz, &gain, &lead);
		if (modal_model_sine(m->mm, (int)s - 1, hz, amp * gain, lead, cause))
			return -1;
	}
	m->hand_hz[(int)s - 1] = hz;
	m->hand_amp[(int)s - 1] = amp;
	if (hz == 0 || amp == 0)
		sb_printf(out, "shaker %g off", s);
	else
		sb_printf(out, "shaker %g: %g N at %g Hz", s, amp, hz);
	return 0;
}

static int modal_stop(lab_model *m, strbuf *out);

static int modal_act(lab_model *m, size_t i, int argc, char **argv, strbuf *out, char **cause)
{
	/* the one action for while a test runs */
	if (i == MODAL_ACT_STOP)
		return modal_stop(m, out);
	if (m->task != MODAL_TASK_NONE) {
		*cause = xasprintf("%s is under way (%.0f s left): wait for it to end",
				   task_name(m->task),
				   (double)(m->task_end - m->sig.tick) / LAB_TICKS_PER_S);
		return -1;
	}
	switch ((enum modal_action)i) {
	case MODAL_ACT_RANDOM:
		return modal_act_random(m, argc, argv, out, cause);
	case MODAL_ACT_STEPPED:
		return modal_act_stepped(m, argc, argv, out, cause);
	case MODAL_ACT_APPROPRIATE:
		return modal_act_appropriate(m, argc, argv, out, cause);
	case MODAL_ACT_BURST:
		return modal_act_burst(m, argc, argv, out, cause);
	case MODAL_ACT_SHAKE:
		return act_shake(m, argc, argv, out, cause);
	case MODAL_ACT_VALIDATE:
		return modal_act_validate(m, argc, argv, out, cause);
	case MODAL_ACT_STOP:
	case MODAL_NACTIONS:
		break;
	}
	*cause = xasprintf("the modal bench has no action %zu", i);
	return -1;
}

/* The task's boundary: its next phase, or its end. */
static int task_step(lab_model *m, char **cause)
{
	switch (m->task) {
	case MODAL_TASK_RANDOM:
		return modal_lowlevel_step(m, cause);
	case MODAL_TASK_STEPPED:
		return modal_stepped_step(m);
	case MODAL_TASK_BURST:
		return modal_burst_step(m, cause);
	case MODAL_TASK_VALIDATE:
		return modal_validate_step(m, cause);
	case MODAL_TASK_NONE:
		break;
	}
	return 0;
}

static int modal_advance(lab_model *m, long ticks, char **cause)
{
	long end = m->sig.tick + ticks;

	while (m->sig.tick < end) {
		long n = end - m->sig.tick;

		if (m->task != MODAL_TASK_NONE && m->task_end - m->sig.tick < n)
			n = m->task_end - m->sig.tick;
		if (n > 0 && modal_model_advance(m->mm, n, cause))
			return -1;
		while (m->task != MODAL_TASK_NONE && m->sig.tick >= m->task_end)
			if (task_step(m, cause))
				return -1;
	}
	return 0;
}

static int modal_busy(const lab_model *m)
{
	return m->task != MODAL_TASK_NONE;
}

/* stop: a random test is analysed on the records it has, a burst's decay
 * fitted as far as it went; a stepped test, a burst still driving and a
 * validation keep nothing (their results need the whole of them). */
static int modal_stop(lab_model *m, strbuf *out)
{
	const char *what = NULL;

	switch (m->task) {
	case MODAL_TASK_NONE:
		sb_add(out, "nothing under way to stop");
		return 0;
	case MODAL_TASK_RANDOM:
		return modal_lowlevel_stop(m, out);
	case MODAL_TASK_BURST:
		if (modal_burst_stop(m, out) == 0)
			return 0;
		what = "the burst, still driving, is dropped: there is no decay to fit";
		break;
	case MODAL_TASK_STEPPED:
		modal_lowlevel_free(m);
		what = "the stepped-sine test is dropped: its modes need every line";
		break;
	case MODAL_TASK_VALIDATE:
		what = "the validation is dropped: it compares the whole record";
		break;
	}
	m->acq.on = 0;
	modal_shakers_off(m, &(char *){ NULL });
	m->task = MODAL_TASK_NONE;
	m->phase = 0;
	sb_printf(out, "stopped: %s", what);
	return 0;
}

static void modal_notices(lab_model *m, strbuf *out)
{
	if (m->said.len)
		sb_add(out, m->said.s);
	sb_clear(&m->said);
}

static int modal_record(lab_model *m, lab_reading *r, strbuf *out, char **cause)
{
	static const char *const kinds[] = { "state", "lowlevel", "burst", "validate" };
	const char *label = kinds[m->last];
	char buf[32];

	(void)cause;
	modal_put_params(m, r);
	reading_text(r, "kind", kinds[m->last]);
	if (m->last == MODAL_LAST_BURST) {
		snprintf(buf, sizeof buf, "burst %d", m->task_mode + 1);
		label = buf;
	}
	if (!*r->label) {
		free(r->label);
		r->label = xstrdup(label);
	}
	switch (m->last) {
	case MODAL_LAST_LOWLEVEL:
		modal_lowlevel_record(m, r, out);
		break;
	case MODAL_LAST_BURST:
		modal_burst_record(m, r, out);
		break;
	case MODAL_LAST_VALIDATE:
		modal_validate_record(m, r, out);
		break;
	case MODAL_LAST_NONE:
		sb_add(out, "no test yet: the parameters only (random or stepped is the first "
			    "test)");
		break;
	}
	return 0;
}

/* Called once, at rest before anything happens: the rig's factors, which
 * the structure keeps through every set (labs/modal_model.c). Factors
 * within modal_vary's spreads always give a structure. */
static void modal_rig(lab_model *m, const double *factor)
{
	char *cause = NULL;

	if (modal_model_rig(m->mm, factor, &cause))
		modal_tell(m, "the rig's factors were refused: %s", cause);
	free(cause);
}

static double modal_energy(const lab_model *m)
{
	return modal_model_energy(m->mm);
}

const lab_ops lab_modal = {
	.id = "modal",
	.title = "Nonlinear modal identification (NL-RDM) of a 3-DOF cubic structure",
	.ready = 1,
	.sheet = modal_sheet,
	.params = modal_params,
	.nparams = LAB_COUNT(modal_params, LAB_MAX_PARAMS),
	.actions = modal_actions,
	.nactions = MODAL_NACTIONS,
	.readouts = modal_readouts,
	.nreadouts = LAB_COUNT(modal_readouts, LAB_MAX_READOUTS),
	.nscopes = LAB_FIT(MODAL_NSCOPES, LAB_MAX_SCOPES),
	.create = modal_create,
	.destroy = modal_destroy,
	.set = modal_set,
	.act = modal_act,
	.advance = modal_advance,
	.get = modal_get,
	.busy = modal_busy,
	.notices = modal_notices,
	.record = modal_record,
	.view = modal_view,
	.energy = modal_energy,
	.analyze = modal_analyze,
	.vary = modal_vary,
	.nvary = LAB_COUNT(modal_vary, LAB_MAX_VARY),
	.rig = modal_rig,
	.answers = modal_answers,
	.nanswers = LAB_COUNT(modal_answers, LAB_MAX_ANSWERS),
};
