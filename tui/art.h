/*
 * tui/art.h - a bench's animated schematic. Labs never draw; a bench that
 * has a schematic gets one in tui/NAME_art.c, which registers itself here
 * against the bench's lab_ops table, so that the screen finds it from the
 * bench with no list of schematics to keep beside the list of benches. The
 * bench screen leaves the space empty for a bench that has none yet.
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
	const lab_ops *lab; /* the bench it draws */
	/* The columns it needs to draw at all (0: it says nothing): the
	 * controls beside it take fewer columns, and more rows, rather than
	 * leave it less. */
	int min_w;
	void *(*create)(void);
	void (*destroy)(void *art);
	/* A region of the screen; everything is drawn at the next draw. */
	void (*place)(void *art, int y, int x, int h, int w);
	/* Draws the cells that changed since the last call. */
	void (*draw)(void *art, const lab_view *v, const art_clock *clk);
} tui_art_ops;

/* The schematic of lab (the very table, not one of the same name), or NULL. */
const tui_art_ops *art_for(const lab_ops *lab);

/* One registered schematic. */
typedef struct art_entry {
	const tui_art_ops *ops;
	struct art_entry *next;
} art_entry;
void art_register(art_entry *e);

/*
 * ART_REGISTER(ops), once at the end of tui/NAME_art.c, registers the
 * schematic ops before main() runs (a constructor: the objects are linked
 * whole, never from an archive, so every one's constructor runs). A second
 * schematic for the same bench is refused: the first stays.
 */
#define ART_REGISTER(ops)                                                                          \
	static art_entry ops##_entry = { &(ops), NULL };                                           \
	__attribute__((constructor)) static void ops##_register(void)                              \
	{                                                                                          \
		art_register(&ops##_entry);                                                        \
	}

#endif
