/* cmd_tournament.c - placeholder until the subcommand lands (exits 2). */
#include "commands.h"
#include <stdio.h>
int cmd_league(int argc, char **argv)
{
    (void)argc; (void)argv;
    fprintf(stderr, "tow league: not implemented yet\n");
    return 2;
}
