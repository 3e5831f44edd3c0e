/*
 * labs/modal_rigid.c - a mode fitted at an MMIF dip, and the structure's
 * lowest mode from a random test (labs/modal.md, "Procedure"): the
 * free-free chain's rigid-body mode from the accelerance's mass line, and
 * the supported chain's support mode from a zoom. The low-level tests
 * (labs/modal_lowlevel.c, labs/modal_stepped.c) call it; it calls neither.
 *
 * Modal mass: at the dip the MMIF force f_r excites mode r alone, so the
 * fitted residue is B = phi_r (phi_r^T f_r) / m_r; with phi_r the real shape
 * (largest +1) m_r = (phi^T f_r)(phi^T phi) / (phi^T B).
 *
 * The rigid mode is at 0 Hz and has no dip: below the first flexible mode
 * H -> phi phi^T / m_rb, so its principal vector is the shape and its
 * scale the mass. The support mode (about 0.4 Hz on the defaults) has a
 * half-power band 2 zeta f of about a hundredth of a hertz: it is looked
 * for in the zoom, the same record in records as long as the test allows
 * (labs/modal_lowlevel.c, zoom_len), and fitted there like any mode. When
 * its band is under a line or two the fit finds no resonance: the mode is
 * then reported as not found, and the line says why, rather than a
 * frequency the lines cannot hold.
 */
#include "modal_bench.h"

#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* m_r from the fit (the header's note). */
static double modal_mass_of(const frf_mode *md, size_t no, size_t ni)
{
	double complex pb = 0;
	double pf = 0, pp = 0;

	for (size_t o = 0; o < no; o++) {
		pb += md->shape[o] * md->residue[o];
		pp += md->shape[o] * md->shape[o];
	}
	for (size_t i = 0; i < ni && i < no; i++)
		pf += md->shape[i] * md->force[i];
	return pb != 0 ? creal(pf * pp / pb) : NAN;
}

/* The mode at line k of f into mode r of fd. */
int modal_fit_mode(modal_found *fd, int r, const frf_matrix *f, size_t k, const double *force,
		   const char **why)
{
	size_t half = (size_t)lround(MODAL_FIT_BAND * (double)k);

	if (half < MODAL_FIT_MIN)
		half = MODAL_FIT_MIN;
	/* a dip a line or two off its resonance can leave the band's fit with
	 * none inside it (one realisation in some tens of the 3:1 pair's mode
	 * 1): the band twice as wide finds it */
	if (force ? frf_mode_under(f, k, half, force, &fd->mode[r], why) &&
			frf_mode_under(f, k, 2 * half, force, &fd->mode[r], why)
		  : frf_mode_at(f, k, half, &fd->mode[r], why) &&
			frf_mode_at(f, k, 2 * half, &fd->mode[r], why))
		return -1;
	fd->m[r] = modal_mass_of(&fd->mode[r], f->no, f->ni);
	fd->lines[r] = 2 * fd->mode[r].zeta * fd->mode[r].freq_hz / f->df;
	return 0;
}

/* The free-free rigid mode from the mass line: Re H = A + B w^2 + C w^4
 * fitted entry by entry on the lines from twice the force's high-pass to
 * half the first flexible mode; A = phi phi^T / m_rb, its principal vector
 * the shape. */
void modal_mass_line(modal_found *fd, const frf_matrix *f, double f_lo, double f_hi)
{
	size_t n = f->no, ka = (size_t)ceil(f_lo / f->df), kb = (size_t)floor(f_hi / f->df);
	double A[MODAL_MAXDOF][MODAL_MAXDOF] = { { 0 } }, v[MODAL_MAXDOF], pp = 0, pap = 0;
	frf_mode *md = &fd->mode[0];

	if (ka < 1)
		ka = 1;
	for (size_t o = 0; o < n; o++)
		for (size_t i = 0; i < f->ni && i < n; i++) {
			/* normal equations of the three terms in x = (w / w_hi)^2 */
			double N[3][4] = { { 0 } }, x[3] = { 0 };

			for (size_t k = ka; k <= kb && k < f->nline; k++) {
				double u = (double)k * f->df / f_hi,
				       b[3] = { 1, u * u, u * u * u * u };
				double y = creal(f->H[(k * n + o) * f->ni + i]);

				if (!isfinite(y))
					continue;
				for (int a = 0; a < 3; a++) {
					for (int c = 0; c < 3; c++)
						N[a][c] += b[a] * b[c];
					N[a][3] += b[a] * y;
				}
			}
			for (int c = 0; c < 3; c++)
				for (int r = c + 1; r < 3; r++) {
					double q = N[c][c] != 0 ? N[r][c] / N[c][c] : 0;

					for (int j = 0; j < 4; j++)
						N[r][j] -= q * N[c][j];
				}
			for (int c = 2; c >= 0; c--) {
				double s = N[c][3];

				for (int j = c + 1; j < 3; j++)
					s -= N[c][j] * x[j];
				x[c] = N[c][c] != 0 ? s / N[c][c] : 0;
			}
			A[o][i] = x[0];
		}
	/* the principal vector of the symmetric part, by power iteration */
	for (size_t i = 0; i < n; i++)
		v[i] = 1;
	for (int it = 0; it < 100; it++) {
		double w[MODAL_MAXDOF] = { 0 }, big = 0;

		for (size_t i = 0; i < n; i++)
			for (size_t j = 0; j < n; j++)
				w[i] += 0.5 * (A[i][j] + A[j][i]) * v[j];
		for (size_t i = 0; i < n; i++)
			if (fabs(w[i]) > fabs(big))
				big = w[i];
		for (size_t i = 0; i < n; i++)
			v[i] = big != 0 ? w[i] / big : 0;
	}
	memset(md, 0, sizeof *md);
	for (size_t i = 0; i < n; i++) {
		md->shape[i] = v[i];
		md->force[i] = NAN;
		pp += v[i] * v[i];
		for (size_t j = 0; j < n; j++)
			pap += v[i] * A[i][j] * v[j];
	}
	md->k0 = ka;
	md->k1 = kb;
	fd->m[0] = pap != 0 ? pp * pp / pap : NAN;
	fd->lines[0] = 0;
}

void modal_support_mode(lab_model *m, modal_found *fd, const frf_matrix *z, const char **why)
{
	size_t zl[1], kmax = (size_t)floor(0.5 * fd->mode[1].freq_hz / z->df);
	double *zm = xmalloc(z->nline * z->ni * sizeof *zm);
	int rc = -1;

	size_t nzd = 0;

	if (frf_mmif(z, zm, why) == 0 &&
	    (nzd = frf_dips(zm, z->ni, 0, kmax, MODAL_MMIF_DIP, 2, zl, NULL, 1)) == 1)
		rc = modal_fit_mode(fd, 0, z, zl[0], NULL, why);
	/* a fit at the dip that gives no positive modal mass found no mode
	 * there: the force, below the shakers' roll-off and less the
	 * armatures' push at the resonance, is near the gauges' floor */
	if (rc == 0 && !(fd->m[0] > 0 && isfinite(fd->m[0]) && fd->mode[0].zeta > 0))
		rc = -1;
	free(zm);
	if (rc) {
		/* the flexible modes stand; mode 1 is reported as not found */
		memset(&fd->mode[0], 0, sizeof fd->mode[0]);
		fd->mode[0].freq_hz = NAN;
		fd->mode[0].zeta = NAN;
		fd->m[0] = NAN;
		fd->lines[0] = NAN;
		if (nzd == 1)
			modal_tell(m,
				   "the support mode's dip in the zoom (%.4f Hz, lines %.4g Hz "
				   "apart) takes no resonance fit: its half-power band is "
				   "under a line or two; a longer test resolves it",
				   (double)zl[0] * z->df, z->df);
		else
			modal_tell(m,
				   "the support mode shows no dip in the zoom below %.3g Hz: "
				   "a longer test resolves it",
				   0.5 * fd->mode[1].freq_hz);
	}
}
