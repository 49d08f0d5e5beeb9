/*
 * fx_setup.c — the one triangle set-up (seed §2.2.4): sort by y, split at the middle
 * vertex, the exact edge DDA, the attribute planes; then the span loop the state chose
 * draws each trapezoid. Every path uses it: untextured and textured, affine and
 * perspective, and the varyings of the stages to come (one slot each in fx_span).
 *
 * Coverage: pixel (i, j) has its centre at (16i + 8, 16j + 8) in 1/16 px. Row j is covered
 * when Ytop <= 16j + 8 < Ybottom. On that row an edge from (X0, Y0) to (X1, Y1), Y1 > Y0,
 * crosses at X = X0 + (16j + 8 - Y0)(X1 - X0)/(Y1 - Y0); a LEFT edge admits the pixels with
 * 16i + 8 >= X, a RIGHT edge those with 16i + 8 < X, so both give the same
 *     ceil(((X0 - 8)(Y1 - Y0) + (16j + 8 - Y0)(X1 - X0)) / (16 (Y1 - Y0)))
 * as first pixel (left) or exclusive end (right). That is the top-left rule: a centre
 * exactly on a left edge or a top horizontal edge is in, on a right or bottom edge out.
 * The DDA keeps this quotient and its remainder exactly from row to row (Bresenham-style),
 * so the spans equal an edge-function rasteriser's coverage and shared edges are drawn once.
 *
 * Planes: attribute A with vertex values a0 (the top vertex), a1, a2 has the per-pixel
 * gradients gx = 16 (d1 dy2 - d2 dy1) / area2, gy = 16 (d2 dx1 - d1 dx2) / area2 (d = a - a0,
 * coordinates in 1/16 px), from one normalised reciprocal of the area per triangle and one
 * 32 x 32 -> 64 product per gradient: relative precision 2^-30, the same bits on every core.
 * The value at the centre of pixel (x, y) is then defined as
 *     a0 + bias + gx (x - x0p) + gy (y - y0p) + floor((gx ex + gy ey + 8) / 16)
 * (x0p, y0p the pixel holding the top vertex, ex, ey the offsets of its centre from it in
 * 1/16 px), which is C + gx x + gy y modulo 2^32 for a constant C: the values at the start
 * of a row, at a band's first row and after any number of steps are the same bits, so a
 * triangle gives the same pixels in every band height and in bin mode. Vertex values are
 * kept within 31 bits (fx_span.h), so the differences fit 32 bits and the value at every
 * drawn pixel, an interpolation of them, is in range. A gradient of 2^40 per pixel or more
 * (a sliver thinner than 2^-24 px across the attribute) makes it the provoking vertex's
 * constant.
 *
 * Ranges: vertices inside the guard band (|x|, |y| <= 2^17 in 1/16 px, checked by the
 * callers) keep the DDA's values (denominator 16 dy <= 2^22, remainders, x) in int32.
 */
#include "raster/fx_plane.h"
#include "raster/fx_raster_internal.h"
#include "span/fx_span.h"
#if FX_CONFIG_TEXTURE
#include "texture/fx_texture_internal.h"
#endif

typedef struct fx_tri {
    int32_t dx1, dy1, dx2, dy2;   /* v1 - v0, v2 - v0 (sorted), 1/16 px */
#if FX_MUL_HALVES
    int small;                    /* each of them within +-2^14 (1,024 px): fx__cross14 */
#endif
    fx_area_recip rc;             /* the doubled area's reciprocal */
    int32_t X, Y;                 /* 8 - x0, 8 - y0: the origin's centre from the top vertex */
} fx_tri;

static void constant(fx_span *S, fx_tri *T, int i, uint32_t value)
{
    (void)T;
    S->gx[i] = S->gy[i] = 0;
    S->c[i] = value;
}

/* Slot i's gradients gx, gy and its constant from the value base at the top vertex (x0,
 * y0): the value at the centre of pixel (0, 0), base + floor((gx (8 - x0) + gy (8 - y0) +
 * 8) / 16) modulo 2^32 — which is the definition of the header, a0 + bias + gx (x - x0p) +
 * gy (y - y0p) + floor((gx ex + gy ey + 8) / 16) at (x, y) = (0, 0), since 16 x0p = x0 + ex
 * - 8 — in int64 where the core is 64-bit, else as (gx >> 4) X + (gy >> 4) Y + floor(((gx &
 * 15) X + (gy & 15) Y + 8) / 16) with gx = 16 (gx >> 4) + (gx & 15), in 32-bit products.
 * Inlined at -Os too (90 B there; its call cost more than its body). */
static FX_INLINE void plane_store(fx_span *S, const fx_tri *T, int i, int64_t gx, int64_t gy, uint32_t base)
{
#if UINTPTR_MAX > 0xFFFFFFFFu && !FX_MUL_HALVES
    /* |gx|, |gy| < 2^40 and |X|, |Y| <= 2^17 + 8: the numerator fits int64 */
    S->gx[i] = (uint32_t)gx;
    S->gy[i] = (uint32_t)gy;
    S->c[i] = base + (uint32_t)((gx * T->X + gy * T->Y + 8) >> 4);
#else
    const uint32_t gxl = (uint32_t)gx, gyl = (uint32_t)gy;
#if FX_MUL_HALVES
    const uint32_t ax = (gxl >> 4) | ((uint32_t)(gx >> 32) << 28), ay = (gyl >> 4) | ((uint32_t)(gy >> 32) << 28);
#else
    const uint32_t ax = (uint32_t)(gx >> 4), ay = (uint32_t)(gy >> 4);
#endif
    const int32_t f = ((int32_t)(gxl & 15u) * T->X + (int32_t)(gyl & 15u) * T->Y + 8) >> 4;
    S->gx[i] = gxl;
    S->gy[i] = gyl;
    S->c[i] = base + ax * (uint32_t)T->X + ay * (uint32_t)T->Y + (uint32_t)f;
#endif
}

/* fx__grad_scaled for a shift sh = 59 + ea - scale known to lie in [2, 31] (the 8-bit
 * channels of any triangle below about 2^20 px^2): the same bits, in 32-bit halves with no
 * range tests. */
static FX_INLINE int grad_sh31(const fx_area_recip *r, int32_t m, int sh, int64_t *g)
{
    const uint64_t p = fx__umul(m < 0 ? 0u - (uint32_t)m : (uint32_t)m, r->ra);
    int64_t mag;
#if UINTPTR_MAX > 0xFFFFFFFFu && !FX_MUL_HALVES
    const uint64_t u = (p + ((uint64_t)1 << (sh - 1))) >> sh; /* p < 2^64 - 2^33: no carry out */
    if (u >> 40) /* 2^40 or more: a sliver */
        return 0;
    mag = (int64_t)u;
#else
    const uint32_t hi = (uint32_t)(p >> 32), lo = (uint32_t)p;
    const uint32_t bit = (lo >> (sh - 1)) & 1u;
    const uint32_t rlo = ((lo >> sh) | (hi << (32 - sh))) + bit;
    const uint32_t rhi = (hi >> sh) + (rlo < bit);
    if (rhi >> 8) /* 2^40 or more: a sliver */
        return 0;
    mag = (int64_t)(((uint64_t)rhi << 32) | rlo);
#endif
    *g = (m < 0) != r->negative ? -mag : mag;
    return 1;
}

/* The plane of slot i through the unscaled vertex values a_k + bias (sorted order), |a_k|
 * < 2^31; prov: the provoking vertex's a, for slivers. fx__grad_fast on the 64-bit cross
 * products, which for |n| < 2^32 is fx__grad_scaled's n 2^0 (both round |n| ra / 2^(59 +
 * ea)); where 64-bit products cost four multiplies, small differences take the 32-bit
 * products of fx__grad_scaled first. (Those fast forms and fx__grad_fast go with
 * FX_CONFIG_FAST_PATHS=0: fx__grad alone, the same bits.) */
static FX_SPEED_INLINE void plane0(fx_span *S, fx_tri *T, int i, int32_t a0, int32_t a1, int32_t a2, uint32_t bias,
                             int32_t prov)
{
    const int32_t d1 = (int32_t)((uint32_t)a1 - (uint32_t)a0), d2 = (int32_t)((uint32_t)a2 - (uint32_t)a0);
    int64_t gx, gy;
    int ok;
#if FX_MUL_HALVES
    if (FX_CONFIG_FAST_PATHS && (uint32_t)(d1 + 4096) < 8192u && (uint32_t)(d2 + 4096) < 8192u) {
        /* |d| < 2^12, |dx|, |dy| < 2^19: the cross products fit int32 */
        ok = fx__grad_scaled(&T->rc, d1 * T->dy2 - d2 * T->dy1, 0, &gx) &&
             fx__grad_scaled(&T->rc, d2 * T->dx1 - d1 * T->dx2, 0, &gy);
    } else if (FX_CONFIG_FAST_PATHS && T->small) {
        /* the same cross products from 32-bit products (fx__cross14) */
        ok = fx__grad_fast(&T->rc, fx__cross14(d1, T->dy2, d2, T->dy1), &gx) &&
             fx__grad_fast(&T->rc, fx__cross14(d2, T->dx1, d1, T->dx2), &gy);
    } else
#endif
    {
        const int64_t nx = fx__smul(d1, T->dy2) - fx__smul(d2, T->dy1);
        const int64_t ny = fx__smul(d2, T->dx1) - fx__smul(d1, T->dx2);
        ok = FX_CONFIG_FAST_PATHS ? fx__grad_fast(&T->rc, nx, &gx) && fx__grad_fast(&T->rc, ny, &gy)
                                  : fx__grad(&T->rc, nx, &gx) && fx__grad(&T->rc, ny, &gy);
    }
    if (!ok) {
        constant(S, T, i, (uint32_t)prov + bias);
        return;
    }
    plane_store(S, T, i, gx, gy, (uint32_t)a0 + bias);
}

/* The plane of slot i through the vertex values (sorted order) a_k 2^scale + bias; |a_k
 * 2^scale| < 2^31, so the differences fit int32. prov: the provoking vertex's a, for
 * slivers. Small differences (the 8-bit channels) take the one-product path. */
static void plane(fx_span *S, fx_tri *T, int i, int32_t a0, int32_t a1, int32_t a2, int scale,
                  uint32_t bias, int32_t prov)
{
    const int32_t d1 = (int32_t)((uint32_t)a1 - (uint32_t)a0), d2 = (int32_t)((uint32_t)a2 - (uint32_t)a0);
    int64_t gx, gy;
    int ok;
    if (!scale) {
        plane0(S, T, i, a0, a1, a2, bias, prov);
        return;
    }
    if ((uint32_t)(d1 + 4096) < 8192u && (uint32_t)(d2 + 4096) < 8192u) {
        /* |d| < 2^12, |dx|, |dy| < 2^19: the cross products fit int32 */
        ok = fx__grad_scaled(&T->rc, d1 * T->dy2 - d2 * T->dy1, scale, &gx) &&
             fx__grad_scaled(&T->rc, d2 * T->dx1 - d1 * T->dx2, scale, &gy);
    } else {
        const int64_t nx = fx__smul(d1, T->dy2) - fx__smul(d2, T->dy1);
        const int64_t ny = fx__smul(d2, T->dx1) - fx__smul(d1, T->dx2);
        ok = fx__grad(&T->rc, nx * ((int64_t)1 << scale), &gx) && fx__grad(&T->rc, ny * ((int64_t)1 << scale), &gy);
    }
    if (!ok) {
        constant(S, T, i, ((uint32_t)prov << scale) + bias);
        return;
    }
    plane_store(S, T, i, gx, gy, ((uint32_t)a0 << scale) + bias);
}


/* The edge's first pixel and error from n = m + d - 1 (d > 0) in 32 bits: x = floor(n / d)
 * and e = d - 1 - (n mod d), from one truncating divide and its remainder. */
static FX_SPEED_INLINE void edge_start32(fx_edge *E, int32_t n, int32_t d)
{
    int32_t x = n / d, rem = n % d;
    if (rem < 0)
        x--, rem += d;
    E->x = x;
    E->e = d - 1 - rem;
}

#if FX_MUL_HALVES && !FX_HAVE_DIV32 && FX_CONFIG_FAST_PATHS
/* edge_start32 without its divide, on cores that have none, for a first row at most a pixel
 * below the edge's top (0 <= fy <= 16: every edge a band does not cut): with 16 dx = q d + r,
 * 16 m = (fx + fy q) d + fy r, so x = ceil(m / d) = ceil((C + b0 / d) / 16) for fy r = b1 d +
 * b0 (b1 < 16: four compare-and-subtract steps) and C = fx + fy q + b1; e = x d - m. The same
 * x and e (both within 32 bits in the 1,024 px range the caller checked). */
static FX_INLINE void edge_start_near(fx_edge *E, int32_t fx, int32_t fy, int32_t m, int32_t q, int32_t r, int32_t d)
{
    uint32_t b = (uint32_t)(fy * r), dk = (uint32_t)d << 3;
    int32_t c = fx + fy * q, k;
    for (k = 8; k; k >>= 1, dk >>= 1)
        if (b >= dk)
            b -= dk, c += k;
    E->x = b ? (c >> 4) + 1 : (c + 15) >> 4;
    E->e = (int32_t)((uint32_t)E->x * (uint32_t)d - (uint32_t)m);
}
#endif

/* The edge from (ax, ay) to (bx, by), ay < by, on row `row`: x = ceil(m / d) for m = (ax -
 * 8) dy + (16 row + 8 - ay) dx, and e = x d - m; q = floor(16 dx / d) and r its remainder.
 * Each from one truncating divide and its remainder (the same divide instruction, or the
 * quotient and a multiply-subtract), the floor taken by stepping both once: x d - m is d -
 * 1 less the remainder of m + d - 1. Where the core has no divide instruction (a libgcc call
 * of ~45 instructions on ARMv6-M), q and r when |dx| < 4 dy, and the first pixel of an edge
 * whose first row is within a pixel of its top (edge_start_near), take none (fast forms:
 * FX_CONFIG_FAST_PATHS). */
static FX_SPEED_INLINE void edge_init(fx_edge *E, int32_t ax, int32_t ay, int32_t bx, int32_t by, int row)
{
    const int32_t dy = by - ay, dx = bx - ax;
    const int32_t d = 16 * dy, step = 16 * dx; /* |16 dx|, 16 dy <= 2^22 */
    const int32_t fx = ax - 8, fy = 16 * row + 8 - ay;
    int32_t q, r;
    int64_t m;
#if !FX_HAVE_DIV32 && FX_CONFIG_FAST_PATHS
    if ((uint32_t)(dx + 4 * dy) < 8u * (uint32_t)dy) {
        /* -4 dy <= dx < 4 dy (most edges): the quotient is in [-4, 3], three compare-and-
         * subtract steps where the core has no divide instruction */
        r = step + 4 * d; /* [0, 8 d) */
        q = -4;
        if (r >= 4 * d)
            r -= 4 * d, q += 4;
        if (r >= 2 * d)
            r -= 2 * d, q += 2;
        if (r >= d)
            r -= d, q += 1;
    } else
#endif
    {
        q = step / d, r = step % d;
        if (r < 0)
            q--, r += d;
    }
    E->d = d;
    E->q = q;
    E->r = r;
#if FX_MUL_HALVES
    if ((((uint32_t)fx + 16384u) | ((uint32_t)fy + 16384u) | ((uint32_t)dx + 16384u) | (uint32_t)dy) < 32768u) {
        /* everything within 1024 px: |m| < 2^30, all in 32 bits (where 64-bit products
         * cost four multiplies) */
        const int32_t m32 = fx * dy + fy * dx;
#if !FX_HAVE_DIV32 && FX_CONFIG_FAST_PATHS
        if ((uint32_t)fy <= 16u) {
            edge_start_near(E, fx, fy, m32, q, r, d);
            return;
        }
#endif
        edge_start32(E, m32 + d - 1, d);
        return;
    }
#endif
    m = fx__smul(fx, dy) + fx__smul(fy, dx);
#if !FX_HAVE_DIV64
    /* a 32-bit divide where the numerator allows (cheaper where there is no 64-bit one) */
    if (m > -((int64_t)1 << 30) && m < ((int64_t)1 << 30)) {
        edge_start32(E, (int32_t)m + d - 1, d);
        return;
    }
#endif
    {
        uint32_t rem;
        E->x = (int32_t)fx__sdiv64_floor(m + d - 1, (uint32_t)d, &rem);
        E->e = d - 1 - (int32_t)rem;
    }
}

/* Channel ch's plane from the area-signed deltas sd = (dx1, dy1, dx2, dy2) (fx__grad_rnd,
 * shift sh in [2, 31]); 0, storing nothing, when a gradient is within 2^32 of 2^40 or
 * beyond (a sliver, or nearly): channel_sliver decides exactly. */
static FX_SPEED_INLINE int channel_fast(fx_span *S, const fx_tri *T, int ch, const fx_raster_vertex *const v[3],
                                  const int32_t sd[4], uint32_t ra, uint32_t half, int sh)
{
    const int32_t c0 = (&v[0]->r)[ch], d1 = (&v[1]->r)[ch] - c0, d2 = (&v[2]->r)[ch] - c0;
    const int64_t gx = fx__grad_rnd(d1 * sd[3] - d2 * sd[1], ra, half, sh);
    const int64_t gy = fx__grad_rnd(d2 * sd[0] - d1 * sd[2], ra, half, sh);
    if ((uint32_t)((int32_t)(gx >> 32) + 255) >= 510u || (uint32_t)((int32_t)(gy >> 32) + 255) >= 510u)
        return 0;
    plane_store(S, T, FX_AR + ch, gx, gy, ((uint32_t)c0 << 23) + (1u << 22));
    return 1;
}

/* The same channel the exact way (grad_sh31), a constant when it is a sliver. */
static void channel_sliver(fx_span *S, fx_tri *T, int ch, const fx_raster_vertex *const v[3],
                           const fx_raster_vertex *prov, int sh)
{
    const int32_t c0 = (&v[0]->r)[ch], d1 = (&v[1]->r)[ch] - c0, d2 = (&v[2]->r)[ch] - c0;
    int64_t gx, gy;
    if (grad_sh31(&T->rc, d1 * T->dy2 - d2 * T->dy1, sh, &gx) && grad_sh31(&T->rc, d2 * T->dx1 - d1 * T->dx2, sh, &gy))
        plane_store(S, T, FX_AR + ch, gx, gy, ((uint32_t)c0 << 23) + (1u << 22));
    else
        constant(S, T, FX_AR + ch, ((uint32_t)(&prov->r)[ch] << 23) + (1u << 22));
}

/* The planes of r, g, b and (when interpolated) a: Q8.23 from the 8-bit vertex values, or
 * with FX_K_PCOL premultiplied by q / 2^30. */
static void channel_planes(fx_span *S, fx_tri *T, uint32_t key, const fx_raster_vertex *const v[3],
                           const int32_t q[3], const fx_raster_vertex *prov)
{
    const int nch = FX__USE_A(key) ? 4 : 3;
    const int sh = 59 + T->rc.ea - 23;
    int ch, k;
    if (FX_CONFIG_FAST_PATHS && !(key & FX_K_PCOL) && sh >= 2 && sh <= 31) {
        /* the common case, straight (a fast form, FX_CONFIG_FAST_PATHS; the loop below
         * gives the same bits): 8-bit differences, one shift for every gradient, the area's
         * sign folded into the cross products (fx__grad_rnd); a gradient within 2^32 of
         * 2^40 or beyond (a sliver, or nearly) goes the exact way, channel_sliver */
        const uint32_t ra = T->rc.ra, half = 1u << (sh - 1);
        const int32_t sg = T->rc.negative ? -1 : 1;
        const int32_t sd[4] = {sg * T->dx1, sg * T->dy1, sg * T->dx2, sg * T->dy2};
        if (!channel_fast(S, T, 0, v, sd, ra, half, sh))
            channel_sliver(S, T, 0, v, prov, sh);
        if (!channel_fast(S, T, 1, v, sd, ra, half, sh))
            channel_sliver(S, T, 1, v, prov, sh);
        if (!channel_fast(S, T, 2, v, sd, ra, half, sh))
            channel_sliver(S, T, 2, v, prov, sh);
        if (nch == 4 && !channel_fast(S, T, 3, v, sd, ra, half, sh))
            channel_sliver(S, T, 3, v, prov, sh);
        if (nch == 3)
            constant(S, T, FX_AA, ((uint32_t)prov->a << 23) + (1u << 22));
        return;
    }
    for (ch = 0; ch < nch; ch++) {
        int32_t c[3];
        const int32_t pc = (&prov->r)[ch];
        for (k = 0; k < 3; k++)
            c[k] = (&v[k]->r)[ch]; /* r, g, b, a are consecutive bytes */
        if (key & FX_K_PCOL) {
            for (k = 0; k < 3; k++)
                c[k] = (int32_t)fx__shr64_lo(fx__umul((uint32_t)c[k] << 23, (uint32_t)q[k]) + (1u << 29), 30);
            plane(S, T, FX_AR + ch, c[0], c[1], c[2], 0, 0, pc << 23);
        } else {
            plane(S, T, FX_AR + ch, c[0], c[1], c[2], 23, 1u << 22, pc);
        }
    }
    if (nch == 3)
        constant(S, T, FX_AA, ((uint32_t)prov->a << 23) + (1u << 22));
}

#if FX_CONFIG_PERSPECTIVE || FX_CONFIG_TEXTURE
/* q = 2^30 wmin / w, 0 < wmin <= w: exact in exact mode, else to 2^-16 (fx__recip16, as
 * the perspective divides of the span loops). */
static uint32_t qof(uint32_t key, fx32 wmin, fx32 w)
{
    int s;
    uint32_t q;
    if (key & FX_K_EXACT) {
        const uint32_t rn = fx__recip_norm((uint32_t)w, &s);
        q = fx__div_recip((uint32_t)wmin, rn, s);
    } else {
        const uint32_t m = fx__recip16((uint32_t)w, &s);
        q = fx__div16((uint32_t)wmin, m, s);
    }
    return q > (1u << 30) ? 1u << 30 : q;
}
#endif

#if FX_CONFIG_TEXTURE
/* The headroom of three values within +-2^30: the largest k <= 28 with |a| 2^k < 2^30. */
static int headroom(const int32_t a[3])
{
    uint32_t m = 0;
    int i, k;
    for (i = 0; i < 3; i++)
        m |= a[i] < 0 ? 0u - (uint32_t)a[i] : (uint32_t)a[i];
    k = m ? fx__clz32(m) - 2 : 28; /* m < 2^(32 - clz) */
    return k < 0 ? 0 : k > 28 ? 28 : k;
}

/* Level-0 texel coordinates of the three vertices on one axis: fx__texel_coords
 * (fx_plane.h). */
static void texel_coords(const fx32 c[3], int log2n, int wrap, int32_t out[3])
{
    fx__texel_coords(c, log2n, wrap == FX_WRAP_CLAMP ? -1 : wrap == FX_WRAP_MIRROR, out);
}


#endif

int fx__tri_setup(fx_context *ctx, const fx_raster_vertex *a, const fx_raster_vertex *b,
                  const fx_raster_vertex *c, int64_t area, fx_tri_walk *W)
{
    const uint32_t key = ctx->key;
    const fx_raster_vertex *v[3], *t;
    const fx_raster_vertex *prov = c; /* GL: the last vertex provokes flat colour */
    const int flat = ctx->state.shade == FX_SHADE_FLAT;
    int top, ymid, bottom, ya, yb;
    int32_t xmin, xmax;
    fx_tri T;
    fx_span *const S = &W->S;

    if (!ctx->loop || area == 0)
        return 0;
    /* sort by y (each swap reverses the winding) */
    v[0] = a, v[1] = b, v[2] = c;
    if (v[1]->y < v[0]->y)
        t = v[0], v[0] = v[1], v[1] = t, area = -area;
    if (v[2]->y < v[1]->y)
        t = v[1], v[1] = v[2], v[2] = t, area = -area;
    if (v[1]->y < v[0]->y)
        t = v[0], v[0] = v[1], v[1] = t, area = -area;
    top = fx__ceil16(v[0]->y - 8);
    ymid = fx__ceil16(v[1]->y - 8);
    bottom = fx__ceil16(v[2]->y - 8);
    ya = top > ctx->band_y0 ? top : ctx->band_y0;
    yb = bottom < ctx->band_y1 ? bottom : ctx->band_y1;
    if (ya >= yb)
        return 0;
    xmin = a->x < b->x ? a->x : b->x;
    xmin = c->x < xmin ? c->x : xmin;
    xmax = a->x > b->x ? a->x : b->x;
    xmax = c->x > xmax ? c->x : xmax;
    if (xmax <= 8 || xmin > 16 * ctx->width - 8)
        return 0;

    fx__area_recip_init(&T.rc, area);
    T.dx1 = v[1]->x - v[0]->x;
    T.dy1 = v[1]->y - v[0]->y;
    T.dx2 = v[2]->x - v[0]->x;
    T.dy2 = v[2]->y - v[0]->y;
    T.X = 8 - v[0]->x;
    T.Y = 8 - v[0]->y;
#if FX_MUL_HALVES
    T.small = (((uint32_t)T.dx1 + 0x4000u) | ((uint32_t)T.dy1 + 0x4000u) | ((uint32_t)T.dx2 + 0x4000u) |
               ((uint32_t)T.dy2 + 0x4000u)) <= 0x8000u ? 1 : 0;
#endif

    S->key = key;
    S->ctx = ctx;
    S->lod = 0;
    S->wmin = 0;
    S->uv_shift[0] = S->uv_shift[1] = 0;
    S->persp_shift = (int8_t)ctx->persp_shift;

    /* q = 2^30 wmin / w: perspective attributes and the w-buffer */
    {
        int32_t q[3] = {1 << 30, 1 << 30, 1 << 30};
#if FX_CONFIG_PERSPECTIVE || FX_CONFIG_TEXTURE
        if (key & FX_K_CHUNK) {
            int i;
            fx32 wmin = v[0]->w;
            wmin = v[1]->w < wmin ? v[1]->w : wmin;
            wmin = v[2]->w < wmin ? v[2]->w : wmin;
            if (wmin < 1)
                wmin = 1;
            S->wmin = wmin;
            for (i = 0; i < 3; i++)
                q[i] = (int32_t)qof(key, wmin, v[i]->w < wmin ? wmin : v[i]->w);
            plane(S, &T, FX_AQ, q[0], q[1], q[2], 0, 0, q[2]);
        } else
#endif
            constant(S, &T, FX_AQ, 0);

        /* depth: Q16.15 */
        if (FX__USE_Z(key) && !(key & FX_K_WBUF)) {
            const uint32_t zc = 0xFFFF0000u, z0 = v[0]->z, z1 = v[1]->z, z2 = v[2]->z;
            plane0(S, &T, FX_AZ, (int32_t)((z0 > zc ? zc : z0) >> 1), (int32_t)((z1 > zc ? zc : z1) >> 1),
                   (int32_t)((z2 > zc ? zc : z2) >> 1), 1u << 14, (int32_t)((prov->z > zc ? zc : prov->z) >> 1));
        } else {
            constant(S, &T, FX_AZ, 1u << 14);
        }

        /* colour: Q8.23, or times q / 2^30 when perspective-correct */
        if (flat || !FX__USE_RGB(key)) {
            constant(S, &T, FX_AR, ((uint32_t)prov->r << 23) + (1u << 22));
            constant(S, &T, FX_AG, ((uint32_t)prov->g << 23) + (1u << 22));
            constant(S, &T, FX_AB, ((uint32_t)prov->b << 23) + (1u << 22));
            constant(S, &T, FX_AA, ((uint32_t)prov->a << 23) + (1u << 22));
        } else {
            channel_planes(S, &T, key, v, q, prov);
        }

        /* texel coordinates: level-0 texels Q16.16, or times q / 2^30 */
#if FX_CONFIG_TEXTURE
        if (key & FX_K_TEX) {
            const fx_texture *tex = ctx->tex;
            fx32 uc[3], vc[3];
            int32_t tu[3], tv[3];
            int i;
            for (i = 0; i < 3; i++)
                uc[i] = v[i]->u, vc[i] = v[i]->v;
            texel_coords(uc, tex->log2_w, ctx->sampler->wrap_u, tu);
            texel_coords(vc, tex->log2_h, ctx->sampler->wrap_v, tv);
            if (key & FX_K_PUV) {
                /* P = U q 2^k / 2^30 with the headroom k of the triangle's coordinates, so
                 * the plane keeps 30 significant bits; rounded, so that no texel coordinate
                 * is biased towards a boundary */
                S->uv_shift[0] = (int8_t)headroom(tu);
                S->uv_shift[1] = (int8_t)headroom(tv);
                for (i = 0; i < 3; i++) {
#if FX_MUL_HALVES /* (the narrowing form would cost the M0+'s untextured set-up registers) */
                    tu[i] = (int32_t)fx__round_shift64(fx__smul(tu[i], q[i]), 30 - S->uv_shift[0]);
                    tv[i] = (int32_t)fx__round_shift64(fx__smul(tv[i], q[i]), 30 - S->uv_shift[1]);
#else
                    tu[i] = (int32_t)fx__round_shift64_lo(fx__smul(tu[i], q[i]), 30 - S->uv_shift[0]);
                    tv[i] = (int32_t)fx__round_shift64_lo(fx__smul(tv[i], q[i]), 30 - S->uv_shift[1]);
#endif
                }
            }
            plane(S, &T, FX_AU, tu[0], tu[1], tu[2], 0, 0, tu[2]);
            plane(S, &T, FX_AV, tv[0], tv[1], tv[2], 0, 0, tv[2]);
            if (!(key & FX_K_PUV) && FX_K_GET(key, FX_K_FILTER_SHIFT, 3) >= FX_FILTER_NEAREST_MIPMAP_NEAREST)
                S->lod = fx__tex_lambda32((int32_t)S->gx[FX_AU], (int32_t)S->gx[FX_AV], (int32_t)S->gy[FX_AU],
                                         (int32_t)S->gy[FX_AV]);
        } else
#endif
        {
            constant(S, &T, FX_AU, 0);
            constant(S, &T, FX_AV, 0);
        }
    }

    /* the walk: the long edge v0 -> v2 runs through both halves; area > 0: on the left */
    S->width = ctx->width;
    S->stride = ctx->stride;
    S->y = ya;
    S->long_left = area > 0;
    S->lower = 0;
    W->ymid = ymid;
    W->bottom = bottom;
    W->mid = v[1], W->bot = v[2];
    edge_init(S->long_left ? &S->l : &S->r, v[0]->x, v[0]->y, v[2]->x, v[2]->y, ya);
    if (ya < ymid)
        edge_init(S->long_left ? &S->r : &S->l, v[0]->x, v[0]->y, v[1]->x, v[1]->y, ya);
    return 1;
}

void fx__tri_lower_edge(fx_tri_walk *W)
{
    fx_span *S = &W->S;
    edge_init(S->long_left ? &S->r : &S->l, W->mid->x, W->mid->y, W->bot->x, W->bot->y, S->y);
    S->lower = 1;
}

void fx__draw_triangle(fx_context *ctx, const fx_raster_vertex *a, const fx_raster_vertex *b,
                       const fx_raster_vertex *c, int64_t area)
{
    fx_tri_walk W;
    if (fx__tri_setup(ctx, a, b, c, area, &W))
        fx__tri_walk(ctx, &W);
}

#if FX_CONFIG_LINES
/* A point: the pixels whose centres lie in the size x size square centred on the
 * vertex, in its colour and depth — a rectangle of rows drawn by the span loop with
 * edges that do not move and constant attributes. */
void fx__draw_point(fx_context *ctx, const fx_raster_vertex *v, int size)
{
    const int half = size * 8;
    int x0 = fx__ceil16(v->x - half - 8), x1 = fx__ceil16(v->x + half - 8);
    int y0 = fx__ceil16(v->y - half - 8), y1 = fx__ceil16(v->y + half - 8), i;
    fx_span S;
    if (!ctx->point_loop)
        return;
    if (x0 < 0)
        x0 = 0;
    if (x1 > ctx->width)
        x1 = ctx->width;
    if (y0 < ctx->band_y0)
        y0 = ctx->band_y0;
    if (y1 > ctx->band_y1)
        y1 = ctx->band_y1;
    if (x0 >= x1 || y0 >= y1)
        return;
    S.key = ctx->key & ~(uint32_t)FX_K_POINT_DROPS; /* drawn affinely and untextured */
    S.ctx = ctx;
    S.lod = 0;
    S.wmin = v->w > 0 ? v->w : 1;
    S.persp_shift = (int8_t)ctx->persp_shift;
    for (i = 0; i < FX_NATTR; i++)
        S.gx[i] = S.gy[i] = 0;
    S.c[FX_AZ] = ((v->z > 0xFFFF0000u ? 0xFFFF0000u : v->z) >> 1) + (1u << 14);
    S.c[FX_AR] = ((uint32_t)v->r << 23) + (1u << 22);
    S.c[FX_AG] = ((uint32_t)v->g << 23) + (1u << 22);
    S.c[FX_AB] = ((uint32_t)v->b << 23) + (1u << 22);
    S.c[FX_AA] = ((uint32_t)v->a << 23) + (1u << 22);
    S.c[FX_AU] = S.c[FX_AV] = 0;
    S.c[FX_AQ] = 1u << 30;
    S.l.x = x0, S.l.e = 0, S.l.q = 0, S.l.r = 0, S.l.d = 1;
    S.r.x = x1, S.r.e = 0, S.r.q = 0, S.r.r = 0, S.r.d = 1;
    S.width = ctx->width;
    S.stride = ctx->stride;
    fx__span_rows(ctx, &S);
    S.y = y0;
    S.yend = y1;
    ctx->point_loop(&S);
}
#endif
