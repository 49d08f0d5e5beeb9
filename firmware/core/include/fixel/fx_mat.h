/*
 * fx_mat.h — 4x4 fx32 matrices and the transforms of the seed's section 3.
 *
 * CONVENTION (fixel follows OpenGL / GLM):
 *   - column vectors, v' = M v; a chain applies right to left: P * V * M * v;
 *   - column-major storage: element (row r, column c) is m[c*4 + r], so a matrix can be
 *     handed to glLoadMatrix / glm::make_mat4 unchanged; the translation is m[12..14];
 *   - right-handed eye space looking down -z; rotations are counter-clockwise for a
 *     positive angle when looking from the positive axis toward the origin;
 *   - clip space z in [-w, w] (NDC z in [-1, 1]), as glFrustum / gluPerspective / glOrtho.
 *
 * HOW THE SEED'S MATRICES RELATE (tests/unit/test_transform.cpp shows each relation):
 *   - scale, translation, perspective: identical to GL (the seed's perspective is
 *     gluPerspective with f = 1/tan(fov/2));
 *   - rotation about x and z: the seed prints the TRANSPOSES of GL's, i.e. clockwise for
 *     a positive angle (the row-vector form v' = v R): seed_x(a) == rotate_x(-a) ==
 *     transpose(rotate_x(a)), likewise for z. The seed's y rotation is the same matrix
 *     as GL's rotate_y(a). fx_mat4_rotate_[xyz]_seed build the seed's forms;
 *   - orthographic: the seed has +2/(far-near) in the z row where GL has -2/(far-near):
 *     the seed takes near and far as z COORDINATES, GL as DISTANCES in front of a camera
 *     looking down -z. ortho_seed(l,r,b,t,n,f) == ortho(l,r,b,t,-n,-f)
 *     == ortho(l,r,b,t,n,f) * scale(1,1,-1). fx_mat4_ortho_seed builds the seed's form.
 *
 * Out-pointer functions may be called with out aliasing an input.
 *
 * ERRORS (vs GLM (IEEE binary64) on the same fx32 inputs, per element; asserted by
 * tests/unit/test_transform.cpp, which prints the worst error seen):
 *   mul, mul_vec4, mul_point3, mul_dir3: <= 0.5 LSB (exact sum of products, one rounding);
 *   mvp: <= 0.5 + 0.5 * (largest absolute row sum of the projection) LSB (two roundings);
 *   scale, translate, transpose, identity, object, basis: exact;
 *   rotate_x/y/z: <= 0.51 LSB (the sin/cos bound); rotate (any axis): <= 0.6 LSB;
 *   frustum, ortho: <= 0.5 LSB (each element an exactly rounded quotient);
 *   perspective: <= 0.6 LSB for fovy in (0, pi);
 *   look_at: <= 0.6 LSB (vectors kept in Q30 until the final rounding);
 *   perspective_divide, viewport_apply: <= 0.5 LSB;
 *   inverse, normal_matrix: see fx_mat4_inverse.
 */
#ifndef FIXEL_FX_MAT_H
#define FIXEL_FX_MAT_H

#include <stdint.h>

#include "fixel/fx_math.h"
#include "fixel/fx_vec.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct { fx32 m[16]; } fx_mat4;   /* column-major: (row r, col c) at m[c*4 + r] */

#define FX_MAT4_AT(mat, row, col) ((mat)->m[(col) * 4 + (row)])

void fx_mat4_identity(fx_mat4 *out);
void fx_mat4_mul(fx_mat4 *out, const fx_mat4 *a, const fx_mat4 *b);   /* out = a * b */
fx_vec4 fx_mat4_mul_vec4(const fx_mat4 *m, fx_vec4 v);                 /* m * v */
/* m * v for the vertex stage: 32-bit arithmetic only (about 4x faster on Cortex-M0+),
 * NOT saturating: each component equals fx_mat4_mul_vec4's whenever that one is within
 * the fx32 range (otherwise it wraps). Same bits on every target. */
fx_vec4 fx_mat4_mul_vec4_fast(const fx_mat4 *m, fx_vec4 v);
/* m * (p, 1) without the w row: for affine matrices (model, view). */
fx_vec3 fx_mat4_mul_point3(const fx_mat4 *m, fx_vec3 p);
/* The upper 3x3 of m times d: directions and normals (with the inverse transpose). */
fx_vec3 fx_mat4_mul_dir3(const fx_mat4 *m, fx_vec3 d);
void fx_mat4_transpose(fx_mat4 *out, const fx_mat4 *m);
/* Inverse. Returns 0 (out set to identity) when m is singular (determinant 0).
 * Affine m (last row 0 0 0 1) whose 3x3 elements A are below 8.0: the exact adjugate and
 * determinant of A in integers, A^-1 kept to 2^-31 relative, one rounding per element:
 * the 3x3 part <= 0.51 LSB, the translation -A^-1 t <= 0.5 + 3 |t| |A^-1| 2^-15 LSB
 * (|t|, |A^-1| largest magnitudes in real units; <= 1 LSB while |t| |A^-1| < 5000).
 * (Larger elements of A are first rounded to 19 significant bits.)
 * General m: the same with 4x4 cofactors and the determinant rounded to 2^-37 of its
 * scale: <= 1 + 0.5 * |m| * |m^-1|^2 LSB (infinity norms, in real units).
 * Results beyond the fx32 range saturate. */
int fx_mat4_inverse(fx_mat4 *out, const fx_mat4 *m);
/* The inverse transpose of the upper 3x3 of m (the normal matrix), placed in a 4x4 with
 * zero translation. Returns 0 if singular. */
int fx_mat4_normal_matrix(fx_mat4 *out, const fx_mat4 *m);

/* Builders: each writes a whole matrix. */
void fx_mat4_scale(fx_mat4 *out, fx32 x, fx32 y, fx32 z);
void fx_mat4_translate(fx_mat4 *out, fx32 x, fx32 y, fx32 z);
void fx_mat4_rotate_x(fx_mat4 *out, fx32 radians);   /* GL: y toward z */
void fx_mat4_rotate_y(fx_mat4 *out, fx32 radians);   /* GL: z toward x */
void fx_mat4_rotate_z(fx_mat4 *out, fx32 radians);   /* GL: x toward y */
/* glRotate: counter-clockwise about axis (normalised inside; a zero axis gives identity). */
void fx_mat4_rotate(fx_mat4 *out, fx32 radians, fx_vec3 axis);
void fx_mat4_frustum(fx_mat4 *out, fx32 l, fx32 r, fx32 b, fx32 t, fx32 n, fx32 f);
/* gluPerspective: f = 1/tan(fovy/2); x scale f/aspect, z maps -n..-f to -1..1, w = -z. */
void fx_mat4_perspective(fx_mat4 *out, fx32 fovy_radians, fx32 aspect, fx32 n, fx32 f);
void fx_mat4_ortho(fx_mat4 *out, fx32 l, fx32 r, fx32 b, fx32 t, fx32 n, fx32 f);
/* gluLookAt / glm::lookAtRH: eye at the origin looking down -z, up toward +y. */
void fx_mat4_look_at(fx_mat4 *out, fx_vec3 eye, fx_vec3 center, fx_vec3 up);
/* Seed section 3.6, literally: rows 0..2 are the left, up and facing vectors, column 3
 * is the position. (For an orthonormal basis this is R^T with the position added after;
 * fx_mat4_basis is the placement matrix whose COLUMNS are the vectors.) */
void fx_mat4_object(fx_mat4 *out, fx_vec3 left, fx_vec3 up, fx_vec3 facing, fx_vec3 position);
/* Columns 0..2 = x_axis, y_axis, z_axis, column 3 = position: maps local to world. */
void fx_mat4_basis(fx_mat4 *out, fx_vec3 x_axis, fx_vec3 y_axis, fx_vec3 z_axis, fx_vec3 position);
/* Seed section 3.7: out = projection * view * model. */
void fx_mat4_mvp(fx_mat4 *out, const fx_mat4 *projection, const fx_mat4 *view, const fx_mat4 *model);

/* The seed's printed forms (see the convention note above). */
void fx_mat4_rotate_x_seed(fx_mat4 *out, fx32 radians);
void fx_mat4_rotate_y_seed(fx_mat4 *out, fx32 radians);
void fx_mat4_rotate_z_seed(fx_mat4 *out, fx32 radians);
void fx_mat4_ortho_seed(fx_mat4 *out, fx32 l, fx32 r, fx32 b, fx32 t, fx32 n, fx32 f);

/* Seed section 3.5.3: clip -> NDC, (x/w, y/w, z/w), each <= 0.5 LSB (fx_div), saturating.
 * Call it only after clipping (w > 0); w == 0 saturates. */
fx_vec3 fx_perspective_divide(fx_vec4 clip);

/* The viewport: a rectangle of the framebuffer in pixels. */
typedef struct { int32_t x, y, width, height; } fx_viewport;

/* NDC -> window coordinates as fx32, framebuffer-style with y DOWN:
 *   x_win = vp.x + (ndc.x + 1) * width / 2      (ndc.x = -1 is the left edge of column vp.x)
 *   y_win = vp.y + (1 - ndc.y) * height / 2     (ndc.y = +1 is the TOP edge of row vp.y)
 *   z_win = (ndc.z + 1) / 2                     (in [0, 1] for NDC z in [-1, 1])
 * Pixel (i, j) has its centre at (i + 0.5, j + 0.5). This is GL's viewport transform
 * with y mirrored (GL counts rows from the bottom). Each component <= 0.5 LSB, saturating. */
fx_vec3 fx_viewport_apply(const fx_viewport *vp, fx_vec3 ndc);

#ifdef __cplusplus
}
#endif

#endif
