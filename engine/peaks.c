/*
 * engine/peaks.c - the `peaks` command (peaks.h).
 *
 * A student reads a cycle off the paper as the peak and the trough after
 * it, and measures the distance between them with a rule: that one
 * measurement, to the rule's resolution, is the peak-to-peak amplitude
 * listed, with where the two lie along the trace so that they can be found
 * on the paper (and on the screen's paper view, which marks the same
 * cycles from the same hook).
 */
#include "peaks.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The number of decimals that shows a value read to step. */
static int decimals(double step)
{
	int d = 0;

	while (d < 6 && fabs(step * pow(10, d) - round(step * pow(10, d))) > 1e-9)
		d++;
	return d;
}

/* v read to the rule's step, as text in cell of width w ("-" for none). */
static void rule_cell(strbuf *out, int w, double v, double step, int d)
{
	if (!isfinite(v)) {
		sb_printf(out, "%*s", w, "-");
		return;
	}
	v = round(v / step) * step;
	sb_printf(out, "%*.*f", w, d, v + 0.0); /* + 0.0: no -0.0 */
}

/* The table of trace k of reading r (numbered i, from 1), or a line that
 * it has no peaks; 1 when it had any. */
static int list_trace(const eng_bench *b, size_t i, const lab_reading *r, size_t k, strbuf *out)
{
	const lab_rule *rule = b->lab->rule;
	size_t n = b->lab->peaks(r, k, NULL, 0), whole = 0;
	lab_peak *p;
	int d = decimals(rule->step), lo = 0, hi = 0;

	if (n == 0) {
		sb_printf(out, "reading %zu \"%s\", trace %s: no peaks that can be read "
			       "(analyze says why)\n",
			  i, r->label, r->traces[k]->name);
		return 0;
	}
	p = xmalloc(n * sizeof *p);
	n = b->lab->peaks(r, k, p, n);
	sb_printf(out, "reading %zu \"%s\", trace %s, read to %g %s:\n", i, r->label,
		  r->traces[k]->name, rule->step, rule->unit);
	sb_printf(out, "cycle   peak x  trough x  peak-to-peak  ln p-p\n");
	sb_printf(out, "%14s%10s%14s\n", rule->unit, rule->unit, rule->unit);
	for (size_t j = 0; j < n;) {
		/* the peak and the trough of one cycle are neighbours */
		const lab_peak *pk = NULL, *tr = NULL;
		int cyc = p[j].cycle;

		for (; j < n && p[j].cycle == cyc; j++) {
			if (p[j].sign > 0 && !pk && !tr)
				pk = &p[j];
			else if (p[j].sign < 0 && !tr)
				tr = &p[j];
		}
		sb_printf(out, "%5d", cyc);
		rule_cell(out, 9, pk ? pk->x : NAN, rule->step, d);
		rule_cell(out, 10, tr ? tr->x : NAN, rule->step, d);
		if (pk && tr) {
			double pp = round((pk->y - tr->y) / rule->step) * rule->step;

			rule_cell(out, 14, pp, rule->step, d);
			if (pp > 0)
				sb_printf(out, "  %6.3f", log(pp));
			else
				sb_printf(out, "  %6s", "-");
			if (!whole++)
				lo = cyc;
			hi = cyc;
		} else {
			sb_printf(out, "%14s  %6s", "-", "-");
		}
		sb_addc(out, '\n');
	}
	if (whole)
		sb_printf(out, "%zu whole cycles, %d to %d: a peak and the trough after it\n", whole,
			  lo, hi);
	else
		sb_add(out, "no whole cycle: a peak and the trough after it\n");
	free(p);
	return 1;
}

int bench_cmd_peaks(const bench_call *c)
{
	const eng_bench *b = c->b;
	const eng_session *s = b->sess;
	size_t i = 0;

	if (!b->lab->peaks || !b->lab->rule) {
		*c->cause = xasprintf("the %s bench records no trace to read peaks off: readings "
				      "lists what it keeps",
				      b->lab->id);
		return -1;
	}
	if (c->argc == 2) {
		long v;

		if (!s->nreadings) {
			*c->cause = xasprintf("no readings yet: %s", b->lab->rule->how);
			return -1;
		}
		if (parse_long(c->argv[1], &v) || v < 1 || (unsigned long)v > s->nreadings) {
			*c->cause = xasprintf("peaks takes a reading's number, 1 to %zu as readings "
					      "lists them, not '%.40s'",
					      s->nreadings, c->argv[1]);
			return -1;
		}
		i = (size_t)v;
		if (!s->readings[i - 1]->ntraces) {
			*c->cause = xasprintf("reading %zu \"%s\" has no trace: %s", i,
					      s->readings[i - 1]->label, b->lab->rule->how);
			return -1;
		}
	} else {
		for (i = s->nreadings; i > 0 && !s->readings[i - 1]->ntraces; i--)
			;
		if (i == 0) {
			sb_printf(c->out, "no reading with a trace yet: %s\n", b->lab->rule->how);
			return 0;
		}
	}
	for (size_t k = 0; k < s->readings[i - 1]->ntraces; k++)
		list_trace(b, i, s->readings[i - 1], k, c->out);
	return 0;
}
