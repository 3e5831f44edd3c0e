/*
 * labs/modal_analysis.c - the modal bench's analysis of a session's
 * readings (labs/modal.md, "Analysis"; the reading format in labs/modal.h):
 *
 *  - the modal table of the latest lowlevel reading, each mode against the
 *    true one of the reading's parameters (the eigen-solution of M and K,
 *    the nearest in frequency), and how well the rigid or support mode is
 *    determined (the lines across its half-power band);
 *  - its MMIF (the smallest eigenvalue per line), the dips found in it, and
 *    the appropriated force vectors;
 *  - each burst reading's fit against the truth: k_r = m_r omega_r^2, c_r
 *    the modal damping, the direct cubic knl (phi_2r - phi_3r)^4 (knl
 *    phi_1r^4 in the harmonic case);
 *  - the validate readings' errors, and the FRF overlays
 *    (labs/modal_analysis_plot.c);
 *  - a discussion line for each of the seed's findings (A1-A4, B1, B2) the
 *    readings cover, and none for the rest.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "modal_analysis_plot.h"
#include "modal_frf.h"
#include "report.h"

#define MA_FEW_LINES 2.0   /* a half-power band over fewer lines: poorly determined */
#define MA_STILL     0.005 /* a fitted k or c that moves less than this has not moved */
#define MA_DIP_BELOW 0.5   /* an MMIF dip goes below this */
#define MA_DIP_GUARD 4     /* lines: one dip a mode, against the estimate's ripple */
/* a direct cubic below this share of knl: the mode barely bends the spring */
#define MA_CUBIC_SMALL 1e-6

typedef struct ma_term {
	int nm, modes[2], powers[2];
	double coef;
	char name[32];
} ma_term;

typedef struct ma_fit {
	char label[64];
	double p[MODAL_NPARAMS];
	int mode, ok, kept;
	const char *why, *rigid;
	double m, c, k, res;
	size_t nterms;
	ma_term term[MF_MAX_TERMS];
	int cubic; /* the direct cubic's index in term, -1 none */
	double m_true, k_true, c_true, cubic_true;
} ma_fit;

typedef struct ma_val {
	char label[64];
	double frf_error, time_error;
	int kept, kase;
	const char *rigid;
	const lab_reading *r;
} ma_val;

typedef struct ma_result {
	size_t nlow, nfit, nval;
	ma_low *low; /* every lowlevel reading, in order */
	ma_fit *fit;
	ma_val *val;
	ma_mmif mmif;
} ma_result;

static const char *ma_choice(size_t k, double v)
{
	const lab_param *p = &modal_params[k];
	size_t nc = 0;

	while (p->choices[nc])
		nc++;
	return v >= 0 && v < (double)nc && v == floor(v) ? p->choices[(size_t)v] : "?";
}

/* A reading's parameters, a choice from its word; the default when absent. */
static void ma_params(const lab_reading *r, double *p)
{
	for (size_t k = 0; k < MODAL_NPARAMS; k++) {
		const lab_param *q = &modal_params[k];
		const char *w = q->kind == LAB_CHOICE ? reading_word(r, q->name) : NULL;

		p[k] = reading_get(r, q->name, q->def);
		for (size_t c = 0; w && q->choices[c]; c++)
			if (strcmp(w, q->choices[c]) == 0)
				p[k] = (double)c;
	}
}

static void ma_truth_of(const double *p, ma_truth *t)
{
	char *cause = NULL;

	t->ok = modal_struct_build(p, &t->s, &cause) == 0 &&
		modal_modes_solve(&t->s, &t->md, &cause) == 0;
	free(cause);
}

static void ma_label(const eng_session *s, size_t i, char *buf, size_t size)
{
	const char *l = s->readings[i]->label;

	if (l && *l)
		snprintf(buf, size, "%s", l);
	else
		snprintf(buf, size, "reading %zu", i + 1);
}

/* Mode k's field what ("hz": mode<k>_hz), and mass j's of it when j > 0
 * ("phi": mode<k>_phi<j>). */
static double ma_get(const lab_reading *r, int k, const char *what, int j)
{
	char key[48];

	if (j > 0)
		snprintf(key, sizeof key, "mode%d_%s%d", k, what, j);
	else
		snprintf(key, sizeof key, "mode%d_%s", k, what);
	return reading_get(r, key, NAN);
}

static void ma_lowlevel(const eng_session *s, size_t i, ma_low *lo)
{
	const lab_reading *r = s->readings[i];
	int found = (int)reading_get(r, "modes_found", 0);

	memset(lo, 0, sizeof *lo);
	lo->r = r;
	ma_label(s, i, lo->label, sizeof lo->label);
	ma_params(r, lo->p);
	ma_truth_of(lo->p, &lo->t);
	lo->n = lo->p[MODAL_CASE] == MODAL_HARMONIC ? 2 : 3;
	/* a mode not found (the support mode) has no fields and the others
	 * keep their numbers: the rows run to modes_listed */
	found = (int)reading_get(r, "modes_listed", found);
	lo->nm = found < 0 ? 0 : found > MODAL_MAXDOF ? MODAL_MAXDOF : found;
	for (int k = 0; k < lo->nm; k++) {
		ma_mode *q = &lo->mode[k];
		double best = INFINITY;

		q->hz = ma_get(r, k + 1, "hz", 0);
		q->zeta = ma_get(r, k + 1, "zeta", 0);
		q->m = ma_get(r, k + 1, "m", 0);
		q->lines = ma_get(r, k + 1, "lines", 0);
		for (int j = 0; j < lo->n; j++) {
			q->phi[j] = ma_get(r, k + 1, "phi", j + 1);
			q->force[j] = ma_get(r, k + 1, "force", j + 1);
		}
		q->truth = -1;
		for (int t = 0; lo->t.ok && t < lo->t.md.n; t++) {
			double d = fabs(q->hz - lo->t.md.freq_hz[t]);

			if (d < best)
				best = d, q->truth = t;
		}
	}
}

/* "p2^3", "p1^2 p2": the modes and powers; 0, or -1 when not so spelt. */
static int ma_parse_term(const char *w, ma_term *t)
{
	const char *p = w;

	t->nm = 0;
	if (!p)
		return -1;
	while (*p) {
		char *e;
		long mode, pw = 1;

		while (*p == ' ')
			p++;
		if (!*p)
			break;
		if (*p != 'p' || t->nm == 2)
			return -1;
		mode = strtol(p + 1, &e, 10);
		if (e == p + 1 || mode < 1 || mode > MODAL_MAXDOF)
			return -1;
		p = e;
		if (*p == '^') {
			pw = strtol(p + 1, &e, 10);
			if (e == p + 1 || pw < 1 || pw > 3)
				return -1;
			p = e;
		}
		if (*p && *p != ' ')
			return -1;
		t->modes[t->nm] = (int)mode;
		t->powers[t->nm++] = (int)pw;
	}
	return t->nm ? 0 : -1;
}

/* Mode q's fit (1-based) in burst reading i: its fields fit<q>_... */
static void ma_burst(const eng_session *s, size_t i, int q, ma_fit *f)
{
	const lab_reading *r = s->readings[i];
	ma_truth t;
	size_t nt;
	char key[64];

#define KEY(what) (snprintf(key, sizeof key, "fit%d_%s", q, (what)), key)
	memset(f, 0, sizeof *f);
	ma_label(s, i, f->label, sizeof f->label);
	ma_params(r, f->p);
	f->mode = q;
	f->ok = reading_get(r, KEY("ok"), 0) == 1;
	f->why = reading_word(r, KEY("why"));
	f->kept = (int)reading_get(r, "modes_kept", f->p[MODAL_MODES]);
	f->rigid = ma_choice(MODAL_RIGID, f->p[MODAL_RIGID]);
	f->m = reading_get(r, KEY("m"), NAN);
	f->c = f->ok ? reading_get(r, KEY("c"), NAN) : NAN;
	f->k = f->ok ? reading_get(r, KEY("k"), NAN) : NAN;
	f->res = f->ok ? reading_get(r, KEY("residual"), NAN) : NAN;
	nt = (size_t)fmax(0, reading_get(r, KEY("nterms"), 0));
#undef KEY
	f->cubic = -1;
	for (size_t j = 0; f->ok && j < nt && f->nterms < MF_MAX_TERMS; j++) {
		ma_term *qt = &f->term[f->nterms];
		const char *w;

		snprintf(key, sizeof key, "fit%d_term%zu", q, j + 1);
		w = reading_word(r, key);
		if (!w || ma_parse_term(w, qt) != 0)
			continue;
		snprintf(qt->name, sizeof qt->name, "%s", w);
		snprintf(key, sizeof key, "fit%d_term%zu_coef", q, j + 1);
		qt->coef = reading_get(r, key, NAN);
		if (qt->nm == 1 && qt->modes[0] == f->mode && qt->powers[0] == 3)
			f->cubic = (int)f->nterms;
		f->nterms++;
	}
	f->k_true = f->c_true = f->cubic_true = NAN;
	ma_truth_of(f->p, &t);
	if (t.ok && f->mode >= 1 && f->mode <= t.md.n) {
		int z = f->mode - 1;
		double d =
		    t.s.kase == MODAL_HARMONIC ? t.md.phi[0][z] : t.md.phi[1][z] - t.md.phi[2][z];

		f->m_true = t.md.m[z];
		f->k_true = t.md.m[z] * t.md.omega[z] * t.md.omega[z];
		f->c_true = t.md.c[z];
		f->cubic_true = t.s.knl * pow(d, 4);
	}
}

static void ma_validate(const eng_session *s, size_t i, ma_val *v)
{
	const lab_reading *r = s->readings[i];
	double p[MODAL_NPARAMS];

	ma_label(s, i, v->label, sizeof v->label);
	ma_params(r, p);
	v->r = r;
	v->frf_error = reading_get(r, "frf_error", NAN);
	v->time_error = reading_get(r, "time_error", NAN);
	v->kept = (int)reading_get(r, "modes_kept", p[MODAL_MODES]);
	v->rigid = ma_choice(MODAL_RIGID, p[MODAL_RIGID]);
	v->kase = (int)p[MODAL_CASE];
}

/* The latest lowlevel reading's MMIF trace: its first eigenvalue column, and
 * the dips (frf_dips on the lines, the frequency interpolated). */
/* The mode found at a dip: the one within 2 % of its frequency (1-based),
 * 0 none. */
static int ma_dip_mode(const ma_low *lo, double hz)
{
	for (int k = 0; k < lo->nm; k++)
		if (isfinite(lo->mode[k].hz) && fabs(lo->mode[k].hz - hz) <= 0.02 * hz)
			return k + 1;
	return 0;
}

static void ma_mmif_of(const ma_low *lo, ma_mmif *mm)
{
	const lab_trace *t = reading_trace(lo->r, "mmif");
	size_t line[MA_MAX_DIPS];
	double at[MA_MAX_DIPS];
	int cf = -1, cv = -1;

	memset(mm, 0, sizeof *mm);
	if (!t)
		return;
	for (size_t k = 0; k < t->ncols; k++) {
		if (strcmp(t->cols[k], "freq_hz") == 0)
			cf = (int)k;
		if (strcmp(t->cols[k], "mmif1") == 0)
			cv = (int)k;
	}
	if (cf < 0 || cv < 0 || t->nrows < 3)
		return;
	mm->n = t->nrows;
	mm->f = xcalloc(mm->n, sizeof *mm->f);
	mm->v = xcalloc(mm->n, sizeof *mm->v);
	trace_column(t, (size_t)cf, mm->f);
	trace_column(t, (size_t)cv, mm->v);
	mm->ndips =
	    frf_dips(mm->v, 1, 0, mm->n - 1, MA_DIP_BELOW, MA_DIP_GUARD, line, at, MA_MAX_DIPS);
	for (size_t d = 0; d < mm->ndips; d++) {
		size_t k = line[d];
		double fr = at[d] - (double)k,
		       step = fr >= 0 ? mm->f[k + 1] - mm->f[k] : mm->f[k] - mm->f[k - 1];

		mm->dip_hz[d] = mm->f[k] + fr * step;
		mm->dip_v[d] = mm->v[k];
	}
}

static void ma_build(const eng_session *s, ma_result *res)
{
	res->low = xcalloc(s->nreadings + 1, sizeof *res->low);
	res->fit = xcalloc(MODAL_MAXDOF * s->nreadings + 1, sizeof *res->fit);
	res->val = xcalloc(s->nreadings + 1, sizeof *res->val);
	for (size_t i = 0; i < s->nreadings; i++) {
		const char *kind = reading_word(s->readings[i], "kind");

		if (!kind)
			continue;
		if (strcmp(kind, "lowlevel") == 0)
			ma_lowlevel(s, i, &res->low[res->nlow++]);
		else if (strcmp(kind, "burst") == 0) {
			/* a fit for each mode the burst reading holds one of */
			for (int q = 1; q <= MODAL_MAXDOF; q++) {
				char key[24];

				snprintf(key, sizeof key, "fit%d_ok", q);
				if (reading_field(s->readings[i], key))
					ma_burst(s, i, q, &res->fit[res->nfit++]);
			}
		} else if (strcmp(kind, "validate") == 0)
			ma_validate(s, i, &res->val[res->nval++]);
	}
	if (res->nlow)
		ma_mmif_of(&res->low[res->nlow - 1], &res->mmif);
}

static void ma_free(ma_result *res)
{
	free(res->low);
	free(res->fit);
	free(res->val);
	free(res->mmif.f);
	free(res->mmif.v);
}

/* ------------------------------------------------------------------ JSON */

static void ma_json(const ma_result *res, strbuf *out)
{
	const ma_low *lo = res->nlow ? &res->low[res->nlow - 1] : NULL;
	json_writer w;

	jw_init(&w, out);
	jw_obj(&w);
	jw_kstr(&w, "lab", "modal");
	jw_key(&w, "modes");
	jw_arr(&w);
	for (int k = 0; lo && k < lo->nm; k++) {
		jw_obj(&w);
		jw_kint(&w, "mode", k + 1);
		jw_knum(&w, "freq_hz", lo->mode[k].hz);
		jw_knum(&w, "zeta", lo->mode[k].zeta);
		jw_key(&w, "shape");
		jw_arr(&w);
		for (int j = 0; j < lo->n; j++)
			jw_num(&w, lo->mode[k].phi[j]);
		jw_arr_end(&w);
		jw_knum(&w, "m", lo->mode[k].m);
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_key(&w, "mmif");
	jw_obj(&w);
	jw_key(&w, "freq_hz");
	jw_arr(&w);
	for (size_t i = 0; i < res->mmif.n; i++)
		jw_num(&w, res->mmif.f[i]);
	jw_arr_end(&w);
	jw_key(&w, "value");
	jw_arr(&w);
	for (size_t i = 0; i < res->mmif.n; i++)
		jw_num(&w, res->mmif.v[i]);
	jw_arr_end(&w);
	jw_key(&w, "dips_hz");
	jw_arr(&w);
	for (size_t i = 0; i < res->mmif.ndips; i++)
		jw_num(&w, res->mmif.dip_hz[i]);
	jw_arr_end(&w);
	jw_obj_end(&w);
	jw_key(&w, "fits");
	jw_arr(&w);
	for (size_t i = 0; i < res->nfit; i++) {
		const ma_fit *f = &res->fit[i];

		jw_obj(&w);
		jw_kstr(&w, "label", f->label);
		jw_kint(&w, "mode", f->mode);
		jw_knum(&w, "m", f->m);
		jw_knum(&w, "c", f->c);
		jw_knum(&w, "k", f->k);
		jw_key(&w, "terms");
		jw_arr(&w);
		for (size_t j = 0; j < f->nterms; j++) {
			jw_obj(&w);
			jw_key(&w, "modes");
			jw_arr(&w);
			for (int q = 0; q < f->term[j].nm; q++)
				jw_int(&w, f->term[j].modes[q]);
			jw_arr_end(&w);
			jw_key(&w, "powers");
			jw_arr(&w);
			for (int q = 0; q < f->term[j].nm; q++)
				jw_int(&w, f->term[j].powers[q]);
			jw_arr_end(&w);
			jw_knum(&w, "coef", f->term[j].coef);
			jw_obj_end(&w);
		}
		jw_arr_end(&w);
		jw_knum(&w, "residual", f->res);
		jw_kint(&w, "modes_kept", f->kept);
		jw_kstr(&w, "rigid", f->rigid);
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_key(&w, "validation");
	jw_arr(&w);
	for (size_t i = 0; i < res->nval; i++) {
		jw_obj(&w);
		jw_kstr(&w, "label", res->val[i].label);
		jw_knum(&w, "frf_error", res->val[i].frf_error);
		jw_knum(&w, "time_error", res->val[i].time_error);
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_obj_end(&w);
}

/* ------------------------------------------------------------------ text */

/* 100 (a / b - 1), NAN when b is 0 or either is not a number. */
static double ma_pct(double a, double b)
{
	return b != 0 && isfinite(a) && isfinite(b) ? 100 * (a / b - 1) : NAN;
}

static double ma_mac(const double *a, const double *b, int n)
{
	double ab = 0, aa = 0, bb = 0;

	for (int i = 0; i < n; i++)
		ab += a[i] * b[i], aa += a[i] * a[i], bb += b[i] * b[i];
	return aa > 0 && bb > 0 ? ab * ab / (aa * bb) : NAN;
}

static void ma_true_shape(const ma_low *lo, int t, double *phi)
{
	for (int j = 0; j < lo->n; j++)
		phi[j] = lo->t.md.phi[j][t];
}

static void ma_text_table(const ma_low *lo, strbuf *out)
{
	const char *ex = reading_word(lo->r, "excitation");

	/* a stepped sine has neither averages nor a coherence */
	if (ex && strcmp(ex, "stepped") == 0)
		rp_wrapf(out, MA_COLUMNS, 0,
			 "Modal table (%s: case %s, stepped test, %g s, lines %.4g Hz apart). "
			 "True: the eigen-solution of the reading's M and K.",
			 lo->label, ma_choice(MODAL_CASE, lo->p[MODAL_CASE]),
			 reading_get(lo->r, "test_s", NAN), reading_get(lo->r, "df_hz", NAN));
	else
		rp_wrapf(out, MA_COLUMNS, 0,
			 "Modal table (%s: case %s, %s test, %g s, %g averages, lines %.4g Hz "
			 "apart; least coherence %.4f). True: the eigen-solution of the "
			 "reading's M and K.",
			 lo->label, ma_choice(MODAL_CASE, lo->p[MODAL_CASE]), ex ? ex : "?",
			 reading_get(lo->r, "test_s", NAN), reading_get(lo->r, "nseg", NAN),
			 reading_get(lo->r, "df_hz", NAN), reading_get(lo->r, "coh_min", NAN));
	if (lo->nm == 0) {
		sb_add(out, "  No mode found.\n\n");
		return;
	}
	sb_add(out, " mode    f Hz    true  err %  zeta %   true  err %   m kg   true  err %"
		    " lines\n");
	for (int k = 0; k < lo->nm; k++) {
		const ma_mode *q = &lo->mode[k];
		int t = q->truth;
		double fh = t >= 0 ? lo->t.md.freq_hz[t] : NAN,
		       zt = t >= 0 ? lo->t.md.zeta[t] : NAN;
		double mt = t >= 0 ? lo->t.md.m[t] : NAN;

		sb_printf(out, " %4d", k + 1);
		rp_cell(out, q->hz, 8, 4);
		rp_cell(out, fh, 8, 4);
		rp_cell(out, ma_pct(q->hz, fh), 7, 2);
		rp_cell(out, 100 * q->zeta, 8, 3);
		rp_cell(out, 100 * zt, 7, 3);
		rp_cell(out, ma_pct(q->zeta, zt), 7, 2);
		rp_cell(out, q->m, 7, 3);
		rp_cell(out, mt, 7, 3);
		rp_cell(out, ma_pct(q->m, mt), 7, 2);
		rp_cell(out, q->lines, 6, 1);
		sb_addc(out, '\n');
	}
	sb_add(out, " mode  shape (largest +1)          true shape                 MAC\n");
	for (int k = 0; k < lo->nm; k++) {
		const ma_mode *q = &lo->mode[k];
		double tp[MODAL_MAXDOF] = { NAN, NAN, NAN };

		if (q->truth >= 0)
			ma_true_shape(lo, q->truth, tp);
		sb_printf(out, " %4d  ", k + 1);
		for (int j = 0; j < MODAL_MAXDOF; j++)
			rp_cell(out, j < lo->n ? q->phi[j] : NAN, 8, 4);
		sb_add(out, "   ");
		for (int j = 0; j < MODAL_MAXDOF; j++)
			rp_cell(out, j < lo->n ? tp[j] : NAN, 8, 4);
		rp_cell(out, q->truth >= 0 ? ma_mac(q->phi, tp, lo->n) : NAN, 10, 6);
		sb_addc(out, '\n');
	}
}

/* How well the rigid or support mode is determined: its lines. */
static void ma_text_rigid_lines(const ma_low *lo, strbuf *out)
{
	const char *what;

	if (!lo->t.ok || !lo->t.s.rigid)
		return;
	what = lo->t.s.kase == MODAL_SUPPORTED ? "support" : "rigid-body";
	for (int k = 0; k < lo->nm; k++) {
		const ma_mode *q = &lo->mode[k];

		if (q->truth != 0)
			continue;
		if (q->lines < MA_FEW_LINES)
			rp_wrapf(out, MA_COLUMNS, 2,
				 "The %s mode (mode %d) is poorly determined: its half-power band "
				 "spans %.2f lines, fewer than %.0f, so its frequency and damping "
				 "rest on a line or two; a longer test (finer lines) resolves it.",
				 what, k + 1, q->lines, MA_FEW_LINES);
		else
			rp_wrapf(out, MA_COLUMNS, 2,
				 "The %s mode (mode %d) spans %.1f lines of its half-power band: "
				 "resolved, its frequency %+.2f %% and damping %+.1f %% from the "
				 "truth.",
				 what, k + 1, q->lines, ma_pct(q->hz, lo->t.md.freq_hz[0]),
				 ma_pct(q->zeta, lo->t.md.zeta[0]));
		return;
	}
	rp_wrapf(out, MA_COLUMNS, 2,
		 "The %s mode (%.3f Hz in the eigen-solution) was not found: too low for "
		 "the test's lines, shakers and accelerometers.",
		 what, lo->t.md.freq_hz[0]);
}

static void ma_text_mmif(const ma_result *res, const ma_low *lo, strbuf *out)
{
	if (res->mmif.n) {
		ma_plot_mmif(&res->mmif, out);
		strbuf d;

		sb_init(&d);
		for (size_t i = 0; i < res->mmif.ndips; i++) {
			int r = ma_dip_mode(lo, res->mmif.dip_hz[i]);

			sb_printf(&d, " %.4f Hz (%.3f", res->mmif.dip_hz[i], res->mmif.dip_v[i]);
			if (r > 0)
				sb_printf(&d, ", mode %d", r);
			sb_addc(&d, ')');
		}
		if (res->mmif.ndips)
			rp_wrapf(out, MA_COLUMNS, 2,
				 "MMIF dips:%s; a dip with no mode is where the minimising "
				 "force moves next to nothing.",
				 d.s);
		else
			sb_add(out, "  MMIF dips: none below 0.5\n");
		sb_free(&d);
	}
	if (!lo->nm)
		return;
	sb_add(out, "  Appropriated force vectors (largest +1):\n");
	for (int k = 0; k < lo->nm; k++) {
		sb_printf(out, "    mode %d:", k + 1);
		for (int j = 0; j < lo->n; j++)
			rp_cell(out, lo->mode[k].force[j], 9, 4);
		sb_addc(out, '\n');
	}
	sb_addc(out, '\n');
}

/* A mode that barely bends the cubic spring (the support mode: its masses
 * move together) has a direct cubic no decay can measure: knl times the
 * fourth power of a difference of some 1e-3. Its % error says nothing. */
static int ma_cubic_negligible(const ma_fit *f)
{
	return !(fabs(f->cubic_true) > MA_CUBIC_SMALL * f->p[MODAL_KNL]);
}

static void ma_text_fit(const ma_fit *f, strbuf *out)
{
	sb_printf(out, "  %s: mode %d, %d mode%s kept, rigid %s, case %s\n", f->label, f->mode,
		  f->kept, f->kept == 1 ? "" : "s", f->rigid,
		  ma_choice(MODAL_CASE, f->p[MODAL_CASE]));
	if (!f->ok) {
		rp_wrapf(out, MA_COLUMNS, 4, "No fit: %s.",
			 f->why ? f->why : "the reading says it failed");
		return;
	}
	sb_printf(out, "    m_r %.6g kg (known), true %.6g, %+.3f %%; residual %.4g N rms\n", f->m,
		  f->m_true, ma_pct(f->m, f->m_true), f->res);
	sb_printf(out, "    k_r %.6g N/m, true %.6g, %+.3f %%\n", f->k, f->k_true,
		  ma_pct(f->k, f->k_true));
	sb_printf(out, "    c_r %.6g N s/m, true %.6g, %+.3f %%\n", f->c, f->c_true,
		  ma_pct(f->c, f->c_true));
	/* a decay has no force in it: what it gives is each coefficient over
	 * m_r, and the low-level test's m_r scales them all */
	if (isfinite(f->m_true) && f->m_true > 0 && f->m > 0) {
		sb_printf(out, "    per unit m_r: k_r %+.3f %%, c_r %+.3f %%",
			  ma_pct(f->k / f->m, f->k_true / f->m_true),
			  ma_pct(f->c / f->m, f->c_true / f->m_true));
		if (f->cubic >= 0 && !ma_cubic_negligible(f))
			sb_printf(out, ", direct cubic %+.3f %%",
				  ma_pct(f->term[f->cubic].coef / f->m, f->cubic_true / f->m_true));
		sb_addc(out, '\n');
	}
	for (size_t j = 0; j < f->nterms; j++) {
		sb_printf(out, "    %-10s %.6g", f->term[j].name, f->term[j].coef);
		if ((int)j == f->cubic && ma_cubic_negligible(f))
			sb_printf(out,
				  " N/m^3, direct cubic, true %.3g: the mode barely bends the "
				  "cubic spring",
				  f->cubic_true);
		else if ((int)j == f->cubic)
			sb_printf(out, " N/m^3, direct cubic, true %.6g, %+.3f %%", f->cubic_true,
				  ma_pct(f->term[j].coef, f->cubic_true));
		sb_addc(out, '\n');
	}
}

static void ma_text_validation(const ma_result *res, strbuf *out)
{
	if (!res->nval)
		return;
	sb_add(out, "Validation (relative rms errors)\n"
		    "  reading              case       rigid        kept  frf_error  time_error\n");
	for (size_t i = 0; i < res->nval; i++) {
		const ma_val *v = &res->val[i];

		sb_printf(out, "  %-20.20s %-10s %-12s %4d", v->label,
			  ma_choice(MODAL_CASE, v->kase), v->rigid, v->kept);
		rp_cell(out, v->frf_error, 11, 4);
		rp_cell(out, v->time_error, 12, 4);
		sb_addc(out, '\n');
	}
	sb_addc(out, '\n');
	for (size_t i = 0; i < res->nval; i++)
		ma_plot_validate(res->val[i].r, res->val[i].label, out);
}

/* The latest lowlevel reading of case kase, NULL none. */
static const ma_low *ma_low_of(const ma_result *res, int kase)
{
	for (size_t i = res->nlow; i-- > 0;)
		if ((int)res->low[i].p[MODAL_CASE] == kase)
			return &res->low[i];
	return NULL;
}

static void ma_disc_a1(const ma_result *res, strbuf *out)
{
	const ma_low *ff = ma_low_of(res, MODAL_FREEFREE), *sp = ma_low_of(res, MODAL_SUPPORTED);
	strbuf t;

	if (!ff || !sp)
		return;
	sb_init(&t);
	/* each flexible mode of the supported test against the free-free
	 * test's mode nearest to it */
	for (int k = 0; k < sp->nm; k++) {
		int best = -1;
		double d = INFINITY;

		if (sp->mode[k].truth == 0)
			continue;
		for (int j = 0; j < ff->nm; j++)
			if (ff->mode[j].truth != 0 && fabs(ff->mode[j].hz - sp->mode[k].hz) < d)
				d = fabs(ff->mode[j].hz - sp->mode[k].hz), best = j;
		if (best < 0)
			continue;
		sb_printf(&t, "%s %.4f Hz free-free, %.4f Hz supported (%+.2f %%), MAC %.5f",
			  t.len ? ";" : "", ff->mode[best].hz, sp->mode[k].hz,
			  ma_pct(sp->mode[k].hz, ff->mode[best].hz),
			  ma_mac(ff->mode[best].phi, sp->mode[k].phi, 3));
	}
	if (t.len)
		rp_wrapf(out, MA_COLUMNS, 2,
			 "- A1 (free-free against supported, %s and %s): the flexible modes "
			 "barely move:%s.",
			 ff->label, sp->label, t.s);
	sb_free(&t);
}

static void ma_disc_a2(const ma_result *res, strbuf *out)
{
	const ma_low *lo = NULL;

	/* the support mode: free-free's rigid mode is at 0 Hz, read from the
	 * mass line, and has no frequency to find */
	for (size_t i = res->nlow; i-- > 0 && !lo;)
		if (res->low[i].t.ok && res->low[i].t.s.rigid &&
		    res->low[i].t.s.kase == MODAL_SUPPORTED)
			lo = &res->low[i];
	if (!lo)
		return;
	for (int k = 0; k < lo->nm; k++) {
		const ma_mode *q = &lo->mode[k];

		if (q->truth != 0)
			continue;
		rp_wrapf(out, MA_COLUMNS, 2,
			 "- A2 (the rigid mode identified, %s): found at %.4f Hz against %.4f Hz "
			 "(%+.2f %%), damping %+.1f %% off, over %.2f lines: %s.",
			 lo->label, q->hz, lo->t.md.freq_hz[0], ma_pct(q->hz, lo->t.md.freq_hz[0]),
			 ma_pct(q->zeta, lo->t.md.zeta[0]), q->lines,
			 q->lines < MA_FEW_LINES ? "hard to determine, as the seed says"
						 : "resolved by this test's lines");
		return;
	}
	rp_wrapf(out, MA_COLUMNS, 2,
		 "- A2 (the rigid mode identified, %s): not found at all (%.4f Hz in the "
		 "eigen-solution): low frequency, noise and the instruments' limits hide it.",
		 lo->label, lo->t.md.freq_hz[0]);
}

/* The least frf_error among validate readings with rigid treatment rb on a
 * case with a rigid or support mode; NAN none. */
static double ma_val_err(const ma_result *res, const char *rb, const char **label)
{
	double best = NAN;

	for (size_t i = 0; i < res->nval; i++) {
		const ma_val *v = &res->val[i];

		if ((v->kase == MODAL_FREEFREE || v->kase == MODAL_SUPPORTED) &&
		    strcmp(v->rigid, rb) == 0 && isfinite(v->frf_error) &&
		    !(v->frf_error >= best)) {
			best = v->frf_error;
			*label = v->label;
		}
	}
	return best;
}

static void ma_disc_a34(const ma_result *res, strbuf *out)
{
	static const char *const rb[] = { "identify", "neglect", "mass", "masssupport" };
	const char *lb[4] = { 0 };
	double e[4];
	int others = 0, best = -1;

	for (int k = 0; k < 4; k++) {
		e[k] = ma_val_err(res, rb[k], &lb[k]);
		if (isfinite(e[k]) && (best < 0 || e[k] < e[best]))
			best = k;
	}
	others = isfinite(e[0]) || isfinite(e[2]) || isfinite(e[3]);
	if (isfinite(e[1]) && others)
		rp_wrapf(out, MA_COLUMNS, 2,
			 "- A3 (the rigid mode neglected, %s): FRF error %.4f against %.4f with "
			 "it %s: %s.",
			 lb[1], e[1], e[best == 1 ? 0 : best], best == 1 ? "kept" : rb[best],
			 best == 1 ? "neglecting it did no harm here, against the seed"
				   : "the response level is spoilt across the band, not only "
				     "near 0 Hz");
	/* A4 is about the rigid peak, which the validations' band leaves out:
	 * judged on the synthesis from the last supported low-level test's
	 * table, the validations' errors given beside */
	if (isfinite(e[2]) && isfinite(e[3])) {
		const ma_low *lo = NULL;
		double at[4], hz;

		for (size_t i = res->nlow; i-- > 0 && !lo;)
			if (res->low[i].t.ok && res->low[i].t.s.kase == MODAL_SUPPORTED)
				lo = &res->low[i];
		if (lo && ma_rigid_at(lo, at, &hz) == 0)
			rp_wrapf(
			    out, MA_COLUMNS, 2,
			    "- A4 (mass substitution, %s and %s; FRF error %.4f mass only, %.4f "
			    "with K_rb): at the %.3f Hz support mode |A_11| is %.4g with every "
			    "mode, %.4g with the mass alone, %.4g with K_rb: %s.",
			    lb[2], lb[3], e[2], e[3], hz, at[0], at[2], at[3],
			    fabs(at[3] - at[0]) < fabs(at[2] - at[0])
				? "the mass alone levels off lower at the rigid peak, and adding "
				  "K_rb restores the level there"
				: "adding K_rb did not bring the peak closer than the mass alone");
		else
			rp_wrapf(
			    out, MA_COLUMNS, 2,
			    "- A4 (mass substitution, %s and %s): FRF error %.4f mass only, %.4f "
			    "with K_rb, away from the rigid peak.",
			    lb[2], lb[3], e[2], e[3]);
	}
}

/* One B1 line for the fits made with the cubic written as cubic (spring or
 * modal): for each mode fitted with different modes kept on one case, how
 * far k_r and c_r moved from the most kept to the fewest. */
static void ma_disc_b1_for(const ma_result *res, int cubic, strbuf *out)
{
	strbuf t;
	int moved = 0, any = 0;

	sb_init(&t);
	for (int mode = 1; mode <= MODAL_MAXDOF; mode++) {
		const ma_fit *a = NULL, *b = NULL;
		double dk, dc, da;

		/* the first fit of the mode with a later one of the same case and
		 * cubic that kept fewer modes: the fewest such */
		for (size_t i = 0; i < res->nfit && !b; i++) {
			a = &res->fit[i];
			if (!a->ok || a->mode != mode || (int)a->p[MODAL_CUBIC] != cubic)
				continue;
			for (size_t j = i + 1; j < res->nfit; j++) {
				const ma_fit *c = &res->fit[j];

				if (c->ok && c->mode == mode && c->kept < a->kept &&
				    (int)c->p[MODAL_CUBIC] == cubic &&
				    c->p[MODAL_CASE] == a->p[MODAL_CASE] &&
				    (!b || c->kept < b->kept))
					b = c;
			}
		}
		if (!b)
			continue;
		dk = ma_pct(b->k, a->k);
		dc = ma_pct(b->c, a->c);
		/* the cubic's coupling shows in the nonlinear terms first: the
		 * direct cubic moves where k and c barely do */
		da = a->cubic >= 0 && b->cubic >= 0 && !ma_cubic_negligible(a)
			 ? ma_pct(b->term[b->cubic].coef, a->term[a->cubic].coef)
			 : NAN;
		moved |= !(fabs(dk) < 100 * MA_STILL && fabs(dc) < 100 * MA_STILL &&
			   !(fabs(da) >= 100 * MA_STILL));
		sb_printf(&t, "%s mode %d (%s, %d kept, against %s, %d) k_r %+.3f %%, c_r %+.3f %%",
			  any ? ";" : "", mode, a->label, a->kept, b->label, b->kept, dk, dc);
		if (isfinite(da))
			sb_printf(&t, ", direct cubic %+.3f %%", da);
		any = 1;
	}
	if (any)
		rp_wrapf(out, MA_COLUMNS, 2, "- B1 (a mode left out, the cubic %s):%s: %s.",
			 cubic == MODAL_CUBIC_MODAL ? "in modal space" : "spring", t.s,
			 moved ? "the kept modes' parameters move (modal coupling, or imperfect "
				 "appropriation)"
			       : "the kept modes' parameters do not move (perfect appropriation, "
				 "no coupling)");
	sb_free(&t);
}

static void ma_disc_b1(const ma_result *res, strbuf *out)
{
	ma_disc_b1_for(res, MODAL_CUBIC_SPRING, out);
	ma_disc_b1_for(res, MODAL_CUBIC_MODAL, out);
}

/* The error of a mode-1 fit of the harmonic case that peaks at 3:1: its
 * damping's. The energy mode 2 draws at 3 w1 through the cubic is taken
 * from mode 1 out of phase with its motion, and a fit without mode 2 books
 * it as mode 1's damping; the direct cubic's bias changes sign through the
 * resonance, so it is smallest near 3:1, not largest
 * (labs/modal.md, "Decisions"). %. */
static double ma_b2_err(const ma_fit *f)
{
	/* over m_r: each detune has a low-level test of its own, whose modal
	 * mass scales c and k alike */
	return ma_pct(f->c / f->m, f->c_true / f->m_true);
}

static void ma_disc_b2(const ma_result *res, strbuf *out)
{
	const ma_fit *worst = NULL;
	double detunes[64];
	size_t nd = 0;
	strbuf t;

	sb_init(&t);
	for (size_t i = 0; i < res->nfit; i++) {
		const ma_fit *f = &res->fit[i];
		size_t d;
		ma_truth tr;

		if (!f->ok || f->p[MODAL_CASE] != MODAL_HARMONIC || f->mode != 1 || f->kept != 1)
			continue;
		for (d = 0; d < nd && detunes[d] != f->p[MODAL_DETUNE]; d++)
			;
		if (d < nd || nd == sizeof detunes / sizeof *detunes)
			continue;
		detunes[nd++] = f->p[MODAL_DETUNE];
		ma_truth_of(f->p, &tr);
		sb_printf(&t, "%s detune %+g (f2/f1 %.3f): c %+.3f %%, k %+.4f %%, cubic %+.3f %%",
			  t.len ? ";" : "", f->p[MODAL_DETUNE],
			  tr.ok ? tr.md.freq_hz[1] / tr.md.freq_hz[0] : NAN, ma_b2_err(f),
			  ma_pct(f->k / f->m, f->k_true / f->m_true),
			  f->cubic >= 0
			      ? ma_pct(f->term[f->cubic].coef / f->m, f->cubic_true / f->m_true)
			      : NAN);
		if (!worst || fabs(ma_b2_err(f)) > fabs(ma_b2_err(worst)))
			worst = f;
	}
	if (nd >= 2)
		rp_wrapf(out, MA_COLUMNS, 2,
			 "- B2 (harmonic case, mode 2 ignored, mode 1 at %zu detunes, errors "
			 "over m_r):%s. Mode 1's damping error is largest at detune %+g%s.",
			 nd, t.s, worst->p[MODAL_DETUNE],
			 worst->p[MODAL_DETUNE] == 0 ? ", exactly 3:1, as the seed finds"
						     : ", not at exactly 3:1");
	sb_free(&t);
}

static void ma_text(const ma_result *res, strbuf *out)
{
	const ma_low *lo = res->nlow ? &res->low[res->nlow - 1] : NULL;

	sb_add(out, "MODAL BENCH: ANALYSIS OF THE READINGS\n\n");
	if (!res->nlow && !res->nfit && !res->nval) {
		rp_wrap(out,
			"No modal readings yet: run the low-level test first (random 0.05 64; "
			"then record), then a burst of each mode (burst 2 8; record) and a "
			"validation (validate 32; record). help sheet gives the whole "
			"procedure.",
			MA_COLUMNS, 0);
		return;
	}
	if (lo) {
		ma_text_table(lo, out);
		ma_text_rigid_lines(lo, out);
		sb_addc(out, '\n');
		ma_text_mmif(res, lo, out);
	} else {
		sb_add(out,
		       "No low-level test recorded: no modal table (random, then record).\n\n");
	}
	if (res->nfit) {
		sb_add(out, "Fits (NL-RDM, eq (5) in modal space, against the truth)\n");
		for (size_t i = 0; i < res->nfit; i++)
			ma_text_fit(&res->fit[i], out);
		sb_addc(out, '\n');
	}
	ma_text_validation(res, out);
	if (lo)
		ma_plot_rigid(lo, out);
	sb_add(out, "Discussion (the seed's findings these readings cover)\n");
	ma_disc_a1(res, out);
	ma_disc_a2(res, out);
	ma_disc_a34(res, out);
	ma_disc_b1(res, out);
	ma_disc_b2(res, out);
}

int modal_analyze(const struct eng_session *s, int json, strbuf *out, char **cause)
{
	ma_result res = { 0 };
	gsl_error_handler_t *old = gsl_set_error_handler_off();

	(void)cause;
	ma_build(s, &res);
	if (json)
		ma_json(&res, out);
	else
		ma_text(&res, out);
	ma_free(&res);
	gsl_set_error_handler(old);
	return 0;
}
