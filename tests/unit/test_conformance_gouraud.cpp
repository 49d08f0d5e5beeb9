// Colour interpolation against the oracle: Gouraud (seed §4.1, screen-space barycentrics)
// on an RGB888 target must round to nearest: PSNR at the 8-bit limit (>= 58.5 dB), a max
// channel error <= 2 and no mean (signed) error, on interior pixels (centre >= 1 px inside
// every edge) and on all covered ones; a hand-computed plane must come out exactly rounded.
// Perspective-correct colour (w != 1) is held to the bounds stated below. Flat shading
// must give exactly the last vertex's colour.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "core_harness.h"
#include "reference/fxref.h"

using namespace fxref;

namespace {

constexpr int kW = 128, kH = 96;

struct Stats {
    double sq = 0, sum = 0;  // squared and signed (fixel - oracle) channel errors
    long n = 0;
    int max_err = 0;
    long over2 = 0, over8 = 0;  // pixels with a channel error > 2 levels, > 8 levels
    double psnr() const { return n ? 10 * std::log10(255.0 * 255.0 / (sq / (3.0 * n))) : 0; }
    void add(const glm::dvec3 &ref, const uint8_t *got) {
        int px_err = 0;
        for (int c = 0; c < 3; ++c) {
            double e = ref[c] - got[c];
            sq += e * e;
            sum -= e;
            px_err = std::max(px_err, (int)std::lround(std::fabs(e) + 0.499999));  // ceil, robust to 1e-12
        }
        max_err = std::max(max_err, px_err);
        over2 += px_err > 2;
        over8 += px_err > 8;
        ++n;
    }
    double frac2() const { return n ? (double)over2 / n : 0; }
    // Mean signed error: rounding to nearest leaves none; truncation would give -1/2.
    double bias() const { return n ? sum / (3.0 * n) : 0; }
};

struct ColourRun {
    Stats interior, all;
    Stats chunk_model;  // perspective: against exact values every 8 pixels, linear between
    long flat_bad = 0, tris = 0;
    std::string worst;  // where the largest interior error is, to reproduce it
};

// fixel's documented approximation (state.persp_step = 8): along each span, starting at
// its first pixel, exact perspective-correct values every 8 pixels (the last sample at the
// span's last pixel) and linear interpolation between. Comparing with this model separates
// arithmetic mistakes (which it would show) from the cost of the approximation itself.
void add_chunk_model(const Target &ref, const harness::CoreTarget &tg, const Vertex *v, Stats &st) {
    const int step = 8;
    for (int y = 0; y < kH; ++y) {
        int xs = -1, xe = -1;
        for (int x = 0; x < kW; ++x)
            if (ref.coverage(x, y)) {
                if (xs < 0) xs = x;
                xe = x;
            }
        if (xs < 0) continue;
        for (int x0 = xs; x0 <= xe; x0 += step) {
            int left = xe - x0 + 1, len = left > step ? step : left, k = left > step ? step : len - 1;
            glm::dvec3 a = ref.color(x0, y), b = ref.color(x0 + k, y);
            for (int j = 0; j < len; ++j) {
                int x = x0 + j;
                if (inside_distance(v[0], v[1], v[2], x, y) < 1.0) continue;
                glm::dvec3 m = k ? a + (b - a) * ((double)j / k) : a;
                st.add(m, &tg.frame[((size_t)y * kW + x) * 3]);
            }
        }
    }
}

// Renders `count` random triangles one by one, with w in [wmin, wmax] per vertex.
ColourRun run(uint64_t seed, int count, bool perspective, double wmin, double wmax, fx_shade shade, fx_format fmt) {
    std::mt19937_64 rng(seed);
    auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
    harness::Options o;
    o.width = kW;
    o.height = kH;
    o.format = fmt;
    harness::CoreTarget tg(o);
    EXPECT_EQ(tg.init_status, FX_OK);
    fx_state st = harness::plain_state();
    st.perspective = perspective;
    st.shade = (uint8_t)shade;
    ColourRun r;
    for (int i = 0; i < count; ++i) {
        Vertex v[3];
        fx_raster_vertex fv[3];
        for (int k = 0; k < 3; ++k) {
            int32_t x16 = (int32_t)std::lround(uni(-24, kW + 24) * 16), y16 = (int32_t)std::lround(uni(-24, kH + 24) * 16);
            v[k] = vertex16(x16, y16);
            v[k].w = std::round(uni(wmin, wmax) * 65536) / 65536;  // the same Q16.16 value both sides
            for (int c = 0; c < 4; ++c) v[k].color[c] = (double)(rng() % 256);
            v[k].color[3] = 255;
            fv[k] = harness::rv(x16, y16, (uint8_t)v[k].color.r, (uint8_t)v[k].color.g, (uint8_t)v[k].color.b, 255,
                                0x80000000u, (fx32)std::lround(v[k].w * 65536));
        }
        tg.render(st, [&](fx_context *ctx) { fx_raster_triangle(ctx, &fv[0], &fv[1], &fv[2]); });
        Target ref(kW, kH);
        State rs;
        rs.perspective = perspective;
        rs.flat = shade == FX_SHADE_FLAT;
        ref.draw_triangle(rs, v[0], v[1], v[2]);
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) {
                if (!ref.coverage(x, y)) continue;
                const uint8_t *got = &tg.frame[((size_t)y * kW + x) * 3];
                if (shade == FX_SHADE_FLAT) {
                    r.flat_bad += got[0] != fv[2].r || got[1] != fv[2].g || got[2] != fv[2].b;
                    continue;
                }
                r.all.add(ref.color(x, y), got);
                if (inside_distance(v[0], v[1], v[2], x, y) >= 1.0) {
                    int before = r.interior.max_err;
                    r.interior.add(ref.color(x, y), got);
                    if (r.interior.max_err > before) {
                        char buf[400];
                        glm::dvec3 c = ref.color(x, y);
                        std::snprintf(buf, sizeof buf,
                                      "pixel (%d,%d) oracle %.1f %.1f %.1f fixel %d %d %d; triangle x,y/16 w(raw) rgb: "
                                      "%d,%d %d %d,%d,%d | %d,%d %d %d,%d,%d | %d,%d %d %d,%d,%d",
                                      x, y, c.r, c.g, c.b, got[0], got[1], got[2], fv[0].x, fv[0].y, fv[0].w, fv[0].r,
                                      fv[0].g, fv[0].b, fv[1].x, fv[1].y, fv[1].w, fv[1].r, fv[1].g, fv[1].b, fv[2].x,
                                      fv[2].y, fv[2].w, fv[2].r, fv[2].g, fv[2].b);
                        r.worst = buf;
                    }
                }
            }
        if (perspective && shade == FX_SHADE_GOURAUD) add_chunk_model(ref, tg, v, r.chunk_model);
        r.tris++;
    }
    EXPECT_TRUE(tg.guards_intact());
    return r;
}

void print(const char *name, const ColourRun &r, double secs) {
    std::printf("[ colour ] %s: %ld triangles; interior %ld px: PSNR %.2f dB, max error %d, mean error %+.4f, "
                "error > 2: %ld px (%.3f%%), > 8: %ld px; all covered %ld px: PSNR %.2f dB, max error %d (%.2f s)\n",
                name, r.tris, r.interior.n, r.interior.psnr(), r.interior.max_err, r.interior.bias(), r.interior.over2,
                100 * r.interior.frac2(), r.interior.over8, r.all.n, r.all.psnr(), r.all.max_err, secs);
    if (r.chunk_model.n)
        std::printf("[ colour ]   vs the 8-pixel chunk model: PSNR %.2f dB, max error %d, mean error %+.4f, "
                    "error > 2: %ld px\n",
                    r.chunk_model.psnr(), r.chunk_model.max_err, r.chunk_model.bias(), r.chunk_model.over2);
    if (r.interior.max_err > 2) std::printf("[ colour ]   worst: %s\n", r.worst.c_str());
}

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

// 8-bit rounding of a continuous value is at best 58.92 dB (an RMS error of 1/sqrt(12));
// truncation would give 52.9 dB and a mean error of -1/2. Every figure printed is bounded.
TEST(ConformanceGouraud, MatchesOracleOnInteriorPixels) {
    auto t0 = std::chrono::steady_clock::now();
    ColourRun r = run(45, 1500, false, 1, 1, FX_SHADE_GOURAUD, FX_FMT_RGB888);
    print("gouraud rgb888", r, since(t0));
    EXPECT_GT(r.interior.n, 2200000);               // measured 2253276
    EXPECT_GE(r.interior.psnr(), 58.5);             // measured 58.92 dB
    EXPECT_LE(r.interior.max_err, 2);               // measured 1
    EXPECT_LE(std::fabs(r.interior.bias()), 0.01);  // measured -0.0002
    EXPECT_EQ(r.interior.over2, 0);
    // Edge pixels (centre within 1 px of an edge): the same rounding (measured the same).
    EXPECT_GE(r.all.psnr(), 58.5);                  // measured 58.92 dB
    EXPECT_LE(r.all.max_err, 2);                    // measured 1
}

TEST(ConformanceGouraud, PerspectiveCorrectMatchesOracle) {
    // fixel divides every state.persp_step (8) pixels and interpolates linearly between,
    // so a thin triangle with a steep colour gradient and a large w ratio can be off by
    // tens of levels on a few pixels (the worst one is printed): the bounds are on PSNR, on
    // the share of pixels more than 2 and 8 levels off, and on the worst pixel as measured.
    // w per vertex in [0.25, 8]: a depth ratio of 32 inside one triangle, far beyond what
    // a mesh of reasonable triangles shows.
    auto t0 = std::chrono::steady_clock::now();
    ColourRun r = run(46, 1500, true, 0.25, 8, FX_SHADE_GOURAUD, FX_FMT_RGB888);
    print("perspective w 0.25..8", r, since(t0));
    EXPECT_GT(r.interior.n, 2200000);                // measured 2238847
    EXPECT_GE(r.interior.psnr(), 44.8);              // measured 45.27 dB
    EXPECT_LE(r.interior.frac2(), 0.056);            // measured 5.328 %
    EXPECT_LE(r.interior.over8, 25000);              // measured 23771 px
    EXPECT_LE(r.interior.max_err, 110);              // measured 103
    EXPECT_LE(std::fabs(r.interior.bias()), 0.02);   // measured -0.0126
    EXPECT_GE(r.all.psnr(), 44.8);                   // measured 45.32 dB
    EXPECT_LE(r.all.max_err, 110);                   // measured 103
    // The implementation itself: exact at the chunk samples, linear between.
    EXPECT_GE(r.chunk_model.psnr(), 58.5);           // measured 58.92 dB
    EXPECT_LE(r.chunk_model.max_err, 2);             // measured 1
    EXPECT_LE(std::fabs(r.chunk_model.bias()), 0.01);  // measured -0.0004
    EXPECT_EQ(r.chunk_model.over2, 0);
    // Moderate depth range (w in [1, 3]): close to Gouraud-grade accuracy.
    t0 = std::chrono::steady_clock::now();
    ColourRun m = run(47, 1000, true, 1, 3, FX_SHADE_GOURAUD, FX_FMT_RGB888);
    print("perspective w 1..3", m, since(t0));
    EXPECT_GT(m.interior.n, 1400000);                // measured 1466979
    EXPECT_GE(m.interior.psnr(), 53.4);              // measured 53.83 dB
    EXPECT_LE(m.interior.frac2(), 0.013);            // measured 1.229 %
    EXPECT_LE(m.interior.over8, 1400);               // measured 1309 px
    EXPECT_LE(m.interior.max_err, 42);               // measured 38
    EXPECT_LE(std::fabs(m.interior.bias()), 0.01);   // measured +0.0006
    EXPECT_GE(m.all.psnr(), 53.4);                   // measured 53.89 dB
    EXPECT_LE(m.all.max_err, 42);                    // measured 38
    EXPECT_GE(m.chunk_model.psnr(), 58.5);           // measured 58.92 dB
    EXPECT_LE(m.chunk_model.max_err, 2);             // measured 1
    EXPECT_LE(std::fabs(m.chunk_model.bias()), 0.01);  // measured -0.0003
    // All w equal: perspective-correct must equal affine (and so the oracle's Gouraud).
    ColourRun e = run(48, 300, true, 2, 2, FX_SHADE_GOURAUD, FX_FMT_RGB888);
    print("perspective w == 2", e, 0);
    EXPECT_GT(e.interior.n, 450000);                 // measured 458826
    EXPECT_GE(e.interior.psnr(), 58.5);              // measured 58.92 dB
    EXPECT_LE(e.interior.max_err, 2);                // measured 1
    EXPECT_LE(std::fabs(e.interior.bias()), 0.01);   // measured -0.0002
    EXPECT_GE(e.all.psnr(), 58.5);                   // measured 58.92 dB
    EXPECT_LE(e.all.max_err, 2);                     // measured 1
    EXPECT_GE(e.chunk_model.psnr(), 58.5);           // measured 58.92 dB
    EXPECT_LE(e.chunk_model.max_err, 2);             // measured 1
}

// A colour plane whose value at every pixel centre lies at least 1/16 from a half
// (r = x / 2, g = y / 2, b = 255 - x / 4 - 3 y / 8 at the centre (x, y)): the stored byte
// must be exactly the value rounded to nearest, on every covered pixel. Affine, and
// perspective-correct with every w equal (the divided path), both windings.
TEST(ConformanceGouraud, ColourRoundsToNearestOnAHandComputedPlane) {
    harness::Options o;
    o.width = kW;
    o.height = kH;
    harness::CoreTarget tg(o);
    ASSERT_EQ(tg.init_status, FX_OK);
    auto expect = [](double v) { return (int)std::floor(v + 0.5); };
    for (int persp = 0; persp < 2; ++persp)
        for (int flip = 0; flip < 2; ++flip) {
            fx32 w = persp ? 2 * FX_ONE : FX_ONE;
            // (0, 0), (128, 0), (0, 128) px; colours at those points.
            fx_raster_vertex a = harness::rv(0, 0, 0, 0, 255, 255, 0x80000000u, w),
                             b = harness::rv(128 * 16, 0, 64, 0, 223, 255, 0x80000000u, w),
                             c = harness::rv(0, 128 * 16, 0, 64, 207, 255, 0x80000000u, w);
            fx_state st = harness::plain_state();
            st.perspective = (uint8_t)persp;
            tg.render(st, [&](fx_context *ctx) {
                if (flip)
                    fx_raster_triangle(ctx, &a, &c, &b);
                else
                    fx_raster_triangle(ctx, &a, &b, &c);
            });
            long n = 0, bad = 0;
            for (int y = 0; y < kH; ++y)
                for (int x = 0; x < kW; ++x) {
                    if (x + y >= 127) continue;  // centre inside: x + y + 1 < 128
                    double X = x + 0.5, Y = y + 0.5;
                    int want[3] = {expect(X / 2), expect(Y / 2), expect(255 - X / 4 - 3 * Y / 8)};
                    ++n;
                    for (int k = 0; k < 3; ++k)
                        if (tg.px(x, y, k) != want[k]) {
                            if (++bad <= 5)
                                ADD_FAILURE() << "persp " << persp << " flip " << flip << " pixel " << x << "," << y
                                              << " channel " << k << ": " << (int)tg.px(x, y, k) << ", want "
                                              << want[k];
                        }
                }
            EXPECT_GT(n, 7000);
            EXPECT_EQ(bad, 0) << "persp " << persp << " flip " << flip;
        }
}

TEST(ConformanceGouraud, FlatTakesTheLastVertex) {
    ColourRun r = run(49, 500, false, 1, 1, FX_SHADE_FLAT, FX_FMT_RGB888);
    ColourRun p = run(50, 200, true, 0.5, 4, FX_SHADE_FLAT, FX_FMT_RGB888);
    std::printf("[ colour ] flat: %ld + %ld triangles, %ld pixels not the last vertex's colour\n", r.tris, p.tris,
                r.flat_bad + p.flat_bad);
    EXPECT_EQ(r.flat_bad + p.flat_bad, 0);
}
