/*
 * tui/paper.h - the paper view: a bench's scope over the whole screen, to
 * be read as the real paper is read with a rule, or a CRO's trace with its
 * cursors.
 *
 * It shows the latest recorded trace of the scope (the paper once torn off
 * the drum, at the trace's full resolution), or the live scope's bins when
 * nothing of it is recorded (a CRO, whose readings keep no trace): zoomed
 * and panned along x in steps of 1, 2 and 5 units a column, down to the
 * data's own spacing, and down y by half-rows; a rule on both axes, the
 * base line (y = 0), each cycle numbered at its peak and trough where the
 * lab's peaks hook marks them (engine/lab.h), and a cursor whose column's
 * x and y are read out, with a mark and the differences from it, as a
 * scope's two cursors (and 1/dx when x is time).
 *
 * Its data are taken once when it opens: the recorded trace is copied out
 * in the engine thread, which owns the session (eng_thread_call); the live
 * bins are the screen's own snapshot. Closed, it costs nothing; open on a
 * recorded trace, it draws only when a key moves it.
 */
#ifndef TUI_PAPER_H
#define TUI_PAPER_H

#include "../engine/thread.h"

typedef struct paper paper;

/* The paper view of lab's first scope, reading the live bins from *snap
 * (the screen's snapshot, which must outlive the view and be kept fresh).
 * NULL with *why when the bench has no scope. */
paper *paper_open(const lab_ops *lab, eng_thread *t, const eng_snapshot *snap, const char **why);
void paper_free(paper *p);
/* Handles a key: 1 when it closes the view (q, Esc, p). */
int paper_key(paper *p, int ch);
/* Draws the whole screen when anything changed (a key, a new snapshot of
 * a live scope), or always with full. */
void paper_draw(paper *p, int full);

#endif
