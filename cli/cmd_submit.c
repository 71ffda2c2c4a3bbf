/* cmd_submit.c - placeholder until the subcommand lands (exits 2). */
#include "commands.h"
#include <stdio.h>
int cmd_submit(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "tow submit: not implemented yet\n");
    return 2;
}
