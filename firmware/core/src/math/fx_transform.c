/*
 * fx_transform.c — the transforms of the seed's section 3 as matrix builders, plus the
 * perspective divide and the viewport. Conventions: see fx_mat.h (GL / GLM).
 */
#include <string.h>

#include "fixel/fx_mat.h"

#include "fx_math_internal.h"

#define AT(mat, r, c) ((mat)->m[(c) * 4 + (r)])

static void zero(fx_mat4 *out)
{
    memset(out, 0, sizeof *out);
}

void fx_mat4_scale(fx_mat4 *out, fx32 x, fx32 y, fx32 z)
{
    zero(out);
    AT(out, 0, 0) = x;
    AT(out, 1, 1) = y;
    AT(out, 2, 2) = z;
    AT(out, 3, 3) = FX_ONE;
}

void fx_mat4_translate(fx_mat4 *out, fx32 x, fx32 y, fx32 z)
{
    fx_mat4_identity(out);
    AT(out, 0, 3) = x;
    AT(out, 1, 3) = y;
    AT(out, 2, 3) = z;
}

/* Writes the rotation in the plane of axes i, j (i toward j for a positive angle). */
static void plane_rotation(fx_mat4 *out, fx32 radians, int i, int j)
{
    fx32 s, c;
    fx_sincos(radians, &s, &c);
    fx_mat4_identity(out);
    AT(out, i, i) = c;
    AT(out, j, j) = c;
    AT(out, j, i) = s;
    AT(out, i, j) = -s;
}

void fx_mat4_rotate_x(fx_mat4 *out, fx32 radians) { plane_rotation(out, radians, 1, 2); }
void fx_mat4_rotate_y(fx_mat4 *out, fx32 radians) { plane_rotation(out, radians, 2, 0); }
void fx_mat4_rotate_z(fx_mat4 *out, fx32 radians) { plane_rotation(out, radians, 0, 1); }

/* The seed prints x and z as transposes of GL's (clockwise); its y matches GL's. */
void fx_mat4_rotate_x_seed(fx_mat4 *out, fx32 radians) { plane_rotation(out, radians, 2, 1); }
void fx_mat4_rotate_y_seed(fx_mat4 *out, fx32 radians) { plane_rotation(out, radians, 2, 0); }
void fx_mat4_rotate_z_seed(fx_mat4 *out, fx32 radians) { plane_rotation(out, radians, 1, 0); }

void fx_mat4_rotate(fx_mat4 *out, fx32 radians, fx_vec3 axis)
{
    int64_t v[3];
    int32_t a[3], s, c;
    int64_t omc;
    int r, k;
    v[0] = axis.x;
    v[1] = axis.y;
    v[2] = axis.z;
    fx_mat4_identity(out);
    if (!fx__normalize_n(v, 3, a, 30))
        return;
    fx__sincos_phase(fx__angle_phase(radians), &s, &c);
    omc = ((int64_t)1 << 30) - c;   /* 1 - cos, Q30 */
    for (r = 0; r < 3; r++) {
        for (k = 0; k < 3; k++) {
            /* a_r a_k (1 - c) + (r == k ? c : +-a_other s), all in Q60 */
            int64_t e = (((int64_t)a[r] * a[k]) >> 30) * omc;
            if (r == k) {
                e += (int64_t)c * ((int64_t)1 << 30);
            } else {
                int o = 3 - r - k;                       /* the third axis */
                int sign = ((k - r + 3) % 3 == 1) ? -1 : 1;   /* GL: (0,1) gets -z s */
                e += sign * ((int64_t)a[o] * s);
            }
            AT(out, r, k) = fx_sat64((e + ((int64_t)1 << 43)) >> 44);
        }
    }
}

/* 2 * n * f without overflow (|n * f| <= 2^62, so 2nf fits unless both are INT32_MIN). */
static int64_t two_nf(fx32 n, fx32 f)
{
    int64_t p = (int64_t)n * f;
    return p >= ((int64_t)1 << 62) ? INT64_MAX : p * 2;
}

void fx_mat4_frustum(fx_mat4 *out, fx32 l, fx32 r, fx32 b, fx32 t, fx32 n, fx32 f)
{
    int64_t w = (int64_t)r - l, h = (int64_t)t - b, d = (int64_t)f - n;
    zero(out);
    AT(out, 0, 0) = fx_sat64(fx__div64_round((int64_t)n * 2 * 65536, w));
    AT(out, 1, 1) = fx_sat64(fx__div64_round((int64_t)n * 2 * 65536, h));
    AT(out, 0, 2) = fx_sat64(fx__div64_round(((int64_t)r + l) * 65536, w));
    AT(out, 1, 2) = fx_sat64(fx__div64_round(((int64_t)t + b) * 65536, h));
    AT(out, 2, 2) = fx_sat64(fx__div64_round(-((int64_t)f + n) * 65536, d));
    AT(out, 2, 3) = fx_sat64(fx__div64_round(-two_nf(n, f), d));
    AT(out, 3, 2) = -FX_ONE;
}

void fx_mat4_perspective(fx_mat4 *out, fx32 fovy_radians, fx32 aspect, fx32 n, fx32 f)
{
    int32_t s, c;
    int64_t d = (int64_t)n - f;
    fx__sincos_phase(fx__half_angle_phase(fovy_radians), &s, &c);
    zero(out);
    /* f = cos/sin of fov/2: x scale f/aspect = c * 2^32 / (s * aspect) in Q16 */
    AT(out, 0, 0) = fx_sat64(fx__div64_round((int64_t)c * ((int64_t)1 << 32), (int64_t)s * aspect));
    AT(out, 1, 1) = fx_sat64(fx__div64_round((int64_t)c * 65536, s));
    AT(out, 2, 2) = fx_sat64(fx__div64_round(((int64_t)n + f) * 65536, d));
    AT(out, 2, 3) = fx_sat64(fx__div64_round(two_nf(n, f), d));
    AT(out, 3, 2) = -FX_ONE;
}

static void ortho_common(fx_mat4 *out, fx32 l, fx32 r, fx32 b, fx32 t, fx32 n, fx32 f, int zsign)
{
    int64_t w = (int64_t)r - l, h = (int64_t)t - b, d = (int64_t)f - n;
    const int64_t two = (int64_t)1 << 33;   /* 2.0 in Q16 times 2^16 */
    zero(out);
    AT(out, 0, 0) = fx_sat64(fx__div64_round(two, w));
    AT(out, 1, 1) = fx_sat64(fx__div64_round(two, h));
    AT(out, 2, 2) = fx_sat64(fx__div64_round(zsign * two, d));
    AT(out, 0, 3) = fx_sat64(fx__div64_round(-((int64_t)r + l) * 65536, w));
    AT(out, 1, 3) = fx_sat64(fx__div64_round(-((int64_t)t + b) * 65536, h));
    AT(out, 2, 3) = fx_sat64(fx__div64_round(-((int64_t)f + n) * 65536, d));
    AT(out, 3, 3) = FX_ONE;
}

void fx_mat4_ortho(fx_mat4 *out, fx32 l, fx32 r, fx32 b, fx32 t, fx32 n, fx32 f)
{
    ortho_common(out, l, r, b, t, n, f, -1);
}

void fx_mat4_ortho_seed(fx_mat4 *out, fx32 l, fx32 r, fx32 b, fx32 t, fx32 n, fx32 f)
{
    ortho_common(out, l, r, b, t, n, f, 1);
}

static fx32 q30_round(int64_t v)
{
    return fx_sat64((v + (1 << 13)) >> 14);
}

void fx_mat4_look_at(fx_mat4 *out, fx_vec3 eye, fx_vec3 center, fx_vec3 up)
{
    int64_t d[3], sc[3], ex[3];
    int32_t f[3], s[3], u[3];
    int64_t ts = 0, tu = 0, tf = 0;
    int i;
    d[0] = (int64_t)center.x - eye.x;
    d[1] = (int64_t)center.y - eye.y;
    d[2] = (int64_t)center.z - eye.z;
    fx__normalize_n(d, 3, f, 30);                     /* forward, Q30 */
    sc[0] = (int64_t)f[1] * up.z - (int64_t)f[2] * up.y;   /* f x up, Q46 */
    sc[1] = (int64_t)f[2] * up.x - (int64_t)f[0] * up.z;
    sc[2] = (int64_t)f[0] * up.y - (int64_t)f[1] * up.x;
    fx__normalize_n(sc, 3, s, 30);                    /* side, Q30 */
    u[0] = (int32_t)(((int64_t)s[1] * f[2] - (int64_t)s[2] * f[1] + (1 << 29)) >> 30);
    u[1] = (int32_t)(((int64_t)s[2] * f[0] - (int64_t)s[0] * f[2] + (1 << 29)) >> 30);
    u[2] = (int32_t)(((int64_t)s[0] * f[1] - (int64_t)s[1] * f[0] + (1 << 29)) >> 30);
    ex[0] = eye.x;
    ex[1] = eye.y;
    ex[2] = eye.z;
    fx_mat4_identity(out);
    for (i = 0; i < 3; i++) {
        AT(out, 0, i) = q30_round(s[i]);
        AT(out, 1, i) = q30_round(u[i]);
        AT(out, 2, i) = q30_round(-(int64_t)f[i]);
        ts += s[i] * ex[i];   /* Q46, |sum| < 3 * 2^61 */
        tu += u[i] * ex[i];
        tf += f[i] * ex[i];
    }
    AT(out, 0, 3) = fx_sat64((-ts + ((int64_t)1 << 29)) >> 30);
    AT(out, 1, 3) = fx_sat64((-tu + ((int64_t)1 << 29)) >> 30);
    AT(out, 2, 3) = fx_sat64((tf + ((int64_t)1 << 29)) >> 30);
}

void fx_mat4_object(fx_mat4 *out, fx_vec3 left, fx_vec3 up, fx_vec3 facing, fx_vec3 position)
{
    fx_mat4_identity(out);
    AT(out, 0, 0) = left.x;
    AT(out, 0, 1) = left.y;
    AT(out, 0, 2) = left.z;
    AT(out, 1, 0) = up.x;
    AT(out, 1, 1) = up.y;
    AT(out, 1, 2) = up.z;
    AT(out, 2, 0) = facing.x;
    AT(out, 2, 1) = facing.y;
    AT(out, 2, 2) = facing.z;
    AT(out, 0, 3) = position.x;
    AT(out, 1, 3) = position.y;
    AT(out, 2, 3) = position.z;
}

void fx_mat4_basis(fx_mat4 *out, fx_vec3 x_axis, fx_vec3 y_axis, fx_vec3 z_axis, fx_vec3 position)
{
    fx_mat4_object(out, x_axis, y_axis, z_axis, fx_vec3_make(0, 0, 0));
    fx_mat4_transpose(out, out);
    AT(out, 0, 3) = position.x;
    AT(out, 1, 3) = position.y;
    AT(out, 2, 3) = position.z;
}

void fx_mat4_mvp(fx_mat4 *out, const fx_mat4 *projection, const fx_mat4 *view, const fx_mat4 *model)
{
    fx_mat4 vm;
    fx_mat4_mul(&vm, view, model);
    fx_mat4_mul(out, projection, &vm);
}

fx_vec3 fx_perspective_divide(fx_vec4 clip)
{
    fx_recip_t rw;
    fx_recip_prepare(clip.w, &rw);
    return fx_vec3_make(fx_div_prepared(clip.x, &rw), fx_div_prepared(clip.y, &rw),
                        fx_div_prepared(clip.z, &rw));
}

fx_vec3 fx_viewport_apply(const fx_viewport *vp, fx_vec3 ndc)
{
    /* (ndc + 1) * size / 2 = ndc * size / 2 + size / 2, each part exact in int64 */
    int64_t px = (int64_t)ndc.x * vp->width, py = (int64_t)ndc.y * vp->height;
    int64_t x = (int64_t)vp->x * 65536 + (int64_t)vp->width * 32768 + ((px + 1) >> 1);
    int64_t y = (int64_t)vp->y * 65536 + (int64_t)vp->height * 32768 + ((-py + 1) >> 1);
    int64_t z = ((int64_t)ndc.z + 65536 + 1) >> 1;
    return fx_vec3_make(fx_sat64(x), fx_sat64(y), fx_sat64(z));
}
