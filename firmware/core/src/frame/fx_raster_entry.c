/*
 * fx_raster_entry.c — the public screen-space entry points: the guard-band check, culling,
 * and then either a record in the bin arena (bin mode's first pass) or drawing into the
 * current band (raster/).
 */
#include "frame/fx_frame_internal.h"
#include "raster/fx_raster_internal.h"

void fx__raster_triangle_kept(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                              const fx_raster_vertex *v2, int64_t area2)
{
#if FX_CONFIG_BIN
    if (ctx->mode == FX_MODE_RECORD) {
        fx__bin_triangle(ctx, v0, v1, v2); /* (arena_full's work too: a tail call) */
        return;
    }
#endif
    if (ctx->mode == FX_MODE_IDLE)
        return;
    {
        /* fx__draw_triangle, with the rows it covers in this band noted (fx__touch) */
        fx_tri_walk W;
        if (fx__tri_setup(ctx, v0, v1, v2, area2, &W)) {
            fx__touch(ctx, W.S.y, W.bottom);
            fx__tri_walk(ctx, &W);
        }
    }
}

void fx_raster_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                        const fx_raster_vertex *v2)
{
    int64_t area;
    if (ctx->mode == FX_MODE_IDLE)
        return;
    if ((fx__guard_bits(v0) | fx__guard_bits(v1) | fx__guard_bits(v2)) >> 18) {
        ctx->rejected++;
        return;
    }
    area = fx__area2(v0, v1, v2);
    if (!fx__culled(ctx, area))
        fx__raster_triangle_kept(ctx, v0, v1, v2, area);
}

void fx_raster_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1)
{
#if FX_CONFIG_LINES
    if (ctx->mode == FX_MODE_IDLE)
        return;
    if (!fx__in_guard(v0) || !fx__in_guard(v1)) {
        ctx->rejected++;
        return;
    }
#if FX_CONFIG_BIN
    if (ctx->mode == FX_MODE_RECORD) {
        if (!ctx->arena_full && !fx__bin_line(ctx, v0, v1))
            fx__bin_full(ctx);
        return;
    }
#endif
    fx__touch_line(ctx, v0, v1);
    fx__draw_line(ctx, v0, v1);
#else
    (void)ctx, (void)v0, (void)v1;
#endif
}

void fx_raster_point(fx_context *ctx, const fx_raster_vertex *v, int size)
{
#if FX_CONFIG_LINES
    if (ctx->mode == FX_MODE_IDLE || size <= 0)
        return;
    if (size > 255)
        size = 255;
    if (!fx__in_guard(v)) {
        ctx->rejected++;
        return;
    }
#if FX_CONFIG_BIN
    if (ctx->mode == FX_MODE_RECORD) {
        if (!ctx->arena_full && !fx__bin_point(ctx, v, size))
            fx__bin_full(ctx);
        return;
    }
#endif
    fx__touch_point(ctx, v, size);
    fx__draw_point(ctx, v, size);
#else
    (void)ctx, (void)v, (void)size;
#endif
}
