/*
 * labs/free_analysis.c - what the lab manual asks of the free-vibration
 * traces, done as a careful student does it with a rule and dividers:
 *
 *  - spring stiffness: least-squares line of load (N) against extension (m)
 *    from the static readings; K is its slope;
 *  - for every recorded trace: the peaks and troughs as labs/free_peaks.c
 *    reads them, the same ones the `peaks` command lists (lab_free.peaks);
 *  - the damped wavelength on the paper is the slope of extremum position
 *    against half-cycle number, which the reader fits; fd = v / s with the
 *    drum speed as set, as the student knows it; a trace the reader cannot
 *    read (too few swings, too few points a cycle) is a case that says why;
 *  - the log decrement is minus the slope of ln(peak-to-peak amplitude)
 *    against cycle number (peak-to-peak needs no rest line, which dry
 *    friction shifts), over all cycles and separately over the
 *    large-amplitude and small-amplitude halves.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "free.h"
#include "free_peaks.h"
#include "report.h"

#define G_ACC 9.81

int free_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

typedef struct spring_fit {
	int points;
	double K, r2;
} spring_fit;

typedef struct free_case {
	const char *label;
	double M, b, I, K, wn_theory;
	double wd, delta, zeta, wn, zeta_large, zeta_small;
	double cycles;
	const char *why;  /* when the trace could not be read */
	char remark[120]; /* read, but with something left out: say what */
} free_case;

static spring_fit fit_spring(const eng_session *s)
{
	spring_fit f = { 0, NAN, NAN };
	double *x = xcalloc(s->nreadings, sizeof *x), *y = xcalloc(s->nreadings, sizeof *y);
	double a, b;
	size_t n = 0;

	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		double load = reading_get(r, "load_kg", NAN), ext = reading_get(r, "ext_mm", NAN);

		/* A trace recorded with the hanger still loaded is a vibration
		 * case, not another point of the spring test. */
		if (isfinite(load) && isfinite(ext) && load > 0 && !reading_trace(r, "paper")) {
			x[n] = ext / 1000;
			y[n] = load * G_ACC;
			n++;
		}
	}
	f.points = (int)n;
	if (n >= 2 && rp_line_fit(x, y, n, &a, &b, &f.r2) == 0)
		f.K = b;
	free(x);
	free(y);
	return f;
}

static double zeta_of(double delta)
{
	return delta / sqrt(4 * M_PI * M_PI + delta * delta);
}

/* Log decrement from amplitudes a[i] at cycle numbers c[i]. */
static double decrement(const double *c, const double *a, size_t n)
{
	double *la, lc, slope;
	int rc;

	if (n < 2)
		return NAN;
	la = xmalloc(n * sizeof *la);
	for (size_t i = 0; i < n; i++)
		la[i] = log(a[i]);
	rc = rp_line_fit(c, la, n, &lc, &slope, NULL);
	free(la);
	return rc ? NAN : -slope;
}

/* The case's frequency and decrement from the peaks the reader gives,
 * which are the ones lab_free.peaks lists: the frequency from the paper a
 * half cycle, the decrement from each peak and the trough after it. */
static void read_trace(const lab_reading *r, const lab_trace *t, free_case *fc)
{
	double v = reading_get(r, "drum", NAN), steady = reading_get(r, "drum_steady_mm", 0);
	free_read fr;
	size_t na = 0;
	double *amp, *cyc;

	fc->cycles = 0;
	free_read_trace(r, t, &fr);
	if (fr.why) {
		fc->why = fr.why;
		return;
	}
	if (steady > 0)
		snprintf(fc->remark, sizeof fc->remark,
			 "the drum was still speeding up for the first %.0f mm: not used", steady);
	fc->wd = 2 * M_PI * v / (2 * fr.half_mm);
	/* Peak-to-peak amplitude of each peak with the trough after it. */
	amp = xmalloc(fr.n * sizeof *amp);
	cyc = xmalloc(fr.n * sizeof *cyc);
	for (size_t i = 0; i + 1 < fr.n; i++)
		if (fr.peaks[i].sign > 0 && fr.peaks[i + 1].sign < 0 &&
		    fr.peaks[i].cycle == fr.peaks[i + 1].cycle) {
			amp[na] = fr.peaks[i].y - fr.peaks[i + 1].y;
			cyc[na] = fr.peaks[i].cycle;
			na++;
		}
	if (na < 2) {
		fc->why = "fewer than two whole cycles";
		goto done;
	}
	fc->delta = decrement(cyc, amp, na);
	fc->zeta = zeta_of(fc->delta);
	fc->wn = fc->wd / sqrt(1 - fc->zeta * fc->zeta);
	fc->cycles = cyc[na - 1] - cyc[0];
	if (na >= 4) {
		size_t h = na / 2;

		fc->zeta_large = zeta_of(decrement(cyc, amp, h));
		fc->zeta_small = zeta_of(decrement(cyc + h, amp + h, na - h));
	}
done:
	free(amp);
	free(cyc);
	free(fr.peaks);
}

/* Which trace readings a later one of the same release stands for: a
 * student records again after the same release, and the later reading
 * holds the longer trace. One pass from the end with a set of the release
 * times seen, so the analysis stays linear in the number of readings. */
static unsigned char *superseded(const eng_session *s)
{
	unsigned char *later = xcalloc(s->nreadings + 1, 1);
	size_t cap = 16;
	double *set;
	unsigned char *used;

	while (cap < 2 * s->nreadings)
		cap *= 2;
	set = xmalloc(cap * sizeof *set);
	used = xcalloc(cap, 1);
	for (size_t i = s->nreadings; i-- > 0;) {
		const lab_reading *r = s->readings[i];
		double rt = reading_get(r, "release_t", NAN) + 0.0; /* -0 is 0 */
		uint64_t bits;
		size_t k;

		if (!isfinite(rt) || !reading_trace(r, "paper"))
			continue;
		memcpy(&bits, &rt, sizeof bits);
		bits ^= bits >> 29;
		bits *= 0xbf58476d1ce4e5b9u;
		bits ^= bits >> 32;
		for (k = (size_t)bits & (cap - 1); used[k] && set[k] != rt; k = (k + 1) & (cap - 1))
			;
		if (used[k])
			later[i] = 1;
		used[k] = 1;
		set[k] = rt;
	}
	free(set);
	free(used);
	return later;
}

static size_t gather(const eng_session *s, const spring_fit *sp, free_case **out)
{
	free_case *cs = NULL;
	size_t n = 0, cap = 0;
	unsigned char *later = superseded(s);

	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		const lab_trace *t = reading_trace(r, "paper");
		free_case fc = { 0 };
		double p[FREE_NPARAMS];

		if (!t || later[i])
			continue;
		fc.label = r->label;
		for (size_t k = 0; k < FREE_NPARAMS; k++)
			p[k] = reading_get(r, free_params[k].name, free_params[k].def);
		fc.M = p[FREE_M];
		fc.b = p[FREE_B];
		fc.I = p[FREE_MBAR] * p[FREE_L] * p[FREE_L] / 3 + p[FREE_M] * p[FREE_B] * p[FREE_B] +
		       p[FREE_MSTYLUS] * p[FREE_L] * p[FREE_L] +
		       p[FREE_MSPRING] * p[FREE_A] * p[FREE_A] / 3;
		/* The manual: K comes from the graph of the spring test. */
		fc.K = isfinite(sp->K) ? sp->K : p[FREE_K];
		fc.wn_theory = sqrt(fc.K * p[FREE_A] * p[FREE_A] / fc.I);
		fc.wd = fc.delta = fc.zeta = fc.wn = fc.zeta_large = fc.zeta_small = NAN;
		read_trace(r, t, &fc);
		if (n == cap) {
			cap = cap ? 2 * cap : 16;
			cs = xrealloc(cs, cap * sizeof *cs);
		}
		cs[n++] = fc;
	}
	free(later);
	*out = cs;
	return n;
}

static void write_json(const spring_fit *sp, const free_case *cs, size_t n, strbuf *out)
{
	json_writer w;

	jw_init(&w, out);
	jw_obj(&w);
	jw_kstr(&w, "lab", "free");
	if (sp->points > 0) {
		jw_key(&w, "spring");
		jw_obj(&w);
		jw_knum(&w, "K", sp->K);
		jw_kint(&w, "points", sp->points);
		jw_knum(&w, "r2", sp->r2);
		jw_obj_end(&w);
	}
	jw_key(&w, "cases");
	jw_arr(&w);
	for (size_t i = 0; i < n; i++) {
		const free_case *c = &cs[i];

		jw_obj(&w);
		jw_kstr(&w, "label", c->label);
		jw_knum(&w, "M", c->M);
		jw_knum(&w, "b", c->b);
		jw_knum(&w, "I", c->I);
		jw_knum(&w, "K", c->K);
		jw_knum(&w, "omega_n_theory", c->wn_theory);
		jw_knum(&w, "omega_d", c->wd);
		jw_knum(&w, "f_d", c->wd / (2 * M_PI));
		jw_knum(&w, "log_decrement", c->delta);
		jw_knum(&w, "zeta", c->zeta);
		jw_knum(&w, "omega_n", c->wn);
		jw_knum(&w, "difference_pct", 100 * (c->wn - c->wn_theory) / c->wn_theory);
		jw_knum(&w, "cycles", c->cycles);
		jw_knum(&w, "zeta_large_amplitude", c->zeta_large);
		jw_knum(&w, "zeta_small_amplitude", c->zeta_small);
		if (c->why)
			jw_kstr(&w, "note", c->why);
		if (c->remark[0])
			jw_kstr(&w, "remark", c->remark);
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_obj_end(&w);
}

static void write_text(const eng_session *s, const spring_fit *sp, const free_case *cs, size_t n,
		       strbuf *out)
{
	sb_add(out, "FREE VIBRATION: ANALYSIS OF THE READINGS\n\n");
	if (sp->points >= 2 && isfinite(sp->K))
		sb_printf(out, "Spring test: K = %.0f N/m, slope of load against extension through "
			       "%d points (r^2 = %.4f).\n\n",
			  sp->K, sp->points, sp->r2);
	else if (sp->points == 1)
		sb_add(out, "Spring test: one reading; a line needs two or more.\n\n");
	else
		sb_add(out, "Spring test: no readings (hang KG, then record); K as set is used.\n\n");
	if (n == 0) {
		sb_printf(out, "No traces yet: release MM, let the drum turn, then record. "
			       "(%zu readings in the session.)\n",
			  s->nreadings);
		return;
	}
	sb_add(out, "case          M     I       wn calc  fd     delta   nu      wn meas  diff\n");
	sb_add(out, "              kg    kg m^2  rad/s    Hz                     rad/s    %\n");
	for (size_t i = 0; i < n; i++) {
		const free_case *c = &cs[i];

		sb_printf(out, "%-12.12s", c->label);
		rp_cell(out, c->M, 5, 2);
		rp_cell(out, c->I, 8, 4);
		rp_cell(out, c->wn_theory, 8, 2);
		rp_cell(out, c->wd / (2 * M_PI), 7, 3);
		rp_cell(out, c->delta, 8, 4);
		rp_cell(out, c->zeta, 8, 4);
		rp_cell(out, c->wn, 8, 2);
		rp_cell(out, 100 * (c->wn - c->wn_theory) / c->wn_theory, 7, 1);
		sb_addc(out, '\n');
	}
	sb_add(out, "\nDamping ratio by amplitude (does nu depend on the size of the swing?)\n");
	sb_add(out, "case          cycles  nu large  nu small\n");
	for (size_t i = 0; i < n; i++) {
		const free_case *c = &cs[i];

		sb_printf(out, "%-12.12s", c->label);
		rp_cell(out, c->cycles, 8, 1);
		rp_cell(out, c->zeta_large, 10, 4);
		rp_cell(out, c->zeta_small, 10, 4);
		if (c->why)
			sb_printf(out, "   (%s)", c->why);
		else if (c->remark[0])
			sb_printf(out, "   (%s)", c->remark);
		sb_addc(out, '\n');
	}
	sb_add(out, "\nwn calc = sqrt(K a^2 / I); wn meas = wd / sqrt(1 - nu^2);\n"
		    "nu = delta / sqrt(4 pi^2 + delta^2); delta from peak-to-peak amplitudes.\n");
}

int free_spring_rate(const eng_session *s, double *K, char **cause)
{
	spring_fit sp = fit_spring(s);

	if (!isfinite(sp.K)) {
		*cause = xasprintf("the spring test needs at least two loads recorded (hang KG, "
				   "record); this session has %d",
				   sp.points);
		return -1;
	}
	*K = sp.K;
	return 0;
}

int free_case_values(const eng_session *s, double M, double *wn, double *nu, char **cause)
{
	spring_fit sp = fit_spring(s);
	free_case *cs;
	size_t n = gather(s, &sp, &cs), hit = n, seen = n;

	/* The last readable one: a student who took the case again means the
	 * later trace. */
	for (size_t i = 0; i < n; i++)
		if (cs[i].M == M) {
			seen = i;
			if (!cs[i].why && isfinite(cs[i].wn) && isfinite(cs[i].zeta))
				hit = i;
		}
	if (hit == n) {
		if (seen < n)
			*cause = xasprintf("no trace with M = %g kg could be read (%s)", M,
					   cs[seen].why ? cs[seen].why : "no peaks");
		else
			*cause = xasprintf("no trace with M = %g kg: set M %g; release 15; wait 6; "
					   "record",
					   M, M);
		free(cs);
		return -1;
	}
	*wn = cs[hit].wn;
	*nu = cs[hit].zeta;
	free(cs);
	return 0;
}

int free_analyze(const struct eng_session *s, int json, strbuf *out, char **cause)
{
	spring_fit sp = fit_spring(s);
	free_case *cs;
	size_t n = gather(s, &sp, &cs);

	(void)cause;
	if (json)
		write_json(&sp, cs, n, out);
	else
		write_text(s, &sp, cs, n, out);
	free(cs);
	return 0;
}
