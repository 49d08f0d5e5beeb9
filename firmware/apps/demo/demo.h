/*
 * demo.h — the first demo: the anchor scene's sphere spinning while its cube orbits it,
 * passing in front and behind (so the depth test shows), Gouraud-coloured, drawn through
 * whatever bands and flush callback the caller's context has. Portable C99, integer only:
 * the same code runs in the headless host runner, the simulator and on a board.
 */
#ifndef FIXEL_APPS_DEMO_H
#define FIXEL_APPS_DEMO_H

#include "anchor_scene.h"
#include "fixel/fx_mat.h"
#include "fixel/fx_pipeline.h"
#include "fixel/fx_render.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DEMO_FRAMES_PER_TURN 48

/* The matrices of one frame of the animation. */
typedef struct demo_frame {
    fx_mat4 projection;
    fx_mat4 sphere_mv, cube_mv;
    fx_mat4 sphere_mvp, cube_mvp;
} demo_frame;

/* Depth test, back-face culling, Gouraud, clear colour: call once after fx_pipeline_init. */
fx_status demo_setup(fx_context *ctx, fx_pipeline *pipe, int width, int height);
/* Frame n of the animation (one turn every DEMO_FRAMES_PER_TURN frames). */
void demo_animate(demo_frame *f, int width, int height, int n);
/* The draw calls of one pass (one band of the picture loop). */
fx_status demo_draw(fx_pipeline *pipe, const demo_frame *f);
/* A whole frame: begin, every band (each flushed through the context's callback). */
fx_status demo_render_frame(fx_context *ctx, fx_pipeline *pipe, int width, int height, int n);

#ifdef __cplusplus
}
#endif

#endif
