/* cmd_plot.c - placeholder until the subcommand lands (exits 2). */
#include "commands.h"
#include <stdio.h>
int cmd_plot(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "tow plot: not implemented yet\n");
    return 2;
}
