/*
 * engine/thread.c - the real-time engine thread. See thread.h.
 *
 * DESIGN
 * One mutex guards everything the two threads share: the statement queue,
 * the output queue, the published snapshot, the clock controls and the
 * pending call. The bench itself is touched only by the engine thread (and
 * by the caller again after eng_thread_stop has joined it), so the model is
 * advanced and commands run with the mutex released: the screen thread never
 * waits for an integration step, only for a memcpy.
 *
 * Time: every wake turns the monotonic wall time since the last wake into
 * ticks, carrying the fraction so that 20 fps of 7.3 ms wakes still add up
 * to real time. A pause or a new scale takes effect from the wake that sees
 * it; the time before it is counted at the old rate. A stall (a suspended
 * process, a swapped-out machine) is not caught up beyond CATCHUP_S, so the
 * bench does not spend seconds integrating while the screen freezes.
 *
 * Waking: only while time runs does the thread wake on a timer. The front
 * end sets the frame period (eng_thread_pace; WAKE_NS until it does): the
 * screen gives its own, since a view nobody draws is work for nothing. A
 * wake costs a class server more than the ticks it runs (some 50 us on a
 * virtual machine, a thread that does nothing else costing 0.05 % of a
 * core at 20 Hz), so while time runs freely a wake makes AHEAD frames, one
 * frame period of ticks apart, and each is shown from its own time on
 * (run_ahead): the engine wakes 5 times a second at 20 fps, the screen
 * still finds a new view every frame, and an animating session went from
 * about 0.37 % of a core to 0.30 % (tests/bench/sessions.py, side by side).
 * The model is then up to AHEAD - 1 frames past the wall clock: a line
 * typed runs there, and its effect shows when the wall clock gets there;
 * a pause shows the newest frame at once, so the clock stops where the
 * model did. With statements queued (a `wait` runs at its own tick, inside
 * the advance) the thread makes one frame a wake, as it does until the
 * wake after anything asked of it.
 * Paused, or stopped by a diverged model, it sleeps on its condition until
 * something is asked of it (a line, a call, a pause or speed change, a stop;
 * each bumps kicks, so that none is missed between a look and the wait),
 * since with no ticks nothing on the bench can change by itself. A hundred
 * paused benches on a class server then cost nothing. And a snapshot's view
 * is computed again only when the bench did change (ticks ran, a statement
 * ran; a call only reads): a wake that only sees a pause or answers an
 * autosave's call makes no view.
 */
#include "thread.h"

#include <errno.h>
#include <math.h>
#include <stddef.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#define WAKE_NS 10000000L  /* 10 ms between wakes (a frame), unless paced */
#define AHEAD 4            /* frames made at a wake while time runs freely */
#define CATCHUP_S 0.5      /* most wall time one wake makes up for */
#define OUTPUT_KEEP 256    /* unread messages kept; older ones go */

struct outmsg {
	char *text;
	int error;
};

struct eng_thread {
	pthread_t tid;
	long wake_ns; /* a frame: the period of the views made while time runs */
	pthread_mutex_t mu;
	pthread_cond_t wake; /* the engine: a line, a call, a stop */
	pthread_cond_t done; /* a caller of eng_thread_call */
	eng_bench *b;
	enum bench_clock old_clock;

	/* shared, under mu */
	int stop;
	int paused;
	double scale;
	char **q; /* statements waiting to run, oldest first */
	size_t nq, capq;
	int cancel; /* eng_thread_cancel asked: the engine ends the hold */
	struct outmsg *out;
	size_t nout, capout;
	eng_snapshot snap; /* the newest made */
	/* The frames made ahead of the wall clock, oldest first, each to be
	 * shown from its due time on; nring 0: snap is shown. */
	eng_snapshot ring[AHEAD];
	struct timespec due[AHEAD];
	int nring;
	int (*call_fn)(eng_bench *b, void *ctx);
	void *call_ctx;
	int call_rc;
	unsigned long call_seq, call_done; /* calls asked for, answered */
	unsigned long kicks;  /* bumped by everything that wakes the thread */
	unsigned long wakes, views; /* eng_thread_counts */
	int asleep;                 /* in the untimed wait of a paused bench */

	/* the engine thread's own */
	struct timespec last;
	double ahead;   /* wall seconds the model was made past last */
	double frac;    /* ticks owed but not yet whole */
	int failed;     /* the model diverged: the clock stays stopped */
	int changed;    /* the bench changed since the last view was made */
#ifdef BENCHTOP_TEST_HOOKS
	enum { FAULT_NONE, FAULT_SEGV, FAULT_FPE, FAULT_STACK } fault; /* test_fault */
	long fault_tick;
#endif
};

void eng_thread_signals(sigset_t *set)
{
	/* Every signal but the faults: those the kernel sends to the thread
	 * that faulted, and one blocked there is not held but kills the
	 * process at once, past the handler that gives the terminal back.
	 * SIGABRT is abort()'s, raised on the thread that calls it. */
	static const int faults[] = { SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGTRAP, SIGSYS, SIGABRT };

	sigfillset(set);
	for (size_t i = 0; i < sizeof faults / sizeof *faults; i++)
		sigdelset(set, faults[i]);
}

/* Plenty for a handler that writes a few bytes and sets the terminal's
 * modes, with room for a sanitizer's own. */
#define ALTSTACK_BYTES (64 * 1024)

void *eng_thread_altstack(void)
{
	stack_t ss = { .ss_size = ALTSTACK_BYTES };

	if (!(ss.ss_sp = malloc(ALTSTACK_BYTES)))
		return NULL;
	if (sigaltstack(&ss, NULL)) {
		free(ss.ss_sp);
		return NULL;
	}
	return ss.ss_sp;
}

void eng_thread_name(const char *name)
{
#ifdef __linux__
	/* What top -H and /proc/PID/task/TID/comm show: on a class server,
	 * which of a benchtop's threads is busy; the tests count on it. */
	prctl(PR_SET_NAME, name, 0, 0, 0);
#else
	(void)name;
#endif
}

void eng_thread_altstack_end(void *stack)
{
	stack_t off = { .ss_flags = SS_DISABLE };

	if (!stack)
		return;
	sigaltstack(&off, NULL);
	free(stack);
}

static double clamp_scale(double s)
{
	if (!(s >= BENCH_SCALE_MIN)) /* also NaN */
		return BENCH_SCALE_MIN;
	return s > BENCH_SCALE_MAX ? BENCH_SCALE_MAX : s;
}

static double elapsed_s(const struct timespec *a, const struct timespec *b)
{
	return (double)(b->tv_sec - a->tv_sec) + (double)(b->tv_nsec - a->tv_nsec) * 1e-9;
}

/* Caller holds mu. */
static void push_output(eng_thread *t, const char *text, int error)
{
	size_t len = strlen(text);

	while (len && text[len - 1] == '\n')
		len--;
	if (!len)
		return;
	if (t->nout == OUTPUT_KEEP) {
		free(t->out[0].text);
		memmove(t->out, t->out + 1, (t->nout - 1) * sizeof *t->out);
		t->nout--;
	}
	if (t->nout == t->capout) {
		t->capout = t->capout ? 2 * t->capout : 8;
		t->out = xrealloc(t->out, t->capout * sizeof *t->out);
	}
	t->out[t->nout].text = xmalloc(len + 1);
	memcpy(t->out[t->nout].text, text, len);
	t->out[t->nout].text[len] = '\0';
	t->out[t->nout].error = error;
	t->nout++;
}

/* Caller holds mu. Drops what is queued: after an error the rest of a line
 * must not run, as in a script. */
static void clear_queue(eng_thread *t)
{
	for (size_t i = 0; i < t->nq; i++)
		free(t->q[i]);
	t->nq = 0;
}

/* The screen cancelled what was queued: the hold of a `wait` ends too, so
 * that the next line typed is not held by it. b->hold is the engine
 * thread's (bench_exec sets it with mu released), so the screen only asks
 * and the engine ends it here, on its own thread. Caller holds mu. */
static void take_cancel(eng_thread *t)
{
	if (!t->cancel)
		return;
	t->cancel = 0;
	if (t->b->hold > t->b->sess->tick)
		t->b->hold = t->b->sess->tick;
	t->changed = 1;
}

/* The queued statements as the status line shows them, into buf (n
 * bytes): whole statements while they fit, then "...". Caller holds mu. */
static void queued_text(eng_thread *t, char *buf, size_t n)
{
	size_t len = 0;

	buf[0] = '\0';
	for (size_t i = 0; i < t->nq; i++) {
		size_t need = strlen(t->q[i]) + (i ? 2 : 0);

		if (len + need + 4 >= n) {
			snprintf(buf + len, n - len, "%s...", i ? "; " : "");
			return;
		}
		len += (size_t)snprintf(buf + len, n - len, "%s%s", i ? "; " : "", t->q[i]);
	}
}

/* Whether statement s is one of the lab's actions that run at once (its
 * first word names it: lab_action.now). */
static int runs_now(const lab_ops *lab, const char *s)
{
	size_t n;

	while (*s == ' ' || *s == '\t')
		s++;
	n = strcspn(s, " \t;");
	for (size_t i = 0; i < lab->nactions; i++)
		if (lab->actions[i].now && strlen(lab->actions[i].name) == n &&
		    strncmp(lab->actions[i].name, s, n) == 0)
			return 1;
	return 0;
}

/* Whether the next queued statement may run now; the caller holds mu.
 * An action that runs at once (a stop) does not wait behind the action it
 * is there to end, nor behind what was typed before it and waits for that
 * action: it goes first. */
static int ready(eng_thread *t)
{
	eng_bench *b = t->b;

	take_cancel(t);
	if (!t->nq)
		return 0;
	if (b->sess->tick < b->hold)
		return 0;
	if (!b->lab->busy || !b->lab->busy(b->model))
		return 1;
	for (size_t i = 0; i < t->nq; i++)
		if (runs_now(b->lab, t->q[i])) {
			char *stop = t->q[i];

			memmove(t->q + 1, t->q, i * sizeof *t->q);
			t->q[0] = stop;
			return 1;
		}
	return 0;
}

/* Runs the statements whose turn has come. mu is held on entry and exit and
 * released around bench_exec, which may write a file (save). */
static void run_ready(eng_thread *t)
{
	strbuf out;

	sb_init(&out);
	while (ready(t)) {
		char *stmt = t->q[0], *cause = NULL;
		int rc;

		memmove(t->q, t->q + 1, (t->nq - 1) * sizeof *t->q);
		t->nq--;
		pthread_mutex_unlock(&t->mu);
		rc = bench_exec(t->b, stmt, &out, &cause);
		pthread_mutex_lock(&t->mu);
		t->changed = 1;
		push_output(t, out.s, 0);
		sb_clear(&out);
		if (rc) {
			push_output(t, cause ? cause : "failed", 1);
			clear_queue(t);
		}
		free(cause);
		free(stmt);
		if (t->b->quit)
			clear_queue(t);
	}
	sb_free(&out);
}

/* Advances n ticks, stopping at each tick where a held statement falls due
 * so that it takes effect exactly there. mu is held on entry and exit. */
static void advance(eng_thread *t, long n)
{
	eng_bench *b = t->b;
	strbuf said;

	sb_init(&said);
	run_ready(t);
	while (n > 0 && !t->failed) {
		long step = n;
		char *cause = NULL;
		int rc;

		if (t->nq && b->hold > b->sess->tick && b->hold - b->sess->tick < step)
			step = b->hold - b->sess->tick;
		else if (t->nq && b->sess->tick >= b->hold)
			step = 1; /* held by busy: look again every tick */
		pthread_mutex_unlock(&t->mu);
		rc = bench_advance(b, step, &cause);
		/* a trim that has just ended says so on the message line */
		bench_notices(b, &said);
		pthread_mutex_lock(&t->mu);
		t->changed = 1;
		push_output(t, said.s, 0);
		sb_clear(&said);
		if (rc) {
			t->failed = 1;
			push_output(t, cause ? cause : "the model diverged", 1);
			free(cause);
			clear_queue(t);
			break;
		}
		n -= step;
		run_ready(t);
	}
	sb_free(&said);
}

/* A snapshot is mostly its scopes' bands (LAB_MAX_SCOPES of some 6 kB
 * each), and most benches have one or two: a frame that copied and cleared
 * all four moved some 100 kB, the biggest cost of a frame after the
 * drawing. So only the scopes the lab has (lab_ops.nscopes) are cleared
 * and copied; the others stay zero in every snapshot the engine makes. */
static void view_clear(lab_view *v, size_t nscopes)
{
	memset(v->readouts, 0, sizeof v->readouts);
	memset(v->scopes, 0, nscopes * sizeof *v->scopes);
	memset(&v->art, 0, sizeof *v - offsetof(lab_view, art));
}

static void snap_copy(eng_snapshot *d, const eng_snapshot *s, size_t nscopes)
{
	memcpy(d, s, offsetof(eng_snapshot, view.scopes));
	memcpy(d->view.scopes, s->view.scopes, nscopes * sizeof *s->view.scopes);
	memcpy((char *)d + offsetof(eng_snapshot, view.art), (const char *)s + offsetof(eng_snapshot, view.art),
	       sizeof *s - offsetof(eng_snapshot, view.art));
}

/* When the bench changed, fills a new snapshot outside the lock and swaps
 * it in; otherwise brings the clock's fields of the one published up to
 * date, which costs no view. Either way the serial grows only when what
 * the screen would draw did. mu is held. */
static void publish(eng_thread *t, eng_snapshot *s)
{
	eng_bench *b = t->b;

	take_cancel(t);
	if (!t->changed) {
		eng_snapshot *p = &t->snap;

		if (p->paused != t->paused || p->scale != t->scale || p->pending != t->nq) {
			p->paused = t->paused;
			p->scale = t->scale;
			p->pending = t->nq;
			queued_text(t, p->queued, sizeof p->queued);
			p->serial++;
		}
		return;
	}
	t->changed = 0;
	t->views++;
	pthread_mutex_unlock(&t->mu);
	view_clear(&s->view, b->lab->nscopes);
	b->lab->view(b->model, &s->view);
	s->tick = b->sess->tick;
	memcpy(s->params, b->params, sizeof s->params);
	s->nlog = b->sess->nlog;
	s->nreadings = b->sess->nreadings;
	s->quit = b->quit;
	s->failed = t->failed;
	s->hold = b->hold > b->sess->tick ? b->hold - b->sess->tick : 0;
	s->held_busy = b->lab->busy && b->lab->busy(b->model);
	pthread_mutex_lock(&t->mu);
	s->serial = t->snap.serial + 1;
	s->paused = t->paused;
	s->scale = t->scale;
	s->pending = t->nq;
	s->held_busy = s->held_busy && t->nq && !s->hold;
	queued_text(t, s->queued, sizeof s->queued);
	snap_copy(&t->snap, s, b->lab->nscopes);
}

static void add_ns(struct timespec *ts, long ns)
{
	ts->tv_nsec += ns;
	while (ts->tv_nsec >= 1000000000L) {
		ts->tv_sec++;
		ts->tv_nsec -= 1000000000L;
	}
}

/* The snapshot to show now: of the frames made ahead, the newest whose
 * time has come (the first is due from its making). mu is held. */
static const eng_snapshot *shown(const eng_thread *t)
{
	struct timespec now;
	int j = 0;

	if (!t->nring)
		return &t->snap;
	clock_gettime(CLOCK_MONOTONIC, &now);
	while (j + 1 < t->nring && elapsed_s(&t->due[j + 1], &now) >= 0)
		j++;
	return &t->ring[j];
}

/* What the screen changed in snap at once (a line queued, a cancel, a new
 * speed) holds in the frames ahead too, so that a caller waiting for
 * pending to reach 0 never finds it there before the line ran; their
 * serials grow past snap's, in order. mu is held. */
static void ring_follow(eng_thread *t)
{
	for (int j = 0; j < t->nring; j++) {
		eng_snapshot *r = &t->ring[j];

		r->scale = t->snap.scale;
		r->pending = t->snap.pending;
		r->hold = t->snap.hold;
		r->held_busy = t->snap.held_busy;
		memcpy(r->queued, t->snap.queued, sizeof r->queued);
		r->serial = t->snap.serial + 1 + (unsigned long)j;
	}
	if (t->nring)
		t->snap.serial = t->ring[t->nring - 1].serial;
}

/*
 * Makes the frames ahead of the wall clock, once the wake has brought the
 * model up to now (the first frame), or keeps those already made. Only
 * while time runs freely: with nothing queued (a `wait` runs at its own
 * tick, which the frames must not pass), no call and nothing asked since
 * the wake began (seen: that is taken first, at once). Woken early with the
 * model already ahead (a line typed), what the wake did is shown from the
 * time of the last frame made, in its place: a command's effect appears
 * when the wall clock reaches the tick it ran at, at most AHEAD - 1 frames
 * later, and the frames before it still show the bench as it was. mu is
 * held.
 */
/* 1 when something waits on the engine that the frames ahead must not pass:
 * a statement queued, a call, a stop, or anything asked since the wake
 * began (seen). mu is held. */
static int held_up(const eng_thread *t, unsigned long seen)
{
	return t->nq || t->stop || t->call_seq != t->call_done || t->kicks != seen;
}

static void run_ahead(eng_thread *t, eng_snapshot *s, const struct timespec *now, double scale,
		      unsigned long seen)
{
	size_t nscopes = t->b->lab->nscopes;

	if (t->paused || t->failed)
		goto drop; /* shown at once: a pause stops the clock the screen shows */
	if (t->ahead > 0) {
		/* Only the last frame: the ones before it show the bench before
		 * the line ran, its statements still pending, as they were. */
		if (t->nring)
			snap_copy(&t->ring[t->nring - 1], &t->snap, nscopes);
		return;
	}
	t->nring = 0;
	if (held_up(t, seen))
		return;
	snap_copy(&t->ring[0], &t->snap, nscopes);
	t->due[0] = *now;
	t->nring = 1;
	for (int j = 1; j < AHEAD; j++) {
		double want = (double)t->wake_ns * 1e-9 * scale * LAB_TICKS_PER_S + t->frac;
		long n = (long)floor(want);

		t->frac = want - (double)n;
		advance(t, n);
		publish(t, s);
		t->ahead += (double)t->wake_ns * 1e-9;
		if (t->paused || t->failed)
			goto drop;
		snap_copy(&t->ring[j], &t->snap, nscopes);
		t->due[j] = *now;
		add_ns(&t->due[j], (long)j * t->wake_ns);
		t->nring = j + 1;
		if (held_up(t, seen))
			return;
	}
	return;
drop:
	t->nring = 0;
	t->ahead = 0;
}

/* Caller holds mu: whatever it changed, the thread looks again. */
static void kick(eng_thread *t)
{
	t->kicks++;
	pthread_cond_signal(&t->wake);
}

/* Sleeps until the next wake is due: wake_ns after now while time runs,
 * else until kicked; in both, at once for a call or a stop, and for a
 * statement that may run. mu is held. */
static void sleep_until_due(eng_thread *t, const struct timespec *now, unsigned long seen)
{
	struct timespec until = *now;

	if (t->paused || t->failed) {
		t->asleep = 1;
		while (!t->stop && t->call_seq == t->call_done && t->kicks == seen)
			pthread_cond_wait(&t->wake, &t->mu);
		t->asleep = 0;
		return;
	}
	/* a frame past the last one made */
	add_ns(&until, t->wake_ns + (long)(t->ahead * 1e9));
	/* A line typed, a pause, a new speed or pace: now, not at the next
	 * frame, so that a pause stops the clock where it was asked. */
	while (!t->stop && t->call_seq == t->call_done && t->kicks == seen &&
	       pthread_cond_timedwait(&t->wake, &t->mu, &until) != ETIMEDOUT)
		if (t->nq && ready(t))
			break;
}

#ifdef BENCHTOP_TEST_HOOKS
/*
 * Fault injection, for tests/tui/crash.sh. It is compiled only into the
 * test build (BUILD/benchtop-test, made with -DBENCHTOP_TEST_HOOKS), never
 * into the benchtop that is run or installed, so no setting of a student's
 * can reach it; in the test build it also wants BENCHTOP_TEST_FAULT set to
 * segv@SECONDS, fpe@SECONDS or stack@SECONDS. Once simulated time reaches
 * SECONDS the thread faults for real, with an invalid write, an integer
 * division by zero or a recursion without end, as a bug in a model would.
 * A signal sent to the thread would not do: the kernel holds a SIGSEGV
 * sent to a thread that blocks it, but kills the process at once for a
 * real fault there, which is the case to test.
 */
static void test_fault_setup(eng_thread *t)
{
	static const char *const kinds[] = { [FAULT_SEGV] = "segv@", [FAULT_FPE] = "fpe@",
					     [FAULT_STACK] = "stack@" };
	const char *v = getenv("BENCHTOP_TEST_FAULT");
	char *end;
	double at;

	for (int k = FAULT_SEGV; v && k <= FAULT_STACK; k++) {
		if (strncmp(v, kinds[k], strlen(kinds[k])) != 0)
			continue;
		at = strtod(v + strlen(kinds[k]), &end);
		if (*end || !(at >= 0))
			return;
		t->fault = k;
		t->fault_tick = (long)(at * LAB_TICKS_PER_S);
	}
}

/* Recurses until the thread's stack runs out (the depth never gets back
 * to -1). */
static int test_deeper(volatile int depth)
{
	volatile char frame[256];

	if (depth == -1)
		return 0;
	frame[(unsigned)depth % sizeof frame] = (char)depth;
	return test_deeper(depth + 1) + frame[0];
}

static void test_fault(eng_thread *t)
{
	/* All volatile, or the compiler knows better: 1 / x it turns into a
	 * comparison, with no division left to fault. */
	volatile uintptr_t nowhere = 0;
	volatile int one = 1, zero = 0, q;

	if (!t->fault || t->b->sess->tick < t->fault_tick)
		return;
	if (t->fault == FAULT_STACK)
		(void)test_deeper(0);
	if (t->fault == FAULT_SEGV)
		*(volatile int *)nowhere = 1;
	q = one / zero;
	(void)q;
}
#endif

static void *engine_main(void *arg)
{
	eng_thread *t = arg;
	void *altstack = eng_thread_altstack();
	eng_snapshot *s = xcalloc(1, sizeof *s); /* the scopes past nscopes stay 0 */
	int paused, was_paused;
	double scale;

	eng_thread_name("bt-engine");
	pthread_mutex_lock(&t->mu);
	paused = was_paused = t->paused;
	scale = t->scale;
	while (!t->stop) {
		struct timespec now;
		double dt;
		long n;

		unsigned long seen = t->kicks;

		t->wakes++;
		clock_gettime(CLOCK_MONOTONIC, &now);
		dt = elapsed_s(&t->last, &now);
		t->last = now;
		/* The frames made ahead at the last wake already ran this time. */
		if (t->ahead > 0) {
			double used = dt < t->ahead ? dt : t->ahead;

			t->ahead -= used;
			dt -= used;
		}
		if (dt > CATCHUP_S)
			dt = CATCHUP_S;
		/* The time since the last wake ran at the rate in force then. */
		if (!paused && !t->failed && dt > 0) {
			double want = dt * scale * LAB_TICKS_PER_S + t->frac;

			n = (long)floor(want);
			t->frac = want - (double)n;
		} else {
			n = 0;
		}
		paused = t->paused;
		scale = t->scale;
		if (paused != was_paused)
			t->frac = 0;
		was_paused = paused;
		advance(t, n);
		if (t->call_seq != t->call_done) {
			int (*fn)(eng_bench *, void *) = t->call_fn;
			void *ctx = t->call_ctx;
			int rc;

			pthread_mutex_unlock(&t->mu);
			rc = fn(t->b, ctx);
			pthread_mutex_lock(&t->mu);
			t->call_rc = rc;
			t->call_done = t->call_seq;
			pthread_cond_broadcast(&t->done);
		}
#ifdef BENCHTOP_TEST_HOOKS
		test_fault(t);
#endif
		publish(t, s);
		run_ahead(t, s, &now, scale, seen);
		if (t->stop || t->call_seq != t->call_done)
			continue;
		sleep_until_due(t, &now, seen);
	}
	pthread_mutex_unlock(&t->mu);
	free(s);
	eng_thread_altstack_end(altstack);
	return NULL;
}

eng_thread *eng_thread_start(eng_bench *b, char **cause)
{
	eng_thread *t = xcalloc(1, sizeof *t);
	pthread_condattr_t ca;
	sigset_t outside, old;
	int rc;

	t->b = b;
	t->old_clock = b->clock;
	b->clock = BENCH_REALTIME;
	t->scale = 1.0;
	t->wake_ns = WAKE_NS;
	pthread_mutex_init(&t->mu, NULL);
	pthread_condattr_init(&ca);
	pthread_condattr_setclock(&ca, CLOCK_MONOTONIC);
	pthread_cond_init(&t->wake, &ca);
	pthread_condattr_destroy(&ca);
	pthread_cond_init(&t->done, NULL);
	clock_gettime(CLOCK_MONOTONIC, &t->last);
	/* The first snapshot is there before the thread runs, so a caller
	 * never sees an empty one. */
	t->snap.scale = t->scale;
	t->snap.tick = b->sess->tick;
	memcpy(t->snap.params, b->params, sizeof t->snap.params);
	t->snap.nlog = b->sess->nlog;
	t->snap.nreadings = b->sess->nreadings;
	b->lab->view(b->model, &t->snap.view);
#ifdef BENCHTOP_TEST_HOOKS
	test_fault_setup(t);
#endif

	/* The thread inherits this mask from its first instruction on. */
	eng_thread_signals(&outside);
	pthread_sigmask(SIG_BLOCK, &outside, &old);
	rc = pthread_create(&t->tid, NULL, engine_main, t);
	pthread_sigmask(SIG_SETMASK, &old, NULL);
	if (rc) {
		*cause = xasprintf("cannot start the engine thread: %s", strerror(rc));
		b->clock = t->old_clock;
		pthread_cond_destroy(&t->wake);
		pthread_cond_destroy(&t->done);
		pthread_mutex_destroy(&t->mu);
		free(t);
		return NULL;
	}
	return t;
}

void eng_thread_pace(eng_thread *t, double seconds)
{
	long ns = (long)(seconds * 1e9);

	/* 1 ms to 1 s: finer is no use to anyone's eye, coarser makes `wait`
	 * and the clock's display lag. */
	if (!(ns >= 1000000L))
		ns = 1000000L;
	if (ns > 1000000000L)
		ns = 1000000000L;
	pthread_mutex_lock(&t->mu);
	t->wake_ns = ns;
	kick(t);
	pthread_mutex_unlock(&t->mu);
}

eng_bench *eng_thread_stop(eng_thread *t)
{
	eng_bench *b;

	if (!t)
		return NULL;
	pthread_mutex_lock(&t->mu);
	t->stop = 1;
	kick(t);
	pthread_mutex_unlock(&t->mu);
	pthread_join(t->tid, NULL);
	b = t->b;
	b->clock = t->old_clock;
	b->hold = 0;
	clear_queue(t);
	free(t->q);
	for (size_t i = 0; i < t->nout; i++)
		free(t->out[i].text);
	free(t->out);
	pthread_cond_destroy(&t->wake);
	pthread_cond_destroy(&t->done);
	pthread_mutex_destroy(&t->mu);
	free(t);
	return b;
}

/* pause, resume and speed belong to the clock, not the bench: they are not
 * logged (the log's ticks already say when everything happened) and they
 * act at once, even while a wait holds the statements before them. Their
 * rules are the command table's (bench_clock_exec), the same a script is
 * held to. Returns 1 when stmt was one of them, with *refused set when it
 * was refused. Caller holds mu. */
static int clock_command(eng_thread *t, const char *stmt, int *refused)
{
	bench_clockctl c = { t->paused, t->scale };
	char *cause = NULL;
	strbuf said;

	if (!bench_clock_command(stmt))
		return 0;
	sb_init(&said);
	if (bench_clock_exec(&c, stmt, &said, &cause) == 0) {
		t->paused = c.paused;
		t->scale = clamp_scale(c.scale);
		push_output(t, said.s, 0);
	} else {
		push_output(t, cause, 1);
		*refused = 1;
	}
	sb_free(&said);
	free(cause);
	return 1;
}

void eng_thread_submit(eng_thread *t, const char *line)
{
	char **st;
	size_t n = cmd_split(line, &st);
	int refused = 0;

	pthread_mutex_lock(&t->mu);
	for (size_t i = 0; i < n; i++) {
		/* A refused clock command drops the rest of the line, as any
		 * error does in a script. */
		if (refused || clock_command(t, st[i], &refused)) {
			free(st[i]);
			continue;
		}
		if (t->nq == t->capq) {
			t->capq = t->capq ? 2 * t->capq : 8;
			t->q = xrealloc(t->q, t->capq * sizeof *t->q);
		}
		t->q[t->nq++] = st[i];
	}
	/* Counted at once, so a caller that waits for pending to reach 0 does
	 * not see an old snapshot and think the line already ran. */
	t->snap.pending = t->nq;
	queued_text(t, t->snap.queued, sizeof t->snap.queued);
	t->snap.serial++;
	ring_follow(t);
	kick(t);
	pthread_mutex_unlock(&t->mu);
	free(st);
}

size_t eng_thread_cancel(eng_thread *t, long *hold)
{
	size_t n;

	pthread_mutex_lock(&t->mu);
	n = t->nq;
	if (hold)
		*hold = t->snap.hold;
	clear_queue(t);
	t->cancel = 1;
	/* Shown at once; the engine's next snapshot agrees. */
	t->snap.pending = 0;
	t->snap.hold = 0;
	t->snap.held_busy = 0;
	t->snap.queued[0] = '\0';
	t->snap.serial++;
	ring_follow(t);
	kick(t);
	pthread_mutex_unlock(&t->mu);
	return n;
}

unsigned long eng_thread_snapshot(eng_thread *t, eng_snapshot *snap)
{
	unsigned long serial;

	pthread_mutex_lock(&t->mu);
	snap_copy(snap, shown(t), t->b->lab->nscopes);
	serial = snap->serial;
	pthread_mutex_unlock(&t->mu);
	return serial;
}

unsigned long eng_thread_serial(eng_thread *t)
{
	unsigned long serial;

	pthread_mutex_lock(&t->mu);
	serial = shown(t)->serial;
	pthread_mutex_unlock(&t->mu);
	return serial;
}

void eng_thread_sizes(eng_thread *t, size_t *nlog, size_t *nreadings)
{
	pthread_mutex_lock(&t->mu);
	*nlog = t->snap.nlog;
	*nreadings = t->snap.nreadings;
	pthread_mutex_unlock(&t->mu);
}

char *eng_thread_output(eng_thread *t, int *error, int *longest)
{
	strbuf all;

	*error = 0;
	if (longest)
		*longest = 0;
	pthread_mutex_lock(&t->mu);
	if (!t->nout) {
		pthread_mutex_unlock(&t->mu);
		return NULL;
	}
	sb_init(&all);
	for (size_t i = 0; i < t->nout; i++) {
		if (i)
			sb_addc(&all, '\n');
		sb_add(&all, t->out[i].text);
		if (longest) {
			int n = 1;

			for (const char *p = t->out[i].text; (p = strchr(p, '\n')) && p[1]; p++)
				n++;
			if (n > *longest)
				*longest = n;
		}
		free(t->out[i].text);
	}
	/* An error ends what a line printed (the rest of it was dropped), so
	 * the text is an error message when its last part is one. */
	*error = t->out[t->nout - 1].error;
	t->nout = 0;
	pthread_mutex_unlock(&t->mu);
	return sb_take(&all);
}

void eng_thread_pause(eng_thread *t, int paused)
{
	pthread_mutex_lock(&t->mu);
	t->paused = paused != 0;
	t->snap.paused = t->paused;
	t->snap.serial++;
	/* The newest made is shown at once, not the frames before it: the
	 * clock the screen shows stops where the engine's did. */
	t->nring = 0;
	kick(t);
	pthread_mutex_unlock(&t->mu);
}

int eng_thread_asleep(eng_thread *t)
{
	int a;

	pthread_mutex_lock(&t->mu);
	a = t->asleep;
	pthread_mutex_unlock(&t->mu);
	return a;
}

int eng_thread_paused(eng_thread *t)
{
	int p;

	pthread_mutex_lock(&t->mu);
	p = t->paused;
	pthread_mutex_unlock(&t->mu);
	return p;
}

void eng_thread_set_scale(eng_thread *t, double scale)
{
	pthread_mutex_lock(&t->mu);
	t->scale = clamp_scale(scale);
	t->snap.scale = t->scale;
	t->snap.serial++;
	ring_follow(t);
	kick(t);
	pthread_mutex_unlock(&t->mu);
}

void eng_thread_counts(eng_thread *t, unsigned long *wakes, unsigned long *views)
{
	pthread_mutex_lock(&t->mu);
	*wakes = t->wakes;
	*views = t->views;
	pthread_mutex_unlock(&t->mu);
}

double eng_thread_scale(eng_thread *t)
{
	double s;

	pthread_mutex_lock(&t->mu);
	s = t->scale;
	pthread_mutex_unlock(&t->mu);
	return s;
}

int eng_thread_call(eng_thread *t, int (*fn)(eng_bench *b, void *ctx), void *ctx)
{
	unsigned long mine;
	int rc;

	pthread_mutex_lock(&t->mu);
	/* One call at a time: wait for any other caller's to be answered. */
	while (t->call_seq != t->call_done)
		pthread_cond_wait(&t->done, &t->mu);
	t->call_fn = fn;
	t->call_ctx = ctx;
	mine = ++t->call_seq;
	kick(t);
	while (t->call_done != mine)
		pthread_cond_wait(&t->done, &t->mu);
	rc = t->call_rc;
	pthread_mutex_unlock(&t->mu);
	return rc;
}
