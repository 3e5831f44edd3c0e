/* tui/canvas.c - the schematics' cell grid, its flush, the motion
 * helpers and the instruments' faces they share. See canvas.h. */
#include "canvas.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* The faces' own glyphs: a meter's scale (a ruler with its ticks, middle
 * and ends), the stop peg, and the leads coming into a rim. */
enum face_glyph { FG_RULE, FG_TICK, FG_MID, FG_RULE_L, FG_RULE_R, FG_STOP, FG_LEAD, FG_N };

static const char *const fg_utf8[FG_N] = {
	[FG_RULE] = "\u2500",   [FG_TICK] = "\u2534",   [FG_MID] = "\u253c", [FG_RULE_L] = "\u251c",
	[FG_RULE_R] = "\u2524", [FG_STOP] = "\u2503",   [FG_LEAD] = "\u2534",
};
static const char *const fg_ascii[FG_N] = {
	[FG_RULE] = "-",   [FG_TICK] = "'", [FG_MID] = "+", [FG_RULE_L] = "|",
	[FG_RULE_R] = "|", [FG_STOP] = "]", [FG_LEAD] = "+",
};

/* Each kind of glyph has its range of cell codes. */
_Static_assert(GL_N <= 32, "screen glyphs run into the faces' codes");
_Static_assert(FG_N <= 32, "the faces' glyphs run into the drawings' codes");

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

const char *canvas_code_text(const canvas *cv, unsigned code, char ch[2])
{
	if (code >= 192 && cv->local_utf8)
		return (screen.utf8 ? cv->local_utf8 : cv->local_ascii)[code - 192];
	if (code >= 160 && code < 160 + FG_N)
		return (screen.utf8 ? fg_utf8 : fg_ascii)[code - 160];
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
			/* off the screen it is not written, as screen_mvadd would not */
			if ((cy == y && cx == x) || move(y, x) != ERR)
				screen_add(canvas_code_text(cv, k & 0xff, ch));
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

/* ---------------------------------------------------------------- faces */

/* The value as the face's digits show it: never "-0". */
static void face_number(const lab_readout *ro, double v, char *buf, size_t n)
{
	snprintf(buf, n, ro->format, v);
	if (buf[0] == '-' && !strpbrk(buf, "123456789"))
		memmove(buf, buf + 1, strlen(buf));
}

/* Full scale as a switched meter's rim gives it: 3 mV, 1 V. */
static void range_text(const lab_readout *ro, double fs, char *buf, size_t n)
{
	if (fs < 1)
		snprintf(buf, n, "%.3g m%s", fs * 1000, ro->unit);
	else
		snprintf(buf, n, "%.3g %s", fs, ro->unit);
}

/* The figure at the scale's end: a fixed scale's full scale, or for
 * switched ranges (1, 3, 10, 30 ...) the 0-10 or 0-3 scale they read on. */
static void scale_text(const lab_readout *ro, double fs, char *buf, size_t n)
{
	double m;

	if (ro->full_scale > 0) {
		snprintf(buf, n, "%g", ro->full_scale);
		return;
	}
	m = fs > 0 ? fs / pow(10, floor(log10(fs) + 1e-9)) : 1;
	if (fabs(m - 1) < 1e-6)
		snprintf(buf, n, "10");
	else
		snprintf(buf, n, "%.2g", m);
}

/* The widest figure the scale's end shows. */
static int figure_width(const lab_readout *ro)
{
	char buf[32];

	if (ro->full_scale <= 0)
		return 2; /* "10" */
	scale_text(ro, ro->full_scale, buf, sizeof buf);
	return (int)strlen(buf);
}

/* Columns a display's digits take: its full scale written out. */
static int digits_width(const lab_readout *ro)
{
	char buf[32];

	face_number(ro, ro->full_scale, buf, sizeof buf);
	return (int)strlen(buf);
}

static const char *legend_of(const lab_readout *ro)
{
	return ro->legend ? ro->legend : ro->name;
}

/* Inside the rim: "0", a ruler of ten divisions, a space, the figure. */
static int pointer_span(const lab_readout *ro, int w)
{
	int per = (w - 5 - figure_width(ro)) / 10;

	return 10 * (per < 1 ? 1 : per);
}

int canvas_face_width(const lab_readout *ro, int w)
{
	int a, b;

	switch (ro->face) {
	case LAB_FACE_POINTER:
		return pointer_span(ro, w) + 5 + figure_width(ro);
	case LAB_FACE_DIGITS:
		a = (int)strlen(legend_of(ro));
		b = digits_width(ro) + 2 + (int)strlen(ro->unit);
		return a > b ? a : b;
	case LAB_FACE_NONE:
		break;
	}
	return 0;
}

static void face_rim(canvas *cv, int top, int left, int bot, int right)
{
	canvas_put(cv, top, left, EL_FRAME, GLYPH(GL_TL));
	canvas_put(cv, top, right, EL_FRAME, GLYPH(GL_TR));
	canvas_put(cv, bot, left, EL_FRAME, GLYPH(GL_BL));
	canvas_put(cv, bot, right, EL_FRAME, GLYPH(GL_BR));
	for (int c = left + 1; c < right; c++) {
		canvas_put(cv, top, c, EL_FRAME, GLYPH(GL_HLINE));
		canvas_put(cv, bot, c, EL_FRAME, GLYPH(GL_HLINE));
	}
	for (int r = top + 1; r < bot; r++) {
		canvas_put(cv, r, left, EL_FRAME, GLYPH(GL_VLINE));
		canvas_put(cv, r, right, EL_FRAME, GLYPH(GL_VLINE));
	}
}

static void pointer_face(canvas *cv, int r, int c, int w, int lead, const lab_readout *ro,
			 double value, double fs)
{
	int span = pointer_span(ro, w), per = span / 10, mw = span + 5 + figure_width(ro);
	int s0 = c + 2, s1 = s0 + span, stop = s1 + 1, pc = s0 + span / 2, tc, lx;
	char buf[64], num[32], fig[32];

	face_rim(cv, r, c, r + FACE_POINTER_H - 1, c + mw - 1);
	if (lead > 0)
		canvas_put(cv, r, c + lead, EL_FRAME, FACE(FG_LEAD));
	lx = lead > 0 ? c + lead + 1 : c + 2;
	/* the rim: the range it is on, or the reading, short of the corner */
	if (ro->full_scale <= 0) {
		range_text(ro, fs, num, sizeof num);
		snprintf(buf, sizeof buf, " range %s ", num);
		if ((int)strlen(buf) > mw - 4)
			snprintf(buf, sizeof buf, " %s ", num);
		canvas_text(cv, r, lx, EL_NORMAL, buf);
	} else {
		char widest[32];

		face_number(ro, ro->full_scale, widest, sizeof widest);
		if (isfinite(value))
			face_number(ro, value > 0 ? value : 0, num, sizeof num);
		else
			snprintf(num, sizeof num, "-");
		snprintf(buf, sizeof buf, " %s %*s %s ", legend_of(ro), (int)strlen(widest), num,
			 ro->unit);
		if ((int)strlen(buf) > c + mw - 1 - lx)
			snprintf(buf, sizeof buf, " %s %s ", num, ro->unit);
		canvas_text(cv, r, lx, EL_VALUE, buf);
	}

	/* the scale: a ruler */
	canvas_put(cv, r + 1, c + 1, EL_NORMAL, '0');
	for (int x = s0; x <= s1; x++) {
		int i = x - s0, g = FG_RULE;

		if (i == 0)
			g = FG_RULE_L;
		else if (i == span)
			g = FG_RULE_R;
		else if (2 * i == span)
			g = FG_MID;
		else if (i % per == 0)
			g = FG_TICK;
		canvas_put(cv, r + 1, x, EL_NORMAL, FACE(g));
	}
	scale_text(ro, fs, fig, sizeof fig);
	canvas_text(cv, r + 1, s1 + 2, EL_NORMAL, fig);

	/* the pointer, its pivot and the stop */
	canvas_put(cv, r + 3, pc, EL_FRAME, 'o');
	canvas_put(cv, r + 2, stop + 1, EL_FRAME, FACE(FG_STOP));
	if (!isfinite(value)) {
		canvas_put(cv, r + 2, pc + 1, EL_VALUE, GLYPH(GL_COIL_B));
		for (int x = pc + 2; x <= stop; x++)
			canvas_put(cv, r + 2, x, EL_VALUE, '~');
		return;
	}
	{
		double f = fs > 0 ? value / fs : 0;

		/* Past full scale the pointer is against the stop, however
		 * little: a scale's last division is no place to show it. */
		if (!(f > 0))
			f = 0;
		tc = f > 1 ? stop : s0 + (int)lround(f * span);
	}
	canvas_put(cv, r + 2, tc, EL_VALUE,
		   tc < pc - 1   ? GLYPH(GL_COIL_A)
		   : tc > pc + 1 ? GLYPH(GL_COIL_B)
				 : GLYPH(GL_VLINE));
}

static void digits_face(canvas *cv, int r, int c, const lab_readout *ro, double value)
{
	int n = digits_width(ro);
	char num[32], buf[48];

	canvas_text(cv, r, c, EL_NORMAL, legend_of(ro));
	if (isfinite(value))
		face_number(ro, value, num, sizeof num);
	else
		snprintf(num, sizeof num, "OFF");
	snprintf(buf, sizeof buf, "%*s", n, num);
	canvas_text(cv, r + 1, c, EL_FRAME, "[");
	canvas_text(cv, r + 1, c + 1, EL_VALUE, buf);
	canvas_text(cv, r + 1, c + 1 + (int)strlen(buf), EL_FRAME, "]");
	canvas_text(cv, r + 1, c + 2 + (int)strlen(buf), EL_FRAME, ro->unit);
}

void canvas_face(canvas *cv, int r, int c, int w, int lead, const lab_readout *ro, double value,
		 double full_scale)
{
	switch (ro->face) {
	case LAB_FACE_POINTER:
		pointer_face(cv, r, c, w, lead, ro, value,
			     ro->full_scale > 0 ? ro->full_scale : full_scale);
		return;
	case LAB_FACE_DIGITS:
		digits_face(cv, r, c, ro, value);
		return;
	case LAB_FACE_NONE:
		return;
	}
}
