/* bench_convergence.c - the convergence study behind the default
 * tolerances: the largest |x(1) - x_ref(1)| over random legal pairs for a
 * range of rtol (atol on x = rtol / 100), for each integrator, against the
 * reference of issue 17: the same engine's ERK at rtol 1e-12. Prints
 * `name: value` lines. Usage: bench_convergence [PAIRS] [SEED] */
#include "random_entry.h"
#include "tow_bracket.h"

#include <stdlib.h>
#include <time.h>
#include <stdio.h>

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0); /* one line at a time: the study is slow */
    int n = argc > 1 ? atoi(argv[1]) : 100;
    if (n < 1)
        n = 100;
    tow_muscle *m = calloc((size_t)2 * n, sizeof *m);
    double *ref = calloc((size_t)n, sizeof *ref);
    rnd_state r = {argc > 2 ? strtoull(argv[2], NULL, 10) : 4242u};
    for (int i = 0; i < 2 * n; i++)
        random_legal_muscle(&m[i], "m", &r);
    tow_sim_workspace *ws = tow_sim_workspace_create();
    const double rtols[] = {1e-5, 1e-6, 1e-7, 3e-8, 1e-8, 3e-9, 1e-9};
    const char *names[] = {"erk", "bdf"};
    {
        tow_sim_options o;
        tow_match_sim_options(&o, 0);
        o.rtol = 1e-12; /* the reference of issue 17 (BDF at 1e-11 can take minutes on a pair) */
        o.atol_x_m = 1e-14;
        o.max_steps = 1000000;
        for (int i = 0; i < n; i++) {
            tow_sim_result res;
            tow_simulate_in(ws, &m[2 * i], &m[2 * i + 1], &o, &res, NULL);
            ref[i] = res.x_final_m;
        }
    }
    for (int s = 0; s < 2; s++) {
        tow_sim_options o;
        tow_match_sim_options(&o, 0);
        o.solver = s ? TOW_SOLVER_BDF : TOW_SOLVER_ERK;
        for (size_t k = 0; k < sizeof rtols / sizeof rtols[0]; k++) {
            o.rtol = rtols[k];
            o.atol_x_m = rtols[k] / 100.0;
            double err = 0.0, steps = 0.0;
            int fails = 0;
            clock_t c0 = clock();
            for (int i = 0; i < n; i++) {
                tow_sim_result res;
                fails += tow_simulate_in(ws, &m[2 * i], &m[2 * i + 1], &o, &res, NULL) != 0;
                double e = fabs(res.x_final_m - ref[i]);
                err = e > err ? e : err;
                steps += (double)res.steps / n;
            }
            double us = (double)(clock() - c0) / CLOCKS_PER_SEC * 1e6 / n;
            printf("convergence_%s_rtol_%.0e: x1_error_max_m %.2e  steps_mean %.0f  us_mean %.0f"
                   "  failures %d\n", names[s], rtols[k], err, steps, us, fails);
        }
    }
    tow_sim_workspace_free(ws);
    for (int i = 0; i < 2 * n; i++)
        tow_muscle_free(&m[i]);
    free(m);
    free(ref);
    return 0;
}
