/*
 * tests/unit/test_autosave_writer.c - autosaves written in the background:
 * the file holds the session as it was when the copy was taken, whatever
 * happened to the session after (its log and readings arrays grown and
 * moved); a newer copy replaces one still waiting; a copy put just before
 * the writer stops is still written; a failed write is told by the wait
 * and once by autosave_writer_failed; the writer's thread takes no signal
 * from outside, and none of the faults is blocked in it.
 */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../engine/bench.h"
#include "../labs/lab.h"
#include "../saves/autosave_writer.h"
#include "../saves/session_file.h"
#include "check.h"
#include "read_file.h"
#include "thread_mask.h"

static char dir[] = "/tmp/benchtop-bgsave.XXXXXX";

static char *formatted(const eng_session *s)
{
	strbuf b;

	sb_init(&b);
	session_format(s, &b);
	return sb_take(&b);
}

/* Runs a line of statements on the bench's virtual clock. */
static void run(eng_bench *b, const char *line)
{
	char **st;
	size_t n = cmd_split(line, &st);

	for (size_t i = 0; i < n; i++) {
		strbuf out;
		char *cause = NULL;

		sb_init(&out);
		if (bench_exec(b, st[i], &out, &cause))
			check(0, "%s: %s", st[i], cause);
		free(cause);
		sb_free(&out);
		free(st[i]);
	}
	free(st);
}

int main(void)
{
	char *cause = NULL, *path, *want, *got;
	eng_bench *b;
	autosave_writer *w;
	autosave_copy *c;
	unsigned long long mask = 0;
	size_t nlog, nreadings;

	if (!check(mkdtemp(dir) != NULL, "a scratch directory"))
		return check_done();
	path = xasprintf("%s/autosave-free.bts", dir);
	b = bench_new(lab_find("free"), 7, &cause);
	if (!check(b != NULL, "a free bench"))
		return check_done();
	run(b, "release 10; wait 1; record first");
	run(b, "set M 0.2; hang 1; record second");
	want = formatted(b->sess);
	nlog = b->sess->nlog;
	nreadings = b->sess->nreadings;

	w = autosave_writer_start(path, &cause);
	if (!check(w != NULL, "the writer starts"))
		return check_done();
	/* The thread names itself as it starts: wait for it. */
	check(thread_mask_wait("bt-autosave", &mask), "its thread is there, named bt-autosave");
	check(blocked(mask, SIGHUP) && blocked(mask, SIGTERM) && blocked(mask, SIGINT) &&
		      blocked(mask, SIGWINCH) && blocked(mask, SIGTSTP) && blocked(mask, SIGCONT),
	      "it blocks the signals from outside, so they reach the screen (SigBlk %llx)", mask);
	check(!blocked(mask, SIGSEGV) && !blocked(mask, SIGBUS) && !blocked(mask, SIGFPE) &&
		      !blocked(mask, SIGILL) && !blocked(mask, SIGABRT),
	      "and none of the faults, so that a crash in it gives the terminal back");

	/* The copy, then the session goes on: enough new log entries and
	 * readings that both arrays are grown and moved. */
	c = autosave_copy_of(b->sess);
	for (int i = 0; i < 40; i++)
		run(b, "set M 0.4; record more");
	autosave_writer_put(w, c);
	check(autosave_writer_wait(w, &cause) == 0, "the copy is written: %s", cause ? cause : "ok");
	got = slurp(path);
	check(got && strcmp(got, want) == 0,
	      "the file holds the session as it was copied (%zu log entries, %zu readings), "
	      "not as it is now (%zu, %zu)",
	      nlog, nreadings, b->sess->nlog, b->sess->nreadings);
	free(got);
	{
		eng_session *back = session_load(path, &cause);

		check(back && back->nreadings == nreadings && back->nlog == nlog,
		      "and it loads back whole: %s", back ? "ok" : cause);
		session_free(back);
	}
	free(want);

	/* Two copies put back to back: the file ends up with the newer. */
	autosave_writer_put(w, autosave_copy_of(b->sess));
	run(b, "record newest");
	want = formatted(b->sess);
	autosave_writer_put(w, autosave_copy_of(b->sess));
	check(autosave_writer_wait(w, &cause) == 0, "two copies written or one dropped for the other");
	got = slurp(path);
	check(got && strcmp(got, want) == 0, "the file holds the newer copy");
	free(got);
	check(!autosave_writer_failed(w, &cause), "no write has failed so far");

	/* Put just before stopping: still written, nothing lost. */
	run(b, "record last");
	free(want);
	want = formatted(b->sess);
	autosave_writer_put(w, autosave_copy_of(b->sess));
	autosave_writer_stop(w);
	got = slurp(path);
	check(got && strcmp(got, want) == 0, "a copy put just before the writer stops is written");
	free(got);
	free(want);

	/* A write that fails: told by the wait, and once by _failed. */
	{
		char *nowhere = xasprintf("%s/no/such/dir/autosave.bts", dir);

		w = autosave_writer_start(nowhere, &cause);
		int rc;

		autosave_writer_put(w, autosave_copy_of(b->sess));
		rc = autosave_writer_wait(w, &cause);
		check(rc == -1 && cause && strstr(cause, "cannot save"),
		      "a failed write is told by the wait: %s", cause ? cause : "-");
		free(cause);
		cause = NULL;
		rc = autosave_writer_failed(w, &cause);
		check(rc == 1 && cause && strstr(cause, "no/such/dir"),
		      "and by autosave_writer_failed: %s", cause ? cause : "-");
		free(cause);
		cause = NULL;
		check(autosave_writer_failed(w, &cause) == 0, "once");
		autosave_writer_stop(w);
		free(nowhere);
	}

	bench_free(b);
	unlink(path);
	rmdir(dir);
	free(path);
	return check_done();
}
