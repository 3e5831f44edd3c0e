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
#include "../saves/session_file.h"
#include "../tui/tui.h"
#include "cli.h"
#include "../tui/output.h"

#ifndef BENCHTOP_VERSION
#define BENCHTOP_VERSION "0"
#endif

static const char usage_text[] =
	"usage: benchtop [--fps N] [--seed N] [--recover|--new] [LAB]\n"
	"       benchtop open FILE\n"
	"       benchtop shell [LAB] [--seed N]\n"
	"       benchtop run LAB [-e COMMANDS]... [-f SCRIPT]... [-o FILE] [--seed N]\n"
	"       benchtop analyze FILE [--json]\n"
	"       benchtop export FILE [-d DIR]\n"
	"       benchtop script FILE\n"
	"       benchtop commands [LAB]\n"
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
	      "  shell [LAB]      the command language line by line, no screen\n"
	      "  run LAB ...      run commands on a virtual clock as fast as possible\n"
	      "  analyze FILE     print the analysis of a saved session\n"
	      "  export FILE      write its readings and traces as CSV\n"
	      "  script FILE      print its command log as a script for run\n"
	      "  commands [LAB]   the command language's commands (and LAB's actions)\n"
	      "  --fps N          screen frames a second (1 to 60, default 20)\n"
	      "  --seed N         seed the bench's random imperfections\n"
	      "  --recover/--new  take or set aside an autosaved session without asking\n"
	      "\nSee benchtop(1) and benchtop-session(5).\n",
	      stdout);
}

static int usage(void)
{
	fputs(usage_text, stderr);
	return EXIT_USAGE;
}

/* No usable terminal: say why and carry on in line mode. */
static int screen_or_shell(const lab_ops *lab, const eng_session *resume, const char *path,
			   const tui_options *opt)
{
	const char *why = NULL;

	if (tui_usable(&why))
		return tui_main(lab, resume, path, opt);
	out_error("benchtop: %s; starting line mode (benchtop shell)\n", why);
	if (resume) {
		fputs("benchtop: a saved session opens only on the screen; use benchtop analyze\n",
		      stderr);
		return 1;
	}
	return cli_shell(lab, 0, NULL);
}

static int dispatch(int argc, char **argv)
{
	tui_options opt = { .fps = 20 };
	int i = 1;

	/* GSL's default handler aborts; every caller checks the status. */
	gsl_set_error_handler_off();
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
				return usage();
			for (size_t k = 0; k < lab_count; k++)
				printf("%s\t%s%s\n", lab_all[k]->id, lab_all[k]->title,
				       lab_all[k]->ready ? "" : " (coming)");
			return 0;
		}
		if (!strcmp(cmd, "commands")) {
			const lab_ops *lab = argc == 3 ? lab_find(argv[2]) : NULL;
			strbuf out;

			if (argc > 3 || (argc == 3 && !lab)) {
				if (argc == 3)
					out_error("benchtop: no bench called '%s'\n", argv[2]);
				return usage();
			}
			sb_init(&out);
			bench_list_commands(lab, &out);
			out_puts(out.s);
			sb_free(&out);
			return 0;
		}
		if (!strcmp(cmd, "run"))
			return cli_run(argc - 2, argv + 2);
		if (!strcmp(cmd, "analyze") || !strcmp(cmd, "analyse"))
			return cli_analyze(argc - 2, argv + 2);
		if (!strcmp(cmd, "export"))
			return cli_export(argc - 2, argv + 2);
		if (!strcmp(cmd, "script"))
			return cli_script(argc - 2, argv + 2);
		if (!strcmp(cmd, "shell")) {
			const lab_ops *lab = NULL;
			int k = 2;

			if (argc > 2 && argv[2][0] != '-') {
				lab = lab_find(argv[2]);
				if (!lab || !lab->ready) {
					if (lab)
						out_error("benchtop: the %s bench is coming, not "
							  "built yet\n",
							  lab->id);
					else
						out_error("benchtop: no bench called '%s'\n", argv[2]);
					return lab ? 1 : EXIT_USAGE;
				}
				k = 3;
			}
			return cli_shell(lab, argc - k, argv + k);
		}
		if (!strcmp(cmd, "open")) {
			char *cause = NULL;
			eng_session *s;
			int rc;

			if (argc != 3)
				return usage();
			s = session_load(argv[2], &cause);
			if (!s) {
				out_error("benchtop: %s\n", cause);
				free(cause);
				return 1;
			}
			/* The screen rebuilds every reading by replaying the log. */
			session_drop_readings(s);
			rc = screen_or_shell(s->lab, s, argv[2], &opt);
			session_free(s);
			return rc;
		}
	}
	/* benchtop [options] [LAB] */
	for (; i < argc; i++) {
		long v;

		if (!strcmp(argv[i], "--fps") && i + 1 < argc) {
			if (parse_long(argv[++i], &v) || v < 1 || v > 60) {
				fputs("benchtop: --fps takes 1 to 60\n", stderr);
				return EXIT_USAGE;
			}
			opt.fps = (int)v;
		} else if (!strcmp(argv[i], "--seed") && i + 1 < argc) {
			if (parse_seed(argv[++i], &opt.seed)) {
				fprintf(stderr, "benchtop: --seed takes a whole number from 0 to %ld\n",
					ENG_SEED_MAX);
				return EXIT_USAGE;
			}
			opt.seed_set = 1;
		} else if (!strcmp(argv[i], "--recover")) {
			opt.recover = 1;
		} else if (!strcmp(argv[i], "--new")) {
			opt.recover = -1;
		} else if (argv[i][0] == '-') {
			out_error("benchtop: unknown option '%s'\n", argv[i]);
			return usage();
		} else {
			break;
		}
	}
	if (i < argc - 1)
		return usage();
	if (i == argc - 1) {
		const lab_ops *lab = lab_find(argv[i]);

		if (!lab) {
			out_error("benchtop: no bench called '%s' (benchtop list shows them)\n", argv[i]);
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
	bench_save_hook = session_save;
	return out_finish(dispatch(argc, argv));
}
