/*
 * engine/text.h - text from files and from users, made safe to show.
 *
 * A label or a word typed at the command line can hold anything: escape
 * sequences that clear the screen or retitle the window, C1 controls such as
 * CSI (0x9b) that some terminals obey, right-to-left overrides that make
 * text read backwards, bytes that are not UTF-8. Before such text reaches a
 * terminal it goes through sb_add_visible, which keeps every printable UTF-8
 * character (accents, Greek, line drawing) and writes the rest in a visible
 * form, as cat -v and less do:
 *
 *   C0 controls    ^@ .. ^_   (ESC is ^[, so ESC [ 2 J shows as ^[[2J)
 *   DEL            ^?
 *   C1 controls    <U+0080> .. <U+009F>   (valid UTF-8 for a control)
 *   bidi controls  <U+202E> and the like; also U+2028 and U+2029
 *   invalid UTF-8  \x9b, one escape per byte
 *
 * The forms are for people, not for reading back: a label that holds the
 * two characters '^' '[' shows the same as one holding ESC.
 *
 * sb_add_json_string writes a JSON string (RFC 8259) that is always valid
 * UTF-8: controls and the same dangerous characters as \u00XX escapes,
 * invalid UTF-8 as U+FFFD.
 */
#ifndef ENG_TEXT_H
#define ENG_TEXT_H

#include <stddef.h>

#include "util.h"

/* Flags for sb_add_visible. */
#define TEXT_KEEP_NL  1 /* '\n' passes: the text is the program's own lines */
#define TEXT_KEEP_TAB 2 /* '\t' passes */
#define TEXT_ASCII    4 /* the terminal is not UTF-8: non-ASCII as <U+XXXX> */

/* Appends s[0..len) to out with every character a terminal would act on,
 * or that is not UTF-8, in its visible form (see above). */
void sb_add_visible(strbuf *out, const char *s, size_t len, int flags);
/* The same for a C string, into new memory (caller frees). */
char *text_visible(const char *s, int flags);
/* 1 when sb_add_visible would change s[0..len). */
int text_needs_escape(const char *s, size_t len, int flags);

/* Appends word to out as a POSIX shell reads it back: as it is, or in
 * single quotes when it holds anything the shell would act on. */
void sb_add_shell_word(strbuf *out, const char *word);

/* Appends s[0..len) to out as a JSON string, quotes included. */
void sb_add_json_string(strbuf *out, const char *s, size_t len);

/* Decodes the UTF-8 character at s (len > 0 bytes available). Returns the
 * bytes it takes and sets *cp; for bytes that do not start a valid
 * character (overlong forms, surrogates, past U+10FFFF, cut short) sets *cp
 * to -1 and returns the length of the bad part, at least 1. */
size_t text_utf8_next(const char *s, size_t len, long *cp);

#endif
