/*
 * labs/modal_decay.c - STUB, to be written: bursts, decays and the fit.
 */
#include "modal_bench.h"

int modal_act_burst(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	(void)m, (void)argc, (void)argv, (void)out;
	*cause = xstrdup("burst: not built yet");
	return -1;
}

int modal_burst_step(lab_model *m, char **cause)
{
	(void)cause;
	m->task = MODAL_TASK_NONE;
	return 0;
}

void modal_refit(lab_model *m)
{
	(void)m;
}

void modal_burst_record(const lab_model *m, lab_reading *r, strbuf *out)
{
	(void)m, (void)r, (void)out;
}
