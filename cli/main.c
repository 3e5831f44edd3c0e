/*
 * cli/main.c - benchtop's entry point: which front end to start.
 */
#include <gsl/gsl_errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../engine/bench.h"
#include "../labs/lab.h"
#include "../saves/class.h"
#include "../saves/session_file.h"
#include "../tui/tui.h"
#include "cli.h"
#include "../tui/output.h"

#ifndef BENCHTOP_VERSION
#define BENCHTOP_VERSION "0"
#endif

static const char usage_text[] =
	"usage: benchtop [--class DIR] [--fps N] [--seed N] [--recover|--new] [LAB]\n"
	"       benchtop --kiosk [--class DIR] [--fps N] [LAB]\n"
	"       benchtop open FILE\n"
	"       benchtop shell [--recover|--new] [--seed N] [LAB|FILE]\n"
	"       benchtop run LAB [-e COMMANDS]... [-f SCRIPT]... [-o FILE] [--seed N]\n"
	"       benchtop analyze FILE [--json]\n"
	"       benchtop export FILE [-d DIR]\n"
	"       benchtop script FILE\n"
	"       benchtop commands [LAB]\n"
	"       benchtop [--class DIR] submit FILE\n"
	"       benchtop class init|status|watch DIR ...\n"
	"       benchtop grade DIR [--csv FILE] [--json]\n"
	"       benchtop list | --help | --version\n";

static void help(void)
{
	fputs(usage_text, stdout);
	fputs("\nA virtual laboratory for mechanics of machines and vibration.\n"
	      "With no LAB, a chooser lists the benches. On a bench, ':' opens the command\n"
	      "line, '?' the lab sheet, 'q' quits (the session is autosaved).\n"
	      "\n"
	      "  LAB              open that bench on the screen (benchtop list shows them)\n"
	      "  open FILE        resume a saved session on the screen\n"
	      "  shell [LAB|FILE] the command language line by line, no screen; a FILE\n"
	      "                   (or, with --recover, LAB's autosave) is taken up\n"
	      "  run LAB ...      run commands on a virtual clock as fast as possible\n"
	      "  analyze FILE     print the analysis of a saved session\n"
	      "  export FILE      write its readings and traces as CSV\n"
	      "  script FILE      print its command log as a script for run\n"
	      "  commands [LAB]   the command language's commands (and LAB's actions)\n"
	      "  submit FILE      put a session into the class's drop box\n"
	      "  class ...        make a class, see who is where (benchtop-class(7))\n"
	      "  grade DIR        check and mark every submission of the class at DIR\n"
	      "  --class DIR      work in the class at DIR (or BENCHTOP_CLASS=DIR)\n"
	      "  --kiosk          a shared lab account: a name first, then the benches\n"
	      "                   only (no paths, no line mode; benchtop-class(7))\n"
	      "  --fps N          screen frames a second (1 to 60, default 20)\n"
	      "  --seed N         seed the bench's random imperfections\n"
	      "  --recover/--new  take or set aside an autosaved session without asking\n"
	      "\nSee benchtop(1), benchtop-session(5) and benchtop-class(7).\n",
	      stdout);
}

/* No usable terminal: say why and carry on in line mode, with what the
 * screen was asked for - the session file, --recover, --new, --seed. */
static int screen_or_shell(const lab_ops *lab, const eng_session *resume, const char *path,
			   const tui_options *opt)
{
	const char *why = NULL;
	shell_start st = { .lab = lab,
			   .resume = resume,
			   .resume_path = path,
			   .recover = opt->recover,
			   .seed = opt->seed,
			   .seed_set = opt->seed_set };

	if (tui_usable(&why))
		return tui_main(lab, resume, path, opt);
	out_error("benchtop: %s; starting line mode (benchtop shell)\n", why);
	return cli_shell_start(&st);
}

/* The class given with --class DIR, wherever it stands among the
 * arguments: taken out of argv, so that each front end sees its own. */
static const char *class_arg;
const char *class_given;

static int take_class_arg(int *argc, char **argv)
{
	for (int i = 1; i < *argc; i++) {
		if (strcmp(argv[i], "--class") != 0)
			continue;
		if (i + 1 >= *argc)
			return cli_usage_error(usage_text, "--class needs the class's DIR");
		if (class_arg)
			return cli_usage_error(usage_text, "one --class at a time");
		class_arg = argv[i + 1];
		memmove(argv + i, argv + i + 2, (size_t)(*argc - i - 2 + 1) * sizeof *argv);
		*argc -= 2;
		i--;
	}
	return 0;
}

static int dispatch(int argc, char **argv)
{
	tui_options opt = { .fps = 20 };
	const char *word = NULL;
	int i = 1, class_rc = take_class_arg(&argc, argv);

	if (class_rc)
		return class_rc;
	class_given = class_arg;

	/* GSL's default handler aborts; every caller checks the status. */
	gsl_set_error_handler_off();
	if (cli_kiosk_wanted(&argc, argv, class_arg))
		return cli_kiosk(argc, argv, class_arg);
	if (argc > 1) {
		const char *cmd = argv[1];

		if (!strcmp(cmd, "--help") || !strcmp(cmd, "-h") || !strcmp(cmd, "help")) {
			help();
			return 0;
		}
		if (!strcmp(cmd, "--version") || !strcmp(cmd, "-V")) {
			printf("benchtop %s\n", BENCHTOP_VERSION);
			return 0;
		}
		if (!strcmp(cmd, "list")) {
			if (argc != 2)
				return cli_usage_error(usage_text, "list takes nothing more, got '%s'",
						       argv[2]);
			for (size_t k = 0; k < lab_count; k++)
				printf("%s\t%s%s\n", lab_all[k]->id, lab_all[k]->title,
				       lab_all[k]->ready ? "" : " (coming)");
			return 0;
		}
		if (!strcmp(cmd, "commands")) {
			const lab_ops *lab = argc == 3 ? lab_find(argv[2]) : NULL;
			strbuf out;

			if (argc > 3)
				return cli_usage_error(usage_text,
						       "commands takes at most one bench, got '%s' "
						       "and '%s'",
						       argv[2], argv[3]);
			if (argc == 3 && !lab)
				return cli_usage_error(usage_text,
						       "no bench called '%s' (benchtop list shows "
						       "them)",
						       argv[2]);
			sb_init(&out);
			bench_list_commands(lab, &out);
			out_puts(out.s);
			sb_free(&out);
			return 0;
		}
		if (!strcmp(cmd, "class"))
			return cli_class(argc - 2, argv + 2);
		if (!strcmp(cmd, "grade"))
			return cli_grade(argc - 2, argv + 2);
		if (!strcmp(cmd, "submit"))
			return cli_submit(argc - 2, argv + 2, class_arg);
		/* Every front end that makes a bench makes it on the student's
		 * rig, in a class. */
		if ((!strcmp(cmd, "run") || !strcmp(cmd, "shell") || !strcmp(cmd, "open")) &&
		    cli_join(class_arg))
			return 1;
		if (!strcmp(cmd, "run"))
			return cli_run(argc - 2, argv + 2);
		if (!strcmp(cmd, "analyze") || !strcmp(cmd, "analyse"))
			return cli_analyze(argc - 2, argv + 2);
		if (!strcmp(cmd, "export"))
			return cli_export(argc - 2, argv + 2);
		if (!strcmp(cmd, "script"))
			return cli_script(argc - 2, argv + 2);
		if (!strcmp(cmd, "shell"))
			return cli_shell(argc - 2, argv + 2);
		if (!strcmp(cmd, "open")) {
			char *path;
			eng_session *s;
			int rc;

			if (argc < 3)
				return cli_usage_error(usage_text, "open needs a session FILE");
			if (argc > 3)
				return cli_usage_error(usage_text,
						       "open takes one FILE, got '%s' and '%s'",
						       argv[2], argv[3]);
			path = cli_path(argv[2]);
			s = cli_load(path);
			if (!s) {
				free(path);
				return 1;
			}
			/* The screen rebuilds every reading by replaying the log. */
			session_drop_readings(s);
			rc = screen_or_shell(s->lab, s, path, &opt);
			session_free(s);
			free(path);
			return rc;
		}
	}
	/* benchtop [options] [LAB], the options before or after LAB. */
	if (cli_join(class_arg))
		return 1;
	for (; i < argc; i++) {
		long v;

		if (!strcmp(argv[i], "--fps")) {
			if (i + 1 >= argc)
				return cli_usage_error(usage_text, "--fps needs a number from 1 to 60");
			if (parse_long(argv[++i], &v) || v < 1 || v > 60)
				return cli_usage_error(usage_text,
						       "--fps needs a number from 1 to 60, got '%s'",
						       argv[i]);
			opt.fps = (int)v;
		} else if (!strcmp(argv[i], "--seed")) {
			int bad = cli_seed_arg(usage_text, "", argc, argv, &i, &opt.seed);

			if (bad)
				return bad;
			opt.seed_set = 1;
		} else if (!strcmp(argv[i], "--recover")) {
			opt.recover = 1;
		} else if (!strcmp(argv[i], "--new")) {
			opt.recover = -1;
		} else if (argv[i][0] == '-') {
			return cli_usage_error(usage_text, "unknown option %s", argv[i]);
		} else if (word) {
			return cli_usage_error(usage_text, "one bench at a time, got '%s' and '%s'",
					       word, argv[i]);
		} else {
			word = argv[i];
		}
	}
	if (word) {
		const lab_ops *lab = lab_find(word);

		if (!lab) {
			out_error("benchtop: no bench called '%s' (benchtop list shows them)\n", word);
			return EXIT_USAGE;
		}
		if (!lab->ready) {
			fprintf(stderr, "benchtop: the %s bench is coming, not built yet\n", lab->id);
			return 1;
		}
		return screen_or_shell(lab, NULL, NULL, &opt);
	}
	return screen_or_shell(NULL, NULL, NULL, &opt);
}

int main(int argc, char **argv)
{
	/* Every front end's output is checked at the very end, so that
	 * `benchtop analyze lab.bts >/dev/full` does not report success. */
	out_guard_fds();
	/* save ~/lab.bts: the paths typed in commands expand as those on
	 * the command line do. */
	bench_save_hook = cli_save;
	{
		int rc = dispatch(argc, argv);

		class_leave();
		return out_finish(rc);
	}
}
