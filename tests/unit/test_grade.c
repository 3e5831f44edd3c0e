/*
 * tests/unit/test_grade.c - grading a class (saves/grade.h): honest
 * sessions grade, sessions edited by hand (a value, a trace row, a command,
 * a reading, the rig) are altered whether their checksum was fixed up,
 * removed or left stale, the free bench's K answer gets its mark inside
 * the declared 3 % of the rig's truth and not outside, the consistency
 * with the student's own readings, the latest submission counts, late,
 * files rejected without stopping the rest, CSV rows, JSON, feedback.
 *
 * Two students, ann and bob, are made here directly on their rigs
 * (class_rig, as their benchtop would), with their spring pinned by the
 * instructor so that the truth is known without the code: K = 2000 N/m
 * nominal times the pin.
 */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "../engine/bench.h"
#include "../labs/free.h"
#include "../labs/lab.h"
#include "../saves/class.h"
#include "../saves/grade.h"
#include "../saves/session_file.h"
#include "check.h"
#include "read_file.h"

#define G 9.81        /* the free bench's g (labs/free.md) */
#define K_NOMINAL 2000.0
#define PIN_ANN 1.05
#define PIN_BOB 0.95
#define TOL 0.06      /* the free bench's K tolerance, as it declares it */

static char root[] = "/tmp/benchtop-grade.XXXXXX";
static const lab_ops *free_lab;
static int serial;

static void put(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	if (!f || fputs(text, f) < 0 || fclose(f) != 0) {
		fprintf(stderr, "cannot write %s\n", path);
		exit(1);
	}
}

static class_conf *make_class(const char *name)
{
	char *dir = xasprintf("%s/%s", root, name), *cause = NULL;
	class_init_opts o = { .dir = dir, .name = name, .benches = "free" };
	class_conf *c;
	strbuf out;

	sb_init(&out);
	if (class_init(&o, &out, &cause)) {
		fprintf(stderr, "class init: %s\n", cause);
		exit(1);
	}
	sb_free(&out);
	c = class_open(dir, &cause);
	if (!c) {
		fprintf(stderr, "class open: %s\n", cause);
		exit(1);
	}
	free(dir);
	return c;
}

/* A session's text as login's benchtop in class c writes it, after script. */
static char *session_on(const class_conf *c, const char *login, const char *script)
{
	eng_session *probe = session_new(free_lab, 1);
	eng_bench *b;
	char *cause = NULL;
	strbuf out, text;

	if (c && class_rig(c, login, probe, &cause)) {
		fprintf(stderr, "rig: %s\n", cause);
		exit(1);
	}
	b = bench_new_rig(free_lab, 1, c ? &probe->rig : NULL, &cause);
	sb_init(&out);
	if (!b || bench_run_text(b, "test", script, strlen(script), 1, &out, &cause)) {
		fprintf(stderr, "run: %s\n", cause);
		exit(1);
	}
	sb_init(&text);
	session_format(b->sess, &text);
	sb_free(&out);
	bench_free(b);
	session_free(probe);
	return sb_take(&text);
}

/* The checksum line made right again, as a student fixing up an edit would. */
static char *fix_crc(const char *text)
{
	const char *end = strstr(text, "end-of-session crc32 ");
	size_t n = (size_t)(end - text);

	return xasprintf("%.*send-of-session crc32 %08lx\n", (int)n, text,
			 (unsigned long)crc32_z(0, (const Bytef *)text, n));
}

/* text with its checksum line cut to "end-of-session" alone. */
static char *drop_crc(const char *text)
{
	const char *end = strstr(text, "end-of-session crc32 ");

	return xasprintf("%.*send-of-session\n", (int)(end - text), text);
}

/* text with the first line that begins with from replaced by to (NULL:
 * the line removed). */
static char *edit_line(const char *text, const char *from, const char *to)
{
	const char *at = strstr(text, from), *eol;

	if (!at) {
		fprintf(stderr, "no '%s' to edit\n", from);
		exit(1);
	}
	eol = strchr(at, '\n') + 1;
	return xasprintf("%.*s%s%s%s", (int)(at - text), text, to ? to : "", to ? "\n" : "",
			 eol);
}

/* Writes text as a submission of login in dir (a drop box or a scratch
 * directory): its path. */
static char *submit_to(const char *dir, const char *login, const char *text)
{
	char *path = xasprintf("%s/%s--free--20261217T0900%02dZ--%016x.bts", dir, login,
			       serial % 60, 0xabc000 + serial);

	serial++;
	put(path, text);
	return path;
}

/* grade_file on text as login's: *g filled, or the test stops. */
static int grade_text_as(const class_conf *c, const char *login, const char *text, grade_sub *g,
			 char **why)
{
	char *dir = xasprintf("%s/scratch", root), *path;
	int rc;

	mkdir(dir, 0700);
	path = submit_to(dir, login, text);
	rc = grade_file(c, path, strrchr(path, '/') + 1, g, why);
	unlink(path);
	free(path);
	free(dir);
	return rc;
}

/* The spring rate the two loads of text's readings give, worked out here
 * from the file: g times the load's change over the scale's. */
static double own_K(const char *text)
{
	char *cause = NULL;
	eng_session *s = session_parse(text, strlen(text), "own", &cause);
	double e1 = NAN, e3 = NAN, k;

	for (size_t i = 0; s && i < s->nreadings; i++) {
		double load = reading_get(s->readings[i], "load_kg", 0);

		if (load == 1)
			e1 = reading_get(s->readings[i], "ext_mm", NAN);
		if (load == 3)
			e3 = reading_get(s->readings[i], "ext_mm", NAN);
	}
	k = G * (3 - 1) / ((e3 - e1) / 1000);
	session_free(s);
	return k;
}

#define SPRING "hang 1; record; hang 3; record; hang 0; release 10; wait 1; record\n"

static char *answered(const class_conf *c, const char *login, double K)
{
	char *script = xasprintf(SPRING "answer K %.17g\n", K), *text = session_on(c, login, script);

	free(script);
	return text;
}

static void test_honest_and_marks(const class_conf *c)
{
	double truth = K_NOMINAL * PIN_ANN;
	char *text = answered(c, "ann", truth), *why = NULL;
	double own = own_K(text);
	grade_sub g;
	int rc;

	rc = grade_text_as(c, "ann", text, &g, &why);
	check(rc == 0 && !g.altered && !g.why,
	      "an honest session grades, not altered (%s)", why ? why : g.why ? g.why : "");
	check(g.nanswers == FREE_NANSWERS && strcmp(g.answers[0].name, "K") == 0 &&
		      g.answers[0].given && !g.answers[1].given && !g.answers[2].given,
	      "its answers, the bench's %d, K first and given, the others not", FREE_NANSWERS);
	check_rel(g.answers[0].truth, truth, 1e-12, "K's truth is the nominal times the pin");
	check_rel(g.answers[0].own, own, 1e-12, "own is g dm / dext of the file's two loads");
	check(g.answers[0].mark == 1, "the true value gets the mark");
	grade_sub_clear(&g);
	free(text);

	/* the tolerance's corners, either side, and beyond: |v - t| <= 6 % t */
	{
		static const double d[] = { 0.0599, -0.0599, 0.0601, -0.0601, 0.5, -0.5 };

		for (size_t i = 0; i < sizeof d / sizeof d[0]; i++) {
			int want = fabs(d[i]) <= TOL;

			text = answered(c, "ann", truth * (1 + d[i]));
			check(grade_text_as(c, "ann", text, &g, &why) == 0 && !g.altered &&
				      g.answers[0].mark == want && g.answers[0].within == want,
			      "K %+.2f %% off the truth: mark %d", 100 * d[i], want);
			grade_sub_clear(&g);
			free(text);
		}
	}
	/* bob's rig is another: ann's truth on it is 10 % off */
	text = answered(c, "bob", truth);
	rc = grade_text_as(c, "bob", text, &g, &why);
	check(rc == 0 && !g.altered && g.answers[0].mark == 0 &&
		      fabs(g.answers[0].truth - K_NOMINAL * PIN_BOB) <= 1e-9,
	      "ann's value on bob's rig (truth %g): no mark", g.answers[0].truth);
	grade_sub_clear(&g);
	free(text);

	/* consistency with one's own readings, with the same tolerance */
	text = answered(c, "bob", 0);
	own = own_K(text);
	free(text);
	text = answered(c, "bob", own * 1.05);
	check(grade_text_as(c, "bob", text, &g, &why) == 0 && g.answers[0].consistent == 1,
	      "5 %% off what bob's own readings give: consistent");
	grade_sub_clear(&g);
	free(text);
	text = answered(c, "bob", own * 1.07);
	check(grade_text_as(c, "bob", text, &g, &why) == 0 && g.answers[0].consistent == 0,
	      "7 %% off what bob's own readings give: not consistent");
	grade_sub_clear(&g);
	free(text);

	text = session_on(c, "ann", SPRING);
	check(grade_text_as(c, "ann", text, &g, &why) == 0 && !g.answers[0].given &&
		      g.answers[0].mark == 0,
	      "no answer given: no mark");
	grade_sub_clear(&g);
	free(text);
}

/* text, edited by edit, is altered and its reason holds want. */
static void expect_altered(const class_conf *c, const char *what, char *edited, const char *want)
{
	grade_sub g;
	char *why = NULL;
	int rc = grade_text_as(c, "ann", edited, &g, &why);

	check(rc == 0 && g.altered && g.why && strstr(g.why, want) && g.answers[0].mark == 0,
	      "%s: altered, no mark, saying '%s' (%s)", what, want,
	      rc ? why : g.why ? g.why : "(no reason)");
	if (rc == 0)
		grade_sub_clear(&g);
	free(why);
	free(edited);
}

static void test_tampered(const class_conf *c)
{
	char *text = answered(c, "ann", K_NOMINAL * PIN_ANN), *e, line[64], id[RIG_ID_LEN + 1];
	const char *r2 = strstr(text, "num ext_mm "), *r2b;
	double ext2;

	/* reading 2's scale, 0.5 mm more */
	r2b = strstr(r2 + 1, "num ext_mm ");
	ext2 = strtod(r2b + strlen("num ext_mm "), NULL);
	snprintf(line, sizeof line, "num ext_mm %g", ext2 + 0.5);
	e = edit_line(r2b, "num ext_mm ", line);
	{
		char *whole = xasprintf("%.*s%s", (int)(r2b - text), text, e);

		free(e);
		expect_altered(c, "a value changed, the checksum fixed up", fix_crc(whole), "ext_mm");
		expect_altered(c, "a value changed, the checksum removed", drop_crc(whole), "ext_mm");
		expect_altered(c, "a value changed, the checksum removed, says so", drop_crc(whole),
			       "no checksum");
		expect_altered(c, "a value changed, the checksum stale", xstrdup(whole), "checksum");
		free(whole);
	}
	e = edit_line(text, "log 0.000 hang 3", NULL);
	expect_altered(c, "a command removed, the checksum fixed up", fix_crc(e), "load_kg");
	free(e);
	/* reading 1 again, as a fourth */
	{
		const char *a = strstr(text, "reading 1 "), *b = strstr(text, "reading 2 ");
		char *one = xasprintf("%.*s", (int)(b - a), a), *four, *whole;

		four = edit_line(one, "reading 1 ", "reading 4 0.000 \"extra\"");
		e = edit_line(text, "end-of-session", four);
		whole = xasprintf("%send-of-session crc32 0\n", e);
		expect_altered(c, "a reading added, the checksum fixed up", fix_crc(whole),
			       "4 readings");
		free(one);
		free(four);
		free(e);
		free(whole);
	}
	/* a trace row of reading 3: its drum trace, one row 1 mm off */
	{
		const char *t = strstr(text, "trace paper "), *row = strchr(t, '\n') + 1;
		const char *nl = strchr(row + 1, '\n') + 1; /* the second row */
		char *whole;
		double x, y;

		sscanf(nl, "%lf %lf", &x, &y);
		whole = xasprintf("%.*s%.17g %.17g\n%s", (int)(nl - text), text, x, y + 1,
				  strchr(nl, '\n') + 1);
		expect_altered(c, "a trace row changed, the checksum fixed up", fix_crc(whole),
			       "trace paper row 2");
		free(whole);
	}
	class_rig_id(c, "bob", id);
	snprintf(line, sizeof line, "rig %s", id);
	e = edit_line(text, "rig ", line);
	expect_altered(c, "bob's rig number in ann's file", fix_crc(e), "rig number");
	free(e);
	/* the instructor's pin of ann's spring, made 1 in her file */
	e = edit_line(text, "pin K ", "pin K 1");
	expect_altered(c, "a pin of the student's own", fix_crc(e), "pins");
	free(e);
	/* the answer edited in the log is an answer given: the readings are
	 * the log's, so it grades (and is judged as given) */
	{
		char *to = xasprintf("log 1.000 answer K %.17g", K_NOMINAL * 1.5), *f;
		grade_sub g;
		char *why = NULL;

		e = strstr(text, "log 1.000 answer K ") ? edit_line(text, "log 1.000 answer K ", to)
							: NULL;
		f = e ? fix_crc(e) : xstrdup("");
		check(e && grade_text_as(c, "ann", f, &g, &why) == 0 && !g.altered &&
			      g.answers[0].value == K_NOMINAL * 1.5 && g.answers[0].mark == 0,
		      "an answer changed in the log is an answer given: graded, no mark");
		if (e)
			grade_sub_clear(&g);
		free(to);
		free(f);
		free(e);
	}
	free(text);
}

static int count_lines(const char *text, const char *prefix)
{
	int n = 0;

	for (const char *p = text; p && *p; p = strchr(p, '\n') ? strchr(p, '\n') + 1 : NULL)
		n += strncmp(p, prefix, strlen(prefix)) == 0;
	return n;
}

static int fields(const char *line)
{
	int n = 1;

	for (; *line && *line != '\r' && *line != '\n'; line++)
		n += *line == ',';
	return n;
}

/* Waits until path's ctime is later than that of after: a file system
 * keeps it to a clock tick, so each chmod renews it until the tick turns. */
static void later_than(const char *path, const char *after)
{
	struct stat a, b;

	stat(after, &a);
	do {
		chmod(path, 0640);
		stat(path, &b);
	} while (b.st_ctim.tv_sec < a.st_ctim.tv_sec ||
		 (b.st_ctim.tv_sec == a.st_ctim.tv_sec && b.st_ctim.tv_nsec <= a.st_ctim.tv_nsec));
}

static void test_class(class_conf *c, const class_conf *other)
{
	char *box = xasprintf("%s/%s", c->dir, CLASS_DROP), *roster, *p1, *p2, *t, *cause = NULL;
	char *link_path = xasprintf("%s/ann--free--link.bts", box);
	gradebook *g;
	strbuf csv, json, fb;
	const grade_sub *s;

	roster = xasprintf("%s/%s", c->dir, CLASS_ROSTER);
	put(roster, "ann  Ann Example\n# a comment\nbob\ncid  Cid, who submits nothing\n");
	t = answered(c, "ann", K_NOMINAL * PIN_ANN);
	p1 = submit_to(box, "ann", t);
	free(t);
	t = answered(c, "ann", K_NOMINAL * PIN_ANN * 1.2);
	p2 = submit_to(box, "ann", t);
	free(t);
	later_than(p2, p1);
	t = answered(c, "bob", K_NOMINAL * PIN_BOB);
	free(submit_to(box, "bob", t));
	free(t);
	t = answered(other, "ann", K_NOMINAL);
	free(submit_to(box, "ann", t));
	free(t);
	t = session_on(NULL, "ann", SPRING);
	free(submit_to(box, "ann", t));
	free(t);
	free(submit_to(box, "bob", "not a session at all\n"));
	check(symlink("/etc/passwd", link_path) == 0, "a symbolic link put in the drop box");

	g = grade_class(c, NULL, &cause);
	check(g != NULL, "the class grades (%s)", g ? "" : cause);
	if (!g)
		return;
	check(g->nsubs == 3, "three submissions of the class: ann's two, bob's (%zu)", g->nsubs);
	check(g->nrejects == 4,
	      "four files rejected, none fatal: another class's, a classless session, junk, a "
	      "link (%zu)",
	      g->nrejects);
	{
		int other_class = 0, classless = 0, junk = 0, link = 0;

		for (size_t i = 0; i < g->nrejects; i++) {
			other_class += strstr(g->rejects[i].why, "of class") != NULL;
			classless += strstr(g->rejects[i].why, "outside any class") != NULL;
			junk += strstr(g->rejects[i].why, "benchtop can read") != NULL;
			link += strstr(g->rejects[i].why, "symbolic link") != NULL;
		}
		check(other_class == 1 && classless == 1 && junk == 1 && link == 1,
		      "each rejected for its own reason");
	}
	s = grade_counted(g, "ann", free_lab);
	check(s && strcmp(s->file, strrchr(p2, '/') + 1) == 0 && s->answers[0].mark == 0,
	      "ann's later submission counts (20 %% off: no mark), not the earlier one");
	s = grade_counted(g, "bob", free_lab);
	check(s && s->answers[0].mark == 1 && !s->late, "bob's grades, with the mark");
	check(g->nstudents == 3 && strcmp(g->students[2].login, "cid") == 0 &&
		      !grade_counted(g, "cid", free_lab),
	      "cid, on the roster, is there with no submission");

	sb_init(&csv);
	grade_csv(g, &csv);
	/* the free bench asks for K, wn and nu: each a column and its mark */
	{
		static const char head[] = "login,free.file,free.K,free.K.mark,free.wn,free.wn.mark,"
					   "free.nu,free.nu.mark,free.late,free.altered,marks,of\r\n";

		check(strncmp(csv.s, head, sizeof head - 1) == 0,
		      "the CSV's header: login, the bench's file, each answer and its mark, late, "
		      "altered, marks");
	}
	check(count_lines(csv.s, "ann,") == 1 && count_lines(csv.s, "bob,") == 1 &&
		      count_lines(csv.s, "cid,") == 1 && count_lines(csv.s, "") == 4,
	      "a CSV row a student: two logins who submitted, two rows, and cid's");
	check(fields(strstr(csv.s, "bob,")) == 12 && fields(strstr(csv.s, "cid,")) == 12 &&
		      strstr(csv.s, ",1,,0,,0,0,0,1,3\r\n") && strstr(csv.s, "cid,,,0,,0,,0,,,0,3\r\n"),
	      "bob's row has his K's mark (1 of 3, wn and nu not given), cid's is empty with 0 of 3");

	sb_init(&json);
	grade_json(g, &json);
	check(strncmp(json.s, "{\"class\":\"t13\",\"submissions\":[", 30) == 0 &&
		      strstr(json.s, "{\"login\":\"bob\",\"lab\":\"free\",\"file\":\"bob--free--") &&
		      strstr(json.s, "\"altered\":false,\"late\":false") &&
		      strstr(json.s, "\"answers\":[{\"name\":\"K\",\"value\":1900,\"truth\":") &&
		      strstr(json.s, "\"missing\":[\"cid\"]"),
	      "the JSON: class, submissions with login, lab, file, altered, late, answers");

	/* feedback: before the due date nothing of the truth, after it the truth */
	sb_init(&fb);
	grade_feedback(g, "ann", 0, &fb);
	check(strstr(fb.s, "mark 0 of 1") && strstr(fb.s, "two to five times the tolerance") &&
		      !strstr(fb.s, "2100"),
	      "ann's feedback before the due date: the mark, how far off, no truth");
	sb_clear(&fb);
	grade_feedback(g, "ann", 1, &fb);
	check(strstr(fb.s, "the rig's value is 2100") && strstr(fb.s, "+20.00 % off"),
	      "after it: the truth and the signed error");
	sb_clear(&fb);
	grade_feedback(g, "cid", 0, &fb);
	check(strstr(fb.s, "free: nothing submitted") != NULL, "cid's: nothing submitted");
	{
		int n = grade_write_feedback(g, &cause);
		char *fbp = xasprintf("%s/%s/bob.txt", c->dir, GRADE_FEEDBACK), *bob = slurp(fbp);
		struct stat st;

		*strrchr(fbp, '/') = '\0';
		check(n == 3 && bob && strstr(bob, "mark 1 of 1") && stat(fbp, &st) == 0 &&
			      (st.st_mode & 077) == 0,
		      "a feedback file a student, in a directory only the instructor reads");
		free(bob);
		free(fbp);
	}
	sb_free(&fb);
	sb_free(&csv);
	sb_free(&json);
	gradebook_free(g);

	/* late: landed after the due date */
	{
		grade_sub sub;
		char *why = NULL;
		time_t was = c->due;

		c->due = time(NULL) - 3600;
		check(grade_file(c, p1, strrchr(p1, '/') + 1, &sub, &why) == 0 && sub.late,
		      "a submission after the due date is late");
		grade_sub_clear(&sub);
		c->due = time(NULL) + 3600;
		check(grade_file(c, p1, strrchr(p1, '/') + 1, &sub, &why) == 0 && !sub.late,
		      "one before it is not");
		grade_sub_clear(&sub);
		c->due = was;
	}
	free(p1);
	free(p2);
	free(roster);
	free(box);
	free(link_path);
}

int main(void)
{
	class_conf *c, *other;
	char *pins;

	if (!mkdtemp(root)) {
		perror("mkdtemp");
		return 1;
	}
	free_lab = lab_find("free");
	c = make_class("t13");
	other = make_class("other");
	pins = xasprintf("%s/%s", c->dir, CLASS_PINS);
	put(pins, "ann free K 1.05\nbob free K 0.95\n");
	free(pins);

	test_honest_and_marks(c);
	test_tampered(c);
	test_class(c, other);

	class_free(c);
	class_free(other);
	{
		char *rm = xasprintf("rm -rf '%s'", root);

		if (system(rm) != 0)
			fprintf(stderr, "could not remove %s\n", root);
		free(rm);
	}
	return check_done();
}
