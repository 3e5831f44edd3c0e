/*
 * saves/live.c - a student's benchtop telling the class's live area what
 * it is doing, and the instructor's reading of it. See live.h.
 */
#include "live.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <pwd.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../engine/text.h"
#include "class.h"

#define LIVE_MAGIC "benchtop-live 1"
#define LIVE_MODE 0640 /* the instructor reads it through the class's group */

/* ------------------------------------------------------------ writing */

typedef struct live_status {
	char bench[17];
	long readings, answers;
	int submitted;
} live_status;

static struct {
	int on;           /* live_start ran in a class */
	pid_t pid;        /* the process that started it: a fork's child writes nothing */
	char *path, *tmp; /* the status file and its temporary name */
	char host[LIVE_HOST_MAX + 1];
	char login[CLASS_LOGIN_MAX + 1]; /* kept: the class may be left before exit */
	long long started, active;
	int written;      /* a status is on disk */
	double last;      /* the caller's clock at the last write */
	size_t last_nlog; /* what live_tick last saw */
	live_status disk; /* as last written */
	live_status cur;  /* as last seen: what "left" says */
	int left;
} live;

/* Set in the engine thread when a submit succeeds; read by the screen's
 * loop, which then asks for a write. */
static atomic_int submit_seen;
static int (*inner_submit)(const eng_session *s, strbuf *out, char **cause);

static int submit_and_tell(const eng_session *s, strbuf *out, char **cause)
{
	int rc = inner_submit(s, out, cause);

	if (rc == 0)
		atomic_store(&submit_seen, 1);
	return rc;
}

static void write_status(const live_status *st, const char *state)
{
	strbuf t;
	int fd, ok;
	long long now = (long long)time(NULL);

	sb_init(&t);
	sb_printf(&t,
		  "%s\nlogin %s\nbench %s\npid %ld\nhost %s\nstarted %lld\nactive %lld\n"
		  "seen %lld\nreadings %ld\nanswers %ld\nsubmitted %d\nstate %s\n",
		  LIVE_MAGIC, live.login, st->bench[0] ? st->bench : "-",
		  (long)live.pid, live.host, live.started, live.active, now, st->readings,
		  st->answers, st->submitted, state);
	/* A temporary of this process's own, then rename: a reader never
	 * sees half a file. Failures are silent: the live view is a
	 * courtesy to the instructor and must never stop a student. */
	unlink(live.tmp);
	fd = open(live.tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, LIVE_MODE);
	if (fd >= 0) {
		ok = fchmod(fd, LIVE_MODE) == 0 && write(fd, t.s, t.len) == (ssize_t)t.len;
		ok = close(fd) == 0 && ok;
		if (!ok || rename(live.tmp, live.path) != 0)
			unlink(live.tmp);
	}
	sb_free(&t);
}

static void at_exit_leave(void)
{
	live_leave();
}

void live_start(void)
{
	unsigned char r[8];
	char hex[17];

	if (!class_joined || live.on)
		return;
	if (getrandom(r, sizeof r, GRND_NONBLOCK) != (ssize_t)sizeof r)
		return;
	for (int i = 0; i < 8; i++)
		snprintf(hex + 2 * i, 3, "%02x", r[i]);
	live.path = xasprintf("%s/%s/%s.%s%s", class_joined->cls->dir, CLASS_LIVE,
			      class_joined->login, hex, LIVE_SUFFIX);
	live.tmp = xasprintf("%s/%s/.%s.%s.tmp", class_joined->cls->dir, CLASS_LIVE,
			     class_joined->login, hex);
	if (gethostname(live.host, sizeof live.host) != 0)
		strcpy(live.host, "?");
	live.host[sizeof live.host - 1] = '\0';
	for (char *p = live.host; *p; p++)
		if (!isgraph((unsigned char)*p))
			*p = '?';
	snprintf(live.login, sizeof live.login, "%s", class_joined->login);
	live.pid = getpid();
	live.started = live.active = (long long)time(NULL);
	live.on = 1;
	inner_submit = bench_submit_hook;
	if (inner_submit)
		bench_submit_hook = submit_and_tell;
	atexit(at_exit_leave);
}

static void status_of(const eng_bench *b, live_status *st)
{
	memset(st, 0, sizeof *st);
	snprintf(st->bench, sizeof st->bench, "%s", b->lab->id);
	st->readings = (long)b->sess->nreadings;
	for (size_t i = 0; i < b->lab->nanswers && i < LAB_MAX_ANSWERS; i++)
		st->answers += b->sess->answers[i].given != 0;
	st->submitted = b->submitted;
}

void live_update(const eng_bench *b, double now)
{
	live_status st;
	int changed;

	if (!live.on || live.left || getpid() != live.pid)
		return;
	status_of(b, &st);
	changed = !live.written || memcmp(&st, &live.disk, sizeof st) != 0;
	live.cur = st;
	if (changed && live.written && now - live.last < LIVE_MIN_PERIOD)
		return; /* kept for the next call */
	if (!changed && now - live.last < LIVE_HEARTBEAT)
		return;
	if (changed)
		live.active = (long long)time(NULL);
	live.disk = st;
	live.last = now;
	live.written = 1;
	write_status(&st, "running");
}

typedef struct tick_ctx {
	double now;
} tick_ctx;

static int tick_in_thread(eng_bench *b, void *ctx)
{
	live_update(b, ((tick_ctx *)ctx)->now);
	return 0;
}

void live_tick(eng_thread *t, size_t nlog, double now)
{
	tick_ctx c = { now };

	if (!live.on)
		return;
	/* Only the clock and two numbers decide whether to ask the thread:
	 * the screen's loop calls this every pass. */
	if (live.written && now - live.last < LIVE_HEARTBEAT &&
	    (now - live.last < LIVE_MIN_PERIOD ||
	     (nlog == live.last_nlog && !atomic_load(&submit_seen))))
		return;
	live.last_nlog = nlog;
	atomic_store(&submit_seen, 0);
	eng_thread_call(t, tick_in_thread, &c);
}

double live_clock(void)
{
	struct timespec ts;

	clock_gettime(CLOCK_MONOTONIC, &ts);
	return (double)ts.tv_sec + ts.tv_nsec / 1e9;
}

void live_leave(void)
{
	if (!live.on || !live.written || live.left || getpid() != live.pid)
		return;
	live.left = 1;
	write_status(&live.cur, "left");
}

/* ------------------------------------------------------------ reading */

const char *live_state_name(enum live_state s)
{
	return s == LIVE_RUNNING ? "running" : s == LIVE_GONE ? "gone" : "not started";
}

static int parse_num(const char *v, long long max, long long *out)
{
	char *end;
	long long n;

	if (!isdigit((unsigned char)*v))
		return -1;
	errno = 0;
	n = strtoll(v, &end, 10);
	if (errno || *end || n > max)
		return -1;
	*out = n;
	return 0;
}

static int bench_id_ok(const char *s)
{
	size_t n = strlen(s);

	if (!strcmp(s, "-"))
		return 1;
	if (n == 0 || n > 16)
		return 0;
	for (; *s; s++)
		if (!islower((unsigned char)*s) && !isdigit((unsigned char)*s) && *s != '_')
			return 0;
	return 1;
}

/* One status file into r; -1 when it is not a status benchtop wrote. */
static int parse_status(char *text, live_row *r)
{
	unsigned have = 0;
	char *line, *save = NULL;
	char state[16] = "";

	memset(r, 0, sizeof *r);
	line = strtok_r(text, "\n", &save);
	if (!line || strcmp(line, LIVE_MAGIC))
		return -1;
	while ((line = strtok_r(NULL, "\n", &save)) != NULL) {
		char *v = strchr(line, ' ');
		long long n = 0;
		int k;
		static const char *const keys[] = { "login", "bench",   "pid",      "host",
						     "started", "active", "seen",   "readings",
						     "answers", "submitted", "state" };

		if (!v)
			continue;
		*v++ = '\0';
		for (k = 0; k < 11 && strcmp(line, keys[k]); k++)
			;
		if (k == 11)
			continue; /* a later version's key */
		if (k != 0 && k != 1 && k != 3 && k != 10 &&
		    parse_num(v, k == 9 ? 1 : 1LL << 40, &n))
			return -1;
		switch (k) {
		case 0:
			if (class_login_valid(v))
				return -1;
			snprintf(r->login, sizeof r->login, "%s", v);
			break;
		case 1:
			if (!bench_id_ok(v))
				return -1;
			snprintf(r->bench, sizeof r->bench, "%s", v);
			break;
		case 2: r->pid = (long)n; break;
		case 3: {
			/* The one free text: shown in its visible form, cut short. */
			strbuf b;

			sb_init(&b);
			sb_add_visible(&b, v, strnlen(v, LIVE_HOST_MAX), TEXT_ASCII);
			snprintf(r->host, sizeof r->host, "%s", b.s ? b.s : "");
			sb_free(&b);
			break;
		}
		case 4: r->started = n; break;
		case 5: r->active = n; break;
		case 6: r->seen = n; break;
		case 7: r->readings = (long)n; break;
		case 8: r->answers = (long)n; break;
		case 9: r->submitted = (int)n; break;
		case 10:
			if (strcmp(v, "running") && strcmp(v, "left"))
				return -1;
			snprintf(state, sizeof state, "%s", v);
			break;
		}
		have |= 1u << k;
	}
	if (have != (1u << 11) - 1)
		return -1;
	r->state = strcmp(state, "left") ? LIVE_RUNNING : LIVE_GONE;
	return 0;
}

/* The whole of a small regular file at dirfd/name, or NULL. */
static char *read_status(int dirfd, const char *name, struct stat *st)
{
	int fd = openat(dirfd, name, O_RDONLY | O_NONBLOCK | O_NOFOLLOW | O_CLOEXEC);
	char *buf;
	ssize_t n;

	if (fd < 0)
		return NULL;
	if (fstat(fd, st) != 0 || !S_ISREG(st->st_mode) || st->st_size > LIVE_MAX_FILE) {
		close(fd);
		return NULL;
	}
	buf = xcalloc(1, LIVE_MAX_FILE + 2);
	n = read(fd, buf, LIVE_MAX_FILE + 1);
	close(fd);
	if (n < 0 || n > LIVE_MAX_FILE || memchr(buf, '\0', (size_t)n)) {
		free(buf);
		return NULL;
	}
	return buf;
}

/* 1 while the benchtop that wrote r may still run: a heartbeat within
 * LIVE_STALE, or, on this host, its process still there (a line-mode
 * shell waiting on its student writes no heartbeat). */
static int still_running(const live_row *r, time_t now, const char *host)
{
	if (r->state != LIVE_RUNNING)
		return 0;
	if (!strcmp(r->host, host) && r->pid > 0)
		return kill((pid_t)r->pid, 0) == 0 || errno == EPERM;
	return now - r->seen <= LIVE_STALE;
}

static int by_login(const void *a, const void *b)
{
	return strcmp(((const live_row *)a)->login, ((const live_row *)b)->login);
}

static void add_row(live_table *t, size_t *cap, const live_row *r)
{
	if (t->n == *cap) {
		*cap = *cap ? 2 * *cap : 64;
		t->rows = xrealloc(t->rows, *cap * sizeof *t->rows);
	}
	t->rows[t->n++] = *r;
}

static void add_roster(const char *class_dir, live_table *t, size_t *cap)
{
	size_t have = t->n, n;
	char **logins = class_roster(class_dir, &n);

	for (size_t i = 0; i < n; i++) {
		live_row r, key = { 0 };

		snprintf(key.login, sizeof key.login, "%s", logins[i]);
		if (bsearch(&key, t->rows, have, sizeof *t->rows, by_login))
			continue;
		memset(&r, 0, sizeof r);
		snprintf(r.login, sizeof r.login, "%s", logins[i]);
		r.state = LIVE_NOT_STARTED;
		add_row(t, cap, &r);
	}
	class_roster_free(logins);
}

/* The drop box says best who has submitted: a file LOGIN--LAB--... there.
 * Only the instructor may list it; for anyone else this does nothing. */
static void mark_drop_box(const char *class_dir, live_table *t)
{
	char *box = xasprintf("%s/" CLASS_DROP, class_dir);
	DIR *d = opendir(box);
	const struct dirent *e;

	free(box);
	if (!d)
		return;
	while ((e = readdir(d)))
		for (size_t i = 0; i < t->n; i++) {
			size_t n = strlen(t->rows[i].login);

			if (strncmp(e->d_name, t->rows[i].login, n) == 0 &&
			    strncmp(e->d_name + n, "--", 2) == 0)
				t->rows[i].submitted = 1;
		}
	closedir(d);
}

int live_read(const char *class_dir, time_t now, live_table *t, char **cause)
{
	char *dir = xasprintf("%s/%s", class_dir, CLASS_LIVE), host[LIVE_HOST_MAX + 1] = "";
	int dirfd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
	DIR *d = dirfd >= 0 ? fdopendir(dirfd) : NULL;
	const struct dirent *e;
	size_t cap = 0, n = 0;

	memset(t, 0, sizeof *t);
	if (!d) {
		*cause = xasprintf("cannot read the live area %s: %s", dir, strerror(errno));
		if (dirfd >= 0)
			close(dirfd);
		free(dir);
		return -1;
	}
	free(dir);
	if (gethostname(host, sizeof host) != 0)
		host[0] = '\0';
	host[sizeof host - 1] = '\0';
	while ((e = readdir(d)) != NULL && t->files < LIVE_MAX_FILES) {
		size_t len = strlen(e->d_name), suf = strlen(LIVE_SUFFIX);
		struct stat st;
		char *text;
		live_row r;

		if (e->d_name[0] == '.' || len <= suf || strcmp(e->d_name + len - suf, LIVE_SUFFIX))
			continue;
		t->files++;
		text = read_status(dirfd, e->d_name, &st);
		if (!text || parse_status(text, &r)) {
			t->skipped++;
			free(text);
			continue;
		}
		free(text);
		{
			/* A file written by another account than the login it
			 * names is shown as such, not taken at its word. */
			const struct passwd *pw = getpwuid(st.st_uid);

			if (!pw || strcmp(pw->pw_name, r.login))
				snprintf(r.owner, sizeof r.owner, "%s",
					 pw && !class_login_valid(pw->pw_name) ? pw->pw_name : "?");
		}
		r.state = still_running(&r, now, host) ? LIVE_RUNNING : LIVE_GONE;
		r.sessions = r.state == LIVE_RUNNING;
		add_row(t, &cap, &r);
	}
	closedir(d);
	/* One row per login: its running benchtop last active, else its last. */
	qsort(t->rows, t->n, sizeof *t->rows, by_login);
	for (size_t i = 0; i < t->n;) {
		size_t j = i, best = i;
		int running = 0, submitted = 0;

		for (; j < t->n && !strcmp(t->rows[j].login, t->rows[i].login); j++) {
			const live_row *a = &t->rows[j], *b = &t->rows[best];

			running += a->sessions;
			submitted |= a->submitted;
			if ((a->state == LIVE_RUNNING) > (b->state == LIVE_RUNNING) ||
			    ((a->state == LIVE_RUNNING) == (b->state == LIVE_RUNNING) &&
			     a->seen > b->seen))
				best = j;
		}
		t->rows[n] = t->rows[best];
		t->rows[n].sessions = running;
		/* submitted from any of its benchtops, `benchtop submit FILE`
		 * among them */
		t->rows[n].submitted = submitted;
		n++;
		i = j;
	}
	t->n = n;
	add_roster(class_dir, t, &cap);
	mark_drop_box(class_dir, t);
	qsort(t->rows, t->n, sizeof *t->rows, by_login);
	return 0;
}

void live_table_free(live_table *t)
{
	free(t->rows);
	memset(t, 0, sizeof *t);
}
