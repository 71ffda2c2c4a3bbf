/* design_eval.c - one design candidate against the opponent field (tow_design.h).
 *
 * The candidate goes the way a submitted entry goes: its .msl text goes
 * through the entry pipeline (entry/: reader, rules check, model builder),
 * and the matches are tournament matches (tow_match_play: canonical
 * orientation, replay at tighter tolerance, the decision chain). So the
 * score is the score of the file that would be written, and "legal" is the
 * verdict `tow check` would give it. */
#include "tow_design.h"
#include "tow_entry.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *tow_design_objective_name(tow_design_objective o)
{
    switch (o) {
    case TOW_DESIGN_OBJ_WORST: return "worst";
    case TOW_DESIGN_OBJ_MEAN:  return "mean";
    case TOW_DESIGN_OBJ_WINS:  return "wins";
    }
    return "?";
}

int tow_design_objective_parse(const char *word, tow_design_objective *out)
{
    for (int o = TOW_DESIGN_OBJ_WORST; o <= TOW_DESIGN_OBJ_WINS; o++)
        if (!strcmp(word, tow_design_objective_name((tow_design_objective)o))) {
            *out = (tow_design_objective)o;
            return 0;
        }
    return -1;
}

double tow_design_match_pull(const tow_match_result *r, int side)
{
    /* A failed match reports x1 = 0, a tie. Scored as 0 it would be better
     * than a narrow loss, and the search would learn to break the solver. */
    if (!r->ok)
        return TOW_DESIGN_FAIL_PULL_M;
    return tow_match_pull_m(r, side);
}

double tow_design_score(tow_design_objective o, const double *pull_m, const int *won, int n)
{
    if (n <= 0)
        return TOW_DESIGN_FAIL_PULL_M;
    double worst = INFINITY, sum = 0.0;
    int wins = 0;
    for (int i = 0; i < n; i++) {       /* in opponent order: the same sum every time */
        worst = fmin(worst, pull_m[i]);
        sum += pull_m[i];
        wins += won[i] != 0;
    }
    double mean = sum / n;
    switch (o) {
    case TOW_DESIGN_OBJ_WORST: return worst;
    case TOW_DESIGN_OBJ_MEAN:  return mean;
    case TOW_DESIGN_OBJ_WINS:  return wins + mean / (4.0 * fabs(TOW_DESIGN_FAIL_PULL_M));
    }
    return worst;
}

static int alloc_arrays(tow_design_eval *e, int n)
{
    e->opponent_count = n;
    size_t k = n > 0 ? (size_t)n : 1;
    e->pull_m = calloc(k, sizeof *e->pull_m);
    e->won = calloc(k, sizeof *e->won);
    e->x_integral_m_s = calloc(k, sizeof *e->x_integral_m_s);
    return e->pull_m && e->won && e->x_integral_m_s ? 0 : -1;
}

/* The first broken rule of a report, as "rule: message". */
static void first_violation(const tow_check_report *r, char *why, size_t size)
{
    for (int i = 0; i < r->result_count; i++)
        if (r->results[i].status == TOW_CHECK_FAIL) {
            snprintf(why, size, "%s: %s", tow_rule_name(r->results[i].rule),
                     r->results[i].message ? r->results[i].message : "broken");
            return;
        }
    snprintf(why, size, "the check did not complete");
}

/* Play the candidate (muscle 1) against every opponent, in parallel. */
static int play_field(const tow_design_problem *pb, const tow_muscle *model, tow_design_eval *out)
{
    int n = pb->opponent_count;
    tow_bracket_entry cand;
    memset(&cand, 0, sizeof cand);
    tow_entry_make_id(pb->name ? pb->name : "design", cand.id, sizeof cand.id);
    snprintf(cand.file, sizeof cand.file, "%s.msl", cand.id);
    snprintf(cand.muscle_name, sizeof cand.muscle_name, "%s", model->name);
    cand.muscle = model;
    tow_match_job *jobs = calloc((size_t)n, sizeof *jobs);
    tow_match_result *res = calloc((size_t)n, sizeof *res);
    if (!jobs || !res) {
        free(jobs);
        free(res);
        return -1;
    }
    for (int i = 0; i < n; i++) {
        jobs[i].left = &cand;
        jobs[i].right = &pb->opponents[i];
    }
    tow_match_run_all(jobs, n, pb->threads > 0 ? pb->threads : 1, 0, tow_match_play_fn, NULL, res);
    for (int i = 0; i < n; i++) {
        out->pull_m[i] = tow_design_match_pull(&res[i], 0);
        out->won[i] = res[i].ok && res[i].winner_side == 0;
        out->x_integral_m_s[i] = res[i].ok ? -res[i].x_integral_m_s : 0.0;
        out->failures += !res[i].ok;
        tow_match_result_free(&res[i]);
    }
    free(jobs);
    free(res);
    return 0;
}

int tow_design_evaluate(const tow_design_problem *pb, const tow_design_point *p,
                        tow_design_eval *out)
{
    memset(out, 0, sizeof *out);
    int n = pb->opponent_count;
    if (alloc_arrays(out, n) != 0)
        return -1;
    const char *name = pb->name ? pb->name : "design";
    char *text = tow_design_msl_text(p, name, NULL);
    if (!text)
        return -1;
    /* The entry pipeline, as for a submitted file: read, check, build. */
    tow_entry e;
    tow_entry_options opt = {pb->space->rules};
    int rc = tow_entry_load_text(name, text, (long)strlen(text), NULL, NULL, &opt, &e);
    out->legal = rc == 0 && e.report.valid;
    if (!out->legal)
        first_violation(&e.report, out->why, sizeof out->why);
    if (rc == 0 && e.built) {
        out->simulated = 1;
        rc = play_field(pb, &e.model, out);
    }
    tow_entry_free(&e);
    free(text);
    if (!out->simulated) {          /* nothing to play: every match a loss */
        for (int i = 0; i < n; i++)
            out->pull_m[i] = TOW_DESIGN_FAIL_PULL_M;
        out->failures = n;
    }
    double worst = INFINITY, sum = 0.0;
    for (int i = 0; i < n; i++) {
        worst = fmin(worst, out->pull_m[i]);
        sum += out->pull_m[i];
        out->wins += out->won[i];
    }
    out->worst_pull_m = n > 0 ? worst : TOW_DESIGN_FAIL_PULL_M;
    out->mean_pull_m = n > 0 ? sum / n : TOW_DESIGN_FAIL_PULL_M;
    out->objective = tow_design_score(pb->objective, out->pull_m, out->won, n);
    return rc;
}

int tow_design_eval_copy(tow_design_eval *dst, const tow_design_eval *src)
{
    *dst = *src;
    dst->pull_m = NULL;
    dst->won = NULL;
    dst->x_integral_m_s = NULL;
    if (alloc_arrays(dst, src->opponent_count) != 0) {
        tow_design_eval_free(dst);
        return -1;
    }
    size_t n = (size_t)src->opponent_count;
    if (n) {
        memcpy(dst->pull_m, src->pull_m, n * sizeof *dst->pull_m);
        memcpy(dst->won, src->won, n * sizeof *dst->won);
        memcpy(dst->x_integral_m_s, src->x_integral_m_s, n * sizeof *dst->x_integral_m_s);
    }
    return 0;
}

void tow_design_eval_free(tow_design_eval *e)
{
    if (!e)
        return;
    free(e->pull_m);
    free(e->won);
    free(e->x_integral_m_s);
    e->pull_m = NULL;
    e->won = NULL;
    e->x_integral_m_s = NULL;
}
