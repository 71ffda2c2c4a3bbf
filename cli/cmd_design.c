/* cmd_design.c - placeholder until the subcommand lands (exits 2). */
#include "commands.h"
#include <stdio.h>
int cmd_design(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "tow design: not implemented yet\n");
    return 2;
}
