// Exact mode (fx_state.persp_step = 1): every interpolated value perspective-correct at
// every pixel. Colour within one 8-bit step of the double-precision reference (untextured,
// and through the textured path), texel coordinates within 1/16 texel (a texture whose
// texels name their own coordinates shows which one each pixel sampled), and the textured
// path honouring the w-buffer. The chunked modes (8, 16) are measured against the same
// reference and bounded as measured.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fixel/fx_texture.h"
#include "raster_util.h"

using rt::Target;
using rt::V;

namespace {

const int W = 96, H = 64;

struct Ref {
    double b0, b1, b2;  // perspective-correct barycentrics at a pixel centre
};

// Perspective-correct barycentrics of the pixel centre (px, py): screen barycentrics of the
// snapped vertices weighted by 1/w, as GL defines them.
Ref ref_at(const fx_raster_vertex *v, int px, int py) {
    double x0 = v[0].x, y0 = v[0].y, x1 = v[1].x, y1 = v[1].y, x2 = v[2].x, y2 = v[2].y;
    double X = 16.0 * px + 8, Y = 16.0 * py + 8;
    double area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0);
    double s1 = ((X - x0) * (y2 - y0) - (x2 - x0) * (Y - y0)) / area;
    double s2 = ((x1 - x0) * (Y - y0) - (X - x0) * (y1 - y0)) / area;
    double s0 = 1 - s1 - s2;
    double q0 = s0 / v[0].w, q1 = s1 / v[1].w, q2 = s2 / v[2].w, q = q0 + q1 + q2;
    return {q0 / q, q1 / q, q2 / q};
}

fx_raster_vertex random_vertex(std::mt19937 &rng, int wmax_ratio) {
    std::uniform_int_distribution<int> pos(-100, 16 * W + 100), col(0, 255);
    std::uniform_real_distribution<double> lw(0, std::log2((double)wmax_ratio));
    fx32 w = (fx32)std::lround(FX_ONE / 2 * std::exp2(lw(rng)));
    return V(pos(rng), pos(rng) * H / W, (uint8_t)col(rng), (uint8_t)col(rng), (uint8_t)col(rng), 255, 0, w);
}

struct ColourError {
    double worst = 0;
    long pixels = 0;
};

// Untextured (texture == nullptr) or through a white L8 texture with MODULATE.
ColourError colour_error(int persp_step, int wratio, uint64_t seed, const fx_texture *tex) {
    std::mt19937 rng((unsigned)seed);
    ColourError e;
    for (int k = 0; k < 80; k++) {
        fx_raster_vertex v[3];
        for (auto &x : v)
            x = random_vertex(rng, wratio);
        Target t(W, H, 16, FX_FMT_RGB888, false, 0, false);
        fx_state st;
        fx_state_default(&st);
        st.depth_test = 0;
        st.perspective = 1;
        st.persp_step = (uint8_t)persp_step;
        fx_sampler sm{};
        sm.wrap_u = sm.wrap_v = FX_WRAP_REPEAT;
        t.run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            if (tex)
                fx_bind_texture(ctx, tex, &sm);
            fx_raster_triangle(ctx, &v[0], &v[1], &v[2]);
        });
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                if (!rt::covers(v[0], v[1], v[2], x, y))
                    continue;
                Ref b = ref_at(v, x, y);
                const uint8_t *px = &t.frame[(size_t)y * t.band_stride + 3 * (size_t)x];
                double want[3] = {b.b0 * v[0].r + b.b1 * v[1].r + b.b2 * v[2].r,
                                  b.b0 * v[0].g + b.b1 * v[1].g + b.b2 * v[2].g,
                                  b.b0 * v[0].b + b.b1 * v[1].b + b.b2 * v[2].b};
                for (int c = 0; c < 3; c++)
                    e.worst = std::max(e.worst, std::fabs(px[c] - want[c]));
                e.pixels++;
            }
    }
    return e;
}

TEST(ExactMode, ColourWithinOneStepOfTheReference) {
    static const uint8_t white[4] = {255, 255, 255, 255};
    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_L8, 2, 2, white, nullptr), FX_OK);
    for (int wratio : {4, 64}) {
        ColourError plain = colour_error(1, wratio, 21 + wratio, nullptr);
        ColourError textured = colour_error(1, wratio, 21 + wratio, &tex);
        std::printf("[ exact ] w ratio %d: worst colour error %.3f untextured, %.3f textured (%ld px)\n", wratio,
                    plain.worst, textured.worst, plain.pixels);
        EXPECT_GT(plain.pixels, 30000);
        // one 8-bit step asked; measured 0.500: every pixel is the reference rounded
        EXPECT_LE(plain.worst, 0.55) << wratio;
        EXPECT_LE(textured.worst, 0.55) << wratio;
    }
}

// Chunked modes follow their model: along every span the values at its first pixel, every
// persp_step pixels after it and at its last pixel are the exact mode's (the same divide),
// and between two such samples each channel lies between theirs (linear steps).
TEST(ExactMode, ChunksAreExactAtTheirSamplesAndLinearBetween) {
    std::mt19937 rng(9);
    long samples = 0, between = 0;
    int worst_dev = 0;
    for (int k = 0; k < 120; k++) {
        fx_raster_vertex v[3];
        for (auto &x : v)
            x = random_vertex(rng, 16);
        for (int step : {2, 8, 16}) {
            std::vector<uint8_t> f[2];
            for (int exact = 0; exact < 2; exact++) {
                Target t(W, H, 16, FX_FMT_RGB888, false, 0, false);
                fx_state st;
                fx_state_default(&st);
                st.depth_test = 0;
                st.perspective = 1;
                st.persp_step = (uint8_t)(exact ? 1 : step);
                t.run([&](fx_context *ctx) {
                    fx_set_state(ctx, &st);
                    fx_raster_triangle(ctx, &v[0], &v[1], &v[2]);
                });
                f[exact] = t.frame;
            }
            const int stride = 3 * W;
            for (int y = 0; y < H; y++) {
                int x0 = -1, x1 = -1;
                for (int x = 0; x < W; x++)
                    if (rt::covers(v[0], v[1], v[2], x, y)) {
                        if (x0 < 0)
                            x0 = x;
                        x1 = x;
                    }
                if (x0 < 0)
                    continue;
                for (int c = 0; c < 3; c++) {
                    int prev = x0;
                    for (int x = x0; x <= x1; x++) {
                        bool sample = (x - x0) % step == 0 || x == x1;
                        int got = f[0][y * stride + 3 * x + c], want = f[1][y * stride + 3 * x + c];
                        if (sample) {
                            ASSERT_NEAR(got, want, 1) << "step " << step << " triangle " << k << " at " << x << "," << y;
                            samples++;
                            int a = f[0][y * stride + 3 * prev + c];
                            for (int xx = prev + 1; xx < x; xx++) {
                                int m = f[0][y * stride + 3 * xx + c];
                                ASSERT_GE(m, std::min(a, got) - 1) << "step " << step << " at " << xx << "," << y;
                                ASSERT_LE(m, std::max(a, got) + 1) << "step " << step << " at " << xx << "," << y;
                                worst_dev = std::max(worst_dev, std::abs(m - f[1][y * stride + 3 * xx + c]));
                                between++;
                            }
                            prev = x;
                        }
                    }
                }
            }
        }
    }
    std::printf("[ exact ] chunk samples %ld, pixels between %ld, largest deviation from exact between "
                "samples %d\n", samples, between, worst_dev);
    EXPECT_GT(samples, 10000);
    EXPECT_GT(between, 10000);
    EXPECT_GT(worst_dev, 1);  // the chunks are measurably not exact: the model check has teeth
}

// A 256 x 256 RGB565 texture whose texel (x, y) is the word (y << 8) | x, drawn REPLACE,
// nearest, repeat: each pixel's colour word names the texel it sampled.
struct TexelCheck {
    long pixels = 0, wrong = 0;
    double worst = 0;  // the largest distance of a sampled texel from the reference point
};

TexelCheck texel_check(int persp_step, uint64_t seed) {
    static std::vector<uint16_t> ids(256 * 256);
    for (int i = 0; i < 256 * 256; i++)
        ids[i] = (uint16_t)i;
    fx_texture tex;
    EXPECT_EQ(fx_texture_init(&tex, FX_TEX_RGB565, 256, 256, ids.data(), nullptr), FX_OK);
    fx_sampler sm{};
    sm.wrap_u = sm.wrap_v = FX_WRAP_REPEAT;
    std::mt19937 rng((unsigned)seed);
    std::uniform_real_distribution<double> uv(-3, 3);
    TexelCheck c;
    for (int k = 0; k < 80; k++) {
        fx_raster_vertex v[3];
        double us[3], vs[3];
        for (int i = 0; i < 3; i++) {
            v[i] = random_vertex(rng, 16);
            us[i] = uv(rng);
            vs[i] = uv(rng);
            v[i].u = (fx32)std::lround(us[i] * FX_ONE);
            v[i].v = (fx32)std::lround(vs[i] * FX_ONE);
            us[i] = v[i].u / 65536.0;
            vs[i] = v[i].v / 65536.0;
        }
        Target t(W, H, 16, FX_FMT_RGB565_LE, false, 0, false);
        fx_state st;
        fx_state_default(&st);
        st.depth_test = 0;
        st.texenv = FX_TEXENV_REPLACE;
        st.persp_step = (uint8_t)persp_step;
        t.run([&](fx_context *ctx) {
            fx_set_state(ctx, &st);
            fx_bind_texture(ctx, &tex, &sm);
            fx_raster_triangle(ctx, &v[0], &v[1], &v[2]);
        });
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                if (!rt::covers(v[0], v[1], v[2], x, y))
                    continue;
                Ref b = ref_at(v, x, y);
                double U = 256 * (b.b0 * us[0] + b.b1 * us[1] + b.b2 * us[2]);
                double Vv = 256 * (b.b0 * vs[0] + b.b1 * vs[1] + b.b2 * vs[2]);
                uint16_t got = t.px16(x, y);
                int tx = got & 255, ty = got >> 8;
                // distance (mod 256) from the reference point to the sampled texel's square
                auto dist = [](double c, int t) {
                    double f = c - 256 * std::floor(c / 256), best = 1e9;  // 0 .. 256
                    for (int lo = t - 256; lo <= t + 256; lo += 256)
                        best = std::min(best, f < lo ? lo - f : f >= lo + 1 ? f - (lo + 1) : 0.0);
                    return best;
                };
                double d = std::max(dist(U, tx), dist(Vv, ty));
                c.worst = std::max(c.worst, d);
                c.wrong += d > 1.0 / 16;
                c.pixels++;
            }
    }
    return c;
}

TEST(ExactMode, TexelCoordinatesWithinOneSixteenthOfATexel) {
    TexelCheck e = texel_check(1, 33);
    std::printf("[ exact ] persp_step 1: %ld px, sampled texel at most %.4f texel from the reference\n", e.pixels,
                e.worst);
    EXPECT_GT(e.pixels, 30000);
    EXPECT_EQ(e.wrong, 0);            // within 1/16 texel, as asked
    EXPECT_LE(e.worst, 0.0005);       // measured 0.0000 (below 1/65536 texel)
    TexelCheck e8 = texel_check(8, 33);
    std::printf("[ exact ] persp_step 8: %ld px beyond 1/16 texel\n", e8.wrong);
    EXPECT_GT(e8.wrong, 100);  // chunks are not exact: the measure can tell
}

TEST(ExactMode, TexturedPathHonoursTheWBuffer) {
    // The same triangles with and without a texture bound: identical depth buffers.
    std::mt19937 rng(5);
    static const uint8_t white[4] = {255, 255, 255, 255};
    fx_texture tex;
    ASSERT_EQ(fx_texture_init(&tex, FX_TEX_L8, 2, 2, white, nullptr), FX_OK);
    fx_sampler sm{};
    for (int k = 0; k < 40; k++) {
        fx_raster_vertex v[3];
        for (auto &x : v) {
            x = random_vertex(rng, 64);
            x.z = (uint32_t)rng() % (65535u << 16);
        }
        std::vector<uint8_t> depth[2];
        for (int textured = 0; textured < 2; textured++) {
            Target t(W, H, H, FX_FMT_RGB565_LE, false, 0, true);
            fx_state st;
            fx_state_default(&st);
            st.wbuffer = 1;
            t.run([&](fx_context *ctx) {
                fx_set_state(ctx, &st);
                fx_set_wbuffer_range(ctx, FX_ONE / 4, 64 * FX_ONE);
                if (textured)
                    fx_bind_texture(ctx, &tex, &sm);
                fx_raster_triangle(ctx, &v[0], &v[1], &v[2]);
            });
            depth[textured].assign(t.depth.data(), t.depth.data() + (size_t)W * H * 2);
        }
        ASSERT_EQ(depth[0], depth[1]) << k;
    }
}

}  // namespace
