/*
 * tests/unit/test_forklift_params.c - the forklift bench's parameter table
 * is sound and is what its reference says: every default in its range,
 * the contract's names in the contract's order with its units, the six
 * the fit moves starting at their bounds' geometric middles, the
 * reconstructed I_B and A agreeing with the legible masses, and every row
 * of labs/forklift.md, "Defaults" (name, unit, range, default) equal to
 * the table's, read the way tests/cli/references.sh reads it once the
 * bench is built. Run from the repository's top, as make test does.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../labs/forklift.h"
#include "check.h"
#include "read_file.h"

#define REFERENCE "labs/forklift.md"

/* The contract's names and units, in its order (issue 12, "Contract"):
 * the units the contract gives, and SI for the geometry and masses. */
static const struct {
	const char *name, *unit;
} contract[] = {
	{ "k1", "N/m" },     { "k2", "N/m" },   { "k3", "N/m" }, { "c1", "N*s/m" },
	{ "c2", "N*s/m" },   { "c3", "N*s/m" }, { "model", "" }, { "elements", "" },
	{ "m", "kg" },       { "m1", "kg" },    { "m2", "kg" },  { "IC", "kg*m^2" },
	{ "IB", "kg*m^2" },  { "l1", "m" },     { "l2", "m" },   { "l3", "m" },
	{ "l6", "m" },       { "h3", "m" },     { "h4", "m" },   { "L", "m" },
	{ "alpha", "deg" },  { "beta", "deg" }, { "BC", "m" },   { "E", "Pa" },
	{ "rho", "kg/m^3" }, { "A", "m^2" },    { "Iy", "m^4" }, { "zd", "m" },
	{ "I2", "kg*m^2" },  { "noise", "" },   { "ideal", "" },
};

static const lab_param *P = forklift_params;

static void test_contract(void)
{
	size_t n = sizeof contract / sizeof contract[0];
	int names = 1, units = 1;

	check(n == FORKLIFT_NPARAMS, "the contract's %zu parameters, the table's %d", n,
	      FORKLIFT_NPARAMS);
	for (size_t i = 0; i < n && i < FORKLIFT_NPARAMS; i++) {
		if (!P[i].name || strcmp(P[i].name, contract[i].name) != 0) {
			names = 0;
			printf("  parameter %zu: %s, the contract's %s\n", i,
			       P[i].name ? P[i].name : "(none)", contract[i].name);
		}
		if (!P[i].unit || strcmp(P[i].unit, contract[i].unit) != 0) {
			units = 0;
			printf("  %s: unit '%s', want '%s'\n", contract[i].name,
			       P[i].unit ? P[i].unit : "(none)", contract[i].unit);
		}
	}
	check(names, "the contract's names in the contract's order");
	check(units, "each parameter in the contract's unit");
}

static void test_sound(void)
{
	int ranges = 1, inside = 1, unique = 1, helped = 1, positive = 1;

	for (size_t i = 0; i < FORKLIFT_NPARAMS; i++) {
		const lab_param *p = &P[i];

		if (!(p->min < p->max)) {
			ranges = 0;
			printf("  %s: min %g, max %g\n", p->name, p->min, p->max);
		}
		if (!(p->def >= p->min && p->def <= p->max)) {
			inside = 0;
			printf("  %s: default %g outside %g..%g\n", p->name, p->def, p->min,
			       p->max);
		}
		/* the screen shows the help on one line beside the value */
		helped &= p->help && *p->help && strlen(p->help) <= 80;
		/* every real parameter of the truck is a size, a mass or a
		 * stiffness: none may reach 0 */
		if (p->kind == LAB_REAL && !(p->min > 0)) {
			positive = 0;
			printf("  %s: min %g, not positive\n", p->name, p->min);
		}
		for (size_t j = 0; j < i; j++)
			unique &= strcmp(p->name, P[j].name) != 0;
	}
	check(ranges, "every range has min < max");
	check(inside, "every default inside its range");
	check(unique, "no two parameters share a name");
	check(helped, "every parameter has a help of at most 80 characters");
	check(positive, "every real parameter's range is positive");
	check(P[FORKLIFT_H4].max < P[FORKLIFT_L].min,
	      "h4 at most %g m stays below the shortest mast, %g m", P[FORKLIFT_H4].max,
	      P[FORKLIFT_L].min);
}

static void test_kinds(void)
{
	const lab_param *mo = &P[FORKLIFT_MODEL], *el = &P[FORKLIFT_ELEMENTS];

	check(mo->kind == LAB_CHOICE && mo->choices && mo->choices[0] && mo->choices[1] &&
		  !mo->choices[2] && strcmp(mo->choices[FORKLIFT_RIGID], "rigid") == 0 &&
		  strcmp(mo->choices[FORKLIFT_FE], "fe") == 0 && mo->min == 0 && mo->max == 1,
	      "model is a choice of rigid and fe, in enum forklift_model's order");
	check(el->kind == LAB_REAL && el->min == 2 && el->max == 200 && el->def == 30,
	      "elements 2 to 200, default 30 (the seed's N)");
	check(P[FORKLIFT_NOISE].kind == LAB_SWITCH && P[FORKLIFT_NOISE].def == 1,
	      "noise a switch, on by default");
	check(P[FORKLIFT_IDEAL].kind == LAB_SWITCH && P[FORKLIFT_IDEAL].def == 0,
	      "ideal a switch, off by default");
}

/* The six the fit moves start at sqrt(min max) to three figures: within
 * half a unit of the third figure, 0.5 % at most. */
static void test_starts(void)
{
	static const int six[] = { FORKLIFT_K1, FORKLIFT_K2, FORKLIFT_K3,
				   FORKLIFT_C1, FORKLIFT_C2, FORKLIFT_C3 };

	for (size_t i = 0; i < 6; i++) {
		const lab_param *p = &P[six[i]];

		check_rel(p->def, sqrt(p->min * p->max), 5e-3,
			  "%s starts at its bounds' geometric middle", p->name);
	}
	/* the bounds of the reference (labs/forklift.md, "Defaults") */
	check(P[FORKLIFT_K1].min == 0.5e6 && P[FORKLIFT_K1].max == 10e6 &&
		  P[FORKLIFT_K2].min == 0.5e6 && P[FORKLIFT_K2].max == 10e6 &&
		  P[FORKLIFT_K3].min == 1e6 && P[FORKLIFT_K3].max == 20e6,
	      "k1, k2 within 0.5e6..10e6 N/m, k3 within 1e6..20e6 N/m");
	check(P[FORKLIFT_C1].min == 500 && P[FORKLIFT_C1].max == 10e3 &&
		  P[FORKLIFT_C2].min == 500 && P[FORKLIFT_C2].max == 10e3 &&
		  P[FORKLIFT_C3].min == 2e3 && P[FORKLIFT_C3].max == 2e5,
	      "c1, c2 within 500..10e3 N*s/m, c3 within 2e3..2e5 N*s/m");
}

/* The reconstructions that rest on the legible masses. */
static void test_recon(void)
{
	double m1 = P[FORKLIFT_M1].def, m2 = P[FORKLIFT_M2].def, L = P[FORKLIFT_L].def;
	double l6 = P[FORKLIFT_L6].def, I2 = P[FORKLIFT_I2].def;
	double ib = m1 * L * L / 3 + m2 * L * L + I2 + m2 * l6 * l6;

	/* a uniform beam about its end, the tip mass at L and its own
	 * inertia with its offset l6 */
	check_rel(P[FORKLIFT_IB].def, ib, 1e-12, "IB is the rigid mast and load's about B");
	/* between the parallel-axis bound and the most the masses allow */
	check(P[FORKLIFT_IB].def >= (m1 + m2) * pow(P[FORKLIFT_BC].def, 2) &&
		  P[FORKLIFT_IB].def <= (m1 + m2) * (L * L + l6 * l6) + I2,
	      "IB between m_M BC^2 and (m1 + m2)(L^2 + l6^2) + I2");
	check_rel(P[FORKLIFT_A].def, m1 / (P[FORKLIFT_RHO].def * L), 5e-3,
		  "A is m1 / (rho L) to three figures");
}

/* The cells of the "## Defaults" table's rows that start with a `name`,
 * trimmed, backticks gone: cell[r][c], c = name, unit, range, default. */
#define MAXROWS 64
#define MAXCELL 128
static char cell[MAXROWS][4][MAXCELL];

static int defaults_rows(const char *md)
{
	const char *line = md;
	int in_sec = 0, rows = 0;

	while (*line) {
		const char *end = strchr(line, '\n');
		size_t len = end ? (size_t)(end - line) : strlen(line);

		if (len >= 3 && strncmp(line, "## ", 3) == 0)
			in_sec =
			    len == strlen("## Defaults") && strncmp(line, "## Defaults", len) == 0;
		else if (in_sec && line[0] == '|') {
			const char *q = line + 1;
			int c = 0;

			while (q < line + len && (*q == ' ' || *q == '\t'))
				q++;
			if (*q == '`' && rows < MAXROWS) {
				q = line + 1;
				while (c < 4 && q < line + len) {
					const char *bar = memchr(q, '|', (size_t)(line + len - q));
					size_t k = 0;

					if (!bar)
						break;
					for (const char *s = q; s < bar && k + 1 < MAXCELL; s++)
						if (*s != '`')
							cell[rows][c][k++] = *s;
					cell[rows][c][k] = '\0';
					/* trim */
					while (k > 0 && (cell[rows][c][k - 1] == ' ' ||
							 cell[rows][c][k - 1] == '\t'))
						cell[rows][c][--k] = '\0';
					k = strspn(cell[rows][c], " \t");
					memmove(cell[rows][c], cell[rows][c] + k,
						strlen(cell[rows][c] + k) + 1);
					c++;
					q = bar + 1;
				}
				rows++;
			}
		}
		line += len + (end ? 1 : 0);
	}
	return rows;
}

/* a number the whole of s, as awk's isnum in tests/cli/references.sh */
static int number(const char *s, double *v)
{
	char *end;

	*v = strtod(s, &end);
	return *s && end != s && *end == '\0';
}

static void test_reference(void)
{
	char *md = slurp(REFERENCE);
	int rows, same = 1;

	if (!check(md != NULL, "%s opens (the test runs from the repository's top)", REFERENCE))
		return;
	rows = defaults_rows(md);
	check(rows == FORKLIFT_NPARAMS, "%s, \"Defaults\" has %d rows, the table %d parameters",
	      REFERENCE, rows, FORKLIFT_NPARAMS);
	for (int i = 0; i < rows && i < FORKLIFT_NPARAMS; i++) {
		const lab_param *p = &P[i];
		const char *name = cell[i][0], *unit = cell[i][1], *range = cell[i][2],
			   *def = cell[i][3];
		char want[MAXCELL] = "";
		double lo, hi, d;
		int ok = strcmp(name, p->name) == 0 && strcmp(unit, *p->unit ? p->unit : "-") == 0;

		if (p->kind == LAB_CHOICE) {
			for (size_t k = 0; p->choices[k]; k++)
				snprintf(want + strlen(want), sizeof want - strlen(want), "%s%s",
					 k ? ", " : "", p->choices[k]);
			ok = ok && strcmp(range, want) == 0 &&
			     strcmp(def, p->choices[(size_t)p->def]) == 0;
		} else if (p->kind == LAB_SWITCH) {
			ok = ok && strcmp(range, "0, 1") == 0 && number(def, &d) && d == p->def;
		} else {
			const char *dots = strstr(range, "..");
			char a[MAXCELL];

			ok = ok && dots && (size_t)(dots - range) < sizeof a;
			if (ok) {
				memcpy(a, range, (size_t)(dots - range));
				a[dots - range] = '\0';
				ok = number(a, &lo) && number(dots + 2, &hi) && lo == p->min &&
				     hi == p->max && number(def, &d) && d == p->def;
			}
		}
		if (!ok) {
			same = 0;
			printf("  row %d: %s | %s | %s | %s; the table: %s %s %g..%g %g\n", i + 1,
			       name, unit, range, def, p->name, *p->unit ? p->unit : "-", p->min,
			       p->max, p->def);
		}
	}
	check(same, "every row of %s, \"Defaults\" is the table's name, unit, range and default",
	      REFERENCE);
	/* the headings tests/cli/references.sh asks of a built bench's */
	{
		static const char *const heads[] = {
			"Apparatus",           "Model",     "Defaults", "Constants",
			"Beyond the textbook", "Procedure", "Analysis", "Decisions"
		};
		int all = 1;

		for (size_t k = 0; k < sizeof heads / sizeof heads[0]; k++) {
			char h[64];
			const char *at;

			snprintf(h, sizeof h, "## %s\n", heads[k]);
			at = strstr(md, h);
			/* at a line's start */
			if (!at || (at != md && at[-1] != '\n')) {
				all = 0;
				printf("  no heading \"## %s\"\n", heads[k]);
			}
		}
		check(all, "%s has the reference's eight headings", REFERENCE);
	}
	free(md);
}

int main(void)
{
	test_contract();
	test_sound();
	test_kinds();
	test_starts();
	test_recon();
	test_reference();
	return check_done();
}
