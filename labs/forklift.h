/*
 * labs/forklift.h - the forklift bench: a fork-lift truck knocked on its
 * raised mast, the stress at the tilting cylinder's height recorded, and
 * the tyres' and the cylinder's stiffness and damping identified from it
 * (labs/forklift.md: the physics, the procedure, and where every number
 * comes from). This header holds, so far, the parameters, the actions and
 * the two models a student chooses between; the physics apart from the
 * bench is labs/forklift_model.h.
 */
#ifndef LAB_FORKLIFT_H
#define LAB_FORKLIFT_H

#include "lab.h"

/* Order of forklift_params[] (labs/forklift_params.c): the contract's
 * names in the contract's order. The first six are what the fit moves;
 * the geometry and masses carry the reference's symbols. */
enum forklift_param {
	FORKLIFT_K1,       /* N/m: front tyres */
	FORKLIFT_K2,       /* N/m: rear tyres */
	FORKLIFT_K3,       /* N/m: tilting cylinder */
	FORKLIFT_C1,       /* N*s/m */
	FORKLIFT_C2,       /* N*s/m */
	FORKLIFT_C3,       /* N*s/m */
	FORKLIFT_MODEL,    /* enum forklift_model */
	FORKLIFT_ELEMENTS, /* the elastic mast's beam elements, N */
	FORKLIFT_M,        /* kg: the body */
	FORKLIFT_M1,       /* kg: the mast */
	FORKLIFT_M2,       /* kg: the load at the mast's tip */
	FORKLIFT_IC,       /* kg*m^2: the body about its CG C */
	FORKLIFT_IB,       /* kg*m^2: the rigid mast and load about the pin B */
	FORKLIFT_L1,       /* m: front tyres ahead of C */
	FORKLIFT_L2,       /* m: rear tyres behind C */
	FORKLIFT_L3,       /* m: in the cylinder's lever h */
	FORKLIFT_L6,       /* m: the load's centre ahead of the mast */
	FORKLIFT_H3,       /* m: in the cylinder's lever h */
	FORKLIFT_H4,       /* m: the cylinder's and the gauge's height on the mast */
	FORKLIFT_L,        /* m: the mast's length */
	FORKLIFT_ALPHA,    /* deg: the cylinder's inclination */
	FORKLIFT_BETA,     /* deg: B-C_m against the mast's axis */
	FORKLIFT_BC,       /* m: B to C_m, the rigid mast-and-load's CG */
	FORKLIFT_E,        /* Pa: the mast's Young's modulus */
	FORKLIFT_RHO,      /* kg/m^3: its density */
	FORKLIFT_A,        /* m^2: its section's area */
	FORKLIFT_IY,       /* m^4: its section's second moment */
	FORKLIFT_ZD,       /* m: the gauge's distance from the neutral axis */
	FORKLIFT_I2,       /* kg*m^2: the load about its own centre */
	FORKLIFT_NOISE,
	FORKLIFT_IDEAL,
	FORKLIFT_NPARAMS
};
extern const lab_param forklift_params[FORKLIFT_NPARAMS];

/* The mast the model takes (labs/forklift.md, "Model"): rigid, the 3-DOF
 * equations 2.1 to 2.3; fe, the elastic beam of `elements` elements
 * coupled to the body. */
enum forklift_model { FORKLIFT_RIGID, FORKLIFT_FE };

/* Actions, in the contract's order. `fit stop` is fit's own argument,
 * and `record` is the spine's. */
enum forklift_action {
	FORKLIFT_ACT_BUMP,        /* bump TIP_SPEED: the knock, and the record */
	FORKLIFT_ACT_SIMULATE,    /* the model over the record, overlaid */
	FORKLIFT_ACT_FIT,         /* fit [STARTS] | fit stop */
	FORKLIFT_ACT_SENSITIVITY, /* S with each parameter +-20 % */
	FORKLIFT_ACT_TRUCK,       /* truck K1 K2 K3 C1 C2 C3: a hidden truck */
	FORKLIFT_NACTIONS
};

#endif
