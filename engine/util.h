/*
 * engine/util.h - small helpers shared by every layer: allocation that dies
 * cleanly on exhaustion, a growable string buffer, and strict number parsing.
 *
 * Nothing here knows about curses, labs or files.
 */
#ifndef ENG_UTIL_H
#define ENG_UTIL_H

#include <signal.h>
#include <stdarg.h>
#include <stddef.h>

/* Set by the front ends' SIGINT, SIGTERM and SIGHUP handlers: long work in
 * the engine (a replay) checks it and stops. Once set it stays set: the
 * process is on its way out. */
extern volatile sig_atomic_t eng_interrupted;

/* Called before the process dies of memory exhaustion; the TUI sets it so the
 * terminal is restored first. */
extern void (*eng_fatal_hook)(void);

void *xmalloc(size_t n);
void *xcalloc(size_t n, size_t size);
void *xrealloc(void *p, size_t n);
char *xstrdup(const char *s);
char *xasprintf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
char *xvasprintf(const char *fmt, va_list ap) __attribute__((format(printf, 1, 0)));
void eng_fatal(const char *fmt, ...) __attribute__((format(printf, 1, 2), noreturn));

/* A growable, always NUL-terminated string. */
typedef struct strbuf {
	char *s;
	size_t len, cap;
} strbuf;

void sb_init(strbuf *b);
void sb_free(strbuf *b);
void sb_clear(strbuf *b);
void sb_add(strbuf *b, const char *s);
void sb_addn(strbuf *b, const char *s, size_t n);
void sb_addc(strbuf *b, char c);
void sb_printf(strbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
void sb_vprintf(strbuf *b, const char *fmt, va_list ap);
/* Hands the string to the caller (free it) and leaves b empty. */
char *sb_take(strbuf *b);

/* A decimal spelling of v that strtod reads back as exactly v (the same
 * bits, -0 included): the plain decimal of a typed value such as 0.5 or
 * 2000, otherwise 17 significant digits. */
void sb_add_double(strbuf *b, double v);

/* Strict parsing: the whole string must be a finite number. 0 on success.
 * A number too small for a double (1e-320) reads as the nearest one, a
 * subnormal or 0, as the C library gives it; one too large is an error. */
int parse_double(const char *s, double *out);
int parse_long(const char *s, long *out);
/* A seed: digits only, 0 to ENG_SEED_MAX. The one rule for --seed, the
 * seed command and the session file. */
#define ENG_SEED_MAX LONG_MAX /* from <limits.h> */
int parse_seed(const char *s, unsigned long *out);

#endif
