/*
 * fx_arith.h — the integer primitives the vertex stage, the triangle set-up and the span
 * loops share (not public API).
 *
 * Each is an exact function of its inputs, so every core gives the same bits; only the
 * implementation follows the architecture (fixel/fx_config.h). On ARMv6-M a 32 x 32 -> 64
 * product is four 16 x 16 multiplies inline (gcc would call __aeabi_lmul), a 64-bit shift
 * is composed of 32-bit ones (gcc would call __aeabi_llsr), and the
 * reciprocal is a 256-entry table refined by Newton steps and corrected to the exact
 * floor, where x86-64 uses one divide instruction.
 */
#ifndef FIXEL_FX_ARITH_H
#define FIXEL_FX_ARITH_H

#include <stddef.h>
#include <stdint.h>

#include "fixel/fx_config.h"
#include "fixel/fx_math.h"

#if FX_ARCH_ARMV6M && FX_CONFIG_FAST_PATHS
/* Leading zeros of the top byte (fx_arith.c): ARMv6-M has no CLZ, and libgcc's
 * __clzsi2 is a call. (A fast form: without it, a nibble's from a constant.) */
extern const uint8_t fx__clz8[256];
#endif

/* Leading zeros of x != 0. */
static FX_INLINE int fx__clz32(uint32_t x)
{
#if FX_ARCH_ARMV6M
    int n = 0;
    if (x < 0x10000u)
        n = 16, x <<= 16;
    if (x < 0x1000000u)
        n += 8, x <<= 8;
#if FX_CONFIG_FAST_PATHS
    return n + fx__clz8[x >> 24];
#else
    if (x < 0x10000000u)
        n += 4, x <<= 4;
    /* the top nibble t (1..15) has 3, 2, 2, 1 x 4, 0 x 8 leading zeros: 2 bits each at 2t */
    return n + (int)((0x55ACu >> ((x >> 28) << 1)) & 3u);
#endif
#elif FX_HAVE_BUILTIN_CLZ
    return __builtin_clz(x);
#else
    int n = 0;
    while (!(x & 0x80000000u))
        x <<= 1, n++;
    return n;
#endif
}

/* a * b, exact: fx_umul64 / fx_mul64 of fixel/fx_math.h (16-bit halves on ARMv6-M). */
static FX_INLINE uint64_t fx__umul(uint32_t a, uint32_t b)
{
    return fx_umul64(a, b);
}
static FX_INLINE int64_t fx__smul(int32_t a, int32_t b)
{
    return fx_mul64(a, b);
}

#if FX_MUL_HALVES
/* a b - c d exactly for |b|, |d| <= 2^14 and any a, c: from the 16-bit halves of a and c,
 * four 32 x 32 -> 32 products (a 64-bit product costs four multiplies and the sign
 * corrections here). The high part (a >> 16) b - (c >> 16) d is below 2^30 in magnitude,
 * the low part (a & 0xFFFF) b - (c & 0xFFFF) d below 2^31; the sum is composed in 32-bit
 * halves (no 64-bit shift helper). */
static FX_SPEED_INLINE int64_t fx__cross14(int32_t a, int32_t b, int32_t c, int32_t d)
{
    const int32_t hi = (a >> 16) * b - (c >> 16) * d;
    const int32_t lo = (int32_t)(a & 0xFFFF) * b - (int32_t)(c & 0xFFFF) * d;
    const uint32_t rl = ((uint32_t)hi << 16) + (uint32_t)lo;
    const uint32_t rh = (uint32_t)(hi >> 16) + (uint32_t)(lo >> 31) + (rl < ((uint32_t)hi << 16));
    return (int64_t)(((uint64_t)rh << 32) | rl);
}
#endif

/* The high word of a * b (unsigned). */
static FX_INLINE uint32_t fx__umulhi(uint32_t a, uint32_t b)
{
    return (uint32_t)(fx__umul(a, b) >> 32);
}

/* v >> s for 0 <= s <= 63, v unsigned: composed of 32-bit shifts (no helper on ARMv6-M). */
static FX_INLINE uint64_t fx__shr64(uint64_t v, int s)
{
#if FX_MUL_HALVES
    uint32_t hi = (uint32_t)(v >> 32), lo = (uint32_t)v;
    if (s >= 32)
        return hi >> (s - 32);
    if (s == 0)
        return v;
    return ((uint64_t)(hi >> s) << 32) | ((lo >> s) | (hi << (32 - s)));
#else
    return v >> s;
#endif
}

/* The low 32 bits of v >> s, 0 <= s <= 63 (a narrowing shift, the common case). */
static FX_INLINE uint32_t fx__shr64_lo(uint64_t v, int s)
{
#if FX_MUL_HALVES
    uint32_t hi = (uint32_t)(v >> 32), lo = (uint32_t)v;
    if (s >= 32)
        return hi >> (s - 32);
    if (s == 0)
        return lo;
    return (lo >> s) | (hi << (32 - s));
#else
    return (uint32_t)(v >> s);
#endif
}

/* v / 2^s rounded to nearest (halves up), 1 <= s <= 64, v unsigned: the floor plus the
 * bit below the cut, in 32-bit pieces where the core is 32-bit (no carry out of 64 bits). */
static FX_INLINE uint64_t fx__shr64_round(uint64_t v, int s)
{
#if UINTPTR_MAX > 0xFFFFFFFFu && !FX_MUL_HALVES /* (a host test runs the 32-bit form) */
    return s == 64 ? v >> 63 : (v >> s) + ((v >> (s - 1)) & 1u);
#else
    const uint32_t hi = (uint32_t)(v >> 32), lo = (uint32_t)v;
    if (s >= 32) {
        const uint32_t r = s == 64 ? 0u : hi >> (s - 32);
        return (uint64_t)r + (s == 32 ? lo >> 31 : (hi >> (s - 33)) & 1u);
    } else {
        const uint32_t bit = (lo >> (s - 1)) & 1u;
        const uint32_t rlo = ((lo >> s) | (hi << (32 - s))) + bit;
        return ((uint64_t)((hi >> s) + (rlo < bit)) << 32) | rlo;
    }
#endif
}

/* v >> s for a signed v, 0 <= s <= 63 (arithmetic: floor), composed of 32-bit shifts on
 * ARMv6-M (gcc would call __aeabi_lasr). */
static FX_INLINE int64_t fx__sar64(int64_t v, int s)
{
#if FX_MUL_HALVES
    const int32_t hi = (int32_t)(v >> 32); /* a constant shift: inline */
    const uint32_t lo = (uint32_t)v;
    if (s >= 32)
        return (int64_t)(hi >> (s - 32));
    if (s == 0)
        return v;
    return (int64_t)(((uint64_t)(uint32_t)(hi >> s) << 32) | ((lo >> s) | ((uint32_t)hi << (32 - s))));
#else
    return v >> s;
#endif
}

/* v / 2^s rounded to nearest (halves up), 1 <= s <= 62. */
static FX_INLINE int64_t fx__round_shift64(int64_t v, int s)
{
#if FX_MUL_HALVES
    /* the half 2^(s - 1) from a 32-bit shift (a variable 64-bit one is a libgcc call) */
    const uint64_t half = s <= 32 ? (uint64_t)(1u << (s - 1)) : (uint64_t)(1u << (s - 33)) << 32;
    return fx__sar64((int64_t)((uint64_t)v + half), s);
#else
    return fx__sar64(v + ((int64_t)1 << (s - 1)), s);
#endif
}

/* The low 32 bits of fx__round_shift64(v, s) for 1 <= s <= 31 (a narrowing rounding shift):
 * only the low word of the sum and s bits of its high word are needed, so no 64-bit shift. */
static FX_INLINE uint32_t fx__round_shift64_lo(int64_t v, int s)
{
#if UINTPTR_MAX > 0xFFFFFFFFu && !FX_MUL_HALVES
    return (uint32_t)((v + ((int64_t)1 << (s - 1))) >> s);
#else
    const uint64_t u = (uint64_t)v + (uint32_t)(1u << (s - 1));
    return ((uint32_t)u >> s) | ((uint32_t)(u >> 32) << (32 - s));
#endif
}

/* The reciprocal of a normalised d in [2^31, 2^32): min(floor(2^63 / d), 2^32 - 1), which
 * lies in (2^31, 2^32). Exact on every core. */
#if FX_HAVE_DIV64
static FX_INLINE uint32_t fx__recip32(uint32_t d)
{
    uint64_t r = ((uint64_t)1 << 63) / d;
    return r > 0xFFFFFFFFu ? 0xFFFFFFFFu : (uint32_t)r;
}
#else
uint32_t fx__recip32(uint32_t d);
#endif

/* floor(n / d) for d != 0, and the remainder in *rem (when not NULL): exact on every core.
 * One divide instruction where the core has a 64-bit one; elsewhere fx_arith.c's
 * shift-subtract loops in 32-bit words, since libgcc's __aeabi_uldivmod / __aeabi_ldivmod
 * would link 0.9-1.2 KB of Cortex-M flash for the core's few 64-bit divides, all off the
 * pixel path (the w-buffer scale, a clip parameter, an edge far outside the frame, a
 * matrix inverse or projection). 13-15 instructions a quotient bit on ARMv6-M.
 * fx__udiv64_32 for a 32-bit divisor (the common case, a smaller function of its own). */
#if FX_HAVE_DIV64
static FX_INLINE uint64_t fx__udiv64_32(uint64_t n, uint32_t d, uint32_t *rem)
{
    if (rem)
        *rem = (uint32_t)(n % d);
    return n / d;
}
static FX_INLINE uint64_t fx__udiv64(uint64_t n, uint64_t d, uint64_t *rem)
{
    if (rem)
        *rem = n % d;
    return n / d;
}
#else
uint64_t fx__udiv64_32(uint64_t n, uint32_t d, uint32_t *rem);
uint64_t fx__udiv64(uint64_t n, uint64_t d, uint64_t *rem);
#endif

/* floor(n / d) for d > 0 and |n| < 2^63, with *rem = n - d floor(n / d) in [0, d). */
static FX_INLINE int64_t fx__sdiv64_floor(int64_t n, uint32_t d, uint32_t *rem)
{
    const int neg = n < 0;
    uint32_t r;
    const uint64_t q = fx__udiv64_32(neg ? 0u - (uint64_t)n : (uint64_t)n, d, &r);
    if (!neg) {
        *rem = r;
        return (int64_t)q;
    }
    *rem = r ? d - r : 0u;
    return -(int64_t)q - (r != 0);
}

/* fx__recip32(d) for 2^31 < d < 2^32, floor(2^63 / d), from two 32-bit divides: long
 * division of 2^63 in base 2^16 by d's two digits (Knuth's algorithm D, as Hacker's
 * Delight's divlu: each quotient digit estimated from d's top digit and corrected at most
 * twice). Exact; for cores with a 32-bit divide but no 64-bit one, where it is shorter
 * than fx__recip32's table and Newton steps. */
static FX_INLINE uint32_t fx__recip32_div32(uint32_t d)
{
    const uint32_t v1 = d >> 16, v0 = d & 0xFFFFu; /* v1 >= 2^15 */
    uint32_t q1 = 0x80000000u / v1, rhat = 0x80000000u - q1 * v1, u21, q0;
    while (q1 >= 65536u || q1 * v0 > (rhat << 16)) { /* 2^63's digits below 2^31 2^32 are 0 */
        q1--;
        rhat += v1;
        if (rhat >= 65536u)
            break;
    }
    u21 = 0u - q1 * d; /* 2^47 - q1 d, below d (2^47 = 0 modulo 2^32) */
    q0 = u21 / v1;
    rhat = u21 - q0 * v1;
    while (q0 >= 65536u || q0 * v0 > (rhat << 16)) {
        q0--;
        rhat += v1;
        if (rhat >= 65536u)
            break;
    }
    return (q1 << 16) + q0;
}

/* A reciprocal for 1 <= v < 2^32 in floating form: 1 / v = r * 2^(s - 63), with r =
 * fx__recip32(v << s) and s = fx__clz32(v) (0..31). */
static FX_INLINE uint32_t fx__recip_norm(uint32_t v, int *s)
{
    int n = fx__clz32(v);
    *s = n;
    return fx__recip32(v << n);
}

/* The reciprocals' first guesses come from a table of 256 (fx_arith.c) wherever the
 * perspective divides (fx__recip16, whose bits follow its guess) or the fast forms are in;
 * otherwise (the minimal configuration) from a line and two more Newton steps, 512 bytes
 * less. Both lie within the bounds the exact reciprocals' later steps rely on, so those give
 * the same bits either way (tests/unit/test_arith.cpp checks every dh). */
#if FX_CONFIG_FAST_PATHS || FX_CONFIG_PERSPECTIVE || FX_CONFIG_TEXTURE
#define FX__RECIP_TABLE 1
extern const uint16_t fx__recip_table[256];
#else
#define FX__RECIP_TABLE 0
#endif

/* 2^32 / dh to about 16 bits for 2^15 <= dh < 2^16 (the top half of a normalised d): y in
 * [2^16, 2^17), always below the quotient: 2^32 - dh y in (0, 2^16.1) (every dh checked).
 * The table's 9-bit guess or the line 2^32 (48 - 32 x) / 17 (x = dh / 2^16, 4 bits) and
 * two steps at coarser scales, then one Newton step y + y (2^32 - dh y) / 2^32 in 16 x
 * 16-bit products. */
static FX_INLINE uint32_t fx__recip_est16(uint32_t dh)
{
    uint32_t y;
    int32_t e;
#if FX__RECIP_TABLE
    y = (uint32_t)fx__recip_table[(dh >> 7) & 0xFFu] + 65536u;
#else
    y = 185043u - ((dh * 30840u) >> 14);
    e = (int32_t)(0u - dh * y);                              /* |e| < 2^28 */
    y += (uint32_t)(((int32_t)(y >> 1) * (e >> 16)) >> 15);  /* 8 bits */
    e = (int32_t)(0u - dh * y);                              /* |e| < 2^24 */
    y += (uint32_t)(((int32_t)(y >> 1) * (e >> 10)) >> 21);
#endif
    e = (int32_t)(0u - dh * y);                              /* |e| < 2^22.2 */
    return y + (uint32_t)(((int32_t)(y >> 1) * (e >> 8)) >> 23);
}

/* floor(a * b / 2^32) for a signed, b unsigned: the high word of the exact product. On
 * ARMv6-M four 16 x 16 multiplies with the carries of the low half (no 64-bit temporary). */
static FX_INLINE int32_t fx__mulhi_su(int32_t a, uint32_t b)
{
#if FX_MUL_HALVES
    const int32_t ah = a >> 16;
    const uint32_t al = (uint32_t)a & 0xFFFFu, bh = b >> 16, bl = b & 0xFFFFu;
    const uint32_t mid = al * bh + ((al * bl) >> 16);              /* < 2^32 */
    const int32_t hl = ah * (int32_t)bl + (int32_t)(mid & 0xFFFFu); /* |.| < 2^31 */
    return ah * (int32_t)bh + (int32_t)(mid >> 16) + (hl >> 16);
#else
    return (int32_t)(((int64_t)a * (int64_t)b) >> 32);
#endif
}

/* The vertex stage's reciprocal, for 1 <= w < 2^31: with s = clz(w) - 3 (-2 .. 28),
 *   y = floor(2^(57 - s) / w),   so 1 / w ~ y 2^(s - 57), y in [2^28, 2^29] (2^29: w = 2^k).
 * Exact on every core: a 64-bit divide where there is one; else, for w < 2^29 (s >= 0), a
 * 16-bit reciprocal of the top of w (the table and a Newton step, or a 32-bit divide),
 * one step on the exact remainder (32-bit products: 2^57 = 0 mod 2^32), and the exact
 * correction (the estimate is within -2 .. +1 of the floor); fx__recip32 for w >= 2^29. */
static FX_INLINE uint32_t fx__recip29(uint32_t w, int *s)
{
    const int n = fx__clz32(w) - 3;
    *s = n;
#if FX_HAVE_DIV64
    return (uint32_t)(((uint64_t)1 << (57 - n)) / w);
#else
    if (n < 0) /* floor(floor(2^(60-s) / w) / 8); fx__recip32 clamps 2^32 (w = 2^k) */
        return (w & (w - 1u)) ? fx__recip32(w << (n + 3)) >> 3 : 1u << 29;
    {
        const uint32_t wn = w << n;            /* 2^28 .. 2^29 - 1 */
        uint32_t y;
        int32_t rem;
#if FX_HAVE_DIV32
        y = 0xFFFFFFFFu / (wn >> 13);          /* ~ 2^32 / dh = 2^45 / wn (dh = wn >> 13) */
#else
        y = fx__recip_est16(wn >> 13);
#endif
        rem = (int32_t)(0u - wn * y);          /* 2^45 - wn y, |.| < 4 wn */
        y = (y << 12) + (uint32_t)(((rem >> 16) * (int32_t)(y >> 1) + 16384) >> 16);
        rem = (int32_t)(0u - wn * y);          /* 2^57 - wn y, in [-2 wn, 3 wn) */
        while (rem < 0) {
            y--;
            rem += (int32_t)wn;
        }
        while (rem >= (int32_t)wn) {
            y++;
            rem -= (int32_t)wn;
        }
        return y;
    }
#endif
}

/* a * m for m <= 2^16: two 32 x 32 -> 32 multiplies of 16-bit halves (exact). */
static FX_INLINE uint64_t fx__umul16(uint32_t a, uint32_t m)
{
#if FX_MUL_HALVES
    const uint32_t h = (a >> 16) * m, l = (a & 0xFFFFu) * m; /* each < 2^32 */
    const uint32_t lo = l + (h << 16);
    return ((uint64_t)((h >> 16) + (lo < l)) << 32) | lo;
#else
    return (uint64_t)a * m;
#endif
}

/* A reciprocal of q >= 1 to about 2^-16 (relative): 1/q ~ m 2^(s - 47) with m in
 * [2^15, 2^16] — fx__recip_est16 on the top 16 bits (the table and one Newton step, 16 x
 * 16-bit products only), the same computation on every core (no divide instruction: every
 * core agrees). The perspective divides use it: a chunk's values need no more
 * (fx_span_body.h). */
static FX_INLINE uint32_t fx__recip16(uint32_t q, int *s)
{
    const int n = fx__clz32(q);
    const uint32_t y = fx__recip_est16((q << n) >> 16);
    *s = n;
    return (y + 1) >> 1;
}

/* P 2^30 / q / 2^k rounded, from fx__recip16 (m, s): P m 2^(s - 17 - k), modulo 2^32
 * (0 <= k <= 28). */
static FX_INLINE uint32_t fx__div16_k(uint32_t P, uint32_t m, int s, int k)
{
    const int sh = 17 + k - s;
    uint64_t p;
#if FX_MUL_HALVES
    if (sh >= 17) {
        /* the common case in 32 bits: t = floor(P m / 2^16) exactly (each half product and
         * the sum < 2^32, m <= 2^16), and the bit below the cut lies in t */
        const uint32_t t = (P >> 16) * m + (((P & 0xFFFFu) * m) >> 16);
        return (t >> (sh - 16)) + ((t >> (sh - 17)) & 1u);
    }
#else
    if (sh >= 17 && sh <= 32) {
        /* the common case with a 32 x 32 -> 64 multiply: P (m 2^(32 - sh)) (m 2^(32 - sh)
         * <= 2^31) has the quotient in its high word and the bit below the cut on top of its
         * low word, with no 64-bit shift */
        const uint64_t w = (uint64_t)P * (m << (32 - sh));
        return (uint32_t)(w >> 32) + ((uint32_t)w >> 31);
    }
#endif
    p = fx__umul16(P, m);
    if (sh <= 0)
        return (uint32_t)p << -sh;
    return (uint32_t)fx__shr64_round(p, sh);
}
/* fx__div16_k of a signed P: the magnitude's quotient with P's sign (rounded half away
 * from zero), modulo 2^32. On 64-bit cores in one signed product: (P m 2^(32 - sh) + 2^31
 * - [P < 0]) >> 32 is that quotient (the -1 turns round-half-up into half-away for
 * negative P, as fx__grad_rnd); the 32-bit cores keep the magnitude's form, which their
 * registers prefer (measured). */
static FX_INLINE uint32_t fx__div16_ks(uint32_t P, uint32_t m, int s, int k)
{
    const int neg = (int32_t)P < 0;
    uint32_t q;
#if UINTPTR_MAX > 0xFFFFFFFFu && !FX_MUL_HALVES
    const int sh = 17 + k - s;
    if (sh >= 17 && sh <= 32) {
        const int64_t w = (int64_t)(int32_t)P * (int64_t)(m << (32 - sh)) + (int64_t)(0x80000000u - (P >> 31));
        return (uint32_t)(w >> 32);
    }
#endif
    q = fx__div16_k(neg ? 0u - P : P, m, s, k);
    return neg ? 0u - q : q;
}

static FX_INLINE uint32_t fx__div16(uint32_t P, uint32_t m, int s)
{
    return fx__div16_k(P, m, s, 0);
}

/* P 2^30 / v from the reciprocal of v in floating form (fx__recip_norm: 1/v =
 * rn 2^(s - 63)), rounded to nearest, modulo 2^32 (the perspective divides, q = 2^30 wmin
 * / w): within 1/2 + X 2^-31 of the exact quotient X, so exact when X is an integer below
 * 2^30. */
static FX_INLINE uint32_t fx__div_recip(uint32_t P, uint32_t rn, int s)
{
    const int sh = 33 - s; /* 2 .. 33 */
    return (uint32_t)fx__shr64_round(fx__umul(P, rn), sh);
}
/* The same divided by 2^k more (0 <= k <= 28). */
static FX_INLINE uint32_t fx__div_recip_k(uint32_t P, uint32_t rn, int s, int k)
{
    const int sh = 33 - s + k;
    return (uint32_t)fx__shr64_round(fx__umul(P, rn), sh);
}

/* n / k truncated towards zero, for 1 <= k <= 16 and |n| < 2^31: a divide instruction,
 * or a multiply by floor(2^(31 + l) / k) + 1 (l = ceil(log2 k)), which is exact for
 * dividends below 2^31 (Granlund and Montgomery). */
static FX_INLINE int32_t fx__div_small(int32_t n, int k)
{
#if FX_HAVE_DIV32
    return n / k;
#else
    static const struct { uint32_t m; uint8_t s; } magic[17] = {
        {0, 0}, {2147483649u, 31}, {2147483649u, 32}, {2863311531u, 33},
        {2147483649u, 33}, {3435973837u, 34}, {2863311531u, 34}, {2454267027u, 34},
        {2147483649u, 34}, {3817748708u, 35}, {3435973837u, 35}, {3123612579u, 35},
        {2863311531u, 35}, {2643056798u, 35}, {2454267027u, 35}, {2290649225u, 35},
        {2147483649u, 35}};
    const uint32_t mag = n < 0 ? 0u - (uint32_t)n : (uint32_t)n;
    uint32_t q;
    if (k == 1)
        return n;
    /* s >= 32 from k = 2 on: the high word of the product, then the rest of the shift */
    q = fx__umulhi(mag, magic[k].m) >> (magic[k].s - 32);
    return n < 0 ? -(int32_t)q : (int32_t)q;
#endif
}

/* floor(n / d) for 0 <= n < 2^13 and 1 <= d < 2^13 from m = fx__recip31(d) (computed
 * once): n m / 2^31, exact since n (m - 2^31 / d) / 2^31 < 2^-18 < 1 / d. Where there is
 * no divide instruction this is a multiply instead of a libgcc call. */
static FX_INLINE uint32_t fx__recip31(uint32_t d)
{
    return 0x80000000u / d + 1u;
}
static FX_INLINE uint32_t fx__div_recip31(uint32_t n, uint32_t m)
{
    return fx__shr64_lo(fx__umul(n, m), 31);
}

/* floor(n / d) and ceil(n / 16) for d > 0, any sign of n. */
static FX_INLINE int32_t fx__floor_div32(int32_t n, int32_t d)
{
    int32_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
}
static FX_INLINE int64_t fx__floor_div64(int64_t n, int64_t d)
{
    int64_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
}
static FX_INLINE int32_t fx__ceil16(int32_t n)
{
    return (int32_t)((n + 15) >> 4);
}

#endif
