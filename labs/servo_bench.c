/*
 * labs/servo_bench.c - the small pieces the servo bench's files all use
 * (labs/servo_bench.h): its lines for the front end, the parameters every
 * reading keeps, a number from a command's word, and the recorder's rows.
 * They sit below labs/servo.c, labs/servo_analyser.c and labs/servo_view.c,
 * so that none of those reaches back up into another.
 */
#include "servo_bench.h"

#include <math.h>
#include <stdlib.h>

/* A line for the front end (servo_notices). Kept whole however many come
 * before it looks: a sweep says a line a point. */
void servo_tell(lab_model *m, const char *line)
{
	sb_printf(&m->said, "%s\n", line);
}

/* The parameters and the configuration's words, in every reading. */
void servo_put_params(const lab_model *m, lab_reading *r)
{
	for (size_t i = 0; i < SERVO_NPARAMS; i++) {
		const lab_param *p = &servo_params[i];

		if (p->kind == LAB_CHOICE)
			reading_text(r, p->name, p->choices[(int)m->p[i]]);
		else
			reading_num(r, p->name, m->p[i]);
	}
}

/* A number from a word, or -1 with *cause naming what it is for. */
int servo_number(const char *what, const char *word, double *v, char **cause)
{
	char *end;

	*v = strtod(word, &end);
	if (end == word || *end || !isfinite(*v)) {
		*cause = xasprintf("%s takes a number, not '%.40s'", what, word);
		return -1;
	}
	return 0;
}

/* The recorder's row k, oldest first. */
const rec_row *servo_rec_at(const lab_model *m, size_t k)
{
	return &m->rec[(m->rec_head + REC_N - m->rec_n + k) % REC_N];
}
