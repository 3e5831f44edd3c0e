/*
 * tests/unit/test_modal_decay.c - the modal bench's resonant decay and its
 * NL-RDM fit (labs/modal_decay.c), through lab_modal's ops: bursts at the
 * true modes with `ideal 1` against the modal parameters computed here
 * (M, K, C written out, their eigen-solution by gsl_eigen_symmv on
 * M^-1/2 K M^-1/2, not the bench's gensymmv); the missed third mode with
 * the cubic written in modal space and as the physical spring; the
 * refusals; the stroke. The harmonic case's 3:1 walk is in
 * tests/unit/test_modal_harmonic.c.
 *
 * The low-level test is another engineer's: lowlevel() below fills what it
 * would find (m->found, m->approp) from the true modes, white-box through
 * labs/modal_bench.h. To test on a real low-level test, make lowlevel() run
 * `random` and wait for it; every check below then stands as it is (the
 * tolerances are the issue's, which a real test must meet too).
 */
#include <gsl/gsl_eigen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/reading.h"
#include "../../labs/modal_bench.h"
#include "check.h"

typedef struct truth {
	int n, f; /* masses; the first flexible mode */
	double M[3], K[3][3], C[3][3];
	double w[3], phi[3][3], m[3], k[3], c[3], A[3], force[3][3];
} truth;

static void spring(double K[3][3], int a, int b, double k)
{
	K[a][a] += k;
	if (b >= 0) {
		K[b][b] += k;
		K[a][b] -= k;
		K[b][a] -= k;
	}
}

static double q(int n, double A[3][3], const double *x, const double *y)
{
	double s = 0;

	for (int i = 0; i < n; i++)
		for (int j = 0; j < n; j++)
			s += x[i] * A[i][j] * y[j];
	return s;
}

/* The true modes of the structure p describes (labs/modal.md, "Model"). */
static void truth_of(const double *p, truth *t)
{
	double Ks[3][3] = { { 0 } }, col[3][3], beta;
	int kase = (int)p[MODAL_CASE], a, b;

	memset(t, 0, sizeof *t);
	/* the chain (the harmonic case's truth, with its Rayleigh damping,
	 * is tests/unit/test_modal_harmonic.c's) */
	t->n = 3;
	spring(Ks, 0, 1, p[MODAL_K12]);
	spring(Ks, 1, 2, p[MODAL_K23]);
	if (kase == MODAL_GROUNDED) {
		spring(Ks, 0, -1, p[MODAL_K12]);
		spring(Ks, 2, -1, p[MODAL_K23]);
	}
	a = 1, b = 2;
	t->f = kase == MODAL_SUPPORTED || kase == MODAL_FREEFREE;
	for (int i = 0; i < t->n; i++)
		t->M[i] = p[MODAL_M1 + i];
	memcpy(t->K, Ks, sizeof Ks);
	if (kase == MODAL_SUPPORTED) {
		spring(t->K, 0, -1, p[MODAL_KS]);
		spring(t->K, 2, -1, p[MODAL_KS]);
	}
	{
		int n = t->n;
		gsl_matrix *S = gsl_matrix_alloc(n, n), *V = gsl_matrix_alloc(n, n);
		gsl_vector *e = gsl_vector_alloc(n);
		gsl_eigen_symmv_workspace *w = gsl_eigen_symmv_alloc(n);

		for (int i = 0; i < n; i++)
			for (int j = 0; j < n; j++)
				gsl_matrix_set(S, i, j, t->K[i][j] / sqrt(t->M[i] * t->M[j]));
		gsl_eigen_symmv(S, e, V, w);
		gsl_eigen_symmv_sort(e, V, GSL_EIGEN_SORT_VAL_ASC);
		for (int r = 0; r < n; r++) {
			double big = 0, piv = 1;

			t->w[r] = sqrt(fmax(0, gsl_vector_get(e, r)));
			for (int i = 0; i < n; i++) {
				col[r][i] = gsl_matrix_get(V, i, r) / sqrt(t->M[i]);
				if (fabs(col[r][i]) > big * (1 + 1e-9)) {
					big = fabs(col[r][i]);
					piv = col[r][i];
				}
			}
			for (int i = 0; i < n; i++)
				t->phi[r][i] = col[r][i] / piv;
		}
		gsl_eigen_symmv_free(w);
		gsl_vector_free(e);
		gsl_matrix_free(V);
		gsl_matrix_free(S);
	}
	{
		double Md[3][3] = { { 0 } };

		for (int i = 0; i < t->n; i++)
			Md[i][i] = t->M[i];
		beta = 2 * p[MODAL_ZETA] * t->w[t->f] * q(t->n, Md, t->phi[t->f], t->phi[t->f]) /
		       q(t->n, Ks, t->phi[t->f], t->phi[t->f]);
		for (int i = 0; i < t->n; i++)
			for (int j = 0; j < t->n; j++)
				t->C[i][j] = beta * Ks[i][j];
		if (kase == MODAL_SUPPORTED) {
			t->C[0][0] += p[MODAL_CS];
			t->C[2][2] += p[MODAL_CS];
		}
		for (int r = 0; r < t->n; r++) {
			double d = t->phi[r][a] - t->phi[r][b], big = 0, piv = 1;

			t->m[r] = q(t->n, Md, t->phi[r], t->phi[r]);
			t->k[r] = t->w[r] * t->w[r] * t->m[r];
			t->c[r] = q(t->n, t->C, t->phi[r], t->phi[r]);
			t->A[r] = p[MODAL_KNL] * d * d * d * d;
			/* perfect appropriation: the force that balances the
			 * damping force of the undamped mode, C phi_r */
			for (int i = 0; i < t->n; i++) {
				double v = 0;

				for (int j = 0; j < t->n; j++)
					v += t->C[i][j] * t->phi[r][j];
				t->force[r][i] = v;
				if (fabs(v) > big * (1 + 1e-9)) {
					big = fabs(v);
					piv = v;
				}
			}
			for (int i = 0; i < t->n; i++)
				t->force[r][i] /= piv;
		}
	}
}

static void defaults(double *p)
{
	for (size_t i = 0; i < MODAL_NPARAMS; i++)
		p[i] = modal_params[i].def;
}

static lab_model *make(const double *p)
{
	lab_model *m = lab_modal.create(p, 11);

	if (!m) {
		check(0, "the modal bench starts");
		exit(check_done());
	}
	return m;
}

static void set(lab_model *m, size_t i, double v)
{
	char *cause = NULL;

	if (lab_modal.set(m, i, v, &cause)) {
		check(0, "set %s %g: %s", modal_params[i].name, v, cause);
		free(cause);
		exit(check_done());
	}
}

static void params_of(const lab_model *m, double *p)
{
	for (size_t i = 0; i < MODAL_NPARAMS; i++)
		p[i] = lab_modal.get(m, i);
}

/* What the low-level test would find, from the true modes (see the head
 * of this file): frequencies, damping, shapes, modal masses and the
 * appropriated forces. */
static void lowlevel(lab_model *m, truth *t)
{
	double p[MODAL_NPARAMS];

	params_of(m, p);
	truth_of(p, t);
	modal_found_free(&m->found);
	m->found.valid = 1;
	m->found.n = t->n;
	for (int r = 0; r < t->n; r++) {
		frf_mode *md = &m->found.mode[r];

		md->freq_hz = t->w[r] / (2 * M_PI);
		md->zeta = t->w[r] > 0 ? t->c[r] / (2 * t->m[r] * t->w[r]) : 0;
		for (int i = 0; i < t->n; i++) {
			md->shape[i] = t->phi[r][i];
			md->force[i] = t->force[r][i];
			m->approp[r][i] = t->force[r][i];
		}
		m->found.m[r] = t->m[r];
		m->approp_ok[r] = 1;
	}
}

static int act(lab_model *m, size_t a, const char *w0, const char *w1, char **cause)
{
	char *argv[2] = { (char *)w0, (char *)w1 };
	strbuf out;
	int rc;

	sb_init(&out);
	rc = lab_modal.act(m, a, w1 ? 2 : 1, argv, &out, cause);
	sb_free(&out);
	return rc;
}

/* A burst of mode (1-based) for secs at level, and its decay to the end. */
static void burst(lab_model *m, int mode, double secs, double level)
{
	char w0[16], w1[32], *cause = NULL;
	long spent = 0;

	/* from rest, as a student waits for the last decay to die out: what
	 * rings on from the last burst would be in this one's record */
	while (lab_modal.energy(m) > 1e-12 && spent < 600000) {
		if (lab_modal.advance(m, 1000, &cause)) {
			check(0, "advance: %s", cause);
			exit(check_done());
		}
		spent += 1000;
	}
	spent = 0;
	set(m, MODAL_LEVEL, level);
	snprintf(w0, sizeof w0, "%d", mode);
	snprintf(w1, sizeof w1, "%g", secs);
	if (act(m, MODAL_ACT_BURST, w0, w1, &cause)) {
		check(0, "burst %d %g: %s", mode, secs, cause);
		free(cause);
		exit(check_done());
	}
	while (lab_modal.busy(m) && spent < 4000000) {
		if (lab_modal.advance(m, 1000, &cause)) {
			check(0, "advance: %s", cause);
			exit(check_done());
		}
		spent += 1000;
	}
	check(!lab_modal.busy(m), "burst %d ends", mode);
}

/* The fit's coefficient of p_r^3, NAN if it has none. */
static double direct(const modal_fitted *f, int r)
{
	for (size_t j = 0; j < f->fit.nterms; j++)
		if (f->terms[j].j == 0 && f->terms[j].s == r && f->terms[j].i == 3)
			return f->fit.A[j];
	return NAN;
}

static double rel(double got, double want)
{
	return fabs(got - want) / fabs(want);
}

/* With ideal 1 and every mode kept: k_r, c_r and the direct cubic of each
 * flexible mode against the true ones. */
static void all_modes(int kase, const char *what, const double *levels)
{
	double p[MODAL_NPARAMS];
	lab_model *m;
	truth t;

	defaults(p);
	p[MODAL_CASE] = kase;
	p[MODAL_IDEAL] = 1;
	p[MODAL_M2] = 1.3;
	p[MODAL_K23] = 1450;
	p[MODAL_KS] = 14;
	p[MODAL_ZETA] = 0.015;
	m = make(p);
	lowlevel(m, &t);
	for (int r = t.f; r < t.n; r++) {
		const modal_fitted *f = &m->fitted[r];

		burst(m, r + 1, 4, levels[r]);
		check(f->valid, "%s mode %d: fitted (%s)", what, r + 1, f->why);
		check(rel(f->fit.k, t.k[r]) < 0.005, "%s mode %d: k %.6g against %.6g (%.3f %%)",
		      what, r + 1, f->fit.k, t.k[r], 100 * rel(f->fit.k, t.k[r]));
		check(rel(f->fit.c, t.c[r]) < 0.05, "%s mode %d: c %.5g against %.5g (%.3f %%)",
		      what, r + 1, f->fit.c, t.c[r], 100 * rel(f->fit.c, t.c[r]));
		check(rel(direct(f, r), t.A[r]) < 0.05,
		      "%s mode %d: p%d^3 %.5g against knl (phi2 - phi3)^4 = %.5g (%.3f %%)", what,
		      r + 1, r + 1, direct(f, r), t.A[r], 100 * rel(direct(f, r), t.A[r]));
		check(m->decay[r].rec.peak_stroke > 1e-3 && !m->decay[r].clipped,
		      "%s mode %d: the burst moved a mass %.2f mm, within the stroke", what, r + 1,
		      m->decay[r].rec.peak_stroke * 1e3);
	}
	lab_modal.destroy(m);
}

/* The largest relative move of the kept modes' k, c and direct cubic
 * between modes 3 and modes 2, on the grounded chain. */
static double third_mode_move(int cubic)
{
	double p[MODAL_NPARAMS], k3[2], c3[2], a3[2], mv = 0;
	lab_model *m;
	truth t;

	defaults(p);
	p[MODAL_CASE] = MODAL_GROUNDED;
	p[MODAL_IDEAL] = 1;
	p[MODAL_CUBIC] = cubic;
	m = make(p);
	lowlevel(m, &t);
	burst(m, 1, 4, 0.3);
	burst(m, 2, 4, 0.3);
	for (int r = 0; r < 2; r++) {
		k3[r] = m->fitted[r].fit.k;
		c3[r] = m->fitted[r].fit.c;
		a3[r] = direct(&m->fitted[r], r);
		check(m->fitted[r].valid && rel(k3[r], t.k[r]) < 0.005 && rel(a3[r], t.A[r]) < 0.05,
		      "grounded, cubic %s, modes 3: mode %d k %.3f %%, p%d^3 %.3f %% off",
		      cubic ? "modal" : "spring", r + 1, 100 * rel(k3[r], t.k[r]), r + 1,
		      100 * rel(a3[r], t.A[r]));
	}
	set(m, MODAL_MODES, 2);
	for (int r = 0; r < 2; r++) {
		const modal_fitted *f = &m->fitted[r];

		check(f->valid && f->kept == 2, "cubic %s, modes 2: mode %d refitted with 2 modes",
		      cubic ? "modal" : "spring", r + 1);
		mv = fmax(mv, rel(f->fit.k, k3[r]));
		mv = fmax(mv, rel(f->fit.c, c3[r]));
		mv = fmax(mv, rel(direct(f, r), a3[r]));
	}
	lab_modal.destroy(m);
	return mv;
}

/* A refused burst: a message, and nothing changed. */
static void refused(lab_model *m, const char *w0, const char *w1, const char *what)
{
	char *cause = NULL;
	long tick = m->sig.tick;
	int last = m->last, valid = m->decay[1].valid;
	double k = m->fitted[1].fit.k;

	int rc = act(m, MODAL_ACT_BURST, w0, w1, &cause);

	/* the action before the check: its arguments' order is not defined */
	check(rc == -1 && cause && *cause,
	      "burst %s %s refused (%s): %s", w0, w1 ? w1 : "", what, cause ? cause : "(none)");
	free(cause);
	check(!lab_modal.busy(m) && m->sig.tick == tick && (int)m->last == last &&
		  m->decay[1].valid == valid && m->fitted[1].fit.k == k && m->sig.f[0] == 0 &&
		  m->sig.f[1] == 0,
	      "burst %s %s (%s) changed nothing", w0, w1 ? w1 : "", what);
}

static void refusals(void)
{
	double p[MODAL_NPARAMS];
	lab_model *m;
	truth t;

	defaults(p);
	p[MODAL_IDEAL] = 1;
	m = make(p);
	refused(m, "2", "4", "no low-level test yet");
	lowlevel(m, &t);
	m->found.n = 2; /* a test that found two modes of three */
	refused(m, "3", "4", "mode 3 not found");
	refused(m, "4", "4", "no mode 4");
	refused(m, "0", "4", "no mode 0");
	refused(m, "1.5", "4", "not a whole mode");
	refused(m, "2", "0", "0 s");
	refused(m, "2", "-1", "negative seconds");
	refused(m, "2", "2049", "past MODAL_TEST_MAX_S");
	refused(m, "2", "x", "not a number");
	refused(m, "2", NULL, "no SECONDS");
	lab_modal.destroy(m);
}

/* Past the stroke: the drive is clipped, the reading and a notice say so;
 * the reading holds what modal.h lists for kind burst. */
static void stroke(void)
{
	double p[MODAL_NPARAMS];
	lab_model *m;
	truth t;
	lab_reading *rd = reading_new(0, "");
	strbuf out, said;
	char *cause = NULL;
	const lab_trace *tr;

	defaults(p);
	p[MODAL_IDEAL] = 1;
	m = make(p);
	lowlevel(m, &t);
	sb_init(&out);
	sb_init(&said);
	lab_modal.notices(m, &said);
	sb_clear(&said);
	burst(m, 2, 6, 20);
	lab_modal.notices(m, &said);
	check(m->decay[1].clipped && strstr(said.s, "stroke") != NULL,
	      "level 20 at mode 2: clipped, and a notice says so: %.120s", said.s);
	/* the drive is cut to what the linear mode puts at 0.8 of the stroke;
	 * the cubic stiffens the mode off the drive's frequency, so the mass
	 * goes less far, but not to nothing */
	check(m->decay[1].rec.peak_stroke <= MODAL_STROKE * 1.001 &&
		  m->decay[1].rec.peak_stroke > 0.4 * MODAL_STROKE,
	      "the clipped burst moved a mass %.2f mm, up to the %.0f mm stroke",
	      m->decay[1].rec.peak_stroke * 1e3, MODAL_STROKE * 1e3);
	check(lab_modal.record(m, rd, &out, &cause) == 0, "record after the burst");
	check(strcmp(reading_word(rd, "kind"), "burst") == 0 && strcmp(rd->label, "burst 2") == 0,
	      "kind burst, label '%s'", rd->label);
	check(reading_get(rd, "clipped", -1) == 1 && reading_get(rd, "mode", 0) == 2 &&
		  fabs(reading_get(rd, "burst_hz", 0) - t.w[1] / (2 * M_PI)) < 1e-9 &&
		  reading_get(rd, "burst_level", 99) < 20 && reading_get(rd, "fit2_ok", -1) == 1 &&
		  reading_get(rd, "modes_kept", 0) == 3 && reading_get(rd, "fit2_nterms", 0) >= 1 &&
		  reading_word(rd, "fit2_term1") && reading_field(rd, "fit2_term1_coef") &&
		  reading_field(rd, "fit2_k") && reading_field(rd, "decay_s") &&
		  reading_field(rd, "stroke_mm") && reading_field(rd, "force3"),
	      "the reading's burst fields: clipped 1, mode 2, burst_level %g, term1 %s",
	      reading_get(rd, "burst_level", 0),
	      reading_word(rd, "fit2_term1") ? reading_word(rd, "fit2_term1") : "?");
	tr = reading_trace(rd, "decay");
	check(tr && tr->ncols == 7 && tr->nrows == m->decay[1].rec.n &&
		  strcmp(tr->cols[0], "t_s") == 0 && strcmp(tr->cols[6], "a3") == 0 &&
		  trace_at(tr, 0, 0) > 0 && trace_at(tr, 0, 0) <= 0.004 + 1e-12 &&
		  trace_at(tr, 0, 1) == 0,
	      "trace decay: t_s, f1..f3, a1..a3; its first sample %.3f s after the stop, force 0",
	      tr ? trace_at(tr, 0, 0) : -1);
	reading_free(rd);
	sb_free(&out);
	sb_free(&said);
	lab_modal.destroy(m);
}

int main(void)
{
	static const double grounded_levels[3] = { 0.4, 0.25, 0.6 };
	static const double supported_levels[3] = { 0, 0.2, 0.6 };
	double spring_mv, modal_mv;

	gsl_set_error_handler_off();
	refusals();
	all_modes(MODAL_GROUNDED, "grounded", grounded_levels);
	all_modes(MODAL_SUPPORTED, "supported", supported_levels);
	stroke();

	modal_mv = third_mode_move(MODAL_CUBIC_MODAL);
	spring_mv = third_mode_move(MODAL_CUBIC_SPRING);
	check(modal_mv < 1e-6,
	      "mode 3 left out, cubic modal: the kept modes' k, c, p_r^3 move %.2g at most",
	      modal_mv);
	check(spring_mv > 1e-3 && spring_mv > 1000 * modal_mv,
	      "mode 3 left out, cubic spring: they move %.2g (the coupling)", spring_mv);

	return check_done();
}
