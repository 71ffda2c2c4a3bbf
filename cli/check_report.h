/* check_report.h - the rules and the rules check as the commands show them
 * (implemented in cli/cmd_check.c). The text of a report is the entry
 * pipeline's (tow_check_report_text), as its JSON is (tow_entry_json), so
 * every command says the same thing the same way. */
#ifndef TOW_CHECK_REPORT_H
#define TOW_CHECK_REPORT_H

#include <jansson.h>
#include <stdio.h>

#include "tow_rules.h"

/* tow_rules_load (--rules FILE, or the default rules file when path is NULL)
 * with its errors printed to stderr, prefixed with prog. Returns 0 or -1. */
int tow_cli_load_rules(const char *prog, const char *path, tow_rules *out);

/* tow_check_report_text, for the commands that print a report. */
void tow_cli_print_report(FILE *out, const tow_check_report *r, int detailed);

#endif
