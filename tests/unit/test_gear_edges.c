/*
 * tests/unit/test_gear_edges.c - the gear bench at the edges of its model:
 *
 *  - run-down: with the motor off only the losses brake the shaft, so it
 *    stops at t = J int_0^w0 dw / T(w), T(w) = (L_M(N) - R_a I0^2 (+ L_g)) / w
 *    at working speeds and, below 400 rev/min, the Coulomb torque it has
 *    there (labs/gear.c: brush, bearing and tooth friction are a torque,
 *    not a power); worked out here by Simpson's rule. And it stays stopped;
 *  - run-up: `start; trim 800` on corners of J, R_a and k_phi never blows
 *    the 3 A fuse, and ends with the speed held or a reason;
 *  - trim with a heavy shaft converges without winding the variac up, and
 *    a reading taken the moment trim returns is the one taken 10 s later;
 *  - the end of a trim is announced.
 *
 * The rig's losses are labs/gear.md's, written out in tests/gear_losses.h;
 * I0 is the no-load current of V_a I0 = L_M, V_a = k_phi w + R_a I0, solved here.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/gear.h"
#include "bench_check.h"
#include "gear_losses.h"

#define RPM (60 / (2 * M_PI))
#define W_COULOMB (400 / RPM)

typedef struct rig {
	double J, Ra, kphi, torque; /* torque locked in, N m (0: C1 open) */
	double oil;                 /* degC */
} rig;

/* The loss torque of labs/gear.md's losses at speed w >= W_COULOMB, N m. */
static double loss_torque_at(const rig *r, double w)
{
	double N = w * RPM, L = md_motor_loss(N);
	double k = r->kphi, R = r->Ra, I0 = (-k * w + sqrt(k * k * w * w + 4 * R * L)) / (2 * R);
	double loss = L - R * I0 * I0;

	if (r->torque > 0)
		loss += md_gear_loss(N, r->torque, r->oil);
	return loss / w;
}

/* Run-down time from w0 to rest: the Coulomb part in closed form, the rest
 * by Simpson's rule on 2000 intervals. */
static double run_down_time(const rig *r, double w0)
{
	double t = r->J * fmin(w0, W_COULOMB) / loss_torque_at(r, W_COULOMB), s = 0;
	int n = 2000;

	if (w0 <= W_COULOMB)
		return t;
	for (int i = 0; i <= n; i++) {
		double w = W_COULOMB + (w0 - W_COULOMB) * i / n;

		s += (i == 0 || i == n ? 1 : i % 2 ? 4 : 2) / loss_torque_at(r, w);
	}
	return t + r->J * s * (w0 - W_COULOMB) / (3.0 * n);
}

/* What the schematic is drawn from: the true speed, the shaft's angle. */
static gear_art art_of(const eng_bench *b)
{
	lab_view v;
	gear_art a;

	memset(&v, 0, sizeof v);
	b->lab->view(b->model, &v);
	lab_art_get(&v, &a);
	return a;
}

static char *rig_script(const rig *r, int ideal, const char *then)
{
	return xasprintf("set noise 0; set ideal %d; set J %g; set Ra %g; set kphi %g; %s%s%s", ideal,
			 r->J, r->Ra, r->kphi,
			 r->torque > 0 ? "couple; lock " : "",
			 r->torque > 0 ? (r->torque > 15 ? "4; " : "2; ") : "", then);
}

/* Stop a shaft turning at about 800 rev/min and watch it in 10 ms steps. */
static void check_run_down(const char *name, rig r, int ideal)
{
	eng_bench *b = new_bench(&lab_gear, 1);
	char *err = NULL, *script = rig_script(&r, ideal, "start; trim 800; stop");
	double w0, t_want, t = 0, angle;
	gear_art v;
	int moving_after = 0;

	check(run(b, script, &err) == 0, "%s: trim 800, then stop (%s)", name, err ? err : "ok");
	v = art_of(b);
	w0 = v.rpm / RPM;
	if (r.torque > 0)
		r.torque = v.torque;
	r.oil = v.oil;
	t_want = run_down_time(&r, w0);
	while (art_of(b).rpm != 0 && t < 10 * t_want) {
		bench_advance(b, 10, &err);
		t += 0.01;
	}
	check(fabs(t - t_want) <= 0.005 * t_want + 0.02,
	      "%s: from %.0f rev/min the shaft comes to rest in %.2f s; J int dw / T(w) gives %.2f s",
	      name, w0 * RPM, t, t_want);
	angle = art_of(b).angle;
	for (int i = 0; i < 100; i++) {
		bench_advance(b, 100, &err);
		v = art_of(b);
		/* the angle to its rounding: it is a thousand radians by now */
		moving_after |= v.rpm != 0 || fabs(v.angle - angle) > 1e-9;
	}
	check(!moving_after, "%s: and stays at rest, not turning back (10 s more)", name);
	free(script);
	free(err);
	bench_free(b);
}

static void test_run_down(void)
{
	check_run_down("motor alone", (rig){ 0.05, 4, 0.95, 0, 20 }, 0);
	check_run_down("motor alone, J 0.5", (rig){ 0.5, 4, 0.95, 0, 20 }, 0);
	check_run_down("loop closed, 2 kg, ideal", (rig){ 0.05, 4, 0.95, 9.81, 45 }, 1);
}

/* The corners of J, Ra and kphi; the last is the default rig. */
static const rig corners[] = {
	{ 0.01, 0.5, 0.5, 0, 20 }, { 0.01, 0.5, 2, 0, 20 }, { 0.01, 20, 0.5, 0, 20 },
	{ 0.01, 20, 2, 0, 20 },    { 1, 0.5, 0.5, 0, 20 },  { 1, 0.5, 2, 0, 20 },
	{ 1, 20, 0.5, 0, 20 },     { 1, 20, 2, 0, 20 },     { 0.71, 4, 0.95, 0, 20 },
	{ 0.05, 4, 0.95, 0, 20 },
};

/* `start; trim 800` as the procedure does it: the fuse never blows, and
 * the trim says how it ended. With a 4 kg loop on the weakest motor the
 * rig cannot run at 800 under the fuse: the trim says so. */
static void test_run_up(void)
{
	for (size_t i = 0; i < sizeof corners / sizeof corners[0]; i++) {
		const rig *r = &corners[i];

		for (int loaded = 0; loaded <= 1; loaded++) {
			eng_bench *b = new_bench(&lab_gear, 1);
			rig rr = *r;
			char *err = NULL, *script, *out;

			rr.torque = loaded ? 19.62 : 0;
			script = rig_script(&rr, 0, "start; trim 800; record");
			out = run_output(b, script, &err);
			check(out && last(b) && reading_get(last(b), "running", 0) == 1 &&
				      art_of(b).fuse == 0,
			      "J %g, Ra %g, kphi %g%s: the run-up keeps the fuse", r->J, r->Ra, r->kphi,
			      loaded ? ", 4 kg" : "");
			check(out && (strstr(out, "trim: 800 rev/min held") || strstr(out, "trim gave up")),
			      "  and trim ends %s",
			      out && strstr(out, "held") ? "holding 800" : "giving a reason");
			free(out);
			free(script);
			free(err);
			bench_free(b);
		}
	}
}

/* Held, a reading at once and one 10 s later agree within the meters'
 * resolution: the tachometer's 1 rev/min and the wattmeter's 1 W. On a
 * virtual clock, with noise off and the oil not warming (C1 open, or the
 * ideal rig's oil at 45 degC). Every corner, J 0.01, Ra 0.5, kphi 2 too,
 * whose 1.25 ms time constant the error-controlled driver steps under. */
static void test_settled(void)
{
	for (size_t i = 0; i < sizeof corners / sizeof corners[0]; i++) {
		const rig *r = &corners[i];

		for (int loaded = 0; loaded <= 1; loaded++) {
			eng_bench *b;
			rig rr = *r;
			char *err = NULL, *script, *out;
			const lab_reading *a, *z;

			if (loaded && r->kphi == 0.5)
				continue; /* 4 kg on the weakest motor: it cannot run (above) */
			b = new_bench(&lab_gear, 1);
			rr.torque = loaded ? 19.62 : 0;
			script = rig_script(&rr, loaded, "start; trim 800; record; wait 10; record");
			out = run_output(b, script, &err);
			a = b->sess->nreadings >= 2 ? b->sess->readings[0] : NULL;
			z = last(b);
			check(out && strstr(out, "trim: 800 rev/min held") && a &&
				      fabs(reading_get(a, "speed_rpm", NAN) - 800) <= 2 &&
				      fabs(reading_get(a, "speed_rpm", NAN) -
					   reading_get(z, "speed_rpm", NAN)) <= 1 &&
				      fabs(reading_get(a, "watts", NAN) - reading_get(z, "watts", NAN)) <= 1,
			      "J %g, Ra %g, kphi %g%s: held at %g rev/min %g W, 10 s later %g rev/min %g W",
			      r->J, r->Ra, r->kphi, loaded ? ", 4 kg (ideal)" : "",
			      a ? reading_get(a, "speed_rpm", NAN) : NAN,
			      a ? reading_get(a, "watts", NAN) : NAN, reading_get(z, "speed_rpm", NAN),
			      reading_get(z, "watts", NAN));
			free(out);
			free(script);
			free(err);
			bench_free(b);
		}
	}
}

/* J 0.71: the hand used to wind the variac up while the heavy shaft
 * lagged, and overshoot. Watched every 0.1 s of the trim. */
static void test_heavy_shaft(void)
{
	eng_bench *b = new_bench(&lab_gear, 1);
	char *err = NULL;
	double top_rpm = 0, top_v = 0, t = 0;

	run(b, "set J 0.71; start", &err);
	b->clock = BENCH_REALTIME; /* trim returns at once; time is ours */
	run(b, "trim 800", &err);
	while (b->lab->busy(b->model) && t < 600) {
		gear_art v;

		bench_advance(b, 100, &err);
		t += 0.1;
		v = art_of(b);
		top_rpm = fmax(top_rpm, v.rpm);
		top_v = fmax(top_v, v.variac);
	}
	check(!b->lab->busy(b->model) && art_of(b).fuse == 0 &&
		      fabs(art_of(b).rpm - 807) < 10,
	      "J 0.71: trim 800 ends in %.0f s with the fuse whole at %.0f rev/min", t,
	      art_of(b).rpm);
	check(top_rpm < 800 * 1.02, "the speed never overshoots 800 by 2 %% (at most %.0f rev/min)",
	      top_rpm);
	check(top_v < 1.1 * art_of(b).variac,
	      "the variac never winds up past 110 %% of where it ends (at most %.1f V, ends %.1f V)",
	      top_v, art_of(b).variac);
	free(err);
	bench_free(b);
}

/* How a trim ended is said when it ends: the front ends print it. */
static void test_announced(void)
{
	eng_bench *b = new_bench(&lab_gear, 1);
	char *err = NULL, *out = run_output(b, "start; trim 800", &err);

	check(out && strstr(out, "trim: 800 rev/min held (variac "),
	      "a trim that holds its speed says so: 'trim: 800 rev/min held (variac ...)'");
	free(out);
	out = run_output(b, "set kphi 2; trim 1800", &err);
	check(out && strstr(out, "trim gave up: at the variac's 250 V"),
	      "one that cannot reach the speed says why");
	free(out);
	bench_free(b);
	b = new_bench(&lab_gear, 1);
	out = run_output(b, "start; trim 800; set variac 250; wait 2", &err);
	check(out && strstr(out, "the armature fuse has blown"), "and the fuse, when it blows");
	free(out);
	free(err);
	bench_free(b);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_run_down();
	test_run_up();
	test_settled();
	test_heavy_shaft();
	test_announced();
	return check_done();
}
