/* tui/dialog.c - a one-key question in a box. See dialog.h. */
#include "dialog.h"

#include <string.h>

#include "screen.h"

#define WAKE_MS 250
#define MAX_LINES 12
#define BOX_W 64

/* Breaks text at newlines, and at spaces into lines of at most w bytes
 * (the text is ours: ASCII but for file names). */
static int wrap(const char *text, int w, char lines[][BOX_W + 1])
{
	int n = 0;

	while (*text && n < MAX_LINES) {
		int len = (int)strcspn(text, "\n"), cut = len;

		if (len > w) {
			cut = w;
			while (cut > 0 && text[cut] != ' ')
				cut--;
			if (cut == 0)
				cut = w;
		}
		memcpy(lines[n], text, (size_t)cut);
		lines[n][cut] = '\0';
		n++;
		text += cut;
		if (*text == '\n')
			text++;
		else
			while (*text == ' ')
				text++;
	}
	return n;
}

static void draw(const char *text)
{
	char lines[MAX_LINES][BOX_W + 1];
	int w = COLS - 4 < BOX_W ? COLS - 4 : BOX_W, n = wrap(text, w - 4, lines);
	int y = (LINES - n - 2) / 2, x = (COLS - w) / 2;

	erase();
	attrset(screen_attr(EL_FRAME));
	screen_mvadd(y, x, screen_glyph(GL_TL));
	screen_mvadd(y + n + 1, x, screen_glyph(GL_BL));
	for (int i = 1; i < w - 1; i++) {
		screen_mvadd(y, x + i, screen_glyph(GL_HLINE));
		screen_mvadd(y + n + 1, x + i, screen_glyph(GL_HLINE));
	}
	screen_mvadd(y, x + w - 1, screen_glyph(GL_TR));
	screen_mvadd(y + n + 1, x + w - 1, screen_glyph(GL_BR));
	for (int r = 0; r < n; r++) {
		attrset(screen_attr(EL_FRAME));
		screen_mvadd(y + 1 + r, x, screen_glyph(GL_VLINE));
		screen_mvadd(y + 1 + r, x + w - 1, screen_glyph(GL_VLINE));
		screen_put(y + 1 + r, x + 2, w - 4, lines[r], EL_NORMAL);
	}
	attrset(A_NORMAL);
}

int dialog_ask(const char *text, const char *keys)
{
	int dirty = 1;

	for (;;) {
		int ch;

		if (dirty) {
			if (!screen_too_small(1))
				draw(text);
			screen_flush();
			dirty = 0;
		}
		ch = screen_getch(WAKE_MS);
		if (screen_signal)
			return 0;
		if (ch == KEY_RESIZE || ch == 12)
			dirty = 1;
		else if (ch > 0 && ch < 0x80 && strchr(keys, ch))
			return ch;
	}
}
