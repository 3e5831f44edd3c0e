/* tui/chooser.c - the lab chooser. See chooser.h. */
#include "chooser.h"

#include <ctype.h>
#include <stdio.h>
#include <string.h>

#include "../saves/class.h"
#include "screen.h"

#define WAKE_MS 250 /* to notice a signal while nobody types */
#define LIST_Y 3

/* The benches offered: every bench, or in a class the class's own. */
#define MAX_OFFERED 64
typedef struct chooser {
	const lab_ops *list[MAX_OFFERED];
	size_t n;
	size_t sel;
	char typed[32];
	char msg[160];
} chooser;

static void draw(const chooser *c)
{
	char line[256];
	int y = LIST_Y;

	erase();
	if (class_joined)
		snprintf(line, sizeof line, " benchtop: choose a bench of the class %s",
			 class_joined->cls->name);
	else
		snprintf(line, sizeof line, " benchtop: choose a bench");
	screen_put(0, 0, COLS, line, EL_TITLE);
	screen_put(1, 0, COLS, " A virtual laboratory for mechanics of machines and vibration.",
		   EL_NORMAL);
	for (size_t i = 0; i < c->n; i++, y++) {
		const lab_ops *lab = c->list[i];
		enum screen_el el = i == c->sel ? EL_SELECT : lab->ready ? EL_NORMAL : EL_DIM;

		/* "coming" before the title, where a long title cannot push it
		 * off the screen. */
		snprintf(line, sizeof line, " %s %-9s %-8s %s", i == c->sel ? ">" : " ", lab->id,
			 lab->ready ? "" : "(coming)", lab->title);
		screen_put(y, 1, COLS - 2, line, el);
	}
	screen_put(y + 1, 1, COLS - 2, c->msg, EL_ERROR);
	screen_put_marked(LINES - 2, 0, COLS,
			  " \1Up\1/\1Down\1 or \1j\1/\1k\1 move  \1Enter\1 open  "
			  "or type the bench's name  \1q\1 quit",
			  EL_NORMAL, EL_KEY);
	snprintf(line, sizeof line, " bench: %s", c->typed);
	screen_put(LINES - 1, 0, COLS, line, EL_NORMAL);
}

/* Selects the first bench whose id starts with what was typed. */
static void match(chooser *c)
{
	size_t n = strlen(c->typed);

	for (size_t i = 0; i < c->n; i++)
		if (strncmp(c->list[i]->id, c->typed, n) == 0) {
			c->sel = i;
			c->msg[0] = '\0';
			return;
		}
	snprintf(c->msg, sizeof c->msg, "no bench starts with '%s'", c->typed);
}

/* Returns the bench to open, or NULL to stay. */
static const lab_ops *open_selected(chooser *c)
{
	const lab_ops *lab = c->list[c->sel];

	if (c->typed[0] && strcmp(c->typed, lab->id) != 0 && strncmp(lab->id, c->typed,
								     strlen(c->typed)) != 0) {
		snprintf(c->msg, sizeof c->msg, "no bench called '%s'", c->typed);
		return NULL;
	}
	if (!lab->ready) {
		snprintf(c->msg, sizeof c->msg, "the %s bench is coming: it is not built yet",
			 lab->id);
		return NULL;
	}
	return lab;
}

const lab_ops *chooser_run(void)
{
	chooser c = { 0 };
	int dirty = 1;

	for (size_t i = 0; i < lab_count && c.n < MAX_OFFERED; i++)
		if (!class_joined || class_has_lab(class_joined->cls, lab_all[i]->id))
			c.list[c.n++] = lab_all[i];
	if (!c.n)
		return NULL; /* a class of no bench benchtop has: class_open refuses one */
	/* Start on the first bench that works. */
	for (size_t i = 0; i < c.n; i++)
		if (c.list[i]->ready) {
			c.sel = i;
			break;
		}
	for (;;) {
		size_t n = strlen(c.typed);
		int ch;

		if (dirty) {
			if (!screen_too_small(1))
				draw(&c);
			screen_flush();
			dirty = 0;
		}
		ch = screen_getch(WAKE_MS);
		if (screen_signal)
			return NULL;
		if (ch == ERR)
			continue;
		dirty = 1;
		if (ch == KEY_RESIZE)
			continue;
		if (ch == KEY_UP || (ch == 'k' && !n)) {
			c.sel = c.sel ? c.sel - 1 : c.n - 1;
			c.typed[0] = c.msg[0] = '\0';
		} else if (ch == KEY_DOWN || (ch == 'j' && !n)) {
			c.sel = (c.sel + 1) % c.n;
			c.typed[0] = c.msg[0] = '\0';
		} else if (ch == '\r' || ch == '\n' || ch == KEY_ENTER) {
			const lab_ops *lab = open_selected(&c);

			if (lab)
				return lab;
		} else if ((ch == 'q' && !n) || (ch == 27 && !n)) {
			return NULL;
		} else if (ch == 27) {
			c.typed[0] = c.msg[0] = '\0';
		} else if (ch == KEY_BACKSPACE || ch == 127 || ch == 8) {
			if (n)
				c.typed[n - 1] = '\0';
			if (c.typed[0])
				match(&c);
			else
				c.msg[0] = '\0';
		} else if (ch == 12) {
			clearok(curscr, TRUE);
		} else if (ch < 0x80 && (isalnum(ch) || ch == '-' || ch == '_') &&
			   n + 1 < sizeof c.typed) {
			c.typed[n] = (char)ch;
			c.typed[n + 1] = '\0';
			match(&c);
		}
	}
}
