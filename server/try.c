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

#include "page_assets.h"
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

/* ---- The editor's files, in `tow edit` and `tow serve` alike ---- */

const tow_report_asset *tow_editor_asset(const char *name, const char **kind)
{
    static const char *const allowed[] = {"chart.js", "viewer.js", "editor.js", "page.css",
                                          "editor.css"};
    for (size_t i = 0; i < sizeof allowed / sizeof allowed[0]; i++) {
        if (strcmp(name, allowed[i]) != 0)
            continue;
        const tow_report_asset *a = tow_report_asset_find(name);
        if (!a || !a->size)
            return NULL;
        *kind = strstr(name, ".css") ? "css" : "js";
        return a;
    }
    return NULL;
}

char *tow_editor_page(const char *file, const char *mode)
{
    tow_strbuf b = {0};
    tow_page_value v[] = {{"file", file, NULL}, {"mode", mode, NULL}};
    if (tow_page_render(&b, "edit.html", v, 2) != 0) {
        tow_strbuf_free(&b);
        return NULL;
    }
    return tow_strbuf_finish(&b);
}

char *tow_editor_start(const char *file, const char *text, int current,
                       const char *const *opponents, int opponent_count, int can_save)
{
    tow_json b = {0};
    json_t *o = tow_json_object(&b);
    tow_json_set(&b, o, "file", tow_json_str(file));
    tow_json_set(&b, o, "text", tow_json_text(text));
    if (current >= 0)
        tow_json_set(&b, o, "current", json_boolean(current));
    json_t *opp = tow_json_set(&b, o, "opponents", tow_json_array(&b));
    for (int i = 0; i < opponent_count; i++)
        tow_json_append(&b, opp, tow_json_str(opponents[i]));
    tow_json_set(&b, o, "can_save", json_boolean(can_save));
    return tow_json_dump(&b, o, JSON_COMPACT);
}

/* ---- The editor in `tow serve` ---- */

enum MHD_Result tow_handle_edit_page(struct MHD_Connection *c, tow_request *r, const char *url)
{
    if (r->route == TOW_ROUTE_EDIT_ASSET) {
        const char *kind;
        const tow_report_asset *a = tow_editor_asset(url + strlen("/assets/"), &kind);
        return a ? tow_respond(c, r, 200, kind, (const char *)a->data, a->size)
                 : tow_respond_error(c, r, 404, "no such file");
    }
    char *page = tow_editor_page("your entry", "serve");
    enum MHD_Result rc = page ? tow_respond(c, r, 200, "editor", page, strlen(page))
                              : tow_respond_error(c, r, 500, "the editor page is missing from "
                                                             "this build, or out of memory");
    free(page);
    return rc;
}

enum MHD_Result tow_handle_try_start(struct MHD_Connection *c, tow_request *r, int student)
{
    tow_srv *s = r->srv;
    const char *name = s->roster.students[student].name;
    char *text = NULL, err[300];
    long len = 0;
    tow_diag_list d = {0};
    /* The student's current entry; before their first, the house muscle. */
    int have = tow_store_read(s->opt->submissions_dir, name, TOW_STORE_CURRENT, &text, &len,
                              &d) == 0;
    tow_diag_free(&d);
    if (!have && tow_read_file(s->house_path, TOW_MSL_MAX_FILE_BYTES, &text, &len, err,
                               sizeof err) != 0)
        return tow_respond_error(c, r, 500, "the server cannot read the house muscle (the "
                                            "instructor's log says why)");
    char label[TOW_STORE_NAME_MAX + 8];
    tow_store_label(name, label, sizeof label);
    const char *opponents[] = {s->house.id};
    char *out = tow_editor_start(have ? label : "house.msl (your start)", text, have, opponents,
                                 1, 0);
    free(text);
    enum MHD_Result rc = out ? tow_respond(c, r, 200, "json", out, strlen(out))
                             : tow_respond_error(c, r, 500, "out of memory");
    free(out);
    return rc;
}

enum MHD_Result tow_handle_try(struct MHD_Connection *c, tow_request *r, int student)
{
    tow_srv *s = r->srv;
    if (!r->has_file)
        return tow_respond_error(c, r, 400, "no file: send the entry as the form field 'file' "
                                            "(multipart/form-data), as /api/submit takes it");
    double retry_s = 0;
    pthread_mutex_lock(&s->lock);
    tow_student *st = &s->roster.students[student];
    int allowed = tow_rate_take(&st->try_tokens, &st->try_updated_s, TOW_SERVER_TRY_RATE,
                                tow_now_s(), &retry_s);
    pthread_mutex_unlock(&s->lock);
    if (!allowed) {
        char msg[200], after[32];
        snprintf(after, sizeof after, "%ld", (long)retry_s + 1);
        snprintf(msg, sizeof msg, "too many tries: at most %d a minute per student; try again "
                 "in %ld s", TOW_SERVER_TRY_RATE, (long)retry_s + 1);
        const char *h[] = {"Retry-After", after, NULL};
        return tow_respond_error_with(c, r, 429, msg, h);
    }
    char label[TOW_STORE_NAME_MAX + 8];
    tow_store_label(s->roster.students[student].name, label, sizeof label);
    tow_try_request q = {.rules = &s->rules, .opponents = &s->house, .opponent_count = 1,
                         .threads = 1, .name = label,
                         .text = r->file.data ? r->file.data : "", .len = r->file.len,
                         .set = r->set.data, .set_len = r->set.len,
                         .opponent = r->opponent.data ? atoi(r->opponent.data) : 0};
    unsigned status;
    char err[1024];
    char *json = tow_try_answer(&q, &status, err, sizeof err);
    if (!json)
        return tow_respond_error(c, r, status, err);
    enum MHD_Result rc = tow_respond(c, r, 200, "json", json, strlen(json));
    free(json);
    return rc;
}
