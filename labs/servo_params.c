/*
 * labs/servo_params.c - the servo bench's parameters and their defaults:
 * the one table to edit for a different drive.
 *
 * A 2500 kg m^2 gun tube driven through a 300:1 gear by a 0.01 kg m^2
 * hydraulic motor; the normal gear's Cr and cg put the load's resonance at
 * 144 rad/s with a damping ratio of 0.176; 1 mrad of play; 2500 N m static
 * and 1800 N m Coulomb friction. The PI is nearly an integral: the drive
 * is a rate source, so ki alone sets the cut-off, kgyro Kq ki = 10 rad/s,
 * and kp is kept small so that the loop is below 0 dB at the gear's
 * resonance (labs/servo.md, "Rate loop"). Where each default comes from:
 * labs/servo.md, "Defaults"; change one here and there together.
 */
#include "servo.h"

static const char *const gears[] = { "normal", "split", "hardened", NULL };
static const char *const drives[] = { "hydraulic", "electric", NULL };
static const char *const loops[] = { "closed", "open", NULL };

/* Split: a 25th of the stiffness, cg scaled to keep the damping ratio, and
 * the spring takes up the play. Hardened: twice as stiff, less play. */
const servo_gear_data servo_gears[3] = {
	[SERVO_GEAR_NORMAL] = { 5.2e7, 1.27e5, 1.0 },
	[SERVO_GEAR_SPLIT] = { 2.08e6, 2.54e4, 0 },
	[SERVO_GEAR_HARDENED] = { 1.04e8, 1.8e5, 0.3 },
};

const lab_param servo_params[SERVO_NPARAMS] = {
	[SERVO_I] = { "i", "", 10, 500, 300, LAB_REAL, NULL, "gear ratio, motor to load" },
	[SERVO_JM] = { "Jm", "kg*m^2", 1e-4, 0.03, 0.01, LAB_REAL, NULL, "motor inertia" },
	[SERVO_J2] = { "J2", "kg*m^2", 100, 20000, 2500, LAB_REAL, NULL,
		       "load (gun tube) inertia" },
	[SERVO_GEAR] = { "gear", "", 0, 2, SERVO_GEAR_NORMAL, LAB_CHOICE, gears,
			 "gear: normal, split (anti-backlash) or hardened; sets Cr, cg, backlash" },
	[SERVO_CR] = { "Cr", "N*m/rad", 1e5, 1.5e8, 5.2e7, LAB_REAL, NULL,
		       "gear stiffness at the load (the gear sets it)" },
	[SERVO_CG] = { "cg", "N*m*s/rad", 0, 1e7, 1.27e5, LAB_REAL, NULL,
		       "gear damping (the gear sets it)" },
	[SERVO_BACKLASH] = { "backlash", "mrad", 0, 10, 1.0, LAB_REAL, NULL,
			     "total play 2b at the load (the gear sets it)" },
	[SERVO_MS] = { "Ms", "N*m", 0, 20000, 2500, LAB_REAL, NULL, "static friction at the load" },
	[SERVO_MC] = { "Mc", "N*m", 0, 20000, 1800, LAB_REAL, NULL,
		       "Coulomb friction at the load" },
	[SERVO_F2] = { "F2", "N*m*s/rad", 0, 1e5, 500, LAB_REAL, NULL,
		       "viscous friction at the load" },
	[SERVO_DRIVE] = { "drive", "", 0, 1, SERVO_DRIVE_HYDRAULIC, LAB_CHOICE, drives,
			  "drive: hydraulic (dead zone, leakage) or electric" },
	[SERVO_DEADZONE] = { "deadzone", "mrad", 0, 50, 3, LAB_REAL, NULL,
			     "pump dead zone, +- this of pump angle" },
	[SERVO_KP] = { "kp", "mrad/V", 0, 5000, 1, LAB_REAL, NULL,
		       "rate loop: pump angle per volt of gyro error" },
	[SERVO_KI] = { "ki", "mrad/(V*s)", 0, 4000, 556, LAB_REAL, NULL,
		       "rate loop: pump angle per volt-second of gyro error" },
	[SERVO_LOOP] = { "loop", "", 0, 1, SERVO_LOOP_CLOSED, LAB_CHOICE, loops,
			 "closed: PI on the gyro; open: the command drives the pump angle" },
	[SERVO_KTACHO] = { "ktacho", "V*s/rad", 1e-3, 10, 0.05, LAB_REAL, NULL,
			   "tachometer on the motor shaft" },
	[SERVO_KGYRO] = { "kgyro", "V*s/rad", 0.1, 100, 9, LAB_REAL, NULL,
			  "rate gyro on the load" },
	[SERVO_NOISE] = { "noise", "", 0, 1, 1, LAB_SWITCH, lab_off_on,
			  "gyro noise and drift, tacho ripple on the signals (0: none)" },
	[SERVO_IDEAL] = { "ideal", "", 0, 1, 0, LAB_SWITCH, lab_off_on,
			  "1: no noise, ripple or drift, and pens that follow at once" },
};
