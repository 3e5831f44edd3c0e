/*
 * saves/class.h - a class: a directory an instructor makes with `benchtop
 * class init`, which students' benchtops join (benchtop-class(7)).
 *
 *   DIR/            2750, the students' group: only they (and the
 *                   instructor) may enter the class
 *   DIR/class.conf  the class's name, its random key, its benches, the
 *                   due date and its settings (0640: the students' group
 *                   reads it, for their benchtop draws their rig from it)
 *   DIR/roster      the logins expected, one a line (optional)
 *   DIR/pins        LOGIN LAB NAME FACTOR lines: a student's rig value
 *                   pinned by the instructor, which wins over the draw
 *   DIR/submit/     the drop box, 3733 in the instructor's own group: the
 *                   students (others to it) may add files, but not list,
 *                   read, replace or remove them; each file inherits the
 *                   instructor's group and is 0640
 *   DIR/live/       what each student's benchtop is doing: as the drop box
 *                   (nothing in it is secret, but none of it is a
 *                   neighbour's business either)
 *
 * A rig number is HMAC-SHA256 of the student's login under the class's key,
 * cut to RIG_ID_LEN hex digits (engine/session.h): it names one student's
 * rig and gives nothing of the key, or of another's rig, away.
 *
 * DESIGN
 * The class is files, so it is in the file layer: it may include engine/
 * and labs/, never tui/ or cli/. It reads and writes only inside the class
 * directory it is given.
 */
#ifndef SAVE_CLASS_H
#define SAVE_CLASS_H

#include <time.h>

#include "../engine/bench.h"
#include "../engine/session.h"
#include "../engine/util.h"

#define CLASS_CONF "class.conf"
#define CLASS_ROSTER "roster"
#define CLASS_PINS "pins"
#define CLASS_DROP "submit"
#define CLASS_LIVE "live"
/* A file an instructor installs that names the class every benchtop on the
 * machine joins by default (one line: the class directory). */
#define CLASS_SYSTEM_DEFAULT "/etc/benchtop/class"
#define CLASS_KEY_BYTES 32
/* The longest login (or kiosk name) a class takes. */
#define CLASS_LOGIN_MAX 32

typedef struct class_conf {
	char *dir; /* as found, absolute */
	char *name;
	unsigned char key[CLASS_KEY_BYTES];
	char *benches;      /* the bench ids students may open, space-separated */
	time_t due;         /* 0: no due date */
	int hide_analysis;  /* 1: a student's analysis opens once submitted */
	int kiosk;          /* 1: every benchtop in the class runs as --kiosk */
} class_conf;

/* What `benchtop class init` was given. */
typedef struct class_init_opts {
	const char *dir;
	const char *name;   /* NULL: the directory's last name */
	const char *roster; /* a file of logins, or NULL */
	const char *due;    /* "YYYY-MM-DD" (its end) or "YYYY-MM-DD HH:MM", local */
	const char *group;  /* the students' group, or NULL: say what to do */
	const char *benches; /* NULL: every bench built */
	int hide_analysis;
	int kiosk;
} class_init_opts;

/* Makes the class directory (or brings an existing class's settings up to
 * opts, keeping its key, its drop box and its pins). Refuses a directory
 * that holds anything and is not a class. What it did, and what the
 * instructor should do next, goes to out. */
int class_init(const class_init_opts *opts, strbuf *out, char **cause);
/* The class at dir. NULL and *cause when it is not one. */
class_conf *class_open(const char *dir, char **cause);
void class_free(class_conf *c);
/* Which class to join: given (from --class) first, then $BENCHTOP_CLASS,
 * then the directory CLASS_SYSTEM_DEFAULT names. NULL with *cause NULL:
 * no class. NULL with *cause: the class named cannot be opened. */
class_conf *class_find(const char *given, char **cause);

/* 0 when name is a login a class takes: 1 to CLASS_LOGIN_MAX letters,
 * digits, '.', '_' or '-', starting with a letter or a digit. */
int class_login_valid(const char *name);
/* This user's login, from the password file (never the environment,
 * which a student sets). NULL and *cause when there is none. */
char *class_login(char **cause);
/* The logins of DIR/roster, in its order, NULL-terminated (*n of them);
 * NULL when the class has no roster, or one that cannot be read or holds
 * a word that is not a login. Free with class_roster_free. */
char **class_roster(const char *class_dir, size_t *n);
void class_roster_free(char **logins);
/* 1 when login is on the class's roster, 0 when not (or the roster cannot
 * be read), -1 when the class has none. */
int class_roster_has(const char *class_dir, const char *login);
/* 1 when the class has lab among its benches. */
int class_has_lab(const class_conf *c, const char *lab_id);
/* Gives s the rig of login in class c: the rig number, its factors and
 * the instructor's pins. */
int class_rig(const class_conf *c, const char *login, eng_session *s, char **cause);
/* The rig number of login in class c, RIG_ID_LEN hex digits and a NUL. */
void class_rig_id(const class_conf *c, const char *login, char *id);
/* The due date as the instructor wrote it ("2026-12-20 17:00"), or "". */
void class_due_text(const class_conf *c, char *buf, size_t n);

/* Puts s into c's drop box as a file of its own, never over another:
 * written to a temporary name, synced, then linked to its name, which says
 * who, which bench and when, with a random part no one else can guess.
 * The receipt (the name, the time and the file's SHA-256) goes to out. */
int class_submit(const class_conf *c, const eng_session *s, strbuf *out, char **cause);

/* The SHA-256 of len bytes, as 64 hex digits and a NUL into hex. */
void class_sha256_hex(const void *data, size_t len, char *hex);

/*
 * The class a benchtop has joined, for the front ends: set once by main()
 * (class_join), read by each place that makes a bench (class_bench_new),
 * so that every bench it makes is on the student's rig.
 */
typedef struct class_member {
	class_conf *cls;
	char *login;
} class_member;
extern class_member *class_joined; /* NULL: not in a class */
/* Joins c as login (both taken); points bench_submit_hook at the class. */
void class_join(class_conf *c, char *login);
void class_leave(void);
/* A new bench for lab: on the student's rig in a class, with the class's
 * settings; bench_new outside one. */
eng_bench *class_bench_new(const lab_ops *lab, unsigned long seed, char **cause);
/* b, made otherwise, takes the class's settings when in one. */
void class_adopt(eng_bench *b);
/* bench_from_session, with the class's settings when in one. */
eng_bench *class_bench_from_session(const eng_session *s, char **cause);

#endif
