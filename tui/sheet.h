/*
 * tui/sheet.h - a scrolling pane of text over the bench: the lab sheet, the
 * analysis, the output of a command too long for the message line.
 */
#ifndef TUI_SHEET_H
#define TUI_SHEET_H

typedef struct sheet sheet;

sheet *sheet_new(const char *title, const char *text);
void sheet_free(sheet *p);
/* Handles a key: 1 when it closes the pane (q, Esc), else 0. */
int sheet_key(sheet *p, int ch);
/* Draws the pane over rows y .. y+h-1 (its footer is the last of them);
 * only when it scrolled, changed size or was invalidated. */
void sheet_draw(sheet *p, int y, int h, int w);
void sheet_invalidate(sheet *p);
/* Opens at the end (the newest of a history) when next drawn. */
void sheet_scroll_end(sheet *p);

#endif
