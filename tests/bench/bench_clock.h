/*
 * tests/bench/bench_clock.h - what the model benchmarks share: a monotonic
 * clock in seconds and the comparison qsort needs to take a median. All
 * static, as tests/check.h is.
 */
#ifndef TEST_BENCH_CLOCK_H
#define TEST_BENCH_CLOCK_H

#include <time.h>

static double now(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* For qsort of doubles, in increasing order. */
static int cmp(const void *a, const void *b)
{
	double x = *(const double *)a, y = *(const double *)b;

	return (x > y) - (x < y);
}

#endif
