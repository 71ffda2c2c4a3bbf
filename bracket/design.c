/* design.c - the design search (tow_design.h): starts, global, local, polish.
 *
 * Why this shape: in ~20 dimensions a global method alone spends its budget
 * sampling and stalls well short of what a local method reaches from a good
 * point (issue 6). So the search
 *   1. evaluates a few structured starts (constant excitation, a late pulse,
 *      on/off alternations, short and long fibers), each repaired into the
 *      constraints;
 *   2. runs NLopt ISRES (stochastic ranking handles the inequality
 *      constraints) on a share of the budget, from the best start;
 *   3. runs NLopt COBYLA from the starts and the global result by successive
 *      halving (all get a short run, the better half continues, ...);
 *   4. polishes the winner with COBYLA at shrinking steps while budget remains.
 * NLopt sees the variables scaled to [0, 1]. The answer is the best candidate
 * that passed the entry check in any stage (NLopt's own final point may sit a
 * hair outside a constraint, within its tolerance, and would be illegal).
 *
 * Determinism: nlopt_srand(seed) fixes ISRES, COBYLA uses no random numbers,
 * and an evaluation's matches run in parallel but are summed in opponent
 * order, so a seed always gives the same file. */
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
    o->evals = 2000;
    o->seed = 1;
    o->global_fraction = 0.15;
}

/* The search's running state, shared with the NLopt callbacks. */
typedef struct {
    const tow_design_problem *pb;
    const tow_design_options *opt;
    tow_design_result *res;
    long budget;                /* evaluations allowed in total */
    const char *stage;          /* current stage, for found_by and progress */
    int start_index;            /* start of the current local run, -1 outside one */
    int have_best;              /* 1 once a legal candidate was seen */
    double run_best;            /* best legal score within the current NLopt run */
    int run_has_best;           /* 1 once the current run saw a legal candidate */
    tow_design_point run_best_point; /* that candidate */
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
    tow_design_progress p = {s->stage,
                             s->start_index >= 0 ? s->res->starts[s->start_index].name : NULL,
                             s->res->evals, s->budget,
                             s->have_best ? s->res->best_eval.objective : -INFINITY};
    s->opt->progress(&p, s->opt->progress_ctx);
}

/* Evaluate p, count it, and keep it if it is the best legal candidate yet. */
static double evaluate(search *s, const tow_design_point *p, int *legal)
{
    tow_design_eval e;
    if (tow_design_evaluate(s->pb, p, &e) != 0) {
        s->oom = 1;
        tow_design_eval_free(&e);
        if (s->current)
            nlopt_force_stop(s->current);
        *legal = 0;
        return TOW_DESIGN_FAIL_PULL_M;
    }
    s->res->evals++;
    *legal = e.legal;
    double f = e.objective;
    if (e.legal && (!s->have_best || f > s->res->best_eval.objective)) {
        tow_design_eval_free(&s->res->best_eval);
        s->res->best_eval = e;          /* take over the arrays */
        s->res->best = *p;
        s->have_best = 1;
        s->res->winning_start = s->start_index;
        if (s->start_index >= 0)
            snprintf(s->res->found_by, sizeof s->res->found_by, "%s from start '%s'", s->stage,
                     s->res->starts[s->start_index].name);
        else
            snprintf(s->res->found_by, sizeof s->res->found_by, "%s", s->stage);
    } else {
        tow_design_eval_free(&e);
    }
    if (e.legal && (!s->run_has_best || f > s->run_best)) {
        s->run_best = f;
        s->run_best_point = *p;
        s->run_has_best = 1;
    }
    progress(s);
    return f;
}

static double nl_objective(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;                 /* derivative-free algorithms only */
    search *s = data;
    if (s->res->evals >= s->budget || s->oom) {
        nlopt_force_stop(s->current);
        return TOW_DESIGN_FAIL_PULL_M;
    }
    tow_design_point p;
    tow_design_decode_unit(s->pb->space, u, &p);
    int legal;
    return evaluate(s, &p, &legal);
}

static double nl_constraint(unsigned n, const double *u, double *grad, void *data)
{
    (void)n;
    (void)grad;
    const constraint_ctx *c = data;
    tow_design_point p;
    tow_design_decode_unit(c->s->pb->space, u, &p);
    return tow_design_constraint_value(c->s->pb->space, &p, c->index);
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

/* ---- Structured starts ---- */

static double geo_mid(double lo, double hi)
{
    return lo > 0 ? sqrt(lo * hi) : 0.5 * (lo + hi);
}

/* Architecture of a start: strongest legal force at fiber length l0 with the
 * fastest fiber the power limit then allows, no pennation, the fastest
 * activation, and the tendon that puts the fiber at its optimal length when
 * the block is centred (a shorter tendon would start the fiber beyond the
 * active force-length curve, with no force at all); repair then lowers F0
 * into volume and power and fixes the time-constant gap. */
static void start_architecture(const tow_design_space *s, double *v, double l0)
{
    const tow_rules *r = s->rules;
    v[TOW_DV_FIBER_LENGTH] = l0;
    v[TOW_DV_MAX_FORCE] = s->hi[TOW_DV_MAX_FORCE];
    double lst = TOW_PATH_LENGTH_M - l0;
    v[TOW_DV_TENDON_SLACK] = lst < s->lo[TOW_DV_TENDON_SLACK] ? s->lo[TOW_DV_TENDON_SLACK]
                             : lst > s->hi[TOW_DV_TENDON_SLACK] ? s->hi[TOW_DV_TENDON_SLACK] : lst;
    v[TOW_DV_PENNATION] = s->lo[TOW_DV_PENNATION];
    double vmax = geo_mid(s->lo[TOW_DV_VMAX], s->hi[TOW_DV_VMAX]);
    if (r->volume_cm3.has_max && r->power_W.has_max) {
        /* The vmax at which volume and power limit F0 together. */
        double f_vol = tow_rules_force_at_volume_N(r, r->volume_cm3.max, l0);
        vmax = r->power_W.max / (f_vol * l0);   /* power(f_vol, vmax, l0) = the power limit */
    }
    v[TOW_DV_VMAX] = vmax < s->lo[TOW_DV_VMAX] ? s->lo[TOW_DV_VMAX]
                     : vmax > s->hi[TOW_DV_VMAX] ? s->hi[TOW_DV_VMAX] : vmax;
    v[TOW_DV_TAU_ACT] = s->lo[TOW_DV_TAU_ACT];
    v[TOW_DV_TAU_DEACT] = s->lo[TOW_DV_TAU_DEACT];
}

/* Excitation of `pulses` pulses at `level`, pulse j on [on[j], off[j]]; the
 * unused pulses are empty at t = 0 with level 1 (so a local step that opens
 * one gives a real pulse). */
static void start_excitation(const tow_design_space *s, double *v, int pulses, const double *on,
                             const double *off, double level)
{
    int K = s->pulse_count, t0 = TOW_DV_ARCH_COUNT, l0i = TOW_DV_ARCH_COUNT + 2 * K;
    int unused = K - pulses;
    for (int k = 0; k < K; k++) {
        int j = k - unused;             /* used pulses last, so they sort last */
        v[t0 + 2 * k] = j >= 0 ? on[j] : 0.0;
        v[t0 + 2 * k + 1] = j >= 0 ? off[j] : 0.0;
        v[l0i + k] = j >= 0 ? level : s->hi[l0i + k];
    }
}

int tow_design_structured_starts(const tow_design_space *s, tow_design_point *pts,
                                 char (*names)[TOW_DESIGN_START_NAME_MAX], int max)
{
    const tow_rules *r = s->rules;
    double T = s->duration_s;
    /* The excitation budget: the integral limit when there is one, else half the match. */
    double budget = r->excitation_integral_s.has_max ? fmin(T, r->excitation_integral_s.max)
                                                     : 0.5 * T;
    double l0_mid = geo_mid(s->lo[TOW_DV_FIBER_LENGTH], s->hi[TOW_DV_FIBER_LENGTH]);
    double on[TOW_DESIGN_PULSES_MAX], off[TOW_DESIGN_PULSES_MAX];
    double v[TOW_DESIGN_VARS_MAX];
    int n = 0;
    for (int kind = 0; kind < 6 && n < max; kind++) {
        memset(v, 0, sizeof v);
        double l0 = kind == 4 ? s->lo[TOW_DV_FIBER_LENGTH]
                    : kind == 5 ? s->hi[TOW_DV_FIBER_LENGTH] : l0_mid;
        start_architecture(s, v, l0);
        int periods = kind == 2 ? 2 : s->pulse_count < 4 ? s->pulse_count : 4;
        switch (kind) {
        case 0:                         /* constant 0.5 over the whole match */
            on[0] = 0.0;
            off[0] = T;
            start_excitation(s, v, 1, on, off, 0.5);
            snprintf(names[n], TOW_DESIGN_START_NAME_MAX, "constant 0.5");
            break;
        case 1: case 4: case 5:         /* full excitation for the last `budget` seconds */
            on[0] = T - budget;
            off[0] = T;
            start_excitation(s, v, 1, on, off, 1.0);
            snprintf(names[n], TOW_DESIGN_START_NAME_MAX, "%s",
                     kind == 1 ? "late pulse" : kind == 4 ? "short fibers, late pulse"
                                                          : "long fibers, late pulse");
            break;
        default:                        /* on at the end of each of `periods` periods */
            for (int j = 0; j < periods; j++) {
                off[j] = T * (j + 1) / periods;
                on[j] = off[j] - budget / periods;
            }
            start_excitation(s, v, periods, on, off, 1.0);
            snprintf(names[n], TOW_DESIGN_START_NAME_MAX, "on/off, %d periods", periods);
            break;
        }
        if (kind == 3 && periods == 2)
            continue;                   /* K < 4 would repeat the 2-period start */
        tow_design_decode(s, v, &pts[n]);
        tow_design_repair(s, &pts[n]);  /* a start that cannot be repaired is still tried */
        n++;
    }
    return n;
}

/* ---- The stages ---- */

static int add_start(tow_design_result *res, const char *name)
{
    if (res->start_count >= TOW_DESIGN_STARTS_MAX)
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

int tow_design_run(const tow_design_problem *pb, const tow_design_options *opt,
                   tow_design_result *out, tow_diag_list *diag)
{
    memset(out, 0, sizeof *out);
    out->winning_start = -1;
    const tow_design_space *sp = pb->space;
    int n = sp->var_count;
    search s;
    memset(&s, 0, sizeof s);
    s.pb = pb;
    s.opt = opt;
    s.res = out;
    s.budget = opt->evals;
    s.stage = "starts";
    s.start_index = -1;
    s.run_best = -INFINITY;
    tow_design_point start_pts[TOW_DESIGN_STARTS_MAX];
    double start_u[TOW_DESIGN_STARTS_MAX][TOW_DESIGN_VARS_MAX];
    constraint_ctx cctx[TOW_DESIGN_CONSTRAINTS_MAX];
    if (pb->opponent_count < 1) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: no opponents to design against");
        return -1;
    }

    /* 1. Starts: the caller's (repaired) first, then the structured ones. */
    char names[TOW_DESIGN_STARTS_MAX][TOW_DESIGN_START_NAME_MAX];
    int count = 0;
    out->best_start_objective = NAN;     /* until a legal start is seen */
    if (opt->start) {
        start_pts[0] = *opt->start;
        if (tow_design_repair(sp, &start_pts[0]) < 0)
            tow_diag_add(diag, TOW_DIAG_WARNING, NULL, 0,
                         "design: the given start cannot be moved into the constraints; "
                         "it is tried as it is and cannot be the answer");
        snprintf(names[0], sizeof names[0], "given start");
        count = 1;
    }
    count += tow_design_structured_starts(sp, start_pts + count, names + count,
                                          TOW_DESIGN_STARTS_MAX - 1 - count);
    for (int i = 0; i < count && s.res->evals < s.budget; i++) {
        int k = add_start(out, names[i]);
        int legal;
        out->starts[k].objective = evaluate(&s, &start_pts[i], &legal);
        out->starts[k].legal = legal;
        tow_design_encode_unit(sp, &start_pts[i], start_u[k]);
        if (legal && !(out->starts[k].objective <= out->best_start_objective))
            out->best_start_objective = out->starts[k].objective;
    }
    if (s.oom)
        goto oom;

    /* 2. Global: ISRES from the best start, when the budget allows a few generations. */
    long remaining = s.budget - out->evals;
    long global = (long)(opt->global_fraction * (double)remaining);
    if (global >= 4L * (n + 1)) {
        nlopt_srand(opt->seed);
        nlopt_opt o = make_optimizer(&s, NLOPT_GN_ISRES, cctx, diag);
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
        tow_design_encode_unit(sp, s.have_best ? &out->best : &start_pts[0], u);
        s.stage = "global search (ISRES)";
        long before = out->evals;
        int rc = run_optimizer(&s, o, u, global, &out->global_code, diag);
        nlopt_destroy(o);
        out->evals_global = out->evals - before;
        out->global_ran = 1;
        if (rc)
            return -1;
        if (s.have_best) {
            int k = add_start(out, "global search result");
            if (k >= 0) {
                out->starts[k].objective = out->best_eval.objective;
                out->starts[k].legal = 1;
                tow_design_encode_unit(sp, &out->best, start_u[k]);
            }
        }
    }

    /* 3. Local: COBYLA by successive halving. Every start (as many as the
     * budget allows a real run for) gets a run from half the local budget;
     * the better half continues from where it got to with half of what is
     * left, and so on until one remains, which gets the rest. So budget flows
     * to the starts that lead somewhere, and every start is still tried. */
    int order[TOW_DESIGN_STARTS_MAX];
    for (int i = 0; i < out->start_count; i++)
        order[i] = i;
    sort_starts(order, out->start_count, out, 0);
    remaining = s.budget - out->evals;
    long min_run = 2L * (n + 1);          /* a simplex and a few steps */
    int alive = (int)(remaining / (2 * min_run));
    alive = alive < 1 ? 1 : alive > out->start_count ? out->start_count : alive;
    s.stage = "local search (COBYLA)";
    for (int round = 0;; round++) {
        long left = s.budget - out->evals;
        long round_budget = alive > 1 ? left / 2 : left, spent = 0;
        if (round > 0 && left < n + 2)
            break;
        for (int r = 0; r < alive; r++) {
            long share = (round_budget - spent) / (alive - r);
            if (share < 2)
                break;
            int k = order[r];
            nlopt_opt o = make_optimizer(&s, NLOPT_LN_COBYLA, cctx, diag);
            if (!o)
                return -1;
            if (nlopt_set_initial_step1(o, LOCAL_STEP_UNIT / (1 << (round < 3 ? round : 3))) !=
                    NLOPT_SUCCESS ||
                nlopt_set_xtol_abs1(o, LOCAL_XTOL_UNIT) != NLOPT_SUCCESS) {
                tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                             "design: COBYLA refused its step settings");
                nlopt_destroy(o);
                return -1;
            }
            double u[TOW_DESIGN_VARS_MAX];
            memcpy(u, start_u[k], sizeof u);
            s.start_index = k;
            long before = out->evals;
            int rc = run_optimizer(&s, o, u, share, &out->starts[k].nlopt_code, diag);
            nlopt_destroy(o);
            tow_design_start *st = &out->starts[k];
            st->local_run = 1;
            st->local_evals += out->evals - before;
            spent += out->evals - before;
            if (s.run_has_best && !(s.run_best <= st->local_objective)) {
                st->local_objective = s.run_best;
                tow_design_encode_unit(sp, &s.run_best_point, start_u[k]); /* continue from here */
            }
            s.start_index = -1;
            if (rc)
                return -1;
        }
        if (alive == 1)
            break;
        sort_starts(order, alive, out, 1);
        alive = (alive + 1) / 2;
    }

    /* 4. Polish the winner at shrinking steps while the budget lasts. */
    s.stage = "polish (COBYLA)";
    long polish_before = out->evals;
    for (double step = 0.5 * LOCAL_STEP_UNIT;
         s.have_best && step >= POLISH_STEP_MIN && s.budget - out->evals >= n + 2; step *= 0.5) {
        nlopt_opt o = make_optimizer(&s, NLOPT_LN_COBYLA, cctx, diag);
        if (!o)
            return -1;
        if (nlopt_set_initial_step1(o, step) != NLOPT_SUCCESS ||
            nlopt_set_xtol_abs1(o, LOCAL_XTOL_UNIT) != NLOPT_SUCCESS) {
            nlopt_destroy(o);
            tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: COBYLA refused its step settings");
            return -1;
        }
        double u[TOW_DESIGN_VARS_MAX];
        tow_design_encode_unit(sp, &out->best, u);
        int origin = out->winning_start, code;
        s.start_index = origin;         /* credit the polish to the start it continues */
        char found[sizeof out->found_by];
        memcpy(found, out->found_by, sizeof found);
        double before = out->best_eval.objective;
        int rc = run_optimizer(&s, o, u, s.budget - out->evals, &code, diag);
        nlopt_destroy(o);
        s.start_index = -1;
        if (rc)
            return -1;
        if (out->best_eval.objective > before)
            snprintf(out->found_by, sizeof out->found_by, "%.60s, then polished", found);
        else
            memcpy(out->found_by, found, sizeof found);
    }
    out->evals_polish = out->evals - polish_before;

    if (!s.have_best) {
        tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0,
                     "design: no candidate passed the entry check in %ld evaluations "
                     "(the rules may leave no legal muscle in the search box)", out->evals);
        return -1;
    }
    return 0;
oom:
    tow_diag_add(diag, TOW_DIAG_ERROR, NULL, 0, "design: out of memory");
    return -1;
}

void tow_design_result_free(tow_design_result *r)
{
    if (!r)
        return;
    tow_design_eval_free(&r->best_eval);
}

/* ---- Sensitivity ---- */

long tow_design_sensitivity_table(const tow_design_problem *pb, const tow_design_point *best,
                                  double best_objective, tow_design_sensitivity *rows)
{
    const tow_design_space *sp = pb->space;
    long evals = 0;
    for (int i = 0; i < sp->var_count; i++) {
        tow_design_sensitivity *row = &rows[i];
        memset(row, 0, sizeof *row);
        tow_design_var_name(sp, i, row->name, sizeof row->name);
        row->value = best->v[i];
        for (int d = 0; d < 2; d++) {
            double moved = best->v[i] * (d ? 1.05 : 0.95);
            if (best->v[i] == 0.0) {
                row->status[d] = TOW_SENS_ZERO;
                snprintf(row->why[d], sizeof row->why[d], "value 0: no relative change");
                continue;
            }
            if (moved < sp->lo[i] || moved > sp->hi[i]) {
                row->status[d] = TOW_SENS_BOUND;
                snprintf(row->why[d], sizeof row->why[d], "outside [%g, %g]", sp->lo[i],
                         sp->hi[i]);
                continue;
            }
            double v[TOW_DESIGN_VARS_MAX];
            memcpy(v, best->v, sizeof v);
            v[i] = moved;
            tow_design_point p;
            tow_design_decode(sp, v, &p);
            tow_design_eval e;
            int rc = tow_design_evaluate(pb, &p, &e);
            evals++;
            if (rc != 0) {
                tow_design_eval_free(&e);
                return -1;
            }
            row->status[d] = e.legal ? TOW_SENS_LEGAL : TOW_SENS_ILLEGAL;
            if (e.legal)
                row->delta[d] = e.objective - best_objective;
            else
                snprintf(row->why[d], sizeof row->why[d], "%.95s", e.why);
            tow_design_eval_free(&e);
        }
    }
    return evals;
}
