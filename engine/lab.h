/*
 * engine/lab.h - the one interface every bench implements, and the helpers
 * every bench shares for its parameters and scopes (engine/lab.c).
 *
 * The interface belongs to the layer that runs models: the runner
 * (bench.c, thread.c) drives any lab through this table and knows none of
 * them by name; the benches in labs/ implement it from above.
 *
 * A bench is a const lab_ops table (see labs/free.c). It says what the
 * apparatus has - parameters, actions, readouts, scopes, a lab sheet - and
 * supplies the model behind it: create/destroy, set, act, advance, read,
 * record, view and analyze. Labs never draw: the TUI, the line-mode shell and
 * batch runs all go through this table, so every bench works in all three.
 *
 * Time is counted in ticks of LAB_DT (1 ms). The engine calls advance() with
 * a number of ticks and applies commands between calls, so a result depends
 * only on the commands, the tick at which each took effect, and the seed:
 * never on how the engine chose to chop time into advance() calls. A model
 * keeps that promise by integrating on a grid of its own (engine/ode.h) and
 * by drawing random numbers only from its own seeded generator.
 */
#ifndef ENG_LAB_H
#define ENG_LAB_H

#include <stddef.h>

#include "reading.h"
#include "util.h"

#define LAB_DT 0.001
#define LAB_TICKS_PER_S 1000L

enum lab_param_kind {
	LAB_REAL,   /* a number in [min, max] */
	LAB_SWITCH, /* 0 or 1 */
	LAB_CHOICE  /* an index into choices; typed by name */
};

typedef struct lab_param {
	const char *name;
	const char *unit; /* "" when dimensionless */
	double min, max, def;
	enum lab_param_kind kind;
	const char *const *choices; /* LAB_CHOICE only, NULL-terminated */
	const char *help;
} lab_param;

typedef struct lab_action {
	const char *name;
	const char *usage; /* the arguments, "MM" or "on|off" */
	int min_args, max_args;
	const char *help;
	/* 1: it runs at once, even while an action is under way (busy): it
	 * stops or steers that action, and the lab refuses what it cannot do
	 * then. 0: on the screen it waits behind the action, as typed. */
	int now;
} lab_action;

/* How an instrument on the bench's schematic shows a readout. The screen
 * draws every face the same way (tui/canvas.h) from what the readout says
 * of it; a bench's drawing only says where it goes. */
enum lab_face {
	LAB_FACE_NONE,    /* only in the row of readouts */
	LAB_FACE_POINTER, /* a pointer over a scale from 0 to full scale, with a
			   * stop just past it */
	LAB_FACE_DIGITS   /* a digital display */
};

/* A readout: a number in the row under the schematic, and an instrument's
 * face on it when face says so. */
typedef struct lab_readout {
	const char *name;
	const char *unit;
	const char *format; /* printf format for the value, "%+.2f" */
	const char *help;
	enum lab_face face;
	/* POINTER: the scale's end, in unit; 0 for a meter with switched
	 * ranges, whose full scale is the range it is on (the drawing passes
	 * it). DIGITS: the largest value the display shows, which sets how
	 * many digits it has (99999: five). */
	double full_scale;
	/* What the face is labelled: over a display ("tachometer"), or before
	 * the reading on a meter's rim ("W ="). NULL: the readout's name. A
	 * meter with switched ranges shows its range there instead. */
	const char *legend;
} lab_readout;

/*
 * The runner's arrays are fixed, so that a view is a plain value the engine
 * thread copies whole to the screen without allocating: a bench has at most
 * LAB_MAX_PARAMS parameters, LAB_MAX_READOUTS readouts and LAB_MAX_SCOPES
 * scopes. A bench gives its lab_ops the sizes of its tables through
 * LAB_COUNT and LAB_FIT, which refuse at build time a bench that outgrows
 * them: nothing is ever cut short at run time. Raise a ceiling here when a
 * bench needs more (the modal rig's 30 parameters, the servo's four
 * recorder channels fit).
 */
#define LAB_MAX_PARAMS 48
#define LAB_MAX_READOUTS 16
#define LAB_MAX_SCOPES 4

/* 0, or a build error saying msg when cond (a constant) is false: a static
 * assertion that can stand inside an initialiser. */
#define LAB_ZERO_UNLESS(cond, msg) (0 * sizeof(struct { _Static_assert(cond, msg); char c; }))
/* n, where n (a constant) must not be more than max. */
#define LAB_FIT(n, max) ((size_t)(n) + LAB_ZERO_UNLESS((n) <= (max), #n " is more than " #max))
/* The entries of table (an array whose size is known here), which must not
 * be more than max: .nparams = LAB_COUNT(free_params, LAB_MAX_PARAMS). */
#define LAB_COUNT(table, max)                      \
	(sizeof(table) / sizeof((table)[0]) +      \
	 LAB_ZERO_UNLESS(sizeof(table) / sizeof((table)[0]) <= (max), \
			 #table " has more entries than " #max))

/*
 * A scope is any instrument that draws y against x: a drum of paper, a CRO,
 * a chart recorder. The lab keeps it as bins of minimum and maximum so that a
 * dense trace reads as the band a pen leaves on paper, at any screen width.
 */
#define LAB_SCOPE_BINS 320
typedef struct lab_scope {
	const char *title;
	const char *xunit, *yunit;
	double xspan;      /* x covered by all the bins */
	double ymin, ymax; /* full-scale of the display */
	int y_up;          /* 1: larger y higher on the screen (a CRO); 0: lower (a
			    * drum, where a pull-down is positive) */
	size_t nbins;      /* <= LAB_SCOPE_BINS */
	size_t head;       /* bin being written now; nbins when the pen is up */
	unsigned char used[LAB_SCOPE_BINS];
	float lo[LAB_SCOPE_BINS], hi[LAB_SCOPE_BINS];
	/* A second trace over the first, in a pen of its own: a model's over
	 * the record it is fitted to. Kept as bands too, over_used[bin] 0
	 * where it has none; over_title names it on the label row (NULL: the
	 * scope has no second trace). */
	const char *over_title;
	unsigned char over_used[LAB_SCOPE_BINS];
	float over_lo[LAB_SCOPE_BINS], over_hi[LAB_SCOPE_BINS];
} lab_scope;

/*
 * What a bench's schematic is drawn from: a struct of the lab's own,
 * declared in its header (labs/NAME.h: free_art) beside what each field
 * means, filled by its view() and read by its drawing (tui/NAME_art.c). The
 * view keeps it as bytes, so that it stays a plain value of fixed size that
 * the engine thread copies whole; lab_art_put and lab_art_get copy the
 * struct in and out, and refuse at build time one larger than LAB_ART_MAX.
 */
#define LAB_ART_MAX 512
typedef struct lab_art {
	size_t size; /* sizeof the struct put, 0 for none */
	union {
		max_align_t align;
		unsigned char bytes[LAB_ART_MAX];
	} u;
} lab_art;

/* Everything the screen needs of a model at one instant. */
typedef struct lab_view {
	double readouts[LAB_MAX_READOUTS]; /* lab_ops.nreadouts of them */
	lab_scope scopes[LAB_MAX_SCOPES];  /* lab_ops.nscopes of them */
	lab_art art;                       /* the schematic's struct */
	char status[160];                  /* one line on what the bench is doing */
} lab_view;

/* Puts the lab's struct *p into view v. p may be a compound literal,
 * lab_art_put(v, &(free_art){ .tip = ... }): the macro takes it whole. */
#define lab_art_put(v, ...)                                                                  \
	lab_art_copy_in(&(v)->art, (__VA_ARGS__),                                              \
			sizeof *(__VA_ARGS__) +                                                    \
				LAB_ZERO_UNLESS(sizeof *(__VA_ARGS__) <= LAB_ART_MAX,              \
						"the schematic's struct is larger than LAB_ART_MAX"))
/* Takes it out of v into *p: 0, or -1 with *p zeroed when v holds none of
 * that size (a view of another bench, or of one that puts none). */
#define lab_art_get(v, p)                                                                    \
	lab_art_copy_out(&(v)->art, (p),                                                       \
			 sizeof *(p) + LAB_ZERO_UNLESS(sizeof *(p) <= LAB_ART_MAX,                 \
						       "the schematic's struct is larger than LAB_ART_MAX"))
void lab_art_copy_in(lab_art *a, const void *p, size_t size);
int lab_art_copy_out(const lab_art *a, void *p, size_t size);

/*
 * A peak or trough of a recorded trace, as a student marks it on the paper
 * with a rule: where it lies, and the cycle it belongs to. The `peaks`
 * command lists them, the paper view marks them and the analysis reads its
 * amplitudes from them, so all three see the same peaks.
 */
typedef struct lab_peak {
	size_t row;  /* the trace row nearest the extreme */
	double x, y; /* along the trace and the extreme, in the scope's units */
	int sign;    /* +1 a peak (largest y), -1 a trough */
	int cycle;   /* from 1 at the first peak; a peak and the trough after
		      * it share one, so a trough before the first peak is in
		      * cycle 0. A cycle whose peak or trough was not read is
		      * skipped in the numbering, not closed up. */
} lab_peak;

/*
 * What a student reads a bench's recorded traces with, for the `peaks`
 * command: the unit of x and y along a trace, the rule's resolution in it
 * (values are listed to it, as read), and what to do to get a trace to
 * read. A bench with peaks gives one.
 */
typedef struct lab_rule {
	const char *unit; /* "mm" */
	double step;      /* the resolution, in unit: 0.1 */
	const char *how;  /* "release MM, let the drum turn, then record" */
} lab_rule;

typedef struct lab_model lab_model; /* each lab defines its own */
struct eng_session;

/*
 * A rig of one's own. In a class (benchtop-class(7)) every student's bench
 * differs a little from the next one's, so that each measures numbers of
 * their own: a bench names here the hidden values of its apparatus that
 * vary, and by how much. Each is a factor on the value the model uses,
 * 1 + d with d drawn in [-spread, spread] from the student's rig number
 * (engine/rig.h). What the student sees and sets (params, the labels on
 * the apparatus) is the nominal value; the factor is never shown.
 * Outside a class every factor is 1 and nothing changes.
 */
#define LAB_MAX_VARY 16
typedef struct lab_vary {
	const char *name;  /* "K", "oil_tellus": what a pin in the class names */
	double spread;     /* the largest |d|, a fraction: 0.08 */
	const char *help;  /* "the spring's rate against its label" */
} lab_vary;

/*
 * A result a student reports with `answer NAME VALUE`, and how a grader
 * judges it: against the truth of the student's own rig, and against what
 * the student's own readings give through the bench's analysis.
 */
#define LAB_MAX_ANSWERS 16
typedef struct lab_answer {
	const char *name; /* "zeta" */
	const char *unit; /* "" when dimensionless */
	const char *help; /* what it is, and on which set-up: the sheet's words */
	/* A mark for a value within tol of the truth: |value - truth| <=
	 * tol * |truth| + tol_abs. */
	double tol, tol_abs;
	/* The true value on the rig whose factors are factor[] (lab_ops.nvary
	 * of them), for session s (its initial parameters say the set-up the
	 * student started from). -1 and *cause when there is none. */
	int (*truth)(const double *factor, const struct eng_session *s, double *value,
		     char **cause);
	/* What s's own readings give, by the bench's analysis. -1 and *cause
	 * when they give none (the readings it needs were not taken). */
	int (*own)(const struct eng_session *s, double *value, char **cause);
} lab_answer;

typedef struct lab_ops {
	const char *id;
	const char *title;
	int ready; /* 0: listed in the chooser as coming, nothing else works */

	/* The tables, each sized by LAB_COUNT (or LAB_FIT) against its ceiling. */
	const lab_param *params;
	size_t nparams;
	const lab_action *actions;
	size_t nactions;
	const lab_readout *readouts;
	size_t nreadouts;
	size_t nscopes; /* the scopes view() fills, lab_view.scopes[0 ..] */
	const char *sheet; /* the lab sheet: objective, procedure, analysis */

	/* params holds nparams values, already in range. NULL on failure. */
	lab_model *(*create)(const double *params, unsigned long seed);
	void (*destroy)(lab_model *m);
	/* A checked value for parameter i; the lab may still refuse it for the
	 * state the bench is in (returns -1 and sets *cause). */
	int (*set)(lab_model *m, size_t i, double value, char **cause);
	/* Runs action i. Whatever it has to say goes to out. */
	int (*act)(lab_model *m, size_t i, int argc, char **argv, strbuf *out, char **cause);
	/* Integrates the model by ticks. -1 with *cause if the model diverged. */
	int (*advance)(lab_model *m, long ticks, char **cause);
	/* The value of parameter i now, where the lab itself changes one (an
	 * oil sets the damper's coefficient). May be NULL. */
	double (*get)(const lab_model *m, size_t i);
	/* Nonzero while an action is still under way (a trim, a sweep); scripts
	 * wait for it before their next command. May be NULL. */
	int (*busy)(const lab_model *m);
	/* What the bench has to say of its own accord since the last call - an
	 * action that ended (a trim holding its speed, or giving up), a fuse
	 * that blew - one line each, appended to out and then forgotten. The
	 * engine asks after every command and every advance, so each front end
	 * shows them as they happen. May be NULL. */
	void (*notices)(lab_model *m, strbuf *out);
	/* A reading the bench took by itself since the last call (an
	 * analyser's sweep recording each point as it ends), made by the lab
	 * with reading_new at the tick it was taken, or NULL when there is no
	 * more. The engine adds each to the session after every advance; a
	 * replay of the action that takes them takes them again, so they are
	 * not logged. May be NULL. */
	lab_reading *(*taken)(lab_model *m);
	/* Fills a reading of every instrument now. */
	int (*record)(lab_model *m, lab_reading *r, strbuf *out, char **cause);
	/* Fills v (zeroed): its nreadouts readouts and nscopes scopes, its
	 * schematic's struct (lab_art_put) and the status line. */
	void (*view)(const lab_model *m, lab_view *v);
	/* The mechanical energy stored in what moves now, J: kinetic plus
	 * the springs'. Without input it must never grow; the tests hold
	 * every bench to that over the corners of its parameters. */
	double (*energy)(const lab_model *m);
	/* The analysis of a session's readings, as text or as one JSON object. */
	int (*analyze)(const struct eng_session *s, int json, strbuf *out, char **cause);
	/* The peaks and troughs of trace k of reading r, in order along it:
	 * up to max of them into out, and how many there are (which may be
	 * more than max). May be NULL: the bench has no trace read so. */
	size_t (*peaks)(const lab_reading *r, size_t k, lab_peak *out, size_t max);
	/* With peaks: what its traces are read with. */
	const lab_rule *rule;

	/* A class's rigs: what varies from student to student (LAB_COUNT
	 * against LAB_MAX_VARY), and rig(), which the runner calls once,
	 * right after create, with one factor for each (all 1 outside a
	 * class). The model keeps them through every set(). May be NULL and
	 * 0: every student's rig is the same. */
	const lab_vary *vary;
	size_t nvary;
	void (*rig)(lab_model *m, const double *factor);
	/* What a student reports with `answer` (LAB_COUNT against
	 * LAB_MAX_ANSWERS). May be NULL and 0. */
	const lab_answer *answers;
	size_t nanswers;
} lab_ops;

/* Writes y at x (0 .. xspan) into the scope's bins, widening the bin's band,
 * and moves the pen there. */
void lab_scope_put(lab_scope *s, double x, double y);

/* Writes y at x into the second trace's bins (the pen does not move). */
void lab_scope_over(lab_scope *s, double x, double y);

/* A scope's full scale: 1, 2 or 5 times a power of ten at or above v, and
 * at least least (a recorder's ranges). */
double lab_full_scale(double v, double least);

/* The choices of every LAB_SWITCH: "0" and "1". */
extern const char *const lab_off_on[];

/* Index of a parameter or action by name, -1 if none. */
int lab_param_index(const lab_ops *lab, const char *name);
int lab_action_index(const lab_ops *lab, const char *name);
int lab_answer_index(const lab_ops *lab, const char *name);
/* Checks and converts text for parameter i: a number in range, 0/1 for a
 * switch, a choice by name. On error *cause names what would be accepted. */
int lab_param_parse(const lab_param *p, const char *text, double *value, char **cause);
/* Writes a value as the user types it ("tellus", "2000"), in the fewest
 * digits that read back as exactly that value: the log spells values so. */
void lab_param_format(const lab_param *p, double value, strbuf *out);

#endif
