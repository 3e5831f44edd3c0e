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
/* A mode whose modal acceleration's rms in a decay is below this fraction
 * of the liveliest mode's (or, with noise, below MODAL_DECAY_FLOOR times
 * the accelerometers' floor) does not move in it: its terms in the basis
 * are columns of rounding or noise, which the fit's unit scaling would
 * otherwise weigh as if they were signal (they then take huge coefficients
 * and bend the others). The coupling of the physical spring moves a mode
 * that is not driven by 1e-4 of the driven one or more; rounding by 1e-15. */
#define MODAL_FIT_STILL 1e-8
/* Mass substitution's estimate of the total mass is off by up to this
 * fraction with ideal 0 (labs/modal.md, "Beyond the textbook"). */
#define MODAL_MASS_ERR 0.02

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
		scale = MODAL_STROKE / pred;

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
	m->task_end = m->burst.stop_tick < t0 + LAB_TICKS_PER_S ? m->burst.stop_tick
								  : t0 + LAB_TICKS_PER_S;
	modal_acq_start(m, &m->acq, (size_t)(LAB_TICKS_PER_S / modal_every(m)) + 2);
	if (m->burst.clipped) {
		modal_tell(m,
			   "burst: level %g N would drive mass %d to %.1f mm, past the shakers' "
			   "stroke of %g mm: the drive is clipped to %.3g N rms",
			   m->p[MODAL_LEVEL], big + 1, pred * 1e3, MODAL_STROKE * 1e3,
			   m->burst.level);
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

static void fit_tell(lab_model *m, int r)
{
	const modal_fitted *f = &m->fitted[r];
	char name[32];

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
			modal_tell(m,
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

int modal_burst_step(lab_model *m, char **cause)
{
	long now = m->sig.tick;

	if (m->phase == BURST_FORCING) {
		/* the burst's stroke so far (burst.rec holds only this figure) */
		m->burst.rec.peak_stroke = fmax(m->burst.rec.peak_stroke, m->acq.peak_stroke);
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
			modal_tell(m, "burst: a mass reached %.1f mm, past the shakers' stroke of %g mm",
				   m->burst.rec.peak_stroke * 1e3, MODAL_STROKE * 1e3);
		}
		/* the decay from the first sample after the stop: no force step
		 * in the record (NOTES-modal-fit.md) */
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

/* ---- The fit ---- */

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

/* The mode's decay fitted under the bench's modes and rigid now. */
static void fit_one(lab_model *m, int r, double mass_err, modal_fitted *f)
{
	const modal_decay *d = &m->decay[r];
	const modal_acq *a = &d->rec;
	const modal_struct *st = modal_model_structure(m->mm);
	int kept = (int)m->p[MODAL_MODES], rigid = (int)m->p[MODAL_RIGID];
	int has_rb = st->rigid, n = a->nch, nr = 0, nf = 0, rc = -1;
	int col_mode[MODAL_MAXDOF], flex[MODAL_MAXDOF];
	double phi[MODAL_MAXDOF * MODAL_MAXDOF], pinv[MODAL_MAXDOF * MODAL_MAXDOF];
	double dt = (double)a->every * LAB_DT, m_r;
	size_t ns = a->n, nt;
	mf_term terms[MF_MAX_TERMS];
	const char *why = NULL;
	double *x = NULL, *q = NULL, *p = NULL, *pd = NULL, *pdd = NULL, *fm = NULL, *fr = NULL;
	double *s1 = NULL, *s2 = NULL, *s3 = NULL, *s0 = NULL;

	memset(f, 0, sizeof *f);
	f->mode = r;
	f->kept = kept;
	f->rigid = rigid;
	if (r >= kept) {
		fit_fail(f, "mode %d is not among the %d modes kept (modes %d)", r + 1, kept, kept);
		return;
	}
	if (has_rb && r == 0 && rigid != MODAL_RB_IDENTIFY) {
		if (rigid == MODAL_RB_NEGLECT) {
			fit_fail(f, "the rigid mode is neglected (rigid neglect): it has no fit");
			return;
		}
		/* substituted: phi_rb = [1, 1, 1], m the total mass, and with
		 * masssupport the supports' stiffness and damping summed */
		for (int i = 0; i < n; i++)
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
		return;
	}
	if (kept > m->found.n) {
		fit_fail(f, "modes %d: the low-level test found %d", kept, m->found.n);
		return;
	}
	/* the fit's columns: modes 1..kept in order, the rigid mode's as the
	 * rigid setting says */
	for (int k = 0; k < kept; k++) {
		int sub = has_rb && k == 0 && rigid != MODAL_RB_IDENTIFY;

		if (sub && rigid == MODAL_RB_NEGLECT)
			continue;
		for (int i = 0; i < n; i++)
			phi[i * MODAL_MAXDOF + nr] = sub ? 1 : m->found.mode[k].shape[i];
		/* a substituted rigid mode has no nonlinear terms: the supports
		 * are linear, and phi_rb does not stretch the cubic */
		if (!sub)
			flex[nf++] = nr;
		col_mode[nr++] = k;
	}
	/* phi was written with a row stride of MODAL_MAXDOF: pack it n x nr */
	for (int i = 0; i < n; i++)
		for (int c = 0; c < nr; c++)
			phi[i * nr + c] = phi[i * MODAL_MAXDOF + c];
	if (ns < MF_MIN_SAMPLES) {
		fit_fail(f, "the decay has %zu samples, fewer than %d", ns, MF_MIN_SAMPLES);
		return;
	}
	if (mf_pinv(phi, (size_t)n, (size_t)nr, pinv, &why)) {
		fit_fail(f, "%s", why);
		return;
	}
	{
		int rcol = -1;

		for (int c = 0; c < nr; c++)
			if (col_mode[c] == r)
				rcol = c;
		m_r = m->found.m[r];
		f->m = m_r;
		x = xmalloc(ns * (size_t)n * sizeof *x);
		q = xmalloc(ns * (size_t)nr * sizeof *q);
		p = xmalloc(ns * (size_t)nr * sizeof *p);
		pd = xmalloc(ns * (size_t)nr * sizeof *pd);
		pdd = xmalloc(ns * (size_t)nr * sizeof *pdd);
		fm = xmalloc(ns * (size_t)nr * sizeof *fm);
		fr = xmalloc(ns * sizeof *fr);
		s0 = xmalloc(ns * sizeof *s0);
		s1 = xmalloc(ns * sizeof *s1);
		s2 = xmalloc(ns * sizeof *s2);
		s3 = xmalloc(ns * sizeof *s3);
		/* transform, then integrate each modal acceleration: both are
		 * linear, so the order gives the same p to rounding; this way
		 * round integrates the nr series the fit uses, and what the
		 * drift removal takes off is a polynomial in each modal
		 * coordinate, the quantity the fit's drift columns are for */
		for (size_t k = 0; k < ns; k++)
			for (int i = 0; i < n; i++)
				x[k * (size_t)n + (size_t)i] = a->a[i][k];
		mf_apply(pinv, (size_t)nr, (size_t)n, x, ns, q);
		for (int c = 0; c < nr; c++) {
			for (size_t k = 0; k < ns; k++)
				s0[k] = q[k * (size_t)nr + (size_t)c];
			if (mf_integrate(s0, ns, dt, MODAL_FIT_DRIFT, s3, s2, s1, &why)) {
				fit_fail(f, "%s", why);
				goto out;
			}
			for (size_t k = 0; k < ns; k++) {
				pdd[k * (size_t)nr + (size_t)c] = s3[k];
				pd[k * (size_t)nr + (size_t)c] = s2[k];
				p[k * (size_t)nr + (size_t)c] = s1[k];
			}
		}
		for (size_t k = 0; k < ns; k++)
			for (int i = 0; i < n; i++)
				x[k * (size_t)n + (size_t)i] = a->f[i][k];
		mf_modal_force(phi, (size_t)n, (size_t)nr, x, ns, fm);
		for (size_t k = 0; k < ns; k++)
			fr[k] = fm[k * (size_t)nr + (size_t)rcol];
		/* the modes that do not move in this decay: their terms are
		 * not in the basis (the fit says so) */
		{
			double rms[MODAL_MAXDOF] = { 0 }, big = 0, floor_a;
			int noisy = m->p[MODAL_IDEAL] == 0 && m->p[MODAL_NOISE] != 0, keep = 0;

			for (int c = 0; c < nr; c++) {
				for (size_t k = 0; k < ns; k++)
					rms[c] += q[k * (size_t)nr + (size_t)c] *
						  q[k * (size_t)nr + (size_t)c];
				rms[c] = sqrt(rms[c] / (double)ns);
				big = fmax(big, rms[c]);
			}
			floor_a = fmax(MODAL_FIT_STILL * big,
				       noisy ? MODAL_DECAY_FLOOR * MODAL_NOISE_A : 0);
			for (int j = 0; j < nf; j++) {
				int c = flex[j];

				if (rms[c] >= floor_a || c == rcol) {
					flex[keep++] = c;
				} else if (strlen(f->still) + 8 < sizeof f->still) {
					sprintf(f->still + strlen(f->still), "%s%d",
						*f->still ? ", " : "", col_mode[c] + 1);
				}
			}
			nf = keep;
		}
		/* eq (6)'s basis over the fit's flexible columns, degree 3 */
		if (nf > 0) {
			int got = mf_basis((size_t)nf, MODAL_FIT_DEG, MODAL_FIT_DEG, terms,
					   MF_MAX_TERMS, &why);

			if (got < 0) {
				fit_fail(f, "%s", why);
				goto out;
			}
			nt = (size_t)got;
			for (size_t j = 0; j < nt; j++) {
				terms[j].s = flex[terms[j].s];
				if (terms[j].j > 0)
					terms[j].t = flex[terms[j].t];
			}
		} else {
			nt = 0;
		}
		/* a term the readings cannot identify is dropped and the fit
		 * made again, as often as one is found */
		for (;;) {
			rc = mf_fit_mode(p, pd, pdd, fr, ns, (size_t)nr, (size_t)rcol, m_r, terms, nt,
					 MODAL_FIT_DRIFT + 2, &f->fit, &why);
			if (rc == 0)
				break;
			if (f->fit.singular >= 2 && (size_t)f->fit.singular < 2 + nt) {
				size_t j = (size_t)f->fit.singular - 2;
				mf_term named;
				char name[32];

				term_in_modes(&terms[j], col_mode, &named);
				mf_term_name(&named, name, sizeof name);
				if (strlen(f->dropped) + strlen(name) + 3 < sizeof f->dropped)
					sprintf(f->dropped + strlen(f->dropped), "%s%s",
						*f->dropped ? ", " : "", name);
				memmove(&terms[j], &terms[j + 1], (nt - j - 1) * sizeof *terms);
				nt--;
				continue;
			}
			fit_fail(f, "%s", *f->fit.why ? f->fit.why : why);
			goto out;
		}
		for (size_t j = 0; j < nt; j++)
			term_in_modes(&terms[j], col_mode, &f->terms[j]);
		f->valid = 1;
		if (*f->dropped || *f->still)
			snprintf(f->why, sizeof f->why, "%s%s%s%s%s",
				 *f->still ? "not moving in this decay, without terms: mode " : "",
				 f->still, *f->still && *f->dropped ? "; " : "",
				 *f->dropped ? "dropped as singular: " : "", f->dropped);
	}
out:
	free(x), free(q), free(p), free(pd), free(pdd), free(fm), free(fr);
	free(s0), free(s1), free(s2), free(s3);
}

void modal_refit(lab_model *m)
{
	double mass_err = 0;

	/* the mass estimate's error: drawn from the session's seed (a stream
	 * of its own), the same at every refit */
	if (m->p[MODAL_IDEAL] == 0) {
		gsl_rng *g = noise_new(m->seed, 3);

		mass_err = noise_uniform(g, MODAL_MASS_ERR);
		noise_free(g);
	}
	for (int r = 0; r < MODAL_MAXDOF; r++) {
		if (!m->decay[r].valid || r >= modal_ndof(m)) {
			memset(&m->fitted[r], 0, sizeof m->fitted[r]);
			continue;
		}
		fit_one(m, r, mass_err, &m->fitted[r]);
	}
}

void modal_burst_record(const lab_model *m, lab_reading *r, strbuf *out)
{
	int k = m->task_mode;
	const modal_decay *d = &m->decay[k];
	const modal_fitted *f = &m->fitted[k];
	const modal_acq *a = &d->rec;
	char name[64], word[32];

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
	reading_num(r, "fit_ok", f->valid);
	if (!f->valid || f->substituted)
		reading_text(r, "fit_why", f->why);
	if (*f->dropped)
		reading_text(r, "fit_dropped", f->dropped);
	reading_num(r, "modes_kept", m->p[MODAL_MODES]);
	if (f->valid) {
		reading_num(r, "fit_m", f->m);
		reading_num(r, "fit_c", f->fit.c);
		reading_num(r, "fit_k", f->fit.k);
		reading_num(r, "fit_residual", f->fit.rms);
		reading_num(r, "fit_rel", f->fit.rel);
		reading_num(r, "nterms", (double)f->fit.nterms);
		for (size_t j = 0; j < f->fit.nterms; j++) {
			snprintf(name, sizeof name, "term%zu_coef", j + 1);
			reading_num(r, name, f->fit.A[j]);
			snprintf(name, sizeof name, "term%zu", j + 1);
			mf_term_name(&f->terms[j], word, sizeof word);
			reading_text(r, name, word);
		}
	}
	{
		const char *cols[1 + 2 * MODAL_NSHAKERS];
		char names[2 * MODAL_NSHAKERS][8];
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
		sb_printf(out, "burst of mode %d: k %.6g N/m, c %.4g N*s/m, %zu terms, residual %.3g N",
			  k + 1, f->fit.k, f->fit.c, f->fit.nterms, f->fit.rms);
	else
		sb_printf(out, "burst of mode %d: %s", k + 1, f->why);
}
