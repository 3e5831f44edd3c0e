/*
 * labs/modal_view.c - what the modal bench shows the screen: the readouts
 * (each force gauge and accelerometer now, the low-level test's averages
 * and least coherence, the task's time left), the four scopes of the time
 * histories (the force, and each mass's displacement) from the ring the
 * core fills every MODAL_VIEW_EVERY ticks, the data the drawing
 * (tui/modal_art.c) needs, and the status line: the test under way, or what
 * the last one gave.
 */
#include "modal_bench.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define VIEW_SPAN_S  4.0  /* s across a scope: a decay of mode 2 (tau 1.4 s) shows whole */
#define VIEW_LEAST_F 0.01 /* N: the force scope's smallest full scale */
#define VIEW_LEAST_X 0.01 /* mm: a displacement scope's */
#define VIEW_LEAST_D 5e-5 /* m: the drawing's (a structure at rest stands still) */

/* Ring sample j back from the newest (0), channel c. */
static double ring(const float *buf, const lab_model *m, size_t j, int c)
{
	size_t at = (m->view_head + MODAL_VIEW_N - 1 - j) % MODAL_VIEW_N;

	return buf[at * MODAL_MAXDOF + c];
}

/* Samples of the ring a span of s covers, at most what it holds. */
static size_t ring_span(const lab_model *m, double s)
{
	size_t k = (size_t)lround(s * LAB_TICKS_PER_S / MODAL_VIEW_EVERY);

	return k < m->view_n ? k : m->view_n;
}

/* The shaker whose force has the largest rms over the scope's span: the
 * force scope shows it (its title, F1 to F3, says which: a longer one
 * leaves no room for the scale at 80 columns). */
static int loudest(const lab_model *m, size_t k)
{
	double best = -1;
	int at = 0;

	for (int c = 0; c < modal_ndof(m); c++) {
		double e = 0;

		for (size_t j = 0; j < k; j++)
			e += ring(m->view_f, m, j, c) * ring(m->view_f, m, j, c);
		if (e > best)
			best = e, at = c;
	}
	return at;
}

static void scopes(const lab_model *m, lab_view *v)
{
	static const char *const ftitle[MODAL_MAXDOF] = { "F1", "F2", "F3" };
	static const char *const xtitle[MODAL_MAXDOF] = { "x1", "x2", "x3" };
	size_t k = ring_span(m, VIEW_SPAN_S);
	long newest = m->sig.tick / MODAL_VIEW_EVERY * MODAL_VIEW_EVERY;
	int n = modal_ndof(m), fc = loudest(m, k);

	for (int sc = 0; sc < MODAL_NSCOPES; sc++) {
		lab_scope *s = &v->scopes[sc];
		int c = sc == MODAL_SC_FORCE ? fc : sc - MODAL_SC_X1;
		const float *buf = sc == MODAL_SC_FORCE ? m->view_f : m->view_x;
		double unit = sc == MODAL_SC_FORCE ? 1 : 1e3; /* x in mm */
		double top = 0;

		for (size_t j = 0; j < k; j++)
			top = fmax(top, fabs(unit * ring(buf, m, j, c)));
		top = lab_full_scale(top, sc == MODAL_SC_FORCE ? VIEW_LEAST_F : VIEW_LEAST_X);
		s->title = sc == MODAL_SC_FORCE ? ftitle[c] : c < n ? xtitle[c] : "no mass 3";
		s->xunit = "s";
		s->yunit = sc == MODAL_SC_FORCE ? "N" : "mm";
		s->xspan = VIEW_SPAN_S;
		s->ymin = -top;
		s->ymax = top;
		s->y_up = 1;
		s->nbins = LAB_SCOPE_BINS;
		s->head = s->nbins;
		if (c >= n)
			continue;
		/* oldest first, so that the pen ends where the newest is */
		for (size_t j = k; j-- > 0;) {
			double t = (double)(newest - (long)j * MODAL_VIEW_EVERY) * LAB_DT;

			lab_scope_put(s, fmod(t, VIEW_SPAN_S), unit * ring(buf, m, j, c));
		}
	}
}

/* The averages of a random test done so far, and of the whole. HOOK: the
 * low-level test keeps no count of its own yet, so it is worked out here
 * from what has been sampled: SECONDS of record cut into MODAL_SEGMENTS
 * records, Hann-windowed segments of that length overlapping by
 * MODAL_OVERLAP; segment j is done once its last sample is in. When the
 * low-level test counts its segments, read its count instead. */
static void averages(const lab_model *m, int *done, int *total)
{
	double all = m->task_s * m->p[MODAL_FS], seg = all / MODAL_SEGMENTS;
	double hop = seg * (1 - MODAL_OVERLAP), n = (double)m->acq.n;

	*total = (int)lround((MODAL_SEGMENTS - 1) / (1 - MODAL_OVERLAP)) + 1;
	*done = 0;
	if (m->acq.on && seg > 0 && n >= seg)
		*done = (int)floor((n - seg) / hop + 1e-9) + 1;
	if (*done > *total)
		*done = *total;
}

/* The least, over the outputs and the modes found, of the multiple
 * coherence averaged over the mode's half-power band: the reading's
 * coh_min, 0 with no test. */
static double coh_min(const modal_found *f)
{
	double least = 0;
	int any = 0;

	if (!f->valid || !f->frf.coh)
		return 0;
	for (int r = 0; r < f->n; r++)
		for (size_t o = 0; o < f->frf.no; o++) {
			double s = 0;
			size_t k0 = f->mode[r].k0, k1 = f->mode[r].k1, nl = 0;

			for (size_t k = k0; k <= k1 && k < f->frf.nline; k++, nl++)
				s += f->frf.coh[k * f->frf.no + o];
			if (nl && (!any || s / (double)nl < least))
				least = s / (double)nl, any = 1;
		}
	return least;
}

/* 1 while shaker c drives: by hand, in a test, or in a burst until its
 * stop. Not from the gauge: with ideal 0 it reads the armature's push
 * against the mass's velocity too, long after the drive stops. */
static int driving(const lab_model *m, int c)
{
	if (m->hand_amp[c] > 0 && m->hand_hz[c] > 0)
		return 1;
	switch (m->task) {
	case MODAL_TASK_RANDOM:
	case MODAL_TASK_STEPPED:
	case MODAL_TASK_VALIDATE:
		return 1;
	case MODAL_TASK_BURST:
		return m->burst.drive[c] != 0 && m->sig.tick < m->burst.stop_tick;
	case MODAL_TASK_NONE:
		break;
	}
	return 0;
}

static void fill_art(const lab_model *m, modal_art *a)
{
	int n = modal_ndof(m), any = 0;
	double top = 0;

	memset(a, 0, sizeof *a);
	a->kase = (int)m->p[MODAL_CASE];
	a->n = n;
	for (int c = 0; c < n; c++) {
		a->x[c] = m->sig.x[c];
		a->f[c] = m->sig.f[c];
		a->driven[c] = driving(m, c);
		any |= a->driven[c];
		a->hz[c] = m->hand_hz[c];
		for (size_t j = 0; j < m->view_n; j++)
			top = fmax(top, fabs(ring(m->view_x, m, j, c)));
		top = fmax(top, fabs(m->sig.x[c]));
	}
	a->x_fs = lab_full_scale(top, VIEW_LEAST_D);
	a->left_s = m->task != MODAL_TASK_NONE
			? fmax(0, (double)(m->task_end - m->sig.tick) / LAB_TICKS_PER_S)
			: 0;
	switch (m->task) {
	case MODAL_TASK_RANDOM:
		a->task = 1;
		averages(m, &a->avg_done, &a->avg_total);
		break;
	case MODAL_TASK_STEPPED:
		a->task = 2;
		break;
	case MODAL_TASK_BURST:
		/* forcing until the shakers stop, then the decay */
		a->task = any ? 3 : 4;
		a->mode = m->task_mode + 1;
		if (m->found.valid && m->task_mode < m->found.n)
			a->burst_hz = m->found.mode[m->task_mode].freq_hz;
		for (int c = 0; c < n; c++)
			a->hz[c] = any ? a->burst_hz : 0;
		break;
	case MODAL_TASK_VALIDATE:
		a->task = 5;
		break;
	case MODAL_TASK_NONE:
		break;
	}
	if (m->acq.on && m->task_s > 0 && m->p[MODAL_FS] > 0)
		a->done = fmin(1, (double)m->acq.n / (m->task_s * m->p[MODAL_FS]));
	if (m->found.valid) {
		a->modes_found = m->found.n;
		a->coh_min = coh_min(&m->found);
		if (m->task != MODAL_TASK_RANDOM)
			a->avg_done = a->avg_total = (int)m->found.frf.nseg;
	}
	if (m->last == MODAL_LAST_BURST)
		a->clipped = m->decay[m->task_mode].clipped;
	if (m->acq.on && m->acq.peak_stroke >= MODAL_STROKE)
		a->clipped = 1;
}

/* What the last test gave, for the status line when the bench is idle. */
static void last_said(const lab_model *m, const modal_art *a, char *buf, size_t size)
{
	const modal_decay *d = &m->decay[m->task_mode];

	switch (m->last) {
	case MODAL_LAST_LOWLEVEL:
		snprintf(buf, size, "the low-level test found %d mode%s, least coherence %.3f",
			 a->modes_found, a->modes_found == 1 ? "" : "s", a->coh_min);
		return;
	case MODAL_LAST_BURST:
		snprintf(buf, size, "burst of mode %d at %.4g Hz recorded%s", m->task_mode + 1,
			 d->hz, d->clipped ? " (a shaker clipped)" : "");
		return;
	case MODAL_LAST_VALIDATE:
		snprintf(buf, size, "validated: FRF error %.3g, time error %.3g", m->val.frf_error,
			 m->val.time_error);
		return;
	case MODAL_LAST_NONE:
		break;
	}
	snprintf(buf, size, "no test yet: random LEVEL SECONDS is the first");
}

static void status(const lab_model *m, const modal_art *a, lab_view *v)
{
	char *s = v->status, hand[64] = "";
	size_t z = sizeof v->status;

	for (int c = 0; c < a->n && !*hand; c++)
		if (m->hand_amp[c] > 0 && m->hand_hz[c] > 0)
			snprintf(hand, sizeof hand, "shaker %d by hand: %g N at %g Hz", c + 1,
				 m->hand_amp[c], m->hand_hz[c]);
	switch (a->task) {
	case 1:
		if (m->acq.on)
			snprintf(s, z,
				 "random test at %g N rms: average %d of %d done, %.1f s left",
				 m->task_level, a->avg_done, a->avg_total, a->left_s);
		else
			snprintf(s, z, "random test at %g N rms: settling, %.1f s left",
				 m->task_level, a->left_s);
		return;
	case 2:
		snprintf(s, z, "stepped-sine test: %.0f%% sampled, %.1f s left", 100 * a->done,
			 a->left_s);
		return;
	case 3:
		snprintf(s, z, "burst of mode %d at %.4g Hz: forcing, %.1f s left", a->mode,
			 a->burst_hz, a->left_s);
		return;
	case 4:
		snprintf(s, z, "burst of mode %d: decaying, recorded %.1f s", a->mode,
			 m->acq.on ? (double)m->acq.n / m->p[MODAL_FS] : 0);
		return;
	case 5:
		snprintf(s, z, "validation at %g N rms: %.1f s left", m->task_level, a->left_s);
		return;
	default:
		break;
	}
	if (*hand) {
		char rest[96];

		last_said(m, a, rest, sizeof rest);
		snprintf(s, z, "%.60s; %.96s", hand, rest);
	} else
		last_said(m, a, s, z);
}

void modal_view(const lab_model *m, lab_view *v)
{
	modal_art a;

	fill_art(m, &a);
	for (int c = 0; c < MODAL_MAXDOF; c++) {
		int live = c < a.n;

		v->readouts[MODAL_RO_F1 + c] = live ? m->sig.f[c] : 0;
		/* the accelerometer's output: through the piezo's high-pass
		 * (labs/modal_bench.c keeps it, the signal itself when dc or
		 * ideal); the noise and the ADC's step lie below the readout's
		 * last digit */
		v->readouts[MODAL_RO_A1 + c] = live ? m->sens.hp_y[c] : 0;
	}
	v->readouts[MODAL_RO_AVG] = a.avg_done;
	v->readouts[MODAL_RO_COH] = a.coh_min;
	v->readouts[MODAL_RO_LEFT] = a.left_s;
	scopes(m, v);
	lab_art_put(v, &a);
	status(m, &a, v);
}
