/*
 * tui/sessions.h - where a screen session's bench comes from (a file, the
 * autosave, or new) and how it is kept: the autosave, written every few
 * seconds while something changes and on every way out.
 */
#ifndef TUI_SESSIONS_H
#define TUI_SESSIONS_H

#include "../engine/thread.h"
#include "tui.h"

/* The bench to work on. With resume, that session (its path for
 * messages); else the autosave of lab if there is one and the user (or
 * opt->recover) takes it; else a new bench. What happened goes to note.
 * NULL when the user left at the question (*cause NULL) or on failure. */
eng_bench *sessions_open(const lab_ops *lab, const eng_session *resume, const char *resume_path,
			 const tui_options *opt, strbuf *note, char **cause);

typedef struct tui_saver {
	char *path; /* NULL: autosave is off (no data directory); why is in note */
	size_t nlog, nreadings;
	int saved; /* at least once */
} tui_saver;

void saver_init(tui_saver *s, const char *lab_id, strbuf *note);
void saver_free(tui_saver *s);
/* Writes the autosave when the session changed since the last one, or
 * always with force. 0, or -1 and *cause. */
int saver_save(tui_saver *s, eng_thread *t, int force, char **cause);

#endif
