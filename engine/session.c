/* engine/session.c - see session.h. */
#include "session.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "rig.h"
#include "util.h"

eng_session *session_new(const lab_ops *lab, unsigned long seed)
{
	eng_session *s = xcalloc(1, sizeof *s);

	/* A bench whose tables were sized with LAB_COUNT cannot get here
	 * larger than the runner's arrays; one sized by hand is refused
	 * loudly rather than cut short. */
	if (lab->nparams > LAB_MAX_PARAMS || lab->nreadouts > LAB_MAX_READOUTS ||
	    lab->nscopes > LAB_MAX_SCOPES)
		eng_fatal("the %s bench has %zu parameters, %zu readouts and %zu scopes: the "
			  "runner holds %d, %d and %d (engine/lab.h)",
			  lab->id, lab->nparams, lab->nreadouts, lab->nscopes, LAB_MAX_PARAMS,
			  LAB_MAX_READOUTS, LAB_MAX_SCOPES);
	s->lab = lab;
	s->seed = seed;
	for (size_t i = 0; i < lab->nparams; i++)
		s->initial[i] = lab->params[i].def;
	rig_draw(lab, NULL, s->rig.factor);
	return s;
}

void session_free(eng_session *s)
{
	if (!s)
		return;
	for (size_t i = 0; i < s->nlog; i++)
		free(s->log[i].cmd);
	free(s->log);
	for (size_t i = 0; i < s->nreadings; i++)
		reading_free(s->readings[i]);
	free(s->readings);
	free(s->rig.class_name);
	free(s->rig.login);
	free(s);
}

void session_drop_readings(eng_session *s)
{
	for (size_t i = 0; i < s->nreadings; i++)
		reading_free(s->readings[i]);
	s->nreadings = 0;
}

void session_log(eng_session *s, long tick, const char *cmd)
{
	if (s->nlog == s->caplog) {
		s->caplog = s->caplog ? 2 * s->caplog : 32;
		s->log = xrealloc(s->log, s->caplog * sizeof *s->log);
	}
	s->log[s->nlog++] = (eng_logent){ tick, xstrdup(cmd) };
}

void session_add_reading(eng_session *s, lab_reading *r)
{
	if (s->nreadings == s->capreadings) {
		s->capreadings = s->capreadings ? 2 * s->capreadings : 16;
		s->readings = xrealloc(s->readings, s->capreadings * sizeof *s->readings);
	}
	s->readings[s->nreadings++] = r;
}

void session_set_rig(eng_session *s, const char *class_name, const char *login, const char *id)
{
	free(s->rig.class_name);
	free(s->rig.login);
	s->rig.class_name = class_name ? xstrdup(class_name) : NULL;
	s->rig.login = login ? xstrdup(login) : NULL;
	snprintf(s->rig.id, sizeof s->rig.id, "%s", id ? id : "");
	rig_draw(s->lab, s->rig.id, s->rig.factor);
	s->rig.pinned = 0;
}

int session_pin(eng_session *s, size_t j, double value)
{
	if (j >= s->lab->nvary || !(value > 0 && value <= RIG_PIN_MAX))
		return -1;
	s->rig.factor[j] = value;
	s->rig.pinned |= 1u << j;
	return 0;
}

void session_take_rig(eng_session *dst, const eng_rig *rig)
{
	/* rig may be dst's own: copy what it holds before freeing it */
	eng_rig r = *rig;

	r.class_name = rig->class_name ? xstrdup(rig->class_name) : NULL;
	r.login = rig->login ? xstrdup(rig->login) : NULL;
	free(dst->rig.class_name);
	free(dst->rig.login);
	dst->rig = r;
}

void session_answers_from_log(eng_session *s)
{
	memset(s->answers, 0, sizeof s->answers);
	for (size_t i = 0; i < s->nlog; i++) {
		char **w;
		int n = cmd_words(s->log[i].cmd, &w), a;
		double v;

		if (n == 3 && strcmp(w[0], "answer") == 0 && (a = lab_answer_index(s->lab, w[1])) >= 0 &&
		    parse_double(w[2], &v) == 0)
			s->answers[a] = (eng_answer){ 1, v, s->log[i].tick };
		if (n > 0)
			cmd_free_words(n, w);
	}
}
