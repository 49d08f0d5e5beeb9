/*
 * fx_frame_internal.h — what the frame stage's modules share (not public API): the frame
 * modes, band bookkeeping and bin mode.
 */
#ifndef FIXEL_FX_FRAME_INTERNAL_H
#define FIXEL_FX_FRAME_INTERNAL_H

#include "fixel/fx_context.h"

enum { FX_MODE_IDLE = 0, FX_MODE_PICTURE, FX_MODE_RECORD, FX_MODE_REPLAY };

/* Band bookkeeping (fx_frame.c): start clears the band's buffers (after waiting for the
 * buffer's earlier flush), finish hands it to flush(). */
void fx__band_start(fx_context *ctx, int band);
void fx__band_finish(fx_context *ctx);

/* The loops for the state and binding (fx_context.c); FX_ERR_FORMAT when this build has
 * none for them. */
fx_status fx__state_changed(fx_context *ctx);

/* Bin mode (fx_bin.c). Each record function returns 0 when the arena is full. */
int fx__bin_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                     const fx_raster_vertex *v2);
int fx__bin_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1);
int fx__bin_point(fx_context *ctx, const fx_raster_vertex *v, int size);
/* Every band drawn from the arena and flushed. */
void fx__bin_render(fx_context *ctx);
/* A new frame: empty records, pool and dedupe table. */
void fx__bin_begin(fx_context *ctx);
/* Bytes of the arena the frame needs (records, vertex pool, the replay's lists). */
size_t fx__bin_used(const fx_context *ctx);

#endif
