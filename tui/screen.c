/*
 * tui/screen.c - terminal setup and teardown, attributes, glyphs and the
 * signals that end a session. See screen.h.
 *
 * The terminal must come back sane on every way out: a normal quit, a
 * hang-up or kill (the handlers only set a flag; the main loop then leaves
 * through screen_end), memory exhaustion in any thread (eng_fatal_hook)
 * and a crash. The last two cannot call curses safely, so they write the
 * terminal's own reset strings and the saved terminal modes directly, with
 * nothing but async-signal-safe calls. A crash is handled on the thread
 * that faulted, whichever it is (the other threads block only the signals
 * from outside: engine/thread.h), and on a stack of the thread's own, so
 * that a stack overflow is handled too.
 */
#include "screen.h"

#include <langinfo.h>
#include <locale.h>
#include <poll.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <term.h>
#include <termios.h>
#include <time.h>
#include <unistd.h>
#include <wchar.h>

#include "../engine/text.h"
#include "../engine/thread.h"
#include "../engine/util.h"

/* Long enough for a multibyte sequence to arrive whole over a slow link,
 * short enough that Esc closes a pane without a noticeable wait. */
#define ESC_DELAY_MS 100

screen_info screen;
volatile sig_atomic_t screen_signal;

static SCREEN *term;
static void *altstack; /* the screen thread's, for on_crash */
static struct termios saved_modes;
static int have_modes;
static char reset_seq[256];
static size_t reset_len;

/* SIGQUIT too: Ctrl-\ in the terminal is a student's way out as much as
 * Ctrl-C, and its default, a core dump, would leave the terminal in curses
 * mode and the session unsaved. */
static const int quit_signals[] = { SIGHUP, SIGTERM, SIGINT, SIGQUIT };
static const int crash_signals[] = { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT };

static const char *const glyph_ascii[GL_N] = {
	[GL_BAND] = "|",   [GL_BAND_UP] = "'", [GL_BAND_DOWN] = ",", [GL_AXIS] = ".",
	[GL_HLINE] = "-",  [GL_VLINE] = "|",   [GL_TL] = "+",        [GL_TR] = "+",
	[GL_BL] = "+",     [GL_BR] = "+",      [GL_HEAD] = "v",      [GL_BAR] = "=",
	[GL_BLUR] = ":",   [GL_SHAKE] = "~",   [GL_COIL_A] = "\\",   [GL_COIL_B] = "/",
	[GL_HATCH] = "/",  [GL_ELLIPSIS] = "...", [GL_PLUSMINUS] = "+-",
};

static const char *const glyph_utf8[GL_N] = {
	[GL_BAND] = "\u2502",   [GL_BAND_UP] = "\u2575", [GL_BAND_DOWN] = "\u2577",
	[GL_AXIS] = "\u00b7",   [GL_HLINE] = "\u2500",   [GL_VLINE] = "\u2502",
	[GL_TL] = "\u256d",     [GL_TR] = "\u256e",      [GL_BL] = "\u2570",
	[GL_BR] = "\u256f",     [GL_HEAD] = "\u25bc",    [GL_BAR] = "\u2550",
	[GL_BLUR] = "\u2591",   [GL_SHAKE] = "\u2248",   [GL_COIL_A] = "\u2572",
	[GL_COIL_B] = "\u2571", [GL_HATCH] = "\u2592",   [GL_ELLIPSIS] = "\u2026", [GL_PLUSMINUS] = "\u00b1",
};

/* The attribute-only form of each element; colour goes on top. Elements
 * redrawn often (the frame around moving parts, the trace) have none:
 * every colour change costs bytes on a remote link. */
static const attr_t el_attr[EL_N] = {
	[EL_NORMAL] = A_NORMAL, [EL_TITLE] = A_BOLD, [EL_HEADING] = A_BOLD,
	[EL_KEY] = A_BOLD,      [EL_ERROR] = A_BOLD, [EL_VALUE] = A_BOLD,
	[EL_PEN] = A_BOLD,      [EL_FRAME] = A_NORMAL, [EL_SPRING] = A_NORMAL,
	[EL_MASS] = A_BOLD,     [EL_SELECT] = A_REVERSE, [EL_DIM] = A_DIM,
};

static const short el_colour[EL_N] = {
	[EL_TITLE] = COLOR_CYAN,   [EL_HEADING] = COLOR_CYAN, [EL_KEY] = COLOR_YELLOW,
	[EL_ERROR] = COLOR_RED,    [EL_PEN] = COLOR_YELLOW,   [EL_SPRING] = COLOR_GREEN,
	[EL_MASS] = COLOR_MAGENTA,
};

static void restore_raw(void)
{
	ssize_t rc;

	if (reset_len)
		rc = write(STDOUT_FILENO, reset_seq, reset_len);
	(void)rc;
	if (have_modes)
		tcsetattr(STDIN_FILENO, TCSANOW, &saved_modes);
}

static void on_quit_signal(int sig)
{
	screen_signal = sig;
	eng_interrupted = 1; /* a replay under way stops too */
}

static void on_crash(int sig)
{
	restore_raw();
	/* SA_RESETHAND put the default action back: die of the same cause. */
	raise(sig);
}

static void add_reset(const char *cap)
{
	char *s = tigetstr((char *)cap);
	size_t n;

	if (!s || s == (char *)-1)
		return;
	n = strlen(s);
	if (reset_len + n < sizeof reset_seq) {
		memcpy(reset_seq + reset_len, s, n);
		reset_len += n;
	}
}

static void set_signals(void)
{
	struct sigaction sa;

	memset(&sa, 0, sizeof sa);
	sigemptyset(&sa.sa_mask);
	/* No SA_RESTART: a signal should cut the input wait short. Set before
	 * curses starts, so that it keeps its hands off these three. */
	sa.sa_handler = on_quit_signal;
	for (size_t i = 0; i < sizeof quit_signals / sizeof *quit_signals; i++) {
		struct sigaction old;

		/* A signal ignored from the start (nohup) stays ignored. */
		if (sigaction(quit_signals[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN)
			continue;
		sigaction(quit_signals[i], &sa, NULL);
	}
	sa.sa_handler = on_crash;
	sa.sa_flags = SA_RESETHAND | SA_NODEFER | SA_ONSTACK;
	if (!altstack)
		altstack = eng_thread_altstack();
	for (size_t i = 0; i < sizeof crash_signals / sizeof *crash_signals; i++)
		sigaction(crash_signals[i], &sa, NULL);
}

static void reset_signals(void)
{
	for (size_t i = 0; i < sizeof quit_signals / sizeof *quit_signals; i++) {
		struct sigaction cur;

		if (sigaction(quit_signals[i], NULL, &cur) == 0 && cur.sa_handler == on_quit_signal)
			signal(quit_signals[i], SIG_DFL);
	}
	for (size_t i = 0; i < sizeof crash_signals / sizeof *crash_signals; i++)
		signal(crash_signals[i], SIG_DFL);
}

static void set_colours(void)
{
	const char *no = getenv("NO_COLOR");

	screen.colour = 0;
	if ((no && *no) || !has_colors() || start_color() != OK)
		return;
	use_default_colors();
	for (int el = 0; el < EL_N; el++)
		if (el < COLOR_PAIRS && el_colour[el])
			init_pair((short)el, el_colour[el], -1);
	screen.colour = 1;
}

int screen_init(char **cause)
{
	const char *cs;

	/* The user's locale for characters (curses draws UTF-8 by it), never
	 * for numbers: commands, logs and session files are read and written
	 * with a decimal point everywhere, and a comma locale would write
	 * "time 14,777" into an autosave nothing can open. */
	setlocale(LC_ALL, "");
	setlocale(LC_NUMERIC, "C");
	cs = nl_langinfo(CODESET);
	screen.utf8 = cs && (strcmp(cs, "UTF-8") == 0 || strcmp(cs, "utf8") == 0);
	have_modes = tcgetattr(STDIN_FILENO, &saved_modes) == 0;
	set_signals();
	term = newterm(NULL, stdout, stdin);
	if (!term) {
		reset_signals();
		*cause = xasprintf("cannot start the screen on TERM=%s",
				   getenv("TERM") ? getenv("TERM") : "(unset)");
		return -1;
	}
	reset_len = 0;
	add_reset("sgr0");
	add_reset("cnorm");
	add_reset("rmkx");
	add_reset("rmcup");
	eng_fatal_hook = restore_raw;
	cbreak();
	noecho();
	nonl();
	intrflush(stdscr, FALSE);
	keypad(stdscr, TRUE);
	set_escdelay(ESC_DELAY_MS);
	curs_set(0);
	/* With the cursor hidden, leave it wherever the last change was:
	 * moving it back each frame would cost bytes for nothing. */
	leaveok(stdscr, TRUE);
	/* No look for typed keys in the middle of an update: curses polls the
	 * terminal (and writes out what it has so far) every few rows to
	 * break off a long update on a slow line, two or three system calls
	 * and writes a frame for one that takes a millisecond; a key waits
	 * for the frame's end at most, as it does anyway. */
	typeahead(-1);
	set_colours();
	/* ncurses (6.4) writes out what it has after every cursor move until
	 * its screen has once been left and taken up again, as its mvcur does
	 * for a screen still in its first state: four to six writes a frame,
	 * each a wake for sshd at the other end (strace of an animating
	 * drum). Leaving and taking it up once, before anything is drawn,
	 * makes that one write a frame; tests/tui/writes.sh holds it. */
	endwin();
	doupdate();
	return 0;
}

void screen_end(void)
{
	if (!term)
		return;
	curs_set(1);
	endwin();
	delscreen(term);
	term = NULL;
	if (have_modes)
		tcsetattr(STDIN_FILENO, TCSANOW, &saved_modes);
	eng_fatal_hook = NULL;
	reset_len = 0;
	reset_signals();
}

int screen_probe(const char **why)
{
	static char buf[160];
	const char *name = getenv("TERM"), *cup;
	int err = 0;

	if (setupterm(NULL, STDOUT_FILENO, &err) != OK) {
		snprintf(buf, sizeof buf, "no terminal description for TERM=%.100s",
			 name ? name : "");
		*why = buf;
		return 0;
	}
	/* A hard-copy or glass terminal has a description but cannot place
	 * the cursor: no screen on it either. */
	cup = tigetstr("cup");
	del_curterm(cur_term);
	if (!cup || cup == (char *)-1) {
		snprintf(buf, sizeof buf, "TERM=%.100s cannot move the cursor", name ? name : "");
		*why = buf;
		return 0;
	}
	return 1;
}

static double mono_ms(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

int screen_getch(int ms)
{
	double t0 = mono_ms();
	int ch;

	timeout(ms);
	ch = getch();
	/* A terminal that went away (a dropped link while SIGHUP is ignored)
	 * returns at once, every time: that would spin. Say it hung up. */
	if (ch == ERR && ms > 4 && !screen_signal && mono_ms() - t0 < ms / 4.0) {
		struct pollfd p = { STDIN_FILENO, POLLIN, 0 };

		if (poll(&p, 1, 0) > 0 && (p.revents & (POLLHUP | POLLERR | POLLNVAL)))
			screen_signal = SIGHUP;
	}
	return ch;
}

attr_t screen_attr(enum screen_el el)
{
	attr_t a = el_attr[el];

	if (screen.colour && el_colour[el])
		a |= COLOR_PAIR(el);
	return a;
}

const char *screen_glyph(enum screen_glyph g)
{
	return screen.utf8 ? glyph_utf8[g] : glyph_ascii[g];
}

/* Bytes and columns of the character at s; a byte that does not decode is
 * one column. */
static size_t next_char(const char *s, int *cols)
{
	mbstate_t st;
	wchar_t wc;
	size_t n;

	if (!screen.utf8 || (unsigned char)*s < 0x80) {
		*cols = 1;
		return 1;
	}
	memset(&st, 0, sizeof st);
	n = mbrtowc(&wc, s, strlen(s), &st);
	if (n == (size_t)-1 || n == (size_t)-2 || n == 0) {
		*cols = 1;
		return 1;
	}
	*cols = wcwidth(wc);
	if (*cols < 0)
		*cols = 1;
	return n;
}

/* The flags for this terminal: everything escaped, and on a terminal that
 * is not UTF-8 every non-ASCII character too. */
static int visible_flags(void)
{
	return screen.utf8 ? 0 : TEXT_ASCII;
}

/*
 * The cells of characters drawn often, made once. waddnstr takes a string
 * a byte at a time through the locale's decoder: callgrind counted some
 * 1,800 instructions for one box-drawing glyph, so the glyphs of a trace's
 * new columns were a third of an animating frame's drawing. A cell made by
 * setcchar is written as it is, in the window's
 * attribute, as the string would have been. The key is the character's own
 * bytes (at most 4), never where they lie, so a string built on the stack
 * finds its cell too.
 */
#define CELL_SLOTS 256 /* a power of 2; a bench draws a few dozen characters */

typedef struct {
	uint64_t key; /* the bytes, and their count above them; 0: empty */
	cchar_t cc;
} cell_slot;

static cell_slot cells[CELL_SLOTS];

/* The cell of the n-byte visible character at s, or NULL for one that has
 * none (a byte that does not decode is written as the byte). */
static const cchar_t *cell_of(const char *s, size_t n)
{
	uint64_t key = (uint64_t)n << 32;
	cell_slot *c;
	wchar_t wc[2] = { 0, 0 };
	mbstate_t st;

	if (n == 0 || n > 4)
		return NULL;
	for (size_t i = 0; i < n; i++)
		key |= (uint64_t)(unsigned char)s[i] << (8 * i);
	c = &cells[(key * 0x9E3779B97F4A7C15u) >> 56 & (CELL_SLOTS - 1)];
	if (c->key == key)
		return &c->cc;
	memset(&st, 0, sizeof st);
	if (mbrtowc(&wc[0], s, n, &st) != n || wcwidth(wc[0]) < 1 ||
	    setcchar(&c->cc, wc, A_NORMAL, 0, NULL) != OK)
		return NULL;
	c->key = key;
	return &c->cc;
}

/* Writes the n bytes at s, one visible character, at the cursor. */
static void add_char(const char *s, size_t n)
{
	const cchar_t *cc = cell_of(s, n);

	if (cc)
		add_wch(cc);
	else
		addnstr(s, (int)n);
}

void screen_add(const char *s)
{
	while (*s) {
		int c;
		size_t n = next_char(s, &c);

		add_char(s, n);
		s += n;
	}
}

void screen_mvadd(int y, int x, const char *s)
{
	if (move(y, x) != ERR)
		screen_add(s);
}

/* Columns of text that is already visible (no controls, valid UTF-8 on a
 * UTF-8 terminal). */
static int raw_width(const char *s)
{
	int w = 0, c;

	while (*s) {
		s += next_char(s, &c);
		w += c;
	}
	return w;
}

int screen_width(const char *s)
{
	char *v = text_visible(s, visible_flags());
	int w = raw_width(v);

	free(v);
	return w;
}

/* Writes the first characters of visible text s that fit in w columns;
 * returns the columns used. */
static int put_cut(const char *s, int w)
{
	int used = 0, c;

	while (*s) {
		size_t n = next_char(s, &c);

		if (used + c > w)
			break;
		add_char(s, n);
		used += c;
		s += n;
	}
	return used;
}

/* Every string drawn goes through here or screen_put_marked, made visible
 * first: a label holding ESC [ 2 J shows as ^[[2J instead of clearing the
 * screen (engine/text.h). */
void screen_put(int y, int x, int w, const char *s, enum screen_el el)
{
	char *v;
	int used, ell;

	if (w <= 0)
		return;
	v = text_visible(s, visible_flags());
	move(y, x);
	attrset(screen_attr(el));
	if (raw_width(v) <= w) {
		used = put_cut(v, w);
	} else {
		ell = raw_width(screen_glyph(GL_ELLIPSIS));
		if (ell > w)
			ell = 0;
		used = put_cut(v, w - ell);
		if (ell) {
			screen_add(screen_glyph(GL_ELLIPSIS));
			used += ell;
		}
	}
	for (; used < w; used++)
		addch(' ');
	attrset(A_NORMAL);
	free(v);
}

void screen_put_marked(int y, int x, int w, const char *s, enum screen_el el, enum screen_el alt)
{
	int used = 0, on = 0;
	strbuf v;

	/* Made visible a stretch at a time: the \1 marks are ours. */
	sb_init(&v);
	for (const char *p = s; *p;) {
		size_t n = strcspn(p, "\1");

		sb_add_visible(&v, p, n, visible_flags());
		p += n;
		if (*p)
			sb_addc(&v, *p++);
	}
	move(y, x);
	attrset(screen_attr(el));
	for (const char *p = v.s; *p && used < w;) {
		size_t n;
		int c;

		if (*p == '\1') {
			on = !on;
			attrset(screen_attr(on ? alt : el));
			p++;
			continue;
		}
		n = next_char(p, &c);
		if (used + c > w)
			break;
		add_char(p, n);
		used += c;
		p += n;
	}
	attrset(A_NORMAL);
	for (; used < w; used++)
		addch(' ');
	sb_free(&v);
}

static char small_note[256];

void screen_too_small_note(const char *note)
{
	snprintf(small_note, sizeof small_note, "%s", note ? note : "");
}

int screen_too_small(int draw)
{
	char msg[96 + sizeof small_note];
	const char *p;
	int n = 0, y, w = COLS > 2 ? COLS - 2 : COLS;

	if (COLS >= SCREEN_MIN_COLS && LINES >= SCREEN_MIN_ROWS)
		return 0;
	if (!draw)
		return 1;
	erase();
	snprintf(msg, sizeof msg, "benchtop needs %dx%d; this terminal is %dx%d.%s%s",
		 SCREEN_MIN_COLS, SCREEN_MIN_ROWS, COLS, LINES, *small_note ? " " : "", small_note);
	/* Wrapped at spaces, never cut at the edge: the notice is ASCII. */
	for (int pass = 0; pass < 2; pass++) {
		y = (LINES - n) / 2;
		if (y < 0)
			y = 0;
		n = 0;
		for (p = msg; *p;) {
			int len = (int)strlen(p), cut = len;

			if (len > w) {
				cut = w;
				while (cut > 0 && p[cut] != ' ')
					cut--;
				if (cut == 0)
					cut = w;
			}
			if (pass) {
				char line[sizeof msg];

				snprintf(line, sizeof line, "%.*s", cut, p);
				screen_put(y + n, (COLS - cut) / 2, cut, line, EL_NORMAL);
			}
			n++;
			p += cut;
			while (*p == ' ')
				p++;
		}
	}
	return 1;
}

void screen_flush(void)
{
	wnoutrefresh(stdscr);
	doupdate();
}
