/*
 * tests/unit/test_cmd.c - the command language's lexical rules and the
 * behaviour of its generic commands, on the free bench.
 */
#include <gsl/gsl_errno.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/lab.h"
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

/* The table: every entry's word counts checked by the parser, with the one
 * message, and nothing changed; help and the log read the same entries. */
static void test_table(void)
{
	char *cause = NULL, *o;
	const lab_ops *lab = lab_find("free");
	eng_bench *b = bench_new(lab, 1, &cause);
	strbuf help;
	int rc;

	sb_init(&help);
	bench_help(lab, NULL, &help);
	for (size_t i = 0; i < bench_ncmds; i++) {
		const bench_cmd *c = &bench_cmds[i];
		char *want = xasprintf("usage: %s%s%s - %s", c->name, *c->usage ? " " : "", c->usage,
				       c->help);
		char *line = NULL;

		if (c->min_args > 0) {
			strbuf st;

			sb_init(&st);
			sb_add(&st, c->name);
			for (int k = 1; k < c->min_args; k++)
				sb_add(&st, " 1");
			o = exec(b, st.s, &rc);
			check(rc == -1 && strcmp(o, want) == 0, "'%s' (too few words): %s", st.s, o);
			free(o);
			sb_free(&st);
		}
		if (c->max_args != BENCH_ANY_ARGS) {
			strbuf st;

			sb_init(&st);
			sb_add(&st, c->name);
			for (int k = 0; k <= c->max_args; k++)
				sb_add(&st, " 1");
			o = exec(b, st.s, &rc);
			check(rc == -1 && strcmp(o, want) == 0, "'%s' (too many words): %s", st.s, o);
			free(o);
			sb_free(&st);
		}
		line = xasprintf("  %-9s %-22s %s", c->name, c->usage, c->help);
		check(strstr(help.s, line) != NULL, "help lists %s with its usage and help", c->name);
		free(line);
		if (c->alias)
			check(bench_cmd_find(c->alias) == c, "%s is %s", c->alias, c->name);
		if (!(c->flags & BENCH_CMD_LOGGED)) {
			check(bench_log_allowed(lab, c->name, &cause) == -1,
			      "%s, which is not logged, may not stand in a log", c->name);
			free(cause);
			cause = NULL;
		}
		free(want);
	}
	check(b->sess->nlog == 0 && b->sess->tick == 0 && !b->quit && b->sess->seed == 1,
	      "a command refused for its words changed nothing (%zu logged, t=%ld, quit %d)",
	      b->sess->nlog, b->sess->tick, b->quit);
	o = exec(b, "analyse --xml", &rc);
	check(rc == -1 && strncmp(o, "usage: analyse [--json] - ", 26) == 0,
	      "a word a command does not take is the same message: %s", o);
	free(o);
	o = exec(b, "release", &rc);
	check(rc == -1 && strncmp(o, "usage: release MM - ", 20) == 0,
	      "and so is a bench's action with too few: %s", o);
	free(o);
	sb_free(&help);
	bench_free(b);
}

/* wait and at keep to the day a session holds on the screen's clock as on
 * a script's: the screen took the wait and stopped the clock when the day
 * ran out. */
static void test_wait_limit(void)
{
	char *cause = NULL, *virt, *real;
	eng_bench *b = bench_new(lab_find("free"), 1, &cause);
	int rc;

	free(exec(b, "wait 1", &rc));
	virt = exec(b, "wait 86400", &rc);
	check(rc == -1 && strstr(virt, "at most 86400 s"), "a script refuses wait 86400 at t=1 s: %s",
	      virt);
	b->clock = BENCH_REALTIME;
	real = exec(b, "wait 86400", &rc);
	check(rc == -1 && strcmp(real, virt) == 0 && b->hold == 0,
	      "the screen's clock refuses it in the same words, holding nothing: %s", real);
	free(real);
	real = exec(b, "at 86401", &rc);
	check(rc == -1 && strcmp(real, virt) == 0, "and at 86401 alike: %s", real);
	free(real);
	free(virt);
	free(exec(b, "wait 86399", &rc));
	check(rc == 0 && b->hold == 86400000, "a wait to the day's end is taken (hold %ld)", b->hold);
	bench_free(b);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_lexing();
	test_commands();
	test_long_line();
	test_table();
	test_wait_limit();
	return check_done();
}
