/* tow_mpi.h - tow-mpi: the batch backend that spreads matches over MPI ranks.
 *
 * Compiled into bin/tow-mpi only; bin/tow and libtow never see MPI. The
 * program is SPMD: every rank runs the same command on the same inputs
 * (loading a folder of entries is cheap and deterministic), so every rank
 * builds the same batches in the same order. The one seam is
 * tow_match_run_all (bracket/): with this backend installed, a batch is
 * played by all ranks together and every rank returns holding every result
 * in job order, bit for bit what a single process computes, so whatever a
 * rank decides from them (the next round's pairings, the optimizer's next
 * candidate, the standings) is the same on every rank. Only rank 0, the
 * root, writes files and prints (tow_parallel_is_root()).
 *
 *   mpi_backend.c  a batch: dynamic distribution of job indices, the exchange
 *   mpi_pack.c     match results as bytes (the same binary on every rank)
 *   mpi_check.c    the guard that every rank was given the same batch
 *   tow_mpi_main.c the program: MPI_Init, which commands are distributed */
#ifndef TOW_MPI_H
#define TOW_MPI_H

#include <mpi.h>
#include <stddef.h>
#include <stdint.h>

#include "tow_bracket.h"

/* Work handed to a non-root rank at a time, at most (guided self-scheduling
 * hands out less as the batch runs out: matches differ 10x in cost). */
#define TOW_MPI_CHUNK_MAX 32
/* Jobs exchanged per collective: bounds the buffers far below MPI's int counts. */
#define TOW_MPI_PART_MAX 4096
/* The same with trajectories (~100 kB each): they travel to the root only. */
#define TOW_MPI_PART_TRAJ_MAX 256

typedef struct {
    MPI_Comm comm;                  /* private duplicate of MPI_COMM_WORLD: our tags never
                                       meet anybody else's */
    int rank;                       /* this process's rank in comm */
    int size;                       /* ranks in comm */
    long batches;                   /* batches played so far (numbers the guard's messages) */
    long jobs_played;               /* matches this rank played itself (all batches) */
    int stderr_fd;                  /* where tow_mpi_die writes: the real stderr, kept
                                       when a non-root rank's stderr goes to /dev/null */
    tow_match_backend iface;        /* what tow_match_set_backend receives */
} tow_mpi;

/* Duplicate world and fill m (iface points back at m). 0, or -1 with a message. */
int tow_mpi_init(tow_mpi *m, MPI_Comm world);

/* Free the communicator and this thread's solver memory. */
void tow_mpi_free(tow_mpi *m);

/* The backend's batch (tow_match_backend.run_all); self is the tow_mpi. */
int tow_mpi_run_all(void *self, const tow_match_job *jobs, int n, int threads,
                    int with_trajectory, tow_match_fn fn, void *ctx, tow_match_result *out);

/* Stop every rank with a message (rank and reason) on stderr: for what
 * cannot be recovered without the ranks falling out of step (memory, MPI). */
void tow_mpi_die(const tow_mpi *m, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ---- Results as bytes (mpi_pack.c) ----
 * Every rank runs the same binary on the same architecture (bit-identical
 * results need that anyway), so a result travels as its struct's bytes,
 * which carries every field whatever fields the struct gains; the pointers
 * in it (the failure text, the trajectory rows) travel after it. */

/* Bytes tow_mpi_pack_result writes for r. */
size_t tow_mpi_result_bytes(const tow_match_result *r);

/* Write job index and r (without its trajectory) at buf; returns the bytes written. */
size_t tow_mpi_pack_result(unsigned char *buf, int index, const tow_match_result *r);

/* Read one record from buf[0..len): its job index, and the result into *r
 * (failure text copied and owned, trajectory empty). Returns the bytes read,
 * or 0 if the record is cut short or out of memory. */
size_t tow_mpi_unpack_result(const unsigned char *buf, size_t len, int *index,
                             tow_match_result *r);

/* The same for a trajectory: bytes, pack, unpack (rows owned by *t). */
size_t tow_mpi_trajectory_bytes(const tow_trajectory *t);
size_t tow_mpi_pack_trajectory(unsigned char *buf, int index, const tow_trajectory *t);
size_t tow_mpi_unpack_trajectory(const unsigned char *buf, size_t len, int *index,
                                 tow_trajectory *t);

/* ---- Same batch everywhere (mpi_check.c) ---- */

/* A 64-bit digest of the batch: its size, the trajectory flag and every
 * job's two entries (ids, file digests, design numbers). Pure. */
uint64_t tow_mpi_batch_digest(const tow_match_job *jobs, int n, int with_trajectory);

/* Compare the digests of all ranks (collective); a rank that was given
 * another batch stops the run with a message instead of deadlocking or
 * mixing up results. */
void tow_mpi_check_batch(tow_mpi *m, const tow_match_job *jobs, int n, int with_trajectory);

#endif
