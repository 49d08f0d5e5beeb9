/*
 * fx_context.c — validating the caller's target configuration, the draw state and the
 * texture bindings, and what they select: the span key and its loops (span/fx_span.h).
 */
#include <string.h>

#include "format/fx_pixel_pack.h"
#include "frame/fx_frame_internal.h"
#include "math/fx_arith.h"
#include "span/fx_span.h"
#include "fixel/fx_texture.h"

const char *fx_status_str(fx_status status)
{
    switch (status) {
    case FX_OK: return "ok";
    case FX_ERR_ARG: return "bad argument";
    case FX_ERR_FORMAT: return "format or state not drawable by this build";
    case FX_ERR_ARENA_FULL: return "bin arena full";
    case FX_ERR_RANGE: return "value out of range";
    case FX_ERR_BUFFER: return "buffer too small";
    case FX_ERR_TEX_SIZE: return "texture size not a power of two in 1..1024";
    case FX_ERR_TEX_FORMAT: return "unknown texture format";
    case FX_ERR_TEX_PALETTE: return "indexed texture without a palette";
    case FX_ERR_TEX_LEVELS: return "bad MIP level count or level";
    }
    return "unknown status";
}

size_t fx_band_color_bytes(fx_format format, int width, int band_height)
{
    if (width <= 0 || band_height <= 0 || (unsigned)format >= (unsigned)FX_FMT_COUNT)
        return 0;
    if (format == FX_FMT_MONO1_PAGE)
        return (size_t)width * (size_t)((band_height + 7) / 8);
    return (size_t)width * (size_t)band_height * (size_t)fx__format_bytes_pp(format);
}

void fx_state_default(fx_state *st)
{
    memset(st, 0, sizeof *st);
    st->depth_test = 1;
    st->depth_func = FX_DEPTH_LEQUAL;
    st->depth_write = 1;
    st->blend = FX_BLEND_OFF;
    st->cull = FX_CULL_NONE;
    st->shade = FX_SHADE_GOURAUD;
    st->texenv = 0; /* FX_TEXENV_MODULATE */
    st->alpha_ref = 128;
    st->persp_step = 8;
}

fx_status fx_context_init(fx_context *ctx, const fx_target_config *c)
{
    if (!ctx || !c)
        return FX_ERR_ARG;
    memset(ctx, 0, sizeof *ctx);
    if (c->width <= 0 || c->height <= 0 || c->band_height <= 0)
        return FX_ERR_ARG;
    if (c->width > FX_GUARD_PX || c->height > FX_GUARD_PX)
        return FX_ERR_RANGE;
    if (c->band_height > c->height)
        return FX_ERR_ARG;
    if ((unsigned)c->format >= (unsigned)FX_FMT_COUNT)
        return FX_ERR_ARG;
    if (!c->color[0])
        return FX_ERR_ARG;
    if (c->format == FX_FMT_I8 && (!c->palette || !c->palette_lut))
        return FX_ERR_FORMAT;
    if (c->format == FX_FMT_MONO1_PAGE && c->band_height % 8 != 0)
        return FX_ERR_FORMAT;
    if (fx__format_bytes_pp(c->format) == 2 && (((uintptr_t)c->color[0] | (uintptr_t)c->color[1]) & 1))
        return FX_ERR_ARG; /* 16-bit pixels are stored as aligned uint16 */
    if (((uintptr_t)c->depth & 1) != 0)
        return FX_ERR_ARG;
    if (c->bin_arena && ((uintptr_t)c->bin_arena % FX_BIN_ALIGN) != 0)
        return FX_ERR_ARG;
    if (!c->bin_arena && c->bin_arena_bytes)
        return FX_ERR_ARG;

    ctx->width = c->width;
    ctx->height = c->height;
    ctx->band_height = c->band_height;
    ctx->format = (int)c->format;
    ctx->bytes_pp = fx__format_bytes_pp(c->format);
    ctx->stride = c->format == FX_FMT_MONO1_PAGE ? c->width : c->width * ctx->bytes_pp;
    /* the caller's buffers and callbacks */
    ctx->color[0] = c->color[0], ctx->color[1] = c->color[1], ctx->depth = c->depth;
    ctx->palette = c->palette, ctx->palette_lut = c->palette_lut;
    ctx->flush = c->flush, ctx->wait = c->wait, ctx->user = c->user;
#if FX_CONFIG_BIN
    ctx->arena = (uint8_t *)c->bin_arena;
    ctx->arena_bytes = c->bin_arena ? c->bin_arena_bytes : 0;
#endif
    ctx->clear_depth = 0xFFFF;
    ctx->mode = FX_MODE_IDLE;
    ctx->status = FX_OK;
    if (FX_CONFIG_PERSPECTIVE) /* (without it no state reads the w-buffer's range) */
        fx_set_wbuffer_range(ctx, FX_HALF, 100 * FX_ONE);
    {
        fx_state st;
        fx_state_default(&st);
        (void)fx_set_state(ctx, &st);
    }
    return FX_OK;
}

/* Formats whose packing loses precision: dithering applies to them. */
static int ditherable(int format)
{
    return format == FX_FMT_RGB565_LE || format == FX_FMT_RGB565_BE || format == FX_FMT_RGB332 ||
           format == FX_FMT_I8 || format == FX_FMT_MONO1_PAGE;
}

uint32_t fx__state_key(const fx_context *ctx)
{
    const fx_state *st = &ctx->state;
    const int flat = st->shade == FX_SHADE_FLAT;
    uint32_t key = (uint32_t)ctx->format & FX_K_FMT_MASK;
    int textured = 0, replace = 0;
#if FX_CONFIG_TEXTURE
    const fx_texture *tex = ctx->tex;
    int indexed = 0;
    if (tex) {
        const fx_sampler *sm = ctx->sampler;
        textured = 1;
        indexed = ctx->format == FX_FMT_I8 && ctx->colormap &&
                  (tex->format == FX_TEX_I8 || tex->format == FX_TEX_I4);
        replace = st->texenv == FX_TEXENV_REPLACE && !indexed;
        key |= FX_K_TEX | FX_K_TFMT(tex->format) | fx__key_filter(sm) | FX_K_ENV(st->texenv);
        if (st->alpha_test)
            key |= FX_K_ATEST;
        if (sm->wrap_u == FX_WRAP_REPEAT && sm->wrap_v == FX_WRAP_REPEAT && tex->log2_w + tex->log2_h <= 16)
            key |= FX_K_REPEAT;
        if (st->persp_step)
            key |= FX_K_PUV;
        if (indexed)
            key |= FX_K_INDEXED;
        if (sm->reference)
            key |= FX_K_REF;
    }
#endif
    if (st->depth_test && ctx->depth) {
        key |= FX_K_DEPTH | FX_K_DFUNC(st->depth_func);
        if (st->depth_write)
            key |= FX_K_DWRITE;
        if (FX_CONFIG_PERSPECTIVE && st->wbuffer)
            key |= FX_K_WBUF;
    }
    key |= FX_K_BLEND(st->blend);
    if (st->dither && ditherable(ctx->format))
        key |= FX_K_DITHER;
    if (!flat && (st->blend == FX_BLEND_ALPHA || (textured && st->alpha_test)))
        key |= FX_K_ALPHA;
    if (FX_CONFIG_PERSPECTIVE && st->perspective && st->persp_step && !flat && !replace)
        key |= FX_K_PCOL;
    if ((key & FX_K_CHUNK) && st->persp_step == 1)
        key |= FX_K_EXACT;
    return key;
}

fx_status fx__state_changed(fx_context *ctx)
{
    ctx->key = fx__state_key(ctx);
    ctx->loop = fx__span_select(ctx->key);
    ctx->point_loop = fx__span_select(ctx->key & ~(uint32_t)FX_K_POINT_DROPS);
    ctx->bin_state_dirty = 1;
    ctx->bin_fast = 0;
    return ctx->loop ? FX_OK : FX_ERR_FORMAT;
}

fx_status fx_set_state(fx_context *ctx, const fx_state *st)
{
    int step;
    ctx->state = *st;
    if (ctx->state.depth_func > FX_DEPTH_ALWAYS)
        ctx->state.depth_func = FX_DEPTH_LEQUAL;
    if (ctx->state.blend > FX_BLEND_ADD)
        ctx->state.blend = FX_BLEND_OFF;
    if (ctx->state.cull > FX_CULL_FRONT)
        ctx->state.cull = FX_CULL_NONE;
    /* persp_step: a power of two up to 16 (others round down); the w-buffer divides every
     * 8 pixels when persp_step is 0 (affine) */
    if (ctx->state.persp_step > 16)
        ctx->state.persp_step = 16;
    for (step = 0; (2 << step) <= ctx->state.persp_step; step++)
        ;
    if (ctx->state.persp_step)
        ctx->state.persp_step = (uint8_t)(1 << step);
    ctx->persp_shift = ctx->state.persp_step ? step : 3;
    return fx__state_changed(ctx);
}

void fx_set_clear_color(fx_context *ctx, uint8_t r, uint8_t g, uint8_t b)
{
    ctx->clear_rgb[0] = r;
    ctx->clear_rgb[1] = g;
    ctx->clear_rgb[2] = b;
    ctx->clear_word = fx__pack_pixel(ctx, 0, 0, r, g, b, 0); /* (the next band clears with it) */
}

void fx_set_clear_depth(fx_context *ctx, uint16_t depth)
{
    ctx->clear_depth = depth;
}

fx_status fx_set_wbuffer_range(fx_context *ctx, fx32 near_w, fx32 far_w)
{
    uint64_t scale;
    int shift = 0;
    if (near_w < 0 || far_w <= near_w)
        return FX_ERR_RANGE;
    ctx->wnear = near_w;
    ctx->wrange = (uint32_t)far_w - (uint32_t)near_w;
    /* 65535 depth units (Q16.15) per wrange of w, as a normalised 32-bit multiplier */
    scale = fx__udiv64_32((uint64_t)65535 << 47, ctx->wrange, NULL); /* 2^32 = shift 32 */
    while (scale >= ((uint64_t)1 << 32))
        scale >>= 1, shift--;
    while (scale < ((uint64_t)1 << 31))
        scale <<= 1, shift++;
    ctx->wscale = (uint32_t)scale;
    ctx->wscale_shift = 32 + shift;
    return FX_OK;
}

fx_status fx_frame_status(const fx_context *ctx)
{
    return ctx->status;
}

uint32_t fx_context_rejected(const fx_context *ctx)
{
    return ctx->rejected;
}

#if FX_CONFIG_TEXTURE
fx_status fx_bind_texture(fx_context *ctx, const fx_texture *tex, const fx_sampler *s)
{
    if (!ctx)
        return FX_ERR_ARG;
    if (tex && (!s || s->wrap_u > FX_WRAP_MIRROR || s->wrap_v > FX_WRAP_MIRROR ||
                s->filter > FX_MIN_LINEAR_MIPMAP_LINEAR || s->mag_filter > FX_MAG_LINEAR || !tex->level[0] ||
                tex->levels < 1))
        return FX_ERR_ARG;
    ctx->tex = tex;
    ctx->sampler = tex ? s : NULL;
    return fx__state_changed(ctx);
}

void fx_bind_colormap(fx_context *ctx, const uint8_t *colormap, int rows,
                      const uint8_t *blend_table)
{
    if (!ctx)
        return;
    ctx->colormap = rows >= 2 && rows <= 256 ? colormap : NULL;
    ctx->colormap_rows = ctx->colormap ? rows : 0;
    ctx->blend_table = blend_table;
    (void)fx__state_changed(ctx);
}
#else
fx_status fx_bind_texture(fx_context *ctx, const fx_texture *tex, const fx_sampler *s)
{
    (void)ctx, (void)tex, (void)s;
    return FX_ERR_FORMAT;
}

void fx_bind_colormap(fx_context *ctx, const uint8_t *colormap, int rows,
                      const uint8_t *blend_table)
{
    (void)ctx, (void)colormap, (void)rows, (void)blend_table;
}
#endif
