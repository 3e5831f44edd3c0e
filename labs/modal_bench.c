/*
 * labs/modal_bench.c - the pieces every file of the modal bench uses
 * (labs/modal_bench.h): lines for the front end, the parameters each
 * reading keeps, numbers from words, and the instruments - the shakers'
 * stroke limit, the accelerometers' high-pass, noise and the ADC - with the
 * acquisition buffer every test samples into. They sit below the bench's
 * other files, so none of those reaches into another.
 */
#include "modal_bench.h"

#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/noise.h"

/* A line for the front end (lab_ops.notices). */
void modal_tell(lab_model *m, const char *fmt, ...)
{
	va_list ap;
	char *s;

	va_start(ap, fmt);
	s = xvasprintf(fmt, ap);
	va_end(ap);
	sb_printf(&m->said, "%s\n", s);
	free(s);
}

void modal_put_params(const lab_model *m, lab_reading *r)
{
	for (size_t i = 0; i < MODAL_NPARAMS; i++) {
		const lab_param *p = &modal_params[i];

		if (p->kind == LAB_CHOICE)
			reading_text(r, p->name, p->choices[(int)m->p[i]]);
		else
			reading_num(r, p->name, m->p[i]);
	}
}

int modal_number(const char *what, const char *word, double *v, char **cause)
{
	char *end;

	*v = strtod(word, &end);
	if (end == word || *end || !isfinite(*v)) {
		*cause = xasprintf("%s takes a number, not '%.40s'", what, word);
		return -1;
	}
	return 0;
}

int modal_ndof(const lab_model *m)
{
	return modal_model_structure(m->mm)->n;
}

int modal_mode_arg(const lab_model *m, const char *what, const char *word, int *r, char **cause)
{
	double v;
	int n = modal_ndof(m);

	if (modal_number(what, word, &v, cause))
		return -1;
	if (v != floor(v) || v < 1 || v > n) {
		*cause =
		    xasprintf("%s: the %s structure has modes 1 to %d, not %.40s", what,
			      modal_params[MODAL_CASE].choices[(int)m->p[MODAL_CASE]], n, word);
		return -1;
	}
	*r = (int)v - 1;
	return 0;
}

long modal_every(const lab_model *m)
{
	return lround(LAB_TICKS_PER_S / m->p[MODAL_FS]);
}

/* The stroke limit as a second-order high-pass at MODAL_SHAKER_HZ (a
 * Butterworth's shape: flat above, f^2 below). */
void modal_shaker_gain(const lab_model *m, double hz, double *gain, double *lead)
{
	double u = hz / MODAL_SHAKER_HZ, re, im;

	if (m->p[MODAL_IDEAL] != 0 || hz <= 0) {
		*gain = m->p[MODAL_IDEAL] != 0 ? 1 : 0;
		*lead = 0;
		return;
	}
	/* H(ju) = -u^2 / (1 - u^2 + j sqrt2 u) */
	re = 1 - u * u;
	im = M_SQRT2 * u;
	*gain = u * u / hypot(re, im);
	*lead = M_PI - atan2(im, re);
}

/* The same high-pass on a sampled drive, by the bilinear transform with
 * the corner prewarped. */
void modal_shaker_filter(const lab_model *m, double *f, size_t n, double rate)
{
	double k, q = M_SQRT2, b0, a1, a2, x1 = 0, x2 = 0, y1 = 0, y2 = 0, d;

	if (m->p[MODAL_IDEAL] != 0)
		return;
	k = tan(M_PI * MODAL_SHAKER_HZ / rate);
	d = 1 + q * k + k * k;
	b0 = 1 / d;
	a1 = 2 * (k * k - 1) / d;
	a2 = (1 - q * k + k * k) / d;
	for (size_t i = 0; i < n; i++) {
		double x = f[i], y = b0 * (x - 2 * x1 + x2) - a1 * y1 - a2 * y2;

		x2 = x1;
		x1 = x;
		y2 = y1;
		y1 = y;
		f[i] = y;
	}
}

void modal_acq_free(modal_acq *a)
{
	for (int c = 0; c < MODAL_NSHAKERS; c++) {
		free(a->f[c]);
		free(a->a[c]);
	}
	memset(a, 0, sizeof *a);
}

void modal_acq_move(modal_acq *to, modal_acq *from)
{
	modal_acq_free(to);
	*to = *from;
	memset(from, 0, sizeof *from);
}

void modal_acq_start(lab_model *m, modal_acq *a, size_t n)
{
	modal_acq_free(a);
	a->on = 1;
	a->t0 = m->sig.tick + 1;
	a->every = modal_every(m);
	/* the filter's delay as it will be when the samples are taken (the
	 * tick function designs it for this fs) */
	a->lag = m->p[MODAL_IDEAL] != 0 ? 0 : AA_DELAY * a->every;
	a->nch = modal_ndof(m);
	a->cap = n > 16 ? n : 16;
	for (int c = 0; c < MODAL_NSHAKERS; c++) {
		a->f[c] = xcalloc(a->cap, sizeof(double));
		a->a[c] = xcalloc(a->cap, sizeof(double));
	}
}

static void acq_grow(modal_acq *a)
{
	a->cap *= 2;
	for (int c = 0; c < MODAL_NSHAKERS; c++) {
		a->f[c] = xrealloc(a->f[c], a->cap * sizeof(double));
		a->a[c] = xrealloc(a->a[c], a->cap * sizeof(double));
	}
}

static double adc(double v, double lsb)
{
	return lsb * nearbyint(v / lsb);
}

void modal_sensors_tick(lab_model *m, const modal_signals *s)
{
	modal_sensors *z = &m->sens;
	modal_acq *a = &m->acq;
	int ideal = m->p[MODAL_IDEAL] != 0, noisy = !ideal && m->p[MODAL_NOISE] != 0;
	int piezo = !ideal && (int)m->p[MODAL_SENSOR] == MODAL_PIEZO;
	double rc = 1 / (2 * M_PI * MODAL_PIEZO_HZ), alpha = rc / (rc + LAB_DT);
	double acc[MODAL_NSHAKERS] = { 0 }, in[2 * MODAL_NSHAKERS];
	long tr;

	/* the piezo's high-pass runs all the time, as the real one does, so
	 * that it has settled when a test starts */
	for (int c = 0; c < s->n; c++) {
		if (piezo && z->hp_live)
			z->hp_y[c] = alpha * (z->hp_y[c] + s->a[c] - z->hp_u[c]);
		else
			z->hp_y[c] = piezo ? 0 : s->a[c];
		z->hp_u[c] = s->a[c];
		acc[c] = piezo ? z->hp_y[c] : s->a[c];
	}
	z->hp_live = piezo;
	/* the analyser's anti-alias filter, on every tick (settled when a test
	 * starts, as the piezo's high-pass is), read with ideal 0 */
	if (aa_setup(&z->aa, modal_every(m)) == 0) {
		for (int c = 0; c < s->n; c++) {
			in[c] = s->f[c];
			in[s->n + c] = acc[c];
		}
		aa_push(&z->aa, in, 2 * s->n);
	}
	tr = s->tick - a->lag;
	if (!a->on || tr < a->t0 || (tr - a->t0) % a->every)
		return;
	if (a->n == a->cap)
		acq_grow(a);
	for (int c = 0; c < a->nch; c++) {
		double f = s->f[c], ac = acc[c];

		if (a->lag > 0) {
			f = aa_out(&z->aa, c);
			ac = aa_out(&z->aa, s->n + c);
		}
		if (fabs(s->x[c]) > a->peak_stroke && (m->hand_amp[c] != 0 || s->f[c] != 0))
			a->peak_stroke = fabs(s->x[c]);
		if (noisy) {
			f += noise_gauss(z->rng_noise, MODAL_NOISE_F);
			ac += noise_gauss(z->rng_noise, MODAL_NOISE_A);
		}
		if (!ideal) {
			f = adc(f, MODAL_LSB_F);
			ac = adc(ac, MODAL_LSB_A);
		}
		a->f[c][a->n] = f;
		a->a[c][a->n] = ac;
	}
	a->n++;
}

int modal_shakers_off(lab_model *m, char **cause)
{
	memset(m->hand_hz, 0, sizeof m->hand_hz);
	memset(m->hand_amp, 0, sizeof m->hand_amp);
	return modal_model_shakers_off(m->mm, cause);
}
