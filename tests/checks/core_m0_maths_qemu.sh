#!/usr/bin/env bash
# core_m0_maths_qemu.sh — the maths run on a real ARMv6-M core and give the host's bits.
#
# The Cortex-M0+ build of the core ($B/m0plus/libfixel.a, the ARMv6-M code paths such as
# the 16-bit-halves 64-bit multiply) runs under QEMU's micro:bit machine (a Cortex-M0,
# the same ARMv6-M instruction set) with semihosting. It evaluates every maths function on
# the same pseudo-random inputs as a host build of the same program and prints an FNV hash
# of all results; the two hashes must be equal. It then prints instruction counts per call
# (QEMU -icount: one SysTick tick per instruction, calibrated below), for information.
set -u
cd "$(dirname "$0")/../.."
B=${B:-build}
P=${ARM_PREFIX:-arm-none-eabi-}
LIB_M0=$B/m0plus/libfixel.a
LIB_HOST=$B/host/libfixel.a
for f in "$LIB_M0" "$LIB_HOST"; do
    [ -f "$f" ] || { echo "FAIL: $f missing (make B=$B all-builds)"; exit 1; }
done
command -v qemu-system-arm > /dev/null || { echo "FAIL: qemu-system-arm not installed"; exit 1; }
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT

cat > "$TMP/maths_hash.c" <<'SRC'
/* Every maths function on the same inputs; FNV-1a over all results. */
#include "fixel/fixel.h"

static uint32_t h, rng;   /* set on entry: the M0 startup initialises no .data */
static void mix(uint32_t v) { h = (h ^ v) * 16777619u; }
static void mixv3(fx_vec3 v) { mix((uint32_t)v.x); mix((uint32_t)v.y); mix((uint32_t)v.z); }
static void mixv4(fx_vec4 v) { mix((uint32_t)v.x); mix((uint32_t)v.y); mix((uint32_t)v.z); mix((uint32_t)v.w); }
static void mixq(fx_quat q) { mix((uint32_t)q.x); mix((uint32_t)q.y); mix((uint32_t)q.z); mix((uint32_t)q.w); }
static void mixm(const fx_mat4 *m) { int i; for (i = 0; i < 16; i++) mix((uint32_t)m->m[i]); }
static uint32_t next(void) { rng ^= rng << 13; rng ^= rng >> 17; rng ^= rng << 5; return rng; }
static fx32 val(void) { uint32_t r = next(); return (fx32)next() >> (r % 24); }   /* all magnitudes */
static fx32 small(void) { return (fx32)next() >> 12; }                           /* |x| < 8 */

uint32_t maths_hash(int n)
{
    int i;
    h = 2166136261u;
    rng = 0x12345678u;
    for (i = 0; i < n; i++) {
        fx32 a = val(), b = val(), c = val(), d = small(), e = small(), f = small();
        fx32 s, co;
        fx_mat4 m, p, q4, inv;
        fx_quat qa, qb;
        fx_vec4 v4 = fx_vec4_make(a, b, c, FX_ONE);
        fx_viewport vp = {0, 0, 240, 135};
        mix(fx_mul(a, b)); mix(fx_mul_fast(a, b)); mix(fx_div(a, b)); mix(fx_recip(c));
        mix(fx_sqrt(a)); mix(fx_rsqrt(b)); mix(fx_sin(a)); mix(fx_cos(b));
        fx_sincos(c, &s, &co); mix(s); mix(co);
        mix(fx_atan2(a, b)); mix(fx_acos(d)); mix(fx_asin(e)); mix(fx_lerp(a, b, d));
        mixv3(fx_vec3_normalize(fx_vec3_make(a, b, c)));
        mixv3(fx_vec3_cross(fx_vec3_make(a, b, c), fx_vec3_make(d, e, f)));
        mix(fx_vec3_dot(fx_vec3_make(a, b, c), fx_vec3_make(d, e, f)));
        mix(fx_vec3_length(fx_vec3_make(a, b, c))); mix(fx_vec4_length(v4));
        fx_mat4_rotate(&m, a, fx_vec3_make(d, e, f)); mixm(&m);
        fx_mat4_rotate_x(&q4, b); mixm(&q4);
        fx_mat4_perspective(&p, (fx32)(next() % 190000u) + 1000, FX_ONE + (e & 0xFFFF), FX_Q(1, 10) + (d & 0xFFFF), FX_INT(50) + f);
        mixm(&p);
        fx_mat4_frustum(&q4, -FX_ONE + d, FX_ONE + e, -FX_ONE, FX_ONE, FX_Q(1, 4), FX_INT(20) + f); mixm(&q4);
        fx_mat4_ortho(&q4, d, d + FX_INT(10), e, e + FX_INT(5), f, f + FX_INT(7)); mixm(&q4);
        fx_mat4_look_at(&q4, fx_vec3_make(d, e, f), fx_vec3_make(e, f, d), fx_vec3_make(0, FX_ONE, 0)); mixm(&q4);
        fx_mat4_mvp(&q4, &p, &q4, &m); mixm(&q4);
        mix((uint32_t)fx_mat4_inverse(&inv, &q4)); mixm(&inv);
        mix((uint32_t)fx_mat4_inverse(&inv, &m)); mixm(&inv);
        mixv4(fx_mat4_mul_vec4(&q4, v4)); mixv4(fx_mat4_mul_vec4_fast(&q4, v4));
        mixv3(fx_viewport_apply(&vp, fx_perspective_divide(fx_mat4_mul_vec4(&q4, v4))));
        qa = fx_quat_from_axis_angle(fx_vec3_make(d, e, f), a);
        qb = fx_quat_from_axis_angle(fx_vec3_make(e, f, d), b);
        mixq(qa); mixq(fx_quat_mul(qa, qb)); mixq(fx_quat_slerp(qa, qb, d & 0xFFFF));
        mixq(fx_quat_nlerp(qa, qb, e & 0xFFFF)); mixv3(fx_quat_rotate_vec3(qa, fx_vec3_make(a, b, c)));
        fx_quat_to_mat4(&m, qb); mixm(&m);
    }
    return h;
}
SRC

cat > "$TMP/host_main.c" <<'SRC'
#include <stdio.h>
#include <stdint.h>
uint32_t maths_hash(int n);
int main(void) { printf("%08lx\n", (unsigned long)maths_hash(3000)); return 0; }
SRC

cat > "$TMP/m0_main.c" <<'SRC'
/* Bare-metal micro:bit (nRF51, Cortex-M0) program: vector table, semihosting output. */
#include <stdint.h>
#include "fixel/fixel.h"
uint32_t maths_hash(int n);
static int semi(int op, const void *arg)
{
    register int r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xab" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}
static void put(const char *s) { semi(4, s); }
static void put_line(const char *name, uint32_t v, int hex)
{
    char b[80], d[12];
    int n = 0, k = 0, i;
    while (*name) b[n++] = *name++;
    b[n++] = ' ';
    do { d[k++] = "0123456789abcdef"[hex ? v % 16 : v % 10]; v = hex ? v / 16 : v / 10; } while (v || (hex && k < 8));
    for (i = k - 1; i >= 0; i--) b[n++] = d[i];
    b[n++] = '\n';
    b[n] = 0;
    put(b);
}
#define SYST_CSR (*(volatile uint32_t *)0xE000E010)
#define SYST_RVR (*(volatile uint32_t *)0xE000E014)
#define SYST_CVR (*(volatile uint32_t *)0xE000E018)
volatile fx32 sink;
volatile fx32 seed;
__attribute__((noinline)) void nop100(void) { __asm__ volatile(".rept 100\n nop\n .endr"); }
#define REPS 32
#define TIME(label, stmt) do { uint32_t best = 0xFFFFFFFFu; int rep, i; \
        for (rep = 0; rep < 3; rep++) { uint32_t t0, t1; SYST_CVR = 0; t0 = SYST_CVR; \
            for (i = 0; i < REPS; i++) { fx32 x = seed + i * 40503; (void)x; stmt; } \
            t1 = SYST_CVR; if (((t0 - t1) & 0xFFFFFF) < best) best = (t0 - t1) & 0xFFFFFF; } \
        put_line(label, best > base ? (best - base) / REPS : 0, 0); } while (0)
static void timings(void)
{
    uint32_t base;
    fx_mat4 m, p;
    fx_vec4 v = fx_vec4_make(FX_INT(3), FX_INT(-2), FX_INT(5), FX_ONE);
    fx_quat qa = fx_quat_from_axis_angle(fx_vec3_make(FX_ONE, 0, 0), FX_ONE);
    fx_quat qb = fx_quat_from_axis_angle(fx_vec3_make(0, FX_ONE, 0), FX_ONE);
    seed = 0x2345678;
    SYST_RVR = 0xFFFFFF;
    SYST_CSR = 5;
    {   /* the bare loop: subtracted from every figure below */
        uint32_t t0, t1;
        int i;
        SYST_CVR = 0;
        t0 = SYST_CVR;
        for (i = 0; i < REPS; i++)
            sink = seed + i * 40503;
        t1 = SYST_CVR;
        base = (t0 - t1) & 0xFFFFFF;
    }
    TIME("calibration:100_nops(~100)", nop100());
    fx_mat4_rotate(&m, FX_Q(7, 10), fx_vec3_make(FX_ONE, FX_INT(2), FX_INT(3)));
    fx_mat4_perspective(&p, FX_ONE, FX_ONE, FX_Q(1, 10), FX_INT(100));
    fx_mat4_mul(&m, &p, &m);
    TIME("fx_mul", sink = fx_mul(x, 0x12345));
    TIME("fx_mul_fast", sink = fx_mul_fast(x, 0x12345));
    TIME("fx_div", sink = fx_div(0x12345, x));
    TIME("fx_recip", sink = fx_recip(x));
    TIME("fx_sqrt", sink = fx_sqrt(x));
    TIME("fx_rsqrt", sink = fx_rsqrt(x));
    TIME("fx_sin", sink = fx_sin(x));
    TIME("fx_atan2", sink = fx_atan2(x, 0x12345));
    TIME("fx_vec3_normalize", sink = fx_vec3_normalize(fx_vec3_make(x, 0x1234, 0x5678)).x);
    TIME("fx_mat4_mul_vec4", sink = fx_mat4_mul_vec4(&m, v).x);
    TIME("fx_mat4_mul_vec4_fast", sink = fx_mat4_mul_vec4_fast(&m, v).x);
    TIME("fx_perspective_divide", sink = fx_perspective_divide(fx_vec4_make(x, 0x5678, 0x9abc, 0x34567)).x);
    TIME("fx_mat4_mul", (fx_mat4_mul(&p, &m, &m), sink = p.m[0]));
    TIME("fx_mat4_inverse", (fx_mat4_inverse(&p, &m), sink = p.m[0]));
    TIME("fx_quat_slerp", sink = fx_quat_slerp(qa, qb, x & 0xFFFF).x);
}
void reset(void)
{
    put_line("hash", maths_hash(3000), 1);
    timings();
    semi(0x18, (void *)0x20026);   /* SYS_EXIT, ADP_Stopped_ApplicationExit */
    for (;;) ;
}
__attribute__((section(".vectors"), used)) const void *const vectors[16] = {(void *)0x20004000, (void *)reset};
SRC

cat > "$TMP/microbit.ld" <<'SRC'
MEMORY { FLASH (rx) : ORIGIN = 0, LENGTH = 256K  RAM (rwx) : ORIGIN = 0x20000000, LENGTH = 16K }
SECTIONS {
  .text : { KEEP(*(.vectors)) *(.text*) *(.rodata*) } > FLASH
  .data : { *(.data*) } > RAM AT > FLASH
  .bss : { *(.bss*) *(COMMON) } > RAM
}
SRC

INC=-Ifirmware/core/include
gcc -O2 -std=c99 $INC "$TMP/maths_hash.c" "$TMP/host_main.c" "$LIB_HOST" -o "$TMP/host" ||
    { echo "FAIL: host build"; exit 1; }
host_hash=$("$TMP/host")
M0FLAGS="-mcpu=cortex-m0plus -mthumb -mfloat-abi=soft -O2 -ffunction-sections -fdata-sections"
# .data is not copied at reset (there is no startup code), so the program keeps none:
# its globals are initialised by the code that uses them or live in .rodata.
${P}gcc $M0FLAGS -std=gnu99 $INC -nostartfiles -T "$TMP/microbit.ld" -Wl,--gc-sections \
    "$TMP/maths_hash.c" "$TMP/m0_main.c" "$LIB_M0" -lgcc -o "$TMP/m0.elf" ||
    { echo "FAIL: M0 build"; exit 1; }
if ${P}objdump -h "$TMP/m0.elf" | awk '$2 == ".data" && $3 != "00000000" {found = 1} END {exit !found}'; then
    echo "FAIL: the M0 program has initialised .data, which this startup does not copy"
    exit 1
fi
out=$(timeout 120 qemu-system-arm -M microbit -nographic -semihosting -icount shift=6 -kernel "$TMP/m0.elf" 2>&1)
m0_hash=$(echo "$out" | awk '$1 == "hash" {print $2}')
echo "host (x86-64) hash: $host_hash"
echo "Cortex-M0 (QEMU micro:bit) hash: ${m0_hash:-none}"
echo "instructions per call on ARMv6-M (QEMU -icount; the calibration line should read ~100):"
echo "$out" | grep -v '^hash' | sed 's/^/    /'
if [ -z "$m0_hash" ] || [ "$m0_hash" != "$host_hash" ]; then
    echo "FAIL: the Cortex-M0 results differ from the host's (or the program did not run)"
    echo "$out" | head -20
    exit 1
fi
echo "PASS: bit-identical results on host and Cortex-M0"
