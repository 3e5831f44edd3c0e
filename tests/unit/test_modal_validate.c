/*
 * tests/unit/test_modal_validate.c - validate and the rigid-body study of
 * the modal bench (labs/modal_validate.c; labs/modal.md, "Procedure"):
 *
 *  - modal_synth against the closed-form accelerance -w^2 (K - w^2 M +
 *    i w C)^-1 of a chain built here, proportional damping;
 *  - validate, with ideal 1, knl 0 and the true model, reproduces the
 *    structure's accelerations and its H1 (figures below);
 *  - on the supported chain: neglecting the support mode spoils the level
 *    across the band, mass substitution matches away from the support mode
 *    but not near it, and mass + K_rb restores it there (the seed's
 *    findings, issue 11's "Must hold"), against the closed form here;
 *  - refusals change nothing.
 *
 * The identified model is the TRUE one, computed here from M, K and C
 * built here (white box: m->found and m->fitted filled through
 * labs/modal_bench.h), because the low-level test and the fit are other
 * engineers' files. identify() is the one place that does it: replace it
 * by "random LEVEL SECONDS" and a burst of each mode once they exist.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/modal_bench.h"
#include "bench_check.h"

/* ---- The structure, built here (labs/modal.md, "Model") ---- */

typedef struct chain {
	int n;
	double M[3][3], K[3][3], C[3][3];
	double phi[3][3], w[3], mr[3], kr[3], cr[3]; /* modes, by Jacobi here */
} chain;

static void spring(double K[3][3], int a, int b, double k)
{
	K[a][a] += k;
	if (b >= 0) {
		K[b][b] += k;
		K[a][b] -= k;
		K[b][a] -= k;
	}
}

/* Eigen-pairs of the symmetric A = M^-1/2 K M^-1/2 by cyclic Jacobi. */
static void jacobi(int n, double A[3][3], double V[3][3])
{
	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			V[i][j] = i == j;
	for (int sweep = 0; sweep < 100; sweep++)
		for (int p = 0; p < n; p++)
			for (int q = p + 1; q < n; q++) {
				double th, t, c, s;

				if (fabs(A[p][q]) < 1e-300)
					continue;
				th = (A[q][q] - A[p][p]) / (2 * A[p][q]);
				t = (th >= 0 ? 1 : -1) / (fabs(th) + sqrt(th * th + 1));
				c = 1 / sqrt(t * t + 1);
				s = t * c;
				for (int k = 0; k < n; k++) {
					double akp = A[k][p], akq = A[k][q];

					A[k][p] = c * akp - s * akq;
					A[k][q] = s * akp + c * akq;
				}
				for (int k = 0; k < n; k++) {
					double apk = A[p][k], aqk = A[q][k];

					A[p][k] = c * apk - s * aqk;
					A[q][k] = s * apk + c * aqk;
				}
				for (int k = 0; k < n; k++) {
					double vkp = V[k][p], vkq = V[k][q];

					V[k][p] = c * vkp - s * vkq;
					V[k][q] = s * vkp + c * vkq;
				}
			}
}

/* supported (ks, cs at masses 1 and 3) or grounded (k12 at mass 1, k23 at
 * mass 3); C = beta K_struct + the supports' dashpots, beta giving zeta at
 * the first flexible mode. */
static void build(chain *ch, int supported, const double m[3], double k12, double k23, double ks,
		  double cs, double zeta)
{
	double Ks[3][3] = { { 0 } }, A[3][3], V[3][3];
	int order[3] = { 0, 1, 2 }, f;

	memset(ch, 0, sizeof *ch);
	ch->n = 3;
	spring(Ks, 0, 1, k12);
	spring(Ks, 1, 2, k23);
	if (!supported) {
		spring(Ks, 0, -1, k12);
		spring(Ks, 2, -1, k23);
	}
	memcpy(ch->K, Ks, sizeof Ks);
	if (supported) {
		spring(ch->K, 0, -1, ks);
		spring(ch->K, 2, -1, ks);
	}
	for (int i = 0; i < 3; i++)
		ch->M[i][i] = m[i];
	for (int i = 0; i < 3; i++)
		for (int j = 0; j < 3; j++)
			A[i][j] = ch->K[i][j] / sqrt(m[i] * m[j]);
	jacobi(3, A, V);
	for (int a = 0; a < 3; a++)
		for (int b = a + 1; b < 3; b++)
			if (A[order[b]][order[b]] < A[order[a]][order[a]]) {
				int t = order[a];

				order[a] = order[b];
				order[b] = t;
			}
	for (int r = 0; r < 3; r++) {
		double big = 0, sc;

		ch->w[r] = sqrt(fmax(0, A[order[r]][order[r]]));
		for (int i = 0; i < 3; i++) {
			ch->phi[i][r] = V[i][order[r]] / sqrt(m[i]);
			if (fabs(ch->phi[i][r]) > fabs(big) + 1e-9)
				big = ch->phi[i][r];
		}
		sc = 1 / big;
		for (int i = 0; i < 3; i++)
			ch->phi[i][r] *= sc;
	}
	f = supported ? 1 : 0;
	{
		double mf = 0, kf = 0, beta;

		for (int i = 0; i < 3; i++) {
			mf += m[i] * ch->phi[i][f] * ch->phi[i][f];
			for (int j = 0; j < 3; j++)
				kf += ch->phi[i][f] * Ks[i][j] * ch->phi[j][f];
		}
		beta = 2 * zeta * ch->w[f] * mf / kf;
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++)
				ch->C[i][j] = beta * Ks[i][j];
		if (supported) {
			ch->C[0][0] += cs;
			ch->C[2][2] += cs;
		}
	}
	for (int r = 0; r < 3; r++) {
		for (int i = 0; i < 3; i++)
			for (int j = 0; j < 3; j++) {
				ch->mr[r] += ch->phi[i][r] * ch->M[i][j] * ch->phi[j][r];
				ch->cr[r] += ch->phi[i][r] * ch->C[i][j] * ch->phi[j][r];
			}
		ch->kr[r] = ch->w[r] * ch->w[r] * ch->mr[r];
	}
}

/* The closed form: column b of -w^2 (K - w^2 M + i w C)^-1, by Gaussian
 * elimination with partial pivoting. */
static double complex accel(const chain *ch, double w, int o, int b)
{
	double complex A[3][4];
	int n = ch->n;

	for (int i = 0; i < n; i++) {
		for (int j = 0; j < n; j++)
			A[i][j] = ch->K[i][j] - w * w * ch->M[i][j] + I * w * ch->C[i][j];
		A[i][3] = i == b;
	}
	for (int c = 0; c < n; c++) {
		int p = c;

		for (int i = c + 1; i < n; i++)
			if (cabs(A[i][c]) > cabs(A[p][c]))
				p = i;
		for (int j = 0; j < 4; j++) {
			double complex t = A[c][j];

			A[c][j] = A[p][j];
			A[p][j] = t;
		}
		for (int i = c + 1; i < n; i++) {
			double complex g = A[i][c] / A[c][c];

			for (int j = c; j < 4; j++)
				A[i][j] -= g * A[c][j];
		}
	}
	for (int i = n - 1; i >= 0; i--) {
		for (int j = i + 1; j < n; j++)
			A[i][3] -= A[i][j] * A[j][3];
		A[i][3] /= A[i][i];
	}
	return -w * w * A[o][3];
}

/* The identified model: here the true one (see the top). Replace by the
 * bench's own "random" and "burst" when they exist. */
static void identify(eng_bench *b, const chain *ch)
{
	lab_model *m = b->model;

	memset(&m->found.mode, 0, sizeof m->found.mode);
	m->found.valid = 1;
	m->found.n = ch->n;
	for (int r = 0; r < ch->n; r++) {
		m->found.mode[r].freq_hz = ch->w[r] / (2 * M_PI);
		for (int i = 0; i < ch->n; i++)
			m->found.mode[r].shape[i] = ch->phi[i][r];
		m->found.m[r] = ch->mr[r];
		memset(&m->fitted[r], 0, sizeof m->fitted[r]);
		m->fitted[r].valid = 1;
		m->fitted[r].mode = r;
		m->fitted[r].m = ch->mr[r];
		m->fitted[r].fit.c = ch->cr[r];
		m->fitted[r].fit.k = ch->kr[r];
		m->fitted[r].fit.nterms = 0;
	}
}

/* ---- modal_synth against the closed form ---- */

static void test_synth(void)
{
	static const double mass[3] = { 0.8, 1.3, 1.1 };
	chain ch;
	double worst = 0, phi[9];
	double complex H[9];

	build(&ch, 0, mass, 900, 2100, 0, 0, 0.03); /* grounded: C proportional */
	for (int i = 0; i < 3; i++)
		for (int r = 0; r < 3; r++)
			phi[i * 3 + r] = ch.phi[i][r];
	for (double f = 0.5; f < 30; f *= 1.07) {
		double w = 2 * M_PI * f;

		modal_synth(phi, 3, 3, ch.mr, ch.cr, ch.kr, w, H);
		for (int o = 0; o < 3; o++)
			for (int i = 0; i < 3; i++) {
				double complex want = accel(&ch, w, o, i);

				worst = fmax(worst, cabs(H[o * 3 + i] - want) / cabs(want));
			}
	}
	check(worst < 1e-9,
	      "modal_synth of the grounded chain's three true modes is the closed-form "
	      "accelerance within 1e-9 of each entry, 0.5..30 Hz (worst %.2g)",
	      worst);
	{
		/* a mass alone: 1/m at every w, 0 Hz included */
		double one[3] = { 1, 1, 1 }, m = 3.4, z = 0;

		modal_synth(one, 3, 1, &m, &z, &z, 0, H);
		check(fabs(creal(H[4]) - 1 / m) < 1e-15 && cimag(H[4]) == 0 &&
			  fabs(creal(H[2]) - 1 / m) < 1e-15,
		      "a mass-only mode's accelerance is 1/m, at 0 Hz too (%g)", creal(H[4]));
		modal_synth(one, 3, 1, &m, &z, &z, 2 * M_PI * 7, H);
		check(fabs(creal(H[0]) - 1 / m) < 1e-15, "and at 7 Hz (%g)", creal(H[0]));
	}
}

/* ---- validate ---- */

static const lab_reading *validate(eng_bench *b, const char *stmt)
{
	char *err = NULL;
	char script[128];
	int rc;

	snprintf(script, sizeof script, "%s; record\n", stmt);
	rc = run(b, script, &err);
	check(rc == 0 && !lab_modal.busy(b->model), "'%s' runs and ends (%s)", stmt,
	      err ? err : "ok");
	free(err);
	return last(b);
}

static int col(const lab_trace *t, const char *name)
{
	for (size_t c = 0; t && c < t->ncols; c++)
		if (strcmp(t->cols[c], name) == 0)
			return (int)c;
	return -1;
}

static void test_true_model(void)
{
	static const double mass[3] = { 1.2, 0.7, 1.5 };
	eng_bench *b = new_bench(&lab_modal, 5);
	char *err = NULL;
	chain ch;
	const lab_reading *r;
	int rc;

	rc = run(b,
		 "set ideal 1; set knl 0; set case grounded; set m1 1.2; set m2 0.7; set m3 1.5; "
		 "set k12 1500; set k23 800; set zeta 0.04; set level 0.5\n",
		 &err);
	check(rc == 0, "the grounded rig is set (%s)", err ? err : "ok");
	free(err);
	build(&ch, 0, mass, 1500, 800, 0, 0, 0.04);
	identify(b, &ch);
	r = validate(b, "validate 96");
	if (!r)
		return;
	{
		double te = reading_get(r, "time_error", NAN),
		       fe = reading_get(r, "frf_error", NAN);
		const lab_trace *t = reading_trace(r, "validate");

		check(strcmp(reading_word(r, "kind"), "validate") == 0 &&
			  reading_get(r, "val_s", 0) == 96 &&
			  reading_get(r, "val_level", 0) == 0.5 &&
			  reading_get(r, "modes_kept", 0) == 3,
		      "the reading is kind validate, 96 s at 0.5 N, 3 modes kept");
		check(te < 1e-4,
		      "grounded, ideal, linear, the true model: the accelerations agree within "
		      "1e-4 rms (time_error %.3g)",
		      te);
		check(fe < 0.04,
		      "and its accelerance matches the measured H1 within 4 %% rms log-magnitude "
		      "(frf_error %.3g: Hann leakage and 7 averages, 0.042 Hz lines)",
		      fe);
		check(t && t->ncols == 7 && col(t, "meas33") == 5 && col(t, "model33") == 6 &&
			  t->nrows > 50,
		      "the overlay holds freq_hz, meas<o><o>, model<o><o> (%zu rows)",
		      t ? t->nrows : 0);
	}
	bench_free(b);
}

/* Relative error of the overlay's model<o><o> against the closed form,
 * worst over the driving points on lines with lo <= f <= hi. */
static double overlay_err(const lab_reading *r, const chain *ch, double lo, double hi, int *lines)
{
	const lab_trace *t = reading_trace(r, "validate");
	double worst = 0;

	*lines = 0;
	if (!t)
		return NAN;
	for (size_t k = 0; k < t->nrows; k++) {
		double f = trace_at(t, k, 0);

		if (f < lo || f > hi)
			continue;
		for (int o = 0; o < 3; o++) {
			double want = cabs(accel(ch, 2 * M_PI * f, o, o));
			double got = trace_at(t, k, (size_t)(2 + 2 * o));

			worst = fmax(worst, fabs(got - want) / want);
		}
		++*lines;
	}
	return worst;
}

/* The seed's rigid-body findings on the supported chain, at ks and cs
 * given (fs the support mode's frequency). */
static void test_rigid(double ks, double cs, double secs, double away)
{
	static const double mass[3] = { 1, 1, 1 };
	eng_bench *b = new_bench(&lab_modal, 9);
	char *err = NULL, script[256];
	chain ch;
	double fsup, f2, f3, e[4][4], te[4], fe[4];
	int rc, l[4][4];
	static const char *const treat[4] = { "identify", "neglect", "mass", "masssupport" };

	snprintf(script, sizeof script,
		 "set ideal 1; set knl 0; set case supported; set ks %g; set cs %g\n", ks, cs);
	rc = run(b, script, &err);
	check(rc == 0, "ks %g: the supported rig is set (%s)", ks, err ? err : "ok");
	free(err);
	build(&ch, 1, mass, 1230, 1230, ks, cs, 0.02);
	fsup = ch.w[0] / (2 * M_PI);
	f2 = ch.w[1] / (2 * M_PI);
	f3 = ch.w[2] / (2 * M_PI);
	identify(b, &ch);
	for (int q = 0; q < 4; q++) {
		const lab_reading *r;

		/* a change of rigid refits from the decays, and this test has
		 * none (its fits are written in): write them in again after it */
		snprintf(script, sizeof script, "set rigid %s\n", treat[q]);
		rc = run(b, script, &err);
		check(rc == 0, "set rigid %s (%s)", treat[q], err ? err : "ok");
		free(err);
		err = NULL;
		identify(b, &ch);
		snprintf(script, sizeof script, "validate %g", secs);
		r = validate(b, script);
		if (!r)
			return;
		te[q] = reading_get(r, "time_error", NAN);
		fe[q] = reading_get(r, "frf_error", NAN);
		/* near the support mode, within a factor 2 of it; between it and
		 * mode 2; between the flexible modes; above them */
		e[q][0] = overlay_err(r, &ch, fsup / 2, fsup * 2, &l[q][0]);
		e[q][1] = overlay_err(r, &ch, 3 * fsup, 0.75 * f2, &l[q][1]);
		e[q][2] = overlay_err(r, &ch, 1.15 * f2, 0.85 * f3, &l[q][2]);
		e[q][3] = overlay_err(r, &ch, 1.3 * f3, 2.2 * f3, &l[q][3]);
		printf("# ks %g rigid %-11s time_error %.3g frf_error %.3g; worst |H| error near "
		       "%.3g (%d lines), below %.3g, between %.3g, above %.3g\n",
		       ks, treat[q], te[q], fe[q], e[q][0], l[q][0], e[q][1], e[q][2], e[q][3]);
	}
	check(l[0][0] >= 4 && l[0][1] >= 4 && l[0][2] >= 4 && l[0][3] >= 4,
	      "ks %g: every band holds lines (%d %d %d %d)", ks, l[0][0], l[0][1], l[0][2],
	      l[0][3]);
	check(e[0][0] < 0.02 && e[0][1] < 0.02 && e[0][2] < 0.02 && e[0][3] < 0.02,
	      "ks %g: identified, the true modes give the closed form within 2 %% everywhere "
	      "(%.2g %.2g %.2g %.2g: the supports' non-proportional damping left out)",
	      ks, e[0][0], e[0][1], e[0][2], e[0][3]);
	/* above every mode the accelerance is M^-1, and the support mode's
	 * share of it, phi phi / 3 kg, is what is missing */
	check(e[1][1] > 0.2 && e[1][2] > 0.2 && e[1][3] > 0.2,
	      "ks %g: neglected, the level is wrong across the band, far above the support "
	      "mode too (%.2g below mode 2, %.2g between, %.2g above)",
	      ks, e[1][1], e[1][2], e[1][3]);
	check(fe[1] > 5 * fe[2] && fe[1] > 5 * fe[0],
	      "ks %g: and validate's frf_error says so: %.3g neglected, %.3g by mass "
	      "substitution, %.3g identified",
	      ks, fe[1], fe[2], fe[0]);
	/* in time the support mode's large slow motion counts: its level
	 * (neglect), its stiffness (mass) and its shape, 1 against 0.997
	 * (masssupport), in that order */
	check(te[1] > te[2] && te[2] > te[3] && te[3] > 10 * te[0] && te[0] < 2e-3,
	      "ks %g: time_error falls neglect %.3g > mass %.3g > masssupport %.3g > identify "
	      "%.3g",
	      ks, te[1], te[2], te[3], te[0]);
	check(e[2][2] < away && e[2][3] < away,
	      "ks %g: mass substitution matches within %g away from the support mode "
	      "(between %.2g, above %.2g)",
	      ks, away, e[2][2], e[2][3]);
	check(e[2][0] > 0.5, "ks %g: but not near it, within a factor 2 of %.3g Hz (worst %.2g)",
	      ks, fsup, e[2][0]);
	check(e[3][0] < 0.1 && e[3][0] < e[2][0] / 10,
	      "ks %g: mass + K_rb restores it near the support mode (worst %.2g, against "
	      "%.2g mass only)",
	      ks, e[3][0], e[2][0]);
	check(e[3][2] < away && e[3][3] < away,
	      "ks %g: and still matches away from it within %g (%.2g, %.2g)", ks, away, e[3][2],
	      e[3][3]);
	bench_free(b);
}

/* ---- refusals ---- */

static void test_refusals(void)
{
	static const double mass[3] = { 1, 1, 1 };
	eng_bench *b = new_bench(&lab_modal, 3);
	lab_model *m = b->model;
	gsl_rng *copy = gsl_rng_clone(m->rng_force);
	chain ch;
	int same;
	char *err = NULL;

	refuse(b, "validate 8", "no identified model");
	build(&ch, 1, mass, 1230, 1230, 9.5, 0.1, 0.02);
	identify(b, &ch);
	m->fitted[2].valid = 0;
	snprintf(m->fitted[2].why, sizeof m->fitted[2].why, "no decay yet");
	refuse(b, "validate 8", "mode 3 is kept but not fitted");
	refuse(b, "validate 1", "4 to 2048 s");
	refuse(b, "validate 3000", "4 to 2048 s");
	refuse(b, "validate soon", "takes a number");
	refuse(b, "validate", "validate");
	check(run(b, "set modes 1; set rigid neglect\n", NULL) == 0, "modes 1, rigid neglect set");
	refuse(b, "validate 8", "keeps no mode");
	same = gsl_rng_get(copy) == gsl_rng_get(m->rng_force);
	check(same && m->task == MODAL_TASK_NONE && m->last == MODAL_LAST_NONE && !m->val.valid &&
		  !m->acq.on,
	      "the refusals drew no force, started nothing and kept no validation");
	/* mode 3 is left out under modes 2, so its missing fit no longer
	 * matters: validate runs */
	/* a change of modes or rigid refits from the decays, and this test
	 * has none (its fits are written in): write them in again */
	same = run(b, "set modes 2; set rigid mass\n", &err) == 0;
	identify(b, &ch);
	m->fitted[2].valid = 0;
	same = same && run(b, "validate 8\n", &err) == 0;
	check(same && m->val.valid && m->val.kept == 2,
	      "with modes 2 and mass substitution, mode 3's missing fit is no bar (%d kept; %s)",
	      m->val.kept, err ? err : "ok");
	free(err);
	gsl_rng_free(copy);
	bench_free(b);
}

int main(void)
{
	test_synth();
	test_refusals();
	test_true_model();
	test_rigid(9.5, 0.1, 128, 0.02);
	/* stiffer supports: 1.0 Hz, a sixth of mode 2 (the seed wants at most
	 * a tenth), and mass substitution is some 6 % off between the modes */
	test_rigid(60, 0.3, 64, 0.1);
	return check_done();
}
