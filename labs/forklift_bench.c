/*
 * labs/forklift_bench.c - what the forklift bench's files share: the truck
 * its parameters describe, its lines for the front end, and what every
 * reading keeps of the parameters (labs/forklift_bench.h).
 */
#include "forklift_bench.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

const char *const forklift_six[FKF_NP] = { "k1", "k2", "k3", "c1", "c2", "c3" };

void forklift_tell(lab_model *m, const char *fmt, ...)
{
	va_list ap;

	va_start(ap, fmt);
	sb_vprintf(&m->said, fmt, ap);
	va_end(ap);
	sb_addc(&m->said, '\n');
}

int forklift_elastic(const lab_model *m)
{
	return (int)m->p[FORKLIFT_MODEL] == FORKLIFT_FE;
}

void forklift_truck_of(const lab_model *m, const double *p6, fk_truck *t)
{
	const double deg = M_PI / 180;
	const double *p = m->p;

	/* the beam's damping is the model's own, not a parameter: the
	 * reference's truck gives it */
	fk_truck_defaults(t);
	if (!p6)
		p6 = p + FORKLIFT_K1;
	t->k1 = p6[FKF_K1];
	t->k2 = p6[FKF_K2];
	t->k3 = p6[FKF_K3];
	t->c1 = p6[FKF_C1];
	t->c2 = p6[FKF_C2];
	t->c3 = p6[FKF_C3];
	t->m = p[FORKLIFT_M];
	t->m1 = p[FORKLIFT_M1];
	t->m2 = p[FORKLIFT_M2];
	t->IC = p[FORKLIFT_IC];
	t->IB = p[FORKLIFT_IB];
	t->l1 = p[FORKLIFT_L1];
	t->l2 = p[FORKLIFT_L2];
	t->l3 = p[FORKLIFT_L3];
	t->l6 = p[FORKLIFT_L6];
	t->h3 = p[FORKLIFT_H3];
	t->h4 = p[FORKLIFT_H4];
	t->L = p[FORKLIFT_L];
	t->alpha = p[FORKLIFT_ALPHA] * deg;
	t->beta = p[FORKLIFT_BETA] * deg;
	t->BC = p[FORKLIFT_BC];
	t->E = p[FORKLIFT_E];
	t->rho = p[FORKLIFT_RHO];
	t->A = p[FORKLIFT_A];
	t->Iy = p[FORKLIFT_IY];
	t->zd = p[FORKLIFT_ZD];
	t->I2 = p[FORKLIFT_I2];
	t->N = (int)p[FORKLIFT_ELEMENTS];
}

void forklift_put_params(const lab_model *m, lab_reading *r)
{
	for (size_t i = 0; i < FORKLIFT_NPARAMS; i++) {
		const lab_param *p = &forklift_params[i];

		if (p->kind == LAB_CHOICE)
			reading_text(r, p->name, p->choices[(int)m->p[i]]);
		else
			reading_num(r, p->name, m->p[i]);
	}
}

char *forklift_busy_cause(const lab_model *m)
{
	if (m->task == FORKLIFT_TASK_FIT)
		return xstrdup("a fit is under way: wait for it to end, or type fit stop");
	return xasprintf("the knock is being recorded (%.1f s left): wait for it to end",
			 (double)(m->bump_tick + (long)(FORKLIFT_T * LAB_TICKS_PER_S) - m->tick) /
			     LAB_TICKS_PER_S);
}
