/*
 * labs/free_params.c - the free-vibration bench's parameters and their
 * defaults: the one table to edit for a different rig.
 *
 * A 0.75 m, 1.77 kg steel bar, a 2000 N/m spring at 0.50 m, masses clamped
 * at 0.60 m. The viscous coefficient 0.22 N m s/rad gives nu = 0.008 with
 * no added mass; the Coulomb torque is the pivot's 0.010 plus the stylus
 * drag's 0.015 N m. Where each default comes from:
 * labs/free.md, "Defaults"; change one here and there together
 * (tests/cli/references.sh holds them to each other).
 */
#include "free.h"

const lab_param free_params[FREE_NPARAMS] = {
	[FREE_K] = { "K", "N/m", 200, 20000, 2000, LAB_REAL, NULL,
		     "spring stiffness" },
	[FREE_A] = { "a", "m", 0.05, 1.5, 0.50, LAB_REAL, NULL,
		     "spring position, from the pivot" },
	[FREE_B] = { "b", "m", 0.05, 1.5, 0.60, LAB_REAL, NULL,
		     "added-mass position, from the pivot" },
	[FREE_M] = { "M", "kg", 0, 5, 0, LAB_REAL, NULL,
		     "added mass clamped at b (0: none)" },
	[FREE_L] = { "L", "m", 0.3, 1.5, 0.75, LAB_REAL, NULL,
		     "bar length, pivot to stylus" },
	[FREE_MBAR] = { "mbar", "kg", 0.2, 10, 1.77, LAB_REAL, NULL, "bar mass" },
	[FREE_MSTYLUS] = { "mstylus", "kg", 0, 0.5, 0.05, LAB_REAL, NULL,
			   "stylus and holder, at the bar end" },
	[FREE_MSPRING] = { "mspring", "kg", 0, 2, 0.15, LAB_REAL, NULL,
			   "spring mass (a third of it counts at a)" },
	[FREE_C] = { "c", "N*m*s/rad", 0, 100, 0.22, LAB_REAL, NULL,
		     "viscous damping torque per unit angular velocity" },
	[FREE_TF] = { "Tf", "N*m", 0, 2, 0.025, LAB_REAL, NULL,
		      "Coulomb friction torque, pivot and stylus drag" },
	[FREE_DRUM] = { "drum", "mm/s", 0, 200, 50, LAB_REAL, NULL,
			"drum surface speed (0 stops it; 25, 50, 100 usual)" },
	[FREE_NOISE] = { "noise", "", 0, 1, 1, LAB_SWITCH, lab_off_on,
			 "random scatter in release, pen and scale (0: none)" },
	[FREE_IDEAL] = { "ideal", "", 0, 1, 0, LAB_SWITCH, lab_off_on,
			 "1: the textbook equation of motion and nothing else" },
};
