/*
 * tests/unit/test_cmd.c - the command language's lexical rules and the
 * behaviour of its generic commands, on the free bench.
 */
#include <gsl/gsl_errno.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/bench.h"
#include "check.h"
#include "coming_lab.h"

static int split_is(const char *line, const char *const *want, size_t nwant)
{
	char **st;
	size_t n = cmd_split(line, &st);
	int ok = n == nwant;

	for (size_t i = 0; i < n; i++) {
		if (ok && strcmp(st[i], want[i]) != 0)
			ok = 0;
		free(st[i]);
	}
	free(st);
	return ok;
}

static int words_are(const char *stmt, const char *const *want, int nwant)
{
	char **w;
	int n = cmd_words(stmt, &w), ok = n == nwant;

	for (int i = 0; i < n && ok; i++)
		ok = strcmp(w[i], want[i]) == 0;
	if (n > 0)
		cmd_free_words(n, w);
	return ok;
}

static void test_lexing(void)
{
	check(split_is("set K 2000; set M 0.4", (const char *const[]){ "set K 2000", "set M 0.4" }, 2),
	      "';' separates statements");
	check(split_is("  wait 3   # then look", (const char *const[]){ "wait 3" }, 1),
	      "'#' starts a comment, blanks are trimmed");
	check(split_is("record \"a; b # c\"; wait 1",
		       (const char *const[]){ "record \"a; b # c\"", "wait 1" }, 2),
	      "quotes protect ';' and '#'");
	check(split_is(";;  ; # nothing", NULL, 0), "empty statements vanish");
	check(split_is("a\nb", (const char *const[]){ "a", "b" }, 2), "a newline ends a statement");
	check(words_are("record  \"M = 0.4 kg\"  x", (const char *const[]){ "record", "M = 0.4 kg", "x" },
			3),
	      "quotes group words");
	check(words_are("record \"say \\\"hi\\\"\"", (const char *const[]){ "record", "say \"hi\"" }, 2),
	      "backslash escapes a quote inside quotes");
	check(words_are("record \"\"", (const char *const[]){ "record", "" }, 2),
	      "an empty quoted word is a word");
	{
		char **w;

		check(cmd_words("record \"open", &w) == -1, "an unclosed quote is an error");
	}
}

static char *exec(eng_bench *b, const char *stmt, int *rc)
{
	strbuf out;
	char *err = NULL;

	sb_init(&out);
	*rc = bench_exec(b, stmt, &out, &err);
	if (*rc) {
		sb_free(&out);
		return err;
	}
	free(err);
	return sb_take(&out);
}

static void test_commands(void)
{
	char *cause = NULL, *o;
	eng_bench *b = bench_new(lab_find("free"), 1, &cause);
	const lab_ops *coming;
	int rc;

	o = exec(b, "params", &rc);
	check(rc == 0 && strstr(o, "K") && strstr(o, "200..20000") && strstr(o, "N/m") &&
		      strstr(o, "spring stiffness"),
	      "params lists name, value, unit, range and help");
	free(o);
	o = exec(b, "wait 2.5", &rc);
	check(rc == 0 && b->sess->tick == 2500, "wait 2.5 moves the virtual clock 2500 ticks");
	free(o);
	o = exec(b, "at 4", &rc);
	check(rc == 0 && b->sess->tick == 4000, "at 4 waits until t = 4 s");
	free(o);
	o = exec(b, "at 1", &rc);
	check(rc == -1 && strstr(o, "already"), "at a time already past is refused: %s", o);
	free(o);
	o = exec(b, "seed 5", &rc);
	check(rc == -1 && strstr(o, "before anything"), "seed after time has moved is refused");
	free(o);
	o = exec(b, "record here", &rc);
	check(rc == 0 && strstr(o, "reading 1 \"here\" at t=4.000 s"), "record names its number, label "
								       "and time: %s",
	      o);
	free(o);
	o = exec(b, "readings", &rc);
	check(rc == 0 && strstr(o, "here") && strstr(o, "tip_mm="), "readings lists it");
	free(o);
	o = exec(b, "help", &rc);
	check(rc == 0 && strstr(o, "release") && strstr(o, "analyze"), "help lists generic and bench "
								       "commands");
	free(o);
	o = exec(b, "help K", &rc);
	check(rc == 0 && strstr(o, "200") && strstr(o, "default 2000"), "help K gives range and "
									"default");
	free(o);
	o = exec(b, "help sheet", &rc);
	check(rc == 0 && strstr(o, "PROCEDURE") && strstr(o, "ANALYSIS"), "help sheet shows the lab "
									  "sheet");
	free(o);
	o = exec(b, "analyze --xml", &rc);
	check(rc == -1 && strstr(o, "usage"), "analyze with a bad option is refused");
	free(o);
	check(b->sess->nlog == 1, "only the record was logged (%zu entries)", b->sess->nlog);
	o = exec(b, "quit", &rc);
	check(rc == 0 && b->quit, "quit sets the quit flag");
	free(o);
	bench_free(b);

	b = bench_new(lab_find("free"), 1, &cause);
	o = exec(b, "seed 9", &rc);
	check(rc == 0 && b->sess->seed == 9, "seed before anything happens reseeds");
	free(o);
	bench_free(b);
	coming = coming_lab();
	if (coming) {
		cause = NULL;
		check(bench_new(coming, 1, &cause) == NULL && cause && strstr(cause, "coming"),
		      "a bench that is not built yet (%s) says it is coming", coming->id);
		free(cause);
	}
}

static void test_long_line(void)
{
	char *cause = NULL, *o;
	eng_bench *b = bench_new(lab_find("free"), 1, &cause);
	size_t n = 4 << 20;
	char *line = malloc(n + 1);
	int rc;

	memset(line, 'x', n);
	line[n] = '\0';
	memcpy(line, "record ", 7);
	o = exec(b, line, &rc);
	/* The session file could not take it back: refused, nothing recorded. */
	check(rc == -1 && b->sess->nreadings == 0 && b->sess->nlog == 0,
	      "a 4 MiB label is refused without a crash, and nothing is recorded");
	free(o);
	memcpy(line, "set K ", 6);
	o = exec(b, line, &rc);
	check(rc == -1, "a 4 MiB value is refused");
	free(o);
	free(line);
	bench_free(b);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_lexing();
	test_commands();
	test_long_line();
	return check_done();
}
