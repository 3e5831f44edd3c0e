/* engine/text.c - see text.h. */
#include "text.h"

#include <stdlib.h>
#include <string.h>

size_t text_utf8_next(const char *s, size_t len, long *cp)
{
	const unsigned char *p = (const unsigned char *)s;
	unsigned char b = p[0], lo = 0x80, hi = 0xbf;
	size_t n;
	long v;

	if (b < 0x80) {
		*cp = b;
		return 1;
	}
	/* The ranges of RFC 3629: the second byte's range rules out overlong
	 * forms (E0, F0), surrogates (ED) and code points past U+10FFFF (F4). */
	if (b >= 0xc2 && b <= 0xdf) {
		n = 2;
		v = b & 0x1f;
	} else if (b >= 0xe0 && b <= 0xef) {
		n = 3;
		v = b & 0x0f;
		if (b == 0xe0)
			lo = 0xa0;
		else if (b == 0xed)
			hi = 0x9f;
	} else if (b >= 0xf0 && b <= 0xf4) {
		n = 4;
		v = b & 0x07;
		if (b == 0xf0)
			lo = 0x90;
		else if (b == 0xf4)
			hi = 0x8f;
	} else {
		*cp = -1;
		return 1;
	}
	for (size_t i = 1; i < n; i++) {
		/* A character cut short is bad as far as it got (Unicode's
		 * "maximal subpart"), so the byte that broke it starts afresh. */
		if (i >= len || p[i] < lo || p[i] > hi) {
			*cp = -1;
			return i;
		}
		v = v << 6 | (p[i] & 0x3f);
		lo = 0x80;
		hi = 0xbf;
	}
	*cp = v;
	return n;
}

/* Characters a terminal acts on, or that change how the text around them
 * reads, beyond the C0 controls and DEL. */
static int is_dangerous(long cp)
{
	return (cp >= 0x80 && cp <= 0x9f) ||     /* C1 controls: 0x9b is CSI */
	       cp == 0x061c ||                   /* Arabic letter mark */
	       cp == 0x200e || cp == 0x200f ||   /* LRM, RLM */
	       (cp >= 0x202a && cp <= 0x202e) || /* embeddings and overrides */
	       (cp >= 0x2066 && cp <= 0x2069) || /* isolates */
	       cp == 0x2028 || cp == 0x2029;     /* line and paragraph separators */
}

/* What sb_add_visible does with one character: 0 keep it, 1 escape. */
static int escapes(long cp, int flags)
{
	if (cp < 0)
		return 1;
	if (cp == '\n')
		return !(flags & TEXT_KEEP_NL);
	if (cp == '\t')
		return !(flags & TEXT_KEEP_TAB);
	if (cp < 0x20 || cp == 0x7f)
		return 1;
	if (cp >= 0x80 && (flags & TEXT_ASCII))
		return 1;
	return is_dangerous(cp);
}

void sb_add_visible(strbuf *out, const char *s, size_t len, int flags)
{
	size_t i = 0;

	while (i < len) {
		size_t run = i;
		long cp;
		size_t n;

		/* Copy the longest stretch that needs nothing in one go. */
		while (run < len) {
			n = text_utf8_next(s + run, len - run, &cp);
			if (escapes(cp, flags))
				break;
			run += n;
		}
		if (run > i)
			sb_addn(out, s + i, run - i);
		i = run;
		if (i >= len)
			break;
		n = text_utf8_next(s + i, len - i, &cp);
		if (cp < 0) {
			for (size_t k = 0; k < n; k++)
				sb_printf(out, "\\x%02x", (unsigned char)s[i + k]);
		} else if (cp < 0x20) {
			sb_addc(out, '^');
			sb_addc(out, (char)(cp + 0x40));
		} else if (cp == 0x7f) {
			sb_add(out, "^?");
		} else {
			sb_printf(out, "<U+%04lX>", (unsigned long)cp);
		}
		i += n;
	}
}

char *text_visible(const char *s, int flags)
{
	strbuf b;

	sb_init(&b);
	sb_add_visible(&b, s, strlen(s), flags);
	return sb_take(&b);
}

int text_needs_escape(const char *s, size_t len, int flags)
{
	for (size_t i = 0; i < len;) {
		long cp;

		i += text_utf8_next(s + i, len - i, &cp);
		if (escapes(cp, flags))
			return 1;
	}
	return 0;
}

void sb_add_json_string(strbuf *out, const char *s, size_t len)
{
	sb_addc(out, '"');
	for (size_t i = 0; i < len;) {
		long cp;
		size_t n = text_utf8_next(s + i, len - i, &cp);

		if (cp < 0)
			sb_add(out, "\xef\xbf\xbd"); /* U+FFFD REPLACEMENT CHARACTER */
		else if (cp == '"' || cp == '\\')
			sb_printf(out, "\\%c", (char)cp);
		/* RFC 8259 needs only the C0 controls escaped; DEL, C1 and the
		 * bidi controls too keep the JSON harmless on a terminal. */
		else if (cp < 0x20 || cp == 0x7f || is_dangerous(cp))
			sb_printf(out, "\\u%04lx", (unsigned long)cp);
		else
			sb_addn(out, s + i, n);
		i += n;
	}
	sb_addc(out, '"');
}

void sb_add_shell_word(strbuf *out, const char *word)
{
	if (*word && !strpbrk(word, " \t\n'\"\\$`!*?[]{}()<>|&;#~")) {
		sb_add(out, word);
		return;
	}
	sb_addc(out, '\'');
	for (const char *p = word; *p; p++)
		if (*p == '\'')
			sb_add(out, "'\\''");
		else
			sb_addc(out, *p);
	sb_addc(out, '\'');
}
