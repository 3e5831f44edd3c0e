/*
 * labs/modal_stepped.c - the stepped-sine test
 * (labs/modal.md, "Procedure").
 *
 * stepped FROM TO POINTS LEVEL: each shaker in turn, at each frequency of
 * a grid of lines k df, a sine of LEVEL N rms; the response settles, then
 * every force gauge and accelerometer is read over whole periods by a
 * least-squares fit of a sine (which, over whole periods, is the DFT at
 * that frequency, and is not spoilt when a period is not a whole number
 * of samples). The sweep keeps the sine's phase continuous from one
 * frequency to the next, so what must settle is only the change; and it
 * is read again, block after block, until two readings agree to
 * MODAL_STEP_TOL, as a stepped-sine controller's convergence test does: a
 * fixed settling of 3 s left 0.8 % of the change in H at a 5 % mode's
 * peak, and more at lighter damping, where the settling takes longer
 * (1 / (zeta w), 4 s at 1 % and 4 Hz). At the
 * end H = A F^-1 line by line, and the modes are found as the random
 * test's are (labs/modal_lowlevel.c, modal_find_modes), the grid its own
 * zoom.
 */
#include "modal_bench.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MODAL_STEP_SETTLE 1.0  /* s: stepped, the settling at each frequency at least */
#define MODAL_STEP_CYCLES 8.0  /* and at least this many periods, measured as many */
#define MODAL_STEP_MIN_S  1.0  /* s: stepped, the measurement at least (whole periods) */
#define MODAL_STEP_MAXPTS 2000 /* stepped: points at most */
/* a point is read until two readings in a row agree to this part of the
 * largest channel's, its forces and its accelerations alike ... */
#define MODAL_STEP_TOL 3e-4
/* ... or this many readings have been taken at it */
#define MODAL_STEP_TRIES 64
/* a channel's reading agrees with the last within this many standard
 * errors of their difference */
#define MODAL_STEP_SIGMA 4.0

/* ------------------------------------------------------------- stepped */

/* The stepped test's state, in the task's fields: phase counts
 * (shaker * points + point) * 2 + (0 settling, 1 measuring). Its grid and
 * phasors live here between steps. */
struct stepped_run {
	int points, k0;
	double df, level;
	double phase;          /* rad: the sine's phase now, kept continuous */
	double complex *F, *A; /* points x shakers(driven) x channel */
	int tries;             /* readings taken at the point under way */
	int unsettled;         /* points left still moving */
	long t_start;          /* the test's first tick */
	double left;           /* s: what the points not yet begun take at least */
};
typedef struct stepped_run stepped_run;

static stepped_run *sr_of(lab_model *m)
{
	return m->ll_stepped;
}

void modal_lowlevel_free(lab_model *m)
{
	if (m->ll_stepped) {
		free(m->ll_stepped->F);
		free(m->ll_stepped->A);
		free(m->ll_stepped);
		m->ll_stepped = NULL;
	}
}

static double step_hz(const stepped_run *sr, int p)
{
	return (sr->k0 + p) * sr->df;
}

static long settle_ticks(double hz)
{
	return lround(fmax(MODAL_STEP_SETTLE, MODAL_STEP_CYCLES / hz) * LAB_TICKS_PER_S);
}

/* Whole periods of at least MODAL_STEP_MIN_S and MODAL_STEP_CYCLES. */
static double measure_s(double hz)
{
	double per = ceil(fmax(MODAL_STEP_MIN_S * hz, MODAL_STEP_CYCLES));

	return per / hz;
}

/* A point's time at least: its settling and two readings. */
static double point_min_s(double hz)
{
	return (double)settle_ticks(hz) / LAB_TICKS_PER_S + 2 * measure_s(hz);
}

/* Drives shaker c at hz, phase-continuous with the sine it had. */
static void step_drive(lab_model *m, stepped_run *sr, int c, double hz, double prev_hz)
{
	double t = (double)m->sig.tick / LAB_TICKS_PER_S, gain, lead;

	sr->phase = fmod(sr->phase + 2 * M_PI * (prev_hz - hz) * t, 2 * M_PI);
	if (prev_hz == 0)
		sr->phase = -2 * M_PI * hz * t;
	modal_shaker_gain(m, hz, &gain, &lead);
	modal_model_sine(m->mm, c, hz, M_SQRT2 * sr->level * gain, sr->phase + lead,
			 &(char *){ NULL });
}

int modal_act_stepped(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double from, to, pts, level, fs = m->p[MODAL_FS], total = 0, df;
	int nch = modal_ndof(m), k0;
	stepped_run *sr;

	if (argc != 4) {
		*cause = xstrdup("stepped takes FROM_HZ TO_HZ POINTS LEVEL");
		return -1;
	}
	if (modal_number("stepped's FROM_HZ", argv[0], &from, cause) ||
	    modal_number("stepped's TO_HZ", argv[1], &to, cause) ||
	    modal_number("stepped's POINTS", argv[2], &pts, cause) ||
	    modal_number("stepped's LEVEL", argv[3], &level, cause))
		return -1;
	if (!(from > 0) || !(to > from) || to > fs / 4) {
		*cause = xasprintf("stepped: 0 < FROM_HZ < TO_HZ <= %g Hz (a quarter of fs), not "
				   "%s to %s",
				   fs / 4, argv[0], argv[1]);
		return -1;
	}
	if (pts != floor(pts) || pts < 8 || pts > MODAL_STEP_MAXPTS) {
		*cause = xasprintf("stepped: POINTS is a whole number from 8 to %d, not %s",
				   MODAL_STEP_MAXPTS, argv[2]);
		return -1;
	}
	if (!(level > 0) || level > 20) {
		*cause = xasprintf("stepped: LEVEL from above 0 to 20 N rms, not %s", argv[3]);
		return -1;
	}
	/* the grid of lines k df, its last at TO, its first nearest FROM */
	df = (to - from) / (pts - 1);
	k0 = (int)lround(from / df);
	df = to / (k0 + pts - 1);
	for (int p = 0; p < (int)pts; p++) {
		double hz = (k0 + p) * df;

		total += point_min_s(hz) * nch;
	}
	if (total > MODAL_TEST_MAX_S) {
		*cause = xasprintf("stepped: %g points on %d shakers would take %.0f s, past the "
				   "%g s a test may: fewer points",
				   pts, nch, total, MODAL_TEST_MAX_S);
		return -1;
	}
	/* the stroke: the worst mass's response to one shaker's sine at the
	 * grid's frequencies */
	{
		const modal_struct *s = modal_model_structure(m->mm);
		double worst = 0;

		for (int p = 0; p < (int)pts; p++) {
			double hz = (k0 + p) * df, g, lead;
			double complex X[3][3];

			modal_receptance(s, 2 * M_PI * hz, X);
			modal_shaker_gain(m, hz, &g, &lead);
			for (int i = 0; i < nch; i++)
				for (int j = 0; j < nch; j++)
					worst = fmax(worst, cabs(X[i][j]) * g * M_SQRT2);
		}
		if (level * worst > MODAL_STROKE) {
			*cause = xasprintf(
			    "stepped: %g N rms would move a mass %.1f mm at a "
			    "resonance, past the shakers' %g mm stroke: at most %.3g N",
			    level, 1e3 * level * worst, 1e3 * MODAL_STROKE, MODAL_STROKE / worst);
			return -1;
		}
	}
	sr = xcalloc(1, sizeof *sr);
	sr->points = (int)pts;
	sr->k0 = k0;
	sr->df = df;
	sr->level = level;
	sr->F = xcalloc((size_t)(sr->points * nch * nch), sizeof *sr->F);
	sr->A = xcalloc((size_t)(sr->points * nch * nch), sizeof *sr->A);
	modal_lowlevel_free(m);
	m->ll_stepped = sr;
	modal_shakers_off(m, cause);
	m->task = MODAL_TASK_STEPPED;
	m->task_level = level;
	m->task_s = total;
	m->phase = 0;
	sr->t_start = m->sig.tick;
	sr->left = total;
	step_drive(m, sr, 0, step_hz(sr, 0), 0);
	m->task_end = m->sig.tick + settle_ticks(step_hz(sr, 0));
	sb_printf(out,
		  "stepped: %d points from %.4g to %g Hz (df %.4g Hz), each shaker in turn at "
		  "%g N rms: %.0f s at least (each point read until two readings agree)",
		  sr->points, step_hz(sr, 0), to, df, level, total);
	return 0;
}

/* The phasor of x over n samples at hz (sample k at tk0 + k / fs s): the
 * least-squares a cos + b sin + c, as a - j b (the sine's amplitude and
 * phase as a complex number on cos(w t)); *sd its standard error, from
 * the fit's residual (a and b each have variance s^2 2 / n). */
static double complex phasor(const double *x, size_t n, double hz, double t0, double fs, double *sd)
{
	double res = 0;
	double S[3][4] = { { 0 } }, v[3] = { 0 };

	for (size_t k = 0; k < n; k++) {
		double w = 2 * M_PI * hz * (t0 + (double)k / fs), b[3] = { cos(w), sin(w), 1 };

		for (int a = 0; a < 3; a++) {
			for (int c = 0; c < 3; c++)
				S[a][c] += b[a] * b[c];
			S[a][3] += b[a] * x[k];
		}
	}
	for (int c = 0; c < 3; c++)
		for (int r = c + 1; r < 3; r++) {
			double q = S[c][c] != 0 ? S[r][c] / S[c][c] : 0;

			for (int j = 0; j < 4; j++)
				S[r][j] -= q * S[c][j];
		}
	for (int c = 2; c >= 0; c--) {
		double s = S[c][3];

		for (int j = c + 1; j < 3; j++)
			s -= S[c][j] * v[j];
		v[c] = S[c][c] != 0 ? s / S[c][c] : 0;
	}
	for (size_t k = 0; k < n; k++) {
		double w = 2 * M_PI * hz * (t0 + (double)k / fs);
		double e = x[k] - v[0] * cos(w) - v[1] * sin(w) - v[2];

		res += e * e;
	}
	*sd = n > 3 ? sqrt(res / (double)(n - 3) * 4 / (double)n) : 0;
	return v[0] - I * v[1];
}

static int end_stepped(lab_model *m)
{
	stepped_run *sr = sr_of(m);
	int nch = modal_ndof(m), P = sr->points;
	modal_found fd;
	frf_matrix *f = &fd.frf;
	const char *why = NULL;

	memset(&fd, 0, sizeof fd);
	fd.stepped = 1;
	fd.level = sr->level;
	fd.seconds = (double)(m->sig.tick - sr->t_start) / LAB_TICKS_PER_S;
	if (sr->unsettled)
		modal_tell(m,
			   "stepped: %d of %d points were still moving when their readings "
			   "(%d at most) or the test's %g s ran out: their H is as the last "
			   "reading left it",
			   sr->unsettled, P * nch, MODAL_STEP_TRIES, MODAL_TEST_MAX_S);
	f->ni = f->no = (size_t)nch;
	f->nline = (size_t)(sr->k0 + P);
	f->nfft = 2 * (f->nline - 1);
	f->nseg = 1;
	f->df = sr->df;
	f->fs = m->p[MODAL_FS];
	f->H = xmalloc(f->nline * f->no * f->ni * sizeof *f->H);
	f->coh = xmalloc(f->nline * f->no * sizeof *f->coh);
	f->coh_ord = xmalloc(f->nline * f->no * f->ni * sizeof *f->coh_ord);
	f->gff = xcalloc(f->nline * f->ni, sizeof *f->gff);
	f->gxx = xcalloc(f->nline * f->no, sizeof *f->gxx);
	for (size_t e = 0; e < f->nline * f->no * f->ni; e++)
		f->H[e] = NAN, f->coh_ord[e] = NAN;
	/* a stepped sine has no averages: its coherence is not measured (NAN) */
	for (size_t e = 0; e < f->nline * f->no; e++)
		f->coh[e] = NAN;
	/* H = A F^-1 line by line, F the forces each shaker's run gave (its
	 * own gauge and the others', near 0), A the accelerations */
	for (int p = 0; p < P; p++) {
		double complex Fm[3][3], Am[3][3], Xi[3][3];
		modal_struct s = { 0 };
		size_t k = (size_t)(sr->k0 + p);

		for (int c = 0; c < nch; c++)
			for (int ch = 0; ch < nch; ch++) {
				Fm[ch][c] = sr->F[(p * nch + c) * nch + ch];
				Am[ch][c] = sr->A[(p * nch + c) * nch + ch];
			}
		/* F^-1 by the receptance solver on K = Re F, C w = Im F */
		s.n = nch;
		for (int i = 0; i < nch; i++)
			for (int j = 0; j < nch; j++) {
				s.K[i][j] = creal(Fm[i][j]);
				s.C[i][j] = cimag(Fm[i][j]);
			}
		modal_receptance(&s, 1, Xi);
		for (int o = 0; o < nch; o++)
			for (int i = 0; i < nch; i++) {
				double complex h = 0;

				for (int j = 0; j < nch; j++)
					h += Am[o][j] * Xi[j][i];
				f->H[(k * f->no + o) * f->ni + i] = h;
			}
	}
	m->task = MODAL_TASK_NONE;
	modal_shakers_off(m, &(char *){ NULL });
	m->acq.on = 0;
	modal_lowlevel_free(m);
	{
		frf_matrix *z = f; /* the stepped grid is its own zoom */

		if (modal_find_modes(m, &fd, z, &why)) {
			modal_tell(m, "stepped-sine test: no modes: %s", why ? why : "?");
			modal_found_free(&fd);
			return 0;
		}
	}
	modal_publish(m, &fd);
	return 0;
}

int modal_stepped_step(lab_model *m)
{
	stepped_run *sr = sr_of(m);
	int nch = modal_ndof(m), P = sr->points;
	int idx = m->phase / 2, c = idx / P, p = idx % P;
	double hz = step_hz(sr, p), fs = m->p[MODAL_FS];

	if (m->phase % 2 == 0) {
		/* settled: measure whole periods */
		size_t n = (size_t)lround(measure_s(hz) * fs);

		modal_acq_start(m, &m->acq, n);
		m->task_end = m->acq.t0 + (long)(n - 1) * m->acq.every + m->acq.lag;
		m->phase++;
		return 0;
	}
	{
		modal_acq *a = &m->acq;
		double t0 = (double)a->t0 / LAB_TICKS_PER_S, bF = 0, bA = 0, sF[3], sA[3];
		double complex *F = sr->F + (p * nch + c) * nch, *A = sr->A + (p * nch + c) * nch;
		double complex f[3], x[3];
		int moved = 0;

		for (int ch = 0; ch < nch; ch++) {
			f[ch] = phasor(a->f[ch], a->n, hz, t0, fs, &sF[ch]);
			x[ch] = phasor(a->a[ch], a->n, hz, t0, fs, &sA[ch]);
			bF = fmax(bF, cabs(f[ch]));
			bA = fmax(bA, cabs(x[ch]));
		}
		/* settled when no channel moved from the last reading by more
		 * than MODAL_STEP_TOL of the largest, or than its noise allows
		 * (MODAL_STEP_SIGMA standard errors of the difference of two
		 * readings): a noisy channel agrees to its noise, no better */
		for (int ch = 0; ch < nch; ch++) {
			moved = moved ||
				cabs(f[ch] - F[ch]) > fmax(MODAL_STEP_TOL * bF,
							   MODAL_STEP_SIGMA * M_SQRT2 * sF[ch]) ||
				cabs(x[ch] - A[ch]) >
				    fmax(MODAL_STEP_TOL * bA, MODAL_STEP_SIGMA * M_SQRT2 * sA[ch]);
			F[ch] = f[ch];
			A[ch] = x[ch];
		}
		a->on = 0;
		sr->tries++;
		sr->left -= point_min_s(hz) * (sr->tries == 1);
		/* not yet settled: another block of whole periods, at once, while
		 * the test's time allows what the points left must take */
		if ((sr->tries < 2 || moved) && sr->tries < MODAL_STEP_TRIES &&
		    (double)(m->sig.tick - sr->t_start) / LAB_TICKS_PER_S + measure_s(hz) +
			    sr->left <=
			MODAL_TEST_MAX_S) {
			size_t n = (size_t)lround(measure_s(hz) * fs);

			modal_acq_start(m, &m->acq, n);
			m->task_end = m->acq.t0 + (long)(n - 1) * m->acq.every + m->acq.lag;
			return 0;
		}
		sr->unsettled += moved;
		sr->tries = 0;
	}
	m->phase++;
	idx++;
	if (idx >= P * nch)
		return end_stepped(m);
	if (idx % P == 0) {
		modal_model_sine(m->mm, c, 0, 0, 0, &(char *){ NULL });
		c++;
		step_drive(m, sr, c, step_hz(sr, 0), 0);
	} else {
		step_drive(m, sr, c, step_hz(sr, idx % P), hz);
	}
	m->task_end = m->sig.tick + settle_ticks(step_hz(sr, idx % P));
	return 0;
}
