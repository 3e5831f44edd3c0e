/*
 * tests/unit/test_tui_canvas.c - the instruments' faces every bench shares
 * (tui/canvas.h), drawn into a canvas in ASCII and read back cell by cell.
 * The rows wanted are written here from the faces' geometry: a rim, "0",
 * a ruler of ten divisions, a space, the full-scale figure, the pointer's
 * tip under the scale at value / full scale of its length, its pivot on
 * the bottom rim under the middle, and a stop just past the end, against
 * which anything past full scale pins it; a display's legend over its
 * bracketed digits and unit.
 */
#include <math.h>
#include <string.h>

#include "../tui/canvas.h"
#include "check.h"

static canvas cv;

/* A switched-range voltmeter and a fixed-scale wattmeter, as a bench's
 * readouts describe them, and a display of five digits. */
static const lab_readout volts = { "meter", "V", "%.4g", "a voltmeter", LAB_FACE_POINTER, 0, NULL };
static const lab_readout watts = {
	"watts", "W", "%.0f", "a wattmeter", LAB_FACE_POINTER, 500, "W ="
};
static const lab_readout tacho = { "speed",         "rev/min", "%.0f",      "a tachometer",
				   LAB_FACE_DIGITS, 99999,     "tachometer" };

static void fresh(void)
{
	canvas_place(&cv, 0, 0, CANVAS_H, 60);
	canvas_clear(&cv);
}

/* Row r of the canvas as text, trailing blanks dropped. */
static const char *row(int r)
{
	static char buf[CANVAS_MAX_W * 4 + 1];
	size_t n = 0;

	for (int c = 0; c < cv.dw; c++) {
		char ch[2];
		const char *t = canvas_code_text(&cv, cv.now[r][c] & 0xff, ch);

		memcpy(buf + n, t, strlen(t));
		n += strlen(t);
	}
	while (n && buf[n - 1] == ' ')
		n--;
	buf[n] = '\0';
	return buf;
}

static int rows_are(const char *const want[4])
{
	int ok = 1;

	for (int r = 0; r < 4; r++)
		if (strcmp(row(r), want[r])) {
			printf("    row %d: got  '%s'\n           want '%s'\n", r, row(r), want[r]);
			ok = 0;
		}
	return ok;
}

static void test_pointer(void)
{
	/* 17 columns: one column a division, the pointer's tip at column
	 * 2 + 10 f, the pivot at 7, the stop peg at 14 */
	static const char *const at_37[4] = {
		"+- range 1 V ---+",
		"|0|''''+''''| 10|",
		"|     |       ] |",
		"+------o--------+",
	};
	static const char *const at_0[4] = {
		"+- range 1 V ---+",
		"|0|''''+''''| 10|",
		"| \\           ] |",
		"+------o--------+",
	};
	static const char *const at_fs[4] = {
		"+- range 1 V ---+",
		"|0|''''+''''| 10|",
		"|           / ] |",
		"+------o--------+",
	};
	static const char *const past[4] = {
		"+- range 1 V ---+",
		"|0|''''+''''| 10|",
		"|            /] |",
		"+------o--------+",
	};
	static const char *const bent[4] = {
		"+- range 1 V ---+",
		"|0|''''+''''| 10|",
		"|       /~~~~~] |",
		"+------o--------+",
	};

	check(
	    canvas_face_width(&volts, 17) == 17 && canvas_face_width(&volts, 26) == 17 &&
		canvas_face_width(&volts, 31) == 27,
	    "a switched meter takes whole divisions: 17 columns in 17 or 26, 27 in 31 (%d, %d, %d)",
	    canvas_face_width(&volts, 17), canvas_face_width(&volts, 26),
	    canvas_face_width(&volts, 31));
	fresh();
	canvas_face(&cv, 0, 0, 17, 0, &volts, 0.37, 1);
	check(rows_are(at_37), "0.37 V on the 1 V range: the tip 4 divisions along, upright");
	fresh();
	canvas_face(&cv, 0, 0, 17, 0, &volts, 0, 1);
	check(rows_are(at_0), "0 V: the tip at the scale's start, leaning left");
	fresh();
	canvas_face(&cv, 0, 0, 17, 0, &volts, 1, 1);
	check(rows_are(at_fs), "1 V, full scale: the tip at the scale's end, leaning right");
	fresh();
	canvas_face(&cv, 0, 0, 17, 0, &volts, 1.01, 1);
	check(rows_are(past), "1.01 V, past full scale: against the stop");
	fresh();
	canvas_face(&cv, 0, 0, 17, 0, &volts, NAN, 1);
	check(rows_are(bent), "no reading (not finite): the pointer lies bent over to the stop");
}

static void test_ranges(void)
{
	static const struct {
		double fs;
		const char *rim, *figure;
	} ranges[] = {
		{ 0.003, "+- range 3 mV --+", "|0|''''+''''| 3 |" },
		{ 0.01, "+- range 10 mV -+", "|0|''''+''''| 10|" },
		/* too long for the rim with "range": the range alone */
		{ 0.3, "+- 300 mV ------+", "|0|''''+''''| 3 |" },
		{ 30, "+- range 30 V --+", "|0|''''+''''| 3 |" },
	};

	for (size_t i = 0; i < sizeof ranges / sizeof ranges[0]; i++) {
		fresh();
		canvas_face(&cv, 0, 0, 17, 0, &volts, 0, ranges[i].fs);
		check(strcmp(row(0), ranges[i].rim) == 0, "range %g V: the rim says '%s' (%s)",
		      ranges[i].fs, ranges[i].rim, row(0));
		check(strcmp(row(1), ranges[i].figure) == 0, "and the scale reads to '%s' (%s)",
		      ranges[i].figure, row(1));
	}
}

static void test_fixed(void)
{
	/* 18 columns with the leads in at column 3: the reading on the rim
	 * after them, in as many digits as the full scale; the pivot at 7,
	 * the stop peg at 14 */
	static const char *const at_304[4] = {
		"+--+ W = 304 W --+",
		"|0|''''+''''| 500|",
		"|       |     ]  |",
		"+------o---------+",
	};
	static const char *const at_0[4] = {
		"+--+ W =   0 W --+",
		"|0|''''+''''| 500|",
		"| \\           ]  |",
		"+------o---------+",
	};
	static const char *const wide[4] = {
		"+--+ W = 250 W ------------+",
		"|0|-'-'-'-'-+-'-'-'-'-| 500|",
		"|           |           ]  |",
		"+-----------o--------------+",
	};

	check(canvas_face_width(&watts, 18) == 18 && canvas_face_width(&watts, 28) == 28,
	      "a 0-500 W meter is 18 columns with single divisions, 28 with double (%d, %d)",
	      canvas_face_width(&watts, 18), canvas_face_width(&watts, 28));
	fresh();
	canvas_face(&cv, 0, 0, 18, 3, &watts, 304, 0);
	check(rows_are(at_304),
	      "304 W: the reading on the rim, the tip 6 divisions along, upright");
	fresh();
	canvas_face(&cv, 0, 0, 18, 3, &watts, -2, 0);
	check(rows_are(at_0), "a reading below zero shows 0, the tip at the start");
	fresh();
	canvas_face(&cv, 0, 0, 28, 3, &watts, 250, 0);
	check(rows_are(wide), "250 W on the wide face: the tip upright at the middle");
}

static void test_digits(void)
{
	static const struct {
		double v;
		const char *shows;
	} cases[] = {
		{ 700, "[  700]rev/min" },
		{ 1812.6, "[ 1813]rev/min" },
		{ -0.2, "[    0]rev/min" },
		{ NAN, "[  OFF]rev/min" },
	};

	check(canvas_face_width(&tacho, 40) == 14, "a five-digit display takes 14 columns (%d)",
	      canvas_face_width(&tacho, 40));
	for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		fresh();
		canvas_face(&cv, 0, 3, 17, 0, &tacho, cases[i].v, 0);
		check(strcmp(row(0), "   tachometer") == 0 && strncmp(row(1), "   ", 3) == 0 &&
			  strcmp(row(1) + 3, cases[i].shows) == 0,
		      "%g on the display: its legend over '%s' (%s)", cases[i].v, cases[i].shows,
		      row(1));
	}
}

int main(void)
{
	test_pointer();
	test_ranges();
	test_fixed();
	test_digits();
	return check_done();
}
