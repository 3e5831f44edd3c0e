/*
 * labs/modal_frf.h - the modal bench's signal processing, apart from any
 * bench state: the H1 estimate of a multi-input multi-output FRF matrix from
 * sampled forces and accelerations (Hann-windowed, overlapped segments), its
 * multiple and ordinary coherence, the Multivariate Mode Indicator Function
 * (MMIF) with its dips and appropriated force vectors, modal parameters from
 * an FRF matrix, and the MAC (labs/modal_frf.c says how each is done).
 *
 * An FRF matrix on nline frequency lines is stored line by line, each line
 * an no x ni matrix row by row: H[(k * no + o) * ni + i] is output o over
 * input i at line k, frequency k * df. The outputs are accelerations, so H
 * is an accelerance (m/s^2/N when the records are in those units).
 *
 * Every function refuses bad input with a sentence in *why (a static
 * string) and returns -1, having written nothing it was given.
 */
#ifndef LAB_MODAL_FRF_H
#define LAB_MODAL_FRF_H

#include <complex.h>
#include <stddef.h>

#define FRF_MAX_CH   16 /* inputs or outputs at most */
#define FRF_MIN_SEGS 2  /* coherence from one segment is 1 by construction */
#define FRF_MIN_NFFT 16

/* An FRF matrix with its coherences and auto-spectra (frf_h1 fills it;
 * frf_free frees it). A line whose force cross-spectral matrix is
 * singular (no force there) has H and the coherences NAN. */
typedef struct frf_matrix {
	size_t ni, no;     /* inputs (forces), outputs (accelerations) */
	size_t nfft;       /* segment length, samples */
	size_t nline;      /* nfft / 2 + 1 lines, from 0 to fs / 2 */
	size_t nseg;       /* segments averaged */
	double fs, df;     /* sampling rate and line spacing, Hz */
	double complex *H; /* nline x no x ni, H1 = Gxf Gff^-1 */
	double *coh;       /* nline x no: multiple coherence of each output */
	double *coh_ord;   /* nline x no x ni: ordinary coherence */
	double *gff;       /* nline x ni: one-sided auto PSD of each force, N^2/Hz */
	double *gxx;       /* nline x no: of each response, (m/s^2)^2/Hz */
} frf_matrix;

/* H1 from ni force records force[i][0..n-1] and no response records
 * resp[o][0..n-1] sampled at fs Hz: segments of nfft samples, overlapping by
 * the fraction overlap in [0, 1), each Hann-windowed; the cross- and
 * auto-spectra are averaged over the segments. 0, or -1 with *why. */
int frf_h1(const double *const *force, size_t ni, const double *const *resp, size_t no, size_t n,
	   double fs, size_t nfft, double overlap, frf_matrix *out, const char **why);
void frf_free(frf_matrix *f);

/* The MMIF of one line's no x ni matrix h (row by row; no >= ni): the ni
 * eigenvalues lambda of Re(h)^T Re(h) f = lambda (Re(h)^T Re(h) +
 * Im(h)^T Im(h)) f in increasing order, in [0, 1], and (force, if not NULL)
 * the eigenvector of the smallest, scaled to its largest entry +1. */
int frf_mmif_line(const double complex *h, size_t no, size_t ni, double *lambda, double *force,
		  const char **why);

/* The MMIF of every line of f: lambda[k * ni + j] (NAN on a line that has
 * no H). 0, or -1 with *why. */
int frf_mmif(const frf_matrix *f, double *lambda, const char **why);

/* The dips of a curve c (line k at c[k * stride]): the lines k0 < k < k1
 * where c is below threshold, below both its neighbours (which must be
 * numbers) and lowest of the lines within guard on either side (so that the
 * estimate's random ripple on one broad dip makes no second), at most max of them, the deepest
 * kept, in increasing k. Each dip's frequency, refined by the parabola through it and its two
 * neighbours, in at[] (in lines: multiply by df for Hz), if at is not NULL. The number of dips. */
size_t frf_dips(const double *c, size_t stride, size_t k0, size_t k1, double threshold,
		size_t guard, size_t *line, double *at, size_t max);

/* One mode from an FRF matrix. */
typedef struct frf_mode {
	double freq_hz;                     /* undamped natural frequency */
	double zeta;                        /* viscous damping ratio */
	double force[FRF_MAX_CH];           /* the appropriated force (ni), largest +1 */
	double complex residue[FRF_MAX_CH]; /* no: B_o of the fit, see below */
	double shape[FRF_MAX_CH];           /* no: the real shape, largest entry +1 */
	double complexity;                  /* 1 - MAC(residue, shape): 0 for a real mode */
	double rms;                         /* rms misfit of the fit over |y| rms, band */
	size_t k0, k1;                      /* the lines fitted */
} frf_mode;

/* The mode whose MMIF dip is at line k of f: the appropriated force f_r at
 * that line (frf_mmif_line), the response y_o = sum_i H_oi f_r,i to it on the
 * lines within halfband lines of k, and the single-mode accelerance
 * y_o = -w^2 B_o / (w_r^2 - w^2 + 2 j zeta w_r w) fitted to every y_o at
 * once by rational-fraction least squares. 0, or -1 with *why. */
int frf_mode_at(const frf_matrix *f, size_t k, size_t halfband, frf_mode *m, const char **why);

/* The same fit with a force of the caller's (ni entries) in place of the
 * MMIF's at line k: a force nearer the one that excites the mode alone
 * leaves less of the other modes in y, and so in the shape. */
int frf_mode_under(const frf_matrix *f, size_t k, size_t halfband, const double *force, frf_mode *m,
		   const char **why);

/* The modal assurance criterion |a^H b|^2 / ((a^H a)(b^H b)) of two
 * shapes of n entries, real (frf_mac) or complex (frf_mac_c); 0 when either
 * is zero. */
double frf_mac(const double *a, const double *b, size_t n);
double frf_mac_c(const double complex *a, const double complex *b, size_t n);

#endif
