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
 *   labs/NAME.h                 what it shares: lab_NAME; enums indexing
 *                               its parameters, actions, readouts and
 *                               scopes; NAME_art, the struct its schematic
 *                               is drawn from
 *   labs/NAME.c                 the model and its const lab_ops lab_NAME
 *                               (labs/NAME_lab.c when the bench's own files
 *                               below it include NAME.h: NAME.h is then a
 *                               room of its own at the bottom of the bench,
 *                               not one with the file on top, and the
 *                               includes all run down: modal, servo,
 *                               forklift),
 *                               its tables sized with LAB_COUNT and LAB_FIT
 *                               (a bench past a ceiling does not compile);
 *                               its action table indexed by the enum, which
 *                               act() switches on; readouts that say their
 *                               face (a meter, a display); view() filling
 *                               them, its scopes and NAME_art (lab_art_put)
 *   labs/NAME_params.c          its parameter table, defaults in one place
 *   labs/NAME_sheet.c           its lab sheet
 *   labs/NAME_analysis.c        its analysis of a session's readings
 *   labs/NAME_class.c           what varies from rig to rig in a class
 *                               (lab_vary) and what a student reports
 *                               (lab_answer), its rows in benchtop-class(7)
 *   labs/NAME.md                its physics and procedure reference
 *   tui/NAME_art.c              its schematic, drawn from NAME_art, its
 *                               instruments placed with canvas_face, ending
 *                               in ART_REGISTER (no other tui/ file changes:
 *                               the screen finds it from lab_NAME, and lays
 *                               out its controls and every scope itself)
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
