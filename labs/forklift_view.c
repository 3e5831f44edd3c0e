/*
 * labs/forklift_view.c - what the forklift bench's screen shows: the
 * readouts, the gauge's scope with the model over it, S against the fit's
 * slices, the truck's motion for the schematic (forklift_art) and the
 * status line.
 */
#include "forklift_bench.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void gauge_scope(const lab_model *m, lab_scope *s)
{
	size_t played = forklift_played(m);
	size_t first = (size_t)(FORKLIFT_SCOPE_S * FORKLIFT_RATE) + 1;

	s->title = "gauge MPa, 1st s";
	s->xunit = "s";
	s->yunit = "MPa";
	s->xspan = FORKLIFT_SCOPE_S;
	s->y_up = 1;
	s->nbins = LAB_SCOPE_BINS;
	s->head = s->nbins;
	s->ymax = lab_full_scale(m->peak, 1);
	s->ymin = -s->ymax;
	for (size_t k = 0; k < played && k < first; k++)
		lab_scope_put(s, (double)k / FORKLIFT_RATE, m->rec[k]);
	if (m->task != FORKLIFT_TASK_BUMP || played >= first)
		s->head = s->nbins; /* the pen is up once past the scope's second */
	if (m->nsim == m->nrec && m->sim_bump == m->bumps && m->nsim) {
		s->over_title = "model";
		for (size_t k = 0; k < m->nsim && k < first; k++)
			lab_scope_over(s, (double)k / FORKLIFT_RATE, m->sim[k]);
	}
}

static void s_scope(const lab_model *m, lab_scope *s)
{
	const forklift_slice *h = m->task == FORKLIFT_TASK_FIT ? m->hist : m->res_hist;
	size_t n = m->task == FORKLIFT_TASK_FIT ? m->nhist : m->res_nhist;
	double lo = INFINITY, hi = -INFINITY;

	s->title = "log10 S, fit slices";
	s->xunit = "slice";
	s->yunit = "log10 S";
	s->xspan = lab_full_scale((double)n, 50);
	s->nbins = s->xspan < LAB_SCOPE_BINS ? (size_t)s->xspan : LAB_SCOPE_BINS;
	s->y_up = 1;
	s->head = s->nbins;
	for (size_t k = 0; k < n; k++) {
		if (h[k].S > 0) {
			lo = fmin(lo, log10(h[k].S));
			hi = fmax(hi, log10(h[k].S));
		}
		if (h[k].best > 0)
			lo = fmin(lo, log10(h[k].best));
	}
	if (!(lo <= hi)) {
		lo = -1;
		hi = 1;
	}
	s->ymin = floor(lo) - (floor(lo) == ceil(hi));
	s->ymax = ceil(hi);
	s->over_title = "best";
	for (size_t k = 0; k < n; k++) {
		if (h[k].S > 0)
			lab_scope_put(s, (double)k, log10(h[k].S));
		if (h[k].best > 0)
			lab_scope_over(s, (double)k, log10(h[k].best));
	}
	if (m->task != FORKLIFT_TASK_FIT)
		s->head = s->nbins;
}

static void status(const lab_model *m, lab_view *v)
{
	char *s = v->status;
	size_t z = sizeof v->status;

	if (m->task == FORKLIFT_TASK_BUMP) {
		snprintf(s, z, "recording the knock: %.1f s of %g s",
			 (double)(m->tick - m->bump_tick) / LAB_TICKS_PER_S, FORKLIFT_T);
	} else if (m->task == FORKLIFT_TASK_FIT) {
		const forklift_slice *h = m->nhist ? &m->hist[m->nhist - 1] : NULL;

		if (h)
			snprintf(
			    s, z, "fit: start %d of %d, iteration %d, S %.4g on %g s; best %.4g",
			    h->start + 1, m->fit_asked + 1, h->iteration, h->S, h->window, h->best);
		else
			snprintf(s, z, "fit: setting up its first start");
	} else if (!m->nrec) {
		snprintf(s, z, "no record yet: bump 0.8 knocks the mast");
	} else if (m->nsim && m->sim_bump == m->bumps) {
		snprintf(s, z, "record %d (%g m/s, peak %.1f MPa); %s model: S %.4g, q %.4f",
			 m->bumps, m->tip_speed, m->peak, m->sim_model ? "fe" : "rigid", m->S,
			 m->q);
	} else {
		snprintf(s, z, "record %d (%g m/s, peak %.1f MPa); simulate runs the model",
			 m->bumps, m->tip_speed, m->peak);
	}
}

void forklift_view(const lab_model *m, lab_view *v)
{
	const forklift_frame *f = forklift_frame_now(m);
	const double deg = M_PI / 180;
	size_t played = forklift_played(m);
	forklift_art a;

	memset(&a, 0, sizeof a);
	a.l1 = (float)m->p[FORKLIFT_L1];
	a.l2 = (float)m->p[FORKLIFT_L2];
	a.h4 = (float)m->p[FORKLIFT_H4];
	a.L = (float)m->p[FORKLIFT_L];
	a.l6 = (float)m->p[FORKLIFT_L6];
	a.alpha = (float)(m->p[FORKLIFT_ALPHA] * deg);
	a.knocked = m->nrec > 0;
	a.moving = m->task == FORKLIFT_TASK_BUMP;
	a.elastic = m->frames_elastic;
	if (f) {
		a.z = f->z;
		a.phi = f->phi;
		memcpy(a.w, f->w, sizeof a.w);
		a.scale = (float)m->scale;
	}
	a.gauge_mpa = played ? (float)m->rec[played - 1] : 0;
	if (m->task == FORKLIFT_TASK_FIT && m->nhist) {
		const forklift_slice *h = &m->hist[m->nhist - 1];

		a.fitting = 1;
		a.start = h->start + 1;
		a.starts = m->fit_asked + 1;
		a.iteration = h->iteration;
		a.S = (float)h->S;
	}
	lab_art_put(v, &a);

	v->readouts[FORKLIFT_RO_GAUGE] = played ? m->rec[played - 1] : 0;
	v->readouts[FORKLIFT_RO_TIP] = f ? 1e3 * f->w[FORKLIFT_ART_PTS - 1] : 0;
	v->readouts[FORKLIFT_RO_S] = m->nsim && m->sim_bump == m->bumps ? m->S : NAN;
	v->readouts[FORKLIFT_RO_Q] = m->nsim && m->sim_bump == m->bumps ? m->q : NAN;
	v->readouts[FORKLIFT_RO_ITER] = m->task == FORKLIFT_TASK_FIT && m->fit
					    ? fkf_iteration(m->fit)
					: m->fits ? m->res.iterations
						  : NAN;
	gauge_scope(m, &v->scopes[FORKLIFT_SC_GAUGE]);
	s_scope(m, &v->scopes[FORKLIFT_SC_S]);
	status(m, v);
}
