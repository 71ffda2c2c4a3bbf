/* student.c - a student's stored versions and their verdicts
 * (server_internal.h).
 *
 * The versions are the store's (tow_store_versions_page: the current entry
 * and the earlier ones tow_store_submission kept), so the page shows what
 * is on disk, whichever door stored it, a page at a time. Each is judged
 * by the server's rules now; verdicts and qualifying pulls are cached
 * (cache.c) by the student and the stored file as it is now, and by the
 * student and SHA-256, never across students. */
#include "server_internal.h"

#include <jansson.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- Verdicts ---- */

double tow_srv_pull(tow_srv *s, const tow_muscle *m, const char *id)
{
    /* Seeding's qualifying pull (bracket/seeding.c): the entry on the left
     * against the house muscle, how far it pulled toward its own side. */
    tow_bracket_entry me;
    tow_match_entrant(&me, id, id, m, NULL);
    tow_match_result res;
    tow_match_play(&me, &s->house, 0, &res);
    double pull = tow_match_pull_m(&res, 0);
    tow_match_result_free(&res);
    /* MHD's connection threads come and go: give the solver memory back now. */
    tow_match_thread_done();
    return pull;
}

static int cache_find(tow_srv *s, const char *key, int want_pull, tow_verdict *v)
{
    pthread_mutex_lock(&s->lock);
    int hit = tow_vcache_get(&s->cache, key, want_pull, v);
    pthread_mutex_unlock(&s->lock);
    return hit;
}

static void cache_put(tow_srv *s, const char *key, const tow_verdict *v)
{
    pthread_mutex_lock(&s->lock);
    tow_vcache_put(&s->cache, key, v);
    pthread_mutex_unlock(&s->lock);
}

void tow_srv_verdict_of(tow_srv *s, int student, const tow_entry *e, int want_pull,
                        tow_verdict *v)
{
    memset(v, 0, sizeof *v);
    snprintf(v->sha256, sizeof v->sha256, "%s", e->sha256);
    char key[sizeof s->cache.slots[0].key];
    int keyed = tow_vcache_key_bytes(key, sizeof key, student, v->sha256) == 0;
    if (keyed && cache_find(s, key, want_pull, v))
        return;
    const tow_check_report *r = &e->report;
    v->valid = r->valid;
    v->pull_m = NAN;
    snprintf(v->muscle, sizeof v->muscle, "%s", r->muscle ? r->muscle : "");
    /* Each broken rule once, in report order. */
    int listed[TOW_RULE_COUNT] = {0};
    size_t used = 0;
    for (int k = 0; k < r->result_count; k++) {
        const tow_check_result *x = &r->results[k];
        if (x->status != TOW_CHECK_FAIL || listed[x->rule])
            continue;
        listed[x->rule] = 1;
        int n = snprintf(v->broken + used, sizeof v->broken - used, "%s%s", used ? ", " : "",
                         tow_rule_name(x->rule));
        if (n < 0 || (size_t)n >= sizeof v->broken - used)
            break;
        used += (size_t)n;
    }
    if (want_pull && e->built) {
        v->pull_m = tow_srv_pull(s, &e->model, r->muscle ? r->muscle : "entry");
        v->has_pull = 1;
    }
    if (keyed)
        cache_put(s, key, v);
}

int tow_srv_verdict(tow_srv *s, int student, const char *name, const char *text, long len,
                    int want_pull, tow_verdict *v)
{
    char sha[TOW_SHA256_HEX_SIZE], key[sizeof s->cache.slots[0].key];
    tow_sha256_hex(text, (size_t)len, sha);
    if (tow_vcache_key_bytes(key, sizeof key, student, sha) == 0 &&
        cache_find(s, key, want_pull, v))
        return 0;
    tow_entry e;
    tow_entry_options opt = {.rules = &s->rules};
    int rc = tow_entry_load_text(name, text, len, NULL, NULL, &opt, &e);
    if (rc == 0)
        tow_srv_verdict_of(s, student, &e, want_pull, v);
    tow_entry_free(&e);
    return rc;
}

/* ---- Versions ---- */

/* The verdict of one stored version: by its file as it is now, else read,
 * hashed and judged (and then cached by file too). */
static int version_verdict(tow_srv *s, int student, const char *label, tow_version *x,
                           int want_pull)
{
    const char *name = s->roster.students[student].name;
    char fkey[sizeof s->cache.slots[0].key];
    int keyed = tow_vcache_key_file(fkey, sizeof fkey, student, &x->store) == 0;
    if (keyed && cache_find(s, fkey, want_pull, &x->verdict))
        return 0;
    char *text;
    long len;
    tow_diag_list diag = {0};
    int rc = 0;
    if (tow_store_read(s->opt->submissions_dir, name, x->store.number, &text, &len, &diag) != 0) {
        snprintf(x->verdict.broken, sizeof x->verdict.broken, "unreadable");
        x->verdict.pull_m = NAN;
    } else {
        rc = tow_srv_verdict(s, student, label, text, len, want_pull, &x->verdict);
        /* Read as it was listed (the size agrees): the file's key may keep it. */
        if (rc == 0 && keyed && len == x->store.bytes)
            cache_put(s, fkey, &x->verdict);
        free(text);
    }
    tow_diag_free(&diag);
    return rc;
}

int tow_srv_versions(tow_srv *s, int student, int offset, int limit, int want_pull,
                     tow_version **out, int *total, tow_version *current)
{
    *out = NULL;
    *total = 0;
    const char *name = s->roster.students[student].name;
    tow_store_version *stored, cur_stored;
    tow_diag_list diag = {0};
    if (current) {
        memset(current, 0, sizeof *current);
        current->store.number = -1;
    }
    /* Only the page is looked at: one read of the folder, then a stat and a
     * cache lookup for each version shown (and the current entry's). */
    int n = tow_store_versions_page(s->opt->submissions_dir, name, offset < 0 ? 0 : offset,
                                    limit > 0 ? limit : INT_MAX, &stored, total,
                                    current ? &cur_stored : NULL, &diag);
    if (n < 0) {
        tow_srv_log(s, "%s", diag.count ? diag.items[0].message : "cannot list the versions");
        tow_diag_free(&diag);
        return -1;
    }
    tow_diag_free(&diag);
    tow_version *v = calloc((size_t)n + 1, sizeof *v);
    if (!v) {
        free(stored);
        return -1;
    }
    /* The page shows the current entry first, then the kept ones newest
     * first: the store's order (oldest first, current last) reversed. */
    for (int i = 0; i < n; i++)
        v[i].store = stored[n - 1 - i];
    free(stored);
    /* Judge each version of the page. Each is labelled as the submission (NAME.msl). */
    char label[TOW_STORE_NAME_MAX + 8];
    tow_store_label(name, label, sizeof label);
    int rc = 0;
    for (int i = 0; rc == 0 && i < n; i++)
        rc = version_verdict(s, student, label, &v[i], want_pull);
    /* The current entry: the page's first when it is on the page, else
     * judged alone (the verdict cache has it whenever it was shown). */
    if (rc == 0 && current && cur_stored.number == TOW_STORE_CURRENT) {
        if (n > 0 && v[0].store.number == TOW_STORE_CURRENT) {
            *current = v[0];
        } else {
            current->store = cur_stored;
            rc = version_verdict(s, student, label, current, want_pull);
            if (rc != 0)
                current->store.number = -1;
        }
    }
    if (rc != 0) {
        free(v);
        return -1;
    }
    *out = v;
    return n;
}

/* ---- The student's page ---- */

static void format_pull(char *buf, size_t size, const tow_verdict *v)
{
    if (v->has_pull && isfinite(v->pull_m))
        snprintf(buf, size, "%+.3f mm", 1000.0 * v->pull_m);
    else
        snprintf(buf, size, "%s", v->valid ? "-" : "does not play");
}

static void format_time(char *buf, size_t size, time_t t)
{
    struct tm tm;
    if (!gmtime_r(&t, &tm) || !strftime(buf, size, "%Y-%m-%d %H:%M:%S UTC", &tm))
        snprintf(buf, size, "?");
}

int tow_student_fragment(tow_srv *s, int student, tow_strbuf *b)
{
    const char *name = s->roster.students[student].name;
    tow_version *v;
    int total;
    int n = tow_srv_versions(s, student, 0, TOW_PAGE_VERSIONS, 1, &v, &total, NULL);
    if (n < 0)
        return -1;
    tow_strbuf rows = {0};
    int rc = 0;
    for (int i = 0; rc == 0 && i < n; i++) {
        char label[64], when[64], pull[64], verdict[200];
        if (v[i].store.number == TOW_STORE_CURRENT)
            snprintf(label, sizeof label, "current");
        else
            snprintf(label, sizeof label, "kept ~%ld~", v[i].store.number);
        format_time(when, sizeof when, v[i].store.stored);
        format_pull(pull, sizeof pull, &v[i].verdict);
        if (v[i].verdict.valid)
            snprintf(verdict, sizeof verdict, "legal");
        else
            snprintf(verdict, sizeof verdict, "ILLEGAL: %s", v[i].verdict.broken);
        tow_page_value row[] = {
            {"class", v[i].store.number == TOW_STORE_CURRENT ? "current" : "kept", NULL},
            {"label", label, NULL},
            {"stored", when, NULL},
            {"sha256", v[i].verdict.sha256, NULL},
            {"muscle", v[i].verdict.muscle, NULL},
            {"verdict", verdict, NULL},
            {"verdict_class", v[i].verdict.valid ? "legal" : "illegal", NULL},
            {"pull", pull, NULL},
        };
        rc = tow_page_render(&rows, "version_row.html", row, 8);
    }
    char summary[300];
    if (n == 0)
        snprintf(summary, sizeof summary, "Nothing stored yet: upload your entry above.");
    else if (v[0].store.number != TOW_STORE_CURRENT)
        snprintf(summary, sizeof summary, "No current entry (only kept versions).");
    else if (v[0].verdict.has_pull && isfinite(v[0].verdict.pull_m))
        snprintf(summary, sizeof summary, "Your current entry pulls the block %.3f mm %s at "
                 "t = 1 s against the house muscle: the qualifying pull that seeds the "
                 "tournament.", 1000.0 * fabs(v[0].verdict.pull_m),
                 v[0].verdict.pull_m >= 0 ? "toward your side" : "toward the house muscle");
    else
        snprintf(summary, sizeof summary, "Your current entry does not play under today's "
                 "rules: upload a legal one.");
    char count[32], more[300] = "";
    snprintf(count, sizeof count, "%d", total);
    if (total > n)
        snprintf(more, sizeof more, "The %d newest are shown; the %d older ones are kept too "
                 "(GET /api/me?offset=%d&limit=%d lists them).", n, total - n, n,
                 TOW_PAGE_VERSIONS_MAX);
    if (s->opt->max_versions > 0 && n > 0)
        snprintf(more + strlen(more), sizeof more - strlen(more), "%sAt most %d versions are "
                 "kept here; older ones go to the instructor's archive.", more[0] ? " " : "",
                 s->opt->max_versions);
    char *rows_html = tow_strbuf_finish(&rows);
    tow_page_value val[] = {
        {"name", name, NULL},
        {"summary", summary, NULL},
        {"count", count, NULL},
        {"rows", NULL, rows_html ? rows_html : ""},
        {"more", more, NULL},
    };
    if (rc == 0 && rows_html)
        rc = tow_page_render(b, "student.html", val, 5);
    else
        rc = -1;
    free(rows_html);
    free(v);
    return rc;
}

static json_t *num_or_null(int has, double v)
{
    return has && isfinite(v) ? json_real(v) : json_null();
}

/* A query argument of /api/me: a whole number from lo to hi, or def when
 * absent. 0, or -1 when it is there and not such a number. */
static int page_arg(struct MHD_Connection *c, const char *key, int def, int lo, int hi,
                    int *out)
{
    const char *t = MHD_lookup_connection_value(c, MHD_GET_ARGUMENT_KIND, key);
    *out = def;
    if (!t)
        return 0;
    char *end;
    long n = strtol(t, &end, 10);
    if (end == t || *end || n < lo || n > hi)
        return -1;
    *out = (int)n;
    return 0;
}

static enum MHD_Result student_json(struct MHD_Connection *c, tow_request *r, int student)
{
    tow_srv *s = r->srv;
    const char *name = s->roster.students[student].name;
    int offset, limit;
    if (page_arg(c, "offset", 0, 0, 1 << 30, &offset) != 0 ||
        page_arg(c, "limit", TOW_PAGE_VERSIONS, 1, TOW_PAGE_VERSIONS_MAX, &limit) != 0) {
        char msg[200];
        snprintf(msg, sizeof msg, "offset must be a whole number from 0 and limit one from 1 to "
                 "%d (e.g. /api/me?offset=50&limit=50)", TOW_PAGE_VERSIONS_MAX);
        return tow_respond_error(c, r, 400, msg);
    }
    tow_version *v;
    int total;
    /* The current entry's pull, whichever page this is: from the same
     * read of the folder as the page. */
    tow_version cur;
    int n = tow_srv_versions(s, student, offset, limit, 1, &v, &total, &cur);
    if (n < 0)
        return tow_respond_error(c, r, 500, "cannot list your versions now; try again");
    const int have_cur = cur.store.number == TOW_STORE_CURRENT;
    tow_json b = {0};
    json_t *top = tow_json_object(&b);
    tow_json_set(&b, top, "name", json_string(name));
    tow_json_set(&b, top, "total", json_integer(total));
    tow_json_set(&b, top, "offset", json_integer(offset));
    tow_json_set(&b, top, "limit", json_integer(limit));
    tow_json_set(&b, top, "max_versions",
                 s->opt->max_versions > 0 ? json_integer(s->opt->max_versions) : json_null());
    json_t *arr = tow_json_set(&b, top, "versions", tow_json_array(&b));
    for (int i = 0; !b.failed && i < n; i++) {
        const tow_store_version *at = &v[i].store;
        const tow_verdict *vd = &v[i].verdict;
        char when[32];
        tow_deadline_format(at->stored, when, sizeof when);
        json_t *o = tow_json_append(&b, arr, tow_json_object(&b));
        tow_json_set(&b, o, "file", json_string(at->file));
        tow_json_set(&b, o, "current", json_boolean(at->number == TOW_STORE_CURRENT));
        tow_json_set(&b, o, "number", json_integer(at->number));
        tow_json_set(&b, o, "stored", json_string(when));
        tow_json_set(&b, o, "bytes", json_integer(at->bytes));
        tow_json_set(&b, o, "sha256", json_string(vd->sha256));
        tow_json_set(&b, o, "valid", json_boolean(vd->valid));
        tow_json_set(&b, o, "broken", json_string(vd->broken));
        tow_json_set(&b, o, "qualifying_pull_m", num_or_null(vd->has_pull, vd->pull_m));
    }
    tow_json_set(&b, top, "qualifying_pull_m",
                 num_or_null(have_cur && cur.verdict.has_pull, have_cur ? cur.verdict.pull_m
                                                                        : NAN));
    tow_json_set(&b, top, "deadline",
                 s->deadline_text[0] ? json_string(s->deadline_text) : json_null());
    free(v);
    char *text = tow_json_dump(&b, top, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
    enum MHD_Result rc = text ? tow_respond(c, r, 200, "json", text, strlen(text))
                              : tow_respond_error(c, r, 500, "out of memory");
    free(text);
    return rc;
}

enum MHD_Result tow_handle_student(struct MHD_Connection *c, tow_request *r, int student)
{
    if (r->api)
        return student_json(c, r, student);
    tow_strbuf b = {0};
    if (tow_student_fragment(r->srv, student, &b) != 0) {
        tow_strbuf_free(&b);
        return tow_respond_error(c, r, 500, "cannot list your versions now; try again");
    }
    char *body = tow_strbuf_finish(&b);
    char *page = body ? tow_page_wrap("Your entries", body) : NULL;
    free(body);
    enum MHD_Result rc = page ? tow_respond(c, r, 200, "html", page, strlen(page))
                              : tow_respond_error(c, r, 500, "out of memory");
    free(page);
    return rc;
}
