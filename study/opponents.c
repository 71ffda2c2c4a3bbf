/* opponents.c - whom an entry meets outside a competition (tow_study.h):
 * the house muscle, then a folder's entrants or one file. `tow report`
 * and the live editor both load them here, so the two agree on who plays,
 * on what is left out (the entry itself) and on what an unusable opponent
 * is told. */
#include "tow_study.h"

#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* A folder's entrant that is the entry itself: the same file (the one
 * being edited, whatever it holds now) or the same bytes. */
static int is_skipped(const tow_opponents_options *opt, const char *skip_real,
                      const tow_field_entrant *fe)
{
    char real[PATH_MAX];
    if (skip_real[0] && fe->entry.path && realpath(fe->entry.path, real) &&
        !strcmp(real, skip_real))
        return 1;
    return opt->skip_sha256 && !strcmp(fe->entry.sha256, opt->skip_sha256);
}

int tow_opponents_load(const tow_opponents_options *opt, tow_opponents *out,
                       tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    if (tow_house_load(opt->house_path, out->house_path, sizeof out->house_path,
                       &out->house_model, &out->house, diag) != 0)
        return -1;
    out->have_house = 1;
    const char *against = opt->against;
    tow_entry_options eo = {.rules = opt->rules};
    struct stat st;
    int n = 1;
    if (against && stat(against, &st) == 0 && S_ISDIR(st.st_mode)) {
        if (tow_field_load(against, &eo, NULL, NULL, &out->field, diag) != 0) {
            tow_opponents_free(out);
            return -1;
        }
        out->have_field = 1;
        n += out->field.entrant_count;
    } else if (against) {
        if (tow_entry_load(against, &eo, &out->single) != 0 || !out->single.report.valid) {
            tow_entry_errors(&out->single, diag);
            tow_diag_add(diag, TOW_DIAG_ERROR, against, 0, "this opponent cannot play: fix it, "
                         "or give another with --against");
            tow_entry_free(&out->single);
            tow_opponents_free(out);
            return -1;
        }
        out->have_single = 1;
        n++;
    }
    out->list = calloc((size_t)n, sizeof *out->list);
    if (!out->list) {
        tow_opponents_free(out);
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "out of memory");
        return -1;
    }
    out->list[out->count++] = out->house;
    char skip_real[PATH_MAX] = "";
    if (opt->skip_path && !realpath(opt->skip_path, skip_real))
        skip_real[0] = '\0';
    int kept = 0;
    for (int i = 0; out->have_field && i < out->field.entrant_count; i++) {
        tow_field_entrant *fe = &out->field.entrants[i];
        if (is_skipped(opt, skip_real, fe))
            continue;
        if (opt->max_count > 0 && kept == opt->max_count)
            break;
        tow_bracket_entry_init(&out->list[out->count++], fe->id, &fe->entry);
        kept++;
    }
    if (out->have_single) {
        char id[TOW_ENTRY_ID_MAX];
        tow_entry_make_id(tow_path_file_name(against, NULL), id, sizeof id);
        tow_bracket_entry_init(&out->list[out->count++], id, &out->single);
    }
    return 0;
}

void tow_opponents_free(tow_opponents *o)
{
    free(o->list);
    if (o->have_field)
        tow_field_free(&o->field);
    if (o->have_single)
        tow_entry_free(&o->single);
    if (o->have_house)
        tow_muscle_free(&o->house_model);
    memset(o, 0, sizeof *o);
}
