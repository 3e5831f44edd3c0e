/*
 * labs/free_class.c - the free bench in a class: what differs from one
 * student's rig to the next, and what a student reports.
 *
 * The spring is wound to its label within a few per cent; the dashpot's
 * oil and the pivot's bearing differ far more from bar to bar. The
 * spreads, the tolerances and how they were measured:
 * labs/free.md, "Running a class".
 */
#include <math.h>
#include <string.h>

#include "../engine/session.h"
#include "free.h"

/* The sheet's pull-down for every trace, mm (procedure 3). */
#define FREE_ANS_RELEASE_MM 15.0
/* Swings the analysis leaves out with noise on, mm (labs/free_peaks.c). */
#define FREE_ANS_FLOOR_MM 0.5
/* The tolerances: the sheet's trace read by the analysis on rigs at the
 * spreads' corners came within 0.61 % (wn) and 5.5 % (nu) of the truths
 * (labs/free.md, "Running a class"). */
#define FREE_ANS_WN_TOL 0.008
#define FREE_ANS_NU_TOL 0.06

const lab_vary free_vary[FREE_NVARY] = {
	[FREE_VARY_K] = { "K", 0.10, "the spring's rate against its label K" },
	[FREE_VARY_C] = { "c", 0.25, "the viscous damping against its setting c" },
	[FREE_VARY_TF] = { "Tf", 0.25, "the dry friction against its setting Tf" },
};

/* The spring the session started on, as it truly is. */
static int truth_K(const double *factor, const eng_session *s, double *value, char **cause)
{
	(void)cause;
	*value = s->initial[FREE_K] * factor[FREE_VARY_K];
	return 0;
}

static int own_K(const eng_session *s, double *value, char **cause)
{
	return free_spring_rate(s, value, cause);
}

/* The rig the vibration answers are for: the session's first parameters
 * with the sheet's first case, no added mass, on this student's bar. */
static void case_of(const double *factor, const eng_session *s, double *p, free_terms *t)
{
	memcpy(p, s->initial, FREE_NPARAMS * sizeof *p);
	p[FREE_M] = 0;
	free_terms_of(p, s->seed, factor, t);
}

static int truth_wn(const double *factor, const eng_session *s, double *value, char **cause)
{
	double p[FREE_NPARAMS];
	free_terms t;

	(void)cause;
	case_of(factor, s, p, &t);
	*value = sqrt(t.ka2 / t.I);
	return 0;
}

/* The damping ratio a noiseless reading of the sheet's trace gives: the
 * swings of the linear bar with viscous c and dry friction tf, extreme by
 * extreme in closed form (each half cycle decays by exp(-pi lambda / wd)
 * about a rest line shifted by tf / ka2 against the motion), their
 * peak-to-peak amplitudes over the cycles one revolution of paper holds,
 * and the least-squares decrement through their logarithms, as the
 * analysis fits it. The quadratic air drag counts as the viscous
 * coefficient that takes as much energy over the half cycle,
 * 8 cq wn X / (3 pi) for a swing X. The dry friction's share is the
 * larger part of the decrement (labs/free.md, "Running a class"), and
 * the viscous c / c_c alone is 44 to 66 % of what the readings give. */
static double nu_reading(const double *factor, const eng_session *s)
{
	double p[FREE_NPARAMS], lambda, wn, wd, d, E[2] = { 0, 0 }, X, sx = 0, sy = 0, sxx = 0, sxy = 0;
	free_terms t;
	double tpaper, delta;
	int n = 0;

	case_of(factor, s, p, &t);
	wn = sqrt(t.ka2 / t.I);
	d = t.tf / t.ka2;
	X = asin(FREE_ANS_RELEASE_MM / (1000 * p[FREE_L]));
	tpaper = p[FREE_DRUM] > 0 ? FREE_PAPER_MM / p[FREE_DRUM] : 0;
	for (int k = 1; X > d; k++) {
		double c = t.c + 8 * t.cq * wn * X / (3 * M_PI);

		lambda = c / (2 * t.I);
		if (lambda >= wn)
			break;
		wd = sqrt(wn * wn - lambda * lambda);
		/* the extreme k ends at k half periods; its half cycle is
		 * read only when the crossing after it is on the paper */
		if ((k + 0.5) * M_PI / wd > tpaper)
			break;
		X = (X - d) * exp(-M_PI * lambda / wd) - d;
		if (X <= 0)
			break;
		E[k & 1] = X;
		/* cycle n: the peak 2n and the trough 2n + 1 after it */
		if ((k & 1) && k >= 3 && 1000 * p[FREE_L] * X >= FREE_ANS_FLOOR_MM) {
			double x = (k - 1) / 2, y = log(E[0] + E[1]);

			sx += x;
			sy += y;
			sxx += x * x;
			sxy += x * y;
			n++;
		}
	}
	if (n < 2)
		return NAN;
	delta = -(n * sxy - sx * sy) / (n * sxx - sx * sx);
	return delta / sqrt(4 * M_PI * M_PI + delta * delta);
}

static int truth_nu(const double *factor, const eng_session *s, double *value, char **cause)
{
	*value = nu_reading(factor, s);
	if (isfinite(*value))
		return 0;
	*cause = xstrdup("the session's first drum speed or damping leaves no two cycles to read");
	return -1;
}

static int own_wn(const eng_session *s, double *value, char **cause)
{
	double nu;

	return free_case_values(s, 0, value, &nu, cause);
}

static int own_nu(const eng_session *s, double *value, char **cause)
{
	double wn;

	return free_case_values(s, 0, &wn, value, cause);
}

const lab_answer free_answers[FREE_NANSWERS] = {
	[FREE_ANS_K] = { "K", "N/m", "the spring's stiffness, from the spring test", 0.06, 0,
			 truth_K, own_K },
	[FREE_ANS_WN] = { "wn", "rad/s",
			  "the measured natural frequency wn = wd / sqrt(1 - nu^2) with no added "
			  "mass (procedure 3, analysis 4)",
			  FREE_ANS_WN_TOL, 0, truth_wn, own_wn },
	[FREE_ANS_NU] = { "nu", "",
			  "the damping ratio nu from the log decrement with no added mass "
			  "(procedure 3, analysis 3)",
			  FREE_ANS_NU_TOL, 0, truth_nu, own_nu },
};
