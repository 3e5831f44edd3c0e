/*
 * tests/unit/test_forklift_bench.c - the forklift bench through its
 * lab_ops, as the engine drives it (labs/forklift.c and the files of
 * labs/forklift_bench.h):
 *
 *  - a knock plays back over 5 s: busy until then, the gauge's readout
 *    the record's sample at the bench's time, every parameter and action
 *    refused meanwhile, and the record then whole (2501 samples);
 *  - simulate's S and q are those of the definitions worked out here from
 *    the reading's own record and model traces: S = sum (q s - e)^2 dt,
 *    q = sum s e / sum s^2, q s being the model's column;
 *  - a fit under way: busy; simulate, sensitivity, bump, truck, a second
 *    fit and every parameter refused with a reason and nothing changed;
 *    the six read as the fit's best so far and move; fit stop ends it
 *    with the best kept (S no more than at the start, the parameters
 *    those the fit reported), and a replay stopped at the same tick
 *    stops at the same values; a fit stopped before its first slice
 *    changes nothing;
 *  - the slices cost the bench's time: a fit's end lands on a slice
 *    boundary, however the ticks are chopped;
 *  - refusals: fit, simulate and sensitivity with no record, elements not
 *    whole, truck with a value not positive or out of its range, a knock
 *    of 0 or above 10 m/s, fit with starts not whole or above 100;
 *  - truck: nothing it prints holds its values.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/forklift.h"
#include "check.h"

static const lab_ops *L = &lab_forklift;

static lab_model *bench(double *p)
{
	double d[FORKLIFT_NPARAMS];
	lab_model *m;

	if (!p) {
		for (int i = 0; i < FORKLIFT_NPARAMS; i++)
			d[i] = forklift_params[i].def;
		p = d;
	}
	m = L->create(p, 7);
	if (!m) {
		printf("FAIL: the forklift bench is not made\n");
		exit(1);
	}
	return m;
}

/* Runs line's action; its output into *said (if not NULL, freed by the
 * caller), its refusal into *why (likewise). The return code. */
static int act_says(lab_model *m, const char *line, char **said, char **why)
{
	char buf[160], *argv[8], *cause = NULL;
	int argc = 0, rc, i;
	strbuf out;

	snprintf(buf, sizeof buf, "%s", line);
	for (char *t = strtok(buf, " "); t && argc < 8; t = strtok(NULL, " "))
		argv[argc++] = t;
	i = lab_action_index(L, argv[0]);
	if (i < 0) {
		printf("FAIL: no action %s\n", argv[0]);
		return -2;
	}
	sb_init(&out);
	rc = L->act(m, (size_t)i, argc - 1, argv + 1, &out, &cause);
	if (said)
		*said = xstrdup(out.s ? out.s : "");
	if (why)
		*why = cause ? xstrdup(cause) : NULL;
	free(cause);
	sb_free(&out);
	return rc;
}

static int act(lab_model *m, const char *line)
{
	char *why = NULL;
	int rc = act_says(m, line, NULL, &why);

	check(rc == 0, "'%s' is taken (%s)", line, why ? why : "ok");
	free(why);
	return rc;
}

/* A refusal whose reason holds want. */
static void refused(lab_model *m, const char *line, const char *want)
{
	char *why = NULL;
	int rc = act_says(m, line, NULL, &why);

	check(rc == -1 && why && strstr(why, want), "'%s' is refused: %s", line,
	      why ? why : "(taken)");
	free(why);
}

static void advance(lab_model *m, long ticks)
{
	char *cause = NULL;

	if (L->advance(m, ticks, &cause))
		printf("FAIL: advance: %s\n", cause);
	free(cause);
}

static void drain(lab_model *m, strbuf *out)
{
	L->notices(m, out);
}

static lab_reading *take(lab_model *m)
{
	lab_reading *r = reading_new(0, "");
	strbuf out;
	char *cause = NULL;

	sb_init(&out);
	L->record(m, r, &out, &cause);
	sb_free(&out);
	free(cause);
	return r;
}

static void six(lab_model *m, double *p)
{
	for (int j = 0; j < 6; j++)
		p[j] = L->get(m, FORKLIFT_K1 + (size_t)j);
}

static void knock(void)
{
	lab_model *m = bench(NULL);
	lab_view v;
	lab_reading *r;
	const lab_trace *t;
	double *col;
	char *why = NULL;

	act(m, "bump 0.8");
	check(L->busy(m), "knock: busy while the record plays back");
	advance(m, 1234);
	memset(&v, 0, sizeof v);
	L->view(m, &v);
	check(L->set(m, FORKLIFT_K3, 5e6, &why) == -1 && why && strstr(why, "recorded"),
	      "knock: a parameter is refused while it plays (%s)", why ? why : "taken");
	free(why);
	refused(m, "simulate", "recorded");
	refused(m, "fit 1", "recorded");
	refused(m, "bump 0.8", "recorded");
	advance(m, 5000 - 1234 - 1);
	check(L->busy(m), "knock: still busy a tick before 5 s");
	advance(m, 1);
	check(!L->busy(m), "knock: done at 5 s");
	r = take(m);
	t = reading_trace(r, "gauge");
	if (check(t && t->nrows == 2501 && t->ncols == 2, "knock: the record is 2501 samples")) {
		col = xcalloc(t->nrows, sizeof *col);
		trace_column(t, 1, col);
		/* the playback's sample at 1.234 s: sample floor(1.234 * 500) */
		check(v.readouts[FORKLIFT_RO_GAUGE] == col[617],
		      "knock: the gauge readout at 1.234 s is the record's sample 617 (%g, %g)",
		      v.readouts[FORKLIFT_RO_GAUGE], col[617]);
		free(col);
	}
	reading_free(r);
	L->destroy(m);
}

static void simulate(void)
{
	lab_model *m = bench(NULL);
	lab_reading *r;
	const lab_trace *t;
	double se = 0, ss = 0, S = 0, q, rate = 500;
	double *e, *s;

	act(m, "bump 0.8");
	advance(m, 5000);
	act(m, "simulate");
	r = take(m);
	t = reading_trace(r, "gauge");
	if (!check(t && t->ncols == 3, "simulate: the reading holds the model's column")) {
		reading_free(r);
		L->destroy(m);
		return;
	}
	e = xcalloc(t->nrows, sizeof *e);
	s = xcalloc(t->nrows, sizeof *s);
	trace_column(t, 1, e);
	trace_column(t, 2, s);
	/* the model's column is q sigma; q from it is 1 by construction, so
	 * S is checked with the reading's q, and q as the best scale of it */
	q = reading_get(r, "q", NAN);
	for (size_t k = 0; k < t->nrows; k++) {
		se += s[k] * e[k];
		ss += s[k] * s[k];
		S += (s[k] - e[k]) * (s[k] - e[k]) / rate;
	}
	check(fabs(se / ss - 1) < 1e-12, "simulate: the overlay is at its best scale (%.15g)",
	      se / ss);
	check(fabs(S - reading_get(r, "S", NAN)) < 1e-9 * S,
	      "simulate: S is sum (q s - e)^2 dt "
	      "(%.10g, %.10g)",
	      S, reading_get(r, "S", NAN));
	check(q > 0,
	      "simulate: q is positive (%g): the start's phase drifts off the record's, "
	      "so it is small",
	      q);
	free(e);
	free(s);
	reading_free(r);
	L->destroy(m);
}

/* A fit under way, refusals, the moving six, stop. Returns the six left
 * after stopping at tick `at` of the fit. */
static void fit_stop_at(long at, double *left, double *S_left, int checks)
{
	lab_model *m = bench(NULL);
	double before[6], during[6], p0[6];
	char *why = NULL, *said = NULL;
	lab_reading *r;
	strbuf out;

	act(m, "bump 0.8");
	advance(m, 5000);
	six(m, p0);
	act(m, "fit 3");
	advance(m, 40); /* two slices: the set-up and an iteration */
	six(m, before);
	advance(m, at - 40);
	six(m, during);
	if (checks) {
		check(L->busy(m), "fit: busy while it runs");
		refused(m, "simulate", "fit is under way");
		refused(m, "sensitivity", "fit is under way");
		refused(m, "bump 0.8", "fit is under way");
		refused(m, "truck 5e6 3e6 12e6 2500 4000 4e4", "fit is under way");
		refused(m, "fit 2", "fit is under way");
		check(L->set(m, FORKLIFT_C3, 3e4, &why) == -1 && why &&
			  strstr(why, "fit is under way"),
		      "fit: a parameter is refused while it runs (%s)", why ? why : "taken");
		free(why);
		check(memcmp(before, p0, sizeof p0) != 0 && memcmp(during, before, sizeof p0) != 0,
		      "fit: the six read as its best so far, and move (k3 %g, %g, %g)", p0[2],
		      before[2], during[2]);
	}
	act_says(m, "fit stop", &said, NULL);
	if (checks)
		check(strstr(said, "fit stopped") != NULL, "fit stop: says so (%s)", said);
	free(said);
	check(!L->busy(m), "fit stop: the bench is free again");
	six(m, left);
	r = take(m);
	*S_left = reading_get(r, "fit_S", NAN);
	if (checks) {
		double S0 = reading_get(r, "fit_S_start", NAN);
		int same = 1;

		check(reading_get(r, "fit_stopped", 0) == 1, "fit stop: the reading says stopped");
		check(*S_left <= S0 && *S_left < 0.5 * S0,
		      "fit stop: the best kept has S below the start's (%g, %g)", *S_left, S0);
		for (int j = 0; j < 6; j++)
			same = same && left[j] == during[j];
		check(same, "fit stop: the values set are the best the fit showed last (k3 %g)",
		      left[2]);
		sb_init(&out);
		drain(m, &out);
		check(strstr(out.s ? out.s : "", "fit 1, stopped") != NULL,
		      "fit stop: the end is told with the values (%.60s)", out.s ? out.s : "");
		sb_free(&out);
	}
	reading_free(r);
	L->destroy(m);
}

static void fitting(void)
{
	double a[6], b[6], Sa, Sb;
	lab_model *m;
	char *said = NULL;
	double p0[6], p1[6];

	fit_stop_at(1000, a, &Sa, 1);
	fit_stop_at(1000, b, &Sb, 0);
	check(!memcmp(a, b, sizeof a) && Sa == Sb,
	      "fit stop: a replay stopped at the same tick "
	      "keeps the same values (k3 %.10g, %.10g)",
	      a[2], b[2]);

	/* stopped before its first slice: nothing changes */
	m = bench(NULL);
	act(m, "bump 0.8");
	advance(m, 5000);
	six(m, p0);
	act(m, "fit");
	act_says(m, "fit stop", &said, NULL);
	free(said);
	six(m, p1);
	{
		strbuf out;

		sb_init(&out);
		drain(m, &out);
		check(!memcmp(p0, p1, sizeof p0) && strstr(out.s ? out.s : "", "nothing changed"),
		      "fit stop before the first slice: nothing changed, and it says so");
		sb_free(&out);
	}
	act_says(m, "fit stop", &said, NULL);
	check(strstr(said, "no fit under way") != NULL, "fit stop with none: says so (%s)", said);
	free(said);
	L->destroy(m);
}

/* The fit's end lands on a slice boundary however the ticks come. */
static void chopped(void)
{
	lab_model *a = bench(NULL), *b = bench(NULL);
	long ta = 0, tb = 0;
	double pa[6], pb[6];

	act(a, "bump 0.8");
	act(b, "bump 0.8");
	advance(a, 5000);
	advance(b, 5000);
	act(a, "fit");
	act(b, "fit");
	while (L->busy(a) && ta < 2000000) {
		advance(a, 1);
		ta++;
	}
	while (L->busy(b) && tb < 2000000) {
		advance(b, 37);
		tb += 37;
	}
	six(a, pa);
	six(b, pb);
	check(ta % 20 == 0 && ta > 0, "slices: the fit ends on a slice boundary (%ld ticks)", ta);
	check(tb >= ta && tb < ta + 37 && !memcmp(pa, pb, sizeof pa),
	      "slices: chopped in 37s it ends in the same chunk, with the same values");
	L->destroy(a);
	L->destroy(b);
}

static void refusals(void)
{
	lab_model *m = bench(NULL);
	char *why = NULL, *said = NULL;
	double p0[6], p1[6];

	refused(m, "fit", "needs a record");
	refused(m, "simulate", "needs a record");
	refused(m, "sensitivity", "needs a record");
	refused(m, "bump 0", "above 0");
	refused(m, "bump 10.5", "up to 10");
	refused(m, "bump -1", "above 0");
	refused(m, "bump fast", "not 'fast'");
	check(L->set(m, FORKLIFT_ELEMENTS, 10.5, &why) == -1 && why && strstr(why, "whole"),
	      "elements 10.5 is refused (%s)", why ? why : "taken");
	free(why);
	check(L->get(m, FORKLIFT_ELEMENTS) == 30, "and elements is still 30");
	six(m, p0);
	refused(m, "truck 5e6 3e6 0 2500 4000 4e4", "k3 must be positive");
	refused(m, "truck 5e6 -3e6 12e6 2500 4000 4e4", "k2 must be positive");
	refused(m, "truck 5e6 3e6 12e6 2500 4000 1e7", "within the fit's bounds");
	refused(m, "truck 5e6 3e6 12e6 2500 4000 x", "not one");
	act(m, "bump 0.8");
	advance(m, 5000);
	refused(m, "fit 101", "0 to 100");
	refused(m, "fit 1.5", "whole number");
	refused(m, "fit -1", "whole number");
	six(m, p1);
	check(!memcmp(p0, p1, sizeof p0), "refusals changed none of the six");
	/* truck's values are not echoed */
	act_says(m, "truck 5.123e6 3.456e6 12.34e6 2512 4021 4.321e4", &said, NULL);
	check(said && !strstr(said, "5.123") && !strstr(said, "3456") && !strstr(said, "4.321") &&
		  !strstr(said, "43210") && !strstr(said, "2512"),
	      "truck: its values are not said (%s)", said ? said : "");
	free(said);
	L->destroy(m);
}

int main(void)
{
	knock();
	simulate();
	fitting();
	chopped();
	refusals();
	return check_done();
}
