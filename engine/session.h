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

/* A rig number's hex digits: 128 bits. */
#define RIG_ID_LEN 32
/* The largest factor a pin takes: ten times the nominal. */
#define RIG_PIN_MAX 10.0

typedef struct eng_logent {
	long tick;
	char *cmd; /* canonical text of one command */
} eng_logent;

/*
 * The rig a session ran on. Outside a class: no class, and every factor 1.
 * In one (benchtop-class(7)): the class's name, the student's login, the
 * rig number the class drew for that login (engine/rig.h makes the
 * bench's factors from it) and the factors the instructor pinned, which
 * win over the drawn ones. The factors themselves are not written to the
 * session file: the rig number and the pins say them.
 */
typedef struct eng_rig {
	char *class_name; /* NULL: not made in a class */
	char *login;
	char id[RIG_ID_LEN + 1]; /* hex digits */
	double factor[LAB_MAX_VARY]; /* lab_ops.nvary of them */
	unsigned pinned;             /* bit j: factor[j] is the instructor's */
} eng_rig;

/* The last value given for one of the bench's answers. */
typedef struct eng_answer {
	int given;
	double value;
	long tick;
} eng_answer;

typedef struct eng_session {
	const lab_ops *lab;
	unsigned long seed;
	double initial[LAB_MAX_PARAMS]; /* parameters before the first command */
	long tick;                      /* simulated time now */
	size_t nlog, caplog;
	eng_logent *log;
	size_t nreadings, capreadings;
	lab_reading **readings;
	eng_rig rig;
	eng_answer answers[LAB_MAX_ANSWERS]; /* by lab_ops.answers; logged as
					      * `answer`, so a replay gives them */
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
/* Sets s's rig: the class, the login and the rig number id, its factors
 * drawn from it (engine/rig.h) for s's bench; pins come after. */
void session_set_rig(eng_session *s, const char *class_name, const char *login, const char *id);
/* Pins factor j of s's rig to value: 0, or -1 when j or value is out of
 * the bench's range for it (1 - spread .. 1 + spread, widened to any
 * positive factor: an instructor may pin outside the spread on purpose). */
int session_pin(eng_session *s, size_t j, double value);
/* Gives dst the rig rig (of a session on the same bench). */
void session_take_rig(eng_session *dst, const eng_rig *rig);
/* Rebuilds s->answers from the `answer` entries of its log: a session read
 * from a file has its answers without a replay. */
void session_answers_from_log(eng_session *s);

#endif
