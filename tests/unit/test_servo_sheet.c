/*
 * tests/unit/test_servo_sheet.c - the servo bench's lab sheet works as
 * written: every command of its procedure (the lines "  > " between
 * PROCEDURE and ANALYSIS, as tests/cli/sheets.sh takes them) is taken by
 * the command language, and the analysis of the session they leave shows
 * what the sheet says it will: the reversal rows, a limit cycle, four
 * responses, the split gear's resonance near a fifth of the normal one's
 * and its gain margin smaller, the heavier load's resonance down by
 * sqrt(1.5), and the normal gear's fitted omega_n away from sqrt(Cr/J2).
 *
 * The bench is not ready (`benchtop run servo` refuses it), so the test
 * drives a copy of its table marked ready, as test_servo.c does.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/servo.h"
#include "bench_check.h"

static lab_ops ready_servo;

/* The k-th number after "key": in json (NAN for null or none). */
static double json_nth(const char *json, const char *key, int k)
{
	char pat[64];
	const char *p = json;
	char *end;
	double v;

	snprintf(pat, sizeof pat, "\"%s\":", key);
	for (int i = 0; i <= k; i++) {
		p = strstr(p, pat);
		if (!p)
			return NAN;
		p += strlen(pat);
	}
	v = strtod(p, &end);
	return end == p ? NAN : v;
}

static int count_of(const char *s, const char *what)
{
	int n = 0;

	for (const char *p = s; (p = strstr(p, what)); p += strlen(what))
		n++;
	return n;
}

/* The n-th number after "what" in the text analysis (NAN if none). */
static double text_nth(const char *text, const char *what, int n)
{
	const char *p = text;

	for (int i = 0; i <= n; i++) {
		p = strstr(p, what);
		if (!p)
			return NAN;
		p += strlen(what);
	}
	return strtod(p, NULL);
}

/* What the sheet says of the session its procedure leaves, from the
 * analysis's JSON and text, against the reference's closed forms: the
 * resonance ratios of the two-mass gear (sqrt(Cr/J2): Cr 25 times softer, J2
 * 1.5 times heavier), the gear's zero near the resonance (Cr/cg = 409 rad/s
 * against 144), the loop's cut-off kgyro Kq ki (the drive a rate source of
 * Kq = 2 mrad/s per mrad of pump angle, the PI's integral dominant), the
 * reversal stall with play, friction and dead zone, and the limit cycle
 * with play only. */
static void check_json(const char *json, const char *text)
{
	double wn = sqrt(5.2e7 / 2500), res[4], fit_wn, gm[4];
	double st[3], ov[3], cutoff = 2 * M_PI * text_nth(text, "at the cut-off ", 0);
	const char *lc, *d;
	char verdict[4][8] = { "", "", "", "" };

	for (int k = 0; k < 3; k++) {
		st[k] = json_nth(json, "stall_s", k);
		ov[k] = json_nth(json, "overshoot", k);
	}
	check(count_of(json, "\"fit\":") == 4 && count_of(json, "\"stall_s\":") == 3 &&
		  count_of(json, "\"amplitude_mrad_s\":") == 1,
	      "four responses, three reversal rows, one limit cycle (the one with play)");
	check(st[0] > 0.5 && st[2] < 0.02 && ov[0] > 5 * ov[2],
	      "steps 1 and 3: the stall (%.3f s against %.3f) and the overshoot (%.3f against "
	      "%.3f mrad/s) go with the play, the friction and the dead zone",
	      st[0], st[2], ov[0], ov[2]);
	check(st[1] > 0.5 && ov[0] > 5 * ov[1],
	      "step 2: with the dead zone alone the load still stands (%.3f s) but does not "
	      "overshoot (%.3f mrad/s)",
	      st[1], ov[1]);
	lc = strstr(json, "\"limit_cycles\":");
	check(lc && json_nth(lc, "amplitude_mrad_s", 0) > 0.5 && json_nth(lc, "freq_hz", 0) > 0,
	      "step 4: the limit cycle swings %.2f mrad/s at %.2f Hz",
	      lc ? json_nth(lc, "amplitude_mrad_s", 0) : NAN,
	      lc ? json_nth(lc, "freq_hz", 0) : NAN);
	for (int k = 0; k < 4; k++) {
		const char *p = json;

		for (int i = 0; i <= k && p; i++)
			if ((p = strstr(p, "\"resonance\":{\"freq_hz\":")))
				p += strlen("\"resonance\":{\"freq_hz\":");
		res[k] = p ? strtod(p, NULL) * 2 * M_PI : NAN;
		gm[k] = json_nth(json, "gain_margin_db", k);
	}
	check(fabs(res[0] / wn - 1) < 0.05,
	      "normal gear: the resonance %.1f rad/s is near sqrt(Cr/J2) = %.1f", res[0], wn);
	check(fabs(res[1] / res[0] - 0.2) < 0.02,
	      "split gear: the resonance falls to about a fifth (%.3f)", res[1] / res[0]);
	check(res[2] > res[0], "hardened gear: the resonance rises (%.1f rad/s)", res[2]);
	check(fabs(res[0] / res[3] / sqrt(1.5) - 1) < 0.02,
	      "J2 x 1.5: the resonance falls by sqrt(1.5) within 2 %% (%.4f against %.4f)",
	      res[0] / res[3], sqrt(1.5));
	fit_wn = json_nth(json, "omega_n", 0);
	check(fabs(fit_wn / wn - 1) > 0.02 && 5.2e7 / 1.27e5 < 20 * wn,
	      "normal gear: with the zero at Cr/cg = %.0f rad/s near, the fitted omega_n %.1f "
	      "rad/s is away from %.1f, as the sheet says",
	      5.2e7 / 1.27e5, fit_wn, wn);
	check(fabs(cutoff / (9 * 2e-3 * 556) - 1) < 0.05,
	      "normal gear: the loop cuts off at %.2f rad/s, kgyro Kq ki = %.2f", cutoff,
	      9 * 2e-3 * 556);
	check(isfinite(gm[0]) && gm[0] > 10 && isfinite(gm[2]) && gm[2] > 10,
	      "normal and hardened gears: a comfortable gain margin (%.1f, %.1f dB)", gm[0], gm[2]);
	check(!(gm[1] >= gm[0] - 6),
	      "split gear: the gain margin is smaller, %.1f dB against %.1f (null: gone)", gm[1],
	      gm[0]);
	d = text;
	for (int k = 0; k < 4 && d; k++)
		if ((d = strstr(d, "Design check: omega_n = "))) {
			d = strchr(d, ':');
			d = d ? strchr(d + 1, ':') : NULL;
			if (d)
				sscanf(d + 1, "%7s", verdict[k]);
		}
	check(strcmp(verdict[0], "meets") == 0 && strcmp(verdict[1], "FAILS") == 0 &&
		  strcmp(verdict[2], "meets") == 0 && strcmp(verdict[3], "meets") == 0,
	      "design check: normal %s, split %s, hardened %s, J2 x 1.5 %s (the split gear's "
	      "resonance in the pass band fails it)",
	      verdict[0], verdict[1], verdict[2], verdict[3]);
}

int main(void)
{
	const char *proc, *end, *line;
	eng_bench *b;
	int ncmds = 0, taken = 0;
	char *cause = NULL;
	strbuf json, text;

	ready_servo = lab_servo;
	ready_servo.ready = 1;
	check(lab_servo.sheet == servo_sheet, "the bench's sheet is servo_sheet");
	proc = strstr(servo_sheet, "\nPROCEDURE\n");
	end = strstr(servo_sheet, "\nANALYSIS");
	check(proc && end && proc < end && strstr(servo_sheet, "\nOBJECTIVE\n") &&
		  strstr(servo_sheet, "\nTHE APPARATUS\n") && strstr(end, "DISCUSSION"),
	      "the sheet has OBJECTIVE, THE APPARATUS, PROCEDURE, ANALYSIS, DISCUSSION");
	check(strstr(servo_sheet, "Lines marked > in the procedure are what you type") != NULL,
	      "the sheet's head says how its commands are marked");
	if (!proc || !end)
		return check_done();

	b = new_bench(&ready_servo, 7);
	for (line = proc; line && line < end; line = strchr(line, '\n')) {
		char cmd[300], *err = NULL;
		const char *eol;
		size_t n;

		line++;
		if (strncmp(line, "  > ", 4) != 0)
			continue;
		eol = strchr(line, '\n');
		n = (size_t)(eol - line - 4);
		if (n >= sizeof cmd - 1)
			n = sizeof cmd - 2;
		memcpy(cmd, line + 4, n);
		cmd[n] = '\n';
		cmd[n + 1] = '\0';
		ncmds++;
		if (run(b, cmd, &err) == 0)
			taken++;
		else
			printf("# refused: %s#   %s\n", cmd, err ? err : "");
		free(err);
	}
	check(ncmds >= 10 && taken == ncmds, "every command of the procedure is taken (%d of %d)",
	      taken, ncmds);

	sb_init(&json);
	sb_init(&text);
	check(servo_analyze(b->sess, 1, &json, &cause) == 0 &&
		  servo_analyze(b->sess, 0, &text, &cause) == 0,
	      "the session the sheet leaves is analysed (%s)", cause ? cause : "ok");
	free(cause);
	check_json(json.s, text.s);
	if (getenv("SERVO_SHEET_SHOW"))
		printf("%s\n", text.s);
	sb_free(&json);
	sb_free(&text);
	bench_free(b);
	return check_done();
}
