/*
 * labs/forklift_truck.h - the "real truck" behind the forklift bench's
 * experiment, apart from any bench state: the strain gauge's record
 * sigma_e(h4, t) of a knock on a truck whose six spring and damper values
 * are hidden from the student (labs/forklift.md, "Beyond the textbook";
 * labs/forklift_truck.c says how it is integrated).
 *
 * ideal 1: the real truck is the student's model itself (fk_simulate with
 * the hidden values, the bench's model and its elements), with no noise,
 * so that a fit can be exact.
 *
 * ideal 0: the elastic truck on FKT_N elements with the hidden values,
 * plus what the model does not have: tyres stiffening with their load and
 * lifting off, a tilting cylinder a little softer than k3 and nonlinear
 * (oil with entrained air), Coulomb friction at the mast's rollers; with
 * noise 1 also the gauge's noise, zero drift and calibration. It is
 * stepped on the linear truck's lowest modes (below FKT_F_CUT) by the
 * engine's error-controlled driver (engine/ode.h).
 *
 * Every function that can refuse returns -1 with a sentence in *why (a
 * static string; why may be NULL) and has then written nothing it was
 * given.
 */
#ifndef LAB_FORKLIFT_TRUCK_H
#define LAB_FORKLIFT_TRUCK_H

#include <stddef.h>

#include "forklift_model.h"

#define FKT_N        30   /* the real truck's mast elements (ideal 0) */
#define FKT_T_MAX    60.0 /* s: the longest record */
#define FKT_RATE_MIN 50.0 /* Hz: the slowest sampling */
#define FKT_RATE_MAX 1e4  /* Hz: the fastest */
#define FKT_TIP_MAX  10.0 /* m/s: the hardest knock */

/* The six values the student does not see. */
typedef struct fkt_hidden {
	double k1, k2, k3; /* N/m */
	double c1, c2, c3; /* N s/m */
} fkt_hidden;

/* The real truck's departures from the model (ideal 0), each with its
 * size; fkt_effects_real gives the constants, fkt_effects_none all off
 * (then the record is the linear elastic truck's, stepped). */
typedef struct fkt_effects {
	double tyre_harden; /* tyre force k s (1 + tyre_harden s / u0), u0 static deflection */
	int lift_off;       /* a tyre's total force never pulls: one-sided contact */
	double cyl_soft;    /* the cylinder's stiffness is k3 (1 - cyl_soft) */
	double cyl_harden;  /* ... times (1 + cyl_harden s' / FKT_CYL_SREF), s' toward its load */
	double friction;    /* N: the rollers' Coulomb force against the tip's motion */
	double noise_rms;   /* MPa: the gauge's white noise */
	double drift_rate;  /* MPa/s: the gauge's zero drift, its sign drawn from the seed */
	double cal;         /* the gauge's calibration, a scale (1: none) */
} fkt_effects;

/* What an ideal-0 record did (fkt_record_with fills it if not NULL). */
typedef struct fkt_info {
	int modes;           /* modes kept in the basis */
	double f_top_hz;     /* the highest of them */
	unsigned long steps; /* the driver's steps, rejected ones among them */
	unsigned long rejected;
	long lifted[2]; /* samples with the front, rear tyre's total force <= 0 (off, with lift-off)
			 */
	double min_tyre_force[2]; /* N: the least total force of each tyre at a sample */
	double drift_sign;        /* +1 or -1: the drift's sign this seed drew */
} fkt_info;

/* The effects of "Beyond the textbook" at their constants' sizes; noise 0
 * leaves the gauge ideal (no noise, drift or calibration). */
void fkt_effects_real(fkt_effects *fx, int noise);
/* Every effect off. */
void fkt_effects_none(fkt_effects *fx);

/* Static loads of the truck standing (gravity FKT_G): the front and rear
 * tyres' P[0], P[1] (N, pressing down) from the moments about the tyres,
 * the body's weight at C, the mast's on its axis above the front axle
 * (l1 ahead of C) and the load's l6 further ahead; and the cylinder's
 * force P[2] (N, its size) holding the load's moment m2 g l6 about the
 * pin through its lever h4 cos(alpha). 0, or -1 with *why (a truck
 * refused by fk_check, or one whose rear tyre would carry no load: it
 * tips over). */
int fkt_static_loads(const fk_truck *t, double P[3], const char **why);

/* The record of a knock TIP_SPEED (m/s): samples k = 0 .. floor(T rate)
 * at t = k / rate, at most n, into sigma (MPa). bench holds the geometry,
 * the masses and (for ideal 1) the elements; its six values are replaced
 * by h's. elastic: the model ideal 1 records with (ignored for ideal 0,
 * always elastic). The same seed gives the same record. The number of
 * samples written, or -1 with *why: a non-positive or non-finite hidden
 * value, T outside (0, FKT_T_MAX], rate outside [FKT_RATE_MIN,
 * FKT_RATE_MAX], |tip_speed| above FKT_TIP_MAX, no room, a truck refused,
 * or a driver that diverged. */
long fkt_record(const fk_truck *bench, const fkt_hidden *h, int elastic, double tip_speed, double T,
		double rate, unsigned long seed, int ideal, int noise, double *sigma, size_t n,
		const char **why);

/* The ideal-0 record with the effects fx (for the tests and for a bench
 * that wants one effect alone); info may be NULL. */
long fkt_record_with(const fk_truck *bench, const fkt_hidden *h, const fkt_effects *fx,
		     double tip_speed, double T, double rate, unsigned long seed, double *sigma,
		     size_t n, fkt_info *info, const char **why);

#endif
