/* bench_toggle.c - what excitation points cost in a league (issue 27).
 *
 * A field of N muscles (the same in every league) with their excitations
 * replaced. The muscles: `random` legal ones (tests/random_entry.h), or
 * `close`: the house muscle at 350, 351, ... N (margins of millimetres, so
 * nearly every 1000-point match needs a certification replay). The
 * excitations:
 *   two-point  a step (0, 0) (0.5, 1)
 *   toggle P   a linear excitation of P points alternating between 0 and 1,
 *              one point every 1/P s (P = 1000: every 1 ms)
 * Each field is played as a league (every pair once, tow_match_play: the
 * certification replays included) on one core, the fastest of 2 passes (20
 * for the two-point league); with P given, one pass each (for instruction
 * counts: valgrind --tool=callgrind --toggle-collect=tow_match_play). Prints per league the wall
 * time, the solver steps and runs of its matches and the RHS evaluations
 * of their first runs, then
 *   toggle_over_two_point_<P>   league time at P points / the two-point league's
 *   toggle_us_per_point_<P>     (toggle league - two-point league) per match and point
 * (issue 27's target: the 1000-point league <= 50x the two-point one, the
 * cost per point constant from 250 to 1000 points).
 * Usage: bench_toggle [N] [random|close] [P...] (default 32 random entries,
 * P = 250 500 1000, the passes above) */
#include "random_entry.h"
#include "tow_bracket.h"

#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

/* Entry k's excitation: P = 2 the step, else the P-point toggle. */
static void set_excitation(tow_muscle *m, int points)
{
    double *t = malloc((size_t)points * sizeof *t), *u = malloc((size_t)points * sizeof *u);
    tow_fn_kind kind = points == 2 ? TOW_FN_STEP : TOW_FN_LINEAR;
    for (int k = 0; k < points; k++) {
        t[k] = points == 2 ? 0.5 * k : (double)k / points;
        u[k] = points == 2 ? (double)k : (double)(k % 2);
    }
    tow_function_free(&m->excitation);
    tow_function_init(&m->excitation, kind, TOW_EXTEND_HOLD, t, u, points);
    m->has_excitation = 1;
    free(t);
    free(u);
}

typedef struct {
    double seconds;      /* wall time of the league, s */
    long matches;        /* matches played */
    long steps;          /* solver steps of every run of every match */
    long runs;           /* simulations (first runs and replays) */
    long replayed;       /* matches with more than one run */
    long first_rhs;      /* RHS evaluations of the first runs alone */
    long first_steps;    /* solver steps of the first runs alone */
} league_cost;

/* The league, played `repeats` times; the fastest counts (a pass only
 * ever gets slower by other processes on a shared machine). */
static league_cost league(tow_muscle *m, tow_bracket_entry *e, int n, int repeats)
{
    league_cost c = {0};
    c.seconds = INFINITY;
    for (int rep = 0; rep < repeats; rep++) {
        c.matches = c.steps = c.runs = c.replayed = 0;
        double t0 = now_s();
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++) {
                tow_match_result r;
                tow_match_play(&e[i], &e[j], 0, &r);
                c.matches++;
                c.steps += r.steps;
                c.runs += r.runs;
                c.replayed += r.runs > 1;
                tow_match_result_free(&r);
            }
        c.seconds = fmin(c.seconds, now_s() - t0);
    }
    tow_sim_options o;
    tow_match_sim_options(&o, 0);
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            tow_sim_result s;
            if (tow_simulate(&m[i], &m[j], &o, &s, NULL) == 0) {
                c.first_rhs += s.rhs_evals;
                c.first_steps += s.steps;
            }
            tow_sim_result_free(&s);
        }
    return c;
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    int n = argc > 1 ? atoi(argv[1]) : 32;
    if (n < 2)
        n = 32;
    int close = argc > 2 && !strcmp(argv[2], "close");
    int ps[16] = {250, 500, 1000}, nps = 3, once = argc > 3;
    if (argc > 3) {
        nps = 0;
        for (int a = 3; a < argc && nps < 16; a++)
            ps[nps++] = atoi(argv[a]);
    }
    tow_muscle *m = calloc((size_t)n, sizeof *m);
    tow_bracket_entry *e = calloc((size_t)n, sizeof *e);
    rnd_state r = {2027};
    for (int i = 0; i < n; i++) {
        char name[32];
        snprintf(name, sizeof name, "t%02d", i);
        if (close) {
            fixture_house(&m[i], name);
            m[i].max_force_N = 350.0 + i;
            tow_muscle_update_derived(&m[i]);
        } else {
            random_legal_muscle(&m[i], name, &r);
        }
        snprintf(e[i].id, sizeof e[i].id, "%s", name);
        e[i].muscle = &m[i];
        e[i].seed = i + 1;
    }
    league_cost base = {0};
    for (int q = -1; q < nps; q++) {
        int points = q < 0 ? 2 : ps[q];
        for (int i = 0; i < n; i++)
            set_excitation(&m[i], points);
        league_cost c = league(m, e, n, once ? 1 : points == 2 ? 20 : 2);
        printf("toggle_%sleague_%d: %.3f s, %ld matches, %ld runs (%ld replayed), %ld steps; "
               "first runs %ld steps, %ld RHS evaluations\n",
               close ? "close_" : "", points, c.seconds, c.matches, c.runs, c.replayed, c.steps, c.first_steps,
               c.first_rhs);
        if (q < 0) {
            base = c;
            continue;
        }
        printf("toggle_%sover_two_point_%d: %.1f\n", close ? "close_" : "", points,
               c.seconds / base.seconds);
        printf("toggle_%sus_per_point_%d: %.3f\n", close ? "close_" : "", points,
               1e6 * (c.seconds - base.seconds) / (double)c.matches / points);
    }
    for (int i = 0; i < n; i++)
        tow_muscle_free(&m[i]);
    free(m);
    free(e);
    tow_match_thread_done();
    return 0;
}
