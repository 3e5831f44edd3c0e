/* cli/output.c - see output.h. */
#include "output.h"

#include <errno.h>
#include <stdarg.h>
#include <string.h>

#include "../engine/text.h"

void cli_print(FILE *f, const char *s, size_t len)
{
	strbuf b;

	/* Most output needs nothing: write it as it is. */
	if (!text_needs_escape(s, len, TEXT_KEEP_NL | TEXT_KEEP_TAB)) {
		fwrite(s, 1, len, f);
		return;
	}
	sb_init(&b);
	sb_add_visible(&b, s, len, TEXT_KEEP_NL | TEXT_KEEP_TAB);
	fwrite(b.s, 1, b.len, f);
	sb_free(&b);
}

void cli_puts(const char *s)
{
	cli_print(stdout, s, strlen(s));
}

void cli_error(const char *fmt, ...)
{
	strbuf b;
	va_list ap;

	sb_init(&b);
	va_start(ap, fmt);
	sb_vprintf(&b, fmt, ap);
	va_end(ap);
	cli_print(stderr, b.s, b.len);
	sb_free(&b);
}

int cli_finish(int rc)
{
	int lost = ferror(stdout), closed;

	/* As gnulib's close_stdout: what is still buffered is written only
	 * now, so only now is it known whether it went anywhere. */
	errno = 0;
	closed = fclose(stdout);
	/* A standard output closed before benchtop started (>&-) that nothing
	 * was written to is not an error. */
	if (closed && errno == EBADF && !lost)
		return rc;
	if (closed || lost) {
		if (errno)
			fprintf(stderr, "benchtop: cannot write standard output: %s\n", strerror(errno));
		else
			fputs("benchtop: cannot write standard output\n", stderr);
		return rc ? rc : 1;
	}
	return rc;
}
