/*
 * labs/servo_analysis.c - what the seed asks of the servo bench's readings
 * (labs/servo.md; the maths is labs/servo_fit.c):
 *
 *  - an analyser reading (one with freq_hz) is a point of a frequency
 *    response: the gain in dB and phase in degrees of gyro/tacho,
 *    tacho/pump and gyro/pump. A response is a run of analyser readings,
 *    consecutive among the analyser readings, taken with one
 *    configuration: every parameter but noise and ideal the same. A plain
 *    reading in between does not end a run; a change of configuration
 *    does. Points are sorted by frequency; a frequency read again keeps the
 *    later reading. A point with a ratio missing is left out and counted;
 *  - each phase is unwrapped along the sweep (a lag reads negative);
 *  - eq (5) is fitted to gyro/pump (the seed's G(s), by least squares on
 *    the complex response), with the rms dB of the fit;
 *  - the resonance is the peak of the cubic spline through gyro/tacho's
 *    gain: the seed's Table 1 ratio, the load against the motor, where
 *    the gear's resonance stands without the drive's pole;
 *  - with the loop closed, the margins of the loop it closes:
 *    L(jw) = (kp + ki/(jw)) x gyro/pump, kp in mrad/V and ki in
 *    mrad/(V s) (the PI acts on the gyro's volts and moves the pump angle)
 *    and gyro/pump in V per mrad, as the bench records it (labs/servo.h,
 *    the reading comment): the product has no unit. With the loop open
 *    there is no loop to have margins: null;
 *  - the design check: omega_n of the fit at least SF_DESIGN_RATIO times
 *    the loop's cut-off (the 0 dB crossing of L);
 *  - a plain reading with reversals is a row of the reversal table;
 *  - a limit cycle is looked for in a plain reading's recorder trace: the
 *    stretch at its end over which the command holds one value must cover
 *    SA_LC_CYCLES cycles of the gyro rate; the rate's peak-to-peak over the
 *    last half of the stretch must be within SA_LC_STEADY of the first
 *    half's, and half of it at least SA_LC_MIN_MRAD_S (ten times the gyro's
 *    noise). Its frequency is counted from the crossings of the mean, with
 *    a hysteresis of a quarter of the amplitude so that noise on a
 *    crossing does not count twice: a limit cycle is nearly a square-ish
 *    wave of one frequency, so crossings serve as well as an FFT and need
 *    no window.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../engine/session.h"
#include "report.h"
#include "servo.h"
#include "servo_fit.h"

#define SA_COLUMNS       78   /* the TUI's analysis pane */
#define SA_MAX_MARKS     8    /* responses on one graph: the markers there are */
#define SA_CURVE_STEPS   120  /* samples of a fitted or splined curve drawn */
#define SA_LC_CYCLES     3    /* cycles a limit cycle must show */
#define SA_LC_STEADY     0.2  /* the halves' peak-to-peak within this of each other */
#define SA_LC_MIN_MRAD_S 0.5  /* amplitude of a limit cycle: 10 x the gyro noise */
#define SA_LC_HYST       0.25 /* of the amplitude: the crossings' hysteresis */
#define SA_FAR_ZERO      20   /* the gear zero is far when Cr/cg > this x sqrt(Cr/J2) */
#define SA_FAR_POLE      10   /* omega_1 past this x the sweep's top is not in it */

/* The three ratios the analyser reads, in the order of the JSON. */
enum { SA_GT, SA_TP, SA_GP, SA_NRATIOS };
static const char *const sa_ratio_key[SA_NRATIOS] = { "gyro_tacho", "tacho_pump", "gyro_pump" };

typedef struct sa_point {
	double f;
	double db[SA_NRATIOS], deg[SA_NRATIOS];
} sa_point;

typedef struct sa_response {
	double cfg[SERVO_NPARAMS]; /* the configuration, choices as indices */
	char label[160];
	char mark;
	size_t n, skipped;
	sa_point *pt;
	int fitted; /* fit holds */
	sf_fit fit;
	char fit_why[160]; /* why not, when it does not */
	int curved;        /* gt holds (gyro/tacho's spline and polynomial) */
	sf_curves gt;
	int closed;
	sf_margins m;
} sa_response;

typedef struct sa_cycle {
	const lab_reading *r;
	char label[64];
	int found;
	const char *why; /* when not found */
	double amp, hz, ratio;
} sa_cycle;

typedef struct sa_result {
	size_t readings, plain;
	size_t nresp;
	sa_response *resp;
	size_t nrev;
	const lab_reading **rev;
	char (*rev_label)[64];
	size_t ncyc;
	sa_cycle *cyc;
} sa_result;

/* ---------------------------------------------------------- the readings */

static int sa_is_analyser(const lab_reading *r)
{
	return isfinite(reading_get(r, "freq_hz", NAN));
}

/* Parameter k of a reading, a choice read from its word; NAN when absent. */
static double sa_param(const lab_reading *r, size_t k)
{
	const lab_param *p = &servo_params[k];
	const char *w;

	if (p->kind != LAB_CHOICE)
		return reading_get(r, p->name, NAN);
	w = reading_word(r, p->name);
	for (size_t c = 0; w && p->choices[c]; c++)
		if (strcmp(w, p->choices[c]) == 0)
			return (double)c;
	return reading_get(r, p->name, NAN);
}

static int sa_same_cfg(const double *a, const double *b)
{
	for (size_t k = 0; k < SERVO_NPARAMS; k++) {
		if (k == SERVO_NOISE || k == SERVO_IDEAL)
			continue;
		if (!(a[k] == b[k] || (isnan(a[k]) && isnan(b[k]))))
			return 0;
	}
	return 1;
}

static const char *sa_choice(size_t k, double v)
{
	const lab_param *p = &servo_params[k];
	size_t nc = 0;

	while (p->choices[nc])
		nc++;
	return v >= 0 && v < (double)nc && v == floor(v) ? p->choices[(size_t)v] : "?";
}

/* "R1: normal gear, J2 2500, open loop", then every other parameter that
 * is not the bench's default (Cr, cg, backlash: not the gear's own). */
static void sa_label(sa_response *u, size_t index)
{
	const double *c = u->cfg;
	size_t len;
	int gear = isfinite(c[SERVO_GEAR]) ? (int)c[SERVO_GEAR] : -1;

	len = (size_t)snprintf(u->label, sizeof u->label, "R%zu: %s gear, J2 %g, %s loop",
			       index + 1, sa_choice(SERVO_GEAR, c[SERVO_GEAR]), c[SERVO_J2],
			       sa_choice(SERVO_LOOP, c[SERVO_LOOP]));
	for (size_t k = 0; k < SERVO_NPARAMS && len < sizeof u->label; k++) {
		double want = servo_params[k].def;

		if (k == SERVO_GEAR || k == SERVO_J2 || k == SERVO_LOOP || k == SERVO_NOISE ||
		    k == SERVO_IDEAL || !isfinite(c[k]))
			continue;
		if (gear >= 0 && gear <= 2 && k == SERVO_CR)
			want = servo_gears[gear].cr;
		if (gear >= 0 && gear <= 2 && k == SERVO_CG)
			want = servo_gears[gear].cg;
		if (gear >= 0 && gear <= 2 && k == SERVO_BACKLASH)
			want = servo_gears[gear].backlash;
		if (c[k] == want)
			continue;
		if (servo_params[k].kind == LAB_CHOICE)
			len += (size_t)snprintf(u->label + len, sizeof u->label - len, ", %s %s",
						servo_params[k].name, sa_choice(k, c[k]));
		else
			len += (size_t)snprintf(u->label + len, sizeof u->label - len, ", %s %g",
						servo_params[k].name, c[k]);
	}
}

static char sa_mark(size_t i)
{
	static const char marks[] = "o+x@%&=$";

	return i < sizeof marks - 1 ? marks[i] : '#';
}

static int sa_point_of(const lab_reading *r, sa_point *p)
{
	char key[32];

	p->f = reading_get(r, "freq_hz", NAN);
	if (!(p->f > 0))
		return -1;
	for (int k = 0; k < SA_NRATIOS; k++) {
		snprintf(key, sizeof key, "%s_db", sa_ratio_key[k]);
		p->db[k] = reading_get(r, key, NAN);
		snprintf(key, sizeof key, "%s_deg", sa_ratio_key[k]);
		p->deg[k] = reading_get(r, key, NAN);
		if (!isfinite(p->db[k]) || !isfinite(p->deg[k]))
			return -1;
	}
	return 0;
}

/* The point into its response in order of frequency, in place of one at
 * the same frequency (the later reading stands). */
static void sa_add_point(sa_response *u, const sa_point *p)
{
	size_t at = 0;

	while (at < u->n && u->pt[at].f < p->f)
		at++;
	if (at < u->n && u->pt[at].f == p->f) {
		u->pt[at] = *p;
		return;
	}
	memmove(u->pt + at + 1, u->pt + at, (u->n - at) * sizeof *p);
	u->pt[at] = *p;
	u->n++;
}

static void sa_group(const eng_session *s, sa_result *res)
{
	sa_response *u = NULL;

	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];
		double cfg[SERVO_NPARAMS];
		sa_point p;

		if (!sa_is_analyser(r))
			continue;
		for (size_t k = 0; k < SERVO_NPARAMS; k++)
			cfg[k] = sa_param(r, k);
		if (!u || !sa_same_cfg(u->cfg, cfg)) {
			res->resp = xrealloc(res->resp, (res->nresp + 1) * sizeof *res->resp);
			u = &res->resp[res->nresp];
			memset(u, 0, sizeof *u);
			memcpy(u->cfg, cfg, sizeof cfg);
			u->pt = xcalloc(s->nreadings, sizeof *u->pt);
			u->mark = sa_mark(res->nresp);
			sa_label(u, res->nresp);
			res->nresp++;
		}
		if (sa_point_of(r, &p) == 0)
			sa_add_point(u, &p);
		else
			u->skipped++;
	}
}

/* The loop's open-loop points, gyro/pump [V/mrad] times the PI [mrad/V].
 * -1: no PI. */
static int sa_loop_points(const sa_response *u, sf_point *lp)
{
	double kp = u->cfg[SERVO_KP], ki = u->cfg[SERVO_KI];

	if (!(kp > 0 || ki > 0) || !isfinite(kp) || !isfinite(ki))
		return -1;
	for (size_t i = 0; i < u->n; i++) {
		double w = 2 * M_PI * u->pt[i].f;

		/* C(jw) = kp - j ki / w: its phase in (-90, 0], so the sum stays
		 * as continuous as gyro/pump's unwrapped phase */
		lp[i].freq_hz = u->pt[i].f;
		lp[i].gain_db = u->pt[i].db[SA_GP] + 20 * log10(hypot(kp, ki / w));
		lp[i].phase_deg = u->pt[i].deg[SA_GP] + atan2(-ki / w, kp) * 180 / M_PI;
	}
	return 0;
}

static void sa_analyse(sa_response *u)
{
	sf_point *sp = xcalloc(u->n + 1, sizeof *sp);
	double *ph = xcalloc(u->n + 1, sizeof *ph);
	const char *why;

	for (int k = 0; k < SA_NRATIOS; k++) {
		for (size_t i = 0; i < u->n; i++)
			ph[i] = u->pt[i].deg[k];
		sf_unwrap(ph, u->n);
		for (size_t i = 0; i < u->n; i++)
			u->pt[i].deg[k] = ph[i];
	}
	for (size_t i = 0; i < u->n; i++)
		sp[i] = (sf_point){ u->pt[i].f, u->pt[i].db[SA_GP], u->pt[i].deg[SA_GP] };
	why = "";
	u->fitted = u->n >= SF_MIN_POINTS && sf_fit_eq5(sp, u->n, &u->fit, &why) == 0;
	if (u->n < SF_MIN_POINTS)
		snprintf(u->fit_why, sizeof u->fit_why, "it needs %d points or more",
			 SF_MIN_POINTS);
	else if (!u->fitted)
		snprintf(u->fit_why, sizeof u->fit_why, "%s", why);
	for (size_t i = 0; i < u->n; i++)
		sp[i] = (sf_point){ u->pt[i].f, u->pt[i].db[SA_GT], u->pt[i].deg[SA_GT] };
	u->curved = u->n >= 3 && sf_curves_build(sp, u->n, &u->gt, &why) == 0;
	u->closed = u->cfg[SERVO_LOOP] == SERVO_LOOP_CLOSED;
	u->m = (sf_margins){ NAN, NAN, NAN, NAN };
	if (u->closed && u->n >= 3 && sa_loop_points(u, sp) == 0 &&
	    sf_margins_of(sp, u->n, &u->m, &why) != 0)
		u->m = (sf_margins){ NAN, NAN, NAN, NAN };
	free(sp);
	free(ph);
}

static int sa_column(const lab_trace *t, const char *name)
{
	for (size_t k = 0; k < t->ncols; k++)
		if (strcmp(t->cols[k], name) == 0)
			return (int)k;
	return -1;
}

static void sa_peak_to_peak(const double *w, size_t a, size_t b, double *pp)
{
	double lo = INFINITY, hi = -INFINITY;

	for (size_t i = a; i < b; i++) {
		lo = fmin(lo, w[i]);
		hi = fmax(hi, w[i]);
	}
	*pp = hi - lo;
}

/* The limit-cycle test of the head comment on reading r's recorder. */
static void sa_limit_cycle(const lab_reading *r, sa_cycle *c)
{
	const lab_trace *t = reading_trace(r, "recorder");
	int ct, cc, cgy;
	double kgyro = reading_get(r, "kgyro", servo_params[SERVO_KGYRO].def);
	double *v, *w, *tm, cmd, mean = 0, amp, h, pp1, pp2, first = NAN, last = NAN;
	size_t n, s0, nt, mid, flips = 0;
	int state = 0;

	c->found = 0;
	c->why = "no recorder trace";
	if (!t || t->nrows < 16 || (ct = sa_column(t, "t_s")) < 0 ||
	    (cc = sa_column(t, "command")) < 0 || (cgy = sa_column(t, "gyro")) < 0 || !(kgyro > 0))
		return;
	n = t->nrows;
	v = trace_values(t);
	cmd = v[(n - 1) * t->ncols + (size_t)cc];
	for (s0 = n - 1; s0 > 0; s0--) {
		double d = v[(s0 - 1) * t->ncols + (size_t)cc];

		if (!(fabs(d - cmd) <= 1e-12 + 1e-9 * fabs(cmd)))
			break;
	}
	nt = n - s0;
	w = xcalloc(nt, sizeof *w);
	tm = xcalloc(nt, sizeof *tm);
	for (size_t i = 0; i < nt; i++) {
		tm[i] = v[(s0 + i) * t->ncols + (size_t)ct];
		w[i] = v[(s0 + i) * t->ncols + (size_t)cgy] / kgyro * 1e3;
		mean += w[i] / (double)nt;
	}
	free(v);
	c->why = "the command does not hold long enough";
	if (nt < 16)
		goto done;
	sa_peak_to_peak(w, 0, nt, &amp);
	amp /= 2;
	c->why = "no swing above the noise";
	if (!(amp >= SA_LC_MIN_MRAD_S))
		goto done;
	h = SA_LC_HYST * amp;
	for (size_t i = 0; i < nt; i++) {
		int now = w[i] - mean > h ? 1 : w[i] - mean < -h ? -1 : state;

		if (now != state && state != 0) {
			if (!flips)
				first = tm[i];
			last = tm[i];
			flips++;
		}
		state = now;
	}
	c->why = "fewer than 3 cycles while the command holds";
	if (flips < 2 * SA_LC_CYCLES + 1 || !(last > first))
		goto done;
	c->hz = (double)(flips - 1) / (2 * (last - first));
	mid = nt / 2;
	sa_peak_to_peak(w, 0, mid, &pp1);
	sa_peak_to_peak(w, mid, nt, &pp2);
	c->ratio = pp2 / pp1;
	c->amp = pp2 / 2;
	c->why = c->ratio < 1 ? "it dies away" : "it grows";
	if (fabs(pp2 - pp1) <= SA_LC_STEADY * pp1 && c->amp >= SA_LC_MIN_MRAD_S)
		c->found = 1;
done:
	free(w);
	free(tm);
}

static void sa_reading_label(const eng_session *s, size_t i, char *buf, size_t size)
{
	const char *l = s->readings[i]->label;

	if (l && *l)
		snprintf(buf, size, "%s", l);
	else
		snprintf(buf, size, "reading %zu", i + 1);
}

static void sa_plain(const eng_session *s, sa_result *res)
{
	res->rev = xcalloc(s->nreadings + 1, sizeof *res->rev);
	res->rev_label = xcalloc(s->nreadings + 1, sizeof *res->rev_label);
	res->cyc = xcalloc(s->nreadings + 1, sizeof *res->cyc);
	for (size_t i = 0; i < s->nreadings; i++) {
		const lab_reading *r = s->readings[i];

		if (sa_is_analyser(r))
			continue;
		res->plain++;
		if (reading_get(r, "reversals", 0) >= 1) {
			sa_reading_label(s, i, res->rev_label[res->nrev], sizeof *res->rev_label);
			res->rev[res->nrev++] = r;
		}
		if (reading_trace(r, "recorder")) {
			sa_cycle *c = &res->cyc[res->ncyc++];

			c->r = r;
			sa_reading_label(s, i, c->label, sizeof c->label);
			sa_limit_cycle(r, c);
		}
	}
}

static void sa_build(const eng_session *s, sa_result *res)
{
	res->readings = s->nreadings;
	sa_group(s, res);
	for (size_t i = 0; i < res->nresp; i++)
		sa_analyse(&res->resp[i]);
	sa_plain(s, res);
}

static void sa_free(sa_result *res)
{
	for (size_t i = 0; i < res->nresp; i++) {
		if (res->resp[i].curved)
			sf_curves_free(&res->resp[i].gt);
		free(res->resp[i].pt);
	}
	free(res->resp);
	free(res->rev);
	free(res->rev_label);
	free(res->cyc);
}

static size_t sa_found_cycles(const sa_result *res)
{
	size_t n = 0;

	for (size_t i = 0; i < res->ncyc; i++)
		n += (size_t)res->cyc[i].found;
	return n;
}

/* ------------------------------------------------------------------ JSON */

static void sa_json_response(json_writer *w, const sa_response *u)
{
	char key[32];

	jw_obj(w);
	jw_kstr(w, "label", u->label);
	jw_kstr(w, "gear", sa_choice(SERVO_GEAR, u->cfg[SERVO_GEAR]));
	jw_knum(w, "J2", u->cfg[SERVO_J2]);
	jw_kstr(w, "loop", sa_choice(SERVO_LOOP, u->cfg[SERVO_LOOP]));
	jw_key(w, "points");
	jw_arr(w);
	for (size_t i = 0; i < u->n; i++) {
		jw_obj(w);
		jw_knum(w, "freq_hz", u->pt[i].f);
		for (int k = 0; k < SA_NRATIOS; k++) {
			snprintf(key, sizeof key, "%s_db", sa_ratio_key[k]);
			jw_knum(w, key, u->pt[i].db[k]);
			snprintf(key, sizeof key, "%s_deg", sa_ratio_key[k]);
			jw_knum(w, key, u->pt[i].deg[k]);
		}
		jw_obj_end(w);
	}
	jw_arr_end(w);
	jw_key(w, "fit");
	jw_obj(w);
	jw_knum(w, "K", u->fitted ? u->fit.g.K : NAN);
	jw_knum(w, "omega_1", u->fitted ? u->fit.g.omega_1 : NAN);
	jw_knum(w, "zeta", u->fitted ? u->fit.g.zeta : NAN);
	jw_knum(w, "omega_n", u->fitted ? u->fit.g.omega_n : NAN);
	jw_obj_end(w);
	jw_knum(w, "fit_rms_db", u->fitted ? u->fit.rms_db : NAN);
	jw_key(w, "resonance");
	jw_obj(w);
	jw_knum(w, "freq_hz", u->curved ? u->gt.peak_hz : NAN);
	jw_knum(w, "gain_db", u->curved ? u->gt.peak_db : NAN);
	jw_obj_end(w);
	jw_knum(w, "gain_margin_db", u->m.gain_margin_db);
	jw_knum(w, "phase_margin_deg", u->m.phase_margin_deg);
	jw_obj_end(w);
}

static void sa_json(const sa_result *res, strbuf *out)
{
	json_writer w;

	jw_init(&w, out);
	jw_obj(&w);
	jw_kstr(&w, "lab", "servo");
	jw_key(&w, "responses");
	jw_arr(&w);
	for (size_t i = 0; i < res->nresp; i++)
		sa_json_response(&w, &res->resp[i]);
	jw_arr_end(&w);
	jw_key(&w, "reversals");
	jw_arr(&w);
	for (size_t i = 0; i < res->nrev; i++) {
		const lab_reading *r = res->rev[i];

		jw_obj(&w);
		jw_kstr(&w, "label", res->rev_label[i]);
		jw_knum(&w, "backlash", reading_get(r, "backlash", NAN));
		jw_knum(&w, "reversals", reading_get(r, "reversals", NAN));
		jw_knum(&w, "torque_sign_changes", reading_get(r, "torque_sign_changes", NAN));
		jw_knum(&w, "stall_s", reading_get(r, "stall_s", NAN));
		jw_knum(&w, "overshoot", reading_get(r, "overshoot", NAN));
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_key(&w, "limit_cycles");
	jw_arr(&w);
	for (size_t i = 0; i < res->ncyc; i++) {
		if (!res->cyc[i].found)
			continue;
		jw_obj(&w);
		jw_kstr(&w, "label", res->cyc[i].label);
		jw_knum(&w, "amplitude_mrad_s", res->cyc[i].amp);
		jw_knum(&w, "freq_hz", res->cyc[i].hz);
		jw_obj_end(&w);
	}
	jw_arr_end(&w);
	jw_obj_end(&w);
}

/* ------------------------------------------------------------------ text */

/* v to prec decimals, or "-" when not finite. */
static const char *sa_num(char *buf, size_t size, double v, int prec)
{
	if (isfinite(v))
		snprintf(buf, size, "%.*f", prec, v);
	else
		snprintf(buf, size, "-");
	return buf;
}

static void sa_text_table(const sa_response *u, strbuf *out)
{
	sb_add(out, "   f        gyro/tacho          tacho/pump          gyro/pump\n"
		    "   Hz       L dB     phi deg    L dB     phi deg    L dB     phi deg\n");
	for (size_t i = 0; i < u->n; i++) {
		rp_cell(out, u->pt[i].f, 8, 3);
		for (int k = 0; k < SA_NRATIOS; k++) {
			rp_cell(out, u->pt[i].db[k], 9, 2);
			rp_cell(out, u->pt[i].deg[k], 10, 1);
		}
		sb_addc(out, '\n');
	}
}

static void sa_text_response(const sa_response *u, strbuf *out)
{
	rp_wrapf(out, SA_COLUMNS, 4, "%s (%c): %zu point%s", u->label, u->mark, u->n,
		 u->n == 1 ? "" : "s");
	if (u->skipped)
		rp_wrapf(out, SA_COLUMNS, 4,
			 "  (%zu analyser reading%s with a ratio missing left out)", u->skipped,
			 u->skipped == 1 ? "" : "s");
	if (u->n)
		sa_text_table(u, out);
	if (u->fitted) {
		/* A drive with no pole in the sweep lets omega_1 run off to any
		 * size: the number is then only "far above", and is said so. */
		double top = 2 * M_PI * u->pt[u->n - 1].f;

		rp_wrapf(out, SA_COLUMNS, 4,
			 "eq (5) fitted to gyro/pump: K = %.4g V/mrad, omega_1 = %.4g rad/s%s, "
			 "zeta = %.3f, omega_n = %.4g rad/s; rms %.3f dB, %.2f deg from the "
			 "points.",
			 u->fit.g.K, u->fit.g.omega_1,
			 u->fit.g.omega_1 > SA_FAR_POLE * top
			     ? " (far above the sweep: no first-order pole within it)"
			     : "",
			 u->fit.g.zeta, u->fit.g.omega_n, u->fit.rms_db, u->fit.rms_deg);
	} else {
		rp_wrapf(out, SA_COLUMNS, 4, "eq (5) not fitted: %s.", u->fit_why);
	}
	if (u->curved && isfinite(u->gt.peak_hz))
		rp_wrapf(out, SA_COLUMNS, 4,
			 "Resonance (peak of gyro/tacho's spline): %.3f Hz (%.1f rad/s), "
			 "%+.2f dB.",
			 u->gt.peak_hz, 2 * M_PI * u->gt.peak_hz, u->gt.peak_db);
	else
		rp_wrapf(out, SA_COLUMNS, 4, "Resonance: no peak inside the points' range.");
	if (!u->closed) {
		rp_wrapf(out, SA_COLUMNS, 4, "Margins: none, the loop was open.");
		sb_addc(out, '\n');
		return;
	}
	{
		char gm[24], gf[24], pm[24], pf[24];

		rp_wrapf(out, SA_COLUMNS, 4,
			 "Margins of the closed loop, PI x gyro/pump: gain %s dB at %s Hz, "
			 "phase %s deg at the cut-off %s Hz (\"-\": no crossing in the "
			 "sweep).",
			 sa_num(gm, sizeof gm, u->m.gain_margin_db, 2),
			 sa_num(gf, sizeof gf, u->m.phase_crossover_hz, 3),
			 sa_num(pm, sizeof pm, u->m.phase_margin_deg, 1),
			 sa_num(pf, sizeof pf, u->m.gain_crossover_hz, 3));
	}
	if (u->fitted && isfinite(u->m.gain_crossover_hz))
		rp_wrapf(out, SA_COLUMNS, 4,
			 "Design check: omega_n = %.4g rad/s is %.1f x the cut-off "
			 "(%.2f rad/s): %s the seed's %d x.",
			 u->fit.g.omega_n,
			 sf_design_ratio(u->fit.g.omega_n, u->m.gain_crossover_hz),
			 2 * M_PI * u->m.gain_crossover_hz,
			 sf_design_ok(u->fit.g.omega_n, u->m.gain_crossover_hz) ? "meets" : "FAILS",
			 SF_DESIGN_RATIO);
	else
		rp_wrapf(out, SA_COLUMNS, 4,
			 "Design check: needs the fit and a cut-off in the sweep.");
	sb_addc(out, '\n');
}

/* A graph of ratio k's gain (phase 0) or phase (1) against log10 f, every
 * response's points by its mark and its curve in '.' beneath: gyro/tacho's
 * spline or polynomial, gyro/pump's eq (5) fit. */
static void sa_plot(const sa_result *res, int k, int phase, const char *title, strbuf *out)
{
	size_t nr = res->nresp < SA_MAX_MARKS ? res->nresp : SA_MAX_MARKS, ns = 0;
	rp_series sr[2 * SA_MAX_MARKS];
	double *buf[4 * SA_MAX_MARKS];
	char legend[SA_MAX_MARKS][24];
	size_t nb = 0;
	int curve = 0;
	rp_plot_spec sp = { .title = title,
			    .xlabel = "log10(f / 1 Hz): 0 is 1 Hz, 1 is 10 Hz",
			    .ylabel = phase ? "phase, deg" : "gain, dB" };

	for (size_t i = 0; i < nr; i++) {
		const sa_response *u = &res->resp[i];
		double *x = xcalloc(u->n + 1, sizeof *x), *y = xcalloc(u->n + 1, sizeof *y);
		double *cx = xcalloc(SA_CURVE_STEPS + 1, sizeof *cx);
		double *cy = xcalloc(SA_CURVE_STEPS + 1, sizeof *cy);
		size_t nc = 0;

		buf[nb++] = x;
		buf[nb++] = y;
		buf[nb++] = cx;
		buf[nb++] = cy;
		for (size_t j = 0; j < u->n; j++) {
			x[j] = log10(u->pt[j].f);
			y[j] = phase ? u->pt[j].deg[k] : u->pt[j].db[k];
		}
		snprintf(legend[i], sizeof legend[i], "= R%zu", i + 1);
		sr[ns++] = (rp_series){ x, y, u->n, u->mark, legend[i], RP_MARKS };
		if (u->n >= 2 && ((k == SA_GT && u->curved) || (k == SA_GP && u->fitted))) {
			double lo = log10(u->pt[0].f), hi = log10(u->pt[u->n - 1].f);

			for (size_t j = 0; j <= SA_CURVE_STEPS; j++) {
				double lf = lo + (hi - lo) * (double)j / SA_CURVE_STEPS;
				double f = pow(10, lf);
				sf_point q;

				/* the ends inside the spline's range, against rounding */
				f = fmin(fmax(f, u->pt[0].f), u->pt[u->n - 1].f);
				cx[nc] = lf;
				if (k == SA_GT)
					cy[nc] = phase ? sf_curves_phase_deg(&u->gt, f)
						       : sf_curves_gain_db(&u->gt, f);
				else {
					q = sf_eq5_at(&u->fit.g, f);
					cy[nc] = phase ? q.phase_deg : q.gain_db;
				}
				nc++;
			}
			curve = 1;
		}
		sr[ns++] = (rp_series){ cx, cy, nc, '.', NULL, RP_TRACE };
	}
	if (curve)
		sr[0 + 1].label =
		    k == SA_GT ? (phase ? "= 6th-order polynomial" : "= spline") : "= eq (5) fit";
	sp.series = sr;
	sp.nseries = ns;
	rp_plot(out, &sp);
	for (size_t i = 0; i < nb; i++)
		free(buf[i]);
	sb_addc(out, '\n');
}

static void sa_text_reversals(const sa_result *res, strbuf *out)
{
	if (!res->nrev)
		return;
	sb_add(out, "Reversals (plain readings with the command reversing)\n"
		    "   reading               backlash  reversals  torque sign  stall  overshoot\n"
		    "                         mrad                 changes      s\n");
	for (size_t i = 0; i < res->nrev; i++) {
		const lab_reading *r = res->rev[i];

		sb_printf(out, "   %-20.20s", res->rev_label[i]);
		rp_cell(out, reading_get(r, "backlash", NAN), 9, 2);
		rp_cell(out, reading_get(r, "reversals", NAN), 11, 0);
		rp_cell(out, reading_get(r, "torque_sign_changes", NAN), 13, 0);
		rp_cell(out, reading_get(r, "stall_s", NAN), 7, 3);
		rp_cell(out, reading_get(r, "overshoot", NAN), 11, 3);
		sb_addc(out, '\n');
	}
	sb_addc(out, '\n');
}

static void sa_text_cycles(const sa_result *res, strbuf *out)
{
	if (!res->ncyc)
		return;
	rp_wrapf(out, SA_COLUMNS, 0,
		 "Limit cycles (the gyro rate on the recorder while the command holds: "
		 "the last half's swing within %.0f %% of the first half's, at least "
		 "%.1f mrad/s, %d cycles or more)",
		 100 * SA_LC_STEADY, SA_LC_MIN_MRAD_S, SA_LC_CYCLES);
	for (size_t i = 0; i < res->ncyc; i++) {
		const sa_cycle *c = &res->cyc[i];

		if (c->found)
			rp_wrapf(out, SA_COLUMNS, 2,
				 "- %s: a limit cycle of %.2f mrad/s at %.3f Hz (swing "
				 "%.0f %% of the first half's).",
				 c->label, c->amp, c->hz, 100 * c->ratio);
		else
			rp_wrapf(out, SA_COLUMNS, 2, "- %s: none (%s).", c->label, c->why);
	}
	sb_addc(out, '\n');
}

static void sa_text_discussion(const sa_result *res, strbuf *out)
{
	const sa_response *a = res->nresp ? &res->resp[0] : NULL;

	sb_add(out, "Discussion\n");
	for (size_t i = 0; i < res->nresp; i++) {
		const sa_response *u = &res->resp[i];
		double cr = u->cfg[SERVO_CR], cg = u->cfg[SERVO_CG], j2 = u->cfg[SERVO_J2];
		double wn = sqrt(cr / j2);

		if (!u->fitted || !(wn > 0))
			continue;
		if (cg > 0 && cr / cg <= SA_FAR_ZERO * wn)
			rp_wrapf(out, SA_COLUMNS, 2,
				 "- R%zu: the gear's zero Cr/cg = %.0f rad/s is within %d x "
				 "sqrt(Cr/J2) = %.0f rad/s; eq (5) has no zero, so its omega_n "
				 "(%.0f rad/s, %+.1f %%) need not be sqrt(Cr/J2).",
				 i + 1, cr / cg, SA_FAR_ZERO, wn, u->fit.g.omega_n,
				 100 * (u->fit.g.omega_n / wn - 1));
		else
			rp_wrapf(out, SA_COLUMNS, 2,
				 "- R%zu: the gear's zero is far above the resonance, and the "
				 "fitted omega_n is %.1f %% from sqrt(Cr/J2) = %.1f rad/s.",
				 i + 1, 100 * (u->fit.g.omega_n / wn - 1), wn);
	}
	for (size_t i = 1; i < res->nresp; i++) {
		const sa_response *u = &res->resp[i];
		double want = sqrt(u->cfg[SERVO_CR] / u->cfg[SERVO_J2] /
				   (a->cfg[SERVO_CR] / a->cfg[SERVO_J2]));

		/* only where the gear or the load differs */
		if (!u->curved || !a->curved || !isfinite(u->gt.peak_hz) ||
		    !isfinite(a->gt.peak_hz) || !isfinite(want) || want == 1)
			continue;
		rp_wrapf(out, SA_COLUMNS, 2,
			 "- R%zu against R1: the resonance moves by x %.3f; a softer gear or a "
			 "heavier load brings it down, as sqrt((Cr/J2) ratio) = %.3f says, "
			 "toward the loop's pass-band.",
			 i + 1, u->gt.peak_hz / a->gt.peak_hz, want);
		if (u->closed && a->closed && isfinite(u->m.gain_margin_db) &&
		    isfinite(a->m.gain_margin_db))
			rp_wrapf(out, SA_COLUMNS, 2,
				 "- R%zu against R1: the gain margin goes from %.1f to "
				 "%.1f dB.",
				 i + 1, a->m.gain_margin_db, u->m.gain_margin_db);
	}
	if (res->nrev)
		rp_wrap(out,
			"- At each reversal the load stalls while the pump crosses its dead "
			"zone, the teeth the play and the friction breaks away, then "
			"overshoots as the loop's built-up command lets it go: with no play, "
			"no dry friction and no dead zone both vanish. Fewer torque sign "
			"changes, fewer such kicks.",
			SA_COLUMNS, 2);
	if (sa_found_cycles(res))
		rp_wrap(out,
			"- A limit cycle: the loop's gain is too high for the play, so the "
			"load bangs from flank to flank at a steady swing. Lower the gain, or "
			"take the play out (a split gear), and it settles.",
			SA_COLUMNS, 2);
}

static void sa_text(const sa_result *res, strbuf *out)
{
	sb_add(out, "SERVO DRIVE: ANALYSIS OF THE READINGS\n\n");
	if (res->nresp == 0 && res->nrev == 0 && res->ncyc == 0) {
		rp_wrap(out,
			"No usable readings yet. For the reversals: track sine 2 0.05; wait "
			"45; record. For a frequency response: track const 60; inject 1 10; "
			"inject off; wait 10; sweep 0.1 50 80 (the steady rate keeps the "
			"teeth on one flank, so the analyser reads the linear drive; the "
			"sweep records each point). For a limit cycle: no friction (set Ms "
			"0; set Mc 0), set ki 1000, then track const 2; wait 5; track off; "
			"wait 40; record. help sheet gives the whole procedure.",
			SA_COLUMNS, 0);
		return;
	}
	for (size_t i = 0; i < res->nresp; i++)
		sa_text_response(&res->resp[i], out);
	if (res->nresp) {
		if (res->nresp > SA_MAX_MARKS)
			rp_wrapf(out, SA_COLUMNS, 0, "The graphs show the first %d responses.",
				 SA_MAX_MARKS);
		sa_plot(res, SA_GT, 0, "Graph 1: gain of gyro/tacho (the seed's Fig. 7)", out);
		sa_plot(res, SA_GT, 1, "Graph 2: phase of gyro/tacho", out);
		sa_plot(res, SA_GP, 0, "Graph 3: gain of gyro/pump, with eq (5) fitted", out);
		sa_plot(res, SA_GP, 1, "Graph 4: phase of gyro/pump", out);
	}
	sa_text_reversals(res, out);
	sa_text_cycles(res, out);
	sa_text_discussion(res, out);
}

int servo_resonance(const struct eng_session *s, const double *cfg, double *wr, char **cause)
{
	static const size_t keys[] = { SERVO_GEAR, SERVO_CR, SERVO_CG, SERVO_J2, SERVO_F2 };
	sa_result res = { 0 };
	gsl_error_handler_t *old = gsl_set_error_handler_off();
	int found = 0;

	sa_build(s, &res);
	for (size_t i = 0; i < res.nresp && !found; i++) {
		const sa_response *u = &res.resp[i];
		int same = u->curved;

		for (size_t k = 0; k < sizeof keys / sizeof *keys && same; k++)
			same = u->cfg[keys[k]] == cfg[keys[k]];
		if (same) {
			*wr = 2 * M_PI * u->gt.peak_hz;
			found = 1;
		}
	}
	sa_free(&res);
	gsl_set_error_handler(old);
	if (!found)
		*cause = xasprintf("no frequency response on the %s gear (Cr %g, cg %g, J2 %g, F2 %g) "
				   "with three points or more: the sheet's sweep (track const 60; "
				   "wait 10; sweep 0.1 50 80 10) gives one",
				   sa_choice(SERVO_GEAR, cfg[SERVO_GEAR]), cfg[SERVO_CR],
				   cfg[SERVO_CG], cfg[SERVO_J2], cfg[SERVO_F2]);
	return found ? 0 : -1;
}

int servo_analyze(const struct eng_session *s, int json, strbuf *out, char **cause)
{
	sa_result res = { 0 };
	gsl_error_handler_t *old = gsl_set_error_handler_off();

	(void)cause;
	sa_build(s, &res);
	if (json)
		sa_json(&res, out);
	else
		sa_text(&res, out);
	sa_free(&res);
	gsl_set_error_handler(old);
	return 0;
}
