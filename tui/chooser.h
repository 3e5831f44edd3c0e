/*
 * tui/chooser.h - the lab chooser: every bench in lab_all, the ones not
 * built yet marked "coming". Arrow keys or j/k and Enter, or type the id.
 * In the kiosk, the student's own saved sessions follow the benches
 * (tui/kiosk.h): no path can be typed there, so this is how one is opened
 * again.
 */
#ifndef TUI_CHOOSER_H
#define TUI_CHOOSER_H

#include "../engine/session.h"
#include "../labs/lab.h"

/* The bench chosen, or NULL when the user quit (q) or a signal came. When
 * a saved session was chosen (the kiosk only), *resume is it, read as
 * `benchtop open FILE` reads one, and *resume_path its file (caller frees
 * both); otherwise both are NULL. */
const lab_ops *chooser_run(eng_session **resume, char **resume_path);

#endif
