/* tui/chooser.c - the lab chooser. See chooser.h. */
#include "chooser.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../engine/text.h"
#include "../saves/class.h"
#include "kiosk.h"
#include "screen.h"

#define WAKE_MS 250 /* to notice a signal while nobody types */
#define LIST_Y 3

/* The benches offered: every bench, or in a class the class's own. */
#define MAX_OFFERED 64
/* The kiosk's saved sessions read at most: more than any screen shows. */
#define MAX_SAVED 40
typedef struct chooser {
	const lab_ops *list[MAX_OFFERED];
	size_t n;
	kiosk_saved saved[MAX_SAVED]; /* after the benches, newest first */
	size_t nsaved;
	size_t sel; /* below n a bench, from n a saved session */
	char typed[KIOSK_SAVE_MAX + 1]; /* a bench's id or a saved session's name */
	char msg[160];
} chooser;

/* The saved sessions the screen has rooms for: below the benches, a
 * blank row and their heading; then a blank row, the message and the two
 * rows of the foot. */
static size_t saved_shown(const chooser *c)
{
	int rows = LINES - (LIST_Y + (int)c->n + 2) - 4;

	return rows <= 0 ? 0 : (size_t)rows < c->nsaved ? (size_t)rows : c->nsaved;
}

static size_t items(const chooser *c)
{
	return c->n + saved_shown(c);
}

/* The id of item i, as typed to choose it. */
static const char *item_id(const chooser *c, size_t i)
{
	return i < c->n ? c->list[i]->id : c->saved[i - c->n].name;
}

/* A saved session's row: its name (the student's, but read from the
 * disk, so made visible), bench and when it was saved, or why it cannot
 * be opened. */
static void draw_saved(const chooser *c, size_t k, int y)
{
	const kiosk_saved *v = &c->saved[k];
	char *name = text_visible(v->name, 0), *why = v->why ? text_visible(v->why, 0) : NULL;
	char when[32], line[512];
	struct tm tm;
	int sel = c->n + k == c->sel;

	if (!localtime_r(&v->when, &tm) || !strftime(when, sizeof when, "%Y-%m-%d %H:%M", &tm))
		snprintf(when, sizeof when, "?");
	if (v->lab)
		snprintf(line, sizeof line, " %s %-16s %-8s saved %s", sel ? ">" : " ", name,
			 v->lab->id, when);
	else
		snprintf(line, sizeof line, " %s %-16s cannot be opened: %s", sel ? ">" : " ", name,
			 why);
	screen_put(y, 1, COLS - 2, line, sel ? EL_SELECT : v->lab ? EL_NORMAL : EL_DIM);
	free(name);
	free(why);
}

static void draw(const chooser *c)
{
	char line[256];
	int y = LIST_Y;
	size_t shown = saved_shown(c);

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
	if (shown) {
		y++;
		screen_put(y++, 1, COLS - 2, " your saved sessions:", EL_NORMAL);
		for (size_t k = 0; k < shown; k++, y++)
			draw_saved(c, k, y);
	}
	screen_put(y + 1, 1, COLS - 2, c->msg, EL_ERROR);
	screen_put_marked(LINES - 2, 0, COLS,
			  c->nsaved ? " \1Up\1/\1Down\1 or \1j\1/\1k\1 move  \1Enter\1 open  "
				      "or type its name  \1q\1 quit"
				    : " \1Up\1/\1Down\1 or \1j\1/\1k\1 move  \1Enter\1 open  "
				      "or type the bench's name  \1q\1 quit",
			  EL_NORMAL, EL_KEY);
	snprintf(line, sizeof line, c->nsaved ? " open: %s" : " bench: %s", c->typed);
	screen_put(LINES - 1, 0, COLS, line, EL_NORMAL);
}

/* Selects the first bench (then saved session) whose id starts with what
 * was typed. */
static void match(chooser *c)
{
	size_t n = strlen(c->typed);

	for (size_t i = 0; i < items(c); i++)
		if (strncmp(item_id(c, i), c->typed, n) == 0) {
			c->sel = i;
			c->msg[0] = '\0';
			return;
		}
	snprintf(c->msg, sizeof c->msg, c->nsaved ? "nothing starts with '%s'"
						  : "no bench starts with '%s'", c->typed);
}

/* The saved session selected, read to be resumed; NULL to stay, with the
 * reason in the message. */
static const lab_ops *open_saved(chooser *c, eng_session **resume, char **resume_path)
{
	const kiosk_saved *v = &c->saved[c->sel - c->n];
	char *cause = NULL, *shown;
	eng_session *s = kiosk_saved_open(v, &cause);

	if (!s) {
		shown = text_visible(cause, 0);
		snprintf(c->msg, sizeof c->msg, "%s", shown);
		free(shown);
		free(cause);
		return NULL;
	}
	*resume = s;
	*resume_path = xstrdup(v->path);
	return s->lab;
}

/* Returns the bench to open, or NULL to stay. */
static const lab_ops *open_selected(chooser *c, eng_session **resume, char **resume_path)
{
	const lab_ops *lab;

	if (c->typed[0] && strncmp(item_id(c, c->sel), c->typed, strlen(c->typed)) != 0) {
		snprintf(c->msg, sizeof c->msg, c->nsaved ? "nothing called '%s'"
							  : "no bench called '%s'", c->typed);
		return NULL;
	}
	if (c->sel >= c->n)
		return open_saved(c, resume, resume_path);
	lab = c->list[c->sel];
	if (!lab->ready) {
		snprintf(c->msg, sizeof c->msg, "the %s bench is coming: it is not built yet",
			 lab->id);
		return NULL;
	}
	return lab;
}

static const lab_ops *run(chooser *cp, eng_session **resume, char **resume_path);

const lab_ops *chooser_run(eng_session **resume, char **resume_path)
{
	static chooser c; /* its saved list is large for a stack */
	const lab_ops *lab;

	*resume = NULL;
	*resume_path = NULL;
	memset(&c, 0, sizeof c);
	c.nsaved = kiosk_saved_list(c.saved, MAX_SAVED);
	lab = run(&c, resume, resume_path);
	kiosk_saved_free(c.saved, c.nsaved);
	return lab;
}

static const lab_ops *run(chooser *c, eng_session **resume, char **resume_path)
{
	int dirty = 1;

	for (size_t i = 0; i < lab_count && c->n < MAX_OFFERED; i++)
		if (!class_joined || class_has_lab(class_joined->cls, lab_all[i]->id))
			c->list[c->n++] = lab_all[i];
	if (!c->n)
		return NULL; /* a class of no bench benchtop has: class_open refuses one */
	/* Start on the first bench that works. */
	for (size_t i = 0; i < c->n; i++)
		if (c->list[i]->ready) {
			c->sel = i;
			break;
		}
	for (;;) {
		size_t n = strlen(c->typed);
		int ch;

		if (c->sel >= items(c)) /* a smaller screen shows fewer */
			c->sel = items(c) - 1;
		if (dirty) {
			if (!screen_too_small(1))
				draw(c);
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
			c->sel = c->sel ? c->sel - 1 : items(c) - 1;
			c->typed[0] = c->msg[0] = '\0';
		} else if (ch == KEY_DOWN || (ch == 'j' && !n)) {
			c->sel = (c->sel + 1) % items(c);
			c->typed[0] = c->msg[0] = '\0';
		} else if (ch == '\r' || ch == '\n' || ch == KEY_ENTER) {
			const lab_ops *lab = open_selected(c, resume, resume_path);

			if (lab)
				return lab;
		} else if ((ch == 'q' && !n) || (ch == 27 && !n)) {
			return NULL;
		} else if (ch == 27) {
			c->typed[0] = c->msg[0] = '\0';
		} else if (ch == KEY_BACKSPACE || ch == 127 || ch == 8) {
			if (n)
				c->typed[n - 1] = '\0';
			if (c->typed[0])
				match(c);
			else
				c->msg[0] = '\0';
		} else if (ch == 12) {
			clearok(curscr, TRUE);
		} else if (ch < 0x80 && (isalnum(ch) || ch == '-' || ch == '_' || (ch == '.' && c->nsaved)) &&
			   n + 1 < sizeof c->typed) {
			c->typed[n] = (char)ch;
			c->typed[n + 1] = '\0';
			match(c);
		}
	}
}
