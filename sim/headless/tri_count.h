/*
 * tri_count.h — host-side statistics: what the vertex stage does with each triangle of a
 * mesh (rejected, clipped, back-facing, drawn), recomputed with the same fixed-point
 * transform and projection the pipeline uses, since the core keeps no counters.
 */
#ifndef FIXEL_SIM_TRI_COUNT_H
#define FIXEL_SIM_TRI_COUNT_H

#include "anchor_scene.h"

typedef struct tri_counts {
    long submitted; /* triangles given to fx_draw_triangles */
    long rejected;  /* every vertex outside the same clip plane */
    long clipped;   /* crossing the near or far plane (or leaving the guard band) */
    long culled;    /* back-facing (clockwise on screen) or zero area */
    long drawn;     /* front-facing, handed to the rasteriser */
} tri_counts;

void tri_count_mesh(tri_counts *c, const fx_pipeline *pipe, const anchor_mesh *m, const fx_mat4 *mvp);

#endif
