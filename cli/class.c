/*
 * cli/class.c - the instructor's and the student's class commands that
 * need no screen: benchtop class init, benchtop submit FILE, and joining
 * a class for the front ends that make benches (--class DIR).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../saves/class.h"
#include "../saves/live.h"
#include "../saves/session_file.h"
#include "../tui/output.h"
#include "cli.h"

static const char class_usage[] =
	"usage: benchtop class init DIR [--roster FILE] [--name NAME] [--due DATE]\n"
	"                          [--group GROUP] [--benches \"LAB ...\"] [--hide-analysis]\n"
	"                          [--kiosk]\n"
	"       benchtop class status DIR [--json]\n"
	"       benchtop class watch DIR\n";

static int class_init_cmd(int argc, char **argv)
{
	class_init_opts o = { 0 };
	strbuf out;
	char *cause = NULL;

	for (int i = 0; i < argc; i++) {
		const char **to = NULL;

		if (!strcmp(argv[i], "--roster"))
			to = &o.roster;
		else if (!strcmp(argv[i], "--name"))
			to = &o.name;
		else if (!strcmp(argv[i], "--due"))
			to = &o.due;
		else if (!strcmp(argv[i], "--group"))
			to = &o.group;
		else if (!strcmp(argv[i], "--benches"))
			to = &o.benches;
		if (to) {
			if (i + 1 >= argc)
				return cli_usage_error(class_usage, "class init: %s needs a value",
						       argv[i]);
			*to = argv[++i];
		} else if (!strcmp(argv[i], "--hide-analysis")) {
			o.hide_analysis = 1;
		} else if (!strcmp(argv[i], "--kiosk")) {
			o.kiosk = 1;
		} else if (argv[i][0] == '-') {
			return cli_usage_error(class_usage, "class init: unknown option %s", argv[i]);
		} else if (o.dir) {
			return cli_usage_error(class_usage, "class init: one DIR, got '%s' and '%s'",
					       o.dir, argv[i]);
		} else {
			o.dir = argv[i];
		}
	}
	if (!o.dir)
		return cli_usage_error(class_usage, "class init needs the class's DIR");
	if (o.benches) {
		char **w;
		int n = cmd_words(o.benches, &w), bad = n <= 0;

		for (int i = 0; i < n && !bad; i++)
			if (!lab_find(w[i]) || !lab_find(w[i])->ready) {
				out_error("benchtop: class init: no bench '%s' is built (benchtop list)\n",
					  w[i]);
				bad = 2;
			}
		if (n > 0)
			cmd_free_words(n, w);
		if (bad == 1)
			return cli_usage_error(class_usage, "class init: --benches needs bench names");
		if (bad)
			return EXIT_USAGE;
	}
	{
		char *dir = cli_path(o.dir), *roster = o.roster ? cli_path(o.roster) : NULL;
		int rc;

		o.dir = dir;
		o.roster = roster;
		sb_init(&out);
		rc = class_init(&o, &out, &cause);
		if (rc) {
			out_error("benchtop: class init: %s\n", cause);
			free(cause);
		} else {
			out_puts(out.s);
		}
		sb_free(&out);
		free(dir);
		free(roster);
		return rc ? 1 : 0;
	}
}

int cli_class(int argc, char **argv)
{
	if (argc < 1)
		return cli_usage_error(class_usage, "class needs init, status or watch");
	if (!strcmp(argv[0], "init"))
		return class_init_cmd(argc - 1, argv + 1);
	if (!strcmp(argv[0], "status") || !strcmp(argv[0], "watch"))
		return cli_class_status(argc - 1, argv + 1, !strcmp(argv[0], "watch"));
	return cli_usage_error(class_usage, "class: no command '%s' (init, status, watch)",
			       argv[0]);
}

int cli_join(const char *given)
{
	char *cause = NULL, *login;
	class_conf *c = class_find(given, &cause);

	if (!c) {
		if (!cause)
			return 0;
		out_error("benchtop: %s\n", cause);
		free(cause);
		return 1;
	}
	login = class_login(&cause);
	if (!login) {
		out_error("benchtop: cannot join the class %s: %s\n", c->name, cause);
		free(cause);
		class_free(c);
		return 1;
	}
	class_join(c, login);
	live_start();
	return 0;
}

int cli_submit(int argc, char **argv, const char *given)
{
	static const char usage[] = "usage: benchtop [--class DIR] submit FILE\n";
	eng_session *s;
	char *path, *cause = NULL;
	strbuf out;
	int rc;

	if (argc != 1)
		return cli_usage_error(usage, "submit takes one session FILE");
	if (cli_join(given))
		return 1;
	if (!class_joined) {
		out_error("benchtop: submit: no class: give --class DIR, or set BENCHTOP_CLASS\n");
		return 1;
	}
	path = cli_path(argv[0]);
	s = cli_load(path);
	free(path);
	if (!s)
		return 1;
	sb_init(&out);
	rc = class_submit(class_joined->cls, s, &out, &cause);
	if (rc) {
		out_error("benchtop: submit: %s\n", cause);
		free(cause);
	} else {
		out_puts(out.s);
	}
	sb_free(&out);
	session_free(s);
	return rc ? 1 : 0;
}
