/* tui/art.c - which bench has which schematic. See art.h. */
#include "art.h"

#include <string.h>

static const tui_art_ops *const arts[] = { &free_art_ops, &forced_art_ops, &gear_art_ops };

const tui_art_ops *art_for(const lab_ops *lab)
{
	for (size_t i = 0; i < sizeof arts / sizeof *arts; i++)
		if (strcmp(arts[i]->lab_id, lab->id) == 0)
			return arts[i];
	return NULL;
}
