/*
 * fx_pipeline.h — the vertex stage: primitives in object space to fx_raster_* calls.
 *
 *   static fx_pipeline_vertex cache[MESH_VERTICES];   // optional: NULL, 0 works too
 *   fx_pipeline pipe;
 *   fx_pipeline_init(&pipe, &ctx, cache, MESH_VERTICES);
 *   fx_pipeline_set_matrices(&pipe, &proj, &view, &model);
 *   fx_vertex_arrays va = {positions, colours, NULL, NULL, MESH_VERTICES};
 *   ... inside the band loop of fx_render.h:
 *   fx_draw_triangles(&pipe, &va, indices, index_count);   // FX_ERR_RANGE: bad index
 *
 * Seed §1.2.1 and §6 (vertex post-processing), in this order for every primitive:
 *   1. clip = MVP * (x, y, z, 1), products summed in int64, rounded once to Q16.16;
 *   2. trivial reject when every vertex is outside the same plane of the view volume;
 *   3. clipping in homogeneous space (Sutherland-Hodgman for triangles, parametric for
 *      lines) against w >= FX_PIPELINE_W_MIN, the near plane z >= -w and the far plane
 *      z <= w (GL clips at both), interpolating every attribute linearly in clip space
 *      with one divide per clipped edge. x and y are NOT clipped to the view volume:
 *      the rasteriser takes coordinates up to FX_GUARD_PX (fx_context.h) from the frame origin
 *      (the guard band), so only vertices that would leave it are clipped, against the
 *      planes |x| <= kx*w, |y| <= ky*w whose image is the guard band's edge;
 *   4. the clipped polygon is fanned (around the provoking vertex when it survived, else
 *      its first vertex); every piece is a rotation of the polygon's own vertex order, so
 *      the winding of the original triangle is kept (back-face culling in
 *      fx_raster_triangle stays right). A cut point is placed exactly on its plane;
 *      an edge is always cut from its inside end, so neighbours agree (no cracks);
 *   5. perspective divide (one exact reciprocal of w per vertex, then products),
 *      viewport transform to pixels with y down (NDC y = +1 is the top edge of the
 *      viewport), snapping to the 1/16-pixel grid (round to nearest, ties up), depth
 *      mapped from NDC [-1, 1] to the depth range (default [0, 1] -> 0 .. 65535 << 16).
 *
 * Accuracy (asserted by tests/unit/test_pipeline_project.cpp and test_pipeline_clip.cpp
 * against GLM reference maths on the same fx32 inputs):
 *   - transform: exact int64 sum, one rounding (<= 0.5 LSB per clip component);
 *   - divide + viewport, exact functions of the clip coordinates (vertex/fx_project.c),
 *     the same bits on every core: 1/w = y 2^(s - 57) with y = floor(2^(57 - s) / w)
 *     (29 significant bits), x/w = floor(x y / 2^(27 - s)) with 30 fraction bits (not a
 *     Q16.16 NDC), the offset from the viewport centre floor((ndc W + 2^18) / 2^19) in
 *     1/4096 px (y: of -ndc H). So the unsnapped position (fx_pipeline_project,
 *     1/4096 px) is within 0.5 + W |x/w| 2^-17 + W 2^-19 units, < 0.64, i.e. within
 *     1/4096 px of the exact projection of the Q16.16 clip coordinates, for viewports up
 *     to 4096 px and all of the guard band; the snapped position is within one 1/16 unit
 *     of round(exact * 16). z/w likewise, mapped to the depth range with one rounding;
 *   - end to end what dominates is the Q16.16 rounding of clip x, y, w (<= 2^-17 each):
 *     at most ~(1 + |ndc|) * 2^-17 / w * (viewport size / 2) px. Measured over 20,000
 *     random vertices of random 320x240 perspective scenes: worst 0.020 px (w >= 0.1),
 *     0.0026 px where w >= 1. Depth: within 1 + 1/w depth units;
 *   - cut points of the near plane are as precise; cut points far off screen (guard
 *     band, far plane) carry larger clip-space errors (k/2 LSB on a guard plane |x| = k w,
 *     the far plane's w - z is ill-conditioned) that stay below 5e-4 of their distance
 *     from the viewport centre on screen (tested), which is where they are invisible.
 *
 * Flat shading (fx_state.shade): the rasteriser colours a triangle with its last vertex
 * (GL's provoking vertex). Strips keep the last vertex last when they swap the order of
 * odd triangles; clipped triangles give every fanned piece the provoking colour.
 *
 * Lines are clipped like triangles (near, far, w, guard band); points whose centre is
 * outside the view volume (|x|, |y|, |z| <= w) are dropped, as GL drops them.
 *
 * Viewport: when it covers the frame (the default), x and y use the guard band as
 * above. When one of its edges lies inside the frame, that axis is clipped to the view
 * volume instead (k = 1), as GL clips, so nothing is drawn outside the viewport (the
 * rasteriser has no scissor); only a line ending exactly on the right or bottom edge
 * may light the pixel just past it.
 */
#ifndef FIXEL_FX_PIPELINE_H
#define FIXEL_FX_PIPELINE_H

#include <stddef.h>
#include <stdint.h>

#include "fixel/fx_math.h"
#include "fixel/fx_mat.h"
#include "fixel/fx_render.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Smallest w a vertex keeps after clipping (Q16.16 raw 16 = 1/4096). */
#define FX_PIPELINE_W_MIN ((fx32)16)

/* A vertex in clip space: the input of fx_draw_clip_triangle / fx_draw_clip_line. */
typedef struct fx_clip_vertex {
    fx32 x, y, z, w;
    uint8_t r, g, b, a;
    fx32 u, v;
} fx_clip_vertex;

/* One slot of the post-transform vertex cache (48 bytes). The caller provides an array
 * of them (fx_pipeline_init); the fields are the pipeline's business. */
typedef struct fx_pipeline_vertex {
#if FX_ARCH_ARMV6M
    fx_raster_vertex out;    /* projected vertex, valid when no clip bit is set */
    fx32 cx, cy, cz;         /* clip x, y, z (clip w is out.w) */
    uint32_t tag;            /* draw-call generation << 17 | source index + 1 (an indexed
                              * list whose mesh fits: the generation alone); 0 = empty */
#else
    /* (cz first: GCC addresses the field at offset 0 of a slot from the cache's base,
     * which in the draw loop (fx_pipeline.c) costs stack spills on ARMv7-M and x86-64;
     * ARMv6-M does best with out first) */
    fx32 cz;
    uint32_t tag;
    fx_raster_vertex out;
    fx32 cx, cy;
#endif
    uint32_t outcode;        /* FX_CLIP_* bits, see fx_clip.c */
} fx_pipeline_vertex;

/* Vertex arrays of a mesh. position and, when given, normal are xyz triples. */
typedef struct fx_vertex_arrays {
    const fx32 *position;    /* xyz per vertex, stride 3 (required) */
    const uint8_t *color;    /* rgba per vertex, stride 4, or NULL: the pipeline colour */
    const fx32 *uv;          /* uv per vertex, stride 2, or NULL: (0, 0) */
    const fx32 *normal;      /* xyz per vertex, or NULL; carried for lighting, unused here */
    uint32_t count;          /* number of vertices in each array */
} fx_vertex_arrays;

/* The vertex stage. The caller owns it; fields are private (use the functions). */
typedef struct fx_pipeline {
    fx_mat4 mvp;
    /* The fast transform and projection (fx_pipeline.c): what they need per vertex, first,
     * where ARMv6-M reaches it with one load. xf_shift < 0: the MVP has no fast transform. */
    int32_t xf[20];                /* per row: coarse elements and rounding words, or the
                                      elements and translation * 2^16 + 2^15 (int64) */
    int32_t xf_shift, xf_bound;    /* coordinate shift, or bound of |coordinate| */
    uint32_t tag_base;             /* the draw call's cache tags: tag_gen << 17, + 1 */
    int32_t proj_k[2];             /* viewport scale of NDC x, y (W, -H; x 32 without halves) */
    int32_t proj_c[4];             /* the snapped position's offset: 8 (centre + 128) + 4, or
                                      that * 2^21 (int64, two words) per axis */
    int proj_fast;                 /* the guard band holds the view volume */
    int depth_default;             /* depth range [0, 1] */
    uint32_t tag_gen;              /* the draw call's generation of cache tags, 1 .. 2^15 - 1 */
    fx_context *ctx;
    fx_viewport viewport;
    int32_t frame_w, frame_h;
    int64_t depth_near, depth_far; /* depth range in Q16.16 depth units */
    fx32 guard_kx, guard_ky;       /* guard-band planes |x| <= k*w, Q16.16 */
    int32_t center_x, center_y;    /* viewport centre, 1/4096 px */
    uint8_t color[4];
    fx_pipeline_vertex *cache;
    uint32_t cache_slots;
} fx_pipeline;

/* Binds the pipeline to ctx (already fx_context_init-ed). scratch may be NULL (no
 * cache: every index is transformed where it is used), else scratch_slots >= 1 slots.
 * A mesh with no more vertices than slots is transformed once per vertex per draw call;
 * a larger one maps index i to slot i mod 2^k (re-transforming on a miss).
 * Defaults: identity MVP, full-frame viewport, depth range [0, 1], colour white. */
fx_status fx_pipeline_init(fx_pipeline *p, fx_context *ctx,
                           fx_pipeline_vertex *scratch, uint32_t scratch_slots);

void fx_pipeline_set_mvp(fx_pipeline *p, const fx_mat4 *mvp);
/* mvp = proj * view * model (seed §3.7); any pointer may be NULL for identity. */
void fx_pipeline_set_matrices(fx_pipeline *p, const fx_mat4 *proj, const fx_mat4 *view,
                              const fx_mat4 *model);
/* The viewport in frame pixels, y down (vp->y is its top row). FX_ERR_RANGE when it
 * is empty, larger than 4096 px, or its centre is too far out for the guard band. */
fx_status fx_pipeline_set_viewport(fx_pipeline *p, const fx_viewport *vp);
/* glDepthRange: NDC z = -1 maps to near_q16, +1 to far_q16 (both in [0, FX_ONE]). */
fx_status fx_pipeline_set_depth_range(fx_pipeline *p, fx32 near_q16, fx32 far_q16);
/* Colour used when fx_vertex_arrays.color is NULL. */
void fx_pipeline_set_color(fx_pipeline *p, uint8_t r, uint8_t g, uint8_t b, uint8_t a);

/* Draw calls. indices == NULL draws vertices 0 .. count-1 in order (count must be
 * <= va->count); otherwise count indices are read. Any index >= va->count (or count >
 * va->count without indices) gives FX_ERR_RANGE and draws nothing. Leftover vertices
 * (count not a multiple of 3 for lists, odd for lines) are ignored, as in GL. */
fx_status fx_draw_triangles(fx_pipeline *p, const fx_vertex_arrays *va,
                            const uint16_t *indices, uint32_t count);
/* Triangle i uses (i, i+1, i+2) for even i and (i+1, i, i+2) for odd i (GL). */
fx_status fx_draw_triangle_strip(fx_pipeline *p, const fx_vertex_arrays *va,
                                 const uint16_t *indices, uint32_t count);
/* Triangle i uses (0, i+1, i+2). */
fx_status fx_draw_triangle_fan(fx_pipeline *p, const fx_vertex_arrays *va,
                               const uint16_t *indices, uint32_t count);
fx_status fx_draw_lines(fx_pipeline *p, const fx_vertex_arrays *va,
                        const uint16_t *indices, uint32_t count);
fx_status fx_draw_line_strip(fx_pipeline *p, const fx_vertex_arrays *va,
                             const uint16_t *indices, uint32_t count);
fx_status fx_draw_points(fx_pipeline *p, const fx_vertex_arrays *va,
                         const uint16_t *indices, uint32_t count, int size);

/* Clip-space entry points (the MVP is not applied; clipping, projection and the
 * rasteriser's state are). Stable API: the oracle tests drive whole scenes through it. */
void fx_draw_clip_triangle(fx_pipeline *p, const fx_clip_vertex v[3]);
void fx_draw_clip_line(fx_pipeline *p, const fx_clip_vertex v[2]);
void fx_draw_clip_point(fx_pipeline *p, const fx_clip_vertex *v, int size);

/* For tests and tools: clips one clip-space triangle and writes the clipped polygon
 * (before projection) to out; returns its vertex count (0 when nothing is left).
 * out must hold FX_PIPELINE_MAX_POLY vertices. */
#define FX_PIPELINE_MAX_POLY 12
int fx_pipeline_clip_polygon(const fx_pipeline *p, const fx_clip_vertex v[3],
                             fx_clip_vertex out[FX_PIPELINE_MAX_POLY]);

/* For tests and tools: projects one clip-space vertex that needs no clipping
 * (w >= FX_PIPELINE_W_MIN, |z| <= w, inside the guard band). out gets the snapped
 * raster vertex; fine_x/fine_y (may be NULL) the position in 1/4096 px before
 * snapping. Returns FX_ERR_RANGE (and leaves out alone) for a vertex that needs clipping. */
fx_status fx_pipeline_project(const fx_pipeline *p, const fx_clip_vertex *v,
                              fx_raster_vertex *out, int32_t *fine_x, int32_t *fine_y);

/* For tests and tools: vertex i of va through the MVP (int64 sums, one rounding per
 * component, saturating), with its colour and uv. FX_ERR_RANGE when i >= va->count. */
fx_status fx_pipeline_transform_vertex(const fx_pipeline *p, const fx_vertex_arrays *va,
                                       uint32_t i, fx_clip_vertex *out);

#ifdef __cplusplus
}
#endif

#endif
