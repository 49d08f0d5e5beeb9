/*
 * fx_pipeline_internal.h — shared between fx_pipeline.c (state, transform, cache, assembly),
 * fx_clip.c (outcodes, clipping, fanning) and fx_project.c (divide, viewport, snapping).
 * Calls go one way: fx_pipeline.c -> fx_clip.c -> fx_project.c.
 */
#ifndef FIXEL_FX_PIPELINE_INTERNAL_H
#define FIXEL_FX_PIPELINE_INTERNAL_H

#include "fixel/fx_pipeline.h"

/* Outcode bits. The first group needs clipping; the second only rejects (a primitive
 * wholly outside one view plane is invisible, one crossing it is left to the guard band). */
#define FX_CLIP_WMIN  (1u << 0)  /* w < FX_PIPELINE_W_MIN */
#define FX_CLIP_NEAR  (1u << 1)  /* z < -w */
#define FX_CLIP_FAR   (1u << 2)  /* z > w */
#define FX_CLIP_GL    (1u << 3)  /* x < -kx*w: left of the guard band */
#define FX_CLIP_GR    (1u << 4)  /* x > kx*w */
#define FX_CLIP_GB    (1u << 5)  /* y < -ky*w */
#define FX_CLIP_GT    (1u << 6)  /* y > ky*w */
#define FX_CLIP_PLANES 7
#define FX_CLIP_MASK  ((1u << FX_CLIP_PLANES) - 1u)
#define FX_VIEW_L     (1u << 7)  /* x < -w */
#define FX_VIEW_R     (1u << 8)  /* x > w */
#define FX_VIEW_B     (1u << 9)  /* y < -w */
#define FX_VIEW_T     (1u << 10) /* y > w */
#define FX_VIEW_ALL   (FX_VIEW_L | FX_VIEW_R | FX_VIEW_B | FX_VIEW_T)
/* A point is drawn only with none of these (GL drops points outside the view volume). */
#define FX_POINT_REJECT (FX_CLIP_MASK | FX_VIEW_L | FX_VIEW_R | FX_VIEW_B | FX_VIEW_T)

/* A cache slot's tag: the draw call's generation (15 bits) and the source index + 1 (17):
 * tag_base = tag_gen << 17 | 1, plus the index. (An indexed list whose mesh fits the cache
 * tags its slots tag_base - 1, the generation alone: fx_pipeline.c, draw_indexed.) */
#define FXP_TAG(p, i) ((p)->tag_base + (uint32_t)(i))

/* fx_indices.c: 1 when each of the count indices at ix is below n (always for n > 0xFFFF,
 * whose indices all fit). */
int fx__indices_below(const uint16_t *ix, uint32_t count, uint32_t n);

/* fx_clip.c */
uint32_t fx__pipe_outcode(const fx_pipeline *p, const fx_clip_vertex *v);
/* Triangle / line / point whose vertices are cache entries (outcode and, for
 * unclipped vertices, the projected out filled in). */
void fx__pipe_triangle(fx_pipeline *p, const fx_pipeline_vertex *a, const fx_pipeline_vertex *b,
                       const fx_pipeline_vertex *c);
void fx__pipe_line(fx_pipeline *p, const fx_pipeline_vertex *a, const fx_pipeline_vertex *b);
void fx__pipe_point(fx_pipeline *p, const fx_pipeline_vertex *a, int size);
/* Fills e from a clip-space vertex: outcode, and the projection when it needs no clipping. */
void fx__pipe_entry_from_clip(const fx_pipeline *p, const fx_clip_vertex *v, fx_pipeline_vertex *e);

/* fx_project.c: the projection of fx_pipeline.h, any vertex that needs no clipping (w is
 * raised to FX_PIPELINE_W_MIN, x and y are taken up to the guard band). fx_pipeline.c has
 * a fast form of it for vertices inside the view volume; both give the same bits. */
void fx__pipe_project(const fx_pipeline *p, const fx_clip_vertex *v, fx_raster_vertex *out,
                      int32_t *fine_x, int32_t *fine_y);
/* The depth of t = ndc_z * 2^30 + 2^30 (0 .. 2^31): near + round(t (far - near) / 2^31),
 * clamped to 0 .. 65535 << 16. */
uint32_t fx__pipe_depth(const fx_pipeline *p, uint32_t t);

#endif
