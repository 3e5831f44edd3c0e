/* engine/util.c - see util.h. */
#include "util.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void (*eng_fatal_hook)(void);
volatile sig_atomic_t eng_interrupted;

void eng_fatal(const char *fmt, ...)
{
	va_list ap;

	if (eng_fatal_hook)
		eng_fatal_hook();
	fputs("benchtop: ", stderr);
	va_start(ap, fmt);
	vfprintf(stderr, fmt, ap);
	va_end(ap);
	fputc('\n', stderr);
	exit(70);
}

void *xmalloc(size_t n)
{
	void *p = malloc(n ? n : 1);

	if (!p)
		eng_fatal("out of memory (%zu bytes)", n);
	return p;
}

void *xcalloc(size_t n, size_t size)
{
	void *p = calloc(n ? n : 1, size ? size : 1);

	if (!p)
		eng_fatal("out of memory (%zu x %zu bytes)", n, size);
	return p;
}

void *xrealloc(void *p, size_t n)
{
	void *q = realloc(p, n ? n : 1);

	if (!q)
		eng_fatal("out of memory (%zu bytes)", n);
	return q;
}

char *xstrdup(const char *s)
{
	size_t n = strlen(s) + 1;

	return memcpy(xmalloc(n), s, n);
}

char *xvasprintf(const char *fmt, va_list ap)
{
	strbuf b;

	sb_init(&b);
	sb_vprintf(&b, fmt, ap);
	return sb_take(&b);
}

char *xasprintf(const char *fmt, ...)
{
	va_list ap;
	char *s;

	va_start(ap, fmt);
	s = xvasprintf(fmt, ap);
	va_end(ap);
	return s;
}

void sb_init(strbuf *b)
{
	b->cap = 64;
	b->len = 0;
	b->s = xmalloc(b->cap);
	b->s[0] = '\0';
}

void sb_free(strbuf *b)
{
	free(b->s);
	b->s = NULL;
	b->len = b->cap = 0;
}

void sb_clear(strbuf *b)
{
	b->len = 0;
	b->s[0] = '\0';
}

static void sb_grow(strbuf *b, size_t extra)
{
	if (b->len + extra + 1 <= b->cap)
		return;
	while (b->len + extra + 1 > b->cap)
		b->cap *= 2;
	b->s = xrealloc(b->s, b->cap);
}

void sb_addn(strbuf *b, const char *s, size_t n)
{
	sb_grow(b, n);
	memcpy(b->s + b->len, s, n);
	b->len += n;
	b->s[b->len] = '\0';
}

void sb_add(strbuf *b, const char *s)
{
	sb_addn(b, s, strlen(s));
}

void sb_addc(strbuf *b, char c)
{
	sb_addn(b, &c, 1);
}

void sb_vprintf(strbuf *b, const char *fmt, va_list ap)
{
	va_list aq;
	int n;

	va_copy(aq, ap);
	n = vsnprintf(b->s + b->len, b->cap - b->len, fmt, aq);
	va_end(aq);
	if (n < 0)
		return;
	if ((size_t)n >= b->cap - b->len) {
		sb_grow(b, (size_t)n);
		vsnprintf(b->s + b->len, b->cap - b->len, fmt, ap);
	}
	b->len += (size_t)n;
}

void sb_printf(strbuf *b, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	sb_vprintf(b, fmt, ap);
	va_end(ap);
}

char *sb_take(strbuf *b)
{
	char *s = b->s;

	b->s = NULL;
	b->len = b->cap = 0;
	return s;
}

/* Writes (neg ? -1 : 1) k 10^-d as a plain decimal, trailing zeros of its
 * fraction dropped. */
static void add_scaled(strbuf *b, int neg, unsigned long long k, int d)
{
	char digits[32], *q = digits + sizeof digits;
	int n = 0;

	while (d > 0 && k % 10 == 0) {
		k /= 10;
		d--;
	}
	do {
		*--q = (char)('0' + k % 10);
		k /= 10;
		n++;
	} while (k || n <= d);
	if (neg)
		sb_addc(b, '-');
	sb_addn(b, q, (size_t)(n - d));
	if (d) {
		sb_addc(b, '.');
		sb_addn(b, q + n - d, (size_t)d);
	}
}

/* v as a whole number k of 10^-d, when it is exactly the double nearest
 * k 10^-d: then glibc's correctly rounded strtod reads the decimal back to
 * the same bits. Typed values, times and most settings are of this kind,
 * and spelling them takes integer arithmetic, not printf's conversion,
 * which costs the session file most of its writing time. */
static int add_decimal(strbuf *b, double v)
{
	static const double p10[] = { 1, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9 };

	if (!isfinite(v) || (v == 0 && signbit(v)))
		return 0;
	for (int d = 0; d < 10; d++) {
		double x = v * p10[d];

		if (fabs(x) >= 9e15)
			return 0; /* past 2^53: no longer exact */
		if ((double)llround(x) / p10[d] == v) {
			add_scaled(b, v < 0, (unsigned long long)llabs(llround(x)), d);
			return 1;
		}
	}
	return 0;
}

/* v as k 2^-13 exactly (a trace point, or 0.5, or 2000): its decimal is
 * k 5^13 10^-13, exact in at most 13 places, by integer arithmetic alone. */
static int add_binary_fraction(strbuf *b, double v)
{
	double x = v * 8192; /* exact: a power of two */

	if (!(fabs(x) < 1.4e10) || x != (double)llrint(x) || (v == 0 && signbit(v)))
		return 0; /* past 2^64 / 5^13, not a multiple, or -0 */
	add_scaled(b, v < 0, (unsigned long long)llabs(llrint(x)) * 1220703125ULL, 13); /* 5^13 */
	return 1;
}

void sb_add_double(strbuf *b, double v)
{
	char buf[40];

	if (add_binary_fraction(b, v) || add_decimal(b, v))
		return;
	/* 17 significant digits always read back (IEEE double); a number that
	 * needs them all is most numbers a model computes, and trying 15 and
	 * 16 first would double the cost of the rest. */
	snprintf(buf, sizeof buf, "%.17g", v);
	sb_add(b, buf);
}

/* strtod sets ERANGE for an underflow too, where it still returns the
 * nearest double (a subnormal such as 7.4e-321, or 0): that is a number,
 * and the writer prints such numbers. Only an overflow, which comes back
 * as HUGE_VAL, is refused, and isfinite sees it. */
int parse_double(const char *s, double *out)
{
	char *end;
	double v;

	if (!s || !*s)
		return -1;
	errno = 0;
	v = strtod(s, &end);
	if (*end != '\0' || !isfinite(v))
		return -1;
	*out = v;
	return 0;
}

int parse_seed(const char *s, unsigned long *out)
{
	long v;

	/* strtol would take blanks, a sign and "-0": a seed is digits. */
	if (!s || *s < '0' || *s > '9' || parse_long(s, &v) || v < 0 || v > ENG_SEED_MAX)
		return -1;
	*out = (unsigned long)v;
	return 0;
}

int parse_long(const char *s, long *out)
{
	char *end;
	long v;

	if (!s || !*s)
		return -1;
	errno = 0;
	v = strtol(s, &end, 10);
	if (*end != '\0' || errno == ERANGE)
		return -1;
	*out = v;
	return 0;
}
