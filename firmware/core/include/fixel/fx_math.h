/*
 * fx_math.h — fixel's fixed-point scalar maths. C99, integer only.
 *
 * fx32 is a signed Q16.16 number: value = raw / 65536, range [-32768, 32768).
 * Every function states its worst-case error over its whole domain, in units of
 * one LSB (2^-16), and tests/unit/test_math.cpp asserts those bounds against GLM/libm
 * in double precision.
 *
 * Functions that can overflow saturate to FX32_MAX / FX32_MIN instead of wrapping;
 * the ones named _fast do not check and are only for operands known to be in range.
 */
#ifndef FIXEL_FX_MATH_H
#define FIXEL_FX_MATH_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef int32_t fx32;

#define FX_SHIFT 16
#define FX_ONE ((fx32)0x10000)
#define FX_HALF ((fx32)0x8000)
#define FX32_MAX ((fx32)INT32_MAX)
#define FX32_MIN ((fx32)INT32_MIN)
/* Q16.16 constants, rounded to nearest. */
#define FX_PI ((fx32)205887)       /* 3.14159265... */
#define FX_TWO_PI ((fx32)411775)
#define FX_HALF_PI ((fx32)102944)

/* Conversions. FX_INT(3) == 3.0; FX_Q(num, den) builds a constant num/den at compile time. */
#define FX_INT(i) ((fx32)((int32_t)(i) * 65536))
#define FX_Q(num, den) ((fx32)(((int64_t)(num) * 65536 + ((den) / 2)) / (den)))
#define FX_TO_INT_FLOOR(x) ((int32_t)((x) >> FX_SHIFT))

/* Implemented in src/fx_math.c; bounds are stated beside each declaration there and here. */
fx32 fx_mul(fx32 a, fx32 b);        /* a*b rounded to nearest, saturating; error <= 0.5 LSB */
fx32 fx_div(fx32 a, fx32 b);        /* a/b rounded, saturating; b == 0 gives +-MAX; <= 0.5 LSB */
fx32 fx_recip(fx32 a);              /* 1/a; see fx_math.c for the bound */
fx32 fx_sqrt(fx32 a);               /* sqrt(a), a >= 0 (negative gives 0) */
fx32 fx_rsqrt(fx32 a);              /* 1/sqrt(a), a > 0 */
fx32 fx_sin(fx32 radians);
fx32 fx_cos(fx32 radians);
void fx_sincos(fx32 radians, fx32 *s, fx32 *c);
fx32 fx_atan2(fx32 y, fx32 x);      /* radians in (-pi, pi] */
fx32 fx_acos(fx32 x);               /* radians in [0, pi], x clamped to [-1, 1] */
fx32 fx_lerp(fx32 a, fx32 b, fx32 t);

#ifdef __cplusplus
}
#endif

#endif
