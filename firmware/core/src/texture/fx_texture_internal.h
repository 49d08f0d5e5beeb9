/*
 * fx_texture_internal.h — texel decoding, wrap, filter weights and LOD maths shared by the
 * reference sampler (fx_texture.c) and the textured span loops (not public API). The
 * definitions are those of fixel/fx_texture.h.
 */
#ifndef FIXEL_FX_TEXTURE_INTERNAL_H
#define FIXEL_FX_TEXTURE_INTERNAL_H

#include <stdint.h>

#include "fixel/fx_texture.h"
#include "math/fx_arith.h"

/* round(65536 log2(1 + i/32)), i = 0..32 (fx_texture.c). */
extern const uint32_t fx__tex_log2_table[33];

static inline int fx__tex_lw(const fx_texture *t, int l)
{
    return t->log2_w > l ? t->log2_w - l : 0;
}
static inline int fx__tex_lh(const fx_texture *t, int l)
{
    return t->log2_h > l ? t->log2_h - l : 0;
}

/* GL wrap of integer texel index i on an axis of 2^n texels. */
static inline int fx__tex_wrap(int wrap, int i, int n)
{
    int w = 1 << n;
    if (wrap == FX_WRAP_CLAMP)
        return i < 0 ? 0 : i >= w ? w - 1 : i;
    if (wrap == FX_WRAP_MIRROR) /* i mod 2w; the upper half reflected: ~m & (w - 1) */
        return (i & w) ? (~i & (w - 1)) : (i & (w - 1));
    return i & (w - 1);
}

/* A 16-bit texel: little-endian, 2-aligned (fx_texture_init checks). */
static inline unsigned fx__tex_u16(const uint8_t *p)
{
#if FX_LITTLE_ENDIAN
    return *(const uint16_t *)(const void *)p;
#else
    return (unsigned)p[0] | ((unsigned)p[1] << 8);
#endif
}

/* rep5(i) * 257 and rep6(i) * 257 (fx_texture.c): the modulate of the RGB565 span loops.
 * One table (rep6 after rep5) so that a loop holds one base address for its three
 * look-ups; two on ARMv6-M, whose loads take no offset besides the index and whose loop
 * comes out better loading each table's address (measured). */
#define FX__REP_SPLIT FX_ARCH_ARMV6M
/* Entries of 32 bits on x86-64, whose multiply then takes the entry as its memory operand
 * (no zero-extending load per channel), else of 16. */
#if FX_HAVE_X86_ASM
typedef uint32_t fx__rep_t;
#else
typedef uint16_t fx__rep_t;
#endif
#if FX__REP_SPLIT
extern const fx__rep_t fx__tex_rep5x257[32];
extern const fx__rep_t fx__tex_rep6x257[64];
#define FX__TEX_REP5(i) fx__tex_rep5x257[i]
#define FX__TEX_REP6(i) fx__tex_rep6x257[i]
#else
extern const fx__rep_t fx__tex_rep_x257[96];
#define FX__TEX_REP5(i) fx__tex_rep_x257[i]
#define FX__TEX_REP6(i) fx__tex_rep_x257[32 + (i)]
#endif

static inline unsigned fx__tex_rep5(unsigned c5)
{
    return (c5 << 3) | (c5 >> 2);
}

static inline void fx__tex_palette(const fx_texture *t, unsigned i, uint8_t rgba[4])
{
    rgba[0] = t->palette[3 * i];
    rgba[1] = t->palette[3 * i + 1];
    rgba[2] = t->palette[3 * i + 2];
    rgba[3] = t->palette_alpha ? t->palette_alpha[i] : 255;
}

/* The raw texel index (I8 / I4) at (x, y) of level l. */
static inline unsigned fx__tex_index(const fx_texture *t, int l, int x, int y)
{
    const uint8_t *p = (const uint8_t *)t->level[l];
    int lw = fx__tex_lw(t, l);
    if (t->format == FX_TEX_I4) {
        int rowb = lw ? 1 << (lw - 1) : 1;
        unsigned b = p[(size_t)y * (size_t)rowb + (size_t)(x >> 1)];
        return (x & 1) ? b >> 4 : b & 15;
    }
    return p[((size_t)y << lw) + (size_t)x];
}

/* Decoded RGBA8 of texel (x, y) of level l (in range). */
static inline void fx__tex_texel(const fx_texture *t, int l, int x, int y, uint8_t rgba[4])
{
    const uint8_t *p = (const uint8_t *)t->level[l];
    size_t o = ((size_t)y << fx__tex_lw(t, l)) + (size_t)x;
    unsigned v;
    switch (t->format) {
    case FX_TEX_RGB565:
        v = fx__tex_u16(p + 2 * o);
        rgba[0] = (uint8_t)fx__tex_rep5(v >> 11);
        rgba[1] = (uint8_t)((((v >> 5) & 63) << 2) | (((v >> 5) & 63) >> 4));
        rgba[2] = (uint8_t)fx__tex_rep5(v & 31);
        rgba[3] = 255;
        return;
    case FX_TEX_ARGB1555:
        v = fx__tex_u16(p + 2 * o);
        rgba[0] = (uint8_t)fx__tex_rep5((v >> 10) & 31);
        rgba[1] = (uint8_t)fx__tex_rep5((v >> 5) & 31);
        rgba[2] = (uint8_t)fx__tex_rep5(v & 31);
        rgba[3] = (v & 0x8000u) ? 255 : 0;
        return;
    case FX_TEX_ARGB4444:
        v = fx__tex_u16(p + 2 * o);
        rgba[0] = (uint8_t)(((v >> 8) & 15) * 17);
        rgba[1] = (uint8_t)(((v >> 4) & 15) * 17);
        rgba[2] = (uint8_t)((v & 15) * 17);
        rgba[3] = (uint8_t)((v >> 12) * 17);
        return;
    case FX_TEX_L8:
        rgba[0] = rgba[1] = rgba[2] = p[o];
        rgba[3] = 255;
        return;
    default: /* I8, I4 */
        fx__tex_palette(t, fx__tex_index(t, l, x, y), rgba);
        return;
    }
}

/* Bilinear mix of four 8-bit values, weights fx, fy in 0..255 (of 256). */
static inline unsigned fx__tex_bilerp(unsigned c00, unsigned c10, unsigned c01, unsigned c11,
                                      unsigned fx, unsigned fy)
{
    unsigned top = c00 * (256 - fx) + c10 * fx, bot = c01 * (256 - fx) + c11 * fx;
    return (top * (256 - fy) + bot * fy + 32768u) >> 16;
}

/* Nearest-MIP level for lambda (Q8.8) > 0: ceil(lambda + 1/2) - 1, clamped to last. */
static inline int fx__tex_level_nearest(int32_t lod, int last)
{
    int l;
    if (lod <= 128)
        return 0;
    l = (int)((lod + 128 + 255) >> 8) - 1;
    return l > last ? last : l;
}

/* The log2 of a 13-bit mantissa m (bits 0..12 below the leading one) in Q8 from the
 * table, with linear interpolation. */
static inline int32_t fx__tex_log2_frac(uint32_t m)
{
    const int i = (int)(m >> 8);
    const uint32_t f = m & 255u;
    const uint32_t t = fx__tex_log2_table[i] + (((fx__tex_log2_table[i + 1] - fx__tex_log2_table[i]) * f) >> 8);
    return (int32_t)((t + 128) >> 8); /* rounded: lambda is not biased towards a level */
}

/* log2(x / 65536) in Q8.8 for 32-bit x > 0 (x == 0 gives a very negative value). */
static inline int32_t fx__tex_log2_q8_32(uint32_t x)
{
    int bl;
    uint32_t m;
    if (!x)
        return -(64 << 8);
    bl = 31 - fx__clz32(x);
    m = (bl >= 13 ? x >> (bl - 13) : x << (13 - bl)) & 0x1FFFu;
    return (int32_t)(bl - 16) * 256 + fx__tex_log2_frac(m);
}

/* log2(x / 65536) in Q8.8, x > 0: the integer part from the bit length, the fraction from
 * the table with linear interpolation on the next 13 bits (error below 1/1000 of a level
 * before the final rounding down to 1/256). */
static inline int32_t fx__tex_log2_q8(uint64_t x)
{
    const uint32_t hi = (uint32_t)(x >> 32);
    int bl;
    if (!hi)
        return fx__tex_log2_q8_32((uint32_t)x);
    bl = 63 - fx__clz32(hi);
    return (int32_t)(bl - 16) * 256 + fx__tex_log2_frac((uint32_t)(x >> (bl - 13)) & 0x1FFFu);
}

/* lambda (Q8.8) from the squared texel-space lengths of the derivative vectors d/dx and
 * d/dy, given as len2 = (dU^2 + dV^2) with dU, dV in Q16.16 texels per pixel, each scaled
 * down by 2^shift (so the true squared length is len2 * 4^shift): log2 rho = (log2 len2
 * + 2 shift) / 2, relative to Q16.16. */
static inline int32_t fx__tex_lambda(uint64_t len2x, uint64_t len2y, int shift)
{
    uint64_t m = len2x > len2y ? len2x : len2y;
    /* log2 of m as Q32.32 (squared Q16.16), via the Q16.16 function: log2(m / 2^32) */
    int32_t l2 = fx__tex_log2_q8(m) - 16 * 256; /* fx__tex_log2_q8 assumes 2^16 = 1 */
    return (l2 + 2 * shift * 256 + 1) >> 1;
}

/* The colour-map row for a light level 0..255: fx_colormap_row() of fx_palette.h,
 * round(level (rows - 1) / 255) without a divide (rows 2..256). */
static inline unsigned fx__tex_cmap_row(unsigned level, unsigned rows)
{
    unsigned x = level * (rows - 1u) + 128u;
    return (x + (x >> 8)) >> 8;
}

/* The MIP level a nearest-MIP min filter samples for lambda (Q8.8); 0 for the others
 * (indexed shading: nearest texels of that level, fx_texture.h). */
static inline int fx__tex_level_for(const fx_texture *t, unsigned min_filter, int32_t lod)
{
    if (min_filter != FX_MIN_NEAREST_MIPMAP_NEAREST && min_filter != FX_MIN_LINEAR_MIPMAP_NEAREST)
        return 0;
    return lod <= 0 ? 0 : fx__tex_level_nearest(lod, t->levels - 1);
}

/* What a sampler does at one lambda (the rules of fx_texture.h resolved once per triangle
 * or run): level `level` with the texel filter `linear`, and, when frac is not 0, level + 1
 * blended by frac / 256. Plain data: the span loops hand it to fx__tex_fetch per pixel,
 * so no pixel tests the filters or lambda, and none calls through a pointer. */
typedef struct fx__tex_pick {
    int level;
    unsigned frac;  /* 0: one level; 1..255: blending two levels */
    int linear;     /* 1: bilinear texels, 0: nearest */
} fx__tex_pick;

/* The pick of sampler s on tex at lambda lod (fx_texture.c). */
void fx__tex_pick_for(const fx_texture *tex, const fx_sampler *s, int32_t lod, fx__tex_pick *p);
/* The texel at (U, V) (level-0 texel coordinates, Q16.16) as pick p says (fx_texture.c). */
void fx__tex_fetch(const fx_texture *tex, const fx_sampler *s, const fx__tex_pick *p, uint32_t U, uint32_t V,
                   uint8_t rgba[4]);

/* lambda (Q8.8) from the four screen derivatives of the level-0 texel coordinates (Q16.16
 * per pixel): log2 of the longer of (du/dx, dv/dx) and (du/dy, dv/dy), in 32-bit
 * arithmetic (the vectors are scaled below 2^15 first, losing at most 1/2^14 of each). */
static inline int32_t fx__tex_lambda32(int32_t dux, int32_t dvx, int32_t duy, int32_t dvy)
{
    uint32_t a[4], m, lx, ly;
    int shift = 0, i;
    a[0] = dux < 0 ? 0u - (uint32_t)dux : (uint32_t)dux;
    a[1] = dvx < 0 ? 0u - (uint32_t)dvx : (uint32_t)dvx;
    a[2] = duy < 0 ? 0u - (uint32_t)duy : (uint32_t)duy;
    a[3] = dvy < 0 ? 0u - (uint32_t)dvy : (uint32_t)dvy;
    m = a[0] | a[1] | a[2] | a[3];
    while ((m >> shift) >= 0x8000u)
        shift++;
    for (i = 0; i < 4; i++)
        a[i] >>= shift;
    lx = a[0] * a[0] + a[1] * a[1];
    ly = a[2] * a[2] + a[3] * a[3];
    {
        const uint32_t m2 = lx > ly ? lx : ly;
        return (fx__tex_log2_q8_32(m2) - 16 * 256 + 2 * shift * 256 + 1) >> 1;
    }
}

#endif
