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

#include <time.h>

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

/* One of the student's own saved sessions, for the chooser. */
typedef struct kiosk_saved {
	char *name;         /* the name given to save, without ".bts" */
	char *path;
	time_t when;        /* when it was saved (the file's time) */
	const lab_ops *lab; /* its bench, or NULL when it cannot be opened */
	char *why;          /* then why not */
} kiosk_saved;

/* After kiosk_login: the student's saved sessions (NAME.bts in their own
 * directory, not the autosaves), newest first, at most max of them, into
 * out. Each is read once to learn its bench; one that does not load, is
 * of another name or of a bench the class does not have is listed with
 * why. Returns how many; 0 outside the kiosk. */
size_t kiosk_saved_list(kiosk_saved *out, size_t max);
void kiosk_saved_free(kiosk_saved *l, size_t n);
/* Reads k again to resume it, its readings dropped (the screen rebuilds
 * them by replaying the log), as `benchtop open FILE` does. NULL and
 * *cause (caller frees) when it cannot be opened. */
eng_session *kiosk_saved_open(const kiosk_saved *k, char **cause);

#endif
