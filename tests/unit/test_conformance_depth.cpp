// Depth and blending against the oracle. Overlapping, interpenetrating triangles with a
// distinct flat colour each, drawn with each of the 8 depth functions: wherever the
// fragments at a pixel are more than 2 depth units apart (so quantising to 16 bits cannot
// change a comparison), fixel's visible triangle is the oracle's, and fixel's stored depth
// is within 1 unit of the oracle's double value. Then blended scenes (alpha, additive)
// against the oracle's double-precision blending: PSNR and max error printed and bounded.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "core_harness.h"
#include "reference/fxref.h"

using namespace fxref;

namespace {

constexpr int kW = 96, kH = 80, kTris = 120;

struct Scene {
    std::vector<Vertex> ref;            // 3 per triangle
    std::vector<fx_raster_vertex> fx;   // the same numbers
};

Scene make_scene(uint64_t seed, bool id_colours) {
    std::mt19937_64 rng(seed);
    auto uni = [&](int lo, int hi) { return lo + (int)(rng() % (uint64_t)(hi - lo + 1)); };
    Scene s;
    for (int i = 0; i < kTris; ++i) {
        int cx = uni(0, kW) * 16, cy = uni(0, kH) * 16, r = uni(100, 700);
        uint8_t c[4] = {(uint8_t)(i + 1), (uint8_t)(37 * i), (uint8_t)(255 - i), (uint8_t)uni(30, 230)};
        for (int k = 0; k < 3; ++k) {
            if (!id_colours) {
                c[0] = (uint8_t)uni(0, 255);
                c[1] = (uint8_t)uni(0, 255);
                c[2] = (uint8_t)uni(0, 255);
            }
            int32_t x16 = cx + uni(-r, r), y16 = cy + uni(-r, r);
            uint32_t z16 = (uint32_t)uni(1000, 64000);  // depth in buffer units, exact in both
            fx_raster_vertex v = harness::rv(x16, y16, c[0], c[1], c[2], c[3], z16 << 16);
            Vertex w = vertex16(x16, y16);
            w.z = z16 / 65535.0;
            w.color = glm::dvec4(c[0], c[1], c[2], c[3]);
            s.fx.push_back(v);
            s.ref.push_back(w);
        }
    }
    return s;
}

const char *func_name(int f) {
    static const char *n[] = {"never", "less", "equal", "lequal", "greater", "notequal", "gequal", "always"};
    return n[f];
}

}  // namespace

TEST(ConformanceDepth, EveryDepthFunctionPicksTheOraclesSurface) {
    Scene sc = make_scene(8, true);
    // Per pixel, every fragment's depth: to know where quantisation could decide.
    std::vector<std::vector<double>> frags((size_t)kW * kH);
    for (int i = 0; i < kTris; ++i)
        rasterize(sc.ref[3 * i], sc.ref[3 * i + 1], sc.ref[3 * i + 2], false, 0, 0, kW, kH,
                  [&](const Fragment &f) { frags[(size_t)f.y * kW + f.x].push_back(f.depth); });
    for (int f = FX_DEPTH_NEVER; f <= FX_DEPTH_ALWAYS; ++f) {
        bool reversed = f == FX_DEPTH_GREATER || f == FX_DEPTH_GEQUAL;
        uint16_t clear_depth = reversed ? 0 : 65535;
        harness::Options o;
        o.width = kW;
        o.height = kH;
        o.clear_depth = clear_depth;
        harness::CoreTarget tg(o);
        fx_state st = harness::plain_state();
        st.depth_test = 1;
        st.depth_write = 1;
        st.depth_func = (uint8_t)f;
        st.shade = FX_SHADE_FLAT;
        tg.render(st, [&](fx_context *ctx) {
            for (int i = 0; i < kTris; ++i) fx_raster_triangle(ctx, &sc.fx[3 * i], &sc.fx[3 * i + 1], &sc.fx[3 * i + 2]);
        });
        EXPECT_TRUE(tg.guards_intact());
        Target ref(kW, kH);
        ref.clear(glm::dvec3(0), clear_depth);
        State rs;
        rs.depth_test = true;
        rs.depth_func = (DepthFunc)f;
        rs.flat = true;
        for (int i = 0; i < kTris; ++i) ref.draw_triangle(rs, sc.ref[3 * i], sc.ref[3 * i + 1], sc.ref[3 * i + 2]);
        std::vector<uint8_t> want = ref.rgb8();
        long checked = 0, wrong_surface = 0, ambiguous = 0, depth_off = 0, drawn = 0;
        for (size_t p = 0; p < frags.size(); ++p) {
            std::vector<double> d = frags[p];
            d.push_back(clear_depth);
            std::sort(d.begin(), d.end());
            bool clear_gap = true;
            for (size_t k = 1; k < d.size(); ++k) clear_gap = clear_gap && d[k] - d[k - 1] > 2.0;
            if (!clear_gap) { ++ambiguous; continue; }
            ++checked;
            bool same = std::equal(want.begin() + 3 * p, want.begin() + 3 * p + 3, tg.frame.begin() + 3 * p);
            wrong_surface += !same;
            drawn += want[3 * p] != 0;
            double dz = std::fabs(ref.depth((int)(p % kW), (int)(p / kW)) - tg.frame_depth[p]);
            depth_off += dz > 1.0;
        }
        std::printf("[ depth ] %-8s %ld pixels checked (%ld with surfaces closer than 2 units skipped), "
                    "%ld drawn: %ld wrong surface, %ld depth values off by more than 1\n",
                    func_name(f), checked, ambiguous, drawn, wrong_surface, depth_off);
        EXPECT_GE(checked, 7600);   // measured 7679 of 7680
        EXPECT_LE(ambiguous, 4);    // measured 1
        EXPECT_EQ(wrong_surface, 0) << func_name(f);
        EXPECT_EQ(depth_off, 0) << func_name(f);
        if (f != FX_DEPTH_NEVER && f != FX_DEPTH_EQUAL) {
            EXPECT_GE(drawn, 7200) << func_name(f);  // measured 7277
        } else {
            EXPECT_EQ(drawn, 0) << func_name(f);     // nothing is equal to the clear depth
        }
    }
}

TEST(ConformanceDepth, DepthWriteOffKeepsTheClearDepth) {
    Scene sc = make_scene(9, true);
    harness::Options o;
    o.width = kW;
    o.height = kH;
    harness::CoreTarget tg(o);
    fx_state st = harness::plain_state();
    st.depth_test = 1;
    st.depth_write = 0;
    st.depth_func = FX_DEPTH_LESS;
    st.shade = FX_SHADE_FLAT;
    tg.render(st, [&](fx_context *ctx) {
        for (int i = 0; i < kTris; ++i) fx_raster_triangle(ctx, &sc.fx[3 * i], &sc.fx[3 * i + 1], &sc.fx[3 * i + 2]);
    });
    Target ref(kW, kH);
    State rs;
    rs.depth_test = true;
    rs.depth_write = false;
    rs.depth_func = DepthFunc::Less;
    rs.flat = true;
    for (int i = 0; i < kTris; ++i) ref.draw_triangle(rs, sc.ref[3 * i], sc.ref[3 * i + 1], sc.ref[3 * i + 2]);
    Diff d = compare_rgb8(ref.rgb8(), tg.frame);
    long not_clear = 0;
    for (uint16_t z : tg.frame_depth) not_clear += z != 65535;
    std::printf("[ depth ] write off: %ld pixels differ from the oracle (last drawn wins), %ld depth values changed\n",
                d.differing, not_clear);
    EXPECT_EQ(d.differing, 0);
    EXPECT_EQ(not_clear, 0);
}

TEST(ConformanceDepth, BlendingMatchesTheOracle) {
    for (fx_blend b : {FX_BLEND_ALPHA, FX_BLEND_ADD}) {
        Scene sc = make_scene(b == FX_BLEND_ALPHA ? 10 : 11, false);
        harness::Options o;
        o.width = kW;
        o.height = kH;
        o.clear[0] = 30;
        o.clear[1] = 60;
        o.clear[2] = 90;
        harness::CoreTarget tg(o);
        fx_state st = harness::plain_state();
        st.blend = (uint8_t)b;
        int n = b == FX_BLEND_ADD ? 60 : kTris;  // additive saturates quickly
        tg.render(st, [&](fx_context *ctx) {
            for (int i = 0; i < n; ++i) fx_raster_triangle(ctx, &sc.fx[3 * i], &sc.fx[3 * i + 1], &sc.fx[3 * i + 2]);
        });
        Target ref(kW, kH);
        ref.clear(glm::dvec3(30, 60, 90));
        State rs;
        rs.blend = b == FX_BLEND_ALPHA ? Blend::Alpha : Blend::Add;
        for (int i = 0; i < n; ++i) ref.draw_triangle(rs, sc.ref[3 * i], sc.ref[3 * i + 1], sc.ref[3 * i + 2]);
        Diff d = compare_rgb(ref.colors(), tg.frame);
        long layered = 0;
        for (int y = 0; y < kH; ++y)
            for (int x = 0; x < kW; ++x) layered += ref.hits(x, y) >= 2;
        std::printf("[ blend ] %s: %d triangles, %ld pixels with 2+ layers; PSNR %.2f dB, max error %d "
                    "over %ld pixels\n",
                    b == FX_BLEND_ALPHA ? "alpha" : "add", n, layered, d.psnr, d.max_error, d.pixels);
        bool alpha = b == FX_BLEND_ALPHA;
        EXPECT_GT(layered, alpha ? 5200 : 3200);  // measured 5431, 3329
        EXPECT_EQ(d.pixels, (long)kW * kH);
        // Each layer rounds to 8 bits in fixel (the frame buffer holds bytes) and not in the
        // oracle: errors of about half a level per layer may add up, but they are unbiased.
        EXPECT_GE(d.psnr, alpha ? 56.6 : 63.2);    // measured 57.07 dB, 63.73 dB
        EXPECT_LE(d.max_error, alpha ? 3 : 2);     // measured 2, 1
    }
}
