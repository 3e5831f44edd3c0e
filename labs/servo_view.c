/*
 * labs/servo_view.c - what the servo bench shows the screen: the readouts,
 * the four recorder scopes (one a channel, autoscaled 1-2-5), the data the
 * drawing (tui/servo_art.c) needs, and the status line.
 */
#include "servo_bench.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static void scopes(const lab_model *m, lab_view *v)
{
	static const char *const titles[SERVO_NSCOPES] = { "command", "pump", "tacho", "gyro" };
	static const char *const units[SERVO_NSCOPES] = { "mrad/s", "mrad", "V", "V" };
	static const double least[SERVO_NSCOPES] = { 0.1, 0.1, 1e-3, 1e-3 };

	for (int c = 0; c < SERVO_NSCOPES; c++) {
		lab_scope *s = &v->scopes[c];
		double top = 0;

		for (size_t k = 0; k < m->rec_n; k++) {
			const rec_row *q = servo_rec_at(m, k);
			double y[4] = { q->command, q->pump, q->tacho, q->gyro };

			top = fmax(top, fabs(y[c]));
		}
		top = lab_full_scale(top, least[c]);
		s->title = titles[c];
		s->xunit = "s";
		s->yunit = units[c];
		s->xspan = SERVO_REC_S;
		s->ymin = -top;
		s->ymax = top;
		s->y_up = 1;
		s->nbins = LAB_SCOPE_BINS;
		s->head = s->nbins;
		for (size_t k = 0; k < m->rec_n; k++) {
			const rec_row *q = servo_rec_at(m, k);
			double y[4] = { q->command, q->pump, q->tacho, q->gyro };

			lab_scope_put(s, fmod((double)q->tick * LAB_DT, SERVO_REC_S), y[c]);
		}
	}
}

/* The schematic's struct: the drive's state, and where the analyser is in
 * its settling or its window, which the status line words and the
 * schematic shows as it goes. */
static void art(const lab_model *m, lab_view *v)
{
	const servo_signals *s = &m->sig;
	double gdz = m->p[SERVO_DEADZONE] * 1e-3, left = 0, done = 0;
	int settling = m->inj_hz > 0 && s->tick <= m->an_settle;

	if (settling) {
		long all = servo_settle_for(m->inj_hz);

		left = (double)(m->an_settle - s->tick) * LAB_DT;
		done = all > 0 ? 1 - (double)(m->an_settle - s->tick) / (double)all : 1;
	} else if (m->inj_hz > 0 && m->an_window > 0) {
		long into = (s->tick - m->an_settle) % m->an_window;

		left = (double)(m->an_window - into) * LAB_DT;
		done = (double)into / (double)m->an_window;
	}
	lab_art_put(
	    v, &(servo_art){
		   .play = m->p[SERVO_BACKLASH],
		   .mesh = 1e3 * (s->theta1 - s->theta2),
		   .contact = s->contact,
		   .stuck = s->slip == SERVO_STUCK,
		   .load_angle = s->theta2,
		   .motor_angle = m->p[SERVO_I] * s->theta1,
		   .motor_hz = m->p[SERVO_I] * s->omega1 / (2 * M_PI),
		   .drive_hz = m->inj_hz > 0 ? m->inj_hz
			       : m->track == SERVO_TRACK_TRIANGLE || m->track == SERVO_TRACK_SINE
				   ? m->track_hz
				   : 0,
		   .pump = 1e3 * s->pump,
		   .pump_dead = m->p[SERVO_DRIVE] == SERVO_DRIVE_HYDRAULIC && fabs(s->pump) < gdz,
		   .sweeping = m->sweeping,
		   .an_hz = m->inj_hz,
		   .sweep_k = m->sweeping ? m->sw_k + 1 : 0,
		   .sweep_n = m->sweeping ? m->sw_n : 0,
		   .settling = settling,
		   .an_left_s = left,
		   .an_done = done,
		   .last_valid = m->shown.valid,
		   .last_hz = m->shown.hz,
		   .last_db = servo_db_of(m->shown.gp_re, m->shown.gp_im),
		   .last_deg = servo_deg_of(m->shown.gp_re, m->shown.gp_im),
	       });
}

void servo_view(const lab_model *m, lab_view *v)
{
	const servo_signals *s = &m->sig;
	char hz[32] = "";

	v->readouts[SERVO_RO_COMMAND] = 1e3 * s->command;
	v->readouts[SERVO_RO_LOAD] = 1e3 * s->gyro / m->p[SERVO_KGYRO];
	v->readouts[SERVO_RO_PUMP] = 1e3 * s->pump;
	v->readouts[SERVO_RO_TACHO] = s->tacho;
	v->readouts[SERVO_RO_GYRO] = s->gyro;
	v->readouts[SERVO_RO_SIGNS] = (double)s->torque_sign_changes;
	if (m->inj_hz > 0 && m->last.valid) {
		v->readouts[SERVO_RO_AN_HZ] = m->last.hz;
		v->readouts[SERVO_RO_AN_DB] = servo_db_of(m->last.gp_re, m->last.gp_im);
		v->readouts[SERVO_RO_AN_DEG] = servo_deg_of(m->last.gp_re, m->last.gp_im);
	}
	scopes(m, v);
	art(m, v);
	if (m->sweeping)
		snprintf(v->status, sizeof v->status, "sweep point %d of %d at %.4g Hz: %s",
			 m->sw_k + 1, m->sw_n, m->inj_hz,
			 s->tick <= m->an_settle ? "settling" : "measuring");
	else if (m->inj_hz > 0)
		snprintf(v->status, sizeof v->status, "analyser at %.4g Hz: %s", m->inj_hz,
			 m->last.valid ? "reading" : "settling");
	else if (m->track == SERVO_TRACK_OFF)
		snprintf(v->status, sizeof v->status, "no rate command; loop %s",
			 m->p[SERVO_LOOP] == SERVO_LOOP_OPEN ? "open" : "closed");
	else {
		if (m->track != SERVO_TRACK_CONST)
			snprintf(hz, sizeof hz, " at %g Hz", m->track_hz);
		snprintf(v->status, sizeof v->status, "tracking: %s %g mrad/s%s; loop %s",
			 m->track == SERVO_TRACK_CONST  ? "constant"
			 : m->track == SERVO_TRACK_SINE ? "a sine of"
							: "a triangle of",
			 m->track_rate, hz,
			 m->p[SERVO_LOOP] == SERVO_LOOP_OPEN ? "open" : "closed");
	}
}
