/*
 * tests/unit/test_gear_analysis.c - the gear bench's analysis: the real
 * bench run through the manual's procedure, every table entry worked out
 * again here from the session's readings with the manual's formulas; what
 * the defaults must show (eta rising with torque, L_g with speed, kilowatts
 * circulating); the ideal rig against labs/gear.md's losses; and sessions
 * with too little in them. The JSON is parsed here (a small parser of our
 * own, which also checks it is valid).
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/session.h"
#include "../../labs/gear.h"
#include "bench_check.h"
#include "gear_losses.h"

/* ------------------------------------------------------------ JSON parser */

enum jtype { J_NULL, J_BOOL, J_NUM, J_STR, J_ARR, J_OBJ };

typedef struct jnode {
	enum jtype t;
	double num;
	char *str;            /* J_STR */
	size_t n;             /* J_ARR, J_OBJ */
	char **keys;          /* J_OBJ */
	struct jnode **items; /* J_ARR, J_OBJ */
} jnode;

static void jfree(jnode *j)
{
	if (!j)
		return;
	for (size_t i = 0; i < j->n; i++) {
		if (j->keys)
			free(j->keys[i]);
		jfree(j->items[i]);
	}
	free(j->keys);
	free(j->items);
	free(j->str);
	free(j);
}

static void jws(const char **p)
{
	while (**p == ' ' || **p == '\n' || **p == '\t' || **p == '\r')
		(*p)++;
}

static jnode *jparse_value(const char **p, int depth);

static char *jparse_string(const char **p)
{
	strbuf b;

	if (**p != '"')
		return NULL;
	(*p)++;
	sb_init(&b);
	sb_add(&b, "");
	while (**p && **p != '"') {
		if ((unsigned char)**p < 0x20)
			goto bad;
		if (**p == '\\') {
			(*p)++;
			if (**p == 'u') {
				for (int k = 1; k <= 4; k++)
					if (!strchr("0123456789abcdefABCDEF", (*p)[k]) || !(*p)[k])
						goto bad;
				sb_addc(&b, '?');
				*p += 5;
				continue;
			}
			if (!**p || !strchr("\"\\/bfnrt", **p))
				goto bad;
		}
		sb_addc(&b, **p);
		(*p)++;
	}
	if (**p != '"')
		goto bad;
	(*p)++;
	return sb_take(&b);
bad:
	sb_free(&b);
	return NULL;
}

static jnode *jparse_list(const char **p, int depth, int obj)
{
	jnode *j = xcalloc(1, sizeof *j);

	j->t = obj ? J_OBJ : J_ARR;
	(*p)++;
	jws(p);
	if (**p == (obj ? '}' : ']')) {
		(*p)++;
		return j;
	}
	for (;;) {
		char *key = NULL;
		jnode *v;

		jws(p);
		if (obj) {
			key = jparse_string(p);
			jws(p);
			if (!key || **p != ':') {
				free(key);
				goto bad;
			}
			(*p)++;
		}
		v = jparse_value(p, depth + 1);
		if (!v) {
			free(key);
			goto bad;
		}
		j->items = xrealloc(j->items, (j->n + 1) * sizeof *j->items);
		if (obj) {
			j->keys = xrealloc(j->keys, (j->n + 1) * sizeof *j->keys);
			j->keys[j->n] = key;
		}
		j->items[j->n++] = v;
		jws(p);
		if (**p == ',') {
			(*p)++;
			continue;
		}
		if (**p == (obj ? '}' : ']')) {
			(*p)++;
			return j;
		}
		goto bad;
	}
bad:
	jfree(j);
	return NULL;
}

static jnode *jparse_value(const char **p, int depth)
{
	jnode *j;

	jws(p);
	if (depth > 64)
		return NULL;
	if (**p == '{' || **p == '[')
		return jparse_list(p, depth, **p == '{');
	j = xcalloc(1, sizeof *j);
	if (**p == '"') {
		j->t = J_STR;
		j->str = jparse_string(p);
		if (!j->str) {
			free(j);
			return NULL;
		}
	} else if (!strncmp(*p, "null", 4)) {
		j->t = J_NULL;
		*p += 4;
	} else if (!strncmp(*p, "true", 4) || !strncmp(*p, "false", 5)) {
		j->t = J_BOOL;
		j->num = **p == 't';
		*p += **p == 't' ? 4 : 5;
	} else if (**p == '-' || (**p >= '0' && **p <= '9')) {
		char *e;

		j->t = J_NUM;
		j->num = strtod(*p, &e);
		if (e == *p || !isfinite(j->num)) {
			free(j);
			return NULL;
		}
		*p = e;
	} else {
		free(j);
		return NULL;
	}
	return j;
}

/* The whole text as one JSON value, or NULL when it is not valid JSON. */
static jnode *jparse(const char *text)
{
	const char *p = text;
	jnode *j = jparse_value(&p, 0);

	jws(&p);
	if (j && *p) {
		jfree(j);
		return NULL;
	}
	return j;
}

static const jnode *jget(const jnode *j, const char *key)
{
	for (size_t i = 0; j && j->t == J_OBJ && i < j->n; i++)
		if (!strcmp(j->keys[i], key))
			return j->items[i];
	return NULL;
}

static const jnode *jat(const jnode *j, size_t i)
{
	return j && j->t == J_ARR && i < j->n ? j->items[i] : NULL;
}

static size_t jlen(const jnode *j)
{
	return j && j->t == J_ARR ? j->n : 0;
}

/* A number; NAN for null or absent. */
static double jnum_of(const jnode *j, const char *key)
{
	const jnode *v = jget(j, key);

	return v && v->t == J_NUM ? v->num : NAN;
}

/* 1 when key is there and null */
static int jnull(const jnode *j, const char *key)
{
	const jnode *v = jget(j, key);

	return v && v->t == J_NULL;
}

/* ----------------------------------------------------------------- bench */

/* The manual's procedure (as tests/unit/test_gear.c): the motor alone at
 * 800 ... 1800, then each mass; masses 0 stops after the motor alone. */
static char *procedure(const char *head, const char *settle, int masses)
{
	strbuf s;

	sb_init(&s);
	sb_printf(&s, "%s\nstart\n", head);
	for (int n = 800; n <= 1800; n += 100)
		sb_printf(&s, "trim %d; %s record\n", n, settle);
	for (int kg = 1; kg <= masses; kg++) {
		sb_printf(&s, "stop; set variac 0; wait 25\n%s; lock %d; start\n",
			  kg == 1 ? "couple" : "unlock", kg);
		for (int n = 800; n <= 1800; n += 100)
			sb_printf(&s, "trim %d; %s record\n", n, settle);
	}
	return sb_take(&s);
}

static eng_bench *procedure_bench(unsigned long seed, const char *head, const char *settle,
				  int masses)
{
	eng_bench *b = new_bench(&lab_gear, seed);
	char *err = NULL, *script = procedure(head, settle, masses);
	int rc = run(b, script, &err);

	check(rc == 0, "seed %lu, %s: the procedure runs (%s)", seed, head, err ? err : "ok");
	free(err);
	free(script);
	return b;
}

static char *analyze(const eng_session *s, int json)
{
	return run_analysis(gear_analyze, "gear_analyze", s, json);
}

/* ------------------------------------------- the manual, worked out here */

typedef struct pt {
	double N, W;
} pt;

typedef struct want_point {
	double N, W2, W1, Lg, T, Po, eta, oil;
} want_point;

typedef struct want_run {
	double mass, angle;
	size_t n;
	want_point p[64];
} want_run;

typedef struct want {
	size_t nm;
	pt m[64];
	size_t nruns;
	want_run run[8];
} tables;

/* The motor-alone line: W1 at N, by the chord through the two readings
 * either side (the end chords carried 20 rev/min past the ends). */
static double w1_at(const tables *w, double N)
{
	size_t lo = 0, hi;

	if (w->nm == 0 || N < w->m[0].N - 20 || N > w->m[w->nm - 1].N + 20)
		return NAN;
	if (w->nm == 1)
		return w->m[0].W;
	/* the last reading at or below N, kept off the very end */
	for (size_t i = 0; i < w->nm; i++)
		if (w->m[i].N <= N)
			lo = i;
	if (lo > w->nm - 2)
		lo = w->nm - 2;
	hi = lo + 1;
	{
		double f = (N - w->m[lo].N) / (w->m[hi].N - w->m[lo].N);

		return (1 - f) * w->m[lo].W + f * w->m[hi].W;
	}
}

static void work_out(const eng_session *s, tables *w)
{
	memset(w, 0, sizeof *w);
	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		double N = reading_get(r, "speed_rpm", NAN);
		int superseded = 0;

		if (reading_get(r, "running", 0) != 1 || reading_get(r, "coupled", 0) != 0)
			continue;
		for (size_t j = i + 1; j < s->nreadings; j++) {
			const lab_reading *q = s->readings[j];

			if (reading_get(q, "running", 0) == 1 &&
			    reading_get(q, "coupled", 0) == 0 &&
			    fabs(reading_get(q, "speed_rpm", NAN) - N) <= 2)
				superseded = 1;
		}
		if (!superseded && w->nm < 64) {
			/* insertion in speed order */
			size_t k = w->nm++;

			while (k > 0 && w->m[k - 1].N > N) {
				w->m[k] = w->m[k - 1];
				k--;
			}
			w->m[k] = (pt){ N, reading_get(r, "watts", NAN) };
		}
	}
	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		double mass = reading_get(r, "mass", 0), angle = reading_get(r, "angle_deg", 0);
		want_run *u = NULL;
		want_point p;
		size_t k;

		if (reading_get(r, "running", 0) != 1 || reading_get(r, "coupled", 0) != 1 ||
		    !(mass > 0))
			continue;
		for (size_t j = 0; j < w->nruns; j++)
			if (w->run[j].mass == mass && w->run[j].angle == angle)
				u = &w->run[j];
		if (!u) {
			if (w->nruns == 8)
				continue;
			u = &w->run[w->nruns++];
			u->mass = mass;
			u->angle = angle;
		}
		p.N = reading_get(r, "speed_rpm", NAN);
		p.W2 = reading_get(r, "watts", NAN);
		p.T = reading_get(r, "torque", NAN);
		p.oil = reading_get(r, "oil_C", NAN);
		p.W1 = w1_at(w, p.N);
		p.Lg = p.W2 - p.W1;
		p.Po = p.T * 2 * M_PI * p.N / 60;
		p.eta = p.Po / (p.Po + p.Lg);
		if (u->n == 64)
			continue;
		k = u->n++;
		while (k > 0 && u->p[k - 1].N > p.N) {
			u->p[k] = u->p[k - 1];
			k--;
		}
		u->p[k] = p;
	}
}

/* relative difference; both not finite counts as agreeing */
static double rel(double got, double want)
{
	if (!isfinite(want))
		return isfinite(got) ? INFINITY : 0;
	if (!isfinite(got))
		return INFINITY;
	return fabs(got - want) / fmax(fabs(want), 1e-12);
}

static double slope(const double *x, const double *y, size_t n)
{
	double mx = 0, my = 0, sxy = 0, sxx = 0;

	for (size_t i = 0; i < n; i++) {
		mx += x[i] / (double)n;
		my += y[i] / (double)n;
	}
	for (size_t i = 0; i < n; i++) {
		sxy += (x[i] - mx) * (y[i] - my);
		sxx += (x[i] - mx) * (x[i] - mx);
	}
	return sxy / sxx;
}

/* (a) every entry of the tables against the manual's formulas */
static void check_tables(const eng_session *s, const jnode *j, const char *what)
{
	tables w;
	const jnode *motor = jget(j, "motor"), *runs = jget(j, "torques");
	double worst = 0;
	size_t entries = 0;

	work_out(s, &w);
	check(jlen(motor) == w.nm, "%s: %zu motor-alone points (want %zu)", what, jlen(motor),
	      w.nm);
	for (size_t i = 0; i < w.nm && i < jlen(motor); i++) {
		worst = fmax(worst, rel(jnum_of(jat(motor, i), "speed_rpm"), w.m[i].N));
		worst = fmax(worst, rel(jnum_of(jat(motor, i), "watts"), w.m[i].W));
		entries += 2;
	}
	check(jlen(runs) == w.nruns, "%s: %zu torque runs (want %zu)", what, jlen(runs), w.nruns);
	for (size_t i = 0; i < w.nruns && i < jlen(runs); i++) {
		const jnode *u = jat(runs, i), *pts = jget(u, "points");
		const want_run *v = &w.run[i];

		check(jnum_of(u, "mass") == v->mass && jnum_of(u, "angle_deg") == v->angle &&
			  jlen(pts) == v->n,
		      "%s: run %zu is %g kg at %g deg with %zu points (got %g kg, %g deg, %zu)",
		      what, i, v->mass, v->angle, v->n, jnum_of(u, "mass"), jnum_of(u, "angle_deg"),
		      jlen(pts));
		worst = fmax(worst, rel(jnum_of(u, "torque"), v->p[0].T));
		for (size_t k = 0; k < v->n && k < jlen(pts); k++) {
			const jnode *p = jat(pts, k);
			const want_point *q = &v->p[k];
			double got[] = { jnum_of(p, "speed_rpm"),   jnum_of(p, "watts_total"),
					 jnum_of(p, "watts_motor"), jnum_of(p, "gear_loss"),
					 jnum_of(p, "power_out"),   jnum_of(p, "efficiency"),
					 jnum_of(p, "torque"),      jnum_of(p, "oil_C") };
			double exp[] = { q->N, q->W2, q->W1, q->Lg, q->Po, q->eta, q->T, q->oil };

			for (size_t e = 0; e < sizeof got / sizeof got[0]; e++) {
				worst = fmax(worst, rel(got[e], exp[e]));
				entries++;
			}
		}
	}
	check(entries > 0 && worst <= 1e-6,
	      "%s: all %zu table entries agree with the manual's formulas worked out here "
	      "(worst relative difference %.2g)",
	      what, entries, worst);
}

static void check_text(const char *text, const char *what)
{
	check(strstr(text, "Graph 1: gear loss") && strstr(text, "Graph 2: efficiency"),
	      "%s: both graphs are drawn", what);
	check(strstr(text, "1 = 1 kg  2 = 2 kg  3 = 3 kg  4 = 4 kg") != NULL,
	      "%s: the legend says which marker is which mass", what);
	check(longest_line(text) <= 78, "%s: no text line over 78 columns (longest %zu)", what,
	      longest_line(text));
	check(strstr(text, "times as") && strstr(text, "Circulating power"),
	      "%s: the circulating power is stated", what);
}

/* (a) and (b): the real bench with its defaults */
static void test_defaults(unsigned long seed)
{
	eng_bench *b = procedure_bench(seed, "# defaults", "", 4);
	char *json = analyze(b->sess, 1), *text = analyze(b->sess, 0), what[32];
	jnode *j = jparse(json);
	const jnode *runs = jget(j, "torques");
	int order = 1, rises = 1, fit = 1, ratio = 1;

	snprintf(what, sizeof what, "defaults, seed %lu", seed);
	check(j && j->t == J_OBJ, "%s: the JSON is valid", what);
	check(jget(j, "lab") && jget(j, "lab")->t == J_STR && !strcmp(jget(j, "lab")->str, "gear"),
	      "%s: \"lab\":\"gear\"", what);
	check_tables(b->sess, j, what);
	check(jlen(jget(j, "motor")) == 11 && jlen(runs) == 4, "%s: 11 speeds and 4 torques", what);
	for (size_t k = 0; k < 11 && jlen(runs) == 4; k++)
		for (size_t i = 1; i < 4; i++) {
			double lo = jnum_of(jat(jget(jat(runs, i - 1), "points"), k), "efficiency");
			double hi = jnum_of(jat(jget(jat(runs, i), "points"), k), "efficiency");

			if (!(hi > lo)) {
				order = 0;
				printf("  at speed %zu: eta %zu kg %.4f, %zu kg %.4f\n", k, i, lo,
				       i + 1, hi);
			}
		}
	check(order, "%s: eta(4 kg) > eta(3) > eta(2) > eta(1) at each of the 11 speeds", what);
	for (size_t i = 0; i < jlen(runs); i++) {
		const jnode *pts = jget(jat(runs, i), "points");
		size_t n = jlen(pts);
		double x[64], y[64];

		for (size_t k = 0; k < n && k < 64; k++) {
			x[k] = jnum_of(jat(pts, k), "speed_rpm");
			y[k] = jnum_of(jat(pts, k), "gear_loss");
			if (i == 3 && !(jnum_of(jat(pts, k), "power_out") >
					5 * jnum_of(jat(pts, k), "watts_total")))
				ratio = 0;
		}
		if (!(n >= 2 && y[n - 1] > y[0]))
			rises = 0;
		if (!(n >= 2 && slope(x, y, n) > 0))
			fit = 0;
	}
	check(rises, "%s: for every torque the gear loss at the last speed beats the first's",
	      what);
	check(fit, "%s: for every torque the least-squares slope of L_g against N is > 0", what);
	check(ratio, "%s: with 4 kg P_O is over 5 times W2 at every speed", what);
	if (jlen(runs) == 4) {
		const jnode *p1 = jget(jat(runs, 0), "points"), *p4 = jget(jat(runs, 3), "points");

		printf("  %s: eta 1 kg %.2f %% at %.0f, %.2f %% at %.0f; "
		       "4 kg %.2f %% at %.0f, %.2f %% at %.0f rev/min\n",
		       what, 100 * jnum_of(jat(p1, 0), "efficiency"), jnum_of(jat(p1, 0), "speed_rpm"),
		       100 * jnum_of(jat(p1, 10), "efficiency"), jnum_of(jat(p1, 10), "speed_rpm"),
		       100 * jnum_of(jat(p4, 0), "efficiency"), jnum_of(jat(p4, 0), "speed_rpm"),
		       100 * jnum_of(jat(p4, 10), "efficiency"), jnum_of(jat(p4, 10), "speed_rpm"));
		printf("  %s: L_g 1 kg %.1f W at 800, 4 kg %.1f W at 1800; P_O/W2 up to %.1f\n",
		       what, jnum_of(jat(p1, 0), "gear_loss"), jnum_of(jat(p4, 10), "gear_loss"),
		       jnum_of(j, "circulating_ratio"));
	}
	check_text(text, what);
	if (seed == 1 && getenv("GEAR_SHOW"))
		fputs(text, stdout);
	jfree(j);
	free(json);
	free(text);
	bench_free(b);
}

/* (c) the ideal rig: eta against labs/gear.md's losses, warm oil (tests/gear_losses.h) */
static void test_ideal(void)
{
	eng_bench *b = procedure_bench(1, "set ideal 1", "wait 6;", 4);
	char *json = analyze(b->sess, 1), *text = analyze(b->sess, 0);
	jnode *j = jparse(json);
	const jnode *runs = jget(j, "torques");
	double worst = 0;
	size_t n = 0;

	check(j != NULL, "ideal: the JSON is valid");
	check_tables(b->sess, j, "ideal");
	for (size_t i = 0; i < jlen(runs); i++) {
		const jnode *pts = jget(jat(runs, i), "points");

		for (size_t k = 0; k < jlen(pts); k++) {
			const jnode *p = jat(pts, k);
			double N = jnum_of(p, "speed_rpm"), T = jnum_of(p, "torque");
			double Po = T * 2 * M_PI * N / 60;
			double eta = Po / (Po + md_gear_loss(N, T, 45));

			worst = fmax(worst, rel(jnum_of(p, "efficiency"), eta));
			n++;
		}
	}
	check(n == 44 && worst < 0.005,
	      "ideal: all %zu efficiencies within 0.5%% of P_O / (P_O + L_g model) "
	      "(worst %.4f%%)",
	      n, 100 * worst);
	check_text(text, "ideal");
	jfree(j);
	free(json);
	free(text);
	bench_free(b);
}

/* (d) sessions with too little in them */
static void test_few(void)
{
	eng_session *s = session_new(&lab_gear, 1);
	char *json = analyze(s, 1), *text = analyze(s, 0);
	jnode *j = jparse(json);
	eng_bench *b;
	lab_reading *r;

	check(j && jget(j, "motor") && jlen(jget(j, "motor")) == 0 && jget(j, "torques") &&
		  jlen(jget(j, "torques")) == 0,
	      "empty session: valid JSON with no motor points and no torques (%s)", json);
	check(strstr(text, "No readings yet") && longest_line(text) <= 78,
	      "empty session: a sentence, not an error");
	jfree(j);
	free(json);
	free(text);
	session_free(s);

	b = procedure_bench(1, "# motor alone", "", 0);
	json = analyze(b->sess, 1);
	text = analyze(b->sess, 0);
	j = jparse(json);
	check(j && jlen(jget(j, "motor")) == 11 && jlen(jget(j, "torques")) == 0,
	      "motor readings only: valid JSON, 11 motor points, no torques");
	check(strstr(text, "No torque runs yet") && strstr(text, "Motor alone") &&
		  !strstr(text, "Graph 1") && longest_line(text) <= 78,
	      "motor readings only: the motor table and a sentence, no graphs");
	/* the sentence leads to a torque run the bench takes: C1 and C2 are
	 * refused until the variac is at 0 and the shaft has run down */
	check(strstr(text, "set variac 0") && strstr(text, "wait 25"),
	      "motor readings only: the way to a torque run sets the variac to 0 and waits for the shaft");
	check_tables(b->sess, j, "motor only");
	jfree(j);
	free(json);
	free(text);

	/* a repeat at 1000 (the later reading stands), a loaded reading past
	 * the motor line's reach, the motor off, C1 closed with no mass */
	r = reading_new(b->sess->tick, "motor 1001");
	reading_num(r, "running", 1);
	reading_num(r, "speed_rpm", 1001);
	reading_num(r, "watts", 77);
	reading_num(r, "coupled", 0);
	session_add_reading(b->sess, r);
	for (int k = 0; k < 4; k++) {
		static const double rpm[] = { 1000, 1815, 1830, 1200 };
		static const double on[] = { 1, 1, 1, 0 };

		r = reading_new(b->sess->tick, "loaded");
		reading_num(r, "running", on[k]);
		reading_num(r, "speed_rpm", rpm[k]);
		reading_num(r, "watts", on[k] ? 150 : 0);
		reading_num(r, "coupled", 1);
		reading_num(r, "mass", 2);
		reading_num(r, "angle_deg", 5);
		reading_num(r, "torque", 2 * GEAR_G * 0.5 * cos(5 * M_PI / 180));
		session_add_reading(b->sess, r);
	}
	r = reading_new(b->sess->tick, "no mass");
	reading_num(r, "running", 1);
	reading_num(r, "speed_rpm", 900);
	reading_num(r, "watts", 90);
	reading_num(r, "coupled", 1);
	reading_num(r, "mass", 0);
	session_add_reading(b->sess, r);
	json = analyze(b->sess, 1);
	text = analyze(b->sess, 0);
	j = jparse(json);
	{
		const jnode *m = jget(j, "motor"),
			    *pts = jget(jat(jget(j, "torques"), 0), "points");
		int found = 0;

		for (size_t i = 0; i < jlen(m); i++)
			if (fabs(jnum_of(jat(m, i), "speed_rpm") - 1000) <= 2)
				found += jnum_of(jat(m, i), "watts") == 77;
		check(j && jlen(m) == 11 && found == 1,
		      "a speed recorded again keeps the later reading (11 points, 77 W at 1001)");
		check(jlen(pts) == 3 && isfinite(jnum_of(jat(pts, 1), "watts_motor")) &&
			  !isfinite(jnum_of(jat(pts, 2), "watts_motor")) &&
			  jget(jat(pts, 2), "note") && jnull(jat(pts, 2), "watts_motor"),
		      "W1 is carried 20 rev/min past the motor line and no further (null, a note)");
		check(jnum_of(jget(j, "skipped"), "motor_off") == 1 &&
			  jnum_of(jget(j, "skipped"), "no_torque") == 1,
		      "the motor-off and no-mass readings are counted as left out");
		check(strstr(text, "Readings left out: 2 of") && strstr(text, "(no W1)") &&
			  longest_line(text) <= 78,
		      "the text says what was left out and which points have no W1");
	}
	check_tables(b->sess, j, "odd readings");
	jfree(j);
	free(json);
	free(text);
	bench_free(b);

	/* torques but no motor-alone readings */
	s = session_new(&lab_gear, 1);
	r = reading_new(0, "loaded");
	reading_num(r, "running", 1);
	reading_num(r, "speed_rpm", 1000);
	reading_num(r, "watts", 150);
	reading_num(r, "coupled", 1);
	reading_num(r, "mass", 1);
	reading_num(r, "torque", GEAR_G * 0.5);
	session_add_reading(s, r);
	json = analyze(s, 1);
	text = analyze(s, 0);
	j = jparse(json);
	check(j && jlen(jget(j, "motor")) == 0 &&
		  jnull(jat(jget(jat(jget(j, "torques"), 0), "points"), 0), "efficiency"),
	      "no motor readings: valid JSON, the efficiency null");
	check(strstr(text, "No motor-alone readings") && longest_line(text) <= 78,
	      "no motor readings: the text says so");
	jfree(j);
	free(json);
	free(text);
	session_free(s);
}

int main(void)
{
	gsl_set_error_handler_off();
	/* what the defaults must show holds on every seed, not on a lucky one */
	for (unsigned long seed = 1; seed <= 5; seed++)
		test_defaults(seed);
	test_ideal();
	test_few();
	return check_done();
}
