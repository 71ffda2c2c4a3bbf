/* test_mpi_backend.c - the MPI batch backend against the local thread pool
 * (issue 16). Run under mpirun by tests/cli/test_mpi.sh with several rank
 * counts; rank 0 prints one "ok NAME" / "not ok NAME" line per check.
 *
 * Every rank plays each batch twice: alone with tow_match_run_local (the
 * serial truth) and together through the backend, then compares every
 * result byte for byte (the struct with its pointers cleared, the failure
 * text; the trajectory rows on the root, none elsewhere). Batches: empty,
 * smaller than the rank count, uneven, larger than one exchange part, with
 * trajectories over several parts, synthetic jobs whose cost varies 30x
 * and some of which fail, and real matches, one of them against a muscle
 * that cannot be simulated (damping 0), so the failure rule is applied by
 * whichever rank plays it and reaches every rank the same. */
#include "random_entry.h"
#include "tow_mpi.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static tow_mpi M;
static int failed_here;             /* checks failed on this rank, summed over ranks */

/* rank 0 reports; a check passes when it passed on every rank */
static void report(const char *name, int ok_here)
{
    int all = 0;
    MPI_Allreduce(&ok_here, &all, 1, MPI_INT, MPI_MIN, M.comm);
    if (M.rank == 0)
        printf("%sok %s (%d rank%s)\n", all ? "" : "not ", name, M.size, M.size == 1 ? "" : "s");
    fflush(stdout);
    failed_here += !all;
}

/* ---- A synthetic match: a pure function of the two entry ids ---- */

static unsigned id_hash(const char *s)
{
    unsigned h = 2166136261u;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 16777619u;
    return h;
}

static void synthetic(const tow_bracket_entry *l, const tow_bracket_entry *r, int with_traj,
                      tow_match_result *out, void *ctx)
{
    (void)ctx;
    memset(out, 0, sizeof *out);
    unsigned h = id_hash(l->id) * 31u + id_hash(r->id);
    /* cost from 1 to 30 units: dynamic distribution has something to balance */
    volatile double burn = 0.0;
    for (unsigned k = 0; k < 2000u * (1 + h % 30); k++)
        burn += 1e-9 * k;
    out->ok = h % 7 != 0;
    out->x1_m = ((double)(h % 100000) - 50000.0) * 1.234567e-8;
    out->x_integral_m_s = out->x1_m * 0.37;
    out->excitation_integral_s[0] = 0.1 + (h % 13) * 0.01;
    out->excitation_integral_s[1] = 0.2;
    out->steps = (long)(h % 977);
    out->winner_side = out->x1_m < 0 ? 0 : 1;
    if (!out->ok) {
        char why[64];
        snprintf(why, sizeof why, "synthetic failure %u", h % 1000);
        out->failure = strdup(why);
        out->x1_m = 0.0;
    }
    if (h % 11 == 0) /* a failure text that is empty is still a failure text */
        out->failure = (free(out->failure), strdup(""));
    if (with_traj) {
        int count = (int)(h % 50); /* some matches have none */
        out->trajectory.rows = count ? calloc((size_t)count, sizeof(tow_sample)) : NULL;
        out->trajectory.count = out->trajectory.capacity = out->trajectory.rows ? count : 0;
        for (int i = 0; i < out->trajectory.count; i++) {
            out->trajectory.rows[i].time_s = i * 1e-3;
            out->trajectory.rows[i].x_m = out->x1_m * i / (count + 0.5);
            out->trajectory.rows[i].tendon_force_N[1] = (double)h / (i + 1);
        }
    }
}

/* ---- Comparison ---- */

static int same_result(const tow_match_result *a, const tow_match_result *b, int want_traj)
{
    tow_match_result x = *a, y = *b;
    x.failure = y.failure = NULL;
    memset(&x.trajectory, 0, sizeof x.trajectory);
    memset(&y.trajectory, 0, sizeof y.trajectory);
    if (memcmp(&x, &y, sizeof x) != 0)
        return 0;
    if ((a->failure == NULL) != (b->failure == NULL) ||
        (a->failure && strcmp(a->failure, b->failure) != 0))
        return 0;
    if (!want_traj)
        return b->trajectory.count == 0;
    return a->trajectory.count == b->trajectory.count &&
           (a->trajectory.count == 0 ||
            memcmp(a->trajectory.rows, b->trajectory.rows,
                   (size_t)a->trajectory.count * sizeof *a->trajectory.rows) == 0);
}

/* Play jobs both ways on every rank and compare: 1 if identical here. */
static int batch_equal(const tow_match_job *jobs, int n, int with_traj, tow_match_fn fn)
{
    tow_match_result *serial = calloc((size_t)n + 1, sizeof *serial);
    tow_match_result *spread = calloc((size_t)n + 1, sizeof *spread);
    tow_match_run_local(jobs, n, 1, with_traj, fn, NULL, serial);
    tow_match_set_backend(&M.iface);
    tow_match_run_all(jobs, n, 1, with_traj, fn, NULL, spread);
    tow_match_set_backend(NULL);
    int ok = 1;
    for (int i = 0; i < n; i++) {
        /* results are memset by the match function, so padding compares too */
        if (!same_result(&serial[i], &spread[i], with_traj && (M.rank == 0 || M.size == 1))) {
            if (ok)
                fprintf(stderr, "rank %d: job %d of %d differs\n", M.rank, i, n);
            ok = 0;
        }
        tow_match_result_free(&serial[i]);
        tow_match_result_free(&spread[i]);
    }
    free(serial);
    free(spread);
    return ok;
}

/* ---- Synthetic batches ---- */

static tow_bracket_entry *synthetic_entries(int count)
{
    tow_bracket_entry *e = calloc((size_t)count, sizeof *e);
    for (int i = 0; i < count; i++)
        snprintf(e[i].id, sizeof e[i].id, "e%05d", i);
    return e;
}

static tow_match_job *pairs(tow_bracket_entry *e, int count, int n)
{
    tow_match_job *jobs = calloc((size_t)n + 1, sizeof *jobs);
    for (int k = 0; k < n; k++) {
        jobs[k].left = &e[k % count];
        jobs[k].right = &e[(k * 7 + 3) % count];
    }
    return jobs;
}

static void synthetic_batches(void)
{
    tow_bracket_entry *e = synthetic_entries(200);
    const int sizes[] = {0, 1, 2, M.size > 1 ? M.size - 1 : 1, 7, 101, TOW_MPI_PART_MAX + 37};
    for (size_t s = 0; s < sizeof sizes / sizeof sizes[0]; s++) {
        tow_match_job *jobs = pairs(e, 200, sizes[s]);
        char name[96];
        snprintf(name, sizeof name, "a batch of %d synthetic matches equals the serial one",
                 sizes[s]);
        report(name, batch_equal(jobs, sizes[s], 0, synthetic));
        free(jobs);
    }
    /* Trajectories over two exchange parts reach the root whole. */
    int n = TOW_MPI_PART_TRAJ_MAX + 45;
    tow_match_job *jobs = pairs(e, 200, n);
    report("trajectories reach rank 0 bit for bit, other ranks hold none",
           batch_equal(jobs, n, 1, synthetic));
    free(jobs);
    free(e);
}

/* ---- Real matches, one muscle that cannot be simulated ---- */

static void real_matches(void)
{
    enum { COUNT = 9 };
    tow_muscle m[COUNT];
    tow_bracket_entry e[COUNT];
    memset(e, 0, sizeof e);
    rnd_state r = {16};
    for (int i = 0; i < COUNT; i++) {
        random_legal_muscle(&m[i], "m", &r);
        e[i].muscle = &m[i];
        e[i].seed = i + 1;
        snprintf(e[i].id, sizeof e[i].id, "real%d", i);
    }
    /* Damping 0: the force-velocity inverse divides by it, so no attempt
     * reaches t = 1 s and the failure rule decides its matches. */
    m[COUNT - 1].damping_norm = 0.0;
    tow_muscle_update_derived(&m[COUNT - 1]);
    int n = COUNT * (COUNT - 1) / 2, k = 0;
    tow_match_job jobs[COUNT * (COUNT - 1) / 2];
    for (int i = 0; i < COUNT; i++)
        for (int j = i + 1; j < COUNT; j++) {
            jobs[k].left = &e[i];
            jobs[k++].right = &e[j];
        }
    report("a league of real matches equals the serial one",
           batch_equal(jobs, n, 0, tow_match_play_fn));
    /* The failed matches really failed, and every rank knows it. */
    tow_match_result *res = calloc((size_t)n, sizeof *res);
    tow_match_set_backend(&M.iface);
    tow_match_run_all(jobs, n, 1, 0, tow_match_play_fn, NULL, res);
    tow_match_set_backend(NULL);
    int failures = 0;
    for (int i = 0; i < n; i++) {
        failures += !res[i].ok && res[i].failure != NULL;
        tow_match_result_free(&res[i]);
    }
    free(res);
    report("the entry that cannot be simulated fails its matches on every rank",
           failures == COUNT - 1);
    report("recorded real matches equal the serial ones on rank 0",
           batch_equal(jobs, 6, 1, tow_match_play_fn));
    for (int i = 0; i < COUNT; i++)
        tow_muscle_free(&m[i]);
}

/* `test_mpi_backend diverge`: rank 1 is given another batch than the
 * others (one entry differs). The guard must stop the run with a message,
 * not deadlock and not mix results; the shell test expects a failure exit. */
static int diverge(void)
{
    tow_bracket_entry *e = synthetic_entries(10);
    if (M.rank == 1)
        snprintf(e[3].id, sizeof e[3].id, "other");
    tow_match_job *jobs = pairs(e, 10, 10);
    tow_match_result res[10];
    tow_match_set_backend(&M.iface);
    tow_match_run_all(jobs, 10, 1, 0, synthetic, NULL, res);
    /* not reached when the guard works */
    printf("not ok a rank with another batch is stopped\n");
    fflush(stdout);
    MPI_Finalize();
    return 0;
}

int main(int argc, char **argv)
{
    int provided;
    MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
    if (tow_mpi_init(&M, MPI_COMM_WORLD) != 0)
        return 1;
    if (argc > 1 && !strcmp(argv[1], "diverge"))
        return diverge();
    if (argc > 1 && !strcmp(argv[1], "sizes")) {
        /* For make bench's paper estimate: what a match costs to send and keep. */
        tow_match_result r;
        memset(&r, 0, sizeof r);
        printf("mpi_result_record_bytes: %zu\n", tow_mpi_result_bytes(&r));
        printf("league_match_bytes: %zu\n", sizeof(tow_bracket_match));
        tow_mpi_free(&M);
        MPI_Finalize();
        return 0;
    }
    tow_match_set_backend(&M.iface);
    int root = tow_parallel_is_root();
    int told = tow_parallel_root_int(M.rank + 40);
    tow_match_set_backend(NULL);
    report("exactly one rank is the root, and it is rank 0", root == (M.rank == 0));
    report("every rank follows the root's decision", told == 40);
    synthetic_batches();
    real_matches();
    tow_mpi_free(&M);
    MPI_Finalize();
    return failed_here ? 1 : 0;
}
