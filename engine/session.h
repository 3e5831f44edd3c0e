/*
 * engine/session.h - a session in memory: which bench, the seed, the
 * parameters it started from, every command that changed the bench with the
 * tick it took effect, and the readings. The session is the whole record of
 * an experiment: replaying its log from its initial parameters and seed
 * rebuilds the bench exactly (engine/bench.c), and saves/ writes it to disk.
 */
#ifndef ENG_SESSION_H
#define ENG_SESSION_H

#include <stddef.h>

#include "lab.h"
#include "reading.h"

typedef struct eng_logent {
	long tick;
	char *cmd; /* canonical text of one command */
} eng_logent;

typedef struct eng_session {
	const lab_ops *lab;
	unsigned long seed;
	double initial[LAB_MAX_PARAMS]; /* parameters before the first command */
	long tick;                      /* simulated time now */
	size_t nlog, caplog;
	eng_logent *log;
	size_t nreadings, capreadings;
	lab_reading **readings;
} eng_session;

/* A new session on lab's defaults. */
eng_session *session_new(const lab_ops *lab, unsigned long seed);
void session_free(eng_session *s);
/* Frees the readings and keeps the rest. A session read only to be
 * replayed needs no readings: bench_from_session takes every one again
 * from the model, and keeping the file's as well would hold a lab twice
 * while it replays. */
void session_drop_readings(eng_session *s);
void session_log(eng_session *s, long tick, const char *cmd);
/* Appends r (the session owns it afterwards). A reading is never changed
 * or freed once it is in a session, until session_free: the screen's
 * autosave shares it with a thread of its own (saves/autosave_writer.h). */
void session_add_reading(eng_session *s, lab_reading *r);

#endif
