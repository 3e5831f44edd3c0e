/*
 * labs/forklift_fit.h - the forklift bench's identification apart from any
 * bench state: the six spring and damper values of a truck model fitted to
 * a recorded gauge stress (labs/forklift.md, "The objective" and "The
 * fit"), built to run in slices so that a bench stays responsive.
 *
 * The objective is S = sum_k (q sigma_k - sigma_e,k)^2 dt, sigma the
 * model's stress (fk_simulate with the six values) and sigma_e the record;
 * the gauge's scale q is at its closed-form best q* for each parameter set
 * (variable projection: q is never an unknown of the iteration). The
 * residuals the least squares sees are r_k = sqrt(dt) (q* sigma_k -
 * sigma_e,k), so S = sum r_k^2.
 *
 * The fit is GSL's trust-region Levenberg-Marquardt on unbounded u with
 * log p = mid + half sin(u) (mid, half: the middle and half width of
 * [log lo, log hi]), its Jacobian exact for the elastic model's k1, k2,
 * c1, c2 and c3 (fk_simulate_sens) and by forward differences in u of
 * step FKF_DU for k3 and for the rigid model. Each start fits the record's first FKF_WINDOW0
 * seconds, then windows twice as long from where the last one ended, up to the whole record (the
 * mast's phase cannot slip by a cycle in the first window, as it does over 5 s). The starts: the
 * given one, then STARTS more drawn log-uniformly within the bounds by a GSL RNG (MT19937) seeded
 * with the seed, so a fit is reproducible; the best over all starts, by S over the whole record, is
 * kept.
 *
 * The six are in the order k1, k2, k3 (N/m), c1, c2, c3 (N s/m), the
 * indices FKF_K1 .. FKF_C3. Every function that can refuse returns -1 (or
 * NULL) with a sentence in *why (a static string; why may be NULL) and has
 * then written nothing it was given.
 */
#ifndef LAB_FORKLIFT_FIT_H
#define LAB_FORKLIFT_FIT_H

#include <stddef.h>

#include "forklift_model.h"

enum { FKF_K1, FKF_K2, FKF_K3, FKF_C1, FKF_C2, FKF_C3, FKF_NP };

/* The least record a fit takes: many more samples than the seven
 * unknowns (six and q), or its residual variance means nothing. */
#define FKF_MIN_SAMPLES 20
/* The most further starts one fit takes (a bench's `fit 100` runs long
 * enough already). */
#define FKF_STARTS_MAX 100

/* What a fit is fitted to: the record of n samples at rate (Hz) from
 * t = 0, the knock's tip speed (m/s), the model (elastic 0: rigid; 1: the
 * elastic mast of truck->N elements) and the truck's geometry and masses
 * (its six values are ignored: the fit's own are used). The record is
 * read, not copied, by fkf_objective and fkf_sensitivity; fkf_begin
 * copies it. */
typedef struct fkf_problem {
	const double *record; /* MPa */
	size_t n;
	double rate, tip_speed;
	fk_truck truck;
	int elastic;
} fkf_problem;

/* The end of a fit. */
typedef struct fkf_result {
	double p[FKF_NP];             /* the best parameters found */
	double q;                     /* the gauge's best scale there */
	double S_start, S;            /* S at the given start and at the best */
	double sd[FKF_NP];            /* standard errors, in the parameters' units */
	double corr[FKF_NP * FKF_NP]; /* correlations, row by row */
	int iterations;               /* LM iterations over all starts */
	int starts;                   /* starts run (begun), the given one among them */
	int best_start;               /* the start that gave the best (0: the given one) */
	int stopped;                  /* 1 if fkf_stop ended it early */
	int have_errors;              /* 0 if the covariance could not be had */
	double tau; /* the residuals' autocorrelation time at the best, samples (>= 1) */
} fkf_result;

typedef struct fkf_fit fkf_fit;

/* S with q at its best for the parameters p (q into *q, may be NULL).
 * 0, or -1 with *why (a refused problem, a truck the model refuses). */
int fkf_objective(const fkf_problem *pb, const double p[FKF_NP], double *S, double *q,
		  const char **why);

/* fkf_objective, and the model's stress as it is compared, q sigma_k
 * (MPa, pb->n of them), into model (may be NULL). */
int fkf_response(const fkf_problem *pb, const double p[FKF_NP], double *model, double *S, double *q,
		 const char **why);

/* A fit begun: the problem (its record copied), the start values (each
 * within [lo, hi]), the bounds (0 < lo < hi, each finite), STARTS further
 * starts (0 .. FKF_STARTS_MAX) and the RNG's seed. Nothing is computed
 * until fkf_step. Refused: no record, a record shorter than
 * FKF_MIN_SAMPLES or not finite or all zero, a rate not positive and
 * finite, a tip speed zero or not finite, the truck refused by fk_check, bounds with lo <= 0
 * or lo >= hi, a start outside its bounds, STARTS out of range, out of
 * memory. */
fkf_fit *fkf_begin(const fkf_problem *pb, const double start[FKF_NP], const double lo[FKF_NP],
		   const double hi[FKF_NP], int starts, unsigned long seed, const char **why);

/* One slice: a start's set-up (its first window's S and Jacobian, and
 * S over the whole record: two simulations of the elastic model, seven
 * of the rigid one), or one LM iteration (a trial step, more if GSL
 * rejects it, and a new Jacobian: two or three simulations, or eight),
 * with the next window's set-up if this
 * window is done. 1 while there is more to do, 0 when the fit is over
 * (all starts run, or stopped). A window ends on GSL's test with
 * FKF_XTOL and FKF_GTOL, on an iteration that lowers S by less than
 * FKF_FTOL of itself, when GSL finds no step that lowers S, or after
 * FKF_WINDOW_ITER iterations (the whole record: FKF_ITER_MAX); a
 * simulation that fails ends that start (its best so far kept). Each
 * point the iteration reaches is offered as the best with its S over the
 * whole record (on a shorter window, at the window's end). */
int fkf_step(fkf_fit *f);

/* Ends a fit under way: fkf_step returns 0 from now on, and the best so
 * far stands. */
void fkf_stop(fkf_fit *f);

/* What a front end shows. fkf_start_no: the start under way, 0 the given
 * one (-1 before the first step); fkf_iteration: its iterations so far;
 * fkf_S: S at its current point over the window in use (fkf_window, in
 * seconds; NAN before its set-up), which rises when the window grows;
 * fkf_S_start: S
 * at the given start (NAN before the first step); fkf_best_S: the least S
 * so far (NAN before the first step), with its parameters into p and its
 * q; fkf_done: 1 once fkf_step has nothing more to do. */
int fkf_start_no(const fkf_fit *f);
int fkf_iteration(const fkf_fit *f);
double fkf_window(const fkf_fit *f);
int fkf_done(const fkf_fit *f);
double fkf_S(const fkf_fit *f);
double fkf_S_start(const fkf_fit *f);
double fkf_best_S(const fkf_fit *f);
double fkf_best(const fkf_fit *f, double p[FKF_NP]); /* returns its q */

/* The result of a fit, ending it first as fkf_stop does if it is still
 * under way: the best's values, q, S's, counts, and the standard errors
 * and correlations from the covariance at the best: J in log p, exact as
 * the fit's is and central differences of step FKF_DLOG for the rest, gsl_multifit_nlinear_covar
 * gives (J^T J)^-1 on the log-parameters, scaled by S / (n - 7) (six and q fitted) and by the
 * residuals' autocorrelation time tau (samples: 1 for white residuals; a slow misfit makes fewer
 * samples independent), and sd(p) = p sd(log p). Four simulations (the rigid model: 13). 0, or -1
 * with *why when no start has been evaluated (nothing written). */
int fkf_end(fkf_fit *f, fkf_result *r, const char **why);

/* Frees a fit (NULL is taken). */
void fkf_free(fkf_fit *f);

/* S (with its best q) at p, into *S0, and with each of the six changed by
 * -20 % and +20 % (FKF_SENS_CHANGE) the others held: S[2 i] at -20 %,
 * S[2 i + 1] at +20 % (S has 2 FKF_NP). The changed values may leave the
 * fit's bounds: this is the model's S, not the fit's. 0, or -1 with *why. */
#define FKF_SENS_CHANGE 0.2
int fkf_sensitivity(const fkf_problem *pb, const double p[FKF_NP], double *S0, double S[2 * FKF_NP],
		    const char **why);

#endif
