/* cmd_fringe.c -- placeholder until the stage lands; replaced by its owner. */
#include "cli/cli.h"

int sp_cmd_fringe(int argc, char **argv)
{
    (void)argc;
    fprintf(stderr, "scanplane %s: this verb is not built yet\n", argv[0]);
    return 1;
}
