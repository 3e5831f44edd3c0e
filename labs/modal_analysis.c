/*
 * labs/modal_analysis.c - STUB, to be written: the analysis.
 */
#include "modal.h"

int modal_analyze(const struct eng_session *s, int json, strbuf *out, char **cause)
{
	(void)s, (void)json, (void)out;
	*cause = xstrdup("the modal analysis is not built yet");
	return -1;
}
