/*
 * tests/unit/test_imperfections.c - the imperfections that man/benchtop.1
 * and the lab sheets (labs/forced_sheet.c and the others) document, each
 * pinned at the figure they give, so that a change of the figure in the
 * code fails here:
 *
 *  - forced: the voltmeter bends past 110 % of full scale held for 1 s (just
 *    below and just above both); its pointer follows with 0.5 s and the
 *    motor with 0.8 s, first-order lags checked against their closed forms;
 *    the air and the pivot damp the bar with C_air = 1.1875 N m s/rad, read
 *    from the real rig's ring-down;
 *  - free: the burnt line is 0.3 mm wide, with gaps of 0.3 to 1.5 mm about
 *    one in 150 mm of paper (over many traces and seeds), and none of it
 *    with noise 0;
 *  - gear: pressing the hand tachometer on the shaft reads it about
 *    7 rev/min slow on the default rig (not at all with ideal 1), and the
 *    wattmeter's pointer follows with 1 s.
 *
 * Every figure is written here, from the documents; none comes from the
 * code under test.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/forced.h"
#include "../../labs/free.h"
#include "../../labs/gear.h"
#include "bench_check.h"

#define RPM (60 / (2 * M_PI))

static lab_view view;

static const lab_view *look(eng_bench *b)
{
	memset(&view, 0, sizeof view);
	b->lab->view(b->model, &view);
	return &view;
}

static void advance(eng_bench *b, long ticks)
{
	char *cause = NULL;

	if (bench_advance(b, ticks, &cause)) {
		check(0, "bench_advance: %s", cause ? cause : "?");
		free(cause);
	}
}

static void run_or_fail(eng_bench *b, const char *script)
{
	char *err = NULL;

	if (run(b, script, &err)) {
		check(0, "'%s' fails: %s", script, err ? err : "?");
		free(err);
	}
}

/* ---------------------------------------------------------------- forced */

/* The voltmeter's pointer over the next n ticks, one sample a tick: where
 * the movement drives it (below the pin, on a range it stays under). */
static void meter_samples(eng_bench *b, long n, double *out)
{
	for (long k = 0; k < n; k++) {
		advance(b, 1);
		out[k] = look(b)->readouts[FORCED_RO_METER];
	}
}

static double mean_of(const double *x, long n)
{
	double s = 0;

	for (long k = 0; k < n; k++)
		s += x[k];
	return s / (double)n;
}

/* The ideal rig at 1500 rev/min, settled, gain 1 on the 10 V range: the
 * pickup's signal is a sine whose rectified average the pointer follows,
 * rippling under 1 % at twice the disc's 12.5 Hz. The force, so the
 * signal, is linear in mue. */
static const char forced_steady[] = "set ideal 1; set mue %.10g; set gain 1; set range 10; "
				    "set speed 1500; start; wait 40";

static eng_bench *forced_settled(double mue)
{
	eng_bench *b = new_bench(&lab_forced, 1);
	char *s = xasprintf(forced_steady, mue);

	run_or_fail(b, s);
	free(s);
	return b;
}

/* The pointer's mean over whole ripple periods (1 s) with the default mue. */
static double forced_unit_volts(void)
{
	eng_bench *b = forced_settled(2.0e-4);
	double x[1000], v;

	meter_samples(b, 1000, x);
	v = mean_of(x, 1000);
	bench_free(b);
	return v;
}

/* The same from the closed form of the steady state: the rms of 44 mV per
 * mm/s of the pickup's sine, theta_0 dp with theta_0 = (mue dex / I) r^2 /
 * |1 - r^2 + 2 i nu r|, r = W / p, nu = C_air / (2 I p), the disc at 750. */
static double closed_rms_1500(void)
{
	double I = 2.0 * 0.8 * 0.8 / 3 + 4.0 * 0.4 * 0.4, p = sqrt(3000 * 0.7 * 0.7 / I);
	double W = 2 * M_PI * 750 / 60, r = W / p, nu = 1.1875 / (2 * I * p);
	double amp_mm = 1000 * 0.75 * (2.0e-4 * 0.4 / I) * r * r / hypot(1 - r * r, 2 * nu * r);

	return 0.044 * amp_mm * W / M_SQRT2;
}

/* man/benchtop.1: "If it is driven above 110% of full scale, against the
 * pin, for 1 s the pointer bends". Level: held 3 s at 108 % and at 112 % of
 * the 0.3 V range. Time: at twice full scale, 0.9 s and 1.1 s. Before each
 * switch to 0.3 V the pointer is watched for a second on the 10 V range, to
 * show it is where the test means it to be, ripple and all. */
static void test_overload(void)
{
	const double fs = 0.3, unit = forced_unit_volts();
	static const struct {
		double level;
		int bends;
	} levels[] = { { 1.08, 0 }, { 1.12, 1 } };

	check_rel(unit, closed_rms_1500(), 0.005,
		  "forced, ideal, 1500 rev/min, gain 1: the pointer reads the signal's rms");
	for (size_t k = 0; k < 2; k++) {
		double want = levels[k].level * fs, x[1000], lo = INFINITY, hi = 0;
		eng_bench *b = forced_settled(2.0e-4 * want / unit);
		const lab_reading *r;

		meter_samples(b, 1000, x);
		for (int i = 0; i < 1000; i++) {
			lo = fmin(lo, x[i]);
			hi = fmax(hi, x[i]);
		}
		check(levels[k].bends ? lo > 1.10 * fs : hi < 1.10 * fs,
		      "the pointer swings %.4f to %.4f V: %s 110%% of the 0.3 V range", lo, hi,
		      levels[k].bends ? "all above" : "all below");
		run_or_fail(b, "set range 0.3; wait 3; record");
		r = last(b);
		check(r && strcmp(reading_word(r, "meter"), levels[k].bends ? "damaged" : "over") ==
			       0,
		      "%.0f%% of full scale for 3 s: meter=%s (%s)", 100 * levels[k].level,
		      levels[k].bends ? "damaged, the pointer bent"
				      : "over, against the pin but whole",
		      r ? reading_word(r, "meter") : "no reading");
		bench_free(b);
	}
	{
		eng_bench *b = forced_settled(2.0e-4 * 2 * fs / unit);
		const lab_reading *r;

		run_or_fail(b, "set range 0.3; wait 0.9");
		check(!isnan(look(b)->readouts[FORCED_RO_METER]),
		      "twice full scale for 0.9 s: the pointer is still whole");
		run_or_fail(b, "wait 0.2; record");
		r = last(b);
		check(isnan(look(b)->readouts[FORCED_RO_METER]) && r &&
			  strcmp(reading_word(r, "meter"), "damaged") == 0 &&
			  reading_get(r, "damages", 0) == 1,
		      "for 1.1 s: it has bent (meter=%s, damages %g)",
		      r ? reading_word(r, "meter") : "-", r ? reading_get(r, "damages", 0) : NAN);
		bench_free(b);
	}
}

/* man/benchtop.1: the voltmeter's "pointer takes 0.5 s to follow". The gain
 * steps from 1 to 10 on a settled bar: the signal steps tenfold at once and
 * the pointer follows as V(t) = V10 - (V10 - V1) exp(-t / 0.5). Each sample
 * is the mean over one ripple period (40 ms), centred on t. */
static void test_pointer_lag(void)
{
	eng_bench *b = forced_settled(2.0e-4);
	static double x[5000];
	static const double at[] = { 0.1, 0.25, 0.5, 1.0, 1.5 };
	double v1, v10, worst = 0;

	meter_samples(b, 1000, x);
	v1 = mean_of(x, 1000);
	run_or_fail(b, "set gain 10");
	meter_samples(b, 5000, x);
	v10 = mean_of(x + 4000, 1000);
	check_rel(v10, 10 * v1, 1e-3, "gain 1 to 10: the pointer settles on ten times the reading");
	for (size_t k = 0; k < sizeof at / sizeof at[0]; k++) {
		long c = lround(at[k] * 1000);
		double got = mean_of(x + c - 20, 40), want = v10 - (v10 - v1) * exp(-at[k] / 0.5);

		worst = fmax(worst, fabs(got - want) / (v10 - v1));
	}
	check(worst < 0.01,
	      "the pointer follows exp(-t / 0.5 s) at 0.1 to 1.5 s after the step "
	      "(worst %.2f%% of the step)",
	      100 * worst);
	bench_free(b);
}

/* man/benchtop.1: "the disc follows the knob with a time constant of
 * 0.8 s"; the display shows the motor's speed to 5 rev/min. With ideal 1
 * "the motor is at its speed at once". */
static void test_motor_lag(void)
{
	eng_bench *b = new_bench(&lab_forced, 1);
	static const double at[] = { 0.2, 0.4, 0.8, 1.6, 3.2 };
	double t = 0, worst = 0;

	run_or_fail(b, "set noise 0; set range 10; set speed 600; start; wait 15; set speed 1200");
	for (size_t k = 0; k < sizeof at / sizeof at[0]; k++) {
		double got, want = 1200 - 600 * exp(-at[k] / 0.8);

		advance(b, lround((at[k] - t) * 1000));
		t = at[k];
		got = look(b)->readouts[FORCED_RO_SPEED];
		worst = fmax(worst, fabs(got - want));
	}
	check(worst <= 2.5 + 1e-6,
	      "600 to 1200 rev/min: the display follows 1200 - 600 exp(-t / "
	      "0.8 s) to its 5 rev/min (worst %.2f rev/min off)",
	      worst);
	bench_free(b);
	b = new_bench(&lab_forced, 1);
	run_or_fail(b, "set ideal 1; set speed 600; start; wait 1; set speed 1200; wait 0.001");
	check(look(b)->readouts[FORCED_RO_SPEED] == 1200,
	      "ideal 1: the motor is at 1200 rev/min at once (%.1f)",
	      look(b)->readouts[FORCED_RO_SPEED]);
	bench_free(b);
}

/* man/benchtop.1: "C_air = 1.1875 N m s/rad is the air's and the pivot's
 * damping ... a damping ratio of about 0.015 on the default rig". The real
 * rig (noise 0), no oil, stopped after shaking the bar at resonance: once
 * the motor has run down the bar rings freely, and its energy falls by
 * exp(-C_air / I t) over whole damped periods, I = mbar L^2/3 + Mex dex^2. */
static void test_air_damping(void)
{
	eng_bench *b = new_bench(&lab_forced, 1);
	double I = 2.0 * 0.8 * 0.8 / 3 + 4.0 * 0.4 * 0.4, p = sqrt(3000 * 0.7 * 0.7 / I);
	double zeta = 1.1875 / (2 * I * p), Td = 2 * M_PI / (p * sqrt(1 - zeta * zeta));
	long n = lround(3.0 / Td), dt = lround(n * Td * 1000);
	double e1, e2, c_air;

	run_or_fail(b, "set noise 0; set range 10; set speed 709; start; wait 40; record; stop; "
		       "wait 6");
	check(last(b) && reading_get(last(b), "C_air", NAN) == 1.1875,
	      "a reading keeps C_air = 1.1875 N m s/rad (%g)",
	      last(b) ? reading_get(last(b), "C_air", NAN) : NAN);
	e1 = b->lab->energy(b->model);
	advance(b, dt);
	e2 = b->lab->energy(b->model);
	c_air = I * log(e1 / e2) / (dt / 1000.0);
	check_rel(c_air, 1.1875, 0.01,
		  "the real rig rings down with C_air = 1.1875 N m s/rad (over %ld periods)", n);
	bench_free(b);
}

/* ------------------------------------------------------------------ free */

/* The trace of the last reading. */
static const lab_trace *paper_of(const eng_bench *b)
{
	return last(b) ? reading_trace(last(b), "paper") : NULL;
}

/* man/benchtop.1: with noise 1, "the burnt line's width (0.3 mm)". A small
 * release on the default rig: dry friction holds the bar within a second,
 * and from 100 mm of paper on (2 s) the trace is its rest position with the
 * line's width about it, +-0.15 mm evenly (sd 0.3 / sqrt 12). With noise 0,
 * a line without width. Five seeds. */
static void test_pen_width(void)
{
	for (unsigned long seed = 1; seed <= 5; seed++) {
		for (int noise = 0; noise <= 1; noise++) {
			eng_bench *b = new_bench(&lab_free, seed);
			char *s = xasprintf("set noise %d; release 0.5; wait 6.5; record", noise);
			const lab_trace *t;
			double lo = INFINITY, hi = -INFINITY, sum = 0, sq = 0, half[2] = { 0, 0 },
			       sd;
			size_t n = 0, nh[2] = { 0, 0 };
			double rest;

			run_or_fail(b, s);
			free(s);
			rest = look(b)->readouts[FREE_RO_TIP];
			t = paper_of(b);
			for (size_t i = 0; t && i < t->nrows; i++) {
				double x = trace_at(t, i, 0), y = trace_at(t, i, 1);

				if (x < 100)
					continue;
				lo = fmin(lo, y);
				hi = fmax(hi, y);
				sum += y;
				sq += (y - rest) * (y - rest);
				half[x >= 200] += y;
				nh[x >= 200]++;
				n++;
			}
			if (!check(n > 1000 && nh[0] && nh[1],
				   "seed %lu, noise %d: a trace from 100 mm on "
				   "(%zu points)",
				   seed, noise, n)) {
				bench_free(b);
				continue;
			}
			sd = sqrt(sq / (double)n);
			check(fabs(half[0] / (double)nh[0] - half[1] / (double)nh[1]) < 0.01 &&
				  fabs(sum / (double)n - rest) < 0.01,
			      "seed %lu, noise %d: the bar is at rest there, at %.3f mm", seed,
			      noise, rest);
			if (noise)
				check(
				    hi - lo > 0.29 && hi - lo <= 0.30 + 1e-3 &&
					fabs(sd / (0.3 / sqrt(12)) - 1) < 0.05,
				    "seed %lu: the burnt line is 0.3 mm wide (%.4f mm, sd %.4f for "
				    "%.4f)",
				    seed, hi - lo, sd, 0.3 / sqrt(12));
			else
				check(hi - lo < 1e-3,
				      "seed %lu, noise 0: a line without width (%.5f mm)", seed,
				      hi - lo);
			bench_free(b);
		}
	}
}

/* What the gaps in traces add up to. */
typedef struct gap_stats {
	int traces, gaps;
	int outside;       /* not 0.3 to 1.5 mm long, as the pen's ticks read it */
	int near_shortest; /* within a tick of 0.3 mm ... */
	int near_longest;  /* ... and of 1.5 mm */
	double sum, paper; /* mm of the gaps, and of paper */
	double step;       /* the trace's usual spacing, mm */
} gap_stats;

/* The gaps in a trace: where the paper between two kept points is more
 * than 0.2 mm past the trace's usual spacing (0.05 mm at 50 mm/s; the
 * shortest gap is 0.3 mm), the unburnt paper being the jump less that
 * spacing. The pen moves a tick's paper (that spacing, dx) at a time and
 * leaves unburnt the tick a gap starts on and the part tick it ends in: a
 * gap L reads L + dx to L + 2 dx. Returns 0, -1 for no trace. */
static int gaps_in(const lab_trace *t, gap_stats *g)
{
	double d[99], dx;

	if (!t || t->nrows < 100)
		return -1;
	/* the usual spacing: the median of the first hundred steps */
	for (int i = 0; i < 99; i++)
		d[i] = trace_at(t, (size_t)i + 1, 0) - trace_at(t, (size_t)i, 0);
	for (int i = 1; i < 99; i++)
		for (int j = i; j > 0 && d[j] < d[j - 1]; j--) {
			double tmp = d[j];

			d[j] = d[j - 1];
			d[j - 1] = tmp;
		}
	g->step = dx = d[49];
	for (size_t i = 1; i < t->nrows; i++) {
		double len = trace_at(t, i, 0) - trace_at(t, i - 1, 0) - dx;

		if (len <= 0.2)
			continue;
		g->gaps++;
		g->sum += len;
		g->outside += len < 0.3 + dx - 1e-6 || len > 1.5 + 2 * dx + 1e-6;
		g->near_shortest += len <= 0.3 + 2 * dx;
		g->near_longest += len > 1.5 && len <= 1.5 + 2 * dx + 1e-6;
	}
	g->paper += trace_at(t, t->nrows - 1, 0) - trace_at(t, 0, 0);
	g->traces++;
	return 0;
}

/* man/benchtop.1: with noise 1, gaps in the burnt line "0.3 to 1.5 mm long,
 * one in about 150 mm of paper". 400 traces (16 seeds, 25 releases each,
 * 120 m of paper): the count is Poisson, about 795 +- 28 (a gap is decided
 * each millimetre, 1 in 150, and a gap's own paper takes no decision); it
 * must be within 3.5 sigma. The lengths are even over 0.3 to 1.5 mm: their
 * mean 0.9 + 1.5 dx as the pen reads them (+- 0.012), and some read within a
 * tick of either end (about 2 % of 0.3 mm, 6 % of 1.5; at least 0.5 %). A gap may start as the last
 * one ends (a few in a thousand) and reads as one as long as both: at most 1 % may fall outside.
 * With noise 0, none. */
static void test_burn_gaps(void)
{
	gap_stats g = { 0 };
	double expect, sigma, mean;
	int none = 0;

	for (unsigned long seed = 1; seed <= 16; seed++) {
		eng_bench *b = new_bench(&lab_free, seed);

		for (int k = 0; k < 25; k++) {
			run_or_fail(b, "release 10; wait 6.2; record");
			gaps_in(paper_of(b), &g);
		}
		bench_free(b);
	}
	check(g.traces == 400, "every one of the 400 releases has a trace (%d)", g.traces);
	expect = g.paper / (150 + 0.9);
	sigma = sqrt(expect);
	check(fabs(g.gaps - expect) <= 3.5 * sigma,
	      "%d gaps in %.0f mm of paper: one in %.0f mm (%.0f +- %.0f expected at one in 150)",
	      g.gaps, g.paper, g.paper / g.gaps, expect, sigma);
	check(g.gaps > 0 && g.outside <= 0.01 * g.gaps,
	      "gaps are 0.3 to 1.5 mm long, and the pen's %.2f to %.2f mm (%d of %d not)", g.step,
	      2 * g.step, g.outside, g.gaps);
	check(g.near_shortest >= 0.005 * g.gaps && g.near_longest >= 0.005 * g.gaps,
	      "from end to end: %d within a tick of 0.3 mm, %d of 1.5 mm", g.near_shortest,
	      g.near_longest);
	mean = g.gaps ? g.sum / g.gaps : NAN;
	check(fabs(mean - (0.9 + 1.5 * g.step)) <= 0.04,
	      "and even over it: mean %.3f mm for 0.9 + %.3f", mean, 1.5 * g.step);
	for (unsigned long seed = 1; seed <= 3; seed++) {
		eng_bench *b = new_bench(&lab_free, seed);
		gap_stats g0 = { 0 };

		run_or_fail(b, "set noise 0; release 10; wait 6.2; record");
		none += gaps_in(paper_of(b), &g0) != 0 || g0.gaps != 0;
		bench_free(b);
	}
	check(none == 0, "noise 0: no gaps in the line (%d traces with)", none);
}

/* ------------------------------------------------------------------ gear */

/* The shaft's true speed, rev/min, from its kinetic energy 1/2 J w^2 with
 * the default J = 0.05 kg m^2. */
static double shaft_rpm(const eng_bench *b)
{
	return sqrt(2 * b->lab->energy(b->model) / 0.05) * RPM;
}

/* man/benchtop.1: "pressing the hand tachometer on the shaft slows it, by
 * about 7 rev/min on the default rig"; with ideal 1, "a tachometer that
 * does not load the shaft". The reading against the shaft's true speed at
 * 20 trimmed speeds, noise 0 (no calibration error, no flicker): the
 * tachometer's whole rev/min put each within half a rev/min of the droop,
 * their mean within about 0.15. */
static void test_tachometer_load(void)
{
	for (int ideal = 0; ideal <= 1; ideal++) {
		eng_bench *b = new_bench(&lab_gear, 1);
		double sum = 0, lo = INFINITY, hi = -INFINITY;
		int n = 0;
		char *s = xasprintf("set noise 0; set ideal %d; start", ideal);

		run_or_fail(b, s);
		free(s);
		for (int rpm = 800; rpm < 1800; rpm += 50) {
			double d;

			s = xasprintf("trim %d; wait 2; record", rpm);
			run_or_fail(b, s);
			free(s);
			if (!last(b))
				continue;
			d = shaft_rpm(b) - reading_get(last(b), "speed_rpm", NAN);
			sum += d;
			lo = fmin(lo, d);
			hi = fmax(hi, d);
			n++;
		}
		if (ideal)
			check(
			    n == 20 && fabs(lo) < 1e-6 && fabs(hi) < 1e-6,
			    "ideal 1: the tachometer reads the shaft's speed (off by %.2g to %.2g)",
			    lo, hi);
		else
			check(n == 20 && fabs(sum / n - 7) <= 0.5 && lo > 6 && hi < 8,
			      "the tachometer reads %.2f rev/min below the shaft's speed on "
			      "average (%.1f "
			      "to %.1f over %d speeds): about 7",
			      n ? sum / n : NAN, lo, hi, n);
		bench_free(b);
	}
}

/* man/benchtop.1: "The wattmeter's pointer takes 1 s to follow". Motor
 * alone, trimmed to 1000 rev/min and settled, noise 0: stopped, the supply
 * reads 0 at once and the pointer falls as W0 exp(-t / 1 s). */
static void test_wattmeter_lag(void)
{
	eng_bench *b = new_bench(&lab_gear, 1);
	static const double at[] = { 0.25, 0.5, 1.0, 2.0, 3.0 };
	double w0, t = 0, worst = 0;

	run_or_fail(b, "set noise 0; start; trim 1000; wait 8");
	w0 = look(b)->readouts[GEAR_RO_WATTS];
	advance(b, 1000);
	check(w0 > 50 && fabs(look(b)->readouts[GEAR_RO_WATTS] - w0) < 1e-3 * w0,
	      "settled at 1000 rev/min, the wattmeter reads a steady %.2f W", w0);
	w0 = look(b)->readouts[GEAR_RO_WATTS];
	run_or_fail(b, "stop");
	for (size_t k = 0; k < sizeof at / sizeof at[0]; k++) {
		advance(b, lround((at[k] - t) * 1000));
		t = at[k];
		worst = fmax(worst, fabs(look(b)->readouts[GEAR_RO_WATTS] - w0 * exp(-at[k])) / w0);
	}
	check(worst < 0.003, "stopped, the pointer falls as W0 exp(-t / 1 s) (worst %.3f%% of W0)",
	      100 * worst);
	bench_free(b);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_overload();
	test_pointer_lag();
	test_motor_lag();
	test_air_damping();
	test_pen_width();
	test_burn_gaps();
	test_tachometer_load();
	test_wattmeter_lag();
	return check_done();
}
