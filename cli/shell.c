/*
 * cli/shell.c - `benchtop shell [--recover|--new] [--seed N] [LAB|FILE]`: the
 * command language one line at a time, with no curses - for screen
 * readers, dumb terminals and pipes. It takes a session up as the screen
 * does: the bench's autosave with --recover, a saved file by naming it
 * (replayed, then autosaved to the bench's slot; the file itself is
 * written only by a save).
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

#include "../saves/class.h"
#include "../engine/bench.h"
#include "../saves/autosave.h"
#include "../saves/live.h"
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

/* A note for the student: on a terminal, a line of the session; from a
 * pipe, on standard error, so that standard output stays what the
 * commands printed. */
static void say(int tty, const char *msg)
{
	if (tty) {
		out_puts(msg);
		out_puts("\n");
	} else {
		out_error("benchtop: %s\n", msg);
	}
}

static const char *base_name(const char *path)
{
	const char *s = strrchr(path, '/');

	return s ? s + 1 : path;
}

static int same_file(const char *a, const char *b)
{
	char ra[PATH_MAX], rb[PATH_MAX];

	return realpath(a, ra) && realpath(b, rb) && strcmp(ra, rb) == 0;
}

static char *describe(const eng_session *s)
{
	return xasprintf("%zu reading%s, t=%.1f s", s->nreadings, s->nreadings == 1 ? "" : "s",
			 (double)s->tick / LAB_TICKS_PER_S);
}

/* Moves the autosave at path out of the way, after what led to it, and
 * says where to and how to take it up again: nothing is overwritten. */
static void set_aside(int tty, const lab_ops *lab, const char *path, const char *what)
{
	char *cause = NULL, *aside = autosave_set_aside_path(path, &cause), *msg;

	if (aside)
		msg = xasprintf("%s%sthe last autosaved %s session is kept as %s (benchtop shell "
				"%s takes it up)",
				what ? what : "", what ? "; " : "", lab->id, aside, aside);
	else
		msg = xasprintf("%s%s%s", what ? what : "", what ? "; " : "", cause);
	say(tty, msg);
	free(msg);
	free(aside);
	free(cause);
}

/* Claims the autosave slot (the screen's too) and says where this shell
 * autosaves when another benchtop has the bench open. */
static void claim_slot(const lab_ops *lab, autosave_slot *slot, char **why)
{
	char *note = NULL;

	if (autosave_claim(lab->id, slot, &note, why)) {
		out_error("benchtop: no autosave: %s\n", *why);
		return;
	}
	if (note) {
		out_puts(note);
		out_puts("\n");
		free(note);
	}
}

/* The bench the autosave at path holds, replayed, as the screen's
 * --recover takes it; NULL when there is none to take up, after saying
 * why (an autosave that cannot be taken up is set aside on a terminal,
 * where this session will autosave over it). */
static eng_bench *recover(int tty, const lab_ops *lab, const char *path)
{
	char *err = NULL, *msg;
	eng_session *s;
	eng_bench *b = NULL;

	if (!path || access(path, F_OK) != 0) {
		msg = xasprintf("no autosaved %s session to recover%s%s: a new session", lab->id,
				path ? " in " : "", path ? path : "");
		say(tty, msg);
		free(msg);
		return NULL;
	}
	s = session_load(path, &err);
	if (!s) {
		msg = xasprintf("the autosave cannot be read (%s)", err);
	} else if (s->lab != lab) {
		msg = xasprintf("the autosave in %s was of the %s bench", base_name(path),
				s->lab->id);
	} else if (!s->nlog && !s->nreadings) {
		session_free(s);
		msg = xasprintf("the autosaved %s session is empty: a new session", lab->id);
		say(tty, msg);
		free(msg);
		return NULL;
	} else {
		session_drop_readings(s); /* the replay takes them again */
		b = class_bench_from_session(s, &err);
		if (b) {
			char *what = describe(b->sess);

			msg = xasprintf("recovered the autosaved %s session: %s", lab->id, what);
			free(what);
			say(tty, msg);
			free(msg);
			session_free(s);
			return b;
		}
		msg = xasprintf("the autosave would not replay (%s)", err);
	}
	session_free(s);
	free(err);
	if (tty) {
		set_aside(tty, lab, path, msg);
	} else {
		char *said = xasprintf("%s: a new session", msg);

		say(tty, said);
		free(said);
	}
	free(msg);
	return NULL;
}

/* The bench a session file holds, replayed as the screen's open does; on
 * a terminal this session autosaves to the slot, so an autosave already
 * there that is not that file is set aside first. */
static eng_bench *resume(int tty, const shell_start *st, const char *slot)
{
	char *err = NULL, *what, *msg;
	const char *name = st->resume_path ? st->resume_path : "the session";
	eng_bench *b = class_bench_from_session(st->resume, &err);

	if (!b) {
		out_error("benchtop: %s: %s\n", name, err);
		free(err);
		return NULL;
	}
	what = describe(b->sess);
	msg = xasprintf("resumed %s: %s", name, what);
	say(tty, msg);
	free(msg);
	free(what);
	if (tty && slot && access(slot, F_OK) == 0 &&
	    !(st->resume_path && same_file(slot, st->resume_path)))
		set_aside(tty, b->lab, slot, NULL);
	return b;
}

static const char shell_usage[] = "usage: benchtop shell [--recover|--new] [--seed N] [LAB|FILE]\n";

int cli_shell(int argc, char **argv)
{
	shell_start st = { 0 };
	const char *word = NULL;
	eng_session *s;
	char *path;
	int rc;

	for (int i = 0; i < argc; i++) {
		if (strcmp(argv[i], "--seed") == 0) {
			int bad = cli_seed_arg(shell_usage, "", argc, argv, &i, &st.seed);

			if (bad)
				return bad;
			st.seed_set = 1;
		} else if (strcmp(argv[i], "--recover") == 0) {
			st.recover = 1;
		} else if (strcmp(argv[i], "--new") == 0) {
			st.recover = -1;
		} else if (argv[i][0] == '-' && argv[i][1]) {
			return cli_usage_error(shell_usage, "unknown option %s", argv[i]);
		} else if (word) {
			return cli_usage_error(shell_usage,
					       "shell takes one bench or one file, not '%s' and '%s'",
					       word, argv[i]);
		} else {
			word = argv[i];
		}
	}
	if (word && (st.lab = lab_find(word)) != NULL) {
		if (!st.lab->ready) {
			out_error("benchtop: the %s bench is coming, not built yet\n", st.lab->id);
			return 1;
		}
		return cli_shell_start(&st);
	}
	if (!word)
		return cli_shell_start(&st);
	/* Not a bench: a session file, as the screen's open takes one. A
	 * bare word that names no file is more likely a mistyped bench. */
	path = cli_path(word);
	if (!strchr(word, '/') && !strstr(word, ".bts") && access(path, F_OK) != 0) {
		free(path);
		out_error("benchtop: no bench called '%s' and no file of that name (benchtop list "
			  "shows the benches)\n",
			  word);
		return EXIT_USAGE;
	}
	if (st.recover || st.seed_set) {
		free(path);
		return cli_usage_error(shell_usage,
				       "%s is for a bench, not a saved session: %s has its own %s",
				       st.seed_set ? "--seed" : st.recover > 0 ? "--recover" : "--new",
				       word, st.seed_set ? "seed" : "log");
	}
	s = cli_load(path);
	if (!s) {
		free(path);
		return 1;
	}
	session_drop_readings(s); /* the replay takes them again */
	st.resume = s;
	st.resume_path = path;
	rc = cli_shell_start(&st);
	session_free(s);
	free(path);
	return rc;
}

int cli_shell_start(const shell_start *st)
{
	int tty = isatty(STDIN_FILENO) && isatty(STDOUT_FILENO);
	const lab_ops *lab = st->resume ? st->resume->lab : st->lab;
	eng_bench *b = NULL;
	char *cause = NULL, *prompt, *line, *why = NULL;
	size_t len;
	int lineno = 0, failed = 0, lost = 0;
	autosave_slot slot = { .path = NULL, .fd = -1 };
	strbuf out;

	if (!lab && !(lab = ask_lab(tty)))
		return 1;
	if (tty)
		printf("benchtop %s: %s\n'help' lists the commands, 'help sheet' shows the lab "
		       "sheet, 'quit' leaves.\n",
		       lab->id, lab->title);
	/* The slot first, as on the screen: with another benchtop on this
	 * bench, the autosave to take up or set aside is this slot's. */
	if (tty)
		claim_slot(lab, &slot, &why);
	if (st->resume) {
		if (!(b = resume(tty, st, slot.path))) {
			autosave_release(&slot);
			free(why);
			return 1;
		}
	} else if (st->recover > 0) {
		/* From a pipe nothing is autosaved, so no slot is held: the
		 * autosave is only read. */
		char *path = tty ? NULL : autosave_path(lab->id, &cause);

		b = recover(tty, lab, tty ? slot.path : path);
		free(path);
		free(cause);
		cause = NULL;
	} else if (tty && slot.path && access(slot.path, F_OK) == 0) {
		set_aside(tty, lab, slot.path, NULL);
	}
	if (!b && !(b = class_bench_new(lab, st->seed_set ? st->seed : 1, &cause))) {
		out_error("benchtop: %s\n", cause);
		free(cause);
		autosave_release(&slot);
		free(why);
		return 1;
	}
	if (tty) {
		lineedit_init(lab);
		lineedit_history_load();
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
		live_update(b, live_clock()); /* the class's live view */
		free(line);
	}
	if (tty) {
		if (!b->quit)
			putchar('\n');
		/* The exit status says whether the session is kept. */
		lost = autosave(b, &slot, why, 1) != 0;
		if (!lost) {
			/* as the screen does when it quits: where, and how back */
			char *note = autosave_resume_note(lab->id, slot.path, 1);

			out_error("%s", note);
			free(note);
		}
		lineedit_history_save();
	}
	autosave_release(&slot);
	free(why);
	sb_free(&out);
	free(prompt);
	bench_free(b);
	return lost || (failed && !tty) ? 1 : 0;
}
