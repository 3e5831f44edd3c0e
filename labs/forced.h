/*
 * labs/forced.h - what the forced-vibration bench shares with the rest of
 * the program: its ops table, the order of its parameter table, the names of
 * the fields its readings keep, and the numbers its schematic is drawn from.
 */
#ifndef LAB_FORCED_H
#define LAB_FORCED_H

#include "lab.h"

extern const lab_ops lab_forced;

struct eng_session;
/* labs/forced_analysis.c */
int forced_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

/* Order of forced_params[] (labs/forced_params.c). */
enum forced_param {
	FORCED_K,
	FORCED_A,
	FORCED_L,
	FORCED_MBAR,
	FORCED_MEX,
	FORCED_DEX,
	FORCED_MUE,
	FORCED_C,
	FORCED_DC,
	FORCED_DP,
	FORCED_OIL,
	FORCED_TEMP,
	FORCED_SPEED,
	FORCED_MODE,
	FORCED_GAIN,
	FORCED_RANGE,
	FORCED_TIMEBASE,
	FORCED_NOISE,
	FORCED_IDEAL,
	FORCED_NPARAMS
};
extern const lab_param forced_params[FORCED_NPARAMS];
extern const char forced_sheet[];

/* What varies from rig to rig in a class, in the order of forced_vary[]
 * (labs/forced_class.c). */
enum forced_vary_index {
	FORCED_VARY_K,
	FORCED_VARY_MUE,
	FORCED_VARY_AIR,
	FORCED_VARY_TELLUS,
	FORCED_VARY_VITREA,
	FORCED_NVARY
};
extern const lab_vary forced_vary[FORCED_NVARY];
/* What a student reports (labs/forced_class.c). */
enum forced_answer_index {
	FORCED_ANS_WN,
	FORCED_ANS_ZETA_NONE,
	FORCED_ANS_ZETA_TELLUS,
	FORCED_ANS_ZETA_VITREA,
	FORCED_NANSWERS
};
extern const lab_answer forced_answers[FORCED_NANSWERS];
/* The bar's natural frequency, rad/s, and a damper's damping ratio, as the
 * analysis works them out from the curve of readings with that oil ("none",
 * "tellus", "vitrea"; labs/forced_analysis.c): -1 and *cause without one. */
int forced_own_wn(const struct eng_session *s, const char *oil, double *wn, char **cause);
int forced_own_zeta(const struct eng_session *s, const char *oil, double *zeta, char **cause);

/* Oils, in the order of the `oil` choice. */
enum forced_oil { FORCED_OIL_NONE, FORCED_OIL_TELLUS, FORCED_OIL_VITREA };
/* What the schematic shows for a damper whose c was set by hand. */
#define FORCED_OIL_CUSTOM 3
/* Voltmeter input: the pickup's velocity signal or its integral. */
enum forced_mode { FORCED_MODE_VEL, FORCED_MODE_DISP };

/* The rig's constants; labs/forced.md, "Constants", says where each comes
 * from. */
#define FORCED_PICKUP_V_PER_MM_S 0.044 /* velocity pickup, V per mm/s */
#define FORCED_DISP_V_PER_MM 0.100     /* DISP integrator, V per mm */
#define FORCED_DASHPOT_KAPPA 236.0     /* m: c_d = kappa * viscosity */
/* Air and pivot: a damping torque of their own, wherever the dashpot is;
 * the empty dashpot's 4.75 N s/m at the default dc 0.50 m, nu = 0.015. */
#define FORCED_C_AIR (4.75 * 0.50 * 0.50) /* N m s/rad */
#define FORCED_MU_TELLUS 0.060         /* Pa s at 20 degC */
#define FORCED_MU_VITREA 0.25          /* Pa s at 20 degC */
#define FORCED_VISC_PER_DEG 0.045      /* viscosity falls exp(-0.045 dT) */

/*
 * A reading keeps these fields (numbers unless marked word):
 *   running      1 when the motor turns
 *   speed_rpm    motor speed as the display shows it
 *   meter_V      the voltmeter's reading, the average of where the pointer
 *                dwells, never beyond the full scale; absent when the meter
 *                is damaged
 *   range_V, gain, mode (word: vel or disp)
 *   amplitude_mm the peak displacement at the pickup that the reading stands
 *                for (from meter_V, gain, mode and the disc speed)
 *   phase_deg    displacement lag behind the exciting force, 0 to 180, when
 *                the stroboscope is on
 *   oil (word: none, tellus, vitrea or custom), c (the dashpot's own, N s/m),
 *   C_air (the air and pivot's torque coefficient, N m s/rad), temp
 *   meter (word: ok, over or damaged), damages (how many times so far)
 *   and the rig: K, a, L, mbar, Mex, dex, mue, dc, dp, noise, ideal
 * With meter=over the pointer was against its stop past full scale: meter_V
 * is the full scale, a bound and not a value, and there is no amplitude_mm.
 */

/* Actions: the index of each in forced_actions[], which forced_act switches on. */
enum forced_action {
	FORCED_ACT_START,
	FORCED_ACT_STOP,
	FORCED_ACT_STROBE,
	FORCED_ACT_REPAIR,
	FORCED_NACTIONS
};

/* Readouts, in the order of forced_readouts[]. */
enum forced_readout { FORCED_RO_SPEED, FORCED_RO_METER, FORCED_RO_RANGE, FORCED_RO_PHASE };
/* Scopes, in lab_view.scopes[]: the CRO on the pickup's signal. */
enum forced_scope { FORCED_SCOPE_CRO, FORCED_NSCOPES };

/* What the schematic (tui/forced_art.c) is drawn from, in lab_view.art,
 * beside the readouts: the speed display and the voltmeter are drawn from
 * FORCED_RO_SPEED, FORCED_RO_METER (not finite: the pointer is bent) and
 * FORCED_RO_RANGE. */
typedef struct forced_art {
	double tip;    /* displacement at the pickup now, mm */
	double swing;  /* recent peak of it, mm */
	double freq;   /* excitation (disc) frequency, Hz */
	double disc;   /* disc angle, rad */
	double phase;  /* strobe phase, deg */
	double dex;    /* exciter position / L */
	double a;      /* spring position / L */
	double dc;     /* dashpot position / L */
	double dp;     /* pickup position / L */
	int running;   /* 1 while the motor turns */
	int damaged;   /* 1 when the pointer is bent */
	int strobe;    /* 1 when the stroboscope flashes */
	int oil;       /* enum forced_oil, or FORCED_OIL_CUSTOM */
} forced_art;

#endif
