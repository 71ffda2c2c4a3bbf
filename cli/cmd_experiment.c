/* cmd_experiment.c - placeholder until the subcommand lands (exits 2). */
#include "commands.h"
#include <stdio.h>
int cmd_isometric(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "tow isometric: not implemented yet\n");
    return 2;
}
int cmd_isokinetic(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "tow isokinetic: not implemented yet\n");
    return 2;
}
int cmd_sweep(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "tow sweep: not implemented yet\n");
    return 2;
}
