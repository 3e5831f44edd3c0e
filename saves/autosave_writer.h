/*
 * saves/autosave_writer.h - autosaves written off the screen's path.
 *
 * Formatting a session takes time in proportion to it: some 300 ms for a
 * free session of a hundred traced readings, 15 MB of text. The screen
 * must not wait for that, nor the engine thread that owns the session. So
 * an autosave is two steps, as in redis's bio.c: between two ticks the
 * engine thread takes a copy of the session (autosave_copy_of), which costs
 * a copy of the log's text and of the reading pointers, not of the
 * readings; then a thread of the writer's own formats the copy and writes it
 * (save_atomic), while the screen and the clock carry on.
 *
 * The copy shares the session's readings, which is safe because a reading
 * is never changed or freed once it is in a session, until the session is
 * freed (engine/session.h): every copy must be written, and the writer
 * waited for (autosave_writer_wait or _stop), before the session goes.
 */
#ifndef SAVE_AUTOSAVE_WRITER_H
#define SAVE_AUTOSAVE_WRITER_H

#include "../engine/session.h"

typedef struct autosave_copy autosave_copy;
typedef struct autosave_writer autosave_writer;

/* A copy of s to write, taken where s is not changing (in the engine
 * thread, between ticks). Free with autosave_copy_free, never
 * session_free: the readings are s's. */
autosave_copy *autosave_copy_of(const eng_session *s);
void autosave_copy_free(autosave_copy *c);

/* A writer of autosaves to path, on a thread of its own that blocks the
 * signals from outside (engine/thread.h), so that they still reach the
 * screen. NULL and *cause when the thread cannot start. */
autosave_writer *autosave_writer_start(const char *path, char **cause);
/* Hands c to the writer, which frees it, and returns at once. A copy still
 * waiting its turn is dropped for c: a session only grows, so c holds all
 * it held. */
void autosave_writer_put(autosave_writer *w, autosave_copy *c);
/* Waits until every copy put has been written. 0, or -1 and *cause when
 * the last of them failed. */
int autosave_writer_wait(autosave_writer *w, char **cause);
/* 1 and *cause (caller frees) when a write has failed since the last call
 * (the latest failure); 0 when none has. Never waits for a write. */
int autosave_writer_failed(autosave_writer *w, char **cause);
/* Waits for what is under way, then stops and frees the writer. */
void autosave_writer_stop(autosave_writer *w);

#endif
