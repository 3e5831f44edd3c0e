/*
 * saves/autosave.h - where autosaves and the command history live:
 * $XDG_DATA_HOME/benchtop, or ~/.local/share/benchtop.
 */
#ifndef SAVE_AUTOSAVE_H
#define SAVE_AUTOSAVE_H

/* The directory, created if missing (with its parents). Caller frees.
 * NULL and *cause when it cannot be made. */
char *data_dir(char **cause);
/* From now on data_dir() is dir (absolute; made as needed), or the XDG
 * one again when dir is NULL: the kiosk gives each name a directory of its
 * own, for its autosaves and its history, inside the account's. */
void data_dir_set(const char *dir);
/* data_dir()/autosave-LAB.bts. Caller frees; NULL on error. */
char *autosave_path(const char *lab_id, char **cause);
/* Moves an autosave the user chose not to recover out of the way, to
 * autosave-LAB-YYYYmmdd-HHMMSS.bts, so it is not overwritten. Returns the
 * new path (caller frees) or NULL. */
char *autosave_set_aside(const char *lab_id, char **cause);
/* The same for the autosave at path (a slot's): PATH-less-.bts-STAMP.bts. */
char *autosave_set_aside_path(const char *path, char **cause);

/*
 * Two benchtops on one bench and one data directory must not write one
 * autosave. Each takes a slot: the first autosave-LAB.bts, then
 * autosave-LAB-2.bts, -3 and so on, each guarded by a lock file next to it
 * (autosave-LAB.lock, autosave-LAB-2.lock) held with fcntl for as long as
 * the slot is in use. The kernel drops the lock when the process ends, by
 * quitting or by crashing, so a slot left by a dead benchtop is free again
 * at once, with no stale pid to judge.
 */
typedef struct autosave_slot {
	char *path; /* the autosave file of this slot */
	int fd;     /* the lock file, held open; -1 when none is held */
	int n;      /* 1 for autosave-LAB.bts, 2 for autosave-LAB-2.bts... */
} autosave_slot;

/* Claims the first free slot of lab. 0, with *note (caller frees) saying
 * why it is not the first ("free is also open in benchtop pid N:
 * autosaving to autosave-free-2.bts") or NULL; -1 and *cause when
 * there is no data directory or no free slot. */
int autosave_claim(const char *lab_id, autosave_slot *slot, char **note, char **cause);
/* Gives the slot up (the lock goes) and frees it; safe on a slot never
 * claimed after a failed claim. */
void autosave_release(autosave_slot *slot);

/* What a front end says as it ends, on two lines: where the session of
 * lab_id was autosaved (path) and the command that takes it up again -
 * FRONT --recover LAB for the bench's first slot, else FRONT's way to open
 * the file (front "benchtop" for the screen, "benchtop shell" for line
 * mode). Caller frees. */
char *autosave_resume_note(const char *lab_id, const char *path, int shell);

#endif
