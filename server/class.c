/* class.c - the instructor's view of the class (server_internal.h).
 *
 * Every student of the roster with their current entry's verdict, SHA-256,
 * qualifying pull and number of versions; the pairs of students whose
 * entries are copies (byte-identical: the same SHA-256; physically
 * identical: the same built muscle, tow_entry_same_physics, whatever the
 * names, comments or layout); the entrants of the folder that are not from
 * the roster (the tournament plays them too); and the tournament button. */
#include "server_internal.h"

#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* One student's line. */
typedef struct {
    int submitted;                  /* 1: a current entry is stored and was read */
    int versions;                   /* stored versions (current and kept) */
    time_t stored;                  /* when the current entry was stored */
    tow_entry entry;                /* the current entry judged (built when legal) */
    tow_verdict verdict;            /* its summary and qualifying pull */
} class_row;

/* Two students with the same entry. */
typedef struct {
    int a, b;                       /* roster indices, a < b */
    const char *kind;               /* "byte-identical" or "physically identical" */
} duplicate;

typedef struct {
    int n;                          /* students */
    class_row *rows;                /* one per student, roster order (owned) */
    int dup_count;                  /* pairs found */
    duplicate *dups;                /* the pairs (owned) */
    int other_count;                /* entrants of the folder not from the roster */
    char **others;                  /* their file names (owned; untrusted bytes) */
    tow_diag_list lookalikes;       /* notes: file or muscle names that look alike
                                       (tow_entry_lookalike_notes), one per group */
    int published;                  /* 1: a tournament page was published */
    time_t published_at;            /* when its results.json was written */
} class_view;

static void free_view(class_view *v)
{
    for (int i = 0; i < v->n; i++)
        tow_entry_free(&v->rows[i].entry);
    free(v->rows);
    free(v->dups);
    for (int i = 0; i < v->other_count; i++)
        free(v->others[i]);
    free(v->others);
    tow_diag_free(&v->lookalikes);
}

static int add_duplicate(class_view *v, int a, int b, const char *kind)
{
    duplicate *p = realloc(v->dups, (size_t)(v->dup_count + 1) * sizeof *p);
    if (!p)
        return -1;
    v->dups = p;
    v->dups[v->dup_count++] = (duplicate){a, b, kind};
    return 0;
}

/* The folder's entrants that no roster name accounts for. */
static int find_others(tow_srv *s, class_view *v)
{
    tow_scan scan;
    tow_diag_list diag = {0};
    int rc = tow_entry_scan(s->opt->submissions_dir, &scan, &diag);
    tow_diag_free(&diag);
    if (rc != 0)
        return -1;
    for (int i = 0; rc == 0 && i < scan.count; i++) {
        if (scan.items[i].skip_reason)
            continue;
        int ours = 0;
        for (int k = 0; k < v->n && !ours; k++)
            ours = tow_store_version_of(scan.items[i].name, s->roster.students[k].name) ==
                   TOW_STORE_CURRENT;
        if (ours)
            continue;
        char **p = realloc(v->others, (size_t)(v->other_count + 1) * sizeof *p);
        if (!p || !(p[v->other_count] = strdup(scan.items[i].name))) {
            if (p)
                v->others = p;
            rc = -1;
            break;
        }
        v->others = p;
        v->other_count++;
    }
    tow_scan_free(&scan);
    return rc;
}

/* The names a student could pass for another by: the files of the folder
 * (roster students' NAME.msl and the others) and the muscles submitted. */
static int find_lookalikes(tow_srv *s, class_view *v)
{
    int files = v->n + v->other_count;
    char **label = calloc((size_t)files + 1, sizeof *label);
    const char **name = calloc((size_t)files + 1, sizeof *name);
    const char **who = calloc((size_t)files + 1, sizeof *who);
    int rc = label && name && who ? 0 : -1;
    int k = 0;
    for (int i = 0; rc == 0 && i < v->n; i++) {
        size_t len = strlen(s->roster.students[i].name) + 5;
        if (!(label[k] = malloc(len))) {
            rc = -1;
            break;
        }
        tow_store_label(s->roster.students[i].name, label[k], len);   /* fits: name + .msl */
        name[k] = label[k];
        k++;
    }
    for (int i = 0; rc == 0 && i < v->other_count; i++)
        name[k++] = v->others[i];
    if (rc == 0 && tow_entry_lookalike_notes("files", name, NULL, k, &v->lookalikes) < 0)
        rc = -1;
    k = 0;
    for (int i = 0; rc == 0 && i < v->n; i++)
        if (v->rows[i].submitted) {
            name[k] = v->rows[i].verdict.muscle;
            who[k++] = s->roster.students[i].name;
        }
    if (rc == 0 && tow_entry_lookalike_notes("muscles", name, who, k, &v->lookalikes) < 0)
        rc = -1;
    for (int i = 0; label && i < files; i++)
        free(label[i]);
    free(label);
    free(name);
    free(who);
    return rc;
}

static int build_view(tow_srv *s, class_view *v)
{
    memset(v, 0, sizeof *v);
    if (!(v->rows = calloc((size_t)s->roster.count + 1, sizeof *v->rows)))
        return -1;
    v->n = s->roster.count;
    tow_entry_options opt = {.rules = &s->rules};
    const char *dir = s->opt->submissions_dir;
    for (int i = 0; i < v->n; i++) {
        class_row *row = &v->rows[i];
        const char *name = s->roster.students[i].name;
        tow_store_version *versions;
        int count;
        tow_diag_list ld = {0};
        /* The newest version only (the current entry, if any, is the last
         * stored) and how many there are: one read of the folder. */
        int got = tow_store_versions_page(dir, name, 0, 1, &versions, &count, NULL, &ld);
        if (got < 0)
            tow_srv_log(s, "%s", ld.count ? ld.items[0].message : "cannot list the versions");
        tow_diag_free(&ld);
        if (got < 0)
            return -1;
        int current = got > 0 && versions[0].number == TOW_STORE_CURRENT;
        row->versions = count;
        row->stored = current ? versions[0].stored : 0;
        free(versions);
        char label[TOW_STORE_NAME_MAX + 8], *text = NULL;
        long len;
        tow_diag_list diag = {0};
        int readable = current && tow_store_read(dir, name, TOW_STORE_CURRENT, &text, &len,
                                                 &diag) == 0;
        tow_diag_free(&diag);
        if (!readable)
            continue;
        tow_store_label(name, label, sizeof label);
        int rc = tow_entry_load_text(label, text, len, NULL, NULL, &opt, &row->entry);
        free(text);
        if (rc != 0)
            return -1;
        row->submitted = 1;
        tow_srv_verdict_of(s, i, &row->entry, 1, &row->verdict);
    }
    for (int a = 0; a < v->n; a++)
        for (int b = a + 1; b < v->n; b++) {
            const class_row *x = &v->rows[a], *y = &v->rows[b];
            if (!x->submitted || !y->submitted)
                continue;
            const char *kind = !strcmp(x->entry.sha256, y->entry.sha256) ? "byte-identical"
                               : x->entry.built && y->entry.built &&
                                       tow_entry_same_physics(&x->entry.model, &y->entry.model)
                                   ? "physically identical"
                                   : NULL;
            if (kind && add_duplicate(v, a, b, kind) != 0)
                return -1;
        }
    if (find_others(s, v) != 0 || find_lookalikes(s, v) != 0)
        return -1;
    char results[4200];
    struct stat st;
    snprintf(results, sizeof results, "%s/results.json", s->opt->publish_dir);
    if (stat(results, &st) == 0 && S_ISREG(st.st_mode)) {
        v->published = 1;
        v->published_at = st.st_mtime;
    }
    return 0;
}

/* ---- JSON ---- */

static char *view_json(tow_srv *s, const class_view *v)
{
    tow_json b = {0};
    json_t *top = tow_json_object(&b);
    json_t *students = tow_json_set(&b, top, "students", tow_json_array(&b));
    json_t *dups = tow_json_set(&b, top, "duplicates", tow_json_array(&b));
    json_t *others = tow_json_set(&b, top, "others", tow_json_array(&b));
    json_t *looks = tow_json_set(&b, top, "lookalikes", tow_json_array(&b));
    for (int i = 0; !b.failed && i < v->n; i++) {
        const class_row *row = &v->rows[i];
        int sub = row->submitted;
        char when[32] = "";
        if (sub)
            tow_deadline_format(row->stored, when, sizeof when);
        json_t *o = tow_json_append(&b, students, tow_json_object(&b));
        tow_json_set(&b, o, "name", json_string(s->roster.students[i].name));
        tow_json_set(&b, o, "submitted", json_boolean(sub));
        tow_json_set(&b, o, "versions", json_integer(row->versions));
        tow_json_set(&b, o, "stored", sub ? json_string(when) : json_null());
        tow_json_set(&b, o, "sha256", sub ? json_string(row->entry.sha256) : json_null());
        tow_json_set(&b, o, "valid", sub ? json_boolean(row->verdict.valid) : json_null());
        tow_json_set(&b, o, "broken", sub ? json_string(row->verdict.broken) : json_null());
        tow_json_set(&b, o, "qualifying_pull_m",
                     row->verdict.has_pull && isfinite(row->verdict.pull_m)
                         ? json_real(row->verdict.pull_m)
                         : json_null());
    }
    for (int i = 0; !b.failed && i < v->dup_count; i++) {
        const duplicate *d = &v->dups[i];
        json_t *o = tow_json_append(&b, dups, tow_json_object(&b));
        json_t *pair = tow_json_set(&b, o, "students", tow_json_array(&b));
        tow_json_append(&b, pair, json_string(s->roster.students[d->a].name));
        tow_json_append(&b, pair, json_string(s->roster.students[d->b].name));
        tow_json_set(&b, o, "kind", json_string(d->kind));
        tow_json_set(&b, o, "sha256", json_string(v->rows[d->a].entry.sha256));
    }
    for (int i = 0; !b.failed && i < v->other_count; i++)
        tow_json_append(&b, others, tow_json_str(v->others[i]));
    for (int i = 0; !b.failed && i < v->lookalikes.count; i++)   /* names cleaned already */
        tow_json_append(&b, looks, json_string(v->lookalikes.items[i].message));
    char when[32] = "";
    if (v->published)
        tow_deadline_format(v->published_at, when, sizeof when);
    tow_json_set(&b, top, "deadline",
                 s->deadline_text[0] ? json_string(s->deadline_text) : json_null());
    tow_json_set(&b, top, "published", v->published ? json_string(when) : json_null());
    return tow_json_dump(&b, top, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
}

/* ---- HTML ---- */

static char *view_html(tow_srv *s, const class_view *v)
{
    tow_strbuf rows = {0}, dups = {0}, others = {0}, looks = {0}, body = {0};
    int rc = 0, submitted = 0, legal = 0;
    for (int i = 0; rc == 0 && i < v->n; i++) {
        const class_row *row = &v->rows[i];
        char when[64] = "-", verdict[200] = "nothing submitted", pull[64] = "-", count[16];
        snprintf(count, sizeof count, "%d", row->versions);
        if (row->submitted) {
            struct tm tm;
            if (gmtime_r(&row->stored, &tm))
                strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S UTC", &tm);
            submitted++;
            legal += row->verdict.valid;
            if (row->verdict.valid)
                snprintf(verdict, sizeof verdict, "legal");
            else
                snprintf(verdict, sizeof verdict, "ILLEGAL: %s", row->verdict.broken);
            if (row->verdict.has_pull && isfinite(row->verdict.pull_m))
                snprintf(pull, sizeof pull, "%+.3f mm", 1000.0 * row->verdict.pull_m);
        }
        tow_page_value val[] = {
            {"name", s->roster.students[i].name, NULL},
            {"verdict", verdict, NULL},
            {"verdict_class", !row->submitted ? "none" : row->verdict.valid ? "legal" : "illegal",
             NULL},
            {"muscle", row->submitted ? row->verdict.muscle : "", NULL},
            {"stored", when, NULL},
            {"sha256", row->submitted ? row->entry.sha256 : "", NULL},
            {"pull", pull, NULL},
            {"versions", count, NULL},
        };
        rc = tow_page_render(&rows, "class_row.html", val, 8);
    }
    for (int i = 0; rc == 0 && i < v->dup_count; i++) {
        const duplicate *d = &v->dups[i];
        tow_page_value val[] = {{"a", s->roster.students[d->a].name, NULL},
                                {"b", s->roster.students[d->b].name, NULL},
                                {"kind", d->kind, NULL}};
        rc = tow_page_render(&dups, "duplicate_item.html", val, 3);
    }
    if (rc == 0 && v->dup_count == 0)
        tow_strbuf_puts(&dups, "<li>none</li>\n");
    for (int i = 0; rc == 0 && i < v->other_count; i++) {
        tow_page_value val[] = {{"file", v->others[i], NULL}};
        rc = tow_page_render(&others, "other_item.html", val, 1);
    }
    if (rc == 0 && v->other_count == 0)
        tow_strbuf_puts(&others, "<li>none</li>\n");
    for (int i = 0; rc == 0 && i < v->lookalikes.count; i++) {
        tow_page_value val[] = {{"note", v->lookalikes.items[i].message, NULL}};
        rc = tow_page_render(&looks, "lookalike_item.html", val, 1);
    }
    if (rc == 0 && v->lookalikes.count == 0)
        tow_strbuf_puts(&looks, "<li>none</li>\n");
    char summary[200], published[200];
    snprintf(summary, sizeof summary, "%d students, %d submitted, %d legal now.", v->n, submitted,
             legal);
    if (v->published) {
        char when[32];
        tow_deadline_format(v->published_at, when, sizeof when);
        snprintf(published, sizeof published, "Last published %s.", when);
    } else {
        snprintf(published, sizeof published, "No tournament published yet.");
    }
    char deadline[120];
    if (s->deadline_text[0])
        snprintf(deadline, sizeof deadline, "Deadline %s%s.", s->deadline_text,
                 time(NULL) > s->opt->deadline ? " (passed: uploads are closed)" : "");
    else
        snprintf(deadline, sizeof deadline, "No deadline: uploads stay open.");
    char *rows_html = tow_strbuf_finish(&rows), *dups_html = tow_strbuf_finish(&dups),
         *others_html = tow_strbuf_finish(&others), *looks_html = tow_strbuf_finish(&looks);
    tow_page_value val[] = {
        {"summary", summary, NULL},
        {"deadline", deadline, NULL},
        {"published", published, NULL},
        {"rows", NULL, rows_html},
        {"duplicates", NULL, dups_html},
        {"others", NULL, others_html},
        {"lookalikes", NULL, looks_html},
    };
    char *page = NULL;
    if (rc == 0 && rows_html && dups_html && others_html && looks_html &&
        tow_page_render(&body, "class.html", val, 7) == 0) {
        char *b = tow_strbuf_finish(&body);
        page = b ? tow_page_wrap("The class", b) : NULL;
        free(b);
    } else {
        tow_strbuf_free(&body);
    }
    free(rows_html);
    free(dups_html);
    free(others_html);
    free(looks_html);
    return page;
}

enum MHD_Result tow_handle_class(struct MHD_Connection *c, tow_request *r)
{
    class_view v;
    char *text = NULL;
    if (build_view(r->srv, &v) == 0)
        text = r->api ? view_json(r->srv, &v) : view_html(r->srv, &v);
    free_view(&v);
    enum MHD_Result rc = text ? tow_respond(c, r, 200, r->api ? "json" : "html", text,
                                            strlen(text))
                              : tow_respond_error(c, r, 500, "cannot read the submissions now "
                                                             "(the log says why)");
    free(text);
    return rc;
}
