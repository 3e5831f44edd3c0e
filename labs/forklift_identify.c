/*
 * labs/forklift_identify.c - the forklift bench's identification: the
 * model against the record (simulate), the fit of its six values
 * (labs/forklift_fit.h) as a task of slices, and the sensitivity of S;
 * and what record keeps of each.
 *
 * The fit takes the bench's time: one slice (a start's set-up or one
 * Levenberg-Marquardt iteration) every FORKLIFT_STEP_TICKS, so that the
 * screen shows S fall between slices, `fit stop` lands between two of
 * them, and a replay stops the same fit at the same slice. While it runs
 * the six parameters read as its best so far; when it ends (or is
 * stopped) the best is set, and the model is run there for the overlay.
 */
#include "forklift_bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const model_names[] = { "rigid", "fe" };

static int need_record(const lab_model *m, const char *what, char **cause)
{
	if (m->nrec)
		return 0;
	*cause = xasprintf("%s needs a record: knock the mast first (bump 0.8)", what);
	return -1;
}

/* The problem of the record and the model the parameters describe. */
static void problem(const lab_model *m, fkf_problem *pb)
{
	memset(pb, 0, sizeof *pb);
	pb->record = m->rec;
	pb->n = m->nrec;
	pb->rate = FORKLIFT_RATE;
	pb->tip_speed = m->tip_speed;
	pb->elastic = forklift_elastic(m);
	forklift_truck_of(m, NULL, &pb->truck);
}

/* The model in a word or two: a line on the screen of a bench with many
 * parameters has one row, and a longer one opens the history. */
static const char *model_words(const lab_model *m, char *buf, size_t len)
{
	if (forklift_elastic(m))
		snprintf(buf, len, "fe, %d elements", (int)m->p[FORKLIFT_ELEMENTS]);
	else
		snprintf(buf, len, "rigid");
	return buf;
}

/* The model at the parameters now, against the record: sim, S, q. */
static int run_model(lab_model *m, const char **why)
{
	fkf_problem pb;

	problem(m, &pb);
	if (fkf_response(&pb, m->p + FORKLIFT_K1, m->sim, &m->S, &m->q, why))
		return -1;
	m->nsim = m->nrec;
	m->sims++;
	m->sim_bump = m->bumps;
	m->sim_model = (int)m->p[FORKLIFT_MODEL];
	m->sim_elements = (int)m->p[FORKLIFT_ELEMENTS];
	return 0;
}

int forklift_act_simulate(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	const char *why = NULL;
	char buf[64];

	(void)argc;
	(void)argv;
	if (need_record(m, "simulate", cause))
		return -1;
	if (run_model(m, &why)) {
		*cause = xasprintf("the model was not run: %s", why ? why : "it refused the truck");
		return -1;
	}
	sb_printf(out, "simulation %d (%s), record %d: S %.5g MPa^2*s, q %.4f", m->sims,
		  model_words(m, buf, sizeof buf), m->bumps, m->S, m->q);
	return 0;
}

/* Ends the fit under way: its result, the best set, the model run there. */
static void fit_end(lab_model *m)
{
	const char *why = NULL;
	fkf_result r;
	char buf[64];

	m->task = FORKLIFT_TASK_NONE;
	if (fkf_end(m->fit, &r, &why)) {
		forklift_tell(m, "the fit was stopped before its first step: nothing changed");
		fkf_free(m->fit);
		m->fit = NULL;
		return;
	}
	fkf_free(m->fit);
	m->fit = NULL;
	m->res = r;
	m->fits++;
	m->last = FORKLIFT_ACT_FIT;
	/* the history under way becomes the last fit's */
	{
		forklift_slice *h = m->res_hist;

		m->res_hist = m->hist;
		m->res_nhist = m->nhist;
		m->hist = h;
		m->nhist = 0;
	}
	memcpy(m->p + FORKLIFT_K1, r.p, sizeof r.p);
	forklift_tell(m,
		      "fit %d%s (%s): S %.5g -> %.5g MPa^2*s in %d iterations over %d start%s "
		      "(the best: %s), q %.4f; the best values are set:",
		      m->fits, r.stopped ? ", stopped" : "", model_words(m, buf, sizeof buf),
		      r.S_start, r.S, r.iterations, r.starts, r.starts == 1 ? "" : "s",
		      r.best_start ? "a further start" : "the given start", r.q);
	for (int j = 0; j < FKF_NP; j++) {
		const lab_param *p = &forklift_params[FORKLIFT_K1 + j];

		if (r.have_errors)
			forklift_tell(m, "  %-2s %10.5g +- %.2g %s", p->name, r.p[j], r.sd[j],
				      p->unit);
		else
			forklift_tell(m, "  %-2s %10.5g %s", p->name, r.p[j], p->unit);
	}
	if (!r.have_errors)
		forklift_tell(m, "  (no standard errors: the covariance could not be had here)");
	if (run_model(m, &why))
		forklift_tell(m, "the model at the best was not run: %s", why ? why : "refused");
}

static int fit_stop(lab_model *m, strbuf *out)
{
	if (m->task != FORKLIFT_TASK_FIT) {
		sb_add(out, "no fit under way to stop");
		return 0;
	}
	fkf_stop(m->fit);
	sb_printf(out, "fit stopped at start %d, iteration %d: the best so far is kept",
		  fkf_start_no(m->fit) + 1, fkf_iteration(m->fit));
	fit_end(m);
	return 0;
}

int forklift_act_fit(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double lo[FKF_NP], hi[FKF_NP], starts = 0;
	fkf_problem pb;
	const char *why = NULL;
	char buf[64];

	if (argc == 1 && strcmp(argv[0], "stop") == 0)
		return fit_stop(m, out);
	if (m->task != FORKLIFT_TASK_NONE) {
		*cause = forklift_busy_cause(m);
		return -1;
	}
	if (argc == 1) {
		char *end;

		starts = strtod(argv[0], &end);
		if (end == argv[0] || *end || starts != floor(starts) || starts < 0 ||
		    starts > FKF_STARTS_MAX) {
			*cause =
			    xasprintf("fit takes the further starts, a whole number from 0 to %d, "
				      "or stop; not '%.40s'",
				      FKF_STARTS_MAX, argv[0]);
			return -1;
		}
	}
	if (need_record(m, "fit", cause))
		return -1;
	for (int j = 0; j < FKF_NP; j++) {
		lo[j] = forklift_params[FORKLIFT_K1 + j].min;
		hi[j] = forklift_params[FORKLIFT_K1 + j].max;
	}
	problem(m, &pb);
	memcpy(m->fit_from, m->p + FORKLIFT_K1, sizeof m->fit_from);
	/* each fit draws its own further starts, and a replay the same */
	m->fit = fkf_begin(&pb, m->fit_from, lo, hi, (int)starts,
			   m->seed * 7919UL + (unsigned long)m->fits + 1, &why);
	if (!m->fit) {
		*cause = xasprintf("the fit was not begun: %s", why ? why : "refused");
		return -1;
	}
	if (!m->hist)
		m->hist = xcalloc(FORKLIFT_HIST_MAX, sizeof *m->hist);
	m->nhist = 0;
	m->fit_asked = (int)starts;
	m->fit_bump = m->bumps;
	m->fit_model = (int)m->p[FORKLIFT_MODEL];
	m->fit_elements = (int)m->p[FORKLIFT_ELEMENTS];
	m->task = FORKLIFT_TASK_FIT;
	m->task_next = m->tick + FORKLIFT_STEP_TICKS;
	sb_printf(out, "fit (%s), record %d: start 1, the values now, and %d random",
		  model_words(m, buf, sizeof buf), m->bumps, (int)starts);
	return 0;
}

int forklift_fit_step(lab_model *m, char **cause)
{
	int was = fkf_start_no(m->fit), more;

	(void)cause;
	more = fkf_step(m->fit);
	if (m->nhist < FORKLIFT_HIST_MAX && fkf_start_no(m->fit) >= 0)
		m->hist[m->nhist++] = (forklift_slice){
			.start = fkf_start_no(m->fit),
			.iteration = fkf_iteration(m->fit),
			.window = fkf_window(m->fit),
			.S = fkf_S(m->fit),
			.best = fkf_best_S(m->fit),
		};
	/* a line as each further start begins (the fit's own line says the
	 * first), short: two that come in one frame share the screen's one
	 * message row */
	if (fkf_start_no(m->fit) != was && fkf_start_no(m->fit) > 0)
		forklift_tell(m, "fit: start %d of %d, best S %.5g", fkf_start_no(m->fit) + 1,
			      m->fit_asked + 1, fkf_best_S(m->fit));
	if (!more)
		fit_end(m);
	else
		m->task_next += FORKLIFT_STEP_TICKS;
	return 0;
}

int forklift_fit_best(const lab_model *m, double p[FKF_NP])
{
	if (m->task != FORKLIFT_TASK_FIT || !m->fit || isnan(fkf_best_S(m->fit)))
		return 0;
	fkf_best(m->fit, p);
	return 1;
}

int forklift_act_sensitivity(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	fkf_problem pb;
	const char *why = NULL;
	char buf[64];

	(void)argc;
	(void)argv;
	if (need_record(m, "sensitivity", cause))
		return -1;
	problem(m, &pb);
	if (fkf_sensitivity(&pb, m->p + FORKLIFT_K1, &m->sens_S0, m->sens_S, &why)) {
		*cause = xasprintf("the sensitivity was not computed: %s", why ? why : "refused");
		return -1;
	}
	memcpy(m->sens_at, m->p + FORKLIFT_K1, sizeof m->sens_at);
	m->sens++;
	m->sens_bump = m->bumps;
	m->sens_model = (int)m->p[FORKLIFT_MODEL];
	m->sens_elements = (int)m->p[FORKLIFT_ELEMENTS];
	sb_printf(out,
		  "sensitivity %d (%s, record %d): S %.5g MPa^2*s at the parameters now; "
		  "each changed alone:\n",
		  m->sens, model_words(m, buf, sizeof buf), m->bumps, m->sens_S0);
	sb_printf(out, "  param   S at -%g %%     S at +%g %%", 100 * FKF_SENS_CHANGE,
		  100 * FKF_SENS_CHANGE);
	for (int j = 0; j < FKF_NP; j++)
		sb_printf(out, "\n  %-5s %12.5g %14.5g", forklift_six[j], m->sens_S[2 * j],
			  m->sens_S[2 * j + 1]);
	return 0;
}

static void put_six(lab_reading *r, const char *prefix, const double *v)
{
	char name[40];

	for (int j = 0; j < FKF_NP; j++) {
		snprintf(name, sizeof name, "%s%s", prefix, forklift_six[j]);
		reading_num(r, name, v[j]);
	}
}

void forklift_identify_record(const lab_model *m, lab_reading *r)
{
	char name[40];

	if (m->nsim && m->sim_bump == m->bumps) {
		reading_num(r, "sim_no", m->sims);
		reading_text(r, "sim_model", model_names[m->sim_model]);
		reading_num(r, "sim_elements", m->sim_elements);
		reading_num(r, "S", m->S);
		reading_num(r, "q", m->q);
	}
	if (m->fits) {
		const fkf_result *res = &m->res;
		lab_trace *t;

		reading_num(r, "fit_no", m->fits);
		reading_num(r, "fit_record", m->fit_bump);
		reading_text(r, "fit_model", model_names[m->fit_model]);
		reading_num(r, "fit_elements", m->fit_elements);
		put_six(r, "fit_start_", m->fit_from);
		put_six(r, "fit_", res->p);
		reading_num(r, "fit_q", res->q);
		if (res->have_errors) {
			put_six(r, "fit_sd_", res->sd);
			for (int i = 0; i < FKF_NP; i++)
				for (int j = i + 1; j < FKF_NP; j++) {
					snprintf(name, sizeof name, "fit_corr_%s_%s",
						 forklift_six[i], forklift_six[j]);
					reading_num(r, name, res->corr[i * FKF_NP + j]);
				}
		}
		reading_num(r, "fit_S_start", res->S_start);
		reading_num(r, "fit_S", res->S);
		reading_num(r, "fit_iterations", res->iterations);
		reading_num(r, "fit_starts", res->starts);
		reading_num(r, "fit_starts_asked", m->fit_asked + 1);
		reading_num(r, "fit_best_start", res->best_start);
		reading_num(r, "fit_stopped", res->stopped);
		t = trace_new("fit", 6,
			      (const char *const[]){ "slice", "start", "iteration", "window_s", "S",
						     "best_S" });
		for (size_t k = 0; k < m->res_nhist; k++) {
			const forklift_slice *h = &m->res_hist[k];

			trace_push(t, (const double[]){ (double)k + 1, h->start, h->iteration,
							h->window, h->S, h->best });
		}
		reading_add_trace(r, t);
	}
	if (m->sens) {
		reading_num(r, "sens_no", m->sens);
		reading_num(r, "sens_record", m->sens_bump);
		reading_text(r, "sens_model", model_names[m->sens_model]);
		reading_num(r, "sens_elements", m->sens_elements);
		reading_num(r, "sens_S0", m->sens_S0);
		put_six(r, "sens_at_", m->sens_at);
		for (int j = 0; j < FKF_NP; j++) {
			snprintf(name, sizeof name, "sens_%s_minus", forklift_six[j]);
			reading_num(r, name, m->sens_S[2 * j]);
			snprintf(name, sizeof name, "sens_%s_plus", forklift_six[j]);
			reading_num(r, name, m->sens_S[2 * j + 1]);
		}
	}
}

void forklift_identify_free(lab_model *m)
{
	fkf_free(m->fit);
	m->fit = NULL;
	free(m->hist);
	free(m->res_hist);
	m->hist = m->res_hist = NULL;
}
