/*
 * tests/unit/test_servo_mesh.c - the servo gear's two deterministic
 * imperfections (labs/servo.md, "Beyond the textbook"), against their
 * closed forms, on with ideal 0 and off with ideal 1 whatever noise is:
 * the mesh stiffness's ripple at the tooth pass, and the play's variation
 * with the wheel's eccentricity.
 *
 * The reference's values, written here rather than taken from the model:
 * 160 teeth on the load's wheel, a mesh stiffness Cr (1 + 0.01 sin(160
 * theta2)), a half-play b0 (1 + 0.2 sin theta2).
 */
#include <complex.h>
#include <math.h>
#include <stdlib.h>

#include "../../labs/servo.h"
#include "check.h"

#define TEETH  160.0
#define RIPPLE 0.01
#define ECC    0.2

static void defaults(double *p)
{
	for (size_t i = 0; i < SERVO_NPARAMS; i++)
		p[i] = servo_params[i].def;
}

static servo_model *make(double ideal, double noise)
{
	double p[SERVO_NPARAMS];
	servo_model *m;

	defaults(p);
	p[SERVO_IDEAL] = ideal;
	p[SERVO_NOISE] = noise;
	m = servo_model_new(p, 7);
	if (!m) {
		check(0, "the model starts");
		exit(check_done());
	}
	return m;
}

static void go(servo_model *m, long ticks)
{
	char *cause = NULL;

	if (servo_model_advance(m, ticks, &cause)) {
		check(0, "advance: %s", cause);
		free(cause);
		exit(check_done());
	}
}

static void track(servo_model *m, enum servo_track kind, double rate, double hz)
{
	char *cause = NULL;

	if (servo_model_track(m, kind, rate, hz, &cause)) {
		check(0, "track: %s", cause);
		free(cause);
		exit(check_done());
	}
}

/* The twist past the play at a steady rate: its DFT at three
 * frequencies, its mean, and the load's mean rate. */
typedef struct twist_dft {
	long from;
	double b0, ecc;            /* the half-play and the eccentricity the closed form takes */
	double f[3];               /* Hz */
	double complex x[3], e[3]; /* sums of tw e^{-jwt} and of e^{-jwt} */
	double sum, w2;
	long n;
} twist_dft;

static void twist_tick(void *ctx, const servo_signals *s)
{
	twist_dft *d = ctx;
	double t = s->tick * LAB_DT;
	double tw = s->theta1 - s->theta2 - d->b0 * (1 + d->ecc * sin(s->theta2));

	if (s->tick <= d->from)
		return;
	for (int k = 0; k < 3; k++) {
		double complex e = cexp(-I * 2 * M_PI * d->f[k] * t);

		d->x[k] += tw * e;
		d->e[k] += e;
	}
	d->sum += tw;
	d->w2 += s->omega2;
	d->n++;
}

/* Closed loop at 60 mrad/s (the sheet's bias), the teeth on one flank: the
 * load's torque is F2 w2 + Mc, and the mesh passes teeth at 160 x 0.06 /
 * (2 pi) = 1.53 Hz, far below the gear's resonance (23 Hz), so the torque
 * stays the load's and the stiffness's ripple shows as a twist Mg / (Cr (1
 * + r sin(N theta2))): a transmission error of relative amplitude r at the
 * mesh frequency. Measured over 20 s, the mean taken out; the neighbours
 * 0.1 Hz either side are two bins off. */
static void mesh_run(double ideal, double noise, double *rel, double *f_mesh, double *leak,
		     double *mean_tw)
{
	servo_model *m = make(ideal, noise);
	twist_dft d = { 0 };
	double w2, amp;
	long win = 20000;

	d.b0 = 0.5e-3;
	d.ecc = ideal ? 0 : ECC;
	track(m, SERVO_TRACK_CONST, 60, 0);
	go(m, 10000);
	*f_mesh = TEETH * 0.060 / (2 * M_PI);
	d.f[0] = *f_mesh;
	d.f[1] = *f_mesh - 0.1;
	d.f[2] = *f_mesh + 0.1;
	d.from = 10000;
	servo_model_on_tick(m, twist_tick, &d);
	go(m, win);
	w2 = d.w2 / d.n;
	*mean_tw = d.sum / d.n;
	/* the mean taken out: over a window that is not whole periods it
	 * leaks 2 sin(pi f T) / (2 pi f T) of itself into each bin (2 % here) */
	for (int k = 0; k < 3; k++)
		d.x[k] -= *mean_tw * d.e[k];
	amp = 2 * cabs(d.x[0]) / d.n;
	*rel = amp / *mean_tw;
	*leak = 2 * fmax(cabs(d.x[1]), cabs(d.x[2])) / d.n / *mean_tw;
	check(fabs(w2 / 0.060 - 1) < 1e-3,
	      "ideal %g, noise %g: the load runs steadily at %.4f rad/s", ideal, noise, w2);
	servo_model_free(m);
}

static void test_mesh_ripple(void)
{
	double rel, f, leak, tw, want_tw = (500 * 0.060 + 1800) / 5.2e7;

	mesh_run(0, 0, &rel, &f, &leak, &tw);
	check(fabs(tw / want_tw - 1) < 0.01,
	      "ideal 0: the mean twist is the load's torque over Cr (%.4g rad, closed form %.4g)",
	      tw, want_tw);
	check(fabs(rel / RIPPLE - 1) < 0.05,
	      "ideal 0: the twist ripples at teeth x omega2 / (2 pi) = %.3f Hz by %.4f of its "
	      "mean (closed form %.4f)",
	      f, rel, RIPPLE);
	check(leak < 0.2 * rel, "and not a bin either side (%.4f)", leak);
	mesh_run(0, 1, &rel, &f, &leak, &tw);
	check(fabs(rel / RIPPLE - 1) < 0.05,
	      "ideal 0, noise 1: the same ripple (%.4f): it is the rig's", rel);
	mesh_run(1, 1, &rel, &f, &leak, &tw);
	check(rel < 0.01 * RIPPLE, "ideal 1: no ripple at %.3f Hz (%.2g of the mean)", f, rel);
}

/* The play at a reversal: while the teeth are apart, theta1 - theta2
 * sweeps from one flank to the other, 2 b(theta2) (the load stands in its
 * friction meanwhile and the motor crosses slowly, a few microradians a
 * tick). Gaps taken after settle only. */
typedef struct gap_watch {
	long settle;
	int in;
	double lo, hi, th2;
	long n;
	int gaps;
	double play[8], angle[8];
} gap_watch;

static void gap_tick(void *ctx, const servo_signals *s)
{
	gap_watch *g = ctx;
	double d = s->theta1 - s->theta2;

	if (s->tick < g->settle)
		return;
	if (s->contact == SERVO_GAP) {
		if (!g->in) {
			g->in = 1;
			g->lo = g->hi = d;
			g->th2 = 0;
			g->n = 0;
		}
		g->lo = fmin(g->lo, d);
		g->hi = fmax(g->hi, d);
		g->th2 += s->theta2;
		g->n++;
	} else if (g->in) {
		g->in = 0;
		if (g->gaps < 8) {
			g->play[g->gaps] = g->hi - g->lo;
			g->angle[g->gaps] = g->th2 / g->n;
			g->gaps++;
		}
	}
}

/* The load first turned to about theta2 = to (at 500 mrad/s), then
 * reversed at 2 mrad/s, 0.05 Hz: the plays measured at its reversals. */
static gap_watch play_at(double ideal, double to)
{
	servo_model *m = make(ideal, 0);
	gap_watch g = { 0 };
	long move = lround(fabs(to) / 0.5 * LAB_TICKS_PER_S);

	track(m, SERVO_TRACK_CONST, to > 0 ? 500 : -500, 0);
	go(m, move);
	track(m, SERVO_TRACK_SINE, 2, 0.05);
	g.settle = move + 15000;
	servo_model_on_tick(m, gap_tick, &g);
	go(m, 15000 + 45000);
	servo_model_free(m);
	return g;
}

static void test_eccentric_play(void)
{
	static const double angles[] = { M_PI / 2, -M_PI / 2 };
	double mean[2][2] = { { 0 } };

	for (int ideal = 0; ideal <= 1; ideal++)
		for (int a = 0; a < 2; a++) {
			gap_watch g = play_at(ideal, angles[a]);
			double worst = 0;

			for (int k = 0; k < g.gaps; k++) {
				double want =
				    2 * 0.5e-3 * (1 + (ideal ? 0 : ECC) * sin(g.angle[k]));

				worst = fmax(worst, fabs(g.play[k] / want - 1));
				mean[ideal][a] += g.play[k] / g.gaps;
			}
			check(
			    g.gaps >= 3 && worst < 0.01,
			    "ideal %d, the load near theta2 = %.2f rad (%.3f at the last gap): %d "
			    "reversals cross the play 2 b0 (1 + e sin theta2) within %.2f %% "
			    "(%.4f mrad at the last)",
			    ideal, angles[a], g.gaps ? g.angle[g.gaps - 1] : NAN, g.gaps,
			    100 * worst, g.gaps ? 1e3 * g.play[g.gaps - 1] : NAN);
		}
	check(fabs(mean[0][0] / mean[0][1] - (1 + ECC) / (1 - ECC)) < 0.02,
	      "ideal 0: the play is %.3f times as wide a half-turn on (closed form %.3f)",
	      mean[0][0] / mean[0][1], (1 + ECC) / (1 - ECC));
	check(fabs(mean[1][0] / mean[1][1] - 1) < 0.005,
	      "ideal 1: the same play at both angles (%.4f and %.4f mrad)", 1e3 * mean[1][0],
	      1e3 * mean[1][1]);
}

int main(void)
{
	test_mesh_ripple();
	test_eccentric_play();
	return check_done();
}
