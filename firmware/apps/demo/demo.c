/*
 * demo.c — the spinning sphere and orbiting cube. The matrices are built at run time with
 * fx_mat (unlike the benchmark's const poses), so the demo also exercises the maths.
 */
#include "demo.h"

/* Q16.16 angle of frame n: 2 pi n / frames_per_turn * turns. */
static fx32 frame_angle(int n, int turns_num, int turns_den)
{
    int64_t a = (int64_t)FX_TWO_PI * (n % (DEMO_FRAMES_PER_TURN * turns_den)) * turns_num;
    return (fx32)(a / ((int64_t)DEMO_FRAMES_PER_TURN * turns_den));
}

fx_status demo_setup(fx_context *ctx, fx_pipeline *pipe, int width, int height)
{
    fx_state state;
    (void)pipe;
    if (width <= 0 || height <= 0)
        return FX_ERR_ARG;
    anchor_state(&state, ANCHOR_GOURAUD);
    fx_set_state(ctx, &state);
    fx_set_clear_color(ctx, ANCHOR_CLEAR_R, ANCHOR_CLEAR_G, ANCHOR_CLEAR_B);
    fx_set_clear_depth(ctx, 0xFFFF);
    return FX_OK;
}

void demo_animate(demo_frame *f, int width, int height, int n)
{
    fx_mat4 t, r, s, tmp;
    fx32 half_w = FX_HALF, half_h;
    fx32 spin = frame_angle(n, 1, 1);      /* the sphere: one turn per loop */
    fx32 orbit = frame_angle(n, 1, 1);     /* the cube: one orbit per loop ... */
    fx32 tumble = frame_angle(n, 2, 1);    /* ... tumbling twice as fast */
    fx_vec3 orbit_pos;

    /* glFrustum with the page's 90 degree horizontal field, aspect from the target. */
    half_h = (fx32)(((int64_t)half_w * height) / width);
    fx_mat4_frustum(&f->projection, -half_w, half_w, -half_h, half_h, FX_HALF, FX_INT(10));

    /* Sphere at the centre of the stage, spinning about a slightly tilted axis. */
    fx_mat4_translate(&t, 0, 0, FX_Q(-7, 2));
    fx_mat4_rotate(&r, spin, fx_vec3_make(FX_Q(1, 5), FX_ONE, 0));
    fx_mat4_mul(&f->sphere_mv, &t, &r);

    /* Cube on an inclined orbit of radius 1.7 around the sphere. */
    orbit_pos = fx_vec3_make(fx_mul(FX_Q(17, 10), fx_sin(orbit)),
                             fx_mul(FX_Q(4, 10), fx_cos(orbit)),
                             FX_Q(-7, 2) + fx_mul(FX_Q(17, 10), fx_cos(orbit)));
    fx_mat4_translate(&t, orbit_pos.x, orbit_pos.y, orbit_pos.z);
    fx_mat4_rotate(&r, tumble, fx_vec3_make(FX_ONE, FX_ONE, FX_Q(3, 10)));
    fx_mat4_scale(&s, FX_Q(45, 100), FX_Q(45, 100), FX_Q(45, 100));
    fx_mat4_mul(&tmp, &t, &r);
    fx_mat4_mul(&f->cube_mv, &tmp, &s);

    fx_mat4_mul(&f->sphere_mvp, &f->projection, &f->sphere_mv);
    fx_mat4_mul(&f->cube_mvp, &f->projection, &f->cube_mv);
}

fx_status demo_draw(fx_pipeline *pipe, const demo_frame *f)
{
    fx_status st = anchor_draw_mesh(pipe, &anchor_sphere, &f->sphere_mvp);
    if (st != FX_OK)
        return st;
    return anchor_draw_mesh(pipe, &anchor_cube, &f->cube_mvp);
}

fx_status demo_render_frame(fx_context *ctx, fx_pipeline *pipe, int width, int height, int n)
{
    demo_frame f;
    fx_status st = FX_OK;
    demo_animate(&f, width, height, n);
    fx_frame_begin(ctx);
    do {
        fx_status s = demo_draw(pipe, &f);
        if (s != FX_OK)
            st = s;
    } while (fx_frame_next(ctx));
    return st;
}
