/*
 * saves/live.h - what each student's benchtop is doing, for the
 * instructor's live view (benchtop class status and class watch).
 *
 * A benchtop in a class keeps one small file in DIR/live (the class's live
 * area, 3733 in the instructor's group: a student may create files there
 * but not list them, and reads none of the others', 0640 in that group):
 *
 *   LOGIN.RAND.live     RAND: 16 hex digits drawn once per process, so a
 *                       neighbour can neither find the file nor take its
 *                       name first
 *
 * holding lines "KEY VALUE" after a first line "benchtop-live 1":
 * login, bench (a lab id, or - in the chooser), pid, host, started,
 * active (the last change of state), seen (the last write), readings,
 * answers (how many given, never their values), submitted (0 or 1) and
 * state (running or left). Times are seconds since the epoch. Nothing in
 * it helps a neighbour: no value, no parameter, no answer.
 *
 * A file is written (temporary name, then rename: a reader sees the old
 * file or the new one) when the state has changed and LIVE_MIN_PERIOD has
 * passed since the last write, or every LIVE_HEARTBEAT seconds; "left" is
 * written when the process exits. It is never synced: it is a view of now,
 * and a sync per write from 300 students would cost the server's disk more
 * than the view is worth.
 *
 * DESIGN
 * File layer: includes engine/ and saves/ only. The reader is here too, so
 * that class status (cli/) and class watch (tui/) read the same way.
 */
#ifndef SAVE_LIVE_H
#define SAVE_LIVE_H

#include <stddef.h>
#include <time.h>

#include "../engine/bench.h"
#include "../engine/thread.h"

#define LIVE_MIN_PERIOD 2.0  /* s: the most often a state change is written */
#define LIVE_HEARTBEAT 30.0  /* s: written this often even when nothing changed */
#define LIVE_STALE 90        /* s: a heartbeat older than this is gone */
#define LIVE_MAX_FILE 2048   /* bytes: a status file longer is not benchtop's */
#define LIVE_MAX_FILES 20000 /* the most status files one view reads */
#define LIVE_HOST_MAX 64     /* the host shown, cut to this many bytes */
#define LIVE_SUFFIX ".live"

/* Installs the live status for the class joined (class_joined): wraps
 * bench_submit_hook so that a submit is written soon, and writes "left" at
 * exit. Call once, after class_join and before any thread starts. */
void live_start(void);
/* Writes b's status when one is due (see above). now: seconds on any
 * steady clock of the caller's. Nothing outside a class. */
void live_update(const eng_bench *b, double now);
/* For the screen's loop: the same for the bench the engine thread owns,
 * read inside the thread (eng_thread_call) and only when a write may be
 * due, judged from nlog and now alone: no system call otherwise. */
void live_tick(eng_thread *t, size_t nlog, double now);
/* Seconds on the steady clock, for the front ends that have none. */
double live_clock(void);
/* Writes "left" (at exit, by live_start; calling it again does nothing). */
void live_leave(void);

/* ------------------------------------------------------------ reading */

enum live_state { LIVE_RUNNING, LIVE_GONE, LIVE_NOT_STARTED };

typedef struct live_row {
	char login[33];
	char bench[17];             /* "-": in the chooser; "": never started */
	char host[LIVE_HOST_MAX * 4 + 1]; /* in its visible form */
	char owner[33];             /* the file's owner when not the login, else "" */
	long pid;
	long long started, active, seen;
	long readings, answers;
	int submitted;
	enum live_state state;
	int sessions;               /* how many of the login's benchtops run */
} live_row;

typedef struct live_table {
	live_row *rows;
	size_t n;
	size_t files;   /* status files read */
	size_t skipped; /* status files not benchtop's (malformed, too big, not regular) */
} live_table;

/* Reads DIR/live and DIR/roster into one row per login (its running
 * benchtop last active; else its last), roster logins without a file as
 * not started; sorted by login. now: the wall clock. 0, or -1 and *cause
 * when the live area cannot be read at all. */
int live_read(const char *class_dir, time_t now, live_table *t, char **cause);
void live_table_free(live_table *t);
const char *live_state_name(enum live_state s);

#endif
