/*
 * tui/sessions.h - where a screen session's bench comes from (a file, the
 * autosave, or new) and how it is kept: the autosave, written every few
 * seconds while something changes and on every way out.
 */
#ifndef TUI_SESSIONS_H
#define TUI_SESSIONS_H

#include "../engine/thread.h"
#include "../saves/autosave.h"
#include "../saves/autosave_writer.h"
#include "tui.h"

/* The bench to work on. With resume, that session (its path for
 * messages); else the autosave at autosave (the slot this screen holds; NULL
 * when there is none) if there is one and the user (or opt->recover) takes
 * it; else a new bench. What happened goes to note. NULL when the user left
 * at the question (*cause NULL) or on failure. */
eng_bench *sessions_open(const lab_ops *lab, const eng_session *resume, const char *resume_path,
			 const tui_options *opt, const char *autosave, strbuf *note, char **cause);

typedef struct tui_saver {
	autosave_slot slot; /* slot.path NULL: autosave is off; why says why */
	char *why;
	autosave_writer *writer; /* formats and writes off the screen's path */
	size_t nlog, nreadings;  /* the session's size when last handed over */
	int saved; /* at least once */
} tui_saver;

/* Claims the bench's autosave slot (saves/autosave.h), before the session
 * is opened: another benchtop on the bench means another slot, and note
 * says so. */
void saver_init(tui_saver *s, const char *lab_id, strbuf *note);
void saver_free(tui_saver *s);
/* Autosaves when the session changed since the last time, or always with
 * force. The screen waits only for a copy of the session to be taken
 * (saves/autosave_writer.h); the writing is done in the background, and a
 * write that failed is told by the next call (0 when none has). With
 * force it waits until the session is on disk: 0, or -1 and *cause. */
int saver_save(tui_saver *s, eng_thread *t, int force, char **cause);
/* 1 and *cause (caller frees) when an autosave written in the background
 * has failed since the last look; never waits. */
int saver_failed(tui_saver *s, char **cause);
/* The autosave file, or NULL when there is none. */
const char *saver_path(const tui_saver *s);

#endif
