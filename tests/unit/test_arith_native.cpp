// The native (32 x 32 -> 64 multiply) forms of fx_arith.h's span arithmetic against exact
// arithmetic — the forms x86-64 and ARMv7-M run; test_arith.cpp covers the ARMv6-M ones.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "math/fx_arith.h"

static_assert(!FX_MUL_HALVES, "the native forms");

// The perspective divide of the chunks, P m 2^(s - 17 - k) rounded half up, modulo 2^32:
// over every shift, with the fast path's edges (shift 17 and 32) and the largest m hit often.
TEST(ArithNative, ChunkDivide)
{
    std::mt19937_64 rng(29);
    for (int i = 0; i < 3000000; i++) {
        const uint64_t x = rng();
        const uint32_t P = (uint32_t)x >> ((x >> 59) % 8);
        const uint32_t m = (x >> 32) % 8 == 0 ? 65536u : 32768u + (uint32_t)((x >> 35) % 32769u); /* [2^15, 2^16] */
        const int s = (int)((x >> 48) % 32), k = (int)((x >> 53) % 29), sh = 17 + k - s;
        const uint64_t p = (uint64_t)P * m;
        const uint32_t want = sh <= 0 ? (uint32_t)p << -sh : (uint32_t)((p + ((uint64_t)1 << (sh - 1))) >> sh);
        ASSERT_EQ(fx__div16_k(P, m, s, k), want) << P << " " << m << " " << s << " " << k;
    }
    for (int sh = 17; sh <= 32; sh++)
        for (uint32_t P : {0u, 1u, 0x7FFFFFFFu, 0x80000000u, 0xFFFFFFFFu})
            for (uint32_t m : {32768u, 65535u, 65536u}) {
                const uint64_t p = (uint64_t)P * m;
                ASSERT_EQ(fx__div16_k(P, m, 0, sh - 17), (uint32_t)((p + ((uint64_t)1 << (sh - 1))) >> sh))
                    << P << " " << m << " " << sh;
            }
}

// The signed form (the u, v of the perspective chunks): the magnitude's quotient, rounded
// half up, with P's sign, modulo 2^32 — over every shift, random P of both signs, INT32_MIN,
// and exact ties (P m = 2^(sh - 1) times an odd number), where rounding half up and half
// away from zero differ for negative P.
static uint32_t div16_signed_want(uint32_t P, uint32_t m, int s, int k)
{
    const int neg = (int32_t)P < 0, sh = 17 + k - s;
    const uint64_t p = (uint64_t)(neg ? 0u - P : P) * m;
    const uint32_t q = sh <= 0 ? (uint32_t)p << -sh : (uint32_t)((p + ((uint64_t)1 << (sh - 1))) >> sh);
    return neg ? 0u - q : q;
}

TEST(ArithNative, ChunkDivideSigned)
{
    std::mt19937_64 rng(31);
    for (int i = 0; i < 3000000; i++) {
        const uint64_t x = rng();
        const uint32_t P = (uint32_t)((int32_t)(uint32_t)x >> ((x >> 59) % 8));
        const uint32_t m = (x >> 32) % 8 == 0 ? 65536u : 32768u + (uint32_t)((x >> 35) % 32769u);
        const int s = (int)((x >> 48) % 32), k = (int)((x >> 53) % 29);
        ASSERT_EQ(fx__div16_ks(P, m, s, k), div16_signed_want(P, m, s, k)) << P << " " << m << " " << s << " " << k;
    }
    long ties = 0;
    for (int sh = 17; sh <= 32; sh++)
        for (uint32_t odd = 1; odd < 4000; odd += 2)
            for (int neg = 0; neg < 2; neg++) {
                const uint32_t P0 = odd << (sh - 16); /* P 2^15 = odd 2^(sh - 1): a tie */
                if (P0 >> 31)
                    continue;
                const uint32_t P = neg ? 0u - P0 : P0;
                ASSERT_EQ(fx__div16_ks(P, 32768u, 0, sh - 17), div16_signed_want(P, 32768u, 0, sh - 17)) << P << " " << sh;
                ties++;
            }
    ASSERT_GT(ties, 10000);
    for (int sh = 17; sh <= 32; sh++)
        for (uint32_t P : {0u, 1u, 0xFFFFFFFFu, 0x7FFFFFFFu, 0x80000000u, 0x80000001u})
            for (uint32_t m : {32768u, 65535u, 65536u})
                ASSERT_EQ(fx__div16_ks(P, m, 0, sh - 17), div16_signed_want(P, m, 0, sh - 17)) << P << " " << m << " " << sh;
}

// The span loops' RGB565 packing from doubled g and b (shld on x86-64) against the
// definition, over random channels below 2^31 and the ends of every channel.
#include "format/fx_pixel_pack.h"

TEST(ArithNative, Pack565FromTopBits)
{
    std::mt19937_64 rng(31);
    auto want = [](uint32_t r, uint32_t g, uint32_t b) { return ((r >> 26) << 11) | ((g >> 25) << 5) | (b >> 26); };
    for (int i = 0; i < 2000000; i++) {
        const uint64_t x = rng(), y = rng();
        const uint32_t r = (uint32_t)x & 0x7FFFFFFFu, g = (uint32_t)(x >> 32) & 0x7FFFFFFFu, b = (uint32_t)y & 0x7FFFFFFFu;
        ASSERT_EQ(fx__pack565_top(r, g << 1, b << 1), want(r, g, b)) << r << " " << g << " " << b;
    }
    for (uint32_t r : {0u, 1u << 26, (255u << 23) + (1u << 22), 0x7FFFFFFFu})
        for (uint32_t g : {0u, 1u << 25, (255u << 23) + (1u << 22), 0x7FFFFFFFu})
            for (uint32_t b : {0u, 1u << 26, (255u << 23) + (1u << 22), 0x7FFFFFFFu})
                ASSERT_EQ(fx__pack565_top(r, g << 1, b << 1), want(r, g, b));
}
