// The oracle checked against hand-computed cases: fill rule, winding, barycentric and
// perspective interpolation, depth functions, blending, near-plane clipping, lines, and
// watertightness of the test meshes. If these fail, the conformance suites mean nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "reference/fxref.h"
#include "reference/fxref_scenes.h"

using namespace fxref;

namespace {

Vertex V(double x, double y, glm::dvec4 c = glm::dvec4(0, 0, 0, 255), double z = 0, double w = 1) {
    Vertex v;
    v.x = x;
    v.y = y;
    v.z = z;
    v.w = w;
    v.color = c;
    return v;
}

int count(const Target &t) {
    int n = 0;
    for (int y = 0; y < t.height(); ++y)
        for (int x = 0; x < t.width(); ++x) n += t.coverage(x, y);
    return n;
}

}  // namespace

TEST(OracleRaster, SquareOnCornersIsCoveredOnce) {
    Target t(8, 8);
    State s;
    t.draw_triangle(s, V(1, 1), V(5, 1), V(5, 5));
    t.draw_triangle(s, V(1, 1), V(5, 5), V(1, 5));
    EXPECT_EQ(count(t), 16);
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) EXPECT_EQ(t.coverage(x, y), (x >= 1 && x < 5 && y >= 1 && y < 5) ? 1 : 0);
}

TEST(OracleRaster, TopLeftRuleOnPixelCentres) {
    // Square with corners on pixel centres (0.5 .. 4.5): centres on the left and top edges
    // are in, on the right and bottom edges out -> exactly pixels 0..3 x 0..3.
    for (int flip = 0; flip < 2; ++flip) {
        Target t(8, 8);
        State s;
        Vertex a = V(0.5, 0.5), b = V(4.5, 0.5), c = V(4.5, 4.5), d = V(0.5, 4.5);
        if (flip) { t.draw_triangle(s, a, c, b); t.draw_triangle(s, a, d, c); }
        else { t.draw_triangle(s, a, b, c); t.draw_triangle(s, a, c, d); }
        EXPECT_EQ(count(t), 16);
        for (int y = 0; y < 8; ++y)
            for (int x = 0; x < 8; ++x) EXPECT_EQ(t.coverage(x, y), (x < 4 && y < 4) ? 1 : 0) << x << "," << y;
    }
}

TEST(OracleRaster, SingleCentreTriangles) {
    // A right triangle whose right angle sits on centre (2.5, 2.5): covered when that
    // corner is on the top and left edges, not when on the bottom or right.
    EXPECT_TRUE(covers(V(2.5, 2.5), V(3.5, 2.5), V(2.5, 3.5), 2, 2));   // top + left corner
    EXPECT_FALSE(covers(V(2.5, 2.5), V(1.5, 2.5), V(2.5, 3.5), 2, 2));  // top + right
    EXPECT_FALSE(covers(V(2.5, 2.5), V(3.5, 2.5), V(2.5, 1.5), 2, 2));  // bottom + left
    EXPECT_FALSE(covers(V(2.5, 2.5), V(1.5, 2.5), V(2.5, 1.5), 2, 2));  // bottom + right
    // Degenerate: nothing.
    EXPECT_FALSE(covers(V(0, 0), V(5, 5), V(10, 10), 2, 2));
}

TEST(OracleRaster, SnapsToSixteenths) {
    EXPECT_EQ(snap16(1.0), 16);
    EXPECT_EQ(snap16(1.03), 16);      // 16.48
    EXPECT_EQ(snap16(1.0 + 1.0 / 32), 17);  // ties round up
    EXPECT_EQ(snap16(-0.04), -1);     // -0.64 -> -1
}

TEST(OracleRaster, GouraudIsBarycentric) {
    Target t(16, 16);
    State s;
    t.draw_triangle(s, V(0, 0, {255, 0, 0, 255}), V(16, 0, {0, 255, 0, 255}), V(0, 16, {0, 0, 255, 255}));
    // Centre (3.5, 5.5): lambda1 = 3.5/16, lambda2 = 5.5/16, lambda0 = 7/16.
    glm::dvec3 c = t.color(3, 5);
    EXPECT_NEAR(c.r, 255 * 7.0 / 16, 1e-9);
    EXPECT_NEAR(c.g, 255 * 3.5 / 16, 1e-9);
    EXPECT_NEAR(c.b, 255 * 5.5 / 16, 1e-9);
}

TEST(OracleRaster, PerspectiveWeightsByInverseW) {
    Target t(16, 16);
    State s;
    s.perspective = true;
    t.draw_triangle(s, V(0, 0, {255, 0, 0, 255}, 0, 1), V(16, 0, {0, 255, 0, 255}, 0, 4),
                    V(0, 16, {0, 0, 255, 255}, 0, 2));
    double l0 = 7.0 / 16, l1 = 3.5 / 16, l2 = 5.5 / 16;
    double q0 = l0 / 1, q1 = l1 / 4, q2 = l2 / 2, sum = q0 + q1 + q2;
    glm::dvec3 c = t.color(3, 5);
    EXPECT_NEAR(c.r, 255 * q0 / sum, 1e-9);
    EXPECT_NEAR(c.g, 255 * q1 / sum, 1e-9);
    EXPECT_NEAR(c.b, 255 * q2 / sum, 1e-9);
}

TEST(OracleRaster, DepthFunctionsAndWrite) {
    struct Case { DepthFunc f; bool lt, eq, gt; };
    Case cases[] = {{DepthFunc::Never, 0, 0, 0},   {DepthFunc::Less, 1, 0, 0},   {DepthFunc::Equal, 0, 1, 0},
                    {DepthFunc::LEqual, 1, 1, 0},  {DepthFunc::Greater, 0, 0, 1}, {DepthFunc::NotEqual, 1, 0, 1},
                    {DepthFunc::GEqual, 0, 1, 1},  {DepthFunc::Always, 1, 1, 1}};
    for (const Case &c : cases) {
        EXPECT_EQ(depth_pass(c.f, 1, 2), c.lt);
        EXPECT_EQ(depth_pass(c.f, 2, 2), c.eq);
        EXPECT_EQ(depth_pass(c.f, 3, 2), c.gt);
    }
    Target t(4, 4);
    State s;
    s.depth_test = true;
    s.depth_func = DepthFunc::Less;
    t.draw_triangle(s, V(0, 0, {10, 10, 10, 255}, 0.5), V(4, 0, {10, 10, 10, 255}, 0.5), V(0, 4, {10, 10, 10, 255}, 0.5));
    EXPECT_NEAR(t.depth(0, 0), 0.5 * 65535, 1e-6);
    t.draw_triangle(s, V(0, 0, {99, 0, 0, 255}, 0.75), V(4, 0, {99, 0, 0, 255}, 0.75), V(0, 4, {99, 0, 0, 255}, 0.75));
    EXPECT_EQ(t.color(0, 0).r, 10);  // farther: rejected
    s.depth_write = false;
    t.draw_triangle(s, V(0, 0, {50, 0, 0, 255}, 0.25), V(4, 0, {50, 0, 0, 255}, 0.25), V(0, 4, {50, 0, 0, 255}, 0.25));
    EXPECT_EQ(t.color(0, 0).r, 50);
    EXPECT_NEAR(t.depth(0, 0), 0.5 * 65535, 1e-6);  // not written
    EXPECT_EQ(t.depth16()[0], 32768);               // 32767.5 rounds up
}

TEST(OracleRaster, Blending) {
    Target t(4, 4);
    t.clear(glm::dvec3(100, 200, 40));
    State s;
    s.blend = Blend::Alpha;
    t.draw_triangle(s, V(0, 0, {200, 0, 255, 51}), V(4, 0, {200, 0, 255, 51}), V(0, 4, {200, 0, 255, 51}));
    glm::dvec3 c = t.color(0, 0);
    EXPECT_NEAR(c.r, 200 * 0.2 + 100 * 0.8, 1e-9);
    EXPECT_NEAR(c.g, 200 * 0.8, 1e-9);
    EXPECT_NEAR(c.b, 255 * 0.2 + 40 * 0.8, 1e-9);
    s.blend = Blend::Add;
    t.draw_triangle(s, V(0, 0, {200, 10, 10, 0}), V(4, 0, {200, 10, 10, 0}), V(0, 4, {200, 10, 10, 0}));
    c = t.color(0, 0);
    EXPECT_EQ(c.r, 255);  // saturates
    EXPECT_NEAR(c.g, 170, 1e-9);
    EXPECT_EQ(t.rgb8()[1], 170);
}

TEST(OracleRaster, Culling) {
    // On a y-down screen (0,0) -> (0,4) -> (4,0) runs counter-clockwise: a front face.
    Vertex a = V(0, 0), b = V(0, 4), c = V(4, 0);
    EXPECT_FALSE(culled(Cull::Back, a, b, c));
    EXPECT_TRUE(culled(Cull::Front, a, b, c));
    EXPECT_TRUE(culled(Cull::Back, a, c, b));
    EXPECT_FALSE(culled(Cull::None, a, c, b));
    EXPECT_TRUE(culled(Cull::None, a, a, b));  // zero area
}

TEST(OracleClip, NearPlane) {
    ClipVertex in1{{0, 0, 0, 1}}, in2{{1, 0, 0, 1}}, out{{0, 1, -3, 1}};  // out: z < -w
    std::vector<Vertex> poly = clip_near_polygon(in1, in2, out, 100, 100);
    ASSERT_EQ(poly.size(), 4u);
    for (const Vertex &v : poly) EXPECT_GE(v.z, -1e-12);  // depth >= 0: on or past the near plane
    // The new vertices lie on z = -w (depth 0), t = 1/3 of the way to `out`: clip y = 1/3.
    int on_plane = 0;
    for (const Vertex &v : poly)
        if (std::fabs(v.z) < 1e-12) { ++on_plane; EXPECT_NEAR(v.y, (1 - 1.0 / 3) * 50, 1e-9); }
    EXPECT_EQ(on_plane, 2);
    // Entirely behind the camera: nothing.
    ClipVertex b1{{0, 0, 2, -1}}, b2{{1, 0, 2, -1}}, b3{{0, 1, 2, -1}};
    EXPECT_TRUE(clip_near_polygon(b1, b2, b3, 100, 100).empty());
    // Viewport: NDC (-1, +1) is the top-left corner.
    ClipVertex c1{{-2, 2, 0, 2}}, c2{{2, 2, 0, 2}}, c3{{2, -2, 0, 2}};
    std::vector<Vertex> tri = clip_near_project(c1, c2, c3, 64, 32);
    ASSERT_EQ(tri.size(), 3u);
    EXPECT_EQ(tri[0].x, 0);
    EXPECT_EQ(tri[0].y, 0);
    EXPECT_EQ(tri[2].x, 64);
    EXPECT_EQ(tri[2].y, 32);
    EXPECT_EQ(tri[0].z, 0.5);
}

TEST(OracleLine, Bresenham) {
    Target t(16, 16);
    State s;
    t.draw_line(s, V(1.2, 2.7, {0, 0, 0, 255}), V(9.9, 2.1, {255, 0, 0, 255}));
    int n = 0;
    for (int x = 0; x < 16; ++x) n += t.coverage(x, 2);
    EXPECT_EQ(n, 9);  // pixels 1..9 of row 2
    EXPECT_EQ(count(t), 9);
    EXPECT_NEAR(t.color(9, 2).r, 255, 1e-9);
    EXPECT_NEAR(t.color(5, 2).r, 255 * 0.5, 1e-9);
    Target u(16, 16);
    u.draw_line(s, V(0.5, 0.5), V(5.5, 15.5));  // steep: one pixel per row
    for (int y = 0; y < 16; ++y) {
        int row = 0;
        for (int x = 0; x < 16; ++x) row += u.coverage(x, y);
        EXPECT_EQ(row, 1);
    }
}

TEST(OracleScenes, MeshesAreWatertight) {
    // A closed sphere without culling: every pixel is covered 0 or 2 times (front + back);
    // with back faces culled, 0 or 1. A grid and a fan: 0 or 1.
    std::vector<Tri16> sphere = mesh_sphere(40.3, 37.9, 30.2, 24, 16, 0.6);
    std::map<int, int> hist_none, hist_back;
    Target t(80, 80), u(80, 80);
    State none, back;
    back.cull = Cull::Back;
    for (const Tri16 &tr : sphere) {
        Vertex a = vertex16(tr.x[0], tr.y[0]), b = vertex16(tr.x[1], tr.y[1]), c = vertex16(tr.x[2], tr.y[2]);
        t.draw_triangle(none, a, b, c);
        u.draw_triangle(back, a, b, c);
    }
    for (int y = 0; y < 80; ++y)
        for (int x = 0; x < 80; ++x) { hist_none[t.coverage(x, y)]++; hist_back[u.coverage(x, y)]++; }
    EXPECT_EQ(hist_none.size(), 2u);
    EXPECT_GT(hist_none[2], 2500);
    EXPECT_EQ(hist_back.size(), 2u);
    EXPECT_EQ(hist_back[1], hist_none[2]);
    for (auto mesh : {mesh_grid(3, 2, 9, 7, 100, 5), mesh_fan(40.2, 40.7, 35, 23, 9)}) {
        Target g(80, 80);
        for (const Tri16 &tr : mesh)
            g.draw_triangle(none, vertex16(tr.x[0], tr.y[0]), vertex16(tr.x[1], tr.y[1]), vertex16(tr.x[2], tr.y[2]));
        int ones = 0;
        for (int y = 0; y < 80; ++y)
            for (int x = 0; x < 80; ++x) { EXPECT_LE(g.coverage(x, y), 1); ones += g.coverage(x, y); }
        EXPECT_GT(ones, 1500);
    }
}

TEST(OracleScenes, RandomTrianglesAreDeterministicAndVaried) {
    std::vector<Tri16> a = random_triangles(42, 2000, 48, 40, 64), b = random_triangles(42, 2000, 48, 40, 64);
    ASSERT_EQ(a.size(), 2000u);
    int kinds[kKindCount] = {};
    for (size_t i = 0; i < a.size(); ++i) {
        for (int k = 0; k < 3; ++k) { ASSERT_EQ(a[i].x[k], b[i].x[k]); ASSERT_EQ(a[i].y[k], b[i].y[k]); }
        kinds[a[i].kind]++;
    }
    for (int k = 0; k < kKindCount; ++k) EXPECT_GT(kinds[k], 100) << kind_name(k);
}
