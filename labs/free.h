/*
 * labs/free.h - what the free-vibration bench shares with the rest of the
 * program: its ops table, the order of its parameter table, and what it
 * hands the TUI's schematic (free_art, in lab_view.art).
 */
#ifndef LAB_FREE_H
#define LAB_FREE_H

#include "lab.h"

extern const lab_ops lab_free;

/* Order of free_params[] (labs/free_params.c). */
enum free_param {
	FREE_K,
	FREE_A,
	FREE_B,
	FREE_M,
	FREE_L,
	FREE_MBAR,
	FREE_MSTYLUS,
	FREE_MSPRING,
	FREE_C,
	FREE_TF,
	FREE_DRUM,
	FREE_NOISE,
	FREE_IDEAL,
	FREE_NPARAMS
};
extern const lab_param free_params[FREE_NPARAMS];

/* What varies from rig to rig in a class, in the order of free_vary[]
 * (labs/free_class.c). */
enum free_vary_index { FREE_VARY_K, FREE_VARY_C, FREE_VARY_TF, FREE_NVARY };
extern const lab_vary free_vary[FREE_NVARY];
/* What a student reports (labs/free_class.c). */
enum free_answer_index { FREE_ANS_K, FREE_ANS_WN, FREE_ANS_NU, FREE_NANSWERS };
extern const lab_answer free_answers[FREE_NANSWERS];
struct eng_session;
/* The spring's stiffness, N/m, from the spring test's readings as the
 * analysis fits it (labs/free_analysis.c): -1 and *cause without two. */
int free_spring_rate(const struct eng_session *s, double *K, char **cause);
/* The measured natural frequency, rad/s, and the damping ratio nu of the
 * last readable trace taken with added mass M, as the analysis works them
 * out (labs/free_analysis.c): -1 and *cause without one. */
int free_case_values(const struct eng_session *s, double M, double *wn, double *nu,
		     char **cause);
/* The coefficients of the bar's equation of motion (labs/free.md, "Model")
 * at parameters p, for the bar seed draws and the class factors (1 outside
 * one): I th'' + c th' + cq th' |th'| + tf s + ka2 th = 0. */
typedef struct free_terms {
	double I, ka2, c, tf, cq;
} free_terms;
void free_terms_of(const double *p, unsigned long seed, const double *factor, free_terms *t);
extern const char free_sheet[];

/* Actions: the index of each in free_actions[], which free_act switches on. */
enum free_action { FREE_ACT_RELEASE, FREE_ACT_HANG, FREE_NACTIONS };

/* Readouts, in the order of free_readouts[]. */
enum free_readout { FREE_RO_T, FREE_RO_TIP, FREE_RO_DRUM, FREE_RO_PAPER, FREE_RO_LOAD, FREE_RO_EXT };
/* Scopes, in lab_view.scopes[]: the drum's paper. */
enum free_scope { FREE_SCOPE_DRUM, FREE_NSCOPES };

/* What the schematic (tui/free_art.c) is drawn from, in lab_view.art. */
typedef struct free_art {
	double tip;      /* tip displacement now, mm (down positive) */
	double swing;    /* recent peak |tip|, mm: what the eye sees as a blur */
	double freq;     /* damped natural frequency, Hz */
	double a;        /* spring position / L */
	double b;        /* added-mass position / L */
	double m;        /* added mass, kg */
	double drum_pos; /* paper position under the stylus, mm, 0..300 */
	double load;     /* weight on the spring-test hanger, kg */
	double ext;      /* its extension on the scale, mm */
	int burning;     /* 1 while the stylus writes */
	int stuck;       /* 1 when friction holds the bar still */
} free_art;

/* Paper on the drum: one revolution. */
#define FREE_PAPER_MM 300.0

#endif
