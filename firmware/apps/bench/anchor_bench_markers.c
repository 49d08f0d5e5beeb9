/*
 * anchor_bench_markers.c — the two functions whose entries delimit the counted frame
 * (anchor_bench.h). Each touches its own volatile counter, so that the compiler can
 * neither drop them nor fold them into one function (-fipa-icf).
 */
#include "anchor_bench.h"

static volatile uint32_t begun, ended;

__attribute__((noinline)) void anchor_bench_frame_begin(void)
{
    begun++;
}

__attribute__((noinline)) void anchor_bench_frame_end(void)
{
    ended++;
}
