/*
 * tests/bench/bench_memory.c - the memory a whole free lab holds: a bench
 * with the spring test and N releases, each trace recorded (300 mm of paper
 * at 50 mm/s), as a student's session of a lab class has them. Prints the
 * process's peak resident size (VmHWM) at start and with the lab in it, and
 * what the traces hold.
 *
 *   bench_memory [N]   N releases, 100 by default
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/bench.h"
#include "../../labs/lab.h"

/* A line of /proc/self/status, in kB; -1 if it cannot be read. */
static long status_kb(const char *key)
{
	FILE *f = fopen("/proc/self/status", "r");
	char line[256];
	long kb = -1;
	size_t n = strlen(key);

	if (!f)
		return -1;
	while (fgets(line, sizeof line, f))
		if (strncmp(line, key, n) == 0 && line[n] == ':')
			kb = atol(line + n + 1);
	fclose(f);
	return kb;
}

int main(int argc, char **argv)
{
	int n = argc > 1 ? atoi(argv[1]) : 100;
	long start_kb = status_kb("VmHWM"), peak_kb;
	char *cause = NULL;
	eng_bench *b = bench_new(lab_find("free"), 1, &cause);
	strbuf script, out;
	size_t traces = 0, ntraces = 0;

	if (!b) {
		fprintf(stderr, "bench_memory: %s\n", cause);
		return 1;
	}
	sb_init(&script);
	sb_init(&out);
	for (int kg = 1; kg <= 5; kg++)
		sb_printf(&script, "hang %d; record\n", kg);
	sb_add(&script, "hang 0\n");
	for (int i = 0; i < n; i++)
		sb_printf(&script, "set M %g; release 15; wait 6.5; record\n", 0.2 * (i % 6));
	if (bench_run_text(b, "bench", script.s, script.len, 1, &out, &cause)) {
		fprintf(stderr, "bench_memory: %s\n", cause);
		return 1;
	}
	peak_kb = status_kb("VmHWM");
	for (size_t i = 0; i < b->sess->nreadings; i++)
		for (size_t j = 0; j < b->sess->readings[i]->ntraces; j++) {
			traces += trace_bytes(b->sess->readings[i]->traces[j]);
			ntraces++;
		}
	printf("free lab, %zu readings (%zu traces of 300 mm): peak %.1f MB (%.1f MB at start); "
	       "the traces hold %.2f MB, %.1f kB each\n",
	       b->sess->nreadings, ntraces, peak_kb / 1024.0, start_kb / 1024.0, traces / 1048576.0,
	       ntraces ? traces / 1024.0 / (double)ntraces : 0.0);
	sb_free(&script);
	sb_free(&out);
	bench_free(b);
	return 0;
}
