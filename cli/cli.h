/*
 * cli/cli.h - the command-line front ends that need no screen: batch runs,
 * the line-mode shell, and the file commands (analyze, export, script).
 *
 * DESIGN
 * cli/ is the top floor: main() and every subcommand (run, shell, the
 * screen through tui.h, analyze, export, script). It may include every
 * folder below it (engine/, labs/, saves/, tui/); nothing includes cli/.
 */
#ifndef CLI_H
#define CLI_H

#include "../engine/session.h"
#include "../labs/lab.h"

/* Exit statuses: 0 fine, 1 a command or file failed, 2 usage. */
#define EXIT_USAGE 2

int cli_run(int argc, char **argv);
/* benchtop shell [--recover|--new] [--seed N] [LAB|FILE]. */
int cli_shell(int argc, char **argv);

/* How a line-mode session starts: the screen's options, where the screen
 * cannot run (cli/main.c falls back to the shell with them). */
typedef struct shell_start {
	const lab_ops *lab;        /* NULL: ask, unless resume says */
	const eng_session *resume; /* a session read from a file, to replay */
	const char *resume_path;   /* its path, for messages */
	int recover;               /* 1: take up the autosave, -1: set it aside */
	unsigned long seed;        /* used when seed_set; else 1 */
	int seed_set;
} shell_start;
int cli_shell_start(const shell_start *st);
int cli_analyze(int argc, char **argv);
/* The class given with --class DIR (cli/main.c), NULL when none was. */
extern const char *class_given;
int cli_export(int argc, char **argv);
int cli_script(int argc, char **argv);
/* cli/class.c. benchtop class init|status|watch. */
int cli_class(int argc, char **argv);
/* cli/class_status.c. benchtop class status DIR [--json], and (watch)
 * benchtop class watch DIR. */
int cli_class_status(int argc, char **argv, int watch);
/* Joins the class given (--class DIR, or NULL: $BENCHTOP_CLASS, then the
 * system's default) as this user: 0, also when there is no class; 1 after
 * saying why on standard error. */
int cli_join(const char *given);
/* benchtop submit FILE, in the class given or found. */
int cli_submit(int argc, char **argv, const char *given);
/* cli/grade.c. benchtop grade DIR [--csv FILE] [--json]. */
int cli_grade(int argc, char **argv);
/* cli/kiosk.c. 1 when this benchtop is a kiosk: --kiosk was given (taken
 * out of argv) or the class found asks for it (class.conf: kiosk 1). */
int cli_kiosk_wanted(int *argc, char **argv, const char *class_arg);
/* benchtop --kiosk [--fps N] [LAB]: the screen only (tui/kiosk.h). */
int cli_kiosk(int argc, char **argv, const char *class_arg);
/* Reads a whole file ("-" is standard input). NULL and *cause on error. */
char *cli_slurp(const char *path, size_t *len, char **cause);

/* cli/args.c. A path as typed, with a leading ~ or ~user expanded to the
 * home directory (from $HOME, then the password file); anything else, and
 * a ~user with no such user, as it was. Caller frees. Every path a user
 * types goes through it. */
char *cli_path(const char *typed);
/* The session in the file at path (already through cli_path), or NULL
 * after saying why on standard error. */
eng_session *cli_load(const char *path);
/* bench_save_hook: session_save to cli_path(typed). */
int cli_save(const eng_session *s, const char *typed, char **cause);
/* "benchtop: WHY" (printf-style) and the usage on standard error;
 * returns EXIT_USAGE. */
int cli_usage_error(const char *usage, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));
/* The seed after the --seed at argv[*i] into *seed, *i moved past it: 0, or
 * cli_usage_error's status with why ("run: " or "" first, as who says). */
int cli_seed_arg(const char *usage, const char *who, int argc, char **argv, int *i,
		 unsigned long *seed);

#endif
