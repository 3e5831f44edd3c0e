/*
 * tests/unit/test_modal_antialias.c - the modal bench's anti-alias filter
 * (labs/modal.md, "Beyond the textbook"), against its specification.
 *
 * 1. The design, at every sampling rate the bench takes (fs = 1000/k Hz,
 *    k = 1 to 20): the taps' frequency response worked out here from the
 *    taps (a symmetric FIR of 2D + 1 taps is e^(-j w D) times the real
 *    A(w) = sum_k h_k cos(w (k - D))), flat to 1e-5 up to 0.4 fs and 100 dB
 *    down from fs/2 to the clock's 500 Hz.
 * 2. The instrument on the bench (white-box: the acquisition and the tick
 *    function of labs/modal_bench.c fed known signals, as a calibrator
 *    feeds a real front end), with ideal 0, no noise, DC accelerometers:
 *    a sine in the band comes out as itself at the time each sample is
 *    stamped with, on the force and the acceleration channels alike (so a
 *    record starts where its test does, and H1, a ratio of channels, does
 *    not see the delay); a sine above fs/2 comes out 100 dB down, where
 *    with ideal 1 (no filter, each channel's value at the sample's tick)
 *    it folds in whole, at fs - f.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/modal_bench.h"
#include "check.h"

/* The design's response over [f0, f1] Hz (clock 1000 Hz): the largest
 * |A(f) - want| on a grid of 4000 points. */
static double worst_on(const double *h, size_t n, double f0, double f1, double want)
{
	size_t d = (n - 1) / 2;
	double worst = 0;

	for (int g = 0; g <= 4000; g++) {
		double f = f0 + (f1 - f0) * g / 4000.0, w = 2 * M_PI * f / 1000, a = 0;

		for (size_t k = 0; k < n; k++)
			a += h[k] * cos(w * ((double)k - (double)d));
		worst = fmax(worst, fabs(a - want));
	}
	return worst;
}

static void design(void)
{
	double pass_worst = 0, stop_worst = 0, asym = 0;
	size_t bad_n = 0;

	for (long k = 1; k <= 20; k++) {
		double fs = 1000.0 / (double)k;
		size_t n = 2 * AA_DELAY * (size_t)k + 1, got;
		double *h = malloc(n * sizeof *h), p, s;

		got = aa_design(k, h);
		bad_n += got != n;
		for (size_t j = 0; j < n; j++)
			asym = fmax(asym, fabs(h[j] - h[n - 1 - j]));
		p = worst_on(h, n, 0, AA_PASS * fs, 1);
		s = worst_on(h, n, AA_STOP * fs, 500, 0);
		if (p > pass_worst || s > stop_worst)
			printf("# fs %g Hz: passband within %.3g, stopband %.1f dB\n", fs, p,
			       20 * log10(s));
		pass_worst = fmax(pass_worst, p);
		stop_worst = fmax(stop_worst, s);
		free(h);
	}
	check(bad_n == 0, "the design has 2 x %d x k + 1 taps at every fs = 1000/k Hz", AA_DELAY);
	check(asym < 1e-18,
	      "its taps are symmetric, so its phase is linear: a delay of %d samples "
	      "(%.2g)",
	      AA_DELAY, asym);
	check(pass_worst < 1e-5, "flat to within 1e-5 from 0 to 0.4 fs at every fs (%.3g)",
	      pass_worst);
	check(stop_worst < 1e-5, "100 dB down from fs/2 to 500 Hz at every fs (%.1f dB)",
	      20 * log10(stop_worst));
	check(aa_design(0, NULL) == 0 && aa_design(1001, NULL) == 0,
	      "no design for a sample every 0 or 1001 ticks");
}

/* Bench parameters: the defaults, with ideal as given, no noise, DC
 * accelerometers, fs. */
static lab_model *bench(int ideal, double fs)
{
	double p[MODAL_NPARAMS];

	for (size_t i = 0; i < MODAL_NPARAMS; i++)
		p[i] = modal_params[i].def;
	p[MODAL_IDEAL] = ideal;
	p[MODAL_NOISE] = 0;
	p[MODAL_SENSOR] = MODAL_DC;
	p[MODAL_FS] = fs;
	return lab_modal.create(p, 1);
}

/* Feeds the instruments of m a sine of amplitude amp at hz on every force
 * and acceleration channel (force phase 0, acceleration a quarter period
 * on) from 3 s before the acquisition to ns samples into it; the largest
 * error of the samples against want_hz, want_amp at the time each sample
 * is stamped with (t0 + k every), over both channel kinds. */
static double feed(lab_model *m, double hz, double amp, double want_hz, double want_amp, size_t ns,
		   long *lag)
{
	modal_acq *a = &m->acq;
	modal_signals s;
	double worst = 0;
	long t;

	modal_acq_start(m, a, ns);
	*lag = a->lag;
	memset(&s, 0, sizeof s);
	s.n = modal_ndof(m);
	for (t = a->t0 - 3 * LAB_TICKS_PER_S; a->n < ns; t++) {
		double u = (double)t / LAB_TICKS_PER_S;

		s.tick = t;
		for (int c = 0; c < s.n; c++) {
			s.f[c] = amp * sin(2 * M_PI * hz * u);
			s.a[c] = amp * cos(2 * M_PI * hz * u);
		}
		modal_sensors_tick(m, &s);
	}
	for (size_t k = 0; k < a->n; k++) {
		double u = (double)(a->t0 + (long)k * a->every) / LAB_TICKS_PER_S;
		double wf = want_amp * sin(2 * M_PI * want_hz * u),
		       wa = want_amp * cos(2 * M_PI * want_hz * u);

		for (int c = 0; c < a->nch; c++)
			worst = fmax(worst, fmax(fabs(a->f[c][k] - wf), fabs(a->a[c][k] - wa)));
	}
	a->on = 0;
	return worst;
}

static void instrument(double fs)
{
	const double amp = 10; /* N and m/s^2: the converters' step 1e-5 is 120 dB down */
	double in_hz = 0.3 * fs, out_hz = 0.8 * fs, alias = fs - out_hz, e;
	/* the clock's 1000 Hz holds nothing above 500 Hz to fold: at fs 1000
	 * the band alone is looked at */
	int above = out_hz < 0.5 * LAB_TICKS_PER_S;
	lab_model *m0 = bench(0, fs), *m1 = bench(1, fs);
	long lag;

	if (!check(m0 && m1, "fs %g Hz: the bench with ideal 0 and with ideal 1", fs))
		return;
	e = feed(m0, in_hz, amp, in_hz, amp, 400, &lag);
	check(lag == AA_DELAY * (long)(1000 / fs) && e < amp * 2e-5,
	      "fs %g Hz, ideal 0: a %g Hz sine (0.3 fs) of %g is sampled as itself at the time "
	      "each sample stands for, force and acceleration alike, within %.2g; each sample "
	      "taken %ld ticks after it (%d samples)",
	      fs, in_hz, amp, e, lag, AA_DELAY);
	/* above fs/2: 100 dB down (1e-5 of it) and the converter's half step */
	e = above ? feed(m0, out_hz, amp, alias, 0, 400, &lag) : 0;
	if (above)
		check(e < amp * 1e-5 + 0.5e-5,
		      "fs %g Hz, ideal 0: a %g Hz sine (0.8 fs) of %g is filtered out before it "
		      "can fold "
		      "to %g Hz: at most %.2g in the samples",
		      fs, out_hz, amp, alias, e);
	/* ideal 1: each channel's value at the tick, so the same sine is
	 * its alias at fs - f, whole (sin(2 pi (fs - f) t) = -sin(2 pi f t)
	 * at the sample times: the amplitude is -amp on the force, +amp on
	 * the acceleration's cosine; the error is against the force's form) */
	e = feed(m1, in_hz, amp, in_hz, amp, 400, &lag);
	check(lag == 0 && e < 1e-12,
	      "fs %g Hz, ideal 1: no filter: the %g Hz sine's samples are its values at their "
	      "ticks (%.2g)",
	      fs, in_hz, e);
	if (above) {
		modal_acq *a = &m1->acq;
		double big = 0;

		feed(m1, out_hz, amp, alias, 0, 400, &lag);
		/* the fold: at t_k = t0 + k / fs the 0.8 fs sine is
		 * sin(ph0 + 2 pi 0.8 k) = sin(ph0 - 2 pi 0.2 k), ph0 its phase at
		 * t0: a sine at 0.2 fs = fs - f running backwards */
		for (size_t k = 0; k < a->n; k++) {
			double ph0 = 2 * M_PI * out_hz * (double)a->t0 / LAB_TICKS_PER_S;

			big = fmax(big, fabs(a->f[0][k] -
					     amp * sin(ph0 - 2 * M_PI * alias * (double)k / fs)));
		}
		check(a->n == 400 && big < 1e-9,
		      "fs %g Hz, ideal 1: the %g Hz sine folds in whole, as a %g Hz one of the "
		      "same amplitude (within %.2g): what the filter is for",
		      fs, out_hz, alias, big);
	}
	lab_modal.destroy(m0);
	lab_modal.destroy(m1);
}

int main(void)
{
	gsl_set_error_handler_off();
	design();
	/* the bench's slowest rate, its default, the fastest with room above
	 * fs/2 on the clock, and the fastest */
	instrument(50);
	instrument(250);
	instrument(500);
	instrument(1000);
	return check_done();
}
