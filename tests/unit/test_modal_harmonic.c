/*
 * tests/unit/test_modal_harmonic.c - the harmonic case and the seed's
 * finding B2 (labs/modal.md, "Decisions"): two modes at 3:1, a cubic spring
 * on k1, mode 1 burst and fitted with mode 2 kept and with it ignored,
 * detune walked over the seed's +-10 %, through lab_modal's ops with
 * `ideal 1`.
 *
 * The truth is written here: the 2-DOF modes in closed form (the roots of
 * det(K - lambda M)), the Rayleigh damping alpha M + beta K that gives zeta
 * at both modes, c_r = phi_r^T C phi_r, A_r = knl phi_1r^4. Mode 2's modal
 * acceleration is taken from the decay's accelerations through the true
 * shapes, p'' = [m]^-1 Phi^T M a.
 *
 * The low-level test is filled white-box from the true modes (m->found,
 * m->approp), as tests/unit/test_modal_decay.c does, so that what moves
 * with detune is the truncation's alone: the real `random` test finds
 * these modes well with ideal 1 (256 s: frequencies within 0.001 %, m_r
 * within 0.04 %, the force M phi_1 to 1e-5), but each detune's test has
 * its own modal mass error, which scales c_1 by as much as a third of the
 * finding's 0.13 %.
 *
 * What the bench shows, and is asserted (figures at level 0.2 N, knl 1e7):
 * - both modes kept: mode 1's k_1, c_1 and p1^3 are unaffected at every
 *   detune (0.003 %, 0.01 %, 0.1 % off);
 * - mode 2 ignored: c_1's error is largest at 3:1 (0.13 %, 4 times the
 *   ends'): the energy the cubic passes to mode 2 at 3 omega_1, in
 *   quadrature at resonance, is taken as mode 1's damping;
 * - mode 2's modal acceleration in mode 1's decay peaks at 3:1, twice the
 *   ends' (the seed's "doubled"), and grows as the amplitude squared;
 * - the direct cubic p1^3's error is NOT largest at 3:1: the in-phase part
 *   of mode 2's response, which biases the cubic, changes sign through the
 *   resonance, so the error runs down through 3:1 (+0.9 % at -0.1, -1.1 %
 *   at 0, -2.4 % near +0.05). The seed's "parameters more in error at
 *   exactly 3:1" holds for the damping, not for the cubic.
 * The corners: three times the level (7.5 mm; the backbone puts mode 1 2 %
 * up at the decay's start, yet the peaks stay within a step of 3:1) and
 * half the damping (a sharper peak, some 3.5 times the ends'). With the
 * model's former damping, beta K alone (mode 2 at 6 %), the peak is 1.13
 * times the ends' and the damping's 1.3 times: these checks then fail.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/modal_bench.h"
#include "check.h"

typedef struct truth {
	double M[2], K[2][2], C[2][2];
	double w[2], phi[2][2], m[2], k[2], c[2], A[2], force[2][2];
} truth;

/* The harmonic case's two modes in closed form. */
static void truth_of(const double *p, truth *t)
{
	double k2 = p[MODAL_K2] * (1 + p[MODAL_DETUNE]), qa, qb, qc, alpha, beta;

	memset(t, 0, sizeof *t);
	t->M[0] = p[MODAL_M1];
	t->M[1] = p[MODAL_M2];
	t->K[0][0] = p[MODAL_K1] + k2;
	t->K[0][1] = t->K[1][0] = -k2;
	t->K[1][1] = k2;
	/* det(K - lambda M) = qa lambda^2 + qb lambda + qc */
	qa = t->M[0] * t->M[1];
	qb = -(t->K[0][0] * t->M[1] + t->K[1][1] * t->M[0]);
	qc = t->K[0][0] * t->K[1][1] - k2 * k2;
	for (int r = 0; r < 2; r++) {
		double lam = (-qb + (r ? 1 : -1) * sqrt(qb * qb - 4 * qa * qc)) / (2 * qa);
		double x0 = k2, x1 = t->K[0][0] - lam * t->M[0];
		double piv = fabs(x0) >= fabs(x1) ? x0 : x1;

		t->w[r] = sqrt(lam);
		t->phi[r][0] = x0 / piv;
		t->phi[r][1] = x1 / piv;
	}
	/* zeta_r = alpha / (2 w_r) + beta w_r / 2, zeta at both */
	alpha = 2 * p[MODAL_ZETA] * t->w[0] * t->w[1] / (t->w[0] + t->w[1]);
	beta = 2 * p[MODAL_ZETA] / (t->w[0] + t->w[1]);
	for (int i = 0; i < 2; i++)
		for (int j = 0; j < 2; j++)
			t->C[i][j] = beta * t->K[i][j] + (i == j ? alpha * t->M[i] : 0);
	for (int r = 0; r < 2; r++) {
		double big = 0, piv = 1;

		t->m[r] =
		    t->M[0] * t->phi[r][0] * t->phi[r][0] + t->M[1] * t->phi[r][1] * t->phi[r][1];
		t->k[r] = t->w[r] * t->w[r] * t->m[r];
		for (int i = 0; i < 2; i++)
			for (int j = 0; j < 2; j++)
				t->c[r] += t->phi[r][i] * t->C[i][j] * t->phi[r][j];
		t->A[r] = p[MODAL_KNL] * pow(t->phi[r][0], 4);
		/* perfect appropriation: C phi_r, scaled largest +1 */
		for (int i = 0; i < 2; i++) {
			double v = t->C[i][0] * t->phi[r][0] + t->C[i][1] * t->phi[r][1];

			t->force[r][i] = v;
			if (fabs(v) > big * (1 + 1e-9)) {
				big = fabs(v);
				piv = v;
			}
		}
		for (int i = 0; i < 2; i++)
			t->force[r][i] /= piv;
	}
}

static void fail(const char *what, char *cause)
{
	check(0, "%s: %s", what, cause ? cause : "(no cause)");
	free(cause);
	exit(check_done());
}

static void set(lab_model *m, size_t i, double v)
{
	char *cause = NULL;

	if (lab_modal.set(m, i, v, &cause))
		fail(modal_params[i].name, cause);
}

/* What the low-level test would find (see the head of this file). */
static void lowlevel(lab_model *m, const truth *t)
{
	modal_found_free(&m->found);
	m->found.valid = 1;
	m->found.n = 2;
	for (int r = 0; r < 2; r++) {
		frf_mode *md = &m->found.mode[r];

		md->freq_hz = t->w[r] / (2 * M_PI);
		md->zeta = t->c[r] / (2 * t->m[r] * t->w[r]);
		for (int i = 0; i < 2; i++) {
			md->shape[i] = t->phi[r][i];
			md->force[i] = t->force[r][i];
			m->approp[r][i] = t->force[r][i];
		}
		m->found.m[r] = t->m[r];
		m->approp_ok[r] = 1;
	}
}

/* The fit's coefficient of p_r^3, NAN if it has none. */
static double direct(const modal_fitted *f, int r)
{
	for (size_t j = 0; j < f->fit.nterms; j++)
		if (f->terms[j].j == 0 && f->terms[j].s == r && f->terms[j].i == 3)
			return f->fit.A[j];
	return NAN;
}

/* signed, so that a sign change through 3:1 shows */
static double rel(double got, double want)
{
	return (got - want) / fabs(want);
}

typedef struct walk_pt {
	double d;
	double k2, c2, a2; /* mode 1's errors, both modes kept */
	double k1, c1, a1; /* and mode 2 ignored */
	double acc;        /* rms p2'' over rms p1'' in mode 1's decay */
	double amp;        /* mode 1's amplitude at the decay's start, m */
} walk_pt;

/* Mode 1 burst for 3 s at level and fitted both ways, at detune d. */
static void at(double d, double level, double zeta, walk_pt *o)
{
	double p[MODAL_NPARAMS], s1 = 0, s2 = 0, pk = 0;
	char *argv[2] = { "1", "3" }, *cause = NULL;
	const modal_acq *a;
	lab_model *m;
	strbuf out;
	long spent = 0;
	truth t;

	for (size_t i = 0; i < MODAL_NPARAMS; i++)
		p[i] = modal_params[i].def;
	p[MODAL_CASE] = MODAL_HARMONIC;
	p[MODAL_MODES] = 2;
	p[MODAL_KNL] = 1e7; /* the seed's */
	p[MODAL_DETUNE] = d;
	p[MODAL_IDEAL] = 1;
	p[MODAL_LEVEL] = level;
	p[MODAL_ZETA] = zeta;
	m = lab_modal.create(p, 11);
	if (!m)
		fail("the modal bench starts", NULL);
	truth_of(p, &t);
	lowlevel(m, &t);
	sb_init(&out);
	if (lab_modal.act(m, MODAL_ACT_BURST, 2, argv, &out, &cause))
		fail("burst 1 3", cause);
	sb_free(&out);
	/* until the decay has died away, on the bench's own test */
	while (lab_modal.busy(m) && spent < 600000) {
		if (lab_modal.advance(m, 1000, &cause))
			fail("advance", cause);
		spent += 1000;
	}
	check(!lab_modal.busy(m) && m->fitted[0].valid && m->fitted[0].kept == 2 &&
		  !m->decay[0].clipped,
	      "detune %+.2f, level %g: burst 1 ends, fitted on both modes (%s)", d, level,
	      m->fitted[0].why);
	a = &m->decay[0].rec;
	for (size_t k = 0; k < a->n; k++) {
		double q[2];

		for (int r = 0; r < 2; r++)
			q[r] = (t.M[0] * t.phi[r][0] * a->a[0][k] +
				t.M[1] * t.phi[r][1] * a->a[1][k]) /
			       t.m[r];
		s1 += q[0] * q[0];
		s2 += q[1] * q[1];
		/* the first 0.2 s at the default fs: a cycle and a half */
		if (k < 50)
			pk = fmax(pk, fabs(q[0]));
	}
	o->d = d;
	o->acc = a->n ? sqrt(s2 / s1) : NAN;
	o->amp = pk / (t.w[0] * t.w[0]);
	o->k2 = rel(m->fitted[0].fit.k, t.k[0]);
	o->c2 = rel(m->fitted[0].fit.c, t.c[0]);
	o->a2 = rel(direct(&m->fitted[0], 0), t.A[0]);
	set(m, MODAL_MODES, 1);
	check(m->fitted[0].valid && m->fitted[0].kept == 1,
	      "detune %+.2f: mode 1 refitted on itself alone", d);
	o->k1 = rel(m->fitted[0].fit.k, t.k[0]);
	o->c1 = rel(m->fitted[0].fit.c, t.c[0]);
	o->a1 = rel(direct(&m->fitted[0], 0), t.A[0]);
	lab_modal.destroy(m);
}

/* The walk's point where |f| is largest. */
static int argmax(const walk_pt *w, int n, double (*f)(const walk_pt *))
{
	int b = 0;

	for (int i = 1; i < n; i++)
		if (fabs(f(&w[i])) > fabs(f(&w[b])))
			b = i;
	return b;
}

static double c_one(const walk_pt *w)
{
	return w->c1;
}
static double a_one(const walk_pt *w)
{
	return w->a1;
}
static double acc(const walk_pt *w)
{
	return w->acc;
}

#define NW 11
/* the seed's +-10 % and finer near 3:1; W0 is detune 0 */
static const double walk_d[NW] = {
	-0.1, -0.05, -0.03, -0.02, -0.01, 0, 0.01, 0.02, 0.03, 0.05, 0.1
};
#define W0 5

/* The peak is at 3:1 or one walk step (0.01) either side of it. */
static int at_3to1(int i)
{
	return i >= W0 - 1 && i <= W0 + 1;
}

/* The walk at level and zeta: every point printed, and the worst of the
 * both-modes errors. */
static void walk(double level, double zeta, walk_pt *w, double worst[3])
{
	worst[0] = worst[1] = worst[2] = 0;
	for (int i = 0; i < NW; i++) {
		at(walk_d[i], level, zeta, &w[i]);
		printf("# level %g, zeta %g, detune %+5.2f: both modes k %+.4f %% c %+.4f %% p1^3 "
		       "%+.3f %% | "
		       "mode 2 ignored k %+.4f %% c %+.4f %% p1^3 %+.3f %% | rms p2''/p1'' %.4f, "
		       "a1 %.2f mm\n",
		       level, zeta, w[i].d, 100 * w[i].k2, 100 * w[i].c2, 100 * w[i].a2,
		       100 * w[i].k1, 100 * w[i].c1, 100 * w[i].a1, w[i].acc, 1e3 * w[i].amp);
		worst[0] = fmax(worst[0], fabs(w[i].k2));
		worst[1] = fmax(worst[1], fabs(w[i].c2));
		worst[2] = fmax(worst[2], fabs(w[i].a2));
	}
}

/* The seed's two figures that hold, on a walk: with mode 2 ignored c_1's
 * error, and mode 2's modal acceleration, are largest at 3:1 (or a step
 * from it), by at least by_c and by_acc over the walk's ends. */
static void peaks(const walk_pt *w, const double worst[3], double level, double zeta, double by_c,
		  double by_acc)
{
	int i = argmax(w, NW, c_one), j = argmax(w, NW, acc);
	double c_ends = fmax(fabs(w[0].c1), fabs(w[NW - 1].c1));
	double a_ends = fmax(w[0].acc, w[NW - 1].acc);

	/* the seed: with both modes fitted all the relevant terms are in the
	 * model, and mode 1's parameters are not affected, 3:1 or not */
	check(worst[0] < 2e-4 && worst[1] < 1e-3 && worst[2] < 4e-3,
	      "level %g, zeta %g, both modes kept, detune -0.1..0.1: mode 1's k within %.4f %%, c "
	      "within %.4f %%, p1^3 within %.3f %%",
	      level, zeta, 100 * worst[0], 100 * worst[1], 100 * worst[2]);
	/* mode 2 ignored: the energy the cubic passes to mode 2 at 3
	 * omega_1, in quadrature at resonance, is taken as mode 1's damping */
	check(
	    at_3to1(i) && w[i].c1 > 0 && w[i].c1 > by_c * c_ends && w[i].c1 > 5 * worst[1],
	    "level %g, zeta %g, mode 2 ignored: c_1's error is largest at detune %+.2f (+%.3f %%, "
	    "%.1f times the ends' %.3f %%, %.0f times the both-modes error)",
	    level, zeta, w[i].d, 100 * w[i].c1, w[i].c1 / c_ends, 100 * c_ends, w[i].c1 / worst[1]);
	check(
	    at_3to1(j) && w[j].acc > by_acc * a_ends,
	    "level %g, zeta %g: mode 2's rms modal acceleration in mode 1's decay peaks at detune "
	    "%+.2f, %.4f of mode 1's, %.2f and %.2f times that at -+0.1",
	    level, zeta, w[j].d, w[j].acc, w[j].acc / w[0].acc, w[j].acc / w[NW - 1].acc);
}

int main(void)
{
	walk_pt w[NW], lo;
	double worst[3];
	int i;

	gsl_set_error_handler_off();
	/* the seed's case: zeta 2 % at both modes, the default level */
	walk(0.2, 0.02, w, worst);
	peaks(w, worst, 0.2, 0.02, 3, 1.8);
	/* the seed: mode 2's modal acceleration while exciting mode 1
	 * doubles at exactly 3:1 */
	check(w[W0].acc > 1.8 * w[0].acc && w[W0].acc > 1.8 * w[NW - 1].acc &&
		  w[W0].acc < 2.5 * fmax(w[0].acc, w[NW - 1].acc),
	      "zeta 2 %%: at 3:1 mode 2's modal acceleration is %.2f and %.2f times that at -+0.1 "
	      "(the seed: doubled)",
	      w[W0].acc / w[0].acc, w[W0].acc / w[NW - 1].acc);

	/* and what does not hold: the direct cubic's error is not largest at
	 * 3:1; it runs down through it (the in-phase part of mode 2's
	 * response changes sign at resonance) to its largest past it */
	i = argmax(w, NW, a_one);
	check(
	    !at_3to1(i) && w[1].a1 > w[W0].a1 && w[W0].a1 > w[NW - 2].a1 &&
		fabs(w[i].a1) > 1.5 * fabs(w[W0].a1),
	    "mode 2 ignored: p1^3's error is not largest at 3:1: %+.2f %% at -0.05, %+.2f %% at 0, "
	    "%+.2f %% at +0.05, largest %+.2f %% at detune %+.2f",
	    100 * w[1].a1, 100 * w[W0].a1, 100 * w[NW - 2].a1, 100 * w[i].a1, w[i].d);

	/* mode 2 is driven by the cubic's p1^3: its share goes as mode 1's
	 * amplitude squared (a quarter of the level, a sixteenth) */
	at(0, 0.05, 0.02, &lo);
	{
		double want = pow(w[W0].amp / lo.amp, 2), got = w[W0].acc / lo.acc;

		check(fabs(got / want - 1) < 0.05,
		      "at 3:1, level 0.2 against 0.05 N: p2''/p1'' %.4f against %.5f, %.2f times, "
		      "the "
		      "amplitude ratio squared %.2f",
		      w[W0].acc, lo.acc, got, want);
	}

	/* the corners: three times the level (7.5 mm, the backbone 2 %
	 * up at the decay's start, yet the peak stays within a step of 3:1),
	 * and half the damping (a sharper resonance) */
	walk(0.6, 0.02, w, worst);
	peaks(w, worst, 0.6, 0.02, 3, 1.8);
	walk(0.2, 0.01, w, worst);
	peaks(w, worst, 0.2, 0.01, 10, 3);
	return check_done();
}
