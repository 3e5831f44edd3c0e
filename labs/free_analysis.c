/* placeholder replaced below */
#include "free.h"
#include "../engine/session.h"
int free_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);
int free_analyze(const struct eng_session *s, int json, strbuf *out, char **cause)
{
	(void)s; (void)json; (void)out;
	*cause = xstrdup("not yet");
	return -1;
}
