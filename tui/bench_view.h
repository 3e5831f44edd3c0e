/*
 * tui/bench_view.h - the bench screen: title row, schematic and controls,
 * every scope the bench has across the full width (side by side or stacked
 * as the room suits, tui/layout.h), readouts, status, message, key
 * hints and the command line at the bottom.
 *
 * It draws only what changed since the last frame: each element keeps what
 * it last put on the screen and is written again only when that differs.
 * Digital readouts, the clock and the status line change at most four times
 * a second, like a real digital meter; the screen underneath is free to run
 * at its own frame rate for the schematic and the trace.
 */
#ifndef TUI_BENCH_VIEW_H
#define TUI_BENCH_VIEW_H

#include "../engine/thread.h"

typedef struct bench_view bench_view;

enum bench_hints { HINTS_BENCH, HINTS_CMDLINE };

bench_view *bench_view_new(const lab_ops *lab, int fps);
void bench_view_free(bench_view *v);
/* Lays the screen out for its size and draws everything at the next frame
 * (after a resize, a closed pane, Ctrl-L). */
void bench_view_invalidate(bench_view *v);
/* Draws a frame from s at wall time now (seconds); 1 when it cleared and
 * drew everything (the command line is then drawn again). */
int bench_view_draw(bench_view *v, const eng_snapshot *s, double now);
/* The message line: a command's output or error, or completions (the
 * first line of text). A message longer than the line wraps onto up to
 * three rows, taken from the scopes while it shows. -1 when it does not
 * fit even so: the line is then left empty, for the caller to show it
 * whole elsewhere (a pane). */
int bench_view_message(bench_view *v, const char *text, int error);
void bench_view_hints(bench_view *v, enum bench_hints h);
/* The bottom row, where the command line goes. */
int bench_view_cmd_row(const bench_view *v);

#endif
