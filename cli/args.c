/*
 * cli/args.c - what a user types on benchtop's command line and in its
 * commands: paths that start with ~, and usage errors that say what was
 * wrong before they show the usage.
 */
#include <limits.h>
#include <pwd.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../engine/util.h"
#include "../saves/session_file.h"
#include "cli.h"
#include "../tui/output.h"

/* The home directory of the user named by the n bytes at name, or of this
 * user when n is 0: $HOME first, as a shell does, then the password file. */
static const char *home_of(const char *name, size_t n)
{
	const struct passwd *pw;

	if (n == 0) {
		const char *home = getenv("HOME");

		if (home && home[0] == '/')
			return home;
		pw = getpwuid(getuid());
	} else {
		char user[256];

		if (n >= sizeof user)
			return NULL;
		memcpy(user, name, n);
		user[n] = '\0';
		pw = getpwnam(user);
	}
	return pw && pw->pw_dir && pw->pw_dir[0] == '/' ? pw->pw_dir : NULL;
}

char *cli_path(const char *typed)
{
	const char *rest, *home;
	size_t n;

	if (typed[0] != '~')
		return xstrdup(typed);
	/* ~ and ~/..., or ~user and ~user/...; a user who is not known is
	 * left as typed, as the shells do, and the open that follows names
	 * the path it could not find. */
	rest = strchr(typed, '/');
	n = rest ? (size_t)(rest - typed - 1) : strlen(typed + 1);
	home = home_of(typed + 1, n);
	if (!home)
		return xstrdup(typed);
	/* "/" as the home and "~/x" must give "/x", not "//x". */
	if (rest && strcmp(home, "/") == 0)
		return xstrdup(rest);
	return xasprintf("%s%s", home, rest ? rest : "");
}

eng_session *cli_load(const char *path)
{
	char *cause = NULL;
	eng_session *s = session_load(path, &cause);

	if (!s) {
		out_error("benchtop: %s\n", cause);
		free(cause);
	}
	return s;
}

int cli_save(const eng_session *s, const char *typed, char **cause)
{
	char *path = cli_path(typed);
	int rc = session_save(s, path, cause);

	free(path);
	return rc;
}

int cli_usage_error(const char *usage, const char *fmt, ...)
{
	va_list ap;
	char *why;

	va_start(ap, fmt);
	why = xvasprintf(fmt, ap);
	va_end(ap);
	out_error("benchtop: %s\n", why);
	free(why);
	fputs(usage, stderr);
	return EXIT_USAGE;
}

int cli_seed_arg(const char *usage, const char *who, int argc, char **argv, int *i,
		 unsigned long *seed)
{
	if (*i + 1 >= argc)
		return cli_usage_error(usage, "%s--seed needs a whole number from 0 to %ld", who,
				       ENG_SEED_MAX);
	if (parse_seed(argv[*i + 1], seed))
		return cli_usage_error(usage, "%s--seed needs a whole number from 0 to %ld, got '%s'",
				       who, ENG_SEED_MAX, argv[*i + 1]);
	++*i;
	return 0;
}
