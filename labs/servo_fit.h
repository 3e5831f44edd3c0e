/*
 * labs/servo_fit.h - the servo bench's frequency-response mathematics,
 * apart from any bench state: phase unwrapping, the seed's eq (5) fitted by
 * least squares, the magnitude spline and phase polynomial the seed draws,
 * the resonance, the gain and phase margins of a loop, and the design check
 * omega_n >= 5 x cut-off (labs/servo_fit.c says how each is done).
 *
 * A point is a frequency in Hz with a gain in dB and a phase in degrees.
 * Every function that takes points wants them in increasing frequency, one
 * point a frequency, every number finite; otherwise it refuses with a
 * sentence in *why and changes nothing it was given.
 */
#ifndef LAB_SERVO_FIT_H
#define LAB_SERVO_FIT_H

#include <gsl/gsl_spline.h>
#include <stddef.h>

#define SF_MIN_POINTS   5    /* eq (5) has four parameters: one point more */
#define SF_PHASE_ORDER  6    /* the seed's phase polynomial */
#define SF_DESIGN_RATIO 5    /* the seed's omega_n >= 5 x the loop's cut-off */
#define SF_GRID         4000 /* steps of the search for the spline's peak */
#define SF_FIT_ITER     500  /* trust-region iterations of one start */

typedef struct sf_point {
	double freq_hz, gain_db, phase_deg;
} sf_point;

/* The point of a complex ratio re + j im at freq_hz. */
sf_point sf_point_of(double freq_hz, double re, double im);

/* Makes n phases (in order of frequency) continuous: each step is brought
 * within (-180, 180] of the one before, then the whole run is moved by whole
 * turns so that the first lies in (-180, 180], so that a lag reads
 * negative. */
void sf_unwrap(double *phase_deg, size_t n);

/* eq (5): G(s) = K / ((1 + s/omega_1)(1 + 2 zeta s/omega_n + s^2/omega_n^2)),
 * omega in rad/s. */
typedef struct sf_eq5 {
	double K, omega_1, zeta, omega_n;
} sf_eq5;

/* G(j 2 pi f) of eq (5) as gain in dB and phase in degrees (continuous from
 * 0 at f = 0 down to -270). */
sf_point sf_eq5_at(const sf_eq5 *g, double freq_hz);

typedef struct sf_fit {
	sf_eq5 g;       /* the optimum */
	sf_eq5 start;   /* where the fit started, from the points */
	double cost;    /* sum over the points of |G(j w)/H - 1|^2 */
	double rms_db;  /* rms of the fitted gain minus the points' gain */
	double rms_deg; /* likewise for the phase */
} sf_fit;

/* Fits eq (5) to n >= SF_MIN_POINTS points: the least squares of the
 * relative complex misfit G(j w_i)/H_i - 1. 0, or -1 with *why. */
int sf_fit_eq5(const sf_point *pt, size_t n, sf_fit *fit, const char **why);
/* The cost sf_fit_eq5 minimises, of g on the points. */
double sf_eq5_cost(const sf_eq5 *g, const sf_point *pt, size_t n);

/* The seed's curves: the gain in dB interpolated by a natural cubic spline
 * against ln f, the unwrapped phase fitted by a least-squares polynomial of
 * order SF_PHASE_ORDER (fewer when there are fewer than SF_PHASE_ORDER + 1
 * points) in ln f, and the resonance: the highest local maximum of the
 * spline strictly inside the points' range (NAN, NAN when it has none). */
typedef struct sf_curves {
	size_t n;
	double fmin, fmax; /* Hz: the curves hold only between these */
	gsl_spline *gain;
	gsl_interp_accel *acc;
	int order;                       /* of the phase polynomial */
	double coef[SF_PHASE_ORDER + 1]; /* in u = (2 ln f - ln fmin fmax) / ln(fmax/fmin) */
	double peak_hz, peak_db;
} sf_curves;

/* Needs 3 points or more. 0, or -1 with *why (and c is left empty). */
int sf_curves_build(const sf_point *pt, size_t n, sf_curves *c, const char **why);
void sf_curves_free(sf_curves *c);
/* The curves at f (NAN outside fmin..fmax). */
double sf_curves_gain_db(const sf_curves *c, double freq_hz);
double sf_curves_phase_deg(const sf_curves *c, double freq_hz);

/* The margins of a loop from its open-loop points, gain and unwrapped phase
 * each interpolated by a cubic spline against ln f. The gain margin is
 * -gain at a phase crossover (phase -180 - k 360); the phase margin is
 * 180 + phase at a gain crossover (0 dB), brought into (-180, 180]. Where
 * there are several crossovers the smaller margin is the one given; where
 * there is none in the points' range the margin and its frequency are NAN. */
typedef struct sf_margins {
	double gain_margin_db, phase_crossover_hz;
	double phase_margin_deg, gain_crossover_hz; /* gain_crossover_hz: the cut-off */
} sf_margins;

/* Needs 3 points or more. 0, or -1 with *why. */
int sf_margins_of(const sf_point *pt, size_t n, sf_margins *m, const char **why);

/* The seed's design check: omega_n / (2 pi cutoff_hz), and whether it is at
 * least SF_DESIGN_RATIO (0 also when either number is not a positive one). */
double sf_design_ratio(double omega_n, double cutoff_hz);
int sf_design_ok(double omega_n, double cutoff_hz);

#endif
