/*
 * labs/modal_class.c - the modal bench in a class: what differs from one
 * student's structure to the next, and what a student reports.
 *
 * The chain's coil springs are wound to their labels within a few per
 * cent each, its damping (the joints' and the springs' own) is known to a
 * fifth or so, and a cubic spring, a thin beam's or a wire's stiffening,
 * varies most. Each factor multiplies the value the structure is built
 * from (labs/modal_model.c, modal_rig_params), so the labels, which params
 * and the readings show, stay nominal. The cubic is not asked for: on the
 * sheet's procedure mode 2's fit was made on 11 rigs of 17 only (the
 * 512 s test lost the support mode on the others) and its direct cubic
 * was up to 45 % out where it was. The spreads and the tolerances, and
 * how they were measured: labs/modal.md, "Running a class".
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../engine/session.h"
#include "modal.h"

/* The answers' tolerances: the sheet's 512 s test gave the flexible
 * modes within 0.021 % and mode 2's damping within 0.55 % on every corner
 * of the spreads (labs/modal.md, "Running a class"). */
#define MODAL_F_TOL    0.001 /* a flexible mode's frequency */
#define MODAL_ZETA_TOL 0.02  /* mode 2's damping ratio */

const lab_vary modal_vary[MODAL_NVARY] = {
	[MODAL_VARY_K12] = { "k12", 0.06, "the spring between masses 1 and 2 against its label k12" },
	[MODAL_VARY_K23] = { "k23", 0.06, "the spring between masses 2 and 3 against its label k23" },
	[MODAL_VARY_ZETA] = { "zeta", 0.25,
			      "the structure's own damping against its label zeta (not the "
			      "supports' dashpots)" },
	[MODAL_VARY_KNL] = { "knl", 0.25, "the cubic spring's coefficient against its label knl" },
};

/* The parameters a reading must share with the session's start to be of
 * the same structure: the case and everything that builds its M, K, C. */
static const size_t structure[] = { MODAL_CASE, MODAL_M1, MODAL_M2, MODAL_M3, MODAL_K12,
				    MODAL_K23,  MODAL_KS, MODAL_CS, MODAL_ZETA, MODAL_K1,
				    MODAL_K2,   MODAL_DETUNE };

/* 1 when reading r was taken on the structure the session started with. */
static int same_setup(const lab_reading *r, const double *p)
{
	for (size_t k = 0; k < sizeof structure / sizeof structure[0]; k++) {
		const lab_param *q = &modal_params[structure[k]];
		size_t i = structure[k];

		if (q->kind == LAB_CHOICE) {
			const char *w = reading_word(r, q->name);

			if (!w || strcmp(w, q->choices[(int)p[i]]) != 0)
				return 0;
		} else if (reading_get(r, q->name, NAN) != p[i]) {
			return 0;
		}
	}
	return 1;
}

static int is_kind(const lab_reading *r, const char *kind)
{
	const char *w = reading_word(r, "kind");

	return w && strcmp(w, kind) == 0;
}

/* The index of the last lowlevel reading on the session's first
 * structure; -1 when none. */
static long last_lowlevel(const eng_session *s)
{
	for (size_t k = s->nreadings; k-- > 0;)
		if (is_kind(s->readings[k], "lowlevel") && same_setup(s->readings[k], s->initial))
			return (long)k;
	return -1;
}

int modal_own_mode(const eng_session *s, int mode, double *hz, double *zeta, char **cause)
{
	long k = last_lowlevel(s);
	char name[32];

	if (k < 0) {
		*cause = xasprintf("no low-level test recorded on the structure the session started "
				   "with (procedure 1: random 0.2 64; record)");
		return -1;
	}
	snprintf(name, sizeof name, "mode%d_hz", mode);
	*hz = reading_get(s->readings[k], name, NAN);
	snprintf(name, sizeof name, "mode%d_zeta", mode);
	*zeta = reading_get(s->readings[k], name, NAN);
	if (!isfinite(*hz) || !isfinite(*zeta)) {
		*cause = xasprintf("the last low-level test on this structure did not find mode %d",
				   mode);
		return -1;
	}
	return 0;
}

/* The rig's linear modes on the set-up the session started with. */
static int rig_modes(const double *factor, const eng_session *s, int mode, modal_modes *md,
		     char **cause)
{
	double q[MODAL_NPARAMS];
	modal_struct st;

	modal_rig_params(s->initial, factor, q);
	if (modal_struct_build(q, &st, cause) || modal_modes_solve(&st, md, cause))
		return -1;
	if (mode > md->n) {
		*cause = xasprintf("the %s structure has no mode %d",
				   modal_params[MODAL_CASE].choices[st.kase], mode);
		return -1;
	}
	return 0;
}

static int truth_f(const double *factor, const eng_session *s, int mode, double *v, char **cause)
{
	modal_modes md;

	if (rig_modes(factor, s, mode, &md, cause))
		return -1;
	*v = md.freq_hz[mode - 1];
	return 0;
}

static int truth_f2(const double *factor, const eng_session *s, double *v, char **cause)
{
	return truth_f(factor, s, 2, v, cause);
}

static int truth_f3(const double *factor, const eng_session *s, double *v, char **cause)
{
	return truth_f(factor, s, 3, v, cause);
}

/* The structure's modal damping c_r / (2 m_r omega_r), the supports'
 * dashpots in it; the shakers' armatures are not (the gauges read the
 * force after them). */
static int truth_zeta2(const double *factor, const eng_session *s, double *v, char **cause)
{
	modal_modes md;

	if (rig_modes(factor, s, 2, &md, cause))
		return -1;
	*v = md.zeta[1];
	return 0;
}

static int own_f2(const eng_session *s, double *v, char **cause)
{
	double z;

	return modal_own_mode(s, 2, v, &z, cause);
}

static int own_f3(const eng_session *s, double *v, char **cause)
{
	double z;

	return modal_own_mode(s, 3, v, &z, cause);
}

static int own_zeta2(const eng_session *s, double *v, char **cause)
{
	double hz;

	return modal_own_mode(s, 2, &hz, v, cause);
}

const lab_answer modal_answers[MODAL_NANSWERS] = {
	[MODAL_ANS_F2] = { "f2", "Hz",
			   "mode 2's natural frequency (the first flexible mode), from the last "
			   "low-level test (procedure 2)",
			   MODAL_F_TOL, 0, truth_f2, own_f2 },
	[MODAL_ANS_F3] = { "f3", "Hz",
			   "mode 3's natural frequency, from the last low-level test (procedure 2)",
			   MODAL_F_TOL, 0, truth_f3, own_f3 },
	[MODAL_ANS_ZETA2] = { "zeta2", "",
			      "mode 2's damping ratio (a fraction, 0.02 for 2 %), from the last "
			      "low-level test (procedure 2)",
			      MODAL_ZETA_TOL, 0, truth_zeta2, own_zeta2 },
};
