/*
 * tests/unit/test_gear.c - the gear-train bench through the command
 * language: the whole procedure as a script, trim reaching every target,
 * the ideal rig's wattmeter against labs/gear.md's losses, the real rig's
 * circulating power, and the refusals a technician would give.
 */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../../labs/gear.h"
#include "../../saves/session_file.h"
#include "bench_check.h"
#include "gear_losses.h"

/* The manual's procedure: motor alone at 800 ... 1800, then each mass. */
static char *procedure(const char *head, const char *settle)
{
	strbuf s;

	sb_init(&s);
	sb_printf(&s, "%s\nstart\n", head);
	for (int n = 800; n <= 1800; n += 100)
		sb_printf(&s, "trim %d; %s record\n", n, settle);
	for (int kg = 1; kg <= 4; kg++) {
		sb_printf(&s, "stop; set variac 0; wait 25\n%s; lock %d; start\n",
			  kg == 1 ? "couple" : "unlock", kg);
		for (int n = 800; n <= 1800; n += 100)
			sb_printf(&s, "trim %d; %s record\n", n, settle);
	}
	return sb_take(&s);
}

static double target_of(size_t i)
{
	return 800 + 100 * (double)(i % 11);
}

static void test_procedure(unsigned long seed)
{
	eng_bench *b = new_bench(&lab_gear, seed);
	char *err = NULL, *script = procedure("# defaults", "");
	double worst = 0, ratio_min = 1e9;
	int rc = run(b, script, &err);

	check(rc == 0, "seed %lu: the whole procedure runs as a script (%s)", seed, err ? err : "ok");
	check(b->sess->nreadings == 55, "seed %lu: 55 readings (11 speeds, motor alone and 4 torques)",
	      seed);
	for (size_t i = 0; i < b->sess->nreadings; i++) {
		const lab_reading *r = b->sess->readings[i];
		double N = reading_get(r, "speed_rpm", NAN), W = reading_get(r, "watts", NAN);
		double P = reading_get(r, "torque", 0) * N * 2 * M_PI / 60;

		worst = fmax(worst, fabs(N - target_of(i)));
		if (reading_get(r, "mass", 0) == 4)
			ratio_min = fmin(ratio_min, P / W);
	}
	check(worst <= 5, "seed %lu: trim puts the tachometer within 5 rev/min of every target "
			  "(worst %.0f)",
	      seed, worst);
	check(ratio_min > 5, "seed %lu: with 4 kg the loop carries over 5 times what the wattmeter "
			     "reads (at least %.1f times)",
	      seed, ratio_min);
	free(script);
	free(err);
	bench_free(b);
}

/* With ideal 1 the wattmeter reads L_M alone and L_M + L_g loaded, once
 * its pointer (1 s) has settled on the trimmed speed: labs/gear.md's losses with
 * their numbers written out (tests/gear_losses.h), the oil at mu_ref, the
 * torque m g l_r of the mass on the 0.5 m rod at 0 deg. */
static void test_ideal_losses(void)
{
	eng_bench *b = new_bench(&lab_gear, 1);
	char *err = NULL, *script = procedure("set ideal 1", "wait 6;");
	double worst_m = 0, worst_g = 0, W1[11];

	run(b, script, &err);
	for (size_t i = 0; i < b->sess->nreadings && i < 55; i++) {
		const lab_reading *r = b->sess->readings[i];
		double N = reading_get(r, "speed_rpm", NAN), W = reading_get(r, "watts", NAN);
		double T = md_torque(reading_get(r, "mass", NAN), 0.5, 0);

		if (i < 11) {
			W1[i] = W;
			worst_m = fmax(worst_m, fabs(W / md_motor_loss(N) - 1));
		} else {
			worst_g = fmax(worst_g, fabs((W - W1[i % 11]) / md_gear_loss(N, T, 45) - 1));
		}
	}
	check(b->sess->nreadings == 55, "ideal: 55 readings");
	check(worst_m < 0.005, "ideal: motor alone, the wattmeter reads 25 + 0.03 N + 1.5e-5 N^2 W "
			       "within 0.5%% (worst %.3f%%)",
	      100 * worst_m);
	check(worst_g < 0.005, "ideal: W2 - W1 is labs/gear.md's churning and mesh loss within 0.5%% "
			       "(worst %.3f%%)",
	      100 * worst_g);
	free(script);
	bench_free(b);
}

static void test_refusals(void)
{
	eng_bench *b = new_bench(&lab_gear, 1);
	char *err = NULL;

	says(b, "uncouple", "already open");
	says(b, "stop", "already stopped");
	says(b, "unlock", "no torque");
	says(b, "replace", "fuse is good");
	refuse(b, "lock 5", "1, 2, 3 and 4 kg");
	refuse(b, "lock 2.5", "1, 2, 3 and 4 kg");
	refuse(b, "lock 2 45", "0 to 30 degrees");
	refuse(b, "set variac 300", "0 to 250");
	refuse(b, "trim 800", "start the motor");
	refuse(b, "trim 5000", "200 to 2200");
	run(b, "set variac 100", &err);
	refuse(b, "start", "interlock");
	run(b, "set variac 0; start; trim 1000", &err);
	refuse(b, "couple", "stop the motor");
	refuse(b, "lock 1", "stop the motor");
	run(b, "stop", &err);
	refuse(b, "couple", "wait for the shaft to stop");
	run(b, "wait 30; couple; lock 3 5", &err);
	refuse(b, "lock 2", "unlock first");
	check(b->params[GEAR_VARIAC] > 50, "trim left the variac where it ended (%.0f V)",
	      b->params[GEAR_VARIAC]);
	bench_free(b);
	/* a variac slammed up on a running motor blows the fuse */
	b = new_bench(&lab_gear, 1);
	run(b, "start; trim 800; set variac 250; wait 2; record", &err);
	check(reading_get(b->sess->readings[0], "running", 1) == 0,
	      "slamming the variac to 250 V blows the 3 A fuse");
	refuse(b, "start", "fuse");
	run(b, "replace; set variac 0; start; trim 800; record", &err);
	check(fabs(reading_get(b->sess->readings[1], "speed_rpm", 0) - 800) <= 5,
	      "after replace the rig runs again");
	bench_free(b);
}

/* Half an hour's running warms the oil and thins it: the churning loss
 * falls by more than the pointer's jitter and the mains' wander, on each of
 * four seeds. */
static void test_warm_up(void)
{
	for (unsigned long seed = 4; seed <= 7; seed++) {
		eng_bench *b = new_bench(&lab_gear, seed);
		char *err = NULL;
		double w_cold, w_warm;

		run(b, "couple; lock 2; start; trim 1200; wait 3; record; wait 1800; trim 1200; wait 3; "
		       "record",
		    &err);
		w_cold = reading_get(b->sess->readings[0], "watts", NAN);
		w_warm = reading_get(b->sess->readings[1], "watts", NAN);
		check(reading_get(b->sess->readings[1], "oil_C", 0) > 35,
		      "seed %lu: half an hour's running warms the oil (%.1f degC)", seed,
		      reading_get(b->sess->readings[1], "oil_C", 0));
		check(w_warm < w_cold - 5, "seed %lu: and the churning loss falls: %.0f W cold, %.0f W warm",
		      seed, w_cold, w_warm);
		free(err);
		bench_free(b);
	}
}

static void test_replay(void)
{
	eng_bench *a = new_bench(&lab_gear, 8), *r;
	char *err = NULL, *script = procedure("# replay", "");
	strbuf ta, tr;

	run(a, script, &err);
	r = bench_from_session(a->sess, &err);
	sb_init(&ta);
	sb_init(&tr);
	session_format(a->sess, &ta);
	if (r)
		session_format(r->sess, &tr);
	check(r && strcmp(ta.s, tr.s) == 0, "the session replays from its log, trims and all");
	sb_free(&ta);
	sb_free(&tr);
	free(script);
	bench_free(a);
	bench_free(r);
}

int main(void)
{
	gsl_set_error_handler_off();
	test_procedure(1);
	test_procedure(2);
	test_procedure(3);
	test_ideal_losses();
	test_refusals();
	test_warm_up();
	test_replay();
	return check_done();
}
