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

char **lineedit_candidates(const lab_ops *lab, const char *line, int start, const char *text)
{
	char **v = NULL, first[32] = "";
	size_t n = 0;
	int words = 0;
	const char *p = line;

	/* Which word is being completed, and what the first word was. */
	while (p < line + start) {
		while (p < line + start && (*p == ' ' || *p == '\t' || *p == ';'))
			p++;
		if (p >= line + start)
			break;
		if (words == 0 || p[-1] == ';') {
			size_t k = strcspn(p, " \t;");

			words = 0;
			snprintf(first, sizeof first, "%.*s", (int)(k < 31 ? k : 31), p);
		}
		words++;
		p += strcspn(p, " \t;");
	}
	if (words == 0) {
		for (size_t i = 0; bench_commands[i]; i++)
			add(&v, &n, bench_commands[i], text);
		for (size_t i = 0; i < lab->nactions; i++)
			add(&v, &n, lab->actions[i].name, text);
	} else if (words == 1 && (!strcmp(first, "set") || !strcmp(first, "get") ||
				  !strcmp(first, "help"))) {
		for (size_t i = 0; i < lab->nparams; i++)
			add(&v, &n, lab->params[i].name, text);
		if (!strcmp(first, "help")) {
			for (size_t i = 0; bench_commands[i]; i++)
				add(&v, &n, bench_commands[i], text);
			for (size_t i = 0; i < lab->nactions; i++)
				add(&v, &n, lab->actions[i].name, text);
			add(&v, &n, "sheet", text);
		}
	} else if (words == 2 && !strcmp(first, "set")) {
		/* A choice parameter completes its names. */
		char name[32];
		const char *q = line;
		int i;

		while (*q == ' ' || *q == '\t')
			q++;
		q += strcspn(q, " \t");
		q += strspn(q, " \t");
		snprintf(name, sizeof name, "%.*s", (int)strcspn(q, " \t"), q);
		i = lab_param_index(lab, name);
		if (i >= 0 && lab->params[i].choices)
			for (size_t k = 0; lab->params[i].choices[k]; k++)
				add(&v, &n, lab->params[i].choices[k], text);
	} else if (words == 1 && !strcmp(first, "analyze")) {
		add(&v, &n, "--json", text);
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
