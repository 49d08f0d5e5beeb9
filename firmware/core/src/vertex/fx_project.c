/*
 * fx_project.c — perspective divide, viewport transform, snapping, depth mapping: the
 * general form, for every vertex that needs no clipping (fx_pipeline.c projects the
 * vertices inside the view volume with a fast form of the same definition).
 *
 * The definition (fx_pipeline.h), every step exact, so every core gives the same bits:
 *   1 / w ~ y 2^(s - 57), s = clz(w) - 3, y = floor(2^(57 - s) / w)   (fx__recip29 of
 *       math/fx_arith.h; y in [2^28, 2^29], relative error < 2^-28);
 *   ndc_c = floor(c y / 2^(27 - s)) for c = x, y, z: c / w with 30 fraction bits;
 *   fine_x = centre_x + floor((ndc_x W + 2^18) / 2^19),
 *   fine_y = centre_y + floor((-ndc_y H + 2^18) / 2^19)   (1/4096 px, W x H the viewport,
 *       clamped to the guard band), snapped = (fine + 128) >> 8;
 *   t = clamp(ndc_z, -2^30, 2^30) + 2^30,
 *   depth = near + floor((t (far - near) + 2^30) / 2^31)   (Q16.16 depth units, clamped to
 *       0 .. 65535 << 16).
 * The 64-bit products and shifts are composed of 32-bit ones on ARMv6-M (math/fx_arith.h).
 */
#include "math/fx_arith.h"
#include "vertex/fx_pipeline_internal.h"

#define GUARD_FINE ((int64_t)FX_GUARD_PX * 4096)

static int64_t clamp64(int64_t v, int64_t lo, int64_t hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* floor((n k + 2^18) / 2^19) for |n| <= 2^46, |k| <= 4096: the viewport scale of ndc. */
static int64_t scale19(int64_t n, int32_t k)
{
    const int32_t hi = (int32_t)fx__sar64(n, 16);              /* |hi| <= 2^30 */
    const int32_t lo = (int32_t)((uint32_t)n & 0xFFFFu);
    return fx__sar64(fx__smul(hi, k) + ((lo * k + (1 << 18)) >> 16), 3); /* |lo k| < 2^28 */
}

uint32_t fx__pipe_depth(const fx_pipeline *p, uint32_t t)
{
    /* |far - near| < 2^32 (far < near reverses the range), t <= 2^31: the product < 2^63 */
    const int64_t range = p->depth_far - p->depth_near;
    const int64_t m = (int64_t)fx__umul(t, (uint32_t)(range < 0 ? -range : range));
    const int64_t d = p->depth_near + fx__round_shift64(range < 0 ? -m : m, 31);
    return (uint32_t)clamp64(d, 0, (int64_t)65535 * 65536);
}

/* ndc = floor(c y / 2^sh), clamped to +-lim. */
static FX_SPEED_INLINE int64_t ndc_of(int32_t c, int32_t y, int sh, int64_t lim)
{
    return clamp64(fx__sar64(fx__smul(c, y), sh), -lim, lim);
}

void fx__pipe_project(const fx_pipeline *p, const fx_clip_vertex *v, fx_raster_vertex *out,
                      int32_t *fine_x, int32_t *fine_y)
{
    const fx32 w = v->w < FX_PIPELINE_W_MIN ? FX_PIPELINE_W_MIN : v->w;
    const int64_t lim = (int64_t)1 << 46;  /* far beyond the guard band: only a bad input */
    int s;
    const int32_t y = (int32_t)fx__recip29((uint32_t)w, &s);
    const int sh = 27 - s;                  /* 3 .. 29 */
    const int64_t ndc_x = ndc_of(v->x, y, sh, lim);
    const int64_t ndc_y = ndc_of(v->y, y, sh, lim);
    const int64_t ndc_z = ndc_of(v->z, y, sh, (int64_t)1 << 30);
    /* Cut points carry rounding that 1/w magnifies when w is tiny; never hand the
     * rasteriser a coordinate outside its guard band (that would drop the primitive). */
    const int32_t fx = (int32_t)clamp64(p->center_x + scale19(ndc_x, p->viewport.width),
                                        -GUARD_FINE, GUARD_FINE);
    const int32_t fy = (int32_t)clamp64(p->center_y + scale19(ndc_y, -p->viewport.height),
                                        -GUARD_FINE, GUARD_FINE);

    out->x = (fx + 128) >> 8;   /* 1/4096 px -> 1/16 px, to nearest (ties up) */
    out->y = (fy + 128) >> 8;
    out->z = fx__pipe_depth(p, (uint32_t)(ndc_z + ((int64_t)1 << 30)));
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
