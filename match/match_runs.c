/* match_runs.c - the simulations behind one match (issue 17).
 *
 * Failure chain: a run that fails is replayed at 100 times tighter
 * tolerances with ten times the steps, then with CVODE BDF; if every
 * attempt fails, the side whose state stopped the simulation (the engine's
 * tow_sim_blame) loses, or the better seed wins when no side is to blame.
 *
 * Certified winners: a run at relative tolerance rtol that took N solver
 * steps carries the bound b = tow_match_bound_m(rtol, N) on |x(1) - the
 * exact x(1)| (and the same in m s on the x integral): the solvers control
 * the error of each step, so what a run can get wrong grows with its steps
 * (an entry with 999 excitation points takes 10,000 and more). The verdict
 * stands when every x(1) within b of the run's gives it
 * (tow_match_verdict_certain); otherwise the match is replayed at
 * TOW_MATCH_CERTIFY_RTOL_1, then _2. A replay's bound is the larger of its
 * a priori bound and how far it moved x(1) (and the x integral, per second)
 * from the looser run: that difference is about the looser run's error,
 * which bounds the tighter one's. The last certification tolerance decides
 * in any case (certain says whether its bound held the verdict). Most
 * matches are decided by their first run: only x(1) within about 1.4e-4 m
 * of the tie band replays.
 *
 * Tie-breaks: the x integral is a solver state, bounded like x(1) (per
 * second of the match). The excitation integrals are not: each is
 * tow_muscle_excitation_integral, an exact quadrature of the clamped
 * excitation function (function/: the pieces cut where they cross 0 and 1,
 * three-point Gauss-Legendre on each cubic piece, exact for degree 5),
 * the same at every tolerance, so their dead band is certain as computed.
 *
 * Exact ties (exact_tie): when x(t) = 0 is the exact solution, the tie is
 * certain from the first run, with bounds 0 and no replay: the two entries
 * build to the same physics (entry/: tow_entry_same_physics; by the mirror
 * symmetry of the system the block never moves), neither ever pulls
 * (engine: tow_muscle_never_pulls), or the run kept x at 0 bit for bit (the
 * two tendon forces agreed exactly at every evaluation: the same physics
 * over this match, e.g. constants a law never reads).
 */
#include "match_internal.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Solver memory of this thread, kept from match to match (a league plays
 * hundreds of thousands); tow_match_thread_done() gives it back. */
static _Thread_local tow_sim_workspace *thread_ws;

void tow_match_thread_done(void)
{
    tow_sim_workspace_free(thread_ws);
    thread_ws = NULL;
}

/* One run's options. */
typedef struct {
    tow_sim_options opt;        /* tolerances, solver, step limit */
} run_plan;

double tow_match_bound_m(double rtol, long steps)
{
    long n = steps > TOW_MATCH_BOUND_MIN_STEPS ? steps : TOW_MATCH_BOUND_MIN_STEPS;
    return TOW_MATCH_BOUND_M_PER_RTOL_STEP * rtol * (double)n;
}

static run_plan plan(int with_trajectory, tow_solver_kind solver, double rtol, double atol_x_m,
                     long max_steps)
{
    run_plan p;
    tow_match_sim_options(&p.opt, with_trajectory);
    p.opt.solver = solver;
    p.opt.rtol = rtol;
    p.opt.atol_x_m = atol_x_m;
    p.opt.max_steps = max_steps;
    return p;
}

/* One simulation attempt; 0 when it reached t = 1 s with finite numbers. */
static int attempt(const tow_muscle *m1, const tow_muscle *m2, const tow_sim_options *opt,
                   tow_sim_result *res, char *why, size_t why_size)
{
    tow_diag_list diag = {0};
    memset(res, 0, sizeof *res);
    if (!thread_ws)
        thread_ws = tow_sim_workspace_create();
    int rc = thread_ws ? tow_simulate_in(thread_ws, m1, m2, opt, res, &diag)
                       : tow_simulate(m1, m2, opt, res, &diag);
    int ok = rc == 0 && res->ok && isfinite(res->x_final_m) &&
             isfinite(res->x_integral_m_s) && isfinite(res->excitation_integral[0]) &&
             isfinite(res->excitation_integral[1]);
    if (!ok) {
        if (res->failure[0])
            snprintf(why, why_size, "%s", res->failure);
        else if (diag.count > 0 && diag.items[diag.count - 1].message)
            snprintf(why, why_size, "%s", diag.items[diag.count - 1].message);
        else
            snprintf(why, why_size, "simulation returned non-finite results");
    }
    tow_diag_free(&diag);
    return ok ? 0 : -1;
}

/* Take over the numbers (and the trajectory) of a finished simulation. */
static void take_result(tow_match_result *out, tow_sim_result *res, const run_plan *p,
                        double x1_bound_m)
{
    /* + 0.0 turns an exact -0 into +0: an exact tie prints as 0. */
    out->x1_m = res->x_final_m + 0.0;
    out->x_dot1_m_s = res->x_dot_final_m_s + 0.0;
    out->x_integral_m_s = res->x_integral_m_s + 0.0;
    for (int s = 0; s < 2; s++) {
        out->excitation_integral_s[s] = res->excitation_integral[s];
        out->peak_force_N[s] = res->peak_force_N[s];
    }
    out->support_hits = res->support_hits;
    out->decided_rtol = p->opt.rtol;
    out->decided_solver = p->opt.solver;
    out->x1_bound_m = x1_bound_m;
    out->x_integral_bound_m_s = x1_bound_m * TOW_MATCH_DURATION_S;
    free(out->trajectory.rows);
    out->trajectory = res->trajectory;          /* ownership moves to the match */
    memset(&res->trajectory, 0, sizeof res->trajectory);
}

int tow_match_verdict_certain(double x1_m, double x1_bound_m, double x_integral_m_s,
                          double x_integral_bound_m_s)
{
    double ax = fabs(x1_m);
    if (ax - x1_bound_m > TOW_MATCH_TIE_X_M)
        return 1; /* outside the band, on one side, whatever the error */
    if (ax + x1_bound_m > TOW_MATCH_TIE_X_M)
        return 0; /* the band's edge is within the bound */
    /* Certainly a tie: the x integral decides next, with its own dead band;
     * the later tie-breaks (excitation integrals, seeds) are exact. */
    double ai = fabs(x_integral_m_s);
    return ai - x_integral_bound_m_s > TOW_MATCH_TIE_X_INTEGRAL_M_S ||
           ai + x_integral_bound_m_s <= TOW_MATCH_TIE_X_INTEGRAL_M_S;
}

/* Is x(t) = 0 the exact solution of this match (the first run's numbers
 * in out)? See the file comment. */
static int exact_tie(const tow_muscle *a, const tow_muscle *b, const tow_sim_options *opt,
                     const tow_match_result *out)
{
    if (opt->motion != TOW_MOTION_FREE || opt->start_m != 0.0)
        return 0;
    /* Mirror images: the forces of the two sides are equal while x = 0, so
     * x stays 0. */
    if (tow_entry_same_physics(a, b))
        return 1;
    if (out->x1_m != 0.0 || out->x_integral_m_s != 0.0 || out->x_dot1_m_s != 0.0 ||
        out->support_hits != 0)
        return 0;
    /* Both muscles pull with zero force from the start at the centred path
     * (both paths are TOW_PATH_LENGTH_M long there). */
    if (tow_muscle_never_pulls(a, TOW_PATH_LENGTH_M, opt->passive_on, opt->duration_s) &&
        tow_muscle_never_pulls(b, TOW_PATH_LENGTH_M, opt->passive_on, opt->duration_s))
        return 1;
    /* The run stayed at x = 0 bit for bit: F2 - F1 was exactly 0 at every
     * evaluation (the x integral, a solver state, would otherwise not be 0). */
    return out->peak_force_N[0] == out->peak_force_N[1];
}

static tow_match_failure rule_for(tow_sim_blame b)
{
    return b == TOW_BLAME_MUSCLE1 ? TOW_MATCH_FAILED_LEFT_LOSES
           : b == TOW_BLAME_MUSCLE2 ? TOW_MATCH_FAILED_RIGHT_LOSES
                                    : TOW_MATCH_FAILED_NO_SIDE;
}

/* One certification replay at rtol (ERK, atol rtol / 100); 0 when it
 * finished, its numbers in res. */
static int replay(const tow_muscle *a, const tow_muscle *b, int with_trajectory, double rtol,
                  tow_match_result *out, tow_sim_result *res, run_plan *p)
{
    char why[256];
    *p = plan(with_trajectory, TOW_SOLVER_ERK, rtol, rtol / 100.0, TOW_MATCH_CERTIFY_MAX_STEPS);
    out->runs++;
    int failed = attempt(a, b, &p->opt, res, why, sizeof why) != 0;
    out->steps += res->steps;
    out->events += res->events;
    if (failed)
        tow_sim_result_free(res);
    return failed ? -1 : 0;
}

/* The bound of a replay: the larger of its a priori bound and how far it
 * moved x(1) (and the x integral, per second) from the looser run before
 * it, x1_m / x_integral_m_s. That difference is about the looser run's
 * error, which bounds the tighter run's (errors fall with the tolerance, if
 * not in proportion: README, "Accuracy"); the a priori bound is a floor. */
static double replay_bound_m(const tow_sim_result *res, double rtol, double x1_m,
                             double x_integral_m_s)
{
    double moved = fabs(res->x_final_m - x1_m);
    double moved_integral = fabs(res->x_integral_m_s - x_integral_m_s);
    return fmax(tow_match_bound_m(rtol, res->steps),
                fmax(moved, moved_integral / TOW_MATCH_DURATION_S));
}

/* Certification of a match (min_replays 0): replays at
 * TOW_MATCH_CERTIFY_RTOL_FIRST, _1, _2 until the verdict is certain.
 *
 * The bound that certifies is that of the first run, known a posteriori:
 * with x_d the first run's x(1), x_r a replay's and b_r the replay's bound
 * (|x_r - exact| <= b_r), the triangle inequality gives
 *     |x_d - exact| <= |x_d - x_r| + |x_r - exact| <= |x_d - x_r| + b_r,
 * honest whenever b_r is, and far below the first run's a priori bound
 * (15 rtol N: 4.6e-3 m for a 1000-point entry of 10,000 steps whose actual
 * error is 2e-9 m) because b_r carries 1/30 of its rtol or less. When the
 * verdict is certain within that bound, the match keeps the first run's
 * numbers (x(1), x integral, trajectory): what a match reports does not
 * depend on whether it needed certification, and a replay only certifies.
 * Otherwise the replay's own numbers and bound stand (certain or not) and
 * the next tolerance is tried; the last one decides in any case.
 *
 * A rung is skipped when its a priori bound with the steps a replay there
 * is predicted to take could not certify the first run's numbers: it
 * would most likely only cost its run. The prediction decides which rungs
 * run (and so which run reports), never whether a bound is honest. */
static void certify(const tow_muscle *a, const tow_muscle *b, int with_trajectory,
                    run_plan *last, long steps_d, tow_match_result *out)
{
    const double ladder[3] = {TOW_MATCH_CERTIFY_RTOL_FIRST, TOW_MATCH_CERTIFY_RTOL_1,
                              TOW_MATCH_CERTIFY_RTOL_2};
    out->certain = tow_match_verdict_certain(out->x1_m, out->x1_bound_m, out->x_integral_m_s,
                                             out->x_integral_bound_m_s);
    if (out->exact_tie || out->certain)
        return;
    /* The first run's numbers (after a failed attempt: the run that finished). */
    const double x_d = out->x1_m, xi_d = out->x_integral_m_s;
    double x_prev = x_d, xi_prev = xi_d;
    for (int k = 0; k < 3 && !out->certain; k++) {
        if (ladder[k] >= last->opt.rtol)
            continue; /* already that tight (a replay of the failure chain) */
        /* The replay's steps, predicted: N_d (rtol_d / rtol)^(1/7) fits
         * random pairs (274 -> 468 steps from 3e-8 to 1e-9, README
         * "Accuracy") and 1000-point toggles (9,600 -> 15,500 and 21,300 at
         * 1e-9 and 1e-10), where the excitation's stops keep the steps
         * from growing as rtol^(-1/5). */
        double predicted = (double)(steps_d > TOW_MATCH_BOUND_MIN_STEPS ? steps_d
                                                                        : TOW_MATCH_BOUND_MIN_STEPS) *
                           pow(last->opt.rtol / ladder[k], 1.0 / 7.0);
        double floor_m = tow_match_bound_m(ladder[k], (long)predicted);
        if (k < 2 && !tow_match_verdict_certain(x_d, floor_m, xi_d, floor_m * TOW_MATCH_DURATION_S))
            continue; /* would not certify: the next tolerance */
        tow_sim_result res;
        run_plan p;
        if (replay(a, b, with_trajectory, ladder[k], out, &res, &p) != 0)
            return; /* the last run that finished decides, not certain */
        double bound = replay_bound_m(&res, p.opt.rtol, x_prev, xi_prev);
        double first_bound = fabs(x_d - res.x_final_m) + bound;
        double first_integral_bound =
            fabs(xi_d - res.x_integral_m_s) + bound * TOW_MATCH_DURATION_S;
        if (tow_match_verdict_certain(x_d, first_bound, xi_d, first_integral_bound)) {
            /* The first run's numbers stand (out holds them), certified. */
            out->x1_bound_m = first_bound;
            out->x_integral_bound_m_s = first_integral_bound;
            out->certain = 1;
            tow_sim_result_free(&res);
            return;
        }
        x_prev = res.x_final_m;
        xi_prev = res.x_integral_m_s;
        take_result(out, &res, &p, bound);
        tow_sim_result_free(&res);
        *last = p;
        out->certain = tow_match_verdict_certain(out->x1_m, bound, out->x_integral_m_s,
                                                 out->x_integral_bound_m_s);
    }
}

/* Certification for a caller that ranks the numbers (min_replays > 0: the
 * qualifying pulls): at least min_replays replays at
 * TOW_MATCH_CERTIFY_RTOL_1, then _2, each replay's numbers taken (they are
 * the more precise ones), and more until the verdict is certain. */
static void certify_ranked(const tow_muscle *a, const tow_muscle *b, int with_trajectory,
                           int min_replays, run_plan *last, tow_match_result *out)
{
    const double ladder[2] = {TOW_MATCH_CERTIFY_RTOL_1, TOW_MATCH_CERTIFY_RTOL_2};
    out->certain = tow_match_verdict_certain(out->x1_m, out->x1_bound_m, out->x_integral_m_s,
                                             out->x_integral_bound_m_s);
    for (int k = 0; k < 2 && !out->exact_tie && (!out->certain || k < min_replays); k++) {
        if (ladder[k] >= last->opt.rtol)
            continue; /* already that tight (a replay of the failure chain) */
        tow_sim_result res;
        run_plan p;
        if (replay(a, b, with_trajectory, ladder[k], out, &res, &p) != 0)
            break; /* the last run that finished decides, not certain */
        double bound = replay_bound_m(&res, p.opt.rtol, out->x1_m, out->x_integral_m_s);
        take_result(out, &res, &p, bound);
        tow_sim_result_free(&res);
        *last = p;
        out->certain = tow_match_verdict_certain(out->x1_m, bound, out->x_integral_m_s,
                                                 out->x_integral_bound_m_s);
    }
}

void match_run(const tow_bracket_entry *left, const tow_bracket_entry *right,
               int with_trajectory, int min_replays, tow_match_result *out)
{
    memset(out, 0, sizeof *out);
    const tow_muscle *a = left->muscle, *b = right->muscle;
    tow_sim_options dflt;
    tow_match_sim_options(&dflt, with_trajectory);
    long steps = dflt.max_steps > 0 ? dflt.max_steps : 100000;
    /* The failure chain, tried in order until one finishes. */
    const run_plan chain[3] = {
        plan(with_trajectory, TOW_SOLVER_ERK, dflt.rtol, dflt.atol_x_m, steps),
        plan(with_trajectory, TOW_SOLVER_ERK, dflt.rtol * TOW_MATCH_REPLAY_RTOL_FACTOR,
             dflt.atol_x_m * TOW_MATCH_REPLAY_RTOL_FACTOR, steps * 10),
        plan(with_trajectory, TOW_SOLVER_BDF, TOW_MATCH_BDF_RTOL, TOW_MATCH_BDF_RTOL / 100.0,
             steps * 10),
    };
    tow_sim_result res;
    char why[256];
    tow_sim_blame blame = TOW_BLAME_NONE;
    int done = -1; /* index in chain of the run that finished */
    for (int k = 0; k < 3 && done < 0; k++) {
        out->runs++;
        if (attempt(a, b, &chain[k].opt, &res, why, sizeof why) == 0) {
            done = k;
            break;
        }
        if (!out->failure)
            out->failure = strdup(why);
        if (res.failure_blame != TOW_BLAME_NONE)
            blame = res.failure_blame; /* the latest attempt that names a side */
        out->replayed = 1;
        out->steps += res.steps;
        out->events += res.events;
        tow_sim_result_free(&res);
    }
    if (done < 0) {
        /* The failure rule: no trustworthy position (x1 = 0); the blamed side
         * loses (tow_match_decide), the excitation integrals are still shown. */
        out->ok = 0;
        out->failure_rule = rule_for(blame);
        out->excitation_integral_s[0] = tow_muscle_excitation_integral(a, 0.0, TOW_MATCH_DURATION_S);
        out->excitation_integral_s[1] = tow_muscle_excitation_integral(b, 0.0, TOW_MATCH_DURATION_S);
        return;
    }
    out->ok = 1;
    out->steps += res.steps;
    out->events += res.events;
    run_plan last = chain[done];
    const long first_steps = res.steps; /* of the run that finished */
    double bound = tow_match_bound_m(last.opt.rtol, first_steps);
    take_result(out, &res, &last, bound);
    tow_sim_result_free(&res);

    /* An exact tie: x(t) = 0 is the exact solution, no error to bound. */
    if (exact_tie(a, b, &last.opt, out)) {
        out->exact_tie = 1;
        out->x1_m = out->x_dot1_m_s = out->x_integral_m_s = 0.0; /* the run agrees */
        out->x1_bound_m = 0.0;
        out->x_integral_bound_m_s = 0.0;
    }
    if (min_replays > 0)
        certify_ranked(a, b, with_trajectory, min_replays, &last, out);
    else
        certify(a, b, with_trajectory, &last, first_steps, out);
}
