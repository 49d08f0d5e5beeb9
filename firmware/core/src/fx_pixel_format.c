/*
 * fx_pixel_format.c — format sizes, the band clear, the palette look-up table.
 */
#include <string.h>

#include "fx_pixel_pack.h"
#include "fx_raster_internal.h"

const uint8_t fx_bayer4[4][4] = {
    {0, 8, 2, 10},
    {12, 4, 14, 6},
    {3, 11, 1, 9},
    {15, 7, 13, 5},
};

int fx_format_bytes_pp(int format)
{
    switch (format) {
    case FX_FMT_RGB565_LE:
    case FX_FMT_RGB565_BE:
        return 2;
    case FX_FMT_RGB888:
        return 3;
    case FX_FMT_RGB332:
    case FX_FMT_L8:
    case FX_FMT_I8:
        return 1;
    default:
        return 0; /* MONO1: bits */
    }
}

/* The packed value of one pixel, as it is stored: 16-bit formats as the uint16 in memory
 * order (BE already swapped), RGB888 as 0xBBGGRR (bytes R, G, B), MONO1 as 0 or 1. */
uint32_t fx_pack_pixel(const fx_context *ctx, int x, int y, unsigned r, unsigned g,
                       unsigned b, int dither)
{
    unsigned t = dither ? fx_bayer4[y & 3][x & 3] : 0;
    switch (ctx->format) {
    case FX_FMT_RGB565_LE:
        return fx__pack565(r, g, b, t);
    case FX_FMT_RGB565_BE:
        return fx__bswap16(fx__pack565(r, g, b, t));
    case FX_FMT_RGB888:
        return r | (g << 8) | (b << 16);
    case FX_FMT_RGB332:
        return fx__pack332(r, g, b, t);
    case FX_FMT_L8:
        return fx__lum(r, g, b);
    case FX_FMT_I8:
        return ctx->palette_lut[fx__rgb444(r, g, b, t)];
    default:
        return fx__mono(r, g, b, dither, t);
    }
}

/* Fill n uint16 at p with v, word-wide where the address allows. */
static void fill16(uint16_t *p, size_t n, uint16_t v)
{
    if (((uintptr_t)p & 2) && n) {
        *p++ = v;
        n--;
    }
    {
        uint32_t w = (uint32_t)v * 0x10001u;
        uint32_t *q = (uint32_t *)(void *)p;
        size_t i, m = n / 2;
        for (i = 0; i < m; i++)
            q[i] = w;
        if (n & 1)
            p[n - 1] = v;
    }
}

void fx_band_clear(fx_context *ctx, void *buf, int rows)
{
    const uint8_t *c = ctx->clear_rgb;
    size_t px = (size_t)ctx->width * (size_t)rows;
    uint32_t v = fx_pack_pixel(ctx, 0, 0, c[0], c[1], c[2], 0);
    switch (ctx->bytes_pp) {
    case 2:
        fill16((uint16_t *)buf, px, (uint16_t)v);
        break;
    case 3: {
        uint8_t *p = (uint8_t *)buf;
        size_t i;
        for (i = 0; i < px; i++, p += 3) {
            p[0] = c[0];
            p[1] = c[1];
            p[2] = c[2];
        }
        break;
    }
    case 1:
        memset(buf, (int)v, px);
        break;
    default:
        memset(buf, v ? 0xFF : 0, fx_band_color_bytes((fx_format)ctx->format, ctx->width, rows));
        break;
    }
    if (ctx->depth)
        fill16(ctx->depth, px, ctx->clear_depth);
}

void fx_palette_build_lut(const uint8_t palette[768], uint8_t lut[4096])
{
    int cell;
    for (cell = 0; cell < 4096; cell++) {
        int r = ((cell >> 8) & 15) * 17, g = ((cell >> 4) & 15) * 17, b = (cell & 15) * 17;
        int i, best = 0;
        int32_t best_d = INT32_MAX;
        for (i = 0; i < 256; i++) {
            int dr = r - palette[3 * i], dg = g - palette[3 * i + 1], db = b - palette[3 * i + 2];
            int32_t d = dr * dr + dg * dg + db * db;
            if (d < best_d) {
                best_d = d;
                best = i;
            }
        }
        lut[cell] = (uint8_t)best;
    }
}
