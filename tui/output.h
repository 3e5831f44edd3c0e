/*
 * tui/output.h - how benchtop writes text for people: standard output and
 * error messages with every control character and escape sequence made
 * visible (engine/text.h), so that a label or a file name cannot drive the
 * terminal; and the check, at the end, that standard output really was
 * written.
 */
#ifndef TUI_OUTPUT_H
#define TUI_OUTPUT_H

#include <stddef.h>
#include <stdio.h>

/* Writes s[0..len) to f made visible; the newlines and tabs of the
 * program's own layout stay. */
void out_print(FILE *f, const char *s, size_t len);
/* The same for a C string on standard output. */
void out_puts(const char *s);
/* A message on standard error, formatted and then made visible. */
void out_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
/* Makes sure descriptors 0, 1 and 2 are open (on /dev/null, the wrong way
 * round so that using them still fails) before anything else is: a file
 * opened later, a session being saved or the autosave lock, must never
 * become standard output. SQLite takes the same care. */
void out_guard_fds(void);
/* Flushes and closes standard output. When anything written to it was
 * lost (a full disk, a closed pipe with SIGPIPE ignored, /dev/full) says so
 * on standard error and returns rc, or 1 if rc was 0; otherwise rc. */
int out_finish(int rc);

#endif
