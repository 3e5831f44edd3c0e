/*
 * tui/queue.h - what the screen says of the statements a `wait` (or an
 * action under way) holds back, and the way out of them: the status line
 * shows what is queued and for how long, and Esc or a first Ctrl-C drops
 * it all (engine/thread.h: eng_thread_cancel) and says what was dropped.
 */
#ifndef TUI_QUEUE_H
#define TUI_QUEUE_H

#include <stddef.h>

#include "../engine/thread.h"

/* 1 when anything is held: statements queued, or a `wait` whose time has
 * not run out (which would hold the next line typed). */
int queue_holding(const eng_snapshot *s);
/* The status line's account of what is held, into buf (n bytes), or ""
 * when nothing is. */
void queue_status(const eng_snapshot *s, char *buf, size_t n);
/* Cancels what is held and returns the message saying what went (caller
 * frees); NULL when nothing was held. */
char *queue_cancel(eng_thread *t);

#endif
