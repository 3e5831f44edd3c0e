/*
 * tests/coming_lab.h - a bench that is listed but not built yet (ready 0),
 * found in the bench list at run time. A test of how benchtop treats a
 * coming bench must not name one: it would break the day that bench is
 * built. NULL once every bench is built: the caller then says so and leaves
 * out what needs one.
 */
#ifndef TEST_COMING_LAB_H
#define TEST_COMING_LAB_H

#include <stdio.h>

#include "../engine/bench.h"

static const lab_ops *coming_lab(void)
{
	for (size_t i = 0; i < lab_count; i++)
		if (!lab_all[i]->ready)
			return lab_all[i];
	printf("note: every bench is built: no coming bench to try\n");
	return NULL;
}

#endif
