/*
 * tui/tui.c - the screen front end's entry points and the bench screen's
 * main loop. See tui.h.
 *
 * DESIGN
 * The loop waits in getch for at most the time to the next frame, so keys
 * are handled the moment they come and a signal (whose handler only sets a
 * flag) is seen at once: the screen's is the only thread that takes
 * signals from outside, so a signal cuts getch's wait short. A frame
 * copies the engine's newest snapshot and draws what changed; the screen
 * thread never integrates and never touches the bench except through
 * eng_thread_call.
 *
 * A still screen costs nothing: a frame is drawn only when the snapshot's
 * serial moved, a key came or a message changed, and for SETTLE_S after
 * (the readouts follow their snapshot at a meter's pace). A bench paused
 * with nothing queued cannot change until a key comes, so the loop then
 * waits IDLE_MS in getch instead of a frame period.
 *
 * Autosaves take a copy of the session and leave the formatting and the
 * writing to a thread of their own (saves/autosave_writer.h): however big
 * the session, no frame waits for it. A failed write is told on the message
 * line as soon as the loop sees it.
 */
#include "tui.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "output.h"
#include "../engine/thread.h"
#include "../saves/autosave.h"
#include "../saves/live.h"
#include "bench_view.h"
#include "chooser.h"
#include "cmdline.h"
#include "kiosk.h"
#include "paper.h"
#include "messages.h"
#include "queue.h"
#include "screen.h"
#include "sessions.h"
#include "sheet.h"

#define AUTOSAVE_S 10.0 /* wall seconds between autosaves while things change */
#define DEFAULT_FPS 20
#define PANE_LINES 3    /* a statement printing more lines than this opens a pane */
#define SETTLE_S 1.0    /* frames go on this long after the last change */
#define IDLE_MS 1000    /* longest wait in getch of a paused, settled screen */

/* The + and - keys' steps, across the range `speed` takes. */
static const double speed_steps[] = { BENCH_SCALE_MIN, 0.2, 0.5, 1, 2, 5, BENCH_SCALE_MAX };
#define NSTEPS (sizeof speed_steps / sizeof *speed_steps)

int tui_usable(const char **why)
{
	const char *term = getenv("TERM");

	if (!term || !*term) {
		*why = "TERM is not set";
		return 0;
	}
	if (strcmp(term, "dumb") == 0) {
		*why = "TERM is dumb";
		return 0;
	}
	if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
		*why = isatty(STDIN_FILENO) ? "standard output is not a terminal"
					    : "standard input is not a terminal";
		return 0;
	}
	return screen_probe(why);
}

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static double step_speed(double cur, int dir)
{
	if (dir > 0) {
		for (size_t i = 0; i < NSTEPS; i++)
			if (speed_steps[i] > cur * 1.0001)
				return speed_steps[i];
		return speed_steps[NSTEPS - 1];
	}
	for (size_t i = NSTEPS; i-- > 0;)
		if (speed_steps[i] < cur * 0.9999)
			return speed_steps[i];
	return speed_steps[0];
}

struct analysis_job {
	strbuf text;
	char *cause;
	int rc;
};

static int run_analysis(eng_bench *b, void *ctx)
{
	struct analysis_job *j = ctx;

	j->rc = bench_analysis_closed(b, &j->cause) ? -1
						     : bench_analyze(b->sess, 0, &j->text, &j->cause);
	return j->rc;
}

/* The lab sheet, as help sheet gives it (bench_sheet). */
static sheet *sheet_pane(const lab_ops *lab)
{
	strbuf text;
	sheet *p;

	sb_init(&text);
	bench_sheet(lab, &text);
	p = sheet_new("lab sheet", text.s);
	sb_free(&text);
	return p;
}

static sheet *analysis_pane(eng_thread *t)
{
	struct analysis_job j = { .cause = NULL };
	sheet *p;

	sb_init(&j.text);
	eng_thread_call(t, run_analysis, &j);
	if (j.rc) {
		sb_clear(&j.text);
		sb_printf(&j.text, "No analysis yet: %s\n", j.cause ? j.cause : "it failed");
	}
	p = sheet_new("analysis", j.text.s);
	sb_free(&j.text);
	free(j.cause);
	return p;
}

/* Everything one bench screen session holds. */
typedef struct session_ui {
	const lab_ops *lab;
	eng_thread *t;
	bench_view *v;
	sheet *pane;
	paper *paper; /* the paper view, over the bench while open */
	tui_saver saver;
	eng_snapshot snap;
	int quit;
	int full;           /* clear and draw everything at the next frame */
	int drawn;          /* a frame has drawn snap */
	double last_change; /* when a key, a message or a new snapshot came */
	messages *msgs;     /* what the message line has said, for the m key */
	int small_paused;   /* a terminal too small paused the clock */
	long small_tick;    /* the time the too-small notice shows */
} session_ui;

/* Opens the message history, the newest at the bottom. */
static void history_pane(session_ui *u)
{
	char *text = messages_text(u->msgs);

	u->pane = sheet_new("messages", text);
	sheet_scroll_end(u->pane);
	u->full = 1;
	free(text);
}

enum shown {
	MSG_NEW,  /* a message: into the history, then shown */
	MSG_KEPT, /* one the history has already */
	MSG_LIST  /* completions: not a message, but a list in a pane of its own */
};

/* Shows text on the message line, wrapped over a few rows when it is long;
 * one longer still opens the history (where it is the last entry), or a
 * pane of its own for a list. */
static void show_message(session_ui *u, const char *text, int error, enum shown how)
{
	strbuf one;
	int fits;

	if (how == MSG_NEW)
		messages_add(u->msgs, u->snap.tick, text, error);
	/* The lines of a note, one after another on the message rows. */
	sb_init(&one);
	for (const char *p = text; *p; p++)
		if (*p == '\n')
			sb_add(&one, p[1] ? "; " : "");
		else
			sb_addc(&one, *p);
	fits = bench_view_message(u->v, one.len ? one.s : "", error) == 0;
	sb_free(&one);
	if (fits)
		return;
	if (u->pane) {
		bench_view_message(u->v, "a message too long for this line came: m shows it", error);
		return;
	}
	if (how == MSG_LIST) {
		u->pane = sheet_new("completions", text);
		u->full = 1;
		bench_view_message(u->v, "", 0);
		return;
	}
	history_pane(u);
	bench_view_message(u->v, "the whole message is the last in the history (m)", error);
}

/* Esc, or a first Ctrl-C: drops what a wait holds back, and says what. */
static int cancel_queue(session_ui *u, const char *after)
{
	char *msg = queue_cancel(u->t), *said;

	if (!msg)
		return 0;
	said = xasprintf("%s%s", msg, after);
	show_message(u, said, 0, MSG_NEW);
	free(said);
	free(msg);
	return 1;
}

/* A Ctrl-C while something is held cancels it, as Esc does, and the
 * screen carries on; with nothing held (a second Ctrl-C) it quits. */
static int interrupt_cancels(session_ui *u)
{
	if (screen_signal != SIGINT || !cancel_queue(u, "; Ctrl-C again quits"))
		return 0;
	screen_signal = 0;
	eng_interrupted = 0;
	u->last_change = now_s();
	return 1;
}

/* A terminal too small to show the bench pauses the clock, so that nothing
 * happens unseen, and the size it needs back runs it again (unless the
 * student had paused it). */
static void small_clock(session_ui *u)
{
	int small = screen_too_small(0);
	char note[128];

	if (small && !u->small_paused && !eng_thread_paused(u->t)) {
		eng_thread_pause(u->t, 1);
		u->small_paused = 1;
	} else if (!small && u->small_paused) {
		eng_thread_pause(u->t, 0);
		u->small_paused = 0;
	}
	if (small && u->snap.tick != u->small_tick) {
		u->small_tick = u->snap.tick;
		u->full = 1;
	}
	snprintf(note, sizeof note, "The clock is paused at t %.1f s until it is larger. q quits.",
		 /* to the tenth below, as the title row shows it */
		 floor((double)u->snap.tick / (LAB_TICKS_PER_S / 10)) / 10);
	screen_too_small_note(note);
}

static void open_paper(session_ui *u)
{
	const char *why = "";

	u->paper = paper_open(u->lab, u->t, &u->snap, &why);
	if (!u->paper)
		show_message(u, why, 1, MSG_NEW);
	u->full = 1;
}

static void bench_key(session_ui *u, int ch)
{
	switch (ch) {
	case ':':
		bench_view_hints(u->v, HINTS_CMDLINE);
		cmdline_open(bench_view_cmd_row(u->v), COLS);
		break;
	case '?':
	case KEY_F(1):
		u->pane = sheet_pane(u->lab);
		u->full = 1;
		break;
	case 'a':
		u->pane = analysis_pane(u->t);
		u->full = 1;
		break;
	case 'r':
		eng_thread_submit(u->t, "record");
		break;
	case 'p':
		open_paper(u);
		break;
	case ' ':
		eng_thread_pause(u->t, !eng_thread_paused(u->t));
		break;
	case '+':
	case '=':
		eng_thread_set_scale(u->t, step_speed(eng_thread_scale(u->t), 1));
		break;
	case '-':
	case '_':
		eng_thread_set_scale(u->t, step_speed(eng_thread_scale(u->t), -1));
		break;
	case 'm':
	case '~': /* tmux's key for its messages */
		history_pane(u);
		break;
	case 27: /* Esc: as in vim, out of whatever is under way */
		if (!cancel_queue(u, ""))
			show_message(u, "nothing is queued or waiting", 0, MSG_LIST);
		break;
	case 'q':
		u->quit = 1;
		break;
	default:
		break;
	}
}

static void handle_key(session_ui *u, int ch)
{
	if (ch == KEY_RESIZE) {
		u->full = 1;
		return;
	}
	if (ch == 12) { /* Ctrl-L: the terminal may hold anything now */
		clearok(curscr, TRUE);
		u->full = 1;
		return;
	}
	if (screen_too_small(0)) {
		/* Nothing shows, so keys would act unseen: all but the way out. */
		if (ch == 'q')
			u->quit = 1;
		return;
	}
	if (u->pane) {
		if (ch == '?' || ch == KEY_F(1) || ch == 'a' || ch == 'm' || sheet_key(u->pane, ch)) {
			sheet_free(u->pane);
			u->pane = NULL;
			u->full = 1;
		}
		return;
	}
	if (u->paper) {
		if (paper_key(u->paper, ch)) {
			paper_free(u->paper);
			u->paper = NULL;
			u->full = 1;
		}
		return;
	}
	if (cmdline_active()) {
		char *line = cmdline_key(ch);

		if (line) {
			eng_thread_submit(u->t, line);
			free(line);
		}
		if (!cmdline_active()) {
			bench_view_hints(u->v, HINTS_BENCH);
			cmdline_redraw(bench_view_cmd_row(u->v), COLS);
		}
		return;
	}
	bench_key(u, ch);
}

/* What the commands said: the one-line answers of a few statements typed
 * on one line go on the message line; a table or a help text (one
 * statement printing many lines) to a pane. An error is shown alone: it is
 * what the user has to act on. */
static void take_output(session_ui *u)
{
	int error, longest;
	char *out = eng_thread_output(u->t, &error, &longest), *m;

	if (out) {
		char *last = strrchr(out, '\n');

		if (!error && longest > PANE_LINES && !u->pane) {
			messages_add(u->msgs, u->snap.tick, out, 0);
			u->pane = sheet_new("output", out);
			u->full = 1;
			bench_view_message(u->v, "", 0);
		} else if (error) {
			/* What ran before the error is kept too. */
			if (last) {
				*last = '\0';
				messages_add(u->msgs, u->snap.tick, out, 0);
			}
			show_message(u, last ? last + 1 : out, 1, MSG_NEW);
		} else {
			strbuf one;
			const char *p = out;

			sb_init(&one);
			for (;;) {
				size_t n = strcspn(p, "\n");
				char *line = xmalloc(n + 1);

				memcpy(line, p, n);
				line[n] = '\0';
				messages_add(u->msgs, u->snap.tick, line, 0);
				sb_printf(&one, "%s%s", one.len ? "; " : "", line);
				free(line);
				if (!p[n])
					break;
				p += n + 1;
			}
			show_message(u, one.s, 0, MSG_KEPT);
			sb_free(&one);
		}
		free(out);
	}
	if ((m = cmdline_message())) {
		show_message(u, m, 0, MSG_LIST);
		free(m);
	}
}

static void frame(session_ui *u, double now)
{
	unsigned long was = u->snap.serial;

	if (eng_thread_snapshot(u->t, &u->snap) != was || !u->drawn)
		u->last_change = now;
	u->drawn = 1;
	take_output(u);
	if (u->snap.quit)
		u->quit = 1;
	small_clock(u);
	if (screen_too_small(0)) {
		if (u->full)
			screen_too_small(1);
		u->full = 0;
		screen_flush();
		return;
	}
	if (u->full) {
		bench_view_invalidate(u->v);
		if (u->pane)
			sheet_invalidate(u->pane);
	}
	if (u->pane) {
		if (u->full)
			erase();
		sheet_draw(u->pane, 0, LINES, COLS);
	} else if (u->paper) {
		paper_draw(u->paper, u->full);
	} else {
		if (bench_view_draw(u->v, &u->snap, now) || u->full)
			cmdline_redraw(bench_view_cmd_row(u->v), COLS);
	}
	u->full = 0;
	cmdline_cursor();
	screen_flush();
}

static void autosave_failed(session_ui *u, char *cause, double now)
{
	char *msg = xasprintf("autosave failed: %s", cause);

	bench_view_message(u->v, msg, 1);
	u->last_change = now;
	free(msg);
	free(cause);
}

/* Hands the session to the autosave writer when it changed; never waits
 * for the writing. */
static void autosave(session_ui *u, double now)
{
	char *cause = NULL;

	if (saver_save(&u->saver, u->t, 0, &cause))
		autosave_failed(u, cause, now);
}

/* Nothing can change on the screen until a key or a signal comes: the
 * bench is paused (or stopped by a diverged model) with nothing queued,
 * and the last change is drawn and settled. */
static int settled(session_ui *u, double now)
{
	return !u->full && u->drawn && (u->snap.paused || u->snap.failed) && !u->snap.pending &&
	       now - u->last_change >= SETTLE_S && eng_thread_serial(u->t) == u->snap.serial;
}

/* The seconds between autosaves; a test build may shorten it. */
static double autosave_period(void)
{
#ifdef BENCHTOP_TEST_HOOKS
	/* BUILD/benchtop-test only (engine/thread.c says why): so that the
	 * screen tests need not wait ten seconds for an autosave. */
	const char *v = getenv("BENCHTOP_TEST_AUTOSAVE_S");
	double s = v ? atof(v) : 0;

	if (s > 0)
		return s;
#endif
	return AUTOSAVE_S;
}

static int run_bench(session_ui *u, int fps, char **cause)
{
	char *err = NULL;
	double interval = 1.0 / fps, period = autosave_period(), next = now_s(),
	       next_save = next + period;
	int rc = 0;

	u->full = 1;
	while (!u->quit) {
		double t;
		int ms, ch;

		if (interrupt_cancels(u))
			u->full = 1;
		if (screen_signal)
			break;
		t = now_s();
		ms = (int)ceil((next - t) * 1000);
		if (settled(u, t))
			ms = IDLE_MS;
		ch = screen_getch(ms < 0 ? 0 : ms);
		if (interrupt_cancels(u))
			u->full = 1;
		if (screen_signal)
			break;
		if (ch != ERR) {
			u->last_change = now_s();
			handle_key(u, ch);
			if (cmdline_active() || u->pane) {
				/* Echo typing now, not at the next frame. */
				if (!u->full) {
					if (u->pane)
						sheet_draw(u->pane, 0, LINES, COLS);
					cmdline_cursor();
					screen_flush();
				}
			}
		}
		t = now_s();
		if (saver_failed(&u->saver, &err))
			autosave_failed(u, err, t);
		err = NULL;
		if (t >= next || u->full) {
			/* A still screen is not built again: it would send
			 * nothing, but building it costs the CPU. */
			if (u->full || t - u->last_change < SETTLE_S ||
			    eng_thread_serial(u->t) != u->snap.serial)
				frame(u, t);
			next += interval;
			if (next < t)
				next = t + interval;
		}
		if (t >= next_save) {
			autosave(u, t);
			next_save = t + period;
		}
		live_tick(u->t, u->snap.nlog, t); /* the class's live view: cheap unless due */
	}
	/* The last autosave decides the exit status. The screen is about to
	 * go, so a failure is told on standard error (tui_main), not on the
	 * message line. */
	if (saver_save(&u->saver, u->t, 1, &err)) {
		*cause = xasprintf("the session was not autosaved: %s", err ? err : "?");
		free(err);
		rc = 1;
	}
	if (screen_signal)
		rc = 128 + (int)screen_signal;
	return rc;
}

/* What quitting prints once the screen is gone: where the session is and
 * the command that takes it up again. */
static char *quit_note;

static int bench_session(const lab_ops *lab, const eng_session *resume, const char *resume_path,
			 const tui_options *opt, char **cause)
{
	session_ui u;
	strbuf note;
	eng_bench *b;
	int rc, fps = opt->fps >= 1 && opt->fps <= 60 ? opt->fps : DEFAULT_FPS;

	memset(&u, 0, sizeof u);
	u.lab = lab;
	sb_init(&note);
	/* The slot first: with another benchtop on this bench, the autosave
	 * to recover or set aside is this slot's, not the other's. */
	saver_init(&u.saver, lab->id, &note);
	b = sessions_open(lab, resume, resume_path, opt, saver_path(&u.saver), &note, cause);
	if (!b) {
		saver_free(&u.saver);
		sb_free(&note);
		/* A replay a signal stopped leaves a message too. */
		return screen_signal ? 128 + (int)screen_signal : *cause ? 1 : 0;
	}
	u.t = eng_thread_start(b, cause);
	if (!u.t) {
		bench_free(b);
		saver_free(&u.saver);
		sb_free(&note);
		return 1;
	}
	eng_thread_pace(u.t, 1.0 / fps);
	cmdline_start(lab);
	u.v = bench_view_new(lab, fps);
	u.msgs = messages_new();
	if (note.len)
		show_message(&u, note.s, 0, MSG_NEW);
	sb_free(&note);
	rc = run_bench(&u, fps, cause);
	/* A hung-up terminal has nobody to tell. */
	if (!*cause && saver_path(&u.saver) && screen_signal != SIGHUP)
		quit_note = autosave_resume_note(lab->id, saver_path(&u.saver), 0);
	screen_too_small_note(NULL);
	b = eng_thread_stop(u.t);
	/* The autosave writer may hold the session's readings: it goes
	 * before the bench. */
	saver_free(&u.saver);
	bench_free(b);
	cmdline_end();
	sheet_free(u.pane);
	paper_free(u.paper);
	bench_view_free(u.v);
	messages_free(u.msgs);
	return rc;
}

int tui_main(const lab_ops *lab, const eng_session *resume, const char *resume_path,
	     const tui_options *opt)
{
	char *cause = NULL, *chosen_path = NULL;
	eng_session *chosen = NULL;
	int rc;

	cmdline_setup();
	if (screen_init(&cause)) {
		out_error("benchtop: %s\n", cause);
		free(cause);
		return 1;
	}
	/* The kiosk's name comes before anything else is shown. */
	if (kiosk_on() && kiosk_login(&rc, &cause)) {
		screen_end();
		if (cause) {
			out_error("benchtop: %s\n", cause);
			free(cause);
		}
		return rc;
	}
	if (resume)
		lab = resume->lab;
	if (!lab) {
		/* In the kiosk the chooser also offers the student's saved
		 * sessions: one chosen is resumed as a session given is. */
		lab = chooser_run(&chosen, &chosen_path);
		if (chosen) {
			resume = chosen;
			resume_path = chosen_path;
		}
	}
	if (!lab) {
		screen_end();
		return screen_signal ? 128 + (int)screen_signal : 0;
	}
	rc = bench_session(lab, resume, resume_path, opt, &cause);
	session_free(chosen);
	free(chosen_path);
	screen_end();
	if (quit_note) {
		out_puts(quit_note);
		free(quit_note);
		quit_note = NULL;
	}
	if (cause) {
		out_error("benchtop: %s\n", cause);
		free(cause);
	}
	return rc;
}
