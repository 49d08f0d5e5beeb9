// pipeline_ref.h — the vertex stage's exact definitions (fx_pipeline.h, vertex/fx_project.c)
// written out in 128-bit integers, and checks that run them against the stage: the general
// projection (fx_pipeline_project), the fast one of the draw calls (transform + projection of
// every vertex inside the view volume), and the transform (exact sum, one rounding). Included
// by test_pipeline_project.cpp (the host's forms) and test_pipeline_halves.cpp (the ARMv6-M
// forms, compiled here), after pipeline_spy.h.
#ifndef FIXEL_TESTS_PIPELINE_REF_H
#define FIXEL_TESTS_PIPELINE_REF_H

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "pipeline_spy.h"

namespace pref {

typedef __int128 i128;

inline i128 floor_shift(i128 v, int s) { return v >> s; }   // arithmetic: floor
inline int64_t clamp(int64_t v, int64_t lo, int64_t hi) { return v < lo ? lo : (v > hi ? hi : v); }

struct Out {
    int32_t x, y;    // snapped, 1/16 px
    uint32_t z;      // depth, Q16.16 depth units
    int32_t fx, fy;  // 1/4096 px
};

// 1 / w ~ y 2^(s - 57), s = clz(w) - 3, y = floor(2^(57 - s) / w).
inline int64_t recip29(int64_t w, int *s)
{
    *s = __builtin_clz((uint32_t)w) - 3;
    return (int64_t)(((i128)1 << (57 - *s)) / w);
}

// The projection of a clip-space vertex that needs no clipping.
inline Out project(const fx_pipeline &p, fx32 x, fx32 y, fx32 z, fx32 w)
{
    const int64_t ww = w < FX_PIPELINE_W_MIN ? FX_PIPELINE_W_MIN : w;
    int s;
    const int64_t r = recip29(ww, &s);
    const i128 nx = floor_shift((i128)x * r, 27 - s), ny = floor_shift((i128)y * r, 27 - s);
    i128 nz = floor_shift((i128)z * r, 27 - s);
    const int64_t guard = (int64_t)FX_GUARD_PX * 4096;
    Out o;
    o.fx = (int32_t)clamp((int64_t)(p.center_x + floor_shift(nx * p.viewport.width + (1 << 18), 19)),
                          -guard, guard);
    o.fy = (int32_t)clamp((int64_t)(p.center_y + floor_shift(-ny * p.viewport.height + (1 << 18), 19)),
                          -guard, guard);
    o.x = (o.fx + 128) >> 8;
    o.y = (o.fy + 128) >> 8;
    if (nz < -((i128)1 << 30)) nz = -((i128)1 << 30);
    if (nz > ((i128)1 << 30)) nz = (i128)1 << 30;
    const i128 t = nz + ((i128)1 << 30);
    const i128 d = p.depth_near + floor_shift(t * (p.depth_far - p.depth_near) + ((i128)1 << 30), 31);
    o.z = (uint32_t)clamp((int64_t)d, 0, (int64_t)65535 * 65536);
    return o;
}

// MVP row r applied to (x, y, z, 1): the exact sum rounded once, saturated.
inline fx32 transform_row(const fx_mat4 &m, int r, const fx32 pos[3])
{
    i128 s = (i128)m.m[12 + r] * 65536 + 32768;
    for (int k = 0; k < 3; k++)
        s += (i128)m.m[k * 4 + r] * pos[k];
    s = floor_shift(s, 16);
    return (fx32)clamp((int64_t)(s > INT64_MAX ? INT64_MAX : (s < INT64_MIN ? INT64_MIN : s)),
                       INT32_MIN, INT32_MAX);
}

inline fx32 q(double v) { return (fx32)std::llround(v * 65536.0); }

// A random w: log-uniform over 2^-12 .. 2^15 (Q16.16 16 .. 2^31), with powers of two and
// the edges of the fast form (2^29) often.
inline fx32 random_w(std::mt19937 &rng)
{
    std::uniform_int_distribution<int> pick(0, 9);
    std::uniform_real_distribution<double> e(4.0, 31.0);
    const int kind = pick(rng);
    if (kind == 0)
        return (fx32)(1u << std::uniform_int_distribution<int>(4, 30)(rng));
    if (kind == 1)
        return (fx32)((1 << 29) + std::uniform_int_distribution<int>(-3, 3)(rng));
    if (kind == 2)
        return std::uniform_int_distribution<fx32>(16, 64)(rng);
    double v = std::exp2(e(rng));
    return (fx32)std::min(v, 2147483647.0);
}

// fx_pipeline_project (the general form) against the definition: vertices inside the view
// volume, in the guard band, at its edge, over several viewports and depth ranges.
inline void check_general(fx_pipeline &p, std::mt19937 &rng, int n)
{
    std::uniform_real_distribution<double> u(-1, 1);
    const double kx = p.guard_kx / 65536.0, ky = p.guard_ky / 65536.0;
    for (int i = 0; i < n; i++) {
        const fx32 w = random_w(rng);
        const double spread = (i % 3 == 0) ? 1.0 : (i % 3 == 1 ? 0.999 : 1.0);
        const double gx = (i % 4 == 0) ? kx * 0.999 : 1.0, gy = (i % 4 == 0) ? ky * 0.999 : 1.0;
        fx_clip_vertex c = {(fx32)clamp((int64_t)(u(rng) * gx * spread * w), INT32_MIN, INT32_MAX),
                            (fx32)clamp((int64_t)(u(rng) * gy * spread * w), INT32_MIN, INT32_MAX),
                            (fx32)(u(rng) * w), w, 1, 2, 3, 4, 5, 6};
        if (i % 7 == 0)
            c.z = (i & 8) ? w : -w;   // the near and far planes exactly
        if (i % 11 == 0)
            c.x = (i & 16) ? w : -w;
        fx_raster_vertex out;
        int32_t fx, fy;
        if (fx_pipeline_project(&p, &c, &out, &fx, &fy) != FX_OK)
            continue;   // outside the guard band after all (rounding of k)
        const Out want = project(p, c.x, c.y, c.z, c.w);
        ASSERT_EQ(fx, want.fx) << "x " << c.x << " w " << c.w;
        ASSERT_EQ(fy, want.fy) << "y " << c.y << " w " << c.w;
        ASSERT_EQ(out.x, want.x);
        ASSERT_EQ(out.y, want.y);
        ASSERT_EQ(out.z, want.z) << "z " << c.z << " w " << c.w;
        ASSERT_EQ(out.w, c.w);
    }
}

// The draw calls' fast form: points with an identity MVP are clip-space vertices; every one
// inside the view volume is drawn (the spy records it) with the definition's bits. n points,
// in draw calls of 64 that share a w.
inline void check_draws(fx_pipeline &p, std::mt19937 &rng, int n)
{
    std::uniform_real_distribution<double> u(-1, 1);
    fx_mat4 id = {{FX_ONE, 0, 0, 0, 0, FX_ONE, 0, 0, 0, 0, FX_ONE, 0, 0, 0, 0, FX_ONE}};
    for (int i = 0; i < n; i += 64) {
        const fx32 w = random_w(rng);
        id.m[15] = w;   // the identity's w row is (0, 0, 0, 1): w is the translation
        fx_pipeline_set_mvp(&p, &id);
        std::vector<fx32> v(3 * 64);
        for (int k = 0; k < 3 * 64; k++)
            v[k] = (fx32)(u(rng) * w);
        v[0] = w;
        v[4] = -w;
        v[8] = w;
        fx_vertex_arrays va = {v.data(), nullptr, nullptr, nullptr, 64};
        spy().clear();
        ASSERT_EQ(fx_draw_points(&p, &va, nullptr, 64, 1), FX_OK);
        ASSERT_EQ(spy().points.size(), 64u) << "w " << w;
        for (int k = 0; k < 64; k++) {
            const Out want = project(p, v[3 * k], v[3 * k + 1], v[3 * k + 2], w);
            const fx_raster_vertex &got = spy().points[k].v;
            ASSERT_EQ(got.x, want.x) << "x " << v[3 * k] << " w " << w;
            ASSERT_EQ(got.y, want.y) << "y " << v[3 * k + 1] << " w " << w;
            ASSERT_EQ(got.z, want.z) << "z " << v[3 * k + 2] << " w " << w;
            ASSERT_EQ(got.w, w);
        }
    }
}

// One position through fx_pipeline_transform_vertex under the MVP m, against the exact sum.
inline void check_transform_one(fx_pipeline &p, const fx_mat4 &m, const fx32 pos[3], const std::string &what)
{
    fx_pipeline_set_mvp(&p, &m);
    fx_vertex_arrays va = {pos, nullptr, nullptr, nullptr, 1};
    fx_clip_vertex c;
    ASSERT_EQ(fx_pipeline_transform_vertex(&p, &va, 0, &c), FX_OK);
    const fx32 got[4] = {c.x, c.y, c.z, c.w};
    for (int r = 0; r < 4; r++)
        ASSERT_EQ(got[r], transform_row(m, r, pos)) << what << " row " << r;
}

// The transform: random matrices (in and out of the fast form's range) and positions,
// against the exact sum.
inline void check_transform(fx_pipeline &p, std::mt19937 &rng, int n)
{
    std::uniform_int_distribution<int32_t> any(INT32_MIN, INT32_MAX);
    std::uniform_int_distribution<int> sh(0, 31);
    for (int iter = 0; iter < n; iter++) {
        fx_mat4 m;
        fx32 pos[3];
        const int kind = iter % 4;
        for (int i = 0; i < 16; i++) {
            int32_t v = any(rng);
            m.m[i] = kind == 0 ? v : v >> (kind == 1 ? sh(rng) : 10 + sh(rng) % 12);
        }
        for (int i = 0; i < 3; i++) {
            int32_t v = any(rng);
            pos[i] = kind == 0 ? v : v >> (kind == 3 ? 14 : sh(rng));
        }
        check_transform_one(p, m, pos, "iter " + std::to_string(iter));
        if (::testing::Test::HasFatalFailure())
            return;
    }
    // The edges the random draws hardly reach: sums at and around the saturation bounds
    // (results near +-2^31, and 2^31 - 2^16 where the high word's top bits change), and the
    // carries of two or three extreme products, from a list of extreme entries.
    static const int32_t L[] = {INT32_MIN, INT32_MIN + 1, -0x7FFF0000, -65536, -1, 0, 1, 65536,
                                0x7FFF0000, 0x7FFF8000, INT32_MAX};
    const int nl = (int)(sizeof L / sizeof L[0]);
    for (int i = 0; i < nl; i++)
        for (int j = 0; j < nl; j++)
            for (int k = 0; k < nl; k++) {
                fx_mat4 m;
                for (int r = 0; r < 4; r++) {
                    m.m[r] = r == 1 ? 65536 : L[(i + r) % nl];     // row 1: x itself, plus
                    m.m[4 + r] = r == 1 ? 0 : L[(i + j + r) % nl]; // the translation
                    m.m[8 + r] = r == 1 ? 0 : L[(2 * k + r) % nl];
                    m.m[12 + r] = L[(k + r) % nl] >> (r == 1 ? 20 : 0);
                }
                const fx32 pos[3] = {L[j], L[(j + k) % nl], L[(2 * i + k) % nl]};
                check_transform_one(p, m, pos, "edge " + std::to_string(i) + " " + std::to_string(j) + " " +
                                                   std::to_string(k));
                if (::testing::Test::HasFatalFailure())
                    return;
            }
}

// A sphere of random size and place through random perspective matrices, drawn as indexed
// triangles, wholly inside the view volume: every vertex the rasteriser gets is the
// definition's (transform, then projection), in the order of the indices.
inline void check_scenes(fx_pipeline &p, std::mt19937 &rng, int scenes)
{
    std::uniform_real_distribution<double> u01(0, 1);
    int drawn = 0;
    for (int sc = 0; sc < scenes; sc++) {
        const int N = 12;
        std::vector<fx32> pos;
        std::vector<uint16_t> idx;
        const double rad = std::exp2(-4 + 10 * u01(rng));
        for (int i = 0; i <= N; i++)
            for (int j = 0; j <= N; j++) {
                double th = M_PI * i / N, ph = 2 * M_PI * j / N;
                pos.push_back(q(rad * std::sin(th) * std::cos(ph)));
                pos.push_back(q(rad * std::cos(th)));
                pos.push_back(q(-rad * std::sin(th) * std::sin(ph)));
            }
        for (int i = 0; i < N; i++)
            for (int j = 0; j < N; j++) {
                uint16_t a = (uint16_t)(i * (N + 1) + j), b = (uint16_t)(a + N + 1);
                idx.insert(idx.end(), {a, b, (uint16_t)(a + 1), (uint16_t)(a + 1), b, (uint16_t)(b + 1)});
            }
        // a frustum projection times a translation that puts the sphere in front
        const double d = rad * (2 + 6 * u01(rng)), n = std::min(0.5 * (d - rad), 0.05 + u01(rng));
        const double f = d + rad + 1 + 100 * u01(rng);
        const double sx = 0.2 + 1.5 * u01(rng), sy = sx * (0.6 + 0.8 * u01(rng));
        const double A = -(f + n) / (f - n), B = -2 * f * n / (f - n);
        const double tx = rad * (u01(rng) - 0.5), ty = rad * (u01(rng) - 0.5);
        fx_mat4 m = {{q(sx), 0, 0, 0, 0, q(sy), 0, 0, 0, 0, q(A), -FX_ONE,
                      q(sx * tx), q(sy * ty), q(A * -d + B), q(d)}};
        fx_pipeline_set_mvp(&p, &m);
        const uint32_t count = (uint32_t)(pos.size() / 3);
        std::vector<Out> want(count);
        bool inside = true;
        for (uint32_t k = 0; k < count; k++) {
            fx32 c[4];
            for (int r = 0; r < 4; r++)
                c[r] = transform_row(m, r, &pos[3 * k]);
            inside = inside && c[3] >= FX_PIPELINE_W_MIN && std::abs((int64_t)c[0]) <= c[3] &&
                     std::abs((int64_t)c[1]) <= c[3] && std::abs((int64_t)c[2]) <= c[3];
            want[k] = project(p, c[0], c[1], c[2], c[3]);
        }
        if (!inside)
            continue;
        fx_vertex_arrays va = {pos.data(), nullptr, nullptr, nullptr, count};
        spy().clear();
        ASSERT_EQ(fx_draw_triangles(&p, &va, idx.data(), (uint32_t)idx.size()), FX_OK);
        // the pipeline hands over every triangle but those of zero area on screen (the
        // sphere's poles): it culls them itself (fx__culled) before the raster stage
        std::vector<size_t> kept;
        for (size_t t = 0; t < idx.size() / 3; t++) {
            const Out &a = want[idx[3 * t]], &b = want[idx[3 * t + 1]], &c = want[idx[3 * t + 2]];
            if ((int64_t)(b.x - a.x) * (c.y - a.y) - (int64_t)(c.x - a.x) * (b.y - a.y) != 0)
                kept.push_back(t);
        }
        ASSERT_EQ(spy().tris.size(), kept.size()) << "scene " << sc;
        for (size_t t = 0; t < spy().tris.size(); t++)
            for (int k = 0; k < 3; k++) {
                const fx_raster_vertex &v = spy().tris[t].v[k];
                const Out &e = want[idx[3 * kept[t] + k]];
                ASSERT_TRUE(v.x == e.x && v.y == e.y && v.z == e.z)
                    << "scene " << sc << " triangle " << t << " vertex " << k;
            }
        drawn++;
    }
    EXPECT_GE(drawn, scenes / 2);
}

// The whole exact-definition check, run by test_pipeline_project.cpp on the host forms and
// by test_pipeline_halves.cpp on the ARMv6-M forms: the general form, the draw calls' fast
// form and the transform against the 128-bit reference, over viewports that keep the guard
// band and ones that clip, and several depth ranges. init(w, h) sets up p for a frame.
template <class Init>
inline void check_exact_definition(fx_pipeline &p, Init init, uint32_t seed)
{
    std::mt19937 rng(seed);
    const fx_viewport vps[] = {{0, 0, 320, 240}, {0, 0, 4096, 2048}, {17, 9, 101, 57},
                               {-40, 30, 320, 240}, {0, 0, 1, 1}};
    const int frames[][2] = {{320, 240}, {4096, 2048}, {160, 100}, {320, 300}, {1, 1}};
    const fx32 ranges[][2] = {{0, FX_ONE}, {FX_ONE / 4, 3 * FX_ONE / 4}, {FX_ONE, 0}, {0, 1}};
    for (int k = 0; k < 5; k++)
        for (int r = 0; r < 4; r++) {
            init(frames[k][0], frames[k][1]);
            ASSERT_EQ(fx_pipeline_set_viewport(&p, &vps[k]), FX_OK);
            ASSERT_EQ(fx_pipeline_set_depth_range(&p, ranges[r][0], ranges[r][1]), FX_OK);
            check_general(p, rng, 20000);
            check_draws(p, rng, 20000);
        }
    init(320, 240);
    check_transform(p, rng, 40000);
    check_scenes(p, rng, 60);
}

}  // namespace pref

#endif
