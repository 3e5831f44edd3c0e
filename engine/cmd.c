/*
 * engine/cmd.c - the lexical side of the command language: lines into
 * statements, statements into words. '#' starts a comment, ';' separates
 * statements, double quotes group words (a label with spaces) and protect
 * both; a backslash inside quotes escapes the next character.
 */
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "util.h"

size_t cmd_split(const char *line, char ***stmts)
{
	size_t n = 0;
	char **v = NULL;
	strbuf cur;
	int quoted = 0;

	sb_init(&cur);
	for (const char *p = line;; p++) {
		int end = *p == '\0' || *p == '\n' || (!quoted && (*p == ';' || *p == '#'));

		if (end) {
			const char *s = cur.s;
			size_t len = cur.len;

			while (len && (*s == ' ' || *s == '\t' || *s == '\r'))
				s++, len--;
			while (len && (s[len - 1] == ' ' || s[len - 1] == '\t' || s[len - 1] == '\r'))
				len--;
			if (len) {
				char *st = xmalloc(len + 1);

				memcpy(st, s, len);
				st[len] = '\0';
				v = xrealloc(v, (n + 1) * sizeof *v);
				v[n++] = st;
			}
			sb_clear(&cur);
			if (*p == '#') /* the rest of the line is a comment */
				while (p[1] && p[1] != '\n')
					p++;
			if (*p == '\0')
				break;
			continue;
		}
		if (*p == '"')
			quoted = !quoted;
		else if (quoted && *p == '\\' && p[1]) {
			sb_addc(&cur, *p++);
		}
		sb_addc(&cur, *p);
	}
	sb_free(&cur);
	*stmts = v;
	return n;
}

int cmd_words(const char *stmt, char ***words)
{
	char **v = NULL;
	int n = 0;
	const char *p = stmt;

	*words = NULL;
	for (;;) {
		strbuf w;
		int quoted = 0, any = 0;

		while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n')
			p++;
		if (!*p)
			break;
		sb_init(&w);
		for (; *p; p++) {
			if (*p == '"') {
				quoted = !quoted;
				any = 1;
				continue;
			}
			if (quoted && *p == '\\' && p[1]) {
				sb_addc(&w, *++p);
				continue;
			}
			if (!quoted && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n'))
				break;
			sb_addc(&w, *p);
			any = 1;
		}
		if (quoted) {
			sb_free(&w);
			cmd_free_words(n, v);
			return -1;
		}
		if (any) {
			v = xrealloc(v, (size_t)(n + 1) * sizeof *v);
			v[n++] = sb_take(&w);
		} else {
			sb_free(&w);
		}
	}
	*words = v;
	return n;
}

void cmd_free_words(int n, char **words)
{
	for (int i = 0; i < n; i++)
		free(words[i]);
	free(words);
}
