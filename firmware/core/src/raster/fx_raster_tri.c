/*
 * fx_raster_tri.c — triangles as spans (seed §2.2.4) with an exact integer edge DDA.
 *
 * Coverage rule: pixel (i, j) has its centre at (16i + 8, 16j + 8) in 1/16 px. Row j is
 * covered when Ytop <= 16j + 8 < Ybottom. On that row an edge from (X0, Y0) to (X1, Y1),
 * Y1 > Y0, crosses at X = X0 + (16j + 8 - Y0)(X1 - X0)/(Y1 - Y0); a LEFT edge admits the
 * pixels with 16i + 8 >= X, a RIGHT edge those with 16i + 8 < X, so both give the same
 *     ceil(((X0 - 8)(Y1 - Y0) + (16j + 8 - Y0)(X1 - X0)) / (16 (Y1 - Y0)))
 * as first pixel (left) or exclusive end (right). That is the top-left rule: a centre
 * exactly on a left edge or a top horizontal edge is in, on a right or bottom edge out.
 * The DDA keeps this quotient and its remainder exactly from row to row (Bresenham-style),
 * so the spans equal an edge-function rasteriser's coverage and shared edges are drawn once.
 *
 * Ranges: vertices inside the guard band (|x|, |y| <= 2^17 in 1/16 px, checked by the
 * callers) keep every set-up product below 2^40 in int64, and the DDA's values (denominator
 * 16 dy <= 2^22, remainders, x) in int32.
 *
 * Attributes are planes A(x, y) = A0 + gx (x - x0) + gy (y - y0) set up once per triangle,
 * evaluated exactly (int64) at the first pixel of the first row of each half, then stepped
 * along the left edge per row and along the span per pixel, modulo 2^32 (see
 * fx_raster_internal.h). A gradient above 2^40 per pixel (a triangle thinner than about
 * 2^-24 px across the attribute) makes that attribute constant (the provoking vertex's).
 */
#include "fx_raster_internal.h"
#include "texture/fx_texture_internal.h"
#include "fx_tri_setup.h"

enum { AZ = 0, AR, AG, AB, AA, AQ, FX_NATTR };

#define FX_BIAS 0x8000u          /* 1/2 in Q.16: >> 16 then rounds */
#define FX_Z_MAX 0xFFFF0000u     /* 65535 << 16 */
#define FX_GRAD_MAX ((int64_t)1 << 40)

typedef struct fx_tri {
    int32_t x0, y0;                 /* plane origin (the top vertex), 1/16 px */
    int64_t dx1, dy1, dx2, dy2;     /* v1 - v0, v2 - v0 */
    int64_t gx[FX_NATTR], gy[FX_NATTR]; /* per pixel, in attribute units */
    uint32_t base[FX_NATTR];        /* value at the origin, bias included */
    int nattr;
    int chunked;                    /* perspective colour or w-buffer: divide per chunk */
    int persp_color, wbuffer;
    fx32 wmin;
} fx_tri;

static void edge_init(fx_edge *E, const fx_raster_vertex *a, const fx_raster_vertex *b, int row)
{
    int32_t dy = b->y - a->y, dx = b->x - a->x;
    const int32_t d = 16 * dy, step = 16 * dx; /* |16 dx|, 16 dy <= 2^22 */
    int64_t m = (int64_t)(a->x - 8) * dy + (int64_t)(16 * row + 8 - a->y) * dx;
    int64_t x;
    int32_t q = fx__floor_div32(step, d);
    /* 32-bit divides where the numerator allows (the common case; cheaper on cores
     * without a 64-bit divide) */
    if (m > -((int64_t)1 << 30) && m < ((int64_t)1 << 30))
        x = fx__floor_div32((int32_t)m + d - 1, d);
    else
        x = fx__floor_div64(m + d - 1, d);
    E->x = (int32_t)x;
    E->e = (int32_t)(x * d - m);
    E->d = d;
    E->q = q;
    E->r = step - q * d;
}

/* One row down; returns 1 when x moved one further than q (the remainder carried). */
static inline int edge_step(fx_edge *E)
{
    E->x += E->q;
    E->e -= E->r;
    if (E->e < 0) {
        E->e += E->d;
        E->x++;
        return 1;
    }
    return 0;
}


/* Plane of one attribute from its three vertex values (sorted order). */
static void plane(fx_tri *T, int i, const fx_area_recip *rc, int64_t a0, int64_t a1, int64_t a2,
                  int64_t provoking, uint32_t bias)
{
    int64_t d1 = a1 - a0, d2 = a2 - a0;
    int64_t gx = fx__grad(rc, d1 * T->dy2 - d2 * T->dy1);
    int64_t gy = fx__grad(rc, d2 * T->dx1 - d1 * T->dx2);
    /* both within +-2^40 <=> both shifted values below 2^41 <=> their OR is */
    if ((((uint64_t)gx + (uint64_t)FX_GRAD_MAX) | ((uint64_t)gy + (uint64_t)FX_GRAD_MAX)) >> 41) {
        T->gx[i] = T->gy[i] = 0;
        T->base[i] = (uint32_t)provoking + bias;
        return;
    }
    T->gx[i] = gx;
    T->gy[i] = gy;
    T->base[i] = (uint32_t)a0 + bias;
}

static void constant(fx_tri *T, int i, int64_t value, uint32_t bias)
{
    T->gx[i] = T->gy[i] = 0;
    T->base[i] = (uint32_t)value + bias;
}

#if FX_CONFIG_PERSPECTIVE
static uint32_t attr_at(const fx_tri *T, int i, int32_t px, int32_t row)
{
    int64_t v = T->gx[i] * (16 * (int64_t)px + 8 - T->x0) +
                T->gy[i] * (16 * (int64_t)row + 8 - T->y0);
    return T->base[i] + (uint32_t)((v + 8) >> 4);
}

static unsigned channel(const fx_raster_vertex *v, int ch)
{
    return ch == 0 ? v->r : ch == 1 ? v->g : ch == 2 ? v->b : v->a;
}

/* 1/((1/w) normalised): c = cq / q with q = 2^30 wmin / w; clamps the tiny errors. */
static uint32_t unq(uint32_t cq, uint32_t q)
{
    uint64_t c;
    if ((int32_t)cq <= 0)
        return 0;
    if ((int32_t)q <= 0)
        q = 1;
    c = ((uint64_t)cq << 30) / q;
    return c > 0xFF0000u ? 0xFF0000u : (uint32_t)c;
}

static uint32_t wdepth(const fx_context *ctx, const fx_tri *T, uint32_t q)
{
    int64_t w, z;
    if ((int32_t)q <= 0)
        q = 1;
    w = (int64_t)(((uint64_t)T->wmin << 30) / q);
    w -= ctx->wnear;
    if (w < 0)
        w = 0;
    if (w > (int64_t)ctx->wfar - ctx->wnear)
        w = (int64_t)ctx->wfar - ctx->wnear;
    z = (w * ctx->wscale) >> 16;
    return (z > (int64_t)FX_Z_MAX ? FX_Z_MAX : (uint32_t)z) + FX_BIAS;
}

/* (end - start) / k for k = 1..FX_CONFIG_PERSP_STEP, via a Q16 reciprocal. */
static uint32_t chunk_grad(uint32_t start, uint32_t end, int k)
{
    int64_t diff = (int64_t)end - (int64_t)start;
    int64_t rk = 65536 / k;
    return (uint32_t)(int64_t)((diff * rk) >> 16);
}

/* A span whose colour (or depth) is divided every FX_CONFIG_PERSP_STEP pixels: the span
 * loop sees linear runs between exact values. s holds the premultiplied values. */
static void span_chunked(const fx_context *ctx, const fx_tri *T, fx_span *s, uint32_t q,
                         fx_span_fn fn)
{
    const int step = FX_CONFIG_PERSP_STEP;
    fx_span c = *s;
    uint32_t gq = (uint32_t)T->gx[AQ];
    uint32_t pr = s->r, pg = s->g, pb = s->b, pa = s->a, z = s->z;
    int left = s->n;
    while (left > 0) {
        int len = left > step ? step : left, k;
        uint32_t q1;
        /* w-buffer: shorter runs while 1/w changes by more than 1/32 along one, which
         * bounds the error of the linear depth steps between divides. (Colour keeps the
         * plain rule — exact every FX_CONFIG_PERSP_STEP pixels from the span's first, the
         * last sample at its last pixel — which the conformance tests model.) */
        while (T->wbuffer && len > 1) {
            int32_t dq = (int32_t)((uint32_t)len * gq);
            int32_t lim = (int32_t)(q >> 5);
            if (dq <= lim && dq >= -lim)
                break;
            len >>= 1;
        }
        k = len < left ? len : len - 1; /* the end sample stays inside the span */
        q1 = q + (uint32_t)k * gq;
        c.n = len;
        if (T->persp_color) {
            c.r = unq(pr, q) + FX_BIAS;
            c.g = unq(pg, q) + FX_BIAS;
            c.b = unq(pb, q) + FX_BIAS;
            c.a = unq(pa, q) + FX_BIAS;
            if (k) {
                c.dr = chunk_grad(c.r, unq(pr + (uint32_t)k * s->dr, q1) + FX_BIAS, k);
                c.dg = chunk_grad(c.g, unq(pg + (uint32_t)k * s->dg, q1) + FX_BIAS, k);
                c.db = chunk_grad(c.b, unq(pb + (uint32_t)k * s->db, q1) + FX_BIAS, k);
                c.da = chunk_grad(c.a, unq(pa + (uint32_t)k * s->da, q1) + FX_BIAS, k);
            }
        } else {
            c.r = pr, c.g = pg, c.b = pb, c.a = pa;
        }
        if (T->wbuffer) {
            c.z = wdepth(ctx, T, q);
            if (k)
                c.dz = chunk_grad(c.z, wdepth(ctx, T, q1), k);
        } else {
            c.z = z;
        }
        fn(&c);
        pr += (uint32_t)len * s->dr;
        pg += (uint32_t)len * s->dg;
        pb += (uint32_t)len * s->db;
        pa += (uint32_t)len * s->da;
        z += (uint32_t)len * s->dz;
        q += (uint32_t)len * gq;
        c.color += len * (ctx->bytes_pp ? ctx->bytes_pp : 1);
        if (c.depth)
            c.depth += len;
        c.x += len;
        left -= len;
    }
}
#endif

#if FX_CONFIG_PERSPECTIVE
/* Rows [y, yend) between edges L (left) and R (right), with the q attribute and the
 * per-chunk divides (perspective colour, w-buffer). */
static void walk_chunked(fx_context *ctx, const fx_tri *T, fx_edge *L, fx_edge *R, int y,
                         int yend, const fx_span *s0, const fx_span_entry *fn)
{
    uint32_t a[FX_NATTR], sq[FX_NATTR], sq1[FX_NATTR], gx[FX_NATTR];
    const int n = T->nattr, w = ctx->width, bpp = ctx->bytes_pp;
    const int ry = y - ctx->band_y0;
    const int mono = ctx->format == FX_FMT_MONO1_PAGE;
    uint8_t *row = (uint8_t *)ctx->color[ctx->cur_buf] +
                   (size_t)(mono ? ry >> 3 : ry) * (size_t)ctx->stride;
    uint16_t *drow = s0->depth ? ctx->depth + (size_t)ry * (size_t)w : NULL;
    fx_span sp = *s0, *s = &sp;
    int i;
    for (i = 0; i < n; i++) {
        gx[i] = (uint32_t)T->gx[i];
        a[i] = attr_at(T, i, L->x, y);
        sq[i] = (uint32_t)T->gy[i] + (uint32_t)L->q * gx[i];
        sq1[i] = sq[i] + gx[i];
    }
    for (; y < yend; y++) {
        int xl = L->x, xr = R->x;
        int x0 = xl < 0 ? 0 : xl, x1 = xr > w ? w : xr;
        if (x0 < x1) {
            uint32_t off = (uint32_t)(x0 - xl);
            s->z = a[AZ] + off * gx[AZ];
            s->r = a[AR] + off * gx[AR];
            s->g = a[AG] + off * gx[AG];
            s->b = a[AB] + off * gx[AB];
            s->a = a[AA] + off * gx[AA];
            s->n = x1 - x0;
            s->x = x0;
            s->y = y;
            s->color = row + (size_t)x0 * (size_t)(mono ? 1 : bpp);
            s->depth = drow ? drow + x0 : NULL;
            span_chunked(ctx, T, s, a[AQ] + off * gx[AQ], fn->span);
        }
        if (edge_step(L)) {
            for (i = 0; i < n; i++)
                a[i] += sq1[i];
        } else {
            for (i = 0; i < n; i++)
                a[i] += sq[i];
        }
        edge_step(R);
        if (!mono)
            row += ctx->stride;
        else if (((y + 1 - ctx->band_y0) & 7) == 0)
            row += ctx->stride;
        if (drow)
            drow += w;
    }
}

#endif

/* The affine case: trapezoids walked by the loop fused with the state's span loop
 * (fx_trap_walk.inc). left_edge() points the trapezoid at a new left edge starting on
 * row y: the attribute values there, exactly from the planes, and their per-row steps
 * gy + q gx (plus gx when the DDA's remainder carries). The walker writes back where it
 * stopped, so a long left edge carries its values into the second half unchanged. */
static void trap_begin(fx_trap *t, fx_context *ctx, const fx_span *s, int y)
{
    const int ry = y - ctx->band_y0;
    const int mono = ctx->format == FX_FMT_MONO1_PAGE;
    t->width = ctx->width;
    t->stride = ctx->stride;
    t->band_y0 = ctx->band_y0;
    t->ctx = ctx;
    t->row = (uint8_t *)ctx->color[ctx->cur_buf] + (size_t)(mono ? ry >> 3 : ry) * (size_t)ctx->stride;
    t->drow = s->depth ? ctx->depth + (size_t)ry * (size_t)ctx->width : NULL;
    t->dz = s->dz, t->dr = s->dr, t->dg = s->dg, t->db = s->db, t->da = s->da;
}

static void left_edge(fx_trap *t, const fx_tri *T, const fx_edge *L, int y, int alpha)
{
    const uint32_t q = (uint32_t)L->q;
    const int64_t ox = 16 * (int64_t)L->x + 8 - T->x0, oy = 16 * (int64_t)y + 8 - T->y0;
    t->l = *L;
    t->sz = (uint32_t)T->gy[AZ] + q * t->dz;
    t->sr = (uint32_t)T->gy[AR] + q * t->dr;
    t->sg = (uint32_t)T->gy[AG] + q * t->dg;
    t->sb = (uint32_t)T->gy[AB] + q * t->db;
    t->z = T->base[AZ] + (uint32_t)((T->gx[AZ] * ox + T->gy[AZ] * oy + 8) >> 4);
    t->r_ = T->base[AR] + (uint32_t)((T->gx[AR] * ox + T->gy[AR] * oy + 8) >> 4);
    t->g = T->base[AG] + (uint32_t)((T->gx[AG] * ox + T->gy[AG] * oy + 8) >> 4);
    t->b = T->base[AB] + (uint32_t)((T->gx[AB] * ox + T->gy[AB] * oy + 8) >> 4);
    if (alpha) {
        t->sa = (uint32_t)T->gy[AA] + q * t->da;
        t->a = T->base[AA] + (uint32_t)((T->gx[AA] * ox + T->gy[AA] * oy + 8) >> 4);
    } else {
        t->sa = 0;
        t->a = T->base[AA];
    }
}

static int64_t clamp_z(uint32_t z)
{
    return z > FX_Z_MAX ? (int64_t)FX_Z_MAX : (int64_t)z;
}

void fx__draw_triangle(fx_context *ctx, const fx_state *st, const fx_raster_vertex *a,
                       const fx_raster_vertex *b, const fx_raster_vertex *c, int64_t area)
{
    const fx_raster_vertex *v[3];
    const fx_raster_vertex *prov = c; /* GL: the last vertex provokes flat colour */
    const fx_span_entry *fn = fx_span_get(ctx->span_index);
    int rows[5], ymid, ya, yb;
    int32_t xmin, xmax;
    fx_area_recip rc;
    fx_tri T;
    fx_edge L, E;
    fx_span s;

#if FX_CONFIG_TEXTURE
    if (ctx->tex) { /* textured: fx_raster_tex.c */
        fx__draw_triangle_tex(ctx, st, a, b, c, area);
        return;
    }
#endif
    if (!fn)
        return;
    if (area == 0)
        return;
    /* sort by y (each swap reverses the winding) and find the band's rows */
    if (!fx__tri_sort_rows(ctx, a, b, c, v, &area, rows))
        return;
    ymid = rows[1], ya = rows[3], yb = rows[4];
    xmin = a->x < b->x ? a->x : b->x;
    xmin = c->x < xmin ? c->x : xmin;
    xmax = a->x > b->x ? a->x : b->x;
    xmax = c->x > xmax ? c->x : xmax;
    if (xmax <= 8 || xmin > 16 * ctx->width - 8)
        return;

    fx__area_recip_init(&rc, area);
    T.x0 = v[0]->x;
    T.y0 = v[0]->y;
    T.dx1 = v[1]->x - v[0]->x;
    T.dy1 = v[1]->y - v[0]->y;
    T.dx2 = v[2]->x - v[0]->x;
    T.dy2 = v[2]->y - v[0]->y;
    T.nattr = AA + 1;
    T.chunked = T.persp_color = T.wbuffer = 0;
    T.wmin = 0;

#if FX_CONFIG_PERSPECTIVE
    if ((st->perspective || st->wbuffer) && v[0]->w > 0 && v[1]->w > 0 && v[2]->w > 0) {
        int64_t q[3];
        int i;
        fx32 wmin = v[0]->w;
        wmin = v[1]->w < wmin ? v[1]->w : wmin;
        wmin = v[2]->w < wmin ? v[2]->w : wmin;
        T.wmin = wmin;
        for (i = 0; i < 3; i++)
            q[i] = (int64_t)(((uint64_t)wmin << 30) / (uint32_t)v[i]->w);
        plane(&T, AQ, &rc, q[0], q[1], q[2], q[2], 0);
        T.nattr = AQ + 1;
        T.chunked = 1;
        T.wbuffer = st->wbuffer;
        T.persp_color = st->perspective && st->shade != FX_SHADE_FLAT;
        if (T.persp_color) {
            int ch;
            for (ch = 0; ch < 4; ch++) {
                int64_t c0 = ((int64_t)channel(v[0], ch) * 65536 * q[0]) >> 30;
                int64_t c1 = ((int64_t)channel(v[1], ch) * 65536 * q[1]) >> 30;
                int64_t c2 = ((int64_t)channel(v[2], ch) * 65536 * q[2]) >> 30;
                plane(&T, AR + ch, &rc, c0, c1, c2, c2, 0);
            }
        }
    }
#endif
    if (ctx->span_depth || T.wbuffer)
        plane(&T, AZ, &rc, clamp_z(v[0]->z), clamp_z(v[1]->z), clamp_z(v[2]->z),
              clamp_z(prov->z), FX_BIAS);
    else
        constant(&T, AZ, 0, FX_BIAS);
    if (!T.persp_color) {
        if (st->shade == FX_SHADE_FLAT) {
            constant(&T, AR, (int64_t)prov->r * 65536, FX_BIAS);
            constant(&T, AG, (int64_t)prov->g * 65536, FX_BIAS);
            constant(&T, AB, (int64_t)prov->b * 65536, FX_BIAS);
        } else {
            plane(&T, AR, &rc, (int64_t)v[0]->r * 65536, (int64_t)v[1]->r * 65536,
                  (int64_t)v[2]->r * 65536, (int64_t)prov->r * 65536, FX_BIAS);
            plane(&T, AG, &rc, (int64_t)v[0]->g * 65536, (int64_t)v[1]->g * 65536,
                  (int64_t)v[2]->g * 65536, (int64_t)prov->g * 65536, FX_BIAS);
            plane(&T, AB, &rc, (int64_t)v[0]->b * 65536, (int64_t)v[1]->b * 65536,
                  (int64_t)v[2]->b * 65536, (int64_t)prov->b * 65536, FX_BIAS);
        }
        /* Alpha only matters to alpha blending: no plane otherwise. */
        if (st->shade == FX_SHADE_FLAT || st->blend != FX_BLEND_ALPHA)
            constant(&T, AA, (int64_t)prov->a * 65536, FX_BIAS);
        else
            plane(&T, AA, &rc, (int64_t)v[0]->a * 65536, (int64_t)v[1]->a * 65536,
                  (int64_t)v[2]->a * 65536, (int64_t)prov->a * 65536, FX_BIAS);
    }

    s.ctx = ctx;
    s.dz = (uint32_t)T.gx[AZ];
    s.dr = (uint32_t)T.gx[AR];
    s.dg = (uint32_t)T.gx[AG];
    s.db = (uint32_t)T.gx[AB];
    s.da = (uint32_t)T.gx[AA];
    s.depth = ctx->span_depth ? ctx->depth : NULL;

    edge_init(&L, v[0], v[2], ya);
#if FX_CONFIG_PERSPECTIVE
    if (T.chunked) {
        /* The long edge v0 -> v2 runs through both halves; area > 0: it is the left one. */
        if (ya < ymid) {
            int y1 = ymid < yb ? ymid : yb;
            edge_init(&E, v[0], v[1], ya);
            if (area > 0)
                walk_chunked(ctx, &T, &L, &E, ya, y1, &s, fn);
            else
                walk_chunked(ctx, &T, &E, &L, ya, y1, &s, fn);
            ya = y1;
        }
        if (ya < yb) {
            edge_init(&E, v[1], v[2], ya);
            if (area > 0)
                walk_chunked(ctx, &T, &L, &E, ya, yb, &s, fn);
            else
                walk_chunked(ctx, &T, &E, &L, ya, yb, &s, fn);
        }
        return;
    }
#endif
    {
        fx_trap t;
        const int alpha = st->blend == FX_BLEND_ALPHA;
        trap_begin(&t, ctx, &s, ya);
        if (area > 0) { /* long edge on the left: its values run through both halves */
            left_edge(&t, &T, &L, ya, alpha);
            if (ya < ymid) {
                edge_init(&t.r, v[0], v[1], ya);
                t.y = ya;
                t.yend = ymid < yb ? ymid : yb;
                fn->trap(&t);
                ya = t.yend;
            }
            if (ya < yb) {
                edge_init(&t.r, v[1], v[2], ya);
                t.y = ya;
                t.yend = yb;
                fn->trap(&t);
            }
        } else { /* long edge on the right, a new left edge per half */
            t.r = L;
            if (ya < ymid) {
                edge_init(&E, v[0], v[1], ya);
                left_edge(&t, &T, &E, ya, alpha);
                t.y = ya;
                t.yend = ymid < yb ? ymid : yb;
                fn->trap(&t);
                ya = t.yend;
            }
            if (ya < yb) {
                edge_init(&E, v[1], v[2], ya);
                left_edge(&t, &T, &E, ya, alpha);
                t.y = ya;
                t.yend = yb;
                fn->trap(&t);
            }
        }
    }
}

void fx_raster_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                        const fx_raster_vertex *v2)
{
    int64_t area;
    uint8_t cull;
    if (ctx->mode == FX_MODE_IDLE)
        return;
    if ((fx__guard_bits(v0) | fx__guard_bits(v1) | fx__guard_bits(v2)) >> 18) {
        ctx->rejected++;
        return;
    }
    /* Shoelace sign on screen, y down: negative is counter-clockwise = front. */
    area = fx__area2(v0, v1, v2);
    cull = ctx->state.cull;
    if (area == 0 || (cull == FX_CULL_BACK && area > 0) || (cull == FX_CULL_FRONT && area < 0))
        return;
#if FX_CONFIG_BIN
    if (ctx->mode == FX_MODE_RECORD) {
        if (!ctx->arena_full && !fx__bin_triangle(ctx, v0, v1, v2)) {
            ctx->arena_full = 1;
            ctx->status = FX_ERR_ARENA_FULL;
        }
        return;
    }
#endif
    fx__draw_triangle(ctx, &ctx->state, v0, v1, v2, area);
}
