// Homogeneous clipping in the vertex stage against a double-precision Sutherland-Hodgman
// written here (same planes, same cut rule), and what reaches the rasteriser (through a
// spy): pieces of clipped triangles, their winding, the provoking colour, lines, points,
// and extreme inputs that must neither overflow nor leave the guard band.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "pipeline_spy.h"

namespace {

double d(fx32 v) { return v / 65536.0; }
fx32 q(double v) { return (fx32)std::llround(v * 65536.0); }

struct DV {
    glm::dvec4 pos;
    glm::dvec4 col;
    glm::dvec2 uv;
};

DV to_dv(const fx_clip_vertex &v)
{
    return {{d(v.x), d(v.y), d(v.z), d(v.w)}, {double(v.r), double(v.g), double(v.b), double(v.a)},
            {d(v.u), d(v.v)}};
}

// The planes of the vertex stage, >= 0 inside, in the order it applies them.
double plane(int k, const glm::dvec4 &p, double kx, double ky)
{
    const double eps = FX_PIPELINE_W_MIN / 65536.0;
    switch (k) {
    case 0: return p.w - eps;
    case 1: return p.z + p.w;
    case 2: return p.w - p.z;
    case 3: return kx * p.w + p.x;
    case 4: return kx * p.w - p.x;
    case 5: return ky * p.w + p.y;
    default: return ky * p.w - p.y;
    }
}

DV lerp(const DV &a, const DV &b, double t)
{
    return {a.pos + (b.pos - a.pos) * t, a.col + (b.col - a.col) * t, a.uv + (b.uv - a.uv) * t};
}

// Wholly outside one side of the view volume |x|, |y|, |z| <= w (or w <= 0): invisible.
bool ref_reject(const std::vector<DV> &poly)
{
    for (int axis = 0; axis < 3; axis++)
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            bool all = true;
            for (const DV &v : poly)
                all = all && sgn * v.pos[axis] > v.pos.w;
            if (all)
                return true;
        }
    bool all_behind = true;
    for (const DV &v : poly)
        all_behind = all_behind && v.pos.w < FX_PIPELINE_W_MIN / 65536.0;
    return all_behind;
}

std::vector<DV> ref_clip(std::vector<DV> poly, double kx, double ky)
{
    if (ref_reject(poly))
        return {};
    for (int k = 0; k < 7 && !poly.empty(); k++) {
        std::vector<DV> out;
        size_t n = poly.size();
        for (size_t i = 0; i < n; i++) {
            const DV &a = poly[i], &b = poly[(i + 1) % n];
            double da = plane(k, a.pos, kx, ky), db = plane(k, b.pos, kx, ky);
            if (da >= 0) {
                out.push_back(a);
                if (db < 0)
                    out.push_back(lerp(a, b, da / (da - db)));
            } else if (db >= 0) {
                out.push_back(lerp(b, a, db / (db - da)));
            }
        }
        poly = out;
    }
    if (poly.size() < 3)
        poly.clear();
    return poly;
}

struct Px { double x, y; };
Px ref_screen(const glm::dvec4 &c, int w, int h)
{
    return {(c.x / c.w + 1) * w / 2.0, (1 - c.y / c.w) * h / 2.0};
}

// Doubled signed area on a y-down screen (any consistent sign will do for comparisons).
double area2(Px a, Px b, Px c) { return (b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y); }
double area2_16(const fx_raster_vertex &a, const fx_raster_vertex &b, const fx_raster_vertex &c)
{
    return ((double)b.x - a.x) * ((double)c.y - a.y) - ((double)c.x - a.x) * ((double)b.y - a.y);
}

fx_clip_vertex cv(double x, double y, double z, double w, uint8_t r = 0, uint8_t g = 0,
                  uint8_t b = 0, uint8_t a = 255, double u = 0, double v = 0)
{
    return {q(x), q(y), q(z), q(w), r, g, b, a, q(u), q(v)};
}

class PipelineClip : public ::testing::Test {
protected:
    fx_context ctx;
    fx_pipeline p;
    glm::dmat4 proj_{1.0};
    int W = 320, H = 240;
    void SetUp() override { init(0); }
    void init(int flat)
    {
        spy_context(&ctx, W, H, flat);
        ASSERT_EQ(fx_pipeline_init(&p, &ctx, nullptr, 0), FX_OK);
    }
    double kx() const { return d(p.guard_kx); }
    double ky() const { return d(p.guard_ky); }
    bool in_guard(const fx_raster_vertex &v) const
    {
        return std::abs((int64_t)v.x) <= FX_GUARD_SUB && std::abs((int64_t)v.y) <= FX_GUARD_SUB;
    }
};

// Eye-space triangles through perspective projections (the vertex stage's real input):
// the clipped polygon against the double reference, vertex by vertex.
TEST_F(PipelineClip, PolygonMatchesDoubleSutherlandHodgman)
{
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u01(0, 1);
    int compared = 0, clipped = 0, count_mismatch = 0;
    double worst_pos = 0, worst_col = 0, worst_uv = 0, worst_px = 0;
    for (int iter = 0; iter < 20000; iter++) {
        if (iter % 100 == 0) {
            double n = 0.05 + u01(rng), f = 10 + 40 * u01(rng);
            proj_ = glm::perspective(glm::radians(40 + 60 * u01(rng)), 320.0 / 240, n, f);
        }
        bool far = iter % 8 == 0;   // some vertices far beyond the guard band
        fx_clip_vertex v[3];
        for (auto &x : v) {
            double s = far ? 400 : 6;
            glm::dvec4 e(s * (2 * u01(rng) - 1), s * (2 * u01(rng) - 1), -30 * u01(rng) + 4, 1);
            glm::dvec4 c = proj_ * e;
            x = cv(c.x, c.y, c.z, c.w, (uint8_t)(255 * u01(rng)), (uint8_t)(255 * u01(rng)),
                   (uint8_t)(255 * u01(rng)), (uint8_t)(255 * u01(rng)), 16 * u01(rng) - 8,
                   16 * u01(rng) - 8);
        }
        fx_clip_vertex out[FX_PIPELINE_MAX_POLY];
        int n = fx_pipeline_clip_polygon(&p, v, out);
        std::vector<DV> ref = ref_clip({to_dv(v[0]), to_dv(v[1]), to_dv(v[2])}, kx(), ky());
        if ((size_t)n != ref.size()) {
            count_mismatch++;   // a vertex within rounding of a plane: allowed, rarely
            continue;
        }
        compared++;
        if (n != 3)
            clipped++;
        for (int i = 0; i < n; i++) {
            DV got = to_dv(out[i]);
            // w: an absolute few LSB, plus the far plane's ill-conditioning (w - z is
            // small there, so an LSB of w or z moves the cut a long way along the edge).
            double ew = std::fabs(got.pos.w - ref[i].pos.w) * 65536;
            worst_pos = std::fmax(worst_pos, ew / (1 + 1e-4 * std::fabs(ref[i].pos.w) * 65536));
            ASSERT_LE(ew, 4.0 + 1e-4 * std::fabs(ref[i].pos.w) * 65536) << "iter " << iter;
            for (int k = 0; k < 4; k++) {
                double ec = std::fabs(got.col[k] - ref[i].col[k]);
                worst_col = std::fmax(worst_col, ec);
                ASSERT_LE(ec, 1.5) << "iter " << iter;   // rounded to 8 bits per cut
            }
            for (int k = 0; k < 2; k++) {
                double e = std::fabs(got.uv[k] - ref[i].uv[k]) * 65536;
                worst_uv = std::fmax(worst_uv, e);
                // uv spans 16 units here: 1e-2 is 6e-4 of it (the far plane's t, see w).
                ASSERT_LE(e, 0.01 * 65536) << "iter " << iter;
            }
            // Depth in buffer units.
            double dz = std::fabs(got.pos.z / got.pos.w - ref[i].pos.z / ref[i].pos.w) * 32767.5;
            // z and w of a cut point carry ~1-2 LSB each: ~2^-16 / w of NDC z.
            ASSERT_LE(dz, 1.0 + 3.0 / ref[i].pos.w) << "iter " << iter;
            // On screen (and near it) the projected vertex is within 1/32 px.
            Px sg = ref_screen(got.pos, W, H), sr = ref_screen(ref[i].pos, W, H);
            double e = std::fmax(std::fabs(sg.x - sr.x), std::fabs(sg.y - sr.y));
            if (std::fabs(sr.x - W / 2.0) < W && std::fabs(sr.y - H / 2.0) < H) {
                worst_px = std::fmax(worst_px, e);
                ASSERT_LE(e, 1.0 / 32) << "iter " << iter;
            } else {
                // Off screen: relative to the distance from the viewport centre.
                double r = std::fmax(std::fabs(sr.x - W / 2.0), std::fabs(sr.y - H / 2.0));
                ASSERT_LE(e, 1.0 / 32 + 5e-4 * r) << "iter " << iter;
            }
        }
    }
    std::printf("compared %d (%d clipped), count mismatches %d; worst w %.2f LSB (scaled), colour %.2f, "
                "uv %.2f LSB, on-screen %.4f px\n",
                compared, clipped, count_mismatch, worst_pos, worst_col, worst_uv, worst_px);
    EXPECT_EQ(compared, 20000);
    EXPECT_GT(clipped, 10000);     // measured 10092
    EXPECT_LE(count_mismatch, 2);  // measured 0
    // The worst of each, measured 0.60 LSB, 1.49, 290.12 LSB (4.4e-3), 0.0202 px:
    EXPECT_LE(worst_pos, 0.7);
    EXPECT_LE(worst_col, 1.6);
    EXPECT_LE(worst_uv, 320.0);
    EXPECT_LE(worst_px, 0.022);
}

// A perspective camera; triangle with one and with two vertices behind it.
TEST_F(PipelineClip, NearPlaneCutsTriangleBehindCamera)
{
    glm::dmat4 proj = glm::perspective(glm::radians(60.0), 320.0 / 240, 0.5, 50.0);
    struct Case { glm::dvec3 e[3]; size_t expect_n; };
    const Case cases[] = {
        {{{-1, -0.5, -3}, {1, -0.5, -3}, {0, -0.5, 2}}, 4},     // one vertex behind (z_eye > 0)
        {{{-1, -0.5, -3}, {1, -0.5, 2}, {0.2, -0.4, 1}}, 3},    // two behind
        {{{-1, -0.5, 1}, {1, -0.5, 2}, {0.2, -0.4, 1}}, 0},     // all behind
    };
    for (const Case &cs : cases) {
        fx_clip_vertex v[3];
        std::vector<DV> dv;
        for (int i = 0; i < 3; i++) {
            glm::dvec4 c = proj * glm::dvec4(cs.e[i], 1);
            v[i] = cv(c.x, c.y, c.z, c.w, (uint8_t)(i == 0) * 255, (uint8_t)(i == 1) * 255,
                      (uint8_t)(i == 2) * 255, 255, i, 2 * i);
            dv.push_back(to_dv(v[i]));
        }
        std::vector<DV> ref = ref_clip(dv, kx(), ky());
        ASSERT_EQ(ref.size(), cs.expect_n);
        spy().clear();
        fx_draw_clip_triangle(&p, v);
        ASSERT_EQ(spy().tris.size(), cs.expect_n ? cs.expect_n - 2 : 0);
        if (!cs.expect_n)
            continue;
        // The pieces' vertices are the reference polygon's, projected (fan from vertex 2's
        // position, which survives in these cases only for the first).
        double area_ref = 0, area_got = 0;
        for (size_t i = 1; i + 1 < ref.size(); i++) {
            Px a = ref_screen(ref[0].pos, W, H), b = ref_screen(ref[i].pos, W, H),
               c = ref_screen(ref[i + 1].pos, W, H);
            area_ref += area2(a, b, c);
        }
        for (const SpyTri &t : spy().tris) {
            area_got += area2_16(t.v[0], t.v[1], t.v[2]) / 256.0;
            for (const fx_raster_vertex &rv : t.v) {
                EXPECT_GE(rv.w, q(0.5) - 2);   // nothing from behind the near plane
                EXPECT_LE(rv.z, 65535u << 16);
                // Each emitted vertex is one of the reference polygon's vertices.
                double best = 1e9;
                const DV *match = nullptr;
                for (const DV &r : ref) {
                    Px s = ref_screen(r.pos, W, H);
                    double e = std::fmax(std::fabs(rv.x / 16.0 - s.x), std::fabs(rv.y / 16.0 - s.y));
                    if (e < best) { best = e; match = &r; }
                }
                EXPECT_LE(best, 1.0 / 16);
                ASSERT_NE(match, nullptr);
                EXPECT_NEAR(rv.r, match->col.r, 1.0);
                EXPECT_NEAR(rv.g, match->col.g, 1.0);
                EXPECT_NEAR(rv.b, match->col.b, 1.0);
                EXPECT_NEAR(d(rv.u), match->uv.x, 1e-4);
                EXPECT_NEAR(d(rv.v), match->uv.y, 1e-4);
                double depth = (match->pos.z / match->pos.w + 1) / 2 * 65535;
                EXPECT_NEAR(rv.z / 65536.0, depth, 2.0);
            }
        }
        EXPECT_NEAR(area_got, area_ref, 1e-3 * std::fabs(area_ref) + 1.0);
    }
}

// Orientation of every piece equals the orientation of the clipped polygon as seen on
// the screen (GL's facing rule), so the rasteriser's culling stays right.
TEST_F(PipelineClip, ClippedPiecesKeepWinding)
{
    std::mt19937 rng(9);
    std::uniform_real_distribution<double> u01(0, 1);
    int pieces = 0, polys = 0;
    for (int iter = 0; iter < 5000; iter++) {
        if (iter % 100 == 0)
            proj_ = glm::perspective(glm::radians(40 + 60 * u01(rng)), 320.0 / 240,
                                     0.05 + u01(rng), 10 + 40 * u01(rng));
        fx_clip_vertex v[3];
        for (auto &x : v) {
            double s = iter % 4 ? 6 : 300;
            glm::dvec4 c = proj_ * glm::dvec4(s * (2 * u01(rng) - 1), s * (2 * u01(rng) - 1),
                                              -20 * u01(rng) + 4, 1);
            x = cv(c.x, c.y, c.z, c.w);
        }
        std::vector<DV> ref = ref_clip({to_dv(v[0]), to_dv(v[1]), to_dv(v[2])}, kx(), ky());
        if (ref.empty())
            continue;
        double a = 0;
        Px s0 = ref_screen(ref[0].pos, W, H);
        for (size_t i = 1; i + 1 < ref.size(); i++)
            a += area2(s0, ref_screen(ref[i].pos, W, H), ref_screen(ref[i + 1].pos, W, H));
        if (std::fabs(a) < 4.0)
            continue;   // too thin to have a meaningful sign after snapping
        polys++;
        spy().clear();
        fx_draw_clip_triangle(&p, v);
        for (const SpyTri &t : spy().tris) {
            double ag = area2_16(t.v[0], t.v[1], t.v[2]);
            if (std::fabs(ag) < 64 * 256)
                continue;   // a sliver piece: sign may flip with snapping
            pieces++;
            ASSERT_EQ(ag > 0, a > 0) << "iter " << iter;
            for (const fx_raster_vertex &rv : t.v) {
                ASSERT_TRUE(in_guard(rv));
                ASSERT_GE(rv.w, FX_PIPELINE_W_MIN);
            }
        }
    }
    EXPECT_GT(polys, 1500);
    EXPECT_GT(pieces, 1500);
}

// A triangle straddling w = 0 (one vertex far behind, one just behind the eye plane).
TEST_F(PipelineClip, StraddlingWZeroDoesNotExplode)
{
    glm::dmat4 proj = glm::perspective(glm::radians(60.0), 320.0 / 240, 0.5, 50.0);
    const glm::dvec3 e[3] = {{-1, -0.5, -3}, {0.7, -0.4, -0.0001}, {0.1, 0.6, 4}};
    fx_clip_vertex v[3];
    for (int i = 0; i < 3; i++) {
        glm::dvec4 c = proj * glm::dvec4(e[i], 1);
        v[i] = cv(c.x, c.y, c.z, c.w);
    }
    ASSERT_GT(v[1].w, 0);
    ASSERT_LT(v[2].w, 0);
    std::vector<DV> ref = ref_clip({to_dv(v[0]), to_dv(v[1]), to_dv(v[2])}, kx(), ky());
    ASSERT_GE(ref.size(), 3u);
    fx_draw_clip_triangle(&p, v);
    ASSERT_FALSE(spy().tris.empty());
    double area_ref = 0, area_got = 0;
    Px s0 = ref_screen(ref[0].pos, W, H);
    for (size_t i = 1; i + 1 < ref.size(); i++)
        area_ref += area2(s0, ref_screen(ref[i].pos, W, H), ref_screen(ref[i + 1].pos, W, H));
    for (const SpyTri &t : spy().tris) {
        area_got += area2_16(t.v[0], t.v[1], t.v[2]) / 256.0;
        for (const fx_raster_vertex &rv : t.v) {
            EXPECT_TRUE(in_guard(rv));
            EXPECT_GE(rv.w, q(0.5) - 2);   // cut at the near plane, far from w = 0
            EXPECT_LE(std::abs(rv.x), 2000 * 16);   // bounded: the cut is near the screen
            EXPECT_LE(std::abs(rv.y), 2000 * 16);
        }
    }
    EXPECT_NEAR(area_got, area_ref, 1e-3 * std::fabs(area_ref) + 1.0);
}

// Flat shading: every piece takes the provoking (last) vertex's colour.
TEST_F(PipelineClip, FlatShadingKeepsProvokingColour)
{
    init(1);
    // Provoking vertex survives: it stays last in every piece, unchanged.
    fx_clip_vertex a[3] = {cv(-0.5, -0.5, 0.2, 1, 255, 0, 0), cv(0.5, -0.5, -3, -1, 0, 255, 0),
                           cv(0, 0.5, 0.5, 1, 10, 20, 30, 40)};
    fx_draw_clip_triangle(&p, a);
    fx_raster_vertex c_proj;
    ASSERT_EQ(fx_pipeline_project(&p, &a[2], &c_proj, nullptr, nullptr), FX_OK);
    ASSERT_EQ(spy().tris.size(), 2u);
    for (const SpyTri &t : spy().tris)
        EXPECT_TRUE(same_vertex(t.v[2], c_proj));
    // Provoking vertex cut away: all vertices get its colour.
    spy().clear();
    fx_clip_vertex b[3] = {cv(-0.5, -0.5, 0.2, 1, 255, 0, 0), cv(0.5, -0.5, 0.5, 1, 0, 255, 0),
                           cv(0, 0.5, -3, -1, 10, 20, 30, 40)};
    fx_draw_clip_triangle(&p, b);
    ASSERT_EQ(spy().tris.size(), 2u);
    for (const SpyTri &t : spy().tris)
        for (const fx_raster_vertex &rv : t.v) {
            EXPECT_EQ(rv.r, 10);
            EXPECT_EQ(rv.g, 20);
            EXPECT_EQ(rv.b, 30);
            EXPECT_EQ(rv.a, 40);
        }
    // Gouraud: the same triangle keeps interpolated colours.
    init(0);
    fx_draw_clip_triangle(&p, b);
    ASSERT_EQ(spy().tris.size(), 2u);
    bool interpolated = false;
    for (const SpyTri &t : spy().tris)
        for (const fx_raster_vertex &rv : t.v)
            interpolated |= rv.r != 10 && rv.r != 255 && rv.r != 0;
    EXPECT_TRUE(interpolated);
}

TEST_F(PipelineClip, TrivialRejectFarPlaneAndGuardBand)
{
    // All three left of the view volume: nothing reaches the rasteriser.
    fx_clip_vertex left[3] = {cv(-3, 0, 0, 1), cv(-2, 1, 0, 1), cv(-5, -1, 0, 1)};
    fx_draw_clip_triangle(&p, left);
    EXPECT_TRUE(spy().tris.empty());
    // Wholly beyond the far plane.
    fx_clip_vertex far[3] = {cv(0, 0, 2, 1), cv(1, 0, 3, 1), cv(0, 1, 1.5, 1)};
    fx_draw_clip_triangle(&p, far);
    EXPECT_TRUE(spy().tris.empty());
    // Crossing the far plane: cut, every vertex at depth <= 65535.
    fx_clip_vertex cross[3] = {cv(-0.5, 0, 0, 1), cv(0.5, 0, 3, 1), cv(0, 0.5, 0, 1)};
    fx_draw_clip_triangle(&p, cross);
    ASSERT_EQ(spy().tris.size(), 2u);
    int at_far = 0;
    for (const SpyTri &t : spy().tris)
        for (const fx_raster_vertex &rv : t.v)
            at_far += rv.z >= (65535u << 16) - (1u << 16);
    EXPECT_GE(at_far, 2);
    // Partly outside the view but inside the guard band: handed over whole, unclipped.
    spy().clear();
    fx_clip_vertex wide[3] = {cv(-3, 0, 0, 1), cv(3, 0.5, 0, 1), cv(0, 0.9, 0, 1)};
    fx_draw_clip_triangle(&p, wide);
    ASSERT_EQ(spy().tris.size(), 1u);
    EXPECT_EQ(spy().tris[0].v[0].x, (160 - 3 * 160) * 16);
    // Beyond the guard band: clipped against it, every vertex inside.
    spy().clear();
    fx_clip_vertex huge[3] = {cv(-20000, 0, 0, 1), cv(20000, 0.5, 0, 1), cv(0, 30000, 0, 1)};
    fx_draw_clip_triangle(&p, huge);
    ASSERT_FALSE(spy().tris.empty());
    for (const SpyTri &t : spy().tris)
        for (const fx_raster_vertex &rv : t.v)
            EXPECT_TRUE(in_guard(rv));
}

TEST_F(PipelineClip, LinesAndPoints)
{
    // Line from in front to behind the near plane (w = n = 0.5 there).
    glm::dmat4 proj = glm::perspective(glm::radians(60.0), 320.0 / 240, 0.5, 50.0);
    glm::dvec4 a = proj * glm::dvec4(0.2, -0.3, -2, 1), b = proj * glm::dvec4(0.4, -0.3, 3, 1);
    fx_clip_vertex l[2] = {cv(a.x, a.y, a.z, a.w, 0, 0, 0), cv(b.x, b.y, b.z, b.w, 250, 0, 0)};
    fx_draw_clip_line(&p, l);
    ASSERT_EQ(spy().lines.size(), 1u);
    const SpyLine &sl = spy().lines[0];
    double t = (a.z + a.w) / ((a.z + a.w) - (b.z + b.w));
    glm::dvec4 cut = a + (b - a) * t;
    Px s = ref_screen(cut, W, H);
    EXPECT_NEAR(sl.v[1].x / 16.0, s.x, 1.0 / 16);
    EXPECT_NEAR(sl.v[1].y / 16.0, s.y, 1.0 / 16);
    EXPECT_NEAR(sl.v[1].r, 250 * t, 1.0);
    EXPECT_NEAR(sl.v[1].z / 65536.0, 0.0, 2.0);   // on the near plane: depth 0
    EXPECT_NEAR(d(sl.v[1].w), 0.5, 1e-4);
    // Wholly behind: nothing.
    fx_clip_vertex back[2] = {cv(0, 0, -3, -1), cv(1, 0, -2, -0.5)};
    fx_draw_clip_line(&p, back);
    EXPECT_EQ(spy().lines.size(), 1u);
    // Beyond the guard band: clipped into it.
    fx_clip_vertex longl[2] = {cv(-500, 0, 0, 1), cv(500, 1, 0, 1)};
    fx_draw_clip_line(&p, longl);
    ASSERT_EQ(spy().lines.size(), 2u);
    EXPECT_TRUE(in_guard(spy().lines[1].v[0]) && in_guard(spy().lines[1].v[1]));
    // Points: inside drawn with their size; outside x, behind, beyond far dropped.
    fx_clip_vertex pin = cv(0.5, 0.5, 0, 1, 1, 2, 3, 4), pout = cv(1.5, 0, 0, 1),
                   pback = cv(0, 0, 0, -1), pfar = cv(0, 0, 1.5, 1);
    fx_draw_clip_point(&p, &pin, 3);
    fx_draw_clip_point(&p, &pout, 3);
    fx_draw_clip_point(&p, &pback, 3);
    fx_draw_clip_point(&p, &pfar, 3);
    ASSERT_EQ(spy().points.size(), 1u);
    EXPECT_EQ(spy().points[0].size, 3);
    EXPECT_EQ(spy().points[0].v.x, 240 * 16);
    EXPECT_EQ(spy().points[0].v.y, 60 * 16);
    EXPECT_EQ(spy().points[0].v.r, 1);
}

// Integer extremes in clip space: no overflow (the san build traps on it), nothing outside
// the guard band, w always usable.
TEST_F(PipelineClip, ExtremeClipInputsStayClean)
{
    std::mt19937 rng(13);
    std::uniform_int_distribution<int32_t> any(INT32_MIN, INT32_MAX);
    const int32_t special[] = {INT32_MIN, INT32_MAX, 0, 1, -1, FX_PIPELINE_W_MIN,
                               FX_PIPELINE_W_MIN - 1, FX_ONE, -FX_ONE, INT32_MAX - 1};
    size_t emitted = 0;
    for (int iter = 0; iter < 30000; iter++) {
        fx_clip_vertex v[3];
        for (auto &x : v) {
            int32_t c[4];
            for (auto &k : c)
                k = (iter & 1) ? special[rng() % 10] : any(rng);
            x = {c[0], c[1], c[2], c[3], 1, 2, 3, 4, any(rng), any(rng)};
        }
        spy().clear();
        fx_draw_clip_triangle(&p, v);
        fx_draw_clip_line(&p, v);
        fx_draw_clip_point(&p, v, 1);
        for (const SpyTri &t : spy().tris)
            for (const fx_raster_vertex &rv : t.v) {
                ASSERT_TRUE(in_guard(rv));
                ASSERT_GE(rv.w, FX_PIPELINE_W_MIN);
                ASSERT_LE(rv.z, 65535u << 16);
            }
        for (const SpyLine &l : spy().lines)
            for (const fx_raster_vertex &rv : l.v)
                ASSERT_TRUE(in_guard(rv));
        emitted += spy().tris.size();
    }
    EXPECT_GT(emitted, 100u);
}

}  // namespace
