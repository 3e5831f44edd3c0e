/*
 * labs/forced_curves.h - the forced bench's analysis, inside: the readings
 * sorted into one curve per damper and each curve worked out
 * (labs/forced_curves.c), for the report to print (labs/forced_analysis.c).
 * Private to those two files.
 */
#ifndef LAB_FORCED_CURVES_H
#define LAB_FORCED_CURVES_H

#include <gsl/gsl_spline.h>
#include <stddef.h>

#include "../engine/session.h"

#define FA_MIN_POINTS 3 /* a spline and a three-parameter fit */
#define FA_SAME_RPM 0.5 /* rev/min: the display shows whole (or 5) rev/min */
#define FA_GRID 2000 /* steps of the search for the peak */
#define FA_TRACE 300 /* points of the interpolated curve on a graph */
#define FA_MAX_NOTES 4
#define FA_COLUMNS 78 /* the TUI's analysis pane */

typedef struct fa_point {
	double rpm, w, amp, phase; /* phase NAN when the strobe was off */
	size_t seq; /* order in the session: later is settled */
} fa_point;

typedef struct fa_curve {
	const char *oil; /* borrowed from the session's readings */
	double c;
	char label[40];
	size_t n;
	fa_point *pt;
	const lab_reading *last; /* for the rig's numbers */
	gsl_spline *spline; /* NULL below FA_MIN_POINTS */
	gsl_interp_accel *acc;
	double wpeak, amax, level, w1, w2;
	double p_fit, nu_fit, a_inf;
	double wn_phase, wn, zeta_hp, zeta_peak;
	const char *wn_method; /* "phase", "fit" or "peak" */
	double wn_theory, nu_theory;
	size_t nnotes;
	const char *note[FA_MAX_NOTES];
} fa_curve;

typedef struct fa_result {
	size_t ncurves;
	fa_curve *cv;
	size_t readings, stopped, no_meter, over, no_amp;
} fa_result;

#define FA_HALF_MARK '#'

/* Sorts the session's readings into curves and works each one out. */
void fa_build(const eng_session *s, fa_result *res);
void fa_result_free(fa_result *res);
/* The interpolated amplitude of curve c at disc speed w. */
double fa_at(const fa_curve *c, double w);

#endif
