/*
 * tests/unit/test_contract.c - what engine/lab.h asks of every bench,
 * checked for every ready bench in lab_all, so that a bench added to the
 * list is held to the interface without a line written here for it:
 *   - its tables are whole: names unique single words, defaults inside
 *     their ranges, choices and switches coherent, help for everything,
 *     every function the runner calls present;
 *   - every parameter spelled by lab_param_format reads back as the same
 *     value (the log and the session file rely on it);
 *   - at its defaults and with each real parameter at either end of its
 *     range, the model is made, is put through every action it has, runs
 *     on, does not diverge, and keeps a finite, non-negative energy; its
 *     view fits its scopes' bins;
 *   - a result depends only on the ticks, never on how time was chopped
 *     into advance() calls (the promise at the top of engine/lab.h).
 * The physics of each bench is checked against closed forms in its own
 * tests; this one holds the contract.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/lab.h"
#include "check.h"

static int one_word(const char *s)
{
	if (!s || !*s)
		return 0;
	for (; *s; s++)
		if (!(*s >= 'a' && *s <= 'z') && !(*s >= 'A' && *s <= 'Z') && !(*s >= '0' && *s <= '9') && *s != '_' &&
		    *s != '-')
			return 0;
	return 1;
}

static size_t nchoices(const lab_param *p)
{
	size_t n = 0;

	while (p->choices && p->choices[n])
		n++;
	return n;
}

static void tables(const lab_ops *lab)
{
	int ok = lab->create && lab->destroy && lab->set && lab->act && lab->advance &&
		 lab->record && lab->view && lab->energy && lab->analyze;

	check(ok, "%s: every function the runner calls is there", lab->id);
	check(lab->title && *lab->title && lab->sheet && strlen(lab->sheet) > 200,
	      "%s: a title and a lab sheet", lab->id);
	check(lab->nparams <= LAB_MAX_PARAMS && lab->nreadouts <= LAB_MAX_READOUTS,
	      "%s: %zu parameters and %zu readouts fit the view", lab->id, lab->nparams,
	      lab->nreadouts);

	for (size_t i = 0; i < lab->nparams; i++) {
		const lab_param *p = &lab->params[i];
		int pok = one_word(p->name) && p->unit && p->help && *p->help && p->min <= p->def &&
			  p->def <= p->max;

		for (size_t j = 0; j < i; j++)
			if (strcmp(lab->params[j].name, p->name) == 0)
				pok = 0;
		if (p->kind == LAB_SWITCH)
			pok = pok && p->min == 0 && p->max == 1 && (p->def == 0 || p->def == 1);
		if (p->kind == LAB_CHOICE)
			pok = pok && nchoices(p) > 0 && p->def == floor(p->def) &&
			      p->def < (double)nchoices(p);
		check(pok, "%s: parameter %zu (%s) is named once, helped, its default %g in [%g, %g]",
		      lab->id, i, p->name ? p->name : "?", p->def, p->min, p->max);
	}
	for (size_t i = 0; i < lab->nactions; i++) {
		const lab_action *a = &lab->actions[i];
		int aok = one_word(a->name) && a->usage && a->help && *a->help &&
			  a->min_args >= 0 && a->min_args <= a->max_args;

		for (size_t j = 0; j < i; j++)
			if (strcmp(lab->actions[j].name, a->name) == 0)
				aok = 0;
		for (size_t j = 0; j < lab->nparams; j++)
			if (strcmp(lab->params[j].name, a->name) == 0)
				aok = 0;
		check(aok, "%s: action %s is named once, helped, takes %d..%d words", lab->id,
		      a->name ? a->name : "?", a->min_args, a->max_args);
	}
	for (size_t i = 0; i < lab->nreadouts; i++) {
		const lab_readout *r = &lab->readouts[i];

		check(one_word(r->name) && r->unit && r->format && strchr(r->format, '%') &&
			      r->help,
		      "%s: readout %s has a unit, a format and help", lab->id,
		      r->name ? r->name : "?");
	}
}

/* Each value a user can reach the ends of, spelled and read back. */
static void spelling(const lab_ops *lab)
{
	for (size_t i = 0; i < lab->nparams; i++) {
		const lab_param *p = &lab->params[i];
		double vals[4] = { p->min, p->def, p->max, p->min + (p->max - p->min) / 3 };
		int nv = p->kind == LAB_REAL ? 4 : 3, ok = 1;

		for (int k = 0; k < nv; k++) {
			double v = p->kind == LAB_REAL ? vals[k] : floor(vals[k]), back = NAN;
			strbuf sb;
			char *cause = NULL;

			if (p->kind == LAB_CHOICE && v >= (double)nchoices(p))
				continue;
			sb_init(&sb);
			lab_param_format(p, v, &sb);
			if (lab_param_parse(p, sb.s, &back, &cause) || back != v) {
				printf("# %s %s: %.17g spelled '%s' reads back %.17g (%s)\n", lab->id,
				       p->name, v, sb.s, back, cause ? cause : "");
				ok = 0;
			}
			free(cause);
			sb_free(&sb);
		}
		check(ok, "%s: %s reads back as spelled at its ends and default", lab->id, p->name);
	}
}

/* Runs every action in table order, each with the word "1" for every
 * argument it needs (a 1 mm release, a 1 kg torque, the first oil ...),
 * with 0.4 s between them so that what one starts runs a while. Refusals
 * are the bench's to make, and each run makes the same ones. Returns -1
 * when the model diverged on the way. */
static int act_all(const lab_ops *lab, lab_model *m, char **cause)
{
	char *one[8] = { "1", "1", "1", "1", "1", "1", "1", "1" };

	for (size_t i = 0; i < lab->nactions; i++) {
		strbuf out;
		char *why = NULL;
		int argc = lab->actions[i].min_args;

		if (argc > 8)
			continue;
		sb_init(&out);
		lab->act(m, i, argc, one, &out, &why);
		if (lab->notices)
			lab->notices(m, &out);
		free(why);
		sb_free(&out);
		if (lab->advance(m, 400, cause))
			return -1;
	}
	return 0;
}

/* A model at p, stirred by its actions, run for 2 s in chunks. Returns 0
 * when nothing went wrong; messages say what did. */
static int exercise(const lab_ops *lab, const double *p, const char *what)
{
	lab_model *m = lab->create(p, 42);
	lab_view v;
	char *cause = NULL;
	int bad = 0;

	if (!m) {
		printf("# %s %s: create failed\n", lab->id, what);
		return 1;
	}
	if (lab->advance(m, 200, &cause) || act_all(lab, m, &cause))
		bad = 1;
	for (int k = 0; k < 9 && !bad; k++) {
		double e;

		if (lab->advance(m, 200, &cause)) {
			bad = 1;
			break;
		}
		e = lab->energy(m);
		if (!isfinite(e) || e < 0) {
			printf("# %s %s: energy %g, %d ticks after the actions\n", lab->id, what, e,
			       200 * (k + 1));
			bad = 1;
		}
	}
	if (cause)
		printf("# %s %s: %s\n", lab->id, what, cause);
	memset(&v, 0, sizeof v);
	lab->view(m, &v);
	if (lab->nscopes > LAB_MAX_SCOPES || !memchr(v.status, '\0', sizeof v.status))
		bad = 1;
	for (size_t s = 0; s < lab->nscopes && s < LAB_MAX_SCOPES; s++)
		if (v.scopes[s].nbins > LAB_SCOPE_BINS ||
		    (v.scopes[s].head > v.scopes[s].nbins) || !(v.scopes[s].xspan > 0)) {
			printf("# %s %s: scope %zu bins %zu head %zu span %g\n", lab->id, what, s,
			       v.scopes[s].nbins, v.scopes[s].head, v.scopes[s].xspan);
			bad = 1;
		}
	free(cause);
	lab->destroy(m);
	return bad;
}

static void ranges(const lab_ops *lab)
{
	double p[LAB_MAX_PARAMS];
	int bad = 0, n = 0;

	for (size_t i = 0; i < lab->nparams; i++)
		p[i] = lab->params[i].def;
	check(!exercise(lab, p, "defaults"), "%s: runs at its defaults", lab->id);
	for (size_t i = 0; i < lab->nparams; i++) {
		const lab_param *pp = &lab->params[i];

		if (pp->kind != LAB_REAL)
			continue;
		for (int end = 0; end < 2; end++) {
			char what[96];

			p[i] = end ? pp->max : pp->min;
			snprintf(what, sizeof what, "%s=%g", pp->name, p[i]);
			bad += exercise(lab, p, what);
			n++;
		}
		p[i] = pp->def;
	}
	check(!bad, "%s: runs with each of %d range ends (one parameter at a time)", lab->id, n);
}

/* The same session advanced in one call and in ragged pieces: at the
 * defaults, and with every real parameter three quarters up its range (so
 * that a motor's knob is well up when the actions start it). */
static void chopping(const lab_ops *lab, int high)
{
	static const long pieces[] = { 1, 2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43 };
	double p[LAB_MAX_PARAMS];
	lab_model *a, *b;
	lab_view va, vb;
	char *cause = NULL;
	long done = 0, total = 2500;
	int same;

	for (size_t i = 0; i < lab->nparams; i++) {
		const lab_param *pp = &lab->params[i];

		p[i] = high && pp->kind == LAB_REAL ? pp->min + 0.75 * (pp->max - pp->min) : pp->def;
	}
	a = lab->create(p, 7);
	b = lab->create(p, 7);
	if (!check(a && b, "%s: two models from one seed", lab->id)) {
		if (a)
			lab->destroy(a);
		if (b)
			lab->destroy(b);
		return;
	}
	lab->advance(a, 100, &cause);
	lab->advance(b, 100, &cause);
	act_all(lab, a, &cause);
	act_all(lab, b, &cause);
	lab->advance(a, total, &cause);
	for (size_t k = 0; done < total; k = (k + 1) % (sizeof pieces / sizeof pieces[0])) {
		long n = pieces[k] < total - done ? pieces[k] : total - done;

		lab->advance(b, n, &cause);
		done += n;
	}
	memset(&va, 0, sizeof va);
	memset(&vb, 0, sizeof vb);
	lab->view(a, &va);
	lab->view(b, &vb);
	same = lab->energy(a) == lab->energy(b);
	for (size_t i = 0; i < lab->nreadouts; i++)
		if (memcmp(&va.readouts[i], &vb.readouts[i], sizeof va.readouts[i]) != 0) {
			printf("# %s: readout %s %.17g against %.17g\n", lab->id,
			       lab->readouts[i].name, va.readouts[i], vb.readouts[i]);
			same = 0;
		}
	check(same, "%s%s: 2.5 s in one advance and in ragged pieces end identical", lab->id,
	      high ? " (parameters high)" : "");
	free(cause);
	lab->destroy(a);
	lab->destroy(b);
}

int main(void)
{
	size_t ready = 0;

	for (size_t i = 0; i < lab_count; i++) {
		const lab_ops *lab = lab_all[i];

		check(one_word(lab->id) && lab_find(lab->id) == lab, "bench %zu (%s) is found by its id",
		      i, lab->id);
		if (!lab->ready)
			continue;
		ready++;
		tables(lab);
		spelling(lab);
		ranges(lab);
		chopping(lab, 0);
		chopping(lab, 1);
	}
	check(ready >= 3, "%zu benches are ready", ready);
	return check_done();
}
