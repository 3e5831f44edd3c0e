/*
 * tests/unit/test_text.c - engine/text.c: what reaches a terminal is made
 * visible, JSON strings are valid UTF-8 whatever the input, and the UTF-8
 * decoder agrees with the C library's (glibc's, in a UTF-8 locale) on every
 * one- to three-byte sequence and on the four-byte boundaries.
 *
 * The expected strings are written out by hand from the rules in text.h,
 * not produced by the code under test.
 */
#include <locale.h>
#include <stdlib.h>
#include <string.h>
#include <wchar.h>

#include "../engine/text.h"
#include "check.h"

static void visible_is(const char *in, size_t len, int flags, const char *want, const char *what)
{
	strbuf b;

	sb_init(&b);
	sb_add_visible(&b, in, len, flags);
	check(strcmp(b.s, want) == 0 &&
		  (text_needs_escape(in, len, flags) == (strcmp(in, want) != 0)),
	      "visible: %s: got \"%s\", want \"%s\"", what, b.s, want);
	sb_free(&b);
}

#define VIS(in, flags, want, what) visible_is(in, sizeof in - 1, flags, want, what)

static void json_is(const char *in, size_t len, const char *want, const char *what)
{
	strbuf b;

	sb_init(&b);
	sb_add_json_string(&b, in, len);
	check(strcmp(b.s, want) == 0, "json: %s: got %s, want %s", what, b.s, want);
	sb_free(&b);
}

#define JSON(in, want, what) json_is(in, sizeof in - 1, want, what)

static void test_visible(void)
{
	VIS("plain text 1.5 kg", 0, "plain text 1.5 kg", "ASCII stays");
	VIS("caf\xc3\xa9 \xce\xbd \xe2\x94\x80 \xf0\x9f\x98\x80", 0,
	    "caf\xc3\xa9 \xce\xbd \xe2\x94\x80 \xf0\x9f\x98\x80",
	    "accents, Greek, line drawing and emoji stay");
	VIS("\x1b[2J", 0, "^[[2J", "ESC [ 2 J");
	VIS("\x1b]0;pwned\x07", 0, "^[]0;pwned^G", "a window-title sequence");
	VIS("a\x7f"
	    "b",
	    0, "a^?b", "DEL");
	VIS("\x9b"
	    "2J",
	    0, "\\x9b2J", "a lone 0x9b (CSI in 8-bit terminals)");
	VIS("\xc2\x9b"
	    "2J",
	    0, "<U+009B>2J", "U+009B, CSI as UTF-8");
	VIS("\xc2\x85", 0, "<U+0085>", "NEL");
	VIS("abc\xe2\x80\xae"
	    "fed",
	    0, "abc<U+202E>fed", "right-to-left override");
	VIS("\xe2\x81\xa6x\xe2\x81\xa9", 0, "<U+2066>x<U+2069>", "bidi isolates");
	VIS("\xe2\x80\xa8", 0, "<U+2028>", "line separator");
	VIS("a\nb\tc\r", 0, "a^Jb^Ic^M", "newline, tab and CR in a label");
	VIS("a\nb\tc\r", TEXT_KEEP_NL | TEXT_KEEP_TAB, "a\nb\tc^M",
	    "the program's own newlines and tabs stay; CR does not");
	VIS("a\0b", 0, "a^@b", "NUL");
	VIS("\xc0\xaf", 0, "\\xc0\\xaf", "an overlong '/'");
	VIS("\xed\xa0\x80", 0, "\\xed\\xa0\\x80", "a UTF-16 surrogate");
	VIS("\xf4\x90\x80\x80", 0, "\\xf4\\x90\\x80\\x80", "past U+10FFFF");
	VIS("\xe2\x82", 0, "\\xe2\\x82", "a character cut short at the end");
	VIS("\xe2\x82"
	    "A",
	    0, "\\xe2\\x82A", "a character cut short by ASCII");
	VIS("\xff\xfe", 0, "\\xff\\xfe", "bytes that never start a character");
	VIS("caf\xc3\xa9", TEXT_ASCII, "caf<U+00E9>", "non-ASCII on a non-UTF-8 terminal");
	VIS("\xc3", TEXT_ASCII, "\\xc3", "a bad byte on a non-UTF-8 terminal");

	/* Escaping what is already visible changes nothing: the forms are
	 * printable ASCII, so the screen can escape at every layer. */
	{
		const char mix[] = "x\x1b[1m\x9b\xc2\x9b\xe2\x80\xae\xce\xbd\x01\x7f\xed\xa0\x80";
		char *once = text_visible(mix, 0), *twice = text_visible(once, 0);

		check(strcmp(once, twice) == 0 && !text_needs_escape(once, strlen(once), 0),
		      "visible: escaping twice is escaping once (%s)", once);
		free(once);
		free(twice);
	}
}

static void test_json(void)
{
	JSON("M=0.4 kg", "\"M=0.4 kg\"", "plain");
	JSON("a\"b\\c/", "\"a\\\"b\\\\c/\"", "quote and backslash escaped, slash not");
	JSON("\x1b[2J", "\"\\u001b[2J\"", "ESC as \\u001b");
	JSON("\n\t\x01", "\"\\u000a\\u0009\\u0001\"", "C0 controls as \\u00XX");
	JSON("\x7f\xc2\x9b\xe2\x80\xae", "\"\\u007f\\u009b\\u202e\"",
	     "DEL, C1 and bidi escaped too");
	JSON("caf\xc3\xa9", "\"caf\xc3\xa9\"", "valid UTF-8 stays");
	JSON("\x9b", "\"\xef\xbf\xbd\"", "a bad byte becomes U+FFFD");
	JSON("a\xe2\x82"
	     "b\xff",
	     "\"a\xef\xbf\xbd"
	     "b\xef\xbf\xbd\"",
	     "a cut-short character is one U+FFFD");
	JSON("a\0b", "\"a\\u0000b\"", "NUL");
}

/* The C library's answer: a valid character of n bytes, or 0. glibc takes
 * code points past U+10FFFF, which RFC 3629 does not: that is refused here. */
static size_t libc_len(const unsigned char *s, size_t len)
{
	mbstate_t st;
	wchar_t wc;
	size_t n;

	memset(&st, 0, sizeof st);
	n = mbrtowc(&wc, (const char *)s, len, &st);
	if (n == (size_t)-1 || n == (size_t)-2)
		return 0;
	if (n == 0)
		return 1; /* NUL */
	return (unsigned long)wc > 0x10ffff ? 0 : n;
}

static int agrees(const unsigned char *s, size_t len)
{
	long cp;
	size_t n = text_utf8_next((const char *)s, len, &cp), want = libc_len(s, len);
	mbstate_t st;
	wchar_t wc = 0;

	if (want == 0)
		return cp < 0 && n >= 1 && n <= len;
	if (cp < 0 || n != want)
		return 0;
	memset(&st, 0, sizeof st);
	mbrtowc(&wc, (const char *)s, len, &st);
	return (long)wc == cp;
}

static void test_decoder(void)
{
	unsigned char s[4];
	long bad = 0, tried = 0;
	static const unsigned char edge[] = { 0x00, 0x7f, 0x80, 0x8f, 0x90,
					      0x9f, 0xa0, 0xbf, 0xc0, 0xff };

	if (!setlocale(LC_CTYPE, "C.UTF-8") && !setlocale(LC_CTYPE, "en_US.UTF-8")) {
		check(0, "decoder: no UTF-8 locale to compare with");
		return;
	}
	for (unsigned a = 0; a < 256; a++)
		for (unsigned b = 0; b < 256; b++) {
			s[0] = (unsigned char)a;
			s[1] = (unsigned char)b;
			tried++;
			if (!agrees(s, 2))
				bad++;
			if (a >= 0xe0 && a <= 0xef)
				for (unsigned c = 0; c < 256; c++) {
					s[2] = (unsigned char)c;
					tried++;
					if (!agrees(s, 3))
						bad++;
				}
			if (a >= 0xf0)
				for (size_t i = 0; i < sizeof edge; i++)
					for (size_t j = 0; j < sizeof edge; j++) {
						s[2] = edge[i];
						s[3] = edge[j];
						tried++;
						if (!agrees(s, 4))
							bad++;
					}
		}
	check(bad == 0, "decoder: agrees with mbrtowc on %ld sequences (%ld differ)", tried, bad);
	setlocale(LC_CTYPE, "C");
}

/* Random bytes: the visible form holds no control byte and the JSON form
 * no raw control and no invalid UTF-8 (checked with mbrtowc). */
static void test_random(void)
{
	unsigned long x = 12345;
	int bad_vis = 0, bad_json = 0;

	if (!setlocale(LC_CTYPE, "C.UTF-8") && !setlocale(LC_CTYPE, "en_US.UTF-8")) {
		check(0, "random: no UTF-8 locale to check with");
		return;
	}
	for (int round = 0; round < 2000; round++) {
		char in[64];
		strbuf v, j;

		for (size_t i = 0; i < sizeof in; i++) {
			x = x * 6364136223846793005UL + 1442695040888963407UL;
			in[i] = (char)(x >> 56);
		}
		sb_init(&v);
		sb_init(&j);
		sb_add_visible(&v, in, sizeof in, 0);
		sb_add_json_string(&j, in, sizeof in);
		for (size_t i = 0; i < v.len; i++)
			if ((unsigned char)v.s[i] < 0x20 || v.s[i] == 0x7f)
				bad_vis++;
		for (size_t i = 0; i < j.len;) {
			size_t n = libc_len((const unsigned char *)j.s + i, j.len - i);

			if (n == 0 || (unsigned char)j.s[i] < 0x20) {
				bad_json++;
				break;
			}
			i += n;
		}
		sb_free(&v);
		sb_free(&j);
	}
	check(bad_vis == 0, "random: visible text has no control bytes (%d found)", bad_vis);
	check(bad_json == 0, "random: JSON strings are valid UTF-8 with no raw controls (%d bad)",
	      bad_json);
	setlocale(LC_CTYPE, "C");
}

int main(void)
{
	test_visible();
	test_json();
	test_decoder();
	test_random();
	return check_done();
}
