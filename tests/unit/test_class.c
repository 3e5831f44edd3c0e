/*
 * tests/unit/test_class.c - a class's rigs, answers and drop box, through
 * the real files: rig numbers are HMAC-SHA256 of the login (checked against
 * an independent computation, openssl's, when it is on the machine), two
 * logins get different rigs and each the same one again, a pin wins, the
 * model follows its factor (the free spring's scale against the closed
 * form), a session keeps its rig and answers through its file, outside a
 * class nothing changes, and submissions never land over one another.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../engine/bench.h"
#include "../engine/rig.h"
#include "../labs/free.h"
#include "../labs/lab.h"
#include "../saves/class.h"
#include "../saves/session_file.h"
#include "check.h"
#include "read_file.h"

static char tmp[256];

static char *path_in(const char *name)
{
	return xasprintf("%s/%s", tmp, name);
}

static class_conf *make_class(const char *name, const char *pins)
{
	class_init_opts o = { 0 };
	char *dir = path_in(name), *cause = NULL;
	strbuf out;
	class_conf *c;

	o.dir = dir;
	sb_init(&out);
	if (class_init(&o, &out, &cause)) {
		check(0, "class init %s: %s", name, cause);
		exit(1);
	}
	sb_free(&out);
	if (pins) {
		char *p = xasprintf("%s/pins", dir);
		FILE *f = fopen(p, "w");

		fputs(pins, f);
		fclose(f);
		free(p);
	}
	c = class_open(dir, &cause);
	if (!c) {
		check(0, "class open %s: %s", name, cause);
		exit(1);
	}
	free(dir);
	return c;
}

static eng_session *rig_of(const class_conf *c, const lab_ops *lab, const char *login)
{
	eng_session *s = session_new(lab, 1);
	char *cause = NULL;

	if (class_rig(c, login, s, &cause)) {
		check(0, "class_rig %s: %s", login, cause);
		exit(1);
	}
	return s;
}

/* Every bench's tables for a class hold to the interface's promises. */
static void test_contracts(void)
{
	for (size_t k = 0; k < lab_count; k++) {
		const lab_ops *lab = lab_all[k];
		int ok = 1;

		if (!lab->ready)
			continue;
		ok = lab->nvary == 0 || lab->rig != NULL;
		for (size_t j = 0; j < lab->nvary; j++) {
			ok = ok && lab->vary[j].spread > 0 && lab->vary[j].spread < 0.5 &&
			     lab->vary[j].name && *lab->vary[j].help;
			for (size_t i = 0; i < j; i++)
				ok = ok && strcmp(lab->vary[i].name, lab->vary[j].name) != 0;
		}
		check(ok, "%s: %zu varying values, each with a spread in (0, 0.5), a help and a name "
			  "of its own, and rig() to apply them",
		      lab->id, lab->nvary);
		ok = 1;
		for (size_t j = 0; j < lab->nanswers; j++) {
			const lab_answer *a = &lab->answers[j];

			ok = ok && a->truth && a->own && (a->tol > 0 || a->tol_abs > 0) && *a->help &&
			     lab_answer_index(lab, a->name) == (int)j;
		}
		check(ok, "%s: %zu answers, each with a truth, an own value, a tolerance, a help and "
			  "a name of its own",
		      lab->id, lab->nanswers);
		if (lab->nanswers) {
			strbuf sh;
			const char *cls;

			sb_init(&sh);
			bench_help(lab, "sheet", &sh);
			cls = strstr(sh.s, "\nIN A CLASS\n");
			ok = cls && strncmp(sh.s, lab->sheet, strlen(lab->sheet)) == 0;
			for (size_t j = 0; j < lab->nanswers && ok; j++) {
				char row[64];

				snprintf(row, sizeof row, "\n    %-12s ", lab->answers[j].name);
				ok = strstr(cls, row) != NULL;
			}
			check(ok, "%s: help sheet is the sheet, then what a class asks of it: its %zu "
				  "answers",
			      lab->id, lab->nanswers);
			sb_free(&sh);
		}
	}
}

/* HMAC-SHA256 of "benchtop rig\n" LOGIN under the key, from openssl. */
static int openssl_rig(const class_conf *c, const char *login, char *out)
{
	char key[2 * CLASS_KEY_BYTES + 1], cmd[512], line[256];
	FILE *p;

	for (size_t i = 0; i < CLASS_KEY_BYTES; i++)
		snprintf(key + 2 * i, 3, "%02x", c->key[i]);
	snprintf(cmd, sizeof cmd,
		 "printf 'benchtop rig\\n%s' | openssl dgst -sha256 -mac HMAC -macopt hexkey:%s "
		 "2>/dev/null",
		 login, key);
	p = popen(cmd, "r");
	if (!p)
		return -1;
	if (!fgets(line, sizeof line, p)) {
		pclose(p);
		return -1;
	}
	pclose(p);
	{
		const char *eq = strrchr(line, ' ');

		if (!eq || strlen(eq + 1) < RIG_ID_LEN)
			return -1;
		memcpy(out, eq + 1, RIG_ID_LEN);
		out[RIG_ID_LEN] = '\0';
	}
	return 0;
}

static void test_rigs(void)
{
	class_conf *a = make_class("a", NULL), *b = make_class("b", NULL);
	char ida[RIG_ID_LEN + 1], ida2[RIG_ID_LEN + 1], idb[RIG_ID_LEN + 1], idx[RIG_ID_LEN + 1],
	    ref[RIG_ID_LEN + 1];
	eng_session *s1, *s2, *s3;
	int differ = 1;

	class_rig_id(a, "alice", ida);
	class_rig_id(a, "alice", ida2);
	class_rig_id(a, "bob", idb);
	class_rig_id(b, "alice", idx);
	check(rig_id_valid(ida) == 0 && strcmp(ida, ida2) == 0,
	      "the same login in the same class gets the same rig number (%s)", ida);
	check(strcmp(ida, idb) != 0, "two logins get different rig numbers");
	check(strcmp(ida, idx) != 0, "the same login in another class (another key) another one");
	if (openssl_rig(a, "alice", ref) == 0)
		check(strcmp(ida, ref) == 0, "the rig number is HMAC-SHA256 as openssl computes it "
					     "(%s)",
		      ref);
	else
		printf("(openssl is not here: the HMAC is not checked against it)\n");

	s1 = rig_of(a, &lab_free, "alice");
	s2 = rig_of(a, &lab_free, "alice");
	s3 = rig_of(a, &lab_free, "bob");
	for (size_t j = 0; j < FREE_NVARY; j++) {
		double sp = free_vary[j].spread;

		check(s1->rig.factor[j] == s2->rig.factor[j] && fabs(s1->rig.factor[j] - 1) <= sp,
		      "alice's %s factor %.6f is the same each time and within its spread %g",
		      free_vary[j].name, s1->rig.factor[j], sp);
		differ = differ && s1->rig.factor[j] != s3->rig.factor[j];
	}
	check(differ, "bob's factors all differ from alice's");
	session_free(s1);
	session_free(s2);
	session_free(s3);

	/* Over many logins the factors fill the spread and stay inside it. */
	{
		double lo = 2, hi = 0, sum = 0;
		int n = 2000, same = 0;
		double prev = 0;

		for (int i = 0; i < n; i++) {
			char login[32], id[RIG_ID_LEN + 1];
			double f[LAB_MAX_VARY];

			snprintf(login, sizeof login, "s%04d", i);
			class_rig_id(a, login, id);
			rig_draw(&lab_free, id, f);
			lo = f[FREE_VARY_K] < lo ? f[FREE_VARY_K] : lo;
			hi = f[FREE_VARY_K] > hi ? f[FREE_VARY_K] : hi;
			sum += f[FREE_VARY_K];
			same += f[FREE_VARY_K] == prev;
			prev = f[FREE_VARY_K];
		}
		check(lo >= 0.9 && hi <= 1.1 && lo < 0.902 && hi > 1.098 && fabs(sum / n - 1) < 0.005 &&
			  same == 0,
		      "2000 logins: K's factor spans %.4f .. %.4f (spread 0.10), mean %.4f, no two "
		      "neighbours alike",
		      lo, hi, sum / n);
	}
	class_free(a);
	class_free(b);
}

static void test_pins(void)
{
	class_conf *c = make_class("pinned", "# pins\n"
					     "alice free K 1.07\n"
					     "alice forced K 0.5\n"
					     "alice free nosuch 2\n"
					     "bob free c banana\n");
	eng_session *a = rig_of(c, &lab_free, "alice"), *b = rig_of(c, &lab_free, "bob");
	eng_session *nopin;
	class_conf *plain = make_class("unpinned", NULL);

	/* the same key, to compare with the unpinned draw */
	memcpy(plain->key, c->key, sizeof c->key);
	free(plain->name);
	plain->name = xstrdup(c->name);
	nopin = rig_of(plain, &lab_free, "alice");
	check(a->rig.factor[FREE_VARY_K] == 1.07 && (a->rig.pinned & 1u << FREE_VARY_K),
	      "a pinned value wins: alice's K factor is 1.07");
	check(a->rig.factor[FREE_VARY_C] == nopin->rig.factor[FREE_VARY_C] &&
		  a->rig.factor[FREE_VARY_TF] == nopin->rig.factor[FREE_VARY_TF] &&
		  a->rig.factor[FREE_VARY_K] != nopin->rig.factor[FREE_VARY_K],
	      "and only it: her c and Tf are drawn as without the pin");
	check(b->rig.pinned == 0, "a pin line that is not a number pins nothing (bob)");
	{
		strbuf t;
		char *cause = NULL;
		eng_session *back;

		sb_init(&t);
		session_format(a, &t);
		check(strstr(t.s, "\npin K 1.07\n") && !strstr(t.s, "pin c") &&
			  strstr(t.s, "benchtop-session 1.2\n"),
		      "the session file holds the pin and is a 1.2 file");
		back = session_parse(t.s, t.len, "pinned", &cause);
		check(back && back->rig.factor[FREE_VARY_K] == 1.07 &&
			  back->rig.factor[FREE_VARY_C] == a->rig.factor[FREE_VARY_C] &&
			  strcmp(back->rig.id, a->rig.id) == 0 && strcmp(back->rig.login, "alice") == 0,
		      "and reads back with the same rig");
		session_free(back);
		sb_free(&t);
	}
	session_free(a);
	session_free(b);
	session_free(nopin);
	class_free(c);
	class_free(plain);
}

/* The free spring test with ideal 1: the scale reads exactly
 * 1000 F / (K f) mm, F = load * 9.81 (labs/free.md, "Spring test"). */
static double ideal_ext(double load, double K, double f)
{
	return 1000 * load * 9.81 / (K * f);
}

static void test_model_follows(void)
{
	class_conf *c = make_class("model", NULL);
	eng_session *probe = rig_of(c, &lab_free, "carol");
	eng_bench *b;
	strbuf out;
	char *cause = NULL;
	double f = probe->rig.factor[FREE_VARY_K];
	int ok;

	b = bench_new_rig(&lab_free, 3, &probe->rig, &cause);
	sb_init(&out);
	ok = b && bench_exec(b, "set ideal 1", &out, &cause) == 0 &&
	     bench_exec(b, "hang 4", &out, &cause) == 0;
	check(ok && b->lab->record != NULL, "a bench on carol's rig runs the spring test");
	if (ok) {
		lab_reading *r = reading_new(0, "x");

		b->lab->record(b->model, r, &out, &cause);
		check_abs(reading_get(r, "ext_mm", NAN), ideal_ext(4, 2000, f), 1e-9,
			  "carol's spring (factor %.5f) stretches as 1000 F/(K f)", f);
		check(f != 1, "and that is another reading than the label's");
		reading_free(r);
		sb_clear(&out);
		check(bench_exec(b, "get K", &out, &cause) == 0 && strcmp(out.s, "K = 2000 N/m\n") == 0,
		      "get K shows the label, never the rig's value");
		sb_clear(&out);
		bench_exec(b, "params", &out, &cause);
		check(strstr(out.s, " 2000 ") && !strstr(out.s, "rig"),
		      "params shows the labels as outside a class");
	}
	/* set K keeps the factor: the new spring is as far from its label */
	if (ok) {
		lab_reading *r = reading_new(0, "y");

		sb_clear(&out);
		bench_exec(b, "set K 4000", &out, &cause);
		bench_exec(b, "hang 4", &out, &cause);
		b->lab->record(b->model, r, &out, &cause);
		check_abs(reading_get(r, "ext_mm", NAN), ideal_ext(4, 4000, f), 1e-9,
			  "after set K 4000 the factor still holds");
		reading_free(r);
	}
	bench_free(b);
	session_free(probe);
	class_free(c);
	sb_free(&out);
}

static void test_outside(void)
{
	eng_bench *b = bench_new(&lab_free, 1, NULL);
	strbuf t;
	int ones = 1;

	for (size_t j = 0; j < FREE_NVARY; j++)
		ones = ones && b->sess->rig.factor[j] == 1;
	check(ones && !b->sess->rig.class_name, "outside a class every factor is 1, and no class");
	sb_init(&t);
	session_format(b->sess, &t);
	check(strstr(t.s, "benchtop-session 1.1\n") && !strstr(t.s, "\nclass ") &&
		  !strstr(t.s, "\nrig "),
	      "its file is a 1.1 file with no rig lines, as before classes");
	sb_free(&t);
	bench_free(b);
	{
		static const char half[] = "benchtop-session 1.2\nlab free\nseed 1\nlogin x\ntime 0.000\n"
					   "end-of-session\n";
		char *cause = NULL;
		eng_session *s = session_parse(half, sizeof half - 1, "half", &cause);

		check(!s && cause && strstr(cause, "'class', 'login' and 'rig'"),
		      "a file with a login but no class or rig is refused (%s)", cause);
		free(cause);
	}
}

static void test_answers(void)
{
	eng_bench *b = bench_new(&lab_free, 1, NULL), *back;
	strbuf out, t;
	char *cause = NULL;
	eng_session *s;

	sb_init(&out);
	check(bench_exec(b, "answer", &out, &cause) == 0 && strstr(out.s, "K ") &&
		  strstr(out.s, "(not given, N/m)"),
	      "answer alone lists what the bench asks for, with units");
	check(bench_exec(b, "answer zeta_x 1", &out, &cause) == -1 && strstr(cause, "asks for K"),
	      "an answer the bench does not ask for is refused and says what it asks for");
	free(cause);
	cause = NULL;
	check(bench_exec(b, "answer K lots", &out, &cause) == -1 && strstr(cause, "a number"),
	      "a value that is not a number is refused");
	free(cause);
	cause = NULL;
	check(bench_exec(b, "answer K nan", &out, &cause) == -1, "and so is nan");
	free(cause);
	cause = NULL;
	check(b->sess->nlog == 0 && !b->sess->answers[FREE_ANS_K].given,
	      "nothing refused is logged or kept");
	sb_clear(&out);
	bench_exec(b, "answer K 2100", &out, &cause);
	bench_exec(b, "answer K 1987.25", &out, &cause);
	check(strcmp(out.s, "answer K = 2100 N/m\nanswer K = 1987.25 N/m\n") == 0 &&
		  b->sess->answers[FREE_ANS_K].value == 1987.25,
	      "answer K VALUE is taken and said, and the last one counts");
	sb_init(&t);
	session_format(b->sess, &t);
	s = session_parse(t.s, t.len, "answers", &cause);
	check(s && s->answers[FREE_ANS_K].given && s->answers[FREE_ANS_K].value == 1987.25,
	      "a file read back has its answers without a replay");
	back = s ? bench_from_session(s, &cause) : NULL;
	check(back && back->sess->answers[FREE_ANS_K].value == 1987.25 && back->sess->nlog == 2,
	      "and a replay gives them again");
	sb_clear(&out);
	check(back && bench_analyze(back->sess, 1, &out, &cause) == 0 &&
		  strstr(out.s, "\"answers\":{\"K\":{\"value\":1987.25,\"unit\":\"N/m\"") &&
		  out.s[out.len - 1] == '}',
	      "analyze --json ends its object with the answers");
	bench_free(back);
	session_free(s);
	sb_free(&t);
	sb_free(&out);
	bench_free(b);
}

static size_t count_files(const char *dir, const char *prefix)
{
	DIR *d = opendir(dir);
	const struct dirent *e;
	size_t n = 0;

	if (!d)
		return 0;
	while ((e = readdir(d)))
		n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
	closedir(d);
	return n;
}

static void test_submit(void)
{
	class_conf *c = make_class("box", NULL), *other = make_class("elsewhere", NULL);
	char *box = path_in("box/submit"), *cause = NULL;
	eng_session *s = rig_of(c, &lab_free, "dave"), *o = rig_of(other, &lab_free, "dave");
	eng_session *plain = session_new(&lab_free, 1);
	strbuf out;
	struct stat st;
	int kids = 8, all_ok = 1;

	sb_init(&out);
	check(class_submit(c, s, &out, &cause) == 0 && strstr(out.s, "dave--free--") &&
		  strstr(out.s, "sha256: "),
	      "a submission lands, named for who and which bench, with a receipt");
	check(count_files(box, "dave--free--") == 1 && count_files(box, ".part-") == 0,
	      "one file, no temporary left");
	check(stat(box, &st) == 0 && (st.st_mode & 07777) == 03733,
	      "the drop box is 3733: others add, cannot list; sticky; its group kept (%o)",
	      (unsigned)(st.st_mode & 07777));
	check(class_submit(c, o, &out, &cause) == -1 && strstr(cause, "not on"),
	      "a session on the rig of another class is refused (%s)", cause);
	free(cause);
	cause = NULL;
	check(class_submit(c, plain, &out, &cause) == -1 && strstr(cause, "not made in a class"),
	      "a session made outside a class is refused");
	free(cause);
	cause = NULL;
	/* Eight submitting at the same instant: every one lands, each its own. */
	fflush(stdout);
	for (int k = 0; k < kids; k++)
		if (fork() == 0) {
			strbuf o2;
			char *why = NULL;

			sb_init(&o2);
			_exit(class_submit(c, s, &o2, &why) == 0 ? 0 : 1);
		}
	for (int k = 0; k < kids; k++) {
		int status;

		wait(&status);
		all_ok = all_ok && WIFEXITED(status) && WEXITSTATUS(status) == 0;
	}
	check(all_ok && count_files(box, "dave--free--") == 1 + (size_t)kids,
	      "%d submissions at the same instant all land, each a file of its own", kids);
	sb_free(&out);
	session_free(s);
	session_free(o);
	session_free(plain);
	class_free(c);
	class_free(other);
	free(box);
}

/* A tolerance as benchtop-class(7) writes it: "3 %", "0.002 rad/s" or
 * "2 % + 0.001 N/m". */
static void tol_text(const lab_answer *a, char *buf, size_t n)
{
	const char *sp = *a->unit ? " " : "";

	if (a->tol > 0 && a->tol_abs > 0)
		snprintf(buf, n, "%g %% + %g%s%s", 100 * a->tol, a->tol_abs, sp, a->unit);
	else if (a->tol > 0)
		snprintf(buf, n, "%g %%", 100 * a->tol);
	else
		snprintf(buf, n, "%g%s%s", a->tol_abs, sp, a->unit);
}

/* benchtop-class(7) gives, under "The LAB bench", a row for each of the
 * bench's varying values with its spread and one for each answer with its
 * tolerance: a bench that changes either without the page fails here. */
static void test_man_tables(void)
{
	char *man = slurp("man/benchtop-class.7");

	if (!check(man != NULL, "benchtop-class(7) is there to read"))
		return;
	for (size_t k = 0; k < lab_count; k++) {
		const lab_ops *lab = lab_all[k];
		char head[64], row[256];
		const char *sec, *end;
		int ok = 1;

		if (!lab->ready || (!lab->nvary && !lab->nanswers))
			continue;
		snprintf(head, sizeof head, "\n.Ss The %s bench\n", lab->id);
		sec = strstr(man, head);
		if (!check(sec != NULL, "benchtop-class(7) has a subsection for the %s bench", lab->id))
			continue;
		end = strstr(sec + 1, "\n.S");
		for (size_t j = 0; j < lab->nvary; j++) {
			const char *hit;

			snprintf(row, sizeof row, "\n.It Li %s Ta %g %% Ta ", lab->vary[j].name,
				 100 * lab->vary[j].spread);
			hit = strstr(sec, row);
			ok = ok && hit && (!end || hit < end);
			if (!hit || (end && hit > end))
				printf("    (no row \"%s\")\n", row + 1);
		}
		for (size_t j = 0; j < lab->nanswers; j++) {
			char tol[96];
			const char *hit;

			tol_text(&lab->answers[j], tol, sizeof tol);
			snprintf(row, sizeof row, "\n.It Li %s Ta %s Ta ", lab->answers[j].name, tol);
			hit = strstr(sec, row);
			ok = ok && hit && (!end || hit < end);
			if (!hit || (end && hit > end))
				printf("    (no row \"%s\")\n", row + 1);
		}
		check(ok, "benchtop-class(7) gives the %s bench's %zu spreads and %zu tolerances", lab->id,
		      lab->nvary, lab->nanswers);
	}
	free(man);
}

static void test_init(void)
{
	class_init_opts o = { 0 };
	char *dir = path_in("busy"), *f, *cause = NULL;
	strbuf out;
	class_conf *c1, *c2;
	struct stat st;

	mkdir(dir, 0755);
	f = xasprintf("%s/notes.txt", dir);
	fclose(fopen(f, "w"));
	o.dir = dir;
	sb_init(&out);
	check(class_init(&o, &out, &cause) == -1 && strstr(cause, "not a class"),
	      "class init refuses a directory that holds files and is not a class");
	check(access(f, F_OK) == 0 && count_files(dir, "class.conf") == 0, "and changes nothing");
	free(cause);
	cause = NULL;
	c1 = make_class("again", NULL);
	o.dir = c1->dir;
	o.name = "renamed";
	o.due = "2031-02-03 04:05";
	check(class_init(&o, &out, &cause) == 0, "class init again on a class brings its settings up");
	c2 = class_open(c1->dir, &cause);
	check(c2 && memcmp(c1->key, c2->key, sizeof c1->key) == 0 && strcmp(c2->name, "renamed") == 0,
	      "and keeps its key (every rig stays as it was)");
	{
		struct tm tm = { .tm_year = 131, .tm_mon = 1, .tm_mday = 3, .tm_hour = 4, .tm_min = 5,
				 .tm_isdst = -1 };

		check(c2 && c2->due == mktime(&tm), "the due date is kept as the local time given");
	}
	o.due = "next tuesday";
	check(class_init(&o, &out, &cause) == -1 && strstr(cause, "--due"),
	      "a due date it cannot read is refused");
	free(cause);
	cause = NULL;
	{
		char *conf = xasprintf("%s/class.conf", c1->dir);

		check(stat(c1->dir, &st) == 0 && (st.st_mode & 07777) == 02750 &&
			  stat(conf, &st) == 0 && (st.st_mode & 0777) == 0640,
		      "the class is 2750 and its configuration 0640, whatever the umask");
		free(conf);
	}
	class_free(c1);
	class_free(c2);
	free(f);
	free(dir);
	sb_free(&out);
}

/* The one reader of a roster, which the grade, the live view and the
 * kiosk all use: class init writes it, one login a line. */
static void test_roster(void)
{
	char *src = path_in("roster.txt"), *dir = path_in("rostered"), *cause = NULL;
	FILE *f = fopen(src, "w");
	class_init_opts o = { 0 };
	strbuf out;
	size_t n;
	char **r;

	fputs("# the lab group\nalice  Alice A.\n\nbob\n", f);
	fclose(f);
	o.dir = dir;
	o.roster = src;
	sb_init(&out);
	check(class_init(&o, &out, &cause) == 0 && strstr(out.s, "roster: 2 logins"),
	      "class init takes a roster: comments, blank lines and full names left out");
	r = class_roster(dir, &n);
	check(r && n == 2 && strcmp(r[0], "alice") == 0 && strcmp(r[1], "bob") == 0 && !r[2],
	      "class_roster gives its logins in order");
	check(class_roster_has(dir, "bob") == 1 && class_roster_has(dir, "eve") == 0 &&
		  class_roster_has(tmp, "bob") == -1,
	      "class_roster_has: on it, not on it, and a class with no roster");
	class_roster_free(r);
	f = fopen(src, "w");
	fputs("alice\n../x\n", f);
	fclose(f);
	o.dir = path_in("badroster");
	check(class_init(&o, &out, &cause) == -1 && strstr(cause, "'../x' is not a login"),
	      "a roster with a word that is not a login is refused, naming it");
	free(cause);
	free((char *)o.dir);
	sb_free(&out);
	free(src);
	free(dir);
}

int main(void)
{
	snprintf(tmp, sizeof tmp, "%s/benchtop-class.XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp");
	if (!mkdtemp(tmp))
		return 1;
	umask(077); /* class init sets its modes itself */
	test_contracts();
	test_man_tables();
	test_rigs();
	test_pins();
	test_model_follows();
	test_outside();
	test_answers();
	test_submit();
	test_init();
	test_roster();
	{
		char cmd[300];

		snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp);
		if (system(cmd))
			return 1;
	}
	return check_done();
}
