/*
 * labs/modal_frf.c - the modal bench's signal processing (labs/modal_frf.h):
 * pure functions of the records and matrices they are given.
 *
 * H1: each record is cut into segments of nfft samples, each multiplied by
 * a periodic Hann window and transformed by GSL's mixed-radix real FFT (any
 * nfft, not only powers of two). Per line the segments' products are summed
 * into Gff = sum F F^H (ni x ni), Gxf = sum X F^H (no x ni) and the
 * diagonal of Gxx; then H1 = Gxf Gff^-1, solved as Gff^T H^T = Gxf^T by
 * complex LU. H1 is the estimator that stays unbiased under noise on the
 * outputs (the accelerometers), which is where the bench puts it; noise on
 * the forces biases it low, as it would on a real rig.
 *
 * Modal parameters: force appropriation then a single-mode fit. At an MMIF
 * dip the eigenvector is the force pattern that excites one mode alone (for
 * proportional damping it is M phi_r, and H f_r is then exactly one mode's
 * FRF at every frequency), so the response to it near the dip is fitted by
 * one pole pair: y_o D = -w^2 B_o with D = w_r^2 - w^2 + 2 j zeta w_r w,
 * which is linear in (w_r^2, 2 zeta w_r, B). The linear (Levy) fit weighs
 * the misfit by |D|, which is small at the peak; it is iterated with the
 * weight 1/|D| of the previous fit (Sanathanan-Koerner), so that at
 * convergence the misfit minimised is that of y itself.
 */
#include "modal_frf.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_complex.h>
#include <gsl/gsl_complex_math.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_fft_real.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/util.h"

#define FRF_SK_ITER  30    /* Sanathanan-Koerner passes at most */
#define FRF_SK_TOL   1e-12 /* relative change in w_r^2 and 2 zeta w_r to stop */
#define FRF_SINGULAR 1e-13 /* smallest |U_ii| / largest of Gff's LU */

/* ------------------------------------------------------------------ H1 */

static int frf_records_ok(const double *const *rec, size_t nrec, size_t n)
{
	if (!rec)
		return 0;
	for (size_t c = 0; c < nrec; c++) {
		if (!rec[c])
			return 0;
		for (size_t t = 0; t < n; t++)
			if (!isfinite(rec[c][t]))
				return 0;
	}
	return 1;
}

/* One windowed segment of rec from t0 transformed into spec[0..nline-1]. */
static void frf_segment(const double *rec, size_t t0, const double *win, size_t nfft, double *buf,
			gsl_fft_real_wavetable *wt, gsl_fft_real_workspace *ws,
			double complex *spec)
{
	size_t nline = nfft / 2 + 1;

	for (size_t t = 0; t < nfft; t++)
		buf[t] = rec[t0 + t] * win[t];
	gsl_fft_real_transform(buf, 1, nfft, wt, ws);
	/* GSL's half-complex order: re0, (re_k, im_k) k = 1.., re_{n/2} if n even */
	spec[0] = buf[0];
	for (size_t k = 1; k < nline; k++) {
		if (2 * k == nfft)
			spec[k] = buf[nfft - 1];
		else
			spec[k] = buf[2 * k - 1] + I * buf[2 * k];
	}
}

int frf_h1(const double *const *force, size_t ni, const double *const *resp, size_t no, size_t n,
	   double fs, size_t nfft, double overlap, frf_matrix *out, const char **why)
{
	size_t step, nseg, nline;
	double *win, *buf, wsum2 = 0;
	double complex *F, *X, *gff, *gxf;
	double *gxx;
	gsl_fft_real_wavetable *wt;
	gsl_fft_real_workspace *ws;
	gsl_matrix_complex *A;
	gsl_vector_complex *b, *x;
	gsl_permutation *perm;

	if (!out) {
		*why = "no FRF to fill";
		return -1;
	}
	if (ni < 1 || no < 1 || ni > FRF_MAX_CH || no > FRF_MAX_CH) {
		*why = "needs 1 to 16 forces and 1 to 16 responses";
		return -1;
	}
	if (!(fs > 0) || !isfinite(fs)) {
		*why = "the sampling rate is not a positive number";
		return -1;
	}
	if (nfft < FRF_MIN_NFFT) {
		*why = "the segment is shorter than 16 samples";
		return -1;
	}
	if (!(overlap >= 0 && overlap < 1)) {
		*why = "the overlap is not a fraction in [0, 1)";
		return -1;
	}
	step = (size_t)lround((double)nfft * (1 - overlap));
	if (step < 1)
		step = 1;
	nseg = n >= nfft ? 1 + (n - nfft) / step : 0;
	if (nseg < FRF_MIN_SEGS || nseg < ni + 1) {
		*why = "the records are too short: H1 needs more segments than forces, and two at "
		       "least";
		return -1;
	}
	if (!frf_records_ok(force, ni, n) || !frf_records_ok(resp, no, n)) {
		*why = "a record is missing or has a sample that is not a number";
		return -1;
	}

	nline = nfft / 2 + 1;
	win = xmalloc(nfft * sizeof *win);
	buf = xmalloc(nfft * sizeof *buf);
	for (size_t t = 0; t < nfft; t++) {
		/* periodic Hann: the DFT's own period, so its lines are exact */
		win[t] = 0.5 * (1 - cos(2 * M_PI * (double)t / (double)nfft));
		wsum2 += win[t] * win[t];
	}
	F = xmalloc(ni * nline * sizeof *F);
	X = xmalloc(no * nline * sizeof *X);
	gff = xcalloc(nline * ni * ni, sizeof *gff);
	gxf = xcalloc(nline * no * ni, sizeof *gxf);
	gxx = xcalloc(nline * no, sizeof *gxx);
	wt = gsl_fft_real_wavetable_alloc(nfft);
	ws = gsl_fft_real_workspace_alloc(nfft);

	for (size_t s = 0; s < nseg; s++) {
		size_t t0 = s * step;

		for (size_t i = 0; i < ni; i++)
			frf_segment(force[i], t0, win, nfft, buf, wt, ws, F + i * nline);
		for (size_t o = 0; o < no; o++)
			frf_segment(resp[o], t0, win, nfft, buf, wt, ws, X + o * nline);
		for (size_t k = 0; k < nline; k++) {
			for (size_t i = 0; i < ni; i++) {
				double complex fi = F[i * nline + k];

				for (size_t j = 0; j < ni; j++)
					gff[(k * ni + i) * ni + j] += fi * conj(F[j * nline + k]);
			}
			for (size_t o = 0; o < no; o++) {
				double complex xo = X[o * nline + k];

				gxx[k * no + o] += creal(xo * conj(xo));
				for (size_t i = 0; i < ni; i++)
					gxf[(k * no + o) * ni + i] += xo * conj(F[i * nline + k]);
			}
		}
	}

	memset(out, 0, sizeof *out);
	out->ni = ni;
	out->no = no;
	out->nfft = nfft;
	out->nline = nline;
	out->nseg = nseg;
	out->fs = fs;
	out->df = fs / (double)nfft;
	out->H = xmalloc(nline * no * ni * sizeof *out->H);
	out->coh = xmalloc(nline * no * sizeof *out->coh);
	out->coh_ord = xmalloc(nline * no * ni * sizeof *out->coh_ord);
	out->gff = xmalloc(nline * ni * sizeof *out->gff);
	out->gxx = xmalloc(nline * no * sizeof *out->gxx);

	A = gsl_matrix_complex_alloc(ni, ni);
	b = gsl_vector_complex_alloc(ni);
	x = gsl_vector_complex_alloc(ni);
	perm = gsl_permutation_alloc(ni);
	for (size_t k = 0; k < nline; k++) {
		/* one-sided PSD: the lines at 0 and fs/2 have no mirror image */
		double psd = (k == 0 || 2 * k == nfft ? 1.0 : 2.0) / (fs * wsum2 * (double)nseg);
		double umax = 0, umin = INFINITY;
		const double complex *G = gff + k * ni * ni;
		int sgn;

		for (size_t i = 0; i < ni; i++)
			out->gff[k * ni + i] = creal(G[i * ni + i]) * psd;
		for (size_t o = 0; o < no; o++)
			out->gxx[k * no + o] = gxx[k * no + o] * psd;
		for (size_t i = 0; i < ni; i++)
			for (size_t j = 0; j < ni; j++) {
				double complex g = G[j * ni + i]; /* the transpose */

				gsl_matrix_complex_set(A, i, j,
						       gsl_complex_rect(creal(g), cimag(g)));
			}
		gsl_linalg_complex_LU_decomp(A, perm, &sgn);
		for (size_t i = 0; i < ni; i++) {
			double u = gsl_complex_abs(gsl_matrix_complex_get(A, i, i));

			umax = fmax(umax, u);
			umin = fmin(umin, u);
		}
		for (size_t o = 0; o < no; o++) {
			double complex *h = out->H + (k * no + o) * ni;
			const double complex *g = gxf + (k * no + o) * ni;
			double gx = gxx[k * no + o], num = 0;

			if (!(umax > 0) || umin <= FRF_SINGULAR * umax) {
				for (size_t i = 0; i < ni; i++) {
					h[i] = NAN;
					out->coh_ord[(k * no + o) * ni + i] = NAN;
				}
				out->coh[k * no + o] = NAN;
				continue;
			}
			for (size_t i = 0; i < ni; i++)
				gsl_vector_complex_set(b, i,
						       gsl_complex_rect(creal(g[i]), cimag(g[i])));
			gsl_linalg_complex_LU_solve(A, perm, b, x);
			for (size_t i = 0; i < ni; i++) {
				gsl_complex z = gsl_vector_complex_get(x, i);
				double gi = creal(G[i * ni + i]);

				h[i] = GSL_REAL(z) + I * GSL_IMAG(z);
				/* h Gff h^H = Gxf Gff^-1 Gfx = sum_i h_i conj(Gxf_i) */
				num += creal(h[i] * conj(g[i]));
				out->coh_ord[(k * no + o) * ni + i] =
				    gx > 0 && gi > 0 ? creal(g[i] * conj(g[i])) / (gi * gx) : NAN;
			}
			out->coh[k * no + o] = gx > 0 ? num / gx : NAN;
		}
	}
	gsl_permutation_free(perm);
	gsl_vector_complex_free(x);
	gsl_vector_complex_free(b);
	gsl_matrix_complex_free(A);
	gsl_fft_real_workspace_free(ws);
	gsl_fft_real_wavetable_free(wt);
	free(gxx);
	free(gxf);
	free(gff);
	free(X);
	free(F);
	free(buf);
	free(win);
	return 0;
}

void frf_free(frf_matrix *f)
{
	if (!f)
		return;
	free(f->H);
	free(f->coh);
	free(f->coh_ord);
	free(f->gff);
	free(f->gxx);
	memset(f, 0, sizeof *f);
}

/* ---------------------------------------------------------------- MMIF */

/* Scales v[0..n-1] so that its entry of largest magnitude is +1. */
static void frf_unit_max(double *v, size_t n)
{
	size_t m = 0;

	for (size_t i = 1; i < n; i++)
		if (fabs(v[i]) > fabs(v[m]))
			m = i;
	if (v[m] != 0) {
		double s = v[m];

		for (size_t i = 0; i < n; i++)
			v[i] /= s;
	}
}

int frf_mmif_line(const double complex *h, size_t no, size_t ni, double *lambda, double *force,
		  const char **why)
{
	gsl_matrix *A, *B, *V;
	gsl_vector *ev;
	gsl_eigen_gensymmv_workspace *w;
	int rc;

	if (!h || !lambda || ni < 1 || ni > FRF_MAX_CH || no < ni || no > FRF_MAX_CH) {
		*why = "the MMIF needs at least as many responses as forces, 16 at most";
		return -1;
	}
	for (size_t e = 0; e < no * ni; e++)
		if (!isfinite(creal(h[e])) || !isfinite(cimag(h[e]))) {
			*why = "the FRF matrix has an entry that is not a number";
			return -1;
		}
	A = gsl_matrix_alloc(ni, ni);
	B = gsl_matrix_alloc(ni, ni);
	V = gsl_matrix_alloc(ni, ni);
	ev = gsl_vector_alloc(ni);
	for (size_t i = 0; i < ni; i++)
		for (size_t j = 0; j < ni; j++) {
			double rr = 0, ii = 0;

			for (size_t o = 0; o < no; o++) {
				rr += creal(h[o * ni + i]) * creal(h[o * ni + j]);
				ii += cimag(h[o * ni + i]) * cimag(h[o * ni + j]);
			}
			gsl_matrix_set(A, i, j, rr);
			gsl_matrix_set(B, i, j, rr + ii);
		}
	w = gsl_eigen_gensymmv_alloc(ni);
	/* B = Re(H^H H) is positive definite unless H loses column rank */
	rc = gsl_eigen_gensymmv(A, B, ev, V, w);
	gsl_eigen_gensymmv_free(w);
	if (rc == 0) {
		gsl_eigen_gensymmv_sort(ev, V, GSL_EIGEN_SORT_VAL_ASC);
		for (size_t j = 0; j < ni; j++)
			lambda[j] = fmin(1, fmax(0, gsl_vector_get(ev, j)));
		if (force) {
			for (size_t i = 0; i < ni; i++)
				force[i] = gsl_matrix_get(V, i, 0);
			frf_unit_max(force, ni);
		}
	} else {
		*why =
		    "the FRF matrix is rank deficient: the forces do not all reach the responses";
	}
	gsl_vector_free(ev);
	gsl_matrix_free(V);
	gsl_matrix_free(B);
	gsl_matrix_free(A);
	return rc == 0 ? 0 : -1;
}

int frf_mmif(const frf_matrix *f, double *lambda, const char **why)
{
	double *tmp;

	if (!f || !f->H || !lambda || f->no < f->ni) {
		*why = "the MMIF needs an FRF with at least as many responses as forces";
		return -1;
	}
	/* into a copy, so that a refusal half-way leaves lambda as it was */
	tmp = xmalloc(f->nline * f->ni * sizeof *tmp);
	for (size_t k = 0; k < f->nline; k++) {
		const double complex *h = f->H + k * f->no * f->ni;
		const char *w2;
		int finite = 1;

		for (size_t e = 0; e < f->no * f->ni; e++)
			finite = finite && isfinite(creal(h[e])) && isfinite(cimag(h[e]));
		if (!finite || frf_mmif_line(h, f->no, f->ni, tmp + k * f->ni, NULL, &w2))
			for (size_t j = 0; j < f->ni; j++)
				tmp[k * f->ni + j] = NAN;
	}
	memcpy(lambda, tmp, f->nline * f->ni * sizeof *tmp);
	free(tmp);
	return 0;
}

size_t frf_dips(const double *c, size_t stride, size_t k0, size_t k1, double threshold,
		size_t guard, size_t *line, double *at, size_t max)
{
	size_t nd = 0, cap = 0, *all = NULL;

	if (!c || !line || max == 0 || stride == 0)
		return 0;
	for (size_t k = k0 + 1; k + 1 <= k1 && k1 > 0; k++) {
		double a = c[(k - 1) * stride], m = c[k * stride], b = c[(k + 1) * stride];

		if (!isfinite(a) || !isfinite(m) || !isfinite(b) || !(m < threshold))
			continue;
		int lowest = m < a && m < b;

		for (size_t g = k > guard ? k - guard : 0; lowest && g <= k + guard && g <= k1; g++)
			if (g != k && g >= k0 && isfinite(c[g * stride]) && c[g * stride] < m)
				lowest = 0;
		if (lowest) {
			if (nd == cap) {
				cap = cap ? 2 * cap : 8;
				all = realloc(all, cap * sizeof *all);
				if (!all)
					abort();
			}
			all[nd++] = k;
		}
	}
	/* the deepest max, by a selection (dips are few) */
	while (nd > max) {
		size_t worst = 0;

		for (size_t d = 1; d < nd; d++)
			if (c[all[d] * stride] > c[all[worst] * stride])
				worst = d;
		memmove(all + worst, all + worst + 1, (nd - worst - 1) * sizeof *all);
		nd--;
	}
	for (size_t d = 0; d < nd; d++) {
		size_t k = all[d];
		double a = c[(k - 1) * stride], m = c[k * stride], b = c[(k + 1) * stride];
		double den = a - 2 * m + b;

		line[d] = k;
		if (at)
			at[d] = (double)k + (den > 0 ? 0.5 * (a - b) / den : 0);
	}
	free(all);
	return nd;
}

/* --------------------------------------------------------------- modes */

/* Solves min |A x - b| for the rows x cols A (cols <= rows), columns scaled
 * to unit norm first, since w_r^2, 2 zeta w_r and B differ by decades. */
static int frf_lsq(gsl_matrix *A, gsl_vector *b, gsl_vector *x)
{
	size_t cols = A->size2;
	gsl_vector *tau = gsl_vector_alloc(cols), *res = gsl_vector_alloc(A->size1);
	double *scale = xmalloc(cols * sizeof *scale);
	int rc;

	for (size_t j = 0; j < cols; j++) {
		gsl_vector_view col = gsl_matrix_column(A, j);
		double nrm = gsl_blas_dnrm2(&col.vector);

		scale[j] = nrm > 0 ? nrm : 1;
		gsl_vector_scale(&col.vector, 1 / scale[j]);
	}
	rc = gsl_linalg_QR_decomp(A, tau);
	if (rc == 0) {
		for (size_t j = 0; j < cols; j++)
			if (fabs(gsl_matrix_get(A, j, j)) < 1e-14)
				rc = -1;
	}
	if (rc == 0)
		rc = gsl_linalg_QR_lssolve(A, tau, b, x, res);
	if (rc == 0)
		for (size_t j = 0; j < cols; j++)
			gsl_vector_set(x, j, gsl_vector_get(x, j) / scale[j]);
	free(scale);
	gsl_vector_free(res);
	gsl_vector_free(tau);
	return rc;
}

int frf_mode_at(const frf_matrix *f, size_t k, size_t halfband, frf_mode *m, const char **why)
{
	double lam[FRF_MAX_CH], fr[FRF_MAX_CH];

	if (!f || !f->H || !m) {
		*why = "no FRF or no mode to fill";
		return -1;
	}
	if (k < 1 || k + 1 >= f->nline) {
		*why = "the dip is not inside the FRF's lines";
		return -1;
	}
	if (frf_mmif_line(f->H + k * f->no * f->ni, f->no, f->ni, lam, fr, why))
		return -1;
	return frf_mode_under(f, k, halfband, fr, m, why);
}

int frf_mode_under(const frf_matrix *f, size_t k, size_t halfband, const double *force, frf_mode *m,
		   const char **why)
{
	size_t ni, no, k0, k1, nl = 0, cols, rows;
	double fr[FRF_MAX_CH], p, q, wk, num = 0, den = 0;
	double complex *y, B[FRF_MAX_CH], acc = 0;
	double *w;
	frf_mode r;
	gsl_matrix *A;
	gsl_vector *b, *x;
	int rc = 0;

	if (!f || !f->H || !m) {
		*why = "no FRF or no mode to fill";
		return -1;
	}
	ni = f->ni;
	no = f->no;
	if (k < 1 || k + 1 >= f->nline) {
		*why = "the dip is not inside the FRF's lines";
		return -1;
	}
	if (halfband < 2) {
		*why = "the fitted band must reach at least 2 lines each side of the dip";
		return -1;
	}
	if (!force || ni > FRF_MAX_CH || no > FRF_MAX_CH) {
		*why = "no force, or more channels than the fit holds";
		return -1;
	}
	for (size_t i = 0; i < ni; i++) {
		if (!isfinite(force[i])) {
			*why = "the force has an entry that is not a number";
			return -1;
		}
		fr[i] = force[i];
	}

	k0 = k > halfband ? k - halfband : 1;
	k1 = k + halfband < f->nline - 1 ? k + halfband : f->nline - 1;
	w = xmalloc((k1 - k0 + 1) * sizeof *w);
	y = xmalloc((k1 - k0 + 1) * no * sizeof *y);
	for (size_t l = k0; l <= k1; l++) {
		int finite = 1;

		for (size_t o = 0; o < no; o++) {
			double complex s = 0;

			for (size_t i = 0; i < ni; i++)
				s += f->H[(l * no + o) * ni + i] * fr[i];
			finite = finite && isfinite(creal(s)) && isfinite(cimag(s));
			y[nl * no + o] = s;
		}
		if (finite)
			w[nl++] = 2 * M_PI * (double)l * f->df;
	}
	if (nl < 3) {
		*why = "fewer than 3 lines with an FRF around the dip";
		free(y);
		free(w);
		return -1;
	}

	/* unknowns: p = w_r^2, q = 2 zeta w_r, then Re B_o, Im B_o */
	cols = 2 + 2 * no;
	rows = 2 * no * nl;
	A = gsl_matrix_alloc(rows, cols);
	b = gsl_vector_alloc(rows);
	x = gsl_vector_alloc(cols);
	wk = 2 * M_PI * (double)k * f->df;
	p = wk * wk;
	q = 2 * 0.02 * wk; /* a start only: the passes below forget it */
	for (int it = 0; it < FRF_SK_ITER && rc == 0; it++) {
		double pn, qn;

		gsl_matrix_set_zero(A);
		for (size_t l = 0; l < nl; l++) {
			double wl = w[l], w2 = wl * wl;
			double wt = 1 / cabs(p - w2 + I * q * wl);

			for (size_t o = 0; o < no; o++) {
				double complex yy = y[l * no + o];
				size_t r0 = 2 * (l * no + o);

				/* y p + j q w y + w^2 B = w^2 y, real and imaginary parts */
				gsl_matrix_set(A, r0, 0, wt * creal(yy));
				gsl_matrix_set(A, r0, 1, -wt * wl * cimag(yy));
				gsl_matrix_set(A, r0, 2 + 2 * o, wt * w2);
				gsl_vector_set(b, r0, wt * w2 * creal(yy));
				gsl_matrix_set(A, r0 + 1, 0, wt * cimag(yy));
				gsl_matrix_set(A, r0 + 1, 1, wt * wl * creal(yy));
				gsl_matrix_set(A, r0 + 1, 3 + 2 * o, wt * w2);
				gsl_vector_set(b, r0 + 1, wt * w2 * cimag(yy));
			}
		}
		rc = frf_lsq(A, b, x);
		if (rc)
			break;
		pn = gsl_vector_get(x, 0);
		qn = gsl_vector_get(x, 1);
		if (!(pn > 0) || !(qn > 0)) {
			rc = -1;
			break;
		}
		if (fabs(pn - p) <= FRF_SK_TOL * p && fabs(qn - q) <= FRF_SK_TOL * q) {
			p = pn;
			q = qn;
			break;
		}
		p = pn;
		q = qn;
	}
	if (rc) {
		*why = "the fit found no resonance near the dip";
		goto done;
	}

	memset(&r, 0, sizeof r);
	r.freq_hz = sqrt(p) / (2 * M_PI);
	r.zeta = q / (2 * sqrt(p));
	r.k0 = k0;
	r.k1 = k1;
	memcpy(r.force, fr, ni * sizeof *fr);
	for (size_t o = 0; o < no; o++) {
		B[o] = gsl_vector_get(x, 2 + 2 * o) + I * gsl_vector_get(x, 3 + 2 * o);
		r.residue[o] = B[o];
		acc += B[o] * B[o];
	}
	/* the real shape: B turned by the angle that makes it most nearly real */
	for (size_t o = 0; o < no; o++)
		r.shape[o] = creal(B[o] * cexp(-I * 0.5 * carg(acc)));
	frf_unit_max(r.shape, no);
	{
		double complex sc[FRF_MAX_CH];

		for (size_t o = 0; o < no; o++)
			sc[o] = r.shape[o];
		r.complexity = 1 - frf_mac_c(B, sc, no);
	}
	for (size_t l = 0; l < nl; l++) {
		double w2 = w[l] * w[l];

		for (size_t o = 0; o < no; o++) {
			double complex model = -w2 * B[o] / (p - w2 + I * q * w[l]);
			double complex e = y[l * no + o] - model;

			num += creal(e * conj(e));
			den += creal(y[l * no + o] * conj(y[l * no + o]));
		}
	}
	r.rms = den > 0 ? sqrt(num / den) : 0;
	*m = r;
done:
	gsl_vector_free(x);
	gsl_vector_free(b);
	gsl_matrix_free(A);
	free(y);
	free(w);
	return rc ? -1 : 0;
}

/* ----------------------------------------------------------------- MAC */

double frf_mac(const double *a, const double *b, size_t n)
{
	double ab = 0, aa = 0, bb = 0;

	for (size_t i = 0; i < n; i++) {
		ab += a[i] * b[i];
		aa += a[i] * a[i];
		bb += b[i] * b[i];
	}
	return aa > 0 && bb > 0 ? ab * ab / (aa * bb) : 0;
}

double frf_mac_c(const double complex *a, const double complex *b, size_t n)
{
	double complex ab = 0;
	double aa = 0, bb = 0;

	for (size_t i = 0; i < n; i++) {
		ab += conj(a[i]) * b[i];
		aa += creal(conj(a[i]) * a[i]);
		bb += creal(conj(b[i]) * b[i]);
	}
	return aa > 0 && bb > 0 ? creal(ab * conj(ab)) / (aa * bb) : 0;
}
