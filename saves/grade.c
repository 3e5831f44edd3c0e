/*
 * saves/grade.c - grading a class's drop box. See grade.h.
 */
#include "grade.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <pwd.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../engine/bench.h"
#include "../engine/text.h"
#include "../labs/lab.h"
#include "session_file.h"

#define END_KEY "end-of-session"

static double now_s(void)
{
	struct timespec t;

	clock_gettime(CLOCK_MONOTONIC, &t);
	return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* ------------------------------------------------------------ reading */

/* The whole of the regular file at path, never following a link (a
 * student may leave one in the drop box) nor waiting on a FIFO. */
static char *read_sub(const char *path, size_t *len, struct stat *st, char **why)
{
	int fd = open(path, O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
	strbuf b;
	char chunk[65536];
	ssize_t n;

	if (fd < 0) {
		*why = xasprintf(errno == ELOOP ? "a symbolic link, not a session file"
						: "cannot be read: %s",
				 strerror(errno));
		return NULL;
	}
	if (fstat(fd, st) != 0 || !S_ISREG(st->st_mode)) {
		*why = xstrdup("not a regular file");
		close(fd);
		return NULL;
	}
	if (st->st_size > GRADE_MAX_FILE) {
		*why = xasprintf("%lld bytes, more than a session file holds",
				 (long long)st->st_size);
		close(fd);
		return NULL;
	}
	sb_init(&b);
	while ((n = read(fd, chunk, sizeof chunk)) != 0) {
		if (n < 0 && errno == EINTR)
			continue;
		if (n < 0 || b.len + (size_t)n > (size_t)GRADE_MAX_FILE) {
			*why = xasprintf("cannot be read: %s", n < 0 ? strerror(errno) : "it grew");
			sb_free(&b);
			close(fd);
			return NULL;
		}
		sb_addn(&b, chunk, (size_t)n);
	}
	close(fd);
	*len = b.len;
	if (!b.s)
		sb_add(&b, "");
	return sb_take(&b);
}

/* Where the last end-of-session line starts in text, or NULL. */
static char *end_line(char *text, size_t len)
{
	char *last = NULL;

	for (size_t i = 0; i + sizeof END_KEY - 1 <= len; i++)
		if ((i == 0 || text[i - 1] == '\n') &&
		    strncmp(text + i, END_KEY, sizeof END_KEY - 1) == 0)
			last = text + i;
	return last;
}

/* The session in text; a file whose checksum no longer matches (edited by
 * hand and not fixed up) is read without it, and *altered says why. */
static eng_session *parse_sub(char *text, size_t len, const char *name, char **altered,
			      char **why)
{
	eng_session *s = session_parse(text, len, name, why);
	char *end;

	if (s) {
		/* benchtop always writes the checksum; a line without it was
		 * left so by hand (benchtop-session(5)) */
		end = end_line(text, len);
		if (end && strncmp(end + sizeof END_KEY - 1, " crc32 ", 7) != 0)
			*altered = xstrdup("its end-of-session line has no checksum: the file "
					   "was edited by hand");
		return s;
	}
	end = end_line(text, len);
	if (end) {
		char *cut = xstrdup(text), *retry_why = NULL;

		/* the same file with its end line alone, as one opens a file
		 * edited by hand */
		strcpy(cut + (end - text), END_KEY "\n");
		s = session_parse(cut, strlen(cut), name, &retry_why);
		free(cut);
		free(retry_why);
		if (s) {
			*altered = *why;
			*why = NULL;
			return s;
		}
	}
	return NULL;
}

/* ------------------------------------------------------------ checking */

static void reason(strbuf *why, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void reason(strbuf *why, const char *fmt, ...)
{
	va_list ap;

	if (why->len)
		sb_add(why, "; ");
	va_start(ap, fmt);
	sb_vprintf(why, fmt, ap);
	va_end(ap);
}

static int same_value(double a, double b)
{
	if (isnan(a) || isnan(b))
		return isnan(a) && isnan(b);
	return a == b || fabs(a - b) <= GRADE_REL_EQ * fmax(fabs(a), fabs(b));
}

static int same_text(const char *a, const char *b)
{
	return (!a && !b) || (a && b && strcmp(a, b) == 0);
}

/* The first difference between reading a (the file's) and b (the
 * replay's), into why; 0 when there is none. */
static int diff_reading(size_t i, const lab_reading *a, const lab_reading *b, strbuf *why)
{
	char *at = xasprintf("reading %zu (\"%.60s\")", i + 1, a->label);
	int d = 1;

	if (strcmp(a->label, b->label))
		reason(why, "%s: the log gives it the label \"%.60s\"", at, b->label);
	else if (a->tick != b->tick)
		reason(why, "%s: taken at t=%.3f s in the file, at %.3f s by the log", at,
		       (double)a->tick / LAB_TICKS_PER_S, (double)b->tick / LAB_TICKS_PER_S);
	else if (a->nfields != b->nfields)
		reason(why, "%s: %zu fields in the file, %zu by the log", at, a->nfields,
		       b->nfields);
	else if (a->ntraces != b->ntraces)
		reason(why, "%s: %zu traces in the file, %zu by the log", at, a->ntraces,
		       b->ntraces);
	else
		d = 0;
	for (size_t k = 0; !d && k < a->nfields; k++) {
		const lab_field *fa = &a->fields[k], *fb = &b->fields[k];

		if (strcmp(fa->name, fb->name) || !same_text(fa->text, fb->text) ||
		    (!fa->text && !same_value(fa->value, fb->value))) {
			strbuf va, vb;

			sb_init(&va);
			sb_init(&vb);
			if (fa->text)
				sb_add(&va, fa->text);
			else
				sb_add_double(&va, fa->value);
			if (fb->text)
				sb_add(&vb, fb->text);
			else
				sb_add_double(&vb, fb->value);
			if (strcmp(fa->name, fb->name))
				reason(why, "%s: field %zu is %.40s in the file, %.40s by the log", at,
				       k + 1, fa->name, fb->name);
			else
				reason(why, "%s: %.40s is %.40s in the file, %.40s by the log", at,
				       fa->name, va.s, vb.s);
			sb_free(&va);
			sb_free(&vb);
			d = 1;
		}
	}
	for (size_t k = 0; !d && k < a->ntraces; k++) {
		const lab_trace *ta = a->traces[k], *tb = b->traces[k];
		int cols = ta->ncols == tb->ncols && strcmp(ta->name, tb->name) == 0;

		for (size_t j = 0; cols && j < ta->ncols; j++)
			cols = strcmp(ta->cols[j], tb->cols[j]) == 0;
		if (!cols) {
			reason(why, "%s: trace %.40s is not the one the log gives", at, ta->name);
			d = 1;
		} else if (ta->nrows != tb->nrows) {
			reason(why, "%s: trace %.40s has %zu rows in the file, %zu by the log", at,
			       ta->name, ta->nrows, tb->nrows);
			d = 1;
		} else if (ta->nrows) {
			double *va = trace_values(ta), *vb = trace_values(tb);

			for (size_t e = 0; !d && e < ta->nrows * ta->ncols; e++)
				if (!same_value(va[e], vb[e])) {
					reason(why, "%s: trace %.40s row %zu column %.40s differs from "
						    "the log's (%.17g, not %.17g)",
					       at, ta->name, e / ta->ncols + 1, ta->cols[e % ta->ncols],
					       va[e], vb[e]);
					d = 1;
				}
			free(va);
			free(vb);
		}
	}
	free(at);
	return d;
}

static void diff_readings(const eng_session *file, const eng_session *replay, strbuf *why)
{
	size_t n = file->nreadings < replay->nreadings ? file->nreadings : replay->nreadings;

	for (size_t i = 0; i < n; i++)
		if (diff_reading(i, file->readings[i], replay->readings[i], why))
			return;
	if (file->nreadings != replay->nreadings)
		reason(why, "the file holds %zu readings, its log takes %zu", file->nreadings,
		       replay->nreadings);
}

/* The file's owner, when the class is not a kiosk's (where one account
 * submits for all) and it is neither the student nor the instructor: the
 * file was put there by someone else. */
static void check_owner(const class_conf *c, const struct stat *st, const char *login,
			strbuf *why)
{
	struct stat dir;
	const struct passwd *pw;

	if (c->kiosk || st->st_uid == getuid() ||
	    (stat(c->dir, &dir) == 0 && dir.st_uid == st->st_uid))
		return;
	pw = getpwuid(st->st_uid);
	if (pw && strcmp(pw->pw_name, login) == 0)
		return;
	if (pw)
		reason(why, "the file belongs to %.40s, not to %s: someone else put it there",
		       pw->pw_name, login);
	else
		reason(why, "the file belongs to uid %lu, not to %s: someone else put it there",
		       (unsigned long)st->st_uid, login);
}

static int within(double value, double ref, const lab_answer *a)
{
	return fabs(value - ref) <= a->tol * fabs(ref) + a->tol_abs;
}

static void judge(grade_sub *g, const eng_session *replay)
{
	const lab_ops *lab = g->lab;

	g->nanswers = lab->nanswers;
	for (size_t k = 0; k < lab->nanswers; k++) {
		const lab_answer *a = &lab->answers[k];
		grade_answer *r = &g->answers[k];

		r->name = a->name;
		r->given = replay->answers[k].given;
		r->value = replay->answers[k].value;
		r->has_truth = a->truth(replay->rig.factor, replay, &r->truth, &r->truth_why) == 0;
		r->has_own = a->own(replay, &r->own, &r->own_why) == 0;
		if (!r->has_truth && !r->truth_why)
			r->truth_why = xstrdup("the bench gives none");
		if (!r->has_own && !r->own_why)
			r->own_why = xstrdup("the readings give none");
		r->within = r->given && r->has_truth && within(r->value, r->truth, a);
		r->consistent = r->given && r->has_own && within(r->value, r->own, a);
		r->mark = r->within && !g->altered;
	}
}

void grade_sub_clear(grade_sub *g)
{
	free(g->file);
	free(g->login);
	free(g->why);
	for (size_t k = 0; k < g->nanswers; k++) {
		free(g->answers[k].truth_why);
		free(g->answers[k].own_why);
	}
	memset(g, 0, sizeof *g);
}

int grade_file(const class_conf *c, const char *path, const char *name, grade_sub *g,
	       char **why)
{
	struct stat st;
	size_t len;
	char *text, *edited = NULL, id[RIG_ID_LEN + 1], *prefix, *err = NULL;
	eng_session *s, *probe;
	eng_bench *b;
	strbuf alt;
	double t0 = now_s();

	memset(g, 0, sizeof *g);
	*why = NULL;
	text = read_sub(path, &len, &st, why);
	if (!text)
		return -1;
	s = parse_sub(text, len, name, &edited, why);
	free(text);
	if (!s) {
		char *was = *why;

		*why = xasprintf("not a session benchtop can read (%s)", was);
		free(was);
		return -1;
	}
	if (!s->rig.class_name) {
		*why = xasprintf("a %s session made outside any class", s->lab->id);
		goto reject;
	}
	if (strcmp(s->rig.class_name, c->name)) {
		*why = xasprintf("a session of class %.60s, not of %s", s->rig.class_name, c->name);
		goto reject;
	}
	if (class_login_valid(s->rig.login)) {
		*why = xasprintf("its login '%.40s' is not a login", s->rig.login);
		goto reject;
	}
	if (!class_has_lab(c, s->lab->id)) {
		*why = xasprintf("a %s session: the class has no %s bench", s->lab->id, s->lab->id);
		goto reject;
	}

	g->file = xstrdup(name);
	g->login = xstrdup(s->rig.login);
	g->lab = s->lab;
	g->ctime = st.st_ctim;
	g->late = c->due && st.st_ctim.tv_sec > c->due;
	sb_init(&alt);
	if (edited)
		reason(&alt, "%s", edited);
	free(edited);
	class_rig_id(c, g->login, id);
	if (strcmp(id, s->rig.id))
		reason(&alt, "its rig number is not %s's in this class", g->login);
	prefix = xasprintf("%s--%s--", g->login, g->lab->id);
	if (strncmp(name, prefix, strlen(prefix)))
		reason(&alt, "its name is not that of a submission of %s's %s session", g->login,
		       g->lab->id);
	free(prefix);
	check_owner(c, &st, g->login, &alt);

	/* The rig the class gives the login now, the instructor's pins in it:
	 * the file's own pin lines are the student's word only. */
	probe = session_new(s->lab, s->seed);
	if (class_rig(c, g->login, probe, &err)) {
		reason(&alt, "its rig cannot be made: %s", err);
		free(err);
		err = NULL;
	} else {
		int same = probe->rig.pinned == s->rig.pinned;

		for (size_t j = 0; same && j < s->lab->nvary; j++)
			same = probe->rig.factor[j] == s->rig.factor[j];
		if (!same)
			reason(&alt, "its rig's pins are not those the class gives %s now (were "
				     "the pins changed after it was made?)",
			       g->login);
	}
	session_take_rig(s, &probe->rig);
	session_free(probe);

	b = bench_from_session(s, &err);
	if (!b) {
		reason(&alt, "its log does not replay: %s", err);
		free(err);
		/* judged on what the file holds, for the instructor to see */
		g->altered = 1;
		judge(g, s);
	} else {
		diff_readings(s, b->sess, &alt);
		g->altered = alt.len > 0;
		judge(g, b->sess);
		bench_free(b);
	}
	g->why = alt.len ? sb_take(&alt) : NULL;
	sb_free(&alt);
	session_free(s);
	g->seconds = now_s() - t0;
	return 0;
reject:
	free(edited);
	session_free(s);
	return -1;
}

/* ------------------------------------------------------------ the class */

static int cmp_ts(const struct timespec *a, const struct timespec *b)
{
	if (a->tv_sec != b->tv_sec)
		return a->tv_sec < b->tv_sec ? -1 : 1;
	if (a->tv_nsec != b->tv_nsec)
		return a->tv_nsec < b->tv_nsec ? -1 : 1;
	return 0;
}

static const gradebook *sort_book; /* for the comparisons below */

static size_t bench_order(const gradebook *g, const lab_ops *lab)
{
	for (size_t i = 0; i < g->nbenches; i++)
		if (g->benches[i] == lab)
			return i;
	return g->nbenches;
}

static int cmp_sub(const void *pa, const void *pb)
{
	const grade_sub *a = pa, *b = pb;
	size_t la = bench_order(sort_book, a->lab), lb = bench_order(sort_book, b->lab);
	int d = strcmp(a->login, b->login);

	if (d)
		return d;
	if (la != lb)
		return la < lb ? -1 : 1;
	d = cmp_ts(&a->ctime, &b->ctime);
	/* the same instant: the name's stamp and random part decide */
	return d ? d : strcmp(a->file, b->file);
}

static int cmp_name(const void *pa, const void *pb)
{
	return strcmp(*(char *const *)pa, *(char *const *)pb);
}

static int cmp_reject(const void *pa, const void *pb)
{
	return strcmp(((const grade_reject *)pa)->file, ((const grade_reject *)pb)->file);
}

static void add_student(gradebook *g, size_t *cap, const char *login, int roster)
{
	for (size_t i = 0; i < g->nstudents; i++)
		if (strcmp(g->students[i].login, login) == 0)
			return;
	if (g->nstudents == *cap) {
		*cap = *cap ? 2 * *cap : 32;
		g->students = xrealloc(g->students, *cap * sizeof *g->students);
	}
	g->students[g->nstudents++] = (grade_student){ xstrdup(login), roster };
}

/* The roster's logins, in its order. */
static void read_roster(gradebook *g, size_t *cap)
{
	size_t n;
	char **r = class_roster(g->cls->dir, &n);

	for (size_t i = 0; i < n; i++)
		add_student(g, cap, r[i], 1);
	class_roster_free(r);
}

gradebook *grade_class(const class_conf *c, grade_progress_fn progress, char **cause)
{
	char *box = xasprintf("%s/%s", c->dir, CLASS_DROP), **names = NULL;
	size_t nnames = 0, capnames = 0, capsub = 0, caprej = 0, capst = 0;
	DIR *d = opendir(box);
	const struct dirent *e;
	gradebook *g;

	if (!d) {
		*cause = xasprintf("cannot read the drop box %s: %s", box, strerror(errno));
		free(box);
		return NULL;
	}
	while ((e = readdir(d))) {
		if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
			continue;
		if (nnames == capnames) {
			capnames = capnames ? 2 * capnames : 64;
			names = xrealloc(names, capnames * sizeof *names);
		}
		names[nnames++] = xstrdup(e->d_name);
	}
	closedir(d);
	qsort(names, nnames, sizeof *names, cmp_name);

	g = xcalloc(1, sizeof *g);
	g->cls = c;
	g->when = time(NULL);
	/* the class's benches in its order; none named: every bench built */
	for (size_t k = 0; !c->benches && k < lab_count; k++)
		if (lab_all[k]->ready && g->nbenches < sizeof g->benches / sizeof g->benches[0])
			g->benches[g->nbenches++] = lab_all[k];
	if (c->benches) {
		char **w;
		int n = cmd_words(c->benches, &w);

		for (int i = 0; i < n; i++) {
			const lab_ops *lab = lab_find(w[i]);

			if (lab && g->nbenches < sizeof g->benches / sizeof g->benches[0])
				g->benches[g->nbenches++] = lab;
		}
		if (n > 0)
			cmd_free_words(n, w);
	}
	for (size_t i = 0; i < nnames; i++) {
		char *path = xasprintf("%s/%s", box, names[i]), *why = NULL;
		grade_sub sub;

		if (progress)
			progress(i, nnames, names[i]);
		if (strncmp(names[i], ".part-", 6) == 0) {
			why = xstrdup("a submission still being written, or left by one that "
				      "failed");
		} else if (grade_file(c, path, names[i], &sub, &why) == 0) {
			if (g->nsubs == capsub) {
				capsub = capsub ? 2 * capsub : 64;
				g->subs = xrealloc(g->subs, capsub * sizeof *g->subs);
			}
			g->subs[g->nsubs++] = sub;
		}
		if (why) {
			if (g->nrejects == caprej) {
				caprej = caprej ? 2 * caprej : 16;
				g->rejects = xrealloc(g->rejects, caprej * sizeof *g->rejects);
			}
			g->rejects[g->nrejects++] = (grade_reject){ xstrdup(names[i]), why };
		}
		free(path);
		free(names[i]);
	}
	if (progress)
		progress(nnames, nnames, "");
	free(names);
	free(box);

	sort_book = g;
	qsort(g->subs, g->nsubs, sizeof *g->subs, cmp_sub);
	sort_book = NULL;
	if (g->nrejects)
		qsort(g->rejects, g->nrejects, sizeof *g->rejects, cmp_reject);
	/* sorted by login, bench and time: the last of each run counts */
	for (size_t i = 0; i < g->nsubs; i++)
		g->subs[i].counts = i + 1 == g->nsubs ||
				    strcmp(g->subs[i].login, g->subs[i + 1].login) ||
				    g->subs[i].lab != g->subs[i + 1].lab;
	read_roster(g, &capst);
	for (size_t i = 0; i < g->nsubs; i++)
		add_student(g, &capst, g->subs[i].login, 0);
	return g;
}

void gradebook_free(gradebook *g)
{
	if (!g)
		return;
	for (size_t i = 0; i < g->nsubs; i++)
		grade_sub_clear(&g->subs[i]);
	for (size_t i = 0; i < g->nrejects; i++) {
		free(g->rejects[i].file);
		free(g->rejects[i].why);
	}
	for (size_t i = 0; i < g->nstudents; i++)
		free(g->students[i].login);
	free(g->subs);
	free(g->rejects);
	free(g->students);
	free(g);
}

const grade_sub *grade_counted(const gradebook *g, const char *login, const lab_ops *lab)
{
	for (size_t i = 0; i < g->nsubs; i++)
		if (g->subs[i].counts && g->subs[i].lab == lab && strcmp(g->subs[i].login, login) == 0)
			return &g->subs[i];
	return NULL;
}
