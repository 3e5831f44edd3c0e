/* engine/noise.c - see noise.h. */
#include "noise.h"

#include <gsl/gsl_randist.h>

#include "util.h"

gsl_rng *noise_new(unsigned long seed, unsigned stream)
{
	gsl_rng *r = gsl_rng_alloc(gsl_rng_taus2);

	if (!r)
		eng_fatal("out of memory (random number generator)");
	/* Mix the stream into the seed with a 64-bit odd constant (splitmix). */
	unsigned long long z = (unsigned long long)seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
	z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
	z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
	z ^= z >> 31;
	gsl_rng_set(r, (unsigned long)(z & 0xffffffffUL) | 1UL);
	return r;
}

void noise_free(gsl_rng *r)
{
	gsl_rng_free(r);
}

double noise_uniform(gsl_rng *r, double half)
{
	return half * (2.0 * gsl_rng_uniform(r) - 1.0);
}

double noise_gauss(gsl_rng *r, double sd)
{
	return gsl_ran_gaussian_ziggurat(r, sd);
}
