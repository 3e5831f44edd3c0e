/*
 * tests/unit/test_corners.c - every bench at the corners of its parameter
 * ranges, the way a fuzzer broke the fixed-step integrator: each parameter
 * at its minimum and at its maximum, and several at once (lightest and
 * stiffest, heaviest and softest, most and least damped), with the textbook
 * rig (ideal 1) and the real one. At every corner:
 *   - nothing diverges;
 *   - with no input, the stored energy never grows (every tick);
 *   - where a closed form exists, the bench follows it: the free bar's
 *     release response, the forced bar's steady state, the gear motor's
 *     no-load wattmeter reading.
 * The closed forms are written out here from the physics, not taken from
 * the labs.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/forced.h"
#include "../../labs/free.h"
#include "../../labs/gear.h"
#include "check.h"
#include "gear_losses.h"

typedef struct corner {
	char name[96];
	double p[LAB_MAX_PARAMS];
} corner;

static void defaults(const lab_ops *lab, double *p)
{
	for (size_t i = 0; i < lab->nparams; i++)
		p[i] = lab->params[i].def;
}

static size_t pindex(const lab_ops *lab, const char *name)
{
	for (size_t i = 0; i < lab->nparams; i++)
		if (strcmp(lab->params[i].name, name) == 0)
			return i;
	printf("FAIL: %s has no parameter %s\n", lab->id, name);
	exit(1);
}

/* The corners of lab: each real parameter at each end, then the named
 * combinations in combos ("K=max,mbar=min;..."): "min" and "max" are the
 * range's ends, anything else a number. fix() moves what must follow (a
 * spring beyond a shortened bar). Returns how many. */
static size_t make_corners(const lab_ops *lab, const char *const *combos, void (*fix)(double *p),
			   corner *out, size_t cap)
{
	size_t n = 0;

	for (size_t i = 0; i < lab->nparams && n + 2 <= cap; i++) {
		const lab_param *pp = &lab->params[i];

		if (pp->kind != LAB_REAL)
			continue;
		for (int end = 0; end < 2; end++) {
			corner *c = &out[n++];

			defaults(lab, c->p);
			c->p[i] = end ? pp->max : pp->min;
			fix(c->p);
			snprintf(c->name, sizeof c->name, "%s=%g", pp->name, c->p[i]);
		}
	}
	for (size_t k = 0; combos[k] && n < cap; k++) {
		corner *c = &out[n++];
		char buf[256], *save = NULL;

		defaults(lab, c->p);
		snprintf(buf, sizeof buf, "%s", combos[k]);
		for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
			char *eq = strchr(tok, '=');
			size_t i;

			*eq = '\0';
			i = pindex(lab, tok);
			c->p[i] = strcmp(eq + 1, "min") == 0   ? lab->params[i].min
				  : strcmp(eq + 1, "max") == 0 ? lab->params[i].max
							       : atof(eq + 1);
		}
		fix(c->p);
		snprintf(c->name, sizeof c->name, "%s", combos[k]);
	}
	return n;
}

/* One tick at a time, so the energy is seen at every tick. Returns the
 * largest rise of energy from one tick to the next, relative to the energy
 * at the start; -1 (and a FAIL) on divergence. */
static double advance_watching(const lab_ops *lab, lab_model *m, long ticks, const char *what)
{
	double e_prev = lab->energy(m), e_ref = e_prev > 0 ? e_prev : 1e-30, rise = 0;
	char *cause = NULL;

	for (long k = 0; k < ticks; k++) {
		double e;

		if (lab->advance(m, 1, &cause)) {
			check(0, "%s: diverged (%s)", what, cause);
			free(cause);
			return -1;
		}
		e = lab->energy(m);
		if ((e - e_prev) / e_ref > rise)
			rise = (e - e_prev) / e_ref;
		e_prev = e;
	}
	return rise;
}

static int advance_quiet(const lab_ops *lab, lab_model *m, long ticks, const char *what)
{
	char *cause = NULL;

	if (lab->advance(m, ticks, &cause)) {
		check(0, "%s: diverged (%s)", what, cause);
		free(cause);
		return -1;
	}
	return 0;
}

static int act(const lab_ops *lab, lab_model *m, const char *name, const char *arg)
{
	strbuf out;
	char *cause = NULL, *argv[1] = { (char *)arg };
	int rc = -1;

	sb_init(&out);
	for (size_t i = 0; i < lab->nactions; i++)
		if (strcmp(lab->actions[i].name, name) == 0)
			rc = lab->act(m, i, arg ? 1 : 0, argv, &out, &cause);
	if (rc)
		printf("# %s %s refused: %s\n", name, arg ? arg : "", cause ? cause : "?");
	free(cause);
	sb_free(&out);
	return rc;
}

/* ---------------------------------------------------------------- free */

static void free_fix(double *p)
{
	if (p[FREE_A] > p[FREE_L])
		p[FREE_A] = p[FREE_L];
	if (p[FREE_B] > p[FREE_L])
		p[FREE_B] = p[FREE_L];
}

/* I th'' + c th' + k th = 0 from th0 at rest: the three cases. */
static double free_closed(double I, double c, double k, double th0, double t)
{
	double a = c / (2 * I), w0 = sqrt(k / I);

	if (a < w0 * (1 - 1e-9)) {
		double wd = sqrt(w0 * w0 - a * a);

		return th0 * exp(-a * t) * (cos(wd * t) + a / wd * sin(wd * t));
	}
	if (a > w0 * (1 + 1e-9)) {
		double s = sqrt(a * a - w0 * w0), r1 = -a + s, r2 = -a - s;

		/* th0 (r2 e^{r1 t} - r1 e^{r2 t}) / (r2 - r1), written so that
		 * the slow root's term does not lose its digits */
		return th0 * (r2 * exp(r1 * t) - r1 * exp(r2 * t)) / (r2 - r1);
	}
	return th0 * exp(-a * t) * (1 + a * t);
}

static void free_corner(const corner *c, int ideal)
{
	const lab_ops *lab = &lab_free;
	double p[LAB_MAX_PARAMS], pull, rise;
	lab_model *m;
	char what[160], mm[32];

	memcpy(p, c->p, sizeof p);
	p[FREE_IDEAL] = ideal;
	if (ideal)
		p[FREE_TF] = 0;
	snprintf(what, sizeof what, "free %s%s", c->name, ideal ? ", ideal 1, Tf 0" : "");
	m = lab->create(p, 5);
	/* the largest pull-down the bench takes, once the drum is up to speed */
	pull = 0.06 * p[FREE_L] * 1000;
	snprintf(mm, sizeof mm, "%.6g", pull);
	if (advance_quiet(lab, m, 1000, what) || act(lab, m, "release", mm)) {
		lab->destroy(m);
		return;
	}
	rise = advance_watching(lab, m, 6000, what);
	if (rise >= 0)
		check(rise <= 1e-5,
		      "%s: no divergence over 6 s, and the energy never rises by more "
		      "than 1e-5 of the release's a tick (largest %.2g)",
		      what, rise);
	lab->destroy(m);
}

/* The ideal bar against the closed form, at every 0.1 s of a drum. */
static void free_closed_corner(const corner *c)
{
	const lab_ops *lab = &lab_free;
	double p[LAB_MAX_PARAMS], pull, th0, I, k, worst = 0;
	lab_model *m;
	lab_view v;
	char mm[32];

	memcpy(p, c->p, sizeof p);
	p[FREE_IDEAL] = 1;
	p[FREE_TF] = 0;
	m = lab->create(p, 5);
	pull = 0.06 * p[FREE_L] * 1000;
	snprintf(mm, sizeof mm, "%.6g", pull);
	act(lab, m, "release", mm);
	th0 = pull / 1000 / p[FREE_L];
	I = p[FREE_MBAR] * p[FREE_L] * p[FREE_L] / 3 + p[FREE_M] * p[FREE_B] * p[FREE_B] +
	    p[FREE_MSTYLUS] * p[FREE_L] * p[FREE_L] + p[FREE_MSPRING] * p[FREE_A] * p[FREE_A] / 3;
	k = p[FREE_K] * p[FREE_A] * p[FREE_A];
	for (long t = 100; t <= 6000; t += 100) {
		double want = 1000 * p[FREE_L] * free_closed(I, p[FREE_C], k, th0, t * LAB_DT), err;

		if (advance_quiet(lab, m, 100, c->name))
			break;
		lab->view(m, &v);
		err = fabs(v.readouts[FREE_RO_TIP] - want) / pull;
		if (err > worst)
			worst = err;
	}
	check(worst < 3e-5,
	      "free %s, ideal 1, Tf 0: the tip follows the closed form within 3e-5 "
	      "of the release over 6 s (worst %.2g)",
	      c->name, worst);
	lab->destroy(m);
}

static void test_free(void)
{
	static const char *const combos[] = {
		/* lightest and stiffest: the fastest bar */
		"K=max,mbar=min,mstylus=min,mspring=min,M=min,L=min,a=max",
		/* heaviest and softest: the slowest */
		"K=min,mbar=max,mstylus=max,mspring=max,M=max,b=max,L=max,a=min",
		/* most damped on the lightest bar: stiff (the fuzzer's case) */
		"K=max,mbar=min,mstylus=min,mspring=min,L=min,a=max,b=min,c=max,Tf=max",
		"ideal=1,a=0.05,b=0.05,L=0.3,K=20000,a=0.3,mbar=0.2,mstylus=0,mspring=0,c=100,Tf=0",
		/* least damped */
		"c=min,Tf=min",
		/* most damped, heaviest */
		"c=max,Tf=max,mbar=max,M=max", "drum=min", NULL
	};
	corner cs[64];
	size_t n = make_corners(&lab_free, combos, free_fix, cs, 64);

	for (size_t i = 0; i < n; i++) {
		free_corner(&cs[i], 0);
		free_corner(&cs[i], 1);
		free_closed_corner(&cs[i]);
	}
}

/* -------------------------------------------------------------- forced */

static void forced_fix(double *p)
{
	static const int pos[] = { FORCED_A, FORCED_DEX, FORCED_DC, FORCED_DP };

	for (size_t i = 0; i < sizeof pos / sizeof pos[0]; i++)
		if (p[pos[i]] > p[FORCED_L])
			p[pos[i]] = p[FORCED_L];
}

static void forced_corner(const corner *c, int ideal)
{
	const lab_ops *lab = &lab_forced;
	double p[LAB_MAX_PARAMS], rise;
	lab_model *m;
	char what[160];

	memcpy(p, c->p, sizeof p);
	p[FORCED_IDEAL] = ideal;
	snprintf(what, sizeof what, "forced %s%s", c->name, ideal ? ", ideal 1" : "");
	m = lab->create(p, 5);
	if (act(lab, m, "start", NULL) || advance_quiet(lab, m, 20000, what)) {
		lab->destroy(m);
		return;
	}
	act(lab, m, "stop", NULL);
	/* the real motor runs down over a few seconds and still shakes the
	 * bar; the ideal one stops at once */
	if (!ideal && advance_quiet(lab, m, 10000, what)) {
		lab->destroy(m);
		return;
	}
	rise = advance_watching(lab, m, 5000, what);
	if (rise >= 0)
		check(rise <= 1e-5,
		      "%s: runs 20 s without divergence; stopped, the bar's energy "
		      "never rises by more than 1e-5 a tick (largest %.2g)",
		      what, rise);
	lab->destroy(m);
}

/* The ideal bar's steady state: X = dp F / |k - I W^2 + i C W|, F = mue dex
 * W^2, at the pickup; the phase is atan2(C W, k - I W^2). */
static void forced_closed_corner(const corner *c)
{
	const lab_ops *lab = &lab_forced;
	double p[LAB_MAX_PARAMS], I, k, C, W, F, X, ph, zeta, settle;
	lab_model *m;
	lab_reading *r;
	strbuf out;
	char *cause = NULL;

	memcpy(p, c->p, sizeof p);
	p[FORCED_IDEAL] = 1;
	if (p[FORCED_SPEED] <= 0)
		return;
	I = p[FORCED_MBAR] * p[FORCED_L] * p[FORCED_L] / 3 +
	    p[FORCED_MEX] * p[FORCED_DEX] * p[FORCED_DEX];
	k = p[FORCED_K] * p[FORCED_A] * p[FORCED_A];
	/* air and pivot: 4.75 N s/m at the dashpot's default 0.5 m, wherever
	 * the dashpot sits (labs/forced.md, "Model"); the dashpot's own c at dc */
	C = 4.75 * 0.5 * 0.5 + p[FORCED_C] * p[FORCED_DC] * p[FORCED_DC];
	W = 2 * M_PI * p[FORCED_SPEED] / 2 / 60;
	F = p[FORCED_MUE] * p[FORCED_DEX] * W * W;
	X = 1000 * p[FORCED_DP] * F / hypot(k - I * W * W, C * W);
	ph = atan2(C * W, k - I * W * W) * 180 / M_PI;
	/* the transient dies as exp(-C t / 2I): wait for it to fall to 1e-6 */
	zeta = C / (2 * I);
	settle = zeta > 0 ? 14 / zeta : INFINITY;
	if (settle > 300)
		return; /* too lightly damped to reach a steady state in a test */
	m = lab->create(p, 5);
	act(lab, m, "strobe", "on");
	act(lab, m, "start", NULL);
	/* and the voltmeter's pointer (0.5 s lag) to settle on it */
	if (advance_quiet(lab, m, (long)((settle + 12) * LAB_TICKS_PER_S), c->name)) {
		lab->destroy(m);
		return;
	}
	r = reading_new(0, "");
	sb_init(&out);
	lab->record(m, r, &out, &cause);
	if (strcmp(reading_word(r, "meter"), "ok") != 0) {
		/* beyond the voltmeter: the pointer bent, nothing to compare */
		check(reading_field(r, "amplitude_mm") == NULL,
		      "forced %s, ideal 1: %.3g mm bends the pointer and the reading has no value",
		      c->name, X);
	} else
		check_rel(reading_get(r, "amplitude_mm", NAN), X, 2e-4,
			  "forced %s, ideal 1: steady amplitude at the pickup, mm", c->name);
	if (reading_field(r, "phase_deg"))
		check_abs(reading_get(r, "phase_deg", NAN), ph, 1e-3,
			  "forced %s, ideal 1: phase, deg", c->name);
	reading_free(r);
	sb_free(&out);
	free(cause);
	lab->destroy(m);
}

static void test_forced(void)
{
	static const char *const combos[] = {
		"K=max,mbar=min,Mex=min,L=min,a=max,dex=min,speed=max",
		"K=min,mbar=max,Mex=max,L=max,dex=max,a=min,speed=200",
		/* the fuzzer's stiff case, and the thickest damper on the
		 * lightest bar */
		"dc=0.8,c=2000,speed=300", "dc=0.8,c=1240,speed=300",
		"c=max,dc=max,L=max,mbar=min,Mex=min,dex=min,speed=max", "c=min,speed=709",
		"mue=max,speed=max,K=max", NULL
	};
	corner cs[64];
	size_t n = make_corners(&lab_forced, combos, forced_fix, cs, 64);

	for (size_t i = 0; i < n; i++) {
		forced_corner(&cs[i], 0);
		forced_corner(&cs[i], 1);
		forced_closed_corner(&cs[i]);
	}
}

/* ---------------------------------------------------------------- gear */

static void gear_fix(double *p)
{
	(void)p;
}

/* The motor alone on the variac, ideal: once settled, the wattmeter reads
 * the motor's no-load loss a0 + a1 N + a2 N^2 (labs/gear.md) at the speed the
 * tachometer shows; stopped, the shaft's energy only falls. */
static void gear_corner(const corner *c, int ideal)
{
	const lab_ops *lab = &lab_gear;
	double p[LAB_MAX_PARAMS], target, rise, tau;
	size_t vi = pindex(lab, "variac");
	lab_model *m;
	lab_view v;
	char what[160], *cause = NULL;
	long settle;

	memcpy(p, c->p, sizeof p);
	p[GEAR_IDEAL] = ideal;
	/* the bench opens with the variac at 0: unless the corner is about
	 * the variac, run the motor up to 150 V */
	target = strstr(c->name, "variac") ? p[vi] : 150;
	p[vi] = 0;
	snprintf(what, sizeof what, "gear %s%s", c->name, ideal ? ", ideal 1" : "");
	m = lab->create(p, 5);
	if (act(lab, m, "start", NULL)) {
		check(0, "%s: start refused", what);
		lab->destroy(m);
		return;
	}
	/* turn the variac up as a careful hand does: 10 V a second */
	for (double u = 0; u < target;) {
		u = fmin(target, u + 1);
		if (lab->set(m, vi, u, &cause) || advance_quiet(lab, m, 100, what)) {
			lab->destroy(m);
			free(cause);
			return;
		}
	}
	/* the shaft's time constant J Ra / kphi^2, and the pointer's 1 s */
	tau = p[GEAR_J] * p[GEAR_RA] / (p[GEAR_KPHI] * p[GEAR_KPHI]);
	settle = (long)((12 * tau + 8) * LAB_TICKS_PER_S);
	if (advance_quiet(lab, m, settle, what)) {
		lab->destroy(m);
		return;
	}
	lab->view(m, &v);
	if (ideal && target > 20 && v.readouts[GEAR_RO_SPEED] > 300) {
		double N = v.readouts[GEAR_RO_SPEED];

		check_rel(v.readouts[GEAR_RO_WATTS], md_motor_loss(N), 5e-3,
			  "%s: settled at %.0f rev/min, the wattmeter reads the motor's no-load "
			  "loss a0 + a1 N + a2 N^2",
			  what, N);
	}
	act(lab, m, "stop", NULL);
	rise = advance_watching(lab, m, 60000, what);
	if (rise >= 0)
		check(rise <= 1e-9,
		      "%s: up to %.0f V without divergence; stopped, the shaft's "
		      "energy never rises (largest rise %.2g a tick)",
		      what, target, rise);
	lab->destroy(m);
	free(cause);
}

static void test_gear(void)
{
	static const char *const combos[] = { /* the fuzzer's fast motor: a 1.25 ms time constant */
					      "J=min,Ra=min,kphi=max,variac=150",
					      /* the slowest: heavy shaft, weak motor */
					      "J=max,Ra=max,kphi=min,variac=150",
					      "J=min,Ra=max,kphi=min,variac=max",
					      "J=max,Ra=min,kphi=max,variac=max", "variac=120", NULL
	};
	corner cs[64];
	size_t n = make_corners(&lab_gear, combos, gear_fix, cs, 64);

	for (size_t i = 0; i < n; i++) {
		gear_corner(&cs[i], 0);
		gear_corner(&cs[i], 1);
	}
}

/* ------------------------------------------------------------ chopping */

/* The same bench, the same actions at the same ticks, time advanced in one
 * call or in random chunks: every readout and the energy bit for bit the
 * same. Stiff corners included, where the driver steps implicitly. */
static void chop_run(const lab_ops *lab, const double *p, const char *const *script, int chop,
		     lab_view *v, double *e)
{
	lab_model *m = lab->create(p, 9);
	char *cause = NULL;
	unsigned seed = 3;

	for (size_t k = 0; script[k]; k++) {
		char word[32], arg[32];
		long ticks;

		if (sscanf(script[k], "wait %ld", &ticks) == 1) {
			while (ticks > 0) {
				long n = chop ? 1 + (long)(rand_r(&seed) % 97) : ticks;

				if (n > ticks)
					n = ticks;
				if (lab->advance(m, n, &cause))
					break;
				ticks -= n;
			}
		} else if (sscanf(script[k], "set %31s %31s", word, arg) == 2) {
			lab->set(m, pindex(lab, word), atof(arg), &cause);
		} else if (sscanf(script[k], "%31s %31s", word, arg) == 2) {
			act(lab, m, word, arg);
		} else {
			act(lab, m, script[k], NULL);
		}
	}
	memset(v, 0, sizeof *v);
	lab->view(m, v);
	*e = lab->energy(m);
	lab->destroy(m);
	free(cause);
}

static void chop_case(const lab_ops *lab, const char *name, const char *const *sets,
		      const char *const *script)
{
	double p[LAB_MAX_PARAMS], ea, eb;
	lab_view va, vb;
	int same;

	defaults(lab, p);
	for (size_t k = 0; sets[k]; k += 2)
		p[pindex(lab, sets[k])] = atof(sets[k + 1]);
	chop_run(lab, p, script, 0, &va, &ea);
	chop_run(lab, p, script, 1, &vb, &eb);
	same = ea == eb && memcmp(va.readouts, vb.readouts, lab->nreadouts * sizeof(double)) == 0 &&
	       ea > 0;
	check(same,
	      "%s %s: readouts and energy bit for bit the same whether time moves in one "
	      "call or in random chunks (energy %.17g vs %.17g)",
	      lab->id, name, ea, eb);
}

static void test_chopping(void)
{
	static const char *const none[] = { NULL };
	static const char *const free_stiff[] = {
		"ideal", "1",       "L", "0.3",     "a", "0.3", "b",   "0.05", "K", "20000", "mbar",
		"0.2",   "mstylus", "0", "mspring", "0", "c",   "100", "Tf",   "0", NULL
	};
	static const char *const free_script[] = { "wait 700",  "release 15", "wait 3333",
						   "set M 0.5", "wait 2500",  NULL };
	static const char *const forced_stiff[] = { "ideal", "1",     "dc",  "0.8", "c",
						    "2000",  "speed", "300", NULL };
	static const char *const forced_script[] = { "start",     "wait 7000", "set speed 700",
						     "wait 5000", "stop",      "wait 3000",
						     NULL };
	static const char *const gear_fast[] = { "J", "0.01", "Ra", "0.5", "kphi", "2", NULL };
	static const char *const gear_script[] = { "start", "trim 640", "wait 12000", NULL };

	chop_case(&lab_free, "defaults", none, free_script);
	chop_case(&lab_free, "stiff corner", free_stiff, free_script);
	chop_case(&lab_forced, "defaults", none, forced_script);
	chop_case(&lab_forced, "stiff corner", forced_stiff, forced_script);
	chop_case(&lab_gear, "defaults", none, gear_script);
	chop_case(&lab_gear, "fast motor", gear_fast, gear_script);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_free();
	test_forced();
	test_gear();
	test_chopping();
	return check_done();
}
