/*
 * labs/servo.h - the servo bench: a hydraulic (or electric) drive turning
 * a load through an elastic gear with backlash, against static, Coulomb
 * and viscous friction, under a PI rate loop on a gyro (labs/servo.md: the
 * physics, and where every number comes from). The model
 * (labs/servo_model.c), the bench around it (labs/servo.c, servo_analyser.c,
 * servo_view.c), its analysis
 * (labs/servo_analysis.c) and the drawing's data (servo_art) meet here.
 */
#ifndef LAB_SERVO_H
#define LAB_SERVO_H

#include <stddef.h>

#include "lab.h"

/* Order of servo_params[] (labs/servo_params.c): the contract's names. */
enum servo_param {
	SERVO_I,
	SERVO_JM,
	SERVO_J2,
	SERVO_GEAR,
	SERVO_CR,
	SERVO_CG,
	SERVO_BACKLASH,
	SERVO_MS,
	SERVO_MC,
	SERVO_F2,
	SERVO_DRIVE,
	SERVO_DEADZONE,
	SERVO_KP,
	SERVO_KI,
	SERVO_LOOP,
	SERVO_KTACHO,
	SERVO_KGYRO,
	SERVO_NOISE,
	SERVO_IDEAL,
	SERVO_NPARAMS
};
extern const lab_param servo_params[SERVO_NPARAMS];

enum servo_gear { SERVO_GEAR_NORMAL, SERVO_GEAR_SPLIT, SERVO_GEAR_HARDENED };
enum servo_drive { SERVO_DRIVE_HYDRAULIC, SERVO_DRIVE_ELECTRIC };
enum servo_loop { SERVO_LOOP_CLOSED, SERVO_LOOP_OPEN };

/* What each gear sets (labs/servo.md, "Defaults"): Cr [N*m/rad], cg
 * [N*m*s/rad], backlash 2b [mrad], all at the load. */
typedef struct servo_gear_data {
	double cr, cg, backlash;
} servo_gear_data;
extern const servo_gear_data servo_gears[3];

/* What varies from rig to rig in a class, in the order of servo_vary[]
 * (labs/servo_class.c): the mesh stiffness Cr, the gear's damping cg, the
 * play and the load's dry friction (Ms and Mc together), each a factor on
 * the value the model uses, whichever gear is in. */
enum servo_vary_index {
	SERVO_VARY_CR,
	SERVO_VARY_CG,
	SERVO_VARY_PLAY,
	SERVO_VARY_FRICTION,
	SERVO_NVARY
};
extern const lab_vary servo_vary[SERVO_NVARY];
/* What a student reports (labs/servo_class.c). */
enum servo_answer_index { SERVO_ANS_WR, SERVO_NANSWERS };
extern const lab_answer servo_answers[SERVO_NANSWERS];
struct eng_session;
/* The gear's resonance, rad/s: the peak of the spline through gyro/tacho's
 * gain (labs/servo_analysis.c) of the session's first response on gear
 * (SERVO_GEAR_*) with Cr, cg, J2 and F2 as cfg[] holds them (the gear's
 * values, and the load the session started with). -1 and *cause when
 * there is none. */
int servo_resonance(const struct eng_session *s, const double *cfg, double *wr, char **cause);

/* The rate command's profile (track). */
enum servo_track { SERVO_TRACK_OFF, SERVO_TRACK_CONST, SERVO_TRACK_TRIANGLE, SERVO_TRACK_SINE };

/* Contact of the gear's teeth, the load's friction and the pump's dead
 * zone: the modes between which the model switches on located events. */
enum servo_contact { SERVO_GAP = 0, SERVO_PUSH = 1, SERVO_PULL = -1, SERVO_LINEAR = 2 };
enum servo_slip { SERVO_STUCK = 0, SERVO_FORWARD = 1, SERVO_BACK = -1, SERVO_SMOOTH = 2 };

/* The signals at one tick: the recorder's four channels, the state and the
 * modes. Angles and rates at the load unless named for the motor. */
typedef struct servo_signals {
	long tick;
	double command;                        /* rate command with any injection, rad/s */
	double pump;                           /* pump angle, rad */
	double tacho;                          /* V */
	double gyro;                           /* V */
	double theta1, omega1, theta2, omega2; /* rad, rad/s (theta1 = motor/i) */
	double gear_torque;                    /* N*m */
	int contact, slip, pump_mode;
	unsigned long torque_sign_changes; /* of the gear torque, since create */
	unsigned long contacts, sticks;    /* teeth meeting, load sticking */
} servo_signals;

typedef struct servo_model servo_model;
typedef void servo_tick_fn(void *ctx, const servo_signals *s);

/* params: SERVO_NPARAMS values, in range. NULL if the driver cannot start. */
servo_model *servo_model_new(const double *params, unsigned long seed);
void servo_model_free(servo_model *m);
/* A class's rig: SERVO_NVARY factors on what the model uses (never on
 * what get shows), kept through every set. Called at rest, before
 * anything else. */
void servo_model_rig(servo_model *m, const double *factor);
/* A checked value for parameter i. A gear sets Cr, cg and backlash; set
 * after it, each overrides. Refused (-1, *cause) while the drive turns for
 * a gear change, or when the model cannot run from here so. */
int servo_model_set(servo_model *m, size_t i, double value, char **cause);
double servo_model_get(const servo_model *m, size_t i);
/* The rate command: a profile of amplitude rate [mrad/s at the load] and
 * frequency hz (const and off take no hz). */
int servo_model_track(servo_model *m, enum servo_track kind, double rate, double hz, char **cause);
/* The analyser's sine: into the pump angle [mrad] with the loop open, into
 * the rate command [mrad/s] with it closed. hz 0 turns it off. */
int servo_model_inject(servo_model *m, double hz, double amplitude, char **cause);
/* A torque pulse nm on the load for seconds (the hull pitching). */
int servo_model_disturb(servo_model *m, double nm, double seconds, char **cause);
/* Integrates ticks further, calling the tick hook for each. -1 with *cause
 * (to free) if the model diverged. */
int servo_model_advance(servo_model *m, long ticks, char **cause);
/* Called with the signals at every tick advanced (NULL: none). */
void servo_model_on_tick(servo_model *m, servo_tick_fn *fn, void *ctx);
void servo_model_signals(const servo_model *m, servo_signals *s);
/* Kinetic energy of motor and load plus the gear's elastic energy, J. */
double servo_model_energy(const servo_model *m);
/* The ODE state now (theta1, omega1, theta2, omega2, the PI's integral),
 * for tests of the integration. */
#define SERVO_NSTATE 5
void servo_model_state(const servo_model *m, double y[SERVO_NSTATE]);
/* Steps taken by the driver, for make bench. */
unsigned long servo_model_steps(const servo_model *m);

/* ---- The bench around the model (labs/servo_lab.c) ---- */

extern const lab_ops lab_servo;
/* The lab sheet (labs/servo_sheet.c): lab_ops.sheet. */
extern const char servo_sheet[];

/* Actions: the index of each in servo_actions[], which servo_act switches
 * on. */
enum servo_action {
	SERVO_ACT_TRACK,
	SERVO_ACT_INJECT,
	SERVO_ACT_SWEEP,
	SERVO_ACT_DISTURB,
	SERVO_NACTIONS
};

/* Readouts, in the order of servo_readouts[]. The analyser's three are
 * gyro/pump (the open loop's plant) at its frequency, 0 until it has read
 * a whole window. */
enum servo_readout {
	SERVO_RO_COMMAND, /* mrad/s at the load */
	SERVO_RO_LOAD,    /* mrad/s, the gyro's voltage over kgyro */
	SERVO_RO_PUMP,    /* mrad */
	SERVO_RO_TACHO,   /* V */
	SERVO_RO_GYRO,    /* V */
	SERVO_RO_SIGNS,   /* torque sign changes since the bench was made */
	SERVO_RO_AN_HZ,
	SERVO_RO_AN_DB,
	SERVO_RO_AN_DEG,
	SERVO_NREADOUTS
};

/* The scopes: the recorder's four channels, one scope each. */
enum servo_scope { SERVO_SC_COMMAND, SERVO_SC_PUMP, SERVO_SC_TACHO, SERVO_SC_GYRO, SERVO_NSCOPES };

/* The analyser and the recorder (labs/servo.md, "Constants"). */
#define SERVO_AN_MIN_HZ        0.01 /* the analyser's range */
#define SERVO_AN_MAX_HZ        100.0
#define SERVO_SWEEP_MAX_POINTS 200
#define SERVO_AN_FLOOR         1e-6 /* mrad or V: the least swing the analyser reads */
#define SERVO_SETTLE_S         3.0  /* s at least, and a period, before a point is read */
#define SERVO_WINDOW_S         1.0  /* s at least, in whole periods, of a point's DFT */
/* s of simulated time a sweep may take (scripts wait an hour at most for an
 * action) */
#define SERVO_SWEEP_MAX_S 3000.0
#define SERVO_INJECT_MAX  1000.0 /* mrad or mrad/s: the analyser's largest sine */
/* mrad (open) or mrad/s (closed): a sweep's sine until an inject or a sweep
 * says otherwise */
#define SERVO_INJECT_DEF 10.0
#define SERVO_REC_S      20.0 /* s the recorder keeps, and record writes */
#define SERVO_REC_EVERY  5    /* ticks between the recorder's samples (5 ms) */
/* The instruments beyond the textbook (labs/servo.md, "Beyond the textbook"):
 * with ideal 0 the recorder's pens follow through a first-order lag of this
 * bandwidth; with ideal 0 and noise 1 the gyro's zero drifts at this rate
 * (rad/s per s, either way as the seed draws) on the signal the recorder
 * and the analyser read: it moves by the gyro noise's rms in ten minutes. */
#define SERVO_PEN_HZ     20.0
#define SERVO_GYRO_DRIFT (0.05e-3 / 600.0)

/*
 * A reading keeps (numbers unless marked word), both kinds:
 *   every real and switch parameter under its own name (i, Jm, J2, Cr, cg,
 *   backlash, Ms, Mc, F2, deadzone, kp, ki, ktacho, kgyro, noise, ideal);
 *   words gear, loop, drive.
 * An analyser point (each point of a sweep, taken by the bench itself; or a
 * `record` while `inject` runs and the analyser has read a window) adds:
 *   freq_hz (the frequency injected: the nearest to the one asked for with
 *   whole periods in whole milliseconds), gyro_tacho_db, gyro_tacho_deg,
 *   tacho_pump_db, tacho_pump_deg, gyro_pump_db, gyro_pump_deg: gains
 *   20 log10 |Y/X| of V/V, V/mrad and V/mrad (the pump angle in mrad), and
 *   phases arg(Y/X) in degrees in (-180, 180] (a lag negative; the
 *   analysis unwraps them along a sweep); inject_amp (mrad open, mrad/s
 *   closed). V/mrad is the unit both sides hold to: the analysis closes
 *   the loop as (kp + ki/s) x gyro/pump, kp in mrad/V, with no factor
 *   (tests/unit/test_servo_loop.c).
 * A plain `record` adds, over the recorder's last SERVO_REC_S (or all of
 * it, if shorter):
 *   torque_sign_changes (of the gear torque), reversals (sign changes of
 *   the rate command), stall_s (total time the load stood, |w2| < 5 % of
 *   the command's peak, while |command| > 25 % of it), overshoot (mrad/s:
 *   the largest load rate past the command, in the command's direction,
 *   while |command| > 25 % of its peak), rec_s (the window's length);
 *   and a trace "recorder" with columns t_s (session time), command
 *   (mrad/s), pump (mrad), tacho (V), gyro (V), one row every
 *   SERVO_REC_EVERY ticks, as the pens drew them (with ideal 0, a lag of
 *   SERVO_PEN_HZ; the analyser's fields read the signals unlagged). stall_s and overshoot use the
 * load's true rate, not the noisy gyro, as the counter uses the true torque.
 */

/* What the schematic (tui/servo_art.c) is drawn from, in lab_view.art.
 * Angles at the load. */
typedef struct servo_art {
	double play;        /* mrad: total play 2b (0: none, the split gear) */
	double mesh;        /* mrad: theta1 - theta2, the teeth's position in it */
	int contact;        /* enum servo_contact: which flanks touch */
	int stuck;          /* 1: static friction holds the load */
	double load_angle;  /* rad, theta2 */
	double motor_angle; /* rad, of the motor shaft (i theta1) */
	double motor_hz;    /* rev/s of the motor shaft (i omega1 / 2 pi) */
	double drive_hz;    /* Hz of what drives the rig back and forth: the
			     * analyser's sine if on, else the rate command's
			     * profile (0: constant or none) */
	double pump;        /* mrad */
	int pump_dead;      /* 1: the pump angle is inside the dead zone */
	int sweeping;       /* the analyser is running a sweep */
	/* The analyser: its sine (an_hz 0: off), a sweep's point k of n (n 0:
	 * no sweep), whether it is settling or averaging over its window, the
	 * seconds that part has left and the fraction of it done. */
	double an_hz;
	int sweep_k, sweep_n;
	int settling;
	double an_left_s, an_done;
	/* The last window it read (valid 0: none since the bench was made):
	 * gyro/pump at last_hz. */
	int last_valid;
	double last_hz, last_db, last_deg;
} servo_art;

/* The analysis of a session's readings (labs/servo_analysis.c): the
 * analyser's frequency responses, the reversal table and the limit cycles,
 * as text or as the JSON. lab_ops.analyze. */
struct eng_session;
int servo_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

#endif
