/*
 * cli/run.c - `benchtop run LAB [-e COMMANDS]... [-f SCRIPT]... [-o FILE]
 * [--seed N]`: the commands on a virtual clock, as fast as the machine goes.
 * Sources run in the order given. A bad command stops the run with
 * SOURCE:LINE: message and status 1; with -o the session so far is saved
 * all the same.
 */
#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../saves/class.h"
#include "../saves/live.h"
#include "../engine/bench.h"
#include "../saves/session_file.h"
#include "cli.h"
#include "../tui/output.h"

char *cli_slurp(const char *path, size_t *len, char **cause)
{
	FILE *f = stdin;
	strbuf b;
	char buf[65536];
	size_t n;

	/* A named script must be a regular file: a FIFO would wait for a
	 * writer without end. A pipe is read with -f -. */
	if (strcmp(path, "-") != 0) {
		char *why = NULL;
		int fd = open_regular_file(path, &why);

		if (fd < 0 || !(f = fdopen(fd, "rb"))) {
			*cause = why ? xasprintf("%s%s", why,
						 strstr(why, "FIFO") ? " (use -f - to read a pipe)" : "")
				     : xasprintf("%s: %s", path, strerror(errno));
			free(why);
			if (fd >= 0)
				close(fd);
			return NULL;
		}
	}
	sb_init(&b);
	while ((n = fread(buf, 1, sizeof buf, f)) > 0) {
		if (b.len + n > (size_t)256 << 20) {
			*cause = xasprintf("%s: larger than 256 MiB", path);
			sb_free(&b);
			if (f != stdin)
				fclose(f);
			return NULL;
		}
		sb_addn(&b, buf, n);
	}
	if (ferror(f)) {
		*cause = xasprintf("%s: %s", path, strerror(errno));
		sb_free(&b);
		if (f != stdin)
			fclose(f);
		return NULL;
	}
	if (f != stdin)
		fclose(f);
	if (len)
		*len = b.len;
	return sb_take(&b);
}

static const char run_usage[] =
    "usage: benchtop run LAB [-e COMMANDS]... [-f SCRIPT]... [-o FILE] [--seed N]\n";

int cli_run(int argc, char **argv)
{
	const lab_ops *lab;
	const char *outarg = NULL;
	char *outpath;
	unsigned long seed = 1;
	eng_bench *b;
	char *cause = NULL;
	int rc = 0;
	strbuf out;

	if (argc < 1)
		return cli_usage_error(run_usage, "run needs a bench (benchtop list shows them)");
	lab = lab_find(argv[0]);
	if (!lab) {
		out_error("benchtop: no bench called '%s' (benchtop list shows them)\n", argv[0]);
		return EXIT_USAGE;
	}
	/* First pass: options that shape the bench. */
	for (int i = 1; i < argc; i++) {
		if (strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "-e") == 0 ||
		    strcmp(argv[i], "-f") == 0) {
			if (i + 1 >= argc)
				return cli_usage_error(run_usage, "run: %s needs %s", argv[i],
						       argv[i][1] == 'o'   ? "a FILE to save to"
						       : argv[i][1] == 'e' ? "COMMANDS"
									   : "a SCRIPT file");
			if (argv[i][1] == 'o')
				outarg = argv[i + 1];
			i++;
		} else if (strcmp(argv[i], "--seed") == 0) {
			int bad = cli_seed_arg(run_usage, "run: ", argc, argv, &i, &seed);

			if (bad)
				return bad;
		} else {
			return cli_usage_error(run_usage, "run: unknown option %s", argv[i]);
		}
	}
	b = class_bench_new(lab, seed, &cause);
	if (!b) {
		out_error("benchtop: %s\n", cause);
		free(cause);
		return 1;
	}
	outpath = outarg ? cli_path(outarg) : NULL;
	sb_init(&out);
	for (int i = 1; i < argc && !rc && !b->quit; i++) {
		char *text = NULL;
		const char *source = NULL;
		size_t len = 0;

		if (strcmp(argv[i], "-e") == 0) {
			text = xstrdup(argv[++i]);
			len = strlen(text);
			source = "-e";
		} else if (strcmp(argv[i], "-f") == 0) {
			char *path = cli_path(argv[++i]);

			/* Messages name the script as typed. */
			source = argv[i];
			text = cli_slurp(path, &len, &cause);
			free(path);
			if (strcmp(source, "-") == 0)
				source = "stdin";
			if (!text) {
				out_error("benchtop: %s\n", cause);
				free(cause);
				cause = NULL;
				rc = 1;
				break;
			}
		} else {
			i++;
			continue;
		}
		rc = bench_run_text(b, source, text, len, 1, &out, &cause);
		out_print(stdout, out.s, out.len);
		sb_clear(&out);
		free(text);
		if (rc) {
			fflush(stdout);
			out_error("%s\n", cause);
			free(cause);
			cause = NULL;
			rc = 1;
		}
	}
	fflush(stdout);
	/* A batch run is short: its state once, at its end ("left" follows at exit). */
	live_update(b, live_clock());
	if (outpath) {
		if (session_save(b->sess, outpath, &cause)) {
			out_error("benchtop: %s\n", cause);
			free(cause);
			rc = 1;
		}
	}
	sb_free(&out);
	free(outpath);
	bench_free(b);
	return rc;
}
