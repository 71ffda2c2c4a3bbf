/* bench_try.c - the server time of one /api/try (issue 26): the editor's
 * answer (server/try.c: the text edited, judged as tow check judges it,
 * played against the house muscle and the 10 entries of entries/ through
 * the match seam, rendered as JSON), without the HTTP around it. Each
 * request moves max_force to a new legal value, as a dragged slider does.
 * Prints `name: value` figures for `make bench`: the median and the 95th
 * percentile in ms (the budget: 20 and 50 ms), and the opponents.
 *
 * usage: bench_try ENTRY.msl FIELD_DIR REQUESTS [THREADS] */
#include "server_internal.h"
#include "tow_study.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return t.tv_sec + 1e-9 * t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    if (argc < 4) {
        fprintf(stderr, "usage: bench_try ENTRY.msl FIELD_DIR REQUESTS [THREADS]\n");
        return 2;
    }
    int n = atoi(argv[3]), threads = argc > 4 ? atoi(argv[4]) : 1;
    tow_rules rules;
    tow_diag_list diag = {0};
    tow_opponents opp;
    char *text = NULL, err[300];
    long len = 0;
    if (n < 1 || tow_rules_load(NULL, &rules, &diag) != 0 ||
        tow_opponents_load(&(tow_opponents_options){.against = argv[2], .rules = &rules}, &opp,
                           &diag) != 0 ||
        tow_read_file(argv[1], 1L << 20, &text, &len, err, sizeof err) != 0) {
        tow_diag_print(&diag, stderr);
        fprintf(stderr, "bench_try: cannot start\n");
        return 1;
    }
    double *ms = calloc((size_t)n, sizeof *ms);
    int failed = 0;
    for (int i = 0; i < n; i++) {
        char set[96];
        snprintf(set, sizeof set, "{\"max_force\": %.1f}", 300.0 + 130.0 * i / n);
        tow_try_request q = {.rules = &rules, .opponents = opp.list, .opponent_count = opp.count,
                             .threads = threads, .name = "bench.msl", .text = text,
                             .len = (size_t)len, .set = set, .set_len = strlen(set)};
        unsigned status;
        double t0 = now_s();
        char *json = tow_try_answer(&q, &status, err, sizeof err);
        ms[i] = 1000.0 * (now_s() - t0);
        if (!json || !strstr(json, "\"valid\":true"))
            failed++;
        free(json);
    }
    qsort(ms, (size_t)n, sizeof *ms, cmp);
    printf("try_opponents: %d\n", opp.count);
    printf("try_median_ms: %.2f\n", ms[n / 2]);
    printf("try_p95_ms: %.2f\n", ms[(int)(0.95 * (n - 1))]);
    printf("try_failed: %d\n", failed);
    free(ms);
    free(text);
    tow_opponents_free(&opp);
    tow_rules_free(&rules);
    tow_diag_free(&diag);
    return failed ? 1 : 0;
}
