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

#include "../labs/lab.h"

/* Exit statuses: 0 fine, 1 a command or file failed, 2 usage. */
#define EXIT_USAGE 2

int cli_run(int argc, char **argv);
int cli_shell(const lab_ops *lab, int argc, char **argv);
int cli_analyze(int argc, char **argv);
int cli_export(int argc, char **argv);
int cli_script(int argc, char **argv);
/* Reads a whole file ("-" is standard input). NULL and *cause on error. */
char *cli_slurp(const char *path, size_t *len, char **cause);

#endif
