/*
 * tui/kiosk.h - benchtop --kiosk: one shared lab account (behind sshd's
 * ForceCommand) for many students. Each gives a name or number first, on
 * the screen; from then on that name is their login in the class, and
 * their autosaves, history and saved sessions live in a directory of their
 * own, DATA/kiosk/NAME (DATA the account's data directory). No path can be
 * typed: `save` takes a bare name inside that directory, and the drop box
 * is reached only by `submit`.
 *
 * What the kiosk cannot know is who is at the keyboard: a name typed is a
 * name claimed. With a roster in the class (DIR/roster) only the names on
 * it are taken, so at least no one works under a made-up name; anyone can
 * still type a classmate's. benchtop-class(7) says so.
 */
#ifndef TUI_KIOSK_H
#define TUI_KIOSK_H

#include "../engine/session.h"
#include "../saves/class.h"

/* The longest name `save` takes in the kiosk (without ".bts"). */
#define KIOSK_SAVE_MAX 64

/* Turns the kiosk on for tui_main, in class c (taken; NULL: no class). */
void kiosk_enable(class_conf *c);
/* 1 once kiosk_enable was called. */
int kiosk_on(void);
/* On the screen, which screen_init has started: asks for the name, then
 * joins the class as it and moves the data directory to the name's own.
 * 0: go on to the benches. -1 when the student left (Ctrl-D, a signal)
 * or something failed (*cause, caller frees), with the exit status in
 * *status. */
int kiosk_login(int *status, char **cause);
/* bench_save_hook in the kiosk: typed must be a bare name (letters,
 * digits, '.', '_', '-', starting with a letter or a digit), saved as
 * NAME.bts in the student's own directory; anything else is refused and
 * nothing is written. */
int kiosk_save(const eng_session *s, const char *typed, char **cause);

#endif
