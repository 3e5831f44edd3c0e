/*
 * tui/class_watch.h - benchtop class watch: the class's live area as a
 * full-screen table, in the manner of htop.
 */
#ifndef TUI_CLASS_WATCH_H
#define TUI_CLASS_WATCH_H

/* Shows the live area of the class at class_dir until q (or a signal that
 * ends the screen); refreshed every CLASS_WATCH_PERIOD_MS. The terminal is
 * given back on every way out. 0, or -1 and *cause (no screen, or the live
 * area cannot be read); 128 + the signal when one ended it. */
int class_watch(const char *class_dir, const char *class_name, char **cause);

#define CLASS_WATCH_PERIOD_MS 1000

#endif
