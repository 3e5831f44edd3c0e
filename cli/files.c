/*
 * cli/files.c - the commands that work on a saved session file without
 * opening a bench screen: analyze, export and script.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/bench.h"
#include "../saves/export.h"
#include "../saves/session_file.h"
#include "cli.h"

static eng_session *load(const char *path)
{
	char *cause = NULL;
	eng_session *s = session_load(path, &cause);

	if (!s) {
		fprintf(stderr, "benchtop: %s\n", cause);
		free(cause);
	}
	return s;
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
		else if (!path && argv[i][0] != '-')
			path = argv[i];
		else
			path = NULL, i = argc;
	}
	if (!path) {
		fputs("usage: benchtop analyze FILE [--json]\n", stderr);
		return EXIT_USAGE;
	}
	if (!(s = load(path)))
		return 1;
	sb_init(&out);
	rc = s->lab->analyze(s, json, &out, &cause);
	if (rc) {
		fprintf(stderr, "benchtop: %s: %s\n", path, cause);
		free(cause);
	} else {
		fputs(out.s, stdout);
		if (json)
			putchar('\n');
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
	char *cause = NULL;
	int rc;

	for (int i = 0; i < argc; i++) {
		if (strcmp(argv[i], "-d") == 0 && i + 1 < argc)
			dir = argv[++i];
		else if (!path && argv[i][0] != '-')
			path = argv[i];
		else {
			path = NULL;
			break;
		}
	}
	if (!path) {
		fputs("usage: benchtop export FILE [-d DIR]\n", stderr);
		return EXIT_USAGE;
	}
	if (!(s = load(path)))
		return 1;
	sb_init(&out);
	rc = export_csv(s, dir, &out, &cause);
	fputs(out.s, stdout);
	if (rc) {
		fprintf(stderr, "benchtop: %s\n", cause);
		free(cause);
	}
	sb_free(&out);
	session_free(s);
	return rc ? 1 : 0;
}

/* The session's log as a script `benchtop run LAB -f` reproduces it from:
 * the seed, the parameters it started from, and each command at its time. */
int cli_script(int argc, char **argv)
{
	eng_session *s;
	const lab_ops *lab;

	if (argc != 1) {
		fputs("usage: benchtop script FILE\n", stderr);
		return EXIT_USAGE;
	}
	if (!(s = load(argv[0])))
		return 1;
	lab = s->lab;
	printf("# the command log of %s; replay with: benchtop run %s -f SCRIPT\n", argv[0],
	       lab->id);
	printf("seed %lu\n", s->seed);
	for (size_t i = 0; i < lab->nparams; i++)
		if (s->initial[i] != lab->params[i].def) {
			strbuf v;

			sb_init(&v);
			lab_param_format(&lab->params[i], s->initial[i], &v);
			printf("set %s %s\n", lab->params[i].name, v.s);
			sb_free(&v);
		}
	for (size_t i = 0; i < s->nlog; i++)
		printf("at %.3f; %s\n", (double)s->log[i].tick / LAB_TICKS_PER_S, s->log[i].cmd);
	printf("at %.3f\n", (double)s->tick / LAB_TICKS_PER_S);
	session_free(s);
	return 0;
}
