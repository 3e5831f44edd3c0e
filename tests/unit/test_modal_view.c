/*
 * tests/unit/test_modal_view.c - the modal bench's view (labs/modal_view.c):
 * after shake, the force readout is the shaker's force at that instant as
 * the test works it out (amp |H| sin(2 pi f t + lead), H the shaker's
 * roll-off -u^2 / (1 - u^2 + j sqrt2 u), u = f / 3 Hz, written here), with
 * ideal 1 (no roll-off) and without, at a low and a high frequency; the
 * displacement scopes' full scale 1, 2 or 5 times a power of ten at or
 * above the largest |x| the test saw over their span; the drawing's scale
 * holding every mass in its room; the driven shaker marked driving; and
 * the status line for each task: a random test's averages done of the
 * whole (SECONDS cut into 4 records, overlapping halves: 7), a burst
 * forcing then decaying, and what the last low-level test gave.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/modal_bench.h"
#include "check.h"

static lab_model *bench(int kase, int ideal)
{
	double p[MODAL_NPARAMS];
	lab_model *m;

	for (int i = 0; i < MODAL_NPARAMS; i++)
		p[i] = modal_params[i].def;
	p[MODAL_CASE] = kase;
	p[MODAL_IDEAL] = ideal;
	m = lab_modal.create(p, 7);
	check(m != NULL, "the modal bench is made (case %d, ideal %d)", kase, ideal);
	if (!m)
		exit(1);
	return m;
}

static int act(lab_model *m, const char *line)
{
	char buf[128], *argv[8], *cause = NULL;
	int argc = 0, rc;
	strbuf out;

	snprintf(buf, sizeof buf, "%s", line);
	for (char *t = strtok(buf, " "); t && argc < 8; t = strtok(NULL, " "))
		argv[argc++] = t;
	sb_init(&out);
	rc = lab_modal.act(m, (size_t)lab_action_index(&lab_modal, argv[0]), argc - 1, argv + 1,
			   &out, &cause);
	check(rc == 0, "'%s' is accepted (%s)", line, cause ? cause : "ok");
	free(cause);
	sb_free(&out);
	return rc;
}

static void advance(lab_model *m, long ticks)
{
	char *cause = NULL;

	if (lab_modal.advance(m, ticks, &cause))
		printf("FAIL: advance: %s\n", cause);
	free(cause);
}

/* The shaker's force for a drive of amp at hz, at session time t. */
static double shaker_force(double amp, double hz, double t, int ideal)
{
	double u = hz / 3.0, re = 1 - u * u, im = sqrt(2) * u;
	double gain = ideal ? 1 : u * u / sqrt(re * re + im * im);
	double lead = ideal ? 0 : M_PI - atan2(im, re);

	return amp * gain * sin(2 * M_PI * hz * t + lead);
}

static void force_readout(int kase, int ideal, int s, double hz, double amp)
{
	lab_model *m = bench(kase, ideal);
	lab_view v;
	char line[64];
	double worst = 0, x_max = 0;
	int shown = 0;

	advance(m, 123);
	snprintf(line, sizeof line, "shake %d %g %g", s, hz, amp);
	act(m, line);
	/* the view at many instants, none on a round phase */
	for (int k = 0; k < 40; k++) {
		advance(m, 97);
		memset(&v, 0, sizeof v);
		lab_modal.view(m, &v);
		/* the gauge reads the drive less each shaker's armature's push,
		 * MODAL_SHAKER_C times its mass's velocity (ideal 0) */
		for (int c = 0; c < modal_ndof(m); c++) {
			double arm = ideal ? 0 : MODAL_SHAKER_C * m->sig.v[c];
			double want = (c == s - 1 ? shaker_force(amp, hz, (double)m->sig.tick * LAB_DT,
							       ideal)
						  : 0) -
				      arm;

			if (c == s - 1)
				worst = fmax(worst, fabs(v.readouts[MODAL_RO_F1 + c] - want));
			else if (fabs(v.readouts[MODAL_RO_F1 + c] - want) > 1e-12)
				shown = 1;
		}
	}
	check(worst < 1e-9 * amp,
	      "case %d ideal %d, shake %d %g %g: F%d is the shaker's force "
	      "at each instant (worst %.2g N)",
	      kase, ideal, s, hz, amp, s, worst);
	check(!shown, "and the other gauges read only their armatures' push against the velocity");
	check(strstr(v.status, "by hand") != NULL,
	      "the status says the shaker is driven by hand: %s", v.status);
	{
		modal_art a;

		check(lab_art_get(&v, &a) == 0 && a.driven[s - 1] && a.n == modal_ndof(m),
		      "the drawing marks shaker %d driving", s);
		/* the drawing's full scale covers every mass's |x| now, 1-2-5 */
		for (int c = 0; c < a.n; c++)
			x_max = fmax(x_max, fabs(a.x[c]));
		check(a.x_fs >= x_max && a.x_fs >= 5e-5,
		      "the drawing's full scale %.3g m covers "
		      "|x| %.3g m",
		      a.x_fs, x_max);
	}
	lab_modal.destroy(m);
}

/* The displacement scopes: over their 4 s span the full scale is the
 * 1-2-5 step at or above the largest |x| (seen here tick by tick, from the
 * model's signals), so within 2.5 times it; the pen is where the newest
 * sample went, and the trace has marks. */
static void scopes(int kase)
{
	lab_model *m = bench(kase, 0);
	double hist[4000][MODAL_MAXDOF];
	lab_view v;

	act(m, "shake 2 5.6 1");
	for (int k = 0; k < 6000; k++) {
		advance(m, 1);
		for (int c = 0; c < MODAL_MAXDOF; c++)
			hist[k % 4000][c] = 1e3 * m->sig.x[c];
	}
	memset(&v, 0, sizeof v);
	lab_modal.view(m, &v);
	for (int c = 0; c < modal_ndof(m); c++) {
		const lab_scope *s = &v.scopes[MODAL_SC_X1 + c];
		double top = 0, d;
		size_t used = 0;

		for (int k = 0; k < 4000; k++)
			top = fmax(top, fabs(hist[k][c]));
		d = s->ymax / pow(10, floor(log10(s->ymax) + 1e-12));
		for (size_t b = 0; b < s->nbins; b++)
			used += s->used[b];
		check(s->ymax >= top && s->ymax <= 2.5 * top + 1e-12 && s->ymin == -s->ymax,
		      "case %d: x%d's scope is +-%g mm, the step above its %.4g mm", kase, c + 1,
		      s->ymax, top);
		check(fabs(d - 1) < 1e-9 || fabs(d - 2) < 1e-9 || fabs(d - 5) < 1e-9,
		      "a 1-2-5 full scale (%g)", s->ymax);
		check(used > s->nbins / 2 && s->head < s->nbins && strcmp(s->yunit, "mm") == 0,
		      "x%d's trace fills its span (%zu of %zu bins), the pen on it", c + 1, used,
		      s->nbins);
	}
	check(strcmp(v.scopes[MODAL_SC_FORCE].title, "F2") == 0 &&
		  v.scopes[MODAL_SC_FORCE].ymax == 1,
	      "the force scope shows the driven shaker, F2, on +-1 N (%s, %g)",
	      v.scopes[MODAL_SC_FORCE].title, v.scopes[MODAL_SC_FORCE].ymax);
	if (kase == MODAL_HARMONIC)
		check(strcmp(v.scopes[MODAL_SC_X3].title, "no mass 3") == 0 &&
			  v.scopes[MODAL_SC_X3].head == v.scopes[MODAL_SC_X3].nbins,
		      "the harmonic case's third scope says there is no mass 3, with no trace");
	lab_modal.destroy(m);
}

/* A random test of 8 s at 250 Hz: 2000 samples, records of 500 stepped by
 * 250, so segment j is done at 500 + 250 j samples. */
static void random_status(void)
{
	static const struct {
		size_t n;
		int done;
	} at[] = { { 0, 0 }, { 499, 0 }, { 500, 1 }, { 1000, 3 }, { 1999, 6 }, { 2000, 7 } };
	lab_model *m = bench(MODAL_SUPPORTED, 0);
	lab_view v;
	char want[64];

	m->task = MODAL_TASK_RANDOM;
	m->task_s = 8;
	m->task_level = 0.05;
	m->task_end = m->sig.tick + 3000;
	m->acq.on = 1;
	for (size_t k = 0; k < sizeof at / sizeof at[0]; k++) {
		m->acq.n = at[k].n;
		lab_modal.view(m, &v);
		snprintf(want, sizeof want, "average %d of 7 done", at[k].done);
		check(strstr(v.status, want) && strstr(v.status, "random test at 0.05 N rms") &&
			  v.readouts[MODAL_RO_AVG] == at[k].done,
		      "after %zu samples: '%s' (%s)", at[k].n, want, v.status);
	}
	check(fabs(v.readouts[MODAL_RO_LEFT] - 3) < 1e-12, "left reads 3 s (%g)",
	      v.readouts[MODAL_RO_LEFT]);
	m->acq.on = 0;
	m->acq.n = 0;
	m->task = MODAL_TASK_NONE;
	lab_modal.destroy(m);
}

/* A burst: forcing while the shakers push, decaying once they stop. */
static void burst_status(void)
{
	lab_model *m = bench(MODAL_SUPPORTED, 0);
	lab_view v;
	char *cause = NULL;

	act(m, "shake 1 5.6 0.5");
	m->hand_amp[0] = m->hand_hz[0] = 0; /* as a burst drives: not by hand */
	m->task = MODAL_TASK_BURST;
	m->task_mode = 1;
	m->task_end = m->sig.tick + 100000;
	/* the burst's drive on shaker 1 until its stop, 800 ticks on */
	m->burst.drive[0] = 0.5;
	m->burst.stop_tick = m->sig.tick + 800;
	advance(m, 500);
	lab_modal.view(m, &v);
	check(strstr(v.status, "burst of mode 2") && strstr(v.status, "forcing"),
	      "a burst with its shakers on is forcing: %s", v.status);
	check(modal_model_shakers_off(m->mm, &cause) == 0, "the shakers stop");
	free(cause);
	advance(m, 300);
	lab_modal.view(m, &v);
	check(strstr(v.status, "burst of mode 2") && strstr(v.status, "decaying"),
	      "then it is decaying: %s", v.status);
	m->task = MODAL_TASK_NONE;
	lab_modal.destroy(m);
}

/* Idle after a low-level test: the modes it found and the least band-mean
 * coherence, here 0.95 (output 2 over mode 2's lines 4 to 6, worked out
 * by hand: (0.9 + 0.95 + 1.0) / 3). */
static void lowlevel_status(void)
{
	lab_model *m = bench(MODAL_SUPPORTED, 0);
	lab_view v;
	frf_matrix *f = &m->found.frf;

	f->no = 3;
	f->nline = 10;
	f->nseg = 7;
	f->coh = calloc(f->nline * f->no, sizeof *f->coh);
	for (size_t k = 0; k < f->nline * f->no; k++)
		f->coh[k] = 0.99;
	f->coh[4 * 3 + 1] = 0.9;
	f->coh[5 * 3 + 1] = 0.95;
	f->coh[6 * 3 + 1] = 1.0;
	f->coh[8 * 3 + 1] = 0.1; /* outside every band: no part of it */
	m->found.valid = 1;
	m->found.n = 2;
	m->found.mode[0].k0 = 1, m->found.mode[0].k1 = 2;
	m->found.mode[1].k0 = 4, m->found.mode[1].k1 = 6;
	m->last = MODAL_LAST_LOWLEVEL;
	lab_modal.view(m, &v);
	check(strstr(v.status, "found 2 modes, least coherence 0.950") != NULL,
	      "idle, the status says what the low-level test gave: %s", v.status);
	check(fabs(v.readouts[MODAL_RO_COH] - 0.95) < 1e-12 && v.readouts[MODAL_RO_AVG] == 7,
	      "coherence reads 0.95 (%g), averages 7 (%g)", v.readouts[MODAL_RO_COH],
	      v.readouts[MODAL_RO_AVG]);
	lab_modal.destroy(m);
}

int main(void)
{
	force_readout(MODAL_SUPPORTED, 0, 2, 5.6, 1);
	force_readout(MODAL_SUPPORTED, 1, 2, 5.6, 1);
	force_readout(MODAL_GROUNDED, 0, 3, 1.5, 100);
	force_readout(MODAL_HARMONIC, 0, 1, 60, 0.01);
	force_readout(MODAL_FREEFREE, 1, 1, 0.5, 20);
	scopes(MODAL_SUPPORTED);
	scopes(MODAL_HARMONIC);
	random_status();
	burst_status();
	lowlevel_status();
	return check_done();
}
