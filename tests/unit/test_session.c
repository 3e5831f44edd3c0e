/*
 * tests/unit/test_session.c - the saves/ layer: the session file round
 * trip, atomic save and load, every kind of bad file, CSV export and the
 * autosave paths.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../labs/lab.h"
#include "../engine/reading.h"
#include "../engine/session.h"
#include "../saves/autosave.h"
#include "../saves/export.h"
#include "../engine/bench.h"
#include <zlib.h>
#include "../saves/session_file.h"
#include "check.h"
#include "coming_lab.h"

#define SRC "t.bts"

static char tmpdir[] = "/tmp/test_session.XXXXXX";

static lab_trace *sine_trace(const char *name, size_t nrows)
{
	lab_trace *t = trace_new(name, 2, (const char *const[]){ "x_mm", "y_mm" });

	for (size_t i = 0; i < nrows; i++) {
		double row[2] = { 0.05 * (double)i, 12.5 * sin(0.01 * (double)i) };

		trace_push(t, row);
	}
	return t;
}

/* A session with the awkward things in it: a changed parameter, log
 * entries, labels and words with spaces, quotes and backslashes, several
 * traces including an empty one. */
static eng_session *sample_session(void)
{
	const lab_ops *lab = lab_find("free");
	eng_session *s = session_new(lab, 42);
	lab_reading *r;
	lab_trace *t;

	s->tick = 12345;
	s->initial[lab_param_index(lab, "K")] = 3000;
	s->initial[lab_param_index(lab, "noise")] = 0;
	session_log(s, 1000, "set M 1.5");
	session_log(s, 1000, "record \"with M, 1.5 kg\"");
	session_log(s, 4000, "set drum 100");

	r = reading_new(1000, "with M, 1.5 kg");
	reading_num(r, "tip_mm", 0.1234);
	reading_num(r, "K", 3000);
	reading_text(r, "oil", "tellus 37");
	session_add_reading(s, r);

	r = reading_new(4000, "a \"quoted\" label \\ with backslash");
	reading_num(r, "tip_mm", -1.5e-7);
	reading_num(r, "release_mm", 15);
	reading_text(r, "note", "say \"hi\"");
	reading_text(r, "empty", "");
	reading_add_trace(r, sine_trace("paper", 500));
	t = trace_new("scope", 3, (const char *const[]){ "t_s", "volts", "amps" });
	trace_push(t, (const double[]){ 0, 1, 2 });
	trace_push(t, (const double[]){ 0.001, -3.25, 1e-12 });
	reading_add_trace(r, t);
	reading_add_trace(r, trace_new("nothing", 1, (const char *const[]){ "v" }));
	session_add_reading(s, r);

	r = reading_new(12345, "");
	reading_num(r, "load_kg", 2);
	session_add_reading(s, r);
	return s;
}

static char *format_text(const eng_session *s)
{
	strbuf b;

	sb_init(&b);
	session_format(s, &b);
	return sb_take(&b);
}

static char *path_in(const char *name)
{
	return xasprintf("%s/%s", tmpdir, name);
}

static void test_round_trip(void)
{
	eng_session *s = sample_session(), *p;
	char *text = format_text(s), *again, *cause = NULL;
	const lab_reading *r;
	const lab_trace *t;

	p = session_parse(text, strlen(text), SRC, &cause);
	if (!check(p != NULL, "round trip: parses (%s)", cause ? cause : "ok")) {
		free(cause);
		free(text);
		session_free(s);
		return;
	}
	again = format_text(p);
	check(strcmp(text, again) == 0, "round trip: format(parse(format(s))) is byte-identical");
	check(p->lab == s->lab && p->seed == 42 && p->tick == 12345, "round trip: lab, seed, time");
	check(p->initial[lab_param_index(p->lab, "K")] == 3000 &&
		      p->initial[lab_param_index(p->lab, "noise")] == 0,
	      "round trip: initial parameters");
	check(p->nlog == 3 && p->log[1].tick == 1000 &&
		      strcmp(p->log[1].cmd, "record \"with M, 1.5 kg\"") == 0,
	      "round trip: log entries verbatim");
	check(p->nreadings == 3, "round trip: 3 readings, got %zu", p->nreadings);
	r = p->readings[1];
	check(strcmp(r->label, "a \"quoted\" label \\ with backslash") == 0,
	      "round trip: label with quotes and backslash");
	check(r->tick == 4000, "round trip: reading time");
	check_rel(reading_get(r, "tip_mm", 0), -1.5e-7, 1e-9, "round trip: numeric field");
	check(reading_word(r, "note") && strcmp(reading_word(r, "note"), "say \"hi\"") == 0,
	      "round trip: word with quotes");
	check(reading_word(r, "empty") && !*reading_word(r, "empty"), "round trip: empty word");
	check(reading_word(p->readings[0], "oil") &&
		      strcmp(reading_word(p->readings[0], "oil"), "tellus 37") == 0,
	      "round trip: word with a space");
	t = reading_trace(r, "paper");
	check(t && t->nrows == 500 && t->ncols == 2 && strcmp(t->cols[1], "y_mm") == 0,
	      "round trip: trace shape and column names");
	if (t)
		check_rel(trace_at(t, 321, 1), 12.5 * sin(3.21), 1e-9, "round trip: trace value");
	t = reading_trace(r, "scope");
	check(t && t->ncols == 3 && t->nrows == 2 && trace_at(t, 1, 2) == 1e-12,
	      "round trip: three-column trace");
	t = reading_trace(r, "nothing");
	check(t && t->nrows == 0, "round trip: empty trace");
	check(*p->readings[2]->label == '\0', "round trip: empty label");
	free(again);
	free(text);
	session_free(p);
	session_free(s);
}

/* A field that is not finite cannot be read back, so it is not written:
 * the file must still open. */
static void test_nonfinite_written(void)
{
	eng_session *s = session_new(lab_find("free"), 1), *p;
	lab_reading *r = reading_new(0, "x");
	lab_trace *t = trace_new("tr", 1, (const char *const[]){ "v" });
	char *text, *cause = NULL;

	reading_num(r, "good", 1);
	reading_num(r, "bad", NAN);
	trace_push(t, (const double[]){ 1 });
	trace_push(t, (const double[]){ INFINITY });
	trace_push(t, (const double[]){ 3 });
	reading_add_trace(r, t);
	session_add_reading(s, r);
	text = format_text(s);
	p = session_parse(text, strlen(text), SRC, &cause);
	check(p && !reading_field(p->readings[0], "bad") && reading_field(p->readings[0], "good"),
	      "non-finite field left out, the file still opens (%s)", cause ? cause : "ok");
	check(p && reading_trace(p->readings[0], "tr")->nrows == 2,
	      "non-finite trace row left out");
	free(cause);
	free(text);
	session_free(p);
	session_free(s);
}

static int count_entries(const char *dir)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int n = 0;

	if (!d)
		return -1;
	while ((e = readdir(d)))
		n += e->d_name[0] != '.';
	closedir(d);
	return n;
}

static void test_save_load(void)
{
	eng_session *s = sample_session(), *p;
	char *sub = path_in("saves"), *path, *text = format_text(s), *again, *cause = NULL;
	char *bad;
	struct stat st;
	int rc;

	mkdir(sub, 0755);
	path = xasprintf("%s/run.bts", sub);
	umask(022);
	check(session_save(s, path, &cause) == 0, "save: session_save succeeds (%s)",
	      cause ? cause : "ok");
	check(stat(path, &st) == 0 && (st.st_mode & 0777) == 0644, "save: file is mode 0644, got %o",
	      (unsigned)(st.st_mode & 0777));
	/* Saving again replaces the file and leaves no temporary behind. */
	check(session_save(s, path, &cause) == 0 && count_entries(sub) == 1,
	      "save: second save replaces, no temp file left (%d entries)", count_entries(sub));
	umask(077);
	check(session_save(s, path, &cause) == 0 && stat(path, &st) == 0 &&
		      (st.st_mode & 0777) == 0600,
	      "save: mode respects the umask (077 gives %o)", (unsigned)(st.st_mode & 0777));
	umask(022);
	p = session_load(path, &cause);
	check(p != NULL, "load: reads the saved file (%s)", p ? "ok" : cause);
	if (p) {
		again = format_text(p);
		check(strcmp(text, again) == 0, "load: text equals what was saved");
		free(again);
		session_free(p);
	}
	free(cause);
	cause = NULL;

	bad = xasprintf("%s/no/such/dir/x.bts", tmpdir);
	rc = save_atomic(bad, "x", 1, &cause);
	check(rc == -1 && cause && strstr(cause, bad) && strstr(cause, "No such file"),
	      "save: a missing directory fails naming the path (%s)", cause ? cause : "no cause");
	free(cause);
	cause = NULL;
	free(bad);

	/* A rename that fails (onto a directory) leaves no temporary file. */
	bad = xasprintf("%s/adir", sub);
	mkdir(bad, 0755);
	rc = save_atomic(bad, "x", 1, &cause);
	check(rc == -1 && cause && strstr(cause, bad) && count_entries(sub) == 2,
	      "save: a failed rename cleans up its temp file (%s)", cause ? cause : "no cause");
	rmdir(bad);
	free(cause);
	free(bad);
	free(text);
	free(path);
	free(sub);
	session_free(s);
}

/* Parses text expecting failure: NULL, a "t.bts:LINE: " prefix with the
 * line wanted (0: any), and want somewhere in the message. */
static void expect_fail_n(const char *text, size_t len, long line, const char *want,
			  const char *what)
{
	char *cause = NULL, *end;
	eng_session *s = session_parse(text, len, SRC, &cause);
	long got = -1;
	int prefix = 0;

	if (cause && strncmp(cause, SRC ":", strlen(SRC ":")) == 0) {
		got = strtol(cause + strlen(SRC ":"), &end, 10);
		prefix = end != cause + strlen(SRC ":") && strncmp(end, ": ", 2) == 0;
	}
	check(!s && prefix && (line == 0 || got == line) && strstr(cause, want),
	      "bad file, %s: \"%s\"", what, cause ? cause : "(parsed)");
	free(cause);
	session_free(s);
}

static void expect_fail(const char *text, long line, const char *want, const char *what)
{
	expect_fail_n(text, strlen(text), line, want, what);
}

static void expect_ok(const char *text, const char *what)
{
	char *cause = NULL;
	eng_session *s = session_parse(text, strlen(text), SRC, &cause);

	check(s != NULL, "%s (%s)", what, cause ? cause : "ok");
	free(cause);
	session_free(s);
}

#define HEAD "benchtop-session 1.0\nlab free\nseed 1\ntime 10.000\n"

static void test_truncated(void)
{
	eng_session *s = sample_session();
	char *text = format_text(s), *cut;
	size_t len = strlen(text), bad_prefix = 0, failed = 0;

	/* In the middle of the 500-row trace of reading 2. */
	cut = strstr(text, "\n12.5 ");
	cut = cut ? cut : text + len / 2;
	expect_fail_n(text, (size_t)(cut - text) + 1, 0, "file ends inside reading 2: trace paper",
		      "cut mid-trace");
	/* Just before the last reading's end. */
	cut = strstr(text, "\nend\nend-of-session ");
	expect_fail_n(text, cut ? (size_t)(cut - text) + 1 : 0, 0,
		      "file ends inside reading 3 (no 'end' line)", "cut before end");
	/* Before the time line: nothing but the header. */
	cut = strstr(text, "time ");
	expect_fail_n(text, (size_t)(cut - text), 5, "no 'time' line", "cut before time");
	/* Every 97th cut: each must fail cleanly or parse, never crash. */
	for (size_t n = 0; n < len; n += 97) {
		char *cause = NULL;
		eng_session *p = session_parse(text, n, SRC, &cause);

		if (!p) {
			failed++;
			bad_prefix += strncmp(cause, SRC ":", strlen(SRC ":")) != 0;
		}
		free(cause);
		session_free(p);
	}
	check(failed > 0 && bad_prefix == 0, "cut at every 97th byte: %zu failures, all with file:line",
	      failed);
	free(text);
	session_free(s);
}

static void test_junk(void)
{
	char junk[4096], *text;
	unsigned int x = 12345;

	for (size_t i = 0; i < sizeof junk; i++) {
		x = x * 1103515245u + 12345u;
		junk[i] = (char)(x >> 16);
	}
	junk[10] = '\0';
	expect_fail_n(junk, sizeof junk, 0, "not a benchtop session file", "random bytes with NUL");
	memcpy(junk, "\x7f" "ELF\x02\x01\x01", 7);
	expect_fail_n(junk, sizeof junk, 1, "not a benchtop session file", "an ELF header");
	text = xasprintf(HEAD "reading 1 1.000 \"x\"\nnum a 1\n");
	memcpy(junk, text, strlen(text));
	junk[strlen(text) + 3] = '\0';
	expect_fail_n(junk, sizeof junk, 7, "NUL byte", "good header then binary");
	free(text);
	expect_fail("hello world\n", 1, "not a benchtop session file", "a text file");
	expect_fail("# only a comment\n\n", 2, "not a benchtop session file", "only comments");
	expect_fail("", 1, "empty file", "empty file");
	expect_fail(HEAD "log 1.000 set K \x01\n", 5, "control character", "control character");
	expect_fail(HEAD "12 13\n", 5, "not a key word", "a line that starts with a number");
	expect_fail(HEAD "reading 1 1.000 \"open\nend\n", 5, "unterminated", "unterminated quote");
	expect_fail(HEAD "reading 1 1.000 \"a\\q\"\nend\n", 5, "escape", "unknown escape");
}

static void test_header(void)
{
	char *cause = NULL;
	const lab_ops *coming;

	expect_fail("benchtop-session 2.0\nlab free\n", 1, "this build of benchtop reads format 1.x only",
		    "major version 2.0");
	expect_fail("benchtop-session 2.0\n", 1, "2.0", "the message names the file's version");
	expect_fail("benchtop-session one\n", 1, "MAJOR.MINOR", "version not a number");
	expect_ok("benchtop-session 1.7\nlab free\nseed 1\ntime 0\nend-of-session\n",
		  "minor version 1.7 opens");
	expect_fail("benchtop-session 1.0\nlab nosuch\n", 2, "no bench called 'nosuch'", "unknown lab");
	coming = coming_lab();
	if (coming) {
		char *text = xasprintf("benchtop-session 1.0\nlab %s\n", coming->id);
		char *want = xasprintf("%s bench is coming", coming->id);

		expect_fail(text, 2, want, "a coming lab");
		free(text);
		free(want);
	}
	expect_fail("benchtop-session 1.0\nseed 1\nlab free\n", 2, "before the 'lab' line",
		    "seed before lab");
	expect_fail("benchtop-session 1.0\nlab free\ntime 1\n", 3, "no 'seed' line", "no seed");
	expect_fail("benchtop-session 1.0\nlab free\nlab free\n", 3, "second 'lab'", "two labs");
	expect_fail(HEAD "seed 2\n", 5, "second 'seed'", "two seeds");
	expect_fail("benchtop-session 1.0\nlab free\nseed -1\n", 3, "whole number", "negative seed");
	expect_fail(HEAD "initial K 1\n", 5, "out of range", "parameter out of range");
	expect_fail(HEAD "initial K 2000 3000\n", 5, "too many words", "extra word on a known line");
	expect_fail(HEAD "initial Q 1\n", 5, "no parameter 'Q'", "unknown parameter");
	expect_fail(HEAD "initial noise 2\n", 5, "switch", "switch out of range");
	expect_fail(HEAD "initial K 3000\ninitial K 3000\n", 6, "twice", "parameter twice");
	expect_fail(HEAD "initial K nan\n", 5, "K", "parameter nan");
	expect_fail("benchtop-session 1.0\nlab free\nseed 1\ntime inf\n", 4, "finite", "time inf");
	expect_fail("benchtop-session 1.0\nlab free\nseed 1\ntime -1\n", 4, "from 0", "negative time");
	expect_fail(HEAD "reading 1 1.000 \"x\"\nnum a nan\nend\n", 6, "finite", "field nan");
	expect_fail(HEAD "reading 1 1.000 \"x\"\nnum a -inf\nend\n", 6, "finite", "field -inf");
	expect_fail(HEAD "reading 1 1.000 \"x\"\nnum a 1e999\nend\n", 6, "finite", "field overflow");
	expect_fail(HEAD "reading 1 1.000 \"x\"\ntrace t 2 1 a b\n1 nan\nend\n", 7, "finite",
		    "trace nan");
	session_free(session_load("/nonexistent/dir/file.bts", &cause));
	check(cause && strstr(cause, "/nonexistent/dir/file.bts") && strstr(cause, "No such file"),
	      "missing file: names the path (%s)", cause ? cause : "no cause");
	free(cause);
}

static void test_body(void)
{
	expect_fail(HEAD "log 2.000 set M 1\nlog 1.000 record\n", 6, "before the entry above",
		    "log goes back");
	expect_fail(HEAD "log 11.000 record\n", 5, "after the session's time", "log after time");
	expect_fail(HEAD "log 1.000\n", 5, "no command", "log without a command");
	expect_fail("benchtop-session 1.0\nlab free\nseed 1\nlog 1 a\n", 4, "before the 'time'",
		    "log before time");
	expect_fail(HEAD "reading 1 11.000 \"x\"\nend\n", 5, "after the session's time",
		    "reading after time");
	expect_fail(HEAD "reading 2 1.000 \"x\"\nend\n", 5, "reading 1 was due", "reading misnumbered");
	expect_fail(HEAD "num a 1\n", 5, "outside a reading", "num outside a reading");
	expect_fail(HEAD "end\n", 5, "outside a reading", "end outside a reading");
	expect_fail(HEAD "reading 1 1.000 \"x\"\nreading 2 1.000 \"y\"\n", 6, "no 'end'",
		    "reading not closed");
	expect_fail(HEAD "reading 1 1.000 \"x\"\nnum a 1\nnum a 2\nend\n", 7, "twice",
		    "field twice");
	expect_fail(HEAD "reading 1 1.000 \"x\"\ntrace t 2 2 a b\n1 2\n3\nend\n", 8,
		    "is short: 2 numbers are due, 1 given", "trace row short");
	expect_fail(HEAD "reading 1 1.000 \"x\"\ntrace t 2 1 a b\n1 2 3\nend\n", 7,
		    "more than 2 numbers", "trace row long");
	expect_fail(HEAD "reading 1 1.000 \"x\"\ntrace t 2 1 a b\n1 2\n3 4\nend\n", 8,
		    "more rows than its 'trace' line says", "more rows than promised");
	expect_fail(HEAD "reading 1 1.000 \"x\"\ntrace t 3 1 a b\n", 6, "names 2", "too few columns");
	expect_fail(HEAD "reading 1 1.000 \"x\"\ntrace t 0 0\n", 6, "at least one", "zero columns");
	expect_fail(HEAD "reading 1 1.000 \"x\"\ntrace t 1 99999999999 a\n1\n", 7,
		    "trace t has 1 of 99999999999 rows", "huge promised row count, truncated");
	expect_ok("# a comment\n\n" HEAD "future-key 1 2 3\nreading 1 1.000 \"x\"\n"
		  "colour blue\n  # indented comment\nnum a 1\nend\n",
		  "unknown keys at top level and in a reading are skipped");
	expect_ok("benchtop-session 1.0\r\nlab free\r\nseed 1\r\ntime 1\r\n", "CRLF line ends");
}

/* The file as it is on disk once the end-of-session line is taken off, and
 * that line: for tests that build files of their own. */
static char *without_end(const char *text, char **end_line)
{
	const char *e = strstr(text, "end-of-session ");

	*end_line = xstrdup(e ? e : "");
	return xasprintf("%.*s", e ? (int)(e - text) : (int)strlen(text), text);
}

static void test_end_marker(void)
{
	eng_session *s = sample_session();
	char *text = format_text(s), *body, *end, *t2;
	unsigned int want = 0;

	body = without_end(text, &end);
	check(sscanf(end, "end-of-session crc32 %8x\n", &want) == 1 &&
		      want == crc32_z(0, (const Bytef *)body, strlen(body)) &&
		      strlen(end) == strlen("end-of-session crc32 12345678\n") &&
		      strcmp(body + strlen(body) - 4, "end\n") == 0,
	      "the last line is end-of-session with the CRC-32 of all above it: %s", end);
	check(strncmp(text, "# benchtop session", 18) == 0 && strstr(text, "\nbenchtop-session 1.1\n"),
	      "the file says format 1.1");

	/* A changed byte anywhere above it is caught, at the last line. */
	t2 = xstrdup(text);
	*strstr(t2, "tip_mm 0.1234") = 'T';
	expect_fail(t2, 0, "the checksum is", "one byte changed");
	free(t2);
	t2 = xstrdup(text);
	strstr(t2, "end-of-session crc32 ")[strlen("end-of-session crc32 ")] ^= 1;
	expect_fail(t2, 0, "changed or damaged", "the checksum changed");
	free(t2);
	/* Without its checksum, for a file edited by hand, it still opens. */
	t2 = xasprintf("%s# an edit\nend-of-session\n", body);
	expect_ok(t2, "end-of-session alone (a file edited by hand) opens");
	free(t2);
	t2 = xasprintf("%send-of-session crc32\n", body);
	expect_fail(t2, 0, "8 hexadecimal digits", "a checksum line without its number");
	free(t2);
	t2 = xasprintf("%send-of-session crc32 %08x extra\n", body, want);
	expect_fail(t2, 0, "8 hexadecimal digits", "a checksum line with more after it");
	free(t2);
	t2 = xasprintf("%send-of-session crc32 0x%06x\n", body, want & 0xffffff);
	expect_fail(t2, 0, "8 hexadecimal digits", "a checksum spelt 0x...");
	free(t2);
	/* Nothing but blank lines after it. */
	t2 = xasprintf("%s\n  \n", text);
	expect_ok(t2, "blank lines after end-of-session");
	free(t2);
	t2 = xasprintf("%s# more\n", text);
	expect_fail(t2, 0, "text after the 'end-of-session' line", "a comment after the end");
	free(t2);
	t2 = xasprintf("%s%s", text, text);
	expect_fail(t2, 0, "text after the 'end-of-session' line", "two files one after the other");
	free(t2);
	/* A CRLF editor changes no line, so no checksum either. */
	{
		strbuf crlf;

		sb_init(&crlf);
		for (const char *p = text; *p; p++) {
			if (*p == '\n')
				sb_addc(&crlf, '\r');
			sb_addc(&crlf, *p);
		}
		expect_ok(crlf.s, "the file with CRLF line ends opens");
		sb_free(&crlf);
	}
	/* 1.1 needs its last line; 1.0, which had none, does not. */
	expect_fail("benchtop-session 1.1\nlab free\nseed 1\ntime 0\n", 4,
		    "without its 'end-of-session' line: it was cut short", "1.1 without its end");
	expect_ok("benchtop-session 1.0\nlab free\nseed 1\ntime 0\n", "1.0 without an end opens");
	t2 = xstrdup("benchtop-session 1.0\nlab free\nseed 1\ntime 0\nend-of-session crc32 00000000\n");
	expect_fail(t2, 5, "the checksum is", "1.0 with a wrong checksum");
	free(t2);
	expect_fail("benchtop-session 1.1\nlab free\nseed 1\ntime 1\nreading 1 0 \"x\"\nend-of-session\n",
		    6, "reading 1 has no 'end' before this 'end-of-session' line", "the end inside a reading");
	expect_fail("benchtop-session 1.1\nlab free\nseed 1\nlog 0 record", 4,
		    "stops in the middle of this line", "1.1 that stops in a line");
	free(body);
	free(end);
	free(text);
	session_free(s);
}

/* A real session, as the bench writes it. */
static char *bench_text(const char *lab, const char *script)
{
	char *cause = NULL, *text = NULL;
	eng_bench *b = bench_new(lab_find(lab), 5, &cause);
	strbuf out;

	sb_init(&out);
	if (b && bench_run_text(b, "cut", script, strlen(script), 1, &out, &cause) == 0) {
		sb_clear(&out);
		session_format(b->sess, &out);
		text = sb_take(&out);
	} else {
		check(0, "a real session to cut: %s", cause ? cause : "?");
	}
	sb_free(&out);
	free(cause);
	bench_free(b);
	return text;
}

/* Every cut of text that step picks must be refused with file:line, or load
 * and write back the whole file: never load as something else. */
static void cut_all(const char *what, const char *text, int every_line, size_t step)
{
	size_t len = strlen(text), tried = 0, refused = 0, whole = 0, other = 0, bad_msg = 0;
	long first_other = -1;

	for (size_t n = 0; n <= len; n++) {
		char *cause = NULL;
		eng_session *p;

		if (!(n % step == 0 || n == len || n + 1 == len ||
		      (every_line && ((n && text[n - 1] == '\n') || text[n] == '\n'))))
			continue;
		tried++;
		p = session_parse(text, n, SRC, &cause);
		if (!p) {
			refused++;
			bad_msg += strncmp(cause, SRC ":", strlen(SRC ":")) != 0;
		} else {
			char *again = format_text(p);

			if (strcmp(again, text) == 0) {
				whole++;
			} else {
				other++;
				if (first_other < 0)
					first_other = (long)n;
			}
			free(again);
		}
		free(cause);
		session_free(p);
	}
	check(other == 0 && bad_msg == 0 && whole >= 1 && refused + whole == tried,
	      "%s, %zu bytes, cut at %zu points: %zu refused with file:line, %zu load whole, %zu load "
	      "as something else (the first at byte %ld)",
	      what, len, tried, refused, whole, other, first_other);
}

static void test_every_cut(void)
{
	char *small = bench_text("free", "hang 1; record; hang 0; release 5; wait 0.2; record");
	char *big = bench_text("free", "hang 1; record; hang 2; record; hang 0; set M 0.4; "
				       "release 15; wait 1.5; record \"with M\"");
	char *forced = bench_text("forced", "start; set speed 600; wait 5; record; strobe on; "
					    "set oil tellus; wait 1; record");
	char *gear = bench_text("gear", "start; trim 800; record; stop; set variac 0; wait 20; "
					"couple; lock 1; start; trim 900; record");

	if (small)
		cut_all("a free session", small, 1, 1);
	if (forced)
		cut_all("a forced session", forced, 1, 1);
	if (gear)
		cut_all("a gear session", gear, 1, 1);
	if (big)
		cut_all("a free session with more trace, at every line's ends and every 29th byte",
			big, 1, 29);
	free(small);
	free(big);
	free(forced);
	free(gear);
}

static void test_log_refused(void)
{
	static const char *const bad[] = {
		"save /tmp/benchtop-test-pwned", "analyze", "quit", "seed 4", "wait 1",
		"frobnicate", "set M 1; save x", "record # comment", "release \"15",
	};

	for (size_t i = 0; i < sizeof bad / sizeof *bad; i++) {
		char *text = xasprintf(HEAD "log 1.000 set M 1\nlog 2.000 %s\n", bad[i]);
		char *what = xasprintf("a log holding '%s'", bad[i]);

		expect_fail(text, 6, "log entry '", what);
		free(what);
		free(text);
	}
	{
		char *text = xasprintf(HEAD "log 1.000 set M 1; save x\n");
		char *cause = NULL;

		session_free(session_parse(text, strlen(text), SRC, &cause));
		check(cause && strstr(cause, "one command"),
		      "a second command after ';' is named as such (%s)", cause ? cause : "read");
		free(cause);
		free(text);
	}
	expect_ok(HEAD "log 1.000 set M 1\nlog 1.000 release 15\nlog 2.000 record \"a; b\"\n",
		  "a log of set, an action and record opens");
}

static void test_huge_line(void)
{
	size_t n = 2u << 20;
	char *text = xmalloc(n + 64);
	char *path = path_in("huge.bts"), *cause = NULL;
	int fd;

	strcpy(text, HEAD "log 1.000 ");
	memset(text + strlen(text), 'x', n);
	text[n] = '\0';
	expect_fail(text, 5, "line too long", "a 2 MiB line");
	free(text);

	/* Over 256 MiB: a sparse file costs nothing on disk. */
	fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
	check(fd >= 0 && ftruncate(fd, (off_t)257 << 20) == 0, "made a 257 MiB sparse file");
	if (fd >= 0)
		close(fd);
	session_free(session_load(path, &cause));
	check(cause && strstr(cause, path) && strstr(cause, "too big"),
	      "file over 256 MiB refused, naming the path (%s)", cause ? cause : "no cause");
	free(cause);
	unlink(path);
	free(path);
}

static long count_lines(const char *path)
{
	FILE *f = fopen(path, "r");
	long n = 0;
	int c;

	if (!f)
		return -1;
	while ((c = getc(f)) != EOF)
		n += c == '\n';
	fclose(f);
	return n;
}

static char *first_line(const char *path)
{
	FILE *f = fopen(path, "r");
	char buf[512] = "";

	if (f) {
		if (!fgets(buf, sizeof buf, f))
			buf[0] = '\0';
		fclose(f);
	}
	buf[strcspn(buf, "\n")] = '\0';
	return xstrdup(buf);
}

static void test_export(void)
{
	eng_session *s = sample_session();
	char *dir = path_in("export/deeper"), *cause = NULL, *p, *head;
	strbuf out;

	sb_init(&out);
	check(export_csv(s, dir, &out, &cause) == 0, "export: succeeds (%s)", cause ? cause : "ok");
	p = xasprintf("%s/readings.csv", dir);
	head = first_line(p);
	check(strcmp(head, "n,t_s,label,tip_mm,K,oil,release_mm,note,empty,load_kg") == 0,
	      "export: readings.csv header of every field in first-seen order: %s", head);
	check(count_lines(p) == 4, "export: readings.csv has a header and 3 rows (%ld lines)",
	      count_lines(p));
	check(strstr(out.s, "wrote ") && strstr(out.s, p), "export: names readings.csv in out");
	free(head);
	free(p);
	p = xasprintf("%s/reading-2-paper.csv", dir);
	head = first_line(p);
	check(strcmp(head, "x_mm,y_mm") == 0, "export: trace header: %s", head);
	check(count_lines(p) == 501, "export: trace has a header and 500 rows (%ld lines)",
	      count_lines(p));
	free(head);
	free(p);
	p = xasprintf("%s/reading-2-scope.csv", dir);
	check(count_lines(p) == 3, "export: three-column trace file");
	free(p);
	/* readings.csv plus three traces of reading 2. */
	check(count_entries(dir) == 4, "export: 4 files written (%d)", count_entries(dir));
	{
		FILE *f;
		char line[512] = "";

		p = xasprintf("%s/readings.csv", dir);
		f = fopen(p, "r");
		if (f) {
			for (int i = 0; i < 2 && fgets(line, sizeof line, f); i++)
				;
			fclose(f);
		}
		check(strcmp(line, "1,1.000,\"with M, 1.5 kg\",0.1234,3000,tellus 37,,,,\n") == 0,
		      "export: a row quotes a label with a comma, leaves absent fields empty: %s",
		      line);
		free(p);
	}
	sb_free(&out);
	free(dir);
	session_free(s);
}

static void test_autosave(void)
{
	char *xdg = path_in("xdg"), *home = path_in("home"), *want, *got, *cause = NULL;
	char *aside, *aside2;
	struct stat st;
	FILE *f;

	setenv("XDG_DATA_HOME", xdg, 1);
	setenv("HOME", home, 1);
	got = data_dir(&cause);
	want = xasprintf("%s/benchtop", xdg);
	check(got && strcmp(got, want) == 0 && stat(want, &st) == 0 && S_ISDIR(st.st_mode),
	      "autosave: data_dir honours XDG_DATA_HOME and makes it: %s", got ? got : cause);
	free(got);
	free(want);
	got = autosave_path("free", &cause);
	want = xasprintf("%s/benchtop/autosave-free.bts", xdg);
	check(got && strcmp(got, want) == 0, "autosave: path is %s", got ? got : cause);
	free(want);

	setenv("XDG_DATA_HOME", "relative/dir", 1);
	free(cause);
	cause = NULL;
	want = xasprintf("%s/.local/share/benchtop", home);
	{
		char *d = data_dir(&cause);

		check(d && strcmp(d, want) == 0, "autosave: a relative XDG_DATA_HOME is ignored: %s",
		      d ? d : cause);
		free(d);
	}
	free(want);
	setenv("XDG_DATA_HOME", xdg, 1);

	f = got ? fopen(got, "w") : NULL;
	if (f) {
		fputs("one\n", f);
		fclose(f);
	}
	aside = autosave_set_aside("free", &cause);
	check(aside && strstr(aside, "/autosave-free-") && stat(aside, &st) == 0 &&
		      stat(got, &st) != 0,
	      "autosave: set aside moves it to %s", aside ? aside : cause);
	f = fopen(got, "w");
	if (f) {
		fputs("two\n", f);
		fclose(f);
	}
	aside2 = autosave_set_aside("free", &cause);
	check(aside && aside2 && strcmp(aside, aside2) != 0 && stat(aside, &st) == 0 &&
		      stat(aside2, &st) == 0,
	      "autosave: a second set-aside does not overwrite the first: %s",
	      aside2 ? aside2 : cause);
	free(cause);
	cause = NULL;
	free(aside2);
	aside2 = autosave_set_aside("free", &cause);
	check(!aside2 && cause && strstr(cause, "no autosave"),
	      "autosave: nothing to set aside is an error (%s)", cause ? cause : "no cause");
	free(cause);
	free(aside);
	free(got);
	free(xdg);
	free(home);
}

int main(void)
{
	char *cmd;

	if (!mkdtemp(tmpdir)) {
		perror("mkdtemp");
		return 1;
	}
	test_round_trip();
	test_nonfinite_written();
	test_save_load();
	test_truncated();
	test_junk();
	test_header();
	test_body();
	test_end_marker();
	test_every_cut();
	test_log_refused();
	test_huge_line();
	test_export();
	test_autosave();
	cmd = xasprintf("rm -rf '%s'", tmpdir);
	if (system(cmd) != 0)
		fprintf(stderr, "could not remove %s\n", tmpdir);
	free(cmd);
	return check_done();
}
