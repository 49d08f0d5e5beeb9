/*
 * fx_tri_setup.h — per-triangle set-up maths shared by the triangle walker (not public).
 *
 * Gradients come from the plane equations with one reciprocal of the doubled area per
 * triangle: |2A| is normalised to d in [2^30, 2^31), inv = 2^61 / d, and each gradient is
 * (N * inv) >> shift with a 64x32-bit product that cannot overflow.
 */
#ifndef FIXEL_FX_TRI_SETUP_H
#define FIXEL_FX_TRI_SETUP_H

#include <stdint.h>

typedef struct fx_area_recip {
    uint32_t inv;  /* 2^61 / d, in (2^30, 2^31] */
    int shift;     /* gradient per pixel = 16 N / area2 = (N * inv) >> shift, 27..64 */
    int negative;  /* area2 < 0 */
} fx_area_recip;

static inline int fx__bitlen64(uint64_t v)
{
    int n = 0;
    if (v >> 32) { v >>= 32; n += 32; }
    if (v >> 16) { v >>= 16; n += 16; }
    if (v >> 8) { v >>= 8; n += 8; }
    if (v >> 4) { v >>= 4; n += 4; }
    if (v >> 2) { v >>= 2; n += 2; }
    if (v >> 1) { v >>= 1; n += 1; }
    return n + (int)v;
}

/* area2 != 0, |area2| < 2^40. */
static inline void fx__area_recip_init(fx_area_recip *r, int64_t area2)
{
    uint64_t mag = area2 < 0 ? (uint64_t)(-area2) : (uint64_t)area2;
    int bl = fx__bitlen64(mag), k;
    uint64_t d;
    if (bl > 31) {
        d = mag >> (bl - 31);
        k = -(bl - 31);
    } else {
        d = mag << (31 - bl);
        k = 31 - bl;
    }
    r->inv = (uint32_t)(((uint64_t)1 << 61) / d);
    r->shift = 57 - k;
    r->negative = area2 < 0;
}

/* 16 * n / area2, truncated toward zero; |n| < 2^62. */
static inline int64_t fx__grad(const fx_area_recip *r, int64_t n)
{
    int neg = (n < 0) != r->negative;
    uint64_t u = n < 0 ? (uint64_t)(-n) : (uint64_t)n;
    uint64_t ph = (u >> 32) * r->inv, pl = (u & 0xFFFFFFFFu) * r->inv, res;
    if (r->shift >= 32)
        res = (ph + (pl >> 32)) >> (r->shift - 32);
    else if (ph >> (31 + r->shift))
        res = (uint64_t)1 << 62; /* would not fit: saturate */
    else
        res = (ph << (32 - r->shift)) + (pl >> r->shift);
    if (res > ((uint64_t)1 << 62))
        res = (uint64_t)1 << 62;
    return neg ? -(int64_t)res : (int64_t)res;
}

#endif
