/* tui/sheet.c - the scrolling text pane. See sheet.h. */
#include "sheet.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/text.h"
#include "../engine/util.h"
#include "screen.h"

typedef struct span {
	size_t off, len;
} span;

struct sheet {
	char *title, *text;
	span *lines; /* text wrapped to wrap_w columns */
	size_t nlines;
	int wrap_w;
	size_t top;     /* first line shown */
	int page;       /* lines a page: the last height drawn, less the footer */
	int drawn_y, drawn_h, drawn_w;
	size_t drawn_top;
	int valid;
	int at_end; /* show the last page at the next draw */
};

sheet *sheet_new(const char *title, const char *text)
{
	sheet *p = xcalloc(1, sizeof *p);

	p->title = xstrdup(title);
	/* Made visible before it is wrapped, so lines break where they show;
	 * the text's own newlines stay, as they make the lines. */
	p->text = text_visible(text, TEXT_KEEP_NL | (screen.utf8 ? 0 : TEXT_ASCII));
	p->page = 10;
	return p;
}

void sheet_free(sheet *p)
{
	if (!p)
		return;
	free(p->title);
	free(p->text);
	free(p->lines);
	free(p);
}

void sheet_scroll_end(sheet *p)
{
	p->at_end = 1;
}

void sheet_invalidate(sheet *p)
{
	p->valid = 0;
}

static void add_line(sheet *p, size_t off, size_t len)
{
	p->lines = xrealloc(p->lines, (p->nlines + 1) * sizeof *p->lines);
	p->lines[p->nlines++] = (span){ off, len };
}

/* Counts characters, not bytes, so UTF-8 text wraps where it shows. */
static size_t chars(const char *s, size_t n)
{
	size_t c = 0;

	for (size_t i = 0; i < n; i++)
		if (((unsigned char)s[i] & 0xc0) != 0x80)
			c++;
	return c;
}

/* Breaks the text into lines of at most w characters, at a space when
 * there is one. */
static void wrap(sheet *p, int w)
{
	const char *t = p->text;
	size_t i = 0, n = strlen(t);

	p->nlines = 0;
	p->wrap_w = w;
	while (i < n) {
		size_t end = i + strcspn(t + i, "\n");

		while (chars(t + i, end - i) > (size_t)w) {
			size_t cut = i, k = i, cols = 0;

			while (k < end && cols < (size_t)w) {
				k++;
				while (k < end && ((unsigned char)t[k] & 0xc0) == 0x80)
					k++;
				cols++;
			}
			for (size_t j = k; j > i; j--)
				if (t[j] == ' ') {
					cut = j;
					break;
				}
			if (cut == i)
				cut = k;
			add_line(p, i, cut - i);
			i = cut;
			while (i < end && t[i] == ' ')
				i++;
		}
		add_line(p, i, end - i);
		i = end + 1;
	}
	if (!p->nlines)
		add_line(p, 0, 0);
}

static size_t max_top(const sheet *p)
{
	return p->nlines > (size_t)p->page ? p->nlines - (size_t)p->page : 0;
}

int sheet_key(sheet *p, int ch)
{
	size_t page = p->page > 1 ? (size_t)p->page - 1 : 1;

	switch (ch) {
	case 'q':
	case 27:
		return 1;
	case KEY_UP:
	case 'k':
		if (p->top)
			p->top--;
		break;
	case KEY_DOWN:
	case 'j':
	case '\r':
	case '\n':
	case KEY_ENTER:
		p->top++;
		break;
	case KEY_PPAGE:
	case 'b':
		p->top = p->top > page ? p->top - page : 0;
		break;
	case KEY_NPAGE:
	case ' ':
	case 'f':
		p->top += page;
		break;
	case KEY_HOME:
	case 'g':
		p->top = 0;
		break;
	case KEY_END:
	case 'G':
		p->top = max_top(p);
		break;
	default:
		break;
	}
	if (p->top > max_top(p))
		p->top = max_top(p);
	return 0;
}

void sheet_draw(sheet *p, int y, int h, int w)
{
	char foot[256];

	if (h < 2 || w < 10)
		return;
	if (p->valid && p->drawn_y == y && p->drawn_h == h && p->drawn_w == w && p->drawn_top == p->top)
		return;
	if (p->wrap_w != w - 2)
		wrap(p, w - 2);
	p->page = h - 1;
	if (p->at_end) {
		p->top = max_top(p);
		p->at_end = 0;
	}
	if (p->top > max_top(p))
		p->top = max_top(p);
	for (int r = 0; r < h - 1; r++) {
		size_t i = p->top + (size_t)r;
		char *line = NULL;

		if (i < p->nlines) {
			line = xmalloc(p->lines[i].len + 1);
			memcpy(line, p->text + p->lines[i].off, p->lines[i].len);
			line[p->lines[i].len] = '\0';
		}
		screen_put(y + r, 0, 1, "", EL_NORMAL);
		screen_put(y + r, 1, w - 1, line ? line : "", EL_NORMAL);
		free(line);
	}
	snprintf(foot, sizeof foot,
		 " \1%s\1  lines %zu-%zu of %zu   \1Up\1/\1Down\1 \1PgUp\1/\1PgDn\1 scroll  "
		 "\1q\1/\1Esc\1 close",
		 p->title, p->top + 1,
		 p->top + (size_t)(h - 1) < p->nlines ? p->top + (size_t)(h - 1) : p->nlines,
		 p->nlines);
	screen_put_marked(y + h - 1, 0, w, foot, EL_NORMAL, EL_KEY);
	p->drawn_y = y;
	p->drawn_h = h;
	p->drawn_w = w;
	p->drawn_top = p->top;
	p->valid = 1;
}
