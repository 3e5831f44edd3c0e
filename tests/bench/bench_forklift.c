/*
 * tests/bench/bench_forklift.c - what the forklift bench's computations
 * cost: one simulation of the knock (labs/forklift_model.h, fk_simulate:
 * the elastic mast of N elements and the rigid one, 5 s at 500 Hz) and
 * how many times faster than real time that is, the real truck's record
 * (labs/forklift_truck.h), and a whole fit (labs/forklift_fit.h) of the
 * elastic model at N = 30 to the real truck's record with four further
 * starts from the middle of the bounds, with where its calls go: starts,
 * iterations, simulations. Medians of several runs.
 *
 *   bench_forklift [FIT_RUNS]   (0: no fit; default 1)
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "../../labs/forklift.h"
#include "../../labs/forklift_fit.h"
#include "../../labs/forklift_truck.h"
#include "bench_clock.h"

#define T_S   5.0
#define RATE  500.0
#define NSAMP 2501

static double median(double *v, int n)
{
	qsort(v, (size_t)n, sizeof *v, cmp);
	return v[n / 2];
}

static void bench_truck(fk_truck *t)
{
	fk_truck_defaults(t);
	/* the bench's starts: the middle of the bounds */
	t->k1 = forklift_params[FORKLIFT_K1].def;
	t->k2 = forklift_params[FORKLIFT_K2].def;
	t->k3 = forklift_params[FORKLIFT_K3].def;
	t->c1 = forklift_params[FORKLIFT_C1].def;
	t->c2 = forklift_params[FORKLIFT_C2].def;
	t->c3 = forklift_params[FORKLIFT_C3].def;
}

static double sim_ms(int elastic, int N, double T)
{
	static double sig[NSAMP];
	double v[15];
	fk_truck t;

	bench_truck(&t);
	t.N = N;
	for (int r = 0; r < 15; r++) {
		double t0 = now();

		if (fk_simulate(&t, elastic, 0.8, T, RATE, sig, NSAMP) < 0) {
			fprintf(stderr, "bench_forklift: the simulation failed\n");
			exit(1);
		}
		v[r] = 1e3 * (now() - t0);
	}
	return median(v, 15);
}

int main(int argc, char **argv)
{
	int runs = argc > 1 ? atoi(argv[1]) : 1;
	static double rec[NSAMP];
	const double *h = forklift_truck_default;
	fkt_hidden hid = { h[0], h[1], h[2], h[3], h[4], h[5] };
	fk_truck t;
	double v[15];

	printf("  one knock, 5 s at 500 Hz (median of 15): rigid %.3f ms\n", sim_ms(0, 30, T_S));
	for (int N = 10; N <= 40; N += 10) {
		double ms = sim_ms(1, N, T_S);

		printf("  elastic N = %d: %.1f ms, %.0f x real time;  0.25 s of it: %.1f ms\n", N,
		       ms, T_S / (1e-3 * ms), sim_ms(1, N, 0.25));
	}
	bench_truck(&t);
	for (int r = 0; r < 15; r++) {
		double t0 = now();

		if (fkt_record(&t, &hid, 1, 0.8, T_S, RATE, 7, 0, 1, rec, NSAMP, NULL) < 0) {
			fprintf(stderr, "bench_forklift: the record failed\n");
			return 1;
		}
		v[r] = 1e3 * (now() - t0);
	}
	printf("  the real truck's record (ideal 0): %.1f ms\n", median(v, 15));

	for (int r = 0; r < runs && r < 15; r++) {
		fkf_problem pb = { rec, NSAMP, RATE, 0.8, t, 1 };
		double start[FKF_NP], lo[FKF_NP], hi[FKF_NP], t0;
		fkf_result res;
		fkf_fit *f;
		int slices = 0;

		pb.truck.N = 30;
		for (int j = 0; j < FKF_NP; j++) {
			start[j] = forklift_params[FORKLIFT_K1 + j].def;
			lo[j] = forklift_params[FORKLIFT_K1 + j].min;
			hi[j] = forklift_params[FORKLIFT_K1 + j].max;
		}
		t0 = now();
		f = fkf_begin(&pb, start, lo, hi, 4, 8, NULL);
		if (!f)
			return 1;
		while (fkf_step(f))
			slices++;
		fkf_end(f, &res, NULL);
		v[r] = now() - t0;
		printf("  a whole fit, elastic N = 30, 4 further starts: %.1f s (%d slices, %d "
		       "iterations, S %.4g -> %.4g, k3 %.5g, c3 %.5g)\n",
		       v[r], slices, res.iterations, res.S_start, res.S, res.p[FKF_K3],
		       res.p[FKF_C3]);
		fkf_free(f);
	}
	if (runs > 1)
		printf("  the whole fit's median: %.1f s\n", median(v, runs < 15 ? runs : 15));
	return 0;
}
