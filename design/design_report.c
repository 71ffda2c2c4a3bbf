/* design_report.c - the designed entry's comment and the reports of
 * `tow design` (tow_design.h), built from the job and its outcome alone. */
#include "tow_design.h"
#include "tow_entry.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Which bound variable i sits at, or NULL. */
static const char *at_bound(const tow_design_space *s, const tow_design_point *p, int i)
{
    double w = s->hi[i] - s->lo[i];
    if (w <= 0)
        return "fixed";
    if (p->v[i] - s->lo[i] <= TOW_DESIGN_ACTIVE_TOL * w)
        return "min";
    if (s->hi[i] - p->v[i] <= TOW_DESIGN_ACTIVE_TOL * w)
        return "max";
    return NULL;
}

static int active(const tow_design_space *s, const tow_design_point *p, int c)
{
    return tow_design_constraint_value(s, p, c) >= -TOW_DESIGN_ACTIVE_TOL;
}

static void print_start_line(FILE *f, const char *indent, const tow_design_start *st)
{
    fprintf(f, "%s%-34s %+.6f", indent, st->name, st->objective);
    if (st->local_run)
        fprintf(f, " -> %+.6f  (%ld evaluations, COBYLA code %d)", st->local_objective,
                st->local_evals, st->nlopt_code);
    fputs(st->legal ? "\n" : "  [broke a rule as given]\n", f);
}

/* The validation field's summary line and rows (text). */
static void print_validation(FILE *f, const char *indent, const tow_design_report *r)
{
    const tow_design_eval *v = &r->outcome->validation;
    if (!r->outcome->have_validation)
        return;
    fprintf(f, "%sValidation (never trained on): %d of %d won, worst pull %+.6f m, mean %+.6f m:\n",
            indent, v->wins, v->opponent_count, v->nominal_worst_pull_m, v->mean_pull_m);
    for (int i = 0; i < v->opponent_count; i++)
        fprintf(f, "%s  %-28s %+.6f  %s\n", indent, r->job->validate.entries[i].id,
                v->nominal_pull_m[i], v->won[i] ? "won" : "lost");
}

/* The pull against each training opponent (as written, then robust when
 * there are variants), then the validation field: as the entry's comment
 * shows them (comment = 1: indented, bare numbers) or the text report (m). */
static void print_pulls(FILE *f, const tow_design_report *r, int comment)
{
    const tow_design_eval *e = &r->outcome->res->best_eval;
    const char *indent = comment ? "     " : "  ", *unit = comment ? "" : " m";
    for (int i = 0; i < e->opponent_count; i++) {
        fprintf(f, "%s%-28s %+.6f%s", indent, r->job->train.entries[i].id, e->nominal_pull_m[i],
                unit);
        if (r->job->problem.variants > 0)
            fprintf(f, "%s%+.6f%s", comment ? " " : "  ", e->pull_m[i], unit);
        fprintf(f, "  %s\n", e->won[i] ? "won" : "lost");
    }
    if (r->outcome->have_validation) {
        fputc('\n', f);
        print_validation(f, comment ? "   " : "", r);
    }
}

/* The comment's opening: the file, the objective, the pull against each opponent. */
static void comment_pulls(FILE *f, const tow_design_report *r, const char *file)
{
    const tow_design_problem *pb = &r->job->problem;
    const tow_design_eval *e = &r->outcome->res->best_eval;
    const tow_design_job_options *a = r->opt;
    const char *obj = tow_design_objective_name(a->objective);
    fprintf(f, "   %s - a tug-of-war entry designed by `tow design` (see docs/design.md).\n\n",
            file);
    fprintf(f, "   Objective (%s): %s pull toward this muscle's own side at t = 1 s over\n"
               "   %d opponent%s = %+.6f; %d of %d matches won as written. Rules: %s.\n",
            obj, !strcmp(obj, "worst") ? "the smallest" : !strcmp(obj, "mean") ? "the mean"
                                                                              : "wins + scaled mean",
            e->opponent_count, e->opponent_count == 1 ? "" : "s", e->objective, e->wins,
            e->opponent_count, a->rules_path ? a->rules_path : "the shipped constraints/rules.txt");
    if (pb->variants > 0)
        fprintf(f, "   Robust: each pull is the smallest of the entry as written and %d copies\n"
                   "   moved by the precision a student writes (as written alone: worst %+.6f).\n",
                pb->variants, e->nominal_worst_pull_m);
    fprintf(f, "\n   Against each opponent (pull toward this muscle's side at t = 1 s, m, as\n"
               "   written%s; the engine mirrors matches exactly, so the same as muscle 1 or 2):\n",
            pb->variants > 0 ? ", then the robust pull" : "");
    print_pulls(f, r, 1);
}

/* The optimum: its constraints, the variables at a bound, derived values,
 * the excitation variables. */
static void comment_optimum(FILE *f, const tow_design_report *r)
{
    const tow_design_space *sp = &r->job->space;
    const tow_design_point *p = &r->outcome->res->best;
    fprintf(f, "\n   Constraints at the optimum (active: within %g %% of the limit):\n",
            100 * TOW_DESIGN_ACTIVE_TOL);
    for (int c = 0; c < sp->constraint_count; c++) {
        const tow_design_constraint *k = &sp->constraints[c];
        fprintf(f, "     %-20s %.9g %s (%s %g): %s, slack %.3g %%\n", k->name,
                tow_design_quantity_value(sp, p, k->quantity), k->unit,
                k->is_max ? "max" : "min", k->limit, active(sp, p, c) ? "ACTIVE" : "inactive",
                -100 * tow_design_constraint_value(sp, p, c));
    }
    fprintf(f, "   Variables at a bound of the search box:\n");
    int any = 0;
    for (int i = 0; i < TOW_DV_ARCH_COUNT; i++) {
        const char *b = at_bound(sp, p, i);
        char name[32];
        if (b) {
            fprintf(f, "     %s = %.9g %s (%s)\n", tow_design_var_name(sp, i, name, sizeof name),
                    p->v[i], tow_design_var_unit(sp, i), b);
            any = 1;
        }
    }
    if (!any)
        fprintf(f, "     none\n");
    fprintf(f, "   Derived: area %.6g cm^2, volume %.6g cm^3, power %.6g W, excitation\n"
               "   integral %.6g s, %d excitation points.\n\n",
            tow_rules_area_cm2(r->rules, p->max_force_N),
            tow_design_quantity_value(sp, p, TOW_DQ_VOLUME),
            tow_design_quantity_value(sp, p, TOW_DQ_POWER),
            tow_design_quantity_value(sp, p, TOW_DQ_EXCITATION_INTEGRAL), p->point_count);
    fprintf(f, "   Excitation variables (family %s, %d variables in all, scaled to [0, 1]\n"
               "   for NLopt):", tow_design_family_name(sp->family), sp->var_count);
    for (int i = TOW_DV_ARCH_COUNT; i < sp->var_count; i++) {
        char name[32];
        fprintf(f, "%s %s %.6g", (i - TOW_DV_ARCH_COUNT) % 4 == 0 ? "\n    " : "",
                tow_design_var_name(sp, i, name, sizeof name), p->v[i]);
    }
}

/* How the search found it: stages, starts, seed and budget. */
static void comment_search(FILE *f, const tow_design_report *r, const char *file)
{
    const tow_design_result *res = r->outcome->res;
    fprintf(f, "\n   How it was found: %s.\n", res->found_by);
    if (res->global_ran)
        fprintf(f, "   Global stage: NLopt ISRES, %ld evaluations (code %d).\n", res->evals_global,
                res->global_code);
    fprintf(f, "   Starts (score as given -> best legal score of the local search from it):\n");
    for (int i = 0; i < res->start_count; i++)
        print_start_line(f, "     ", &res->starts[i]);
    fprintf(f, "   Polish: %ld evaluations; %d epoch%s of at most %d evaluations.\n",
            res->evals_polish, res->epochs, res->epochs == 1 ? "" : "s", TOW_DESIGN_EVALS_DEFAULT);
    fprintf(f, "   Seed %lu, budget %ld evaluations, %ld used.\n", r->opt->seed, r->opt->evals,
            res->evals);
    fprintf(f, "   Check it with: tow check %s\n", file);
}

char *tow_design_report_comment(const tow_design_report *r)
{
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return NULL;
    const char *base = strrchr(r->out, '/');
    const char *file = base ? base + 1 : r->out;
    comment_pulls(f, r, file);
    comment_optimum(f, r);
    comment_search(f, r, file);
    if (fclose(f) != 0) {
        free(buf);
        return NULL;
    }
    return buf;
}

void tow_design_report_text(const tow_design_report *r, FILE *out)
{
    const tow_design_result *res = r->outcome->res;
    const tow_design_eval *e = &res->best_eval;
    const tow_design_problem *pb = &r->job->problem;
    const tow_design_space *sp = pb->space;
    const tow_design_job_options *a = r->opt;
    double search_s = r->outcome->search_s;
    fprintf(out, "%s: legal (%s), objective %s = %+.6f, %d of %d won\n", r->out,
            r->check->valid ? "passes tow check" : "FAILS tow check",
            tow_design_objective_name(a->objective), e->objective, e->wins, e->opponent_count);
    long matches = res->evals * tow_design_matches_per_eval(pb);
    fprintf(out, "search: %ld evaluations (%ld matches) in %.2f s = %.1f evaluations/s (%d "
                 "opponent%s x %d, %d thread%s); %s\n",
            res->evals, matches, search_s,
            search_s > 0 ? (double)res->evals / search_s : 0.0, e->opponent_count,
            e->opponent_count == 1 ? "" : "s", 1 + pb->variants, a->threads,
            a->threads == 1 ? "" : "s", res->found_by);
    fprintf(out, "\nagainst each opponent (pull toward own side at t = 1 s, as written%s):\n",
            pb->variants > 0 ? "; robust" : "");
    print_pulls(out, r, 0);
    fprintf(out, "\nstarts (as given -> after local search):\n");
    for (int i = 0; i < res->start_count; i++)
        if (res->starts[i].local_run || i < 8)
            print_start_line(out, "  ", &res->starts[i]);
    if (res->start_count > 8)
        fprintf(out, "  (%d starts in all; the entry's comment lists every one)\n",
                res->start_count);
    if (res->winning_start >= 0)
        fprintf(out, "winning start: %s\n", res->starts[res->winning_start].name);
    fprintf(out, "\nactive constraints:");
    int any = 0;
    for (int c = 0; c < sp->constraint_count; c++)
        if (active(sp, &res->best, c)) {
            fprintf(out, " %s", sp->constraints[c].name);
            any = 1;
        }
    fprintf(out, "%s\n", any ? "" : " none");
    fprintf(out, "\nsensitivity: objective change when one variable moves -5 %% / +5 %% "
                 "(%ld evaluations)\n", r->outcome->sensitivity_evals);
    fprintf(out, "  %-12s %14s %14s %14s\n", "variable", "value", "-5%", "+5%");
    for (int i = 0; i < sp->var_count; i++) {
        const tow_design_sensitivity *row = &r->outcome->rows[i];
        fprintf(out, "  %-12s %14.6g", row->name, row->value);
        for (int d = 0; d < 2; d++) {
            static const char *word[] = {"", "(zero)", "(bound)", "(illegal)"};
            if (row->status[d] == TOW_SENS_LEGAL)
                fprintf(out, " %+14.6f", row->delta[d]);
            else
                fprintf(out, " %14s", word[row->status[d]]);
        }
        fputc('\n', out);
    }
    for (int i = 0; i < sp->var_count; i++)
        for (int d = 0; d < 2; d++)
            if (r->outcome->rows[i].status[d] == TOW_SENS_ILLEGAL || r->outcome->rows[i].status[d] == TOW_SENS_BOUND)
                fprintf(out, "  %s %s5 %%: %s\n", r->outcome->rows[i].name, d ? "+" : "-", r->outcome->rows[i].why[d]);
    fprintf(out, "wrote %s%s%s%s\n", r->out, r->plot ? " and " : "",
            r->plot ? r->plot : "", r->plot ? ".png/.svg" : "");
}

/* Shorthands for the builder: every result checked, one failure fails the
 * document (json_real as jansson writes it, so a -0 pull stays -0.0). */
#define SET(o, k, v) tow_json_set(&b, (o), (k), (v))
#define ADD(a, v) tow_json_append(&b, (a), (v))

static json_t *pulls_json(tow_json *bp, const tow_design_field *field, const tow_design_eval *e,
                          int robust)
{
    tow_json b = {0};
    json_t *opp = tow_json_array(&b);
    for (int i = 0; i < e->opponent_count; i++) {
        json_t *x = ADD(opp, tow_json_object(&b));
        SET(x, "id", json_string(field->entries[i].id));
        SET(x, "pull_m", json_real(e->nominal_pull_m[i]));
        if (robust)
            SET(x, "robust_pull_m", json_real(e->pull_m[i]));
        SET(x, "won", json_boolean(e->won[i]));
    }
    bp->failed |= b.failed;
    return opp;
}

static void starts_json(tow_json *bp, json_t *o, const tow_design_result *res)
{
    tow_json b = {0};
    json_t *starts = SET(o, "starts", tow_json_array(&b));
    for (int i = 0; i < res->start_count; i++) {
        const tow_design_start *st = &res->starts[i];
        json_t *x = ADD(starts, tow_json_object(&b));
        SET(x, "name", json_string(st->name));
        SET(x, "objective", json_real(st->objective));
        SET(x, "legal", json_boolean(st->legal));
        SET(x, "local_objective", st->local_run && isfinite(st->local_objective)
                                      ? json_real(st->local_objective) : json_null());
        SET(x, "local_evals", json_integer(st->local_evals));
    }
    SET(o, "winning_start", res->winning_start >= 0
                                ? json_string(res->starts[res->winning_start].name) : json_null());
    bp->failed |= b.failed;
}

static void sensitivity_json(tow_json *bp, json_t *o, const tow_design_report *r)
{
    tow_json b = {0};
    json_t *sens = SET(o, "sensitivity", tow_json_array(&b));
    for (int i = 0; i < r->job->space.var_count; i++) {
        const tow_design_sensitivity *row = &r->outcome->rows[i];
        json_t *x = ADD(sens, tow_json_object(&b));
        SET(x, "variable", json_string(row->name));
        SET(x, "value", json_real(row->value));
        for (int d = 0; d < 2; d++)
            SET(x, d ? "plus5" : "minus5", row->status[d] == TOW_SENS_LEGAL
                                               ? json_real(row->delta[d])
                                               : json_string(row->why[d]));
    }
    bp->failed |= b.failed;
}

/* The answer: its scores, pulls, validation, variables, excitation. */
static void answer_json(tow_json *bp, json_t *o, const tow_design_report *r)
{
    tow_json b = {0};
    const tow_design_outcome *oc = r->outcome;
    const tow_design_eval *e = &oc->res->best_eval;
    const tow_design_space *sp = &r->job->space;
    const tow_design_point *p = &oc->res->best;
    SET(o, "file", json_string(r->out));
    SET(o, "legal", json_boolean(r->check->valid));
    SET(o, "objective", json_string(tow_design_objective_name(r->opt->objective)));
    SET(o, "objective_value", json_real(e->objective));
    SET(o, "worst_pull_m", json_real(e->nominal_worst_pull_m));
    SET(o, "robust_worst_pull_m", json_real(e->worst_pull_m));
    SET(o, "wins", json_integer(e->wins));
    SET(o, "family", json_string(tow_design_family_name(sp->family)));
    SET(o, "variants", json_integer(r->job->problem.variants));
    SET(o, "opponents", pulls_json(&b, &r->job->train, e, r->job->problem.variants > 0));
    if (oc->have_validation) {
        json_t *v = SET(o, "validation", tow_json_object(&b));
        SET(v, "wins", json_integer(oc->validation.wins));
        SET(v, "count", json_integer(oc->validation.opponent_count));
        SET(v, "worst_pull_m", json_real(oc->validation.nominal_worst_pull_m));
        SET(v, "mean_pull_m", json_real(oc->validation.mean_pull_m));
        SET(v, "opponents", pulls_json(&b, &r->job->validate, &oc->validation, 0));
    }
    json_t *vars = SET(o, "variables", tow_json_object(&b));
    char name[32];
    for (int i = 0; i < sp->var_count; i++)
        SET(vars, tow_design_var_name(sp, i, name, sizeof name), json_real(p->v[i]));
    json_t *exc = SET(o, "excitation", tow_json_array(&b));
    for (int i = 0; i < p->point_count; i++)
        ADD(exc, json_pack("[f,f]", p->point_t_s[i], p->point_u[i]));
    json_t *act = SET(o, "active_constraints", tow_json_array(&b));
    for (int c = 0; c < sp->constraint_count; c++)
        if (active(sp, p, c))
            ADD(act, json_string(sp->constraints[c].name));
    bp->failed |= b.failed;
}

char *tow_design_report_json(const tow_design_report *r)
{
    tow_json b = {0};
    const tow_design_result *res = r->outcome->res;
    const tow_design_job_options *a = r->opt;
    double search_s = r->outcome->search_s;
    json_t *o = tow_json_object(&b);
    answer_json(&b, o, r);
    starts_json(&b, o, res);
    SET(o, "found_by", json_string(res->found_by));
    SET(o, "seed", json_integer((json_int_t)a->seed));
    SET(o, "evals_budget", json_integer(a->evals));
    SET(o, "evals", json_integer(res->evals));
    SET(o, "matches", json_integer(res->evals * tow_design_matches_per_eval(&r->job->problem)));
    SET(o, "batches", json_integer(res->batches));
    SET(o, "evals_global", json_integer(res->evals_global));
    SET(o, "evals_polish", json_integer(res->evals_polish));
    SET(o, "epochs", json_integer(res->epochs));
    SET(o, "seconds", json_real(search_s));
    SET(o, "evals_per_s", json_real(search_s > 0 ? (double)res->evals / search_s : 0.0));
    SET(o, "threads", json_integer(a->threads));
    sensitivity_json(&b, o, r);
    return tow_json_dump(&b, o, JSON_INDENT(2) | JSON_REAL_PRECISION(12));
}

int tow_design_write_entry(const char *path, const char *text, const tow_rules *rules,
                           tow_entry *chk, FILE *err)
{
    tow_diag_list diag = {0};
    char kept[4400] = "";
    int rc = tow_write_file(path, text, strlen(text), TOW_REPLACE_BACKUP, kept, sizeof kept,
                            NULL, &diag);
    tow_diag_print(&diag, err);
    tow_diag_free(&diag);
    if (rc != 0)
        return 2;
    if (kept[0])
        fprintf(err, "tow design: the previous %s is kept as %s\n", path, kept);
    tow_entry_options judge = {rules};
    if (tow_entry_load(path, &judge, chk) != 0 || !chk->report.valid) {
        fprintf(err, "tow design: internal error: the written entry %s does not pass the "
                     "check (see tow check %s)\n", path, path);
        return 1;
    }
    return 0;
}
