// Depth test: all eight compare functions with depth write on and off, on overlapping
// quads, through the specialised RGB565 loops and the generic path; depth interpolation.
#include <gtest/gtest.h>

#include <cmath>

#include "raster_util.h"

using rt::Target;
using rt::V;

namespace {

const int W = 12, H = 10;

void quad(fx_context *ctx, const fx_state &st, uint8_t r, uint8_t g, uint8_t b, uint32_t z) {
    fx_set_state(ctx, &st);
    fx_raster_vertex a = V(0, 0, r, g, b, 255, z), c = V(16 * W, 0, r, g, b, 255, z),
                     d = V(16 * W, 16 * H, r, g, b, 255, z), e = V(0, 16 * H, r, g, b, 255, z);
    fx_raster_triangle(ctx, &a, &c, &d);
    fx_raster_triangle(ctx, &a, &d, &e);
}

bool passes(int func, unsigned z, unsigned stored) {
    switch (func) {
    case FX_DEPTH_NEVER: return false;
    case FX_DEPTH_LESS: return z < stored;
    case FX_DEPTH_EQUAL: return z == stored;
    case FX_DEPTH_LEQUAL: return z <= stored;
    case FX_DEPTH_GREATER: return z > stored;
    case FX_DEPTH_NOTEQUAL: return z != stored;
    case FX_DEPTH_GEQUAL: return z >= stored;
    default: return true;
    }
}

}  // namespace

TEST(RasterDepth, AllFunctionsWithWriteOnAndOff) {
    int checked = 0;
    for (fx_format fmt : {FX_FMT_RGB565_LE, FX_FMT_RGB565_BE, FX_FMT_RGB888})
        for (int func = FX_DEPTH_NEVER; func <= FX_DEPTH_ALWAYS; func++)
            for (int write = 0; write < 2; write++)
                for (unsigned zb : {20000u, 30000u, 40000u})
                    for (int shade = 0; shade < 2; shade++) {
                        Target t(W, H, H, fmt);
                        fx_state st;
                        fx_state_default(&st);
                        t.run([&](fx_context *ctx) {
                            st.depth_func = FX_DEPTH_ALWAYS;
                            st.depth_write = 1;
                            quad(ctx, st, 255, 0, 0, 30000u << 16);
                            st.depth_func = (uint8_t)func;
                            st.depth_write = (uint8_t)write;
                            st.shade = (uint8_t)shade;
                            quad(ctx, st, 0, 0, 255, zb << 16);
                        });
                        bool pass = passes(func, zb, 30000);
                        const uint16_t *depth = (const uint16_t *)(const void *)t.depth.data();
                        for (int y = 0; y < H; y++)
                            for (int x = 0; x < W; x++) {
                                bool blue;
                                if (fmt == FX_FMT_RGB888)
                                    blue = t.frame[(y * W + x) * 3 + 2] == 255 && t.frame[(y * W + x) * 3] == 0;
                                else {
                                    uint16_t v = t.px16(x, y);
                                    if (fmt == FX_FMT_RGB565_BE)
                                        v = (uint16_t)(v >> 8 | v << 8);
                                    ASSERT_TRUE(v == 0x001F || v == 0xF800) << v;
                                    blue = v == 0x001F;
                                }
                                ASSERT_EQ(blue, pass) << "fmt " << fmt << " func " << func << " zb " << zb;
                                ASSERT_EQ(depth[y * W + x], pass && write ? zb : 30000u)
                                    << "fmt " << fmt << " func " << func << " write " << write;
                                checked++;
                            }
                        EXPECT_TRUE(t.guards_ok());
                    }
    EXPECT_EQ(checked, 3 * 8 * 2 * 3 * 2 * W * H);
}

TEST(RasterDepth, DepthTestOffDrawsAndWritesNothing) {
    Target t(W, H, H, FX_FMT_RGB565_LE);
    fx_state st;
    fx_state_default(&st);
    st.depth_test = 0;
    t.run([&](fx_context *ctx) {
        quad(ctx, st, 255, 0, 0, 100u << 16);
        quad(ctx, st, 0, 0, 255, 60000u << 16);  // farther, but no test: drawn
    });
    EXPECT_EQ(t.px16(3, 3), 0x001F);
    EXPECT_EQ(((const uint16_t *)(const void *)t.depth.data())[5], 0xFFFF);
}

TEST(RasterDepth, ClearDepthIsConfigurable) {
    Target t(W, H, H, FX_FMT_RGB565_LE);
    fx_set_clear_depth(&t.ctx, 1000);
    fx_state st;
    fx_state_default(&st);
    t.run([&](fx_context *ctx) { quad(ctx, st, 255, 0, 0, 2000u << 16); });  // behind the clear
    EXPECT_EQ(t.px16(3, 3), 0x0000);
    EXPECT_EQ(((const uint16_t *)(const void *)t.depth.data())[7], 1000);
}

// Depth is the plane through the vertices' z, evaluated at pixel centres and rounded.
TEST(RasterDepth, InterpolatedDepthIsTheRoundedPlane) {
    const int w = 64, h = 48;
    std::mt19937 rng(11);
    std::uniform_int_distribution<int> pos(0, 16 * 64), zd(0, 65535 * 16);
    int worst = 0, n = 0;
    for (int k = 0; k < 50; k++) {
        fx_raster_vertex v[3];
        for (auto &x : v)
            x = V(pos(rng), pos(rng) * h / w, 255, 255, 255, 255, (uint32_t)zd(rng) << 12);
        Target t(w, h, h, FX_FMT_RGB565_LE);
        fx_state st;
        fx_state_default(&st);
        st.depth_func = FX_DEPTH_ALWAYS;
        t.run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            fx_raster_triangle(ctx, &v[0], &v[1], &v[2]);
        });
        double x0 = v[0].x, y0 = v[0].y, x1 = v[1].x, y1 = v[1].y, x2 = v[2].x, y2 = v[2].y;
        double area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
        const uint16_t *depth = (const uint16_t *)(const void *)t.depth.data();
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                if (!rt::covers(v[0], v[1], v[2], x, y))
                    continue;
                double px = 16 * x + 8, py = 16 * y + 8;
                double b1 = ((px - x0) * (y2 - y0) - (x2 - x0) * (py - y0)) / area;
                double b2 = ((x1 - x0) * (py - y0) - (px - x0) * (y1 - y0)) / area;
                double z = (v[0].z + b1 * ((double)v[1].z - v[0].z) + b2 * ((double)v[2].z - v[0].z)) / 65536.0;
                int err = std::abs((int)depth[y * w + x] - (int)std::lround(z));
                worst = std::max(worst, err);
                n++;
            }
    }
    EXPECT_GT(n, 5000);
    EXPECT_LE(worst, 1);
}
