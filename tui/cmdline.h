/*
 * tui/cmdline.h - the `:` command line on the bench screen: GNU readline's
 * callback interface fed with the keys curses reads, drawn on the bottom
 * row by curses. Tab completion and the history across runs are the line
 * shell's (tui/lineedit.h), so both front ends complete and remember alike.
 */
#ifndef TUI_CMDLINE_H
#define TUI_CMDLINE_H

#include "../labs/lab.h"

/* Readline's settings; before the screen starts, so that its terminal
 * set-up is done before curses's own. */
void cmdline_setup(void);
/* Completion for lab and the saved history. */
void cmdline_start(const lab_ops *lab);
/* Saves the history. */
void cmdline_end(void);

/* Opens the line on row y, w columns wide. */
void cmdline_open(int y, int w);
int cmdline_active(void);
/* A key for the open line. Returns the submitted line (caller frees) when
 * the key was Enter, else NULL; Esc closes the line without one. */
char *cmdline_key(int ch);
/* Draws the line again (after the screen was cleared). */
void cmdline_redraw(int y, int w);
/* Puts the terminal cursor where typing goes, or hides it when closed:
 * last thing before the frame is pushed. */
void cmdline_cursor(void);
/* Completions to show, or NULL (caller frees). */
char *cmdline_message(void);

#endif
