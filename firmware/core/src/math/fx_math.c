/*
 * fx_math.c — scalar fixed-point maths: multiply, divide, roots, trigonometry.
 * The error bounds are stated in fx_math.h and asserted by tests/unit/test_math.cpp.
 */
#include "fixel/fx_math.h"

#include "fx_math_internal.h"
#include "math/fx_arith.h"

/* ---- multiply, divide ------------------------------------------------------------- */

#if FX_MUL_HALVES
/* The exact products' one shared copy (fixel/fx_math.h: fx_umul64 and fx_mul64 call them
 * where the code is built for size). */
FX_FLATTEN uint64_t fx__umul64_shared(uint32_t a, uint32_t b)
{
    return fx__umul64_halves(a, b);
}

int64_t fx__mul64_shared(int32_t a, int32_t b)
{
    return fx__mul64_halves(a, b); /* (at -Os its unsigned product is fx__umul64_shared's) */
}
#endif

fx32 fx_mul(fx32 a, fx32 b)
{
    return fx_sat64((fx_mul64(a, b) + 0x8000) >> FX_SHIFT);
}

int64_t fx__div64_round(int64_t num, int64_t den)
{
    uint64_t un = num < 0 ? 0u - (uint64_t)num : (uint64_t)num;
    uint64_t ud = den < 0 ? 0u - (uint64_t)den : (uint64_t)den;
    uint64_t q, r;
    int neg = (num < 0) != (den < 0);
    if (ud == 0)
        return num < 0 ? -INT64_MAX : INT64_MAX;
    q = fx__udiv64(un, ud, &r);
    if (r >= ud - r)   /* remainder >= half the divisor: round up */
        q++;
    if (q > (uint64_t)INT64_MAX)
        q = (uint64_t)INT64_MAX;
    return neg ? -(int64_t)q : (int64_t)q;
}

/* 2^15 / (midpoint of [0.5 + i/512, 0.5 + (i+1)/512)): a seed good to ~2^-9. */
static const uint16_t recip_seed[256] = {
    65408, 65154, 64902, 64652, 64404, 64158, 63913, 63671, 63430, 63191, 62954, 62719,
    62485, 62253, 62023, 61795, 61568, 61343, 61119, 60897, 60677, 60458, 60241, 60026,
    59812, 59599, 59388, 59179, 58971, 58764, 58559, 58356, 58153, 57952, 57753, 57555,
    57358, 57163, 56968, 56776, 56584, 56394, 56205, 56017, 55831, 55646, 55462, 55279,
    55098, 54917, 54738, 54560, 54383, 54207, 54033, 53859, 53687, 53516, 53346, 53177,
    53009, 52842, 52676, 52511, 52347, 52184, 52022, 51862, 51702, 51543, 51385, 51228,
    51072, 50917, 50763, 50610, 50458, 50306, 50156, 50007, 49858, 49710, 49563, 49417,
    49272, 49128, 48985, 48842, 48700, 48559, 48419, 48280, 48141, 48003, 47867, 47730,
    47595, 47460, 47326, 47193, 47061, 46929, 46798, 46668, 46539, 46410, 46282, 46155,
    46028, 45902, 45777, 45652, 45528, 45405, 45283, 45161, 45040, 44919, 44799, 44680,
    44561, 44443, 44326, 44209, 44093, 43977, 43862, 43748, 43634, 43521, 43408, 43296,
    43185, 43074, 42963, 42854, 42744, 42636, 42528, 42420, 42313, 42207, 42101, 41996,
    41891, 41786, 41683, 41579, 41476, 41374, 41272, 41171, 41070, 40970, 40870, 40771,
    40672, 40574, 40476, 40378, 40281, 40185, 40089, 39993, 39898, 39804, 39709, 39616,
    39522, 39429, 39337, 39245, 39153, 39062, 38971, 38881, 38791, 38702, 38613, 38524,
    38436, 38348, 38260, 38173, 38087, 38000, 37915, 37829, 37744, 37659, 37575, 37491,
    37407, 37324, 37241, 37159, 37077, 36995, 36914, 36833, 36752, 36672, 36592, 36512,
    36433, 36354, 36275, 36197, 36119, 36041, 35964, 35887, 35810, 35734, 35658, 35583,
    35507, 35432, 35358, 35283, 35209, 35136, 35062, 34989, 34916, 34844, 34771, 34700,
    34628, 34557, 34486, 34415, 34344, 34274, 34204, 34135, 34065, 33996, 33928, 33859,
    33791, 33723, 33655, 33588, 33521, 33454, 33387, 33321, 33255, 33189, 33124, 33059,
    32994, 32929, 32864, 32800,
};

/* Number of leading zero bits of a nonzero u (no CLZ instruction on Cortex-M0+). */
static int clz32(uint32_t u)
{
    int n = 0;
    if (!(u & 0xFFFF0000u)) { n += 16; u <<= 16; }
    if (!(u & 0xFF000000u)) { n += 8; u <<= 8; }
    if (!(u & 0xF0000000u)) { n += 4; u <<= 4; }
    if (!(u & 0xC0000000u)) { n += 2; u <<= 2; }
    if (!(u & 0x80000000u)) { n += 1; }
    return n;
}

/* floor(log2(u)) for u != 0. */
static int log2_64(uint64_t u)
{
    uint32_t hi = (uint32_t)(u >> 32);
    return hi ? 63 - clz32(hi) : 31 - clz32((uint32_t)u);
}

/* Multiplies v by 2^k (k > 0, exact) or divides it by 2^-k (floor). */
static int64_t shift_by(int64_t v, int k)
{
    /* the unsigned shift is the exact product here (callers keep the result in range)
     * and, unlike a multiply by 2^k, costs no library call on Cortex-M0+ */
    return k >= 0 ? (int64_t)((uint64_t)v << k) : v >> -k;
}

/* For u != 0: shifts u left by *s to m in [2^31, 2^32) and returns 2^62 / m in Q30
 * (a value in (2^30, 2^31]), relative error < 2^-29. Table seed, two Newton steps. */
uint32_t fx__recip_q30(uint32_t u, int *s)
{
    uint32_t m, r;
    int i;
    *s = clz32(u);
    m = u << *s;
    r = (uint32_t)recip_seed[(m >> 23) & 0xFF] << 15;
    for (i = 0; i < 2; i++) {
        uint64_t e = fx_umul64(m, r);                          /* m*r in Q62, ~1 */
        uint32_t d = (uint32_t)(((((uint64_t)1) << 63) - e) >> 31);   /* 2 - m*r, Q31 */
        r = (uint32_t)(fx_umul64(r, d) >> 31);
    }
    return r;
}

void fx_recip_prepare(fx32 b, fx_recip_t *rc)
{
    rc->ub = b < 0 ? 0u - (uint32_t)b : (uint32_t)b;
    rc->neg = b < 0;
    rc->s = 0;
    rc->r = rc->ub ? fx__recip_q30(rc->ub, &rc->s) : 0;
}

fx32 fx_div_prepared(fx32 a, const fx_recip_t *rc)
{
    uint32_t ua = a < 0 ? 0u - (uint32_t)a : (uint32_t)a, ub = rc->ub;
    int neg = (a < 0) != rc->neg;
    uint64_t q;
    int64_t rem;
    if (ub == 0)
        return a < 0 ? FX32_MIN : FX32_MAX;
    if (ua == 0)
        return 0;
    /* Estimate |a| * 2^16 / |b| = |a| * r * 2^(s - 46) (within a few units), then
     * correct it exactly against the remainder. */
    q = fx_umul64(ua, rc->r) >> (46 - rc->s);
    if (q > 0x80000010u)
        return neg ? FX32_MIN : FX32_MAX;
    rem = (int64_t)((uint64_t)ua << 16) - (int64_t)fx_umul64((uint32_t)q, ub);
    while (rem < 0) {
        q--;
        rem += ub;
    }
    while (rem >= (int64_t)ub) {
        q++;
        rem -= ub;
    }
    if ((uint64_t)rem * 2 >= ub)   /* round halves away from zero */
        q++;
    if (neg)
        return q > 0x80000000u ? FX32_MIN : (fx32)(0 - (int64_t)q);
    return q > 0x7FFFFFFFu ? FX32_MAX : (fx32)q;
}

fx32 fx_div(fx32 a, fx32 b)
{
    fx_recip_t rc;
    fx_recip_prepare(b, &rc);
    return fx_div_prepared(a, &rc);
}

fx32 fx_recip(fx32 a)
{
    return fx_div(FX_ONE, a);
}

/* ---- roots -------------------------------------------------------------------------- */

/* 2^15 / sqrt(midpoint of [i/64, (i+1)/64)), i = 16..63: a seed good to ~2^-6. */
static const uint16_t rsqrt_seed[48] = {
    64535, 62664, 60947, 59364, 57898, 56535, 55265, 54076, 52961, 51912, 50923, 49989,
    49104, 48265, 47467, 46707, 45983, 45292, 44630, 43997, 43390, 42808, 42248, 41710,
    41192, 40693, 40211, 39746, 39297, 38863, 38443, 38036, 37642, 37260, 36889, 36529,
    36179, 35840, 35509, 35188, 34875, 34571, 34274, 33985, 33703, 33427, 33159, 32897,
};

/* 1/sqrt(x) in Q30 for x = m32 / 2^32 in [1/4, 1): table seed, three Newton steps
 * (quadratic: 2^-6 -> 2^-11 -> 2^-22 -> arithmetic limit ~2^-29). */
static uint32_t rsqrt_q30(uint32_t m32)
{
    uint32_t y = (uint32_t)rsqrt_seed[(m32 >> 26) - 16] << 15;
    int i;
    for (i = 0; i < 3; i++) {
        uint32_t y2 = (uint32_t)(fx_umul64(y, y) >> 30);           /* y^2, Q30 (< 2^32) */
        uint32_t t = (uint32_t)(fx_umul64(m32, y2) >> 32);         /* x y^2, Q30 (~1) */
        y = (uint32_t)(fx_umul64(y, (3u << 30) - t) >> 31);        /* y (3 - x y^2) / 2 */
    }
    return y;
}

/* floor(sqrt(n)) without a divide: an inverse square root by table and three Newton
 * steps (multiplies only), then an exact integer correction of the last few units. */
uint64_t fx__isqrt64(uint64_t n)
{
    uint32_t hi = (uint32_t)(n >> 32), m32, y;
    int e;
    uint64_t r;
    if (n == 0)
        return 0;
    e = hi ? clz32(hi) : 32 + clz32((uint32_t)n);
    e &= ~1;                                    /* even shift: sqrt scales by 2^(e/2) */
    m32 = (uint32_t)((n << e) >> 32);           /* x = m32 / 2^32 in [1/4, 1) */
    y = rsqrt_q30(m32);
    r = fx_umul64(m32, y) >> 30;              /* sqrt(n << e) / 2^0, ~2^31..2^32 */
    r >>= e / 2;
    if (r > 0xFFFFFFFFu)
        r = 0xFFFFFFFFu;
    while (fx_umul64((uint32_t)r, (uint32_t)r) > n)
        r--;
    while (r < 0xFFFFFFFFu && fx_umul64((uint32_t)r + 1, (uint32_t)r + 1) <= n)
        r++;
    return r;
}

uint64_t fx__isqrt64_round(uint64_t n)
{
    uint64_t r = fx__isqrt64(n);
    /* (r + 1/2)^2 = r^2 + r + 1/4: round up when n > r^2 + r. */
    return (n - fx_umul64((uint32_t)r, (uint32_t)r) > r) ? r + 1 : r;
}

fx32 fx_sqrt(fx32 a)
{
    if (a <= 0)
        return 0;
    return (fx32)fx__isqrt64_round((uint64_t)a << 16);
}

fx32 fx_rsqrt(fx32 a)
{
    uint32_t m, y;
    uint64_t q;
    const uint64_t target = (uint64_t)1 << 50;   /* q = 2^24/sqrt(a) <=> (2q)^2 a = 2^50 */
    int e;
    if (a <= 0)
        return FX32_MAX;
    e = clz32((uint32_t)a) & ~1;
    m = (uint32_t)a << e;                          /* a = m 2^-e, m / 2^32 in [1/4, 1) */
    y = rsqrt_q30(m);
    /* 2^24 / sqrt(a) = y_q30 * 2^(e/2 - 22), rounded; then made exactly nearest:
     * (2q - 1)^2 a <= 2^50 <= (2q + 1)^2 a. Both sides stay near 2^50. */
    q = ((uint64_t)y + ((uint64_t)1 << (21 - e / 2))) >> (22 - e / 2);
    while ((2 * q + 1) * (2 * q + 1) * (uint32_t)a < target)
        q++;
    while (q > 0 && (2 * q - 1) * (2 * q - 1) * (uint32_t)a > target)
        q--;
    return (fx32)q;
}

/* ---- trigonometry ------------------------------------------------------------------- */

/* sin(i * pi / 128) in Q30, i = 0..64: one quarter wave. */
static const int32_t sin_q30[65] = {
    0, 26350943, 52686014, 78989349, 105245103, 131437462,
    157550647, 183568930, 209476638, 235258165, 260897982, 286380643,
    311690799, 336813204, 361732726, 386434353, 410903207, 435124548,
    459083786, 482766489, 506158392, 529245404, 552013618, 574449320,
    596538995, 618269338, 639627258, 660599890, 681174602, 701339000,
    721080937, 740388522, 759250125, 777654384, 795590213, 813046808,
    830013654, 846480531, 862437520, 877875009, 892783698, 907154608,
    920979082, 934248793, 946955747, 959092290, 970651112, 981625251,
    992008094, 1001793390, 1010975242, 1019548121, 1027506862, 1034846671,
    1041563127, 1047652185, 1053110176, 1057933813, 1062120190, 1065666786,
    1068571464, 1070832474, 1072448455, 1073418433, 1073741824,
};

#define PI_Q29 1686629713          /* pi * 2^29 */
#define HALF_PI_Q29 843314857      /* pi/2 * 2^29 (rounded) */
#define TWO_OVER_PI_Q32 2734261102u /* 2/pi * 2^32: Q30 radians to 2^-32 turns */

void fx__sincos_phase(uint32_t phase, int32_t *s_q30, int32_t *c_q30)
{
    uint32_t quad = phase >> 30, p = phase & 0x3FFFFFFFu;
    uint32_t i = (p + (1u << 23)) >> 24;               /* nearest node, 0..64 */
    int32_t dp = (int32_t)(p - (i << 24));             /* |dp| <= 2^23 phase units */
    int32_t d = (int32_t)(fx_mul64(dp, PI_Q29) >> 30);      /* offset, Q30 radians */
    int32_t sn = sin_q30[i], cs = sin_q30[64 - i];
    int32_t d2 = (int32_t)(fx_mul64(d, d) >> 30);
    int32_t d3_6 = (int32_t)(fx_mul64((int32_t)(fx_mul64(d2, d) >> 30), 178956971) >> 30);   /* d^3/6 */
    /* Third-order Taylor about the node: the next term is below 2^-30. */
    int32_t s = (int32_t)(sn + (fx_mul64(cs, d) >> 30) - (fx_mul64(sn, d2) >> 31) - (fx_mul64(cs, d3_6) >> 30));
    int32_t c = (int32_t)(cs - (fx_mul64(sn, d) >> 30) - (fx_mul64(cs, d2) >> 31) + (fx_mul64(sn, d3_6) >> 30));
    switch (quad) {
    case 0: *s_q30 = s; *c_q30 = c; break;
    case 1: *s_q30 = c; *c_q30 = -s; break;
    case 2: *s_q30 = -s; *c_q30 = -c; break;
    default: *s_q30 = -c; *c_q30 = s; break;
    }
}

void fx__sincos_q30(int32_t angle_q30, int32_t *s_q30, int32_t *c_q30)
{
    /* |angle| < 2^31 and the constant < 2^32, so the product fits; floor is fine. */
    int64_t phase = ((int64_t)angle_q30 * TWO_OVER_PI_Q32) >> 32;
    fx__sincos_phase((uint32_t)phase, s_q30, c_q30);
}

/* The angle x / 2^16 rad in 2^-32 turns, mod 2^32: x * 2^16 / (2 pi) = x * 10430.378...
 * The integer part wraps in uint32 arithmetic; the fraction (Q32) is accurate to 2^-33. */
uint32_t fx__angle_phase(fx32 x)
{
    uint32_t whole = (uint32_t)x * 10430u;
    int64_t frac = fx_mul64(x, 1625002897) >> 32;
    return whole + (uint32_t)frac;
}

uint32_t fx__half_angle_phase(fx32 x)
{
    uint32_t whole = (uint32_t)x * 5215u;   /* x * 2^15 / (2 pi) = x * 5215.189... */
    int64_t frac = fx_mul64(x, 812501449) >> 32;
    return whole + (uint32_t)frac;
}

static fx32 q30_to_fx(int32_t v)
{
    return (fx32)(((int64_t)v + (1 << 13)) >> 14);
}

void fx_sincos(fx32 radians, fx32 *s, fx32 *c)
{
    int32_t sq, cq;
    fx__sincos_phase(fx__angle_phase(radians), &sq, &cq);
    *s = q30_to_fx(sq);
    *c = q30_to_fx(cq);
}

fx32 fx_sin(fx32 radians)
{
    fx32 s, c;
    fx_sincos(radians, &s, &c);
    return s;
}

fx32 fx_cos(fx32 radians)
{
    fx32 s, c;
    fx_sincos(radians, &s, &c);
    return c;
}

/* atan(2^-i) in Q29. */
static const int32_t atan_q29[30] = {
    421657428, 248918915, 131521918, 66762579, 33510843, 16771758, 8387925, 4194219,
    2097141, 1048575, 524288, 262144, 131072, 65536, 32768, 16384, 8192, 4096, 2048,
    1024, 512, 256, 128, 64, 32, 16, 8, 4, 2, 1,
};

int32_t fx__atan2_q29(int64_t y, int64_t x)
{
    uint64_t ux = x < 0 ? 0u - (uint64_t)x : (uint64_t)x;
    uint64_t uy = y < 0 ? 0u - (uint64_t)y : (uint64_t)y;
    uint64_t m = ux > uy ? ux : uy;
    int32_t xi, yi, z = 0, t;
    int i, sh;
    if (m == 0)
        return 0;
    /* Scale so the larger magnitude is in [2^28, 2^29): CORDIC growth (1.65 * sqrt 2)
     * then stays inside int32. Scaling up is exact; scaling down keeps 28 bits. */
    sh = 28 - log2_64(m);
    xi = (int32_t)shift_by(x, sh);
    yi = (int32_t)shift_by(y, sh);
    if (xi < 0) {   /* rotate into the right half-plane */
        if (yi >= 0) {
            t = xi; xi = yi; yi = -t; z = HALF_PI_Q29;
        } else {
            t = xi; xi = -yi; yi = t; z = -HALF_PI_Q29;
        }
    }
    for (i = 0; i < 30 && yi != 0; i++) {
        int32_t xs = xi >> i, ys = yi >> i;
        if (yi > 0) {
            xi += ys; yi -= xs; z += atan_q29[i];
        } else {
            xi -= ys; yi += xs; z -= atan_q29[i];
        }
    }
    return z;
}

static fx32 q29_to_fx(int32_t v)
{
    return (fx32)(((int64_t)v + (1 << 12)) >> 13);
}

fx32 fx_atan2(fx32 y, fx32 x)
{
    return q29_to_fx(fx__atan2_q29(y, x));
}

int32_t fx__acos_q30_q29(int64_t c)
{
    const int64_t one = (int64_t)1 << 30;
    uint64_t sq;
    if (c > one)
        c = one;
    if (c < -one)
        c = -one;
    sq = fx__isqrt64((uint64_t)(one * one - c * c));   /* sin in Q30 */
    return fx__atan2_q29((int64_t)sq, c);
}

fx32 fx_acos(fx32 x)
{
    if (x > FX_ONE)
        x = FX_ONE;
    if (x < -FX_ONE)
        x = -FX_ONE;
    return q29_to_fx(fx__acos_q30_q29((int64_t)x * 16384));
}

fx32 fx_asin(fx32 x)
{
    const int64_t one = (int64_t)1 << 30;
    int64_t c;
    uint64_t cq;
    if (x > FX_ONE)
        x = FX_ONE;
    if (x < -FX_ONE)
        x = -FX_ONE;
    c = (int64_t)x * 16384;
    cq = fx__isqrt64((uint64_t)(one * one - c * c));
    return q29_to_fx(fx__atan2_q29(c, (int64_t)cq));
}

fx32 fx_lerp(fx32 a, fx32 b, fx32 t)
{
    int64_t d = (int64_t)b - a;   /* |d| < 2^32 and |t| <= 2^31: the product fits */
    return fx_sat64((int64_t)a + ((d * t + 0x8000) >> 16));
}

/* ---- shared helpers ------------------------------------------------------------------ */

int fx__normalize_n(const int64_t *v, int n, int32_t *out, int frac_bits)
{
    int32_t c[4];
    uint64_t m = 0, sum = 0, r;
    int i, sh;
    for (i = 0; i < n; i++) {
        uint64_t u = v[i] < 0 ? 0u - (uint64_t)v[i] : (uint64_t)v[i];
        if (u > m)
            m = u;
    }
    if (m == 0) {
        for (i = 0; i < n; i++)
            out[i] = 0;
        return 0;
    }
    /* Scale so the largest component is in [2^29, 2^30): the sum of squares of up
     * to four stays below 2^62 and its root R is in [2^29, 2^31]. */
    sh = 29 - log2_64(m);
    for (i = 0; i < n; i++)
        c[i] = (int32_t)shift_by(v[i], sh);
    for (i = 0; i < n; i++) {
        uint32_t mag = c[i] < 0 ? 0u - (uint32_t)c[i] : (uint32_t)c[i];
        sum += fx_umul64(mag, mag);
    }
    r = fx__isqrt64_round(sum);
    /* c / R * 2^frac with 1/R from the reciprocal table (no 64-bit divide):
     * rq = 2^62 / (R * 2^s), so c / R * 2^frac = c * rq / 2^(62 - frac - s). R has its
     * top bit at 29, 30 or (rounded up to exactly 2^31) 31: s = 2, 1 or 0. */
    {
        int s, osh;
        uint32_t rq = fx__recip_q30((uint32_t)r, &s);
        osh = 62 - frac_bits - s;
        for (i = 0; i < n; i++) {
            uint32_t mag = c[i] < 0 ? 0u - (uint32_t)c[i] : (uint32_t)c[i];   /* < 2^30 */
            uint32_t q = (uint32_t)((fx_umul64(mag, rq) + ((uint64_t)1 << (osh - 1))) >> osh);
            out[i] = c[i] < 0 ? -(int32_t)q : (int32_t)q;
        }
    }
    return 1;
}

int64_t fx__ratio_q32(int64_t n, int64_t d, int e)
{
    uint64_t un = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
    uint64_t ud = d < 0 ? 0u - (uint64_t)d : (uint64_t)d;
    const int64_t lim = (int64_t)1 << 47;
    int neg = (n < 0) != (d < 0);
    int sh;
    uint64_t q;
    int64_t v;
    if (un == 0)
        return 0;
    if (ud == 0)
        return neg ? -lim : lim;
    /* Mantissas in [2^30, 2^31): q = un'/ud' * 2^31 in [2^30, 2^32]. */
    sh = 1;   /* the real value is q * 2^(e + 32 - 31) plus the scaling shifts below */
    while (un >= ((uint64_t)1 << 31)) { un >>= 1; sh++; }
    while (un < ((uint64_t)1 << 30)) { un <<= 1; sh--; }
    while (ud >= ((uint64_t)1 << 31)) { ud >>= 1; sh--; }
    while (ud < ((uint64_t)1 << 30)) { ud <<= 1; sh++; }
    q = fx__udiv64_32((un << 31) + ud / 2, (uint32_t)ud, NULL);
    sh += e;
    if (sh >= 0) {
        if (sh > 16)
            return neg ? -lim : lim;
        v = (int64_t)(q << sh);
        if (v > lim)
            v = lim;
    } else if (sh < -40) {
        v = 0;
    } else {
        v = (int64_t)((q + ((uint64_t)1 << (-sh - 1))) >> -sh);
    }
    return neg ? -v : v;
}
