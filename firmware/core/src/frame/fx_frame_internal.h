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

/* Rows [first, end) of the current band were drawn into (first inside the band, end may
 * lie below it and is clipped here): fx_frame_band_rows(). A few compares a primitive;
 * fx__touch does it only when the frame keeps rows (fx_frame_track_rows). */
static FX_INLINE void fx__touch_rows(fx_context *ctx, int first, int end)
{
    if (first < (int)ctx->touch_first)
        ctx->touch_first = (uint16_t)first;
    if (end > (int)ctx->touch_end)
        ctx->touch_end = (uint16_t)(end < ctx->band_y1 ? end : ctx->band_y1);
}

static FX_INLINE void fx__touch(fx_context *ctx, int first, int end)
{
    if (ctx->track_rows)
        fx__touch_rows(ctx, first, end);
}

/* The same for a line (fx__draw_line: the rows from its first pixel's to its end pixel's,
 * inclusive, none when it draws nothing or lies off the target's columns) and a point
 * (fx__draw_point: its square's rows), clipped to the current band. */
void fx__touch_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1);
void fx__touch_point(fx_context *ctx, const fx_raster_vertex *v, int size);

/* A triangle of fx_raster_triangle() already inside the guard band and not culled
 * (fx__culled), with its doubled area (fx__area2): recorded or drawn. The pipeline calls it
 * for the triangles it accepts trivially, whose vertices are inside the guard band. */
void fx__raster_triangle_kept(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                              const fx_raster_vertex *v2, int64_t area2);

/* The loops for the state and binding (fx_context.c); FX_ERR_FORMAT when this build has
 * none for them. */
fx_status fx__state_changed(fx_context *ctx);

/* Bin mode (fx_bin.c). Each record function returns 0 when the arena is full; the
 * triangle's (the hot one) records it itself, as fx__raster_triangle_kept would: the frame's
 * arena_full and FX_ERR_ARENA_FULL, and nothing more is recorded once it is full. */
void fx__bin_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                      const fx_raster_vertex *v2);
int fx__bin_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1);
int fx__bin_point(fx_context *ctx, const fx_raster_vertex *v, int size);
/* The arena is full: nothing more is recorded, the frame falls back to the picture loop
 * (fx_render.h) with FX_ERR_ARENA_FULL. */
void fx__bin_full(fx_context *ctx);
/* A new frame: empty records, pool and dedupe table. */
void fx__bin_begin(fx_context *ctx);
/* The recording done: sizes the replay's lists; 0 when they do not fit (the frame then
 * falls back to the picture loop, as with a full arena). */
int fx__bin_close(fx_context *ctx);

/* The texture binding (fx_bind_texture, fx_bind_colormap), as bin mode keeps it with each
 * state record and the replay gives the app back. */
typedef struct fx_binding {
    const struct fx_texture *tex;
    const struct fx_sampler *sampler;
    const uint8_t *colormap, *blend_table;
    int colormap_rows;
} fx_binding;

/* The replay, band by band (fx_frame.c runs the bands): begin, then each band's draw
 * after fx__band_start, then end (the app's state and binding back). */
typedef struct fx_bin_active {
    uint16_t rec, slot; /* primitive reference; its set-up slot (0xFFFF: none) */
} fx_bin_active;

typedef struct fx_bin_replay {
    fx_context *ctx;
    const uint16_t *heads;      /* each band's bucket */
    fx_bin_active *cur, *next;  /* the primitives of this band, and of the next */
    unsigned ncur;
    struct fx_tri_walk *slots;  /* set-ups kept for the next band */
    struct fx_tri_walk *scratch; /* the set-up of a triangle drawn in this band only */
    unsigned free_slot;         /* free slots are chained through their S.yend */
    unsigned state_at, state_next, state_applied; /* state chain position, next, applied */
    fx_state app_state;         /* the app's state and binding, restored at the end */
    fx_binding app_binding;
    fx_raster_vertex v[2];      /* a line's or point's vertices copied from the pool (w, u,
                                 * v zero from the start: narrow states do not read them) */
} fx_bin_replay;

void fx__bin_replay_begin(fx_context *ctx, fx_bin_replay *R);
void fx__bin_replay_band(fx_bin_replay *R);
void fx__bin_replay_end(fx_bin_replay *R);

#endif
