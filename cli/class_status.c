/*
 * cli/class_status.c - the instructor's live view: benchtop class status
 * DIR [--json] prints who is where once; benchtop class watch DIR keeps it
 * on the screen (tui/class_watch.c). Both read the class's live area
 * through saves/live.c.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../engine/text.h"
#include "../labs/report.h"
#include "../saves/class.h"
#include "../saves/live.h"
#include "../tui/class_watch.h"
#include "../tui/output.h"
#include "cli.h"

static const char status_usage[] = "usage: benchtop class status DIR [--json]\n"
				   "       benchtop class watch DIR\n";

/* "HH:MM:SS" today, "YYYY-MM-DD" before, "-" never. */
static void when(long long t, time_t now, char *buf, size_t n)
{
	struct tm tm, today;
	time_t tt = (time_t)t;

	if (t <= 0) {
		snprintf(buf, n, "-");
		return;
	}
	localtime_r(&tt, &tm);
	localtime_r(&now, &today);
	strftime(buf, n,
		 tm.tm_year == today.tm_year && tm.tm_yday == today.tm_yday ? "%H:%M:%S"
									    : "%Y-%m-%d",
		 &tm);
}

static void status_json(const class_conf *c, const live_table *t, time_t now, strbuf *o)
{
	json_writer w;

	jw_init(&w, o);
	jw_obj(&w);
	jw_kstr(&w, "class", c->name);
	jw_kint(&w, "time", (long)now);
	jw_kint(&w, "skipped", (long)t->skipped);
	jw_key(&w, "students");
	jw_arr(&w);
	for (size_t i = 0; i < t->n; i++) {
		const live_row *r = &t->rows[i];

		jw_obj(&w);
		jw_kstr(&w, "login", r->login);
		jw_kstr(&w, "state", live_state_name(r->state));
		if (r->state != LIVE_NOT_STARTED) {
			jw_kstr(&w, "bench", r->bench);
			jw_kstr(&w, "host", r->host);
			jw_kint(&w, "pid", r->pid);
			jw_kint(&w, "sessions", r->sessions);
			jw_kint(&w, "readings", r->readings);
			jw_kint(&w, "answers", r->answers);
			jw_kbool(&w, "submitted", r->submitted);
			jw_kint(&w, "started", (long)r->started);
			jw_kint(&w, "active", (long)r->active);
			jw_kint(&w, "seen", (long)r->seen);
			if (r->owner[0])
				jw_kstr(&w, "owner", r->owner);
		}
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_obj_end(&w);
	sb_addc(o, '\n');
}

static void status_text(const class_conf *c, const live_table *t, time_t now, strbuf *o)
{
	int w = 5, running = 0, submitted = 0, forged = 0;
	char clock[16];

	for (size_t i = 0; i < t->n; i++) {
		int n = (int)strlen(t->rows[i].login) + (t->rows[i].owner[0] != 0);

		w = n > w ? n : w;
		running += t->rows[i].state == LIVE_RUNNING;
		submitted += t->rows[i].submitted;
		forged += t->rows[i].owner[0] != 0;
	}
	when((long long)now, now, clock, sizeof clock);
	sb_printf(o, "class %s at %s: %zu students, %d running, %d submitted\n", c->name, clock,
		  t->n, running, submitted);
	sb_printf(o, "%-*s %-8s %-11s %8s %7s %9s %-10s %s\n", w, "LOGIN", "BENCH", "STATE",
		  "READINGS", "ANSWERS", "SUBMITTED", "ACTIVE", "HOST");
	for (size_t i = 0; i < t->n; i++) {
		const live_row *r = &t->rows[i];
		char act[16], login[40], state[24];

		snprintf(login, sizeof login, "%s%s", r->login, r->owner[0] ? "*" : "");
		if (r->state == LIVE_NOT_STARTED) {
			sb_printf(o, "%-*s %-8s %-11s %8s %7s %9s %-10s %s\n", w, login, "-",
				  "not started", "-", "-", "-", "-", "-");
			continue;
		}
		when(r->active, now, act, sizeof act);
		if (r->sessions > 1)
			snprintf(state, sizeof state, "running x%d", r->sessions);
		else
			snprintf(state, sizeof state, "%s", live_state_name(r->state));
		sb_printf(o, "%-*s %-8s %-11s %8ld %7ld %9s %-10s %.24s\n", w, login, r->bench,
			  state, r->readings, r->answers, r->submitted ? "yes" : "no", act,
			  r->host);
	}
	if (forged) {
		sb_add(o, "* written by another account than the login it names:");
		for (size_t i = 0; i < t->n; i++)
			if (t->rows[i].owner[0])
				sb_printf(o, " %s by %s", t->rows[i].login, t->rows[i].owner);
		sb_add(o, "\n");
	}
	if (t->skipped)
		sb_printf(o, "%zu file%s in the live area skipped: not a benchtop status\n",
			  t->skipped, t->skipped == 1 ? "" : "s");
}

int cli_class_status(int argc, char **argv, int watch)
{
	const char *dir = NULL;
	int json = 0, rc;
	char *cause = NULL, *path;
	class_conf *c;

	for (int i = 0; i < argc; i++) {
		if (!watch && !strcmp(argv[i], "--json"))
			json = 1;
		else if (argv[i][0] == '-')
			return cli_usage_error(status_usage, "class %s: unknown option %s",
					       watch ? "watch" : "status", argv[i]);
		else if (dir)
			return cli_usage_error(status_usage, "class %s: one DIR, got '%s' and '%s'",
					       watch ? "watch" : "status", dir, argv[i]);
		else
			dir = argv[i];
	}
	if (!dir)
		return cli_usage_error(status_usage, "class %s needs the class's DIR",
				       watch ? "watch" : "status");
	path = cli_path(dir);
	c = class_open(path, &cause);
	free(path);
	if (!c) {
		out_error("benchtop: class %s: %s\n", watch ? "watch" : "status", cause);
		free(cause);
		return 1;
	}
	if (watch) {
		rc = class_watch(c->dir, c->name, &cause);
	} else {
		live_table t;
		time_t now = time(NULL);

		rc = live_read(c->dir, now, &t, &cause);
		if (!rc) {
			strbuf o;

			sb_init(&o);
			(json ? status_json : status_text)(c, &t, now, &o);
			out_puts(o.s);
			sb_free(&o);
			live_table_free(&t);
		}
	}
	if (rc && cause) {
		out_error("benchtop: class %s: %s\n", watch ? "watch" : "status", cause);
		free(cause);
	}
	class_free(c);
	return rc >= 128 ? rc : rc ? 1 : 0;
}
