// setup_fast_cases.h — the triangle set-up's short gradient paths (raster/fx_plane.h:
// fx__grad_rnd, fx__grad_fast) against the definitions they shortcut (fx__grad_scaled,
// fx__grad), random and edge-case inputs. Included by test_raster_setup_fast.cpp (the
// host's 64-bit forms) and test_raster_setup_halves.cpp (the 32-bit forms of ARMv6-M and
// ARMv7-M, 64-bit products from halves), so both forms are checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

extern "C" {
#include "raster/fx_plane.h"
#include "raster/fx_raster_internal.h"
}
#include "raster_util.h"

namespace setup_fast {

// Doubled areas of every bit length (1 .. 2^37, the guard band's largest), both signs.
inline int64_t random_area(std::mt19937_64 &rng)
{
    const int bl = 1 + (int)(rng() % 38);
    int64_t a = (int64_t)(((uint64_t)1 << (bl - 1)) | (rng() & (((uint64_t)1 << (bl - 1)) - 1)));
    if (rng() % 8 == 0)   // powers of two and their neighbours: the normalisation's edges
        a = ((int64_t)1 << (bl - 1)) + (int64_t)(rng() % 3) - 1;
    if (a < 1)
        a = 1;
    return (rng() & 1) ? -a : a;
}

// fx__grad_rnd from the area-signed cross product, wherever it claims a result (high word
// in [-255, 254]), equals fx__grad_scaled's on the unsigned one; and a gradient
// fx__grad_scaled keeps below 2^40 - 2^33 is always claimed.
inline void check_grad_rnd(uint64_t seed, long iters)
{
    std::mt19937_64 rng(seed);
    long claimed = 0, refused = 0, negatives = 0;
    for (long i = 0; i < iters; i++) {
        fx_area_recip r;
        fx__area_recip_init(&r, random_area(rng));
        int scale = (int)(rng() % 32);
        int sh = 59 + r.ea - scale;
        if (sh < 2 || sh > 31) {   // the callers use it only for these shifts
            scale = 59 + r.ea - (2 + (int)(rng() % 30));
            if (scale < 0 || scale > 31)
                continue;
            sh = 59 + r.ea - scale;
        }
        const int mb = (int)(rng() % 31);   // |m| < 2^30
        int32_t m = (int32_t)(rng() & ((1u << mb) - 1u));
        switch (rng() % 8) {
        case 0: m = 0; break;
        case 1: m = (int32_t)((1u << mb) - 1u); break;
        case 2: m = 1 << mb; break;
        default: break;
        }
        if (rng() & 1)
            m = -m;
        const int32_t n = r.negative ? -m : m;
        const int64_t g = fx__grad_rnd(n, r.ra, 1u << (sh - 1), sh);
        const int32_t hi = (int32_t)(g >> 32);
        int64_t want = 0;
        const int ok = fx__grad_scaled(&r, m, scale, &want);
        if ((uint32_t)(hi + 255) < 510u) {
            ASSERT_TRUE(ok) << m << " " << scale << " " << r.ea;
            ASSERT_EQ(g, want) << m << " " << scale << " " << r.ea;
            claimed++;
            negatives += want < 0;
        } else {
            if (ok) {
                ASSERT_GE(want < 0 ? -want : want, ((int64_t)1 << 40) - ((int64_t)1 << 33));
            }
            refused++;
        }
    }
    EXPECT_GT(claimed, iters / 4);
    EXPECT_GT(negatives, claimed / 4);
    EXPECT_GT(refused, 100);   // the test reaches the sliver end
}

// Against the magnitude form directly, for any ra and shift: sign(n) ((|n| ra + 2^(sh-1))
// >> sh), ties (|n| ra an odd multiple of 2^(sh-1)) included, which round away from zero.
inline void check_grad_rnd_ties(uint64_t seed)
{
    std::mt19937_64 rng(seed);
    long ties = 0;
    for (long i = 0; i < 300000; i++) {
        const int sh = 2 + (int)(rng() % 30);
        uint32_t ra = (uint32_t)rng() | 0x80000000u;
        int32_t n = (int32_t)(rng() & ((1u << (rng() % 31)) - 1u));
        if (i & 1) {   // a tie: n odd, ra an odd multiple of 2^(sh-1)
            n = (int32_t)(rng() % 1000) * 2 + 1;
            ra = (uint32_t)((((uint64_t)0x80000000u + (rng() & 0x7FFFFFFFu)) >> (sh - 1)) | 1u) << (sh - 1);
            if (ra < 0x80000000u)
                continue;
        }
        if (rng() & 1)
            n = -n;
        const uint64_t p = (uint64_t)(n < 0 ? -(int64_t)n : n) * ra;
        const int64_t mag = (int64_t)((p + ((uint64_t)1 << (sh - 1))) >> sh);
        const int64_t want = n < 0 ? -mag : mag;
        ties += (p & (((uint64_t)1 << sh) - 1)) == ((uint64_t)1 << (sh - 1));
        ASSERT_EQ(fx__grad_rnd(n, ra, 1u << (sh - 1), sh), want) << n << " " << ra << " " << sh;
    }
    EXPECT_GT(ties, 100000);
}

// fx__grad_fast gives fx__grad's result and return value for numerators of every bit
// length and sign (the full int64 range included) and every area.
inline void check_grad_fast(uint64_t seed, long iters)
{
    std::mt19937_64 rng(seed);
    long fast_range = 0, small = 0;
    std::vector<int64_t> edge = {0, 1, -1, 0xFFFFFFFFll, -0xFFFFFFFFll, 0x100000000ll, -0x100000000ll,
                                 0x7FFFFFFFFFFFFFFFll, INT64_MIN, INT64_MIN + 1, (int64_t)1 << 62,
                                 -((int64_t)1 << 62), ((int64_t)1 << 63 >> 1) - 1};
    for (long i = 0; i < iters; i++) {
        fx_area_recip r;
        fx__area_recip_init(&r, random_area(rng));
        int64_t n;
        if (i < (long)edge.size() * 64) {
            n = edge[(size_t)i % edge.size()];
        } else {
            const int nb = (int)(rng() % 65);
            const uint64_t u = nb == 0 ? 0 : nb == 64 ? rng() : (rng() & (((uint64_t)1 << nb) - 1)) | ((uint64_t)1 << (nb - 1));
            n = (int64_t)u;
            if (rng() & 1)
                n = (int64_t)(0u - (uint64_t)n);
        }
        int64_t want = 777, got = 777;
        const int okw = fx__grad(&r, n, &want);
        const int okg = fx__grad_fast(&r, n, &got);
        ASSERT_EQ(okg, okw) << n << " ea " << r.ea;
        ASSERT_EQ(got, want) << n << " ea " << r.ea;
        const uint64_t m = n < 0 ? 0u - (uint64_t)n : (uint64_t)n;
        fast_range += m < ((uint64_t)1 << 40);
        if (n > INT32_MIN && n <= INT32_MAX) {   // plane0 takes these either way: the same
            int64_t sc = 777;
            ASSERT_EQ(fx__grad_scaled(&r, (int32_t)n, 0, &sc), okw) << n << " ea " << r.ea;
            ASSERT_EQ(sc, want) << n << " ea " << r.ea;
            small++;
        }
    }
    EXPECT_GT(fast_range, iters / 4);
    EXPECT_GT(small, iters / 4);
}

// The definition of fx__texel_coords: the int64 values, periods off, clamped.
inline void texel_coords_ref(const int32_t c[3], int log2n, int period, int32_t out[3])
{
    int64_t t[3];
    for (int i = 0; i < 3; i++)
        t[i] = (int64_t)c[i] * ((int64_t)1 << log2n);
    if (period >= 0) {
        const int pshift = 16 + log2n + period;
        int64_t mn = std::min(t[0], std::min(t[1], t[2]));
        mn = (int64_t)std::floor((long double)mn / (long double)((int64_t)1 << pshift)) * ((int64_t)1 << pshift);
        for (int i = 0; i < 3; i++)
            t[i] -= mn;
    }
    for (int i = 0; i < 3; i++)
        out[i] = (int32_t)std::max(-((int64_t)1 << 30), std::min(((int64_t)1 << 30), t[i]));
}

// fx__texel_coords (32-bit short path and int64 path) against the definition: coordinates
// of every magnitude, at and around the short path's bound 2^(29 - log2n), every wrap.
inline void check_texel_coords(uint64_t seed, long iters)
{
    std::mt19937_64 rng(seed);
    long clamped = 0;
    for (long i = 0; i < iters; i++) {
        const int log2n = (int)(rng() % 16), period = (int)(rng() % 3) - 1;
        int32_t c[3], got[3], want[3];
        for (int k = 0; k < 3; k++) {
            const int b = (int)(rng() % 32);
            c[k] = (int32_t)(rng() & (b == 31 ? 0xFFFFFFFFu : (1u << b) - 1u));
            if (rng() % 3 == 0 && log2n <= 14) {   // at the bound, 2^(30 - log2n)
                c[k] = (int32_t)(1u << (30 - log2n)) - 2 + (int32_t)(rng() % 5);
            } else if (rng() % 4 == 0) {   // just inside it, in [2^(29 - log2n), 2^(30 - log2n))
                c[k] = (int32_t)((1u << (29 - std::min(log2n, 13))) + (rng() & ((1u << (29 - std::min(log2n, 13))) - 1u)));
            }
            if (rng() & 1)
                c[k] = (int32_t)(0u - (uint32_t)c[k]);
        }
        fx__texel_coords(c, log2n, period, got);
        texel_coords_ref(c, log2n, period, want);
        for (int k = 0; k < 3; k++) {
            ASSERT_EQ(got[k], want[k]) << c[0] << " " << c[1] << " " << c[2] << " log2n " << log2n << " period " << period;
            clamped += want[k] == (1 << 30);
        }
    }
    EXPECT_GT(clamped, 1000);
}

inline int64_t floor_div(int64_t n, int64_t d)   // d > 0
{
    const int64_t q = n / d;
    return (n % d != 0 && n < 0) ? q - 1 : q;
}

// The DDA of the header of fx_setup.c for the edge a -> b at row j.
inline void edge_ref(const fx_raster_vertex *a, const fx_raster_vertex *b, int j, fx_edge *E)
{
    const int64_t dy = b->y - a->y, dx = b->x - a->x, d = 16 * dy;
    const int64_t m = (int64_t)(a->x - 8) * dy + (int64_t)(16 * j + 8 - a->y) * dx;
    const int64_t x = floor_div(m + d - 1, d), q = floor_div(16 * dx, d);
    E->x = (int32_t)x;
    E->e = (int32_t)(x * d - m);
    E->q = (int32_t)q;
    E->r = (int32_t)(16 * dx - q * d);
    E->d = (int32_t)d;
}

// Slot i's plane by the definition: gradients from fx__grad (or fx__grad_scaled for the
// 8-bit channels), the constant base + floor((gx (8 - x0) + gy (8 - y0) + 8) / 16)
// modulo 2^32; a sliver gives the provoking vertex's constant.
struct PlaneRef {
    uint32_t c, gx, gy;
};
inline PlaneRef plane_ref(const fx_area_recip &rc, const fx_raster_vertex *const v[3], int64_t a0, int64_t a1,
                          int64_t a2, int scale, uint32_t bias, int64_t prov)
{
    const int64_t d1 = a1 - a0, d2 = a2 - a0;
    const int64_t dx1 = v[1]->x - v[0]->x, dy1 = v[1]->y - v[0]->y, dx2 = v[2]->x - v[0]->x, dy2 = v[2]->y - v[0]->y;
    const int64_t nx = d1 * dy2 - d2 * dy1, ny = d2 * dx1 - d1 * dx2;
    int64_t gx, gy;
    int ok;
    if (scale)
        ok = fx__grad_scaled(&rc, (int32_t)nx, scale, &gx) && fx__grad_scaled(&rc, (int32_t)ny, scale, &gy);
    else
        ok = fx__grad(&rc, nx, &gx) && fx__grad(&rc, ny, &gy);
    if (!ok)
        return {(uint32_t)((uint64_t)prov << scale) + bias, 0, 0};
    const int64_t N = gx * (8 - (int64_t)v[0]->x) + gy * (8 - (int64_t)v[0]->y) + 8;
    return {(uint32_t)((uint64_t)a0 << scale) + bias + (uint32_t)(uint64_t)floor_div(N, 16), (uint32_t)gx, (uint32_t)gy};
}

// fx__tri_setup's edges and planes (Gouraud, depth-tested: the colour channels' short
// path and the depth plane's) equal the definitions above, for random triangles of every
// size inside the guard band, slivers and both windings included.
inline void check_tri_setup(uint64_t seed, long iters)
{
    const int Wd = 64, Ht = 48;
    rt::Target t(Wd, Ht, Ht, FX_FMT_RGB565_LE);
    ASSERT_EQ(t.init_status, FX_OK);
    fx_state st;
    fx_state_default(&st);
    st.depth_test = 1;
    st.shade = FX_SHADE_GOURAUD;
    st.cull = FX_CULL_NONE;
    fx_set_state(&t.ctx, &st);
    std::mt19937_64 rng(seed);
    long drawn = 0, slivers = 0, bigz = 0;
    for (long i = 0; i < iters; i++) {
        fx_raster_vertex p[3];
        const int kind = (int)(rng() % 4);
        for (int k = 0; k < 3; k++) {
            const int span = kind == 0 ? 1 << 17 : kind == 1 ? 16 * 80 : kind == 2 ? 64 : 16 * 20;
            p[k] = rt::V((int32_t)(rng() % (2 * span)) - span + 16 * Wd / 2, (int32_t)(rng() % (2 * span)) - span + 16 * Ht / 2,
                         (uint8_t)rng(), (uint8_t)rng(), (uint8_t)rng(), 255, (uint32_t)rng());
            if (kind == 3 && k == 2) {   // a sliver: the third vertex near the line of the first two
                p[2].x = p[0].x + (p[1].x - p[0].x) * 7 + (int32_t)(rng() % 3) - 1;
                p[2].y = p[0].y + (p[1].y - p[0].y) * 7 + (int32_t)(rng() % 3) - 1;
                if (!fx__in_guard(&p[2]))
                    p[2] = p[1];
            }
        }
        const int64_t area = fx__area2(&p[0], &p[1], &p[2]);
        if (area == 0)
            continue;
        t.ctx.band_y0 = (int)(rng() % 3) * 16;
        t.ctx.band_y1 = t.ctx.band_y0 + 16;
        fx_tri_walk W;
        if (!fx__tri_setup(&t.ctx, &p[0], &p[1], &p[2], area, &W))
            continue;
        drawn++;
        // the sort of fx__tri_setup (each swap reverses the winding)
        const fx_raster_vertex *v[3] = {&p[0], &p[1], &p[2]}, *tmp;
        int64_t sa = area;
        if (v[1]->y < v[0]->y)
            tmp = v[0], v[0] = v[1], v[1] = tmp, sa = -sa;
        if (v[2]->y < v[1]->y)
            tmp = v[1], v[1] = v[2], v[2] = tmp, sa = -sa;
        if (v[1]->y < v[0]->y)
            tmp = v[0], v[0] = v[1], v[1] = tmp, sa = -sa;
        const int top = (v[0]->y - 8 + 15) >> 4, ymid = (v[1]->y - 8 + 15) >> 4;
        const int ya = top > t.ctx.band_y0 ? top : t.ctx.band_y0;
        ASSERT_EQ(W.S.y, ya);
        fx_edge E;
        const fx_edge &L = sa > 0 ? W.S.l : W.S.r, &R = sa > 0 ? W.S.r : W.S.l;
        edge_ref(v[0], v[2], ya, &E);
        ASSERT_EQ(std::vector<int32_t>({L.x, L.e, L.q, L.r, L.d}), std::vector<int32_t>({E.x, E.e, E.q, E.r, E.d})) << i;
        if (ya < ymid) {
            edge_ref(v[0], v[1], ya, &E);
            ASSERT_EQ(std::vector<int32_t>({R.x, R.e, R.q, R.r, R.d}), std::vector<int32_t>({E.x, E.e, E.q, E.r, E.d})) << i;
        }
        fx_area_recip rc;
        fx__area_recip_init(&rc, sa);
        for (int ch = 0; ch < 3; ch++) {
            const int64_t c0 = (&v[0]->r)[ch], c1 = (&v[1]->r)[ch], c2 = (&v[2]->r)[ch], pc = (&p[2].r)[ch];
            const PlaneRef want = plane_ref(rc, v, c0, c1, c2, 23, 1u << 22, pc);
            ASSERT_EQ(W.S.gx[FX_AR + ch], want.gx) << i << " ch " << ch;
            ASSERT_EQ(W.S.gy[FX_AR + ch], want.gy) << i << " ch " << ch;
            ASSERT_EQ(W.S.c[FX_AR + ch], want.c) << i << " ch " << ch;
            slivers += ch == 0 && want.gx == 0 && want.gy == 0 && c1 != c0 && kind == 3;
        }
        {
            auto zof = [](uint32_t z) { return (int64_t)((z > 0xFFFF0000u ? 0xFFFF0000u : z) >> 1); };
            const PlaneRef want = plane_ref(rc, v, zof(v[0]->z), zof(v[1]->z), zof(v[2]->z), 0, 1u << 14, zof(p[2].z));
            ASSERT_EQ(W.S.gx[FX_AZ], want.gx) << i;
            ASSERT_EQ(W.S.gy[FX_AZ], want.gy) << i;
            ASSERT_EQ(W.S.c[FX_AZ], want.c) << i;
            const uint32_t g = want.gx < 0x80000000u ? want.gx : 0u - want.gx;
            bigz += g > (1u << 24);
        }
    }
    EXPECT_GT(drawn, iters / 8);
    EXPECT_GT(slivers, 10);
    EXPECT_GT(bigz, 10);
}

// fx__recip32_div32 = floor(2^63 / d) = fx__recip32 for every d in (2^31, 2^32) tried: the
// ends, the neighbours of the divisor's digit boundaries (where the digit estimates are
// furthest off) and random ones.
inline void check_recip32_div32(uint64_t seed, long iters)
{
    std::mt19937_64 rng(seed);
    std::vector<uint32_t> ds = {0x80000001u, 0x80000002u, 0xFFFFFFFFu, 0xFFFFFFFEu, 0xFFFF0000u, 0xFFFEFFFFu, 0x8000FFFFu,
                                0x80010000u, 0xC0000000u, 0xAAAAAAAAu, 0xB504F333u};
    for (uint32_t hi = 0x8000u; hi <= 0xFFFFu; hi += 1 + (hi & 7) * 13)
        for (uint32_t lo : {0x0000u, 0x0001u, 0x7FFFu, 0x8000u, 0xFFFEu, 0xFFFFu})
            if (((hi << 16) | lo) > 0x80000000u)
                ds.push_back((hi << 16) | lo);
    for (long i = 0; i < iters; i++)
        ds.push_back((uint32_t)rng() | 0x80000000u);
    for (uint32_t d : ds) {
        if (d == 0x80000000u)
            continue;
        const uint32_t want = (uint32_t)(((uint64_t)1 << 63) / d);
        ASSERT_EQ(fx__recip32_div32(d), want) << d;
        ASSERT_EQ(fx__recip32(d), want) << d;
    }
}

// fx__round_shift64_lo = the low word of fx__round_shift64 (floor((v + 2^(s-1)) / 2^s)) for
// 1 <= s <= 31 and products of two int32 (the perspective set-up's), both signs, carries
// into the high word included.
inline void check_round_shift64_lo(uint64_t seed, long iters)
{
    std::mt19937_64 rng(seed);
    for (long i = 0; i < iters; i++) {
        const int s = 1 + (int)(rng() % 31);
        int64_t v;
        switch (i % 4) {
        case 0: v = (int64_t)(int32_t)rng() * (int64_t)(int32_t)(rng() >> 32); break;
        case 1: v = (int64_t)(rng() >> (2 + rng() % 62)) * ((rng() & 1) ? -1 : 1); break;
        case 2: v = (int64_t)(int32_t)rng() * ((int64_t)1 << 32) + (int64_t)(0xFFFFFFFFu - (uint32_t)(rng() % ((uint64_t)1 << s))); break;
        default: v = -((int64_t)1 << (s - 1)) + (int64_t)(rng() % 5) - 2; break;
        }
        const long double q = std::floor(((long double)v + std::ldexp(1.0L, s - 1)) / std::ldexp(1.0L, s));
        const uint32_t want = (uint32_t)(uint64_t)(int64_t)q;
        ASSERT_EQ(fx__round_shift64_lo(v, s), want) << v << " " << s;
        ASSERT_EQ(fx__round_shift64_lo(v, s), (uint32_t)fx__round_shift64(v, s)) << v << " " << s;
    }
}

}  // namespace setup_fast
