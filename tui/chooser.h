/*
 * tui/chooser.h - the lab chooser: every bench in lab_all, the ones not
 * built yet marked "coming". Arrow keys or j/k and Enter, or type the id.
 */
#ifndef TUI_CHOOSER_H
#define TUI_CHOOSER_H

#include "../labs/lab.h"

/* The bench chosen, or NULL when the user quit (q) or a signal came. */
const lab_ops *chooser_run(void);

#endif
