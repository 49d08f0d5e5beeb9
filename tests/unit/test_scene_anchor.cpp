// The anchor scene (shared/BENCH-SCENE.md) as firmware/apps/scenes builds it: the tables
// against the page's formulas in double precision, the winding, the poses against GLM,
// and the rendered frames against the float oracle (coverage per pose, front faces).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "../../firmware/apps/scenes/anchor_scene.h"
#include "reference/fxref.h"

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int W = ANCHOR_WIDTH, H = ANCHOR_HEIGHT;

double fx_to_d(fx32 v) { return v / 65536.0; }
int byte_of(double v) { return (int)std::fmax(0.0, std::fmin(255.0, std::floor(v + 0.5))); }

glm::dvec3 sphere_point(int i, int j)
{
    double th = kPi * i / 24, ph = 2 * kPi * j / 32;
    return {std::sin(th) * std::cos(ph), std::cos(th), -std::sin(th) * std::sin(ph)};
}

glm::ivec3 sphere_color(glm::dvec3 p)
{
    double d = 0.2 + 0.8 * std::fmax(0.0, 0.4 * p.x + 0.7 * p.y + 0.59 * p.z);
    return {byte_of(255 * d * (0.6 + 0.4 * p.x * p.x)), byte_of(255 * d * 0.8),
            byte_of(255 * d * (0.5 + 0.5 * p.y * p.y))};
}

glm::dvec3 position(const anchor_mesh &m, int v)
{
    return {fx_to_d(m.position[3 * v]), fx_to_d(m.position[3 * v + 1]), fx_to_d(m.position[3 * v + 2])};
}

glm::dmat4 to_glm(const fx32 m[16])
{
    glm::dmat4 r;
    for (int c = 0; c < 4; c++)
        for (int k = 0; k < 4; k++)
            r[c][k] = fx_to_d(m[4 * c + k]);
    return r;
}

glm::dmat4 cube_mv(int k)
{
    double a = 2 * kPi * k / 8;
    glm::dmat4 m = glm::translate(glm::dmat4(1), glm::dvec3(-1.0, 0.35, -3.6));
    m = glm::rotate(m, a + 0.3, glm::normalize(glm::dvec3(1, 1, 0.3)));
    return glm::scale(m, glm::dvec3(0.55));
}

glm::dmat4 sphere_mv(int k)
{
    double a = 2 * kPi * k / 8;
    glm::dmat4 m = glm::translate(glm::dmat4(1), glm::dvec3(0.45, -0.15, -2.5));
    return glm::rotate(m, a, glm::normalize(glm::dvec3(0.2, 1, 0)));
}

glm::dmat4 projection() { return glm::frustum(-0.5, 0.5, -0.375, 0.375, 0.5, 10.0); }

TEST(AnchorScene, CountsMatchThePage)
{
    EXPECT_EQ(anchor_sphere.vertex_count, 825);
    EXPECT_EQ(anchor_sphere.triangle_count, 1472);
    EXPECT_EQ(anchor_cube.vertex_count, 24);
    EXPECT_EQ(anchor_cube.triangle_count, 12);
    for (const anchor_mesh *m : {&anchor_sphere, &anchor_cube})
        for (int t = 0; t < 3 * m->triangle_count; t++)
            ASSERT_LT(m->index[t], m->vertex_count);
}

TEST(AnchorScene, SphereVerticesFollowTheConstruction)
{
    int checked = 0;
    for (int i = 0; i <= 24; i++)
        for (int j = 0; j <= 32; j++) {
            int v = i * 33 + j;
            glm::dvec3 p = sphere_point(i, j);
            glm::dvec3 q = position(anchor_sphere, v);
            ASSERT_LE(glm::length(p - q), 1.0 / 65536) << "vertex " << v;
            glm::dvec3 n(fx_to_d(anchor_sphere.normal[3 * v]), fx_to_d(anchor_sphere.normal[3 * v + 1]),
                         fx_to_d(anchor_sphere.normal[3 * v + 2]));
            ASSERT_LE(glm::length(p - n), 1.0 / 65536);
            ASSERT_NEAR(fx_to_d(anchor_sphere.uv[2 * v]), j / 32.0, 1.0 / 65536);
            ASSERT_NEAR(fx_to_d(anchor_sphere.uv[2 * v + 1]), i / 24.0, 1.0 / 65536);
            glm::ivec3 c = sphere_color(p);
            const uint8_t *got = &anchor_sphere.color[4 * v];
            ASSERT_EQ(glm::ivec3(got[0], got[1], got[2]), c) << "colour of vertex " << v;
            ASSERT_EQ(got[3], 255);
            checked++;
        }
    EXPECT_EQ(checked, 825);
    // Spot checks by hand: the north pole (0, 1, 0): d = 0.76 -> (116, 155, 194);
    // vertex (12, 0) = (1, 0, 0): d = 0.52 -> (133, 106, 66).
    const uint8_t *pole = &anchor_sphere.color[0];
    EXPECT_EQ(glm::ivec3(pole[0], pole[1], pole[2]), glm::ivec3(116, 155, 194));
    const uint8_t *eq = &anchor_sphere.color[4 * (12 * 33)];
    EXPECT_EQ(glm::ivec3(eq[0], eq[1], eq[2]), glm::ivec3(133, 106, 66));
}

TEST(AnchorScene, SphereTrianglesInThePagesOrder)
{
    int t = 0;
    for (int i = 0; i < 24; i++)
        for (int j = 0; j < 32; j++) {
            int a = i * 33 + j, b = a + 33;
            if (i != 0) {
                ASSERT_EQ(anchor_sphere.index[3 * t], a);
                ASSERT_EQ(anchor_sphere.index[3 * t + 1], b);
                ASSERT_EQ(anchor_sphere.index[3 * t + 2], a + 1);
                t++;
            }
            if (i != 23) {
                ASSERT_EQ(anchor_sphere.index[3 * t], a + 1);
                ASSERT_EQ(anchor_sphere.index[3 * t + 1], b);
                ASSERT_EQ(anchor_sphere.index[3 * t + 2], b + 1);
                t++;
            }
        }
    EXPECT_EQ(t, 1472);
}

TEST(AnchorScene, CubeFacesCornersAndColours)
{
    const glm::dvec3 normals[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    const glm::ivec3 colors[6] = {{230, 60, 60}, {60, 200, 60}, {60, 90, 230},
                                  {230, 220, 60}, {200, 70, 220}, {60, 210, 210}};
    const int st[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (int f = 0; f < 6; f++) {
        glm::dvec3 n = normals[f];
        glm::dvec3 u = n.y != 0 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 1, 0);
        glm::dvec3 w = glm::cross(n, u);
        for (int k = 0; k < 4; k++) {
            int v = 4 * f + k;
            EXPECT_EQ(position(anchor_cube, v), n + double(st[k][0]) * u + double(st[k][1]) * w) << v;
            EXPECT_EQ(glm::dvec3(fx_to_d(anchor_cube.normal[3 * v]), fx_to_d(anchor_cube.normal[3 * v + 1]),
                                 fx_to_d(anchor_cube.normal[3 * v + 2])), n);
            EXPECT_EQ(fx_to_d(anchor_cube.uv[2 * v]), (st[k][0] + 1) / 2.0);
            EXPECT_EQ(fx_to_d(anchor_cube.uv[2 * v + 1]), (st[k][1] + 1) / 2.0);
            double shade = k % 2 == 0 ? 0.75 : 1.0;
            const uint8_t *c = &anchor_cube.color[4 * v];
            glm::ivec3 want(byte_of(colors[f].r * shade), byte_of(colors[f].g * shade),
                            byte_of(colors[f].b * shade));
            EXPECT_EQ(glm::ivec3(c[0], c[1], c[2]), want) << "face " << f << " corner " << k;
            EXPECT_EQ(c[3], 255);
        }
        const int want_idx[6] = {0, 1, 2, 0, 2, 3};
        for (int k = 0; k < 6; k++)
            EXPECT_EQ(anchor_cube.index[6 * f + k], 4 * f + want_idx[k]);
    }
    // Even corners take 0.75 of the face colour, rounded half up: 230 * 0.75 = 172.5 -> 173.
    EXPECT_EQ(anchor_cube.color[0], 173);
}

// Every triangle is counter-clockwise seen from outside: its normal (right hand) points away
// from the centre of the (convex) mesh.
TEST(AnchorScene, WindingIsCounterClockwiseFromOutside)
{
    for (const anchor_mesh *m : {&anchor_sphere, &anchor_cube})
        for (int t = 0; t < m->triangle_count; t++) {
            glm::dvec3 a = position(*m, m->index[3 * t]), b = position(*m, m->index[3 * t + 1]),
                       c = position(*m, m->index[3 * t + 2]);
            glm::dvec3 n = glm::cross(b - a, c - a);
            ASSERT_GT(glm::dot(n, (a + b + c) / 3.0), 1e-6) << "triangle " << t;
        }
}

TEST(AnchorScene, PosesAndProjectionMatchGlm)
{
    fx_mat4 proj, cube, sphere;
    anchor_projection_matrix(&proj);
    glm::dmat4 p = to_glm(proj.m), want_p = projection();
    for (int c = 0; c < 4; c++)
        for (int r = 0; r < 4; r++)
            EXPECT_NEAR(p[c][r], want_p[c][r], 0.5 / 65536) << c << "," << r;
    for (int k = 0; k < ANCHOR_POSES; k++) {
        anchor_pose_modelview(k, &cube, &sphere);
        glm::dmat4 gc = to_glm(cube.m), gs = to_glm(sphere.m), wc = cube_mv(k), ws = sphere_mv(k);
        for (int c = 0; c < 4; c++)
            for (int r = 0; r < 4; r++) {
                EXPECT_NEAR(gc[c][r], wc[c][r], 0.5 / 65536) << "cube pose " << k;
                EXPECT_NEAR(gs[c][r], ws[c][r], 0.5 / 65536) << "sphere pose " << k;
            }
    }
}

// The oracle draws the scene from the page's definition (GLM matrices, double vertices).
struct OracleFrame {
    fxref::Target target{W, H};
    int front = 0;
};

void oracle_mesh(OracleFrame &f, const fxref::State &s, const anchor_mesh &m, const glm::dmat4 &mvp)
{
    std::vector<fxref::ClipVertex> cv(m.vertex_count);
    for (int v = 0; v < m.vertex_count; v++) {
        cv[v].pos = mvp * glm::dvec4(position(m, v), 1.0);
        cv[v].color = glm::dvec4(m.color[4 * v], m.color[4 * v + 1], m.color[4 * v + 2], m.color[4 * v + 3]);
    }
    for (int t = 0; t < m.triangle_count; t++) {
        const fxref::ClipVertex &a = cv[m.index[3 * t]], &b = cv[m.index[3 * t + 1]], &c = cv[m.index[3 * t + 2]];
        std::vector<fxref::Vertex> tri = fxref::clip_near_project(a, b, c, W, H);
        if (tri.size() >= 3 && !fxref::culled(fxref::Cull::Back, tri[0], tri[1], tri[2]))
            f.front++;
        fxref::draw_clip_triangle(f.target, s, a, b, c);
    }
}

void oracle_pose(OracleFrame &f, int k)
{
    fxref::State s;
    s.depth_test = true;
    s.depth_func = fxref::DepthFunc::LEqual;
    s.cull = fxref::Cull::Back;
    f.target.clear(glm::dvec3(24, 28, 24));
    oracle_mesh(f, s, anchor_sphere, projection() * sphere_mv(k));
    oracle_mesh(f, s, anchor_cube, projection() * cube_mv(k));
}

struct FixelFrame {
    std::vector<uint16_t> color = std::vector<uint16_t>(W * H);
    std::vector<uint16_t> depth = std::vector<uint16_t>(W * H);
    std::vector<fx_pipeline_vertex> cache = std::vector<fx_pipeline_vertex>(ANCHOR_SPHERE_VERTICES);
    fx_context ctx;
    fx_pipeline pipe;
};

void fixel_pose(FixelFrame &f, int k)
{
    fx_target_config cfg = {};
    cfg.width = W;
    cfg.height = H;
    cfg.band_height = H;
    cfg.format = FX_FMT_RGB565_LE;
    cfg.color[0] = f.color.data();
    cfg.depth = f.depth.data();
    ASSERT_EQ(fx_context_init(&f.ctx, &cfg), FX_OK);
    ASSERT_EQ(fx_pipeline_init(&f.pipe, &f.ctx, f.cache.data(), (uint32_t)f.cache.size()), FX_OK);
    ASSERT_EQ(anchor_setup(&f.ctx, &f.pipe, ANCHOR_GOURAUD), FX_OK);
    ASSERT_EQ(anchor_render_frame(&f.ctx, &f.pipe, k), FX_OK);
}

TEST(AnchorScene, TexturedVariantIsRefusedUntilTexturesExist)
{
    FixelFrame f;
    fx_target_config cfg = {};
    cfg.width = W;
    cfg.height = H;
    cfg.band_height = H;
    cfg.format = FX_FMT_RGB565_LE;
    cfg.color[0] = f.color.data();
    cfg.depth = f.depth.data();
    ASSERT_EQ(fx_context_init(&f.ctx, &cfg), FX_OK);
    ASSERT_EQ(fx_pipeline_init(&f.pipe, &f.ctx, f.cache.data(), (uint32_t)f.cache.size()), FX_OK);
    EXPECT_EQ(anchor_setup(&f.ctx, &f.pipe, ANCHOR_TEXTURED), FX_ERR_ARG);
    // The texture itself is defined already: texel (0, 0) is (40, 0, 200), (32, 0) is (230, 32, 60).
    EXPECT_EQ(anchor_texel_rgb565(0, 0), (40 >> 3) << 11 | 0 << 5 | 200 >> 3);
    EXPECT_EQ(anchor_texel_rgb565(32, 0), (230 >> 3) << 11 | (32 >> 2) << 5 | 60 >> 3);
}

// Per pose: fixel's covered pixels equal the oracle's up to a few edge pixels (vertices are
// Q16.16 in fixel and double in the oracle, so an edge exactly through a pixel centre can
// fall either way), and the figures are near the page's ~18,100-18,600 and ~374.
TEST(AnchorScene, CoverageAndFrontFacesPerPose)
{
    long sum_fixel = 0, sum_front = 0;
    for (int k = 0; k < ANCHOR_POSES; k++) {
        FixelFrame f;
        fixel_pose(f, k);
        OracleFrame o;
        oracle_pose(o, k);
        long fixel_px = 0, oracle_px = 0, mismatch = 0, wrong_colour = 0;
        const uint16_t clear565 = (24 >> 3) << 11 | (28 >> 2) << 5 | (24 >> 3);
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                bool fc = f.depth[y * W + x] != 0xFFFF, oc = o.target.depth(x, y) < 65535.0;
                fixel_px += fc;
                oracle_px += oc;
                mismatch += fc != oc;
                wrong_colour += fc != (f.color[y * W + x] != clear565);
            }
        std::printf("pose %d: covered pixels fixel %ld, oracle %ld (differ at %ld); front-facing %d\n",
                    k, fixel_px, oracle_px, mismatch, o.front);
        EXPECT_LE(mismatch, 3) << "pose " << k;  // measured 1 (pose 0), else 0
        EXPECT_EQ(wrong_colour, 0) << "covered pixels must differ from the clear colour, others not";
        // The page says "about 18,100-18,600"; the exact scene covers 18,2xx-18,8xx.
        EXPECT_GE(fixel_px, 18100) << "pose " << k;
        EXPECT_LE(fixel_px, 18900) << "pose " << k;
        EXPECT_GE(o.front, 355);
        EXPECT_LE(o.front, 395);
        sum_fixel += fixel_px;
        sum_front += o.front;
    }
    std::printf("mean: %.1f covered pixels, %.1f front-facing triangles\n", sum_fixel / 8.0, sum_front / 8.0);
    EXPECT_NEAR(sum_front / 8.0, 374.0, 2.0);    // measured 373.6
    EXPECT_NEAR(sum_fixel / 8.0, 18601.1, 30.0);  // measured 18601.1
}

// Gouraud colours against the oracle, away from edges: RGB565 keeps 5-6 bits, so compare
// each channel expanded back to 8 bits: within one RGB565 step (8 for r, b; 4 for g) + 1.
TEST(AnchorScene, GouraudColoursMatchTheOracle)
{
    for (int k : {0, 3}) {
        FixelFrame f;
        fixel_pose(f, k);
        OracleFrame o;
        oracle_pose(o, k);
        long compared = 0, bad = 0;
        double worst[3] = {0, 0, 0};
        for (int y = 1; y < H - 1; y++)
            for (int x = 1; x < W - 1; x++) {
                if (o.target.depth(x, y) >= 65535.0)
                    continue;
                bool interior = true;
                for (int d = -1; d <= 1 && interior; d += 2)
                    interior = o.target.depth(x + d, y) < 65535.0 && o.target.depth(x, y + d) < 65535.0 &&
                               std::fabs(o.target.depth(x + d, y) - o.target.depth(x, y)) < 200 &&
                               std::fabs(o.target.depth(x, y + d) - o.target.depth(x, y)) < 200;
                if (!interior)
                    continue;
                uint16_t px = f.color[y * W + x];
                glm::dvec3 ref = o.target.color(x, y);
                int r = (px >> 11) * 255 / 31, g = ((px >> 5) & 63) * 255 / 63, b = (px & 31) * 255 / 31;
                compared++;
                double e[3] = {std::fabs(r - ref.r), std::fabs(g - ref.g), std::fabs(b - ref.b)};
                for (int c = 0; c < 3; c++)
                    worst[c] = std::fmax(worst[c], e[c]);
                bad += e[0] > 9 || e[1] > 5 || e[2] > 9;
            }
        std::printf("pose %d: %ld interior pixels compared, %ld off by more than one RGB565 step; "
                    "worst r %.1f g %.1f b %.1f\n", k, compared, bad, worst[0], worst[1], worst[2]);
        EXPECT_GT(compared, 15400);  // measured 15497, 15567
        EXPECT_EQ(bad, 0);
        // measured r 7.5, g 3.5, b 7.5: half an RGB565 step plus the truncation of the packing
        EXPECT_LE(worst[0], 8.0) << "pose " << k;
        EXPECT_LE(worst[1], 4.0) << "pose " << k;
        EXPECT_LE(worst[2], 8.0) << "pose " << k;
    }
}

}  // namespace
