/*
 * labs/free.c - the free-vibration bench: a pinned bar on a spring, an added
 * mass, and a heated stylus writing the motion on a drum of teledeltos paper
 * (labs/free.md: the physics, and where every number comes from).
 *
 * Model: I th'' + c th' + Tf sgn(th') + K a^2 th = 0, with
 * I = mbar L^2/3 + M b^2 + mstylus L^2 + mspring a^2/3.
 * Coulomb friction is stick-slip, not smoothed: the bar slips in a direction
 * (mode +1 or -1) until its velocity comes to zero - an event located by the
 * integrator - and there either sticks, if the spring torque is within the
 * friction torque, or sets off the other way. That is what makes the damping
 * ratio read from small peaks larger than from large ones.
 *
 * Beyond the textbook (ideal 0): quadratic air drag, the spring's geometry
 * (sin th cos th), a bar not quite uniform (+-1 % in its own mbar L^2/3,
 * fixed per seed), the drum's start-up lag and 1 % speed ripple, and with
 * noise 1 the hand release's random velocity, the pen's line width, burn
 * gaps and scatter on the spring-test scale. The paper written while the
 * drum is still speeding up is not proportional to time: a reading says
 * from where on it was (drum_steady_mm) and the analysis starts there.
 */
#include "free.h"
#include "free_peaks.h"

#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/noise.h"
#include "../engine/ode.h"

#define G_ACC 9.81
#define DRUM_TAU 0.17        /* s: drum reaches 95 % speed in 0.5 s */
#define DRUM_RIPPLE 0.01     /* relative speed ripple, once per revolution */
#define DRUM_STEADY 0.005    /* within this of its speed the drum is up to it */
#define PEN_HALF_WIDTH 0.15  /* mm: half the 0.3 mm burnt line */
#define PEN_STEP 0.025       /* mm of paper at least between kept trace points */
#define GAP_PER_MM (1.0 / 150.0)
#define AIR_QUADRATIC 0.01   /* N m s^2/rad^2 */
#define RELEASE_JITTER 0.05  /* of the peak velocity */
#define SPRING_PRELOAD 1.5   /* N held by coils in contact */
#define SCALE_STEP 0.5       /* mm */
#define SCALE_SCATTER 0.25   /* mm, standard deviation */
#define SWING_TAU 0.15       /* s: how long the eye keeps a swing */

struct lab_model {
	double p[FREE_NPARAMS];
	int ideal, noise;
	/* equation of motion, from p */
	double I, inv_I, ka2, c, tf, cq, wn;
	double i_factor; /* bar non-uniformity, fixed for this rig */
	/* A class's rig (free_vary): the spring's rate, the viscous damping
	 * and the dry friction against their nominal values; 1 outside one. */
	double rig[FREE_NVARY];
	int mode;        /* +1/-1 slipping that way, 0 held by friction */
	double scale[2]; /* of th and w, for the integrator's error test */
	eng_system sys;
	eng_ode *ode;
	long tick;
	double th, w; /* state at tick */
	double tip;   /* mm */
	double swing;
	gsl_rng *rng_release, *rng_pen, *rng_scale;
	/* drum and stylus */
	double drum_v, drum_pos, drum_phase, ripple;
	int released, burning;
	double release_mm, paper; /* mm written since the release */
	double steady_mm;         /* paper written when the drum was last up to
				   * speed; -1 while it is not */
	int settling;             /* the drum may not be at its speed: look each
				   * tick (it only ever closes on it, so once
				   * there it stays until a set) */
	long release_tick;
	double last_kept, gap_left, gap_next;
	/* the trace being written: x and y of each kept point in whole
	 * steps of the grid, at most one per PEN_STEP of the paper; a
	 * reading packs it (lab_trace) */
	long long *pts;
	size_t npts, pts_cap;
	lab_scope scope;
	/* spring test */
	double load, ext;
};

static const char *const state_names[] = { "theta_rad", "omega_rad/s" };

static const lab_action free_actions[FREE_NACTIONS] = {
	[FREE_ACT_RELEASE] = { "release", "MM", 1, 1,
			       "pull the bar end down MM mm (negative: up) and let go; starts a "
			       "new trace" },
	[FREE_ACT_HANG] = { "hang", "KG", 1, 1,
			    "spring test: hang KG on the hanger (0 takes it off)" },
};

static const lab_readout free_readouts[] = {
	[FREE_RO_T] = { "t", "s", "%.2f", "simulated time" },
	[FREE_RO_TIP] = { "tip", "mm", "%+.2f", "stylus displacement, down positive" },
	[FREE_RO_DRUM] = { "drum", "mm/s", "%.1f", "drum surface speed" },
	[FREE_RO_PAPER] = { "paper", "mm", "%.0f", "trace written since the release" },
	[FREE_RO_LOAD] = { "load", "kg", "%.2f", "spring-test hanger" },
	[FREE_RO_EXT] = { "ext", "mm", "%.1f", "spring-test scale reading" },
};

/* The spring stays vertical while its end swings on a radius a, so its
 * torque goes as sin th cos th. Swings stay under 0.1 rad, where the series
 * to th^5 is exact to 1e-9 and costs no transcendental call per step. */
static double spring_torque(const lab_model *m, double th)
{
	double t2 = th * th;

	if (m->ideal)
		return m->ka2 * th;
	return m->ka2 * th * (1 - t2 * (2.0 / 3 - t2 * (2.0 / 15)));
}

/* Stylus height L sin th, by the same series. */
static inline double tip_mm(const lab_model *m, double th, const int ideal)
{
	double t2 = th * th;

	if (ideal)
		return 1000 * m->p[FREE_L] * th;
	return 1000 * m->p[FREE_L] * th * (1 - t2 * (1.0 / 6 - t2 * (1.0 / 120)));
}

static int free_rhs(double t, const double y[], double f[], void *params)
{
	const lab_model *m = params;
	double w = y[1];

	(void)t;
	f[0] = w;
	if (m->mode == 0) {
		f[0] = f[1] = 0;
		return GSL_SUCCESS;
	}
	f[1] = (-spring_torque(m, y[0]) - m->c * w - m->cq * w * fabs(w) - m->tf * m->mode) * m->inv_I;
	return GSL_SUCCESS;
}

/* The Jacobian, so that the driver can tell a stiff rig (heavy damping on a
 * light bar) and step it implicitly. */
static int free_jac(double t, const double y[], double *dfdy, double dfdt[], void *params)
{
	const lab_model *m = params;
	double t2 = y[0] * y[0], dspring = m->ka2;

	(void)t;
	if (!m->ideal)
		dspring = m->ka2 * (1 - t2 * (2.0 - t2 * (2.0 / 3)));
	dfdt[0] = dfdt[1] = 0;
	if (m->mode == 0) {
		dfdy[0] = dfdy[1] = dfdy[2] = dfdy[3] = 0;
		return GSL_SUCCESS;
	}
	dfdy[0] = 0;
	dfdy[1] = 1;
	dfdy[2] = -dspring * m->inv_I;
	dfdy[3] = -(m->c + 2 * m->cq * fabs(y[1])) * m->inv_I;
	return GSL_SUCCESS;
}

/* Positive while slipping the way mode says; the velocity's zero is an event. */
static double free_guard(double t, const double y[], void *params)
{
	const lab_model *m = params;

	(void)t;
	return m->mode == 0 ? 1.0 : m->mode * y[1];
}

/* Velocity has come to zero: stick if friction can hold the spring. */
static void settle_mode(lab_model *m, double th)
{
	double tau = -spring_torque(m, th);

	if (fabs(tau) <= m->tf)
		m->mode = 0;
	else
		m->mode = tau > 0 ? 1 : -1;
}

static void free_event(double t, double y[], void *params)
{
	(void)t;
	y[1] = 0;
	settle_mode(params, y[0]);
}

static double free_inertia(const double *p)
{
	return p[FREE_MBAR] * p[FREE_L] * p[FREE_L] / 3 + p[FREE_M] * p[FREE_B] * p[FREE_B] +
	       p[FREE_MSTYLUS] * p[FREE_L] * p[FREE_L] + p[FREE_MSPRING] * p[FREE_A] * p[FREE_A] / 3;
}

/* The spring's true rate: its label K times the rig's factor. */
static double spring_rate(const lab_model *m)
{
	return m->p[FREE_K] * m->rig[FREE_VARY_K];
}

/* The equation of motion's coefficients at parameters p, for a bar whose
 * own inertia is i_factor times the uniform bar's and a class's factors:
 * the model's (derive) and the class's truths' (free_terms_of) one source. */
static void terms(const double *p, double i_factor, const double *rig, free_terms *t)
{
	int ideal = p[FREE_IDEAL] != 0;

	/* The make-up factor is the bar's own non-uniformity: it scales the
	 * bar's mbar L^2/3 and nothing else. The added mass, the stylus and the
	 * spring are weighed and placed, not made up. */
	t->I = free_inertia(p) +
	       (ideal ? 0 : (i_factor - 1) * p[FREE_MBAR] * p[FREE_L] * p[FREE_L] / 3);
	t->ka2 = p[FREE_K] * rig[FREE_VARY_K] * p[FREE_A] * p[FREE_A];
	t->c = p[FREE_C] * rig[FREE_VARY_C];
	t->tf = p[FREE_TF] * rig[FREE_VARY_TF];
	t->cq = ideal ? 0 : AIR_QUADRATIC;
}

/* The seed's first draw is the bar's non-uniformity, within +-1 %; the
 * generator is handed back for the rig's other draws. */
static gsl_rng *bar_draw(unsigned long seed, double *i_factor)
{
	gsl_rng *rig = noise_new(seed, 0);

	*i_factor = 1 + noise_uniform(rig, 0.01);
	return rig;
}

void free_terms_of(const double *p, unsigned long seed, const double *factor, free_terms *t)
{
	double i_factor;

	noise_free(bar_draw(seed, &i_factor));
	terms(p, i_factor, factor, t);
}

static void derive(lab_model *m)
{
	free_terms t;

	m->ideal = m->p[FREE_IDEAL] != 0;
	m->noise = m->p[FREE_NOISE] != 0 && !m->ideal;
	terms(m->p, m->i_factor, m->rig, &t);
	m->I = t.I;
	m->inv_I = 1 / m->I;
	m->ka2 = t.ka2;
	m->c = t.c;
	m->tf = t.tf;
	m->cq = t.cq;
	m->wn = sqrt(m->ka2 / m->I);
}

/* The longest step: 32 to a period of the swing, which keeps the cubic the
 * drum samples every millisecond good to 1e-5 of the amplitude, and saves
 * the error control the steps it would reject finding that out. An
 * overdamped bar has no period: its slow creep back sets the pace, and the
 * fast mode is the stiff stepper's business. */
static double step_for(const lab_model *m)
{
	double a = m->c / (2 * m->I), rate = m->wn, h;

	if (a > m->wn)
		rate = m->wn * m->wn / (a + sqrt(a * a - m->wn * m->wn));
	h = 2 * M_PI / rate / 32;
	return h > 0.01 ? 0.01 : h;
}

/* The sizes the error test measures against: a 1 mm swing of the tip. */
static void set_scale(lab_model *m)
{
	m->scale[0] = 1e-3 / m->p[FREE_L];
	m->scale[1] = m->scale[0] * m->wn;
}

static double scale_reading(lab_model *m)
{
	double f = m->load * G_ACC, ext;

	if (m->load <= 0)
		return 0;
	if (m->ideal)
		return 1000 * f / spring_rate(m);
	/* Coils pressed together hold the first newtons: the line only
	 * straightens above about half a kilogram. */
	ext = 1000 * (f - SPRING_PRELOAD * (1 - exp(-f / SPRING_PRELOAD))) / spring_rate(m);
	if (m->noise)
		ext += noise_gauss(m->rng_scale, SCALE_SCATTER);
	return SCALE_STEP * round(ext / SCALE_STEP);
}

static void scope_clear(lab_scope *s, double ymax)
{
	s->title = "drum trace";
	s->xunit = "mm";
	s->yunit = "mm";
	s->xspan = FREE_PAPER_MM;
	s->nbins = 300;
	s->ymax = ymax;
	s->ymin = -ymax;
	memset(s->used, 0, sizeof s->used);
	s->head = s->nbins;
}

static void free_destroy(lab_model *m);

static lab_model *free_create(const double *params, unsigned long seed)
{
	lab_model *m = xcalloc(1, sizeof *m);
	gsl_rng *rig = bar_draw(seed, &m->i_factor);
	double y[2] = { 0, 0 };

	memcpy(m->p, params, sizeof m->p);
	for (size_t j = 0; j < FREE_NVARY; j++)
		m->rig[j] = 1;
	m->drum_phase = 2 * M_PI * gsl_rng_uniform(rig);
	noise_free(rig);
	m->rng_release = noise_new(seed, 1);
	m->rng_pen = noise_new(seed, 2);
	m->rng_scale = noise_new(seed, 3);
	derive(m);
	m->mode = 0;
	set_scale(m);
	m->sys = (eng_system){ 2, free_rhs, free_jac, free_guard, free_event, m, m->scale, state_names };
	m->ode = eng_ode_new(&m->sys, step_for(m), LAB_DT);
	if (!m->ode || eng_ode_set(m->ode, 0, y)) {
		free_destroy(m);
		return NULL;
	}
	m->drum_v = m->p[FREE_DRUM];
	m->ripple = 1;
	scope_clear(&m->scope, 10);
	return m;
}

static void free_destroy(lab_model *m)
{
	if (!m)
		return;
	eng_ode_free(m->ode);
	noise_free(m->rng_release);
	noise_free(m->rng_pen);
	noise_free(m->rng_scale);
	free(m->pts);
	free(m);
}

/* The exact state now, as eng_ode_cut gives it: -1 only when the cut
 * itself diverged, which the driver then reports (it refuses the restart
 * that follows); a model that had diverged before hands back its last
 * good state, from which a change may mend it. */
static int cut(lab_model *m, double *y)
{
	return eng_ode_cut(m->ode, y) < 0 ? -1 : 0;
}

/* -1 if the driver cannot run from y, or the cut before it diverged. */
static int restart(lab_model *m, const double *y)
{
	set_scale(m);
	eng_ode_set_step(m->ode, step_for(m));
	return eng_ode_set(m->ode, m->tick, y);
}

/* Called once, at rest before anything happens: the rig's factors. */
static void free_rig(lab_model *m, const double *factor)
{
	double y[2] = { 0, 0 };

	memcpy(m->rig, factor, sizeof m->rig);
	derive(m);
	restart(m, y);
}

static int free_set(lab_model *m, size_t i, double v, char **cause)
{
	double p[FREE_NPARAMS], old[FREE_NPARAMS], y[2];
	int mode, settling;

	memcpy(p, m->p, sizeof p);
	p[i] = v;
	if (p[FREE_A] > p[FREE_L]) {
		*cause = xasprintf("the spring must sit on the bar: a (%g m) is beyond L (%g m)",
				   p[FREE_A], p[FREE_L]);
		return -1;
	}
	if (p[FREE_B] > p[FREE_L]) {
		*cause = xasprintf("the mass must sit on the bar: b (%g m) is beyond L (%g m)",
				   p[FREE_B], p[FREE_L]);
		return -1;
	}
	if (cut(m, y)) {
		*cause = xstrdup(eng_ode_failure(m->ode));
		return -1;
	}
	memcpy(old, m->p, sizeof old);
	mode = m->mode;
	settling = m->settling;
	memcpy(m->p, p, sizeof p);
	derive(m);
	m->settling = 1; /* a new drum speed, or a rig that takes it otherwise */
	/* New stiffness or friction may free a bar that friction was holding. */
	if (m->mode == 0)
		settle_mode(m, y[0]);
	if (restart(m, y)) {
		/* A value no range allows (the bench checks them), or a
		 * diverged model that cannot run from its last good state
		 * at the new value: refused, and the rig is as it was. */
		*cause = xasprintf("the model cannot run so: %s", eng_ode_failure(m->ode));
		memcpy(m->p, old, sizeof old);
		m->mode = mode;
		m->settling = settling;
		derive(m);
		restart(m, y);
		return -1;
	}
	if (i == FREE_K)
		m->ext = scale_reading(m);
	return 0;
}

/* Whether the drum turns at its set speed, so that paper is time. */
static int drum_steady(const lab_model *m)
{
	double target = m->p[FREE_DRUM];

	return fabs(m->drum_v - target) <= DRUM_STEADY * (target > 1 ? target : 1);
}

/* The largest pull-down either way, in mm: the stops are at 6 % of L. */
static double release_limit(const lab_model *m)
{
	return 0.06 * m->p[FREE_L] * 1000;
}

static int act_release(lab_model *m, double mm, strbuf *out, char **cause)
{
	double y[2], limit = release_limit(m);

	/* The message gives the value refused and the range taken, which
	 * hangs on L. */
	if (mm == 0) {
		*cause = xasprintf("release: 0 mm lets nothing go, the bar end rests there; release "
				   "takes -%.0f to %.0f mm, 0 excepted", limit, limit);
		return -1;
	}
	if (fabs(mm) > limit) {
		*cause = xasprintf("release: %g mm is past the bar end's stop at %.0f mm; release "
				   "takes -%.0f to %.0f mm, 0 excepted",
				   mm, copysign(limit, mm), limit, limit);
		return -1;
	}
	cut(m, y);
	y[0] = m->ideal ? mm / 1000 / m->p[FREE_L] : asin(mm / 1000 / m->p[FREE_L]);
	y[1] = 0;
	if (m->noise)
		y[1] = noise_uniform(m->rng_release, RELEASE_JITTER) * m->wn * y[0];
	if (y[1] != 0)
		m->mode = y[1] > 0 ? 1 : -1;
	else
		settle_mode(m, y[0]);
	m->th = y[0];
	m->w = y[1];
	restart(m, y);

	m->npts = 0;
	m->released = m->burning = 1;
	m->release_mm = mm;
	m->release_tick = m->tick;
	m->paper = 0;
	m->steady_mm = drum_steady(m) ? 0 : -1;
	m->last_kept = -1;
	m->gap_left = 0;
	m->gap_next = 1.0;
	scope_clear(&m->scope, 1.15 * fabs(mm));
	sb_printf(out, "released the bar end from %+.1f mm", mm);
	if (m->mode == 0)
		sb_printf(out, "; friction holds it there (dead band +-%.2f mm)",
			  1000 * m->p[FREE_L] * m->tf / m->ka2);
	if (m->p[FREE_DRUM] <= 0)
		sb_add(out, "; the drum is stopped, so the trace is one line");
	return 0;
}

static int act_hang(lab_model *m, double v, strbuf *out, char **cause)
{
	if (v < 0 || v > 5) {
		*cause = xasprintf("hang: the hanger takes 0 to 5 kg, not %g", v);
		return -1;
	}
	m->load = v;
	m->ext = scale_reading(m);
	if (v == 0)
		sb_add(out, "hanger empty");
	else
		sb_printf(out, "hanger %.2f kg: the scale reads %.1f mm", v, m->ext);
	return 0;
}

/* Both actions take one number. */
static int free_act(lab_model *m, size_t i, int argc, char **argv, strbuf *out, char **cause)
{
	double v;

	(void)argc;
	if (i >= FREE_NACTIONS) {
		*cause = xasprintf("the free bench has no action %zu", i);
		return -1;
	}
	if (parse_double(argv[0], &v)) {
		if (i == FREE_ACT_RELEASE)
			*cause = xasprintf("release takes a number of mm, -%.0f to %.0f, 0 "
					   "excepted, not '%.40s'",
					   release_limit(m), release_limit(m), argv[0]);
		else
			*cause = xasprintf("hang takes a number of kg, 0 to 5, not '%.40s'", argv[0]);
		return -1;
	}
	switch ((enum free_action)i) {
	case FREE_ACT_RELEASE:
		return act_release(m, v, out, cause);
	case FREE_ACT_HANG:
		return act_hang(m, v, out, cause);
	case FREE_NACTIONS:
		break;
	}
	return -1;
}

/* x to the nearest multiple of 1/TRACE_GRID mm (engine/reading.h), as
 * the whole number of them, in two additions: adding 1.5 2^52 leaves no
 * bits below the units, so the sum is rounded to a whole number, and
 * taking it off again is exact. A libm call or a division here costs a
 * tenth of the bench's speed (make bench). Traces stay far under 2^51. */
static long long grid_steps(double x)
{
	const double big = 6755399441055744.0; /* 1.5 * 2^52 */

	return (long long)((x * TRACE_GRID + big) - big);
}

/* The stylus burns: keep the point, bin it for the screen. */
static inline void pen(lab_model *m, double y_mm, double dx, const int noise)
{
	if (noise) {
		if (m->gap_left > 0) {
			m->gap_left -= dx;
			return;
		}
		/* Whether a gap starts is decided once a millimetre of paper,
		 * not every tick: one random draw instead of twenty. */
		if (m->paper >= m->gap_next) {
			m->gap_next += 1.0;
			if (gsl_rng_uniform(m->rng_pen) < GAP_PER_MM) {
				m->gap_left = 0.3 + 1.2 * gsl_rng_uniform(m->rng_pen);
				return;
			}
		}
		y_mm += noise_uniform(m->rng_pen, PEN_HALF_WIDTH);
	}
	if (m->last_kept < 0 || m->paper - m->last_kept >= PEN_STEP - 1e-9) {
		/* kept to 2^-13 mm (0.12 um, a 2500th of the line's width):
		 * the session file then writes each point as an exact
		 * decimal without a printf conversion, and a reading keeps
		 * it in a couple of bytes (lab_trace). Two stores a tick
		 * here; the packing is done once, by record. */
		if (m->npts == m->pts_cap) {
			m->pts_cap = m->pts_cap ? 2 * m->pts_cap : 4096;
			m->pts = xrealloc(m->pts, m->pts_cap * 2 * sizeof *m->pts);
		}
		m->pts[2 * m->npts] = grid_steps(m->paper);
		m->pts[2 * m->npts + 1] = grid_steps(y_mm);
		m->npts++;
		m->last_kept = m->paper;
	}
	lab_scope_put(&m->scope, m->paper, y_mm);
}

/* What the instruments make of the state at a tick. The bench's hottest
 * code, so compiled three times, for ideal 1, for noise 0 and for the full
 * rig, so that no tick asks which it is (free_advance chooses). */
static inline __attribute__((always_inline)) void sample_as(lab_model *m, long tick,
							    const double *y, const int ideal,
							    const int noise)
{
	double target = m->p[FREE_DRUM], dx;

	m->tick = tick;
	m->th = y[0];
	m->w = y[1];
	m->tip = tip_mm(m, y[0], ideal);
	m->swing *= 1 - LAB_DT / SWING_TAU;
	if (fabs(m->tip) > m->swing)
		m->swing = fabs(m->tip);

	if (ideal) {
		m->drum_v = target;
	} else {
		m->drum_v += (target - m->drum_v) * (LAB_DT / DRUM_TAU);
	}
	/* The ripple turns once a revolution: 16 ms between updates is
	 * smooth enough and keeps sin() out of the per-tick path. */
	if (!ideal && (tick & 15) == 0)
		m->ripple = 1 + DRUM_RIPPLE * sin(2 * M_PI * m->drum_pos / FREE_PAPER_MM +
						  m->drum_phase);
	dx = m->drum_v * LAB_DT * (ideal ? 1 : m->ripple);
	m->drum_pos += dx;
	if (m->drum_pos >= FREE_PAPER_MM)
		m->drum_pos -= FREE_PAPER_MM;
	if (!m->burning)
		return;
	if (m->settling) {
		if (!drum_steady(m)) {
			m->steady_mm = -1;
		} else {
			if (m->steady_mm < 0)
				m->steady_mm = m->paper;
			m->settling = 0;
		}
	}
	pen(m, m->tip, dx, noise);
	m->paper += dx;
	if (m->paper >= FREE_PAPER_MM) {
		/* One revolution written: the stylus lifts rather than burn
		 * over its own trace. */
		m->burning = 0;
		m->scope.head = m->scope.nbins;
	}
}

static void sample_ideal(void *ctx, long tick, const double *y)
{
	sample_as(ctx, tick, y, 1, 0);
}

static void sample_quiet(void *ctx, long tick, const double *y)
{
	sample_as(ctx, tick, y, 0, 0);
}

static void sample_real(void *ctx, long tick, const double *y)
{
	sample_as(ctx, tick, y, 0, 1);
}

static int free_advance(lab_model *m, long ticks, char **cause)
{
	eng_sample_fn *sample = m->ideal ? sample_ideal : m->noise ? sample_real : sample_quiet;

	return eng_ode_advance(m->ode, ticks, sample, m, cause);
}

static int free_record(lab_model *m, lab_reading *r, strbuf *out, char **cause)
{
	static const char *const keep[] = { "K", "a", "b", "M", "L", "mbar", "mstylus",
					    "mspring", "c", "Tf", "drum", "noise", "ideal" };

	(void)cause;
	reading_num(r, "tip_mm", m->tip);
	for (size_t i = 0; i < FREE_NPARAMS; i++)
		reading_num(r, keep[i], m->p[i]);
	if (m->load > 0) {
		reading_num(r, "load_kg", m->load);
		reading_num(r, "ext_mm", m->ext);
	}
	if (m->released && m->npts > 1) {
		lab_trace *t = trace_new("paper", 2, (const char *const[]){ "x_mm", "y_mm" });

		for (size_t k = 0; k < m->npts; k++)
			trace_push_grid(t, m->pts + 2 * k);
		reading_num(r, "release_mm", m->release_mm);
		reading_num(r, "release_t", (double)m->release_tick / LAB_TICKS_PER_S);
		reading_num(r, "paper_mm", m->paper);
		/* The paper before this was written while the drum was still
		 * getting up to speed: its x is not proportional to time. */
		if (m->steady_mm != 0)
			reading_num(r, "drum_steady_mm", m->steady_mm < 0 ? m->paper : m->steady_mm);
		reading_add_trace(r, t);
	}
	if (!*r->label) {
		char buf[48];

		if (m->released)
			snprintf(buf, sizeof buf, "M=%g kg", m->p[FREE_M]);
		else if (m->load > 0)
			snprintf(buf, sizeof buf, "hang %g kg", m->load);
		else
			snprintf(buf, sizeof buf, "t=%.3f", (double)r->tick / LAB_TICKS_PER_S);
		free(r->label);
		r->label = xstrdup(buf);
	}
	sb_printf(out, "tip %+.2f mm", m->tip);
	if (m->load > 0)
		sb_printf(out, ", hanger %.2f kg, scale %.1f mm", m->load, m->ext);
	if (reading_trace(r, "paper"))
		sb_printf(out, ", trace of %.0f mm kept", m->paper);
	return 0;
}

static void free_view(const lab_model *m, lab_view *v)
{
	v->readouts[FREE_RO_T] = (double)m->tick / LAB_TICKS_PER_S;
	v->readouts[FREE_RO_TIP] = m->tip;
	v->readouts[FREE_RO_DRUM] = m->drum_v;
	v->readouts[FREE_RO_PAPER] = m->released ? m->paper : 0;
	v->readouts[FREE_RO_LOAD] = m->load;
	v->readouts[FREE_RO_EXT] = m->ext;
	v->scopes[FREE_SCOPE_DRUM] = m->scope;
	lab_art_put(v, &(free_art){
			.tip = m->tip,
			.swing = m->swing,
			.freq = m->wn / (2 * M_PI),
			.a = m->p[FREE_A] / m->p[FREE_L],
			.b = m->p[FREE_B] / m->p[FREE_L],
			.m = m->p[FREE_M],
			.drum_pos = m->drum_pos,
			.load = m->load,
			.ext = m->ext,
			.burning = m->burning,
			.stuck = m->mode == 0,
		       });
	if (!m->released)
		snprintf(v->status, sizeof v->status, "bar at rest: release MM to set it swinging");
	else if (m->burning)
		snprintf(v->status, sizeof v->status, "stylus writing: %.0f of %.0f mm of paper",
			 m->paper, FREE_PAPER_MM);
	else
		snprintf(v->status, sizeof v->status,
			 "paper full: record keeps this trace, release starts a new one");
}

/* Kinetic plus the spring's energy, the integral of spring_torque(). */
static double free_energy(const lab_model *m)
{
	double t2 = m->th * m->th, pot = 0.5 * m->ka2 * t2;

	if (!m->ideal)
		pot = m->ka2 * t2 * (0.5 - t2 * (1.0 / 6 - t2 * (1.0 / 45)));
	return 0.5 * m->I * m->w * m->w + pot;
}

int free_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

static const lab_rule free_rule = { "mm", FREE_RULE_MM,
				    "release MM, let the drum turn (wait 6), then record" };

const lab_ops lab_free = {
	.id = "free",
	.title = "Free vibration of a pinned bar: log decrement, damping ratio",
	.ready = 1,
	.params = free_params,
	.nparams = LAB_COUNT(free_params, LAB_MAX_PARAMS),
	.actions = free_actions,
	.nactions = FREE_NACTIONS,
	.readouts = free_readouts,
	.nreadouts = LAB_COUNT(free_readouts, LAB_MAX_READOUTS),
	.nscopes = LAB_FIT(FREE_NSCOPES, LAB_MAX_SCOPES),
	.sheet = free_sheet,
	.create = free_create,
	.destroy = free_destroy,
	.set = free_set,
	.act = free_act,
	.advance = free_advance,
	.busy = NULL,
	.record = free_record,
	.view = free_view,
	.energy = free_energy,
	.analyze = free_analyze,
	.peaks = free_peaks,
	.rule = &free_rule,
	.vary = free_vary,
	.nvary = LAB_COUNT(free_vary, LAB_MAX_VARY),
	.rig = free_rig,
	.answers = free_answers,
	.nanswers = LAB_COUNT(free_answers, LAB_MAX_ANSWERS),
};
