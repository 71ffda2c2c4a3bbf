/* bench_sweep.c - the randomized robustness sweep (issues 8 and 17): PAIRS
 * legal pairs played as tournament matches on all cores (or THREADS).
 *   random   both sides from tests/random_entry.h (issue 8)
 *   corners  both sides from the attacker's space of tests/adversary.h with
 *            each of its 16 numbers at 0 or 1 with probability 0.3 each:
 *            floor-touching tendons, the smallest forces, 999 points, the
 *            rules' limits; every entry passes the rules checker (issue 17)
 * Prints `name: value` figures and the seed of every pair whose first
 * simulation failed, so it can be replayed and made a test. Exit 1 if any
 * match could not be decided by simulation or gave a non-finite number.
 * Usage: bench_sweep [PAIRS] [SEED] [random|corners] [THREADS] */
#include "adversary.h"
#include "random_entry.h"
#include "tow_bracket.h"

#include <pthread.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

typedef struct {
    long pairs;                 /* how many to play */
    unsigned long long seed;    /* base seed: pair k uses seed + k */
    long next;                  /* next pair to hand out (under lock) */
    pthread_mutex_t lock;
    long failed_first;          /* first attempt failed (replayed) */
    long failed_final;          /* still failed after the replay */
    long nonfinite;             /* a non-finite x1 or integral */
    long support;               /* pairs in which the block met a support */
    long steps_max;             /* most integrator steps in one match (all its runs) */
    long events_max;            /* most mode changes in one match (all its runs) */
    long replayed;              /* matches certified by more than one run */
    long uncertain;             /* matches whose last run could not certify the verdict */
    long illegal;               /* corner entries the checker refused (should stay 0) */
    int corners;                /* 1: the attacker's corners, 0: random_entry.h */
    const tow_rules *rules;     /* the rules the corner entries are checked against */
} sweep;

/* A corner of the attacker's space: each number at 0 or 1 with probability
 * 0.3 each, else uniform. */
static int corner_muscle(const sweep *s, tow_muscle *m, const char *name, rnd_state *r)
{
    double v[ADV_VARS];
    for (int i = 0; i < ADV_VARS; i++) {
        double p = rnd_uniform(r, 0, 1);
        v[i] = p < 0.3 ? 0.0 : p < 0.6 ? 1.0 : rnd_uniform(r, 0, 1);
    }
    char why[256];
    return adv_make(s->rules, v, name, m, NULL, why, sizeof why);
}

static int play_pair(sweep *s, unsigned long long seed, tow_match_result *res)
{
    rnd_state r = {seed};
    tow_muscle a, b;
    if (s->corners) {
        if (corner_muscle(s, &a, "a", &r))
            return -1;
        if (corner_muscle(s, &b, "b", &r)) {
            tow_muscle_free(&a);
            return -1;
        }
    } else {
        random_legal_muscle(&a, "a", &r);
        random_legal_muscle(&b, "b", &r);
    }
    tow_bracket_entry ea = {0}, eb = {0};
    snprintf(ea.id, sizeof ea.id, "a");
    snprintf(eb.id, sizeof eb.id, "b");
    ea.muscle = &a;
    eb.muscle = &b;
    tow_match_play(&ea, &eb, 0, res);
    tow_muscle_free(&a);
    tow_muscle_free(&b);
    return 0;
}

static void *worker(void *arg)
{
    sweep *s = arg;
    for (;;) {
        pthread_mutex_lock(&s->lock);
        long k = s->next < s->pairs ? s->next++ : -1;
        pthread_mutex_unlock(&s->lock);
        if (k < 0)
            break;
        tow_match_result res;
        if (play_pair(s, s->seed + (unsigned long long)k, &res) != 0) {
            pthread_mutex_lock(&s->lock);
            s->illegal++;
            pthread_mutex_unlock(&s->lock);
            continue;
        }
        int bad_number = !isfinite(res.x1_m) || !isfinite(res.x_integral_m_s);
        pthread_mutex_lock(&s->lock);
        if (res.replayed) {
            s->failed_first++;
            printf("first attempt failed: pair seed %llu: %s\n", s->seed + (unsigned long long)k,
                   res.failure ? res.failure : "?");
        }
        if (!res.ok)
            s->failed_final++;
        if (bad_number)
            s->nonfinite++;
        if (res.support_hits > 0)
            s->support++;
        if (res.steps > s->steps_max)
            s->steps_max = res.steps;
        if (res.events > s->events_max)
            s->events_max = res.events;
        s->replayed += res.ok && res.runs > 1;
        s->uncertain += res.ok && !res.certain;
        pthread_mutex_unlock(&s->lock);
        tow_match_result_free(&res);
    }
    tow_match_thread_done();
    return NULL;
}

int main(int argc, char **argv)
{
    sweep s = {0};
    s.pairs = argc > 1 ? atol(argv[1]) : 100000;
    s.seed = argc > 2 ? strtoull(argv[2], NULL, 10) : 1000000ull;
    s.corners = argc > 3 && !strcmp(argv[3], "corners");
    tow_rules rules;
    tow_diag_list d = {0};
    if (s.corners) {
        if (tow_rules_read("constraints/rules.txt", &rules, &d)) {
            fprintf(stderr, "bench_sweep: cannot read constraints/rules.txt\n");
            return 2;
        }
        s.rules = &rules;
    }
    pthread_mutex_init(&s.lock, NULL);
    int threads = argc > 4 ? atoi(argv[4]) : 0;
    if (threads < 1) /* 0: all cores */
        threads = tow_match_default_threads();
    if (threads > 64)
        threads = 64;
    pthread_t tid[64];
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int started = 0;
    for (int t = 0; t < threads; t++)
        if (pthread_create(&tid[started], NULL, worker, &s) == 0)
            started++;
    if (started == 0)
        worker(&s);
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double wall = (double)(t1.tv_sec - t0.tv_sec) + (t1.tv_nsec - t0.tv_nsec) / 1e9;
    printf("sweep_kind: %s\n", s.corners ? "corners" : "random");
    printf("sweep_pairs: %ld\n", s.pairs);
    printf("sweep_threads: %d\n", started ? started : 1);
    printf("sweep_wall_s: %.1f\n", wall);
    printf("sweep_first_attempt_failures: %ld\n", s.failed_first);
    printf("sweep_unresolved_failures: %ld\n", s.failed_final);
    printf("sweep_nonfinite_results: %ld\n", s.nonfinite);
    printf("sweep_pairs_with_support_hits: %ld\n", s.support);
    printf("sweep_steps_max: %ld\n", s.steps_max);
    printf("sweep_events_max: %ld\n", s.events_max);
    printf("sweep_certified_by_replay: %ld\n", s.replayed);
    printf("sweep_not_certain_at_rtol_1e-12: %ld\n", s.uncertain);
    printf("sweep_illegal_entries: %ld\n", s.illegal);
    if (s.corners) {
        tow_rules_free(&rules);
        tow_diag_free(&d);
    }
    return s.failed_final || s.nonfinite ? 1 : 0;
}
