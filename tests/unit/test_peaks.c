/*
 * tests/unit/test_peaks.c - the free bench's peaks (lab_free.peaks), the
 * one set of peaks the `peaks` command lists, the paper view marks and the
 * analysis reads (labs/free.md, "Reading the peaks"):
 *
 *  - on the textbook rig (ideal 1, Tf 0, no noise) every peak and trough
 *    is where the closed form of a damped free vibration puts it, over the
 *    corners of mass, damping and release
 *    (labs/free.md, "Equation of motion"): y_n = R (-1)^n exp(-n delta / 2) at x_n = v n pi / wd, n
 *    half cycles after the release, so that successive peak-to-peak
 *    amplitudes fall by exp(-delta) a cycle; the cycles are numbered as
 *    lab.h says, the row is the one nearest, and max is honoured;
 *  - the analysis's delta is the slope fitted here to the hook's own
 *    peaks, on the textbook rig and on the rig as it is (noise, friction,
 *    burn gaps), so the two read the same peaks;
 *  - the peaks command refuses what it cannot do, saying why, and changes
 *    nothing.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/session.h"
#include "../../labs/free.h"
#include "../../labs/gear.h"
#include "bench_check.h"

/* The parameter of the free bench's table, as the test sets it. */
static double param(const char *name)
{
	for (size_t k = 0; k < FREE_NPARAMS; k++)
		if (strcmp(free_params[k].name, name) == 0)
			return free_params[k].def;
	return NAN;
}

/* -slope of ln(a) against c, least squares over n points. */
static double fit_decrement(const double *c, const double *a, size_t n)
{
	double sc = 0, sl = 0, scc = 0, scl = 0;

	for (size_t i = 0; i < n; i++) {
		double l = log(a[i]);

		sc += c[i];
		sl += l;
		scc += c[i] * c[i];
		scl += c[i] * l;
	}
	return -(n * scl - sc * sl) / (n * scc - sc * sc);
}

/* The hook's peaks of the last reading's first trace: *n of them (free). */
static lab_peak *hook_peaks(const eng_bench *b, size_t *n)
{
	const lab_reading *r = last(b);
	lab_peak *p;

	*n = lab_free.peaks(r, 0, NULL, 0);
	p = calloc(*n + 1, sizeof *p);
	if (lab_free.peaks(r, 0, p, *n) != *n)
		check(0, "the hook gives the same count twice");
	return p;
}

/* The whole cycles of p: a peak and the trough after it in one cycle. */
static size_t whole_cycles(const lab_peak *p, size_t n, double *cyc, double *amp)
{
	size_t na = 0;

	for (size_t i = 0; i + 1 < n; i++)
		if (p[i].sign > 0 && p[i + 1].sign < 0 && p[i].cycle == p[i + 1].cycle) {
			cyc[na] = p[i].cycle;
			amp[na++] = p[i].y - p[i + 1].y;
		}
	return na;
}

/* The analysis's log decrement of the session's last case. */
static double analysis_delta(const eng_bench *b)
{
	char *json = run_analysis(lab_free.analyze, "free_analyze", b->sess, 1);
	double d = NAN;

	for (int i = 0; isfinite(jnum(json, "log_decrement", i)) || i == 0; i++)
		d = jnum(json, "log_decrement", i);
	free(json);
	return d;
}

static void closed_form(double M, double c, double release)
{
	const double L = param("L"), a = param("a"), bb = param("b"), K = param("K");
	const double v = param("drum");
	const double I = param("mbar") * L * L / 3 + M * bb * bb + param("mstylus") * L * L +
			 param("mspring") * a * a / 3;
	const double lambda = c / (2 * I), wd = sqrt(K * a * a / I - lambda * lambda);
	/* The textbook rig's release puts the stylus at exactly MM. */
	const double delta = 2 * M_PI * lambda / wd, R = release;
	const double half_mm = v * M_PI / wd;
	/* The first peak (y largest) is two half cycles after a pull down,
	 * one after a push up: the release's own half cycle is not read. */
	const long first_peak = release > 0 ? 2 : 1;
	eng_bench *b = new_bench(&lab_free, 1);
	char script[256], *err = NULL;
	size_t n, na, held = 0, bad_sign = 0, bad_cycle = 0, bad_row = 0, bad_x = 0, bad_y = 0;
	lab_peak *p;
	double *cyc, *amp, *x;
	const lab_trace *t;

	snprintf(script, sizeof script,
		 "set ideal 1; set noise 0; set Tf 0; set M %g; set c %g; release %g; wait 7; "
		 "record",
		 M, c, release);
	if (run(b, script, &err)) {
		check(0, "%s: %s", script, err);
		free(err);
		bench_free(b);
		return;
	}
	t = reading_trace(last(b), "paper");
	x = malloc(t->nrows * sizeof *x);
	trace_column(t, 0, x);
	p = hook_peaks(b, &n);
	cyc = malloc((n + 1) * sizeof *cyc);
	amp = malloc((n + 1) * sizeof *amp);
	for (size_t i = 0; i < n; i++) {
		/* The pen marks the paper where it is at the end of each tick and
		 * the drum then moves it on, so the trace's x = 0 is the first
		 * tick after the release: x lags v t by one tick of paper. */
		long h = lround((p[i].x + v * LAB_DT) / half_mm);
		double yn = R * (h % 2 ? -1 : 1) * exp(-(double)h * delta / 2);
		double xn = (double)h * half_mm - v * LAB_DT;
		int sign = yn > 0 ? 1 : -1;
		long want_cycle = ((sign > 0 ? h : h - 1) - first_peak) / 2 + 1;
		size_t row = p[i].row;

		bad_sign += h < 1 || p[i].sign != sign;
		bad_cycle += p[i].cycle != want_cycle;
		/* the row nearest the extreme: no neighbour is nearer */
		bad_row += row >= t->nrows || (row > 0 && fabs(x[row - 1] - p[i].x) < fabs(x[row] - p[i].x)) ||
			   (row + 1 < t->nrows && fabs(x[row + 1] - p[i].x) < fabs(x[row] - p[i].x));
		/* A parabola fitted over +-a (a = 15 % of a half cycle) misses
		 * the top of a cosine by a^4/280 of it (a = 0.15 pi): 1.8e-4;
		 * the envelope's tilt, a cubic term lambda wn^2 / 3, moves its
		 * vertex on by lambda a^2 / 5 in time. Swings of a few grid steps
		 * (2^-13 mm) are placed no better than the grid: held to the
		 * closed form only above 0.05 mm. */
		if (fabs(yn) >= 0.05) {
			double tilt = v * lambda * pow(0.15 * M_PI / wd, 2) / 5;

			bad_x += fabs(p[i].x - xn) > 1.5 * tilt + 0.002;
			bad_y += fabs(p[i].y - yn) > 3e-4 * fabs(yn) + 2e-4;
			held++;
		}
	}
	check(n >= 5, "M %g kg, c %g, release %+g mm: the hook gives %zu peaks and troughs", M, c,
	      release, n);
	check(!bad_sign, "  each n >= 1 half cycles after the release, peak or trough as the "
			 "closed form's sign (%zu wrong)",
	      bad_sign);
	check(held >= 5 && !bad_x, "  each of the %zu over 0.05 mm at x = v n pi / wd, %.3f mm a half cycle (%zu off)", held, half_mm, bad_x);
	check(held >= 5 && !bad_y, "  and at y = R (-1)^n exp(-n delta / 2), R %.0f mm (%zu off)", R, bad_y);
	check(!bad_cycle, "  numbered from 1 at the first peak, each trough with the peak before "
			  "it (%zu wrong)",
	      bad_cycle);
	check(!bad_row, "  and each row is the trace's nearest to it (%zu not)", bad_row);
	na = whole_cycles(p, n, cyc, amp);
	if (check(na >= 2, "  %zu whole cycles", na)) {
		check_rel(fit_decrement(cyc, amp, na), delta, 2e-3,
			  "  peak-to-peak falls by exp(-delta) a cycle, delta = 2 pi lambda / wd");
		check_rel(analysis_delta(b), fit_decrement(cyc, amp, na), 1e-9,
			  "  the analysis's delta is the one fitted to the hook's peaks");
	}
	free(x);
	free(p);
	free(cyc);
	free(amp);
	bench_free(b);
}

/* The rig as it is: noise, friction, the drum's lag and burn gaps. The
 * analysis still fits exactly the hook's peaks. */
static void real_rig(unsigned long seed, double M, double release)
{
	eng_bench *b = new_bench(&lab_free, seed);
	char script[160], *err = NULL;
	size_t n, na;
	lab_peak *p, sentinel;
	double *cyc, *amp;

	snprintf(script, sizeof script, "set M %g; release %g; wait 6; record", M, release);
	if (run(b, script, &err)) {
		check(0, "%s: %s", script, err);
		free(err);
		bench_free(b);
		return;
	}
	p = hook_peaks(b, &n);
	cyc = malloc((n + 1) * sizeof *cyc);
	amp = malloc((n + 1) * sizeof *amp);
	na = whole_cycles(p, n, cyc, amp);
	check(na >= 4, "seed %lu, M %g kg, release %+g mm, noise 1: %zu whole cycles", seed, M,
	      release, na);
	check_rel(analysis_delta(b), fit_decrement(cyc, amp, na), 1e-9,
		  "  the analysis's delta is the one fitted to the hook's peaks");
	/* max is honoured: the count is all of them, and no more are written */
	memset(&sentinel, 0x5a, sizeof sentinel);
	p[2] = sentinel;
	check(lab_free.peaks(last(b), 0, p, 2) == n && memcmp(&p[2], &sentinel, sizeof sentinel) == 0,
	      "  with room for 2 the hook writes 2 and says there are %zu", n);
	check(lab_free.peaks(last(b), 1, p, 2) == 0, "  and it has no trace 1");
	free(p);
	free(cyc);
	free(amp);
	bench_free(b);
}

static void command_refusals(void)
{
	eng_bench *b = new_bench(&lab_free, 3), *g = new_bench(&lab_gear, 3);
	char *err = NULL;

	says(b, "peaks", "release MM");
	refuse(b, "peaks 1", "no readings yet");
	check(run(b, "hang 1; record", &err) == 0, "a spring-test reading is taken");
	refuse(b, "peaks 1", "has no trace");
	refuse(b, "peaks 2", "1 to 1");
	refuse(b, "peaks 0", "1 to 1");
	refuse(b, "peaks x", "not 'x'");
	refuse(b, "peaks 1 2", "usage: peaks [N]");
	says(b, "peaks", "no reading with a trace");
	refuse(g, "peaks", "the gear bench records no trace");
	bench_free(b);
	bench_free(g);
}

int main(void)
{
	const double masses[] = { 0, 5 }, dampers[] = { 0.22, 3 }, releases[] = { 2, 40 };

	if (!lab_free.peaks) {
		check(0, "the free bench has a peaks hook");
		return check_done();
	}
	for (size_t i = 0; i < 2; i++)
		for (size_t j = 0; j < 2; j++)
			for (size_t k = 0; k < 2; k++)
				closed_form(masses[i], dampers[j], releases[k]);
	closed_form(1, 0.22, -15);
	real_rig(7, 0, 15);
	real_rig(11, 1, -20);
	real_rig(12, 0.4, 5);
	command_refusals();
	return check_done();
}
