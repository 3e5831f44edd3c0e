/*
 * saves/export.h - a session's readings and traces as CSV files with a
 * header row, for spreadsheets and plotting programs.
 */
#ifndef SAVE_EXPORT_H
#define SAVE_EXPORT_H

#include "../engine/session.h"
#include "../engine/util.h"

/* Writes DIR/readings.csv (one row a reading, a column per field name) and
 * DIR/reading-N-TRACE.csv for each trace. Names the files written in out. */
int export_csv(const eng_session *s, const char *dir, strbuf *out, char **cause);

#endif
