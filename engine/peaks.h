/*
 * engine/peaks.h - the `peaks` command: the peaks of a recorded trace as a
 * student reads them off it with a rule, through the bench's peaks hook
 * (lab.h), so that the screen, the shell and a script list the same table.
 */
#ifndef ENG_PEAKS_H
#define ENG_PEAKS_H

#include "bench.h"

/* peaks [N]: the table for reading N (as `readings` numbers them, from 1),
 * or for the latest reading with a trace. bench_cmds[] runs it. */
int bench_cmd_peaks(const bench_call *c);

#endif
