/*
 * fx_project.c — perspective divide, viewport transform, snapping, depth mapping.
 *
 * One normalised reciprocal of w per vertex (~30 significant bits, no divide), then products:
 * x/w is formed from the clip x and 1/w in 64 bits, never from a rounded NDC value
 * of low precision, so the result is within 1/4096 px of the exact projection of the
 * Q16.16 clip coordinates (see fx_pipeline.h for the end-to-end bound).
 */
#include "fx_pipeline_internal.h"

/* Leading zeros of a non-zero 32-bit value. */
static int clz32(uint32_t x)
{
#if defined(__GNUC__)
    return __builtin_clz(x);
#else
    int n = 0;
    while (!(x & 0x80000000u)) {
        x <<= 1;
        n++;
    }
    return n;
#endif
}

/* v / 2^s rounded to nearest (ties up), 1 <= s <= 62. Right shift of a negative
 * int64 is arithmetic on every compiler fixel supports (gcc, clang). */
static int64_t round_shift(int64_t v, int s)
{
    return (v + ((int64_t)1 << (s - 1))) >> s;
}

#define GUARD_FINE ((int64_t)FX_GUARD_PX * 4096)

static int64_t clamp64(int64_t v, int64_t lo, int64_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* 2^61 / wn for wn in [2^30, 2^31), within 2.5 * 2^-31 relative, without a divide
 * (Cortex-M0+ has none, and a 64-bit one is a long library call): a linear first guess
 * 48/17 - 32/17 x (error < 1/17), then three Newton steps r = r * (2 - x * r), each
 * squaring the error, in Q30 with 64-bit products. */
static uint32_t recip_q30(uint32_t wn)
{
    uint64_t r = 3031560602u - (((uint64_t)2021040401u * wn) >> 31);
    int i;
    for (i = 0; i < 3; i++) {
        uint64_t t = ((uint64_t)wn * r) >> 30;          /* x * r in Q31, ~2^31 */
        r = (r * (((uint64_t)1 << 32) - t)) >> 31;      /* < 2^63: no overflow */
    }
    return (uint32_t)r;
}

/* Reciprocal of w > 0: returns r with 1/w_raw = r / 2^(62 - *n), r in (2^30, 2^31 + 1]. */
static int64_t recip_norm(fx32 w, int *n)
{
    uint32_t uw = (uint32_t)w;
    *n = clz32(uw);                     /* 1 .. 31 for 0 < w < 2^31 */
    return (int64_t)recip_q30(uw << (*n - 1));   /* normalised to [2^30, 2^31) */
}

void fxp_project(const fx_pipeline *p, const fx_clip_vertex *v, fx_raster_vertex *out,
                 int32_t *fine_x, int32_t *fine_y)
{
    int n;
    int64_t r = recip_norm(v->w < FX_PIPELINE_W_MIN ? FX_PIPELINE_W_MIN : v->w, &n);
    /* x/w, y/w with 24 fraction bits; z/w with 28 (|z/w| <= 1 after clipping). */
    int64_t ndc_x = round_shift((int64_t)v->x * r, 38 - n);
    int64_t ndc_y = round_shift((int64_t)v->y * r, 38 - n);
    int64_t ndc_z = round_shift((int64_t)v->z * r, 34 - n);
    /* Pixels * 4096: offset = ndc * size/2 * 4096 = ndc * size * 2048. */
    int64_t fx64 = p->center_x + round_shift(ndc_x * (p->viewport.width * 2048), 24);
    int64_t fy64 = p->center_y - round_shift(ndc_y * (p->viewport.height * 2048), 24);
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
    /* depth = near + (ndc_z + 1) / 2 * (far - near), in Q16.16 depth units. */
    d = p->depth_near + round_shift((ndc_z + ((int64_t)1 << 28)) * (p->depth_far - p->depth_near), 29);
    if (d < 0)
        d = 0;
    if (d > (int64_t)65535 * 65536)
        d = (int64_t)65535 * 65536;

    out->x = (int32_t)round_shift(fx, 8);   /* 1/4096 px -> 1/16 px, to nearest */
    out->y = (int32_t)round_shift(fy, 8);
    out->z = (uint32_t)d;
    out->w = v->w < FX_PIPELINE_W_MIN ? FX_PIPELINE_W_MIN : v->w;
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
