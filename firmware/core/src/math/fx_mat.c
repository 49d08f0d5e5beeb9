/*
 * fx_mat.c — 4x4 matrix arithmetic and inversion (column-major, column vectors).
 * Sums of products are exact (fx_acc) and rounded once.
 */
#include <string.h>

#include "fixel/fx_mat.h"

#include "fx_math_internal.h"

#define AT(mat, r, c) ((mat)->m[(c) * 4 + (r)])

void fx_mat4_identity(fx_mat4 *out)
{
    memset(out, 0, sizeof *out);
    out->m[0] = out->m[5] = out->m[10] = out->m[15] = FX_ONE;
}

void fx_mat4_mul(fx_mat4 *out, const fx_mat4 *a, const fx_mat4 *b)
{
    fx_mat4 t;
    int r, c, k;
    for (c = 0; c < 4; c++) {
        for (r = 0; r < 4; r++) {
            fx_acc acc = {0, 0};
            for (k = 0; k < 4; k++)
                fx_acc_add(&acc, fx_mul64(AT(a, r, k), AT(b, k, c)));
            AT(&t, r, c) = fx_acc_round(&acc);
        }
    }
    *out = t;
}

fx_vec4 fx_mat4_mul_vec4(const fx_mat4 *m, fx_vec4 v)
{
    fx32 in[4], o[4];
    int r, k;
    in[0] = v.x;
    in[1] = v.y;
    in[2] = v.z;
    in[3] = v.w;
    for (r = 0; r < 4; r++) {
        fx_acc acc = {0, 0};
        for (k = 0; k < 4; k++)
            fx_acc_add(&acc, fx_mul64(AT(m, r, k), in[k]));
        o[r] = fx_acc_round(&acc);
    }
    return fx_vec4_make(o[0], o[1], o[2], o[3]);
}

fx_vec4 fx_mat4_mul_vec4_fast(const fx_mat4 *m, fx_vec4 v)
{
    /* With m = mh 2^16 + ml and v = vh 2^16 + vl (ml, vl in [0, 2^16)), each row is
     *   sum(mh vh) 2^16 + sum(mh vl + ml vh) + sum(ml vl) / 2^16,
     * evaluated mod 2^32; the last sum keeps its low halves apart so the rounding is exact. */
    int32_t vh[4];
    uint32_t vl[4], o[4];
    int r, k;
    vh[0] = v.x >> 16; vl[0] = (uint32_t)v.x & 0xFFFFu;
    vh[1] = v.y >> 16; vl[1] = (uint32_t)v.y & 0xFFFFu;
    vh[2] = v.z >> 16; vl[2] = (uint32_t)v.z & 0xFFFFu;
    vh[3] = v.w >> 16; vl[3] = (uint32_t)v.w & 0xFFFFu;
    for (r = 0; r < 4; r++) {
        uint32_t hh = 0, mid = 0, low_hi = 0, low_lo = 0;
        for (k = 0; k < 4; k++) {
            fx32 e = AT(m, r, k);
            int32_t mh = e >> 16;
            uint32_t ml = (uint32_t)e & 0xFFFFu, ll = ml * vl[k];
            hh += (uint32_t)(mh * vh[k]);
            mid += (uint32_t)(mh * (int32_t)vl[k]) + (uint32_t)((int32_t)ml * vh[k]);
            low_hi += ll >> 16;
            low_lo += ll & 0xFFFFu;
        }
        o[r] = (hh << 16) + mid + low_hi + ((low_lo + 0x8000u) >> 16);
    }
    return fx_vec4_make((fx32)o[0], (fx32)o[1], (fx32)o[2], (fx32)o[3]);
}

static fx_vec3 mul3(const fx_mat4 *m, fx_vec3 v, int with_translation)
{
    fx32 o[3];
    int r;
    for (r = 0; r < 3; r++) {
        fx_acc acc = {0, 0};
        fx_acc_add(&acc, fx_mul64(AT(m, r, 0), v.x));
        fx_acc_add(&acc, fx_mul64(AT(m, r, 1), v.y));
        fx_acc_add(&acc, fx_mul64(AT(m, r, 2), v.z));
        if (with_translation)
            fx_acc_add(&acc, (int64_t)AT(m, r, 3) * FX_ONE);
        o[r] = fx_acc_round(&acc);
    }
    return fx_vec3_make(o[0], o[1], o[2]);
}

fx_vec3 fx_mat4_mul_point3(const fx_mat4 *m, fx_vec3 p) { return mul3(m, p, 1); }
fx_vec3 fx_mat4_mul_dir3(const fx_mat4 *m, fx_vec3 d) { return mul3(m, d, 0); }

void fx_mat4_transpose(fx_mat4 *out, const fx_mat4 *m)
{
    fx_mat4 t;
    int r, c;
    for (c = 0; c < 4; c++)
        for (r = 0; r < 4; r++)
            AT(&t, r, c) = AT(m, c, r);
    *out = t;
}

/* ---- inversion ------------------------------------------------------------------------ */

static int floor_log2(uint32_t u)   /* u != 0 */
{
    int n = 0;
    while (u >>= 1)
        n++;
    return n;
}

/* The power-of-two exponent p that brings max |element| into [2^18, 2^19). */
static int scale_exponent(uint32_t max_abs)
{
    return 18 - floor_log2(max_abs);
}

static int64_t scale_by(fx32 v, int p)
{
    if (p >= 0)
        return (int64_t)v * ((int64_t)1 << p);
    return ((int64_t)v + ((int64_t)1 << (-p - 1))) >> -p;
}

static uint32_t abs32(fx32 v)
{
    return v < 0 ? 0u - (uint32_t)v : (uint32_t)v;
}

/* Inverse of the upper 3x3 of m in Q32 (inv[r][c]). Exact adjugate and determinant of
 * the scaled integers; one rounding per element. Returns 0 if singular. */
static int inverse3_q32(const fx_mat4 *m, int64_t inv[3][3])
{
    int64_t a[3][3], cof[3][3], det;
    uint32_t mx = 0;
    int r, c, p;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            if (abs32(AT(m, r, c)) > mx)
                mx = abs32(AT(m, r, c));
    if (mx == 0)
        return 0;
    p = scale_exponent(mx);
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            a[r][c] = scale_by(AT(m, r, c), p);
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++) {
            int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
            /* cyclic indices give the signed cofactor directly */
            cof[r][c] = a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1];
        }
    }
    det = a[0][0] * cof[0][0] + a[0][1] * cof[0][1] + a[0][2] * cof[0][2];
    if (det == 0)
        return 0;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            inv[r][c] = fx__ratio_q32(cof[c][r], det, 16 + p);
    return 1;
}

/* -(inv * t) / 2^32 for inv in Q32 (|inv| <= 2^47) and t in Q16, exact then rounded.
 * inv = h * 2^16 + l: sum(inv t) = 2^16 * sum(h t) + sum(l t), and sum(h t) is split once
 * more at bit 16 so that nothing overflows. */
static fx32 neg_row_dot(const int64_t row[3], const fx32 t[3])
{
    int64_t hi = 0, lo = 0, s2 = 0;
    int c;
    for (c = 0; c < 3; c++) {
        int64_t h = row[c] >> 16, l = row[c] - h * 65536;   /* |h| <= 2^31, l < 2^16 */
        int64_t p = h * t[c];                                /* |p| <= 2^62 */
        int64_t ph = p >> 16;
        hi += ph;
        lo += p - ph * 65536;
        s2 += l * t[c];
    }
    /* sum / 2^32 = hi + (lo * 2^16 + s2) / 2^32 */
    return fx_sat64(-(hi + ((lo * 65536 + s2 + ((int64_t)1 << 31)) >> 32)));
}

static int inverse_affine(fx_mat4 *out, const fx_mat4 *m)
{
    int64_t inv[3][3];
    fx32 t[3];
    int r, c;
    if (!inverse3_q32(m, inv))
        return 0;
    t[0] = AT(m, 0, 3);
    t[1] = AT(m, 1, 3);
    t[2] = AT(m, 2, 3);
    fx_mat4_identity(out);
    for (r = 0; r < 3; r++) {
        for (c = 0; c < 3; c++)
            AT(out, r, c) = fx_q32_to_fx(inv[r][c]);
        AT(out, r, 3) = neg_row_dot(inv[r], t);
    }
    return 1;
}

/* Exact 3x3 minor of the 4x4 a without row sr and column sc (entries < 2^19). */
static int64_t minor3(int64_t a[4][4], int sr, int sc)
{
    int rs[3], cs[3], i, j = 0;
    for (i = 0; i < 4; i++)
        if (i != sr)
            rs[j++] = i;
    j = 0;
    for (i = 0; i < 4; i++)
        if (i != sc)
            cs[j++] = i;
    return a[rs[0]][cs[0]] * (a[rs[1]][cs[1]] * a[rs[2]][cs[2]] - a[rs[1]][cs[2]] * a[rs[2]][cs[1]])
         - a[rs[0]][cs[1]] * (a[rs[1]][cs[0]] * a[rs[2]][cs[2]] - a[rs[1]][cs[2]] * a[rs[2]][cs[0]])
         + a[rs[0]][cs[2]] * (a[rs[1]][cs[0]] * a[rs[2]][cs[1]] - a[rs[1]][cs[1]] * a[rs[2]][cs[0]]);
}

static int inverse_general(fx_mat4 *out, const fx_mat4 *m)
{
    int64_t a[4][4], cof[4][4], hi = 0, lo = 0, det;
    uint32_t mx = 0;
    int r, c, p;
    fx_mat4 t;
    for (r = 0; r < 4; r++)
        for (c = 0; c < 4; c++)
            if (abs32(AT(m, r, c)) > mx)
                mx = abs32(AT(m, r, c));
    if (mx == 0)
        return 0;
    p = scale_exponent(mx);
    for (r = 0; r < 4; r++)
        for (c = 0; c < 4; c++)
            a[r][c] = scale_by(AT(m, r, c), p);
    for (r = 0; r < 4; r++)
        for (c = 0; c < 4; c++)
            cof[r][c] = ((r + c) & 1) ? -minor3(a, r, c) : minor3(a, r, c);
    /* det / 2^22 rounded, from cofactors split at bit 22 so nothing overflows. */
    for (c = 0; c < 4; c++) {
        int64_t h = cof[0][c] >> 22, l = cof[0][c] - h * ((int64_t)1 << 22);
        hi += a[0][c] * h;
        lo += a[0][c] * l;
    }
    det = hi + ((lo + ((int64_t)1 << 21)) >> 22);
    if (det == 0)
        return 0;
    for (r = 0; r < 4; r++)
        for (c = 0; c < 4; c++)
            AT(&t, r, c) = fx_q32_to_fx(fx__ratio_q32(cof[c][r], det, 16 + p - 22));
    *out = t;
    return 1;
}

int fx_mat4_inverse(fx_mat4 *out, const fx_mat4 *m)
{
    fx_mat4 t;
    int ok;
    if (AT(m, 3, 0) == 0 && AT(m, 3, 1) == 0 && AT(m, 3, 2) == 0 && AT(m, 3, 3) == FX_ONE)
        ok = inverse_affine(&t, m);
    else
        ok = inverse_general(&t, m);
    if (!ok)
        fx_mat4_identity(&t);
    *out = t;
    return ok;
}

int fx_mat4_normal_matrix(fx_mat4 *out, const fx_mat4 *m)
{
    int64_t inv[3][3];
    int r, c;
    int ok = inverse3_q32(m, inv);
    fx_mat4_identity(out);
    if (!ok)
        return 0;
    for (r = 0; r < 3; r++)
        for (c = 0; c < 3; c++)
            AT(out, r, c) = fx_q32_to_fx(inv[c][r]);
    return 1;
}
