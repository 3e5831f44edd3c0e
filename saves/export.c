/*
 * saves/export.c - CSV export. See export.h.
 *
 * readings.csv has one column per field name seen in any reading, in the
 * order first seen, so readings from different set-ups (one with a hanger
 * load, one with a trace) share a table; a cell is empty where a reading
 * lacks the field. Each file is written whole with save_atomic, so a
 * spreadsheet never opens half a file.
 */
#include "export.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "session_file.h"

/* RFC 4180 quoting, only where a cell needs it. */
static void csv_cell(strbuf *out, const char *s)
{
	if (!strpbrk(s, ",\"\r\n") && s[0] != ' ' && (!*s || s[strlen(s) - 1] != ' ')) {
		sb_add(out, s);
		return;
	}
	sb_addc(out, '"');
	for (; *s; s++) {
		if (*s == '"')
			sb_addc(out, '"');
		sb_addc(out, *s);
	}
	sb_addc(out, '"');
}

/* A number, or an empty cell when it is not finite: "nan" would turn a
 * spreadsheet column into text. */
static void csv_number(strbuf *out, double v)
{
	if (isfinite(v))
		sb_printf(out, "%.10g", v);
}

static int make_dirs(const char *dir, char **cause)
{
	char *p = xstrdup(dir);
	struct stat st;
	int rc = 0;

	if (!*dir) {
		free(p);
		*cause = xstrdup("export needs a directory name");
		return -1;
	}
	for (char *s = p + 1; rc == 0; s++) {
		char c = *s;

		if (c != '/' && c != '\0')
			continue;
		*s = '\0';
		if (mkdir(p, 0755) && !(errno == EEXIST && stat(p, &st) == 0 && S_ISDIR(st.st_mode))) {
			*cause = xasprintf("cannot create directory %s: %s", p,
					   errno == EEXIST ? "a file is in the way" : strerror(errno));
			rc = -1;
		}
		*s = c;
		if (c == '\0')
			break;
	}
	free(p);
	return rc;
}

/* Every field name in any reading, in the order first seen. */
static size_t field_names(const eng_session *s, const char ***names)
{
	size_t n = 0, cap = 16;

	*names = xmalloc(cap * sizeof **names);
	for (size_t i = 0; i < s->nreadings; i++)
		for (size_t j = 0; j < s->readings[i]->nfields; j++) {
			const char *name = s->readings[i]->fields[j].name;
			size_t k = 0;

			while (k < n && strcmp((*names)[k], name) != 0)
				k++;
			if (k < n)
				continue;
			if (n == cap)
				*names = xrealloc(*names, (cap *= 2) * sizeof **names);
			(*names)[n++] = name;
		}
	return n;
}

static void readings_table(const eng_session *s, strbuf *csv)
{
	const char **names;
	size_t n = field_names(s, &names);

	sb_add(csv, "n,t_s,label");
	for (size_t k = 0; k < n; k++) {
		sb_addc(csv, ',');
		csv_cell(csv, names[k]);
	}
	sb_addc(csv, '\n');
	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];

		sb_printf(csv, "%zu,%.3f,", i + 1, (double)r->tick / LAB_TICKS_PER_S);
		csv_cell(csv, r->label ? r->label : "");
		for (size_t k = 0; k < n; k++) {
			const lab_field *f = reading_field(r, names[k]);

			sb_addc(csv, ',');
			if (f && f->text)
				csv_cell(csv, f->text);
			else if (f)
				csv_number(csv, f->value);
		}
		sb_addc(csv, '\n');
	}
	free(names);
}

static void trace_table(const lab_trace *t, strbuf *csv)
{
	double *v = trace_values(t); /* the trace is kept packed: see lab_trace */

	for (size_t c = 0; c < t->ncols; c++) {
		if (c)
			sb_addc(csv, ',');
		csv_cell(csv, t->cols[c]);
	}
	sb_addc(csv, '\n');
	for (size_t r = 0; r < t->nrows; r++) {
		for (size_t c = 0; c < t->ncols; c++) {
			if (c)
				sb_addc(csv, ',');
			csv_number(csv, v[r * t->ncols + c]);
		}
		sb_addc(csv, '\n');
	}
	free(v);
}

/* A trace name made safe as part of a file name. */
static void file_word(strbuf *out, const char *name)
{
	for (; *name; name++) {
		unsigned char c = (unsigned char)*name;

		sb_addc(out, c > ' ' && c != '/' && c != '\\' && c != 0x7f ? (char)c : '_');
	}
}

static int write_csv(const char *path, const strbuf *csv, strbuf *out, char **cause)
{
	if (save_atomic(path, csv->s, csv->len, cause))
		return -1;
	sb_printf(out, "wrote %s\n", path);
	return 0;
}

int export_csv(const eng_session *s, const char *dir, strbuf *out, char **cause)
{
	strbuf csv, path;
	int rc;

	if (make_dirs(dir, cause))
		return -1;
	sb_init(&csv);
	sb_init(&path);
	readings_table(s, &csv);
	sb_printf(&path, "%s/readings.csv", dir);
	rc = write_csv(path.s, &csv, out, cause);
	for (size_t i = 0; i < s->nreadings && rc == 0; i++)
		for (size_t j = 0; j < s->readings[i]->ntraces && rc == 0; j++) {
			const lab_trace *t = s->readings[i]->traces[j];

			sb_clear(&csv);
			sb_clear(&path);
			trace_table(t, &csv);
			sb_printf(&path, "%s/reading-%zu-", dir, i + 1);
			file_word(&path, t->name);
			sb_add(&path, ".csv");
			rc = write_csv(path.s, &csv, out, cause);
		}
	sb_free(&csv);
	sb_free(&path);
	return rc;
}
