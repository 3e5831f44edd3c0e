/*
 * engine/bench.c - the command language: what each command does to a bench
 * and its session. See bench.h.
 *
 * Every command that changes the bench is logged with the tick it took
 * effect, in a canonical spelling, so that replaying the log from the
 * session's initial parameters and seed rebuilds the same bench. Commands
 * that only look (get, params, readings, analyze, help, save) are not logged.
 * Which is which, and everything else about a command, is its entry in
 * bench_cmds[] (bench.h).
 */
#include "bench.h"
#include "peaks.h"

#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>


int (*bench_save_hook)(const eng_session *s, const char *path, char **cause);
int (*bench_submit_hook)(const eng_session *s, strbuf *out, char **cause);

/* An action still running after this much simulated time is reported
 * rather than waited for forever. */
#define BUSY_LIMIT_S 3600
/* A replay advances this much simulated time at a go between its looks at
 * eng_interrupted and its progress reports: milliseconds of work. */
#define REPLAY_CHUNK (10 * LAB_TICKS_PER_S)

void (*bench_replay_progress)(long tick, long total);

/* The model for b's parameters and seed, on b's rig. */
static lab_model *make_model(const eng_bench *b, unsigned long seed)
{
	lab_model *m = b->lab->create(b->params, seed);

	if (m && b->lab->rig && b->lab->nvary)
		b->lab->rig(m, b->sess->rig.factor);
	return m;
}

/* A bench for lab on a fresh session that starts from initial (the lab's
 * defaults when NULL), seed and rig (none when NULL). The model is made
 * before anything is kept, so a lab that cannot make it leaves nothing
 * behind. */
static eng_bench *bench_make(const lab_ops *lab, unsigned long seed, const double *initial,
			     const eng_rig *rig, char **cause)
{
	eng_bench *b;

	if (!lab->ready) {
		*cause = xasprintf("the %s bench is not built yet: it is coming", lab->id);
		return NULL;
	}
	b = xcalloc(1, sizeof *b);
	b->lab = lab;
	b->sess = session_new(lab, seed);
	if (initial)
		memcpy(b->sess->initial, initial, sizeof b->sess->initial);
	memcpy(b->params, b->sess->initial, sizeof b->params);
	if (rig)
		session_take_rig(b->sess, rig);
	b->model = make_model(b, seed);
	if (!b->model) {
		*cause = xasprintf("the %s bench could not be set up%s", lab->id,
				   initial ? " with the parameters and seed it starts from" : "");
		session_free(b->sess);
		free(b);
		return NULL;
	}
	return b;
}

eng_bench *bench_new(const lab_ops *lab, unsigned long seed, char **cause)
{
	return bench_make(lab, seed, NULL, NULL, cause);
}

eng_bench *bench_new_rig(const lab_ops *lab, unsigned long seed, const eng_rig *rig,
			 char **cause)
{
	return bench_make(lab, seed, NULL, rig, cause);
}

void bench_free(eng_bench *b)
{
	if (!b)
		return;
	b->lab->destroy(b->model);
	session_free(b->sess);
	free(b->last_save);
	free(b);
}

/* A lab may move parameters itself (an oil sets c): read them back. */
static void refresh_params(eng_bench *b)
{
	if (b->lab->get)
		for (size_t i = 0; i < b->lab->nparams; i++)
			b->params[i] = b->lab->get(b->model, i);
}

/* Why the session cannot run on to target_s: the most a session holds,
 * the time asked for and where it is now, in the same words for wait and
 * at, on either clock (the screen's test compares the constant start). */
static char *past_day(const eng_bench *b, double target_s)
{
	return xasprintf("a session holds at most %ld s (a day) of simulated time: t=%.10g s is "
			 "past it, and this one is at t=%.3f s: save it and start a new one",
			 BENCH_MAX_S, target_s, (double)b->sess->tick / LAB_TICKS_PER_S);
}

/* 0 when the session has room for ticks more of simulated time. */
static int room_for(const eng_bench *b, long ticks, char **cause)
{
	if (ticks > BENCH_MAX_TICKS - b->sess->tick) {
		*cause = past_day(b, ((double)b->sess->tick + (double)ticks) / LAB_TICKS_PER_S);
		return -1;
	}
	return 0;
}

/* The readings the lab took by itself in an advance (a sweep's points):
 * kept even when the advance then diverged, as a reading taken is. */
static void take_readings(eng_bench *b)
{
	lab_reading *r;

	if (!b->lab->taken)
		return;
	while ((r = b->lab->taken(b->model)) != NULL)
		session_add_reading(b->sess, r);
}

int bench_advance(eng_bench *b, long ticks, char **cause)
{
	if (ticks <= 0)
		return 0;
	if (room_for(b, ticks, cause))
		return -1;
	if (b->lab->advance(b->model, ticks, cause)) {
		take_readings(b);
		return -1;
	}
	b->sess->tick += ticks;
	take_readings(b);
	/* a trim turns the variac as time goes */
	refresh_params(b);
	return 0;
}

int bench_log_allowed(const lab_ops *lab, const char *cmd, char **cause)
{
	char **st, **w;
	size_t ns = cmd_split(cmd, &st);
	int one = ns == 1 && strcmp(st[0], cmd) == 0, n, ok = 0;

	for (size_t i = 0; i < ns; i++)
		free(st[i]);
	free(st);
	/* `benchtop script` prints each entry on a line of its own, where a
	 * ';' or a '#' would start another command or a comment. */
	if (!one) {
		*cause = xstrdup("a log entry is one command, with no ';' or '#' outside quotes");
		return -1;
	}
	n = cmd_words(cmd, &w);
	if (n < 0) {
		*cause = xstrdup("a quote is not closed");
		return -1;
	}
	if (n > 0) {
		const bench_cmd *c = bench_cmd_find(w[0]);

		/* bench_exec takes the table's commands before any action. */
		ok = c ? (c->flags & BENCH_CMD_LOGGED) != 0 : lab_action_index(lab, w[0]) >= 0;
	}
	if (!ok) {
		strbuf what;

		sb_init(&what);
		for (size_t i = 0; i < bench_ncmds; i++)
			if (bench_cmds[i].flags & BENCH_CMD_LOGGED)
				sb_printf(&what, "%s%s", what.len ? ", " : "", bench_cmds[i].name);
		for (size_t i = 0; i < lab->nactions; i++)
			sb_printf(&what, ", %s", lab->actions[i].name);
		*cause = xasprintf("'%.40s' cannot be in a command log, which holds only what "
				   "changes the bench: %s",
				   n > 0 ? w[0] : "", what.s);
		sb_free(&what);
	}
	cmd_free_words(n, w);
	return ok ? 0 : -1;
}

/* Moves the replay on to tick a chunk at a time, so that a long session
 * shows progress and a signal stops it within milliseconds. */
static int replay_to(eng_bench *b, long tick, long total, char **cause)
{
	while (b->sess->tick < tick) {
		long step = tick - b->sess->tick;

		if (eng_interrupted) {
			*cause = xasprintf("the replay was stopped by a signal at t=%.3f s of %.3f s",
					   (double)b->sess->tick / LAB_TICKS_PER_S,
					   (double)total / LAB_TICKS_PER_S);
			return -1;
		}
		if (bench_advance(b, step < REPLAY_CHUNK ? step : REPLAY_CHUNK, cause))
			return -1;
		if (bench_replay_progress)
			bench_replay_progress(b->sess->tick, total);
	}
	return 0;
}

eng_bench *bench_from_session(const eng_session *s, char **cause)
{
	eng_bench *b;
	strbuf out;

	if (s->tick < 0 || s->tick > BENCH_MAX_TICKS) {
		*cause = xasprintf("its time, %.3f s, is past the %ld s a session can hold",
				   (double)s->tick / LAB_TICKS_PER_S, BENCH_MAX_S);
		return NULL;
	}
	/* Rebuild from the initial parameters, then replay the log. */
	b = bench_make(s->lab, s->seed, s->initial, &s->rig, cause);
	if (!b)
		return NULL;
	sb_init(&out);
	b->replaying = 1;
	for (size_t i = 0; i < s->nlog; i++) {
		const eng_logent *e = &s->log[i];
		char *err = NULL;

		/* The reader checks both, but a session may come from elsewhere:
		 * nothing in a log acts outside the bench, and no entry is run at
		 * a time other than its own. */
		if (e->tick < b->sess->tick)
			err = xasprintf("it is at t=%.3f s, before the bench's time %.3f s",
					(double)e->tick / LAB_TICKS_PER_S,
					(double)b->sess->tick / LAB_TICKS_PER_S);
		if (err || bench_log_allowed(b->lab, e->cmd, &err) ||
		    replay_to(b, e->tick, s->tick, &err) || bench_exec(b, e->cmd, &out, &err)) {
			*cause = xasprintf("log entry %zu (%.60s): %s", i + 1, e->cmd, err);
			free(err);
			goto fail;
		}
		sb_clear(&out);
	}
	if (replay_to(b, s->tick, s->tick, cause))
		goto fail;
	/* What the lab said while it replayed was said when it happened: it
	 * is not news to the front end that takes the bench now. */
	bench_notices(b, &out);
	b->replaying = 0;
	sb_free(&out);
	return b;
fail:
	sb_free(&out);
	bench_free(b);
	return NULL;
}

/* A word as the log and the session file spell it: quoted when it must be. */
static void add_word(strbuf *out, const char *w)
{
	if (*w && !strpbrk(w, " \t;#\"\\")) {
		sb_add(out, w);
		return;
	}
	sb_addc(out, '"');
	for (; *w; w++) {
		if (*w == '"' || *w == '\\')
			sb_addc(out, '\\');
		sb_addc(out, *w);
	}
	sb_addc(out, '"');
}

static void log_words(eng_bench *b, int n, char **w)
{
	strbuf line;

	sb_init(&line);
	for (int i = 0; i < n; i++) {
		if (i)
			sb_addc(&line, ' ');
		add_word(&line, w[i]);
	}
	session_log(b->sess, b->sess->tick, line.s);
	sb_free(&line);
	b->saved = 0;
}

/* The one message for words a command does not take, the table's and the
 * benches' actions alike: what it takes and what it does. */
static int usage_error(const char *name, const char *usage, const char *help, char **cause)
{
	*cause = xasprintf("usage: %s%s%s - %s", name, *usage ? " " : "", usage, help);
	return -1;
}

static int arg_count(int n, char **w, const char *usage, int lo, int hi, const char *help,
		     char **cause)
{
	if (n - 1 < lo || (hi != BENCH_ANY_ARGS && n - 1 > hi))
		return usage_error(w[0], usage, help, cause);
	return 0;
}

static void list_names(const lab_ops *lab, strbuf *out)
{
	for (size_t i = 0; i < lab->nparams; i++)
		sb_printf(out, "%s%s", i ? ", " : "", lab->params[i].name);
}

static int find_param(eng_bench *b, const char *name, char **cause)
{
	int i = lab_param_index(b->lab, name);

	if (i < 0) {
		strbuf names;

		sb_init(&names);
		list_names(b->lab, &names);
		*cause = xasprintf("unknown parameter '%.40s'; the %s bench has %s", name, b->lab->id,
				   names.s);
		sb_free(&names);
	}
	return i;
}

static void show_param(eng_bench *b, int i, strbuf *out)
{
	const lab_param *p = &b->lab->params[i];

	sb_printf(out, "%s = ", p->name);
	lab_param_format(p, b->params[i], out);
	if (*p->unit)
		sb_printf(out, " %s", p->unit);
	sb_addc(out, '\n');
}

static void show_params(eng_bench *b, strbuf *out)
{
	sb_printf(out, "%-8s %10s %-10s %-18s %s\n", "name", "value", "unit", "range", "help");
	for (size_t i = 0; i < b->lab->nparams; i++) {
		const lab_param *p = &b->lab->params[i];
		strbuf v, r;

		sb_init(&v);
		sb_init(&r);
		lab_param_format(p, b->params[i], &v);
		if (p->kind == LAB_CHOICE) {
			for (size_t k = 0; p->choices[k]; k++)
				sb_printf(&r, "%s%s", k ? "|" : "", p->choices[k]);
		} else if (p->kind == LAB_SWITCH) {
			sb_add(&r, "0|1");
		} else {
			sb_printf(&r, "%g..%g", p->min, p->max);
		}
		sb_printf(out, "%-8s %10s %-10s %-18s %s\n", p->name, v.s, *p->unit ? p->unit : "-",
			  r.s, p->help);
		sb_free(&v);
		sb_free(&r);
	}
}

static int wait_ticks(eng_bench *b, double seconds, const char *what, char **cause)
{
	long ticks;

	if (!(seconds >= 0) || seconds > BENCH_MAX_S) {
		*cause = xasprintf("%s takes 0 to %ld seconds of simulated time", what, BENCH_MAX_S);
		return -1;
	}
	ticks = lround(seconds * LAB_TICKS_PER_S);
	/* Refused alike on both clocks: the screen would otherwise take the
	 * wait and stop the clock when the day runs out. */
	if (room_for(b, ticks, cause))
		return -1;
	if (b->clock == BENCH_REALTIME) {
		b->hold = b->sess->tick + ticks;
		return 0;
	}
	return bench_advance(b, ticks, cause);
}

/* Scripts wait for an action that takes time (a trim, a sweep) to end. A
 * replay does not: every front end holds the statements after an action
 * until it ends, so the log's next entry is no earlier than that anyway,
 * and a session saved while the action was under way (the screen's
 * autosave, mid-trim) ends before it ends. */
/* Runs the clock while the lab is busy (a sweep), passing on what it says
 * as it goes: a bench need not hold a long action's lines until it ends. */
static int wait_busy(eng_bench *b, strbuf *out, char **cause)
{
	long waited = 0;

	if (b->clock != BENCH_VIRTUAL || b->replaying || !b->lab->busy)
		return 0;
	while (b->lab->busy(b->model)) {
		if (waited >= BUSY_LIMIT_S * LAB_TICKS_PER_S) {
			*cause = xasprintf("still under way after %d s of simulated time",
					   BUSY_LIMIT_S);
			return -1;
		}
		if (bench_advance(b, 10, cause))
			return -1;
		bench_notices(b, out);
		waited += 10;
	}
	return 0;
}

static void show_readings(eng_bench *b, strbuf *out)
{
	eng_session *s = b->sess;

	if (!s->nreadings) {
		sb_add(out, "no readings yet: record takes one\n");
		return;
	}
	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];

		sb_printf(out, "%3zu  t=%.3f s  %-14s", i + 1, (double)r->tick / LAB_TICKS_PER_S,
			  r->label);
		for (size_t k = 0; k < r->nfields; k++) {
			const lab_field *f = &r->fields[k];

			if (f->text)
				sb_printf(out, " %s=%s", f->name, f->text);
			else
				sb_printf(out, " %s=%.6g", f->name, f->value);
		}
		for (size_t k = 0; k < r->ntraces; k++)
			sb_printf(out, " [trace %s: %zu points]", r->traces[k]->name,
				  r->traces[k]->nrows);
		sb_addc(out, '\n');
	}
}

static int cmd_record(const bench_call *c)
{
	eng_bench *b = c->b;
	int n = c->argc;
	char **w = c->argv, **cause = c->cause;
	strbuf label, said, *out = c->out;
	lab_reading *r;

	sb_init(&label);
	for (int i = 1; i < n; i++)
		sb_printf(&label, "%s%s", i > 1 ? " " : "", w[i]);
	/* The session file holds words up to this: a longer label would make
	 * a file that cannot be opened. */
	if (label.len > BENCH_MAX_WORD) {
		*cause = xasprintf("a label is at most %d bytes, and this one has %zu",
				   BENCH_MAX_WORD, label.len);
		sb_free(&label);
		return -1;
	}
	r = reading_new(b->sess->tick, label.s);
	sb_free(&label);
	sb_init(&said);
	if (b->lab->record(b->model, r, &said, cause)) {
		reading_free(r);
		sb_free(&said);
		return -1;
	}
	session_add_reading(b->sess, r);
	sb_printf(out, "reading %zu \"%s\" at t=%.3f s: %s\n", b->sess->nreadings, r->label,
		  (double)r->tick / LAB_TICKS_PER_S, said.s);
	sb_free(&said);
	/* The log keeps the label the lab chose, so a replay names it alike. */
	{
		char *lw[2] = { "record", r->label };

		log_words(b, 2, lw);
	}
	return 0;
}

static int cmd_seed(const bench_call *c)
{
	eng_bench *b = c->b;
	char **w = c->argv, **cause = c->cause;
	unsigned long v;
	lab_model *m;

	if (parse_seed(w[1], &v)) {
		*cause = xasprintf("seed takes a whole number from 0 to %ld, not '%.40s'",
				   ENG_SEED_MAX, w[1]);
		return -1;
	}
	if (b->sess->tick || b->sess->nlog || b->sess->nreadings) {
		*cause = xstrdup("seed must come before anything else happens on the bench");
		return -1;
	}
	/* The new model first: one the lab cannot make leaves the old one. */
	m = make_model(b, v);
	if (!m) {
		*cause =
		    xasprintf("the %s bench could not be set up with seed %lu: the seed stays %lu",
			      b->lab->id, v, b->sess->seed);
		return -1;
	}
	b->lab->destroy(b->model);
	b->model = m;
	b->sess->seed = v;
	sb_printf(c->out, "seed %lu\n", v);
	return 0;
}

static int cmd_set(const bench_call *c)
{
	eng_bench *b = c->b;
	char **w = c->argv, **cause = c->cause;
	double v;
	int i;
	strbuf canon;

	if ((i = find_param(b, w[1], cause)) < 0)
		return -1;
	if (lab_param_parse(&b->lab->params[i], w[2], &v, cause))
		return -1;
	if (b->lab->set(b->model, (size_t)i, v, cause))
		return -1;
	b->params[i] = v;
	refresh_params(b);
	sb_init(&canon);
	lab_param_format(&b->lab->params[i], v, &canon);
	{
		char *lw[3] = { "set", w[1], canon.s };

		log_words(b, 3, lw);
	}
	sb_free(&canon);
	show_param(b, i, c->out);
	return 0;
}

/* Puts the bench back as it was before the action logged as entry nlog at
 * tick, which ran on and then failed: the model is rebuilt from the
 * session without it (a model that has run on has no other way back), and
 * the entry and the time since go. If even that fails, the action stays
 * logged, as the model still has it, and *cause says so. */
static void undo_action(eng_bench *b, size_t nlog, long tick, int saved, char **cause)
{
	eng_session upto = *b->sess;
	eng_bench *nb;
	lab_model *m;
	char *err = NULL;

	upto.nlog = nlog;
	upto.tick = tick;
	nb = bench_from_session(&upto, &err);
	if (!nb) {
		char *was = *cause;

		*cause = xasprintf("%s; the bench could not be put back as it was before (%s), so "
				   "'%s' stays in the log",
				   was, err ? err : "?", b->sess->log[nlog].cmd);
		free(was);
		free(err);
		return;
	}
	m = b->model;
	b->model = nb->model;
	nb->model = m;
	memcpy(b->params, nb->params, sizeof b->params);
	bench_free(nb);
	{
		char *was = *cause;

		*cause = xasprintf("%s: the bench is back as it was before '%s'", was,
				   b->sess->log[nlog].cmd);
		free(was);
	}
	for (size_t i = nlog; i < b->sess->nlog; i++)
		free(b->sess->log[i].cmd);
	b->sess->nlog = nlog;
	b->sess->tick = tick;
	b->saved = saved;
}

static int do_action(eng_bench *b, int a, int n, char **w, strbuf *out, char **cause)
{
	const lab_action *act = &b->lab->actions[a];
	size_t nlog = b->sess->nlog;
	long tick = b->sess->tick;
	int saved = b->saved;
	strbuf said;

	if (arg_count(n, w, act->usage, act->min_args, act->max_args, act->help, cause))
		return -1;
	sb_init(&said);
	if (b->lab->act(b->model, (size_t)a, n - 1, w + 1, &said, cause)) {
		sb_free(&said);
		return -1;
	}
	log_words(b, n, w);
	refresh_params(b);
	if (said.len)
		sb_printf(out, "%s\n", said.s);
	sb_free(&said);
	if (wait_busy(b, out, cause)) {
		undo_action(b, nlog, tick, saved, cause);
		return -1;
	}
	return 0;
}

/* What every statement must be before it runs: printable words, and short
 * enough as the log spells them (record's label is held to its own limit
 * in cmd_record) that the session file takes them back. */
static int check_words(int n, char **w, char **cause)
{
	strbuf canon;
	int rc = 0;

	for (int i = 0; i < n; i++)
		for (const unsigned char *p = (const unsigned char *)w[i]; *p; p++)
			if (*p < ' ' || *p == 0x7f) {
				*cause = xasprintf("a control character (0x%02x) in a command: "
						   "commands are printable text",
						   *p);
				return -1;
			}
	if (strcmp(w[0], "record") == 0)
		return 0;
	sb_init(&canon);
	for (int i = 0; i < n; i++) {
		if (i)
			sb_addc(&canon, ' ');
		add_word(&canon, w[i]);
	}
	if (canon.len > BENCH_MAX_STMT) {
		*cause = xasprintf("a command is at most %d bytes, and this one has %zu",
				   BENCH_MAX_STMT, canon.len);
		rc = -1;
	}
	sb_free(&canon);
	return rc;
}

void bench_notices(eng_bench *b, strbuf *out)
{
	if (b->lab->notices)
		b->lab->notices(b->model, out);
}

static int cmd_get(const bench_call *c)
{
	int i = find_param(c->b, c->argv[1], c->cause);

	if (i < 0)
		return -1;
	show_param(c->b, i, c->out);
	return 0;
}

static int cmd_params(const bench_call *c)
{
	show_params(c->b, c->out);
	return 0;
}

/* wait SECONDS and at SECONDS: the one reading of the number, and the same
 * checks on the screen (which holds the statements after it) as in a
 * script (which moves the clock there and then). */
static int wait_or_at(const bench_call *c, int at)
{
	eng_bench *b = c->b;
	double v;

	double now = (double)b->sess->tick / LAB_TICKS_PER_S;

	/* Each refusal names what was typed and what is taken. */
	if (parse_double(c->argv[1], &v)) {
		if (at)
			*c->cause = xasprintf("at takes a time in seconds from t=%.3f (now) to %ld, "
					      "not '%.40s'",
					      now, BENCH_MAX_S, c->argv[1]);
		else
			*c->cause = xasprintf("wait takes a number of seconds from 0 to %ld, not "
					      "'%.40s'",
					      BENCH_MAX_S, c->argv[1]);
		return -1;
	}
	if (at && lround(v * LAB_TICKS_PER_S) < b->sess->tick) {
		*c->cause = xasprintf("it is already t=%.3f s, past %.40s: at takes a time from "
				      "%.3f to %ld s",
				      now, c->argv[1], now, BENCH_MAX_S);
		return -1;
	}
	if (at && v > BENCH_MAX_S) {
		*c->cause = past_day(b, v);
		return -1;
	}
	if (!at && (!(v >= 0) || v > BENCH_MAX_S)) {
		*c->cause = xasprintf("wait takes 0 to %ld seconds of simulated time, not %.40s",
				      BENCH_MAX_S, c->argv[1]);
		return -1;
	}
	return wait_ticks(b, at ? v - (double)b->sess->tick / LAB_TICKS_PER_S : v, c->argv[0],
			  c->cause);
}

static int cmd_wait(const bench_call *c)
{
	return wait_or_at(c, 0);
}

static int cmd_at(const bench_call *c)
{
	return wait_or_at(c, 1);
}

static int cmd_readings(const bench_call *c)
{
	show_readings(c->b, c->out);
	return 0;
}

static int cmd_save(const bench_call *c)
{
	eng_bench *b = c->b;

	if (!bench_save_hook) {
		*c->cause = xstrdup("save is not available here");
		return -1;
	}
	if (bench_save_hook(b->sess, c->argv[1], c->cause))
		return -1;
	sb_printf(c->out, "saved %s\n", c->argv[1]);
	free(b->last_save);
	b->last_save = xstrdup(c->argv[1]);
	b->saved = 1;
	return 0;
}

static int cmd_analyze(const bench_call *c)
{
	int json = c->argc == 2;

	if (json && strcmp(c->argv[1], "--json") != 0)
		return usage_error(c->argv[0], c->cmd->usage, c->cmd->help, c->cause);
	if (bench_analysis_closed(c->b, c->cause))
		return -1;
	if (bench_analyze(c->b->sess, json, c->out, c->cause))
		return -1;
	if (json)
		sb_addc(c->out, '\n');
	return 0;
}

/* Whether s holds an answer. */
static int any_answer(const eng_session *s)
{
	for (size_t i = 0; i < s->lab->nanswers; i++)
		if (s->answers[i].given)
			return 1;
	return 0;
}

int bench_analysis_closed(const eng_bench *b, char **cause)
{
	if (!b->analysis_locked || b->submitted)
		return 0;
	*cause = xstrdup("the analysis opens once you have submitted (the class's setting): "
			 "answer, then submit");
	return -1;
}

int bench_analyze(const eng_session *s, int json, strbuf *out, char **cause)
{
	size_t start = out->len;
	char *end;

	if (s->lab->analyze(s, json, out, cause))
		return -1;
	if (!any_answer(s))
		return 0;
	if (!json) {
		sb_add(out, "\nAnswers given\n");
		bench_show_answers(s, out);
		return 0;
	}
	/* The bench's one object gains "answers" as its last key: names are
	 * the bench's own identifiers and values numbers, so nothing here
	 * needs escaping. */
	end = strrchr(out->s + start, '}');
	if (!end)
		return 0;
	{
		strbuf a;
		size_t at = (size_t)(end - out->s);
		int first = 1;

		sb_init(&a);
		sb_add(&a, ",\"answers\":{");
		for (size_t i = 0; i < s->lab->nanswers; i++) {
			if (!s->answers[i].given)
				continue;
			sb_printf(&a, "%s\"%s\":{\"value\":", first ? "" : ",", s->lab->answers[i].name);
			sb_add_double(&a, s->answers[i].value);
			sb_printf(&a, ",\"unit\":\"%s\",\"t_s\":%.3f}", s->lab->answers[i].unit,
				  (double)s->answers[i].tick / LAB_TICKS_PER_S);
			first = 0;
		}
		sb_addc(&a, '}');
		sb_add(&a, end);
		out->len = at;
		out->s[at] = '\0';
		sb_add(out, a.s);
		sb_free(&a);
	}
	return 0;
}

void bench_show_answers(const eng_session *s, strbuf *out)
{
	const lab_ops *lab = s->lab;

	for (size_t i = 0; i < lab->nanswers; i++) {
		const lab_answer *a = &lab->answers[i];
		strbuf v;

		sb_init(&v);
		if (s->answers[i].given) {
			sb_add_double(&v, s->answers[i].value);
			if (*a->unit)
				sb_printf(&v, " %s", a->unit);
		} else {
			sb_printf(&v, "(not given%s%s)", *a->unit ? ", " : "", a->unit);
		}
		sb_printf(out, "%-12s %s%-18s %s\n", a->name, s->answers[i].given ? "= " : "  ", v.s,
			  a->help);
		sb_free(&v);
	}
}

/* answer: what the bench asks for; answer NAME VALUE: a result reported. */
static int cmd_answer(const bench_call *c)
{
	eng_bench *b = c->b;
	const lab_ops *lab = b->lab;
	int a;
	double v;

	if (c->argc == 1) {
		if (!lab->nanswers) {
			sb_printf(c->out, "the %s bench asks for no answers\n", lab->id);
			return 0;
		}
		bench_show_answers(b->sess, c->out);
		return 0;
	}
	if (c->argc != 3)
		return usage_error(c->argv[0], c->cmd->usage, c->cmd->help, c->cause);
	a = lab_answer_index(lab, c->argv[1]);
	if (a < 0) {
		strbuf names;

		sb_init(&names);
		for (size_t i = 0; i < lab->nanswers; i++)
			sb_printf(&names, "%s%s", i ? ", " : "", lab->answers[i].name);
		*c->cause = lab->nanswers
				    ? xasprintf("the %s bench asks for no answer '%.40s'; it asks for %s",
						lab->id, c->argv[1], names.s)
				    : xasprintf("the %s bench asks for no answers", lab->id);
		sb_free(&names);
		return -1;
	}
	if (parse_double(c->argv[2], &v) || !isfinite(v)) {
		*c->cause = xasprintf("answer %s takes a number, not '%.40s'", lab->answers[a].name,
				      c->argv[2]);
		return -1;
	}
	b->sess->answers[a] = (eng_answer){ 1, v, b->sess->tick };
	{
		strbuf num;
		char *lw[3] = { "answer", (char *)lab->answers[a].name, NULL };

		/* The log spells the number as it reads back exactly. */
		sb_init(&num);
		sb_add_double(&num, v);
		lw[2] = num.s;
		log_words(b, 3, lw);
		sb_free(&num);
	}
	if (!b->replaying) {
		sb_printf(c->out, "answer %s = ", lab->answers[a].name);
		sb_add_double(c->out, v);
		sb_printf(c->out, "%s%s\n", *lab->answers[a].unit ? " " : "", lab->answers[a].unit);
	}
	return 0;
}

static int cmd_submit(const bench_call *c)
{
	if (!bench_submit_hook) {
		*c->cause = xstrdup("this session is not in a class: submit puts a session into a "
				    "class's drop box (benchtop --class DIR, benchtop-class(7))");
		return -1;
	}
	if (bench_submit_hook(c->b->sess, c->out, c->cause))
		return -1;
	c->b->submitted = 1;
	return 0;
}

static int cmd_help(const bench_call *c)
{
	bench_help(c->b->lab, c->argc > 1 ? c->argv[1] : NULL, c->out);
	return 0;
}

static int cmd_quit(const bench_call *c)
{
	c->b->quit = 1;
	return 0;
}

/* The clock commands have the clock and nothing else (bench_call.b is
 * NULL): what they may do is the same whoever runs them. */
static int cmd_pause(const bench_call *c)
{
	c->clock->paused = 1;
	sb_add(c->out, "paused\n");
	return 0;
}

static int cmd_resume(const bench_call *c)
{
	c->clock->paused = 0;
	sb_add(c->out, "running\n");
	return 0;
}

static int cmd_speed(const bench_call *c)
{
	double v;

	/* Refused outside the range, not clamped: bad input changes nothing. */
	if (parse_double(c->argv[1], &v) || !(v >= BENCH_SCALE_MIN && v <= BENCH_SCALE_MAX)) {
		*c->cause = xasprintf("speed takes a time scale from %g to %g, not '%.40s'",
				      BENCH_SCALE_MIN, BENCH_SCALE_MAX, c->argv[1]);
		return -1;
	}
	c->clock->scale = v;
	sb_printf(c->out, "time scale %gx\n", v);
	return 0;
}

#define LOGGED  BENCH_CMD_LOGGED
#define CLOCK   BENCH_CMD_CLOCK
#define OUTSIDE BENCH_CMD_OUTSIDE
/* In the order help lists them. The range in speed's help is
 * BENCH_SCALE_MIN .. BENCH_SCALE_MAX. */
const bench_cmd bench_cmds[] = {
	{ "set", NULL, "NAME VALUE", 2, 2, LOGGED, BENCH_COMPLETE_SETTING,
	  "change a parameter (params lists them)", cmd_set },
	{ "get", NULL, "NAME", 1, 1, 0, BENCH_COMPLETE_PARAM, "show a parameter's value", cmd_get },
	{ "params", NULL, "", 0, 0, 0, BENCH_COMPLETE_NOTHING,
	  "list the parameters: name, value, unit, range, help", cmd_params },
	{ "wait", NULL, "SECONDS", 1, 1, 0, BENCH_COMPLETE_NOTHING, "let simulated time run on",
	  cmd_wait },
	{ "at", NULL, "SECONDS", 1, 1, 0, BENCH_COMPLETE_NOTHING,
	  "wait until simulated time SECONDS", cmd_at },
	{ "record", NULL, "[LABEL]", 0, BENCH_ANY_ARGS, LOGGED, BENCH_COMPLETE_NOTHING,
	  "take a reading of every instrument now", cmd_record },
	{ "readings", NULL, "", 0, 0, 0, BENCH_COMPLETE_NOTHING, "list the readings taken so far",
	  cmd_readings },
	{ "peaks", NULL, "[N]", 0, 1, 0, BENCH_COMPLETE_NOTHING,
	  "list a trace's cycles as a rule reads them", bench_cmd_peaks },
	{ "save", NULL, "FILE", 1, 1, OUTSIDE, BENCH_COMPLETE_NOTHING,
	  "write the whole session to FILE", cmd_save },
	{ "analyze", "analyse", "[--json]", 0, 1, 0, BENCH_COMPLETE_OPTION,
	  "the analysis of the readings", cmd_analyze },
	{ "answer", NULL, "[NAME VALUE]", 0, 2, LOGGED, BENCH_COMPLETE_NOTHING,
	  "report a result (alone: what the bench asks for)", cmd_answer },
	{ "submit", NULL, "", 0, 0, OUTSIDE, BENCH_COMPLETE_NOTHING,
	  "put the session into the class's drop box", cmd_submit },
	{ "help", NULL, "[TOPIC]", 0, 1, 0, BENCH_COMPLETE_TOPIC,
	  "this list, or more on a command, a parameter or the sheet", cmd_help },
	{ "quit", "exit", "", 0, 0, OUTSIDE, BENCH_COMPLETE_NOTHING,
	  "leave (the TUI autosaves first)", cmd_quit },
	{ "seed", NULL, "N", 1, 1, 0, BENCH_COMPLETE_NOTHING,
	  "seed the random imperfections (before anything else)", cmd_seed },
	{ "pause", NULL, "", 0, 0, CLOCK, BENCH_COMPLETE_NOTHING,
	  "stop the clock (live screen only)", cmd_pause },
	{ "resume", NULL, "", 0, 0, CLOCK, BENCH_COMPLETE_NOTHING,
	  "start the clock again (live screen only)", cmd_resume },
	{ "speed", NULL, "X", 1, 1, CLOCK, BENCH_COMPLETE_NOTHING,
	  "time scale, 0.1 to 10 (live screen only)", cmd_speed },
};
const size_t bench_ncmds = sizeof bench_cmds / sizeof bench_cmds[0];
#undef LOGGED
#undef CLOCK
#undef OUTSIDE

const bench_cmd *bench_cmd_find(const char *name)
{
	for (size_t i = 0; i < bench_ncmds; i++)
		if (strcmp(name, bench_cmds[i].name) == 0 ||
		    (bench_cmds[i].alias && strcmp(name, bench_cmds[i].alias) == 0))
			return &bench_cmds[i];
	return NULL;
}

/* Runs entry c on the bench, its words checked. */
static int run_cmd(eng_bench *b, const bench_cmd *c, int n, char **w, strbuf *out, char **cause)
{
	bench_call call = { .cmd = c, .b = b, .argc = n, .argv = w, .out = out, .cause = cause };
	bench_clockctl own = { 0, 1.0 };
	strbuf said;
	int rc;

	if (b->replaying && (c->flags & BENCH_CMD_OUTSIDE)) {
		/* bench_log_allowed keeps these out of a replay already; a replay
		 * never writes a file, whatever reaches here. */
		*cause = xasprintf("%s is not run from a session's log", w[0]);
		return -1;
	}
	if (arg_count(n, w, c->usage, c->min_args, c->max_args, c->help, cause))
		return -1;
	if (!(c->flags & BENCH_CMD_CLOCK))
		return c->run(&call);
	/* The screen runs these itself, through bench_clock_exec, the moment
	 * they are typed. A bench's own clock has nothing to pause, but the
	 * same function checks the words, so a script fails where the screen
	 * would, with the same message. */
	call.b = NULL;
	call.clock = &own;
	sb_init(&said);
	call.out = &said;
	rc = c->run(&call);
	sb_free(&said);
	if (!rc && b->clock == BENCH_VIRTUAL && !b->replaying)
		sb_printf(out, "(%s only matters on the live screen)\n", c->name);
	return rc;
}

int bench_exec(eng_bench *b, const char *stmt, strbuf *out, char **cause)
{
	char **w;
	int n = cmd_words(stmt, &w), rc, a;
	const bench_cmd *c;

	if (n < 0) {
		*cause = xstrdup("a quote is not closed");
		return -1;
	}
	if (n == 0)
		return 0;
	/* The table's commands come before a bench's actions of the same name. */
	if (check_words(n, w, cause)) {
		rc = -1;
	} else if ((c = bench_cmd_find(w[0]))) {
		rc = run_cmd(b, c, n, w, out, cause);
	} else if ((a = lab_action_index(b->lab, w[0])) >= 0) {
		rc = do_action(b, a, n, w, out, cause);
	} else {
		*cause = xasprintf("unknown command '%.40s' (help lists them)", w[0]);
		rc = -1;
	}
	cmd_free_words(n, w);
	/* what the bench said of its own accord while this ran (a trim that
	 * ended while a script waited for it) follows what the command said */
	bench_notices(b, out);
	return rc;
}

/* The clock entry stmt names, or NULL; *n and *w its words (free them). */
static const bench_cmd *clock_entry(const char *stmt, int *n, char ***w)
{
	const bench_cmd *c;

	*n = cmd_words(stmt, w);
	if (*n <= 0) {
		*n = 0;
		return NULL;
	}
	c = bench_cmd_find((*w)[0]);
	return c && (c->flags & BENCH_CMD_CLOCK) ? c : NULL;
}

int bench_clock_command(const char *stmt)
{
	char **w;
	int n;
	const bench_cmd *c = clock_entry(stmt, &n, &w);

	cmd_free_words(n, w);
	return c != NULL;
}

int bench_clock_exec(bench_clockctl *clk, const char *stmt, strbuf *out, char **cause)
{
	char **w;
	int n, rc = -1;
	const bench_cmd *c = clock_entry(stmt, &n, &w);
	bench_clockctl next = *clk;

	if (!c)
		*cause = xasprintf("'%.40s' is not a clock command", stmt);
	else if (!check_words(n, w, cause) &&
		 !arg_count(n, w, c->usage, c->min_args, c->max_args, c->help, cause)) {
		bench_call call = {
			.cmd = c, .clock = &next, .argc = n, .argv = w, .out = out, .cause = cause
		};

		rc = c->run(&call);
		if (rc == 0)
			*clk = next;
	}
	cmd_free_words(n, w);
	return rc;
}

int bench_run_text(eng_bench *b, const char *source, const char *text, size_t n, int line0,
		   strbuf *out, char **cause)
{
	const char *p = text, *end = text + n;
	int line = line0;

	while (p < end && !b->quit) {
		const char *nl = memchr(p, '\n', (size_t)(end - p));
		size_t len = nl ? (size_t)(nl - p) : (size_t)(end - p);
		char *l, **st;
		size_t ns;
		int rc = 0;

		/* As a C string the line would silently end there. */
		if (memchr(p, '\0', len)) {
			*cause = xasprintf("%s:%d: a NUL byte in the line: a script is text", source,
					   line);
			return -1;
		}
		l = xmalloc(len + 1);
		memcpy(l, p, len);
		l[len] = '\0';
		ns = cmd_split(l, &st);
		for (size_t i = 0; i < ns; i++) {
			char *err = NULL;

			if (!rc && !b->quit && bench_exec(b, st[i], out, &err)) {
				*cause = xasprintf("%s:%d: %s", source, line, err);
				free(err);
				rc = -1;
			}
			free(st[i]);
		}
		free(st);
		free(l);
		if (rc)
			return -1;
		line++;
		p = nl ? nl + 1 : end;
	}
	return 0;
}

void bench_sheet(const lab_ops *lab, strbuf *out)
{
	if (!lab->sheet) {
		sb_add(out, "no lab sheet\n");
		return;
	}
	sb_add(out, lab->sheet);
	if (!lab->nanswers)
		return;
	/* The same words for every bench: what a class asks of the sheet's
	 * results, whichever bench they come from. */
	sb_add(out, "\nIN A CLASS\n"
		    "  In a class (benchtop --class DIR) the rig is your own: its hidden values\n"
		    "  differ a little from the labels and from your neighbours' rigs, so your\n"
		    "  results are your own too. Report each of these with answer NAME VALUE\n"
		    "  (answer alone says what each is), then hand the session in with submit:\n");
	for (size_t i = 0; i < lab->nanswers; i++)
		sb_printf(out, "    %-12s %s\n", lab->answers[i].name,
			  *lab->answers[i].unit ? lab->answers[i].unit : "(a number)");
}

void bench_help(const lab_ops *lab, const char *topic, strbuf *out)
{
	const bench_cmd *c;
	int i;

	if (!topic) {
		sb_printf(out, "commands (one a line or separated by ';'; '#' starts a comment):\n");
		for (size_t k = 0; k < bench_ncmds; k++) {
			c = &bench_cmds[k];
			sb_printf(out, "  %-9s %-22s %s", c->name, c->usage, c->help);
			if (c->alias)
				sb_printf(out, " (or %s)", c->alias);
			sb_addc(out, '\n');
		}
		sb_printf(out, "on the %s bench:\n", lab->id);
		for (size_t k = 0; k < lab->nactions; k++)
			sb_printf(out, "  %-9s %-22s %s\n", lab->actions[k].name,
				  lab->actions[k].usage, lab->actions[k].help);
		sb_add(out, "help NAME tells more of a command or a parameter; help sheet shows the "
			    "lab sheet\n");
		return;
	}
	if (strcmp(topic, "sheet") == 0) {
		bench_sheet(lab, out);
		return;
	}
	if ((c = bench_cmd_find(topic))) {
		sb_printf(out, "%s %s\n  %s\n", c->name, c->usage, c->help);
		return;
	}
	if ((i = lab_action_index(lab, topic)) >= 0) {
		sb_printf(out, "%s %s\n  %s\n", lab->actions[i].name, lab->actions[i].usage,
			  lab->actions[i].help);
		return;
	}
	if ((i = lab_param_index(lab, topic)) >= 0) {
		const lab_param *p = &lab->params[i];

		sb_printf(out, "%s [%s]: %s; from %g to %g, default ", p->name,
			  *p->unit ? p->unit : "-", p->help, p->min, p->max);
		lab_param_format(p, p->def, out);
		sb_addc(out, '\n');
		return;
	}
	sb_printf(out, "no help on '%.40s': help lists the commands, params the parameters\n", topic);
}

void bench_list_commands(const lab_ops *lab, strbuf *out)
{
	for (size_t k = 0; k < bench_ncmds; k++) {
		const bench_cmd *c = &bench_cmds[k];

		sb_printf(out, "%s\t%s\t%s\n", c->name, c->usage, c->help);
		if (c->alias)
			sb_printf(out, "%s\t%s\tthe same as %s\n", c->alias, c->usage, c->name);
	}
	for (size_t k = 0; lab && k < lab->nactions; k++)
		sb_printf(out, "%s\t%s\t%s\n", lab->actions[k].name, lab->actions[k].usage,
			  lab->actions[k].help);
}
