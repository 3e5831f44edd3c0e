/*
 * labs/forced_analysis.c - what the lab manual asks of the forced-vibration
 * readings (labs/forced.md, "Analysis"), done as a careful student
 * does it on graph paper, with GSL in place of the French curve:
 *
 *  - the readings fall into curves, one per damper: the same oil and the
 *    same c. A reading with the motor stopped, with no meter reading (the
 *    pointer was bent), off the scale (meter=over: its meter_V is only a
 *    bound) or with no amplitude is not a point;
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
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "forced.h"
#include "forced_curves.h"
#include "report.h"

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
	jw_kint(&w, "over_range", (long)res->over);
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

/* Curves are told apart by their marker alone, never by colour. */
static const char fa_marks[] = "o+x@%&=$";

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
	if (res->over) {
		sb_printf(&t, "%s %zu off the scale (the pointer against its stop)", sep, res->over);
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
	size_t drawable = 0, skipped = res->stopped + res->no_meter + res->over + res->no_amp;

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
	fa_build(s, &res);
	if (json)
		fa_json(&res, out);
	else
		fa_text(&res, out);
	fa_result_free(&res);
	gsl_set_error_handler(old);
	return 0;
}

/* The curve a student's answer for oil comes from: of the curves with that
 * oil (a refill makes a new one), the one with the most points, the later
 * of two alike. */
static const fa_curve *curve_of(const fa_result *res, const char *oil)
{
	const fa_curve *best = NULL;

	for (size_t i = 0; i < res->ncurves; i++)
		if (strcmp(res->cv[i].oil, oil) == 0 && (!best || res->cv[i].n >= best->n))
			best = &res->cv[i];
	return best;
}

/* One number of the curve for oil, as the report gives it: what picks it
 * out of the curve and what the reading needed is called. */
static int own_value(const eng_session *s, const char *oil, int zeta, double *v, char **cause)
{
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	fa_result res = { 0 };
	const fa_curve *c;
	int rc = 0;

	fa_build(s, &res);
	c = curve_of(&res, oil);
	*v = !c ? NAN : zeta ? c->zeta_peak : c->wn;
	if (!isfinite(*v)) {
		*cause = xasprintf("the analysis finds no %s with %s in the dashpot: it needs a "
				   "sweep through the resonance with that oil (%zu readings with it)",
				   zeta ? "damping ratio" : "natural frequency", oil, c ? c->n : 0);
		rc = -1;
	}
	fa_result_free(&res);
	gsl_set_error_handler(old);
	return rc;
}

int forced_own_wn(const struct eng_session *s, const char *oil, double *wn, char **cause)
{
	return own_value(s, oil, 0, wn, cause);
}

int forced_own_zeta(const struct eng_session *s, const char *oil, double *zeta, char **cause)
{
	return own_value(s, oil, 1, zeta, cause);
}
