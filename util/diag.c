/* diag.c - the diagnostics list (see tow_diag.h). */
#include "tow_diag.h"
#include "tow_util.h"

#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

static char *dup_or_null(const char *s)
{
    if (!s)
        return NULL;
    size_t n = strlen(s) + 1;
    char *d = malloc(n);
    if (d)
        memcpy(d, s, n);
    return d;
}

void tow_diag_add(tow_diag_list *list, tow_diag_level level, const char *file,
                  int line, const char *fmt, ...)
{
    if (!list)
        return;
    if (list->count == list->capacity) {
        int cap = list->capacity ? 2 * list->capacity : 8;
        tow_diag *items = realloc(list->items, (size_t)cap * sizeof *items);
        if (!items)
            return; /* out of memory: the diagnostic is dropped, never a crash */
        list->items = items;
        list->capacity = cap;
    }
    char buf[1024];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    tow_diag *d = &list->items[list->count++];
    d->level = level;
    d->file = dup_or_null(file);
    d->line = line;
    d->message = dup_or_null(buf);
    if (level == TOW_DIAG_ERROR)
        list->error_count++;
}

void tow_diag_print(const tow_diag_list *list, FILE *out)
{
    /* Files and messages quote names a user chose: each line is cleaned. */
    for (int i = 0; list && i < list->count; i++) {
        const tow_diag *d = &list->items[i];
        const char *what = d->level == TOW_DIAG_ERROR ? "error" : "warning";
        if (d->file && d->line > 0)
            tow_print_line(out, "%s:%d: %s: %s", d->file, d->line, what, d->message);
        else if (d->file)
            tow_print_line(out, "%s: %s: %s", d->file, what, d->message);
        else
            tow_print_line(out, "%s: %s", what, d->message);
    }
}

void tow_diag_move(tow_diag_list *dst, tow_diag_list *src)
{
    for (int i = 0; i < src->count; i++) {
        tow_diag *d = &src->items[i];
        tow_diag_add(dst, d->level, d->file, d->line, "%s", d->message ? d->message : "");
    }
    tow_diag_free(src);
}

void tow_diag_free(tow_diag_list *list)
{
    if (!list)
        return;
    for (int i = 0; i < list->count; i++) {
        free(list->items[i].file);
        free(list->items[i].message);
    }
    free(list->items);
    memset(list, 0, sizeof *list);
}
