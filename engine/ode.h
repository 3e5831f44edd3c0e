/*
 * engine/ode.h - a model's integrator: GSL's single-step methods on a fixed
 * grid of the model's own, with samples at every tick and located events.
 *
 * y' = f(t, y) is stepped with gsl_odeiv2_step_apply() in steps of h. The
 * samples the instruments see are taken at every tick (LAB_DT) from the
 * cubic Hermite interpolant of each step, which costs a few multiplications
 * instead of a GSL call per millisecond. The grid restarts only where the
 * model says the state jumped (eng_ode_set) or an event fired, so the steps
 * taken - and every number the model produces - do not depend on how the
 * caller chops time into eng_ode_advance() calls.
 *
 * Events: a guard g(t, y) is >= 0 while the model's current mode holds (a
 * slipping contact's velocity, signed by its direction). When a step ends
 * with g < 0 the crossing is found on the interpolant, the step is redone
 * exactly to it, and event() may change y and the mode before stepping on.
 * This is how stick-slip friction and backlash stay discontinuous instead of
 * smoothed.
 */
#ifndef ENG_ODE_H
#define ENG_ODE_H

#include <gsl/gsl_odeiv2.h>
#include <stddef.h>

typedef struct eng_system {
	size_t dim;
	int (*rhs)(double t, const double y[], double dydt[], void *params);
	int (*jac)(double t, const double y[], double *dfdy, double dfdt[], void *params);
	double (*guard)(double t, const double y[], void *params); /* may be NULL */
	void (*event)(double t, double y[], void *params);         /* may be NULL */
	void *params;
} eng_system;

/* Called for every tick with the state at that tick. */
typedef void eng_sample_fn(void *ctx, long tick, const double *y);

typedef struct eng_ode eng_ode;

/* h: internal step in seconds (the model picks it from its fastest mode). */
eng_ode *eng_ode_new(const eng_system *sys, const gsl_odeiv2_step_type *type, double h,
		     double dt);
void eng_ode_free(eng_ode *o);
/* Starts (or restarts) at tick with state y. */
void eng_ode_set(eng_ode *o, long tick, const double *y);
/* Changes the internal step; takes effect at the next grid restart. */
void eng_ode_set_step(eng_ode *o, double h);
/* The exact state at the current tick, made a grid point so that the model
 * may change parameters or state and then call eng_ode_set(). */
int eng_ode_cut(eng_ode *o, double *y);
/* Integrates ticks further, calling sample for each. 0, or a GSL status
 * (GSL_EBADFUNC when the state stopped being finite). */
int eng_ode_advance(eng_ode *o, long ticks, eng_sample_fn *sample, void *ctx);
long eng_ode_tick(const eng_ode *o);
/* How many events and GSL steps so far (for the benchmark). */
unsigned long eng_ode_steps(const eng_ode *o);

#endif
