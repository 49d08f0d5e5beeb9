// Coverage of the span rasteriser against a brute-force edge-function reference
// (raster_util.h), and watertightness: meshes drawn with additive blending hit every
// covered pixel exactly once.
#include <gtest/gtest.h>

#include <cmath>

#include "raster_util.h"

using rt::Target;
using rt::V;

namespace {

fx_state flat_state(uint8_t blend = FX_BLEND_OFF) {
    fx_state st;
    fx_state_default(&st);
    st.depth_test = 0;
    st.blend = blend;
    return st;
}

// Count of pixels where the L8 target differs from the reference coverage (255 in / 0 out).
int coverage_mismatches(std::mt19937 &rng, int count, int range_lo, int range_hi, int w, int h,
                        long *covered) {
    std::uniform_int_distribution<int> d(range_lo, range_hi);
    int bad = 0;
    *covered = 0;
    for (int k = 0; k < count; k++) {
        fx_raster_vertex a = V(d(rng), d(rng)), b = V(d(rng), d(rng)), c = V(d(rng), d(rng));
        if (k % 3 == 0) {  // on the pixel grid, or at pixel centres, to exercise the ties
            a.x &= ~15, a.y &= ~15, b.x = (b.x & ~15) | 8, c.y &= ~15;
        }
        Target t(w, h, h, FX_FMT_L8, false, 0, false);
        fx_state st = flat_state();
        fx_set_state(&t.ctx, &st);
        t.run([&](fx_context *ctx) { fx_raster_triangle(ctx, &a, &b, &c); });
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                bool want = rt::covers(a, b, c, x, y);
                bool got = t.px8(x, y) != 0;
                bad += want != got;
                *covered += want;
            }
        EXPECT_TRUE(t.guards_ok());
    }
    return bad;
}

}  // namespace

TEST(RasterCoverage, RandomTrianglesMatchEdgeFunctions) {
    std::mt19937 rng(1234);
    long covered;
    EXPECT_EQ(coverage_mismatches(rng, 600, -80, 64 * 16 + 80, 64, 48, &covered), 0);
    EXPECT_GT(covered, 100000);
}

TEST(RasterCoverage, TinyTrianglesMatchEdgeFunctions) {
    std::mt19937 rng(99);
    long covered;
    EXPECT_EQ(coverage_mismatches(rng, 1500, 8 * 16, 8 * 16 + 60, 24, 24, &covered), 0);
    EXPECT_GT(covered, 1000);
}

TEST(RasterCoverage, HugeTrianglesMatchEdgeFunctions) {
    std::mt19937 rng(7);
    long covered;
    EXPECT_EQ(coverage_mismatches(rng, 200, -8000 * 16, 8000 * 16, 40, 30, &covered), 0);
    EXPECT_GT(covered, 10000);
}

// A grid of quads split into triangles with alternating diagonals, vertices jittered off
// the pixel grid, plus a fan around a centre: each covered pixel must be hit once.
TEST(RasterWatertight, GridAndFanWithAdditiveBlendingHitEveryPixelOnce) {
    const int W = 96, H = 80;
    for (int variant = 0; variant < 2; variant++) {
        Target t(W, H, 16, FX_FMT_L8, false, 0, false);
        fx_state st = flat_state(FX_BLEND_ADD);
        fx_set_state(&t.ctx, &st);
        std::mt19937 rng(5 + variant);
        std::uniform_int_distribution<int> jit(-7, 7);
        std::vector<fx_raster_vertex> vs;
        const int N = 8;
        if (variant == 0) {
            for (int j = 0; j <= N; j++)
                for (int i = 0; i <= N; i++) {
                    int x = 16 * (4 + i * 11) + (i % N ? jit(rng) * 3 : 0);
                    int y = 16 * (4 + j * 9) + (j % N ? jit(rng) * 3 : 0);
                    vs.push_back(V(x, y, 1, 1, 1));
                }
        }
        t.run([&](fx_context *ctx) {
            if (variant == 0) {
                for (int j = 0; j < N; j++)
                    for (int i = 0; i < N; i++) {
                        const fx_raster_vertex &a = vs[j * (N + 1) + i], &b = vs[j * (N + 1) + i + 1];
                        const fx_raster_vertex &c = vs[(j + 1) * (N + 1) + i],
                                               &d = vs[(j + 1) * (N + 1) + i + 1];
                        if ((i + j) & 1) {
                            fx_raster_triangle(ctx, &a, &b, &d);
                            fx_raster_triangle(ctx, &a, &d, &c);
                        } else {
                            fx_raster_triangle(ctx, &a, &b, &c);
                            fx_raster_triangle(ctx, &b, &d, &c);
                        }
                    }
            } else {
                fx_raster_vertex c = V(16 * 48 + 5, 16 * 40 + 3, 1, 1, 1);
                const int K = 37;
                for (int k = 0; k < K; k++) {
                    auto at = [&](int i) {
                        static const int rx[37] = {0};
                        (void)rx;
                        double ang = 2 * 3.14159265358979 * (i % K) / K;
                        return V((int)(16 * 48 + 16 * 38 * std::cos(ang)),
                                 (int)(16 * 40 + 16 * 34 * std::sin(ang)), 1, 1, 1);
                    };
                    fx_raster_vertex p = at(k), q = at(k + 1);
                    fx_raster_triangle(ctx, &c, &p, &q);
                }
            }
        });
        int hit = 0, twice = 0;
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                hit += t.px8(x, y) >= 1;
                twice += t.px8(x, y) > 1;
            }
        EXPECT_GT(hit, 2000) << "variant " << variant;
        EXPECT_EQ(twice, 0) << "variant " << variant;
        // No holes inside the grid's outer rectangle / the fan's inscribed square.
        int holes = 0;
        if (variant == 0) {
            for (int y = 4 + 1; y < 4 + 9 * N - 1; y++)
                for (int x = 4 + 1; x < 4 + 11 * N - 1; x++)
                    holes += t.px8(x, y) == 0;
        } else {
            for (int y = 40 - 20; y < 40 + 20; y++)
                for (int x = 48 - 20; x < 48 + 20; x++)
                    holes += t.px8(x, y) == 0;
        }
        EXPECT_EQ(holes, 0) << "variant " << variant;
    }
}
