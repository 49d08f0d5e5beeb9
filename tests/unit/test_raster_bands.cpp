// Bands: every band height, in the picture loop and in bin mode, with one or two colour
// buffers, gives the byte-identical frame; the wait/flush order lets DMA overlap drawing;
// a full bin arena falls back to the picture loop with FX_ERR_ARENA_FULL and never writes
// past the arena.
#include <gtest/gtest.h>

#include "raster_util.h"
#include "fixel/fx_texture.h"

using rt::Target;
using rt::V;

namespace {

const int W = 160, H = 120;

struct Scene {
    std::vector<fx_raster_vertex> tris, lines, points;
    explicit Scene(unsigned seed, int ntri = 120) {
        std::mt19937 rng(seed);
        std::uniform_int_distribution<int> pos(-300, 16 * W + 300), col(0, 255), sz(-600, 600);
        std::uniform_int_distribution<uint32_t> z(0, 65535u << 16);
        for (int i = 0; i < ntri; i++) {
            int cx = pos(rng), cy = pos(rng) * H / W;
            for (int k = 0; k < 3; k++)
                tris.push_back(V(cx + sz(rng), cy + sz(rng), col(rng), col(rng), col(rng), col(rng), z(rng)));
        }
        for (int i = 0; i < 40; i++)
            lines.push_back(V(pos(rng), pos(rng) * H / W, col(rng), col(rng), col(rng), 255, z(rng)));
        for (int i = 0; i < 10; i++)
            points.push_back(V(pos(rng), pos(rng) * H / W, col(rng), col(rng), col(rng), 255, z(rng)));
    }
    void draw(fx_context *ctx) const {
        fx_state st;
        fx_state_default(&st);
        fx_set_state(ctx, &st);
        for (size_t i = 0; i + 2 < tris.size(); i += 3) {
            // switch state now and then: flat / blended / depth-less
            st.shade = (i / 3) % 5 == 1 ? FX_SHADE_FLAT : FX_SHADE_GOURAUD;
            st.blend = (i / 3) % 7 == 2 ? FX_BLEND_ALPHA : (i / 3) % 11 == 3 ? FX_BLEND_ADD : FX_BLEND_OFF;
            st.cull = (i / 3) % 13 == 4 ? FX_CULL_BACK : FX_CULL_NONE;
            fx_set_state(ctx, &st);
            fx_raster_triangle(ctx, &tris[i], &tris[i + 1], &tris[i + 2]);
        }
        fx_state_default(&st);
        fx_set_state(ctx, &st);
        for (size_t i = 0; i + 1 < lines.size(); i += 2)
            fx_raster_line(ctx, &lines[i], &lines[i + 1]);
        for (size_t i = 0; i < points.size(); i++)
            fx_raster_point(ctx, &points[i], 1 + (int)i % 4);
    }
};

std::vector<uint8_t> render(const Scene &sc, int band_h, size_t arena, bool two, fx_format fmt,
                            fx_status *status = nullptr, int *passes = nullptr,
                            bool *guards = nullptr) {
    Target t(W, H, band_h, fmt, two, arena);
    EXPECT_EQ(t.init_status, FX_OK);
    fx_set_clear_color(&t.ctx, 10, 20, 30);
    int p = t.run([&](fx_context *ctx) { sc.draw(ctx); });
    if (status)
        *status = fx_frame_status(&t.ctx);
    if (passes)
        *passes = p;
    if (guards)
        *guards = t.guards_ok();
    EXPECT_TRUE(t.guards_ok());
    return t.frame;
}

// A grid mesh of (nx + 1) x (ny + 1) shared vertices (x0 + i dx, y0 + j dy pixels, colour
// and depth from i, j), an 8 x 8 RGB565 texture, and the state that draws its 2 nx ny
// triangles with culling off, plain or textured.
struct GridScene {
    int nx, ny;
    std::vector<fx_raster_vertex> grid;
    uint16_t tex565[8 * 8];
    fx_texture tex{};
    fx_sampler smp{};
    GridScene(int nx_, int ny_, int x0, int dx, int y0, int dy, int cr, int cg, int zshift) : nx(nx_), ny(ny_) {
        for (int j = 0; j <= ny; j++)
            for (int i = 0; i <= nx; i++)
                grid.push_back(V(16 * (x0 + i * dx) + 3, 16 * (y0 + j * dy) + 5, (uint8_t)(i * cr),
                                 (uint8_t)(j * cg), (uint8_t)(i ^ j), 255, (uint32_t)(i + j) << zshift));
        for (int i = 0; i < 64; i++)
            tex565[i] = (uint16_t)(i * 1021);
        EXPECT_EQ(fx_texture_init(&tex, FX_TEX_RGB565, 8, 8, tex565, nullptr), FX_OK);
    }
    fx_raster_vertex *at(int i, int j) { return &grid[(size_t)j * (nx + 1) + (size_t)i]; }
    void begin(fx_context *ctx, bool textured) {
        fx_state st;
        fx_state_default(&st);
        st.cull = FX_CULL_NONE;
        fx_set_state(ctx, &st);
        if (textured) {
            EXPECT_EQ(fx_bind_texture(ctx, &tex, &smp), FX_OK);
        }
    }
    void draw(fx_context *ctx, bool textured) {
        begin(ctx, textured);
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++) {
                fx_raster_triangle(ctx, at(i, j), at(i + 1, j), at(i + 1, j + 1));
                fx_raster_triangle(ctx, at(i, j), at(i + 1, j + 1), at(i, j + 1));
            }
    }
};

}  // namespace

TEST(RasterBands, AllBandHeightsAndModesGiveTheSameFrame) {
    for (fx_format fmt : {FX_FMT_RGB565_LE, FX_FMT_RGB888, FX_FMT_MONO1_PAGE}) {
        Scene sc(42);
        std::vector<uint8_t> ref = render(sc, H, 0, false, fmt);
        // The scene must actually draw something for the comparison to mean anything.
        std::vector<uint8_t> empty = render(Scene(1, 0), H, 0, false, fmt);
        ASSERT_NE(ref, empty);
        const int heights[] = {1, 7, 16, 60, H};
        for (int bh : heights) {
            if (fmt == FX_FMT_MONO1_PAGE && bh % 8)
                continue;
            for (bool two : {false, true}) {
                fx_status st;
                int passes;
                EXPECT_EQ(render(sc, bh, 0, two, fmt, &st, &passes), ref)
                    << "picture loop, band " << bh << " fmt " << fmt;
                EXPECT_EQ(st, FX_OK);
                EXPECT_EQ(passes, (H + bh - 1) / bh);
                EXPECT_EQ(render(sc, bh, 1 << 20, two, fmt, &st, &passes), ref)
                    << "bin mode, band " << bh << " fmt " << fmt;
                EXPECT_EQ(st, FX_OK);
                EXPECT_EQ(passes, 1);
            }
        }
    }
}

TEST(RasterBands, FullArenaFallsBackToThePictureLoop) {
    Scene sc(77);
    std::vector<uint8_t> ref = render(sc, H, 0, false, FX_FMT_RGB565_LE);
    for (size_t arena : {4u, 64u, 200u, 1000u, 5000u}) {
        fx_status st;
        int passes;
        bool guards;
        EXPECT_EQ(render(sc, 16, arena, true, FX_FMT_RGB565_LE, &st, &passes, &guards), ref)
            << arena;
        EXPECT_EQ(st, FX_ERR_ARENA_FULL) << arena;
        EXPECT_EQ(passes, 1 + (H + 15) / 16) << arena;
        EXPECT_TRUE(guards) << arena;
    }
}

// An arena too small even for its tables, in a frame that draws nothing: the bands are
// cleared and flushed, nothing is read or written outside the arena (found by the fuzzer).
TEST(RasterBands, TinyArenaEmptyFrame) {
    Scene none(1, 0);
    none.lines.clear();
    none.points.clear();
    std::vector<uint8_t> ref = render(none, H, 0, false, FX_FMT_RGB565_LE);
    for (size_t arena : {4u, 64u, 300u}) {
        fx_status st;
        int passes;
        bool guards;
        EXPECT_EQ(render(none, 16, arena, true, FX_FMT_RGB565_LE, &st, &passes, &guards), ref);
        EXPECT_EQ(st, FX_OK);
        EXPECT_EQ(passes, 1);
        EXPECT_TRUE(guards);
    }
}

TEST(RasterBands, ArenaUseIsBoundedAndReported) {
    Scene sc(78, 30);
    Target t(W, H, 20, FX_FMT_RGB565_LE, false, 1 << 16);
    t.run([&](fx_context *ctx) { sc.draw(ctx); });
    EXPECT_EQ(fx_frame_status(&t.ctx), FX_OK);
    size_t used = fx_context_arena_used(&t.ctx);
    EXPECT_GT(used, 30u * 3 * sizeof(fx_raster_vertex) / 2);
    EXPECT_LE(used, (size_t)1 << 16);
    // Exactly that many bytes are enough; one fewer is not.
    Target t2(W, H, 20, FX_FMT_RGB565_LE, false, used);
    t2.run([&](fx_context *ctx) { sc.draw(ctx); });
    EXPECT_EQ(fx_frame_status(&t2.ctx), FX_OK);
    EXPECT_EQ(t2.frame, t.frame);
    Target t3(W, H, 20, FX_FMT_RGB565_LE, false, used - 4);
    t3.run([&](fx_context *ctx) { sc.draw(ctx); });
    EXPECT_EQ(fx_frame_status(&t3.ctx), FX_ERR_ARENA_FULL);
    EXPECT_LE(fx_context_arena_used(&t3.ctx), used - 4);  // the records fit, the replay's lists not
    EXPECT_EQ(t3.frame, t.frame);
    EXPECT_TRUE(t3.guards_ok());
}

// Bin mode keeps the set-up of a triangle that goes on below its band in the arena's free
// space (one set-up per triangle however many bands it crosses); with less free space it
// sets the rest up again per band. Every amount of free space, from none (the arena the
// frame reports as used) to ample, gives the same frame, in every band height.
TEST(RasterBands, SetUpSlotsNeverChangeTheFrame) {
    Scene sc(91, 160);  // triangles up to ~75 px tall: many cross several bands
    std::vector<uint8_t> ref = render(sc, H, 0, false, FX_FMT_RGB565_LE);
    for (int bh : {1, 3, 8, 16}) {
        Target t(W, H, bh, FX_FMT_RGB565_LE, true, 1 << 17);
        fx_set_clear_color(&t.ctx, 10, 20, 30);  // as render() does
        t.run([&](fx_context *ctx) { sc.draw(ctx); });
        ASSERT_EQ(fx_frame_status(&t.ctx), FX_OK);
        ASSERT_EQ(t.frame, ref) << bh;
        const size_t used = fx_context_arena_used(&t.ctx);
        for (size_t extra : {0, 4, 100, 300, 700, 1500, 4000, 16000}) {
            fx_status st;
            int passes;
            bool guards;
            EXPECT_EQ(render(sc, bh, used + extra, true, FX_FMT_RGB565_LE, &st, &passes, &guards), ref)
                << "band " << bh << " free " << extra;
            EXPECT_EQ(st, FX_OK) << bh << " " << extra;
            EXPECT_EQ(passes, 1) << bh << " " << extra;
            EXPECT_TRUE(guards);
        }
    }
}

// The compact store: a primitive record is 12 bytes and a vertex shared by several
// triangles is stored once, 16 bytes (28 when the state reads w, u, v); the band lists
// and the table the replay needs come on top. A grid mesh of 2 x 30 x 20 triangles on
// 31 x 21 vertices must need little more than that; the same triangles with their own
// vertices need three per triangle.
TEST(RasterBands, BinModeStoresASharedVertexOnce) {
    const int NX = 30, NY = 20;
    GridScene g(NX, NY, 4, 5, 6, 5, 8, 12, 20);
    const size_t T = 2 * NX * NY, NV = g.grid.size();
    auto draw = [&](fx_context *ctx, bool shared, bool textured) {
        if (shared) {
            g.draw(ctx, textured);
            return;
        }
        g.begin(ctx, textured);
        for (int j = 0; j < NY; j++)
            for (int i = 0; i < NX; i++) {  // each triangle its own copies, a little apart
                fx_raster_vertex q[4] = {*g.at(i, j), *g.at(i + 1, j), *g.at(i + 1, j + 1), *g.at(i, j + 1)};
                for (auto &v : q)
                    v.z += (uint32_t)(i + j * NX) * 2u;
                fx_raster_triangle(ctx, &q[0], &q[1], &q[2]);
                for (auto &v : q)
                    v.z += 1;
                fx_raster_triangle(ctx, &q[0], &q[2], &q[3]);
            }
    };
    for (bool textured : {false, true}) {
        const size_t vbytes = textured ? 28 : 16;
        Target ref(W, H, H, FX_FMT_RGB565_LE, false);
        ref.run([&](fx_context *ctx) { draw(ctx, true, textured); });
        Target t(W, H, 8, FX_FMT_RGB565_LE, true, 1 << 16);
        t.run([&](fx_context *ctx) { draw(ctx, true, textured); });
        ASSERT_EQ(fx_frame_status(&t.ctx), FX_OK);
        EXPECT_EQ(t.frame, ref.frame) << textured;
        const size_t used = fx_context_arena_used(&t.ctx);
        EXPECT_GE(used, 12 * T + vbytes * NV) << textured;
        EXPECT_LE(used, 12 * T + vbytes * NV + vbytes * NV / 8 + 2048) << textured;
        Target u(W, H, 8, FX_FMT_RGB565_LE, true, 1 << 17);
        u.run([&](fx_context *ctx) { draw(ctx, false, textured); });
        ASSERT_EQ(fx_frame_status(&u.ctx), FX_OK);
        EXPECT_GE(fx_context_arena_used(&u.ctx), 12 * T + vbytes * 3 * T) << textured;
    }
}

// Row by row, the same shared vertices drawn wide (textured) and then narrow (plain): a
// narrow vertex takes the pool copy of the wide one (its first 16 bytes are the narrow
// vertex), so the plain rows add their records and a state record a row but no vertex;
// the state changes restart the recorder's fast path, and the frame is the picture loop's.
TEST(RasterBands, NarrowDrawsTakeTheWideCopiesOfTheirVertices) {
    const int NX = 24, NY = 16;
    GridScene g(NX, NY, 4, 6, 6, 6, 9, 13, 20);
    auto draw = [&](fx_context *ctx, bool plain_too) {
        g.begin(ctx, true);
        for (int j = 0; j < NY; j++)
            for (int pass = 0; pass < (plain_too ? 2 : 1); pass++) {
                EXPECT_EQ(fx_bind_texture(ctx, pass ? nullptr : &g.tex, &g.smp), FX_OK);
                for (int i = 0; i < NX; i++) {
                    fx_raster_triangle(ctx, g.at(i, j), g.at(i + 1, j), g.at(i + 1, j + 1));
                    fx_raster_triangle(ctx, g.at(i, j), g.at(i + 1, j + 1), g.at(i, j + 1));
                }
            }
    };
    Target ref(W, H, H, FX_FMT_RGB565_LE, false);
    ref.run([&](fx_context *ctx) { draw(ctx, true); });
    Target both(W, H, 8, FX_FMT_RGB565_LE, true, 1 << 16);
    both.run([&](fx_context *ctx) { draw(ctx, true); });
    ASSERT_EQ(fx_frame_status(&both.ctx), FX_OK);
    EXPECT_EQ(both.frame, ref.frame);
    Target wide(W, H, 8, FX_FMT_RGB565_LE, true, 1 << 16);
    wide.run([&](fx_context *ctx) { draw(ctx, false); });
    ASSERT_EQ(fx_frame_status(&wide.ctx), FX_OK);
    const size_t grew = fx_context_arena_used(&both.ctx) - fx_context_arena_used(&wide.ctx);
    const size_t records = 12u * 2 * NX * NY, row_vertices = 16u * 2 * (NX + 1) * NY;
    EXPECT_GE(grew, records);
    EXPECT_LT(grew, records + NY * 128u);  // state records only: new vertices would add row_vertices
    EXPECT_GT(row_vertices, NY * 128u);
}

// Every arena size, from one too small for the tables to one with room to spare, for a
// mesh of shared vertices (the recording's dedupe hits, misses and the room checks of each
// vertex and record): the frame is the picture loop's, the frame fails with
// FX_ERR_ARENA_FULL exactly below the size a frame reports using, nothing is written
// outside the arena; narrow (Gouraud) and wide (textured) vertices.
TEST(RasterBands, EveryArenaSizeGivesTheSameFrame) {
    const int NX = 6, NY = 5;
    GridScene g(NX, NY, 7, 23, 4, 21, 40, 50, 21);
    for (bool textured : {false, true}) {
        auto draw = [&](fx_context *ctx) { g.draw(ctx, textured); };
        Target ref(W, H, H, FX_FMT_RGB565_LE, false);
        ref.run(draw);
        Target big(W, H, 8, FX_FMT_RGB565_LE, true, 1 << 16);
        big.run(draw);
        ASSERT_EQ(fx_frame_status(&big.ctx), FX_OK);
        ASSERT_EQ(big.frame, ref.frame);
        const size_t used = fx_context_arena_used(&big.ctx);
        ASSERT_GT(used, 12u * 2 * NX * NY);
        for (size_t bytes = 8; bytes <= used + 64; bytes += bytes < 600 ? 37 : 4) {
            Target t(W, H, 8, FX_FMT_RGB565_LE, true, bytes);
            t.run(draw);
            ASSERT_EQ(t.frame, ref.frame) << bytes << " textured " << textured;
            ASSERT_EQ(fx_frame_status(&t.ctx), bytes >= used ? FX_OK : FX_ERR_ARENA_FULL) << bytes;
            ASSERT_LE(fx_context_arena_used(&t.ctx), bytes);
            ASSERT_TRUE(t.guards_ok()) << bytes;
        }
    }
}

// The replay keeps its two lists (8 bytes per primitive of the fullest band) and its scratch
// set-up where the recording's tables were when they fit, else in the free space: N tall
// triangles, every one in every band, take each of the three layouts (both in the tables'
// place; the lists there and the scratch not; neither). Each frame is the picture loop's,
// the frame needs exactly the arena it reports using, and nothing is written outside it.
TEST(RasterBands, ReplayListsAndScratchFitWhereverThereIsRoom) {
    for (int n : {1, 30, 47, 48, 60, 75, 76, 90, 140}) {
        std::vector<fx_raster_vertex> v;
        for (int i = 0; i < n; i++) {
            const int x = 16 * (2 + i % (W - 6)) + (i * 7) % 16;
            v.push_back(V(x, 16 * 1 + 3, 255, (uint8_t)(i * 37), 0, 255, (uint32_t)i << 20));
            v.push_back(V(x + 16 * 3, 16 * (H - 2), 0, 255, (uint8_t)(i * 11), 255, (uint32_t)i << 20));
            v.push_back(V(x - 16 * 1, 16 * (H - 3) + 5, 9, 9, 255, 255, (uint32_t)i << 20));
        }
        auto draw = [&](fx_context *ctx) {
            fx_state st;
            fx_state_default(&st);
            st.cull = FX_CULL_NONE;
            fx_set_state(ctx, &st);
            for (size_t i = 0; i + 2 < v.size(); i += 3)
                fx_raster_triangle(ctx, &v[i], &v[i + 1], &v[i + 2]);
        };
        Target ref(W, H, H, FX_FMT_RGB565_LE, false);
        ref.run(draw);
        Target big(W, H, 8, FX_FMT_RGB565_LE, true, 1 << 16);
        big.run(draw);
        ASSERT_EQ(fx_frame_status(&big.ctx), FX_OK) << n;
        ASSERT_EQ(big.frame, ref.frame) << n;
        const size_t used = fx_context_arena_used(&big.ctx);
        for (size_t bytes = used - 96; bytes <= used + 32; bytes += 4) {
            Target t(W, H, 8, FX_FMT_RGB565_LE, true, bytes);
            t.run(draw);
            ASSERT_EQ(t.frame, ref.frame) << n << " " << bytes;
            ASSERT_EQ(fx_frame_status(&t.ctx), bytes >= used ? FX_OK : FX_ERR_ARENA_FULL) << n << " " << bytes;
            ASSERT_TRUE(t.guards_ok()) << n << " " << bytes;
        }
    }
}

TEST(RasterBands, PingPongWaitsBeforeReuseAndFlushesEachBand) {
    Scene sc(3, 20);
    for (bool two : {false, true}) {
        Target t(W, H, 40, FX_FMT_RGB565_BE, two);
        for (int frame = 0; frame < 2; frame++)
            t.run([&](fx_context *ctx) { sc.draw(ctx); });
        const void *b0 = t.color[0].data(), *b1 = two ? t.color[1].data() : b0;
        // Three bands per frame, two frames.
        std::vector<rt::FlushEvent> want;
        if (!two) {
            want = {{'f', 0, 40, b0}, {'w', 0, 0, b0}, {'f', 40, 40, b0}, {'w', 0, 0, b0},
                    {'f', 80, 40, b0}, {'w', 0, 0, b0}, {'f', 0, 40, b0}, {'w', 0, 0, b0},
                    {'f', 40, 40, b0}, {'w', 0, 0, b0}, {'f', 80, 40, b0}};
        } else {
            want = {{'f', 0, 40, b0},  {'f', 40, 40, b1}, {'w', 0, 0, b0}, {'f', 80, 40, b0},
                    {'w', 0, 0, b0},   {'f', 0, 40, b0},  {'w', 0, 0, b1}, {'f', 40, 40, b1},
                    {'w', 0, 0, b0},   {'f', 80, 40, b0}};
        }
        ASSERT_EQ(t.events.size(), want.size()) << two;
        for (size_t i = 0; i < want.size(); i++) {
            EXPECT_EQ(t.events[i].kind, want[i].kind) << i;
            EXPECT_EQ(t.events[i].y, want[i].y) << i;
            EXPECT_EQ(t.events[i].h, want[i].h) << i;
            EXPECT_EQ(t.events[i].buf, want[i].buf) << i;
        }
    }
}

TEST(RasterBands, LastBandMayBeShorter) {
    Target t(W, 50, 16, FX_FMT_L8, false);
    t.run([](fx_context *) {});
    ASSERT_EQ(t.events.size(), 4u + 3u);  // 4 flushes, 3 waits (one buffer)
    EXPECT_EQ(t.events.back().y, 48);
    EXPECT_EQ(t.events.back().h, 2);
}

TEST(RasterContext, InitValidatesTheConfiguration) {
    auto status = [](auto edit) {
        static uint16_t color[64 * 64], depth[64 * 64];
        fx_target_config c{};
        c.width = 64, c.height = 64, c.band_height = 16, c.format = FX_FMT_RGB565_LE;
        c.color[0] = color, c.depth = depth;
        edit(c);
        fx_context ctx;
        return fx_context_init(&ctx, &c);
    };
    EXPECT_EQ(status([](fx_target_config &) {}), FX_OK);
    EXPECT_EQ(status([](fx_target_config &c) { c.width = 0; }), FX_ERR_ARG);
    EXPECT_EQ(status([](fx_target_config &c) { c.height = -3; }), FX_ERR_ARG);
    EXPECT_EQ(status([](fx_target_config &c) { c.band_height = 0; }), FX_ERR_ARG);
    EXPECT_EQ(status([](fx_target_config &c) { c.band_height = 65; }), FX_ERR_ARG);
    EXPECT_EQ(status([](fx_target_config &c) { c.color[0] = nullptr; }), FX_ERR_ARG);
    EXPECT_EQ(status([](fx_target_config &c) { c.format = FX_FMT_COUNT; }), FX_ERR_ARG);
    EXPECT_EQ(status([](fx_target_config &c) { c.format = FX_FMT_I8; }), FX_ERR_FORMAT);
    EXPECT_EQ(status([](fx_target_config &c) { c.format = FX_FMT_MONO1_PAGE; c.band_height = 12; }),
              FX_ERR_FORMAT);
    EXPECT_EQ(status([](fx_target_config &c) { c.format = FX_FMT_MONO1_PAGE; }), FX_OK);
    EXPECT_EQ(status([](fx_target_config &c) { c.width = 9000; }), FX_ERR_RANGE);
    static uint32_t arena[16];
    EXPECT_EQ(status([](fx_target_config &c) { c.bin_arena = (uint8_t *)arena + 1; c.bin_arena_bytes = 32; }),
              FX_ERR_ARG);
    EXPECT_EQ(status([](fx_target_config &c) { c.bin_arena = arena; c.bin_arena_bytes = 64; }), FX_OK);
    EXPECT_EQ(status([](fx_target_config &c) { c.color[0] = (uint8_t *)c.color[0] + 1; }), FX_ERR_ARG);
    EXPECT_EQ(fx_context_init(nullptr, nullptr), FX_ERR_ARG);
}
