/*
 * labs/modal.h - the modal bench: nonlinear modal identification (NL-RDM)
 * of a lumped structure with a cubic spring (labs/modal.md: the physics,
 * and where every number comes from). This header holds, so far, the
 * parameters, the structure model (labs/modal_model.c: M, K and C for
 * each case, the low-level linear modes, the time integration of the
 * nonlinear structure under three shaker forces), the bench around it
 * (its files share labs/modal_bench.h), what its readings keep, the
 * schematic's data (modal_art) and the analysis.
 */
#ifndef LAB_MODAL_H
#define LAB_MODAL_H

#include <stddef.h>

#include "lab.h"

/* Order of modal_params[] (labs/modal_params.c): the contract's names. */
enum modal_param {
	MODAL_CASE,
	MODAL_M1,
	MODAL_M2,
	MODAL_M3,
	MODAL_K12,
	MODAL_K23,
	MODAL_KS,
	MODAL_CS,
	MODAL_KNL,
	MODAL_ZETA,
	MODAL_K1,
	MODAL_K2,
	MODAL_DETUNE,
	MODAL_MODES,
	MODAL_RIGID,
	MODAL_FS,
	MODAL_LEVEL,
	MODAL_SENSOR,
	MODAL_NOISE,
	MODAL_IDEAL,
	MODAL_CUBIC, /* added after the contract's 20: how the cubic acts */
	MODAL_NPARAMS
};
extern const lab_param modal_params[MODAL_NPARAMS];

/* What varies from rig to rig in a class, in the order of modal_vary[]
 * (labs/modal_class.c; labs/modal.md, "Running a class"). */
enum modal_vary_index {
	MODAL_VARY_K12,
	MODAL_VARY_K23,
	MODAL_VARY_ZETA,
	MODAL_VARY_KNL,
	MODAL_NVARY
};
extern const lab_vary modal_vary[MODAL_NVARY];

/* What a student reports, in the order of modal_answers[]. */
enum modal_answer_index { MODAL_ANS_F2, MODAL_ANS_F3, MODAL_ANS_ZETA2, MODAL_NANSWERS };
extern const lab_answer modal_answers[MODAL_NANSWERS];

struct eng_session;
/* The bench's own figures from a session's readings, on the set-up the
 * session started with: mode's frequency [Hz] and damping ratio from the
 * last low-level test on it. 0, or -1 with *cause (to free) saying what
 * readings it needs. */
int modal_own_mode(const struct eng_session *s, int mode, double *hz, double *zeta, char **cause);

/* The structures (labs/modal.md, "Model"). */
enum modal_case { MODAL_FREEFREE, MODAL_SUPPORTED, MODAL_GROUNDED, MODAL_HARMONIC };
/* What the fit does with the rigid-body (or support) mode. */
enum modal_rigid { MODAL_RB_IDENTIFY, MODAL_RB_NEGLECT, MODAL_RB_MASS, MODAL_RB_MASSSUPPORT };
enum modal_sensor { MODAL_PIEZO, MODAL_DC };
/* The cubic: the physical spring knl d^3, or the same written in modal
 * coordinates with its direct terms alone, A_r p_r^3 on each mode r, A_r =
 * knl (phi_ar - phi_br)^4 the spring's true projection, and no coupling
 * between modes (labs/modal.md, "Model"). */
enum modal_cubic { MODAL_CUBIC_SPRING, MODAL_CUBIC_MODAL };

/* The most degrees of freedom a case has (the chain's three masses), and
 * the shakers: one at each mass (the harmonic case has two masses, so its
 * third shaker has nothing to push). */
#define MODAL_MAXDOF   3
#define MODAL_NSHAKERS 3

/* A structure: M x'' + C x' + K x + f_NL(x) = F, with n degrees of
 * freedom (the first n rows and columns of the matrices; the rest 0). The
 * cubic spring's force knl d^3, d = x[nl_a] - x[nl_b] (nl_b -1: ground),
 * pushes mass nl_a back and mass nl_b on. */
typedef struct modal_struct {
	int n;
	int kase; /* enum modal_case */
	double M[MODAL_MAXDOF][MODAL_MAXDOF];
	double K[MODAL_MAXDOF][MODAL_MAXDOF];
	double C[MODAL_MAXDOF][MODAL_MAXDOF];
	double knl;
	/* N*s/m at each mass: the shakers' armatures, attached whatever they
	 * drive (ideal 0; 0 with ideal 1). Their back-EMF pushes against the
	 * mass's velocity, so the force a gauge reads, the drive less
	 * csh v, drops at a resonance; they are in the integration, not in C
	 * nor in the modes, which are the structure's own. */
	double csh[MODAL_MAXDOF];
	int nl_a, nl_b;
	/* 1 when mode 1 is the rigid-body or support mode (freefree,
	 * supported): the first flexible mode is then mode 2 */
	int rigid;
	/* C's structural part is beta times the stiffness of the structure's
	 * own springs (the supports' stiffness left out); the supports'
	 * dashpots add to it (the harmonic case adds alpha M instead, for
	 * zeta at both modes) */
	double beta;
	/* cubic modal (enum modal_cubic): the modes the nonlinearity is
	 * written on, their masses phi_r^T M phi_r and direct terms A_r */
	int cubic;
	double nphi[MODAL_MAXDOF][MODAL_MAXDOF];
	double nm[MODAL_MAXDOF], nA[MODAL_MAXDOF];
} modal_struct;

/* The low-level linear modes of (K, M), numbered from 0 here (from 1 to
 * the user) in order of frequency, the rigid-body or support mode first.
 * phi[i][r]: mass i in mode r, each column scaled so that its largest
 * |component| is +1 (on a tie, the lowest-numbered mass's); m_r = phi_r^T M
 * phi_r, k_r = omega_r^2 m_r, c_r = phi_r^T C phi_r (the diagonal of the
 * modal damping matrix; cpl its largest off-diagonal over the geometric
 * mean of the diagonals it joins, 0 when C is proportional), zeta_r =
 * c_r / (2 m_r omega_r) (0 for a mode at 0 Hz). */
typedef struct modal_modes {
	int n;
	double omega[MODAL_MAXDOF]; /* rad/s */
	double freq_hz[MODAL_MAXDOF];
	double phi[MODAL_MAXDOF][MODAL_MAXDOF];
	double m[MODAL_MAXDOF], k[MODAL_MAXDOF], c[MODAL_MAXDOF], zeta[MODAL_MAXDOF];
	double cpl;
} modal_modes;

/* M, K and C for params (MODAL_NPARAMS values, in range). 0, or -1 with
 * *cause (to free) if the eigen-solution fails. */
int modal_struct_build(const double *params, modal_struct *s, char **cause);
/* The modes of s (gsl_eigen_gensymmv). 0, or -1 with *cause (to free). */
int modal_modes_solve(const modal_struct *s, modal_modes *md, char **cause);

/* The signals at one tick, per mass i < n: displacement, velocity,
 * acceleration, and the shaker's force on it. */
typedef struct modal_signals {
	long tick;
	int n;
	double x[MODAL_MAXDOF], v[MODAL_MAXDOF], a[MODAL_MAXDOF]; /* m, m/s, m/s^2 */
	double f[MODAL_MAXDOF];                                   /* N */
} modal_signals;

typedef struct modal_model modal_model;
typedef void modal_tick_fn(void *ctx, const modal_signals *s);

/* params: MODAL_NPARAMS values, in range. The structure starts at rest
 * with the shakers off. NULL if it cannot be built or the driver cannot
 * start. */
modal_model *modal_model_new(const double *params);
void modal_model_free(modal_model *m);
/* A checked value for parameter i, taking effect at the current tick; a
 * structural one rebuilds M, K, C and the modes (the state is kept; a
 * change to the harmonic case's two masses drops mass 3's). Refused (-1,
 * *cause; nothing changed) out of range or if the model cannot run so. */
int modal_model_set(modal_model *m, size_t i, double value, char **cause);
double modal_model_get(const modal_model *m, size_t i);
/* A class's rig: factor[MODAL_NVARY] (labs/modal_class.c) multiplies the
 * labels the structure is built from from now on, and through every set
 * after; params and get still show the labels. 0, or -1 with *cause and
 * the rig as it was. */
int modal_model_rig(modal_model *m, const double *factor, char **cause);
/* out[MODAL_NPARAMS]: the values the rig's structure has for labels p. */
void modal_rig_params(const double *p, const double *factor, double *out);
const modal_struct *modal_model_structure(const modal_model *m);
const modal_modes *modal_model_modes(const modal_model *m);

/* Shaker s (0 .. n-1, at mass s+1): from now on its force is amp sin(2 pi
 * hz t + phase) [N; t the session time, s] plus its record (below). hz 0
 * or amp 0 turns the sine off. */
int modal_model_sine(modal_model *m, int s, double hz, double amp, double phase, char **cause);
/* Shaker s's record: n forces [N] at rate [Hz], from now on, linear
 * between samples and 0 after the last (copied). n 0 clears it. */
int modal_model_record(modal_model *m, int s, const double *f, size_t n, double rate, char **cause);
/* Every shaker's sine and record off, from now on. */
int modal_model_shakers_off(modal_model *m, char **cause);
/* The state from now on: x [m], v [m/s] for each of the n masses. */
int modal_model_set_state(modal_model *m, const double *x, const double *v, char **cause);

/* Integrates ticks further, calling the tick hook for each. -1 with *cause
 * (to free) if the model diverged. */
int modal_model_advance(modal_model *m, long ticks, char **cause);
void modal_model_on_tick(modal_model *m, modal_tick_fn *fn, void *ctx);
void modal_model_signals(const modal_model *m, modal_signals *s);
long modal_model_tick(const modal_model *m);
/* Kinetic plus elastic energy, the cubic spring's knl d^4 / 4 with it (cubic
 * modal: sum A_r p_r^4 / 4), J. */
double modal_model_energy(const modal_model *m);
/* Steps taken by the driver, for make bench. */
unsigned long modal_model_steps(const modal_model *m);

/* ---- The bench around the model (labs/modal_lab.c and modal_bench.h) ---- */

extern const lab_ops lab_modal;
/* The lab sheet (labs/modal_sheet.c): lab_ops.sheet. */
extern const char modal_sheet[];

/* Actions: the index of each in modal_actions[], which modal_act switches
 * on. */
enum modal_action {
	MODAL_ACT_RANDOM,
	MODAL_ACT_STEPPED,
	MODAL_ACT_APPROPRIATE,
	MODAL_ACT_BURST,
	MODAL_ACT_SHAKE,
	MODAL_ACT_VALIDATE,
	MODAL_ACT_STOP,
	MODAL_NACTIONS
};

/* Readouts, in the order of modal_readouts[]. */
enum modal_readout {
	MODAL_RO_F1, /* N, each force gauge */
	MODAL_RO_F2,
	MODAL_RO_F3,
	MODAL_RO_A1, /* m/s^2, each accelerometer */
	MODAL_RO_A2,
	MODAL_RO_A3,
	MODAL_RO_AVG,  /* the low-level test's averages done so far */
	MODAL_RO_COH,  /* the last low-level test's least mean coherence */
	MODAL_RO_LEFT, /* s of the task under way left */
	MODAL_NREADOUTS
};

/* The scopes: the time histories. */
enum modal_scope { MODAL_SC_FORCE, MODAL_SC_X1, MODAL_SC_X2, MODAL_SC_X3, MODAL_NSCOPES };

/* The bench's limits and the instruments (labs/modal.md, "Constants"). */
#define MODAL_TEST_MAX_S 2048.0 /* s: the longest test, burst or decay */
#define MODAL_SEGMENTS   4      /* a random test is cut into this many records, each */
#define MODAL_OVERLAP    0.5    /* Hann-windowed, overlapping by half: 7 averages */
#define MODAL_STROKE     0.025  /* m: a shaker's stroke, either way */
#define MODAL_SHAKER_HZ  3.0    /* Hz: below it a shaker's force falls as f^2 */
#define MODAL_PIEZO_HZ   1.0    /* Hz: a piezo accelerometer's high-pass */
#define MODAL_NOISE_A    1e-4   /* m/s^2 rms: the accelerometers' noise floor */
#define MODAL_NOISE_F    1e-4   /* N rms: the force gauges' */
#define MODAL_LSB_A      1e-5   /* m/s^2: an accelerometer's ADC step */
#define MODAL_LSB_F      1e-5   /* N: a force gauge's */
#define MODAL_SHAKER_C   0.02   /* N*s/m: a shaker's armature, against its mass's velocity */

/*
 * A reading keeps, every kind (numbers unless marked word):
 *   every real and switch parameter under its own name; words case, rigid,
 *   sensor; word kind: "lowlevel", "burst", "validate" or "state" (what
 *   the last test gave, or none).
 * kind lowlevel (record after random or stepped) adds:
 *   word excitation (random, stepped); test_level (N rms a shaker),
 *   test_s, nseg (averages), df_hz (line spacing), modes_found,
 *   modes_listed (the structure's modes: a mode not found, the support
 *   mode, has no fields and the others keep their numbers); for each
 *   mode r found, from 1: mode<r>_hz, mode<r>_zeta, mode<r>_m (kg, shape
 *   largest +1), mode<r>_phi<i> (i = 1..masses), mode<r>_force<i> (the
 *   appropriated force, largest +1), mode<r>_lines (half-power band over
 *   the line spacing); coh_min (the least mean multiple coherence of an
 *   output over the modes' bands);
 *   trace "frf": freq_hz, then H<o><i>_re, H<o><i>_im for each output o
 *   and input i (1-based), then coh<o>: accelerance m/s^2/N, H1;
 *   trace "mmif": freq_hz, mmif<j> (j = 1..inputs, ascending).
 * kind burst (record after burst) adds:
 *   mode (1-based), burst_hz, burst_level, burst_s, force<i>, clipped
 *   (0/1), stroke_mm (the largest |x| of a mass during the burst), decay_s;
 *   modes_kept; and the fit of every mode q (1-based) that has a decay,
 *   under the bench's modes and rigid now, each mode's equation fitted
 *   from all the decays recorded: fit<q>_ok (0/1), word fit<q>_why when 0
 *   (not kept, neglected, not identifiable) or when substituted;
 *   fit<q>_m, fit<q>_c, fit<q>_k, fit<q>_residual (N rms), fit<q>_rel,
 *   fit<q>_nterms, fit<q>_term<j>_coef and word fit<q>_term<j> ("p2^3")
 *   for j from 1; word fit<q>_dropped when terms were found singular and
 *   dropped; fit<q>_mass_poor 1 when the low-level test flagged the mode
 *   poorly determined (its lines under 2): the fit rests on its mass. A
 *   rigid mode by mass substitution has fit<q>_ok 1, no terms, and
 *   fit<q>_why saying so;
 *   trace "decay": t_s, f<i>, a<i> as sampled.
 * kind validate (record after validate) adds:
 *   val_s, val_level, frf_error, time_error (relative rms; left out, and
 *   word time_error_na said, when the identified model diverges), modes_kept,
 *   word val_rigid (the rigid treatment the model was made under: the
 *   parameter word rigid may have changed since);
 *   trace "validate": freq_hz, then meas<o><i>, model<o><i> (|accelerance|)
 *   for the driving points o = i.
 */

/* What the schematic (tui/modal_art.c) is drawn from, in lab_view.art. */
typedef struct modal_art {
	int kase;                 /* enum modal_case */
	int n;                    /* masses */
	double x[MODAL_MAXDOF];   /* m: each mass's displacement now */
	double f[MODAL_MAXDOF];   /* N: each shaker's force now */
	int driven[MODAL_MAXDOF]; /* 1: the shaker is driving (a test, a burst, by hand) */
	int task;                 /* what the bench is doing: 0 none, 1 random, 2
				   * stepped, 3 burst (forcing), 4 decay, 5 validate */
	double done;              /* fraction of it done */
	int avg_done, avg_total;  /* random: the averages done of the whole */
	int modes_found;          /* the last low-level test's */
	double coh_min;           /* its least mean coherence, 0 none */
	int clipped;              /* a shaker is at its stroke */
	/* m: the displacement the drawing moves a mass its full room for (1,
	 * 2 or 5 times a power of ten at or above the largest |x| of the last
	 * MODAL_VIEW_N samples), so that motion shows and stays in the box */
	double x_fs;
	double hz[MODAL_MAXDOF]; /* Hz: what drives each shaker (0 random, off) */
	double left_s;           /* s: the task under way has left */
	int mode;                /* burst: the mode, 1-based */
	double burst_hz;         /* burst: its frequency */
} modal_art;

/* The analysis of a session's readings (labs/modal_analysis.c): the modal
 * table, the MMIF, the fits, the FRF overlays and the seed's findings, as
 * text or as the JSON. lab_ops.analyze. */
struct eng_session;
int modal_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

#endif
