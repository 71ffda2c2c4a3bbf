/* report_internal.h - shared by report.c and report_html.c (not public). */
#ifndef TOW_REPORT_INTERNAL_H
#define TOW_REPORT_INTERNAL_H

#include "tow_bracket.h"

#include <jansson.h>
#include <stddef.h>

/* A growing NUL-terminated string; after a failed allocation every call is a
 * no-op and sbuf_finish returns NULL, so writers check once at the end. */
typedef struct {
    char *data;                 /* the text (owned until sbuf_finish) */
    size_t len;                 /* bytes used, without the NUL */
    size_t cap;                 /* bytes allocated */
    int failed;                 /* 1 after an allocation failure */
} sbuf;

void sbuf_add(sbuf *b, const char *s, size_t n);
void sbuf_puts(sbuf *b, const char *s);
void sbuf_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
char *sbuf_finish(sbuf *b);     /* the text (caller frees) or NULL after a failure */

json_t *jstr(const char *s);    /* string from untrusted bytes (cleaned to UTF-8) */
json_t *jnum(double v);         /* number, null when not finite */

/* The results.json object of one match. */
json_t *report_match_json(const tow_bracket_report *rep, const tow_bracket_match *m);

#endif
