/*
 * engine/bench.h - a bench in use: a lab, its model, the session being
 * recorded and the command language that drives them.
 *
 * One command language serves the TUI command line, the line-mode shell and
 * batch runs. bench_exec() runs one statement; bench_run_text() splits text
 * into statements (newlines and ';', '#' comments) and stops at the first
 * error, naming SOURCE:LINE. Time only moves in advance(): in batch and shell
 * modes `wait` calls it; in the TUI the engine thread calls it as the wall
 * clock goes, and `wait` holds back the statements after it.
 */
#ifndef ENG_BENCH_H
#define ENG_BENCH_H

#include "../labs/lab.h"
#include "session.h"
#include "util.h"

enum bench_clock {
	BENCH_VIRTUAL, /* time moves only when a command asks (run, shell) */
	BENCH_REALTIME /* the engine thread moves time (TUI) */
};

typedef struct eng_bench {
	const lab_ops *lab;
	lab_model *model;
	eng_session *sess;
	double params[LAB_MAX_PARAMS]; /* current values */
	enum bench_clock clock;
	int quit;       /* `quit` was run */
	int replaying;  /* rebuilding from a log (which logs it again) */
	long hold;      /* realtime: statements wait until this tick */
	int saved;      /* set by `save`: the session is on disk as it is now */
	char *last_save; /* path of the last `save` */
} eng_bench;

/* A bench for lab with a fresh session. NULL (and *cause) if the lab is not
 * built yet or its model cannot be made. */
eng_bench *bench_new(const lab_ops *lab, unsigned long seed, char **cause);
/* A bench rebuilt from a session (read from a file): the log is replayed to
 * the session's time. s is copied, not taken. */
eng_bench *bench_from_session(const eng_session *s, char **cause);
void bench_free(eng_bench *b);

/* Moves simulated time on by ticks. -1 and *cause if the model diverged. */
int bench_advance(eng_bench *b, long ticks, char **cause);
/* Runs one statement (already split: no ';' or comments). Output goes to out.
 * Returns 0, or -1 with *cause (nothing changed). */
int bench_exec(eng_bench *b, const char *stmt, strbuf *out, char **cause);
/* Appends what the lab has said of its own accord since it was last asked
 * (lab_ops.notices): bench_exec does after every statement, and the engine
 * thread after every advance. */
void bench_notices(eng_bench *b, strbuf *out);
/* Runs every statement of text, numbering lines from line0, and stops at the
 * first error: *cause is then "SOURCE:LINE: message". Output goes to out. */
int bench_run_text(eng_bench *b, const char *source, const char *text, int line0, strbuf *out,
		   char **cause);

/* Splits a line into statements: returns how many, puts copies in *stmts
 * (free each and the array). '#' starts a comment, ';' separates, double
 * quotes group words and protect both. */
size_t cmd_split(const char *line, char ***stmts);
/* Splits a statement into words; quotes removed. Returns the count. */
int cmd_words(const char *stmt, char ***words);
void cmd_free_words(int n, char **words);

/* Every command name, for completion and help: NULL-terminated. */
extern const char *const bench_commands[];
/* Names that complete after `set`, `get` or an action for this lab. */
void bench_help(const lab_ops *lab, const char *topic, strbuf *out);

#endif
