/*
 * saves/autosave.c - the data directory and the autosave files in it. See
 * autosave.h.
 */
#include "autosave.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "../engine/util.h"

/* The XDG base directory spec asks for 0700 on base directories it has to
 * create; benchtop's own directory is an ordinary one. */
#define BASE_MODE 0700
#define DIR_MODE 0755
/* More set-aside autosaves in one second than this is a runaway loop. */
#define MAX_SUFFIX 1000

static int make_dir(const char *path, mode_t mode, char **cause)
{
	struct stat st;

	if (mkdir(path, mode) == 0)
		return 0;
	if (errno == EEXIST && stat(path, &st) == 0 && S_ISDIR(st.st_mode))
		return 0;
	if (errno == EEXIST)
		*cause = xasprintf("cannot create directory %s: a file is in the way", path);
	else
		*cause = xasprintf("cannot create directory %s: %s", path, strerror(errno));
	return -1;
}

/* mkdir -p: every missing parent with parent_mode, the last with mode. */
static int make_dirs(const char *path, mode_t parent_mode, mode_t mode, char **cause)
{
	char *p = xstrdup(path);
	int rc = 0;

	for (char *s = strchr(p + 1, '/'); s && rc == 0; s = strchr(s + 1, '/')) {
		if (s[-1] == '/')
			continue;
		*s = '\0';
		rc = make_dir(p, parent_mode, cause);
		*s = '/';
	}
	if (rc == 0)
		rc = make_dir(p, mode, cause);
	free(p);
	return rc;
}

char *data_dir(char **cause)
{
	const char *xdg = getenv("XDG_DATA_HOME"), *home = getenv("HOME");
	char *dir;

	/* The spec says a relative XDG_DATA_HOME is invalid and to be ignored. */
	if (xdg && xdg[0] == '/')
		dir = xasprintf("%s/benchtop", xdg);
	else if (home && home[0] == '/')
		dir = xasprintf("%s/.local/share/benchtop", home);
	else {
		*cause = xstrdup("no data directory: set HOME or XDG_DATA_HOME to an absolute path");
		return NULL;
	}
	if (make_dirs(dir, BASE_MODE, DIR_MODE, cause)) {
		free(dir);
		return NULL;
	}
	return dir;
}

char *autosave_path(const char *lab_id, char **cause)
{
	char *dir, *path;

	/* Lab ids come from the lab table, but a '/' here would write outside
	 * the directory, so it is worth the check. */
	if (!*lab_id || strchr(lab_id, '/')) {
		*cause = xasprintf("'%s' is not a bench id", lab_id);
		return NULL;
	}
	if (!(dir = data_dir(cause)))
		return NULL;
	path = xasprintf("%s/autosave-%s.bts", dir, lab_id);
	free(dir);
	return path;
}

static int exists(const char *path)
{
	struct stat st;

	return lstat(path, &st) == 0 || errno != ENOENT;
}

char *autosave_set_aside(const char *lab_id, char **cause)
{
	char *path = autosave_path(lab_id, cause), *base, *to = NULL;
	char stamp[32];
	time_t now = time(NULL);
	struct tm tm;

	if (!path)
		return NULL;
	if (!exists(path)) {
		*cause = xasprintf("no autosave to set aside: %s: %s", path, strerror(ENOENT));
		free(path);
		return NULL;
	}
	localtime_r(&now, &tm);
	strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
	base = xasprintf("%.*s-%s", (int)(strlen(path) - strlen(".bts")), path, stamp);
	/* rename() would replace a file set aside earlier in the same second;
	 * the check before it is racy only against another benchtop of the
	 * same user doing the same thing in the same second. */
	for (int n = 1; n <= MAX_SUFFIX; n++) {
		to = n == 1 ? xasprintf("%s.bts", base) : xasprintf("%s-%d.bts", base, n);
		if (!exists(to))
			break;
		free(to);
		to = NULL;
	}
	if (!to)
		*cause = xasprintf("cannot set %s aside: too many set-aside copies", path);
	else if (rename(path, to)) {
		*cause = xasprintf("cannot move %s to %s: %s", path, to, strerror(errno));
		free(to);
		to = NULL;
	}
	free(base);
	free(path);
	return to;
}
