/* bench_controller.c - the ERK step-size controller, chosen by accuracy
 * (issue 27 item 4). For PAIRS random legal pairs (tests/random_entry.h)
 * the reference x(1) is the engine's ERK at rtol 1e-12 (issue 17's
 * reference, the default controller); then ERKStep's own default
 * controller and every ARKODE adaptivity method with its generic
 * parameters (tow_sim_options.erk_controller: 1 ERKStep's default, a PID
 * with ERKStep's parameters, the engine's before issue 27; 2 PID, 3 PI, 4
 * I, 5 explicit, 6 implicit, 7 ImEx Gustafsson; the engine's default 0,
 * printed first, is 5) run every pair at the default tolerance. The sweep
 * alone does not choose: bench_adversary's bound search must keep the
 * choice well under the certification bound (docs/sundials.md).
 * Prints per controller the worst and the mean |x(1) - reference|, the
 * solver steps and RHS evaluations (sums over the pairs: deterministic,
 * unlike times) and failures. A controller is only a candidate when its
 * worst error is no larger than the default's; then the fewest RHS
 * evaluations win. The same for TOGGLES pairs of those muscles with a
 * 1000-point linear excitation alternating 0/1 every 1 ms (bench_toggle's
 * field), where steps are rejected most.
 * Usage: bench_controller [PAIRS] [SEED] [TOGGLES] */
#include "random_entry.h"
#include "tow_bracket.h"

#include <stdlib.h>

/* Play the n pairs (muscles[2i], muscles[2i+1]) with o and print the worst
 * and mean |x(1) - ref[i]|, the summed steps and RHS evaluations, and the
 * failures, as controller_NAMESUFFIX. */
static void report(tow_sim_workspace *ws, const tow_sim_options *o, const tow_muscle *muscles,
                   const double *ref, int n, const char *name, const char *suffix)
{
    double worst = 0.0, sum = 0.0;
    long steps = 0, rhs = 0;
    int fails = 0;
    for (int i = 0; i < n; i++) {
        tow_sim_result res;
        if (tow_simulate_in(ws, &muscles[2 * i], &muscles[2 * i + 1], o, &res, NULL) != 0) {
            fails++;
            continue;
        }
        double e = fabs(res.x_final_m - ref[i]);
        worst = fmax(worst, e);
        sum += e;
        steps += res.steps;
        rhs += res.rhs_evals;
    }
    printf("controller_%s%s: x1_error_max_m %.3e  x1_error_mean_m %.3e  steps %ld  "
           "rhs_evals %ld  failures %d\n", name, suffix, worst, sum / n, steps, rhs, fails);
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    int n = argc > 1 ? atoi(argv[1]) : 1000;
    if (n < 1)
        n = 1000;
    int toggles = argc > 3 ? atoi(argv[3]) : 16;
    if (toggles < 0 || toggles > n)
        toggles = n;
    rnd_state r = {argc > 2 ? strtoull(argv[2], NULL, 10) : 27001u};
    tow_muscle *m = calloc((size_t)2 * n, sizeof *m);
    double *ref = calloc((size_t)n, sizeof *ref);
    for (int i = 0; i < 2 * n; i++)
        random_legal_muscle(&m[i], "m", &r);
    /* The toggle copies of the first 2 * toggles muscles. */
    tow_muscle *tm = calloc((size_t)2 * toggles + 1, sizeof *tm);
    double *tref = calloc((size_t)toggles + 1, sizeof *tref);
    double tt[1000], tu[1000];
    for (int k = 0; k < 1000; k++) {
        tt[k] = k / 1000.0;
        tu[k] = k % 2;
    }
    for (int i = 0; i < 2 * toggles; i++) {
        tm[i] = m[i];
        tm[i].has_excitation = 1;
        tow_function_init(&tm[i].excitation, TOW_FN_LINEAR, TOW_EXTEND_HOLD, tt, tu, 1000);
    }
    tow_sim_workspace *ws = tow_sim_workspace_create();
    tow_sim_options o;
    tow_match_sim_options(&o, 0);
    o.rtol = 1e-12;
    o.atol_x_m = 1e-14;
    o.max_steps = 1000000;
    for (int i = 0; i < n; i++) {
        tow_sim_result res;
        tow_simulate_in(ws, &m[2 * i], &m[2 * i + 1], &o, &res, NULL);
        ref[i] = res.x_final_m;
    }
    for (int i = 0; i < toggles; i++) {
        tow_sim_result res;
        tow_simulate_in(ws, &tm[2 * i], &tm[2 * i + 1], &o, &res, NULL);
        tref[i] = res.x_final_m;
    }
    static const char *names[] = {"default", "erkstep_default", "pid", "pi", "i",
                                  "explicit_gustafsson", "implicit_gustafsson",
                                  "imex_gustafsson"};
    for (int c = 0; c < 8; c++) {
        tow_match_sim_options(&o, 0);
        o.erk_controller = c;
        report(ws, &o, m, ref, n, names[c], "");
        if (toggles > 0)
            report(ws, &o, tm, tref, toggles, names[c], "_toggle");
    }
    tow_sim_workspace_free(ws);
    for (int i = 0; i < 2 * toggles; i++)
        tow_function_free(&tm[i].excitation); /* the rest is m[i]'s */
    for (int i = 0; i < 2 * n; i++)
        tow_muscle_free(&m[i]);
    free(m);
    free(tm);
    free(tref);
    free(ref);
    return 0;
}
