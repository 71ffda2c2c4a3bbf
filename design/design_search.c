/* design_search.c - the design search (tow_design.h): starts, global, local, polish.
 *
 * Why this shape: global methods alone (ISRES, CRS2, DIRECT) spend the
 * budget sampling ~20 dimensions and stall far below what a local method
 * reaches from a good point (issues 6 and 13). So the search
 *   1. evaluates the given starts and the structured corner starts
 *      (design_starts.c) in one batch, each repaired into the constraints;
 *   2. optionally runs NLopt ISRES on a share of the budget from the best
 *      start (off by default: it has never paid here);
 *   3. runs NLopt COBYLA from the best starts by successive halving (all get
 *      a short run, the better half continues, ...), so budget flows to the
 *      starts that lead somewhere;
 *   4. polishes the winner with COBYLA at shrinking steps while budget remains.
 * NLopt sees the variables scaled to [0, 1]. The answer is the best candidate
 * that passed the entry check in any stage (NLopt's own final point may sit a
 * hair outside a constraint, within its tolerance, and would be illegal).
 *
 * The orchestration is a sequence of "evaluate this batch" calls
 * (tow_design_evaluate_batch): the starts as one batch, then one candidate at
 * a time as COBYLA asks (each still a batch of opponents x variants).
 *
 * Determinism: nlopt_srand(seed) fixes ISRES, COBYLA uses no random numbers,
 * and a batch's matches are reduced in a fixed order, so a seed always gives
 * the same file. */
#include "tow_design.h"

#include <math.h>
#include <nlopt.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define CONSTRAINT_TOL     1e-9   /* NLopt's tolerance on the scaled constraints */
#define LOCAL_STEP_UNIT    0.1    /* COBYLA's first step, fraction of each variable's range */
#define POLISH_STEP_MIN    1e-3   /* the polish stops below this step */
#define LOCAL_XTOL_UNIT    1e-6   /* COBYLA stops when steps are this small (scaled) */
#define ISRES_POP_MAX_PER_VAR 20  /* NLopt's default population is 20 (n + 1) */

void tow_design_options_default(tow_design_options *o)
{
    memset(o, 0, sizeof *o);
    o->evals = TOW_DESIGN_EVALS_DEFAULT;
    o->seed = 1;
    o->global_fraction = 0.0;
    o->local_starts = TOW_DESIGN_LOCAL_STARTS_DEFAULT;
}

/* The search's running state, shared with the NLopt callbacks. */
typedef struct {
    const tow_design_problem *pb;   /* what is searched */
    const tow_design_options *opt;  /* budget, seed, starts, progress */
    tow_design_result *res;         /* filled as the search goes */
    long budget;                /* evaluations allowed in total */
    long epoch_end;             /* evaluations allowed by the end of the current epoch */
    const char *stage;          /* current stage, for found_by and progress */
    int start_index;            /* start of the current local run, -1 outside one */
    int have_best;              /* 1 once a legal candidate was seen */
    double run_best;            /* best legal score within the current NLopt run */
    int run_has_best;           /* 1 once the current run saw a legal candidate */
    tow_design_point *run_best_point; /* that candidate (heap) */
    tow_design_point *scratch;  /* the candidate being decoded (heap) */
    int oom;                    /* 1 after memory ran out (the search stops) */
    nlopt_opt current;          /* the running optimizer (to stop it at the budget) */
} search;

typedef struct {
    search *s;                  /* the search */
    int index;                  /* which constraint of the space */
} constraint_ctx;

static void progress(search *s)
{
    if (!s->opt->progress)
        return;
    tow_design_progress p = {
        .stage = s->stage,
        .start = s->start_index >= 0 ? s->res->starts[s->start_index].name : NULL,
        .evals = s->res->evals, .budget = s->budget,
        .best_objective = s->have_best ? s->res->best_eval.objective : -INFINITY};
    s->opt->progress(&p, s->opt->progress_ctx);
}

/* Count an evaluated candidate and keep it if it is the best legal one yet
 * (takes over e's arrays, or frees them). Returns its score. */
static double record(search *s, const tow_design_point *p, tow_design_eval *e)
{
    s->res->evals++;
    double f = e->objective;
    int legal = e->legal;
    if (legal && (!s->have_best || f > s->res->best_eval.objective)) {
        tow_design_eval_free(&s->res->best_eval);
        s->res->best_eval = *e;
        s->res->best = *p;
        s->have_best = 1;
        s->res->winning_start = s->start_index;
        if (s->start_index >= 0)
            snprintf(s->res->found_by, sizeof s->res->found_by, "%s from start '%s'", s->stage,
                     s->res->starts[s->start_index].name);
        else
            snprintf(s->res->found_by, sizeof s->res->found_by, "%s", s->stage);
    } else {
        tow_design_eval_free(e);
    }
    if (legal && (!s->run_has_best || f > s->run_best)) {
        s->run_best = f;
        *s->run_best_point = *p;
        s->run_has_best = 1;
    }
    progress(s);
    return f;
}

/* Evaluate one candidate (a batch of one). */
static double evaluate(search *s, const tow_design_point *p, int *legal)
{
    tow_design_eval e;
    s->res->batches++;
    if (tow_design_evaluate(s->pb, p, &e) != 0) {
        s->oom = 1;
        tow_design_eval_free(&e);
        if (s->current)
            nlopt_force_stop(s->current);
        *legal = 0;
        return TOW_DESIGN_FAIL_PULL_M;
    }
    *legal = e.legal;
    return record(s, p, &e);
}

static double nl_objective(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;                 /* derivative-free algorithms only */
    search *s = data;
    if (s->res->evals >= s->epoch_end || s->oom) {
        nlopt_force_stop(s->current);
        return TOW_DESIGN_FAIL_PULL_M;
    }
    tow_design_decode_unit(s->pb->space, u, s->scratch);
    int legal;
    return evaluate(s, s->scratch, &legal);
}

static double nl_constraint(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;
    const constraint_ctx *c = data;
    tow_design_decode_unit(c->s->pb->space, u, c->s->scratch);
    return tow_design_constraint_value(c->s->pb->space, c->s->scratch, c->index);
}

/* An NLopt optimizer over [0, 1]^n with every rule constraint. NULL with the
 * reason in diag when NLopt refuses anything: an algorithm that cannot take
 * inequality constraints would otherwise run and silently ignore them. */
static nlopt_opt make_optimizer(search *s, nlopt_algorithm alg, constraint_ctx *cctx,
                                tow_diag_list *diag)
{
    const tow_design_space *sp = s->pb->space;
    unsigned n = (unsigned)sp->var_count;
    nlopt_opt o = nlopt_create(alg, n);
    if (!o) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: nlopt_create(%s) failed",
                     nlopt_algorithm_name(alg));
        return NULL;
    }
    nlopt_result r = nlopt_set_lower_bounds1(o, 0.0);
    const char *what = "lower bounds";
    if (r > 0) { r = nlopt_set_upper_bounds1(o, 1.0); what = "upper bounds"; }
    if (r > 0) { r = nlopt_set_max_objective(o, nl_objective, s); what = "objective"; }
    for (int c = 0; r > 0 && c < sp->constraint_count; c++) {
        cctx[c].s = s;
        cctx[c].index = c;
        r = nlopt_add_inequality_constraint(o, nl_constraint, &cctx[c], CONSTRAINT_TOL);
        what = sp->constraints[c].name;
    }
    if (r != NLOPT_SUCCESS) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                     "design: NLopt %s refused the %s%s (%s)", nlopt_algorithm_name(alg), what,
                     r == NLOPT_INVALID_ARGS ? " constraint: the algorithm does not support it" : "",
                     nlopt_result_to_string(r));
        nlopt_destroy(o);
        return NULL;
    }
    return o;
}

/* A COBYLA optimizer with its first step (scaled) set. */
static nlopt_opt make_local(search *s, constraint_ctx *cctx, double step, tow_diag_list *diag)
{
    nlopt_opt o = make_optimizer(s, NLOPT_LN_COBYLA, cctx, diag);
    if (!o)
        return NULL;
    if (nlopt_set_initial_step1(o, step) != NLOPT_SUCCESS ||
        nlopt_set_xtol_abs1(o, LOCAL_XTOL_UNIT) != NLOPT_SUCCESS) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: COBYLA refused its step settings");
        nlopt_destroy(o);
        return NULL;
    }
    return o;
}

/* Run o from u (updated) for at most maxeval evaluations. The return code is
 * kept; only a refusal to run at all is an error. */
static int run_optimizer(search *s, nlopt_opt o, double *u, long maxeval, int *code,
                         tow_diag_list *diag)
{
    nlopt_result r = nlopt_set_maxeval(o, (int)maxeval);
    if (r != NLOPT_SUCCESS) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: nlopt_set_maxeval: %s",
                     nlopt_result_to_string(r));
        return -1;
    }
    double f;
    s->current = o;
    s->run_best = -INFINITY;
    s->run_has_best = 0;
    r = nlopt_optimize(o, u, &f);
    s->current = NULL;
    *code = (int)r;
    if (r == NLOPT_INVALID_ARGS || r == NLOPT_OUT_OF_MEMORY || s->oom) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: nlopt_optimize (%s): %s",
                     nlopt_algorithm_name(nlopt_get_algorithm(o)),
                     s->oom ? "out of memory" : nlopt_result_to_string(r));
        return -1;
    }
    return 0;
}

/* ---- The stages ---- */

static int add_start(tow_design_result *res, const char *name)
{
    if (res->start_count >= TOW_DESIGN_RESULT_STARTS_MAX)
        return -1;
    tow_design_start *st = &res->starts[res->start_count];
    memset(st, 0, sizeof *st);
    snprintf(st->name, sizeof st->name, "%.*s", TOW_DESIGN_START_NAME_MAX - 1, name);
    st->local_objective = NAN;
    return res->start_count++;
}

/* Order of starts: legal first, then the higher score (as given, or after
 * the local runs when by_local), then the earlier start. */
static int start_before(const tow_design_result *res, int a, int b, int by_local)
{
    const tow_design_start *x = &res->starts[a], *y = &res->starts[b];
    if (x->legal != y->legal)
        return x->legal;
    double fx = by_local ? x->local_objective : x->objective;
    double fy = by_local ? y->local_objective : y->objective;
    fx = isnan(fx) ? -INFINITY : fx;
    fy = isnan(fy) ? -INFINITY : fy;
    if (fx != fy)
        return fx > fy;
    return a < b;
}

/* Insertion sort of order[0..n) (stable, and C11's qsort has no context). */
static void sort_starts(int *order, int n, const tow_design_result *res, int by_local)
{
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && start_before(res, order[j], order[j - 1], by_local); j--) {
            int t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
}

/* Stage 1: the given starts (repaired) and the structured ones, one batch. */
static int run_starts(search *s, double (*start_u)[TOW_DESIGN_VARS_MAX], tow_diag_list *diag)
{
    const tow_design_space *sp = s->pb->space;
    const tow_design_options *opt = s->opt;
    tow_design_result *out = s->res;
    tow_design_point *pts = malloc(TOW_DESIGN_STARTS_MAX * sizeof *pts);
    tow_design_eval *ev = calloc(TOW_DESIGN_STARTS_MAX, sizeof *ev);
    char (*names)[TOW_DESIGN_START_NAME_MAX] = calloc(TOW_DESIGN_STARTS_MAX, sizeof *names);
    int rc = 0;
    if (!pts || !ev || !names) {
        rc = -1;
        goto done;
    }
    int count = 0;
    for (int i = 0; i < opt->start_count && count < TOW_DESIGN_STARTS_MAX; i++, count++) {
        pts[count] = opt->starts[i];
        if (tow_design_repair(sp, &pts[count]) < 0)
            tow_diag_add(diag, TOW_DIAG_WARNING, NULL, 0,
                         "design: start '%s' cannot be moved into the constraints; it is tried "
                         "as it is and cannot be the answer",
                         opt->start_names ? opt->start_names[i] : "given start");
        snprintf(names[count], sizeof names[count], "%s",
                 opt->start_names ? opt->start_names[i] : "given start");
    }
    count += tow_design_structured_starts(sp, pts + count, names + count,
                                          TOW_DESIGN_STARTS_MAX - count);
    if (count > s->epoch_end)
        count = (int)s->epoch_end;      /* a tiny budget: the first starts only */
    s->res->batches++;
    if (tow_design_evaluate_batch(s->pb, pts, count, ev) != 0) {
        for (int i = 0; i < count; i++)
            tow_design_eval_free(&ev[i]);
        rc = -1;
        goto done;
    }
    for (int i = 0; i < count; i++) {
        int k = add_start(out, names[i]);
        out->starts[k].legal = ev[i].legal;
        out->starts[k].objective = record(s, &pts[i], &ev[i]);
        tow_design_encode_unit(sp, &pts[i], start_u[k]);
        if (out->starts[k].legal && !(out->starts[k].objective <= out->best_start_objective))
            out->best_start_objective = out->starts[k].objective;
    }
done:
    free(pts);
    free(ev);
    free(names);
    return rc;
}

/* Stage 2: ISRES from the best start, when asked and the budget allows a
 * few generations. */
static int run_global(search *s, double (*start_u)[TOW_DESIGN_VARS_MAX], constraint_ctx *cctx,
                      tow_diag_list *diag)
{
    const tow_design_space *sp = s->pb->space;
    tow_design_result *out = s->res;
    int n = sp->var_count;
    long global = (long)(s->opt->global_fraction * (double)(s->epoch_end - out->evals));
    if (global < 4L * (n + 1))
        return 0;
    nlopt_srand(s->opt->seed);
    nlopt_opt o = make_optimizer(s, NLOPT_GN_ISRES, cctx, diag);
    if (!o)
        return -1;
    long pop = global / 10;
    pop = pop < 2L * (n + 1) ? 2L * (n + 1) : pop > ISRES_POP_MAX_PER_VAR * (n + 1)
                                                 ? ISRES_POP_MAX_PER_VAR * (n + 1) : pop;
    if (nlopt_set_population(o, (unsigned)pop) != NLOPT_SUCCESS) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: nlopt_set_population refused");
        nlopt_destroy(o);
        return -1;
    }
    double u[TOW_DESIGN_VARS_MAX];
    memcpy(u, start_u[0], sizeof u);
    if (s->have_best)
        tow_design_encode_unit(sp, &out->best, u);
    s->stage = "global search (ISRES)";
    long before = out->evals;
    int rc = run_optimizer(s, o, u, global, &out->global_code, diag);
    nlopt_destroy(o);
    out->evals_global = out->evals - before;
    out->global_ran = 1;
    if (rc)
        return -1;
    if (s->have_best) {
        int k = add_start(out, "global search result");
        if (k >= 0) {
            out->starts[k].objective = out->best_eval.objective;
            out->starts[k].legal = 1;
            tow_design_encode_unit(sp, &out->best, start_u[k]);
        }
    }
    return 0;
}

/* Stage 3: COBYLA by successive halving over the starts in order[0..count)
 * (best first after sorting; at most local_starts, as many as the epoch's
 * budget allows a real run for): each gets a run from half the local
 * budget; the better half continues from where it got to with half of what
 * is left and half the step, and so on until one remains, which gets the
 * rest of the epoch. */
static int run_local(search *s, double (*start_u)[TOW_DESIGN_VARS_MAX], constraint_ctx *cctx,
                     int *order, int count, tow_diag_list *diag)
{
    const tow_design_space *sp = s->pb->space;
    tow_design_result *out = s->res;
    int n = sp->var_count;
    sort_starts(order, count, out, 0);
    long remaining = s->epoch_end - out->evals;
    long min_run = 2L * (n + 1);          /* a simplex and a few steps */
    int alive = (int)(remaining / (2 * min_run));
    int cap = s->opt->local_starts > 0 ? s->opt->local_starts : count;
    alive = alive < 1 ? 1 : alive > cap ? cap : alive;
    if (alive > count)
        alive = count;
    if (alive < 1)
        return 0;
    s->stage = "local search (COBYLA)";
    for (int round = 0;; round++) {
        long left = s->epoch_end - out->evals;
        long round_budget = alive > 1 ? left / 2 : left, spent = 0;
        if (left < (round > 0 ? n + 2 : 2))
            break;
        for (int r = 0; r < alive; r++) {
            long share = (round_budget - spent) / (alive - r);
            if (share < 2)
                break;
            int k = order[r];
            nlopt_opt o = make_local(s, cctx, LOCAL_STEP_UNIT / (1 << (round < 3 ? round : 3)),
                                     diag);
            if (!o)
                return -1;
            double u[TOW_DESIGN_VARS_MAX];
            memcpy(u, start_u[k], sizeof u);
            s->start_index = k;
            long before = out->evals;
            int rc = run_optimizer(s, o, u, share, &out->starts[k].nlopt_code, diag);
            nlopt_destroy(o);
            tow_design_start *st = &out->starts[k];
            st->local_run = 1;
            st->local_evals += out->evals - before;
            spent += out->evals - before;
            if (s->run_has_best && !(s->run_best <= st->local_objective)) {
                st->local_objective = s->run_best;
                tow_design_encode_unit(sp, s->run_best_point, start_u[k]); /* continue here */
            }
            s->start_index = -1;
            if (rc)
                return -1;
        }
        if (alive == 1)
            break;
        sort_starts(order, alive, out, 1);
        alive = (alive + 1) / 2;
    }
    return 0;
}

/* Stage 4: polish the winner at shrinking steps while the budget lasts. */
static int run_polish(search *s, constraint_ctx *cctx, tow_diag_list *diag)
{
    const tow_design_space *sp = s->pb->space;
    tow_design_result *out = s->res;
    int n = sp->var_count;
    s->stage = "polish (COBYLA)";
    long polish_before = out->evals;
    for (double step = 0.5 * LOCAL_STEP_UNIT;
         s->have_best && step >= POLISH_STEP_MIN && s->epoch_end - out->evals >= n + 2; step *= 0.5) {
        nlopt_opt o = make_local(s, cctx, step, diag);
        if (!o)
            return -1;
        double u[TOW_DESIGN_VARS_MAX];
        tow_design_encode_unit(sp, &out->best, u);
        int code;
        s->start_index = out->winning_start;   /* credit the polish to the start it continues */
        char found[sizeof out->found_by];
        memcpy(found, out->found_by, sizeof found);
        double before = out->best_eval.objective;
        int rc = run_optimizer(s, o, u, s->epoch_end - out->evals, &code, diag);
        nlopt_destroy(o);
        s->start_index = -1;
        if (rc)
            return -1;
        if (out->best_eval.objective > before)
            snprintf(out->found_by, sizeof out->found_by, "%.60s, then polished", found);
        else
            memcpy(out->found_by, found, sizeof found);
    }
    out->evals_polish += out->evals - polish_before;
    return 0;
}

/* Later epochs' starts: the best point so far (COBYLA restarted with its
 * full step can leave where it stopped), then the starts no local run has
 * tried yet, best first, then copies of the best moved by EPOCH_MOVE of
 * each range (signs from splitmix64 of the seed, the epoch and the copy).
 * Writes their indices to order; returns how many. */
#define EPOCH_MOVE 0.03
static int epoch_starts(search *s, int epoch, double (*start_u)[TOW_DESIGN_VARS_MAX], int *order)
{
    const tow_design_space *sp = s->pb->space;
    tow_design_result *out = s->res;
    int want = s->opt->local_starts > 0 ? s->opt->local_starts : TOW_DESIGN_LOCAL_STARTS_DEFAULT;
    int n = 0;
    char name[TOW_DESIGN_START_NAME_MAX];
    snprintf(name, sizeof name, "epoch %d: the best so far", epoch);
    int k = add_start(out, name);
    if (k < 0)
        return 0;
    out->starts[k].objective = out->best_eval.objective;
    out->starts[k].legal = 1;
    tow_design_encode_unit(sp, &out->best, start_u[k]);
    order[n++] = k;
    int fresh[TOW_DESIGN_RESULT_STARTS_MAX], fresh_n = 0;
    for (int i = 0; i < out->start_count; i++)
        if (!out->starts[i].local_run && out->starts[i].legal && i != k)
            fresh[fresh_n++] = i;
    sort_starts(fresh, fresh_n, out, 0);
    for (int i = 0; i < fresh_n && n < want; i++)
        order[n++] = fresh[i];
    for (int j = 1; n < want; j++) {
        tow_design_point *p = s->scratch;
        double v[TOW_DESIGN_VARS_MAX];
        memcpy(v, out->best.v, sizeof v);
        uint64_t state = (uint64_t)s->opt->seed * 0x9E3779B97F4A7C15ull + (uint64_t)epoch * 1000003u + (uint64_t)j;
        for (int i = 0; i < sp->var_count; i++) {
            int sign = (tow_bracket_splitmix64(&state) >> 63) ? 1 : -1;
            v[i] += sign * EPOCH_MOVE * (sp->hi[i] - sp->lo[i]);
        }
        tow_design_decode(sp, v, p);
        tow_design_repair(sp, p);
        snprintf(name, sizeof name, "epoch %d: the best, moved %d", epoch, j);
        k = add_start(out, name);
        if (k < 0)
            break;
        /* Its score is not known until a local run evaluates it: it sorts
         * after the starts that have one. */
        out->starts[k].objective = -INFINITY;
        out->starts[k].legal = 1;
        tow_design_encode_unit(sp, p, start_u[k]);
        order[n++] = k;
    }
    return n;
}

int tow_design_run(const tow_design_problem *pb, const tow_design_options *opt,
                   tow_design_result *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    out->winning_start = -1;
    out->best_start_objective = NAN;     /* until a legal start is seen */
    if (pb->opponent_count < 1) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: no opponents to design against");
        return -1;
    }
    search s;
    memset(&s, 0, sizeof s);
    s.pb = pb;
    s.opt = opt;
    s.res = out;
    s.budget = opt->evals;
    long epoch = opt->epoch_evals > 0 ? opt->epoch_evals : TOW_DESIGN_EVALS_DEFAULT;
    s.epoch_end = s.budget < epoch ? s.budget : epoch;
    s.stage = "starts";
    s.start_index = -1;
    s.run_best = -INFINITY;
    s.run_best_point = malloc(sizeof *s.run_best_point);
    s.scratch = malloc(sizeof *s.scratch);
    double (*start_u)[TOW_DESIGN_VARS_MAX] = calloc(TOW_DESIGN_RESULT_STARTS_MAX, sizeof *start_u);
    constraint_ctx cctx[TOW_DESIGN_CONSTRAINTS_MAX];
    int rc = -1;
    if (!s.run_best_point || !s.scratch || !start_u || run_starts(&s, start_u, diag) != 0) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: out of memory");
        goto done;
    }
    if (run_global(&s, start_u, cctx, diag) != 0)
        goto done;
    int *order = malloc(TOW_DESIGN_RESULT_STARTS_MAX * sizeof *order);
    if (!order)
        goto done;
    for (int i = 0; i < out->start_count; i++)
        order[i] = i;
    int failed = run_local(&s, start_u, cctx, order, out->start_count, diag) != 0 ||
                 run_polish(&s, cctx, diag) != 0;
    out->epochs = 1;
    /* More budget than one epoch: more epochs, each from the best so far
     * and the starts not yet searched, until the budget is spent (or an
     * epoch finds nothing left to do). The first epoch is exactly what its
     * budget alone would do, so more budget never gives a worse answer. */
    while (!failed && s.have_best && out->evals < s.budget) {
        long before = out->evals;
        s.epoch_end = before + epoch < s.budget ? before + epoch : s.budget;
        int count = epoch_starts(&s, out->epochs + 1, start_u, order);
        if (count == 0)
            break;
        out->epochs++;
        s.stage = "local search (COBYLA)";
        failed = run_local(&s, start_u, cctx, order, count, diag) != 0 ||
                 run_polish(&s, cctx, diag) != 0;
        if (out->evals == before)
            break;
    }
    free(order);
    if (failed)
        goto done;
    if (!s.have_best) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                     "design: no candidate passed the entry check in %ld evaluations "
                     "(the rules may leave no legal muscle in the search box)", out->evals);
        goto done;
    }
    rc = 0;
done:
    free(s.run_best_point);
    free(s.scratch);
    free(start_u);
    return rc;
}

void tow_design_result_free(tow_design_result *r)
{
    if (!r)
        return;
    tow_design_eval_free(&r->best_eval);
}
