/*
 * tui/sessions.c - opening a screen session and keeping its autosave. See
 * sessions.h.
 *
 * An autosave is never overwritten by a session that did not come from it:
 * declining to recover it, or resuming another file, sets it aside under a
 * dated name first. The session is formatted inside the engine thread (the
 * one consistent view of it) and written from the screen thread, so a slow
 * disk delays a frame, never the clock.
 */
#include "sessions.h"

#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "../saves/class.h"
#include "../saves/autosave.h"
#include "../saves/session_file.h"
#include "dialog.h"
#include "screen.h"

/* A replay shows how far it has gone once it has taken this long. */
#define PROGRESS_AFTER_S 0.3
#define PROGRESS_EVERY_S 0.1

static unsigned long fresh_seed(void)
{
	unsigned long v = 0;
	int fd = open("/dev/urandom", O_RDONLY);

	if (fd >= 0) {
		if (read(fd, &v, sizeof v) != (ssize_t)sizeof v)
			v = 0;
		close(fd);
	}
	v ^= (unsigned long)time(NULL) ^ ((unsigned long)getpid() << 16);
	/* Small enough to type back with `seed N` or --seed. */
	return v & 0x7fffffffUL;
}

static const char *base_name(const char *path)
{
	const char *s = strrchr(path, '/');

	return s ? s + 1 : path;
}

static void describe(const eng_session *s, strbuf *out)
{
	sb_printf(out, "%zu reading%s, t=%.1f s", s->nreadings, s->nreadings == 1 ? "" : "s",
		  (double)s->tick / LAB_TICKS_PER_S);
}

/* Moves the autosave out of the way and says where to, after what led to
 * it (file names without their directory: the message line is short). */
static void set_aside(const char *path, const char *what, strbuf *note)
{
	char *cause = NULL, *to = autosave_set_aside_path(path, &cause);

	if (note->len)
		sb_add(note, "; ");
	if (to)
		sb_printf(note, "%s; old autosave kept as %s", what, base_name(to));
	else
		sb_printf(note, "%s, but the old autosave could not be set aside: %s", what, cause);
	free(to);
	free(cause);
}

static double mono_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static double progress_next;

/* bench_replay_progress on the screen: a line saying how far the replay
 * is, a few times a second, so that a long session is seen to be
 * replaying, and how to stop it (the signal handlers set eng_interrupted). */
static void show_progress(long tick, long total)
{
	double now = mono_s();
	char msg[160];
	int len;

	if (now < progress_next || screen_too_small(0))
		return;
	progress_next = now + PROGRESS_EVERY_S;
	snprintf(msg, sizeof msg, "replaying the session: t = %.0f of %.0f s (%.0f%%); Ctrl-C stops",
		 (double)tick / LAB_TICKS_PER_S, (double)total / LAB_TICKS_PER_S,
		 total ? 100.0 * (double)tick / (double)total : 100.0);
	len = (int)strlen(msg) < COLS ? (int)strlen(msg) : COLS;
	erase();
	screen_put(LINES / 2, (COLS - len) / 2, len, msg, EL_NORMAL);
	screen_flush();
}

/* bench_from_session with progress on the screen. */
static eng_bench *replay(const eng_session *s, char **cause)
{
	eng_bench *b;

	progress_next = mono_s() + PROGRESS_AFTER_S;
	bench_replay_progress = show_progress;
	b = class_bench_from_session(s, cause);
	bench_replay_progress = NULL;
	return b;
}

static int same_file(const char *a, const char *b)
{
	char ra[PATH_MAX], rb[PATH_MAX];

	return realpath(a, ra) && realpath(b, rb) && strcmp(ra, rb) == 0;
}

static eng_bench *resume_session(const eng_session *resume, const char *resume_path,
				 const char *path, strbuf *note, char **cause)
{
	char *err = NULL;
	eng_bench *b = replay(resume, &err);

	if (!b) {
		*cause = xasprintf("%s: %s", resume_path ? resume_path : "session", err);
		free(err);
		return NULL;
	}
	/* This session autosaves over the slot's autosave: keep that one if
	 * it is another session. */
	if (path && access(path, F_OK) == 0 && !(resume_path && same_file(path, resume_path))) {
		char *what = xasprintf("resumed %s", resume_path ? base_name(resume_path) : "it");

		set_aside(path, what, note);
		free(what);
	} else {
		if (note->len)
			sb_add(note, "; ");
		sb_printf(note, "resumed %s: ", resume_path ? base_name(resume_path) : "the session");
		describe(b->sess, note);
	}
	return b;
}

/* What to do with an autosave that has something in it. */
static int ask_recover(const lab_ops *lab, const char *path, const eng_session *s, int recover)
{
	const char *name = base_name(path);
	char stamp[32], *text;
	strbuf what;
	time_t now = time(NULL);
	struct tm tm;
	int ans;

	if (recover)
		return recover > 0 ? 'r' : 'n';
	localtime_r(&now, &tm);
	strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
	sb_init(&what);
	describe(s, &what);
	text = xasprintf("An autosaved %s session (%s) exists:\n\n"
			 "r recover, n start new\n(the old one is kept as %.*s-%s.bts)\n\n"
			 "q leaves it as it is",
			 lab->id, what.s, (int)(strlen(name) - strlen(".bts")), name, stamp);
	sb_free(&what);
	ans = dialog_ask(text, "rnqRNQ");
	free(text);
	return ans >= 'A' && ans <= 'Z' ? ans - 'A' + 'a' : ans;
}

eng_bench *sessions_open(const lab_ops *lab, const eng_session *resume, const char *resume_path,
			 const tui_options *opt, const char *path, strbuf *note, char **cause)
{
	char *err = NULL;
	eng_bench *b = NULL;

	*cause = NULL;
	if (resume)
		return resume_session(resume, resume_path, path, note, cause);
	if (path && access(path, F_OK) == 0) {
		eng_session *s = session_load(path, &err);

		if (!s) {
			char *why = xasprintf("unreadable autosave (%s)", err);

			set_aside(path, why, note);
			free(why);
		} else if (s->lab != lab) {
			set_aside(path, "the autosave was of another bench", note);
		} else if (s->nlog || s->nreadings) {
			int ans = ask_recover(lab, path, s, opt->recover);

			if (ans == 'r') {
				session_drop_readings(s); /* the replay takes them again */
				b = replay(s, &err);
				if (b) {
					if (note->len)
						sb_add(note, "; ");
					sb_add(note, "recovered the autosaved session: ");
					describe(b->sess, note);
				} else if (screen_signal) {
					/* Stopped, not broken: the autosave stays as it is. */
					*cause = xasprintf("%s: %s", path, err);
					session_free(s);
					free(err);
					return NULL;
				} else {
					char *why = xasprintf("autosave would not replay (%s)", err);

					set_aside(path, why, note);
					free(why);
				}
			} else if (ans == 'n') {
				set_aside(path, "new session", note);
			} else {
				session_free(s);
				free(err);
				return NULL; /* q, or a signal */
			}
		}
		session_free(s);
	}
	free(err);
	if (!b)
		b = class_bench_new(lab, opt->seed_set ? opt->seed : fresh_seed(), cause);
	return b;
}

void saver_init(tui_saver *s, const char *lab_id, strbuf *note)
{
	char *said = NULL;

	memset(s, 0, sizeof *s);
	if (autosave_claim(lab_id, &s->slot, &said, &s->why) ||
	    !(s->writer = autosave_writer_start(s->slot.path, &s->why))) {
		/* Without its writer the slot is still held, and its autosave
		 * still offered back, but nothing is saved to it. */
		if (note->len)
			sb_add(note, "; ");
		sb_printf(note, "no autosave: %s", s->why);
	} else if (said) {
		if (note->len)
			sb_add(note, "; ");
		sb_add(note, said);
	}
	free(said);
}

void saver_free(tui_saver *s)
{
	autosave_writer_stop(s->writer);
	s->writer = NULL;
	autosave_release(&s->slot);
	free(s->why);
	s->why = NULL;
}

const char *saver_path(const tui_saver *s)
{
	return s->slot.path;
}

struct copy_job {
	autosave_copy *copy;
	size_t nlog, nreadings; /* in: as last handed over; out: as copied */
	int force;
};

/* In the engine thread: the session as it is between two ticks, copied
 * in time proportional to its log and its count of readings only. */
static int copy_session(eng_bench *b, void *ctx)
{
	struct copy_job *j = ctx;

	if (!j->force && b->sess->nlog == j->nlog && b->sess->nreadings == j->nreadings)
		return 0;
	j->copy = autosave_copy_of(b->sess);
	j->nlog = b->sess->nlog;
	j->nreadings = b->sess->nreadings;
	return 0;
}

int saver_failed(tui_saver *s, char **cause)
{
	if (!s->writer || !autosave_writer_failed(s->writer, cause))
		return 0;
	/* Whatever was handed over since is not known to be on disk either:
	 * hand the session over again next time, changed or not. */
	s->nlog = s->nreadings = (size_t)-1;
	return 1;
}

int saver_save(tui_saver *s, eng_thread *t, int force, char **cause)
{
	struct copy_job j = { .nlog = s->nlog, .nreadings = s->nreadings, .force = force };
	size_t nlog, nreadings;
	int rc = 0;

	if (!s->slot.path || !s->writer) {
		/* Nothing can be kept: only the last save says so. */
		if (force)
			*cause = xstrdup(s->why ? s->why : "no data directory");
		return force ? -1 : 0;
	}
	if (!force && saver_failed(s, cause)) {
		rc = -1;
		j.nlog = j.nreadings = (size_t)-1;
	}
	/* The newest snapshot's sizes tell, without waking the engine
	 * thread, that nothing is new; one that lags a statement behind is
	 * caught at the next autosave. */
	eng_thread_sizes(t, &nlog, &nreadings);
	if (force || nlog != j.nlog || nreadings != j.nreadings)
		eng_thread_call(t, copy_session, &j);
	if (j.copy) {
		autosave_writer_put(s->writer, j.copy);
		s->nlog = j.nlog;
		s->nreadings = j.nreadings;
	}
	if (force) {
		rc = autosave_writer_wait(s->writer, cause);
		if (rc == 0)
			s->saved = 1;
		else
			s->nlog = s->nreadings = (size_t)-1;
	}
	return rc;
}
