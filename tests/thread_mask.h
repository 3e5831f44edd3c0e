/*
 * tests/thread_mask.h - what /proc says of one of this process's threads,
 * found by the name it gave itself (engine/thread.h: eng_thread_name): the
 * signals it blocks. For the unit tests of the threads.
 */
#ifndef TEST_THREAD_MASK_H
#define TEST_THREAD_MASK_H

#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* The blocked-signal mask of this process's thread called name, from
 * /proc; 0 when there is none. */
static int thread_mask(const char *name, unsigned long long *mask)
{
	DIR *d = opendir("/proc/self/task");
	struct dirent *e;
	int found = 0;

	while (d && !found && (e = readdir(d))) {
		char path[300], line[256];
		FILE *f;
		int named = 0;

		if (e->d_name[0] == '.')
			continue;
		snprintf(path, sizeof path, "/proc/self/task/%s/status", e->d_name);
		if (!(f = fopen(path, "r")))
			continue;
		while (fgets(line, sizeof line, f)) {
			if (strncmp(line, "Name:", 5) == 0)
				named = strstr(line, name) != NULL;
			if (named && strncmp(line, "SigBlk:", 7) == 0) {
				*mask = strtoull(line + 7, NULL, 16);
				found = 1;
			}
		}
		fclose(f);
	}
	if (d)
		closedir(d);
	return found;
}

static int blocked(unsigned long long mask, int sig)
{
	return (int)((mask >> (sig - 1)) & 1);
}

/* thread_mask, waiting up to 2 s for the thread to be there and named. */
static int thread_mask_wait(const char *name, unsigned long long *mask)
{
	for (int i = 0; i < 200; i++) {
		if (thread_mask(name, mask))
			return 1;
		usleep(10000);
	}
	return 0;
}

#endif
