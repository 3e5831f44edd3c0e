/*
 * tui/messages.h - the messages the bench screen has shown, kept so that
 * none is lost to the one message line: the last MESSAGES_KEEP of them,
 * each with the simulated time it came at, for the history pane (the `m`
 * key, as tmux's `~` shows its messages and vim's :messages its own); and
 * the wrapping of a message too long for one row.
 */
#ifndef TUI_MESSAGES_H
#define TUI_MESSAGES_H

#include <stddef.h>

#define MESSAGES_KEEP 500

typedef struct messages messages;

messages *messages_new(void);
void messages_free(messages *m);
/* Keeps text (it may hold newlines: a table) as said at tick; the oldest
 * goes once MESSAGES_KEEP are kept. */
void messages_add(messages *m, long tick, const char *text, int error);
size_t messages_count(const messages *m);
/* The history as the pane shows it, oldest first (caller frees). */
char *messages_text(const messages *m);

/* Breaks text (one line) into rows of at most w columns, at spaces where
 * it can: returns how many rows, and when rows is not NULL the byte
 * offset and length of each of the first max of them. */
int messages_wrap(const char *text, int w, size_t *off, size_t *len, int max);

#endif
