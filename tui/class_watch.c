/*
 * tui/class_watch.c - benchtop class watch: one row per student, the
 * columns of `benchtop class status`, read again every second.
 *
 * Keys: q quits; < and > (or F6 for the next) choose the column the rows
 * are sorted by, i turns the order round; the arrows, PgUp, PgDn, Home and
 * End scroll. The footer says so. Everything shown from the status files
 * goes through screen_put, which shows control characters in their visible
 * form (and saves/live.c has already checked or cut every field).
 */
#include "class_watch.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../saves/live.h"
#include "screen.h"

enum col { C_LOGIN, C_BENCH, C_STATE, C_READ, C_ANS, C_SUB, C_ACTIVE, C_HOST, C_N };

static const struct {
	const char *title;
	int width; /* the last column takes what is left */
	int right; /* numbers to the right */
} cols[C_N] = {
	/* each wide enough for its title and the sort mark after it */
	{ "LOGIN", 14, 0 }, { "BENCH", 8, 0 },   { "STATE", 11, 0 },  { "READINGS", 9, 1 },
	{ "ANSWERS", 8, 1 }, { "SUBMIT", 7, 0 }, { "ACTIVE", 8, 0 },  { "HOST", 0, 0 },
};

static int sort_col = C_LOGIN, sort_down;

static int cmp_num(long long a, long long b)
{
	return a < b ? -1 : a > b;
}

static int cmp_rows(const void *pa, const void *pb)
{
	const live_row *a = pa, *b = pb;
	int c = 0;

	switch (sort_col) {
	case C_LOGIN: c = strcmp(a->login, b->login); break;
	case C_BENCH: c = strcmp(a->bench, b->bench); break;
	case C_STATE: c = cmp_num(a->state, b->state); break;
	case C_READ: c = cmp_num(a->readings, b->readings); break;
	case C_ANS: c = cmp_num(a->answers, b->answers); break;
	case C_SUB: c = cmp_num(a->submitted, b->submitted); break;
	case C_ACTIVE: c = cmp_num(a->active, b->active); break;
	default: c = strcmp(a->host, b->host); break;
	}
	if (sort_down)
		c = -c;
	return c ? c : strcmp(a->login, b->login); /* a steady order among equals */
}

static void cell(const live_row *r, int col, time_t now, char *buf, size_t n)
{
	struct tm tm;
	time_t t = (time_t)r->active;

	if (r->state == LIVE_NOT_STARTED && col != C_LOGIN && col != C_STATE) {
		snprintf(buf, n, "-");
		return;
	}
	switch (col) {
	case C_LOGIN: snprintf(buf, n, "%s%s", r->login, r->owner[0] ? "*" : ""); break;
	case C_BENCH: snprintf(buf, n, "%s", r->bench); break;
	case C_STATE:
		if (r->sessions > 1)
			snprintf(buf, n, "running x%d", r->sessions);
		else
			snprintf(buf, n, "%s", live_state_name(r->state));
		break;
	case C_READ: snprintf(buf, n, "%ld", r->readings); break;
	case C_ANS: snprintf(buf, n, "%ld", r->answers); break;
	case C_SUB: snprintf(buf, n, "%s", r->submitted ? "yes" : "no"); break;
	case C_ACTIVE:
		if (r->active <= 0 || now - t > 86400) {
			snprintf(buf, n, r->active <= 0 ? "-" : ">1 day");
		} else {
			localtime_r(&t, &tm);
			strftime(buf, n, "%H:%M:%S", &tm);
		}
		break;
	default: snprintf(buf, n, "%s", r->host); break;
	}
}

static void put_cell(int y, int x, int w, const char *s, int right, enum screen_el el)
{
	int sw = screen_width(s);

	if (right && sw < w) {
		screen_put(y, x, w - sw, "", el);
		screen_put(y, x + w - sw, sw, s, el);
	} else {
		screen_put(y, x, w, s, el);
	}
}

static void draw(const char *name, const live_table *t, time_t now, int *top)
{
	int running = 0, submitted = 0, body = LINES - 3, x = 0;
	char head[256], clock[16], buf[300];
	struct tm tm;

	erase();
	if (screen_too_small(1))
		return;
	for (size_t i = 0; i < t->n; i++) {
		running += t->rows[i].state == LIVE_RUNNING;
		submitted += t->rows[i].submitted;
	}
	localtime_r(&now, &tm);
	strftime(clock, sizeof clock, "%H:%M:%S", &tm);
	snprintf(head, sizeof head, "class %s  %zu students  %d running  %d submitted  %s", name,
		 t->n, running, submitted, clock);
	screen_put(0, 0, COLS, head, EL_TITLE);
	for (int c = 0; c < C_N; c++) {
		int w = cols[c].width ? cols[c].width : COLS - x;
		char title[32];

		if (w <= 0)
			break;
		snprintf(title, sizeof title, "%s%s", cols[c].title,
			 c == sort_col ? (sort_down ? "v" : "^") : "");
		put_cell(1, x, w, title, cols[c].right, c == sort_col ? EL_SELECT : EL_HEADING);
		if (x + w < COLS)
			screen_put(1, x + w, 1, "", EL_HEADING);
		x += w + 1;
	}
	if (*top > (int)t->n - body)
		*top = (int)t->n - body;
	if (*top < 0)
		*top = 0;
	for (int i = 0; i < body && *top + i < (int)t->n; i++) {
		const live_row *r = &t->rows[*top + i];
		enum screen_el el = r->state == LIVE_RUNNING ? EL_NORMAL : EL_DIM;

		x = 0;
		for (int c = 0; c < C_N; c++) {
			int w = cols[c].width ? cols[c].width : COLS - x;

			if (w <= 0)
				break;
			cell(r, c, now, buf, sizeof buf);
			put_cell(2 + i, x, w, buf, cols[c].right, el);
			x += w + 1;
		}
	}
	snprintf(buf, sizeof buf,
		 "\1q\1 quit  \1<\1 \1>\1 sort by %s  \1i\1 invert  \1arrows PgUp PgDn\1 scroll  %zu-%zu "
		 "of %zu%s",
		 cols[sort_col].title, t->n ? (size_t)*top + 1 : 0,
		 (size_t)*top + ((size_t)body < t->n - (size_t)*top ? (size_t)body : t->n - (size_t)*top),
		 t->n, t->skipped ? "  (some files skipped)" : "");
	screen_put_marked(LINES - 1, 0, COLS, buf, EL_NORMAL, EL_KEY);
	screen_flush();
}

int class_watch(const char *class_dir, const char *class_name, char **cause)
{
	live_table t = { 0 };
	int top = 0, rc = 0;
	struct timespec next = { 0 };

	if (live_read(class_dir, time(NULL), &t, cause))
		return -1;
	if (screen_init(cause)) {
		live_table_free(&t);
		return -1;
	}
	for (;;) {
		struct timespec now_ts;
		int ms, ch, redraw = 0;

		clock_gettime(CLOCK_MONOTONIC, &now_ts);
		if (now_ts.tv_sec > next.tv_sec ||
		    (now_ts.tv_sec == next.tv_sec && now_ts.tv_nsec >= next.tv_nsec)) {
			live_table fresh;
			char *err = NULL;

			/* A live area that cannot be read this once keeps the
			 * last table: the next second may read it. */
			if (live_read(class_dir, time(NULL), &fresh, &err) == 0) {
				live_table_free(&t);
				t = fresh;
			}
			free(err);
			next = now_ts;
			next.tv_sec += CLASS_WATCH_PERIOD_MS / 1000;
			redraw = 1;
		}
		if (redraw) {
			qsort(t.rows, t.n, sizeof *t.rows, cmp_rows);
			draw(class_name, &t, time(NULL), &top);
		}
		clock_gettime(CLOCK_MONOTONIC, &now_ts);
		ms = (int)((next.tv_sec - now_ts.tv_sec) * 1000 +
			   (next.tv_nsec - now_ts.tv_nsec) / 1000000) + 1;
		ch = screen_getch(ms < 1 ? 1 : ms);
		if (screen_signal) {
			rc = 128 + (int)screen_signal;
			break;
		}
		if (ch == 'q' || ch == 'Q')
			break;
		switch (ch) {
		case '<': sort_col = (sort_col + C_N - 1) % C_N; break;
		case '>': case KEY_F(6): sort_col = (sort_col + 1) % C_N; break;
		case 'i': case 'I': sort_down = !sort_down; break;
		case KEY_UP: top--; break;
		case KEY_DOWN: top++; break;
		case KEY_PPAGE: top -= LINES - 3; break;
		case KEY_NPAGE: top += LINES - 3; break;
		case KEY_HOME: top = 0; break;
		case KEY_END: top = (int)t.n; break;
		case KEY_RESIZE: break;
		default: continue;
		}
		qsort(t.rows, t.n, sizeof *t.rows, cmp_rows);
		draw(class_name, &t, time(NULL), &top);
	}
	screen_end();
	live_table_free(&t);
	return rc;
}
