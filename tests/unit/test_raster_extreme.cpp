// Extreme input: vertices beyond the guard band are rejected cleanly, huge and degenerate
// triangles draw correctly or nothing, every field at its limits — no overflow (the san
// build traps on any), no write outside the caller's buffers (guard bytes), no hang.
#include <gtest/gtest.h>

#include <climits>
#include <cmath>

#include "raster_util.h"

// The portable (no __int128) high-multiply of the set-up, checked against the compiler's.
#undef __SIZEOF_INT128__
#include "raster/fx_plane.h"

using rt::Target;
using rt::V;

namespace {

const int W = 48, H = 36;

int count_lit(const Target &t) {
    int n = 0;
    for (size_t i = 0; i < (size_t)W * H; i++)
        n += t.frame[i] != 0;
    return n;
}

void draw_all(fx_context *ctx, const std::vector<fx_raster_vertex> &v, const fx_state &st) {
    fx_set_state(ctx, &st);
    for (size_t i = 0; i + 2 < v.size(); i += 3)
        fx_raster_triangle(ctx, &v[i], &v[i + 1], &v[i + 2]);
    for (size_t i = 0; i + 1 < v.size(); i += 2)
        fx_raster_line(ctx, &v[i], &v[i + 1]);
    for (size_t i = 0; i < v.size(); i++)
        fx_raster_point(ctx, &v[i], 1 + (int)(i % 300));
}

}  // namespace

TEST(RasterExtreme, BeyondTheGuardBandIsRejectedWhole) {
    Target t(W, H, 12, FX_FMT_L8, true, 0, false);
    std::vector<fx_raster_vertex> v = {
        V(-100000 * 16, 10 * 16), V(100000 * 16, 10 * 16), V(20 * 16, 30 * 16),
        V(10 * 16, 10 * 16), V(20 * 16, 10 * 16), V(15 * 16, 100000 * 16),
        V(INT32_MIN, INT32_MIN), V(INT32_MAX, 0), V(0, INT32_MAX),
        V(FX_GUARD_SUB + 1, 0), V(0, 0), V(0, 16 * 20),
    };
    fx_state st;
    fx_state_default(&st);
    st.depth_test = 0;
    t.run([&](fx_context *ctx) {
        fx_set_state(ctx, &st);
        for (size_t i = 0; i < v.size(); i += 3)
            fx_raster_triangle(ctx, &v[i], &v[i + 1], &v[i + 2]);
        fx_raster_line(ctx, &v[0], &v[1]);
        fx_raster_point(ctx, &v[6], 5);
    });
    EXPECT_EQ(count_lit(t), 0);
    // 4 triangles + 1 line + 1 point, each rejected once per band (3 bands, picture loop)
    EXPECT_EQ(fx_context_rejected(&t.ctx), 3u * 6u);
    EXPECT_TRUE(t.guards_ok());
}

TEST(RasterExtreme, GuardBandCornersCoverTheScreen) {
    const int G = FX_GUARD_SUB;
    for (int bh : {H, 5}) {
        Target t(W, H, bh, FX_FMT_L8, false, 0, true);
        fx_state st;
        fx_state_default(&st);
        t.run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            fx_raster_vertex a = V(-G, -G, 255, 0, 0, 255, 0), b = V(G, -G, 0, 255, 0, 255, 0xFFFFFFFFu),
                             c = V(G, G, 0, 0, 255, 255, 0), d = V(-G, G, 255, 255, 255, 255, 12345);
            fx_raster_triangle(ctx, &a, &b, &c);
            fx_raster_triangle(ctx, &a, &c, &d);
        });
        EXPECT_EQ(count_lit(t), W * H);
        EXPECT_EQ(fx_context_rejected(&t.ctx), 0u);
        EXPECT_TRUE(t.guards_ok());
    }
}

TEST(RasterExtreme, DegenerateTrianglesDrawNothing) {
    Target t(W, H, H, FX_FMT_L8, false, 0, true);
    std::vector<fx_raster_vertex> v = {
        V(100, 100), V(100, 100), V(100, 100),          // a point
        V(0, 0), V(300, 200), V(600, 400),              // collinear
        V(-5000, 37), V(7000, 37), V(100, 37),          // horizontal
        V(77, -900), V(77, 3000), V(77, 50),            // vertical
    };
    fx_state st;
    fx_state_default(&st);
    t.run([&](fx_context *ctx) {
        fx_set_state(ctx, &st);
        for (size_t i = 0; i < v.size(); i += 3)
            fx_raster_triangle(ctx, &v[i], &v[i + 1], &v[i + 2]);
    });
    EXPECT_EQ(count_lit(t), 0);
}

TEST(RasterExtreme, SliversAndHugeGradientsStayInTheirPixels) {
    // Long thin triangles with opposite colours at near vertices: coverage stays exact and
    // the colour stays a colour (the walk is modulo 2^32; a degenerate gradient falls back
    // to the provoking vertex).
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> pos(-FX_GUARD_SUB, FX_GUARD_SUB), jit(-2, 2), c(0, 255);
    int bad = 0;
    for (int k = 0; k < 300; k++) {
        fx_raster_vertex a = V(pos(rng), pos(rng), (uint8_t)c(rng), 0, 255, 255, 0xFFFF0000u);
        fx_raster_vertex b = V(pos(rng), pos(rng), 0, (uint8_t)c(rng), 0, 0, 0);
        fx_raster_vertex m = V((a.x + b.x) / 2 + jit(rng), (a.y + b.y) / 2 + jit(rng), 255, 255, 255, 7, 1u << 31);
        Target t(W, H, 9, FX_FMT_RGB888, true, 0, true);
        fx_state st;
        fx_state_default(&st);
        st.blend = k % 3 == 0 ? FX_BLEND_ALPHA : FX_BLEND_OFF;
        st.perspective = k % 2;
        t.run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            fx_raster_triangle(ctx, &a, &m, &b);
        });
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                bool lit = t.frame[(y * W + x) * 3] | t.frame[(y * W + x) * 3 + 1] | t.frame[(y * W + x) * 3 + 2];
                if (lit && !rt::covers(a, m, b, x, y))
                    bad++;
            }
        ASSERT_TRUE(t.guards_ok());
    }
    EXPECT_EQ(bad, 0);
}

TEST(RasterExtreme, EveryFieldAtItsLimits) {
    std::mt19937 rng(17);
    const int32_t coords[] = {-FX_GUARD_SUB, -FX_GUARD_SUB + 1, -1, 0, 1, 7, 8, 9, 15, 16, 17,
                              16 * W, 16 * H, FX_GUARD_SUB - 1, FX_GUARD_SUB};
    const uint32_t zs[] = {0, 1, 0x7FFF, 0xFFFF0000u, 0xFFFFFFFFu, 0x80000000u};
    const fx32 ws[] = {0, -FX_ONE, 1, FX_ONE, INT32_MAX, INT32_MIN, 3};
    for (fx_format fmt : {FX_FMT_RGB565_LE, FX_FMT_RGB565_BE, FX_FMT_RGB888, FX_FMT_MONO1_PAGE}) {
        std::vector<fx_raster_vertex> v;
        for (int i = 0; i < 600; i++) {
            fx_raster_vertex x = V(coords[rng() % 15], coords[rng() % 15], (uint8_t)rng(), (uint8_t)rng(),
                                   (uint8_t)rng(), (uint8_t)rng(), zs[rng() % 6], ws[rng() % 7]);
            v.push_back(x);
        }
        for (int variant = 0; variant < 4; variant++) {
            Target t(W, H, 8, fmt, true, variant & 1 ? 3000 : 0, true);
            fx_state st;
            fx_state_default(&st);
            st.perspective = variant >= 2;
            st.wbuffer = variant == 3;
            st.dither = variant & 1;
            st.blend = (uint8_t)(variant % 3);
            st.depth_func = (uint8_t)(variant * 2);
            t.run([&](fx_context *ctx) { draw_all(ctx, v, st); });
            EXPECT_TRUE(t.guards_ok()) << fmt << " " << variant;
        }
    }
}

TEST(RasterExtreme, BadStateValuesAreSanitised) {
    Target t(W, H, H, FX_FMT_RGB565_LE);
    fx_state st;
    fx_state_default(&st);
    st.depth_func = 200;
    st.blend = 99;
    st.cull = 7;
    t.run([&](fx_context *ctx) {
        fx_set_state(ctx, &st);
        fx_raster_vertex a = V(0, 0), b = V(16 * W, 0), c = V(0, 16 * H);
        fx_raster_triangle(ctx, &a, &b, &c);
    });
    EXPECT_EQ(t.px16(1, 1), 0xFFFF);  // drawn with LEQUAL, no blend, no cull
}

TEST(RasterExtreme, DrawingOutsideAFrameIsIgnored) {
    Target t(W, H, H, FX_FMT_L8, false, 0, false);
    fx_raster_vertex a = V(0, 0), b = V(16 * W, 0), c = V(0, 16 * H);
    fx_raster_triangle(&t.ctx, &a, &b, &c);
    fx_raster_line(&t.ctx, &a, &b);
    fx_raster_point(&t.ctx, &a, 3);
    EXPECT_TRUE(t.events.empty());
    EXPECT_TRUE(t.guards_ok());
    EXPECT_EQ(t.color[0].data()[0], rt::kGuardByte);  // untouched: never even cleared
}

TEST(RasterSetup, GradientsAreAccurate) {
    std::mt19937_64 rng(6);
    long slivers = 0;
    for (int i = 0; i < 200000; i++) {
        int64_t area = (int64_t)(rng() % ((uint64_t)1 << (1 + rng() % 38))) + 1;
        if (rng() & 1)
            area = -area;
        int64_t n = (int64_t)(rng() % ((uint64_t)1 << (rng() % 53))) * ((rng() & 1) ? 1 : -1);
        fx_area_recip r;
        fx__area_recip_init(&r, area);
        long double want = 16.0L * n / area;
        int64_t got = 12345;
        if (!fx__grad(&r, n, &got)) {   // refused only at 2^40 and beyond
            ASSERT_GE(std::fabs((double)want), std::ldexp(1.0, 40) * (1 - 1e-8)) << n << " / " << area;
            ASSERT_EQ(got, 12345);
            slivers++;
            continue;
        }
        ASSERT_LE(std::fabs((double)((long double)got - want)), 0.5 + std::fabs((double)want) * std::ldexp(1.0, -29))
            << n << " / " << area;
    }
    EXPECT_GT(slivers, 1000);   // the test reaches the sliver rule
    // exact where the quotient is: power-of-two areas and numerators
    for (int ka = 0; ka < 37; ka++)
        for (int kn = 0; kn < 52; kn++) {
            fx_area_recip r;
            int64_t g = 0;
            fx__area_recip_init(&r, (int64_t)1 << ka);
            if (kn + 6 - ka >= 29 || kn + 4 < ka)
                continue;
            ASSERT_TRUE(fx__grad(&r, (int64_t)1 << kn, &g));
            ASSERT_EQ(g, (int64_t)1 << (kn + 4 - ka)) << ka << " " << kn;
            fx__area_recip_init(&r, -((int64_t)1 << ka));
            ASSERT_TRUE(fx__grad(&r, (int64_t)3 << kn, &g));
            ASSERT_EQ(g, -((int64_t)3 << (kn + 4 - ka))) << ka << " " << kn;
        }
}
