#!/usr/bin/env bash
# core_fill_qemu.sh — the buffer fill's fast paths (fx__fill16, format/fx_pixel_format.c)
# against a plain loop, on every form the core has:
#
#   Thumb-2 store-multiple (FX_ASM_THUMB2)   Cortex-M4, QEMU mps2-an386
#   Thumb-1 store-multiple (FX_ASM_THUMB1)   Cortex-M0+ code, QEMU mps2-an385 (a Cortex-M3:
#                                            it runs ARMv6-M code)
#   16-byte vector stores (FX_HAVE_VEC16)    the host (x86-64 SSE2)
#   the portable word loop (FX_NO_ASM)       on each of the three
#
# Every start offset (0 .. 15 halves from a 32-byte boundary) and length 0 .. 700 halves
# (no block, one, several, with every remainder), between guard words: each element must
# hold the value, nothing outside may change. The program prints "fill ok" or the first
# wrong case; each build must print "fill ok".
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

/* 0 when every case is right, else (offset << 16 | length) + 1 of the first wrong one. */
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
    return 0;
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
        printf("fill wrong at offset %lu length %lu\n", (unsigned long)((r - 1) >> 16), (unsigned long)((r - 1) & 0xFFFF));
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
    char msg[48] = "fill wrong at offset ..... length .....\n";
    if (r) {
        uint32_t off = (r - 1) >> 16, n = (r - 1) & 0xFFFF;
        int k;
        for (k = 0; k < 5; k++, off /= 10, n /= 10) {
            msg[25 - k] = (char)('0' + off % 10);
            msg[38 - k] = (char)('0' + n % 10);
        }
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
SRC_FILL=firmware/core/src/format/fx_pixel_format.c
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
    gcc -O2 $STRICT $def $INC -c $SRC_FILL -o "$TMP/fill_host.o" &&
        gcc -O2 -std=c99 $INC "$TMP/fill_check.c" "$TMP/host_main.c" "$TMP/fill_host.o" -o "$TMP/host_$form" ||
        { echo "FAIL: host build ($form)"; exit 1; }
    run "host $form" "$("$TMP/host_$form")"
    for core in m4 m0plus; do
        if [ $core = m4 ]; then
            cpu="-mcpu=cortex-m4 -mthumb -mfloat-abi=soft"; machine=mps2-an386
        else
            cpu="-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft"; machine=mps2-an385
        fi
        ${P}gcc $cpu -O2 -ffunction-sections $STRICT $def $INC -c $SRC_FILL -o "$TMP/fill_$core.o" &&
            ${P}gcc $cpu -O2 -std=gnu99 $INC -nostartfiles -T "$TMP/mps2.ld" -Wl,--gc-sections -ffunction-sections \
                "$TMP/fill_check.c" "$TMP/arm_main.c" "$TMP/fill_$core.o" -lc -lgcc -o "$TMP/$core.elf" ||
            { echo "FAIL: $core build ($form)"; exit 1; }
        out=$(timeout 120 qemu-system-arm -M $machine -nographic -semihosting -kernel "$TMP/$core.elf" 2>&1 | tr -d '\r' | head -1)
        run "$core $form ($machine)" "$out"
    done
done
[ $fail = 0 ] && echo "PASS: fx__fill16 right on every form" || exit 1
