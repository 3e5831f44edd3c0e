/* tui/canvas.c - the schematics' cell grid, its flush, and the motion
 * helpers they share. See canvas.h. */
#include "canvas.h"

void canvas_place(canvas *cv, int y, int x, int h, int w)
{
	cv->y = y;
	cv->x = x;
	cv->h = h;
	cv->dw = w > CANVAS_MAX_W ? CANVAS_MAX_W : w;
	cv->ox = (w - cv->dw) / 2;
	cv->oy = h > CANVAS_H ? (h - CANVAS_H) / 2 : 0;
	cv->valid = 0;
}

void canvas_clear(canvas *cv)
{
	for (int r = 0; r < CANVAS_H; r++)
		for (int c = 0; c < cv->dw; c++)
			cv->now[r][c] = BLANK;
}

void canvas_put(canvas *cv, int r, int c, enum screen_el el, int code)
{
	if (r >= 0 && r < CANVAS_H && c >= 0 && c < cv->dw)
		cv->now[r][c] = CELL(el, code);
}

void canvas_text(canvas *cv, int r, int c, enum screen_el el, const char *s)
{
	for (; *s; s++, c++)
		canvas_put(cv, r, c, el, (unsigned char)*s & 0x7f);
}

/* What a cell's code is written as; ch holds a plain character's. */
static const char *code_text(const canvas *cv, unsigned code, char ch[2])
{
	if (code >= 192 && cv->local_utf8)
		return (screen.utf8 ? cv->local_utf8 : cv->local_ascii)[code - 192];
	if (code >= 128)
		return screen_glyph((enum screen_glyph)(code - 128));
	ch[0] = (char)code;
	ch[1] = '\0';
	return ch;
}

/* A changed cell is usually next to another (a bar, a row of digits), so
 * the attribute is switched only when it differs from the last cell's and
 * the cursor moved only when the last write did not leave it there. */
void canvas_flush(canvas *cv)
{
	int rows = cv->h < CANVAS_H ? cv->h : CANVAS_H;
	int el = -1;

	for (int r = 0; r < rows; r++)
		for (int c = 0; c < cv->dw; c++) {
			cell k = cv->now[r][c];
			int y = cv->y + cv->oy + r, x = cv->x + cv->ox + c, cy, cx;
			char ch[2];

			if (cv->valid && k == cv->shown[r][c])
				continue;
			if ((k >> 8) != el) {
				el = k >> 8;
				attrset(screen_attr((enum screen_el)el));
			}
			getyx(stdscr, cy, cx);
			/* off the screen it is not written, as mvaddstr would not */
			if ((cy == y && cx == x) || move(y, x) != ERR)
				addstr(code_text(cv, k & 0xff, ch));
			cv->shown[r][c] = k;
		}
	attrset(A_NORMAL);
	cv->valid = 1;
}

double hold_swing(swing_hold *h, double swing, int fps)
{
	int n = (int)(fps * HOLD_S + 0.5);
	double m = swing;

	if (n < 1)
		n = 1;
	if (n > HOLD_MAX)
		n = HOLD_MAX;
	h->held[h->next] = swing;
	h->next = (h->next + 1) % n;
	if (h->n < n)
		h->n++;
	for (int i = 0; i < h->n && i < n; i++)
		if (h->held[i] > m)
			m = h->held[i];
	return m;
}

int art_too_fast(const art_clock *clk, double hz)
{
	return !clk->paused && hz * clk->scale > clk->fps / 4.0;
}
