/* tui/output.c - see output.h. */
#include "output.h"

#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "../engine/text.h"

void out_print(FILE *f, const char *s, size_t len)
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

void out_puts(const char *s)
{
	out_print(stdout, s, strlen(s));
}

void out_error(const char *fmt, ...)
{
	va_list ap;
	char *s;

	va_start(ap, fmt);
	s = xvasprintf(fmt, ap);
	va_end(ap);
	out_print(stderr, s, strlen(s));
	free(s);
}

void out_guard_fds(void)
{
	/* O_RDONLY for 1 and 2, so that writing to them fails as it would
	 * have, and O_WRONLY for 0, so that reading it does. */
	static const int modes[3] = { O_WRONLY, O_RDONLY, O_RDONLY };

	for (int fd = 0; fd <= 2; fd++)
		if (fcntl(fd, F_GETFD) == -1 && errno == EBADF) {
			int got = open("/dev/null", modes[fd]);

			/* open takes the lowest free descriptor: fd itself. */
			if (got != fd && got >= 0)
				close(got);
		}
}

int out_finish(int rc)
{
	int lost = ferror(stdout), closed;

	/* As gnulib's close_stdout: what is still buffered is written only
	 * now, so only now is it known whether it went anywhere. */
	errno = 0;
	closed = fclose(stdout);
	if (closed || lost) {
		if (errno)
			fprintf(stderr, "benchtop: cannot write standard output: %s\n",
				strerror(errno));
		else
			fputs("benchtop: cannot write standard output\n", stderr);
		return rc ? rc : 1;
	}
	return rc;
}
