/* bench_points.c - the cost of excitation points (issue 17, item 5).
 *
 *   points_match_us_2       a match of two 2-point entries: a step excitation
 *                           (0, 0) (0.5, 1) against a linear ramp
 *   points_match_us_1000    the same two excitations written with 1000 points
 *                           each (the step's points repeat its values, the
 *                           ramp's lie on one line): what the points cost
 *   points_ratio_1000_to_2  the ratio of the two (target <= 3)
 *   points_train_us_1000    two 1000-point step trains that jump at every
 *                           point, interleaved: 1998 stops, each a solver
 *                           restart that SPEC 3 requires, and the ratio of
 *                           that to the 2-point match; the train at 250 and
 *                           500 points shows the cost is linear in the jumps
 *
 * Each figure is the fastest of REPEATS runs of tow_match_play on one core.
 * Usage: bench_points [REPEATS] */
#include "engine_fixture.h"
#include "tow_bracket.h"

#include <stdlib.h>
#include <time.h>

static double now_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec * 1e6 + t.tv_nsec / 1e3;
}

static double fastest_us(const tow_muscle *a, const tow_muscle *b, int repeats, long *steps)
{
    tow_bracket_entry ea = {0}, eb = {0};
    snprintf(ea.id, sizeof ea.id, "a");
    snprintf(eb.id, sizeof eb.id, "b");
    ea.muscle = a;
    eb.muscle = b;
    double best = INFINITY;
    for (int k = 0; k < repeats; k++) {
        tow_match_result m;
        double t0 = now_us();
        tow_match_play(&ea, &eb, 0, &m);
        double t1 = now_us();
        best = fmin(best, t1 - t0);
        *steps = m.steps;
        tow_match_result_free(&m);
    }
    return best;
}

/* The step entry: 0 until 0.5 s, then 1, written with n points. */
static void step_entry(tow_muscle *m, int n)
{
    double *t = malloc((size_t)n * sizeof *t), *u = malloc((size_t)n * sizeof *u);
    for (int k = 0; k < n; k++) {
        t[k] = n == 2 ? 0.5 * k : (double)k / n;
        u[k] = t[k] >= 0.5 ? 1.0 : 0.0;
    }
    fixture_muscle(m, "step", 350, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, n);
    free(t);
    free(u);
}

/* The ramp entry: u = t / 2 up to t = 999/1024 s, held after, with n points
 * (dyadic times and values, so every piece has exactly the slope 1/2). */
static void ramp_entry(tow_muscle *m, int n)
{
    double *t = malloc((size_t)n * sizeof *t), *u = malloc((size_t)n * sizeof *u);
    for (int k = 0; k < n; k++) {
        t[k] = (double)(k * 999 / (n - 1)) / 1024.0;
        u[k] = 0.5 * t[k];
    }
    fixture_muscle(m, "ramp", 500, 0.07, 0.23, 5, 5, 0.01, 0.04, TOW_FN_LINEAR, t, u, n);
    free(t);
    free(u);
}

/* A train of n points alternating between 0 and 0.999, phase-shifted. */
static void train_entry(tow_muscle *m, int n, double phase, double F0)
{
    double *t = malloc((size_t)n * sizeof *t), *u = malloc((size_t)n * sizeof *u);
    for (int k = 0; k < n; k++) {
        t[k] = k == 0 ? 0.0 : (k + phase) / n;
        u[k] = k % 2 ? 0.999 : 0.0;
    }
    fixture_muscle(m, "train", F0, 0.1, 0.2, 0, 5, 0.015, 0.05, TOW_FN_STEP, t, u, n);
    free(t);
    free(u);
}

int main(int argc, char **argv)
{
    int repeats = argc > 1 ? atoi(argv[1]) : 20;
    if (repeats < 1)
        repeats = 20;
    tow_muscle s2, r2, s1000, r1000;
    step_entry(&s2, 2);
    ramp_entry(&r2, 2);
    step_entry(&s1000, 1000);
    ramp_entry(&r1000, 1000);
    long st2, st1000, st_train;
    double us2 = fastest_us(&s2, &r2, repeats, &st2);
    double us1000 = fastest_us(&s1000, &r1000, repeats, &st1000);
    printf("points_match_us_2: %.0f (%ld steps)\n", us2, st2);
    printf("points_match_us_1000: %.0f (%ld steps)\n", us1000, st1000);
    printf("points_ratio_1000_to_2: %.2f\n", us1000 / us2);
    const int ns[3] = {250, 500, 1000};
    for (int i = 0; i < 3; i++) {
        tow_muscle a, b;
        train_entry(&a, ns[i], 0.0, 350);
        train_entry(&b, ns[i], 0.37, 340);
        double us = fastest_us(&a, &b, repeats, &st_train);
        printf("points_train_us_%d: %.0f (%ld steps, %d jumps, %.2f us per jump; %.1f x the "
               "2-point match)\n", ns[i], us, st_train, 2 * (ns[i] - 1), us / (2 * (ns[i] - 1)),
               us / us2);
        tow_muscle_free(&a);
        tow_muscle_free(&b);
    }
    tow_muscle_free(&s2); tow_muscle_free(&r2);
    tow_muscle_free(&s1000); tow_muscle_free(&r1000);
    tow_match_thread_done();
    return 0;
}
