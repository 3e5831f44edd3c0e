/*
 * tests/unit/test_labs.c - every bench's tables as the runner needs them:
 * within the ceilings of engine/lab.h, every parameter, action and readout
 * named (an action table indexed by an enum with designated initialisers
 * leaves a hole unnamed if one is forgotten), no two with one name. And
 * each action runs
 * its own handler: its index in the table is the one the lab switches on.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../labs/forced.h"
#include "../labs/free.h"
#include "../labs/gear.h"
#include "../labs/lab.h"
#include "bench_check.h"

static void test_tables(const lab_ops *lab)
{
	int named = 1, unique = 1, shapes = 1;

	check(lab->nparams <= LAB_MAX_PARAMS && lab->nreadouts <= LAB_MAX_READOUTS &&
		  lab->nscopes <= LAB_MAX_SCOPES,
	      "%s: %zu parameters, %zu readouts and %zu scopes, within %d, %d and %d", lab->id,
	      lab->nparams, lab->nreadouts, lab->nscopes, LAB_MAX_PARAMS, LAB_MAX_READOUTS,
	      LAB_MAX_SCOPES);
	for (size_t i = 0; i < lab->nparams; i++) {
		named &= lab->params[i].name && lab->params[i].unit && lab->params[i].help;
		for (size_t j = 0; named && j < i; j++)
			unique &= strcmp(lab->params[i].name, lab->params[j].name) != 0;
	}
	check(named && unique, "%s: every parameter named, no two alike", lab->id);
	named = unique = 1;
	for (size_t i = 0; i < lab->nactions; i++) {
		const lab_action *a = &lab->actions[i];

		named &= a->name && a->usage && a->help;
		if (!named)
			break;
		shapes &= a->min_args >= 0 && a->min_args <= a->max_args;
		for (size_t j = 0; j < i; j++)
			unique &= strcmp(a->name, lab->actions[j].name) != 0;
	}
	check(named && unique && shapes,
	      "%s: every one of %zu actions named, with its usage and help, no two alike", lab->id,
	      lab->nactions);
	named = 1;
	for (size_t i = 0; i < lab->nreadouts; i++)
		named &= lab->readouts[i].name && lab->readouts[i].unit && lab->readouts[i].format;
	check(named, "%s: every readout named, with its unit and format", lab->id);
}

/* Runs the action at index i by its name in the table; the output. */
static char *act(const lab_ops *lab, const char *setup, size_t i, const char *args)
{
	eng_bench *b = new_bench(lab, 1);
	char *err = NULL, *script, *out;

	script = xasprintf("%s%s %s", setup, lab->actions[i].name, args);
	out = run_output(b, script, &err);
	if (!out)
		out = xasprintf("error: %s", err ? err : "?");
	/* on one line, for the check's label */
	for (char *p = out; *p; p++)
		if (*p == '\n')
			*p = p[1] ? '/' : '\0';
	free(err);
	free(script);
	bench_free(b);
	return out;
}

/* Each action, looked up by the name at its enum's index, answers as that
 * action does: the words of its own reply, written here from the sheets. */
static void test_dispatch(void)
{
	static const struct {
		const lab_ops *lab;
		size_t i;
		const char *setup, *args, *says;
	} cases[] = {
		{ &lab_free, FREE_ACT_RELEASE, "", "15", "released the bar end from +15.0 mm" },
		{ &lab_free, FREE_ACT_HANG, "", "2", "hanger 2.00 kg" },
		{ &lab_forced, FORCED_ACT_START, "", "", "motor started" },
		{ &lab_forced, FORCED_ACT_STOP, "start; ", "", "motor stopped" },
		{ &lab_forced, FORCED_ACT_STROBE, "", "on", "stroboscope on" },
		{ &lab_forced, FORCED_ACT_REPAIR, "", "", "the voltmeter is not damaged" },
		{ &lab_gear, GEAR_ACT_START, "", "", "motor on" },
		{ &lab_gear, GEAR_ACT_STOP, "start; ", "", "motor off" },
		{ &lab_gear, GEAR_ACT_COUPLE, "", "", "C1 closed" },
		{ &lab_gear, GEAR_ACT_UNCOUPLE, "couple; ", "", "C1 open" },
		{ &lab_gear, GEAR_ACT_LOCK, "couple; ", "2", "2 kg on the rod at 0 deg" },
		{ &lab_gear, GEAR_ACT_UNLOCK, "couple; lock 2; ", "", "C2 unbolted" },
		{ &lab_gear, GEAR_ACT_TRIM, "start; ", "800",
		  "trimming the variac for 800 rev/min" },
		{ &lab_gear, GEAR_ACT_REPLACE, "", "", "the fuse is good" },
	};

	for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
		char *out = act(cases[k].lab, cases[k].setup, cases[k].i, cases[k].args);

		check(strstr(out, cases[k].says) != NULL, "%s %s: says \"%s\" (%s)",
		      cases[k].lab->id, cases[k].lab->actions[cases[k].i].name, cases[k].says, out);
		free(out);
	}
	check(lab_free.nactions == FREE_NACTIONS && lab_forced.nactions == FORCED_NACTIONS &&
		  lab_gear.nactions == GEAR_NACTIONS,
	      "each bench's action table is as long as its enum of actions");
}

/* A scope's full scale, the one the benches' views share: 1, 2 or 5 a
 * decade at or above the value, never below the least. */
static void test_full_scale(void)
{
	static const double in[][3] = {
		{ 0.7, 0.01, 1 }, { 1, 0.01, 1 },      { 1.01, 0.01, 2 }, { 3.2, 0.01, 5 },
		{ 5, 0.01, 5 },   { 5.5, 0.01, 10 },   { 0.0004, 0.01, 0.01 },
		{ 0, 0.01, 0.01 }, { NAN, 0.05, 0.05 }, { 2e-5, 5e-5, 5e-5 }, { 230, 1, 500 },
	};
	int bad = 0;

	for (size_t k = 0; k < sizeof in / sizeof in[0]; k++) {
		double got = lab_full_scale(in[k][0], in[k][1]);

		if (fabs(got - in[k][2]) > 1e-12 * in[k][2]) {
			printf("# lab_full_scale(%g, %g) = %g, not %g\n", in[k][0], in[k][1], got,
			       in[k][2]);
			bad = 1;
		}
	}
	check(!bad, "lab_full_scale: 1, 2 or 5 a decade at or above, the least below");
}

int main(void)
{
	test_full_scale();
	for (size_t i = 0; i < lab_count; i++)
		if (lab_all[i]->ready)
			test_tables(lab_all[i]);
	test_dispatch();
	return check_done();
}
