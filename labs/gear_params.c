/*
 * labs/gear_params.c - the gear-train bench's parameters and their
 * defaults: the one table to edit for a different rig.
 *
 * A DC motor of k_phi 0.95 V s/rad and 4 ohm armature on a 0-250 V variac,
 * a 0.50 m torque rod, loop inertia 0.05 kg m^2, SAE 90 oil starting cold
 * at 20 degC. The bench opens as a technician leaves it: variac at zero,
 * motor stopped, C1 open, no torque. The motor and gear loss coefficients
 * are in labs/gear.h. Where each default comes from:
 * labs/gear.md, "Defaults"; change one here and there together
 * (tests/cli/references.sh holds them to each other).
 */
#include "gear.h"

const lab_param gear_params[GEAR_NPARAMS] = {
	[GEAR_VARIAC] = { "variac", "V", 0, 250, 0, LAB_REAL, NULL,
			  "variac output (the motor's supply); trim RPM turns it for you" },
	[GEAR_ARM] = { "arm", "m", 0.2, 1.0, 0.50, LAB_REAL, NULL,
		       "torque rod arm, split coupling to the hanging mass" },
	[GEAR_OIL_START] = { "oil", "degC", 5, 60, 20, LAB_REAL, NULL,
			     "gear-case oil temperature (it warms as the rig runs)" },
	[GEAR_AMBIENT] = { "ambient", "degC", 5, 40, 20, LAB_REAL, NULL, "lab temperature" },
	[GEAR_KPHI] = { "kphi", "V*s/rad", 0.5, 2, 0.95, LAB_REAL, NULL,
			"motor constant (back-emf per rad/s)" },
	[GEAR_RA] = { "Ra", "ohm", 0.5, 20, 4.0, LAB_REAL, NULL, "armature resistance" },
	[GEAR_J] = { "J", "kg*m^2", 0.01, 1, 0.05, LAB_REAL, NULL, "inertia of motor and loop" },
	[GEAR_NOISE] = { "noise", "", 0, 1, 1, LAB_SWITCH, lab_off_on,
			 "random scatter: pointer jitter, tachometer, mains, bolting (0: none)" },
	[GEAR_IDEAL] = { "ideal", "", 0, 1, 0, LAB_SWITCH, lab_off_on,
			 "1: the textbook rig: exact meters, warm oil, no copper-loss error" },
};
