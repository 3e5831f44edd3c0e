/*
 * labs/forklift.h - the forklift bench: a fork-lift truck knocked on its
 * raised mast, the stress at the tilting cylinder's height recorded, and
 * the tyres' and the cylinder's stiffness and damping identified from it
 * (labs/forklift.md: the physics, the procedure, and where every number
 * comes from). This header is what the rest of the program shares with
 * the bench: lab_forklift, the enums indexing its tables, and
 * forklift_art, the struct its schematic (tui/forklift_art.c) is drawn
 * from. The physics apart from the bench is labs/forklift_model.h, the
 * real truck labs/forklift_truck.h, the identification
 * labs/forklift_fit.h; the bench's own files share labs/forklift_bench.h.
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
extern const lab_ops lab_forklift;
/* The truck behind the record until `truck` puts another on the bench:
 * k1, k2, k3 (N/m), c1, c2, c3 (N*s/m), hidden from the student
 * (labs/forklift_params.c). */
extern const double forklift_truck_default[6];
/* What varies from rig to rig in a class (labs/forklift_class.c): the
 * bench's own hidden truck, each of its six values a factor on
 * forklift_truck_default's, in its order. A truck put in with `truck` is
 * the one typed, factors or not. */
#define FORKLIFT_NVARY 6
extern const lab_vary forklift_vary[FORKLIFT_NVARY];
/* What a student in a class reports (labs/forklift_class.c): the
 * cylinder's k3, from the elastic fit. */
enum forklift_answer_index { FORKLIFT_ANS_K3, FORKLIFT_NANSWERS };
extern const lab_answer forklift_answers[FORKLIFT_NANSWERS];
extern const char forklift_sheet[];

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

/* Readouts, in the row under the schematic. */
enum forklift_readout {
	FORKLIFT_RO_GAUGE, /* MPa: the strain gauge now (the record played back) */
	FORKLIFT_RO_TIP,   /* mm: the mast tip's horizontal displacement now */
	FORKLIFT_RO_S,     /* the last simulation's or fit's S, MPa^2 s */
	FORKLIFT_RO_Q,     /* its gauge scale q */
	FORKLIFT_RO_ITER,  /* the fit's iterations, all starts */
	FORKLIFT_NREADOUTS
};

/* Scopes: the gauge's record with the model's stress over it (the
 * record's first FORKLIFT_SCOPE_S seconds, where a cycle is wide enough
 * to see the phase), and log10 S against the fit's steps. */
enum forklift_scope { FORKLIFT_SC_GAUGE, FORKLIFT_SC_S, FORKLIFT_NSCOPES };
#define FORKLIFT_SCOPE_S 1.0

/* Points along the mast at which the schematic is given its deflection:
 * x = L k / (FORKLIFT_ART_PTS - 1), k = 0 (the pin B) .. the tip. */
#define FORKLIFT_ART_PTS 9

/*
 * What the schematic (tui/forklift_art.c) is drawn from, in lab_view.art.
 * The truck side-on, load to the right: the body a bar on its two tyres,
 * the mast pinned at B above the front tyre, the tilting cylinder from
 * the body to the mast at h4, the load at the tip l6 ahead of the mast.
 * The motion is the truck's after a knock (played back as it was
 * recorded, at the bench's pace), times scale so that it shows.
 */
typedef struct forklift_art {
	/* geometry as the parameters give it, m and rad */
	float l1, l2, h4, L, l6, alpha;
	/* the motion now, unscaled: the body's bounce z (m, up) and pitch
	 * phi (rad, the sign of the model's: positive lifts the front), and
	 * the mast's horizontal deflection w at the FORKLIFT_ART_PTS points
	 * (m, positive toward the load); w[0] = 0 at the pin. For the rigid
	 * model w is the straight line x psi. */
	float z, phi;
	float w[FORKLIFT_ART_PTS];
	float scale;     /* the drawing's exaggeration of the motion, 0: at rest */
	int moving;      /* 1 while a knock plays back */
	int elastic;     /* 1: the motion is of an elastic mast (it bends) */
	int knocked;     /* 1 once a record exists */
	float gauge_mpa; /* the gauge now, MPa */
	/* a fit under way: start (1 the given one) of starts (the given one
	 * among them), its iteration, and S now; fitting 0 when none */
	int fitting, start, starts, iteration;
	float S;
} forklift_art;

#endif
