/*
 * engine/thread.h - the real-time engine thread behind the TUI.
 *
 * DESIGN
 * The thread owns the bench. While time runs it wakes every few frames,
 * turns the wall time since its last wake into ticks (times the time
 * scale), advances the model, runs queued statements whose time has come,
 * and publishes a snapshot for each frame up to its next wake, each to be
 * shown from its own time (engine/thread.c says why); paused, it sleeps
 * until it is asked something. The screen thread never integrates and never
 * touches the bench: it copies the newest snapshot at its own frame rate and
 * submits lines. Commands therefore take effect on a tick boundary, and since
 * the model's results depend only on those ticks, the session's log replays
 * exactly in a batch run however loaded the machine was.
 *
 * Signals from outside (SIGINT, SIGTERM, SIGHUP, SIGWINCH, SIGTSTP,
 * SIGCONT...) are blocked in the thread so that they all reach the screen
 * thread, whose handlers act on them; the faults (SIGSEGV, SIGBUS, SIGFPE,
 * SIGILL...) are not, so that a crash in a model, GSL or an analysis runs
 * the handler that gives the terminal back, on the thread that crashed.
 */
#ifndef ENG_THREAD_H
#define ENG_THREAD_H

#include <signal.h>

#include "bench.h"

typedef struct eng_snapshot {
	unsigned long serial; /* grows with every publication */
	long tick;
	int paused;
	double scale;
	double params[LAB_MAX_PARAMS];
	size_t nlog, nreadings;
	size_t pending;  /* statements still queued (held by wait or busy) */
	long hold;       /* ticks a `wait` still holds back what is typed after it;
			  * 0: none */
	int held_busy;   /* the next queued statement waits for an action under
			  * way (a trim) to end */
	char queued[200]; /* the queued statements, "; " between them, cut short
			   * when they do not fit */
	int quit;        /* the bench ran `quit` */
	int failed;      /* the model diverged; the clock stopped */
	lab_view view;
} eng_snapshot;

typedef struct eng_thread eng_thread;

/* The signals a thread of benchtop's own other than the screen's blocks,
 * from its creation (block them around pthread_create): all but the
 * faults. */
void eng_thread_signals(sigset_t *set);
/* Gives the calling thread a stack of its own for signal handlers, so that
 * the fault handler runs even when the fault is this thread's stack
 * overflowing (the handler must be set with SA_ONSTACK). Returns what
 * eng_thread_altstack_end takes back at the thread's end; NULL when none
 * could be set, which only loses that case. */
void *eng_thread_altstack(void);
void eng_thread_altstack_end(void *stack);
/* Names the calling thread (at most 15 bytes), bt-SOMETHING by custom. */
void eng_thread_name(const char *name);

/* Starts the clock on b; the thread owns b until eng_thread_stop. */
eng_thread *eng_thread_start(eng_bench *b, char **cause);
/* The frame period, `seconds` (1 ms to 1 s; 10 ms until set): the screen
 * gives its own. While time runs freely the thread makes a snapshot for
 * each frame and wakes every few frames (AHEAD in thread.c), so that it is
 * woken less often than the screen draws; with statements queued, every
 * frame. Statements a `wait` holds run at their own tick anyway. */
void eng_thread_pace(eng_thread *t, double seconds);
/* Stops the thread and hands the bench back. */
eng_bench *eng_thread_stop(eng_thread *t);

/* Queues a line as the user typed it: statements run in order, each when
 * the ones before it (and any `wait` among them) are done. pause, resume and
 * speed X act at once, by the rules a script has (bench_clock_exec); one
 * refused drops the statements after it. */
void eng_thread_submit(eng_thread *t, const char *line);
/* Drops every statement queued and ends the hold of a `wait`, so that
 * what is typed next runs at once (a statement already running finishes).
 * Returns how many statements were dropped; *hold (may be NULL) the ticks
 * the wait still had to run. */
size_t eng_thread_cancel(eng_thread *t, long *hold);
/* Copies the snapshot of the frame now due (the newest made, but for those
 * made ahead of the wall clock); returns its serial. Of view.scopes only the
 * lab's own (lab_ops.nscopes) are copied: the others are left as they were
 * in *snap (zero in one that started zeroed), since copying all of them
 * cost a frame more than most of its drawing. */
unsigned long eng_thread_snapshot(eng_thread *t, eng_snapshot *snap);
/* That snapshot's serial, without copying it: the screen draws nothing new
 * while it stays put. */
unsigned long eng_thread_serial(eng_thread *t);
/* The session's log and readings counts as of the newest snapshot. */
void eng_thread_sizes(eng_thread *t, size_t *nlog, size_t *nreadings);
/* What commands printed since the last call, or NULL. *error is set when the
 * text is an error message; *longest (may be NULL) to the most lines any one
 * statement printed, so that a table is told from a few acknowledgements.
 * Caller frees. */
char *eng_thread_output(eng_thread *t, int *error, int *longest);
void eng_thread_pause(eng_thread *t, int paused);
int eng_thread_paused(eng_thread *t);
/* Time scale, clamped to BENCH_SCALE_MIN .. BENCH_SCALE_MAX (the + and -
 * keys step within them). */
void eng_thread_set_scale(eng_thread *t, double scale);
double eng_thread_scale(eng_thread *t);
/* How many times the thread has woken, and how many of those made a new
 * view, since it started: paused, it does neither until asked something. */
void eng_thread_counts(eng_thread *t, unsigned long *wakes, unsigned long *views);
/* 1 while the thread of a paused (or stopped by a failure) bench waits,
 * untimed, to be asked something: what a test waits for before it counts
 * wakes, since a thread held off the CPU also stops counting them. */
int eng_thread_asleep(eng_thread *t);
/* Runs fn(bench, ctx) inside the engine thread between ticks and waits for
 * it: the way to read the session consistently (autosave, analysis). fn
 * only reads: the snapshot is not made again after it. */
int eng_thread_call(eng_thread *t, int (*fn)(eng_bench *b, void *ctx), void *ctx);

#endif
