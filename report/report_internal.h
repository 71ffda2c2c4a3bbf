/* report_internal.h - shared by report.c and report_html.c (not public). */
#ifndef TOW_REPORT_INTERNAL_H
#define TOW_REPORT_INTERNAL_H

#include "tow_report.h"
#include "tow_util.h"

#include <jansson.h>
#include <stddef.h>

json_t *jstr(const char *s);    /* string from untrusted bytes (cleaned to UTF-8) */
json_t *jnum(double v);         /* number, null when not finite */

/* The results.json object of one match. */
json_t *report_match_json(const tow_report *rep, const tow_bracket_match *m);

#endif
