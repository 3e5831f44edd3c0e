/*
 * cli/files.c - the commands that work on a saved session file without
 * opening a bench screen: analyze, export and script.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../engine/bench.h"
#include "../engine/text.h"
#include "../saves/class.h"
#include "../saves/export.h"
#include "../saves/session_file.h"
#include "cli.h"
#include "../tui/output.h"

/* The session in the file typed (~ expanded), or NULL after saying why. */
static eng_session *load(const char *typed)
{
	char *path = cli_path(typed);
	eng_session *s = cli_load(path);

	free(path);
	return s;
}

static const char analyze_usage[] = "usage: benchtop analyze FILE [--json]\n";
static const char export_usage[] = "usage: benchtop export FILE [-d DIR]\n";
static const char script_usage[] = "usage: benchtop script FILE\n";

/* The class's analysis setting holds for a file too: a session of a class
 * that keeps the analysis from its students until they submit is refused
 * to anyone but the class's owner (its instructor). A shell account can
 * get round it by leaving the class, as benchtop-class(7) says; this keeps
 * the honest student on the sheet's path. */
static int analysis_kept(const eng_session *s, const char *path)
{
	char *cause = NULL;
	class_conf *c;
	struct stat st;
	int kept;

	if (!s->rig.class_name || !(c = class_find(class_given, &cause))) {
		free(cause);
		return 0;
	}
	kept = c->hide_analysis && strcmp(c->name, s->rig.class_name) == 0 &&
	       stat(c->dir, &st) == 0 && st.st_uid != getuid();
	if (kept)
		out_error("benchtop: %s: the class %s keeps the analysis until you have submitted: "
			  "open the session on its bench, answer and submit, and the analysis "
			  "opens there\n",
			  path, c->name);
	class_free(c);
	return kept;
}

int cli_analyze(int argc, char **argv)
{
	const char *path = NULL;
	int json = 0, rc;
	eng_session *s;
	strbuf out;
	char *cause = NULL;

	for (int i = 0; i < argc; i++) {
		if (strcmp(argv[i], "--json") == 0)
			json = 1;
		else if (argv[i][0] == '-' && argv[i][1])
			return cli_usage_error(analyze_usage, "analyze: unknown option %s", argv[i]);
		else if (path)
			return cli_usage_error(analyze_usage,
					       "analyze takes one FILE, got '%s' and '%s'", path,
					       argv[i]);
		else
			path = argv[i];
	}
	if (!path)
		return cli_usage_error(analyze_usage, "analyze needs a session FILE");
	if (!(s = load(path)))
		return 1;
	if (analysis_kept(s, path)) {
		session_free(s);
		return 1;
	}
	sb_init(&out);
	rc = bench_analyze(s, json, &out, &cause);
	if (rc) {
		out_error("benchtop: %s: %s\n", path, cause);
		free(cause);
	} else if (json) {
		/* Already safe: the JSON writer escapes every string. */
		fputs(out.s, stdout);
		putchar('\n');
	} else {
		out_print(stdout, out.s, out.len);
	}
	sb_free(&out);
	session_free(s);
	return rc ? 1 : 0;
}

int cli_export(int argc, char **argv)
{
	const char *path = NULL, *dir = ".";
	eng_session *s;
	strbuf out;
	char *cause = NULL, *dirpath;
	int rc;

	for (int i = 0; i < argc; i++) {
		if (strcmp(argv[i], "-d") == 0) {
			if (i + 1 >= argc)
				return cli_usage_error(export_usage,
						       "export: -d needs the DIR to write to");
			dir = argv[++i];
		} else if (argv[i][0] == '-' && argv[i][1]) {
			return cli_usage_error(export_usage, "export: unknown option %s", argv[i]);
		} else if (path) {
			return cli_usage_error(export_usage,
					       "export takes one FILE, got '%s' and '%s'", path,
					       argv[i]);
		} else {
			path = argv[i];
		}
	}
	if (!path)
		return cli_usage_error(export_usage, "export needs a session FILE");
	if (!(s = load(path)))
		return 1;
	sb_init(&out);
	dirpath = cli_path(dir);
	rc = export_csv(s, dirpath, &out, &cause);
	free(dirpath);
	out_print(stdout, out.s, out.len);
	if (rc) {
		out_error("benchtop: %s\n", cause);
		free(cause);
	}
	sb_free(&out);
	session_free(s);
	return rc ? 1 : 0;
}

/* The session's log as a script `benchtop run LAB -f` reproduces it from:
 * the seed, the parameters it started from, and each command at its time.
 * The script is data for run, so the commands go out as they were logged,
 * except to a terminal, where they are made visible like all other text. */
int cli_script(int argc, char **argv)
{
	eng_session *s;
	const lab_ops *lab;
	strbuf out;
	char *name;

	if (argc == 0)
		return cli_usage_error(script_usage, "script needs a session FILE");
	if (argc > 1)
		return cli_usage_error(script_usage, "script takes one FILE, got '%s' and '%s'",
				       argv[0], argv[1]);
	if (!(s = load(argv[0])))
		return 1;
	lab = s->lab;
	sb_init(&out);
	/* The file name is shown in a comment: a newline in it would end
	 * the comment and start a command. */
	name = text_visible(argv[0], 0);
	sb_printf(&out, "# the command log of %s; replay with: benchtop run %s -f SCRIPT\n", name,
		  lab->id);
	free(name);
	sb_printf(&out, "seed %lu\n", s->seed);
	for (size_t i = 0; i < lab->nparams; i++)
		if (s->initial[i] != lab->params[i].def) {
			sb_printf(&out, "set %s ", lab->params[i].name);
			lab_param_format(&lab->params[i], s->initial[i], &out);
			sb_addc(&out, '\n');
		}
	for (size_t i = 0; i < s->nlog; i++)
		sb_printf(&out, "at %.3f; %s\n", (double)s->log[i].tick / LAB_TICKS_PER_S,
			  s->log[i].cmd);
	sb_printf(&out, "at %.3f\n", (double)s->tick / LAB_TICKS_PER_S);
	if (isatty(STDOUT_FILENO))
		out_print(stdout, out.s, out.len);
	else
		fwrite(out.s, 1, out.len, stdout);
	sb_free(&out);
	session_free(s);
	return 0;
}
