/*
 * saves/class.c - a class's directory, its configuration, the students'
 * rigs and the drop box. See class.h and benchtop-class(7).
 */
#include "class.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <grp.h>
#include <limits.h>
#include <nettle/hmac.h>
#include <nettle/sha2.h>
#include <pwd.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../labs/lab.h"
#include "session_file.h"

#define CONF_MAGIC "benchtop-class"
#define CONF_VERSION 1
/* The modes class init sets, whatever the umask: see class.h. */
#define MODE_DIR 02750
#define MODE_DROP 03733
#define MODE_FILE 0640
/* The largest class.conf or pins file read: a few hundred bytes a line. */
#define MAX_CONF (1L << 20)

class_member *class_joined;

static char *join(const char *dir, const char *name)
{
	return xasprintf("%s/%s", dir, name);
}

/* The whole of a small regular file, or NULL and *cause. */
static char *read_small(const char *path, char **cause)
{
	int fd = open_regular_file(path, cause);
	strbuf b;
	char chunk[4096];
	ssize_t n;

	if (fd < 0)
		return NULL;
	sb_init(&b);
	while ((n = read(fd, chunk, sizeof chunk)) != 0) {
		if (n < 0 && errno == EINTR)
			continue;
		if (n < 0 || b.len + (size_t)n > (size_t)MAX_CONF) {
			if (n < 0)
				save_fail_errno(cause, "cannot read", path);
			else
				*cause = xasprintf("%s is over %ld bytes: not a class's file", path,
						   MAX_CONF);
			close(fd);
			sb_free(&b);
			return NULL;
		}
		sb_addn(&b, chunk, (size_t)n);
	}
	close(fd);
	return sb_take(&b);
}

static void hex_of(const unsigned char *d, size_t n, char *hex)
{
	static const char digits[] = "0123456789abcdef";

	for (size_t i = 0; i < n; i++) {
		hex[2 * i] = digits[d[i] >> 4];
		hex[2 * i + 1] = digits[d[i] & 15];
	}
	hex[2 * n] = '\0';
}

static int unhex(const char *hex, unsigned char *d, size_t n)
{
	if (strlen(hex) != 2 * n)
		return -1;
	for (size_t i = 0; i < n; i++) {
		unsigned v = 0;

		for (int k = 0; k < 2; k++) {
			int c = hex[2 * i + k];

			v <<= 4;
			if (c >= '0' && c <= '9')
				v |= (unsigned)(c - '0');
			else if (c >= 'a' && c <= 'f')
				v |= (unsigned)(c - 'a' + 10);
			else
				return -1;
		}
		d[i] = (unsigned char)v;
	}
	return 0;
}

void class_sha256_hex(const void *data, size_t len, char *hex)
{
	struct sha256_ctx ctx;
	unsigned char d[SHA256_DIGEST_SIZE];

	sha256_init(&ctx);
	sha256_update(&ctx, len, data);
	sha256_digest(&ctx, sizeof d, d);
	hex_of(d, sizeof d, hex);
}

void class_rig_id(const class_conf *c, const char *login, char *id)
{
	struct hmac_sha256_ctx ctx;
	unsigned char d[SHA256_DIGEST_SIZE];
	/* A label first, so that the key never signs anything else alike. */
	static const char label[] = "benchtop rig\n";

	hmac_sha256_set_key(&ctx, sizeof c->key, c->key);
	hmac_sha256_update(&ctx, sizeof label - 1, (const uint8_t *)label);
	hmac_sha256_update(&ctx, strlen(login), (const uint8_t *)login);
	hmac_sha256_digest(&ctx, sizeof d, d);
	hex_of(d, RIG_ID_LEN / 2, id);
}

int class_login_valid(const char *name)
{
	size_t n = strlen(name);

	if (n == 0 || n > CLASS_LOGIN_MAX || !isalnum((unsigned char)name[0]))
		return -1;
	for (size_t i = 0; i < n; i++)
		if (!isalnum((unsigned char)name[i]) && !strchr("._-", name[i]))
			return -1;
	return 0;
}

char *class_login(char **cause)
{
	const struct passwd *pw = getpwuid(getuid());

	if (!pw || !pw->pw_name || class_login_valid(pw->pw_name)) {
		*cause = pw && pw->pw_name
				 ? xasprintf("the login '%.40s' is not one a class takes (letters, "
					     "digits, '.', '_' and '-', at most %d)",
					     pw->pw_name, CLASS_LOGIN_MAX)
				 : xasprintf("user %ld has no login in the password file",
					     (long)getuid());
		return NULL;
	}
	return xstrdup(pw->pw_name);
}

void class_free(class_conf *c)
{
	if (!c)
		return;
	free(c->dir);
	free(c->name);
	free(c->benches);
	/* the key is the class's secret: leave none of it in freed memory */
	memset(c->key, 0, sizeof c->key);
	free(c);
}

/* ------------------------------------------------------------ the conf */

/* One line of class.conf, its words as cmd_words splits them. */
static int conf_line(class_conf *c, int n, char **w, int *have_key, int *magic, char **why)
{
	if (!*magic) {
		long v;

		if (n != 2 || strcmp(w[0], CONF_MAGIC) || parse_long(w[1], &v) || v != CONF_VERSION) {
			*why = xstrdup("it does not start with '" CONF_MAGIC " 1'");
			return -1;
		}
		*magic = 1;
		return 0;
	}
	if (n == 2 && strcmp(w[0], "name") == 0) {
		free(c->name);
		c->name = xstrdup(w[1]);
	} else if (n == 2 && strcmp(w[0], "key") == 0) {
		if (unhex(w[1], c->key, sizeof c->key)) {
			*why = xasprintf("its key is not %d hex digits", 2 * CLASS_KEY_BYTES);
			return -1;
		}
		*have_key = 1;
	} else if (n >= 1 && strcmp(w[0], "benches") == 0) {
		strbuf b;

		sb_init(&b);
		for (int i = 1; i < n; i++) {
			if (!lab_find(w[i])) {
				*why = xasprintf("it names a bench '%.40s' that benchtop does not have",
						 w[i]);
				sb_free(&b);
				return -1;
			}
			sb_printf(&b, "%s%s", i > 1 ? " " : "", w[i]);
		}
		free(c->benches);
		c->benches = sb_take(&b);
	} else if (n == 2 && strcmp(w[0], "due") == 0) {
		long v;

		if (parse_long(w[1], &v) || v < 0) {
			*why = xstrdup("its due date is not a time in seconds");
			return -1;
		}
		c->due = (time_t)v;
	} else if (n == 2 && strcmp(w[0], "analysis") == 0) {
		if (strcmp(w[1], "open") && strcmp(w[1], "after-submit")) {
			*why = xstrdup("'analysis' is 'open' or 'after-submit'");
			return -1;
		}
		c->hide_analysis = strcmp(w[1], "after-submit") == 0;
	} else if (n == 2 && strcmp(w[0], "kiosk") == 0) {
		if (strcmp(w[1], "0") && strcmp(w[1], "1")) {
			*why = xstrdup("'kiosk' is 0 or 1");
			return -1;
		}
		c->kiosk = w[1][0] == '1';
	}
	/* anything else is a later version's setting: skipped */
	return 0;
}

static int parse_conf(class_conf *c, const char *text, char **why)
{
	char **lines;
	size_t nl = cmd_split(text, &lines);
	int have_key = 0, magic = 0, rc = 0;

	for (size_t i = 0; i < nl; i++) {
		char **w;
		int n = cmd_words(lines[i], &w);

		if (!rc && n > 0)
			rc = conf_line(c, n, w, &have_key, &magic, why);
		else if (!rc && n < 0) {
			*why = xstrdup("a quote is not closed");
			rc = -1;
		}
		if (n > 0)
			cmd_free_words(n, w);
	}
	for (size_t i = 0; i < nl; i++)
		free(lines[i]);
	free(lines);
	if (!rc && !magic) {
		*why = xstrdup("it is empty");
		rc = -1;
	}
	if (!rc && !have_key) {
		*why = xstrdup("it has no key");
		rc = -1;
	}
	return rc;
}

class_conf *class_open(const char *dir, char **cause)
{
	char *path, *text, *why = NULL, real[PATH_MAX];
	class_conf *c;

	if (!realpath(dir, real)) {
		save_fail_errno(cause, "cannot open the class", dir);
		return NULL;
	}
	path = join(real, CLASS_CONF);
	text = read_small(path, cause);
	if (!text) {
		char *was = *cause;

		*cause = xasprintf("%s is not a class (benchtop class init makes one): %s", dir, was);
		free(was);
		free(path);
		return NULL;
	}
	c = xcalloc(1, sizeof *c);
	c->dir = xstrdup(real);
	if (parse_conf(c, text, &why)) {
		*cause = xasprintf("%s is not a class's configuration: %s", path, why);
		free(why);
		class_free(c);
		c = NULL;
	} else if (!c->name) {
		c->name = xstrdup(strrchr(real, '/') ? strrchr(real, '/') + 1 : real);
	}
	free(text);
	free(path);
	return c;
}

class_conf *class_find(const char *given, char **cause)
{
	const char *env = getenv("BENCHTOP_CLASS");
	char *named = NULL;
	class_conf *c;

	*cause = NULL;
	if (given)
		return class_open(given, cause);
	if (env && *env)
		return class_open(env, cause);
	if (access(CLASS_SYSTEM_DEFAULT, F_OK) != 0)
		return NULL;
	named = read_small(CLASS_SYSTEM_DEFAULT, cause);
	if (!named)
		return NULL;
	named[strcspn(named, "\n")] = '\0';
	if (!*named) {
		free(named);
		return NULL; /* an empty file: no class by default */
	}
	c = class_open(named, cause);
	if (!c) {
		char *was = *cause;

		*cause = xasprintf("%s (named by %s)", was, CLASS_SYSTEM_DEFAULT);
		free(was);
	}
	free(named);
	return c;
}

int class_has_lab(const class_conf *c, const char *lab_id)
{
	size_t n = strlen(lab_id);

	if (!c->benches)
		return 1;
	for (const char *p = c->benches; *p;) {
		size_t k = strcspn(p, " ");

		if (k == n && strncmp(p, lab_id, n) == 0)
			return 1;
		p += k;
		p += *p == ' ';
	}
	return 0;
}

void class_due_text(const class_conf *c, char *buf, size_t n)
{
	struct tm tm;

	buf[0] = '\0';
	if (c->due && localtime_r(&c->due, &tm))
		strftime(buf, n, "%Y-%m-%d %H:%M %Z", &tm);
}

/* ------------------------------------------------------------ the rig */

int class_rig(const class_conf *c, const char *login, eng_session *s, char **cause)
{
	char id[RIG_ID_LEN + 1], *path = join(c->dir, CLASS_PINS), *text, **lines;
	const lab_ops *lab = s->lab;
	size_t nl;

	class_rig_id(c, login, id);
	session_set_rig(s, c->name, login, id);
	if (access(path, F_OK) != 0) {
		free(path);
		return 0;
	}
	text = read_small(path, cause);
	if (!text) {
		free(path);
		return -1;
	}
	/* LOGIN LAB NAME FACTOR: only this student's lines on this bench count;
	 * a line that is not one is skipped, not fatal to the whole class. */
	nl = cmd_split(text, &lines);
	for (size_t i = 0; i < nl; i++) {
		char **w;
		int n = cmd_words(lines[i], &w);
		double v;

		if (n == 4 && strcmp(w[0], login) == 0 && strcmp(w[1], lab->id) == 0 &&
		    parse_double(w[3], &v) == 0)
			for (size_t j = 0; j < lab->nvary; j++)
				if (strcmp(lab->vary[j].name, w[2]) == 0)
					session_pin(s, j, v);
		if (n > 0)
			cmd_free_words(n, w);
		free(lines[i]);
	}
	free(lines);
	free(text);
	free(path);
	return 0;
}

/* ------------------------------------------------------------ init */

/* A due date as the instructor types it, in local time. */
static int parse_due(const char *text, time_t *t)
{
	struct tm tm;
	const char *end;

	memset(&tm, 0, sizeof tm);
	end = strptime(text, "%Y-%m-%d", &tm);
	if (!end)
		return -1;
	if (*end == '\0') {
		/* a day: due at its end */
		tm.tm_hour = 23;
		tm.tm_min = 59;
		tm.tm_sec = 59;
	} else {
		if (*end != ' ' && *end != 'T')
			return -1;
		end = strptime(end + 1, "%H:%M", &tm);
		if (!end || *end)
			return -1;
	}
	tm.tm_isdst = -1;
	*t = mktime(&tm);
	return *t == (time_t)-1 ? -1 : 0;
}

/* 1 when dir is empty (or holds only . and ..). */
static int dir_empty(const char *dir)
{
	DIR *d = opendir(dir);
	const struct dirent *e;
	int empty = 1;

	if (!d)
		return 0;
	while ((e = readdir(d)))
		if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
			empty = 0;
	closedir(d);
	return empty;
}

static int make_dir(const char *path, mode_t mode, gid_t gid, char **cause)
{
	if (mkdir(path, 0700) != 0 && errno != EEXIST)
		return save_fail_errno(cause, "cannot make", path);
	if (gid != (gid_t)-1 && chown(path, (uid_t)-1, gid) != 0)
		return save_fail_errno(cause, "cannot give the group to", path);
	/* after the chown, which may clear the set-group-ID bit */
	if (chmod(path, mode) != 0)
		return save_fail_errno(cause, "cannot set the modes of", path);
	return 0;
}

static int write_file(const char *path, const char *text, gid_t gid, char **cause)
{
	if (save_atomic(path, text, strlen(text), cause))
		return -1;
	if (gid != (gid_t)-1 && chown(path, (uid_t)-1, gid) != 0)
		return save_fail_errno(cause, "cannot give the group to", path);
	if (chmod(path, MODE_FILE) != 0)
		return save_fail_errno(cause, "cannot set the modes of", path);
	return 0;
}

/* A roster: one login a line, '#' comments, anything after the login
 * (a full name) left out. Every login is checked. The text of the logins,
 * one a line, as class init writes DIR/roster. */
static char *read_roster(const char *path, size_t *count, char **cause)
{
	char *text = read_small(path, cause), **lines;
	size_t nl;
	strbuf out;

	if (!text)
		return NULL;
	sb_init(&out);
	*count = 0;
	nl = cmd_split(text, &lines);
	for (size_t i = 0; i < nl; i++) {
		char **w;
		int n = cmd_words(lines[i], &w);

		if (n > 0 && class_login_valid(w[0]) && !*cause)
			*cause = xasprintf("%s: '%.40s' is not a login (letters, digits, '.', '_' "
					   "and '-', at most %d)",
					   path, w[0], CLASS_LOGIN_MAX);
		if (n > 0) {
			sb_printf(&out, "%s\n", w[0]);
			++*count;
			cmd_free_words(n, w);
		}
		free(lines[i]);
	}
	free(lines);
	free(text);
	if (*cause) {
		sb_free(&out);
		return NULL;
	}
	return sb_take(&out);
}

int class_init(const class_init_opts *o, strbuf *out, char **cause)
{
	struct stat st;
	class_conf *old = NULL;
	unsigned char key[CLASS_KEY_BYTES];
	char hex[2 * CLASS_KEY_BYTES + 1], real[PATH_MAX], *roster = NULL, *path;
	gid_t gid = (gid_t)-1;
	time_t due = 0;
	size_t nroster = 0;
	strbuf conf;
	int rc = -1;

	*cause = NULL;
	if (o->due && parse_due(o->due, &due)) {
		*cause = xasprintf("--due takes YYYY-MM-DD or 'YYYY-MM-DD HH:MM', not '%.40s'", o->due);
		return -1;
	}
	if (o->group) {
		const struct group *g = getgrnam(o->group);

		if (!g) {
			*cause = xasprintf("there is no group '%.40s' (getent group lists them)",
					   o->group);
			return -1;
		}
		gid = g->gr_gid;
	}
	if (o->roster && !(roster = read_roster(o->roster, &nroster, cause)))
		return -1;
	if (lstat(o->dir, &st) == 0) {
		char *probe = join(o->dir, CLASS_CONF);
		int is_class = access(probe, F_OK) == 0;

		free(probe);
		if (!S_ISDIR(st.st_mode)) {
			*cause = xasprintf("%s is there and is not a directory", o->dir);
			goto out;
		}
		if (is_class && !(old = class_open(o->dir, cause)))
			goto out;
		if (!is_class && !dir_empty(o->dir)) {
			*cause = xasprintf("%s holds files and is not a class: give class init a new "
					   "directory (or an empty one)",
					   o->dir);
			goto out;
		}
	}
	if (old) {
		memcpy(key, old->key, sizeof key);
	} else if (getrandom(key, sizeof key, 0) != (ssize_t)sizeof key) {
		save_fail_errno(cause, "cannot draw a key for", o->dir);
		goto out;
	}
	if (make_dir(o->dir, MODE_DIR, gid, cause) || !realpath(o->dir, real)) {
		if (!*cause)
			save_fail_errno(cause, "cannot open", o->dir);
		goto out;
	}
	hex_of(key, sizeof key, hex);
	sb_init(&conf);
	sb_add(&conf, "# a benchtop class: benchtop-class(7). The key draws every student's rig:\n"
		      "# keep it, and keep it from anyone who is not in the class.\n");
	sb_printf(&conf, "%s %d\nname \"", CONF_MAGIC, CONF_VERSION);
	{
		const char *name = o->name ? o->name
			       : old       ? old->name
					   : (strrchr(real, '/') ? strrchr(real, '/') + 1 : real);

		for (const char *p = name; *p; p++) {
			if ((unsigned char)*p < ' ' || *p == 0x7f)
				continue; /* a class's name is one line of text */
			if (*p == '"' || *p == '\\')
				sb_addc(&conf, '\\');
			sb_addc(&conf, *p);
		}
	}
	sb_printf(&conf, "\"\nkey %s\n", hex);
	if (o->benches || (old && old->benches))
		sb_printf(&conf, "benches %s\n", o->benches ? o->benches : old->benches);
	if (o->due || (old && old->due))
		sb_printf(&conf, "due %lld\n", (long long)(o->due ? due : old->due));
	sb_printf(&conf, "analysis %s\nkiosk %d\n",
		  (o->hide_analysis || (old && old->hide_analysis)) ? "after-submit" : "open",
		  o->kiosk || (old && old->kiosk));
	path = join(real, CLASS_CONF);
	rc = write_file(path, conf.s, gid, cause);
	free(path);
	sb_free(&conf);
	memset(hex, 0, sizeof hex);
	if (rc)
		goto out;
	rc = -1;
	{
		char *box = join(real, CLASS_DROP), *live = join(real, CLASS_LIVE);
		/* The drop box and the live area are the instructor's group's,
		 * not the students': a file there (0640) inherits it, so no
		 * student can read another's, even knowing its name. The
		 * students reach them through the class directory, which only
		 * their group may enter, and add to them through their bits for
		 * others. */
		int bad = make_dir(box, MODE_DROP, getegid(), cause) ||
			  make_dir(live, MODE_DROP, getegid(), cause);

		free(box);
		free(live);
		if (bad)
			goto out;
	}
	if (roster) {
		path = join(real, CLASS_ROSTER);
		rc = write_file(path, roster, gid, cause);
		free(path);
		if (rc)
			goto out;
		rc = -1;
	}
	{
		struct stat ds;
		const struct group *g = stat(real, &ds) == 0 ? getgrgid(ds.st_gid) : NULL;
		char due_text[64] = "";

		if (due || (old && old->due)) {
			class_conf tmp = { .due = o->due ? due : old->due };

			class_due_text(&tmp, due_text, sizeof due_text);
		}
		sb_printf(out, "%s class in %s%s\n", old ? "updated the" : "made a", o->dir,
			  old ? " (its key, drop box and pins kept)" : "");
		if (nroster)
			sb_printf(out, "  roster: %zu logins\n", nroster);
		if (*due_text)
			sb_printf(out, "  due: %s\n", due_text);
		sb_printf(out, "  analysis: %s\n",
			  (o->hide_analysis || (old && old->hide_analysis))
				  ? "kept from each student until they submit"
				  : "open to the students");
		sb_printf(out, "  group: %s\n", g ? g->gr_name : "(none)");
		if (!o->group)
			sb_printf(out,
				  "give the class the students' group (the students must be in it, and "
				  "you), keeping its key:\n"
				  "  benchtop class init %s --group GROUP\n",
				  real);
		else if (gid == getegid())
			sb_printf(out, "warning: the students' group %s is your own primary group as "
				       "well, which the drop box takes: students could read each "
				       "other's submissions; use a group of the students' only\n",
				  o->group);
		sb_printf(out, "students join with: benchtop --class %s (or BENCHTOP_CLASS=%s)\n",
			  real, real);
	}
	rc = 0;
out:
	free(roster);
	class_free(old);
	memset(key, 0, sizeof key);
	return rc;
}

/* ------------------------------------------------------------ submit */

int class_submit(const class_conf *c, const eng_session *s, strbuf *out, char **cause)
{
	unsigned char rnd[8];
	char r[2 * sizeof rnd + 1], stamp[32], sha[2 * SHA256_DIGEST_SIZE + 1];
	char *box = join(c->dir, CLASS_DROP), *tmp, *name, *path;
	const char *login = s->rig.login ? s->rig.login : "unknown";
	time_t now = time(NULL);
	struct tm tm;
	strbuf text;
	int fd, rc = -1;

	if (!s->rig.class_name || !s->rig.login) {
		*cause = xasprintf("this %s session was not made in a class, so it is on no "
				   "student's rig: start the bench with benchtop --class %s",
				   s->lab->id, c->dir);
		free(box);
		return -1;
	}
	{
		char id[RIG_ID_LEN + 1];

		class_rig_id(c, s->rig.login, id);
		if (strcmp(s->rig.class_name, c->name) || strcmp(id, s->rig.id) ||
		    (class_joined && strcmp(class_joined->login, s->rig.login))) {
			*cause = xasprintf("this session was made on %.40s's rig in class %.60s, not "
					   "on %s's in %s: it cannot go in this drop box",
					   s->rig.login, s->rig.class_name,
					   class_joined ? class_joined->login : s->rig.login, c->name);
			free(box);
			return -1;
		}
	}
	if (!class_has_lab(c, s->lab->id)) {
		*cause = xasprintf("the class %s has no %s bench", c->name, s->lab->id);
		free(box);
		return -1;
	}
	if (getrandom(rnd, sizeof rnd, 0) != (ssize_t)sizeof rnd) {
		save_fail_errno(cause, "cannot draw a name in", box);
		free(box);
		return -1;
	}
	hex_of(rnd, sizeof rnd, r);
	gmtime_r(&now, &tm);
	strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &tm);
	name = xasprintf("%s--%s--%s--%s.bts", login, s->lab->id, stamp, r);
	path = join(box, name);
	tmp = xasprintf("%s/.part-%s", box, r);
	sb_init(&text);
	session_format(s, &text);
	/* O_EXCL: never over a file, whoever's; the drop box's modes keep
	 * everyone but the instructor from reading it or listing the rest. */
	fd = open(tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, MODE_FILE);
	if (fd < 0) {
		save_fail_errno(cause, "cannot submit to", box);
		goto out;
	}
	if (fchmod(fd, MODE_FILE) != 0 || save_write_all(fd, text.s, text.len) || fsync(fd) != 0) {
		save_fail_errno(cause, "cannot submit to", box);
		close(fd);
		unlink(tmp);
		goto out;
	}
	close(fd);
	/* link, not rename: it fails rather than replace a file of that name */
	if (link(tmp, path) != 0) {
		save_fail_errno(cause, "cannot submit to", box);
		unlink(tmp);
		goto out;
	}
	unlink(tmp);
	class_sha256_hex(text.s, text.len, sha);
	{
		char when[64];

		localtime_r(&now, &tm);
		strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S %Z", &tm);
		sb_printf(out, "submitted %s's %s session to class %s at %s\n", login, s->lab->id,
			  c->name, when);
		sb_printf(out, "  file: %s\n  sha256: %s\n", name, sha);
		if (c->due && now > c->due)
			sb_add(out, "  late: after the class's due date\n");
	}
	rc = 0;
out:
	sb_free(&text);
	free(tmp);
	free(path);
	free(name);
	free(box);
	return rc;
}

/* ------------------------------------------------------------ joining */

static int submit_hook(const eng_session *s, strbuf *out, char **cause)
{
	return class_submit(class_joined->cls, s, out, cause);
}

void class_join(class_conf *c, char *login)
{
	class_leave();
	class_joined = xcalloc(1, sizeof *class_joined);
	class_joined->cls = c;
	class_joined->login = login;
	bench_submit_hook = submit_hook;
}

void class_leave(void)
{
	if (!class_joined)
		return;
	class_free(class_joined->cls);
	free(class_joined->login);
	free(class_joined);
	class_joined = NULL;
	bench_submit_hook = NULL;
}

void class_adopt(eng_bench *b)
{
	if (class_joined)
		b->analysis_locked = class_joined->cls->hide_analysis;
}

eng_bench *class_bench_new(const lab_ops *lab, unsigned long seed, char **cause)
{
	eng_session *probe;
	eng_bench *b;

	if (!class_joined)
		return bench_new(lab, seed, cause);
	if (!class_has_lab(class_joined->cls, lab->id)) {
		*cause = xasprintf("the class %s has no %s bench: its benches are %s",
				   class_joined->cls->name, lab->id, class_joined->cls->benches);
		return NULL;
	}
	/* The rig is drawn on a session of the bench's, then handed over. */
	probe = session_new(lab, seed);
	if (class_rig(class_joined->cls, class_joined->login, probe, cause)) {
		session_free(probe);
		return NULL;
	}
	b = bench_new_rig(lab, seed, &probe->rig, cause);
	session_free(probe);
	if (b)
		class_adopt(b);
	return b;
}

eng_bench *class_bench_from_session(const eng_session *s, char **cause)
{
	eng_bench *b = bench_from_session(s, cause);

	if (b)
		class_adopt(b);
	return b;
}

char **class_roster(const char *class_dir, size_t *n)
{
	char *path = join(class_dir, CLASS_ROSTER), *text, *cause = NULL, **out = NULL;
	size_t count = 0, k = 0;

	*n = 0;
	text = access(path, F_OK) == 0 ? read_roster(path, &count, &cause) : NULL;
	free(path);
	free(cause);
	if (!text)
		return NULL;
	out = xcalloc(count + 1, sizeof *out);
	for (char *save = NULL, *w = strtok_r(text, "\n", &save); w && k < count;
	     w = strtok_r(NULL, "\n", &save))
		out[k++] = xstrdup(w);
	free(text);
	*n = k;
	return out;
}

void class_roster_free(char **logins)
{
	if (!logins)
		return;
	for (char **p = logins; *p; p++)
		free(*p);
	free(logins);
}

int class_roster_has(const char *class_dir, const char *login)
{
	size_t n;
	char **r = class_roster(class_dir, &n), *path = join(class_dir, CLASS_ROSTER);
	/* none when there is no file; a roster there that cannot be read
	 * takes no one, rather than everyone */
	int found = r || access(path, F_OK) == 0 ? 0 : -1;

	free(path);
	for (size_t i = 0; i < n && found == 0; i++)
		found = strcmp(r[i], login) == 0;
	class_roster_free(r);
	return found;
}
