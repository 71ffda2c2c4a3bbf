/* parallel.c - independent matches on worker threads.
 *
 * Each worker takes the next unplayed job index under a mutex and writes its
 * result into out[index]. Nothing a worker produces depends on which worker
 * it is or on the order the jobs finish, so --jobs changes only the wall time.
 * The models are immutable and each thread keeps its own solver memory, so
 * workers share nothing but the job counter.
 *
 * A program may install a backend that plays batches elsewhere (tow-mpi
 * spreads them over MPI ranks, mpi/); tow_match_run_all is the one place
 * that chooses. */
#include "tow_match.h"

#include <pthread.h>
#include <unistd.h>

typedef struct {
    const tow_match_job *jobs;      /* the batch */
    int n;                          /* its size */
    int with_trajectory;            /* keep samples */
    tow_match_fn fn;                /* how to play */
    void *ctx;                      /* fn's context */
    tow_match_result *out;          /* out[i] for jobs[i] */
    int next;                       /* next job to hand out (guarded by lock) */
    pthread_mutex_t lock;           /* guards next */
} pool;

static void *worker(void *arg)
{
    pool *p = arg;
    for (;;) {
        pthread_mutex_lock(&p->lock);
        int i = p->next < p->n ? p->next++ : -1;
        pthread_mutex_unlock(&p->lock);
        if (i < 0) {
            tow_match_thread_done();
            return NULL;
        }
        p->fn(p->jobs[i].left, p->jobs[i].right, p->with_trajectory, &p->out[i], p->ctx);
    }
}

int tow_match_default_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n >= 1 ? (int)(n > 1024 ? 1024 : n) : 1;
}

int tow_match_run_local(const tow_match_job *jobs, int n, int threads, int with_trajectory,
                        tow_match_fn fn, void *ctx, tow_match_result *out)
{
    if (n <= 0)
        return 0;
    pool p = {jobs, n, with_trajectory, fn, ctx, out, 0, PTHREAD_MUTEX_INITIALIZER};
    if (threads > n)
        threads = n;
    if (threads > 1024)
        threads = 1024;
    pthread_t tid[1024];
    int started = 0;
    /* The calling thread works too, so threads - 1 helpers are started; if
     * the system refuses some, the remaining ones (at least this thread)
     * still play every job. */
    for (int t = 1; t < threads; t++) {
        if (pthread_create(&tid[started], NULL, worker, &p) != 0)
            break;
        started++;
    }
    worker(&p);
    for (int t = 0; t < started; t++)
        pthread_join(tid[t], NULL);
    pthread_mutex_destroy(&p.lock);
    return 0;
}

/* Set once by a program's main before any batch, read afterwards: no lock. */
static const tow_match_backend *backend;

void tow_match_set_backend(const tow_match_backend *b)
{
    backend = b;
}

int tow_parallel_is_root(void)
{
    return !backend || backend->is_root(backend->self);
}

int tow_parallel_root_int(int v)
{
    return backend ? backend->root_int(backend->self, v) : v;
}

int tow_match_run_all(const tow_match_job *jobs, int n, int threads, int with_trajectory,
                      tow_match_fn fn, void *ctx, tow_match_result *out)
{
    if (backend)
        return backend->run_all(backend->self, jobs, n, threads, with_trajectory, fn, ctx, out);
    return tow_match_run_local(jobs, n, threads, with_trajectory, fn, ctx, out);
}
