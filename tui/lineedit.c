/* tui/lineedit.c - see lineedit.h. */
#include "lineedit.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <readline/history.h>
#include <readline/readline.h>

#include "../engine/bench.h"
#include "../saves/autosave.h"

#define HISTORY_KEEP 1000

static const lab_ops *cur_lab;

static void add(char ***v, size_t *n, const char *s, const char *text)
{
	if (strncmp(s, text, strlen(text)) != 0)
		return;
	for (size_t i = 0; i < *n; i++)
		if (strcmp((*v)[i], s) == 0)
			return;
	*v = xrealloc(*v, (*n + 2) * sizeof **v);
	(*v)[(*n)++] = xstrdup(s);
	(*v)[*n] = NULL;
}

/* The --words of a usage, "[--json]", for BENCH_COMPLETE_OPTION. */
static void add_options(char ***v, size_t *n, const char *usage, const char *text)
{
	for (const char *p = usage; (p = strstr(p, "--")); p += 2) {
		char opt[32];

		snprintf(opt, sizeof opt, "%.*s", (int)strcspn(p, " |]"), p);
		add(v, n, opt, text);
	}
}

char **lineedit_candidates(const lab_ops *lab, const char *line, int start, const char *text)
{
	char **v = NULL, first[32] = "", second[32] = "";
	size_t n = 0;
	int words = 0;
	const char *p = line;
	const bench_cmd *c;

	/* Which word of its statement is being completed, and what the
	 * statement's first two words were. */
	while (p < line + start) {
		size_t k;

		while (p < line + start && (*p == ' ' || *p == '\t' || *p == ';')) {
			if (*p == ';')
				words = 0;
			p++;
		}
		if (p >= line + start)
			break;
		k = strcspn(p, " \t;");
		if (words == 0)
			snprintf(first, sizeof first, "%.*s", (int)(k < 31 ? k : 31), p);
		else if (words == 1)
			snprintf(second, sizeof second, "%.*s", (int)(k < 31 ? k : 31), p);
		words++;
		p += k;
	}
	if (words == 0) {
		/* Each command once, by its name: an alias would only double
		 * the list. */
		for (size_t i = 0; i < bench_ncmds; i++)
			add(&v, &n, bench_cmds[i].name, text);
		for (size_t i = 0; i < lab->nactions; i++)
			add(&v, &n, lab->actions[i].name, text);
		return v;
	}
	c = bench_cmd_find(first);
	if (!c)
		return NULL;
	if (words == 1) {
		switch (c->complete) {
		case BENCH_COMPLETE_PARAM:
		case BENCH_COMPLETE_SETTING:
			for (size_t i = 0; i < lab->nparams; i++)
				add(&v, &n, lab->params[i].name, text);
			break;
		case BENCH_COMPLETE_TOPIC:
			for (size_t i = 0; i < lab->nparams; i++)
				add(&v, &n, lab->params[i].name, text);
			for (size_t i = 0; i < bench_ncmds; i++)
				add(&v, &n, bench_cmds[i].name, text);
			for (size_t i = 0; i < lab->nactions; i++)
				add(&v, &n, lab->actions[i].name, text);
			add(&v, &n, "sheet", text);
			break;
		case BENCH_COMPLETE_OPTION:
			add_options(&v, &n, c->usage, text);
			break;
		case BENCH_COMPLETE_NOTHING:
			break;
		}
	} else if (words == 2 && c->complete == BENCH_COMPLETE_SETTING) {
		/* A choice parameter completes its names. */
		int i = lab_param_index(lab, second);

		if (i >= 0 && lab->params[i].choices)
			for (size_t k = 0; lab->params[i].choices[k]; k++)
				add(&v, &n, lab->params[i].choices[k], text);
	}
	return v;
}

static char *no_files(const char *text, int state)
{
	(void)text;
	(void)state;
	return NULL;
}

static char **complete(const char *text, int start, int end)
{
	char **v, **m;
	size_t n = 0;

	(void)end;
	rl_attempted_completion_over = 1;
	v = lineedit_candidates(cur_lab, rl_line_buffer, start, text);
	if (!v)
		return NULL;
	while (v[n])
		n++;
	/* readline wants the common prefix first, then the matches, in
	 * memory it frees with free(). */
	m = malloc((n + 2) * sizeof *m);
	if (!m)
		return NULL;
	if (n == 1) {
		m[0] = v[0];
		m[1] = NULL;
	} else {
		size_t k = strlen(v[0]);

		for (size_t i = 1; i < n; i++) {
			size_t j = 0;

			while (j < k && v[i][j] == v[0][j])
				j++;
			k = j;
		}
		m[0] = strndup(v[0], k);
		for (size_t i = 0; i < n; i++)
			m[i + 1] = v[i];
		m[n + 1] = NULL;
	}
	free(v);
	return m;
}

void lineedit_init(const lab_ops *lab)
{
	cur_lab = lab;
	rl_readline_name = "benchtop";
	rl_attempted_completion_function = complete;
	rl_completion_entry_function = no_files;
	rl_basic_word_break_characters = " \t;";
}

/* The history file, when it is a regular file or not there yet: readline
 * opens it plainly, so a FIFO put in its place would block the start (and
 * the end) of every session for good. */
static char *history_file(void)
{
	char *cause = NULL, *dir = data_dir(&cause), *path;
	struct stat st;

	free(cause);
	if (!dir)
		return NULL;
	path = xasprintf("%s/history", dir);
	free(dir);
	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
		free(path);
		return NULL;
	}
	return path;
}

void lineedit_history_load(void)
{
	char *path = history_file();

	if (path)
		read_history(path);
	free(path);
}

void lineedit_history_save(void)
{
	char *path = history_file();

	if (path) {
		write_history(path);
		history_truncate_file(path, HISTORY_KEEP);
	}
	free(path);
}
