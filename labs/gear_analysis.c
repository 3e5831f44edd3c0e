/*
 * labs/gear_analysis.c - what the lab manual asks of the gear-train
 * readings (labs/gear.md, "Model" and "Analysis"), done as the student does
 * it with the wattmeter's readings and a slide rule:
 *
 *  - the motor alone (C1 open, motor running): W1 = L_M at each speed N.
 *    A speed recorded again (within 2 rev/min) keeps the later reading, the
 *    settled one; the points are taken in order of speed;
 *  - the loop closed with a torque locked in: the readings fall into runs,
 *    one per mass and rod angle, in the order they were first recorded.
 *    For each point W2 = L_M + L_g, and W1 at the same speed is read off
 *    the motor-alone line: straight lines between its points, carried on
 *    at most 20 rev/min past its ends (the tachometer cannot hit a target
 *    exactly) and never further: outside that, W1 is left out with a note;
 *  - L_g = W2 - W1; T = m g l cos(theta), as recorded with the reading;
 *    w = 2 pi N / 60; P_O = T w goes round the loop; P_i = P_O + L_g is
 *    the gears' input, worked out, never read off a meter; and
 *    eta = P_O / (P_O + L_g);
 *  - the circulating power is the largest P_O / W2: how many times more
 *    power goes through the gears than the mains supplies;
 *  - the graphs: L_g against N and eta against N, the runs on one graph
 *    each, told apart by their marker (the mass's digit when it has one).
 *
 * A reading with the motor off, or with C1 closed and no torque locked in,
 * is not a point: it is counted and left out.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "gear.h"
#include "report.h"

#define GA_COLUMNS  78 /* the TUI's analysis pane */
#define GA_SAME_RPM 2  /* rev/min: closer than this is the same speed again */
#define GA_REACH    20 /* rev/min: how far W1 is carried past its readings */
#define GA_MAX_RUNS 8  /* runs on one graph: the markers there are */

typedef struct ga_point {
	double N, omega, W2, W1, Lg, T, Po, eta, oil;
	int outside; /* no W1 within GA_REACH of N */
} ga_point;

typedef struct ga_run {
	double mass, angle, T;
	char label[40];
	char mark;
	size_t n;
	ga_point *pt;
} ga_run;

typedef struct ga_motor {
	double N, W;
} ga_motor;

typedef struct ga_result {
	size_t readings, off, no_mass, outside;
	size_t nm;
	ga_motor *m;
	size_t nruns;
	ga_run *run;
	/* the largest P_O / W2 */
	double ratio;
	const ga_run *ratio_run;
	const ga_point *ratio_pt;
} ga_result;

static double ga_omega(double N)
{
	return 2 * M_PI * N / 60;
}

static int ga_running(const lab_reading *r)
{
	return reading_get(r, "running", 0) == 1 && isfinite(reading_get(r, "speed_rpm", NAN)) &&
	       isfinite(reading_get(r, "watts", NAN));
}

static int ga_is_motor(const lab_reading *r)
{
	return ga_running(r) && reading_get(r, "coupled", 0) == 0;
}

static int ga_by_speed(const void *a, const void *b)
{
	double x = ((const ga_motor *)a)->N, y = ((const ga_motor *)b)->N;

	return (x > y) - (x < y);
}

/* The motor-alone points: a reading stands unless a later motor-alone
 * reading is at the same speed. */
static void ga_motor_points(const eng_session *s, ga_result *res)
{
	res->m = xcalloc(s->nreadings + 1, sizeof *res->m);
	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		double N = reading_get(r, "speed_rpm", NAN);
		int later = 0;

		if (!ga_is_motor(r))
			continue;
		for (size_t j = i + 1; j < s->nreadings && !later; j++)
			later =
			    ga_is_motor(s->readings[j]) &&
			    fabs(reading_get(s->readings[j], "speed_rpm", NAN) - N) <= GA_SAME_RPM;
		if (!later)
			res->m[res->nm++] = (ga_motor){ N, reading_get(r, "watts", NAN) };
	}
	qsort(res->m, res->nm, sizeof *res->m, ga_by_speed);
}

/* W1 at N: straight lines between the motor-alone points, carried on at
 * most GA_REACH past the first and last; NAN further out or with none. */
static double ga_motor_at(const ga_result *res, double N)
{
	const ga_motor *m = res->m;
	size_t k = 0;

	if (res->nm == 0 || N < m[0].N - GA_REACH || N > m[res->nm - 1].N + GA_REACH)
		return NAN;
	if (res->nm == 1)
		return m[0].W;
	while (k + 2 < res->nm && N > m[k + 1].N)
		k++;
	return m[k].W + (m[k + 1].W - m[k].W) * (N - m[k].N) / (m[k + 1].N - m[k].N);
}

/* The marker of a run: its mass's digit when that is free, else a symbol. */
static char ga_mark(const ga_result *res, size_t i)
{
	static const char spare[] = "o+x@%&=$";
	const ga_run *u = &res->run[i];
	char want = 0;

	if (u->mass == floor(u->mass) && u->mass >= 1 && u->mass <= 9)
		want = (char)('0' + (int)u->mass);
	for (size_t k = 0; k < i && want; k++)
		if (res->run[k].mark == want)
			want = 0;
	for (size_t s = 0; !want && s < sizeof spare - 1; s++) {
		want = spare[s];
		for (size_t k = 0; k < i && want; k++)
			if (res->run[k].mark == want)
				want = 0;
	}
	return want ? want : '#';
}

static ga_run *ga_run_of(ga_result *res, double mass, double angle, double T, size_t cap)
{
	ga_run *u;

	for (size_t i = 0; i < res->nruns; i++)
		if (res->run[i].mass == mass && res->run[i].angle == angle)
			return &res->run[i];
	res->run = xrealloc(res->run, (res->nruns + 1) * sizeof *res->run);
	u = &res->run[res->nruns];
	memset(u, 0, sizeof *u);
	u->mass = mass;
	u->angle = angle;
	u->T = T;
	u->pt = xcalloc(cap, sizeof *u->pt);
	if (angle != 0)
		snprintf(u->label, sizeof u->label, "%g kg at %g deg", mass, angle);
	else
		snprintf(u->label, sizeof u->label, "%g kg", mass);
	u->mark = ga_mark(res, res->nruns);
	res->nruns++;
	return u;
}

/* A point into its run, after every point of no greater speed. */
static void ga_add_point(ga_run *u, const ga_point *p)
{
	size_t at = u->n;

	while (at > 0 && u->pt[at - 1].N > p->N)
		at--;
	memmove(u->pt + at + 1, u->pt + at, (u->n - at) * sizeof *p);
	u->pt[at] = *p;
	u->n++;
}

static void ga_torque_points(const eng_session *s, ga_result *res)
{
	res->ratio = NAN;
	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		double mass = reading_get(r, "mass", 0);
		ga_point p = { 0 };
		ga_run *u;

		if (!ga_running(r)) {
			res->off++;
			continue;
		}
		if (reading_get(r, "coupled", 0) == 0)
			continue;
		if (!(mass > 0)) {
			res->no_mass++;
			continue;
		}
		p.N = reading_get(r, "speed_rpm", NAN);
		p.W2 = reading_get(r, "watts", NAN);
		p.T = reading_get(r, "torque", NAN);
		p.oil = reading_get(r, "oil_C", NAN);
		p.omega = ga_omega(p.N);
		p.W1 = ga_motor_at(res, p.N);
		p.outside = !isfinite(p.W1);
		res->outside += (size_t)p.outside;
		p.Lg = p.W2 - p.W1;
		p.Po = p.T * p.omega;
		p.eta = p.Po / (p.Po + p.Lg);
		u = ga_run_of(res, mass, reading_get(r, "angle_deg", 0), p.T, s->nreadings);
		ga_add_point(u, &p);
	}
	/* pointers only once the runs have stopped moving */
	for (size_t i = 0; i < res->nruns; i++)
		for (size_t k = 0; k < res->run[i].n; k++) {
			const ga_point *p = &res->run[i].pt[k];
			double q = p->Po / p->W2;

			if (p->W2 > 0 && isfinite(q) && !(q <= res->ratio)) {
				res->ratio = q;
				res->ratio_run = &res->run[i];
				res->ratio_pt = p;
			}
		}
}

static void ga_build(const eng_session *s, ga_result *res)
{
	res->readings = s->nreadings;
	ga_motor_points(s, res);
	ga_torque_points(s, res);
}

static void ga_free(ga_result *res)
{
	for (size_t i = 0; i < res->nruns; i++)
		free(res->run[i].pt);
	free(res->run);
	free(res->m);
}

/* ------------------------------------------------------------------ JSON */

static void ga_json_run(json_writer *w, const ga_run *u)
{
	jw_obj(w);
	jw_knum(w, "mass", u->mass);
	jw_knum(w, "angle_deg", u->angle);
	jw_knum(w, "torque", u->T);
	jw_key(w, "points");
	jw_arr(w);
	for (size_t k = 0; k < u->n; k++) {
		const ga_point *p = &u->pt[k];

		jw_obj(w);
		jw_knum(w, "speed_rpm", p->N);
		jw_knum(w, "omega", p->omega);
		jw_knum(w, "torque", p->T);
		jw_knum(w, "watts_total", p->W2);
		jw_knum(w, "watts_motor", p->W1);
		jw_knum(w, "gear_loss", p->Lg);
		jw_knum(w, "power_out", p->Po);
		jw_knum(w, "power_in", p->Po + p->Lg);
		jw_knum(w, "efficiency", p->eta);
		jw_knum(w, "oil_C", p->oil);
		if (p->outside)
			jw_kstr(w, "note",
				"no motor-alone reading within 20 rev/min of this speed");
		jw_obj_end(w);
	}
	jw_arr_end(w);
	jw_obj_end(w);
}

static void ga_json(const ga_result *res, strbuf *out)
{
	json_writer w;

	jw_init(&w, out);
	jw_obj(&w);
	jw_kstr(&w, "lab", "gear");
	jw_kint(&w, "readings", (long)res->readings);
	jw_key(&w, "skipped");
	jw_obj(&w);
	jw_kint(&w, "motor_off", (long)res->off);
	jw_kint(&w, "no_torque", (long)res->no_mass);
	jw_obj_end(&w);
	jw_key(&w, "motor");
	jw_arr(&w);
	for (size_t i = 0; i < res->nm; i++) {
		jw_obj(&w);
		jw_knum(&w, "speed_rpm", res->m[i].N);
		jw_knum(&w, "omega", ga_omega(res->m[i].N));
		jw_knum(&w, "watts", res->m[i].W);
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_key(&w, "torques");
	jw_arr(&w);
	for (size_t i = 0; i < res->nruns; i++)
		ga_json_run(&w, &res->run[i]);
	jw_arr_end(&w);
	jw_knum(&w, "circulating_ratio", res->ratio);
	jw_obj_end(&w);
}

/* ------------------------------------------------------------------ text */

static void ga_text_motor(const ga_result *res, strbuf *out)
{
	sb_add(out, "Motor alone (C1 open): W1 = L_M, the motor's own loss\n"
		    "   N        w        W1\n"
		    "   rev/min  rad/s    W\n");
	for (size_t i = 0; i < res->nm; i++) {
		rp_cell(out, res->m[i].N, 7, 0);
		rp_cell(out, ga_omega(res->m[i].N), 10, 2);
		rp_cell(out, res->m[i].W, 8, 1);
		sb_addc(out, '\n');
	}
	sb_addc(out, '\n');
}

static void ga_text_run(const ga_run *u, strbuf *out)
{
	sb_printf(out, "%g kg on the rod at theta = %g deg: T = m g l cos(theta) = %.3f N m\n",
		  u->mass, u->angle, u->T);
	sb_add(out, "   N        W2       W1       L_g      P_O       P_i       eta     oil\n"
		    "   rev/min  W        W        W        W         W         %       degC\n");
	for (size_t k = 0; k < u->n; k++) {
		const ga_point *p = &u->pt[k];

		rp_cell(out, p->N, 7, 0);
		rp_cell(out, p->W2, 9, 1);
		rp_cell(out, p->W1, 9, 1);
		rp_cell(out, p->Lg, 9, 1);
		rp_cell(out, p->Po, 10, 1);
		rp_cell(out, p->Po + p->Lg, 10, 1);
		rp_cell(out, 100 * p->eta, 8, 2);
		rp_cell(out, p->oil, 7, 1);
		if (p->outside)
			sb_add(out, "  (no W1)");
		sb_addc(out, '\n');
	}
	sb_addc(out, '\n');
}

/* One graph of y against N, a series per run (at most GA_MAX_RUNS). */
static void ga_plot(const ga_result *res, int eff, strbuf *out)
{
	rp_series sr[GA_MAX_RUNS];
	double *x[GA_MAX_RUNS], *y[GA_MAX_RUNS];
	char legend[GA_MAX_RUNS][48];
	rp_plot_spec sp = { .xlabel = "speed N, rev/min" };
	size_t ns = 0;
	double lo = INFINITY, hi = -INFINITY;

	if (eff) {
		sp.title = "Graph 2: efficiency eta = P_O / (P_O + L_g) against speed";
		sp.ylabel = "efficiency eta, %";
	} else {
		sp.title = "Graph 1: gear loss L_g = W2 - W1 against speed";
		sp.ylabel = "gear loss L_g, W";
	}
	for (size_t i = 0; i < res->nruns && ns < GA_MAX_RUNS; i++) {
		const ga_run *u = &res->run[i];

		x[ns] = xcalloc(u->n + 1, sizeof **x);
		y[ns] = xcalloc(u->n + 1, sizeof **y);
		for (size_t k = 0; k < u->n; k++) {
			x[ns][k] = u->pt[k].N;
			y[ns][k] = eff ? 100 * u->pt[k].eta : u->pt[k].Lg;
			if (isfinite(y[ns][k])) {
				lo = fmin(lo, x[ns][k]);
				hi = fmax(hi, x[ns][k]);
			}
		}
		snprintf(legend[ns], sizeof legend[ns], "= %s", u->label);
		sr[ns] = (rp_series){ x[ns], y[ns], u->n, u->mark, legend[ns], RP_JOINED };
		ns++;
	}
	/* ticks at the procedure's steps of 100 rev/min, when they fit */
	sp.xstep = hi - lo <= 1500 ? 100 : 0;
	sp.series = sr;
	sp.nseries = ns;
	rp_plot(out, &sp);
	for (size_t i = 0; i < ns; i++) {
		free(x[i]);
		free(y[i]);
	}
}

/* Why readings are not points, wrapped. */
static void ga_text_skipped(const ga_result *res, strbuf *out)
{
	strbuf t;

	if (res->off + res->no_mass == 0)
		return;
	sb_init(&t);
	sb_printf(&t, "Readings left out: %zu of %zu,", res->off + res->no_mass, res->readings);
	if (res->off)
		sb_printf(&t, " %zu with the motor off%s", res->off, res->no_mass ? "," : "");
	if (res->no_mass)
		sb_printf(&t, " %zu with C1 closed and no torque locked in", res->no_mass);
	sb_addc(&t, '.');
	rp_wrap(out, t.s, GA_COLUMNS, 0);
	sb_free(&t);
	sb_addc(out, '\n');
}

static void ga_text_circulating(const ga_result *res, strbuf *out)
{
	const ga_point *p = res->ratio_pt;
	char *t;

	if (!p)
		return;
	t = xasprintf("Circulating power: with %s at %.0f rev/min, P_O = T w = %.0f W goes "
		      "round the loop while the wattmeter reads W2 = %.0f W: %.1f times as "
		      "much. The mains supplies only the losses.",
		      res->ratio_run->label, p->N, p->Po, p->W2, res->ratio);
	rp_wrap(out, t, GA_COLUMNS, 0);
	free(t);
	sb_addc(out, '\n');
}

static void ga_text(const ga_result *res, strbuf *out)
{
	int drawable = 0;

	sb_add(out, "GEAR TRAIN EFFICIENCY: ANALYSIS OF THE READINGS\n\n");
	if (res->readings == 0) {
		rp_wrap(out,
			"No readings yet: with C1 open, start the motor, trim 800 and record; "
			"then 900 ... 1800 rev/min.",
			GA_COLUMNS, 0);
		return;
	}
	ga_text_skipped(res, out);
	if (res->nm == 0)
		rp_wrap(out,
			"No motor-alone readings yet (C1 open, motor running): W1, and so the "
			"gear loss L_g = W2 - W1 and the efficiency, cannot be worked out. "
			"Stop, set variac 0 and wait 25 for the shaft to stop; then uncouple, "
			"start, trim to each speed and record.",
			GA_COLUMNS, 0);
	else
		ga_text_motor(res, out);
	if (res->nruns == 0) {
		rp_wrap(out,
			"No torque runs yet: stop, set variac 0 and wait 25 for the shaft to "
			"stop (C1 and C2 are worked only at rest); then couple, lock 1 (kg), "
			"start, trim to each speed and record; repeat with 2, 3 and 4 kg.",
			GA_COLUMNS, 0);
		return;
	}
	if (res->nm == 0)
		sb_addc(out, '\n');
	for (size_t i = 0; i < res->nruns; i++)
		ga_text_run(&res->run[i], out);
	sb_add(out, "L_g = W2 - W1 (W1 read off the motor-alone line at the same N);\n"
		    "P_O = T w, w = 2 pi N / 60; P_i = P_O + L_g; eta = P_O / P_i.\n");
	if (res->outside) {
		char *t = xasprintf("Note: %zu point%s (no W1) %s more than %d rev/min outside "
				    "the motor-alone readings' speeds: not worked out.",
				    res->outside, res->outside == 1 ? "" : "s",
				    res->outside == 1 ? "lies" : "lie", GA_REACH);

		rp_wrap(out, t, GA_COLUMNS, 0);
		free(t);
	}
	sb_addc(out, '\n');
	ga_text_circulating(res, out);
	for (size_t i = 0; i < res->nruns; i++)
		for (size_t k = 0; k < res->run[i].n; k++)
			drawable |= isfinite(res->run[i].pt[k].eta);
	if (!drawable)
		return;
	ga_plot(res, 0, out);
	sb_addc(out, '\n');
	ga_plot(res, 1, out);
	sb_addc(out, '\n');
	rp_wrap(out,
		"Closing the loop raises the armature current, so W2 - W1 also credits the "
		"gears with some extra copper loss in the motor. The lightest torque's "
		"results are the least certain: L_g is a small difference of two readings.",
		GA_COLUMNS, 0);
}

int gear_analyze(const struct eng_session *s, int json, strbuf *out, char **cause)
{
	ga_result res = { 0 };

	(void)cause;
	ga_build(s, &res);
	if (json)
		ga_json(&res, out);
	else
		ga_text(&res, out);
	ga_free(&res);
	return 0;
}

/* The reading an answer stands on: of the runs with kg on the rod, the point
 * nearest N on the tachometer, within GA_ANSWER_RPM (a trim holds the
 * tachometer on its target). */
#define GA_ANSWER_RPM 30.0
int gear_own_point(const struct eng_session *s, double kg, double N, double *Lg, double *eta,
		   char **cause)
{
	ga_result res = { 0 };
	const ga_point *best = NULL;

	ga_build(s, &res);
	for (size_t i = 0; i < res.nruns; i++)
		for (size_t k = 0; res.run[i].mass == kg && k < res.run[i].n; k++) {
			const ga_point *p = &res.run[i].pt[k];

			if (!p->outside && isfinite(p->Lg) && fabs(p->N - N) <= GA_ANSWER_RPM &&
			    (!best || fabs(p->N - N) < fabs(best->N - N)))
				best = p;
		}
	if (best) {
		*Lg = best->Lg;
		*eta = best->eta;
	} else {
		*cause = xasprintf("the analysis needs a reading at %g rev/min with %g kg on the rod "
				   "(C1 closed) and the motor alone near that speed",
				   N, kg);
	}
	ga_free(&res);
	return best ? 0 : -1;
}
