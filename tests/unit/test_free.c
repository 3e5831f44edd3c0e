/*
 * tests/unit/test_free.c - the free-vibration bench through the command
 * language, against closed-form solutions:
 *
 *  - ideal 1, Tf 0, releases of at most 10 mm: omega_d, zeta and omega_n from
 *    the analysis of the recorded trace within 0.5 % of
 *    omega_n = sqrt(K a^2 / I), zeta = c / (2 sqrt(K a^2 I)),
 *    omega_d = omega_n sqrt(1 - zeta^2), over hand-picked corners and random
 *    draws across the parameter ranges;
 *  - noise on: within what a careful student gets from a paper trace;
 *  - Coulomb friction: the small-amplitude damping ratio above the large;
 *  - the spring test's least-squares K; refusals that change nothing;
 *  - a fast bar on a slow drum (87 Hz at 25 mm/s, 11 points a cycle):
 *    omega_d as the closed form gives it, and a drum too slow to read says so;
 *  - a release as the drum speeds up: the reading says where it was up to
 *    speed, as the drum's first-order lag puts it;
 *  - the bar's make-up factor: added mass counts M b^2, measured from the
 *    swing itself;
 *  - determinism and replay of a session's log.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/free.h"
#include "../../saves/session_file.h"
#include "bench_check.h"

typedef struct rig {
	double K, a, b, M, L, mbar, mstylus, mspring, c, drum;
} rig;

static double rig_inertia(const rig *r)
{
	return r->mbar * r->L * r->L / 3 + r->M * r->b * r->b + r->mstylus * r->L * r->L +
	       r->mspring * r->a * r->a / 3;
}

static char *rig_script(const rig *r, double release)
{
	/* a and b go to the pivot first so that any new L holds them */
	return xasprintf("set ideal 1; set Tf 0; set a 0.05; set b 0.05\n"
			 "set L %.10g; set a %.10g; set b %.10g\n"
			 "set K %.10g; set M %.10g; set mbar %.10g; set mstylus %.10g\n"
			 "set mspring %.10g; set c %.10g; set drum %.10g\n"
			 "release %.10g; wait %.10g; record\n",
			 r->L, r->a, r->b, r->K, r->M, r->mbar, r->mstylus, r->mspring, r->c,
			 r->drum, release, 300 / r->drum + 0.5);
}

/* Runs one rig ideal and compares the analysis with the closed form. */
static int ideal_case(const rig *r, const char *name, double tol)
{
	eng_bench *b = new_bench(&lab_free, 3);
	char *err = NULL, *script = rig_script(r, 10), *out = run_output(b, script, &err), *json;
	double I = rig_inertia(r), ka2 = r->K * r->a * r->a;
	double wn = sqrt(ka2 / I), zeta = r->c / (2 * sqrt(ka2 * I)), wd = wn * sqrt(1 - zeta * zeta);
	int ok = 1;

	if (!check(out != NULL, "%s: script runs (%s)", name, err ? err : "ok")) {
		free(err);
		free(script);
		bench_free(b);
		return 0;
	}
	json = run_output(b, "analyze --json", &err);
	ok &= check_rel(jnum(json, "omega_d", 0), wd, tol, "%s: omega_d", name);
	ok &= check_rel(jnum(json, "zeta", 0), zeta, tol, "%s: zeta (%.4f)", name, zeta);
	ok &= check_rel(jnum(json, "omega_n", 0), wn, tol, "%s: omega_n", name);
	ok &= check_rel(jnum(json, "omega_n_theory", 0), wn, 1e-9, "%s: omega_n_theory is sqrt(K a^2/I)",
			name);
	free(json);
	free(out);
	free(script);
	bench_free(b);
	return ok;
}

static void test_ideal_corners(void)
{
	static const struct {
		const char *name;
		rig r;
	} cases[] = {
		{ "defaults", { 2000, 0.5, 0.6, 0, 0.75, 1.77, 0.05, 0.15, 0.22, 50 } },
		{ "1 kg at b", { 2000, 0.5, 0.6, 1.0, 0.75, 1.77, 0.05, 0.15, 0.22, 50 } },
		{ "soft spring K=200", { 200, 0.6, 0.6, 0, 0.75, 1.77, 0.05, 0.15, 0.02, 25 } },
		{ "stiff spring K=20000, M=5", { 20000, 0.5, 0.6, 5, 0.75, 1.77, 0.05, 0.15, 2, 50 } },
		{ "long heavy bar", { 5000, 1.0, 1.4, 2, 1.5, 10, 0.1, 0.5, 1, 100 } },
		{ "short light bar", { 1000, 0.2, 0.25, 0.5, 0.3, 0.2, 0, 0, 0.005, 50 } },
		{ "zeta 0.1", { 2000, 0.5, 0.6, 0, 0.75, 1.77, 0.05, 0.15, 2.73, 100 } },
		{ "very light damping", { 2000, 0.5, 0.6, 0, 0.75, 1.77, 0.05, 0.15, 0.005, 50 } },
	};

	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++)
		ideal_case(&cases[i].r, cases[i].name, 0.005);
	{
		/* No damping at all: nothing to be relative to, so absolute. */
		eng_bench *b = new_bench(&lab_free, 3);
		char *err = NULL, *out = run_output(b, "set ideal 1; set Tf 0; set c 0; release 10; "
						      "wait 6.5; record; analyze --json", &err);

		check(out && fabs(jnum(out, "zeta", 0)) < 2e-5, "c 0: zeta %.2g is zero to 2e-5",
		      out ? jnum(out, "zeta", 0) : NAN);
		free(out);
		bench_free(b);
	}
}

static double draw(double lo, double hi, int logscale)
{
	double u = rand() / (RAND_MAX + 1.0);

	return logscale ? lo * pow(hi / lo, u) : lo + (hi - lo) * u;
}

/* Random rigs across the ranges, kept to what a drum of paper can show:
 * zeta up to 0.15 and at least 6 cycles on 300 mm of paper. */
static void test_ideal_random(void)
{
	int done = 0, tries = 0;

	srand(2026);
	while (done < 24 && tries < 10000) {
		rig r;
		double I, wn, zeta, fd;
		char name[64];

		tries++;
		r.L = draw(0.3, 1.5, 0);
		r.a = draw(0.05, r.L, 0);
		r.b = draw(0.05, r.L, 0);
		r.K = draw(200, 20000, 1);
		r.M = draw(0, 5, 0);
		r.mbar = draw(0.2, 10, 1);
		r.mstylus = draw(0, 0.5, 0);
		r.mspring = draw(0, 2, 0);
		I = rig_inertia(&r);
		wn = sqrt(r.K * r.a * r.a / I);
		r.c = draw(1e-3, 0.15, 1) * 2 * sqrt(r.K * r.a * r.a * I);
		zeta = r.c / (2 * sqrt(r.K * r.a * r.a * I));
		if (r.c > 100)
			continue;
		fd = wn * sqrt(1 - zeta * zeta) / (2 * M_PI);
		/* a drum speed that puts 6 to 60 cycles on the paper */
		r.drum = fmin(200, fmax(5, 300 * fd / draw(6, 60, 1)));
		if (300 * fd / r.drum < 6 || 300 * fd / r.drum > 400)
			continue;
		snprintf(name, sizeof name, "random rig %d (wn %.1f rad/s)", done + 1, wn);
		ideal_case(&r, name, 0.005);
		done++;
	}
	check(done == 24, "24 random rigs drawn (%d)", done);
}

/* Noise and the rig's imperfections on, friction off: what a careful
 * student reads off the paper, against the textbook formulas. */
static void test_noisy(void)
{
	for (unsigned long seed = 1; seed <= 5; seed++) {
		eng_bench *b = new_bench(&lab_free, seed);
		char *err = NULL, *out, *json;
		rig r = { 2000, 0.5, 0.6, 0.4, 0.75, 1.77, 0.05, 0.15, 0.22, 50 };
		double I = rig_inertia(&r), ka2 = r.K * r.a * r.a;
		double wn = sqrt(ka2 / I), zeta = r.c / (2 * sqrt(ka2 * I));

		out = run_output(b, "set Tf 0; set M 0.4; release 15; wait 7; record", &err);
		check(out != NULL, "noisy run (seed %lu) %s", seed, err ? err : "");
		json = run_output(b, "analyze --json", &err);
		check_rel(jnum(json, "omega_d", 0), wn * sqrt(1 - zeta * zeta), 0.015,
			  "noise on, seed %lu: omega_d within 1.5%%", seed);
		check_rel(jnum(json, "omega_n", 0), wn, 0.015, "noise on, seed %lu: omega_n within 1.5%%",
			  seed);
		check_rel(jnum(json, "zeta", 0), zeta, 0.10, "noise on, seed %lu: zeta within 10%%", seed);
		check(jnum(json, "cycles", 0) >= 20, "noise on, seed %lu: %g cycles measured", seed,
		      jnum(json, "cycles", 0));
		free(out);
		free(json);
		bench_free(b);
	}
}

/* Dry friction takes a fixed amount off each swing, so the small swings
 * decay faster: on the ideal rig, and on the real one over five seeds (the
 * release's jitter, the pen and the drum are random there). */
static void test_coulomb(void)
{
	for (int ideal = 0; ideal <= 1; ideal++) {
		for (unsigned long seed = 11; seed <= (ideal ? 11u : 15u); seed++) {
			eng_bench *b = new_bench(&lab_free, seed);
			char *err = NULL, *script = xasprintf("set ideal %d; release 15; wait 7; record",
							      ideal);
			char *out = run_output(b, script, &err), *json = run_output(b, "analyze --json", &err);
			double zl = jnum(json, "zeta_large_amplitude", 0);
			double zs = jnum(json, "zeta_small_amplitude", 0);

			check(out && zl > 0 && zs > 1.3 * zl,
			      "Tf 0.025 (ideal %d, seed %lu): nu from small swings %.4f is well above "
			      "nu from large %.4f",
			      ideal, seed, zs, zl);
			free(script);
			free(out);
			free(json);
			bench_free(b);
		}
	}
}

static void test_dead_band(void)
{
	eng_bench *b = new_bench(&lab_free, 1);
	char *err = NULL, *out = run_output(b, "set noise 0; set Tf 0.5; release 0.5; wait 1", &err);

	check(out && strstr(out, "friction holds it"), "a pull-down inside the dead band stays put");
	free(out);
	out = run_output(b, "record", &err);
	check(out && strstr(out, "tip +0.50 mm"), "and the stylus is still at +0.50 mm");
	free(out);
	bench_free(b);
}

/* The spring test's least-squares K: exact on the ideal rig. On the real
 * one each extension is read with the scale's scatter, 0.25 mm sd (the
 * +-0.5 mm of labs/free.md as two sigma), to its 0.5 mm steps: sigma_x =
 * sqrt(0.25^2 + 0.5^2 / 12) mm, and the slope of load against extension
 * over loads F_i = 0.5 i g, i = 1 ... 10, scatters by sigma_K / K =
 * K sigma_x / sqrt(sum (F_i - F_mean)^2), 2.3 % at K = 3500. Each of eight
 * seeds within 3.5 sigma, and their mean within 3.5 sigma / sqrt 8. */
static void test_spring(void)
{
	double sxx = 0, rel, sum = 0;

	for (int i = 1; i <= 10; i++)
		sxx += pow(0.5 * 9.81 * (i - 5.5), 2);
	rel = 3500 * 1e-3 * sqrt(0.25 * 0.25 + 0.5 * 0.5 / 12) / sqrt(sxx);
	for (int ideal = 0; ideal <= 1; ideal++) {
		for (unsigned long seed = 1; seed <= (ideal ? 1u : 8u); seed++) {
			eng_bench *b = new_bench(&lab_free, seed);
			strbuf s;
			char *err = NULL, *out, *json;

			sb_init(&s);
			sb_printf(&s, "set ideal %d; set K 3500\n", ideal);
			for (int i = 1; i <= 10; i++)
				sb_printf(&s, "hang %.1f; record\n", 0.5 * i);
			out = run_output(b, s.s, &err);
			json = run_output(b, "analyze --json", &err);
			check(out != NULL, "spring test script runs (seed %lu)", seed);
			check_rel(jnum(json, "K", 0), 3500, ideal ? 1e-9 : 3.5 * rel,
				  "spring test (ideal %d, seed %lu): K from the least-squares line",
				  ideal, seed);
			check(jnum(json, "points", 0) == 10, "spring test: 10 points");
			if (!ideal)
				sum += jnum(json, "K", 0);
			free(out);
			free(json);
			sb_free(&s);
			bench_free(b);
		}
	}
	check_rel(sum / 8, 3500, 3.5 * rel / sqrt(8), "spring test: K over eight seeds, on average");
}

/* Here the label says in full what refuse() checks. */
static void refuse_in_full(eng_bench *b, const char *stmt, const char *want)
{
	char *err = NULL;
	int ok = refused(b, stmt, want, &err);

	check(ok, "'%s' is refused with a message naming '%s' and nothing logged (%s)", stmt, want,
	      err ? err : "no error");
	free(err);
}

static void test_refusals(void)
{
	eng_bench *b = new_bench(&lab_free, 1);
	char *err = NULL, *out;

	refuse_in_full(b, "set K 99999", "200 to 20000");
	refuse_in_full(b, "set K nan", "number");
	refuse_in_full(b, "set K inf", "number");
	refuse_in_full(b, "set K 1e999", "number");
	refuse_in_full(b, "set K abc", "number");
	refuse_in_full(b, "set K", "usage");
	refuse_in_full(b, "set noise 2", "0 or 1");
	refuse_in_full(b, "set a 1.0", "beyond L");
	refuse_in_full(b, "set Q 3", "unknown parameter");
	refuse_in_full(b, "release 0", "release takes");
	refuse_in_full(b, "release 200", "release takes");
	refuse_in_full(b, "release x", "number");
	refuse_in_full(b, "hang 9", "0 to 5");
	refuse_in_full(b, "wait -1", "0 to");
	refuse_in_full(b, "frobnicate", "unknown command");
	refuse_in_full(b, "record \"open", "quote");
	out = run_output(b, "get K; get a", &err);
	check(out && strstr(out, "K = 2000 N/m") && strstr(out, "a = 0.5 m"),
	      "after the refusals K and a are as before");
	free(out);
	/* a script stops at its first bad line and names it */
	out = run_output(b, "set M 0.2\nset M 0.4; set M -1\nset M 0.6", &err);
	check(!out && err && strncmp(err, "test:2: ", 8) == 0, "bad line reported as SOURCE:LINE (%s)",
	      err);
	free(err);
	err = NULL;
	out = run_output(b, "get M", &err);
	check(out && strstr(out, "M = 0.4 kg"), "statements before the bad one took effect");
	free(out);
	bench_free(b);
}

static char *session_text(eng_bench *b)
{
	strbuf s;

	sb_init(&s);
	session_format(b->sess, &s);
	return sb_take(&s);
}

static const char demo[] = "hang 1; record; hang 2; record; hang 0\n"
			   "set M 0.4; release 15; wait 3; record \"first look\"\n"
			   "wait 4; record; set M 0.8; release 12; wait 7; record\n";

static void test_determinism(void)
{
	eng_bench *a = new_bench(&lab_free, 77), *b = new_bench(&lab_free, 77);
	eng_bench *c = new_bench(&lab_free, 78), *r;
	char *err = NULL, *oa = run_output(a, demo, &err), *ob = run_output(b, demo, &err);
	char *oc = run_output(c, demo, &err);
	char *ta = session_text(a), *tb = session_text(b), *tc = session_text(c), *tr;

	check(oa && ob && strcmp(oa, ob) == 0, "same script and seed: identical output");
	check(strcmp(ta, tb) == 0, "same script and seed: identical session text");
	check(strcmp(ta, tc) != 0, "another seed gives another session (noise is seeded)");
	r = bench_from_session(a->sess, &err);
	check(r != NULL, "session replays from its log (%s)", r ? "ok" : err);
	if (r) {
		tr = session_text(r);
		check(strcmp(ta, tr) == 0, "the replayed session is identical to the original");
		free(tr);
		bench_free(r);
	}
	free(oa);
	free(ob);
	free(oc);
	free(ta);
	free(tb);
	free(tc);
	bench_free(a);
	bench_free(b);
	bench_free(c);
}

/* A bar of 87 Hz: K 20000 at a = L = 0.3 m, mbar 0.2 kg and nothing else,
 * I = mbar L^2 / 3 = 0.006 kg m^2. */
static const char fast_bar[] = "set ideal 1; set Tf 0; set c 0.05; set a 0.3; set b 0.3; set L 0.3; "
			       "set mbar 0.2; set mstylus 0; set mspring 0; set K 20000\n";

static char *fast_bar_json(double drum)
{
	eng_bench *b = new_bench(&lab_free, 3);
	char *err = NULL, *script = xasprintf("%sset drum %g; release 10; wait 2; record", fast_bar,
					      drum);
	char *out = run_output(b, script, &err), *json;

	check(out != NULL, "87 Hz bar, drum %g mm/s: the script runs (%s)", drum, err ? err : "ok");
	json = run_output(b, "analyze --json", &err);
	free(out);
	free(script);
	free(err);
	bench_free(b);
	return json;
}

static void test_fast_bar(void)
{
	double ka2 = 20000 * 0.3 * 0.3, I = 0.2 * 0.3 * 0.3 / 3, zeta = 0.05 / (2 * sqrt(ka2 * I));
	double wn = sqrt(ka2 / I), wd = wn * sqrt(1 - zeta * zeta);
	char *json = fast_bar_json(25), note[160];

	/* 1000 points a second: 11.5 a cycle, under 6 a half cycle */
	check_rel(jnum(json, "omega_d", 0), wd, 1e-4,
		  "87 Hz on a 25 mm/s drum (11 points a cycle): omega_d by the closed form");
	check_rel(jnum(json, "zeta", 0), zeta, 2e-3, "and zeta");
	check(!*jstr(json, "note", 0, note, sizeof note), "and no note (%s)", note);
	free(json);
	/* 5 mm/s keeps a point every 0.025 mm: 200 a second, 2.3 a cycle */
	json = fast_bar_json(5);
	check(isnan(jnum(json, "omega_d", 0)) &&
		      strstr(jstr(json, "note", 0, note, sizeof note), "points of the trace a cycle"),
	      "87 Hz on a 5 mm/s drum (2.3 points a cycle): no omega_d, and a note says why (%s)",
	      note);
	free(json);
}

/* Released as the drum goes from 50 to 100 mm/s: v = 100 - 50 exp(-t / 0.17)
 * is within 0.5 %% of 100 from t = 0.17 ln 100, when the paper has moved
 * 100 t - 50 0.17 (1 - exp(-t / 0.17)). The 1 %% ripple moves it a little. */
static void test_drum_spin_up(void)
{
	double t = 0.17 * log(100), x = 100 * t - 50 * 0.17 * (1 - exp(-t / 0.17));
	eng_bench *b = new_bench(&lab_free, 2);
	char *err = NULL, *out, *json, remark[160];

	out = run_output(b, "set noise 0; set Tf 0; wait 1; set drum 100; release 10; wait 3.5; record",
			 &err);
	check(out != NULL, "release as the drum speeds up (%s)", err ? err : "ok");
	check_rel(reading_get(last(b), "drum_steady_mm", NAN), x, 0.02,
		  "the reading says from where on the paper the drum was up to speed");
	json = run_output(b, "analyze --json", &err);
	check(strstr(jstr(json, "remark", 0, remark, sizeof remark), "speeding up") &&
		      isfinite(jnum(json, "omega_d", 0)),
	      "the analysis reads the rest and says what it left out (%s)", remark);
	free(out);
	free(json);
	out = run_output(b, "wait 1; release 10; wait 3.5; record", &err);
	check(out && isnan(reading_get(last(b), "drum_steady_mm", NAN)),
	      "released on a steady drum, a reading has no drum_steady_mm");
	free(out);
	bench_free(b);
}

/* The natural frequency of the rig as it swings: the mean period between
 * the first and the last of the tip's upward zero crossings over `seconds`
 * (each placed by linear interpolation between ticks). */
static double swing_omega(eng_bench *b, double seconds)
{
	double prev = NAN, first = NAN, lastc = NAN;
	int n = 0;
	char *cause = NULL;

	for (long k = 0; k < lround(seconds * 1000); k++) {
		lab_view v;
		double tip;

		if (bench_advance(b, 1, &cause))
			break;
		memset(&v, 0, sizeof v);
		b->lab->view(b->model, &v);
		tip = v.readouts[FREE_RO_TIP];
		if (prev < 0 && tip >= 0) {
			double tc = 1e-3 * ((double)b->sess->tick - tip / (tip - prev));

			if (n++ == 0)
				first = tc;
			lastc = tc;
		}
		prev = tip;
	}
	free(cause);
	return n >= 2 ? 2 * M_PI * (n - 1) / (lastc - first) : NAN;
}

/* The bar is up to 1 %% off uniform, fixed by the seed; the mass clamped to
 * it is weighed and placed. So K a^2 / omega^2 grows by M b^2, exactly,
 * when M goes on - whatever the bar's own factor. No damping, a 2 mm swing:
 * the spring's geometry and the air are below 1e-5 there. */
static void test_make_up(void)
{
	for (unsigned long seed = 1; seed <= 3; seed++) {
		double ka2 = 2000 * 0.5 * 0.5, I[2];

		for (int k = 0; k < 2; k++) {
			eng_bench *b = new_bench(&lab_free, seed);
			char *err = NULL, *script = xasprintf("set noise 0; set Tf 0; set c 0; set M %d; "
							      "release 2",
							      5 * k);

			run(b, script, &err);
			I[k] = ka2 / pow(swing_omega(b, 3), 2);
			free(script);
			free(err);
			bench_free(b);
		}
		check_rel(I[1] - I[0], 5 * 0.6 * 0.6, 2e-4,
			  "seed %lu: 5 kg at 0.6 m adds M b^2 to the swinging inertia", seed);
	}
}

int main(void)
{
	gsl_set_error_handler_off();
	test_ideal_corners();
	test_ideal_random();
	test_noisy();
	test_coulomb();
	test_dead_band();
	test_spring();
	test_refusals();
	test_fast_bar();
	test_drum_spin_up();
	test_make_up();
	test_determinism();
	return check_done();
}
