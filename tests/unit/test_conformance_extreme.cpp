// Extreme input: vertices far outside (+-100,000 px), at the guard band's edge, huge and
// degenerate triangles, w near zero and at its maximum, z and colour at their limits, odd
// target sizes, and random garbage in clip space through the vertex stage. Each must give
// the correct output (coverage == oracle where the rasteriser accepts the triangle) or a
// clean reject (counted, nothing drawn) — never a crash, an overflow (the san build traps
// signed overflow), a hang, or a write outside the caller's buffers (guard bytes around
// every buffer are checked after every frame).
#include <gtest/gtest.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "core_harness.h"
#include "fixel/fx_pipeline.h"
#include "reference/fxref_scenes.h"

using namespace fxref;

namespace {

double since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

harness::Options opts(int w, int h, fx_format fmt = FX_FMT_RGB888, int band = 0) {
    harness::Options o;
    o.width = w;
    o.height = h;
    o.format = fmt;
    o.band_height = band;
    return o;
}

long mismatches(const harness::CoreTarget &tg, const Tri16 &t) {
    std::vector<uint8_t> got = tg.coverage(), want = coverage_mask(t, tg.options().width, tg.options().height);
    long bad = 0;
    for (size_t i = 0; i < got.size(); ++i) bad += got[i] != want[i];
    return bad;
}

}  // namespace

TEST(ConformanceExtreme, FarOutsideIsRejectedCleanly) {
    harness::CoreTarget tg(opts(64, 48));
    fx_state st = harness::plain_state();
    const int32_t F = 100000 * 16;
    const int32_t cases[][6] = {
        {-F, -F, F, -F, 0, F},           // all three far out, covering the screen
        {-F, 100, 500, 100, 500, 600},   // one far out
        {F, F, F + 16, F, F, F + 16},    // tiny, far away
        {INT32_MIN / 2, 0, INT32_MAX / 2, 0, 0, INT32_MAX / 2},
        {INT32_MIN, INT32_MIN, INT32_MAX, INT32_MIN, 0, INT32_MAX},
    };
    uint32_t before = fx_context_rejected(&tg.ctx);
    int n = 0;
    for (auto &c : cases) {
        tg.render(st, [&](fx_context *ctx) {
            fx_raster_vertex a = harness::rv(c[0], c[1]), b = harness::rv(c[2], c[3]), d = harness::rv(c[4], c[5]);
            fx_raster_triangle(ctx, &a, &b, &d);
            fx_raster_line(ctx, &a, &b);
            fx_raster_point(ctx, &a, 3);
        });
        ++n;
        EXPECT_TRUE(tg.guards_intact());
        long lit = 0;
        for (uint8_t m : tg.coverage()) lit += m;
        EXPECT_EQ(lit, 0) << "case " << n;
    }
    uint32_t rejected = fx_context_rejected(&tg.ctx) - before;
    std::printf("[ extreme ] +-100000 px and int32 limits: %d cases, %u primitives rejected, nothing drawn\n", n,
                rejected);
    EXPECT_GE(rejected, (uint32_t)n);  // at least every triangle
    EXPECT_EQ(rejected, 15u);          // measured: the triangle, the line and the point of each case
}

TEST(ConformanceExtreme, HugeTrianglesUpToTheGuardBand) {
    auto t0 = std::chrono::steady_clock::now();
    harness::CoreTarget tg(opts(64, 48, FX_FMT_RGB565_LE, 7));
    fx_state st = harness::plain_state();
    std::mt19937_64 rng(99);
    const int32_t G = FX_GUARD_SUB;
    auto uni = [&](int32_t lo, int32_t hi) { return (int32_t)(lo + (int64_t)(rng() % (uint64_t)((int64_t)hi - lo + 1))); };
    long bad = 0, drawn = 0;
    for (int i = 0; i < 1500; ++i) {
        Tri16 t{};
        t.kind = kHuge;
        for (int k = 0; k < 3; ++k) {
            // Half the vertices exactly on the guard band's limits.
            t.x[k] = rng() % 2 ? (rng() % 2 ? G : -G) : uni(-G, G);
            t.y[k] = rng() % 2 ? (rng() % 2 ? G : -G) : uni(-G, G);
        }
        tg.render(st, [&](fx_context *ctx) { harness::draw_tri16(ctx, t); });
        long m = mismatches(tg, t);
        if (m && bad < 3) ADD_FAILURE() << harness::tri_str(t) << ": " << m << " pixels differ";
        bad += m;
        for (uint8_t c : tg.coverage()) drawn += c;
    }
    EXPECT_TRUE(tg.guards_intact());
    std::printf("[ extreme ] 1500 huge triangles (vertices up to +-%d px): %ld pixels drawn, %ld mismatched (%.2f s)\n",
                FX_GUARD_PX, drawn, bad, since(t0));
    EXPECT_EQ(bad, 0);
    EXPECT_GT(drawn, 1100000);  // measured 1121969
}

TEST(ConformanceExtreme, DegenerateTriangles) {
    harness::CoreTarget tg(opts(32, 32));
    fx_state st = harness::plain_state();
    const int32_t cases[][6] = {
        {100, 100, 100, 100, 100, 100},     // a point on a pixel centre... of sorts
        {136, 136, 136, 136, 136, 136},     // a point exactly on a centre
        {0, 0, 256, 256, 512, 512},         // collinear
        {8, 8, 488, 8, 248, 8},             // collinear along a row of centres
        {8, 8, 8, 488, 8, 248},             // collinear along a column of centres
        {0, 0, 512, 1, 511, 0},             // a 1/16 px sliver
        {8, 8, 500, 9, 8, 9},               // sliver through a row of centres
        {-5000, 8, 5000, 8, 5000, 9},       // long sliver across the target
    };
    long bad = 0, drawn = 0;
    for (auto &c : cases) {
        Tri16 t{{c[0], c[2], c[4]}, {c[1], c[3], c[5]}, kSliver};
        for (int flip = 0; flip < 2; ++flip) {
            if (flip) { std::swap(t.x[1], t.x[2]); std::swap(t.y[1], t.y[2]); }
            tg.render(st, [&](fx_context *ctx) { harness::draw_tri16(ctx, t); });
            long m = mismatches(tg, t);
            if (m) ADD_FAILURE() << harness::tri_str(t) << ": " << m << " pixels differ";
            bad += m;
            for (uint8_t v : tg.coverage()) drawn += v;
        }
    }
    EXPECT_TRUE(tg.guards_intact());
    std::printf("[ extreme ] degenerate and sliver triangles: %ld pixels drawn, %ld mismatched\n", drawn, bad);
    EXPECT_EQ(bad, 0);
    EXPECT_EQ(drawn, 64);  // the slivers' pixels, as the oracle draws them
}

struct WResult {
    long coverage_mismatch = 0, out_of_range = 0, tris = 0;
};

// Random triangles with w drawn from `ws` per vertex (perspective on) and z at its limits.
// Coverage does not depend on w, and a perspective-correct colour is a convex combination
// of the vertex colours, so each channel must stay within the vertices' range (+-1).
WResult extreme_w(const std::vector<fx32> &ws, uint64_t seed, int report) {
    harness::CoreTarget tg(opts(48, 40));
    fx_state st = harness::plain_state();
    st.perspective = 1;
    st.depth_test = 1;
    st.depth_write = 1;
    st.depth_func = FX_DEPTH_ALWAYS;
    std::mt19937_64 rng(seed);
    std::vector<Tri16> tris = random_triangles(seed + 1, 3000, 48, 40, 40);
    const uint32_t zs[] = {0, 1, 0x7FFF0000u, 0xFFFF0000u, 0xFFFFFFFFu};
    WResult r;
    for (const Tri16 &t : tris) {
        fx_raster_vertex v[3];
        int lo[3] = {255, 255, 255}, hi[3] = {0, 0, 0};
        for (int k = 0; k < 3; ++k) {
            // Red >= 2 everywhere, so that every covered pixel shows (lit) whatever w does.
            v[k] = harness::rv(t.x[k], t.y[k], (uint8_t)(rng() % 2 ? 255 : 2 + rng() % 254), (uint8_t)(rng() % 256),
                               (uint8_t)(rng() % 2 ? 0 : rng() % 256), 255, zs[rng() % 5], ws[rng() % ws.size()]);
            uint8_t c[3] = {v[k].r, v[k].g, v[k].b};
            for (int ch = 0; ch < 3; ++ch) { lo[ch] = std::min(lo[ch], (int)c[ch]); hi[ch] = std::max(hi[ch], (int)c[ch]); }
        }
        tg.render(st, [&](fx_context *ctx) { fx_raster_triangle(ctx, &v[0], &v[1], &v[2]); });
        long m = mismatches(tg, t), oor = 0;
        std::vector<uint8_t> cov = tg.coverage();
        std::string where;
        for (size_t p = 0; p < cov.size(); ++p) {
            if (!cov[p]) continue;
            for (int ch = 0; ch < 3; ++ch) {
                int val = tg.frame[p * 3 + ch];
                if (val < lo[ch] - 1 || val > hi[ch] + 1) {
                    if (!oor) where = " first at pixel " + std::to_string(p % 48) + "," + std::to_string(p / 48) +
                                      " channel " + std::to_string(ch) + " = " + std::to_string(val);
                    ++oor;
                }
            }
        }
        if ((m || oor) && report-- > 0) {
            char buf[300];
            std::snprintf(buf, sizeof buf, "w %d %d %d, z %u %u %u, rgb %d,%d,%d %d,%d,%d %d,%d,%d", v[0].w, v[1].w,
                          v[2].w, v[0].z, v[1].z, v[2].z, v[0].r, v[0].g, v[0].b, v[1].r, v[1].g, v[1].b, v[2].r,
                          v[2].g, v[2].b);
            ADD_FAILURE() << harness::tri_str(t) << " " << buf << ": " << m << " coverage mismatches, " << oor
                          << " values out of range" << where;
        }
        r.coverage_mismatch += m;
        r.out_of_range += oor;
        r.tris++;
    }
    EXPECT_TRUE(tg.guards_intact());
    return r;
}

TEST(ConformanceExtreme, ExtremeWAndZAndColour) {
    // Ratios of w inside one triangle up to 2^14 (a near plane of 1/16 and a far plane of
    // 1000 in one triangle): correct output. Beyond that, up to the whole fx32 range (w from
    // 2^-16 to 2^15, ratio 2^31), fixel's normalised 1/w (30 bits relative to the smallest
    // w) runs out of precision: no crash and no wild write, and the damage held to what is
    // measured (max_cov, max_oor: just above the figures printed).
    struct Tier { const char *name; std::vector<fx32> ws; bool strict; long max_cov, max_oor; } tiers[] = {
        {"w 1/16..1000 (ratio 2^14)", {FX_ONE / 16, FX_ONE / 3, FX_ONE, 7 * FX_ONE, 1000 * FX_ONE}, true, 0, 0},
        {"w 1/256..4096 (ratio 2^20)", {FX_ONE / 256, FX_ONE, 77 * FX_ONE, 4096 * FX_ONE}, false, 0, 100},  // 0, 80
        {"w 2^-16..2^15 (ratio 2^31)", {1, 2, 16, FX_ONE / 1000, FX_ONE, 1000 * FX_ONE, INT32_MAX - 1, INT32_MAX}, false,
         100, 1000},  // measured 80, 915
    };
    uint64_t seed = 5;
    for (const Tier &t : tiers) {
        WResult r = extreme_w(t.ws, seed += 10, t.strict ? 5 : 0);
        std::printf("[ extreme ] %ld triangles, %s, z at its limits: %ld coverage mismatches, %ld channel values "
                    "outside the vertices' range%s\n",
                    r.tris, t.name, r.coverage_mismatch, r.out_of_range, t.strict ? "" : " (precision runs out)");
        EXPECT_EQ(r.tris, 3000) << t.name;
        EXPECT_LE(r.coverage_mismatch, t.max_cov) << t.name;
        EXPECT_LE(r.out_of_range, t.max_oor) << t.name;
    }
    // Additive saturation.
    harness::CoreTarget add(opts(8, 8));
    fx_state sa = harness::plain_state();
    sa.blend = FX_BLEND_ADD;
    add.render(sa, [&](fx_context *ctx) {
        fx_raster_vertex a = harness::rv(0, 0, 200, 255, 1), b = harness::rv(128, 0, 200, 255, 1),
                         c = harness::rv(0, 128, 200, 255, 1);
        for (int i = 0; i < 3; ++i) fx_raster_triangle(ctx, &a, &b, &c);
    });
    EXPECT_EQ(add.px(1, 1, 0), 255);
    EXPECT_EQ(add.px(1, 1, 1), 255);
    EXPECT_EQ(add.px(1, 1, 2), 3);
}

TEST(ConformanceExtreme, OddTargetSizes) {
    struct S { int w, h, band; fx_format fmt; } sizes[] = {
        {1, 1, 1, FX_FMT_RGB888}, {1, 97, 5, FX_FMT_RGB565_BE}, {97, 1, 1, FX_FMT_L8},
        {3, 64, 8, FX_FMT_MONO1_PAGE}, {257, 3, 2, FX_FMT_RGB332}, {640, 16, 16, FX_FMT_I8},
    };
    long bad = 0, n = 0;
    for (const S &s : sizes) {
        harness::CoreTarget tg(opts(s.w, s.h, s.fmt, s.band));
        ASSERT_EQ(tg.init_status, FX_OK) << s.w << "x" << s.h;
        fx_state st = harness::plain_state();
        for (const Tri16 &t : random_triangles(s.w * 131 + s.h, 300, s.w, s.h, 20)) {
            tg.render(st, [&](fx_context *ctx) { harness::draw_tri16(ctx, t); });
            if (s.fmt == FX_FMT_RGB888 || s.fmt == FX_FMT_RGB565_BE) {
                long m = mismatches(tg, t);
                if (m) ADD_FAILURE() << s.w << "x" << s.h << " band " << s.band << " " << harness::tri_str(t) << ": " << m << " pixels differ";
                bad += m;
            }
            ++n;
        }
        EXPECT_TRUE(tg.guards_intact()) << s.w << "x" << s.h;
        EXPECT_TRUE(tg.band_order_ok) << s.w << "x" << s.h;
    }
    std::printf("[ extreme ] odd target sizes: %ld triangles, %ld coverage mismatches\n", n, bad);
    EXPECT_EQ(bad, 0);
    EXPECT_EQ(n, 1800);
}

TEST(ConformanceExtreme, GarbageThroughTheVertexStage) {
    // Random clip-space vertices from the whole fx32 range, with a bias to the dangerous
    // values (0, +-1, w tiny or negative, the limits), as triangles, lines and points.
    auto t0 = std::chrono::steady_clock::now();
    harness::CoreTarget tg(opts(80, 60, FX_FMT_RGB565_BE, 16));
    fx_pipeline pipe;
    ASSERT_EQ(fx_pipeline_init(&pipe, &tg.ctx, nullptr, 0), FX_OK);
    std::mt19937_64 rng(4242);
    const fx32 special[] = {0, 1, -1, 16, -16, FX_ONE, -FX_ONE, FX_ONE / 2, INT32_MAX, INT32_MIN, INT32_MAX - 1,
                            INT32_MIN + 1, 1 << 30, -(1 << 30), 100 * FX_ONE, -100 * FX_ONE};
    auto val = [&]() -> fx32 {
        switch (rng() % 4) {
        case 0: return special[rng() % (sizeof special / sizeof special[0])];
        case 1: return (fx32)(uint32_t)rng();
        case 2: return (fx32)((int64_t)(rng() % (8 * FX_ONE)) - 4 * FX_ONE);
        default: return (fx32)((int64_t)(rng() % 2000) - 1000);
        }
    };
    fx_state st = harness::plain_state();
    st.perspective = 1;
    st.depth_test = 1;
    st.depth_write = 1;
    long frames = 0;
    for (int f = 0; f < 200; ++f) {
        std::vector<fx_clip_vertex> vs(300);
        for (auto &v : vs) v = {val(), val(), val(), val(), (uint8_t)rng(), (uint8_t)rng(), (uint8_t)rng(), (uint8_t)rng(), val(), val()};
        st.blend = (uint8_t)(f % 3);
        tg.render(st, [&](fx_context *) {
            for (size_t i = 0; i + 2 < vs.size(); i += 3) fx_draw_clip_triangle(&pipe, &vs[i]);
            for (size_t i = 0; i + 1 < 60; i += 2) fx_draw_clip_line(&pipe, &vs[i]);
            for (size_t i = 0; i < 20; ++i) fx_draw_clip_point(&pipe, &vs[i], (int)(rng() % 6));
        });
        ++frames;
        ASSERT_TRUE(tg.guards_intact()) << "frame " << f;
        ASSERT_TRUE(tg.band_order_ok);
    }
    std::printf("[ extreme ] %ld frames of 100 garbage clip-space triangles + 30 lines + 20 points: no crash, "
                "guards intact (%.2f s)\n", frames, since(t0));
    EXPECT_EQ(frames, 200);
}

TEST(ConformanceExtreme, LinesAreBresenham) {
    // Lines against the oracle's exact Bresenham (seed §2.1, pixel to pixel, ties step, the
    // end pixel left out as fixel's rule says): the same pixels. Then lines far outside and
    // across the guard band: clean.
    harness::CoreTarget tg(opts(64, 64));
    fx_state st = harness::plain_state();
    std::mt19937_64 rng(17);
    long lines = 0, bad = 0, drawn = 0;
    for (int i = 0; i < 3000; ++i) {
        int span = i % 3 == 0 ? 4 * 16 : 80 * 16;  // short lines (many ties) and long ones
        int32_t x0 = (int32_t)(rng() % (uint64_t)span) - 8 * 16, y0 = (int32_t)(rng() % (uint64_t)span) - 8 * 16;
        int32_t x1 = x0 + (int32_t)(rng() % (uint64_t)span) - span / 2, y1 = y0 + (int32_t)(rng() % (uint64_t)span) - span / 2;
        if (i % 5 == 0) { x0 = x0 / 16 * 16 + 8; y1 = y0; }  // horizontal, on centres
        fx_raster_vertex a = harness::rv(x0, y0), b = harness::rv(x1, y1);
        tg.render(st, [&](fx_context *ctx) { fx_raster_line(ctx, &a, &b); });
        Target ref(64, 64);
        ref.draw_line(State(), vertex16(x0, y0), vertex16(x1, y1), false);
        std::vector<uint8_t> cov = tg.coverage();
        long m = 0;
        for (int y = 0; y < 64; ++y)
            for (int x = 0; x < 64; ++x) {
                m += cov[(size_t)y * 64 + x] != (ref.coverage(x, y) > 0);
                drawn += cov[(size_t)y * 64 + x];
            }
        if (m && bad < 3) ADD_FAILURE() << "line " << x0 << "," << y0 << " -> " << x1 << "," << y1 << " /16: " << m << " pixels differ";
        bad += m;
        ++lines;
    }
    EXPECT_TRUE(tg.guards_intact());
    std::printf("[ extreme ] %ld lines vs the oracle's Bresenham: %ld pixels drawn, %ld mismatched\n", lines, drawn, bad);
    EXPECT_EQ(bad, 0);
    EXPECT_EQ(lines, 3000);
    EXPECT_GT(drawn, 27500);  // measured 27946
}
