/*
 * tests/check.h - the unit tests' checks: each prints one PASS or FAIL line
 * with its label (tests/run-tests.sh counts them), and check_done() gives
 * the exit status.
 */
#ifndef TEST_CHECK_H
#define TEST_CHECK_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>

static int check_failures, check_count;

/* Not every test uses every check. */
#pragma GCC diagnostic ignored "-Wunused-function"

__attribute__((format(printf, 2, 3))) static int check(int ok, const char *fmt, ...)
{
	va_list ap;

	check_count++;
	if (!ok)
		check_failures++;
	fputs(ok ? "PASS: " : "FAIL: ", stdout);
	va_start(ap, fmt);
	vprintf(fmt, ap);
	va_end(ap);
	putchar('\n');
	fflush(stdout);
	return ok;
}

/* |got - want| <= rel * |want| */
__attribute__((format(printf, 4, 5))) static int check_rel(double got, double want, double rel,
							   const char *fmt, ...)
{
	va_list ap;
	int ok = isfinite(got) && fabs(got - want) <= rel * fabs(want);
	char label[256];

	va_start(ap, fmt);
	vsnprintf(label, sizeof label, fmt, ap);
	va_end(ap);
	return check(ok, "%s: got %.8g, want %.8g (within %.3g%%)", label, got, want, 100 * rel);
}

__attribute__((format(printf, 4, 5))) static int check_abs(double got, double want, double tol,
							   const char *fmt, ...)
{
	va_list ap;
	int ok = isfinite(got) && fabs(got - want) <= tol;
	char label[256];

	va_start(ap, fmt);
	vsnprintf(label, sizeof label, fmt, ap);
	va_end(ap);
	return check(ok, "%s: got %.8g, want %.8g (within %.3g)", label, got, want, tol);
}

static int check_done(void)
{
	return check_failures ? 1 : 0;
}

#endif
