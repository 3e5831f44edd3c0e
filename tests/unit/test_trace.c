/*
 * tests/unit/test_trace.c - how a trace is kept: compactly where its values
 * lie on the grid (a free drum trace: under 32 kB, not the 190 kB of its
 * doubles; a hundred of them in a lab), and every value read back with the
 * bits it was pushed with, however it is read (one at a time, a column, all
 * rows, a copy) and whatever it is: on the grid, off it, -0, not finite,
 * at the largest steps the grid takes, across the marks every 64 rows.
 */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>
#include <malloc.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../labs/lab.h"
#include "bench_check.h"

static int same_bits(double a, double b)
{
	return memcmp(&a, &b, sizeof a) == 0;
}

/* Reads t back every way there is and compares each value with want
 * (nrows x ncols, row-major). */
static int reads_back(const lab_trace *t, const double *want, const char *what)
{
	size_t n = t->nrows, nc = t->ncols;
	double *all = trace_values(t), *col = xmalloc(n * sizeof *col + 1);
	lab_trace *copy = trace_copy(t);
	int ok = 1;

	for (size_t c = 0; c < nc; c++) {
		trace_column(t, c, col);
		for (size_t r = 0; r < n && ok; r++) {
			double w = want[r * nc + c];

			if (!same_bits(trace_at(t, r, c), w) || !same_bits(col[r], w) ||
			    !same_bits(all[r * nc + c], w) || !same_bits(trace_at(copy, r, c), w)) {
				check(0, "%s: row %zu column %zu reads back as pushed (%a, got %a)",
				      what, r, c, w, trace_at(t, r, c));
				ok = 0;
			}
		}
	}
	if (ok)
		check(copy->nrows == n,
		      "%s: %zu rows read back bit for bit, one by one, by column, "
		      "whole and copied",
		      what, n);
	trace_free(copy);
	free(col);
	free(all);
	return ok;
}

/* Values on the grid, as a drum trace has them, and at its edges. */
static void test_on_grid(void)
{
	enum { N = 1000 };
	lab_trace *t = trace_new("g", 3, (const char *const[]){ "a", "b", "c" });
	double *want = xmalloc(N * 3 * sizeof *want);
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);

	for (size_t r = 0; r < N; r++) {
		double *w = want + 3 * r;

		/* a ramp, a swing of random steps, and jumps as large as the grid
		 * holds, both ways */
		w[0] = (double)r * 410 / TRACE_GRID;
		w[1] = round(15 * TRACE_GRID * sin(0.05 * (double)r) +
			     (gsl_rng_uniform(rng) - 0.5) * 5000) /
		       TRACE_GRID;
		w[2] = (r % 3 == 0 ? 1 : -1) * (0x1p52 - 1 - (double)(r % 7)) / TRACE_GRID;
		if (r == 500)
			w[2] = 0;
		trace_push(t, w);
	}
	reads_back(t, want, "on the grid");
	/* trimmed, the steps of the ramp and the swing take two bytes each,
	 * the jumps fourteen, and the marks every 64 rows 16 bytes a column */
	trace_trim(t);
	check(trace_bytes(t) <= N * (2 + 2 + 14) + (N / 64 + 1) * 16 * 3 + 3 * 64,
	      "on the grid: %zu bytes for %d rows of three (doubles: %d)", trace_bytes(t), N,
	      N * 24);
	gsl_rng_free(rng);
	free(want);
	trace_free(t);
}

/* Values off the grid from the start, and a column that leaves it halfway:
 * what was on it reads back too, and a -0 or a NaN is not taken for 0. */
static void test_off_grid(void)
{
	enum { N = 300 };
	lab_trace *t = trace_new("o", 4, (const char *const[]){ "sine", "late", "zero", "odd" });
	double *want = xmalloc(N * 4 * sizeof *want);
	static const double odd[] = { NAN, INFINITY, -INFINITY, 0x1p-1074, -0x1p52, 0x1p60, 1.5 };

	for (size_t r = 0; r < N; r++) {
		double *w = want + 4 * r;

		w[0] = 12.5 * sin(0.01 * (double)r);
		w[1] = r < 150 ? (double)r / 8 : 0.1 * (double)r;
		w[2] = r == 200 ? -0.0 : 0.0;
		w[3] = r >= 100 && r < 107 ? odd[r - 100] : -2.0 * (double)r;
		trace_push(t, w);
	}
	reads_back(t, want, "off the grid");
	free(want);
	trace_free(t);
}

/* A bench that rounds its own points pushes whole steps: the same trace as
 * the doubles k / TRACE_GRID, before a column leaves the grid and after. */
static void test_push_grid(void)
{
	enum { N = 200 };
	lab_trace *a = trace_new("k", 2, (const char *const[]){ "x", "y" });
	lab_trace *b = trace_new("k", 2, (const char *const[]){ "x", "y" });
	double *want = xmalloc(N * 2 * sizeof *want);

	for (size_t r = 0; r < N; r++) {
		long long k[2] = { (long long)r * 409 - 70000,
				   (long long)(30000 * cos(0.1 * (double)r)) };
		double v[2] = { (double)k[0] / TRACE_GRID, (double)k[1] / TRACE_GRID };

		if (r == 120) {
			v[1] = M_PI; /* b's y leaves the grid; a's is given steps to the end */
			trace_push(a, v);
		} else {
			trace_push_grid(a, k);
		}
		trace_push(b, v);
		memcpy(want + 2 * r, v, sizeof v);
	}
	reads_back(a, want, "whole steps pushed");
	reads_back(b, want, "the same values pushed as doubles");
	free(want);
	trace_free(a);
	trace_free(b);
}

/* A trace trimmed, or copied, in the middle of a block of 64 rows takes
 * more rows as any other (the sanitizer build sees any write past its
 * storage). */
static void test_grow_after_trim(void)
{
	enum { N = 300 };
	lab_trace *t = trace_new("t", 2, (const char *const[]){ "x", "y" }), *c = NULL;
	double *want = xmalloc(N * 2 * sizeof *want);

	for (size_t r = 0; r < N; r++) {
		double v[2] = { (double)r * 3000 / TRACE_GRID,
				r < 250 ? (double)(r * r) / TRACE_GRID : 0.3 * (double)r };

		if (r == 100 || r == 170)
			trace_trim(t);
		if (r == 150)
			c = trace_copy(t);
		trace_push(t, v);
		if (c)
			trace_push(c, v);
		memcpy(want + 2 * r, v, sizeof v);
	}
	reads_back(t, want, "trimmed at 100 and 170 rows, then grown");
	reads_back(c, want, "copied at 150 rows, then grown");
	free(want);
	trace_free(t);
	trace_free(c);
}

/* The free bench's drum trace, recorded: under 32 kB each, and a hundred in
 * a lab grow the heap by what they say they hold. */
static void test_drum_traces(void)
{
	enum { N = 100 };
	eng_bench *b = new_bench(lab_find("free"), 5);
	char *err = NULL;
	size_t most = 0, total = 0, rows = 0;
	struct mallinfo2 before = mallinfo2(), after;
	int rc = 0;

	for (int i = 0; i < N && rc == 0; i++)
		rc = run(b, "release 15; wait 6.5; record", &err);
	after = mallinfo2();
	check(rc == 0, "%d releases recorded (%s)", N, err ? err : "ok");
	for (size_t i = 0; i < b->sess->nreadings; i++) {
		const lab_trace *t = reading_trace(b->sess->readings[i], "paper");
		size_t n = t ? trace_bytes(t) : 0;

		total += n;
		rows += t ? t->nrows : 0;
		if (n > most)
			most = n;
	}
	check(b->sess->nreadings == N && rows > N * 5000, "%d drum traces of %zu rows on average",
	      N, rows / N);
	check(most < 32 * 1024, "a 300 mm drum trace holds %zu bytes (doubles: %zu), under 32 kB",
	      most, rows / N * 16);
	/* glibc's count of the bytes in use; a sanitizer's allocator keeps
	 * none, and then there is nothing to compare */
	if (after.uordblks > before.uordblks)
		check(after.uordblks - before.uordblks < N * 32 * 1024 + 600 * 1024,
		      "%d recorded traces grow the heap by %zu bytes, under 32 kB each and 600 kB "
		      "for the rest (the traces say they hold %zu)",
		      N, after.uordblks - before.uordblks, total);
	free(err);
	bench_free(b);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_on_grid();
	test_off_grid();
	test_push_grid();
	test_grow_after_trim();
	test_drum_traces();
	return check_done();
}
