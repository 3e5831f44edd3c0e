/*
 * labs/forced_curves.c - the forced bench's readings made into curves and
 * each curve worked out; see labs/forced_analysis.c for the method and
 * labs/forced_curves.h for what the report gets.
 */
#include "forced_curves.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_multifit_nlinear.h>
#include <gsl/gsl_roots.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "forced.h"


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
	/* Off the scale: the full scale it keeps is a bound, not a point. */
	if (reading_word(r, "meter") && strcmp(reading_word(r, "meter"), "over") == 0) {
		res->over++;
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
 * p = sqrt(K a^2 / I), nu = (C_air + c dc^2) / (2 I p). A reading without
 * C_air comes from a bench whose c held the air and pivot too. */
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
	c->nu_theory = (reading_get(r, "C_air", 0) + c->c * dc * dc) / (2 * I * c->wn_theory);
}

/* ------------------------------------------------- the interpolated curve */

double fa_at(const fa_curve *c, double w)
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

void fa_result_free(fa_result *res)
{
	for (size_t i = 0; i < res->ncurves; i++) {
		gsl_spline_free(res->cv[i].spline);
		gsl_interp_accel_free(res->cv[i].acc);
		free(res->cv[i].pt);
	}
	free(res->cv);
}

/* ------------------------------------------------------------------ JSON */

void fa_build(const eng_session *s, fa_result *res)
{
	fa_gather(s, res);
	for (size_t i = 0; i < res->ncurves; i++)
		fa_analyze_curve(&res->cv[i]);
	fa_label(res);
}
