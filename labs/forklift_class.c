/*
 * labs/forklift_class.c - the forklift bench in a class: what differs from
 * one student's truck to the next.
 *
 * Tyres and a cylinder's oil differ from truck to truck: each of the
 * hidden truck's six values is the reference truck's times the rig's
 * factor, the stiffnesses within 20 %, the dampings 25 %, all well inside
 * the fit's bounds (forklift_params.c), so that the fit can find any rig.
 *
 * The answer is the cylinder's stiffness k3 as the sheet's step 5 (the
 * elastic fit) finds it: the rigid fit of step 3 lands 20 % off on the
 * reference truck itself, the real truck's softer nonlinear cylinder
 * taken up by the rigid model. The cylinder's damping c3 and the tyres'
 * four are not asked: at some corners of the spreads the same fit is as
 * far off them as one rig is from the next (the figures in
 * labs/forklift.md, "Running a class").
 */
#include "../engine/session.h"
#include "forklift.h"
#include "forklift_bench.h"

/* k3 within 10 %: the sheet's elastic fit came within 8.5 % at every
 * corner measured (the worst the stiff cylinder on soft front tyres),
 * within 3 % at the others; half the spread, so a neighbour's k3 is
 * mostly wrong. */
#define FORKLIFT_K3_TOL 0.10

const lab_vary forklift_vary[FORKLIFT_NVARY] = {
	{ "k1", 0.20, "the front tyres' stiffness against the reference truck's" },
	{ "k2", 0.20, "the rear tyres' stiffness against the reference truck's" },
	{ "k3", 0.20, "the tilting cylinder's stiffness against the reference truck's" },
	{ "c1", 0.25, "the front tyres' damping against the reference truck's" },
	{ "c2", 0.25, "the rear tyres' damping against the reference truck's" },
	{ "c3", 0.25, "the tilting cylinder's damping against the reference truck's" },
};

/* The rig's own cylinder, whatever truck the session put in with `truck`
 * later: the answer is about the student's truck, and own() takes no fit
 * made after a `truck`. */
static int truth_k3(const double *factor, const eng_session *s, double *value, char **cause)
{
	(void)s;
	(void)cause;
	*value = forklift_truck_default[FORKLIFT_K3] * factor[FORKLIFT_K3];
	return 0;
}

static int own_k3(const eng_session *s, double *value, char **cause)
{
	return forklift_elastic_fit(s, FORKLIFT_K3 - FORKLIFT_K1, value, cause);
}

const lab_answer forklift_answers[FORKLIFT_NANSWERS] = {
	[FORKLIFT_ANS_K3] = { "k3", "N/m",
			      "the tilting cylinder's stiffness, from the elastic model's fit "
			      "(step 5: set model fe, elements 10, fit)",
			      FORKLIFT_K3_TOL, 0, truth_k3, own_k3 },
};
