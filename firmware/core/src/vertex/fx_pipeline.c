/*
 * fx_pipeline.c — the vertex stage's state, the MVP transform, the post-transform
 * vertex cache, and primitive assembly (lists, strips, fans, lines, points).
 */
#include <string.h>

#include "fx_pipeline_internal.h"

static void mat_identity(fx_mat4 *m)
{
    int i;
    for (i = 0; i < 16; i++)
        m->m[i] = (i % 5 == 0) ? FX_ONE : 0;
}

/* |v| < 2^30 (16384.0). */
static int small(fx32 v)
{
    return v > -(1 << 30) && v < (1 << 30);
}

static void mvp_changed(fx_pipeline *p)
{
    int i;
    p->mvp_small = 1;
    for (i = 0; i < 16; i++)
        p->mvp_small &= small(p->mvp.m[i]);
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

/* Sum of four Q16.16 x Q16.16 products, rounded once to Q16.16 and saturated. Each
 * product is split so the int64 sum cannot overflow, whatever the inputs. */
static fx32 dot4(fx32 m0, fx32 x, fx32 m1, fx32 y, fx32 m2, fx32 z, fx32 m3)
{
    int64_t p0 = fx_mul64(m0, x), p1 = fx_mul64(m1, y), p2 = fx_mul64(m2, z);
    int64_t hi = (p0 >> 16) + (p1 >> 16) + (p2 >> 16) + (int64_t)m3;   /* m3 * 1.0 */
    int64_t lo = (p0 & 0xffff) + (p1 & 0xffff) + (p2 & 0xffff);
    int64_t s = hi + ((lo + 0x8000) >> 16);
    if (s > INT32_MAX) return INT32_MAX;
    if (s < INT32_MIN) return INT32_MIN;
    return (fx32)s;
}

/* The same sum when every operand is below 2^30: each product < 2^60, so the plain
 * int64 sum (< 2^62 with the rounding term) cannot overflow. */
static fx32 dot4_small(fx32 m0, fx32 x, fx32 m1, fx32 y, fx32 m2, fx32 z, fx32 m3)
{
    int64_t s = (fx_mul64(m0, x) + fx_mul64(m1, y) + fx_mul64(m2, z) + (int64_t)m3 * 65536 + 0x8000) >> 16;
    if (s > INT32_MAX) return INT32_MAX;
    if (s < INT32_MIN) return INT32_MIN;
    return (fx32)s;
}

/* Vertex i of va in clip space: MVP * (x, y, z, 1), colour, uv. */
static void transform_clip(const fx_pipeline *p, const fx_vertex_arrays *va, uint32_t i,
                           fx_clip_vertex *c)
{
    const fx32 *m = p->mvp.m;
    const fx32 *pos = va->position + 3 * (size_t)i;
    const uint8_t *col = va->color ? va->color + 4 * (size_t)i : p->color;
    fx32 out[4];
    int r;
    /* A loop over the rows: compact at -Os, unrolled at -O2. */
    if (p->mvp_small && small(pos[0]) && small(pos[1]) && small(pos[2])) {
        for (r = 0; r < 4; r++)
            out[r] = dot4_small(m[r], pos[0], m[4 + r], pos[1], m[8 + r], pos[2], m[12 + r]);
    } else {
        for (r = 0; r < 4; r++)
            out[r] = dot4(m[r], pos[0], m[4 + r], pos[1], m[8 + r], pos[2], m[12 + r]);
    }
    c->x = out[0];
    c->y = out[1];
    c->z = out[2];
    c->w = out[3];
    c->r = col[0];
    c->g = col[1];
    c->b = col[2];
    c->a = col[3];
    c->u = va->uv ? va->uv[2 * (size_t)i] : 0;
    c->v = va->uv ? va->uv[2 * (size_t)i + 1] : 0;
}

/* Kept out of line so the cache look-ups that call it inline into the assembly loops. */

/* Transforms vertex i of va into cache entry e. */
static FXP_NOINLINE void transform(const fx_pipeline *p, const fx_vertex_arrays *va, uint32_t i,
                      fx_pipeline_vertex *e)
{
    fx_clip_vertex c;
    transform_clip(p, va, i, &c);
    fxp_entry_from_clip(p, &c, e);
    e->tag = FXP_TAG(p, i);
}

fx_status fx_pipeline_transform_vertex(const fx_pipeline *p, const fx_vertex_arrays *va,
                                       uint32_t i, fx_clip_vertex *out)
{
    if (!p || !va || !va->position || !out)
        return FX_ERR_ARG;
    if (i >= va->count)
        return FX_ERR_RANGE;
    transform_clip(p, va, i, out);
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
        for (k = 0; k < count; k++)
            if (indices[k] >= va->count)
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
        fx_raster_triangle(f->p->ctx, &a->out, &b->out, &c->out);
    else
        fxp_triangle(f->p, a, b, c);
}

static void emit_line(fetcher *f, uint32_t ka, uint32_t kb)
{
    const fx_pipeline_vertex *a = fetch(f, ka, 0);
    const fx_pipeline_vertex *b = fetch(f, kb, 1);
    a = refetch(f, a, ka, 0);
    fxp_line(f->p, a, b);
}

/* The hot loop of an indexed list: everything in registers. Vertex i lives in slot
 * i & mask (mask all ones when the whole mesh fits); a triangle whose third vertex evicted
 * one of the first two (only possible with a smaller cache) takes the general path. */
static FX_INLINE void draw_indexed(fetcher *f, const uint16_t *ix, uint32_t count, uint32_t mask,
                                   const int may_evict)
{
    fx_pipeline *p = f->p;
    const fx_vertex_arrays *va = f->va;
    fx_pipeline_vertex *cache = p->cache;
    fx_context *ctx = p->ctx;
    const uint32_t gen = p->tag_gen << 17;
    uint32_t k;
    for (k = 0; k + 2 < count; k += 3) {
        const uint32_t ia = ix[k], ib = ix[k + 1], ic = ix[k + 2];
        fx_pipeline_vertex *a = &cache[ia & mask], *b = &cache[ib & mask], *c = &cache[ic & mask];
        int moved = 0; /* a later vertex was transformed: it may have taken an earlier one's slot */
        if (a->tag != (gen | (ia + 1)))
            transform(p, va, ia, a);
        if (b->tag != (gen | (ib + 1)))
            transform(p, va, ib, b), moved = 1;
        if (c->tag != (gen | (ic + 1)))
            transform(p, va, ic, c), moved = 1;
        if (may_evict && moved && (a->tag != (gen | (ia + 1)) || b->tag != (gen | (ib + 1))))
            emit_triangle(f, k, k + 1, k + 2);
        else if (!((a->outcode | b->outcode | c->outcode) & (FX_CLIP_MASK | FX_VIEW_ALL)))
            fx_raster_triangle(ctx, &a->out, &b->out, &c->out);
        else
            fxp_triangle(p, a, b, c);
    }
}

fx_status fx_draw_triangles(fx_pipeline *p, const fx_vertex_arrays *va,
                            const uint16_t *indices, uint32_t count)
{
    fetcher f;
    uint32_t k;
    fx_status s = fetcher_begin(&f, p, va, indices, count);
    if (s != FX_OK)
        return s;
    if (indices && f.direct) {
        draw_indexed(&f, indices, count, 0xFFFFu, 0);
        return FX_OK;
    }
    if (indices && p->cache) {
        draw_indexed(&f, indices, count, f.slot_mask, 1);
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
        fxp_point(p, fetch(&f, k, 0), size);
    return FX_OK;
}
