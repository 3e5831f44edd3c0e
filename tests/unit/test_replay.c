/*
 * tests/unit/test_replay.c - replaying a session never acts outside the
 * bench, stops on a signal and shows its progress, keeps within the time a
 * session can hold, runs each logged command at its own tick, and scripts
 * with a NUL byte in them are refused at that line.
 */
#include <gsl/gsl_errno.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "../labs/lab.h"
#include "../saves/session_file.h"
#include "bench_check.h"

static char tmpdir[] = "/tmp/test_replay.XXXXXX";

static int exists(const char *path)
{
	struct stat st;

	return lstat(path, &st) == 0;
}

static void test_log_allowed(void)
{
	const lab_ops *free_lab = lab_find("free"), *gear = lab_find("gear");
	static const char *const good[] = { "set M 1.5", "record", "record \"a; b # c\"",
					    "release 15", "hang 1" };
	static const char *const bad[] = {
		"save /tmp/x", "analyze",      "analyse --json", "quit", "exit",     "seed 3",
		"wait 1",      "at 5",         "help",           "get M", "params",  "readings",
		"pause",       "resume",       "speed 2",        "frob",  "set M 1; save /tmp/x",
		"record # x",  "release \"10", "trim 800",
	};

	for (size_t i = 0; i < sizeof good / sizeof *good; i++) {
		char *cause = NULL;

		check(bench_log_allowed(free_lab, good[i], &cause) == 0,
		      "a log may hold '%s' (%s)", good[i], cause ? cause : "ok");
		free(cause);
	}
	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		char *cause = NULL;

		check(bench_log_allowed(free_lab, bad[i], &cause) == -1 && cause && *cause,
		      "a log may not hold '%s' (%s)", bad[i], cause ? cause : "allowed");
		free(cause);
	}
	{
		char *cause = NULL;

		check(bench_log_allowed(gear, "trim 800", &cause) == 0,
		      "each bench's own actions: trim on the gear bench (%s)", cause ? cause : "ok");
		free(cause);
	}
}

/* A session made in memory, as no reader would pass it: the replay itself
 * must refuse `save` and write nothing. */
static void test_replay_refuses(void)
{
	static const char *const evil[] = { "save %s", "set M 1; save %s", "quit", "analyze" };
	char *target = xasprintf("%s/pwned", tmpdir);

	for (size_t i = 0; i < sizeof evil / sizeof *evil; i++) {
		eng_session *s = session_new(lab_find("free"), 1);
		char *cmd = xasprintf(evil[i], target), *cause = NULL;
		eng_bench *b;

		s->tick = 2000;
		session_log(s, 0, "set M 0.5");
		session_log(s, 1000, cmd);
		b = bench_from_session(s, &cause);
		check(!b && cause && strstr(cause, "log entry 2") && !exists(target),
		      "a replay refuses '%s' at its entry and writes nothing (%s)", cmd,
		      cause ? cause : "replayed");
		free(cause);
		free(cmd);
		bench_free(b);
		session_free(s);
	}
	free(target);
}

static long progress_calls, progress_last, progress_total, progress_back;
static int progress_signal; /* raise this at the first report */

static void on_progress(long tick, long total)
{
	if (tick < progress_last)
		progress_back++;
	progress_last = tick;
	progress_total = total;
	if (progress_calls++ == 0 && progress_signal)
		raise(progress_signal);
}

static void on_signal(int sig)
{
	(void)sig;
	eng_interrupted = 1;
}

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* The most a session holds, with the forced bench's motor running fast:
 * the slowest replay there is. */
static eng_session *day_session(void)
{
	eng_session *s = session_new(lab_find("forced"), 1);

	s->tick = BENCH_MAX_TICKS;
	session_log(s, 0, "set oil vitrea");
	session_log(s, 0, "start");
	session_log(s, 0, "set speed 1500");
	return s;
}

static void test_replay_stops(void)
{
	static const int sigs[] = { SIGTERM, SIGINT };
	eng_session *s = day_session();

	bench_replay_progress = on_progress;
	for (size_t i = 0; i < sizeof sigs / sizeof *sigs; i++) {
		struct sigaction sa, old;
		char *cause = NULL;
		eng_bench *b;
		double t0;

		memset(&sa, 0, sizeof sa);
		sa.sa_handler = on_signal;
		sigemptyset(&sa.sa_mask);
		sigaction(sigs[i], &sa, &old);
		eng_interrupted = 0;
		progress_calls = progress_last = progress_back = 0;
		progress_signal = sigs[i];
		t0 = now_s();
		b = bench_from_session(s, &cause);
		check(!b && cause && strstr(cause, "stopped by a signal") &&
			      strstr(cause, "of 86400.000 s"),
		      "%s stops a replay of a day's session (%s)", i ? "SIGINT" : "SIGTERM",
		      cause ? cause : "it ran to the end");
		/* One chunk and the check after it: milliseconds. A replay that
		 * did not stop would take tens of seconds. */
		check(now_s() - t0 < 3, "and within moments of it (%.2f s)", now_s() - t0);
		check(progress_calls >= 1 && progress_total == BENCH_MAX_TICKS,
		      "the replay reported progress before it (%ld reports, of %ld ticks)",
		      progress_calls, progress_total);
		free(cause);
		bench_free(b);
		sigaction(sigs[i], &old, NULL);
	}
	eng_interrupted = 0;
	progress_signal = 0;
	session_free(s);

	/* A shorter one runs to its end, reporting as it goes. */
	s = session_new(lab_find("free"), 1);
	s->tick = 95 * LAB_TICKS_PER_S;
	session_log(s, 0, "release 10");
	session_log(s, 33 * LAB_TICKS_PER_S, "record");
	progress_calls = progress_last = progress_back = 0;
	{
		char *cause = NULL;
		eng_bench *b = bench_from_session(s, &cause);

		check(b && progress_calls >= 9 && progress_back == 0 &&
			      progress_last == 95 * LAB_TICKS_PER_S,
		      "progress goes forward to the session's time in steps (%ld reports, last %ld; %s)",
		      progress_calls, progress_last, cause ? cause : "ok");
		free(cause);
		bench_free(b);
	}
	bench_replay_progress = NULL;
	session_free(s);
}

/* Chunks of replay must not change the result: a long replay takes the
 * same readings as the run that made it. */
static void test_replay_exact(void)
{
	eng_bench *a = new_bench(lab_find("forced"), 9), *r;
	char *err = NULL;
	int same = 1;

	check(run(a, "start; set speed 650; wait 47.3; record; wait 61.05; record", &err) == 0,
	      "a forced run of 108 s (%s)", err ? err : "ok");
	free(err);
	err = NULL;
	r = bench_from_session(a->sess, &err);
	same = r && r->sess->nreadings == 2;
	for (size_t i = 0; same && i < 2; i++) {
		const lab_reading *x = a->sess->readings[i], *y = r->sess->readings[i];

		same = x->tick == y->tick && x->nfields == y->nfields;
		for (size_t k = 0; same && k < x->nfields; k++)
			same = x->fields[k].text ? !strcmp(x->fields[k].text, y->fields[k].text)
						 : !memcmp(&x->fields[k].value, &y->fields[k].value,
							   sizeof(double));
	}
	check(same, "its replay in chunks takes the same readings, bit for bit (%s)",
	      err ? err : "ok");
	free(err);
	bench_free(r);
	bench_free(a);
}

/* On the screen, a statement after a trim waits until the trim is over,
 * looking every tick; the log keeps that tick. A replay, which waits for a
 * trim in steps of its own, must still run the next command there. */
static void test_replay_after_busy(void)
{
	const lab_ops *lab = lab_find("gear");
	eng_bench *a = new_bench(lab, 4), *r;
	char *err = NULL;
	int rc;

	a->clock = BENCH_REALTIME;
	rc = run(a, "start; trim 830", &err);
	while (rc == 0 && lab->busy(a->model) && a->sess->tick < 600 * LAB_TICKS_PER_S)
		rc = bench_advance(a, 1, &err);
	if (rc == 0)
		rc = run(a, "record", &err);
	check(rc == 0 && a->sess->nreadings == 1, "a live trim, then a reading the tick it ends (%s)",
	      err ? err : "ok");
	free(err);
	err = NULL;
	r = bench_from_session(a->sess, &err);
	check(r && r->sess->nreadings == 1 && a->sess->nreadings == 1 &&
		      r->sess->readings[0]->tick == a->sess->readings[0]->tick &&
		      reading_get(r->sess->readings[0], "speed_rpm", -1) ==
			      reading_get(a->sess->readings[0], "speed_rpm", -2) &&
		      reading_get(r->sess->readings[0], "watts", -1) ==
			      reading_get(a->sess->readings[0], "watts", -2),
	      "the replay takes it at the same tick, %.3f s, with the same speed (%s)",
	      a->sess->nreadings ? (double)a->sess->readings[0]->tick / LAB_TICKS_PER_S : -1.0,
	      err ? err : "ok");
	free(err);
	err = NULL;
	bench_free(r);
	/* As `benchtop script` prints it, on a virtual clock. */
	{
		eng_bench *v = new_bench(lab, 4);
		strbuf script;

		sb_init(&script);
		for (size_t i = 0; i < a->sess->nlog; i++)
			sb_printf(&script, "at %.3f; %s\n",
				  (double)a->sess->log[i].tick / LAB_TICKS_PER_S, a->sess->log[i].cmd);
		rc = run(v, script.s, &err);
		check(rc == 0 && v->sess->nreadings == 1 &&
			      v->sess->readings[0]->tick == a->sess->readings[0]->tick,
		      "and the log as a script runs on a virtual clock to the same reading (%s)",
		      err ? err : "ok");
		free(err);
		sb_free(&script);
		bench_free(v);
	}
	bench_free(a);
}

static void test_time_limit(void)
{
	eng_bench *b = new_bench(lab_find("free"), 1);
	char *err = NULL, *text;
	eng_session *s;

	check(run(b, "wait 86400", &err) == 0 && b->sess->tick == BENCH_MAX_TICKS,
	      "a session runs to a day (%s)", err ? err : "ok");
	free(err);
	err = NULL;
	refuse(b, "wait 0.001", "at most 86400 s");
	refuse(b, "wait 86400.001", "0 to 86400 seconds");
	{
		char *cause = NULL;

		s = session_new(lab_find("free"), 1);
		s->tick = BENCH_MAX_TICKS + 1;
		check(!bench_from_session(s, &cause) && cause && strstr(cause, "86400"),
		      "bench_from_session refuses a session past a day (%s)", cause ? cause : "ok");
		free(cause);
		session_free(s);
	}
	/* What the bench saved at its limit opens again. */
	{
		strbuf t;

		sb_init(&t);
		session_format(b->sess, &t);
		s = session_parse(t.s, t.len, "day.bts", &err);
		check(s && s->tick == BENCH_MAX_TICKS, "a session at the limit reads back (%s)",
		      err ? err : "ok");
		session_free(s);
		free(err);
		err = NULL;
		sb_free(&t);
	}
	text = xstrdup("benchtop-session 1.0\nlab free\nseed 1\ntime 86400.001\n");
	s = session_parse(text, strlen(text), "t.bts", &err);
	check(!s && err && strstr(err, "t.bts:4:") && strstr(err, "0 to 86400 s"),
	      "the reader refuses a time past a day, at its line (%s)", err ? err : "read");
	free(err);
	free(text);
	bench_free(b);
}

static void test_nul(void)
{
	static const char script[] = "set M 0.5\nre\0cord\nrecord\n";
	eng_bench *b = new_bench(lab_find("free"), 1);
	strbuf out;
	char *err = NULL;
	int rc;

	sb_init(&out);
	rc = bench_run_text(b, "s.txt", script, sizeof script - 1, 1, &out, &err);
	check(rc == -1 && err && strcmp(err, "s.txt:2: a NUL byte in the line: a script is text") == 0,
	      "a NUL byte in a script is an error at its line (%s)", err ? err : "ran");
	check(b->sess->nreadings == 0 && b->sess->nlog == 1,
	      "the lines before it ran, the rest did not (%zu log entries, %zu readings)",
	      b->sess->nlog, b->sess->nreadings);
	free(err);
	sb_free(&out);
	bench_free(b);
}

int main(void)
{
	char *cmd;

	gsl_set_error_handler_off();
	/* as the front ends do: `save` reaches the file layer, so a replay
	 * that let it through would write */
	bench_save_hook = session_save;
	if (!mkdtemp(tmpdir)) {
		perror("mkdtemp");
		return 1;
	}
	test_log_allowed();
	test_replay_refuses();
	test_replay_stops();
	test_replay_exact();
	test_replay_after_busy();
	test_time_limit();
	test_nul();
	cmd = xasprintf("rm -rf '%s'", tmpdir);
	if (system(cmd) != 0)
		fprintf(stderr, "could not remove %s\n", tmpdir);
	free(cmd);
	return check_done();
}
