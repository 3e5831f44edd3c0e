/*
 * tests/unit/test_roundtrip.c - everything written can be read back: the
 * session file takes back every double bit for bit (random ones, the
 * extremes, subnormals, -0), labels up to the longest the bench accepts,
 * bytes of any kind in a label, parameters typed with more digits than ten,
 * and seeds over the whole range that --seed and the seed command accept.
 */
#include <float.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_rng.h>
#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "../labs/lab.h"
#include "../saves/session_file.h"
#include "bench_check.h"

#define SRC "rt.bts"

static char *format_text(const eng_session *s)
{
	strbuf b;

	sb_init(&b);
	session_format(s, &b);
	return sb_take(&b);
}

/* Parses what session_format wrote; NULL (with a FAIL line) if it will not. */
static eng_session *reparse(const eng_session *s, const char *what)
{
	char *text = format_text(s), *cause = NULL;
	eng_session *p = session_parse(text, strlen(text), SRC, &cause);

	if (!p)
		check(0, "%s: the file written reads back (%s)", what, cause);
	free(cause);
	free(text);
	return p;
}

static int same_bits(double a, double b)
{
	return memcmp(&a, &b, sizeof a) == 0;
}

/* A double from 64 random bits: every exponent and sign equally likely,
 * which decimal printing finds hardest. Not finite ones are drawn again. */
static double random_double(gsl_rng *r)
{
	for (;;) {
		uint64_t bits = (uint64_t)gsl_rng_get(r) << 32 | (uint64_t)gsl_rng_get(r);
		double v;

		memcpy(&v, &bits, sizeof v);
		if (isfinite(v))
			return v;
	}
}

static void test_doubles(void)
{
	static const double extremes[] = {
		DBL_MAX,        -DBL_MAX,        DBL_MIN,        -DBL_MIN,
		DBL_TRUE_MIN,   -DBL_TRUE_MIN,   DBL_MIN / 3,    DBL_MIN - DBL_TRUE_MIN,
		1e-310,         -7.41e-321,      0.0,            -0.0,
		1.0,            0.1,             1.0 / 3,        DBL_EPSILON,
		1 + DBL_EPSILON, 123456789012345678.0, 0.123456789012345, 9007199254740993.0,
	};
	size_t next = sizeof extremes / sizeof *extremes, nrand = 5000, bad = 0, first_bad = 0;
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	eng_session *s = session_new(lab_find("free"), 1), *p;
	lab_reading *rd = reading_new(0, "numbers");
	lab_trace *t = trace_new("values", 2, (const char *const[]){ "i", "v" });
	double *want = xmalloc((next + nrand) * sizeof *want);

	gsl_rng_set(r, 20261212);
	for (size_t i = 0; i < next + nrand; i++) {
		char name[32];

		want[i] = i < next ? extremes[i] : random_double(r);
		snprintf(name, sizeof name, "f%zu", i);
		reading_num(rd, name, want[i]);
		trace_push(t, (const double[]){ (double)i, want[i] });
	}
	reading_add_trace(rd, t);
	session_add_reading(s, rd);
	p = reparse(s, "doubles");
	for (size_t i = 0; p && i < next + nrand; i++) {
		char name[32];
		const lab_trace *pt = reading_trace(p->readings[0], "values");

		snprintf(name, sizeof name, "f%zu", i);
		if (!same_bits(reading_get(p->readings[0], name, NAN), want[i]) ||
		    !pt || pt->nrows != next + nrand || !same_bits(trace_at(pt, i, 1), want[i])) {
			if (!bad++)
				first_bad = i;
		}
	}
	check(p && bad == 0,
	      "%zu extremes (DBL_MAX, DBL_TRUE_MIN, subnormals, -0 ...) and %zu random doubles "
	      "read back bit for bit as fields and trace rows (%zu differ, the first %.17g)",
	      next, nrand, bad, bad ? want[first_bad] : 0.0);
	if (p) {
		char *a = format_text(s), *b = format_text(p);

		check(strcmp(a, b) == 0, "doubles: writing what was read gives the same file");
		free(a);
		free(b);
	}
	session_free(p);
	session_free(s);
	free(want);
	gsl_rng_free(r);
}

/* The spellings the writer takes short cuts for: multiples of 2^-13 (the
 * drum's trace points) and of powers of ten (typed values) are written as
 * plain decimals, exactly; a strtod of the text must give the same bits,
 * and the text must be the short one a person typed. */
static void test_spellings(void)
{
	static const struct {
		double v;
		const char *text;
	} plain[] = {
		{ 0.5, "0.5" },
		{ 2000, "2000" },
		{ -0.25, "-0.25" },
		{ 0.1, "0.1" },
		{ 0.22, "0.22" },
		{ 12.5, "12.5" },
		{ 1e-5, "0.00001" },
		{ 0.0, "0" },
		{ -3, "-3" },
		{ 1.0 / 8192, "0.0001220703125" },
		{ 123456789012.0, "123456789012" },
		{ -0.0, "-0" },
		{ 1e20, "1e+20" },
		{ 1.0 / 3, "0.33333333333333331" },
	};
	gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
	size_t bad = 0, n = 0;

	for (size_t i = 0; i < sizeof plain / sizeof *plain; i++) {
		strbuf b;

		sb_init(&b);
		sb_add_double(&b, plain[i].v);
		check(strcmp(b.s, plain[i].text) == 0 && same_bits(strtod(b.s, NULL), plain[i].v),
		      "%.17g is written %s and reads back (wrote %s)", plain[i].v, plain[i].text,
		      b.s);
		sb_free(&b);
	}
	gsl_rng_set(r, 7);
	for (int i = 0; i < 20000; i++, n++) {
		/* a trace point to 2^-13 mm, up to a metre either way, and a
		 * decimal of up to 9 places */
		double tp = (double)((long)gsl_rng_uniform_int(r, 16384000) - 8192000) / 8192;
		double dd = (double)((long)gsl_rng_uniform_int(r, 2000000000) - 1000000000) /
			    pow(10, (double)gsl_rng_uniform_int(r, 10));
		const double vs[2] = { tp, dd };

		for (int k = 0; k < 2; k++) {
			strbuf b;

			sb_init(&b);
			sb_add_double(&b, vs[k]);
			if (!same_bits(strtod(b.s, NULL), vs[k]) || strlen(b.s) > 24)
				bad++;
			sb_free(&b);
		}
	}
	check(bad == 0,
	      "%zu trace points on the 2^-13 mm grid and as many decimals of up to 9 "
	      "places read back bit for bit, none longer than 24 characters (%zu not)",
	      n, bad);
	gsl_rng_free(r);
}

/* The example: a bar damped long enough that the tip's reading is a
 * subnormal number. The file the bench writes must open again. */
static void test_subnormal_reading(void)
{
	eng_bench *b = new_bench(lab_find("free"), 1);
	char *err = NULL;
	const lab_reading *r;
	eng_session *p;
	double tip;

	check(run(b, "set noise 0; set Tf 0; set c 3; release 10; wait 300; record", &err) == 0,
	      "subnormal: the script runs (%s)", err ? err : "ok");
	free(err);
	r = last(b);
	tip = r ? reading_get(r, "tip_mm", NAN) : NAN;
	check(tip != 0 && fabs(tip) < DBL_MIN, "subnormal: the tip reads %g, below DBL_MIN", tip);
	p = reparse(b->sess, "subnormal");
	check(p && p->nreadings == 1 && same_bits(reading_get(p->readings[0], "tip_mm", NAN), tip),
	      "subnormal: the file opens and the tip reading is the same double");
	session_free(p);
	bench_free(b);
}

/* A parameter typed with 15 significant digits: the log must spell it so
 * that a replay sets the same double, and the replay reads the same. */
static void test_long_parameter(void)
{
	const lab_ops *lab = lab_find("free");
	eng_bench *b = new_bench(lab, 3), *r = NULL;
	char *err = NULL;
	int m = lab_param_index(lab, "M");
	eng_session *p;

	check(run(b, "set M 0.123456789012345; release 10; wait 2; record", &err) == 0,
	      "long parameter: the script runs (%s)", err ? err : "ok");
	free(err);
	err = NULL;
	p = reparse(b->sess, "long parameter");
	if (p)
		r = bench_from_session(p, &err);
	check(r && same_bits(r->params[m], 0.123456789012345),
	      "long parameter: the replay sets M = 0.123456789012345 exactly, not %.17g (%s)",
	      r ? r->params[m] : NAN, err ? err : "ok");
	check(r && r->sess->nreadings == 1 &&
		      same_bits(reading_get(r->sess->readings[0], "tip_mm", NAN),
				reading_get(b->sess->readings[0], "tip_mm", NAN)),
	      "long parameter: the replay takes the same tip reading");
	free(err);
	/* And an initial value of the same kind, through the file. */
	if (!p) {
		bench_free(b);
		return;
	}
	p->initial[m] = 0.987654321098765;
	{
		eng_session *q = reparse(p, "initial");

		check(q && same_bits(q->initial[m], 0.987654321098765),
		      "long parameter: an initial value with 15 digits reads back exactly");
		session_free(q);
	}
	bench_free(r);
	session_free(p);
	bench_free(b);
}

/* A label taken through the bench and the file; 1 if it came back as is. */
static int label_round_trip(const char *label)
{
	eng_bench *b = new_bench(lab_find("free"), 1);
	strbuf stmt, out;
	char *err = NULL;
	eng_session *p;
	int ok;

	/* The statement as the log would spell it, so that the bench sees
	 * the label as one word whatever it holds. */
	sb_init(&stmt);
	sb_add(&stmt, "record \"");
	for (const char *c = label; *c; c++) {
		if (*c == '"' || *c == '\\')
			sb_addc(&stmt, '\\');
		sb_addc(&stmt, *c);
	}
	sb_addc(&stmt, '"');
	sb_init(&out);
	ok = bench_exec(b, stmt.s, &out, &err) == 0 && b->sess->nreadings == 1 &&
	     strcmp(b->sess->readings[0]->label, label) == 0;
	free(err);
	err = NULL;
	p = ok ? reparse(b->sess, "label") : NULL;
	ok = p && p->nreadings == 1 && strcmp(p->readings[0]->label, label) == 0;
	/* The log's record replays to the same label. */
	if (ok) {
		eng_bench *r = bench_from_session(p, &err);

		ok = r && r->sess->nreadings == 1 && strcmp(r->sess->readings[0]->label, label) == 0;
		bench_free(r);
	}
	free(err);
	session_free(p);
	sb_free(&out);
	sb_free(&stmt);
	bench_free(b);
	return ok;
}

static void test_labels(void)
{
	static const char *const odd[] = {
		"\xcf\x89\xe2\x82\x80 \xe2\x89\x88 36.6 rad/s \xe2\x80\x94 Z\xc3\xbcrich", /* valid */
		"\xf0\x9f\x94\xa7 spanner",                                     /* 4-byte UTF-8 */
		"bad \xff\xfe bytes",                                           /* not UTF-8 */
		"cut \xe2\x82",                                                 /* a cut sequence */
		"lone \x80 continuation, overlong \xc0\xaf",
		"quotes \" and \\ and # and ;",
	};
	eng_bench *b = new_bench(lab_find("free"), 1);
	char *longest = xmalloc(SESSION_MAX_WORD + 2), *err = NULL;
	strbuf stmt;

	for (size_t i = 0; i < sizeof odd / sizeof *odd; i++)
		check(label_round_trip(odd[i]), "label %zu of odd bytes goes through the bench, the "
						"file and a replay unchanged",
		      i + 1);
	/* The longest label the bench takes, of every printable byte. */
	for (int i = 0; i < SESSION_MAX_WORD; i++)
		longest[i] = (char)(0x20 + i % 0x5f);
	longest[SESSION_MAX_WORD] = '\0';
	check(label_round_trip(longest), "a label of %d bytes, the most, reads back", SESSION_MAX_WORD);
	/* One byte more is refused before anything is recorded. */
	memset(longest, 'x', SESSION_MAX_WORD + 1);
	longest[SESSION_MAX_WORD + 1] = '\0';
	sb_init(&stmt);
	sb_printf(&stmt, "record %s", longest);
	check(refused(b, stmt.s, "at most 1024 bytes", &err) && b->sess->nreadings == 0,
	      "a label of %d bytes is refused (%s)", SESSION_MAX_WORD + 1, err ? err : "taken");
	free(err);
	err = NULL;
	/* Control characters cannot be spelt in the log: refused, not
	 * flattened to blanks there (which made a replay differ). */
	refuse(b, "record \"a\tb\"", "control character (0x09)");
	refuse(b, "record \"bell\a\"", "control character (0x07)");
	refuse(b, "release \"1\x7f\"", "control character (0x7f)");
	check(b->sess->nreadings == 0 && b->sess->nlog == 0, "control characters: nothing recorded");
	/* The reader takes them from a file (as \xHH), and gives them back. */
	{
		eng_session *s = session_new(lab_find("free"), 1), *p;

		session_add_reading(s, reading_new(0, "tab\there, nl\nthere, \x01\x1f\x7f end"));
		p = reparse(s, "control label");
		check(p && strcmp(p->readings[0]->label, "tab\there, nl\nthere, \x01\x1f\x7f end") == 0,
		      "a label with control characters read from a file is written back as it was");
		session_free(p);
		session_free(s);
	}
	{
		/* A statement over the limit is refused too, as a whole. */
		char *big = xmalloc(BENCH_MAX_STMT + 16);

		memcpy(big, "release ", 8);
		memset(big + 8, '0', BENCH_MAX_STMT);
		strcpy(big + 8 + BENCH_MAX_STMT - 2, "15");
		char *e = NULL;

		check(refused(b, big, "at most 4096 bytes", &e),
		      "a statement of %d bytes is refused (%.60s)", BENCH_MAX_STMT + 10,
		      e ? e : "taken");
		free(e);
		free(big);
	}
	sb_free(&stmt);
	free(longest);
	bench_free(b);
}

static void test_seeds(void)
{
	char max[32], over[32];
	unsigned long v = 7;
	eng_session *s = session_new(lab_find("free"), ENG_SEED_MAX), *p;
	char *cause = NULL, *text;

	snprintf(max, sizeof max, "%ld", LONG_MAX);
	snprintf(over, sizeof over, "%lu", (unsigned long)LONG_MAX + 1);
	check(parse_seed("0", &v) == 0 && v == 0, "parse_seed takes 0");
	check(parse_seed(max, &v) == 0 && v == (unsigned long)LONG_MAX, "parse_seed takes %s", max);
	check(parse_seed(over, &v) == -1, "parse_seed refuses %s", over);
	check(parse_seed("-1", &v) && parse_seed("+1", &v) && parse_seed(" 1", &v) &&
		      parse_seed("-0", &v) && parse_seed("", &v) && parse_seed("1x", &v),
	      "parse_seed refuses a sign, a blank, junk and nothing");
	p = reparse(s, "seed");
	check(p && p->seed == (unsigned long)LONG_MAX, "seed %s reads back from the file", max);
	session_free(p);
	session_free(s);
	text = xasprintf("benchtop-session 1.0\nlab free\nseed %s\ntime 0\n", over);
	p = session_parse(text, strlen(text), SRC, &cause);
	check(!p && cause && strstr(cause, SRC ":3:") && strstr(cause, max),
	      "the reader refuses seed %s, naming the line and the range (%s)", over,
	      cause ? cause : "read");
	free(cause);
	free(text);
	session_free(p);
	{
		eng_bench *b = new_bench(lab_find("free"), 1);
		char *stmt = xasprintf("seed %s", max), *err = NULL;

		check(run(b, stmt, &err) == 0 && b->sess->seed == (unsigned long)LONG_MAX,
		      "the seed command takes %s (%s)", max, err ? err : "ok");
		free(err);
		free(stmt);
		stmt = xasprintf("seed %s", over);
		refuse(b, stmt, "whole number");
		refuse(b, "seed -1", "whole number");
		free(stmt);
		bench_free(b);
	}
}

int main(void)
{
	gsl_set_error_handler_off();
	test_doubles();
	test_spellings();
	test_subnormal_reading();
	test_long_parameter();
	test_labels();
	test_seeds();
	return check_done();
}
