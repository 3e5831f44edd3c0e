/*
 * labs/modal_fit.h - the modal bench's NL-RDM fit, apart from any bench
 * state: steps 3 and 4 of the NL-RDM procedure (the seed's eqs (5) and (6)):
 *
 *  - the modal transformation p = pinv(Phi) x and f = Phi^T F;
 *  - velocity and displacement from a sampled acceleration, integrated with
 *    the drift an accelerometer's offset and slow drift would leave removed;
 *  - the least-squares fit of one mode's equation (5),
 *        m_r p_r'' + c_r p_r' + k_r p_r + sum_j A_j psi_j(p) = f_r,
 *    for c_r, k_r and the A_j of the nonlinear terms psi_j of eq (6), m_r
 *    known, with a term that the readings cannot identify found and named.
 *
 * Matrices are row-major arrays of doubles. A series of samples is stored
 * sample by sample: sample k of a quantity with n components is
 * x[k * n + 0 .. k * n + n - 1]. Modes are numbered from 0 in the arrays and
 * from 1 in the names printed (as the seed numbers them).
 *
 * Every function that can refuse returns 0, or -1 with a sentence in *why,
 * and then has changed nothing it was given to write (but mf_fit_mode's
 * fit, which then says what was wrong).
 */
#ifndef LAB_MODAL_FIT_H
#define LAB_MODAL_FIT_H

#include <stddef.h>

#define MF_MAX_MODES 8  /* modes one fit may name (the bench has 3) */
#define MF_MAX_TERMS 64 /* nonlinear terms in one fit: 8 modes' full cubic basis */
#define MF_MAX_DRIFT 3  /* highest degree of acceleration drift removed */
/* A singular value of the regressor, its columns scaled to unit length,
 * below MF_RCOND times the largest marks a combination of terms the
 * readings cannot tell apart. Far above the 1e-16 of rounding, far below
 * the 1e-3 or so a term that moves at all gives. */
#define MF_RCOND 1e-9

/* pinv: the Moore-Penrose pseudo-inverse (nr x n) of phi (n x nr, n >= nr:
 * at least as many sensors as modes), by the SVD. Refused if phi's columns
 * are not independent (a singular value below MF_RCOND times the largest):
 * the modes could then not be told apart from these sensors. */
int mf_pinv(const double *phi, size_t n, size_t nr, double *pinv, const char **why);

/* y_k = A x_k for ns samples: A is rows x cols, x has cols components a
 * sample, y rows. p = pinv(Phi) x is mf_apply(pinv, nr, n, ...). */
void mf_apply(const double *a, size_t rows, size_t cols, const double *x, size_t ns, double *y);

/* f_k = Phi^T F_k for ns samples: phi n x nr, F n a sample, f nr a sample. */
void mf_modal_force(const double *phi, size_t n, size_t nr, const double *force, size_t ns,
		    double *f);

/* Velocity and displacement of ns >= MF_MIN_SAMPLES acceleration samples
 * taken dt apart, a drift of degree drift (0: an offset; 1: an offset and a
 * linear drift; at most MF_MAX_DRIFT) in the acceleration allowed for.
 * The acceleration loses its least-squares polynomial of degree drift in
 * time (into acc_out: the p'' a fit should use with this p' and p); each
 * integral is made by a fourth-order rule and loses its least-squares
 * polynomial of degree drift + 1 (velocity) and drift + 2 (displacement),
 * which hold the drift's integrals and the constants of integration
 * (labs/modal_fit.c says why this and not a frequency-domain high-pass).
 * What comes back is the true signals less their own least-squares
 * projection on those polynomials, which is small when the record holds
 * many cycles. acc_out, vel or disp may be NULL. */
#define MF_MIN_SAMPLES 16
int mf_integrate(const double *acc, size_t ns, double dt, int drift, double *acc_out, double *vel,
		 double *disp, const char **why);

/* A nonlinear term of eq (6): p_s^i p_t^j, at most two modes and of total
 * degree 2 or 3. A single-mode term has j = 0 (t is then ignored); a two-
 * mode term has s < t and i, j >= 1. */
typedef struct mf_term {
	int s, i, t, j;
} mf_term;

/* psi(p) of one sample p (nr components). */
double mf_term_value(const mf_term *term, const double *p);
/* "p1^3", "p1^2 p2", "p2 p3^2": 0, or -1 when the term is not one of eq
 * (6)'s. */
int mf_term_name(const mf_term *term, char *buf, size_t size);

/* Eq (6)'s basis over nr modes, of degrees min_deg..max_deg (2..3): per
 * degree, the single-mode powers p_s^d for each s, then for each pair s < t
 * the products p_s^i p_t^(d-i), i from d - 1 down to 1. Returns the count
 * written to terms (at most max), or -1 with *why. */
int mf_basis(size_t nr, int min_deg, int max_deg, mf_term *terms, size_t max, const char **why);

#define MF_MAX_COLS (MF_MAX_TERMS + 2 + MF_MAX_DRIFT + 3)

typedef struct mf_fit {
	double c, k;            /* mode r's modal damping and stiffness */
	double A[MF_MAX_TERMS]; /* the amplitude of each term, in the order given */
	size_t nterms;
	double drift[MF_MAX_DRIFT + 3]; /* N: the drift columns' coefficients, in u^0.. */
	size_t ndrift;
	double rms;    /* rms of f_r - m_r p_r'' - c p_r' - k p_r - sum A psi: N */
	double rel;    /* rms over the rms of f_r - m_r p_r'', the part fitted */
	double cond;   /* largest over smallest singular value, columns scaled */
	int rank;      /* of the regressor: nterms + 2 when the fit is sound */
	int singular;  /* -1: none; 0: c (p_r'); 1: k (p_r); 2 + j: term j;
			  2 + nterms + q: the drift's u^q */
	char why[256]; /* the sentence given when the fit is refused */
} mf_fit;

/* Fits mode r (0-based, r < nr) over ns samples of p, p' and p'' (nr
 * components each) and f_r (one a sample: mode r's modal force), m_r known.
 * The unknowns are c, k and A of terms[0..nterms-1] (every mode they name
 * < nr), and, when drift_deg >= 0, a polynomial of that degree in
 * u = 2 k / (ns - 1) - 1 (the record's time on [-1, 1]). That polynomial is
 * for readings made by mf_integrate: its p, p' and p'' are the truth less a
 * polynomial of degree drift + 2 at most, so eq (5)'s residual holds
 * m e'' + c e' + k e, a polynomial of that degree, which these columns take
 * up instead of c, k and the A's; give drift + 2. -1 for exact readings.
 * ns must exceed the unknowns. When the regressor is rank-deficient
 * the fit is refused: fit->singular names the column most involved in the
 * unidentifiable combination, fit->why the terms involved, and c, k, A are
 * NAN. 0, or -1 with *why (fit->why too when fit is not NULL). */
int mf_fit_mode(const double *p, const double *pd, const double *pdd, const double *fr, size_t ns,
		size_t nr, size_t r, double m_r, const mf_term *terms, size_t nterms, int drift_deg,
		mf_fit *fit, const char **why);

#endif
