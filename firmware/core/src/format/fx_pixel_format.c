/*
 * fx_pixel_format.c — format sizes, pixel packing and buffer fills (the palette look-up
 * table of I8 targets is built in palette/fx_palette.c).
 */
#include <string.h>

#include "format/fx_pixel_pack.h"

const uint8_t fx__bayer4[4][4] = {
    {0, 8, 2, 10},
    {12, 4, 14, 6},
    {3, 11, 1, 9},
    {15, 7, 13, 5},
};

int fx__format_bytes_pp(int format)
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
uint32_t fx__pack_pixel(const fx_context *ctx, int x, int y, unsigned r, unsigned g,
                        unsigned b, int dither)
{
    unsigned t = dither ? fx__bayer4[y & 3][x & 3] : 0;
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

/* The widest store the target does well (64 bits: one STRD on ARMv7-M, two STR on
 * ARMv6-M); may_alias because the buffers hold uint16 or bytes. */
#if FX_HAVE_MAY_ALIAS
typedef uint64_t FX_MAY_ALIAS fx_fill_word;
#else
typedef uint32_t fx_fill_word;
#endif

/* Fill n uint16 at p (2-aligned) with v: word-wide stores, sixteen per iteration (the
 * clear is a frame's longest loop: the loop overhead is then 2 of 18 instructions). */
void fx__fill16(uint16_t *p, size_t n, uint16_t v)
{
    fx_fill_word w = (fx_fill_word)v * (fx_fill_word)0x0001000100010001ull;
    fx_fill_word *q;
    size_t m, i;
    while (n && ((uintptr_t)p % sizeof(fx_fill_word))) {
        *p++ = v;
        n--;
    }
    q = (fx_fill_word *)(void *)p;
    m = n / (sizeof(fx_fill_word) / 2);
    for (i = 0; i + 16 <= m; i += 16) {
        fx_fill_word *o = q + i;
        o[0] = w, o[1] = w, o[2] = w, o[3] = w, o[4] = w, o[5] = w, o[6] = w, o[7] = w;
        o[8] = w, o[9] = w, o[10] = w, o[11] = w, o[12] = w, o[13] = w, o[14] = w, o[15] = w;
    }
    for (; i < m; i++)
        q[i] = w;
    p += m * (sizeof(fx_fill_word) / 2);
    n -= m * (sizeof(fx_fill_word) / 2);
    while (n--)
        *p++ = v;
}

/* RGB888: one pixel, then doubling copies of what is already there. */
void fx__fill24(uint8_t *p, size_t px, const uint8_t rgb[3])
{
    size_t done = 3, bytes = px * 3;
    p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2];
    while (done < bytes) {
        size_t n = bytes - done < done ? bytes - done : done;
        memcpy(p + done, p, n);
        done += n;
    }
}
