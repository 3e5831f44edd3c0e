/*
 * tests/unit/test_thread.c - the real-time engine thread on a real free
 * bench: its clock against the wall, pause, statements held by wait, the
 * clock commands, calls into the thread and handing the bench back.
 *
 * Wall-clock bounds are loose on purpose: this runs on shared machines and
 * under ThreadSanitizer, which slows everything several times.
 */
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../engine/thread.h"
#include "../labs/free.h"
#include "check.h"
#include "thread_mask.h"

static void sleep_s(double s)
{
	struct timespec ts = { (time_t)s, (long)((s - (double)(time_t)s) * 1e9) };

	while (nanosleep(&ts, &ts) != 0)
		;
}

static double now_s(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

/* Waits up to limit seconds for the snapshot to satisfy ok. */
static int wait_for(eng_thread *t, eng_snapshot *s, int (*ok)(const eng_snapshot *), double limit)
{
	double end = now_s() + limit;

	do {
		eng_thread_snapshot(t, s);
		if (ok(s))
			return 1;
		sleep_s(0.01);
	} while (now_s() < end);
	return 0;
}

static int idle(const eng_snapshot *s)
{
	return s->pending == 0;
}

static int one_reading(const eng_snapshot *s)
{
	return s->nreadings >= 1 && s->pending == 0;
}

/* What a script says when it refuses stmt, or NULL if it takes it. */
static char *script_refusal(const char *stmt)
{
	char *cause = NULL;
	eng_bench *b = bench_new(&lab_free, 1, &cause);
	strbuf out;

	sb_init(&out);
	if (b && bench_exec(b, stmt, &out, &cause) == 0) {
		free(cause);
		cause = NULL;
	}
	sb_free(&out);
	bench_free(b);
	return cause;
}

/* Paused, the thread sleeps until it is asked something: no wakes and no
 * new views meanwhile (a hundred paused benches on a class server cost
 * nothing); a kick that changes nothing wakes it once and makes no view;
 * a statement makes one. The thread is paused on entry. */
static void asleep_while_paused(eng_thread *t)
{
	unsigned long w0, v0, w1, v1;
	eng_snapshot s;
	int settled = 0;
	double end = now_s() + 2.0;

	/* It has gone to sleep when it waits untimed: a count of wakes that
	 * stops moving would also be a thread the loaded machine holds off
	 * the CPU half-way through a wake, whose view then comes late. */
	while (!(settled = eng_thread_asleep(t)) && now_s() < end)
		sleep_s(0.01);
	eng_thread_counts(t, &w0, &v0);
	check(settled, "paused, the thread goes to sleep");
	sleep_s(0.3);
	eng_thread_counts(t, &w1, &v1);
	check(w1 == w0, "and stays asleep: %lu wakes in 0.3 s (want 0)", w1 - w0);
	check(v1 == v0, "no view is made meanwhile: %lu (want 0)", v1 - v0);

	eng_thread_pause(t, 1); /* a kick that changes nothing */
	end = now_s() + 2.0;
	do {
		sleep_s(0.01);
		eng_thread_counts(t, &w1, &v1);
	} while (w1 == w0 && now_s() < end);
	check(w1 > w0, "asked something, it wakes");
	check(v1 == v0, "and a pause that was there makes no new view (%lu)", v1 - v0);

	eng_thread_submit(t, "get M");
	check(wait_for(t, &s, idle, 2.0), "a statement runs while paused");
	eng_thread_counts(t, &w0, &v0);
	check(v0 == v1 + 1, "and makes one new view (%lu)", v0 - v1);
	free(eng_thread_output(t, &(int){ 0 }, NULL));
}

static int count_log(eng_bench *b, void *ctx)
{
	*(size_t *)ctx = b->sess->nlog;
	return 7;
}

int main(void)
{
	char *cause = NULL, *out;
	eng_bench *b = bench_new(&lab_free, 1, &cause), *back;
	eng_thread *t;
	eng_snapshot s;
	long t0, t1;
	double w0, w1;
	size_t nlog = 0;
	int err;

	if (!check(b != NULL, "a free bench to run"))
		return check_done();
	t = eng_thread_start(b, &cause);
	if (!check(t != NULL, "the thread starts"))
		return check_done();
	check(b->clock == BENCH_REALTIME, "the thread puts the bench on the real-time clock");
	{
		unsigned long long m = 0;

		check(thread_mask_wait("bt-engine", &m), "the engine thread is there, named bt-engine");
		check(blocked(m, SIGHUP) && blocked(m, SIGTERM) && blocked(m, SIGINT) &&
			      blocked(m, SIGWINCH) && blocked(m, SIGTSTP) && blocked(m, SIGCONT),
		      "it blocks the signals from outside, so they reach the screen (SigBlk %llx)", m);
		check(!blocked(m, SIGSEGV) && !blocked(m, SIGBUS) && !blocked(m, SIGFPE) &&
			      !blocked(m, SIGILL) && !blocked(m, SIGABRT),
		      "and none of the faults, so that a crash in a model gives the terminal back");
	}

	/* Real time, roughly. */
	eng_thread_snapshot(t, &s);
	t0 = s.tick;
	w0 = now_s();
	sleep_s(0.3);
	eng_thread_snapshot(t, &s);
	w1 = now_s();
	t1 = s.tick;
	check(t1 - t0 >= 100 && t1 - t0 <= 2000,
	      "%.2f s of wall moved the clock %ld ticks (want 100..2000)", w1 - w0, t1 - t0);
	check(!s.paused && s.scale == 1.0, "running at 1x to start with");

	/* Paced to a screen's frame period, it wakes no more often than that
	 * while time runs (a loaded machine only makes it wake less), and the
	 * clock still keeps real time. */
	{
		unsigned long wk0, wk1, v;
		double pw0, pw1;

		eng_thread_pace(t, 0.1);
		sleep_s(0.15); /* past the wake that was due at 10 ms pace */
		eng_thread_counts(t, &wk0, &v);
		eng_thread_snapshot(t, &s);
		t0 = s.tick;
		pw0 = now_s();
		sleep_s(0.6);
		eng_thread_counts(t, &wk1, &v);
		eng_thread_snapshot(t, &s);
		pw1 = now_s();
		check(wk1 - wk0 <= (unsigned long)((pw1 - pw0) / 0.1) + 2,
		      "paced at 0.1 s, it woke %lu times in %.2f s", wk1 - wk0, pw1 - pw0);
		check(s.tick - t0 >= 300 && s.tick - t0 <= 2000,
		      "and the clock moved %ld ticks meanwhile (want 300..2000)", s.tick - t0);
		eng_thread_pace(t, 0.01);
	}

	/* Paced to 20 frames a second it makes four frames a wake (AHEAD in
	 * engine/thread.c), each shown from its own time: it wakes five times
	 * a second, yet a look every frame finds a new view. Whatever wakes it
	 * early, the frames already made count against the wall time, so the
	 * clock never gains on the wall clock by more than the frames ahead
	 * (0.15 s): 30 early wakes that each gained them would put it 4.5 s on.
	 * A loaded machine can only make it lag. */
	{
		unsigned long wk0, wk1, v, last = 0;
		int fresh = 0;
		double pw0, pw1;

		eng_thread_pace(t, 0.05);
		sleep_s(0.25);
		eng_thread_counts(t, &wk0, &v);
		pw0 = now_s();
		for (int i = 0; i < 20; i++) {
			sleep_s(0.05);
			if (eng_thread_snapshot(t, &s) != last)
				fresh++;
			last = s.serial;
		}
		eng_thread_counts(t, &wk1, &v);
		pw1 = now_s();
		check(wk1 - wk0 <= (unsigned long)((pw1 - pw0) / 0.2) + 2,
		      "paced at 0.05 s, it woke %lu times in %.2f s (four frames a wake)", wk1 - wk0,
		      pw1 - pw0);
		check(fresh >= 10, "and %d of 20 looks a frame apart found a new view", fresh);

		eng_thread_snapshot(t, &s);
		t0 = s.tick;
		pw0 = now_s();
		for (int i = 0; i < 30; i++) {
			eng_thread_set_scale(t, 1.0); /* wakes it, and logs nothing */
			sleep_s(0.02);
		}
		eng_thread_snapshot(t, &s);
		pw1 = now_s();
		check(s.tick - t0 >= 0 &&
			      (double)(s.tick - t0) <= (pw1 - pw0 + 0.15) * LAB_TICKS_PER_S + 1,
		      "woken 30 times in %.2f s, the clock moved %ld ticks (at most %.0f)", pw1 - pw0,
		      s.tick - t0, (pw1 - pw0 + 0.15) * LAB_TICKS_PER_S + 1);
		eng_thread_pace(t, 0.01);
	}

	/* Pause holds the clock still. */
	eng_thread_pause(t, 1);
	check(eng_thread_paused(t) == 1, "eng_thread_paused says paused");
	/* the pause taken: the thread asleep, its last wake's ticks done */
	for (double end = now_s() + 5.0; !eng_thread_asleep(t) && now_s() < end;)
		sleep_s(0.01);
	eng_thread_snapshot(t, &s);
	t0 = s.tick;
	sleep_s(0.25);
	eng_thread_snapshot(t, &s);
	check(s.tick == t0, "paused: the clock stays at %ld (now %ld)", t0, s.tick);
	check(s.paused == 1, "the snapshot says paused");
	asleep_while_paused(t);

	/* Statements run while paused, but a wait holds the rest. */
	eng_thread_submit(t, "set M 0.4");
	check(wait_for(t, &s, idle, 2.0), "set runs while paused");
	check(s.params[FREE_M] == 0.4, "the snapshot has M = 0.4 (got %g)", s.params[FREE_M]);
	out = eng_thread_output(t, &err, NULL);
	check(out && strstr(out, "M = 0.4") && !err, "set's output comes back: %s", out ? out : "-");
	free(out);

	eng_thread_pause(t, 0);
	eng_thread_submit(t, "release 10; wait 0.2; record");
	check(wait_for(t, &s, one_reading, 5.0), "release; wait 0.2; record gives a reading");
	eng_thread_snapshot(t, &s);
	check(s.nreadings == 1, "one reading (got %zu)", s.nreadings);

	/* A call runs inside the thread and returns its value. */
	check(eng_thread_call(t, count_log, &nlog) == 7, "eng_thread_call returns fn's value");
	check(nlog == 3, "the log holds set, release, record (got %zu)", nlog);

	/* An error drops the rest of the line. */
	out = eng_thread_output(t, &err, NULL);
	free(out);
	eng_thread_submit(t, "set K 99999; record");
	check(wait_for(t, &s, idle, 2.0), "the bad line is done with");
	out = eng_thread_output(t, &err, NULL);
	check(out && err && strstr(out, "out of range"), "set K 99999 is an error: %s",
	      out ? out : "-");
	free(out);
	check(s.nreadings == 1 && s.params[FREE_K] == 2000,
	      "nothing after the error ran and K is unchanged");

	/* Clock commands act at once, by the rules a script has: what a
	 * script refuses the screen refuses in the same words, and it changes
	 * nothing. The keys' setter still clamps. */
	eng_thread_set_scale(t, 0.01);
	check(eng_thread_scale(t) == 0.1, "a scale of 0.01 set by the keys clamps to 0.1");
	eng_thread_submit(t, "speed 2");
	check(eng_thread_scale(t) == 2.0, "speed 2 is taken as it is");
	free(eng_thread_output(t, &err, NULL));
	{
		static const char *const bad[] = { "speed 50", "speed 0.05", "speed fast", "speed",
						   "speed 1 2", "pause now", "resume 1" };

		for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
			char *want = script_refusal(bad[i]);

			eng_thread_submit(t, bad[i]);
			out = eng_thread_output(t, &err, NULL);
			check(out && err && want && strcmp(out, want) == 0 &&
				      eng_thread_scale(t) == 2.0 && !eng_thread_paused(t),
			      "'%s' is refused as a script refuses it (%s / %s), and the clock is "
			      "as it was",
			      bad[i], out ? out : "-", want ? want : "accepted");
			free(out);
			free(want);
		}
	}
	eng_thread_snapshot(t, &s);
	nlog = s.nreadings;
	eng_thread_submit(t, "speed 50; record");
	check(wait_for(t, &s, idle, 2.0) && s.nreadings == nlog,
	      "and the rest of its line is dropped, as in a script (%zu readings, was %zu)",
	      s.nreadings, nlog);
	free(eng_thread_output(t, &err, NULL));
	eng_thread_submit(t, "pause");
	check(eng_thread_paused(t), "pause typed as a command pauses");
	eng_thread_submit(t, "wait 100; resume; record");
	check(!eng_thread_paused(t), "resume acts at once even behind a wait");
	sleep_s(0.05);
	eng_thread_snapshot(t, &s);
	check(s.pending == 1 && s.nreadings == 1, "the record stays queued behind the wait (%zu queued, %zu readings)", s.pending, s.nreadings);

	back = eng_thread_stop(t);
	check(back == b, "stop hands back the same bench");
	check(b->clock == BENCH_VIRTUAL, "and puts it back on its own clock");
	{
		const lab_reading *r = b->sess->nreadings ? b->sess->readings[0] : NULL;
		long rel = -1;

		for (size_t i = 0; i < b->sess->nlog; i++)
			if (strncmp(b->sess->log[i].cmd, "release", 7) == 0)
				rel = b->sess->log[i].tick;
		check(r && rel >= 0 && r->tick >= rel + 200,
		      "the reading is at tick %ld, at least 200 after the release at %ld",
		      r ? r->tick : -1, rel);
		check(r && r->tick - rel == 200,
		      "exactly 200: the wait ends on its tick (%ld)", r ? r->tick - rel : -1);
	}
	{
		/* The bench works on after the thread: a virtual wait. */
		strbuf o;
		long before = b->sess->tick;

		sb_init(&o);
		check(bench_exec(b, "wait 1", &o, &cause) == 0 && b->sess->tick == before + 1000,
		      "the bench handed back runs on a virtual clock");
		sb_free(&o);
	}
	bench_free(b);

	/* quit ends the line and everything after it. */
	b = bench_new(&lab_free, 2, &cause);
	t = eng_thread_start(b, &cause);
	eng_thread_submit(t, "quit; record");
	check(wait_for(t, &s, idle, 2.0) && s.quit, "quit shows in the snapshot");
	check(s.nreadings == 0, "nothing runs after quit");
	bench_free(eng_thread_stop(t));

	/* A line typed while frames are made ahead: the snapshot that first
	 * says it has run (pending 0) shows what it did, never a frame from
	 * before it with its count run down. */
	b = bench_new(&lab_free, 3, &cause);
	t = eng_thread_start(b, &cause);
	eng_thread_pace(t, 0.05);
	{
		int shown = 0;

		for (int i = 1; i <= 8; i++) {
			char line[32];
			double m = 0.1 * i;

			sleep_s(0.03 * i); /* anywhere in the frames made ahead */
			snprintf(line, sizeof line, "set M %g", m);
			eng_thread_submit(t, line);
			if (wait_for(t, &s, idle, 2.0) && fabs(s.params[FREE_M] - m) < 1e-12)
				shown++;
		}
		check(shown == 8, "%d of 8 lines typed between wakes: the first snapshot done shows them",
		      shown);
	}
	bench_free(eng_thread_stop(t));
	return check_done();
}
