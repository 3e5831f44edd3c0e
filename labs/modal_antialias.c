/*
 * labs/modal_antialias.c - the analyser's anti-alias filter: a Kaiser-window
 * linear-phase FIR read at the sample ticks (labs/modal_antialias.h).
 */
#include "modal_antialias.h"

#include <gsl/gsl_sf_bessel.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/util.h"

/* Kaiser's beta for a stopband of a dB (a > 50). */
static double kaiser_beta(double a)
{
	return 0.1102 * (a - 8.7);
}

size_t aa_design(long every, double *tap)
{
	size_t n, d;
	double fc, beta, i0b, sum = 0;

	if (every < 1 || every > 1000)
		return 0;
	d = (size_t)(AA_DELAY * every);
	n = 2 * d + 1;
	/* the cut-off in cycles a tick, halfway across the transition band */
	fc = 0.5 * (AA_PASS + AA_STOP) / (double)every;
	beta = kaiser_beta(AA_ATTEN_DB);
	i0b = gsl_sf_bessel_I0(beta);
	for (size_t k = 0; k < n; k++) {
		double u = ((double)k - (double)d) / (double)d, t = (double)k - (double)d;
		double ideal = t == 0 ? 2 * fc : sin(2 * M_PI * fc * t) / (M_PI * t);

		tap[k] = ideal * gsl_sf_bessel_I0(beta * sqrt(fmax(0, 1 - u * u))) / i0b;
		sum += tap[k];
	}
	for (size_t k = 0; k < n; k++)
		tap[k] /= sum;
	return n;
}

int aa_setup(aa_filter *f, long every)
{
	size_t n;
	double *tap;

	if (f->every == every && f->tap)
		return 0;
	if (every < 1 || every > 1000)
		return -1;
	n = 2 * (size_t)(AA_DELAY * every) + 1;
	tap = xmalloc(n * sizeof *tap);
	aa_design(every, tap);
	free(f->tap);
	free(f->ring);
	f->tap = tap;
	f->ring = xcalloc(n * AA_MAX_CH, sizeof *f->ring);
	f->ntap = n;
	f->every = every;
	f->head = 0;
	return 0;
}

void aa_free(aa_filter *f)
{
	free(f->tap);
	free(f->ring);
	memset(f, 0, sizeof *f);
}

void aa_push(aa_filter *f, const double *x, int nch)
{
	if (!f->tap)
		return;
	for (int c = 0; c < nch && c < AA_MAX_CH; c++)
		f->ring[(size_t)c * f->ntap + f->head] = x[c];
	f->head = (f->head + 1) % f->ntap;
}

double aa_out(const aa_filter *f, int c)
{
	const double *r;
	double y = 0;
	size_t n, h;

	if (!f->tap || c < 0 || c >= AA_MAX_CH)
		return 0;
	r = f->ring + (size_t)c * f->ntap;
	n = f->ntap;
	h = f->head; /* the oldest input; the newest is h - 1 */
	/* tap k weighs the input k ticks old: the ring from the newest back,
	 * in two runs so that the loop has no modulo */
	for (size_t k = 0; k < h; k++)
		y += f->tap[k] * r[h - 1 - k];
	for (size_t k = h; k < n; k++)
		y += f->tap[k] * r[n - 1 - (k - h)];
	return y;
}

long aa_lag(const aa_filter *f)
{
	return f->tap ? AA_DELAY * f->every : 0;
}
