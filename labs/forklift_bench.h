/*
 * labs/forklift_bench.h - what the forklift bench's own files share: the
 * bench's state behind lab_model and the pieces each file lends the
 * others. Not for use outside the bench: the rest of the program sees
 * lab_forklift alone.
 *
 * The files, from the bottom up (the physics, the real truck and the fit
 * are pure libraries below them: forklift_model.h, forklift_truck.h,
 * forklift_fit.h):
 *   labs/forklift_bench.c     the truck the parameters describe, lines for
 *                             the front end, the parameters every reading
 *                             keeps
 *   labs/forklift_knock.c     bump and truck: the record of a knock on the
 *                             hidden truck, and its motion for the screen
 *   labs/forklift_identify.c  simulate, fit (a task of slices) and
 *                             sensitivity, and what record keeps of them
 *   labs/forklift_view.c      the screen's view
 *   labs/forklift_lab.c       the lab_ops: dispatch, advance, record
 * Each file includes this header and nothing of the others'.
 */
#ifndef LAB_FORKLIFT_BENCH_H
#define LAB_FORKLIFT_BENCH_H

#include "forklift.h"
#include "forklift_fit.h"
#include "forklift_model.h"
#include "forklift_truck.h"

/* The record: T seconds at RATE from t = 0 (labs/forklift.md, "Defaults"). */
#define FORKLIFT_T       5.0
#define FORKLIFT_RATE    500.0
#define FORKLIFT_SAMPLES 2501
/* The schematic's frames: one every FORKLIFT_FRAME_EVERY samples of the
 * record (50 a second, smooth for the eye at the mast's 2 to 9 Hz). */
#define FORKLIFT_FRAME_EVERY 10
#define FORKLIFT_FRAMES      (FORKLIFT_SAMPLES / FORKLIFT_FRAME_EVERY + 1)
/* The bench's time a slice of the fit takes (a start's set-up or one
 * Levenberg-Marquardt iteration): a fixed cost, so that a `fit stop` at a
 * given tick ends the same fit at the same slice on every replay. */
#define FORKLIFT_STEP_TICKS 20
/* Slices of the fit kept for S against step (the screen's scope and the
 * reading's trace); a fit of more keeps its first ones. */
#define FORKLIFT_HIST_MAX 4000
/* The schematic's exaggeration: the largest tip motion of a knock is drawn
 * this long (m), the scale rounded down to 1, 2 or 5 times a power of ten. */
#define FORKLIFT_ART_SWING 1.0

/* What the bench is doing: each takes the bench's time, busy until done. */
enum forklift_task {
	FORKLIFT_TASK_NONE,
	FORKLIFT_TASK_BUMP, /* the record plays back as it is taken */
	FORKLIFT_TASK_FIT,  /* a slice every FORKLIFT_STEP_TICKS */
};

/* One frame of the truck's motion after a knock, for the schematic. */
typedef struct forklift_frame {
	float z, phi;
	float w[FORKLIFT_ART_PTS];
	double energy; /* J: the linear truck's, kinetic and elastic */
} forklift_frame;

/* A slice of the fit, for S against step. */
typedef struct forklift_slice {
	int start, iteration;
	double window; /* s: the window in use */
	double S;      /* on that window, at the current point */
	double best;   /* the least S over the whole record so far */
} forklift_slice;

struct lab_model {
	double p[FORKLIFT_NPARAMS];
	unsigned long seed;
	long tick;
	strbuf said; /* lines for the front end, until it takes them */

	/* the truck behind the record: the reference's, or one `truck` put in */
	fkt_hidden hidden;
	int trucks; /* `truck` commands taken: 0, the seed's truck */

	/* the record of the last knock */
	int bumps; /* knocks so far: the record's number */
	double tip_speed;
	double rec[FORKLIFT_SAMPLES];
	size_t nrec;              /* 0: no record yet */
	double peak;              /* MPa: its largest |sigma| */
	long bump_tick;           /* when the knock was given: the playback starts there */
	int rec_ideal, rec_noise; /* what it was taken with */
	forklift_frame *frames;   /* FORKLIFT_FRAMES of them, NULL until a knock */
	size_t nframes;
	int frames_elastic;
	double scale; /* the schematic's exaggeration of this knock's motion */

	/* the model's last response, to the record it was run against */
	int sims;     /* simulations shown: its number */
	int sim_bump; /* the record's number it was run against, 0: none */
	int sim_model, sim_elements;
	double sim[FORKLIFT_SAMPLES]; /* MPa, times q: as overlaid */
	size_t nsim;
	double S, q;

	/* the task under way: its next boundary at task_next */
	enum forklift_task task;
	long task_next;

	/* the fit under way, or the last one */
	fkf_fit *fit;
	double fit_from[FKF_NP]; /* the start values it was given */
	int fit_asked;           /* further starts asked for */
	int fits;                /* fits ended with a result: its number */
	int fit_bump, fit_model, fit_elements;
	forklift_slice *hist; /* FORKLIFT_HIST_MAX */
	size_t nhist;
	fkf_result res;           /* the last fit's, valid when fits > 0 */
	forklift_slice *res_hist; /* its slices, res_nhist of them */
	size_t res_nhist;

	/* what was done last (enum forklift_action, -1 nothing): a reading's label */
	int last;

	/* the last sensitivity */
	int sens; /* its number, 0: none */
	int sens_bump, sens_model, sens_elements;
	double sens_at[FKF_NP], sens_S0, sens_S[2 * FKF_NP];
};

/* labs/forklift_bench.c */
void forklift_tell(lab_model *m, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The truck the parameters describe, with the six values p6 (NULL: the
 * parameters' own) and the model's elements. */
void forklift_truck_of(const lab_model *m, const double *p6, fk_truck *t);
/* 1: the model is the elastic mast. */
int forklift_elastic(const lab_model *m);
/* The parameters and the model's words, into a reading. */
void forklift_put_params(const lab_model *m, lab_reading *r);
/* The six parameters' names and units, in FKF_ order. */
extern const char *const forklift_six[FKF_NP];
/* A task under way, as a refusal's cause: "a fit is under way (start 2
 * of 5): wait for it to end, or fit stop". */
char *forklift_busy_cause(const lab_model *m);

/* labs/forklift_knock.c */
int forklift_act_bump(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
int forklift_act_truck(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
/* The playback has reached its end. */
void forklift_bump_end(lab_model *m);
/* The frame the playback is at now (the last one after it), NULL if no knock. */
const forklift_frame *forklift_frame_now(const lab_model *m);
/* Samples of the record played back by now. */
size_t forklift_played(const lab_model *m);

/* labs/forklift_identify.c */
int forklift_act_simulate(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
int forklift_act_fit(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
int forklift_act_sensitivity(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
/* The fit's next slice (task_next reached). 0, or -1 with *cause. */
int forklift_fit_step(lab_model *m, char **cause);
/* The six the fit holds best now (a fit under way) into p: 1, else 0. */
int forklift_fit_best(const lab_model *m, double p[FKF_NP]);
/* What record keeps of the simulation, the fit and the sensitivity. */
void forklift_identify_record(const lab_model *m, lab_reading *r);
void forklift_identify_free(lab_model *m);

/* labs/forklift_view.c */
void forklift_view(const lab_model *m, lab_view *v);

/* labs/forklift_analysis.c */
struct eng_session;
int forklift_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);
/* Value j of the six (FKF_ order) from the session's last recorded fit of
 * the elastic model on the bench's own truck: 0, or -1 with *cause. */
int forklift_elastic_fit(const struct eng_session *s, int j, double *value, char **cause);

#endif
