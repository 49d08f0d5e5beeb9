// Watertight: closed meshes (a UV sphere, a jittered grid with alternating diagonals, a fan)
// drawn with additive blending of a small constant. Every covered pixel must hold exactly
// one increment: no gaps on shared edges (the oracle's union says where they must be) and
// no double hits. The sphere without culling shows front and back: exactly two.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "core_harness.h"
#include "reference/fxref_scenes.h"

using namespace fxref;

namespace {

constexpr int kW = 160, kH = 128;

struct Result {
    std::map<int, long> hist;  // increments per pixel -> count
    long gaps = 0, extra = 0;  // vs the oracle's union of coverage
};

Result draw_mesh(const std::vector<Tri16> &mesh, fx_format fmt, fx_cull cull, int band_height, int expect_hits) {
    harness::Options o;
    o.width = kW;
    o.height = kH;
    o.format = fmt;
    o.band_height = band_height;
    harness::CoreTarget tg(o);
    EXPECT_EQ(tg.init_status, FX_OK);
    fx_state st = harness::plain_state();
    st.blend = FX_BLEND_ADD;
    st.cull = (uint8_t)cull;
    // The increment: 8 per channel (RGB565: 1 step of red and blue, 2 of green).
    tg.render(st, [&](fx_context *ctx) {
        for (const Tri16 &t : mesh) {
            fx_raster_vertex a = harness::rv(t.x[0], t.y[0], 8, 8, 8), b = harness::rv(t.x[1], t.y[1], 8, 8, 8),
                             c = harness::rv(t.x[2], t.y[2], 8, 8, 8);
            fx_raster_triangle(ctx, &a, &b, &c);
        }
    });
    EXPECT_TRUE(tg.guards_intact());
    // The oracle's union of coverage (culling as fixel's state says: only for the count).
    Target ref(kW, kH);
    State rs;
    rs.cull = cull == FX_CULL_BACK ? Cull::Back : cull == FX_CULL_FRONT ? Cull::Front : Cull::None;
    for (const Tri16 &t : mesh) ref.draw_triangle(rs, vertex16(t.x[0], t.y[0]), vertex16(t.x[1], t.y[1]), vertex16(t.x[2], t.y[2]));
    Result r;
    for (int y = 0; y < kH; ++y)
        for (int x = 0; x < kW; ++x) {
            int hits;
            if (fmt == FX_FMT_RGB888) {
                int v = tg.px(x, y, 0);
                hits = v % 8 ? -1 : v / 8;
                if (tg.px(x, y, 1) != v || tg.px(x, y, 2) != v) hits = -1;
            } else {  // RGB565 little-endian: one increment is r5 = 1, g6 = 2, b5 = 1
                size_t i = ((size_t)y * kW + x) * 2;
                unsigned v = tg.frame[i] | tg.frame[i + 1] << 8, r5 = v >> 11, g6 = (v >> 5) & 63, b5 = v & 31;
                hits = (r5 == b5 && g6 == 2 * r5) ? (int)r5 : -1;
            }
            r.hist[hits]++;
            bool want = ref.coverage(x, y) > 0;
            if (want && hits == 0) r.gaps++;
            if (!want && hits != 0) r.extra++;
            if (want) {
                EXPECT_EQ(hits, expect_hits) << x << "," << y;
            }
        }
    return r;
}

void report(const char *name, const Result &r) {
    std::printf("[ watertight ] %-28s", name);
    for (auto &kv : r.hist) std::printf(" %d hits: %ld px;", kv.first, kv.second);
    std::printf(" gaps %ld, outside %ld\n", r.gaps, r.extra);
}

}  // namespace

TEST(ConformanceWatertight, SphereCulledIsHitOnce) {
    std::vector<Tri16> sphere = mesh_sphere(80.3, 63.7, 55.1, 32, 24, 0.7);
    for (int band : {kH, 7}) {
        for (fx_format fmt : {FX_FMT_RGB888, FX_FMT_RGB565_LE}) {
            for (fx_cull cull : {FX_CULL_BACK, FX_CULL_FRONT}) {
                Result r = draw_mesh(sphere, fmt, cull, band, 1);
                char name[64];
                std::snprintf(name, sizeof name, "sphere %s %s band %d", fmt == FX_FMT_RGB888 ? "rgb888" : "rgb565",
                              cull == FX_CULL_BACK ? "cull back" : "cull front", band);
                report(name, r);
                EXPECT_EQ(r.hist.size(), 2u);  // 0 or 1 only
                EXPECT_GT(r.hist[1], 9400);  // measured 9488
                EXPECT_EQ(r.gaps + r.extra, 0);
            }
        }
    }
}

TEST(ConformanceWatertight, SphereUnculledIsHitTwice) {
    std::vector<Tri16> sphere = mesh_sphere(79.6, 64.2, 50.4, 24, 16, 2.1);
    Result r = draw_mesh(sphere, FX_FMT_RGB888, FX_CULL_NONE, kH, 2);
    report("sphere no culling", r);
    EXPECT_EQ(r.hist.size(), 2u);  // 0 or 2 only
    EXPECT_GT(r.hist[2], 7800);  // measured 7911
    EXPECT_EQ(r.gaps + r.extra, 0);
}

TEST(ConformanceWatertight, GridAndFanAreHitOnce) {
    struct M { const char *name; std::vector<Tri16> tris; long min_hit; } meshes[] = {
        {"grid 24x18 jittered", mesh_grid(3, 4, 24, 18, 96, 11), 15400},  // measured 15552 px
        {"grid 50x40 small cells", mesh_grid(0, 0, 50, 40, 51, 12), 20000},  // measured 20193
        {"fan 61 spokes", mesh_fan(80.5, 64.25, 60, 61, 13), 6950},  // measured 7020
        {"fan 200 spokes", mesh_fan(70.1, 60.3, 55, 200, 14), 6150},  // measured 6205
    };
    for (auto &m : meshes) {
        for (fx_format fmt : {FX_FMT_RGB888, FX_FMT_RGB565_LE}) {
            Result r = draw_mesh(m.tris, fmt, FX_CULL_NONE, 16, 1);
            char name[64];
            std::snprintf(name, sizeof name, "%s %s", m.name, fmt == FX_FMT_RGB888 ? "rgb888" : "rgb565");
            report(name, r);
            EXPECT_EQ(r.hist.size(), 2u) << m.name;
            EXPECT_GT(r.hist[1], m.min_hit) << m.name;
            EXPECT_EQ(r.gaps + r.extra, 0) << m.name;
        }
    }
}
