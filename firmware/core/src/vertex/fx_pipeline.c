/*
 * fx_pipeline.c — the vertex stage's state, the MVP transform, the post-transform
 * vertex cache, and primitive assembly (lists, strips, fans, lines, points).
 *
 * The per-vertex work (transform()) has a fast form for the common case and falls back to
 * the general one, with the same bits: the transform's exact sums from 32-bit words
 * (ARMv6-M) or int64 sums that cannot overflow, for coordinates and an MVP in range
 * (mvp_changed), else split products with saturation (dot4); the projection of a vertex
 * inside the view volume with 32-bit words (project_fast), else fx_clip.c's outcode and
 * fx_project.c's general projection. tests/unit/test_pipeline_project.cpp and
 * test_pipeline_halves.cpp (the ARMv6-M forms on the host) check both against the exact
 * definitions. FX_CONFIG_FAST_TRANSFORM=0 leaves the fast forms out, FX_CONFIG_FAST_PATHS=0
 * the inline assembly of indexed lists (fx_config.h): the same bits from less code.
 */
#include <string.h>

#include "frame/fx_frame_internal.h"
#include "math/fx_arith.h"
#include "raster/fx_raster_internal.h"
#include "vertex/fx_pipeline_internal.h"

static void mat_identity(fx_mat4 *m)
{
    int i;
    for (i = 0; i < 16; i++)
        m->m[i] = (i % 5 == 0) ? FX_ONE : 0;
}

static uint32_t abs32(fx32 v)
{
    return v < 0 ? 0u - (uint32_t)v : (uint32_t)v;
}

#if !FX_MUL_HALVES
/* int64 values kept in two words of the pipeline (4-byte aligned: LDRD on ARMv7-M). */
static void put64(int32_t *w, int64_t v)
{
    memcpy(w, &v, sizeof v);
}

static int64_t get64(const int32_t *w)
{
    int64_t v;
    memcpy(&v, w, sizeof v);
    return v;
}
#endif

/* The fast transform's data for the current MVP (see transform_fast). */
static void mvp_changed(fx_pipeline *p)
{
    const fx32 *m = p->mvp.m;
    int r;
    if (!FX_CONFIG_FAST_TRANSFORM)
        return; /* no transform_fast */
#if FX_MUL_HALVES
    /* Per row: the coarse elements m >> a, |m >> a| <= 2^12, and the translation's low
     * word t 2^16 + 2^15. Coordinates are taken while |x >> b| <= 2^12 (b = 16 - a),
     * translations while below 2^30. */
    uint32_t mmax = 0, tmax = 0;
    int j, mu, a;
    for (r = 0; r < 4; r++) {
        for (j = 0; j < 3; j++)
            if (abs32(m[4 * j + r]) > mmax)
                mmax = abs32(m[4 * j + r]);
        if (abs32(m[12 + r]) > tmax)
            tmax = abs32(m[12 + r]);
    }
    mu = mmax ? 32 - fx__clz32(mmax) : 0;  /* |m| < 2^mu */
    a = mu > 12 ? mu - 12 : 0;
    p->xf_shift = -1;
    p->xf_bound = 0;
    if (a > 16 || tmax >= (1u << 30))
        return;
    p->xf_shift = 16 - a;
    for (r = 0; r < 4; r++) {
        for (j = 0; j < 3; j++)
            p->xf[3 * r + j] = m[4 * j + r] >> a;
        p->xf[12 + r] = (int32_t)(((uint32_t)m[12 + r] << 16) + 0x8000u);
    }
#else
    /* Per row the translation t 2^16 + 2^15 (int64). Coordinates are taken while
     * |x| <= 2^e (e <= 30) with every row's sum inside (-2^47, 2^47): no overflow, no
     * saturation. */
    int e = 30;
    for (r = 0; r < 4; r++) {
        const uint64_t sum = (uint64_t)abs32(m[r]) + abs32(m[4 + r]) + abs32(m[8 + r]);
        const uint64_t room = ((uint64_t)1 << 47) - 1 - 0x8000 - (uint64_t)abs32(m[12 + r]) * 65536;
        p->xf[5 * r] = m[r];
        p->xf[5 * r + 1] = m[4 + r];
        p->xf[5 * r + 2] = m[8 + r];
        put64(&p->xf[5 * r + 3], (int64_t)m[12 + r] * 65536 + 0x8000);
        while (e >= 0 && sum > (room >> e))   /* sum 2^e <= room */
            e--;
    }
    /* the test of transform_fast: ((c + xf_bound) >> xf_shift) == 0 for each c; with no
     * room (e < 0) only (0, 0, 0) passes, whose sum t 2^16 + 2^15 always fits */
    p->xf_bound = e >= 0 ? (int32_t)((uint32_t)1 << e) : 0;
    p->xf_shift = e >= 0 ? e + 1 : 0;
#endif
}

/* k = (guard - |centre|) / (size / 2) in Q16.16: the NDC value that reaches the guard
 * band's edge from a viewport of that size and centre (c2, size in px, c2 = 2 * centre).
 * 0 when the centre itself is too far out. (g2 - |c2|) < 2^15: a 32-bit divide. */
static int32_t guard_k(int32_t c2, int32_t size)
{
    const int32_t g2 = 2 * (FX_GUARD_PX - 2);               /* 2 px spare for rounding */
    int32_t k;
    if (c2 < 0)
        c2 = -c2;
    if (c2 >= g2)
        return 0;
    k = (g2 - c2) * 65536 / size;
    return k > FX_INT(16000) ? FX_INT(16000) : k;
}

/* The frame's guard band, as planes |x| <= k*w around the viewport centre. */
static fx_status update_viewport(fx_pipeline *p, const fx_viewport *vp)
{
    int32_t kx, ky;
    if (vp->width < 1 || vp->height < 1 || vp->width > 4096 || vp->height > 4096 ||
        vp->x < -FX_GUARD_PX || vp->x > FX_GUARD_PX || vp->y < -FX_GUARD_PX || vp->y > FX_GUARD_PX)
        return FX_ERR_RANGE;
    kx = guard_k(2 * vp->x + vp->width, vp->width);
    ky = guard_k(2 * vp->y + vp->height, vp->height);
    if (kx < FX_ONE / 16 || ky < FX_ONE / 16)
        return FX_ERR_RANGE;
    /* A viewport edge inside the frame: clip to the view volume on that axis (k = 1),
     * as GL does, so nothing spills out of the viewport. The rasteriser has no scissor. */
    if ((vp->x > 0 || vp->x + vp->width < p->frame_w) && kx > FX_ONE)
        kx = FX_ONE;
    if ((vp->y > 0 || vp->y + vp->height < p->frame_h) && ky > FX_ONE)
        ky = FX_ONE;
    p->viewport = *vp;
    p->guard_kx = kx;
    p->guard_ky = ky;
    p->center_x = (2 * vp->x + vp->width) * 2048;    /* |.| < 2^14 * 2048: fits */
    p->center_y = (2 * vp->y + vp->height) * 2048;
    p->proj_fast = kx >= FX_ONE && ky >= FX_ONE;
    {
        /* snapped = (fine + 128) >> 8 with fine = centre + floor((ndc k + 2^18) / 2^19):
         * floor((ndc k + (8 (centre + 128) + 4) 2^16) / 2^27) */
        const int32_t cx = 8 * (p->center_x + 128) + 4, cy = 8 * (p->center_y + 128) + 4;
#if FX_MUL_HALVES
        p->proj_k[0] = vp->width;
        p->proj_k[1] = -vp->height;
        p->proj_c[0] = cx;
        p->proj_c[1] = cy;
#else
        p->proj_k[0] = vp->width * 32;  /* the same / 2^32 */
        p->proj_k[1] = -vp->height * 32;
        put64(&p->proj_c[0], (int64_t)cx * ((int64_t)1 << 21));
        put64(&p->proj_c[2], (int64_t)cy * ((int64_t)1 << 21));
#endif
    }
    return FX_OK;
}

fx_status fx_pipeline_init(fx_pipeline *p, fx_context *ctx,
                           fx_pipeline_vertex *scratch, uint32_t scratch_slots)
{
    fx_viewport vp;
    if (!p || !ctx || (scratch && scratch_slots == 0))
        return FX_ERR_ARG;
    memset(p, 0, sizeof *p);
    p->ctx = ctx;
    mat_identity(&p->mvp);
    mvp_changed(p);
    p->frame_w = ctx->width;
    p->frame_h = ctx->height;
    p->depth_near = 0;
    p->depth_far = (int64_t)65535 * 65536;
    p->depth_default = 1;
    p->color[0] = p->color[1] = p->color[2] = p->color[3] = 255;
    p->cache = scratch;
    p->cache_slots = scratch ? scratch_slots : 0;
    {
        uint32_t k; /* every slot empty: the draw calls' generations then start at 1 */
        for (k = 0; k < p->cache_slots; k++)
            p->cache[k].tag = 0;
    }
    vp.x = 0;
    vp.y = 0;
    vp.width = p->frame_w;
    vp.height = p->frame_h;
    return update_viewport(p, &vp);
}

void fx_pipeline_set_mvp(fx_pipeline *p, const fx_mat4 *mvp)
{
    if (p && mvp) {
        p->mvp = *mvp;
        mvp_changed(p);
    }
}

void fx_pipeline_set_matrices(fx_pipeline *p, const fx_mat4 *proj, const fx_mat4 *view,
                              const fx_mat4 *model)
{
    fx_mat4 id;
    if (!p)
        return;
    mat_identity(&id);
    fx_mat4_mvp(&p->mvp, proj ? proj : &id, view ? view : &id, model ? model : &id);
    mvp_changed(p);
}

fx_status fx_pipeline_set_viewport(fx_pipeline *p, const fx_viewport *vp)
{
    if (!p || !vp)
        return FX_ERR_ARG;
    return update_viewport(p, vp);
}

fx_status fx_pipeline_set_depth_range(fx_pipeline *p, fx32 near_q16, fx32 far_q16)
{
    if (!p)
        return FX_ERR_ARG;
    if (near_q16 < 0 || near_q16 > FX_ONE || far_q16 < 0 || far_q16 > FX_ONE)
        return FX_ERR_RANGE;
    /* Q16.16 depth units: value * 65535 (FX_ONE -> 65535 << 16). */
    p->depth_near = (int64_t)near_q16 * 65535;
    p->depth_far = (int64_t)far_q16 * 65535;
    p->depth_default = p->depth_near == 0 && p->depth_far == (int64_t)65535 * 65536;
    return FX_OK;
}

void fx_pipeline_set_color(fx_pipeline *p, uint8_t r, uint8_t g, uint8_t b, uint8_t a)
{
    if (!p)
        return;
    p->color[0] = r;
    p->color[1] = g;
    p->color[2] = b;
    p->color[3] = a;
}

/* ---- The transform: clip = MVP (x, y, z, 1), each row's exact sum rounded once. ---- */

/* Sum of four Q16.16 x Q16.16 products, rounded once to Q16.16 and saturated. Each
 * product is split so the int64 sum cannot overflow, whatever the inputs. */
static fx32 dot4(fx32 m0, fx32 x, fx32 m1, fx32 y, fx32 m2, fx32 z, fx32 m3)
{
#if FX_MUL_HALVES
    /* ARMv6-M: the exact sum S = m0 x + m1 y + m2 z + m3 2^16 + 2^15 in three 32-bit words
     * w2:w1:w0 (two's complement, carries by comparison), then floor(S / 2^16): the same
     * bits, without the 64-bit temporaries gcc keeps on the stack there */
    const fx32 a[3] = {m0, m1, m2}, b[3] = {x, y, z};
    uint32_t w0 = ((uint32_t)m3 << 16) + 0x8000u, w1 = (uint32_t)(m3 >> 16), w2 = (uint32_t)(m3 >> 31);
    int i;
    for (i = 0; i < 3; i++) {
        const uint64_t p = (uint64_t)fx_mul64(a[i], b[i]);
        const uint32_t lo = (uint32_t)p, hi = (uint32_t)(p >> 32);
        uint32_t c;
        w0 += lo;
        c = w0 < lo;
        w1 += c;
        c = w1 < c;
        w1 += hi;
        c += w1 < hi;
        w2 += (uint32_t)((int32_t)hi >> 31) + c;
    }
    /* S / 2^16 fits int32 when S is in [-2^47, 2^47), else saturate by its sign */
    if (w2 == 0 ? w1 < 0x8000u : (w2 == 0xFFFFFFFFu && w1 >= 0xFFFF8000u))
        return (fx32)((w1 << 16) | (w0 >> 16));
    return (int32_t)w2 < 0 ? INT32_MIN : INT32_MAX;
#else
    int64_t p0 = fx_mul64(m0, x), p1 = fx_mul64(m1, y), p2 = fx_mul64(m2, z);
    int64_t hi = (p0 >> 16) + (p1 >> 16) + (p2 >> 16) + (int64_t)m3;   /* m3 * 1.0 */
    int64_t lo = (p0 & 0xffff) + (p1 & 0xffff) + (p2 & 0xffff);
    int64_t s = hi + ((lo + 0x8000) >> 16);
    if (s > INT32_MAX) return INT32_MAX;
    if (s < INT32_MIN) return INT32_MIN;
    return (fx32)s;
#endif
}

static FX_NOINLINE void transform_general(const fx_pipeline *p, const fx32 *pos, fx32 c[4])
{
    const fx32 *m = p->mvp.m;
    int r;
    for (r = 0; r < 4; r++)
        c[r] = dot4(m[r], pos[0], m[4 + r], pos[1], m[8 + r], pos[2], m[12 + r]);
}

/* The same bits for the coordinates mvp_changed() allows; 0 (c untouched) for others. */
static FX_INLINE int transform_fast(const fx_pipeline *p, const fx32 *pos, fx_pipeline_vertex *e)
{
    const fx32 *m = p->mvp.m;
    const fx32 x = pos[0], y = pos[1], z = pos[2];
#if FX_MUL_HALVES
    /* 32-bit multiplies only. The row's exact sum S = m0 x + m1 y + m2 z + t 2^16 + 2^15
     * is known modulo 2^32 from the low words of the products (L), and to within 2^15
     * from the coarse products (A: with a + b = 16 and |m >> a|, |x >> b| <= 2^12,
     * |m x / 2^16 - (m >> a)(x >> b)| < 2^13 + 1 per term), so floor(S / 2^16) is A plus
     * the signed 16-bit difference of L >> 16 and A. |A| < 2^30 + 3 2^24: no saturation.
     * Two passes (L, then A), so that Thumb-1's eight low registers hold each. */
    const int32_t *k = p->xf;
    const int b = p->xf_shift;
    int32_t xh, yh, zh, A;
    uint32_t L0, L1, L2, L3;
    if (b < 0)
        return 0;
    xh = x >> b;
    yh = y >> b;
    zh = z >> b;
    /* each of x >> (b + 12) .. in {-1, 0} */
    if ((uint32_t)(((xh >> 12) + 1) | ((yh >> 12) + 1) | ((zh >> 12) + 1)) > 1u)
        return 0;
    L0 = (uint32_t)m[0] * (uint32_t)x + (uint32_t)m[4] * (uint32_t)y + (uint32_t)m[8] * (uint32_t)z + (uint32_t)k[12];
    L1 = (uint32_t)m[1] * (uint32_t)x + (uint32_t)m[5] * (uint32_t)y + (uint32_t)m[9] * (uint32_t)z + (uint32_t)k[13];
    L2 = (uint32_t)m[2] * (uint32_t)x + (uint32_t)m[6] * (uint32_t)y + (uint32_t)m[10] * (uint32_t)z + (uint32_t)k[14];
    L3 = (uint32_t)m[3] * (uint32_t)x + (uint32_t)m[7] * (uint32_t)y + (uint32_t)m[11] * (uint32_t)z + (uint32_t)k[15];
    A = k[0] * xh + k[1] * yh + k[2] * zh + m[12];
    e->cx = A + ((int32_t)(((L0 >> 16) - (uint32_t)A) << 16) >> 16);
    A = k[3] * xh + k[4] * yh + k[5] * zh + m[13];
    e->cy = A + ((int32_t)(((L1 >> 16) - (uint32_t)A) << 16) >> 16);
    A = k[6] * xh + k[7] * yh + k[8] * zh + m[14];
    e->cz = A + ((int32_t)(((L2 >> 16) - (uint32_t)A) << 16) >> 16);
    A = k[9] * xh + k[10] * yh + k[11] * zh + m[15];
    e->out.w = A + ((int32_t)(((L3 >> 16) - (uint32_t)A) << 16) >> 16);
    return 1;
#else
    /* The int64 sums, which the bound keeps inside (-2^47, 2^47). */
    /* -2^e <= x, y, z < 2^e: (c + 2^e) < 2^(e+1) unsigned, xf_bound = 2^e */
    const uint32_t bias = (uint32_t)p->xf_bound;
    if ((((uint32_t)x + bias) | ((uint32_t)y + bias) | ((uint32_t)z + bias)) >> p->xf_shift)
        return 0;
    {
        const int32_t *row = p->xf;   /* rows: m0, m1, m2, translation (int64) */
        e->cx = (fx32)((get64(row + 3) + (int64_t)row[0] * x + (int64_t)row[1] * y +
                        (int64_t)row[2] * z) >> 16);
        e->cy = (fx32)((get64(row + 8) + (int64_t)row[5] * x + (int64_t)row[6] * y +
                        (int64_t)row[7] * z) >> 16);
        e->cz = (fx32)((get64(row + 13) + (int64_t)row[10] * x + (int64_t)row[11] * y +
                        (int64_t)row[12] * z) >> 16);
        e->out.w = (fx32)((get64(row + 18) + (int64_t)row[15] * x + (int64_t)row[16] * y +
                           (int64_t)row[17] * z) >> 16);
    }
    (void)m;
    return 1;
#endif
}

/* ---- The fast projection: fx__pipe_project's bits for a vertex inside the view volume
 * (w in [16, 2^29), |x|, |y|, |z| <= w) when the guard band holds the view volume: then
 * s >= 0, every ndc is within +-2^30 and no clamp applies, so 32-bit words suffice. ---- */

/* floor(a b / 2^32) for b >= 2^31. */
static FX_INLINE int32_t mulhi_top(int32_t a, uint32_t b)
{
#if FX_MUL_HALVES
    return fx__mulhi_su(a, b);
#else
    return (int32_t)(((int64_t)a * (int32_t)b) >> 32) + a;   /* b - 2^32 signed */
#endif
}

/* The snapped coordinate floor((n k + c 2^16) / 2^27), |n| <= 2^30, |k| <= 4096
 * (update_viewport: proj_k, proj_c). */
static FX_INLINE int32_t snap_fast(int32_t n, const fx_pipeline *p, int axis)
{
#if FX_MUL_HALVES
    const int32_t k = p->proj_k[axis];
    return ((n >> 16) * k + (((int32_t)((uint32_t)n & 0xFFFFu) * k) >> 16) + p->proj_c[axis]) >> 11;
#else
    return (int32_t)((get64(&p->proj_c[2 * axis]) + (int64_t)n * p->proj_k[axis]) >> 32);
#endif
}

static FX_INLINE int inside_view(fx32 x, fx32 y, fx32 z, fx32 w)
{
    /* -w <= c <= w as (c + w) <= 2w unsigned (w >= 0) */
    const uint32_t uw = (uint32_t)w, w2 = uw << 1;
    return uw - (uint32_t)FX_PIPELINE_W_MIN < (1u << 29) - (uint32_t)FX_PIPELINE_W_MIN &&
           (uint32_t)x + uw <= w2 && (uint32_t)y + uw <= w2 && (uint32_t)z + uw <= w2;
}

/* The projection of e (clip coordinates stored) given y, s of fx__recip29 (s >= 0, 8 y <
 * 2^32): ndc = c y / 2^(27 - s) = (c 2^(s + 2)) (8 y) / 2^32 with |c 2^(s + 2)| <= 2^31,
 * the high word of one 32 x 32 product. One coordinate at a time, so that few values are
 * live (Thumb-1 has eight low registers). */
#if FX_HAVE_DIV64   /* a 64-bit core: the definition's own product and shift (r = y) */
#define FAST_NDC(c) ((int32_t)(((int64_t)(c) * (int32_t)r) >> (27 - s)))
#else               /* r = 8 y */
#define FAST_NDC(c) mulhi_top((int32_t)((uint32_t)(c) << (s + 2)), r)
#endif
static FX_INLINE void project_fast(const fx_pipeline *p, fx_pipeline_vertex *e, uint32_t r,
                                   int s)
{
    uint32_t t;
    e->out.x = snap_fast(FAST_NDC(e->cx), p, 0);
    e->out.y = snap_fast(FAST_NDC(e->cy), p, 1);
    t = (uint32_t)FAST_NDC(e->cz) + (1u << 30); /* 0 .. 2^31 */
    /* range [0, 1]: t (2^32 - 2^16) / 2^31 rounded = 2t + floor((2^14 - t) / 2^15) */
    e->out.z = p->depth_default ? (t << 1) + (uint32_t)((int32_t)(16384u - t) >> 15)
                                : fx__pipe_depth(p, t);
}

/* Vertices outside the view volume: outcode, and the general projection if unclipped. */
static FX_NOINLINE void entry_general(const fx_pipeline *p, fx_pipeline_vertex *e)
{
    fx_clip_vertex v;
    v.x = e->cx;
    v.y = e->cy;
    v.z = e->cz;
    v.w = e->out.w;
    v.r = e->out.r;
    v.g = e->out.g;
    v.b = e->out.b;
    v.a = e->out.a;
    v.u = e->out.u;
    v.v = e->out.v;
    fx__pipe_entry_from_clip(p, &v, e);
}

/* The cache tag, colour and uv of vertex i. */
static FX_INLINE void attributes(const fx_pipeline *p, const fx_vertex_arrays *va, uint32_t i,
                                 fx_pipeline_vertex *e)
{
    const uint8_t *col = va->color ? va->color + 4 * (size_t)i : p->color;
    e->tag = FXP_TAG(p, i);
#if FX_ARCH_ARMV6M   /* no unaligned loads: bytes (memcpy would be a call) */
    e->out.r = col[0];
    e->out.g = col[1];
    e->out.b = col[2];
    e->out.a = col[3];
#else
    memcpy(&e->out.r, col, 4);   /* r, g, b, a */
#endif
    if (va->uv) {
        e->out.u = va->uv[2 * (size_t)i];
        e->out.v = va->uv[2 * (size_t)i + 1];
    } else {
        e->out.u = 0;
        e->out.v = 0;
    }
}

/* Vertex i the general way: a coordinate or the MVP out of the fast transform's range. */
static FX_NOINLINE void transform_slow(const fx_pipeline *p, const fx_vertex_arrays *va,
                                        uint32_t i, fx_pipeline_vertex *e)
{
    fx32 c[4];
    transform_general(p, va->position + 3 * (size_t)i, c);
    e->cx = c[0];
    e->cy = c[1];
    e->cz = c[2];
    e->out.w = c[3];
    attributes(p, va, i, e);
    entry_general(p, e);
}

/* Transforms vertex i of va into cache entry e: clip coordinates, attributes, outcode and
 * projection. Kept out of line so the cache look-ups that call it inline into the loops. */
static FX_NOINLINE void transform(const fx_pipeline *p, const fx_vertex_arrays *va, uint32_t i,
                                   fx_pipeline_vertex *e)
{
    if (!FX_CONFIG_FAST_TRANSFORM || !transform_fast(p, va->position + 3 * (size_t)i, e)) {
        transform_slow(p, va, i, e);
        return;
    }
    attributes(p, va, i, e);
    if (p->proj_fast && inside_view(e->cx, e->cy, e->cz, e->out.w)) {
        int s;
        const uint32_t y = fx__recip29((uint32_t)e->out.w, &s);  /* s >= 0 here */
#if FX_HAVE_DIV64
        e->outcode = 0;
        project_fast(p, e, y, s);
        return;
#else
        const uint32_t r8 = y << 3;
        if (r8) {   /* else 8 y = 2^32 (w = 2^k): left to the general form */
            e->outcode = 0;
            project_fast(p, e, r8, s);
            return;
        }
#endif
    }
    entry_general(p, e);
}

fx_status fx_pipeline_transform_vertex(const fx_pipeline *p, const fx_vertex_arrays *va,
                                       uint32_t i, fx_clip_vertex *out)
{
    fx_pipeline_vertex e;   /* the draw calls' own path (it projects too: no matter) */
    if (!p || !va || !va->position || !out)
        return FX_ERR_ARG;
    if (i >= va->count)
        return FX_ERR_RANGE;
    transform(p, va, i, &e);
    out->x = e.cx;
    out->y = e.cy;
    out->z = e.cz;
    out->w = e.out.w;
    out->r = e.out.r;
    out->g = e.out.g;
    out->b = e.out.b;
    out->a = e.out.a;
    out->u = e.out.u;
    out->v = e.out.v;
    return FX_OK;
}

fx_status fx_pipeline_project(const fx_pipeline *p, const fx_clip_vertex *v,
                              fx_raster_vertex *out, int32_t *fine_x, int32_t *fine_y)
{
    if (!p || !v || !out)
        return FX_ERR_ARG;
    if (fx__pipe_outcode(p, v) & FX_CLIP_MASK)
        return FX_ERR_RANGE;
    fx__pipe_project(p, v, out, fine_x, fine_y);
    return FX_OK;
}

/* A draw call's view of the vertex cache. */
typedef struct fetcher {
    fx_pipeline *p;
    const fx_vertex_arrays *va;
    const uint16_t *indices;
    uint32_t slot_mask;      /* direct mapping when all vertices fit: mask unused */
    int direct;
    fx_pipeline_vertex tmp[3];
} fetcher;

static fx_status fetcher_begin(fetcher *f, fx_pipeline *p, const fx_vertex_arrays *va,
                               const uint16_t *indices, uint32_t count)
{
    uint32_t k, used;
    if (!p || !va || !va->position)
        return FX_ERR_ARG;
    if (indices) {
        if (!fx__indices_below(indices, count, va->count))
            return FX_ERR_RANGE;
    } else if (count > va->count) {
        return FX_ERR_RANGE;
    }
    f->p = p;
    f->va = va;
    f->indices = indices;
    f->direct = p->cache && va->count <= p->cache_slots;
    f->slot_mask = 0;
    used = 0;
    if (p->cache) {
        if (f->direct) {
            used = va->count;
        } else {
            uint32_t pow2 = 1;
            while (pow2 <= p->cache_slots / 2)
                pow2 *= 2;
            f->slot_mask = pow2 - 1;
            used = pow2;
        }
        /* a new generation of tags invalidates every slot at once; the slots are cleared
         * only when the 15-bit generation wraps */
        if (++p->tag_gen >= 0x8000u) {
            p->tag_gen = 1;
            for (k = 0; k < p->cache_slots; k++)
                p->cache[k].tag = 0;
        }
        p->tag_base = (p->tag_gen << 17) + 1u;
        (void)used;
    }
    return FX_OK;
}

/* The transformed vertex for element k of the draw (tmp_slot: 0..2, used without cache). */
static const fx_pipeline_vertex *fetch(fetcher *f, uint32_t k, int tmp_slot)
{
    uint32_t i = f->indices ? f->indices[k] : k;
    fx_pipeline_vertex *e;
    if (!f->p->cache) {
        e = &f->tmp[tmp_slot];
        transform(f->p, f->va, i, e);
        return e;
    }
    e = &f->p->cache[f->direct ? i : (i & f->slot_mask)];
    if (e->tag != FXP_TAG(f->p, i))
        transform(f->p, f->va, i, e);
    return e;
}

/* Makes sure a vertex fetched earlier was not evicted by a later fetch of the same
 * primitive (possible only when the cache is smaller than the mesh). */
static const fx_pipeline_vertex *refetch(fetcher *f, const fx_pipeline_vertex *e, uint32_t k,
                                         int tmp_slot)
{
    uint32_t i = f->indices ? f->indices[k] : k;
    if (!f->p->cache || e->tag == FXP_TAG(f->p, i))
        return e;
    transform(f->p, f->va, i, &f->tmp[tmp_slot]);
    return &f->tmp[tmp_slot];
}

/* The cache slot of vertex i when the whole mesh fits (direct mapping), filled on first use. */
static const fx_pipeline_vertex *direct(fetcher *f, uint32_t i)
{
    fx_pipeline_vertex *e = &f->p->cache[i];
    if (e->tag != FXP_TAG(f->p, i))
        transform(f->p, f->va, i, e);
    return e;
}

/* A trivially accepted triangle: its vertices are inside the guard band (no clip bit), so
 * only culling is left before the raster stage; most triangles culled end here. */
static FX_INLINE void accept(fx_context *ctx, const fx_pipeline_vertex *a, const fx_pipeline_vertex *b,
                             const fx_pipeline_vertex *c)
{
    const int64_t area2 = fx__area2(&a->out, &b->out, &c->out);
    if (!fx__culled(ctx, area2))
        fx__raster_triangle_kept(ctx, &a->out, &b->out, &c->out, area2);
}

static void emit_triangle(fetcher *f, uint32_t ka, uint32_t kb, uint32_t kc)
{
    const fx_pipeline_vertex *a, *b, *c;
    if (f->direct) {
        /* The common case: no evictions possible. */
        const uint16_t *ix = f->indices;
        a = direct(f, ix ? ix[ka] : ka);
        b = direct(f, ix ? ix[kb] : kb);
        c = direct(f, ix ? ix[kc] : kc);
    } else {
        a = fetch(f, ka, 0);
        b = fetch(f, kb, 1);
        c = fetch(f, kc, 2);
        a = refetch(f, a, ka, 0);
        b = refetch(f, b, kb, 1);
    }
    /* Trivial accept inline (most triangles); clipping and rejects in fx_clip.c. */
    if (!((a->outcode | b->outcode | c->outcode) & (FX_CLIP_MASK | FX_VIEW_ALL)))
        accept(f->p->ctx, a, b, c);
    else
        fx__pipe_triangle(f->p, a, b, c);
}

static void emit_line(fetcher *f, uint32_t ka, uint32_t kb)
{
    const fx_pipeline_vertex *a = fetch(f, ka, 0);
    const fx_pipeline_vertex *b = fetch(f, kb, 1);
    a = refetch(f, a, ka, 0);
    fx__pipe_line(f->p, a, b);
}

/* The hot loop of an indexed list: everything in registers. Vertex i lives in slot
 * i & mask (mask all ones when the whole mesh fits); a triangle whose third vertex evicted
 * one of the first two (only possible with a smaller cache) takes the general path. */
/* cull_back: the state culls back faces (a constant of each copy): a triangle is then kept
 * when area2 < 0, one 64-bit sign test (fx__culled's other cases have their own copy). */
static FX_INLINE void draw_indexed(fetcher *f, const uint16_t *ix, uint32_t count, uint32_t mask,
                                   const int may_evict, const int cull_back)
{
    fx_pipeline *const p = f->p;
    const fx_vertex_arrays *const va = f->va;
    fx_pipeline_vertex *const cache = p->cache;
    fx_context *const ctx = p->ctx;
    const uint32_t base = p->tag_base;
    /* With the whole mesh in the cache (no eviction: slot i holds vertex i) the loop tags a
     * slot it fills with the draw call's generation only, base - 1 (over transform's
     * FXP_TAG): no index to add per look-up. It equals no FXP_TAG (index + 1 >= 1) and no
     * other draw call's tag. */
#define TAG_OF(i) (may_evict ? base + (i) : base - 1u)
#define FILL(i, e)                          \
    do {                                    \
        transform(p, va, i, e);             \
        if (!may_evict)                     \
            (e)->tag = base - 1u;           \
    } while (0)
    const uint16_t *const first = ix, *const last = count >= 3 ? ix + count - 2 : ix; /* triangles start below */
    for (; ix < last; ix += 3) {
        const uint32_t ia = ix[0], ib = ix[1], ic = ix[2];
        fx_pipeline_vertex *a = &cache[ia & mask], *b = &cache[ib & mask], *c = &cache[ic & mask];
        int moved = 0; /* a later vertex was transformed: it may have taken an earlier one's slot */
        if (a->tag != TAG_OF(ia))
            FILL(ia, a);
        if (b->tag != TAG_OF(ib)) {
            FILL(ib, b);
            moved = 1;
        }
        if (c->tag != TAG_OF(ic)) {
            FILL(ic, c);
            moved = 1;
        }
        /* a slot is written only by the transform of a vertex that maps to it: a later
         * vertex can have evicted an earlier one only if their slots are the same (equal
         * indices too, then: the general path gives the same) */
        if (may_evict && moved && (a == c || b == c || a == b)) {
            const uint32_t k = (uint32_t)(ix - first);
            emit_triangle(f, k, k + 1, k + 2);
        } else if (!((a->outcode | b->outcode | c->outcode) & (FX_CLIP_MASK | FX_VIEW_ALL))) {
            if (cull_back) {
                const fx_raster_vertex *const ra = &a->out, *const rb = &b->out, *const rc = &c->out;
                const int64_t area2 = fx__area2(ra, rb, rc);
                if (area2 < 0) /* = !fx__culled(ctx, area2) for FX_CULL_BACK */
                    fx__raster_triangle_kept(ctx, ra, rb, rc, area2);
            } else {
                accept(ctx, a, b, c);
            }
        } else {
            fx__pipe_triangle(p, a, b, c);
        }
    }
#undef FILL
#undef TAG_OF
}

fx_status fx_draw_triangles(fx_pipeline *p, const fx_vertex_arrays *va,
                            const uint16_t *indices, uint32_t count)
{
    fetcher f;
    uint32_t k;
    fx_status s = fetcher_begin(&f, p, va, indices, count);
    if (s != FX_OK)
        return s;
    if (FX_CONFIG_FAST_PATHS && indices && p->cache) {
        /* the cull state is the draw call's: nothing a triangle's drawing or recording does
         * changes it */
        const int back = p->ctx->state.cull == FX_CULL_BACK;
        if (f.direct && back)
            draw_indexed(&f, indices, count, 0xFFFFu, 0, 1);
        else if (f.direct)
            draw_indexed(&f, indices, count, 0xFFFFu, 0, 0);
        else if (back)
            draw_indexed(&f, indices, count, f.slot_mask, 1, 1);
        else
            draw_indexed(&f, indices, count, f.slot_mask, 1, 0);
        return FX_OK;
    }
    for (k = 0; k + 2 < count; k += 3)
        emit_triangle(&f, k, k + 1, k + 2);
    return FX_OK;
}

fx_status fx_draw_triangle_strip(fx_pipeline *p, const fx_vertex_arrays *va,
                                 const uint16_t *indices, uint32_t count)
{
    fetcher f;
    uint32_t k;
    fx_status s = fetcher_begin(&f, p, va, indices, count);
    if (s != FX_OK)
        return s;
    for (k = 0; k + 2 < count; k++) {
        if (k & 1)
            emit_triangle(&f, k + 1, k, k + 2);   /* swap the first two: same winding */
        else
            emit_triangle(&f, k, k + 1, k + 2);
    }
    return FX_OK;
}

fx_status fx_draw_triangle_fan(fx_pipeline *p, const fx_vertex_arrays *va,
                               const uint16_t *indices, uint32_t count)
{
    fetcher f;
    uint32_t k;
    fx_status s = fetcher_begin(&f, p, va, indices, count);
    if (s != FX_OK)
        return s;
    for (k = 1; k + 1 < count; k++)
        emit_triangle(&f, 0, k, k + 1);
    return FX_OK;
}

fx_status fx_draw_lines(fx_pipeline *p, const fx_vertex_arrays *va,
                        const uint16_t *indices, uint32_t count)
{
    fetcher f;
    uint32_t k;
    fx_status s = fetcher_begin(&f, p, va, indices, count);
    if (s != FX_OK)
        return s;
    for (k = 0; k + 1 < count; k += 2)
        emit_line(&f, k, k + 1);
    return FX_OK;
}

fx_status fx_draw_line_strip(fx_pipeline *p, const fx_vertex_arrays *va,
                             const uint16_t *indices, uint32_t count)
{
    fetcher f;
    uint32_t k;
    fx_status s = fetcher_begin(&f, p, va, indices, count);
    if (s != FX_OK)
        return s;
    for (k = 0; k + 1 < count; k++)
        emit_line(&f, k, k + 1);
    return FX_OK;
}

fx_status fx_draw_points(fx_pipeline *p, const fx_vertex_arrays *va,
                         const uint16_t *indices, uint32_t count, int size)
{
    fetcher f;
    uint32_t k;
    fx_status s = fetcher_begin(&f, p, va, indices, count);
    if (s != FX_OK)
        return s;
    for (k = 0; k < count; k++)
        fx__pipe_point(p, fetch(&f, k, 0), size);
    return FX_OK;
}
