/* submit.c - one upload (server_internal.h).
 *
 * The same two calls as `tow submit --as NAME`: the entry pipeline judges
 * the uploaded bytes (tow_entry_load_text, no #include: an upload has no
 * folder), and when they are legal the store keeps exactly those bytes as
 * the current entry (tow_store_submission: atomic, the earlier version kept).
 * NAME is the student's roster name, never anything the upload says. The
 * answer is the object `tow check --json` prints, plus what was stored. */
#include "server_internal.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* What happened to one upload. */
typedef struct {
    tow_entry entry;                /* the verdict of the uploaded bytes */
    int stored;                     /* 1: it is the student's current entry now */
    int unchanged;                  /* 1: those bytes were the current entry already */
    char backup[TOW_STORE_NAME_MAX + 32]; /* the earlier version's file name, "" if none */
    int archived;                   /* versions moved to the instructor's archive by this
                                       upload (over --max-versions) */
    tow_verdict verdict;            /* summary and qualifying pull (legal entries) */
} outcome;

static char *answer_json(const char *name, const outcome *u)
{
    tow_json b = {0};
    json_t *o = tow_entry_json(&u->entry);
    if (!o)
        return NULL;
    tow_json_set(&b, o, "name", json_string(name));
    tow_json_set(&b, o, "stored", json_boolean(u->stored));
    tow_json_set(&b, o, "unchanged", json_boolean(u->unchanged));
    tow_json_set(&b, o, "backup", u->backup[0] ? json_string(u->backup) : json_null());
    tow_json_set(&b, o, "archived", json_integer(u->archived));
    tow_json_set(&b, o, "qualifying_pull_m", u->verdict.has_pull && isfinite(u->verdict.pull_m)
                                                 ? json_real(u->verdict.pull_m)
                                                 : json_null());
    return tow_json_dump(&b, o, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
}

/* The violations and warnings as list items, escaped. */
static int problems_html(const tow_entry *e, tow_strbuf *b)
{
    const tow_check_report *r = &e->report;
    int rc = 0;
    for (int i = 0; rc == 0 && i < r->result_count; i++) {
        const tow_check_result *x = &r->results[i];
        if (x->status != TOW_CHECK_FAIL)
            continue;
        char line[32] = "";
        if (x->line > 0)
            snprintf(line, sizeof line, "line %d", x->line);
        tow_page_value v[] = {{"rule", tow_rule_name(x->rule), NULL},
                              {"line", line, NULL},
                              {"message", x->message ? x->message : "", NULL}};
        rc = tow_page_render(b, "violation_item.html", v, 3);
    }
    for (int i = 0; rc == 0 && i < r->warnings.count; i++) {
        const tow_diag *d = &r->warnings.items[i];
        char line[32] = "";
        if (d->line > 0)
            snprintf(line, sizeof line, "line %d", d->line);
        tow_page_value v[] = {{"rule", "warning", NULL},
                              {"line", line, NULL},
                              {"message", d->message ? d->message : "", NULL}};
        rc = tow_page_render(b, "violation_item.html", v, 3);
    }
    return rc;
}

static char *answer_html(tow_srv *s, int student, const outcome *u)
{
    const tow_check_report *r = &u->entry.report;
    char verdict[64], stored[600], pull[160];
    snprintf(verdict, sizeof verdict, "%s", r->read_failed ? "UNREADABLE"
                                            : r->valid    ? "legal"
                                                          : "ILLEGAL");
    if (u->stored && u->unchanged)
        snprintf(stored, sizeof stored, "Already your current entry: nothing changed.");
    else if (u->stored && u->backup[0])
        snprintf(stored, sizeof stored, "Stored as your current entry; the previous one is "
                 "kept as %s.", u->backup);
    else if (u->stored)
        snprintf(stored, sizeof stored, "Stored as your current entry.");
    else
        snprintf(stored, sizeof stored, "Not stored: fix what is listed and upload again. "
                 "Your current entry, if any, is unchanged.");
    if (u->archived > 0)
        snprintf(stored + strlen(stored), sizeof stored - strlen(stored), " Only the %d newest "
                 "versions are kept here: your %d oldest went to the instructor's archive.",
                 s->opt->max_versions, u->archived);
    if (u->verdict.has_pull && isfinite(u->verdict.pull_m))
        snprintf(pull, sizeof pull, "%+.3f mm (toward your side at t = 1 s, against the house "
                 "muscle)", 1000.0 * u->verdict.pull_m);
    else
        snprintf(pull, sizeof pull, "none: an illegal entry does not play");
    char count[16];
    snprintf(count, sizeof count, "%d", r->violation_count);
    tow_strbuf probs = {0}, versions = {0}, body = {0};
    int rc = problems_html(&u->entry, &probs);
    if (rc == 0)
        rc = tow_student_fragment(s, student, &versions);
    char *probs_html = tow_strbuf_finish(&probs);
    char *versions_html = tow_strbuf_finish(&versions);
    tow_page_value v[] = {
        {"verdict", verdict, NULL},
        {"verdict_class", r->valid ? "legal" : "illegal", NULL},
        {"muscle", r->muscle ? r->muscle : "-", NULL},
        {"sha256", u->entry.sha256, NULL},
        {"violation_count", count, NULL},
        {"stored", stored, NULL},
        {"pull", pull, NULL},
        {"problems", NULL, probs_html ? probs_html : ""},
        {"versions", NULL, versions_html ? versions_html : ""},
    };
    char *page = NULL;
    if (rc == 0 && probs_html && versions_html &&
        tow_page_render(&body, "verdict.html", v, 9) == 0) {
        char *b = tow_strbuf_finish(&body);
        page = b ? tow_page_wrap(r->valid ? "Entry stored" : "Entry refused", b) : NULL;
        free(b);
    } else {
        tow_strbuf_free(&body);
    }
    free(probs_html);
    free(versions_html);
    return page;
}

enum MHD_Result tow_handle_submit(struct MHD_Connection *c, tow_request *r, int student)
{
    tow_srv *s = r->srv;
    const char *name = s->roster.students[student].name;
    char label[TOW_STORE_NAME_MAX + 8];
    tow_store_label(name, label, sizeof label);
    outcome u;
    memset(&u, 0, sizeof u);
    /* tow_strbuf's text is NUL-terminated; an empty upload has none yet. */
    const char *text = r->file.data ? r->file.data : "";
    long len = (long)r->file.len;
    tow_entry_options opt = {.rules = &s->rules};
    if (tow_entry_load_text(label, text, len, NULL, NULL, &opt, &u.entry) != 0) {
        tow_entry_free(&u.entry);
        return tow_respond_error(c, r, 500, "the server ran out of memory judging the entry; "
                                            "try again");
    }
    if (u.entry.report.valid) {
        tow_store_result res;
        tow_diag_list diag = {0};
        /* e.text: the very bytes that were judged. */
        if (tow_store_submission(s->opt->submissions_dir, name, u.entry.text, u.entry.bytes, &res,
                                 &diag) != 0) {
            tow_srv_log(s, "storing %s's entry failed%s:", name,
                        res.disk_full ? " (the disk is full)" : "");
            pthread_mutex_lock(&s->log_lock);
            if (s->opt->log)
                tow_diag_print(&diag, s->opt->log);
            pthread_mutex_unlock(&s->log_lock);
            tow_diag_free(&diag);
            tow_entry_free(&u.entry);
            /* The folder's path and the system's words stay in the log. */
            if (res.disk_full)
                return tow_respond_error(c, r, 507, "the server's disk is full, so your entry "
                                                    "was not stored (your current entry, if "
                                                    "any, is unchanged); tell the instructor, "
                                                    "and upload again once they have made room");
            return tow_respond_error(c, r, 500, "the server could not store your entry (the "
                                                "instructor's log says why); nothing changed, "
                                                "try again later");
        }
        if (!res.unchanged && s->opt->max_versions > 0) {
            /* The quota: the oldest versions over it go to the archive
             * (moved, never deleted); a failure is the instructor's to see,
             * the upload itself is stored. */
            int full = 0;
            int moved = tow_store_archive(s->opt->submissions_dir, name, s->opt->max_versions,
                                          &full, &diag);
            if (moved > 0)
                tow_srv_log(s, "%s: %d oldest version%s moved to %s/%s (over --max-versions "
                            "%d)", name, moved, moved == 1 ? "" : "s", s->opt->submissions_dir,
                            TOW_STORE_ARCHIVE, s->opt->max_versions);
            else if (moved < 0) {
                tow_srv_log(s, "archiving %s's oldest versions failed%s:", name,
                            full ? " (the disk is full)" : "");
                pthread_mutex_lock(&s->log_lock);
                if (s->opt->log)
                    tow_diag_print(&diag, s->opt->log);
                pthread_mutex_unlock(&s->log_lock);
            }
            u.archived = moved > 0 ? moved : 0;
        }
        tow_diag_free(&diag);
        u.stored = 1;
        u.unchanged = res.unchanged;
        /* Only the file's name: the server's folder is none of the student's business. */
        const char *slash = strrchr(res.backup, '/');
        const char *base = slash ? slash + 1 : res.backup;
        if (strlen(base) < sizeof u.backup)
            memcpy(u.backup, base, strlen(base) + 1);
    }
    tow_srv_verdict_of(s, student, &u.entry, 1, &u.verdict);
    char *body = r->api ? answer_json(name, &u) : answer_html(s, student, &u);
    tow_srv_log(s, "%s: %s, %s, %ld bytes, sha256 %s%s%s", name,
                u.entry.report.valid ? "legal" : "illegal",
                u.stored ? (u.unchanged ? "unchanged" : "stored") : "not stored",
                u.entry.bytes, u.entry.sha256, u.verdict.broken[0] ? ", breaks " : "",
                u.verdict.broken);
    enum MHD_Result rc = body ? tow_respond(c, r, 200, r->api ? "json" : "html", body,
                                            strlen(body))
                              : tow_respond_error(c, r, 500, "out of memory");
    free(body);
    tow_entry_free(&u.entry);
    return rc;
}
