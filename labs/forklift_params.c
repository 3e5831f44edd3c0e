/*
 * labs/forklift_params.c - the forklift bench's parameters and their
 * defaults: the one table to edit for another truck.
 *
 * The six the fit moves start at the geometric middle of their bounds, to
 * three figures, not at the truck's hidden values: a start the student is
 * given should not be the answer. The geometry and masses are the seed's
 * Balkancar truck as the reference reads it, each with room either side
 * for a study of the truck, and no value in range that the model cannot
 * take (h4 stays below the shortest mast). Where each default and range
 * comes from: labs/forklift.md, "Defaults" and "Decisions"; change one
 * here and there together.
 */
#include "forklift.h"

static const char *const models[] = { "rigid", "fe", NULL };

const lab_param forklift_params[FORKLIFT_NPARAMS] = {
	[FORKLIFT_K1] = { "k1", "N/m", 0.5e6, 10e6, 2.24e6, LAB_REAL, NULL,
			  "front tyres' stiffness (model)" },
	[FORKLIFT_K2] = { "k2", "N/m", 0.5e6, 10e6, 2.24e6, LAB_REAL, NULL,
			  "rear tyres' stiffness (model)" },
	[FORKLIFT_K3] = { "k3", "N/m", 1e6, 20e6, 4.47e6, LAB_REAL, NULL,
			  "tilting cylinder's stiffness along its axis (model)" },
	[FORKLIFT_C1] = { "c1", "N*s/m", 500, 10e3, 2240, LAB_REAL, NULL,
			  "front tyres' damping (model)" },
	[FORKLIFT_C2] = { "c2", "N*s/m", 500, 10e3, 2240, LAB_REAL, NULL,
			  "rear tyres' damping (model)" },
	[FORKLIFT_C3] = { "c3", "N*s/m", 2e3, 2e5, 2e4, LAB_REAL, NULL,
			  "tilting cylinder's damping (model)" },
	[FORKLIFT_MODEL] = { "model", "", 0, 1, FORKLIFT_RIGID, LAB_CHOICE, models,
			     "the mast: rigid (3 DOF, eqs 2.1-2.3) or fe (elastic beam elements)" },
	[FORKLIFT_ELEMENTS] = { "elements", "", 2, 200, 30, LAB_REAL, NULL,
				"the elastic mast's beam elements (a whole number)" },
	[FORKLIFT_M] = { "m", "kg", 500, 10000, 2300, LAB_REAL, NULL, "truck body" },
	[FORKLIFT_M1] = { "m1", "kg", 20, 2000, 250, LAB_REAL, NULL, "mast" },
	[FORKLIFT_M2] = { "m2", "kg", 50, 3000, 600, LAB_REAL, NULL,
			  "load with forks and carriage, at the mast's tip" },
	[FORKLIFT_IC] = { "IC", "kg*m^2", 100, 20000, 1100, LAB_REAL, NULL,
			  "body's inertia about its CG C" },
	[FORKLIFT_IB] = { "IB", "kg*m^2", 100, 50000, 6400, LAB_REAL, NULL,
			  "rigid mast and load's inertia about the pin B" },
	[FORKLIFT_L1] = { "l1", "m", 0.1, 3, 1.15, LAB_REAL, NULL,
			  "front tyres (and the pin B) ahead of C" },
	[FORKLIFT_L2] = { "l2", "m", 0.05, 3, 0.2, LAB_REAL, NULL, "rear tyres behind C" },
	[FORKLIFT_L3] = { "l3", "m", 0.05, 3, 0.9, LAB_REAL, NULL,
			  "the cylinder's body anchor, in its lever h" },
	[FORKLIFT_L6] = { "l6", "m", 0.05, 2, 0.5, LAB_REAL, NULL,
			  "load's centre ahead of the mast" },
	[FORKLIFT_H3] = { "h3", "m", 0.05, 2, 0.4, LAB_REAL, NULL,
			  "the cylinder's body anchor's height, in its lever h" },
	[FORKLIFT_H4] = { "h4", "m", 0.1, 1.5, 0.5, LAB_REAL, NULL,
			  "cylinder's and strain gauge's height on the mast" },
	[FORKLIFT_L] = { "L", "m", 2, 8, 3, LAB_REAL, NULL, "mast's length, pin to tip" },
	[FORKLIFT_ALPHA] = { "alpha", "deg", 1, 60, 18, LAB_REAL, NULL,
			     "tilting cylinder's inclination" },
	[FORKLIFT_BETA] = { "beta", "deg", 0.5, 45, 7.5, LAB_REAL, NULL,
			    "angle from the mast's axis to the line B-C_m (rigid model)" },
	[FORKLIFT_BC] = { "BC", "m", 0.5, 8, 2.5, LAB_REAL, NULL,
			  "B to C_m, the mast and load's CG (rigid model)" },
	[FORKLIFT_E] = { "E", "Pa", 5e10, 3e11, 2e11, LAB_REAL, NULL, "mast's Young's modulus" },
	[FORKLIFT_RHO] = { "rho", "kg/m^3", 2000, 10000, 7850, LAB_REAL, NULL, "mast's density" },
	[FORKLIFT_A] = { "A", "m^2", 1e-4, 0.1, 1.06e-2, LAB_REAL, NULL,
			 "mast's section area (rho A L is its mass)" },
	[FORKLIFT_IY] = { "Iy", "m^4", 1e-7, 1e-3, 3.0e-5, LAB_REAL, NULL,
			  "mast's section second moment, for bending in the truck's plane" },
	[FORKLIFT_ZD] = { "zd", "m", 0.005, 0.5, 0.075, LAB_REAL, NULL,
			  "strain gauge's distance from the neutral axis" },
	[FORKLIFT_I2] = { "I2", "kg*m^2", 1, 2000, 100, LAB_REAL, NULL,
			  "load's inertia about its own centre" },
	[FORKLIFT_NOISE] = { "noise", "", 0, 1, 1, LAB_SWITCH, lab_off_on,
			     "strain gauge noise and drift on the record (0: none)" },
	[FORKLIFT_IDEAL] = { "ideal", "", 0, 1, 0, LAB_SWITCH, lab_off_on,
			     "1: the truck is the model itself, no noise: a fit is exact" },
};

/* The seed's identified values where legible, never shown, and not the
 * fit's start: labs/forklift.md, "Defaults". */
const double forklift_truck_default[6] = { 3.8e6, 4.2e6, 8.8e6, 3.2e3, 2.8e3, 2.2e4 };
