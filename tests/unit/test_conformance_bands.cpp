// Bands: a busy scene (overlapping Gouraud, flat, blended, depth-tested, perspective
// triangles, the draw state changing between triangles) rendered with band heights 1, 7,
// 16, 60 and the full height gives byte-identical frames and depth buffers, in the
// picture loop and in bin mode (and in bin mode with an arena too small, which falls back).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <random>

#include "core_harness.h"

namespace {

constexpr int kW = 96, kH = 120;

struct Prim {
    fx_raster_vertex v[3];
    fx_state st;
};

std::vector<Prim> busy_scene(uint64_t seed, int count) {
    std::mt19937_64 rng(seed);
    auto uni = [&](int lo, int hi) { return lo + (int)(rng() % (uint64_t)(hi - lo + 1)); };
    std::vector<Prim> out;
    for (int i = 0; i < count; ++i) {
        Prim p;
        int cx = uni(-20, kW + 20) * 16, cy = uni(-20, kH + 20) * 16, r = uni(16, 900);
        for (int k = 0; k < 3; ++k) {
            p.v[k] = harness::rv(cx + uni(-r, r), cy + uni(-r, r), (uint8_t)uni(0, 255), (uint8_t)uni(0, 255),
                                 (uint8_t)uni(0, 255), (uint8_t)uni(40, 255), (uint32_t)uni(0, 65535) << 16,
                                 uni(FX_ONE / 2, 6 * FX_ONE));
        }
        fx_state_default(&p.st);
        p.st.depth_test = i % 5 != 0;
        p.st.depth_func = (uint8_t)(i % 3 ? FX_DEPTH_LEQUAL : FX_DEPTH_LESS);
        p.st.depth_write = i % 7 != 0;
        p.st.blend = (uint8_t)(i % 4 == 1 ? FX_BLEND_ALPHA : i % 4 == 3 ? FX_BLEND_ADD : FX_BLEND_OFF);
        p.st.shade = (uint8_t)(i % 6 == 2 ? FX_SHADE_FLAT : FX_SHADE_GOURAUD);
        p.st.perspective = i % 3 == 0;
        p.st.cull = (uint8_t)(i % 9 == 4 ? FX_CULL_BACK : FX_CULL_NONE);
        out.push_back(p);
    }
    return out;
}

struct Frame {
    std::vector<uint8_t> color;
    std::vector<uint16_t> depth;
    int bands, passes;
    fx_status status;
};

Frame render(const std::vector<Prim> &scene, fx_format fmt, int band, size_t arena, bool dither) {
    harness::Options o;
    o.width = kW;
    o.height = kH;
    o.band_height = band;
    o.format = fmt;
    o.arena_bytes = arena;
    o.clear[0] = 10;
    o.clear[1] = 20;
    o.clear[2] = 30;
    harness::CoreTarget tg(o);
    EXPECT_EQ(tg.init_status, FX_OK);
    fx_state first = scene[0].st;
    first.dither = dither;
    tg.render(first, [&](fx_context *ctx) {
        for (const Prim &p : scene) {
            fx_state st = p.st;
            st.dither = dither;
            fx_set_state(ctx, &st);
            fx_raster_triangle(ctx, &p.v[0], &p.v[1], &p.v[2]);
        }
    });
    EXPECT_TRUE(tg.guards_intact());
    EXPECT_TRUE(tg.band_order_ok) << "band " << band;
    EXPECT_EQ(tg.bands, (kH + band - 1) / band);
    if (tg.bands > 2) {
        EXPECT_GE(tg.waits, tg.bands - 2) << "ping-pong buffers reused without the wait hook";
    }
    return {tg.frame, tg.frame_depth, tg.bands, tg.passes, tg.frame_status};
}

long differing(const std::vector<uint8_t> &a, const std::vector<uint8_t> &b) {
    long n = 0;
    for (size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
    return n;
}

}  // namespace

TEST(ConformanceBands, IdenticalFramesForEveryBandHeightAndMode) {
    std::vector<Prim> scene = busy_scene(2026, 400);
    struct F { fx_format fmt; const char *name; bool dither; std::vector<int> bands; } formats[] = {
        {FX_FMT_RGB565_BE, "rgb565be", false, {kH, 1, 7, 16, 60}},
        {FX_FMT_RGB565_LE, "rgb565 dither", true, {kH, 1, 7, 16, 60}},
        {FX_FMT_RGB888, "rgb888", false, {kH, 1, 7, 16, 60}},
        {FX_FMT_L8, "l8 dither", true, {kH, 1, 7, 16, 60}},
        {FX_FMT_I8, "i8", false, {kH, 1, 7, 16, 60}},
        {FX_FMT_MONO1_PAGE, "mono1 dither", true, {kH, 8, 16, 40}},  // pages: multiples of 8
    };
    auto t0 = std::chrono::steady_clock::now();
    int frames = 0;
    for (const F &f : formats) {
        Frame ref = render(scene, f.fmt, kH, 0, f.dither);
        long lit = 0;
        for (size_t i = 0; i < ref.depth.size(); ++i) lit += ref.depth[i] != 65535;
        EXPECT_GT(lit, 11000) << "the scene must be busy";  // measured 11144 of 11520
        for (int band : f.bands) {
            for (size_t arena : {(size_t)0, (size_t)1 << 20, (size_t)256}) {
                Frame fr = render(scene, f.fmt, band, arena, f.dither);
                ++frames;
                long dc = differing(fr.color, ref.color), dd = 0;
                for (size_t i = 0; i < fr.depth.size(); ++i) dd += fr.depth[i] != ref.depth[i];
                EXPECT_EQ(dc, 0) << f.name << " band " << band << " arena " << arena;
                EXPECT_EQ(dd, 0) << f.name << " band " << band << " arena " << arena;
                if (arena == 256) {
                    EXPECT_EQ(fr.status, FX_ERR_ARENA_FULL);
                    EXPECT_EQ(fr.passes, 1 + fr.bands);  // one recording pass, then the picture loop
                } else if (arena) {
                    EXPECT_EQ(fr.status, FX_OK);
                    EXPECT_EQ(fr.passes, 1);
                } else {
                    EXPECT_EQ(fr.passes, fr.bands);
                }
            }
        }
        std::printf("[ bands ] %-14s band heights", f.name);
        for (int b : f.bands) std::printf(" %d", b);
        std::printf(" x {picture, bin, bin arena full}: identical (%ld pixels drawn)\n", lit);
    }
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ bands ] %d frames of %zu triangles compared (%.2f s)\n", frames, scene.size(), secs);
    EXPECT_EQ(frames, 5 * 5 * 3 + 4 * 3);
}
