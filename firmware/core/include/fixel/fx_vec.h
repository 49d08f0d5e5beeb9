/*
 * fx_vec.h — 2-, 3- and 4-component fx32 vectors, passed and returned by value.
 *
 * Every result component is the exact result for the fx32 inputs rounded to nearest
 * and saturated (add/sub/scale/dot/cross: <= 0.5 LSB; length <= 0.5 LSB;
 * normalize <= 0.51 LSB per component). A zero vector normalises to zero.
 */
#ifndef FIXEL_FX_VEC_H
#define FIXEL_FX_VEC_H

#include "fixel/fx_math.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct { fx32 x, y; } fx_vec2;
typedef struct { fx32 x, y, z; } fx_vec3;
typedef struct { fx32 x, y, z, w; } fx_vec4;

static inline fx_vec2 fx_vec2_make(fx32 x, fx32 y)
{
    fx_vec2 v;
    v.x = x;
    v.y = y;
    return v;
}
static inline fx_vec3 fx_vec3_make(fx32 x, fx32 y, fx32 z)
{
    fx_vec3 v;
    v.x = x;
    v.y = y;
    v.z = z;
    return v;
}
static inline fx_vec4 fx_vec4_make(fx32 x, fx32 y, fx32 z, fx32 w)
{
    fx_vec4 v;
    v.x = x;
    v.y = y;
    v.z = z;
    v.w = w;
    return v;
}
/* (v.x, v.y, v.z, w): a point (w = FX_ONE) or a direction (w = 0). */
static inline fx_vec4 fx_vec4_from_vec3(fx_vec3 v, fx32 w) { return fx_vec4_make(v.x, v.y, v.z, w); }
static inline fx_vec3 fx_vec3_from_vec4(fx_vec4 v) { return fx_vec3_make(v.x, v.y, v.z); }

fx_vec2 fx_vec2_add(fx_vec2 a, fx_vec2 b);
fx_vec2 fx_vec2_sub(fx_vec2 a, fx_vec2 b);
fx_vec2 fx_vec2_scale(fx_vec2 v, fx32 s);
fx32 fx_vec2_dot(fx_vec2 a, fx_vec2 b);
fx32 fx_vec2_cross(fx_vec2 a, fx_vec2 b);   /* a.x*b.y - a.y*b.x (signed area x2) */
fx32 fx_vec2_length(fx_vec2 v);
fx_vec2 fx_vec2_normalize(fx_vec2 v);

fx_vec3 fx_vec3_add(fx_vec3 a, fx_vec3 b);
fx_vec3 fx_vec3_sub(fx_vec3 a, fx_vec3 b);
fx_vec3 fx_vec3_scale(fx_vec3 v, fx32 s);
fx_vec3 fx_vec3_neg(fx_vec3 v);
fx32 fx_vec3_dot(fx_vec3 a, fx_vec3 b);
fx_vec3 fx_vec3_cross(fx_vec3 a, fx_vec3 b);
fx32 fx_vec3_length(fx_vec3 v);
fx_vec3 fx_vec3_normalize(fx_vec3 v);
fx_vec3 fx_vec3_lerp(fx_vec3 a, fx_vec3 b, fx32 t);

fx_vec4 fx_vec4_add(fx_vec4 a, fx_vec4 b);
fx_vec4 fx_vec4_sub(fx_vec4 a, fx_vec4 b);
fx_vec4 fx_vec4_scale(fx_vec4 v, fx32 s);
fx32 fx_vec4_dot(fx_vec4 a, fx_vec4 b);
fx32 fx_vec4_length(fx_vec4 v);
fx_vec4 fx_vec4_normalize(fx_vec4 v);
fx_vec4 fx_vec4_lerp(fx_vec4 a, fx_vec4 b, fx32 t);

#ifdef __cplusplus
}
#endif

#endif
