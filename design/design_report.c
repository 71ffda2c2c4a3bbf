/* design_report.c - the designed entry's comment and the reports of
 * `tow design` (tow_design.h), built from the job and its outcome alone. */
#include "tow_design.h"
#include "tow_entry.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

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
    const tow_design_eval *u = &r->outcome->validation_unrounded;
    fprintf(f, "%sValidation (never trained on): %d of %d won, worst pull %+.6f m, mean %+.6f m\n"
               "%s(before rounding: %d won, worst %+.6f m, mean %+.6f m):\n",
            indent, v->wins, v->opponent_count, v->nominal_worst_pull_m, v->mean_pull_m, indent,
            u->wins, u->nominal_worst_pull_m, u->mean_pull_m);
    for (int i = 0; i < v->opponent_count; i++)
        fprintf(f, "%s  %-28s %+.6f %+.6f  %s\n", indent, r->job->validate.entries[i].id,
                v->nominal_pull_m[i], u->nominal_pull_m[i], v->won[i] ? "won" : "lost");
}

/* The pull against each training opponent: the written file's, then the
 * unrounded answer's (both as written, no variants), then the validation
 * field: as the entry's comment shows them (comment = 1: indented, bare
 * numbers) or the text report (m). */
static void print_pulls(FILE *f, const tow_design_report *r, int comment)
{
    const tow_design_written *w = &r->outcome->written;
    const tow_design_eval *e = &w->eval, *u = &w->unrounded;
    const char *indent = comment ? "     " : "  ", *unit = comment ? "" : " m";
    for (int i = 0; i < e->opponent_count; i++)
        fprintf(f, "%s%-28s %+.6f%s%s%+.6f%s  %s\n", indent, r->job->train.entries[i].id,
                e->nominal_pull_m[i], unit, comment ? " " : "  ", u->nominal_pull_m[i], unit,
                e->won[i] ? "won" : "lost");
    if (r->outcome->have_validation) {
        fputc('\n', f);
        print_validation(f, comment ? "   " : "", r);
    }
}

/* The limit of the constraint on quantity q (is_max: its upper one), or NAN. */
static double limit_of(const tow_design_space *sp, tow_design_quantity q, int is_max)
{
    for (int c = 0; c < sp->constraint_count; c++)
        if (sp->constraints[c].quantity == q && sp->constraints[c].is_max == is_max)
            return sp->constraints[c].limit;
    return NAN;
}

/* What each choice of the written muscle does and why, in sentences. */
static void comment_choices(FILE *f, const tow_design_report *r)
{
    const tow_design_space *sp = &r->job->space;
    const tow_design_written *w = &r->outcome->written;
    const tow_design_point *p = &w->point;
    double vol = tow_design_quantity_value(sp, p, TOW_DQ_VOLUME);
    double pow_W = tow_design_quantity_value(sp, p, TOW_DQ_POWER);
    double integral = tow_design_quantity_value(sp, p, TOW_DQ_EXCITATION_INTEGRAL);
    double vol_max = limit_of(sp, TOW_DQ_VOLUME, 1), pow_max = limit_of(sp, TOW_DQ_POWER, 1);
    double int_max = limit_of(sp, TOW_DQ_EXCITATION_INTEGRAL, 1);
    double gap_lo = limit_of(sp, TOW_DQ_TAU_GAP, 0), gap_hi = limit_of(sp, TOW_DQ_TAU_GAP, 1);
    fprintf(f, "   Every value is rounded to %d significant digits, as a person writes it,\n"
               "   and the file was checked and played again as rounded%s.\n\n", w->digits,
            w->directed ? " (rounded toward the\n   inside of the limits: to the nearest digit "
                          "it broke one)" : "");
    fprintf(f, "   max_force %.4g N and optimal_fiber_length %.4g m: the rules cap the\n"
               "   volume F0 x l0 / sigma0 (%.4g cm^3 here, limit %.4g) and the power\n"
               "   F0 x vmax x l0 (%.4g W here, limit %.4g). For a given volume, shorter\n"
               "   fibers allow more force, and force is what moves the block%s.\n\n",
            p->max_force_N, p->optimal_fiber_length_m, vol, vol_max, pow_W, pow_max,
            p->optimal_fiber_length_m <= sp->lo[TOW_DV_FIBER_LENGTH] * (1 + 1e-9)
                ? ": l0 is the\n   shortest the rules allow" : "");
    double h = p->optimal_fiber_length_m * sin(p->pennation_deg * M_PI / 180.0);
    double along = TOW_PATH_LENGTH_M - p->tendon_slack_length_m;
    double fiber = sqrt(along * along + h * h), ratio = fiber / p->optimal_fiber_length_m;
    fprintf(f, "   tendon_slack_length %.4g m: the path is %.4g m long at the start and the\n"
               "   tendon carries no force yet, so the fiber starts at about %.4g m,\n"
               "   %.3g times its optimal length.\n   %s.\n\n", p->tendon_slack_length_m,
            TOW_PATH_LENGTH_M, fiber, ratio,
            ratio > 1.1 ? "Longer than optimal: as it pulls the block in, it shortens toward\n"
                          "   the top of its force-length curve"
            : ratio < 0.9 ? "Shorter than optimal: every millimetre it shortens costs force"
                          : "That is near the top of its force-length curve, where it is\n"
                            "   strongest");
    if (p->pennation_deg == 0)
        fprintf(f, "   pennation_angle 0 degrees: the fibers pull along the tendon; an angle\n"
                   "   would only pass cos(alpha) of their force on.\n\n");
    else
        fprintf(f, "   pennation_angle %.4g degrees: the tendon gets cos(alpha) = %.4f of\n"
                   "   the fiber force.\n\n", p->pennation_deg,
                cos(p->pennation_deg * M_PI / 180.0));
    fprintf(f, "   timescale %.4g s: vmax = 1 / timescale = %.4g fiber lengths per second,\n"
               "   how fast the fiber can shorten; under the power cap a faster fiber costs\n"
               "   force.\n\n", p->timescale_s, p->vmax_per_s);
    fprintf(f, "   activation_timeconstant %.4g s and deactivation_timeconstant %.4g s:\n"
               "   activation rises 63 %% of the way to a new excitation in tau_act and falls\n"
               "   in tau_deact. The rules keep tau_deact - tau_act within [%.4g, %.4g] ms\n"
               "   (here %.4g ms): a fast rise costs a fast fall.\n\n", p->tau_act_s,
            p->tau_deact_s, 1000 * gap_lo, 1000 * gap_hi,
            1000 * tow_rules_tau_gap_s(p->tau_act_s, p->tau_deact_s));
    /* the excitation: its pulses (rises), its levels, when it starts */
    double first_on = NAN, lo = INFINITY, hi = -INFINITY;
    int rises = 0;
    for (int i = 0; i < p->point_count; i++) {
        double before = i ? p->point_u[i - 1] : sp->level_min;
        rises += p->point_u[i] > before;
        if (p->point_u[i] > sp->level_min) {
            if (isnan(first_on))
                first_on = p->point_t_s[i];
            lo = fmin(lo, p->point_u[i]);
            hi = fmax(hi, p->point_u[i]);
        }
    }
    fprintf(f, "   The excitation has %d point%s:\n", p->point_count,
            p->point_count == 1 ? "" : "s");
    if (!isnan(first_on) && lo == hi && rises > 1)
        fprintf(f, "   %d pulses of excitation %.4g from t = %.4g s, %.4g between them.\n"
                   "   With tau_act shorter than tau_deact, activation rises faster in a\n"
                   "   pulse than it falls after one, so pulses hold more activation per\n"
                   "   second of the integral than a steady level would.\n",
                rises, hi, first_on, sp->level_min);
    else if (!isnan(first_on))
        fprintf(f, "   %.4g until t = %.4g s, then levels from %.4g to %.4g.\n",
                p->point_u[0], first_on, lo, hi);
    else
        fprintf(f, "   no excitation above %.4g.\n", sp->level_min);
    fprintf(f, "   Its integral is %.4g s of the %.4g s the rules allow: the rules limit\n"
               "   the total excitation, so the design chooses when to spend it.\n", integral,
            int_max);
    if (!w->within_tolerance)
        fprintf(f, "   Rounding alone moved its score by more than 1 %% (%.4g mm): the\n"
                   "   pulls below show it as written and before rounding.\n",
                1000 * w->tolerance);
    else if (p->point_count < w->points_searched)
        fprintf(f, "   The search's answer had %d points; these %d keep its score within\n"
                   "   %.4g mm (1 %%).\n", w->points_searched, p->point_count,
                1000 * w->tolerance);
    else if (w->points_searched > 8)
        fprintf(f, "   Fewer points (merged steps, or slower pulses) were tried and each cost\n"
                   "   more than 1 %% of its score (%.4g mm), so all %d are kept.\n",
                1000 * w->tolerance, p->point_count);
}

/* How well the written file does, against the training and held-out fields. */
static void comment_results(FILE *f, const tow_design_report *r)
{
    const tow_design_written *w = &r->outcome->written;
    const tow_design_eval *e = &w->eval, *u = &w->unrounded;
    const tow_design_job_options *a = r->opt;
    const char *obj = tow_design_objective_name(a->objective);
    fprintf(f, "\n   How well it does. Its pull toward its own side at t = 1 s (m) against each\n"
               "   training opponent, as written and then before rounding (the engine\n"
               "   mirrors matches exactly, so the same as muscle 1 or 2):\n");
    print_pulls(f, r, 1);
    fprintf(f, "\n   Worst pull as written %+.4g mm, before rounding %+.4g mm;\n"
               "   %d of %d won.\n",
            1000 * e->nominal_worst_pull_m, 1000 * u->nominal_worst_pull_m, e->wins,
            e->opponent_count);
    if (r->job->problem.variants > 0)
        fprintf(f, "   The search judged every candidate also as %d copies moved by the\n"
                   "   precision a student writes, so that no knife edge wins (robust worst\n"
                   "   %+.4g mm).\n", r->job->problem.variants,
                1000 * r->outcome->res->best_eval.worst_pull_m);
    fprintf(f, "   Objective: %s pull over the field.\n   Rules: %s.\n",
            !strcmp(obj, "worst") ? "the smallest" : !strcmp(obj, "mean") ? "the mean"
                                                                         : "wins, then the mean",
            a->rules_path ? a->rules_path : "the shipped constraints/rules.txt");
}

/* text as lines of at most 77 columns after indent, broken at spaces. */
static void print_wrapped(FILE *f, const char *indent, const char *text)
{
    const char *p = text;
    while (*p) {
        size_t n = strlen(p);
        if (n > 74) {
            n = 74;
            while (n > 0 && p[n] != ' ')
                n--;
            if (n == 0)
                n = strcspn(p, " ");
        }
        fprintf(f, "%s%.*s\n", indent, (int)n, p);
        p += n;
        while (*p == ' ')
            p++;
    }
}

/* How the search found it: stage, seed and budget. */
static void comment_search(FILE *f, const tow_design_report *r, const char *file)
{
    const tow_design_result *res = r->outcome->res;
    char how[256];
    snprintf(how, sizeof how, "How it was found: excitation family %s, %s.",
             tow_design_family_name(r->job->space.family), res->found_by);
    fputc('\n', f);
    print_wrapped(f, "   ", how);
    if (res->global_ran)
        fprintf(f, "   Global stage: NLopt ISRES, %ld evaluations (code %d).\n", res->evals_global,
                res->global_code);
    if (r->job->search.start_count > 0)
        fprintf(f, "   It also started from the given start (--start).\n");
    fprintf(f, "   Seed %lu, budget %ld evaluations, %ld used; `tow design --json` lists\n"
               "   every start. Check it with: tow check %s\n", r->opt->seed, r->opt->evals,
            res->evals, file);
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
    fprintf(f, "   %s - a tug-of-war entry designed by `tow design` (docs/design.md).\n\n",
            file);
    comment_choices(f, r);
    comment_results(f, r);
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
    const tow_design_written *w = &r->outcome->written;
    fprintf(out, "%s: legal (%s), objective %s = %+.6f, %d of %d won\n", r->out,
            r->check->valid ? "passes tow check" : "FAILS tow check",
            tow_design_objective_name(a->objective), e->objective, w->eval.wins,
            e->opponent_count);
    fprintf(out, "as written: every value to %d significant digits, %d excitation step%s (the "
                 "search's answer: %d points); worst pull %+.4g mm, before rounding %+.4g mm "
                 "(%s)\n", w->digits, w->point.point_count, w->point.point_count == 1 ? "" : "s",
            w->points_searched, 1000 * w->eval.nominal_worst_pull_m,
            1000 * w->unrounded.nominal_worst_pull_m,
            !w->within_tolerance ? "rounding alone cost more than 1 %"
            : w->point.point_count < w->points_searched ? "fewer steps, within 1 %"
                                                        : "fewer steps would cost more than 1 %");
    long matches = res->evals * tow_design_matches_per_eval(pb);
    fprintf(out, "search: %ld evaluations (%ld matches) in %.2f s = %.1f evaluations/s (%d "
                 "opponent%s x %d, %d thread%s); %s\n",
            res->evals, matches, search_s,
            search_s > 0 ? (double)res->evals / search_s : 0.0, e->opponent_count,
            e->opponent_count == 1 ? "" : "s", 1 + pb->variants, a->threads,
            a->threads == 1 ? "" : "s", res->found_by);
    fprintf(out, "\nagainst each opponent (pull toward own side at t = 1 s: the file as written, "
                 "then before rounding):\n");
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
    fprintf(out, "\nsensitivity of the search's answer (before rounding): objective change when "
                 "one variable moves -5 %% / +5 %% (%ld evaluations)\n",
            r->outcome->sensitivity_evals);
    fprintf(out, "  %-12s %14s %14s %14s\n", "variable", "value", "-5%", "+5%");
    for (int i = 0; i < sp->var_count; i++) {
        const tow_design_sensitivity *row = &r->outcome->rows[i];
        fprintf(out, "  %-12s %14.4g", row->name, row->value);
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
        for (int d = 0; d < 2; d++) {
            const tow_design_sensitivity *row = &r->outcome->rows[i];
            if (row->status[d] != TOW_SENS_ILLEGAL && row->status[d] != TOW_SENS_BOUND)
                continue;
            /* the rule and its numbers, without the exact inputs in parentheses */
            const char *why = row->why[d], *paren = strstr(why, " (");
            fprintf(out, "  %s %s5 %%: %s %.*s\n", row->name, d ? "+" : "-",
                    row->status[d] == TOW_SENS_BOUND ? "leaves the rules' range," : "breaks",
                    paren ? (int)(paren - why) : (int)strlen(why), why);
        }
    fprintf(out, "wrote %s%s%s%s\n", r->out, r->plot ? " and " : "",
            r->plot ? r->plot : "", r->plot ? ".png/.svg" : "");
}

/* Shorthands for the builder: every result checked, one failure fails the
 * document (json_real as jansson writes it, so a -0 pull stays -0.0). */
#define SET(o, k, v) tow_json_set(&b, (o), (k), (v))
#define ADD(a, v) tow_json_append(&b, (a), (v))

/* Per opponent: the written file's pull and win (e), the unrounded answer's
 * pull (u), and the search's robust pull (robust, when variants ran). */
static json_t *pulls_json(tow_json *bp, const tow_design_field *field, const tow_design_eval *e,
                          const tow_design_eval *u, const tow_design_eval *search, int robust)
{
    tow_json b = {0};
    json_t *opp = tow_json_array(&b);
    for (int i = 0; i < e->opponent_count; i++) {
        json_t *x = ADD(opp, tow_json_object(&b));
        SET(x, "id", json_string(field->entries[i].id));
        SET(x, "pull_m", json_real(e->nominal_pull_m[i]));
        SET(x, "unrounded_pull_m", json_real(u->nominal_pull_m[i]));
        if (robust && search)
            SET(x, "robust_pull_m", json_real(search->pull_m[i]));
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
    const tow_design_written *w = &oc->written;
    SET(o, "worst_pull_m", json_real(w->eval.nominal_worst_pull_m));
    SET(o, "unrounded_worst_pull_m", json_real(w->unrounded.nominal_worst_pull_m));
    SET(o, "robust_worst_pull_m", json_real(e->worst_pull_m));
    SET(o, "wins", json_integer(w->eval.wins));
    json_t *wr = SET(o, "written", tow_json_object(&b));
    SET(wr, "digits", json_integer(w->digits));
    SET(wr, "directed", json_boolean(w->directed));
    SET(wr, "excitation_points", json_integer(w->point.point_count));
    SET(wr, "search_excitation_points", json_integer(w->points_searched));
    SET(wr, "tolerance_m", json_real(w->tolerance));
    SET(wr, "within_tolerance", json_boolean(w->within_tolerance));
    SET(o, "family", json_string(tow_design_family_name(sp->family)));
    SET(o, "variants", json_integer(r->job->problem.variants));
    SET(o, "opponents", pulls_json(&b, &r->job->train, &w->eval, &w->unrounded, e,
                                   r->job->problem.variants > 0));
    if (oc->have_validation) {
        json_t *v = SET(o, "validation", tow_json_object(&b));
        SET(v, "wins", json_integer(oc->validation.wins));
        SET(v, "count", json_integer(oc->validation.opponent_count));
        SET(v, "worst_pull_m", json_real(oc->validation.nominal_worst_pull_m));
        SET(v, "mean_pull_m", json_real(oc->validation.mean_pull_m));
        SET(v, "unrounded_wins", json_integer(oc->validation_unrounded.wins));
        SET(v, "unrounded_worst_pull_m", json_real(oc->validation_unrounded.nominal_worst_pull_m));
        SET(v, "unrounded_mean_pull_m", json_real(oc->validation_unrounded.mean_pull_m));
        SET(v, "opponents", pulls_json(&b, &r->job->validate, &oc->validation,
                                       &oc->validation_unrounded, NULL, 0));
    }
    /* As the other fields: `variables` as the file has them (the
     * architecture, rounded; its excitation is `excitation`), and every
     * variable of the search's answer before rounding. */
    json_t *vars = SET(o, "variables", tow_json_object(&b));
    char name[32];
    for (int i = 0; i < TOW_DV_ARCH_COUNT; i++)
        SET(vars, tow_design_var_name(sp, i, name, sizeof name), json_real(w->point.v[i]));
    json_t *uvars = SET(o, "unrounded_variables", tow_json_object(&b));
    for (int i = 0; i < sp->var_count; i++)
        SET(uvars, tow_design_var_name(sp, i, name, sizeof name), json_real(p->v[i]));
    json_t *exc = SET(o, "excitation", tow_json_array(&b));
    for (int i = 0; i < w->point.point_count; i++)
        ADD(exc, json_pack("[f,f]", w->point.point_t_s[i], w->point.point_u[i]));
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
