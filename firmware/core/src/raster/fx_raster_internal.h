/*
 * fx_raster_internal.h — what the rasteriser's modules share (not public API).
 *
 * Attribute representation inside the span loops (all uint32, stepped modulo 2^32, so
 * stepping can never be undefined behaviour; the value at every drawn pixel is in range
 * because it is an interpolation inside the triangle):
 *   colour r, g, b, a: Q8.16 plus a bias of 1/2, so (v >> 16) is the channel rounded;
 *   depth z: buffer units Q16.16 plus 1/2, so (v >> 16) is the rounded 16-bit depth.
 */
#ifndef FIXEL_FX_RASTER_INTERNAL_H
#define FIXEL_FX_RASTER_INTERNAL_H

#include <stdint.h>

#include "fixel/fx_context.h"

enum { FX_MODE_IDLE = 0, FX_MODE_PICTURE, FX_MODE_RECORD, FX_MODE_REPLAY };

/* One span (or one run of a span): the loop draws n pixels from (x, y) rightwards. */
typedef struct fx_span {
    uint8_t *color;          /* address of the first pixel (MONO1: its byte in the page) */
    uint16_t *depth;         /* its depth entry, or NULL for no depth test */
    int n;                   /* pixels, > 0 */
    int x, y;                /* absolute frame coordinates of the first pixel */
    uint32_t z, r, g, b, a;  /* values at the first pixel centre */
    uint32_t dz, dr, dg, db, da; /* per-pixel steps */
    const fx_context *ctx;   /* palette, LUT, depth mask, dither, ... (generic path) */
} fx_span;

typedef void (*fx_span_fn)(fx_span *s);

/* The exact edge DDA state (see fx_raster_tri.c). */
typedef struct fx_edge {
    int32_t x;    /* first pixel (left edge) or exclusive end (right edge) on this row */
    int32_t e;    /* x * d - numerator, in [0, d) */
    int32_t q, r; /* per-row step of the numerator (16 dx) = q * d + r, 0 <= r < d */
    int32_t d;    /* 16 dy */
} fx_edge;

/* A trapezoid: rows [y, yend) between edges l and r, attribute values at the left edge's
 * first pixel of row y, their per-row steps (s*, for an x step of l.q) and per-pixel
 * steps (d*, added once more per row when l's remainder carries). The loop that walks it
 * is fused with one span loop (fx_trap_walk.inc), so there is no call per row. */
typedef struct fx_trap {
    fx_edge l, r;
    int y, yend;
    uint8_t *row;            /* colour row of y (MONO1: its page row) */
    uint16_t *drow;          /* depth row of y, or NULL */
    int width, stride, band_y0;
    uint32_t z, r_, g, b, a;
    uint32_t sz, sr, sg, sb, sa;
    uint32_t dz, dr, dg, db, da;
    const fx_context *ctx;
} fx_trap;

typedef void (*fx_trap_fn)(fx_trap *t);

typedef struct fx_span_entry {
    fx_span_fn span; /* one span: lines, points, perspective chunks */
    fx_trap_fn trap; /* a whole trapezoid of an affine triangle */
} fx_span_entry;

/* Span loop selection: fx_span_index() once per state change, fx_span_get() per primitive;
 * NULL when nothing in this build can draw the state. */
uint8_t fx_span_index(const fx_context *ctx, const fx_state *st);
/* 1 when the loop at index reads the depth buffer (a minimal build may fall back to a
 * depth loop for a state without depth test). */
int fx_span_uses_depth(const fx_context *ctx, const fx_state *st, uint8_t index);
const fx_span_entry *fx_span_get(uint8_t index);

/* The ordered-dither thresholds, 4x4 Bayer, values 0..15, indexed [y & 3][x & 3]. */
extern const uint8_t fx_bayer4[4][4];

/* Pixel format helpers (fx_pixel_format.c). */
int fx_format_bytes_pp(int format);
uint32_t fx_pack_pixel(const fx_context *ctx, int x, int y, unsigned r, unsigned g,
                       unsigned b, int dither);
void fx_band_clear(fx_context *ctx, void *buf, int rows);

/* Draw into the current band without culling or recording (the triangle may have either
 * winding). Vertices must be inside the guard band; area2 = fx__area2(v0, v1, v2). */
void fx__draw_triangle(fx_context *ctx, const fx_state *st, const fx_raster_vertex *v0,
                       const fx_raster_vertex *v1, const fx_raster_vertex *v2, int64_t area2);
void fx__draw_line(fx_context *ctx, const fx_state *st, const fx_raster_vertex *v0,
                   const fx_raster_vertex *v1);
void fx__draw_point(fx_context *ctx, const fx_state *st, const fx_raster_vertex *v, int size);

/* Bin mode (fx_bin.c). Each returns 0 when the arena is full. */
int fx__bin_triangle(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1,
                     const fx_raster_vertex *v2);
int fx__bin_line(fx_context *ctx, const fx_raster_vertex *v0, const fx_raster_vertex *v1);
int fx__bin_point(fx_context *ctx, const fx_raster_vertex *v, int size);
void fx__bin_replay(fx_context *ctx);

/* Band bookkeeping (fx_frame.c). */
void fx__band_start(fx_context *ctx, int band);
void fx__band_finish(fx_context *ctx);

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

/* Doubled signed area (shoelace, seed §2.2.3) in 1/256 px^2; > 0: clockwise on screen. */
static inline int64_t fx__area2(const fx_raster_vertex *a, const fx_raster_vertex *b,
                                const fx_raster_vertex *c)
{
    return (int64_t)(b->x - a->x) * (c->y - a->y) - (int64_t)(c->x - a->x) * (b->y - a->y);
}

/* floor(n / d) and ceil(n / d) for d > 0, any sign of n. */
static inline int64_t fx__floor_div64(int64_t n, int64_t d)
{
    int64_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
}
static inline int32_t fx__floor_div32(int32_t n, int32_t d)
{
    int32_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
}
static inline int32_t fx__ceil16(int32_t n) /* ceil(n / 16) */
{
    return (int32_t)((n + 15) >> 4);
}

/* The set-up both triangle paths share: v[] gets a, b, c sorted by y (each swap flips
 * the sign of *area, keeping it the signed area of v[]'s order); rows[] gets the first
 * covered row, the middle vertex's row, the end row (exclusive), and the part of
 * [first, end) inside the current band. Returns 0 when the band has no row to draw. */
static inline int fx__tri_sort_rows(const fx_context *ctx, const fx_raster_vertex *a,
                                    const fx_raster_vertex *b, const fx_raster_vertex *c,
                                    const fx_raster_vertex *v[3], int64_t *area, int rows[5])
{
    const fx_raster_vertex *t;
    v[0] = a, v[1] = b, v[2] = c;
    if (v[1]->y < v[0]->y)
        t = v[0], v[0] = v[1], v[1] = t, *area = -*area;
    if (v[2]->y < v[1]->y)
        t = v[1], v[1] = v[2], v[2] = t, *area = -*area;
    if (v[1]->y < v[0]->y)
        t = v[0], v[0] = v[1], v[1] = t, *area = -*area;
    rows[0] = fx__ceil16(v[0]->y - 8);                       /* top */
    rows[1] = fx__ceil16(v[1]->y - 8);                       /* middle */
    rows[2] = fx__ceil16(v[2]->y - 8);                       /* bottom (exclusive) */
    rows[3] = rows[0] > ctx->band_y0 ? rows[0] : ctx->band_y0; /* band part */
    rows[4] = rows[2] < ctx->band_y1 ? rows[2] : ctx->band_y1;
    return rows[3] < rows[4];
}

#endif
