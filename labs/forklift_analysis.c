/*
 * labs/forklift_analysis.c - the analysis of a forklift session's
 * readings (labs/forklift.md, "Analysis"): the records, each fit's values
 * against its start (and against the truck the session put in with
 * `truck`), standard errors and the tyres' correlations, S against the
 * fit's slices, the stress overlays, the sensitivity, the natural
 * frequencies of the rigid and the elastic model at each fit's values,
 * and what they say about identifiability and the elastic mast.
 *
 * A record, a simulation, a fit and a sensitivity are numbered on the
 * bench, and a reading carries the latest of each; a student records
 * again after the same fit, so each is taken once, from the first reading
 * that holds it (the one taken after it, which names it). The numbers
 * only grow, so one pass in order finds them.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "forklift_bench.h"
#include "report.h"

/* One of each thing numbered, and the first reading that holds it. */
typedef struct taken {
	const lab_reading **r;
	size_t n;
} taken;

static void take(taken *t, const lab_reading *r, const char *field)
{
	double no = reading_get(r, field, NAN);

	if (!(no > 0))
		return;
	/* the same one recorded again: every field of it is as it was */
	if (t->n && reading_get(t->r[t->n - 1], field, NAN) == no)
		return;
	t->r = xrealloc(t->r, (t->n + 1) * sizeof *t->r);
	t->r[t->n++] = r;
}

static double six_of(const lab_reading *r, const char *prefix, int j)
{
	char name[40];

	snprintf(name, sizeof name, "%s%s", prefix, forklift_six[j]);
	return reading_get(r, name, NAN);
}

/* The truck a reading's parameters describe, with the six of prefix. */
static int truck_of(const lab_reading *r, const char *prefix, int N, fk_truck *t)
{
	static const struct {
		const char *name;
		size_t off;
	} geo[] = {
#define G(n, f) { n, offsetof(fk_truck, f) }
		G("m", m),   G("m1", m1), G("m2", m2), G("IC", IC), G("IB", IB),
		G("l1", l1), G("l2", l2), G("l3", l3), G("l6", l6), G("h3", h3),
		G("h4", h4), G("L", L),   G("BC", BC), G("E", E),   G("rho", rho),
		G("A", A),   G("Iy", Iy), G("zd", zd), G("I2", I2),
#undef G
	};
	const double deg = M_PI / 180;
	double *six[FKF_NP];

	fk_truck_defaults(t);
	six[0] = &t->k1, six[1] = &t->k2, six[2] = &t->k3;
	six[3] = &t->c1, six[4] = &t->c2, six[5] = &t->c3;
	for (int j = 0; j < FKF_NP; j++)
		*six[j] = six_of(r, prefix, j);
	for (size_t i = 0; i < sizeof geo / sizeof geo[0]; i++) {
		double v = reading_get(r, geo[i].name, NAN);

		/* a field of t by its offset: copied, not cast */
		memcpy((char *)t + geo[i].off, &v, sizeof v);
	}
	t->alpha = reading_get(r, "alpha", NAN) * deg;
	t->beta = reading_get(r, "beta", NAN) * deg;
	t->N = N;
	return fk_check(t, NULL);
}

/* The frequencies of the model at a fit's values: n of them into *hz
 * (allocated), those below the record's Nyquist frequency for fe. */
static size_t freqs(const lab_reading *r, int elastic, int N, double **hz)
{
	fk_truck t;
	size_t n, keep;

	*hz = NULL;
	if (truck_of(r, "fit_", N, &t))
		return 0;
	n = fk_dof(&t, elastic);
	*hz = xcalloc(n, sizeof **hz);
	if (fk_modes(&t, elastic, *hz, NULL)) {
		free(*hz);
		*hz = NULL;
		return 0;
	}
	keep = n;
	if (elastic)
		for (keep = 0; keep < n && (*hz)[keep] < FORKLIFT_RATE / 2; keep++)
			;
	return keep;
}

static int fit_elements(const lab_reading *f)
{
	double N = reading_get(f, "fit_elements", NAN);

	return isfinite(N) ? (int)N : 30;
}

static const char *word_or(const lab_reading *r, const char *name, const char *dflt)
{
	const char *w = reading_word(r, name);

	return w ? w : dflt;
}

/* ---- text ---- */

static void text_records(const taken *rec, strbuf *out)
{
	sb_add(out, "Records (the gauge's sigma(h4, t), 5 s at 500 Hz)\n");
	sb_add(out, "  label                tip m/s  peak MPa  truck\n");
	for (size_t i = 0; i < rec->n; i++) {
		const lab_reading *r = rec->r[i];

		sb_printf(out, "  %-20s", r->label);
		rp_cell(out, reading_get(r, "tip_speed", NAN), 8, 2);
		rp_cell(out, reading_get(r, "peak_mpa", NAN), 10, 2);
		sb_printf(out, "  %s, %s\n", reading_get(r, "record_ideal", 0) ? "ideal 1" : "real",
			  reading_get(r, "truck_no", 0) > 0 ? "put in" : "the bench's");
	}
	sb_add(out, "\n");
}

/* The relative standard error of parameter j of fit f, %. */
static double sd_pct(const lab_reading *f, int j)
{
	return 100 * six_of(f, "fit_sd_", j) / six_of(f, "fit_", j);
}

static double corr(const lab_reading *f, int i, int j)
{
	char name[40];

	snprintf(name, sizeof name, "fit_corr_%s_%s", forklift_six[i < j ? i : j],
		 forklift_six[i < j ? j : i]);
	return reading_get(f, name, NAN);
}

static void text_s_plot(const lab_reading *f, strbuf *out)
{
	const lab_trace *t = reading_trace(f, "fit");
	double *v, *x, *y, *b;
	size_t n;
	rp_series sr[2];
	rp_plot_spec sp = { .title = "  log10 S against the fit's slices",
			    .xlabel = "slice (a start's set-up or one iteration)",
			    .ylabel = "log10 S",
			    .height = 10 };

	if (!t || !t->nrows || t->ncols < 6)
		return;
	n = t->nrows;
	v = trace_values(t);
	x = xcalloc(n, sizeof *x);
	y = xcalloc(n, sizeof *y);
	b = xcalloc(n, sizeof *b);
	for (size_t k = 0; k < n; k++) {
		x[k] = v[k * 6];
		y[k] = v[k * 6 + 4] > 0 ? log10(v[k * 6 + 4]) : NAN;
		b[k] = v[k * 6 + 5] > 0 ? log10(v[k * 6 + 5]) : NAN;
	}
	sr[0] = (rp_series){ x, y, n, '.', "S on the window", RP_MARKS };
	sr[1] = (rp_series){ x, b, n, '+', "best S over the record", RP_MARKS };
	sp.series = sr;
	sp.nseries = 2;
	rp_plot(out, &sp);
	free(v);
	free(x);
	free(y);
	free(b);
}

static void text_fit(const lab_reading *f, strbuf *out)
{
	static const char *const units[FKF_NP] = { "N/m", "N/m", "N/m", "N*s/m", "N*s/m", "N*s/m" };
	int truck = reading_get(f, "truck_no", 0) > 0;
	double S0 = reading_get(f, "fit_S_start", NAN), S = reading_get(f, "fit_S", NAN);
	int best = (int)reading_get(f, "fit_best_start", 0);

	/* every line within the analysis pane's 78 columns */
	rp_wrapf(out, 78, 2,
		 "%s: the %s model%s, record %.0f; %.0f start%s of %.0f asked%s, %.0f "
		 "iterations; S %.5g -> %.5g MPa^2*s (%.3g times less)",
		 f->label, word_or(f, "fit_model", "?"),
		 strcmp(word_or(f, "fit_model", ""), "fe") ? "" : " (elastic mast)",
		 reading_get(f, "fit_record", NAN), reading_get(f, "fit_starts", NAN),
		 reading_get(f, "fit_starts", 0) == 1 ? "" : "s",
		 reading_get(f, "fit_starts_asked", NAN),
		 reading_get(f, "fit_stopped", 0) ? ", stopped" : "",
		 reading_get(f, "fit_iterations", NAN), S0, S, S0 / S);
	sb_printf(out, "  the best came from %s\n",
		  best ? "a further (random) start" : "the given start");
	sb_printf(out, "  param unit       start      fitted  std error    sd %%%s\n",
		  truck ? "      truck  error %" : "");
	for (int j = 0; j < FKF_NP; j++) {
		double p = six_of(f, "fit_", j), tv = six_of(f, "truck_", j);

		sb_printf(out, "  %-5s %-6s %10.4g  %10.5g  %9.3g %7.3g", forklift_six[j], units[j],
			  six_of(f, "fit_start_", j), p, six_of(f, "fit_sd_", j), sd_pct(f, j));
		if (truck)
			sb_printf(out, " %10.4g %8.3f", tv, 100 * (p - tv) / tv);
		sb_add(out, "\n");
	}
	sb_printf(out, "  q (the gauge's scale) %.4f\n", reading_get(f, "fit_q", NAN));
	sb_printf(out,
		  "  correlations k1-k2 %.2f, c1-c2 %.2f, k1-c1 %.2f, k2-c2 %.2f, k3-c3 %.2f\n",
		  corr(f, FKF_K1, FKF_K2), corr(f, FKF_C1, FKF_C2), corr(f, FKF_K1, FKF_C1),
		  corr(f, FKF_K2, FKF_C2), corr(f, FKF_K3, FKF_C3));
	{
		int bi = 0, bj = 1;

		for (int i = 0; i < FKF_NP; i++)
			for (int j = i + 1; j < FKF_NP; j++)
				if (fabs(corr(f, i, j)) > fabs(corr(f, bi, bj))) {
					bi = i;
					bj = j;
				}
		if (isfinite(corr(f, bi, bj)))
			sb_printf(out, "  the largest correlation: %s-%s %.2f\n", forklift_six[bi],
				  forklift_six[bj], corr(f, bi, bj));
	}
	text_s_plot(f, out);
	sb_add(out, "\n");
}

static void text_overlay(const lab_reading *r, strbuf *out)
{
	const lab_trace *t = reading_trace(r, "gauge");
	size_t n;
	double *v, *x, *e, *mdl;
	rp_series sr[2];
	char title[160];
	rp_plot_spec sp = {
		.title = title, .xlabel = "t, s", .ylabel = "sigma(h4), MPa", .height = 12
	};

	if (!t || t->ncols < 3)
		return;
	/* the first second: the mast's cycles are wide enough to see the phase */
	n = t->nrows < (size_t)FORKLIFT_RATE + 1 ? t->nrows : (size_t)FORKLIFT_RATE + 1;
	v = trace_values(t);
	x = xcalloc(n, sizeof *x);
	e = xcalloc(n, sizeof *e);
	mdl = xcalloc(n, sizeof *mdl);
	for (size_t k = 0; k < n; k++) {
		x[k] = v[k * 3];
		e[k] = v[k * 3 + 1];
		mdl[k] = v[k * 3 + 2];
	}
	snprintf(title, sizeof title, "%s: the %s model against record %.0f, S %.5g", r->label,
		 word_or(r, "sim_model", "?"), reading_get(r, "record_no", NAN),
		 reading_get(r, "S", NAN));
	sr[0] = (rp_series){ x, e, n, '.', "record", RP_TRACE };
	sr[1] = (rp_series){ x, mdl, n, '+', "model (q sigma)", RP_TRACE };
	sp.series = sr;
	sp.nseries = 2;
	rp_plot(out, &sp);
	sb_add(out, "\n");
	free(v);
	free(x);
	free(e);
	free(mdl);
}

static void text_sens(const lab_reading *r, strbuf *out)
{
	double S0 = reading_get(r, "sens_S0", NAN);
	char name[40];

	sb_printf(out, "%s: the %s model, record %.0f, S %.5g MPa^2*s at the values then\n",
		  r->label, word_or(r, "sens_model", "?"), reading_get(r, "sens_record", NAN), S0);
	sb_add(out, "  param        value     S at -20 %     S at +20 %   steepness\n");
	for (int j = 0; j < FKF_NP; j++) {
		double lo, hi;

		snprintf(name, sizeof name, "sens_%s_minus", forklift_six[j]);
		lo = reading_get(r, name, NAN);
		snprintf(name, sizeof name, "sens_%s_plus", forklift_six[j]);
		hi = reading_get(r, name, NAN);
		sb_printf(out, "  %-5s", forklift_six[j]);
		rp_cell(out, six_of(r, "sens_at_", j), 13, 0);
		sb_printf(out, " %14.5g %14.5g", lo, hi);
		/* how many times S0 the smaller rise is: 0 for a parameter S hardly sees */
		rp_cell(out, (fmin(lo, hi) - S0) / S0, 11, 3);
		sb_add(out, "\n");
	}
	sb_add(out,
	       "  (steepness: the smaller rise of S over S at the values, in units of that S)\n\n");
}

static void text_modes(const taken *fits, strbuf *out)
{
	sb_add(out, "Natural frequencies (undamped, Hz) at each fit's values\n");
	for (size_t i = 0; i < fits->n; i++) {
		const lab_reading *f = fits->r[i];
		double *rh, *eh;
		int N = fit_elements(f);
		size_t nr = freqs(f, 0, N, &rh), ne = freqs(f, 1, N, &eh);

		sb_printf(out, "  %s: rigid", f->label);
		for (size_t k = 0; k < nr; k++)
			sb_printf(out, " %.3f", rh[k]);
		sb_printf(out, "\n    fe, %d elements:", N);
		for (size_t k = 0; k < ne && k < 5; k++)
			sb_printf(out, " %.3f", eh[k]);
		if (ne > 5)
			sb_printf(out, " ... (%zu below 250 Hz)", ne);
		sb_add(out, "\n");
		if (nr && ne)
			sb_printf(out,
				  "    the elastic mast moves the lowest mode from %.3f to %.3f Hz "
				  "(%+.1f %%)\n",
				  rh[0], eh[0], 100 * (eh[0] - rh[0]) / rh[0]);
		free(rh);
		free(eh);
	}
	sb_add(out, "\n");
}

static void text_discussion(const taken *fits, strbuf *out)
{
	const lab_reading *f = NULL;

	/* the latest fit to a real truck's record says most; else the latest */
	for (int real = 1; real >= 0 && !f; real--)
		for (size_t i = fits->n; i-- > 0 && !f;)
			if (isfinite(reading_get(fits->r[i], "fit_sd_k3", NAN)) &&
			    (!real || reading_get(fits->r[i], "record_ideal", 1) == 0))
				f = fits->r[i];
	sb_add(out, "Discussion\n");
	if (f) {
		int order[FKF_NP];

		for (int j = 0; j < FKF_NP; j++)
			order[j] = j;
		/* by relative standard error, best first */
		for (int a = 1; a < FKF_NP; a++)
			for (int b = a; b > 0 && sd_pct(f, order[b]) < sd_pct(f, order[b - 1]);
			     b--) {
				int t = order[b];

				order[b] = order[b - 1];
				order[b - 1] = t;
			}
		rp_wrapf(out, 78, 2,
			 "- Identifiability (%s): from best to worst determined, %s %.2g %%, %s "
			 "%.2g %%, %s %.2g %%, %s %.2g %%, %s %.2g %%, %s %.2g %% (standard error "
			 "of each value). The gauge sits on the mast, whose rocking on the "
			 "cylinder dominates its record: what sets that mode's frequency and "
			 "decay is seen well; what moves the body on its tyres reaches the "
			 "gauge only through the small coupling of body and mast.",
			 f->label, forklift_six[order[0]], sd_pct(f, order[0]),
			 forklift_six[order[1]], sd_pct(f, order[1]), forklift_six[order[2]],
			 sd_pct(f, order[2]), forklift_six[order[3]], sd_pct(f, order[3]),
			 forklift_six[order[4]], sd_pct(f, order[4]), forklift_six[order[5]],
			 sd_pct(f, order[5]));
	} else {
		sb_add(out, "- No fit with standard errors yet: fit, then record.\n");
	}
	rp_wrapf(out, 78, 2,
		 "- The elastic mast: its bending adds compliance in series with the "
		 "cylinder, so the mast's mode falls below the rigid model's, and a rigid "
		 "fit takes that up with a softer k3; the gauge's stress is then the "
		 "beam's curvature, not the rigid mast's inertia load.");
	rp_wrapf(out, 78, 2,
		 "- With ideal 1 the truck is the model itself and S falls to the rounding "
		 "of the record; with the real truck its unmodelled effects (stiffening "
		 "tyres, lift-off, the cylinder's air, friction) and the gauge's noise "
		 "leave S well above zero.");
}

static void write_text(const taken *rec, const taken *sims, const taken *fits, const taken *sens,
		       strbuf *out)
{
	sb_add(out, "Forklift truck: identification of the tyres and the tilting cylinder\n\n");
	if (!rec->n) {
		sb_add(out, "No record in this session: bump 0.8 knocks the mast, then record.\n");
		return;
	}
	text_records(rec, out);
	if (fits->n) {
		sb_add(out, "Fits\n");
		for (size_t i = 0; i < fits->n; i++)
			text_fit(fits->r[i], out);
	}
	sb_add(out, "Stress overlays: the model against the record, the first second\n");
	for (size_t i = 0; i < sims->n; i++)
		text_overlay(sims->r[i], out);
	if (!sims->n)
		sb_add(out, "  none: simulate runs the model against the record, then record\n\n");
	if (sens->n) {
		sb_add(out, "Sensitivity: S with each value changed alone by -20 % and +20 %\n");
		for (size_t i = 0; i < sens->n; i++)
			text_sens(sens->r[i], out);
	}
	if (fits->n)
		text_modes(fits, out);
	text_discussion(fits, out);
}

/* ---- JSON ---- */

/* The six of prefix as an object under key, and q after them if q_name. */
static void json_six(json_writer *w, const char *key, const lab_reading *r, const char *prefix,
		     const char *q_name)
{
	jw_key(w, key);
	jw_obj(w);
	for (int j = 0; j < FKF_NP; j++)
		jw_knum(w, forklift_six[j], six_of(r, prefix, j));
	if (q_name)
		jw_knum(w, "q", reading_get(r, q_name, NAN));
	jw_obj_end(w);
}

static void json_modes(json_writer *w, const lab_reading *f, int elastic)
{
	double *hz;
	int N = fit_elements(f);
	size_t n = freqs(f, elastic, N, &hz);

	jw_obj(w);
	jw_kstr(w, "fit", f->label);
	jw_kstr(w, "model", elastic ? "fe" : "rigid");
	if (elastic)
		jw_kint(w, "elements", N);
	jw_key(w, "freq_hz");
	jw_arr(w);
	for (size_t k = 0; k < n; k++)
		jw_num(w, hz[k]);
	jw_arr_end(w);
	jw_obj_end(w);
	free(hz);
}

static void write_json(const taken *rec, const taken *fits, const taken *sens, strbuf *out)
{
	json_writer w;
	char name[40];

	jw_init(&w, out);
	jw_obj(&w);
	jw_kstr(&w, "lab", "forklift");
	jw_key(&w, "records");
	jw_arr(&w);
	for (size_t i = 0; i < rec->n; i++) {
		const lab_reading *r = rec->r[i];

		jw_obj(&w);
		jw_kstr(&w, "label", r->label);
		jw_kint(&w, "record", (long)reading_get(r, "record_no", 0));
		jw_knum(&w, "tip_speed", reading_get(r, "tip_speed", NAN));
		jw_knum(&w, "peak_mpa", reading_get(r, "peak_mpa", NAN));
		jw_kint(&w, "ideal", (long)reading_get(r, "record_ideal", 0));
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_key(&w, "fits");
	jw_arr(&w);
	for (size_t i = 0; i < fits->n; i++) {
		const lab_reading *f = fits->r[i];

		jw_obj(&w);
		jw_kstr(&w, "label", f->label);
		jw_kstr(&w, "model", word_or(f, "fit_model", "rigid"));
		jw_kint(&w, "elements", fit_elements(f));
		jw_kint(&w, "record", (long)reading_get(f, "fit_record", 0));
		json_six(&w, "start", f, "fit_start_", NULL);
		/* q beside the six: it is fitted with them */
		json_six(&w, "params", f, "fit_", "fit_q");
		json_six(&w, "std_error", f, "fit_sd_", NULL);
		jw_key(&w, "correlation");
		jw_obj(&w);
		for (int a = 0; a < FKF_NP; a++)
			for (int b = a + 1; b < FKF_NP; b++) {
				snprintf(name, sizeof name, "%s_%s", forklift_six[a],
					 forklift_six[b]);
				jw_knum(&w, name, corr(f, a, b));
			}
		jw_obj_end(&w);
		if (reading_get(f, "truck_no", 0) > 0)
			json_six(&w, "truck", f, "truck_", NULL);
		jw_knum(&w, "S_start", reading_get(f, "fit_S_start", NAN));
		jw_knum(&w, "S", reading_get(f, "fit_S", NAN));
		jw_kint(&w, "iterations", (long)reading_get(f, "fit_iterations", 0));
		jw_kint(&w, "starts", (long)reading_get(f, "fit_starts", 0));
		jw_kint(&w, "best_start", (long)reading_get(f, "fit_best_start", 0));
		jw_key(&w, "stopped");
		jw_num(&w, reading_get(f, "fit_stopped", 0));
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_key(&w, "modes");
	jw_arr(&w);
	for (size_t i = 0; i < fits->n; i++) {
		json_modes(&w, fits->r[i], 0);
		json_modes(&w, fits->r[i], 1);
	}
	jw_arr_end(&w);
	jw_key(&w, "sensitivity");
	jw_arr(&w);
	for (size_t i = 0; i < sens->n; i++) {
		const lab_reading *r = sens->r[i];

		for (int j = 0; j < FKF_NP; j++)
			for (int side = 0; side < 2; side++) {
				snprintf(name, sizeof name, "sens_%s_%s", forklift_six[j],
					 side ? "plus" : "minus");
				jw_obj(&w);
				jw_kstr(&w, "label", r->label);
				jw_kstr(&w, "param", forklift_six[j]);
				jw_knum(&w, "change", side ? FKF_SENS_CHANGE : -FKF_SENS_CHANGE);
				jw_knum(&w, "S", reading_get(r, name, NAN));
				jw_knum(&w, "S_at_values", reading_get(r, "sens_S0", NAN));
				jw_obj_end(&w);
			}
	}
	jw_arr_end(&w);
	jw_obj_end(&w);
	sb_add(out, "\n");
}

int forklift_analyze(const struct eng_session *s, int json, strbuf *out, char **cause)
{
	taken rec = { 0 }, sims = { 0 }, fits = { 0 }, sens = { 0 };

	(void)cause;
	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];

		take(&rec, r, "record_no");
		take(&sims, r, "sim_no");
		take(&fits, r, "fit_no");
		take(&sens, r, "sens_no");
	}
	if (json)
		write_json(&rec, &fits, &sens, out);
	else
		write_text(&rec, &sims, &fits, &sens, out);
	free(rec.r);
	free(sims.r);
	free(fits.r);
	free(sens.r);
	return 0;
}

/* A class's answers (labs/forklift_class.c) are the bench's own truck's,
 * so a fit counts only from a reading taken before any `truck` (truck_no
 * 0): a later reading may hold a fit of a typed truck, and which truck a
 * fit's record was of is not kept. The latest such elastic fit wins: a
 * student who fits again means the new one. */
int forklift_elastic_fit(const struct eng_session *s, int j, double *value, char **cause)
{
	int typed = 0;

	for (size_t i = s->nreadings; i-- > 0;) {
		const lab_reading *r = s->readings[i];
		double v = six_of(r, "fit_", j);

		if (!(reading_get(r, "fit_no", 0) > 0) || strcmp(word_or(r, "fit_model", ""), "fe"))
			continue;
		if (reading_get(r, "truck_no", 0) > 0) {
			typed = 1;
			continue;
		}
		if (!(v > 0)) /* a reading from a file, its field lost */
			continue;
		*value = v;
		return 0;
	}
	*cause = xasprintf(typed ? "the elastic fits recorded are after a truck was put in with "
				   "truck: fit the bench's own truck (the sheet's step 5)"
				 : "no elastic fit recorded: the sheet's step 5 (set model fe; set "
				   "elements 10; simulate; fit; record)");
	return -1;
}
