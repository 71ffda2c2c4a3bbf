/* bench_certify.c - what certified winners cost (issue 17, item 2).
 *
 * Every pair of the entries in DIR (a league's matches; the tournament's
 * are a subset) is played as a tournament match (tow_match_play, with the
 * certification replays), and as the first run alone (one simulation at
 * the default tolerance: what a match cost before). Prints how many matches
 * were replayed, the steps and the time of both, and the cost of
 * certification as a fraction. One thread, so the times add up.
 * Usage: bench_certify DIR [MAX_ENTRIES] */
#include "tow_bracket.h"
#include "tow_entry.h"

#include <dirent.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + t.tv_nsec * 1e-9;
}

static int by_name(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

int main(int argc, char **argv)
{
    setvbuf(stdout, NULL, _IOLBF, 0);
    if (argc < 2) {
        fprintf(stderr, "usage: bench_certify DIR [MAX_ENTRIES]\n");
        return 2;
    }
    int max = argc > 2 ? atoi(argv[2]) : 100000;
    DIR *dir = opendir(argv[1]);
    if (!dir) {
        fprintf(stderr, "bench_certify: cannot open %s\n", argv[1]);
        return 2;
    }
    char **names = NULL;
    int n_names = 0;
    for (struct dirent *de; (de = readdir(dir));) {
        size_t len = strlen(de->d_name);
        if (len > 4 && !strcmp(de->d_name + len - 4, ".msl") && de->d_name[0] != '.') {
            names = realloc(names, (size_t)(n_names + 1) * sizeof *names);
            names[n_names++] = strdup(de->d_name);
        }
    }
    closedir(dir);
    qsort(names, (size_t)n_names, sizeof *names, by_name);
    tow_muscle *m = calloc((size_t)n_names + 1, sizeof *m);
    tow_bracket_entry *e = calloc((size_t)n_names + 1, sizeof *e);
    int n = 0;
    for (int i = 0; i < n_names && n < max; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", argv[1], names[i]);
        tow_msl_file f;
        tow_diag_list d = {0};
        if (tow_msl_read(path, &f, &d) == 0 && f.muscle_count == 1 &&
            tow_model_build(&f.muscles[0], &m[n], &d) == 0) {
            tow_entry_make_id(names[i], e[n].id, sizeof e[n].id);
            e[n].muscle = &m[n];
            e[n].seed = n + 1;
            n++;
        }
        tow_msl_free(&f);
        tow_diag_free(&d);
    }
    tow_sim_workspace *ws = tow_sim_workspace_create();
    tow_sim_options o;
    tow_match_sim_options(&o, 0);
    long matches = 0, replayed = 0, uncertain = 0, failed = 0;
    long steps_all = 0, steps_first = 0;
    /* Passes over all pairs, each timed as a whole: first runs alone, the
     * matches, first runs alone again (the faster of the two counts: the
     * machine is shared, and a pass only ever gets slower by interference). */
    double t_first = INFINITY, t_all = 0;
    for (int pass = 0; pass < 3; pass++) {
        double t0 = now_s();
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++) {
                if (pass == 1) {
                    tow_match_result r;
                    tow_match_play(&e[i], &e[j], 0, &r);
                    matches++;
                    replayed += r.runs > 1;
                    uncertain += r.ok && !r.certain;
                    failed += !r.ok;
                    steps_all += r.steps;
                    if (r.runs > 1 && replayed <= 20)
                        printf("replayed: %s v %s: x1 %.6g m, %d runs, decided at rtol %g, "
                               "bound %.3g m\n", e[i].id, e[j].id, r.x1_m, r.runs,
                               r.decided_rtol, r.x1_bound_m);
                    tow_match_result_free(&r);
                } else {
                    tow_sim_result s;
                    tow_simulate_in(ws, e[i].muscle, e[j].muscle, &o, &s, NULL);
                    if (pass == 0)
                        steps_first += s.steps;
                }
            }
        double t = now_s() - t0;
        if (pass == 1)
            t_all = t;
        else if (t < t_first)
            t_first = t;
    }
    printf("certify_entries: %d\n", n);
    printf("certify_matches: %ld\n", matches);
    printf("certify_replayed: %ld\n", replayed);
    printf("certify_not_certain: %ld\n", uncertain);
    printf("certify_failed: %ld\n", failed);
    printf("certify_steps: %ld (first runs alone: %ld, +%.3f %%)\n", steps_all, steps_first,
           100.0 * (steps_all - steps_first) / (double)(steps_first ? steps_first : 1));
    printf("certify_time_s: %.2f (first runs alone: %.2f, %+.2f %%)\n", t_all, t_first,
           100.0 * (t_all - t_first) / (t_first > 0 ? t_first : 1));
    tow_sim_workspace_free(ws);
    tow_match_thread_done();
    for (int i = 0; i < n; i++)
        tow_muscle_free(&m[i]);
    for (int i = 0; i < n_names; i++)
        free(names[i]);
    free(names);
    free(m);
    free(e);
    return failed ? 1 : 0;
}
