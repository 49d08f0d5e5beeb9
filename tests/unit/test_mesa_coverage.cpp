// Coverage against Mesa's llvmpipe: the same random triangles (tiny, slivers, huge,
// off-screen, fans, vertices on pixel corners and centres, all on the 1/16 grid) must give
// the same pixels in Mesa, in the oracle and in fixel's span rasteriser. OSMesa missing or
// not llvmpipe is a FAILURE, not a skip (the bootstrap installs it).
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>

#include "core_harness.h"
#include "mesa_harness.h"
#include "reference/fxref_scenes.h"

using namespace fxref;

// Under the san profile: Mesa itself keeps a few hundred bytes from context creation until
// exit. Suppress leaks allocated inside libOSMesa only; our own code is still checked.
extern "C" const char *__lsan_default_suppressions() { return "leak:libOSMesa.so\n"; }

namespace {
constexpr int kW = 64, kH = 64, kMargin = 96;  // GL target 256 x 256
constexpr int kTriangles = 3000;
}  // namespace

TEST(MesaCoverage, OracleMatchesLlvmpipe) {
    MesaCoverage mesa(kW, kH, kMargin);
    ASSERT_TRUE(mesa.ok()) << "OSMesa context could not be created (libosmesa6 missing?)";
    ASSERT_NE(mesa.renderer().find("llvmpipe"), std::string::npos) << "renderer: " << mesa.renderer();
    auto t0 = std::chrono::steady_clock::now();
    std::vector<Tri16> tris = random_triangles(0x3e5a, kTriangles, kW, kH, kMargin - 8);
    long mismatched_pixels = 0, mismatched_tris = 0, covered = 0, compared = 0;
    for (const Tri16 &t : tris) {
        ASSERT_TRUE(mesa.fits(t));
        std::vector<uint8_t> a = mesa.coverage(t), b = coverage_mask(t, kW, kH);
        long bad = 0;
        for (size_t i = 0; i < a.size(); ++i) {
            bad += a[i] != b[i];
            covered += b[i];
        }
        if (bad && mismatched_tris < 5)
            ADD_FAILURE() << "triangle (" << kind_name(t.kind) << ") " << t.x[0] << "," << t.y[0] << " "
                          << t.x[1] << "," << t.y[1] << " " << t.x[2] << "," << t.y[2] << " /16: " << bad
                          << " pixels differ";
        mismatched_pixels += bad;
        mismatched_tris += bad != 0;
        compared++;
    }
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ mesa ] oracle vs %s: %ld triangles, %ld covered pixels, %ld mismatched pixels "
                "in %ld triangles (%.2f s)\n",
                mesa.renderer().c_str(), compared, covered, mismatched_pixels, mismatched_tris, secs);
    EXPECT_EQ(mismatched_pixels, 0);
    EXPECT_EQ(mismatched_tris, 0);
    EXPECT_EQ(compared, kTriangles);
    EXPECT_GT(covered, 900000);  // measured 922236
}

TEST(MesaCoverage, SpanRasteriserMatchesLlvmpipe) {
    MesaCoverage mesa(kW, kH, kMargin);
    ASSERT_TRUE(mesa.ok()) << "OSMesa context could not be created (libosmesa6 missing?)";
    ASSERT_NE(mesa.renderer().find("llvmpipe"), std::string::npos) << "renderer: " << mesa.renderer();
    harness::Options o;
    o.width = kW;
    o.height = kH;
    o.format = FX_FMT_RGB565_BE;  // the panel format: the specialised span loops
    harness::CoreTarget core(o);
    ASSERT_EQ(core.init_status, FX_OK);
    fx_state st = harness::plain_state();
    auto t0 = std::chrono::steady_clock::now();
    std::vector<Tri16> tris = random_triangles(0xf1e1, kTriangles, kW, kH, kMargin - 8);
    long mismatched_pixels = 0, mismatched_tris = 0, covered = 0, compared = 0;
    for (const Tri16 &t : tris) {
        ASSERT_TRUE(mesa.fits(t));
        core.render(st, [&](fx_context *ctx) { harness::draw_tri16(ctx, t); });
        std::vector<uint8_t> a = mesa.coverage(t), b = core.coverage();
        long bad = 0;
        for (size_t i = 0; i < a.size(); ++i) {
            bad += a[i] != b[i];
            covered += a[i];
        }
        if (bad && mismatched_tris < 5) ADD_FAILURE() << harness::tri_str(t) << ": " << bad << " pixels differ";
        mismatched_pixels += bad;
        mismatched_tris += bad != 0;
        compared++;
    }
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ mesa ] fixel vs %s: %ld triangles, %ld covered pixels, %ld mismatched pixels "
                "in %ld triangles (%.2f s)\n",
                mesa.renderer().c_str(), compared, covered, mismatched_pixels, mismatched_tris, secs);
    EXPECT_TRUE(core.guards_intact());
    EXPECT_EQ(mismatched_pixels, 0);
    EXPECT_EQ(mismatched_tris, 0);
    EXPECT_EQ(compared, kTriangles);
    EXPECT_GT(covered, 850000);  // measured 866226
}
