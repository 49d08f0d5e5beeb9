/* tri_count.c — see tri_count.h. */
#include "tri_count.h"

#include <string.h>

void tri_count_mesh(tri_counts *c, const fx_pipeline *pipe, const anchor_mesh *m, const fx_mat4 *mvp)
{
    for (int t = 0; t < m->triangle_count; t++) {
        fx_clip_vertex v[3];
        fx_raster_vertex r[3];
        unsigned all_out = 0x3F, near_far = 0;
        int projected = 1;
        for (int k = 0; k < 3; k++) {
            const fx32 *p = &m->position[3 * m->index[3 * t + k]];
            fx_vec4 q = fx_mat4_mul_vec4(mvp, fx_vec4_make(p[0], p[1], p[2], FX_ONE));
            unsigned out = (unsigned)(q.x < -q.w) | (unsigned)(q.x > q.w) << 1 |
                           (unsigned)(q.y < -q.w) << 2 | (unsigned)(q.y > q.w) << 3 |
                           (unsigned)(q.z < -q.w) << 4 | (unsigned)(q.z > q.w) << 5;
            all_out &= out;
            near_far |= out & 0x30u;
            memset(&v[k], 0, sizeof v[k]);
            v[k].x = q.x;
            v[k].y = q.y;
            v[k].z = q.z;
            v[k].w = q.w;
        }
        c->submitted++;
        if (all_out) {
            c->rejected++;
            continue;
        }
        for (int k = 0; k < 3 && !near_far; k++)
            projected &= fx_pipeline_project(pipe, &v[k], &r[k], NULL, NULL) == FX_OK;
        if (near_far || !projected) {
            c->clipped++;
            continue;
        }
        /* y down: counter-clockwise on screen (front) has a negative shoelace sum. */
        int64_t area = (int64_t)(r[1].x - r[0].x) * (r[2].y - r[0].y) -
                       (int64_t)(r[2].x - r[0].x) * (r[1].y - r[0].y);
        if (area >= 0)
            c->culled++;
        else
            c->drawn++;
    }
}
