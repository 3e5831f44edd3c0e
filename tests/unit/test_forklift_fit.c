/*
 * tests/unit/test_forklift_fit.c - the forklift bench's identification
 * (labs/forklift_fit.h), against truths written here: records made by the
 * model (fk_simulate) from trucks whose six values this file sets, with
 * noise and a gauge scale this file adds, and S recomputed here from its
 * definition (q* = sum s e / sum s^2, S = sum (q* s - e)^2 dt):
 *
 *  - no noise, a start at the bounds' geometric middle: k3 and c3 within
 *    1 %, the tyres within 10 %, S down by 1e4 at least, for the rigid
 *    model and for the elastic one at N = 6 (the bench's 30 takes 60 ms a
 *    simulation and 8 s a start; 6 takes 2 ms and keeps the test short);
 *  - gauge noise of 0.5 MPa rms (this file's own RNG) and a gauge reading
 *    1 / 1.1 of the stress: k3 and c3 within 3 %, every value within 3 of
 *    its standard errors, q within 1 % of 1 / 1.1, S the noise's;
 *  - fkf_stop after a few steps: the best so far stands, S never rose, and
 *    the parameters kept give the S kept;
 *  - multi-start from a poor start on a truck toward the corners (soft
 *    front tyres and cylinder) that the poor start alone misses: no worse
 *    than that start, the truck found, and the same seed gives the same
 *    fit, bit for bit;
 *  - sensitivity at the truth: every +-20 % raises S, k3 more than either
 *    tyre's k and c3 more than either tyre's c;
 *  - refusals, with nothing returned; a start on the bounds is taken and
 *    moves off them.
 *
 * The records are the bench's 5 s at 500 Hz (2501 samples).
 */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../../labs/forklift_fit.h"
#include "check.h"

#define RATE  500.0
#define T_REC 5.0
#define NS    2501 /* T_REC * RATE + 1 */
#define TIP   0.8

static const char *const names[FKF_NP] = { "k1", "k2", "k3", "c1", "c2", "c3" };
/* The fit's bounds, as labs/forklift_params.c has them. */
static const double LO[FKF_NP] = { 0.5e6, 0.5e6, 1e6, 500, 500, 2e3 };
static const double HI[FKF_NP] = { 10e6, 10e6, 20e6, 10e3, 10e3, 2e5 };

static double now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void set_six(fk_truck *t, const double p[FKF_NP])
{
	t->k1 = p[0];
	t->k2 = p[1];
	t->k3 = p[2];
	t->c1 = p[3];
	t->c2 = p[4];
	t->c3 = p[5];
}

/* The truck's record (no noise, scale 1), into rec[NS]. */
static void record(const fk_truck *geom, int elastic, const double p[FKF_NP], double *rec)
{
	fk_truck t = *geom;

	set_six(&t, p);
	if (fk_simulate(&t, elastic, TIP, T_REC, RATE, rec, NS) != NS) {
		fprintf(stderr, "the model refused the test's truck\n");
		exit(2);
	}
}

/* S at p from its definition, q* into *q. */
static double S_here(const fkf_problem *pb, const double p[FKF_NP], double *q)
{
	static double sig[NS];
	double se = 0, ss = 0, S = 0, qs;

	record(&pb->truck, pb->elastic, p, sig);
	for (size_t k = 0; k < pb->n; k++) {
		se += sig[k] * pb->record[k];
		ss += sig[k] * sig[k];
	}
	qs = se / ss;
	for (size_t k = 0; k < pb->n; k++)
		S += (qs * sig[k] - pb->record[k]) * (qs * sig[k] - pb->record[k]) / RATE;
	if (q)
		*q = qs;
	return S;
}

static void middle(double p[FKF_NP])
{
	for (int j = 0; j < FKF_NP; j++)
		p[j] = sqrt(LO[j] * HI[j]);
}

/* A whole fit; 0, or -1 if it was refused. */
static int fit(const fkf_problem *pb, const double start[FKF_NP], int starts, unsigned long seed,
	       fkf_result *r)
{
	const char *why = NULL;
	fkf_fit *f = fkf_begin(pb, start, LO, HI, starts, seed, &why);
	int rc;

	if (!f) {
		check(0, "fkf_begin refused: %s", why);
		return -1;
	}
	while (fkf_step(f))
		;
	rc = fkf_end(f, r, &why);
	fkf_free(f);
	return rc;
}

/* ---- exact records ---- */

static void exact(const char *label, int elastic, int N, const double truth[FKF_NP])
{
	static double rec[NS];
	fk_truck t;
	fkf_problem pb;
	fkf_result r;
	double start[FKF_NP], t0, q;

	fk_truck_defaults(&t);
	t.N = N;
	record(&t, elastic, truth, rec);
	pb = (fkf_problem){ rec, NS, RATE, TIP, t, elastic };
	middle(start);
	t0 = now();
	if (fit(&pb, start, 0, 1, &r))
		return;
	printf("# %s: %d iterations, S %.4g -> %.4g, %.3f s\n", label, r.iterations, r.S_start, r.S,
	       now() - t0);
	for (int j = 0; j < FKF_NP; j++)
		check_rel(r.p[j], truth[j], j == FKF_K3 || j == FKF_C3 ? 0.01 : 0.10,
			  "%s, exact record from the middle: %s", label, names[j]);
	check(r.S_start >= 1e4 * r.S, "%s: S falls by 1e4 at least (%.4g -> %.4g)", label,
	      r.S_start, r.S);
	check_rel(r.S_start, S_here(&pb, start, NULL), 1e-9, "%s: S at the start as defined",
		  label);
	check_abs(r.S, S_here(&pb, r.p, &q), 1e-9 * r.S_start, "%s: S at the best as defined",
		  label);
	check_rel(r.q, q, 1e-6, "%s: q at the best is q*", label);
	check_rel(r.q, 1, 1e-4, "%s: q = 1 for a record of the model itself", label);
}

/* ---- noise and a gauge scale ---- */

static void noisy(void)
{
	static double rec[NS];
	const double truth[FKF_NP] = { 5e6, 3e6, 12e6, 2500, 4000, 4e4 };
	const double scale = 1 / 1.1; /* the gauge reads 1 / 1.1 of the stress */
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
	fk_truck t;
	fkf_problem pb;
	fkf_result r;
	double start[FKF_NP], t0;

	gsl_rng_set(rng, 12345);
	fk_truck_defaults(&t);
	record(&t, 0, truth, rec);
	for (size_t k = 0; k < NS; k++)
		rec[k] = scale * rec[k] + gsl_ran_gaussian(rng, 0.5);
	gsl_rng_free(rng);
	pb = (fkf_problem){ rec, NS, RATE, TIP, t, 0 };
	middle(start);
	t0 = now();
	if (fit(&pb, start, 0, 1, &r))
		return;
	printf("# noise 0.5 MPa, scale 1/1.1: %d iterations, S %.4g -> %.4g (n sigma^2 dt = %.4g), "
	       "%.3f s\n",
	       r.iterations, r.S_start, r.S, NS * 0.25 / RATE, now() - t0);
	check(r.have_errors, "noise: the covariance is had");
	check_rel(r.p[FKF_K3], truth[FKF_K3], 0.03, "noise: k3 within 3 %%");
	check_rel(r.p[FKF_C3], truth[FKF_C3], 0.03, "noise: c3 within 3 %%");
	for (int j = 0; j < FKF_NP; j++) {
		printf("# %s %.5g +- %.3g (truth %.5g, %.2f sd off)\n", names[j], r.p[j], r.sd[j],
		       truth[j], (r.p[j] - truth[j]) / r.sd[j]);
		check(fabs(r.p[j] - truth[j]) < 3 * r.sd[j] && r.sd[j] < 0.5 * truth[j],
		      "noise: %s within 3 standard errors of the truth", names[j]);
	}
	check_rel(r.q, scale, 0.01, "noise: q is the gauge's scale");
	/* S at the minimum is the noise's: n sigma^2 dt, within its scatter */
	check_rel(r.S, NS * 0.25 / RATE, 0.1, "noise: S at the best is the noise's");
	for (int i = 0; i < FKF_NP; i++)
		check_abs(r.corr[i * FKF_NP + i], 1, 1e-12, "noise: corr(%s, %s) = 1", names[i],
			  names[i]);
	printf("# correlations: k1-k2 %.3f, c1-c2 %.3f, k1-c1 %.3f, k3-c3 %.3f\n", r.corr[1],
	       r.corr[3 * FKF_NP + 4], r.corr[3], r.corr[2 * FKF_NP + 5]);
}

/* ---- stopping ---- */

static void stopping(void)
{
	static double rec[NS];
	const double truth[FKF_NP] = { 5e6, 3e6, 12e6, 2500, 4000, 4e4 };
	fk_truck t;
	fkf_problem pb;
	fkf_result r;
	double start[FKF_NP], best[FKF_NP], last = INFINITY, q;
	const char *why = NULL;
	fkf_fit *f;
	int rose = 0, steps = 0;

	fk_truck_defaults(&t);
	record(&t, 0, truth, rec);
	pb = (fkf_problem){ rec, NS, RATE, TIP, t, 0 };
	middle(start);
	f = fkf_begin(&pb, start, LO, HI, 2, 3, &why);
	if (!check(f != NULL, "stop: begun")) {
		printf("# %s\n", why);
		return;
	}
	check(fkf_start_no(f) == -1 && isnan(fkf_best_S(f)), "stop: nothing before the first step");
	while (steps < 4 && fkf_step(f)) {
		steps++;
		rose |= fkf_best_S(f) > last;
		last = fkf_best_S(f);
	}
	check(steps == 4 && !fkf_done(f), "stop: four steps taken, more to do");
	check(!rose, "stop: the best S never rose");
	fkf_best(f, best);
	fkf_stop(f);
	check(fkf_done(f) && fkf_step(f) == 0, "stop: no step after fkf_stop");
	if (fkf_end(f, &r, &why) != 0) {
		check(0, "stop: fkf_end refused: %s", why);
		fkf_free(f);
		return;
	}
	fkf_free(f);
	check(r.stopped && r.starts == 1, "stop: stopped in the first start (%d)", r.starts);
	check(r.S == last && r.S < r.S_start, "stop: S kept is the least seen (%.6g, start %.6g)",
	      r.S, r.S_start);
	check(!memcmp(best, r.p, sizeof best), "stop: the parameters kept are the best's");
	check_rel(S_here(&pb, r.p, &q), r.S, 1e-9, "stop: the parameters kept give the S kept");
	check_rel(r.q, q, 1e-9, "stop: and the q kept");
}

/* ---- multi-start ---- */

static void multistart(void)
{
	static double rec[NS];
	const double truth[FKF_NP] = { 1.2e6, 7e6, 3e6, 900, 6000, 9e3 };
	/* A poor start: the far corners of the tyres, the cylinder's opposite. */
	const double poor[FKF_NP] = { 9e6, 0.6e6, 18e6, 9e3, 600, 1.5e5 };
	fk_truck t;
	fkf_problem pb;
	fkf_result one, many, again;

	fk_truck_defaults(&t);
	record(&t, 0, truth, rec);
	pb = (fkf_problem){ rec, NS, RATE, TIP, t, 0 };
	if (fit(&pb, poor, 0, 1, &one) || fit(&pb, poor, 1, 1, &many) ||
	    fit(&pb, poor, 1, 1, &again))
		return;
	printf("# multi-start: one start S %.4g (%d iterations); 1 more: S %.4g (best start %d, "
	       "%d iterations)\n",
	       one.S, one.iterations, many.S, many.best_start, many.iterations);
	check(many.starts == 2 && one.starts == 1, "multi-start: 1 and 2 starts run");
	check(many.S <= one.S, "multi-start: the best is no worse than the first start's");
	check(many.S_start == one.S_start, "multi-start: the same given start");
	/* measured: the poor start alone stops at S 0.27; seed 1's first
	 * further start finds the truck */
	check(many.S < 1e-6 * one.S, "multi-start: a further start finds the truck (S %.3g)",
	      many.S);
	check_rel(many.p[FKF_K3], truth[FKF_K3], 0.01, "multi-start: k3");
	check_rel(many.p[FKF_C3], truth[FKF_C3], 0.01, "multi-start: c3");
	check(!memcmp(many.p, again.p, sizeof many.p) && many.S == again.S &&
		  many.iterations == again.iterations,
	      "multi-start: the same seed gives the same fit");
}

/* ---- sensitivity ---- */

static void sensitivity(void)
{
	static double rec[NS];
	const double truth[FKF_NP] = { 5e6, 3e6, 12e6, 2500, 4000, 4e4 };
	fk_truck t;
	fkf_problem pb;
	double S0, S[2 * FKF_NP], pp[FKF_NP], ktyres = 0, ctyres = 0;
	const char *why = NULL;

	fk_truck_defaults(&t);
	record(&t, 0, truth, rec);
	pb = (fkf_problem){ rec, NS, RATE, TIP, t, 0 };
	if (!check(fkf_sensitivity(&pb, truth, &S0, S, &why) == 0, "sensitivity: computed"))
		return;
	check(S0 < 1e-12, "sensitivity: S at the truth is nil (%.3g)", S0);
	for (int j = 0; j < FKF_NP; j++) {
		printf("# sensitivity %s: -20 %% %.4g, +20 %% %.4g\n", names[j], S[2 * j],
		       S[2 * j + 1]);
		check(S[2 * j] > S0 && S[2 * j + 1] > S0, "sensitivity: %s +-20 %% raises S",
		      names[j]);
		if (j == FKF_K1 || j == FKF_K2)
			ktyres = fmax(ktyres, fmax(S[2 * j], S[2 * j + 1]));
		if (j == FKF_C1 || j == FKF_C2)
			ctyres = fmax(ctyres, fmax(S[2 * j], S[2 * j + 1]));
	}
	check(fmin(S[2 * FKF_K3], S[2 * FKF_K3 + 1]) > ktyres,
	      "sensitivity: k3 moves S more than either tyre's k (%.4g > %.4g)",
	      fmin(S[2 * FKF_K3], S[2 * FKF_K3 + 1]), ktyres);
	check(fmin(S[2 * FKF_C3], S[2 * FKF_C3 + 1]) > ctyres,
	      "sensitivity: c3 moves S more than either tyre's c (%.4g > %.4g)",
	      fmin(S[2 * FKF_C3], S[2 * FKF_C3 + 1]), ctyres);
	memcpy(pp, truth, sizeof pp);
	pp[FKF_C3] *= 1.2;
	check_rel(S[2 * FKF_C3 + 1], S_here(&pb, pp, NULL), 1e-9,
		  "sensitivity: S at c3 + 20 %% as defined");
}

/* ---- refusals ---- */

static void refusals(void)
{
	static double rec[NS];
	const double truth[FKF_NP] = { 5e6, 3e6, 12e6, 2500, 4000, 4e4 };
	fk_truck t;
	fkf_problem pb;
	double start[FKF_NP], lo[FKF_NP], S0, S[2 * FKF_NP];
	const char *why;
	fkf_fit *f;

	fk_truck_defaults(&t);
	record(&t, 0, truth, rec);
	middle(start);
	pb = (fkf_problem){ NULL, NS, RATE, TIP, t, 0 };
	why = NULL;
	f = fkf_begin(&pb, start, LO, HI, 0, 1, &why);
	check(!f && why, "refused: no record (%s)", why ? why : "");
	check(fkf_sensitivity(&pb, truth, &S0, S, &why) == -1, "refused: sensitivity, no record");
	pb.record = rec;
	pb.n = 5;
	why = NULL;
	f = fkf_begin(&pb, start, LO, HI, 0, 1, &why);
	check(!f && why, "refused: a record of 5 samples (%s)", why ? why : "");
	pb.n = NS;
	{
		static double bad[NS];

		pb.record = bad; /* all zero */
		why = NULL;
		f = fkf_begin(&pb, start, LO, HI, 0, 1, &why);
		check(!f && why, "refused: a record of zeros (%s)", why ? why : "");
		memcpy(bad, rec, sizeof bad);
		bad[100] = NAN;
		why = NULL;
		f = fkf_begin(&pb, start, LO, HI, 0, 1, &why);
		check(!f && why, "refused: a record with a NaN (%s)", why ? why : "");
		pb.record = rec;
		pb.tip_speed = 0;
		why = NULL;
		f = fkf_begin(&pb, start, LO, HI, 0, 1, &why);
		check(!f && why, "refused: a knock of no speed (%s)", why ? why : "");
		pb.tip_speed = TIP;
	}
	start[FKF_K3] = 1.01 * HI[FKF_K3];
	why = NULL;
	f = fkf_begin(&pb, start, LO, HI, 0, 1, &why);
	check(!f && why, "refused: k3 started above its bound (%s)", why ? why : "");
	middle(start);
	start[FKF_C1] = 0.99 * LO[FKF_C1];
	why = NULL;
	f = fkf_begin(&pb, start, LO, HI, 0, 1, &why);
	check(!f && why, "refused: c1 started below its bound (%s)", why ? why : "");
	middle(start);
	memcpy(lo, LO, sizeof lo);
	lo[FKF_K2] = HI[FKF_K2];
	why = NULL;
	f = fkf_begin(&pb, start, lo, HI, 0, 1, &why);
	check(!f && why, "refused: k2's bounds with lo = hi (%s)", why ? why : "");
	lo[FKF_K2] = 2 * HI[FKF_K2];
	why = NULL;
	f = fkf_begin(&pb, start, lo, HI, 0, 1, &why);
	check(!f && why, "refused: k2's bounds with lo > hi (%s)", why ? why : "");
	why = NULL;
	f = fkf_begin(&pb, start, LO, HI, -1, 1, &why);
	check(!f && why, "refused: -1 further starts (%s)", why ? why : "");
	/* at the bounds themselves it is taken, and the fit moves off them
	 * (sin's slope is zero on a bound: the start is moved in) */
	f = fkf_begin(&pb, LO, LO, HI, 0, 1, &why);
	if (check(f != NULL, "taken: a start on the lower bounds")) {
		double p[FKF_NP];
		int moved = 1;

		for (int i = 0; i < 4 && fkf_step(f); i++)
			;
		fkf_best(f, p);
		for (int j = 0; j < FKF_NP; j++)
			moved &= p[j] > 1.01 * LO[j] && p[j] < HI[j];
		check(moved && fkf_best_S(f) < fkf_S_start(f),
		      "from the lower bounds every value moves in, and S falls (%.4g -> %.4g)",
		      fkf_S_start(f), fkf_best_S(f));
	}
	fkf_free(f);
	f = fkf_begin(&pb, HI, LO, HI, FKF_STARTS_MAX, 1, &why);
	check(f != NULL, "taken: a start on the upper bounds, the most further starts");
	fkf_free(f);
}

int main(void)
{
	/* Away from the reference's defaults and the hidden seed truck. */
	const double truth_a[FKF_NP] = { 5e6, 3e6, 12e6, 2500, 4000, 4e4 };

	exact("rigid, truck a", 0, 6, truth_a);
	exact("elastic N = 6, truck a", 1, 6, truth_a);
	noisy();
	stopping();
	multistart();
	sensitivity();
	refusals();
	return check_done();
}
