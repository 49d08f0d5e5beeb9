/*
 * fx_span_tex.c — the specialised textured loops and their selection (see
 * fx_span_tex.inc).
 */
#include "fx_pixel_pack.h"
#include "fx_raster_internal.h"
#include "fx_texture_internal.h"

#if FX_CONFIG_TEXTURE

fx_tex_run_fn fx__tex_select(const fx_context *ctx, const fx_state *st, int filter)
{
    (void)ctx, (void)st, (void)filter;
    return NULL;
}

#endif
