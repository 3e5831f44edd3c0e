/*
 * tui/dialog.h - a question in a small box in the middle of the screen,
 * answered with one key.
 */
#ifndef TUI_DIALOG_H
#define TUI_DIALOG_H

/* Shows text (wrapped to fit) and waits for one of the keys in keys.
 * Returns that key, or 0 when a signal came. */
int dialog_ask(const char *text, const char *keys);

#endif
