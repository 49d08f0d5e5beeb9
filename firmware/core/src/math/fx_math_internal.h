/*
 * fx_math_internal.h — helpers shared by the maths sources (not public API).
 *
 * Conventions: signed values are scaled with multiplication, never with a left shift
 * (a left shift of a negative number is undefined in C99); right shifts of negative
 * numbers are arithmetic (floor), as on every compiler fixel targets.
 */
#ifndef FIXEL_FX_MATH_INTERNAL_H
#define FIXEL_FX_MATH_INTERNAL_H

#include <stdint.h>

#include "fixel/fx_math.h"

/* Exact sum of up to four int64 products (each within +-2^62) without int64 overflow:
 * the sum is 4 * q + r, with every product split into floor(p / 4) and its low two bits
 * (the quarters of four products stay within +-2^62). Use as: fx_acc acc = {0, 0}. */
typedef struct fx_acc {
    int64_t q;
    uint32_t r;
} fx_acc;

static inline void fx_acc_add(fx_acc *a, int64_t p)
{
    a->q += p >> 2;
    a->r += (uint32_t)p & 3u;
}

/* The accumulated sum / 2^16, rounded to nearest (halves up), saturated to fx32:
 * floor((4q + r + 2^15) / 2^16) == floor((q + floor((r + 2^15) / 4)) / 2^14). */
static inline fx32 fx_acc_round(const fx_acc *a)
{
    return fx_sat64((a->q + (int64_t)((a->r + 0x8000u) >> 2)) >> 14);
}

/* num / den rounded to nearest (halves away from zero); den == 0 gives +-INT64_MAX. */
int64_t fx__div64_round(int64_t num, int64_t den);

/* For u != 0: *s = leading zeros of u; returns 2^62 / (u << *s) in Q30, to 2^-29. */
uint32_t fx__recip_q30(uint32_t u, int *s);

/* floor(sqrt(n)) and the rounded square root. */
uint64_t fx__isqrt64(uint64_t n);
uint64_t fx__isqrt64_round(uint64_t n);

/* sin and cos in Q30 of a phase in 2^-32 turns (error < 2^-29). */
void fx__sincos_phase(uint32_t phase, int32_t *s_q30, int32_t *c_q30);
/* An fx32 angle in radians as a phase in 2^-32 turns (mod one turn), error < 2 units. */
uint32_t fx__angle_phase(fx32 radians);
/* The phase of radians / 2 (not reduced mod pi first, so the sign of the half-angle
 * sine and cosine follows the angle itself, as glm::angleAxis). */
uint32_t fx__half_angle_phase(fx32 radians);
/* The same for an angle in Q30 radians, |angle| < 2 rad. */
void fx__sincos_q30(int32_t angle_q30, int32_t *s_q30, int32_t *c_q30);
/* atan2(y, x) in Q29 radians, in [-pi, pi]; any int64 inputs within +-2^62. (0,0) gives 0. */
int32_t fx__atan2_q29(int64_t y, int64_t x);
/* acos of a Q30 cosine (clamped to [-1, 1]) in Q29 radians. */
int32_t fx__acos_q30_q29(int64_t c_q30);

/* Normalises the n-vector v (int64 components within +-2^62) to unit length with
 * frac_bits fractional bits (16 or 30) in out. A zero vector gives zeros; returns 0 then. */
int fx__normalize_n(const int64_t *v, int n, int32_t *out, int frac_bits);

/* N / D * 2^(E + 32), i.e. the real number N/D*2^E in Q32, clamped to +-2^47. D != 0. */
int64_t fx__ratio_q32(int64_t n, int64_t d, int e);

/* A Q32 value rounded to fx32 (Q16), saturating. */
static inline fx32 fx_q32_to_fx(int64_t v)
{
    return fx_sat64((v + 0x8000) >> 16);
}

#endif
