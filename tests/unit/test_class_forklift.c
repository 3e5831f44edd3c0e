/*
 * tests/unit/test_class_forklift.c - the forklift bench on a class's rig
 * (labs/forklift_class.c): with the six factors at the spreads' corners
 * and in the middle, the knock's record is the record of the reference
 * truck's values times the factors, typed in with `truck` on a bench
 * outside any class (the same seed, ideal 1 and the real truck of ideal
 * 0): another path to the same truck, not the rig's own code. The labels
 * (params) stay the start values, and a corner's record is not the
 * reference truck's.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/forklift.h"
#include "../../labs/forklift_bench.h"
#include "bench_check.h"

static const double rigs[][FORKLIFT_NVARY] = {
	{ 1, 1, 1, 1, 1, 1 },
	{ 0.8, 0.8, 0.8, 0.75, 0.75, 0.75 },
	{ 1.2, 1.2, 1.2, 1.25, 1.25, 1.25 },
	{ 0.8, 1.2, 0.8, 1.25, 0.75, 1.25 },
};
#define NRIGS (sizeof rigs / sizeof rigs[0])

static double worst_apart(const lab_model *a, const lab_model *b)
{
	double w = 0;

	if (a->nrec != b->nrec || a->nrec == 0)
		return INFINITY;
	for (size_t k = 0; k < a->nrec; k++)
		w = fmax(w, fabs(a->rec[k] - b->rec[k]));
	return w;
}

static void test_rig(const double *fa, int ideal)
{
	eng_rig rig = { 0 };
	char *cause = NULL, script[300];
	eng_bench *a, *b, *ref;
	const double *h = forklift_truck_default;

	for (size_t j = 0; j < FORKLIFT_NVARY; j++)
		rig.factor[j] = fa[j];
	a = bench_new_rig(&lab_forklift, 9, &rig, &cause);
	b = new_bench(&lab_forklift, 9);
	ref = new_bench(&lab_forklift, 9);
	if (!a) {
		printf("FAIL: bench_new_rig: %s\n", cause);
		exit(1);
	}
	snprintf(script, sizeof script, "set ideal %d; bump 0.8\n", ideal);
	check(run(a, script, &cause) == 0 && run(ref, script, &cause) == 0,
	      "rig k x %.2f c x %.2f, ideal %d: the knock (%s)", fa[0], fa[3], ideal,
	      cause ? cause : "ok");
	free(cause);
	cause = NULL;
	snprintf(script, sizeof script, "set ideal %d; truck %.17g %.17g %.17g %.17g %.17g %.17g; bump 0.8\n",
		 ideal, h[0] * fa[0], h[1] * fa[1], h[2] * fa[2], h[3] * fa[3], h[4] * fa[4],
		 h[5] * fa[5]);
	check(run(b, script, &cause) == 0, "the same truck typed in (%s)", cause ? cause : "ok");
	free(cause);
	double w = worst_apart(a->model, b->model), peak = a->model->peak;
	check(w <= 1e-9 * peak,
	      "rig k1 x %.2f k2 x %.2f k3 x %.2f c x %.2f/%.2f/%.2f, ideal %d: the record is the "
	      "typed truck's (worst %.3g MPa apart, peak %.3g)",
	      fa[0], fa[1], fa[2], fa[3], fa[4], fa[5], ideal, w, peak);
	if (fa[0] != 1)
		check(worst_apart(a->model, ref->model) > 0.01 * peak,
		      "rig k1 x %.2f, ideal %d: the record is not the reference truck's (%.3g MPa "
		      "apart)",
		      fa[0], ideal, worst_apart(a->model, ref->model));
	check(a->params[FORKLIFT_K3] == forklift_params[FORKLIFT_K3].def &&
		      lab_forklift.get(a->model, FORKLIFT_K3) == forklift_params[FORKLIFT_K3].def,
	      "rig k3 x %.2f: params and get show the start value", fa[2]);
	bench_free(a);
	bench_free(b);
	bench_free(ref);
}

int main(void)
{
	for (size_t k = 0; k < NRIGS; k++) {
		test_rig(rigs[k], 1);
		if (k % 2)
			test_rig(rigs[k], 0); /* the real truck at two corners: it costs more */
	}
	return check_done();
}
