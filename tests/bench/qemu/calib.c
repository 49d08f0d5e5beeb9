/*
 * calib.c — a calibration image for the fxcount plugin (tests/python/test_bench_qemu.py):
 * three frames between the anchor benchmark's markers whose instruction counts are known
 * from the code itself, on the qemu-mps2 port's startup.
 *
 *   frame 0: nops1000()      1,000 nops and the return: 1,001 instructions
 *   frame 1: nops1000() twice
 *   frame 2: mul64()         one 64-bit multiply through libgcc's __aeabi_lmul on ARMv6-M
 */
#include <stdint.h>

#include "anchor_bench.h"
#include "mps2.h"

volatile uint64_t calib_a = 0x123456789ull, calib_b = 0xfedcba987ull, calib_c;

__attribute__((noinline)) void nops1000(void)
{
    __asm__ volatile(".rept 1000\n\tnop\n\t.endr");
}

__attribute__((noinline)) void mul64(void)
{
    calib_c = calib_a * calib_b;
}

int main(void)
{
    anchor_bench_frame_begin();
    nops1000();
    anchor_bench_frame_end();
    anchor_bench_frame_begin();
    nops1000();
    nops1000();
    anchor_bench_frame_end();
    anchor_bench_frame_begin();
    mul64();
    anchor_bench_frame_end();
    mps2_write0(calib_c == 0x123456789ull * 0xfedcba987ull ? "calib: done\n" : "calib: wrong product\n");
    return 0;
}
