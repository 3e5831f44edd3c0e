/*
 * labs/modal_antialias.h - the analyser's anti-alias filter, apart from any
 * bench state (labs/modal.md, "Beyond the textbook").
 *
 * A modern acquisition front end (a delta-sigma converter) samples far
 * faster than fs and decimates through a linear-phase FIR low-pass: flat to
 * AA_PASS fs, 100 dB down from AA_STOP fs, and every channel delayed
 * by the same whole number of samples, AA_DELAY, which the analyser knows
 * and takes off the samples' time stamps. Here the fast rate is the bench's
 * clock (1000 Hz): the filter runs on every tick and is read at the
 * sample ticks. Nothing above AA_STOP fs folds into the band; what lies
 * between AA_PASS and AA_STOP fs folds above AA_PASS fs only, outside the
 * band the random force and the FRF use.
 *
 * Design: the ideal low-pass at (AA_PASS + AA_STOP) / 2 fs through a Kaiser
 * window (its beta from AA_ATTEN_DB, Kaiser's formula), 2 AA_DELAY every + 1
 * taps, their sum 1 (unit gain at 0 Hz).
 */
#ifndef LAB_MODAL_ANTIALIAS_H
#define LAB_MODAL_ANTIALIAS_H

#include <stddef.h>

#define AA_PASS 0.4 /* of fs: the passband's edge */
#define AA_STOP 0.5 /* of fs: the stopband's edge (Nyquist) */
/* dB: the stopband the window is designed for (Kaiser's beta); the taps
 * reach 100 dB at every fs, 6e-6 of ripple in the passband */
#define AA_ATTEN_DB 105.0
#define AA_DELAY    40 /* samples: the filter's delay, on every channel */
#define AA_MAX_CH   6  /* channels one filter holds */

typedef struct aa_filter {
	long every;   /* ticks a sample: the design's; 0 before any */
	size_t ntap;  /* 2 AA_DELAY every + 1 */
	double *tap;  /* ntap, symmetric */
	double *ring; /* AA_MAX_CH rings of ntap inputs */
	size_t head;  /* the ring slot the next input goes to */
} aa_filter;

/* The taps for a sample every `every` ticks (1 to 1000): ntap of them into
 * tap (room for 2 AA_DELAY every + 1). The number of taps, 0 if every is
 * out of range. */
size_t aa_design(long every, double *tap);

/* (Re)designs f for a sample every `every` ticks, its history cleared;
 * nothing when the design is already that. 0, or -1 if every is out of
 * range (f is then as it was). */
int aa_setup(aa_filter *f, long every);
void aa_free(aa_filter *f);

/* One tick's inputs, x[0 .. nch - 1] (nch at most AA_MAX_CH). */
void aa_push(aa_filter *f, const double *x, int nch);

/* Channel c's output now: its input AA_DELAY samples ago, band-limited. */
double aa_out(const aa_filter *f, int c);

/* The filter's delay in ticks: AA_DELAY every (0 before any design). */
long aa_lag(const aa_filter *f);

#endif
