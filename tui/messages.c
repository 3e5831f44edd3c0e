/* tui/messages.c - see messages.h. */
#include "messages.h"

#include <stdlib.h>
#include <string.h>

#include "../engine/lab.h"
#include "../engine/util.h"
#include "screen.h"

typedef struct entry {
	long tick;
	int error;
	char *text;
} entry;

struct messages {
	entry e[MESSAGES_KEEP]; /* a ring: the oldest at first */
	size_t first, n;
};

messages *messages_new(void)
{
	return xcalloc(1, sizeof(messages));
}

void messages_free(messages *m)
{
	if (!m)
		return;
	for (size_t i = 0; i < m->n; i++)
		free(m->e[(m->first + i) % MESSAGES_KEEP].text);
	free(m);
}

void messages_add(messages *m, long tick, const char *text, int error)
{
	size_t len = strlen(text);
	entry *e;

	while (len && text[len - 1] == '\n')
		len--;
	if (!len)
		return;
	if (m->n == MESSAGES_KEEP) {
		free(m->e[m->first].text);
		m->first = (m->first + 1) % MESSAGES_KEEP;
		m->n--;
	}
	e = &m->e[(m->first + m->n) % MESSAGES_KEEP];
	e->tick = tick;
	e->error = error;
	e->text = xmalloc(len + 1);
	memcpy(e->text, text, len);
	e->text[len] = '\0';
	m->n++;
}

size_t messages_count(const messages *m)
{
	return m->n;
}

char *messages_text(const messages *m)
{
	strbuf b;

	sb_init(&b);
	if (!m->n)
		sb_add(&b, "No messages yet.\n");
	for (size_t i = 0; i < m->n; i++) {
		const entry *e = &m->e[(m->first + i) % MESSAGES_KEEP];

		/* A table's later lines under its first, so that the time
		 * column reads down the pane. */
		sb_printf(&b, "t=%9.3f s  %s", (double)e->tick / LAB_TICKS_PER_S,
			  e->error ? "error: " : "");
		for (const char *p = e->text; *p; p++) {
			sb_addc(&b, *p);
			if (*p == '\n')
				sb_add(&b, "               ");
		}
		sb_addc(&b, '\n');
	}
	return sb_take(&b);
}

/* Columns of the n bytes at s as the screen shows them. */
static int cols(const char *s, size_t n)
{
	char *t = xmalloc(n + 1);
	int w;

	memcpy(t, s, n);
	t[n] = '\0';
	w = screen_width(t);
	free(t);
	return w;
}

int messages_wrap(const char *text, int w, size_t *off, size_t *len, int max)
{
	size_t i = 0, n = strlen(text);
	int rows = 0;

	if (w < 1)
		w = 1;
	while (i < n || rows == 0) {
		size_t end = i, cut;

		/* The longest run of whole characters from i that fits. */
		while (end < n) {
			size_t k = end + 1;

			while (k < n && ((unsigned char)text[k] & 0xc0) == 0x80)
				k++;
			if (cols(text + i, k - i) > w)
				break;
			end = k;
		}
		cut = end;
		if (end < n) {
			for (size_t j = end; j > i; j--)
				if (text[j] == ' ') {
					cut = j;
					break;
				}
			if (cut == end && end == i) /* one character wider than w */
				cut = end + 1;
		}
		if (rows < max && off) {
			off[rows] = i;
			len[rows] = cut - i;
		}
		rows++;
		i = cut;
		while (i < n && text[i] == ' ')
			i++;
		if (i >= n)
			break;
	}
	return rows;
}
