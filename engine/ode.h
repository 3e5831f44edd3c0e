/*
 * engine/ode.h - the one time-stepping driver every model runs on:
 * Runge-Kutta steppers under error control, with samples at every tick,
 * located events, and divergence reported in one place.
 *
 * A model hands the driver its equations y' = f(t, y) (with a Jacobian if
 * it may be stiff), its event guard, and the longest step its inputs allow
 * (h_max: a drive's period over 32, say). The driver takes steps of its own
 * choosing: each step's error estimate is held within tolerance by the rule
 * of GSL's scaled control (gsl_odeiv2_control_hadjust), a step that fails
 * the test is taken again shorter, and none is longer than h_max.
 *
 * Stiffness: where the model gives a Jacobian, the driver looks at its
 * eigenvalues at every restart. If a mode decays so fast that an explicit
 * step of h_max would be unstable (-Re(lambda) h_max > 3), it steps with
 * GSL's implicit Bulirsch-Stoer method (bsimp) until the next restart finds
 * the system tame again; otherwise with the explicit Runge-Kutta of Cash and
 * Karp, whose energy drift on an undamped oscillator is a sixth of rkf45's
 * at the same cost. That one is written out in ode.c, the same arithmetic
 * as GSL's rkck to the bit, for speed.
 *
 * Samples: the instruments see the state at every tick (LAB_DT), taken from
 * the cubic Hermite interpolant of each step - a few multiplications rather
 * than a GSL call per millisecond.
 *
 * Chopping: the steps depend only on where the model restarts the grid
 * (eng_ode_set, eng_ode_cut, an event), never on how the caller chops time
 * into eng_ode_advance() calls: a step that the caller's target falls inside
 * is kept and continued on the next call. So every number a model produces
 * depends only on its commands, their ticks and the seed.
 *
 * Events: a guard g(t, y) is >= 0 while the model's current mode holds (a
 * slipping contact's velocity, signed by its direction). When a step ends
 * with g < 0 the crossing is found on the interpolant, the step is redone
 * exactly to it, and event() may change y and the mode before stepping on.
 * This is how stick-slip friction and backlash stay discontinuous.
 *
 * Divergence: a state that stops being finite, grows past 1e100 of its
 * scale, or needs a step under ENG_ODE_H_MIN to meet the tolerance stops the
 * driver; eng_ode_advance() then fails with a message that gives the time
 * and the state, and keeps failing until the model restarts it.
 */
#ifndef ENG_ODE_H
#define ENG_ODE_H

#include <stddef.h>

/* A step's error is held within 3e-6 of each state's size plus its scale:
 * on the free bench's 15 mm swing, 45 nm, four orders below the width of
 * the pen's line, and loose enough to keep that bench at 20,000 times real
 * time (make bench). */
#define ENG_ODE_EPS_REL 3e-6
#define ENG_ODE_H_MIN   1e-10 /* s: a step shorter than this is a failure */

typedef struct eng_system {
	size_t dim;
	int (*rhs)(double t, const double y[], double dydt[], void *params);
	/* dfdy is dim x dim, row-major, as GSL wants it. May be NULL: the
	 * model is then always stepped explicitly. */
	int (*jac)(double t, const double y[], double *dfdy, double dfdt[], void *params);
	double (*guard)(double t, const double y[], void *params); /* may be NULL */
	void (*event)(double t, double y[], void *params);         /* may be NULL */
	void *params;
	/* Each state's typical size, in its units: the step's absolute error
	 * is held to eps_rel times it (and its relative error to eps_rel).
	 * NULL: 1 for every state. */
	const double *scale;
	/* Each state's name, for the divergence message. May be NULL. */
	const char *const *names;
} eng_system;

/* Called for every tick with the state at that tick. */
typedef void eng_sample_fn(void *ctx, long tick, const double *y);

typedef struct eng_ode eng_ode;

/* h_max: the longest step, in seconds; dt: the tick; both finite and
 * above 0. NULL if they are not, if the system has no states or no
 * equations, or if GSL cannot allocate the steppers. The system (and its
 * scale and names) is borrowed and must outlive the driver. */
eng_ode *eng_ode_new(const eng_system *sys, double h_max, double dt);
void eng_ode_free(eng_ode *o);
/* The relative tolerance of each step (default ENG_ODE_EPS_REL). */
void eng_ode_set_tolerance(eng_ode *o, double eps_rel);
/* Starts (or restarts) at tick with state y; clears a divergence. 0, or -1
 * after a cut that diverged in itself (see eng_ode_cut), or when the driver
 * cannot start there: the state or its rates are not finite, or the longest
 * step is not a positive time. It is then stopped
 * as by a divergence (eng_ode_failure says why, and advancing fails so)
 * until it is set again. */
int eng_ode_set(eng_ode *o, long tick, const double *y);
/* Changes the longest step; takes effect at the next grid restart. */
void eng_ode_set_step(eng_ode *o, double h_max);
/* The exact state at the current tick, made a grid point so that the model
 * may change parameters or state and then call eng_ode_set(). 0; 1 when
 * the driver had diverged before (y holds the last good state, from which
 * a change may mend it); -1 when the cut itself diverged (y holds the last
 * good state, eng_ode_failure says why, and the eng_ode_set after it is
 * refused once, so that advancing reports the divergence). */
int eng_ode_cut(eng_ode *o, double *y);
/* Why the driver is stopped ("the model diverged at t=... s: ..."); NULL
 * while it runs. */
const char *eng_ode_failure(const eng_ode *o);
/* Integrates ticks further, calling sample for each. 0, or -1 with *cause
 * (to free): "the model diverged at t=... s: ...". */
int eng_ode_advance(eng_ode *o, long ticks, eng_sample_fn *sample, void *ctx, char **cause);
long eng_ode_tick(const eng_ode *o);
/* How many steps were taken and how many of them rejected. */
unsigned long eng_ode_steps(const eng_ode *o);
unsigned long eng_ode_rejected(const eng_ode *o);
/* 1 while the implicit (stiff) stepper is in use. */
int eng_ode_stiff(const eng_ode *o);

#endif
