/*
 * tui/kiosk.c - the kiosk's name prompt and its rules for saving. See
 * kiosk.h.
 *
 * The prompt is drawn by the screen, never echoed by the terminal: what
 * shows is only what the field holds, and the field holds only printable
 * ASCII. An escape, a control key or a byte past ASCII empties it (the
 * rest of the sequence or of the paste is thrown away with it, so that no
 * tail of "\e[31m" is taken for a name); so does a key past the longest
 * name, so that a paste too long is never taken cut short.
 */
#include "kiosk.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../saves/autosave.h"
#include "../saves/session_file.h"
#include "output.h"
#include "screen.h"

#define WAKE_MS 250
/* A roster longer than this is not a class's list of names. */
#define NAME_RULE "letters, digits, '.', '_' and '-', starting with a letter or a digit"

static struct {
	int on;
	class_conf *cls; /* until the name is known and it is joined */
	char name[CLASS_LOGIN_MAX + 1]; /* the name given, once given */
} kiosk;

void kiosk_enable(class_conf *c)
{
	kiosk.on = 1;
	kiosk.cls = c;
}

int kiosk_on(void)
{
	return kiosk.on;
}

/* 1 when login is on the roster at path, 0 when not, -1 when there is no
 * roster (anyone may give a name). */

/* Why name cannot be the kiosk's login, or NULL when it can. */
static char *refuse_name(const char *name)
{
	int r;

	if (!*name)
		return xstrdup("type your name or number first");
	if (class_login_valid(name))
		return xasprintf("'%s' is not a name: " NAME_RULE, name);
	if (!kiosk.cls)
		return NULL;
	r = class_roster_has(kiosk.cls->dir, name);
	if (r == 0)
		return xasprintf("'%s' is not on the class's roster: ask the instructor", name);
	return NULL;
}

static void draw(const char *name, const char *msg, int error)
{
	int y = LINES / 2 - 3, x = COLS > 60 ? (COLS - 60) / 2 : 1, w = COLS - x - 1;
	char *title;

	erase();
	if (screen_too_small(1)) {
		screen_flush();
		return;
	}
	title = kiosk.cls ? xasprintf("benchtop - the class %s", kiosk.cls->name)
			  : xstrdup("benchtop - the lab");
	screen_put(y, x, w, title, EL_TITLE);
	free(title);
	screen_put(y + 2, x, w, "Your name or number:", EL_NORMAL);
	screen_put(y + 2, x + 21, w - 21, name, EL_VALUE);
	screen_put(y + 4, x, w, NAME_RULE ".", EL_DIM);
	screen_put(y + 5, x, w, "Enter goes on; Ctrl-D leaves.", EL_DIM);
	if (msg)
		screen_put(y + 7, x, w, msg, error ? EL_ERROR : EL_NORMAL);
	screen_flush();
}

/* Reads the name into name (CLASS_LOGIN_MAX + 1 bytes). 0 when given, 1
 * when the student left. */
static int ask(char *name)
{
	size_t n = 0;
	char *msg = NULL;
	int dirty = 1;

	name[0] = '\0';
	for (;;) {
		int ch;

		if (dirty)
			draw(name, msg, 1);
		dirty = 1;
		ch = screen_getch(WAKE_MS);
		if (screen_signal) {
			free(msg);
			return 1;
		}
		if (ch == ERR) {
			dirty = 0;
			continue;
		}
		if (ch == KEY_RESIZE || ch == 12)
			continue;
		if (ch == '\r' || ch == '\n' || ch == KEY_ENTER) {
			free(msg);
			if (!(msg = refuse_name(name)))
				return 0;
			continue;
		}
		if (ch == 4 && n == 0) { /* Ctrl-D on an empty field, as at a shell */
			free(msg);
			return 1;
		}
		if (ch == KEY_BACKSPACE || ch == 127 || ch == 8) {
			if (n)
				name[--n] = '\0';
			continue;
		}
		if (ch == 21) { /* Ctrl-U */
			name[n = 0] = '\0';
			continue;
		}
		free(msg);
		msg = NULL;
		if (ch < 0x20 || ch > 0x7e) {
			msg = xstrdup("Esc, control keys and letters past ASCII are not taken in a "
				      "name: type it again");
		} else if (n >= CLASS_LOGIN_MAX) {
			msg = xasprintf("a name is at most %d characters: type it again",
					CLASS_LOGIN_MAX);
		} else {
			name[n++] = (char)ch;
			name[n] = '\0';
			continue;
		}
		flushinp();
		name[n = 0] = '\0';
	}
}

static int stop(int status, int *to)
{
	class_free(kiosk.cls);
	kiosk.cls = NULL;
	*to = status;
	return -1;
}

int kiosk_login(int *status, char **cause)
{
	char name[CLASS_LOGIN_MAX + 1], *base, *dir;

	if (ask(name))
		return stop(screen_signal ? 128 + (int)screen_signal : 0, status);
	if (!(base = data_dir(cause)))
		return stop(1, status);
	dir = xasprintf("%s/kiosk/%s", base, name);
	free(base);
	data_dir_set(dir);
	free(dir);
	/* Made now, so that a directory that cannot be made is told here and
	 * not at the first autosave. */
	if (!(dir = data_dir(cause)))
		return stop(1, status);
	free(dir);
	snprintf(kiosk.name, sizeof kiosk.name, "%s", name);
	if (kiosk.cls)
		class_join(kiosk.cls, xstrdup(name));
	kiosk.cls = NULL;
	bench_save_hook = kiosk_save;
	return 0;
}

int kiosk_save(const eng_session *s, const char *typed, char **cause)
{
	size_t n = strlen(typed);
	char *dir, *path;
	int rc;

	if (n > 4 && strcmp(typed + n - 4, ".bts") == 0)
		n -= 4;
	if (strchr(typed, '/') || typed[0] == '.' || typed[0] == '~') {
		/* Short enough for one message line: the student sees what
		 * was typed on the command line above it. */
		*cause = xstrdup("in the kiosk, save takes a bare name such as mine, not a path");
		return -1;
	}
	for (size_t i = 0; i < n; i++)
		if (!isalnum((unsigned char)typed[i]) && !strchr("._-", typed[i]))
			n = 0;
	if (n == 0 || n > KIOSK_SAVE_MAX || !isalnum((unsigned char)typed[0])) {
		*cause = xasprintf("in the kiosk, save takes a bare name of at most %d " NAME_RULE
				   ", such as 'mine'",
				   KIOSK_SAVE_MAX);
		return -1;
	}
	/* The autosave's own files are the screen's to write. */
	if (strncmp(typed, "autosave", 8) == 0) {
		*cause = xstrdup("names starting 'autosave' are the autosave's: choose another");
		return -1;
	}
	if (!(dir = data_dir(cause)))
		return -1;
	path = xasprintf("%s/%.*s.bts", dir, (int)n, typed);
	free(dir);
	rc = session_save(s, path, cause);
	free(path);
	return rc;
}

/* The name kiosk_save gave path's file, or 0 when it is not one of
 * kiosk_save's: the autosaves and their set-aside copies, hidden files,
 * the save's temporary files. */
static int saved_name(const char *file)
{
	size_t n = strlen(file);

	if (n <= 4 || n - 4 > KIOSK_SAVE_MAX || strcmp(file + n - 4, ".bts") != 0 ||
	    !isalnum((unsigned char)file[0]) || strncmp(file, "autosave", 8) == 0)
		return 0;
	for (size_t i = 0; i < n - 4; i++)
		if (!isalnum((unsigned char)file[i]) && !strchr("._-", file[i]))
			return 0;
	return 1;
}

static int newest_first(const void *a, const void *b)
{
	const kiosk_saved *x = a, *y = b;

	if (x->when != y->when)
		return x->when < y->when ? 1 : -1;
	return strcmp(x->name, y->name);
}

/* Why s cannot be resumed here, or NULL when it can. */
static char *refuse_session(const eng_session *s)
{
	/* Nothing but kiosk_save writes this directory, under this name;
	 * a session made under another login is still not this student's. */
	if (s->rig.login && strcmp(s->rig.login, kiosk.name) != 0)
		return xasprintf("saved under another name (%s), not yours", s->rig.login);
	if (class_joined && !class_has_lab(class_joined->cls, s->lab->id))
		return xasprintf("the class %s has no %s bench", class_joined->cls->name,
				 s->lab->id);
	return NULL;
}

/* A message of session_load's is "PATH:LINE: reason": the directory is
 * the kiosk's, not the student's to read. */
static char *without_dir(const char *dir, char *msg)
{
	size_t n = strlen(dir);
	char *out;

	if (strncmp(msg, dir, n) != 0 || msg[n] != '/')
		return msg;
	out = xstrdup(msg + n + 1);
	free(msg);
	return out;
}

size_t kiosk_saved_list(kiosk_saved *out, size_t max)
{
	char *dir, *cause = NULL;
	DIR *d;
	struct dirent *e;
	kiosk_saved *all = NULL;
	size_t n = 0, cap = 0;

	if (!kiosk.on || !kiosk.name[0] || !max || !(dir = data_dir(&cause))) {
		free(cause);
		return 0;
	}
	if (!(d = opendir(dir))) {
		free(dir);
		return 0;
	}
	while ((e = readdir(d))) {
		struct stat st;
		char *path;

		if (!saved_name(e->d_name))
			continue;
		path = xasprintf("%s/%s", dir, e->d_name);
		if (lstat(path, &st) || !S_ISREG(st.st_mode)) {
			free(path);
			continue;
		}
		if (n == cap) {
			cap = cap ? 2 * cap : 16;
			all = xrealloc(all, cap * sizeof *all);
		}
		all[n++] = (kiosk_saved){ .name = xasprintf("%.*s", (int)(strlen(e->d_name) - 4),
							    e->d_name),
					  .path = path,
					  .when = st.st_mtime };
	}
	closedir(d);
	if (n)
		qsort(all, n, sizeof *all, newest_first);
	/* Only the ones shown are read. */
	for (size_t i = 0; i < n; i++) {
		eng_session *s;

		if (i >= max) {
			free(all[i].name);
			free(all[i].path);
			continue;
		}
		out[i] = all[i];
		if (!(s = session_load(out[i].path, &cause))) {
			out[i].why = without_dir(dir, cause);
			cause = NULL;
			continue;
		}
		if (!(out[i].why = refuse_session(s)))
			out[i].lab = s->lab;
		session_free(s);
	}
	free(all);
	free(dir);
	return n < max ? n : max;
}

void kiosk_saved_free(kiosk_saved *l, size_t n)
{
	for (size_t i = 0; i < n; i++) {
		free(l[i].name);
		free(l[i].path);
		free(l[i].why);
	}
}

eng_session *kiosk_saved_open(const kiosk_saved *k, char **cause)
{
	eng_session *s;
	char *err = NULL;

	if (!k->lab) {
		*cause = xasprintf("%s cannot be opened: %s", k->name, k->why ? k->why : "?");
		return NULL;
	}
	/* Read again: it may have changed since the list was made. */
	if (!(s = session_load(k->path, &err))) {
		*cause = xasprintf("%s cannot be opened: %s", k->name, err);
		free(err);
		return NULL;
	}
	if ((err = refuse_session(s))) {
		*cause = xasprintf("%s cannot be opened: %s", k->name, err);
		free(err);
		session_free(s);
		return NULL;
	}
	session_drop_readings(s);
	return s;
}
