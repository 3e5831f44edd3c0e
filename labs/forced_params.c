/*
 * labs/forced_params.c - the forced-vibration bench's parameters and their
 * defaults: the one table to edit for a different rig.
 *
 * A 0.80 m, 2.0 kg bar; a 3000 N/m spring at 0.70 m; a 4.0 kg exciter at
 * 0.40 m carrying an unbalance of 2.0e-4 kg m; dashpot at 0.50 m, pickup at
 * 0.75 m. That puts resonance at 37.1 rad/s: the disc at 354 rev/min, the
 * motor at 709. Air and pivot give nu = 0.015 (FORCED_C_AIR, wherever the
 * dashpot is); the empty dashpot's c is 0, and the oils add theirs at dc.
 * The bench opens as a technician leaves it: motor stopped, speed knob at
 * 100 rev/min, gain x1 and the voltmeter on its highest range.
 * Where each default comes from: labs/forced.md, "Defaults"; change one
 * here and there together (tests/cli/references.sh holds them to each
 * other).
 */
#include "forced.h"

static const char *const oils[] = { "none", "tellus", "vitrea", NULL };
static const char *const modes[] = { "vel", "disp", NULL };

const lab_param forced_params[FORCED_NPARAMS] = {
	[FORCED_K] = { "K", "N/m", 200, 20000, 3000, LAB_REAL, NULL, "spring stiffness" },
	[FORCED_A] = { "a", "m", 0.05, 1.5, 0.70, LAB_REAL, NULL,
		       "spring position, from the pivot" },
	[FORCED_L] = { "L", "m", 0.3, 1.5, 0.80, LAB_REAL, NULL, "bar length" },
	[FORCED_MBAR] = { "mbar", "kg", 0.2, 10, 2.0, LAB_REAL, NULL, "bar mass" },
	[FORCED_MEX] = { "Mex", "kg", 0.5, 10, 4.0, LAB_REAL, NULL,
			 "exciter (motor and disc) mass" },
	[FORCED_DEX] = { "dex", "m", 0.05, 1.5, 0.40, LAB_REAL, NULL,
			 "exciter position, from the pivot" },
	[FORCED_MUE] = { "mue", "kg*m", 1e-5, 1e-2, 2.0e-4, LAB_REAL, NULL,
			 "disc unbalance: mass times eccentricity" },
	[FORCED_C] = { "c", "N*s/m", 0, 2000, 0, LAB_REAL, NULL,
		       "dashpot coefficient (the oil sets it; set c for any damper)" },
	[FORCED_DC] = { "dc", "m", 0.05, 1.5, 0.50, LAB_REAL, NULL,
			"dashpot position, from the pivot" },
	[FORCED_DP] = { "dp", "m", 0.05, 1.5, 0.75, LAB_REAL, NULL,
			"velocity pickup position, from the pivot" },
	[FORCED_OIL] = { "oil", "", 0, 2, FORCED_OIL_NONE, LAB_CHOICE, oils,
			 "oil in the dashpot: none, tellus (27) or vitrea (90)" },
	[FORCED_TEMP] = { "temp", "degC", 10, 40, 20, LAB_REAL, NULL,
			  "lab temperature (oil viscosity falls as it warms)" },
	[FORCED_SPEED] = { "speed", "rev/min", 0, 1800, 100, LAB_REAL, NULL,
			   "motor speed knob; the disc turns at half of it" },
	[FORCED_MODE] = { "mode", "", 0, 1, FORCED_MODE_VEL, LAB_CHOICE, modes,
			  "amplifier input: vel (pickup) or disp (integrated)" },
	[FORCED_GAIN] = { "gain", "", 1, 100, 1, LAB_REAL, NULL, "amplifier gain: 1, 10 or 100" },
	[FORCED_RANGE] = { "range", "V", 0.003, 10, 10, LAB_REAL, NULL,
			   "voltmeter full scale: 0.003 0.01 0.03 0.1 0.3 1 3 10" },
	[FORCED_TIMEBASE] = { "timebase", "s", 0.05, 5, 1, LAB_REAL, NULL,
			      "CRO sweep time across the screen" },
	[FORCED_NOISE] = { "noise", "", 0, 1, 1, LAB_SWITCH, lab_off_on,
			   "random scatter: pointer, hum, pickup noise, oil level (0: none)" },
	[FORCED_IDEAL] = { "ideal", "", 0, 1, 0, LAB_SWITCH, lab_off_on,
			   "1: the textbook equation of motion and nothing else" },
};
