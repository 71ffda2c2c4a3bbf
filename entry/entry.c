/* entry.c - load, read, select, check and build one entry (tow_entry.h).
 *
 * The stages run in one order and each reads only what the one before it
 * produced: bytes (util) -> parsed description (engine reader) -> the one
 * muscle selected -> the rules' verdict (constraints) -> the model (engine
 * builder). The builder runs whenever the reader succeeded, also for an entry
 * that already breaks a rule, so every reason it would refuse the entry is in
 * the verdict too (rule `model`): check and tournament cannot disagree. */
#include "tow_entry.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

int tow_entry_split_spec(const char *spec, char *path, size_t path_size, char *name,
                         size_t name_size)
{
    const char *colon = strrchr(spec, ':');
    struct stat st;
    size_t stem = colon ? (size_t)(colon - spec) : strlen(spec);
    int named = colon && colon[1] && stem >= 4 && !strncasecmp(colon - 4, ".msl", 4) &&
                stat(spec, &st) != 0;
    if (!named)
        stem = strlen(spec);
    if (stem + 1 > path_size)
        return -1;
    memcpy(path, spec, stem);
    path[stem] = '\0';
    const char *n = named ? colon + 1 : "";
    if (strlen(n) + 1 > name_size)
        return -1;
    snprintf(name, name_size, "%s", n);
    return 0;
}

/* ---- The verdict ------------------------------------------------------------ */

/* The checker (constraints/check.c) writes the report: the rules' results,
 * and what this pipeline finds besides them (reader failure, the muscle
 * selection, builder refusals, the activation integral of the built model)
 * through its tow_check_* functions, with the same fields. */

/* The muscle list of a file, in one line. */
static void muscle_names(const tow_msl_file *f, char *buf, size_t size)
{
    buf[0] = '\0';
    for (int i = 0; i < f->muscle_count; i++) {
        size_t used = strlen(buf);
        if (used + 8 >= size) {
            snprintf(buf + used, size - used, ", ...");
            return;
        }
        snprintf(buf + used, size - used, "%s%s", i ? ", " : "",
                 f->muscles[i].name ? f->muscles[i].name : "?");
    }
}

/* Which muscle of the file is the entry: the one named by select, or the
 * only one. -1 (after a violation naming what the file holds) otherwise. */
static int selected_muscle(tow_check_report *r, const tow_msl_file *f, const char *select,
                           int *oom)
{
    char names[1024], msg[1400];
    if (select) {
        for (int i = 0; i < f->muscle_count; i++)
            if (f->muscles[i].name && !strcmp(f->muscles[i].name, select))
                return i;
        muscle_names(f, names, sizeof names);
        snprintf(msg, sizeof msg, "no muscle named '%s' in this file (it has %s)", select,
                 f->muscle_count ? names : "no muscle besides defaultmuscle");
        *oom |= tow_check_violation(r, TOW_RULE_ONE_MUSCLE, f->path, 0, msg);
        return -1;
    }
    if (f->muscle_count == 1)
        return 0;
    if (f->muscle_count > 1) {
        muscle_names(f, names, sizeof names);
        snprintf(msg, sizeof msg, "%d muscles besides defaultmuscle (%s): an entry has exactly "
                 "one; name one as %s:NAME (tow check, tow submit, which stores that muscle "
                 "alone), or upload a file that holds it alone", f->muscle_count, names, f->path);
    } else {
        snprintf(msg, sizeof msg, "no muscle besides defaultmuscle: an entry has exactly one");
    }
    *oom |= tow_check_violation(r, TOW_RULE_ONE_MUSCLE, f->path, f->muscle_count > 1
                          ? f->muscles[1].where.line : 0, msg);
    return -1;
}

static int judge(const tow_entry_options *opt, int read_rc, tow_msl_file *file,
                 tow_diag_list *diag, tow_entry *e)
{
    tow_check_report *r = &e->report;
    int oom = 0;
    if (read_rc != 0)
        return tow_check_unreadable(r, e->path, diag);
    /* The checker judges one muscle: the selected one, alone, as if the
     * file held only it (a real SIMM model holds dozens). */
    memset(r, 0, sizeof *r);
    int k = e->select || file->muscle_count != 1 ? -2 : 0;
    tow_check_report pre;
    memset(&pre, 0, sizeof pre);
    if (k == -2) {
        oom |= tow_check_report_start(&pre, e->path, file->file_count);
        k = selected_muscle(&pre, file, e->select, &oom);
    }
    if (k < 0) {
        *r = pre;
        tow_check_keep_warnings(r, diag, 1);
        return oom ? -1 : 0;
    }
    tow_check_report_free(&pre);
    tow_msl_file view = *file;
    view.muscle_count = 1;
    view.muscles = &file->muscles[k];
    if (opt && opt->rules)
        oom |= tow_check_msl(opt->rules, &view, r) != 0;
    else
        oom |= tow_check_unjudged(r, e->path, file->file_count, file->muscles[k].name);
    tow_check_keep_warnings(r, diag, 1);
    /* Build whatever the checker said. A refusal of an entry the checker
     * passed is its one violation; one the checker already failed keeps the
     * checker's reasons (the builder would mostly repeat them). */
    tow_diag_list bdiag = {0};
    if (tow_model_build(&file->muscles[k], &e->model, &bdiag) == 0) {
        e->built = 1;
        if (opt && opt->rules)
            oom |= tow_check_activation(opt->rules, &e->model, r);
    } else if (r->violation_count == 0) {
        oom |= tow_check_unbuildable(r, e->path, &bdiag);
    }
    tow_check_keep_warnings(r, &bdiag, 0);
    tow_diag_free(&bdiag);
    if (oom)
        tow_check_incomplete(r);
    /* Only a legal entry keeps its model. */
    if (!r->valid && e->built) {
        tow_muscle_free(&e->model);
        e->built = 0;
    }
    return oom ? -1 : 0;
}

static int start_entry(tow_entry *e, const char *spec, const char *path, const char *select)
{
    memset(e, 0, sizeof *e);
    e->spec = strdup(spec);
    e->path = strdup(path);
    e->select = select && *select ? strdup(select) : NULL;
    return e->spec && e->path && (!select || !*select || e->select) ? 0 : -1;
}

static int load_parsed(const char *name, const char *base_dir, const tow_entry_options *opt,
                       tow_entry *e)
{
    tow_msl_file file;
    tow_diag_list diag = {0};
    int read_rc = tow_msl_parse(name, e->text, e->bytes, base_dir, &file, &diag);
    int rc = judge(opt, read_rc, &file, &diag, e);
    tow_msl_free(&file);
    tow_diag_free(&diag);
    return rc;
}

int tow_entry_load_text(const char *name, const char *text, long length, const char *base_dir,
                        const char *select, const tow_entry_options *opt, tow_entry *out)
{
    if (start_entry(out, name, name, select) != 0 ||
        !(out->text = malloc((size_t)(length > 0 ? length : 0) + 1))) {
        tow_check_report_start(&out->report, name, 0);
        return -1;
    }
    memcpy(out->text, text, (size_t)(length > 0 ? length : 0));
    out->text[length > 0 ? length : 0] = '\0';
    out->bytes = length > 0 ? length : 0;
    tow_sha256_hex(out->text, (size_t)out->bytes, out->sha256);
    return load_parsed(name, base_dir, opt, out);
}

/* The folder #include resolves in: beside the entry, as SIMM resolves it. */
static void entry_dir(const char *path, char *dir, size_t size)
{
    const char *slash = strrchr(path, '/');
    if (!slash)
        snprintf(dir, size, ".");
    else
        snprintf(dir, size, "%.*s", slash == path ? 1 : (int)(slash - path), path);
}

int tow_entry_load(const char *spec, const tow_entry_options *opt, tow_entry *out)
{
    char path[4096], name[TOW_MSL_MAX_NAME_CHARS + 1];
    if (tow_entry_split_spec(spec, path, sizeof path, name, sizeof name) != 0) {
        snprintf(path, sizeof path, "%.4000s", spec);
        name[0] = '\0';
    }
    if (start_entry(out, spec, path, name) != 0) {
        tow_check_report_start(&out->report, spec, 0);
        return -1;
    }
    char err[512];
    if (tow_read_file(path, TOW_MSL_MAX_FILE_BYTES, &out->text, &out->bytes, err,
                      sizeof err) != 0) {
        tow_diag_list diag = {0};
        tow_diag_add(&diag, TOW_DIAG_ERROR, path, 0, "cannot read the muscle file: %s", err);
        int rc = judge(opt, -1, NULL, &diag, out);
        tow_diag_free(&diag);
        return rc;
    }
    tow_sha256_hex(out->text, (size_t)out->bytes, out->sha256);
    char dir[4096];
    entry_dir(path, dir, sizeof dir);
    return load_parsed(path, dir, opt, out);
}

/* ---- An entry as it will be stored ----------------------------------------------- */

/* Why FILE.msl:NAME cannot be stored as a file of its own, as the entry's
 * verdict (rule one_muscle: the entry is not one muscle alone). */
static int refuse_alone(tow_entry *e, const char *why)
{
    char msg[900];
    snprintf(msg, sizeof msg, "muscle '%s' %s; copy its beginmuscle ... endmuscle, with what it "
             "inherits from defaultmuscle, into a file of its own and give that file",
             e->select, why);
    int rc = tow_check_violation(&e->report, TOW_RULE_ONE_MUSCLE, e->path, 0, msg);
    if (e->built) {
        tow_muscle_free(&e->model);
        e->built = 0;
    }
    return rc;
}

int tow_entry_load_alone(const char *spec, const char *name, const tow_entry_options *opt,
                         tow_entry *out)
{
    if (tow_entry_load(spec, opt, out) != 0)
        return -1;
    if (!out->select || !out->report.valid)
        return 0;       /* the file itself is what was judged, or nothing is stored */
    /* Parse the very bytes judged again and write the selected muscle out. */
    tow_msl_file file;
    tow_diag_list diag = {0};
    char dir[4096];
    entry_dir(out->path, dir, sizeof dir);
    char *text = NULL;
    if (tow_msl_parse(out->path, out->text, out->bytes, dir, &file, &diag) == 0) {
        for (int k = 0; k < file.muscle_count && !text; k++)
            if (file.muscles[k].name && !strcmp(file.muscles[k].name, out->select)) {
                char comment[600];
                snprintf(comment, sizeof comment, "Muscle %s of %s (sha256 %s), written out by "
                         "tow submit as a file of its own: the values it inherits from "
                         "defaultmuscle are given here.", out->select, out->path, out->sha256);
                char *clean = tow_utf8_clean(comment);
                text = tow_entry_muscle_text(&file, k, clean ? clean : "");
                free(clean);
            }
    }
    tow_msl_free(&file);
    tow_diag_free(&diag);
    if (!text)
        return refuse_alone(out, "cannot be written as a file of its own");
    /* The text is what is stored, so it is what is judged: the same
     * pipeline, no #include, no selection. It must build the very muscle
     * the selection built, or it is not stored. */
    tow_entry alone;
    int rc = tow_entry_load_text(name, text, (long)strlen(text), NULL, NULL, opt, &alone);
    free(text);
    if (rc != 0) {
        tow_entry_free(&alone);
        return -1;
    }
    /* Neither happens for a muscle the reader and builder accept (test_entry
     * writes every sample muscle out); if one did, the selection's own
     * verdict says so, not that of a file the student never saw. */
    const char *why = !alone.report.valid ? "written as a file of its own breaks a rule"
                      : !tow_entry_same_physics(&out->model, &alone.model)
                          ? "written as a file of its own does not build the same muscle"
                          : NULL;
    if (why) {
        tow_entry_free(&alone);
        return refuse_alone(out, why);
    }
    /* the entry is the text written, given as spec */
    char *given = alone.spec;
    alone.spec = out->spec;
    out->spec = given;
    alone.written_out = 1;
    tow_entry_free(out);
    *out = alone;
    return 0;
}

int tow_entry_take_model(tow_entry *e, tow_muscle *model)
{
    if (!e->built)
        return -1;
    *model = e->model;
    memset(&e->model, 0, sizeof e->model);
    e->built = 0;
    return 0;
}

void tow_entry_free(tow_entry *e)
{
    if (!e)
        return;
    free(e->spec);
    free(e->path);
    free(e->select);
    free(e->text);
    tow_check_report_free(&e->report);
    if (e->built)
        tow_muscle_free(&e->model);
    memset(e, 0, sizeof *e);
}

void tow_entry_errors(const tow_entry *e, tow_diag_list *diag)
{
    const tow_check_report *r = &e->report;
    for (int i = 0; i < r->result_count; i++) {
        const tow_check_result *x = &r->results[i];
        if (x->status == TOW_CHECK_FAIL)
            tow_diag_add(diag, TOW_DIAG_ERROR, x->file, x->line, "%s: %s",
                         tow_rule_name(x->rule), x->message ? x->message : "broken");
    }
    if (!r->valid && r->violation_count == 0)
        tow_diag_add(diag, TOW_DIAG_ERROR, e->path, 0, "the entry cannot be used");
}

/* ---- Muscles of a file, no rules ----------------------------------------------- */

int tow_entry_load_models(const char *spec, tow_muscle **models, tow_diag_list *diag)
{
    *models = NULL;
    char path[4096], name[TOW_MSL_MAX_NAME_CHARS + 1];
    if (tow_entry_split_spec(spec, path, sizeof path, name, sizeof name) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, spec, 0, "path too long");
        return -1;
    }
    if (name[0]) {
        /* One named muscle: the pipeline's own selection and build. */
        tow_entry e;
        tow_entry_options none = {.rules = NULL};
        int rc = tow_entry_load(spec, &none, &e);
        tow_muscle *m = calloc(1, sizeof *m);
        int ok = rc == 0 && m && tow_entry_take_model(&e, m) == 0;
        if (!ok)
            tow_entry_errors(&e, diag);
        for (int i = 0; i < e.report.warnings.count; i++)
            tow_diag_add(diag, TOW_DIAG_WARNING, e.report.warnings.items[i].file,
                         e.report.warnings.items[i].line, "%s",
                         e.report.warnings.items[i].message);
        tow_entry_free(&e);
        if (!ok) {
            free(m);
            return -1;
        }
        *models = m;
        return 1;
    }
    tow_msl_file file;
    if (tow_msl_read(path, &file, diag) != 0) {
        tow_msl_free(&file);
        return -1;
    }
    int n = file.muscle_count;
    tow_muscle *m = calloc(n > 0 ? (size_t)n : 1, sizeof *m);
    if (!m) {
        tow_diag_add(diag, TOW_DIAG_ERROR, path, 0, "out of memory");
        tow_msl_free(&file);
        return -1;
    }
    int built = 0, bad = 0;
    for (int i = 0; i < n; i++) {
        if (tow_model_build(&file.muscles[i], &m[built], diag) == 0)
            built++;
        else
            bad = 1;
    }
    tow_msl_free(&file);
    if (bad) {
        tow_entry_free_models(m, built);
        return -1;
    }
    *models = m;
    return built;
}

void tow_entry_free_models(tow_muscle *models, int count)
{
    for (int i = 0; models && i < count; i++)
        tow_muscle_free(&models[i]);
    free(models);
}

int tow_entry_load_one(const char *spec, tow_muscle *model, tow_diag_list *diag)
{
    tow_muscle *models = NULL;
    int n = tow_entry_load_models(spec, &models, diag);
    if (n == 1) {
        *model = models[0];     /* the model moves; only the array is freed */
        free(models);
        return 0;
    }
    if (n > 1)
        tow_diag_add(diag, TOW_DIAG_ERROR, spec, 0, "expected one muscle besides "
                     "defaultmuscle, found %d; name one as %s:NAME", n, spec);
    else if (n == 0)
        tow_diag_add(diag, TOW_DIAG_ERROR, spec, 0, "no muscle besides defaultmuscle");
    tow_entry_free_models(models, n > 0 ? n : 0);
    return -1;
}
