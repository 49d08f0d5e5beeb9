/*
 * fx_span_body.h — the one span template (not public API): the trapezoid walk, the
 * perspective chunks and the pixel loop for every draw state, written once as inline
 * functions of the key (span/fx_span.h). Compiled with a constant key it is a specialised
 * loop (every test of the key folds away); with the key read from the span state it is
 * the family's compact generic loop. TinyGL's ztriangle.h and tgx's shader template are
 * the models.
 *
 * Pixel rules (the definitions every loop, specialised or generic, implements):
 *   depth   zz = z >> 15 against the stored value with the state's function; a passing
 *           fragment stores zz when depth write is on (after the alpha test)
 *   colour  c = v >> 23 per channel (rounded: the values carry a bias of 1/2)
 *   texture MODULATE t * c / 255 rounded (fx__div255), REPLACE t, DECAL (fx_texture.h);
 *           the alpha test keeps a >= alpha_ref. The texel: the specialised nearest
 *           path fetches it raw; otherwise the mag / min filters and levels are resolved
 *           once per run of pixels (fx__tex_pick_for at the run's lambda: per affine span,
 *           per perspective chunk) and each pixel fetches as the run's pick says, so no pixel tests
 *           a filter; FX_K_REF calls the reference sampler per pixel instead
 *   blend   alpha: round((s a + d (255 - a)) / 255), additive: min(255, s + d), with the
 *           destination read back in the target format
 *   store   packed per format (format/fx_pixel_pack.h), dithered with the 4x4 Bayer
 *           matrix keyed to frame coordinates when the state asks
 * Perspective (FX_K_CHUNK): along each span the perspective attributes are exact (one
 * reciprocal of q) at the span's first pixel, every 2^persp_shift pixels after it and at
 * its last pixel, and linear between; the w-buffer also shortens a chunk while 1/w changes
 * by more than 1/32 along it.
 */
#ifndef FIXEL_FX_SPAN_BODY_H
#define FIXEL_FX_SPAN_BODY_H

#include <stddef.h>
#include <stdint.h>

#include "format/fx_pixel_pack.h"
#include "math/fx_arith.h"
#include "span/fx_span.h"
#if FX_CONFIG_TEXTURE
#include "texture/fx_texture_internal.h"
#endif

/* The values of one pixel: see fx_span.h for the representation. */
typedef struct fx_px {
    uint32_t z, r, g, b, a, u, v;
} fx_px;

/* FX_K_REPEAT's texel masks, 2^lw - 1 and (2^lh - 1) 2^lw (fx__texel; times 2^16 on
 * x86-64). On x86-64 they live in memory (FX_ESCAPE), so that the pixel loop takes them as
 * memory operands rather than as spilled registers reloaded (textured 1.3 % less); apart
 * from the view, whose other fields the row code would then read again after every run. */
typedef struct fx_tmasks {
    uint32_t umask, vmask;
} fx_tmasks;
#define FX__TMASK_SHIFT (FX_HAVE_X86_ASM ? 16 : 0)

/* What the pixel loop reads of the bound texture, loaded once per trapezoid (the loop's
 * stores could otherwise make the compiler read them again per pixel). */
typedef struct fx_tview {
    const fx_tmasks *m;      /* the walk's masks */
    const uint8_t *texels;   /* level 0 */
    int lw, lh;              /* log2 of its size */
    int wrap_u, wrap_v;
    /* the span state's byte fields, read once: a byte-typed read may alias any store, so
     * read from S they would be loaded again after every pixel written */
    int persp_shift, ku, kv;
    fx_px step;              /* the planes' per-pixel steps, set once per trapezoid */
} fx_tview;

#define FX__FMT(key) ((key) & FX_K_FMT_MASK)
#define FX__BLEND(key) FX_K_GET(key, FX_K_BLEND_SHIFT, 2)
#define FX__MIN(key) FX_K_GET(key, FX_K_FILTER_SHIFT, 3) /* fx_min_filter */
#define FX__MAG(key) (((key) & FX_K_MAG) ? 1u : 0u)        /* fx_mag_filter */
/* lambda matters: a MIP min filter, or mag and min filters of different texel filters */
#define FX__NEED_LOD(key) (FX__MIN(key) >= FX_MIN_NEAREST_MIPMAP_NEAREST || FX__MAG(key) != (FX__MIN(key) & 1u))
#define FX__TFMT(key) FX_K_GET(key, FX_K_TFMT_SHIFT, 3)
static FX_INLINE int fx__bpp(uint32_t key)
{
    const uint32_t f = FX__FMT(key);
    return f == FX_FMT_RGB888 ? 3 : (f == FX_FMT_RGB565_LE || f == FX_FMT_RGB565_BE) ? 2 : 1;
}

/* The depth test: 1 when the fragment passes. */
static FX_INLINE int fx__depth_pass(uint32_t key, unsigned zz, unsigned dv)
{
    const unsigned mask = FX_K_GET(key, FX_K_DFUNC_SHIFT, 3); /* 1 less, 2 equal, 4 greater */
    const unsigned code = zz < dv ? 1u : (zz == dv ? 2u : 4u);
    return (code & mask) != 0;
}

/* The destination pixel as RGB (blending reads it back). */
static FX_INLINE void fx__read_dst(const fx_context *ctx, uint32_t key, const uint8_t *p, int y,
                                   unsigned *r, unsigned *g, unsigned *b)
{
    switch (FX__FMT(key)) {
    case FX_FMT_RGB565_LE:
        fx__unpack565(*(const uint16_t *)(const void *)p, r, g, b);
        return;
    case FX_FMT_RGB565_BE:
        fx__unpack565(fx__bswap16(*(const uint16_t *)(const void *)p), r, g, b);
        return;
    case FX_FMT_RGB888:
        *r = p[0], *g = p[1], *b = p[2];
        return;
    case FX_FMT_RGB332:
        fx__unpack332(*p, r, g, b);
        return;
    case FX_FMT_L8:
        *r = *g = *b = *p;
        return;
    case FX_FMT_I8:
        *r = ctx->palette[3 * *p], *g = ctx->palette[3 * *p + 1], *b = ctx->palette[3 * *p + 2];
        return;
    default: /* MONO1 */
        *r = *g = *b = (*p >> ((y - ctx->band_y0) & 7) & 1u) ? 255u : 0u;
        return;
    }
}

/* Stores the 8-bit colour (r, g, b) at p in the target format. */
static FX_INLINE void fx__store(const fx_context *ctx, uint32_t key, uint8_t *p, int x, int y,
                                unsigned r, unsigned g, unsigned b)
{
    const unsigned t = (key & FX_K_DITHER) ? fx__bayer4[y & 3][x & 3] : 0u;
    switch (FX__FMT(key)) {
    case FX_FMT_RGB565_LE:
        *(uint16_t *)(void *)p = (uint16_t)fx__pack565(r, g, b, t);
        return;
    case FX_FMT_RGB565_BE:
        *(uint16_t *)(void *)p = fx__bswap16(fx__pack565(r, g, b, t));
        return;
    case FX_FMT_RGB888:
        p[0] = (uint8_t)r, p[1] = (uint8_t)g, p[2] = (uint8_t)b;
        return;
    case FX_FMT_RGB332:
        *p = (uint8_t)fx__pack332(r, g, b, t);
        return;
    case FX_FMT_L8:
        *p = (uint8_t)fx__lum(r, g, b);
        return;
    case FX_FMT_I8:
        *p = ctx->palette_lut[fx__rgb444(r, g, b, t)];
        return;
    default: {
        const unsigned bit = 1u << ((y - ctx->band_y0) & 7);
        if (fx__mono(r, g, b, (key & FX_K_DITHER) != 0, t))
            *p = (uint8_t)(*p | bit);
        else
            *p = (uint8_t)(*p & ~bit);
        return;
    }
    }
}

/* Blends (r, g, b) with alpha a over the destination at p, per the key's blend mode. */
static FX_INLINE void fx__blend(const fx_context *ctx, uint32_t key, const uint8_t *p, int y,
                                unsigned *r, unsigned *g, unsigned *b, unsigned a)
{
    unsigned dr, dg, db;
    fx__read_dst(ctx, key, p, y, &dr, &dg, &db);
    if (FX__BLEND(key) == FX_BLEND_ALPHA) {
        *r = fx__blend_alpha(*r, dr, a);
        *g = fx__blend_alpha(*g, dg, a);
        *b = fx__blend_alpha(*b, db, a);
    } else {
        *r = fx__blend_add(*r, dr);
        *g = fx__blend_add(*g, dg);
        *b = fx__blend_add(*b, db);
    }
}

/* An untextured RGB565 run without blending or dither on x86-64 keeps g and b doubled
 * (modulo 2^32: they stay below 2^31), for fx__pack565_top. */
#define FX__RGB2(key)                                                                              \
    (FX_HAVE_X86_ASM && !((key) & FX_K_TEX) && !FX__BLEND(key) && !((key) & FX_K_DITHER) &&          \
     (FX__FMT(key) == FX_FMT_RGB565_LE || FX__FMT(key) == FX_FMT_RGB565_BE))

/* One untextured fragment that passed the depth test; rgb2: g and b come doubled (the
 * FX__RGB2 runs; lines pass their own values, 0). */
static FX_INLINE void fx__frag_plain(const fx_context *ctx, uint32_t key, uint8_t *p, int x, int y,
                                     uint32_t r, uint32_t g, uint32_t b, uint32_t a, const int rgb2)
{
    const uint32_t fmt = FX__FMT(key);
    if (!FX__BLEND(key) && !(key & FX_K_DITHER) && (fmt == FX_FMT_RGB565_LE || fmt == FX_FMT_RGB565_BE)) {
        /* the top 5/6/5 bits of the rounded channels, straight from Q8.23 (g, b come
         * doubled in the FX__RGB2 shape) */
        const unsigned c = rgb2 ? fx__pack565_top(r, g, b) : ((r >> 26) << 11) | ((g >> 25) << 5) | (b >> 26);
        *(uint16_t *)(void *)p = (uint16_t)(fmt == FX_FMT_RGB565_BE ? fx__bswap16(c) : c);
        return;
    }
    {
        unsigned sr = r >> 23, sg = g >> 23, sb = b >> 23;
        if (FX__BLEND(key))
            fx__blend(ctx, key, p, y, &sr, &sg, &sb, a >> 23);
        fx__store(ctx, key, p, x, y, sr, sg, sb);
    }
}

#if FX_CONFIG_TEXTURE
/* One textured fragment that passed the depth test; returns 0 when the alpha test drops
 * it (no depth write then). */
/* The specialised texel path: RGB565 texels, nearest (mag and min), level 0 (fetched raw). */
#define FX__TEX565N(key)                                                                            \
    (!((key) & (FX_K_REF | FX_K_INDEXED | FX_K_MAG)) && FX__TFMT(key) == FX_TEX_RGB565 &&          \
     FX__MIN(key) == FX_MIN_NEAREST)

/* RGB565 nearest with both axes REPEAT, where registers allow (not ARMv6-M): v scaled by
 * 2^lw for the run, so that the texel's offset is two masks (fx__texel, fx__run). */
#define FX__V_SCALED(key) (!FX_ARCH_ARMV6M && FX__TEX565N(key) && ((key) & FX_K_REPEAT))

/* The texel at (u, v) for the shading pass: the raw RGB565 word on the specialised path,
 * else the sampler's RGBA as r | g << 8 | b << 16 | a << 24: through the run's pick (the
 * filters resolved for its lambda), or the reference sampler per pixel (FX_K_REF). */
static FX_INLINE uint32_t fx__texel(const fx_span *S, const fx_tview *tv, uint32_t key, uint32_t u,
                                    uint32_t v, int32_t lod, const fx__tex_pick *pk)
{
    if (FX__TEX565N(key)) {
        const int lw = tv->lw, lh = tv->lh;
        int tx = (int32_t)u >> 16, ty = (int32_t)v >> 16;
        if (FX__V_SCALED(key)) {
            /* v comes scaled by 2^lw (fx__run): bits 16.. of it are ty 2^lw modulo the
             * texture (lw + lh <= 16), so the offset is two masks, no shift by lw */
            if (FX__TMASK_SHIFT) /* one shift: x86-64's operands take none */
                return fx__tex_u16(tv->texels + 2 * (size_t)(((v & tv->m->vmask) | (u & tv->m->umask)) >> 16));
            return fx__tex_u16(tv->texels + 2 * (size_t)(((v >> 16) & tv->m->vmask) | ((u >> 16) & tv->m->umask)));
        }
        if (key & FX_K_REPEAT) {
            tx &= (1 << lw) - 1;
            ty &= (1 << lh) - 1;
        } else {
            tx = fx__tex_wrap(tv->wrap_u, tx, lw);
            ty = fx__tex_wrap(tv->wrap_v, ty, lh);
        }
        return fx__tex_u16(tv->texels + 2 * (((size_t)ty << lw) + (size_t)tx));
    } else {
        uint8_t t[4];
        if (key & FX_K_REF)
            fx_texture_sample_texel(S->ctx->tex, S->ctx->sampler, u, v, lod, t);
        else
            fx__tex_fetch(S->ctx->tex, S->ctx->sampler, pk, u, v, t);
        return (uint32_t)t[0] | (uint32_t)t[1] << 8 | (uint32_t)t[2] << 16 | (uint32_t)t[3] << 24;
    }
}

/* One textured fragment that passed the depth test, from its texel (fx__texel); returns 0
 * when the alpha test drops it (no depth write then). */
static FX_INLINE int fx__frag_tex(const fx_span *S, uint32_t key, uint8_t *p, int x, int y,
                                  const fx_px *v, uint32_t texel, int32_t lod)
{
    const fx_context *ctx = S->ctx;
    const unsigned env = FX__ENV(key);
    const uint32_t fmt = FX__FMT(key);
    unsigned c[4];
    if (key & FX_K_INDEXED) {
        /* palette-aware shading: the texel index through the colour map and blend table */
        const fx_texture *tex = ctx->tex;
        const int l = fx__tex_level_for(tex, FX__MIN(key), lod);
        const int lw = fx__tex_lw(tex, l), lh = fx__tex_lh(tex, l);
        const int tx = fx__tex_wrap(ctx->sampler->wrap_u, (int32_t)v->u >> (16 + l), lw);
        const int ty = fx__tex_wrap(ctx->sampler->wrap_v, (int32_t)v->v >> (16 + l), lh);
        const unsigned idx = fx__tex_index(tex, l, tx, ty);
        unsigned o = idx;
        if ((key & FX_K_ATEST) && tex->palette_alpha && tex->palette_alpha[idx] < ctx->state.alpha_ref)
            return 0;
        if (env == FX_TEXENV_MODULATE) {
            const unsigned lum = fx__lum(v->r >> 23, v->g >> 23, v->b >> 23);
            o = ctx->colormap[fx__tex_cmap_row(lum, (unsigned)ctx->colormap_rows) * 256u + idx];
        }
        if (FX__BLEND(key) == FX_BLEND_ALPHA && ctx->blend_table)
            o = ctx->blend_table[o * 256u + *p];
        *p = (uint8_t)o;
        return 1;
    }
    if (FX__TEX565N(key) && env == FX_TEXENV_MODULATE && !FX__BLEND(key) &&
        !(key & (FX_K_DITHER | FX_K_ATEST)) && (fmt == FX_FMT_RGB565_LE || fmt == FX_FMT_RGB565_BE)) {
        /* round(t c / 255) = ((t c + 128) 257) >> 16 exactly, and t 257 comes from a table
         * of the replicated 5/6-bit texel channels: three multiplies, then the top bits */
        const unsigned o = (((FX__TEX_REP5(texel >> 11) * (v->r >> 23) + 32896u) >> 19) << 11) |
                           (((FX__TEX_REP6((texel >> 5) & 63u) * (v->g >> 23) + 32896u) >> 18) << 5) |
                           ((FX__TEX_REP5(texel & 31u) * (v->b >> 23) + 32896u) >> 19);
        *(uint16_t *)(void *)p = (uint16_t)(fmt == FX_FMT_RGB565_BE ? fx__bswap16(o) : o);
        return 1;
    }
    if (FX__TEX565N(key)) {
        c[0] = fx__tex_rep5(texel >> 11);
        c[1] = (((texel >> 5) & 63u) << 2) | ((texel >> 9) & 3u);
        c[2] = fx__tex_rep5(texel & 31u);
        c[3] = 255;
    } else {
        c[0] = texel & 255u, c[1] = (texel >> 8) & 255u, c[2] = (texel >> 16) & 255u, c[3] = texel >> 24;
    }
    if (env == FX_TEXENV_MODULATE) {
        c[0] = fx__div255(c[0] * (v->r >> 23));
        c[1] = fx__div255(c[1] * (v->g >> 23));
        c[2] = fx__div255(c[2] * (v->b >> 23));
        c[3] = fx__div255(c[3] * (v->a >> 23));
    } else if (env == FX_TEXENV_DECAL) {
        const unsigned ta = c[3];
        c[0] = fx__div255(c[0] * ta + (v->r >> 23) * (255u - ta));
        c[1] = fx__div255(c[1] * ta + (v->g >> 23) * (255u - ta));
        c[2] = fx__div255(c[2] * ta + (v->b >> 23) * (255u - ta));
        c[3] = v->a >> 23;
    }
    if ((key & FX_K_ATEST) && c[3] < ctx->state.alpha_ref)
        return 0;
    if (FX__BLEND(key))
        fx__blend(ctx, key, p, y, &c[0], &c[1], &c[2], c[3]);
    fx__store(ctx, key, p, x, y, c[0], c[1], c[2]);
    return 1;
}
#endif

/* The loop shapes, chosen per core by measured counts (docs/bench.md), the same pixels
 * every way. A run with a depth test and 16-bit pixels steps one pointer on the Cortex-M
 * cores (the colour pixel at a constant distance from the depth pixel); elsewhere runs
 * index both buffers from the run's end with one counter; the remaining runs step both
 * pointers. Untextured trapezoids walk their edges ahead of the spans on ARMv7-M,
 * perspective ones everywhere (fx__walk). */
#define FX__ARM_M (FX_ARCH_ARMV6M || FX_ARCH_ARMV7M)
#define FX__BY_OFFSET(key) (FX__ARM_M && FX__SHAPED(key) && ((key) & FX_K_DEPTH) && fx__bpp(key) == 2)
#define FX__BY_INDEX(key) (!FX__ARM_M && FX__SHAPED(key))
/* Textured runs take those shapes in the specialised loops only: the generic textured
 * loop, whose key is read at run time, keeps one shape (one copy of its pixel code). */
#define FX__SHAPED(key) (!((key) & FX_K_TEX) || FX_KEY_IS_CONSTANT(key))
/* The run's steps read from the planes once per trapezoid (fx_tview), else once per row,
 * as the registers of each core come out best (measured; the M4F's untextured loop at -Os
 * takes them once, at -O2 per row). */
#define FX__STEPS_ONCE(key) (!FX__ARM_M || (!((key) & FX_K_TEX) && (FX_ARCH_ARMV6M || FX_OPT_SIZE)))
/* x86-64 (two-operand adds from memory): the run's steps stay in memory, read again by
 * each pixel (FX_ESCAPE, then FX_RELOAD_BARRIER per pixel), so that a step is one add with
 * a memory operand rather than a reload and an add; the registers go to the values. */
#define FX__STEPS_IN_MEMORY(key) FX_HAVE_X86_ASM
#define FX__WALK_AHEAD(key) (FX__USE_Q(key) || (FX_ARCH_ARMV7M && !((key) & FX_K_TEX)))

/* One pixel at (x, y): p, d its colour and depth addresses, *v its values (then stepped by
 * *s to the next pixel's). The texel is fetched only for a fragment that passed the depth
 * test. */
static FX_INLINE void fx__pixel(const fx_span *S, const fx_tview *tv, uint32_t key, uint8_t *p,
                                uint16_t *d, int x, int y, fx_px *v, const fx_px *s, int32_t lod,
                                const void *pick)
{
    const unsigned zz = v->z >> 15;
    (void)lod, (void)S, (void)tv, (void)pick;
    /* one fragment site (the generic loops stay compact): depth test, then colour */
    if (!(key & FX_K_DEPTH) || fx__depth_pass(key, zz, *d)) {
        int kept = 1;
        /* a textured fragment without the alpha test is always kept: in the specialised
         * loops its depth is written first, so that zz is not live across the texel and the
         * shading (a register more for them: textured 0.3-1.8 % less on every core and
         * build; the untextured loops measured up to 2.6 % more that way, and the generic
         * ones would test it per pixel) */
        const int z_first = (key & FX_K_TEX) && !(key & FX_K_ATEST) && FX_KEY_IS_CONSTANT(key);
        if ((key & FX_K_DEPTH) && (key & FX_K_DWRITE) && z_first)
            *d = (uint16_t)zz;
#if FX_CONFIG_TEXTURE
        if (key & FX_K_TEX)
            kept = fx__frag_tex(S, key, p, x, y, v,
                                (key & FX_K_INDEXED) ? 0u
                                                     : fx__texel(S, tv, key, v->u, v->v, lod, (const fx__tex_pick *)pick),
                                lod);
        else
#endif
            fx__frag_plain(S->ctx, key, p, x, y, v->r, v->g, v->b, v->a, FX__RGB2(key));
        if ((key & FX_K_DEPTH) && (key & FX_K_DWRITE) && !z_first && kept)
            *d = (uint16_t)zz;
    }
    if (FX__USE_Z(key))
        v->z += s->z;
    if (FX__USE_RGB(key)) {
        v->r += s->r;
        v->g += s->g;
        v->b += s->b;
    }
    if (FX__USE_A(key))
        v->a += s->a;
    if (FX__USE_UV(key)) {
        v->u += s->u;
        v->v += s->v;
    }
}

/* n pixels from (x, y) rightwards: p, d their colour and depth addresses (d NULL without a
 * depth test), *vp the values at the first, *sp the per-pixel steps. */
static FX_INLINE void fx__run(const fx_span *S, const fx_tview *tv, uint32_t key, uint8_t *p,
                              uint16_t *d, int n, int x, int y, const fx_px *vp, const fx_px *sp, int32_t lod)
{
    const int bpp = fx__bpp(key);
    fx_px s = *sp;
    fx_px v = *vp;
    const void *pick = NULL;
    int i;
    if (FX__RGB2(key)) {
        v.g <<= 1, v.b <<= 1;
        s.g <<= 1, s.b <<= 1;
    }
#if FX_CONFIG_TEXTURE
    if (FX__V_SCALED(key)) {
        /* the texel row by mask (fx__texel): v and its step scaled by 2^lw, modulo 2^32 */
        v.v <<= tv->lw;
        s.v <<= tv->lw;
    }
    fx__tex_pick pk; /* the filters resolved once for the run (fx__texel) */
    pk.level = 0, pk.frac = 0, pk.linear = 0;
    if ((key & FX_K_TEX) && !FX__TEX565N(key) && !(key & (FX_K_INDEXED | FX_K_REF)))
        fx__tex_pick_for(S->ctx->tex, S->ctx->sampler, lod, &pk);
    pick = &pk;
#endif
    if (FX__BY_INDEX(key)) {
        /* indexed from the run's end, i = -n .. -1: one counter steps both buffers */
        uint8_t *const pe = p + n * bpp;
        uint16_t *const de = (key & FX_K_DEPTH) ? d + n : NULL;
        ptrdiff_t k;
        if (FX__STEPS_IN_MEMORY(key))
            FX_ESCAPE(&s);
        for (k = -n; k < 0; k++) {
            fx__pixel(S, tv, key, pe + k * bpp, (key & FX_K_DEPTH) ? de + k : NULL, x + n + (int)k, y, &v, &s,
                      lod, pick);
            if (FX__STEPS_IN_MEMORY(key))
                FX_RELOAD_BARRIER();
        }
    } else if (FX__BY_OFFSET(key)) {
        /* the colour pixel at a constant distance from the depth pixel: one pointer */
        const uintptr_t off = (uintptr_t)p - (uintptr_t)d;
        uint16_t *const de = d + n;
        do /* n >= 1 */
            fx__pixel(S, tv, key, (uint8_t *)(void *)((uintptr_t)d + off), d, x++, y, &v, &s, lod, pick);
        while (++d < de);
    } else {
        for (i = 0; i < n; i++, p += bpp)
            fx__pixel(S, tv, key, p, (key & FX_K_DEPTH) ? d + i : NULL, x + i, y, &v, &s, lod, pick);
    }
}

#if FX_CONFIG_PERSPECTIVE || FX_CONFIG_TEXTURE
/* The reciprocal of q for the perspective divides: exact in exact mode (persp_step 1,
 * FX_K_EXACT: fx__recip_norm), else to 2^-16 (fx__recip16, several times cheaper on cores
 * without a 64-bit multiply; a chunk's values need no more). The key is in scope. */
#define FX__PRECIP(q, s) ((key & FX_K_EXACT) ? fx__recip_norm(q, s) : fx__recip16(q, s))

/* P 2^30 / q for the premultiplied value P (unsigned, or signed: _s) and the reciprocal
 * of q from FX__PRECIP, rounded. */
static FX_INLINE uint32_t fx__unpersp(uint32_t key, uint32_t P, uint32_t rn, int s)
{
    return (key & FX_K_EXACT) ? fx__div_recip(P, rn, s) : fx__div16(P, rn, s);
}
/* The signed form, divided by 2^k more (the u, v headroom: fx_span.h). */
static FX_INLINE uint32_t fx__unpersp_s(uint32_t key, uint32_t P, uint32_t rn, int s, int k)
{
    if (key & FX_K_EXACT) {
        const int neg = (int32_t)P < 0;
        const uint32_t m = fx__div_recip_k(neg ? 0u - P : P, rn, s, k);
        return neg ? 0u - m : m;
    }
    return fx__div16_ks(P, rn, s, k);
}

/* Colour from its premultiplied value (below 2^31; rounding may take it just under 0),
 * clamped to the channel range, bias included. */
static FX_INLINE uint32_t fx__uncol(uint32_t key, uint32_t P, uint32_t rn, int s)
{
    const uint32_t c = (int32_t)P < 0 ? 0u : fx__unpersp(key, P, rn, s);
    return (c > (255u << 23) ? (255u << 23) : c) + (1u << 22);
}

/* The w-buffer depth (Q16.15 plus 1/2) for q. */
static FX_INLINE uint32_t fx__wdepth(const fx_span *S, uint32_t key, uint32_t rn, int s)
{
    const fx_context *ctx = S->ctx;
    /* w = wmin 2^30 / q, then (w - near) / (far - near) of 65535, clamped */
    uint32_t w = fx__unpersp(key, (uint32_t)S->wmin, rn, s), wd, z;
    if ((int32_t)w < 0)
        w = 0x7FFFFFFFu;
    wd = (int32_t)w <= ctx->wnear ? 0u : w - (uint32_t)ctx->wnear;
    if (wd > ctx->wrange)
        wd = ctx->wrange;
    z = fx__shr64_lo(fx__umul(wd, ctx->wscale), ctx->wscale_shift);
    return (z > (65535u << 15) ? (65535u << 15) : z) + (1u << 14);
}

/* (b - a) / k, the linear step between two exact samples k pixels apart (k <= 16): a shift
 * when k is the chunk length, else an exact division by the small k. */
static FX_INLINE uint32_t fx__chunk_step(uint32_t a, uint32_t b, int k, int shift)
{
    const int32_t diff = (int32_t)(b - a);
    if (k == (1 << shift))
        return (uint32_t)(diff >> shift);
    return (uint32_t)fx__div_small(diff == INT32_MIN ? INT32_MIN + 1 : diff, k);
}

#if FX_CONFIG_TEXTURE
/* lambda (Q8.8) at the start of a chunk of a perspective triangle, from the exact
 * derivatives dU/dx = (Pu_x - U q_x / 2^30) 2^30 / q (and y, V), 32-bit products. */
static FX_INLINE int32_t fx__chunk_lod(const fx_span *S, const fx_tview *tv, uint32_t key, uint32_t U, uint32_t V,
                                       uint32_t rn, int s)
{
    int32_t d[4];
    int i;
    for (i = 0; i < 4; i++) {
        const uint32_t gp = i & 1 ? (i & 2 ? S->gy[FX_AV] : S->gx[FX_AV]) : (i & 2 ? S->gy[FX_AU] : S->gx[FX_AU]);
        const uint32_t gq = i & 2 ? S->gy[FX_AQ] : S->gx[FX_AQ];
        const int k = i & 1 ? tv->kv : tv->ku;
        const uint32_t t = gp - (uint32_t)(fx__smul((int32_t)((i & 1 ? V : U) << k), (int32_t)gq) >> 30);
        d[i] = (int32_t)fx__unpersp_s(key, t, rn, s, k);
    }
    return fx__tex_lambda32(d[0], d[1], d[2], d[3]);
}
#endif
#endif

#if FX_CONFIG_PERSPECTIVE || FX_CONFIG_TEXTURE
/* A chunk's end sample k >= 1 pixels on from the values v at its start, and the run's steps
 * to it: q and the premultiplied values P step k pixels, rn and sh become the reciprocal
 * there, e the end sample's perspective values, s their steps. */
static FX_INLINE void fx__chunk_end(const fx_span *S, const fx_tview *tv, uint32_t key, int k, int shift, uint32_t *q,
                                    fx_px *P, uint32_t *rn, int *sh, const fx_px *v, fx_px *e, fx_px *s)
{
    const uint32_t *const gx = S->gx;
    *q += (uint32_t)k * gx[FX_AQ];
    *rn = FX__PRECIP(*q ? *q : 1u, sh);
    if (key & FX_K_PCOL) {
        P->r += (uint32_t)k * gx[FX_AR], P->g += (uint32_t)k * gx[FX_AG], P->b += (uint32_t)k * gx[FX_AB];
        e->r = fx__uncol(key, P->r, *rn, *sh);
        e->g = fx__uncol(key, P->g, *rn, *sh);
        e->b = fx__uncol(key, P->b, *rn, *sh);
        s->r = fx__chunk_step(v->r, e->r, k, shift);
        s->g = fx__chunk_step(v->g, e->g, k, shift);
        s->b = fx__chunk_step(v->b, e->b, k, shift);
        if (FX__USE_A(key)) {
            P->a += (uint32_t)k * gx[FX_AA];
            e->a = fx__uncol(key, P->a, *rn, *sh);
            s->a = fx__chunk_step(v->a, e->a, k, shift);
        }
    }
    if (key & FX_K_PUV) {
        P->u += (uint32_t)k * gx[FX_AU], P->v += (uint32_t)k * gx[FX_AV];
        e->u = fx__unpersp_s(key, P->u, *rn, *sh, tv->ku);
        e->v = fx__unpersp_s(key, P->v, *rn, *sh, tv->kv);
        s->u = fx__chunk_step(v->u, e->u, k, shift);
        s->v = fx__chunk_step(v->v, e->v, k, shift);
    }
    if (key & FX_K_WBUF) {
        e->z = fx__wdepth(S, key, *rn, *sh);
        s->z = fx__chunk_step(v->z, e->z, k, shift);
    }
}
#endif

/* A row's last perspective chunk (most rows are one chunk: they average 6.5 pixels) goes
 * straight to its run in the specialised perspective loops (the ones that walk ahead:
 * fx__walk) built for speed, so that none of the chunk walk's state is live across that
 * pixel loop (textured: the M4F 2.5 % less, the M0+ 2.2 %, x86-64 0.5 %). It is a second
 * copy of the pixel loop, so not at -Os (the code-size bound) nor in the generic loops. */
#define FX__TAIL_RUN(ahead) ((ahead) && !FX_OPT_SIZE)

/* The planes' per-pixel steps as a pixel's values (fx_px). */
static FX_INLINE fx_px fx__plane_steps(const fx_span *S)
{
    fx_px s;
    s.z = S->gx[FX_AZ], s.r = S->gx[FX_AR], s.g = S->gx[FX_AG], s.b = S->gx[FX_AB];
    s.a = S->gx[FX_AA], s.u = S->gx[FX_AU], s.v = S->gx[FX_AV];
    return s;
}

/* One row's span [x, x + n) with the values v at its first pixel: straight to the pixel
 * loop, or in perspective chunks; ahead: the trapezoid is walked ahead (FX__TAIL_RUN). */
static FX_INLINE void fx__row(const fx_span *S, const fx_tview *tv, uint32_t key, uint8_t *p,
                              uint16_t *d, int n, int x, int y, fx_px v, uint32_t q, const int ahead)
{
    /* An affine span is one chunk of n pixels: one call site of the pixel loop. */
    const int chunked = (FX_CONFIG_PERSPECTIVE || FX_CONFIG_TEXTURE) && (key & FX_K_CHUNK);
    const int shift = tv->persp_shift, bpp = fx__bpp(key);
    const uint32_t gq = S->gx[FX_AQ];
    const uint32_t *const gx = S->gx; /* the per-pixel steps of the planes */
    fx_px P = v, s; /* the premultiplied values at the current pixel; the run's steps */
    int32_t lod = S->lod;
    int sh = 0;
    uint32_t rn = 0;
    /* (the trapezoid's: one definition, not a copy per row; or read again per row) */
    s = FX__STEPS_ONCE(key) ? tv->step : fx__plane_steps(S);
    (void)gq, (void)P, (void)q, (void)shift, (void)chunked, (void)sh, (void)rn, (void)ahead;
#if FX_CONFIG_PERSPECTIVE || FX_CONFIG_TEXTURE
    if (chunked) {
        rn = FX__PRECIP(q ? q : 1u, &sh);
        /* v: the values the runs step; the perspective ones exact at the first pixel */
        if (key & FX_K_PCOL) {
            v.r = fx__uncol(key, P.r, rn, sh);
            v.g = fx__uncol(key, P.g, rn, sh);
            v.b = fx__uncol(key, P.b, rn, sh);
            if (FX__USE_A(key))
                v.a = fx__uncol(key, P.a, rn, sh);
        }
        if (key & FX_K_PUV) {
            v.u = fx__unpersp_s(key, P.u, rn, sh, tv->ku);
            v.v = fx__unpersp_s(key, P.v, rn, sh, tv->kv);
        }
        if (key & FX_K_WBUF)
            v.z = fx__wdepth(S, key, rn, sh);
    }
#endif
    for (;;) {
        int len = n;
        fx_px e = v; /* the end sample of the chunk */
#if FX_CONFIG_PERSPECTIVE || FX_CONFIG_TEXTURE
#if FX_CONFIG_TEXTURE
        if (chunked && (key & FX_K_PUV) && FX__NEED_LOD(key))
            lod = fx__chunk_lod(S, tv, key, v.u, v.v, rn, sh); /* at the chunk's start */
#endif
        if (FX__TAIL_RUN(ahead) && chunked && !(key & FX_K_WBUF) && n <= (1 << shift)) {
            /* the row's last chunk: the general path below with len = n, k = n - 1 */
            if (n > 1)
                fx__chunk_end(S, tv, key, n - 1, shift, &q, &P, &rn, &sh, &v, &e, &s);
            fx__run(S, tv, key, p, d, n, x, y, &v, &s, lod);
            return;
        }
        if (chunked) {
            int k;
            len = n > (1 << shift) ? 1 << shift : n;
            if (key & FX_K_WBUF) {
                /* shorter runs while 1/w changes fast: bounds the linear depth's error */
                while (len > 1) {
                    const int32_t dq = (int32_t)((uint32_t)len * gq), lim = (int32_t)(q >> 5);
                    if (dq <= lim && dq >= -lim)
                        break;
                    len >>= 1;
                }
            }
            k = len < n ? len : len - 1; /* the last sample stays inside the span */
            if (k)
                fx__chunk_end(S, tv, key, k, shift, &q, &P, &rn, &sh, &v, &e, &s);
        }
#endif
        fx__run(S, tv, key, p, d, len, x, y, &v, &s, lod);
        if (len == n)
            return;
        /* chunked, k == len: the next chunk starts at this one's end sample, and the affine
         * values len pixels on (computed here, not carried out of the run: most spans
         * are one chunk) */
        if (key & FX_K_PCOL) {
            v.r = e.r, v.g = e.g, v.b = e.b;
            if (FX__USE_A(key))
                v.a = e.a;
        } else {
            v.r += (uint32_t)len * gx[FX_AR], v.g += (uint32_t)len * gx[FX_AG], v.b += (uint32_t)len * gx[FX_AB];
            v.a += (uint32_t)len * gx[FX_AA];
        }
        if (key & FX_K_PUV)
            v.u = e.u, v.v = e.v;
        else
            v.u += (uint32_t)len * gx[FX_AU], v.v += (uint32_t)len * gx[FX_AV];
        if (key & FX_K_WBUF)
            v.z = e.z;
        else
            v.z += (uint32_t)len * gx[FX_AZ];
        p += len * bpp;
        if (FX__USE_Z(key))
            d += len;
        x += len;
        n -= len;
    }
}

/* One row's span [x0, x1) of the trapezoid: its values straight from the planes, value =
 * c + gx x0 + gy y (the same bits as any other path to that pixel: fx_setup.c), so the
 * walk keeps no values from row to row, only the edges and pointers (ahead: fx__row). */
static FX_INLINE void fx__span_row(const fx_span *S, const fx_tview *tv, uint32_t key, uint8_t *row,
                                   uint16_t *drow, int y, int x0, int x1, const int ahead)
{
    const uint32_t ux = (uint32_t)x0, uy = (uint32_t)y;
    fx_px pv;
    if (x0 >= x1)
        return;
#define FX__AT(i) (S->c[i] + S->gx[i] * ux + S->gy[i] * uy)
    pv.z = FX__USE_Z(key) ? FX__AT(FX_AZ) : S->c[FX_AZ];
    pv.r = FX__USE_RGB(key) ? FX__AT(FX_AR) : S->c[FX_AR];
    pv.g = FX__USE_RGB(key) ? FX__AT(FX_AG) : S->c[FX_AG];
    pv.b = FX__USE_RGB(key) ? FX__AT(FX_AB) : S->c[FX_AB];
    pv.a = FX__USE_A(key) ? FX__AT(FX_AA) : S->c[FX_AA];
    pv.u = FX__USE_UV(key) ? FX__AT(FX_AU) : 0u;
    pv.v = FX__USE_UV(key) ? FX__AT(FX_AV) : 0u;
    fx__row(S, tv, key, row + (size_t)x0 * (size_t)fx__bpp(key), FX__USE_Z(key) ? drow + x0 : NULL, x1 - x0,
            x0, y, pv, FX__USE_Q(key) ? FX__AT(FX_AQ) : 0u, ahead);
#undef FX__AT
}

/* The rows a perspective trapezoid's edges are walked ahead of its spans: the edge walk
 * then stays in registers apart from the chunk loop (64 bytes of stack). */
#define FX__WALK_ROWS 16

/* The trapezoid: rows [S->y, S->yend) between S->l and S->r. With ahead 0 the edges are
 * stepped row by row around the spans; with ahead 1 (the specialised perspective loops,
 * whose spans need many registers) they are walked FX__WALK_ROWS rows at a time into the
 * span bounds, then those rows drawn. The same rows either way; the generic loops take the
 * compact first form. */
static FX_INLINE void fx__walk(fx_span *S, uint32_t key, const int ahead)
{
    const int w = S->width, mono = FX__FMT(key) == FX_FMT_MONO1_PAGE;
    const size_t stride = (size_t)S->stride;
    int y = S->y;
    /* S->row and S->drow are the band's first rows: the rows of y from them */
#define FX__ROW_OF(y) (S->row + (size_t)(mono ? ((y) - S->band_y0) >> 3 : (y) - S->band_y0) * stride)
#define FX__DROW_OF(y) (FX__USE_Z(key) ? S->drow + (size_t)((y) - S->band_y0) * (size_t)w : S->drow)
    uint8_t *row;
    uint16_t *drow;
    const int yend = S->yend;
    fx_tview tv;
    fx_tmasks tm;
    tm.umask = tm.vmask = 0;
    tv.m = &tm;
    tv.persp_shift = S->persp_shift, tv.ku = S->uv_shift[0], tv.kv = S->uv_shift[1];
    tv.step = fx__plane_steps(S);
#if FX_CONFIG_TEXTURE
    if (key & FX_K_TEX) {
        const fx_texture *tex = S->ctx->tex;
        tv.texels = (const uint8_t *)tex->level[0];
        tv.lw = tex->log2_w, tv.lh = tex->log2_h;
        tv.wrap_u = S->ctx->sampler->wrap_u, tv.wrap_v = S->ctx->sampler->wrap_v;
        tm.umask = ((1u << tv.lw) - 1u) << FX__TMASK_SHIFT;
        tm.vmask = ((1u << tv.lh) - 1u) << (tv.lw + FX__TMASK_SHIFT);
        if (FX_HAVE_X86_ASM)
            FX_ESCAPE(&tm);
        /* an affine triangle's lambda: the set-up computes it for the MIP min filters; the
         * mag / min choice of the others needs it too (the same value from the planes) */
        if (!(key & FX_K_PUV) && FX__NEED_LOD(key) && FX__MIN(key) < FX_MIN_NEAREST_MIPMAP_NEAREST)
            S->lod = fx__tex_lambda32((int32_t)S->gx[FX_AU], (int32_t)S->gx[FX_AV], (int32_t)S->gy[FX_AU],
                                      (int32_t)S->gy[FX_AV]);
    } else
#endif
    {
        tv.texels = NULL;
        tv.lw = tv.lh = tv.wrap_u = tv.wrap_v = 0;
    }
#define FX__ROW_DOWN()                                                                              \
    do {                                                                                            \
        if (!mono || ((y + 1 - S->band_y0) & 7) == 0)                                               \
            row += stride;                                                                          \
        if (FX__USE_Z(key))                                                                         \
            drow += w;                                                                              \
    } while (0)
    if (!ahead) {
        row = FX__ROW_OF(y), drow = FX__DROW_OF(y);
        for (; y < yend; y++) {
            fx__span_row(S, &tv, key, row, drow, y, S->l.x < 0 ? 0 : S->l.x, S->r.x > w ? w : S->r.x, 0);
            fx__edge_step(&S->l);
            fx__edge_step(&S->r);
            FX__ROW_DOWN();
        }
    } else while (y < yend) {
        const int n = yend - y < FX__WALK_ROWS ? yend - y : FX__WALK_ROWS;
        int16_t xs[2 * FX__WALK_ROWS]; /* each row's first pixel and end, clamped to [0, w] */
        int k;
        {
            fx_edge l = S->l, r = S->r;
            for (k = 0; k < n; k++) {
                xs[2 * k] = (int16_t)(l.x < 0 ? 0 : l.x);
                xs[2 * k + 1] = (int16_t)(r.x > w ? w : r.x);
                fx__edge_step(&l);
                fx__edge_step(&r);
            }
            S->l = l;
            S->r = r;
        }
        /* (each group's rows from y: nothing to carry past the last group) */
        row = FX__ROW_OF(y), drow = FX__DROW_OF(y);
        for (k = 0; k < n; k++, y++) {
            fx__span_row(S, &tv, key, row, drow, y, xs[2 * k], xs[2 * k + 1], 1);
            FX__ROW_DOWN();
        }
        /* the next group reads the edges from S again (stored above) rather than keep them
         * on the stack across the spans: most calls have one group, whose copies are dead */
        FX_RELOAD_BARRIER();
    }
#undef FX__ROW_DOWN
#undef FX__ROW_OF
#undef FX__DROW_OF
    S->y = y; /* (the rows are the caller's to set: fx__span_rows) */
}

#endif
