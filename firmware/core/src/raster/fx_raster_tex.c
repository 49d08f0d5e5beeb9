/*
 * fx_raster_tex.c — textured triangles: set-up, the exact edge walk (the same DDA and
 * coverage as fx_raster_tri.c), perspective chunks and LOD; the pixels are drawn by a
 * loop chosen once per triangle (fx_span_tex.c, or the generic fx_span_tex_generic.c).
 *
 * Planes (per triangle, int64): z, r, g, b, a (affine in screen space, as untextured) and
 *   affine (persp_step 0 or no valid w):  U = u * width, V = v * height (Q16.16 texels);
 *   perspective:  Q = 2^30 wmin / w, P = U Q / 2^30, R = V Q / 2^30, and per chunk of
 *   persp_step pixels U = P 2^30 / Q (one 64-bit reciprocal 2^62 / Q, then high-half
 *   products for U and V: within one Q16.16 unit) at its first pixel and at its last,
 *   linear between (the step (U1 - U0) / k is a 32-bit divide, k <= 16).
 * Every row's values are evaluated exactly from the planes at its first pixel, so errors do
 * not accumulate down the triangle.
 * LOD: affine — once per triangle from the U, V gradients; perspective — at the start of
 * every chunk from the exact derivatives dU/dx = 2^30 (P_x Q - P Q_x) / Q^2 (and y, V).
 */
#include "fx_raster_internal.h"
#include "texture/fx_texture_internal.h"
#include "fx_tri_setup.h"

#if FX_CONFIG_TEXTURE

enum { TZ = 0, TR, TG, TB, TA, TU, TV, TQ, TN };

typedef struct fx_ttri {
    int32_t x0, y0;
    int64_t dx1, dy1, dx2, dy2;
    int64_t gx[TN], gy[TN], base[TN];
    int persp;
    int mip;            /* the filter uses lambda */
    int32_t lod;        /* affine: per triangle */
} fx_ttri;

static void edge_init(fx_edge *E, const fx_raster_vertex *a, const fx_raster_vertex *b, int row)
{
    int32_t dy = b->y - a->y, dx = b->x - a->x;
    int64_t d = 16 * (int64_t)dy;
    int64_t m = (int64_t)(a->x - 8) * dy + (int64_t)(16 * row + 8 - a->y) * dx;
    int64_t x = fx__floor_div64(m + d - 1, d);
    int64_t step = 16 * (int64_t)dx;
    int64_t q = fx__floor_div64(step, d);
    E->x = (int32_t)x;
    E->e = (int32_t)(x * d - m);
    E->d = (int32_t)d;
    E->q = (int32_t)q;
    E->r = (int32_t)(step - q * d);
}

static inline void edge_step(fx_edge *E)
{
    E->x += E->q;
    E->e -= E->r;
    if (E->e < 0) {
        E->e += E->d;
        E->x++;
    }
}

#define FX_TGRAD_MAX ((int64_t)1 << 40)

static void plane(fx_ttri *T, int i, const fx_area_recip *rc, int64_t a0, int64_t a1,
                  int64_t a2, int64_t bias)
{
    int64_t d1 = a1 - a0, d2 = a2 - a0;
    int64_t gx = fx__grad(rc, d1 * T->dy2 - d2 * T->dy1);
    int64_t gy = fx__grad(rc, d2 * T->dx1 - d1 * T->dx2);
    if (gx > FX_TGRAD_MAX || gx < -FX_TGRAD_MAX || gy > FX_TGRAD_MAX || gy < -FX_TGRAD_MAX)
        gx = gy = 0, a0 = a2; /* a sliver: the provoking (last) vertex's value */
    T->gx[i] = gx;
    T->gy[i] = gy;
    T->base[i] = a0 + bias;
}

static int64_t at(const fx_ttri *T, int i, int32_t px, int32_t row)
{
    int64_t v = T->gx[i] * (16 * (int64_t)px + 8 - T->x0) +
                T->gy[i] * (16 * (int64_t)row + 8 - T->y0);
    return T->base[i] + ((v + 8) >> 4);
}

/* Euclidean lengths of (ax, bx) and (ay, by), scaled: lambda Q8.8 plus offset (Q8.8). */
static int32_t lambda_of(int64_t ax, int64_t bx, int64_t ay, int64_t by, int32_t offset)
{
    uint64_t m = 0, lx, ly;
    int shift = 0;
    int64_t v[4];
    int i;
    v[0] = ax, v[1] = bx, v[2] = ay, v[3] = by;
    for (i = 0; i < 4; i++) {
        uint64_t a = v[i] < 0 ? (uint64_t)0 - (uint64_t)v[i] : (uint64_t)v[i];
        m |= a;
    }
    while ((m >> shift) >= ((uint64_t)1 << 31))
        shift++;
    for (i = 0; i < 4; i++)
        v[i] = v[i] >> shift; /* floor; magnitudes now below 2^31 */
    lx = (uint64_t)(v[0] * v[0]) + (uint64_t)(v[1] * v[1]);
    ly = (uint64_t)(v[2] * v[2]) + (uint64_t)(v[3] * v[3]);
    return fx__tex_lambda(lx, ly, shift) + offset;
}

/* Q8.8 log2 of an integer x > 0 (x = 1 -> 0). */
static int32_t ilog2_q8(uint64_t x)
{
    return fx__tex_log2_q8(x) + 16 * 256;
}

static int32_t chunk_lambda(const fx_ttri *T, int64_t P, int64_t R, int64_t Q)
{
    /* dU/dx = 2^30 (P_x Q - P Q_x) / Q^2: lambda = log2|num| + 30 - 2 log2 Q - 16 */
    const int64_t lim = (int64_t)1 << 32;
    int64_t ax, bx, ay, by;
    int i;
    for (i = TU; i <= TQ; i++)
        if (T->gx[i] >= lim || T->gx[i] <= -lim || T->gy[i] >= lim || T->gy[i] <= -lim)
            return 32 * 256; /* far beyond the last level */
    if (P >= lim || P <= -lim || R >= lim || R <= -lim)
        return 32 * 256;
    if (Q <= 0)
        Q = 1;
    ax = T->gx[TU] * Q - P * T->gx[TQ], bx = T->gx[TV] * Q - R * T->gx[TQ];
    ay = T->gy[TU] * Q - P * T->gy[TQ], by = T->gy[TV] * Q - R * T->gy[TQ];
    return lambda_of(ax, bx, ay, by, 30 * 256 - 2 * ilog2_q8((uint64_t)Q));
}

static int level_for(const fx_context *ctx, int32_t lod)
{
    const fx_texture *tex = ctx->tex;
    int f = ctx->sampler->filter;
    if (f == FX_FILTER_NEAREST_MIPMAP_NEAREST || f == FX_FILTER_BILINEAR_MIPMAP_NEAREST)
        return lod <= 0 ? 0 : fx__tex_level_nearest(lod, tex->levels - 1);
    return 0;
}

/* 2^62 / Q: one 64-bit divide per chunk end serves both U and V (Q > 0 inside the
 * triangle; clamped against rounding). */
static uint64_t persp_recip(int64_t q)
{
    return ((uint64_t)1 << 62) / (uint64_t)(q <= 0 ? 1 : q);
}

/* U = P 2^30 / Q = P r / 2^32 with r = 2^62 / Q: the high half of (P 2^32) r, within one
 * Q16.16 unit of the exact quotient (|P| < 2^31, see the limits in fx_texture.h). */
static int64_t persp_coord(int64_t p, uint64_t r)
{
    return fx__mulhi((int64_t)((uint64_t)p << 32), r);
}

/* One span: [x0, x0 + n) on row y, first pixel values from the planes. */
static void span(const fx_context *ctx, const fx_state *st, const fx_ttri *T, fx_tex_run *r,
                 fx_tex_run_fn fn)
{
    const int step = st->persp_step;
    int32_t x = r->x, y = r->y;
    r->z = (uint32_t)at(T, TZ, x, y);
    r->r = (uint32_t)at(T, TR, x, y);
    r->g = (uint32_t)at(T, TG, x, y);
    r->b = (uint32_t)at(T, TB, x, y);
    r->a = (uint32_t)at(T, TA, x, y);
    if (!T->persp) {
        r->u = (uint32_t)at(T, TU, x, y);
        r->v = (uint32_t)at(T, TV, x, y);
        fn(r);
        return;
    }
    {
        int64_t P = at(T, TU, x, y), R = at(T, TV, x, y), Q = at(T, TQ, x, y);
        uint64_t rq = persp_recip(Q);
        int64_t U = persp_coord(P, rq), V = persp_coord(R, rq);
        int left = r->n;
        fx_tex_run c = *r;
        while (left > 0) {
            int len = left > step ? step : left;
            int k = len < left ? len : len - 1; /* the end sample stays inside the span */
            int64_t P1 = P + k * T->gx[TU], R1 = R + k * T->gx[TV], Q1 = Q + k * T->gx[TQ];
            uint64_t rq1 = persp_recip(Q1);
            int64_t U1 = persp_coord(P1, rq1), V1 = persp_coord(R1, rq1);
            c.n = len;
            c.u = (uint32_t)U;
            c.v = (uint32_t)V;
            if (k) {
                c.du = (uint32_t)((int32_t)(uint32_t)(U1 - U) / k); /* 32-bit divide */
                c.dv = (uint32_t)((int32_t)(uint32_t)(V1 - V) / k);
            }
            if (T->mip) {
                c.lod = chunk_lambda(T, P, R, Q);
                c.level = level_for(ctx, c.lod);
            }
            fn(&c);
            c.z += (uint32_t)len * c.dz;
            c.r += (uint32_t)len * c.dr;
            c.g += (uint32_t)len * c.dg;
            c.b += (uint32_t)len * c.db;
            c.a += (uint32_t)len * c.da;
            c.color += len * ctx->bytes_pp;
            if (c.depth)
                c.depth += len;
            c.x += len;
            left -= len;
            if (len == k) { /* continue from the end sample */
                P = P1, R = R1, Q = Q1, U = U1, V = V1;
            } else {
                P += len * T->gx[TU], R += len * T->gx[TV], Q += len * T->gx[TQ];
                rq = persp_recip(Q);
                U = persp_coord(P, rq), V = persp_coord(R, rq);
            }
        }
    }
}

static void walk(fx_context *ctx, const fx_state *st, const fx_ttri *T, fx_edge *L, fx_edge *R,
                 int y, int yend, fx_tex_run *r, fx_tex_run_fn fn)
{
    const int w = ctx->width, bpp = ctx->bytes_pp;
    const int ry = y - ctx->band_y0;
    uint8_t *row = (uint8_t *)ctx->color[ctx->cur_buf] + (size_t)ry * (size_t)ctx->stride;
    uint16_t *drow = r->depth ? ctx->depth + (size_t)ry * (size_t)w : NULL;
    for (; y < yend; y++) {
        int x0 = L->x < 0 ? 0 : L->x, x1 = R->x > w ? w : R->x;
        if (x0 < x1) {
            r->n = x1 - x0;
            r->x = x0;
            r->y = y;
            r->color = row + (size_t)x0 * (size_t)bpp;
            r->depth = drow ? drow + x0 : NULL;
            span(ctx, st, T, r, fn);
        }
        edge_step(L);
        edge_step(R);
        row += ctx->stride;
        if (drow)
            drow += w;
    }
}

void fx__draw_triangle_tex(fx_context *ctx, const fx_state *st, const fx_raster_vertex *a,
                           const fx_raster_vertex *b, const fx_raster_vertex *c, int64_t area)
{
    const fx_texture *tex = ctx->tex;
    const fx_raster_vertex *v[3];
    int rows[5], ymid, ya, yb, i, f;
    int64_t uu[3], vv[3];
    fx_area_recip rc;
    fx_ttri T;
    fx_edge L, E;
    fx_tex_run r;
    fx_tex_run_fn fn;
    int depth = st->depth_test && ctx->depth;

    if (area == 0 || ctx->format == FX_FMT_MONO1_PAGE)
        return;
    if (!fx__tri_sort_rows(ctx, a, b, c, v, &area, rows))
        return;
    ymid = rows[1], ya = rows[3], yb = rows[4];

    fx__area_recip_init(&rc, area);
    T.x0 = v[0]->x;
    T.y0 = v[0]->y;
    T.dx1 = v[1]->x - v[0]->x;
    T.dy1 = v[1]->y - v[0]->y;
    T.dx2 = v[2]->x - v[0]->x;
    T.dy2 = v[2]->y - v[0]->y;
    f = ctx->sampler->filter;
    T.mip = f >= FX_FILTER_NEAREST_MIPMAP_NEAREST && tex->levels > 1;
    T.persp = st->persp_step != 0 && v[0]->w > 0 && v[1]->w > 0 && v[2]->w > 0;

    for (i = 0; i < 3; i++) {
        uu[i] = (int64_t)v[i]->u * ((int64_t)1 << tex->log2_w);
        vv[i] = (int64_t)v[i]->v * ((int64_t)1 << tex->log2_h);
    }
    if (T.persp) {
        int64_t q[3];
        fx32 wmin = v[0]->w;
        wmin = v[1]->w < wmin ? v[1]->w : wmin;
        wmin = v[2]->w < wmin ? v[2]->w : wmin;
        for (i = 0; i < 3; i++) {
            q[i] = (int64_t)(((uint64_t)wmin << 30) / (uint32_t)v[i]->w);
            uu[i] = (uu[i] * q[i]) >> 30;
            vv[i] = (vv[i] * q[i]) >> 30;
        }
        plane(&T, TQ, &rc, q[0], q[1], q[2], 0);
    } else {
        T.gx[TQ] = T.gy[TQ] = 0;
        T.base[TQ] = (int64_t)1 << 30;
    }
    plane(&T, TU, &rc, uu[0], uu[1], uu[2], 0);
    plane(&T, TV, &rc, vv[0], vv[1], vv[2], 0);
    if (depth)
        plane(&T, TZ, &rc, v[0]->z > 0xFFFF0000u ? 0xFFFF0000u : v[0]->z,
              v[1]->z > 0xFFFF0000u ? 0xFFFF0000u : v[1]->z,
              v[2]->z > 0xFFFF0000u ? 0xFFFF0000u : v[2]->z, 0x8000);
    else
        T.gx[TZ] = T.gy[TZ] = 0, T.base[TZ] = 0;
    if (st->shade == FX_SHADE_FLAT) {
        const fx_raster_vertex *p = c;
        T.gx[TR] = T.gy[TR] = T.gx[TG] = T.gy[TG] = T.gx[TB] = T.gy[TB] = T.gx[TA] = T.gy[TA] = 0;
        T.base[TR] = (int64_t)p->r * 65536 + 0x8000;
        T.base[TG] = (int64_t)p->g * 65536 + 0x8000;
        T.base[TB] = (int64_t)p->b * 65536 + 0x8000;
        T.base[TA] = (int64_t)p->a * 65536 + 0x8000;
    } else {
        plane(&T, TR, &rc, (int64_t)v[0]->r << 16, (int64_t)v[1]->r << 16, (int64_t)v[2]->r << 16, 0x8000);
        plane(&T, TG, &rc, (int64_t)v[0]->g << 16, (int64_t)v[1]->g << 16, (int64_t)v[2]->g << 16, 0x8000);
        plane(&T, TB, &rc, (int64_t)v[0]->b << 16, (int64_t)v[1]->b << 16, (int64_t)v[2]->b << 16, 0x8000);
        plane(&T, TA, &rc, (int64_t)v[0]->a << 16, (int64_t)v[1]->a << 16, (int64_t)v[2]->a << 16, 0x8000);
    }

    r.ctx = ctx;
    r.dz = (uint32_t)T.gx[TZ];
    r.dr = (uint32_t)T.gx[TR];
    r.dg = (uint32_t)T.gx[TG];
    r.db = (uint32_t)T.gx[TB];
    r.da = (uint32_t)T.gx[TA];
    r.du = (uint32_t)T.gx[TU];
    r.dv = (uint32_t)T.gx[TV];
    r.depth = depth ? ctx->depth : NULL;
    r.lod = 0;
    r.level = 0;
    if (T.mip && !T.persp) {
        r.lod = lambda_of(T.gx[TU], T.gx[TV], T.gy[TU], T.gy[TV], 0);
        r.level = level_for(ctx, r.lod);
    }
    fn = fx__tex_select(ctx, st, f);
    if (!fn)
        fn = fx__tex_run_generic;

    edge_init(&L, v[0], v[2], ya);
    if (ya < ymid) {
        int y1 = ymid < yb ? ymid : yb;
        edge_init(&E, v[0], v[1], ya);
        if (area > 0)
            walk(ctx, st, &T, &L, &E, ya, y1, &r, fn);
        else
            walk(ctx, st, &T, &E, &L, ya, y1, &r, fn);
        ya = y1;
    }
    if (ya < yb) {
        edge_init(&E, v[1], v[2], ya);
        if (area > 0)
            walk(ctx, st, &T, &L, &E, ya, yb, &r, fn);
        else
            walk(ctx, st, &T, &E, &L, ya, yb, &r, fn);
    }
}

#endif
