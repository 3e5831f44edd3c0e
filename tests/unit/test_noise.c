/*
 * tests/unit/test_noise.c - the benches' generator is GSL's taus2, number for
 * number: from the same seeds (0, the smallest, the largest, and many drawn
 * at random) it gives the same 32-bit words, the same uniforms inline and
 * through GSL, and the same Gaussian draws, so that sessions recorded while
 * benchtop drew from GSL's own taus2 replay to the bit.
 */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <stdint.h>

#include "../engine/noise.h"
#include "check.h"

/* 4000 draws of each kind, in turn, from ours and GSL's, both seeded with seed. */
static int same_stream(unsigned long seed)
{
	gsl_rng *a = gsl_rng_alloc(noise_taus2), *b = gsl_rng_alloc(gsl_rng_taus2);
	int ok = 1;

	gsl_rng_set(a, seed);
	gsl_rng_set(b, seed);
	for (int i = 0; i < 4000 && ok; i++) {
		unsigned long wa = gsl_rng_get(a), wb = gsl_rng_get(b);
		double ua = noise_u01(a), ub = gsl_rng_uniform(b);
		double va = noise_uniform(a, 0.15), vb = 0.15 * (2.0 * gsl_rng_uniform(b) - 1.0);
		double xa = gsl_rng_uniform(a), xb = gsl_rng_uniform(b);
		double ga = noise_gauss(a, 2.5), gb = gsl_ran_gaussian_ziggurat(b, 2.5);

		ok = wa == wb && ua == ub && va == vb && xa == xb && ga == gb;
	}
	gsl_rng_free(a);
	gsl_rng_free(b);
	return ok;
}

int main(void)
{
	static const unsigned long seeds[] = { 0, 1, 2, 3, 7, 42, 0x7fffffffUL, 0xffffffffUL };
	gsl_rng *pick = gsl_rng_alloc(gsl_rng_mt19937);
	int all = 1;

	for (size_t i = 0; i < sizeof seeds / sizeof seeds[0]; i++)
		check(same_stream(seeds[i]),
		      "seed %lu: the same words, uniforms and Gaussians as "
		      "GSL's taus2",
		      seeds[i]);
	for (int i = 0; i < 200; i++)
		all &= same_stream(gsl_rng_get(pick));
	check(all, "200 seeds drawn at random: the same numbers as GSL's taus2");
	gsl_rng_free(pick);
	return check_done();
}
