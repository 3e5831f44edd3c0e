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
 *
 * DESIGN
 * engine/ is the ground floor, in two parts. The kit the models are built
 * from: ode.h (the one stepping driver), noise.h, reading.h, util.h,
 * text.h. The runner that drives any model through the lab interface
 * (lab.h): bench.c and cmd.c (the command language), thread.c (real time),
 * session.c (what a session holds). engine/ includes only engine/, the C
 * library, pthreads and GSL; never labs/, saves/, tui/ or cli/. It knows no
 * bench by name and opens no file: `save` goes through bench_save_hook,
 * which a front end points at the file layer.
 */
#ifndef ENG_BENCH_H
#define ENG_BENCH_H

#include "lab.h"
#include "session.h"
#include "util.h"

/* The most simulated time a session holds: one day. The slowest bench
 * replays that in half a minute (benchtop-session(5) gives the figures),
 * and the session file refuses more, so nothing the bench can reach is a
 * file that cannot be opened again. */
#define BENCH_MAX_S 86400L
#define BENCH_MAX_TICKS (BENCH_MAX_S * LAB_TICKS_PER_S)
/* The longest statement, as the log spells it: anything longer is refused,
 * so every log line fits the session file's limits. */
#define BENCH_MAX_STMT 4096
/* The longest label a reading takes, which the session file holds to as
 * its longest word (saves/session_file.h). */
#define BENCH_MAX_WORD 1024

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

/* What `save FILE` calls to write the session. The runner knows no files:
 * the front ends point this at the file layer (session_save) before they
 * run anything. NULL: `save` says it cannot save here. */
extern int (*bench_save_hook)(const eng_session *s, const char *path, char **cause);

/* A bench for lab with a fresh session. NULL (and *cause) if the lab is not
 * built yet or its model cannot be made. */
eng_bench *bench_new(const lab_ops *lab, unsigned long seed, char **cause);
/* A bench rebuilt from a session (read from a file): the log is replayed to
 * the session's time. s is copied, not taken. Every log entry must pass
 * bench_log_allowed, whatever the reader checked. The replay stops with an
 * error when eng_interrupted is set, and calls bench_replay_progress (when
 * not NULL) every few seconds of simulated time with the tick reached and
 * the session's. */
eng_bench *bench_from_session(const eng_session *s, char **cause);
extern void (*bench_replay_progress)(long tick, long total);
/* 0 when cmd may stand in a session's log: one statement (no ';' or '#'
 * outside quotes) that changes the bench and its readings - set, record or
 * one of lab's actions. Otherwise -1 and *cause saying what a log holds.
 * Nothing else (save, analyze, quit, seed, wait ...) is ever logged, so a
 * log that holds it was not written by benchtop. */
int bench_log_allowed(const lab_ops *lab, const char *cmd, char **cause);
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
/* Runs every statement of the len bytes of text, numbering lines from line0,
 * and stops at the first error: *cause is then "SOURCE:LINE: message". A
 * line holding a NUL byte is such an error. Output goes to out. */
int bench_run_text(eng_bench *b, const char *source, const char *text, size_t len, int line0,
		   strbuf *out, char **cause);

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
