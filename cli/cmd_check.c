/* cmd_check.c - placeholder until the subcommand lands (exits 2). */
#include "commands.h"
#include <stdio.h>
int cmd_check(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "tow check: not implemented yet\n");
    return 2;
}
