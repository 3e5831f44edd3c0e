/*
 * labs/free_peaks.h - the one reader of the free bench's paper: the peaks
 * and troughs of a recorded trace, each placed and numbered by its cycle.
 * The `peaks` command and the paper view get them through lab_free.peaks,
 * and the analysis (labs/free_analysis.c) reads its frequency and its log
 * decrement from the same reader, so that all three see the same peaks.
 */
#ifndef LAB_FREE_PEAKS_H
#define LAB_FREE_PEAKS_H

#include "lab.h"

/* What a student reads the paper to: a steel rule's half-millimetre
 * divisions under a magnifier, a fifth of a division by eye
 * (labs/free.md, "Reading the peaks"). The `peaks` command rounds to it;
 * the analysis does not. */
#define FREE_RULE_MM 0.1

typedef struct free_read {
	lab_peak *peaks;   /* n of them, in order along the paper */
	size_t n;
	double half_mm;    /* paper a half cycle: the slope of the extremes'
			    * positions against their half-cycle numbers */
	const char *why;   /* the trace cannot be read, and why: n is 0 */
} free_read;

/* Reads trace t of reading r (the reading says the drum speed, noise and
 * where the drum was up to speed). Free fr->peaks with free(). */
void free_read_trace(const lab_reading *r, const lab_trace *t, free_read *fr);
/* lab_free.peaks: the peaks of trace k of r when it is the paper. */
size_t free_peaks(const lab_reading *r, size_t k, lab_peak *out, size_t max);

#endif
