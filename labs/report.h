/*
 * labs/report.h - writing analysis results: a small JSON writer that keeps
 * track of commas, and helpers for the plain-text tables and graphs every
 * bench prints. No curses: the TUI shows the same text in a pane.
 */
#ifndef LAB_REPORT_H
#define LAB_REPORT_H

#include <stddef.h>

#include "../engine/util.h"

typedef struct json_writer {
	strbuf *out;
	int depth;
	int first[32]; /* no comma needed yet at this depth */
} json_writer;

void jw_init(json_writer *w, strbuf *out);
void jw_obj(json_writer *w);       /* { */
void jw_obj_end(json_writer *w);   /* } */
void jw_arr(json_writer *w);       /* [ */
void jw_arr_end(json_writer *w);   /* ] */
void jw_key(json_writer *w, const char *key);
void jw_num(json_writer *w, double v); /* null when not finite */
void jw_int(json_writer *w, long v);
void jw_str(json_writer *w, const char *s);
void jw_null(json_writer *w);
/* key + value shorthands */
void jw_knum(json_writer *w, const char *key, double v);
void jw_kint(json_writer *w, const char *key, long v);
void jw_kstr(json_writer *w, const char *key, const char *s);

/* "%.*f" of v, or "-" when not finite, right-aligned in width. */
void rp_cell(strbuf *out, double v, int width, int prec);

/* Least-squares line y = a + b x through n points. Returns 0, or -1 when
 * fewer than two distinct x. r2 may be NULL. */
int rp_line_fit(const double *x, const double *y, size_t n, double *a, double *b, double *r2);

#endif
