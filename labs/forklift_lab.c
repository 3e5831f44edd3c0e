/*
 * labs/forklift_lab.c - the forklift bench: a fork-lift truck knocked on its
 * raised mast (labs/forklift_knock.c), the model run against the gauge's
 * record and its six values identified (labs/forklift_identify.c), the
 * screen's view (labs/forklift_view.c). Here: the lab_ops, the dispatch,
 * the bench's time and what record keeps.
 *
 * A knock's playback and a fit take the bench's time and the bench is
 * busy until they end; each of their boundaries lies on an absolute tick
 * (task_next) and advance stops there whatever it was asked for, so how
 * the engine chops time changes nothing.
 */
#include "forklift_bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const lab_action forklift_actions[FORKLIFT_NACTIONS] = {
	[FORKLIFT_ACT_BUMP] = { "bump", "TIP_SPEED", 1, 1,
				"knock the mast: its tip moves off at TIP_SPEED m/s, and the "
				"strain gauge records 5 s of sigma(h4, t) at 500 Hz" },
	[FORKLIFT_ACT_SIMULATE] = { "simulate", "", 0, 0,
				    "the model with the parameters now over the record: its "
				    "stress overlaid, and S with its best q" },
	/* at once, even while a fit runs: `fit stop` is there to end one */
	[FORKLIFT_ACT_FIT] = { "fit", "[STARTS] | stop", 0, 1,
			       "minimise S over the six from the parameters now and STARTS "
			       "further random starts (0 to 100); fit stop keeps the best so far",
			       1 },
	[FORKLIFT_ACT_SENSITIVITY] = { "sensitivity", "", 0, 0,
				       "S with each of the six changed by -20 % and +20 %, the "
				       "others held" },
	[FORKLIFT_ACT_TRUCK] = { "truck", "K1 K2 K3 C1 C2 C3", 6, 6,
				 "put another truck on the bench, with these hidden spring (N/m) "
				 "and damper (N*s/m) values" },
};

static const lab_readout forklift_readouts[FORKLIFT_NREADOUTS] = {
	[FORKLIFT_RO_GAUGE] = { "gauge", "MPa", "%+.2f", "the strain gauge at h4 (the record)" },
	[FORKLIFT_RO_TIP] = { "tip", "mm", "%+.2f",
			      "the mast tip's horizontal displacement (the truck's motion)" },
	[FORKLIFT_RO_S] = { "S", "MPa^2*s", "%.4g", "the last simulation's or fit's S" },
	[FORKLIFT_RO_Q] = { "q", "", "%.4f", "its gauge scale q" },
	[FORKLIFT_RO_ITER] = { "iterations", "", "%.0f", "the fit's iterations, all starts" },
};

static void forklift_destroy(lab_model *m);

static lab_model *forklift_create(const double *params, unsigned long seed)
{
	lab_model *m = xcalloc(1, sizeof *m);
	const double *h = forklift_truck_default;

	sb_init(&m->said);
	memcpy(m->p, params, sizeof m->p);
	m->seed = seed;
	m->hidden = (fkt_hidden){ h[0], h[1], h[2], h[3], h[4], h[5] };
	m->last = -1;
	return m;
}

/* A class's rig: the bench's hidden truck as this student's is. Called
 * once, before anything; `truck` replaces it with the values typed. */
static void forklift_rig(lab_model *m, const double *factor)
{
	const double *h = forklift_truck_default;

	m->hidden = (fkt_hidden){ h[0] * factor[0], h[1] * factor[1], h[2] * factor[2],
				  h[3] * factor[3], h[4] * factor[4], h[5] * factor[5] };
}

static void forklift_destroy(lab_model *m)
{
	if (!m)
		return;
	forklift_identify_free(m);
	free(m->frames);
	sb_free(&m->said);
	free(m);
}

static int forklift_set(lab_model *m, size_t i, double v, char **cause)
{
	if (m->task != FORKLIFT_TASK_NONE) {
		*cause = forklift_busy_cause(m);
		return -1;
	}
	if (i == FORKLIFT_ELEMENTS && v != floor(v)) {
		*cause = xasprintf("elements takes a whole number of beam elements, 2 to 200, "
				   "not %g",
				   v);
		return -1;
	}
	m->p[i] = v;
	return 0;
}

static double forklift_get(const lab_model *m, size_t i)
{
	double best[FKF_NP];

	/* while a fit runs, the six read as its best so far: they move */
	if (i <= FORKLIFT_C3 && forklift_fit_best(m, best)) /* FORKLIFT_K1 is 0 */
		return best[i - FORKLIFT_K1];
	return m->p[i];
}

static int forklift_act(lab_model *m, size_t i, int argc, char **argv, strbuf *out, char **cause)
{
	int rc;

	/* fit sees to itself: `fit stop` is for while one runs */
	if (i == FORKLIFT_ACT_FIT)
		return forklift_act_fit(m, argc, argv, out, cause);
	if (m->task != FORKLIFT_TASK_NONE) {
		*cause = forklift_busy_cause(m);
		return -1;
	}
	switch ((enum forklift_action)i) {
	case FORKLIFT_ACT_BUMP:
		rc = forklift_act_bump(m, argc, argv, out, cause);
		break;
	case FORKLIFT_ACT_SIMULATE:
		rc = forklift_act_simulate(m, argc, argv, out, cause);
		break;
	case FORKLIFT_ACT_SENSITIVITY:
		rc = forklift_act_sensitivity(m, argc, argv, out, cause);
		break;
	case FORKLIFT_ACT_TRUCK:
		return forklift_act_truck(m, argc, argv, out, cause);
	case FORKLIFT_ACT_FIT:
	case FORKLIFT_NACTIONS:
	default:
		*cause = xasprintf("the forklift bench has no action %zu", i);
		return -1;
	}
	if (rc == 0)
		m->last = (int)i;
	return rc;
}

static int forklift_advance(lab_model *m, long ticks, char **cause)
{
	long end = m->tick + ticks;

	while (m->tick < end) {
		long to = end;

		if (m->task != FORKLIFT_TASK_NONE && m->task_next < to)
			to = m->task_next;
		m->tick = to;
		while (m->task != FORKLIFT_TASK_NONE && m->tick >= m->task_next) {
			if (m->task == FORKLIFT_TASK_BUMP)
				forklift_bump_end(m);
			else if (forklift_fit_step(m, cause))
				return -1;
		}
	}
	return 0;
}

static int forklift_busy(const lab_model *m)
{
	return m->task != FORKLIFT_TASK_NONE;
}

static void forklift_notices(lab_model *m, strbuf *out)
{
	if (m->said.len)
		sb_add(out, m->said.s);
	sb_clear(&m->said);
}

static int forklift_record(lab_model *m, lab_reading *r, strbuf *out, char **cause)
{
	static const char *const labels[FORKLIFT_NACTIONS] = {
		[FORKLIFT_ACT_BUMP] = "record",
		[FORKLIFT_ACT_SIMULATE] = "simulation",
		[FORKLIFT_ACT_FIT] = "fit",
		[FORKLIFT_ACT_SENSITIVITY] = "sensitivity",
	};
	const int nos[FORKLIFT_NACTIONS] = { m->bumps, m->sims, m->fits, m->sens, 0 };

	(void)cause;
	forklift_put_params(m, r);
	reading_num(r, "truck_no", m->trucks);
	if (m->trucks) {
		/* the values the session put in with `truck`: the analysis
		 * compares the fit with them; the screen never shows them */
		const double h[FKF_NP] = { m->hidden.k1, m->hidden.k2, m->hidden.k3,
					   m->hidden.c1, m->hidden.c2, m->hidden.c3 };
		char name[24];

		for (int j = 0; j < FKF_NP; j++) {
			snprintf(name, sizeof name, "truck_%s", forklift_six[j]);
			reading_num(r, name, h[j]);
		}
	}
	if (m->nrec) {
		const char *cols3[] = { "t_s", "record_mpa", "model_mpa" };
		int with_model = m->nsim == m->nrec && m->sim_bump == m->bumps;
		lab_trace *t = trace_new("gauge", with_model ? 3 : 2, cols3);

		reading_num(r, "record_no", m->bumps);
		reading_num(r, "tip_speed", m->tip_speed);
		reading_num(r, "peak_mpa", m->peak);
		reading_num(r, "record_ideal", m->rec_ideal);
		reading_num(r, "record_noise", m->rec_noise);
		reading_num(r, "rate_hz", FORKLIFT_RATE);
		for (size_t k = 0; k < m->nrec; k++)
			trace_push(t, (const double[]){ (double)k / FORKLIFT_RATE, m->rec[k],
							with_model ? m->sim[k] : 0 });
		reading_add_trace(r, t);
	}
	forklift_identify_record(m, r);
	if (!*r->label) {
		free(r->label);
		r->label = m->last >= 0 && labels[m->last]
			       ? xasprintf("%s %d", labels[m->last], nos[m->last])
			       : xstrdup("state");
	}
	/* what the reading holds, in a line */
	if (!m->nrec) {
		sb_add(out, "no record yet: the parameters only (bump 0.8 knocks the mast)");
		return 0;
	}
	sb_printf(out, "record %d (%g m/s, peak %.2f MPa)", m->bumps, m->tip_speed, m->peak);
	if (m->nsim && m->sim_bump == m->bumps)
		sb_printf(out, "; the %s model: S %.5g, q %.4f", m->sim_model ? "fe" : "rigid",
			  m->S, m->q);
	if (m->fits)
		sb_printf(out, "; fit %d: S %.5g -> %.5g", m->fits, m->res.S_start, m->res.S);
	if (m->sens)
		sb_printf(out, "; sensitivity %d", m->sens);
	return 0;
}

static double forklift_energy(const lab_model *m)
{
	const forklift_frame *f = forklift_frame_now(m);

	return f ? f->energy : 0;
}

const lab_ops lab_forklift = {
	.id = "forklift",
	.title = "Fork-lift mast: rigid bodies, elastic beam, parameter identification",
	.ready = 1,
	.sheet = forklift_sheet,
	.params = forklift_params,
	.nparams = LAB_COUNT(forklift_params, LAB_MAX_PARAMS),
	.actions = forklift_actions,
	.nactions = FORKLIFT_NACTIONS,
	.readouts = forklift_readouts,
	.nreadouts = LAB_COUNT(forklift_readouts, LAB_MAX_READOUTS),
	.nscopes = LAB_FIT(FORKLIFT_NSCOPES, LAB_MAX_SCOPES),
	.create = forklift_create,
	.destroy = forklift_destroy,
	.set = forklift_set,
	.act = forklift_act,
	.advance = forklift_advance,
	.get = forklift_get,
	.busy = forklift_busy,
	.notices = forklift_notices,
	.record = forklift_record,
	.view = forklift_view,
	.energy = forklift_energy,
	.analyze = forklift_analyze,
	.vary = forklift_vary,
	.nvary = LAB_COUNT(forklift_vary, LAB_MAX_VARY),
	.answers = forklift_answers,
	.nanswers = LAB_COUNT(forklift_answers, LAB_MAX_ANSWERS),
	.rig = forklift_rig,
};
