/*
 * tests/read_file.h - the whole of a file as a C string, for unit tests
 * that compare what was written with what was meant (NULL if it cannot be
 * opened). Caller frees.
 */
#ifndef TEST_READ_FILE_H
#define TEST_READ_FILE_H

#include <stdio.h>

#include "../engine/util.h"

static char *slurp(const char *path)
{
	FILE *f = fopen(path, "rb");
	strbuf b;
	char buf[4096];
	size_t n;

	if (!f)
		return NULL;
	sb_init(&b);
	while ((n = fread(buf, 1, sizeof buf, f)) > 0)
		sb_addn(&b, buf, n);
	fclose(f);
	return sb_take(&b);
}

#endif
