/*
 * fx_plane.h — the gradient maths of the triangle set-up (not public API): one normalised
 * reciprocal of the doubled area per triangle, then each gradient 16 n / area2 from one
 * 32 x 32 -> 64 product, with relative precision 2^-30 and the same bits on every core
 * (fx__recip32 is exact).
 */
#ifndef FIXEL_FX_PLANE_H
#define FIXEL_FX_PLANE_H

#include <stdint.h>

#include "math/fx_arith.h"


typedef struct fx_area_recip {
    uint32_t ra;  /* 2^63 / an, an = |area2| normalised to [2^31, 2^32) */
    int ea;       /* |area2| = an 2^ea (to 32 bits) */
    int negative; /* area2 < 0 */
} fx_area_recip;

static inline int fx__bitlen64(uint64_t v)
{
    const uint32_t hi = (uint32_t)(v >> 32), lo = (uint32_t)v;
#if FX_OPT_SIZE || !FX_CONFIG_FAST_PATHS
    const uint32_t top = hi ? hi : lo; /* one leading-zero count (a long one on ARMv6-M) */
    return top ? (hi ? 64 : 32) - fx__clz32(top) : 0;
#else
    return hi ? 64 - fx__clz32(hi) : lo ? 32 - fx__clz32(lo) : 0;
#endif
}

/* The top 32 bits of m > 0 with the leading one at bit 31: m = result 2^(bitlen - 32). */
static inline uint32_t fx__norm32(uint64_t m, int bl)
{
    return bl > 32 ? fx__shr64_lo(m, bl - 32) : (uint32_t)m << (32 - bl);
}

/* area2 != 0. */
static inline void fx__area_recip_init(fx_area_recip *r, int64_t area2)
{
    const uint64_t m = area2 < 0 ? 0u - (uint64_t)area2 : (uint64_t)area2;
    const int bl = fx__bitlen64(m);
    const uint32_t an = fx__norm32(m, bl);
    r->negative = area2 < 0;
    /* 2^63 / 2^31 = 2^32 does not fit: 2^31 with the exponent one less (still exact) */
    r->ea = an == 0x80000000u ? bl - 33 : bl - 32;
#if FX_HAVE_DIV32 && !FX_HAVE_DIV64
    r->ra = an == 0x80000000u ? 0x80000000u : fx__recip32_div32(an);
#else
    r->ra = an == 0x80000000u ? 0x80000000u : fx__recip32(an);
#endif
}

/* mant ra 2^-sh with the sign of neg into *g, rounded to nearest (so exact where the
 * gradient is, power-of-two areas included); 0 when its magnitude is 2^40 or more. */
static inline int fx__grad_finish(const fx_area_recip *r, uint32_t mant, int sh, int neg, int64_t *g)
{
    uint64_t mag;
    if (sh < 2)
        return 0;
    mag = sh >= 65 ? 0 : fx__shr64_round(fx__umul(mant, r->ra), sh);
    if (mag >= ((uint64_t)1 << 40))
        return 0;
    *g = neg != r->negative ? -(int64_t)mag : (int64_t)mag;
    return 1;
}

/* 16 n / area2 (per pixel, n in 1/16 px units times the attribute) into *g, within
 * 1/2 + 2^-29 |result|; returns 0 (and leaves *g) when |result| would be 2^40 or more
 * (a sliver). n is normalised to 32 bits first. */
static inline int fx__grad(const fx_area_recip *r, int64_t n, int64_t *g)
{
    uint64_t m;
    int bl;
    if (!n) {
        *g = 0;
        return 1;
    }
    m = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    bl = fx__bitlen64(m);
    return fx__grad_finish(r, fx__norm32(m, bl), 59 + r->ea - (bl - 32), n < 0, g);
}

/* The same for n = m 2^scale with a 32-bit m (0 <= scale <= 31): no normalisation, one
 * 32 x 32 -> 64 product (the planes of the 8-bit channels). */
static inline int fx__grad_scaled(const fx_area_recip *r, int32_t m, int scale, int64_t *g)
{
    if (!m) {
        *g = 0;
        return 1;
    }
    return fx__grad_finish(r, m < 0 ? 0u - (uint32_t)m : (uint32_t)m, 59 + r->ea - scale, m < 0, g);
}

/* fx__grad_scaled's gradient for a shift sh known to lie in [2, 31], from the cross product
 * with the area's sign folded in (n = m, or -m when r->negative; |n| < 2^31) and half =
 * 2^(sh - 1): the exact product n ra rounded half away from zero, which is the magnitude
 * rounded half up with the sign applied: (n ra + half - [n < 0]) >> sh. No sliver test
 * (the caller's). One multiply-accumulate on 32-bit cores, no branch. */
static FX_SPEED_INLINE int64_t fx__grad_rnd(int32_t n, uint32_t ra, uint32_t half, int sh)
{
#if UINTPTR_MAX > 0xFFFFFFFFu && !FX_MUL_HALVES
    return ((int64_t)n * (int64_t)ra + (int64_t)half + (n >> 31)) >> sh;
#else
    /* n ra = (n mod 2^32) ra - [n < 0] ra 2^32, accumulated onto half - [n < 0] */
    const uint32_t mask = (uint32_t)(n >> 31);
    uint64_t acc = ((uint64_t)(0u - (ra & mask)) << 32) | (uint32_t)(half + mask);
    uint32_t hi;
    acc += fx__umul((uint32_t)n, ra);
    hi = (uint32_t)(acc >> 32);
    return (int64_t)(((uint64_t)(uint32_t)((int32_t)hi >> sh) << 32) | (((uint32_t)acc >> sh) | (hi << (32 - sh))));
#endif
}

/* fx__grad, the same bits, with a short path for the common case: the magnitude's top 32
 * bits (all of it below 2^32) times ra and a shift of 33 .. 63, so the gradient is below
 * 2^32 and only the high word of the product is needed. Otherwise fx__grad itself. */
static FX_SPEED_INLINE int fx__grad_fast(const fx_area_recip *r, int64_t n, int64_t *g)
{
    const uint64_t m = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    const uint32_t hi = (uint32_t)(m >> 32), lo = (uint32_t)m;
    uint32_t mant, ph, mag;
    int s;
    if (!hi) {
        mant = lo;
        s = 27 + r->ea; /* the product's shift 59 + ea, less 32 */
    } else {
        const int k = 32 - fx__clz32(hi); /* bit length less 32 */
        if (k >= 32)
            return fx__grad(r, n, g);
        mant = (lo >> k) | (hi << (32 - k));
        s = 27 + r->ea - k;
    }
    if ((unsigned)(s - 1) >= 31u)
        return fx__grad(r, n, g);
    ph = fx__umulhi(mant, r->ra);
    mag = (ph >> s) + ((ph >> (s - 1)) & 1u);
    *g = (n < 0) != r->negative ? -(int64_t)mag : (int64_t)mag;
    return 1;
}

/* Level-0 texel coordinates of the three vertices on one axis (Q16.16: c 2^log2n, 0 <=
 * log2n <= 15), brought into the int32 range: for repeat (period = 0) and mirror (period
 * = 1) a whole number of periods, 2^(16 + log2n + period), is subtracted (the texels are
 * the same), then each is clamped to +-2^30 (16384 texels), which only a triangle spanning
 * more than that many texels meets (clamp-to-edge, period < 0, beyond the texture is
 * unchanged by it unless the triangle also reaches back inside). The exact values are
 * int64; where |c| 2^log2n <= 2^30 (the common case) they are computed in 32 bits, the
 * same values: no product, floor or difference can leave int32 there. */
static inline void fx__texel_coords(const int32_t c[3], int log2n, int period, int32_t out[3])
{
    int i;
    if (log2n <= 13) {
        const uint32_t lim = 1u << (30 - log2n);
        if ((((uint32_t)c[0] + lim) | ((uint32_t)c[1] + lim) | ((uint32_t)c[2] + lim)) < 2u * lim) {
            /* t in [-2^30, 2^30) (no clamp); the period 2^pshift <= 2^30 divides 2^30, so
             * the floor of the least is in [-2^30, 2^30) and each difference from it in
             * [0, 2^31) */
            int32_t t[3], mn;
            for (i = 0; i < 3; i++)
                t[i] = (int32_t)((uint32_t)c[i] << log2n);
            if (period < 0) {
                for (i = 0; i < 3; i++)
                    out[i] = t[i];
                return;
            }
            {
                const int pshift = 16 + log2n + period; /* <= 30 */
                mn = t[0] < t[1] ? t[0] : t[1];
                mn = t[2] < mn ? t[2] : mn;
                mn = (mn >> pshift) * (1 << pshift); /* floor to a whole period */
                for (i = 0; i < 3; i++) {
                    const int32_t d = t[i] - mn;
                    out[i] = d > (1 << 30) ? (1 << 30) : d;
                }
            }
            return;
        }
    }
    {
        int64_t t[3], mn;
        for (i = 0; i < 3; i++)
            t[i] = (int64_t)c[i] * ((int64_t)1 << log2n);
        if (period >= 0) {
            const int pshift = 16 + log2n + period;
            mn = t[0] < t[1] ? t[0] : t[1];
            mn = t[2] < mn ? t[2] : mn;
            mn = (mn >> pshift) * ((int64_t)1 << pshift); /* floor to a whole period */
            for (i = 0; i < 3; i++)
                t[i] -= mn;
        }
        for (i = 0; i < 3; i++)
            out[i] = t[i] > ((int64_t)1 << 30) ? (1 << 30) : t[i] < -((int64_t)1 << 30) ? -(1 << 30) : (int32_t)t[i];
    }
}

#endif
