/* try.c - one `/api/try` answer, the same in `tow edit` and `tow serve`
 * (server_internal.h).
 *
 * The request is /api/submit's (the multipart field `file`) with two
 * optional fields of the editor: `set`, the design variables as JSON
 * (tow_entry_edits_from_json), applied to the text keeping its layout
 * (tow_entry_edit_text), and `opponent`, the index of the opponent whose
 * match comes first with its trajectory. The entry is judged and played by
 * the library (study/try.c: entry/ then match/), the answer rendered by
 * report/ (tow_try_json). Nothing is stored. */
#include "server_internal.h"

#include "tow_report.h"
#include "tow_study.h"

#include <stdlib.h>
#include <string.h>

/* The edit errors as one message, "file:line: message; ...". */
static void diag_text(const tow_diag_list *d, char *err, size_t size)
{
    size_t n = 0;
    err[0] = '\0';
    for (int i = 0; i < d->count && n + 1 < size; i++) {
        const tow_diag *x = &d->items[i];
        if (x->level != TOW_DIAG_ERROR)
            continue;
        int w = x->line > 0 ? snprintf(err + n, size - n, "%s%s:%d: %s", n ? "; " : "",
                                       x->file ? x->file : "entry", x->line, x->message)
                            : snprintf(err + n, size - n, "%s%s: %s", n ? "; " : "",
                                       x->file ? x->file : "entry", x->message);
        if (w < 0)
            break;
        n += (size_t)w;
    }
}

char *tow_try_answer(const tow_try_request *q, unsigned *status, char *err, size_t err_size)
{
    *status = 200;
    err[0] = '\0';
    char *edited = NULL;
    if (q->set && q->set_len > 0) {
        tow_entry_edits ed;
        if (tow_entry_edits_from_json(q->set, q->set_len, &ed, err, err_size) != 0) {
            *status = 400;
            return NULL;
        }
        tow_diag_list d = {0};
        if (tow_entry_edit_text(q->name, q->text, (long)q->len, &ed, &edited, &d) != 0) {
            /* The text itself does not read (or holds several muscles):
             * judged as it is below, so the answer has tow check's
             * file:line messages. */
            diag_text(&d, err, err_size);
            edited = NULL;
        }
        tow_diag_free(&d);
        tow_entry_edits_free(&ed);
    }
    tow_try_options opt = {.rules = q->rules, .opponents = q->opponents,
                           .opponent_count = q->opponent_count, .trajectory_of = q->opponent,
                           .threads = q->threads};
    tow_try t;
    tow_diag_list d = {0};
    const char *text = edited ? edited : q->text;
    long len = edited ? (long)strlen(edited) : (long)q->len;
    int rc = tow_try_text(q->name, text, len, &opt, &t, &d);
    tow_diag_free(&d);
    char *json = rc == 0 ? tow_try_json(&t, edited ? edited : NULL) : NULL;
    tow_try_free(&t);
    free(edited);
    if (!json) {
        *status = 500;
        snprintf(err, err_size, "out of memory trying the entry; try again");
    }
    return json;
}
