/*
 * cli/shell.c - `benchtop shell [LAB]`: the command language one line at a
 * time, with no curses - for screen readers, dumb terminals and pipes.
 *
 * Time moves only when a command asks (wait, at), as in `benchtop run`, so a
 * shell session reads like a script and replays like one. On a terminal the
 * line is read with readline (history, Tab completion) and the session is
 * autosaved after every command that changed it, so a dropped link loses
 * nothing; from a pipe, lines are read without prompts and errors are
 * reported as stdin:LINE and skipped.
 */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <readline/history.h>
#include <readline/readline.h>

#include "../engine/bench.h"
#include "../saves/autosave.h"
#include "../saves/session_file.h"
#include "cli.h"
#include "../tui/lineedit.h"
#include "../tui/output.h"

/* A line and, in *len, its length: from a pipe it may hold a NUL byte,
 * which bench_run_text refuses rather than stop there unseen. */
static char *read_line(int tty, const char *prompt, size_t *len)
{
	char *line = NULL;
	size_t cap = 0;
	ssize_t n;

	if (tty) {
		line = readline(prompt);
		if (line && len)
			*len = strlen(line);
		return line;
	}
	n = getline(&line, &cap, stdin);
	if (n < 0) {
		free(line);
		return NULL;
	}
	if (n > 0 && line[n - 1] == '\n')
		line[--n] = '\0';
	if (len)
		*len = (size_t)n;
	return line;
}

static const lab_ops *ask_lab(int tty)
{
	for (;;) {
		char *id;
		const lab_ops *lab;

		if (tty) {
			printf("benches:\n");
			for (size_t i = 0; i < lab_count; i++)
				printf("  %-9s %s%s\n", lab_all[i]->id, lab_all[i]->title,
				       lab_all[i]->ready ? "" : " (coming)");
		}
		id = read_line(tty, "bench> ", NULL);
		if (!id)
			return NULL;
		id[strcspn(id, " \t\r")] = '\0';
		lab = lab_find(id);
		if (lab && lab->ready) {
			free(id);
			return lab;
		}
		if (lab)
			out_error("the %s bench is coming, not built yet\n", lab->id);
		else
			out_error("no bench called '%s'\n", id);
		free(id);
		if (!tty)
			return NULL;
	}
}

/* Writes the autosave of the slot held; with final, a session that could
 * not be kept (no slot, or the write failed) is said to be lost. 0 when it
 * is on disk. */
static int autosave(const eng_bench *b, const autosave_slot *slot, const char *why, int final)
{
	char *cause = NULL;

	if (!slot->path) {
		if (final)
			out_error("benchtop: the session was not autosaved: %s\n", why ? why : "?");
		return -1;
	}
	if (session_save(b->sess, slot->path, &cause) == 0)
		return 0;
	out_error("benchtop: %s%s\n", final ? "the last autosave failed: " : "autosave failed: ",
		  cause ? cause : "?");
	free(cause);
	return -1;
}

/* Claims the autosave slot (the screen's too, so whatever is in it now is
 * kept aside first) and says where this shell autosaves when another
 * benchtop has the bench open. */
static void start_autosave(const lab_ops *lab, autosave_slot *slot, char **why)
{
	char *note = NULL, *cause = NULL, *aside;

	if (autosave_claim(lab->id, slot, &note, why)) {
		out_error("benchtop: no autosave: %s\n", *why);
		return;
	}
	if (note) {
		out_puts(note);
		out_puts("\n");
		free(note);
	}
	if (access(slot->path, F_OK) != 0)
		return;
	aside = autosave_set_aside_path(slot->path, &cause);
	if (aside) {
		char *msg = xasprintf("the last autosaved %s session is kept as %s (benchtop open "
				      "reopens it)\n",
				      lab->id, aside);

		out_puts(msg);
		free(msg);
	} else {
		out_error("benchtop: %s\n", cause);
	}
	free(aside);
	free(cause);
}

int cli_shell(const lab_ops *lab, int argc, char **argv)
{
	int tty = isatty(STDIN_FILENO) && isatty(STDOUT_FILENO);
	unsigned long seed = 1;
	eng_bench *b;
	char *cause = NULL, *prompt, *line, *why = NULL;
	size_t len;
	int lineno = 0, failed = 0, lost = 0;
	autosave_slot slot = { .path = NULL, .fd = -1 };
	strbuf out;

	for (int i = 0; i < argc; i++) {
		if (strcmp(argv[i], "--seed") == 0 && i + 1 < argc && !parse_seed(argv[i + 1], &seed)) {
			i++;
		} else {
			fprintf(stderr, "usage: benchtop shell [LAB] [--seed N]\n");
			return EXIT_USAGE;
		}
	}
	if (!lab && !(lab = ask_lab(tty)))
		return 1;
	b = bench_new(lab, seed, &cause);
	if (!b) {
		out_error("benchtop: %s\n", cause);
		free(cause);
		return 1;
	}
	if (tty) {
		start_autosave(lab, &slot, &why);
		lineedit_init(lab);
		lineedit_history_load();
		printf("benchtop %s: %s\n'help' lists the commands, 'help sheet' shows the lab "
		       "sheet, 'quit' leaves.\n",
		       lab->id, lab->title);
	}
	prompt = xasprintf("%s> ", lab->id);
	sb_init(&out);
	while (!b->quit && (line = read_line(tty, prompt, &len)) != NULL) {
		size_t before = b->sess->nlog + b->sess->nreadings;
		int rc;

		lineno++;
		if (tty && *line)
			add_history(line);
		rc = bench_run_text(b, tty ? "shell" : "stdin", line, len, lineno, &out, &cause);
		out_print(stdout, out.s, out.len);
		fflush(stdout);
		sb_clear(&out);
		if (rc) {
			/* Interactive: the message alone; from a pipe, where. */
			const char *msg = cause;

			if (tty && strncmp(msg, "shell:", 6) == 0)
				msg = strchr(msg + 6, ':') + 2;
			out_error("%s\n", msg);
			free(cause);
			cause = NULL;
			failed = 1;
		}
		if (tty && b->sess->nlog + b->sess->nreadings != before)
			autosave(b, &slot, why, 0);
		free(line);
	}
	if (tty) {
		if (!b->quit)
			putchar('\n');
		/* The exit status says whether the session is kept. */
		lost = autosave(b, &slot, why, 1) != 0;
		lineedit_history_save();
	}
	autosave_release(&slot);
	free(why);
	sb_free(&out);
	free(prompt);
	bench_free(b);
	return lost || (failed && !tty) ? 1 : 0;
}
