/* engine/noise.c - see noise.h. */
#include "noise.h"

#include <gsl/gsl_randist.h>

#include "util.h"

static unsigned long taus2_get(void *state)
{
	return noise_next(state);
}

static double taus2_get_double(void *state)
{
	return noise_next(state) / 4294967296.0;
}

/* GSL's taus2 seeding: three steps of the LCG x -> 69069 x mod 2^32, each
 * component raised past the least value it may hold (2, 8 and 16), then
 * six draws thrown away. Seed 0 is taken as 1. */
static void taus2_set(void *state, unsigned long seed)
{
	noise_state *s = state;
	uint32_t x = seed ? (uint32_t)seed : 1;

	s->s1 = 69069u * x;
	if (s->s1 < 2)
		s->s1 += 2;
	s->s2 = 69069u * s->s1;
	if (s->s2 < 8)
		s->s2 += 8;
	s->s3 = 69069u * s->s2;
	if (s->s3 < 16)
		s->s3 += 16;
	for (int i = 0; i < 6; i++)
		noise_next(s);
}

static const gsl_rng_type taus2_type = {
	"benchtop-taus2", 0xffffffffUL, 0, sizeof(noise_state), taus2_set, taus2_get,
	taus2_get_double,
};
const gsl_rng_type *const noise_taus2 = &taus2_type;

gsl_rng *noise_new(unsigned long seed, unsigned stream)
{
	gsl_rng *r = gsl_rng_alloc(noise_taus2);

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

double noise_gauss(gsl_rng *r, double sd)
{
	return gsl_ran_gaussian_ziggurat(r, sd);
}
