/*
 * labs/gear.h - what the gear-train efficiency bench shares with the rest of
 * the program: its ops table, the order of its parameters, the fields its
 * readings keep and the numbers its schematic is drawn from.
 */
#ifndef LAB_GEAR_H
#define LAB_GEAR_H

#include "lab.h"

extern const lab_ops lab_gear;

struct eng_session;
/* labs/gear_analysis.c */
int gear_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

/* Order of gear_params[] (labs/gear_params.c). */
enum gear_param {
	GEAR_VARIAC,
	GEAR_ARM,
	GEAR_OIL_START,
	GEAR_AMBIENT,
	GEAR_KPHI,
	GEAR_RA,
	GEAR_J,
	GEAR_NOISE,
	GEAR_IDEAL,
	GEAR_NPARAMS
};
extern const lab_param gear_params[GEAR_NPARAMS];
extern const char gear_sheet[];

/* The rig's constants; labs/gear.md, "Constants", says where each comes
 * from. */
#define GEAR_G 9.81
#define GEAR_A0 25.0      /* motor loss L_M = a0 + a1 N + a2 N^2, W */
#define GEAR_A1 0.03      /* W per rev/min */
#define GEAR_A2 1.5e-5    /* W per (rev/min)^2 */
#define GEAR_B0 5.0       /* gear no-load (churning) loss b0 + b1 N at mu_ref, W */
#define GEAR_B1 0.02      /* W per rev/min */
#define GEAR_MESH 0.015   /* 1 - eta_mesh = 0.015 (N/1000)^-0.2, per mesh; two meshes */
#define GEAR_T_REF 45.0   /* degC: the warm rig's oil, where mu = mu_ref */
#define GEAR_VISC 0.028   /* mu falls as exp(-0.028 (T - 20)): halves from 20 to 45 degC */
#define GEAR_VA_FRACTION 0.9 /* armature volts per variac volt (rectifier) */
#define GEAR_WATT_FS 500.0   /* wattmeter full scale, W */
#define GEAR_FUSE_A 3.0      /* armature fuse */

/* The model's own gear loss, W, at N rev/min with torque T N m locked in and
 * the oil at temp degC: churning plus two meshes. The analysis of an ideal
 * run must match it (tests/unit/test_gear.c). */
double gear_loss_model(double N, double T, double temp);
/* What varies from rig to rig in a class, in the order of gear_vary[]
 * (labs/gear_class.c): the churning (b0 + b1 N) and the meshes' loss. */
enum gear_vary_index { GEAR_VARY_CHURN, GEAR_VARY_MESH, GEAR_NVARY };
extern const lab_vary gear_vary[GEAR_NVARY];
/* The same on a rig whose factors are factor[GEAR_NVARY]. */
double gear_loss_rig(double N, double T, double temp, const double *factor);
/* What a student reports (labs/gear_class.c). */
enum gear_answer_index { GEAR_ANS_LG, GEAR_ANS_ETA, GEAR_NANSWERS };
extern const lab_answer gear_answers[GEAR_NANSWERS];
struct eng_session;
/* The gear loss L_g = W2 - W1, W, and the efficiency, as the analysis
 * works them out for the run with kg on the rod at N rev/min
 * (labs/gear_analysis.c): -1 and *cause without that reading. */
int gear_own_point(const struct eng_session *s, double kg, double N, double *Lg, double *eta,
		   char **cause);
/* The motor's own loss, W: what the wattmeter reads with the train uncoupled. */
double gear_motor_loss(double N);

/*
 * A reading keeps (numbers unless marked word):
 *   running, speed_rpm (the hand tachometer), watts (the wattmeter),
 *   coupled (C1 closed: 1), mass (kg on the rod when the torque was locked,
 *   0 for none), angle_deg (the rod's angle on the protractor), torque (N m,
 *   m g arm cos(angle): what the student works out), arm, variac, oil_C,
 *   noise, ideal.
 */

/* Actions: the index of each in gear_actions[], which gear_act switches on. */
enum gear_action {
	GEAR_ACT_START,
	GEAR_ACT_STOP,
	GEAR_ACT_COUPLE,
	GEAR_ACT_UNCOUPLE,
	GEAR_ACT_LOCK,
	GEAR_ACT_UNLOCK,
	GEAR_ACT_TRIM,
	GEAR_ACT_REPLACE,
	GEAR_NACTIONS
};

/* Readouts, in the order of gear_readouts[]. */
enum gear_readout { GEAR_RO_SPEED, GEAR_RO_WATTS, GEAR_RO_VARIAC, GEAR_RO_OIL, GEAR_RO_POWER };

/* What the schematic (tui/gear_art.c) is drawn from, in lab_view.art,
 * beside the readouts: the wattmeter and the tachometer are drawn from
 * GEAR_RO_WATTS and GEAR_RO_SPEED. */
typedef struct gear_art {
	double angle;  /* shaft angle, rad (for the turning couplings) */
	double rpm;    /* shaft speed, rev/min (true) */
	double mass;   /* locked-in mass, kg (0: no torque locked) */
	double rod;    /* rod angle, deg */
	double torque; /* locked torque, N m */
	double power;  /* power circulating in the loop, W */
	double variac; /* variac, V */
	double oil;    /* oil temperature, degC */
	int running;   /* motor switched on */
	int coupled;   /* C1 closed */
	int fuse;      /* 1 when the fuse has blown */
	int trimming;  /* 1 while the variac is being trimmed */
} gear_art;

#endif
