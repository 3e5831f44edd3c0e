/*
 * tests/unit/test_forced_analysis.c - labs/forced_analysis.c on sessions
 * built by hand from the closed-form steady state of a rotating unbalance
 * on the default rig (labs/forced_params.c; labs/forced.md, "Model"):
 *
 *   I = mbar L^2/3 + Mex dex^2,  p = sqrt(K a^2 / I),
 *   nu = (C_air + c dc^2) / (2 I p), C_air the air and pivot's 4.75 0.5^2
 *   theta_0 = (mue dex / I) r^2 / sqrt((1 - r^2)^2 + (2 nu r)^2),  r = w/p
 *   amplitude at the pickup = dp theta_0,  phase = atan2(2 nu r, 1 - r^2)
 *
 * with w the disc's speed, half the motor's. Every expected value is worked
 * out here from those formulas, never by the analysis' own helpers.
 *
 * The readings are a careful student's: the motor from 100 to 1500 rev/min
 * in 100 rev/min steps, then closer steps across the peak (within about
 * three half-bandwidths), and the resonance hunted to the 5 rev/min the
 * speed display shows.
 */
#include <gsl/gsl_errno.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "../labs/forced.h"
#include "bench_check.h"

int forced_analyze(const struct eng_session *s, int json, strbuf *out, char **cause);

/* Only the analysis is under test: a lab table with the bench's parameters
 * and nothing else, so this does not depend on the model. */
static const lab_ops test_lab = {
	.id = "forced",
	.title = "forced vibration (analysis test)",
	.ready = 1,
	.params = forced_params,
	.nparams = FORCED_NPARAMS,
};

static double def(enum forced_param i)
{
	return forced_params[i].def;
}

static double inertia(void)
{
	double L = def(FORCED_L), dex = def(FORCED_DEX);

	return def(FORCED_MBAR) * L * L / 3 + def(FORCED_MEX) * dex * dex;
}

static double true_p(void)
{
	double a = def(FORCED_A);

	return sqrt(def(FORCED_K) * a * a / inertia());
}

/* The air and the pivot: 4.75 N s/m as if at the dashpot's 0.5 m. */
#define C_AIR (4.75 * 0.5 * 0.5)

static double true_nu(double c)
{
	double dc = def(FORCED_DC);

	return (C_AIR + c * dc * dc) / (2 * inertia() * true_p());
}

static double disc_omega(double rpm)
{
	return 2 * M_PI * (rpm / 2) / 60;
}

/* Peak displacement at the pickup, mm, and the phase lag, deg. */
static double amplitude_mm(double w, double nu)
{
	double r = w / true_p(), Z = sqrt((1 - r * r) * (1 - r * r) + (2 * nu * r) * (2 * nu * r));

	return 1000 * def(FORCED_DP) * def(FORCED_MUE) * def(FORCED_DEX) / inertia() * r * r / Z;
}

static double phase_deg(double w, double nu)
{
	double r = w / true_p();

	return 180 / M_PI * atan2(2 * nu * r, 1 - r * r);
}

typedef struct damper {
	const char *oil;
	double c;
} damper;

static const damper dampers[3] = {
	{ "none", 0 },
	{ "tellus", FORCED_DASHPOT_KAPPA * FORCED_MU_TELLUS },
	{ "vitrea", FORCED_DASHPOT_KAPPA * FORCED_MU_VITREA },
};

enum { WITH_PHASE = 1, FINE = 2 };

/* 1: readings as the bench wrote them before C_air, with the air and pivot
 * in c */
static int old_bench;

static void add_reading(eng_session *s, const damper *d, double rpm, double amp, double phase)
{
	static const enum forced_param rig[] = { FORCED_K,   FORCED_A,   FORCED_L,
						 FORCED_MBAR, FORCED_MEX, FORCED_DEX,
						 FORCED_MUE, FORCED_DC,  FORCED_DP };
	lab_reading *r = reading_new((long)s->nreadings * 10000, "");

	reading_num(r, "running", 1);
	reading_num(r, "speed_rpm", rpm);
	reading_num(r, "range_V", 10);
	reading_num(r, "gain", 1);
	reading_text(r, "mode", "disp");
	/* what a DISP meter would show: the analysis reads amplitude_mm */
	reading_num(r, "meter_V", amp * FORCED_DISP_V_PER_MM / M_SQRT2);
	reading_num(r, "amplitude_mm", amp);
	if (isfinite(phase))
		reading_num(r, "phase_deg", phase);
	reading_text(r, "oil", d->oil);
	reading_num(r, "c", d->c);
	if (!old_bench)
		reading_num(r, "C_air", C_AIR);
	for (size_t k = 0; k < sizeof rig / sizeof rig[0]; k++)
		reading_num(r, forced_params[rig[k]].name, def(rig[k]));
	session_add_reading(s, r);
}

/* The motor speeds a careful student takes for one damper, ascending. */
static size_t speeds_for(double nu, int flags, double *rpm)
{
	double peak = 2 * 60 * true_p() / (2 * M_PI) / sqrt(1 - 2 * nu * nu); /* motor rev/min */
	double hb = nu * true_p() * 60 / M_PI; /* half-bandwidth, motor rev/min */
	double step = hb < 15 ? 10 : hb < 60 ? 20 : 50;
	size_t n = 0;

	for (int k = 1; k <= 15; k++)
		rpm[n++] = 100.0 * k;
	if (flags & FINE) {
		for (double v = step * ceil((peak - 3 * hb) / step); v <= peak + 3 * hb; v += step)
			if (fmod(v, 100) != 0 && v > 100)
				rpm[n++] = v;
		rpm[n++] = 5 * round(peak / 5); /* the hunted resonance */
	}
	/* sort, and drop a hunted speed the steps already have */
	for (size_t i = 1; i < n; i++)
		for (size_t j = i; j > 0 && rpm[j] < rpm[j - 1]; j--) {
			double t = rpm[j];

			rpm[j] = rpm[j - 1];
			rpm[j - 1] = t;
		}
	for (size_t i = 1; i < n; i++)
		if (rpm[i] == rpm[i - 1]) {
			memmove(rpm + i, rpm + i + 1, (n - i - 1) * sizeof *rpm);
			n--;
			i--;
		}
	return n;
}

/* The three curves, in order; noise is the relative sd on amplitudes. */
static eng_session *build(int flags, double noise, unsigned long seed)
{
	eng_session *s = session_new(&test_lab, 1);
	gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);

	gsl_rng_set(rng, seed);
	for (int k = 0; k < 3; k++) {
		double rpm[64], nu = true_nu(dampers[k].c);
		size_t n = speeds_for(nu, flags, rpm);

		for (size_t i = 0; i < n; i++) {
			double w = disc_omega(rpm[i]), amp = amplitude_mm(w, nu);

			if (noise > 0)
				amp *= 1 + gsl_ran_gaussian(rng, noise);
			add_reading(s, &dampers[k], rpm[i], amp,
				    flags & WITH_PHASE ? phase_deg(w, nu) : NAN);
		}
	}
	gsl_rng_free(rng);
	return s;
}

static char *analyze(const eng_session *s, int json)
{
	return run_analysis(forced_analyze, "forced_analyze", s, json);
}

static void test_omega_n(int flags, const char *how)
{
	eng_session *s = build(flags, 0, 1);
	char *json = analyze(s, 1), method[16];
	const char *want = flags & WITH_PHASE ? "phase" : "fit";

	for (int k = 0; k < 3; k++) {
		check_rel(jnum(json, "omega_n", k), true_p(), 0.01, "%s, %s: omega_n",
			  dampers[k].oil, how);
		check(strcmp(jstr(json, "omega_n_method", k, method, sizeof method), want) == 0,
		      "%s, %s: omega_n by %s (got \"%s\")", dampers[k].oil, how, want, method);
	}
	free(json);
	session_free(s);
}

static void test_damping(void)
{
	eng_session *s = build(FINE, 0, 1);
	char *json = analyze(s, 1);

	for (int k = 0; k < 2; k++) {
		double nu = true_nu(dampers[k].c);

		check_rel(jnum(json, "zeta_half_power", k), nu, 0.10,
			  "%s: nu from half-power (true %.4f)", dampers[k].oil, nu);
		check_rel(jnum(json, "zeta_peak", k), nu, 0.10, "%s: nu from peak magnification",
			  dampers[k].oil);
	}
	/* Vitrea: the half-power rule reads high with heavy damping (the manual
	 * puts it at about 25 %); the peak magnification still holds. */
	check_rel(jnum(json, "zeta_peak", 2), true_nu(dampers[2].c), 0.10,
		  "vitrea: nu from peak magnification");
	check(jnum(json, "zeta_half_power", 2) > 1.1 * true_nu(dampers[2].c),
	      "vitrea: nu from half-power reads high (%.4f against %.4f), as the manual says",
	      jnum(json, "zeta_half_power", 2), true_nu(dampers[2].c));
	for (int k = 0; k < 3; k++)
		check_rel(jnum(json, "A_inf", k), amplitude_mm(1e6, 0.01), 0.01,
			  "%s: the fitted high-speed plateau A_inf", dampers[k].oil);
	free(json);
	session_free(s);
}

/* Is w one of the curve's reading speeds (k-th curve)? */
static int on_reading(double w, int k)
{
	double rpm[64];
	size_t n = speeds_for(true_nu(dampers[k].c), 0, rpm);

	for (size_t i = 0; i < n; i++)
		if (fabs(disc_omega(rpm[i]) - w) < 1e-6)
			return 1;
	return 0;
}

/* Readings 100 rev/min apart only: the disc's steps are 5.2 rad/s, wider
 * than the whole resonance with no oil. The interpolation must still place
 * wn and the half-power points between readings, not on them. */
static void test_coarse(int flags, const char *how)
{
	eng_session *s = build(flags, 0, 1);
	char *json = analyze(s, 1);
	double nearest = disc_omega(700); /* the reading nearest p: r = 0.987 */

	for (int k = 0; k < 3; k++) {
		double wn = jnum(json, "omega_n", k), w1 = jnum(json, "omega_1", k);
		double w2 = jnum(json, "omega_2", k);

		check_rel(wn, true_p(), 0.03, "%s, 100 rev/min steps, %s: omega_n", dampers[k].oil,
			  how);
		check(fabs(wn - true_p()) < fabs(nearest - true_p()),
		      "%s, %s: omega_n %.3f nearer p = %.3f than the nearest reading %.3f",
		      dampers[k].oil, how, wn, true_p(), nearest);
		check(isfinite(w1) && isfinite(w2) && w1 < w2 && !on_reading(w1, k) &&
			  !on_reading(w2, k),
		      "%s, %s: half-power points %.3f and %.3f lie between readings",
		      dampers[k].oil, how, w1, w2);
	}
	free(json);
	session_free(s);
}

static void test_noise(void)
{
	double worst = 0;
	int ok = 1;

	for (unsigned long seed = 1; seed <= 10; seed++) {
		eng_session *s = build(FINE, 0.05, seed);
		char *json = analyze(s, 1);

		for (int k = 0; k < 3; k++) {
			double e = fabs(jnum(json, "omega_n", k) - true_p()) / true_p();

			if (!(e <= 0.02)) {
				ok = 0;
				printf("  seed %lu, %s: omega_n %.4f\n", seed, dampers[k].oil,
				       jnum(json, "omega_n", k));
			}
			if (e > worst)
				worst = e;
		}
		free(json);
		session_free(s);
	}
	check(ok,
	      "5 %% noise on the amplitudes, no phase, 10 seeds: omega_n by fit within 2 %% "
	      "(worst %.2f %%)",
	      100 * worst);
}

static void test_json_contract(void)
{
	static const char *const keys[] = {
		"\"lab\":\"forced\"", "\"curves\":[", "\"oil\":", "\"c\":", "\"points\":[",
		"\"speed_rpm\":", "\"omega\":", "\"amplitude_mm\":", "\"phase_deg\":",
		"\"omega_n\":", "\"omega_1\":", "\"omega_2\":", "\"zeta_half_power\":",
		"\"zeta_peak\":", "\"omega_n_method\":",
	};
	eng_session *s = build(FINE | WITH_PHASE, 0, 1);
	char *json = analyze(s, 1), oil[16];
	double rpm[64];
	size_t n0 = speeds_for(true_nu(dampers[0].c), FINE, rpm), missing = 0;
	int sorted = 1;

	for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++)
		if (!strstr(json, keys[i])) {
			printf("  missing %s\n", keys[i]);
			missing++;
		}
	check(missing == 0, "JSON has every contract key");
	check(json[0] == '{' && json[strlen(json) - 1] == '}', "JSON is one object");
	check(count(json, "\"omega_n\":") == 3, "three curves");
	for (int k = 0; k < 3; k++)
		check(strcmp(jstr(json, "oil", k, oil, sizeof oil), dampers[k].oil) == 0 &&
			  fabs(jnum(json, "c", k) - dampers[k].c) < 1e-9,
		      "curve %d is %s, c = %.4g, in the order first recorded", k, dampers[k].oil,
		      dampers[k].c);
	check(count(json, "\"speed_rpm\":") == n0 + speeds_for(true_nu(dampers[1].c), FINE, rpm) +
						   speeds_for(true_nu(dampers[2].c), FINE, rpm),
	      "one point per reading");
	for (size_t i = 1; i < n0; i++)
		if (!(jnum(json, "omega", (int)i) > jnum(json, "omega", (int)i - 1)))
			sorted = 0;
	check(sorted, "points sorted by omega");
	check_rel(jnum(json, "omega", 0), 2 * M_PI * (100.0 / 2) / 60, 1e-9,
		  "omega is the disc's speed, half the motor's, in rad/s");
	free(json);
	session_free(s);
	/* without the strobe, phase_deg is null */
	s = build(0, 0, 1);
	json = analyze(s, 1);
	check(strstr(json, "\"phase_deg\":null") && !strstr(json, "\"phase_deg\":1"),
	      "no strobe: phase_deg is null");
	free(json);
	session_free(s);
}

static void test_text(void)
{
	eng_session *s = build(FINE | WITH_PHASE, 0, 1);
	char *text = analyze(s, 0);

	check(longest_line(text) <= 78, "text lines fit 78 columns (longest %zu)",
	      longest_line(text));
	check(strstr(text, "Graph 1") && strstr(text, "Graph 2") && strstr(text, "Graph 3"),
	      "the manual's three graphs, phase included");
	check(strstr(text, "o none  + tellus  x vitrea") != NULL, "curves told apart by o + x");
	check(strstr(text, "Summary") && count(text, "rev/min") >= 3,
	      "a table per curve and the summary");
	free(text);
	session_free(s);
	s = build(FINE, 0, 1);
	text = analyze(s, 0);
	check(strstr(text, "Graph 2") && !strstr(text, "Graph 3"),
	      "no phase readings: no phase graph");
	free(text);
	session_free(s);
}

static void test_few(void)
{
	eng_session *s = session_new(&test_lab, 1);
	char *json = analyze(s, 1), *text = analyze(s, 0);

	check(strstr(json, "\"curves\":[]") != NULL, "empty session: JSON with no curves (%s)",
	      json);
	check(strstr(text, "No readings yet") != NULL, "empty session: a sentence, not an error");
	free(json);
	free(text);
	add_reading(s, &dampers[0], 700, 1.0, NAN);
	json = analyze(s, 1);
	text = analyze(s, 0);
	check(count(json, "\"speed_rpm\":") == 1 && isnan(jnum(json, "omega_n", 0)) &&
		  strstr(json, "too few points"),
	      "one point: a curve of one point, omega_n null, with a note");
	check(strstr(text, "too few points") && !strstr(text, "Graph 1"),
	      "one point: the text says so and draws nothing");
	check(longest_line(text) <= 78, "one point: the text fits 78 columns (longest %zu)",
	      longest_line(text));
	free(json);
	free(text);
	session_free(s);
}

/* Readings that are not points, a speed recorded twice, and custom dampers. */
static void test_selection(void)
{
	eng_session *s = build(FINE | WITH_PHASE, 0, 1);
	damper custom[2] = { { "custom", 30 }, { "custom", 40 } };
	lab_reading *r;
	char *json, *text;
	size_t before;

	json = analyze(s, 1);
	before = count(json, "\"speed_rpm\":");
	free(json);
	r = reading_new(1, "stopped");
	reading_num(r, "running", 0);
	reading_num(r, "speed_rpm", 700);
	reading_num(r, "meter_V", 0.01);
	reading_num(r, "amplitude_mm", 5);
	reading_text(r, "oil", "none");
	reading_num(r, "c", dampers[0].c);
	session_add_reading(s, r);
	r = reading_new(2, "damaged");
	reading_num(r, "running", 1);
	reading_num(r, "speed_rpm", 650);
	reading_num(r, "amplitude_mm", 5);
	reading_text(r, "oil", "none");
	reading_text(r, "meter", "damaged");
	reading_num(r, "c", dampers[0].c);
	session_add_reading(s, r);
	/* off the scale: the full scale it keeps is a bound, and an old file's
	 * reading may carry an amplitude worked out from it */
	r = reading_new(3, "over");
	reading_num(r, "running", 1);
	reading_num(r, "speed_rpm", 705);
	reading_num(r, "range_V", 1);
	reading_num(r, "meter_V", 1);
	reading_num(r, "amplitude_mm", 9);
	reading_text(r, "oil", "none");
	reading_text(r, "meter", "over");
	reading_num(r, "c", dampers[0].c);
	session_add_reading(s, r);
	/* recorded again at 1500: the later reading is the settled one */
	add_reading(s, &dampers[0], 1500, 0.5, -179.5);
	for (int k = 0; k < 2; k++)
		for (int i = 1; i <= 15; i++)
			add_reading(s, &custom[k], 100.0 * i,
				    amplitude_mm(disc_omega(100.0 * i), 0.1), NAN);
	text = analyze(s, 0);
	check(longest_line(text) <= 78 && strstr(text, "Readings left out: 3 of "),
	      "left-out readings are counted in the text, which fits 78 columns (longest %zu)",
	      longest_line(text));
	check(strstr(text, "1 off the scale") != NULL, "and the one off the scale is named so");
	free(text);
	json = analyze(s, 1);
	check(count(json, "\"speed_rpm\":") == before + 30,
	      "stopped, damaged-meter, off-the-scale and repeated readings add no point (%zu, want "
	      "%zu)",
	      count(json, "\"speed_rpm\":"), before + 30);
	check(jnum(json, "over_range", 0) == 1, "skipped.over_range counts the reading off the scale");
	check(count(json, "\"omega_n\":") == 5, "two custom dampers with different c: two curves");
	{
		/* the last point of the first curve is the second 1500 reading */
		const char *p = strstr(json, "\"oil\":\"tellus\"");
		char *head = strndup(json, p ? (size_t)(p - json) : 0);
		size_t n = count(head, "\"amplitude_mm\":");

		check(n > 0 && jnum(head, "amplitude_mm", (int)n - 1) == 0.5,
		      "a speed recorded twice keeps the later reading");
		check(n > 0 && jnum(head, "phase_deg", (int)n - 1) == 180.5,
		      "a strobe phase of -179.5 deg is read as 180.5 (got %g)",
		      n > 0 ? jnum(head, "phase_deg", (int)n - 1) : NAN);
		free(head);
	}
	free(json);
	session_free(s);
}

/* nu the rig should give: the air and pivot's C_air wherever the dashpot
 * is, the dashpot's own c at dc; a file from before C_air was recorded had
 * them both in c. */
static void test_theory(void)
{
	eng_session *s = build(FINE | WITH_PHASE, 0, 1);
	char *json = analyze(s, 1);
	double I = inertia(), p = true_p();

	for (int k = 0; k < 3; k++)
		check_rel(jnum(json, "nu_theory", k), true_nu(dampers[k].c), 1e-9,
			  "%s: nu_theory = (C_air + c dc^2) / (2 I p)", dampers[k].oil);
	free(json);
	session_free(s);
	/* the dashpot moved out to 0.8 m: only its own c goes with dc^2 */
	s = session_new(&test_lab, 1);
	for (int i = 1; i <= 15; i++) {
		add_reading(s, &dampers[1], 100.0 * i, 0.1 * i, NAN);
		reading_num(s->readings[s->nreadings - 1], "dc", 0.8);
	}
	json = analyze(s, 1);
	check_rel(jnum(json, "nu_theory", 0), (C_AIR + dampers[1].c * 0.64) / (2 * I * p), 1e-9,
		  "tellus at dc = 0.8 m: nu_theory = (C_air + c 0.8^2) / (2 I p)");
	free(json);
	session_free(s);
	/* an old file: no C_air, and the empty dashpot's c was 4.75 */
	s = session_new(&test_lab, 1);
	old_bench = 1;
	for (int i = 1; i <= 15; i++) {
		damper old = { "none", 4.75 };

		add_reading(s, &old, 100.0 * i, 0.1 * i, NAN);
	}
	old_bench = 0;
	json = analyze(s, 1);
	check_rel(jnum(json, "nu_theory", 0), 4.75 * 0.25 / (2 * I * p), 1e-9,
		  "a file without C_air: nu_theory = c dc^2 / (2 I p), as its bench had it");
	free(json);
	session_free(s);
}

int main(void)
{
	gsl_set_error_handler_off();
	printf("# default rig: p = %.4f rad/s; nu = %.4f, %.4f, %.4f\n", true_p(),
	       true_nu(dampers[0].c), true_nu(dampers[1].c), true_nu(dampers[2].c));
	test_omega_n(FINE | WITH_PHASE, "with phase");
	test_omega_n(FINE, "no phase");
	test_damping();
	test_coarse(WITH_PHASE, "with phase");
	test_coarse(0, "no phase");
	test_noise();
	test_json_contract();
	test_theory();
	test_text();
	test_few();
	test_selection();
	return check_done();
}
