/*
 * labs/lab.h - the benches: the list of them, in chooser order.
 *
 * DESIGN
 * labs/ is the floor of the benches. Each bench implements the lab
 * interface of engine/lab.h with models built from engine's kit (ode.h,
 * noise.h, reading.h, util.h); the runner in engine/ drives it through that
 * table without knowing it. labs/ may include engine/ and nothing above it:
 * never saves/, tui/ or cli/. A bench never draws and never opens a file.
 *
 * A bench NAME is, and adding one means exactly:
 *   labs/NAME.c, NAME.h        the model and its const lab_ops lab_NAME
 *   labs/NAME_params.c          its parameter table, defaults in one place
 *   labs/NAME_sheet.c           its lab sheet
 *   labs/NAME_analysis.c        its analysis of a session's readings
 *   labs/NAME.md                its physics and procedure reference
 *   tui/NAME_art.c              its schematic, drawn from its view
 *   one line in lab_all[] (labs/labs.c)
 *   tests/unit/test_NAME*.c, tests/cli/NAME.sh, tests/tui/NAME.sh
 */
#ifndef LABS_LAB_H
#define LABS_LAB_H

#include "../engine/lab.h"

/* Every bench, built or coming, in chooser order. */
extern const lab_ops *const lab_all[];
extern const size_t lab_count;
/* The bench called id, NULL if none. */
const lab_ops *lab_find(const char *id);

#endif
