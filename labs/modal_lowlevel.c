/*
 * labs/modal_lowlevel.c - STUB, to be written: the low-level tests.
 */
#include "modal_bench.h"

#include <stdlib.h>
#include <string.h>

int modal_act_random(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	(void)m, (void)argc, (void)argv, (void)out;
	*cause = xstrdup("random: not built yet");
	return -1;
}

int modal_act_stepped(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	(void)m, (void)argc, (void)argv, (void)out;
	*cause = xstrdup("stepped: not built yet");
	return -1;
}

int modal_act_appropriate(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	(void)m, (void)argc, (void)argv, (void)out;
	*cause = xstrdup("appropriate: not built yet");
	return -1;
}

int modal_lowlevel_step(lab_model *m, char **cause)
{
	(void)cause;
	m->task = MODAL_TASK_NONE;
	return 0;
}

void modal_lowlevel_record(const lab_model *m, lab_reading *r, strbuf *out)
{
	(void)m, (void)r, (void)out;
}

void modal_found_free(modal_found *f)
{
	frf_free(&f->frf);
	free(f->mmif);
	memset(f, 0, sizeof *f);
}
