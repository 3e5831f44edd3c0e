/*
 * labs/forklift_class.c - the forklift bench in a class: what differs from
 * one student's truck to the next.
 *
 * Tyres and a cylinder's oil differ from truck to truck: each of the
 * hidden truck's six values is the reference truck's times the rig's
 * factor, the stiffnesses within 20 %, the dampings 25 %, all well inside
 * the fit's bounds (forklift_params.c), so that the fit can find any rig.
 * No answer is declared yet: the rigid fit of the sheet's step 3 on the
 * real truck lands 20 % off the hidden k3 and c3 on the reference truck
 * itself (labs/forklift.md, "Running a class").
 */
#include "forklift.h"

const lab_vary forklift_vary[FORKLIFT_NVARY] = {
	{ "k1", 0.20, "the front tyres' stiffness against the reference truck's" },
	{ "k2", 0.20, "the rear tyres' stiffness against the reference truck's" },
	{ "k3", 0.20, "the tilting cylinder's stiffness against the reference truck's" },
	{ "c1", 0.25, "the front tyres' damping against the reference truck's" },
	{ "c2", 0.25, "the rear tyres' damping against the reference truck's" },
	{ "c3", 0.25, "the tilting cylinder's damping against the reference truck's" },
};
