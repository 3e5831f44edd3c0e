/*
 * saves/grade.h - grading a class: every file in its drop box checked,
 * replayed on its student's rig and judged, and the gradebook written as
 * a table, CSV, JSON and a feedback text per student (benchtop-class(7)).
 * The grading is saves/grade.c; what it gives the instructor, the
 * gradebook's forms and the feedback, saves/gradebook.c.
 *
 * A submission is checked before it is judged: its class and its rig
 * number must be its login's in this class, its rig (the pins) the one
 * the class gives that login now, its checksum whole, and its command log,
 * replayed on that rig from its initial parameters and seed, must give the
 * readings the file holds - the same number of them, with the same labels,
 * ticks, fields and traces, and every value equal to the replay's within
 * GRADE_REL_EQ of the larger (the file spells each value exactly, so an
 * honest session matches to the bit on the build that made it; the margin
 * only forgives a last-digit difference of another compiler's rounding).
 * A file that fails any of it is altered: graded with no marks, and the
 * reason given. Its answers are still judged, for the instructor to see.
 *
 * Each answer is then judged twice (engine/lab.h, lab_answer): against the
 * truth of the student's rig, which gives the mark, and against what the
 * student's own readings give through the bench's analysis (consistent or
 * not), both with the tolerance the bench declares.
 *
 * A file that is not a session, is a session of another class or of none,
 * names a login that is not one, or a bench the class does not have, is
 * rejected: listed with the reason, never fatal to the rest.
 *
 * DESIGN
 * Files and a class, so in the file layer: it reads only the class
 * directory, and writes only the CSV file it is given and the class's
 * feedback directory. Text from the files is kept as it is here; the
 * front end makes it visible before it reaches a terminal.
 */
#ifndef SAVE_GRADE_H
#define SAVE_GRADE_H

#include <stddef.h>
#include <time.h>

#include "../engine/session.h"
#include "../engine/util.h"
#include "class.h"

/* Two values of a reading are the same when they differ by at most this
 * fraction of the larger (or are both NaN). */
#define GRADE_REL_EQ 1e-12
/* The largest submission read: that of session_load. */
#define GRADE_MAX_FILE (256L << 20)
/* The feedback texts, one a student: DIR/feedback/LOGIN.txt (0700, the
 * instructor's: handed back as the instructor chooses). */
#define GRADE_FEEDBACK "feedback"

typedef struct grade_answer {
	const char *name;       /* the bench's */
	int given;              /* the student gave it (the last value counts) */
	double value;
	int has_truth, has_own; /* 0: none, and why says so */
	double truth, own;
	char *truth_why, *own_why;
	int within;             /* |value - truth| within the bench's tolerance */
	int consistent;         /* |value - own| within it */
	int mark;               /* within, and the submission not altered */
} grade_answer;

typedef struct grade_sub {
	char *file;   /* its name in the drop box */
	char *login;  /* from the file's login line */
	const lab_ops *lab;
	struct timespec ctime; /* when it landed: no student can set it back */
	int late;     /* ctime after the class's due date */
	int altered;
	char *why;    /* altered: every reason found, "; " between them */
	int counts;   /* the latest of its login's on its bench */
	size_t nanswers; /* lab->nanswers */
	grade_answer answers[LAB_MAX_ANSWERS];
	double seconds; /* the check and the replay took */
} grade_sub;

typedef struct grade_reject {
	char *file;
	char *why;
} grade_reject;

typedef struct grade_student {
	char *login;
	int on_roster;
} grade_student;

typedef struct gradebook {
	const class_conf *cls; /* not owned */
	time_t when;           /* graded at */
	size_t nsubs;          /* by login, then bench, then ctime */
	grade_sub *subs;
	size_t nrejects;
	grade_reject *rejects;
	size_t nstudents;      /* the roster in its order, then others sorted */
	grade_student *students;
	size_t nbenches;       /* the class's benches, in its order */
	const lab_ops *benches[32];
} gradebook;

/* Called before each file is checked (done of total so far) and once at
 * the end with done == total: a front end's progress line. May be NULL. */
typedef void (*grade_progress_fn)(size_t done, size_t total, const char *file);

/* Checks and judges every file in c's drop box. NULL and *cause only when
 * the drop box cannot be read; every file's trouble is in the book. */
gradebook *grade_class(const class_conf *c, grade_progress_fn progress, char **cause);
void gradebook_free(gradebook *g);

/* Checks and judges one file, path, named name in the drop box: 0 with *sub
 * filled (free it with grade_sub_clear), or -1 with *why: rejected. */
int grade_file(const class_conf *c, const char *path, const char *name, grade_sub *sub,
	       char **why);
void grade_sub_clear(grade_sub *sub);

/* The submission that counts for login on lab, or NULL. */
const grade_sub *grade_counted(const gradebook *g, const char *login, const lab_ops *lab);

/* The gradebook as one CSV table (RFC 4180): a header, then a row per
 * student - login, then for each of the class's benches the file that
 * counts, each answer's value and mark, late and altered; at the end the
 * marks and how many there are to get. */
void grade_csv(const gradebook *g, strbuf *out);
/* One JSON object: class, submissions (every file that is a session of
 * the class, with login, lab, file, altered, late, answers: name, value,
 * truth, own, mark, consistent; why when altered, counts), rejected (file,
 * why) and missing (the roster's logins with no submission). */
void grade_json(const gradebook *g, strbuf *out);
/* A table for the instructor: a line a student, then what was altered,
 * rejected and late. Text from the files as it is: make it visible. */
void grade_text(const gradebook *g, strbuf *out);
/* The feedback for one student. reveal: the truth and the signed error
 * are given (after the due date); otherwise only the mark and how far off
 * in multiples of the tolerance, which gives no truth away. */
void grade_feedback(const gradebook *g, const char *login, int reveal, strbuf *out);
/* Writes every student's feedback into c's GRADE_FEEDBACK directory,
 * atomically, revealing once the due date is past: how many, or -1. */
int grade_write_feedback(const gradebook *g, char **cause);

#endif
