/*
 * labs/gear_class.c - the gear bench in a class: what differs from one
 * student's rig to the next, and what a student reports.
 *
 * Two gearboxes of one make churn their oil and mesh their teeth to within
 * a good fraction of the catalogue's figures: the fill, the seals, the
 * wear and the alignment differ from rig to rig. The motor is the rig's
 * own and is measured (W1), so it does not vary here. The spreads and the
 * tolerances, and how they were measured:
 * labs/gear.md, "Running a class".
 */
#include <math.h>

#include "../engine/session.h"
#include "gear.h"

const lab_vary gear_vary[GEAR_NVARY] = {
	[GEAR_VARY_CHURN] = { "churn", 0.25,
			      "the gears' no-load (churning) loss b0 + b1 N against the book" },
	[GEAR_VARY_MESH] = { "mesh", 0.25, "the meshes' loss 1 - eta_mesh against the book" },
};

/* The set-up every answer is for: the sheet's last run, 4 kg on the rod
 * level (lock 4) at 1800 rev/min, the oil warm. */
#define ANS_KG 4.0
#define ANS_RPM 1800.0

/* T = m g arm, with the session's first arm; the loss with the oil at the
 * warm rig's GEAR_T_REF, as the sheet's warm-up leaves it. */
static void truth_of(const double *factor, const eng_session *s, double *Lg, double *eta)
{
	double T = ANS_KG * GEAR_G * s->initial[GEAR_ARM], Po = T * 2 * M_PI * ANS_RPM / 60;

	*Lg = gear_loss_rig(ANS_RPM, T, GEAR_T_REF, factor);
	*eta = Po / (Po + *Lg);
}

static int truth_Lg(const double *factor, const eng_session *s, double *value, char **cause)
{
	double eta;

	(void)cause;
	truth_of(factor, s, value, &eta);
	return 0;
}

static int truth_eta(const double *factor, const eng_session *s, double *value, char **cause)
{
	double Lg;

	(void)cause;
	truth_of(factor, s, &Lg, value);
	return 0;
}

static int own_Lg(const eng_session *s, double *value, char **cause)
{
	double eta;

	return gear_own_point(s, ANS_KG, ANS_RPM, value, &eta, cause);
}

static int own_eta(const eng_session *s, double *value, char **cause)
{
	double Lg;

	return gear_own_point(s, ANS_KG, ANS_RPM, &Lg, value, cause);
}

const lab_answer gear_answers[GEAR_NANSWERS] = {
	[GEAR_ANS_LG] = { "Lg", "W",
			  "the gear loss L_g = W2 - W1 at 1800 rev/min with 4 kg (procedure 5)",
			  0.08, 0, truth_Lg, own_Lg },
	[GEAR_ANS_ETA] = { "eta", "",
			   "the efficiency eta = P_O / (P_O + L_g) at 1800 rev/min with 4 kg "
			   "(procedure 5), as a fraction",
			   0, 0.004, truth_eta, own_eta },
};
