/*
 * fx_tri_setup.h — per-triangle set-up maths shared by the triangle walker (not public).
 *
 * Gradients come from the plane equations with one reciprocal of the doubled area per
 * triangle: |2A| is normalised to d in [2^30, 2^31), inv = 2^61 / d (one 64-bit divide),
 * and each gradient 16 N / 2A is the high half of a 64 x 64-bit product N * m, where m is
 * inv scaled to the triangle (relative precision 2^-30 whatever the size).
 */
#ifndef FIXEL_FX_TRI_SETUP_H
#define FIXEL_FX_TRI_SETUP_H

#include <stdint.h>

typedef struct fx_area_recip {
    uint64_t m;   /* 16 / |area2| * 2^64 (times 2^-lshift for tiny areas) */
    int lshift;   /* 0, or 1..7 for |area2| < 128: n is scaled by 2^lshift instead */
    int negative; /* area2 < 0 */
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
    uint64_t d, inv;
    if (bl > 31) {
        d = mag >> (bl - 31);
        k = -(bl - 31);
    } else {
        d = mag << (31 - bl);
        k = 31 - bl;
    }
    /* 1 / mag = 2^k / d = inv 2^(k - 61); 16 / mag * 2^64 = inv 2^(k + 7). */
    inv = ((uint64_t)1 << 61) / d;
    r->lshift = k + 7 > 31 ? k + 7 - 31 : 0;
    r->m = inv << (k + 7 - r->lshift);
    r->negative = area2 < 0;
}

/* The high 64 bits of the signed product n * m (m < 2^63), rounded down. */
static inline int64_t fx__mulhi(int64_t n, uint64_t m)
{
#if defined(__SIZEOF_INT128__)
    __extension__ typedef __int128 fx_i128;
    return (int64_t)(((fx_i128)n * (fx_i128)m) >> 64);
#else
    /* Split into 32-bit halves: n = nh 2^32 + nl, m = mh 2^32 + ml (nl, ml, mh unsigned). */
    int64_t nh = n >> 32;
    uint64_t nl = (uint64_t)n & 0xFFFFFFFFu, mh = m >> 32, ml = m & 0xFFFFFFFFu;
    uint64_t ll = nl * ml, lh = nl * mh;
    int64_t hl = nh * (int64_t)ml, hh = nh * (int64_t)mh;
    /* n m = hh 2^64 + (hl + lh) 2^32 + ll */
    uint64_t mid = (ll >> 32) + (lh & 0xFFFFFFFFu) + ((uint64_t)hl & 0xFFFFFFFFu);
    return hh + (hl >> 32) + (int64_t)(lh >> 32) + (int64_t)(mid >> 32);
#endif
}

/* 16 * n / area2 (per pixel), rounded down, within 1 + 2^-29 |result|; |n| < 2^55. */
static inline int64_t fx__grad(const fx_area_recip *r, int64_t n)
{
    if (r->negative)
        n = -n;
    if (r->lshift) /* tiny area: scale n up instead of m, keeping the precision */
        n *= (int64_t)1 << r->lshift;
    return fx__mulhi(n, r->m);
}

#endif
