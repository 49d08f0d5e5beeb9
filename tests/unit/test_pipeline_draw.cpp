// Primitive assembly of the vertex stage, seen through the rasteriser spy: indexed and
// non-indexed lists, strips (GL's alternating order), fans, lines, line strips, points,
// out-of-range indices, the constant colour, and the post-transform vertex cache giving
// exactly what the uncached path gives.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "pipeline_spy.h"

namespace {

fx32 q(double v) { return (fx32)std::llround(v * 65536.0); }

// A w-varying MVP so every vertex has its own w (a perspective-ish matrix).
fx_mat4 test_mvp()
{
    fx_mat4 m = {{0}};
    m.m[0] = q(0.9);
    m.m[5] = q(1.2);
    m.m[10] = q(-1.01);
    m.m[11] = q(-1.0);   // w = -z
    m.m[14] = q(-0.2);
    m.m[4] = q(0.1);     // a little shear so x depends on y
    return m;
}

struct Mesh {
    std::vector<fx32> pos, uv;
    std::vector<uint8_t> col;
    fx_vertex_arrays va() const
    {
        return {pos.data(), col.data(), uv.data(), nullptr, (uint32_t)(pos.size() / 3)};
    }
};

// An n x n grid of vertices on z = -3, from (-1.5, -1.5) to (1.5, 1.5).
Mesh grid(int n)
{
    Mesh m;
    for (int j = 0; j < n; j++)
        for (int i = 0; i < n; i++) {
            m.pos.push_back(q(-1.5 + 3.0 * i / (n - 1)));
            m.pos.push_back(q(-1.5 + 3.0 * j / (n - 1)));
            m.pos.push_back(q(-3 + 0.1 * ((i * 7 + j * 3) % 5)));
            m.col.push_back((uint8_t)(i * 10));
            m.col.push_back((uint8_t)(j * 10));
            m.col.push_back((uint8_t)(i + j));
            m.col.push_back(255);
            m.uv.push_back(q(i * 0.25));
            m.uv.push_back(q(j * 0.5));
        }
    return m;
}

std::vector<uint16_t> grid_indices(int n)
{
    std::vector<uint16_t> idx;
    for (int j = 0; j + 1 < n; j++)
        for (int i = 0; i + 1 < n; i++) {
            uint16_t a = (uint16_t)(j * n + i), b = (uint16_t)(a + 1), c = (uint16_t)(a + n),
                     d = (uint16_t)(c + 1);
            idx.insert(idx.end(), {a, b, d, a, d, c});
        }
    return idx;
}

class PipelineDraw : public ::testing::Test {
protected:
    fx_context ctx;
    fx_pipeline p;
    std::vector<fx_pipeline_vertex> scratch;
    void init(size_t slots)
    {
        spy_context(&ctx, 320, 240);
        scratch.assign(slots ? slots : 1, fx_pipeline_vertex());
        ASSERT_EQ(fx_pipeline_init(&p, &ctx, slots ? scratch.data() : nullptr, (uint32_t)slots), FX_OK);
        fx_mat4 m = test_mvp();
        fx_pipeline_set_mvp(&p, &m);
    }
    // The raster vertex the stage should produce for vertex i (no clipping in these meshes).
    fx_raster_vertex expect(const fx_vertex_arrays &va, uint32_t i)
    {
        fx_clip_vertex c;
        fx_raster_vertex r;
        EXPECT_EQ(fx_pipeline_transform_vertex(&p, &va, i, &c), FX_OK);
        EXPECT_EQ(fx_pipeline_project(&p, &c, &r, nullptr, nullptr), FX_OK);
        return r;
    }
    void expect_tri(size_t t, const fx_vertex_arrays &va, uint32_t a, uint32_t b, uint32_t c)
    {
        ASSERT_LT(t, spy().tris.size());
        EXPECT_TRUE(same_vertex(spy().tris[t].v[0], expect(va, a))) << "tri " << t;
        EXPECT_TRUE(same_vertex(spy().tris[t].v[1], expect(va, b))) << "tri " << t;
        EXPECT_TRUE(same_vertex(spy().tris[t].v[2], expect(va, c))) << "tri " << t;
    }
};

// Doubled signed area on the y-down screen: negative = counter-clockwise as seen (front).
double area(const SpyTri &t)
{
    const fx_raster_vertex &a = t.v[0], &b = t.v[1], &c = t.v[2];
    return ((double)b.x - a.x) * ((double)c.y - a.y) - ((double)c.x - a.x) * ((double)b.y - a.y);
}

TEST_F(PipelineDraw, IndexedAndPlainTriangleLists)
{
    init(64);
    Mesh m = grid(4);
    fx_vertex_arrays va = m.va();
    std::vector<uint16_t> idx = grid_indices(4);
    ASSERT_EQ(fx_draw_triangles(&p, &va, idx.data(), (uint32_t)idx.size()), FX_OK);
    ASSERT_EQ(spy().tris.size(), idx.size() / 3);
    for (size_t t = 0; t < idx.size() / 3; t++)
        expect_tri(t, va, idx[3 * t], idx[3 * t + 1], idx[3 * t + 2]);
    // Counter-clockwise in object space stays counter-clockwise on screen (front).
    for (const SpyTri &t : spy().tris)
        EXPECT_LT(area(t), 0);
    // Non-indexed: vertices in order, leftovers (count % 3) ignored.
    spy().clear();
    ASSERT_EQ(fx_draw_triangles(&p, &va, nullptr, 8), FX_OK);
    ASSERT_EQ(spy().tris.size(), 2u);
    expect_tri(0, va, 0, 1, 2);
    expect_tri(1, va, 3, 4, 5);
}

TEST_F(PipelineDraw, StripAlternatesOrderFanPivots)
{
    init(64);
    // A strip zig-zagging along a row pair of the grid: 0,4,1,5,2,6,3,7.
    Mesh m = grid(4);
    fx_vertex_arrays va = m.va();
    const uint16_t strip[] = {4, 0, 5, 1, 6, 2, 7, 3};
    ASSERT_EQ(fx_draw_triangle_strip(&p, &va, strip, 8), FX_OK);
    ASSERT_EQ(spy().tris.size(), 6u);
    for (size_t k = 0; k < 6; k++) {
        if (k % 2 == 0)
            expect_tri(k, va, strip[k], strip[k + 1], strip[k + 2]);
        else
            expect_tri(k, va, strip[k + 1], strip[k], strip[k + 2]);   // GL: swap the first two
        EXPECT_LT(area(spy().tris[k]), 0) << k;   // ... so the winding never flips
    }
    // Non-indexed strip of the first 5 vertices.
    spy().clear();
    ASSERT_EQ(fx_draw_triangle_strip(&p, &va, nullptr, 5), FX_OK);
    ASSERT_EQ(spy().tris.size(), 3u);
    expect_tri(0, va, 0, 1, 2);
    expect_tri(1, va, 2, 1, 3);
    expect_tri(2, va, 2, 3, 4);
    // Fan around vertex 5 (centre of the grid's first cell ring).
    spy().clear();
    const uint16_t fan[] = {5, 0, 1, 2, 6, 10, 9, 8, 4, 0};
    ASSERT_EQ(fx_draw_triangle_fan(&p, &va, fan, 10), FX_OK);
    ASSERT_EQ(spy().tris.size(), 8u);
    for (size_t k = 0; k < 8; k++) {
        expect_tri(k, va, fan[0], fan[k + 1], fan[k + 2]);
        EXPECT_LT(area(spy().tris[k]), 0) << k;
    }
    // Fewer than three vertices: nothing.
    spy().clear();
    ASSERT_EQ(fx_draw_triangle_fan(&p, &va, fan, 2), FX_OK);
    ASSERT_EQ(fx_draw_triangle_strip(&p, &va, strip, 2), FX_OK);
    EXPECT_TRUE(spy().tris.empty());
}

TEST_F(PipelineDraw, LinesLineStripsPoints)
{
    init(0);
    Mesh m = grid(3);
    fx_vertex_arrays va = m.va();
    const uint16_t idx[] = {0, 8, 2, 6, 4};
    ASSERT_EQ(fx_draw_lines(&p, &va, idx, 5), FX_OK);   // two lines, the fifth index unused
    ASSERT_EQ(spy().lines.size(), 2u);
    EXPECT_TRUE(same_vertex(spy().lines[0].v[0], expect(va, 0)));
    EXPECT_TRUE(same_vertex(spy().lines[0].v[1], expect(va, 8)));
    EXPECT_TRUE(same_vertex(spy().lines[1].v[0], expect(va, 2)));
    EXPECT_TRUE(same_vertex(spy().lines[1].v[1], expect(va, 6)));
    spy().clear();
    ASSERT_EQ(fx_draw_line_strip(&p, &va, idx, 5), FX_OK);
    ASSERT_EQ(spy().lines.size(), 4u);
    for (size_t k = 0; k < 4; k++) {
        EXPECT_TRUE(same_vertex(spy().lines[k].v[0], expect(va, idx[k])));
        EXPECT_TRUE(same_vertex(spy().lines[k].v[1], expect(va, idx[k + 1])));
    }
    spy().clear();
    ASSERT_EQ(fx_draw_points(&p, &va, nullptr, 9, 2), FX_OK);
    ASSERT_EQ(spy().points.size(), 9u);
    for (uint32_t k = 0; k < 9; k++) {
        EXPECT_TRUE(same_vertex(spy().points[k].v, expect(va, k)));
        EXPECT_EQ(spy().points[k].size, 2);
    }
}

TEST_F(PipelineDraw, OutOfRangeIndicesDrawNothing)
{
    init(16);
    Mesh m = grid(3);   // 9 vertices
    fx_vertex_arrays va = m.va();
    const uint16_t bad[] = {0, 1, 2, 3, 4, 9};
    EXPECT_EQ(fx_draw_triangles(&p, &va, bad, 6), FX_ERR_RANGE);
    EXPECT_EQ(fx_draw_triangle_strip(&p, &va, bad, 6), FX_ERR_RANGE);
    EXPECT_EQ(fx_draw_triangle_fan(&p, &va, bad, 6), FX_ERR_RANGE);
    EXPECT_EQ(fx_draw_lines(&p, &va, bad, 6), FX_ERR_RANGE);
    EXPECT_EQ(fx_draw_line_strip(&p, &va, bad, 6), FX_ERR_RANGE);
    EXPECT_EQ(fx_draw_points(&p, &va, bad, 6, 1), FX_ERR_RANGE);
    const uint16_t huge[] = {0, 65535, 1};
    EXPECT_EQ(fx_draw_triangles(&p, &va, huge, 3), FX_ERR_RANGE);
    EXPECT_EQ(fx_draw_triangles(&p, &va, nullptr, 10), FX_ERR_RANGE);   // more than va.count
    EXPECT_TRUE(spy().tris.empty());
    EXPECT_TRUE(spy().lines.empty());
    EXPECT_TRUE(spy().points.empty());
    // The index just inside the range is fine.
    const uint16_t ok[] = {0, 2, 8};   // (0, 4, 8) is a diagonal: zero area, culled
    EXPECT_EQ(fx_draw_triangles(&p, &va, ok, 3), FX_OK);
    EXPECT_EQ(spy().tris.size(), 1u);
    // Bad arguments.
    fx_vertex_arrays nopos = va;
    nopos.position = nullptr;
    EXPECT_EQ(fx_draw_triangles(&p, &nopos, ok, 3), FX_ERR_ARG);
    EXPECT_EQ(fx_draw_triangles(nullptr, &va, ok, 3), FX_ERR_ARG);
    EXPECT_EQ(fx_draw_triangles(&p, nullptr, ok, 3), FX_ERR_ARG);
    fx_pipeline_vertex one;
    EXPECT_EQ(fx_pipeline_init(&p, &ctx, &one, 0), FX_ERR_ARG);
}

TEST_F(PipelineDraw, ConstantColourAndMissingUv)
{
    init(8);
    fx_pipeline_set_color(&p, 9, 8, 7, 6);
    const fx32 pos[9] = {q(-1), q(-1), q(-3), q(1), q(-1), q(-3), q(0), q(1), q(-3)};
    fx_vertex_arrays va = {pos, nullptr, nullptr, nullptr, 3};
    ASSERT_EQ(fx_draw_triangles(&p, &va, nullptr, 3), FX_OK);
    ASSERT_EQ(spy().tris.size(), 1u);
    for (const fx_raster_vertex &v : spy().tris[0].v) {
        EXPECT_EQ(v.r, 9);
        EXPECT_EQ(v.g, 8);
        EXPECT_EQ(v.b, 7);
        EXPECT_EQ(v.a, 6);
        EXPECT_EQ(v.u, 0);
        EXPECT_EQ(v.v, 0);
        EXPECT_EQ(v.w, q(3) - 0);   // w = -z
    }
}

// The cache (big enough, too small, or none) changes nothing in what is drawn, including
// triangles that need clipping.
TEST_F(PipelineDraw, VertexCacheMatchesNoCache)
{
    Mesh m = grid(12);   // 144 vertices
    // Tilt some vertices behind the camera so clipping happens too.
    for (size_t i = 0; i < m.pos.size(); i += 3)
        if ((i / 3) % 11 == 0)
            m.pos[i + 2] = q(1.5);
    fx_vertex_arrays va = m.va();
    std::vector<uint16_t> idx = grid_indices(12);
    std::mt19937 rng(1);
    std::shuffle(idx.begin(), idx.end(), rng);   // scattered order: a cache-hostile stream
    std::vector<std::vector<SpyTri>> runs;
    for (size_t slots : {0, 1, 3, 7, 64, 144, 500}) {
        init(slots);
        ASSERT_EQ(fx_draw_triangles(&p, &va, idx.data(), (uint32_t)idx.size()), FX_OK);
        ASSERT_EQ(fx_draw_triangle_strip(&p, &va, idx.data(), 60), FX_OK);
        ASSERT_EQ(fx_draw_triangle_fan(&p, &va, idx.data(), 40), FX_OK);
        runs.push_back(spy().tris);
    }
    ASSERT_GT(runs[0].size(), idx.size() / 3);   // clipping added pieces
    for (size_t r = 1; r < runs.size(); r++) {
        ASSERT_EQ(runs[r].size(), runs[0].size()) << "run " << r;
        for (size_t t = 0; t < runs[0].size(); t++)
            for (int k = 0; k < 3; k++)
                ASSERT_TRUE(same_vertex(runs[r][t].v[k], runs[0][t].v[k])) << "run " << r << " tri " << t;
    }
    // With a cache that holds the mesh, each used vertex was transformed into its own slot
    // once (its tag: the first draw call's generation, 1 << 17, where the indexed list's
    // inline loop maps directly — a fast form, FX_CONFIG_FAST_PATHS; otherwise, and for a
    // non-indexed draw, the generation | index + 1), and unused slots stayed empty.
    const auto indexed_tag = [](uint32_t gen, uint32_t i) { return FX_CONFIG_FAST_PATHS ? gen << 17 : gen << 17 | (i + 1); };
    init(200);
    const uint16_t few[] = {3, 17, 40, 3, 40, 99};
    ASSERT_EQ(fx_draw_triangles(&p, &va, few, 6), FX_OK);
    for (uint32_t i = 0; i < 144; i++) {
        bool used = i == 3 || i == 17 || i == 40 || i == 99;
        EXPECT_EQ(scratch[i].tag, used ? indexed_tag(1, i) : 0u) << i;
    }
    ASSERT_EQ(fx_draw_triangles(&p, &va, nullptr, 6), FX_OK);   // generation 2, plain
    for (uint32_t i = 0; i < 144; i++) {
        bool used = i == 3 || i == 17 || i == 40 || i == 99;
        EXPECT_EQ(scratch[i].tag, i < 6 ? (2u << 17 | (i + 1)) : used ? indexed_tag(1, i) : 0u) << i;
    }
    // The same slots again in a third draw call: transformed again (no stale hit), with
    // the same result as a fresh pipeline.
    spy().clear();
    ASSERT_EQ(fx_draw_triangles(&p, &va, few, 6), FX_OK);
    const std::vector<SpyTri> again = spy().tris;
    EXPECT_EQ(scratch[3].tag, indexed_tag(3, 3));
    init(0);
    ASSERT_EQ(fx_draw_triangles(&p, &va, few, 6), FX_OK);
    ASSERT_EQ(spy().tris.size(), again.size());
    for (size_t t = 0; t < again.size(); t++)
        for (int k = 0; k < 3; k++)
            EXPECT_TRUE(same_vertex(spy().tris[t].v[k], again[t].v[k]));
}

// The cull state on each of the indexed draw's paths (no cache, a small one that evicts,
// one that holds the mesh; fx_pipeline.c has a copy of its loop for back-face culling):
// the triangles kept are those of the FX_CULL_NONE draw (every non-degenerate one) whose
// shoelace sign the state keeps, in order, each with its exact doubled area.
TEST_F(PipelineDraw, CullModesOnEveryCachePath)
{
    Mesh m = grid(12);
    fx_vertex_arrays va = m.va();
    std::vector<uint16_t> idx = grid_indices(12);
    std::mt19937 rng(2);
    std::shuffle(idx.begin(), idx.end(), rng);   // both windings, some degenerate
    idx.insert(idx.end(), {5, 5, 9, 20, 21, 20}); // repeated indices: zero area
    init(0);
    ASSERT_EQ(fx_draw_triangles(&p, &va, idx.data(), (uint32_t)idx.size()), FX_OK);
    const std::vector<SpyTri> all = spy().tris;
    ASSERT_LE(all.size() + 2, idx.size() / 3);   // the zero-area ones dropped, nothing clipped
    auto area64 = [](const SpyTri &t) {
        const fx_raster_vertex &a = t.v[0], &b = t.v[1], &c = t.v[2];
        return (int64_t)(b.x - a.x) * (c.y - a.y) - (int64_t)(c.x - a.x) * (b.y - a.y);
    };
    size_t neg = 0, pos = 0;
    for (const SpyTri &t : all) {
        ASSERT_NE(area64(t), 0);
        (area64(t) < 0 ? neg : pos)++;
    }
    ASSERT_GT(neg, 10u);
    ASSERT_GT(pos, 10u);
    for (fx_cull cull : {FX_CULL_NONE, FX_CULL_BACK, FX_CULL_FRONT}) {
        std::vector<SpyTri> want;
        for (const SpyTri &t : all) {
            const int64_t a = area64(t);
            if (a != 0 && !(cull == FX_CULL_BACK && a > 0) && !(cull == FX_CULL_FRONT && a < 0))
                want.push_back(t);
        }
        for (size_t slots : {0, 7, 144}) {
            init(slots);
            ctx.state.cull = (uint8_t)cull;
            ASSERT_EQ(fx_draw_triangles(&p, &va, idx.data(), (uint32_t)idx.size()), FX_OK);
            ASSERT_EQ(spy().tris.size(), want.size()) << "cull " << cull << " slots " << slots;
            ASSERT_EQ(spy().kept_area2.size(), want.size());
            for (size_t t = 0; t < want.size(); t++) {
                for (int k = 0; k < 3; k++)
                    ASSERT_TRUE(same_vertex(spy().tris[t].v[k], want[t].v[k]))
                        << "cull " << cull << " slots " << slots << " tri " << t;
                ASSERT_EQ(spy().kept_area2[t], area64(want[t]));
            }
        }
    }
}

// Integer extremes in object space and matrices: no overflow under the san build, and
// everything handed over stays inside the guard band.
TEST_F(PipelineDraw, ExtremeInputsStayClean)
{
    init(8);
    std::mt19937 rng(2);
    std::uniform_int_distribution<int32_t> any(INT32_MIN, INT32_MAX);
    size_t drawn = 0;
    for (int iter = 0; iter < 3000; iter++) {
        fx_mat4 m;
        for (fx32 &e : m.m)
            e = iter % 3 ? any(rng) >> (rng() % 24) : any(rng);
        fx_pipeline_set_mvp(&p, &m);
        fx32 pos[12];
        for (fx32 &e : pos)
            e = iter % 2 ? any(rng) : any(rng) >> 12;
        fx_vertex_arrays va = {pos, nullptr, nullptr, nullptr, 4};
        spy().clear();
        ASSERT_EQ(fx_draw_triangle_strip(&p, &va, nullptr, 4), FX_OK);
        ASSERT_EQ(fx_draw_line_strip(&p, &va, nullptr, 4), FX_OK);
        ASSERT_EQ(fx_draw_points(&p, &va, nullptr, 4, 1), FX_OK);
        for (const SpyTri &t : spy().tris)
            for (const fx_raster_vertex &v : t.v) {
                ASSERT_LE(std::abs((int64_t)v.x), FX_GUARD_SUB);
                ASSERT_LE(std::abs((int64_t)v.y), FX_GUARD_SUB);
                ASSERT_GE(v.w, FX_PIPELINE_W_MIN);
            }
        drawn += spy().tris.size();
    }
    EXPECT_GT(drawn, 0u);
}

}  // namespace
