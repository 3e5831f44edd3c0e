/*
 * tests/unit/test_tui_art.c - each built bench finds its schematic from its
 * own lab_ops table, where the schematic registered itself: no second list
 * of benches, and nothing matched by name, so a table that only shares a
 * bench's id (a test's stand-in) gets none, and a second schematic for a
 * bench does not displace the first.
 */
#include "../labs/free.h"
#include "../labs/lab.h"
#include "../tui/art.h"
#include "check.h"

static void *no_create(void)
{
	return NULL;
}

int main(void)
{
	static const lab_ops stand_in = { .id = "free",
					  .title = "free, as a test builds it",
					  .ready = 1 };
	static const tui_art_ops second = { .lab = &lab_free, .create = no_create };
	static art_entry second_entry = { &second, NULL };
	const tui_art_ops *first;

	for (size_t i = 0; i < lab_count; i++) {
		const lab_ops *lab = lab_all[i];
		const tui_art_ops *art = art_for(lab);

		if (lab->ready)
			check(art && art->lab == lab && art->create && art->draw,
			      "%s: the bench's own table finds its schematic", lab->id);
		else
			check(!art, "%s: a coming bench has no schematic yet", lab->id);
	}
	check(
	    art_for(&stand_in) == NULL,
	    "a table that only shares the id \"free\" gets no schematic: it is found by the table");
	first = art_for(&lab_free);
	art_register(&second_entry);
	check(art_for(&lab_free) == first,
	      "a second schematic for the free bench leaves the first");
	return check_done();
}
