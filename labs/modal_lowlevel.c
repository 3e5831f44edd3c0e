/*
 * labs/modal_lowlevel.c - the random test, the modes of an FRF matrix,
 * force appropriation and the low-level reading
 * (labs/modal.md, "Procedure").
 *
 * random LEVEL SECONDS: an independent Gaussian force of LEVEL N rms on
 * each shaker, made at MODAL_FORCE_OVER fs and band-limited to
 * MODAL_FORCE_BAND fs, through the shaker's drive filter (ideal 0), for
 * SECONDS after the structure has settled. At its end the record is cut
 * into Hann records of a quarter of it overlapping by MODAL_RANDOM_OVERLAP
 * (13 averages) for H1 (labs/modal_frf.h); the MMIF's dips below the
 * force's band give the modes (frf_mode_at). The lowest mode of the chain
 * on supports (about 0.4 Hz) has a half-power band far narrower than a
 * line, so it is looked for in a zoom: the same record in records twice
 * as long (MODAL_ZOOM_AVG averages), which halves df. The free-free
 * chain's rigid mode is at 0 Hz and has no dip: it is read from the
 * accelerance's mass line below the first flexible mode (H -> phi phi^T /
 * m_rb there).
 *
 * Each mode is fitted at its dip by labs/modal_rigid.c's modal_fit_mode,
 * which the support mode's zoom uses too; each flexible mode is then
 * fitted again under the force the modes found say excites it alone
 * (refit_mode).
 */
#include "modal_bench.h"

#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/noise.h"

#define MODAL_RECORD_MIN_S   4.0  /* s: each of the random test's records at least (df 0.25 Hz) */
#define MODAL_FORCE_OVER     8.0  /* the random force is made at this times fs */
#define MODAL_FORCE_BAND     0.4  /* and low-passed at this times fs */
#define MODAL_FORCE_ORDER    8    /* by a Butterworth of this order */
#define MODAL_SETTLE_TAU     5.0  /* time constants of the slowest flexible mode before acquiring */
#define MODAL_RANDOM_OVERLAP 0.75 /* the random test's records overlap by this */
/* the support mode's zoom: averages (fewer: H1's variance grows as 1 / (n - 3 + 1)) */
#define MODAL_ZOOM_AVG 5
#define MODAL_CREST    4.0 /* a Gaussian response's peaks over its rms, in a long record */
/* free-free: the random force's high-pass, of the first flexible mode */
#define MODAL_FREE_HP      0.2
#define MODAL_DIP_GUARD_HZ 0.1 /* Hz: a dip is the lowest within this either side */
#define MODAL_DIPS_MAX     16  /* MMIF dips looked at, deepest first */
#define MODAL_FRF_SPAN     2.5 /* the reading's frf trace reaches this times the highest mode */
/* two dips' fits within a half-power band are one mode if their shapes'
 * MAC is above this */
#define MODAL_SAME_MAC     0.9
#define MODAL_REFIT_PASSES 2 /* the flexible modes fitted again under the tuned force */

/* ------------------------------------------------------------ helpers */

/* The closed-form displacement response (K - w^2 M + j w C)^-1 of the
 * structure at w, n x n, by Gauss-Jordan with partial pivoting. */
void modal_receptance(const modal_struct *s, double w, double complex X[3][3])
{
	int n = s->n;
	double complex A[3][6];

	for (int i = 0; i < n; i++)
		for (int j = 0; j < 2 * n; j++)
			A[i][j] = j < n ? s->K[i][j] - w * w * s->M[i][j] + I * w * s->C[i][j]
					: (j - n == i);
	for (int c = 0; c < n; c++) {
		int p = c;

		for (int r = c + 1; r < n; r++)
			if (cabs(A[r][c]) > cabs(A[p][c]))
				p = r;
		for (int j = 0; j < 2 * n; j++) {
			double complex t = A[c][j];

			A[c][j] = A[p][j];
			A[p][j] = t;
		}
		for (int r = 0; r < n; r++) {
			double complex q;

			if (r == c || A[c][c] == 0)
				continue;
			q = A[r][c] / A[c][c];
			for (int j = 0; j < 2 * n; j++)
				A[r][j] -= q * A[c][j];
		}
	}
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			X[i][j] = A[i][i] != 0 ? A[i][n + j] / A[i][i] : INFINITY;
}

/* |a 2nd-order Butterworth high-pass at fc|^2 at f: u^4 / ((1-u^2)^2 + 2u^2) */
static double hp2_gain2(double f, double fc)
{
	double u = f / fc, d = 1 - u * u;

	return u * u * u * u / (d * d + 2 * u * u);
}

/* The same high-pass on a sampled record, in place (bilinear, prewarped). */
static void hp2_filter(double *f, size_t n, double rate, double fc)
{
	double k = tan(M_PI * fc / rate), q = M_SQRT2, d = 1 + q * k + k * k;
	double b0 = 1 / d, a1 = 2 * (k * k - 1) / d, a2 = (1 - q * k + k * k) / d;
	double x1 = 0, x2 = 0, y1 = 0, y2 = 0;

	for (size_t i = 0; i < n; i++) {
		double x = f[i], y = b0 * (x - 2 * x1 + x2) - a1 * y1 - a2 * y2;

		x2 = x1, x1 = x, y2 = y1, y1 = y;
		f[i] = y;
	}
}

/* The random force's band limit: a Butterworth low-pass of order
 * MODAL_FORCE_ORDER at MODAL_FORCE_BAND fs, on the record at rate (bilinear,
 * prewarped), as cascaded biquads. |H|^2 = 1 / (1 + (tan(pi f / rate) /
 * tan(pi fc / rate))^(2 N)), which lp_gain2 gives. */
static double lp_gain2(double f, double fc, double rate)
{
	double u = f < rate / 2 ? tan(M_PI * f / rate) / tan(M_PI * fc / rate) : INFINITY;

	return 1 / (1 + pow(u, 2 * MODAL_FORCE_ORDER));
}

static void lp_filter(double *f, size_t n, double rate, double fc)
{
	double k = tan(M_PI * fc / rate);

	for (int b = 1; b <= MODAL_FORCE_ORDER / 2; b++) {
		double q = 1 / (2 * sin(M_PI * (2 * b - 1) / (2.0 * MODAL_FORCE_ORDER)));
		double d = 1 + k / q + k * k, b0 = k * k / d;
		double a1 = 2 * (k * k - 1) / d, a2 = (1 - k / q + k * k) / d;
		double x1 = 0, x2 = 0, y1 = 0, y2 = 0;

		for (size_t i = 0; i < n; i++) {
			double x = f[i], y = b0 * (x + 2 * x1 + x2) - a1 * y1 - a2 * y2;

			x2 = x1, x1 = x, y2 = y1, y1 = y;
			f[i] = y;
		}
	}
}

/* The rate the random force is made at: the structure feels it linear
 * between samples, which is the sampled force only when it is far below
 * the rate (H1 = H sinc^2(f / rate) plus the mass line's images, else). */
static double force_rate(const lab_model *m)
{
	return MODAL_FORCE_OVER * m->p[MODAL_FS];
}

/* The free-free chain's random force is high-passed below its first
 * flexible mode: white force moves a free body without bound. 0: none. */
static double free_hp_hz(const lab_model *m)
{
	const modal_struct *s = modal_model_structure(m->mm);
	const modal_modes *md = modal_model_modes(m->mm);

	return s->kase == MODAL_FREEFREE && md->n > 1 ? MODAL_FREE_HP * md->freq_hz[1] : 0;
}

/* The rms displacement of the worst mass under the random test's force of
 * 1 N rms a shaker, from the structure's closed form: sum over shakers of
 * |X_ij|^2 times the force's one-sided PSD (the band-limited white force
 * of 1 N rms: lp_gain2 over its integral, through the shaker's and the
 * free-free high-pass), integrated on a log grid fine enough for a 0.1 %
 * half-power band. */
static double random_stroke_per_n(const lab_model *m)
{
	const modal_struct *s = modal_model_structure(m->mm);
	double fs = m->p[MODAL_FS], rate = force_rate(m), fb = MODAL_FORCE_BAND * fs;
	double fc = free_hp_hz(m), worst = 0, area = 0, gprev = 0;
	double sum[MODAL_MAXDOF] = { 0 }, prev[MODAL_MAXDOF] = { 0 }, fprev = 0;
	const int npt = 20000;
	double f0 = 1e-3, f1 = rate / 2;

	for (int k = 0; k <= npt; k++) {
		double f = f0 * pow(f1 / f0, (double)k / npt), g = lp_gain2(f, fb, rate), sg, lead;
		double complex X[3][3];

		if (k > 0)
			area += 0.5 * (g + gprev) * (f - fprev);
		gprev = g;
		modal_shaker_gain(m, f, &sg, &lead);
		g *= sg * sg;
		if (fc > 0)
			g *= hp2_gain2(f, fc);
		modal_receptance(s, 2 * M_PI * f, X);
		for (int i = 0; i < s->n; i++) {
			double v = 0;

			for (int j = 0; j < s->n; j++)
				v += creal(X[i][j] * conj(X[i][j])) * g;
			if (k > 0)
				sum[i] += 0.5 * (v + prev[i]) * (f - fprev);
			prev[i] = v;
		}
		fprev = f;
	}
	/* from 0 to f0 the force's PSD is flat */
	area += f0;
	for (int i = 0; i < s->n; i++)
		worst = fmax(worst, sqrt(sum[i] / area));
	return worst;
}

/* The time the structure is driven before the acquisition starts: it
 * starts at rest, and the response to the force before a record's start
 * is what H1 assumes present. MODAL_SETTLE_TAU time constants 1 / (zeta w)
 * of the slowest flexible mode (the support mode's, far longer, is left:
 * the zoom's long segments see its start as leakage). */
static double settle_s(const lab_model *m)
{
	const modal_struct *s = modal_model_structure(m->mm);
	const modal_modes *md = modal_model_modes(m->mm);
	double tau = 0;

	for (int r = s->rigid ? 1 : 0; r < md->n; r++)
		if (md->zeta[r] > 0 && md->omega[r] > 0)
			tau = fmax(tau, 1 / (md->zeta[r] * md->omega[r]));
	return MODAL_SETTLE_TAU * tau;
}

/* The random test's segments: MODAL_SEGMENTS records of the n samples,
 * Hann-windowed and overlapping by MODAL_RANDOM_OVERLAP (13 averages). With
 * ideal 1 the error of H1 is leakage - the response in a record to force
 * before it, and force in it whose response spills past its end - which
 * falls with the record's length over the modes' time constants; more,
 * shorter records for the same test were measured worse
 * (labs/modal.md, "Procedure"), so the records stay a quarter of the test and the overlap
 * buys the averages. */
static size_t seg_len(size_t n)
{
	return n / MODAL_SEGMENTS;
}

static size_t seg_step(size_t nfft)
{
	size_t st = (size_t)lround((double)nfft * (1 - MODAL_RANDOM_OVERLAP));

	return st ? st : 1;
}

/* The support mode's zoom: records as long as the test allows with
 * MODAL_ZOOM_AVG averages at MODAL_RANDOM_OVERLAP (half of it), for the
 * finest lines the test can give it. Fewer averages were measured worse:
 * with 3 forces H1's variance goes as 1 / (averages - 2), and with 4 the
 * fit missed the mode on tests that 5 resolve. */
static size_t zoom_len(size_t n)
{
	size_t nfft = (size_t)((double)n / (1 + (MODAL_ZOOM_AVG - 1) * (1 - MODAL_RANDOM_OVERLAP)));

	while (nfft > 16 && 1 + (n - nfft) / seg_step(nfft) < MODAL_ZOOM_AVG)
		nfft--;
	return nfft;
}

int modal_lowlevel_averages(const lab_model *m)
{
	size_t n = m->acq.n;

	if (m->task != MODAL_TASK_RANDOM)
		return m->found.valid && !m->found.stepped ? (int)m->found.frf.nseg : 0;
	if (m->phase == 0 || !m->ll_nfft || n < m->ll_nfft)
		return 0;
	return (int)(1 + (n - m->ll_nfft) / m->ll_step);
}

/* -------------------------------------------------------------- random */

int modal_act_random(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double level, secs, fs = m->p[MODAL_FS], rate = force_rate(m), per_n, allow, fc, settle;
	double rms = 0;
	int nch = modal_ndof(m);
	size_t n, nrec;
	long nset;
	double *f;

	if (argc != 2) {
		*cause = xstrdup("random takes LEVEL (N rms a shaker) and SECONDS");
		return -1;
	}
	if (modal_number("random's LEVEL", argv[0], &level, cause) ||
	    modal_number("random's SECONDS", argv[1], &secs, cause))
		return -1;
	if (secs < MODAL_SEGMENTS * MODAL_RECORD_MIN_S || secs > MODAL_TEST_MAX_S) {
		*cause = xasprintf("random: SECONDS from %g (%d records of %g s, df %g Hz) to %g, "
				   "not %s",
				   MODAL_SEGMENTS * MODAL_RECORD_MIN_S, MODAL_SEGMENTS,
				   MODAL_RECORD_MIN_S, 1 / MODAL_RECORD_MIN_S, MODAL_TEST_MAX_S,
				   argv[1]);
		return -1;
	}
	per_n = random_stroke_per_n(m);
	allow = per_n > 0 && isfinite(per_n) ? MODAL_STROKE / (MODAL_CREST * per_n) : 0;
	if (!(level > 0)) {
		*cause = xasprintf("random: LEVEL is a force above 0 N rms, not %s", argv[0]);
		return -1;
	}
	if (level > allow) {
		*cause = xasprintf("random: %g N rms would move a mass %.1f mm rms, its peaks past "
				   "the shakers' %g mm stroke: at most %.3g N here",
				   level, 1e3 * level * per_n, 1e3 * MODAL_STROKE, allow);
		return -1;
	}
	n = (size_t)llround(secs * fs);
	settle = settle_s(m);
	nset = lround(settle * LAB_TICKS_PER_S);
	/* the force from now to the last sample read, and a sample more */
	nrec = (size_t)ceil(((double)nset / LAB_TICKS_PER_S + secs) * rate) + 2;
	fc = free_hp_hz(m);
	f = xmalloc(nrec * sizeof *f);
	for (int c = 0; c < nch; c++) {
		for (size_t k = 0; k < nrec; k++)
			f[k] = noise_gauss(m->rng_force, 1);
		lp_filter(f, nrec, rate, MODAL_FORCE_BAND * fs);
		/* LEVEL is the band-limited force's rms */
		rms = 0;
		for (size_t k = 0; k < nrec; k++)
			rms += f[k] * f[k];
		rms = sqrt(rms / (double)nrec);
		for (size_t k = 0; k < nrec; k++)
			f[k] *= level / rms;
		if (fc > 0)
			hp2_filter(f, nrec, rate, fc);
		modal_shaker_filter(m, f, nrec, rate);
		if (modal_model_record(m->mm, c, f, nrec, rate, cause)) {
			free(f);
			modal_model_shakers_off(m->mm, &(char *){ NULL });
			return -1;
		}
	}
	free(f);
	memset(m->hand_hz, 0, sizeof m->hand_hz);
	memset(m->hand_amp, 0, sizeof m->hand_amp);
	for (int c = 0; c < nch; c++)
		modal_model_sine(m->mm, c, 0, 0, 0, cause);
	m->acq.on = 0;
	m->task = MODAL_TASK_RANDOM;
	m->task_s = secs;
	m->task_level = level;
	m->phase = 0;
	m->ll_n = n;
	m->task_end = m->sig.tick + (nset > 0 ? nset : 1);
	m->ll_nfft = seg_len(n);
	m->ll_step = seg_step(m->ll_nfft);
	m->ll_avg_total = (int)(1 + (n - m->ll_nfft) / m->ll_step);
	sb_printf(out,
		  "random: %g N rms on %d shakers, band-limited to %g Hz, for %g s after "
		  "%.1f s to settle (%d averages of %g s, df %.4g Hz)%s",
		  level, nch, MODAL_FORCE_BAND * fs, secs, settle, m->ll_avg_total,
		  (double)m->ll_nfft / fs, fs / (double)m->ll_nfft,
		  fc > 0 ? "; high-passed below the first flexible mode (free-free)" : "");
	return 0;
}

/* ------------------------------------------------------ the modes found */

/* The least mean multiple coherence of an output over each mode's band. */
static double coh_min(const modal_found *fd)
{
	double worst = INFINITY;
	const frf_matrix *f = &fd->frf;

	for (int r = 0; r < fd->n; r++) {
		if (fd->mode[r].k1 <= fd->mode[r].k0 || !(fd->lines[r] > 0))
			continue;
		for (size_t o = 0; o < f->no; o++) {
			double s = 0;
			int c = 0;

			for (size_t k = fd->mode[r].k0; k <= fd->mode[r].k1 && k < f->nline; k++)
				if (isfinite(f->coh[k * f->no + o]))
					s += f->coh[k * f->no + o], c++;
			if (c)
				worst = fmin(worst, s / c);
		}
	}
	return isfinite(worst) ? worst : NAN;
}

/* The modes of fd->frf (and the zoom z for a support mode): 0, or -1 with
 * a sentence in *why. */
static void tune_force(const modal_found *fd, int r, double *force);

/* The highest line of the band the random force drives (MODAL_FORCE_BAND
 * fs, the anti-alias filter's passband too): above it the force is what
 * the filter's stopband and the converters' steps leave, and H1 the ratio
 * of two such remnants, whose MMIF dips are no modes. A stepped test's
 * lines are its own grid, every one driven. */
static size_t band_line(const modal_found *fd)
{
	const frf_matrix *f = &fd->frf;
	size_t k = (size_t)floor(MODAL_FORCE_BAND * f->fs / f->df);

	return fd->stepped || k >= f->nline ? f->nline - 1 : k;
}

/*
 * Flexible mode r of fd fitted again under the force that the modes found
 * say excites it alone (tune_force). The MMIF's force at the dip is poorly
 * held: the resonant mode's real part vanishes there and the others' is
 * small beside its peak, so that the estimate's ripple (some per cent at
 * the peak with 256 s) turns it freely; the grounded chain's [0.71, 1,
 * 0.71] mode came out under [0.84, 0.10, 1], which excites its third mode
 * nearly as much, and the fitted shape 0.2 % off, its cubic spring's
 * stretch 0.6 %. Under the tuned force the other modes drop out of the
 * response, and the shape follows the lines' own ratios (to 0.01 %). The
 * fit stands only where it lands on the mode's band.
 */
static void refit_mode(modal_found *fd, int r)
{
	const frf_matrix *f = &fd->frf;
	double force[FRF_MAX_CH];
	const char *why = NULL;
	modal_found one;
	size_t k;

	if (!isfinite(fd->mode[r].freq_hz) || !(fd->m[r] > 0))
		return;
	k = (size_t)lround(fd->mode[r].freq_hz / f->df);
	memcpy(force, fd->mode[r].force, sizeof force);
	tune_force(fd, r, force);
	memset(&one, 0, sizeof one);
	if (modal_fit_mode(&one, 0, f, k, force, &why) == 0 && one.m[0] > 0 && isfinite(one.m[0]) &&
	    one.mode[0].zeta > 0 &&
	    fabs(one.mode[0].freq_hz / f->df - (double)k) <= MODAL_FIT_BAND * (double)k + 2) {
		fd->mode[r] = one.mode[0];
		fd->m[r] = one.m[0];
		fd->lines[r] = one.lines[0];
	}
}

int modal_find_modes(lab_model *m, modal_found *fd, const frf_matrix *z, const char **why)
{
	const modal_struct *s = modal_model_structure(m->mm);
	const frf_matrix *f = &fd->frf;
	int n = s->n, nflex = s->rigid ? n - 1 : n, first = s->rigid ? 1 : 0;
	size_t lines[MODAL_DIPS_MAX], nd, guard = (size_t)lround(MODAL_DIP_GUARD_HZ / f->df);
	double at[MODAL_DIPS_MAX], cm[MODAL_DIPS_MAX], cl[MODAL_DIPS_MAX];
	frf_mode cand[MODAL_DIPS_MAX];
	int nc = 0;

	if (guard < 2)
		guard = 2;
	fd->mmif = xmalloc(f->nline * f->ni * sizeof *fd->mmif);
	if (frf_mmif(f, fd->mmif, why))
		return -1;
	nd = frf_dips(fd->mmif, f->ni, 0, band_line(fd), MODAL_MMIF_DIP, guard, lines, at,
		      sizeof lines / sizeof lines[0]);
	/* each dip the mode fit takes is a candidate, deepest first; a dip the
	 * fit finds no resonance at (a numerical one, far from any mode) is
	 * passed over */
	for (size_t d = 0; d < nd; d++)
		for (size_t e = d + 1; e < nd; e++)
			if (fd->mmif[lines[e] * f->ni] < fd->mmif[lines[d] * f->ni]) {
				size_t t = lines[d];

				lines[d] = lines[e];
				lines[e] = t;
			}
	for (size_t d = 0; d < nd; d++) {
		modal_found one;

		memset(&one, 0, sizeof one);
		int same = 0;

		/* a fit with no positive modal mass found no mode there (a dip
		 * at the lowest lines, where a grounded chain's accelerance goes
		 * as w^2 and the coherence is poor, fitted -2e4 kg) */
		if (modal_fit_mode(&one, 0, f, lines[d], NULL, why) ||
		    fabs(one.mode[0].freq_hz / f->df - (double)lines[d]) >
			MODAL_FIT_BAND * lines[d] + 2 ||
		    !(one.m[0] > 0 && isfinite(one.m[0])))
			continue;
		/* a second dip on one mode's band (the estimate's ripple) fits the
		 * same mode, within its half-power band and with its shape: the
		 * deeper dip, met first, stands. The shape too: a heavily damped
		 * mode's band (12 % at 9.3 Hz, 2.2 Hz wide) reaches its
		 * neighbour's dip (7.1 Hz), whose fit is a mode of its own, and
		 * modes' shapes are apart (mass-orthogonal) */
		for (int c = 0; c < nc; c++)
			same = same ||
			       (fabs(one.mode[0].freq_hz - cand[c].freq_hz) <=
				    fmax(2 * f->df, 2 * cand[c].zeta * cand[c].freq_hz) &&
				frf_mac(one.mode[0].shape, cand[c].shape, f->no) > MODAL_SAME_MAC);
		if (!same) {
			cand[nc] = one.mode[0];
			cm[nc] = one.m[0];
			cl[nc] = one.lines[0];
			nc++;
		}
	}
	/* by frequency; on a rigid structure a support mode the main FRF shows
	 * is the lowest, and the zoom below reads it */
	for (int a = 0; a < nc; a++)
		for (int b = a + 1; b < nc; b++)
			if (cand[b].freq_hz < cand[a].freq_hz) {
				frf_mode t = cand[a];
				double tm = cm[a], tl = cl[a];

				cand[a] = cand[b], cm[a] = cm[b], cl[a] = cl[b];
				cand[b] = t, cm[b] = tm, cl[b] = tl;
			}
	if (nc < nflex) {
		const modal_modes *tm = modal_model_modes(m->mm);
		double top = 0, band = fd->stepped ? (double)(f->nline - 1) * f->df
						   : MODAL_FORCE_BAND * f->fs;

		for (int r = 0; r < tm->n; r++)
			top = fmax(top, tm->freq_hz[r]);
		/* what a teacher would say: the mode is there, past the band */
		if (top > band)
			modal_tell(m,
				   "the structure's highest mode, at %.3g Hz, lies above the band "
				   "the %s reaches (%.3g Hz): %s",
				   top, fd->stepped ? "stepped test" : "random force", band,
				   fd->stepped ? "a test to a higher TO_HZ, or a higher fs"
					       : "a higher fs (the band is 0.4 fs)");
		*why = "the MMIF shows fewer dips than the structure has flexible modes";
		return -1;
	}
	for (int r = 0; r < nflex; r++) {
		fd->mode[first + r] = cand[nc - nflex + r];
		fd->m[first + r] = cm[nc - nflex + r];
		fd->lines[first + r] = cl[nc - nflex + r];
	}
	fd->n = n;
	if (s->rigid && s->kase == MODAL_FREEFREE)
		modal_mass_line(fd, f, 2 * free_hp_hz(m), 0.5 * fd->mode[1].freq_hz);
	else if (s->rigid)
		/* the support mode, in the zoom, below half the first flexible
		 * mode */
		modal_support_mode(m, fd, z, why);
	for (int pass = 0; pass < MODAL_REFIT_PASSES; pass++)
		for (int r = first; r < n; r++)
			refit_mode(fd, r);
	return 0;
}

/* The modes found: a support mode not found (NAN) is not counted, though
 * the others keep their numbers. */
static int modes_found(const modal_found *fd)
{
	int c = 0;

	for (int r = 0; r < fd->n; r++)
		c += isfinite(fd->mode[r].freq_hz);
	return c;
}

/* The least force F (ni entries, largest +1) with phi_r^T F = 1 and
 * phi_s^T F = 0 for every other mode s found: F = Phi (Phi^T Phi)^-1 e_r
 * over the found modes' shapes. Unchanged when they are dependent. */
static void least_force(const modal_found *fd, int r, size_t ni, double *force)
{
	double G[MODAL_MAXDOF][MODAL_MAXDOF + 1] = { { 0 } }, y[MODAL_MAXDOF] = { 0 };
	double F[FRF_MAX_CH] = { 0 }, big = 0;
	int use[MODAL_MAXDOF], nu = 0, rr = -1;

	for (int q = 0; q < fd->n && nu < MODAL_MAXDOF; q++)
		if (isfinite(fd->mode[q].freq_hz) && fd->m[q] > 0) {
			if (q == r)
				rr = nu;
			use[nu++] = q;
		}
	if (rr < 0)
		return;
	/* the Gram matrix of the shapes over the shakers, and e_r beside it */
	for (int a = 0; a < nu; a++) {
		for (int b = 0; b < nu; b++)
			for (size_t i = 0; i < ni; i++)
				G[a][b] += fd->mode[use[a]].shape[i] * fd->mode[use[b]].shape[i];
		G[a][nu] = a == rr;
	}
	for (int c = 0; c < nu; c++) {
		int piv = c;

		for (int k = c + 1; k < nu; k++)
			if (fabs(G[k][c]) > fabs(G[piv][c]))
				piv = k;
		if (!(fabs(G[piv][c]) > 1e-12))
			return;
		for (int j = 0; j <= nu; j++) {
			double t = G[c][j];

			G[c][j] = G[piv][j];
			G[piv][j] = t;
		}
		for (int k = 0; k < nu; k++)
			if (k != c) {
				double q = G[k][c] / G[c][c];

				for (int j = c; j <= nu; j++)
					G[k][j] -= q * G[c][j];
			}
	}
	for (int a = 0; a < nu; a++)
		y[a] = G[a][nu] / G[a][a];
	for (size_t i = 0; i < ni; i++) {
		for (int a = 0; a < nu; a++)
			F[i] += fd->mode[use[a]].shape[i] * y[a];
		if (fabs(F[i]) > fabs(big))
			big = F[i];
	}
	if (!(fabs(big) > 0))
		return;
	for (size_t i = 0; i < ni; i++)
		force[i] = F[i] / fabs(big);
}

/*
 * The appropriated force of mode r, tuned: the MMIF's minimising force of
 * the FRF matrix the fitted modes give at the mode's own natural
 * frequency. At the measured dip the line lies up to half a line off w_r,
 * where the resonant mode's own real part is large beside the others' and
 * the estimate's error is in it too: the force taken there came out [1,
 * -0.33, -0.70] for the supported chain's [1, 0, -1] mode and [1, -0.24]
 * for the 3:1 pair's [0.72, 1]. At w_r exactly, from the fitted modes
 * (each H_oi = sum_s -w^2 phi_os phi_is / (m_s (w_s^2 - w^2 + 2 j zeta_s
 * w_s w))), the real part of the response to the force is nulled for the
 * mode the data hold, which is what a real appropriation tunes its forces
 * on. The measured dip's force stays when the fitted modes cannot give it.
 */
static void tune_force(const modal_found *fd, int r, double *force)
{
	size_t ni = fd->frf.ni, no = fd->frf.no;
	double complex H[FRF_MAX_CH * FRF_MAX_CH];
	double lambda[FRF_MAX_CH], f[FRF_MAX_CH], w = 2 * M_PI * fd->mode[r].freq_hz;
	const char *why = NULL;

	int nm = 0;

	if (ni == 0 || no < ni || ni > FRF_MAX_CH || no > FRF_MAX_CH || !(w > 0))
		return;
	for (int q = 0; q < fd->n; q++)
		nm += isfinite(fd->mode[q].freq_hz) && fd->m[q] > 0;
	/* fewer fitted modes than shakers: the real part of their FRF has a
	 * null space of more than one force, and the MMIF's minimising force
	 * is any of them; the least force whose modal forces phi_s^T F excite
	 * mode r alone among the modes found is the one that tunes instead */
	if (nm < (int)ni) {
		least_force(fd, r, ni, force);
		return;
	}
	for (size_t o = 0; o < no; o++)
		for (size_t i = 0; i < ni; i++) {
			double complex h = 0;

			for (int q = 0; q < fd->n; q++) {
				const frf_mode *md = &fd->mode[q];
				double ws = 2 * M_PI * md->freq_hz;

				if (!isfinite(md->freq_hz) || !(fd->m[q] > 0))
					continue;
				h += -w * w * md->shape[o] * md->shape[i] /
				     (fd->m[q] * (ws * ws - w * w + 2 * I * md->zeta * ws * w));
			}
			H[o * ni + i] = h;
		}
	if (frf_mmif_line(H, no, ni, lambda, f, &why) == 0)
		for (size_t i = 0; i < ni; i++)
			force[i] = f[i];
}

/* Hands the finished test to the bench: found, the appropriated forces,
 * a line saying what was found. */
void modal_publish(lab_model *m, modal_found *fd)
{
	strbuf sb;

	modal_found_free(&m->found);
	m->found = *fd;
	m->found.valid = 1;
	m->found.tick = m->sig.tick;
	for (int r = 0; r < MODAL_MAXDOF; r++) {
		m->approp_ok[r] = r < fd->n && isfinite(fd->lines[r]) && fd->lines[r] > 0;
		for (int i = 0; i < MODAL_NSHAKERS; i++)
			m->approp[r][i] =
			    m->approp_ok[r] && i < (int)fd->frf.ni ? fd->mode[r].force[i] : 0;
		if (m->approp_ok[r])
			tune_force(&m->found, r, m->approp[r]);
	}
	m->ll_coh = coh_min(&m->found);
	m->last = MODAL_LAST_LOWLEVEL;
	sb_init(&sb);
	for (int r = 0; r < fd->n; r++) {
		if (!isfinite(fd->mode[r].freq_hz)) {
			sb_printf(&sb, "%smode %d (the support mode) not found", r ? "; " : "",
				  r + 1);
			continue;
		}
		sb_printf(&sb, "%s%d: %.3f Hz, zeta %.2f %%%s", r ? "; " : "", r + 1,
			  fd->mode[r].freq_hz, 100 * fd->mode[r].zeta,
			  fd->lines[r] == 0  ? " (mass line)"
			  : fd->lines[r] < 2 ? " (under 2 lines: damping not resolved)"
					     : "");
	}
	/* a stepped sine has no averages, and so no coherence to give */
	if (isfinite(m->ll_coh))
		modal_tell(m, "%s test: %d modes (%s), least coherence %.3f",
			   fd->stepped ? "stepped-sine" : "random", modes_found(fd),
			   sb.s ? sb.s : "", m->ll_coh);
	else
		modal_tell(m, "%s test: %d modes (%s)", fd->stepped ? "stepped-sine" : "random",
			   modes_found(fd), sb.s ? sb.s : "");
	sb_free(&sb);
}

static int end_random(lab_model *m)
{
	modal_acq *a = &m->acq;
	size_t n = a->n, nfft = m->ll_nfft;
	const double *fr[MODAL_NSHAKERS], *ar[MODAL_NSHAKERS];
	modal_found fd;
	frf_matrix zoom = { 0 };
	const char *why = NULL;
	int rc;

	a->on = 0;
	modal_shakers_off(m, &(char *){ NULL });
	memset(&fd, 0, sizeof fd);
	fd.level = m->task_level;
	fd.seconds = m->task_s;
	for (int c = 0; c < a->nch; c++)
		fr[c] = a->f[c], ar[c] = a->a[c];
	rc = frf_h1(fr, (size_t)a->nch, ar, (size_t)a->nch, n, m->p[MODAL_FS], nfft,
		    MODAL_RANDOM_OVERLAP, &fd.frf, &why);
	if (rc == 0 && modal_model_structure(m->mm)->kase == MODAL_SUPPORTED)
		rc = frf_h1(fr, (size_t)a->nch, ar, (size_t)a->nch, n, m->p[MODAL_FS], zoom_len(n),
			    MODAL_RANDOM_OVERLAP, &zoom, &why);
	if (rc == 0)
		rc = modal_find_modes(m, &fd, &zoom, &why);
	frf_free(&zoom);
	m->task = MODAL_TASK_NONE;
	if (rc) {
		modal_tell(m, "random test: no modes: %s", why ? why : "?");
		modal_found_free(&fd);
		return 0;
	}
	modal_publish(m, &fd);
	return 0;
}

int modal_lowlevel_stop(lab_model *m, strbuf *out)
{
	modal_acq *a = &m->acq;
	double fs = m->p[MODAL_FS], got = m->phase == 1 ? (double)a->n / fs : 0;

	/* H1 with three forces needs at least three averages: what frf_h1
	 * refuses is said by end_random */
	if (m->phase == 1 && a->n >= m->ll_nfft) {
		sb_printf(out,
			  "stopped: the random test after %.4g s of %g, analysed on the "
			  "records it has",
			  got, m->task_s);
		m->task_s = got;
		return end_random(m);
	}
	a->on = 0;
	modal_shakers_off(m, &(char *){ NULL });
	m->task = MODAL_TASK_NONE;
	m->phase = 0;
	sb_printf(out, "stopped: the random test, %s: nothing kept",
		  got > 0 ? "with less than one record" : "still settling");
	return 0;
}

int modal_lowlevel_step(lab_model *m, char **cause)
{
	(void)cause;
	if (m->task == MODAL_TASK_RANDOM && m->phase == 0) {
		/* settled: acquire */
		modal_acq_start(m, &m->acq, m->ll_n);
		m->task_end = m->acq.t0 + (long)(m->ll_n - 1) * m->acq.every + m->acq.lag;
		m->phase = 1;
		return 0;
	}
	if (m->task == MODAL_TASK_RANDOM)
		return end_random(m);
	m->task = MODAL_TASK_NONE;
	return 0;
}

/* --------------------------------------------------------- appropriate */

int modal_act_appropriate(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	int r;
	const modal_found *fd = &m->found;
	size_t k;
	double lam;

	if (argc != 1) {
		*cause = xstrdup("appropriate takes MODE");
		return -1;
	}
	if (modal_mode_arg(m, "appropriate", argv[0], &r, cause))
		return -1;
	if (!fd->valid || r >= fd->n) {
		*cause =
		    xasprintf("appropriate: no low-level test has found mode %d: run random or "
			      "stepped first",
			      r + 1);
		return -1;
	}
	if (!isfinite(fd->mode[r].freq_hz)) {
		*cause = xasprintf("appropriate: the low-level test did not find mode %d (the "
				   "support mode): a longer test, or sensor dc, may",
				   r + 1);
		return -1;
	}
	if (!m->approp_ok[r]) {
		*cause = xasprintf("appropriate: mode %d is the rigid-body mode at 0 Hz, read from "
				   "the mass line: it has no resonance to appropriate",
				   r + 1);
		return -1;
	}
	k = (size_t)lround(fd->mode[r].freq_hz / fd->frf.df);
	if (k >= fd->frf.nline)
		k = fd->frf.nline - 1;
	/* the measured MMIF at the line nearest the mode: how deep its dip
	 * is (the force itself is tuned on the fitted modes at w_r) */
	lam = fd->mmif && k < fd->frf.nline ? fd->mmif[k * fd->frf.ni] : NAN;
	sb_printf(out, "mode %d at %.3f Hz: force", r + 1, fd->mode[r].freq_hz);
	for (size_t i = 0; i < fd->frf.ni; i++)
		sb_printf(out, " %+.4f", m->approp[r][i]);
	sb_printf(out,
		  " (largest +1), tuned at the fitted modes' %.3f Hz; measured MMIF %.4f at "
		  "%.4f Hz",
		  fd->mode[r].freq_hz, lam, (double)k * fd->frf.df);
	return 0;
}

/* -------------------------------------------------------------- record */

void modal_lowlevel_record(const lab_model *m, lab_reading *r, strbuf *out)
{
	const modal_found *fd = &m->found;
	const frf_matrix *f = &fd->frf;
	char name[48];
	double top = 0;
	size_t kmax, no = f->no, ni = f->ni;

	if (!fd->valid)
		return;
	reading_text(r, "excitation", fd->stepped ? "stepped" : "random");
	reading_num(r, "test_level", fd->level);
	reading_num(r, "test_s", fd->seconds);
	reading_num(r, "nseg", (double)f->nseg);
	reading_num(r, "df_hz", f->df);
	/* the modes found; a mode not found (the support mode) has no fields,
	 * and the others keep their numbers: modes_listed is the highest */
	reading_num(r, "modes_found", modes_found(fd));
	reading_num(r, "modes_listed", fd->n);
	for (int q = 0; q < fd->n; q++) {
		const frf_mode *md = &fd->mode[q];

		if (!isfinite(md->freq_hz))
			continue; /* a support mode not found: no fields */
		top = fmax(top, md->freq_hz);
#define PUT(fmt, v)                                                                                \
	do {                                                                                       \
		snprintf(name, sizeof name, fmt, q + 1);                                           \
		reading_num(r, name, v);                                                           \
	} while (0)
		PUT("mode%d_hz", md->freq_hz);
		PUT("mode%d_zeta", md->zeta);
		PUT("mode%d_m", fd->m[q]);
		for (size_t i = 0; i < no; i++) {
			snprintf(name, sizeof name, "mode%d_phi%zu", q + 1, i + 1);
			reading_num(r, name, md->shape[i]);
		}
		for (size_t i = 0; i < ni; i++) {
			snprintf(name, sizeof name, "mode%d_force%zu", q + 1, i + 1);
			reading_num(r, name, m->approp_ok[q] ? m->approp[q][i] : 0);
		}
		PUT("mode%d_lines", fd->lines[q]);
#undef PUT
	}
	if (isfinite(m->ll_coh))
		reading_num(r, "coh_min", m->ll_coh);
	/* the traces: the useful band only, to MODAL_FRF_SPAN times the
	 * highest mode (a 2048 s test has 64 k lines to fs/2) */
	kmax = (size_t)ceil(MODAL_FRF_SPAN * top / f->df);
	if (kmax > band_line(fd))
		kmax = band_line(fd);
	{
		/* a stepped test's lines are its grid's, and it has no averages
		 * to give a coherence: its trace holds those lines and H alone
		 * (a row with a value that is not a number is not saved) */
		int coh = !fd->stepped;
		size_t nc = 1 + 2 * no * ni + (coh ? no : 0), c = 0, k0 = 0;
		char **cols = xcalloc(nc, sizeof *cols);
		double *row = xmalloc(nc * sizeof *row);
		lab_trace *t;

		cols[c++] = xstrdup("freq_hz");
		for (size_t o = 0; o < no; o++)
			for (size_t i = 0; i < ni; i++) {
				cols[c++] = xasprintf("H%zu%zu_re", o + 1, i + 1);
				cols[c++] = xasprintf("H%zu%zu_im", o + 1, i + 1);
			}
		for (size_t o = 0; coh && o < no; o++)
			cols[c++] = xasprintf("coh%zu", o + 1);
		t = trace_new("frf", nc, (const char *const *)cols);
		while (fd->stepped && k0 < kmax && !isfinite(creal(f->H[k0 * no * ni])))
			k0++;
		for (size_t k = k0; k <= kmax; k++) {
			double complex h;

			c = 0;
			row[c++] = (double)k * f->df;
			for (size_t o = 0; o < no; o++)
				for (size_t i = 0; i < ni; i++) {
					h = f->H[(k * no + o) * ni + i];
					row[c++] = creal(h);
					row[c++] = cimag(h);
				}
			for (size_t o = 0; coh && o < no; o++)
				row[c++] = f->coh[k * no + o];
			trace_push(t, row);
		}
		reading_add_trace(r, t);
		for (size_t q = 0; q < nc; q++)
			free(cols[q]);
		t = NULL;
		c = 0;
		cols[c++] = xstrdup("freq_hz");
		for (size_t j = 0; j < ni; j++)
			cols[c++] = xasprintf("mmif%zu", j + 1);
		t = trace_new("mmif", 1 + ni, (const char *const *)cols);
		for (size_t k = 0; k <= kmax; k++) {
			row[0] = (double)k * f->df;
			for (size_t j = 0; j < ni; j++)
				row[1 + j] = fd->mmif[k * ni + j];
			trace_push(t, row);
		}
		reading_add_trace(r, t);
		for (size_t q = 0; q < c; q++)
			free(cols[q]);
		free(cols);
		free(row);
	}
	sb_printf(out, "%s test: %d modes%s, df %.4g Hz", fd->stepped ? "stepped-sine" : "random",
		  modes_found(fd),
		  modes_found(fd) < fd->n ? " (mode 1, the support mode, not found)" : "", f->df);
	if (!fd->stepped)
		sb_printf(out, ", %zu averages", f->nseg);
}

void modal_found_free(modal_found *f)
{
	frf_free(&f->frf);
	free(f->mmif);
	memset(f, 0, sizeof *f);
}
