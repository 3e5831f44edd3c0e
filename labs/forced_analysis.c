/*
 * labs/forced_analysis.c - what the lab manual asks of the forced-vibration
 * readings (../shared/labs/forced.md section 4), done as a careful student
 * does it on graph paper, with GSL in place of the French curve:
 *
 *  - the readings fall into curves, one per damper: the same oil and the
 *    same c. A reading with the motor stopped, with no meter reading (the
 *    pointer was bent) or with no amplitude is not a point;
 *  - the amplitude curve between readings is a Steffen spline of amplitude
 *    against disc speed (monotone between readings, so it never invents a
 *    bump the readings do not show); its peak gives omega_peak and A_max;
 *  - the half-power points omega_1 < omega_peak < omega_2 are where that
 *    curve crosses A_max / sqrt 2, found by Brent's method between the two
 *    readings either side of the level; nu = (omega_2 - omega_1) / 2 wn;
 *  - the steady state of a rotating unbalance,
 *        A(w) = A_inf r^2 / sqrt((1 - r^2)^2 + (2 nu r)^2),  r = w / p,
 *    is fitted to every point by least squares on log A, so that the small
 *    low-speed amplitudes count as much as the peak; it gives p, nu and the
 *    high-speed plateau A_inf;
 *  - wn: where the phase passes 90 deg when strobe readings bracket it
 *    (exact for any damping, the manual's method for heavy oil), otherwise
 *    the fitted p; the peak of the amplitude curve sits above p by
 *    1/sqrt(1 - 2 nu^2), 4 % for Vitrea, so it is only the last resort;
 *  - nu from the peak magnification: beta = A_max / A_inf (the manual: for
 *    unbalance, normalise by the high-speed plateau) and
 *    beta = 1 / (2 nu sqrt(1 - nu^2)).
 *
 * GSL's default error handler aborts. The program does not turn it off, so
 * every call here is given arguments it accepts (x strictly increasing, a
 * root bracketed, a point inside the spline's range), and the handler is
 * also off while the analysis runs: a student's odd readings must cost a
 * "-" in the table, never the program.
 */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_roots.h>
#include <gsl/gsl_spline.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "forced.h"
#include "report.h"

int forced_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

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
	size_t readings, stopped, no_meter, no_amp;
} fa_result;

static const char fa_marks[] = "o+x@%&=$";
#define FA_HALF_MARK '#'

static void fa_note(fa_curve *c, const char *note)
{
	if (c->nnotes < FA_MAX_NOTES)
		c->note[c->nnotes++] = note;
}

static double fa_disc_omega(double rpm)
{
	/* the disc turns at half the motor speed; forgetting it is the classic error */
	return 2 * M_PI * (rpm / 2) / 60;
}

/* The strobe reads atan2 of the lag, so noise about 180 deg can come out
 * near -180: bring every phase into [-90, 270) where the lag is smooth. */
static double fa_phase(double deg)
{
	if (!isfinite(deg))
		return NAN;
	deg = fmod(deg, 360);
	if (deg < -90)
		deg += 360;
	if (deg >= 270)
		deg -= 360;
	return deg;
}

/* ------------------------------------------------------- curves of points */

static int fa_same_damper(const fa_curve *c, const char *oil, double cval)
{
	if (strcmp(c->oil, oil) != 0)
		return 0;
	if (isnan(c->c) || isnan(cval))
		return isnan(c->c) && isnan(cval);
	return fabs(c->c - cval) <= 1e-9 * fmax(1, fabs(cval));
}

static fa_curve *fa_curve_for(fa_result *res, const char *oil, double cval)
{
	fa_curve *c;

	for (size_t i = 0; i < res->ncurves; i++)
		if (fa_same_damper(&res->cv[i], oil, cval))
			return &res->cv[i];
	res->cv = xrealloc(res->cv, (res->ncurves + 1) * sizeof *res->cv);
	c = &res->cv[res->ncurves++];
	memset(c, 0, sizeof *c);
	c->oil = oil;
	c->c = cval;
	return c;
}

/* A point of the reading, or 0 when it is not one (and why, counted). */
static int fa_point_of(const lab_reading *r, size_t seq, fa_result *res, fa_point *p)
{
	const lab_field *meter = reading_field(r, "meter_V");

	if (reading_get(r, "running", 1) == 0) {
		res->stopped++;
		return 0;
	}
	if (!meter || meter->text || !isfinite(meter->value)) {
		res->no_meter++;
		return 0;
	}
	p->rpm = reading_get(r, "speed_rpm", NAN);
	p->amp = reading_get(r, "amplitude_mm", NAN);
	if (!isfinite(p->amp) || p->amp < 0 || !(p->rpm > 0)) {
		res->no_amp++;
		return 0;
	}
	p->w = fa_disc_omega(p->rpm);
	p->phase = fa_phase(reading_get(r, "phase_deg", NAN));
	p->seq = seq;
	return 1;
}

static void fa_gather(const eng_session *s, fa_result *res)
{
	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		const char *oil = reading_word(r, "oil");
		fa_point p;
		fa_curve *c;

		res->readings++;
		if (!fa_point_of(r, i, res, &p))
			continue;
		c = fa_curve_for(res, oil ? oil : "unknown", reading_get(r, "c", NAN));
		c->pt = xrealloc(c->pt, (c->n + 1) * sizeof *c->pt);
		c->pt[c->n++] = p;
		c->last = r;
	}
}

static int fa_by_speed(const void *a, const void *b)
{
	const fa_point *p = a, *q = b;

	if (p->w != q->w)
		return p->w < q->w ? -1 : 1;
	return p->seq < q->seq ? -1 : p->seq > q->seq;
}

/* Sorted by speed, one point per speed. Two readings at one speed: the
 * later is kept, not averaged - a student records again because the first
 * was taken before the bar had settled after the speed step. */
static void fa_sort(fa_curve *c)
{
	size_t k = 0;

	qsort(c->pt, c->n, sizeof *c->pt, fa_by_speed);
	for (size_t i = 0; i < c->n; i++) {
		if (k > 0 && fabs(c->pt[i].rpm - c->pt[k - 1].rpm) < FA_SAME_RPM) {
			if (c->pt[i].seq > c->pt[k - 1].seq)
				c->pt[k - 1] = c->pt[i];
			continue;
		}
		c->pt[k++] = c->pt[i];
	}
	c->n = k;
}

/* Labels for graphs and tables: the oil, and c where two curves share it. */
static void fa_label(fa_result *res)
{
	for (size_t i = 0; i < res->ncurves; i++) {
		fa_curve *c = &res->cv[i];
		int shared = 0;

		for (size_t j = 0; j < res->ncurves; j++)
			if (j != i && strcmp(res->cv[j].oil, c->oil) == 0)
				shared = 1;
		if (shared || strcmp(c->oil, "custom") == 0)
			snprintf(c->label, sizeof c->label, "%.12s c=%.4g", c->oil, c->c);
		else
			snprintf(c->label, sizeof c->label, "%.20s", c->oil);
	}
}

/* wn and nu the rig should give: I = mbar L^2/3 + Mex dex^2,
 * p = sqrt(K a^2 / I), nu = c dc^2 / (2 I p). */
static void fa_theory(fa_curve *c)
{
	const lab_reading *r = c->last;
	double K = reading_get(r, "K", forced_params[FORCED_K].def);
	double a = reading_get(r, "a", forced_params[FORCED_A].def);
	double L = reading_get(r, "L", forced_params[FORCED_L].def);
	double mbar = reading_get(r, "mbar", forced_params[FORCED_MBAR].def);
	double Mex = reading_get(r, "Mex", forced_params[FORCED_MEX].def);
	double dex = reading_get(r, "dex", forced_params[FORCED_DEX].def);
	double dc = reading_get(r, "dc", forced_params[FORCED_DC].def);
	double I = mbar * L * L / 3 + Mex * dex * dex;

	c->wn_theory = sqrt(K * a * a / I);
	c->nu_theory = c->c * dc * dc / (2 * I * c->wn_theory);
}

/* ------------------------------------------------- the interpolated curve */

static double fa_at(const fa_curve *c, double w)
{
	/* the spline refuses (and GSL aborts) a hair outside its range */
	w = fmin(fmax(w, c->pt[0].w), c->pt[c->n - 1].w);
	return gsl_spline_eval(c->spline, w, c->acc);
}

static int fa_spline(fa_curve *c)
{
	double *x = xmalloc(c->n * sizeof *x), *y = xmalloc(c->n * sizeof *y);
	const gsl_interp_type *t = c->n >= gsl_interp_type_min_size(gsl_interp_steffen)
				       ? gsl_interp_steffen
				       : gsl_interp_linear;
	int rc;

	for (size_t i = 0; i < c->n; i++) {
		x[i] = c->pt[i].w;
		y[i] = c->pt[i].amp;
	}
	c->spline = gsl_spline_alloc(t, c->n);
	c->acc = gsl_interp_accel_alloc();
	rc = gsl_spline_init(c->spline, x, y, c->n);
	free(x);
	free(y);
	return rc;
}

/* The highest point of the curve on a fine grid. With the Steffen spline
 * that is the highest reading (it does not overshoot); the grid keeps it
 * right for the linear fallback and any other interpolant. */
static void fa_peak(fa_curve *c)
{
	double lo = c->pt[0].w, hi = c->pt[c->n - 1].w;

	c->amax = -1;
	for (int k = 0; k <= FA_GRID; k++) {
		double w = k == FA_GRID ? hi : lo + (hi - lo) * k / FA_GRID, a = fa_at(c, w);

		if (a > c->amax) {
			c->amax = a;
			c->wpeak = w;
		}
	}
	c->level = c->amax / M_SQRT2;
	if (c->wpeak <= lo || c->wpeak >= hi)
		fa_note(c, "the peak is the first or last reading: the resonance may lie outside "
			   "the speeds taken");
}

typedef struct fa_level_fn {
	const fa_curve *c;
	double level;
} fa_level_fn;

static double fa_minus_level(double w, void *p)
{
	const fa_level_fn *f = p;

	return fa_at(f->c, w) - f->level;
}

/* The w in [lo, hi] where the curve crosses the level; the caller has
 * checked that it does, once (the spline is monotone between readings). */
static double fa_cross(const fa_curve *c, double lo, double hi)
{
	fa_level_fn f = { c, c->level };
	gsl_function F = { fa_minus_level, &f };
	double flo = fa_minus_level(lo, &f), fhi = fa_minus_level(hi, &f), w = NAN;
	gsl_root_fsolver *s;
	int status = GSL_CONTINUE;

	if (flo == 0 || fhi == 0)
		return flo == 0 ? lo : hi;
	if ((flo < 0) == (fhi < 0))
		return NAN;
	s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
	if (gsl_root_fsolver_set(s, &F, lo, hi) == GSL_SUCCESS)
		for (int i = 0; i < 100 && status == GSL_CONTINUE; i++) {
			if (gsl_root_fsolver_iterate(s))
				break;
			w = gsl_root_fsolver_root(s);
			status = gsl_root_test_interval(gsl_root_fsolver_x_lower(s),
							gsl_root_fsolver_x_upper(s), 0, 1e-10);
		}
	gsl_root_fsolver_free(s);
	return status == GSL_SUCCESS ? w : NAN;
}

/* Half-power points: walk out from the peak to the first reading below the
 * level on each side; the crossing lies between it and its neighbour. */
static void fa_half_power(fa_curve *c)
{
	size_t i;

	c->w1 = c->w2 = NAN;
	for (i = c->n; i-- > 0;)
		if (c->pt[i].w < c->wpeak && c->pt[i].amp < c->level) {
			double hi = c->wpeak;

			if (i + 1 < c->n && c->pt[i + 1].w < c->wpeak)
				hi = c->pt[i + 1].w;
			c->w1 = fa_cross(c, c->pt[i].w, hi);
			break;
		}
	for (i = 0; i < c->n; i++)
		if (c->pt[i].w > c->wpeak && c->pt[i].amp < c->level) {
			double lo = c->wpeak;

			if (i > 0 && c->pt[i - 1].w > c->wpeak)
				lo = c->pt[i - 1].w;
			c->w2 = fa_cross(c, lo, c->pt[i].w);
			break;
		}
	if (isnan(c->w1))
		fa_note(c, "no reading below the peak falls to the half-power level: "
			   "take readings at lower speeds");
	if (isnan(c->w2))
		fa_note(c, "no reading above the peak falls to the half-power level: "
			   "take readings at higher speeds");
}

/* ---------------------------------------------- least squares on log A */

typedef struct fa_fit_data {
	size_t n;
	const double *w, *lna;
} fa_fit_data;

/* x = (ln A_inf, p, nu); residual ln A(w) - ln A_measured with
 * ln A = ln A_inf + ln s - ln(D)/2, s = (w/p)^2, D = (1 - s)^2 + 4 nu^2 s. */
static int fa_fit_f(const gsl_vector *x, void *data, gsl_vector *f)
{
	const fa_fit_data *d = data;
	double la = gsl_vector_get(x, 0), p = gsl_vector_get(x, 1), nu = gsl_vector_get(x, 2);

	for (size_t i = 0; i < d->n; i++) {
		double s = d->w[i] * d->w[i] / (p * p);
		double D = fmax((1 - s) * (1 - s) + 4 * nu * nu * s, 1e-300);

		gsl_vector_set(f, i, la + log(s) - 0.5 * log(D) - d->lna[i]);
	}
	return GSL_SUCCESS;
}

static int fa_fit_df(const gsl_vector *x, void *data, gsl_matrix *J)
{
	const fa_fit_data *d = data;
	double p = gsl_vector_get(x, 1), nu = gsl_vector_get(x, 2);

	for (size_t i = 0; i < d->n; i++) {
		double s = d->w[i] * d->w[i] / (p * p);
		double D = fmax((1 - s) * (1 - s) + 4 * nu * nu * s, 1e-300);
		double dD_ds = -2 * (1 - s) + 4 * nu * nu; /* and ds/dp = -2 s / p */

		gsl_matrix_set(J, i, 0, 1);
		gsl_matrix_set(J, i, 1, -2 / p + s * dD_ds / (p * D));
		gsl_matrix_set(J, i, 2, -4 * nu * s / D);
	}
	return GSL_SUCCESS;
}

/* Fits the points with a positive amplitude, started from the peak of the
 * interpolated curve: p there, nu from its half-power width, A_inf from the
 * peak height. The result stands only if it is a resonance the readings
 * saw: 0 < nu < 1 and p within the speeds taken. */
static void fa_fit(fa_curve *c)
{
	double *w = xmalloc(c->n * sizeof *w), *lna = xmalloc(c->n * sizeof *lna);
	double nu0 = isfinite(c->w1) && isfinite(c->w2) ? (c->w2 - c->w1) / (2 * c->wpeak) : 0.1;
	fa_fit_data d = { 0, w, lna };
	gsl_multifit_nlinear_fdf fdf = { .f = fa_fit_f, .df = fa_fit_df, .params = &d };
	gsl_multifit_nlinear_parameters prm = gsl_multifit_nlinear_default_parameters();
	gsl_multifit_nlinear_workspace *ws;
	double x0[3];
	gsl_vector_view v = gsl_vector_view_array(x0, 3);
	int info, status;

	c->p_fit = c->nu_fit = c->a_inf = NAN;
	for (size_t i = 0; i < c->n; i++)
		if (c->pt[i].amp > 0) { /* a meter reading 0: below its resolution */
			w[d.n] = c->pt[i].w;
			lna[d.n++] = log(c->pt[i].amp);
		}
	if (d.n < 3)
		goto done;
	nu0 = fmin(fmax(nu0, 0.005), 0.5);
	x0[0] = log(c->amax * 2 * nu0 * sqrt(1 - nu0 * nu0));
	x0[1] = c->wpeak;
	x0[2] = nu0;
	fdf.n = d.n;
	fdf.p = 3;
	ws = gsl_multifit_nlinear_alloc(gsl_multifit_nlinear_trust, &prm, d.n, 3);
	status = gsl_multifit_nlinear_init(&v.vector, &fdf, ws);
	if (status == GSL_SUCCESS)
		status = gsl_multifit_nlinear_driver(200, 1e-10, 1e-10, 1e-12, NULL, NULL, &info,
						     ws);
	if (status == GSL_SUCCESS) {
		const gsl_vector *x = gsl_multifit_nlinear_position(ws);
		double p = fabs(gsl_vector_get(x, 1)), nu = fabs(gsl_vector_get(x, 2));

		/* the model has p and nu only squared: their signs mean nothing */
		if (nu > 0 && nu < 1 && p >= c->pt[0].w && p <= c->pt[c->n - 1].w) {
			c->p_fit = p;
			c->nu_fit = nu;
			c->a_inf = exp(gsl_vector_get(x, 0));
		}
	}
	gsl_multifit_nlinear_free(ws);
done:
	if (isnan(c->p_fit))
		fa_note(c, "the resonance curve could not be fitted to these readings");
	free(w);
	free(lna);
}

/* ------------------------------------------------------------ wn and nu */

/*
 * Where the phase passes 90 deg between two strobe readings. The straight
 * line is drawn through cot(phase), not the phase: for any damping
 * cot(phase) = (1 - r^2) / (2 nu r), which is nearly straight across the
 * resonance, while the phase itself is an S that turns sharply there - with
 * no oil and readings 100 rev/min apart a line through the phase misses wn
 * by 3 %, through cot(phase) by under 0.1 %. Where cot(phase) runs to
 * infinity (a reading at 0 or 180 deg) the phase itself is used.
 * Of several crossings (scatter) the one nearest the expected wn counts.
 */
static void fa_phase_wn(fa_curve *c)
{
	double guess = isfinite(c->p_fit) ? c->p_fit : c->wpeak;
	size_t prev = c->n;

	c->wn_phase = NAN;
	for (size_t i = 0; i < c->n; i++) {
		const fa_point *a, *b = &c->pt[i];
		double pa, pb, t, w, d;

		if (isnan(b->phase))
			continue;
		if (prev == c->n) {
			prev = i;
			continue;
		}
		a = &c->pt[prev];
		prev = i;
		if (!(a->phase < 90 && b->phase >= 90))
			continue;
		pa = a->phase * M_PI / 180;
		pb = b->phase * M_PI / 180;
		d = sin(pb - pa);
		t = d > 1e-6 ? cos(pa) * sin(pb) / d : (90 - a->phase) / (b->phase - a->phase);
		w = a->w + t * (b->w - a->w);
		if (isnan(c->wn_phase) || fabs(w - guess) < fabs(c->wn_phase - guess))
			c->wn_phase = w;
	}
}

static void fa_omega_n(fa_curve *c)
{
	fa_phase_wn(c);
	if (isfinite(c->wn_phase)) {
		c->wn = c->wn_phase;
		c->wn_method = "phase";
	} else if (isfinite(c->p_fit)) {
		c->wn = c->p_fit;
		c->wn_method = "fit";
	} else {
		c->wn = c->wpeak;
		c->wn_method = "peak";
		fa_note(c, "wn is the peak of the curve, which lies above wn by "
			   "1/sqrt(1 - 2 nu^2)");
	}
}

/* nu from beta_max = 1 / (2 nu sqrt(1 - nu^2)), the smaller root. */
static double fa_nu_of_beta(double beta)
{
	if (!(beta >= 1))
		return NAN;
	return sqrt((1 - sqrt(1 - 1 / (beta * beta))) / 2);
}

static void fa_analyze_curve(fa_curve *c)
{
	c->wpeak = c->amax = c->level = c->w1 = c->w2 = NAN;
	c->p_fit = c->nu_fit = c->a_inf = c->wn_phase = c->wn = NAN;
	c->zeta_hp = c->zeta_peak = NAN;
	c->wn_method = NULL;
	fa_sort(c);
	fa_theory(c);
	if (c->n < FA_MIN_POINTS) {
		fa_note(c, "too few points for a resonance curve: take readings across the "
			   "resonance, 100 rev/min apart and closer near the peak");
		return;
	}
	if (fa_spline(c) != GSL_SUCCESS) {
		fa_note(c, "the readings could not be joined into a curve");
		return;
	}
	fa_peak(c);
	fa_half_power(c);
	fa_fit(c);
	fa_omega_n(c);
	c->zeta_hp = (c->w2 - c->w1) / (2 * c->wn);
	c->zeta_peak = fa_nu_of_beta(c->amax / c->a_inf);
}

static void fa_result_free(fa_result *res)
{
	for (size_t i = 0; i < res->ncurves; i++) {
		gsl_spline_free(res->cv[i].spline);
		gsl_interp_accel_free(res->cv[i].acc);
		free(res->cv[i].pt);
	}
	free(res->cv);
}

/* ------------------------------------------------------------------ JSON */

static void fa_json_points(json_writer *w, const fa_curve *c)
{
	jw_key(w, "points");
	jw_arr(w);
	for (size_t i = 0; i < c->n; i++) {
		jw_obj(w);
		jw_knum(w, "speed_rpm", c->pt[i].rpm);
		jw_knum(w, "omega", c->pt[i].w);
		jw_knum(w, "amplitude_mm", c->pt[i].amp);
		jw_knum(w, "phase_deg", c->pt[i].phase);
		jw_obj_end(w);
	}
	jw_arr_end(w);
}

static void fa_json_curve(json_writer *w, const fa_curve *c)
{
	jw_obj(w);
	jw_kstr(w, "oil", c->oil);
	jw_knum(w, "c", c->c);
	jw_kstr(w, "label", c->label);
	fa_json_points(w, c);
	jw_knum(w, "omega_n", c->wn);
	jw_key(w, "omega_n_method");
	if (c->wn_method)
		jw_str(w, c->wn_method);
	else
		jw_null(w);
	jw_knum(w, "omega_1", c->w1);
	jw_knum(w, "omega_2", c->w2);
	jw_knum(w, "zeta_half_power", c->zeta_hp);
	jw_knum(w, "zeta_peak", c->zeta_peak);
	jw_knum(w, "omega_peak", c->wpeak);
	jw_knum(w, "A_max", c->amax);
	jw_knum(w, "A_inf", c->a_inf);
	jw_knum(w, "nu_fit", c->nu_fit);
	jw_knum(w, "omega_n_fit", c->p_fit);
	jw_knum(w, "omega_n_phase", c->wn_phase);
	jw_knum(w, "omega_n_theory", c->wn_theory);
	jw_knum(w, "nu_theory", c->nu_theory);
	jw_key(w, "notes");
	jw_arr(w);
	for (size_t i = 0; i < c->nnotes; i++)
		jw_str(w, c->note[i]);
	jw_arr_end(w);
	jw_obj_end(w);
}

static void fa_json(const fa_result *res, strbuf *out)
{
	json_writer w;

	jw_init(&w, out);
	jw_obj(&w);
	jw_kstr(&w, "lab", "forced");
	jw_kint(&w, "readings", (long)res->readings);
	jw_key(&w, "skipped");
	jw_obj(&w);
	jw_kint(&w, "motor_stopped", (long)res->stopped);
	jw_kint(&w, "no_meter_reading", (long)res->no_meter);
	jw_kint(&w, "no_amplitude", (long)res->no_amp);
	jw_obj_end(&w);
	jw_key(&w, "curves");
	jw_arr(&w);
	for (size_t i = 0; i < res->ncurves; i++)
		fa_json_curve(&w, &res->cv[i]);
	jw_arr_end(&w);
	jw_obj_end(&w);
}

/* ------------------------------------------------------------------ text */

static char fa_mark(size_t i)
{
	return fa_marks[i % (sizeof fa_marks - 1)];
}

static void fa_text_points(const fa_curve *c, strbuf *out)
{
	sb_printf(out, "%s, c = %.4g N s/m: %zu point%s\n", c->label, c->c, c->n,
		  c->n == 1 ? "" : "s");
	if (c->n == 0)
		return;
	sb_add(out, "   motor     disc      r     amplitude  phase\n"
		    "   rev/min   rad/s     w/wn  mm         deg\n");
	for (size_t i = 0; i < c->n; i++) {
		const fa_point *p = &c->pt[i];

		rp_cell(out, p->rpm, 8, 0);
		rp_cell(out, p->w, 10, 3);
		rp_cell(out, p->w / c->wn, 8, 4);
		rp_cell(out, p->amp, 11, 5);
		rp_cell(out, p->phase, 7, 0);
		sb_addc(out, '\n');
	}
	sb_addc(out, '\n');
}

static void fa_text_summary(const fa_result *res, strbuf *out)
{
	sb_add(out, "Summary (frequencies are the disc's, rad/s)\n"
		    "damper        c      wn     by      w1       w2     nu h-p  nu peak nu fit\n"
		    "              N s/m\n");
	for (size_t i = 0; i < res->ncurves; i++) {
		const fa_curve *c = &res->cv[i];

		sb_printf(out, "%-12.12s", c->label);
		rp_cell(out, c->c, 7, 2);
		rp_cell(out, c->wn, 8, 2);
		sb_printf(out, "  %-6s", c->wn_method ? c->wn_method : "-");
		rp_cell(out, c->w1, 7, 2);
		rp_cell(out, c->w2, 9, 2);
		rp_cell(out, c->zeta_hp, 9, 4);
		rp_cell(out, c->zeta_peak, 8, 4);
		rp_cell(out, c->nu_fit, 8, 4);
		sb_addc(out, '\n');
	}
	sb_add(out, "\ndamper       w peak   A max    A inf    beta    wn calc  nu calc\n"
		    "             rad/s    mm       mm       max     rad/s\n");
	for (size_t i = 0; i < res->ncurves; i++) {
		const fa_curve *c = &res->cv[i];

		sb_printf(out, "%-12.12s", c->label);
		rp_cell(out, c->wpeak, 7, 2);
		rp_cell(out, c->amax, 9, 4);
		rp_cell(out, c->a_inf, 9, 4);
		rp_cell(out, c->amax / c->a_inf, 8, 2);
		rp_cell(out, c->wn_theory, 9, 2);
		rp_cell(out, c->nu_theory, 9, 4);
		sb_addc(out, '\n');
	}
	sb_add(out, "\nwn by phase: where the strobe phase passes 90 deg; by fit: p of the\n"
		    "least-squares unbalance response; nu h-p = (w2 - w1) / (2 wn), w1 and w2\n"
		    "where the curve is A max / sqrt 2; nu peak from beta max = A max / A inf =\n"
		    "1 / (2 nu sqrt(1 - nu^2)); calc: from the rig, I = mbar L^2/3 + Mex dex^2.\n");
	for (size_t i = 0; i < res->ncurves; i++)
		for (size_t k = 0; k < res->cv[i].nnotes; k++) {
			char *note = xasprintf("Note, %s: %s.", res->cv[i].label,
					       res->cv[i].note[k]);

			rp_wrap(out, note, FA_COLUMNS, 2);
			free(note);
		}
}

/* What one graph is drawn from: for each curve its readings and its
 * interpolated trace, and the rules; the graph owns the arrays. */
#define FA_MAX_DRAWN 8 /* curves on one graph: the marks there are */
typedef struct fa_graph {
	size_t ns, nr;
	rp_series s[2 * FA_MAX_DRAWN + 1];
	double *x[2 * FA_MAX_DRAWN + 1], *y[2 * FA_MAX_DRAWN + 1];
	rp_rule r[FA_MAX_DRAWN + 2];
} fa_graph;

static void fa_graph_series(fa_graph *g, size_t n, char mark, const char *label, rp_style st,
			    double **x, double **y)
{
	*x = g->x[g->ns] = xcalloc(n + 1, sizeof **x);
	*y = g->y[g->ns] = xcalloc(n + 1, sizeof **y);
	g->s[g->ns] = (rp_series){ *x, *y, n, mark, label, st };
	g->ns++;
}

/* A rule; only the first of a kind is named in the legend. */
static void fa_graph_rule(fa_graph *g, int vertical, double at, char mark, const char *label)
{
	for (size_t i = 0; i < g->nr; i++)
		if (g->r[i].mark == mark && g->r[i].vertical == vertical)
			label = NULL;
	g->r[g->nr] = (rp_rule){ vertical, at, mark, label };
	g->nr++;
}

static void fa_graph_plot(fa_graph *g, rp_plot_spec *sp, strbuf *out)
{
	sp->series = g->s;
	sp->nseries = g->ns;
	sp->rules = g->r;
	sp->nrules = g->nr;
	rp_plot(out, sp);
	for (size_t i = 0; i < g->ns; i++) {
		free(g->x[i]);
		free(g->y[i]);
	}
}

/* A curve with a line through its points (and a wn, for the w/wn graphs). */
static int fa_drawable(const fa_curve *c, int ratio)
{
	return c->spline && (!ratio || isfinite(c->wn));
}

static void fa_graph_curve(fa_graph *g, const fa_curve *c, size_t k, double xscale, int phase)
{
	double *x, *y;

	if (!phase) {
		fa_graph_series(g, FA_TRACE + 1, '.', NULL, RP_TRACE, &x, &y);
		for (int i = 0; i <= FA_TRACE; i++) {
			double lo = c->pt[0].w, hi = c->pt[c->n - 1].w;
			double w = i == FA_TRACE ? hi : lo + (hi - lo) * i / FA_TRACE;

			x[i] = w / xscale;
			y[i] = fa_at(c, w);
		}
	}
	fa_graph_series(g, c->n, fa_mark(k), c->label, phase ? RP_JOINED : RP_MARKS, &x, &y);
	for (size_t i = 0; i < c->n; i++) {
		x[i] = c->pt[i].w / xscale;
		y[i] = phase ? c->pt[i].phase : c->pt[i].amp;
	}
}

/* (1) amplitude against the disc's frequency, every damper on one graph. */
static void fa_plot_omega(const fa_result *res, strbuf *out)
{
	fa_graph g = { 0 };
	rp_plot_spec sp = { .title = "Graph 1: amplitude against frequency (disc speed)",
			    .xlabel = "disc speed w, rad/s",
			    .ylabel = "amplitude, mm" };
	size_t k = 0;

	for (size_t i = 0; i < res->ncurves && k < FA_MAX_DRAWN; i++) {
		const fa_curve *c = &res->cv[i];

		if (!fa_drawable(c, 0))
			continue;
		fa_graph_curve(&g, c, k++, 1, 0);
		if (isfinite(c->wn))
			fa_graph_rule(&g, 1, c->wn, ':', "wn");
	}
	fa_graph_plot(&g, &sp, out);
}

/* (2) amplitude against w/wn with the half-power levels and points. */
static void fa_plot_ratio(const fa_result *res, strbuf *out)
{
	fa_graph g = { 0 };
	rp_plot_spec sp = { .title = "Graph 2: amplitude against frequency ratio, half-power points",
			    .xlabel = "frequency ratio w/wn",
			    .ylabel = "amplitude, mm" };
	double hr[2 * FA_MAX_DRAWN] = { 0 }, ha[2 * FA_MAX_DRAWN] = { 0 }, *x, *y;
	size_t k = 0, nh = 0;

	fa_graph_rule(&g, 1, 1, ':', "w = wn");
	for (size_t i = 0; i < res->ncurves && k < FA_MAX_DRAWN; i++) {
		const fa_curve *c = &res->cv[i];

		if (!fa_drawable(c, 1))
			continue;
		fa_graph_curve(&g, c, k++, c->wn, 0);
		fa_graph_rule(&g, 0, c->level, '-', "half-power levels");
		hr[nh] = c->w1 / c->wn;
		ha[nh++] = c->level;
		hr[nh] = c->w2 / c->wn;
		ha[nh++] = c->level;
	}
	/* last, so they show over the curves' own marks */
	fa_graph_series(&g, nh, FA_HALF_MARK, "half-power points", RP_MARKS, &x, &y);
	memcpy(x, hr, nh * sizeof *x);
	memcpy(y, ha, nh * sizeof *y);
	fa_graph_plot(&g, &sp, out);
}

/* (3) phase against w/wn, for the curves with strobe readings. */
static void fa_plot_phase(const fa_result *res, strbuf *out)
{
	fa_graph g = { 0 };
	rp_plot_spec sp = { .title = "Graph 3: phase lag against frequency ratio",
			    .xlabel = "frequency ratio w/wn",
			    .ylabel = "phase lag, deg",
			    .ymin = 0, .ymax = 180, .ystep = 45, .height = 13 };
	size_t k = 0;

	fa_graph_rule(&g, 1, 1, ':', "w = wn");
	fa_graph_rule(&g, 0, 90, '-', "90 deg");
	for (size_t i = 0; i < res->ncurves && k < FA_MAX_DRAWN; i++) {
		const fa_curve *c = &res->cv[i];
		int any = 0;

		if (!fa_drawable(c, 1))
			continue;
		for (size_t j = 0; j < c->n; j++)
			any |= isfinite(c->pt[j].phase);
		if (any)
			fa_graph_curve(&g, c, k, c->wn, 1);
		k++; /* a curve keeps its mark from graph to graph */
	}
	if (g.ns == 0)
		return;
	sb_addc(out, '\n');
	fa_graph_plot(&g, &sp, out);
}

/* Why readings are not points ("2 with the motor stopped, 1 with no meter
 * reading"), after head, wrapped. */
static void fa_text_skipped(const fa_result *res, const char *head, strbuf *out)
{
	strbuf t;
	const char *sep = "";

	sb_init(&t);
	sb_add(&t, head);
	if (res->stopped) {
		sb_printf(&t, " %zu with the motor stopped", res->stopped);
		sep = ",";
	}
	if (res->no_meter) {
		sb_printf(&t, "%s %zu with no meter reading (the pointer was bent)", sep,
			  res->no_meter);
		sep = ",";
	}
	if (res->no_amp)
		sb_printf(&t, "%s %zu with no amplitude", sep, res->no_amp);
	sb_addc(&t, '.');
	rp_wrap(out, t.s, FA_COLUMNS, 0);
	sb_free(&t);
}

static void fa_text_empty(const fa_result *res, strbuf *out)
{
	char *head;

	if (res->readings == 0) {
		rp_wrap(out,
			"No readings yet: start the motor, let the bar settle at each speed, "
			"then record.",
			FA_COLUMNS, 0);
		return;
	}
	head = xasprintf("No point of a resonance curve yet. Of %zu reading%s:", res->readings,
			 res->readings == 1 ? "" : "s");
	fa_text_skipped(res, head, out);
	free(head);
}

static void fa_text(const fa_result *res, strbuf *out)
{
	size_t drawable = 0, skipped = res->stopped + res->no_meter + res->no_amp;

	sb_add(out, "FORCED VIBRATION: ANALYSIS OF THE READINGS\n\n");
	if (res->ncurves == 0) {
		fa_text_empty(res, out);
		return;
	}
	if (skipped) {
		char *head = xasprintf("Readings left out: %zu of %zu,", skipped, res->readings);

		fa_text_skipped(res, head, out);
		sb_addc(out, '\n');
		free(head);
	}
	for (size_t i = 0; i < res->ncurves; i++)
		fa_text_points(&res->cv[i], out);
	fa_text_summary(res, out);
	for (size_t i = 0; i < res->ncurves; i++)
		drawable += fa_drawable(&res->cv[i], 1);
	if (drawable == 0) {
		sb_add(out, "\nNo curve has enough points to draw.\n");
		return;
	}
	sb_addc(out, '\n');
	fa_plot_omega(res, out);
	sb_addc(out, '\n');
	fa_plot_ratio(res, out);
	fa_plot_phase(res, out);
}

int forced_analyze(const struct eng_session *s, int json, strbuf *out, char **cause)
{
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	fa_result res = { 0 };

	(void)cause;
	fa_gather(s, &res);
	for (size_t i = 0; i < res.ncurves; i++)
		fa_analyze_curve(&res.cv[i]);
	fa_label(&res);
	if (json)
		fa_json(&res, out);
	else
		fa_text(&res, out);
	fa_result_free(&res);
	gsl_set_error_handler(old);
	return 0;
}
