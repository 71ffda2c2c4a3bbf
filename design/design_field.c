/* design_field.c - an opponent field for the design search and the
 * metagame (tow_design.h): files, folders, generated archetypes and the
 * shipped strong designs, each through the entry pipeline.
 *
 * An opponent is what a tournament would play: the pipeline's verdict
 * decides, and one that breaks a rule is skipped with a warning (a
 * tournament would disqualify it, so it is nobody's opponent). The text of
 * every member is kept, so the metagame can write its population out. */
#include "tow_design.h"
#include "tow_entry.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

void tow_design_field_init(tow_design_field *f)
{
    memset(f, 0, sizeof *f);
}

void tow_design_field_free(tow_design_field *f)
{
    for (int i = 0; i < f->count; i++) {
        tow_muscle_free(&f->models[i]);
        free(f->texts[i]);
        free(f->sources[i]);
    }
    free(f->models);
    free(f->entries);
    free(f->texts);
    free(f->sources);
    memset(f, 0, sizeof *f);
}

static int grow(tow_design_field *f)
{
    if (f->count < f->cap)
        return 0;
    int cap = f->cap ? 2 * f->cap : 32;
    tow_muscle *m = realloc(f->models, (size_t)cap * sizeof *m);
    if (m) f->models = m;
    tow_bracket_entry *e = realloc(f->entries, (size_t)cap * sizeof *e);
    if (e) f->entries = e;
    char **t = realloc(f->texts, (size_t)cap * sizeof *t);
    if (t) f->texts = t;
    char **s = realloc(f->sources, (size_t)cap * sizeof *s);
    if (s) f->sources = s;
    if (!m || !e || !t || !s)
        return -1;
    f->cap = cap;
    return 0;
}

static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    return a && b && stat(a, &sa) == 0 && stat(b, &sb) == 0 && sa.st_dev == sb.st_dev &&
           sa.st_ino == sb.st_ino;
}

/* Take a built, legal entry into the field (its model moves). */
static int push(tow_design_field *f, tow_entry *en, const char *id, const char *file,
                const char *source, int reference)
{
    if (grow(f) != 0)
        return -1;
    char *text = strdup(en->text ? en->text : "");
    char *src = strdup(source ? source : "");
    if (!text || !src) {
        free(text);
        free(src);
        return -1;
    }
    tow_entry_take_model(en, &f->models[f->count]);
    tow_bracket_entry *e = &f->entries[f->count];
    char clean[TOW_ENTRY_ID_MAX];
    tow_entry_make_id(id, clean, sizeof clean);
    tow_match_entrant(e, clean, file, &f->models[f->count], NULL);
    e->muscle = NULL;           /* tow_design_field_finish points it: models may still move */
    e->reference = reference;   /* the house plays oriented as in a qualifying pull */
    f->texts[f->count] = text;
    f->sources[f->count] = src;
    f->count++;
    return 0;
}

int tow_design_field_add_text(tow_design_field *f, const tow_rules *rules, const char *id,
                              const char *file, const char *text, const char *source,
                              tow_diag_list *diag)
{
    tow_entry_options opt = {.rules = rules};
    tow_entry en;
    if (tow_entry_load_text(file, text, (long)strlen(text), NULL, NULL, &opt, &en) != 0) {
        tow_entry_free(&en);
        return -1;
    }
    int rc = 0;
    if (!en.report.valid) {
        tow_entry_errors(&en, diag);
        tow_diag_add(diag, TOW_DIAG_WARNING, file, 0,
                     "opponent skipped: it breaks the rules (see tow check)");
        f->skipped++;
        rc = 1;
    } else if (push(f, &en, id, file, source, 0) != 0) {
        rc = -1;
    }
    tow_entry_free(&en);
    return rc;
}

static int add_file(tow_design_field *f, const tow_rules *rules, const char *spec,
                    const char *house, tow_diag_list *diag)
{
    tow_entry_options opt = {.rules = rules};
    tow_entry en;
    if (tow_entry_load(spec, &opt, &en) != 0) {
        tow_entry_free(&en);
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: out of memory");
        return -1;
    }
    int rc = 0;
    if (!en.report.valid && !en.text) {
        tow_entry_errors(&en, diag);
        rc = -1;                        /* cannot be read at all: the caller's mistake */
    } else if (!en.report.valid) {
        tow_diag_add(diag, TOW_DIAG_WARNING, spec, 0,
                     "opponent skipped: it breaks the rules (see tow check %s)", spec);
        f->skipped++;
    } else {
        const char *base = strrchr(en.path, '/');
        base = base ? base + 1 : en.path;
        char id[TOW_ENTRY_ID_MAX];
        tow_entry_make_id(base, id, sizeof id);
        rc = push(f, &en, id, base, spec, same_file(en.path, house));
    }
    tow_entry_free(&en);
    return rc;
}

static int add_dir(tow_design_field *f, const tow_rules *rules, const char *dir,
                   const char *house, tow_diag_list *diag)
{
    tow_entry_options opt = {.rules = rules};
    tow_field fd;
    if (tow_field_load(dir, &opt, NULL, NULL, &fd, diag) != 0)
        return -1;
    int rc = 0;
    for (int i = 0; i < fd.excluded_count; i++) {
        tow_diag_add(diag, TOW_DIAG_WARNING, NULL, 0, "opponent %s/%s skipped: %s", dir,
                     fd.excluded[i].file, fd.excluded[i].reason_count ? fd.excluded[i].reasons[0]
                                                                      : "it does not play");
        f->skipped++;
    }
    for (int i = 0; rc == 0 && i < fd.entrant_count; i++) {
        char path[PATH_MAX + 300];
        const char *file = fd.entrants[i].entry.path;
        const char *base = strrchr(file, '/');
        snprintf(path, sizeof path, "%s", file);
        rc = push(f, &fd.entrants[i].entry, fd.entrants[i].id, base ? base + 1 : file, path,
                  same_file(file, house));
    }
    tow_field_free(&fd);
    return rc;
}

int tow_design_field_add_path(tow_design_field *f, const tow_rules *rules, const char *path,
                              const char *house, tow_diag_list *diag)
{
    struct stat st;
    if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
        return add_dir(f, rules, path, house, diag);
    return add_file(f, rules, path, house, diag);
}

int tow_design_field_add_archetypes(tow_design_field *f, const tow_rules *rules, int count,
                                    tow_diag_list *diag)
{
    for (int i = 0; i < count; i++) {
        char id[TOW_ENTRY_ID_MAX], file[TOW_ENTRY_ID_MAX + 8];
        char *text = tow_design_archetype_text(rules, i, id, sizeof id);
        if (!text) {
            tow_diag_add(diag, TOW_DIAG_WARNING, NULL, 0,
                         "design: archetype %d does not fit these rules; left out", i + 1);
            continue;
        }
        snprintf(file, sizeof file, "%s.msl", id);
        int rc = tow_design_field_add_text(f, rules, id, file, text, "archetype", diag);
        free(text);
        if (rc < 0)
            return -1;
    }
    return 0;
}

int tow_design_field_add_shipped(tow_design_field *f, const tow_rules *rules,
                                 tow_diag_list *diag)
{
    char dir[PATH_MAX];
    if (tow_rules_find_data("population", dir, sizeof dir) != 0)
        return 0;
    int before = f->count;
    if (add_dir(f, rules, dir, NULL, diag) != 0)
        return -1;
    for (int i = before; i < f->count; i++) {
        free(f->sources[i]);
        f->sources[i] = strdup("shipped");
        if (!f->sources[i])
            return -1;
    }
    return f->count - before;
}

int tow_design_field_default(tow_design_field *f, const tow_rules *rules, tow_diag_list *diag)
{
    if (tow_design_field_add_archetypes(f, rules, TOW_DESIGN_ARCHETYPES_DEFAULT, diag) != 0)
        return -1;
    return tow_design_field_add_shipped(f, rules, diag) < 0 ? -1 : 0;
}

void tow_design_field_finish(tow_design_field *f)
{
    if (f->count == 0)
        return;
    char (*ids)[TOW_BRACKET_ID_MAX] = malloc((size_t)f->count * sizeof *ids);
    for (int i = 0; i < f->count; i++) {
        f->entries[i].muscle = &f->models[i];
        if (ids)
            memcpy(ids[i], f->entries[i].id, sizeof ids[i]);
    }
    if (!ids)
        return;                         /* ids stay as given: still playable */
    if (tow_entry_unique_ids(ids, f->count) == 0)
        for (int i = 0; i < f->count; i++)
            memcpy(f->entries[i].id, ids[i], sizeof ids[i]);
    free(ids);
}
