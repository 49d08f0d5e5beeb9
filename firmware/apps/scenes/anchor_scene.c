/*
 * anchor_scene.c — drawing the anchor scene of shared/BENCH-SCENE.md with fixel.
 * The numbers (meshes, projection, poses) live in the generated anchor_mesh.c.
 */
#include "anchor_scene.h"

#include <string.h>

const anchor_mesh anchor_sphere = {
    anchor_sphere_position, anchor_sphere_color, anchor_sphere_uv, anchor_sphere_normal,
    ANCHOR_SPHERE_VERTICES, anchor_sphere_index, ANCHOR_SPHERE_TRIANGLES,
};
const anchor_mesh anchor_cube = {
    anchor_cube_position, anchor_cube_color, anchor_cube_uv, anchor_cube_normal,
    ANCHOR_CUBE_VERTICES, anchor_cube_index, ANCHOR_CUBE_TRIANGLES,
};

void anchor_mesh_arrays(const anchor_mesh *mesh, fx_vertex_arrays *va)
{
    va->position = mesh->position;
    va->color = mesh->color;
    va->uv = mesh->uv;
    va->normal = mesh->normal;
    va->count = (uint32_t)mesh->vertex_count;
}

void anchor_state(fx_state *state, anchor_variant variant)
{
    fx_state_default(state);
    state->depth_test = 1;
    state->depth_func = FX_DEPTH_LEQUAL;
    state->depth_write = 1;
    state->blend = FX_BLEND_OFF;
    state->cull = FX_CULL_BACK;
    state->shade = FX_SHADE_GOURAUD;
    state->dither = 0;
    /* Vertex colour is interpolated in screen space, as the page's renderers do; the
     * textured variant's u, v are perspective-correct through persp_step (anchor_textured.c). */
    state->perspective = 0;
    (void)variant;
}

fx_status anchor_setup(fx_context *ctx, fx_pipeline *pipe, anchor_variant variant)
{
    fx_state state;
    if (variant != ANCHOR_GOURAUD)
        return FX_ERR_ARG; /* the textured variant: anchor_setup_textured (anchor_scene.h) */
    anchor_state(&state, variant);
    fx_set_state(ctx, &state);
    fx_set_clear_color(ctx, ANCHOR_CLEAR_R, ANCHOR_CLEAR_G, ANCHOR_CLEAR_B);
    fx_set_clear_depth(ctx, 0xFFFF);
    (void)pipe;
    return FX_OK;
}

void anchor_pose_modelview(int pose, fx_mat4 *cube, fx_mat4 *sphere)
{
    int k = ((pose % ANCHOR_POSES) + ANCHOR_POSES) % ANCHOR_POSES;
    memcpy(cube->m, anchor_cube_modelview[k], sizeof cube->m);
    memcpy(sphere->m, anchor_sphere_modelview[k], sizeof sphere->m);
}

void anchor_projection_matrix(fx_mat4 *proj)
{
    memcpy(proj->m, anchor_projection, sizeof proj->m);
}

fx_status anchor_draw_mesh(fx_pipeline *pipe, const anchor_mesh *mesh, const fx_mat4 *mvp)
{
    fx_vertex_arrays va;
    anchor_mesh_arrays(mesh, &va);
    fx_pipeline_set_mvp(pipe, mvp);
    return fx_draw_triangles(pipe, &va, mesh->index, (uint32_t)mesh->triangle_count * 3u);
}

fx_status anchor_draw(fx_pipeline *pipe, const fx_mat4 *proj, const fx_mat4 *cube_mv,
                      const fx_mat4 *sphere_mv)
{
    fx_mat4 mvp;
    fx_status st;
    fx_mat4_mul(&mvp, proj, sphere_mv);
    st = anchor_draw_mesh(pipe, &anchor_sphere, &mvp);
    if (st != FX_OK)
        return st;
    fx_mat4_mul(&mvp, proj, cube_mv);
    return anchor_draw_mesh(pipe, &anchor_cube, &mvp);
}

fx_status anchor_render_frame(fx_context *ctx, fx_pipeline *pipe, int pose)
{
    fx_mat4 proj, cube_mv, sphere_mv;
    fx_status st = FX_OK;
    anchor_projection_matrix(&proj);
    anchor_pose_modelview(pose, &cube_mv, &sphere_mv);
    fx_frame_begin(ctx);
    do {
        fx_status s = anchor_draw(pipe, &proj, &cube_mv, &sphere_mv);
        if (s != FX_OK)
            st = s;
    } while (fx_frame_next(ctx));
    return st;
}

uint16_t anchor_texel_rgb565(int x, int y)
{
    int checker = ((x >> 5) ^ (y >> 5)) & 1;
    unsigned r = checker ? 230u : 40u;
    unsigned g = (unsigned)(x ^ y) & 255u;
    unsigned b = checker ? 60u : 200u;
    return (uint16_t)(((r >> 3) << 11) | ((g >> 2) << 5) | (b >> 3));
}
