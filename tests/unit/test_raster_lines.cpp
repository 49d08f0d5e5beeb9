// Lines (Bresenham from the pixel containing v0 up to, not including, the pixel containing
// v1) with interpolated colour and depth, and points (size x size squares).
#include <gtest/gtest.h>

#include <set>

#include "raster_util.h"

using rt::Target;
using rt::V;

namespace {

const int W = 40, H = 30;

fx_state line_state(bool depth = false, uint8_t blend = FX_BLEND_OFF) {
    fx_state st;
    fx_state_default(&st);
    st.depth_test = depth;
    st.blend = blend;
    return st;
}

// The seed's Bresenham: step the minor axis when the error reaches 1/2.
std::set<std::pair<int, int>> reference_line(int x0, int y0, int x1, int y1) {
    std::set<std::pair<int, int>> px;
    long dx = std::abs(x1 - x0), dy = std::abs(y1 - y0);
    int sx = x1 > x0 ? 1 : -1, sy = y1 > y0 ? 1 : -1;
    long n = std::max(dx, dy);
    for (long k = 0; k < n; k++) {
        long minor = dx >= dy ? (2 * k * dy + dx) / (2 * dx) : (2 * k * dx + dy) / (2 * dy);
        int x = dx >= dy ? x0 + sx * (int)k : x0 + sx * (int)minor;
        int y = dx >= dy ? y0 + sy * (int)minor : y0 + sy * (int)k;
        if (x >= 0 && x < W && y >= 0 && y < H)
            px.insert({x, y});
    }
    return px;
}

std::set<std::pair<int, int>> lit(const Target &t) {
    std::set<std::pair<int, int>> px;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            if (t.px8(x, y))
                px.insert({x, y});
    return px;
}

}  // namespace

TEST(RasterLines, HorizontalLineExcludesTheLastPixel) {
    Target t(W, H, H, FX_FMT_L8, false, 0, false);
    t.run([](fx_context *ctx) {
        fx_state st = line_state();
        fx_set_state(ctx, &st);
        fx_raster_vertex a = V(16 * 2 + 8, 16 * 3 + 8), b = V(16 * 9 + 8, 16 * 3 + 8);
        fx_raster_line(ctx, &a, &b);
        fx_raster_vertex c = V(16 * 5 + 3, 16 * 7 + 1), d = V(16 * 5 + 9, 16 * 7 + 12);
        fx_raster_line(ctx, &c, &d);  // same pixel: nothing
    });
    std::set<std::pair<int, int>> want;
    for (int x = 2; x < 9; x++)
        want.insert({x, 3});
    EXPECT_EQ(lit(t), want);
}

TEST(RasterLines, RandomLinesMatchBresenhamInAllOctants) {
    std::mt19937 rng(21);
    std::uniform_int_distribution<int> pos(-16 * 10, 16 * (W + 10));
    for (int k = 0; k < 400; k++) {
        fx_raster_vertex a = V(pos(rng), pos(rng) * H / W), b = V(pos(rng), pos(rng) * H / W);
        for (int bh : {H, 7}) {
            Target t(W, H, bh, FX_FMT_L8, false, 0, false);
            t.run([&](fx_context *ctx) {
                fx_state st = line_state();
                fx_set_state(ctx, &st);
                fx_raster_line(ctx, &a, &b);
            });
            ASSERT_EQ(lit(t), reference_line(a.x >> 4, a.y >> 4, b.x >> 4, b.y >> 4))
                << k << ": (" << a.x << "," << a.y << ") -> (" << b.x << "," << b.y << ") band " << bh;
            ASSERT_TRUE(t.guards_ok());
        }
    }
}

TEST(RasterLines, ColourAndDepthAreInterpolatedAndTested) {
    Target t(W, H, H, FX_FMT_RGB888, false, 0, true);
    t.run([](fx_context *ctx) {
        fx_state st = line_state(true);
        fx_set_state(ctx, &st);
        // a black-to-white ramp over 32 pixels, leftwards
        fx_raster_vertex a = V(16 * 36, 16 * 2, 0, 0, 0), b = V(16 * 4, 16 * 2, 255, 255, 255);
        fx_raster_line(ctx, &a, &b);
        // an occluder at depth 30000 over columns 10..19 of rows 10..14
        fx_raster_vertex p = V(160, 160, 9, 9, 9, 255, 30000u << 16), q = V(320, 160, 9, 9, 9, 255, 30000u << 16),
                         r = V(320, 240, 9, 9, 9, 255, 30000u << 16), s = V(160, 240, 9, 9, 9, 255, 30000u << 16);
        fx_raster_triangle(ctx, &p, &q, &r);
        fx_raster_triangle(ctx, &p, &r, &s);
        // a line crossing it with depth from 20000 (in front) to 40000 (behind)
        fx_raster_vertex c = V(16 * 5, 16 * 12, 200, 0, 0, 255, 20000u << 16),
                         d = V(16 * 25, 16 * 12, 200, 0, 0, 255, 40000u << 16);
        fx_raster_line(ctx, &c, &d);
    });
    for (int k = 0; k < 32; k++) {
        int x = 36 - k;
        int want = (255 * k + 16) / 32;
        EXPECT_NEAR(t.frame[(2 * W + x) * 3], want, 1) << k;
    }
    // Line depth at column x: 20000 + 20000 * (x - 5) / 20; in front of 30000 for x < 15.
    for (int x = 10; x < 20; x++) {
        bool front = 20000 + 20000 * (x - 5) / 20 <= 30000;
        EXPECT_EQ(t.frame[(12 * W + x) * 3], front ? 200 : 9) << x;
    }
    EXPECT_EQ(t.frame[(12 * W + 6) * 3], 200);
}

TEST(RasterPoints, SquaresCentredOnTheVertex) {
    struct Case {
        int x16, y16, size;
        int x0, x1, y0, y1;  // expected pixel ranges [x0, x1) x [y0, y1)
    } cases[] = {
        {16 * 5 + 8, 16 * 5 + 8, 1, 5, 6, 5, 6},
        {16 * 5, 16 * 5, 2, 4, 6, 4, 6},
        {16 * 5 + 8, 16 * 5 + 8, 3, 4, 7, 4, 7},
        {16 * 5 + 7, 16 * 9 + 9, 4, 3, 7, 8, 12},
        {-8, -8, 6, 0, 2, 0, 2},  // clipped at the corner
        {16 * W, 16 * 3, 2, W - 1, W, 2, 4},
    };
    for (const Case &c : cases) {
        Target t(W, H, 8, FX_FMT_L8, true, 0, false);
        t.run([&](fx_context *ctx) {
            fx_state st = line_state();
            fx_set_state(ctx, &st);
            fx_raster_vertex v = V(c.x16, c.y16);
            fx_raster_point(ctx, &v, c.size);
        });
        std::set<std::pair<int, int>> want;
        for (int y = c.y0; y < c.y1; y++)
            for (int x = c.x0; x < c.x1; x++)
                want.insert({x, y});
        EXPECT_EQ(lit(t), want) << c.x16 << "," << c.y16 << " size " << c.size;
        EXPECT_TRUE(t.guards_ok());
    }
}

// The RGB565 targets (both byte orders) store a line's, a point's and a triangle's colour
// exactly: the span loops' packing shortcuts (fx__pack565_top on x86-64) must not reach
// lines, which pack their own values.
TEST(RasterLines, Rgb565LinesPointsAndTrianglesStoreTheSameWord) {
    for (fx_format fmt : {FX_FMT_RGB565_LE, FX_FMT_RGB565_BE})
        for (int c = 0; c < 3; c++) {
            const uint8_t r = (uint8_t)(37 + 80 * c), g = (uint8_t)(201 - 50 * c), b = (uint8_t)(90 + 70 * c);
            const unsigned want = ((r >> 3) << 11) | ((g >> 2) << 5) | (b >> 3);
            Target t(W, H, H, fmt, false, 0, c == 1);
            t.run([&](fx_context *ctx) {
                fx_state st = line_state(c == 1);
                fx_set_state(ctx, &st);
                fx_raster_vertex a = V(16 * 2, 16 * 3, r, g, b), e = V(16 * 37, 16 * 9, r, g, b);
                fx_raster_line(ctx, &a, &e);  // x-major
                fx_raster_vertex f = V(16 * 30, 16 * 12, r, g, b), h = V(16 * 33, 16 * 28, r, g, b);
                fx_raster_line(ctx, &f, &h);  // y-major
                fx_raster_vertex p = V(16 * 4 + 8, 16 * 20 + 8, r, g, b);
                fx_raster_point(ctx, &p, 3);
                fx_raster_vertex q = V(16 * 10, 16 * 14, r, g, b), s = V(16 * 24, 16 * 14, r, g, b),
                                 u = V(16 * 10, 16 * 27, r, g, b);
                fx_raster_triangle(ctx, &q, &s, &u);
            });
            int drawn = 0;
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++) {
                    unsigned v = t.px16(x, y);
                    if (fmt == FX_FMT_RGB565_BE)
                        v = ((v & 0xFFu) << 8) | (v >> 8);
                    if (v == 0)
                        continue;
                    drawn++;
                    ASSERT_EQ(v, want) << "format " << fmt << " colour " << c << " at " << x << "," << y;
                }
            EXPECT_GT(drawn, 140);  // lines 35 + 16, point 9, triangle 91
        }
}
