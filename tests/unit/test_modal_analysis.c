/*
 * tests/unit/test_modal_analysis.c - labs/modal_analysis.c on sessions built
 * here, reading by reading, in the format of labs/modal.h.
 *
 * The true modes are worked out here in closed form, never by the bench's
 * eigen-solver: the supported chain with m1 = m3 and k12 = k23 splits into
 * an antisymmetric mode [1, 0, -1] at (k + ks)/m and two symmetric modes
 * [a, b, a], the roots of m m2 L^2 - (2 k m + (k + ks) m2) L + 2 k ks = 0;
 * the damping follows labs/modal.md, "Model" (beta from the structure's own
 * springs at the first flexible mode, the supports' dashpots added). The
 * harmonic case is the 2-DOF quadratic. The "measured" values put in the
 * readings are the true ones times known errors, so the analysis's true
 * values and % errors are checked against numbers only this file knows.
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "../labs/modal.h"
#include "bench_check.h"

static const lab_ops test_lab = {
	.id = "modal",
	.title = "modal (analysis test)",
	.ready = 1,
	.params = modal_params,
	.nparams = MODAL_NPARAMS,
};

typedef struct truth {
	int n, nm;
	double hz[3], zeta[3], m[3], k[3], c[3], phi[3][3]; /* phi[mode][mass] */
} truth;

static void norm_shape(double *v, int n)
{
	int big = 0;

	/* the largest |component| +1, the lowest-numbered mass's on a tie */
	for (int i = 1; i < n; i++)
		if (fabs(v[i]) > fabs(v[big]) + 1e-12)
			big = i;
	double d = v[big];

	for (int i = 0; i < n; i++)
		v[i] /= d;
}

/* The supported chain: m1 = m3 = m, k12 = k23 = k. */
static truth supported(double m, double m2, double k, double ks, double cs, double zeta)
{
	truth t = { .n = 3, .nm = 3 };
	double a = m * m2, b = -(2 * k * m + (k + ks) * m2), c = 2 * k * ks;
	double lam[3], ksph[3], beta;

	lam[0] = (-b - sqrt(b * b - 4 * a * c)) / (2 * a);
	lam[1] = (k + ks) / m;
	lam[2] = (-b + sqrt(b * b - 4 * a * c)) / (2 * a);
	for (int r = 0; r < 3; r += 2) {
		double ratio = (k + ks - lam[r] * m) / k; /* b / a */

		t.phi[r][0] = t.phi[r][2] = 1;
		t.phi[r][1] = ratio;
		norm_shape(t.phi[r], 3);
	}
	t.phi[1][0] = 1, t.phi[1][1] = 0, t.phi[1][2] = -1;
	for (int r = 0; r < 3; r++) {
		double *p = t.phi[r];

		t.m[r] = m * p[0] * p[0] + m2 * p[1] * p[1] + m * p[2] * p[2];
		t.k[r] = lam[r] * t.m[r];
		t.hz[r] = sqrt(lam[r]) / (2 * M_PI);
		ksph[r] = k * pow(p[0] - p[1], 2) + k * pow(p[1] - p[2], 2);
	}
	beta = 2 * zeta * sqrt(lam[1]) * t.m[1] / ksph[1];
	for (int r = 0; r < 3; r++) {
		t.c[r] =
		    beta * ksph[r] + cs * (t.phi[r][0] * t.phi[r][0] + t.phi[r][2] * t.phi[r][2]);
		t.zeta[r] = t.c[r] / (2 * t.m[r] * sqrt(lam[r]));
	}
	return t;
}

/* The harmonic case: unit masses, k1 to ground, k2 (1 + detune) between. */
static truth harmonic(double k1, double k2)
{
	truth t = { .n = 2, .nm = 2 };
	double tr = k1 + 2 * k2, det = k1 * k2;

	for (int r = 0; r < 2; r++) {
		double lam = (tr + (r ? 1 : -1) * sqrt(tr * tr - 4 * det)) / 2;

		t.phi[r][0] = 1;
		t.phi[r][1] = (k1 + k2 - lam) / k2;
		norm_shape(t.phi[r], 2);
		t.m[r] = t.phi[r][0] * t.phi[r][0] + t.phi[r][1] * t.phi[r][1];
		t.k[r] = lam * t.m[r];
		t.hz[r] = sqrt(lam) / (2 * M_PI);
		/* the harmonic case's damping gives zeta (0.02, the default) at
		 * both modes (labs/modal.md, "Model") */
		t.c[r] = 2 * 0.02 * sqrt(lam) * t.m[r];
	}
	return t;
}

static void put_params(lab_reading *rd, const double *p, const char *kind)
{
	for (size_t k = 0; k < MODAL_NPARAMS; k++) {
		const lab_param *q = &modal_params[k];

		if (q->kind == LAB_CHOICE)
			reading_text(rd, q->name, q->choices[(size_t)p[k]]);
		else
			reading_num(rd, q->name, p[k]);
	}
	reading_text(rd, "kind", kind);
}

static void defaults(double *p)
{
	for (size_t k = 0; k < MODAL_NPARAMS; k++)
		p[k] = modal_params[k].def;
}

/* The chain of these tests, off the defaults. */
#define CM   1.3
#define CM2  0.8
#define CK   2000.0
#define CKS  20.0
#define CCS  0.2
#define CZ   0.03
#define CKNL 3e6

static void chain_params(double *p, int kase)
{
	defaults(p);
	p[MODAL_CASE] = kase;
	p[MODAL_M1] = p[MODAL_M3] = CM;
	p[MODAL_M2] = CM2;
	p[MODAL_K12] = p[MODAL_K23] = CK;
	p[MODAL_KS] = CKS;
	p[MODAL_CS] = CCS;
	p[MODAL_ZETA] = CZ;
	p[MODAL_KNL] = CKNL;
}

static const double ef[3] = { 0.04, 0.002, -0.001 }, ez[3] = { 0.3, -0.02, 0.01 },
		    em[3] = { 0.01, -0.005, 0.003 };
#define MMIF_DF 0.0625
/* dips in the MMIF where no mode is (the first extra_dips of these Hz,
 * clear of the test structures' modes), as a stretch where the minimising
 * force moves nothing gives: 0 none */
static int extra_dips;
static const double extra_hz[] = { 2.5, 3.5, 4.5, 16.5, 18.5 };

/* A lowlevel reading of t, each value off by the errors above; the MMIF
 * with a dip at each measured frequency. */
static void add_lowlevel(eng_session *s, const double *p, const truth *t, double rb_lines,
			 int with_rb)
{
	lab_reading *rd = reading_new((long)s->nreadings * 1000, "lowlevel");
	const char *cols[] = { "freq_hz", "mmif1", "mmif2", "mmif3" };
	lab_trace *tr = trace_new("mmif", 4, cols);
	char key[32];
	int found = 0;

	put_params(rd, p, "lowlevel");
	reading_text(rd, "excitation", "random");
	reading_num(rd, "test_s", 64);
	reading_num(rd, "nseg", 7);
	reading_num(rd, "df_hz", MMIF_DF);
	reading_num(rd, "coh_min", 0.97);
	for (int r = with_rb ? 0 : 1; r < t->nm; r++) {
		found++;
		snprintf(key, sizeof key, "mode%d_hz", found);
		reading_num(rd, key, t->hz[r] * (1 + ef[r]));
		snprintf(key, sizeof key, "mode%d_zeta", found);
		reading_num(rd, key, t->zeta[r] * (1 + ez[r]));
		snprintf(key, sizeof key, "mode%d_m", found);
		reading_num(rd, key, t->m[r] * (1 + em[r]));
		snprintf(key, sizeof key, "mode%d_lines", found);
		reading_num(rd, key, r == 0 ? rb_lines : 12);
		for (int i = 0; i < t->n; i++) {
			snprintf(key, sizeof key, "mode%d_phi%d", found, i + 1);
			reading_num(rd, key, t->phi[r][i]);
			snprintf(key, sizeof key, "mode%d_force%d", found, i + 1);
			reading_num(rd, key, t->phi[r][i] * (i == 1 ? 0.5 : 1));
		}
	}
	reading_num(rd, "modes_found", found);
	for (int j = 1; j < 320; j++) {
		double f = j * MMIF_DF, v = 1, row[4];

		for (int r = with_rb ? 0 : 1; r < t->nm; r++)
			v -= 0.97 * exp(-pow((f - t->hz[r] * (1 + ef[r])) / 0.2, 2));
		/* deeper than any mode's, so that the modes' would be crowded
		 * out were the dips counted against the modes */
		for (int e = 0; e < extra_dips; e++)
			v -= 0.999 * exp(-pow((f - extra_hz[e]) / 0.2, 2));
		row[0] = f, row[1] = fmax(v, 0.001), row[2] = 1, row[3] = 1;
		trace_push(tr, row);
	}
	reading_add_trace(rd, tr);
	session_add_reading(s, rd);
}

typedef struct term_in {
	const char *name;
	double coef;
} term_in;

static void add_burst(eng_session *s, const double *p, int mode, int kept, int ok, double m,
		      double k, double c, const term_in *terms, int nterms)
{
	lab_reading *rd = reading_new((long)s->nreadings * 1000, "");
	char key[32], label[32];

	snprintf(label, sizeof label, "burst %d", mode);
	free(rd->label);
	rd->label = xstrdup(label);
	put_params(rd, p, "burst");
	reading_num(rd, "mode", mode);
	/* the burst's own mode's fit, in its fields fit<mode>_... (a burst
	 * reading holds one for each mode with a decay; one is enough here) */
#define KEY(what) (snprintf(key, sizeof key, "fit%d_%s", mode, (what)), key)
	reading_num(rd, KEY("ok"), ok);
	if (!ok)
		reading_text(rd, KEY("why"), "the term p2^2 p3 cannot be identified");
	reading_num(rd, "modes_kept", kept);
	reading_num(rd, KEY("m"), m);
	reading_num(rd, KEY("k"), k);
	reading_num(rd, KEY("c"), c);
	reading_num(rd, KEY("residual"), 0.0123);
	reading_num(rd, KEY("rel"), 0.01);
	reading_num(rd, KEY("nterms"), nterms);
#undef KEY
	for (int j = 0; j < nterms; j++) {
		snprintf(key, sizeof key, "fit%d_term%d", mode, j + 1);
		reading_text(rd, key, terms[j].name);
		snprintf(key, sizeof key, "fit%d_term%d_coef", mode, j + 1);
		reading_num(rd, key, terms[j].coef);
	}
	session_add_reading(s, rd);
}

static void add_validate(eng_session *s, const double *p, int rigid, double frf, double tim)
{
	lab_reading *rd = reading_new((long)s->nreadings * 1000, "validate");
	const char *cols[] = { "freq_hz", "meas11", "model11", "meas22", "model22" };
	lab_trace *tr = trace_new("validate", 5, cols);
	double q[MODAL_NPARAMS];

	memcpy(q, p, sizeof q);
	q[MODAL_RIGID] = rigid;
	put_params(rd, q, "validate");
	reading_num(rd, "val_s", 32);
	reading_num(rd, "frf_error", frf);
	reading_num(rd, "time_error", tim);
	reading_num(rd, "modes_kept", 3);
	for (int j = 1; j < 100; j++) {
		double f = 0.2 * j, row[5] = { f, 1 + 1 / f, 1.1 + 1 / f, 2, 2.1 };

		trace_push(tr, row);
	}
	reading_add_trace(rd, tr);
	session_add_reading(s, rd);
}

/* The text with each wrapped line joined to the one before (a newline and
 * the indent after it made one space), so that a phrase is found wherever
 * the wrap fell. The tables' rows keep their columns: only the spaces at a
 * line's start go. */
static char *flat(char *txt)
{
	char *o = txt;

	for (const char *p = txt; *p;) {
		if (*p == '\n') {
			while (*p == '\n' || *p == ' ')
				p++;
			*o++ = ' ';
			continue;
		}
		*o++ = *p++;
	}
	*o = '\0';
	return txt;
}

static char *text_of(const eng_session *s)
{
	return run_analysis(modal_analyze, "modal_analyze", s, 0);
}

static char *json_of(const eng_session *s)
{
	return run_analysis(modal_analyze, "modal_analyze", s, 1);
}

/* The numbers of the JSON array after "key":[ (the n-th such key). */
static size_t jarr(const char *json, const char *key, int n, double *v, size_t max)
{
	char pat[64];
	const char *p = json;
	size_t k = 0;

	snprintf(pat, sizeof pat, "\"%s\":[", key);
	for (int i = 0; i <= n; i++) {
		p = strstr(p, pat);
		if (!p)
			return 0;
		p += strlen(pat);
	}
	while (*p && *p != ']' && k < max) {
		char *e;

		v[k++] = strtod(p, &e);
		p = *e == ',' ? e + 1 : e;
	}
	return k;
}

/* The number after the first "what" in text, NAN when absent. */
static double after(const char *text, const char *what)
{
	const char *p = strstr(text, what);

	return p ? strtod(p + strlen(what), NULL) : NAN;
}

static int near(double a, double b, double rel)
{
	return fabs(a - b) <= rel * fabs(b);
}

static void test_empty(void)
{
	eng_session *s = session_new(&test_lab, 1);
	lab_reading *rd = reading_new(0, "state");
	double p[MODAL_NPARAMS];
	char *t, *j;

	defaults(p);
	put_params(rd, p, "state");
	session_add_reading(s, rd);
	t = text_of(s);
	j = json_of(s);
	check(strstr(t, "No modal readings yet") && strstr(t, "random"),
	      "no modal readings: the analysis says to run the random test first");
	check(strstr(j, "\"modes\":[]") && strstr(j, "\"fits\":[]") &&
		  strstr(j, "\"validation\":[]") && strstr(j, "\"dips_hz\":[]"),
	      "no modal readings: the JSON's arrays are empty");
	free(t);
	free(j);
	session_free(s);
}

static void test_table_and_fit(void)
{
	eng_session *s = session_new(&test_lab, 1);
	double p[MODAL_NPARAMS], v[400], pat;
	truth t = supported(CM, CM2, CK, CKS, CCS, CZ);
	term_in terms[2] = { { "p2^3", CKNL * 1.01 }, { "p2^2 p3", 1234.5 } };
	char *txt, *js, row[128], buf[64];
	size_t nd;

	chain_params(p, MODAL_SUPPORTED);
	add_lowlevel(s, p, &t, 1.2, 1);
	add_burst(s, p, 2, 3, 1, t.m[1], t.k[1] * 1.003, t.c[1] * 0.98, terms, 2);
	add_burst(s, p, 3, 3, 0, t.m[2], NAN, NAN, NULL, 0);
	txt = text_of(s);
	js = json_of(s);

	/* the table: measured, true (closed form), % error, for f, zeta, m */
	for (int r = 0; r < 3; r++) {
		snprintf(row, sizeof row, "%8.4f%8.4f%7.2f", t.hz[r] * (1 + ef[r]), t.hz[r],
			 100 * ef[r]);
		check(strstr(txt, row) != NULL, "mode %d's row has f, the true f and %+.1f %% (%s)",
		      r + 1, 100 * ef[r], row);
		snprintf(row, sizeof row, "%8.3f%7.3f%7.2f", 100 * t.zeta[r] * (1 + ez[r]),
			 100 * t.zeta[r], 100 * ez[r]);
		check(strstr(txt, row) != NULL, "mode %d's row has zeta against the truth (%s)",
		      r + 1, row);
		snprintf(row, sizeof row, "%7.3f%7.3f%7.2f", t.m[r] * (1 + em[r]), t.m[r],
			 100 * em[r]);
		check(strstr(txt, row) != NULL, "mode %d's row has m against the truth (%s)", r + 1,
		      row);
	}
	check(longest_line(txt) <= 78, "no line past 78 columns (%zu)", longest_line(txt));
	flat(txt);
	check(strstr(txt, "poorly determined") && strstr(txt, "spans 1.20 lines"),
	      "the support mode over 1.2 lines is said to be poorly determined");

	/* the fit against k_r = m_r w_r^2, c_r and knl (phi_22 - phi_32)^4 = knl */
	snprintf(row, sizeof row, "k_r %.6g N/m, true ", t.k[1] * 1.003);
	check(near(after(txt, row), t.k[1], 2e-6), "k_r's true value is m_r w_r^2 = %.6g (%g)",
	      t.k[1], after(txt, row));
	check(strstr(txt, "+0.300 %") != NULL, "k_r's error is +0.300 %%");
	snprintf(row, sizeof row, "c_r %.6g N s/m, true ", t.c[1] * 0.98);
	check(near(after(txt, row), t.c[1], 2e-6),
	      "c_r's true value is the modal damping %.6g (%g)", t.c[1], after(txt, row));
	check(strstr(txt, "-2.000 %") != NULL, "c_r's error is -2.000 %%");
	check(near(after(txt, "direct cubic, true "), CKNL, 2e-6) && strstr(txt, "+1.000 %"),
	      "the direct cubic's truth is knl (phi_22 - phi_32)^4 = knl, its error +1 %%");
	check(strstr(txt, "No fit: the term p2^2 p3 cannot be identified.") != NULL,
	      "a failed fit says why");

	/* the JSON, against what was put in */
	for (int r = 0; r < 3; r++) {
		double sh[3];

		check(near(jnum(js, "freq_hz", r), t.hz[r] * (1 + ef[r]), 1e-9) &&
			  near(jnum(js, "zeta", r), t.zeta[r] * (1 + ez[r]), 1e-9) &&
			  near(jnum(js, "m", r), t.m[r] * (1 + em[r]), 1e-9),
		      "JSON mode %d: freq_hz, zeta, m as read", r + 1);
		check(jarr(js, "shape", r, sh, 3) == 3 && fabs(sh[0] - t.phi[r][0]) < 1e-9 &&
			  fabs(sh[1] - t.phi[r][1]) < 1e-9 && fabs(sh[2] - t.phi[r][2]) < 1e-9,
		      "JSON mode %d: the shape as read", r + 1);
	}
	check(near(jnum(js, "k", 0), t.k[1] * 1.003, 1e-9) &&
		  near(jnum(js, "c", 0), t.c[1] * 0.98, 1e-9) &&
		  near(jnum(js, "m", 3), t.m[1], 1e-9) && jnum(js, "residual", 0) == 0.0123 &&
		  jnum(js, "modes_kept", 0) == 3 && jnum(js, "mode", 3) == 2,
	      "JSON fit 1: mode, m, c, k, residual, modes_kept as read");
	/* "modes" 0 is the modal table's */
	check(jarr(js, "modes", 1, v, 4) == 1 && v[0] == 2 && jarr(js, "powers", 0, v, 4) == 1 &&
		  v[0] == 3 && near(jnum(js, "coef", 0), CKNL * 1.01, 1e-9),
	      "JSON fit 1's first term: modes [2], powers [3], its coefficient");
	check(jarr(js, "modes", 2, v, 4) == 2 && v[0] == 2 && v[1] == 3 &&
		  jarr(js, "powers", 1, v, 4) == 2 && v[0] == 2 && v[1] == 1 &&
		  jnum(js, "coef", 1) == 1234.5,
	      "JSON fit 1's cross term p2^2 p3: modes [2, 3], powers [2, 1]");
	check(strcmp(jstr(js, "rigid", 0, buf, sizeof buf), "identify") == 0 &&
		  strcmp(jstr(js, "label", 0, buf, sizeof buf), "burst 2") == 0,
	      "JSON fit 1: label and rigid");
	check(isnan(jnum(js, "k", 1)) && strstr(js, "\"terms\":[],") && jnum(js, "mode", 4) == 3,
	      "JSON fit 2, failed: k null, no terms");
	check(strcmp(jstr(js, "lab", 0, buf, sizeof buf), "modal") == 0, "JSON lab is modal");

	/* the MMIF: the value column, and a dip within a line of each mode */
	nd = jarr(js, "value", 0, v, 400);
	check(
	    nd == 319 &&
		near(v[0],
		     fmax(0.001, 1 - 0.97 * exp(-pow((MMIF_DF - t.hz[0] * (1 + ef[0])) / 0.2, 2)) -
				     0.97 * exp(-pow((MMIF_DF - t.hz[1] * (1 + ef[1])) / 0.2, 2)) -
				     0.97 * exp(-pow((MMIF_DF - t.hz[2] * (1 + ef[2])) / 0.2, 2))),
		     1e-9),
	    "JSON mmif.value is the smallest eigenvalue column, every line (%zu)", nd);
	nd = jarr(js, "dips_hz", 0, v, 8);
	check(nd == 3, "three dips found (%zu)", nd);
	for (size_t d = 0; d < nd && d < 3; d++)
		check(fabs(v[d] - t.hz[d] * (1 + ef[d])) < MMIF_DF,
		      "dip %zu at %.4f Hz, within a line of %.4f", d + 1, v[d],
		      t.hz[d] * (1 + ef[d]));
	pat = 0;
	for (size_t d = 0; d < 3; d++) {
		snprintf(row, sizeof row, " %.4f Hz (", nd > d ? v[d] : NAN);
		pat += strstr(txt, row) != NULL;
	}
	check(pat == 3 && strstr(txt, "V = a dip"),
	      "the text lists the dips and the plot marks them");
	check(strstr(txt, "mode 2:   1.0000   0.0000  -1.0000") != NULL,
	      "the appropriated force of mode 2 is listed");
	free(txt);
	free(js);
	session_free(s);
}

/* |A_11| at f from the table the test put in: all modes, without mode 1,
 * mode 1 as 1/M_rb, as the mass on the supports. */
static void synth(const truth *t, double f, double *a)
{
	double w = 2 * M_PI * f, mrb = 2 * CM + CM2, krb = 2 * CKS, crb = 2 * CCS;
	double complex flex = 0, rb;

	for (int r = 0; r < 3; r++) {
		double hz = t->hz[r] * (1 + ef[r]), mr = t->m[r] * (1 + em[r]);
		double zr = t->zeta[r] * (1 + ez[r]), wr = 2 * M_PI * hz;
		double complex term = -w * w * t->phi[r][0] * t->phi[r][0] /
				      (mr * wr * wr - w * w * mr + I * w * 2 * zr * mr * wr);

		if (r)
			flex += term;
		else
			rb = term;
	}
	a[0] = cabs(flex + rb);
	a[1] = cabs(flex);
	a[2] = cabs(flex + 1 / mrb);
	a[3] = cabs(flex - w * w / (krb - w * w * mrb + I * w * crb));
}

static void test_rigid_study(void)
{
	eng_session *s = session_new(&test_lab, 1);
	double p[MODAL_NPARAMS], a[4];
	truth t = supported(CM, CM2, CK, CKS, CCS, CZ);
	char *txt;

	chain_params(p, MODAL_SUPPORTED);
	add_lowlevel(s, p, &t, 5, 1);
	txt = text_of(s);
	if (getenv("MA_DUMP"))
		fputs(txt, stdout);
	check(longest_line(txt) <= 78, "the rigid study fits 78 columns (%zu)", longest_line(txt));
	flat(txt);
	synth(&t, t.hz[0] * (1 + ef[0]), a);
	check(near(after(txt, "|A_11| [m/s^2/N]: T "), a[0], 1e-3) &&
		  near(after(txt, ", N "), a[1], 1e-3) && near(after(txt, ", M "), a[2], 1e-3) &&
		  near(after(txt, ", S "), a[3], 1e-3),
	      "at the support mode: T %.4g, N %.4g, M %.4g, S %.4g as synthesised here", a[0], a[1],
	      a[2], a[3]);
	check(near(after(txt, "M_rb = "), 2 * CM + CM2, 1e-4) &&
		  near(after(txt, "K_rb = "), 2 * CKS, 1e-4) &&
		  near(after(txt, "C_rb = "), 2 * CCS, 1e-4),
	      "M_rb, K_rb, C_rb are the total mass and the supports' sums");
	check(strstr(txt, "T = true") && strstr(txt, "N = rigid mode neglected") &&
		  strstr(txt, "M = mass only") && strstr(txt, "S = mass + support"),
	      "the rigid study's legend names its four letters");
	check(!strstr(txt, "poorly determined") && strstr(txt, "spans 5.0 lines"),
	      "over 5 lines the support mode is resolved");
	free(txt);
	session_free(s);
}

static void test_discussion(void)
{
	eng_session *s = session_new(&test_lab, 1);
	double p[MODAL_NPARAMS], pf[MODAL_NPARAMS];
	truth t = supported(CM, CM2, CK, CKS, CCS, CZ);
	truth tf = supported(CM, CM2, CK, 0, 0, CZ);
	char *txt;
	static const char *const lines[] = { "- A1", "- A2", "- A3", "- A4", "- B1", "- B2" };
	int want[6];

	chain_params(p, MODAL_SUPPORTED);
	chain_params(pf, MODAL_FREEFREE);
	pf[MODAL_KS] = 0;
	pf[MODAL_CS] = 0;
#define COVERS(a1, a2, a3, a4, b1, b2, what)                                                       \
	do {                                                                                       \
		int w_[6] = { a1, a2, a3, a4, b1, b2 };                                            \
		memcpy(want, w_, sizeof want);                                                     \
		txt = flat(text_of(s));                                                            \
		for (int i_ = 0; i_ < 6; i_++)                                                     \
			check((int)count(txt, lines[i_]) == want[i_], "%s: %s line %s", what,      \
			      lines[i_] + 2, want[i_] ? "present once" : "absent");                \
	} while (0)

	add_burst(s, p, 2, 3, 1, t.m[1], t.k[1], t.c[1], NULL, 0);
	COVERS(0, 0, 0, 0, 0, 0, "one burst");
	free(txt);
	add_lowlevel(s, p, &t, 1.2, 1);
	COVERS(0, 1, 0, 0, 0, 0, "a supported low-level test");
	check(strstr(txt, "hard to determine") != NULL, "A2 says the support mode is hard");
	free(txt);
	add_lowlevel(s, pf, &tf, 1, 0);
	COVERS(1, 1, 0, 0, 0, 0, "and a free-free one");
	{
		char row[96];

		snprintf(row, sizeof row, "%.4f Hz free-free, %.4f Hz supported",
			 tf.hz[1] * (1 + ef[1]), t.hz[1] * (1 + ef[1]));
		check(strstr(txt, row) != NULL, "A1 compares the flexible modes (%s)", row);
	}
	free(txt);
	add_validate(s, p, MODAL_RB_NEGLECT, 0.30, 0.2);
	COVERS(1, 1, 0, 0, 0, 0, "a neglect validation alone");
	free(txt);
	add_validate(s, p, MODAL_RB_IDENTIFY, 0.02, 0.03);
	COVERS(1, 1, 1, 0, 0, 0, "neglect and identify validations");
	check(strstr(txt, "FRF error 0.3000 against 0.0200") && strstr(txt, "spoilt"),
	      "A3 gives both errors and says the level is spoilt");
	free(txt);
	add_validate(s, p, MODAL_RB_MASS, 0.08, 0.1);
	COVERS(1, 1, 1, 0, 0, 0, "and mass only");
	free(txt);
	add_validate(s, p, MODAL_RB_MASSSUPPORT, 0.09, 0.1);
	COVERS(1, 1, 1, 1, 0, 0, "and mass + support");
	/* A4 is judged at the rigid peak, on the synthesis from the table
	 * (synth, written here), whatever the validations' errors away from it */
	{
		double a[4];
		char row[160];

		synth(&t, t.hz[0] * (1 + ef[0]), a);
		snprintf(row, sizeof row, "|A_11| is %.4g with every mode, %.4g with the mass alone, "
			 "%.4g with K_rb",
			 a[0], a[2], a[3]);
		check(strstr(txt, "FRF error 0.0800 mass only, 0.0900 with K_rb") != NULL &&
			      strstr(txt, row) != NULL &&
			      strstr(txt, fabs(a[3] - a[0]) < fabs(a[2] - a[0])
						  ? "adding K_rb restores the level there"
						  : "did not bring the peak closer") != NULL,
		      "A4: the levels at the support mode from the table (%s), judged on them", row);
	}
	free(txt);
	add_validate(s, p, MODAL_RB_MASSSUPPORT, 0.03, 0.1);
	txt = flat(text_of(s));
	check(strstr(txt, "0.0800 mass only, 0.0300 with K_rb") != NULL,
	      "A4: the validations' best errors are given beside");
	check(strstr(txt, "driving point 11") && strstr(txt, "+ = identified model"),
	      "each validation is overlaid, measured against identified");
	free(txt);
	add_burst(s, p, 3, 2, 1, t.m[2], t.k[2], t.c[2], NULL, 0);
	COVERS(1, 1, 1, 1, 0, 0, "a burst of another mode with fewer modes kept");
	free(txt);
	add_burst(s, p, 2, 2, 1, t.m[1], t.k[1] * 1.001, t.c[1], NULL, 0);
	COVERS(1, 1, 1, 1, 1, 0, "mode 2 again with 2 modes kept");
	check(strstr(txt, "- B1 (a mode left out, the cubic spring): mode 2") != NULL &&
		  strstr(txt, "k_r +0.100 %, c_r +0.000 %: the kept modes' parameters do not "
			      "move") != NULL,
	      "B1: a 0.1 %% change is no move");
	free(txt);
	session_free(s);

	s = session_new(&test_lab, 1);
	add_burst(s, p, 2, 3, 1, t.m[1], t.k[1], t.c[1], NULL, 0);
	add_burst(s, p, 2, 2, 1, t.m[1], t.k[1] * 1.02, t.c[1] * 0.97, NULL, 0);
	txt = flat(text_of(s));
	check(strstr(txt, "k_r +2.000 %, c_r -3.000 %: the kept modes' parameters move") != NULL,
	      "B1: a 2 %% change is a move");
	free(txt);
	session_free(s);

	/* the cubic's coupling shows in the direct cubic first: k and c still,
	 * p2^3 2 % apart, is a move; with the cubic in modal space the line
	 * says so */
	s = session_new(&test_lab, 1);
	{
		term_in a = { "p2^3", 5e6 }, b = { "p2^3", 5.1e6 };

		p[MODAL_CUBIC] = MODAL_CUBIC_MODAL;
		add_burst(s, p, 2, 3, 1, t.m[1], t.k[1], t.c[1], &a, 1);
		add_burst(s, p, 2, 2, 1, t.m[1], t.k[1], t.c[1], &b, 1);
		p[MODAL_CUBIC] = MODAL_CUBIC_SPRING;
	}
	txt = flat(text_of(s));
	check(strstr(txt, "- B1 (a mode left out, the cubic in modal space): mode 2") != NULL &&
		  strstr(txt, "direct cubic +2.000 %: the kept modes' parameters move") != NULL &&
		  !strstr(txt, "the cubic spring)"),
	      "B1: the direct cubic 2 %% apart is a move, told for the modal cubic alone");
	free(txt);
	session_free(s);
}

/* Harmonic bursts of mode 1, mode 2 ignored, at three detunes: the
 * damping's error e_c (the one judged, over m_r: the modal mass here is
 * off by 3 % to show it is taken out), k's and the cubic's e_k in the
 * other order. */
static void b2_case(const double *ec, const double *ek, const char *want)
{
	eng_session *s = session_new(&test_lab, 1);
	static const double det[3] = { -0.1, 0, 0.1 };
	char *txt;

	for (int i = 0; i < 3; i++) {
		double p[MODAL_NPARAMS], mu = 1.03;
		truth t = harmonic(4712, 7651 * (1 + det[i]));
		term_in term = { "p1^3", mu * 1e7 * pow(t.phi[0][0], 4) * (1 + ek[i]) };

		defaults(p);
		p[MODAL_CASE] = MODAL_HARMONIC;
		p[MODAL_KNL] = 1e7;
		p[MODAL_MODES] = 1;
		p[MODAL_DETUNE] = det[i];
		add_burst(s, p, 1, 1, 1, mu * t.m[0], mu * t.k[0] * (1 + ek[i]),
			  mu * t.c[0] * (1 + ec[i]), &term, 1);
	}
	txt = flat(text_of(s));
	check(count(txt, "- B2") == 1 && strstr(txt, want), "B2 says '%s'", want);
	check(strstr(txt, "detune +0 (f2/f1 3.000): c +") != NULL, "B2: detune 0 is 3:1");
	free(txt);
	session_free(s);
}

/* More dips than modes, the spurious ones deepest: every mode's dip is
 * still listed, with its mode, and the spurious ones without. */
static void test_extra_dips(void)
{
	eng_session *s = session_new(&test_lab, 1);
	double p[MODAL_NPARAMS], v[16];
	truth t = supported(CM, CM2, CK, CKS, CCS, CZ);
	char *txt, *js;
	size_t nd;

	chain_params(p, MODAL_SUPPORTED);
	extra_dips = 5;
	add_lowlevel(s, p, &t, 1.2, 1);
	extra_dips = 0;
	txt = flat(text_of(s));
	js = json_of(s);
	nd = jarr(js, "dips_hz", 0, v, 16);
	check(nd == 8, "3 modes and 5 spurious dips: 8 listed, the most looked for (%zu)", nd);
	check(strstr(txt, ", mode 1)") && strstr(txt, ", mode 2)") && strstr(txt, ", mode 3)") &&
		  strstr(txt, "a dip with no mode is where the minimising force moves next to "
			      "nothing"),
	      "each mode's dip is named with its mode, the others said to be none");
	free(txt);
	free(js);
	session_free(s);
}

int main(void)
{
	test_extra_dips();
	test_empty();
	test_table_and_fit();
	test_rigid_study();
	test_discussion();
	{
		const double ec1[3] = { 0.01, 0.05, -0.02 }, ek1[3] = { 0.09, 0.001, 0.002 };
		const double ec2[3] = { 0.01, 0.02, -0.06 }, ek2[3] = { 0.001, 0.09, 0.002 };

		b2_case(ec1, ek1, "largest at detune +0, exactly 3:1");
		b2_case(ec2, ek2, "largest at detune +0.1, not at");
	}
	return check_done();
}
