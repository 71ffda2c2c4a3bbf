/* mpi_backend.c - one batch of matches over all MPI ranks (tow_mpi.h).
 *
 * Dynamic distribution, because matches differ in cost by 10x (a failed
 * match's replays by far more): rank 0 owns the job counter and hands out
 * chunks of job indices on request, largest first and shrinking as the
 * batch runs out (guided self-scheduling), so every rank finishes at about
 * the same time. Rank 0 plays too, one job at a time, and answers requests
 * between its own matches; a worker asks for its next chunk before it
 * plays the current one, so a reply that waits for rank 0's match costs
 * no time. A single rank plays alone on --jobs threads, as plain tow does.
 *
 * Then the exchange: every rank's results (without trajectories) go to
 * every rank (MPI_Allgatherv), so all ranks hold the whole batch in job
 * order; trajectories, which only the root writes to .mot files, go to the
 * root alone, one message each. A batch is cut into parts of at most
 * TOW_MPI_PART_MAX jobs (TOW_MPI_PART_TRAJ_MAX with trajectories) so no
 * buffer comes near MPI's int counts.
 *
 * Which rank played a match changes nothing in its result: a match depends
 * only on its two entries (match/parallel.c says the same of threads). */
#include "tow_mpi.h"

#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

enum {
    TAG_REQUEST = 1,                /* worker -> root: give me work (no payload) */
    TAG_CHUNK,                      /* root -> worker: {first job, count}; count 0: done */
    TAG_TRAJ_COUNT,                 /* worker -> root: how many trajectories follow */
    TAG_TRAJ                        /* worker -> root: one packed trajectory */
};

void tow_mpi_die(const tow_mpi *m, const char *fmt, ...)
{
    char msg[512];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    dprintf(m->stderr_fd, "tow-mpi: rank %d of %d: %s\n", m->rank, m->size, msg);
    MPI_Abort(MPI_COMM_WORLD, 70);
    abort();                        /* MPI_Abort does not return; the compiler can't know */
}

static void check(const tow_mpi *m, int rc, const char *what)
{
    if (rc != MPI_SUCCESS) {
        char text[MPI_MAX_ERROR_STRING];
        int len = 0;
        if (MPI_Error_string(rc, text, &len) != MPI_SUCCESS)
            snprintf(text, sizeof text, "error %d", rc);
        tow_mpi_die(m, "%s failed: %s", what, text);
    }
}

static void *xmalloc(const tow_mpi *m, size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p)
        tow_mpi_die(m, "out of memory (%zu bytes)", n);
    return p;
}

/* ---- The work loop ---- */

/* What this rank played in the current part, in the order it played them. */
typedef struct {
    int *index;                     /* job indices (owned) */
    int count;                      /* how many */
} played;

static void play(const tow_match_job *jobs, int i, int with_trajectory, tow_match_fn fn,
                 void *ctx, tow_match_result *out, played *mine)
{
    fn(jobs[i].left, jobs[i].right, with_trajectory, &out[i], ctx);
    mine->index[mine->count++] = i;
}

/* A worker's next chunk: a share of what is left, between 1 and
 * TOW_MPI_CHUNK_MAX (two shares per rank still to come keep the tail short). */
static int chunk_size(int left, int ranks)
{
    int c = left / (2 * ranks);
    if (c > TOW_MPI_CHUNK_MAX)
        c = TOW_MPI_CHUNK_MAX;
    if (c < 1)
        c = 1;
    return c < left ? c : left;
}

/* Rank 0: answer one request from `source` with the next chunk (or "done"). */
static void answer(tow_mpi *m, int source, int *next, int n, int *finished)
{
    int chunk[2] = {*next, 0};
    if (*next < n) {
        chunk[1] = chunk_size(n - *next, m->size);
        *next += chunk[1];
    } else {
        (*finished)++;
    }
    check(m, MPI_Send(chunk, 2, MPI_INT, source, TAG_CHUNK, m->comm), "MPI_Send (chunk)");
}

static void root_loop(tow_mpi *m, const tow_match_job *jobs, int n, int with_trajectory,
                      tow_match_fn fn, void *ctx, tow_match_result *out, played *mine)
{
    int next = 0, finished = 0, workers = m->size - 1;
    while (finished < workers || next < n) {
        /* Every request waiting now, then one match of our own. */
        for (;;) {
            int flag = 0;
            MPI_Status st;
            check(m, MPI_Iprobe(MPI_ANY_SOURCE, TAG_REQUEST, m->comm, &flag, &st),
                  "MPI_Iprobe");
            if (!flag)
                break;
            check(m, MPI_Recv(NULL, 0, MPI_INT, st.MPI_SOURCE, TAG_REQUEST, m->comm,
                              MPI_STATUS_IGNORE), "MPI_Recv (request)");
            answer(m, st.MPI_SOURCE, &next, n, &finished);
        }
        if (next < n) {
            play(jobs, next++, with_trajectory, fn, ctx, out, mine);
        } else if (finished < workers) {
            /* Nothing left to play: wait for the workers' last requests. */
            MPI_Status st;
            check(m, MPI_Recv(NULL, 0, MPI_INT, MPI_ANY_SOURCE, TAG_REQUEST, m->comm, &st),
                  "MPI_Recv (request)");
            answer(m, st.MPI_SOURCE, &next, n, &finished);
        }
    }
}

static void worker_loop(tow_mpi *m, const tow_match_job *jobs, int n, int with_trajectory,
                        tow_match_fn fn, void *ctx, tow_match_result *out, played *mine)
{
    int chunk[2], ahead[2];
    check(m, MPI_Send(NULL, 0, MPI_INT, 0, TAG_REQUEST, m->comm), "MPI_Send (request)");
    check(m, MPI_Recv(chunk, 2, MPI_INT, 0, TAG_CHUNK, m->comm, MPI_STATUS_IGNORE),
          "MPI_Recv (chunk)");
    while (chunk[1] > 0) {
        if (chunk[0] < 0 || chunk[1] > n - chunk[0])
            tow_mpi_die(m, "rank 0 sent jobs %d+%d of a batch of %d", chunk[0], chunk[1], n);
        /* Ask for the next chunk first, so the answer is there when this one is done. */
        MPI_Request req;
        check(m, MPI_Send(NULL, 0, MPI_INT, 0, TAG_REQUEST, m->comm), "MPI_Send (request)");
        check(m, MPI_Irecv(ahead, 2, MPI_INT, 0, TAG_CHUNK, m->comm, &req), "MPI_Irecv (chunk)");
        for (int i = chunk[0]; i < chunk[0] + chunk[1]; i++)
            play(jobs, i, with_trajectory, fn, ctx, out, mine);
        check(m, MPI_Wait(&req, MPI_STATUS_IGNORE), "MPI_Wait (chunk)");
        chunk[0] = ahead[0];
        chunk[1] = ahead[1];
    }
}

/* ---- The exchange ---- */

/* Every rank's results to every rank. Own results stay where they are. */
static void exchange_results(tow_mpi *m, int n, tow_match_result *out, const played *mine)
{
    size_t bytes = 0;
    for (int k = 0; k < mine->count; k++)
        bytes += tow_mpi_result_bytes(&out[mine->index[k]]);
    if (bytes > INT_MAX)
        tow_mpi_die(m, "%zu bytes of results in one part", bytes);
    unsigned char *send = xmalloc(m, bytes);
    size_t at = 0;
    for (int k = 0; k < mine->count; k++)
        at += tow_mpi_pack_result(send + at, mine->index[k], &out[mine->index[k]]);

    int my_bytes = (int)bytes;
    int *counts = xmalloc(m, (size_t)m->size * sizeof *counts);
    int *displs = xmalloc(m, (size_t)m->size * sizeof *displs);
    check(m, MPI_Allgather(&my_bytes, 1, MPI_INT, counts, 1, MPI_INT, m->comm),
          "MPI_Allgather (sizes)");
    long long total = 0;
    for (int r = 0; r < m->size; r++) {
        displs[r] = (int)total;
        total += counts[r];
        if (total > INT_MAX)
            tow_mpi_die(m, "%lld bytes of results in one part", total);
    }
    unsigned char *all = xmalloc(m, (size_t)total);
    check(m, MPI_Allgatherv(send, my_bytes, MPI_BYTE, all, counts, displs, MPI_BYTE, m->comm),
          "MPI_Allgatherv (results)");

    int received = 0;
    for (int r = 0; r < m->size; r++) {
        if (r == m->rank) {
            received += mine->count;
            continue;
        }
        size_t pos = (size_t)displs[r], end = pos + (size_t)counts[r];
        while (pos < end) {
            int index;
            tow_match_result res;
            size_t used = tow_mpi_unpack_result(all + pos, end - pos, &index, &res);
            if (!used || index < 0 || index >= n)
                tow_mpi_die(m, "a result record from rank %d does not read", r);
            out[index] = res;
            pos += used;
            received++;
        }
    }
    if (received != n)
        tow_mpi_die(m, "%d results for a part of %d matches", received, n);
    free(send);
    free(counts);
    free(displs);
    free(all);
}

/* Trajectories to the root, one message each; the others let theirs go
 * (the contract: only the root, which writes them, receives them). */
static void send_trajectories(tow_mpi *m, tow_match_result *out, const played *mine)
{
    int with = 0;
    for (int k = 0; k < mine->count; k++)
        with += out[mine->index[k]].trajectory.count > 0;
    check(m, MPI_Send(&with, 1, MPI_INT, 0, TAG_TRAJ_COUNT, m->comm), "MPI_Send (count)");
    for (int k = 0; k < mine->count; k++) {
        tow_trajectory *t = &out[mine->index[k]].trajectory;
        if (t->count <= 0)
            continue;
        size_t bytes = tow_mpi_trajectory_bytes(t);
        if (bytes > INT_MAX)
            tow_mpi_die(m, "a trajectory of %d samples is too large to send", t->count);
        unsigned char *buf = xmalloc(m, bytes);
        tow_mpi_pack_trajectory(buf, mine->index[k], t);
        check(m, MPI_Send(buf, (int)bytes, MPI_BYTE, 0, TAG_TRAJ, m->comm), "MPI_Send (trajectory)");
        free(buf);
    }
    for (int k = 0; k < mine->count; k++) {
        tow_trajectory *t = &out[mine->index[k]].trajectory;
        free(t->rows);
        memset(t, 0, sizeof *t);
    }
}

static void receive_trajectories(tow_mpi *m, int n, tow_match_result *out)
{
    for (int r = 1; r < m->size; r++) {
        int with = 0;
        check(m, MPI_Recv(&with, 1, MPI_INT, r, TAG_TRAJ_COUNT, m->comm, MPI_STATUS_IGNORE),
              "MPI_Recv (count)");
        for (int k = 0; k < with; k++) {
            MPI_Status st;
            int bytes = 0;
            check(m, MPI_Probe(r, TAG_TRAJ, m->comm, &st), "MPI_Probe (trajectory)");
            check(m, MPI_Get_count(&st, MPI_BYTE, &bytes), "MPI_Get_count");
            unsigned char *buf = xmalloc(m, (size_t)bytes);
            check(m, MPI_Recv(buf, bytes, MPI_BYTE, r, TAG_TRAJ, m->comm, MPI_STATUS_IGNORE),
                  "MPI_Recv (trajectory)");
            int index;
            tow_trajectory t;
            if (!tow_mpi_unpack_trajectory(buf, (size_t)bytes, &index, &t) || index < 0 ||
                index >= n)
                tow_mpi_die(m, "a trajectory from rank %d does not read", r);
            free(out[index].trajectory.rows);
            out[index].trajectory = t;
            free(buf);
        }
    }
}

/* ---- A batch ---- */

static void run_part(tow_mpi *m, const tow_match_job *jobs, int n, int with_trajectory,
                     tow_match_fn fn, void *ctx, tow_match_result *out)
{
    played mine = {xmalloc(m, (size_t)n * sizeof(int)), 0};
    if (m->rank == 0)
        root_loop(m, jobs, n, with_trajectory, fn, ctx, out, &mine);
    else
        worker_loop(m, jobs, n, with_trajectory, fn, ctx, out, &mine);
    m->jobs_played += mine.count;
    exchange_results(m, n, out, &mine);
    if (with_trajectory) {
        if (m->rank == 0)
            receive_trajectories(m, n, out);
        else
            send_trajectories(m, out, &mine);
    }
    free(mine.index);
}

int tow_mpi_run_all(void *self, const tow_match_job *jobs, int n, int threads,
                    int with_trajectory, tow_match_fn fn, void *ctx, tow_match_result *out)
{
    tow_mpi *m = self;
    m->batches++;
    if (m->size == 1) {             /* alone: exactly what plain tow does */
        m->jobs_played += n > 0 ? n : 0;
        return tow_match_run_local(jobs, n, threads, with_trajectory, fn, ctx, out);
    }
    if (n < 0)
        n = 0;
    tow_mpi_check_batch(m, jobs, n, with_trajectory);
    /* With several ranks each plays one match at a time (start one rank per
     * core): threads is for a single process. */
    int part = with_trajectory ? TOW_MPI_PART_TRAJ_MAX : TOW_MPI_PART_MAX;
    for (int first = 0; first < n; first += part) {
        int k = n - first < part ? n - first : part;
        run_part(m, jobs + first, k, with_trajectory, fn, ctx, out + first);
    }
    return 0;
}

static int is_root(void *self)
{
    return ((tow_mpi *)self)->rank == 0;
}

static int root_int(void *self, int value)
{
    tow_mpi *m = self;
    check(m, MPI_Bcast(&value, 1, MPI_INT, 0, m->comm), "MPI_Bcast (a decision of rank 0)");
    return value;
}

int tow_mpi_init(tow_mpi *m, MPI_Comm world)
{
    memset(m, 0, sizeof *m);
    m->comm = MPI_COMM_NULL;
    m->stderr_fd = STDERR_FILENO;
    if (MPI_Comm_dup(world, &m->comm) != MPI_SUCCESS) {
        fprintf(stderr, "tow-mpi: MPI_Comm_dup failed\n");
        return -1;
    }
    /* Errors come back as codes, so the message can say what failed. */
    MPI_Comm_set_errhandler(m->comm, MPI_ERRORS_RETURN);
    MPI_Comm_rank(m->comm, &m->rank);
    MPI_Comm_size(m->comm, &m->size);
    m->iface.run_all = tow_mpi_run_all;
    m->iface.is_root = is_root;
    m->iface.root_int = root_int;
    m->iface.self = m;
    return 0;
}

void tow_mpi_free(tow_mpi *m)
{
    tow_match_thread_done();
    if (m->comm != MPI_COMM_NULL)
        MPI_Comm_free(&m->comm);
    if (m->stderr_fd != STDERR_FILENO)
        close(m->stderr_fd);
    m->stderr_fd = STDERR_FILENO;
}
