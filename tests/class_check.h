/*
 * tests/class_check.h - what the benches' class tests share: a bench on a
 * rig of given factors, the grader's rule for a mark (engine/lab.h,
 * lab_answer), and the commands of a lab sheet, as a student types them.
 */
#ifndef TEST_CLASS_CHECK_H
#define TEST_CLASS_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/bench.h"

/* A bench for lab on the rig whose factors are factor[] (lab->nvary of
 * them); the test stops when it cannot be made. */
static eng_bench *rig_bench_of(const lab_ops *lab, const double *factor, unsigned long seed)
{
	eng_rig rig = { 0 };
	char *cause = NULL;
	eng_bench *b;

	for (size_t j = 0; j < lab->nvary; j++)
		rig.factor[j] = factor[j];
	b = bench_new_rig(lab, seed, &rig, &cause);
	if (!b) {
		printf("FAIL: bench_new_rig on %s: %s\n", lab->id, cause);
		exit(1);
	}
	return b;
}

/* The grader's test of a value against the truth. */
static int within(const lab_answer *a, double v, double truth)
{
	return fabs(v - truth) <= a->tol * fabs(truth) + a->tol_abs;
}

/* The sheet's commands, its lines that start "  > ", one a line; with
 * stop, up to the first that holds it. Caller frees. */
static char *sheet_commands_of(const char *sheet, const char *stop)
{
	strbuf sb;

	sb_init(&sb);
	for (const char *p = sheet; *p;) {
		const char *e = strchr(p, '\n');
		size_t n = e ? (size_t)(e - p) : strlen(p);

		if (n > 4 && memcmp(p, "  > ", 4) == 0) {
			sb_addn(&sb, p + 4, n - 4);
			sb_addc(&sb, '\n');
			if (stop && strstr(sb.s, stop))
				break;
		}
		p += n + (e != NULL);
	}
	return sb_take(&sb);
}

#endif
