/* design_eval.c - a batch of design candidates against the opponent field
 * (tow_design.h).
 *
 * Each candidate goes the way a submitted entry goes: its .msl text goes
 * through the entry pipeline (entry/: reader, rules check, model builder),
 * and the matches are tournament matches (tow_match_play: tournament
 * conditions, canonical orientation, replay at tighter tolerance, the
 * decision chain). So the score is the score of the file that would be
 * written, and "legal" is the verdict `tow check` would give it.
 *
 * One batch is one tow_match_run_all call over every (candidate or variant,
 * opponent) pair: results land by index and are reduced in candidate,
 * variant, opponent order, so no score depends on which thread (or, later,
 * which machine) played a match. */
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

double tow_design_score(tow_design_objective o, const double *pull_m, const int *won,
                        const double *weights, int n)
{
    if (n <= 0)
        return TOW_DESIGN_FAIL_PULL_M;
    double worst = INFINITY, sum = 0.0, wsum = 0.0;
    int wins = 0;
    for (int i = 0; i < n; i++) {       /* in opponent order: the same sum every time */
        double w = weights ? weights[i] : 1.0;
        worst = fmin(worst, pull_m[i]);
        sum += w * pull_m[i];
        wsum += w;
        wins += won[i] != 0;
    }
    double mean = wsum > 0 ? sum / wsum : TOW_DESIGN_FAIL_PULL_M;
    switch (o) {
    case TOW_DESIGN_OBJ_WORST: return worst;
    case TOW_DESIGN_OBJ_MEAN:  return mean;
    case TOW_DESIGN_OBJ_WINS:  return wins + mean / (4.0 * fabs(TOW_DESIGN_FAIL_PULL_M));
    }
    return worst;
}

long tow_design_matches_per_eval(const tow_design_problem *pb)
{
    return (long)pb->opponent_count * (1 + pb->variants);
}

static int alloc_arrays(tow_design_eval *e, int n)
{
    e->opponent_count = n;
    size_t k = n > 0 ? (size_t)n : 1;
    e->pull_m = calloc(k, sizeof *e->pull_m);
    e->nominal_pull_m = calloc(k, sizeof *e->nominal_pull_m);
    e->won = calloc(k, sizeof *e->won);
    e->x_integral_m_s = calloc(k, sizeof *e->x_integral_m_s);
    return e->pull_m && e->nominal_pull_m && e->won && e->x_integral_m_s ? 0 : -1;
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

/* One model of the batch: a candidate (variant 0) or one of its variants. */
typedef struct {
    tow_entry entry;            /* the pipeline's verdict and model */
    int loaded;                 /* 1 when entry must be freed */
    tow_bracket_entry player;   /* the model as a match entry */
} batch_model;

/* Read, check and build point p as the pipeline would a submitted file. */
static int load_model(const tow_design_problem *pb, const tow_design_point *p, batch_model *m)
{
    const char *name = pb->name ? pb->name : "designed";
    char *text = tow_design_msl_text(p, name, NULL);
    if (!text)
        return -1;
    tow_entry_options opt = {.rules = pb->space->rules};
    int rc = tow_entry_load_text(name, text, (long)strlen(text), NULL, NULL, &opt, &m->entry);
    free(text);
    m->loaded = 1;
    if (rc != 0)
        return -1;
    char id[TOW_ENTRY_ID_MAX], file[TOW_ENTRY_ID_MAX + 8];
    tow_entry_make_id(name, id, sizeof id);
    snprintf(file, sizeof file, "%s.msl", id);
    tow_match_entrant(&m->player, id, file, m->entry.built ? &m->entry.model : NULL, NULL);
    return 0;
}

/* A model is playable when the builder made it (legal or not). */
static int playable(const batch_model *m)
{
    return m->loaded && m->entry.built;
}

int tow_design_evaluate_batch(const tow_design_problem *pb, const tow_design_point *pts,
                              int count, tow_design_eval *out)
{
    int n = pb->opponent_count, V = 1 + pb->variants, rc = 0;
    for (int c = 0; c < count; c++)
        memset(&out[c], 0, sizeof out[c]);
    batch_model *models = calloc((size_t)(count > 0 ? count : 1) * V, sizeof *models);
    tow_design_point *scratch = malloc(sizeof *scratch);
    if (!models || !scratch) {
        free(models);
        free(scratch);
        return -1;
    }
    long jobs_n = 0;
    for (int c = 0; c < count && rc == 0; c++) {
        if (alloc_arrays(&out[c], n) != 0) {
            rc = -1;
            break;
        }
        for (int v = 0; v < V && rc == 0; v++) {
            const tow_design_point *p = &pts[c];
            if (v > 0) {
                tow_design_variant(pb->space, &pts[c], pb->variant_seed, v, scratch);
                p = scratch;
            }
            batch_model *m = &models[(size_t)c * V + v];
            rc = load_model(pb, p, m);
            if (rc == 0 && v == 0) {
                out[c].legal = m->entry.report.valid;
                if (!out[c].legal)
                    first_violation(&m->entry.report, out[c].why, sizeof out[c].why);
                out[c].simulated = m->entry.built;
            }
            if (rc == 0 && playable(m))
                jobs_n += n;
        }
    }
    tow_match_job *jobs = rc == 0 ? calloc((size_t)(jobs_n > 0 ? jobs_n : 1), sizeof *jobs) : NULL;
    tow_match_result *res = jobs ? calloc((size_t)(jobs_n > 0 ? jobs_n : 1), sizeof *res) : NULL;
    if (rc == 0 && (!jobs || !res))
        rc = -1;
    if (rc == 0) {
        long k = 0;
        for (int mi = 0; mi < count * V; mi++)
            if (playable(&models[mi]))
                for (int i = 0; i < n; i++, k++) {
                    jobs[k].left = &models[mi].player;
                    jobs[k].right = &pb->opponents[i];
                }
        /* The one batch: every match of every candidate and variant. */
        tow_match_run_all(jobs, (int)jobs_n, pb->threads > 0 ? pb->threads : 1, 0,
                          tow_match_play_fn, NULL, res);
        k = 0;
        for (int c = 0; c < count; c++) {
            tow_design_eval *e = &out[c];
            for (int i = 0; i < n; i++)
                e->pull_m[i] = e->nominal_pull_m[i] = TOW_DESIGN_FAIL_PULL_M;
            for (int v = 0; v < V; v++) {
                if (!playable(&models[(size_t)c * V + v])) {
                    for (int i = 0; i < n; i++)   /* nothing to play: every match a loss */
                        e->pull_m[i] = TOW_DESIGN_FAIL_PULL_M;
                    e->failures += n;
                    continue;
                }
                for (int i = 0; i < n; i++, k++) {
                    double pull = tow_design_match_pull(&res[k], 0);
                    e->failures += !res[k].ok;
                    if (v == 0) {
                        e->nominal_pull_m[i] = e->pull_m[i] = pull;
                        e->won[i] = res[k].ok && res[k].winner_side == 0;
                        e->x_integral_m_s[i] = res[k].ok ? -res[k].x_integral_m_s : 0.0;
                    } else if (pull < e->pull_m[i]) {
                        e->pull_m[i] = pull;
                    }
                }
            }
        }
        for (long j = 0; j < jobs_n; j++)
            tow_match_result_free(&res[j]);
    }
    for (int c = 0; c < count; c++) {
        tow_design_eval *e = &out[c];
        if (!e->pull_m)
            continue;
        double worst = INFINITY, nominal_worst = INFINITY, sum = 0.0, wsum = 0.0;
        for (int i = 0; i < n; i++) {
            double w = pb->weights ? pb->weights[i] : 1.0;
            worst = fmin(worst, e->pull_m[i]);
            nominal_worst = fmin(nominal_worst, e->nominal_pull_m[i]);
            sum += w * e->pull_m[i];
            wsum += w;
            e->wins += e->won[i];
        }
        e->worst_pull_m = n > 0 ? worst : TOW_DESIGN_FAIL_PULL_M;
        e->nominal_worst_pull_m = n > 0 ? nominal_worst : TOW_DESIGN_FAIL_PULL_M;
        e->mean_pull_m = wsum > 0 ? sum / wsum : TOW_DESIGN_FAIL_PULL_M;
        e->objective = tow_design_score(pb->objective, e->pull_m, e->won, pb->weights, n);
    }
    for (int mi = 0; mi < count * V; mi++)
        if (models[mi].loaded)
            tow_entry_free(&models[mi].entry);
    free(models);
    free(scratch);
    free(jobs);
    free(res);
    return rc;
}

int tow_design_evaluate(const tow_design_problem *pb, const tow_design_point *p,
                        tow_design_eval *out)
{
    return tow_design_evaluate_batch(pb, p, 1, out);
}

int tow_design_eval_copy(tow_design_eval *dst, const tow_design_eval *src)
{
    *dst = *src;
    dst->pull_m = NULL;
    dst->nominal_pull_m = NULL;
    dst->won = NULL;
    dst->x_integral_m_s = NULL;
    if (alloc_arrays(dst, src->opponent_count) != 0) {
        tow_design_eval_free(dst);
        return -1;
    }
    size_t n = (size_t)src->opponent_count;
    if (n) {
        memcpy(dst->pull_m, src->pull_m, n * sizeof *dst->pull_m);
        memcpy(dst->nominal_pull_m, src->nominal_pull_m, n * sizeof *dst->nominal_pull_m);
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
    free(e->nominal_pull_m);
    free(e->won);
    free(e->x_integral_m_s);
    e->pull_m = NULL;
    e->nominal_pull_m = NULL;
    e->won = NULL;
    e->x_integral_m_s = NULL;
}
