#!/usr/bin/env bash
# core_fast_paths_qemu.sh — the core's assembly and SIMD paths against plain loops, on
# every form the core has (fx_config.h: FX_ASM_*, FX_HAVE_VEC16/SSE2/SIMD32, FX_NO_ASM):
#
#   the buffer fill, fx__fill16 (format/fx_pixel_format.c)
#     Thumb-2 store-multiple (FX_ASM_THUMB2)   Cortex-M4, QEMU mps2-an386
#     Thumb-1 store-multiple (FX_ASM_THUMB1)   Cortex-M0+ code, QEMU mps2-an385 (a
#                                              Cortex-M3: it runs ARMv6-M code)
#     16-byte vector stores (FX_HAVE_VEC16)    the host (x86-64 SSE2)
#   the index check, fx__indices_below (vertex/fx_indices.c)
#     DSP saturating subtracts (FX_HAVE_SIMD32) Cortex-M4; SSE2 (FX_HAVE_SSE2) the host;
#     the portable loop on the Cortex-M0+
#   and the portable C (FX_NO_ASM) of both on each of the three.
#
# The fill: every start offset (0 .. 15 halves from a 32-byte boundary) and length 0 .. 700
# halves (no block, one, several, with every remainder), between guard words: each element
# must hold the value, nothing outside may change. The index check: vertex counts 1 ..
# 0xFFFF and beyond, 0 .. 80 indices from each of four alignments, all valid (n - 1 among
# them) and with one bad index (n, n + 1, 0xFFFF) at each place: the answer must be the
# plain loop's. Each program prints "fill ok" or the first wrong case; every build must.
set -u
cd "$(dirname "$0")/../.."
P=${ARM_PREFIX:-arm-none-eabi-}
command -v qemu-system-arm > /dev/null || { echo "FAIL: qemu-system-arm not installed"; exit 1; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

cat > "$TMP/fill_check.c" <<'SRC'
#include <stdint.h>
#include "format/fx_pixel_pack.h"

static uint16_t buf[1024] __attribute__((aligned(32)));

int fx__indices_below(const uint16_t *ix, uint32_t count, uint32_t n);
static uint16_t ibuf[96] __attribute__((aligned(32)));

static uint32_t index_check(void)
{
    static const uint32_t ns[] = {1, 2, 3, 7, 100, 0x7FFF, 0x8000, 0x8001, 0xFFFE, 0xFFFF, 0x10000};
    uint32_t rng = 12345, t, off, count, bad, at, i;
    for (t = 0; t < sizeof ns / sizeof ns[0]; t++)
        for (off = 0; off < 4; off++)
            for (count = 0; count <= 80; count++)
                for (at = 0; at <= count; at++)   /* at == count: none bad */
                    for (bad = 0; bad < 3; bad++) {
                        const uint32_t n = ns[t];
                        uint16_t *ix = ibuf + off;
                        int want = 1;
                        for (i = 0; i < count; i++) {
                            rng = rng * 1103515245u + 12345u;
                            ix[i] = (uint16_t)(i % 5 == 0 ? n - 1 : (rng >> 8) % n);
                        }
                        if (at < count && n <= 0xFFFF) {
                            const uint32_t b = bad == 0 ? n : bad == 1 ? n + 1 : 0xFFFF;
                            if (b <= 0xFFFF) {
                                ix[at] = (uint16_t)b;
                                want = 0;
                            }
                        }
                        if (fx__indices_below(ix, count, n) != want)
                            return (t << 24 | off << 16 | count << 8 | at) + 1u;
                        if (fx__indices_below(ix, count, 0) != (count == 0))
                            return 0xFF000000u + count;
                    }
    return 0;
}

/* 0 when every case is right, else (offset << 16 | length) + 1 of the first wrong one
 * (or the index check's case, above 2^24). */
uint32_t fill_check(void)
{
    unsigned off, n, i, round = 0;
    for (off = 0; off < 16; off++)
        for (n = 0; n <= 700; n++, round++) {
            const uint16_t v = (uint16_t)(0x8001u + round * 40503u), guard = (uint16_t)~v;
            for (i = 0; i < 1024; i++)
                buf[i] = guard;
            fx__fill16(buf + 32 + off, n, v);
            for (i = 0; i < 1024; i++) {
                const int in = i >= 32 + off && i < 32 + off + n;
                if (buf[i] != (in ? v : guard))
                    return (off << 16 | n) + 1u;
            }
        }
    return index_check();
}
SRC

cat > "$TMP/host_main.c" <<'SRC'
#include <stdio.h>
#include <stdint.h>
uint32_t fill_check(void);
int main(void)
{
    uint32_t r = fill_check();
    if (r)
        printf("fill wrong: case %lx\n", (unsigned long)r);
    else
        printf("fill ok\n");
    return r != 0;
}
SRC

cat > "$TMP/arm_main.c" <<'SRC'
/* Bare-metal MPS2 program: vector table, semihosting output, exit. */
#include <stdint.h>
uint32_t fill_check(void);
static int semi(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
void reset(void)
{
    uint32_t r = fill_check();
    char msg[32] = "fill wrong: case ........\n";
    if (r) {
        int k;
        for (k = 0; k < 8; k++, r >>= 4)
            msg[24 - k] = "0123456789abcdef"[r & 15];
        semi(4, msg);
    } else {
        semi(4, "fill ok\n");
    }
    semi(0x18, (void *)0x20026); /* SYS_EXIT, ADP_Stopped_ApplicationExit */
    for (;;)
        ;
}
__attribute__((section(".vectors"), used)) const void *const vectors[16] = {(void *)0x20010000, (void *)reset};
SRC

cat > "$TMP/mps2.ld" <<'SRC'
MEMORY { FLASH (rx) : ORIGIN = 0, LENGTH = 4M  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 64K }
SECTIONS {
  .text : { KEEP(*(.vectors)) *(.text*) *(.rodata*) } > FLASH
  .bss (NOLOAD) : { *(.bss*) *(COMMON) } > RAM
}
SRC

INC="-Ifirmware/core/include -Ifirmware/core/src"
SRC_FILL="firmware/core/src/format/fx_pixel_format.c firmware/core/src/vertex/fx_indices.c"
STRICT="-std=c99 -Wall -Wextra -Wpedantic -Werror"
fail=0
run() { # name, output
    if [ "$2" = "fill ok" ]; then
        echo "ok   $1"
    else
        echo "FAIL $1: ${2:-no output}"
        fail=1
    fi
}
for form in fast portable; do
    def=""
    [ $form = portable ] && def="-DFX_NO_ASM"
    gcc -O2 $STRICT $def $INC "$TMP/fill_check.c" "$TMP/host_main.c" $SRC_FILL -o "$TMP/host_$form" ||
        { echo "FAIL: host build ($form)"; exit 1; }
    run "host $form" "$("$TMP/host_$form")"
    for core in m4 m0plus; do
        if [ $core = m4 ]; then
            cpu="-mcpu=cortex-m4 -mthumb -mfloat-abi=soft"; machine=mps2-an386
        else
            cpu="-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft"; machine=mps2-an385
        fi
        ${P}gcc $cpu -O2 -ffunction-sections -std=gnu99 $def $INC -nostartfiles -T "$TMP/mps2.ld" -Wl,--gc-sections \
                "$TMP/fill_check.c" "$TMP/arm_main.c" $SRC_FILL -lc -lgcc -o "$TMP/$core.elf" ||
            { echo "FAIL: $core build ($form)"; exit 1; }
        out=$(timeout 120 qemu-system-arm -M $machine -nographic -semihosting -kernel "$TMP/$core.elf" 2>&1 | tr -d '\r' | head -1)
        run "$core $form ($machine)" "$out"
    done
done
[ $fail = 0 ] && echo "PASS: fx__fill16 and fx__indices_below right on every form" || exit 1
