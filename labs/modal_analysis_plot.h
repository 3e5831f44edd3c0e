/*
 * labs/modal_analysis_plot.h - what labs/modal_analysis.c (the readings,
 * the tables, the JSON, the discussion) and labs/modal_analysis_plot.c (the
 * MMIF plot, the FRF overlays, the rigid-body study) share: the results'
 * types and the plots. Private to the two. Named for the plot's file, so
 * that it is that file's header and the analysis above includes it: the
 * two files' includes and calls then all run one way.
 */
#ifndef LAB_MODAL_ANALYSIS_PLOT_H
#define LAB_MODAL_ANALYSIS_PLOT_H

#include "../engine/reading.h"
#include "modal.h"
#include "modal_fit.h"

#define MA_COLUMNS 78 /* the TUI's analysis pane */

/* The true structure of a reading's parameters: ok 0 when it cannot be
 * built (a parameter out of range). */
typedef struct ma_truth {
	int ok;
	modal_struct s;
	modal_modes md;
} ma_truth;

typedef struct ma_mode {
	double hz, zeta, m, lines;
	double phi[MODAL_MAXDOF], force[MODAL_MAXDOF];
	int truth; /* the true mode it is (nearest in frequency), -1 none */
} ma_mode;

/* A lowlevel reading. */
typedef struct ma_low {
	const lab_reading *r;
	char label[64];
	double p[MODAL_NPARAMS];
	int n;  /* masses */
	int nm; /* modes found */
	ma_mode mode[MODAL_MAXDOF];
	ma_truth t;
} ma_low;

/* The MMIF of the latest lowlevel reading: the smallest eigenvalue per line
 * and its dips. */
/* dips of the MMIF looked for at most: more than the modes, since a
 * stretch where the minimising force moves nothing (below the support
 * mode, on a noisy line) dips too, and must not crowd a mode out */
#define MA_MAX_DIPS 8

typedef struct ma_mmif {
	size_t n;
	double *f, *v;
	size_t ndips;
	double dip_hz[MA_MAX_DIPS], dip_v[MA_MAX_DIPS];
} ma_mmif;

/* The FRF overlays (labs/modal_analysis_plot.c). */
void ma_plot_mmif(const ma_mmif *mm, strbuf *out);
/* A validate reading's measured against identified driving points. */
void ma_plot_validate(const lab_reading *r, const char *label, strbuf *out);
/* True against neglected, mass-only and mass + support at mass 1's driving
 * point, synthesised from lo's modal table (its rigid or support mode from
 * the eigen-solution when the table lacks it). Nothing when lo's case has
 * no such mode. */
int ma_rigid_at(const ma_low *lo, double at[4], double *hz);
void ma_plot_rigid(const ma_low *lo, strbuf *out);


#endif
