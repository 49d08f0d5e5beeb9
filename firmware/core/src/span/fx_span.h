/*
 * fx_span.h — the span stage's interface (not public API): the draw-state key, the one
 * span-state struct, and the loops that draw it.
 *
 * The key is the draw state as one bit field (tgx's shader bitmask): fx_set_state() and
 * fx_bind_texture() compute it once (fx__state_key), and the same bits name the
 * specialised loops at compile time (fx_span_list.h), so choosing a loop is one table
 * search (fx__span_select) and a specialised loop is the template (fx_span_body.h)
 * compiled with its key as a constant.
 *
 * A loop draws one trapezoid of a triangle (rows [y, yend) between two exact edge DDAs) —
 * the walk down the rows is fused with the pixel loop, so there is a call per trapezoid,
 * not per row — or, for points, a rectangle (edges that do not move).
 *
 * Attribute representation (all uint32, stepped modulo 2^32: stepping is never undefined
 * behaviour, and the value at every drawn pixel is in range because it interpolates the
 * vertex values; fx_setup.c states why):
 *   z          depth Q16.15 plus 1/2 (so z >> 15 is the rounded 16-bit depth)
 *   r, g, b, a colour Q8.23 plus 1/2 (c >> 23 is the rounded channel; c >> 26 its top five
 *              bits), or with FX_K_PCOL the colour times q / 2^30 (no bias)
 *   u, v       level-0 texel coordinates Q16.16 (signed), or with FX_K_PUV times q 2^k / 2^30
 *              (k = uv_shift: the headroom of the triangle's coordinates, so the plane keeps
 *              30 significant bits whatever the texture's size)
 *   q          2^30 wmin / w, w the clip-space w (perspective and w-buffer only)
 */
#ifndef FIXEL_FX_SPAN_H
#define FIXEL_FX_SPAN_H

#include <stddef.h>
#include <stdint.h>

#include "fixel/fx_config.h"
#include "fixel/fx_context.h"
#include "fixel/fx_texture.h"

/* Key bits. */
#define FX_K_FMT_MASK 0x7u          /* fx_format of the target */
#define FX_K_DEPTH (1u << 3)        /* depth test (a depth buffer is present) */
#define FX_K_DFUNC_SHIFT 4          /* fx_depth_func, 3 bits (with FX_K_DEPTH) */
#define FX_K_DWRITE (1u << 7)       /* depth write (with FX_K_DEPTH) */
#define FX_K_BLEND_SHIFT 8          /* fx_blend, 2 bits */
#define FX_K_DITHER (1u << 10)      /* ordered dither (formats that lose precision) */
#define FX_K_ALPHA (1u << 11)       /* alpha interpolated (else the provoking vertex's) */
#define FX_K_PCOL (1u << 12)        /* colour perspective-correct */
#define FX_K_WBUF (1u << 13)        /* w-buffer: depth from w, exact at chunk ends */
#define FX_K_TEX (1u << 14)         /* textured */
#define FX_K_TFMT_SHIFT 15          /* fx_tex_format, 3 bits */
#define FX_K_FILTER_SHIFT 18        /* the min filter (fx_min_filter), 3 bits */
#define FX_K_ENV_SHIFT 21           /* fx_texenv, 2 bits */
#define FX_K_ATEST (1u << 23)       /* alpha test */
#define FX_K_REPEAT (1u << 24)      /* both axes REPEAT, at most 2^16 texels: address by mask */
#define FX_K_PUV (1u << 25)         /* u, v perspective-correct */
#define FX_K_INDEXED (1u << 26)     /* I8 target, I8/I4 texture shaded by the colour map */
#define FX_K_REF (1u << 27)         /* sampler->reference: the reference sampler per pixel */
#define FX_K_EXACT (1u << 28)       /* persp_step 1: the exact reciprocal (else 16 bits) */
#define FX_K_MAG (1u << 29)         /* mag filter LINEAR (else NEAREST) */
#define FX_K_BAD_SAMPLER (1u << 30) /* a mag filter out of range: no loop draws it */
#define FX_K_CHUNK (FX_K_PCOL | FX_K_WBUF | FX_K_PUV) /* divides per chunk */

/* What points and lines leave out of their key: they are untextured and affine. */
#define FX_K_POINT_DROPS                                                                            \
    (FX_K_CHUNK | FX_K_EXACT | FX_K_TEX | (7u << FX_K_TFMT_SHIFT) | (7u << FX_K_FILTER_SHIFT) |           \
     (3u << FX_K_ENV_SHIFT) | FX_K_ATEST | FX_K_REPEAT | FX_K_INDEXED | FX_K_REF | FX_K_MAG |            \
     FX_K_BAD_SAMPLER)

#define FX_K_DFUNC(f) ((uint32_t)(f) << FX_K_DFUNC_SHIFT)
#define FX_K_BLEND(b) ((uint32_t)(b) << FX_K_BLEND_SHIFT)
#define FX_K_TFMT(f) ((uint32_t)(f) << FX_K_TFMT_SHIFT)
#define FX_K_MIN(f) ((uint32_t)(f) << FX_K_FILTER_SHIFT)
/* The filter bits of a bound sampler: its min filter, FX_K_MAG, FX_K_BAD_SAMPLER. */
static inline uint32_t fx__key_filter(const fx_sampler *s)
{
    return FX_K_MIN(s->filter) | (s->mag_filter == FX_MAG_LINEAR ? FX_K_MAG : 0u) |
           (s->mag_filter > FX_MAG_LINEAR ? FX_K_BAD_SAMPLER : 0u);
}
#define FX_K_ENV(e) ((uint32_t)(e) << FX_K_ENV_SHIFT)
#define FX_K_GET(key, shift, bits) (((key) >> (shift)) & ((1u << (bits)) - 1u))

/* Which attributes a state interpolates (the others stay constant or unused). */
#define FX__ENV(key) FX_K_GET(key, FX_K_ENV_SHIFT, 2)
#define FX__USE_Z(key) (((key) & FX_K_DEPTH) != 0)
#define FX__USE_RGB(key) (!((key) & FX_K_TEX) || FX__ENV(key) != 1u /* REPLACE */ || ((key) & FX_K_INDEXED))
#define FX__USE_A(key) (((key) & FX_K_ALPHA) != 0)
#define FX__USE_UV(key) (((key) & FX_K_TEX) != 0)
#define FX__USE_Q(key) (((key) & FX_K_CHUNK) != 0)

/* Attribute slots. */
enum { FX_AZ = 0, FX_AR, FX_AG, FX_AB, FX_AA, FX_AU, FX_AV, FX_AQ, FX_NATTR };

/* The exact edge DDA (fx_setup.c): x is the first pixel (left edge) or the exclusive end
 * (right edge) on the current row; e = x d - numerator in [0, d); per row the numerator
 * grows by 16 dx = q d + r. */
typedef struct fx_edge {
    int32_t x, e, q, r, d;
} fx_edge;

/* One row down (inlined at -Os too: called there, it cost 8 % of the M4F's Gouraud frame). */
static FX_INLINE void fx__edge_step(fx_edge *E)
{
    E->x += E->q;
    E->e -= E->r;
    if (E->e < 0) {
        E->e += E->d;
        E->x++;
    }
}

/* The one span state: what a loop needs to draw a trapezoid. The set-up fills it; the
 * loop writes back the edges and y where it stopped, so a triangle's second half (or its
 * rows in the next band) continues from there. */
typedef struct fx_span {
    fx_edge l, r;
    int32_t y, yend;                  /* rows [y, yend), frame coordinates */
    uint32_t c[FX_NATTR];             /* the planes: value at pixel (x, y) = c + gx x + gy y */
    uint32_t gx[FX_NATTR], gy[FX_NATTR]; /* per pixel and per row */
    uint8_t *row;                     /* colour row of band_y0 (MONO1: its page row) */
    uint16_t *drow;                   /* depth row of band_y0 (with FX_K_DEPTH) */
    int32_t width, stride, band_y0;
    uint32_t key;
    int32_t lod;                      /* lambda Q8.8 of an affine triangle */
    int32_t wmin;                     /* fx32: the smallest vertex w (q = 2^30 wmin / w) */
    const fx_context *ctx;
    /* (bytes last: bin mode keeps an fx_tri_walk per triangle crossing a band boundary) */
    int8_t persp_shift;               /* log2 of the pixels between perspective divides */
    int8_t uv_shift[2];               /* FX_K_PUV: k of u and v (above) */
    uint8_t lower, long_left;         /* the triangle walk's (fx_tri_walk), in what would be
                                         padding: the short edge is the lower one already; the
                                         long edge (top to bottom vertex) is on the left */
} fx_span;

typedef void (*fx_span_loop)(fx_span *s);

/* The key of a context's current state and binding (frame/fx_context.c). */
uint32_t fx__state_key(const fx_context *ctx);
/* The loop that draws key: a specialised one when the list has it, else the family's
 * generic loop; NULL when this build has neither (FX_CONFIG_GENERIC=0). */
fx_span_loop fx__span_select(uint32_t key);

/* The families (span/fx_span_plain.c, span/fx_span_tex.c). */
fx_span_loop fx__span_select_plain(uint32_t key);
fx_span_loop fx__span_select_tex(uint32_t key);

/* One pixel of any state, for lines (their own loop: a Bresenham walk, not a span).
 * x, y frame coordinates; p, d the colour and depth addresses (d NULL without a test). */
void fx__line_pixel(const fx_context *ctx, uint32_t key, uint8_t *p, uint16_t *d, int x, int y,
                    uint32_t z, uint32_t r, uint32_t g, uint32_t b, uint32_t a);

#endif
