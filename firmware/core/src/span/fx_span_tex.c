/*
 * fx_span_tex.c — the specialised textured loops (fx_span_tex.inc) and their choice per
 * triangle. Specialised: RGB565 textures on RGB565 targets (both byte orders; BE with
 * FX_CONFIG_RGB565_BE) x nearest | bilinear (also their nearest-MIP forms, on the run's
 * level) x depth off | LEQUAL + write x blend off | alpha x MODULATE | REPLACE (REPLACE
 * with alpha blending is the unblended loop: texture alpha 255); and I8 textures on I8
 * targets through the colour map x depth x blend table x MODULATE | REPLACE. Everything
 * else (other formats, trilinear, DECAL, alpha test, dither, other depth functions,
 * additive blending) goes through the generic loop.
 */
#include "format/fx_pixel_pack.h"
#include "raster/fx_raster_internal.h"
#include "texture/fx_texture_internal.h"

#if FX_CONFIG_TEXTURE && FX_CONFIG_TEXTURE_SPANS

#define FX_X_NAME fx_stex_00000
#define FX_X_TGT 0
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_00001
#define FX_X_TGT 0
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_00010
#define FX_X_TGT 0
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_00100
#define FX_X_TGT 0
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_00101
#define FX_X_TGT 0
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_00110
#define FX_X_TGT 0
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_01000
#define FX_X_TGT 0
#define FX_X_FILT 1
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_01001
#define FX_X_TGT 0
#define FX_X_FILT 1
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_01010
#define FX_X_TGT 0
#define FX_X_FILT 1
#define FX_X_DEPTH 0
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_01100
#define FX_X_TGT 0
#define FX_X_FILT 1
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_01101
#define FX_X_TGT 0
#define FX_X_FILT 1
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_01110
#define FX_X_TGT 0
#define FX_X_FILT 1
#define FX_X_DEPTH 1
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_10000
#define FX_X_TGT 1
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_10001
#define FX_X_TGT 1
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_10010
#define FX_X_TGT 1
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_10100
#define FX_X_TGT 1
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_10101
#define FX_X_TGT 1
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_10110
#define FX_X_TGT 1
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_11000
#define FX_X_TGT 1
#define FX_X_FILT 1
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_11001
#define FX_X_TGT 1
#define FX_X_FILT 1
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_11010
#define FX_X_TGT 1
#define FX_X_FILT 1
#define FX_X_DEPTH 0
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_11100
#define FX_X_TGT 1
#define FX_X_FILT 1
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_11101
#define FX_X_TGT 1
#define FX_X_FILT 1
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#endif
#if FX_CONFIG_RGB565_BE
#define FX_X_NAME fx_stex_11110
#define FX_X_TGT 1
#define FX_X_FILT 1
#define FX_X_DEPTH 1
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#endif
#define FX_X_NAME fx_stex_20000
#define FX_X_TGT 2
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_20001
#define FX_X_TGT 2
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_20010
#define FX_X_TGT 2
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_20011
#define FX_X_TGT 2
#define FX_X_FILT 0
#define FX_X_DEPTH 0
#define FX_X_BLEND 1
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_20100
#define FX_X_TGT 2
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_20101
#define FX_X_TGT 2
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 0
#define FX_X_ENV 1
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_20110
#define FX_X_TGT 2
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 1
#define FX_X_ENV 0
#include "fx_span_tex.inc"
#define FX_X_NAME fx_stex_20111
#define FX_X_TGT 2
#define FX_X_FILT 0
#define FX_X_DEPTH 1
#define FX_X_BLEND 1
#define FX_X_ENV 1
#include "fx_span_tex.inc"

static const fx_tex_run_fn fx_stex_565[1 + FX_CONFIG_RGB565_BE][2][2][2][2] = {
    {{{{fx_stex_00000, fx_stex_00001}, {fx_stex_00010, NULL}}, {{fx_stex_00100, fx_stex_00101}, {fx_stex_00110, NULL}}},
     {{{fx_stex_01000, fx_stex_01001}, {fx_stex_01010, NULL}}, {{fx_stex_01100, fx_stex_01101}, {fx_stex_01110, NULL}}}},
#if FX_CONFIG_RGB565_BE
    {{{{fx_stex_10000, fx_stex_10001}, {fx_stex_10010, NULL}}, {{fx_stex_10100, fx_stex_10101}, {fx_stex_10110, NULL}}},
     {{{fx_stex_11000, fx_stex_11001}, {fx_stex_11010, NULL}}, {{fx_stex_11100, fx_stex_11101}, {fx_stex_11110, NULL}}}},
#endif
};

static const fx_tex_run_fn fx_stex_i8[2][2][2] = { /* [depth][blend][env] */
    {{fx_stex_20000, fx_stex_20001}, {fx_stex_20010, fx_stex_20011}}, {{fx_stex_20100, fx_stex_20101}, {fx_stex_20110, fx_stex_20111}}
};

fx_tex_run_fn fx__tex_select(const fx_context *ctx, const fx_state *st, int filter)
{
    const fx_texture *tex = ctx->tex;
    int depth = 0, blend, env = st->texenv;
    if (ctx->sampler->reference || st->alpha_test || st->dither || env > FX_TEXENV_REPLACE)
        return NULL;
    if (st->depth_test && ctx->depth) {
        if (st->depth_func != FX_DEPTH_LEQUAL || !st->depth_write)
            return NULL;
        depth = 1;
    }
    if (st->blend == FX_BLEND_ADD)
        return NULL;
    blend = st->blend == FX_BLEND_ALPHA;
    if (ctx->format == FX_FMT_I8) {
        if (tex->format != FX_TEX_I8 || !ctx->colormap || (blend && !ctx->blend_table))
            return NULL;
        return fx_stex_i8[depth][blend][env];
    }
    if (tex->format != FX_TEX_RGB565 || filter == FX_FILTER_TRILINEAR)
        return NULL;
    if (env == FX_TEXENV_REPLACE)
        blend = 0; /* alpha 255: blending gives the source */
    if (ctx->format == FX_FMT_RGB565_LE || (FX_CONFIG_RGB565_BE && ctx->format == FX_FMT_RGB565_BE))
        return fx_stex_565[ctx->format == FX_FMT_RGB565_BE][filter == FX_FILTER_BILINEAR ||
                                                          filter == FX_FILTER_BILINEAR_MIPMAP_NEAREST]
                          [depth][blend][env];
    return NULL;
}

#elif FX_CONFIG_TEXTURE

fx_tex_run_fn fx__tex_select(const fx_context *ctx, const fx_state *st, int filter)
{
    (void)ctx, (void)st, (void)filter;
    return NULL; /* everything through the generic loop */
}

#endif
