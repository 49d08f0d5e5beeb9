/*
 * fx_raster_internal.h — the raster stage's interface (not public API): primitives drawn
 * into the context's current band, after culling and recording (frame/), before the span
 * loops (span/).
 */
#ifndef FIXEL_FX_RASTER_INTERNAL_H
#define FIXEL_FX_RASTER_INTERNAL_H

#include <stdint.h>

#include "fixel/fx_context.h"
#include "math/fx_arith.h"
#include "span/fx_span.h"

/* A triangle set up once and walked band after band (bin mode keeps it for the next band
 * instead of setting it up again). */
typedef struct fx_tri_walk {
    fx_span S;                   /* the planes, and the edges at row S.y */
    int32_t ymid, bottom;        /* first row of the lower half; the row after the last */
    /* the middle and bottom vertex: the lower short edge (the caller's or bin mode's pool
     * vertices, which outlive the walk) */
    const fx_raster_vertex *mid, *bot;
    /* (S.lower, S.long_left: the walk's two flags, kept in fx_span's last bytes) */
} fx_tri_walk;

/* Sets W up at the current band's first row the triangle covers; 0 when it draws nothing
 * in this band (or, off the target's columns or without a loop, anywhere). */
int fx__tri_setup(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                  const fx_raster_vertex *v2, int64_t area2, fx_tri_walk *W);
/* The lower half's short edge, at row W->S.y. */
void fx__tri_lower_edge(fx_tri_walk *W);

/* S's colour and depth rows: the current band's first (a span loop finds the row it
 * starts at from S->y, so a triangle's second half needs nothing more). */
static FX_INLINE void fx__span_rows(const fx_context *ctx, fx_span *S)
{
    S->band_y0 = ctx->band_y0;
    S->row = (uint8_t *)ctx->color[ctx->cur_buf];
    S->drow = ctx->depth;
}

/* Draws W's rows in the current band from row W->S.y on (a triangle set up in this band,
 * or walked on from the band above); W is left at the band's end. */
static FX_INLINE void fx__tri_walk(fx_context *ctx, fx_tri_walk *W)
{
    fx_span *S = &W->S;
    const int yb = W->bottom < ctx->band_y1 ? W->bottom : ctx->band_y1;
    fx__span_rows(ctx, S);
    if (!S->lower) {
        if (S->y < W->ymid) {
            S->yend = W->ymid < yb ? W->ymid : yb;
            ctx->loop(S);
        }
        if (S->y < yb)
            fx__tri_lower_edge(W);
    }
    if (S->y < yb) {
        S->yend = yb;
        ctx->loop(S);
    }
}

/* Draw into the current band without culling or recording (either winding). Vertices
 * inside the guard band; area2 = fx__area2(v0, v1, v2). */
void fx__draw_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                       const fx_raster_vertex *v2, int64_t area2);
void fx__draw_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1);
void fx__draw_point(fx_context *ctx, const fx_raster_vertex *v, int size);

/* 1 when the vertex is inside the guard band, -2^17 <= x, y < 2^17 (1/16 px):
 * x + 2^17 then fits in 18 bits, so several vertices are checked with one OR. */
static inline uint32_t fx__guard_bits(const fx_raster_vertex *v)
{
    return ((uint32_t)v->x + FX_GUARD_HALF) | ((uint32_t)v->y + FX_GUARD_HALF);
}
static inline int fx__in_guard(const fx_raster_vertex *v)
{
    return (fx__guard_bits(v) >> 18) == 0;
}

/* Doubled signed area (shoelace, seed §2.2.3) in 1/256 px^2; > 0: clockwise on screen.
 * Coordinates within 2^15 of each other (2048 px) need only 32-bit products. */
static inline int64_t fx__area2(const fx_raster_vertex *a, const fx_raster_vertex *b,
                                const fx_raster_vertex *c)
{
    const int32_t dx1 = b->x - a->x, dy1 = b->y - a->y, dx2 = c->x - a->x, dy2 = c->y - a->y;
#if FX_MUL_HALVES
    /* (a 64-bit product costs four multiplies here: 32 bits when the differences allow) */
    if (((uint32_t)(dx1 + 32768) | (uint32_t)(dy1 + 32768) | (uint32_t)(dx2 + 32768) |
         (uint32_t)(dy2 + 32768)) >> 16 == 0)
        return (int64_t)(dx1 * dy2 - dx2 * dy1);
#endif
    return fx__smul(dx1, dy2) - fx__smul(dx2, dy1);
}

/* 1 when a triangle of doubled area area2 (fx__area2) is not drawn: degenerate, or culled
 * by the state (shoelace sign on screen, y down: negative is counter-clockwise = front). */
static inline int fx__culled(const fx_context *ctx, int64_t area2)
{
    const uint8_t cull = ctx->state.cull;
    return area2 == 0 || (cull == FX_CULL_BACK && area2 > 0) || (cull == FX_CULL_FRONT && area2 < 0);
}

#endif
