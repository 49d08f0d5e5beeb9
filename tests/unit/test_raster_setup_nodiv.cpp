// The triangle set-up as a core without any divide instruction compiles it (ARMv6-M: the
// Cortex-M0+), compiled here from its source: the 64-bit products from halves, no 64-bit
// divide, and no 32-bit one either, so the edges' first pixel comes from the step's quotient
// (edge_start_near in fx_setup.c) wherever the first row is at most a pixel below the edge's
// top, and the step of an edge with |dx| < 4 dy without one. Against the exact definitions:
// setup_fast_cases.h, and every edge shape directly.
#define FX_MUL64_HALVES 1
#define FX_HAVE_DIV64 0
#define FX_HAVE_DIV32 0
#include "setup_fast_cases.h"

extern "C" {
#include "math/fx_arith.c"
#include "raster/fx_setup.c"
}

static_assert(FX_MUL_HALVES && !FX_HAVE_DIV64 && !FX_HAVE_DIV32, "the forms of a core without a divide");

TEST(RasterSetupNoDivide, TriSetupIsDefinition) { setup_fast::check_tri_setup(51, 300000); }

// edge_init against the DDA of the header (edge_ref) for random edges within and beyond the
// 1,024 px range, first rows from the top (fy = 0 .. 16, the divide-free start) to far below
// it (a band's first row: the divide), steps with and without a divide (-4 dy <= dx < 4 dy
// and its bounds), shallow, steep and vertical edges of both slopes.
TEST(RasterSetupNoDivide, EdgeStartIsDefinition)
{
    std::mt19937_64 rng(52);
    long near = 0;
    for (int i = 0; i < 3000000; i++) {
        const uint64_t x = rng();
        const int span = (x & 3) == 0 ? (1 << 18) : (x & 3) == 1 ? 4096 : 16384; // 1/16 px
        fx_raster_vertex a{}, b{};
        a.x = (int32_t)(rng() % (2u * span)) - span;
        a.y = (int32_t)(rng() % (2u * span)) - span;
        const int kind = (int)((x >> 2) % 4);
        const int32_t dy = 1 + (int32_t)(rng() % (kind == 0 ? 16u : (uint32_t)span));
        /* kind 1: dx next to a multiple of dy (-5 dy .. 4 dy: the divide-free quotients -4 ..
         * 3 and their bounds) */
        const int32_t dx = kind == 3   ? 0
                           : kind == 1 ? dy * ((int32_t)(rng() % 10) - 5) + (int32_t)(rng() % 3) - 1
                                       : (int32_t)(rng() % (2u * span + 1)) - span;
        b.x = a.x + dx;
        b.y = a.y + dy;
        const int top = (int)std::ceil((a.y - 8) / 16.0);
        const int below = (x >> 8) % 4 == 0 ? (int)(rng() % 64) : 0; // rows below the top
        const int row = top + below;
        if (16 * row + 8 >= b.y)
            continue; // the edge covers no such row
        fx_edge E, want;
        edge_init(&E, a.x, a.y, b.x, b.y, row);
        setup_fast::edge_ref(&a, &b, row, &want);
        near += 16 * row + 8 - a.y <= 16;
        ASSERT_EQ(std::vector<int32_t>({E.x, E.e, E.q, E.r, E.d}),
                  std::vector<int32_t>({want.x, want.e, want.q, want.r, want.d}))
            << i << ": (" << a.x << ", " << a.y << ") -> (" << b.x << ", " << b.y << ") row " << row;
    }
    EXPECT_GT(near, 1000000); // the divide-free start was taken often
}
