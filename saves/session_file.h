/*
 * saves/session_file.h - the session file: a versioned, line-oriented text
 * format (man/benchtop-session.5), written atomically.
 *
 * The reader checks the format's major version, reports the first problem as
 * "SOURCE:LINE: reason" and never half-loads: on any error nothing is
 * returned. Unknown keys in a known section are skipped, so a newer minor
 * version still opens. From 1.1 a file ends with an 'end-of-session' line
 * carrying the CRC-32 of all before it, and a file without it was cut
 * short; 1.0 files, which have none, still open. The reader takes in a log
 * only what bench_log_allowed allows, and times up to BENCH_MAX_S.
 *
 * DESIGN
 * saves/ is the file layer: session files, autosave slots and their locks,
 * CSV export. It sits above the benches (it finds a file's bench in
 * labs/lab.h) and below the front ends. It may include engine/ and labs/,
 * never tui/ or cli/; it writes only the files it is asked for, and reading
 * one never acts outside the bench (a log holds only what
 * bench_log_allowed lets in).
 */
#ifndef SAVE_SESSION_FILE_H
#define SAVE_SESSION_FILE_H

#include <stddef.h>

#include "../engine/bench.h"
#include "../engine/session.h"
#include "../engine/util.h"

#define SESSION_FORMAT_MAJOR 1
#define SESSION_FORMAT_MINOR 2
/* The longest word (a label, a name, a text field) the reader takes: the
 * bench's longest label. With it every line the writer can make of what it
 * read stays under the reader's line limit. */
#define SESSION_MAX_WORD BENCH_MAX_WORD

/* The whole session as text. */
void session_format(const eng_session *s, strbuf *out);
/* Parses text read from source (a file name, for messages). NULL and
 * *cause ("source:line: reason") on any error. */
eng_session *session_parse(const char *text, size_t len, const char *source, char **cause);

/* Writes data to path through a temporary file in the same directory,
 * fsync and rename, so that path holds either the old or the new content.
 * Refuses a path that is a symbolic link, FIFO, device, directory or a
 * read-only file; a signal that comes during the save takes effect after
 * it, so no temporary file is left behind. */
int save_atomic(const char *path, const char *data, size_t len, char **cause);
int session_save(const eng_session *s, const char *path, char **cause);
/* Reads and parses a file; refuses files over 256 MiB and anything that
 * is not a regular file (a FIFO is refused, never waited on). */
eng_session *session_load(const char *path, char **cause);
/* All len bytes of data to fd, through short writes and signals: 0, or
 * -1 with errno. */
int save_write_all(int fd, const char *data, size_t len);
/* *cause = "WHAT PATH: strerror(errno)" (no WHAT when empty); returns -1. */
int save_fail_errno(char **cause, const char *what, const char *path);
/* Opens a regular file for reading without ever blocking on a FIFO; a
 * descriptor, or -1 and *cause. */
int open_regular_file(const char *path, char **cause);

#endif
