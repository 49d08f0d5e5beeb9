// The vertex stage driving the real rasteriser, through the object-space API (matrices,
// vertex arrays, fx_draw_*): a floor running under the camera renders exactly the rows
// it should, with the depth the projection predicts; the part of a triangle behind the
// camera draws nothing (its mirror image, what an unclipped divide would give, stays
// empty); a triangle through w = 0 draws no huge spans; an indexed mesh through MVP
// matches the float oracle fed with GLM's projection of the same numbers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core_harness.h"
#include "fixel/fx_pipeline.h"
#include "reference/fxref.h"

namespace {

constexpr int W = 160, H = 120;
constexpr double kPi = 3.14159265358979323846;

double d(fx32 v) { return v / 65536.0; }
fx32 q(double v) { return (fx32)std::llround(v * 65536.0); }

glm::dmat4 to_glm(const fx_mat4 &m)
{
    glm::dmat4 r;
    for (int c = 0; c < 4; c++)
        for (int k = 0; k < 4; k++)
            r[c][k] = d(m.m[c * 4 + k]);
    return r;
}

fx_state depth_state()
{
    fx_state s;
    fx_state_default(&s);
    s.depth_test = 1;
    s.depth_write = 1;
    return s;
}

harness::Options opts()
{
    harness::Options o;
    o.width = W;
    o.height = H;
    return o;
}

// Camera 1 unit above a floor (y = 0) that runs from 20 behind it to 300 ahead, looking
// straight ahead: rows below the far plane's horizon line are covered edge to edge, rows
// above are empty (nothing from behind the camera folds over into the sky).
TEST(PipelineRender, FloorUnderCameraFillsExpectedRows)
{
    const double n = 0.1, f = 40.0, fovy = kPi / 3;
    harness::CoreTarget tg(opts());
    ASSERT_EQ(tg.init_status, FX_OK);
    fx_pipeline p;
    std::vector<fx_pipeline_vertex> cache(8);
    ASSERT_EQ(fx_pipeline_init(&p, &tg.ctx, cache.data(), 8), FX_OK);
    fx_mat4 proj, view;
    fx_mat4_perspective(&proj, q(fovy), q((double)W / H), q(n), q(f));
    fx_mat4_translate(&view, 0, q(-1), 0);   // eye at y = 1
    fx_pipeline_set_matrices(&p, &proj, &view, nullptr);
    const fx32 pos[] = {q(-200), 0, q(20), q(200), 0, q(20), q(200), 0, q(-300), q(-200), 0, q(-300)};
    const uint8_t col[] = {200, 200, 200, 255, 200, 200, 200, 255, 200, 200, 200, 255, 200, 200, 200, 255};
    fx_vertex_arrays va = {pos, col, nullptr, nullptr, 4};
    const uint16_t idx[] = {0, 1, 2, 0, 2, 3};   // counter-clockwise seen from above
    fx_state st = depth_state();
    st.cull = FX_CULL_BACK;                      // the floor faces the camera: must survive
    tg.render(st, [&](fx_context *) { ASSERT_EQ(fx_draw_triangles(&p, &va, idx, 6), FX_OK); });
    ASSERT_TRUE(tg.guards_intact());

    // The far plane meets the floor at distance f along the view axis (x = 0): NDC y there
    // is -f_y / f, i.e. screen row edge (1 + fy / f) * H / 2 (y down).
    glm::dmat4 P = to_glm(p.mvp);
    double fy = P[1][1];
    double row_far = (1 + fy / f) * H / 2;   // rows whose centre is below it are floor
    int full = 0, empty = 0;
    for (int y = 0; y < H; y++) {
        double c = y + 0.5;
        int lit = 0;
        for (int x = 0; x < W; x++)
            lit += tg.lit(x, y);
        if (c > row_far + 0.05) {
            EXPECT_EQ(lit, W) << "row " << y;
            full++;
            // Depth at the centre column against the projection: distance t along the
            // view axis where the ray through this row meets the floor, then NDC z.
            double ndc_y = 1 - 2 * c / H, t = fy / -ndc_y;
            double zc = P[2][2] * -t + P[3][2], wc = t;
            double depth = (zc / wc + 1) / 2 * 65535;
            EXPECT_NEAR(tg.frame_depth[(size_t)y * W + W / 2], depth, 2 + depth * 2e-5) << "row " << y;
        } else if (c < row_far - 0.05) {
            EXPECT_EQ(lit, 0) << "row " << y;
            empty++;
        }
    }
    EXPECT_NEAR(row_far, 62.598, 0.002);  // (1 + cot(30 deg) / 40) * 60
    EXPECT_EQ(full + empty, H);            // no row centre within 0.05 of the horizon
    EXPECT_EQ(full, 57);                   // rows 63 .. 119 (measured)
    std::printf("horizon (far plane) at row edge %.3f: %d full rows, %d empty rows\n", row_far, full, empty);
}

// A triangle from in front of the camera to behind it. Without clipping, the behind-camera
// vertex would project through the eye to the mirrored side of the screen; that region
// (and everything outside the oracle's clipped triangle, widened by a pixel) stays empty.
TEST(PipelineRender, NothingDrawnFromBehindTheCamera)
{
    harness::CoreTarget tg(opts());
    ASSERT_EQ(tg.init_status, FX_OK);
    fx_pipeline p;
    ASSERT_EQ(fx_pipeline_init(&p, &tg.ctx, nullptr, 0), FX_OK);
    fx_mat4 proj;
    fx_mat4_perspective(&proj, q(kPi / 2), q((double)W / H), q(0.5), q(50));
    fx_pipeline_set_mvp(&p, &proj);
    // Lower-left in front, lower-right in front, and one above the camera, behind it.
    const fx32 pos[] = {q(-1.5), q(-1), q(-3), q(1.5), q(-1), q(-3), q(0.3), q(2), q(3)};
    fx_vertex_arrays va = {pos, nullptr, nullptr, nullptr, 3};
    tg.render(depth_state(), [&](fx_context *) { ASSERT_EQ(fx_draw_triangles(&p, &va, nullptr, 3), FX_OK); });

    // Oracle: the same clip coordinates, its own clipper.
    fxref::Target ref(W, H);
    fxref::State rs;
    fxref::ClipVertex cv[3];
    for (int k = 0; k < 3; k++) {
        fx_clip_vertex c;
        ASSERT_EQ(fx_pipeline_transform_vertex(&p, &va, (uint32_t)k, &c), FX_OK);
        cv[k].pos = glm::dvec4(d(c.x), d(c.y), d(c.z), d(c.w));
        cv[k].color = glm::dvec4(255, 255, 255, 255);
    }
    ASSERT_LT(cv[2].pos.w, 0);
    fxref::draw_clip_triangle(ref, rs, cv[0], cv[1], cv[2]);
    // The mirrored projection of the behind vertex (x/w, y/w with w < 0).
    double mx = (cv[2].pos.x / cv[2].pos.w + 1) * W / 2, my = (1 - cv[2].pos.y / cv[2].pos.w) * H / 2;
    long drawn = 0, ref_px = 0, outside = 0, missing_interior = 0, only_ref = 0, only_core = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            bool got = tg.lit(x, y), want = ref.coverage(x, y) > 0;
            drawn += got;
            ref_px += want;
            bool near_ref = false;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int xx = x + dx, yy = y + dy;
                    near_ref = near_ref || (xx >= 0 && yy >= 0 && xx < W && yy < H && ref.coverage(xx, yy) > 0);
                }
            outside += got && !near_ref;
            missing_interior += want && !got && !(x == 0 || y == 0 || x == W - 1 || y == H - 1);
            only_ref += want && !got;
            only_core += got && !want;
        }
    EXPECT_EQ(outside, 0);
    EXPECT_LE(missing_interior, W + H);   // at most edge pixels, a handful
    EXPECT_GT(drawn, W * H / 4);
    // The sets themselves (the clip-made edges snap alike): measured equal.
    EXPECT_LE(only_ref, 2);
    EXPECT_LE(only_core, 2);
    std::printf("behind-camera triangle: %ld px drawn, oracle %ld, %ld outside oracle+1px, only oracle %ld, "
                "only fixel %ld; mirror point of the behind vertex (%.1f, %.1f)\n", drawn, ref_px, outside, only_ref,
                only_core, mx, my);
    // The mirror point lies below the two front vertices (row 80), where the true triangle,
    // which runs from them up towards the top, never reaches: it must stay empty.
    ASSERT_TRUE(mx >= 0 && mx < W && my >= 85 && my < H);
    EXPECT_EQ(ref.coverage((int)mx, (int)my), 0);
    EXPECT_FALSE(tg.lit((int)mx, (int)my));
    for (int y = 83; y < H; y++)
        for (int x = 0; x < W; x++)
            ASSERT_FALSE(tg.lit(x, y)) << x << "," << y;
}

// Vertices at w = +tiny and w < 0: cut at the near plane, so every span is a sane length
// and the pixels are the oracle's (within a pixel of its edges).
TEST(PipelineRender, StraddlingWZeroDrawsNoHugeSpans)
{
    harness::CoreTarget tg(opts());
    ASSERT_EQ(tg.init_status, FX_OK);
    fx_pipeline p;
    ASSERT_EQ(fx_pipeline_init(&p, &tg.ctx, nullptr, 0), FX_OK);
    fx_mat4 proj;
    fx_mat4_perspective(&proj, q(kPi / 2), q((double)W / H), q(0.5), q(50));
    fx_pipeline_set_mvp(&p, &proj);
    const fx32 pos[] = {q(-0.4), q(-0.3), q(-2), q(0.6), q(-0.2), q(-0.0001), q(0.1), q(0.5), q(4)};
    fx_vertex_arrays va = {pos, nullptr, nullptr, nullptr, 3};
    tg.render(depth_state(), [&](fx_context *) { ASSERT_EQ(fx_draw_triangles(&p, &va, nullptr, 3), FX_OK); });
    fxref::Target ref(W, H);
    fxref::ClipVertex cv[3];
    for (int k = 0; k < 3; k++) {
        fx_clip_vertex c;
        ASSERT_EQ(fx_pipeline_transform_vertex(&p, &va, (uint32_t)k, &c), FX_OK);
        cv[k].pos = glm::dvec4(d(c.x), d(c.y), d(c.z), d(c.w));
        cv[k].color = glm::dvec4(255, 255, 255, 255);
    }
    ASSERT_GT(cv[1].pos.w, 0);
    ASSERT_LT(cv[1].pos.w, 0.001);
    ASSERT_LT(cv[2].pos.w, 0);
    fxref::draw_clip_triangle(ref, fxref::State(), cv[0], cv[1], cv[2]);
    long drawn = 0, outside = 0, ref_px = 0, only_ref = 0, only_core = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            bool got = tg.lit(x, y);
            drawn += got;
            ref_px += ref.coverage(x, y) > 0;
            bool near_ref = false;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++) {
                    int xx = x + dx, yy = y + dy;
                    near_ref = near_ref || (xx >= 0 && yy >= 0 && xx < W && yy < H && ref.coverage(xx, yy) > 0);
                }
            outside += got && !near_ref;
            bool want = ref.coverage(x, y) > 0;
            only_ref += want && !got;
            only_core += got && !want;
        }
    EXPECT_EQ(outside, 0);
    EXPECT_GT(drawn, 0);
    EXPECT_GT(ref_px, 250);                // measured 270
    EXPECT_LE(only_ref, 2);                // measured: equal sets
    EXPECT_LE(only_core, 2);
    std::printf("straddling w = 0: %ld px drawn, oracle %ld, only oracle %ld, only fixel %ld\n", drawn, ref_px,
                only_ref, only_core);
}

// A cube (indexed, 8 vertices, 12 triangles) with Gouraud colour and depth, through
// perspective * look_at * rotation, against the oracle drawing GLM's projection of the
// same fx32 MVP and vertices. Coverage may differ only next to an edge (snapping).
TEST(PipelineRender, IndexedCubeMatchesOracle)
{
    harness::CoreTarget tg(opts());
    ASSERT_EQ(tg.init_status, FX_OK);
    fx_pipeline p;
    std::vector<fx_pipeline_vertex> cache(8);
    ASSERT_EQ(fx_pipeline_init(&p, &tg.ctx, cache.data(), 8), FX_OK);
    fx_mat4 proj, view, model;
    fx_mat4_perspective(&proj, q(kPi / 3), q((double)W / H), q(0.5), q(20));
    fx_mat4_look_at(&view, fx_vec3{q(2.5), q(2), q(3.5)}, fx_vec3{0, 0, 0}, fx_vec3{0, q(1), 0});
    fx_mat4_rotate_y(&model, q(0.4));
    fx_pipeline_set_matrices(&p, &proj, &view, &model);
    std::vector<fx32> pos;
    std::vector<uint8_t> col;
    for (int i = 0; i < 8; i++) {
        pos.push_back(q(i & 1 ? 1 : -1));
        pos.push_back(q(i & 2 ? 1 : -1));
        pos.push_back(q(i & 4 ? 1 : -1));
        col.insert(col.end(), {(uint8_t)(i & 1 ? 230 : 30), (uint8_t)(i & 2 ? 230 : 30),
                               (uint8_t)(i & 4 ? 230 : 30), 255});
    }
    // Faces counter-clockwise seen from outside.
    const uint16_t idx[] = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                            2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
    fx_vertex_arrays va = {pos.data(), col.data(), nullptr, nullptr, 8};
    fx_state st = depth_state();
    st.cull = FX_CULL_BACK;
    tg.render(st, [&](fx_context *) { ASSERT_EQ(fx_draw_triangles(&p, &va, idx, 36), FX_OK); });

    // Oracle from GLM: the pipeline's fx32 MVP, in double.
    glm::dmat4 M = to_glm(p.mvp);
    fxref::Target ref(W, H);
    fxref::State rs;
    rs.depth_test = true;
    rs.cull = fxref::Cull::Back;
    for (int t = 0; t < 12; t++) {
        fxref::ClipVertex cv[3];
        for (int k = 0; k < 3; k++) {
            int i = idx[3 * t + k];
            cv[k].pos = M * glm::dvec4(d(pos[3 * i]), d(pos[3 * i + 1]), d(pos[3 * i + 2]), 1);
            cv[k].color = glm::dvec4(col[4 * i], col[4 * i + 1], col[4 * i + 2], 255);
        }
        fxref::draw_clip_triangle(ref, rs, cv[0], cv[1], cv[2]);
    }
    std::vector<uint8_t> ref8 = ref.rgb8();
    long lit = 0, differ = 0, max_err = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            bool got = tg.lit(x, y), want = ref.coverage(x, y) > 0;
            lit += got;
            if (got != want) {
                differ++;
                continue;
            }
            if (!got)
                continue;
            // Interior pixels: the colour is the oracle's within Gouraud rounding.
            bool interior = true;
            for (int dy = -1; dy <= 1; dy++)
                for (int dx = -1; dx <= 1; dx++)
                    interior = interior && ref.coverage(x + dx, y + dy) > 0 &&
                               ref.hits(x + dx, y + dy) == ref.hits(x, y);
            if (!interior)
                continue;
            for (int c = 0; c < 3; c++)
                max_err = std::max(max_err, (long)std::abs((int)tg.px(x, y, c) - (int)ref8[((size_t)y * W + x) * 3 + c]));
        }
    uint64_t hash = 1469598103934665603ull;   // FNV-1a of the frame: same in every build
    for (uint8_t b : tg.frame)
        hash = (hash ^ b) * 1099511628211ull;
    long other_rgb = 0;  // pixels whose bytes are not the oracle's rounded colour
    for (size_t i = 0; i < (size_t)W * H; i++)
        other_rgb += !std::equal(tg.frame.begin() + 3 * i, tg.frame.begin() + 3 * i + 3, ref8.begin() + 3 * i);
    std::printf("cube: %ld px lit, %ld coverage differences, max interior channel error %ld, %ld px not the "
                "oracle's bytes, frame %016llx\n",
                lit, differ, max_err, other_rgb, (unsigned long long)hash);
    EXPECT_GT(lit, 3000);    // measured 3066
    EXPECT_LE(differ, 2);    // snapped vertices within 1/16 px of GLM's (measured 0)
    EXPECT_LE(max_err, 1);   // measured 0
    EXPECT_LE(other_rgb, 1);     // measured 0: every pixel the oracle's rounded colour
    // The same bytes in every build (host -O2, ASan/UBSan -O1, any band height): the core is
    // integer only. A deliberate change of the rasteriser's output must update this value
    // (the second core pass: planes rounded to nearest, every pixel the oracle's bytes).
    EXPECT_EQ(hash, 0x2a42056f5643de49ull);
}

// A viewport inside the frame: a triangle much larger than it lights exactly the
// viewport's rectangle (x/y are clipped to the view volume there), and a smaller
// triangle crossing its edge is cut at the edge, not drawn beyond it.
TEST(PipelineRender, SubViewportConfinesDrawing)
{
    harness::CoreTarget tg(opts());
    ASSERT_EQ(tg.init_status, FX_OK);
    fx_pipeline p;
    ASSERT_EQ(fx_pipeline_init(&p, &tg.ctx, nullptr, 0), FX_OK);
    const fx_viewport vp = {40, 30, 70, 50};
    ASSERT_EQ(fx_pipeline_set_viewport(&p, &vp), FX_OK);
    // Clip space = object space (identity MVP): a huge triangle and one poking out right.
    const fx32 pos[] = {q(-30), q(-30), 0, q(30), q(-30), 0, 0, q(30), 0,
                        q(0.5), q(-0.2), 0, q(3), q(0), 0, q(0.5), q(0.2), 0};
    fx_vertex_arrays va = {pos, nullptr, nullptr, nullptr, 6};
    tg.render(harness::plain_state(), [&](fx_context *) { ASSERT_EQ(fx_draw_triangles(&p, &va, nullptr, 3), FX_OK); });
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            bool inside = x >= vp.x && x < vp.x + vp.width && y >= vp.y && y < vp.y + vp.height;
            ASSERT_EQ(tg.lit(x, y), inside) << x << "," << y;
        }
    harness::CoreTarget t2(opts());
    ASSERT_EQ(fx_pipeline_init(&p, &t2.ctx, nullptr, 0), FX_OK);
    ASSERT_EQ(fx_pipeline_set_viewport(&p, &vp), FX_OK);
    const uint16_t second[] = {3, 4, 5};
    t2.render(harness::plain_state(), [&](fx_context *) { ASSERT_EQ(fx_draw_triangles(&p, &va, second, 3), FX_OK); });
    int inside_lit = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            bool inside = x >= vp.x && x < vp.x + vp.width && y >= vp.y && y < vp.y + vp.height;
            if (!inside) {
                ASSERT_FALSE(t2.lit(x, y)) << x << "," << y;
            }
            inside_lit += inside && t2.lit(x, y);
        }
    EXPECT_GT(inside_lit, 50);
    // The pixel column just inside the right edge is reached (the cut is at the edge).
    int edge = 0;
    for (int y = vp.y; y < vp.y + vp.height; y++)
        edge += t2.lit(vp.x + vp.width - 1, y);
    EXPECT_GT(edge, 0);
}

// Triangles reaching ~32,000 px off screen (beyond the rasteriser's +-8191 px guard band):
// cut against the guard planes, their on-screen edges are where the oracle (which has no
// limit) puts them. Moving a vertex to the band's edge instead would tilt the long edges.
TEST(PipelineRender, HugeTrianglesKeepTheirEdges)
{
    // Clip space = object space (identity MVP), w = 1: screen x = (x + 1) * 80.
    const double tris[][3][2] = {{{-400, -0.3}, {40, 0.2}, {0.1, 0.9}},
                                 {{-3, -300}, {0.5, 250}, {0.9, -0.8}},
                                 {{-350, -280}, {420, -0.5}, {-0.2, 330}}};
    for (const auto &t : tris) {
        harness::CoreTarget tg(opts());
        ASSERT_EQ(tg.init_status, FX_OK);
        fx_pipeline p;
        ASSERT_EQ(fx_pipeline_init(&p, &tg.ctx, nullptr, 0), FX_OK);
        fx32 pos[9];
        fxref::ClipVertex cv[3];
        for (int k = 0; k < 3; k++) {
            pos[3 * k] = q(t[k][0]);
            pos[3 * k + 1] = q(t[k][1]);
            pos[3 * k + 2] = 0;
            cv[k].pos = glm::dvec4(d(pos[3 * k]), d(pos[3 * k + 1]), 0, 1);
            cv[k].color = glm::dvec4(255, 255, 255, 255);
        }
        fx_vertex_arrays va = {pos, nullptr, nullptr, nullptr, 3};
        uint32_t rejected0 = fx_context_rejected(&tg.ctx);
        tg.render(harness::plain_state(), [&](fx_context *) { ASSERT_EQ(fx_draw_triangles(&p, &va, nullptr, 3), FX_OK); });
        EXPECT_EQ(fx_context_rejected(&tg.ctx), rejected0);
        fxref::Target ref(W, H);
        fxref::draw_clip_triangle(ref, fxref::State(), cv[0], cv[1], cv[2]);
        long differ = 0, lit = 0;
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) {
                differ += tg.lit(x, y) != (ref.coverage(x, y) > 0);
                lit += tg.lit(x, y);
            }
        EXPECT_GT(lit, 100);
        EXPECT_LE(differ, 3) << "triangle " << t[0][0] << "," << t[0][1];
    }
}

// Integer extremes in matrices and positions through the whole path into a guarded
// target: buffers intact, and the rasteriser never had to reject a primitive for leaving
// its guard band (the vertex stage clipped everything into it).
TEST(PipelineRender, ExtremeInputsNeverLeaveTheGuardBand)
{
    harness::CoreTarget tg(opts());
    ASSERT_EQ(tg.init_status, FX_OK);
    fx_pipeline p;
    std::vector<fx_pipeline_vertex> cache(3);
    ASSERT_EQ(fx_pipeline_init(&p, &tg.ctx, cache.data(), 3), FX_OK);
    uint32_t rejected0 = fx_context_rejected(&tg.ctx);
    uint64_t seed = 12345;
    auto next = [&seed]() {
        seed = seed * 6364136223846793005ull + 1442695040888963407ull;
        return (int32_t)(seed >> 32);
    };
    fx_state st = depth_state();
    for (int iter = 0; iter < 300; iter++) {
        fx_mat4 m;
        for (fx32 &e : m.m)
            e = iter % 3 ? next() >> (iter % 20) : next();
        fx_pipeline_set_mvp(&p, &m);
        fx32 pos[18];
        for (fx32 &e : pos)
            e = iter % 2 ? next() : next() >> 10;
        fx_vertex_arrays va = {pos, nullptr, nullptr, nullptr, 6};
        tg.render(st, [&](fx_context *) {
            ASSERT_EQ(fx_draw_triangle_strip(&p, &va, nullptr, 6), FX_OK);
            ASSERT_EQ(fx_draw_line_strip(&p, &va, nullptr, 6), FX_OK);
            ASSERT_EQ(fx_draw_points(&p, &va, nullptr, 6, 3), FX_OK);
        });
        ASSERT_TRUE(tg.guards_intact()) << iter;
    }
    EXPECT_EQ(fx_context_rejected(&tg.ctx), rejected0);
}

}  // namespace
