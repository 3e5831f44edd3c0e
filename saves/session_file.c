/*
 * saves/session_file.c - the session file: writer, reader and atomic save.
 * The format is documented in man/benchtop-session.5; keep the two in step.
 *
 * The reader works on a copy of one line at a time, splits it into words in
 * place and builds the session as it goes. Anything it does not like stops
 * it with "SOURCE:LINE: reason" and frees everything built so far, so a
 * caller gets a whole session or nothing.
 */
#include "session_file.h"

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <zlib.h>

#include "../engine/bench.h"
#include "../engine/rig.h"
#include "../labs/lab.h"

#define MAGIC "benchtop-session"
/* The last line from format 1.1 on: "end-of-session crc32 HHHHHHHH". */
#define END_KEY "end-of-session"
/* Longest line the reader takes: a trace row is a few hundred bytes, so
 * anything near this is junk, not a session. */
#define MAX_LINE (1L << 20)
#define MAX_FILE (256L << 20)
/* Widest trace the reader takes; the benches write two or three columns. */
#define MAX_COLS 256

/* ---------------------------------------------------------------- writer */

/* A word needs quotes when it is empty, would split, or holds a quote,
 * a backslash or a control character. */
static int needs_quotes(const char *w)
{
	if (!*w)
		return 1;
	for (const unsigned char *p = (const unsigned char *)w; *p; p++)
		if (*p <= ' ' || *p == '"' || *p == '\\' || *p == '#' || *p == 0x7f)
			return 1;
	return 0;
}

static void add_quoted(strbuf *out, const char *w)
{
	sb_addc(out, '"');
	for (const unsigned char *p = (const unsigned char *)w; *p; p++) {
		if (*p == '"' || *p == '\\')
			sb_printf(out, "\\%c", *p);
		else if (*p == '\n')
			sb_add(out, "\\n");
		else if (*p == '\t')
			sb_add(out, "\\t");
		else if (*p < ' ' || *p == 0x7f)
			sb_printf(out, "\\x%02x", *p);
		else
			sb_addc(out, (char)*p);
	}
	sb_addc(out, '"');
}

static void add_word(strbuf *out, const char *w)
{
	if (needs_quotes(w))
		add_quoted(out, w);
	else
		sb_add(out, w);
}

static void add_time(strbuf *out, long tick)
{
	sb_printf(out, "%.3f", (double)tick / LAB_TICKS_PER_S);
}

/* A log entry runs to the end of its line, so it must be one line with no
 * blanks at either end. Commands come from split, trimmed statements and
 * never hold control characters; anything else is flattened to blanks so
 * the file still reads back. */
static void add_command(strbuf *out, const char *cmd)
{
	const char *end;

	while (*cmd == ' ' || *cmd == '\t')
		cmd++;
	end = cmd + strlen(cmd);
	while (end > cmd && (unsigned char)end[-1] <= ' ')
		end--;
	for (const char *p = cmd; p < end; p++)
		sb_addc(out, (unsigned char)*p < ' ' || *p == 0x7f ? ' ' : *p);
}

static int row_finite(const double *row, size_t ncols)
{
	for (size_t c = 0; c < ncols; c++)
		if (!isfinite(row[c]))
			return 0;
	return 1;
}

/* Rows with a value that is not finite are left out: the reader refuses
 * such numbers, and a file that cannot be opened again is worse than a
 * trace with a gap. */
static void format_trace(const lab_trace *t, strbuf *out)
{
	double *v = trace_values(t); /* the trace is kept packed: see lab_trace */
	size_t rows = 0, nc = t->ncols;

	for (size_t r = 0; r < t->nrows; r++)
		rows += row_finite(v + r * nc, nc);
	sb_add(out, "trace ");
	add_word(out, t->name);
	sb_printf(out, " %zu %zu", t->ncols, rows);
	for (size_t c = 0; c < t->ncols; c++) {
		sb_addc(out, ' ');
		add_word(out, t->cols[c]);
	}
	sb_addc(out, '\n');
	for (size_t r = 0; r < t->nrows; r++) {
		if (!row_finite(v + r * nc, nc))
			continue;
		for (size_t c = 0; c < t->ncols; c++) {
			if (c)
				sb_addc(out, ' ');
			sb_add_double(out, v[r * nc + c]);
		}
		sb_addc(out, '\n');
	}
	free(v);
}

static void format_reading(const lab_reading *r, size_t n, strbuf *out)
{
	sb_printf(out, "reading %zu ", n);
	add_time(out, r->tick);
	sb_addc(out, ' ');
	add_quoted(out, r->label ? r->label : "");
	sb_addc(out, '\n');
	for (size_t i = 0; i < r->nfields; i++) {
		const lab_field *f = &r->fields[i];

		if (f->text) {
			sb_add(out, "word ");
			add_word(out, f->name);
			sb_addc(out, ' ');
			add_word(out, f->text);
		} else if (isfinite(f->value)) {
			sb_add(out, "num ");
			add_word(out, f->name);
			sb_addc(out, ' ');
			sb_add_double(out, f->value);
		} else {
			/* Same reason as for trace rows: see format_trace. */
			continue;
		}
		sb_addc(out, '\n');
	}
	for (size_t i = 0; i < r->ntraces; i++)
		format_trace(r->traces[i], out);
	sb_add(out, "end\n");
}

/* Where a session's text goes: all into a buffer (fd < 0), or to fd in
 * pieces of about SINK_CHUNK, so that saving a lab of a hundred traces
 * never holds its whole text (several times the lab's size in memory, with
 * the buffer's doublings) at once. The CRC runs over what passes. */
#define SINK_CHUNK (1 << 16)
typedef struct sink {
	strbuf *out;
	int fd;
	size_t start; /* where this session's text begins in out */
	uint32_t crc; /* of the text already written to fd */
	int failed;   /* a write to fd failed: errno says why */
} sink;


static void sink_flush(sink *k, int always)
{
	if (k->fd < 0 || k->failed || (!always && k->out->len < SINK_CHUNK))
		return;
	k->crc = (uint32_t)crc32_z(k->crc, (const Bytef *)k->out->s, k->out->len);
	if (save_write_all(k->fd, k->out->s, k->out->len))
		k->failed = 1;
	sb_clear(k->out);
}

static void emit_session(const eng_session *s, sink *k)
{
	const lab_ops *lab = s->lab;
	strbuf *out = k->out;
	uint32_t crc;

	sb_printf(out, "# benchtop session: %s, %s\n", lab->id, lab->title);
	sb_add(out, "# the format is described in benchtop-session(5)\n");
	/* A session made outside a class is a 1.1 file still, as before
	 * classes: only the rig's lines need 1.2. */
	sb_printf(out, "%s %d.%d\n", MAGIC, SESSION_FORMAT_MAJOR,
		  s->rig.class_name ? SESSION_FORMAT_MINOR : 1);
	sb_printf(out, "lab %s\n", lab->id);
	sb_printf(out, "seed %lu\n", s->seed);
	if (s->rig.class_name) {
		/* The rig, as its number and its pins: the factors follow from
		 * them (engine/rig.h), and the file does not spell them out. */
		sb_add(out, "class ");
		add_word(out, s->rig.class_name);
		sb_add(out, "\nlogin ");
		add_word(out, s->rig.login ? s->rig.login : "");
		sb_printf(out, "\nrig %s\n", s->rig.id);
		for (size_t j = 0; j < lab->nvary; j++)
			if (s->rig.pinned & (1u << j)) {
				sb_printf(out, "pin %s ", lab->vary[j].name);
				sb_add_double(out, s->rig.factor[j]);
				sb_addc(out, '\n');
			}
	}
	sb_add(out, "time ");
	add_time(out, s->tick);
	sb_addc(out, '\n');
	for (size_t i = 0; i < lab->nparams; i++) {
		strbuf v;

		sb_init(&v);
		lab_param_format(&lab->params[i], s->initial[i], &v);
		sb_printf(out, "initial %s ", lab->params[i].name);
		add_word(out, v.s);
		sb_addc(out, '\n');
		sb_free(&v);
	}
	for (size_t i = 0; i < s->nlog; i++) {
		sb_add(out, "log ");
		add_time(out, s->log[i].tick);
		sb_addc(out, ' ');
		add_command(out, s->log[i].cmd);
		sb_addc(out, '\n');
		sink_flush(k, 0);
	}
	for (size_t i = 0; i < s->nreadings; i++) {
		format_reading(s->readings[i], i + 1, out);
		sink_flush(k, 0);
	}
	/* Last, so that a file cut anywhere lacks it. */
	crc = (uint32_t)crc32_z(k->crc, (const Bytef *)out->s + k->start, out->len - k->start);
	sb_printf(out, END_KEY " crc32 %08" PRIx32 "\n", crc);
	sink_flush(k, 1);
}

void session_format(const eng_session *s, strbuf *out)
{
	sink k = { .out = out, .fd = -1, .start = out->len, .crc = 0, .failed = 0 };

	emit_session(s, &k);
}

/* ---------------------------------------------------------------- reader */

typedef struct parser {
	const char *source;
	const char *p, *end; /* the text not read yet (of in, when read from fd) */
	int fd;              /* -1: all the text is in [p, end) already */
	int eof;             /* fd has nothing more */
	strbuf in;           /* what has been read of fd and not yet parsed */
	size_t total;        /* bytes read of fd */
	long line;           /* number of the line in buf */
	strbuf buf;          /* the current line, split in place */
	char *cur;           /* the next word of buf */
	char *cause;
	eng_session *s;
	long minor;            /* of the magic line */
	uint32_t crc, crc_before; /* of the lines so far, and before this one */
	int partial;           /* this line has no newline: the text ends in it */
	int ended;             /* the end-of-session line has been read */
	int seen_seed, seen_time;
	unsigned char seen_initial[LAB_MAX_PARAMS];
	/* The rig's lines, applied at the end (a pin must follow the rig's
	 * number, which draws the factors it replaces). */
	char *class_name, *login;
	char rig_id[RIG_ID_LEN + 1];
	double pin[LAB_MAX_VARY];
	unsigned pinned;
	lab_reading *r; /* the reading being read, not yet in s */
	lab_trace *t;   /* the trace being read, not yet in r */
	size_t rows;    /* rows t still needs */
} parser;

static int fail(parser *ps, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Records the first error as SOURCE:LINE: reason; returns -1 to pass up. */
static int fail(parser *ps, const char *fmt, ...)
{
	strbuf b;
	va_list ap;

	if (ps->cause)
		return -1;
	sb_init(&b);
	sb_printf(&b, "%s:%ld: ", ps->source, ps->line);
	va_start(ap, fmt);
	sb_vprintf(&b, fmt, ap);
	va_end(ap);
	ps->cause = sb_take(&b);
	return -1;
}

/* Takes the next line into buf. 1: a line, 0: end of text, -1: error.
 * Every check on raw bytes happens here, so the rest sees only text. */
/* Reads more of the file behind what is still unparsed. A file is read a
 * piece at a time rather than whole, so opening a lab of a hundred traces
 * never holds its whole text. The size is checked as it is read, not only
 * from stat, so a file still growing cannot get past MAX_FILE. */
static int refill(parser *ps)
{
	size_t keep = (size_t)(ps->end - ps->p);
	char chunk[65536];
	ssize_t n;

	memmove(ps->in.s, ps->p, keep);
	ps->in.len = keep;
	ps->in.s[keep] = '\0';
	do
		n = read(ps->fd, chunk, sizeof chunk);
	while (n < 0 && errno == EINTR);
	if (n < 0) {
		save_fail_errno(&ps->cause, "cannot read", ps->source);
		return -1;
	}
	ps->total += (size_t)n;
	if (ps->total > (size_t)MAX_FILE) {
		ps->cause = xasprintf("%s is over %ld MiB: too big for a session file", ps->source,
				      MAX_FILE >> 20);
		return -1;
	}
	ps->eof = n == 0;
	sb_addn(&ps->in, chunk, (size_t)n);
	ps->p = ps->in.s;
	ps->end = ps->in.s + ps->in.len;
	return 0;
}

static int next_line(parser *ps)
{
	const char *nl;
	size_t n;

	/* Enough of the file for a whole line, or for knowing it is too long. */
	while (ps->fd >= 0 && !ps->eof && !memchr(ps->p, '\n', (size_t)(ps->end - ps->p)) &&
	       ps->end - ps->p <= MAX_LINE)
		if (refill(ps))
			return -1;
	if (ps->p >= ps->end)
		return 0;
	ps->line++;
	nl = memchr(ps->p, '\n', (size_t)(ps->end - ps->p));
	n = nl ? (size_t)(nl - ps->p) : (size_t)(ps->end - ps->p);
	if (n > (size_t)MAX_LINE)
		return fail(ps, "line too long (over %ld bytes): not a benchtop session file",
			    MAX_LINE);
	if (memchr(ps->p, '\0', n))
		return fail(ps, "binary data (a NUL byte): not a benchtop session file");
	sb_clear(&ps->buf);
	sb_addn(&ps->buf, ps->p, n);
	ps->p += n + (nl != NULL);
	ps->partial = nl == NULL;
	/* Tolerate a file that went through a CRLF editor. */
	if (ps->buf.len && ps->buf.s[ps->buf.len - 1] == '\r')
		ps->buf.s[--ps->buf.len] = '\0';
	/* The checksum is of the lines as read, each with its newline: the
	 * bytes the writer wrote, whatever a CRLF editor made of them. */
	ps->crc_before = ps->crc;
	ps->crc = (uint32_t)crc32_z(ps->crc, (const Bytef *)ps->buf.s, ps->buf.len);
	ps->crc = (uint32_t)crc32_z(ps->crc, (const Bytef *)"\n", 1);
	for (size_t i = 0; i < ps->buf.len; i++) {
		unsigned char c = (unsigned char)ps->buf.s[i];

		if ((c < ' ' && c != '\t') || c == 0x7f)
			return fail(ps, "control character 0x%02x in the text: "
					"not a benchtop session file", c);
	}
	ps->cur = ps->buf.s;
	return 1;
}

static void skip_blanks(char **p)
{
	while (**p == ' ' || **p == '\t')
		(*p)++;
}

/* A blank line or a whole-line comment. */
static int is_empty(const char *s)
{
	while (*s == ' ' || *s == '\t')
		s++;
	return *s == '\0' || *s == '#';
}

static int hexval(int c)
{
	if (c >= '0' && c <= '9')
		return c - '0';
	c = tolower(c);
	return c >= 'a' && c <= 'f' ? c - 'a' + 10 : -1;
}

/* Undoes add_quoted in place, from the opening quote at *p. */
static int unquote(parser *ps, char **p, char **word)
{
	char *in = *p + 1, *out = *p;

	*word = out;
	for (;;) {
		char c = *in++;

		if (c == '\0')
			return fail(ps, "unterminated quoted word");
		if (c == '"')
			break;
		if (c == '\\') {
			int hi, lo;

			switch (c = *in++) {
			case '"':
			case '\\':
				break;
			case 'n':
				c = '\n';
				break;
			case 't':
				c = '\t';
				break;
			case 'x':
				hi = hexval((unsigned char)in[0]);
				lo = hi < 0 ? -1 : hexval((unsigned char)in[1]);
				if (lo < 0 || (hi == 0 && lo == 0))
					return fail(ps, "bad \\x escape in a quoted word");
				c = (char)(hi * 16 + lo);
				in += 2;
				break;
			default:
				return fail(ps, "unknown escape '\\%c' in a quoted word", c ? c : '0');
			}
		}
		*out++ = c;
	}
	if (*in != '\0' && *in != ' ' && *in != '\t')
		return fail(ps, "a quoted word must be followed by a blank");
	*out = '\0';
	*p = in;
	return 0;
}

/* The next word of the line: 1 and *word, 0 at the end, -1 on error. */
static int next_word(parser *ps, char **word)
{
	char *p = ps->cur;

	skip_blanks(&p);
	if (*p == '\0') {
		ps->cur = p;
		return 0;
	}
	if (*p == '"') {
		if (unquote(ps, &p, word))
			return -1;
	} else {
		*word = p;
		while (*p && *p != ' ' && *p != '\t')
			p++;
		if (*p)
			*p++ = '\0';
	}
	ps->cur = p;
	if (strlen(*word) > SESSION_MAX_WORD)
		return fail(ps, "a word of %zu bytes: the most is %d", strlen(*word),
			    SESSION_MAX_WORD);
	return 1;
}

/* Splits the rest of the line into exactly n words, naming what the line
 * should look like when it does not. */
static int words(parser *ps, const char *usage, int n, char **w)
{
	char *extra;

	for (int i = 0; i < n; i++) {
		int rc = next_word(ps, &w[i]);

		if (rc < 0)
			return -1;
		if (rc == 0)
			return fail(ps, "too few words: the line is '%s'", usage);
	}
	switch (next_word(ps, &extra)) {
	case -1:
		return -1;
	case 1:
		return fail(ps, "too many words: the line is '%s'", usage);
	}
	return 0;
}

static int number(parser *ps, const char *what, const char *text, double *v)
{
	if (parse_double(text, v))
		return fail(ps, "%s must be a finite number, not '%s'", what, text);
	return 0;
}

static int time_ticks(parser *ps, const char *what, const char *text, long *tick)
{
	double v;

	if (number(ps, what, text, &v))
		return -1;
	/* A replay works through every second of it: past a day that takes
	 * too long to be worth it, and no bench lets a session get there. */
	if (v < 0 || v > (double)BENCH_MAX_S)
		return fail(ps, "%s must be from 0 to %ld s (a day: the most a session holds), not %s",
			    what, BENCH_MAX_S, text);
	*tick = lround(v * LAB_TICKS_PER_S);
	return 0;
}

static int count(parser *ps, const char *what, const char *text, size_t max, size_t *n)
{
	char *end;
	unsigned long long v;

	errno = 0;
	if (!isdigit((unsigned char)*text) || (v = strtoull(text, &end, 10), *end) ||
	    errno == ERANGE || v > max)
		return fail(ps, "%s must be a whole number up to %zu, not '%s'", what, max, text);
	*n = (size_t)v;
	return 0;
}

/* A key is a lower-case word; anything else on a line is not ours. */
static int is_key(const char *w)
{
	if (!islower((unsigned char)*w))
		return 0;
	for (; *w; w++)
		if (!islower((unsigned char)*w) && !isdigit((unsigned char)*w) && *w != '_' &&
		    *w != '-')
			return 0;
	return 1;
}

static int read_magic(parser *ps)
{
	char *key, *ver, *dot;
	long major, minor;
	int rc;

	while ((rc = next_line(ps)) == 1 && is_empty(ps->buf.s))
		;
	if (rc < 0)
		return -1;
	if (rc == 0 && ps->line == 0) {
		ps->line = 1; /* an empty file still has a first line to point at */
		return fail(ps, "empty file: not a benchtop session file");
	}
	if (rc == 0)
		return fail(ps, "only comments: not a benchtop session file");
	if (next_word(ps, &key) != 1 || strcmp(key, MAGIC) != 0) {
		free(ps->cause);
		ps->cause = NULL;
		return fail(ps, "not a benchtop session file (it would begin '%s %d.%d')", MAGIC,
			    SESSION_FORMAT_MAJOR, SESSION_FORMAT_MINOR);
	}
	if (words(ps, MAGIC " MAJOR.MINOR", 1, &ver))
		return -1;
	dot = strchr(ver, '.');
	if (dot)
		*dot = '\0';
	if (!dot || !isdigit((unsigned char)*ver) || !isdigit((unsigned char)dot[1]) ||
	    parse_long(ver, &major) || parse_long(dot + 1, &minor))
		return fail(ps, "the format version must be MAJOR.MINOR, like %d.%d",
			    SESSION_FORMAT_MAJOR, SESSION_FORMAT_MINOR);
	if (major != SESSION_FORMAT_MAJOR)
		return fail(ps, "session format %ld.%ld: this build of benchtop reads format "
				"%d.x only (it writes %d.%d)",
			    major, minor, SESSION_FORMAT_MAJOR, SESSION_FORMAT_MAJOR,
			    SESSION_FORMAT_MINOR);
	ps->minor = minor;
	return 0;
}

static int read_lab(parser *ps)
{
	const lab_ops *lab;
	char *id;

	if (ps->s)
		return fail(ps, "a second 'lab' line");
	if (words(ps, "lab ID", 1, &id))
		return -1;
	lab = lab_find(id);
	if (!lab)
		return fail(ps, "no bench called '%s' in this build", id);
	if (!lab->ready)
		return fail(ps, "the %s bench is coming, not built yet: this build cannot open "
				"its sessions",
			    id);
	ps->s = session_new(lab, 0);
	return 0;
}

static int read_seed(parser *ps)
{
	char *w;
	unsigned long v;

	if (ps->seen_seed)
		return fail(ps, "a second 'seed' line");
	if (words(ps, "seed N", 1, &w))
		return -1;
	/* The range --seed and the seed command take, so that a file's seed
	 * can be typed back (benchtop script). */
	if (parse_seed(w, &v))
		return fail(ps, "the seed must be a whole number from 0 to %ld, not '%s'",
			    ENG_SEED_MAX, w);
	ps->s->seed = v;
	ps->seen_seed = 1;
	return 0;
}

static int read_time(parser *ps)
{
	char *w;

	if (ps->seen_time)
		return fail(ps, "a second 'time' line");
	if (words(ps, "time SECONDS", 1, &w) || time_ticks(ps, "the time", w, &ps->s->tick))
		return -1;
	ps->seen_time = 1;
	return 0;
}

static int read_initial(parser *ps)
{
	const lab_ops *lab = ps->s->lab;
	char *w[2], *err = NULL;
	double v;
	int i;

	if (words(ps, "initial NAME VALUE", 2, w))
		return -1;
	i = lab_param_index(lab, w[0]);
	if (i < 0)
		return fail(ps, "the %s bench has no parameter '%s'", lab->id, w[0]);
	if (ps->seen_initial[i])
		return fail(ps, "parameter %s given twice", w[0]);
	if (lab_param_parse(&lab->params[i], w[1], &v, &err)) {
		fail(ps, "%s", err);
		free(err);
		return -1;
	}
	ps->s->initial[i] = v;
	ps->seen_initial[i] = 1;
	return 0;
}

static int read_log(parser *ps)
{
	eng_session *s = ps->s;
	char *w, *cmd, *err = NULL;
	long tick;

	if (next_word(ps, &w) != 1)
		return ps->cause ? -1 : fail(ps, "too few words: the line is 'log SECONDS COMMAND'");
	if (time_ticks(ps, "a log time", w, &tick))
		return -1;
	cmd = ps->cur;
	skip_blanks(&cmd);
	/* The writer trims commands; trim here too so a hand-edited line
	 * reads the same. */
	for (char *e = cmd + strlen(cmd); e > cmd && (e[-1] == ' ' || e[-1] == '\t');)
		*--e = '\0';
	if (!*cmd)
		return fail(ps, "a log entry with no command");
	/* A log is replayed when the file is opened or recovered, and printed
	 * as a script to run: what it holds must act on the bench alone. */
	if (bench_log_allowed(s->lab, cmd, &err)) {
		fail(ps, "log entry '%.60s': %s", cmd, err);
		free(err);
		return -1;
	}
	if (s->nlog && tick < s->log[s->nlog - 1].tick)
		return fail(ps, "log time %s is before the entry above it", w);
	if (tick > s->tick)
		return fail(ps, "log time %s is after the session's time", w);
	session_log(s, tick, cmd);
	return 0;
}

static int read_reading(parser *ps)
{
	char *w[3];
	size_t n;
	long tick;

	if (words(ps, "reading N SECONDS \"LABEL\"", 3, w) ||
	    count(ps, "the reading number", w[0], (size_t)-1, &n) ||
	    time_ticks(ps, "a reading time", w[1], &tick))
		return -1;
	if (n != ps->s->nreadings + 1)
		return fail(ps, "reading %zu where reading %zu was due", n, ps->s->nreadings + 1);
	if (tick > ps->s->tick)
		return fail(ps, "reading %zu at %s s is after the session's time", n, w[1]);
	ps->r = reading_new(tick, w[2]);
	return 0;
}

static int read_field(parser *ps, int numeric)
{
	char *w[2];
	double v;

	if (words(ps, numeric ? "num NAME NUMBER" : "word NAME TEXT", 2, w))
		return -1;
	if (reading_field(ps->r, w[0]))
		return fail(ps, "field %s given twice in reading %zu", w[0], ps->s->nreadings + 1);
	if (!numeric) {
		reading_text(ps->r, w[0], w[1]);
		return 0;
	}
	if (number(ps, w[0], w[1], &v))
		return -1;
	reading_num(ps->r, w[0], v);
	return 0;
}

static int read_trace_head(parser *ps)
{
	char *w[3], *cols[MAX_COLS];
	size_t ncols, nrows;
	int rc;

	for (int i = 0; i < 3; i++)
		if ((rc = next_word(ps, &w[i])) != 1)
			return rc < 0 ? -1 : fail(ps, "too few words: the line is "
						      "'trace NAME NCOLS NROWS COLUMN...'");
	if (count(ps, "the column count", w[1], MAX_COLS, &ncols) ||
	    count(ps, "the row count", w[2], (size_t)-1 / 2, &nrows))
		return -1;
	if (ncols == 0)
		return fail(ps, "a trace needs at least one column");
	for (size_t i = 0; i < ncols; i++)
		if ((rc = next_word(ps, &cols[i])) != 1)
			return rc < 0 ? -1 : fail(ps, "trace %s promises %zu columns but names %zu",
						  w[0], ncols, i);
	if ((rc = next_word(ps, &w[1])) != 0)
		return rc < 0 ? -1 : fail(ps, "trace %s names more than %zu columns", w[0], ncols);
	if (reading_trace(ps->r, w[0]))
		return fail(ps, "trace %s given twice in reading %zu", w[0], ps->s->nreadings + 1);
	ps->t = trace_new(w[0], ncols, (const char *const *)cols);
	ps->rows = nrows;
	return 0;
}

/* One row of the trace being read. Rows grow the trace as they come, so a
 * file that promises a billion rows costs nothing until it delivers them. */
static int read_trace_row(parser *ps)
{
	lab_trace *t = ps->t;
	double row[MAX_COLS];
	char *w;
	size_t n = 0;
	int rc;

	while ((rc = next_word(ps, &w)) == 1) {
		if (n == t->ncols)
			return fail(ps, "trace %s row %zu has more than %zu numbers", t->name,
				    t->nrows + 1, t->ncols);
		if (parse_double(w, &row[n]))
			return fail(ps, "trace %s row %zu: '%s' is not a finite number", t->name,
				    t->nrows + 1, w);
		n++;
	}
	if (rc < 0)
		return -1;
	if (n < t->ncols)
		return fail(ps, "trace %s row %zu is short: %zu numbers are due, %zu given",
			    t->name, t->nrows + 1, t->ncols, n);
	trace_push(t, row);
	if (--ps->rows == 0) {
		reading_add_trace(ps->r, t);
		ps->t = NULL;
	}
	return 0;
}

static int one_of(const char *key, const char *const *list)
{
	for (size_t i = 0; list[i]; i++)
		if (strcmp(key, list[i]) == 0)
			return 1;
	return 0;
}

static const char *const in_reading_keys[] = { "num", "word", "trace", "end", NULL };
static const char *const top_keys[] = { "seed",  "time", "initial", "log", "reading",
					"class", "login", "rig", "pin", END_KEY, NULL };

/* class NAME, login NAME, rig ID, pin NAME FACTOR (format 1.2): the rig
 * the session ran on. */
static int read_rig_line(parser *ps, const char *key)
{
	const lab_ops *lab = ps->s->lab;
	char *w[2];

	if (strcmp(key, "class") == 0 || strcmp(key, "login") == 0) {
		char **to = key[0] == 'c' ? &ps->class_name : &ps->login;

		if (*to)
			return fail(ps, "a second '%s' line", key);
		if (words(ps, key[0] == 'c' ? "class NAME" : "login NAME", 1, w))
			return -1;
		*to = xstrdup(w[0]);
		return 0;
	}
	if (strcmp(key, "rig") == 0) {
		if (ps->rig_id[0])
			return fail(ps, "a second 'rig' line");
		if (words(ps, "rig NUMBER", 1, w))
			return -1;
		if (rig_id_valid(w[0]))
			return fail(ps, "a rig number is %d hexadecimal digits (lower case), not '%.40s'",
				    RIG_ID_LEN, w[0]);
		memcpy(ps->rig_id, w[0], RIG_ID_LEN + 1);
		return 0;
	}
	{
		double v;
		int j = -1;

		if (words(ps, "pin NAME FACTOR", 2, w))
			return -1;
		for (size_t k = 0; k < lab->nvary; k++)
			if (strcmp(lab->vary[k].name, w[0]) == 0)
				j = (int)k;
		if (j < 0)
			return fail(ps, "the %s bench's rig has no value '%.40s' to pin", lab->id, w[0]);
		if (parse_double(w[1], &v) || !(v > 0 && v <= RIG_PIN_MAX))
			return fail(ps, "a pin is a factor above 0 and at most %g, not '%.40s'",
				    RIG_PIN_MAX, w[1]);
		ps->pin[j] = v;
		ps->pinned |= 1u << j;
		return 0;
	}
}

/* The end-of-session line: its checksum must be that of every line above
 * it. Without the checksum ("end-of-session" alone, for a file edited by
 * hand) it still marks the end. */
static int read_end(parser *ps)
{
	char *w[3];
	unsigned long want;
	int n = 0, rc;

	while (n < 3 && (rc = next_word(ps, &w[n])) == 1)
		n++;
	if (rc < 0)
		return -1;
	if (n == 0) {
		ps->ended = 1;
		return 0;
	}
	want = n == 2 ? strtoul(w[1], NULL, 16) : 0;
	if (n != 2 || strcmp(w[0], "crc32") != 0 || strlen(w[1]) != 8 ||
	    strspn(w[1], "0123456789abcdefABCDEF") != 8)
		return fail(ps, "the line is '" END_KEY " crc32 CHECKSUM', with 8 hexadecimal digits");
	if (want != ps->crc_before)
		return fail(ps, "the checksum is %08" PRIx32 ", not %s: the file was changed or damaged "
				"after it was written (to open a file edited by hand, leave '" END_KEY
				"' alone on its line)",
			    ps->crc_before, w[1]);
	ps->ended = 1;
	return 0;
}

/* A line outside any reading. */
static int read_top(parser *ps, const char *key)
{
	if (strcmp(key, "lab") == 0)
		return read_lab(ps);
	if (strcmp(key, MAGIC) == 0)
		return fail(ps, "a second '%s' line", MAGIC);
	if (one_of(key, in_reading_keys))
		return fail(ps, "'%s' outside a reading", key);
	if (!one_of(key, top_keys))
		return 0; /* a newer minor version's: skip it */
	if (strcmp(key, END_KEY) == 0)
		return read_end(ps);
	if (!ps->s)
		return fail(ps, "'%s' before the 'lab' line", key);
	if (strcmp(key, "seed") == 0)
		return read_seed(ps);
	if (strcmp(key, "time") == 0)
		return read_time(ps);
	if (strcmp(key, "initial") == 0)
		return read_initial(ps);
	if (strcmp(key, "class") == 0 || strcmp(key, "login") == 0 || strcmp(key, "rig") == 0 ||
	    strcmp(key, "pin") == 0)
		return read_rig_line(ps, key);
	if (!ps->seen_time)
		return fail(ps, "'%s' before the 'time' line", key);
	return strcmp(key, "log") == 0 ? read_log(ps) : read_reading(ps);
}

/* A line inside a reading. Keys that belong outside it mean the reading
 * was never closed; keys nobody knows are a newer minor version's. */
static int read_in_reading(parser *ps, const char *key)
{
	if (strcmp(key, "num") == 0)
		return read_field(ps, 1);
	if (strcmp(key, "word") == 0)
		return read_field(ps, 0);
	if (strcmp(key, "trace") == 0) {
		if (read_trace_head(ps))
			return -1;
		if (ps->rows == 0) {
			reading_add_trace(ps->r, ps->t);
			ps->t = NULL;
		}
		return 0;
	}
	if (strcmp(key, "end") == 0) {
		if (words(ps, "end", 0, NULL))
			return -1;
		session_add_reading(ps->s, ps->r);
		ps->r = NULL;
		return 0;
	}
	if (one_of(key, top_keys) || strcmp(key, "lab") == 0 || strcmp(key, MAGIC) == 0)
		return fail(ps, "reading %zu has no 'end' before this '%s' line",
			    ps->s->nreadings + 1, key);
	return 0;
}

static int read_line(parser *ps)
{
	char *key;

	if (ps->t)
		return read_trace_row(ps);
	if (ps->ended) {
		const char *p = ps->buf.s;

		while (*p == ' ' || *p == '\t')
			p++;
		return *p ? fail(ps, "text after the '" END_KEY "' line") : 0;
	}
	if (is_empty(ps->buf.s))
		return 0;
	if (next_word(ps, &key) < 0)
		return -1;
	/* Every line of a whole file ends in a newline. In an older file the
	 * cut cannot be told; from 1.1 a line the text stops in is one. */
	if (ps->partial && ps->minor >= 1 && strcmp(key, END_KEY) != 0)
		return fail(ps, "the file stops in the middle of this line: it was cut short");
	/* The likely way to get numbers here is a trace with more rows than
	 * its 'trace' line promised; say so rather than "not a key". */
	if (!is_key(key) && ps->r && key[0] && strchr("0123456789+-.", key[0]))
		return fail(ps, "a row of numbers outside a trace (does a trace above have more "
				"rows than its 'trace' line says?)");
	if (!is_key(key))
		return fail(ps, "'%s' is not a key word (keys are lower-case words)", key);
	return ps->r ? read_in_reading(ps, key) : read_top(ps, key);
}

/* What is missing once the text has run out. */
static int read_finish(parser *ps)
{
	if (ps->t)
		return fail(ps, "file ends inside reading %zu: trace %s has %zu of %zu rows",
			    ps->s->nreadings + 1, ps->t->name, ps->t->nrows,
			    ps->t->nrows + ps->rows);
	if (ps->r)
		return fail(ps, "file ends inside reading %zu (no 'end' line)",
			    ps->s->nreadings + 1);
	if (!ps->s)
		return fail(ps, "no 'lab' line");
	if (!ps->seen_seed)
		return fail(ps, "no 'seed' line");
	if (!ps->seen_time)
		return fail(ps, "no 'time' line");
	if (ps->minor >= 1 && !ps->ended)
		return fail(ps, "the file stops here without its '" END_KEY "' line: it was cut "
				"short");
	if (ps->class_name || ps->login || ps->rig_id[0] || ps->pinned) {
		if (!ps->class_name || !ps->login || !ps->rig_id[0])
			return fail(ps, "a session made in a class has all three of its 'class', "
					"'login' and 'rig' lines");
		session_set_rig(ps->s, ps->class_name, ps->login, ps->rig_id);
		for (size_t j = 0; j < ps->s->lab->nvary; j++)
			if (ps->pinned & (1u << j))
				session_pin(ps->s, j, ps->pin[j]);
	}
	session_answers_from_log(ps->s);
	return 0;
}

static eng_session *parse(parser *ps, char **cause)
{
	int rc;

	if (read_magic(ps) == 0) {
		while ((rc = next_line(ps)) == 1 && read_line(ps) == 0)
			;
		if (rc == 0)
			read_finish(ps);
	}
	sb_free(&ps->buf);
	sb_free(&ps->in);
	trace_free(ps->t);
	reading_free(ps->r);
	free(ps->class_name);
	free(ps->login);
	if (ps->cause) {
		session_free(ps->s);
		*cause = ps->cause;
		return NULL;
	}
	return ps->s;
}

eng_session *session_parse(const char *text, size_t len, const char *source, char **cause)
{
	parser ps = { .source = source, .p = text, .end = text + len, .fd = -1 };

	sb_init(&ps.buf);
	sb_init(&ps.in);
	return parse(&ps, cause);
}

/* ---------------------------------------------------------------- files */

int save_fail_errno(char **cause, const char *what, const char *path)
{
	*cause = xasprintf("%s%s%s: %s", what, *what ? " " : "", path, strerror(errno));
	return -1;
}

int save_write_all(int fd, const char *data, size_t len)
{
	while (len) {
		ssize_t n = write(fd, data, len);

		if (n < 0 && errno == EINTR)
			continue;
		if (n < 0)
			return -1;
		data += n;
		len -= (size_t)n;
	}
	return 0;
}

/* Makes the rename itself durable. Some file systems cannot sync a
 * directory (EINVAL); the data is already safe on those. */
static int sync_dir(const char *path, char **cause)
{
	const char *slash = strrchr(path, '/');
	char *dir = slash ? xasprintf("%.*s", (int)(slash - path) + (slash == path), path)
			  : xstrdup(".");
	int fd = open(dir, O_RDONLY | O_DIRECTORY), rc = 0;

	if (fd >= 0) {
		if (fsync(fd) && errno != EINVAL)
			rc = save_fail_errno(cause, "cannot sync directory", dir);
		close(fd);
	}
	free(dir);
	return rc;
}

/* What kind of thing a non-regular file is, for messages. */
static const char *kind_of(mode_t mode)
{
	if (S_ISDIR(mode))
		return "a directory";
	if (S_ISLNK(mode))
		return "a symbolic link";
	if (S_ISFIFO(mode))
		return "a FIFO (named pipe), not a file";
	if (S_ISCHR(mode) || S_ISBLK(mode))
		return "a device, not a file";
	if (S_ISSOCK(mode))
		return "a socket, not a file";
	return "not a regular file";
}

/* Whether a save may put a file at path, and what is there now. A save
 * replaces path by renaming a new file onto it, which would replace a
 * symbolic link itself (not the file it names), turn a FIFO or a device
 * such as /dev/null into a plain file, or fail on a directory: all of
 * these are refused, with what to do instead. 0, with *have set when a
 * regular file is there (its status in *st), or -1 and *cause. */
static int check_target(const char *path, struct stat *st, int *have, char **cause)
{
	*have = 0;
	if (lstat(path, st) != 0)
		return errno == ENOENT ? 0 : save_fail_errno(cause, "cannot save", path);
	if (S_ISLNK(st->st_mode)) {
		char to[PATH_MAX];
		ssize_t n = readlink(path, to, sizeof to - 1);

		to[n > 0 ? n : 0] = '\0';
		*cause = xasprintf("cannot save %s: it is a symbolic link%s%s; save to the file it "
				   "names, or to another name",
				   path, n > 0 ? " to " : "", to);
		return -1;
	}
	if (!S_ISREG(st->st_mode)) {
		*cause = xasprintf("cannot save %s: it is %s", path, kind_of(st->st_mode));
		return -1;
	}
	/* Rename needs only the directory to be writable; a file its owner
	 * made read-only is meant to stay as it is (root included). */
	if (!(st->st_mode & S_IWUSR)) {
		*cause = xasprintf("cannot save %s: it is read-only (chmod u+w it to replace it)", path);
		return -1;
	}
	*have = 1;
	return 0;
}

/* Creates a new temporary file next to path: O_EXCL, so an existing name
 * (a symbolic link planted there included) is never opened. Its name is
 * path.tmp-XXXXXX; *tmp gets it (caller frees). */
static int open_temp(const char *path, mode_t mode, char **tmp)
{
	struct timespec ts;
	uint64_t seed;

	clock_gettime(CLOCK_REALTIME, &ts);
	/* Two threads or processes saving at one instant get different names
	 * from the pid and the stack address; a clash only costs a retry. */
	seed = (uint64_t)ts.tv_nsec ^ ((uint64_t)getpid() << 32) ^ (uint64_t)(uintptr_t)&ts;
	for (int i = 0; i < 100; i++) {
		int fd;

		seed = seed * 6364136223846793005u + 1442695040888963407u;
		*tmp = xasprintf("%s.tmp-%06lx", path, (unsigned long)(seed >> 40) & 0xffffff);
		fd = open(*tmp, O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, mode);
		if (fd >= 0)
			return fd;
		free(*tmp);
		*tmp = NULL;
		if (errno != EEXIST)
			return -1;
	}
	errno = EEXIST;
	return -1;
}

/* Signals are held back from creating the temporary file until it is
 * renamed or removed, so none can end the process with the temporary left
 * behind: one that comes meanwhile takes effect when the save is done.
 * Faults are not held back (blocking them is undefined). SIGXFSZ, held,
 * leaves write to fail with EFBIG, and is then dropped: a clean failure. */
static void hold_signals(sigset_t *old)
{
	sigset_t all;

	sigfillset(&all);
	sigdelset(&all, SIGSEGV);
	sigdelset(&all, SIGBUS);
	sigdelset(&all, SIGFPE);
	sigdelset(&all, SIGILL);
	sigdelset(&all, SIGABRT);
	sigdelset(&all, SIGTRAP);
	pthread_sigmask(SIG_BLOCK, &all, old);
}

static void drop_signal(int sig)
{
	sigset_t one;
	struct timespec now = { 0, 0 };

	sigemptyset(&one);
	sigaddset(&one, sig);
	while (sigtimedwait(&one, NULL, &now) == sig)
		;
}

/* Writes the file's content to fd: 0, or -1 with errno set. */
typedef int save_fn(int fd, const void *ctx);

/* The temporary file beside path, filled by fill, synced and renamed over
 * path: a reader sees the old file or the new one, never part of either. */
static int save_with(const char *path, save_fn *fill, const void *ctx, char **cause)
{
	struct stat st;
	sigset_t old;
	char *tmp = NULL;
	int have, fd, rc = -1;
	/* A new file gets 0666 less the umask, as from any editor; one that
	 * replaces a file never gets more access than that file had, so a
	 * session made private stays private. */
	mode_t mode = 0666;

	if (check_target(path, &st, &have, cause))
		return -1;
	if (have)
		mode &= st.st_mode & 0777;
	hold_signals(&old);
	fd = open_temp(path, mode, &tmp);
	if (fd < 0) {
		save_fail_errno(cause, "cannot save", path);
		goto out;
	}
	if (fill(fd, ctx) || fsync(fd)) {
		int err = errno;

		save_fail_errno(cause, "cannot save", path);
		close(fd);
		/* Past the file-size limit, write fails with EFBIG and also
		 * raises SIGXFSZ, which would end the process as the mask is
		 * restored and lose the session: the error says it all. */
		if (err == EFBIG)
			drop_signal(SIGXFSZ);
		goto out;
	}
	if (close(fd) || rename(tmp, path)) {
		save_fail_errno(cause, "cannot save", path);
		goto out;
	}
	free(tmp);
	tmp = NULL;
	rc = 0;
out:
	if (tmp) {
		unlink(tmp);
		free(tmp);
	}
	pthread_sigmask(SIG_SETMASK, &old, NULL);
	return rc ? rc : sync_dir(path, cause);
}

typedef struct bytes {
	const char *data;
	size_t len;
} bytes;

static int fill_bytes(int fd, const void *ctx)
{
	const bytes *b = ctx;

	return save_write_all(fd, b->data, b->len);
}

int save_atomic(const char *path, const char *data, size_t len, char **cause)
{
	bytes b = { data, len };

	return save_with(path, fill_bytes, &b, cause);
}

static int fill_session(int fd, const void *ctx)
{
	strbuf chunk;
	sink k = { .out = &chunk, .fd = fd, .start = 0, .crc = 0, .failed = 0 };
	int err;

	sb_init(&chunk);
	emit_session(ctx, &k);
	err = errno;
	sb_free(&chunk);
	errno = err;
	return k.failed ? -1 : 0;
}

/* Streams the text to the file rather than formatting it whole first. */
int session_save(const eng_session *s, const char *path, char **cause)
{
	return save_with(path, fill_session, s, cause);
}

/* Opens path for reading only when it is a regular file (session_file.h). A FIFO would
 * block the open (and the read) until something writes to it, a device
 * such as /dev/zero or /dev/tty would be read without end: both are
 * refused. The open itself is O_NONBLOCK so that it cannot wait on a
 * FIFO put there after the stat; fstat then decides on what was opened. */
int open_regular_file(const char *path, char **cause)
{
	struct stat st;
	int fd, flags;

	if (stat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
		*cause = xasprintf("cannot open %s: it is %s", path, kind_of(st.st_mode));
		return -1;
	}
	fd = open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC);
	if (fd < 0)
		return save_fail_errno(cause, "cannot open", path);
	if (fstat(fd, &st) != 0) {
		save_fail_errno(cause, "cannot open", path);
		close(fd);
		return -1;
	}
	if (!S_ISREG(st.st_mode)) {
		*cause = xasprintf("cannot open %s: it is %s", path, kind_of(st.st_mode));
		close(fd);
		return -1;
	}
	flags = fcntl(fd, F_GETFL);
	if (flags >= 0)
		fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
	return fd;
}

eng_session *session_load(const char *path, char **cause)
{
	int fd = open_regular_file(path, cause);
	struct stat st;
	parser ps = { .source = path, .fd = fd };
	eng_session *s;

	if (fd < 0)
		return NULL;
	if (fstat(fd, &st) == 0 && st.st_size > MAX_FILE) {
		close(fd);
		*cause = xasprintf("%s is over %ld MiB: too big for a session file", path,
				   MAX_FILE >> 20);
		return NULL;
	}
	sb_init(&ps.buf);
	sb_init(&ps.in);
	ps.p = ps.end = ps.in.s;
	s = parse(&ps, cause);
	close(fd);
	return s;
}
