/*
 * tui/screen.h - the terminal: setting it up and giving it back, the
 * attribute of each screen element, the glyphs the drawings are made of,
 * and the signals that end a session.
 *
 * Every element has an attribute-only form (bold, reverse, underline) and
 * gets a colour on top only when the terminal has colours and NO_COLOR is
 * unset or empty, so colour never carries meaning alone. Glyphs are UTF-8
 * line drawing when the locale's codeset is UTF-8 and pure ASCII otherwise.
 */
#ifndef TUI_SCREEN_H
#define TUI_SCREEN_H

#include <curses.h>
#include <signal.h>

/* The smallest terminal the bench screen is laid out for. */
#define SCREEN_MIN_COLS 80
#define SCREEN_MIN_ROWS 24

enum screen_el {
	EL_NORMAL,
	EL_TITLE,   /* the bench's name on the title row */
	EL_HEADING, /* a pane's or section's title */
	EL_KEY,     /* a key in the hint line */
	EL_ERROR,   /* a message that says something failed */
	EL_VALUE,   /* a parameter's value */
	EL_PEN,     /* the pen's position over the trace */
	EL_FRAME,   /* fixed parts of the apparatus */
	EL_SPRING,
	EL_MASS,
	EL_SELECT,  /* the chosen row of a list */
	EL_DIM,     /* what is there but not available (coming) */
	EL_N
};

enum screen_glyph {
	GL_BAND,      /* a trace cell the pen crossed top to bottom */
	GL_BAND_UP,   /* ... only its upper half */
	GL_BAND_DOWN, /* ... only its lower half */
	GL_AXIS,      /* zero line of a scope */
	GL_HLINE,
	GL_VLINE,
	GL_TL, GL_TR, GL_BL, GL_BR, /* box corners */
	GL_HEAD,      /* the pen marker over a scope */
	GL_BAR,
	GL_BLUR,      /* where a bar swinging too fast to see passes */
	GL_SHAKE,     /* a bar vibrating less than a row */
	GL_COIL_A, GL_COIL_B,
	GL_HATCH,     /* fixed ground or frame */
	GL_ELLIPSIS,
	GL_PLUSMINUS,  /* a symmetric scale's half-range */
	GL_N
};

typedef struct screen_info {
	int utf8;   /* the locale's codeset is UTF-8 */
	int colour; /* colours are in use */
} screen_info;
extern screen_info screen;

/* Set by the HUP, TERM, INT and QUIT handlers: the main loop sees it at
 * once, autosaves, gives the terminal back and exits 128 + it. */
extern volatile sig_atomic_t screen_signal;

/* Initialises curses on the controlling terminal. 0, or -1 and *cause. */
int screen_init(char **cause);
/* Gives the terminal back as it was; safe to call twice. */
void screen_end(void);
/* 1 when TERM has a terminal description that can place the cursor;
 * otherwise 0 and *why says what is missing. Before screen_init. */
int screen_probe(const char **why);
/* The next key, waiting at most ms milliseconds (-1: for one); ERR when
 * none came. When the terminal has gone away it sets screen_signal to
 * SIGHUP, as if the hang-up had been signalled. */
int screen_getch(int ms);

attr_t screen_attr(enum screen_el el);
const char *screen_glyph(enum screen_glyph g);

/* Writes s, text already visible (a glyph, or what text_visible made), at
 * the cursor or at (y, x), as addstr would but without decoding each of its
 * characters again: see screen.c. Off the screen, mvadd writes nothing. */
void screen_add(const char *s);
void screen_mvadd(int y, int x, const char *s);
/* Display columns of a string as screen_put shows it: UTF-8 (or, in other
 * locales, bytes), with controls and the like in their visible form. */
int screen_width(const char *s);
/* Writes s at (y, x) in exactly w columns: cut with an ellipsis when too
 * long, padded with spaces when short. Control characters, escape
 * sequences, bidi controls and bad UTF-8 are shown in the visible forms of
 * engine/text.h, never sent to the terminal. */
void screen_put(int y, int x, int w, const char *s, enum screen_el el);
/* Like screen_put, but each \1 in s switches between el and alt (the keys
 * in a hint line). */
void screen_put_marked(int y, int x, int w, const char *s, enum screen_el el, enum screen_el alt);
/* 1 when the terminal is smaller than 80x24; with draw, the screen is then
 * cleared to a centred notice saying so (call it once per resize). */
int screen_too_small(int draw);
/* More for that notice to say (what the bench did about it), or NULL. */
void screen_too_small_note(const char *note);
/* Pushes the frame to the terminal: once per frame. */
void screen_flush(void);

#endif
