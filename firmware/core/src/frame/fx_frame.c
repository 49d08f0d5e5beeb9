/*
 * fx_frame.c — the frame loop: bands (their clear and flush), ping-pong buffers, the
 * picture loop and bin mode. See the top of fixel/fx_render.h for the contract.
 */
#include <string.h>

#include "format/fx_pixel_pack.h"
#include "frame/fx_frame_internal.h"

/* The band's colour buffer to the clear colour, and the depth rows to the clear depth. */
static void band_clear(fx_context *ctx, void *buf, int rows)
{
    const uint8_t *c = ctx->clear_rgb;
    size_t px = (size_t)ctx->width * (size_t)rows;
    const uint32_t v = ctx->clear_word;
    switch (ctx->bytes_pp) {
    case 2:
        fx__fill16((uint16_t *)buf, px, (uint16_t)v);
        break;
    case 3:
        fx__fill24((uint8_t *)buf, px, c);
        break;
    case 1:
        memset(buf, (int)v, px);
        break;
    default:
        memset(buf, v ? 0xFF : 0, fx_band_color_bytes((fx_format)ctx->format, ctx->width, rows));
        break;
    }
    if (ctx->depth)
        fx__fill16(ctx->depth, px, ctx->clear_depth);
}

void fx__band_start(fx_context *ctx, int band)
{
    int buf = ctx->color[1] ? (band & 1) : 0;
    int rows;
    ctx->band = band;
    ctx->band_y0 = band * ctx->band_height;
    ctx->band_y1 = ctx->band_y0 + ctx->band_height;
    if (ctx->band_y1 > ctx->height)
        ctx->band_y1 = ctx->height;
    ctx->cur_buf = buf;
    /* The app's DMA may still be reading this buffer from an earlier band. */
    if (ctx->pending[buf] && ctx->wait)
        ctx->wait(ctx->user, ctx->color[buf]);
    ctx->pending[buf] = 0;
    ctx->touch_first = (uint16_t)ctx->band_y1; /* nothing drawn yet */
    ctx->touch_end = (uint16_t)ctx->band_y0;
    rows = ctx->band_y1 - ctx->band_y0;
    band_clear(ctx, ctx->color[buf], rows);
}

void fx__band_finish(fx_context *ctx)
{
    int buf = ctx->cur_buf;
    if (ctx->flush)
        ctx->flush(ctx->user, 0, ctx->band_y0, ctx->width, ctx->band_y1 - ctx->band_y0,
                   ctx->color[buf]);
    ctx->pending[buf] = 1;
}

void fx_frame_track_rows(fx_context *ctx, int on)
{
    if (ctx)
        ctx->track_rows = (uint8_t)(on != 0);
}

fx_status fx_frame_band_rows(const fx_context *ctx, fx_band_rows *out)
{
    if (!ctx || !out || (ctx->mode != FX_MODE_PICTURE && ctx->mode != FX_MODE_REPLAY))
        return FX_ERR_ARG;
    out->band = ctx->band;
    out->y0 = ctx->band_y0;
    out->y1 = ctx->band_y1;
    if (!ctx->track_rows) {
        out->first = ctx->band_y0, out->end = ctx->band_y1;
    } else if (ctx->touch_first < ctx->touch_end) {
        out->first = ctx->touch_first;
        out->end = ctx->touch_end;
    } else {
        out->first = out->end = ctx->band_y0;
    }
    out->clear_rgb[0] = ctx->clear_rgb[0];
    out->clear_rgb[1] = ctx->clear_rgb[1];
    out->clear_rgb[2] = ctx->clear_rgb[2];
    out->format = (uint8_t)ctx->format;
    return FX_OK;
}

void fx_frame_begin(fx_context *ctx)
{
    const uint8_t *c = ctx->clear_rgb;
    ctx->clear_word = fx__pack_pixel(ctx, 0, 0, c[0], c[1], c[2], 0);
    ctx->status = FX_OK;
    ctx->arena_used = 0;
    ctx->arena_full = 0;
    ctx->bin_state_dirty = 1;
    ctx->bin_fast = 0;
#if FX_CONFIG_BIN
    if (ctx->arena) {
        fx__bin_begin(ctx);
        ctx->mode = FX_MODE_RECORD;
        ctx->band = 0;
        ctx->band_y0 = 0;
        ctx->band_y1 = ctx->height;
        return;
    }
#endif
    ctx->mode = FX_MODE_PICTURE;
    fx__band_start(ctx, 0);
}

int fx_frame_next(fx_context *ctx)
{
    switch (ctx->mode) {
    case FX_MODE_PICTURE:
        fx__band_finish(ctx);
        if (ctx->band_y1 < ctx->height) {
            fx__band_start(ctx, ctx->band + 1);
            return 1;
        }
        ctx->mode = FX_MODE_IDLE;
        return 0;
#if FX_CONFIG_BIN
    case FX_MODE_RECORD:
        if (!ctx->arena_full && !fx__bin_close(ctx))
            fx__bin_full(ctx);
        if (ctx->arena_full) {
            /* Fall back: the app redraws once per band. */
            ctx->mode = FX_MODE_PICTURE;
            fx__band_start(ctx, 0);
            return 1;
        }
        ctx->mode = FX_MODE_REPLAY;
        {
            fx_bin_replay R;
            int band;
            fx__bin_replay_begin(ctx, &R);
            for (band = 0;; band++) {
                fx__band_start(ctx, band);
                fx__bin_replay_band(&R);
                fx__band_finish(ctx);
                if (ctx->band_y1 >= ctx->height)
                    break;
            }
            fx__bin_replay_end(&R);
        }
        ctx->mode = FX_MODE_IDLE;
        return 0;
#endif
    default:
        return 0;
    }
}
