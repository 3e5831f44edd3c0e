/*
 * tests/unit/test_class_modal.c - the modal bench on a class's rig
 * (labs/modal_class.c): with the factors at corners of the spreads and at 1,
 *
 *  - the model follows them: the accelerations the equations give for a
 *    state set by hand against M^-1 (K x + knl d^3 + C v) built here with
 *    k12, k23, knl and zeta times their factors (C = beta K on the
 *    free-free chain, beta = 2 zeta / omega_2 from gsl_eigen_gensymm), while
 *    params and get show the labels;
 *  - the answers' truth() is the eigenvalues of the rig's chain computed
 *    here, and own(), from a low-level test, is within the tolerance of
 *    it (a 128 s DC test here for the time it costs; the sheet's 512 s one
 *    was measured for labs/modal.md, "Running a class");
 *  - with every factor 1 the bench is the one outside a class.
 */
#include <gsl/gsl_eigen.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/session.h"
#include "../../labs/modal.h"
#include "../../labs/modal_bench.h"
#include "bench_check.h"
#include "class_check.h"

/* k12, k23, zeta, knl: the middle and opposite corners */
static const double rigs[][MODAL_NVARY] = {
	{ 1, 1, 1, 1 },
	{ 0.94, 1.06, 0.75, 1.25 },
	{ 1.06, 0.94, 1.25, 0.75 },
	{ 1.06, 1.06, 0.75, 0.75 },
};
#define NRIGS (sizeof rigs / sizeof rigs[0])

/* Eigenvalues (rad/s, ascending) of the chain on 1 kg masses: springs
 * k12, k23, and ks at masses 1 and 3 to ground. */
static void chain_omega(double k12, double k23, double ks, double w[3])
{
	double K[9] = { k12 + ks, -k12, 0, -k12, k12 + k23, -k23, 0, -k23, k23 + ks };
	double M[9] = { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
	gsl_matrix_view kv = gsl_matrix_view_array(K, 3, 3), mv = gsl_matrix_view_array(M, 3, 3);
	gsl_vector *ev = gsl_vector_alloc(3);
	gsl_eigen_gensymm_workspace *ws = gsl_eigen_gensymm_alloc(3);

	gsl_eigen_gensymm(&kv.matrix, &mv.matrix, ev, ws);
	for (int i = 0; i < 3; i++)
		w[i] = sqrt(fmax(gsl_vector_get(ev, i), 0));
	for (int i = 0; i < 3; i++)
		for (int j = i + 1; j < 3; j++)
			if (w[j] < w[i]) {
				double t = w[i];
				w[i] = w[j];
				w[j] = t;
			}
	gsl_eigen_gensymm_free(ws);
	gsl_vector_free(ev);
}

/* The free-free chain (C = beta K exactly, no shakers with ideal 1) with
 * mass 2 at d = 4 mm moving at v = 0.1 m/s, the others at rest: a =
 * -(K x + f_NL + beta K v), the cubic spring's knl d^3 pushing mass 2 back
 * and mass 3 on. */
static void test_follows(const double *fa)
{
	eng_bench *b = rig_bench_of(&lab_modal, fa, 3);
	char *err = NULL, *cause = NULL;
	double k12 = 1230 * fa[MODAL_VARY_K12], k23 = 1230 * fa[MODAL_VARY_K23];
	double knl = 5e6 * fa[MODAL_VARY_KNL], zeta = 0.02 * fa[MODAL_VARY_ZETA], w[3], beta;
	double x[3] = { 0, 4e-3, 0 }, v[3] = { 0, 0.1, 0 }, want[3], worst = 0;
	modal_signals s;

	check(run(b, "set ideal 1; set noise 0; set case freefree\n", &err) == 0,
	      "rig %.2f %.2f %.2f %.2f: free-free (%s)", fa[0], fa[1], fa[2], fa[3], err ? err : "ok");
	free(err);
	chain_omega(k12, k23, 0, w);
	beta = 2 * zeta / w[1];
	want[0] = (k12 * x[1] + beta * k12 * v[1]);
	want[1] = -((k12 + k23) * x[1] + knl * x[1] * x[1] * x[1] + beta * (k12 + k23) * v[1]);
	want[2] = (k23 * x[1] + knl * x[1] * x[1] * x[1] + beta * k23 * v[1]);
	check(modal_model_set_state(b->model->mm, x, v, &cause) == 0, "the state is set (%s)",
	      cause ? cause : "ok");
	free(cause);
	modal_model_signals(b->model->mm, &s);
	for (int i = 0; i < 3; i++)
		worst = fmax(worst, fabs(s.a[i] - want[i]) / fabs(want[i]));
	check(worst < 1e-9,
	      "rig k12 x %.2f k23 x %.2f zeta x %.2f knl x %.2f: a = %.6g %.6g %.6g m/s^2, the "
	      "rig's M^-1 (K x + knl d^3 + beta K v) %.6g %.6g %.6g (worst %.1e)",
	      fa[0], fa[1], fa[2], fa[3], s.a[0], s.a[1], s.a[2], want[0], want[1], want[2], worst);
	check(b->params[MODAL_K12] == 1230 && lab_modal.get(b->model, MODAL_K23) == 1230 &&
		      lab_modal.get(b->model, MODAL_ZETA) == 0.02 &&
		      lab_modal.get(b->model, MODAL_KNL) == 5e6,
	      "rig %.2f: params and get show the labels k12, k23 1230, zeta 0.02, knl 5e6", fa[0]);
	bench_free(b);
}

/* The sheet's procedure 2 at a quarter of its length: 128 s with DC
 * accelerometers gives the frequencies within 0.09 % and mode 2's damping
 * within 6.4 % on every corner (512 s: 0.021 % and 0.55 %). */
static void test_answers(const double *fa, unsigned long seed)
{
	eng_bench *b = rig_bench_of(&lab_modal, fa, seed);
	char *err = NULL;
	double w[3], want[MODAL_NANSWERS];

	chain_omega(1230 * fa[MODAL_VARY_K12], 1230 * fa[MODAL_VARY_K23], 9.5, w);
	want[MODAL_ANS_F2] = w[1] / (2 * M_PI);
	want[MODAL_ANS_F3] = w[2] / (2 * M_PI);
	check(run(b, "set sensor dc; random 0.2 128; record\n", &err) == 0,
	      "rig %.2f %.2f %.2f %.2f: the low-level test (%s)", fa[0], fa[1], fa[2], fa[3],
	      err ? err : "ok");
	free(err);
	for (size_t k = 0; k < MODAL_NANSWERS; k++) {
		const lab_answer *a = &modal_answers[k];
		double truth = NAN, own = NAN;
		char *cause = NULL;
		int rt = a->truth(fa, b->sess, &truth, &cause), ro;

		free(cause);
		cause = NULL;
		ro = a->own(b->sess, &own, &cause);
		if (k != MODAL_ANS_ZETA2) {
			check(rt == 0 && fabs(truth / want[k] - 1) < 1e-9,
			      "rig %.2f %.2f: %s's truth %.7g Hz, the chain's eigenvalue %.7g", fa[0],
			      fa[1], a->name, truth, want[k]);
			check(ro == 0 && within(a, own, truth),
			      "rig %.2f %.2f: %s from the test %.6g Hz, %+.3f %% off the truth "
			      "(tolerance %.2f %%) (%s)",
			      fa[0], fa[1], a->name, own, 100 * (own / truth - 1), 100 * a->tol,
			      cause ? cause : "ok");
		} else {
			check(rt == 0 && ro == 0 && fabs(own / truth - 1) < 0.08,
			      "rig zeta x %.2f: zeta2 from the 128 s test %.5f, %+.2f %% off the truth "
			      "%.5f (within 8 %%; the sheet's 512 s test within the tolerance %.0f %%)",
			      fa[2], own, 100 * (own / truth - 1), truth, 100 * a->tol);
			if (fa[MODAL_VARY_ZETA] != 1)
				check(!within(a, 0.0214, truth),
				      "rig zeta x %.2f: the label's 2.14 %% is judged wrong", fa[2]);
		}
		/* springs moved together (one against the other, f3 barely moves) */
		if (fa[MODAL_VARY_K12] == fa[MODAL_VARY_K23] && fa[MODAL_VARY_K12] != 1 &&
		    k != MODAL_ANS_ZETA2) {
			double w0[3];

			chain_omega(1230, 1230, 9.5, w0);
			check(!within(a, w0[k + 1] / (2 * M_PI), truth),
			      "rig %.2f %.2f: the labels' %s %.5g Hz is judged wrong against %.5g",
			      fa[0], fa[1], a->name, w0[k + 1] / (2 * M_PI), truth);
		}
		free(cause);
	}
	bench_free(b);
}

/* No low-level test, no answer: own() says what to run; one on another
 * structure does not count. */
static void test_no_readings(void)
{
	eng_bench *b = rig_bench_of(&lab_modal, rigs[1], 1);
	double v = NAN;
	char *cause = NULL, *err = NULL;
	int ro = modal_answers[MODAL_ANS_F2].own(b->sess, &v, &cause);

	check(ro == -1 && cause && strstr(cause, "random"),
	      "no test: own says what to run (%s)", cause ? cause : "nothing");
	free(cause);
	cause = NULL;
	check(run(b, "set ideal 1; set case grounded; random 0.2 16; record\n", &err) == 0,
	      "a test on the grounded chain (%s)", err ? err : "ok");
	free(err);
	ro = modal_answers[MODAL_ANS_F2].own(b->sess, &v, &cause);
	check(ro == -1, "a test on another structure gives no answer (%s)", cause ? cause : "one");
	free(cause);
	bench_free(b);
}

/* All factors 1: the same readings as a bench outside a class. */
static void test_outside(void)
{
	char *err = NULL;
	eng_bench *a = bench_new(&lab_modal, 5, &err), *b = rig_bench_of(&lab_modal, rigs[0], 5);
	const char *script = "random 0.2 16; record\n";
	double fa = NAN, fb = NAN, za = NAN, zb = NAN;

	check(a && run(a, script, &err) == 0 && run(b, script, &err) == 0, "both run (%s)",
	      err ? err : "ok");
	free(err);
	if (a->sess->nreadings == 1 && b->sess->nreadings == 1) {
		fa = reading_get(a->sess->readings[0], "mode2_hz", NAN);
		fb = reading_get(b->sess->readings[0], "mode2_hz", NAN);
		za = reading_get(a->sess->readings[0], "mode3_zeta", NAN);
		zb = reading_get(b->sess->readings[0], "mode3_zeta", NAN);
	}
	check(isfinite(fa) && isfinite(za) && fa == fb && za == zb,
	      "factors 1: mode 2 at %.9g Hz and %.9g outside a class, to the bit", fb, fa);
	bench_free(a);
	bench_free(b);
}

int main(void)
{
	for (size_t k = 0; k < NRIGS; k++) {
		test_follows(rigs[k]);
		test_answers(rigs[k], 7 + k);
	}
	test_no_readings();
	test_outside();
	return check_done();
}
