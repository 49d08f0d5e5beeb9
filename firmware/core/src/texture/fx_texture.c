/*
 * fx_texture.c — texture descriptors, validation, texel decoding, wrap, the reference
 * sampler (the definitions of fixel/fx_texture.h), LOD log2, the MIP builder and binding.
 * The span loops (fx_raster_tex.c) inline the same operations from fx_texture_internal.h.
 */
#include "fixel/fx_texture.h"

#include <string.h>

#include "fx_texture_internal.h"

#if FX_CONFIG_TEXTURE

const uint32_t fx__tex_log2_table[33] = {
    0, 2909, 5732, 8473, 11136, 13727, 16248, 18704, 21098, 23433, 25711,
    27936, 30109, 32234, 34312, 36346, 38336, 40286, 42196, 44068, 45904, 47705,
    49472, 51207, 52911, 54584, 56229, 57845, 59434, 60997, 62534, 64047, 65536};

/* A 5- or 6-bit channel widened to 8 bits by replicating its top bits, times 257. */
#define REP5(x) (((((x) << 3) | ((x) >> 2)) & 255) * 257)
#define REP6(x) (((((x) << 2) | ((x) >> 4)) & 255) * 257)
#define REP5x8(i) REP5(i), REP5(i + 1), REP5(i + 2), REP5(i + 3), REP5(i + 4), REP5(i + 5), REP5(i + 6), REP5(i + 7)
#define REP6x8(i) REP6(i), REP6(i + 1), REP6(i + 2), REP6(i + 3), REP6(i + 4), REP6(i + 5), REP6(i + 6), REP6(i + 7)
#if FX__REP_SPLIT
const fx__rep_t fx__tex_rep5x257[32] = {REP5x8(0), REP5x8(8), REP5x8(16), REP5x8(24)};
const fx__rep_t fx__tex_rep6x257[64] = {REP6x8(0), REP6x8(8), REP6x8(16), REP6x8(24),
                                        REP6x8(32), REP6x8(40), REP6x8(48), REP6x8(56)};
#else
const fx__rep_t fx__tex_rep_x257[96] = {REP5x8(0),  REP5x8(8),  REP5x8(16), REP5x8(24), /* rep5 */
                                        REP6x8(0),  REP6x8(8),  REP6x8(16), REP6x8(24), /* rep6 */
                                        REP6x8(32), REP6x8(40), REP6x8(48), REP6x8(56)};
#endif

static int log2_exact(int n)
{
    int k = 0;
    if (n < 1 || n > (1 << FX_TEX_MAX_LOG2) || (n & (n - 1)))
        return -1;
    while ((1 << k) < n)
        k++;
    return k;
}

fx_status fx_texture_init(fx_texture *tex, fx_tex_format format, int width, int height,
                    const void *texels, const uint8_t *palette)
{
    int lw, lh;
    if (!tex || !texels)
        return FX_ERR_ARG;
    if ((int)format < FX_TEX_RGB565 || (int)format > FX_TEX_I4)
        return FX_ERR_TEX_FORMAT;
    lw = log2_exact(width);
    lh = log2_exact(height);
    if (lw < 0 || lh < 0)
        return FX_ERR_TEX_SIZE;
    if ((format == FX_TEX_I8 || format == FX_TEX_I4) && !palette)
        return FX_ERR_TEX_PALETTE;
    if (fx_texture_level_bytes(format, 1, 1) == 2 && ((uintptr_t)texels & 1u))
        return FX_ERR_ARG; /* 16-bit texels are read as aligned uint16 */
    memset(tex, 0, sizeof *tex);
    tex->format = (uint8_t)format;
    tex->log2_w = (uint8_t)lw;
    tex->log2_h = (uint8_t)lh;
    tex->levels = 1;
    tex->level[0] = texels;
    tex->palette = palette;
    return FX_OK;
}

fx_status fx_texture_set_levels(fx_texture *tex, int count, const void *const levels[])
{
    int i, maxl;
    if (!tex || !levels)
        return FX_ERR_ARG;
    maxl = 1 + (tex->log2_w > tex->log2_h ? tex->log2_w : tex->log2_h);
    if (count < 1 || count > maxl)
        return FX_ERR_TEX_LEVELS;
    for (i = 0; i < count; i++)
        if (!levels[i] || (fx_texture_level_bytes((fx_tex_format)tex->format, 1, 1) == 2 &&
                           ((uintptr_t)levels[i] & 1u)))
            return FX_ERR_TEX_LEVELS;
    for (i = 0; i < FX_TEX_MAX_LEVELS; i++)
        tex->level[i] = i < count ? levels[i] : NULL;
    tex->levels = (uint8_t)count;
    return FX_OK;
}

size_t fx_texture_level_bytes(fx_tex_format format, int width, int height)
{
    if (width < 1 || height < 1)
        return 0;
    switch (format) {
    case FX_TEX_RGB565:
    case FX_TEX_ARGB1555:
    case FX_TEX_ARGB4444:
        return (size_t)width * (size_t)height * 2;
    case FX_TEX_L8:
    case FX_TEX_I8:
        return (size_t)width * (size_t)height;
    case FX_TEX_I4:
        return (size_t)((width + 1) / 2) * (size_t)height;
    }
    return 0;
}

size_t fx_texture_mip_bytes(fx_tex_format format, int width, int height)
{
    size_t total = 0;
    int lw = log2_exact(width), lh = log2_exact(height);
    if (lw < 0 || lh < 0 || fx_texture_level_bytes(format, 1, 1) == 0)
        return 0;
    while (width > 1 || height > 1) {
        width = width > 1 ? width / 2 : 1;
        height = height > 1 ? height / 2 : 1;
        total += (fx_texture_level_bytes(format, width, height) + 3u) & ~(size_t)3;
    }
    return total;
}

void fx_texture_texel(const fx_texture *tex, int level, int x, int y, uint8_t rgba[4])
{
    fx__tex_texel(tex, level, x, y, rgba);
}

int fx_texture_wrap(int wrap, int i, int log2n)
{
    return fx__tex_wrap(wrap, i, log2n);
}

int32_t fx_texture_log2_q8(uint64_t x)
{
    return fx__tex_log2_q8(x);
}

static void encode(int format, const unsigned c[4], uint8_t *p)
{
    unsigned v;
    switch (format) {
    case FX_TEX_RGB565:
        v = ((c[0] >> 3) << 11) | ((c[1] >> 2) << 5) | (c[2] >> 3);
        break;
    case FX_TEX_ARGB1555:
        v = ((c[3] >> 7) << 15) | ((c[0] >> 3) << 10) | ((c[1] >> 3) << 5) | (c[2] >> 3);
        break;
    case FX_TEX_ARGB4444:
        v = ((c[3] >> 4) << 12) | ((c[0] >> 4) << 8) | ((c[1] >> 4) << 4) | (c[2] >> 4);
        break;
    default: /* L8 */
        p[0] = (uint8_t)c[0];
        return;
    }
    p[0] = (uint8_t)(v & 0xFF); /* texel data is little-endian u16 */
    p[1] = (uint8_t)(v >> 8);
}

fx_status fx_texture_build_mips(fx_texture *tex, void *dst, size_t dst_bytes)
{
    uint8_t *out = (uint8_t *)dst;
    const void *levels[FX_TEX_MAX_LEVELS];
    int lw, lh, l = 0, bpp;
    size_t need;
    if (!tex || !dst || !tex->level[0])
        return FX_ERR_ARG;
    if (tex->format == FX_TEX_I8 || tex->format == FX_TEX_I4 || tex->format < FX_TEX_RGB565 ||
        tex->format > FX_TEX_I4)
        return FX_ERR_TEX_FORMAT;
    need = fx_texture_mip_bytes((fx_tex_format)tex->format, 1 << tex->log2_w, 1 << tex->log2_h);
    if (dst_bytes < need)
        return FX_ERR_BUFFER;
    bpp = tex->format == FX_TEX_L8 ? 1 : 2;
    lw = tex->log2_w;
    lh = tex->log2_h;
    levels[0] = tex->level[0];
    tex->levels = 1; /* the source level only, while the next is built from it */
    while (lw > 0 || lh > 0) {
        int nw = lw > 0 ? lw - 1 : 0, nh = lh > 0 ? lh - 1 : 0;
        int sx = lw > 0, sy = lh > 0, x, y, k;
        fx_texture src = *tex;
        src.level[0] = levels[l];
        src.log2_w = (uint8_t)lw;
        src.log2_h = (uint8_t)lh;
        for (y = 0; y < (1 << nh); y++) {
            for (x = 0; x < (1 << nw); x++) {
                uint8_t t[4][4];
                unsigned c[4];
                fx__tex_texel(&src, 0, x << sx, y << sy, t[0]);
                fx__tex_texel(&src, 0, (x << sx) + sx, y << sy, t[1]);
                fx__tex_texel(&src, 0, x << sx, (y << sy) + sy, t[2]);
                fx__tex_texel(&src, 0, (x << sx) + sx, (y << sy) + sy, t[3]);
                for (k = 0; k < 4; k++) {
                    if (sx && sy)
                        c[k] = (t[0][k] + t[1][k] + t[2][k] + t[3][k] + 2u) >> 2;
                    else /* one axis already 1 wide: two distinct texels */
                        c[k] = (t[0][k] + t[sx ? 1 : 2][k] + 1u) >> 1;
                }
                encode(tex->format, c, out + ((size_t)y << nw << (bpp - 1)) +
                                           ((size_t)x << (bpp - 1)));
            }
        }
        l++;
        levels[l] = out;
        out += (((size_t)bpp << nw << nh) + 3u) & ~(size_t)3;
        lw = nw;
        lh = nh;
    }
    return fx_texture_set_levels(tex, l + 1, levels);
}

/* The texel (or bilinear sample) of one level: U, V level-0 Q16.16, l the level. */
static void sample_level(const fx_texture *tex, const fx_sampler *s, uint32_t U, uint32_t V,
                         int l, int bilinear, unsigned out[4])
{
    int lw = fx__tex_lw(tex, l), lh = fx__tex_lh(tex, l), k;
    int32_t ul = (int32_t)U >> l, vl = (int32_t)V >> l;
    uint8_t t[4][4];
    if (!bilinear) {
        int x = fx__tex_wrap(s->wrap_u, ul >> 16, lw), y = fx__tex_wrap(s->wrap_v, vl >> 16, lh);
        fx__tex_texel(tex, l, x, y, t[0]);
        for (k = 0; k < 4; k++)
            out[k] = t[0][k];
        return;
    }
    {
        int32_t su = (int32_t)((uint32_t)ul - 0x8000u), sv = (int32_t)((uint32_t)vl - 0x8000u);
        unsigned fx = ((uint32_t)su >> 8) & 255, fy = ((uint32_t)sv >> 8) & 255;
        int x0 = fx__tex_wrap(s->wrap_u, su >> 16, lw), x1 = fx__tex_wrap(s->wrap_u, (su >> 16) + 1, lw);
        int y0 = fx__tex_wrap(s->wrap_v, sv >> 16, lh), y1 = fx__tex_wrap(s->wrap_v, (sv >> 16) + 1, lh);
        fx__tex_texel(tex, l, x0, y0, t[0]);
        fx__tex_texel(tex, l, x1, y0, t[1]);
        fx__tex_texel(tex, l, x0, y1, t[2]);
        fx__tex_texel(tex, l, x1, y1, t[3]);
        for (k = 0; k < 4; k++)
            out[k] = fx__tex_bilerp(t[0][k], t[1][k], t[2][k], t[3][k], fx, fy);
    }
}

void fx__tex_fetch(const fx_texture *tex, const fx_sampler *s, const fx__tex_pick *p, uint32_t U, uint32_t V,
                   uint8_t rgba[4])
{
    unsigned a[4], b[4];
    int k;
    sample_level(tex, s, U, V, p->level, p->linear, a);
    if (!p->frac) {
        for (k = 0; k < 4; k++)
            rgba[k] = (uint8_t)a[k];
        return;
    }
    sample_level(tex, s, U, V, p->level + 1, p->linear, b);
    for (k = 0; k < 4; k++)
        rgba[k] = (uint8_t)((a[k] * (256 - p->frac) + b[k] * p->frac + 128) >> 8);
}

void fx__tex_pick_for(const fx_texture *tex, const fx_sampler *s, int32_t lod, fx__tex_pick *p)
{
    const unsigned min = s->filter;
    const int last = tex->levels - 1;
    int linear;
    p->level = 0;
    p->frac = 0;
    if (lod <= 0) { /* magnification */
        p->linear = s->mag_filter == FX_MAG_LINEAR;
        return;
    }
    linear = (int)(min & 1u); /* the min filter's texel filter */
    p->linear = linear;
    if (min < FX_MIN_NEAREST_MIPMAP_NEAREST || last == 0)
        return;
    if (min < FX_MIN_NEAREST_MIPMAP_LINEAR) {
        p->level = fx__tex_level_nearest(lod, last);
        return;
    }
    {
        const int d = lod >> 8;
        const unsigned f = (unsigned)lod & 255u;
        if (d >= last) {
            p->level = last;
        } else {
            p->level = d;
            p->frac = f;
        }
    }
}

void fx_texture_sample_texel(const fx_texture *tex, const fx_sampler *s, uint32_t U,
                             uint32_t V, int32_t lod, uint8_t rgba[4])
{
    fx__tex_pick p;
    fx__tex_pick_for(tex, s, lod, &p);
    fx__tex_fetch(tex, s, &p, U, V, rgba);
}

void fx_texture_sample(const fx_texture *tex, const fx_sampler *s, fx32 u, fx32 v, int32_t lod,
                       uint8_t rgba[4])
{
    /* u * width in Q16.16, modulo 2^32 (see the limits in fx_texture.h) */
    fx_texture_sample_texel(tex, s, (uint32_t)u << tex->log2_w, (uint32_t)v << tex->log2_h, lod,
                            rgba);
}

#else

typedef int fx_texture_left_out; /* FX_CONFIG_TEXTURE=0: an empty unit is not C99 */

#endif
