/*
 * tests/unit/test_modal_frf.c - the modal bench's signal processing
 * (labs/modal_frf.h), against closed forms and a simulation written here:
 *
 * The structure is a fixed-free chain of 3 equal masses m on 3
 * equal springs k (ground-1, 1-2, 2-3), whose modes are closed forms:
 * w_r = 2 sqrt(k/m) sin((2r - 1) pi / 14), phi_jr = sin(j (2r - 1) pi / 7).
 * Its damping is proportional, C = alpha M + beta K, so that
 * zeta_r = alpha / (2 w_r) + beta w_r / 2, and its accelerance is
 * -w^2 (K - w^2 M + j w C)^-1, inverted here by Cramer's rule.
 *
 * Three shakers, one on each mass, are driven by independent white noise
 * through 4th-order Butterworth low-pass filters (60 Hz); the filters and
 * the chain are one linear state-space system, advanced between samples by
 * its exact exponential (Van Loan's block exponential, the noise held
 * between samples). The force records are the filters' outputs and the
 * accelerations M^-1 (f - C v - K x), both exact at the sampling instants;
 * the filters keep the forces clear of the Nyquist frequency, so that the
 * sampled records' FRF is the continuous one.
 *
 *  - H1 agrees with the closed-form accelerance within 1 % on the lines of
 *    2..50 Hz where |H| is above a tenth of its largest (away from the
 *    antiresonances); the multiple coherence is above 0.99 there;
 *  - with white noise of sigma on each accelerometer the response PSD rises
 *    by the closed form 2 sigma^2 / fs, and the coherence falls to
 *    1 - (2 sigma^2 / fs) / Gxx, as theory says for output noise;
 *  - the MMIF of the closed-form matrix is 0 at each undamped w_r with
 *    the force M phi_r; its dips, on H1 as on the closed form, lie within a
 *    line of f_r, and H1's appropriated forces are M phi_r (MAC);
 *  - the single-mode fit at each dip gives f_r within 0.5 % and zeta_r
 *    within 5 % from H1 (and nearly exactly from the closed form), the
 *    shape with MAC above 0.999;
 *  - the MAC of vectors worked out by hand; bad input refused, saying
 *    why, with nothing written.
 */
#include <complex.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/modal_frf.h"
#include "check.h"

#define ND      3 /* masses = shakers = accelerometers */
#define NF      4 /* filter states per shaker */
#define NS      (ND * NF + 2 * ND)
#define FS      256.0
#define NFFT    32768
#define NSAMP   (NFFT * 42) /* 83 half-overlapped segments */
#define MASS    1.0
#define KSPR    12800.0
#define FCUT    60.0
#define SIGMA_N 1.0 /* accelerometer noise, m/s^2 rms */

static double alpha_c, beta_c; /* C = alpha M + beta K */
static double Kmat[ND][ND], Cmat[ND][ND];

/* ------------------------------------------------------ closed forms */

static double w_r(int r)
{
	return 2 * sqrt(KSPR / MASS) * sin((2 * r - 1) * M_PI / 14);
}

static double phi(int j, int r) /* j, r from 1 */
{
	return sin(j * (2 * r - 1) * M_PI / 7);
}

static double zeta_r(int r)
{
	return alpha_c / (2 * w_r(r)) + beta_c * w_r(r) / 2;
}

static void chain(void)
{
	double z1 = 0.06, z3 = 0.05, w1 = w_r(1), w3 = w_r(3);

	/* zeta = alpha/(2w) + beta w/2 through (w1, z1) and (w3, z3) */
	beta_c = 2 * (z3 * w3 - z1 * w1) / (w3 * w3 - w1 * w1);
	alpha_c = 2 * z1 * w1 - beta_c * w1 * w1;
	memset(Kmat, 0, sizeof Kmat);
	for (int j = 0; j < ND; j++) {
		Kmat[j][j] = j < ND - 1 ? 2 * KSPR : KSPR;
		if (j > 0)
			Kmat[j][j - 1] = Kmat[j - 1][j] = -KSPR;
	}
	for (int i = 0; i < ND; i++)
		for (int j = 0; j < ND; j++)
			Cmat[i][j] = alpha_c * (i == j ? MASS : 0) + beta_c * Kmat[i][j];
}

/* The closed-form accelerance at w: -w^2 (K - w^2 M + j w C)^-1 by
 * cofactors. */
static void accelerance(double w, double complex h[ND][ND])
{
	double complex d[ND][ND], det;

	for (int i = 0; i < ND; i++)
		for (int j = 0; j < ND; j++)
			d[i][j] = Kmat[i][j] - (i == j ? w * w * MASS : 0) + I * w * Cmat[i][j];
	det = d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
	      d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
	      d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
	for (int i = 0; i < ND; i++)
		for (int j = 0; j < ND; j++) {
			int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
			/* inverse = adjugate / det; cyclic indices give the signed cofactor */
			double complex cof = d[r0][c0] * d[r1][c1] - d[r0][c1] * d[r1][c0];

			h[i][j] = -w * w * cof / det;
		}
}

/* ------------------------------------------------------- simulation */

static uint64_t rng = 0x9e3779b97f4a7c15ull;

static double uniform(void)
{
	rng ^= rng << 13;
	rng ^= rng >> 7;
	rng ^= rng << 17;
	return ((double)(rng >> 11) + 0.5) / 9007199254740992.0;
}

static double gauss(void)
{
	return sqrt(-2 * log(uniform())) * cos(2 * M_PI * uniform());
}

static double *force[ND], *acc[ND], *noisy[ND];

/* The exact discrete system z+ = Ad z + Bd u over one sample, from
 * exp([[A, B], [0, 0]] h) (Van Loan), u the noise held over the sample. */
static void simulate(void)
{
	int nb = NS + ND;
	gsl_matrix *Aa = gsl_matrix_calloc(nb, nb), *E = gsl_matrix_alloc(nb, nb);
	double wc = 2 * M_PI * FCUT, zf[2] = { 0.38268343, 0.92387953 }; /* Butterworth 4 */
	double z[NS] = { 0 }, zn[NS], u[ND];
	double h = 1 / FS;
	int xo = ND * NF, vo = ND * NF + ND;

	for (int i = 0; i < ND; i++) {
		int s = i * NF; /* s1, s1', s2, s2' */

		gsl_matrix_set(Aa, s, s + 1, 1);
		gsl_matrix_set(Aa, s + 1, s, -wc * wc);
		gsl_matrix_set(Aa, s + 1, s + 1, -2 * zf[0] * wc);
		gsl_matrix_set(Aa, s + 1, NS + i, wc * wc);
		gsl_matrix_set(Aa, s + 2, s + 3, 1);
		gsl_matrix_set(Aa, s + 3, s + 2, -wc * wc);
		gsl_matrix_set(Aa, s + 3, s + 3, -2 * zf[1] * wc);
		gsl_matrix_set(Aa, s + 3, s, wc * wc);
	}
	for (int j = 0; j < ND; j++) {
		gsl_matrix_set(Aa, xo + j, vo + j, 1);
		for (int l = 0; l < ND; l++) {
			gsl_matrix_set(Aa, vo + j, xo + l, -Kmat[j][l] / MASS);
			gsl_matrix_set(Aa, vo + j, vo + l, -Cmat[j][l] / MASS);
		}
		gsl_matrix_set(Aa, vo + j, j * NF + 2, 1 / MASS); /* the force on mass j */
	}
	gsl_matrix_scale(Aa, h);
	gsl_linalg_exponential_ss(Aa, E, GSL_PREC_DOUBLE);

	for (int j = 0; j < ND; j++) {
		force[j] = malloc(NSAMP * sizeof(double));
		acc[j] = malloc(NSAMP * sizeof(double));
		noisy[j] = malloc(NSAMP * sizeof(double));
	}
	/* run in from rest for 4 s so that the records start in steady state */
	for (long t = -4 * (long)FS; t < NSAMP; t++) {
		if (t >= 0)
			for (int j = 0; j < ND; j++) {
				double a = force[j][t] = z[j * NF + 2];

				for (int l = 0; l < ND; l++)
					a -= Kmat[j][l] * z[xo + l] + Cmat[j][l] * z[vo + l];
				acc[j][t] = a / MASS;
				noisy[j][t] = acc[j][t] + SIGMA_N * gauss();
			}
		for (int i = 0; i < ND; i++)
			u[i] = gauss();
		for (int r = 0; r < NS; r++) {
			double s = 0;

			for (int c = 0; c < NS; c++)
				s += gsl_matrix_get(E, r, c) * z[c];
			for (int i = 0; i < ND; i++)
				s += gsl_matrix_get(E, r, NS + i) * u[i];
			zn[r] = s;
		}
		memcpy(z, zn, sizeof z);
	}
	gsl_matrix_free(E);
	gsl_matrix_free(Aa);
}

/* ---------------------------------------------------------- checks */

static size_t line_of(double hz, double df)
{
	return (size_t)lround(hz / df);
}

static void test_h1(const frf_matrix *f)
{
	double worst = 0, cohmin = 1;
	size_t nchk = 0;

	for (int o = 0; o < ND; o++)
		for (int i = 0; i < ND; i++) {
			double hmax = 0;

			for (size_t k = line_of(2, f->df); k <= line_of(50, f->df); k++) {
				double complex h[ND][ND];

				accelerance(2 * M_PI * k * f->df, h);
				hmax = fmax(hmax, cabs(h[o][i]));
			}
			for (size_t k = line_of(2, f->df); k <= line_of(50, f->df); k++) {
				double complex h[ND][ND];
				double complex e = f->H[(k * ND + o) * ND + i];

				double lmax = 0;

				accelerance(2 * M_PI * k * f->df, h);
				for (int a = 0; a < ND; a++)
					for (int b = 0; b < ND; b++)
						lmax = fmax(lmax, cabs(h[a][b]));
				/* away from antiresonances: of this FRF, and of the matrix,
				 * where an entry is small beside the others at its line and
				 * takes their leakage noise (the seed's chain drives mode 1
				 * at mass 1 with 0.43 of the amplitude at mass 3) */
				if (cabs(h[o][i]) < 0.1 * hmax || cabs(h[o][i]) < 0.25 * lmax)
					continue;
				worst = fmax(worst, cabs(e - h[o][i]) / cabs(h[o][i]));
				cohmin = fmin(cohmin, f->coh[k * ND + o]);
				nchk++;
			}
		}
	check(nchk > 3000, "H1 compared on %zu lines of the 9 FRFs", nchk);
	check(worst < 0.01, "H1 within 1 %% of -w^2 (K - w^2 M + j w C)^-1: worst %.3g %%",
	      100 * worst);
	check(cohmin > 0.99, "multiple coherence without noise above 0.99: least %.5f", cohmin);
}

static void test_noise(const frf_matrix *clean, const frf_matrix *f)
{
	double gnn = 2 * SIGMA_N * SIGMA_N / FS, rise = 0, dev = 0, mean = 0;
	size_t n = 0;

	for (size_t k = line_of(2, f->df); k <= line_of(50, f->df); k++)
		for (int o = 0; o < ND; o++) {
			double gx = f->gxx[k * ND + o];

			rise += (gx - clean->gxx[k * ND + o]) / gnn;
			/* the estimate of a multiple coherence on q inputs from nd
			 * averages is biased up by about (q / nd)(1 - gamma^2)
			 * (Bendat and Piersol) */
			dev += f->coh[k * ND + o] -
			       (1 - (gnn / gx) * (1 - (double)ND / (double)f->nseg));
			mean += f->coh[k * ND + o];
			n++;
		}
	check_rel(rise / n, 1, 0.05, "response PSD rises by 2 sigma^2/fs under output noise");
	check(mean / n < 0.95, "coherence falls under output noise: mean %.3f", mean / n);
	check_abs(dev / n, 0, 0.01,
		  "coherence is 1 - Gnn/Gxx (less the estimate's bias) on average");
}

/* The closed-form matrix on f's lines, as an frf_matrix (H only). */
static void closed_frf(const frf_matrix *f, frf_matrix *c)
{
	memset(c, 0, sizeof *c);
	*c = (frf_matrix){
		.ni = ND, .no = ND, .nfft = f->nfft, .nline = f->nline, .fs = f->fs, .df = f->df
	};
	c->H = malloc(f->nline * ND * ND * sizeof *c->H);
	for (size_t k = 0; k < f->nline; k++) {
		double complex h[ND][ND];

		accelerance(2 * M_PI * k * f->df, h);
		memcpy(c->H + k * ND * ND, h, sizeof h);
	}
}

static void mphi(int r, double *v)
{
	for (int j = 0; j < ND; j++)
		v[j] = MASS * phi(j + 1, r);
}

static void test_mmif(const frf_matrix *f, const char *what, double mac_min, size_t *dipline)
{
	double *lam = malloc(f->nline * ND * sizeof *lam), at[8];
	size_t line[8], nd;
	const char *why = NULL;

	check(frf_mmif(f, lam, &why) == 0, "%s: MMIF computed (%s)", what, why ? why : "");
	nd = frf_dips(lam, ND, line_of(1, f->df), line_of(60, f->df), 0.5, line_of(0.5, f->df),
		      line, at, 8);
	check(nd == 3, "%s: 3 MMIF dips below 0.5 between 1 and 60 Hz (%zu)", what, nd);
	for (size_t d = 0; d < nd && d < 3; d++) {
		int r = (int)d + 1;
		double fr = w_r(r) / (2 * M_PI), mp[ND], fv[ND], l[ND];

		check_abs(line[d] * f->df, fr, f->df, "%s: dip %d at f_%d within a line", what, r,
			  r);
		check_abs(at[d] * f->df, fr, f->df, "%s: refined dip %d within a line", what, r);
		mphi(r, mp);
		frf_mmif_line(f->H + line[d] * ND * ND, ND, ND, l, fv, &why);
		check(frf_mac(fv, mp, ND) > mac_min,
		      "%s: appropriated force at dip %d is M phi_%d: MAC %.6f", what, r, r,
		      frf_mac(fv, mp, ND));
		dipline[d] = line[d];
	}
	free(lam);
}

static void test_mmif_exact(void)
{
	for (int r = 1; r <= ND; r++) {
		double complex h[ND][ND];
		double l[ND], fv[ND], mp[ND];
		const char *why = NULL;

		accelerance(w_r(r), h);
		check(frf_mmif_line(&h[0][0], ND, ND, l, fv, &why) == 0, "MMIF at w_%d", r);
		check_abs(l[0], 0, 1e-10, "MMIF is 0 at the undamped w_%d", r);
		check(l[1] > 0.01, "only one force pattern nulls the real part at w_%d (%.3g)", r,
		      l[1]);
		mphi(r, mp);
		check(frf_mac(fv, mp, ND) > 1 - 1e-9, "the force at w_%d is M phi_%d (MAC %.12f)",
		      r, r, frf_mac(fv, mp, ND));
	}
}

static void test_modes(const frf_matrix *f, const size_t *dip, const char *what, double tf,
		       double tz)
{
	for (int r = 1; r <= ND; r++) {
		frf_mode m;
		const char *why = NULL;
		double ph[ND];

		if (!check(frf_mode_at(f, dip[r - 1], 80, &m, &why) == 0, "%s: mode %d fitted (%s)",
			   what, r, why ? why : ""))
			continue;
		for (int j = 0; j < ND; j++)
			ph[j] = phi(j + 1, r);
		check_rel(m.freq_hz, w_r(r) / (2 * M_PI), tf, "%s: f_%d", what, r);
		check_rel(m.zeta, zeta_r(r), tz, "%s: zeta_%d", what, r);
		check(frf_mac(m.shape, ph, ND) > 0.999, "%s: shape %d MAC %.6f", what, r,
		      frf_mac(m.shape, ph, ND));
		check(m.complexity < 1e-3, "%s: shape %d is real (complexity %.2g)", what, r,
		      m.complexity);
	}
}

static void test_mac(void)
{
	double a[2] = { 1, 0 }, b[2] = { 1, 1 }, c[2] = { 0, 3 }, z[2] = { 0, 0 };
	double complex ca[2] = { 1, I }, cb[2] = { I, -1 }, cc[2] = { 1, -I };

	check_abs(frf_mac(a, b, 2), 0.5, 1e-15, "MAC of (1,0) and (1,1)");
	check_abs(frf_mac(a, c, 2), 0, 1e-15, "MAC of orthogonal shapes");
	check_abs(frf_mac(b, b, 2), 1, 1e-15, "MAC of a shape with itself");
	check_abs(frf_mac(a, z, 2), 0, 0, "MAC with a zero shape");
	check_abs(frf_mac_c(ca, cb, 2), 1, 1e-15, "complex MAC of v and j v");
	check_abs(frf_mac_c(ca, cc, 2), 0, 1e-15, "complex MAC of (1, j) and (1, -j)");
}

static void test_refusals(void)
{
	double r0[64] = { 0 }, bad[64] = { 0 };
	const double *f1[1] = { r0 }, *fb[1] = { bad };
	frf_matrix out, keep;
	const char *why = NULL;
	double complex h[2] = { 1, 2 };
	double lam[2] = { 7, 7 };
	frf_mode m, mk;

	for (int t = 0; t < 64; t++)
		r0[t] = bad[t] = sin(t);
	bad[30] = NAN;
	memset(&out, 0x5a, sizeof out);
	keep = out;
	check(frf_h1(f1, 1, f1, 1, 64, 100, 64, 0.5, &out, &why) == -1 && why &&
		  strstr(why, "too short"),
	      "one segment refused");
	check(frf_h1(f1, 1, fb, 1, 64, 100, 16, 0.5, &out, &why) == -1 &&
		  strstr(why, "not a number"),
	      "a NAN sample refused");
	check(frf_h1(f1, 1, f1, 1, 64, 100, 16, 1.0, &out, &why) == -1 && strstr(why, "overlap"),
	      "overlap 1 refused");
	check(frf_h1(f1, 0, f1, 1, 64, 100, 16, 0.5, &out, &why) == -1 && strstr(why, "forces"),
	      "no forces refused");
	check(frf_h1(f1, 1, f1, 1, 64, -1, 16, 0.5, &out, &why) == -1 && strstr(why, "sampling"),
	      "negative sampling rate refused");
	check(memcmp(&out, &keep, sizeof out) == 0, "a refused H1 writes nothing");
	check(frf_mmif_line(h, 1, 2, lam, NULL, &why) == -1 && strstr(why, "as many responses"),
	      "MMIF with fewer responses than forces refused");
	check(lam[0] == 7 && lam[1] == 7, "a refused MMIF writes nothing");
	{
		frf_matrix f = { .ni = 1, .no = 1, .nline = 4, .df = 1, .H = h };

		memset(&m, 0x5a, sizeof m);
		mk = m;
		check(frf_mode_at(&f, 0, 5, &m, &why) == -1 && strstr(why, "inside"),
		      "a dip at line 0 refused");
		check(frf_mode_at(&f, 1, 1, &m, &why) == -1 && strstr(why, "2 lines"),
		      "a band of one line refused");
		check(memcmp(&m, &mk, sizeof m) == 0, "a refused mode writes nothing");
	}
}

int main(void)
{
	frf_matrix clean, noise, exact;
	const double *fp[ND], *ap[ND], *np[ND];
	const char *why = NULL;
	size_t dip_h1[ND] = { 0 }, dip_exact[ND] = { 0 };

	gsl_set_error_handler_off();
	chain();
	simulate();
	for (int j = 0; j < ND; j++) {
		fp[j] = force[j];
		ap[j] = acc[j];
		np[j] = noisy[j];
	}
	if (!check(frf_h1(fp, ND, ap, ND, NSAMP, FS, NFFT, 0.5, &clean, &why) == 0,
		   "H1 of the clean records (%s)", why ? why : ""))
		return check_done();
	check(clean.nseg == 83 && clean.nline == NFFT / 2 + 1 && clean.df == FS / NFFT,
	      "83 segments, %d lines of %g Hz", NFFT / 2 + 1, FS / NFFT);
	test_h1(&clean);
	check(frf_h1(fp, ND, np, ND, NSAMP, FS, NFFT, 0.5, &noise, &why) == 0,
	      "H1 of the noisy records");
	test_noise(&clean, &noise);
	test_mmif_exact();
	closed_frf(&clean, &exact);
	test_mmif(&exact, "closed form", 0.999, dip_exact);
	/* an estimate, read at a line up to df/2 from w_r */
	test_mmif(&clean, "H1", 0.99, dip_h1);
	test_modes(&exact, dip_exact, "closed form", 1e-6, 1e-4);
	test_modes(&clean, dip_h1, "H1", 0.005, 0.05);
	test_mac();
	test_refusals();
	free(exact.H);
	frf_free(&clean);
	frf_free(&noise);
	for (int j = 0; j < ND; j++) {
		free(force[j]);
		free(acc[j]);
		free(noisy[j]);
	}
	return check_done();
}
