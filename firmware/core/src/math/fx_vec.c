/*
 * fx_vec.c — fx_vec2/3/4 arithmetic. Sums of products are formed exactly (fx_acc) and
 * rounded once; lengths and normalisation go through exact integer square roots.
 */
#include "fixel/fx_vec.h"

#include "fx_math_internal.h"

static fx32 dot_n(const fx32 *a, const fx32 *b, int n)
{
    fx_acc acc = {0, 0};
    int i;
    for (i = 0; i < n; i++)
        fx_acc_add(&acc, fx_mul64(a[i], b[i]));
    return fx_acc_round(&acc);
}

/* sqrt of the sum of squares, saturating: any sum >= 2^62 means a length >= 2^31 raw. */
static fx32 length_n(const fx32 *v, int n)
{
    uint64_t sum = 0;
    int i;
    for (i = 0; i < n; i++) {
        sum += (uint64_t)fx_mul64(v[i], v[i]);
        if (sum >= ((uint64_t)1 << 62))
            return FX32_MAX;
    }
    return fx_sat64((int64_t)fx__isqrt64_round(sum));
}

static void normalize_n(const fx32 *v, fx32 *out, int n)
{
    int64_t w[4];
    int i;
    for (i = 0; i < n; i++)
        w[i] = v[i];
    fx__normalize_n(w, n, out, 16);
}

static fx32 cross_term(fx32 a, fx32 b, fx32 c, fx32 d)   /* a*b - c*d */
{
    fx_acc acc = {0, 0};
    fx_acc_add(&acc, fx_mul64(a, b));
    fx_acc_add(&acc, -fx_mul64(c, d));
    return fx_acc_round(&acc);
}

fx_vec2 fx_vec2_add(fx_vec2 a, fx_vec2 b) { return fx_vec2_make(fx_add(a.x, b.x), fx_add(a.y, b.y)); }
fx_vec2 fx_vec2_sub(fx_vec2 a, fx_vec2 b) { return fx_vec2_make(fx_sub(a.x, b.x), fx_sub(a.y, b.y)); }
fx_vec2 fx_vec2_scale(fx_vec2 v, fx32 s) { return fx_vec2_make(fx_mul(v.x, s), fx_mul(v.y, s)); }

fx32 fx_vec2_dot(fx_vec2 a, fx_vec2 b)
{
    fx32 pa[2] = {a.x, a.y}, pb[2] = {b.x, b.y};
    return dot_n(pa, pb, 2);
}

fx32 fx_vec2_cross(fx_vec2 a, fx_vec2 b)
{
    return cross_term(a.x, b.y, a.y, b.x);
}

fx32 fx_vec2_length(fx_vec2 v)
{
    fx32 p[2] = {v.x, v.y};
    return length_n(p, 2);
}

fx_vec2 fx_vec2_normalize(fx_vec2 v)
{
    fx32 p[2] = {v.x, v.y}, o[2];
    normalize_n(p, o, 2);
    return fx_vec2_make(o[0], o[1]);
}

fx_vec3 fx_vec3_add(fx_vec3 a, fx_vec3 b)
{
    return fx_vec3_make(fx_add(a.x, b.x), fx_add(a.y, b.y), fx_add(a.z, b.z));
}

fx_vec3 fx_vec3_sub(fx_vec3 a, fx_vec3 b)
{
    return fx_vec3_make(fx_sub(a.x, b.x), fx_sub(a.y, b.y), fx_sub(a.z, b.z));
}

fx_vec3 fx_vec3_scale(fx_vec3 v, fx32 s)
{
    return fx_vec3_make(fx_mul(v.x, s), fx_mul(v.y, s), fx_mul(v.z, s));
}

fx_vec3 fx_vec3_neg(fx_vec3 v)
{
    return fx_vec3_make(fx_sub(0, v.x), fx_sub(0, v.y), fx_sub(0, v.z));
}

fx32 fx_vec3_dot(fx_vec3 a, fx_vec3 b)
{
    fx32 pa[3] = {a.x, a.y, a.z}, pb[3] = {b.x, b.y, b.z};
    return dot_n(pa, pb, 3);
}

fx_vec3 fx_vec3_cross(fx_vec3 a, fx_vec3 b)
{
    return fx_vec3_make(cross_term(a.y, b.z, a.z, b.y), cross_term(a.z, b.x, a.x, b.z),
                        cross_term(a.x, b.y, a.y, b.x));
}

fx32 fx_vec3_length(fx_vec3 v)
{
    fx32 p[3] = {v.x, v.y, v.z};
    return length_n(p, 3);
}

fx_vec3 fx_vec3_normalize(fx_vec3 v)
{
    fx32 p[3] = {v.x, v.y, v.z}, o[3];
    normalize_n(p, o, 3);
    return fx_vec3_make(o[0], o[1], o[2]);
}

fx_vec3 fx_vec3_lerp(fx_vec3 a, fx_vec3 b, fx32 t)
{
    return fx_vec3_make(fx_lerp(a.x, b.x, t), fx_lerp(a.y, b.y, t), fx_lerp(a.z, b.z, t));
}

fx_vec4 fx_vec4_add(fx_vec4 a, fx_vec4 b)
{
    return fx_vec4_make(fx_add(a.x, b.x), fx_add(a.y, b.y), fx_add(a.z, b.z), fx_add(a.w, b.w));
}

fx_vec4 fx_vec4_sub(fx_vec4 a, fx_vec4 b)
{
    return fx_vec4_make(fx_sub(a.x, b.x), fx_sub(a.y, b.y), fx_sub(a.z, b.z), fx_sub(a.w, b.w));
}

fx_vec4 fx_vec4_scale(fx_vec4 v, fx32 s)
{
    return fx_vec4_make(fx_mul(v.x, s), fx_mul(v.y, s), fx_mul(v.z, s), fx_mul(v.w, s));
}

fx32 fx_vec4_dot(fx_vec4 a, fx_vec4 b)
{
    fx32 pa[4] = {a.x, a.y, a.z, a.w}, pb[4] = {b.x, b.y, b.z, b.w};
    return dot_n(pa, pb, 4);
}

fx32 fx_vec4_length(fx_vec4 v)
{
    fx32 p[4] = {v.x, v.y, v.z, v.w};
    return length_n(p, 4);
}

fx_vec4 fx_vec4_normalize(fx_vec4 v)
{
    fx32 p[4] = {v.x, v.y, v.z, v.w}, o[4];
    normalize_n(p, o, 4);
    return fx_vec4_make(o[0], o[1], o[2], o[3]);
}

fx_vec4 fx_vec4_lerp(fx_vec4 a, fx_vec4 b, fx32 t)
{
    return fx_vec4_make(fx_lerp(a.x, b.x, t), fx_lerp(a.y, b.y, t), fx_lerp(a.z, b.z, t),
                        fx_lerp(a.w, b.w, t));
}
