/* class.c - the instructor's view of the class (server_internal.h).
 *
 * Every student of the roster with their current entry's verdict, SHA-256,
 * qualifying pull and number of versions; the pairs of students whose
 * entries are copies (byte-identical: the same SHA-256; physically
 * identical: the same built muscle, tow_entry_same_physics, whatever the
 * names, comments or layout); the entrants of the folder that are not from
 * the roster (the tournament plays them too); and the tournament button. */
#include "server_internal.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* One student's line. */
typedef struct {
    int submitted;                  /* 1: NAME.msl exists and was read */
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

/* Count every student's versions in one walk of the folder. */
static int count_versions(tow_srv *s, class_view *v)
{
    DIR *dir = opendir(s->opt->submissions_dir);
    if (!dir) {
        tow_srv_log(s, "cannot read %s: %s", s->opt->submissions_dir, strerror(errno));
        return -1;
    }
    struct dirent *d;
    while ((d = readdir(dir)))
        for (int i = 0; i < v->n; i++)
            if (tow_srv_version_number(d->d_name, s->roster.students[i].name) >= 0) {
                v->rows[i].versions++;
                break;
            }
    closedir(dir);
    return 0;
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
            ours = tow_srv_version_number(scan.items[i].name, s->roster.students[k].name) == 0;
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
        snprintf(label[k], len, "%s.msl", s->roster.students[i].name);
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
    if (count_versions(s, v) != 0)
        return -1;
    tow_entry_options opt = {&s->rules};
    for (int i = 0; i < v->n; i++) {
        class_row *row = &v->rows[i];
        const char *name = s->roster.students[i].name;
        char path[4400], label[TOW_STORE_NAME_MAX + 8], err[256], *text = NULL;
        long len;
        struct stat st;
        snprintf(path, sizeof path, "%s/%s.msl", s->opt->submissions_dir, name);
        snprintf(label, sizeof label, "%s.msl", name);
        if (lstat(path, &st) != 0 || !S_ISREG(st.st_mode) ||
            tow_read_file(path, TOW_MSL_MAX_FILE_BYTES, &text, &len, err, sizeof err) != 0)
            continue;
        row->stored = st.st_mtime;
        int rc = tow_entry_load_text(label, text, len, NULL, NULL, &opt, &row->entry);
        free(text);
        if (rc != 0)
            return -1;
        row->submitted = 1;
        tow_srv_verdict_of(s, &row->entry, 1, &row->verdict);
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
    json_t *students = json_array(), *dups = json_array(), *others = json_array(),
           *looks = json_array();
    int bad = !students || !dups || !others || !looks;
    for (int i = 0; !bad && i < v->n; i++) {
        const class_row *row = &v->rows[i];
        char when[32] = "";
        if (row->submitted)
            tow_deadline_format(row->stored, when, sizeof when);
        json_t *o = json_pack(
            "{s:s, s:b, s:i, s:o, s:o, s:o, s:o, s:o}", "name", s->roster.students[i].name,
            "submitted", row->submitted, "versions", row->versions, "stored",
            row->submitted ? json_string(when) : json_null(), "sha256",
            row->submitted ? json_string(row->entry.sha256) : json_null(), "valid",
            row->submitted ? json_boolean(row->verdict.valid) : json_null(), "broken",
            row->submitted ? json_string(row->verdict.broken) : json_null(), "qualifying_pull_m",
            row->verdict.has_pull && isfinite(row->verdict.pull_m) ? json_real(row->verdict.pull_m)
                                                                   : json_null());
        bad = !o || json_array_append_new(students, o) != 0;
    }
    for (int i = 0; !bad && i < v->dup_count; i++) {
        const duplicate *d = &v->dups[i];
        json_t *o = json_pack("{s:[s,s], s:s, s:s}", "students", s->roster.students[d->a].name,
                              s->roster.students[d->b].name, "kind", d->kind, "sha256",
                              v->rows[d->a].entry.sha256);
        bad = !o || json_array_append_new(dups, o) != 0;
    }
    for (int i = 0; !bad && i < v->other_count; i++) {
        char *clean = tow_utf8_clean(v->others[i]);
        bad = !clean || json_array_append_new(others, json_string(clean)) != 0;
        free(clean);
    }
    for (int i = 0; !bad && i < v->lookalikes.count; i++)   /* names cleaned already */
        bad = json_array_append_new(looks, json_string(v->lookalikes.items[i].message)) != 0;
    char when[32] = "";
    if (v->published)
        tow_deadline_format(v->published_at, when, sizeof when);
    json_t *top = NULL;
    if (!bad)
        top = json_pack("{s:O, s:O, s:O, s:O, s:o, s:o}", "students", students, "duplicates",
                        dups, "others", others, "lookalikes", looks, "deadline",
                        s->deadline_text[0] ? json_string(s->deadline_text) : json_null(),
                        "published", v->published ? json_string(when) : json_null());
    json_decref(students);
    json_decref(dups);
    json_decref(others);
    json_decref(looks);
    char *text = top ? json_dumps(top, JSON_INDENT(2) | JSON_REAL_PRECISION(17)) : NULL;
    json_decref(top);
    return text;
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
