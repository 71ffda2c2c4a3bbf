/* bench_sweep.c - the randomized robustness sweep (issue 8): PAIRS random
 * legal pairs (both sides random, random legal excitations; the generator of
 * tests/random_entry.h) played as tournament matches on all cores. Prints
 * `name: value` figures and the seed of every pair whose first simulation
 * failed, so it can be replayed and made a test. Exit 1 if any match could
 * not be decided by simulation or gave a non-finite number.
 * Usage: bench_sweep [PAIRS] [SEED] */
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
    long steps_max;             /* most integrator steps in one match */
} sweep;

static void play_pair(unsigned long long seed, tow_match_result *res)
{
    rnd_state r = {seed};
    tow_muscle a, b;
    random_legal_muscle(&a, "a", &r);
    random_legal_muscle(&b, "b", &r);
    tow_bracket_entry ea = {0}, eb = {0};
    snprintf(ea.id, sizeof ea.id, "a");
    snprintf(eb.id, sizeof eb.id, "b");
    ea.muscle = &a;
    eb.muscle = &b;
    tow_match_play(&ea, &eb, 0, res);
    tow_muscle_free(&a);
    tow_muscle_free(&b);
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
        play_pair(s->seed + (unsigned long long)k, &res);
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
    pthread_mutex_init(&s.lock, NULL);
    int threads = tow_match_default_threads();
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
    printf("sweep_pairs: %ld\n", s.pairs);
    printf("sweep_threads: %d\n", started ? started : 1);
    printf("sweep_wall_s: %.1f\n", wall);
    printf("sweep_first_attempt_failures: %ld\n", s.failed_first);
    printf("sweep_unresolved_failures: %ld\n", s.failed_final);
    printf("sweep_nonfinite_results: %ld\n", s.nonfinite);
    printf("sweep_pairs_with_support_hits: %ld\n", s.support);
    printf("sweep_steps_max: %ld\n", s.steps_max);
    return s.failed_final || s.nonfinite ? 1 : 0;
}
