/*
 * tests/unit/test_save.c - the file-system side of saving and loading:
 * save_atomic refuses what a rename would wreck (a symbolic link, a FIFO, a
 * device, a socket, a directory, a read-only file), keeps a private file
 * private, replaces a file whole (a new file renamed over the old one, so a
 * reader that has the old one open keeps it, and a save that fails half-way
 * leaves it as it was), and leaves no temporary file when a signal comes in
 * the middle of a save; session_save streams a session to its file
 * byte for byte as session_format spells it, without holding the whole
 * text; session_load refuses a FIFO or a device at once instead of
 * blocking on it or reading it without end.
 */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <malloc.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../labs/lab.h"
#include "../saves/session_file.h"
#include "check.h"
#include "read_file.h"

static char dir[] = "/tmp/benchtop-save.XXXXXX";

static char *in_dir(const char *name)
{
	return xasprintf("%s/%s", dir, name);
}

/* Names in the directory that look like a save's temporary file: a saved
 * file's name with more after it (NAME.bts.tmp-XXXXXX, or mkstemp's
 * NAME.bts.XXXXXX of old). */
static int temps(void)
{
	DIR *d = opendir(dir);
	struct dirent *e;
	int n = 0;

	if (!d)
		return -1;
	while ((e = readdir(d)))
		if (strstr(e->d_name, ".bts."))
			n++;
	closedir(d);
	return n;
}

static void put(const char *path, const char *text)
{
	FILE *f = fopen(path, "w");

	if (f) {
		fputs(text, f);
		fclose(f);
	}
}

static void test_refusals(void)
{
	char *target = in_dir("target.bts"), *link = in_dir("link.bts"), *fifo = in_dir("fifo.bts");
	char *sock = in_dir("sock.bts"), *sub = in_dir("adir.bts"), *ro = in_dir("ro.bts");
	char *dev = in_dir("null.bts"), *cause = NULL, *text;
	struct sockaddr_un sa = { .sun_family = AF_UNIX };
	struct stat st;
	int fd, rc;

	put(target, "the target\n");
	check(symlink(target, link) == 0, "made a symbolic link");
	rc = save_atomic(link, "new\n", 4, &cause);
	check(rc == -1 && cause && strstr(cause, "symbolic link to ") && strstr(cause, target),
	      "a symbolic link is refused, naming where it points (%s)", cause ? cause : "saved");
	text = slurp(target);
	check(lstat(link, &st) == 0 && S_ISLNK(st.st_mode) && text && !strcmp(text, "the target\n"),
	      "the link is still a link and its target unchanged");
	free(text);
	free(cause);
	cause = NULL;

	check(mkfifo(fifo, 0644) == 0, "made a FIFO");
	rc = save_atomic(fifo, "new\n", 4, &cause);
	check(rc == -1 && cause && strstr(cause, "FIFO"), "a FIFO is refused (%s)",
	      cause ? cause : "saved");
	check(lstat(fifo, &st) == 0 && S_ISFIFO(st.st_mode), "the FIFO is still a FIFO");
	free(cause);
	cause = NULL;

	fd = socket(AF_UNIX, SOCK_STREAM, 0);
	snprintf(sa.sun_path, sizeof sa.sun_path, "%s", sock);
	check(fd >= 0 && bind(fd, (struct sockaddr *)&sa, sizeof sa) == 0, "made a socket");
	rc = save_atomic(sock, "new\n", 4, &cause);
	check(rc == -1 && cause && strstr(cause, "socket"), "a socket is refused (%s)",
	      cause ? cause : "saved");
	check(lstat(sock, &st) == 0 && S_ISSOCK(st.st_mode), "the socket is still a socket");
	if (fd >= 0)
		close(fd);
	free(cause);
	cause = NULL;

	/* A device like /dev/null, made here (never the real one: a save that
	 * renamed over /dev/null would break the machine). Only root can. */
	if (mknod(dev, S_IFCHR | 0666, makedev(1, 3)) == 0) {
		rc = save_atomic(dev, "new\n", 4, &cause);
		check(rc == -1 && cause && strstr(cause, "device"), "a device is refused (%s)",
		      cause ? cause : "saved");
		check(lstat(dev, &st) == 0 && S_ISCHR(st.st_mode), "the device is still a device");
		free(cause);
		cause = NULL;
	} else {
		printf("note: cannot make a device node here (%s); device refusal not tried\n",
		       strerror(errno));
	}

	mkdir(sub, 0755);
	rc = save_atomic(sub, "new\n", 4, &cause);
	check(rc == -1 && cause && strstr(cause, "directory"), "a directory is refused (%s)",
	      cause ? cause : "saved");
	free(cause);
	cause = NULL;

	put(ro, "handed in\n");
	chmod(ro, 0444);
	rc = save_atomic(ro, "new\n", 4, &cause);
	check(rc == -1 && cause && strstr(cause, "read-only"),
	      "a read-only file is refused, also for root (%s)", cause ? cause : "saved");
	text = slurp(ro);
	check(text && !strcmp(text, "handed in\n"), "and keeps its content");
	free(text);
	free(cause);
	cause = NULL;

	check(temps() == 0, "no refusal left a temporary file (%d)", temps());
	free(target);
	free(link);
	free(fifo);
	free(sock);
	free(sub);
	free(ro);
	free(dev);
}

static void test_modes(void)
{
	char *path = in_dir("mode.bts"), *cause = NULL;
	struct stat st;

	umask(022);
	unlink(path);
	memset(&st, 0, sizeof st);
	if (save_atomic(path, "a\n", 2, &cause) == 0)
		stat(path, &st);
	check((st.st_mode & 0777) == 0644, "a new file is 0666 less the umask (%o)",
	      (unsigned)(st.st_mode & 0777));
	chmod(path, 0600);
	memset(&st, 0, sizeof st);
	if (save_atomic(path, "b\n", 2, &cause) == 0)
		stat(path, &st);
	check((st.st_mode & 0777) == 0600, "a private file stays private when saved over (%o)",
	      (unsigned)(st.st_mode & 0777));
	free(cause);
	free(path);
}

/* A save over a file puts a new file in its place (the rename): another
 * inode, and a reader that had the old one open still reads it whole. A
 * save that wrote into the file in place would keep the inode and change
 * what the reader sees. */
static void test_replaces_whole(void)
{
	char *path = in_dir("replace.bts"), *cause = NULL, *text, got[64];
	struct stat before, after;
	ssize_t n = -1;
	int fd;

	put(path, "the old session\n");
	fd = open(path, O_RDONLY);
	memset(&before, 0, sizeof before);
	check(fd >= 0 && fstat(fd, &before) == 0, "the old file is open for reading");
	check(save_atomic(path, "the new session, longer\n", 24, &cause) == 0, "saved over it (%s)",
	      cause ? cause : "ok");
	memset(&after, 0, sizeof after);
	stat(path, &after);
	check(after.st_ino != before.st_ino || after.st_dev != before.st_dev,
	      "the name is a new file: inode %llu, the old one %llu",
	      (unsigned long long)after.st_ino, (unsigned long long)before.st_ino);
	text = slurp(path);
	check(text && !strcmp(text, "the new session, longer\n"), "holding the new session");
	if (fd >= 0) {
		n = pread(fd, got, sizeof got - 1, 0);
		close(fd);
	}
	got[n > 0 ? n : 0] = '\0';
	check(n > 0 && !strcmp(got, "the old session\n"),
	      "the reader that had the old file open reads it whole still ('%.*s')",
	      (int)strcspn(got, "\n"), got);
	check(temps() == 0, "no temporary file is left (%d)", temps());
	free(text);
	free(cause);
	free(path);
}

/* A save over a file that fails half-way - the file-size limit cuts the
 * write at 4 KiB of 1 MiB, as a full disk would - leaves the old file as it
 * was: same inode, same bytes, and no temporary file. In a child, for the
 * limit; SIGXFSZ is a clean failure (test_sigxfsz). */
static void test_fails_half_way(void)
{
	char *path = in_dir("half.bts"), *text;
	strbuf old;
	struct stat before, after;
	size_t len = 1 << 20;
	pid_t pid;
	int status = 0;

	sb_init(&old);
	for (int i = 0; i < 60; i++)
		sb_printf(&old, "reading %d: the session as it was handed in\n", i);
	put(path, old.s);
	memset(&before, 0, sizeof before);
	stat(path, &before);
	check(before.st_size > 1024 && before.st_size < 4096,
	      "the old session is %lld bytes, under the limit", (long long)before.st_size);
	pid = fork();
	if (pid == 0) {
		struct rlimit rl = { 4096, 4096 };
		char *data = xmalloc(len), *cause = NULL;
		int rc;

		memset(data, 'z', len);
		setrlimit(RLIMIT_FSIZE, &rl);
		rc = save_atomic(path, data, len, &cause);
		_exit(rc == -1 && cause && strstr(cause, "too large") ? 0 : 3);
	}
	check(pid > 0 && waitpid(pid, &status, 0) == pid, "the saving child ran");
	check(WIFEXITED(status) && WEXITSTATUS(status) == 0,
	      "a save cut off half-way fails, saying the file is too large (status %#x)",
	      (unsigned)status);
	memset(&after, 0, sizeof after);
	stat(path, &after);
	text = slurp(path);
	check(text && !strcmp(text, old.s) && after.st_ino == before.st_ino,
	      "the old file is intact: the same file, the same %lld bytes (%lld now)",
	      (long long)before.st_size, (long long)after.st_size);
	check(temps() == 0, "and no temporary file is left (%d)", temps());
	free(text);
	sb_free(&old);
	free(path);
}

/* In a child: RLIMIT_FSIZE below the data, so the write raises SIGXFSZ,
 * whose default action ends the process. */
static void test_sigxfsz(void)
{
	char *path = in_dir("big.bts");
	size_t len = 1 << 20;
	pid_t pid;
	int status = 0;

	pid = fork();
	if (pid == 0) {
		struct rlimit rl = { 4096, 4096 };
		char *data = xmalloc(len), *cause = NULL;
		int rc;

		memset(data, 'x', len);
		setrlimit(RLIMIT_FSIZE, &rl);
		rc = save_atomic(path, data, len, &cause);
		/* Reaching here means the signal was held back. */
		_exit(rc == -1 && cause && strstr(cause, "too large") ? 0 : 3);
	}
	check(pid > 0 && waitpid(pid, &status, 0) == pid, "the saving child ran");
	check(WIFEXITED(status) && WEXITSTATUS(status) == 0,
	      "a file-size limit during a save is a clean failure, not death by SIGXFSZ "
	      "(status %#x)",
	      (unsigned)status);
	check(temps() == 0, "and leaves no temporary file (%d)", temps());
	check(access(path, F_OK) != 0, "nor a half-written file");
	free(path);
}

/* A child saves 64 MiB; as soon as its temporary file shows, SIGTERM (its
 * default action ends the process). The signal must wait for the save,
 * which then completes. Polled, so it holds on a loaded machine. */
static pid_t save_in_child(const char *path, size_t len)
{
	pid_t pid = fork();

	if (pid == 0) {
		char *data = xmalloc(len), *cause = NULL;

		memset(data, 'y', len);
		signal(SIGTERM, SIG_DFL);
		save_atomic(path, data, len, &cause);
		_exit(7);
	}
	return pid;
}

static void test_signal_mid_save(void)
{
	char *path = in_dir("term.bts");
	size_t len = (size_t)64 << 20;
	pid_t pid = -1;
	int status = 0, seen = 0;
	struct stat st;
	struct timespec tick = { 0, 200000 };

	/* A save that slipped between two looks (tmpfs is fast) is tried
	 * again, up to five times. */
	for (int attempt = 0; attempt < 5 && !seen; attempt++) {
		unlink(path);
		pid = save_in_child(path, len);
		/* 20 s at most: the poll ends as soon as the file shows. */
		for (int i = 0; pid > 0 && i < 100000 && !seen; i++) {
			seen = temps() > 0;
			if (!seen && waitpid(pid, &status, WNOHANG) == pid) {
				pid = -1; /* done before it was seen */
				break;
			}
			if (!seen)
				nanosleep(&tick, NULL);
		}
		if (pid > 0) {
			kill(pid, SIGTERM);
			if (waitpid(pid, &status, 0) != pid)
				pid = -1;
		}
	}
	check(pid > 0, "the saving child ran");
	check(seen, "its temporary file was seen, so SIGTERM came in the middle of the save");
	check(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM,
	      "SIGTERM ended the process (status %#x)", (unsigned)status);
	check(temps() == 0, "a signal in the middle of a save leaves no temporary file (%d)",
	      temps());
	memset(&st, 0, sizeof st);
	stat(path, &st);
	check((size_t)st.st_size == len, "the save was finished first (%lld of %zu bytes)",
	      (long long)st.st_size, len);
	unlink(path);
	free(path);
}

static void test_load(void)
{
	char *fifo = in_dir("in.fifo"), *cause = NULL;
	eng_session *s;
	int fd;

	mkfifo(fifo, 0644);
	/* On the old code this would block for good: the alarm ends the test
	 * with a failure instead of hanging make test. */
	alarm(20);
	s = session_load(fifo, &cause);
	check(!s && cause && strstr(cause, "FIFO") && strstr(cause, fifo),
	      "loading a FIFO is refused at once (%s)", cause ? cause : "loaded");
	free(cause);
	cause = NULL;
	fd = open_regular_file(fifo, &cause);
	check(fd == -1 && cause && strstr(cause, "FIFO"), "open_regular_file refuses a FIFO");
	free(cause);
	cause = NULL;
	s = session_load("/dev/zero", &cause);
	check(!s && cause && strstr(cause, "device"), "loading /dev/zero is refused, not read (%s)",
	      cause ? cause : "loaded");
	free(cause);
	cause = NULL;
	s = session_load(dir, &cause);
	check(!s && cause && strstr(cause, "directory"), "loading a directory is refused (%s)",
	      cause ? cause : "loaded");
	alarm(0);
	free(cause);
	free(fifo);
}

/* Resident memory now and its peak since the last reset, kB. */
static long status_kb(const char *key)
{
	FILE *f = fopen("/proc/self/status", "r");
	char line[256];
	long v = -1;

	while (f && fgets(line, sizeof line, f))
		if (strncmp(line, key, strlen(key)) == 0)
			v = atol(line + strlen(key));
	if (f)
		fclose(f);
	return v;
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SANITIZED 1 /* their allocators keep what is freed: no peak to read */
#else
#define SANITIZED 0
#endif

/* What saving s to path (load 0) or loading path (load 1) adds to the
 * peak of resident memory, kB, measured in a child whose peak is reset
 * first (Linux's clear_refs 5); -1 if it cannot be read. */
static long peak_of(const eng_session *s, const char *path, int load)
{
	int pipefd[2], st;
	long add = -1;
	pid_t pid;

	if (pipe(pipefd))
		return -1;
	pid = fork();
	if (pid == 0) {
		FILE *f;
		long before;
		char *cause = NULL;

		/* Freed memory the heap kept resident would be reused unseen. */
		malloc_trim(0);
		f = fopen("/proc/self/clear_refs", "w");
		if (f && fputs("5", f) >= 0 && fclose(f) == 0 &&
		    (before = status_kb("VmRSS:")) >= 0) {
			int ok = load ? session_load(path, &cause) != NULL
				      : session_save(s, path, &cause) == 0;
			long peak = status_kb("VmHWM:");

			if (ok && peak >= 0)
				add = peak - before;
		}
		if (write(pipefd[1], &add, sizeof add) != sizeof add)
			_exit(1);
		_exit(0);
	}
	close(pipefd[1]);
	if (pid < 0 || read(pipefd[0], &add, sizeof add) != sizeof add)
		add = -1;
	close(pipefd[0]);
	if (pid > 0)
		waitpid(pid, &st, 0);
	return add;
}

static void test_streamed(void)
{
	eng_bench *b = bench_new(lab_find("free"), 5, NULL);
	char *path = in_dir("lab.bts"), *cause = NULL, *back;
	strbuf text, out;
	int rc = 0;

	sb_init(&out);
	for (int i = 0; i < 20 && rc == 0; i++) {
		const char *cmd = "release 15; wait 6.5; record";

		rc = bench_run_text(b, "test", cmd, strlen(cmd), 1, &out, &cause);
	}
	check(rc == 0 && b->sess->nreadings == 20, "20 drum traces taken (%s)",
	      cause ? cause : "ok");
	sb_init(&text);
	session_format(b->sess, &text);
	check(session_save(b->sess, path, &cause) == 0, "the lab saves (%s)", cause ? cause : "ok");
	back = slurp(path);
	check(back && strlen(back) == text.len && memcmp(back, text.s, text.len) == 0,
	      "the file holds, byte for byte, the %zu bytes session_format spells", text.len);
	free(back);

	/* Formatting or reading the text whole would add at least its size
	 * to the peak, and with the buffer's doublings up to twice that;
	 * streamed, a save or a load holds a reading's text and trace at a
	 * time, and a load the readings it made (under 1 MB here). */
	if (SANITIZED) {
		printf("# the peak of a save or a load is not measured under a sanitizer\n");
	} else {
		long add = peak_of(b->sess, path, 0);

		check(add >= 0 && add * 1024 < (long)text.len / 2,
		      "saving %zu kB of session text adds %ld kB to the peak, under half of it",
		      text.len / 1024, add);
		add = peak_of(b->sess, path, 1);
		check(add >= 0 && add * 1024 < (long)text.len / 2,
		      "loading it adds %ld kB to the peak, under half of it", add);
	}
	sb_free(&text);
	sb_free(&out);
	free(cause);
	free(path);
	bench_free(b);
}

int main(void)
{
	char *cmd;

	if (!mkdtemp(dir)) {
		perror("mkdtemp");
		return 1;
	}
	test_refusals();
	test_modes();
	test_replaces_whole();
	test_fails_half_way();
	test_sigxfsz();
	test_signal_mid_save();
	test_load();
	test_streamed();
	cmd = xasprintf("chmod -R u+w '%s'; rm -rf '%s'", dir, dir);
	if (system(cmd) != 0)
		fprintf(stderr, "could not remove %s\n", dir);
	free(cmd);
	return check_done();
}
