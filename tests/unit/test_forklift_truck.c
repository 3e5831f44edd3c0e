/*
 * tests/unit/test_forklift_truck.c - the real truck behind the forklift
 * bench's record (labs/forklift_truck.h), against the exact linear
 * response (fk_simulate, the matrix exponential: another computation than
 * the record's modal sum and stepping) and against figures written here:
 *
 *  - ideal 1 is fk_simulate with the hidden values, to the bit, for both
 *    models;
 *  - ideal 0 with every effect off is the exact linear response (N = 30)
 *    to the complex modal sum's accuracy; the cylinder's softening alone
 *    is a linear truck too (k3 (1 - soft)), so the stepped correction is
 *    checked against fk_simulate with that k3, and the mast's frequency,
 *    from the record's zero crossings, falls;
 *  - lift-off: static loads from the moments written here, the linear
 *    tyre forces from fk_run's states, the tip speed at which a tyre's
 *    dynamic force reaches its static load: below it no lift-off and the
 *    record is the linear one, above it lift-off and it is not;
 *  - the tyres' and the cylinder's hardening are quadratic: their
 *    departure from the linear record grows as the knock squared;
 *  - friction: a Coulomb force takes the same decrement whatever the
 *    amplitude, so a small knock dies faster, relatively, than a large;
 *  - the gauge: regressing the noisy record on the noise-free one and on
 *    t gives the calibration 0.97, the drift 0.1 MPa/s with the seed's
 *    sign, and 0.5 MPa rms of noise;
 *  - the same seed gives the same record, another seed another; refusals.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../../labs/forklift_truck.h"
#include "check.h"

#define RATE 500.0
#define NS   2600

static const fkt_hidden seed_truck = { 3.8e6, 4.2e6, 8.8e6, 3.2e3, 2.8e3, 2.2e4 };

static fk_truck with_hidden(const fk_truck *b, const fkt_hidden *h, int N)
{
	fk_truck t = *b;

	t.k1 = h->k1;
	t.k2 = h->k2;
	t.k3 = h->k3;
	t.c1 = h->c1;
	t.c2 = h->c2;
	t.c3 = h->c3;
	t.N = N;
	return t;
}

static double max_diff(const double *a, const double *b, long n)
{
	double m = 0;

	for (long k = 0; k < n; k++)
		m = fmax(m, fabs(a[k] - b[k]));
	return m;
}

static double rms_diff(const double *a, const double *b, long n)
{
	double s = 0;

	for (long k = 0; k < n; k++)
		s += (a[k] - b[k]) * (a[k] - b[k]);
	return sqrt(s / n);
}

static double peak(const double *a, long n)
{
	double m = 0;

	for (long k = 0; k < n; k++)
		m = fmax(m, fabs(a[k]));
	return m;
}

/* The frequency of a record from its zero crossings (linear interpolation
 * between samples) after t0 (Hz). */
static double crossing_hz(const double *s, long n, double rate, double t0)
{
	double first = -1, last = -1;
	int count = 0;

	for (long k = (long)(t0 * rate); k + 1 < n; k++)
		if ((s[k] < 0) != (s[k + 1] < 0)) {
			double tc = (k + s[k] / (s[k] - s[k + 1])) / rate;

			if (first < 0)
				first = tc;
			last = tc;
			count++;
		}
	return count > 1 ? (count - 1) / (2 * (last - first)) : NAN;
}

/* The linear truck's tyre forces, from fk_run's states. */
typedef struct tyres {
	const fk_truck *t;
	double least[2]; /* the most negative dynamic (compression) force */
} tyres;

static void tyre_sample(void *ctx, size_t k, const double *v, size_t n)
{
	tyres *ty = ctx;
	const fk_truck *t = ty->t;
	const double arm[2] = { t->l1, -t->l2 }, kk[2] = { t->k1, t->k2 }, cc[2] = { t->c1, t->c2 };

	(void)k;
	for (int i = 0; i < 2; i++) {
		/* compression: the body going down at the tyre */
		double s = -(v[0] + arm[i] * v[1]), sd = -(v[n] + arm[i] * v[n + 1]);

		ty->least[i] = fmin(ty->least[i], kk[i] * s + cc[i] * sd);
	}
}

int main(void)
{
	static double a[NS], b[NS], c[NS], d[NS];
	fk_truck bench;
	const fkt_hidden *h = &seed_truck;
	fkt_effects fx;
	fkt_info info;
	const char *why = NULL;
	long n, ne;

	fk_truck_defaults(&bench);

	/* ---- ideal 1: the model itself ---- */
	for (int el = 0; el <= 1; el++) {
		fkt_hidden other = { 5e6, 3e6, 12e6, 2500, 4000, 4e4 };
		fk_truck t;

		bench.N = 12;
		t = with_hidden(&bench, &other, 12);
		n = fkt_record(&bench, &other, el, 0.8, 5, RATE, 7, 1, 1, a, NS, &why);
		ne = fk_simulate(&t, el, 0.8, 5, RATE, b, NS);
		check(n == 2501 && ne == n && memcmp(a, b, (size_t)n * sizeof *a) == 0,
		      "ideal 1 (%s, N = 12) is fk_simulate with the hidden values, to the bit",
		      el ? "elastic" : "rigid");
	}
	bench.N = 30;

	/* ---- ideal 0, every effect off: the exact linear response ---- */
	{
		fk_truck t = with_hidden(&bench, h, FKT_N);
		clock_t t0;
		double sec, e;

		fkt_effects_none(&fx);
		t0 = clock();
		n = fkt_record_with(&bench, h, &fx, 0.8, 5, RATE, 1, a, NS, &info, &why);
		sec = (double)(clock() - t0) / CLOCKS_PER_SEC;
		ne = fk_simulate(&t, 1, 0.8, 5, RATE, b, NS);
		e = max_diff(a, b, n);
		/* measured 2.7e-4 MPa of a 44.8 MPa peak: the complex modes'
		 * conditioning, not the stepping (nothing is stepped here) */
		check(n == ne && e < 1e-3,
		      "effects off = the exact linear response: %.2e MPa of %.1f", e, peak(b, n));
		printf(
		    "# effects off, 5 s at 500 Hz: %.3f s, %d modes in the basis (top %.0f Hz)\n",
		    sec, info.modes, info.f_top_hz);
		check(info.modes >= 4 && info.f_top_hz < 400,
		      "the basis holds the truck's modes below 400 Hz: %d", info.modes);

		/* the real truck's record, all effects, no noise: its time and
		 * its departure from the linear one, for the report */
		fkt_effects_real(&fx, 0);
		t0 = clock();
		n = fkt_record_with(&bench, h, &fx, 0.8, 5, RATE, 1, c, NS, &info, &why);
		sec = (double)(clock() - t0) / CLOCKS_PER_SEC;
		printf("# all effects, 5 s at 500 Hz: %.3f s, %lu steps; departs %.2f MPa rms from "
		       "the linear record\n",
		       sec, info.steps, rms_diff(c, b, n));
		check(n == 2501 && rms_diff(c, b, n) > 0.1 && rms_diff(c, b, n) < 0.3 * 19,
		      "the real truck departs from the model, but by less than a third of its rms");
	}

	/* ---- the cylinder's softening: a linear truck of k3 (1 - soft) ---- */
	{
		fkt_hidden soft = *h;
		fk_truck t;
		double e, f0, f1;

		fkt_effects_none(&fx);
		fx.cyl_soft = 0.02;
		soft.k3 = h->k3 * (1 - 0.02);
		t = with_hidden(&bench, &soft, FKT_N);
		n = fkt_record_with(&bench, h, &fx, 0.8, 5, RATE, 1, a, NS, &info, &why);
		ne = fk_simulate(&t, 1, 0.8, 5, RATE, b, NS);
		e = max_diff(a, b, n);
		/* measured 0.112 MPa (of the softening's 3 MPa rms effect, a
		 * 44.8 MPa peak): the correction on 6 modes and the left-out
		 * modes' quasi-static part; 0.080 with 8 modes, 0.077 with 11 */
		check(n == ne && e < 0.15,
		      "stepped: a 2 %% softer cylinder = fk_simulate with 0.98 k3: "
		      "%.2e MPa (%lu steps)",
		      e, info.steps);
		t = with_hidden(&bench, h, FKT_N);
		fk_simulate(&t, 1, 0.8, 5, RATE, c, NS);
		f0 = crossing_hz(c, n, RATE, 0.5);
		f1 = crossing_hz(a, n, RATE, 0.5);
		/* sqrt(0.98) = 0.99 if the cylinder alone held the mast; the
		 * mast's own bending in series takes some of it */
		check(f1 / f0 < 1 - 0.02 / 8 && f1 / f0 >= sqrt(1 - 0.02) - 1e-3,
		      "the mast's frequency falls: %.4f -> %.4f Hz (ratio %.5f)", f0, f1, f1 / f0);
		check_rel(f1, crossing_hz(b, n, RATE, 0.5), 1e-4,
			  "... as the linear truck's with 0.98 k3");
	}

	/* ---- lift-off ---- */
	{
		fk_truck t = with_hidden(&bench, h, FKT_N);
		const double g = 9.81, W = (t.m + t.m1 + t.m2) * g;
		double P[2], Pl[3], vstar = INFINITY, e;
		tyres ty = { &t, { 0, 0 } };

		/* moments about the rear tyre: the body at C, the mast above
		 * the front axle, the load l6 ahead of it */
		P[0] = (t.m * t.l2 + t.m1 * (t.l1 + t.l2) + t.m2 * (t.l1 + t.l6 + t.l2)) * g /
		       (t.l1 + t.l2);
		P[1] = W - P[0];
		int ok = fkt_static_loads(&t, Pl, NULL) == 0;

		check(ok && fabs(Pl[0] - P[0]) < 1e-9 * W && fabs(Pl[1] - P[1]) < 1e-9 * W &&
			  fabs(Pl[2] - t.m2 * g * t.l6 / (t.h4 * cos(t.alpha))) < 1e-9 * W,
		      "static loads %.0f, %.0f N (cylinder %.0f N)", P[0], P[1], Pl[2]);
		fk_run(&t, 1, 1.0, 5, RATE, a, NULL, NS, tyre_sample, &ty, NULL);
		for (int i = 0; i < 2; i++)
			if (ty.least[i] < 0)
				vstar = fmin(vstar, P[i] / -ty.least[i]); /* linear in the knock */
		printf("# lift-off from a knock of %.3f m/s (linear tyre forces)\n", vstar);
		fkt_effects_none(&fx);
		fx.lift_off = 1;
		for (int side = 0; side < 2; side++) {
			double v = vstar * (side ? 1.1 : 0.95);
			fk_truck tl = t;

			n = fkt_record_with(&bench, h, &fx, v, 5, RATE, 1, a, NS, &info, &why);
			fk_simulate(&tl, 1, v, 5, RATE, b, NS);
			e = max_diff(a, b, n);
			if (!side)
				check(info.lifted[0] + info.lifted[1] == 0 && e < 1e-3,
				      "at %.3f m/s no tyre lifts, and the record is linear (%.1e "
				      "MPa)",
				      v, e);
			else
				check(
				    info.lifted[0] + info.lifted[1] > 0 && e > 1e-2 &&
					fmin(info.min_tyre_force[0], info.min_tyre_force[1]) >= 0,
				    "at %.3f m/s a tyre lifts (%ld, %ld samples), never pulls, and "
				    "the record departs by %.3f MPa",
				    v, info.lifted[0], info.lifted[1], e);
		}
	}

	/* ---- hardening: quadratic, so the departure goes as the knock^2 ---- */
	for (int which = 0; which < 2; which++) {
		fk_truck t = with_hidden(&bench, h, FKT_N);
		double dep[2];

		fkt_effects_none(&fx);
		if (which)
			fx.cyl_harden = 0.05;
		else
			fx.tyre_harden = 0.1;
		for (int i = 0; i < 2; i++) {
			double v = 0.05 * (i + 1); /* far below lift-off */

			n = fkt_record_with(&bench, h, &fx, v, 2, RATE, 1, a, NS, &info, &why);
			fk_simulate(&t, 1, v, 2, RATE, b, NS);
			dep[i] = rms_diff(a, b, n);
		}
		/* a second-order term: the departure's leading part is v^2 */
		check_rel(dep[1] / dep[0], 4, 0.1, "%s: departure %.2e -> %.2e MPa as v doubles",
			  which ? "the cylinder's hardening" : "the tyres' hardening", dep[0],
			  dep[1]);
	}

	/* ---- friction: the same decrement at any amplitude ---- */
	{
		fk_truck t = with_hidden(&bench, h, FKT_N);
		double late[2];

		fkt_effects_none(&fx);
		fx.friction = 6;
		for (int i = 0; i < 2; i++) {
			double v = i ? 0.8 : 0.1, sf = 0, sl = 0;
			long k0 = (long)(1.0 * RATE);

			n = fkt_record_with(&bench, h, &fx, v, 2, RATE, 1, a, NS, &info, &why);
			fk_simulate(&t, 1, v, 2, RATE, b, NS);
			for (long k = k0; k < n; k++) {
				sf += a[k] * a[k];
				sl += b[k] * b[k];
			}
			late[i] = sqrt(sf / sl); /* the second second's rms against linear */
		}
		check(late[0] < late[1] && late[1] < 1 && late[0] < 0.97,
		      "friction: the second second keeps %.3f of the linear rms after a 0.1 m/s "
		      "knock, %.3f after 0.8 m/s",
		      late[0], late[1]);
	}

	/* ---- the gauge: calibration, drift and noise ---- */
	{
		double A[3][3] = { { 0 } }, y[3] = { 0 }, x[3], res = 0;

		fkt_effects_real(&fx, 1);
		check(fx.noise_rms == 0.5 && fx.drift_rate == 0.1 && fx.cal == 0.97,
		      "the gauge's constants are the reference's: 0.5 MPa, 0.1 MPa/s, 0.97");
		n = fkt_record(&bench, h, 1, 0.8, 5, RATE, 11, 0, 0, a, NS, &why);
		fkt_record_with(&bench, h, &fx, 0.8, 5, RATE, 11, b, NS, &info, &why);
		/* least squares b = x0 a + x1 t + x2, by the normal equations */
		for (long k = 0; k < n; k++) {
			double r[3] = { a[k], k / RATE, 1 };

			for (int i = 0; i < 3; i++) {
				y[i] += r[i] * b[k];
				for (int j = 0; j < 3; j++)
					A[i][j] += r[i] * r[j];
			}
		}
		for (int i = 0; i < 3; i++) { /* Gauss-Jordan, 3 x 3 */
			for (int r = 0; r < 3; r++) {
				double f;

				if (r == i)
					continue;
				f = A[r][i] / A[i][i];
				for (int j = 0; j < 3; j++)
					A[r][j] -= f * A[i][j];
				y[r] -= f * y[i];
			}
		}
		for (int i = 0; i < 3; i++)
			x[i] = y[i] / A[i][i];
		for (long k = 0; k < n; k++) {
			double r = b[k] - x[0] * a[k] - x[1] * k / RATE - x[2];

			res += r * r;
		}
		res = sqrt(res / (n - 3));
		check_abs(x[0], 0.97, 1e-3, "the record's calibration");
		/* the slope's standard error: 0.5 / (sqrt(n) sd(t)) = 0.007 */
		check_abs(x[1], 0.1 * info.drift_sign, 0.03, "the record's drift, MPa/s");
		check_abs(x[2], 0, 0.1, "no offset at t = 0");
		check_rel(res, 0.5, 0.05, "the gauge's noise, MPa rms");
	}

	/* ---- seeds ---- */
	n = fkt_record(&bench, h, 1, 0.8, 1, RATE, 3, 0, 1, a, NS, &why);
	fkt_record(&bench, h, 1, 0.8, 1, RATE, 3, 0, 1, b, NS, &why);
	fkt_record(&bench, h, 1, 0.8, 1, RATE, 4, 0, 1, c, NS, &why);
	check(n == 501 && memcmp(a, b, (size_t)n * sizeof *a) == 0,
	      "the same seed, the same record");
	check(rms_diff(a, c, n) > 0.3, "another seed, another record (%.2f MPa rms apart)",
	      rms_diff(a, c, n));

	/* ---- refusals, with nothing written ---- */
	{
		struct {
			fkt_hidden h;
			double tip, T, rate;
			size_t room;
			const char *what;
		} bad[] = {
			{ { 0, 4.2e6, 8.8e6, 3.2e3, 2.8e3, 2.2e4 }, 0.8, 5, 500, NS, "k1 = 0" },
			{ { 3.8e6, 4.2e6, -1, 3.2e3, 2.8e3, 2.2e4 }, 0.8, 5, 500, NS, "k3 < 0" },
			{ { 3.8e6, 4.2e6, 8.8e6, 3.2e3, 2.8e3, 0 }, 0.8, 5, 500, NS, "c3 = 0" },
			{ { 3.8e6, 4.2e6, 8.8e6, NAN, 2.8e3, 2.2e4 }, 0.8, 5, 500, NS, "c1 NaN" },
			{ seed_truck, 0.8, 0, 500, NS, "T = 0" },
			{ seed_truck, 0.8, 60.5, 500, NS, "T = 60.5 s" },
			{ seed_truck, 0.8, 5, 49, NS, "rate 49 Hz" },
			{ seed_truck, 0.8, 5, 1.01e4, NS, "rate 10.1 kHz" },
			{ seed_truck, 10.5, 5, 500, NS, "tip 10.5 m/s" },
			{ seed_truck, NAN, 5, 500, NS, "tip NaN" },
			{ seed_truck, 0.8, 5, 500, 0, "no room" },
		};

		for (size_t i = 0; i < sizeof bad / sizeof *bad; i++)
			for (int ideal = 0; ideal <= 1; ideal++) {
				for (int k = 0; k < NS; k++)
					d[k] = 12345;
				why = NULL;
				n = fkt_record(&bench, &bad[i].h, 1, bad[i].tip, bad[i].T,
					       bad[i].rate, 1, ideal, 1, d, bad[i].room, &why);
				check(n == -1 && why && d[0] == 12345 && d[NS - 1] == 12345,
				      "refused (ideal %d): %s: %s", ideal, bad[i].what,
				      why ? why : "(no reason)");
			}
		{
			fk_truck tip = bench;

			tip.l6 = -5; /* the load so far behind that the front tyres lift */
			n = fkt_record(&tip, h, 1, 0.8, 5, RATE, 1, 0, 0, d, NS, &why);
			check(n == -1 && d[0] == 12345, "refused: a truck that tips over: %s",
			      n == -1 ? why : "");
		}
	}
	/* the corners: a soft truck and a stiff one still give finite records */
	{
		const fkt_hidden corner[2] = { { 0.5e6, 0.5e6, 1e6, 500, 500, 2e3 },
					       { 10e6, 10e6, 20e6, 10e3, 10e3, 2e5 } };

		for (int i = 0; i < 2; i++) {
			double p;

			n = fkt_record(&bench, &corner[i], 1, 0.8, 2, RATE, 5, 0, 1, a, NS, &why);
			p = peak(a, n > 0 ? n : 0);
			check(n == 1001 && isfinite(p) && p > 1 && p < 500,
			      "the %s corner of the bounds records (peak %.1f MPa)",
			      i ? "stiff" : "soft", p);
		}
	}
	return check_done();
}
