/*
 * saves/autosave.h - where autosaves and the command history live:
 * $XDG_DATA_HOME/benchtop, or ~/.local/share/benchtop.
 */
#ifndef SAVE_AUTOSAVE_H
#define SAVE_AUTOSAVE_H

/* The directory, created if missing (with its parents). Caller frees.
 * NULL and *cause when it cannot be made. */
char *data_dir(char **cause);
/* data_dir()/autosave-LAB.bts. Caller frees; NULL on error. */
char *autosave_path(const char *lab_id, char **cause);
/* Moves an autosave the user chose not to recover out of the way, to
 * autosave-LAB-YYYYmmdd-HHMMSS.bts, so it is not overwritten. Returns the
 * new path (caller frees) or NULL. */
char *autosave_set_aside(const char *lab_id, char **cause);

#endif
