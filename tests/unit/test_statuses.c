/*
 * tests/unit/test_statuses.c - what the runner (engine/bench.c) does when
 * a lab says no: a model that cannot be made for a new seed or for a
 * session's parameters, and an action that fails after it was logged. Each
 * must leave the bench, its log and its session as they were, and say why.
 *
 * The benches that exist cannot be made to fail on demand, so the runner is
 * driven here through a lab of the test's own: one parameter, a model that
 * counts the ticks it was advanced, a create that refuses seed 13 or x = 13,
 * and actions that keep it busy for a while or for ever. It counts every
 * call made with no model, which a swallowed create would cause.
 */
#include <stdlib.h>
#include <string.h>

#include "../../engine/bench.h"
#include "check.h"

#define REFUSED     13   /* the seed, and the value of x, that create refuses */
#define WHILE_TICKS 2000 /* how long `run` keeps the model busy */

struct lab_model {
	double x;
	long ticks;   /* advanced so far */
	long busy_to; /* busy until this tick; -1: for ever */
};

static int null_calls; /* calls made with no model */

static const lab_param fake_params[] = {
	{ "x", "", 0, 100, 1, LAB_REAL, NULL, "a number" },
};

static const lab_action fake_actions[] = {
	{ "spin", "", 0, 0, "busy for ever", 0 },
	{ "run", "", 0, 0, "busy for 2 s", 0 },
};

static lab_model *fake_create(const double *params, unsigned long seed)
{
	lab_model *m;

	if (seed == REFUSED || params[0] == REFUSED)
		return NULL;
	m = xcalloc(1, sizeof *m);
	m->x = params[0];
	return m;
}

static void fake_destroy(lab_model *m)
{
	free(m);
}

static int fake_set(lab_model *m, size_t i, double v, char **cause)
{
	(void)i;
	(void)cause;
	if (!m) {
		null_calls++;
		return 0;
	}
	m->x = v;
	return 0;
}

static int fake_act(lab_model *m, size_t i, int argc, char **argv, strbuf *out, char **cause)
{
	(void)argc;
	(void)argv;
	(void)out;
	(void)cause;
	if (!m) {
		null_calls++;
		return 0;
	}
	m->busy_to = i == 0 ? -1 : m->ticks + WHILE_TICKS;
	return 0;
}

static int fake_advance(lab_model *m, long ticks, char **cause)
{
	(void)cause;
	if (!m) {
		null_calls++;
		return 0;
	}
	m->ticks += ticks;
	return 0;
}

static double fake_get(const lab_model *m, size_t i)
{
	(void)i;
	if (!m) {
		null_calls++;
		return 0;
	}
	return m->x;
}

static int fake_busy(const lab_model *m)
{
	if (!m) {
		null_calls++;
		return 0;
	}
	return m->busy_to < 0 || m->ticks < m->busy_to;
}

static int fake_record(lab_model *m, lab_reading *r, strbuf *out, char **cause)
{
	(void)out;
	(void)cause;
	if (!m) {
		null_calls++;
		return 0;
	}
	reading_num(r, "ticks", (double)m->ticks);
	reading_num(r, "x", m->x);
	return 0;
}

static void fake_view(const lab_model *m, lab_view *v)
{
	(void)m;
	(void)v;
}

static int fake_analyze(const eng_session *s, int json, strbuf *out, char **cause)
{
	(void)s;
	(void)json;
	(void)out;
	*cause = xstrdup("nothing to analyse");
	return -1;
}

static const lab_ops fake = {
	.id = "fake",
	.title = "a bench the test controls",
	.ready = 1,
	.params = fake_params,
	.nparams = sizeof fake_params / sizeof *fake_params,
	.actions = fake_actions,
	.nactions = sizeof fake_actions / sizeof *fake_actions,
	.create = fake_create,
	.destroy = fake_destroy,
	.set = fake_set,
	.act = fake_act,
	.advance = fake_advance,
	.get = fake_get,
	.busy = fake_busy,
	.record = fake_record,
	.view = fake_view,
	.analyze = fake_analyze,
};

/* Runs a line of statements, as a script would. */
static int exec(eng_bench *b, const char *line, char **cause)
{
	strbuf out;
	int rc;

	*cause = NULL;
	sb_init(&out);
	rc = bench_run_text(b, "test", line, strlen(line), 1, &out, cause);
	sb_free(&out);
	return rc;
}

/* What the model holds now, through a reading taken and then dropped. */
static double model_ticks(eng_bench *b)
{
	lab_reading *r = reading_new(0, "look");
	strbuf said;
	char *cause = NULL;
	double t;

	sb_init(&said);
	b->lab->record(b->model, r, &said, &cause);
	t = reading_get(r, "ticks", -1);
	reading_free(r);
	sb_free(&said);
	free(cause);
	return t;
}

/* seed N remakes the model: one that cannot be made leaves the old one. */
static void test_seed_refused(void)
{
	char *cause = NULL;
	eng_bench *b = bench_new(&fake, 1, &cause);
	lab_model *before = b->model;
	int rc;

	null_calls = 0;
	rc = exec(b, "seed 13", &cause);
	check(rc == -1 && cause && strstr(cause, "could not be set up"),
	      "seed 13, which the model refuses, is an error that says so (%s)",
	      cause ? cause : "accepted");
	free(cause);
	check(b->model == before && b->sess->seed == 1,
	      "and the bench keeps its model and seed 1 (seed %lu, %s model)", b->sess->seed,
	      b->model == before ? "the same"
	      : b->model         ? "another"
				 : "no");
	rc = exec(b, "wait 1; record", &cause);
	check(rc == 0 && null_calls == 0,
	      "the bench works on: wait and record reach a model (%d calls without one)", null_calls);
	free(cause);
	rc = exec(b, "seed 7", &cause);
	check(rc == -1, "seed still comes before anything else, refused or not");
	free(cause);
	bench_free(b);
}

/* A session whose parameters the model refuses is not opened with no
 * model behind it. */
static void test_session_refused(void)
{
	eng_session *s = session_new(&fake, 1);
	char *cause = NULL;
	eng_bench *b;

	s->initial[0] = REFUSED;
	s->tick = 1000;
	session_log(s, 500, "set x 2");
	null_calls = 0;
	b = bench_from_session(s, &cause);
	check(!b && cause && strstr(cause, "could not be set up"),
	      "a session with x = 13 to start from, which the model refuses, is refused (%s)",
	      cause ? cause : "opened");
	check(null_calls == 0, "and nothing was run with no model (%d calls)", null_calls);
	bench_free(b);
	free(cause);
	session_free(s);
}

/* An action is logged before a script waits for it to end; if the wait
 * fails, the bench goes back to where it was before the action. */
static void test_action_undone(void)
{
	char *cause = NULL;
	eng_bench *b = bench_new(&fake, 1, &cause);
	int rc;

	b->saved = 1; /* as if saved just now */
	exec(b, "set x 5; wait 1; record first", &cause);
	free(cause);
	b->saved = 1;
	rc = exec(b, "spin", &cause);
	check(rc == -1 && cause && strstr(cause, "still under way"),
	      "an action still busy after an hour of simulated time fails (%s)",
	      cause ? cause : "it did not");
	free(cause);
	check(b->sess->nlog == 2 && strcmp(b->sess->log[1].cmd, "record first") == 0,
	      "the failed action is not in the log (%zu entries, the last '%s')", b->sess->nlog,
	      b->sess->log[b->sess->nlog - 1].cmd);
	check(b->sess->tick == 1000 && model_ticks(b) == 1000,
	      "the session and the model are back at t = 1 s (session %ld, model %g ticks)",
	      b->sess->tick, model_ticks(b));
	check(!b->lab->busy(b->model) && b->params[0] == 5 && b->sess->nreadings == 1,
	      "the model is not spinning, x is 5 and the reading is kept");
	check(b->saved == 1, "and the session is as saved as it was");
	rc = exec(b, "wait 1; record second", &cause);
	check(rc == 0 && b->sess->nreadings == 2 &&
		  reading_get(b->sess->readings[1], "ticks", -1) == 2000,
	      "the bench goes on from there: the next reading is at t = 2 s (%g ticks)",
	      b->sess->nreadings == 2 ? reading_get(b->sess->readings[1], "ticks", -1) : -1);
	free(cause);
	bench_free(b);
}

/* A session saved while an action was under way (the screen autosaves
 * mid-trim) is rebuilt to its own time, not to the action's end. */
static void test_replay_mid_action(void)
{
	eng_session *s = session_new(&fake, 1);
	char *cause = NULL;
	eng_bench *b;

	session_log(s, 100, "run");
	s->tick = 600;
	b = bench_from_session(s, &cause);
	check(b && b->sess->tick == 600 && model_ticks(b) == 600,
	      "a session at t = 0.6 s, mid-action, is rebuilt at t = 0.6 s (at %ld ticks, model "
	      "%g) (%s)",
	      b ? b->sess->tick : -1, b ? model_ticks(b) : -1, cause ? cause : "ok");
	check(b && b->lab->busy(b->model), "with the action still under way");
	bench_free(b);
	free(cause);
	session_free(s);
}

int main(void)
{
	test_seed_refused();
	test_session_refused();
	test_action_undone();
	test_replay_mid_action();
	return check_done();
}
