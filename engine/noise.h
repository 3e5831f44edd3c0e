/*
 * engine/noise.h - seeded randomness for the imperfections of a bench.
 *
 * Each model owns its generators, so a session replays exactly from its seed.
 * A stream number gives each source of randomness (release jitter, pen line
 * width, meter scatter) a generator of its own, so that adding a new source
 * to a bench does not shift the numbers every other source draws.
 *
 * The generator is L'Ecuyer's maximally equidistributed combined Tausworthe
 * generator (Math. Comp. 65, 1996, with the 1999 correction), seeded as
 * GSL's gsl_rng_taus2 seeds it, so it gives the numbers taus2 gives, bit for
 * bit (test_noise checks): sessions recorded when benchtop drew from GSL's
 * own taus2 replay the same. It is kept here so that a draw is a few
 * instructions inline, not two calls: the free bench's pen draws every tick.
 * It is a gsl_rng all the same, for GSL's distributions (noise_gauss).
 */
#ifndef ENG_NOISE_H
#define ENG_NOISE_H

#include <gsl/gsl_rng.h>
#include <stdint.h>

/* The generator's type, for gsl_rng_alloc; noise_new uses it. */
extern const gsl_rng_type *const noise_taus2;

gsl_rng *noise_new(unsigned long seed, unsigned stream);
void noise_free(gsl_rng *r);

/* The three components of the state (a generator from noise_new). */
typedef struct noise_state {
	uint32_t s1, s2, s3;
} noise_state;

/* The next 32 bits. */
static inline uint32_t noise_next(noise_state *s)
{
	s->s1 = ((s->s1 & 4294967294u) << 12) ^ (((s->s1 << 13) ^ s->s1) >> 19);
	s->s2 = ((s->s2 & 4294967288u) << 4) ^ (((s->s2 << 2) ^ s->s2) >> 25);
	s->s3 = ((s->s3 & 4294967280u) << 17) ^ (((s->s3 << 3) ^ s->s3) >> 11);
	return s->s1 ^ s->s2 ^ s->s3;
}

/* Uniform on [0, 1), as gsl_rng_uniform gives it: 32 bits over 2^32. */
static inline double noise_u01(gsl_rng *r)
{
	return noise_next(r->state) / 4294967296.0;
}

/* Uniform on [-half, half]. */
static inline double noise_uniform(gsl_rng *r, double half)
{
	return half * (2.0 * noise_u01(r) - 1.0);
}

double noise_gauss(gsl_rng *r, double sd);

#endif
