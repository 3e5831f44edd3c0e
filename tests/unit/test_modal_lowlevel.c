/*
 * tests/unit/test_modal_lowlevel.c - the modal bench's low-level tests and
 * force appropriation (labs/modal_lowlevel.c), driven through lab_modal's
 * ops (create, set, act, advance, record) and read by field name. With
 * ideal 1, on the supported, grounded and free-free chains off their
 * defaults (light and heavy masses, zeta near 1 % and 5 %): the modes
 * against the eigen-solution of M and K built here (gsl_eigen_gensymmv),
 * the damping against phi^T C phi / (2 m_r w_r) with C built here as
 * labs/modal.md "Model" says, the shapes by MAC, the modal masses; H1
 * against the closed-form accelerance -w^2 (K - w^2 M + j w C)^-1; the
 * support mode and its lines; the free-free rigid mode from the mass line;
 * appropriate; a heavily damped chain; the stepped-sine test's H against
 * the closed form, with ideal 1 and with the real instruments; and each
 * refusal changes nothing.
 */
#include <complex.h>
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/modal.h"
#include "check.h"

/* ------------------------------------------- the structure, built here */

typedef struct truth {
	int n, rigid;
	double M[3][3], K[3][3], C[3][3];
	double f[3], zeta[3], phi[3][3], m[3]; /* phi[r][i], largest +1 */
} truth;

/* M, K, C from the parameters as labs/modal.md "Model" has them, and the
 * modes by gsl_eigen_gensymmv. */
static void build(const double *p, truth *t)
{
	int kase = (int)p[MODAL_CASE], n = 3;
	double a = p[MODAL_K12], b = p[MODAL_K23], ks = 0, e1 = 0, e3 = 0;
	double Ks[3][3];

	memset(t, 0, sizeof *t);
	if (kase == MODAL_SUPPORTED)
		ks = p[MODAL_KS];
	if (kase == MODAL_GROUNDED)
		e1 = a, e3 = b;
	double k[3][3] = { { a + e1, -a, 0 }, { -a, a + b, -b }, { 0, -b, b + e3 } };
	memcpy(Ks, k, sizeof k); /* the structure's own springs */
	memcpy(t->K, k, sizeof k);
	t->K[0][0] += ks;
	t->K[2][2] += ks;
	t->M[0][0] = p[MODAL_M1];
	t->M[1][1] = p[MODAL_M2];
	t->M[2][2] = p[MODAL_M3];
	t->n = n;
	t->rigid = kase == MODAL_FREEFREE || kase == MODAL_SUPPORTED;
	{
		gsl_matrix *A = gsl_matrix_alloc(3, 3), *B = gsl_matrix_alloc(3, 3);
		gsl_matrix *V = gsl_matrix_alloc(3, 3);
		gsl_vector *ev = gsl_vector_alloc(3);
		gsl_eigen_gensymmv_workspace *w = gsl_eigen_gensymmv_alloc(3);

		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++) {
				gsl_matrix_set(A, i, j, t->K[i][j]);
				gsl_matrix_set(B, i, j, t->M[i][j]);
			}
		gsl_eigen_gensymmv(A, B, ev, V, w);
		gsl_eigen_gensymmv_sort(ev, V, GSL_EIGEN_SORT_VAL_ASC);
		for (int r = 0; r < 3; r++) {
			double big = 0;

			t->f[r] = sqrt(fmax(0, gsl_vector_get(ev, r))) / (2 * M_PI);
			for (int i = 0; i < 3; i++)
				if (fabs(gsl_matrix_get(V, i, r)) > fabs(big) + 1e-9)
					big = gsl_matrix_get(V, i, r);
			for (int i = 0; i < 3; i++)
				t->phi[r][i] = gsl_matrix_get(V, i, r) / big;
			for (int i = 0; i < 3; i++)
				t->m[r] += t->M[i][i] * t->phi[r][i] * t->phi[r][i];
		}
		gsl_eigen_gensymmv_free(w);
		gsl_vector_free(ev);
		gsl_matrix_free(V);
		gsl_matrix_free(B);
		gsl_matrix_free(A);
	}
	/* C = beta K_struct + cs diag(1, 0, 1), beta giving zeta at the first
	 * flexible mode from K_struct alone */
	{
		int fl = t->rigid ? 1 : 0;
		double wf = 2 * M_PI * t->f[fl], pkp = 0, beta;

		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				pkp += t->phi[fl][i] * Ks[i][j] * t->phi[fl][j];
		beta = 2 * p[MODAL_ZETA] * wf * t->m[fl] / pkp;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				t->C[i][j] = beta * Ks[i][j];
		if (kase == MODAL_SUPPORTED) {
			t->C[0][0] += p[MODAL_CS];
			t->C[2][2] += p[MODAL_CS];
		}
	}
	for (int r = 0; r < 3; r++) {
		double c = 0, w = 2 * M_PI * t->f[r];

		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				c += t->phi[r][i] * t->C[i][j] * t->phi[r][j];
		t->zeta[r] = w > 1e-6 ? c / (2 * t->m[r] * w) : 0;
	}
}

/* -w^2 (K - w^2 M + j w C)^-1 at f Hz, by Cramer's rule on the 3 x 3. */
static void accelerance(const truth *t, double f, double complex H[3][3])
{
	double w = 2 * M_PI * f;
	double complex A[3][3], det;

	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			A[i][j] = t->K[i][j] - w * w * t->M[i][j] + I * w * t->C[i][j];
	det = A[0][0] * (A[1][1] * A[2][2] - A[1][2] * A[2][1]) -
	      A[0][1] * (A[1][0] * A[2][2] - A[1][2] * A[2][0]) +
	      A[0][2] * (A[1][0] * A[2][1] - A[1][1] * A[2][0]);
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++) {
			/* the cofactor of (j, i) */
			int r0 = (j + 1) % 3, r1 = (j + 2) % 3, c0 = (i + 1) % 3, c1 = (i + 2) % 3;
			double complex cof = A[r0][c0] * A[r1][c1] - A[r0][c1] * A[r1][c0];

			H[i][j] = -w * w * cof / det;
		}
}

/* ------------------------------------------------- the bench, by its ops */

static lab_model *bench(const char *const *sets)
{
	double p[MODAL_NPARAMS];
	lab_model *m;
	char *cause = NULL;

	for (size_t i = 0; i < MODAL_NPARAMS; i++)
		p[i] = modal_params[i].def;
	m = lab_modal.create(p, 11);
	if (!m) {
		check(0, "the bench starts");
		exit(check_done());
	}
	for (size_t k = 0; sets && sets[k]; k += 2) {
		int i = lab_param_index(&lab_modal, sets[k]);
		double v;

		if (i < 0 || lab_param_parse(&modal_params[i], sets[k + 1], &v, &cause) ||
		    lab_modal.set(m, (size_t)i, v, &cause)) {
			check(0, "set %s %s: %s", sets[k], sets[k + 1], cause ? cause : "?");
			exit(check_done());
		}
	}
	return m;
}

static void params_of(const lab_model *m, double *p)
{
	for (size_t i = 0; i < MODAL_NPARAMS; i++)
		p[i] = lab_modal.get(m, i);
}

/* An action by name; its words split at spaces. 0, or -1 with *cause. */
static int act(lab_model *m, const char *line, strbuf *out, char **cause)
{
	char buf[256], *argv[8], *save = NULL;
	int argc = 0, i;
	char *w;

	snprintf(buf, sizeof buf, "%s", line);
	w = strtok_r(buf, " ", &save);
	i = lab_action_index(&lab_modal, w);
	while ((w = strtok_r(NULL, " ", &save)) && argc < 8)
		argv[argc++] = w;
	return lab_modal.act(m, (size_t)i, argc, argv, out, cause);
}

/* Runs until the bench is no longer busy (the condition, not a time). */
static void settle(lab_model *m)
{
	char *cause = NULL;

	while (lab_modal.busy(m))
		if (lab_modal.advance(m, 1000, &cause)) {
			check(0, "advance: %s", cause);
			exit(check_done());
		}
}

static lab_reading *record(lab_model *m)
{
	lab_reading *r = reading_new(0, "");
	strbuf out;
	char *cause = NULL;

	sb_init(&out);
	lab_modal.record(m, r, &out, &cause);
	sb_free(&out);
	return r;
}

static lab_reading *run(lab_model *m, const char *line)
{
	strbuf out;
	char *cause = NULL;

	sb_init(&out);
	if (act(m, line, &out, &cause)) {
		check(0, "%s: %s", line, cause);
		exit(check_done());
	}
	settle(m);
	sb_clear(&out);
	lab_modal.notices(m, &out);
	printf("# %s: %s", line, out.s ? out.s : "\n");
	sb_free(&out);
	return record(m);
}

static double field(const lab_reading *r, const char *fmt, int a, int b)
{
	char name[64];

	snprintf(name, sizeof name, fmt, a, b);
	return reading_get(r, name, NAN);
}

/* ------------------------------------------------------------ checks */

/* The flexible modes (and the support mode) against the truth. */
static void check_modes(const char *what, const lab_reading *r, const truth *t)
{
	int first = t->rigid ? 1 : 0;

	check(reading_get(r, "modes_found", 0) == 3, "%s: 3 modes found (%g)", what,
	      reading_get(r, "modes_found", 0));
	for (int q = first; q < 3; q++) {
		double shape[3], mac, ab = 0, aa = 0, bb = 0;

		check_rel(field(r, "mode%d_hz", q + 1, 0), t->f[q], 0.005,
			  "%s: mode %d's frequency", what, q + 1);
		check_rel(field(r, "mode%d_zeta", q + 1, 0), t->zeta[q], 0.05,
			  "%s: mode %d's damping ratio", what, q + 1);
		for (int i = 0; i < 3; i++) {
			shape[i] = field(r, "mode%d_phi%d", q + 1, i + 1);
			ab += shape[i] * t->phi[q][i];
			aa += shape[i] * shape[i];
			bb += t->phi[q][i] * t->phi[q][i];
		}
		mac = ab * ab / (aa * bb);
		check(mac > 0.999, "%s: mode %d's shape, MAC %.6f > 0.999", what, q + 1, mac);
		check_rel(field(r, "mode%d_m", q + 1, 0), t->m[q], 0.03,
			  "%s: mode %d's modal mass (shape largest +1)", what, q + 1);
		check(field(r, "mode%d_lines", q + 1, 0) > 2, "%s: mode %d spans %.1f lines (> 2)",
		      what, q + 1, field(r, "mode%d_lines", q + 1, 0));
	}
}

/* H1 against the closed form, away from antiresonances as
 * labs/modal.md ("Signal processing and the fit: how, and why") defines it: |H_oi| at least 0.1 of
 * that FRF's largest in the band and 0.25 of the largest entry of the matrix at that line. */
static void check_h1(const char *what, const lab_reading *r, const truth *t, double f_lo,
		     double f_hi, double off_tol, double peak_tol)
{
	double worst_off = 0;
	const lab_trace *tr = reading_trace(r, "frf");
	double worst = 0, wf = 0, cmin = 1, peak[3][3] = { { 0 } };
	size_t used = 0;

	if (!check(tr && tr->ncols == 1 + 18 + 3, "%s: the frf trace, 22 columns", what))
		return;
	for (int pass = 0; pass < 2; pass++)
		for (size_t k = 0; k < tr->nrows; k++) {
			double f = trace_at(tr, k, 0), big = 0;
			double complex H[3][3];

			if (f < f_lo || f > f_hi)
				continue;
			accelerance(t, f, H);
			for (int o = 0; o < 3; o++)
				for (int i = 0; i < 3; i++) {
					big = fmax(big, cabs(H[o][i]));
					if (pass == 0)
						peak[o][i] = fmax(peak[o][i], cabs(H[o][i]));
				}
			if (pass == 0)
				continue;
			for (int o = 0; o < 3; o++) {
				cmin = fmin(cmin, trace_at(tr, k, 19 + (size_t)o));
				for (int i = 0; i < 3; i++) {
					double complex h =
					    trace_at(tr, k, 1 + 2 * (size_t)(o * 3 + i)) +
					    I * trace_at(tr, k, 2 + 2 * (size_t)(o * 3 + i));
					double e;

					if (cabs(H[o][i]) < 0.1 * peak[o][i] ||
					    cabs(H[o][i]) < 0.25 * big)
						continue;
					e = cabs(h - H[o][i]) / cabs(H[o][i]);
					used++;
					{
						int off = 1;

						for (int q = 0; q < 3; q++)
							off = off && fabs(f - t->f[q]) >
									 3 * t->zeta[q] * t->f[q];
						if (off)
							worst_off = fmax(worst_off, e);
					}
					if (e > worst)
						worst = e, wf = f;
				}
			}
		}
	check(used > 100, "%s: %zu entries compared in %g..%g Hz", what, used, f_lo, f_hi);
	check(worst_off < off_tol,
	      "%s: H1 within %g %% of -w^2 (K - w^2 M + j w C)^-1 away from "
	      "antiresonances and outside 3 half-power bands of a mode (worst %.3f %%)",
	      what, 100 * off_tol, 100 * worst_off);
	check(worst < peak_tol,
	      "%s: H1 within %g %% of it at the peaks too (worst %.3f %% at %.3f Hz)", what,
	      100 * peak_tol, 100 * worst, wf);
	check(cmin > 0.99, "%s: multiple coherence above 0.99 in the band (least %.5f)", what,
	      cmin);
}

static void test_supported(void)
{
	/* heavy mass 2, light mass 1, stiff supports, zeta 5 % */
	static const char *const sets[] = { "ideal", "1",    "case", "supported", "m1",  "0.5",
					    "m2",    "3",    "m3",   "1.2",       "k12", "3000",
					    "k23",   "5000", "ks",   "40",        "cs",  "0.3",
					    "zeta",  "0.05", NULL };
	lab_model *m = bench(sets);
	double p[MODAL_NPARAMS];
	truth t;
	lab_reading *r;

	params_of(m, p);
	build(p, &t);
	/* 2048 s: 13 averages of 512 s records. With ideal 1 H1's error is the
	 * leakage of a record (its force's response spilling past its ends),
	 * which falls with the records' length over the modes' time constants
	 * (0.27 s here): 256 s reached 4.1 % at the peaks, 1024 s 1.5 % */
	r = run(m, "random 0.05 2048");
	check_modes("supported, zeta 5 %", r, &t);
	check_rel(field(r, "mode%d_hz", 1, 0), t.f[0], 0.05,
		  "supported: the support mode within 5 %%");
	printf("# supported: the support mode at %.4f Hz (true %.4f), zeta %.4f (true %.4f), %.2f "
	       "lines\n",
	       field(r, "mode%d_hz", 1, 0), t.f[0], field(r, "mode%d_zeta", 1, 0), t.zeta[0],
	       field(r, "mode%d_lines", 1, 0));
	check(isfinite(field(r, "mode%d_lines", 1, 0)) && field(r, "mode%d_lines", 1, 0) > 0,
	      "supported: the support mode's lines reported (%.2f)",
	      field(r, "mode%d_lines", 1, 0));
	check_h1("supported, zeta 5 %", r, &t, 0.5 * t.f[1], 1.5 * t.f[2], 0.01, 0.01);
	reading_free(r);
	lab_modal.destroy(m);
}

static void test_grounded(void)
{
	/* a light and a heavy mass, zeta 1 % */
	static const char *const sets[] = { "ideal", "1",     "case", "grounded", "m1",  "0.3",
					    "m2",    "1",     "m3",   "4",        "k12", "8000",
					    "k23",   "20000", "zeta", "0.01",     NULL };
	lab_model *m = bench(sets);
	double p[MODAL_NPARAMS];
	truth t;
	lab_reading *r;

	params_of(m, p);
	build(p, &t);
	r = run(m, "random 0.05 256");
	check_modes("grounded, zeta 1 %", r, &t);
	/* zeta 1 %: mode 1's time constant is 1.46 s, and 64 s records leak
	 * (4.1 % off the peaks, 13.2 % at mode 1's): the 1 % is the supported
	 * chain's at zeta 5 % and 2048 s; this is the corner's honest bound */
	check_h1("grounded, zeta 1 %", r, &t, 0.5 * t.f[0], 1.5 * t.f[2], 0.05, 0.16);
	reading_free(r);
	lab_modal.destroy(m);
}

/* The rms displacement per N rms of the worst mass under the random
 * force, independently: the force white to 0.4 fs (one-sided PSD 1 /
 * (0.4 fs) per N^2; the bench's Butterworth differs from this brick wall
 * by 0.3 % in the rms), |X_ij|^2 = |H_ij|^2 / w^4 summed over shakers. */
static double stroke_per_n(const truth *t, double fs)
{
	double worst = 0, fb = 0.4 * fs;

	for (int i = 0; i < 3; i++) {
		double sum = 0;
		const int npt = 400000;

		for (int k = 1; k <= npt; k++) {
			double f = fb * (k - 0.5) / npt, w = 2 * M_PI * f;
			double complex H[3][3];

			accelerance(t, f, H);
			for (int j = 0; j < 3; j++)
				sum += creal(H[i][j] * conj(H[i][j])) / (w * w * w * w) / fb *
				       (fb / npt);
		}
		worst = fmax(worst, sqrt(sum));
	}
	return worst;
}

/* The defaults with ideal 1: the support mode (0.4 Hz) against the test's
 * length, the stroke refusal, and a support mode not found. */
static void test_support_defaults(void)
{
	static const char *const sets[] = { "ideal", "1", NULL };
	lab_model *m = bench(sets);
	double p[MODAL_NPARAMS], allow = NAN, per_n;
	truth t;
	lab_reading *r;
	strbuf out;
	char *cause = NULL;
	int rc;
	const char *at;

	params_of(m, p);
	build(p, &t);
	sb_init(&out);
	/* the refusal names the largest level: 4 x its rms is the stroke */
	rc = act(m, "random 0.2 64", &out, &cause);
	check(rc == -1 && cause && (at = strstr(cause, "at most ")) &&
		  sscanf(at, "at most %lf", &allow) == 1,
	      "defaults, ideal 1: random 0.2 64 is refused for the stroke: %s",
	      cause ? cause : "(accepted)");
	free(cause);
	per_n = stroke_per_n(&t, p[MODAL_FS]);
	check_rel(4 * allow * per_n, 0.025, 0.01,
		  "the largest level allowed (%.4g N) moves the worst mass 4 x rms = 25 mm", allow);
	/* 512 s: 256 s zoom records, lines 0.0039 Hz: 2.7 lines of the band */
	r = run(m, "random 0.1 512");
	check_rel(field(r, "mode%d_hz", 1, 0), t.f[0], 0.05,
		  "512 s: the support mode within 5 %% (zeta %.3f %% against %.3f %%, m %.3f kg "
		  "against %.3f, %.2f lines)",
		  100 * field(r, "mode%d_zeta", 1, 0), 100 * t.zeta[0], field(r, "mode%d_m", 1, 0),
		  t.m[0], field(r, "mode%d_lines", 1, 0));
	check(field(r, "mode%d_lines", 1, 0) > 2, "512 s: the support mode spans %.2f lines (> 2)",
	      field(r, "mode%d_lines", 1, 0));
	reading_free(r);
	sb_free(&out);
	lab_modal.destroy(m);
}

/* The case (defaults, sensor dc, 64 s): the zoom's lines (0.027
 * Hz) hold the support mode's band in under one; it is not found, and the
 * reading and the line say so, the other modes keeping their numbers. */
static void test_support_not_found(void)
{
	static const char *const sets[] = { "sensor", "dc", NULL };
	lab_model *m = bench(sets);
	lab_reading *r;
	strbuf out;
	char *cause = NULL;

	sb_init(&out);
	if (act(m, "random 0.2 64", &out, &cause)) {
		check(0, "random 0.2 64: %s", cause);
		exit(check_done());
	}
	settle(m);
	sb_clear(&out);
	lab_modal.notices(m, &out);
	check(out.s && strstr(out.s, "2 modes (mode 1 (the support mode) not found;") &&
		  !strstr(out.s, "nan Hz") && !strstr(out.s, "nan %"),
	      "the line says 2 modes, mode 1 not found, no nan: %s", out.s ? out.s : "");
	r = record(m);
	check(reading_get(r, "modes_found", 0) == 2 && reading_get(r, "modes_listed", 0) == 3,
	      "2 modes found of 3 listed (%g, %g)", reading_get(r, "modes_found", 0),
	      reading_get(r, "modes_listed", 0));
	check(isnan(field(r, "mode%d_hz", 1, 0)) && isnan(field(r, "mode%d_m", 1, 0)) &&
		  isnan(field(r, "mode%d_lines", 1, 0)) && isfinite(field(r, "mode%d_hz", 2, 0)) &&
		  isfinite(field(r, "mode%d_hz", 3, 0)),
	      "mode 1 has no fields, modes 2 and 3 keep their numbers");
	reading_free(r);
	sb_free(&out);
	lab_modal.destroy(m);
}

static void test_freefree(void)
{
	static const char *const sets[] = { "ideal", "1",    "case", "freefree", "m1",  "2",
					    "m2",    "0.7",  "m3",   "1.5",      "k12", "4000",
					    "k23",   "2500", "zeta", "0.03",     NULL };
	lab_model *m = bench(sets);
	double p[MODAL_NPARAMS], mac, ab = 0, aa = 0;
	truth t;
	lab_reading *r;

	params_of(m, p);
	build(p, &t);
	r = run(m, "random 0.05 128");
	check_modes("free-free, zeta 3 %", r, &t);
	check_abs(field(r, "mode%d_hz", 1, 0), 0, 0, "free-free: the rigid mode at 0 Hz");
	check_rel(field(r, "mode%d_m", 1, 0), 4.2, 0.05,
		  "free-free: the mass line's modal mass is the total mass");
	for (int i = 0; i < 3; i++) {
		double v = field(r, "mode%d_phi%d", 1, i + 1);

		ab += v;
		aa += v * v;
	}
	mac = ab * ab / (3 * aa);
	check(mac > 0.999, "free-free: the rigid shape [1, 1, 1], MAC %.6f", mac);
	reading_free(r);
	lab_modal.destroy(m);
}

/* Every field of a and b the same, by name and value. */
/* A grounded chain damped heavily (C = beta K: 6 % at mode 1, 11 % and
 * 14.5 % above): mode 3's half-power band, 2.7 Hz, reaches mode 2's dip at
 * 7.1 Hz. At 5 % (a 2.2 Hz band) that dip was once merged into mode 3's as
 * its ripple, and a dip at the lowest lines (a grounded accelerance goes
 * as w^2 there, the coherence 0.6) was fitted as a mode of -2e4 kg and
 * taken in its place. */
static const char *const heavy[] = { "ideal", "1",    "case", "grounded", "k12", "1000",
				     "k23",   "1000", "zeta", "0.06",     NULL };

static void test_heavy_damping(void)
{
	lab_model *m = bench(heavy);
	double p[MODAL_NPARAMS];
	truth t;
	lab_reading *r;

	params_of(m, p);
	build(p, &t);
	check(t.zeta[2] > 0.12 && 2 * t.zeta[2] * t.f[2] > t.f[2] - t.f[1],
	      "heavy damping: mode 3's half-power band (%.2f Hz) spans the gap to mode 2 (%.2f "
	      "Hz)",
	      2 * t.zeta[2] * t.f[2], t.f[2] - t.f[1]);
	r = run(m, "random 0.1 128");
	check_modes("grounded, zeta 6 to 14.5 %", r, &t);
	reading_free(r);
	lab_modal.destroy(m);
}

/* The stepped-sine test's H = A F^-1 on its grid against the closed form,
 * each entry relative to the largest of its line (so that antiresonances
 * count for what they weigh): a steady sine over whole periods has no
 * leakage, and each point is read until it has settled, so what is left
 * is small (0.04 % reached, with ideal 1 and 0; a fixed 3 s settling left
 * 0.8 % at mode 1's peak). */
static void check_stepped_h(const char *what, const lab_reading *r, const truth *t, double tol)
{
	const lab_trace *tr = reading_trace(r, "frf");
	double worst = 0, wf = 0;

	if (!check(tr && tr->ncols == 19 && tr->nrows > 0,
		   "%s: the frf trace holds the grid's lines and H, no coherence (%zu columns, "
		   "%zu rows)",
		   what, tr ? tr->ncols : 0, tr ? tr->nrows : 0))
		return;
	for (size_t k = 0; k < tr->nrows; k++) {
		double f = trace_at(tr, k, 0), big = 0;
		double complex H[3][3];

		accelerance(t, f, H);
		for (int o = 0; o < 3; o++)
			for (int i = 0; i < 3; i++)
				big = fmax(big, cabs(H[o][i]));
		for (int o = 0; o < 3; o++)
			for (int i = 0; i < 3; i++) {
				double complex h = trace_at(tr, k, 1 + 2 * (size_t)(o * 3 + i)) +
						   I * trace_at(tr, k, 2 + 2 * (size_t)(o * 3 + i));
				double e = cabs(h - H[o][i]) / big;

				if (e > worst)
					worst = e, wf = f;
			}
	}
	check(worst < tol,
	      "%s: H = A F^-1 within %g %% of -w^2 (K - w^2 M + j w C)^-1 (of the line's "
	      "largest entry) on all %zu lines (worst %.4f %% at %.2f Hz)",
	      what, 100 * tol, tr->nrows, 100 * worst, wf);
}

static void test_stepped(void)
{
	static const char *const real[] = { "ideal", "0",    "noise",    "0",    "sensor",
					    "dc",    "case", "grounded", "k12",  "1000",
					    "k23",   "1000", "zeta",     "0.06", NULL };
	lab_model *m = bench(heavy);
	double p[MODAL_NPARAMS];
	truth t;
	lab_reading *r;

	params_of(m, p);
	build(p, &t);
	/* 41 lines 0.2 Hz apart over the three modes: mode 1's half-power
	 * band spans 2.3 of them */
	r = run(m, "stepped 3 11 41 0.1");
	check(strcmp(reading_word(r, "excitation") ? reading_word(r, "excitation") : "",
		     "stepped") == 0,
	      "stepped: the reading says the test was stepped");
	check_modes("stepped, grounded, zeta 6 to 14.5 %", r, &t);
	check_stepped_h("stepped, ideal 1", r, &t, 0.001);
	reading_free(r);
	lab_modal.destroy(m);

	/* ideal 0 with DC accelerometers and no noise: the shakers' roll-off
	 * and their armatures' push, the anti-alias filter's delay (40
	 * samples on every channel) and the converters' steps. The gauges
	 * sit between the shakers and the masses and read what the structure
	 * gets, the armatures' push taken off
	 * (labs/modal.md, "Beyond the textbook"), and the filter and its
	 * delay are alike on force and acceleration: all of it drops out of
	 * A F^-1, whose truth is the bare structure's */
	m = bench(real);
	params_of(m, p);
	build(p, &t);
	r = run(m, "stepped 3 11 41 0.1");
	check(reading_get(r, "modes_found", 0) == 3, "stepped, ideal 0: 3 modes found");
	check_stepped_h("stepped, ideal 0", r, &t, 0.001);
	reading_free(r);
	lab_modal.destroy(m);
}

/* Modes above the band the random force drives (0.4 fs): the stiff light
 * grounded chain's second and third modes, 22.5 and 29.4 Hz, with fs 50
 * (band 20 Hz). The test finds no modes and says why and what to do; with
 * fs 100 it finds all three. */
static void test_above_band(void)
{
	static const char *const sets[] = { "ideal", "1",    "case", "grounded", "m1",  "0.5",
					    "m2",    "0.5",  "m3",   "0.5",      "k12", "5000",
					    "k23",   "5000", "fs",   "50",       NULL };
	lab_model *m = bench(sets);
	double p[MODAL_NPARAMS];
	strbuf out;
	char *cause = NULL;
	truth t;
	lab_reading *r;

	params_of(m, p);
	build(p, &t);
	check(t.f[2] > 0.5 * 50 && t.f[1] > 0.4 * 50 && t.f[0] < 0.4 * 50,
	      "above the band: mode 1 (%.2f Hz) in the 20 Hz band, mode 2 (%.2f Hz) past it, mode "
	      "3 (%.2f Hz) past fs/2",
	      t.f[0], t.f[1], t.f[2]);
	sb_init(&out);
	check(act(m, "random 0.1 64", &out, &cause) == 0, "above the band: random 0.1 64 runs");
	settle(m);
	sb_clear(&out);
	lab_modal.notices(m, &out);
	check(out.s && strstr(out.s, "highest mode, at 29.4 Hz, lies above the band the random "
				     "force reaches (20 Hz): a higher fs"),
	      "above the band: the test says the highest mode lies above the band, and to raise "
	      "fs (%s)",
	      out.s ? out.s : "nothing");
	check(out.s && strstr(out.s, "random test: no modes"),
	      "above the band: and that it found no modes");
	sb_free(&out);
	lab_modal.destroy(m);

	m = bench(sets);
	if (lab_modal.set(m, (size_t)lab_param_index(&lab_modal, "fs"), 100, &cause))
		check(0, "set fs 100: %s", cause);
	r = run(m, "random 0.1 64");
	check_modes("above the band, fs 100", r, &t);
	reading_free(r);
	lab_modal.destroy(m);
}

/* stop, through lab_modal's ops: a random test stopped part-way is analysed
 * on the records it has (its reading says how long it ran and how many
 * averages it got); one stopped while settling keeps nothing; a burst
 * stopped in its decay is fitted on what was recorded, one stopped while
 * driving is dropped; with nothing under way stop says so. */
static void stop_notices(lab_model *m, strbuf *out)
{
	char *cause = NULL;

	sb_clear(out);
	check(act(m, "stop", out, &cause) == 0, "stop runs (%s)", cause ? cause : "");
	lab_modal.notices(m, out);
	printf("# stop: %s\n", out->s ? out->s : "");
}

static void advance_s(lab_model *m, double s)
{
	char *cause = NULL;

	if (lab_modal.advance(m, (long)(s * LAB_TICKS_PER_S), &cause))
		check(0, "advance: %s", cause);
}

static void test_stop(void)
{
	static const char *const sets[] = { "ideal", "1",     "case", "grounded", "m1",  "0.3",
					    "m2",    "1",     "m3",   "4",        "k12", "8000",
					    "k23",   "20000", "zeta", "0.03",     NULL };
	lab_model *m = bench(sets);
	strbuf out;
	char *cause = NULL;
	lab_reading *r;
	double p[MODAL_NPARAMS];
	truth t;

	params_of(m, p);
	build(p, &t);
	sb_init(&out);
	stop_notices(m, &out);
	check(out.s && strstr(out.s, "nothing under way to stop"), "stop with nothing under way "
								   "says so");
	/* a 256 s test stopped 150 s in: 64 s records, 16 s apart, so
	 * (150 - settling - 64) / 16 + 1 = 6 averages of 13 (H1 with three
	 * forces needs four at least) */
	check(act(m, "random 0.05 256", &out, &cause) == 0, "random 0.05 256 starts");
	advance_s(m, 150);
	check(lab_modal.busy(m), "still under way at 150 s");
	stop_notices(m, &out);
	check(!lab_modal.busy(m) && out.s && strstr(out.s, "stopped: the random test after") &&
		  strstr(out.s, "random test: 3 modes"),
	      "stopped at 150 s of 256: analysed on the records it has, 3 modes");
	r = record(m);
	check(reading_get(r, "test_s", NAN) < 150 && reading_get(r, "test_s", NAN) > 128,
	      "its reading's test_s is what ran (%g s)", reading_get(r, "test_s", NAN));
	check(reading_get(r, "nseg", 0) == 6, "and its averages what it got (%g of 13)",
	      reading_get(r, "nseg", 0));
	check_modes("stopped at 150 s", r, &t);
	reading_free(r);

	check(act(m, "random 0.05 256", &out, &cause) == 0, "a second random test starts");
	advance_s(m, 0.5);
	stop_notices(m, &out);
	check(!lab_modal.busy(m) && out.s && strstr(out.s, "still settling: nothing kept"),
	      "stopped while settling: nothing kept");
	r = record(m);
	check(reading_get(r, "test_s", NAN) < 150,
	      "and the last test's reading is still the stopped one's (test_s %g)",
	      reading_get(r, "test_s", NAN));
	reading_free(r);

	check(act(m, "burst 1 5", &out, &cause) == 0, "burst 1 5 starts");
	advance_s(m, 2);
	stop_notices(m, &out);
	check(!lab_modal.busy(m) && out.s && strstr(out.s, "still driving, is dropped"),
	      "a burst stopped while driving is dropped");
	check(act(m, "burst 1 5", &out, &cause) == 0, "burst 1 5 again");
	advance_s(m, 7);
	check(lab_modal.busy(m), "its decay under way at 7 s");
	stop_notices(m, &out);
	check(!lab_modal.busy(m) && out.s && strstr(out.s, "decay, 1.96 s of it") &&
		  strstr(out.s, "fitted as far as it went") && strstr(out.s, "mode 1 fit"),
	      "a burst stopped 2 s into its decay is fitted on it");
	sb_free(&out);
	lab_modal.destroy(m);
}

static int same(const lab_reading *a, const lab_reading *b)
{
	if (a->nfields != b->nfields || a->ntraces != b->ntraces)
		return 0;
	for (size_t i = 0; i < a->nfields; i++) {
		const lab_field *f = reading_field(b, a->fields[i].name);

		if (!f || (a->fields[i].text ? !f->text || strcmp(f->text, a->fields[i].text)
					     : f->value != a->fields[i].value))
			return 0;
	}
	return 1;
}

static void test_refusals(void)
{
	static const char *const sets[] = { "ideal", "1",   "case",  "grounded", "k12",
					    "8000",  "k23", "20000", NULL };
	static const char *const bad[] = { "random -1 64",
					   "random 0 64",
					   "random x 64",
					   "random 0.05 8",
					   "random 0.05 5000",
					   "random 500 64",
					   "appropriate 4",
					   "appropriate 0",
					   "stepped 20 5 40 0.1",
					   "stepped 1 10 3 0.1",
					   NULL };
	lab_model *m = bench(sets);
	lab_reading *before, *after;
	strbuf out;
	int rc;
	char *cause = NULL;

	sb_init(&out);
	before = record(m);
	cause = NULL;
	/* the action first: the order in which check's arguments are worked
	 * out is not the program's, and out.s and cause change in it */
	rc = act(m, "appropriate 1", &out, &cause);
	check(rc == -1 && cause && strstr(cause, "random or stepped"),
	      "appropriate before a low-level test is refused: %s", cause ? cause : "(accepted)");
	free(cause);
	reading_free(before);
	reading_free(run(m, "random 0.05 32"));
	before = record(m);
	for (size_t k = 0; bad[k]; k++) {
		cause = NULL;
		sb_clear(&out);
		rc = act(m, bad[k], &out, &cause);
		check(rc == -1 && cause && !lab_modal.busy(m), "'%s' is refused: %s", bad[k],
		      cause ? cause : "(accepted)");
		free(cause);
		settle(m);
		after = record(m);
		check(same(before, after), "'%s' changes nothing the reading keeps", bad[k]);
		reading_free(after);
	}
	cause = NULL;
	sb_clear(&out);
	rc = act(m, "appropriate 2", &out, &cause);
	check(rc == 0 && out.s && strstr(out.s, "MMIF"),
	      "appropriate 2 prints the force and the MMIF: %s", out.s ? out.s : cause);
	free(cause);
	reading_free(before);
	sb_free(&out);
	lab_modal.destroy(m);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_supported();
	test_grounded();
	test_support_defaults();
	test_support_not_found();
	test_freefree();
	test_heavy_damping();
	test_stepped();
	test_above_band();
	test_stop();
	test_refusals();
	return check_done();
}
