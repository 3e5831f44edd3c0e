/*
 * engine/noise.h - seeded randomness for the imperfections of a bench.
 *
 * Each model owns its generators, so a session replays exactly from its seed.
 * A stream number gives each source of randomness (release jitter, pen line
 * width, meter scatter) a generator of its own, so that adding a new source
 * to a bench does not shift the numbers every other source draws.
 */
#ifndef ENG_NOISE_H
#define ENG_NOISE_H

#include <gsl/gsl_rng.h>

gsl_rng *noise_new(unsigned long seed, unsigned stream);
void noise_free(gsl_rng *r);
/* Uniform on [-half, half]. */
double noise_uniform(gsl_rng *r, double half);
double noise_gauss(gsl_rng *r, double sd);

#endif
