/*
 * fx_context.c — validating the caller's target configuration and holding the draw state.
 */
#include <string.h>

#include "raster/fx_raster_internal.h"

/* Depth compare function -> pass bits (1: new < stored, 2: equal, 4: greater). */
static const uint8_t depth_masks[8] = {0, 1, 2, 3, 4, 5, 6, 7};

size_t fx_band_color_bytes(fx_format format, int width, int band_height)
{
    if (width <= 0 || band_height <= 0 || (unsigned)format >= (unsigned)FX_FMT_COUNT)
        return 0;
    if (format == FX_FMT_MONO1_PAGE)
        return (size_t)width * (size_t)((band_height + 7) / 8);
    return (size_t)width * (size_t)band_height * (size_t)fx_format_bytes_pp(format);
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
    if (fx_format_bytes_pp(c->format) == 2 && (((uintptr_t)c->color[0] | (uintptr_t)c->color[1]) & 1))
        return FX_ERR_ARG; /* 16-bit pixels are stored as aligned uint16 */
    if (c->bin_arena && ((uintptr_t)c->bin_arena % FX_BIN_ALIGN) != 0)
        return FX_ERR_ARG;
    if (!c->bin_arena && c->bin_arena_bytes)
        return FX_ERR_ARG;

    ctx->width = c->width;
    ctx->height = c->height;
    ctx->band_height = c->band_height;
    ctx->format = (int)c->format;
    ctx->bytes_pp = fx_format_bytes_pp(c->format);
    ctx->stride = c->format == FX_FMT_MONO1_PAGE ? c->width : c->width * ctx->bytes_pp;
    ctx->color[0] = c->color[0];
    ctx->color[1] = c->color[1];
    ctx->depth = c->depth;
    ctx->palette = c->palette;
    ctx->palette_lut = c->palette_lut;
    ctx->flush = c->flush;
    ctx->wait = c->wait;
    ctx->user = c->user;
#if FX_CONFIG_BIN
    ctx->arena = (uint8_t *)c->bin_arena;
    ctx->arena_bytes = c->bin_arena ? c->bin_arena_bytes : 0;
#endif
    ctx->clear_depth = 0xFFFF;
    ctx->mode = FX_MODE_IDLE;
    ctx->status = FX_OK;
    fx_set_wbuffer_range(ctx, FX_HALF, 100 * FX_ONE);
    {
        fx_state st;
        fx_state_default(&st);
        fx_set_state(ctx, &st);
    }
    return FX_OK;
}

void fx_set_state(fx_context *ctx, const fx_state *st)
{
    ctx->state = *st;
    if (ctx->state.depth_func > FX_DEPTH_ALWAYS)
        ctx->state.depth_func = FX_DEPTH_LEQUAL;
    if (ctx->state.blend > FX_BLEND_ADD)
        ctx->state.blend = FX_BLEND_OFF;
    if (ctx->state.cull > FX_CULL_FRONT)
        ctx->state.cull = FX_CULL_NONE;
    ctx->depth_mask = depth_masks[ctx->state.depth_func];
    ctx->span_index = fx_span_index(ctx, &ctx->state);
    ctx->span_depth = (uint8_t)fx_span_uses_depth(ctx, &ctx->state, ctx->span_index);
    ctx->bin_state_dirty = 1;
}

void fx_set_clear_color(fx_context *ctx, uint8_t r, uint8_t g, uint8_t b)
{
    ctx->clear_rgb[0] = r;
    ctx->clear_rgb[1] = g;
    ctx->clear_rgb[2] = b;
}

void fx_set_clear_depth(fx_context *ctx, uint16_t depth)
{
    ctx->clear_depth = depth;
}

fx_status fx_set_wbuffer_range(fx_context *ctx, fx32 near_w, fx32 far_w)
{
    if (near_w < 0 || far_w <= near_w)
        return FX_ERR_RANGE;
    ctx->wnear = near_w;
    ctx->wfar = far_w;
    /* 65535 buffer units (as Q16.16) per (far - near) of w, itself Q16.16. */
    ctx->wscale = (int64_t)(((uint64_t)65535 << 32) / (uint64_t)((int64_t)far_w - near_w));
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

size_t fx_context_arena_used(const fx_context *ctx)
{
    return ctx->arena_used;
}
