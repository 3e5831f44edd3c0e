/* tui/paper.c - the paper view: data, keys and drawing. See paper.h. */
#include "paper.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "paper_map.h"
#include "screen.h"

#define MARGIN_W  8  /* the y rule: a label of 6, a space, the tick */
#define FOOT_ROWS 5  /* x ticks, x labels, readout, what is under it, keys */
#define LABEL_GAP 7  /* columns at least between x labels */
#define YLABEL_GAP 6 /* half-rows at least between y labels (three rows) */
#define MOVE_COLS 8  /* H and L move the cursor this far */

struct paper {
	const lab_ops *lab;
	eng_thread *t;
	const eng_snapshot *snap;
	size_t si;        /* the scope shown */
	const char *title, *xunit, *yunit;
	int y_up;

	/* a recorded trace (n > 0), or the live bins */
	int live;
	size_t reading;   /* 1-based, of the trace shown */
	char *label;
	size_t n;
	double *x, *y;
	lab_peak *peaks;
	size_t npeaks;
	int has_trace;    /* a recorded trace exists (t switches to it) */

	paper_state st;
	double live_xspan, live_ymin, live_ymax; /* the bins' scale shown */
	int rows, cols;   /* the screen laid out for */
	int plot_h, plot_w;
	int dirty;
	unsigned long drawn_serial;
	char msg[160];
};

/* What the engine thread copies out of the session for the view. */
struct grab {
	const lab_ops *lab;
	const char *xunit, *yunit;
	size_t reading;
	char *label;
	size_t n;
	double *x, *y;
	lab_peak *peaks;
	size_t npeaks;
};

/* 1 when a column's name ends in _UNIT: "x_mm" holds millimetres. */
static int in_unit(const char *col, const char *unit)
{
	size_t a = strlen(col), b = unit ? strlen(unit) : 0;

	return b && a > b && col[a - b - 1] == '_' && strcmp(col + a - b, unit) == 0;
}

static int sorted(const double *x, size_t n)
{
	for (size_t i = 1; i < n; i++)
		if (!(x[i] >= x[i - 1]))
			return 0;
	return 1;
}

/* In the engine thread: the latest reading's trace of x and y in the
 * scope's units, copied, with its peaks. Copying costs a few hundred kB
 * once, when the view opens; never a frame. */
static int grab_trace(eng_bench *b, void *ctx)
{
	struct grab *g = ctx;
	const eng_session *s = b->sess;

	for (size_t i = s->nreadings; i-- > 0;) {
		const lab_reading *r = s->readings[i];

		for (size_t k = 0; k < r->ntraces; k++) {
			const lab_trace *t = r->traces[k];
			size_t max = 64, got;

			if (t->ncols < 2 || t->nrows < 2 || !in_unit(t->cols[0], g->xunit) ||
			    !in_unit(t->cols[1], g->yunit))
				continue;
			g->x = xmalloc(t->nrows * sizeof *g->x);
			g->y = xmalloc(t->nrows * sizeof *g->y);
			trace_column(t, 0, g->x);
			trace_column(t, 1, g->y);
			if (!sorted(g->x, t->nrows)) {
				free(g->x);
				free(g->y);
				g->x = g->y = NULL;
				continue;
			}
			g->n = t->nrows;
			g->reading = i + 1;
			g->label = xstrdup(r->label ? r->label : "");
			if (g->lab->peaks) {
				g->peaks = xmalloc(max * sizeof *g->peaks);
				got = g->lab->peaks(r, k, g->peaks, max);
				if (got > max) {
					max = got;
					g->peaks = xrealloc(g->peaks, max * sizeof *g->peaks);
					got = g->lab->peaks(r, k, g->peaks, max);
				}
				g->npeaks = got < max ? got : max;
			}
			return 0;
		}
	}
	return 0;
}

static void drop_trace(paper *p)
{
	free(p->x);
	free(p->y);
	free(p->peaks);
	free(p->label);
	p->x = p->y = NULL;
	p->peaks = NULL;
	p->label = NULL;
	p->n = p->npeaks = 0;
}

static const lab_scope *live_scope(const paper *p)
{
	return &p->snap->view.scopes[p->si];
}

/* The view's size on this screen: the margin and the foot taken off. */
static void measure(paper *p)
{
	p->rows = LINES;
	p->cols = COLS;
	p->plot_h = LINES - 1 - FOOT_ROWS;
	p->plot_w = COLS - MARGIN_W;
	if (p->plot_h < 2)
		p->plot_h = 2;
	if (p->plot_w < 8)
		p->plot_w = 8;
}

/* The live bins' extent, in v. */
static void live_extent(const lab_scope *sc, double *v0, double *v1)
{
	double lo = sc->ymin, hi = sc->ymax > sc->ymin ? sc->ymax : sc->ymin + 1;

	*v0 = sc->y_up ? -hi : lo;
	*v1 = sc->y_up ? -lo : hi;
}

/* Starts the view on the recorded trace when want_live is 0 and there is
 * one, else on the live bins. */
static void load(paper *p, int want_live)
{
	const lab_scope *sc = live_scope(p);
	struct grab g = { .lab = p->lab, .xunit = sc->xunit, .yunit = sc->yunit };
	double v0, v1;

	drop_trace(p);
	p->title = sc->title ? sc->title : "scope";
	p->xunit = sc->xunit ? sc->xunit : "";
	p->yunit = sc->yunit ? sc->yunit : "";
	p->y_up = sc->y_up;
	eng_thread_call(p->t, grab_trace, &g);
	p->has_trace = g.n > 0;
	measure(p);
	if (g.n > 0 && !want_live) {
		double ym = 0;

		p->live = 0;
		p->n = g.n;
		p->x = g.x;
		p->y = g.y;
		p->peaks = g.peaks;
		p->npeaks = g.npeaks;
		p->label = g.label;
		p->reading = g.reading;
		for (size_t i = 0; i < p->n; i++)
			if (fabs(p->y[i]) > ym)
				ym = fabs(p->y[i]);
		/* a tenth of room over the largest swing, about the base line */
		ym = ym > 0 ? 1.1 * ym : 1;
		paper_state_init(&p->st, p->plot_w, 2 * p->plot_h,
				 p->x[0] < 0 ? p->x[0] : 0,
				 p->x[p->n - 1] > sc->xspan ? p->x[p->n - 1] : sc->xspan, -ym, ym,
				 (p->x[p->n - 1] - p->x[0]) / (double)(p->n - 1));
	} else {
		free(g.x);
		free(g.y);
		free(g.peaks);
		free(g.label);
		p->live = 1;
		live_extent(sc, &v0, &v1);
		paper_state_init(&p->st, p->plot_w, 2 * p->plot_h, 0, sc->xspan, v0, v1,
				 sc->nbins ? sc->xspan / (double)sc->nbins : 0);
		p->live_xspan = sc->xspan;
		p->live_ymin = sc->ymin;
		p->live_ymax = sc->ymax;
	}
	p->dirty = 1;
}

paper *paper_open(const lab_ops *lab, eng_thread *t, const eng_snapshot *snap, const char **why)
{
	paper *p;

	if (lab->nscopes == 0) {
		*why = "this bench has no scope to read: its instruments are meters";
		return NULL;
	}
	p = xcalloc(1, sizeof *p);
	p->lab = lab;
	p->t = t;
	p->snap = snap;
	load(p, 0);
	return p;
}

void paper_free(paper *p)
{
	if (!p)
		return;
	drop_trace(p);
	free(p);
}

static paper_src source(const paper *p)
{
	if (p->live)
		return (paper_src){ .bins = live_scope(p) };
	return (paper_src){ .n = p->n, .x = p->x, .y = p->y };
}

/* The band of column c in y, and 1; 0 when the trace has nothing there. */
static int column(const paper *p, const paper_src *src, int c, double *lo, double *hi)
{
	double xa = p->st.x.lo + c * p->st.x.step;

	return paper_band(src, xa, xa + p->st.x.step, lo, hi);
}

static double to_v(const paper *p, double y)
{
	return p->y_up ? -y : y;
}

/* Decimals that show x to a tenth of a column, y to a thousandth of the
 * full scale. */
static int x_decimals(const paper *p)
{
	int d = 1 - (int)floor(log10(p->st.x.step));

	return d < 0 ? 0 : d > 6 ? 6 : d;
}

static int y_decimals(const paper *p)
{
	int d = 3 - (int)floor(log10(p->st.v1 - p->st.v0));

	return d < 0 ? 0 : d > 6 ? 6 : d;
}

/* The peak or trough nearest x in direction dir (+1 after, -1 before)
 * beyond the cursor's column; -1 when none. */
static long next_peak(const paper *p, int dir)
{
	double xa = p->st.x.lo + p->st.cur * p->st.x.step, xb = xa + p->st.x.step;

	if (dir > 0) {
		for (size_t i = 0; i < p->npeaks; i++)
			if (p->peaks[i].x >= xb)
				return (long)i;
	} else {
		for (size_t i = p->npeaks; i-- > 0;)
			if (p->peaks[i].x < xa)
				return (long)i;
	}
	return -1;
}

static void set_msg(paper *p, const char *m)
{
	snprintf(p->msg, sizeof p->msg, "%s", m);
}

static void mark(paper *p)
{
	paper_src src = source(p);
	double lo, hi;

	if (!column(p, &src, p->st.cur, &lo, &hi)) {
		set_msg(p, "no trace under the cursor to mark");
		return;
	}
	p->st.marked = 1;
	p->st.mark_x = paper_cursor_x(&p->st);
	p->st.mark_y = paper_far(lo, hi);
	set_msg(p, "marked: the readout gives dx and dy from here (M clears it)");
}

static void zoom_y(paper *p, int dir)
{
	paper_src src = source(p);
	double lo, hi, about = paper_centre(&p->st.y, p->st.y.n / 2);

	if (column(p, &src, p->st.cur, &lo, &hi))
		about = to_v(p, paper_far(lo, hi));
	paper_zoom_y(&p->st, dir, about);
}

int paper_key(paper *p, int ch)
{
	double was_x = p->st.x.step, was_y = p->st.y.step;
	long k;

	p->msg[0] = '\0';
	p->dirty = 1;
	switch (ch) {
	case 'q':
	case 27:
	case 'p':
		return 1;
	case '+':
	case '=':
		paper_zoom_x(&p->st, 1);
		if (p->st.x.step == was_x)
			set_msg(p, "as fine as the trace's points go");
		break;
	case '-':
	case '_':
		paper_zoom_x(&p->st, -1);
		if (p->st.x.step == was_x)
			set_msg(p, "the whole trace is shown");
		break;
	case 'y':
		zoom_y(p, 1);
		if (p->st.y.step == was_y)
			set_msg(p, "as fine as y goes");
		break;
	case 'Y':
		zoom_y(p, -1);
		break;
	case '0':
		paper_fit(&p->st);
		break;
	case KEY_LEFT:
	case 'h':
		paper_move(&p->st, -1);
		break;
	case KEY_RIGHT:
	case 'l':
		paper_move(&p->st, 1);
		break;
	case KEY_SLEFT:
	case 'H':
		paper_move(&p->st, -MOVE_COLS);
		break;
	case KEY_SRIGHT:
	case 'L':
		paper_move(&p->st, MOVE_COLS);
		break;
	case KEY_PPAGE:
	case 'b':
		paper_move(&p->st, -(p->st.x.n - 1));
		break;
	case ' ':
		/* as on the bench: a live trace then holds still to be read */
		eng_thread_pause(p->t, !eng_thread_paused(p->t));
		set_msg(p, eng_thread_paused(p->t) ? "paused: Space runs the clock again"
						   : "running");
		break;
	case KEY_NPAGE:
	case 'f':
		paper_move(&p->st, p->st.x.n - 1);
		break;
	case KEY_HOME:
	case 'g':
		paper_goto(&p->st, p->st.x0);
		break;
	case KEY_END:
	case 'G':
		paper_goto(&p->st, p->st.x1);
		break;
	case KEY_UP:
	case 'k':
		paper_pan_y(&p->st, -2);
		break;
	case KEY_DOWN:
	case 'j':
		paper_pan_y(&p->st, 2);
		break;
	case 'm':
		mark(p);
		break;
	case 'M':
		p->st.marked = 0;
		break;
	case 'n':
	case 'N':
		if (!p->npeaks) {
			set_msg(p, p->live ? "no cycles marked: record a reading to mark them"
					   : "no cycles marked on this trace");
			break;
		}
		k = next_peak(p, ch == 'n' ? 1 : -1);
		if (k < 0)
			set_msg(p, ch == 'n' ? "no cycle after the cursor" : "no cycle before the cursor");
		else
			paper_goto(&p->st, p->peaks[k].x);
		break;
	case 't':
		if (!p->has_trace && p->live)
			set_msg(p, "nothing of this scope is recorded yet: r takes a reading");
		else
			load(p, !p->live);
		break;
	case '\t':
		if (p->lab->nscopes > 1) {
			p->si = (p->si + 1) % p->lab->nscopes;
			load(p, 0);
		}
		break;
	default:
		p->dirty = 0;
		break;
	}
	return 0;
}

/* The glyph of a cell whose upper half (top) and lower half (bot) the
 * trace crosses. */
static const char *band_glyph(int top, int bot)
{
	return top && bot ? screen_glyph(GL_BAND) : top ? screen_glyph(GL_BAND_UP)
						  : screen_glyph(GL_BAND_DOWN);
}

static void draw_plot(paper *p, const paper_src *src)
{
	const paper_state *s = &p->st;
	int base = paper_cell(&s->y, 0) / 2, mark_c = s->marked ? paper_cell(&s->x, s->mark_x) : -1;

	if (paper_cell(&s->y, 0) < 0)
		base = -1;
	for (int c = 0; c < s->x.n; c++) {
		double lo, hi;
		int any = column(p, src, c, &lo, &hi), h0 = 0, h1 = -1;

		if (any) {
			double a = to_v(p, lo), b = to_v(p, hi);

			h0 = paper_cell(&s->y, a < b ? a : b);
			h1 = paper_cell(&s->y, a < b ? b : a);
		}
		for (int r = 0; r < p->plot_h; r++) {
			int top = any && h0 <= 2 * r && 2 * r <= h1;
			int bot = any && h0 <= 2 * r + 1 && 2 * r + 1 <= h1;
			enum screen_el el = c == s->cur ? EL_SELECT : EL_NORMAL;
			const char *g = " ";

			if (top || bot)
				g = band_glyph(top, bot);
			else if (any && h1 < 0 && r == 0)
				g = "^"; /* the trace is above the view here */
			else if (any && h0 >= s->y.n && r == p->plot_h - 1)
				g = "v"; /* ... or below it */
			else if (c == mark_c) {
				g = ":";
				if (el == EL_NORMAL)
					el = EL_PEN;
			} else if (r == base)
				g = screen_glyph(GL_AXIS);
			attrset(screen_attr(el));
			screen_mvadd(1 + r, MARGIN_W + c, g);
		}
	}
	attrset(A_NORMAL);
}

/* Each cycle's number beside its peak and trough, outside the trace; one
 * that would overwrite another's is left out (the whole paper at once has
 * more cycles than columns). */
static void draw_marks(paper *p)
{
	const paper_state *s = &p->st;
	int last_end[2] = { -1000, -1000 }; /* above and below: where the last ended */

	for (size_t i = 0; i < p->npeaks; i++) {
		const lab_peak *pk = &p->peaks[i];
		int c = paper_cell(&s->x, pk->x), h = paper_cell(&s->y, to_v(p, pk->y)), r, below, len, x0;
		char num[16];

		if (c < 0 || c >= s->x.n || h < 0 || h >= s->y.n)
			continue;
		/* the extreme furthest down the screen has its number under it */
		below = (p->y_up ? -pk->sign : pk->sign) > 0;
		r = h / 2 + (below ? 1 : -1);
		if (r < 0 || r >= p->plot_h)
			continue;
		len = snprintf(num, sizeof num, "%d", pk->cycle);
		x0 = c - (len - 1) / 2;
		if (x0 < 0)
			x0 = 0;
		if (x0 + len > s->x.n)
			x0 = s->x.n - len;
		if (x0 <= last_end[below])
			continue;
		last_end[below] = x0 + len;
		screen_put(1 + r, MARGIN_W + x0, len, num, c == s->cur ? EL_SELECT : EL_HEADING);
	}
}

static void draw_rules(paper *p)
{
	const paper_state *s = &p->st;
	paper_rule rx, ry;
	char *ticks = xmalloc((size_t)s->x.n + 1), lab[32], cell[32];
	int ty = 1 + p->plot_h, next = 0;
	double end = s->y.lo + s->y.n * s->y.step;

	/* x: the ticks under the plot and the labels under them; the
	 * units in the corner below the y rule */
	paper_rule_for(s->x.step, LABEL_GAP, &rx);
	paper_ticks(&s->x, &rx, ticks);
	snprintf(cell, sizeof cell, " y %s", p->yunit);
	screen_put(ty, 0, MARGIN_W, cell, EL_DIM);
	screen_put(ty, MARGIN_W, COLS - MARGIN_W, ticks, EL_FRAME);
	snprintf(cell, sizeof cell, " x %s", p->xunit);
	screen_put(ty + 1, 0, COLS, cell, EL_DIM);
	free(ticks);
	for (double k = ceil(s->x.lo / rx.major - 1e-9);; k++) {
		int c = paper_cell(&s->x, k * rx.major), len;

		if (c >= s->x.n)
			break;
		if (c < next)
			continue;
		paper_label(&rx, k * rx.major, lab, sizeof lab);
		len = (int)strlen(lab);
		if (MARGIN_W + c + len > COLS)
			break;
		screen_put(ty + 1, MARGIN_W + c, len, lab, EL_NORMAL);
		next = c + len + 1;
	}
	/* y: the margin's scale, a label at each major tick */
	for (int r = 0; r < p->plot_h; r++) {
		screen_put(1 + r, 0, MARGIN_W - 1, "", EL_NORMAL);
		attrset(screen_attr(EL_FRAME));
		screen_mvadd(1 + r, MARGIN_W - 1, screen_glyph(GL_VLINE));
	}
	attrset(A_NORMAL);
	paper_rule_for(s->y.step, YLABEL_GAP, &ry);
	for (double k = ceil(s->y.lo / ry.major - 1e-9); k * ry.major < end; k++) {
		int h = paper_cell(&s->y, k * ry.major);

		if (h < 0 || h >= s->y.n)
			continue;
		paper_label(&ry, p->y_up ? -k * ry.major : k * ry.major, lab, sizeof lab);
		snprintf(cell, sizeof cell, "%*s -", MARGIN_W - 2, lab);
		screen_put(1 + h / 2, 0, MARGIN_W, cell, EL_NORMAL);
	}
}

static void draw_title(paper *p)
{
	char t[256];

	if (p->live)
		/* paused is said here and not only by Space's message, which the
		 * next key replaces: a student must know whether the trace holds */
		snprintf(t, sizeof t, " %s, live%s%s: %.3g %s a column, %.3g %s a half-row",
			 p->title, p->snap->paused ? ", paused" : "",
			 p->has_trace ? " (t: the recorded trace)" : "", p->st.x.step, p->xunit,
			 p->st.y.step, p->yunit);
	else
		snprintf(t, sizeof t, " %s of reading %zu \"%s\": %.3g %s a column, %.3g %s a half-row",
			 p->title, p->reading, p->label, p->st.x.step, p->xunit, p->st.y.step,
			 p->yunit);
	screen_put(0, 0, COLS, t, EL_TITLE);
}

/* The numbers under the cursor and a cycle there; under them the last
 * key's word, or what the mark makes of the cursor (a scope's second
 * cursor: dx, dy, and 1/dx when x is time). */
static void draw_readout(paper *p, const paper_src *src)
{
	const paper_state *s = &p->st;
	int xd = x_decimals(p), yd = y_decimals(p), ry = LINES - 3, have;
	double lo = 0, hi = 0, y = 0, x = paper_cursor_x(s);
	char line[320], info[320];
	size_t len;

	have = column(p, src, s->cur, &lo, &hi);
	if (have) {
		y = paper_far(lo, hi);
		len = (size_t)snprintf(line, sizeof line, " cursor x %.*f %s  y %+.*f %s", xd, x,
				       p->xunit, yd, y, p->yunit);
		if (fabs(hi - lo) >= 0.5 * pow(10, -yd))
			len += (size_t)snprintf(line + len, sizeof line - len, " (%+.*f..%+.*f)", yd,
						lo, yd, hi);
	} else {
		len = (size_t)snprintf(line, sizeof line, " cursor x %.*f %s  no trace here", xd, x,
				       p->xunit);
	}
	for (size_t i = 0; i < p->npeaks; i++) {
		const lab_peak *pk = &p->peaks[i];

		if (paper_cell(&s->x, pk->x) == s->cur) {
			snprintf(line + len, sizeof line - len, "  cycle %d %s %+.*f", pk->cycle,
				 pk->sign > 0 ? "peak" : "trough", yd, pk->y);
			break;
		}
	}
	screen_put(ry, 0, COLS, line, EL_VALUE);

	if (p->msg[0]) {
		snprintf(info, sizeof info, " %s", p->msg);
	} else if (s->marked && have) {
		double dx = x - s->mark_x;

		len = (size_t)snprintf(info, sizeof info, " from the mark (%.*f, %+.*f): dx %+.*f %s  dy %+.*f %s",
				       xd, s->mark_x, yd, s->mark_y, xd, dx, p->xunit, yd,
				       y - s->mark_y, p->yunit);
		if (strcmp(p->xunit, "s") == 0 && fabs(dx) > 0)
			snprintf(info + len, sizeof info - len, "  1/dx %.4g Hz", 1 / fabs(dx));
	} else if (s->marked) {
		snprintf(info, sizeof info, " mark at x %.*f %s, y %+.*f %s", xd, s->mark_x, p->xunit,
			 yd, s->mark_y, p->yunit);
	} else {
		info[0] = '\0';
	}
	screen_put(ry + 1, 0, COLS, info, EL_NORMAL);
}

static void draw_hints(void)
{
	screen_put_marked(LINES - 1, 0, COLS,
			  " \1+\1/\1-\1 zoom x  \1y\1/\1Y\1 zoom y  \1h\1/\1l\1 cursor  "
			  "\1j\1/\1k\1 pan  \1m\1 mark  \1n\1/\1N\1 cycle  \1q\1 close",
			  EL_NORMAL, EL_KEY);
}

void paper_draw(paper *p, int full)
{
	paper_src src;

	if (p->rows != LINES || p->cols != COLS) {
		measure(p);
		paper_state_resize(&p->st, p->plot_w, 2 * p->plot_h);
		full = 1;
	}
	if (p->live) {
		const lab_scope *sc = live_scope(p);

		/* a new scale (a CRO ranging, a new release): the view keeps
		 * its zoom on the new extent */
		if (sc->xspan != p->live_xspan || sc->ymin != p->live_ymin ||
		    sc->ymax != p->live_ymax) {
			live_extent(sc, &p->st.v0, &p->st.v1);
			p->st.x1 = sc->xspan;
			p->live_xspan = sc->xspan;
			p->live_ymin = sc->ymin;
			p->live_ymax = sc->ymax;
			paper_state_resize(&p->st, p->plot_w, 2 * p->plot_h);
		}
		if (p->snap->serial != p->drawn_serial)
			p->dirty = 1;
	}
	if (!full && !p->dirty)
		return;
	if (full)
		erase();
	src = source(p);
	draw_title(p);
	draw_plot(p, &src);
	draw_marks(p);
	draw_rules(p);
	draw_readout(p, &src);
	draw_hints();
	p->dirty = 0;
	p->drawn_serial = p->snap->serial;
}
