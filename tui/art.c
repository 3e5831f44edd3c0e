/* tui/art.c - the schematics that registered themselves, found by the
 * bench's table. See art.h. */
#include "art.h"

/* Filled by the constructors before main(), read only afterwards: no lock. */
static art_entry *arts;

void art_register(art_entry *e)
{
	if (art_for(e->ops->lab))
		return;
	e->next = arts;
	arts = e;
}

const tui_art_ops *art_for(const lab_ops *lab)
{
	for (const art_entry *e = arts; e; e = e->next)
		if (e->ops->lab == lab)
			return e->ops;
	return NULL;
}
