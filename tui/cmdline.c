/*
 * tui/cmdline.c - readline on the bottom row. See cmdline.h.
 *
 * Readline must not touch the terminal: curses owns it. So readline gets its
 * keys from rl_getc_function (the bytes curses read), draws through
 * rl_redisplay_function (curses calls on the bottom row), changes no
 * terminal modes (the prep/deprep hooks do nothing), catches no signals,
 * leaves LINES and COLUMNS alone, and anything it still prints goes to
 * /dev/null. Keys curses has decoded (arrows, Home, Delete) become calls
 * of the readline commands they stand for.
 */
#include "cmdline.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <readline/history.h>
#include <readline/readline.h>

#include "lineedit.h"
#include "../engine/util.h"
#include "screen.h"

#define PROMPT ":"
#define UTF8_WAIT_MS 20 /* for the rest of a character that came split */

static struct {
	int active;
	int y, w, cx;
	unsigned char in[8]; /* bytes waiting for readline */
	size_t nin;
	char *line; /* what Enter submitted */
	int got_line;
	char *message;
	FILE *sink;
} cl;

static int cl_getc(FILE *f)
{
	int c;

	(void)f;
	/* Readline is fed a whole key at a time, but a command that reads a
	 * key of its own (quoted-insert) asks for one more: wait for it, as
	 * readline on a terminal would. */
	while (!cl.nin) {
		if (screen_signal)
			return EOF;
		c = screen_getch(1000);
		if (c != ERR && c <= 0xff)
			return c;
	}
	c = cl.in[0];
	memmove(cl.in, cl.in + 1, --cl.nin);
	return c;
}

static int cl_available(void)
{
	return cl.nin > 0;
}

static void cl_prep(int meta)
{
	(void)meta;
}

static void cl_deprep(void)
{
}

/* Byte offset in s of the first character at or after column col. */
static size_t skip_cols(const char *s, int col)
{
	size_t i = 0;
	int used = 0;

	while (s[i] && used < col) {
		char one[8];
		size_t n = 1;

		while (s[i + n] && ((unsigned char)s[i + n] & 0xc0) == 0x80 && n < sizeof one - 1)
			n++;
		memcpy(one, s + i, n);
		one[n] = '\0';
		used += screen_width(one);
		i += n;
	}
	return i;
}

static void cl_redisplay(void)
{
	char *before;
	int cw, avail, start = 0;

	if (!cl.active)
		return;
	before = xmalloc((size_t)rl_point + 1);
	memcpy(before, rl_line_buffer, (size_t)rl_point);
	before[rl_point] = '\0';
	cw = screen_width(before);
	free(before);
	/* Scroll sideways so that the cursor stays on the row. */
	avail = cl.w - (int)strlen(PROMPT) - 1;
	if (cw > avail)
		start = cw - avail;
	screen_put(cl.y, 0, (int)strlen(PROMPT), PROMPT, EL_KEY);
	screen_put(cl.y, (int)strlen(PROMPT), cl.w - (int)strlen(PROMPT),
		   rl_line_buffer + skip_cols(rl_line_buffer, start), EL_NORMAL);
	cl.cx = (int)strlen(PROMPT) + cw - start;
}

static void cl_accept(char *line)
{
	cl.line = line; /* NULL on Ctrl-D at an empty line: just close */
	cl.got_line = 1;
	rl_callback_handler_remove();
	cl.active = 0;
}

/* Completions go to the message line, not to readline's own listing. */
static void cl_show_matches(char **matches, int n, int maxlen)
{
	strbuf b;

	(void)maxlen;
	sb_init(&b);
	for (int i = 1; i <= n; i++)
		sb_printf(&b, "%s%s", i > 1 ? "  " : "", matches[i]);
	free(cl.message);
	cl.message = sb_take(&b);
	cl_redisplay();
}

void cmdline_setup(void)
{
	rl_catch_signals = 0;
	rl_catch_sigwinch = 0;
	rl_change_environment = 0;
	rl_prep_term_function = cl_prep;
	rl_deprep_term_function = cl_deprep;
	rl_getc_function = cl_getc;
	rl_input_available_hook = cl_available;
	rl_redisplay_function = cl_redisplay;
	rl_completion_display_matches_hook = cl_show_matches;
	cl.sink = fopen("/dev/null", "w");
	if (cl.sink)
		rl_outstream = cl.sink;
	rl_initialize();
	rl_variable_bind("bell-style", "none");
	/* One Tab lists the choices in the message line: no bell to decode. */
	rl_variable_bind("show-all-if-ambiguous", "on");
	rl_variable_bind("enable-bracketed-paste", "off");
}

void cmdline_start(const lab_ops *lab)
{
	lineedit_init(lab);
	lineedit_history_load();
	using_history();
}

void cmdline_end(void)
{
	if (cl.active) {
		rl_callback_handler_remove();
		cl.active = 0;
	}
	lineedit_history_save();
	free(cl.message);
	cl.message = NULL;
	if (cl.sink) {
		rl_outstream = NULL;
		fclose(cl.sink);
		cl.sink = NULL;
	}
}

void cmdline_open(int y, int w)
{
	cl.y = y;
	cl.w = w;
	cl.active = 1;
	cl.nin = 0;
	rl_callback_handler_install("", cl_accept);
	cl_redisplay();
}

int cmdline_active(void)
{
	return cl.active;
}

static void feed(void)
{
	while (cl.nin && cl.active)
		rl_callback_read_char();
	cl.nin = 0;
}

/* How many bytes a UTF-8 character starting with c has. */
static int utf8_len(int c)
{
	return c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc0 ? 2 : 1;
}

char *cmdline_key(int ch)
{
	rl_command_func_t *fn = NULL;
	char *line;

	if (!cl.active)
		return NULL;
	switch (ch) {
	case 27: /* Esc: the line goes, unrun */
		rl_replace_line("", 1);
		rl_callback_handler_remove();
		cl.active = 0;
		return NULL;
	case KEY_LEFT: fn = rl_backward_char; break;
	case KEY_RIGHT: fn = rl_forward_char; break;
	case KEY_UP: fn = rl_get_previous_history; break;
	case KEY_DOWN: fn = rl_get_next_history; break;
	case KEY_HOME: fn = rl_beg_of_line; break;
	case KEY_END: fn = rl_end_of_line; break;
	case KEY_BACKSPACE: fn = rl_rubout; break;
	case KEY_DC: fn = rl_delete; break;
	case KEY_ENTER: ch = '\r'; break;
	default: break;
	}
	if (fn) {
		fn(1, 0);
		cl_redisplay();
		return NULL;
	}
	if (ch < 0 || ch > 0xff)
		return NULL; /* another function key: nothing on the line */
	cl.in[cl.nin++] = (unsigned char)ch;
	if (screen.utf8)
		for (int k = utf8_len(ch); k > 1 && cl.nin < sizeof cl.in; k--) {
			int c;

			c = screen_getch(UTF8_WAIT_MS);
			if (c == ERR || c > 0xff)
				break;
			cl.in[cl.nin++] = (unsigned char)c;
		}
	cl.got_line = 0;
	feed();
	if (!cl.got_line)
		return NULL;
	line = cl.line;
	cl.line = NULL;
	cl.got_line = 0;
	if (line && *line)
		add_history(line);
	if (line && !*line) {
		free(line);
		line = NULL;
	}
	return line;
}

void cmdline_redraw(int y, int w)
{
	cl.y = y;
	cl.w = w;
	if (cl.active)
		cl_redisplay();
	else
		screen_put(y, 0, w, "", EL_NORMAL);
}

void cmdline_cursor(void)
{
	if (cl.active) {
		leaveok(stdscr, FALSE);
		curs_set(1);
		move(cl.y, cl.cx);
	} else {
		curs_set(0);
		leaveok(stdscr, TRUE);
	}
}

char *cmdline_message(void)
{
	char *m = cl.message;

	cl.message = NULL;
	return m;
}
