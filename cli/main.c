/* main.c - bin/tow: the program as one process (worker threads, no MPI;
 * bin/tow-mpi has its own main in mpi/). */
#include "commands.h"

int main(int argc, char **argv)
{
    return tow_main(argc, argv);
}
