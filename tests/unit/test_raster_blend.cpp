// Blending (seed §4.2): off, linear alpha (src a + dst (1 - a), exact at 0 and 255) and
// saturating additive, read back from the band buffer in the target format; flat shading
// takes the provoking (last) vertex's colour.
#include <gtest/gtest.h>

#include "raster_util.h"

using rt::Target;
using rt::V;

namespace {

const int W = 6, H = 5;

void quad(fx_context *ctx, uint8_t blend, uint8_t shade, uint8_t r, uint8_t g, uint8_t b, uint8_t a) {
    fx_state st;
    fx_state_default(&st);
    st.depth_test = 0;
    st.blend = blend;
    st.shade = shade;
    fx_set_state(ctx, &st);
    fx_raster_vertex p = V(0, 0, r, g, b, a), q = V(16 * W, 0, r, g, b, a), s = V(16 * W, 16 * H, r, g, b, a),
                     t = V(0, 16 * H, r, g, b, a);
    fx_raster_triangle(ctx, &p, &q, &s);
    fx_raster_triangle(ctx, &p, &s, &t);
}

unsigned div255(unsigned x) { return (x + 127) / 255; }  // round(x / 255) for these ranges
unsigned alpha(unsigned s, unsigned d, unsigned a) { return div255(s * a + d * (255 - a)); }
unsigned expand5(unsigned v) { return v << 3 | v >> 2; }
unsigned expand6(unsigned v) { return v << 2 | v >> 4; }

}  // namespace

TEST(RasterBlend, AlphaAndAdditiveOnRgb888AreExact) {
    for (unsigned a : {0u, 1u, 77u, 128u, 200u, 254u, 255u}) {
        Target t(W, H, H, FX_FMT_RGB888, false, 0, false);
        fx_set_clear_color(&t.ctx, 10, 20, 30);
        t.run([&](fx_context *ctx) { quad(ctx, FX_BLEND_ALPHA, FX_SHADE_GOURAUD, 200, 100, 50, (uint8_t)a); });
        EXPECT_EQ(t.frame[0], alpha(200, 10, a)) << a;
        EXPECT_EQ(t.frame[1], alpha(100, 20, a)) << a;
        EXPECT_EQ(t.frame[2], alpha(50, 30, a)) << a;
        if (a == 255) {
            EXPECT_EQ(t.frame[0], 200);
        }
        if (a == 0) {
            EXPECT_EQ(t.frame[0], 10);
        }
    }
    Target t(W, H, H, FX_FMT_RGB888, false, 0, false);
    fx_set_clear_color(&t.ctx, 100, 200, 30);
    t.run([&](fx_context *ctx) { quad(ctx, FX_BLEND_ADD, FX_SHADE_FLAT, 200, 100, 50, 0); });
    EXPECT_EQ(t.frame[0], 255);
    EXPECT_EQ(t.frame[1], 255);
    EXPECT_EQ(t.frame[2], 80);
    // 128 alpha: (200*128 + 10*127) / 255 = 105.37 -> 105
    EXPECT_EQ(alpha(200, 10, 128), 105u);
}

TEST(RasterBlend, Rgb565LoopsBlendTheUnpackedDestination) {
    for (fx_format fmt : {FX_FMT_RGB565_LE, FX_FMT_RGB565_BE})
        for (uint8_t shade : {(uint8_t)FX_SHADE_GOURAUD, (uint8_t)FX_SHADE_FLAT}) {
            // clear (10, 20, 30) in 565: r5 1, g6 5, b5 3 -> unpacked (8, 20, 24)
            Target ta(W, H, H, fmt, false, 0, false), tb(W, H, H, fmt, false, 0, false),
                tc(W, H, H, fmt, false, 0, false);
            for (Target *t : {&ta, &tb, &tc})
                fx_set_clear_color(&t->ctx, 10, 20, 30);
            ta.run([&](fx_context *ctx) { quad(ctx, FX_BLEND_ALPHA, shade, 200, 100, 50, 96); });
            tb.run([&](fx_context *ctx) { quad(ctx, FX_BLEND_ADD, shade, 250, 250, 50, 96); });
            tc.run([&](fx_context *ctx) { quad(ctx, FX_BLEND_OFF, shade, 200, 100, 50, 0); });
            auto get = [&](const Target &t) {
                uint16_t v = t.px16(2, 2);
                return fmt == FX_FMT_RGB565_BE ? (uint16_t)(v >> 8 | v << 8) : v;
            };
            unsigned r = alpha(200, expand5(1), 96), g = alpha(100, expand6(5), 96), b = alpha(50, expand5(3), 96);
            EXPECT_EQ(get(ta), (r >> 3) << 11 | (g >> 2) << 5 | (b >> 3)) << fmt;
            unsigned ar = 255, ag = 255, ab = 50 + 24;
            EXPECT_EQ(get(tb), (ar >> 3) << 11 | (ag >> 2) << 5 | (ab >> 3)) << fmt;
            EXPECT_EQ(get(tc), (200 >> 3) << 11 | (100 >> 2) << 5 | (50 >> 3)) << fmt;
        }
}

TEST(RasterBlend, BlendingAppliesOnEveryFormat) {
    // MONO1 reads back 0 or 255: black over white at alpha 128 gives 127 (off), at 100 gives
    // 155 (on).
    for (unsigned a : {100u, 128u}) {
        Target m(8, 8, 8, FX_FMT_MONO1_PAGE, false, 0, false);
        fx_set_clear_color(&m.ctx, 255, 255, 255);
        m.run([&](fx_context *ctx) { quad(ctx, FX_BLEND_ALPHA, FX_SHADE_FLAT, 0, 0, 0, (uint8_t)a); });
        EXPECT_EQ(m.frame[2], a == 100 ? 0xFF : 0xE0) << a;  // quad rows 0..4, clear below
        EXPECT_EQ(m.frame[7], 0xFF) << a;                    // column 7 is outside (W = 6)
    }
    for (fx_format fmt : {FX_FMT_RGB332, FX_FMT_L8}) {
        Target t(8, 8, 8, fmt, false, 0, false);
        fx_set_clear_color(&t.ctx, 0, 0, 0);
        // two additive quads of grey 70: L8 gives 140
        t.run([&](fx_context *ctx) {
            quad(ctx, FX_BLEND_ADD, FX_SHADE_GOURAUD, 70, 70, 70, 255);
            quad(ctx, FX_BLEND_ADD, FX_SHADE_GOURAUD, 70, 70, 70, 255);
        });
        if (fmt == FX_FMT_L8) {
            EXPECT_EQ(t.frame[9], 140);
        }
        if (fmt == FX_FMT_RGB332) {
            // 70 -> 332 (2, 2, 1) -> unpacked (73, 73, 85); + 70 -> (143, 143, 155) -> (4, 4, 2)
            EXPECT_EQ(t.frame[9], 4 << 5 | 4 << 2 | 2);
        }
    }
}

TEST(RasterBlend, FlatShadingTakesTheLastVertex) {
    Target t(16, 16, 16, FX_FMT_RGB888, false, 0, false);
    t.run([&](fx_context *ctx) {
        fx_state st;
        fx_state_default(&st);
        st.depth_test = 0;
        st.shade = FX_SHADE_FLAT;
        fx_set_state(ctx, &st);
        fx_raster_vertex a = V(0, 0, 255, 0, 0), b = V(16 * 16, 0, 0, 255, 0), c = V(0, 16 * 16, 1, 2, 3);
        fx_raster_triangle(ctx, &a, &b, &c);
    });
    for (int i = 0; i < 4; i++) {
        int px = (i * 3) * 3;
        EXPECT_EQ(t.frame[px], 1);
        EXPECT_EQ(t.frame[px + 1], 2);
        EXPECT_EQ(t.frame[px + 2], 3);
    }
}
