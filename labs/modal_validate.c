/*
 * labs/modal_validate.c - validate SECONDS (issue 11, step 5): the
 * identified model against the structure under a new random excitation,
 * and the FRF synthesis of a modal model (modal_synth) that the rigid-body
 * study and the analysis's overlays use (labs/modal.md, "Procedure").
 *
 * The identified model is the kept modes' m_r, c_r, k_r and fitted terms
 * on the measured shapes, x = Phi p, with the rigid-body (or support) mode
 * by the bench's `rigid`: identify (its own fit), neglect (left out), mass
 * (phi = {1, 1, 1}, m = the total mass, c = k = 0) or masssupport (the
 * same plus K_rb = sum ks, C_rb = sum cs), the seed's mass substitution.
 *
 * The excitation: Gaussian forces, independent per shaker, level N rms,
 * through the shakers' filter when ideal 0, as a record at fs whose knots
 * fall on the acquisition's samples. Its first knot is 0 at the tick the
 * test starts, so the measured forces, linear between samples, are the
 * forces the structure felt (ideal 1: exactly) and the model, started at
 * rest, is driven by what was measured and nothing else.
 */
#include "modal_bench.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>

#include "../engine/noise.h"

/* labs/modal.md, "Constants" */
#define MODAL_VAL_WH       0.1 /* rad: the longest RK4 substep, of the model's highest mode */
#define MODAL_VAL_MIN_S    4.0 /* s: the shortest validation (1 Hz lines) */
#define MODAL_VAL_COH      0.9 /* lines below this multiple coherence are not compared */
#define MODAL_VAL_BAND_LO  0.2 /* the band compared, times the highest kept mode */
#define MODAL_VAL_BAND_HI  1.2
#define MODAL_VAL_FLOOR    0.1 /* an entry below this of its line's largest is at an antiresonance */
#define MODAL_VAL_TRACE_HI 1.5 /* the overlay runs to this times the highest mode */
/* a model response past this many times the measured (rms) has diverged */
#define MODAL_VAL_DIVERGE 1e3

/* The identified model, coordinate j of nm, x = Phi p. */
typedef struct modal_ident {
	int n, nm;
	int mode[MODAL_MAXDOF]; /* the structure's mode each coordinate stands for */
	double phi[MODAL_MAXDOF * MODAL_MAXDOF]; /* n x nm, row by row */
	double m[MODAL_MAXDOF], c[MODAL_MAXDOF], k[MODAL_MAXDOF];
	const modal_fitted *fit[MODAL_MAXDOF]; /* its nonlinear terms; NULL: none */
} modal_ident;

void modal_synth(const double *phi, int n, int nr, const double *m, const double *c,
		 const double *k, double w, double complex *H)
{
	for (int j = 0; j < n * n; j++)
		H[j] = 0;
	for (int r = 0; r < nr; r++) {
		/* a mass alone: -w^2 / (-w^2 m) is 1/m at every w, 0 Hz too */
		double complex g = k[r] == 0 && c[r] == 0
				       ? 1 / m[r]
				       : -w * w / (k[r] - w * w * m[r] + I * w * c[r]);

		for (int a = 0; a < n; a++)
			for (int b = 0; b < n; b++)
				H[a * n + b] += phi[a * nr + r] * phi[b * nr + r] * g;
	}
}

/* The modes kept: 0 .. modes-1 of the structure; on one with a rigid-body
 * or support mode (mode 0), that mode is fitted only under identify, left
 * out under neglect and substituted under mass and masssupport. */
static int kept_modes(const lab_model *m, int *fitted_modes, int *substitute)
{
	const modal_struct *s = modal_model_structure(m->mm);
	int rigid = (int)m->p[MODAL_RIGID], modes = (int)m->p[MODAL_MODES], nf = 0;

	if (modes > s->n)
		modes = s->n;
	*substitute = s->rigid && (rigid == MODAL_RB_MASS || rigid == MODAL_RB_MASSSUPPORT);
	for (int r = 0; r < modes; r++)
		if (!(s->rigid && r == 0 && rigid != MODAL_RB_IDENTIFY))
			fitted_modes[nf++] = r;
	return nf;
}

/* The identified model from what the tests found, or -1 with *cause. */
static int build_ident(const lab_model *m, modal_ident *id, char **cause)
{
	const modal_struct *s = modal_model_structure(m->mm);
	int fm[MODAL_MAXDOF], sub, nf = kept_modes(m, fm, &sub);

	memset(id, 0, sizeof *id);
	id->n = s->n;
	if (!m->found.valid) {
		*cause = xstrdup("validate: there is no identified model yet: run the low-level "
				 "test (random or stepped), then a burst of each kept mode");
		return -1;
	}
	if (s->rigid && (int)m->p[MODAL_RIGID] == MODAL_RB_IDENTIFY && nf > 0 && fm[0] == 0 &&
	    !isfinite(m->found.mode[0].freq_hz)) {
		*cause = xstrdup("validate: mode 1 was not found by the low-level test: a longer "
				 "test, or rigid neglect/mass/masssupport");
		return -1;
	}
	if (nf + sub == 0) {
		*cause = xstrdup("validate: the model keeps no mode (modes 1 with rigid neglect)");
		return -1;
	}
	if (sub) {
		double mt = 0;

		for (int i = 0; i < s->n; i++) {
			mt += s->M[i][i];
			id->phi[i * (nf + 1)] = 1;
		}
		id->mode[0] = 0;
		id->m[0] = mt;
		if ((int)m->p[MODAL_RIGID] == MODAL_RB_MASSSUPPORT && s->kase == MODAL_SUPPORTED) {
			/* K_rb = sum ks, C_rb = sum cs: a support at masses 1 and 3 */
			id->k[0] = 2 * m->p[MODAL_KS];
			id->c[0] = 2 * m->p[MODAL_CS];
		}
		id->nm = 1;
	}
	id->nm += nf;
	for (int q = 0; q < nf; q++) {
		int r = fm[q], j = q + sub;
		const modal_fitted *f = &m->fitted[r];

		if (r >= m->found.n) {
			*cause =
			    xasprintf("validate: the low-level test found %d modes, and mode %d "
				      "is kept (set modes, or run it again)",
				      m->found.n, r + 1);
			return -1;
		}
		if (!f->valid) {
			*cause =
			    xasprintf("validate: mode %d is kept but not fitted (%s): burst it "
				      "first",
				      r + 1, *f->why ? f->why : "no decay yet");
			return -1;
		}
		id->mode[j] = r;
		id->m[j] = f->m;
		id->c[j] = f->fit.c;
		id->k[j] = f->fit.k;
		id->fit[j] = f;
		for (int i = 0; i < s->n; i++)
			id->phi[i * id->nm + j] = m->found.mode[r].shape[i];
	}
	return 0;
}

/* The identified model's modal accelerations pdd at force F (n) and
 * state p, pd. Term indices name the model's coordinates in order. */
static void ident_accel(const modal_ident *id, const double *F, const double *p, const double *pd,
			double *pdd)
{
	for (int j = 0; j < id->nm; j++) {
		double f = 0;

		for (int i = 0; i < id->n; i++)
			f += id->phi[i * id->nm + j] * F[i];
		f -= id->c[j] * pd[j] + id->k[j] * p[j];
		if (id->fit[j])
			for (size_t t = 0; t < id->fit[j]->fit.nterms; t++)
				f -= id->fit[j]->fit.A[t] * mf_term_value(&id->fit[j]->terms[t], p);
		pdd[j] = f / id->m[j];
	}
}

/*
 * The identified model under the measured forces, by classical RK4 with
 * the forces linear between samples (as the shakers' record drives the
 * structure), from rest at a zero force one sample before sample 0. Each
 * sample interval is cut into substeps of at most MODAL_VAL_WH radians of
 * the model's highest mode: RK4's phase error is then (w h)^5 / 120, some
 * 1e-7 a step, far below the errors validate is there to show. Own RK4
 * rather than odeiv2: the forcing has a corner at every sample, which an
 * adaptive driver would have to be stopped at anyway. acc: n x ns.
 */
static void simulate(const modal_ident *id, const modal_acq *a, double dt, double *acc)
{
	double p[MODAL_MAXDOF] = { 0 }, pd[MODAL_MAXDOF] = { 0 }, wmax = 0;
	double F0[MODAL_MAXDOF] = { 0 }, F1[MODAL_MAXDOF];
	int nsub;

	for (int j = 0; j < id->nm; j++)
		if (id->k[j] > 0)
			wmax = fmax(wmax, sqrt(id->k[j] / id->m[j]));
	nsub = (int)fmax(1, ceil(wmax * dt / MODAL_VAL_WH));
	for (size_t s = 0; s < a->n; s++) {
		double h = dt / nsub, pdd[MODAL_MAXDOF];

		for (int i = 0; i < id->n; i++)
			F1[i] = a->f[i][s];
		for (int q = 0; q < nsub; q++) {
			/* zeroed: cppcheck cannot see that each stage fills them */
			double k1p[MODAL_MAXDOF] = { 0 }, k1v[MODAL_MAXDOF] = { 0 },
			       k2p[MODAL_MAXDOF] = { 0 }, k2v[MODAL_MAXDOF] = { 0 },
			       k3p[MODAL_MAXDOF] = { 0 }, k3v[MODAL_MAXDOF] = { 0 },
			       k4p[MODAL_MAXDOF] = { 0 }, k4v[MODAL_MAXDOF] = { 0 },
			       pt[MODAL_MAXDOF] = { 0 }, vt[MODAL_MAXDOF] = { 0 },
			       Fa[MODAL_MAXDOF] = { 0 }, Fm[MODAL_MAXDOF] = { 0 },
			       Fb[MODAL_MAXDOF] = { 0 };
			double u0 = (double)q / nsub, um = (q + 0.5) / nsub, u1 = (q + 1.0) / nsub;

			for (int i = 0; i < id->n; i++) {
				Fa[i] = F0[i] + (F1[i] - F0[i]) * u0;
				Fm[i] = F0[i] + (F1[i] - F0[i]) * um;
				Fb[i] = F0[i] + (F1[i] - F0[i]) * u1;
			}
			ident_accel(id, Fa, p, pd, k1v);
			for (int j = 0; j < id->nm; j++) {
				k1p[j] = pd[j];
				pt[j] = p[j] + h / 2 * k1p[j];
				vt[j] = pd[j] + h / 2 * k1v[j];
			}
			ident_accel(id, Fm, pt, vt, k2v);
			for (int j = 0; j < id->nm; j++) {
				k2p[j] = vt[j];
				pt[j] = p[j] + h / 2 * k2p[j];
				vt[j] = pd[j] + h / 2 * k2v[j];
			}
			ident_accel(id, Fm, pt, vt, k3v);
			for (int j = 0; j < id->nm; j++) {
				k3p[j] = vt[j];
				pt[j] = p[j] + h * k3p[j];
				vt[j] = pd[j] + h * k3v[j];
			}
			ident_accel(id, Fb, pt, vt, k4v);
			for (int j = 0; j < id->nm; j++) {
				k4p[j] = vt[j];
				p[j] += h / 6 * (k1p[j] + 2 * k2p[j] + 2 * k3p[j] + k4p[j]);
				pd[j] += h / 6 * (k1v[j] + 2 * k2v[j] + 2 * k3v[j] + k4v[j]);
			}
		}
		/* the acceleration from the equations at the sample, as the
		 * structure's is */
		ident_accel(id, F1, p, pd, pdd);
		for (int i = 0; i < id->n; i++) {
			double x = 0;

			for (int j = 0; j < id->nm; j++)
				x += id->phi[i * id->nm + j] * pdd[j];
			acc[i * a->n + s] = x;
		}
		memcpy(F0, F1, sizeof F0);
	}
}

int modal_act_validate(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	modal_ident id;
	double secs, fs = m->p[MODAL_FS], level = m->p[MODAL_LEVEL];
	int n = modal_ndof(m);
	size_t ns;
	long every = modal_every(m);

	if (argc != 1) {
		*cause = xstrdup("validate takes SECONDS");
		return -1;
	}
	if (modal_number("validate's SECONDS", argv[0], &secs, cause))
		return -1;
	if (secs < MODAL_VAL_MIN_S || secs > MODAL_TEST_MAX_S) {
		*cause = xasprintf("validate: %g to %g s, not %s", MODAL_VAL_MIN_S,
				   MODAL_TEST_MAX_S, argv[0]);
		return -1;
	}
	if (build_ident(m, &id, cause))
		return -1;
	ns = (size_t)lround(secs * fs);
	/* knot 0 is the zero force at the start; knots 1..ns are sampled */
	{
		double *rec = xcalloc((ns + 1) * (size_t)n, sizeof *rec);

		for (int c = 0; c < n; c++) {
			double *f = rec + (size_t)c * (ns + 1);

			for (size_t k = 1; k <= ns; k++)
				f[k] = noise_gauss(m->rng_force, level);
			modal_shaker_filter(m, f, ns + 1, fs);
		}
		if (modal_shakers_off(m, cause)) {
			free(rec);
			return -1;
		}
		for (int c = 0; c < n; c++)
			if (modal_model_record(m->mm, c, rec + (size_t)c * (ns + 1), ns + 1, fs,
					       cause)) {
				free(rec);
				return -1;
			}
		free(rec);
	}
	modal_acq_start(m, &m->acq, ns);
	m->acq.t0 = m->sig.tick + every; /* on knot 1 */
	m->task = MODAL_TASK_VALIDATE;
	m->task_end = m->sig.tick + (long)ns * every + m->acq.lag;
	m->task_s = secs;
	m->task_level = level;
	m->phase = 0;
	sb_printf(out,
		  "validate: %g s of random force, %g N rms a shaker, against a model of %d "
		  "mode%s",
		  (double)ns / fs, level, id.nm, id.nm == 1 ? "" : "s");
	return 0;
}

/* rms of the log-magnitude ratio model/measured over the lines and entries
 * compared; *lines the lines that took part. */
static double frf_compare(const frf_matrix *fm, const modal_ident *id, double f_hi, int *lines)
{
	double sum = 0, band_lo = MODAL_VAL_BAND_LO * f_hi, band_hi = MODAL_VAL_BAND_HI * f_hi;
	size_t cnt = 0, n = fm->no;
	double complex H[MODAL_MAXDOF * MODAL_MAXDOF];

	*lines = 0;
	for (size_t k = 1; k < fm->nline; k++) {
		double f = (double)k * fm->df, big = 0;
		const double complex *h = fm->H + k * n * n;
		int used = 0;

		if (f < band_lo || f > band_hi)
			continue;
		modal_synth(id->phi, id->n, id->nm, id->m, id->c, id->k, 2 * M_PI * f, H);
		for (size_t j = 0; j < n * n; j++)
			big = fmax(big, cabs(h[j]));
		for (size_t o = 0; o < n; o++) {
			if (!(fm->coh[k * n + o] > MODAL_VAL_COH))
				continue;
			for (size_t i = 0; i < n; i++) {
				double hm = cabs(h[o * n + i]), hs = cabs(H[o * n + i]);

				if (!(hm >= MODAL_VAL_FLOOR * big) || !(hs > 0))
					continue;
				sum += log(hs / hm) * log(hs / hm);
				cnt++;
				used = 1;
			}
		}
		*lines += used;
	}
	return cnt ? sqrt(sum / (double)cnt) : NAN;
}

static lab_trace *overlay(const frf_matrix *fm, const modal_ident *id, double f_top)
{
	char names[1 + 2 * MODAL_MAXDOF][32];
	const char *cols[1 + 2 * MODAL_MAXDOF];
	int n = id->n;
	lab_trace *t;

	snprintf(names[0], sizeof names[0], "freq_hz");
	for (int o = 0; o < n; o++) {
		snprintf(names[1 + 2 * o], sizeof names[0], "meas%d%d", o + 1, o + 1);
		snprintf(names[2 + 2 * o], sizeof names[0], "model%d%d", o + 1, o + 1);
	}
	for (int c = 0; c < 1 + 2 * n; c++)
		cols[c] = names[c];
	t = trace_new("validate", (size_t)(1 + 2 * n), cols);
	for (size_t k = 1; k < fm->nline && (double)k * fm->df <= f_top; k++) {
		double row[1 + 2 * MODAL_MAXDOF], f = (double)k * fm->df;
		double complex H[MODAL_MAXDOF * MODAL_MAXDOF];

		modal_synth(id->phi, n, id->nm, id->m, id->c, id->k, 2 * M_PI * f, H);
		row[0] = f;
		for (int o = 0; o < n; o++) {
			row[1 + 2 * o] =
			    cabs(fm->H[(k * (size_t)n + (size_t)o) * (size_t)n + (size_t)o]);
			row[2 + 2 * o] = cabs(H[o * n + o]);
		}
		trace_push(t, row);
	}
	return t;
}

int modal_validate_step(lab_model *m, char **cause)
{
	modal_ident id;
	const modal_modes *md = modal_model_modes(m->mm);
	modal_acq *a = &m->acq;
	double fs = m->p[MODAL_FS], *acc, num = 0, den = 0, f_hi = 0;
	const double *fp[MODAL_MAXDOF], *ap[MODAL_MAXDOF];
	frf_matrix fm = { 0 };
	const char *why = NULL;
	int lines = 0, n = a->nch, diverged;

	a->on = 0;
	m->task = MODAL_TASK_NONE;
	if (modal_shakers_off(m, cause))
		return -1;
	if (build_ident(m, &id, cause)) {
		/* the settings cannot change while the bench is busy: only a
		 * model that could not be built again gets here */
		modal_tell(m, "%s", *cause);
		free(*cause);
		*cause = NULL;
		return 0;
	}
	acc = xcalloc((size_t)n * a->n, sizeof *acc);
	simulate(&id, a, 1 / fs, acc);
	for (int i = 0; i < n; i++)
		for (size_t s = 0; s < a->n; s++) {
			double e = acc[(size_t)i * a->n + s] - a->a[i][s];

			num += e * e;
			den += a->a[i][s] * a->a[i][s];
		}
	/* an identified model whose terms run away under this excitation
	 * (a cross term fitted where its modes barely moved) gives no time
	 * error: it is said, and the reading leaves time_error out */
	diverged = !isfinite(num) || !(num <= MODAL_VAL_DIVERGE * MODAL_VAL_DIVERGE * den);
	for (int i = 0; i < n; i++) {
		fp[i] = a->f[i];
		ap[i] = a->a[i];
	}
	for (int j = 0; j < id.nm; j++)
		f_hi = fmax(f_hi, md->freq_hz[id.mode[j]]);
	if (id.nm == 1 && id.k[0] == 0)
		f_hi = md->freq_hz[md->n - 1]; /* a mass alone: the structure's band */
	if (m->val.overlay)
		trace_free(m->val.overlay);
	memset(&m->val, 0, sizeof m->val);
	m->val.seconds = m->task_s;
	m->val.level = m->task_level;
	m->val.time_error = den > 0 && !diverged ? sqrt(num / den) : NAN;
	m->val.diverged = diverged;
	m->val.kept = id.nm;
	m->val.rigid = (int)m->p[MODAL_RIGID];
	if (frf_h1(fp, (size_t)n, ap, (size_t)n, a->n, fs, a->n / MODAL_SEGMENTS, MODAL_OVERLAP,
		   &fm, &why)) {
		m->val.frf_error = NAN;
		modal_tell(m, "validate: no FRF from this record (%s)", why);
	} else {
		m->val.frf_error = frf_compare(&fm, &id, f_hi, &lines);
		m->val.overlay =
		    overlay(&fm, &id, fmin(fs / 2, MODAL_VAL_TRACE_HI * md->freq_hz[md->n - 1]));
		frf_free(&fm);
	}
	free(acc);
	m->val.valid = 1;
	m->last = MODAL_LAST_VALIDATE;
	if (diverged)
		modal_tell(m,
			   "validate: the identified model diverges under this excitation "
			   "(its response runs past %g times the measured): no time error; "
			   "the FRF error compares the linear parts",
			   MODAL_VAL_DIVERGE);
	else
		modal_tell(
		    m,
		    "validate: time error %.3g %% (rms of model - measured over measured), FRF "
		    "error %.3g (rms log-magnitude ratio over %d lines, %.3g..%.3g Hz, coherence > "
		    "%g), %d mode%s, rigid %s",
		    100 * m->val.time_error, m->val.frf_error, lines, MODAL_VAL_BAND_LO * f_hi,
		    MODAL_VAL_BAND_HI * f_hi, MODAL_VAL_COH, id.nm, id.nm == 1 ? "" : "s",
		    modal_params[MODAL_RIGID].choices[m->val.rigid]);
	return 0;
}

void modal_validate_record(const lab_model *m, lab_reading *r, strbuf *out)
{
	const modal_valid *v = &m->val;

	if (!v->valid)
		return;
	reading_num(r, "val_s", v->seconds);
	reading_num(r, "val_level", v->level);
	reading_num(r, "frf_error", v->frf_error);
	if (isfinite(v->time_error))
		reading_num(r, "time_error", v->time_error);
	else
		reading_text(r, "time_error_na",
			     "the identified model diverges under this excitation");
	reading_num(r, "modes_kept", v->kept);
	reading_text(r, "val_rigid", modal_params[MODAL_RIGID].choices[v->rigid]);
	if (v->overlay)
		reading_add_trace(r, trace_copy(v->overlay));
	if (isfinite(v->time_error))
		sb_printf(out, "validate: time error %.3g %%, FRF error %.3g", 100 * v->time_error,
			  v->frf_error);
	else
		sb_printf(out,
			  "validate: the identified model diverges (no time error), FRF error "
			  "%.3g",
			  v->frf_error);
}
