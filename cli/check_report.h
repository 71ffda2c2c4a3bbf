/* check_report.h - how `tow check` and `tow submit` show a rules check
 * (implemented in cli/cmd_check.c). The checker itself (constraints/)
 * prints nothing; this is the one place that turns a report into text (the
 * JSON is the entry pipeline's, tow_entry_json), so both commands say the
 * same thing the same way. */
#ifndef TOW_CHECK_REPORT_H
#define TOW_CHECK_REPORT_H

#include <jansson.h>
#include <stdio.h>

#include "tow_rules.h"

/* tow_rules_load (--rules FILE, or the default rules file when path is NULL)
 * with its errors printed to stderr, prefixed with prog. Returns 0 or -1. */
int tow_cli_load_rules(const char *prog, const char *path, tow_rules *out);

/* The report as text: the verdict line, each violation and warning as
 * "file:line: message", then (when detailed) every rule and the derived values. */
void tow_cli_print_report(FILE *out, const tow_check_report *r, int detailed);

#endif
