/*
 * labs/forklift_knock.c - the forklift bench's experiment: the knock on
 * the mast (bump), the strain gauge's record of the hidden truck
 * (labs/forklift_truck.h), and the truck's motion after it for the
 * schematic; and `truck`, the technician putting another truck on the
 * bench.
 *
 * The record is computed whole when the knock is given, and played back
 * over its 5 s of the bench's time, as a recorder takes it: the bench is
 * busy until the record is complete. The motion the schematic shows is
 * the linear truck's (the model of the hidden values, elastic on the real
 * truck's elements; with ideal 1 the student's model itself), which the
 * real truck's effects depart from by a few per cent of its stress.
 */
#include "forklift_bench.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Filled at each sample of the linear truck's motion. */
typedef struct frame_ctx {
	lab_model *m;
	const fk_truck *t;
	int elastic;
	const double *M, *K;
	double x[FORKLIFT_ART_PTS]; /* where the schematic's points lie on the mast */
	double *nodes;              /* elastic: the nodes' x, 0 .. N */
} frame_ctx;

/* The quadratic form a' X a of the n x n X. */
static double form(const double *X, const double *a, size_t n)
{
	double s = 0;

	for (size_t i = 0; i < n; i++) {
		double r = 0;

		for (size_t j = 0; j < n; j++)
			r += X[i * n + j] * a[j];
		s += a[i] * r;
	}
	return s;
}

static void on_sample(void *p, size_t k, const double *v, size_t n)
{
	frame_ctx *c = p;
	forklift_frame *f;

	if (k >= FORKLIFT_FRAMES)
		return;
	f = &c->m->frames[k];
	f->z = (float)v[0];
	f->phi = (float)v[1];
	for (int j = 0; j < FORKLIFT_ART_PTS; j++) {
		double x = c->x[j], w;

		if (!c->elastic) {
			w = x * v[2];
		} else {
			/* between the nodes either side, straight: a drawing's
			 * resolution, not the beam's */
			int i = 0;

			while (i < c->t->N - 1 && c->nodes[i + 1] < x)
				i++;
			{
				double x0 = c->nodes[i], x1 = c->nodes[i + 1];
				double w0 = i ? v[3 + 2 * (i - 1)] : 0, w1 = v[3 + 2 * i];

				w = w0 + (w1 - w0) * (x - x0) / (x1 - x0);
			}
		}
		f->w[j] = (float)w;
	}
	f->energy = 0.5 * form(c->M, v + n, n) + 0.5 * form(c->K, v, n);
	c->m->nframes = k + 1;
}

/* The elastic mesh's nodes, as labs/forklift_model.c lays them: N1 equal
 * elements below h4 and N - N1 above. */
static void node_xs(const fk_truck *t, double *x)
{
	int n1 = fk_node_h4(t);

	for (int i = 0; i <= t->N; i++)
		x[i] = i <= n1 ? t->h4 * i / n1 : t->h4 + (t->L - t->h4) * (i - n1) / (t->N - n1);
}

/* 1, 2 or 5 times a power of ten, at or below v. */
static double nice_below(double v)
{
	double d = pow(10, floor(log10(v)));

	return v >= 5 * d ? 5 * d : v >= 2 * d ? 2 * d : d;
}

/* The motion of the linear truck t after the knock, into m->frames. */
static int motion(lab_model *m, fk_truck *t, int elastic, double tip, const char **why)
{
	size_t n = fk_dof(t, elastic);
	double *M = calloc(n * n, sizeof *M), *K = calloc(n * n, sizeof *K);
	double *nodes = calloc((size_t)t->N + 1, sizeof *nodes);
	double *sigma = malloc(FORKLIFT_FRAMES * sizeof *sigma);
	frame_ctx c = { .m = m, .t = t, .elastic = elastic, .M = M, .K = K, .nodes = nodes };
	long got = -1;
	double most = 0;

	if (!M || !K || !nodes || !sigma) {
		*why = "out of memory";
		goto out;
	}
	if (fk_matrices(t, elastic, M, NULL, K, why))
		goto out;
	node_xs(t, nodes);
	for (int j = 0; j < FORKLIFT_ART_PTS; j++)
		c.x[j] = t->L * j / (FORKLIFT_ART_PTS - 1);
	if (!m->frames)
		m->frames = xcalloc(FORKLIFT_FRAMES, sizeof *m->frames);
	m->nframes = 0;
	/* stepped at the frames' own rate: the exponential is exact at any
	 * step, and a tenth of the record's steps is a tenth of the time */
	got = fk_run(t, elastic, tip, FORKLIFT_T, FORKLIFT_RATE / FORKLIFT_FRAME_EVERY, sigma, NULL,
		     FORKLIFT_FRAMES, on_sample, &c, why);
	/* Energy never grows in a damped linear truck; what the products'
	 * rounding adds at the end of a long decay is held off. */
	for (size_t k = 1; k < m->nframes; k++) {
		if (m->frames[k].energy > m->frames[k - 1].energy)
			m->frames[k].energy = m->frames[k - 1].energy;
		most = fmax(most, fabs(m->frames[k].w[FORKLIFT_ART_PTS - 1]));
	}
	m->scale = most > 0 ? nice_below(FORKLIFT_ART_SWING / most) : 0;
out:
	free(M);
	free(K);
	free(nodes);
	free(sigma);
	return got < 0 ? -1 : 0;
}

int forklift_act_bump(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	fk_truck bench, t;
	const char *why = NULL;
	double tip;
	char *end;
	long n;
	int elastic;
	unsigned long seed;

	(void)argc;
	tip = strtod(argv[0], &end);
	if (end == argv[0] || *end || !(tip > 0 && tip <= FKT_TIP_MAX)) {
		*cause = xasprintf("bump takes the knock's tip speed, above 0 and up to %g m/s, "
				   "not '%.40s'",
				   FKT_TIP_MAX, argv[0]);
		return -1;
	}
	forklift_truck_of(m, NULL, &bench);
	/* each knock draws its own noise, and a replay the same */
	seed = m->seed * 1000003UL + (unsigned long)m->bumps + 1;
	n = fkt_record(&bench, &m->hidden, forklift_elastic(m), tip, FORKLIFT_T, FORKLIFT_RATE,
		       seed, (int)m->p[FORKLIFT_IDEAL], (int)m->p[FORKLIFT_NOISE], m->rec,
		       FORKLIFT_SAMPLES, &why);
	if (n < 0) {
		*cause =
		    xasprintf("the knock was not recorded: %s", why ? why : "the truck refused");
		m->nrec = 0;
		return -1;
	}
	/* the motion the schematic shows: the truck behind the record, linear */
	t = bench;
	t.k1 = m->hidden.k1;
	t.k2 = m->hidden.k2;
	t.k3 = m->hidden.k3;
	t.c1 = m->hidden.c1;
	t.c2 = m->hidden.c2;
	t.c3 = m->hidden.c3;
	elastic = m->p[FORKLIFT_IDEAL] ? forklift_elastic(m) : 1;
	if (!m->p[FORKLIFT_IDEAL])
		t.N = FKT_N;
	if (motion(m, &t, elastic, tip, &why)) {
		/* the record stands; only the drawing has no motion */
		m->nframes = 0;
		m->scale = 0;
	}
	m->frames_elastic = elastic;
	m->nrec = (size_t)n;
	m->peak = 0;
	for (size_t k = 0; k < m->nrec; k++)
		m->peak = fmax(m->peak, fabs(m->rec[k]));
	m->bumps++;
	m->tip_speed = tip;
	m->rec_ideal = (int)m->p[FORKLIFT_IDEAL];
	m->rec_noise = (int)m->p[FORKLIFT_NOISE];
	m->bump_tick = m->tick;
	m->task = FORKLIFT_TASK_BUMP;
	m->task_next = m->tick + (long)lround(FORKLIFT_T * LAB_TICKS_PER_S);
	sb_printf(out, "knock %d: the tip at %g m/s; the gauge records %g s at %g Hz", m->bumps,
		  tip, FORKLIFT_T, FORKLIFT_RATE);
	return 0;
}

void forklift_bump_end(lab_model *m)
{
	m->task = FORKLIFT_TASK_NONE;
	forklift_tell(m, "record %d: %zu samples over %g s, peak %.2f MPa: simulate runs the model",
		      m->bumps, m->nrec, FORKLIFT_T, m->peak);
}

size_t forklift_played(const lab_model *m)
{
	size_t k;

	if (!m->nrec)
		return 0;
	if (m->task != FORKLIFT_TASK_BUMP)
		return m->nrec;
	k = (size_t)((double)(m->tick - m->bump_tick) * FORKLIFT_RATE / LAB_TICKS_PER_S) + 1;
	return k < m->nrec ? k : m->nrec;
}

const forklift_frame *forklift_frame_now(const lab_model *m)
{
	size_t k;

	if (!m->nframes)
		return NULL;
	k = (forklift_played(m) - 1) / FORKLIFT_FRAME_EVERY;
	return &m->frames[k < m->nframes ? k : m->nframes - 1];
}

int forklift_act_truck(lab_model *m, int argc, char **argv, strbuf *out, char **cause)
{
	double v[FKF_NP];

	(void)argc;
	for (int j = 0; j < FKF_NP; j++) {
		const lab_param *p = &forklift_params[FORKLIFT_K1 + j];
		char *end;

		v[j] = strtod(argv[j], &end);
		if (end == argv[j] || *end || !isfinite(v[j])) {
			*cause = xasprintf("truck takes six numbers, K1 K2 K3 C1 C2 C3: '%.40s' "
					   "is not one",
					   argv[j]);
			return -1;
		}
		if (v[j] <= 0) {
			*cause = xasprintf("truck: %s must be positive, not %s", p->name, argv[j]);
			return -1;
		}
		/* the fit searches within the bounds: a truck outside them
		 * could never be found */
		if (v[j] < p->min || v[j] > p->max) {
			*cause =
			    xasprintf("truck: %s must lie within the fit's bounds, %g to %g %s",
				      p->name, p->min, p->max, p->unit);
			return -1;
		}
	}
	m->hidden = (fkt_hidden){ v[0], v[1], v[2], v[3], v[4], v[5] };
	m->trucks++;
	sb_add(out, "another truck is on the bench, its values hidden: bump it for its record");
	return 0;
}
