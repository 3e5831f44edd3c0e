/*
 * labs/modal_decay.c - the resonant decay and the NL-RDM fit (steps 3 and 4
 * of labs/modal.md, "Procedure"): burst MODE SECONDS drives the appropriated
 * sine at the mode's frequency, stops the shakers at a zero of the sine and
 * records the decay until it has died away; each mode's decay is then fitted
 * in modal space (labs/modal_fit.h) under the bench's modes and rigid
 * settings, again whenever either changes.
 *
 * Phases of the task (m->phase): 1, the burst, in steps of a second (each
 * step keeps the largest stroke seen and starts the next second's
 * acquisition afresh, so that a long burst holds a second of samples, not
 * all of them); 2, the decay, checked each second.
 */
#include "modal_bench.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/noise.h"

/* The decay has died away when the rms acceleration of its last second is
 * below this fraction of its first second's (an amplitude a hundredth of
 * the start: what is left adds nothing to the fit but samples). */
#define MODAL_DECAY_END 0.01
/* ... or, with noise, below this many times the accelerometers' noise
 * floor (the rest is noise). */
#define MODAL_DECAY_FLOOR 3.0
/* The acceleration's drift the integration allows for: an offset and a
 * linear drift (mf_integrate's degree 1; the fit's drift columns are then
 * of degree 3). */
#define MODAL_FIT_DRIFT 0
/* The degree of eq (6)'s basis: 3 alone. The cubic spring's force, in any
 * modal coordinates, is a homogeneous cubic of them (d = sum delta_s p_s,
 * knl d^3), so its true terms are all of degree 3; quadratic terms would be
 * columns whose truth is 0, there only to take up error. */
#define MODAL_FIT_DEG 3
/* A mode moves in a decay when its modal acceleration's rms is at least
 * this fraction of the liveliest mode's there (and, with noise, above
 * MODAL_DECAY_FLOOR times the accelerometers' floor): its equation takes
 * the decays in which it moves, a term those in which all its modes move.
 * Below it the coordinate is rounding, or the leak of the driven mode
 * through the low-level shapes' error (0.2 to 5 % of it with 256 s and
 * 64 s tests), which the leak columns of stacked_fit take up. Chosen: the
 * cubic's coupling moves a mode by some 5 % of the driven one on the
 * defaults, well above it. */
#define MODAL_FIT_STILL 1e-3
/* Mass substitution's estimate of the total mass is off by up to this
 * fraction with ideal 0 (labs/modal.md, "Beyond the textbook"). */
#define MODAL_MASS_ERR 0.02
/* A clipped drive is cut to what the prediction puts at this share of the
 * stroke: the prediction rests on the low-level test's modal mass and
 * damping, which for the support mode can be some 15 % off. */
#define MODAL_CLIP_FILL 0.8
/* and a drive that takes a mass past this share of the stroke in a second
 * of the burst is turned down there and then */
#define MODAL_LIMIT 0.9

/* The burst's phases. */
enum { BURST_FORCING = 1, BURST_DECAY = 2 };

static const double *pattern(const lab_model *m, int r)
{
	return m->approp_ok[r] ? m->approp[r] : m->found.mode[r].force;
}

/* The largest |x| of a mass the burst would give, by the low-level linear
 * mode r alone (appropriation excites it alone): the amplitude a sine of
 * modal force fr at resonance builds in t seconds, fr (1 - e^(-zeta w t)) /
 * (2 zeta m w^2). The cubic stiffens the mode and detunes it from the
 * drive, so the true amplitude is lower: the prediction errs safe. */
static double predicted_stroke(const lab_model *m, int r, const double *amp, double secs,
			       int *which)
{
	const frf_mode *md = &m->found.mode[r];
	double w = 2 * M_PI * md->freq_hz, fr = 0, g = md->zeta * w * secs, p, big = 0;
	int n = modal_ndof(m);

	for (int i = 0; i < n; i++)
		fr += md->shape[i] * amp[i];
	/* (1 - e^-g) / g, 1 as g goes to 0 (an undamped mode grows as t) */
	p = fabs(fr) * secs / (2 * m->found.m[r] * w) * (g > 1e-9 ? -expm1(-g) / g : 1);
	*which = 0;
	for (int i = 0; i < n; i++)
		if (amp[i] != 0 && fabs(md->shape[i] * p) > big) {
			big = fabs(md->shape[i] * p);
			*which = i;
		}
	return big;
}

int modal_act_burst(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double secs, hz, amp[MODAL_NSHAKERS] = { 0 }, gain, lead, scale = 1, pred, phase;
	const double *pat;
	int r, n = modal_ndof(m), big, nh;
	long t0 = m->sig.tick;

	if (argc != 2) {
		*cause = xstrdup("burst takes MODE SECONDS");
		return -1;
	}
	if (modal_mode_arg(m, "burst's MODE", argv[0], &r, cause))
		return -1;
	if (!m->found.valid || r >= m->found.n) {
		*cause = m->found.valid
			     ? xasprintf("burst: the low-level test found modes 1 to %d, not "
					 "mode %d: a burst needs its frequency and force pattern",
					 m->found.n, r + 1)
			     : xasprintf("burst: no low-level test has found mode %d yet: run "
					 "random or stepped first",
					 r + 1);
		return -1;
	}
	if (modal_number("burst's SECONDS", argv[1], &secs, cause))
		return -1;
	if (!(secs > 0 && secs <= MODAL_TEST_MAX_S)) {
		*cause = xasprintf("burst: SECONDS is more than 0 and at most %g, not %s",
				   MODAL_TEST_MAX_S, argv[1]);
		return -1;
	}
	hz = m->found.mode[r].freq_hz;
	if (!isfinite(hz)) {
		*cause = xasprintf("burst: mode %d was not found by the low-level test: a longer "
				   "test, or rigid neglect/mass/masssupport",
				   r + 1);
		return -1;
	}
	if (!(hz > 0 && hz < m->p[MODAL_FS] / 2)) {
		*cause = xasprintf("burst: mode %d is at %g Hz, which a sine sampled at %g Hz "
				   "cannot drive",
				   r + 1, hz, m->p[MODAL_FS]);
		return -1;
	}
	/* the pattern, largest +1, scaled so that the largest shaker's rms
	 * force is level; through the shaker's roll-off (1 with ideal 1) */
	pat = pattern(m, r);
	modal_shaker_gain(m, hz, &gain, &lead);
	for (int s = 0; s < n; s++)
		amp[s] = M_SQRT2 * m->p[MODAL_LEVEL] * pat[s] * gain;
	pred = predicted_stroke(m, r, amp, secs, &big);
	if (pred > MODAL_STROKE)
		scale = MODAL_CLIP_FILL * MODAL_STROKE / pred;

	/* from here on nothing refuses: the model's sine takes any finite
	 * amplitude at this frequency */
	if (modal_shakers_off(m, cause))
		return -1;
	/* the force's zero at the burst's first tick (the sine is on session
	 * time): no step in force at the start, and the stop is put on a zero
	 * too. The shaker's phase lead is taken into the drive, so that it is
	 * the force (what the gauges read and the structure feels) that
	 * starts and stops at zero. */
	phase = -2 * M_PI * fmod(hz * (double)t0 * LAB_DT, 1.0);
	(void)lead;
	for (int s = 0; s < n; s++)
		if (amp[s] != 0 && modal_model_sine(m->mm, s, hz, amp[s] * scale, phase, cause))
			return -1;
	memset(&m->burst, 0, sizeof m->burst);
	for (int s = 0; s < n; s++)
		m->burst.drive[s] = amp[s] * scale;
	m->burst.drive_phase = phase;
	m->burst.mode = r;
	m->burst.hz = hz;
	m->burst.level = m->p[MODAL_LEVEL] * scale;
	m->burst.seconds = secs;
	memcpy(m->burst.force, pat, sizeof m->burst.force);
	m->burst.clipped = scale < 1;
	/* the stop: the zero of the sine (every half period from t0) at or
	 * after SECONDS, on the tick nearest it */
	nh = (int)ceil(secs * 2 * hz - 1e-9);
	m->burst.stop_tick = t0 + lround(nh * (double)LAB_TICKS_PER_S / (2 * hz));
	if (m->burst.stop_tick <= t0)
		m->burst.stop_tick = t0 + 1;
	m->task = MODAL_TASK_BURST;
	m->phase = BURST_FORCING;
	m->task_s = secs;
	m->task_level = m->burst.level;
	m->task_mode = r;
	m->task_end =
	    m->burst.stop_tick < t0 + LAB_TICKS_PER_S ? m->burst.stop_tick : t0 + LAB_TICKS_PER_S;
	modal_acq_start(m, &m->acq, (size_t)(LAB_TICKS_PER_S / modal_every(m)) + 2);
	if (m->burst.clipped) {
		modal_tell(m,
			   "burst: level %g N would drive mass %d to %.1f mm, past the shakers' "
			   "stroke of %g mm: the drive is clipped to %.3g N rms (%g mm by the "
			   "low-level modes)",
			   m->p[MODAL_LEVEL], big + 1, pred * 1e3, MODAL_STROKE * 1e3,
			   m->burst.level, MODAL_CLIP_FILL * MODAL_STROKE * 1e3);
	}
	sb_printf(out, "burst of mode %d: %.4g Hz, %.3g N rms, %.4g s; then the decay", r + 1, hz,
		  m->burst.level, (double)(m->burst.stop_tick - t0) / LAB_TICKS_PER_S);
	return 0;
}

/* rms over all channels of the record's accelerations in samples [k0, k1). */
static double acc_rms(const modal_acq *a, size_t k0, size_t k1)
{
	double s = 0;

	if (k1 <= k0)
		return 0;
	for (int c = 0; c < a->nch; c++)
		for (size_t k = k0; k < k1; k++)
			s += a->a[c][k] * a->a[c][k];
	return sqrt(s / (double)((k1 - k0) * (size_t)a->nch));
}

/* The low-level test flagged mode r poorly determined (its half-power
 * band under 2 lines): a fit divides by its modal mass. */
static int mass_poor(const lab_model *m, int r)
{
	return m->found.valid && r < m->found.n && m->found.lines[r] < 2;
}

static void fit_tell(lab_model *m, int r)
{
	const modal_fitted *f = &m->fitted[r];
	char name[32];

	if (f->valid && !f->substituted && mass_poor(m, r))
		modal_tell(m,
			   "mode %d: the fit rests on a poorly determined modal mass (%.4g kg: "
			   "the low-level test resolved its half-power band in %.2g lines, under "
			   "2); k, c and the terms scale with it: a longer test resolves it",
			   r + 1, f->m, m->found.lines[r]);

	if (!f->valid) {
		modal_tell(m, "mode %d: no fit: %s", r + 1, f->why);
		return;
	}
	if (f->substituted) {
		modal_tell(m, "mode %d: %s", r + 1, f->why);
		return;
	}
	for (size_t j = 0; j < f->fit.nterms; j++) {
		const mf_term *t = &f->terms[j];

		if (t->j == 0 && t->s == r && t->i == 3) {
			mf_term_name(t, name, sizeof name);
			modal_tell(
			    m,
			    "mode %d fit (modes %d): k = %.6g N/m, c = %.4g N*s/m, %s = %.4g "
			    "N/m^3, residual %.3g N%s%s",
			    r + 1, f->kept, f->fit.k, f->fit.c, name, f->fit.A[j], f->fit.rms,
			    *f->dropped ? "; dropped as singular: " : "", f->dropped);
			return;
		}
	}
	modal_tell(m,
		   "mode %d fit (modes %d): k = %.6g N/m, c = %.4g N*s/m, no direct cubic, "
		   "residual %.3g N%s%s",
		   r + 1, f->kept, f->fit.k, f->fit.c, f->fit.rms,
		   *f->dropped ? "; dropped as singular: " : "", f->dropped);
}

static void burst_end(lab_model *m)
{
	int r = m->burst.mode;

	m->acq.on = 0;
	modal_acq_free(&m->decay[r].rec);
	m->decay[r] = m->burst;
	m->decay[r].valid = 1;
	memset(&m->decay[r].rec, 0, sizeof m->decay[r].rec);
	modal_acq_move(&m->decay[r].rec, &m->acq);
	m->decay[r].rec.peak_stroke = m->burst.rec.peak_stroke;
	memset(&m->burst, 0, sizeof m->burst);
	m->task = MODAL_TASK_NONE;
	m->phase = 0;
	m->last = MODAL_LAST_BURST;
	modal_refit(m);
	fit_tell(m, r);
}

int modal_burst_stop(lab_model *m, strbuf *out)
{
	double t = (double)(m->sig.tick - m->burst.stop_tick) / LAB_TICKS_PER_S;

	if (m->phase != BURST_DECAY)
		return -1;
	sb_printf(out, "stopped: burst %d's decay, %.3g s of it, is fitted as far as it went",
		  m->burst.mode + 1, t);
	burst_end(m);
	return 0;
}

int modal_burst_step(lab_model *m, char **cause)
{
	long now = m->sig.tick;

	if (m->phase == BURST_FORCING) {
		/* the burst's stroke so far (burst.rec holds only this figure) */
		m->burst.rec.peak_stroke = fmax(m->burst.rec.peak_stroke, m->acq.peak_stroke);
		/* the shakers' limit, as a test controller's: an amplitude past
		 * MODAL_LIMIT of the stroke halves the drive and more (to half
		 * what would hold it at MODAL_CLIP_FILL), and the burst is marked
		 * clipped. A resonance's amplitude still climbs towards what the
		 * old drive would give for a time constant, 1/(zeta w), 30 s at
		 * the support mode: a gentler cut lets it climb past the stroke.
		 * The prediction at the start rests on the low-level modal mass,
		 * which for a poorly resolved support mode may be far out. */
		double env = 0, w = 2 * M_PI * m->burst.hz;

		/* each driven mass's amplitude now, from its displacement and
		 * velocity (a second's samples of |x| may miss the crest of a
		 * 0.4 Hz swing) */
		for (int s = 0; s < modal_ndof(m); s++)
			if (m->burst.drive[s] != 0)
				env = fmax(env, hypot(m->sig.x[s], m->sig.v[s] / w));
		if (env > MODAL_LIMIT * MODAL_STROKE && now < m->burst.stop_tick) {
			double cut = 0.5 * MODAL_CLIP_FILL * MODAL_STROKE / env;

			for (int s = 0; s < modal_ndof(m); s++)
				if (m->burst.drive[s] != 0) {
					m->burst.drive[s] *= cut;
					if (modal_model_sine(m->mm, s, m->burst.hz,
							     m->burst.drive[s],
							     m->burst.drive_phase, cause))
						return -1;
				}
			m->burst.level *= cut;
			modal_tell(m,
				   "burst: a mass came to %.1f mm of the %g mm stroke: the "
				   "drive is turned down to %.3g N rms",
				   env * 1e3, MODAL_STROKE * 1e3, m->burst.level);
			m->burst.clipped = 1;
		}
		if (now < m->burst.stop_tick) {
			modal_acq_start(m, &m->acq, (size_t)(LAB_TICKS_PER_S / modal_every(m)) + 2);
			m->task_end = m->burst.stop_tick < now + LAB_TICKS_PER_S
					  ? m->burst.stop_tick
					  : now + LAB_TICKS_PER_S;
			return 0;
		}
		if (modal_shakers_off(m, cause))
			return -1;
		if (m->burst.rec.peak_stroke > MODAL_STROKE) {
			m->burst.clipped = 1;
			modal_tell(
			    m, "burst: a mass reached %.1f mm, past the shakers' stroke of %g mm",
			    m->burst.rec.peak_stroke * 1e3, MODAL_STROKE * 1e3);
		}
		/* the decay from the first sample after the stop: no force step
		 * in the record (labs/modal.md, "Signal processing and the fit: how, and why") */
		modal_acq_start(m, &m->acq, (size_t)(8 * LAB_TICKS_PER_S / modal_every(m)));
		m->phase = BURST_DECAY;
		m->task_end = now + LAB_TICKS_PER_S;
		return 0;
	}
	{
		modal_acq *a = &m->acq;
		size_t sec = (size_t)(LAB_TICKS_PER_S / a->every), n = a->n;
		double first = acc_rms(a, 0, sec < n ? sec : n);
		double last = acc_rms(a, n > sec ? n - sec : 0, n);
		int noisy = m->p[MODAL_IDEAL] == 0 && m->p[MODAL_NOISE] != 0;
		double t = (double)(now - m->burst.stop_tick) / LAB_TICKS_PER_S;

		if (last <= MODAL_DECAY_END * first ||
		    (noisy && last <= MODAL_DECAY_FLOOR * MODAL_NOISE_A) || t >= MODAL_TEST_MAX_S) {
			burst_end(m);
			return 0;
		}
		m->task_end = now + LAB_TICKS_PER_S;
	}
	return 0;
}

/* ---- The fit ----
 *
 * Every mode's equation (5) is fitted from ALL the decays recorded, stacked
 * (the NL-RDM way): each burst's record gives samples of p, p', p'' and f of
 * every kept mode, so that mode 2's equation sees mode 3's burst, where p3
 * is large and p2 is moved by the coupling alone, and mode 3's sees mode
 * 2's. A cross term such as p2^2 p3 in mode 3's equation is then pinned by
 * the decay in which its modes both move, not guessed from one in which p2
 * is a rounding. A mode is fitted once its own burst has left a decay (that
 * decay holds its k and c); the others only add rows.
 *
 * Each record has its own drift columns (a polynomial of degree
 * MODAL_FIT_DRIFT + 2 in its own time): what mf_integrate leaves in p, p',
 * p'' is the truth less a polynomial of that record's, so eq (5)'s residual
 * carries one per record. labs/modal_fit.c's mf_fit_mode takes one record;
 * the stacked least squares is here, the same method (columns scaled to
 * unit length, SVD, a rank below the columns named by the null vector).
 */

/* The fit's coordinates under one setting of modes and rigid: the same for
 * every mode fitted. */
typedef struct fit_cols {
	int n, nr, nf;
	int col_mode[MODAL_MAXDOF];              /* the structure's mode (0-based) of each column */
	int flex[MODAL_MAXDOF];                  /* the columns that carry nonlinear terms */
	double phi[MODAL_MAXDOF * MODAL_MAXDOF]; /* n x nr, row by row */
} fit_cols;

/* One decay in those coordinates. */
typedef struct fit_rec {
	size_t ns;
	double *p, *pd, *pdd, *fm; /* ns x nr each */
	double rms[MODAL_MAXDOF];  /* each column's modal acceleration, rms */
	/* the rms of each column's p'' that the driven column's p'', p' and p
	 * do not account for: its own motion, apart from the leak the
	 * low-level shapes' small errors put into it (the driven column's is
	 * its rms) */
	double own[MODAL_MAXDOF];
} fit_rec;

static void fit_fail(modal_fitted *f, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void fit_fail(modal_fitted *f, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	vsnprintf(f->why, sizeof f->why, fmt, ap);
	va_end(ap);
	f->valid = 0;
}

/* The name of a term whose modes are fit columns, in the modes' numbers. */
static void term_in_modes(const mf_term *t, const int *col_mode, mf_term *out)
{
	*out = *t;
	out->s = col_mode[t->s];
	if (t->j > 0)
		out->t = col_mode[t->t];
}

/* The columns: modes 1..kept in order, the rigid mode's as rigid says.
 * 0, or -1 with a sentence in why. */
static int cols_of(const lab_model *m, fit_cols *fc, char *why, size_t size)
{
	const modal_struct *st = modal_model_structure(m->mm);
	int kept = (int)m->p[MODAL_MODES], rigid = (int)m->p[MODAL_RIGID], has_rb = st->rigid;
	const char *err = NULL;
	double pinv[MODAL_MAXDOF * MODAL_MAXDOF];

	memset(fc, 0, sizeof *fc);
	fc->n = modal_ndof(m);
	if (kept > m->found.n) {
		snprintf(why, size, "modes %d: the low-level test found %d", kept, m->found.n);
		return -1;
	}
	if (has_rb && rigid == MODAL_RB_IDENTIFY && !isfinite(m->found.mode[0].freq_hz)) {
		snprintf(why, size,
			 "mode 1 was not found by the low-level test: a longer test, or rigid "
			 "neglect/mass/masssupport");
		return -1;
	}
	for (int k = 0; k < kept; k++) {
		int sub = has_rb && k == 0 && rigid != MODAL_RB_IDENTIFY;

		if (sub && rigid == MODAL_RB_NEGLECT)
			continue;
		/* a substituted rigid mode has no nonlinear terms: the supports
		 * are linear, and phi_rb does not stretch the cubic */
		if (!sub)
			fc->flex[fc->nf++] = fc->nr;
		fc->col_mode[fc->nr++] = k;
	}
	for (int i = 0; i < fc->n; i++)
		for (int c = 0; c < fc->nr; c++) {
			int k = fc->col_mode[c],
			    sub = has_rb && k == 0 && rigid != MODAL_RB_IDENTIFY;

			fc->phi[i * fc->nr + c] = sub ? 1 : m->found.mode[k].shape[i];
		}
	if (fc->nr > 0 && mf_pinv(fc->phi, (size_t)fc->n, (size_t)fc->nr, pinv, &err)) {
		snprintf(why, size, "%s", err);
		return -1;
	}
	return 0;
}

static void rec_free(fit_rec *q)
{
	free(q->p), free(q->pd), free(q->pdd), free(q->fm);
	memset(q, 0, sizeof *q);
}

/* A decay in the fit's coordinates: transform, then integrate each modal
 * acceleration (both are linear, so the order gives the same p to
 * rounding; this way round integrates the nr series the fit uses, and what
 * the drift removal takes off is a polynomial in each modal coordinate,
 * the quantity the drift columns are for). 0, or -1 with why. */
/*
 * q->own: what each coordinate does of its own in the record. The shapes
 * from the low-level test are a little off, so pinv(Phi) puts a copy of
 * the driven mode's motion, some 1e-3 to 1e-2 of it, into every other
 * coordinate: a coordinate that moves by that leak alone is still (its
 * terms would be columns of the driven mode's own, which the fit cannot
 * tell from its direct cubic: with the cubic in modal space, so that the
 * bursts excite their mode alone, they made p2^3 in mode 1's equation
 * 2e14). The leak is linear in the driven mode's p'', p' and p; what is
 * left of p_c'' once its least-squares fit on those is taken off is the
 * coordinate's own motion.
 */
static void own_motion(fit_rec *q, size_t nr)
{
	size_t d = 0, ns = q->ns;

	for (size_t c = 1; c < nr; c++)
		if (q->rms[c] > q->rms[d])
			d = c;
	for (size_t c = 0; c < nr; c++) {
		gsl_matrix *X, *cov;
		gsl_vector *y, *b;
		gsl_multifit_linear_workspace *w;
		double chisq = 0;

		q->own[c] = q->rms[c];
		if (c == d || ns < 8)
			continue;
		X = gsl_matrix_alloc(ns, 3);
		y = gsl_vector_alloc(ns);
		b = gsl_vector_alloc(3);
		cov = gsl_matrix_alloc(3, 3);
		w = gsl_multifit_linear_alloc(ns, 3);
		for (size_t k = 0; k < ns; k++) {
			gsl_matrix_set(X, k, 0, q->pdd[k * nr + d]);
			gsl_matrix_set(X, k, 1, q->pd[k * nr + d]);
			gsl_matrix_set(X, k, 2, q->p[k * nr + d]);
			gsl_vector_set(y, k, q->pdd[k * nr + c]);
		}
		if (gsl_multifit_linear(X, y, b, cov, &chisq, w) == GSL_SUCCESS)
			q->own[c] = sqrt(chisq / (double)ns);
		gsl_multifit_linear_free(w);
		gsl_matrix_free(cov);
		gsl_vector_free(b);
		gsl_vector_free(y);
		gsl_matrix_free(X);
	}
}

static int rec_of(const fit_cols *fc, const modal_acq *a, fit_rec *q, char *why, size_t size)
{
	size_t ns = a->n, n = (size_t)fc->n, nr = (size_t)fc->nr;
	double pinv[MODAL_MAXDOF * MODAL_MAXDOF], dt = (double)a->every * LAB_DT;
	double *x, *qa, *s0, *s1, *s2, *s3;
	const char *err = NULL;
	int rc = 0;

	memset(q, 0, sizeof *q);
	if (ns < MF_MIN_SAMPLES) {
		snprintf(why, size, "a decay has %zu samples, fewer than %d", ns, MF_MIN_SAMPLES);
		return -1;
	}
	mf_pinv(fc->phi, n, nr, pinv, &err); /* cols_of checked it */
	q->ns = ns;
	q->p = xmalloc(ns * nr * sizeof *q->p);
	q->pd = xmalloc(ns * nr * sizeof *q->pd);
	q->pdd = xmalloc(ns * nr * sizeof *q->pdd);
	q->fm = xmalloc(ns * nr * sizeof *q->fm);
	x = xmalloc(ns * n * sizeof *x);
	qa = xmalloc(ns * nr * sizeof *qa);
	s0 = xmalloc(ns * sizeof *s0);
	s1 = xmalloc(ns * sizeof *s1);
	s2 = xmalloc(ns * sizeof *s2);
	s3 = xmalloc(ns * sizeof *s3);
	for (size_t k = 0; k < ns; k++)
		for (size_t i = 0; i < n; i++)
			x[k * n + i] = a->a[i][k];
	mf_apply(pinv, nr, n, x, ns, qa);
	for (size_t c = 0; c < nr && rc == 0; c++) {
		double s = 0;

		for (size_t k = 0; k < ns; k++) {
			s0[k] = qa[k * nr + c];
			s += s0[k] * s0[k];
		}
		q->rms[c] = sqrt(s / (double)ns);
		if (mf_integrate(s0, ns, dt, MODAL_FIT_DRIFT, s3, s2, s1, &err)) {
			snprintf(why, size, "%s", err);
			rc = -1;
			break;
		}
		for (size_t k = 0; k < ns; k++) {
			q->pdd[k * nr + c] = s3[k];
			q->pd[k * nr + c] = s2[k];
			q->p[k * nr + c] = s1[k];
		}
	}
	if (rc == 0)
		own_motion(q, nr);
	for (size_t k = 0; k < ns; k++)
		for (size_t i = 0; i < n; i++)
			x[k * n + i] = a->f[i][k];
	mf_modal_force(fc->phi, n, nr, x, ns, q->fm);
	free(x), free(qa), free(s0), free(s1), free(s2), free(s3);
	if (rc)
		rec_free(q);
	return rc;
}

/* The stacked fit's columns at most: c, k, the terms, each record's drift. */
enum { STACK_MAX_COLS = 2 + MF_MAX_TERMS + MODAL_MAXDOF * (MF_MAX_DRIFT + 3 + 3) };

/* Legendre P_d(u): the drift columns, well scaled on [-1, 1]. */
static double legendre(int d, double u)
{
	double p0 = 1, p1 = u;

	if (d == 0)
		return 1;
	for (int k = 1; k < d; k++) {
		double p2 = ((2 * k + 1) * u * p1 - k * p0) / (k + 1);

		p0 = p1;
		p1 = p2;
	}
	return p1;
}

/*
 * Column rcol's eq (5) over the stacked records: unknowns c, k, the terms'
 * A, each record's drift and, in a record driven through another mode d,
 * three leak columns p_d'', p_d', p_d over that record's rows: the shapes'
 * error puts a multiple of p_d into p_r, which eq (5) of mode r cannot
 * explain and which otherwise bent the terms (p3^3 37 % off, cross terms
 * tens of times, with a 256 s low-level test). fit gets c, k, A, rms, rel, cond, rank; se[j]
 * the standard error of A[j] (the residual's rms times the root of the
 * diagonal of (X^T X)^-1: what the readings fix it to). A rank below the
 * columns: -1, fit->singular the column most in the null vector (0 c, 1 k,
 * 2 + j term j, past them a drift column).
 */
static int stacked_fit(const fit_rec *rec, int nrec, int nr, int rcol, double m_r,
		       const mf_term *terms, size_t nt, mf_fit *fit, double *se, double *vif)
{
	int nd = MODAL_FIT_DRIFT + 3;
	size_t N = 0, np = 2 + nt + (size_t)(nrec * nd), row = 0;
	gsl_matrix *X, *V;
	gsl_vector *y, *s, *work;
	double norm[STACK_MAX_COLS], sol[STACK_MAX_COLS];
	double smax, smin, ss = 0, ssy = 0;
	int rc = 0;

	int drv[MODAL_MAXDOF], lk[MODAL_MAXDOF];
	size_t nlk = 0, lk0;

	/* a record driven through another mode than r: that mode's p'', p'
	 * and p there, as columns of its own (the leak of its motion into
	 * p_r through the shapes' error: linear in it, to first order) */
	for (int q = 0; q < nrec; q++) {
		drv[q] = 0;
		for (int c = 1; c < nr; c++)
			if (rec[q].rms[c] > rec[q].rms[drv[q]])
				drv[q] = c;
		lk[q] = drv[q] != rcol ? (int)(nlk++) : -1;
		N += rec[q].ns;
	}
	lk0 = np;
	np += 3 * nlk;
	memset(fit, 0, sizeof *fit);
	fit->nterms = nt;
	fit->singular = -1;
	X = gsl_matrix_calloc(N, np);
	y = gsl_vector_alloc(N);
	for (int q = 0; q < nrec; q++) {
		const fit_rec *r = &rec[q];

		for (size_t k = 0; k < r->ns; k++, row++) {
			const double *pk = r->p + k * (size_t)nr;
			double u = r->ns > 1 ? 2.0 * (double)k / (double)(r->ns - 1) - 1 : 0;

			gsl_matrix_set(X, row, 0, r->pd[k * (size_t)nr + (size_t)rcol]);
			gsl_matrix_set(X, row, 1, pk[rcol]);
			for (size_t j = 0; j < nt; j++)
				gsl_matrix_set(X, row, 2 + j, mf_term_value(&terms[j], pk));
			for (int d = 0; d < nd; d++)
				gsl_matrix_set(X, row, 2 + nt + (size_t)(q * nd + d),
					       legendre(d, u));
			if (lk[q] >= 0) {
				size_t c0 = lk0 + 3 * (size_t)lk[q],
				       e = k * (size_t)nr + (size_t)drv[q];

				gsl_matrix_set(X, row, c0, r->pdd[e]);
				gsl_matrix_set(X, row, c0 + 1, r->pd[e]);
				gsl_matrix_set(X, row, c0 + 2, r->p[e]);
			}
			gsl_vector_set(y, row,
				       r->fm[k * (size_t)nr + (size_t)rcol] -
					   m_r * r->pdd[k * (size_t)nr + (size_t)rcol]);
		}
	}
	for (size_t j = 0; j < np; j++) {
		gsl_vector_view col = gsl_matrix_column(X, j);

		norm[j] = gsl_blas_dnrm2(&col.vector);
		if (norm[j] > 0)
			gsl_vector_scale(&col.vector, 1 / norm[j]);
	}
	V = gsl_matrix_alloc(np, np);
	s = gsl_vector_alloc(np);
	work = gsl_vector_alloc(np);
	/* X becomes U */
	if (gsl_linalg_SV_decomp(X, V, s, work) != GSL_SUCCESS) {
		snprintf(fit->why, sizeof fit->why, "the least-squares solution failed");
		rc = -2;
		goto out;
	}
	smax = gsl_vector_get(s, 0);
	smin = gsl_vector_get(s, np - 1);
	fit->cond = smin > 0 ? smax / smin : INFINITY;
	fit->rank = 0;
	for (size_t j = 0; j < np; j++)
		fit->rank += gsl_vector_get(s, j) > MF_RCOND * smax;
	if ((size_t)fit->rank < np) {
		double big = -1;

		/* the term most in the null vector; c, k or a drift column only
		 * when no term is in it at all */
		for (size_t j = 0; j < np; j++) {
			double v =
			    fabs(gsl_matrix_get(V, j, np - 1)) * (j >= 2 && j < 2 + nt ? 1e3 : 1);

			if (norm[j] == 0)
				v = INFINITY;
			if (v > big) {
				big = v;
				fit->singular = (int)j;
			}
		}
		rc = -1;
		goto out;
	}
	/* sol = V S^-1 U^T y, in the scaled columns */
	for (size_t j = 0; j < np; j++)
		sol[j] = 0;
	for (size_t c = 0; c < np; c++) {
		gsl_vector_view uc = gsl_matrix_column(X, c);
		double d;

		gsl_blas_ddot(&uc.vector, y, &d);
		d /= gsl_vector_get(s, c);
		for (size_t j = 0; j < np; j++)
			sol[j] += gsl_matrix_get(V, j, c) * d;
	}
	fit->c = sol[0] / norm[0];
	fit->k = sol[1] / norm[1];
	for (size_t j = 0; j < nt; j++)
		fit->A[j] = sol[2 + j] / norm[2 + j];
	/* the residual in the readings' own units */
	row = 0;
	for (int q = 0; q < nrec; q++) {
		const fit_rec *r = &rec[q];

		for (size_t k = 0; k < r->ns; k++, row++) {
			const double *pk = r->p + k * (size_t)nr;
			double u = r->ns > 1 ? 2.0 * (double)k / (double)(r->ns - 1) - 1 : 0;
			double t = gsl_vector_get(y, row),
			       e = t - fit->c * r->pd[k * (size_t)nr + (size_t)rcol] -
				   fit->k * pk[rcol];

			for (size_t j = 0; j < nt; j++)
				e -= fit->A[j] * mf_term_value(&terms[j], pk);
			for (int d = 0; d < nd; d++)
				e -= sol[2 + nt + (size_t)(q * nd + d)] /
				     norm[2 + nt + (size_t)(q * nd + d)] * legendre(d, u);
			if (lk[q] >= 0) {
				size_t c0 = lk0 + 3 * (size_t)lk[q],
				       g = k * (size_t)nr + (size_t)drv[q];

				e -= sol[c0] / norm[c0] * r->pdd[g] +
				     sol[c0 + 1] / norm[c0 + 1] * r->pd[g] +
				     sol[c0 + 2] / norm[c0 + 2] * r->p[g];
			}
			ss += e * e;
			ssy += t * t;
		}
	}
	fit->rms = sqrt(ss / (double)N);
	fit->rel = ssy > 0 ? sqrt(ss / ssy) : 0;
	for (size_t j = 0; j < nt; j++) {
		double v = 0;

		for (size_t c = 0; c < np; c++) {
			double e = gsl_matrix_get(V, 2 + j, c) / gsl_vector_get(s, c);

			v += e * e;
		}
		se[j] = fit->rms * sqrt(v) / norm[2 + j];
		if (vif)
			vif[j] = v;
	}
out:
	gsl_vector_free(work);
	gsl_vector_free(s);
	gsl_matrix_free(V);
	gsl_vector_free(y);
	gsl_matrix_free(X);
	return rc;
}

/* Does mode column c move in record q: its modal acceleration above
 * MODAL_FIT_STILL of the record's liveliest mode, and with noise above
 * MODAL_DECAY_FLOOR times the accelerometers' floor. */
static int moves(const lab_model *m, const fit_rec *q, int nr, int c)
{
	double big = 0;
	int noisy = m->p[MODAL_IDEAL] == 0 && m->p[MODAL_NOISE] != 0;

	for (int j = 0; j < nr; j++)
		big = fmax(big, q->rms[j]);
	return q->own[c] > 0 && q->own[c] >= MODAL_FIT_STILL * big &&
	       (!noisy || q->own[c] >= MODAL_DECAY_FLOOR * MODAL_NOISE_A);
}

/* Mode r's equation over the stacked records, under the columns fc. */
static void fit_mode(const lab_model *m, const fit_cols *fc, const fit_rec *all_rec, int nrec,
		     int r, modal_fitted *f)
{
	fit_rec use[MODAL_MAXDOF];
	const fit_rec *rec;
	int nr = fc->nr, rcol = -1, nf = 0, flex[MODAL_MAXDOF];
	mf_term terms[MF_MAX_TERMS];
	double se[MF_MAX_TERMS], vif[MF_MAX_TERMS];
	size_t nt = 0;

	for (int c = 0; c < nr; c++)
		if (fc->col_mode[c] == r)
			rcol = c;
	f->m = m->found.m[r];
	if (rcol < 0 || !(f->m > 0) || !isfinite(f->m)) {
		fit_fail(f, "mode %d has no modal mass from the low-level test", r + 1);
		return;
	}
	/* the rows: the decays in which mode r moves. In the others its p is
	 * what the low-level shapes' small errors leak into it from the modes
	 * that do move, and its equation there would be fitted to that leak */
	{
		int k = 0;

		for (int q = 0; q < nrec; q++)
			if (moves(m, &all_rec[q], nr, rcol))
				use[k++] = all_rec[q];
		rec = use;
		nrec = k;
	}
	/* the modes that move in some decay carry terms; the others are
	 * named (their terms would be columns of rounding) */
	for (int j = 0; j < fc->nf; j++) {
		int c = fc->flex[j], any = 0;

		for (int q = 0; q < nrec; q++)
			any |= moves(m, &rec[q], nr, c);
		if (any || c == rcol)
			flex[nf++] = c;
		else if (strlen(f->still) + 8 < sizeof f->still)
			sprintf(f->still + strlen(f->still), "%s%d", *f->still ? ", " : "",
				fc->col_mode[c] + 1);
	}
	if (nf > 0) {
		mf_term all[MF_MAX_TERMS];
		const char *err = NULL;
		int got =
		    mf_basis((size_t)nf, MODAL_FIT_DEG, MODAL_FIT_DEG, all, MF_MAX_TERMS, &err);

		if (got < 0) {
			fit_fail(f, "%s", err);
			return;
		}
		/* a term is identifiable only from a decay in which all its
		 * modes move: a product with a mode at rest there is rounding */
		for (int j = 0; j < got; j++) {
			mf_term t = all[j];
			int ok = 0;
			char name[32];
			mf_term named;

			t.s = flex[t.s];
			if (t.j > 0)
				t.t = flex[t.t];
			for (int q = 0; q < nrec; q++)
				ok |= moves(m, &rec[q], nr, t.s) &&
				      (t.j == 0 || moves(m, &rec[q], nr, t.t));
			if (ok) {
				terms[nt++] = t;
				continue;
			}
			term_in_modes(&t, fc->col_mode, &named);
			mf_term_name(&named, name, sizeof name);
			if (strlen(f->dropped) + strlen(name) + 3 < sizeof f->dropped)
				sprintf(f->dropped + strlen(f->dropped), "%s%s",
					*f->dropped ? ", " : "", name);
		}
	}
	/* a term the readings cannot identify is dropped and the fit made
	 * again, as often as one is found */
	for (;;) {
		int rc = stacked_fit(rec, nrec, nr, rcol, f->m, terms, nt, &f->fit, se, vif);
		int j0 = f->fit.singular - 2;

		if (rc == 0)
			break;
		if (rc == -1 && j0 >= 0 && (size_t)j0 < nt) {
			mf_term named;
			char name[32];

			term_in_modes(&terms[j0], fc->col_mode, &named);
			mf_term_name(&named, name, sizeof name);
			if (strlen(f->dropped) + strlen(name) + 3 < sizeof f->dropped)
				sprintf(f->dropped + strlen(f->dropped), "%s%s",
					*f->dropped ? ", " : "", name);
			memmove(&terms[j0], &terms[j0 + 1], (nt - (size_t)j0 - 1) * sizeof *terms);
			nt--;
			continue;
		}
		if (rc == -1)
			fit_fail(f,
				 "the fit is singular: %s cannot be identified from these readings",
				 f->fit.singular == 0   ? "the damping c (p' of the mode)"
				 : f->fit.singular == 1 ? "the stiffness k (p of the mode)"
							: "a decay's drift");
		else
			fit_fail(f, "%s", f->fit.why);
		return;
	}
	for (size_t j = 0; j < nt; j++)
		term_in_modes(&terms[j], fc->col_mode, &f->terms[j]);
	f->valid = 1;
	if (*f->dropped || *f->still) {
		/* copies: gcc cannot see that why and the two lists never meet */
		char still[sizeof f->still], dropped[sizeof f->dropped];

		memcpy(still, f->still, sizeof still);
		memcpy(dropped, f->dropped, sizeof dropped);
		snprintf(f->why, sizeof f->why, "%s%s%s%s%s",
			 *still ? "not moving in any decay, without terms: mode " : "", still,
			 *still && *dropped ? "; " : "",
			 *dropped ? "not identifiable from these decays, dropped: " : "", dropped);
	}
}

/* The rigid mode substituted (rigid mass or masssupport): phi_rb = [1, 1,
 * 1], m the total mass, and with masssupport the supports' stiffness and
 * damping summed. Not fitted. */
static void substitute(const lab_model *m, double mass_err, modal_fitted *f)
{
	const modal_struct *st = modal_model_structure(m->mm);
	int rigid = (int)m->p[MODAL_RIGID];

	for (int i = 0; i < modal_ndof(m); i++)
		f->m += st->M[i][i];
	f->m *= 1 + mass_err;
	if (rigid == MODAL_RB_MASSSUPPORT && st->kase == MODAL_SUPPORTED) {
		f->fit.k = 2 * m->p[MODAL_KS];
		f->fit.c = 2 * m->p[MODAL_CS];
	}
	f->valid = 1;
	f->substituted = 1;
	f->fit.singular = -1;
	snprintf(f->why, sizeof f->why,
		 "substituted (rigid %s): m = %.4g kg, k = %g N/m, c = %g N*s/m, not fitted",
		 modal_params[MODAL_RIGID].choices[rigid], f->m, f->fit.k, f->fit.c);
}

void modal_refit(lab_model *m)
{
	const modal_struct *st = modal_model_structure(m->mm);
	int kept = (int)m->p[MODAL_MODES], rigid = (int)m->p[MODAL_RIGID], nrec = 0, cols_ok;
	double mass_err = 0;
	fit_cols fc;
	fit_rec rec[MODAL_MAXDOF];
	char why[256] = "", rwhy[256] = "";

	/* the mass estimate's error: drawn from the session's seed (a stream
	 * of its own), the same at every refit */
	if (m->p[MODAL_IDEAL] == 0) {
		gsl_rng *g = noise_new(m->seed, 3);

		mass_err = noise_uniform(g, MODAL_MASS_ERR);
		noise_free(g);
	}
	cols_ok = cols_of(m, &fc, why, sizeof why) == 0;
	/* the records: the decays of the modes the fit's columns stand for
	 * (a decay of a mode left out would be aliased onto the kept ones) */
	for (int c = 0; cols_ok && c < fc.nr; c++) {
		const modal_decay *d = &m->decay[fc.col_mode[c]];

		if (!d->valid)
			continue;
		if (rec_of(&fc, &d->rec, &rec[nrec], rwhy, sizeof rwhy) == 0)
			nrec++;
	}
	for (int r = 0; r < MODAL_MAXDOF; r++) {
		modal_fitted *f = &m->fitted[r];

		memset(f, 0, sizeof *f);
		if (!m->decay[r].valid || r >= modal_ndof(m))
			continue;
		f->mode = r;
		f->kept = kept;
		f->rigid = rigid;
		if (r >= kept)
			fit_fail(f, "mode %d is not among the %d modes kept (modes %d)", r + 1,
				 kept, kept);
		else if (st->rigid && r == 0 && rigid == MODAL_RB_NEGLECT)
			fit_fail(f, "the rigid mode is neglected (rigid neglect): it has no fit");
		else if (st->rigid && r == 0 && rigid != MODAL_RB_IDENTIFY)
			substitute(m, mass_err, f);
		else if (!cols_ok)
			fit_fail(f, "%s", why);
		else if (*rwhy)
			fit_fail(f, "%s", rwhy);
		else
			fit_mode(m, &fc, rec, nrec, r, f);
	}
	for (int q = 0; q < nrec; q++)
		rec_free(&rec[q]);
}

/* Mode q's fit into a reading, its fields named fit<q>_... (labs/modal.h,
 * "kind burst"). */
static void put_fit(const lab_model *m, int q, lab_reading *r)
{
	const modal_fitted *f = &m->fitted[q];
	char name[64], word[32];

#define FIELD(what) (snprintf(name, sizeof name, "fit%d_%s", q + 1, (what)), name)
	reading_num(r, FIELD("ok"), f->valid);
	if (!f->valid || f->substituted)
		reading_text(r, FIELD("why"), f->why);
	if (*f->dropped)
		reading_text(r, FIELD("dropped"), f->dropped);
	if (f->valid && !f->substituted && mass_poor(m, q))
		reading_num(r, FIELD("mass_poor"), 1);
	if (!f->valid)
		return;
	reading_num(r, FIELD("m"), f->m);
	reading_num(r, FIELD("c"), f->fit.c);
	reading_num(r, FIELD("k"), f->fit.k);
	reading_num(r, FIELD("residual"), f->fit.rms);
	reading_num(r, FIELD("rel"), f->fit.rel);
	reading_num(r, FIELD("nterms"), (double)f->fit.nterms);
	for (size_t j = 0; j < f->fit.nterms; j++) {
		snprintf(name, sizeof name, "fit%d_term%zu_coef", q + 1, j + 1);
		reading_num(r, name, f->fit.A[j]);
		snprintf(name, sizeof name, "fit%d_term%zu", q + 1, j + 1);
		mf_term_name(&f->terms[j], word, sizeof word);
		reading_text(r, name, word);
	}
#undef FIELD
}

void modal_burst_record(const lab_model *m, lab_reading *r, strbuf *out)
{
	int k = m->task_mode;
	const modal_decay *d = &m->decay[k];
	const modal_fitted *f = &m->fitted[k];
	const modal_acq *a = &d->rec;
	char name[64];

	if (!d->valid) {
		sb_add(out, "no burst has left a decay");
		return;
	}
	reading_num(r, "mode", k + 1);
	reading_num(r, "burst_hz", d->hz);
	reading_num(r, "burst_level", d->level);
	reading_num(r, "burst_s", d->seconds);
	for (int i = 0; i < a->nch; i++) {
		snprintf(name, sizeof name, "force%d", i + 1);
		reading_num(r, name, d->force[i]);
	}
	reading_num(r, "clipped", d->clipped);
	reading_num(r, "stroke_mm", a->peak_stroke * 1e3);
	reading_num(r, "decay_s", (double)a->n * (double)a->every * LAB_DT);
	reading_num(r, "modes_kept", m->p[MODAL_MODES]);
	/* the fit of every mode that has a decay, as the decays recorded so
	 * far give it: each mode's equation is fitted from all of them, so the
	 * burst of mode 3 moves mode 2's fit too, and the last reading holds
	 * them all (a mode not kept, or neglected, says why it has none) */
	for (int q = 0; q < modal_ndof(m); q++)
		if (m->decay[q].valid)
			put_fit(m, q, r);
	{
		const char *cols[1 + 2 * MODAL_NSHAKERS];
		char names[2 * MODAL_NSHAKERS][16];
		int nc = 0;
		lab_trace *t;
		double row[1 + 2 * MODAL_NSHAKERS];

		cols[nc++] = "t_s";
		for (int i = 0; i < a->nch; i++) {
			snprintf(names[i], sizeof names[i], "f%d", i + 1);
			cols[nc++] = names[i];
		}
		for (int i = 0; i < a->nch; i++) {
			snprintf(names[a->nch + i], sizeof names[0], "a%d", i + 1);
			cols[nc++] = names[a->nch + i];
		}
		t = trace_new("decay", (size_t)nc, cols);
		for (size_t s = 0; s < a->n; s++) {
			row[0] = (double)(a->t0 + (long)s * a->every - d->stop_tick) * LAB_DT;
			for (int i = 0; i < a->nch; i++) {
				row[1 + i] = a->f[i][s];
				row[1 + a->nch + i] = a->a[i][s];
			}
			trace_push(t, row);
		}
		reading_add_trace(r, t);
	}
	if (f->valid && !f->substituted)
		sb_printf(out,
			  "burst of mode %d: k %.6g N/m, c %.4g N*s/m, %zu terms, residual %.3g N",
			  k + 1, f->fit.k, f->fit.c, f->fit.nterms, f->fit.rms);
	else
		sb_printf(out, "burst of mode %d: %s", k + 1, f->why);
}
