/*
 * labs/modal_bench.h - what the modal bench's own files share: the bench's
 * state behind lab_model, the acquisition every test samples through, and
 * the pieces each file lends the others. Not for use outside the bench: the
 * rest of the program sees lab_modal alone.
 *
 * The files, from the bottom up:
 *   labs/modal_bench.c     lines for the front end, the parameters every
 *                          reading keeps, numbers from words, the
 *                          instruments (shaker stroke, accelerometers,
 *                          anti-alias filter (labs/modal_antialias.h, a
 *                          pure library like modal_frf.h), noise, ADC)
 *                          and the acquisition buffer
 *   labs/modal_lowlevel.c  the random test: the FRF matrix by H1, the MMIF,
 *                          the modes; appropriate; the low-level reading
 *   labs/modal_stepped.c   the stepped-sine test
 *   labs/modal_rigid.c     the lowest mode: the free-free rigid mode from the
 *                          mass line, the support mode from the zoom
 *   labs/modal_decay.c     burst and the decay it leaves; the NL-RDM fit of
 *                          each mode from its decay (labs/modal_fit.h)
 *   labs/modal_validate.c  validate: the identified model against the
 *                          structure under a new excitation
 *   labs/modal_view.c      the screen's view
 *   labs/modal_lab.c       the lab_ops: dispatch, advance, record
 * Each file includes this header and nothing of the others'.
 */
#ifndef LAB_MODAL_BENCH_H
#define LAB_MODAL_BENCH_H

#include <complex.h>

#include <gsl/gsl_rng.h>

#include "modal.h"
#include "modal_antialias.h"
#include "modal_fit.h"
#include "modal_frf.h"

/* What the bench is doing: each takes simulated time, and the bench is
 * busy until it ends. */
enum modal_task {
	MODAL_TASK_NONE,
	MODAL_TASK_RANDOM,   /* the low-level random test */
	MODAL_TASK_STEPPED,  /* the low-level stepped-sine test */
	MODAL_TASK_BURST,    /* an appropriated burst, then its decay */
	MODAL_TASK_VALIDATE, /* a new random excitation, for validate */
};

/* What the last task gave: what record keeps. */
enum modal_last { MODAL_LAST_NONE, MODAL_LAST_LOWLEVEL, MODAL_LAST_BURST, MODAL_LAST_VALIDATE };

/*
 * The acquisition: force gauges and accelerometers sampled at fs, through
 * the instruments (modal_bench.c), into a growing buffer. Sample k stands
 * for tick t0 + k * every and is taken lag ticks later, when the
 * anti-alias filter's output holds it: every channel alike, so that the
 * samples are stamped with the time they stand for, as an analyser that
 * knows its filter's delay stamps them. A task that must hold samples to
 * tick T runs to T + lag.
 */
typedef struct modal_acq {
	int on;
	long t0;    /* the tick sample 0 stands for */
	long every; /* ticks between samples: 1000 / fs */
	long lag;   /* ticks each sample is taken after the tick it stands for:
		     * the anti-alias filter's delay (0 with ideal 1) */
	size_t n, cap;
	int nch;                   /* channels each side: the structure's masses */
	double *f[MODAL_NSHAKERS]; /* N, as the force gauges read */
	double *a[MODAL_NSHAKERS]; /* m/s^2, as the accelerometers read */
	double peak_stroke;        /* m: the largest |x| of a driven mass */
} modal_acq;

/* The instruments' state between samples (ideal 0): each accelerometer's
 * high-pass (piezo), the analyser's anti-alias filter on every channel
 * (forces first, then accelerations), the generators of noise. */
typedef struct modal_sensors {
	double hp_y[MODAL_NSHAKERS],
	    hp_u[MODAL_NSHAKERS]; /* the high-pass's output and input a tick ago */
	int hp_live;
	aa_filter aa;
	gsl_rng *rng_noise;
} modal_sensors;

/*
 * What the low-level test found (modal_lowlevel.c): the FRF matrix, the
 * MMIF and the modes at its dips, in order of frequency. Mode r (0-based)
 * of found is what the user calls mode r + 1.
 */
typedef struct modal_found {
	int valid;
	int stepped;           /* 1: from the stepped-sine test */
	double level, seconds; /* the test's force (N rms per shaker) and length */
	long tick;             /* when it ended */
	frf_matrix frf;        /* owns its arrays (frf_free) */
	double *mmif;          /* frf.nline x frf.ni */
	int n;                 /* modes found */
	frf_mode mode[MODAL_MAXDOF];
	double m[MODAL_MAXDOF]; /* modal mass, kg, of the shape scaled largest +1 */
	/* how well mode r is determined: its half-power band 2 zeta f over the
	 * line spacing (below about 2 the damping is not resolved) */
	double lines[MODAL_MAXDOF];
} modal_found;

/* A decay, with the burst that started it (modal_decay.c). */
typedef struct modal_decay {
	int valid;
	int mode;                     /* 0-based */
	double hz, level;             /* the burst's frequency and rms force (largest shaker) */
	double seconds;               /* the burst's length asked for */
	double force[MODAL_NSHAKERS]; /* the appropriated pattern, largest +1 */
	int clipped;                  /* a shaker reached its stroke */
	long stop_tick;               /* when the shakers stopped */
	modal_acq rec;                /* the decay record, from the first sample after the stop */
	/* while it forces: each shaker's sine amplitude [N] and phase, which
	 * the stroke's limit turns down */
	double drive[MODAL_NSHAKERS], drive_phase;
} modal_decay;

/* The NL-RDM fit of one mode (modal_decay.c), under the modes and rigid
 * settings it was made with. */
typedef struct modal_fitted {
	int valid;  /* 1: fitted; 0: not (why says why) */
	int mode;   /* 0-based */
	int kept;   /* modes the fit kept */
	int rigid;  /* enum modal_rigid */
	double m;   /* the modal mass used (known) */
	mf_fit fit; /* c, k, the terms' A, residual */
	mf_term terms[MF_MAX_TERMS];
	char why[256];
	/* added by the decay's branch: the mode's fit as it was made */
	int substituted;   /* 1: the rigid mode by mass substitution, not fitted */
	char dropped[120]; /* the terms found singular and dropped, "" none */
	char still[16];    /* the modes that did not move in the decay ("2, 3"):
			    * their terms were left out */
} modal_fitted;

/* What validate found (modal_validate.c). */
typedef struct modal_valid {
	int valid;
	double seconds, level;
	double frf_error, time_error; /* time_error NAN: the model diverged */
	int diverged;                 /* added by m11-fit2: the identified model ran away */
	int kept;           /* the identified model's modes, a substituted rigid mode with them */
	int rigid;          /* enum modal_rigid it was made under */
	lab_trace *overlay; /* measured against identified FRFs: record copies it */
} modal_valid;

struct lab_model {
	modal_model *mm;
	double p[MODAL_NPARAMS];
	modal_signals sig;
	unsigned long seed;
	gsl_rng *rng_force; /* the random tests' forces */
	/* the task under way: it ends (or its next phase begins) at task_end */
	enum modal_task task;
	long task_end;
	int phase;     /* the task's own */
	double task_s; /* seconds asked for */
	double task_level;
	int task_mode;     /* burst: 0-based */
	modal_decay burst; /* the burst under way (modal_decay.c), into decay[] when it ends */
	enum modal_last last;
	modal_acq acq;
	modal_sensors sens;
	modal_found found;
	modal_decay decay[MODAL_MAXDOF]; /* the last burst of each mode */
	modal_fitted fitted[MODAL_MAXDOF];
	modal_valid val;
	/* the appropriated force of each mode (appropriate), largest +1 */
	int approp_ok[MODAL_MAXDOF];
	double approp[MODAL_MAXDOF][MODAL_NSHAKERS];
	/* a shaker driven by hand (shake): Hz and N, 0 off */
	double hand_hz[MODAL_NSHAKERS], hand_amp[MODAL_NSHAKERS];
	/* the last samples, for the screen's readouts and scopes: a ring of
	 * MODAL_VIEW_N samples at MODAL_VIEW_EVERY ticks */
	float *view_x; /* MODAL_VIEW_N x 3: displacement of each mass, m */
	float *view_f; /* forces, N */
	size_t view_head, view_n;
	strbuf said; /* lines for the front end, until it takes them */
	/* ---- low-level test (labs/modal_lowlevel.c): what the view's
	 * readouts AVG and COH need, and the stepped test's run ---- */
	size_t ll_nfft, ll_step;        /* random: a segment and its step, samples */
	size_t ll_n;                    /* random: the samples it acquires after settling */
	int ll_avg_total;               /* random: the averages the whole test makes */
	double ll_coh;                  /* the last test's least mean coherence (NAN: stepped) */
	struct stepped_run *ll_stepped; /* stepped: its grid and phasors, while it runs */
};

#define MODAL_VIEW_EVERY 10 /* ticks between the screen's samples */
#define MODAL_VIEW_N     1000

/* A mode is fitted at its MMIF dip over +- MODAL_FIT_BAND of its line,
 * MODAL_FIT_MIN lines each side at least (labs/modal_rigid.c), and a fit
 * that lands farther than that from its dip is not that dip's mode. */
#define MODAL_FIT_BAND 0.1
#define MODAL_FIT_MIN  4

/* labs/modal_bench.c */
void modal_tell(lab_model *m, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The parameters and the configuration's words, in every reading. */
void modal_put_params(const lab_model *m, lab_reading *r);
/* word as a number for what, or -1 with why. */
int modal_number(const char *what, const char *word, double *v, char **cause);
/* A mode's number (1-based word) as 0-based, refused past the structure's. */
int modal_mode_arg(const lab_model *m, const char *what, const char *word, int *r, char **cause);
/* The structure's masses (3, or 2 in the harmonic case). */
int modal_ndof(const lab_model *m);
/* Ticks between samples at the bench's fs. */
long modal_every(const lab_model *m);
/* The stroke-limited shaker (ideal 0): the force it gives for a drive of
 * 1 N at hz, as a gain and a phase lead (rad). 1, 0 with ideal 1. */
void modal_shaker_gain(const lab_model *m, double hz, double *gain, double *lead);
/* The shaker's drive filter on a record of n forces at rate (ideal 0): in
 * place. */
void modal_shaker_filter(const lab_model *m, double *f, size_t n, double rate);
/* Starts an acquisition at the next tick (a sample every modal_every
 * ticks), of the structure's channels; room for n samples to begin. */
void modal_acq_start(lab_model *m, modal_acq *a, size_t n);
void modal_acq_free(modal_acq *a);
/* Moves an acquisition's buffers into *to (which it frees first). */
void modal_acq_move(modal_acq *to, modal_acq *from);
/* The instruments at each tick: the sensors' filters, and a sample into
 * the acquisition when one falls due. */
void modal_sensors_tick(lab_model *m, const modal_signals *s);
/* Every shaker's sine and record off, and the hand-driven ones forgotten. */
int modal_shakers_off(lab_model *m, char **cause);

/* labs/modal_lowlevel.c */
int modal_act_random(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
int modal_act_stepped(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
int modal_act_appropriate(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
/* The task's boundary (task_end reached) during a low-level test. */
int modal_lowlevel_step(lab_model *m, char **cause);
/* stop during a random test: analysed on the records it has, or nothing
 * kept while it settles or with less than a record; says which. 0. */
int modal_lowlevel_stop(lab_model *m, strbuf *out);
/* The low-level test's reading. */
void modal_lowlevel_record(const lab_model *m, lab_reading *r, strbuf *out);
void modal_found_free(modal_found *f);
/* The averages done so far (during a random test), or the last test's. */
int modal_lowlevel_averages(const lab_model *m);
/* What a stepped test under way holds (destroy). */
void modal_lowlevel_free(lab_model *m);

/* labs/modal_lowlevel.c, for modal_stepped.c and modal_rigid.c */
#define MODAL_MMIF_DIP 0.5 /* an MMIF dip below this is a mode */
/* The closed-form receptance (K - w^2 M + j w C)^-1 of s at w rad/s. */
void modal_receptance(const modal_struct *s, double w, double complex X[3][3]);
/* Mode r of fd from the FRF matrix f at line k, its modal mass and lines:
 * under force (ni entries; frf_mode_under), or with NULL the MMIF's at the
 * line (frf_mode_at). 0, or -1 with *why. */
int modal_fit_mode(modal_found *fd, int r, const frf_matrix *f, size_t k, const double *force,
		   const char **why);
/* The modes of fd->frf, the support mode from the zoom z: 0, or -1. */
int modal_find_modes(lab_model *m, modal_found *fd, const frf_matrix *z, const char **why);
/* Hands a finished test to the bench (found, the appropriated forces, a
 * line saying what was found). */
void modal_publish(lab_model *m, modal_found *fd);

/* labs/modal_stepped.c: the stepped test's boundary */
int modal_stepped_step(lab_model *m);

/* labs/modal_rigid.c */
/* The free-free rigid mode from the mass line, f_lo to f_hi Hz, as mode 1. */
void modal_mass_line(modal_found *fd, const frf_matrix *f, double f_lo, double f_hi);
/* The support mode from the zoom z as mode 1, or NAN fields and a line
 * saying why it was not found. */
void modal_support_mode(lab_model *m, modal_found *fd, const frf_matrix *z, const char **why);

/* labs/modal_decay.c */
int modal_act_burst(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
/* stop during a burst's decay: the decay fitted as far as it was
 * recorded, 0; -1 (nothing done) while the burst still drives. */
int modal_burst_stop(lab_model *m, strbuf *out);
int modal_burst_step(lab_model *m, char **cause);
/* Fits every mode that has a decay again, under the bench's modes and
 * rigid settings now (a change of either calls it). */
void modal_refit(lab_model *m);
void modal_burst_record(const lab_model *m, lab_reading *r, strbuf *out);

/* labs/modal_validate.c */
int modal_act_validate(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
int modal_validate_step(lab_model *m, char **cause);
void modal_validate_record(const lab_model *m, lab_reading *r, strbuf *out);
/* The linear accelerance H (n x n, row by row, m/s^2/N) at w rad/s of a
 * modal model of nr modes on n masses: phi n x nr row by row, each mode's
 * m, c, k (labs/modal.md, "Procedure"): sum_r phi_jr phi_kr (-w^2) /
 * (k_r - w^2 m_r + i w c_r). A mode with k = c = 0 is a mass alone (the
 * rigid-body mode by mass substitution): its 1/m at every w, 0 Hz too.
 * The rigid treatments are in the arrays: neglect leaves the mode out,
 * mass gives phi = 1, m = the total mass, k = c = 0, masssupport adds
 * k = K_rb, c = C_rb. Pure: no bench state. */
void modal_synth(const double *phi, int n, int nr, const double *m, const double *c,
		 const double *k, double w, double complex *H);

/* labs/modal_view.c */
void modal_view(const lab_model *m, lab_view *v);

#endif
