/*
 * saves/autosave_writer.c - autosaves formatted and written on a thread of
 * their own. See autosave_writer.h.
 *
 * DESIGN
 * One mutex guards the copy waiting its turn, the flags and the results;
 * the copy being written belongs to the writer thread alone, and the
 * formatting and the file are done with the mutex released, so that
 * autosave_writer_put and autosave_writer_failed never wait for a write.
 * There is at most one copy waiting: a newer one replaces it.
 */
#include "autosave_writer.h"

#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../engine/thread.h"
#include "../engine/util.h"
#include "session_file.h"

struct autosave_copy {
	eng_session sess; /* its log and readings arrays are the copy's own */
	char *text;       /* the log's commands, one after the other */
};

struct autosave_writer {
	pthread_t tid;
	pthread_mutex_t mu;
	pthread_cond_t work; /* the writer: a copy to write, or stop */
	pthread_cond_t idle; /* autosave_writer_wait: a write is done */
	char *path;

	/* under mu */
	autosave_copy *next; /* waiting its turn */
	int busy;            /* a copy is being written */
	int stop;
	int last_rc;         /* of the last write done */
	char *last_cause;
	char *failed;        /* a failure autosave_writer_failed has not told */
};

autosave_copy *autosave_copy_of(const eng_session *s)
{
	autosave_copy *c = xcalloc(1, sizeof *c);
	size_t bytes = 0, at = 0;

	/* Everything but the two growing arrays is the session's as it is. */
	c->sess = *s;
	for (size_t i = 0; i < s->nlog; i++)
		bytes += strlen(s->log[i].cmd) + 1;
	c->text = xmalloc(bytes);
	c->sess.log = xmalloc((s->nlog ? s->nlog : 1) * sizeof *c->sess.log);
	c->sess.caplog = s->nlog;
	for (size_t i = 0; i < s->nlog; i++) {
		size_t n = strlen(s->log[i].cmd) + 1;

		memcpy(c->text + at, s->log[i].cmd, n);
		c->sess.log[i] = (eng_logent){ s->log[i].tick, c->text + at };
		at += n;
	}
	c->sess.readings = xmalloc((s->nreadings ? s->nreadings : 1) * sizeof *c->sess.readings);
	if (s->nreadings)
		memcpy(c->sess.readings, s->readings, s->nreadings * sizeof *s->readings);
	c->sess.capreadings = s->nreadings;
	return c;
}

void autosave_copy_free(autosave_copy *c)
{
	if (!c)
		return;
	free(c->sess.log);
	free(c->sess.readings);
	free(c->text);
	free(c);
}

#ifdef BENCHTOP_TEST_HOOKS
/*
 * Test builds only (BUILD/benchtop-test; see engine/thread.c): with
 * BENCHTOP_TEST_SAVE_GATE=FIFO, the first write waits, with FIFO.held on
 * disk to say so, until something opens FIFO to write, so that
 * tests/tui/slowsave.sh can look at the screen while an autosave is under
 * way, for as long as it likes.
 */
static void test_gate(void)
{
	static int passed;
	const char *fifo = getenv("BENCHTOP_TEST_SAVE_GATE");
	char *held, buf[64];
	int fd;

	if (!fifo || !*fifo || passed)
		return;
	passed = 1;
	held = xasprintf("%s.held", fifo);
	fd = open(held, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
	if (fd >= 0)
		close(fd);
	fd = open(fifo, O_RDONLY | O_CLOEXEC);
	if (fd >= 0) {
		while (read(fd, buf, sizeof buf) > 0)
			;
		close(fd);
	}
	unlink(held);
	free(held);
}
#endif

static void *writer_main(void *arg)
{
	autosave_writer *w = arg;
	void *altstack = eng_thread_altstack();

	eng_thread_name("bt-autosave");
	pthread_mutex_lock(&w->mu);
	for (;;) {
		autosave_copy *c;
		char *cause = NULL;
		int rc;

		while (!w->next && !w->stop)
			pthread_cond_wait(&w->work, &w->mu);
		if (!w->next)
			break; /* stopped, and nothing is left to write */
		c = w->next;
		w->next = NULL;
		w->busy = 1;
		pthread_mutex_unlock(&w->mu);
#ifdef BENCHTOP_TEST_HOOKS
		test_gate();
#endif
		/* Streamed to the file: a lab's whole text is never held. */
		rc = session_save(&c->sess, w->path, &cause);
		autosave_copy_free(c);
		pthread_mutex_lock(&w->mu);
		w->busy = 0;
		w->last_rc = rc;
		free(w->last_cause);
		w->last_cause = cause;
		if (rc) {
			free(w->failed);
			w->failed = xstrdup(cause ? cause : "the autosave could not be written");
		}
		pthread_cond_broadcast(&w->idle);
	}
	pthread_mutex_unlock(&w->mu);
	eng_thread_altstack_end(altstack);
	return NULL;
}

autosave_writer *autosave_writer_start(const char *path, char **cause)
{
	autosave_writer *w = xcalloc(1, sizeof *w);
	sigset_t outside, old;
	int rc;

	w->path = xstrdup(path);
	pthread_mutex_init(&w->mu, NULL);
	pthread_cond_init(&w->work, NULL);
	pthread_cond_init(&w->idle, NULL);
	eng_thread_signals(&outside);
	pthread_sigmask(SIG_BLOCK, &outside, &old);
	rc = pthread_create(&w->tid, NULL, writer_main, w);
	pthread_sigmask(SIG_SETMASK, &old, NULL);
	if (rc) {
		*cause = xasprintf("cannot start the autosave thread: %s", strerror(rc));
		pthread_cond_destroy(&w->work);
		pthread_cond_destroy(&w->idle);
		pthread_mutex_destroy(&w->mu);
		free(w->path);
		free(w);
		return NULL;
	}
	return w;
}

void autosave_writer_put(autosave_writer *w, autosave_copy *c)
{
	autosave_copy *dropped;

	pthread_mutex_lock(&w->mu);
	dropped = w->next;
	w->next = c;
	pthread_cond_signal(&w->work);
	pthread_mutex_unlock(&w->mu);
	autosave_copy_free(dropped);
}

int autosave_writer_wait(autosave_writer *w, char **cause)
{
	int rc;

	pthread_mutex_lock(&w->mu);
	while (w->next || w->busy)
		pthread_cond_wait(&w->idle, &w->mu);
	rc = w->last_rc;
	if (rc)
		*cause = xstrdup(w->last_cause ? w->last_cause : "the autosave could not be written");
	pthread_mutex_unlock(&w->mu);
	return rc;
}

int autosave_writer_failed(autosave_writer *w, char **cause)
{
	int failed;

	pthread_mutex_lock(&w->mu);
	failed = w->failed != NULL;
	if (failed) {
		*cause = w->failed;
		w->failed = NULL;
	}
	pthread_mutex_unlock(&w->mu);
	return failed;
}

void autosave_writer_stop(autosave_writer *w)
{
	if (!w)
		return;
	pthread_mutex_lock(&w->mu);
	w->stop = 1;
	pthread_cond_signal(&w->work);
	pthread_mutex_unlock(&w->mu);
	pthread_join(w->tid, NULL);
	free(w->last_cause);
	free(w->failed);
	free(w->path);
	pthread_cond_destroy(&w->work);
	pthread_cond_destroy(&w->idle);
	pthread_mutex_destroy(&w->mu);
	free(w);
}
