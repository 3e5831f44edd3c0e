/* tui/bench_view.c - the bench screen's layout and its frames. See bench_view.h. */
#include "bench_view.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "art.h"
#include "layout.h"
#include "messages.h"
#include "queue.h"
#include "scope.h"
#include "screen.h"

#define METER_HZ 4.0   /* readouts, clock and status: like a digital meter */
#define LINE_MAX 512
#define TITLE_RIGHT_W 26 /* the clock and run state, right of the title */
#define MSG_ROWS_MAX 4   /* a long message wraps onto this many rows at most: the
			  * most a bench offers Tab, help's topics on gear, is 4 */
#define MSG_MAX 2048     /* bytes of a message kept for the message rows */

/* Text the screen shows in one place, kept to skip redrawing it unchanged. */
typedef struct shown_text {
	char s[LINE_MAX];
	int el;
	int valid;
} shown_text;

struct bench_view {
	const lab_ops *lab;
	int fps;
	const tui_art_ops *art_ops;
	void *art;
	tui_scope scope[LAB_MAX_SCOPES]; /* lab->nscopes of them */
	int valid; /* 0: lay out and draw everything */
	int rows, cols;

	/* layout */
	int pane_y, pane_h, art_w, ctl_x;
	controls_fit ctl_fit;
	int scope_y, scope_h, ro_y, status_y, msg_y, hint_y, cmd_y;

	/* what is on the screen */
	shown_text title_right, readouts, status, message[MSG_ROWS_MAX], hints;
	shown_text ctl[LAB_MAX_PARAMS];
	int ro_width[LAB_MAX_READOUTS]; /* widest value seen: the row does not jitter */
	double next_meter;
	double meter_t;   /* simulated time the title shows */
	lab_view meter;   /* readouts and status as last sampled */
	int have_meter;
	/* What the controls and hints were last drawn from: a frame that
	 * finds them the same formats nothing (15 values a frame, each with
	 * an allocation, were a good part of what an animating bench cost). */
	double ctl_params[LAB_MAX_PARAMS];
	int ctl_drawn;
	enum bench_hints hints_drawn;

	char msg[MSG_MAX];
	int msg_error;
	int msg_rows; /* rows the message takes, 1 .. MSG_ROWS_MAX */
	size_t msg_off[MSG_ROWS_MAX], msg_len[MSG_ROWS_MAX]; /* its rows, wrapped at */
	int msg_nrows, msg_cols;                              /* ... that many, at COLS */
	enum bench_hints hint_mode;
};

bench_view *bench_view_new(const lab_ops *lab, int fps)
{
	bench_view *v = xcalloc(1, sizeof *v);

	v->lab = lab;
	v->fps = fps;
	v->art_ops = art_for(lab);
	if (v->art_ops)
		v->art = v->art_ops->create();
	return v;
}

void bench_view_free(bench_view *v)
{
	if (!v)
		return;
	if (v->art_ops)
		v->art_ops->destroy(v->art);
	free(v);
}

void bench_view_invalidate(bench_view *v)
{
	v->valid = 0;
}

/* Writes t at (y, x, w) if it is not what is there already. */
static void show(shown_text *st, int y, int x, int w, const char *t, enum screen_el el)
{
	if (st->valid && st->el == (int)el && strcmp(st->s, t) == 0)
		return;
	screen_put(y, x, w, t, el);
	snprintf(st->s, sizeof st->s, "%s", t);
	st->el = (int)el;
	st->valid = 1;
}

static void show_marked(shown_text *st, int y, int w, const char *t)
{
	if (st->valid && strcmp(st->s, t) == 0)
		return;
	screen_put_marked(y, 0, w, t, EL_NORMAL, EL_KEY);
	snprintf(st->s, sizeof st->s, "%s", t);
	st->valid = 1;
}

/* Every scope the bench has, in the region under the schematic. */
static void place_scopes(bench_view *v)
{
	scope_cell cells[LAB_MAX_SCOPES];

	scope_grid(v->lab->nscopes, v->scope_y, 0, v->scope_h, COLS, cells);
	for (size_t i = 0; i < v->lab->nscopes; i++)
		scope_place(&v->scope[i], cells[i].y, cells[i].x, cells[i].h, cells[i].w);
}

/* The layout with a one-row message: the schematic's pane, and the rows
 * left to the scopes, which is where a longer message takes its rows. */
static int base_layout(const bench_view *v, controls_fit *fit)
{
	int n = (int)v->lab->nparams, mid = LINES - 6; /* rows between the title and the readouts */
	int pane_h = mid / 2;

	if (pane_h > n + 1)
		pane_h = n + 1;
	if (pane_h < PANE_MIN_H)
		pane_h = PANE_MIN_H;
	controls_fit_in(fit, v->lab, pane_h, mid, COLS, v->art_ops ? v->art_ops->min_w : 0);
	return LINES - 5 - (1 + fit->pane_h);
}

/* The rows a message may take here: the scopes keep SCOPE_MIN_H. */
static int msg_room(const bench_view *v)
{
	controls_fit fit;
	int room = 1 + base_layout(v, &fit) - SCOPE_MIN_H;

	return room < 1 ? 1 : room > MSG_ROWS_MAX ? MSG_ROWS_MAX : room;
}

static void layout(bench_view *v)
{
	int extra;

	v->rows = LINES;
	v->cols = COLS;
	if (v->msg_rows > msg_room(v))
		v->msg_rows = msg_room(v);
	if (v->msg_rows < 1)
		v->msg_rows = 1;
	extra = v->msg_rows - 1;
	v->cmd_y = LINES - 1;
	v->hint_y = LINES - 2;
	v->msg_y = LINES - 3 - extra;
	v->status_y = LINES - 4 - extra;
	v->ro_y = LINES - 5 - extra;
	v->pane_y = 1;
	base_layout(v, &v->ctl_fit);
	v->pane_h = v->ctl_fit.pane_h;
	v->ctl_x = COLS - v->ctl_fit.width - 1;
	v->scope_y = v->pane_y + v->pane_h;
	v->scope_h = v->ro_y - v->scope_y;
	v->art_w = v->ctl_x - 2;
	if (v->art_ops)
		v->art_ops->place(v->art, v->pane_y, 0, v->pane_h, v->art_w);
	place_scopes(v);
}

static void draw_static(bench_view *v)
{
	char head[LINE_MAX];

	snprintf(head, sizeof head, " %s: %s", v->lab->id, v->lab->title);
	screen_put(0, 0, COLS - TITLE_RIGHT_W, head, EL_TITLE);
	screen_put(v->pane_y, v->ctl_x, COLS - v->ctl_x,
		   COLS - v->ctl_x >= 27 ? "controls (:set NAME VALUE)" : "controls", EL_HEADING);
	attrset(screen_attr(EL_FRAME));
	for (int r = v->pane_y; r < v->pane_y + v->pane_h; r++)
		screen_mvadd(r, v->ctl_x - 2, screen_glyph(GL_VLINE));
	attrset(A_NORMAL);
	if (!v->art_ops)
		screen_put(v->pane_y + v->pane_h / 2, 2, v->art_w - 2, "(no schematic for this bench yet)",
			   EL_DIM);
}

static void draw_title_right(bench_view *v, const eng_snapshot *s)
{
	char right[96], padded[96];
	int w;

	snprintf(right, sizeof right, " t %.1f s  %s  %gx ", v->meter_t,
		 s->failed ? "STOPPED" : s->paused ? "PAUSED" : "running", s->scale);
	/* Right-aligned in a fixed width, so the clock growing a digit does
	 * not move the title. */
	w = (int)strlen(right);
	if (w > TITLE_RIGHT_W)
		w = TITLE_RIGHT_W;
	snprintf(padded, sizeof padded, "%*s", TITLE_RIGHT_W, right + strlen(right) - (size_t)w);
	show(&v->title_right, 0, COLS - TITLE_RIGHT_W, TITLE_RIGHT_W, padded, EL_NORMAL);
}

static void draw_controls(bench_view *v, const eng_snapshot *s)
{
	const lab_ops *lab = v->lab;
	const controls_fit *f = &v->ctl_fit;

	for (size_t i = 0; i < lab->nparams; i++) {
		const lab_param *p = &lab->params[i];
		int c = f->rows ? (int)i / f->rows : 0, r = f->rows ? (int)i % f->rows : 0, namew, w;
		char line[128];
		strbuf val;

		if (c >= f->ncols)
			break;
		namew = f->namew[c];
		w = (c + 1 < f->ncols ? f->colx[c + 1] - CTL_GAP : COLS - v->ctl_x - 1) - f->colx[c];
		if ((int)i == f->shown) {
			snprintf(line, sizeof line, "+%zu more: params", lab->nparams - i);
			show(&v->ctl[i], v->pane_y + 1 + r, v->ctl_x + f->colx[c], w, line, EL_DIM);
			break;
		}
		sb_init(&val);
		lab_param_format(p, s->params[i], &val);
		if (val.len > CTL_VALUE_W && p->kind == LAB_REAL) {
			sb_clear(&val);
			sb_printf(&val, "%.4g", s->params[i]);
		}
		snprintf(line, sizeof line, "%-*s %*s %s", namew, p->name, CTL_VALUE_W, val.s, p->unit);
		sb_free(&val);
		show(&v->ctl[i], v->pane_y + 1 + r, v->ctl_x + f->colx[c], w, line, EL_NORMAL);
	}
}

/* A readout that only repeats simulated time is left out: the title row
 * shows the clock already, and a second one ticking would double what the
 * idle screen costs a remote terminal. */
static int repeats_clock(const lab_readout *ro)
{
	return strcmp(ro->name, "t") == 0 && strcmp(ro->unit, "s") == 0;
}

static void draw_readouts(bench_view *v)
{
	const lab_ops *lab = v->lab;
	strbuf row;

	sb_init(&row);
	sb_addc(&row, ' ');
	for (size_t i = 0; i < lab->nreadouts; i++) {
		const lab_readout *ro = &lab->readouts[i];
		char val[32];
		int w;

		if (repeats_clock(ro))
			continue;
		/* A lab says "nothing to read" (a damaged meter, a strobe that
		 * is off) with a value that is not finite. */
		if (isfinite(v->meter.readouts[i]))
			snprintf(val, sizeof val, ro->format, v->meter.readouts[i]);
		else
			snprintf(val, sizeof val, "-");
		w = (int)strlen(val);
		if (w > v->ro_width[i])
			v->ro_width[i] = w;
		sb_printf(&row, "%s%s %*s%s%s", row.len > 1 ? "  " : "", ro->name, v->ro_width[i], val,
			  *ro->unit ? " " : "", ro->unit);
	}
	show(&v->readouts, v->ro_y, 0, COLS, row.s, EL_NORMAL);
	sb_free(&row);
}

static void draw_status(bench_view *v, const eng_snapshot *s)
{
	char line[LINE_MAX], held[LINE_MAX / 2];

	queue_status(s, held, sizeof held);
	if (s->failed)
		snprintf(line, sizeof line,
			 " the model diverged and the clock stopped: check the parameters, "
			 "then quit and start again");
	else if (*held) /* what the student must know to get out first */
		snprintf(line, sizeof line, " %s | %s", held, v->meter.status);
	else
		snprintf(line, sizeof line, " %s", v->meter.status);
	show(&v->status, v->status_y, 0, COLS, line, s->failed ? EL_ERROR : EL_NORMAL);
}

static const char *const hint_text[] = {
	[HINTS_BENCH] = " \1:\1 command  \1?\1 sheet  \1a\1 analyse  \1r\1 record  \1p\1 paper  "
			"\1Space\1 pause  \1+\1/\1-\1 time  \1q\1 quit  \1m\1 messages  \1^L\1 redraw",
	[HINTS_CMDLINE] = " \1Enter\1 run  \1Esc\1 cancel  \1Tab\1 complete  "
			  "\1Up\1/\1Down\1 history  (help lists the commands)",
};

/* The hints for the mode, dropping the last ones that do not fit. */
static void draw_hints(bench_view *v)
{
	char h[LINE_MAX];
	int w;

	snprintf(h, sizeof h, "%s", hint_text[v->hint_mode]);
	for (;;) {
		char *cut;

		w = 0;
		for (const char *p = h; *p; p++)
			w += *p != '\1';
		if (w <= COLS || !(cut = strstr(h, "  ")))
			break;
		while (strstr(cut + 2, "  "))
			cut = strstr(cut + 2, "  ");
		*cut = '\0';
	}
	show_marked(&v->hints, v->hint_y, COLS, h);
	v->hints_drawn = v->hint_mode;
}

/* The message, wrapped onto its rows after a one-column margin. */
static void draw_message(bench_view *v)
{
	enum screen_el el = v->msg_error ? EL_ERROR : EL_NORMAL;
	int n;

	/* Wrapped once for each message and width, not every frame. */
	if (v->msg_cols != COLS) {
		v->msg_nrows = messages_wrap(v->msg, COLS - 1, v->msg_off, v->msg_len, MSG_ROWS_MAX);
		v->msg_cols = COLS;
	}
	n = v->msg_nrows;
	for (int r = 0; r < v->msg_rows; r++) {
		char row[LINE_MAX];

		snprintf(row, sizeof row, " %.*s", r < n ? (int)v->msg_len[r] : 0,
			 r < n ? v->msg + v->msg_off[r] : "");
		show(&v->message[r], v->msg_y + r, 0, COLS, row, el);
	}
}

int bench_view_draw(bench_view *v, const eng_snapshot *s, double now)
{
	art_clock clk = { s->scale, s->paused || s->failed, v->fps };
	int full = !v->valid || v->rows != LINES || v->cols != COLS, sampled = 0;

	if (full) {
		erase();
		layout(v);
		draw_static(v);
		v->title_right.valid = v->readouts.valid = v->status.valid = 0;
		v->hints.valid = 0;
		v->ctl_drawn = 0;
		for (int r = 0; r < MSG_ROWS_MAX; r++)
			v->message[r].valid = 0;
		for (size_t i = 0; i < LAB_MAX_PARAMS; i++)
			v->ctl[i].valid = 0;
		for (size_t i = 0; i < v->lab->nscopes; i++)
			scope_invalidate(&v->scope[i]);
		v->have_meter = 0;
		v->valid = 1;
	}
	if (!v->have_meter || now >= v->next_meter) {
		v->meter = s->view;
		v->meter_t = floor((double)s->tick / (LAB_TICKS_PER_S / 10)) / 10;
		v->next_meter = (v->have_meter ? v->next_meter : now) + 1 / METER_HZ;
		if (v->next_meter < now)
			v->next_meter = now + 1 / METER_HZ;
		v->have_meter = 1;
		sampled = 1;
	}
	draw_title_right(v, s);
	if (!v->ctl_drawn || memcmp(v->ctl_params, s->params, v->lab->nparams * sizeof *s->params)) {
		draw_controls(v, s);
		memcpy(v->ctl_params, s->params, v->lab->nparams * sizeof *s->params);
		v->ctl_drawn = 1;
	}
	if (v->art_ops)
		v->art_ops->draw(v->art, &s->view, &clk);
	for (size_t i = 0; i < v->lab->nscopes; i++) {
		scope_clock(&v->scope[i], clk.paused ? 0 : clk.scale / v->fps);
		scope_draw(&v->scope[i], &s->view.scopes[i]);
	}
	/* The readouts change only with the meter's sample. */
	if (sampled)
		draw_readouts(v);
	draw_status(v, s);
	draw_message(v);
	if (!v->hints.valid || v->hints_drawn != v->hint_mode)
		draw_hints(v);
	return full;
}

int bench_view_message(bench_view *v, const char *text, int error)
{
	size_t len = strcspn(text, "\n");
	int rows;

	if (len > sizeof v->msg - 1)
		len = sizeof v->msg - 1;
	memcpy(v->msg, text, len);
	v->msg[len] = '\0';
	v->msg_error = error;
	v->msg_cols = 0;
	rows = messages_wrap(v->msg, COLS - 1, NULL, NULL, 0);
	if (len < strlen(text) || rows > msg_room(v)) {
		v->msg[0] = '\0';
		rows = 1;
	}
	/* Rows taken from the scopes or given back: the screen is laid out
	 * again. */
	if (rows != v->msg_rows)
		v->valid = 0;
	v->msg_rows = rows;
	return v->msg[0] || !*text ? 0 : -1;
}

void bench_view_hints(bench_view *v, enum bench_hints h)
{
	v->hint_mode = h;
}

int bench_view_cmd_row(const bench_view *v)
{
	return v->valid ? v->cmd_y : LINES - 1;
}
