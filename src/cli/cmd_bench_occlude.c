/* cmd_bench_occlude.c -- placeholder until the occlusion stage lands. */
#include "cli/cli.h"

int sp_bench_occlusion(sp_context *ctx, int quick)
{
    (void)ctx;
    (void)quick;
    return 0;
}
