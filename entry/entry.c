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

/* A rule result appended to a report the checker made: the pipeline's own
 * findings (reader failure, builder refusals, the muscle selection) go into
 * the same list with the same fields. */
static int add_violation(tow_check_report *r, tow_rule_id rule, const char *file, int line,
                         const char *message)
{
    if (r->result_count == r->result_capacity) {
        int cap = r->result_capacity ? 2 * r->result_capacity : 16;
        tow_check_result *items = realloc(r->results, (size_t)cap * sizeof *items);
        if (!items)
            return -1;
        r->results = items;
        r->result_capacity = cap;
    }
    tow_check_result *x = &r->results[r->result_count];
    memset(x, 0, sizeof *x);
    x->rule = rule;
    x->status = TOW_CHECK_FAIL;
    x->value = x->min = x->max = x->limit = NAN;
    x->unit = "";
    x->file = file ? strdup(file) : NULL;
    x->line = line;
    x->message = strdup(message ? message : "broken");
    if (!x->message || (file && !x->file)) {
        free(x->file);
        free(x->message);
        return -1;
    }
    r->result_count++;
    r->violation_count++;
    r->valid = 0;
    return 0;
}

static int start_report(tow_check_report *r, const char *path)
{
    memset(r, 0, sizeof *r);
    r->derived.area_cm2 = r->derived.volume_cm3 = r->derived.vmax_per_s = NAN;
    r->derived.power_W = r->derived.excitation_integral_s = NAN;
    r->path = strdup(path ? path : "(entry)");
    return r->path ? 0 : -1;
}

/* The reader's errors as `unreadable` violations, its warnings kept. */
static int unreadable(tow_check_report *r, const char *path, const tow_diag_list *diag)
{
    r->read_failed = 1;
    int rc = 0;
    for (int i = 0; i < diag->count; i++) {
        const tow_diag *d = &diag->items[i];
        if (d->level == TOW_DIAG_ERROR)
            rc |= add_violation(r, TOW_RULE_UNREADABLE, d->file ? d->file : path, d->line,
                                d->message);
        else
            tow_diag_add(&r->warnings, TOW_DIAG_WARNING, d->file, d->line, "%s", d->message);
    }
    if (r->violation_count == 0)
        rc |= add_violation(r, TOW_RULE_UNREADABLE, path, 0, "the file cannot be read");
    return rc;
}

/* Warnings of one stage appended to the report's, errors left out. */
static void keep_warnings(tow_check_report *r, const tow_diag_list *diag, int prepend)
{
    tow_diag_list w = {0};
    for (int i = 0; i < diag->count; i++) {
        const tow_diag *d = &diag->items[i];
        if (d->level == TOW_DIAG_WARNING)
            tow_diag_add(&w, TOW_DIAG_WARNING, d->file, d->line, "%s", d->message);
    }
    if (prepend) {
        tow_diag_move(&w, &r->warnings);
        r->warnings = w;
    } else {
        tow_diag_move(&r->warnings, &w);
        tow_diag_free(&w);
    }
}

/* The optional rule activation_integral, judged on the built model (the
 * activation is simulated, which the pure checker never does). */
static int judge_activation(tow_check_report *r, const tow_rules *rules, const tow_muscle *m)
{
    const tow_rules_range *lim = &rules->activation_integral_s;
    if (!lim->has_max)
        return 0;
    int i = 0;
    const tow_check_result *exc = tow_check_find(r, TOW_RULE_EXCITATION_INTEGRAL, &i);
    const char *file = exc ? exc->file : r->path;
    int line = exc ? exc->line : 0;
    double v;
    tow_diag_list d = {0};
    int rc = tow_rules_activation_integral_s(rules, m, &v, &d);
    char msg[600];
    if (rc != 0) {
        snprintf(msg, sizeof msg, "activation integral: %s",
                 d.count ? d.items[0].message : "cannot be computed");
        tow_diag_free(&d);
        return add_violation(r, TOW_RULE_ACTIVATION_INTEGRAL, file, line, msg);
    }
    tow_diag_free(&d);
    char sv[64], sl[64];
    tow_format_pair(sv, sl, sizeof sv, v, lim->max, 4);
    int ok = tow_rules_in_range(rules, lim, v);
    snprintf(msg, sizeof msg, "activation integral %s s %s %s s (from %g to %g s, activation "
             "from 0 at the start of the match)", sv, ok ? "<=" : ">", sl,
             rules->excitation_from_s, rules->excitation_to_s);
    if (!ok) {
        if (add_violation(r, TOW_RULE_ACTIVATION_INTEGRAL, file, line, msg) != 0)
            return -1;
        r->results[r->result_count - 1].value = v;
        r->results[r->result_count - 1].limit = lim->max;
        r->results[r->result_count - 1].max = lim->max;
        r->results[r->result_count - 1].unit = "s";
        return 0;
    }
    if (add_violation(r, TOW_RULE_ACTIVATION_INTEGRAL, file, line, msg) != 0)
        return -1;
    /* a pass: the same record, with its status */
    tow_check_result *x = &r->results[r->result_count - 1];
    x->status = TOW_CHECK_PASS;
    x->value = v;
    x->max = lim->max;
    x->unit = "s";
    r->violation_count--;
    r->valid = r->violation_count == 0 && !r->read_failed;
    return 0;
}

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
        *oom |= add_violation(r, TOW_RULE_ONE_MUSCLE, f->path, 0, msg);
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
    *oom |= add_violation(r, TOW_RULE_ONE_MUSCLE, f->path, f->muscle_count > 1
                          ? f->muscles[1].where.line : 0, msg);
    return -1;
}

/* The builder's refusals as `model` violations: anything it cannot build
 * is illegal, with its file and line. */
static int builder_errors(tow_check_report *r, const tow_diag_list *diag, const char *path)
{
    int rc = 0, added = 0;
    for (int i = 0; i < diag->count; i++) {
        const tow_diag *d = &diag->items[i];
        if (d->level != TOW_DIAG_ERROR)
            continue;
        rc |= add_violation(r, TOW_RULE_MODEL, d->file ? d->file : path, d->line, d->message);
        added++;
    }
    if (!added)
        rc |= add_violation(r, TOW_RULE_MODEL, path, 0, "the model cannot be built");
    return rc;
}

static int judge(const tow_entry_options *opt, int read_rc, tow_msl_file *file,
                 tow_diag_list *diag, tow_entry *e)
{
    tow_check_report *r = &e->report;
    int oom = 0;
    if (read_rc != 0) {
        memset(r, 0, sizeof *r);
        oom |= start_report(r, e->path) | unreadable(r, e->path, diag);
        return oom ? -1 : 0;
    }
    /* The checker judges one muscle: the selected one, alone, as if the
     * file held only it (a real SIMM model holds dozens). */
    memset(r, 0, sizeof *r);
    int k = e->select || file->muscle_count != 1 ? -2 : 0;
    tow_check_report pre;
    memset(&pre, 0, sizeof pre);
    if (k == -2) {
        oom |= start_report(&pre, e->path);
        k = selected_muscle(&pre, file, e->select, &oom);
    }
    if (k < 0) {
        *r = pre;
        r->file_count = file->file_count;
        keep_warnings(r, diag, 1);
        return oom ? -1 : 0;
    }
    tow_check_report_free(&pre);
    tow_msl_file view = *file;
    view.muscle_count = 1;
    view.muscles = &file->muscles[k];
    if (opt && opt->rules) {
        if (tow_check_msl(opt->rules, &view, r) != 0)
            oom = 1;
    } else {
        oom |= start_report(r, e->path);
        r->file_count = file->file_count;
        r->valid = 1;
        if (file->muscles[k].name && !(r->muscle = strdup(file->muscles[k].name)))
            oom = 1;
    }
    keep_warnings(r, diag, 1);
    /* Build whatever the checker said. A refusal of an entry the checker
     * passed is its one violation; one the checker already failed keeps the
     * checker's reasons (the builder would mostly repeat them). */
    tow_diag_list bdiag = {0};
    if (tow_model_build(&file->muscles[k], &e->model, &bdiag) == 0) {
        e->built = 1;
        if (opt && opt->rules)
            oom |= judge_activation(r, opt->rules, &e->model);
    } else if (r->violation_count == 0) {
        oom |= builder_errors(r, &bdiag, e->path);
    }
    keep_warnings(r, &bdiag, 0);
    tow_diag_free(&bdiag);
    if (r->violation_count > 0 || oom) {
        r->valid = 0;
        if (e->built) {
            tow_muscle_free(&e->model);
            e->built = 0;
        }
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
        start_report(&out->report, name);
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
        start_report(&out->report, spec);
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
    int rc = add_violation(&e->report, TOW_RULE_ONE_MUSCLE, e->path, 0, msg);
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
        tow_entry_options none = {NULL};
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
