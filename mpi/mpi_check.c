/* mpi_check.c - every rank was given the same batch (tow_mpi.h).
 *
 * The SPMD design rests on every rank building the same batches from the
 * same inputs. If one rank read other files (a cluster node with an older
 * copy of the entries folder, a file changed while the ranks loaded it), it
 * would play other matches under the same job numbers and the results
 * would be silently mixed, or the ranks would wait for each other forever.
 * So each batch starts with one small collective that compares digests,
 * and a difference stops the run with a message saying so. */
#include "tow_mpi.h"

#include <string.h>
#include <unistd.h>

/* FNV-1a, 64 bits: tiny and well mixed enough to tell inputs apart. */
static uint64_t fnv(uint64_t h, const void *p, size_t n)
{
    const unsigned char *b = p;
    for (size_t i = 0; i < n; i++) {
        h ^= b[i];
        h *= 0x100000001b3ull;
    }
    return h;
}

static uint64_t fnv_str(uint64_t h, const char *s)
{
    return fnv(h, s, strlen(s) + 1);
}

static uint64_t fnv_function(uint64_t h, const tow_function *f)
{
    h = fnv(h, &f->n, sizeof f->n);
    if (f->n > 0 && f->x && f->y) {
        h = fnv(h, f->x, (size_t)f->n * sizeof *f->x);
        h = fnv(h, f->y, (size_t)f->n * sizeof *f->y);
    }
    return h;
}

/* An entry by what identifies it and what its model is made of: design
 * candidates all share one id, their numbers tell them apart. */
static uint64_t entry_digest(uint64_t h, const tow_bracket_entry *e)
{
    h = fnv_str(h, e->id);
    h = fnv_str(h, e->sha256);
    h = fnv(h, &e->reference, sizeof e->reference);
    h = fnv(h, &e->seed, sizeof e->seed);
    const tow_muscle *m = e->muscle;
    if (!m)
        return fnv(h, "-", 1);
    const double v[] = {m->max_force_N,    m->optimal_fiber_length_m, m->tendon_slack_length_m,
                        m->pennation_angle_rad, m->timescale_s,       m->tau_act_s,
                        m->tau_deact_s,    m->activation1,            m->activation2,
                        m->damping_norm};
    h = fnv(h, v, sizeof v);
    h = fnv(h, &m->has_excitation, sizeof m->has_excitation);
    return m->has_excitation ? fnv_function(h, &m->excitation) : h;
}

uint64_t tow_mpi_batch_digest(const tow_match_job *jobs, int n, int with_trajectory)
{
    uint64_t h = 0xcbf29ce484222325ull;
    h = fnv(h, &n, sizeof n);
    h = fnv(h, &with_trajectory, sizeof with_trajectory);
    for (int i = 0; i < n; i++) {
        h = entry_digest(h, jobs[i].left);
        h = entry_digest(h, jobs[i].right);
    }
    return h;
}

void tow_mpi_check_batch(tow_mpi *m, const tow_match_job *jobs, int n, int with_trajectory)
{
    if (m->size == 1)
        return;
    /* The largest digest and the largest complement: both equal this
     * rank's own on every rank exactly when all digests are equal. */
    uint64_t d = tow_mpi_batch_digest(jobs, n, with_trajectory);
    uint64_t mine[2] = {d, ~d}, most[2];
    int rc = MPI_Allreduce(mine, most, 2, MPI_UINT64_T, MPI_MAX, m->comm);
    if (rc != MPI_SUCCESS)
        tow_mpi_die(m, "MPI_Allreduce failed (error %d) comparing batch %ld", rc, m->batches);
    if (most[0] == mine[0] && most[1] == mine[1])
        return;
    /* Every rank sees the difference; rank 0 says so once and stops them all. */
    if (m->rank == 0)
        tow_mpi_die(m, "the ranks were given different batches (batch %ld, %d matches here): "
                       "every rank must run the same command on the same input files",
                    m->batches, n);
    for (;;)
        pause();                    /* until MPI_Abort of rank 0 ends this process */
}
