/*
 * fx_line.c — lines (Bresenham, seed §2.1): their own loop, one pixel at a time through
 * the span stage's pixel function (the same depth test, colour, blending and packing as
 * triangles; lines are never textured). Points are rectangles: fx_setup.c.
 *
 * Pixel rule: the start pixel is the one containing v0 (floor(x/16), floor(y/16)), the end
 * pixel the one containing v1. Bresenham walks the major axis from the start pixel and
 * steps the minor axis when the accumulated error reaches one half (ties step), drawing
 * every pixel from the start up to but NOT including the end pixel (half-open like the
 * triangle rule, so a strip draws its shared vertices once; a line inside one pixel draws
 * nothing). Colour and depth are interpolated linearly along the major axis (value at step
 * i of n: v0 + (v1 - v0) i / n, one divide per line and attribute, none per pixel).
 */
#include "raster/fx_raster_internal.h"
#include "span/fx_span.h"

#if FX_CONFIG_LINES

/* Attribute steps: (b - a) / n, the values within 31 bits so the difference fits. */
static uint32_t lerp_step(uint32_t a, uint32_t b, int n)
{
    return (uint32_t)((int32_t)(b - a) / n);
}

void fx__draw_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1)
{
    /* untextured, affine: the point key (the same state without texturing or perspective) */
    const uint32_t key = ctx->key & ~(uint32_t)FX_K_POINT_DROPS;
    int x = v0->x >> 4, y = v0->y >> 4, xe = v1->x >> 4, ye = v1->y >> 4;
    const int dx = xe > x ? xe - x : x - xe, dy = ye > y ? ye - y : y - ye;
    const int sx = xe > x ? 1 : -1, sy = ye > y ? 1 : -1;
    const int xmajor = dx >= dy, n = xmajor ? dx : dy;
    const int bpp = ctx->bytes_pp ? ctx->bytes_pp : 1, mono = ctx->format == FX_FMT_MONO1_PAGE;
    const uint32_t z0 = ((v0->z > 0xFFFF0000u ? 0xFFFF0000u : v0->z) >> 1) + (1u << 14);
    const uint32_t z1 = ((v1->z > 0xFFFF0000u ? 0xFFFF0000u : v1->z) >> 1) + (1u << 14);
    const int flat = ctx->state.shade == FX_SHADE_FLAT;
    const fx_raster_vertex *c0 = flat ? v1 : v0; /* flat: the last vertex's colour */
    uint32_t z = z0, r = ((uint32_t)c0->r << 23) + (1u << 22), g = ((uint32_t)c0->g << 23) + (1u << 22);
    uint32_t b = ((uint32_t)c0->b << 23) + (1u << 22), a = ((uint32_t)c0->a << 23) + (1u << 22);
    uint32_t gz, gr = 0, gg = 0, gb = 0, ga = 0;
    int i, e;
    if (!ctx->point_loop || n == 0)
        return;
    gz = lerp_step(z0, z1, n);
    if (!flat) {
        gr = lerp_step(r, ((uint32_t)v1->r << 23) + (1u << 22), n);
        gg = lerp_step(g, ((uint32_t)v1->g << 23) + (1u << 22), n);
        gb = lerp_step(b, ((uint32_t)v1->b << 23) + (1u << 22), n);
        ga = lerp_step(a, ((uint32_t)v1->a << 23) + (1u << 22), n);
    }
    e = xmajor ? -dx : -dy;
    for (i = 0; i < n; i++) {
        if (y >= ctx->band_y0 && y < ctx->band_y1 && x >= 0 && x < ctx->width) {
            const int ry = y - ctx->band_y0;
            uint8_t *p = (uint8_t *)ctx->color[ctx->cur_buf] +
                         (size_t)(mono ? ry >> 3 : ry) * (size_t)ctx->stride + (size_t)x * (size_t)bpp;
            uint16_t *d = (key & FX_K_DEPTH) ? ctx->depth + (size_t)ry * (size_t)ctx->width + (size_t)x : NULL;
            fx__line_pixel(ctx, key, p, d, x, y, z, r, g, b, a);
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

#endif
