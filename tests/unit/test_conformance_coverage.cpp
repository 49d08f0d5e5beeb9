// Coverage: fixel's span rasteriser against the oracle, pixel for pixel, over >= 10,000
// random triangles of every kind (tiny, slivers, huge, off-screen, fans sharing edges,
// vertices on pixel corners and centres, all on the 1/16 grid), each drawn alone into a
// small target, through every span loop (formats x depth x blend x shading). Zero mismatches.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "core_harness.h"
#include "reference/fxref_scenes.h"

using namespace fxref;
using harness::CoreTarget;

namespace {

constexpr int kW = 48, kH = 40;

struct Tally {
    long tris = 0, covered = 0, bad_pixels = 0, bad_tris = 0, per_kind[kKindCount] = {};
};

// The state variant for triangle i: every specialised loop gets its share. All of them
// draw white over black, so "covered" == "any byte non-zero".
void variant(int i, fx_format *fmt, fx_state *s) {
    static const fx_format fmts[] = {FX_FMT_RGB565_LE, FX_FMT_RGB888, FX_FMT_RGB565_BE, FX_FMT_L8};
    *fmt = fmts[i % 4];
    *s = harness::plain_state();
    int v = (i / 4) % 6;
    s->depth_test = v == 1 || v == 4;
    s->depth_write = v == 1;
    s->depth_func = v == 4 ? FX_DEPTH_LESS : FX_DEPTH_LEQUAL;
    s->blend = v == 2 ? FX_BLEND_ALPHA : v == 3 ? FX_BLEND_ADD : FX_BLEND_OFF;
    s->shade = v == 5 ? FX_SHADE_FLAT : FX_SHADE_GOURAUD;
}

void run_batch(const std::vector<Tri16> &tris, Tally &t, int seed_offset) {
    CoreTarget *targets[4] = {};
    static const fx_format fmts[] = {FX_FMT_RGB565_LE, FX_FMT_RGB888, FX_FMT_RGB565_BE, FX_FMT_L8};
    for (int k = 0; k < 4; ++k) {
        harness::Options o;
        o.width = kW;
        o.height = kH;
        o.format = fmts[k];
        targets[k] = new CoreTarget(o);
        ASSERT_EQ(targets[k]->init_status, FX_OK);
    }
    for (size_t i = 0; i < tris.size(); ++i) {
        fx_format fmt;
        fx_state st;
        variant((int)i + seed_offset, &fmt, &st);
        CoreTarget &tg = *targets[(i + seed_offset) % 4];
        ASSERT_EQ(tg.options().format, fmt);
        tg.render(st, [&](fx_context *ctx) { harness::draw_tri16(ctx, tris[i]); });
        std::vector<uint8_t> got = tg.coverage(), want = coverage_mask(tris[i], kW, kH);
        long bad = 0, cov = 0;
        for (size_t p = 0; p < got.size(); ++p) {
            bad += got[p] != want[p];
            cov += want[p];
        }
        if (bad && t.bad_tris < 8) {
            int first = -1;
            for (size_t p = 0; p < got.size() && first < 0; ++p)
                if (got[p] != want[p]) first = (int)p;
            ADD_FAILURE() << harness::tri_str(tris[i]) << " format " << fmt << " blend " << (int)st.blend << " depth "
                          << (int)st.depth_test << ": " << bad << " pixels differ, first at (" << first % kW << ","
                          << first / kW << ") oracle " << (int)want[first];
        }
        t.tris++;
        t.covered += cov;
        t.bad_pixels += bad;
        t.bad_tris += bad != 0;
        t.per_kind[tris[i].kind] += bad;
    }
    for (CoreTarget *tg : targets) {
        EXPECT_TRUE(tg->guards_intact());
        delete tg;
    }
}

}  // namespace

TEST(ConformanceCoverage, SpanRasteriserEqualsOracle) {
    auto t0 = std::chrono::steady_clock::now();
    Tally t;
    // Most triangles around the target (extent 64 px); a share with vertices up to the
    // guard band (8000 px away) so that edge walks start far off-screen.
    run_batch(random_triangles(20261213, 10000, kW, kH, 64), t, 0);
    run_batch(random_triangles(777, 2000, kW, kH, 8000), t, 1);
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ coverage ] %ld triangles, %ld covered pixels, %ld mismatched pixels in %ld triangles (%.2f s)\n",
                t.tris, t.covered, t.bad_pixels, t.bad_tris, secs);
    for (int k = 0; k < kKindCount; ++k)
        if (t.per_kind[k]) std::printf("[ coverage ]   %s: %ld mismatched pixels\n", kind_name(k), t.per_kind[k]);
    EXPECT_EQ(t.tris, 12000);
    EXPECT_GT(t.covered, 1800000);  // measured 1864682
    EXPECT_EQ(t.bad_pixels, 0);
    EXPECT_EQ(t.bad_tris, 0);
}

TEST(ConformanceCoverage, NarrowTrianglesWithVerticesOnCentreRows) {
    // Found by the extreme-input suite: thin triangles whose top or middle vertex sits on a
    // row of pixel centres (y = 52.5, 55.5). Hand-checked (and Mesa agrees): the first
    // covers nothing in column 0 (at row 52 it spans x 0.375 .. 0.472, below that less than
    // 0.5), the second covers no centre at all (its only centre row, 56.5, lies below it).
    Tri16 tris[] = {{{6, 16, 1}, {840, 379, 1198}, kNarrow}, {{10, 26, 4}, {891, 888, 906}, kNarrow}};
    for (int band : {97, 5}) {
        harness::Options o;
        o.width = 8;
        o.height = 97;
        o.band_height = band;
        CoreTarget tg(o);
        for (const Tri16 &t : tris) {
            tg.render(harness::plain_state(), [&](fx_context *ctx) { harness::draw_tri16(ctx, t); });
            std::vector<uint8_t> got = tg.coverage(), want = coverage_mask(t, 8, 97);
            long bad = 0, n = 0;
            for (size_t i = 0; i < got.size(); ++i) { bad += got[i] != want[i]; n += want[i]; }
            EXPECT_EQ(bad, 0) << harness::tri_str(t) << " band " << band;
            EXPECT_LE(n, 4);
        }
    }
}

TEST(ConformanceCoverage, HandPickedTies) {
    // Hand-computed: a square on pixel centres split both ways; a centre shared by 6 fan
    // triangles is drawn exactly once; horizontal and vertical edges through centres.
    CoreTarget tg([] {
        harness::Options o;
        o.width = 16;
        o.height = 16;
        return o;
    }());
    fx_state st = harness::plain_state();
    st.blend = FX_BLEND_ADD;
    auto tri = [](fx_context *c, int x0, int y0, int x1, int y1, int x2, int y2) {
        fx_raster_vertex a = harness::rv(x0, y0, 1, 1, 1), b = harness::rv(x1, y1, 1, 1, 1), d = harness::rv(x2, y2, 1, 1, 1);
        fx_raster_triangle(c, &a, &b, &d);
    };
    tg.render(st, [&](fx_context *c) {
        // Square (0.5 .. 4.5)^2 in two triangles: pixels 0..3 x 0..3.
        tri(c, 8, 8, 72, 8, 72, 72);
        tri(c, 8, 8, 72, 72, 8, 72);
        // A hexagon fan around the centre of pixel (10, 10), vertices on centres too.
        int cx = 10 * 16 + 8, cy = 10 * 16 + 8;
        int ring[6][2] = {{48, 0}, {16, 48}, {-32, 48}, {-48, 0}, {-16, -48}, {32, -48}};
        for (int k = 0; k < 6; ++k)
            tri(c, cx, cy, cx + ring[k][0], cy + ring[k][1], cx + ring[(k + 1) % 6][0], cy + ring[(k + 1) % 6][1]);
    });
    for (int y = 0; y < 16; ++y) {
        for (int x = 0; x < 16; ++x) {
            if (x < 7 && y < 7) {
                EXPECT_EQ(tg.px(x, y, 0), (x < 4 && y < 4) ? 1 : 0) << x << "," << y;
            }
            EXPECT_LE(tg.px(x, y, 0), 1) << x << "," << y;  // never twice
        }
    }
    EXPECT_EQ(tg.px(10, 10, 0), 1);  // the shared centre: exactly once
}
