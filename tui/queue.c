/* tui/queue.c - see queue.h. */
#include "queue.h"

#include <stdio.h>

#include "../engine/util.h"

int queue_holding(const eng_snapshot *s)
{
	return s->pending > 0 || s->hold > 0;
}

void queue_status(const eng_snapshot *s, char *buf, size_t n)
{
	char wait[64] = "";

	buf[0] = '\0';
	if (!queue_holding(s))
		return;
	/* Simulated seconds: the wait's own unit, whatever the time scale. */
	if (s->hold > 0)
		snprintf(wait, sizeof wait, "wait %.1f s%s", (double)s->hold / LAB_TICKS_PER_S,
			 s->paused ? " (paused)" : "");
	if (!s->pending)
		snprintf(buf, n, "%s: what you type now runs after it (Esc cancels)", wait);
	else if (s->hold > 0)
		snprintf(buf, n, "%s, then %zu queued: %s (Esc cancels)", wait, s->pending, s->queued);
	else if (s->held_busy)
		snprintf(buf, n, "%zu queued until the action under way ends: %s (Esc cancels)",
			 s->pending, s->queued);
	else
		snprintf(buf, n, "%zu queued: %s", s->pending, s->queued);
}

char *queue_cancel(eng_thread *t)
{
	eng_snapshot s;
	long hold = 0;
	size_t n;
	char *msg;

	eng_thread_snapshot(t, &s);
	n = eng_thread_cancel(t, &hold);
	if (!n && hold <= 0)
		return NULL;
	if (!n)
		msg = xasprintf("cancelled: the wait (%.1f s to go); what you type now runs at once",
				(double)hold / LAB_TICKS_PER_S);
	else
		msg = xasprintf("cancelled %zu queued statement%s, not run: %s%s", n,
				n == 1 ? "" : "s", s.queued,
				hold > 0 ? " (and the wait)" : "");
	return msg;
}
