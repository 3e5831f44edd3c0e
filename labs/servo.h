/*
 * labs/servo.h - the servo bench's model, as far as it is built: a
 * hydraulic (or electric) drive turning a load through an elastic gear with
 * backlash, against static, Coulomb and viscous friction, under a PI rate
 * loop on a gyro (labs/servo.md: the physics, and where every number comes
 * from). The bench around it (its lab_ops, actions, record, view) is not
 * written yet: NOTES-servo-model.md says what remains.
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
	double command;  /* rate command with any injection, rad/s */
	double pump;     /* pump angle, rad */
	double tacho;    /* V */
	double gyro;     /* V */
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

/* The analysis of a session's readings (labs/servo_analysis.c): the
 * analyser's frequency responses, the reversal table and the limit cycles,
 * as text or as the JSON. lab_ops.analyze. */
struct eng_session;
int servo_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

#endif
