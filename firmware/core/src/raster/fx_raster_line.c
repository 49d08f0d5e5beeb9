/*
 * fx_raster_line.c — lines (Bresenham, seed §2.1) and points.
 *
 * Line pixel rule: the start pixel is the one containing v0 (floor(x/16), floor(y/16)),
 * the end pixel the one containing v1. Bresenham walks the major axis from the start pixel
 * and steps the minor axis when the accumulated error reaches one half (ties step), drawing
 * every pixel from the start up to but NOT including the end pixel (half-open like the
 * triangle rule, so a strip draws its shared vertices once; a line inside one pixel draws
 * nothing). Colour and depth are interpolated linearly along the major axis (value at step
 * i of n: v0 + (v1 - v0) i / n, one divide per line and attribute, none per pixel); the
 * depth test, depth write and blending apply as for triangles. Pixels are handed to the
 * span loop as horizontal runs (a y-major line's runs are single pixels).
 *
 * Point rule: a size x size square centred on the vertex: the pixels whose centres lie in
 * [x - size/2, x + size/2) x [y - size/2, y + size/2), with the vertex's colour and depth.
 */
#include "fx_raster_internal.h"

#if FX_CONFIG_LINES

#define FX_BIAS 0x8000u
#define FX_Z_MAX 0xFFFF0000u

static uint8_t *pixel_addr(fx_context *ctx, int x, int y)
{
    int ry = y - ctx->band_y0;
    uint8_t *base = (uint8_t *)ctx->color[ctx->cur_buf];
    if (ctx->format == FX_FMT_MONO1_PAGE)
        return base + (size_t)(ry >> 3) * (size_t)ctx->stride + (size_t)x;
    return base + (size_t)ry * (size_t)ctx->stride + (size_t)x * (size_t)ctx->bytes_pp;
}

static void emit(fx_context *ctx, const fx_state *st, fx_span *s, int x, int y, int n,
                 fx_span_fn fn)
{
    s->n = n;
    s->x = x;
    s->y = y;
    s->color = pixel_addr(ctx, x, y);
    s->depth = ctx->span_depth
                   ? ctx->depth + (size_t)(y - ctx->band_y0) * (size_t)ctx->width + (size_t)x
                   : NULL;
    (void)st;
    fn(s);
}

static uint32_t lerp_step(int64_t a, int64_t b, int n)
{
    return (uint32_t)(int64_t)((b - a) / n);
}

void fx__draw_line(fx_context *ctx, const fx_state *st, const fx_raster_vertex *v0,
                   const fx_raster_vertex *v1)
{
    const fx_span_entry *entry = fx_span_get(ctx->span_index);
    fx_span_fn fn = entry ? entry->span : NULL;
    int x = v0->x >> 4, y = v0->y >> 4, xe = v1->x >> 4, ye = v1->y >> 4;
    int dx = xe > x ? xe - x : x - xe, dy = ye > y ? ye - y : y - ye;
    int sx = xe > x ? 1 : -1, sy = ye > y ? 1 : -1;
    int xmajor = dx >= dy, n = xmajor ? dx : dy, i, e;
    uint32_t z0 = v0->z > FX_Z_MAX ? FX_Z_MAX : v0->z, z1 = v1->z > FX_Z_MAX ? FX_Z_MAX : v1->z;
    uint32_t gz, gr, gg, gb, ga;
    uint32_t z, r, g, b, a;
    fx_span s;
    struct { int x; uint32_t z, r, g, b, a; } first = {0, 0, 0, 0, 0, 0}, last = first;
    int run_n = 0, run_y = 0;
    if (!fn || n == 0)
        return;
    if (st->shade == FX_SHADE_FLAT) {
        gr = gg = gb = ga = 0;
        r = (uint32_t)v1->r << 16, g = (uint32_t)v1->g << 16, b = (uint32_t)v1->b << 16,
        a = (uint32_t)v1->a << 16;
    } else {
        gr = lerp_step((int64_t)v0->r << 16, (int64_t)v1->r << 16, n);
        gg = lerp_step((int64_t)v0->g << 16, (int64_t)v1->g << 16, n);
        gb = lerp_step((int64_t)v0->b << 16, (int64_t)v1->b << 16, n);
        ga = lerp_step((int64_t)v0->a << 16, (int64_t)v1->a << 16, n);
        r = (uint32_t)v0->r << 16, g = (uint32_t)v0->g << 16, b = (uint32_t)v0->b << 16,
        a = (uint32_t)v0->a << 16;
    }
    gz = lerp_step(z0, z1, n);
    z = z0 + FX_BIAS, r += FX_BIAS, g += FX_BIAS, b += FX_BIAS, a += FX_BIAS;
    s.ctx = ctx;
    /* Within a run the span loop steps one pixel right; leftward runs start at their end. */
    s.dz = sx > 0 ? gz : 0u - gz;
    s.dr = sx > 0 ? gr : 0u - gr;
    s.dg = sx > 0 ? gg : 0u - gg;
    s.db = sx > 0 ? gb : 0u - gb;
    s.da = sx > 0 ? ga : 0u - ga;
    e = xmajor ? -dx : -dy;
    for (i = 0; i <= n; i++) {
        int inside = i < n && y >= ctx->band_y0 && y < ctx->band_y1 && x >= 0 && x < ctx->width;
        if (run_n && (!inside || y != run_y || !xmajor)) {
            const int leftward = sx < 0 && run_n > 1;
            s.z = leftward ? last.z : first.z;
            s.r = leftward ? last.r : first.r;
            s.g = leftward ? last.g : first.g;
            s.b = leftward ? last.b : first.b;
            s.a = leftward ? last.a : first.a;
            emit(ctx, st, &s, leftward ? last.x : first.x, run_y, run_n, fn);
            run_n = 0;
        }
        if (i == n)
            break;
        if (inside) {
            last.x = x, last.z = z, last.r = r, last.g = g, last.b = b, last.a = a;
            if (!run_n) {
                first = last;
                run_y = y;
            }
            run_n++;
        }
        z += gz, r += gr, g += gg, b += gb, a += ga;
        if (xmajor) {
            x += sx;
            e += 2 * dy;
            if (e >= 0) {
                y += sy;
                e -= 2 * dx;
            }
        } else {
            y += sy;
            e += 2 * dx;
            if (e >= 0) {
                x += sx;
                e -= 2 * dy;
            }
        }
    }
}

void fx__draw_point(fx_context *ctx, const fx_state *st, const fx_raster_vertex *v, int size)
{
    const fx_span_entry *entry = fx_span_get(ctx->span_index);
    fx_span_fn fn = entry ? entry->span : NULL;
    int half = size * 8;
    int x0 = fx__ceil16(v->x - half - 8), x1 = fx__ceil16(v->x + half - 8);
    int y0 = fx__ceil16(v->y - half - 8), y1 = fx__ceil16(v->y + half - 8), y;
    fx_span s;
    if (!fn)
        return;
    if (x0 < 0)
        x0 = 0;
    if (x1 > ctx->width)
        x1 = ctx->width;
    if (y0 < ctx->band_y0)
        y0 = ctx->band_y0;
    if (y1 > ctx->band_y1)
        y1 = ctx->band_y1;
    s.ctx = ctx;
    s.dz = s.dr = s.dg = s.db = s.da = 0;
    for (y = y0; x0 < x1 && y < y1; y++) {
        s.z = (v->z > FX_Z_MAX ? FX_Z_MAX : v->z) + FX_BIAS;
        s.r = ((uint32_t)v->r << 16) + FX_BIAS;
        s.g = ((uint32_t)v->g << 16) + FX_BIAS;
        s.b = ((uint32_t)v->b << 16) + FX_BIAS;
        s.a = ((uint32_t)v->a << 16) + FX_BIAS;
        emit(ctx, st, &s, x0, y, x1 - x0, fn);
    }
}

#endif

void fx_raster_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1)
{
#if FX_CONFIG_LINES
    if (ctx->mode == FX_MODE_IDLE)
        return;
    if (!fx__in_guard(v0) || !fx__in_guard(v1)) {
        ctx->rejected++;
        return;
    }
#if FX_CONFIG_BIN
    if (ctx->mode == FX_MODE_RECORD) {
        if (!ctx->arena_full && !fx__bin_line(ctx, v0, v1)) {
            ctx->arena_full = 1;
            ctx->status = FX_ERR_ARENA_FULL;
        }
        return;
    }
#endif
    fx__draw_line(ctx, &ctx->state, v0, v1);
#else
    (void)ctx, (void)v0, (void)v1;
#endif
}

void fx_raster_point(fx_context *ctx, const fx_raster_vertex *v, int size)
{
#if FX_CONFIG_LINES
    if (ctx->mode == FX_MODE_IDLE || size <= 0)
        return;
    if (size > 255)
        size = 255;
    if (!fx__in_guard(v)) {
        ctx->rejected++;
        return;
    }
#if FX_CONFIG_BIN
    if (ctx->mode == FX_MODE_RECORD) {
        if (!ctx->arena_full && !fx__bin_point(ctx, v, size)) {
            ctx->arena_full = 1;
            ctx->status = FX_ERR_ARENA_FULL;
        }
        return;
    }
#endif
    fx__draw_point(ctx, &ctx->state, v, size);
#else
    (void)ctx, (void)v, (void)size;
#endif
}
