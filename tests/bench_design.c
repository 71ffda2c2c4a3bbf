/* bench_design.c - the cost of one match inside a design evaluation (issue 13).
 * A benchmark, not a test: it prints `name: value` lines.
 *
 *   design_match_us_median    wall time of one design evaluation divided by its
 *                             matches, one thread, median over the evaluations
 *                             (each the fastest of TIMING_REPEATS runs): everything
 *                             the search pays per match (text, entry pipeline,
 *                             variants, the batch, the reduction)
 *   design_direct_match_us_median  the same matches played directly with
 *                             tow_match_play on models already built: the floor
 *   design_overhead_ratio     the two medians' ratio
 *   design_steps_median       integrator steps per match of the candidates
 *   design_us_per_step_median  a design evaluation's wall time over the solver
 *                             steps of its matches: compared with bench_match's
 *                             match_us_per_step_median, the cost of a match for
 *                             the work it is, whatever its excitation
 *
 * The candidates are the search's structured starts (pulse trains with ~100
 * breakpoints, the excitations the search really plays) against the default
 * training population of 24 archetypes, with the default 2 variants.
 *
 * Usage: bench_design [CANDIDATES] */
#include "tow_design.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define TIMING_REPEATS 3
#ifndef TOW_SOURCE_ROOT
#define TOW_SOURCE_ROOT "."   /* make bench runs from the source tree */
#endif
#define RULES_PATH TOW_SOURCE_ROOT "/constraints/rules.txt"

static double now_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e6 + t.tv_nsec / 1e3;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return v[n / 2];
}

int main(int argc, char **argv)
{
    int count = argc > 1 ? atoi(argv[1]) : 16;
    tow_rules rules;
    tow_diag_list diag = {0};
    if (tow_rules_read(RULES_PATH, &rules, &diag) != 0) {
        tow_diag_print(&diag, stderr);
        return 1;
    }
    tow_design_field field;
    tow_design_field_init(&field);
    tow_design_space sp;
    if (tow_design_field_add_archetypes(&field, &rules, TOW_DESIGN_ARCHETYPES_DEFAULT, &diag) ||
        tow_design_space_init(&sp, &rules, TOW_EXC_TRAIN, 0, &diag)) {
        tow_diag_print(&diag, stderr);
        return 1;
    }
    tow_design_field_finish(&field);
    tow_design_point *pts = malloc(TOW_DESIGN_STARTS_MAX * sizeof *pts);
    char (*names)[TOW_DESIGN_START_NAME_MAX] = malloc(TOW_DESIGN_STARTS_MAX * sizeof *names);
    int n = tow_design_structured_starts(&sp, pts, names, TOW_DESIGN_STARTS_MAX);
    if (count < 1 || count > n)
        count = n;
    tow_design_problem pb = {.space = &sp, .opponents = field.entries,
                             .opponent_count = field.count, .weights = NULL,
                             .objective = TOW_DESIGN_OBJ_WORST,
                             .variants = TOW_DESIGN_VARIANTS_DEFAULT, .variant_seed = 1,
                             .threads = 1, .name = "designed"};
    long per_eval = tow_design_matches_per_eval(&pb);
    double *eval_us = malloc((size_t)count * sizeof *eval_us);
    double *direct_us = malloc((size_t)count * sizeof *direct_us);
    double *steps = malloc((size_t)count * field.count * sizeof *steps);
    double *per_step_us = malloc((size_t)count * sizeof *per_step_us);
    int steps_n = 0;
    for (int c = 0; c < count; c++) {
        eval_us[c] = direct_us[c] = 1e300;
        for (int rep = 0; rep < TIMING_REPEATS; rep++) {
            tow_design_eval e;
            double t0 = now_us();
            tow_design_evaluate(&pb, &pts[c], &e);
            double t1 = now_us();
            tow_design_eval_free(&e);
            if ((t1 - t0) / per_eval < eval_us[c])
                eval_us[c] = (t1 - t0) / per_eval;
        }
        /* The floor: the candidate and its variants built once, then only
         * the matches (what a bench match costs for these very pairs). */
        tow_design_point *v = malloc((1 + pb.variants) * sizeof *v);
        tow_entry en[1 + TOW_DESIGN_VARIANTS_MAX];
        tow_bracket_entry player[1 + TOW_DESIGN_VARIANTS_MAX];
        tow_entry_options opt = {.rules = &rules};
        for (int j = 0; j <= pb.variants; j++) {
            if (j == 0)
                v[0] = pts[c];
            else
                tow_design_variant(&sp, &pts[c], 1, j, &v[j]);
            char *text = tow_design_msl_text(&v[j], "designed", NULL);
            tow_entry_load_text("designed", text, (long)strlen(text), NULL, NULL, &opt, &en[j]);
            free(text);
            memset(&player[j], 0, sizeof player[j]);
            snprintf(player[j].id, sizeof player[j].id, "designed");
            player[j].muscle = &en[j].model;
        }
        long eval_steps = 0;
        for (int rep = 0; rep < TIMING_REPEATS; rep++) {
            double t0 = now_us();
            for (int j = 0; j <= pb.variants; j++)
                for (int i = 0; i < field.count; i++) {
                    tow_match_result r;
                    tow_match_play(&player[j], &field.entries[i], 0, &r);
                    if (rep == 0 && j == 0)
                        steps[steps_n++] = (double)r.steps;
                    if (rep == 0)
                        eval_steps += r.steps;
                    tow_match_result_free(&r);
                }
            double t1 = now_us();
            if ((t1 - t0) / per_eval < direct_us[c])
                direct_us[c] = (t1 - t0) / per_eval;
        }
        /* the evaluation plays these matches, and only these */
        per_step_us[c] = eval_us[c] * (double)per_eval / (double)(eval_steps > 0 ? eval_steps : 1);
        for (int j = 0; j <= pb.variants; j++)
            tow_entry_free(&en[j]);
        free(v);
    }
    tow_match_thread_done();
    double de = median(eval_us, count), dd = median(direct_us, count);
    printf("design_candidates: %d\n", count);
    printf("design_matches_per_eval: %ld\n", per_eval);
    printf("design_match_us_median: %.0f\n", de);
    printf("design_direct_match_us_median: %.0f\n", dd);
    printf("design_overhead_ratio: %.3f\n", de / dd);
    printf("design_steps_median: %.0f\n", median(steps, steps_n));
    printf("design_us_per_step_median: %.3f\n", median(per_step_us, count));
    free(pts);
    free(names);
    free(eval_us);
    free(direct_us);
    free(steps);
    free(per_step_us);
    tow_design_field_free(&field);
    tow_rules_free(&rules);
    return 0;
}
