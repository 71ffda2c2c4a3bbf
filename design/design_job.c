/* design_job.c - the setup `tow design` and `tow metagame` share, and the
 * search of `tow design` with what its reports need (tow_design.h): the
 * front ends parse options into a tow_design_job_options and print. */
#include "tow_design.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>
#include <time.h>

int tow_design_name_check(const char *name, char *why, size_t why_size)
{
    for (const char *ch = name; *ch; ch++)
        if (!((*ch >= 'A' && *ch <= 'Z') || (*ch >= 'a' && *ch <= 'z') ||
              (*ch >= '0' && *ch <= '9') || *ch == '_' || *ch == '-' || *ch == '.')) {
            snprintf(why, why_size, "may hold only letters, digits, '_', '-' and '.'");
            return -1;
        }
    if (!strcmp(name, "defaultmuscle")) {
        snprintf(why, why_size, "defaultmuscle is SIMM's inherited-values muscle");
        return -1;
    }
    return 0;
}

void tow_design_job_options_default(tow_design_job_options *o)
{
    memset(o, 0, sizeof *o);
    o->archetypes = -1;
    o->objective = TOW_DESIGN_OBJ_WORST;
    o->evals = TOW_DESIGN_EVALS_DEFAULT;
    o->seed = 1;
    o->family = TOW_EXC_TRAIN;
    o->variants = TOW_DESIGN_VARIANTS_DEFAULT;
    tow_design_options d;
    tow_design_options_default(&d);
    o->global_fraction = d.global_fraction;
    o->local_starts = d.local_starts;
    o->name = "designed";
    o->threads = tow_match_default_threads();
    o->digits = TOW_DESIGN_DIGITS_DEFAULT;
}

/* The training and validation fields: the default population (archetypes
 * and the shipped designs) without against, else the paths given. */
static int load_fields(tow_design_job *job, const tow_design_job_options *o,
                       const tow_rules *rules, tow_diag_list *diag)
{
    char house[4096] = "";
    const char *h = tow_rules_find_data("house.msl", house, sizeof house) == 0 ? house : NULL;
    int rc = 0;
    if (o->against_count == 0) {
        int n = o->archetypes >= 0 ? o->archetypes : TOW_DESIGN_ARCHETYPES_DEFAULT;
        rc = tow_design_field_add_archetypes(&job->train, rules, n, diag);
        if (rc == 0 && tow_design_field_add_shipped(&job->train, rules, diag) < 0)
            rc = -1;
    } else {
        for (int i = 0; rc == 0 && i < o->against_count; i++)
            rc = tow_design_field_add_path(&job->train, rules, o->against[i], h, diag);
        if (rc == 0 && o->archetypes > 0)
            rc = tow_design_field_add_archetypes(&job->train, rules, o->archetypes, diag);
    }
    for (int i = 0; rc == 0 && i < o->validate_count; i++)
        rc = tow_design_field_add_path(&job->validate, rules, o->validate[i], h, diag);
    if (rc != 0)
        return TOW_DESIGN_JOB_FAILED;
    if (job->train.count == 0)
        return TOW_DESIGN_JOB_NO_OPPONENT;
    if (o->validate_count > 0 && job->validate.count == 0)
        return TOW_DESIGN_JOB_NO_VALIDATE;
    tow_design_field_finish(&job->train);
    tow_design_field_finish(&job->validate);
    return 0;
}

int tow_design_job_init(tow_design_job *job, const tow_design_job_options *o,
                        const tow_rules *rules, tow_diag_list *diag)
{
    memset(job, 0, sizeof *job);
    tow_design_field_init(&job->train);
    tow_design_field_init(&job->validate);
    if (tow_design_space_init(&job->space, rules, o->family, o->shape, diag) != 0)
        return TOW_DESIGN_JOB_FAILED;
    int rc = load_fields(job, o, rules, diag);
    if (rc != 0)
        return rc;
    tow_design_problem *pb = &job->problem;
    pb->space = &job->space;
    pb->opponents = job->train.entries;
    pb->opponent_count = job->train.count;
    pb->objective = o->objective;
    pb->variants = o->variants;
    pb->variant_seed = (uint64_t)o->seed;
    pb->threads = o->threads;
    pb->name = o->name;
    tow_design_options_default(&job->search);
    job->search.evals = o->evals;
    job->search.seed = o->seed;
    job->search.global_fraction = o->global_fraction;
    job->search.local_starts = o->local_starts;
    job->digits = o->digits;
    return 0;
}

void tow_design_job_free(tow_design_job *job)
{
    tow_design_field_free(&job->train);
    tow_design_field_free(&job->validate);
}

int tow_design_job_start_point(const tow_design_job *job, const char *path,
                               tow_design_point *p, char *why, size_t why_size,
                               tow_diag_list *diag)
{
    tow_muscle start;
    if (tow_entry_load_one(path, &start, diag) != 0)
        return -1;
    int moved = tow_design_point_from_model(&job->space, &start, p, why, why_size);
    tow_muscle_free(&start);
    return moved < 0 ? -2 : moved;
}

double tow_design_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int tow_design_job_run(const tow_design_job *job, tow_design_outcome *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    if (!(out->res = calloc(1, sizeof *out->res)))
        return TOW_DESIGN_RUN_MEMORY;
    double t0 = tow_design_now_s();
    int run = tow_design_run(&job->problem, &job->search, out->res, diag);
    out->search_s = tow_design_now_s() - t0;
    if (run != 0)
        return TOW_DESIGN_RUN_FAILED;
    if (tow_design_write_point(&job->problem, &out->res->best, job->digits, &out->written) != 0)
        return TOW_DESIGN_RUN_MEMORY;
    out->sensitivity_evals = tow_design_sensitivity_table(&job->problem, &out->res->best,
                                                          out->res->best_eval.objective, out->rows);
    if (out->sensitivity_evals < 0)
        return TOW_DESIGN_RUN_MEMORY;
    if (job->validate.count == 0)
        return 0;
    /* The answer as written (no variants: the file itself, as a tournament
     * would play it) against the field it never trained on. */
    tow_design_problem pb = job->problem;
    pb.opponents = job->validate.entries;
    pb.opponent_count = job->validate.count;
    pb.variants = 0;
    tow_design_point both[2] = {out->written.point, out->res->best};
    tow_design_eval ev[2];
    memset(ev, 0, sizeof ev);
    if (tow_design_evaluate_batch(&pb, both, 2, ev) != 0)
        return TOW_DESIGN_RUN_MEMORY;
    out->validation = ev[0];
    out->validation_unrounded = ev[1];
    out->have_validation = 1;
    return 0;
}

void tow_design_outcome_free(tow_design_outcome *out)
{
    if (out->have_validation) {
        tow_design_eval_free(&out->validation);
        tow_design_eval_free(&out->validation_unrounded);
    }
    tow_design_written_free(&out->written);
    if (out->res)
        tow_design_result_free(out->res);
    free(out->res);
    memset(out, 0, sizeof *out);
}

void tow_design_progress_line_init(tow_design_progress_line *p, const char *prefix)
{
    memset(p, 0, sizeof *p);
    p->prefix = prefix;
    p->tty = isatty(fileno(stderr));
    p->last_tenth = -1;
}

void tow_design_progress_print(const tow_design_progress *p, void *ctx)
{
    tow_design_progress_line *ps = ctx;
    double t = tow_design_now_s();
    long tenth = p->budget > 0 ? 10 * p->evals / p->budget : 0;
    int stage_changed = ps->last_stage != p->stage;
    if (ps->tty ? !(stage_changed || t - ps->last_s >= 0.2)
                : !(stage_changed || tenth != ps->last_tenth))
        return;
    ps->last_s = t;
    ps->last_tenth = tenth;
    ps->last_stage = p->stage;
    fprintf(stderr, "%s%s: %5ld/%ld evaluations  %-22.22s %-26.26s best %+.6f%s",
            ps->tty ? "\r" : "", ps->prefix, p->evals, p->budget, p->stage,
            p->start ? p->start : "", p->best_objective, ps->tty ? "" : "\n");
    fflush(stderr);
}
