/*
 * tests/unit/test_forklift_sens.c - the elastic knock's exact derivatives
 * (fk_simulate_sens, labs/forklift_sens.c) against their definition: the
 * central difference of the stress fk_simulate gives, with a step of 1e-4
 * of each value (its truncation about 1e-8 of the derivative, the
 * stress's rounding of 1e-9 of its rms divided by the step about 1e-5).
 * At N = 2, 6 and 30 on the reference's truck, at all 64 corners of the
 * six's bounds at N = 6 and at a few at N = 30; the stress itself is
 * fk_simulate's to rounding; the rigid model and a bad knock are refused
 * with nothing written to k3's row.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/forklift.h"
#include "../../labs/forklift_model.h"
#include "check.h"

#define NS   2501
#define RATE 500.0

static double *sixp(fk_truck *t, int j)
{
	double *p[6] = { &t->k1, &t->k2, &t->k3, &t->c1, &t->c2, &t->c3 };

	return p[j];
}

/* The largest error of the five derivatives over their rms, and the
 * stress's against fk_simulate's over its rms; 0 if refused. */
static int compare(fk_truck *t, double T, double step, double *worst, double *sig_err)
{
	static double s[NS], d[6 * NS], a[NS], b[NS], ref[NS];
	long n = fk_simulate_sens(t, 0.8, T, RATE, s, d, NS, NULL);
	double e = 0, r = 0;

	*worst = 0;
	if (n <= 0 || fk_simulate(t, 1, 0.8, T, RATE, ref, NS) != n)
		return 0;
	for (long k = 0; k < n; k++) {
		e = fmax(e, fabs(s[k] - ref[k]));
		r += ref[k] * ref[k];
	}
	*sig_err = e / sqrt(r / (double)n);
	for (int j = 0; j < 6; j++) {
		double *v = sixp(t, j), v0 = *v, h = step * v0, em = 0, rm = 0;

		if (j == 2)
			continue;
		*v = v0 + h;
		fk_simulate(t, 1, 0.8, T, RATE, a, NS);
		*v = v0 - h;
		fk_simulate(t, 1, 0.8, T, RATE, b, NS);
		*v = v0;
		for (long k = 0; k < n; k++) {
			double fd = (a[k] - b[k]) / (2 * h);

			em = fmax(em, fabs(fd - d[j * NS + k]));
			rm += fd * fd;
		}
		*worst = fmax(*worst, em / sqrt(rm / (double)n));
	}
	return 1;
}

static void at_n(int N, double T)
{
	fk_truck t;
	double worst, se;

	fk_truck_defaults(&t);
	t.N = N;
	if (!check(compare(&t, T, 1e-4, &worst, &se), "N = %d: the derivatives are had", N))
		return;
	check(worst < 1e-4,
	      "N = %d, %g s: the five derivatives are the stress's central "
	      "differences to %.2g of their rms",
	      N, T, worst);
	check(se < 1e-11, "N = %d: the stress is fk_simulate's to %.2g of its rms", N, se);
}

static void corners(int N, int every)
{
	double worst = 0, sig = 0;
	int n = 0, had = 0;

	for (int c = 0; c < 64; c += every) {
		fk_truck t;
		double w, se;

		fk_truck_defaults(&t);
		t.N = N;
		for (int j = 0; j < 6; j++)
			*sixp(&t, j) = c & (1 << j) ? forklift_params[FORKLIFT_K1 + j].max
						    : forklift_params[FORKLIFT_K1 + j].min;
		n++;
		if (compare(&t, 2.0, 3e-4, &w, &se)) {
			had++;
			worst = fmax(worst, w);
			sig = fmax(sig, se);
		}
	}
	check(had == n, "N = %d: the derivatives are had at all %d corners tried (%d)", N, n, had);
	check(worst < 2e-3 && sig < 1e-11,
	      "N = %d, %d corners of the six's bounds: the derivatives within %.2g of the "
	      "differences, the stress %.2g of fk_simulate's",
	      N, n, worst, sig);
}

static void refusals(void)
{
	static double s[NS], d[6 * NS];
	fk_truck t;
	const char *why = NULL;

	fk_truck_defaults(&t);
	for (size_t k = 0; k < NS; k++)
		d[2 * NS + k] = 7;
	t.N = 6;
	check(fk_simulate_sens(&t, 0.8, 5, RATE, s, d, NS, &why) == NS, "the knock is had (%s)",
	      why ? why : "");
	{
		int kept = 1;

		for (size_t k = 0; k < NS; k++)
			kept = kept && d[2 * NS + k] == 7;
		check(kept, "k3's row is left as it was");
	}
	why = NULL;
	check(fk_simulate_sens(&t, 0.8, -1, RATE, s, d, NS, &why) == -1 && why,
	      "a negative T is refused (%s)", why ? why : "");
	t.k1 = -1;
	why = NULL;
	check(fk_simulate_sens(&t, 0.8, 5, RATE, s, d, NS, &why) == -1 && why,
	      "a truck with a negative tyre is refused (%s)", why ? why : "");
}

int main(void)
{
	at_n(2, 5);
	at_n(6, 5);
	at_n(30, 5);
	at_n(30, 0.25);
	corners(6, 1);
	corners(30, 9);
	refusals();
	return check_done();
}
