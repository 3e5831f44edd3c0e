/*
 * labs/modal_analysis_plot.c - the modal analysis's graphs in the terminal,
 * every curve told apart by its letter, never by colour:
 *
 *  - the MMIF (the smallest eigenvalue per line) with its dips marked V;
 *  - a validate reading's measured (.) against identified (+) driving-point
 *    accelerance;
 *  - the rigid-body study (labs/modal.md, "Analysis"): mass 1's driving-point
 *    accelerance synthesised from the modal table,
 *        A_11(w) = -w^2 sum_r phi_1r^2 / (k_r - w^2 m_r + i w c_r),
 *    k_r = m_r w_r^2, c_r = 2 zeta_r m_r w_r, with all modes (T, "true"),
 *    the rigid or support mode left out (N), replaced by the mass-only term
 *    phi_1 phi_1 / M_rb = 1 / M_rb (M), and by the mass on the supports,
 *    -w^2 / (K_rb - w^2 M_rb + i w C_rb) (S), phi_rb = {1, 1, 1}: M_rb the
 *    total mass, K_rb and C_rb the supports' sums.
 */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "modal_analysis_plot.h"
#include "report.h"

#define MA_RIGID_STEPS 160 /* points of each synthesised curve */
#define MA_RIGID_FLO   0.1 /* Hz: the rigid study's lowest frequency */
#define MA_RIGID_TOP   1.5 /* its highest, over the highest mode's frequency */

void ma_plot_mmif(const ma_mmif *mm, strbuf *out)
{
	rp_series sr[2];
	rp_rule ru[MA_MAX_DIPS];
	rp_plot_spec sp = { .title = "Graph: the MMIF (smallest eigenvalue per line)",
			    .xlabel = "frequency, Hz",
			    .ylabel = "MMIF",
			    .ymin = 0,
			    .ymax = 1 };

	sr[0] = (rp_series){ mm->f, mm->v, mm->n, '.', ". = the MMIF", RP_TRACE };
	sr[1] = (rp_series){ mm->dip_hz, mm->dip_v, mm->ndips, 'V', "V = a dip", RP_MARKS };
	for (size_t i = 0; i < mm->ndips; i++)
		ru[i] = (rp_rule){ 1, mm->dip_hz[i], ':', i ? NULL : ": = a dip's frequency" };
	sp.series = sr;
	sp.nseries = 2;
	sp.rules = ru;
	sp.nrules = mm->ndips;
	rp_plot(out, &sp);
	sb_addc(out, '\n');
}

static int ma_col(const lab_trace *t, const char *name)
{
	for (size_t k = 0; k < t->ncols; k++)
		if (strcmp(t->cols[k], name) == 0)
			return (int)k;
	return -1;
}

void ma_plot_validate(const lab_reading *r, const char *label, strbuf *out)
{
	const lab_trace *t = reading_trace(r, "validate");
	char title[128], key[32];
	int cf;

	if (!t || t->nrows < 2 || (cf = ma_col(t, "freq_hz")) < 0)
		return;
	for (int o = 1; o <= MODAL_MAXDOF; o++) {
		int cm, cd;
		double *v, *f, *ym, *yd;
		rp_series sr[2];
		rp_plot_spec sp = { .title = title,
				    .xlabel = "frequency, Hz",
				    .ylabel = "log10 |accelerance / (1 m/s^2/N)|" };

		snprintf(key, sizeof key, "meas%d%d", o, o);
		cm = ma_col(t, key);
		snprintf(key, sizeof key, "model%d%d", o, o);
		cd = ma_col(t, key);
		if (cm < 0 || cd < 0)
			continue;
		v = trace_values(t);
		f = xcalloc(t->nrows, sizeof *f);
		ym = xcalloc(t->nrows, sizeof *ym);
		yd = xcalloc(t->nrows, sizeof *yd);
		for (size_t i = 0; i < t->nrows; i++) {
			f[i] = v[i * t->ncols + (size_t)cf];
			ym[i] = log10(v[i * t->ncols + (size_t)cm]);
			yd[i] = log10(v[i * t->ncols + (size_t)cd]);
		}
		snprintf(title, sizeof title,
			 "Graph: %s, driving point %d%d, measured against "
			 "identified",
			 label, o, o);
		sr[0] = (rp_series){ f, ym, t->nrows, '.', ". = measured", RP_TRACE };
		sr[1] = (rp_series){ f, yd, t->nrows, '+', "+ = identified model", RP_TRACE };
		sp.series = sr;
		sp.nseries = 2;
		rp_plot(out, &sp);
		sb_addc(out, '\n');
		free(v);
		free(f);
		free(ym);
		free(yd);
	}
}

/* One mode's term of A_11 at w. */
static double complex ma_term(double phi1, double m, double wr, double zeta, double w)
{
	double k = m * wr * wr, c = 2 * zeta * m * wr;

	return -w * w * phi1 * phi1 / (k - w * w * m + I * w * c);
}

/* The rigid-body study's modal data: the rigid (or support) mode from the
 * table when it was found, else from the eigen-solution; M_rb, K_rb, C_rb
 * the total mass and the supports' sums (phi_rb = {1, 1, 1}: the chain's
 * own springs, and the damping in proportion to them, sum to 0). */
typedef struct ma_rigid {
	double mrb, krb, crb;
	double hz, m, zeta, phi1; /* the rigid mode's */
	int from_table;
} ma_rigid;

/* 0, or -1 when the reading has no rigid mode to study. */
static int ma_rigid_of(const ma_low *lo, ma_rigid *rb)
{
	const modal_struct *s = &lo->t.s;
	const modal_modes *md = &lo->t.md;

	memset(rb, 0, sizeof *rb);
	if (!lo->t.ok || !s->rigid || lo->nm == 0)
		return -1;
	for (int i = 0; i < s->n; i++) {
		rb->mrb += s->M[i][i];
		for (int j = 0; j < s->n; j++) {
			rb->krb += s->K[i][j];
			rb->crb += s->C[i][j];
		}
	}
	rb->hz = md->freq_hz[0], rb->m = md->m[0], rb->zeta = md->zeta[0];
	rb->phi1 = md->phi[0][0];
	for (int r = 0; r < lo->nm; r++) {
		const ma_mode *q = &lo->mode[r];

		if (q->truth == 0 && isfinite(q->hz)) {
			rb->hz = q->hz, rb->m = q->m, rb->zeta = q->zeta, rb->phi1 = q->phi[0];
			rb->from_table = 1;
		}
	}
	return 0;
}

/* A_11 at w with every mode (a[0], T), the rigid mode neglected (N), mass
 * only (M) and mass on the supports (S). */
static void ma_rigid_a11(const ma_low *lo, const ma_rigid *rb, double w, double complex a[4])
{
	double complex flex = 0;

	for (int r = 0; r < lo->nm; r++) {
		const ma_mode *q = &lo->mode[r];

		if (q->truth != 0 && isfinite(q->hz))
			flex += ma_term(q->phi[0], q->m, 2 * M_PI * q->hz, q->zeta, w);
	}
	a[0] = flex + ma_term(rb->phi1, rb->m, 2 * M_PI * rb->hz, rb->zeta, w);
	a[1] = flex;
	a[2] = flex + 1 / rb->mrb;
	a[3] = flex - w * w / (rb->krb - w * w * rb->mrb + I * w * rb->crb);
}

/* |A_11| at the rigid (or support) mode's frequency, T, N, M and S, into
 * at[4], and that frequency into *hz: 0, or -1 when the reading has no
 * rigid mode to study. */
int ma_rigid_at(const ma_low *lo, double at[4], double *hz)
{
	ma_rigid rb;
	double complex a[4];

	if (ma_rigid_of(lo, &rb) || !(rb.hz > 0))
		return -1;
	ma_rigid_a11(lo, &rb, 2 * M_PI * rb.hz, a);
	for (int c = 0; c < 4; c++)
		at[c] = cabs(a[c]);
	*hz = rb.hz;
	return 0;
}

void ma_plot_rigid(const ma_low *lo, strbuf *out)
{
	const modal_struct *s = &lo->t.s;
	double top = 0, x[MA_RIGID_STEPS], y[4][MA_RIGID_STEPS], at_rb[4], band[4] = { 0 }, rb_hz;
	int nband = 0;
	ma_rigid rb;
	static const char marks[4] = { 'T', 'N', 'M', 'S' };
	static const char *const names[4] = { "T = true (every mode)", "N = rigid mode neglected",
					      "M = mass only, 1/M_rb", "S = mass + support, K_rb" };
	rp_series sr[4];
	rp_plot_spec sp = { .title = "Graph: the rigid-body study, A_11 synthesised from the "
				     "modal table",
			    .xlabel = "log10(f / 1 Hz): 0 is 1 Hz, 1 is 10 Hz",
			    .ylabel = "log10 |A_11 / (1 m/s^2/N)|" };

	if (ma_rigid_of(lo, &rb))
		return;
	for (int r = 0; r < lo->nm; r++)
		top = fmax(top, lo->mode[r].hz);
	if (!(top > 0))
		return;
	rb_hz = rb.hz;
	for (int j = 0; j < MA_RIGID_STEPS; j++) {
		double lf0 = log10(MA_RIGID_FLO), lf1 = log10(MA_RIGID_TOP * top);
		double lf = lf0 + (lf1 - lf0) * j / (MA_RIGID_STEPS - 1);
		double complex a[4];

		ma_rigid_a11(lo, &rb, 2 * M_PI * pow(10, lf), a);
		x[j] = lf;
		for (int c = 0; c < 4; c++)
			y[c][j] = log10(cabs(a[c]));
		/* the level away from the rigid peak: above twice its frequency */
		if (pow(10, lf) > 2 * rb_hz) {
			for (int c = 1; c < 4; c++)
				band[c] += pow(20 * (y[c][j] - y[0][j]), 2);
			nband++;
		}
	}
	{
		double complex a[4];

		ma_rigid_a11(lo, &rb, 2 * M_PI * rb_hz, a);
		for (int c = 0; c < 4; c++)
			at_rb[c] = cabs(a[c]);
	}
	/* T last: drawn over the others where they coincide */
	for (int c = 0; c < 4; c++)
		sr[c] = (rp_series){ x,
				     y[(c + 1) % 4],
				     MA_RIGID_STEPS,
				     marks[(c + 1) % 4],
				     names[(c + 1) % 4],
				     RP_TRACE };
	sp.series = sr;
	sp.nseries = 4;
	rp_plot(out, &sp);
	rp_wrapf(out, MA_COLUMNS, 2,
		 "M_rb = %.4g kg, K_rb = %.4g N/m, C_rb = %.4g N s/m; the %s mode %s. At its "
		 "%.3f Hz, |A_11| [m/s^2/N]: T %.4g, N %.4g, M %.4g, S %.4g. rms dB from T "
		 "above %.3f Hz: N %.2f, M %.2f, S %.2f.",
		 rb.mrb, rb.krb, rb.crb, s->kase == MODAL_SUPPORTED ? "support" : "rigid-body",
		 rb.from_table ? "from the table" : "from the eigen-solution (not in the table)",
		 rb_hz, at_rb[0], at_rb[1], at_rb[2], at_rb[3], 2 * rb_hz,
		 nband ? sqrt(band[1] / nband) : NAN, nband ? sqrt(band[2] / nband) : NAN,
		 nband ? sqrt(band[3] / nband) : NAN);
	sb_addc(out, '\n');
}
