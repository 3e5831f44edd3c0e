/*
 * saves/gradebook.c - what a grading gives the instructor: the gradebook as
 * CSV, JSON and a table, and each student's feedback. See grade.h; the
 * grading itself (reading, replaying, judging) is saves/grade.c.
 */
#include "grade.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../engine/text.h"
#include "../labs/lab.h"
#include "../labs/report.h"
#include "session_file.h"

static size_t marks_of(const gradebook *g, const char *login, size_t *of)
{
	size_t got = 0;

	*of = 0;
	for (size_t k = 0; k < g->nbenches; k++) {
		const grade_sub *s = grade_counted(g, login, g->benches[k]);

		*of += g->benches[k]->nanswers;
		for (size_t a = 0; s && a < s->nanswers; a++)
			got += (size_t)s->answers[a].mark;
	}
	return got;
}

/* ------------------------------------------------------------ CSV */

static void csv_field(strbuf *out, const char *s)
{
	/* a cell a spreadsheet would take for a formula is kept as text */
	int formula = strchr("=+-@", s[0]) && s[0], quote = formula || strpbrk(s, ",\"\r\n");

	if (!quote) {
		sb_add(out, s);
		return;
	}
	sb_addc(out, '"');
	if (formula)
		sb_addc(out, '\'');
	for (; *s; s++) {
		if (*s == '"')
			sb_addc(out, '"');
		sb_addc(out, *s);
	}
	sb_addc(out, '"');
}

static void csv_double(strbuf *out, double v)
{
	/* a negative value is a number, not a formula */
	sb_add_double(out, v);
}

void grade_csv(const gradebook *g, strbuf *out)
{
	sb_add(out, "login");
	for (size_t k = 0; k < g->nbenches; k++) {
		const lab_ops *lab = g->benches[k];

		sb_printf(out, ",%s.file", lab->id);
		for (size_t a = 0; a < lab->nanswers; a++)
			sb_printf(out, ",%s.%s,%s.%s.mark", lab->id, lab->answers[a].name, lab->id,
				  lab->answers[a].name);
		sb_printf(out, ",%s.late,%s.altered", lab->id, lab->id);
	}
	sb_add(out, ",marks,of\r\n");
	for (size_t i = 0; i < g->nstudents; i++) {
		const char *login = g->students[i].login;
		size_t of, got = marks_of(g, login, &of);

		csv_field(out, login);
		for (size_t k = 0; k < g->nbenches; k++) {
			const lab_ops *lab = g->benches[k];
			const grade_sub *s = grade_counted(g, login, lab);

			sb_addc(out, ',');
			if (s)
				csv_field(out, s->file);
			for (size_t a = 0; a < lab->nanswers; a++) {
				sb_addc(out, ',');
				if (s && s->answers[a].given)
					csv_double(out, s->answers[a].value);
				sb_printf(out, ",%d", s ? s->answers[a].mark : 0);
			}
			if (s)
				sb_printf(out, ",%d,%d", s->late, s->altered);
			else
				sb_add(out, ",,");
		}
		sb_printf(out, ",%zu,%zu\r\n", got, of);
	}
}

/* ------------------------------------------------------------ JSON */

/* A value the grade has (has), or null. */
static void json_value(json_writer *w, const char *key, int has, double v)
{
	jw_key(w, key);
	if (has)
		jw_exact(w, v);
	else
		jw_null(w);
}

void grade_json(const gradebook *g, strbuf *out)
{
	json_writer w;

	jw_init(&w, out);
	jw_obj(&w);
	jw_kstr(&w, "class", g->cls->name);
	jw_key(&w, "submissions");
	jw_arr(&w);
	for (size_t i = 0; i < g->nsubs; i++) {
		const grade_sub *s = &g->subs[i];

		jw_obj(&w);
		jw_kstr(&w, "login", s->login);
		jw_kstr(&w, "lab", s->lab->id);
		jw_kstr(&w, "file", s->file);
		jw_kbool(&w, "altered", s->altered);
		jw_kbool(&w, "late", s->late);
		jw_kbool(&w, "counts", s->counts);
		if (s->why)
			jw_kstr(&w, "why", s->why);
		jw_key(&w, "answers");
		jw_arr(&w);
		for (size_t a = 0; a < s->nanswers; a++) {
			const grade_answer *r = &s->answers[a];

			jw_obj(&w);
			jw_kstr(&w, "name", r->name);
			json_value(&w, "value", r->given, r->value);
			json_value(&w, "truth", r->has_truth, r->truth);
			json_value(&w, "own", r->has_own, r->own);
			jw_kint(&w, "mark", r->mark);
			jw_kbool(&w, "consistent", r->consistent);
			jw_obj_end(&w);
		}
		jw_arr_end(&w);
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_key(&w, "rejected");
	jw_arr(&w);
	for (size_t i = 0; i < g->nrejects; i++) {
		jw_obj(&w);
		jw_kstr(&w, "file", g->rejects[i].file);
		jw_kstr(&w, "why", g->rejects[i].why);
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_key(&w, "missing");
	jw_arr(&w);
	for (size_t i = 0; i < g->nstudents; i++) {
		int any = 0;

		for (size_t k = 0; k < g->nbenches && !any; k++)
			any = grade_counted(g, g->students[i].login, g->benches[k]) != NULL;
		if (!any)
			jw_str(&w, g->students[i].login);
	}
	jw_arr_end(&w);
	jw_obj_end(&w);
	sb_addc(out, '\n');
}

/* ------------------------------------------------------------ text */

void grade_text(const gradebook *g, strbuf *out)
{
	size_t nalt = 0, nlate = 0, w = 5;

	for (size_t i = 0; i < g->nsubs; i++) {
		nalt += (size_t)g->subs[i].altered;
		nlate += (size_t)g->subs[i].late;
	}
	for (size_t i = 0; i < g->nstudents; i++)
		if (strlen(g->students[i].login) > w)
			w = strlen(g->students[i].login);
	sb_printf(out, "class %s: %zu students, %zu submissions (%zu altered, %zu late), %zu "
		       "files rejected\n\n",
		  g->cls->name, g->nstudents, g->nsubs, nalt, nlate, g->nrejects);
	sb_printf(out, "%-*s", (int)w, "login");
	for (size_t k = 0; k < g->nbenches; k++)
		sb_printf(out, "  %-14s", g->benches[k]->id);
	sb_add(out, "  marks\n");
	for (size_t i = 0; i < g->nstudents; i++) {
		const char *login = g->students[i].login;
		size_t of, got = marks_of(g, login, &of);

		sb_printf(out, "%-*s", (int)w, login);
		for (size_t k = 0; k < g->nbenches; k++) {
			const grade_sub *s = grade_counted(g, login, g->benches[k]);
			char cell[64];

			if (!s) {
				snprintf(cell, sizeof cell, "-");
			} else {
				size_t m = 0;

				for (size_t a = 0; a < s->nanswers; a++)
					m += (size_t)s->answers[a].mark;
				snprintf(cell, sizeof cell, "%zu/%zu%s%s", m, s->nanswers,
					 s->altered ? " ALTERED" : "", s->late ? " late" : "");
			}
			sb_printf(out, "  %-14s", cell);
		}
		sb_printf(out, "  %zu/%zu%s\n", got, of,
			  g->students[i].on_roster ? "" : "  (not on the roster)");
	}
	if (nalt) {
		sb_add(out, "\naltered (no marks):\n");
		for (size_t i = 0; i < g->nsubs; i++)
			if (g->subs[i].altered)
				sb_printf(out, "  %s%s: %s\n", g->subs[i].file,
					  g->subs[i].counts ? "" : " (not the latest)", g->subs[i].why);
	}
	if (nlate) {
		char due[64];

		class_due_text(g->cls, due, sizeof due);
		sb_printf(out, "\nlate (after %s):\n", due);
		for (size_t i = 0; i < g->nsubs; i++)
			if (g->subs[i].late) {
				struct tm tm;
				char when[64];
				time_t t = g->subs[i].ctime.tv_sec;

				localtime_r(&t, &tm);
				strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", &tm);
				sb_printf(out, "  %s: landed %s\n", g->subs[i].file, when);
			}
	}
	if (g->nrejects) {
		sb_add(out, "\nrejected (not graded):\n");
		for (size_t i = 0; i < g->nrejects; i++)
			sb_printf(out, "  %s: %s\n", g->rejects[i].file, g->rejects[i].why);
	}
}

/* ------------------------------------------------------------ feedback */

static void feedback_answer(const lab_answer *la, const grade_answer *r, int reveal,
			    int altered, strbuf *out)
{
	const char *unit = la->unit && *la->unit ? la->unit : "";
	char tol[64];

	if (la->tol_abs > 0 && la->tol > 0)
		snprintf(tol, sizeof tol, "%g %% + %g %s", 100 * la->tol, la->tol_abs, unit);
	else if (la->tol_abs > 0)
		snprintf(tol, sizeof tol, "%g %s", la->tol_abs, unit);
	else
		snprintf(tol, sizeof tol, "%g %%", 100 * la->tol);
	sb_printf(out, "  %s (%s): ", la->name, la->help);
	if (!r->given) {
		sb_printf(out, "not given (answer %s VALUE): mark 0\n", la->name);
		return;
	}
	sb_add_double(out, r->value);
	sb_printf(out, "%s%s: mark %d of 1", *unit ? " " : "", unit, r->mark);
	if (altered) {
		/* nothing of the truth for a file made up: it is no oracle */
		sb_add(out, " (not graded)\n");
		return;
	}
	if (!r->has_truth) {
		sb_printf(out, " (no true value: %s)\n", r->truth_why);
	} else {
		double err = fabs(r->value - r->truth), band = la->tol * fabs(r->truth) + la->tol_abs;

		if (reveal) {
			sb_add(out, "; the rig's value is ");
			sb_add_double(out, r->truth);
			if (r->truth != 0)
				sb_printf(out, ", yours is %+.2f %% off", 100 * (r->value - r->truth) /
										fabs(r->truth));
			sb_printf(out, " (the tolerance: %s)\n", tol);
		} else if (r->within) {
			sb_printf(out, "; within the tolerance (%s)\n", tol);
		} else {
			/* how far, in tolerances, and not which way: no truth given */
			double k = band > 0 ? err / band : INFINITY;

			sb_printf(out, "; off by %s the tolerance (%s)\n",
				  k <= 2 ? "less than twice" : k <= 5 ? "two to five times" :
							      "more than five times",
				  tol);
		}
	}
	if (r->has_own)
		sb_printf(out, "    your own readings give %.6g%s%s through the bench's analysis: "
			       "your answer %s with them\n",
			  r->own, *unit ? " " : "", unit,
			  r->consistent ? "agrees" : "does not agree");
	else
		sb_printf(out, "    your own readings give no value: %s\n", r->own_why);
}

void grade_feedback(const gradebook *g, const char *login, int reveal, strbuf *out)
{
	size_t of, got = marks_of(g, login, &of);
	strbuf raw;

	sb_init(&raw);
	sb_printf(&raw, "benchtop: class %s, feedback for %s\n", g->cls->name, login);
	for (size_t k = 0; k < g->nbenches; k++) {
		const lab_ops *lab = g->benches[k];
		const grade_sub *s = grade_counted(g, login, lab);
		size_t older = 0;

		for (size_t i = 0; i < g->nsubs; i++)
			older += !g->subs[i].counts && g->subs[i].lab == lab &&
				 strcmp(g->subs[i].login, login) == 0;
		if (!s) {
			if (lab->nanswers)
				sb_printf(&raw, "\n%s: nothing submitted\n", lab->id);
			continue;
		}
		sb_printf(&raw, "\n%s: %s%s\n", lab->id, s->file,
			  s->late ? " (late: after the due date)" : "");
		if (older)
			sb_printf(&raw, "  (the latest of your %zu submissions counts)\n", older + 1);
		if (s->altered)
			sb_printf(&raw, "  NOT GRADED: the file is not as benchtop wrote it (%s)\n",
				  s->why);
		for (size_t a = 0; a < s->nanswers; a++)
			feedback_answer(&lab->answers[a], &s->answers[a], reveal, s->altered, &raw);
	}
	sb_printf(&raw, "\nmarks: %zu of %zu\n", got, of);
	/* what came from the files (labels, causes) cannot drive a terminal
	 * the student reads this on */
	sb_add_visible(out, raw.s, raw.len, TEXT_KEEP_NL);
	sb_free(&raw);
}

int grade_write_feedback(const gradebook *g, char **cause)
{
	char *dir = xasprintf("%s/%s", g->cls->dir, GRADE_FEEDBACK);
	int reveal = g->cls->due && g->when > g->cls->due, n = 0;

	if (mkdir(dir, 0700) != 0 && errno != EEXIST) {
		*cause = xasprintf("cannot make %s: %s", dir, strerror(errno));
		free(dir);
		return -1;
	}
	for (size_t i = 0; i < g->nstudents; i++) {
		char *path = xasprintf("%s/%s.txt", dir, g->students[i].login);
		strbuf fb;
		int rc;

		sb_init(&fb);
		grade_feedback(g, g->students[i].login, reveal, &fb);
		rc = save_atomic(path, fb.s, fb.len, cause);
		sb_free(&fb);
		free(path);
		if (rc) {
			free(dir);
			return -1;
		}
		n++;
	}
	free(dir);
	return n;
}
