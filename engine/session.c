/* engine/session.c - see session.h. */
#include "session.h"

#include <stdlib.h>
#include <string.h>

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
