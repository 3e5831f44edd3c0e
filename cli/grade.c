/*
 * cli/grade.c - benchtop grade DIR [--csv FILE] [--json]: the instructor
 * grades the class at DIR (saves/grade.h does the work).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../engine/bench.h"
#include "../engine/text.h"
#include "../saves/class.h"
#include "../saves/grade.h"
#include "../saves/session_file.h"
#include "../tui/output.h"
#include "cli.h"

static const char grade_usage[] = "usage: benchtop grade DIR [--csv FILE] [--json]\n";

/* Progress on a terminal only: a log or a pipe gets the result alone. */
static size_t prog_done, prog_total;

static void show_progress(size_t done, size_t total, const char *file)
{
	prog_done = done;
	prog_total = total;
	if (done == total) {
		fputs("\r\033[K", stderr);
		return;
	}
	/* the name is the drop box's, which a student chose: visible only */
	{
		char *vis = text_visible(file, 0);

		fprintf(stderr, "\r\033[Kgrading %zu of %zu: %.60s", done + 1, total, vis);
		free(vis);
	}
	fflush(stderr);
}

/* A replay of a long session (the forklift's, 10 s and more) says how far
 * it has got. */
static void show_replay(long tick, long total)
{
	fprintf(stderr, "\r\033[Kgrading %zu of %zu: replaying, %3.0f %%", prog_done + 1,
		prog_total, total > 0 ? 100.0 * (double)tick / (double)total : 100.0);
	fflush(stderr);
}

int cli_grade(int argc, char **argv)
{
	const char *dir = NULL, *csv = NULL;
	int json = 0, rc = 0, nfb;
	char *cause = NULL, *path;
	class_conf *c;
	gradebook *g;
	strbuf out;

	for (int i = 0; i < argc; i++) {
		if (!strcmp(argv[i], "--csv")) {
			if (i + 1 >= argc)
				return cli_usage_error(grade_usage, "grade: --csv needs a FILE");
			if (csv)
				return cli_usage_error(grade_usage, "grade: one --csv FILE");
			csv = argv[++i];
		} else if (!strcmp(argv[i], "--json")) {
			json = 1;
		} else if (argv[i][0] == '-') {
			return cli_usage_error(grade_usage, "grade: unknown option %s", argv[i]);
		} else if (dir) {
			return cli_usage_error(grade_usage, "grade: one DIR, got '%s' and '%s'", dir,
					       argv[i]);
		} else {
			dir = argv[i];
		}
	}
	if (!dir)
		return cli_usage_error(grade_usage, "grade needs the class's DIR");
	path = cli_path(dir);
	c = class_open(path, &cause);
	free(path);
	if (!c) {
		out_error("benchtop: grade: %s\n", cause);
		free(cause);
		return 1;
	}
	if (isatty(STDERR_FILENO))
		bench_replay_progress = show_replay;
	g = grade_class(c, isatty(STDERR_FILENO) ? show_progress : NULL, &cause);
	bench_replay_progress = NULL;
	if (!g) {
		out_error("benchtop: grade: %s\n", cause);
		free(cause);
		class_free(c);
		return 1;
	}
	sb_init(&out);
	if (csv) {
		char *to = cli_path(csv);

		grade_csv(g, &out);
		if (save_atomic(to, out.s, out.len, &cause)) {
			out_error("benchtop: grade: %s\n", cause);
			free(cause);
			cause = NULL;
			rc = 1;
		}
		free(to);
		sb_clear(&out);
	}
	nfb = grade_write_feedback(g, &cause);
	if (nfb < 0) {
		out_error("benchtop: grade: the feedback: %s\n", cause);
		free(cause);
		rc = 1;
	}
	if (json) {
		grade_json(g, &out);
		/* JSON escapes every control itself; printed as it is */
		fwrite(out.s, 1, out.len, stdout);
	} else {
		grade_text(g, &out);
		if (csv && rc == 0)
			sb_printf(&out, "\ngradebook: %s\n", csv);
		if (nfb >= 0)
			sb_printf(&out, "feedback: %d files in %s/%s (%s)\n", nfb, c->dir,
				  GRADE_FEEDBACK,
				  c->due && g->when > c->due
					  ? "past the due date: they give the true values"
					  : "before the due date: they give no true value");
		out_puts(out.s);
	}
	sb_free(&out);
	gradebook_free(g);
	class_free(c);
	return rc;
}
