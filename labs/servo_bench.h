/*
 * labs/servo_bench.h - what the servo bench's own files share (labs/servo_lab.c,
 * labs/servo_analyser.c, labs/servo_view.c): the bench's state behind
 * lab_model, the helpers of labs/servo_bench.c, and what the analyser lends
 * the bench and the view. Not for use
 * outside the bench: the rest of the program sees lab_servo alone.
 */
#ifndef LAB_SERVO_BENCH_H
#define LAB_SERVO_BENCH_H

#include "servo.h"

#define REC_N  ((size_t)(SERVO_REC_S * LAB_TICKS_PER_S / SERVO_REC_EVERY))
#define FINE_N ((size_t)(SERVO_REC_S * LAB_TICKS_PER_S))
/* sweep readings waiting for the engine (one an advance in practice:
 * advance stops at each point's end) */
#define MAX_TAKEN 4

/* One sample of the recorder. */
typedef struct rec_row {
	long tick;
	double command, pump, tacho, gyro; /* mrad/s, mrad, V, V */
	unsigned long signs;               /* the counter then */
} rec_row;

/* Every tick of the window, for record's figures: the breakaway's
 * overshoot lasts a few milliseconds, and a 5 ms sample misses it. */
typedef struct fine_row {
	float command, w2; /* mrad/s; w2 the load's true rate */
} fine_row;

/* What the analyser read over one window. */
typedef struct an_result {
	int valid;
	double hz;
	double gt_re, gt_im, tp_re, tp_im, gp_re, gp_im; /* gyro/tacho, tacho/pump, gyro/pump */
} an_result;

struct lab_model {
	servo_model *sm;
	double p[SERVO_NPARAMS];
	servo_signals sig;
	/* recorder ring */
	rec_row *rec;
	size_t rec_head, rec_n;
	fine_row *fine;
	size_t fine_head, fine_n;
	/* the recorder's pens (command, pump, tacho, gyro): where each stands,
	 * the signal a tick ago, and whether they lag (ideal 0) */
	double pen[4], pen_was[4];
	int pen_live;
	/* the analyser: on while inj_hz > 0 */
	double inj_hz, inj_amp; /* Hz (the frequency used), mrad or mrad/s */
	long an_settle;         /* tick the first window starts */
	long an_window;         /* ticks a window */
	double acc[6];          /* re, im of pump, tacho, gyro over the window */
	an_result last;
	an_result shown; /* the last window read, kept past the next point's
			  * start for the screen to show */
	/* the sweep */
	int sweeping, sw_k, sw_n;
	double sw_from, sw_to;
	long sw_end; /* tick the point now being read ends */
	lab_reading *taken[MAX_TAKEN];
	size_t ntaken;
	/* the rate command, for the status line */
	enum servo_track track;
	double track_rate, track_hz;
	strbuf said; /* lines for the front end, until it takes them */
};

/* labs/servo_bench.c */
/* A line for the front end (servo_notices). */
void servo_tell(lab_model *m, const char *line);
/* The parameters and the configuration's words, in every reading. */
void servo_put_params(const lab_model *m, lab_reading *r);
/* word as a number for what, or -1 with why. */
int servo_number(const char *what, const char *word, double *v, char **cause);
/* The recorder's k-th row, oldest first. */
const rec_row *servo_rec_at(const lab_model *m, size_t k);

/* labs/servo_analyser.c */
/* Each tick's share of the analyser's correlation; a window's end reads
 * its point. */
void servo_analyser_tick(lab_model *m, const servo_signals *s);
/* Ticks a point settles at hz: SERVO_SETTLE_S, and at least a period. */
long servo_settle_for(double hz);
/* The analyser's sine on at about hz (0: off); *used the frequency used. */
int servo_analyser_on(lab_model *m, double hz, double amp, double *used, char **cause);
int servo_act_inject(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
int servo_act_sweep(lab_model *m, int argc, char **argv, strbuf *out, char **cause);
/* The sweep's point has been read: record it and go on to the next. */
int servo_sweep_step(lab_model *m, char **cause);
/* The analyser's last point into a reading. */
void servo_put_point(const lab_model *m, lab_reading *r);
/* "+1.23 dB +45.6 deg", or "none (no signal)". */
const char *servo_gain_phase(char *buf, size_t size, double re, double im);
double servo_db_of(double re, double im);
double servo_deg_of(double re, double im);

/* labs/servo_view.c */
void servo_view(const lab_model *m, lab_view *v);

#endif
