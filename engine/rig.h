/*
 * engine/rig.h - a student's rig in a class: the bench's factors drawn
 * from a rig number.
 *
 * The class (saves/class.h) turns its secret key and a login into a rig
 * number, a string of RIG_ID_LEN hex digits that gives nothing of the key
 * away. Here the number becomes the factors of one bench's lab_vary
 * table, each 1 + d with d uniform in [-spread, spread]: the same number
 * always gives the same rig, two numbers almost never the same. Each
 * factor depends only on the number, the bench and the varying value's
 * name, so that a bench that gains a varying value later does not move
 * the others of a rig already drawn.
 */
#ifndef ENG_RIG_H
#define ENG_RIG_H

#include "lab.h"

/* factor[j] for each of lab->vary; all 1 when id is NULL or empty. */
void rig_draw(const lab_ops *lab, const char *id, double *factor);
/* 0 when id is RIG_ID_LEN lowercase hex digits. */
int rig_id_valid(const char *id);

#endif
