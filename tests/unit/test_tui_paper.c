/*
 * tests/unit/test_tui_paper.c - the paper view's geometry (tui/paper_map.h):
 * the zoom's steps; where a millimetre of paper falls at each zoom, the
 * paper under the cursor staying under it; the pan's limits at both ends;
 * a rule's ticks and labels; and what a column reads of a trace, against
 * the samples themselves (and the line between them) worked out here.
 * tests/tui/paper.sh draws the view in tmux.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../tui/paper_map.h"
#include "check.h"

#define PAPER 300.0 /* mm of drum paper */
#define COLS 72     /* the plot's columns at 80x24 */
#define HALF 36     /* its half-rows */

static void test_nice(void)
{
	static const double series[] = { 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1, 2, 5, 10, 20, 50, 100 };
	size_t n = sizeof series / sizeof *series;
	int ok = 1;

	for (size_t i = 0; i + 1 < n; i++) {
		ok &= fabs(paper_nice(series[i], 1) - series[i + 1]) < 1e-12 * series[i + 1];
		ok &= fabs(paper_nice(series[i + 1], -1) - series[i]) < 1e-12 * series[i];
		ok &= fabs(paper_nice(series[i], 0) - series[i]) < 1e-12 * series[i];
		/* between two: down to the lower one */
		ok &= fabs(paper_nice(0.5 * (series[i] + series[i + 1]), 0) - series[i]) <
		      1e-12 * series[i];
	}
	check(ok, "the zoom steps go 1, 2, 5 a decade, up, down and to the one below");
}

/* The steps the zoom goes through from the whole paper, and where a
 * millimetre falls at each. */
static void test_zoom(void)
{
	static const double want[] = { 2, 1, 0.5, 0.2, 0.1, 0.05, 0.05 };
	paper_state s;
	int ok = 1;

	paper_state_init(&s, COLS, HALF, 0, PAPER, -11.5, 11.5, PAPER / 5999);
	check_rel(s.x.step, PAPER / COLS, 1e-12, "the view opens on the whole paper: mm a column");
	check(s.x.lo == 0 && paper_cell(&s.x, PAPER - 1e-6) == COLS - 1,
	      "and the paper's two ends are its first and last columns");
	paper_move(&s, 40);
	for (size_t i = 0; i < sizeof want / sizeof *want; i++) {
		double before = paper_cursor_x(&s), was_step = s.x.step;
		int c;

		paper_zoom_x(&s, 1);
		c = paper_cell(&s.x, before);
		ok &= check_rel(s.x.step, want[i], 1e-12, "zoom %zu: mm a column", i + 1);
		/* the paper under the cursor is still under it */
		ok &= check(c == s.cur || (was_step == s.x.step && c == s.cur),
			    "zoom %zu: x %.3f mm still in the cursor's column (%d, %d)", i + 1, before,
			    c, s.cur);
		/* the view starts on a whole number of steps: ticks on cell edges */
		ok &= check(fabs(s.x.lo / s.x.step - floor(s.x.lo / s.x.step + 0.5)) < 1e-6,
			    "zoom %zu: the view starts on a multiple of the step (%.4f)", i + 1,
			    s.x.lo);
	}
	/* At 1 mm a column, a mm of paper is a column: x falls in column
	 * floor(x - lo). */
	paper_fit(&s);
	paper_goto(&s, 150.3);
	{
		/* the cursor is a column: at the whole paper, 4.17 mm of it */
		double a = s.x.lo + s.cur * s.x.step, b = a + s.x.step;

		check(a <= 150.3 && 150.3 < b, "on the whole paper the cursor goes to the column of 150.3 mm");
		paper_zoom_x(&s, 1);
		paper_zoom_x(&s, 1);
		check_rel(s.x.step, 1, 1e-12, "two zooms from the whole paper: 1 mm a column");
		check(paper_cursor_x(&s) > a && paper_cursor_x(&s) < b,
		      "and the cursor is still inside the column it was on (%.1f in %.2f..%.2f)",
		      paper_cursor_x(&s), a, b);
	}
	ok = 1;
	for (double x = s.x.lo; x < s.x.lo + COLS; x += 0.37)
		ok &= paper_cell(&s.x, x) == (int)floor(x - s.x.lo);
	check(ok, "at 1 mm a column every x falls in column floor(x - lo)");
	paper_goto(&s, 150.3);
	check(paper_cell(&s.x, 150.3) == s.cur, "the cursor goes to 150.3 mm");
	check_abs(paper_cursor_x(&s), 150.5, 1e-9, "and reads the middle of its millimetre");
	/* back out: 2, 5, then the whole paper, and no further */
	paper_zoom_x(&s, -1);
	check_rel(s.x.step, 2, 1e-12, "zooming out: 2 mm a column");
	paper_zoom_x(&s, -1);
	paper_zoom_x(&s, -1);
	paper_zoom_x(&s, -1);
	check(s.x.step == PAPER / COLS && s.x.lo == 0, "then the whole paper, and no coarser");
}

static void test_pan(void)
{
	paper_state s;
	double end;

	paper_state_init(&s, COLS, HALF, 0, PAPER, -11.5, 11.5, 0.05);
	paper_move(&s, 100000);
	check(s.x.lo == 0 && s.cur == COLS - 1, "on the whole paper the cursor moves, not the paper");
	paper_goto(&s, 0);
	paper_zoom_x(&s, 1);
	paper_zoom_x(&s, 1); /* 1 mm a column */
	paper_move(&s, 100000);
	end = s.x.lo + COLS * s.x.step;
	check(end >= PAPER && end < PAPER + s.x.step,
	      "panned right as far as it goes, the view ends at the paper's end (%.2f)", end);
	check(paper_cursor_x(&s) < PAPER && paper_cursor_x(&s) > PAPER - s.x.step,
	      "with the cursor on the paper's last millimetre (%.2f)", paper_cursor_x(&s));
	paper_move(&s, -100000);
	check(s.x.lo == 0 && s.cur == 0, "panned left, the view starts at the paper's start");
	paper_move(&s, 10);
	paper_move(&s, COLS);
	check(s.cur == COLS - 1 && s.x.lo == 10 + 1,
	      "past the right edge the paper moves under the cursor (lo %.1f)", s.x.lo);
	/* down the screen */
	paper_zoom_y(&s, 1, 4.5);
	paper_zoom_y(&s, 1, 4.5);
	check(paper_cell(&s.y, 4.5) >= 0 && paper_cell(&s.y, 4.5) < HALF && s.y.step < 23.0 / HALF,
	      "zoomed down y about +4.5 mm, it is still on the view (%.3f mm a half-row)",
	      s.y.step);
	paper_pan_y(&s, -100000);
	check(s.y.lo <= -11.5 && s.y.lo > -11.5 - s.y.step, "panned up, the view starts at the top of the scale");
	paper_pan_y(&s, 100000);
	end = s.y.lo + HALF * s.y.step;
	check(end >= 11.5 && end < 11.5 + s.y.step, "panned down, it ends at the bottom (%.3f)", end);
}

/* The tick the test expects of a cell at x a whole number of tenths. */
static char tick_of(long tenths, long major, long mid, long minor)
{
	return tenths % major == 0 ? '|' : mid && tenths % mid == 0 ? '+' : tenths % minor == 0 ? '\'' : ' ';
}

static void test_rule(void)
{
	paper_axis a = { 100, 1, 30 };
	paper_rule r;
	char out[64], want[64], lab[32];

	paper_rule_for(1, 7, &r);
	check(r.major == 10 && r.minor == 1 && r.mid == 5 && r.decimals == 0,
	      "at 1 mm a column: labels every 10 mm, ticks every mm, a longer one at 5 (%g %g %g)",
	      r.major, r.minor, r.mid);
	paper_ticks(&a, &r, out);
	for (int c = 0; c < 30; c++)
		want[c] = tick_of((100 + c) * 10, 100, 50, 10);
	want[30] = '\0';
	check(strcmp(out, want) == 0, "the millimetre rule from 100 mm: \"%s\"", out);
	a = (paper_axis){ 12.3, 0.1, 20 };
	paper_rule_for(0.1, 7, &r);
	paper_ticks(&a, &r, out);
	for (int c = 0; c < 20; c++)
		want[c] = tick_of(123 + c, 10, 5, 1);
	want[20] = '\0';
	check(r.major == 1 && r.decimals == 0 && strcmp(out, want) == 0,
	      "at 0.1 mm a column: a tick every 0.1 mm, labels every mm: \"%s\"", out);
	paper_label(&r, 13, lab, sizeof lab);
	check(strcmp(lab, "13") == 0, "labelled in whole mm: %s", lab);
	paper_rule_for(0.02, 7, &r);
	paper_label(&r, 13, lab, sizeof lab);
	check(r.major == 0.2 && strcmp(lab, "13.0") == 0,
	      "at 0.02 mm a column, every 0.2 mm, with one decimal: %s", lab);
	paper_label(&r, -0.04, lab, sizeof lab);
	check(strcmp(lab, "0.0") == 0, "and what rounds to nothing is 0.0, never -0.0: %s", lab);
	/* the whole paper, 300/72 mm a column: no uneven ticks */
	paper_rule_for(PAPER / COLS, 7, &r);
	check(r.major == 50 && r.minor == 10,
	      "on the whole paper: labels every 50 mm, ticks every 10 (%g %g)", r.major, r.minor);
	paper_rule_for(0.01, 7, &r);
	check(r.major == 0.1 && r.decimals == 1, "a CRO at 10 ms a column: labels every 0.1 s");
}

/* y of the test's trace: a decaying cosine sampled every 0.05 mm. */
static double wave(double x)
{
	return 10 * exp(-0.004 * x) * cos(2 * M_PI * x / 8.7);
}

static void test_band(void)
{
	size_t n = 0, cap = 7000;
	double *x = malloc(cap * sizeof *x), *y = malloc(cap * sizeof *y), lo, hi;
	paper_src src;
	int ok = 1, any;

	for (long k = 0; k <= 6000; k++) {
		double xv = k * 0.05;

		if (xv > 100.2 && xv < 101.0)
			continue; /* a gap the pen left */
		x[n] = xv;
		y[n] = wave(xv);
		n++;
	}
	src = (paper_src){ .n = n, .x = x, .y = y };
	/* columns of 1 mm starting on samples: the samples from xa to xb */
	for (double xa = 0; xa < 99; xa += 1) {
		double wl = INFINITY, wh = -INFINITY;

		for (size_t i = 0; i < n; i++)
			if (x[i] >= xa - 1e-9 && x[i] <= xa + 1 + 1e-9) {
				wl = fmin(wl, y[i]);
				wh = fmax(wh, y[i]);
			}
		any = paper_band(&src, xa, xa + 1, &lo, &hi);
		ok &= any && fabs(lo - wl) < 1e-12 && fabs(hi - wh) < 1e-12;
	}
	check(ok, "a column of 1 mm reads the lowest and highest samples in it");
	/* a column narrower than the samples' spacing: the line between */
	any = paper_band(&src, 43.51, 43.53, &lo, &hi);
	{
		double y0 = wave(43.50), y1 = wave(43.55);
		double a = y0 + (y1 - y0) * (43.51 - 43.50) / 0.05, b = y0 + (y1 - y0) * (43.53 - 43.50) / 0.05;

		check(any && fabs(lo - fmin(a, b)) < 1e-9 && fabs(hi - fmax(a, b)) < 1e-9,
		      "a column between two samples reads the line joining them (%.4f..%.4f)", lo, hi);
	}
	check(!paper_band(&src, 100.3, 100.9, &lo, &hi), "where the pen left a gap, nothing is read");
	/* at the first peak after 8.7 mm: the readout is the peak's sample */
	{
		double best = -INFINITY;

		for (size_t i = 0; i < n; i++)
			if (x[i] >= 8 && x[i] <= 9.4)
				best = fmax(best, y[i]);
		paper_band(&src, 8, 9.4, &lo, &hi);
		check(paper_far(lo, hi) == best, "at a peak the cursor reads its highest sample (%.4f)",
		      best);
		paper_band(&src, 12.5, 13.5, &lo, &hi);
		check(paper_far(lo, hi) == lo && lo < 0, "and at a trough its lowest (%.4f)", lo);
	}
	/* bins: a column reads every bin it overlaps */
	{
		static lab_scope sc;

		sc.nbins = 300;
		sc.xspan = 300;
		for (int b = 0; b < 300; b++) {
			sc.used[b] = b != 50;
			sc.lo[b] = (float)(b - 0.25);
			sc.hi[b] = (float)(b + 0.25);
		}
		src = (paper_src){ .bins = &sc };
		any = paper_band(&src, 10, 12, &lo, &hi);
		check(any && lo == 9.75 && hi == 11.25, "a column over bins 10 and 11 reads both (%g..%g)",
		      lo, hi);
		any = paper_band(&src, 20.25, 20.5, &lo, &hi);
		check(any && lo == 19.75 && hi == 20.25, "a column inside a bin reads that bin");
		check(!paper_band(&src, 50, 51, &lo, &hi), "and an unwritten bin nothing");
	}
	free(x);
	free(y);
}

int main(void)
{
	test_nice();
	test_zoom();
	test_pan();
	test_rule();
	test_band();
	return check_done();
}
