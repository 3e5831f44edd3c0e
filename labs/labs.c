/*
 * labs/labs.c - the list of benches. A bench not built yet is listed
 * (ready 0) so the chooser can say it is coming; every bench is built
 * now, and a new one is listed here with its own COMING line until it is.
 */
#include <string.h>

#include "forced.h"
#include "forklift.h"
#include "free.h"
#include "gear.h"
#include "lab.h"
#include "modal.h"
#include "servo.h"

/* A bench listed before it is built: COMING(ident, "title"). */
#define COMING(ident, name) \
	static const lab_ops lab_##ident = { .id = #ident, .title = name, .ready = 0 }

const lab_ops *const lab_all[] = { &lab_free, &lab_forced, &lab_gear,
				   &lab_servo, &lab_modal, &lab_forklift };
const size_t lab_count = sizeof lab_all / sizeof lab_all[0];

const lab_ops *lab_find(const char *id)
{
	for (size_t i = 0; i < lab_count; i++)
		if (strcmp(lab_all[i]->id, id) == 0)
			return lab_all[i];
	return NULL;
}
