/*
 * tests/bench_check.h - helpers shared by the unit tests that drive a bench
 * through the command language or read an analysis: a bench for a lab, a
 * script run, the checks that a statement is refused (and changes nothing in
 * the log) or only says something, the last reading, and lookups in JSON
 * and report text. Like check.h, all static: each test takes what it uses.
 */
#ifndef TEST_BENCH_CHECK_H
#define TEST_BENCH_CHECK_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/bench.h"
#include "check.h"

/* Not every test uses every helper. */
#pragma GCC diagnostic ignored "-Wunused-function"

/* A bench for lab; a failure ends the test with a FAIL line. */
static eng_bench *new_bench(const lab_ops *lab, unsigned long seed)
{
	char *cause = NULL;
	eng_bench *b = bench_new(lab, seed, &cause);

	if (!b) {
		printf("FAIL: bench_new: %s\n", cause);
		exit(1);
	}
	return b;
}

/* Runs a script, its output thrown away; bench_run_text's return. */
static int run(eng_bench *b, const char *script, char **err)
{
	strbuf out;
	int rc;

	sb_init(&out);
	rc = bench_run_text(b, "test", script, strlen(script), 1, &out, err);
	sb_free(&out);
	return rc;
}

/* Runs a script; returns its output (caller frees) or NULL on error. */
static char *run_output(eng_bench *b, const char *script, char **err)
{
	strbuf out;

	sb_init(&out);
	if (bench_run_text(b, "test", script, strlen(script), 1, &out, err)) {
		sb_free(&out);
		return NULL;
	}
	return sb_take(&out);
}

/* 1 when stmt is refused with an error naming want and nothing is added to
 * the log; *err is the error, if any (caller frees). */
static int refused(eng_bench *b, const char *stmt, const char *want, char **err)
{
	strbuf out;
	size_t before = b->sess->nlog;
	int rc;

	sb_init(&out);
	rc = bench_exec(b, stmt, &out, err);
	sb_free(&out);
	return rc == -1 && *err && strstr(*err, want) && b->sess->nlog == before;
}

/* Checks that stmt is refused naming want, with nothing logged. */
static void refuse(eng_bench *b, const char *stmt, const char *want)
{
	char *err = NULL;
	int ok = refused(b, stmt, want, &err);

	check(ok, "'%s' is refused naming '%s' (%s)", stmt, want, err ? err : "accepted");
	free(err);
}

/* Checks that stmt is accepted and its output includes want. */
static void says(eng_bench *b, const char *stmt, const char *want)
{
	strbuf out;
	char *err = NULL;
	int rc;

	sb_init(&out);
	rc = bench_exec(b, stmt, &out, &err);
	check(rc == 0 && strstr(out.s, want), "'%s' only says '%s'", stmt, want);
	free(err);
	sb_free(&out);
}

/* The session's last reading, NULL before the first. */
static const lab_reading *last(const eng_bench *b)
{
	return b->sess->nreadings ? b->sess->readings[b->sess->nreadings - 1] : NULL;
}

/* An analysis (forced_analyze, gear_analyze, ...) of s as text or JSON
 * (caller frees); a failure prints a FAIL line naming it. */
static char *run_analysis(int (*analyze)(const eng_session *, int, strbuf *, char **),
			  const char *name, const eng_session *s, int json)
{
	strbuf out;
	char *cause = NULL;
	int rc;

	sb_init(&out);
	rc = analyze(s, json, &out, &cause);
	if (rc != 0)
		printf("FAIL: %s returned %d: %s\n", name, rc, cause ? cause : "?");
	free(cause);
	return sb_take(&out);
}

/* The number after the n-th (from 0) "key": in a JSON text; NAN for null. */
static double jnum(const char *json, const char *key, int n)
{
	char pat[64];
	const char *p = json;

	snprintf(pat, sizeof pat, "\"%s\":", key);
	for (int i = 0; i <= n; i++) {
		p = strstr(p, pat);
		if (!p)
			return NAN;
		p += strlen(pat);
	}
	if (strncmp(p, "null", 4) == 0)
		return NAN;
	return strtod(p, NULL);
}

/* The string after the n-th "key":, copied into buf; "" when absent. */
static const char *jstr(const char *json, const char *key, int n, char *buf, size_t size)
{
	char pat[64];
	const char *p = json, *e;

	buf[0] = '\0';
	snprintf(pat, sizeof pat, "\"%s\":\"", key);
	for (int i = 0; i <= n; i++) {
		p = strstr(p, pat);
		if (!p)
			return buf;
		p += strlen(pat);
	}
	e = strchr(p, '"');
	if (e && (size_t)(e - p) < size) {
		memcpy(buf, p, (size_t)(e - p));
		buf[e - p] = '\0';
	}
	return buf;
}

/* How many times what stands in text. */
static size_t count(const char *text, const char *what)
{
	size_t n = 0;

	for (const char *p = strstr(text, what); p; p = strstr(p + 1, what))
		n++;
	return n;
}

/* The width of the longest line of text. */
static size_t longest_line(const char *text)
{
	size_t w = 0;

	for (const char *p = text; *p;) {
		const char *e = strchr(p, '\n');
		size_t n = e ? (size_t)(e - p) : strlen(p);

		if (n > w)
			w = n;
		if (!e)
			break;
		p = e + 1;
	}
	return w;
}

#endif
