/*
 * tests/unit/test_free_analysis.c - the free bench's analysis on sessions
 * written here, not by the model: traces computed from the closed form of a
 * damped swing, so that what the analysis reads off the paper can be held
 * against the numbers that drew it.
 *
 *  - a trace written while the drum was still speeding up (x not
 *    proportional to time over its first part): omega_d and zeta as drawn;
 *  - a trace of one column (a hand-edited file): a note, no read past it;
 *  - 20,000 readings: every release is one case, the last reading of it.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../engine/session.h"
#include "../../labs/free.h"
#include "bench_check.h"

/* The rig every reading here claims: the defaults, ideal and quiet. */
static lab_reading *rig_reading(long tick, const char *label, double drum)
{
	lab_reading *r = reading_new(tick, label);

	for (size_t k = 0; k < FREE_NPARAMS; k++)
		reading_num(r, free_params[k].name, free_params[k].def);
	/* the last of a field's values is the one that counts: set them again */
	reading_num(r, "drum", drum);
	reading_num(r, "noise", 0);
	reading_num(r, "ideal", 1);
	return r;
}

/* y = A exp(-zeta wn t) cos(wd t) on paper x(t) = v t - dv tau (1 - exp(-t / tau)):
 * a drum that was at v - dv at the release and closes on v with time
 * constant tau. One point a millisecond for the seconds given. */
static lab_trace *swing(double A, double wn, double zeta, double v, double dv, double tau,
			double seconds)
{
	lab_trace *t = trace_new("paper", 2, (const char *const[]){ "x_mm", "y_mm" });
	double wd = wn * sqrt(1 - zeta * zeta);

	for (long k = 0; k <= lround(seconds * 1000); k++) {
		double s = 1e-3 * (double)k, row[2];

		row[0] = v * s - (tau > 0 ? dv * tau * (1 - exp(-s / tau)) : 0);
		row[1] = A * exp(-zeta * wn * s) * cos(wd * s);
		trace_push(t, row);
	}
	return t;
}

static void test_spin_up(void)
{
	const double wn = 36.6, zeta = 0.01, v = 100, dv = 50, tau = 0.17;
	/* the drum is within 0.5 % of its speed from dv exp(-t / tau) = 0.005 v */
	const double t_steady = tau * log(dv / (0.005 * v));
	const double x_steady = v * t_steady - dv * tau * (1 - exp(-t_steady / tau));
	eng_session *s = session_new(&lab_free, 1);
	lab_reading *r = rig_reading(3000, "spin-up", v);
	char *json, *text, note[160];

	reading_num(r, "release_t", 0);
	reading_num(r, "drum_steady_mm", x_steady);
	reading_add_trace(r, swing(7.5, wn, zeta, v, dv, tau, 3));
	session_add_reading(s, r);
	json = run_analysis(lab_free.analyze, "free_analyze", s, 1);
	check_rel(jnum(json, "omega_d", 0), wn * sqrt(1 - zeta * zeta), 2e-4,
		  "released as the drum sped up from 50 to 100 mm/s: omega_d as drawn");
	check_rel(jnum(json, "zeta", 0), zeta, 2e-3, "and zeta as drawn");
	check(strstr(jstr(json, "remark", 0, note, sizeof note), "speeding up") != NULL,
	      "the case says the first %.0f mm were written as the drum sped up (%s)", x_steady,
	      note);
	free(json);
	text = run_analysis(lab_free.analyze, "free_analyze", s, 0);
	check(strstr(text, "still speeding up") != NULL, "the text report says so too");
	free(text);
	session_free(s);
}

/* A trace of 256 rows of one column: its storage ends exactly at the last
 * row, so reading a second column runs off it (AddressSanitizer sees it). */
static void test_one_column(void)
{
	eng_session *s = session_new(&lab_free, 1);
	lab_reading *r = rig_reading(1000, "one column", 50);
	lab_trace *t = trace_new("paper", 1, (const char *const[]){ "x_mm" });
	char *json, note[160];

	for (int k = 0; k < 256; k++) {
		double x = 0.05 * k;

		trace_push(t, &x);
	}
	reading_num(r, "release_t", 0);
	reading_add_trace(r, t);
	session_add_reading(s, r);
	json = run_analysis(lab_free.analyze, "free_analyze", s, 1);
	check(strstr(jstr(json, "note", 0, note, sizeof note), "one column") != NULL,
	      "a paper trace of one column is a case that says why it cannot be read (%s)", note);
	check(isnan(jnum(json, "omega_d", 0)), "and gives no omega_d");
	free(json);
	session_free(s);
}

static void add_spring(eng_session *s, long tick)
{
	lab_reading *r = rig_reading(tick, "hang", 50);

	reading_num(r, "load_kg", 1);
	reading_num(r, "ext_mm", 5);
	session_add_reading(s, r);
}

static void add_trace(eng_session *s, long tick, int release, int rep)
{
	char label[32];
	lab_reading *r;

	snprintf(label, sizeof label, "r%d.%d", release, rep);
	r = rig_reading(tick, label, 50);
	reading_num(r, "release_t", release);
	reading_add_trace(r, swing(5, 36.6, 0.01, 50, 0, 0, 0.004));
	session_add_reading(s, r);
}

/* 20,000 readings: 7140 releases recorded twice (the second reading is the
 * case), spring-test readings between, and every fifth release recorded a
 * third time after the next release's readings, as a hand-edited file may
 * have it. */
static void test_many_readings(void)
{
	enum { RELEASES = 7140 };
	eng_session *s = session_new(&lab_free, 1);
	unsigned char *seen = xcalloc(RELEASES, 1);
	char *json, label[32];
	size_t cases = 0, wrong = 0, springs = 0;
	long tick = 0;

	for (int k = 0; k < RELEASES; k++) {
		add_trace(s, ++tick, k, 0);
		add_trace(s, ++tick, k, 1);
		if (k % 5 == 1) {
			add_trace(s, ++tick, k - 1, 2);
		} else if (k % 5 != 0) {
			add_spring(s, ++tick);
			springs++;
		}
	}
	while (s->nreadings < 20000) {
		add_spring(s, ++tick);
		springs++;
	}
	check(s->nreadings == 20000, "the session holds 20000 readings (%zu)", s->nreadings);
	json = run_analysis(lab_free.analyze, "free_analyze", s, 1);
	for (const char *p = json; (p = strstr(p, "\"label\":")) != NULL; p++) {
		int k = -1, rep = -1;

		jstr(p, "label", 0, label, sizeof label);
		if (sscanf(label, "r%d.%d", &k, &rep) != 2 || k < 0 || k >= RELEASES || seen[k] ||
		    rep != (k % 5 == 0 ? 2 : 1))
			wrong++;
		else
			seen[k] = 1;
		cases++;
	}
	check(cases == RELEASES, "one case per release: %zu of %d", cases, RELEASES);
	check(wrong == 0, "each case is its release's last reading (%zu are not)", wrong);
	check(jnum(json, "points", 0) == (double)springs, "and the spring test has its %zu points (%g)",
	      springs, jnum(json, "points", 0));
	free(seen);
	free(json);
	session_free(s);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_spin_up();
	test_one_column();
	test_many_readings();
	return check_done();
}
