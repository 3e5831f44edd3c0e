/*
 * tests/unit/test_ceilings.c - a bench as large as the coming ones (the
 * modal rig's 30 parameters, as many readouts and scopes as the runner
 * holds) goes through the runner whole: its session starts from every
 * default, every parameter can be set, logged, replayed and written to the
 * session file, and its view holds every readout and scope, and a
 * schematic's struct as large as the view takes, without running into the
 * status line. The runner once cut such a bench at 24 parameters without a
 * word, and a schematic's 17th number would have written into the status.
 *
 * The bench here is a table of numbers with no model behind it, so that
 * only the runner is under test.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/bench.h"
#include "../engine/session.h"
#include "../saves/session_file.h"
#include "bench_check.h"

#define NPARAMS   30 /* the modal rig's */
#define NREADOUTS LAB_MAX_READOUTS
#define NSCOPES   LAB_MAX_SCOPES
#define STATUS    "the status line, after every readout and scope"

static char param_names[NPARAMS][16];
static lab_param big_params[NPARAMS];
static char readout_names[NREADOUTS][16];
static lab_readout big_readouts[NREADOUTS];

struct lab_model {
	double p[NPARAMS];
};

/* The largest schematic's struct a view holds. */
typedef struct big_art {
	unsigned char b[LAB_ART_MAX];
} big_art;

static lab_model *big_create(const double *params, unsigned long seed)
{
	lab_model *m = xcalloc(1, sizeof *m);

	(void)seed;
	memcpy(m->p, params, sizeof m->p);
	return m;
}

static void big_destroy(lab_model *m)
{
	free(m);
}

static int big_set(lab_model *m, size_t i, double value, char **cause)
{
	(void)cause;
	m->p[i] = value;
	return 0;
}

static int big_act(lab_model *m, size_t i, int argc, char **argv, strbuf *out, char **cause)
{
	(void)m, (void)i, (void)argc, (void)argv, (void)out;
	*cause = xstrdup("no actions");
	return -1;
}

static int big_advance(lab_model *m, long ticks, char **cause)
{
	(void)m, (void)ticks, (void)cause;
	return 0;
}

static int big_record(lab_model *m, lab_reading *r, strbuf *out, char **cause)
{
	(void)m, (void)r, (void)out, (void)cause;
	return 0;
}

/* Every readout and scope gets a value of its own, and the schematic's
 * struct is put after the status line is written. */
static void big_view(const lab_model *m, lab_view *v)
{
	big_art art;

	snprintf(v->status, sizeof v->status, STATUS);
	for (size_t i = 0; i < LAB_ART_MAX; i++)
		art.b[i] = (unsigned char)(i * 7 + 1);
	lab_art_put(v, &art);
	for (size_t i = 0; i < NREADOUTS; i++)
		v->readouts[i] = m->p[i % NPARAMS] + (double)i;
	for (size_t i = 0; i < NSCOPES; i++) {
		v->scopes[i].title = readout_names[i];
		v->scopes[i].nbins = LAB_SCOPE_BINS;
		v->scopes[i].head = LAB_SCOPE_BINS;
		v->scopes[i].hi[LAB_SCOPE_BINS - 1] = (float)i;
	}
}

static double big_energy(const lab_model *m)
{
	(void)m;
	return 0;
}

static const lab_ops big_lab = {
	.id = "big",
	.title = "a bench as large as the coming ones",
	.ready = 1,
	.params = big_params,
	.nparams = LAB_COUNT(big_params, LAB_MAX_PARAMS),
	.readouts = big_readouts,
	.nreadouts = LAB_COUNT(big_readouts, LAB_MAX_READOUTS),
	.nscopes = LAB_FIT(NSCOPES, LAB_MAX_SCOPES),
	.sheet = "",
	.create = big_create,
	.destroy = big_destroy,
	.set = big_set,
	.act = big_act,
	.advance = big_advance,
	.record = big_record,
	.view = big_view,
	.energy = big_energy,
};

/* Parameter i: p0 .. p29, 0 to 1000, default 10 + i. */
static void make_tables(void)
{
	for (int i = 0; i < NPARAMS; i++) {
		snprintf(param_names[i], sizeof param_names[i], "p%d", i);
		big_params[i] = (lab_param){ param_names[i], "",       0,    1000,
					     10 + i,         LAB_REAL, NULL, "a parameter" };
	}
	for (int i = 0; i < NREADOUTS; i++) {
		snprintf(readout_names[i], sizeof readout_names[i], "r%d", i);
		big_readouts[i] = (lab_readout){
			.name = readout_names[i], .unit = "", .format = "%g", .help = "a readout"
		};
	}
}

static size_t count_lines(const char *text, const char *prefix)
{
	size_t n = 0, len = strlen(prefix);

	for (const char *p = text; p && *p; p = strchr(p, '\n'), p = p ? p + 1 : NULL)
		n += strncmp(p, prefix, len) == 0;
	return n;
}

static void test_session_and_bench(void)
{
	eng_session *s = session_new(&big_lab, 1);
	eng_bench *b, *again;
	char *cause = NULL;
	strbuf file;
	int all = 1;

	for (int i = 0; i < NPARAMS; i++)
		all &= s->initial[i] == 10 + i;
	check(all,
	      "a new session starts every one of %d parameters at its default (p29 %g, want 39)",
	      NPARAMS, s->initial[NPARAMS - 1]);
	session_free(s);

	b = new_bench(&big_lab, 1);
	check(b->params[NPARAMS - 1] == 10 + NPARAMS - 1 && b->model->p[NPARAMS - 1] == 39,
	      "the model is made from the last parameter's default too (%g)",
	      b->model->p[NPARAMS - 1]);
	check(run(b, "set p29 777; set p25 5", &cause) == 0, "set p29 and p25 are taken (%s)",
	      cause ? cause : "ok");
	free(cause);
	cause = NULL;
	check(b->params[29] == 777 && b->model->p[29] == 777 && b->params[25] == 5,
	      "and reach the bench and its model (p29 %g, p25 %g)", b->params[29], b->params[25]);

	sb_init(&file);
	session_format(b->sess, &file);
	check(count_lines(file.s, "initial ") == NPARAMS && strstr(file.s, "\ninitial p29 39\n"),
	      "the session file gives all %d initial values (%zu lines), p29 among them", NPARAMS,
	      count_lines(file.s, "initial "));
	check(strstr(file.s, "set p29 777") != NULL, "and logs the setting of p29");
	sb_free(&file);

	again = bench_from_session(b->sess, &cause);
	check(again && again->params[29] == 777 && again->model->p[29] == 777,
	      "a replay of the session sets p29 again (%s)", again ? "replayed" : cause);
	free(cause);
	bench_free(again);
	bench_free(b);
}

static void test_view(void)
{
	eng_bench *b = new_bench(&big_lab, 1);
	lab_view v;
	big_art art;
	struct {
		unsigned char b[8];
	} small;
	int all = 1;

	memset(&v, 0, sizeof v);
	b->lab->view(b->model, &v);
	for (size_t i = 0; i < NREADOUTS; i++)
		all &= v.readouts[i] == 10 + (double)(i % NPARAMS) + (double)i;
	check(all, "the view holds all %d readouts", NREADOUTS);
	all = 1;
	for (size_t i = 0; i < NSCOPES; i++)
		all &= v.scopes[i].title == readout_names[i] &&
		       v.scopes[i].hi[LAB_SCOPE_BINS - 1] == i;
	check(all, "and all %d scopes", NSCOPES);
	check(strcmp(v.status, STATUS) == 0, "and the status line after them is whole");
	check(lab_art_get(&v, &art) == 0, "the schematic's struct of %d bytes comes out",
	      LAB_ART_MAX);
	all = 1;
	for (size_t i = 0; i < LAB_ART_MAX; i++)
		all &= art.b[i] == (unsigned char)(i * 7 + 1);
	check(all, "as it was put");
	small.b[0] = 1;
	check(lab_art_get(&v, &small) == -1 && small.b[0] == 0,
	      "and is not taken for a struct of another size, which comes out zeroed");
	bench_free(b);
}

int main(void)
{
	make_tables();
	test_session_and_bench();
	test_view();
	return check_done();
}
