/*
 * cli/kiosk.c - benchtop --kiosk (tui/kiosk.h): what it takes on the
 * command line, and the ways out of it closed before the screen starts.
 *
 * The kiosk is the screen and nothing else. A subcommand (shell, run,
 * open, analyze, export, script, submit FILE...) is refused, and so is the
 * line mode the screen falls back to without a terminal: each would take
 * a path or give a prompt of its own. Leaving the screen ends benchtop,
 * and sshd's ForceCommand ends the login with it.
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>

#include "../saves/class.h"
#include "../tui/kiosk.h"
#include "../tui/output.h"
#include "../tui/tui.h"
#include "cli.h"

static const char kiosk_usage[] = "usage: benchtop --kiosk [--class DIR] [--fps N] [LAB]\n";

/* Whatever stands before --kiosk names its own (class init --kiosk). */
static int own_kiosk_option(const char *cmd)
{
	return cmd && strcmp(cmd, "class") == 0;
}

int cli_kiosk_wanted(int *argc, char **argv, const char *class_arg)
{
	int want = 0;
	class_conf *c;
	char *cause = NULL;

	if (!own_kiosk_option(*argc > 1 ? argv[1] : NULL))
		for (int i = 1; i < *argc; i++) {
			if (strcmp(argv[i], "--kiosk") != 0)
				continue;
			want = 1;
			memmove(argv + i, argv + i + 1, (size_t)(*argc - i) * sizeof *argv);
			--*argc;
			i--;
		}
	if (want)
		return 1;
	/* The class may ask for it. The instructor's own commands (class
	 * init, status, watch) stay as they are; a class that cannot be
	 * opened is told by the front end that joins it. */
	if (own_kiosk_option(*argc > 1 ? argv[1] : NULL) ||
	    (*argc > 1 && strcmp(argv[1], "grade") == 0))
		return 0;
	c = class_find(class_arg, &cause);
	free(cause);
	want = c && c->kiosk;
	class_free(c);
	return want;
}

/* The ways out that a terminal gives: Ctrl-Z (and the stops a process in
 * the background gets) would leave the student at the shell sshd started;
 * ignored, neither ncurses nor readline puts its handler in. A crash
 * leaves no core file in the shared account. The readline on the command
 * line reads no init file the account holds. */
static void close_ways_out(void)
{
	struct rlimit none = { 0, 0 };

	signal(SIGTSTP, SIG_IGN);
	signal(SIGTTIN, SIG_IGN);
	signal(SIGTTOU, SIG_IGN);
	setrlimit(RLIMIT_CORE, &none);
	setenv("INPUTRC", "/dev/null", 1);
}

int cli_kiosk(int argc, char **argv, const char *class_arg)
{
	tui_options opt = { .fps = 20 };
	const lab_ops *lab = NULL;
	const char *why = NULL;
	char *cause = NULL;
	class_conf *c;

	for (int i = 1; i < argc; i++) {
		long v;

		if (!strcmp(argv[i], "--fps")) {
			if (i + 1 >= argc || parse_long(argv[++i], &v) || v < 1 || v > 60)
				return cli_usage_error(kiosk_usage, "--fps needs a number from 1 to 60");
			opt.fps = (int)v;
		} else if (!lab && argv[i][0] != '-' && (lab = lab_find(argv[i])) && lab->ready) {
			continue;
		} else {
			return cli_usage_error(kiosk_usage,
					       "the kiosk opens the benches on the screen and "
					       "nothing else: '%.40s' is not taken with --kiosk",
					       argv[i]);
		}
	}
	c = class_find(class_arg, &cause);
	if (!c && cause) {
		out_error("benchtop: %s\n", cause);
		free(cause);
		return 1;
	}
	if (c && lab && !class_has_lab(c, lab->id)) {
		out_error("benchtop: the class %s does not use the %s bench\n", c->name, lab->id);
		class_free(c);
		return 1;
	}
	/* No line mode to fall back to: it is a prompt of its own. */
	if (!tui_usable(&why)) {
		out_error("benchtop: the kiosk needs a terminal for its screen: %s\n", why);
		class_free(c);
		return 1;
	}
	close_ways_out();
	kiosk_enable(c);
	return tui_main(lab, NULL, NULL, &opt);
}
