/* tow_mpi_main.c - bin/tow-mpi: tow's subcommands, with the matches of a
 * league, a tournament, a design search or a metagame spread over MPI ranks.
 *
 *   mpirun -n 8 bin/tow-mpi league entries/ --out league/
 *
 * Every rank runs the same command on the same inputs (SPMD); the batch
 * backend (mpi_backend.c) is installed for the commands that play their
 * matches through tow_match_run_all, so their results are those of plain
 * tow bit for bit. The other commands (check, simulate, serve, ...) have no
 * batches to share: rank 0 runs them as plain tow would and the other ranks
 * wait, asleep, for its exit status. Only rank 0 prints: the other ranks'
 * stdout and stderr go to /dev/null (a rank that must stop the run still
 * says why on the real stderr, tow_mpi_die), and the library consults
 * tow_parallel_is_root() before it writes a file. Every rank exits with
 * rank 0's status, so mpirun's is the command's. */
#include "commands.h"
#include "tow_mpi.h"

#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

/* The commands whose matches go through tow_match_run_all on every rank. */
static const char *const distributed[] = {"tournament", "league", "design", "metagame"};

static int is_distributed(int argc, char **argv)
{
    if (argc < 2)
        return 0;
    for (size_t i = 0; i < sizeof distributed / sizeof distributed[0]; i++)
        if (!strcmp(argv[1], distributed[i]))
            return 1;
    return 0;
}

/* Non-root ranks print nothing: the same command prints the same lines on
 * every rank, and the user wants them once. The real stderr is kept for
 * tow_mpi_die. */
static void silence(tow_mpi *m)
{
    int null = open("/dev/null", O_WRONLY);
    if (null < 0)
        return;
    fflush(stdout);
    fflush(stderr);
    int kept = dup(STDERR_FILENO);
    if (kept >= 0)
        m->stderr_fd = kept;
    dup2(null, STDOUT_FILENO);
    dup2(null, STDERR_FILENO);
    close(null);
}

/* Rank 0's exit status on every rank. The others wait in a non-blocking
 * broadcast, asleep between tests: Open MPI's blocking calls spin, and a
 * spinning rank would take a core from rank 0 while it writes the report
 * (or serves a class for hours). */
static int root_status(tow_mpi *m, int rc)
{
    MPI_Request req;
    if (MPI_Ibcast(&rc, 1, MPI_INT, 0, m->comm, &req) != MPI_SUCCESS)
        tow_mpi_die(m, "MPI_Ibcast of the exit status failed");
    for (;;) {
        int done = 0;
        if (MPI_Test(&req, &done, MPI_STATUS_IGNORE) != MPI_SUCCESS)
            tow_mpi_die(m, "MPI_Test of the exit status failed");
        if (done)
            return rc;
        struct timespec nap = {0, 2 * 1000 * 1000};
        nanosleep(&nap, NULL);
    }
}

int main(int argc, char **argv)
{
    /* Funneled: with one rank the matches run on worker threads (and tow
     * serve has its own), but only the main thread ever calls MPI. */
    int provided = 0;
    if (MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS) {
        fprintf(stderr, "tow-mpi: MPI_Init_thread failed\n");
        return 70;
    }
    tow_mpi m;
    if (tow_mpi_init(&m, MPI_COMM_WORLD) != 0) {
        MPI_Finalize();
        return 70;
    }
    if (m.rank != 0)
        silence(&m);
    int rc = 0;
    if (is_distributed(argc, argv)) {
        tow_match_set_backend(&m.iface);
        rc = tow_main(argc, argv);
        tow_match_set_backend(NULL);
    } else if (m.rank == 0) {
        rc = tow_main(argc, argv);
    }
    fflush(stdout);
    rc = root_status(&m, rc);
    tow_mpi_free(&m);
    MPI_Finalize();
    return rc;
}
