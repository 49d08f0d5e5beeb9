/*
 * fx_math.h — fixel's fixed-point scalar maths. C99, integer only.
 *
 * fx32 is a signed Q16.16 number: value = raw / 65536, range [-32768, 32768).
 * Every function states its worst-case error over its whole domain, in units of
 * one LSB (2^-16), measured against the exact result for the exact fx32 inputs;
 * tests/unit/test_math.cpp asserts those bounds against GLM/libm (binary64 / x87 extended)
 * on random and edge-case inputs and prints the worst error it saw.
 *
 * Functions that can overflow saturate to FX32_MAX / FX32_MIN instead of wrapping;
 * the ones named _fast do not check and are only for operands known to be in range.
 * Rounding is to nearest everywhere unless a comment says otherwise.
 */
#ifndef FIXEL_FX_MATH_H
#define FIXEL_FX_MATH_H

#include <stdint.h>
#include "fixel/fx_config.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t fx32;

#define FX_SHIFT 16
#define FX_ONE ((fx32)0x10000)
#define FX_HALF ((fx32)0x8000)
#define FX32_MAX ((fx32)INT32_MAX)
#define FX32_MIN ((fx32)INT32_MIN)
/* Q16.16 constants, rounded to nearest. */
#define FX_PI ((fx32)205887)       /* 3.14159265... */
#define FX_TWO_PI ((fx32)411775)
#define FX_HALF_PI ((fx32)102944)

/* Conversions. FX_INT(3) == 3.0; FX_Q(num, den) builds a constant num/den at compile time. */
#define FX_INT(i) ((fx32)((int32_t)(i) * 65536))
#define FX_Q(num, den) ((fx32)(((int64_t)(num) * 65536 + ((den) / 2)) / (den)))
#define FX_TO_INT_FLOOR(x) ((int32_t)((x) >> FX_SHIFT))

/* Clamp a 64-bit intermediate to the fx32 range. */
static inline fx32 fx_sat64(int64_t v)
{
    return v > INT32_MAX ? FX32_MAX : (v < INT32_MIN ? FX32_MIN : (fx32)v);
}

/* Saturating add and subtract. Exact when the result is in range. */
static inline fx32 fx_add(fx32 a, fx32 b) { return fx_sat64((int64_t)a + b); }
static inline fx32 fx_sub(fx32 a, fx32 b) { return fx_sat64((int64_t)a - b); }

/* Exact 64-bit products of 32-bit operands. ARMv6-M (Cortex-M0/M0+) has only a
 * 32x32->32 multiply and the compiler would call the general 64x64 library multiply;
 * building the product from 16-bit halves inline is about twice as fast there.
 * Elsewhere the compiler's widening multiply (SMULL/UMULL, IMUL) is used. */
#if FX_MUL_HALVES   /* fixel/fx_config.h */
/* The words are formed with 32-bit operations only (carries by comparison): gcc keeps
 * 64-bit temporaries on the stack on ARMv6-M. */
static inline uint64_t fx__umul64_halves(uint32_t a, uint32_t b)
{
    uint32_t al = a & 0xFFFFu, ah = a >> 16, bl = b & 0xFFFFu, bh = b >> 16;
    uint32_t ll = al * bl, lh = al * bh, hl = ah * bl, hh = ah * bh;
    uint32_t mid = lh + hl;                        /* may wrap: 2^32 is 2^16 of hi */
    uint32_t lo = ll + (mid << 16);
    uint32_t hi = hh + (mid >> 16) + (mid < lh ? 0x10000u : 0u) + (lo < ll);
    return ((uint64_t)hi << 32) | lo;
}
/* The same, out of line in src/math/fx_math.c: where the code is built for size (-Os) the
 * compiler would otherwise keep a copy of each in every file that uses them. */
uint64_t fx__umul64_shared(uint32_t a, uint32_t b);
int64_t fx__mul64_shared(int32_t a, int32_t b);
#if FX_OPT_SIZE
static inline uint64_t fx_umul64(uint32_t a, uint32_t b) { return fx__umul64_shared(a, b); }
#else
static inline uint64_t fx_umul64(uint32_t a, uint32_t b) { return fx__umul64_halves(a, b); }
#endif
static FX_INLINE int64_t fx__mul64_halves(int32_t a, int32_t b)
{
    uint64_t p = fx_umul64((uint32_t)a, (uint32_t)b);
    /* two's complement: the unsigned product less b 2^32 when a < 0, a 2^32 when b < 0 */
    uint32_t hi = (uint32_t)(p >> 32) - (a < 0 ? (uint32_t)b : 0u) - (b < 0 ? (uint32_t)a : 0u);
    return (int64_t)(((uint64_t)hi << 32) | (uint32_t)p);
}
#if FX_OPT_SIZE
static inline int64_t fx_mul64(int32_t a, int32_t b) { return fx__mul64_shared(a, b); }
#else
static inline int64_t fx_mul64(int32_t a, int32_t b) { return fx__mul64_halves(a, b); }
#endif
#else
static inline uint64_t fx_umul64(uint32_t a, uint32_t b) { return (uint64_t)a * b; }
static inline int64_t fx_mul64(int32_t a, int32_t b) { return (int64_t)a * b; }
#endif

/* a*b rounded to nearest (halves up), NOT saturating: the caller guarantees |a*b| < 32768.
 * Error <= 0.5 LSB. Inlined for per-vertex code; fx_mul is the checked version. */
static inline fx32 fx_mul_fast(fx32 a, fx32 b)
{
#if FX_MUL_HALVES
    /* 32-bit only: a*b/2^16 = ah*bh*2^16 + ah*bl + al*bh + al*bl/2^16, summed mod 2^32
     * (unsigned, so no overflow is undefined); the same bits as below when in range. */
    int32_t ah = a >> 16, bh = b >> 16;
    uint32_t al = (uint32_t)a & 0xFFFFu, bl = (uint32_t)b & 0xFFFFu;
    uint32_t r = ((uint32_t)(ah * bh) << 16) + (uint32_t)(ah * (int32_t)bl) +
                 (uint32_t)((int32_t)al * bh) + ((al * bl + 0x8000u) >> 16);
    return (fx32)r;
#else
    return (fx32)((fx_mul64(a, b) + 0x8000) >> FX_SHIFT);
#endif
}

/* Implemented in src/fx_math.c. Bounds below are over the whole fx32 domain. */
fx32 fx_mul(fx32 a, fx32 b);   /* a*b rounded to nearest, saturating; error <= 0.5 LSB */
/* fx_div and fx_recip use no divide instruction and no 64-bit divide (a 256-entry
 * reciprocal table, two Newton steps, then an exact integer correction), so they are
 * cheap per vertex on cores without a divider (Cortex-M0+) and still exactly rounded. */
fx32 fx_div(fx32 a, fx32 b);   /* a/b rounded (halves away from 0), saturating; b == 0 gives
                                  +-MAX by the sign of a (0/0: MAX); error <= 0.5 LSB */
fx32 fx_recip(fx32 a);         /* 1/a == fx_div(FX_ONE, a); a == 0 gives MAX; <= 0.5 LSB */
/* Several divisions by the same b (the perspective divide: x/w, y/w, z/w): prepare the
 * reciprocal once; fx_div_prepared(a, &rc) == fx_div(a, b) bit for bit, and cheaper. */
typedef struct fx_recip_t {
    uint32_t ub, r;   /* |b| and its Q30 reciprocal mantissa */
    int s, neg;       /* normalising shift, sign of b */
} fx_recip_t;
void fx_recip_prepare(fx32 b, fx_recip_t *rc);
fx32 fx_div_prepared(fx32 a, const fx_recip_t *rc);
/* fx_sqrt and fx_rsqrt: an inverse square root seed (96-byte table), three Newton steps,
 * then an exact integer correction; no divide. */
fx32 fx_sqrt(fx32 a);          /* sqrt(a), a >= 0 (negative gives 0); <= 0.5 LSB */
fx32 fx_rsqrt(fx32 a);         /* 1/sqrt(a), a > 0 (a <= 0 gives MAX); <= 0.5 LSB */
/* Sine and cosine of any fx32 angle in radians (reduced exactly mod 2*pi):
 * a 65-entry quarter-wave table (260 bytes) with a third-order Taylor step; <= 0.51 LSB. */
fx32 fx_sin(fx32 radians);
fx32 fx_cos(fx32 radians);
void fx_sincos(fx32 radians, fx32 *s, fx32 *c);   /* same bound as fx_sin / fx_cos */
/* atan2 by a 30-step CORDIC; radians in [-pi, pi] (-pi only when the exact value is
 * within half an LSB of it); atan2(0, 0) == 0; <= 0.51 LSB. */
fx32 fx_atan2(fx32 y, fx32 x);
fx32 fx_acos(fx32 x);          /* radians in [0, pi], x clamped to [-1, 1]; <= 0.51 LSB */
fx32 fx_asin(fx32 x);          /* radians in [-pi/2, pi/2], x clamped to [-1, 1]; <= 0.51 LSB */
/* a + (b - a) * t, rounded, saturating; t is not clamped; error <= 0.5 LSB. */
fx32 fx_lerp(fx32 a, fx32 b, fx32 t);

#ifdef __cplusplus
}
#endif

#endif
