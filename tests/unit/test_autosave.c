/*
 * tests/unit/test_autosave.c - autosave slots: a second process on the same
 * bench and data directory gets autosave-LAB-2.bts and is told who holds
 * the first; a slot whose holder died is free again; a slot given up is
 * taken by the next; no data directory is a clear failure; data_dir_set
 * moves them all to a directory of its own.
 *
 * fcntl locks belong to a process, so the other benchtop is a child
 * process, stepped through pipes.
 */
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "../engine/util.h"
#include "../saves/autosave.h"
#include "check.h"

static char dir[] = "/tmp/benchtop-slots.XXXXXX";

/* What a child reports of its claim: the slot number, the pid it was told
 * of, the file name. */
typedef struct claim_report {
	int rc, n;
	char note[256], path[512];
} claim_report;

/* Forks a child that claims a slot of free, reports it on a pipe and then
 * holds it until told to go (a byte on the other pipe) or is killed. */
static pid_t claimer(int *report_fd, int *go_fd)
{
	int rep[2], go[2];
	pid_t pid;

	if (pipe(rep) || pipe(go))
		return -1;
	pid = fork();
	if (pid == 0) {
		autosave_slot slot;
		claim_report r;
		char *note = NULL, *cause = NULL, c;

		memset(&r, 0, sizeof r);
		r.rc = autosave_claim("free", &slot, &note, &cause);
		r.n = slot.n;
		snprintf(r.note, sizeof r.note, "%s", note ? note : cause ? cause : "");
		snprintf(r.path, sizeof r.path, "%s", slot.path ? slot.path : "");
		if (write(rep[1], &r, sizeof r) != (ssize_t)sizeof r)
			_exit(2);
		if (read(go[0], &c, 1) < 0)
			_exit(3);
		autosave_release(&slot);
		_exit(0);
	}
	close(rep[1]);
	close(go[0]);
	*report_fd = rep[0];
	*go_fd = go[1];
	return pid;
}

static int report(int fd, claim_report *r)
{
	return read(fd, r, sizeof *r) == (ssize_t)sizeof *r;
}

static void finish_child(pid_t pid, int report_fd, int go_fd)
{
	if (write(go_fd, "x", 1) < 0)
		kill(pid, SIGKILL);
	waitpid(pid, NULL, 0);
	close(report_fd);
	close(go_fd);
}

static void test_slots(void)
{
	autosave_slot mine;
	claim_report r;
	char *note = NULL, *cause = NULL, *want, *pid_text;
	int rep, go, rc;
	pid_t pid;
	struct stat st;

	rc = autosave_claim("free", &mine, &note, &cause);
	want = xasprintf("%s/benchtop/autosave-free.bts", dir);
	check(rc == 0 && mine.n == 1 && !strcmp(mine.path, want) && !note,
	      "the first benchtop gets autosave-free.bts, with nothing to say (%s)",
	      mine.path ? mine.path : cause);
	free(want);
	want = xasprintf("%s/benchtop/autosave-free.lock", dir);
	check(stat(want, &st) == 0 && S_ISREG(st.st_mode), "its lock file is there: %s", want);
	free(want);

	pid = claimer(&rep, &go);
	check(pid > 0 && report(rep, &r), "a second process claimed a slot");
	want = xasprintf("%s/benchtop/autosave-free-2.bts", dir);
	pid_text = xasprintf("in benchtop pid %ld:", (long)getpid());
	check(r.rc == 0 && r.n == 2 && !strcmp(r.path, want),
	      "the second gets autosave-free-2.bts (%s)", r.path);
	check(strstr(r.note, "free is also open") && strstr(r.note, pid_text) &&
		  strstr(r.note, "autosaving to autosave-free-2.bts"),
	      "and is told who has the first and where it autosaves: %s", r.note);
	finish_child(pid, rep, go);
	free(want);
	free(pid_text);

	/* A holder that dies without a word (kill -9) leaves its lock file
	 * behind, but not its lock. */
	autosave_release(&mine);
	pid = claimer(&rep, &go);
	rc = pid > 0 && report(rep, &r);
	check(rc && r.n == 1, "with the first given up, the next takes it (slot %d)", r.n);
	kill(pid, SIGKILL);
	waitpid(pid, NULL, 0);
	close(rep);
	close(go);
	free(note);
	note = NULL;
	rc = autosave_claim("free", &mine, &note, &cause);
	check(rc == 0 && mine.n == 1 && !note,
	      "a slot whose holder was killed is taken over at once (slot %d)", mine.n);

	/* Two others: the third process gets slot 3. */
	{
		int rep2, go2;
		pid_t p2;
		claim_report r2;

		int got;

		pid = claimer(&rep, &go);
		report(rep, &r);
		p2 = claimer(&rep2, &go2);
		got = p2 > 0 && report(rep2, &r2);
		check(got && r.n == 2 && r2.n == 3 && strstr(r2.note, "autosave-free-3.bts"),
		      "a third benchtop gets autosave-free-3.bts (%d, %d)", r.n, r2.n);
		finish_child(p2, rep2, go2);
		finish_child(pid, rep, go);
	}
	autosave_release(&mine);
	autosave_release(&mine); /* twice is harmless */
	free(note);
	free(cause);
}

static void test_set_aside_slot(void)
{
	char *path = xasprintf("%s/benchtop/autosave-free-2.bts", dir), *cause = NULL, *to;
	FILE *f = fopen(path, "w");

	if (f) {
		fputs("two\n", f);
		fclose(f);
	}
	to = autosave_set_aside_path(path, &cause);
	check(to && strstr(to, "/autosave-free-2-") && access(to, F_OK) == 0 &&
		  access(path, F_OK) != 0,
	      "a slot's autosave is set aside under its own name: %s", to ? to : cause);
	free(to);
	free(cause);
	free(path);
}

static void test_no_data_dir(void)
{
	char *file = xasprintf("%s/plain-file", dir), *note = NULL, *cause = NULL;
	autosave_slot slot;
	FILE *f = fopen(file, "w");
	int rc;

	if (f)
		fclose(f);
	/* A data directory whose parent is a file: even root cannot make it. */
	setenv("XDG_DATA_HOME", file, 1);
	rc = autosave_claim("free", &slot, &note, &cause);
	check(rc == -1 && !slot.path && slot.fd == -1 && cause && strstr(cause, "cannot create"),
	      "no data directory: the claim fails and says why (%s)", cause ? cause : "claimed");
	autosave_release(&slot);
	setenv("XDG_DATA_HOME", dir, 1);
	free(cause);
	free(note);
	free(file);
}

/* data_dir_set (the kiosk's per-name directory): the data directory, the
 * autosave slots and their locks move there, made with its parents, and
 * NULL gives the XDG one back. */
static void test_data_dir_set(void)
{
	char *own = xasprintf("%s/benchtop/kiosk/alice", dir), *got, *cause = NULL, *note = NULL;
	char *want = xasprintf("%s/autosave-free.bts", own);
	autosave_slot slot;
	struct stat st;
	int rc;

	data_dir_set(own);
	got = data_dir(&cause);
	check(got && strcmp(got, own) == 0 && stat(own, &st) == 0 && S_ISDIR(st.st_mode),
	      "data_dir_set: data_dir is %s, made (%s)", own, got ? got : cause);
	free(got);
	rc = autosave_claim("free", &slot, &note, &cause);
	check(rc == 0 && slot.n == 1 && strcmp(slot.path, want) == 0,
	      "the first slot is in the name's own directory: %s", slot.path ? slot.path : cause);
	autosave_release(&slot);
	free(note);
	data_dir_set(NULL);
	got = data_dir(&cause);
	free(want);
	want = xasprintf("%s/benchtop", dir);
	check(got && strcmp(got, want) == 0, "data_dir_set(NULL): the XDG one again (%s)",
	      got ? got : cause);
	free(got);
	free(want);
	free(own);
}

int main(void)
{
	char *cmd;

	if (!mkdtemp(dir)) {
		perror("mkdtemp");
		return 1;
	}
	setenv("XDG_DATA_HOME", dir, 1);
	test_slots();
	test_set_aside_slot();
	test_no_data_dir();
	test_data_dir_set();
	cmd = xasprintf("rm -rf '%s'", dir);
	if (system(cmd) != 0)
		fprintf(stderr, "could not remove %s\n", dir);
	free(cmd);
	return check_done();
}
