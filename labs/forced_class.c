/*
 * labs/forced_class.c - the forced bench in a class: what differs from one
 * student's rig to the next, and what a student reports.
 *
 * The spring is wound to its label within a few per cent, the disc's
 * unbalance is drilled to within several, the pivot's bearing runs freer
 * or stiffer from bar to bar, and a drum of oil is within its grade's band
 * of viscosity, which is wide. The spreads and the tolerances, and how
 * they were measured:
 * labs/forced.md, "Running a class".
 */
#include <math.h>

#include "../engine/session.h"
#include "forced.h"

const lab_vary forced_vary[FORCED_NVARY] = {
	[FORCED_VARY_K] = { "K", 0.02, "the spring's rate against its label K" },
	[FORCED_VARY_MUE] = { "mue", 0.08, "the disc's unbalance against its label mue" },
	[FORCED_VARY_AIR] = { "C_air", 0.10, "the air and the pivot's damping against C_air" },
	[FORCED_VARY_TELLUS] = { "mu_tellus", 0.30, "the Tellus oil's viscosity against its grade" },
	[FORCED_VARY_VITREA] = { "mu_vitrea", 0.30, "the Vitrea oil's viscosity against its grade" },
};

/* The bar's inertia and true K a^2 on the set-up the session started from
 * (labs/forced.md, "Model"). */
static void bar_of(const double *factor, const eng_session *s, double *I, double *ka2)
{
	const double *p = s->initial;

	*I = p[FORCED_MBAR] * p[FORCED_L] * p[FORCED_L] / 3 +
	     p[FORCED_MEX] * p[FORCED_DEX] * p[FORCED_DEX];
	*ka2 = p[FORCED_K] * factor[FORCED_VARY_K] * p[FORCED_A] * p[FORCED_A];
}

static int truth_wn(const double *factor, const eng_session *s, double *value, char **cause)
{
	double I, ka2;

	(void)cause;
	bar_of(factor, s, &I, &ka2);
	*value = sqrt(ka2 / I);
	return 0;
}

/* nu = C / (2 sqrt(K a^2 I)), C = C_air + c dc^2, the rig's own C_air; the oil's c from its
 * true viscosity at the session's first temperature, the oil at its mark. */
static int truth_zeta(const double *factor, const eng_session *s, int oil, double *value)
{
	const double *p = s->initial;
	double I, ka2, mu = 0, C;

	bar_of(factor, s, &I, &ka2);
	if (oil == FORCED_OIL_TELLUS)
		mu = FORCED_MU_TELLUS * factor[FORCED_VARY_TELLUS];
	else if (oil == FORCED_OIL_VITREA)
		mu = FORCED_MU_VITREA * factor[FORCED_VARY_VITREA];
	mu *= exp(-FORCED_VISC_PER_DEG * (p[FORCED_TEMP] - 20));
	C = FORCED_C_AIR * factor[FORCED_VARY_AIR] + FORCED_DASHPOT_KAPPA * mu * p[FORCED_DC] * p[FORCED_DC];
	*value = C / (2 * sqrt(ka2 * I));
	return 0;
}

static int truth_zeta_none(const double *factor, const eng_session *s, double *value, char **cause)
{
	(void)cause;
	return truth_zeta(factor, s, FORCED_OIL_NONE, value);
}

static int truth_zeta_tellus(const double *factor, const eng_session *s, double *value,
			     char **cause)
{
	(void)cause;
	return truth_zeta(factor, s, FORCED_OIL_TELLUS, value);
}

static int truth_zeta_vitrea(const double *factor, const eng_session *s, double *value,
			     char **cause)
{
	(void)cause;
	return truth_zeta(factor, s, FORCED_OIL_VITREA, value);
}

static int own_wn(const eng_session *s, double *value, char **cause)
{
	return forced_own_wn(s, "none", value, cause);
}

static int own_zeta_none(const eng_session *s, double *value, char **cause)
{
	return forced_own_zeta(s, "none", value, cause);
}

static int own_zeta_tellus(const eng_session *s, double *value, char **cause)
{
	return forced_own_zeta(s, "tellus", value, cause);
}

static int own_zeta_vitrea(const eng_session *s, double *value, char **cause)
{
	return forced_own_zeta(s, "vitrea", value, cause);
}

const lab_answer forced_answers[FORCED_NANSWERS] = {
	[FORCED_ANS_WN] = { "wn", "rad/s",
			    "the natural frequency p (of the disc, not the motor), from the sweep "
			    "with no oil (procedure 1 to 4)",
			    0.002, 0, truth_wn, own_wn },
	[FORCED_ANS_ZETA_NONE] = { "zeta_none", "",
				   "the damping ratio nu with no oil (procedure 1 to 4), from the "
				   "peak magnification (analysis 4)",
				   0.08, 0, truth_zeta_none, own_zeta_none },
	[FORCED_ANS_ZETA_TELLUS] = { "zeta_tellus", "",
				     "the damping ratio nu with Tellus (procedure 5), from the peak "
				     "magnification (analysis 4)",
				     0.08, 0, truth_zeta_tellus, own_zeta_tellus },
	[FORCED_ANS_ZETA_VITREA] = { "zeta_vitrea", "",
				     "the damping ratio nu with Vitrea (procedure 6), from the peak "
				     "magnification (analysis 4)",
				     0.08, 0, truth_zeta_vitrea, own_zeta_vitrea },
};
