/*
 * fx_quat.h — unit quaternions for rotations, GLM's conventions: q = (x, y, z, w) with w
 * the scalar part; q1 * q2 applies q2 first; rotating v is q v q*.
 *
 * ERRORS (vs GLM (IEEE binary64) on the same fx32 inputs, per component; asserted by
 * tests/unit/test_transform.cpp):
 *   from_axis_angle <= 0.51 LSB; mul, dot, conjugate <= 0.5 LSB; normalize <= 0.51 LSB;
 *   rotate_vec3 <= 0.5 LSB + |v| * 2^-26 (|v| in raw LSB; i.e. <= 1.5 LSB for |v| < 1024.0),
 *   to_mat4 <= 0.51 LSB, both for the rotation of q's direction (q is normalised inside);
 *   nlerp <= 0.51 LSB; slerp <= 1 LSB (against glm::slerp of the normalised inputs).
 */
#ifndef FIXEL_FX_QUAT_H
#define FIXEL_FX_QUAT_H

#include "fixel/fx_mat.h"
#include "fixel/fx_math.h"
#include "fixel/fx_vec.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct { fx32 x, y, z, w; } fx_quat;

fx_quat fx_quat_identity(void);
/* Rotation by radians counter-clockwise about axis (normalised inside; zero axis: identity). */
fx_quat fx_quat_from_axis_angle(fx_vec3 axis, fx32 radians);
fx_quat fx_quat_mul(fx_quat a, fx_quat b);   /* Hamilton product a * b */
fx_quat fx_quat_normalize(fx_quat q);        /* zero stays zero */
fx_quat fx_quat_conjugate(fx_quat q);
fx32 fx_quat_dot(fx_quat a, fx_quat b);
fx_vec3 fx_quat_rotate_vec3(fx_quat q, fx_vec3 v);   /* q v q^-1 for unit q */
void fx_quat_to_mat4(fx_mat4 *out, fx_quat q);        /* glm::mat4_cast, unit q */
/* Spherical interpolation along the shorter arc (b is negated when a.b < 0), as glm::slerp;
 * t in [0, 1]. Falls back to nlerp below a small angle. */
fx_quat fx_quat_slerp(fx_quat a, fx_quat b, fx32 t);
/* Normalised linear interpolation along the shorter arc. */
fx_quat fx_quat_nlerp(fx_quat a, fx_quat b, fx32 t);

#ifdef __cplusplus
}
#endif

#endif
