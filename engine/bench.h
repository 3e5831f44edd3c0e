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
	/* A class's setting, set by the front end: the analysis is kept from
	 * the student until the session has been submitted. */
	int analysis_locked;
	int submitted; /* `submit` has put the session in a drop box */
} eng_bench;

/* What `save FILE` calls to write the session. The runner knows no files:
 * the front ends point this at the file layer (session_save) before they
 * run anything. NULL: `save` says it cannot save here. */
extern int (*bench_save_hook)(const eng_session *s, const char *path, char **cause);
/* What `submit` calls to put the session into its class's drop box,
 * saying the receipt into out. NULL: not in a class, and submit says so. */
extern int (*bench_submit_hook)(const eng_session *s, strbuf *out, char **cause);

/* A bench for lab with a fresh session. NULL (and *cause) if the lab is not
 * built yet or its model cannot be made. */
eng_bench *bench_new(const lab_ops *lab, unsigned long seed, char **cause);
/* The same on a rig of a class (engine/session.h): its factors go to the
 * model before anything else. rig NULL: bench_new. */
eng_bench *bench_new_rig(const lab_ops *lab, unsigned long seed, const eng_rig *rig,
			 char **cause);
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

/* The answers a session gives, one line each: the bench's answers in its
 * order, "NAME = VALUE UNIT" for those given and "NAME    (not given)"
 * otherwise, each with its help. What `answer` alone prints and the
 * analysis shows. */
void bench_show_answers(const eng_session *s, strbuf *out);
/* The bench's analysis of s (lab_ops.analyze), and the answers given
 * after it: a section of text, or an "answers" key in the JSON object.
 * Every front end's analysis goes through it. */
int bench_analyze(const eng_session *s, int json, strbuf *out, char **cause);
/* -1 and *cause while the class keeps b's analysis from its student
 * (analysis_locked, not yet submitted); 0 otherwise. */
int bench_analysis_closed(const eng_bench *b, char **cause);

/* Splits a line into statements: returns how many, puts copies in *stmts
 * (free each and the array). '#' starts a comment, ';' separates, double
 * quotes group words and protect both. */
size_t cmd_split(const char *line, char ***stmts);
/* Splits a statement into words; quotes removed. Returns the count. */
int cmd_words(const char *stmt, char ***words);
void cmd_free_words(int n, char **words);

/*
 * The command table: one entry says everything about a command, as tmux's
 * cmd_entry does - its name, its usage, how many words it takes, its help
 * and the function that runs it. bench_exec finds the entry, checks the
 * count (one message for every command: "usage: NAME USAGE - HELP") and
 * calls the function; help, Tab completion (tui/lineedit.c) and `benchtop
 * commands` (which tests/cli/commands.sh holds benchtop(1) to) read the same
 * entries. A bench's own actions are its lab_action table, looked up after
 * these, and checked for their counts the same way.
 */
#define BENCH_ANY_ARGS (-1) /* max_args: no limit */

enum {
	BENCH_CMD_LOGGED = 1 << 0,  /* changes the bench: logged, and what a log may hold */
	BENCH_CMD_CLOCK = 1 << 1,   /* acts on the clock, not the bench (pause, resume,
				     * speed): the screen runs it the moment it is typed */
	BENCH_CMD_OUTSIDE = 1 << 2, /* acts outside the bench (save, quit): never run
				     * from a session's log */
};

/* What Tab offers for the words after a command's name. */
enum bench_complete {
	BENCH_COMPLETE_NOTHING,
	BENCH_COMPLETE_PARAM,   /* a parameter's name */
	BENCH_COMPLETE_SETTING, /* a parameter's name, then its choices */
	BENCH_COMPLETE_TOPIC,   /* what help knows: commands, actions, parameters, sheet */
	BENCH_COMPLETE_OPTION   /* the --words of its usage */
};

/* The controls of a live clock, as the clock commands set them. */
typedef struct bench_clockctl {
	int paused;
	double scale; /* BENCH_SCALE_MIN .. BENCH_SCALE_MAX */
} bench_clockctl;
#define BENCH_SCALE_MIN 0.1
#define BENCH_SCALE_MAX 10.0

struct bench_cmd;
/* One call of a command's function. The count of words is checked. */
typedef struct bench_call {
	const struct bench_cmd *cmd;
	eng_bench *b;          /* NULL for a clock command: it has only the clock */
	bench_clockctl *clock; /* a clock command's clock; NULL for the others */
	int argc;              /* words, the name included */
	char **argv;
	strbuf *out;
	char **cause; /* set when the function returns -1 */
} bench_call;

typedef struct bench_cmd {
	const char *name;
	const char *alias;      /* another spelling of it (analyse, exit), or NULL */
	const char *usage;      /* its arguments, "NAME VALUE", as benchtop(1) has them */
	int min_args, max_args; /* words after the name; max BENCH_ANY_ARGS: no limit */
	unsigned flags;         /* BENCH_CMD_* */
	enum bench_complete complete;
	const char *help; /* one line */
	/* 0, or -1 with *c->cause and nothing changed. */
	int (*run)(const bench_call *c);
} bench_cmd;

extern const bench_cmd bench_cmds[];
extern const size_t bench_ncmds;
/* The entry for a name or an alias, or NULL: a bench's action, or nothing. */
const bench_cmd *bench_cmd_find(const char *name);
/* The lab sheet as help sheet and the screen show it: the bench's own,
 * and what a class asks of it when the bench has answers. */
void bench_sheet(const lab_ops *lab, strbuf *out);
/* help [TOPIC] for lab. */
void bench_help(const lab_ops *lab, const char *topic, strbuf *out);
/* The table as `benchtop commands` prints it: a line a command, its name,
 * usage and help separated by tabs; an alias as a line of its own whose
 * help is "the same as NAME". With lab, its actions follow, alike. */
void bench_list_commands(const lab_ops *lab, strbuf *out);

/* The screen's side of the clock commands, which it runs the moment they
 * are typed: 1 when stmt is one (by the table's flag). */
int bench_clock_command(const char *stmt);
/* Runs clock command stmt on c by the same entry, checks and messages as
 * bench_exec runs it in a script: 0 with what it says in out, or -1 with
 * *cause and c unchanged. */
int bench_clock_exec(bench_clockctl *c, const char *stmt, strbuf *out, char **cause);

#endif
