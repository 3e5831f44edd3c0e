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
void jw_bool(json_writer *w, int v); /* true or false */
/* v in the fewest digits that read back as exactly v (sb_add_double), for
 * a value a reader compares (a grade's truth), or null when not finite. */
void jw_exact(json_writer *w, double v);
/* key + value shorthands */
void jw_knum(json_writer *w, const char *key, double v);
void jw_kint(json_writer *w, const char *key, long v);
void jw_kstr(json_writer *w, const char *key, const char *s);
void jw_kbool(json_writer *w, const char *key, int v);

/* "%.*f" of v, or "-" when not finite, right-aligned in width; never "-0". */
void rp_cell(strbuf *out, double v, int width, int prec);

/* text as lines of at most width columns, broken at spaces, the lines after
 * the first indented by indent; a word longer than a line is cut. */
void rp_wrap(strbuf *out, const char *text, int width, int indent);
/* The same for the text a printf format makes. */
void rp_wrapf(strbuf *out, int width, int indent, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

/* Least-squares line y = a + b x through n points. Returns 0, or -1 when
 * fewer than two distinct x. r2 may be NULL. */
int rp_line_fit(const double *x, const double *y, size_t n, double *a, double *b, double *r2);

/*
 * ASCII graphs: y against x for a few series, plain text that fits a
 * terminal or a printed page. Series are told apart by their marker
 * character alone (no colour); where markers of two series fall on one cell
 * the cell shows '*' and the legend says so.
 *
 * Layers, lowest first: rules (':' or '-' lines at a given x or y), traces
 * and joins ('.' between the points of a joined series), markers. A point
 * whose x or y is not finite is skipped, and a join does not cross it.
 */
typedef enum rp_style {
	RP_MARKS,  /* a marker at each point */
	RP_JOINED, /* markers, with '.' along straight lines between them */
	RP_TRACE   /* a line drawn with the series' mark, beneath all markers */
} rp_style;

typedef struct rp_series {
	const double *x, *y; /* borrowed */
	size_t n;
	char mark;         /* 'o', '+', 'x'; '.' suits a trace */
	const char *label; /* in the legend; NULL leaves the series out */
	rp_style style;
} rp_series;

/* A straight line across the whole graph: the half-power level, w = wn. */
typedef struct rp_rule {
	int vertical; /* 1: the line x = at; 0: the line y = at */
	double at;
	char mark; /* ':' or '-' */
	const char *label; /* in the legend; NULL leaves it out */
} rp_rule;

typedef struct rp_plot_spec {
	const char *title;  /* first line; NULL for none */
	const char *xlabel; /* centred under the x axis */
	const char *ylabel; /* above the y axis */
	int width;  /* no line of the graph is longer; 0: 78 */
	int height; /* rows of the plotting area, axes and legend apart; 0: 16 */
	/* Axis ranges: given when min < max; otherwise from the data (and the
	 * rules), widened to whole tick steps. */
	double xmin, xmax, ymin, ymax;
	double xstep, ystep; /* tick spacing; 0: a nice one is chosen */
	const rp_series *series;
	size_t nseries;
	const rp_rule *rules;
	size_t nrules;
} rp_plot_spec;

/* Appends the graph to out, every line ending in '\n'. With no finite
 * point to show it writes one line that says so. */
void rp_plot(strbuf *out, const rp_plot_spec *spec);
/* A tick step of 1, 2 or 5 times a power of ten that cuts span into about
 * n parts. */
double rp_nice_step(double span, int n);

#endif
