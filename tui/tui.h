/*
 * tui/tui.h - the ncurses front end: the lab chooser and the bench screen.
 *
 * DESIGN
 * tui/ is what talks to a terminal: the screen (chooser, bench view,
 * schematics, scopes, panes), the readline line editor that the screen's
 * command line and the shell share (lineedit.h), and text made safe for a
 * terminal (output.h). It may include engine/, labs/ and saves/; never
 * cli/, which sits above it and starts it. Only tui/ draws.
 */
#ifndef TUI_H
#define TUI_H

#include "../engine/session.h"
#include "../labs/lab.h"

typedef struct tui_options {
	int fps;            /* frames a second, 1..60 (default 20) */
	unsigned long seed; /* used when seed_set */
	int seed_set;
	int recover;        /* 1: recover an autosave without asking, -1: never */
} tui_options;

/* Opens the bench screen on lab, or the chooser when lab is NULL, or
 * resumes a session read from a file (resume, path for messages). Returns the
 * process exit status. The terminal is restored on every way out. */
int tui_main(const lab_ops *lab, const eng_session *resume, const char *resume_path,
	     const tui_options *opt);
/* 1 when the terminal can run the screen; otherwise 0 and *why says why
 * (TERM=dumb, not a terminal, no terminfo entry). */
int tui_usable(const char **why);

#endif
