/*
 * tui/lineedit.h - what the shell and the TUI command line share of GNU
 * readline: completion of commands, parameter names and choices for one
 * bench, and the history kept across runs in the data directory.
 */
#ifndef TUI_LINEEDIT_H
#define TUI_LINEEDIT_H

#include "../labs/lab.h"

/* Sets readline's completion to the commands and names of lab. */
void lineedit_init(const lab_ops *lab);
/* The NULL-terminated candidates for the word `text` that starts at byte
 * `start` of `line` (malloc'd; free each and the array). */
char **lineedit_candidates(const lab_ops *lab, const char *line, int start, const char *text);
/* Loads and saves the history in the data directory (saves/autosave.h) (quietly: a history that
 * cannot be kept is no reason to stop). */
void lineedit_history_load(void);
void lineedit_history_save(void);

#endif
