/*
 * labs/modal_params.c - the modal bench's parameters and their defaults:
 * the one table to edit for a different structure.
 *
 * The supported chain of three 1 kg masses on 1230 N/m springs, on 9.5 N/m
 * supports at masses 1 and 3: a 0.40 Hz support mode and flexible modes at
 * 5.60 and 9.67 Hz, a 5e6 N/m^3 cubic spring between masses 2 and 3, 2 %
 * damping at 5.6 Hz. The harmonic case's k1 and k2 put its modes at 7.12
 * and 21.36 Hz, exactly 3:1. Where each default comes from:
 * labs/modal.md, "Defaults"; change one here and there together.
 */
#include "modal.h"

static const char *const cases[] = { "freefree", "supported", "grounded", "harmonic", NULL };
static const char *const rigids[] = { "identify", "neglect", "mass", "masssupport", NULL };
static const char *const sensors[] = { "piezo", "dc", NULL };
static const char *const cubics[] = { "spring", "modal", NULL };

const lab_param modal_params[MODAL_NPARAMS] = {
	[MODAL_CASE] = { "case", "", 0, 3, MODAL_SUPPORTED, LAB_CHOICE, cases,
			 "structure: freefree, supported (soft supports), grounded (fixed-fixed "
			 "chain) or harmonic (2-DOF, modes 3:1)" },
	[MODAL_M1] = { "m1", "kg", 0.1, 10, 1.0, LAB_REAL, NULL, "mass 1" },
	[MODAL_M2] = { "m2", "kg", 0.1, 10, 1.0, LAB_REAL, NULL, "mass 2" },
	[MODAL_M3] = { "m3", "kg", 0.1, 10, 1.0, LAB_REAL, NULL,
		       "mass 3 (not in the harmonic case)" },
	[MODAL_K12] = { "k12", "N/m", 10, 1e5, 1230, LAB_REAL, NULL,
			"spring between masses 1 and 2" },
	[MODAL_K23] = { "k23", "N/m", 10, 1e5, 1230, LAB_REAL, NULL,
			"spring between masses 2 and 3" },
	[MODAL_KS] = { "ks", "N/m", 0, 1e4, 9.5, LAB_REAL, NULL,
		       "each support's stiffness, at masses 1 and 3 (supported case)" },
	[MODAL_CS] = { "cs", "N*s/m", 0, 100, 0.1, LAB_REAL, NULL,
		       "each support's damping (supported case)" },
	[MODAL_KNL] = { "knl", "N/m^3", 0, 1e9, 5e6, LAB_REAL, NULL,
			"cubic spring, between masses 2 and 3 (on k1 in the harmonic case)" },
	[MODAL_ZETA] = { "zeta", "", 0, 0.2, 0.02, LAB_REAL, NULL,
			 "damping ratio at the first flexible mode (harmonic case: at both)" },
	[MODAL_K1] = { "k1", "N/m", 10, 1e5, 4712, LAB_REAL, NULL,
		       "harmonic case: mass 1 to ground" },
	[MODAL_K2] = { "k2", "N/m", 10, 1e5, 7651, LAB_REAL, NULL,
		       "harmonic case: between masses 1 and 2 (before detune)" },
	[MODAL_DETUNE] = { "detune", "", -0.2, 0.2, 0, LAB_REAL, NULL,
			   "harmonic case: k2 times 1 + detune, moving f2/f1 off 3" },
	[MODAL_MODES] = { "modes", "", 1, 3, 3, LAB_REAL, NULL,
			  "modes the fit keeps (a whole number, at most the structure's)" },
	[MODAL_RIGID] = { "rigid", "", 0, 3, MODAL_RB_IDENTIFY, LAB_CHOICE, rigids,
			  "rigid-body mode: identify, neglect, mass (substitution) or "
			  "masssupport (with K_rb and C_rb)" },
	[MODAL_FS] = { "fs", "Hz", 50, 1000, 250, LAB_REAL, NULL,
		       "sampling rate: taken as 1000/k Hz, a sample every k ms of the clock" },
	[MODAL_LEVEL] = { "level", "N", 0.001, 20, 0.2, LAB_REAL, NULL,
			  "rms force of the high-level burst, per shaker" },
	[MODAL_SENSOR] = { "sensor", "", 0, 1, MODAL_PIEZO, LAB_CHOICE, sensors,
			   "accelerometers: piezo (high-pass below 1 Hz) or dc" },
	[MODAL_NOISE] = { "noise", "", 0, 1, 1, LAB_SWITCH, lab_off_on,
			  "sensor noise floor on the readings (0: none)" },
	[MODAL_IDEAL] = { "ideal", "", 0, 1, 0, LAB_SWITCH, lab_off_on,
			  "1: ideal shakers and sensors, no noise, no quantisation, no filter" },
	[MODAL_CUBIC] = { "cubic", "", 0, 1, MODAL_CUBIC_SPRING, LAB_CHOICE, cubics,
			  "the cubic: spring (knl (x2 - x3)^3) or modal (its direct terms A_r "
			  "p_r^3 alone, no coupling between modes)" },
};
