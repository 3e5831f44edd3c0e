/*
 * saves/autosave.c - the data directory and the autosave files in it. See
 * autosave.h.
 */
#include "autosave.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "../engine/text.h"
#include "../engine/util.h"

/* The XDG base directory spec asks for 0700 on base directories it has to
 * create; benchtop's own directory is an ordinary one. */
#define BASE_MODE 0700
#define DIR_MODE 0755
/* More set-aside autosaves in one second than this is a runaway loop. */
#define MAX_SUFFIX 1000
/* Benchtops open on one bench at once, for one user: a class never gets
 * near it; past it a runaway script does. */
#define MAX_SLOTS 32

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

/* data_dir_set's directory, or NULL: the XDG one. */
static char *data_dir_override;

void data_dir_set(const char *dir)
{
	free(data_dir_override);
	data_dir_override = dir ? xstrdup(dir) : NULL;
}

char *data_dir(char **cause)
{
	const char *xdg = getenv("XDG_DATA_HOME"), *home = getenv("HOME");
	char *dir;

	/* The spec says a relative XDG_DATA_HOME is invalid and to be ignored. */
	if (data_dir_override)
		dir = xstrdup(data_dir_override);
	else if (xdg && xdg[0] == '/')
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
	char *path = autosave_path(lab_id, cause), *to;

	if (!path)
		return NULL;
	to = autosave_set_aside_path(path, cause);
	free(path);
	return to;
}

char *autosave_set_aside_path(const char *path, char **cause)
{
	char *base, *to = NULL;
	char stamp[32];
	time_t now = time(NULL);
	struct tm tm;

	if (!exists(path)) {
		*cause = xasprintf("no autosave to set aside: %s: %s", path, strerror(ENOENT));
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
	return to;
}

/* ------------------------------------------------------------ the lock */

/* Tries to take the lock file of one slot. 1: taken (*fd holds it); 0:
 * another process holds it (*holder is its pid, or 0 when unknown); -1:
 * this file system cannot lock, or the file cannot be opened (errno). */
static int try_lock(const char *lock_path, int *fd, long *holder)
{
	struct flock fl = { .l_type = F_WRLCK, .l_whence = SEEK_SET };

	*fd = open(lock_path, O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
	if (*fd < 0)
		return -1;
	if (fcntl(*fd, F_SETLK, &fl) == 0) {
		char pid[32];
		int n = snprintf(pid, sizeof pid, "%ld\n", (long)getpid());

		/* The pid is for people looking; the lock is what counts, so
		 * a failure to write it does not matter. */
		if (ftruncate(*fd, 0) == 0) {
			ssize_t w = write(*fd, pid, (size_t)n);

			(void)w;
		}
		return 1;
	}
	if (errno == EACCES || errno == EAGAIN) {
		struct flock who = { .l_type = F_WRLCK, .l_whence = SEEK_SET };

		*holder = fcntl(*fd, F_GETLK, &who) == 0 && who.l_type != F_UNLCK ? (long)who.l_pid : 0;
		close(*fd);
		*fd = -1;
		return 0;
	}
	{
		int err = errno;

		close(*fd);
		*fd = -1;
		errno = err;
	}
	return -1;
}

static const char *base_name(const char *path)
{
	const char *s = strrchr(path, '/');

	return s ? s + 1 : path;
}

int autosave_claim(const char *lab_id, autosave_slot *slot, char **note, char **cause)
{
	char *first, *dir;
	long holder = 0;

	slot->path = NULL;
	slot->fd = -1;
	slot->n = 0;
	*note = NULL;
	if (!(first = autosave_path(lab_id, cause)))
		return -1;
	dir = xasprintf("%.*s", (int)(base_name(first) - first - 1), first);
	for (int n = 1; n <= MAX_SLOTS; n++) {
		char *bts = n == 1 ? xstrdup(first) : xasprintf("%s/autosave-%s-%d.bts", dir, lab_id, n);
		char *lock = xasprintf("%.*s.lock", (int)(strlen(bts) - strlen(".bts")), bts);
		long who = 0;
		int got = try_lock(lock, &slot->fd, &who);

		free(lock);
		if (got == 0) {
			if (n == 1)
				holder = who;
			free(bts);
			continue;
		}
		slot->path = bts;
		slot->n = n;
		if (got < 0) {
			/* No locks here (some network file systems): autosave
			 * all the same, and say what is not guarded. */
			*note = xasprintf("the autosave cannot be locked (%s): another benchtop on %s "
					  "would share it",
					  strerror(errno), lab_id);
		} else if (n > 1) {
			char whom[48] = "another benchtop";

			/* Short enough for the screen's message line. */
			if (holder > 0)
				snprintf(whom, sizeof whom, "benchtop pid %ld", holder);
			*note = xasprintf("%s is also open in %s: autosaving to %s", lab_id, whom,
					  base_name(bts));
		}
		free(dir);
		free(first);
		return 0;
	}
	*cause = xasprintf("%s is open in %d other benchtops: no autosave slot is free", lab_id,
			   MAX_SLOTS);
	free(dir);
	free(first);
	return -1;
}

void autosave_release(autosave_slot *slot)
{
	/* Closing the lock file releases the lock; the file stays, empty of
	 * meaning, for the next benchtop to lock. */
	if (slot->fd >= 0)
		close(slot->fd);
	slot->fd = -1;
	free(slot->path);
	slot->path = NULL;
}

char *autosave_resume_note(const char *lab_id, const char *path, int shell)
{
	const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
	char *own = xasprintf("autosave-%s.bts", lab_id);
	strbuf b;

	sb_init(&b);
	sb_printf(&b, "benchtop: the %s session is saved in ", lab_id);
	sb_add_shell_word(&b, path);
	sb_add(&b, "\nbenchtop: to take it up again: ");
	/* --recover takes the bench's first slot; a session that autosaved
	 * to another (a second benchtop was open) is opened by its name. */
	if (strcmp(base, own) == 0) {
		sb_printf(&b, "benchtop %s--recover %s\n", shell ? "shell " : "", lab_id);
	} else {
		sb_add(&b, shell ? "benchtop shell " : "benchtop open ");
		sb_add_shell_word(&b, path);
		sb_addc(&b, '\n');
	}
	free(own);
	return sb_take(&b);
}
