/*
 * fx_quat.c — quaternions (GLM conventions). Rotations and interpolation work on the
 * input normalised to Q30 first, so a Q16 quaternion that is not quite unit still gives
 * an exact rotation (the rotation of its direction) and results round once to Q16.
 */
#include "fixel/fx_quat.h"

#include "fx_math_internal.h"

#define AT(mat, r, c) ((mat)->m[(c) * 4 + (r)])
#define Q30_ONE ((int64_t)1 << 30)

static fx_quat quat_make(fx32 x, fx32 y, fx32 z, fx32 w)
{
    fx_quat q;
    q.x = x, q.y = y, q.z = z, q.w = w;
    return q;
}

static fx32 q30_to_fx(int64_t v)
{
    return fx_sat64((v + (1 << 13)) >> 14);
}

/* q / |q| in Q30 as {x, y, z, w}; returns 0 for a zero quaternion. */
static int unit_q30(fx_quat q, int32_t u[4])
{
    int64_t v[4];
    v[0] = q.x;
    v[1] = q.y;
    v[2] = q.z;
    v[3] = q.w;
    return fx__normalize_n(v, 4, u, 30);
}

fx_quat fx_quat_identity(void)
{
    return quat_make(0, 0, 0, FX_ONE);
}

fx_quat fx_quat_from_axis_angle(fx_vec3 axis, fx32 radians)
{
    int64_t v[3];
    int32_t a[3], s, c;
    v[0] = axis.x;
    v[1] = axis.y;
    v[2] = axis.z;
    if (!fx__normalize_n(v, 3, a, 30))
        return fx_quat_identity();
    fx__sincos_phase(fx__half_angle_phase(radians), &s, &c);
    return quat_make(fx_sat64(((int64_t)a[0] * s + ((int64_t)1 << 43)) >> 44),
                     fx_sat64(((int64_t)a[1] * s + ((int64_t)1 << 43)) >> 44),
                     fx_sat64(((int64_t)a[2] * s + ((int64_t)1 << 43)) >> 44), q30_to_fx(c));
}

static fx32 sum4(int64_t p0, int64_t p1, int64_t p2, int64_t p3)
{
    fx_acc acc = {0, 0};
    fx_acc_add(&acc, p0);
    fx_acc_add(&acc, p1);
    fx_acc_add(&acc, p2);
    fx_acc_add(&acc, p3);
    return fx_acc_round(&acc);
}

fx_quat fx_quat_mul(fx_quat a, fx_quat b)
{
    return quat_make(
        sum4(fx_mul64(a.w, b.x), fx_mul64(a.x, b.w), fx_mul64(a.y, b.z), -fx_mul64(a.z, b.y)),
        sum4(fx_mul64(a.w, b.y), fx_mul64(a.y, b.w), fx_mul64(a.z, b.x), -fx_mul64(a.x, b.z)),
        sum4(fx_mul64(a.w, b.z), fx_mul64(a.z, b.w), fx_mul64(a.x, b.y), -fx_mul64(a.y, b.x)),
        sum4(fx_mul64(a.w, b.w), -fx_mul64(a.x, b.x), -fx_mul64(a.y, b.y), -fx_mul64(a.z, b.z)));
}

fx_quat fx_quat_normalize(fx_quat q)
{
    int64_t v[4];
    int32_t o[4];
    v[0] = q.x;
    v[1] = q.y;
    v[2] = q.z;
    v[3] = q.w;
    fx__normalize_n(v, 4, o, 16);
    return quat_make(o[0], o[1], o[2], o[3]);
}

fx_quat fx_quat_conjugate(fx_quat q)
{
    return quat_make(fx_sub(0, q.x), fx_sub(0, q.y), fx_sub(0, q.z), q.w);
}

fx32 fx_quat_dot(fx_quat a, fx_quat b)
{
    return sum4(fx_mul64(a.x, b.x), fx_mul64(a.y, b.y), fx_mul64(a.z, b.z), fx_mul64(a.w, b.w));
}

/* The rotation matrix of the unit quaternion u (Q30) in Q30, r[row][col]. */
static void rot_q30(const int32_t u[4], int64_t r[3][3])
{
    int64_t x = u[0], y = u[1], z = u[2], w = u[3];
    const int64_t h = (int64_t)1 << 28;   /* rounding for the >> 29 (2ab in Q30) */
    int64_t xx = (x * x + h) >> 29, yy = (y * y + h) >> 29, zz = (z * z + h) >> 29;
    int64_t xy = (x * y + h) >> 29, xz = (x * z + h) >> 29, yz = (y * z + h) >> 29;
    int64_t wx = (w * x + h) >> 29, wy = (w * y + h) >> 29, wz = (w * z + h) >> 29;
    r[0][0] = Q30_ONE - yy - zz;
    r[1][0] = xy + wz;
    r[2][0] = xz - wy;
    r[0][1] = xy - wz;
    r[1][1] = Q30_ONE - xx - zz;
    r[2][1] = yz + wx;
    r[0][2] = xz + wy;
    r[1][2] = yz - wx;
    r[2][2] = Q30_ONE - xx - yy;
}

fx_vec3 fx_quat_rotate_vec3(fx_quat q, fx_vec3 v)
{
    int32_t u[4];
    int64_t r[3][3], in[3];
    fx32 o[3];
    int i;
    if (!unit_q30(q, u))
        return v;
    rot_q30(u, r);
    in[0] = v.x;
    in[1] = v.y;
    in[2] = v.z;
    for (i = 0; i < 3; i++) {
        /* |r| <= 2^30 (+ rounding) and |v| <= 2^31: three products stay below 2^63 */
        int64_t s = r[i][0] * in[0] + r[i][1] * in[1] + r[i][2] * in[2];
        o[i] = fx_sat64((s + ((int64_t)1 << 29)) >> 30);
    }
    return fx_vec3_make(o[0], o[1], o[2]);
}

void fx_quat_to_mat4(fx_mat4 *out, fx_quat q)
{
    int32_t u[4];
    int64_t r[3][3];
    int i, j;
    fx_mat4_identity(out);
    if (!unit_q30(q, u))
        return;
    rot_q30(u, r);
    for (i = 0; i < 3; i++)
        for (j = 0; j < 3; j++)
            AT(out, i, j) = q30_to_fx(r[i][j]);
}

/* Unit a, b in Q30, b flipped onto a's hemisphere; returns cos of the angle in Q30. */
static int64_t prepare(fx_quat a, fx_quat b, int32_t ua[4], int32_t ub[4])
{
    int64_t d = 0;
    int i;
    if (!unit_q30(a, ua)) {
        ua[0] = ua[1] = ua[2] = 0;
        ua[3] = (int32_t)Q30_ONE;
    }
    if (!unit_q30(b, ub)) {
        ub[0] = ub[1] = ub[2] = 0;
        ub[3] = (int32_t)Q30_ONE;
    }
    for (i = 0; i < 4; i++)
        d += ((int64_t)ua[i] * ub[i]) >> 2;   /* Q58, no overflow for 4 terms */
    if (d < 0) {
        for (i = 0; i < 4; i++)
            ub[i] = -ub[i];
        d = -d;
    }
    return (d + (1 << 27)) >> 28;
}

static fx_quat nlerp_q30(const int32_t ua[4], const int32_t ub[4], fx32 t)
{
    int64_t v[4];
    int32_t o[4];
    int i;
    for (i = 0; i < 4; i++)
        v[i] = (int64_t)ua[i] * 65536 + ((int64_t)ub[i] - ua[i]) * t;   /* Q46 */
    if (!fx__normalize_n(v, 4, o, 16))
        return fx_quat_identity();
    return quat_make(o[0], o[1], o[2], o[3]);
}

fx_quat fx_quat_nlerp(fx_quat a, fx_quat b, fx32 t)
{
    int32_t ua[4], ub[4];
    prepare(a, b, ua, ub);
    return nlerp_q30(ua, ub, t);
}

fx_quat fx_quat_slerp(fx_quat a, fx_quat b, fx32 t)
{
    int32_t ua[4], ub[4], s, c, s0, s1;
    int64_t cosq = prepare(a, b, ua, ub), theta, ka, kb;
    fx32 o[4];
    int i;
    /* Below about 2^-8 rad nlerp is within 2^-26 of slerp and better conditioned. */
    if (cosq > Q30_ONE - (1 << 13))
        return nlerp_q30(ua, ub, t);
    theta = (int64_t)fx__acos_q30_q29(cosq) * 2;   /* Q30, in (0, pi/2] */
    fx__sincos_q30((int32_t)theta, &s, &c);
    fx__sincos_q30((int32_t)((theta * (65536 - (int64_t)t)) >> 16), &s0, &c);
    fx__sincos_q30((int32_t)((theta * t) >> 16), &s1, &c);
    ka = fx__div64_round((int64_t)s0 * Q30_ONE, s);   /* Q30 weights */
    kb = fx__div64_round((int64_t)s1 * Q30_ONE, s);
    for (i = 0; i < 4; i++)
        o[i] = fx_sat64((ka * ua[i] + kb * ub[i] + ((int64_t)1 << 43)) >> 44);
    return quat_make(o[0], o[1], o[2], o[3]);
}
