/*
 * labs/free.h - what the free-vibration bench shares with the rest of the
 * program: its ops table, the order of its parameter table, and the meaning
 * of the numbers it hands the TUI's schematic (lab_view.art).
 */
#ifndef LAB_FREE_H
#define LAB_FREE_H

#include "lab.h"

extern const lab_ops lab_free;

/* Order of free_params[] (labs/free_params.c). */
enum free_param {
	FREE_K,
	FREE_A,
	FREE_B,
	FREE_M,
	FREE_L,
	FREE_MBAR,
	FREE_MSTYLUS,
	FREE_MSPRING,
	FREE_C,
	FREE_TF,
	FREE_DRUM,
	FREE_NOISE,
	FREE_IDEAL,
	FREE_NPARAMS
};
extern const lab_param free_params[FREE_NPARAMS];
extern const char free_sheet[];

/* Readouts, in the order of free_readouts[]. */
enum free_readout { FREE_RO_T, FREE_RO_TIP, FREE_RO_DRUM, FREE_RO_PAPER, FREE_RO_LOAD, FREE_RO_EXT };
/* Scopes, in lab_view.scopes[]: the drum's paper. */
enum free_scope { FREE_SCOPE_DRUM, FREE_NSCOPES };

/* lab_view.art for the schematic. */
enum free_art {
	FREE_ART_TIP,      /* tip displacement now, mm (down positive) */
	FREE_ART_SWING,    /* recent peak |tip|, mm: what the eye sees as a blur */
	FREE_ART_FREQ,     /* damped natural frequency, Hz */
	FREE_ART_A,        /* spring position / L */
	FREE_ART_B,        /* added-mass position / L */
	FREE_ART_M,        /* added mass, kg */
	FREE_ART_DRUM_POS, /* paper position under the stylus, mm, 0..300 */
	FREE_ART_BURNING,  /* 1 while the stylus writes */
	FREE_ART_LOAD,     /* weight on the spring-test hanger, kg */
	FREE_ART_EXT,      /* its extension on the scale, mm */
	FREE_ART_STUCK,    /* 1 when friction holds the bar still */
	FREE_ART_N
};

/* Paper on the drum: one revolution. */
#define FREE_PAPER_MM 300.0

#endif
