/*
 * labs/modal_fit.c - the modal bench's NL-RDM fit (labs/modal_fit.h): pure
 * functions of the samples they are given.
 *
 * Integration. A resonant decay starts at its largest and ends near rest,
 * so the record is nothing like periodic: integrating in the frequency
 * domain would treat it as one period of a periodic signal, and the step
 * between its ends, divided by j w, leaks into every bin; the high-pass such
 * a scheme needs against drift would also shift the phase of the 0.4 Hz
 * rigid mode the bench has. Integrating in time and taking off a fitted
 * low-order polynomial removes just what an offset and a slow drift of the
 * accelerometer become (a polynomial one degree higher per integral, with
 * the unknown constants of integration among its terms), and touches the
 * signal only by its own projection on those few polynomials, a part in
 * 1/(w T) or so for a record T of many cycles. The integral is the
 * fourth-order rule (exact for cubics) so that at the bench's 256 Hz a 10 Hz
 * mode (w h = 0.25) loses 1e-5 of its amplitude, where the trapezoid rule
 * would lose 0.5 %, as much as the fit of k is allowed in all.
 *
 * The fit. Eq (5) is linear in c_r, k_r and the A's once p, p', p'' are
 * known, so it is one linear least-squares problem. Its columns have
 * different units (N s/m, N/m, N/m^3...), so they are scaled to unit length
 * before their singular values are compared: then a small singular value
 * means a combination of terms the readings cannot tell apart, not a term
 * that happens to be measured in small units.
 *
 * The drift columns. Readings integrated by mf_integrate are the truth less
 * polynomials in time (e_a, e_v, e_x, of degrees drift, drift + 1,
 * drift + 2), so eq (5)'s residual gains m e_a + c e_v + k e_x, itself a
 * polynomial: fitted as unknowns of their own, these columns take it up
 * instead of letting it bend c and k. Only the linear part is taken up so:
 * the cubic's 3 A p^2 e_x is not a polynomial, and is left small by keeping
 * e_x small (records of many cycles).
 */
#include "modal_fit.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_multifit.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int mf_finite(const double *x, size_t n)
{
	for (size_t i = 0; i < n; i++)
		if (!isfinite(x[i]))
			return 0;
	return 1;
}

int mf_pinv(const double *phi, size_t n, size_t nr, double *pinv, const char **why)
{
	gsl_matrix *u;
	gsl_matrix *v;
	gsl_vector *s, *work;
	gsl_error_handler_t *old;
	int rc = 0;

	if (!phi || !pinv || nr == 0 || n < nr) {
		*why = "the modal matrix needs at least as many sensors as modes, and a mode";
		return -1;
	}
	if (!mf_finite(phi, n * nr)) {
		*why = "the modal matrix holds a number that is not finite";
		return -1;
	}
	u = gsl_matrix_alloc(n, nr);
	v = gsl_matrix_alloc(nr, nr);
	s = gsl_vector_alloc(nr);
	work = gsl_vector_alloc(nr);
	for (size_t i = 0; i < n; i++)
		for (size_t j = 0; j < nr; j++)
			gsl_matrix_set(u, i, j, phi[i * nr + j]);
	old = gsl_set_error_handler_off();
	if (gsl_linalg_SV_decomp(u, v, s, work) != GSL_SUCCESS) {
		*why = "the modal matrix's SVD failed";
		rc = -1;
	} else if (!(gsl_vector_get(s, nr - 1) > MF_RCOND * gsl_vector_get(s, 0))) {
		/* pinv would then amplify sensor noise without bound along the
		 * lost direction: refuse rather than give a p that means nothing. */
		*why = "the modal matrix's mode shapes are not independent at these sensors";
		rc = -1;
	}
	gsl_set_error_handler(old);
	if (rc == 0)
		for (size_t i = 0; i < nr; i++)
			for (size_t j = 0; j < n; j++) {
				double sum = 0;

				for (size_t k = 0; k < nr; k++)
					sum += gsl_matrix_get(v, i, k) * gsl_matrix_get(u, j, k) /
					       gsl_vector_get(s, k);
				pinv[i * n + j] = sum;
			}
	gsl_vector_free(work);
	gsl_vector_free(s);
	gsl_matrix_free(v);
	gsl_matrix_free(u);
	return rc;
}

void mf_apply(const double *a, size_t rows, size_t cols, const double *x, size_t ns, double *y)
{
	for (size_t k = 0; k < ns; k++)
		for (size_t i = 0; i < rows; i++) {
			double sum = 0;

			for (size_t j = 0; j < cols; j++)
				sum += a[i * cols + j] * x[k * cols + j];
			y[k * rows + i] = sum;
		}
}

void mf_modal_force(const double *phi, size_t n, size_t nr, const double *force, size_t ns,
		    double *f)
{
	for (size_t k = 0; k < ns; k++)
		for (size_t r = 0; r < nr; r++) {
			double sum = 0;

			for (size_t i = 0; i < n; i++)
				sum += phi[i * nr + r] * force[k * n + i];
			f[k * nr + r] = sum;
		}
}

/* out = the running integral of y (ns samples dt apart) from 0, by the
 * fourth-order rule: the interval k..k+1 weighs its four nearest samples
 * (-1, 13, 13, -1)/24 inside, (9, 19, -5, 1)/24 at either end. */
static void mf_cumulate(const double *y, size_t ns, double dt, double *out)
{
	out[0] = 0;
	for (size_t k = 0; k + 1 < ns; k++) {
		double step;

		if (k == 0)
			step = 9 * y[0] + 19 * y[1] - 5 * y[2] + y[3];
		else if (k + 2 == ns)
			step = 9 * y[k + 1] + 19 * y[k] - 5 * y[k - 1] + y[k - 2];
		else
			step = -y[k - 1] + 13 * y[k] + 13 * y[k + 1] - y[k + 2];
		out[k + 1] = out[k] + dt / 24 * step;
	}
}

/* Takes off y its least-squares polynomial of degree deg in time, fitted in
 * u = 2 k / (ns - 1) - 1 over [-1, 1] so the powers stay of one size. */
static int mf_detrend(double *y, size_t ns, int deg)
{
	size_t np = (size_t)deg + 1;
	gsl_matrix *x = gsl_matrix_alloc(ns, np), *cov = gsl_matrix_alloc(np, np);
	gsl_vector *b = gsl_vector_alloc(ns), *c = gsl_vector_alloc(np);
	gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc(ns, np);
	double chisq;
	int rc;

	for (size_t k = 0; k < ns; k++) {
		double u = 2.0 * k / (ns - 1) - 1, pw = 1;

		for (size_t j = 0; j < np; j++, pw *= u)
			gsl_matrix_set(x, k, j, pw);
		gsl_vector_set(b, k, y[k]);
	}
	rc = gsl_multifit_linear(x, b, c, cov, &chisq, w);
	if (rc == GSL_SUCCESS)
		for (size_t k = 0; k < ns; k++) {
			double u = 2.0 * k / (ns - 1) - 1, pw = 1, poly = 0;

			for (size_t j = 0; j < np; j++, pw *= u)
				poly += gsl_vector_get(c, j) * pw;
			y[k] -= poly;
		}
	gsl_multifit_linear_free(w);
	gsl_vector_free(c);
	gsl_vector_free(b);
	gsl_matrix_free(cov);
	gsl_matrix_free(x);
	return rc == GSL_SUCCESS ? 0 : -1;
}

int mf_integrate(const double *acc, size_t ns, double dt, int drift, double *acc_out, double *vel,
		 double *disp, const char **why)
{
	double *a, *v, *x;
	gsl_error_handler_t *old;
	int rc;

	if (!acc || ns < MF_MIN_SAMPLES) {
		*why = "integration needs at least 16 acceleration samples";
		return -1;
	}
	if (!(dt > 0) || !isfinite(dt)) {
		*why = "the sample interval must be a positive number";
		return -1;
	}
	if (drift < 0 || drift > MF_MAX_DRIFT) {
		*why = "the acceleration's drift degree must be 0 to 3";
		return -1;
	}
	if (!mf_finite(acc, ns)) {
		*why = "the acceleration holds a number that is not finite";
		return -1;
	}
	/* Worked in scratch, so a failure leaves vel and disp as they were. */
	a = malloc(3 * ns * sizeof *a);
	if (!a) {
		*why = "out of memory";
		return -1;
	}
	v = a + ns;
	x = v + ns;
	memcpy(a, acc, ns * sizeof *a);
	old = gsl_set_error_handler_off();
	/* The raw acceleration is integrated, not the detrended one: the
	 * velocity's own polynomial takes off the drift's integral whole. */
	mf_cumulate(acc, ns, dt, v);
	rc = mf_detrend(a, ns, drift);
	if (rc == 0)
		rc = mf_detrend(v, ns, drift + 1);
	if (rc == 0) {
		mf_cumulate(v, ns, dt, x);
		rc = mf_detrend(x, ns, drift + 2);
	}
	gsl_set_error_handler(old);
	if (rc == 0) {
		if (acc_out)
			memcpy(acc_out, a, ns * sizeof *a);
		if (vel)
			memcpy(vel, v, ns * sizeof *v);
		if (disp)
			memcpy(disp, x, ns * sizeof *x);
	} else {
		*why = "the drift's polynomial fit failed";
	}
	free(a);
	return rc;
}

/* Eq (6)'s terms: at most two modes, total degree 2 or 3. */
static int mf_term_ok(const mf_term *t, size_t nr)
{
	if (t->s < 0 || (size_t)t->s >= nr || t->i < 1)
		return 0;
	if (t->j == 0)
		return t->i >= 2 && t->i <= 3;
	return t->j >= 1 && t->s < t->t && (size_t)t->t < nr && t->i + t->j >= 2 &&
	       t->i + t->j <= 3;
}

static double mf_pow(double x, int n)
{
	double y = 1;

	while (n-- > 0)
		y *= x;
	return y;
}

double mf_term_value(const mf_term *term, const double *p)
{
	double v = mf_pow(p[term->s], term->i);

	return term->j ? v * mf_pow(p[term->t], term->j) : v;
}

static int mf_factor(char *buf, size_t size, int mode, int power)
{
	return power == 1 ? snprintf(buf, size, "p%d", mode + 1)
			  : snprintf(buf, size, "p%d^%d", mode + 1, power);
}

int mf_term_name(const mf_term *term, char *buf, size_t size)
{
	int n;

	if (!mf_term_ok(term, MF_MAX_MODES) || size == 0)
		return -1;
	n = mf_factor(buf, size, term->s, term->i);
	if (term->j && n >= 0 && (size_t)n + 1 < size) {
		buf[n] = ' ';
		mf_factor(buf + n + 1, size - n - 1, term->t, term->j);
	}
	return 0;
}

int mf_basis(size_t nr, int min_deg, int max_deg, mf_term *terms, size_t max, const char **why)
{
	size_t n = 0;

	if (nr == 0 || nr > MF_MAX_MODES) {
		*why = "the basis needs 1 to 8 modes";
		return -1;
	}
	if (min_deg < 2 || max_deg > 3 || min_deg > max_deg) {
		*why = "eq (6)'s nonlinear terms are of degree 2 or 3";
		return -1;
	}
	/* Counted first, so that a short array is refused and left alone. */
	for (int d = min_deg; d <= max_deg; d++)
		n += nr + nr * (nr - 1) / 2 * (size_t)(d - 1);
	if (!terms || n > max) {
		*why = "the basis has more terms than the room given for them";
		return -1;
	}
	n = 0;
	for (int d = min_deg; d <= max_deg; d++) {
		for (size_t s = 0; s < nr; s++)
			terms[n++] = (mf_term){ (int)s, d, 0, 0 };
		for (size_t s = 0; s < nr; s++)
			for (size_t t = s + 1; t < nr; t++)
				for (int i = d - 1; i >= 1; i--)
					terms[n++] = (mf_term){ (int)s, i, (int)t, d - i };
	}
	return (int)n;
}

/* The name of column col of mode r's regressor. */
static void mf_column_name(size_t r, const mf_term *terms, size_t nterms, size_t col, char *buf,
			   size_t size)
{
	if (col >= nterms + 2)
		snprintf(buf, size, "the drift's u^%zu", col - nterms - 2);
	else if (col == 0)
		snprintf(buf, size, "c (p%zu')", r + 1);
	else if (col == 1)
		snprintf(buf, size, "k (p%zu)", r + 1);
	else if (mf_term_name(&terms[col - 2], buf, size) != 0)
		snprintf(buf, size, "term %zu", col - 1);
}

static int mf_refuse(mf_fit *fit, const char **why, const char *msg)
{
	if (fit) {
		snprintf(fit->why, sizeof fit->why, "%s", msg);
		*why = fit->why;
	} else {
		*why = msg;
	}
	return -1;
}

/* Fills fit for a regressor found singular: the column most involved in
 * the null direction v (np entries), and the sentence. */
static void mf_singular(mf_fit *fit, size_t r, const mf_term *terms, size_t np, const double *v,
			double ratio, int zero_col)
{
	char name[32];
	size_t best = 0, len;

	fit->c = fit->k = NAN;
	for (size_t j = 0; j < fit->nterms; j++)
		fit->A[j] = NAN;
	fit->rms = fit->rel = NAN;
	if (zero_col >= 0) {
		fit->singular = zero_col;
		mf_column_name(r, terms, fit->nterms, (size_t)zero_col, name, sizeof name);
		snprintf(fit->why, sizeof fit->why,
			 "%s cannot be identified: it is zero throughout these readings "
			 "(its mode never moves); drop it",
			 name);
		return;
	}
	for (size_t j = 1; j < np; j++)
		if (fabs(v[j]) > fabs(v[best]))
			best = j;
	fit->singular = (int)best;
	mf_column_name(r, terms, fit->nterms, best, name, sizeof name);
	len = (size_t)snprintf(fit->why, sizeof fit->why,
			       "%s cannot be identified from these readings (singular value %.2g "
			       "of the largest)",
			       name, ratio);
	/* The others in the same combination, so the user sees what it is
	 * confused with: any whose share of the null direction is a tenth of
	 * the largest's or more. */
	for (size_t j = 0; j < np && len < sizeof fit->why; j++) {
		if (j == best || fabs(v[j]) < 0.1 * fabs(v[best]))
			continue;
		mf_column_name(r, terms, fit->nterms, j, name, sizeof name);
		len += (size_t)snprintf(
		    fit->why + len, sizeof fit->why - len, "%s %s",
		    strstr(fit->why, ": it moves with") ? "," : ": it moves with", name);
	}
}

int mf_fit_mode(const double *p, const double *pd, const double *pdd, const double *fr, size_t ns,
		size_t nr, size_t r, double m_r, const mf_term *terms, size_t nterms, int drift_deg,
		mf_fit *fit, const char **why)
{
	size_t nd = drift_deg >= 0 ? (size_t)drift_deg + 1 : 0, np = nterms + 2 + nd;
	gsl_matrix *x, *v, *cov;
	gsl_vector *y, *s, *work, *coef;
	double norm[MF_MAX_COLS], vnull[MF_MAX_COLS];
	gsl_multifit_linear_workspace *mw;
	gsl_error_handler_t *old;
	double chisq, ss = 0, ssy = 0;
	int zero_col = -1, rc = 0;

	if (!p || !pd || !pdd || !fr || !fit)
		return mf_refuse(fit, why,
				 "the fit needs p, p', p'', the modal force and a result");
	if (nr == 0 || nr > MF_MAX_MODES || r >= nr)
		return mf_refuse(fit, why, "the mode fitted must be one of 1 to 8 modes kept");
	if (nterms > MF_MAX_TERMS || (nterms && !terms))
		return mf_refuse(fit, why, "too many nonlinear terms for one fit (64 at most)");
	for (size_t j = 0; j < nterms; j++)
		if (!mf_term_ok(&terms[j], nr))
			return mf_refuse(fit, why,
					 "a nonlinear term is not one of eq (6)'s (degree 2 or 3, "
					 "at most two modes, each a mode kept)");
	if (drift_deg < -1 || drift_deg > MF_MAX_DRIFT + 2)
		return mf_refuse(fit, why, "the drift's degree must be -1 (none) to 5");
	if (!(m_r > 0) || !isfinite(m_r))
		return mf_refuse(fit, why, "the modal mass must be a positive number");
	if (ns <= np)
		return mf_refuse(fit, why, "the fit needs more samples than unknowns");
	if (!mf_finite(p, ns * nr) || !mf_finite(pd, ns * nr) || !mf_finite(pdd, ns * nr) ||
	    !mf_finite(fr, ns))
		return mf_refuse(fit, why, "the readings hold a number that is not finite");

	x = gsl_matrix_alloc(ns, np);
	y = gsl_vector_alloc(ns);
	for (size_t k = 0; k < ns; k++) {
		const double *pk = p + k * nr;

		gsl_matrix_set(x, k, 0, pd[k * nr + r]);
		gsl_matrix_set(x, k, 1, pk[r]);
		for (size_t j = 0; j < nterms; j++)
			gsl_matrix_set(x, k, j + 2, mf_term_value(&terms[j], pk));
		for (size_t j = 0; j < nd; j++)
			gsl_matrix_set(x, k, nterms + 2 + j,
				       pow(2.0 * k / (ns - 1) - 1, (double)j));
		gsl_vector_set(y, k, fr[k] - m_r * pdd[k * nr + r]);
	}
	for (size_t j = 0; j < np; j++) {
		gsl_vector_view col = gsl_matrix_column(x, j);
		double nj = gsl_blas_dnrm2(&col.vector);

		norm[j] = nj;
		if (nj == 0) {
			if (zero_col < 0)
				zero_col = (int)j;
		} else {
			gsl_vector_scale(&col.vector, 1 / nj);
		}
	}
	memset(fit, 0, sizeof *fit);
	fit->nterms = nterms;
	fit->ndrift = nd;
	fit->singular = -1;
	if (zero_col >= 0) {
		fit->rank = -1;
		fit->cond = INFINITY;
		mf_singular(fit, r, terms, np, NULL, 0, zero_col);
		gsl_vector_free(y);
		gsl_matrix_free(x);
		*why = fit->why;
		return -1;
	}

	old = gsl_set_error_handler_off();
	{
		gsl_matrix *u = gsl_matrix_alloc(ns, np);

		v = gsl_matrix_alloc(np, np);
		s = gsl_vector_alloc(np);
		work = gsl_vector_alloc(np);
		gsl_matrix_memcpy(u, x);
		if (gsl_linalg_SV_decomp(u, v, s, work) != GSL_SUCCESS)
			rc = -1;
		gsl_matrix_free(u);
	}
	if (rc == 0) {
		double smax = gsl_vector_get(s, 0), smin = gsl_vector_get(s, np - 1);

		fit->rank = 0;
		for (size_t j = 0; j < np; j++)
			if (gsl_vector_get(s, j) > MF_RCOND * smax)
				fit->rank++;
		fit->cond = smin > 0 ? smax / smin : INFINITY;
		if ((size_t)fit->rank < np) {
			for (size_t j = 0; j < np; j++)
				vnull[j] = gsl_matrix_get(v, j, np - 1);
			mf_singular(fit, r, terms, np, vnull, smax > 0 ? smin / smax : 0, -1);
			rc = -2;
		}
	}
	if (rc == 0) {
		cov = gsl_matrix_alloc(np, np);
		coef = gsl_vector_alloc(np);
		mw = gsl_multifit_linear_alloc(ns, np);
		if (gsl_multifit_linear(x, y, coef, cov, &chisq, mw) != GSL_SUCCESS)
			rc = -1;
		else {
			fit->c = gsl_vector_get(coef, 0) / norm[0];
			fit->k = gsl_vector_get(coef, 1) / norm[1];
			for (size_t j = 0; j < nterms; j++)
				fit->A[j] = gsl_vector_get(coef, j + 2) / norm[j + 2];
			for (size_t j = 0; j < nd; j++)
				fit->drift[j] =
				    gsl_vector_get(coef, nterms + 2 + j) / norm[nterms + 2 + j];
		}
		gsl_multifit_linear_free(mw);
		gsl_vector_free(coef);
		gsl_matrix_free(cov);
	}
	gsl_set_error_handler(old);
	gsl_vector_free(work);
	gsl_vector_free(s);
	gsl_matrix_free(v);
	gsl_vector_free(y);
	gsl_matrix_free(x);
	if (rc == -1) {
		memset(fit, 0, sizeof *fit);
		return mf_refuse(fit, why, "the least-squares solution failed");
	}
	if (rc == -2) {
		*why = fit->why;
		return -1;
	}
	/* The residual in the readings' own units, worked again from the
	 * unscaled parameters, so that it is the misfit of what is reported. */
	for (size_t k = 0; k < ns; k++) {
		const double *pk = p + k * nr;
		double target = fr[k] - m_r * pdd[k * nr + r];
		double e = target - fit->c * pd[k * nr + r] - fit->k * pk[r];

		for (size_t j = 0; j < nterms; j++)
			e -= fit->A[j] * mf_term_value(&terms[j], pk);
		for (size_t j = 0; j < nd; j++)
			e -= fit->drift[j] * pow(2.0 * k / (ns - 1) - 1, (double)j);
		ss += e * e;
		ssy += target * target;
	}
	fit->rms = sqrt(ss / ns);
	fit->rel = ssy > 0 ? sqrt(ss / ssy) : 0;
	return 0;
}
