/*
 * tests/gear_losses.h - the gear rig's losses as labs/gear.md ("Model" and
 * "Defaults") gives them, written out here with their numbers,
 * for the tests to check the bench against. They deliberately do not use
 * labs/gear.h's GEAR_A0 ... GEAR_MESH or gear_motor_loss() and
 * gear_loss_model(): a test that took the coefficients from the code under
 * test would follow a wrong coefficient there and still pass.
 *
 *   L_M(N)       = 25 + 0.03 N + 1.5e-5 N^2                      W
 *   L_g(N, T, t) = (5 + 0.02 N) sqrt(mu/mu_ref) + 2 (1 - eta_mesh) T w
 *   1 - eta_mesh = 0.015 (N / 1000)^-0.2,   w = 2 pi N / 60
 *   sqrt(mu/mu_ref) = exp(-0.028 (t - 45) / 2), mu_ref at 45 degC
 *
 * labs/gear.md's own figures follow from these: L_M is 59 W at 800 rev/min and
 * 128 W at 1800; with 1 kg on the 0.5 m rod at 800 rev/min, P_O = 411 W and
 * L_g = 34 W.
 */
#ifndef TEST_GEAR_LOSSES_H
#define TEST_GEAR_LOSSES_H

#include <math.h>

/* Not every test uses every helper. */
#pragma GCC diagnostic ignored "-Wunused-function"

/* The motor's loss, W, at N rev/min: its no-load wattmeter reading W1. */
static double md_motor_loss(double N)
{
	return 25 + 0.03 * N + 1.5e-5 * N * N;
}

/* The gears' loss, W, at N rev/min with T N m locked in and the oil at
 * temp degC: churning, and two meshes on the circulating power. */
static double md_gear_loss(double N, double T, double temp)
{
	double w = 2 * M_PI * N / 60, mesh = 0.015 * pow(N / 1000, -0.2);

	return (5 + 0.02 * N) * exp(-0.028 * (temp - 45) / 2) + 2 * mesh * T * w;
}

/* The torque a mass locks in, N m: m g l_r cos(theta), g = 9.81 m/s^2. */
static double md_torque(double kg, double arm, double deg)
{
	return kg * 9.81 * arm * cos(deg * M_PI / 180);
}

#endif
