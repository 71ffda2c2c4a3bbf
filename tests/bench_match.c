/* bench_match.c - per-match cost and accuracy on random legal pairs
 * (issue 7). A benchmark, not a test: it prints `name: value` lines.
 *
 *   match_us_median, match_us_p95   wall time of tow_match_play (everything a
 *                                   tournament does per match but writing files),
 *                                   one core, default tolerances; per pair the
 *                                   fastest of TIMING_REPEATS runs
 *   x1_error_max_m                  largest |x(1) - x_tight(1)|, x_tight: ERK at rtol 1e-12
 *   steps_median, rhs_evals_median  integrator work per match
 *   match_us_per_step_median        per pair, its time over its steps
 *   dp45_*                          the same for the baseline of issue 16, a
 *                                   hand-written Dormand-Prince 5(4) (dp45.h),
 *                                   timed on the same pairs in the same loop:
 *                                   each repeat plays the match, then the
 *                                   baseline, so interference on a shared
 *                                   machine falls on both alike
 *   match_over_dp45_median          match_us_median / dp45_us_median
 *   rhs_floor_us_median             per pair its RHS evaluations times the time of
 *                                   one evaluation of both muscles
 *                                   (tow_muscle_evaluate twice, timed in a loop at
 *                                   states of the pair's range): what the match
 *                                   would cost if the solver itself cost nothing
 *   match_over_rhs_floor_median     match_us_median / rhs_floor_us_median
 *
 * Usage: bench_match [PAIRS] [SEED] [bdf|erk] */
#include "random_entry.h"
#include "tow_bracket.h"
#include "dp45.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

#define TIMING_REPEATS 5 /* runs per pair; the fastest counts */

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double now_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e6 + t.tv_nsec / 1e3;
}

/* Time of one evaluation of both muscles (the work of one right-hand side
 * evaluation, without the solver), us: at the states of the pair's own
 * match (its trajectory, every 10 ms), the fastest of 5 passes of 20 over
 * them. */
static double rhs_eval_us(tow_sim_workspace *ws, const tow_muscle *a, const tow_muscle *b)
{
    tow_sim_options o;
    tow_match_sim_options(&o, 1);
    o.sample_interval_s = 0.01;
    tow_sim_result res;
    if (tow_simulate_in(ws, a, b, &o, &res, NULL) != 0 || res.trajectory.count == 0) {
        tow_sim_result_free(&res);
        return 0.0;
    }
    const tow_sample *row = res.trajectory.rows;
    int rows = res.trajectory.count;
    tow_muscle_cursor ca = {0, 0, 0, 0}, cb = {0, 0, 0, 0};
    double best = INFINITY, sink = 0.0;
    for (int rep = 0; rep < 5; rep++) {
        double t0 = now_us();
        for (int pass = 0; pass < 20; pass++)
            for (int k = 0; k < rows; k++) {
                const tow_sample *q = &row[k];
                tow_muscle_eval ea, eb;
                tow_muscle_evaluate(a, q->excitation[0], TOW_PATH_LENGTH_M + q->x_m, q->activation[0],
                                    q->fiber_length_m[0] / a->optimal_fiber_length_m, 0, &ca, &ea);
                tow_muscle_evaluate(b, q->excitation[1], TOW_PATH_LENGTH_M - q->x_m, q->activation[1],
                                    q->fiber_length_m[1] / b->optimal_fiber_length_m, 0, &cb, &eb);
                sink += ea.fiber_velocity_free_norm + eb.fiber_velocity_free_norm;
            }
        double t1 = now_us();
        best = fmin(best, (t1 - t0) / (20.0 * rows));
    }
    tow_sim_result_free(&res);
    return sink == 12345.678 ? 2 * best : best; /* sink keeps the loop */
}

static double percentile(double *v, int n, double p)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    int k = (int)(p * (n - 1) + 0.5);
    return v[k];
}

int main(int argc, char **argv)
{
    int n = argc > 1 ? atoi(argv[1]) : 200;
    unsigned long long seed = argc > 2 ? strtoull(argv[2], NULL, 10) : 20261214ull;
    tow_solver_kind solver = argc > 3 && !strcmp(argv[3], "bdf") ? TOW_SOLVER_BDF : TOW_SOLVER_ERK;
    if (n < 1)
        n = 200;
    tow_muscle *m = calloc((size_t)2 * n, sizeof *m);
    tow_bracket_entry *e = calloc((size_t)2 * n, sizeof *e);
    double *us = malloc((size_t)n * sizeof *us), *steps = malloc((size_t)n * sizeof *steps);
    double *rhs = malloc((size_t)n * sizeof *rhs);
    double *dp_us = malloc((size_t)n * sizeof *dp_us), *dp_steps = malloc((size_t)n * sizeof *dp_steps);
    double *dp_rhs_evals = malloc((size_t)n * sizeof *dp_rhs_evals);
    double dp_err_max = 0.0;
    int dp_failures = 0;
    rnd_state r = {seed};
    for (int i = 0; i < 2 * n; i++) {
        random_legal_muscle(&m[i], "m", &r);
        e[i].muscle = &m[i];
        snprintf(e[i].id, sizeof e[i].id, "e%04d", i);
    }
    /* Accuracy reference: the same engine's ERK at rtol 1e-12 (issue 17). */
    tow_sim_workspace *ws = tow_sim_workspace_create();
    tow_sim_options tight;
    tow_match_sim_options(&tight, 0);
    tight.rtol = 1e-12;
    tight.atol_x_m = 1e-14;
    tight.max_steps = 1000000;
    tow_sim_options opt;
    tow_match_sim_options(&opt, 0);
    opt.solver = solver;
    double err_max = 0.0;
    int failures = 0, hits = 0;
    for (int i = 0; i < n; i++) {
        tow_sim_result ref, res;
        if (tow_simulate_in(ws, e[2 * i].muscle, e[2 * i + 1].muscle, &tight, &ref, NULL))
            failures++;
        if (tow_simulate_in(ws, e[2 * i].muscle, e[2 * i + 1].muscle, &opt, &res, NULL))
            failures++;
        double err = fabs(res.x_final_m - ref.x_final_m);
        if (err > err_max)
            err_max = err;
        hits += res.support_hits > 0;
        steps[i] = (double)res.steps;
        rhs[i] = (double)res.rhs_evals;
        dp45_result dr;
        if (dp45_simulate(e[2 * i].muscle, e[2 * i + 1].muscle, &dr) != 0) {
            dp_failures++;
            dr.steps = dr.rhs_evals = 0;
        } else if (fabs(dr.x1_m - ref.x_final_m) > dp_err_max) {
            dp_err_max = fabs(dr.x1_m - ref.x_final_m);
        }
        dp_steps[i] = (double)dr.steps;
        dp_rhs_evals[i] = (double)dr.rhs_evals;
    }
    tow_sim_workspace_free(ws);
    tow_sim_workspace *timing_ws = tow_sim_workspace_create();
    /* Timing: the tournament's own match function (default solver). Each
     * pair is played TIMING_REPEATS times and its fastest run kept: on a
     * shared machine a single run picks up other processes' interference,
     * which is not the match's cost. */
    for (int i = 0; i < n; i++) {
        us[i] = dp_us[i] = INFINITY;
        for (int rep = 0; rep < TIMING_REPEATS; rep++) {
            double d0 = now_us();
            dp45_result dr;
            dp45_simulate(e[2 * i].muscle, e[2 * i + 1].muscle, &dr);
            double d1 = now_us();
            if (d1 - d0 < dp_us[i])
                dp_us[i] = d1 - d0;
            double t0 = now_us(), t1;
            if (solver == TOW_SOLVER_ERK) {
                tow_match_result mr;
                tow_match_play(&e[2 * i], &e[2 * i + 1], 0, &mr);
                t1 = now_us();
                tow_match_result_free(&mr);
            } else { /* the same work through tow_simulate_in */
                tow_sim_result res;
                tow_simulate_in(timing_ws, e[2 * i].muscle, e[2 * i + 1].muscle, &opt, &res, NULL);
                t1 = now_us();
            }
            if (t1 - t0 < us[i])
                us[i] = t1 - t0;
        }
    }
    double *per_step = malloc((size_t)n * sizeof *per_step), *floor_us = malloc((size_t)n * sizeof *floor_us);
    for (int i = 0; i < n; i++) { /* before they are sorted */
        per_step[i] = us[i] / (steps[i] > 0 ? steps[i] : 1);
        floor_us[i] = rhs[i] * rhs_eval_us(timing_ws, e[2 * i].muscle, e[2 * i + 1].muscle);
    }
    tow_sim_workspace_free(timing_ws);
    tow_match_thread_done();
    printf("solver: %s\n", solver == TOW_SOLVER_BDF ? "cvode-bdf" : "arkode-erk-cash-karp45");
    printf("pairs: %d\n", n);
    printf("pairs_with_support_hits: %d\n", hits);
    printf("solver_failures: %d\n", failures);
    printf("match_us_median: %.0f\n", percentile(us, n, 0.5));
    printf("match_us_p95: %.0f\n", percentile(us, n, 0.95));
    printf("match_us_per_step_median: %.3f\n", percentile(per_step, n, 0.5));
    printf("x1_error_max_m: %.3g\n", err_max);
    printf("steps_median: %.0f\n", percentile(steps, n, 0.5));
    printf("rhs_evals_median: %.0f\n", percentile(rhs, n, 0.5));
    double match_median = percentile(us, n, 0.5), dp_median = percentile(dp_us, n, 0.5);
    printf("dp45_us_median: %.0f\n", dp_median);
    printf("dp45_us_p95: %.0f\n", percentile(dp_us, n, 0.95));
    printf("dp45_x1_error_max_m: %.3g\n", dp_err_max);
    printf("dp45_steps_median: %.0f\n", percentile(dp_steps, n, 0.5));
    printf("dp45_rhs_evals_median: %.0f\n", percentile(dp_rhs_evals, n, 0.5));
    printf("dp45_failures: %d\n", dp_failures);
    printf("match_over_dp45_median: %.2f\n", match_median / dp_median);
    double floor_median = percentile(floor_us, n, 0.5);
    printf("rhs_floor_us_median: %.0f\n", floor_median);
    printf("match_over_rhs_floor_median: %.2f\n", match_median / floor_median);
    for (int i = 0; i < 2 * n; i++)
        tow_muscle_free(&m[i]);
    free(m); free(e); free(us); free(steps); free(rhs);
    free(dp_us); free(dp_steps); free(dp_rhs_evals); free(per_step); free(floor_us);
    return failures || dp_failures ? 1 : 0;
}
