/*
 * labs/modal_validate.c - STUB, to be written: validation.
 */
#include "modal_bench.h"

int modal_act_validate(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	(void)m, (void)argc, (void)argv, (void)out;
	*cause = xstrdup("validate: not built yet");
	return -1;
}

int modal_validate_step(lab_model *m, char **cause)
{
	(void)cause;
	m->task = MODAL_TASK_NONE;
	return 0;
}

void modal_validate_record(const lab_model *m, lab_reading *r, strbuf *out)
{
	(void)m, (void)r, (void)out;
}
