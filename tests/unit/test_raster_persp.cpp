// Perspective-correct colour (a/w, 1/w interpolated, divided every state.persp_step
// pixels) and the w-buffer (depth linear in view distance), against double-precision
// formulas; the w-buffer's gain over the z-buffer on distant near-coplanar surfaces.
#include <gtest/gtest.h>

#include <cmath>

#include "raster_util.h"

using rt::Target;
using rt::V;

namespace {

const int W = 96, H = 64;

struct Bary {
    double b0, b1, b2;
};
Bary bary(const fx_raster_vertex *v, double px, double py) {
    double x0 = v[0].x, y0 = v[0].y, x1 = v[1].x, y1 = v[1].y, x2 = v[2].x, y2 = v[2].y;
    double area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    double b1 = ((px - x0) * (y2 - y0) - (x2 - x0) * (py - y0)) / area;
    double b2 = ((x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)) / area;
    return {1 - b1 - b2, b1, b2};
}

}  // namespace

TEST(RasterPerspective, ColourIsPerspectiveCorrect) {
    std::mt19937 rng(8);
    std::uniform_int_distribution<int> pos(-200, 16 * W + 200), col(0, 255), wq(FX_ONE / 2, 2 * FX_ONE);
    double worst = 0, worst_affine = 0;
    long n = 0;
    for (int k = 0; k < 60; k++) {
        fx_raster_vertex v[3];
        for (auto &x : v)
            x = V(pos(rng), pos(rng) * H / W, (uint8_t)col(rng), (uint8_t)col(rng), (uint8_t)col(rng), 255, 0, wq(rng));
        Target t(W, H, 16, FX_FMT_RGB888, false, 0, false), ta(W, H, H, FX_FMT_RGB888, false, 0, false);
        fx_state st;
        fx_state_default(&st);
        st.depth_test = 0;
        st.perspective = 1;
        t.run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            fx_raster_triangle(ctx, &v[0], &v[1], &v[2]);
        });
        st.perspective = 0;
        ta.run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            fx_raster_triangle(ctx, &v[0], &v[1], &v[2]);
        });
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                if (!rt::covers(v[0], v[1], v[2], x, y))
                    continue;
                Bary b = bary(v, 16 * x + 8, 16 * y + 8);
                double q0 = b.b0 * FX_ONE / v[0].w, q1 = b.b1 * FX_ONE / v[1].w, q2 = b.b2 * FX_ONE / v[2].w;
                double red = (q0 * v[0].r + q1 * v[1].r + q2 * v[2].r) / (q0 + q1 + q2);
                worst = std::max(worst, std::fabs(t.frame[(y * W + x) * 3] - red));
                worst_affine = std::max(worst_affine, std::fabs(ta.frame[(y * W + x) * 3] - red));
                n++;
            }
    }
    EXPECT_GT(n, 20000);
    // Exact every 8 px, linear between: w ratios up to 4 stay within a few units (the
    // oracle conformance suite also checks the implementation against that chunk model).
    EXPECT_LE(worst, 6.0);          // fx_render.h's stated bound
    EXPECT_LE(worst, 4.8);          // measured 4.52
    EXPECT_GT(worst_affine, 20.0);  // the test can tell affine from perspective
    EXPECT_GT(worst_affine, 37.0);  // measured 39.75
    RecordProperty("worst_perspective", (int)(worst * 100));
    RecordProperty("worst_affine", (int)(worst_affine * 100));
}

TEST(RasterPerspective, EqualWMatchesAffine) {
    fx_raster_vertex v[3] = {V(10, 20, 255, 0, 0, 255, 0, 3 * FX_ONE), V(1400, 300, 0, 255, 0, 255, 0, 3 * FX_ONE),
                             V(300, 900, 0, 0, 255, 255, 0, 3 * FX_ONE)};
    Target a(W, H, H, FX_FMT_RGB888, false, 0, false), p(W, H, H, FX_FMT_RGB888, false, 0, false);
    fx_state st;
    fx_state_default(&st);
    st.depth_test = 0;
    for (Target *t : {&a, &p}) {
        st.perspective = t == &p;
        t->run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            fx_raster_triangle(ctx, &v[0], &v[1], &v[2]);
        });
    }
    int worst = 0;
    for (size_t i = 0; i < a.frame.size(); i++)
        worst = std::max(worst, std::abs(a.frame[i] - p.frame[i]));
    EXPECT_LE(worst, 1);
}

TEST(RasterWBuffer, DepthIsLinearInViewDistance) {
    const fx32 near_w = FX_ONE, far_w = 50 * FX_ONE;
    std::mt19937 rng(9);
    std::uniform_int_distribution<int> pos(0, 16 * W), wq(FX_ONE, 50 * FX_ONE);
    double worst = 0;
    long n = 0;
    for (int k = 0; k < 40; k++) {
        fx_raster_vertex v[3];
        for (auto &x : v)
            x = V(pos(rng), pos(rng) * H / W, 255, 255, 255, 255, 0, wq(rng));
        Target t(W, H, H, FX_FMT_RGB565_LE);
        ASSERT_EQ(fx_set_wbuffer_range(&t.ctx, near_w, far_w), FX_OK);
        fx_state st;
        fx_state_default(&st);
        st.wbuffer = 1;
        st.depth_func = FX_DEPTH_ALWAYS;
        t.run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            fx_raster_triangle(ctx, &v[0], &v[1], &v[2]);
        });
        const uint16_t *depth = (const uint16_t *)(const void *)t.depth.data();
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                if (!rt::covers(v[0], v[1], v[2], x, y))
                    continue;
                Bary b = bary(v, 16 * x + 8, 16 * y + 8);
                double invw = b.b0 / v[0].w + b.b1 / v[1].w + b.b2 / v[2].w;
                double w = 1 / invw;
                double want = (w - near_w) / (double)(far_w - near_w) * 65535;
                worst = std::max(worst, std::fabs(depth[y * W + x] - want));
                n++;
            }
    }
    EXPECT_GT(n, 10000);
    // Linear between exact values (every 8 px, or fewer where 1/w changes fast): the error
    // is the curvature of 1/(1/w) over a run, a small fraction of one percent of the range.
    EXPECT_LE(worst, 24.0);
    Target t(8, 8, 8, FX_FMT_L8);
    EXPECT_EQ(fx_set_wbuffer_range(&t.ctx, FX_ONE, FX_ONE), FX_ERR_RANGE);
    EXPECT_EQ(fx_set_wbuffer_range(&t.ctx, -1, FX_ONE), FX_ERR_RANGE);
}

// Two parallel walls 80 and 80.05 units from a camera with near 0.5 and far 100: at 16 bits
// the z-buffer (depth ~ 1/w) cannot separate them, the w-buffer can.
TEST(RasterWBuffer, SeparatesDistantSurfacesTheZBufferCannot) {
    const double n = 0.5, f = 100.0;
    auto zbuf = [&](double w) {  // GL window depth in buffer units, Q16.16
        double ndc = (f + n) / (f - n) - 2 * f * n / ((f - n) * w);
        return (uint32_t)std::lround((ndc * 0.5 + 0.5) * 65535.0 * 65536.0);
    };
    int wrong[2] = {0, 0};
    for (int mode = 0; mode < 2; mode++) {
        Target t(W, H, H, FX_FMT_RGB565_LE);
        fx_set_wbuffer_range(&t.ctx, (fx32)(n * FX_ONE), (fx32)(f * FX_ONE));
        fx_state st;
        fx_state_default(&st);
        st.wbuffer = (uint8_t)mode;
        st.depth_func = FX_DEPTH_LESS;
        t.run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            // near wall (red) drawn after the far wall (blue); both slanted slightly
            for (int wall = 1; wall >= 0; wall--) {
                double d0 = 80.0 + 0.05 * wall, d1 = 80.6 + 0.05 * wall;
                uint8_t r = wall ? 0 : 255, b = wall ? 255 : 0;
                fx_raster_vertex a = V(0, 0, r, 0, b, 255, zbuf(d0), (fx32)(d0 * FX_ONE));
                fx_raster_vertex c = V(16 * W, 0, r, 0, b, 255, zbuf(d1), (fx32)(d1 * FX_ONE));
                fx_raster_vertex e = V(16 * W, 16 * H, r, 0, b, 255, zbuf(d1), (fx32)(d1 * FX_ONE));
                fx_raster_vertex g = V(0, 16 * H, r, 0, b, 255, zbuf(d0), (fx32)(d0 * FX_ONE));
                fx_raster_triangle(ctx, &a, &c, &e);
                fx_raster_triangle(ctx, &a, &e, &g);
            }
        });
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++)
                wrong[mode] += t.px16(x, y) != 0xF800;  // the near (red) wall must win
    }
    EXPECT_GT(wrong[0], 4400) << "z-buffer";  // z-fighting: measured 4608 of 6144
    EXPECT_EQ(wrong[1], 0) << "w-buffer";
    RecordProperty("zbuffer_wrong_pixels", wrong[0]);
    RecordProperty("wbuffer_wrong_pixels", wrong[1]);
}
