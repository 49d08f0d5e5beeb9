/*
 * fx_clip.c — outcodes, homogeneous clipping, fanning, and the hand-off to fx_raster_*.
 *
 * Every plane is a linear function of (x, y, z, w) whose value is >= 0 inside; it is
 * evaluated in int64 on Q32.32 scale, so the outcode and the clip parameter come from
 * the same numbers. An edge is always cut from its inside end towards its outside end,
 * so two triangles sharing an edge compute the same cut point (no cracks).
 */
#include "fx_pipeline_internal.h"
#include "math/fx_arith.h"

#define Q32(v) ((int64_t)(v) * 65536)

/* Signed distance of v to plane `plane` (an FX_CLIP_* / FX_VIEW_* bit index). */
static int64_t plane_dist(const fx_pipeline *p, int plane, const fx_clip_vertex *v)
{
    switch (plane) {
    case 0: return Q32((int64_t)v->w - FX_PIPELINE_W_MIN);
    case 1: return Q32((int64_t)v->z + v->w);
    case 2: return Q32((int64_t)v->w - v->z);
    case 3: return fx__smul(p->guard_kx, v->w) + Q32(v->x);
    case 4: return fx__smul(p->guard_kx, v->w) - Q32(v->x);
    case 5: return fx__smul(p->guard_ky, v->w) + Q32(v->y);
    case 6: return fx__smul(p->guard_ky, v->w) - Q32(v->y);
    case 7: return Q32((int64_t)v->w + v->x);
    case 8: return Q32((int64_t)v->w - v->x);
    case 9: return Q32((int64_t)v->w + v->y);
    default: return Q32((int64_t)v->w - v->y);
    }
}

/* The signs of plane_dist for all eleven planes (same inequalities, fewer products).
 * With k >= 1 a vertex inside the view volume on an axis is inside the guard planes
 * of that axis too (|x| <= w <= k w), so their int64 products are only formed for
 * vertices outside it (every vertex with w < 0 is). */
uint32_t fx__pipe_outcode(const fx_pipeline *p, const fx_clip_vertex *v)
{
    int64_t w = v->w;
    uint32_t code = 0;
    if (w < FX_PIPELINE_W_MIN) code |= FX_CLIP_WMIN;
    if (v->z < -w) code |= FX_CLIP_NEAR;
    if (v->z > w) code |= FX_CLIP_FAR;
    if (v->x < -w) code |= FX_VIEW_L;
    if (v->x > w) code |= FX_VIEW_R;
    if (v->y < -w) code |= FX_VIEW_B;
    if (v->y > w) code |= FX_VIEW_T;
    if ((code & (FX_VIEW_L | FX_VIEW_R)) || p->guard_kx < FX_ONE) {
        int64_t g = fx__smul(p->guard_kx, v->w), x = Q32(v->x);
        if (g + x < 0) code |= FX_CLIP_GL;
        if (g - x < 0) code |= FX_CLIP_GR;
    }
    if ((code & (FX_VIEW_B | FX_VIEW_T)) || p->guard_ky < FX_ONE) {
        int64_t g = fx__smul(p->guard_ky, v->w), y = Q32(v->y);
        if (g + y < 0) code |= FX_CLIP_GB;
        if (g - y < 0) code |= FX_CLIP_GT;
    }
    return code;
}

void fx__pipe_entry_from_clip(const fx_pipeline *p, const fx_clip_vertex *v, fx_pipeline_vertex *e)
{
    e->cx = v->x;
    e->cy = v->y;
    e->cz = v->z;
    e->outcode = fx__pipe_outcode(p, v);
    if (!(e->outcode & FX_CLIP_MASK)) {
        fx__pipe_project(p, v, &e->out, NULL, NULL);
    } else {
        e->out.x = 0;
        e->out.y = 0;
        e->out.z = 0;
        e->out.w = v->w;
        e->out.r = v->r;
        e->out.g = v->g;
        e->out.b = v->b;
        e->out.a = v->a;
        e->out.u = v->u;
        e->out.v = v->v;
    }
}

static void clip_from_entry(const fx_pipeline_vertex *e, fx_clip_vertex *v)
{
    v->x = e->cx;
    v->y = e->cy;
    v->z = e->cz;
    v->w = e->out.w;
    v->r = e->out.r;
    v->g = e->out.g;
    v->b = e->out.b;
    v->a = e->out.a;
    v->u = e->out.u;
    v->v = e->out.v;
}

/* num / den in Q30 for 0 <= num <= den, den > 0: the clip parameter, one divide. */
static int32_t ratio_q30(int64_t num, int64_t den)
{
    /* Bring den below 2^32 so num << 30 cannot overflow (num <= den). */
    while (den >= ((int64_t)1 << 32)) {
        den >>= 1;
        num >>= 1;
    }
    if (den <= 0)
        return 0;
    if (num >= den)
        return (int32_t)1 << 30;
    return (int32_t)fx__udiv64_32((uint64_t)num << 30, (uint32_t)den, NULL);
}

/* Out of line: clipping is rare, and ten inlined copies cost ~0.5 KB on Cortex-M0+. The
 * products are the core's 32 x 32 -> 64 ones (fx__smul: no libgcc __aeabi_lmul on
 * ARMv6-M); (b - a) t, |b - a| < 2^32, as b t - a t, each within 2^61. */
static FX_NOINLINE fx32 lerp_fx(fx32 a, fx32 b, int32_t t)
{
    return (fx32)(a + ((fx__smul(b, t) - fx__smul(a, t) + ((int64_t)1 << 29)) >> 30));
}

static FX_NOINLINE uint8_t lerp_u8(uint8_t a, uint8_t b, int32_t t)
{
    return (uint8_t)(a + ((fx__smul((int32_t)b - a, t) + ((int64_t)1 << 29)) >> 30));
}

/* out = a + (b - a) * t, every attribute, t in Q30. */
static void lerp_vertex(const fx_clip_vertex *a, const fx_clip_vertex *b, int32_t t,
                        fx_clip_vertex *out)
{
    out->x = lerp_fx(a->x, b->x, t);
    out->y = lerp_fx(a->y, b->y, t);
    out->z = lerp_fx(a->z, b->z, t);
    out->w = lerp_fx(a->w, b->w, t);
    out->u = lerp_fx(a->u, b->u, t);
    out->v = lerp_fx(a->v, b->v, t);
    out->r = lerp_u8(a->r, b->r, t);
    out->g = lerp_u8(a->g, b->g, t);
    out->b = lerp_u8(a->b, b->b, t);
    out->a = lerp_u8(a->a, b->a, t);
}

/* k * w in Q16.16 rounded toward zero, for w > 0: the guard plane's |x| at that w. */
static fx32 guard_at(fx32 k, fx32 w)
{
    return (fx32)(fx__smul(k, w) >> 16);
}

/* Puts a cut point exactly on (the inside of) its plane. Rounding the interpolated w
 * by half an LSB moves a guard plane by k/2 LSB, so recompute the cut coordinate from w. */
static void onto_plane(const fx_pipeline *p, int plane, fx_clip_vertex *v)
{
    switch (plane) {
    case 0: v->w = FX_PIPELINE_W_MIN; break;
    case 1: v->z = -v->w; break;
    case 2: v->z = v->w; break;
    case 3: v->x = -guard_at(p->guard_kx, v->w); break;
    case 4: v->x = guard_at(p->guard_kx, v->w); break;
    case 5: v->y = -guard_at(p->guard_ky, v->w); break;
    default: v->y = guard_at(p->guard_ky, v->w); break;
    }
}

/* Cut point of the edge from inside vertex `in` (d_in >= 0) to outside `out` (d_out < 0). */
static void cut(const fx_pipeline *p, int plane, const fx_clip_vertex *in, int64_t d_in,
                const fx_clip_vertex *out, int64_t d_out, fx_clip_vertex *res)
{
    lerp_vertex(in, out, ratio_q30(d_in, d_in - d_out), res);
    onto_plane(p, plane, res);
}

/* One Sutherland-Hodgman pass. src[] tracks which input vertex (0..2, or -1 for a cut
 * point) each polygon vertex is, so flat shading can find the provoking vertex. */
static int clip_pass(const fx_pipeline *p, int plane, const fx_clip_vertex *in,
                     const int8_t *in_src, int n, fx_clip_vertex *out, int8_t *out_src)
{
    int64_t d[FX_PIPELINE_MAX_POLY];
    int i, m = 0;
    for (i = 0; i < n; i++)
        d[i] = plane_dist(p, plane, &in[i]);
    /* A convex polygon gains at most one vertex per plane (3 + 7 <= 12). Rounding can
     * make a nearly degenerate one a hair non-convex, so the bound is enforced too:
     * nothing is ever written past the buffers (a vertex more would only be a sliver). */
    for (i = 0; i < n && m + 2 <= FX_PIPELINE_MAX_POLY; i++) {
        int j = (i + 1 == n) ? 0 : i + 1;
        if (d[i] >= 0) {
            out[m] = in[i];
            out_src[m++] = in_src[i];
            if (d[j] < 0) {
                cut(p, plane, &in[i], d[i], &in[j], d[j], &out[m]);
                out_src[m++] = -1;
            }
        } else if (d[j] >= 0) {
            cut(p, plane, &in[j], d[j], &in[i], d[i], &out[m]);
            out_src[m++] = -1;
        }
    }
    return m;
}

/* Clips v[3] against the planes in mask; returns the vertex count of the result in out. */
static int clip_triangle(const fx_pipeline *p, const fx_clip_vertex v[3], uint32_t mask,
                         fx_clip_vertex out[FX_PIPELINE_MAX_POLY], int8_t src[FX_PIPELINE_MAX_POLY])
{
    fx_clip_vertex tmp[FX_PIPELINE_MAX_POLY];
    int8_t tmp_src[FX_PIPELINE_MAX_POLY];
    fx_clip_vertex *cur = out, *nxt = tmp;
    int8_t *cur_src = src, *nxt_src = tmp_src;
    int n = 3, plane;

    cur[0] = v[0];
    cur[1] = v[1];
    cur[2] = v[2];
    cur_src[0] = 0;
    cur_src[1] = 1;
    cur_src[2] = 2;
    /* w first: after it every vertex has w > 0 and the other cuts are projective. */
    for (plane = 0; plane < FX_CLIP_PLANES && n > 0; plane++) {
        fx_clip_vertex *sv;
        int8_t *ss;
        if (!(mask & (1u << plane)))
            continue;
        n = clip_pass(p, plane, cur, cur_src, n, nxt, nxt_src);
        sv = cur; cur = nxt; nxt = sv;
        ss = cur_src; cur_src = nxt_src; nxt_src = ss;
    }
    if (cur != out) {
        int i;
        for (i = 0; i < n; i++) {
            out[i] = cur[i];
            src[i] = cur_src[i];
        }
    }
    return n < 3 ? 0 : n;
}

int fx_pipeline_clip_polygon(const fx_pipeline *p, const fx_clip_vertex v[3],
                             fx_clip_vertex out[FX_PIPELINE_MAX_POLY])
{
    int8_t src[FX_PIPELINE_MAX_POLY];
    uint32_t a = fx__pipe_outcode(p, &v[0]), b = fx__pipe_outcode(p, &v[1]), c = fx__pipe_outcode(p, &v[2]);
    if (a & b & c)
        return 0;
    return clip_triangle(p, v, (a | b | c) & FX_CLIP_MASK, out, src);
}

static int shade_flat(const fx_pipeline *p)
{
    /* The context's fields are private to applications; the core may read its state. */
    return p->ctx->state.shade == FX_SHADE_FLAT;
}

void fx__pipe_triangle(fx_pipeline *p, const fx_pipeline_vertex *a, const fx_pipeline_vertex *b,
                  const fx_pipeline_vertex *c)
{
    fx_clip_vertex v[3], poly[FX_PIPELINE_MAX_POLY];
    fx_raster_vertex rv[FX_PIPELINE_MAX_POLY];
    int8_t src[FX_PIPELINE_MAX_POLY];
    uint32_t mask;
    int n, i, k = 0;

    if (a->outcode & b->outcode & c->outcode)
        return;                                   /* all outside one plane */
    mask = (a->outcode | b->outcode | c->outcode) & FX_CLIP_MASK;
    if (!mask) {
        fx_raster_triangle(p->ctx, &a->out, &b->out, &c->out);
        return;
    }
    clip_from_entry(a, &v[0]);
    clip_from_entry(b, &v[1]);
    clip_from_entry(c, &v[2]);
    n = clip_triangle(p, v, mask, poly, src);
    if (n == 0)
        return;
    for (i = 0; i < n; i++) {
        fx__pipe_project(p, &poly[i], &rv[i], NULL, NULL);
        if (src[i] == 2)
            k = i;                                /* the provoking vertex survived */
    }
    if (shade_flat(p) && src[k] != 2) {
        /* Provoking vertex cut away: every piece still takes its colour (GL). */
        for (i = 0; i < n; i++) {
            rv[i].r = c->out.r;
            rv[i].g = c->out.g;
            rv[i].b = c->out.b;
            rv[i].a = c->out.a;
        }
    }
    /* Fan around vertex k, emitted as (q[k+i], q[k+i+1], q[k]): a rotation of the
     * polygon's own order, so the winding is the original one, and the provoking
     * vertex stays last in every piece. */
    for (i = 1; i + 1 < n; i++) {
        int i0 = k + i, i1 = k + i + 1;
        if (i0 >= n) i0 -= n;
        if (i1 >= n) i1 -= n;
        fx_raster_triangle(p->ctx, &rv[i0], &rv[i1], &rv[k]);
    }
}

void fx__pipe_line(fx_pipeline *p, const fx_pipeline_vertex *a, const fx_pipeline_vertex *b)
{
    fx_clip_vertex v0, v1, c0, c1;
    fx_raster_vertex r0, r1;
    int32_t t0 = 0, t1 = (int32_t)1 << 30;
    uint32_t mask;
    int plane, plane0 = -1, plane1 = -1;

    if (a->outcode & b->outcode)
        return;
    mask = (a->outcode | b->outcode) & FX_CLIP_MASK;
    if (!mask) {
        fx_raster_line(p->ctx, &a->out, &b->out);
        return;
    }
    clip_from_entry(a, &v0);
    clip_from_entry(b, &v1);
    /* Parametric (Liang-Barsky) on the original segment: t0, t1 in Q30 from v0. */
    for (plane = 0; plane < FX_CLIP_PLANES; plane++) {
        int64_t d0, d1;
        if (!(mask & (1u << plane)))
            continue;
        d0 = plane_dist(p, plane, &v0);
        d1 = plane_dist(p, plane, &v1);
        if (d0 < 0 && d1 < 0)
            return;
        if (d0 < 0) {
            int32_t t = ratio_q30(-d0, d1 - d0);
            if (t > t0) { t0 = t; plane0 = plane; }
        } else if (d1 < 0) {
            int32_t t = ratio_q30(d0, d0 - d1);
            if (t < t1) { t1 = t; plane1 = plane; }
        }
    }
    if (t0 > t1)
        return;
    lerp_vertex(&v0, &v1, t0, &c0);
    lerp_vertex(&v0, &v1, t1, &c1);
    if (plane0 >= 0)
        onto_plane(p, plane0, &c0);
    if (plane1 >= 0)
        onto_plane(p, plane1, &c1);
    fx__pipe_project(p, &c0, &r0, NULL, NULL);
    fx__pipe_project(p, &c1, &r1, NULL, NULL);
    fx_raster_line(p->ctx, &r0, &r1);
}

void fx__pipe_point(fx_pipeline *p, const fx_pipeline_vertex *a, int size)
{
    if (a->outcode & FX_POINT_REJECT)
        return;
    fx_raster_point(p->ctx, &a->out, size);
}

void fx_draw_clip_triangle(fx_pipeline *p, const fx_clip_vertex v[3])
{
    fx_pipeline_vertex e[3];
    if (!p || !v)
        return;
    fx__pipe_entry_from_clip(p, &v[0], &e[0]);
    fx__pipe_entry_from_clip(p, &v[1], &e[1]);
    fx__pipe_entry_from_clip(p, &v[2], &e[2]);
    fx__pipe_triangle(p, &e[0], &e[1], &e[2]);
}

void fx_draw_clip_line(fx_pipeline *p, const fx_clip_vertex v[2])
{
    fx_pipeline_vertex e[2];
    if (!p || !v)
        return;
    fx__pipe_entry_from_clip(p, &v[0], &e[0]);
    fx__pipe_entry_from_clip(p, &v[1], &e[1]);
    fx__pipe_line(p, &e[0], &e[1]);
}

void fx_draw_clip_point(fx_pipeline *p, const fx_clip_vertex *v, int size)
{
    fx_pipeline_vertex e;
    if (!p || !v)
        return;
    fx__pipe_entry_from_clip(p, v, &e);
    fx__pipe_point(p, &e, size);
}
