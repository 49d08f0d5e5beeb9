/*
 * fx_project.c — perspective divide, viewport transform, snapping, depth mapping.
 *
 * One exact reciprocal of w per vertex (fx__recip_norm: the same bits on every core, no
 * divide on cores without one), then products: x/w is formed from the clip x and 1/w in
 * 64 bits, never from a rounded NDC value of low precision, so the result is within
 * 1/4096 px of the exact projection of the Q16.16 clip coordinates (see fx_pipeline.h for
 * the end-to-end bound). The 64-bit products and shifts are composed of 32-bit ones on
 * ARMv6-M (math/fx_arith.h).
 */
#include "math/fx_arith.h"
#include "vertex/fx_pipeline_internal.h"

#define GUARD_FINE ((int64_t)FX_GUARD_PX * 4096)

static int64_t clamp64(int64_t v, int64_t lo, int64_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* v / w with `frac` fraction bits, rounded: v rn 2^(s - 63 + frac) for 1/w = rn 2^(s - 63). */
static int64_t over_w(int32_t v, uint32_t rn, int s, int frac)
{
    const uint64_t m = fx__umul(v < 0 ? 0u - (uint32_t)v : (uint32_t)v, rn);
    const int64_t q = fx__round_shift64((int64_t)(m >> 1), 62 - s - frac);
    return v < 0 ? -q : q;
}

/* ndc * k / 2^24 rounded (ndc with 24 fraction bits, |ndc| < 2^38; k <= 2^23): one
 * 32 x 32 product for ndc within int32 (every vertex near the viewport), else two. */
static int64_t scale24(int64_t ndc, int32_t k)
{
    if (ndc >= INT32_MIN && ndc <= INT32_MAX)
        return fx__round_shift64(fx__smul((int32_t)ndc, k), 24);
    {
        const int32_t hi = (int32_t)fx__sar64(ndc, 24);       /* |hi| < 2^14 */
        const int32_t lo = (int32_t)(ndc - (int64_t)hi * (1 << 24)); /* 0 .. 2^24 - 1 */
        return (int64_t)hi * k + fx__round_shift64(fx__smul(lo, k), 24);
    }
}

void fxp_project(const fx_pipeline *p, const fx_clip_vertex *v, fx_raster_vertex *out,
                 int32_t *fine_x, int32_t *fine_y)
{
    const fx32 w = v->w < FX_PIPELINE_W_MIN ? FX_PIPELINE_W_MIN : v->w;
    int s;
    const uint32_t rn = fx__recip_norm((uint32_t)w, &s);
    /* x/w, y/w with 24 fraction bits; z/w with 28 (|z/w| <= 1 after clipping). */
    const int64_t ndc_x = over_w(v->x, rn, s, 24);
    const int64_t ndc_y = over_w(v->y, rn, s, 24);
    int64_t ndc_z = over_w(v->z, rn, s, 28);
    /* Pixels * 4096: offset = ndc * size/2 * 4096 = ndc * size * 2048. */
    const int64_t fx64 = p->center_x + scale24(ndc_x, p->viewport.width * 2048);
    const int64_t fy64 = p->center_y - scale24(ndc_y, p->viewport.height * 2048);
    int32_t fx, fy;
    int64_t d;

    /* Cut points carry rounding that 1/w magnifies when w is tiny; never hand the
     * rasteriser a coordinate outside its guard band (that would drop the primitive). */
    fx = (int32_t)clamp64(fx64, -GUARD_FINE, GUARD_FINE);
    fy = (int32_t)clamp64(fy64, -GUARD_FINE, GUARD_FINE);

    if (ndc_z < -((int64_t)1 << 28))
        ndc_z = -((int64_t)1 << 28);
    if (ndc_z > ((int64_t)1 << 28))
        ndc_z = (int64_t)1 << 28;
    /* depth = near + (ndc_z + 1) / 2 * (far - near), in Q16.16 depth units; |far - near| <
     * 2^32 (far < near reverses the range) */
    {
        const int64_t range = p->depth_far - p->depth_near;
        const int64_t t = (int64_t)fx__umul((uint32_t)(ndc_z + ((int64_t)1 << 28)),
                                            (uint32_t)(range < 0 ? -range : range));
        d = p->depth_near + fx__round_shift64(range < 0 ? -t : t, 29);
    }
    if (d < 0)
        d = 0;
    if (d > (int64_t)65535 * 65536)
        d = (int64_t)65535 * 65536;

    out->x = (fx + 128) >> 8;   /* 1/4096 px -> 1/16 px, to nearest (ties up) */
    out->y = (fy + 128) >> 8;
    out->z = (uint32_t)d;
    out->w = w;
    out->r = v->r;
    out->g = v->g;
    out->b = v->b;
    out->a = v->a;
    out->u = v->u;
    out->v = v->v;
    if (fine_x)
        *fine_x = fx;
    if (fine_y)
        *fine_y = fy;
}

fx_status fx_pipeline_project(const fx_pipeline *p, const fx_clip_vertex *v,
                              fx_raster_vertex *out, int32_t *fine_x, int32_t *fine_y)
{
    if (!p || !v || !out)
        return FX_ERR_ARG;
    if (fxp_outcode(p, v) & FX_CLIP_MASK)
        return FX_ERR_RANGE;
    fxp_project(p, v, out, fine_x, fine_y);
    return FX_OK;
}
