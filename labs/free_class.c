/*
 * labs/free_class.c - the free bench in a class: what differs from one
 * student's rig to the next, and what a student reports.
 *
 * The spring is wound to its label within a few per cent; the dashpot's
 * oil and the pivot's bearing differ far more from bar to bar. The
 * spreads: labs/free.md, "Running a class".
 */
#include "../engine/session.h"
#include "free.h"

const lab_vary free_vary[FREE_NVARY] = {
	[FREE_VARY_K] = { "K", 0.10, "the spring's rate against its label K" },
	[FREE_VARY_C] = { "c", 0.25, "the viscous damping against its setting c" },
	[FREE_VARY_TF] = { "Tf", 0.25, "the dry friction against its setting Tf" },
};

/* The spring the session started on, as it truly is. */
static int truth_K(const double *factor, const eng_session *s, double *value, char **cause)
{
	(void)cause;
	*value = s->initial[FREE_K] * factor[FREE_VARY_K];
	return 0;
}

static int own_K(const eng_session *s, double *value, char **cause)
{
	return free_spring_rate(s, value, cause);
}

const lab_answer free_answers[FREE_NANSWERS] = {
	[FREE_ANS_K] = { "K", "N/m", "the spring's stiffness, from the spring test", 0.03, 0,
			 truth_K, own_K },
};
