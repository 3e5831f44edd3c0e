/*
 * tests/unit/test_class_forklift_answer.c - the forklift bench's answer in
 * a class (labs/forklift_class.c): the cylinder's k3.
 *
 *  - truth() is the reference truck's k3, 8.8e6 N/m (as in
 *    labs/forklift.md, "Defaults"), times the rig's k3 factor, at the corners and in the
 *    middle, the other factors whatever they are;
 *  - own() reads the session's readings as they were written here: the
 *    latest elastic fit recorded before any `truck`, never a rigid fit
 *    nor one recorded after a truck was put in; with none it says what
 *    to take, and takes none;
 *  - the tolerance: a k3 as far off as the sheet's elastic fit came at
 *    the worst corner measured (-8.5 %) gets the mark, 1.2 times the
 *    tolerance, the sheet's rigid fit (-20 %) and the neighbouring rig's
 *    k3 do not;
 *  - one real fit, cheap: the elastic model on 4 elements fitted once
 *    from the start values on the real truck (noise on) at the worst
 *    corner, through the command language, gives own() within the
 *    tolerance of truth(); a truck put in and fitted after it changes
 *    neither. The sheet's own fit (10 elements after the rigid fit 4)
 *    costs 3 to 12 s a rig; its figures at the corners are in
 *    labs/forklift.md, "Running a class".
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/session.h"
#include "../../labs/forklift.h"
#include "bench_check.h"
#include "class_check.h"

#define K3_REF 8.8e6 /* labs/forklift.md, "Defaults" */

static const lab_answer *const k3 = &forklift_answers[FORKLIFT_ANS_K3];

static const double rigs[][FORKLIFT_NVARY] = {
	{ 1, 1, 1, 1, 1, 1 },
	{ 0.8, 0.8, 0.8, 0.75, 0.75, 0.75 },
	{ 1.2, 1.2, 1.2, 1.25, 1.25, 1.25 },
	{ 0.8, 0.8, 1.2, 0.75, 0.75, 1.25 },
	{ 1.2, 1.2, 0.8, 1.25, 1.25, 0.75 },
};
#define NRIGS (sizeof rigs / sizeof rigs[0])

static int judged(double v, double truth)
{
	return within(k3, v, truth);
}

/* A reading as record writes one after a fit: its number, the model, the
 * truck count, the six. */
static void add_fit(eng_session *s, int fit_no, const char *model, int trucks, double k)
{
	lab_reading *r = reading_new(100L * fit_no, "fit");
	static const char *const six[] = { "fit_k1", "fit_k2", "fit_k3",
					   "fit_c1", "fit_c2", "fit_c3" };
	const double v[] = { 3e6, 4e6, k, 3e3, 3e3, 2e4 };

	reading_num(r, "truck_no", trucks);
	reading_num(r, "fit_no", fit_no);
	reading_text(r, "fit_model", model);
	for (int j = 0; j < 6; j++)
		reading_num(r, six[j], v[j]);
	session_add_reading(s, r);
}

static void test_truth(void)
{
	eng_session *s = session_new(&lab_forklift, 1);

	for (size_t i = 0; i < NRIGS; i++) {
		double t = NAN;
		char *cause = NULL;
		int rc = k3->truth(rigs[i], s, &t, &cause);

		check(rc == 0 && fabs(t / (K3_REF * rigs[i][2]) - 1) < 1e-12,
		      "rig k3 x %.2f (k1 x %.2f): truth %.6g N/m, the reference's 8.8e6 times "
		      "the factor %.6g",
		      rigs[i][2], rigs[i][0], t, K3_REF * rigs[i][2]);
		free(cause);
	}
	session_free(s);
}

static void test_own(void)
{
	eng_session *s = session_new(&lab_forklift, 1);
	char *cause = NULL;
	double v = NAN;
	int rc = k3->own(s, &v, &cause);

	/* each call before its check: the check's message reads what it gave */
	check(rc == -1 && cause && strstr(cause, "step 5") && isnan(v),
	      "no readings: own takes none and names step 5 (%s)", cause ? cause : "no cause");
	free(cause);
	cause = NULL;
	add_fit(s, 1, "rigid", 0, 7.04e6);
	rc = k3->own(s, &v, &cause);
	check(rc == -1 && cause && isnan(v),
	      "a rigid fit only: own takes none (%s)", cause ? cause : "no cause");
	free(cause);
	cause = NULL;
	add_fit(s, 2, "fe", 0, 8.62e6);
	rc = k3->own(s, &v, &cause);
	check(rc == 0 && v == 8.62e6, "the elastic fit's k3: %.6g", v);
	free(cause);
	cause = NULL;
	add_fit(s, 3, "fe", 0, 8.71e6);
	rc = k3->own(s, &v, &cause);
	check(rc == 0 && v == 8.71e6,
	      "a second elastic fit: the latest's k3, %.6g", v);
	/* the sheet's step 6: a rigid fit of a typed truck, then an elastic
	 * one, both after `truck` */
	add_fit(s, 4, "rigid", 1, 12e6);
	add_fit(s, 5, "fe", 1, 12.1e6);
	v = NAN;
	rc = k3->own(s, &v, &cause);
	check(rc == 0 && v == 8.71e6,
	      "fits after a truck put in: still the bench's own truck's, %.6g", v);
	free(cause);
	session_free(s);

	s = session_new(&lab_forklift, 1);
	cause = NULL;
	v = NAN;
	add_fit(s, 1, "fe", 1, 12.1e6);
	rc = k3->own(s, &v, &cause);
	check(rc == -1 && cause && strstr(cause, "truck") && isnan(v),
	      "an elastic fit of a typed truck only: none, and says why (%s)",
	      cause ? cause : "no cause");
	free(cause);
	session_free(s);
}

static void test_tolerance(void)
{
	double t = K3_REF * 1.2;

	check(k3->tol > 0 && k3->tol < 0.20 && k3->tol_abs == 0,
	      "k3's tolerance %.0f %% is under the rigs' 20 %% spread", 100 * k3->tol);
	check(judged(t * (1 - 0.085), t) && judged(t * (1 + 0.014), t),
	      "the sheet's worst corner (-8.5 %%) and its most (+1.4 %%) get the mark");
	check(!judged(t * (1 - 1.2 * k3->tol), t) && !judged(t * (1 + 1.2 * k3->tol), t),
	      "1.2 times the tolerance either way does not");
	check(!judged(t * 0.80, t), "the sheet's rigid fit, 20 %% low, does not");
	check(!judged(K3_REF, t), "on a rig of k3 x 1.2 the reference truck's k3 does not");
}

/* The elastic model, 4 elements, fitted once from the start values on
 * the real truck of the worst corner: own() within the tolerance of
 * truth() (-7.5 % on seed 3); a truck put in and fitted after changes
 * neither. */
static void test_real_fit(void)
{
	eng_rig rig = { 0 };
	char *cause = NULL;
	const double *fa = rigs[3];
	eng_bench *b;
	double t = NAN, v = NAN;
	int rc;

	for (size_t j = 0; j < FORKLIFT_NVARY; j++)
		rig.factor[j] = fa[j];
	b = bench_new_rig(&lab_forklift, 3, &rig, &cause);
	if (!b) {
		printf("FAIL: bench_new_rig: %s\n", cause);
		exit(1);
	}
	check(run(b, "set model fe; set elements 4; bump 0.8; fit; record\n", &cause) == 0,
	      "the elastic fit on the rig (%s)", cause ? cause : "ok");
	free(cause);
	cause = NULL;
	k3->truth(b->sess->rig.factor, b->sess, &t, &cause);
	rc = k3->own(b->sess, &v, &cause);
	check(rc == 0 && judged(v, t),
	      "rig k1 k2 x 0.8, k3 x 1.2: own %.5g N/m, %+.1f %% off the truth %.5g "
	      "(tolerance %.0f %%)",
	      v, 100 * (v / t - 1), t, 100 * k3->tol);
	free(cause);
	cause = NULL;
	check(run(b, "set ideal 1; truck 5e6 3e6 12e6 2500 4000 4e4; bump 0.8; fit; record\n",
		  &cause) == 0,
	      "a typed truck fitted after (%s)", cause ? cause : "ok");
	free(cause);
	cause = NULL;
	{
		double v2 = NAN, t2 = NAN;

		k3->truth(b->sess->rig.factor, b->sess, &t2, &cause);
		k3->own(b->sess, &v2, &cause);
		check(v2 == v && t2 == t, "after it: own %.6g and truth %.6g as before", v2, t2);
	}
	free(cause);
	bench_free(b);
}

int main(void)
{
	test_truth();
	test_own();
	test_tolerance();
	test_real_fit();
	return check_done();
}
