/* tui/scope.c - a lab_scope as pen bands. See scope.h. */
#include "scope.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "screen.h"

/* A sweep too fast to follow is drawn every this many frames (5 times a
 * second at 20). */
#define HOLD_FRAMES 4

void scope_place(tui_scope *c, int y, int x, int h, int w)
{
	c->y = y;
	c->x = x;
	c->h = h;
	c->w = w;
	c->valid = 0;
}

void scope_invalidate(tui_scope *c)
{
	c->valid = 0;
}

/* Columns for n bins in w: a whole number of bins a column when that keeps
 * most of the width (300 bins in 80 columns: 75 of 4 mm), so that every
 * column holds as much paper as the next. */
static int trace_cols(size_t n, int w)
{
	int best = 0;

	if (n == 0 || w <= 0)
		return 0;
	if ((size_t)w >= n)
		return (int)n;
	for (int c = w; c > 0; c--)
		if (n % (size_t)c == 0) {
			best = c;
			break;
		}
	return best * 4 >= w * 3 ? best : w;
}

/* The half-row of y; half-row 0 is the top of the band, where ymin is
 * (down is positive on a drum; trace_band mirrors a scope whose y is up). */
static int half_row(const tui_scope *c, double y)
{
	int n2 = 2 * (c->h - 1);
	int r = (int)floor((y - c->ymin) / (c->ymax - c->ymin) * n2);

	return r < 0 ? 0 : r >= n2 ? n2 - 1 : r;
}

/* The band of one trace (its used, lo and hi bins) in column col, in half
 * rows; -1 where the trace has nothing there. */
static void trace_band(const tui_scope *c, const lab_scope *s, const unsigned char *used,
		       const float *blo, const float *bhi, int col, short *lo, short *hi)
{
	size_t b0 = (size_t)col * s->nbins / (size_t)c->cols;
	size_t b1 = (size_t)(col + 1) * s->nbins / (size_t)c->cols;
	float l = 0, h = 0;
	int any = 0;

	if (b1 <= b0)
		b1 = b0 + 1;
	for (size_t b = b0; b < b1 && b < s->nbins; b++) {
		if (!used[b])
			continue;
		if (!any || blo[b] < l)
			l = blo[b];
		if (!any || bhi[b] > h)
			h = bhi[b];
		any = 1;
	}
	if (!any) {
		*lo = *hi = -1;
		return;
	}
	if (s->y_up) {
		/* mirror about the middle of the scale */
		float m = (float)(c->ymin + c->ymax);

		*lo = (short)half_row(c, m - h);
		*hi = (short)half_row(c, m - l);
		return;
	}
	*lo = (short)half_row(c, l);
	*hi = (short)half_row(c, h);
}

/* The second trace's glyph, and the one for a cell both traces cross:
 * the record's band shows through the model's mark rather than either
 * hiding the other. */
static const char *over_glyph(void)
{
	return "+";
}

static const char *both_glyph(void)
{
	return screen.utf8 ? "\u253c" : "#";
}

/* Column col: the first trace's band lo..hi, and over it the second's
 * olo..ohi (olo -1: none, as for a scope with a single trace, which then
 * draws exactly as it always did). */
static void draw_column(const tui_scope *c, int col, short lo, short hi, short olo, short ohi)
{
	int axis = c->ymin < 0 && c->ymax > 0 ? half_row(c, 0) / 2 : -1;

	for (int r = 0; r < c->h - 1; r++) {
		int top = lo >= 0 && lo <= 2 * r && 2 * r <= hi;
		int bot = lo >= 0 && lo <= 2 * r + 1 && 2 * r + 1 <= hi;
		int over = olo >= 0 && olo <= 2 * r + 1 && 2 * r <= ohi;
		const char *g = " ";

		if (over) {
			/* in the second pen's attribute, then back to the one
			 * the band is drawn in */
			attr_t a0;
			short p0;

			attr_get(&a0, &p0, NULL);
			attrset(screen_attr(EL_PEN));
			screen_mvadd(c->y + 1 + r, c->x0 + col,
				     top || bot ? both_glyph() : over_glyph());
			attr_set(a0, p0, NULL);
			continue;
		}
		if (top && bot)
			g = screen_glyph(GL_BAND);
		else if (top)
			g = screen_glyph(GL_BAND_UP);
		else if (bot)
			g = screen_glyph(GL_BAND_DOWN);
		else if (r == axis)
			g = screen_glyph(GL_AXIS);
		screen_mvadd(c->y + 1 + r, c->x0 + col, g);
	}
}

/* A short label for a scope too narrow for the others: its name (the
 * title, or the title and the second trace's with their glyphs) and its
 * scale's half-range, or as much of that as fits in w, down to the title. */
static void short_label(const lab_scope *s, const char *name, int w, char *label, size_t n)
{
	const char *pm = screen_glyph(GL_PLUSMINUS);

	if (s->ymin == -s->ymax) {
		snprintf(label, n, " %s %s%.3g %s ", name, pm, s->ymax, s->yunit);
		if (screen_width(label) <= w)
			return;
		snprintf(label, n, " %s %s%.3g ", name, pm, s->ymax);
	} else {
		snprintf(label, n, " %s %+.3g..%+.3g ", name, s->ymin, s->ymax);
	}
	if (screen_width(label) > w)
		snprintf(label, n, " %s ", name);
	if (screen_width(label) > w)
		snprintf(label, n, " %s ", s->title);
}

/* The label for name, long where half the width holds it; 1 when that or
 * the middle form fits there, 0 when it is a short form. */
static int make_label(const tui_scope *c, const lab_scope *s, const char *name, char *label,
		      size_t n)
{
	int half = (c->w - 6) / 2;

	/* At most half the width, so that one end is always clear of the
	 * marker: the long form where there is room. */
	snprintf(label, n, " %s: %g %s across, %+.3g to %+.3g %s, %.3g %s a column ", name,
		 s->xspan, s->xunit, s->ymin, s->ymax, s->yunit, s->xspan / c->cols, s->xunit);
	if (screen_width(label) > half)
		snprintf(label, n, " %s, %+.3g..%+.3g %s, %.3g %s/col ", name, s->ymin, s->ymax,
			 s->yunit, s->xspan / c->cols, s->xunit);
	if (screen_width(label) <= half)
		return 1;
	/* A scope too narrow for that (four side by side at 80 columns)
	 * still says what it is: a short form across most of the row, which
	 * the marker passes over rather than the title being cut to a few
	 * letters. */
	short_label(s, name, c->w - 4, label, n);
	return 0;
}

/* The label row: what the scope is and its scale, ruled across, with the
 * pen marker over the column being written. A second trace is named after
 * the first, each with its glyph ("gauge |  model +"), and the glyph of a
 * cell both cross where there is room for it. */
static void draw_label(const tui_scope *c, const lab_scope *s)
{
	char label[256], name[128];
	int len, lx, half = (c->w - 6) / 2, pen = -1;

	if (c->over) {
		snprintf(name, sizeof name, "%s %s  %s %s  both %s", s->title,
			 screen_glyph(GL_BAND), s->over_title, over_glyph(), both_glyph());
		if (!make_label(c, s, name, label, sizeof label)) {
			snprintf(name, sizeof name, "%s %s  %s %s", s->title, screen_glyph(GL_BAND),
				 s->over_title, over_glyph());
			make_label(c, s, name, label, sizeof label);
		}
		/* where the second pen's glyph is, to show it in that pen */
		if (strstr(label, name) == label + 1) {
			char pre[128];

			snprintf(pre, sizeof pre, " %s %s  %s ", s->title, screen_glyph(GL_BAND),
				 s->over_title);
			pen = screen_width(pre);
		}
	} else {
		make_label(c, s, s->title, label, sizeof label);
	}
	move(c->y, c->x);
	attrset(screen_attr(EL_FRAME));
	for (int i = 0; i < c->w; i++)
		screen_add(screen_glyph(GL_HLINE));
	len = screen_width(label);
	if (len > c->w - 4)
		len = c->w - 4;
	/* The label gets out of the pen marker's way: to the other end,
	 * where there is one clear of it. */
	lx = c->x + 2;
	if (len <= half && c->head >= 0 && c->x0 + c->head >= lx - 1 && c->x0 + c->head <= lx + len)
		lx = c->x + c->w - len - 2;
	screen_put(c->y, lx, len, label, EL_HEADING);
	if (pen >= 0 && screen_width(label) <= len) {
		attrset(screen_attr(EL_PEN));
		screen_mvadd(c->y, lx + pen, over_glyph());
		attrset(A_NORMAL);
	}
	/* The marker moves a dozen times a second: a glyph of its own, but
	 * no attribute, whose on and off would cost more than the move. Under
	 * a label with no clear end it is left out while it passes (the
	 * trace shows where the pen is) rather than blotting out a letter. */
	if (c->head >= 0 && !(len > half && c->x0 + c->head >= lx && c->x0 + c->head < lx + len))
		screen_mvadd(c->y, c->x0 + c->head, screen_glyph(GL_HEAD));
}

void scope_clock(tui_scope *c, double frame_s)
{
	c->frame_s = frame_s;
}

/* 1 when the scope's x is time: its sweep can only run forward, and a
 * frame covers a known part of it. */
static int time_axis(const lab_scope *s)
{
	return s->xunit && strcmp(s->xunit, "s") == 0 && s->xspan > 0;
}

/* Follows the head from frame to frame: how fast it moves, and whether a
 * jump back to the start is the sweep restarting (the old trace is kept
 * ahead of it) or a new trace begun part-way. Time only runs forward, so
 * on a time axis every jump back is a new sweep; elsewhere it is one when
 * the head was about to run off the end at the pace it was going. */
static void follow_head(tui_scope *c, const lab_scope *s, int head)
{
	int last = c->last;

	c->last = head;
	if (head < 0 || last < 0) {
		c->sweep = 0;
		return;
	}
	if (head > last) {
		double step = head - last;

		c->pace = c->pace > 0 ? 0.75 * c->pace + 0.25 * step : step;
	} else if (head < last) {
		double reach = last + 1.5 * c->pace + 2;

		c->sweep = time_axis(s) || reach >= c->cols + head;
	}
}

/* 1 when the sweep restarts more often than a quarter of the frame rate
 * (the rule the schematics blur by): too fast to follow, so there is no
 * spot to mark, and the trace is redrawn only as often as the eye could
 * follow it. */
static int too_fast(const tui_scope *c, const lab_scope *s)
{
	if (!c->sweep)
		return 0;
	if (time_axis(s))
		return c->frame_s > 0 ? s->xspan <= 4 * c->frame_s : c->fast;
	return c->pace * 4 >= c->cols;
}

/* A column left empty between two written ones is where the samples were
 * further apart than the columns (a fast time base): the spot went
 * straight across it, from one neighbour to the other. */
static void fill_holes(const tui_scope *c, short *lo, short *hi)
{
	for (int i = 1; i + 1 < c->cols; i++)
		if (lo[i] < 0 && lo[i - 1] >= 0 && lo[i + 1] >= 0) {
			short a = (short)((lo[i - 1] + hi[i - 1]) / 2);
			short b = (short)((lo[i + 1] + hi[i + 1]) / 2);

			lo[i] = a < b ? a : b;
			hi[i] = a < b ? b : a;
		}
}

void scope_draw(tui_scope *c, const lab_scope *s)
{
	short lo[LAB_SCOPE_BINS], hi[LAB_SCOPE_BINS];
	short olo[LAB_SCOPE_BINS], ohi[LAB_SCOPE_BINS];
	int head, over = s->over_title != NULL;

	if (c->h < 2 || c->w < 8)
		return;
	if (c->valid && c->fast && ++c->held % HOLD_FRAMES != 0)
		return;
	/* A new scale (or time base) draws everything again; how the head
	 * moves is the same as it was. */
	if (c->valid && (s->nbins != c->nbins || s->ymin != c->ymin || s->ymax != c->ymax ||
			 s->xspan != c->xspan || over != c->over)) {
		c->valid = 0;
		c->rescaled = 1;
	}
	if (!c->valid) {
		c->nbins = s->nbins;
		c->over = over;
		c->xspan = s->xspan;
		c->ymin = s->ymin;
		c->ymax = s->ymax > s->ymin ? s->ymax : s->ymin + 1;
		c->cols = trace_cols(s->nbins, c->w);
		c->x0 = c->x + (c->w - c->cols) / 2;
		for (int r = 1; r < c->h; r++) {
			move(c->y + r, c->x);
			for (int i = 0; i < c->w; i++)
				addch(' ');
		}
		/* -2 differs from any band */
		for (int i = 0; i < c->cols; i++)
			c->lo[i] = c->hi[i] = c->olo[i] = c->ohi[i] = -2;
		c->head = -2;
		if (!c->rescaled) {
			c->sweep = c->fast = 0;
			c->pace = 0;
			c->last = -1;
		}
	}
	head = s->head < s->nbins ? (int)(s->head * (size_t)c->cols / s->nbins) : -1;
	if (c->valid || c->rescaled)
		follow_head(c, s, head);
	else
		c->last = head;
	c->rescaled = 0;
	c->fast = too_fast(c, s);
	for (int i = 0; i < c->cols; i++) {
		trace_band(c, s, s->used, s->lo, s->hi, i, &lo[i], &hi[i]);
		olo[i] = ohi[i] = -1;
		if (over)
			trace_band(c, s, s->over_used, s->over_lo, s->over_hi, i, &olo[i], &ohi[i]);
	}
	fill_holes(c, lo, hi);
	if (over)
		fill_holes(c, olo, ohi);
	for (int i = 0; i < c->cols; i++) {
		/* nothing written here yet this sweep: the last one shows */
		if (c->sweep && lo[i] < 0 && olo[i] < 0 && c->lo[i] != -2 && (c->fast || i > head))
			continue;
		if (lo[i] != c->lo[i] || hi[i] != c->hi[i] || olo[i] != c->olo[i] ||
		    ohi[i] != c->ohi[i]) {
			draw_column(c, i, lo[i], hi[i], olo[i], ohi[i]);
			c->lo[i] = lo[i];
			c->hi[i] = hi[i];
			c->olo[i] = olo[i];
			c->ohi[i] = ohi[i];
		}
	}
	if (c->fast)
		head = -1;
	if (!c->valid || head != c->head) {
		c->head = head;
		draw_label(c, s);
	}
	c->valid = 1;
}
