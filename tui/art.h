/*
 * tui/art.h - a bench's animated schematic. Labs never draw; a lab that has
 * a schematic gets one here, found by its id, and the bench screen leaves
 * the space empty for a lab that has none yet.
 */
#ifndef TUI_ART_H
#define TUI_ART_H

#include "../labs/lab.h"

/* How the screen shows time, which decides how motion is drawn. */
typedef struct art_clock {
	double scale; /* simulated seconds a wall second */
	int paused;
	int fps;
} art_clock;

typedef struct tui_art_ops {
	const char *lab_id;
	void *(*create)(void);
	void (*destroy)(void *art);
	/* A region of the screen; everything is drawn at the next draw. */
	void (*place)(void *art, int y, int x, int h, int w);
	/* Draws the cells that changed since the last call. */
	void (*draw)(void *art, const lab_view *v, const art_clock *clk);
} tui_art_ops;

/* The schematic of lab, or NULL. */
const tui_art_ops *art_for(const lab_ops *lab);

extern const tui_art_ops free_art_ops;
extern const tui_art_ops forced_art_ops;
extern const tui_art_ops gear_art_ops;

#endif
