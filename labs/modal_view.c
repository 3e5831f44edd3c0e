/*
 * labs/modal_view.c - STUB, to be written: the screen's view.
 */
#include "modal_bench.h"

void modal_view(const lab_model *m, lab_view *v)
{
	(void)m, (void)v;
}
